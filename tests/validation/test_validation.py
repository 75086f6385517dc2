import math
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from shearer.errors import ConfigError
from shearer.validation import judge, read_cases, run_validation, write_validation
from shearer.validation.cases import COLUMNS, case_files
from shearer.validation.consistency import consistency_table

PAPERS = Path(__file__).resolve().parents[2].parent / "shared" / "papers"
PAPER_FILES = ("000_c1c659a3fc205515.txt", "001_f12735600ecbeec0.txt",
               "002_b21e3076289ec13e.txt", "003_86b3d6a6d6a9e73d.txt",
               "004_b050cfbeeb357ad9.txt")


def _numbers_in(text: str) -> set[float]:
    return {abs(float(m)) for m in re.findall(r"-?\d+(?:\.\d+)?", text)}


def test_shipped_cases_cite_a_paper_and_the_number_is_printed_there():
    cases = read_cases()
    assert len(cases) >= 30 and cases.case.is_unique
    for r in cases.itertuples():
        paper = next((p for p in PAPER_FILES if r.source.startswith(p)), None)
        assert paper is not None, f"{r.case}: source does not start with a paper file"
        assert r.description and r.quantity
        if PAPERS.is_dir():
            assert abs(r.published) in _numbers_in((PAPERS / paper).read_text()), r.case
    if not PAPERS.is_dir():
        pytest.skip(f"paper copies not found at {PAPERS}; citations checked by file name only")


def _write(path, rows, columns=COLUMNS):
    pd.DataFrame(rows, columns=list(columns)).to_csv(path, index=False)
    return path


def _row(case="c", published="47.38", tolerance="1.0", check="rel", model="drum-loads",
         target="traditional:3:x", basis="calibrated"):
    return [case, "000_c1c659a3fc205515.txt Table 1", "load", published, "kN", tolerance,
            check, model, target, "a sentence", "", basis]


@pytest.mark.parametrize("row, message", [
    (_row(published="lots"), "published must be a number"),
    (_row(tolerance="-1"), "tolerance must be finite and >= 0"),
    (_row(model="gearbox"), "model must be one of"),
    (_row(check="close"), "check must be rel or sign_rel"),
    (_row(basis="fitted"), "basis must be one of input, calibrated, predicted"),
])
def test_bad_case_table_names_file_row_and_reason(tmp_path, row, message):
    path = _write(tmp_path / "bad.csv", [row])
    with pytest.raises(ConfigError, match=message) as err:
        read_cases([path])
    assert "bad.csv" in str(err.value) and "row 2 (c)" in str(err.value)


def test_missing_column_and_duplicate_ids(tmp_path):
    path = _write(tmp_path / "m.csv", [_row()[:-1]], COLUMNS[:-1])
    with pytest.raises(ConfigError, match="missing column"):
        read_cases([path])
    path = _write(tmp_path / "d.csv", [_row(), _row()])
    with pytest.raises(ConfigError, match="duplicate case id"):
        read_cases([path])


def test_judge_checks_size_and_sign():
    assert judge(10.0, 10.4, 0.05, "rel") == (pytest.approx(0.04), True)
    assert judge(10.0, 10.6, 0.05, "rel")[1] is False
    assert judge(-0.2, 0.2, 10.0, "rel")[1] is True      # size only
    assert judge(-0.2, 0.2, 10.0, "sign_rel")[1] is False  # wrong sign
    rel, ok = judge(1.0, float("nan"), 1.0, "rel")
    assert math.isnan(rel) and not ok


def test_run_validation_converts_units_and_judges(tmp_path):
    rows = [_row("load"), _row("walk-acc", "-0.185", "0.1", "sign_rel", "traction-swing",
                               "x4:acc_mean")]
    rows[1][4] = "mm/s^2"
    res = run_validation(read_cases([_write(tmp_path / "c.csv", rows)]), duration=2.0)
    assert list(res.case) == ["load", "walk-acc"]
    from shearer.models.traction_swing import run as ts

    summary = ts.run(ts.load("mg500-1130wd", None, {
        "condition.traction_speed": "3 m/min", "condition.hardness": 3.0,
        "operation.pitch": "0 deg", "simulation.duration": 2.0,
        "simulation.steady_start": 0.5})).summary
    acc = float(summary[summary.dof == "x4"].acc_mean.iloc[0])
    assert res.ours.iloc[1] == pytest.approx(1000 * acc)  # m/s^2 -> mm/s^2
    for r in res.itertuples(index=False):
        assert r.rel_error == pytest.approx((r.ours - r.published) / abs(r.published))
    paths = write_validation(res, tmp_path / "out")
    out = pd.read_csv(paths["csv"])
    assert list(out.columns[:9]) == ["case", "source", "quantity", "published", "ours",
                                     "rel_error", "tolerance", "pass", "basis"]
    html = paths["html"].read_text()
    assert "walk-acc" in html and "Consistency of the published numbers" in html
    assert "<script" not in html  # no figures: no plotly.js


