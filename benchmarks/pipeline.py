"""A run end to end: `shearer run MODEL` split into import, configuration, loads,
integration, statistics, writing and figures (issue 12, "Fast end to end").

    .venv/bin/python benchmarks/pipeline.py                      # traction-swing, 20 s
    .venv/bin/python benchmarks/pipeline.py --baseline /tmp/old/src   # and an older tree
    .venv/bin/python benchmarks/pipeline.py --repeat 3 --quick   # fewer repetitions

Measured, with warm caches (one untimed run of each command first: numba's cache files
compiled, the OS file cache filled):

* wall times of the commands as a user runs them, each in a fresh process, best of
  ``--repeat``: ``shearer --help`` (``help_wall_s``), ``shearer run MODEL`` with its
  figures (``run_20s_wall_s``) and with ``--no-plots`` (``run_20s_no_plots_wall_s``),
  and their CPU seconds (``*_cpu_s``: user + system of every thread, best of the same
  runs; on a machine shared with other work the CPU time is the steadier figure);
  the size of its ``result.nc`` (``result_mb``, the default output rate) and of one
  written with ``--output-rate full`` (``result_full_mb``);
* the stages inside one fresh process, in the order of a run: ``import_s`` (every
  module a ``--no-plots`` run imports, found by a first run in another process, imported
  up front), ``import_plots_s`` (what the figures add: matplotlib), ``config_s``
  (validating the preset), ``loads_first_s`` / ``loads_s`` (the drum loads of both
  drums over the run's grid: first call in the process, which loads the compiled
  kernels from numba's cache, and best of the warm calls), ``assembly_s`` (the rest of
  ``model.simulation``: matrices, equilibrium, packing), ``integrate_first_s`` /
  ``integrate_s`` (the integrator, first call and warm), ``dataset_s`` (Dataset and
  derived outputs), ``statistics_s`` (the summary), ``write_s`` (result.nc and
  summary.csv), ``figures_first_s`` / ``figures_s`` (the PNG figures, first and warm,
  drawn one after another in this process: ``shearer run`` itself draws them on two
  processes when a core is free, :func:`shearer.plots.forked_figures`, which the
  command's wall times above include and these stages do not).

``--baseline SRC`` (and ``--tree NAME=SRC``, repeatable) measures the same with
``PYTHONPATH=SRC`` (another checkout's ``src``, e.g. ``git archive <commit> | tar -x``),
interleaved with the current tree run by run, so all see the same machine load, and
prints the ratio of the first tree to the current one. Figures go to
``benchmarks/results/pipeline.json``; the goals of issue 12 are printed against them
(the machine's load average is recorded: on a shared machine take the best of more
repetitions). Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: issue 12's goals on the development machine (warm caches), seconds / MB
GOALS = {"run_20s_wall_s": 2.5, "run_20s_no_plots_wall_s": 1.5, "help_wall_s": 0.3,
         "loads_s": 0.15, "result_mb": 15.0}


# ----------------------------------------------------------------------- child modes
def _discover(model_name: str, out: str) -> None:
    """Run ``model_name`` briefly as ``shearer run`` does; print the modules imported by
    the run without and with figures (JSON)."""
    import shearer.cli  # noqa: F401  (what the command line imports first)
    from shearer.models.pipeline import run_model
    from shearer.models.registry import get_model

    model = get_model(model_name)
    loaded = model.load(None, None, model.duration_overrides(_short(model)))
    res = run_model(model, loaded)
    res.write(out)
    before = list(sys.modules)
    res.plot(out)
    extra = [m for m in sys.modules if m not in set(before)]
    print(json.dumps({"run": before, "plots": extra}))


def _short(model) -> float:
    return 12.0 if model.name == "cutting-arm" else 0.5


def _import_all(names) -> float:
    import importlib

    t0 = time.perf_counter()
    for name in names:
        if name not in sys.modules:
            try:
                importlib.import_module(name)
            except Exception:  # noqa: BLE001 - a module that only imports in context
                pass
    return time.perf_counter() - t0


def _stages(model_name: str, modules: str, out: str, repeat: int) -> None:
    """The stages of one run in this (fresh) process; print them as JSON: wall seconds
    (``NAME_s``) and CPU seconds of the process, all threads (``NAME_cpu_s``)."""
    mods = json.loads(Path(modules).read_text())
    r: dict[str, float | None] = {}

    def timed(name, fn, n: int = 1):
        """Run ``fn`` ``n`` times; best wall and best CPU as r[name], r[name_cpu]."""
        wall = cpu = math.inf
        value = None
        for _ in range(n):
            t0, c0 = time.perf_counter(), time.process_time()
            value = fn()
            wall = min(wall, time.perf_counter() - t0)
            cpu = min(cpu, time.process_time() - c0)
        r[f"{name}_s"], r[f"{name}_cpu_s"] = wall, cpu
        return value

    timed("import", lambda: _import_all(mods["run"]))

    from shearer.models.pipeline import dataset
    from shearer.models.registry import get_model
    from shearer.results import RunResult
    from shearer.solvers import solve

    model = get_model(model_name)
    loaded = timed("config", model.load)
    settings = loaded.settings

    physics = getattr(model, "physics", None)
    for k in ("loads_first", "loads"):
        r[f"{k}_s"] = r[f"{k}_cpu_s"] = None
    loads_total = 0.0
    if physics is not None and hasattr(physics(settings), "loads"):
        import numpy as np

        from shearer.solvers import TimeGrid

        sim = settings.simulation
        grid = TimeGrid(dt=sim.dt, duration=sim.duration)
        t = grid.t0 + grid.dt * np.arange(grid.nsteps + 1)
        p = physics(settings)
        timed("loads_first", lambda: p.loads(t))
        timed("loads", lambda: p.loads(t), repeat)
        loads_total = r["loads_s"]
    sim = timed("simulation", lambda: model.simulation(settings))
    r["assembly_s"] = max(r["simulation_s"] - loads_total, 0.0)

    def integrate():
        return solve(sim.system, sim.solver, sim.grid, q0=sim.q0, v0=sim.v0)

    sol = timed("integrate_first", integrate)
    timed("integrate", integrate, repeat)
    ds = timed("dataset", lambda: dataset(model, loaded, sol, sim))
    summary = timed("statistics", lambda: model.summary(settings, sol))
    res = RunResult(ds, summary, model=model.name, loaded=loaded)
    if "output_rate" in RunResult.__dataclass_fields__:  # the default a run stores
        from shearer.models.base import DEFAULT_OUTPUT_RATE

        res = RunResult(ds, summary, model=model.name, loaded=loaded,
                        output_rate=DEFAULT_OUTPUT_RATE)
    timed("write", lambda: res.write(out))
    timed("import_plots", lambda: _import_all(mods["plots"]))
    timed("figures_first", lambda: res.plot(out))
    timed("figures", lambda: res.plot(out), max(1, repeat - 1))
    r["steps"] = int(sol.t.size)
    print(json.dumps(r))


def _best(fn, n: int) -> float:
    b = math.inf
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        b = min(b, time.perf_counter() - t0)
    return b


# ------------------------------------------------------------------------- the parent
def _env(src: str | None) -> dict:
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    if src:
        env["PYTHONPATH"] = src
    env.setdefault("COLUMNS", "120")
    return env


def _wall(cmd, env, cwd, cpu: list | None = None) -> float:
    """Wall seconds of ``cmd``; its CPU seconds (user + system, all threads) appended to
    ``cpu`` (less disturbed than the wall by other processes on a shared machine)."""
    import resource

    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, cwd=cwd, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if cpu is not None:
        cpu.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return wall


def _shearer(*args) -> list[str]:
    return [sys.executable, "-m", "shearer.cli", *args]


def measure(trees: dict[str, str | None], model: str, repeat: int, tmp: Path) -> dict:
    """Wall times of the commands for every tree, interleaved; then the stages."""
    res = {name: {} for name in trees}
    cwd = str(tmp)
    commands = {
        "help_wall_s": lambda out: _shearer("--help"),
        "run_20s_wall_s": lambda out: _shearer("run", model, "--out", out),
        "run_20s_no_plots_wall_s": lambda out: _shearer("run", model, "--out", out,
                                                        "--no-plots"),
    }
    n = 0

    def fresh() -> str:
        nonlocal n
        n += 1
        return str(tmp / f"out{n}")

    for src in trees.values():  # warm-up: numba caches, file caches
        for cmd in commands.values():
            _wall(cmd(fresh()), _env(src), cwd)
    best = {name: {k: math.inf for k in commands} for name in trees}
    cpu = {name: {k: [] for k in commands} for name in trees}
    for _ in range(repeat):
        for key, cmd in commands.items():
            for name, src in trees.items():
                best[name][key] = min(best[name][key],
                                      _wall(cmd(fresh()), _env(src), cwd, cpu[name][key]))
    for name, src in trees.items():
        res[name].update(best[name])
        res[name].update({k.replace("_wall_s", "_cpu_s"): min(v)
                          for k, v in cpu[name].items()})
        out = fresh()
        _wall(_shearer("run", model, "--out", out, "--no-plots"), _env(src), cwd)
        res[name]["result_mb"] = (Path(out) / "result.nc").stat().st_size / 1e6
        out = fresh()
        full = _shearer("run", model, "--out", out, "--no-plots", "--output-rate", "full")
        try:
            _wall(full, _env(src), cwd)
            res[name]["result_full_mb"] = (Path(out) / "result.nc").stat().st_size / 1e6
        except subprocess.CalledProcessError:  # a tree without --output-rate: all steps
            res[name]["result_full_mb"] = res[name]["result_mb"]
        res[name]["python_s"] = min(_wall([sys.executable, "-c", "pass"], _env(src), cwd)
                                    for _ in range(3))

        mods = tmp / f"modules-{name}.json"
        d = subprocess.run([sys.executable, __file__, "--discover", model, fresh()],
                           env=_env(src), cwd=cwd, check=True, capture_output=True, text=True)
        mods.write_text(d.stdout.strip().splitlines()[-1])
        stages = None
        for _ in range(max(2, repeat // 2)):  # best per stage over a few fresh processes
            s = subprocess.run([sys.executable, __file__, "--stages", model, str(mods),
                                fresh(), str(repeat)], env=_env(src), cwd=cwd, check=True,
                               capture_output=True, text=True)
            one = json.loads(s.stdout.strip().splitlines()[-1])
            stages = one if stages is None else {
                k: (min(v, one[k]) if isinstance(v, float) and one[k] is not None else v)
                for k, v in stages.items()}
        res[name].update(stages)
    return res


def report(res: dict, names) -> None:
    keys = ["help_wall_s", "run_20s_wall_s", "run_20s_no_plots_wall_s", "help_cpu_s",
            "run_20s_cpu_s", "run_20s_no_plots_cpu_s", "python_s",
            "import_s", "config_s", "loads_first_s", "loads_s", "assembly_s",
            "integrate_first_s", "integrate_s", "dataset_s", "statistics_s", "write_s",
            "import_plots_s", "figures_first_s", "figures_s", "import_cpu_s", "loads_cpu_s",
            "integrate_cpu_s", "statistics_cpu_s", "write_cpu_s", "figures_cpu_s",
            "result_mb", "result_full_mb"]
    head = f"{'':26}" + "".join(f"{n:>12}" for n in names)
    if len(names) >= 2:
        head += f"{'ratio':>9}"
    print(head)
    for k in keys:
        vals = [res[n].get(k) for n in names]
        row = f"{k:26}" + "".join(f"{v:12.3f}" if isinstance(v, float) else f"{'-':>12}"
                                  for v in vals)
        if len(names) >= 2 and all(isinstance(v, float) and v > 0 for v in vals):
            row += f"{vals[0] / vals[-1]:8.2f}x"  # the first tree over the current one
        goal = GOALS.get(k)
        if goal is not None and isinstance(vals[-1], float):
            row += f"   goal < {goal:g}: {'met' if vals[-1] < goal else 'NOT met'}"
        print(row)


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--discover":
        return _discover(sys.argv[2], sys.argv[3])
    if len(sys.argv) > 1 and sys.argv[1] == "--stages":
        return _stages(sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5]))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", default="traction-swing")
    ap.add_argument("--repeat", type=int, default=5, help="best of N (default 5)")
    ap.add_argument("--quick", action="store_true", help="--repeat 2")
    ap.add_argument("--baseline", help="src folder of another checkout, measured alike")
    ap.add_argument("--tree", action="append", default=[], metavar="NAME=SRC",
                    help="a further checkout's src folder to measure alike (repeatable)")
    ap.add_argument("--src", help="the src folder measured as 'current' (default: this "
                    "checkout's)")
    ap.add_argument("--note", action="append", default=[], metavar="NAME=TEXT",
                    help="what a tree is (its commit, say), stored with its figures")
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" /
                    "pipeline.json")
    args = ap.parse_args()
    repeat = 2 if args.quick else args.repeat
    trees: dict[str, str | None] = {}
    if args.baseline:
        trees["baseline"] = str(Path(args.baseline).resolve())
    for spec in args.tree:
        name, _, src = spec.partition("=")
        trees[name] = str(Path(src).resolve())
    trees["current"] = str(Path(args.src).resolve() if args.src else ROOT / "src")
    load0 = os.getloadavg()
    tmp = Path(tempfile.mkdtemp(prefix="shearer-pipeline-"))
    try:
        res = measure(trees, args.model, repeat, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    names = list(trees)
    print(f"{args.model}, 20 s simulated; best of {repeat}; "
          f"load average {load0[0]:.2f} -> {os.getloadavg()[0]:.2f}")
    report(res, names)
    doc = {"model": args.model, "repeat": repeat, **res["current"],
           "goals": {k: {"goal": g, "value": res["current"].get(k),
                         "met": bool(res["current"].get(k, math.inf) < g)}
                     for k, g in GOALS.items()},
           "load_average": [load0[0], os.getloadavg()[0]],
           "machine": f"{platform.platform()}, {platform.processor() or platform.machine()}, "
                      f"{os.cpu_count()} CPUs",
           "python": platform.python_version(),
           "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")}
    doc["src"] = trees["current"]
    notes = dict(n.partition("=")[::2] for n in args.note)
    if "current" in notes:
        doc["note"] = notes["current"]
    for name in names[:-1]:
        doc[name] = {"src": trees[name], **({"note": notes[name]} if name in notes else {}),
                     **res[name]}
        doc[f"ratio_{name}_over_current"] = {
            k: res[name][k] / v for k, v in res["current"].items()
            if isinstance(v, float) and v > 0 and isinstance(res[name].get(k), float)}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
