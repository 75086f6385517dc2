"""Shared pieces of the machine-model benchmarks (traction_swing.py, vertical_pitch.py):
best-of-n timing of our compiled Newmark over the full record and
scipy LSODA on the same compiled force and nonlinear functions over a shorter window, at
the accuracy our Newmark reaches on it (reference: our Newmark at dt/4)."""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import platform
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from shearer.solvers import Newmark, TimeGrid, solve


def time_newmark(sys_, dt_: float, T: float, settings=None, repeats: int = 3) -> float:
    """Best wall time (s) of a Newmark run over T seconds (after a compile warm-up)."""
    settings = settings or Newmark(max_abs=10.0)
    solve(sys_, settings, TimeGrid(dt=dt_, duration=0.01))
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        solve(sys_, settings, TimeGrid(dt=dt_, duration=T, save_every=10))
        best = min(best, time.perf_counter() - t0)
    return best


def python_rhs(sys_):
    """First-order right-hand side calling the compiled force and nonlinear functions."""
    n = sys_.M.shape[0]
    Minv = np.linalg.inv(sys_.M)
    F, f = np.zeros(n), np.zeros(n)
    Kt, Ct = np.zeros((n, n)), np.zeros((n, n))

    def rhs(tt, y):
        q, v = np.ascontiguousarray(y[:n]), np.ascontiguousarray(y[n:])
        sys_.force(tt, sys_.params, F)
        f[:] = 0.0
        sys_.nonlinear(tt, q, v, sys_.params, f, Kt, Ct)
        return np.concatenate([v, Minv @ (F - sys_.C @ v - sys_.K @ q - f)])

    return rhs


def lsoda_versus_newmark(sys_, dt_: float, Ts: float, settings=None) -> dict:
    """Tighten LSODA's rtol until its error on [0, Ts] is at most our Newmark's
    (``settings``); the reference is a tight-tolerance Newmark at dt/4."""
    n = sys_.M.shape[0]
    settings = settings or Newmark(max_abs=10.0)
    ref = solve(sys_, Newmark(max_abs=10.0), TimeGrid(dt=dt_ / 4, duration=Ts, save_every=40))
    ours = solve(sys_, settings, TimeGrid(dt=dt_, duration=Ts, save_every=10))
    scale = np.max(np.abs(ref.q), axis=0) + 1e-12
    err_ours = float(np.max(np.abs(ours.q - ref.q) / scale))
    rhs = python_rhs(sys_)
    out = None
    for rtol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        t0 = time.perf_counter()
        r = solve_ivp(rhs, (0, Ts), np.zeros(2 * n), method="LSODA", t_eval=ref.t, rtol=rtol,
                      atol=rtol * 1e-3 * np.concatenate([scale, scale * 100]))
        el = time.perf_counter() - t0
        err = float(np.max(np.abs(r.y[:n].T - ref.q) / scale))
        print(f"  LSODA rtol={rtol:.0e}: error {err:.2e} (ours {err_ours:.2e}), {el:.2f} s "
              f"for {Ts:g} s")
        out = {"lsoda_rtol": rtol, "lsoda_error": err, "lsoda_window_wall_s": el}
        if err <= err_ours:
            break
    out.update(newmark_error=err_ours, lsoda_window_s=Ts,
               lsoda_matched=bool(out["lsoda_error"] <= err_ours))
    return out


def stamp() -> dict:
    return {"machine": platform.platform(),
            "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")}


def run_benchmark(model, name: str, settings=None, argv=None, dt_: float = 1e-4,
                  T: float = 20.0) -> dict:
    """The whole benchmark of a machine model (``model.loads(t)``, ``model.system(t,
    loads)``): load precomputation timed apart, best-of-3 Newmark over ``T`` s, LSODA at
    matched accuracy over ``--scipy-duration`` s scaled to ``T``; prints the ratio and
    writes ``benchmarks/results/NAME.json``."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--scipy-duration", type=float, default=2.0)
    args = ap.parse_args(argv)
    t = np.arange(int(round(T / dt_)) + 1) * dt_
    t0 = time.perf_counter()
    loads = model.loads(t)
    t_loads = time.perf_counter() - t0
    sys_ = model.system(t, loads)
    best = time_newmark(sys_, dt_, T, settings)
    cmp_ = lsoda_versus_newmark(sys_, dt_, args.scipy_duration, settings)
    lsoda_T = cmp_["lsoda_window_wall_s"] * T / args.scipy_duration
    steps = int(round(T / dt_))
    res = {"newmark_s_per_20s": best, "loads_s_per_20s": t_loads, "steps": steps,
           "dt": dt_, **cmp_, "lsoda_s_per_20s_scaled": lsoda_T,
           "ratio_lsoda": lsoda_T / best, **stamp()}
    print(f"Newmark: {best:.3f} s per {T:g} s simulated ({steps} steps); loads "
          f"{t_loads:.3f} s")
    print(f"LSODA:   {lsoda_T:.1f} s per {T:g} s (scaled from {args.scipy_duration:g} s), "
          f"ratio {lsoda_T / best:.0f}x, error {cmp_['lsoda_error']:.1e} vs ours "
          f"{cmp_['newmark_error']:.1e}")
    print(f"goal under 0.1 s per 20 s: {'MET' if best < 0.1 else 'NOT MET'}")
    out = Path(__file__).parent / "results" / f"{name}.json"
    out.write_text(json.dumps(res, indent=2) + "\n")
    print(f"wrote {out}")
    return res