def test_consistency_ratio_is_the_narrow_band_identity():
    t = consistency_table()
    src = pd.read_csv(Path(case_files()[0]).parent / "consistency.csv")
    assert len(t) == len(src) >= 4
    to_si = {"mm": 1e-3, "rad": 1.0, "mm/s^2": 1e-3, "rad/s^2": 1.0}
    for r, s in zip(t.itertuples(), src.itertuples(), strict=True):
        a = (2 * math.pi * s.frequency) ** 2 * s.x_amplitude * to_si[s.x_unit]
        assert r.ratio == pytest.approx(a / (s.a_amplitude * to_si[s.a_unit]), rel=1e-9)
        assert r.consistent == (0.5 <= r.ratio <= 2.0)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "shearer.cli", "validate", *args],
                          capture_output=True, text=True, timeout=120,
                          env={"COLUMNS": "200", "PATH": "/usr/bin:/bin"})


def test_validate_exit_codes(tmp_path):
    good = _write(tmp_path / "good.csv", [_row("ok")])
    bad = _write(tmp_path / "bad.csv", [_row("off", published="1e6", tolerance="0.01")])
    broken = _write(tmp_path / "broken.csv", [_row("x", model="gearbox")])
    r = _cli("--cases", str(good), "--out", str(tmp_path / "o"))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "1 of 1 cases pass" in r.stdout
    assert (tmp_path / "o" / "validation.html").exists()
    r = _cli("--cases", str(good), "--cases", str(bad))
    assert r.returncode == 1 and "1 of 2 cases pass" in r.stdout and "FAIL" in r.stdout
    r = _cli("--cases", str(broken))
    assert r.returncode == 2 and "broken.csv" in r.stderr and "Traceback" not in r.stderr


def test_every_shipped_case_says_what_it_proves():
    """The basis of each shipped case (issue 13): the 002 period is an input (the preset's
    drum speed is 2 pi / 2.05 s), the Table 1/2 loads and the Table 6/7 mode frequencies are
    fit targets, the accelerations of Tables 6/7 and the 002 transients are predictions."""
    from shearer.validation import basis_counts

    cases = read_cases()
    by_case = dict(zip(cases.case, cases.basis, strict=True))
    assert {by_case[f"002-period-g{g}"] for g in range(1, 5)} == {"input"}
    assert {b for c, b in by_case.items() if c.startswith(("000-T1", "000-T2"))} == {
        "calibrated"}
    assert by_case["000-T6-walk-freq"] == by_case["001-T7-arm-freq"] == "calibrated"
    assert by_case["000-T6-arm-acc"] == by_case["002-transient-g2"] == "predicted"
    counts = basis_counts(cases.assign(**{"pass": False}))
    assert counts.cases.sum() == len(cases) and list(counts.basis) == ["input", "calibrated",
                                                                        "predicted"]


def test_tables_6_and_7_are_given_per_variant():
    """Every case of 000 Table 6 and 001 Table 7 is given in the physical variant (no
    suffix) and in each printed one (``@VARIANT``, column variant); the 001 rocker-arm
    acceleration and frequency in both readings of the column (rad/s^2: the drum swing
    beta1; the text's mm/s^2: y2)."""
    from shearer.models.variants import variant_overrides

    cases = read_cases()
    machine = cases[cases.model.isin(["traction-swing", "vertical-pitch"])]
    base = machine[machine.variant == ""]
    for r in machine.itertuples():
        variant_overrides(r.model, r.variant)  # every variant is one the model has
        head, _, suffix = r.case.partition("@")
        assert suffix == r.variant and head in set(base.case), r.case
    want = {"traction-swing": {"printed", "lift_cylinder=printed", "tie_rods=printed"},
            "vertical-pitch": {"printed"}}
    for model, variants in want.items():
        rows = machine[machine.model == model]
        ids = set(rows[rows.variant == ""].case)
        for v in variants:
            assert {c.partition("@")[0] for c in rows[rows.variant == v].case} == ids, v
    t7 = dict(zip(base.case, base.target, strict=True))
    assert t7["001-T7-arm-acc"] == "y2:acc_mean" and t7["001-T7-arm-acc-beta1"] == "beta1:acc_mean"
    assert t7["001-T7-arm-freq-beta1"] == "beta1:welch_hz"  # the calibration quantity (issue 13)
    unit = dict(zip(base.case, base.unit, strict=True))
    assert unit["001-T7-arm-acc-beta1"] == "rad/s^2" and unit["001-T7-arm-acc"] == "mm/s^2"


