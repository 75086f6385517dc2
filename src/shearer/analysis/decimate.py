"""Thinning a history for storage without aliasing: a zero-phase FIR low-pass, then every
``stride`` th sample.

Keeping every n-th sample of a response that has content above the new Nyquist
frequency folds that content down: a 4 s traction-swing run stored at 1 kHz showed the
x3 dominant frequency at 128.4 Hz from the stored samples and 11.14 Hz from every step.
A data logger avoids this with an anti-aliasing filter before its sampler; so does
:func:`decimate`.

Filter: a windowed sinc (Hamming window) of ``TAPS_PER_STRIDE * stride + 1`` taps with
its cut-off at ``CUTOFF`` of the stored Nyquist frequency ``1 / (2 stride dt)``,
normalised to unit gain at 0 Hz, so the mean and any straight line pass unchanged. The
Hamming window's transition band is about ``3.3 / taps`` cycles per sample wide: the
gain is 1 within 0.6 % up to 0.6 of the stored Nyquist frequency, 0.5 at the cut-off
and under -44 dB from the Nyquist frequency up (strides 2 to 40; the test of that
name), so what is stored is the response below about 0.6 x Nyquist, and nothing
folded. Applied symmetrically (zero phase: no delay), only at the samples kept
(``taps`` multiply-adds per stored sample, compiled), with
the history extended at both ends by its odd reflection about the end value (as
:func:`scipy.signal.filtfilt` does), which keeps a linear trend through the ends.
numpy and numba only: a run does not import scipy.signal. A float history with time
first (the Datasets of a run) is filtered in place, all its columns in one pass, the
reflections read where they fall instead of a padded copy (:func:`_thin_columns`, the
same numbers as the padded copy).
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: cut-off of the low-pass as a fraction of the stored Nyquist frequency
CUTOFF = 0.8
#: filter length per stride (taps = TAPS_PER_STRIDE * stride + 1)
TAPS_PER_STRIDE = 16


def lowpass_taps(stride: int) -> np.ndarray:
    """The symmetric FIR taps for a thinning by ``stride`` (unit DC gain)."""
    n = TAPS_PER_STRIDE * stride + 1
    fc = CUTOFF * 0.5 / stride  # cycles per sample
    k = np.arange(n) - (n - 1) / 2
    h = 2 * fc * np.sinc(2 * fc * k) * np.hamming(n)
    return h / h.sum()


def decimate(x: np.ndarray, stride: int, axis: int = 0) -> np.ndarray:
    """Samples ``0, stride, 2 stride, ...`` of ``x`` along ``axis`` after the low-pass of
    the module docstring; ``stride = 1`` returns ``x`` as it is. Non-float arrays
    (counts, flags) are thinned without filtering."""
    x = np.asarray(x)
    if stride <= 1:
        return x
    idx = np.arange(0, x.shape[axis], stride)
    if not np.issubdtype(x.dtype, np.floating):
        return np.take(x, idx, axis=axis)
    h = lowpass_taps(stride)
    half = (h.size - 1) // 2
    ax = axis % x.ndim
    if (ax == 0 and x.dtype == np.float64 and x.flags.c_contiguous
            and x.shape[0] - 1 >= half):
        # the usual case (a float history, time first, longer than the half filter):
        # every column at once, in place, the reflections read where they are needed
        cols = x.reshape(x.shape[0], -1)  # a view, no copy
        out = _thin_columns(cols, h, stride, idx.size)
        return out.reshape((idx.size,) + x.shape[1:])
    v = np.ascontiguousarray(np.moveaxis(x, axis, -1), dtype=np.float64)
    n = v.shape[-1]
    if n < 2:
        return np.moveaxis(v[..., idx], -1, axis).astype(x.dtype, copy=False)
    pad, grown = v, 0
    while grown < half:  # odd reflections about the ends (again, for a short history)
        m = min(half - grown, pad.shape[-1] - 1)
        pad = np.concatenate([2 * pad[..., :1] - pad[..., m:0:-1], pad,
                              2 * pad[..., -1:] - pad[..., -2:-m - 2:-1]], axis=-1)
        grown += m
    rows = pad.reshape(-1, pad.shape[-1])
    out = _thin(rows, h, stride, idx.size).reshape(v.shape[:-1] + (idx.size,))
    return np.moveaxis(out, -1, axis).astype(x.dtype, copy=False)


@njit(cache=True, nogil=True)
def _thin(rows, h, stride, k_n):
    """out[r, k] = sum_j h[j] rows[r, k stride + j]: the filter at the kept samples."""
    out = np.zeros((rows.shape[0], k_n))
    for r in range(rows.shape[0]):
        for k in range(k_n):
            acc = 0.0
            o = k * stride
            for j in range(h.size):
                acc += h[j] * rows[r, o + j]
            out[r, k] = acc
    return out


@njit(cache=True, nogil=True)
def _thin_columns(x, h, stride, k_n):
    """:func:`_thin` of the odd-reflected history of every column of ``x`` (time x
    columns, ``x.shape[0] - 1 >= half``) without building the padded copy: the sample
    ``i`` of the padded history is ``x[i]`` inside, ``2 x[0] - x[-i]`` before the start
    and ``2 x[n-1] - x[2(n-1) - i]`` after the end (the values of the padded copy), and
    each column's sum runs over the taps in the same order, so the same numbers."""
    n, c_n = x.shape
    half = (h.size - 1) // 2
    out = np.zeros((k_n, c_n))
    acc = np.empty(c_n)
    for k in range(k_n):
        acc[:] = 0.0
        o = k * stride - half
        if o >= 0 and o + h.size <= n:
            for j in range(h.size):
                hj = h[j]
                for c in range(c_n):
                    acc[c] += hj * x[o + j, c]
        else:
            for j in range(h.size):
                hj = h[j]
                i = o + j
                for c in range(c_n):
                    if i < 0:
                        val = 2.0 * x[0, c] - x[-i, c]
                    elif i > n - 1:
                        val = 2.0 * x[n - 1, c] - x[2 * (n - 1) - i, c]
                    else:
                        val = x[i, c]
                    acc[c] += hj * val
        out[k, :] = acc
    return out
