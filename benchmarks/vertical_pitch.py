"""Vertical-pitch model (001): 20 s simulated, our compiled Newmark against scipy solve_ivp.

* ours: Newmark average acceleration, dt = 1e-4 s (the step study of
  docs/models/vertical_pitch.md and tests/models/test_vertical_pitch_model.py: the
  statistics change < 1 % when the step is halved), 200,000 steps, best of 3, Newton
  tolerance of ``VerticalPitch.solver_settings``; the load
  precomputation (load library, both drums, 20 s) is timed separately;
* scipy: LSODA with a Python right-hand side calling the same compiled force and
  nonlinear (pin clearance) functions over a shorter window (``--scipy-duration``, default
  2 s), timed and scaled linearly to 20 s, at the accuracy of our Newmark on that window
  (reference: our Newmark at dt/4).

Prints the ratio and writes benchmarks/results/vertical_pitch.json. Goal (issue 5): under
0.1 s per 20 s simulated on one core.

    .venv/bin/python benchmarks/vertical_pitch.py
"""

from __future__ import annotations

import numpy as np
from machine_bench import run_benchmark

from shearer.config.loader import load_config
from shearer.models.vertical_pitch.config import VerticalPitchConfig
from shearer.models.vertical_pitch.model import VerticalPitch

DT = 1e-4
T = 20.0


def build(duration: float = T, dt_: float = DT):
    """(model, t, system) of the preset at the base condition."""
    model = VerticalPitch(load_config(VerticalPitchConfig, preset="mg500-1130wd").settings)
    t = np.arange(int(round(duration / dt_)) + 1) * dt_
    return model, t, model.system(t)


def main(argv=None):
    model = VerticalPitch(load_config(VerticalPitchConfig, preset="mg500-1130wd").settings)
    return run_benchmark(model, "vertical_pitch", model.solver_settings(), argv, DT, T)


if __name__ == "__main__":
    main()
