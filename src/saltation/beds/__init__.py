"""The bed models of docs/model.md §7, one module each, behind one interface: ``build(params, rng) -> Bed``.

A fourth model is one new module with a ``build`` function and one line in ``BED_BUILDERS``: a bed
either stores its grains (the engine then finds contacts against them) or is a collision level with
virtual grains placed at each contact (the temporarily-set model).

The irregular bed's readings of eq. (1) are one module each in bed_height_readings/ (docs/model.md §17.5);
literal_eq3.py is the reading of eq. (3) that gives no bed.
"""

from . import irregular, regular, temporarily_set
from .bed import STORED_GRAINS, VIRTUAL_LEVEL, Bed

BED_BUILDERS = {
    "temporarily_set": temporarily_set.build,
    "regular": regular.build,
    "irregular": irregular.build,
}


def build_bed(params, rng) -> Bed:
    return BED_BUILDERS[params.bed_model](params, rng)


__all__ = ["Bed", "BED_BUILDERS", "STORED_GRAINS", "VIRTUAL_LEVEL", "build_bed"]
