"""``shearer run MODEL`` and ``shearer modes MODEL``, one command per registered model,
generated from the model's declared options (:class:`shearer.models.base.Option`)."""

from __future__ import annotations

import inspect
from functools import partial
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from ..errors import ConfigError, SimulationError
from .app import (
    err_console,
    model_command,
    modes_app,
    one_source,
    out_console,
    plain,
    print_paths,
    run_app,
    say,
    write_report,
)

_TYPES = {"quantity": str, "int": int, "float": float, "str": str, "flag": bool}


def option_parameter(opt) -> inspect.Parameter:
    """The Typer parameter of a model option."""
    name = opt.name.replace("-", "_")
    if opt.kind == "flag":
        ann = Annotated[bool, typer.Option(f"--{opt.name}", help=opt.help)]
        return inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=False,
                                 annotation=ann)
    ann = Annotated[_TYPES[opt.kind] | None, typer.Option(f"--{opt.name}", help=opt.help)]
    return inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None,
                             annotation=ann)


#: options that must be > 0 (checked here so that the message names the option)
_POSITIVE = ("dt", "duration")
#: random seeds are 64-bit (numpy's generators)
SEED_LIMIT = 2**64


def _checked(opt, value):
    if value is None:
        return value
    if opt.kind == "int" and opt.key and opt.key.split(".")[-1] == "seed" and not (
            0 <= value < SEED_LIMIT):
        raise ConfigError(f"must be an integer from 0 to 2**64 - 1 (got {value})",
                          file="command line", key=f"--{opt.name}")
    if opt.minimum is None and opt.name not in _POSITIVE:
        return value
    try:
        number = float(str(value).split()[0])
    except (ValueError, IndexError):
        return value  # not a number: the configuration checks it
    if opt.name in _POSITIVE and not number > 0:
        raise ConfigError(f"must be > 0 (got {value})", file="command line",
                          key=f"--{opt.name}")
    if opt.minimum is not None and not number >= opt.minimum:
        raise ConfigError(f"must be >= {opt.minimum:g} (got {value})", file="command line",
                          key=f"--{opt.name}")
    return value


def option_overrides(model, values: dict) -> dict:
    """Configuration overrides of the common and model options given on the command
    line (``--duration`` through the model's ``duration_overrides``)."""
    from ..models.base import COMMON_OPTIONS

    over: dict = {}
    for opt in (*COMMON_OPTIONS, *model.options):
        value = _checked(opt, values.get(opt.name.replace("-", "_")))
        if opt.name == "duration":
            over.update(model.duration_overrides(value))
        else:
            over.update(opt.overrides(value))
    return over


def _print_summary(model, summary) -> None:
    unit = ("unit",) if model.print_unit else ()
    table = Table("dof", *unit, *(h for _, h, _ in model.printed), box=None)
    for r in summary.to_dict("records"):
        table.add_row(plain(r["dof"]), *(plain(r["unit"]) for _ in unit),
                      *(format(r[c], f) if c in r else "" for c, _, f in model.printed))
    out_console.print(table)
    if "settled" in summary and (summary["settled"] == 0).any():
        names = ", ".join(summary.loc[summary["settled"] == 0, "dof"].astype(str))
        say(("note:", "yellow"), f" the transient of {names} has not ended before the "
            "steady window: lengthen --duration")


