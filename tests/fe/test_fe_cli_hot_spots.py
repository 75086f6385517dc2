"""``shearer fe transient --hot-spots K``: hot_spots.nc and hot_spots.csv equal the hot
spots of the Python API on the same housing and loads, ``shearer fatigue`` counts the
folder with a part file of its own, and bad hot-spot options exit 2 naming the option.

The coarse built-in housing of tests/fe/test_fe_housing.py (P1 at 0.15 m), 12 modes, the
demonstration loads over 0.03 s."""

import json
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from typer.testing import CliRunner

try:
    import gmsh  # noqa: F401

    GMSH = ""
except (ImportError, OSError) as exc:  # OSError: a missing shared library (libGLU, ...)
    GMSH = f"gmsh is not usable here: {exc}"

pytestmark = pytest.mark.skipif(bool(GMSH), reason=GMSH or "gmsh works")

SIZE, ORDER, MODES, DURATION, DT = 0.15, 1, 12, 0.03, 2e-4
BASE = ["fe", "transient", "--size", SIZE, "--order", ORDER, "--modes", MODES,
        "--duration", DURATION, "--dt", DT]
K, DISTANCE, POINT, STEADY = 3, 0.3, (0.9, 0.0, 0.02), 0.01
HOT = ["--hot-spots", K, "--hot-spot-distance", f"{DISTANCE * 1000:g} mm",
       "--hot-spot-point", "mid=" + ",".join(map(str, POINT)),
       "--hot-spot-group", "hinge_pivot", "--steady-start", STEADY]
NAMES = [f"peak{i}" for i in range(1, K + 1)] + ["mid", "hinge_pivot"]
CSV = 1e-5  # CSV files keep 6 significant digits


def _shearer(*args):
    from shearer.cli import app

    r = CliRunner().invoke(app, [str(a) for a in args], env={"COLUMNS": "200"})
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r


@pytest.fixture(scope="module")
def fe_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("fe") / "transient"
    r = _shearer(*BASE, *HOT, "--out", out)
    assert r.exit_code == 0, r.output
    return out, r.output


def _open(folder):
    with xr.open_dataset(folder / "hot_spots.nc", engine="h5netcdf") as ds:
        return ds.load()


def test_hot_spots_equal_the_api_on_the_same_housing(fe_dir):
    """The options reach HotSpotSpec as the API takes it: the same spots, locations and
    histories (to round-off), the coupled holes excluded from the peaks."""
    from shearer.fe.hot_spots import HotSpotSpec
    from shearer.fe.housing import demo_loads, prepare
    from shearer.fe.transient import modal_transient

    folder, _ = fe_dir
    ds = _open(folder)
    run = prepare(size=SIZE, order=ORDER)
    spec = HotSpotSpec(K, DISTANCE, {"mid": POINT}, ("hinge_pivot",),
                       tuple(run.housing.holes))
    res = modal_transient(run.red, run.modes(MODES), demo_loads(DURATION, DT),
                          sensors=run.sensor_nodes(), hot_spots=spec)
    hs = res.hot_spots
    assert [str(h) for h in ds["hot_spot"].to_numpy()] == list(hs.spots.names) == NAMES
    assert [str(k) for k in ds["hot_spot_kind"].to_numpy()] == list(hs.spots.kind)
    np.testing.assert_allclose(ds["hot_spot_location"].to_numpy(), hs.spots.location,
                               rtol=0, atol=1e-12)
    scale = np.abs(hs.normal_stress).max()
    assert scale > 0
    assert np.abs(ds["hot_spot_stress"].to_numpy() - hs.normal_stress).max() <= 1e-9 * scale
    assert np.abs(ds["hot_spot_tensor"].to_numpy()
                  - np.transpose(hs.stress, (0, 2, 1))).max() <= 1e-9 * scale
    # the peaks are DISTANCE apart, none on an element touching a coupled hole
    xyz = ds["hot_spot_location"].to_numpy()[:K]
    assert np.linalg.norm(xyz[:, None] - xyz[None], axis=2)[np.triu_indices(K, 1)].min() \
        >= DISTANCE
    mesh = run.fe.mesh
    holes = np.concatenate([mesh.group(h) for h in run.housing.holes])
    assert not np.isin(mesh.tets[hs.spots.element[:K]], holes).any()
    assert np.isin(mesh.tets[hs.spots.element[4]], mesh.group("hinge_pivot")).any()
    # the user point is the rule point nearest to it: within one coarse element
    assert np.linalg.norm(ds["hot_spot_location"].to_numpy()[3] - np.array(POINT)) < SIZE


def test_stored_units_and_the_critical_plane_identity(fe_dir):
    folder, _ = fe_dir
    ds = _open(folder)
    assert ds.attrs["model"] == "fe-transient" and ds.attrs["steady_start_s"] == STEADY
    assert ds["time"].attrs["units"] == "s"
    assert ds.attrs["dt_s"] == pytest.approx(float(np.diff(ds["time"].to_numpy()).mean()))
    for name in ("hot_spot_stress", "hot_spot_signed_von_mises", "hot_spot_tensor"):
        assert ds[name].attrs["units"] == "Pa" and ds[name].dims[-1] == "time"
    assert ds["hot_spot_location"].attrs["units"] == "m"
    n = ds["hot_spot_normal"].to_numpy()
    w = np.array([n[:, 0] ** 2, n[:, 1] ** 2, n[:, 2] ** 2, 2 * n[:, 0] * n[:, 1],
                  2 * n[:, 1] * n[:, 2], 2 * n[:, 0] * n[:, 2]]).T
    sn = np.einsum("kct,kc->kt", ds["hot_spot_tensor"].to_numpy(), w)
    assert np.abs(sn - ds["hot_spot_stress"].to_numpy()).max() <= 1e-9 * np.abs(sn).max()


