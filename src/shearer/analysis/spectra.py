"""Spectra of uniformly sampled response signals: the window-corrected amplitude spectrum
and the Welch power spectral density (split from :mod:`shearer.analysis.signal`, which
re-exports every name).

Conventions
-----------
* Signals are 1-D arrays ``x[i] = x(t0 + i*dt)``; ``dt`` is in seconds, frequencies are
  in hertz.  The unit of ``x`` is arbitrary (m, m/s, N, ...) and is written ``[x]``.
* Windows are anything :func:`scipy.signal.get_window` accepts (``"hann"``,
  ``("kaiser", 8.0)``, ...), or ``None`` / ``"boxcar"`` for a rectangular window.  The
  periodic ("DFT-even") form of the window is used, as is usual for spectral analysis.

What every run computes (the Hann window, the removal of the mean, Welch's averaged
periodogram with Hann segments) is done here with numpy, the same arithmetic as scipy's
(:func:`hann`: the terms of ``scipy.signal.windows.general_cosine`` in its order;
:func:`psd_welch`: the segments, scaling and one-sided doubling of
``scipy.signal.welch``; ``tests/analysis/test_welch.py`` compares both). scipy.signal
(0.3-0.4 s to import, most of it scipy.stats) is imported only for another window or a
linear detrend, so a run does not pay for it (issue 12).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, fields
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .fft import rfft

__all__ = [
    "Spectrum",
    "PowerSpectrum",
    "amplitude_spectrum",
    "psd_welch",
    "default_nperseg",
    "hann",
]

WindowSpec = str | tuple | None
Detrend = Literal["mean", "linear"] | None

_DETREND_TYPES = {"mean": "constant", "linear": "linear"}
_HANN = {"hann", "hanning", "hann_periodic"}
_BOXCAR = {"boxcar", "rect", "rectangular", "ones"}


# --------------------------------------------------------------------------- helpers
def _as_signal(x: ArrayLike, name: str = "x", finite: bool = True) -> NDArray[np.float64]:
    """Return ``x`` as a non-empty 1-D float array (optionally checked to be finite)."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} is empty")
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return arr


def _check_dt(dt: float) -> float:
    dt = float(dt)
    if not np.isfinite(dt) or dt <= 0.0:
        raise ValueError(f"time step dt must be a positive finite number of seconds, got {dt}")
    return dt


def hann(n: int) -> NDArray[np.float64]:
    """Periodic (DFT-even) Hann window of ``n`` samples, ``0.5 - 0.5 cos(2 pi k / n)``,
    computed as ``scipy.signal.get_window("hann", n)`` does (``general_cosine`` with
    coefficients 0.5, 0.5 over ``n + 1`` points, the last dropped), so the same numbers.

    >>> hann(4).tolist()
    [0.0, 0.5, 1.0, 0.5]
    """
    n = int(n)
    if n < 0:
        raise ValueError(f"window length must be a non-negative integer, got {n}")
    if n <= 1:
        return np.ones(n)
    fac = np.linspace(-np.pi, np.pi, n + 1)
    w = np.zeros(n + 1)
    for k, a in enumerate((0.5, 0.5)):
        w += a * np.cos(k * fac)
    return w[:-1]


@functools.lru_cache(maxsize=8)
def _hann_cached(n: int) -> NDArray[np.float64]:
    """:func:`hann` ``(n)``, computed once per length (read-only): a run's summary takes
    the spectra of every DOF over the same window length (issue 12)."""
    w = hann(n)
    w.setflags(write=False)
    return w


def _window(window: WindowSpec, n: int) -> NDArray[np.float64]:
    """Periodic window of length ``n``; ``None`` or ``"boxcar"`` gives ones."""
    if window is None or (isinstance(window, str) and window.lower() in _BOXCAR):
        return np.ones(n)
    if _is_hann(window):
        return _hann_cached(n)
    import scipy.signal as sps  # another window: scipy's

    return np.asarray(sps.get_window(window, n, fftbins=True), dtype=float)


def _is_hann(window: WindowSpec) -> bool:
    return isinstance(window, str) and window.lower() in _HANN


