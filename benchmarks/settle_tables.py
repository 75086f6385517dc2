"""Settle 000 Table 6 and 001 Table 7 under the broadband drum loads (issue 13).

Every run: the MG500/1130WD preset with ``src/shearer/loads/data/broadband-loads.toml``
(crescent chip, chip formation, hard inclusions; since issue 13 the preset's own loads and
machine keys, which that file extends unchanged), 20 s, statistics over 5-20 s; the
quantity is ``welch_hz`` (peak of the smoothed Welch PSD of the acceleration, 0.5-100 Hz;
docs/calibration.md), averaged over load seeds 0..N-1 (the same seeds at every point).

Sub-commands (output is what docs/models/traction_swing.md and vertical_pitch.md quote):

    .venv/bin/python benchmarks/settle_tables.py dt          # dt-halving under the loads
    .venv/bin/python benchmarks/settle_tables.py scan-ts     # bounded search, 000 Table 6
    .venv/bin/python benchmarks/settle_tables.py scan-vp     # bounded search, 001 Table 7
    .venv/bin/python benchmarks/settle_tables.py scan-vp2    # walking / support joints apart
    .venv/bin/python benchmarks/settle_tables.py scan-ts2    # arm J_e 3e-4..8e-4 m^4
    .venv/bin/python benchmarks/settle_tables.py base        # the targets per variant, seed
    .venv/bin/python benchmarks/settle_tables.py predict     # 000 Fig. 9 / 001 Fig. 8
    .venv/bin/python benchmarks/settle_tables.py spread      # 001 walking box per seed
    .venv/bin/python benchmarks/settle_tables.py scan-vp3    # 001 rocker arm + walking
                                                             # box: every assumed key

``--seeds N`` (default 4), ``--workers W`` (default 1, processes).
"""

from __future__ import annotations

import argparse
import itertools
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

CONFIG = "src/shearer/loads/data/broadband-loads.toml"
TARGETS = {"traction-swing": {"x4": 11.23, "gamma2": 16.74},  # 000 Table 6
           "vertical-pitch": {"y12": 8.76, "y2": 14.24, "beta1": 14.24}}  # 001 Table 7
VARIANTS = {"traction-swing": ("physical", "lift_cylinder=printed"),
            "vertical-pitch": ("physical", "printed")}


def one(args):
    """(name, overrides, seed, stats) -> summary rows {dof: {stat: value}}."""
    name, over, seed, stats = args
    from shearer.models.pipeline import run_model
    from shearer.models.registry import get_model

    m = get_model(name)
    try:
        r = run_model(m, m.load(config=CONFIG, overrides={**over, "stochastic.seed": seed}))
    except Exception as exc:  # a point without equilibrium or diverging: reported
        return {"error": f"{type(exc).__name__}: {str(exc)[:80]}"}
    s = r.summary.set_index("dof")
    return {d: {k: float(s.loc[d, k]) for k in stats} for d in s.index}


def seeds_mean(pool, name, points, seeds, stats=("welch_hz",)):
    """Per point: {dof: {stat: [per seed]}} (or 'error')."""
    jobs = [(name, p, s, stats) for p in points for s in range(seeds)]
    res = list(pool.map(one, jobs))
    out = []
    for i in range(len(points)):
        rs = res[i * seeds:(i + 1) * seeds]
        if any("error" in r for r in rs):
            out.append(next(r["error"] for r in rs if "error" in r))
            continue
        out.append({d: {k: [r[d][k] for r in rs] for k in stats} for d in rs[0]})
    return out


def objective(row, targets):
    """Mean over seeds of sum_i r_i^2 / n, r_i = (ours - target) / (0.05 target)."""
    if isinstance(row, str):
        return np.inf
    r = [(np.asarray(row[d]["welch_hz"]) - t) / (0.05 * t) for d, t in targets.items()]
    return float(np.mean(np.sum(np.square(r), axis=0) / len(r)))


def variant(name, spec):
    from shearer.models.variants import variant_overrides

    return variant_overrides(name, "" if spec == "physical" else spec)


def report(name, keys, points, rows, targets):
    head = " | ".join(keys)
    print(f"| variant | {head} | " + " | ".join(f"{d} Hz (target {t})" for d, t in
                                               targets.items()) + " | J |")
    for (spec, p), row in zip(points, rows, strict=True):
        vals = " | ".join(f"{p[k]:.3g}" for k in keys)
        if isinstance(row, str):
            print(f"| {spec} | {vals} | {row} |")
            continue
        cells = []
        for d, t in targets.items():
            f = np.asarray(row[d]["welch_hz"])
            ok = "*" if np.all(np.abs(f - t) <= 0.05 * t) else ""
            cells.append(f"{f.mean():.2f} ({f.min():.2f}-{f.max():.2f}){ok}")
        print(f"| {spec} | {vals} | " + " | ".join(cells) +
              f" | {objective(row, targets):.3g} |", flush=True)


