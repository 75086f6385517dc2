"""The frequency of a record's largest spectral peak, refined to a fraction of a bin:
from the windowed amplitude spectrum (:func:`dominant_frequency`) or from the Welch
power spectral density (:func:`welch_peak_frequency`). Split from
:mod:`shearer.analysis.signal`, which re-exports every name."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .spectra import (
    Detrend,
    WindowSpec,
    _as_signal,
    _check_dt,
    _is_hann,
    _scaled_rfft,
    _welch,
    default_nperseg,
    psd_welch,
)

__all__ = ["dominant_frequency", "dominant_frequencies", "welch_peak_frequency",
           "welch_peak_frequencies"]

PeakMethod = Literal["auto", "grandke", "parabolic"]


class _NoOscillationError(ValueError):
    """Raised by :func:`dominant_frequency` when the search band holds no signal."""


def _grandke_offset(a_m: float, a_0: float, a_p: float) -> float:
    """Bin offset of a tone from the Hann-window 3-bin magnitude ratio (Grandke 1983)."""
    if a_p >= a_m:
        alpha = a_p / a_0
        return (2.0 * alpha - 1.0) / (alpha + 1.0)
    alpha = a_m / a_0
    return -(2.0 * alpha - 1.0) / (alpha + 1.0)


def _parabolic_offset(a_m: float, a_0: float, a_p: float) -> float:
    """Vertex of the parabola through the log-magnitudes of three bins (Gaussian fit)."""
    tiny = np.finfo(float).tiny
    lm, l0, lp = np.log(max(a_m, tiny)), np.log(max(a_0, tiny)), np.log(max(a_p, tiny))
    denom = lm - 2.0 * l0 + lp
    if denom >= 0.0:  # not a strict maximum (flat / degenerate); keep the bin centre
        return 0.0
    return 0.5 * (lm - lp) / denom


def dominant_frequency(
    x: ArrayLike,
    dt: float,
    fmin: float = 0.0,
    fmax: float | None = None,
    window: WindowSpec = "hann",
    *,
    pad: int = 1,
    method: PeakMethod = "auto",
    detrend: Detrend = "mean",
) -> float:
    """Frequency of the largest spectral peak, refined to sub-bin precision.

    The windowed amplitude spectrum (see :func:`amplitude_spectrum`, optionally
    zero-padded to ``pad*n`` points) is searched for its largest local maximum ``k``
    (a bin higher than its left and not lower than its right neighbour) with
    ``fmin <= f_k <= fmax``, excluding DC; the leakage skirt of a DC offset or of a
    stronger peak outside the band is therefore never taken (if the band holds no local
    maximum, its largest bin is used).  The peak position is then refined from the
    magnitudes ``a[k-1], a[k], a[k+1]``:

    * ``"grandke"`` (Hann window, ``pad=1`` only): with ``alpha`` the ratio of the
      larger neighbour to ``a[k]``, the offset is ``delta = +-(2*alpha - 1)/(alpha + 1)``
      bins, exact for a single tone under the Hann window apart from leakage of the
      negative-frequency image and noise (bias below ~1e-3 bin for a tone more than 4
      bins from DC and Nyquist).  T. Grandke, "Interpolation algorithms for discrete
      Fourier transforms of weighted signals", IEEE Trans. Instrum. Meas. IM-32(2),
      350-355, 1983.
    * ``"parabolic"`` (any window): vertex of the parabola through the *log*
      magnitudes (Gaussian interpolation), ``delta = (l[k-1] - l[k+1]) /
      (2*(l[k-1] - 2*l[k] + l[k+1]))``.  J. O. Smith III, *Spectral Audio Signal
      Processing*, W3K, 2011, "Quadratic interpolation of spectral peaks"; M. Gasior and
      J. L. Gonzalez, "Improving FFT frequency measurement resolution by parabolic and
      Gaussian spectrum interpolation", AIP Conf. Proc. 732, 276-285, 2004.  Its bias
      is about 1-2 % of a bin for Hann at ``pad=1`` and falls quickly with ``pad``;
      for the rectangular window (``window=None``) it reaches ~20 % of a bin unless
      the record is zero-padded.
    * ``"auto"``: ``"grandke"`` for the Hann window without padding, else
      ``"parabolic"``.

    The result is ``(k + delta) / (pad*n*dt)`` with ``delta`` clipped to [-0.5, 0.5].
    A peak on the Nyquist bin is returned unrefined.

    Parameters
    ----------
    x : array_like, shape (n,)
        Signal sampled every ``dt`` seconds, at least 4 samples.
    dt : float
        Time step, s.
    fmin : float, default 0.0
        Lowest frequency searched, Hz (DC is always excluded).
    fmax : float, optional
        Highest frequency searched, Hz; default the Nyquist frequency ``1/(2*dt)``.
    window : str, tuple or None, default "hann"
        Analysis window (see :func:`amplitude_spectrum`).
    pad : int, default 1
        Zero-padding factor: the FFT length is ``pad*n``.
    method : {"auto", "grandke", "parabolic"}, default "auto"
        Sub-bin estimator, see above.
    detrend : {"mean", "linear", None}, default "mean"
        Trend removed before windowing.

    Returns
    -------
    float
        Dominant frequency, Hz.

    Raises
    ------
    ValueError
        For invalid arguments, an empty search band, or a signal without any
        oscillating content (e.g. constant).
    """
    xs = _as_signal(x)
    dt = _check_dt(dt)
    n = xs.size
    if n < 4:
        raise ValueError(f"need at least 4 samples to estimate a frequency, got {n}")
    pad = int(pad)
    if pad < 1:
        raise ValueError(f"pad must be a positive integer, got {pad}")
    if method == "auto":
        method = "grandke" if (_is_hann(window) and pad == 1) else "parabolic"
    if method == "grandke":
        if not _is_hann(window) or pad != 1:
            raise ValueError("method 'grandke' requires window='hann' and pad=1")
    elif method != "parabolic":
        raise ValueError(f"method must be 'auto', 'grandke' or 'parabolic', got {method!r}")

    nyquist = 0.5 / dt
    fmax = nyquist if fmax is None else float(fmax)
    fmin = float(fmin)
    if fmin < 0.0 or fmax <= fmin:
        raise ValueError(f"need 0 <= fmin < fmax, got fmin={fmin}, fmax={fmax}")

    nfft = pad * n
    freq, amp = _scaled_rfft(xs, dt, window, detrend, nfft)
    return _spectrum_peak(freq, amp, float(np.max(np.abs(xs))), fmin, fmax, nfft, dt,
                          method)


def _band_bins(freq: NDArray[np.float64], fmin: float, fmax: float) -> NDArray[np.intp]:
    """The bins of ``fmin <= f <= fmax`` without DC; ValueError when there are none."""
    band = (freq >= fmin) & (freq <= fmax)
    band[0] = False
    idx = np.flatnonzero(band)
    if idx.size == 0:
        raise ValueError(
            f"no spectral bin in [{fmin}, {fmax}] Hz (bin spacing {freq[1]:.6g} Hz); "
            "widen the band or use a longer record"
        )
    return idx


def _spectrum_peak(
    freq: NDArray[np.float64], amp: NDArray[np.float64], xmax: float, fmin: float,
    fmax: float, nfft: int, dt: float, method: PeakMethod, idx: NDArray[np.intp] | None = None,
) -> float:
    """The refined peak of :func:`dominant_frequency` from the one-sided amplitude
    spectrum ``amp`` (of a signal whose largest magnitude is ``xmax``); ``idx``: the
    band's bins where already known."""
    # Undo the one-sided doubling of the interior bins: mag is |X|/sum(w) throughout, so
    # the leakage of a DC offset into bin 1 is seen to descend from bin 0.
    mag = amp.copy()
    mag[1 : (-1 if nfft % 2 == 0 else None)] *= 0.5
    if idx is None:
        idx = _band_bins(freq, fmin, fmax)
    # Candidates: local maxima of the spectrum (so that neither the skirt of a DC offset
    # nor the flank of a stronger peak outside the band is taken); else the band maximum.
    right = np.append(mag[1:], -np.inf)
    is_peak = (mag[idx] > mag[idx - 1]) & (mag[idx] >= right[idx])
    cand = idx[is_peak] if np.any(is_peak) else idx
    k = int(cand[np.argmax(mag[cand])])
    if mag[k] <= 1e-12 * xmax or mag[k] == 0.0:
        raise _NoOscillationError("signal has no oscillating content in the search band")
    if k >= mag.size - 1:  # Nyquist bin (or last bin): no right neighbour to use
        return float(freq[k])
    a_m, a_0, a_p = float(mag[k - 1]), float(mag[k]), float(mag[k + 1])
    if method == "grandke":
        delta = _grandke_offset(a_m, a_0, a_p)
    else:
        delta = _parabolic_offset(a_m, a_0, a_p)
    delta = float(np.clip(delta, -0.5, 0.5))
    return float((k + delta) / (nfft * dt))


