"""Report sections of a study folder (``study.zarr``, ``summary.csv``; docs/studies.md):
the study definition, the base configuration with provenance, the run table, and each
statistic plotted against each varied parameter (one trace per DOF)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from ..errors import ConfigError
from .page import Page, esc, frame_table, numbers, table
from .run import config_section, png_section

_NOT_STATS = {"run_index", "run_id", "status", "error", "dof", "unit", "seed"}


def _study_attrs(store: Path) -> dict:
    import zarr

    try:
        return dict(zarr.open_group(str(store), mode="r").attrs)
    except Exception as exc:  # noqa: BLE001 - any unreadable store is bad input
        raise ConfigError(f"cannot open as a study store ({type(exc).__name__}: {exc})",
                          file=str(store)) from None


def _summary(folder: Path) -> pd.DataFrame:
    for name, reader in (("summary.parquet", pd.read_parquet), ("summary.csv", pd.read_csv)):
        p = folder / name
        if p.exists():
            try:
                return reader(p)
            except Exception as exc:  # noqa: BLE001
                raise ConfigError(f"cannot read the study table ({exc})", file=str(p)) from None
    raise ConfigError("no summary.csv or summary.parquet next to study.zarr", file=str(folder))


def study_sections(page: Page, folder: Path, title: str, root: Path | None = None) -> None:
    """All sections of one study folder; ``root`` is the report's folder."""
    folder = Path(folder)
    store = folder / "study.zarr"
    attrs = _study_attrs(store)
    df = _summary(folder)
    try:
        definition = json.loads(attrs.get("study_definition", "{}"))
    except json.JSONDecodeError as exc:
        raise ConfigError(f"study_definition is not JSON ({exc})", file=str(store),
                          key="study_definition") from None
    variables = definition.get("variables", [])
    params = [v["name"] for v in variables if isinstance(v, dict) and v.get("name") in df]
    stats = [c for c in df.columns if c not in _NOT_STATS and c not in params
             and pd.api.types.is_numeric_dtype(df[c])]
    page.heading(title, 2)
    info = definition.get("study", {})
    page.raw(table(["attribute", "value"], [
        ["model", attrs.get("model", "")],
        ["configuration", attrs.get("config_origin", "") or attrs.get("preset", "")],
        ["kind", info.get("kind", "")], ["created", attrs.get("created", "")],
        ["software", f"shearer-dynamics {attrs.get('shearer_version', '')}"],
        ["runs", attrs.get("n_runs", "")]]))
    page.heading("Varied parameters", 3)
    page.raw(table(["name", "key", "unit", "values"],
                   ([v.get("name"), v.get("key"), v.get("unit"),
                     ", ".join(f"{x:g}" if isinstance(x, int | float) else str(x)
                               for x in v.get("values", [])) or
                     f"{v.get('low')} .. {v.get('high')}"]
                    for v in variables if isinstance(v, dict))))
    base = definition.get("base", {})
    if base:
        page.text("Base overrides: " + ", ".join(f"{k} = {v}" for k, v in base.items()))
    config_section(page, attrs, str(store))
    runs = df.drop_duplicates("run_index") if "run_index" in df else df
    status = runs["status"].value_counts().to_dict() if "status" in runs else {}
    page.heading("Runs", 3)
    page.text(", ".join(f"{n} {s}" for s, n in status.items()) or f"{len(runs)} runs")
    cols = [c for c in ("run_index", "run_id", *params, "seed", "status", "error") if c in runs]
    page.raw('<div class="scroll">' + frame_table(runs[cols]) + "</div>")
    page.heading("Statistics against the varied parameters", 3)
    done = df[df["status"] == "done"] if "status" in df else df
    if not params or done.empty:
        page.text("Nothing to plot: no varied parameter with finished runs.")
    mode = "lines+markers" if info.get("kind") == "single" else "markers"
    for p in params:
        for s in stats:
            traces = []
            for dof, sel in done.groupby("dof", sort=False) if "dof" in done else [("", done)]:
                sel = sel[sel[p].notna()].sort_values(p)
                if sel.empty:
                    continue
                traces.append({"type": "scatter", "mode": mode, "name": str(dof),
                               "x": numbers(sel[p].to_numpy(float)),
                               "y": numbers(sel[s].to_numpy(float), 5), "marker": {"size": 5}})
            if traces:
                page.figure(traces, {"title": {"text": f"{s} against {p}"},
                                     "xaxis": {"title": {"text": p}},
                                     "yaxis": {"title": {"text": s}}},
                            caption=f"{s} (steady window) of each DOF against {p}")
    page.raw(f"<p>Study store: <code>{esc(store.name)}</code>.</p>")
    png_section(page, folder, Path(root or folder))
