"""The cutting-arm model (002) in the study engine: every run simulates all groups, a
group is a row of the tables (theta_g1 ...), and the statistics agree with the closed
form of 002 Eq. (16) for the forced steady response."""

import math

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from shearer.cli import app
from shearer.errors import ConfigError
from shearer.models.cutting_arm import CuttingArm
from shearer.models.cutting_arm import run as ca
from shearer.studies import StudyDefinition, run_study

K1 = (1.0e6, 3.5e6)  # group-1 hydraulic stiffness, N/m: overdamped (zeta 1.9) and critical


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    d = StudyDefinition.from_specs([f"groups.1.stiffness={K1[0]},{K1[1]}"], model="cutting-arm")
    return run_study(d, tmp_path_factory.mktemp("ca"), workers=1, progress=False)


def closed_form(k1):
    """(natural Hz, excitation period s, forced steady peak-to-peak rad) per group."""
    loaded = ca.load(overrides={"groups.1.stiffness": k1})
    out = {}
    for g in ca.groups(loaded):
        arm = CuttingArm.from_loaded(loaded, g)
        _, A, w, _ = arm.moment  # M(t) = M0 + A sin(w t + delta), M0 balanced
        X = A / math.hypot(arm.stiffness - arm.inertia * w**2, arm.damping * w)
        out[f"theta_g{g}"] = (math.sqrt(arm.stiffness / arm.inertia) / (2 * math.pi),
                              2 * math.pi / w, 2 * X)
    return out


def test_every_group_is_a_row_and_matches_the_closed_form(study):
    assert (study.n_done, study.n_failed) == (2, 0)
    t = study.table
    assert list(t.dof.unique()) == ["theta_g1", "theta_g2", "theta_g3", "theta_g4"]
    assert set(t.unit) == {"rad"}
    for k1, rows in t.groupby("groups.1.stiffness"):
        cf = closed_form(k1)
        for r in rows.itertuples():
            f_n, T, p2p = cf[r.dof]
            assert r.natural_hz == pytest.approx(f_n, rel=1e-12)
            if r.settled:  # forced response only: the transient has died out
                assert r.steady_period_s == pytest.approx(T, rel=2e-4)
                assert r.p2p == pytest.approx(p2p, rel=2e-3)
    # the overdamped group 1 (k = 1e6 N/m, zeta 1.87) decays at w_n (zeta - sqrt(zeta^2-1))
    # = 0.13 1/s: to 2 % in ln(50)/0.13 = 30 s, past the steady window (from 21.8 s); the
    # other groups decay at 0.4 to 0.8 1/s and have settled
    soft = t[t["groups.1.stiffness"] == K1[0]].set_index("dof")
    assert soft.settled.to_dict() == {"theta_g1": 0.0, "theta_g2": 1.0, "theta_g3": 1.0,
                                      "theta_g4": 1.0}
    # varying group 1 leaves groups 2-4 exactly as they were
    cols = list(ca.STATISTICS)
    a = t[(t["groups.1.stiffness"] == K1[0]) & (t.dof != "theta_g1")][cols].to_numpy()
    b = t[(t["groups.1.stiffness"] == K1[1]) & (t.dof != "theta_g1")][cols].to_numpy()
    assert np.array_equal(a, b)


def test_study_numbers_are_those_of_a_direct_run(study):
    direct = ca.run(ca.load(overrides={"groups.1.stiffness": K1[1]})).summary
    t = study.table
    mine = t[t["groups.1.stiffness"] == K1[1]].reset_index(drop=True)
    pd.testing.assert_frame_equal(mine[["dof", *ca.STATISTICS]], direct[["dof", *ca.STATISTICS]])


def test_misspelt_variable_fails_before_any_run(tmp_path):
    d = StudyDefinition.from_specs(["groups.7.stiffness=1e6,2e6"], model="cutting-arm")
    with pytest.raises(ConfigError, match="not a setting of the cutting-arm"):
        run_study(d, tmp_path, workers=1, progress=False)
    d = StudyDefinition.from_specs(["speed=2,3"], model="cutting-arm")  # a machine alias
    with pytest.raises(ConfigError, match="condition.traction_speed"):
        run_study(d, tmp_path, workers=1, progress=False)
    assert not (tmp_path / "study.zarr").exists()


