"""Compile every kernel once (for every bed kind and for 1 and many grains), so that numba's
on-disk cache serves all later processes: the workflow's compile rule runs this before the fan-out.

The kernels are compiled once per combination of the options beyond the paper that are on (an
option that is off reaches them as None, and numba prunes its code), so the cache is warmed for the
combination a study uses: ``options_in_use`` names it from a run's parameters. Each is compiled for
both integrators, since the time loop is specialised the same way (the adaptive step's control is
None with the fixed step; impl/time_loop.py)."""

import time
from collections.abc import Iterable, Mapping

# Each option: the parameter that switches it on, its value when off, and a value that turns it on
# for compiling (the kernels' types depend on on/off only, not on the value).
OPTION_SWITCHES = {
    "turbulence": ("turbulence", "none", "eddy_interaction"),
    "lift": ("lift_coefficient", 0.0, 0.2),
    "wet_restitution": ("wet_restitution_coefficient", 0.0, 35.0),
}


def options_in_use(values: Mapping) -> tuple[str, ...]:
    """The options that ``values`` (a run's parameters; missing ones at their defaults) switch on."""
    return tuple(name for name, (key, off, _) in OPTION_SWITCHES.items() if values.get(key, off) != off)


def options_label(options: Iterable[str]) -> str:
    """A file-name label of a combination of options: 'paper' when none is on."""
    return "+".join(sorted(options)) or "paper"


def parse_options_label(label: str) -> tuple[str, ...]:
    options = () if label == "paper" else tuple(label.split("+"))
    unknown = sorted(set(options) - set(OPTION_SWITCHES))
    if unknown:
        raise ValueError(f"unknown option {', '.join(unknown)}: allowed {', '.join(OPTION_SWITCHES)} or 'paper'")
    return options


def compile_kernels(options: Iterable[str] = ()) -> float:
    """Compile (or load) the kernels for the combination ``options``; returns the seconds it took."""
    from .parameters import RunParameters
    from .simulation import simulate

    switched_on = {OPTION_SWITCHES[name][0]: OPTION_SWITCHES[name][2] for name in options}
    started = time.perf_counter()
    for bed, integrator in (
        ("temporarily_set", "fixed_rk4"),
        ("regular", "fixed_rk4"),
        ("temporarily_set", "adaptive"),
        ("regular", "adaptive"),
    ):
        params = RunParameters.from_dict(
            dict(
                bed_model=bed,
                shields=0.3,
                pilot_spinup_hops=2,
                pilot_saltations=5,
                pilot_max_time=1.0,
                group_max_time=0.05,
                checkpoint_interval=0.05,
                domain_length_over_d=20,
                integrator=integrator,
                **switched_on,
            )
        )
        simulate(params)
    return time.perf_counter() - started
