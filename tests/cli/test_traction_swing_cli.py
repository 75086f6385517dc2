"""`shearer run traction-swing` and `shearer modes traction-swing`."""

import pandas as pd
import pytest
import xarray as xr
from typer.testing import CliRunner

from shearer.cli import app

runner = CliRunner()


def test_run_writes_result_and_summary(tmp_path):
    out = tmp_path / "ts"
    r = runner.invoke(app, ["run", "traction-swing", "--speed", "3", "--hardness", "3",
                            "--pitch", "0", "--duration", "2", "--seed", "1", "--out", str(out)])
    assert r.exit_code == 0, r.output
    s = pd.read_csv(out / "summary.csv")
    assert list(s.dof) == ["beta1", "gamma2", "eta_z3", "x3", "x4", "x5", "x6", "x7", "x8",
                           "x9", "eta_z7", "gamma10", "beta11"]
    assert {"unit", "mean", "mean_abs", "rms", "p2p", "dominant_hz"} <= set(s.columns)
    header = next(line.split() for line in r.output.splitlines() if line.split()[:1] == ["dof"])
    assert header[:2] == ["dof", "unit"]  # the printed mean, rms, p2p are in the DOF's unit
    with xr.open_dataset(out / "result.nc", engine="h5netcdf") as ds:
        # 20,001 steps of 0.1 ms, stored at the default 1 kHz: every 10th
        assert ds.displacement.shape == (2001, 13) and ds.attrs["output_stride"] == 10
        assert set(ds.wheel_state.values.ravel()) <= {0, 1, 2}
        assert ds.tie_rod_force.shape == (8, 2001)
        assert float(ds.tie_rod_force.min()) >= 0.0  # a rod cannot push
        assert ds.tie_rod_force.attrs["units"] == "N"
        assert "provenance_json" in ds.attrs
    for f in ("displacements.png", "accelerations.png", "spectra.png"):
        assert (out / f).stat().st_size > 0


@pytest.mark.parametrize("variant", ["physical", "printed"])
def test_modes_table(tmp_path, variant):
    """`shearer modes` writes the API's modes (shearer.modes) of the configuration it is
    given. calibrated, 000 Table 6: since issue 13 the arm is fitted in the variant
    lift_cylinder=printed, where the mode with the largest beta1 share is within 10 % of
    16.74 Hz (test_calibrated_arm_mode_at_table6 holds the spectrum-peak check); in the
    physical variant the soft cylinder puts the arm swing far below it."""
    import shearer

    cfg = tmp_path / "cfg.toml"
    cfg.write_text(f'[preset]\nextends = "mg500-1130wd"\n\n[cylinder]\nvariant = "{variant}"\n')
    r = runner.invoke(app, ["modes", "traction-swing", "--config", str(cfg),
                            "--out", str(tmp_path / "m")])
    assert r.exit_code == 0, r.output
    m = pd.read_csv(tmp_path / "m" / "modes.csv")
    assert len(m) == 13 and (m.frequency_hz.diff().dropna() >= 0).all()
    api = shearer.modes("traction-swing", overrides={"cylinder.variant": variant})
    assert list(m.dof) == list(api.dof)
    want = api.frequency_hz.to_numpy()
    assert m.frequency_hz.to_numpy() == pytest.approx(want, rel=1e-5)  # csv: 6 digits
    arm = float(m[m.dof == "beta1"].frequency_hz.max())
    if variant == "printed":
        assert arm == pytest.approx(16.74, rel=0.10)
    else:
        assert arm < 0.5 * 16.74


@pytest.mark.parametrize("args", [["--speed", "-2"], ["--pitch", "80"], ["--hardness", "0"]])
def test_bad_input_exit_2(tmp_path, args):
    r = runner.invoke(app, ["run", "traction-swing", "--duration", "1", "--out",
                            str(tmp_path / "o"), *args])
    assert r.exit_code == 2, r.output


def test_sweep_speed(tmp_path):
    r = runner.invoke(app, ["sweep", "traction-swing", "--vary", "speed=2:3:1", "--duration",
                            "2", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    s = pd.read_csv(tmp_path / "summary.csv")
    assert {"speed", "dof", "avg_vibration", "status"} <= set(s.columns)
    assert len(s) == 2 * 13 and (s.status == "done").all()
    assert (tmp_path / "study.zarr").is_dir() and (tmp_path / "summary.parquet").exists()
    b = s[s.dof == "beta1"].sort_values("speed").avg_vibration.to_numpy()
    assert b[1] > b[0]  # the drum swings more at the higher traction speed (000 Fig. 9a)
    assert (tmp_path / "sweep_speed.png").stat().st_size > 0
    r = runner.invoke(app, ["sweep", "traction-swing", "--vary", "colour=1:2:1", "--out",
                            str(tmp_path)])
    assert r.exit_code == 2


def test_sweep_resume_reads_the_definition_from_the_store(tmp_path):
    out = tmp_path / "st"
    r = runner.invoke(app, ["sweep", "traction-swing", "--vary", "speed=2,3", "--duration", "1",
                            "--out", str(out)])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["sweep", "traction-swing", "--resume", str(out)])
    assert r.exit_code == 0, r.output
    assert "2 done" in r.output and "0 computed now" in r.output
    r = runner.invoke(app, ["sweep", "traction-swing", "--resume", str(tmp_path / "nothing")])
    assert r.exit_code == 2
