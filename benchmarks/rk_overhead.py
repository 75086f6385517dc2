"""Benchmark: the per-step overhead of the shared explicit Runge-Kutta kernels
(:mod:`shearer.solvers.runge_kutta`) against a hand-written compiled RK4 loop on the same
matrices, both measured in the same run.

Run from the repository root::

    .venv/bin/python benchmarks/rk_overhead.py [--sizes 6 13 66] [--steps 200000]
                                               [--repeats 3] [--no-gear]

What is measured
----------------
* (a) an n-DOF linear chain with no loads (``n`` = 6, 13, 66 by default): unit-free masses
  1 + i/n on springs k_i ~ 1e4 between neighbours (both ends grounded) with dampers
  1e-6 k_i (light: a decay to subnormal numbers would slow both sides), assembled from
  an element list (:mod:`shearer.models.elements`); the system's default (zero) force
  and (no) nonlinear function; q0 = 1e-3 on every DOF, RK4 at 0.2 / omega_max;
* (b) the 66-DOF gear train of the preset ``mg500-1180wd-gear-train`` (the explicit
  system of ``benchmarks/gear_train.py``: bearings and shafts in K and C, the mesh law
  in :func:`~shearer.models.gear_train.kernel.mesh_explicit`, the load table as the
  force), RK4 at 20 us;
* the shared solver: :func:`shearer.solvers.solve` with ``RK4()`` (fixed step, output
  every ``--save-every`` steps, default 5 as the gear-train preset's runs), and with
  adaptive ``DormandPrince()`` (rtol 1e-6, atol 1e-9 of the initial amplitude; output
  on the same grid) for which the time per right-hand-side
  evaluation is reported;
* the hand-written loop (:func:`_rk4_hand`): RK4 in one compiled function, the C and K
  products over the compressed rows of the union of their patterns, the diagonal mass
  by division, unsigned indices, the force and the mesh law called directly (no
  first-class function values), no reference counting, no checks, no output except
  the final state, the update as ``h/6 (k1 + 2 (k2 + k3) + k4)``. It is the floor the
  shared kernel is measured against; its final state is compared with the solver's
  (relative difference printed: round-off only);
* CPU time (``time.process_time``), minimum of ``--repeats`` runs after a warm-up (the
  machine is shared and loaded; the CPU time is the figure); us per step (RK4) and per
  evaluation (DP5: the solver's count), and the ratio solver / hand-written.

Prints one line per system and writes ``benchmarks/results/rk_overhead.json``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import time
from pathlib import Path

import numpy as np
from numba import njit

from shearer.models.elements import GROUND, Mass, SpringDamper, assemble, relative
from shearer.models.gear_train.kernel import mesh_explicit
from shearer.solvers import RK4, DormandPrince, SecondOrderSystem, TimeGrid, solve
from shearer.solvers.forcing import table_force
from shearer.solvers.signatures import NO_REFCOUNT, zero_force

OUT = Path(__file__).resolve().parent / "results" / "rk_overhead.json"


def chain(n: int) -> SecondOrderSystem:
    """n masses in a row on spring-dampers, both ends grounded, no load."""
    names = [f"x{i}" for i in range(n)]
    els = [Mass(f"m{i}", 1.0 + i / n, names[i]) for i in range(n)]
    ends = [GROUND, *names, GROUND]
    for i in range(n + 1):
        k = 1e4 * (1.0 + 0.5 * math.sin(i))
        els.append(SpringDamper(f"k{i}", k, 1e-6 * k, relative(ends[i + 1], ends[i])))
    M, C, K = assemble(els, names)
    return SecondOrderSystem(M=M, C=C, K=K, dof_names=names)


def union_rows(C: np.ndarray, K: np.ndarray):
    """Compressed rows of the union of the patterns of C and K, with both values."""
    n = C.shape[0]
    ptr = np.zeros(n + 1, dtype=np.uint64)
    idx, cv, kv = [], [], []
    for i in range(n):
        js = np.flatnonzero((C[i] != 0.0) | (K[i] != 0.0))
        ptr[i + 1] = ptr[i] + js.size
        idx.extend(js)
        cv.extend(C[i, js])
        kv.extend(K[i, js])
    return ptr, np.array(idx, dtype=np.uint64), np.array(cv), np.array(kv)


@njit(cache=True, **NO_REFCOUNT)
def _accel(t, y, p, ptr, idx, cv, kv, md, F, f, d, out, loads, law):  # pragma: no cover
    """``out = [v, (F - C v - K q - f) / m]``; indices unsigned (no negative-index
    wrap-around test per access)."""
    n = md.shape[0]
    if loads:
        table_force(t, p, F)
    if law:
        for i in range(n):
            f[i] = 0.0
        mesh_explicit(t, y[:n], y[n:], p, f, d, d)
    for i in range(n):
        sc = 0.0
        sk = 0.0
        for r in range(ptr[i], ptr[i + 1]):
            j = idx[r]
            sc += cv[r] * y[n + j]
            sk += kv[r] * y[j]
        out[i] = y[n + i]
        out[n + i] = (F[i] - sc - f[i] - sk) / md[i]


@njit(cache=True, **NO_REFCOUNT)
def _rk4_loop(y, t0, dt, nsteps, p, ptr, idx, cv, kv, md, loads, law, ys, k1, k2, k3, k4,
              F, f, d):  # pragma: no cover
    """Classical RK4, hand-written for ``M q'' + C q' + K q + f = F`` (diagonal M), in the
    given arrays (no reference counting, as the shared kernels)."""
    m = y.shape[0]
    h2 = 0.5 * dt
    h6 = dt / 6.0
    for step in range(nsteps):
        t = t0 + step * dt
        _accel(t, y, p, ptr, idx, cv, kv, md, F, f, d, k1, loads, law)
        for j in range(m):
            ys[j] = y[j] + h2 * k1[j]
        _accel(t + h2, ys, p, ptr, idx, cv, kv, md, F, f, d, k2, loads, law)
        for j in range(m):
            ys[j] = y[j] + h2 * k2[j]
        _accel(t + h2, ys, p, ptr, idx, cv, kv, md, F, f, d, k3, loads, law)
        for j in range(m):
            ys[j] = y[j] + dt * k3[j]
        _accel(t + dt, ys, p, ptr, idx, cv, kv, md, F, f, d, k4, loads, law)
        for j in range(m):
            y[j] += h6 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])


def _rk4_hand(y0, t0, dt, nsteps, p, ptr, idx, cv, kv, md, loads, law):
    """:func:`_rk4_loop` from ``y0``; returns the final state."""
    n, m = md.shape[0], y0.shape[0]
    y = y0.copy()
    _rk4_loop(y, t0, dt, nsteps, p, ptr, idx, cv, kv, md, loads, law, *(np.zeros(m)
              for _ in range(5)), np.zeros(n), np.zeros(n), np.zeros((1, 1)))
    return y


def cpu_min(fn, repeats: int):
    """(min CPU s over ``repeats`` calls after a warm-up, last result)."""
    out = fn()
    best = math.inf
    for _ in range(repeats):
        c0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - c0)
    return best, out


def measure(label: str, sys_: SecondOrderSystem, q0, v0, dt: float, nsteps: int,
            repeats: int, save_every: int, dp: bool = True) -> dict:
    n = sys_.n
    md = np.ascontiguousarray(np.diag(sys_.M))
    assert np.count_nonzero(sys_.M - np.diag(md)) == 0, "diagonal mass expected"
    ptr, idx, cv, kv = union_rows(sys_.C, sys_.K)
    loads = sys_.force is table_force
    law = sys_.nonlinear is mesh_explicit
    assert loads or sys_.force is zero_force
    y0 = np.concatenate([q0, v0])
    grid = TimeGrid(dt=dt, duration=nsteps * dt, save_every=save_every)
    c_s, sol = cpu_min(lambda: solve(sys_, RK4(), grid, q0=q0, v0=v0), repeats)
    c_h, yh = cpu_min(lambda: _rk4_hand(y0, 0.0, dt, grid.nsteps, sys_.params, ptr, idx,
                                        cv, kv, md, loads, law), repeats)
    ys = np.concatenate([sol.q[-1], sol.v[-1]])
    diff = float(np.max(np.abs(ys - yh)) / max(np.max(np.abs(yh)), 1e-300))
    us_s, us_h = c_s / grid.nsteps * 1e6, c_h / grid.nsteps * 1e6
    res = {"system": label, "n_dof": n, "dt": dt, "steps": grid.nsteps,
           "rk4_solver_us_per_step": us_s, "rk4_hand_us_per_step": us_h,
           "ratio_rk4": us_s / us_h, "final_state_rel_diff": diff}
    line = (f"{label:>12s} n={n:3d}  rk4: solver {us_s:6.3f} us/step  hand {us_h:6.3f}"
            f" us/step  ratio {us_s / us_h:5.1f}  (state diff {diff:.1e})")
    if dp:
        amp = max(float(np.max(np.abs(q0))), 1e-12)
        dgrid = TimeGrid(dt=dt, duration=nsteps * dt, save_every=save_every)
        c_d, sd = cpu_min(lambda: solve(sys_, DormandPrince(rtol=1e-6, atol=1e-9 * amp),
                                        dgrid, q0=q0, v0=v0), repeats)
        nev = sd.stats["rhs_evaluations"]
        us_d = c_d / nev * 1e6
        res.update(dp5_solver_us_per_eval=us_d, dp5_evaluations=nev,
                   dp5_accepted_steps=sd.stats["accepted_steps"],
                   ratio_dp5_per_eval=us_d / (us_h / 4))
        line += (f"\n{'':>12s}        dp5: solver {us_d:6.3f} us/eval ({nev} evals)  hand"
                 f" rk4 {us_h / 4:6.3f} us/eval  ratio {us_d / (us_h / 4):5.1f}")
    print(line, flush=True)
    return res


def gear_system():
    from shearer.models.registry import get_model

    model = get_model("gear-train")
    loaded = model.load(overrides={"simulation.dt": 2e-5, "simulation.duration": 0.4,
                                   "simulation.steady_start": 0.1,
                                   "simulation.solver": "rk4"})
    sim = model.simulation(loaded.settings)
    return sim.system, sim.q0, sim.v0


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[6, 13, 66])
    ap.add_argument("--steps", type=int, default=200_000, help="RK4 steps per chain run")
    ap.add_argument("--gear-steps", type=int, default=20_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--save-every", type=int, default=5, help="output every k-th step")
    ap.add_argument("--no-gear", action="store_true")
    ap.add_argument("--json", type=Path, default=OUT)
    args = ap.parse_args(argv)
    res: dict = {"load_average_start": list(os.getloadavg()), "repeats": args.repeats,
                 "save_every": args.save_every, "runs": []}
    for n in args.sizes:
        s = chain(n)
        w = np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(s.M, s.K)).real))
        res["runs"].append(measure("chain", s, np.full(n, 1e-3), np.zeros(n), 0.2 / w,
                                   args.steps, args.repeats, args.save_every))
    if not args.no_gear:
        s, q0, v0 = gear_system()
        res["runs"].append(measure("gear-train", s, q0, v0, 2e-5, args.gear_steps,
                                   args.repeats, args.save_every, dp=False))
    res.update(load_average_end=list(os.getloadavg()), machine=platform.platform(),
               python=platform.python_version(),
               date=_dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(res, indent=2) + "\n")
        print(f"wrote {args.json}")
    return res


if __name__ == "__main__":
    main()
