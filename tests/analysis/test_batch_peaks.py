"""The batch peak searches of the summary (``analysis.peaks.dominant_frequencies``,
``welch_peak_frequencies``) give, row by row, the numbers of the one-signal functions
they stand for (``dominant_frequency``, ``welch_peak_frequency``), NaN rows included."""

import numpy as np
import pytest

from shearer.analysis.peaks import (
    dominant_frequencies,
    dominant_frequency,
    welch_peak_frequencies,
    welch_peak_frequency,
)


def _rows(n=4001, dt=1e-3, seed=7):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    rows = [np.sin(2 * np.pi * f * t + rng.uniform(0, 6)) + 0.3 * rng.normal(size=n)
            for f in (3.3, 11.23, 47.0, 120.5)]
    rows.append(np.full(n, 2.5))  # no oscillating content
    rows.append(5e-3 * t + 1e-4 * rng.normal(size=n))  # a ramp with noise
    return np.array(rows), dt


def _single(fn, x, dt, **kw):
    try:
        return fn(x, dt, **kw)
    except ValueError:  # the one-signal form refuses what the batch marks NaN
        return np.nan


@pytest.mark.parametrize("band", [{}, {"fmin": 5.0}, {"fmin": 5.0, "fmax": 60.0}])
def test_dominant_frequencies_equal_the_one_signal_search(band):
    X, dt = _rows()
    got = dominant_frequencies(X, dt, **band)
    want = np.array([_single(dominant_frequency, x, dt, **band) for x in X])
    np.testing.assert_array_equal(got, want)
    assert np.isfinite(got[:4]).all()
    if not band:
        assert got[:4] == pytest.approx([3.3, 11.23, 47.0, 120.5], rel=0.01)


@pytest.mark.parametrize("kw", [{}, {"fmin": 5.0}, {"nperseg": 512, "fmax": 100.0}])
def test_welch_peak_frequencies_equal_the_one_signal_search(kw):
    X, dt = _rows()
    got = welch_peak_frequencies(X, dt, **kw)
    want = np.array([_single(welch_peak_frequency, x, dt, **kw) for x in X])
    np.testing.assert_array_equal(got, want)
    assert np.isfinite(got[:3]).all()
