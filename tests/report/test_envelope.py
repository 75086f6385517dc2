import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from shearer.report import minmax_envelope


@settings(max_examples=60, deadline=None)
@given(y=arrays(np.float64, st.integers(3, 3000),
                elements=st.floats(-1e6, 1e6, allow_nan=False)),
       n_bins=st.integers(1, 400))
def test_envelope_keeps_global_extremes_and_bounds_every_block(y, n_bins):
    t = np.arange(y.size) * 0.1
    tt, yy = minmax_envelope(t, y, n_bins)
    assert yy.max() == y.max() and yy.min() == y.min()
    assert tt.size <= max(2 * n_bins, y.size)
    assert np.all(np.diff(tt) > 0)  # kept in time order, no repeats
    # every kept point is a sample of the signal at its own time
    idx = np.rint(tt / 0.1).astype(int)
    assert np.array_equal(y[idx], yy)
    if y.size > 2 * n_bins:
        edges = np.linspace(0, y.size, n_bins + 1).astype(int)
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            kept = yy[(idx >= a) & (idx < b)]
            assert kept.max() == y[a:b].max() and kept.min() == y[a:b].min()


def test_long_signal_with_one_spike_keeps_it():
    t = np.linspace(0, 20, 200_001)
    y = np.sin(2 * np.pi * 3 * t)
    y[123_457] = 40.0
    y[7] = -9.0
    tt, yy = minmax_envelope(t, y, 1000)
    assert tt.size <= 2000
    assert 40.0 in yy and -9.0 in yy
    assert tt[np.argmax(yy)] == t[123_457]


def test_short_signal_is_unchanged_and_bad_input_is_refused():
    t, y = np.arange(5.0), np.array([1.0, -2, 3, 0, 1])
    tt, yy = minmax_envelope(t, y, 10)
    assert np.array_equal(tt, t) and np.array_equal(yy, y)
    with pytest.raises(ValueError, match="1-D"):
        minmax_envelope(t, y[:3])
    with pytest.raises(ValueError, match="n_bins"):
        minmax_envelope(t, y, 0)


def test_nan_samples_do_not_hide_the_block_extremes():
    y = np.array([np.nan, 1.0, 5.0, np.nan, -2.0, 0.0, np.nan, np.nan])
    tt, yy = minmax_envelope(np.arange(8.0), y, 2)
    assert 5.0 in yy and -2.0 in yy
