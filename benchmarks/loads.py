"""Drum-load histories: 20 s at 10 kHz for both drums of the mg500-1130wd preset.

Times the compiled kernel (deterministic and with stochastic pick resistances) against a
numpy-vectorised evaluation of the same deterministic sums in the same run, prints the
ratio and writes benchmarks/results/loads.json. Goal (issue 3): well under 1 s.

Issue 13: the preset's loads, the broadband ones since issue 13 (crescent chip, chip
formation, hard inclusions, 004 random parts), against the loads of before (the same
preset with the options set off: average chip, neither chips nor inclusions, the same
random parts), in the same run, interleaved, each the minimum of 3 in CPU time
(time.process_time: the machine is shared, wall time measures the other users) and, for
reference, in wall time. Goal: the new loads add at most 0.2 s to a 20 s run.

    .venv/bin/python benchmarks/loads.py
"""

from __future__ import annotations

import datetime as dt
import json
import math
import platform
import time
from pathlib import Path

import numpy as np

from shearer.config.loader import load_config
from shearer.loads.config import LoadsConfig
from shearer.loads.model import drum_condition, drum_model
from shearer.loads.picks import coal_arc
from shearer.loads.resistance import core_arguments
from shearer.loads.run import load_histories


def numpy_forces(cfg, t, drum):
    """Reference: the same sums with numpy broadcasting (average chip thickness)."""
    model = drum_model(cfg, drum)
    cond = drum_condition(cfg, drum)
    _, z, ph, sp = model.geometry.pick_table()
    lo, hi = coal_arc(model.geometry.radius, cond.band_low, cond.band_high)
    A, sin_a, k_b, dz, dy, c1, c2, c3, t_cm = core_arguments(cond.hardness, model.picks)
    hmax = cond.traction_speed / (cond.drum_speed / (2 * math.pi) * sp)
    h = hmax * (math.cos(lo) - math.cos(hi)) / (hi - lo)
    b_cm = 2 * 0.45 * np.sqrt(h * 100) * sin_a
    zz = A * h * (0.3 + 0.35 * b_cm) + dz
    yy = k_b * (zz - dz) + dy
    xx = zz * (c1 / (h * 100 + c2) + c3) * h * 100 / t_cm
    web = z <= cond.depth + 1e-12
    out = np.zeros((t.size, 4))
    for s in range(0, t.size, 20000):
        tt = t[s:s + 20000, None]
        phi = (ph[None, :] + cond.drum_speed * tt) % (2 * math.pi)
        on = (phi >= lo) & (phi <= hi) & web[None, :]
        c, sn = np.cos(phi) * on, np.sin(phi) * on
        out[s:s + 20000, 0] = c @ zz + sn @ yy
        out[s:s + 20000, 1] = -(sn @ zz) + c @ yy
        out[s:s + 20000, 2] = on @ xx
        out[s:s + 20000, 3] = model.geometry.radius * (on @ zz)
    return out


def best(fn, n=3, clock=time.perf_counter):
    b = math.inf
    for _ in range(n):
        t0 = clock()
        fn()
        b = min(b, clock() - t0)
    return b


#: the loads of before issue 13, by switching the preset's options off explicitly
OLD_LOADS = {"condition.chip_mode": "average", "stochastic.chips.enabled": False,
             "stochastic.inclusions.enabled": False}


def main():
    t = np.arange(200_001) * 1e-4
    det = load_config(LoadsConfig, preset="mg500-1130wd",
                      overrides={"stochastic.enabled": False,
                                 "condition.chip_mode": "average"}).settings
    sto = load_config(LoadsConfig, preset="mg500-1130wd", overrides=OLD_LOADS).settings
    load_histories(det, t[:10])
    load_histories(sto, t[:10])
    ours_det = best(lambda: load_histories(det, t))
    ours_sto = best(lambda: load_histories(sto, t))
    ref = best(lambda: [numpy_forces(det, t, d) for d in ("front", "rear")], 1)
    new = load_config(LoadsConfig, preset="mg500-1130wd").settings
    assert new.stochastic.chips.enabled and new.condition.chip_mode == "local"
    load_histories(new, t[:10])
    t_old, t_new, w_old, w_new = math.inf, math.inf, math.inf, math.inf
    cpu = time.process_time
    for _ in range(3):  # interleaved: the same machine load for both
        t_old = min(t_old, best(lambda: load_histories(sto, t), 1, cpu))
        t_new = min(t_new, best(lambda: load_histories(new, t), 1, cpu))
        w_old = min(w_old, best(lambda: load_histories(sto, t), 1))
        w_new = min(w_new, best(lambda: load_histories(new, t), 1))
    h = load_histories(det, t)
    agree = max(np.max(np.abs(h[i, 0] - numpy_forces(det, t, d)))
                for i, d in enumerate(("front", "rear"))) / np.max(np.abs(h))
    res = {"samples": int(t.size), "drums": 2, "compiled_deterministic_s": ours_det,
           "compiled_stochastic_s": ours_sto, "numpy_deterministic_s": ref,
           "ratio_numpy_over_compiled": ref / ours_det, "max_rel_difference": float(agree),
           "old_loads_cpu_s": t_old, "new_loads_cpu_s": t_new,
           "new_minus_old_cpu_s": t_new - t_old, "ratio_new_over_old": t_new / t_old,
           "old_loads_wall_s": w_old, "new_loads_wall_s": w_new,
           "machine": f"{platform.platform()}, {platform.processor() or platform.machine()}",
           "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")}
    print(f"20 s at 10 kHz, two drums ({t.size} samples each)")
    print(f"  compiled, deterministic : {ours_det:.3f} s")
    print(f"  compiled, stochastic    : {ours_sto:.3f} s")
    print(f"  numpy, deterministic    : {ref:.3f} s  ({ref / ours_det:.1f}x slower)")
    print(f"  max relative difference : {agree:.1e}")
    print(f"goal: well under 1 s -> {'MET' if ours_sto < 1.0 else 'NOT MET'}")
    print("issue 13, the preset's broadband loads against the old ones (CPU time, min of 3,"
          " interleaved):")
    print(f"  old (average chip, no chips, no inclusions): {t_old:.3f} s CPU "
          f"({w_old:.3f} s wall)")
    print(f"  new (crescent chip, chips, inclusions)     : {t_new:.3f} s CPU "
          f"({w_new:.3f} s wall)  ({t_new / t_old:.2f}x, +{t_new - t_old:.3f} s)")
    print(f"goal: at most +0.2 s -> {'MET' if t_new - t_old <= 0.2 else 'NOT MET'}")
    out = Path(__file__).parent / "results" / "loads.json"
    out.write_text(json.dumps(res, indent=2))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
