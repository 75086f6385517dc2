"""Min/max envelope decimation of long signals for display.

A 20 s run at 10 kHz has 200 001 samples per trace; a browser plots a few thousand
points per trace without effort. Plain striding (``y[::k]``) would drop the peaks an
engineer looks for (wheel-pin impacts, 000 Fig. 7), so each of ``n_bins`` consecutive
blocks of samples is replaced by its minimum and its maximum, kept in the order in which
they occur. Every sample's value then lies between the two kept values of its block, and
the global maximum and minimum of the signal are always among the kept points.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def minmax_envelope(t: ArrayLike, y: ArrayLike, n_bins: int = 1000
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Decimate ``(t, y)`` to at most ``2 * n_bins`` points that keep every block's
    extremes.

    Signals with at most ``2 * n_bins`` samples are returned unchanged (as float copies).
    Non-finite samples are ignored in the extremes of their block; a block with no finite
    sample keeps its first sample.

    >>> t = np.arange(10.0); y = np.array([0, 5, 1, 2, -3, 0, 0, 9, 0, 1.0])
    >>> tt, yy = minmax_envelope(t, y, n_bins=2)
    >>> tt.tolist(), yy.tolist()
    ([1.0, 4.0, 5.0, 7.0], [5.0, -3.0, 0.0, 9.0])
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1:
        raise ValueError(f"t and y must be 1-D of one length (got {t.shape}, {y.shape})")
    if n_bins < 1:
        raise ValueError(f"n_bins must be >= 1 (got {n_bins})")
    n = y.size
    if n <= 2 * n_bins:
        return t.copy(), y.copy()
    edges = np.linspace(0, n, n_bins + 1).astype(np.int64)
    starts = edges[:-1]
    finite = np.isfinite(y)
    hi = np.where(finite, y, -np.inf)
    lo = np.where(finite, y, np.inf)
    # argmax / argmin of each block through reduceat on the values, then the first index
    # in the block that attains it.
    bmax = np.maximum.reduceat(hi, starts)
    bmin = np.minimum.reduceat(lo, starts)
    block = np.repeat(np.arange(n_bins), np.diff(edges))
    imax = _first_index(hi == bmax[block], block, n_bins, starts)
    imin = _first_index(lo == bmin[block], block, n_bins, starts)
    first = np.minimum(imin, imax)
    second = np.maximum(imin, imax)
    idx = np.empty(2 * n_bins, dtype=np.int64)
    idx[0::2] = first
    idx[1::2] = second
    # a block whose extremes are one sample (constant block) would repeat it: drop repeats
    keep = np.ones(idx.size, dtype=bool)
    keep[1:] = idx[1:] != idx[:-1]
    idx = idx[keep]
    return t[idx], y[idx]


def _first_index(hit: NDArray[np.bool_], block: NDArray[np.int64], n_bins: int,
                 starts: NDArray[np.int64]) -> NDArray[np.int64]:
    """Index of the first True in each block; the block start where none is True."""
    pos = np.flatnonzero(hit)
    out = starts.copy()
    blocks, first = np.unique(block[pos], return_index=True)
    out[blocks] = pos[first]
    return out