def grid(name, axes, pool, seeds):
    keys = list(axes)
    points, over = [], []
    for spec in VARIANTS[name]:
        for combo in itertools.product(*axes.values()):
            p = dict(zip(keys, combo, strict=True))
            points.append((spec, p))
            over.append({**variant(name, spec), **{k: str(v) for k, v in p.items()}})
    t = time.time()
    rows = seeds_mean(pool, name, over, seeds)
    report(name, keys, points, rows, TARGETS[name])
    print(f"({len(over)} points x {seeds} seeds, {time.time() - t:.0f} s)")
    return points, rows


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=("dt", "scan-ts", "scan-vp", "scan-vp2", "scan-ts2",
                                     "base", "predict", "spread", "scan-vp3"))
    ap.add_argument("--points", type=int, default=60, help="scan-vp3: sample points")
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--set", nargs="*", default=[], help="KEY=VALUE for every run")
    ap.add_argument("--model", choices=tuple(TARGETS), help="predict: one model only")
    a = ap.parse_args(argv)
    fixed = dict(s.split("=", 1) for s in a.set)
    with ProcessPoolExecutor(a.workers) as pool:
        if a.what == "scan-ts":
            grid("traction-swing", {
                "arm.second_moment": [5.58e-5, 2e-4, 1e-3, 5e-3],
                "cylinder.bulk_modulus": [5e8, 7e8, 1.5e9],
                "cylinder.loss_time": [0.005, 0.02, 0.1]}, pool, a.seeds)
        elif a.what == "scan-vp":
            grid("vertical-pitch", {
                "vertical.support_traction": [2e7, 3e7, 4e7, 5.78e7, 1e8, 3e8, 1e9],
                "vertical.arm_second_moment": [1e-4, 4.9e-4, 2e-3, 1e-2]}, pool, a.seeds)
        elif a.what == "scan-ts2":  # the arm J_e between the lines 9.6 and 19.2 Hz
            grid("traction-swing", {
                "arm.second_moment": [3e-4, 4e-4, 5e-4, 5.7e-4, 6.5e-4, 8e-4],
                "cylinder.bulk_modulus": [7e8, 1.5e9]}, pool, a.seeds)
        elif a.what == "scan-vp2":  # the two joint groups apart, physical variant only
            VARIANTS["vertical-pitch"] = ("physical",)
            grid("vertical-pitch", {
                "vertical.walking_traction": [1e7, 2e7, 3e7, 5e7],
                "vertical.support_traction": [3e8, 1e9, 3e9],
                "vertical.arm_second_moment": [3e-4, 4.9e-4, 8e-4]}, pool, a.seeds)
        elif a.what == "base":  # the file as shipped, per variant and seed
            for name in TARGETS:
                specs = VARIANTS[name] + (("printed", "tie_rods=printed")
                                          if name == "traction-swing" else ())
                for spec in specs:
                    row = seeds_mean(pool, name, [{**fixed, **variant(name, spec)}],
                                     a.seeds, ("welch_hz", "acc_mean"))[0]
                    if isinstance(row, str):
                        print(f"| {name} | {spec} | {row} |")
                        continue
                    print(f"| {name} | {spec} | " + " | ".join(
                        f"{d} " + ", ".join(f"{x:.2f}" for x in row[d]["welch_hz"])
                        + f" (mean {np.mean(row[d]['welch_hz']):.2f}, target {t}; "
                        f"acc_mean {np.mean(row[d]['acc_mean']):.3g})"
                        for d, t in TARGETS[name].items()) + " |", flush=True)
        elif a.what == "spread":
            spread(pool, a.seeds, fixed)
        elif a.what == "scan-vp3":
            scan_vp3(pool, a.points, a.seeds, fixed)
        elif a.what == "dt":
            for name in TARGETS:
                rows = seeds_mean(pool, name, [{**fixed, "simulation.dt": dt}
                                               for dt in ("0.1 ms", "0.05 ms")], a.seeds,
                                  ("welch_hz", "dominant_hz", "acc_rms"))
                for d in rows[0]:
                    print(name, d, *(f"{k} {np.mean(rows[0][d][k]):.4g} / "
                                     f"{np.mean(rows[1][d][k]):.4g}" for k in rows[0][d]))
        else:
            predict(pool, a.seeds, fixed, (a.model,) if a.model else tuple(TARGETS))