def test_cli_sweep_cutting_arm(tmp_path):
    r = CliRunner().invoke(app, ["sweep", "cutting-arm", "--vary", "load.drum_speed=3,3.5",
                                 "--duration", "12", "--workers", "1", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert "cluster tcp://127.0.0.1:" in r.output and "dashboard http://127.0.0.1:" in r.output
    s = pd.read_csv(tmp_path / "summary.csv")
    assert len(s) == 2 * 4 and (s.status == "done").all()
    T = s.groupby("load.drum_speed").steady_period_s.mean()
    # the periods of unsettled records, within 1 % of the drum's
    assert T.to_numpy() == pytest.approx(2 * np.pi / np.array([3.0, 3.5]), rel=1e-2)
    assert (s.settled == 0).all()  # 12 s is too short for every group: said, not hidden
    assert (tmp_path / "sweep_load.drum_speed.png").stat().st_size > 10_000


def test_study_of_a_user_configuration_file(tmp_path):
    """A study varies the user's own file; the store keeps its text and provenance, so it
    resumes after the file is gone, and the numbers are those of the file."""
    cfg = tmp_path / "my-arm.toml"
    cfg.write_text('[preset]\nextends = "yang2018-cutting-arm"\n\n[groups.1]\n'
                   'stiffness = { value = "5e6 N/m", provenance = "assumed", '
                   'source = "our cylinder" }\n')
    d = StudyDefinition.from_specs(["load.drum_speed=3,3.5"], model="cutting-arm", config=cfg,
                                   base={"simulation.duration": 12.0})
    out = tmp_path / "study"
    r = run_study(d, out, workers=1, progress=False)
    direct = ca.run(ca.load(path=cfg, overrides={"simulation.duration": 12.0,
                                                 "load.drum_speed": 3.0})).summary
    mine = r.table[r.table["load.drum_speed"] == 3.0].reset_index(drop=True)
    pd.testing.assert_frame_equal(mine[["dof", *ca.STATISTICS]], direct[["dof", *ca.STATISTICS]])
    assert mine.natural_hz[0] != pytest.approx(closed_form(3.5e6)["theta_g1"][0])
    import json

    import zarr

    attrs = zarr.open_group(str(out / "study.zarr"), mode="r").attrs
    prov = {p["key"]: p for p in json.loads(attrs["provenance_json"])}
    assert prov["groups.1.stiffness"]["source"] == "our cylinder"
    assert attrs["config_origin"] == str(cfg)
    cfg.unlink()
    again = run_study(StudyDefinition.from_dict(json.loads(attrs["study_definition"])), out,
                      resume=True, progress=False)
    assert again.n_computed == 0 and again.n_done == 2
    r = CliRunner().invoke(app, ["sweep", "cutting-arm", "--config", str(cfg), "--vary",
                                 "load.drum_speed=3,3.5", "--out", str(tmp_path / "x")])
    assert r.exit_code == 2 and "cannot read the file" in r.output


def test_cli_names_where_a_bad_variable_came_from(tmp_path):
    r = CliRunner().invoke(app, ["sweep", "cutting-arm", "--vary", "speed=2,3", "--out",
                                 str(tmp_path / "a")])
    assert r.exit_code == 2 and "command line: speed:" in r.output
    study = tmp_path / "s.toml"
    study.write_text('[study]\nmodel = "cutting-arm"\n[vary]\n"groups.9.damping" = [1, 2]\n')
    r = CliRunner().invoke(app, ["sweep", "cutting-arm", "--study", str(study), "--out",
                                 str(tmp_path / "b")])
    squeeze = "".join  # the console wraps long lines
    assert r.exit_code == 2
    assert squeeze(f"{study}: groups.9.damping:".split()) in squeeze(r.output.split())
    assert not (tmp_path / "a" / "study.zarr").exists()
