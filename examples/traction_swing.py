"""The 13-DOF traction-swing model of the MG500/1130WD (paper 000).

What it shows: ``shearer.run("traction-swing", speed=3, hardness=3, pitch=0)`` at the
base condition of 000 (v = 3 m/min, f = 3, pitch 0; preset ``mg500-1130wd``), the
dominant frequencies of the front ranging-arm (gamma2) and front walking-unit (x4)
accelerations against 000 Table 6 (16.74 Hz, 11.23 Hz), ``shearer.modes`` (the
linearised modes; the arm mode in the variant ``cylinder.variant = "printed"``, where the
preset's arm is calibrated to the 16.74 Hz spectrum peak under the broadband loads, issue
13), a spectrum figure of gamma2 and x4 (cf. 000 Fig. 8) with ``RunResult.plot_spectrum``,
and an edited configuration: a keyword option (``speed=4``) and a dotted key
(``overrides={"condition.depth": "500 mm"}``). Which variant reaches which Table 6 value,
and why: docs/models/traction_swing.md.

    python examples/traction_swing.py [--out DIR] [--quick]

Writes DIR/base/result.nc, DIR/base/summary.csv, DIR/edited_summary.csv, DIR/modes.csv
and DIR/spectra.png (default DIR: results/examples/traction_swing). ``--quick``: 2 s
runs instead of the preset's 20 s (steady window from 0.5 s instead of 5 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import shearer  # noqa: E402

MODEL = "traction-swing"
#: 000 Table 6, 'Test results': dominant frequency of the acceleration, Hz
PAPER_HZ = {"gamma2": ("front ranging-arm swing", 16.74), "x4": ("front walking unit", 11.23)}
QUICK_DURATION_S = 2.0


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/examples/traction_swing"))
    ap.add_argument("--quick", action="store_true", help="short runs for the test suite")
    args = ap.parse_args(argv)
    out = args.out
    options = {"duration": QUICK_DURATION_S} if args.quick else {}

    # the base condition of 000 (the preset's values, spelt out)
    base = shearer.run(MODEL, speed=3, hardness=3, pitch=0, out=out / "base", **options)
    sim = base.settings.simulation
    print(f"{MODEL} (paper 000), v = 3 m/min, f = 3, pitch 0: {sim.duration:g} s, "
          f"dt {sim.dt * 1e3:g} ms, statistics from {sim.steady_start:g} s")
    s = base.summary.set_index("dof")
    print("dominant frequency of the acceleration over the steady window:")
    for dof, (what, paper) in PAPER_HZ.items():
        print(f"  {dof:7s} {what:25s} {s.loc[dof, 'dominant_hz']:7.2f} Hz   "
              f"000 Table 6 (test): {paper:.2f} Hz")

    modes = shearer.modes(MODEL)
    modes.to_csv(out / "modes.csv", index=False)
    print("linearised modes (first 6 of 13): mode, frequency, DOF with the largest "
          "kinetic-energy share")
    for m in modes.head(6).itertuples():
        print(f"  {m.mode:2d}  {m.frequency_hz:8.3f} Hz  {m.dof} ({m.share:.0%})")
    # the arm's J_e is calibrated in the printed lift-cylinder variant (issue 13)
    printed = shearer.modes(MODEL, overrides={"cylinder.variant": "printed"})
    arm = printed[printed.dof == "beta1"].iloc[0]
    print(f"  front ranging-arm mode (cylinder.variant = printed): mode {arm['mode']}, "
          f"{arm.frequency_hz:.3f} Hz (000 Table 6: {PAPER_HZ['gamma2'][1]:.2f} Hz)")

    fig, axes = plt.subplots(1, len(PAPER_HZ), figsize=(11, 3.8))
    for ax, dof in zip(axes, PAPER_HZ, strict=True):
        base.plot_spectrum(dof, "acceleration", ax=ax)
        ax.axvline(PAPER_HZ[dof][1], color="grey", ls="--", lw=0.8, label="000 Table 6")
        ax.legend(fontsize=8)
    fig.suptitle("acceleration spectra at v = 3 m/min, f = 3 (cf. 000 Fig. 8)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "spectra.png", dpi=100)
    plt.close(fig)

    # an edited configuration: an option by name and a dotted key of the configuration
    edited = shearer.run(MODEL, speed=4, overrides={"condition.depth": "500 mm"}, **options)
    edited.summary.to_csv(out / "edited_summary.csv", index=False)
    c = edited.settings.condition
    print(f"edited: speed=4, condition.depth = 500 mm -> traction speed "
          f"{c.traction_speed * 60:g} m/min, depth {c.depth * 1e3:g} mm")
    e = edited.summary.set_index("dof")
    print("  average vibration       base      edited")
    for dof in ("beta1", "gamma2", "x4"):
        unit = f"({s.loc[dof, 'unit']})"
        print(f"  {dof:7s} {unit:5s}   {s.loc[dof, 'avg_vibration']:10.4e}  "
              f"{e.loc[dof, 'avg_vibration']:10.4e}")

    for name in ("base/result.nc", "base/summary.csv", "edited_summary.csv", "modes.csv",
                 "spectra.png"):
        print(f"wrote {out / name}")


if __name__ == "__main__":
    main()