def predict(pool, seeds, fixed, models):
    """000 Fig. 9 and 001 Fig. 8 conditions: speed 1.5-3.5 m/min (hardness 3), hardness
    3-5 (speed 3), pitch 0-30 deg; avg_vibration and acc_rms of each DOF, seed means."""
    conds = ([("speed", f"{v} m/min", {"condition.traction_speed": f"{v} m/min"})
              for v in (1.5, 2.0, 2.5, 3.0, 3.5)]
             + [("hardness", f"{f}", {"condition.hardness": f}) for f in (3.0, 4.0, 5.0)]
             + [("pitch", f"{p} deg", {"operation.pitch": f"{p} deg"})
                for p in (0, 10, 20, 30)])
    for name in models:
        over = [{**fixed, **{k: str(v) for k, v in c[2].items()}} for c in conds]
        rows = seeds_mean(pool, name, over, seeds, ("avg_vibration", "acc_rms", "welch_hz"))
        dofs = list(next(r for r in rows if not isinstance(r, str)))
        print(f"\n{name}: avg_vibration (seed mean) per condition")
        print("| sweep | value | " + " | ".join(dofs) + " |")
        for c, r in zip(conds, rows, strict=True):
            if isinstance(r, str):
                print(f"| {c[0]} | {c[1]} | {r} |")
                continue
            print(f"| {c[0]} | {c[1]} | " + " | ".join(
                f"{np.mean(r[d]['avg_vibration']):.3g}" for d in dofs) + " |")
        print(f"\n{name}: acc_rms (seed mean) per condition")
        for c, r in zip(conds, rows, strict=True):
            if not isinstance(r, str):
                print(f"| {c[0]} | {c[1]} | " + " | ".join(
                    f"{np.mean(r[d]['acc_rms']):.3g}" for d in dofs) + " |")
        print(f"\n{name}: welch_hz (seed mean) per condition")
        for c, r in zip(conds, rows, strict=True):
            if not isinstance(r, str):
                print(f"| {c[0]} | {c[1]} | " + " | ".join(
                    f"{np.mean(r[d]['welch_hz']):.3g}" for d in dofs) + " |")


#: 001 Table 7 under the broadband loads, every assumed (or mode-calibrated) key of the
#: vertical-pitch model that sets its modes below 30 Hz, with its plausible range
#: (docs/models/vertical_pitch.md, "Rocker arm and walking box together"); log: sampled
#: in log space
VP3_RANGES = {
    "vertical.support_traction": (2e7, 3e9, True),    # bolted joints + housing, N/m
    "vertical.walking_traction": (1e7, 3e9, True),    # same joints, walking box side
    "vertical.arm_second_moment": (1e-4, 1e-2, True),  # rocker-arm section, m^4
    "vertical.tie_bar_spacing": (0.5, 2.0, False),    # a of 001 Table 1, m
    "vertical.traction_length": (1.5, 3.5, False),    # r of 001 Table 1, m
    "vertical.traction_pitch_inertia": (3000.0, 15000.0, False),  # kg m^2
    "vertical.pin_hole_radius": (0.08005, 0.0805, False),  # 0.1-1 mm diametral clearance
    "damping.loss_time": (2e-4, 5e-3, True),          # c = eta k of the joints, s
}


def vp3_miss(row):
    """(miss, reading): the larger relative miss of the seed means of y12 (8.76 Hz) and of
    the rocker arm (14.24 Hz) in its better reading, y2 or beta1."""
    if isinstance(row, str):
        return np.inf, "-"
    walk = abs(np.mean(row["y12"]["welch_hz"]) / 8.76 - 1)
    arm = {d: abs(np.mean(row[d]["welch_hz"]) / 14.24 - 1) for d in ("y2", "beta1")}
    best = min(arm, key=arm.get)
    return max(walk, arm[best]), best


