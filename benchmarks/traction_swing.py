"""Traction-swing model (000): 20 s simulated, our compiled Newmark against scipy solve_ivp.

* ours: Newmark average acceleration, dt = 1e-4 s (the step study of
  docs/models/traction_swing.md: statistics change < 1 % when halved), 200,000 steps;
  the load precomputation (load library, both drums, 20 s) is timed separately;
* scipy: LSODA with a Python right-hand side calling the same compiled force and
  nonlinear functions, over a shorter window (``--scipy-duration``, default 2 s), timed and
  scaled linearly to 20 s, at the accuracy of our Newmark on that window (reference: our
  Newmark at dt/4).

Prints the ratio and writes benchmarks/results/traction_swing.json. Goal (issue 4): under
0.1 s per 20 s simulated on one core.

    .venv/bin/python benchmarks/traction_swing.py
"""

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

from shearer.config.loader import load_config
from shearer.models.traction_swing.config import TractionSwingConfig
from shearer.models.traction_swing.model import TractionSwing
from shearer.solvers import Newmark, TimeGrid, solve


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--scipy-duration", type=float, default=2.0)
    args = ap.parse_args(argv)
    cfg = load_config(TractionSwingConfig, preset="mg500-1130wd").settings
    model = TractionSwing(cfg)
    dt_ = 1e-4
    T = 20.0
    t = np.arange(int(round(T / dt_)) + 1) * dt_
    t0 = time.perf_counter()
    loads = model.loads(t)
    t_loads = time.perf_counter() - t0
    sys_ = model.system(t, loads)
    solve(sys_, Newmark(max_abs=10.0), TimeGrid(dt=dt_, duration=0.01))
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        solve(sys_, Newmark(max_abs=10.0), TimeGrid(dt=dt_, duration=T, save_every=10))
        best = min(best, time.perf_counter() - t0)

    # accuracy on the scipy window
    Ts = args.scipy_duration
    ref = solve(sys_, Newmark(max_abs=10.0), TimeGrid(dt=dt_ / 4, duration=Ts, save_every=40))
    ours = solve(sys_, Newmark(max_abs=10.0), TimeGrid(dt=dt_, duration=Ts, save_every=10))
    scale = np.max(np.abs(ref.q), axis=0) + 1e-12
    err_ours = float(np.max(np.abs(ours.q - ref.q) / scale))
    Minv = np.linalg.inv(sys_.M)
    F = np.zeros(13)
    f = np.zeros(13)
    Kt = np.zeros((13, 13))
    Ct = np.zeros((13, 13))

    def rhs(tt, y):
        q, v = np.ascontiguousarray(y[:13]), np.ascontiguousarray(y[13:])
        sys_.force(tt, sys_.params, F)
        f[:] = 0.0
        sys_.nonlinear(tt, q, v, sys_.params, f, Kt, Ct)
        a = Minv @ (F - sys_.C @ v - sys_.K @ q - f)
        return np.concatenate([v, a])

    t_eval = ref.t
    result = None
    for rtol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        t0 = time.perf_counter()
        r = solve_ivp(rhs, (0, Ts), np.zeros(26), method="LSODA", t_eval=t_eval, rtol=rtol,
                      atol=rtol * 1e-3 * np.concatenate([scale, scale * 100]))
        el = time.perf_counter() - t0
        err = float(np.max(np.abs(r.y[:13].T - ref.q) / scale))
        print(f"  LSODA rtol={rtol:.0e}: error {err:.2e} (ours {err_ours:.2e}), {el:.2f} s "
              f"for {Ts:g} s")
        result = (rtol, err, el)
        if err <= err_ours:
            break
    rtol, err_l, el = result
    lsoda_20 = el * T / Ts
    res = {"newmark_s_per_20s": best, "loads_s_per_20s": t_loads, "steps": int(T / dt_),
           "dt": dt_, "newmark_error": err_ours, "lsoda_rtol": rtol, "lsoda_error": err_l,
           "lsoda_s_per_20s_scaled": lsoda_20, "lsoda_window_s": Ts,
           "ratio_lsoda": lsoda_20 / best, "lsoda_matched": bool(err_l <= err_ours),
           "machine": f"{platform.platform()}",
           "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")}
    print(f"Newmark: {best:.3f} s per 20 s simulated ({int(T / dt_)} steps); loads "
          f"{t_loads:.3f} s")
    print(f"LSODA:   {lsoda_20:.1f} s per 20 s (scaled from {Ts:g} s), ratio "
          f"{lsoda_20 / best:.0f}x, error {err_l:.1e} vs ours {err_ours:.1e}")
    print(f"goal under 0.1 s per 20 s: {'MET' if best < 0.1 else 'NOT MET'}")
    out = Path(__file__).parent / "results" / "traction_swing.json"
    out.write_text(json.dumps(res, indent=2))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
