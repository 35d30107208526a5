"""What the engine needs to know about a bed, whatever model built it.

Stored beds keep their grains sorted by x over one period plus ghost copies on both sides, and an
index map from x-cells to the first grain at or beyond the cell, so that finding the grains a
particle can touch costs O(1) (docs/model.md §13).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

VIRTUAL_LEVEL = 0
STORED_GRAINS = 1

GHOST_MARGIN_OVER_D = 3.0  # periodic copies on each side; a step moves at most 0.1 d


@dataclass(frozen=True)
class Bed:
    model: str
    kind: int
    diameter: float
    period: float
    grains_x: np.ndarray  # one period of grain centres, sorted by x (empty for a virtual level)
    grains_y: np.ndarray
    collision_level: float  # the virtual level y_c (temporarily set); NaN for stored beds
    # kernel arrays (ghost-extended)
    lookup_x: np.ndarray
    lookup_y: np.ndarray
    first_grain_of_cell: np.ndarray
    lookup_origin: float
    cell_width: float

    @classmethod
    def virtual(cls, model, diameter, period, collision_level):
        empty = np.zeros(1, dtype=np.float64)
        return cls(
            model,
            VIRTUAL_LEVEL,
            diameter,
            period,
            np.zeros(0),
            np.zeros(0),
            float(collision_level),
            empty,
            empty,
            np.zeros(1, dtype=np.int64),
            0.0,
            period,
        )

    @classmethod
    def stored(cls, model, diameter, period, grains_x, grains_y):
        order = np.argsort(grains_x, kind="stable")
        gx = np.asarray(grains_x, dtype=np.float64)[order]
        gy = np.asarray(grains_y, dtype=np.float64)[order]
        if gx.size == 0 or gx[0] < 0 or gx[-1] >= period:
            raise ValueError("stored bed grains must lie in [0, period)")
        margin = GHOST_MARGIN_OVER_D * diameter
        left = gx >= period - margin
        right = gx < margin
        lookup_x = np.concatenate([gx[left] - period, gx, gx[right] + period])
        lookup_y = np.concatenate([gy[left], gy, gy[right]])
        origin = -margin
        cell_width = diameter
        n_cells = int(np.ceil((period + 2 * margin) / cell_width)) + 1
        cell_starts = origin + cell_width * np.arange(n_cells)
        first = np.searchsorted(lookup_x, cell_starts, side="left").astype(np.int64)
        return cls(
            model,
            STORED_GRAINS,
            diameter,
            period,
            gx,
            gy,
            float("nan"),
            lookup_x,
            lookup_y,
            first,
            float(origin),
            float(cell_width),
        )

    @property
    def is_stored(self) -> bool:
        return self.kind == STORED_GRAINS

    def surface_height(self, x):
        """Height of a resting particle centre touching the bed from above at x (vectorised)."""
        x = np.mod(np.asarray(x, dtype=float), self.period)
        if not self.is_stored:
            return np.full_like(x, self.collision_level)
        # only the grains within one diameter of x can touch it: the sorted grains from the first at or
        # beyond x - d, as many as ever lie within 2 d (the grain placement calls this thousands of times
        # per run, and against every grain of the bed it was a third of a coupled run's time)
        first = np.searchsorted(self.lookup_x, x - self.diameter, side="left")
        near = np.minimum(first[..., None] + np.arange(self._most_grains_within_two_diameters), self.lookup_x.size - 1)
        dx = x[..., None] - self.lookup_x[near]
        reach = np.abs(dx) < self.diameter
        heights = np.where(reach, self.lookup_y[near] + np.sqrt(np.clip(self.diameter**2 - dx**2, 0, None)), -np.inf)
        return heights.max(axis=-1)

    @functools.cached_property
    def _most_grains_within_two_diameters(self) -> int:
        lx = self.lookup_x
        return int(np.max(np.searchsorted(lx, lx + 2 * self.diameter, side="right") - np.arange(lx.size)))
