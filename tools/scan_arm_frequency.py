"""Where the dominant frequency of the simulated front-arm acceleration comes from.

Runs the traction-swing model (000) at the base condition (v = 3 m/min, f = 3, pitch 0)
over the assumed parameters that set the arm's dynamics -- the equivalent second moment
J_e of the arm (Eq. 15), the bulk modulus of the lift cylinder (Eq. 11-14) and its loss
time -- and prints, per case, the linearised natural frequencies, the dominant frequency
of the simulated gamma2 and x4 accelerations (5-20 s) and whether the gamma2 peak is a
drum-load line (a multiple of the drum frequency 32/60 Hz within half a bin) or not.

    .venv/bin/python tools/scan_arm_frequency.py > scan.md     # about 1 minute

The table is quoted in docs/models/traction_swing.md ("Why the arm target is not met").
"""

from __future__ import annotations

import numpy as np

from shearer.analysis import dominant_frequency
from shearer.models.traction_swing.calibration import modes
from shearer.models.traction_swing.model import TractionSwing
from shearer.models.traction_swing.run import load

CASES = [
    # (J_e m^4, bulk modulus Pa, cylinder loss time)
    (5.5792e-5, 7e8, "20 ms"),   # the preset
    (5.5792e-5, 7e8, "1 ms"),
    (5.5792e-5, 7e8, "100 ms"),
    (5.5792e-5, 1.4e9, "20 ms"),
    (5.5792e-5, 1.1e10, "20 ms"),
    (2e-4, 1.4e9, "20 ms"),
    (5.6e-4, 7e8, "20 ms"),
    (5.6e-4, 7e8, "150 ms"),
    (1e-3, 1.1e10, "20 ms"),
    (5e-3, 1.1e10, "20 ms"),
]


def main() -> None:
    print("| J_e m^4 | beta_e Pa | cyl. loss | modes Hz (first 5) | gamma2 mode Hz "
          "| sim. gamma2 Hz | = n x f_drum | sim. x4 Hz |")
    print("|---|---|---|---|---|---|---|---|")
    for J, beta, loss in CASES:
        loaded = load(overrides={"arm.second_moment": J, "cylinder.bulk_modulus": beta,
                                 "cylinder.loss_time": loss})
        model = TractionSwing(loaded.settings)
        f, _, E = modes(model)
        sol, t = model.simulate()
        m = t >= loaded.settings.simulation.steady_start
        dt = float(t[1] - t[0])
        g2 = dominant_frequency(sol.a[m, 1], dt, fmin=0.5)
        x4 = dominant_frequency(sol.a[m, 4], dt, fmin=0.5)
        fd = loaded.settings.condition.drum_speed / (2 * np.pi)
        n = g2 / fd
        bin_hz = 1.0 / (t[m][-1] - t[m][0])
        line = f"{round(n)}" if abs(n - round(n)) * fd < bin_hz else "no"
        print(f"| {J:.3g} | {beta:.2g} | {loss} | {', '.join(f'{x:.2f}' for x in f[:5])} "
              f"| {f[np.argmax(E[1])]:.2f} | {g2:.2f} | {line} | {x4:.2f} |", flush=True)


if __name__ == "__main__":
    main()
