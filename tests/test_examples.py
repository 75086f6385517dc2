"""The examples (``examples/*.py``) run as a person runs them: ``python examples/NAME.py
--quick --out DIR`` in a subprocess, exit status 0, every file a ``wrote PATH`` line names
exists under DIR, and the printed numbers are sane. Parametrised over the glob, so a new
example is covered at once (the generic checks; add its own to ``CHECKS``)."""

from __future__ import annotations

import ast
import math
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "examples").glob("*.py"))
#: the engine's message when no local dask cluster can start here (a known absence)
NO_CLUSTER = "cannot start a local dask cluster"
NUMBER = r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?"


def _ids(paths):
    return [p.stem for p in paths]


def test_examples_found():
    assert {"cutting_arm", "traction_swing", "vertical_pitch", "speed_sweep"} <= {
        p.stem for p in EXAMPLES}


@pytest.mark.parametrize("path", EXAMPLES, ids=_ids(EXAMPLES))
def test_example_documented(path):
    doc = ast.get_docstring(ast.parse(path.read_text()))
    assert doc and len(doc.splitlines()) >= 3, f"{path.name}: module docstring"
    assert "--quick" in doc and "--out" in doc, f"{path.name}: how to run it"
    assert re.search(r"\b00\d\b", doc), f"{path.name}: which paper (000, 001, 002, ...)"


def _floats(pattern: str, text: str) -> list[tuple[float, ...]]:
    return [tuple(float(x) for x in m) if isinstance(m, tuple) else (float(m),)
            for m in re.findall(pattern, text, flags=re.MULTILINE)]


def _check_cutting_arm(text: str, out: Path):
    # group, natural Hz, damping ratio, steady period s, deviation %, transient s
    rows = _floats(rf"^\s+(\d)\s+({NUMBER})\s+({NUMBER})\s+({NUMBER})\s+({NUMBER}) %\s+"
                   rf"({NUMBER})", text)
    assert [int(r[0]) for r in rows] == [1, 2, 3, 4], text
    for g, fn, zeta, period, dev, transient in rows:
        assert abs(period / 2.05 - 1) < 0.02, f"group {g}: steady period {period} s"
        assert abs(dev - 100 * (period / 2.05 - 1)) < 0.01
        assert 0 < fn < 1 and 0 < zeta and 0 < transient < 30


def _check_machine(text: str, out: Path, paper_hz: dict, modes: dict, edited: str, shown,
                   rel: float):
    summary = pd.read_csv(out / "base" / "summary.csv").set_index("dof")
    for dof in paper_hz:  # dominant frequency of the simulated acceleration, as stored
        (f,), = _floats(rf"^\s+{dof}\s+.*?({NUMBER}) Hz\s+00\d Table", text)
        assert f > 0 and f == pytest.approx(summary.loc[dof, "dominant_hz"], abs=0.006)
    for what, target in modes.items():  # calibrated: the preset's modes near these
        (f,), = _floats(rf"{re.escape(what)}.*?mode \d+, ({NUMBER}) Hz", text)
        assert abs(f / target - 1) < rel, f"{what}: mode at {f} Hz, target {target}"
    assert edited in text, text
    for dof in shown:  # average vibration, base and edited
        (a, b), = _floats(rf"^\s+{dof}\s+\(\w+\)\s+({NUMBER})\s+({NUMBER})$", text)
        assert 0 < a < 0.1 and 0 < b < 0.1 and math.isfinite(a + b), f"{dof}: {a}, {b}"


def _check_traction_swing(text: str, out: Path):
    # the arm is fitted to the spectrum peak, its linear mode within 10 % (issue 13)
    _check_machine(text, out, {"gamma2": 16.74, "x4": 11.23}, {"ranging-arm mode": 16.74},
                   "traction speed 4 m/min, depth 500 mm", ("beta1", "gamma2", "x4"), 0.10)


def _check_vertical_pitch(text: str, out: Path):
    # the joints are fitted to the y12 spectrum peak (seed mean), the modes within 5 %
    _check_machine(text, out, {"y2": 14.24, "y12": 8.76},
                   {"rocker arm (y2)": 14.24, "walking box (y12)": 8.76},
                   "pitch 15 deg, f = 4", ("beta1", "y2", "y12"), 0.05)


def _check_speed_sweep(text: str, out: Path):
    (n, done, failed), = _floats(r"(\d+) runs \((\d+) done, (\d+) failed", text)
    assert n == done >= 2 and failed == 0, text
    rows = _floats(rf"^\s+({NUMBER})\s+({NUMBER})\s+({NUMBER})\s+({NUMBER})$", text)
    assert len(rows) == n and [r[0] for r in rows] == sorted(r[0] for r in rows)
    assert all(0 < v < 0.1 for r in rows for v in r[1:]), rows


CHECKS = {"cutting_arm": _check_cutting_arm, "traction_swing": _check_traction_swing,
          "vertical_pitch": _check_vertical_pitch, "speed_sweep": _check_speed_sweep}


@pytest.mark.parametrize("path", EXAMPLES, ids=_ids(EXAMPLES))
def test_example_runs(path, tmp_path):
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, str(path), "--quick", "--out", str(out)],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300)
    if proc.returncode != 0 and NO_CLUSTER in proc.stderr:
        pytest.skip(f"{path.name}: no local dask cluster here ({proc.stderr.strip()[-200:]})")
    assert proc.returncode == 0, f"{path.name} exited {proc.returncode}:\n{proc.stderr}"
    text = proc.stdout
    wrote = [Path(p) for p in re.findall(r"^wrote (.+)$", text, flags=re.MULTILINE)]
    assert wrote, f"{path.name} names no file it wrote:\n{text}"
    for p in wrote:
        assert p.is_relative_to(out), f"{p} is not under --out {out}"
        assert p.exists() and (any(p.iterdir()) if p.is_dir() else p.stat().st_size > 0), p
    pngs = [p for p in wrote if p.suffix == ".png"]
    assert pngs, f"{path.name} writes no figure"
    for p in pngs:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", p
    assert "nan" not in text.lower().split(), text
    check = CHECKS.get(path.stem)
    if check is not None:
        check(text, out)
