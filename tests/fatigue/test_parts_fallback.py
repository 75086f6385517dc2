"""The part file of a run made from a user file: the shipped one for the run's model when
its preset has none, named with why; a run with other hot spots than the file's
peak1 ... peak5 gets parts generated for them (same curve, category and provenance) or,
for spots it lacks, the shipped parts left out and a user's parts refused by name.

One coarse ``shearer run cugh --config FILE`` (the shipped settings without their
``[preset]`` section, six peaks and a user point), the coarse chain of
tests/fatigue/test_fe_hot_spot_part.py."""

import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from typer.testing import CliRunner

from shearer.errors import ConfigError
from shearer.fatigue.config import (
    choose_parts,
    fit_hot_spots,
    load_parts,
    shipped_for_model,
    shipped_names,
    shipped_parts,
)
from shearer.fatigue.hot_spot import hot_spot_damage
from shearer.fatigue.sn_curve import SNCurve
from shearer.fatigue.sources import open_run, steady_slice

COARSE_CLI = ["--mesh-size", "0.15", "--order", "1", "--modes", "24", "--duration", "0.06"]
SETTINGS = Path(__file__).parents[2] / "src" / "shearer" / "cugh" / "cugh.toml"
SPOTS = [f"peak{i}" for i in range(1, 7)] + ["bottom_mid"]
CSV = 1e-5  # fatigue.csv keeps 6 significant digits


def _shearer(*args):
    from shearer.cli import app

    r = CliRunner().invoke(app, [str(a) for a in args], env={"COLUMNS": "200"})
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r


def _user_settings() -> str:
    """The shipped cugh settings without their [preset] (so no preset name), six peaks
    and one user point."""
    text = SETTINGS.read_text(encoding="utf-8")
    text, n = re.subn(r"\[preset\]\n(?:.+\n)+\n", "", text, count=1)
    assert n == 1
    for key, value in (("count", "6"), ("names", '["bottom_mid"]'), ("x", '["0.9 m"]'),
                       ("y", '["0 m"]'), ("z", '["0.02 m"]')):
        text, n = re.subn(rf"^{key} = \{{ value = [^,]+,", f"{key} = {{ value = {value},",
                          text, count=1, flags=re.M)
        assert n == 1, key
    return text


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("cugh_user")
    cfg = base / "my_housing.toml"
    cfg.write_text(_user_settings())
    out = base / "run"
    r = _shearer("run", "cugh", "--config", cfg, *COARSE_CLI, "--out", out, "--no-plots")
    assert r.exit_code == 0, r.output
    return out


def _history(ds, spot, variable="hot_spot_stress"):
    return ds[variable].sel(hot_spot=spot).to_numpy()[steady_slice(ds)]


def _dt(ds):
    t = ds["time"].to_numpy()
    return float(t[1] - t[0])


def test_every_shipped_model_finds_its_part_file():
    """The fallback by model: for every model a shipped file has parts for, the file
    found has parts of that model; a preset's own file comes first."""
    for name in shipped_names():
        f = shipped_parts(name)
        models = {p["model"] for p in tomllib.loads(f.read_text())["fatigue"]["parts"]
                  .values()}
        for m in models:
            found = shipped_for_model(m)
            raw = tomllib.loads(found.read_text())["fatigue"]["parts"]
            assert m in {p["model"] for p in raw.values()}
            assert choose_parts(preset=name, model=m)[0] == f  # the preset's file first
            path, why = choose_parts(preset="a-preset-of-mine", model=m)
            assert path == found and "a-preset-of-mine" in why and repr(m) in why
    assert shipped_for_model("cugh").name == "cugh.toml"
    assert "names no preset" in choose_parts(preset="", model="cugh")[1]
    for kw in ({"preset": ""}, {"preset": "", "model": "fe-transient"},
               {"preset": "x", "model": "no-such-model"}):
        with pytest.raises(ConfigError) as e:
            choose_parts(**kw)
        assert e.value.key == "--parts"


def test_run_of_a_user_file_names_no_preset(run_dir):
    ds = open_run(run_dir)
    assert ds.attrs["preset"] == "" and ds.attrs["model"] == "cugh"
    assert [str(h) for h in ds["hot_spot"].to_numpy()] == SPOTS


def test_fatigue_falls_back_to_the_models_part_file_and_generates_parts(run_dir, tmp_path):
    """No --parts, no preset: parts/cugh.toml by the model, said with why; peak6 and
    bottom_mid get parts of housing_peak1's curve, each counted as hot_spot_damage
    counts its stored history."""
    out = tmp_path / "fat"
    r = _shearer("fatigue", run_dir, "--out", out, "--no-plots")
    assert r.exit_code == 0, r.output
    assert "fatigue/parts/cugh.toml" in r.output and "for 'cugh' runs" in r.output
    assert "names no preset" in r.output
    assert "generated housing_peak6, housing_bottom_mid from housing_peak1" in r.output
    assert "fatigue/parts/cugh.toml" in (out / "fatigue.md").read_text()
    table = pd.read_csv(out / "fatigue.csv").set_index("part")
    assert list(table.index) == [f"housing_{h}" for h in SPOTS]
    template = load_parts(preset="cugh").settings.fatigue.parts["housing_peak1"]
    curve = template.sn.build()
    assert curve.cutoff_range > 0
    ds = open_run(run_dir)
    for h in SPOTS:
        row = table.loc[f"housing_{h}"]
        ref = hot_spot_damage(_history(ds, h), _dt(ds), curve)
        assert row["sn_curve"] == table.loc["housing_peak1", "sn_curve"] == curve.name
        assert row["cycles"] == ref["cycles"].total > 0
        assert row["max_range_MPa"] == pytest.approx(ref["cycles"].ranges.max() / 1e6,
                                                     rel=CSV)
        assert row["range_over_cutoff"] == pytest.approx(
            ref["cycles"].ranges.max() / curve.cutoff_range, rel=CSV)
        assert row["damage"] == pytest.approx(ref["damage"], rel=CSV, abs=1e-300)


