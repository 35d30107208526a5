"""The readings of the irregular bed's garbled eq. (1) (docs/model.md §17.5, §7), one module per value
of ``bed_height_reading``, behind one interface: ``next_height(rng, yp, diameter, height_std,
max_rise)``, the height of the next grain of the chain after one at ``yp`` (None when the repose
condition hardly admits one from there; beds/irregular.py then draws the chain again).

A new reading is one module here with a ``next_height``, one line in ``READINGS`` and its name in
``parameters.IRREGULAR_BED_READINGS`` (alternatives.py checks the two against each other on import), and one test.
"""

from ...alternatives import Alternatives
from ...parameters import IRREGULAR_BED_READINGS
from . import absolute_redrawn, normal_increment_clamped, normal_increment_redrawn, uniform_increment

READINGS = Alternatives(
    "bed_height_reading",
    IRREGULAR_BED_READINGS,
    {
        "absolute_redrawn": absolute_redrawn,
        "uniform_increment": uniform_increment,
        "normal_increment_redrawn": normal_increment_redrawn,
        "normal_increment_clamped": normal_increment_clamped,
    },
    names=("next_height",),
)
