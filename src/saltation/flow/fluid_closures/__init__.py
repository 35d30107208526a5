"""How the mixed flow closes the fluid stress (docs/model.md §15; the reading of docs/model.md
§17.20), one module per fluid closure behind one interface: ``solve(params, result) ->
MixedFlowSolution``, the mixed flow a run's grains imply (flow/mixed_flow.py). The grain-aware ones
(li_sawamoto, duran_andreotti_claudin) also give their ``mixing_length_law`` to the volume-averaged
balance they share (flow/volume_averaged_flow.py).

A new closure is one module here with a ``solve``, a ``DESCRIPTION`` (the run file's account of
it) and ``GRAIN_AWARE`` (and, if grain-aware, a ``mixing_length_law``), one line in ``CLOSURES`` and
its name in ``parameters.FLUID_CLOSURES`` (alternatives.py checks the two against each other on
import), and one test.
"""

from __future__ import annotations

from ...alternatives import Alternatives
from ...parameters import FLUID_CLOSURES
from ..grain_aware_mixed_flow import grain_aware_mixed_flow
from . import duran_andreotti_claudin, li_sawamoto, prandtl_wall

CLOSURES = Alternatives(
    "fluid_closure",
    FLUID_CLOSURES,
    {
        "prandtl_wall": prandtl_wall,
        "li_sawamoto": li_sawamoto,
        "duran_andreotti_claudin": duran_andreotti_claudin,
    },
    names=("solve", "DESCRIPTION", "GRAIN_AWARE"),
)


def fluid_closure(name: str):
    """The module of the closure ``name`` (a ValueError naming the choices for any other)."""
    return CLOSURES[name]


def solve_mixed_flow_of_run(params, result):
    """The mixed flow a run's grains imply, with the fluid closure ``params.fluid_closure``."""
    return fluid_closure(params.fluid_closure).solve(params, result)


def solve_grain_aware_mixed_flow(params, edges, drag_density, phi_edges, phi_moving, bed_centres, closure):
    """The mixed flow of the grain-aware closure named ``closure`` for a given drag ``drag_density``
    on the height bins ``edges``, moving grains' solid fraction ``phi_moving`` on ``phi_edges`` and bed
    top layer ``bed_centres`` (flow/grain_aware_mixed_flow.py)."""
    module = fluid_closure(closure)
    if not hasattr(module, "mixing_length_law"):
        raise ValueError(f"fluid_closure {closure!r} is not grain-aware: it has no mixing_length_law")
    return grain_aware_mixed_flow(
        params, edges, drag_density, phi_edges, phi_moving, bed_centres, closure, module.mixing_length_law
    )
