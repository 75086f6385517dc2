"""Shared pieces of the machine-model benchmarks (traction_swing.py, vertical_pitch.py):
best-of-n timing of our compiled Newmark over the full record and
scipy LSODA on the same compiled force and nonlinear functions over a shorter window, at
the accuracy our Newmark reaches on it (reference: our Newmark at dt/4)."""

from __future__ import annotations

import datetime as dt
import math
import platform
import time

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