def _detrend_type(detrend: Detrend) -> str | bool:
    """scipy's name of the trend (``False`` for None, no detrending); ValueError else."""
    if detrend is None:
        return False
    try:
        return _DETREND_TYPES[detrend]
    except KeyError:
        raise ValueError(f"detrend must be 'mean', 'linear' or None, got {detrend!r}") from None


def _detrend(x: NDArray[np.float64], detrend: Detrend, axis: int = -1) -> NDArray[np.float64]:
    """``x`` less its mean (``"mean"``, as ``scipy.signal.detrend(type="constant")``) or
    its least-squares line (``"linear"``, scipy's), along ``axis``."""
    kind = _detrend_type(detrend)
    if kind is False:
        return x
    if kind == "constant":
        return x - np.mean(x, axis=axis, keepdims=True)
    import scipy.signal as sps  # the linear trend: scipy's

    return sps.detrend(x, type=kind, axis=axis)


def _readonly(a: NDArray) -> NDArray:
    a = np.array(a, dtype=float)  # own copy
    a.setflags(write=False)
    return a


# --------------------------------------------------------------------------- spectra
@dataclass(frozen=True, eq=False)
class _OneSided:
    """Bin frequencies ``freq`` (Hz) and one value array of the same shape (the field a
    subclass adds), both stored as read-only copies."""

    freq: NDArray[np.float64]

    def __post_init__(self) -> None:
        names = [f.name for f in fields(self)]
        for name in names:
            object.__setattr__(self, name, _readonly(getattr(self, name)))
        for name in names[1:]:
            if getattr(self, name).shape != self.freq.shape:
                raise ValueError(f"freq and {name} must have the same shape")

    @property
    def df(self) -> float:
        """Bin spacing, Hz."""
        return float(self.freq[1] - self.freq[0]) if self.freq.size > 1 else float("nan")


@dataclass(frozen=True, eq=False)
class Spectrum(_OneSided):
    """One-sided amplitude spectrum.

    Attributes
    ----------
    freq : ndarray
        Bin frequencies, Hz, from 0 to the Nyquist frequency ``1/(2*dt)``.
    amplitude : ndarray
        Amplitude per bin, same unit as the signal ``[x]``.  A sinusoid
        ``A*sin(2*pi*f*t)`` with ``f`` on a bin shows ``amplitude == A`` at that bin.
    """

    amplitude: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class PowerSpectrum(_OneSided):
    """One-sided power spectral density.

    Attributes
    ----------
    freq : ndarray
        Bin frequencies, Hz.
    psd : ndarray
        Power spectral density, ``[x]**2 / Hz``; ``sum(psd) * df`` approximates the
        variance of the signal.
    """

    psd: NDArray[np.float64]


