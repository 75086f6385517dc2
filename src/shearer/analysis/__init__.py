"""Post-processing of simulated response signals: spectra, statistics, transients.

All signals are 1-D arrays sampled uniformly with time step ``dt`` in seconds;
frequencies are in hertz.
"""

from .peaks import (
    dominant_frequencies,
    dominant_frequency,
    welch_peak_frequencies,
    welch_peak_frequency,
)
from .spectra import PowerSpectrum, Spectrum, amplitude_spectrum, default_nperseg, psd_welch
from .statistics import mean_abs, peak_to_peak, rms, steady_window, summary_stats
from .transient import steady_period, steady_reference, transient_duration

__all__ = [
    "PowerSpectrum",
    "Spectrum",
    "amplitude_spectrum",
    "default_nperseg",
    "dominant_frequencies",
    "dominant_frequency",
    "mean_abs",
    "peak_to_peak",
    "psd_welch",
    "rms",
    "steady_period",
    "steady_reference",
    "steady_window",
    "summary_stats",
    "transient_duration",
    "welch_peak_frequencies",
    "welch_peak_frequency",
]