def test_bad_variant_names_file_row_and_reason(tmp_path):
    rows = [_row("v", model="traction-swing", target="x4:rms") + ["tie_bars=printed"]]
    path = _write(tmp_path / "bad.csv", rows, (*COLUMNS, "variant"))
    with pytest.raises(ConfigError, match="variant: 'tie_bars' is not a law") as err:
        read_cases([path])
    assert "bad.csv" in str(err.value) and "row 2 (v)" in str(err.value)


def test_validate_config_replaces_the_machine_preset(tmp_path):
    """``--config FILE``: the drum loads and the machine models run on the file (here the
    loads of before issue 13, average-chip-loads.toml) instead of the preset; ours equal
    the values computed from the file directly and differ from the preset's."""
    from shearer.loads.chips import AVERAGE_CHIP_LOADS, average_chip_config
    from shearer.loads.correction import SHIPPED_TABLE, read_correction_table
    from shearer.loads.model import table_comparison
    from shearer.models.pipeline import run_model
    from shearer.models.registry import get_model
    from shearer.validation.ours import BASE

    rows = [_row("load"), _row("walk-rms", "1", "1.0", "rel", "traction-swing", "x4:acc_rms")]
    rows[1][4] = "m/s^2"
    cases = read_cases([_write(tmp_path / "c.csv", rows)])
    new = run_validation(cases, duration=2.0, config=AVERAGE_CHIP_LOADS)
    old = run_validation(cases, duration=2.0)
    cmp = table_comparison(average_chip_config().settings, read_correction_table(SHIPPED_TABLE))
    sel = cmp[(cmp.speed_m_per_min == 3.0) & (cmp.direction == "x")]
    assert new.ours.iloc[0] == pytest.approx(float(sel.traditional_ours_kN.iloc[0]))
    m = get_model("traction-swing")
    s = run_model(m, m.load(None, AVERAGE_CHIP_LOADS,
                            {**BASE, **m.duration_overrides(2.0)})).summary
    assert new.ours.iloc[1] == pytest.approx(float(s[s.dof == "x4"].acc_rms.iloc[0]))
    assert new.ours.iloc[0] != pytest.approx(old.ours.iloc[0], rel=1e-6)
    assert new.ours.iloc[1] != pytest.approx(old.ours.iloc[1], rel=1e-6)


def test_validate_bad_config_exits_2(tmp_path):
    good = _write(tmp_path / "good.csv", [_row("ok")])
    r = _cli("--cases", str(good), "--config", str(tmp_path / "none.toml"))
    assert r.returncode == 2 and "none.toml" in r.stderr and "Traceback" not in r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text('[preset]\nextends = "mg500-1130wd"\n[pickz]\nx = 1\n')
    r = _cli("--cases", str(good), "--config", str(bad))
    assert r.returncode == 2 and "bad.toml" in r.stderr and "Traceback" not in r.stderr


def test_validate_seeds_is_the_seed_mean(tmp_path):
    """``--seeds N``: a machine-model statistic is the mean over the load seeds
    stochastic.seed .. + N - 1 of the single-seed values; the drum loads are unchanged."""
    from shearer.models.pipeline import run_model
    from shearer.models.registry import get_model
    from shearer.validation.ours import BASE

    rows = [_row("load"), _row("walk-rms", "1", "1.0", "rel", "traction-swing", "x4:acc_rms")]
    rows[1][4] = "m/s^2"
    cases = read_cases([_write(tmp_path / "c.csv", rows)])
    two = run_validation(cases, duration=2.0, seeds=2)
    one = run_validation(cases, duration=2.0)
    m = get_model("traction-swing")
    per_seed = []
    for seed in (0, 1):
        s = run_model(m, m.load(None, None, {**BASE, **m.duration_overrides(2.0),
                                             "stochastic.seed": seed})).summary
        per_seed.append(float(s[s.dof == "x4"].acc_rms.iloc[0]))
    assert one.ours.iloc[1] == pytest.approx(per_seed[0])
    assert two.ours.iloc[1] == pytest.approx(sum(per_seed) / 2)
    assert per_seed[0] != pytest.approx(per_seed[1], rel=1e-6)  # the seeds differ
    assert two.ours.iloc[0] == one.ours.iloc[0]
    r = _cli("--cases", str(tmp_path / "c.csv"), "--seeds", "0")
    assert r.returncode == 2 and "--seeds" in r.stderr and "Traceback" not in r.stderr