def _scaled_rfft(
    x: NDArray[np.float64], dt: float, window: WindowSpec, detrend: Detrend, nfft: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Coherent-gain-corrected one-sided amplitude spectrum of ``x`` with ``nfft`` points;
    ``x`` of shape ``(..., n)``: the spectrum of every row along the last axis at once
    (the same numbers as row by row)."""
    n = x.shape[-1]
    w = _window(window, n)
    gain = w.sum()
    if gain == 0.0:
        raise ValueError("window sums to zero; use a longer record or another window")
    spec = np.abs(rfft(_detrend(x, detrend) * w, n=nfft)) / gain  # Rader for a prime nfft
    # One-sided: double every bin except DC and (for even nfft) the Nyquist bin.
    if nfft % 2 == 0:
        spec[..., 1:-1] *= 2.0
    else:
        spec[..., 1:] *= 2.0
    return np.fft.rfftfreq(nfft, d=dt), spec


def amplitude_spectrum(
    x: ArrayLike,
    dt: float,
    window: WindowSpec = "hann",
    detrend: Detrend = "mean",
) -> Spectrum:
    """One-sided, window-corrected amplitude spectrum.

    The record is detrended, multiplied by the window ``w`` and transformed; the
    magnitude is divided by the coherent gain ``sum(w)`` and doubled for all bins except
    DC and Nyquist.  Hence a sinusoid ``A*sin(2*pi*f*t)`` whose frequency ``f`` lies on a
    bin (``f = k/(n*dt)``) shows a peak of exactly ``A`` (in the unit of ``x``).  Off-bin
    sinusoids show the window's scalloping loss (up to 15 % for Hann, 36 % for boxcar);
    use :func:`dominant_frequency` for an accurate frequency.

    Parameters
    ----------
    x : array_like, shape (n,)
        Signal, unit ``[x]``, sampled every ``dt`` seconds.
    dt : float
        Time step, s.
    window : str, tuple or None, default "hann"
        Window passed to :func:`scipy.signal.get_window`; ``None`` = rectangular.
    detrend : {"mean", "linear", None}, default "mean"
        Trend removed before windowing.  With ``"mean"`` the DC bin is ~0.

    Returns
    -------
    Spectrum
        ``freq`` (Hz, ``n//2 + 1`` bins spaced ``1/(n*dt)``) and ``amplitude`` (``[x]``).
    """
    xs = _as_signal(x)
    dt = _check_dt(dt)
    freq, amp = _scaled_rfft(xs, dt, window, detrend, xs.size)
    return Spectrum(freq=freq, amplitude=amp)


def default_nperseg(n: int) -> int:
    """Default Welch segment length for a record of ``n`` samples.

    The largest power of two not exceeding ``n/4`` (about seven half-overlapping
    segments), but at least 256 samples, and never more than ``n``.
    """
    if n < 1:
        raise ValueError("record is empty")
    quarter = max(n // 4, 1)
    pow2 = 1 << (quarter.bit_length() - 1)
    return int(min(n, max(256, pow2)))


def psd_welch(
    x: ArrayLike,
    dt: float,
    nperseg: int | None = None,
    window: WindowSpec = "hann",
    detrend: Detrend = "mean",
) -> PowerSpectrum:
    """One-sided power spectral density by Welch's method (the arithmetic of
    :func:`scipy.signal.welch` with its defaults, in numpy).

    Segments of ``nperseg`` samples overlapping by ``nperseg // 2`` (the last samples
    that fill no whole segment are left out, as scipy does) are detrended, windowed,
    transformed and averaged with density scaling ``dt / sum(w**2)``, so that
    ``sum(psd) * df`` (Parseval) approximates the variance of the signal, ``[x]**2``.

    Parameters
    ----------
    x : array_like, shape (n,)
        Signal, unit ``[x]``, sampled every ``dt`` seconds.
    dt : float
        Time step, s.
    nperseg : int, optional
        Segment length in samples.  Default: :func:`default_nperseg` ``(n)``, i.e. the
        largest power of two ``<= n/4`` but at least ``min(n, 256)``.
    window : str, tuple or None, default "hann"
        Window of each segment; ``None`` = rectangular.
    detrend : {"mean", "linear", None}, default "mean"
        Trend removed from each segment.

    Returns
    -------
    PowerSpectrum
        ``freq`` (Hz, spacing ``1/(nperseg*dt)``) and ``psd`` (``[x]**2/Hz``).
    """
    xs = _as_signal(x)
    dt = _check_dt(dt)
    n = xs.size
    if nperseg is None:
        nperseg = default_nperseg(n)
    nperseg = int(nperseg)
    if not 1 <= nperseg <= n:
        raise ValueError(f"nperseg must be between 1 and len(x) = {n}, got {nperseg}")
    _detrend_type(detrend)  # checked before any work
    freq, pxx = _welch(xs, dt, nperseg, window, detrend)
    return PowerSpectrum(freq=freq, psd=pxx)


def _welch(
    x: NDArray[np.float64], dt: float, nperseg: int, window: WindowSpec, detrend: Detrend
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The frequencies and the Welch PSD of :func:`psd_welch` (arguments checked there)
    of ``x`` of shape ``(..., n)``: of every row along the last axis at once, one FFT
    call for all the segments of all the rows (the same numbers as row by row)."""
    win = _window(window, nperseg)
    step = nperseg - nperseg // 2  # scipy's default overlap, nperseg // 2 samples
    segments = np.lib.stride_tricks.sliding_window_view(x, nperseg, axis=-1)[..., ::step, :]
    spec = np.fft.rfft(_detrend(segments, detrend) * win, n=nperseg, axis=-1)
    pxx = (np.conjugate(spec) * spec).real * (dt / float(np.sum(win * win)))
    pxx[..., 1 : (-1 if nperseg % 2 == 0 else None)] *= 2.0  # one-sided
    return np.fft.rfftfreq(nperseg, d=dt), pxx.mean(axis=-2)

