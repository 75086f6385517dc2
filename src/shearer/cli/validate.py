"""``shearer report DIR`` and ``shearer validate``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table
from rich.text import Text

from ..errors import ConfigError
from .app import app, err_console, handles_errors, out_console, plain, say, write_report


@app.command("report")
@handles_errors
def report_cmd(
    folder: Annotated[Path, typer.Argument(help="run folder (result.nc), study folder "
                                                "(study.zarr), or a folder of them")],
):
    """Write FOLDER/report.html: one self-contained, interactive HTML report (offline)."""
    from ..results import add_to_manifest

    path = write_report(folder)
    add_to_manifest(folder, [path])  # a later --overwrite of the run clears it too
    say(f"  report {path}")


@app.command("validate")
@handles_errors
def validate_cmd(
    out: Annotated[Path | None, typer.Option("--out", help="write validation.html and "
                                                           "validation.csv here")] = None,
    cases: Annotated[list[Path] | None, typer.Option(
        "--cases", help="case table(s) (CSV, docs/validation.md); default: the shipped "
                        "src/shearer/validation/data/*.csv")] = None,
    duration: Annotated[float | None, typer.Option(
        help="simulated time of the machine-model runs, s (default: the preset's 20 s)")] = None,
    config: Annotated[Path | None, typer.Option(
        "--config", help="configuration file (TOML, usually extending mg500-1130wd, e.g. "
                         "a calibrated.toml) for the drum loads and the machine models "
                         "instead of the preset; the other models keep theirs")] = None,
    seeds: Annotated[int, typer.Option(
        "--seeds", help="machine models: the mean of every statistic over this many load "
                        "seeds (the configured seed and the next ones); default 1")] = 1,
):
    """Published numbers of the papers against ours; exits 0 when every case passes, 1
    otherwise."""
    from ..validation import consistency_table, read_cases, run_validation, write_validation

    if duration is not None and not duration > 0:
        raise ConfigError(f"must be > 0 (got {duration})", file="command line", key="--duration")
    if seeds < 1:
        raise ConfigError(f"must be >= 1 (got {seeds})", file="command line", key="--seeds")
    if config is not None and not config.is_file():
        raise ConfigError("no such file", file=str(config), key="--config")
    table_in = read_cases(cases or None)
    if out is not None:
        from ..results import check_writable

        check_writable(out)
    res = run_validation(table_in, duration,
                         progress=lambda m: say(f"  running {m} ...", console=err_console),
                         config=config, seeds=seeds)
    t = Table("case", "basis", "quantity", "published", "ours", "unit", "rel. err", "tol.", "",
              box=None, title="published against ours" + (
                  f" (drum loads and machine models: {config})" if config else "") + (
                  f" (machine models: mean of {seeds} load seeds)" if seeds > 1 else ""))
    for r in res.rename(columns={"pass": "pass_"}).itertuples():
        t.add_row(plain(r.case), plain(r.basis), plain(r.quantity), f"{r.published:.4g}",
                  f"{r.ours:.4g}", plain(r.unit), f"{100 * r.rel_error:+.1f} %",
                  f"{100 * r.tolerance:g} %",
                  Text("pass", "green") if r.pass_ else Text("FAIL", "red"))
    out_console.print(t)
    cons = consistency_table()
    c = Table("signal", "x", "a published", "f Hz", "(2 pi f)^2 x", "ratio", box=None,
              title="consistency of the published numbers (a = (2 pi f)^2 x)")
    for r in cons.itertuples():
        c.add_row(plain(r.signal), plain(f"{r.x_amplitude:g} {r.x_unit}"),
                  plain(f"{r.a_amplitude:g} {r.a_unit}"), f"{r.frequency_hz:g}",
                  plain(f"{r.a_predicted:.4g} {r.a_unit}"), f"{r.ratio:.3g}")
    out_console.print(c)
    from ..validation import basis_counts

    n_pass = int(res["pass"].sum())
    say(f"{n_pass} of {len(res)} cases pass: " + "; ".join(
        f"{r.basis} {r.passed} of {r.cases}" for r in basis_counts(res).itertuples())
        + " (only the predicted cases test the model; docs/validation.md)")
    if out is not None:
        for label, p in write_validation(res, out, cons).items():
            say(f"  {label:<5} {p}")
    raise typer.Exit(0 if n_pass == len(res) else 1)
