"""Figures of a traction-swing run: displacements (000 Fig. 6), accelerations (Fig. 7),
spectra of the front arm and walking unit accelerations (Fig. 8)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr

from ..analysis import amplitude_spectrum


def _grid(ds, var, path, title):
    dofs = list(ds.dof.values)
    fig, axes = plt.subplots(5, 3, figsize=(13, 11), sharex=True)
    t = ds.time.values
    step = max(1, t.size // 4000)
    for ax, d in zip(axes.flat, dofs, strict=False):
        y = ds[var].sel(dof=d).values
        ax.plot(t[::step], y[::step], lw=0.6)
        ax.set_title(f"{d} ({ds.unit.sel(dof=d).item()})", fontsize=8)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(dofs):]:
        ax.axis("off")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


def plot_run(ds: xr.Dataset, out: Path, steady_start: float,
             spectra: tuple[str, str] = ("gamma2", "x4")) -> dict[str, Path]:
    out = Path(out)
    paths = {
        "displacements": _grid(ds, "displacement", out / "displacements.png",
                               "Vibration displacements and swings (000 Fig. 6)"),
        "accelerations": _grid(ds, "acceleration", out / "accelerations.png",
                               "Vibration accelerations (000 Fig. 7)"),
    }
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
    sel = ds.time.values >= steady_start
    dt = float(ds.time.values[1] - ds.time.values[0])
    for ax, d in zip(axes, spectra, strict=True):
        sp = amplitude_spectrum(ds.acceleration.sel(dof=d).values[sel], dt)
        keep = sp.freq <= 60
        ax.plot(sp.freq[keep], sp.amplitude[keep], lw=0.8)
        ax.set_xlabel("frequency (Hz)")
        ax.set_title(f"spectrum of {d} acceleration", fontsize=9)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    paths["spectra"] = out / "spectra.png"
    fig.savefig(paths["spectra"], dpi=100)
    plt.close(fig)
    return paths