def test_table_written_and_printed(fe_dir):
    """hot_spots.csv: per spot its kind, location and over the steady window the largest
    |von Mises| and the normal-stress range of hot_spots.nc; the console lists them."""
    folder, output = fe_dir
    ds = _open(folder)
    table = pd.read_csv(folder / "hot_spots.csv").set_index("hot_spot")
    assert list(table.index) == NAMES
    sel = ds["time"].to_numpy() >= STEADY - 1e-12
    for h in NAMES:
        vm = np.abs(ds["hot_spot_signed_von_mises"].sel(hot_spot=h).to_numpy()[sel])
        sn = ds["hot_spot_stress"].sel(hot_spot=h).to_numpy()[sel]
        assert table.loc[h, "max_von_mises_MPa"] == pytest.approx(vm.max() / 1e6, rel=CSV)
        assert table.loc[h, "normal_stress_range_MPa"] == pytest.approx(np.ptp(sn) / 1e6,
                                                                        rel=CSV)
        assert table.loc[h, "kind"] == str(ds["hot_spot_kind"].sel(hot_spot=h).item())
        assert any(line.split()[:1] == [h] for line in output.splitlines())
    summary = json.loads((folder / "summary.json").read_text())
    assert [r["hot_spot"] for r in summary["hot_spots"]] == NAMES


def test_shearer_fatigue_counts_the_folder_with_a_part_file(fe_dir, tmp_path):
    """One part for peak1 (a curve without cut-off): every spot of the folder is counted
    (parts generated from it), over the steady window, as hot_spot_damage counts it."""
    from shearer.fatigue.hot_spot import hot_spot_damage
    from shearer.fatigue.sn_curve import SNCurve

    folder, _ = fe_dir
    parts = tmp_path / "housing.toml"
    parts.write_text(
        '[fatigue]\nmean_stress = "none"\n[fatigue.parts.housing_peak1]\nkind = "stress"\n'
        'model = "fe-transient"\nsource = { variable = "hot_spot_stress", select = '
        '{ hot_spot = "peak1" } }\nsn = { curve = "material", reference_range = '
        '"100 MPa", reference_cycles = 2e6, slope = 3 }\n')
    out = tmp_path / "fat"
    r = _shearer("fatigue", folder, "--out", out, "--parts", parts, "--no-plots")
    assert r.exit_code == 0, r.output
    table = pd.read_csv(out / "fatigue.csv").set_index("part")
    assert list(table.index) == [f"housing_{h}" for h in NAMES]
    ds = _open(folder)
    t = ds["time"].to_numpy()
    sel = t >= STEADY - 1e-12
    curve = SNCurve(100e6, 2e6, 3.0, math.inf, 3.0, math.inf, "material curve")
    for h in NAMES:
        ref = hot_spot_damage(ds["hot_spot_stress"].sel(hot_spot=h).to_numpy()[sel],
                              float(t[1] - t[0]), curve)
        row = table.loc[f"housing_{h}"]
        assert row["duration_s"] == pytest.approx(DURATION - STEADY, rel=CSV)
        assert row["cycles"] == ref["cycles"].total > 0
        assert row["damage"] == pytest.approx(ref["damage"], rel=CSV) and ref["damage"] > 0


def test_fatigue_of_the_folder_needs_parts_and_hot_spots(fe_dir, tmp_path):
    folder, _ = fe_dir
    r = _shearer("fatigue", folder, "--out", tmp_path / "a", "--no-plots")
    assert r.exit_code == 2 and "--parts" in r.output and "Traceback" not in r.output
    bare = tmp_path / "no_hot_spots"  # an fe transient folder run without --hot-spots
    bare.mkdir()
    (bare / "sensors.nc").write_bytes((folder / "sensors.nc").read_bytes())
    r = _shearer("fatigue", bare, "--out", tmp_path / "b", "--no-plots")
    assert r.exit_code == 2 and "--hot-spots" in r.output and "Traceback" not in r.output


@pytest.mark.parametrize("args, option", [
    (["--hot-spots", "0"], "--hot-spots"),
    (["--hot-spots", "-2"], "--hot-spots"),
    (["--hot-spots", "3", "--hot-spot-distance", "0.2"], "--hot-spot-distance"),
    (["--hot-spots", "3", "--hot-spot-distance", "2 s"], "--hot-spot-distance"),
    (["--hot-spot-distance", "0.2 m"], "--hot-spot-distance"),
    (["--hot-spot-point", "0.9,0"], "--hot-spot-point"),
    (["--hot-spot-point", "a=0.9,zero,0"], "--hot-spot-point"),
    (["--hot-spots", "2", "--hot-spot-point", "peak1=0.9,0,0.02"], "--hot-spot-point"),
    (["--hot-spots", "2", "--steady-start", "1"], "--steady-start"),
    (["--steady-start", "0.01"], "--steady-start"),
    (["--hot-spot-point", "far=5,5,5"], "--hot-spot-point"),  # off the part
    (["--hot-spot-group", "no_such_group"], "--hot-spot-group"),
])
def test_bad_hot_spot_options_exit_2_naming_the_option(args, option, tmp_path):
    r = _shearer(*BASE, *args, "--out", tmp_path / "bad")
    assert r.exit_code == 2, r.output
    assert f"{option}:" in r.output and "Traceback" not in r.output
    assert not (tmp_path / "bad" / "hot_spots.nc").exists()
