"""Figures of any model's run (a Dataset of :func:`shearer.models.pipeline.dataset`):
displacements and accelerations of every DOF (000 Fig. 6-7, 001 Fig. 5-6 for the machine
models) and the acceleration spectra of the model's chosen DOFs (000 Fig. 8).

Drawn for speed (a 13-DOF run's three figures in well under a second): Figure objects
on the Agg canvas without pyplot, each trace as its min-max envelope at the pixel
resolution of its panel (:func:`shearer.plots.envelopes`, :func:`shearer.plots.pixel_buckets`:
two points per pixel column, every peak kept; all DOFs in one pass over the matrix),
fixed margins in inches instead of ``tight_layout`` (which lays every tick label out
twice), titles at a fixed height (no search for overlapping tick labels) and PNG files
at zlib level 1 (:data:`shearer.plots.PNG_COMPRESS_LEVEL`)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

from . import draw_figures, envelopes, figure, pixel_buckets, save_figure

_WHAT = {"displacement": "", "velocity": "/s", "acceleration": "/s^2"}


def fixed_margins(fig, left=0.7, right=0.2, bottom=0.5, top=0.3, wspace=0.75,
                  hspace=0.5, nrow=1, ncol=1) -> None:
    """Subplot margins and gaps in inches (the layout ``tight_layout`` finds for these
    figures, without its cost)."""
    w, h = fig.get_size_inches()
    aw = (w - left - right - (ncol - 1) * wspace) / ncol
    ah = (h - top - bottom - (nrow - 1) * hspace) / nrow
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h,
                        top=1 - top / h, wspace=wspace / max(aw, 1e-3),
                        hspace=hspace / max(ah, 1e-3))


def time_figure(ds: xr.Dataset, var: str = "displacement", dofs=None, title: str = "",
                fig=None):
    """One panel per DOF of ``var`` against time (each trace its min-max envelope at the
    panel's pixel resolution)."""
    dofs = list(ds.dof.values) if dofs is None else list(dofs)
    ncol = 1 if len(dofs) == 1 else (2 if len(dofs) <= 4 else 3)
    nrow = math.ceil(len(dofs) / ncol)
    if fig is None:
        fig = figure((4.3 * ncol + 0.5, 2.0 * nrow + 0.8))
    fixed_margins(fig, top=0.75 if title else 0.35, nrow=nrow, ncol=ncol)
    axes = fig.subplots(nrow, ncol, sharex=True, squeeze=False)
    t = ds.time.values
    names = [str(d) for d in ds.dof.values]
    units = [str(u) for u in ds.unit.values] if "unit" in ds.coords else [""] * len(names)
    cols = [names.index(str(d)) for d in dofs]
    values = ds[var].transpose("time", "dof").values
    traces = envelopes(t, values[:, cols] if cols != list(range(len(names))) else values,
                       pixel_buckets(axes[0, 0]))
    for ax, d, j, trace in zip(axes.flat, dofs, cols, traces, strict=False):
        ax.plot(*trace, lw=0.6)
        label = f"{d} ({units[j]}{_WHAT.get(var, '')})" if units[j] else str(d)
        ax.set_title(label, fontsize=8, y=1.0)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(dofs):]:
        ax.axis("off")
    for c in range(min(ncol, len(dofs))):  # the lowest panel of each column: time labels
        ax = axes.flat[c + ncol * ((len(dofs) - 1 - c) // ncol)]
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel("time (s)")
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def spectrum_figure(ds: xr.Dataset, dof: str, var: str = "acceleration",
                    steady_start: float = 0.0, fmax: float = 60.0, fig=None, ax=None):
    """Amplitude spectrum of ``var`` of ``dof`` over ``t >= steady_start``."""
    from ..analysis import amplitude_spectrum

    if fig is None and ax is None:
        fig = figure((6, 3.8))
        fixed_margins(fig, left=0.9, bottom=0.55, top=0.35)
    if ax is None:
        ax = fig.subplots()
    t = ds.time.values
    start = steady_start if np.isfinite(steady_start) else 0.0
    sel = t >= start
    sp = amplitude_spectrum(ds[var].sel(dof=dof).values[sel], float(t[1] - t[0]))
    keep = sp.freq <= fmax
    ax.plot(sp.freq[keep], sp.amplitude[keep], lw=0.8)
    ax.set_xlabel("frequency (Hz)")
    unit = str(ds.unit.sel(dof=dof).item()) if "unit" in ds.coords else ""
    ax.set_ylabel(f"amplitude ({unit}{_WHAT.get(var, '')})" if unit else "amplitude")
    ax.set_title(f"spectrum of {dof} {var}", fontsize=9, y=1.0)
    ax.grid(alpha=0.3)
    return ax.figure


def plot_run(ds: xr.Dataset, out: Path, steady_start: float, spectra=(),
             paper: str = "") -> dict[str, Path]:
    """displacements.png, accelerations.png and spectra.png of a run (inside
    :func:`shearer.plots.forked_figures`, the displacements drawn by a second process)."""
    out = Path(out)
    cite = {"000": (" (000 Fig. 6)", " (000 Fig. 7)"),
            "001": (" (001 Fig. 5)", " (001 Fig. 6)")}.get(paper, ("", ""))
    spectra = list(spectra)

    def history(var: str, title: str, path: Path):
        return lambda: save_figure(time_figure(ds, var, title=title), path)

    def spectra_figure():
        fig = figure((6 * len(spectra), 3.8))
        fixed_margins(fig, left=0.9, bottom=0.55, top=0.35, wspace=1.0, ncol=len(spectra))
        for ax, d in zip(fig.subplots(1, len(spectra), squeeze=False)[0], spectra,
                         strict=True):
            spectrum_figure(ds, d, "acceleration", steady_start, ax=ax)
        save_figure(fig, out / "spectra.png")

    jobs = [("displacements", out / "displacements.png",
             history("displacement", "Vibration displacements" + cite[0],
                     out / "displacements.png")),
            ("accelerations", out / "accelerations.png",
             history("acceleration", "Vibration accelerations" + cite[1],
                     out / "accelerations.png"))]
    if spectra:
        jobs.append(("spectra", out / "spectra.png", spectra_figure))
    return draw_figures(jobs)
