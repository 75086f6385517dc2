"""Helpers shared by the multi-DOF machine models: steady-window summary and modes."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis import (
    dominant_frequencies,
    mean_abs,
    peak_to_peak,
    rms,
    welch_peak_frequencies,
)

#: windows of at least this many samples have their spectra computed in two threads, a
#: half of the DOFs each (numpy's FFT releases the GIL; the numbers are the same)
THREADED_SAMPLES = 20_000
#: band of ``welch_hz``, Hz: the machine's structural modes and drum-load lines (000 Table
#: 6 and 001 Table 7 report 8-18 Hz), below the local contact modes of the pins and
#: shoes (300-400 Hz), which the 0.1 ms step does not resolve to a converged frequency
#: (vertical-pitch eta_y3: 381.6 Hz at dt, 391.0 Hz at dt/2)
WELCH_BAND = (0.5, 100.0)


def _row_stats(x: np.ndarray) -> dict[str, list[float]]:
    """mean, mean_abs, rms and p2p of every row of ``x`` (DOF x samples): the functions
    of :func:`shearer.analysis.summary_stats` on each contiguous row, the same numbers."""
    if not np.all(np.isfinite(x)):
        raise ValueError("x contains NaN or infinite values")
    return {"mean": [float(np.mean(r)) for r in x], "mean_abs": [mean_abs(r) for r in x],
            "rms": [rms(r) for r in x], "p2p": [peak_to_peak(r) for r in x]}


def _frequencies(a: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``dominant_hz`` (above 0.5 Hz) and ``welch_hz`` (in :data:`WELCH_BAND`) of every
    row of ``a``, each with one FFT call for all the rows."""
    return (dominant_frequencies(a, dt, fmin=0.5),
            welch_peak_frequencies(a, dt, *WELCH_BAND))


def steady_summary(sol, names, units, steady_start: float) -> pd.DataFrame:
    """One row per DOF over ``t >= steady_start``: statistics of the displacement (with
    ``avg_vibration = mean |q - mean(q)|``, the "average vibration displacement" of
    000 Fig. 9 / 001 Fig. 8), and the dominant frequency (``dominant_hz``: the peak of the
    window's amplitude spectrum, above 0.5 Hz; ``welch_hz``: the peak of its smoothed
    Welch PSD in :data:`WELCH_BAND`, :func:`shearer.analysis.welch_peak_frequency`), mean
    and rms of the acceleration.

    The statistics of each DOF are those of :func:`shearer.analysis.summary_stats` and
    :func:`shearer.analysis.welch_peak_frequency` on its column; they are computed on the
    window transposed once to DOF x samples (contiguous rows), the spectra of all the
    DOFs with one detrend, window and FFT call (:func:`shearer.analysis.
    dominant_frequencies`, :func:`shearer.analysis.welch_peak_frequencies`), the same
    numbers as DOF by DOF."""
    m = sol.t >= steady_start
    dt = float(sol.t[1] - sol.t[0])
    n = len(names)
    a = np.ascontiguousarray(np.asarray(sol.a[m, :n], dtype=float).T)
    acc = _row_stats(a)  # (checks the accelerations first, as summary_stats did)
    if n > 1 and a.shape[1] >= THREADED_SAMPLES:
        from concurrent.futures import ThreadPoolExecutor

        half = (n + 1) // 2
        with ThreadPoolExecutor(2) as pool:
            parts = list(pool.map(lambda rows: _frequencies(rows, dt), (a[:half], a[half:])))
        dom = np.concatenate([parts[0][0], parts[1][0]])
        welch = np.concatenate([parts[0][1], parts[1][1]])
    else:
        dom, welch = _frequencies(a, dt)
    q = np.ascontiguousarray(np.asarray(sol.q[m, :n], dtype=float).T)
    st = _row_stats(q)
    avg = [float(np.mean(np.abs(r - r.mean()))) for r in q]
    return pd.DataFrame({
        "dof": list(names), "unit": list(units), "mean": st["mean"],
        "mean_abs": st["mean_abs"], "rms": st["rms"], "p2p": st["p2p"],
        "avg_vibration": avg, "dominant_hz": [float(v) for v in dom],
        "welch_hz": [float(v) for v in welch], "acc_mean": acc["mean"],
        "acc_rms": acc["rms"]})


def modal_shares(M: np.ndarray, K: np.ndarray):
    """Natural frequencies (Hz), mass-normalised mode shapes (columns) and the share of each
    DOF in each mode's kinetic energy (DOF x mode, diagonal-mass estimate)."""
    import scipy.linalg as sl

    w2, V = sl.eigh(K, M)
    f = np.sqrt(np.abs(w2)) / (2 * np.pi)
    E = V**2 * np.diag(M)[:, None]
    E /= E.sum(axis=0)
    return f, V, E


def modes_table(M: np.ndarray, K: np.ndarray, names) -> pd.DataFrame:
    """Natural frequencies (Hz), the DOF with the largest kinetic-energy share, and the
    mass-normalised mode shapes."""
    f, V, E = modal_shares(M, K)
    rows = []
    for k in range(f.size):
        j = int(np.argmax(E[:, k]))
        rows.append({"mode": k + 1, "frequency_hz": f[k], "dof": names[j], "share": E[j, k],
                     **{f"phi_{d}": V[i, k] for i, d in enumerate(names)}})
    return pd.DataFrame(rows)