def scan_vp3(pool, n, seeds, fixed):
    """Latin hypercube (scipy.stats.qmc, seed 13) of ``n`` points over VP3_RANGES, each
    point on load seeds 0 and 1; the 8 points of least miss then on seeds 0..seeds-1."""
    from scipy.stats import qmc

    keys = list(VP3_RANGES)
    u = qmc.LatinHypercube(d=len(keys), seed=13).random(n)
    pts = []
    for row in u:
        p = {}
        for k, x in zip(keys, row, strict=True):
            lo, hi, log = VP3_RANGES[k]
            p[k] = float(np.exp(np.log(lo) + x * np.log(hi / lo)) if log else lo + x * (hi - lo))
        pts.append(p)
    t = time.time()
    rows = seeds_mean(pool, "vertical-pitch", [{**fixed, **p} for p in pts], min(2, seeds))
    misses = [vp3_miss(r) for r in rows]
    order = np.argsort([m[0] for m in misses])
    print(f"stage 1: {n} points x {min(2, seeds)} seeds, {time.time() - t:.0f} s")
    print("| # | " + " | ".join(k.split(".")[1] for k in keys) +
          " | y12 | y2 | beta1 | miss |")
    for i in order:
        r = rows[i]
        cells = (["-"] * 3 if isinstance(r, str) else
                 [f"{np.mean(r[d]['welch_hz']):.2f}" for d in ("y12", "y2", "beta1")])
        print(f"| {i} | " + " | ".join(f"{pts[i][k]:.3g}" for k in keys) + " | " +
              " | ".join(cells) + f" | {misses[i][0]:.3f} ({misses[i][1]}) |", flush=True)
    top = [int(i) for i in order[:8] if np.isfinite(misses[i][0])]
    rows4 = seeds_mean(pool, "vertical-pitch", [{**fixed, **pts[i]} for i in top], seeds)
    print(f"\nstage 2: the {len(top)} best on seeds 0-{seeds - 1}")
    for i, r in zip(top, rows4, strict=True):
        m = vp3_miss(r)
        cells = ("; ".join(f"{d} " + ", ".join(f"{x:.2f}" for x in r[d]["welch_hz"])
                           for d in ("y12", "y2", "beta1")) if not isinstance(r, str) else r)
        print(f"| {i} | {cells} | miss {m[0]:.3f} ({m[1]}) |", flush=True)


def _y12_psd(args):
    """(overrides, seed) -> (welch_hz, PSD peak 7.0-9.2 Hz, its Hz, PSD at the 9.6 Hz
    line, 9.3-9.9 Hz) of the y12 acceleration over the steady window."""
    over, seed = args
    from shearer.analysis.spectra import psd_welch
    from shearer.models.pipeline import run_model
    from shearer.models.registry import get_model

    m = get_model("vertical-pitch")
    r = run_model(m, m.load(config=CONFIG, overrides={**over, "stochastic.seed": seed}))
    ds = r.dataset
    a = ds.acceleration.sel(dof="y12").where(ds.time >= 5.0, drop=True).values
    ps = psd_welch(a, float(ds.attrs["dt_s"]))
    f, p = ps.freq, ps.psd
    lo = (f >= 7.0) & (f <= 9.2)
    li = (f >= 9.3) & (f <= 9.9)
    s = r.summary.set_index("dof")
    return (float(s.loc["y12", "welch_hz"]), float(p[lo].max()), float(f[lo][np.argmax(p[lo])]),
            float(p[li].max()), float(f[1] - f[0]), float(s.loc["y2", "welch_hz"]),
            float(s.loc["beta1", "welch_hz"]))


def spread(pool, seeds, fixed):
    """001 walking box on the preset, per load seed: which of the two peaks of the y12
    PSD -- the heave mode near 8.5 Hz or the 9.6 Hz drum line -- is the larger."""
    res = list(pool.map(_y12_psd, [(fixed, s) for s in range(seeds)]))
    print("| seed | welch_hz y12 | PSD peak 7-9.2 Hz (at Hz) | PSD 9.6 Hz line | "
          "line / mode | welch_hz y2 | welch_hz beta1 |")
    for s, (w, pm, fm, pl, _df, y2, b1) in enumerate(res):
        print(f"| {s} | {w:.2f} | {pm:.3g} ({fm:.2f}) | {pl:.3g} | {pl / pm:.2f} | {y2:.2f} |"
              f" {b1:.2f} |")
    w = np.array([r[0] for r in res])
    ratio = np.array([r[3] / r[1] for r in res])
    print(f"bin {res[0][4]:.3f} Hz; welch_hz mean {w.mean():.2f}, std {w.std(ddof=1):.2f};"
          f" within 5 % of 8.76: {int(np.sum(np.abs(w / 8.76 - 1) <= 0.05))} of {seeds};"
          f" line/mode ratio mean {ratio.mean():.2f}, std {ratio.std(ddof=1):.2f},"
          f" log std {np.log(ratio).std(ddof=1):.2f}")


if __name__ == "__main__":
    main()
