"""What a stage of a run measured over its estimation window (docs/statistics.md), from its hop
records: the saltations and hops that took off in the window and every statistic the outputs take
of them (the run file's summaries, the coupling's history, the calibration's predictions and the
sensitivity analysis' outputs), so that each is computed once, the same way, for all of them.

Two rules hold for every caller:

* an empty window measures nothing: a mean over no saltation is NaN, not zero (a caller that needs
  a number, such as a sensitivity index, says so where it calls);
* a grain's volume is RunParameters.grain_volume, A3 d^3, whatever the grain's shape.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .analysis.virtual_grain_overlaps import count_virtual_grain_overlaps
from .analysis.windows import batch_means_standard_error, in_window, takeoff_times
from .impl import records

# The saltation means the coupling's history keeps for the correction ratios (Fig. 12), by hop field.
HISTORY_MEANS = {
    "mean_length": "length",
    "mean_height": "height",
    "mean_u_in": "u_in",
    "mean_v_in": "v_in",
    "mean_u_out": "u_out",
    "mean_v_out": "v_out",
}


def saltation_mask(hops: np.ndarray, params) -> np.ndarray:
    """Hops at least min_hop_height high: saltations, not micro-hops (docs/model.md §9)."""
    return records.hop_height(hops) >= params.min_hop_height_over_d * params.grain_diameter


def hop_takeoff_times(hops: np.ndarray) -> np.ndarray:
    return takeoff_times(records.landing_time(hops), records.hop_duration(hops))


def stage_window_mask(hops: np.ndarray, stage_code: int, start: float, end: float) -> np.ndarray:
    """Hops of the stage ``stage_code`` that took off inside its window [start, end)."""
    return (records.hop_stage(hops) == stage_code) & in_window(hop_takeoff_times(hops), start, end)


def window_mean(values: np.ndarray) -> float:
    """The mean over a window's hops; NaN over none (the one rule for an empty window)."""
    return float(values.mean()) if len(values) else float("nan")


def micro_hop_fraction(saltations: int, hops: int) -> float:
    """The fraction of a window's hops lower than min_hop_height (1 with no hop at all: nothing
    saltated, which is what the quality flags are to say)."""
    return 1 - saltations / max(1, hops)


@dataclass(frozen=True)
class WindowMeasurements:
    """The hops of a stage that took off in its estimation window, and their statistics."""

    hops: np.ndarray  # every hop of the window (micro-hops included), in record order
    saltations: np.ndarray  # those of them that are saltations

    @classmethod
    def of_hops(cls, hops: np.ndarray, params) -> WindowMeasurements:
        return cls(hops, hops[saltation_mask(hops, params)])

    @classmethod
    def of_stage(cls, stage, params) -> WindowMeasurements:
        """``stage``: a simulation.StageResult (its tracker's records, stage code and window)."""
        hops = stage.tracker.hop_records()
        hops = hops[records.hop_stage(hops) == stage.code]
        return cls.of_hops(hops[in_window(hop_takeoff_times(hops), stage.window_start, stage.window_end)], params)

    @property
    def n_hops(self) -> int:
        return len(self.hops)

    @property
    def n_saltations(self) -> int:
        return len(self.saltations)

    def mean(self, field: str) -> float:
        """Mean of the hop field ``field`` (records.HOP_FIELDS) over the window's saltations."""
        return window_mean(records.hop_field(self.saltations, field))

    def means(self, named_fields: dict[str, str]) -> dict[str, float]:
        """{name: mean of its field} (e.g. HISTORY_MEANS)."""
        return {name: self.mean(field) for name, field in named_fields.items()}

    def collision_free_mean(self, field: str) -> float:
        """Mean of ``field`` over the saltations without a grain collision during the flight."""
        free = self.saltations[records.hop_grain_collisions(self.saltations) == 0]
        return window_mean(records.hop_field(free, field))

    def batch_standard_error(self, field: str) -> float:
        """The batch-means standard error of ``mean(field)`` (analysis/windows.py)."""
        return batch_means_standard_error(records.hop_field(self.saltations, field), hop_takeoff_times(self.saltations))

    @property
    def micro_hop_fraction(self) -> float:
        return micro_hop_fraction(self.n_saltations, self.n_hops)

    @property
    def relayed_fraction(self) -> float:
        """The fraction of the saltations relayed by at least one grain collision."""
        return window_mean(records.hop_grain_collisions(self.saltations) > 0)

    def mean_hop_velocity(self) -> float:
        """Mean over saltations of length / duration (Sklar & Dietrich's u_s) [m s-1]."""
        return window_mean(records.hop_length(self.saltations) / records.hop_duration(self.saltations))


def virtual_grain_overlaps(virtual: np.ndarray, params) -> tuple[np.ndarray, np.ndarray]:
    """Per stage (pilot, group): the pairs of virtual bed grains placed within virtual_grain_memory
    of each other that overlap, and the grains in at least one such pair (Fig. 6)."""
    overlaps = np.zeros(2, dtype=np.int64)
    overlapping = np.zeros(2, dtype=np.int64)
    stage = records.virtual_stage(virtual).astype(np.int8)
    for k, code in enumerate((records.STAGE_PILOT, records.STAGE_GROUP)):
        sel = virtual[stage == code]
        if len(sel):
            sel = sel[np.argsort(records.virtual_time(sel), kind="stable")]
            overlaps[k], overlapping[k] = count_virtual_grain_overlaps(
                np.ascontiguousarray(records.virtual_time(sel)),
                np.ascontiguousarray(records.virtual_x(sel)),
                np.ascontiguousarray(records.virtual_y(sel)),
                params.virtual_grain_memory,
                params.grain_diameter,
                params.domain_length,
            )
    return overlaps, overlapping
