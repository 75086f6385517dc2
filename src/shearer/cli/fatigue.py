"""``shearer fatigue RUN_OR_STUDY_DIR --out DIR``: damage and life of the machine's parts
from a run (a ``shearer run`` folder) or every run of a study (``shearer sweep``), with
an optional duty cycle (``--duty FILE``) of several cutting conditions."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..errors import ConfigError
from .app import app, handles_errors, out_console, print_paths, say


class _PartFiles:
    """The part file of each analysed run: ``--parts``, else the shipped one of the run's
    preset, else the shipped one for the run's model (``fatigue.config.choose_parts``),
    made to fit the run's hot spots (``fit_hot_spots``). Which file and why, and every
    note of the fitting, are printed once."""

    def __init__(self, parts: Path | None):
        self.parts = parts
        self.cache: dict = {}
        self.said: set = set()
        self.first = None  # (LoadedConfig, reason) of the first run, for the report

    def _say(self, *parts) -> None:
        line = "".join(p if isinstance(p, str) else p[0] for p in parts)
        if line not in self.said:
            self.said.add(line)
            say(*parts)

    def load(self, preset: str, model: str):
        from ..fatigue.config import load_parts_why

        key = (preset, model)
        if key not in self.cache:
            self.cache[key] = load_parts_why(self.parts, preset=preset, model=model)
        loaded, why = self.cache[key]
        self._say(("parts:", "bold"), f" {loaded.origin} ({why})")
        if self.first is None:
            self.first = (loaded, why)
        return loaded, why

    def for_run(self, ds):
        """The fitted part file (``LoadedConfig``) for the run ``ds``."""
        from ..fatigue.config import fit_hot_spots

        model = str(ds.attrs.get("model", ""))
        if not model and ds.attrs.get("kind") == "record":
            model = "record"
        loaded, why = self.load(str(ds.attrs.get("preset", "")), model)
        fitted, notes = fit_hot_spots(loaded, ds, given=self.parts is not None)
        for n in notes:
            self._say(("note:", "yellow"), f" {n}")
        return fitted


def _print(table, cols) -> None:
    from rich.table import Table

    t = Table(show_edge=False, pad_edge=False)
    for c in cols:
        t.add_column(c)
    for row in table[cols].itertuples(False):
        t.add_row(*[f"{v:.4g}" if isinstance(v, float) else str(v) for v in row])
    out_console.print(t)


@app.command("fatigue")
@handles_errors
def fatigue(
    folder: Annotated[Path, typer.Argument(metavar="RUN_OR_STUDY_DIR",
                                           help="a run folder (result.nc; or hot_spots.nc "
                                                "of `shearer fe transient`) or a study "
                                                "folder (study.zarr)")],
    out: Annotated[Path | None, typer.Option("--out", help="output folder")] = None,
    parts: Annotated[Path | None, typer.Option(
        "--parts", help="part file (TOML, its fatigue section; default: the shipped "
                        "one of the run's preset, else the one for the run's model)")] = None,
    duty: Annotated[Path | None, typer.Option(
        "--duty", help="duty cycle: conditions with shares of the cutting time (TOML)")] = None,
    mean_stress: Annotated[str | None, typer.Option(
        "--mean-stress", help="goodman, walker or none, for every part (default: each "
                              "part's own)")] = None,
    no_plots: Annotated[bool, typer.Option("--no-plots", help="no figures")] = False,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="replace the results of an earlier command in OUT")] = False,
):
    """Rainflow counting, S-N damage (Palmgren-Miner) and life in hours of cutting of the
    tie rods, arm roots, pins, gear teeth and the housing's FE hot spots (of a cugh run or
    a `shearer fe transient --hot-spots K` folder): fatigue.csv, rainflow matrices,
    figures and the report section fatigue.md."""
    if out is None:
        raise ConfigError("--out DIR is required", file="command line", key="--out")
    if mean_stress is not None and mean_stress not in ("goodman", "walker", "none"):
        raise ConfigError(f"must be goodman, walker or none (got {mean_stress!r})",
                          file="command line", key="--mean-stress")
    from ..fatigue.sources import run_file
    from ..fatigue.study import store_path
    from ..results import prepare_output

    folder = Path(folder)
    store = store_path(folder)
    if store is None and run_file(folder) is None:
        from ..fatigue.sources import FE_SENSORS_FILE, check_run_folder

        if (folder / FE_SENSORS_FILE).is_file():
            check_run_folder(folder)  # says what an fe transient folder lacks
        raise ConfigError("neither a run folder (result.nc, or hot_spots.nc of `shearer fe "
                          "transient --hot-spots K`) nor a study folder (study.zarr)",
                          file=str(folder))
    src = (store.parent if store is not None and store.name == "study.zarr" else
           store or folder).resolve()
    dest = Path(out).resolve()
    if dest == src or src in dest.parents or dest in src.parents:
        raise ConfigError("must not be the input folder, inside it or around it (the run's "
                          "own files would be replaced)", file="command line",
                          key=f"--out {out}")
    conds = None
    if duty is not None:
        from ..fatigue.duty_file import load_duty

        conds = load_duty(duty)
    fold = prepare_output(out, "fatigue", overwrite=overwrite)
    try:
        _analyse(Path(out), fold, folder, store, parts, duty, conds, mean_stress, no_plots)
    except ConfigError:
        fold.abandon()
        raise


def _analyse(out, fold, folder, store, parts, duty, conds, mean_stress, no_plots):
    from ..fatigue import report
    from ..results import write_csv

    results, params, extra = [], [], {}
    files = _PartFiles(parts)
    if store is None:
        results = _one_run(folder, files, mean_stress)
    else:
        results, params = _study(store, files, mean_stress)
    loaded, why = files.first
    if conds is not None:
        extra = _duty_runs(conds, duty, store is not None, files, mean_stress)
    if store is None:  # the analysed run named by a condition too: one row, not two
        extra = {i: (results[0] if _same(folder, conds[i], duty) else r)
                 for i, r in extra.items()}
    shown = results + [r for r in extra.values() if r is not results[0]]
    table = report.results_table(shown)
    written = {"table": write_csv(table, out / "fatigue.csv")}
    fat = loaded.settings.fatigue
    mats = report.write_matrices(out, shown, fat.range_bins,
                                 fat.mean_bins)
    figures = []
    if not no_plots:
        from ..fatigue.figures import plot_damage_against, plot_rainflow

        for r in shown:
            figures.append(plot_rainflow(r, out / f"rainflow_{report._safe(r.source)}.png",
                                         fat.range_bins, fat.mean_bins))
    if params:
        st = report.study_table(table[table["run"].isin([r.source for r in results])],
                                params)
        written["study"] = write_csv(st, out / f"damage_vs_{report._safe(params[0])}.csv")
        if not no_plots and pd_numeric(st[params[0]]):
            figures.append(plot_damage_against(st, params[0],
                                               out / f"damage_vs_{report._safe(params[0])}.png"))
    duty_df = None
    if conds is not None:
        duty_df = _combine(conds, results, extra, params)
        written["duty"] = write_csv(duty_df, out / "duty_cycle.csv")
    written["report"] = report.write_section(
        out, table, source=str(folder), parts_origin=f"{loaded.origin} ({why})",
        params=params,
        duty=duty_df, figures=figures)
    fold.finish([*written.values(), *mats, *figures])
    _print(table, ["run", "part", "cycles", "max_range_MPa", "damage", "life_h"])
    if params:
        say(f"fastest wear against {params[0]}:")
        _print(report.worst(table[table["run"].isin([r.source for r in results])], params),
               ["part", params[0], "damage_per_h", "life_h"])
    if duty_df is not None:
        say("duty cycle:")
        _print(duty_df, ["part", "damage_per_h", "life_h"])
    say("results:")
    print_paths({**{k: v for k, v in written.items()},
                 "matrices": out / "rainflow", **{f.stem: f for f in figures}})


def _same(folder: Path, cond, duty) -> bool:
    from ..fatigue.duty_file import resolve_run

    return bool(cond.run) and resolve_run(cond, duty).resolve() == folder.resolve()


def pd_numeric(s) -> bool:
    import pandas as pd

    return bool(pd.api.types.is_numeric_dtype(s))


def _one_run(folder: Path, files: _PartFiles, mean_stress, name: str | None = None):
    from ..fatigue.analysis import run_fatigue
    from ..fatigue.sources import open_run

    ds = open_run(folder)
    loaded = files.for_run(ds)
    return [run_fatigue(ds, loaded.settings, name or folder.name, loaded.origin,
                        mean_stress)]


def _study(store: Path, files: _PartFiles, mean_stress):
    from ..fatigue.analysis import run_fatigue
    from ..fatigue.study import done_runs, rerun

    d, runs = done_runs(store)
    files.load(d.preset or "", d.model)  # no part file: refused before any run is redone
    params = list(d.param_names)
    results = []
    say(f"computing the {len(runs)} done runs of the study again (a store keeps no forces)")
    for r in runs:
        label = ",".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                         for k, v in r.params.items()) or r.run_id
        ds, same = rerun(d, r, store)
        if not same:
            say(("warning:", "yellow"), f" run {label}: computed again, its statistics differ "
                "from those the study stored (the code or data changed since): the damage "
                "is of today's model")
        loaded = files.for_run(ds)
        res = run_fatigue(ds, loaded.settings, label, loaded.origin, mean_stress)
        cond = {**res.condition, **r.params, "reproduced": same}
        results.append(type(res)(res.source, res.model, cond, res.parts))
    return results, params


def _duty_runs(conds, duty, is_study, files, mean_stress) -> dict:
    """Results of the conditions that name a run folder."""
    from ..fatigue.duty_file import resolve_run
    from ..fatigue.sources import run_file

    out = {}
    for i, c in enumerate(conds):
        if c.run:
            folder = resolve_run(c, duty)
            if run_file(folder) is None:
                raise ConfigError(f"no run (result.nc) in {folder}", file=str(duty),
                                  key=f"condition[{i}].run")
            out[i] = _one_run(folder, files, mean_stress, name=c.name or folder.name)[0]
        elif not is_study:
            raise ConfigError("params picks a run of a study: analyse a study folder, or "
                              "give run = FOLDER", file=str(duty), key=f"condition[{i}]")
    return out


def _combine(conds, results, extra, params):
    import pandas as pd

    from ..fatigue.duty_cycle import combine, life
    from ..fatigue.duty_file import matches

    rates, shares = [], []
    for i, c in enumerate(conds):
        if i in extra:
            r = extra[i]
        else:
            hit = [r for r in results if matches(c, {k: r.condition.get(k) for k in params})]
            if len(hit) != 1:
                raise ConfigError(f"{len(hit)} runs of the study have {c.params} (need one)",
                                  key=f"condition[{i}].params", file="duty file")
            r = hit[0]
        rates.append({p.name: p.damage_per_h for p in r.parts})
        shares.append(c.share)
    try:
        total = combine(rates, shares)
    except KeyError as exc:
        raise ConfigError(f"part {exc} is not loaded by every condition's run (conditions "
                          "of one model only)", file="duty file", key="condition") from None
    rows = [{"part": p, **{f"share_{(c.name or i)}": c.share * rates[i][p]
                           for i, c in enumerate(conds)},
             "damage_per_h": d, "life_h": life(d)} for p, d in total.items()]
    return pd.DataFrame(rows)
