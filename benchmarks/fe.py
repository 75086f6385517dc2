"""Benchmark: the FE housing (paper 004 Section 4, ``src/shearer/fe``) -- modes of the P2
housing at about 337k and 730k DOFs, the mesh convergence of its first 10 frequencies and
the modal transient of 2 s at 1e-4 s with 100 modes.

Run from the repository root::

    .venv/bin/python benchmarks/fe.py [--skip-337k] [--skip-730k] [--skip-convergence]
                                      [--skip-transient] [--modes 30] [--sizes S1,S2,...]

What is measured
----------------
* each size in a fresh child process (so its peak resident memory, ``ru_maxrss``, is its
  own): gmsh geometry and mesh, scikit-fem P2 assembly, rigid couplings of the holes
  (service: pinned at the hinges), then ``--modes`` modes by shift-invert Lanczos with the
  best factoriser here; ``modes_337k_s`` is the wall time of the modes (factorisation +
  Lanczos), ``modes_337k_cpu_s`` its CPU time (on a shared machine the wall time counts
  the other users' load too: ``machine.load_average``), ``setup_337k_s`` the rest;
  ``modes_337k_peak_gb`` the child's peak memory (assembly included). The element size
  is searched (meshing only) so that the P2 DOF count lands within 5 % of the target;
* the convergence of the first 10 elastic frequencies over element sizes ``--sizes``
  meshed as one uniformly refined family (``grading="scaled"``):
  :func:`shearer.fe.housing.convergence_study`, the observed order of every three
  consecutive sizes (Richardson, unequal ratios allowed) and the extrapolated
  frequencies;
* the modal transient of 2 s at 1e-4 s (20001 steps) with 100 modes under the demo
  bearing loads: the modal Newmark integration and sensor projection alone
  (``transient_2s_100modes_s``) and the whole call with the static correction and the
  stress search (``transient_2s_100modes_full_s``).

Goals (issue 16): 30 modes of ~337k DOFs in at most 45 s and 3 GB; ~730k DOFs in at most
120 s and 8 GB; the 2 s modal transient with 100 modes under 1 s. Writes
``benchmarks/results/fe.json``; ``--skip-*`` runs only parts and keeps the other figures
of an existing file (each part records the machine's load average before and after it).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import multiprocessing as mp
import os
import platform
import resource
import time
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent / "results" / "fe.json"
os.environ["SHEARER_FE_CACHE"] = "off"  # measure the work, not the disk cache (children too)


def p2_dofs(size: float) -> tuple[int, int]:
    """(P2 DOFs, tetrahedra) of the built-in housing meshed at ``size`` (no assembly)."""
    from skfem import MeshTet

    from shearer.fe.config import load_housing
    from shearer.fe.geometry import build_housing

    h = build_housing(load_housing().settings, size=size)
    m = MeshTet(np.ascontiguousarray(h.mesh.points.T), np.ascontiguousarray(h.mesh.tets.T))
    return 3 * (m.p.shape[1] + m.edges.shape[1]), m.t.shape[1]


def find_size(target: int, start: float) -> tuple[float, int]:
    """Element size whose P2 DOF count is within 5 % of ``target``: secant steps in
    log(size) - log(DOFs) (the thin walls make the count grow slower than size^-3)."""
    pts = []
    size = start
    for _ in range(8):
        n, _ = p2_dofs(size)
        pts.append((math.log(size), math.log(n)))
        if abs(n / target - 1) < 0.05:
            break
        slope = -1.0
        if len(pts) > 1:
            (x0, y0), (x1, y1) = pts[-2], pts[-1]
            slope = (y1 - y0) / (x1 - x0) if x1 != x0 else slope
        size = math.exp(pts[-1][0] + (math.log(target) - pts[-1][1]) / min(slope, -0.3))
    return size, n


def _child(size: float, n_modes: int, queue) -> None:
    from shearer.fe.housing import prepare

    load0 = os.getloadavg()
    t0, c0 = time.perf_counter(), time.process_time()
    run = prepare(size=size, order=2)
    t1, c1 = time.perf_counter(), time.process_time()
    modes = run.modes(n_modes)
    t2, c2 = time.perf_counter(), time.process_time()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 ** 2  # kB -> GB
    queue.put({"load_average_before": load0, "load_average_after": os.getloadavg(),
               "size_m": size, "dofs": run.fe.n_dofs, "reduced_dofs": run.red.n_dofs,
               "tetrahedra": run.fe.mesh.n_elements, "setup_s": t1 - t0,
               "modes_s": t2 - t1, "setup_cpu_s": c1 - c0, "modes_cpu_s": c2 - c1,
               "peak_gb": peak, "factoriser": modes.factoriser,
               "timings": run.timings | modes.timings,
               "frequencies_hz": modes.frequencies.tolist()})


def in_child(size: float, n_modes: int) -> dict:
    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    p = ctx.Process(target=_child, args=(size, n_modes, q))
    p.start()
    out = q.get()
    p.join()
    return out


def convergence(sizes) -> dict:
    from shearer.fe.housing import convergence_study

    load0 = os.getloadavg()
    out = convergence_study(sizes, n_modes=10, order=2, grading="scaled")
    return out | {"load_average_before": load0, "load_average_after": os.getloadavg()}


def nested(size: float = 0.5) -> dict:
    """The housing meshed once at ``size`` and refined uniformly, h, h/2, h/4 (observed
    order on a fixed polyhedral domain): P1 (117k DOFs at h/4) and P2 (about 870k)."""
    from shearer.fe.housing import nested_convergence

    load0 = os.getloadavg()
    p1 = nested_convergence(size, levels=3, n_modes=10, order=1)
    p2 = nested_convergence(size, levels=3, n_modes=10, order=2)
    return {"p1": p1, "p2": p2, "load_average_before": load0,
            "load_average_after": os.getloadavg()}


def transient(size: float = 0.06, n_modes: int = 100) -> dict:
    from shearer.fe.housing import demo_loads, prepare
    from shearer.fe.transient import modal_transient, newmark_modal

    run = prepare(size=size, order=2)
    modes = run.modes(n_modes)
    loads = demo_loads(2.0, 1e-4)
    B, f = loads.matrix(run.red)
    sensors = run.sensor_nodes()
    rows = np.array([run.fe.node_dofs()[d, n] for n in sensors.values() for d in range(3)])
    t0 = time.perf_counter()
    p = f @ (B.T @ modes.shapes)
    q, _, qdd = newmark_modal(modes.omega, np.full(n_modes, 0.02), p, loads.dt)
    phis = run.red.T[rows] @ modes.shapes
    _ = q @ phis.T, qdd @ phis.T
    t1 = time.perf_counter()
    res = modal_transient(run.red, modes, loads, sensors=sensors)
    t2 = time.perf_counter()
    return {"dofs": run.fe.n_dofs, "steps": int(loads.t.size), "modes": n_modes,
            "integration_s": t1 - t0, "full_s": t2 - t1, "summary": res.summary()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--modes", type=int, default=30)
    ap.add_argument("--skip-337k", action="store_true")
    ap.add_argument("--skip-730k", action="store_true")
    ap.add_argument("--skip-convergence", action="store_true")
    ap.add_argument("--skip-transient", action="store_true")
    ap.add_argument("--sizes", default="0.045,0.036,0.0288,0.023",
                    help="element sizes of the convergence study, m")
    ap.add_argument("--skip-nested", action="store_true")
    args = ap.parse_args()
    from shearer.fe.modes import available_factorisers

    out: dict = json.loads(OUT.read_text()) if OUT.is_file() else {}
    out.update({"created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
                "machine": {"cpu_count": os.cpu_count(), "platform": platform.platform(),
                            "load_average": os.getloadavg()},
                "factorisers_available": list(available_factorisers()),
                "goals": {"modes_337k_s": 45, "modes_337k_peak_gb": 3, "modes_730k_s": 120,
                          "modes_730k_peak_gb": 8, "transient_2s_100modes_s": 1}})
    targets = ([] if args.skip_337k else [("337k", 337_000, 0.0247)]) + \
        ([] if args.skip_730k else [("730k", 730_000, 0.0175)])
    for name, target, start in targets:
        size, n = find_size(target, start)
        print(f"{name}: element size {size:.4f} m -> {n} P2 DOFs", flush=True)
        r = in_child(size, args.modes)
        out[f"modes_{name}_s"] = r["modes_s"]
        out[f"modes_{name}_peak_gb"] = r["peak_gb"]
        out[f"setup_{name}_s"] = r["setup_s"]
        out[f"modes_{name}_cpu_s"] = r["modes_cpu_s"]
        out[f"case_{name}"] = r
        print(f"  {r['dofs']} DOFs: setup {r['setup_s']:.1f} s, {args.modes} modes "
              f"{r['modes_s']:.1f} s ({r['factoriser']}), peak {r['peak_gb']:.2f} GB; "
              f"{r['timings']}; load {r['load_average_before']} -> "
              f"{r['load_average_after']}", flush=True)
    if not args.skip_convergence:
        out["convergence"] = convergence([float(x) for x in args.sizes.split(",")])
        print("convergence orders:", out["convergence"]["observed_order"], flush=True)
    if not args.skip_nested:
        out["convergence_nested"] = nested()
        print("nested convergence orders:", out["convergence_nested"]["p1"]["observed_order"],
              flush=True)
    if not args.skip_transient:
        tr = transient()
        out["transient_2s_100modes_s"] = tr["integration_s"]
        out["transient_2s_100modes_full_s"] = tr["full_s"]
        out["transient"] = tr
        print(f"transient 2 s / 1e-4 s / 100 modes: {tr['integration_s']:.2f} s "
              f"integration, {tr['full_s']:.2f} s with static correction and stress "
              f"search", flush=True)
    out["machine"]["load_average_end"] = os.getloadavg()
    OUT.parent.mkdir(exist_ok=True)
    OUT.write_text(json.dumps(out, indent=2))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
