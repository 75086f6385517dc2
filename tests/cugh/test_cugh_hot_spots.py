"""The chain's ``[hot_spots]``: user points and node groups reach the run's hot-spot
outputs, no peak sits on a coupled hole, and bad settings exit with the key named."""

import numpy as np
import pytest

from shearer.errors import ConfigError

USER = {"hot_spots.names": ["bottom_mid"], "hot_spots.x": ["0.9 m"],
        "hot_spots.y": ["0 m"], "hot_spots.z": ["0.02 m"],
        "hot_spots.groups": ["hinge_pivot"], "hot_spots.exclude_coupled": True}


@pytest.fixture(scope="module")
def user_run(coarse):
    from shearer.models.registry import get_model

    model = get_model("cugh")
    loaded = model.load(None, None, {**coarse, **USER, "simulation.duration": "0.04 s",
                                     "simulation.steady_start": "0.01 s"})
    return model, loaded, model.solve(loaded)


def _out(sol, name):
    return next(o for o in sol.outputs if o.name == name)


def test_user_points_and_groups_are_followed(user_run):
    _, loaded, sol = user_run
    res = sol.extra
    hs = res.transient.hot_spots
    names = list(_out(sol, "hot_spot_stress").coords["hot_spot"])
    assert names == ["peak1", "peak2", "peak3", "peak4", "peak5", "bottom_mid", "hinge_pivot"]
    loc = _out(sol, "hot_spot_location").data
    # the user point is the rule point nearest to the requested place
    want = np.array([0.9, 0.0, 0.02])
    assert np.linalg.norm(loc[5] - want) < 0.15  # within one coarse element (0.15 m)
    mesh = res.housing.run.fe.mesh
    tets = mesh.tets[hs.spots.element]
    assert np.isin(tets[6], mesh.group("hinge_pivot")).any()
    # no peak on an element touching a coupled hole (exclude_coupled)
    holes = np.concatenate([mesh.group(h) for h in res.housing.run.housing.holes])
    assert not np.isin(tets[:5], holes).any()
    for name in ("hot_spot_stress", "hot_spot_signed_von_mises"):
        o = _out(sol, name)
        assert o.units == "Pa" and o.data.shape == (7, sol.t.size)
        assert np.all(np.isfinite(o.data)) and o.data[:, 0].tolist() == [0.0] * 7
    assert loaded.settings.hot_spots.names == ["bottom_mid"]


@pytest.mark.parametrize("over, key", [
    ({"hot_spots.names": ["a"]}, "hot_spots"),
    ({"hot_spots.count": 0}, "hot_spots.count"),
    ({"hot_spots.min_distance": "-1 m"}, "hot_spots.min_distance"),
])
def test_bad_hot_spot_settings_name_the_key(over, key):
    from shearer.models.registry import get_model

    with pytest.raises(ConfigError) as err:
        get_model("cugh").load(None, None, over)
    assert err.value.key == key
