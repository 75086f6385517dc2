"""Are the simulated peaks of the machine models drum-load lines or modes?

Runs both machine models (000 traction-swing, 001 vertical-pitch) at the base condition
(v = 3 m/min, f = 3, pitch 0) three times, with the same time grid and seed:

* ``full``: the load library's drum loads as the models use them (pick sum over the
  lacing of ``[drum]`` plus the stochastic resistances of 004 Eq. 25-27);
* ``mean + random``: the revolution-periodic part replaced by its mean, i.e. the full load
  minus the same load without the stochastic part, plus that load's mean -- no lines at
  multiples of the drum frequency, the same random part;
* ``mean + 2 x random``: the random part doubled.

and prints the dominant frequency of the accelerations compared with 000 Table 6 and 001
Table 7. Diagnostic only: the models keep the full load.

    .venv/bin/python tools/scan_load_lines.py      # about 30 s
"""

from __future__ import annotations

import numpy as np

from shearer.analysis import dominant_frequency
from shearer.models.traction_swing.model import TractionSwing
from shearer.models.traction_swing.run import load as load_ts
from shearer.models.vertical_pitch.model import VerticalPitch
from shearer.models.vertical_pitch.parameters import DOF_NAMES as VP_DOFS
from shearer.models.vertical_pitch.run import load as load_vp
from shearer.solvers import Newmark, TimeGrid, solve

TARGETS = {"gamma2": 16.74, "x4": 11.23, "y2": 14.24, "y12": 8.76}  # 000 T6, 001 T7


def main() -> None:
    dt, T, start = 1e-4, 20.0, 5.0
    t = np.arange(int(round(T / dt)) + 1) * dt
    keep = t >= start
    print("| model | load | " + " | ".join(f"{d} Hz (target {f})" for d, f in TARGETS.items())
          + " |")
    print("|---|---|---|---|---|---|")
    cases = [("traction-swing", load_ts, TractionSwing, {"gamma2": 1, "x4": 4}),
             ("vertical-pitch", load_vp, VerticalPitch,
              {"y2": VP_DOFS.index("y2"), "y12": VP_DOFS.index("y12")})]
    for name, load, Model, dofs in cases:
        model = Model(load().settings)
        periodic = Model(load(overrides={"stochastic.enabled": False}).settings).loads(t)
        full = model.loads(t)
        mean = periodic.mean(axis=1, keepdims=True)
        settings = (model.solver_settings() if hasattr(model, "solver_settings")
                    else Newmark(max_abs=10.0))
        for label, loads in (("full", full), ("mean + random", mean + (full - periodic)),
                             ("mean + 2 x random", mean + 2 * (full - periodic))):
            sol = solve(model.system(t, loads), settings, TimeGrid(dt=dt, duration=T))
            cells = []
            for d in TARGETS:
                if d in dofs:
                    f = dominant_frequency(sol.a[keep, dofs[d]], dt, fmin=0.5)
                    ok = " (within 5 %)" if abs(f / TARGETS[d] - 1) <= 0.05 else ""
                    cells.append(f"{f:.2f}{ok}")
                else:
                    cells.append("")
            print(f"| {name} | {label} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
