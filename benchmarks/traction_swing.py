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

from machine_bench import run_benchmark

from shearer.config.loader import load_config
from shearer.models.traction_swing.config import TractionSwingConfig
from shearer.models.traction_swing.model import TractionSwing


def main(argv=None):
    model = TractionSwing(load_config(TractionSwingConfig, preset="mg500-1130wd").settings)
    return run_benchmark(model, "traction_swing", None, argv)


if __name__ == "__main__":
    main()