#: default limit of what one run may hold in memory, bytes (SHEARER_MEMORY_LIMIT changes it)
MEMORY_LIMIT = 4 * 10**9
_BYTE_UNITS = {"": 1, "b": 1, "kb": 10**3, "mb": 10**6, "gb": 10**9, "tb": 10**12,
               "kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40}


def memory_limit() -> int:
    """The limit of :func:`check_memory`, bytes: ``SHEARER_MEMORY_LIMIT`` (``16GB``,
    ``500 MB``, ``8GiB``, a plain number of bytes) or :data:`MEMORY_LIMIT`."""
    import os
    import re

    text = os.environ.get("SHEARER_MEMORY_LIMIT", "").strip()
    if not text:
        return MEMORY_LIMIT
    m = re.fullmatch(r"([0-9]+(?:\.[0-9]*)?(?:[eE][0-9]+)?)\s*([A-Za-z]*)", text)
    if m is None or m.group(2).lower() not in _BYTE_UNITS or not float(m.group(1)) > 0:
        raise ConfigError(f"must be a size such as 16GB or 500MB (got {text!r})",
                          file="environment", key="SHEARER_MEMORY_LIMIT")
    return int(float(m.group(1)) * _BYTE_UNITS[m.group(2).lower()])


def run_bytes(model, settings) -> tuple[int, int, int] | None:
    """(bytes, saved steps, DOFs) a run of ``settings`` holds in memory, estimated
    before it starts: steps x DOFs x 3 (displacement, velocity, acceleration) x 8 bytes,
    plus an allowance of (DOFs + 8) x 8 bytes a step for the drum loads and the derived
    outputs (measured: 470 bytes a step for the 13-DOF traction-swing model, estimate
    480). None for a model without ``simulation.dt`` / ``duration``."""
    sim = getattr(settings, "simulation", None)
    dt, duration = getattr(sim, "dt", None), getattr(sim, "duration", None)
    if not (isinstance(dt, int | float) and isinstance(duration, int | float) and dt > 0):
        return None
    steps = int(duration / dt) + 1
    n = len(model.dofs(settings))
    return steps * 8 * (3 * n + n + 8), steps, n


def check_memory(model, loaded) -> None:
    """Refuse, before any work, a run whose arrays would exceed :func:`memory_limit`
    (``--duration 3000`` at 0.1 ms is about 14 GB): the message gives the size, the limit
    and how to lower it."""
    size = run_bytes(model, loaded.settings)
    limit = memory_limit()
    if size is None or size[0] <= limit:
        return
    need, steps, n = size
    given = [f"--{k}" for k in ("duration", "dt")
             if (q := loaded.params.get(f"simulation.{k}")) is not None
             and q.source == "command line"]
    raise ConfigError(
        f"the run would hold about {need / 1e9:.3g} GB in memory ({steps:,} steps x {n} "
        f"DOFs x 3 x 8 bytes, plus the loads and outputs), over the limit of "
        f"{limit / 1e9:.3g} GB: give a shorter --duration or a larger --dt (or raise the "
        "limit, e.g. SHEARER_MEMORY_LIMIT=32GB, where the machine has the memory)",
        file="command line" if given else loaded.origin,
        key="/".join(given) if given else "simulation.duration")


def run_and_write(model, out: Path, loaded, plots: bool = True, report: bool = False, *,
                  overwrite: bool = False, folder=None, output_rate="model",
                  compression: int = 0):
    """Run, write result.nc, summary.csv and the figures (and modes.csv plus
    report.html with ``report``); a run that fails leaves result_partial.nc.
    ``output_rate`` (``"model"``: the model's :attr:`~shearer.models.base.Model.output_rate`)
    and ``compression``: what result.nc stores (the statistics and the figures use every
    step; :func:`shearer.models.pipeline.stored_dataset`).

    Before any work: the memory estimate (:func:`check_memory`) and the output folder
    (:func:`shearer.results.prepare_output`: a folder holding an earlier run is refused
    unless ``overwrite``; ``folder``: one the caller has checked already). What the
    earlier run left there is removed once the new files are written."""
    from ..models.pipeline import compression_level, model_rate, output_rate_hz, run_model
    from ..results import prepare_output, write_csv, write_partial

    output_rate = model_rate(model, output_rate)
    output_rate_hz(output_rate, key="--output-rate")
    compression_level(compression, key="--compression")
    check_memory(model, loaded)
    if folder is None:
        folder = prepare_output(out, "run", model.name, overwrite=overwrite)
    from ..models.composite import Composite

    runner = model.run if isinstance(model, Composite) else partial(run_model, model)
    try:
        res = runner(loaded, output_rate=output_rate, compression=compression)
    except SimulationError as exc:
        path = write_partial(exc, out, getattr(exc, "dof_names", None) or [],
                             {"model": model.name, "config_origin": loaded.origin})
        if path is not None:
            folder.finish([path])
            say(f"partial results up to the failure: {path}", console=err_console)
        else:
            folder.abandon()
        raise
    except BaseException:
        folder.abandon()
        raise
    paths: dict = {}
    try:
        paths.update(res.write(out))
        if plots:
            paths.update(res.plot(out))
        if report:
            if model.linearise(loaded.settings) is not None:
                from ..models.modes import modes_of

                paths["modes"] = write_csv(modes_of(model, loaded), out / "modes.csv")
            folder.finish(paths.values())  # the report lists this run's figures only
            paths["report"] = write_report(out)
    finally:
        if paths:  # nothing new written (a full disk, say): the earlier run stays as it was
            folder.finish(paths.values())
    return res, paths


def _run_command(model):
    def command(**kw):
        one_source(kw["preset"], kw["config"])
        model.check_options(kw)
        loaded = model.load(kw["preset"], kw["config"], option_overrides(model, kw))
        from ..plots import forked_figures

        with forked_figures():  # a run's figures on two processes (shearer.plots)
            res, paths = run_and_write(model, kw["out"], loaded, plots=not kw["no_plots"],
                                       report=kw["report"], overwrite=kw["overwrite"],
                                       output_rate=kw["output_rate"],
                                       compression=kw["compression"])
        _print_summary(model, res.summary)
        say(("results:", "bold"))
        print_paths(paths)

    from ..models.base import COMMON_OPTIONS

    P = inspect.Parameter
    params = [
        P("out", P.KEYWORD_ONLY, annotation=Annotated[Path, typer.Option(
            "--out", help="output folder")]),
        P("preset", P.KEYWORD_ONLY, default=None, annotation=Annotated[
            str | None, typer.Option(help=f"preset name (default "
                                          f"{model.default_preset or 'none: give --config'})")]),
        P("config", P.KEYWORD_ONLY, default=None, annotation=Annotated[
            Path | None, typer.Option(help="configuration file (TOML)")]),
        *(option_parameter(o) for o in (*COMMON_OPTIONS, *model.options)),
        P("report", P.KEYWORD_ONLY, default=False, annotation=Annotated[
            bool, typer.Option("--report", help="write OUT/report.html at the end")]),
        P("no_plots", P.KEYWORD_ONLY, default=False, annotation=Annotated[
            bool, typer.Option("--no-plots", help="write no figures")]),
        P("output_rate", P.KEYWORD_ONLY, default=model.output_rate, annotation=Annotated[
            str, typer.Option("--output-rate", help="samples per second stored in result.nc "
                              "(Hz, or e.g. '2 kHz'; 'full': every step; the default is "
                              "this model's); the statistics and figures use every step")]),
        P("compression", P.KEYWORD_ONLY, default=0, annotation=Annotated[
            int, typer.Option("--compression", help="zlib level of result.nc, 1-9 (0: "
                              "none, the fastest)")]),
        P("overwrite", P.KEYWORD_ONLY, default=False, annotation=Annotated[
            bool, typer.Option("--overwrite", help="replace the results of an earlier run "
                                                   "in OUT (only the toolkit's files)")]),
    ]
    command.__signature__ = inspect.Signature(params)
    return model_command(command, "run", model, f"{model.title[:1].upper()}{model.title[1:]}.")


def print_modes(tab) -> None:
    table = Table("mode", "frequency Hz", "largest share", box=None)
    for r in tab.itertuples():
        table.add_row(str(r.mode), f"{r.frequency_hz:.3f}", plain(f"{r.dof} ({r.share:.2f})"))
    out_console.print(table)


def _modes_command(model):
    def command(out: Annotated[Path | None, typer.Option("--out", help="output folder")] = None,
                preset: Annotated[str | None, typer.Option(help="preset name")] = None,
                config: Annotated[Path | None, typer.Option(
                    help="configuration file (TOML)")] = None):
        from ..models.modes import modes_of
        from ..results import add_to_manifest, check_modes_folder, write_csv

        one_source(preset, config)
        loaded = model.load(preset, config)
        if out is not None:
            check_modes_folder(out, model.name)
        tab = modes_of(model, loaded)
        print_modes(tab)
        if out is not None:
            path = write_csv(tab, out / "modes.csv")
            figures = getattr(model, "modes_figures", None)  # e.g. gear-train's Campbell
            extra = figures(loaded.settings, tab, out) if figures is not None else {}
            add_to_manifest(out, [path, *extra.values()])
            say(f"  modes {path}")
            for name, p in extra.items():
                say(f"  {name} {p}")

    return model_command(command, "modes", model,
                         f"Natural frequencies and mode shapes: {model.title}.")


def register_commands(models) -> None:
    from ..models.registry import composites

    for model in models:
        run_app.command(model.name)(_run_command(model))
        if type(model).linearise is not _base_linearise():
            modes_app.command(model.name)(_modes_command(model))
    for comp in composites().values():  # runs made of other runs (models/composite.py)
        run_app.command(comp.name)(_run_command(comp))


def _base_linearise():
    from ..models.base import Model

    return Model.linearise
