"""Benchmark: the 66-DOF MG500/1180WD gear train (paper 004, model ``gear-train``, preset
``mg500-1180wd-gear-train``) -- our compiled RK4 against scipy ``solve_ivp`` on the same
system at a stated accuracy, both measured in the same run.

Run from the repository root::

    .venv/bin/python benchmarks/gear_train.py [--duration 2] [--dt 2e-5] [--window 0.05]
                                              [--tol 1e-3] [--repeats 3] [--no-full]

What is measured
----------------
* the system: the preset's train (straight cutting, 5 m/min, 600 mm, stochastic drum
  torque), three mesh harmonics (highest 3 x 686 = 2058 Hz), Fourier mesh stiffness and
  transmission error; the explicit system of :meth:`shearer.models.gear_train.assembly.
  GearSystem.system` (bearings and shafts in K and C, the whole mesh law in the compiled
  :func:`~shearer.models.gear_train.kernel.mesh_explicit`, the load table as the force);
* ours: RK4 (the preset's solver) at ``--dt`` (default 20 us: 24 steps per period of the
  highest harmonic) over ``--duration`` (2 s, 004's simulated time), one core, output every
  5th step; CPU time (``time.process_time``) and wall time, each the minimum of
  ``--repeats`` runs after a warm-up (the machine is shared: the CPU time is the figure);
* accuracy, over ``--window`` s from the static state on the 0.1 ms output grid, against
  our RK4 at dt/8: for every one of the 19 meshes the rms and the peak of its dynamic
  force ``F - mean(F_ref)`` (``F = k(t) (a.q - e) + c (a.q' - e')``, 004 Eq. (36)-(38));
  the error of a run is the largest relative deviation of a mesh's rms or peak. A run
  meets the accuracy when that error is at most ``--tol`` (default 1e-3). Also reported:
  the pointwise mesh-force error (max over meshes and t of ``|F - F_ref|`` over the peak)
  and the former DOF measure (max over DOFs of the error over its dynamic range);
* scipy ``solve_ivp``: RK45 and DOP853 on an rtol ladder (1e-2, 3e-3, 1e-3, ... 1e-5;
  ``atol`` = 1e-3 rtol of each coordinate's range), the cheapest rung that meets the
  tolerance; LSODA with the Jacobian and Radau, BDF with the sparse Jacobian (of the
  system with the mean meshes: a simplified-Newton matrix) on rtol 1e-3, 1e-4 (they are
  far slower on this oscillatory, barely stiff system). Two right-hand sides, both on
  the same compiled table force and mesh law: ``numpy`` (a Python function with numpy's
  products, M^-1 precomputed) and ``compiled`` (one numba function for the whole right-hand
  side, sparse products fused, called from a thin Python wrapper). Window times are CPU
  times, minimum of ``--repeats`` runs, scaled linearly to ``--duration`` (flagged
  ``scipy_scaled``); the best entry is also run once over the full duration
  (``scipy_best_full``, unless ``--no-full``) to check the scaling;
* ours at coarser steps (1.25, 5/3, 2.5 dt, where at least 8 steps per period of the
  highest harmonic) over the window, for ``ratio_scipy_coarsest_rk4``: the best scipy
  entry against our rk4 at the coarsest of them that meets the tolerance (that one rerun
  over ``--duration``, minimum of ``--repeats``); our HHT (alpha -0.05, Newton rtol
  1e-8, the mean meshes in K) at dt over the window;
* ``ratio_scipy``: the best scipy entry's CPU time per ``--duration`` over ours (CPU);
  ``ratio_scipy_wall`` the same with wall times; ``ratio_scipy_matched_to_ours``: against
  the cheapest scipy entry at least as accurate as our run (rms and peak errors each
  not larger than ours).

Prints the figures and writes ``benchmarks/results/gear_train.json``. Goal (issue 15): 2 s
simulated in under 2 s of wall time, at least 20 times faster than scipy.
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
import scipy.sparse as sps
from numba import njit
from scipy.integrate import solve_ivp

from shearer.models.gear_train.kernel import mesh_explicit, mesh_force_history
from shearer.models.registry import get_model
from shearer.solvers import HHT, RK4, TimeGrid, solve
from shearer.solvers.forcing import table_force

OUT = Path(__file__).resolve().parent / "results" / "gear_train.json"
GRID = 1e-4  # output and comparison grid (s)
EXPLICIT_LADDER = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5)
IMPLICIT_LADDER = (1e-3, 1e-4)


def build(dt: float, duration: float, solver: str = "rk4"):
    model = get_model("gear-train")
    loaded = model.load(overrides={"simulation.dt": dt, "simulation.duration": duration,
                                   "simulation.steady_start": min(0.1, duration / 4),
                                   "simulation.solver": solver})
    return model, loaded.settings, model.simulation(loaded.settings)


def timed(fn, repeats: int, warm: bool = True):
    """(min CPU s, min wall s, last result) of ``repeats`` calls, after a warm-up."""
    if warm:
        fn()
    cpu = wall = math.inf
    out = None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        cpu = min(cpu, time.process_time() - c0)
        wall = min(wall, time.perf_counter() - t0)
    return cpu, wall, out


class Accuracy:
    """Mesh-force rms/peak errors against a reference run on the output grid."""

    def __init__(self, gs, ref):
        self.meshes, self.A, self.t = gs.meshes, gs.mesh_matrix(), ref.t
        self.q_ref = ref.q
        F = self.forces(ref.q, ref.v)
        self.F_ref = F
        self.mean = F.mean(axis=1, keepdims=True)
        self.rms, self.peak = self._stats(F)

    def forces(self, q, v):
        return mesh_force_history(self.meshes, self.A, self.t, q, v)

    def _stats(self, F):
        d = F - self.mean
        return np.sqrt(np.mean(d**2, axis=1)), np.max(np.abs(d), axis=1)

    def __call__(self, q, v) -> dict:
        F = self.forces(q, v)
        rms, peak = self._stats(F)
        span = self.q_ref.max(0) - self.q_ref.min(0)
        keep = span > 0
        e_rms = float(np.max(np.abs(rms / self.rms - 1.0)))
        e_peak = float(np.max(np.abs(peak / self.peak - 1.0)))
        return {"rms": e_rms, "peak": e_peak, "error": max(e_rms, e_peak),
                "pointwise": float(np.max(np.abs(F - self.F_ref).max(axis=1) / self.peak)),
                "dof": float(np.max(np.abs(q - self.q_ref)[:, keep].max(axis=0)
                                    / span[keep]))}


@njit(cache=True)
def _rhs_compiled(t, y, p, ptr, idx, kv, cv, minv):  # pragma: no cover - compiled
    """``[v, M^-1 (F - C v - K q - f_mesh)]`` in one compiled call (scipy's fast RHS)."""
    n = minv.shape[0]
    q = np.ascontiguousarray(y[:n])
    v = np.ascontiguousarray(y[n:])
    F = np.zeros(n)
    f = np.zeros(n)
    dummy = np.zeros((1, 1))
    table_force(t, p, F)
    mesh_explicit(t, q, v, p, f, dummy, dummy)
    out = np.empty(2 * n)
    for i in range(n):
        sk = 0.0
        sc = 0.0
        for r in range(ptr[i], ptr[i + 1]):
            sk += kv[r] * q[idx[r]]
            sc += cv[r] * v[idx[r]]
        out[i] = v[i]
        out[n + i] = minv[i] * (F[i] - sc - sk - f[i])
    return out


def scipy_rhs(sys_, kind: str):
    """(rhs(t, y), calls counter) on the explicit system: ``numpy`` or ``compiled``."""
    n, p = sys_.n, sys_.params
    minv = 1.0 / np.diag(sys_.M)
    K, C = sys_.K, sys_.C
    calls = [0]
    if kind == "numpy":
        F, f, dummy = np.zeros(n), np.zeros(n), np.zeros((1, 1))

        def rhs(t, y):
            calls[0] += 1
            q, v = np.ascontiguousarray(y[:n]), np.ascontiguousarray(y[n:])
            table_force(t, p, F)
            f[:] = 0.0
            mesh_explicit(t, q, v, p, f, dummy, dummy)
            return np.concatenate([v, minv * (F - C @ v - K @ q - f)])

        return rhs, calls
    pat = sps.csr_matrix(((K != 0) | (C != 0)).astype(float))
    pat.sort_indices()
    ptr, idx = pat.indptr.astype(np.int64), pat.indices.astype(np.int64)
    rows = np.repeat(np.arange(n), np.diff(ptr))
    kv, cv = np.ascontiguousarray(K[rows, idx]), np.ascontiguousarray(C[rows, idx])

    def rhs(t, y):
        calls[0] += 1
        return _rhs_compiled(t, y, p, ptr, idx, kv, cv, minv)

    return rhs, calls


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--dt", type=float, default=2e-5)
    ap.add_argument("--window", type=float, default=0.05, help="scipy window (s)")
    ap.add_argument("--tol", type=float, default=1e-3,
                    help="relative tolerance on every mesh's dynamic-force rms and peak")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-full", action="store_true",
                    help="skip the full-duration run of scipy's best entry")
    ap.add_argument("--json", type=Path, default=OUT)
    args = ap.parse_args(argv)
    dt, T, W, R = args.dt, args.duration, args.window, args.repeats
    save = max(1, int(round(GRID / dt)))
    model, settings, sim = build(dt, T)
    gs = model.assemble(settings, run=True)
    sys_ = sim.system
    n = sys_.n
    fmax = gs.highest_frequency()
    res: dict = {"system": "gear-train preset mg500-1180wd-gear-train (explicit system)",
                 "n_dof": n, "dt": dt, "duration_s": T, "harmonics": settings.mesh.harmonics,
                 "highest_harmonic_hz": fmax, "steps_per_period": 1.0 / (dt * fmax),
                 "tol": args.tol, "repeats": R, "window_s": W}

    # ours over the full duration
    grid = TimeGrid(dt=dt, duration=T, save_every=save)
    cpu, wall, sol = timed(lambda: solve(sys_, RK4(), grid, q0=sim.q0, v0=sim.v0), R)
    steps = grid.nsteps
    res.update(wall_s_per_2s=wall * 2.0 / T, cpu_s_per_2s=cpu * 2.0 / T, rk4_wall_s=wall,
               rk4_cpu_s=cpu, steps=steps, rk4_cpu_us_per_step=cpu / steps * 1e6,
               rhs_evaluations=sol.stats["rhs_evaluations"],
               load_average_start=list(os.getloadavg()))
    print(f"gear train, {n} DOFs, {steps} rk4 steps of {dt:g} s ({T:g} s simulated, "
          f"{res['steps_per_period']:.1f} steps per period of {fmax:.0f} Hz):")
    print(f"  rk4 (ours)  CPU {cpu:6.3f} s  wall {wall:6.3f} s  ({cpu / steps * 1e6:.2f} us "
          "CPU a step)")

    # accuracy over the window against our rk4 at dt/8
    wgrid = TimeGrid(dt=dt, duration=W, save_every=save)
    ref = solve(sys_, RK4(), TimeGrid(dt=dt / 8, duration=W, save_every=8 * save),
                q0=sim.q0, v0=sim.v0)
    acc = Accuracy(gs, ref)
    ours = solve(sys_, RK4(), wgrid, q0=sim.q0, v0=sim.v0)
    res["rk4_accuracy"] = a_ours = acc(ours.q, ours.v)
    res["rk4_meets_tol"] = a_ours["error"] <= args.tol
    print(f"  accuracy over {W:g} s against rk4 at dt/8: rms {a_ours['rms']:.1e}, peak "
          f"{a_ours['peak']:.1e} (tolerance {args.tol:g}), pointwise "
          f"{a_ours['pointwise']:.1e}, dof {a_ours['dof']:.1e}")
    ladder = []
    for h in (dt, 1.25 * dt, dt * 5 / 3, 2.5 * dt):  # coarser rk4 steps, same output grid
        if abs(GRID / h - round(GRID / h)) > 1e-9 or h * fmax > 1.0 / 8:
            continue
        g = TimeGrid(dt=h, duration=W, save_every=int(round(GRID / h)))
        c_l, _, r_l = timed(lambda g=g: solve(sys_, RK4(), g, q0=sim.q0, v0=sim.v0), R)
        ladder.append({"dt": h, "steps_per_period": 1.0 / (h * fmax),
                       "cpu_s_per_2s": c_l * 2.0 / W, **acc(r_l.q, r_l.v)})
        print(f"  rk4 at {h * 1e6:.1f} us over the window: CPU {c_l * 2.0 / W:.3f} s per 2 s "
              f"(scaled), rms {ladder[-1]['rms']:.1e}, peak {ladder[-1]['peak']:.1e}")
    res["rk4_ladder"] = ladder
    coarse = [e for e in ladder if e["error"] <= args.tol]
    coarse = max(coarse, key=lambda e: e["dt"]) if coarse else None
    if coarse is not None:  # over the full duration (a short window counts the set-up)
        g = TimeGrid(dt=coarse["dt"], duration=T, save_every=int(round(GRID / coarse["dt"])))
        c_c, w_c, _ = timed(lambda: solve(sys_, RK4(), g, q0=sim.q0, v0=sim.v0), R)
        coarse.update(full_cpu_s_per_2s=c_c * 2.0 / T, full_wall_s_per_2s=w_c * 2.0 / T)
        print(f"  rk4 at {coarse['dt'] * 1e6:.1f} us (coarsest meeting the tolerance) over "
              f"{T:g} s: CPU {c_c:.3f} s, wall {w_c:.3f} s")
    hsys = build(dt, T, "hht")[2].system
    c_h, _, h = timed(lambda: solve(hsys, HHT(rtol=1e-8), wgrid, q0=sim.q0, v0=sim.v0), R)
    res["hht"] = {**acc(h.q, h.v), "cpu_s_per_2s": c_h * 2.0 / W,
                  "newton_iterations_per_step": h.stats["newton_iterations"] / wgrid.nsteps}
    print(f"  hht (ours)  CPU {c_h * 2.0 / W:6.3f} s per 2 s (scaled), rms "
          f"{res['hht']['rms']:.1e}, peak {res['hht']['peak']:.1e}")

    # scipy
    y0 = np.concatenate([sim.q0, sim.v0])
    span = np.concatenate([ref.q.max(0) - ref.q.min(0), ref.v.max(0) - ref.v.min(0)])
    Minv = sps.diags(1.0 / np.diag(sys_.M))
    M_, C_, K_ = gs.matrices()  # with the mean meshes: the simplified-Newton Jacobian
    jac = sps.bmat([[None, sps.eye(n)], [-Minv @ sps.csr_matrix(K_),
                                         -Minv @ sps.csr_matrix(C_)]]).tocsc()
    J_dense = jac.toarray()

    def jac_dense(t, y):  # LSODA takes a callable (dense)
        return J_dense

    entries = []
    for kind in ("numpy", "compiled"):
        rhs, calls = scipy_rhs(sys_, kind)
        rhs(0.0, y0)
        for method in ("RK45", "DOP853", "LSODA", "Radau", "BDF"):
            explicit = method in ("RK45", "DOP853")
            Wm, a_m = W, acc
            kw = {} if explicit else {"jac": jac_dense if method == "LSODA" else jac}
            for rtol in EXPLICIT_LADDER if explicit else IMPLICIT_LADDER:
                def run(rtol=rtol, Wm=Wm, a_m=a_m, method=method, kw=kw, rhs=rhs,
                        calls=calls):
                    calls[0] = 0
                    return solve_ivp(rhs, (0.0, Wm), y0, method=method, t_eval=a_m.t,
                                     rtol=rtol, atol=1e-3 * rtol * np.maximum(span, 1e-300),
                                     **kw)
                c, w, r = timed(run, R, warm=False)
                if not r.success:
                    continue
                e = {"rhs": kind, "method": method, "rtol": rtol, "window_s": Wm,
                     "window_cpu_s": c, "window_wall_s": w, "rhs_evaluations": calls[0],
                     "cpu_s_per_2s": c * 2.0 / Wm, "wall_s_per_2s": w * 2.0 / Wm,
                     **a_m(r.y[:n].T, r.y[n:].T)}
                entries.append(e)
                print(f"  scipy {kind:8s} {method:6s} rtol {rtol:.0e}: CPU {c:6.3f} s over "
                      f"{Wm:g} s ({e['cpu_s_per_2s']:6.2f} s per 2 s), {calls[0]} evaluations"
                      f", rms {e['rms']:.1e}, peak {e['peak']:.1e}")
                if e["error"] <= args.tol and e["rms"] <= a_ours["rms"] and \
                        e["peak"] <= a_ours["peak"]:
                    break  # met both criteria: tighter rungs only cost more
    res["scipy"] = entries
    ok = [e for e in entries if e["error"] <= args.tol]
    best = min(ok, key=lambda e: e["cpu_s_per_2s"]) if ok else None
    matched = [e for e in entries if e["rms"] <= a_ours["rms"] and e["peak"] <= a_ours["peak"]]
    best_m = min(matched, key=lambda e: e["cpu_s_per_2s"]) if matched else None
    if best is not None:
        res.update(scipy_best=best, scipy_scaled=True,
                   ratio_scipy=best["cpu_s_per_2s"] / res["cpu_s_per_2s"],
                   ratio_scipy_wall=min(e["wall_s_per_2s"] for e in ok) / res["wall_s_per_2s"])
        print(f"  scipy best at tolerance {args.tol:g}: {best['method']} ({best['rhs']} rhs, "
              f"rtol {best['rtol']:.0e}) {best['cpu_s_per_2s']:.2f} s CPU per 2 s -> ratio "
              f"{res['ratio_scipy']:.1f}x (wall {res['ratio_scipy_wall']:.1f}x)")
        if not args.no_full:
            rhs, calls = scipy_rhs(sys_, best["rhs"])
            tf = TimeGrid(dt=dt, duration=T, save_every=save)
            t_eval = tf.t0 + tf.dt * tf.save_every * np.arange(tf.nsteps // save + 1)
            c0, t0 = time.process_time(), time.perf_counter()
            r = solve_ivp(rhs, (0.0, T), y0, method=best["method"], t_eval=t_eval,
                          rtol=best["rtol"], atol=1e-3 * best["rtol"] * np.maximum(span,
                                                                                   1e-300))
            c, w = time.process_time() - c0, time.perf_counter() - t0
            res["scipy_best_full"] = {"cpu_s": c, "wall_s": w, "rhs_evaluations": calls[0],
                                      "success": bool(r.success), "repeats": 1,
                                      "ratio_cpu": c * 2.0 / T / res["cpu_s_per_2s"]}
            print(f"  scipy best over the full {T:g} s (one run): CPU {c:.2f} s, wall {w:.2f}"
                  f" s -> ratio {res['scipy_best_full']['ratio_cpu']:.1f}x")
    if best is not None and coarse is not None:
        res.update(rk4_coarsest=coarse, ratio_scipy_coarsest_rk4=best["cpu_s_per_2s"]
                   / coarse["full_cpu_s_per_2s"])
        print(f"  rk4 at the coarsest step meeting the tolerance ({coarse['dt'] * 1e6:.1f} us,"
              f" full run): ratio {res['ratio_scipy_coarsest_rk4']:.1f}x")
    if best_m is not None:
        res.update(scipy_matched_to_ours=best_m,
                   ratio_scipy_matched_to_ours=best_m["cpu_s_per_2s"] / res["cpu_s_per_2s"])
        print(f"  scipy as accurate as our rk4: {best_m['method']} ({best_m['rhs']}, rtol "
              f"{best_m['rtol']:.0e}) -> ratio {res['ratio_scipy_matched_to_ours']:.1f}x")
    res.update(goal_wall=res["wall_s_per_2s"] < 2.0,
               goal_ratio=res.get("ratio_scipy", 0.0) >= 20.0,
               load_average_end=list(os.getloadavg()), machine=platform.platform(),
               processor=platform.processor(), python=platform.python_version(),
               date=_dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"))
    print(f"  wall per 2 s simulated: {res['wall_s_per_2s']:.2f} s (CPU "
          f"{res['cpu_s_per_2s']:.2f} s; goal < 2 s wall: "
          f"{'met' if res['goal_wall'] else 'not met'}); ratio to scipy "
          f"{res.get('ratio_scipy', float('nan')):.1f}x (goal >= 20: "
          f"{'met' if res['goal_ratio'] else 'not met'})")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(res, indent=2, default=float) + "\n")
        print(f"wrote {args.json}")
    return res


if __name__ == "__main__":
    main()
