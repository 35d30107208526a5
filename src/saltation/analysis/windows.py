"""The estimation window of a stage (docs/statistics.md; the reading of docs/model.md §17.19): means and
PDFs that do not depend on how long a run happens to be.

A run starts from an artificial state (grains placed from the pilot's density) and stops at an
arbitrary instant. Counting every hop from t = 0 to the stop takes in the start-up transient, and
drops the hops still in flight at the stop, which are the long ones (a hop's chance of being cut off
grows with its duration). So a stage's statistics come from a window instead:

* the **burn-in** is judged from the stage's own trace: MSER (White 1997, the marginal standard
  error rule) on the batch means of saltation length and height per checkpoint interval, by
  take-off time, picks the truncation that minimises the standard error of what is left (at most
  the first half of the batches); the later of the two truncations is the window's start;
* the window **closes** when the stage would have stopped; the stage then runs on until every hop
  that took off inside the window has landed (or a time cap, after which the hops still in flight
  are counted as censored);
* the sample is every hop that **took off** inside [start, end): a fair sample of a stationary
  process, whatever its durations;
* the **standard error** of a run's mean is that of batch means (contiguous batches of equal counts
  by take-off time), which covers the correlation between a grain's successive hops; across runs the
  seed-to-seed spread covers the window choice as well, since each seed chooses its own.

The same functions serve the clear-water runs, every coupled iteration, the datasets and the
claims.
"""

from __future__ import annotations

import numpy as np

STANDARD_ERROR_BATCHES = 20


def takeoff_times(landing_time: np.ndarray, duration: np.ndarray) -> np.ndarray:
    return np.asarray(landing_time, dtype=float) - np.asarray(duration, dtype=float)


def in_window(takeoff: np.ndarray, start: float, end: float) -> np.ndarray:
    """Hops that took off inside [start, end)."""
    takeoff = np.asarray(takeoff, dtype=float)
    return (takeoff >= start) & (takeoff < end)


def batch_means(values: np.ndarray, takeoff: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Mean of ``values`` over the hops taking off in each interval of ``edges`` (NaN if none)."""
    index = np.searchsorted(edges, takeoff, side="right") - 1
    n_batches = len(edges) - 1
    keep = (index >= 0) & (index < n_batches)
    sums = np.bincount(index[keep], weights=np.asarray(values, dtype=float)[keep], minlength=n_batches)
    counts = np.bincount(index[keep], minlength=n_batches)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, sums / counts, np.nan)


def mser_truncation(means: np.ndarray, max_fraction: float = 0.5) -> int:
    """MSER: the number k of leading batches whose removal minimises
    sum_{b > k} (x_b - mean_{>k})^2 / (n - k)^2, over k up to ``max_fraction`` of the n batches.
    Empty batches (NaN) are skipped; the returned k counts positions in ``means`` (empty ones
    included), so it maps back onto the batch edges."""
    means = np.asarray(means, dtype=float)
    positions = np.flatnonzero(np.isfinite(means))
    x = means[positions]
    n = len(x)
    if n < 4:
        return 0
    best_k, best = 0, np.inf
    for k in range(int(max_fraction * n) + 1):
        rest = x[k:]
        value = np.sum((rest - rest.mean()) ** 2) / (n - k) ** 2
        if value < best:
            best_k, best = k, value
    return int(positions[best_k]) if best_k < n else len(means)


def burn_in_end(takeoff: np.ndarray, samples: list[np.ndarray], edges: np.ndarray) -> float:
    """The window's start: the later MSER truncation of the batch means of each sample (e.g. the
    saltation lengths and heights, over the same hops and take-off times)."""
    k = max(mser_truncation(batch_means(values, takeoff, edges)) for values in samples)
    return float(edges[min(k, len(edges) - 1)])


def batch_means_standard_error(
    values: np.ndarray, takeoff: np.ndarray, n_batches: int = STANDARD_ERROR_BATCHES
) -> float:
    """Standard error of the mean of ``values`` from ``n_batches`` contiguous batches of (nearly)
    equal counts in take-off order; NaN for fewer than two hops per batch."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2 * n_batches:
        return float("nan")
    ordered = values[np.argsort(np.asarray(takeoff), kind="stable")]
    means = np.array([chunk.mean() for chunk in np.array_split(ordered, n_batches)])
    return float(means.std(ddof=1) / np.sqrt(n_batches))
