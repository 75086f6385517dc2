"""The disk cache of the housing's mesh and modes (``shearer.fe.housing``): a second
``prepare`` with the same inputs reads the mesh and the modes back bit for bit; another
support or size gets another key; ``SHEARER_FE_CACHE=off`` switches it off."""

import numpy as np
import pytest

try:
    import gmsh  # noqa: F401

    GMSH = ""
except (ImportError, OSError) as exc:
    GMSH = f"gmsh is not usable here: {exc}"

pytestmark = pytest.mark.skipif(bool(GMSH), reason=GMSH or "gmsh works")
SIZE = 0.15


def test_second_prepare_reads_mesh_and_modes_back(tmp_path, monkeypatch):
    from shearer.fe.housing import prepare

    monkeypatch.setenv("SHEARER_FE_CACHE", str(tmp_path))
    first = prepare(size=SIZE, order=1)
    m1 = first.modes(4)
    assert "cached" not in m1.timings
    assert len(list(tmp_path.glob("mesh-*.npz"))) == 1
    assert len(list(tmp_path.glob("modes-*.npz"))) == 1
    again = prepare(size=SIZE, order=1)
    assert again.cache_key == first.cache_key
    np.testing.assert_array_equal(again.housing.mesh.points, first.housing.mesh.points)
    np.testing.assert_array_equal(again.housing.mesh.tets, first.housing.mesh.tets)
    assert again.housing.mesh.groups.keys() == first.housing.mesh.groups.keys()
    for k, v in first.housing.mesh.groups.items():
        np.testing.assert_array_equal(again.housing.mesh.groups[k], v)
    assert again.housing.cad_volume == first.housing.cad_volume
    assert again.housing.sensors == first.housing.sensors
    m2 = again.modes(4)
    assert m2.timings["cached"] == 1.0 and m2.factoriser == m1.factoriser
    np.testing.assert_array_equal(m2.omega2, m1.omega2)
    np.testing.assert_array_equal(m2.shapes, m1.shapes)
    # more modes, or another support: new entries, not the old ones
    assert "cached" not in again.modes(5).timings
    free = prepare(size=SIZE, order=1, free=True)
    assert free.cache_key != first.cache_key
    m3 = free.modes(7)
    assert "cached" not in m3.timings and m3.rigid.sum() == 6


def test_cache_off(tmp_path, monkeypatch):
    from shearer.fe.housing import cache_dir, prepare

    monkeypatch.setenv("SHEARER_FE_CACHE", "off")
    assert cache_dir() is None
    run = prepare(size=SIZE, order=1)
    assert run.cache_key is None
    assert "cached" not in run.modes(3).timings


def test_prune_keeps_the_cache_under_its_limit_least_recently_used_first(tmp_path):
    """Entries of 1 MB each, a 2.5 MB limit; the entry read last survives
    an older unread one, the entry just written is never deleted."""
    import os

    from shearer.fe.housing import _save, _used, prune_cache

    blob = np.zeros(125_000)  # 1 MB
    names = [tmp_path / f"modes-{i}.npz" for i in range(3)]
    for i, p in enumerate(names):
        np.savez(p, a=blob)
        os.utime(p, (1000.0 + i, 1000.0 + i))  # written in this order
    assert prune_cache(tmp_path, limit_mb=10) == 0  # under the limit: nothing goes
    _used(names[0])  # the oldest is read again: now the most recent
    assert prune_cache(tmp_path, limit_mb=2.5) == 1
    assert [p.exists() for p in names] == [True, False, True]
    os.environ["SHEARER_FE_CACHE_MB"] = "1.5"
    try:
        new = tmp_path / "mesh-new.npz"
        _save(new, a=blob)  # writing prunes: only the new entry fits
    finally:
        del os.environ["SHEARER_FE_CACHE_MB"]
    assert new.exists() and sorted(tmp_path.glob("*.npz")) == [new]
    (tmp_path / "other.txt").write_text("x" * 3_000_000)  # not a cache entry:
    assert prune_cache(tmp_path, limit_mb=1.5) == 0  # neither counted nor deleted
    assert new.exists() and (tmp_path / "other.txt").exists()
