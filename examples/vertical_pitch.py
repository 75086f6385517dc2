"""The 13-DOF vertical-pitch model of the MG500/1130WD (paper 001).

What it shows: ``shearer.run("vertical-pitch", speed=3, hardness=3, pitch=0)`` at the
base condition of 001 (v = 3 m/min, f = 3, pitch 0; preset ``mg500-1130wd``), the
dominant frequencies of the front rocker-arm (y2) and front walking-box (y12)
accelerations against 001 Table 7 (14.24 Hz, 8.76 Hz), ``shearer.modes`` (the
linearised modes near them: since issue 13 the joints are calibrated to the y12 spectrum
peak under the broadband loads, over four load seeds, and the rocker arm is not reached
with it), a spectrum figure of y2 and y12 (cf. 001 Fig. 7) with
``RunResult.plot_spectrum``, and an edited configuration: a keyword option (``pitch=15``,
001 Fig. 8c) and a dotted key (``overrides={"condition.hardness": 4}``, 001 Fig. 8b). What
the search over the assumed values found: docs/models/vertical_pitch.md.

    python examples/vertical_pitch.py [--out DIR] [--quick]

Writes DIR/base/result.nc, DIR/base/summary.csv, DIR/edited_summary.csv, DIR/modes.csv
and DIR/spectra.png (default DIR: results/examples/vertical_pitch). ``--quick``: 2 s
runs instead of the preset's 20 s (steady window from 0.5 s instead of 5 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import shearer  # noqa: E402

MODEL = "vertical-pitch"
#: 001 Table 7, 'Experimental value': dominant frequency of the acceleration, Hz
PAPER_HZ = {"y2": ("front rocker arm", 14.24), "y12": ("front walking box", 8.76)}
QUICK_DURATION_S = 2.0


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/examples/vertical_pitch"))
    ap.add_argument("--quick", action="store_true", help="short runs for the test suite")
    args = ap.parse_args(argv)
    out = args.out
    options = {"duration": QUICK_DURATION_S} if args.quick else {}

    # the base condition of 001 (the preset's values, spelt out)
    base = shearer.run(MODEL, speed=3, hardness=3, pitch=0, out=out / "base", **options)
    sim = base.settings.simulation
    print(f"{MODEL} (paper 001), v = 3 m/min, f = 3, pitch 0: {sim.duration:g} s, "
          f"dt {sim.dt * 1e3:g} ms, statistics from {sim.steady_start:g} s")
    s = base.summary.set_index("dof")
    print("dominant frequency of the acceleration over the steady window:")
    for dof, (what, paper) in PAPER_HZ.items():
        print(f"  {dof:7s} {what:25s} {s.loc[dof, 'dominant_hz']:7.2f} Hz   "
              f"001 Table 7 (measured): {paper:.2f} Hz")

    modes = shearer.modes(MODEL)
    modes.to_csv(out / "modes.csv", index=False)
    print("linearised modes (first 6 of 13): mode, frequency, DOF with the largest "
          "kinetic-energy share")
    for m in modes.head(6).itertuples():
        print(f"  {m.mode:2d}  {m.frequency_hz:8.3f} Hz  {m.dof} ({m.share:.0%})")
    for dof, (what, paper) in PAPER_HZ.items():
        m = modes.loc[(modes.frequency_hz - paper).abs().idxmin()]
        print(f"  mode nearest the {paper:.2f} Hz of the {what} ({dof}): mode {m['mode']}, "
              f"{m.frequency_hz:.3f} Hz")

    fig, axes = plt.subplots(1, len(PAPER_HZ), figsize=(11, 3.8))
    for ax, dof in zip(axes, PAPER_HZ, strict=True):
        base.plot_spectrum(dof, "acceleration", ax=ax)
        ax.axvline(PAPER_HZ[dof][1], color="grey", ls="--", lw=0.8, label="001 Table 7")
        ax.legend(fontsize=8)
    fig.suptitle("acceleration spectra at v = 3 m/min, f = 3 (cf. 001 Fig. 7)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "spectra.png", dpi=100)
    plt.close(fig)

    # an edited configuration: an option by name and a dotted key of the configuration
    edited = shearer.run(MODEL, pitch=15, overrides={"condition.hardness": 4}, **options)
    edited.summary.to_csv(out / "edited_summary.csv", index=False)
    st = edited.settings
    print(f"edited: pitch=15, condition.hardness = 4 -> pitch "
          f"{st.operation.pitch * 180 / 3.141592653589793:g} deg, f = "
          f"{st.condition.hardness:g}")
    e = edited.summary.set_index("dof")
    print("  average vibration       base      edited")
    for dof in ("beta1", "y2", "y12"):
        unit = f"({s.loc[dof, 'unit']})"
        print(f"  {dof:7s} {unit:5s}   {s.loc[dof, 'avg_vibration']:10.4e}  "
              f"{e.loc[dof, 'avg_vibration']:10.4e}")

    for name in ("base/result.nc", "base/summary.csv", "edited_summary.csv", "modes.csv",
                 "spectra.png"):
        print(f"wrote {out / name}")


if __name__ == "__main__":
    main()