def test_generated_parts_keep_the_templates_curve_and_provenance(run_dir):
    ds = open_run(run_dir)
    loaded = load_parts(preset="cugh")
    fitted, notes = fit_hot_spots(loaded, ds)
    parts = fitted.settings.fatigue.parts
    t = parts["housing_peak1"]
    for h in ("peak6", "bottom_mid"):
        p = parts[f"housing_{h}"]
        assert p.source.select == {"hot_spot": h}
        assert p.source.variable == t.source.variable and p.sn == t.sn
        assert p.ultimate_strength == t.ultimate_strength and p.model == "cugh"
        for leaf in ("sn.category", "ultimate_strength"):
            new = fitted.params[f"fatigue.parts.housing_{h}.{leaf}"]
            old = loaded.params[f"fatigue.parts.housing_peak1.{leaf}"]
            assert new.provenance == old.provenance == "assumed"
            assert new.value == old.value and new.source.startswith(old.source)
    assert len(notes) == 1
    # the shipped file itself is untouched, and a run without hot spots changes nothing
    assert sorted(loaded.settings.fatigue.parts) == [f"housing_peak{i}" for i in range(1, 6)]
    same, none = fit_hot_spots(loaded, ds.drop_dims("hot_spot"))
    assert same is loaded and none == []


def test_a_user_curve_template_damages_every_generated_spot(run_dir, tmp_path):
    """A --parts file with one part (a curve without cut-off): every other hot spot of
    the run is counted on it too, damage > 0 as hot_spot_damage."""
    parts = tmp_path / "parts.toml"
    parts.write_text(
        '[fatigue]\nmean_stress = "none"\n[fatigue.parts.spot_peak1]\nkind = "stress"\n'
        'model = "cugh"\nsource = { variable = "hot_spot_signed_von_mises", select = '
        '{ hot_spot = "peak1" } }\nsn = { curve = "material", reference_range = '
        '"100 MPa", reference_cycles = 2e6, slope = 3 }\n')
    out = tmp_path / "fat"
    r = _shearer("fatigue", run_dir, "--out", out, "--no-plots", "--parts", parts)
    assert r.exit_code == 0, r.output
    assert "given by --parts" in r.output
    table = pd.read_csv(out / "fatigue.csv").set_index("part")
    assert list(table.index) == [f"spot_{h}" for h in SPOTS]
    curve = SNCurve(100e6, 2e6, 3.0, math.inf, 3.0, math.inf, "material curve")
    ds = open_run(run_dir)
    for h in SPOTS:
        ref = hot_spot_damage(_history(ds, h, "hot_spot_signed_von_mises"), _dt(ds), curve)
        assert ref["damage"] > 0
        assert table.loc[f"spot_{h}", "damage"] == pytest.approx(ref["damage"], rel=CSV)


@pytest.fixture
def three_spots(run_dir, tmp_path):
    """The same run with its first three hot spots only (as a run of count 3)."""
    d = tmp_path / "three"
    d.mkdir()
    with xr.open_dataset(run_dir / "result.nc", engine="h5netcdf") as ds:
        ds.isel(hot_spot=slice(0, 3)).load().to_netcdf(d / "result.nc", engine="h5netcdf")
    return d


def test_fewer_hot_spots_leave_shipped_parts_out(three_spots, tmp_path):
    out = tmp_path / "fat"
    r = _shearer("fatigue", three_spots, "--out", out, "--no-plots")
    assert r.exit_code == 0, r.output
    assert "no hot spot peak4, peak5" in r.output
    assert "housing_peak4, housing_peak5" in r.output and "left out" in r.output
    table = pd.read_csv(out / "fatigue.csv")
    assert list(table["part"]) == [f"housing_peak{i}" for i in range(1, 4)]


def test_a_users_part_for_a_missing_spot_is_refused_by_name(three_spots, tmp_path):
    parts = tmp_path / "mine.toml"  # the shipped parts, given by --parts
    parts.write_text(shipped_parts("cugh").read_text())
    r = _shearer("fatigue", three_spots, "--out", tmp_path / "fat", "--no-plots",
                 "--parts", parts)
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output
    assert "fatigue.parts.housing_peak4" in r.output and "mine.toml" in r.output
    assert "peak1, peak2, peak3" in r.output


def test_a_run_whose_preset_has_no_part_file_says_so(run_dir, tmp_path):
    d = tmp_path / "named"
    d.mkdir()
    with xr.open_dataset(run_dir / "result.nc", engine="h5netcdf") as ds:
        ds = ds.load()
    ds.attrs["preset"] = "my-housing"
    ds.to_netcdf(d / "result.nc", engine="h5netcdf")
    r = _shearer("fatigue", d, "--out", tmp_path / "fat", "--no-plots")
    assert r.exit_code == 0, r.output
    assert "the run's preset 'my-housing' has none" in r.output
    assert np.isfinite(pd.read_csv(tmp_path / "fat" / "fatigue.csv")["cycles"]).all()
