"""``shearer run cugh`` through the command line on a coarse, short chain: the platform's
files (result.nc with units on every variable, summary.csv, figures, manifest), the
oblique options reaching both sub-models, bad input exiting 2 with the key named; and the
004-T4 validation runner on the same chain."""

import json

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

COARSE_CLI = ["--mesh-size", "0.15", "--order", "1", "--modes", "24", "--duration", "0.08"]


def _shearer(*args):
    """In process: the housing of the session's coarse run is reused (same mesh keys)."""
    from shearer.cli import app

    r = CliRunner().invoke(app, [str(a) for a in args], env={"COLUMNS": "200"})
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r


def test_run_cugh_writes_the_platforms_files(tmp_path, coarse_run):
    out = tmp_path / "o"
    r = _shearer("run", "cugh", "--speed", "1.5", "--oblique", "10", "--start-depth",
                 "300mm", *COARSE_CLI, "--out", str(out))
    assert r.exit_code == 0, r.output
    for name in ("result.nc", "summary.csv", "manifest.json", "acceleration.png", "psd.png",
                 "hole_forces.png", "dominant_frequencies.csv", "housing_modes.csv"):
        assert (out / name).is_file(), name
    header = next(line.split() for line in r.output.splitlines() if line.split()[:1] == ["dof"])
    assert "unit" not in header and "m/s^2" in header  # the columns state their unit
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["model"] == "cugh"
    with xr.open_dataset(out / "result.nc") as ds:
        for name, var in ds.data_vars.items():
            assert var.attrs.get("units"), name
        cfg = json.loads(ds.attrs["config_json"])
        assert cfg["condition"]["oblique_angle"] == pytest.approx(np.radians(10))
        assert cfg["condition"]["start_depth"] == pytest.approx(0.3)
        # every step of the transient is stored (output_rate "full")
        assert ds.attrs["output_rate_hz"] == pytest.approx(1 / cfg["simulation"]["dt"])
        assert "hinge_pivot" in ds.hole.values and "bore_planetary" in ds.hole.values


@pytest.mark.parametrize("args, key", [
    (["--support", "wobbly"], "housing.support"),
    (["--preset", "mg500-1180wd-gear-train"], "--preset"),
    (["--solver", "rk4"], "--solver"),
    (["--start-depth", "700mm"], "condition"),
])
def test_bad_input_exits_2_naming_the_key(tmp_path, args, key):
    r = _shearer("run", "cugh", *args, *COARSE_CLI, "--out", str(tmp_path / "o"))
    assert r.exit_code == 2, r.output
    assert key in r.output and "Traceback" not in r.output


def test_validation_runner_gives_the_summarys_peak(coarse_run, coarse):
    from shearer.cugh.validation import condition_overrides, runner
    from shearer.errors import ConfigError

    model, _, _ = coarse_run
    get = runner(overrides=coarse)
    o = get("straight-5mpm-600mm:spur_z:acc_peak")
    assert o.unit == "m/s^2" and o.value > 0
    # the shipped condition is the straight one: the session's run is the same chain
    _, loaded, sol = coarse_run
    assert all(loaded.params[k].value == model.load(None, None, {
        **condition_overrides("straight-5mpm-600mm"), **coarse}).params[k].value
        for k in loaded.params)
    s = model.summary(loaded.settings, sol)
    assert o.value == float(s.loc[s.dof == "spur_z", "acc_peak"].iloc[0])
    with pytest.raises(ConfigError, match="no condition"):
        get("straight-3mpm:spur_z:acc_peak")
    with pytest.raises(ConfigError, match="CONDITION:DOF:STAT"):
        get("spur_z:acc_peak")


def test_shipped_004_t4_cases_are_table_4(coarse_run):
    from shearer.validation import read_cases

    cases = read_cases()
    t4 = cases[cases.case.str.startswith("004-T4-")]
    assert set(t4.model) == {"cugh"} and set(t4.basis) == {"predicted"}
    assert set(t4.tolerance) == {0.1667}
    printed = t4[~t4.case.str.endswith("-ms2")]
    meas = printed[printed.case.str.endswith("-measured")].published
    pred = printed[printed.case.str.endswith("-004pred")].published
    assert sorted(meas) == sorted([125, 137, 48, 72, 67, 84])
    assert sorted(pred) == sorted([110, 119, 45, 60, 58, 76])
    assert set(printed.unit) == {"mm/s^2"}
    # every target names a condition of 004 Table 4 and a DOF of the composite
    from shearer.models.complete_machine.export import TABLE4_CONDITIONS

    dofs = {d.name for d in model_dofs(coarse_run)}
    for target in t4.target:
        cond, dof, stat = target.split(":")
        assert cond in TABLE4_CONDITIONS and dof in dofs and stat == "acc_peak"


def model_dofs(coarse_run):
    model, loaded, _ = coarse_run
    return model.dofs(loaded.settings)
