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

#: windows of at least this many samples have the statistics of their DOFs computed in
#: two threads (numpy's FFT releases the GIL; the numbers are the same)
THREADED_SAMPLES = 20_000
#: band of ``welch_hz``, Hz: the machine's structural modes and drum-load lines (000 Table
#: 6 and 001 Table 7 report 8-18 Hz), below the local contact modes of the pins and
#: shoes (300-400 Hz), which the 0.1 ms step does not resolve to a converged frequency
#: (vertical-pitch eta_y3: 381.6 Hz at dt, 391.0 Hz at dt/2)
WELCH_BAND = (0.5, 100.0)


def _stats(x: np.ndarray) -> tuple[float, float, float, float]:
    """mean, mean_abs, rms and p2p of :func:`shearer.analysis.summary_stats` (the same
    functions, the same numbers) of a contiguous finite record."""
    return float(np.mean(x)), mean_abs(x), rms(x), peak_to_peak(x)


def steady_summary(sol, names, units, steady_start: float) -> pd.DataFrame:
    """One row per DOF over ``t >= steady_start``: statistics of the displacement (with
    ``avg_vibration = mean |q - mean(q)|``, the "average vibration displacement" of
    000 Fig. 9 / 001 Fig. 8), and the dominant frequency (``dominant_hz``: the peak of the
    window's amplitude spectrum, above 0.5 Hz; ``welch_hz``: the peak of its smoothed
    Welch PSD in :data:`WELCH_BAND`, :func:`shearer.analysis.welch_peak_frequency`), mean
    and rms of the acceleration.

    The numbers are those of :func:`shearer.analysis.summary_stats` and
    :func:`shearer.analysis.welch_peak_frequency` on each DOF's column; the spectra by
    :func:`shearer.analysis.dominant_frequencies` and
    :func:`shearer.analysis.welch_peak_frequencies` (the same numbers, the Hann windows
    computed once), one DOF at a time: a call for all the DOFs at once needs about 200 MB
    of fresh memory for a 20 s run, whose page faults cost more (0.4-0.7 s of system
    time in a fresh process) than the calls it saves."""
    m = sol.t >= steady_start
    dt = float(sol.t[1] - sol.t[0])

    def dof_of(i):
        a = np.ascontiguousarray(sol.a[m, i], dtype=float)
        if not np.all(np.isfinite(a)):
            raise ValueError("x contains NaN or infinite values")
        rows = a[None, :]
        acc = (*_stats(a), float(dominant_frequencies(rows, dt, fmin=0.5)[0]),
               float(welch_peak_frequencies(rows, dt, *WELCH_BAND)[0]))
        q = np.ascontiguousarray(sol.q[m, i], dtype=float)
        if not np.all(np.isfinite(q)):
            raise ValueError("x contains NaN or infinite values")
        return (*_stats(q), float(np.mean(np.abs(q - q.mean()))), *acc)

    if len(names) > 1 and np.count_nonzero(m) >= THREADED_SAMPLES:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(2) as pool:
            rows = list(pool.map(dof_of, range(len(names))))
    else:
        rows = [dof_of(i) for i in range(len(names))]
    cols = ("mean", "mean_abs", "rms", "p2p", "avg_vibration", "acc_mean", "acc_mean_abs",
            "acc_rms", "acc_p2p", "dominant_hz", "welch_hz")
    table = dict(zip(cols, zip(*rows, strict=True), strict=True)) if rows else {
        c: () for c in cols}
    return pd.DataFrame({
        "dof": list(names), "unit": list(units),
        **{c: list(table[c]) for c in ("mean", "mean_abs", "rms", "p2p", "avg_vibration",
                                       "dominant_hz", "welch_hz", "acc_mean", "acc_rms")}})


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