def welch_peak_frequency(
    x: ArrayLike,
    dt: float,
    fmin: float = 0.0,
    fmax: float | None = None,
    nperseg: int | None = None,
) -> float:
    """Frequency of the largest peak of the Welch power spectral density (:func:`psd_welch`:
    Hann segments of ``nperseg`` samples, default :func:`default_nperseg`, 50 % overlap,
    averaged), refined by the vertex of the parabola through the log-PSD of the peak bin
    and its neighbours (Gaussian interpolation, see :func:`dominant_frequency`).

    The segment averaging smooths the spectrum: for a broadband response the peak of one
    periodogram jumps between random bins, the Welch peak does not (its variance falls
    with the number of segments, about 7 by default), at the price of a coarser bin,
    ``1 / (nperseg dt)``. The search takes the largest local maximum in
    ``fmin <= f <= fmax`` (DC excluded). NaN when the band holds no power (a constant
    signal) or the record is shorter than 4 samples.

    >>> t = np.arange(0, 20, 1e-3)
    >>> round(welch_peak_frequency(np.sin(2 * np.pi * 7.3 * t), 1e-3), 2)
    7.3
    """
    xs = _as_signal(x)
    dt = _check_dt(dt)
    if xs.size < 4:
        return float("nan")
    ps = psd_welch(xs, dt, nperseg=nperseg)
    fmax = 0.5 / dt if fmax is None else float(fmax)
    if float(fmin) < 0.0 or fmax <= float(fmin):
        raise ValueError(f"need 0 <= fmin < fmax, got fmin={fmin}, fmax={fmax}")
    return _psd_peak(ps.freq, ps.psd, fmin, fmax)


