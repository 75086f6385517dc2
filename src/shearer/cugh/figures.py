"""Figures and tables of a ``shearer run cugh`` result (functions of the result, never
inside the chain): sensor accelerations (004 Fig. 14-15 style), their PSD with 004's
dominant frequencies, our housing modes and the mesh harmonics marked (004 Fig. 16, 18),
the forces on the housing's holes, the hot spots' stress histories, and the tables
``dominant_frequencies.csv``, ``housing_modes.csv`` and ``hot_spots.csv``."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..plots import save_figure  # noqa: E402

#: 004's dominant PSD frequencies, Hz (given: 004 Section 4.3.1)
DOMINANT_004 = (950.0, 1250.0, 1400.0)
#: relative distance within which a peak counts as a mode or an excitation (assumed: 5 %,
#: the band of shearer.fe.resonance.classify_peaks)
PEAK_BAND = 0.05


def dominant_table(ds) -> pd.DataFrame:
    """Each of our PSD peaks (``source = ours``, per sensor) and each of 004's 950, 1250,
    1400 Hz (``source = 004``): the nearest housing mode and the nearest mesh excitation
    (004 Table 5, harmonics and combinations; :func:`shearer.fe.resonance.classify_peaks`),
    and which of the two lies within 5 %."""
    from ..fe.resonance import classify_peaks

    fn = ds.natural_frequency.values
    rows = []
    for s in ds.sensor.values:
        peaks = [float(p) for p in ds.dominant_frequency.sel(sensor=s).values
                 if np.isfinite(p)]
        for rank, r in enumerate(classify_peaks(peaks, fn, PEAK_BAND), start=1):
            rows.append({"source": "ours", "sensor": str(s), "rank": rank, **r})
    for r in classify_peaks(list(DOMINANT_004), fn, PEAK_BAND):
        rows.append({"source": "004", "sensor": "", "rank": 0, **r})
    df = pd.DataFrame(rows)
    df["kind"] = np.select([df["mode"] & df["mesh_harmonic"], df["mode"],
                            df["mesh_harmonic"]],
                           ["mode and mesh harmonic", "housing mode", "mesh harmonic"],
                           "neither")
    return df


def acceleration_figure(ds, path: Path, steady_start: float) -> Path:
    fig, axes = plt.subplots(len(ds.sensor), 1, figsize=(10, 6), sharex=True)
    t = ds.time.values
    for ax, s in zip(np.atleast_1d(axes), ds.sensor.values, strict=True):
        for d in ("x", "z"):
            a = ds.acceleration.sel(dof=f"{s}_{d}").values
            ax.plot(t, a, lw=0.4, label=f"{d}, peak "
                    f"{float(ds.peak_acceleration.sel(sensor=s, direction=d)):.3g} m/s^2")
        ax.axvline(steady_start, color="0.6", lw=0.8, ls="--")
        ax.set_title(f"acceleration at the {s} sensor (004 Fig. 13-15 style)", fontsize=9)
        ax.set_ylabel("m/s^2")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    np.atleast_1d(axes)[-1].set_xlabel("time (s)")
    return save_figure(fig, path)


def psd_figure(ds, path: Path) -> Path:
    from ..fe.resonance import excitations

    exc = excitations()
    fig, axes = plt.subplots(len(ds.sensor), 1, figsize=(10, 7), sharex=True)
    f = ds.frequency.values
    fn = [x for x in ds.natural_frequency.values if x > 0]
    for ax, s in zip(np.atleast_1d(axes), ds.sensor.values, strict=True):
        p = ds.acceleration_psd.sel(sensor=s, direction="z").values
        ax.semilogy(f[1:], p[1:], lw=0.7, color="k", label="ours, z")
        for x in fn:
            ax.axvline(x, color="tab:blue", lw=0.5, alpha=0.5)
        for label in ("fz1", "2fz1", "3fz1", "fz2", "2fz2", "3fz2", "2fz2+2fm1", "fm1", "2fm1"):
            ax.axvline(exc[label], color="tab:green", lw=0.8, ls=":")
            ax.text(exc[label], 0.98, label, fontsize=6, rotation=90, va="top",
                    color="tab:green", transform=ax.get_xaxis_transform())
        for x in DOMINANT_004:
            ax.axvline(x, color="tab:red", lw=1.0, ls="--")
        for x in ds.dominant_frequency.sel(sensor=s).values:
            if np.isfinite(x):
                ax.plot([x], [np.interp(x, f, p)], "v", color="tab:orange")
        shown = (f > 0) & (f <= 3000.0)
        top = float(p[shown].max()) if shown.any() else 1.0
        ax.set_xlim(0, min(3000.0, f[-1]))
        ax.set_ylim(max(float(p[shown].min()), 1e-9 * top) if shown.any() else None,
                    3 * top)
        ax.set_ylabel("(m/s^2)^2/Hz")
        ax.set_title(f"PSD of the vertical acceleration, {s} sensor (004 Fig. 16); blue: "
                     "housing modes, green: mesh harmonics (004 Table 5), red: 004's "
                     "peaks, orange: ours", fontsize=8)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("frequency (Hz)")
    return save_figure(fig, path)


def hole_force_figure(ds, path: Path) -> Path:
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharex=True)
    t = ds.time.values
    for ax, d in zip(axes, ("x", "z"), strict=True):
        for h in ds.hole.values:
            ax.plot(t, ds.hole_force.sel(hole=h, direction=d).values / 1e3, lw=0.4,
                    label=str(h))
        ax.set_title(f"force on the housing's holes, {d}, relative to t = 0", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("kN")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    return save_figure(fig, path)


def hot_spot_table(ds, steady_start: float) -> pd.DataFrame:
    """One row per hot spot: where (m), the critical plane's normal, the instant of its
    peak von Mises, and over the steady window the largest |von Mises| and the range of
    the critical-plane normal stress (MPa)."""
    sel = ds.time.values >= steady_start - 1e-12  # as shearer.fatigue.sources.steady_slice
    rows = []
    for h in ds.hot_spot.values:
        loc = ds.hot_spot_location.sel(hot_spot=h).values
        n = ds.hot_spot_normal.sel(hot_spot=h).values
        sn = ds.hot_spot_stress.sel(hot_spot=h).values[sel]
        vm = np.abs(ds.hot_spot_signed_von_mises.sel(hot_spot=h).values[sel])
        rows.append({"hot_spot": str(h), "x_m": loc[0], "y_m": loc[1], "z_m": loc[2],
                     "normal_x": n[0], "normal_y": n[1], "normal_z": n[2],
                     "peak_time_s": float(ds.hot_spot_peak_time.sel(hot_spot=h)),
                     "max_von_mises_MPa": float(vm.max()) / 1e6,
                     "normal_stress_range_MPa": float(np.ptp(sn)) / 1e6})
    return pd.DataFrame(rows)


def hot_spot_figure(ds, path: Path, steady_start: float) -> Path:
    fig, ax = plt.subplots(figsize=(10, 4))
    t = ds.time.values
    for h in ds.hot_spot.values:
        x, y, z = ds.hot_spot_location.sel(hot_spot=h).values
        ax.plot(t, ds.hot_spot_stress.sel(hot_spot=h).values / 1e6, lw=0.4,
                label=f"{h} ({x:.2f}, {y:.2f}, {z:.2f}) m")
    ax.axvline(steady_start, color="0.6", lw=0.8, ls="--")
    ax.set_title("critical-plane normal stress at the housing's hot spots, relative to "
                 "t = 0 (counted by shearer fatigue)", fontsize=9)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("MPa")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    return save_figure(fig, path)


def plot_cugh(result, out: Path, steady_start: float) -> dict[str, Path]:
    from ..results import write_csv

    ds = result.dataset
    out = Path(out)
    modes = pd.DataFrame({"mode": ds.mode.values,
                          "frequency_hz": ds.natural_frequency.values})
    return {"dominant_frequencies": write_csv(dominant_table(ds),
                                              out / "dominant_frequencies.csv"),
            "housing_modes": write_csv(modes, out / "housing_modes.csv"),
            "acceleration": acceleration_figure(ds, out / "acceleration.png", steady_start),
            "psd": psd_figure(ds, out / "psd.png"),
            "hole_forces": hole_force_figure(ds, out / "hole_forces.png"),
            **({"hot_spots_table": write_csv(hot_spot_table(ds, steady_start),
                                             out / "hot_spots.csv"),
                "hot_spots": hot_spot_figure(ds, out / "hot_spots.png", steady_start)}
               if "hot_spot_stress" in ds else {})}
