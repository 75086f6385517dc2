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
import json
import time
from pathlib import Path

import numpy as np
from machine_bench import lsoda_versus_newmark, stamp, time_newmark

from shearer.config.loader import load_config
from shearer.models.traction_swing.config import TractionSwingConfig
from shearer.models.traction_swing.model import TractionSwing

DT = 1e-4
T = 20.0


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--scipy-duration", type=float, default=2.0)
    args = ap.parse_args(argv)
    model = TractionSwing(load_config(TractionSwingConfig, preset="mg500-1130wd").settings)
    t = np.arange(int(round(T / DT)) + 1) * DT
    t0 = time.perf_counter()
    loads = model.loads(t)
    t_loads = time.perf_counter() - t0
    sys_ = model.system(t, loads)
    best = time_newmark(sys_, DT, T)
    cmp_ = lsoda_versus_newmark(sys_, DT, args.scipy_duration)
    lsoda_20 = cmp_["lsoda_window_wall_s"] * T / args.scipy_duration
    res = {"newmark_s_per_20s": best, "loads_s_per_20s": t_loads, "steps": int(T / DT),
           "dt": DT, **cmp_, "lsoda_s_per_20s_scaled": lsoda_20,
           "ratio_lsoda": lsoda_20 / best, **stamp()}
    print(f"Newmark: {best:.3f} s per 20 s simulated ({int(T / DT)} steps); loads "
          f"{t_loads:.3f} s")
    print(f"LSODA:   {lsoda_20:.1f} s per 20 s (scaled from {args.scipy_duration:g} s), ratio "
          f"{lsoda_20 / best:.0f}x, error {cmp_['lsoda_error']:.1e} vs ours "
          f"{cmp_['newmark_error']:.1e}")
    print(f"goal under 0.1 s per 20 s: {'MET' if best < 0.1 else 'NOT MET'}")
    out = Path(__file__).parent / "results" / "traction_swing.json"
    out.write_text(json.dumps(res, indent=2) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