def _psd_peak(f: NDArray[np.float64], p: NDArray[np.float64], fmin, fmax: float) -> float:
    """The refined peak of :func:`welch_peak_frequency` from the PSD ``p`` at ``f``."""
    band = (f >= fmin) & (f <= fmax)
    band[0] = False
    idx = np.flatnonzero(band)
    if idx.size == 0 or not np.any(p[idx] > 0.0):
        return float("nan")
    right = np.append(p[1:], -np.inf)
    is_peak = (p[idx] > p[idx - 1]) & (p[idx] >= right[idx])
    cand = idx[is_peak] if np.any(is_peak) else idx
    k = int(cand[np.argmax(p[cand])])
    if k >= p.size - 1:
        return float(f[k])
    delta = float(np.clip(_parabolic_offset(p[k - 1], p[k], p[k + 1]), -0.5, 0.5))
    return float(f[k] + delta * (f[1] - f[0]))



# --------------------------------------------------------------------------- many rows
def _as_rows(x: ArrayLike) -> NDArray[np.float64]:
    """``x`` as a finite 2-D float array of at least one row (the rows are the signals)."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 2 or arr.shape[0] == 0 or arr.shape[1] == 0:
        raise ValueError(f"x must be a non-empty 2-D array (signals x samples), "
                         f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("x contains NaN or infinite values")
    return arr


def dominant_frequencies(
    x: ArrayLike, dt: float, fmin: float = 0.0, fmax: float | None = None
) -> NDArray[np.float64]:
    """``dominant_hz`` of :func:`shearer.analysis.summary_stats` for every row of ``x``
    (signals x samples): :func:`dominant_frequency` with its defaults (Hann window, mean
    removed, no padding, Grandke's estimate), NaN for a row without oscillating content
    or a record shorter than 4 samples. The same numbers as row by row, with one
    detrend, one window and one FFT call for all the rows."""
    xs = _as_rows(x)
    dt = _check_dt(dt)
    rows, n = xs.shape
    out = np.full(rows, np.nan)
    if n < 4:
        return out
    fmax = 0.5 / dt if fmax is None else float(fmax)
    fmin = float(fmin)
    if fmin < 0.0 or fmax <= fmin:
        raise ValueError(f"need 0 <= fmin < fmax, got fmin={fmin}, fmax={fmax}")
    freq, amp = _scaled_rfft(xs, dt, "hann", "mean", n)
    idx = _band_bins(freq, fmin, fmax)
    xmax = np.max(np.abs(xs), axis=1)
    for r in range(rows):
        try:
            out[r] = _spectrum_peak(freq, amp[r], float(xmax[r]), fmin, fmax, n, dt,
                                    "grandke", idx)
        except _NoOscillationError:
            pass
    return out


def welch_peak_frequencies(
    x: ArrayLike, dt: float, fmin: float = 0.0, fmax: float | None = None,
    nperseg: int | None = None,
) -> NDArray[np.float64]:
    """:func:`welch_peak_frequency` of every row of ``x`` (signals x samples), the same
    numbers as row by row, with one FFT call for the segments of all the rows."""
    xs = _as_rows(x)
    dt = _check_dt(dt)
    rows, n = xs.shape
    if n < 4:
        return np.full(rows, np.nan)
    nperseg = default_nperseg(n) if nperseg is None else int(nperseg)
    if not 1 <= nperseg <= n:
        raise ValueError(f"nperseg must be between 1 and len(x) = {n}, got {nperseg}")
    fmax = 0.5 / dt if fmax is None else float(fmax)
    if float(fmin) < 0.0 or fmax <= float(fmin):
        raise ValueError(f"need 0 <= fmin < fmax, got fmin={fmin}, fmax={fmax}")
    f, pxx = _welch(xs, dt, nperseg, "hann", "mean")
    return np.array([_psd_peak(f, pxx[r], fmin, fmax) for r in range(rows)])
