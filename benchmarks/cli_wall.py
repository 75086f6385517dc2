"""Wall time of ``shearer run`` as a user types it (issue 12, "Fast end to end").

    .venv/bin/python benchmarks/cli_wall.py                     # best of 5
    .venv/bin/python benchmarks/cli_wall.py --repeat 9 --model traction-swing
    .venv/bin/python benchmarks/cli_wall.py --baseline /tmp/old/src   # and an older tree

Each command runs in a fresh process, as from a shell: ``.venv/bin/shearer run MODEL
--out DIR --overwrite`` (its figures included), the same with ``--no-plots``, and
``shearer --help``; one untimed run of each first (numba's cache files written, the OS
file cache filled), then the best of ``--repeat`` wall times (and the CPU seconds,
user + system of the child, of the same runs: on a machine shared with other work the
CPU time is the steadier figure). The goals of issue 12 are printed beside them.

The figures of ``shearer run`` are drawn on two processes when a core is free
(``shearer.plots.forked_figures``: the 1-minute load average at most the cores less one);
``forked_figures_runs`` counts the timed runs with figures that started with the gate
open, so a wall time of a loaded machine (serial figures) is not read as one of an idle
machine.

``--current SRC`` measures that tree instead of the working tree (a clean ``git
archive HEAD src`` while others edit the working tree). ``--baseline SRC`` measures the
same commands with ``PYTHONPATH=SRC`` (another
checkout's ``src``, e.g. ``git archive <commit> src | tar -x -C /tmp/old``) interleaved
run by run with the current tree, so both see the same machine load, and prints the
ratio. ``--imports`` adds where the imports of a ``--no-plots`` run go (``python -X
importtime``: the toolkit's and the libraries' own top-level imports, largest first).
``--check-cache`` adds one warm ``--no-plots`` run with ``NUMBA_DEBUG_CACHE=1``: the
compiled functions loaded from numba's cache and those compiled again (``saved``; a warm
run should save none: a kernel without ``cache=True``, or one typed by a function passed
as an argument, would be compiled in every run).
Nothing here asserts a time (tests never do); results go to
``benchmarks/results/cli_wall.json`` unless ``--no-save``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHEARER = Path(sys.executable).with_name("shearer")

#: issue 12's goals on the development machine (warm caches), seconds
GOALS = {"run_wall_s": 2.5, "run_no_plots_wall_s": 1.5, "help_wall_s": 0.3}


def _commands(model: str, out: str) -> dict[str, list[str]]:
    base = [sys.executable, "-c", "import sys; from shearer.cli import main; "
            "sys.argv[0] = 'shearer'; sys.exit(main())"]
    if SHEARER.exists():  # the console script itself, as a user runs it
        base = [str(SHEARER)]
    run = [*base, "run", model, "--out", out, "--overwrite"]
    return {"run_wall_s": run, "run_no_plots_wall_s": [*run, "--no-plots"],
            "help_wall_s": [*base, "--help"]}


def _timed(cmd: list[str], env: dict) -> tuple[float, float]:
    """Wall and CPU seconds (user + system of the child) of one run of ``cmd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                       text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def _core_free() -> bool:
    """The gate of ``shearer.plots.forked_figures`` as a run starting now sees it."""
    cores = os.cpu_count() or 1
    return cores >= 2 and os.getloadavg()[0] <= cores - 1


def _env(src: str | None) -> dict:
    env = dict(os.environ, COLUMNS="120")
    if src:
        env["PYTHONPATH"] = src
    return env


