"""End to end: a short, coarse ``shearer run cugh`` stores the housing's hot-spot stress
histories, and ``shearer fatigue`` on its folder (the shipped part file of the preset
``cugh``) gives damage and life per hot spot -- the same rainflow cycles and damage as
:func:`shearer.fatigue.hot_spot.hot_spot_damage` on the stored history."""

import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from typer.testing import CliRunner

from shearer.fatigue import eurocode_direct
from shearer.fatigue.hot_spot import hot_spot_damage
from shearer.fatigue.sn_curve import SNCurve
from shearer.fatigue.sources import steady_slice

#: the coarse chain of tests/cugh (P1 housing at 0.15 m, 24 modes), 0.06 s
COARSE_CLI = ["--mesh-size", "0.15", "--order", "1", "--modes", "24", "--duration", "0.06"]
PEAKS = [f"peak{i}" for i in range(1, 6)]
#: fatigue.csv keeps 6 significant digits (shearer.results.write_csv: %.6g)
CSV = 1e-5


def _shearer(*args):
    from shearer.cli import app

    r = CliRunner().invoke(app, [str(a) for a in args], env={"COLUMNS": "200"})
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("cugh") / "run"
    r = _shearer("run", "cugh", *COARSE_CLI, "--out", out)
    assert r.exit_code == 0, r.output
    return out


def _stored(run_dir, variable="hot_spot_stress"):
    with xr.open_dataset(run_dir / "result.nc", engine="h5netcdf") as ds:
        ds = ds.load()
    sl = steady_slice(ds)
    t = ds["time"].to_numpy()
    return ds, {h: ds[variable].sel(hot_spot=h).to_numpy()[sl] for h in PEAKS}, \
        float(t[1] - t[0])


def test_run_stores_hot_spot_histories(run_dir):
    ds, _, _ = _stored(run_dir)
    assert ds.attrs["preset"] == "cugh"
    for name in ("hot_spot_stress", "hot_spot_signed_von_mises", "hot_spot_tensor"):
        assert ds[name].attrs["units"] == "Pa"
        assert ds[name].dims[0] == "hot_spot" and ds[name].dims[-1] == "time"
    assert list(ds["hot_spot"].values) == PEAKS
    assert list(ds["component"].values) == ["xx", "yy", "zz", "xy", "yz", "xz"]
    loc = ds["hot_spot_location"]
    assert loc.attrs["units"] == "m" and loc.dims == ("hot_spot", "direction")
    xyz = loc.to_numpy()
    gaps = np.linalg.norm(xyz[:, None] - xyz[None], axis=2)[np.triu_indices(5, 1)]
    cfg_min = 0.2  # [hot_spots] min_distance of the shipped cugh.toml
    assert gaps.min() >= cfg_min
    n = ds["hot_spot_normal"].to_numpy()
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    # the critical-plane stress is n^T sigma n of the stored tensor
    s = ds["hot_spot_tensor"].to_numpy()  # (K, 6, nt)
    w = np.array([n[:, 0] ** 2, n[:, 1] ** 2, n[:, 2] ** 2, 2 * n[:, 0] * n[:, 1],
                  2 * n[:, 1] * n[:, 2], 2 * n[:, 0] * n[:, 2]]).T
    sn = np.einsum("kct,kc->kt", s, w)
    assert np.abs(sn - ds["hot_spot_stress"].to_numpy()).max() <= 1e-9 * np.abs(sn).max()
    assert np.abs(sn).max() > 0


def test_hot_spot_table_and_figure(run_dir):
    """hot_spots.csv: one row per spot, its location, and over the steady window the
    largest |von Mises| and the range of the normal stress of the stored histories."""
    assert (run_dir / "hot_spots.png").is_file()
    table = pd.read_csv(run_dir / "hot_spots.csv").set_index("hot_spot")
    ds, normal, _ = _stored(run_dir)
    _, vm, _ = _stored(run_dir, "hot_spot_signed_von_mises")
    for h in PEAKS:
        row = table.loc[h]
        assert row["max_von_mises_MPa"] == pytest.approx(np.abs(vm[h]).max() / 1e6, rel=CSV)
        assert row["normal_stress_range_MPa"] == pytest.approx(np.ptp(normal[h]) / 1e6,
                                                               rel=CSV)
        assert [row["x_m"], row["y_m"], row["z_m"]] == pytest.approx(
            ds["hot_spot_location"].sel(hot_spot=h).to_numpy(), rel=CSV, abs=1e-9)


def test_shearer_fatigue_gives_damage_per_hot_spot(run_dir, tmp_path):
    out = tmp_path / "fat"
    r = _shearer("fatigue", run_dir, "--out", out, "--no-plots")
    assert r.exit_code == 0, r.output
    table = pd.read_csv(out / "fatigue.csv").set_index("part")
    assert sorted(table.index) == [f"housing_{h}" for h in PEAKS]
    _, hist, dt = _stored(run_dir)
    curve = eurocode_direct(90e6)  # the shipped part file's category, no mean correction
    for h, sigma in hist.items():
        row = table.loc[f"housing_{h}"]
        ref = hot_spot_damage(sigma, dt, curve)
        print(f"{h}: {row['cycles']} cycles, range {row['max_range_MPa']:.3f} MPa, "
              f"damage {row['damage']:.3e}, life {row['life_h']:.3e} h")
        assert math.isfinite(row["damage"]) and row["damage"] >= 0
        assert row["life_h"] > 0
        assert row["cycles"] == ref["cycles"].total > 0
        assert row["max_range_MPa"] == pytest.approx(ref["cycles"].ranges.max() / 1e6,
                                                     rel=CSV)
        assert row["damage"] == pytest.approx(ref["damage"], rel=CSV, abs=1e-300)
        m = pd.read_csv(out / "rainflow" / run_dir.name / f"housing_{h}.csv", index_col=0)
        assert m.to_numpy().sum() == pytest.approx(row["cycles"])


def test_a_curve_without_cutoff_counts_every_cycle(run_dir, tmp_path):
    """The coarse run's ranges sit below category 90's cut-off (damage 0): with a
    material curve without knee or cut-off every cycle damages, and the damage and life
    equal hot_spot_damage's on the stored history (signed von Mises as the source)."""
    parts = tmp_path / "parts.toml"
    parts.write_text("\n".join(
        f'[fatigue.parts.{h}]\nkind = "stress"\nmodel = "cugh"\n'
        f'source = {{ variable = "hot_spot_signed_von_mises", select = {{ hot_spot = "{h}" }} }}\n'
        'mean_stress = "none"\n'
        'sn = { curve = "material", reference_range = "100 MPa", reference_cycles = 2e6, '
        'slope = 3 }\n' for h in PEAKS))
    out = tmp_path / "fat"
    r = _shearer("fatigue", run_dir, "--out", out, "--no-plots", "--parts", parts)
    assert r.exit_code == 0, r.output
    table = pd.read_csv(out / "fatigue.csv").set_index("part")
    _, hist, dt = _stored(run_dir, "hot_spot_signed_von_mises")
    curve = SNCurve(100e6, 2e6, 3.0, math.inf, 3.0, math.inf, "material curve")
    for h, sigma in hist.items():
        ref = hot_spot_damage(sigma, dt, curve)
        assert ref["damage"] > 0
        assert table.loc[h, "damage"] == pytest.approx(ref["damage"], rel=CSV)
        assert table.loc[h, "life_h"] == pytest.approx(ref["life_h"], rel=CSV)
        assert table.loc[h, "cycles"] == ref["cycles"].total
