"""Spectral analysis and summary statistics of uniformly sampled response signals.

Every dynamic model of the toolkit produces time histories sampled with a constant
time step ``dt`` (s).  The functions here turn such a history into spectra, a dominant
frequency and a handful of scalar statistics, and select the steady part of a record.

The code lives in three modules, every name re-exported here (``from
shearer.analysis.signal import dominant_frequency`` keeps working):

* :mod:`shearer.analysis.spectra` -- :class:`Spectrum`, :class:`PowerSpectrum`,
  :func:`amplitude_spectrum`, :func:`psd_welch`, :func:`default_nperseg`, the window
  and detrend helpers (numpy for the Hann window and the mean; scipy.signal imported
  only for another window or a linear trend);
* :mod:`shearer.analysis.peaks` -- :func:`dominant_frequency`,
  :func:`welch_peak_frequency`;
* :mod:`shearer.analysis.statistics` -- :func:`rms`, :func:`mean_abs`,
  :func:`peak_to_peak`, :func:`summary_stats`, :func:`steady_window`.

Conventions
-----------
* Signals are 1-D arrays ``x[i] = x(t0 + i*dt)``; ``dt`` is in seconds, frequencies are
  in hertz.  The unit of ``x`` is arbitrary (m, m/s, N, ...) and is written ``[x]``.
* Windows are anything :func:`scipy.signal.get_window` accepts (``"hann"``,
  ``("kaiser", 8.0)``, ...), or ``None`` / ``"boxcar"`` for a rectangular window.  The
  periodic ("DFT-even") form of the window is used, as is usual for spectral analysis.
"""

from __future__ import annotations

from . import peaks as _peaks
from . import spectra as _spectra
from . import statistics as _statistics
from .peaks import (  # noqa: F401 (re-exported)
    PeakMethod,
    _grandke_offset,
    _NoOscillationError,
    _parabolic_offset,
    dominant_frequencies,
    dominant_frequency,
    welch_peak_frequencies,
    welch_peak_frequency,
)
from .spectra import (  # noqa: F401 (re-exported)
    _DETREND_TYPES,
    Detrend,
    PowerSpectrum,
    Spectrum,
    WindowSpec,
    _as_signal,
    _check_dt,
    _detrend,
    _detrend_type,
    _is_hann,
    _OneSided,
    _readonly,
    _scaled_rfft,
    _window,
    amplitude_spectrum,
    default_nperseg,
    hann,
    psd_welch,
)
from .statistics import (  # noqa: F401 (re-exported)
    mean_abs,
    peak_to_peak,
    rms,
    steady_window,
    summary_stats,
)

__all__ = [*_spectra.__all__, *_peaks.__all__, *_statistics.__all__]