def imports(model: str, out: str, top: int = 15) -> list[tuple[str, float]]:
    """The largest top-level imports of a ``--no-plots`` run (s, cumulative), from
    ``python -X importtime``."""
    code = ("import sys; from shearer.cli import main; sys.argv = ['shearer', 'run', "
            f"{model!r}, '--out', {out!r}, '--overwrite', '--no-plots']\n"
            "try:\n    main()\nexcept SystemExit:\n    pass")
    r = subprocess.run([sys.executable, "-X", "importtime", "-c", code], env=_env(None),
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rows = []
    for line in r.stderr.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        _, cum, name = line[len("import time:"):].split("|")
        if name.startswith("  "):  # not a top-level import of the run
            continue
        rows.append((name.strip(), int(cum) / 1e6))
    rows.sort(key=lambda r: -r[1])
    return rows[:top]


def numba_cache(model: str, out: str, src: str | None = None) -> dict[str, list[str]]:
    """Functions a warm ``--no-plots`` run loads from numba's cache and compiles anew."""
    cmd = _commands(model, out)["run_no_plots_wall_s"]
    env = dict(_env(src), NUMBA_DEBUG_CACHE="1")
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    found: dict[str, list[str]] = {"loaded": [], "saved": []}
    for line in (r.stdout + r.stderr).splitlines():
        for kind in found:
            if line.startswith(f"[cache] data {kind}"):
                name = Path(line.split("'")[1]).name.split(".py")[0]
                found[kind].append(name.rsplit("-", 1)[0])
    return found


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", default="traction-swing")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--baseline", metavar="SRC", help="another tree's src, compared")
    ap.add_argument("--current", metavar="SRC", help="measure this src instead of the "
                    "working tree (e.g. a clean `git archive HEAD src`)")
    ap.add_argument("--imports", action="store_true", help="where the imports go")
    ap.add_argument("--check-cache", action="store_true",
                    help="list the kernels a warm run loads from numba's cache and compiles")
    ap.add_argument("--no-save", action="store_true")
    args = ap.parse_args(argv)

    trees = {"current": args.current,
             **({"baseline": args.baseline} if args.baseline else {})}
    best: dict[str, dict[str, list[float]]] = {t: {} for t in trees}
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "run")
        cmds = _commands(args.model, out)
        for src in trees.values():  # warm: numba cache, file cache
            for cmd in cmds.values():
                _timed(cmd, _env(src))
        forked = 0
        for _ in range(args.repeat):
            for key, cmd in cmds.items():
                for tree, src in trees.items():
                    forked += key == "run_wall_s" and tree == "current" and _core_free()
                    wall, cpu = _timed(cmd, _env(src))
                    w, c = best[tree].get(key, [float("inf"), float("inf")])
                    best[tree][key] = [min(w, wall), min(c, cpu)]
        top = imports(args.model, out) if args.imports else []
        cache = numba_cache(args.model, out, args.current) if args.check_cache else None

    load = os.getloadavg()
    print(f"shearer run {args.model}: best of {args.repeat} fresh processes "
          f"(load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, "
          f"{os.cpu_count()} cores; figures on two processes in {forked} of "
          f"{args.repeat} timed runs)")
    head = f"{'':22s} {'wall s':>8s} {'cpu s':>8s} {'goal s':>8s} {'wall/goal':>10s}"
    if args.baseline:
        head += f" {'base wall':>10s} {'base cpu':>9s} {'base/cur cpu':>13s}"
    print(head)
    for key, goal in GOALS.items():
        wall, cpu = best["current"][key]
        line = f"{key:22s} {wall:8.2f} {cpu:8.2f} {goal:8.2f} {wall / goal:10.2f}"
        if args.baseline:
            bw, bc = best["baseline"][key]
            line += f" {bw:10.2f} {bc:9.2f} {bc / cpu:13.2f}"
        print(line + ("  met" if wall <= goal else "  not met"))
    if top:
        print("\nlargest top-level imports of a --no-plots run (cumulative s, one run):")
        for name, s in top:
            print(f"  {s:6.3f}  {name}")
    if cache is not None:
        print(f"\nnumba cache of a warm --no-plots run: {len(cache['loaded'])} functions "
              f"loaded, {len(cache['saved'])} compiled again"
              + (f" ({', '.join(cache['saved'])})" if cache["saved"] else ""))
        print("  loaded: " + ", ".join(cache["loaded"]))
    result = {"model": args.model, "repeat": args.repeat, "load_average": load,
              "forked_figures_runs": forked, "trees": trees, "goals": GOALS,
              **{f"{t}_{k}": v[0] for t, r in best.items() for k, v in r.items()},
              **{f"{t}_{k.replace('wall', 'cpu')}": v[1] for t, r in best.items()
                 for k, v in r.items()},
              "imports": top, **({"numba_cache": cache} if cache is not None else {})}
    if not args.no_save:
        path = ROOT / "benchmarks" / "results" / "cli_wall.json"
        path.write_text(json.dumps(result, indent=2) + "\n")
        print(f"\n-> {path.relative_to(ROOT)}")
    return result


if __name__ == "__main__":
    main()
