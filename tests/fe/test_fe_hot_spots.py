"""Hot-spot stress histories of the modal transient (shearer.fe.hot_spots): a cantilever's
bending stress against sigma = M(t) c / I, the per-mode precomputation against the
full-field recovery, and the spread of the selected spots."""

import numpy as np
import pytest

from shearer.fe.couplings import Coupling, reduce
from shearer.fe.elasticity import StressEvaluator, assemble
from shearer.fe.hot_spots import COMPONENTS, HotSpotSpec, von_mises_of
from shearer.fe.modes import solve_modes
from shearer.fe.transient import Loads, modal_transient

L, B, H = 0.5, 0.05, 0.05
F0 = 2e3  # N, tip force amplitude


def _box(nx, ny, nz):
    """The box [0, L] x [0, B] x [0, H] of tests/fe/conftest.py (groups root and tip)."""
    from skfem import MeshTet

    from shearer.fe.mesh import FeMesh

    m = MeshTet.init_tensor(np.linspace(0, L, nx + 1), np.linspace(0, B, ny + 1),
                            np.linspace(0, H, nz + 1))
    p = np.ascontiguousarray(m.p.T)
    g = {"root": np.flatnonzero(np.isclose(p[:, 0], 0.0)),
         "tip": np.flatnonzero(np.isclose(p[:, 0], L))}
    return FeMesh(p, np.ascontiguousarray(m.t.T).astype(np.int64), g, "box")


@pytest.fixture(scope="module")
def beam():
    mesh = _box(10, 2, 2)
    fe = assemble(mesh, order=2)
    red = reduce(fe, [Coupling("tip")], [("root", ("x", "y", "z"))])
    modes = solve_modes(red.K, red.M, n=6)
    return fe, red, modes


def _slow_loads(modes, periods=1.0):
    """A tip force F0 (1 - cos w t) / 2 in z at 1/80 of the first frequency: quasi-static
    (dynamic amplification 1 / (1 - r^2) - 1 = 1.6e-4), and starting with zero rate, so
    the start excites free vibration of relative size ~ r^2 only."""
    f1 = modes.frequencies[0]
    f = f1 / 80
    dt = 1 / (f * 400)
    t = np.arange(0, periods / f + dt / 2, dt)
    fz = F0 * 0.5 * (1 - np.cos(2 * np.pi * f * t))
    force = np.column_stack([0 * t, 0 * t, fz])
    return Loads(t, {"tip": force}), fz


def test_cantilever_bending_stress_is_m_c_over_i(beam):
    """At a user point near the root (top fibre, 3 heights from the clamp, 7 from the
    rigid tip: outside both end zones of Saint-Venant), the stress sigma_xx equals the
    beam's -F(t) (L - x) (z - H/2) / I at the rule point's own location; the signed von
    Mises and the critical-plane normal stress (normal along x) equal it too.

    Tolerance 2 % of the peak: the exact Saint-Venant field has a strain bilinear in x
    and z, a P2 tetrahedron's strain is linear, so the point stress carries an error of
    about a per cent on this mesh (two elements through the height; measured once: 0.8,
    1.0, 0.22 % with 1, 2, 4 elements through the height -- the rule point's place in
    its element moves with the mesh, so no clean rate); the dynamic and start-up parts
    are below 2e-4."""
    fe, red, modes = beam
    loads, fz = _slow_loads(modes)
    spec = HotSpotSpec(count=0, points={"root_top": (3 * H, B / 2, 0.95 * H)})
    res = modal_transient(red, modes, loads, damping_ratio=0.02, static=True,
                          n_instants=5, hot_spots=spec)
    hs = res.hot_spots
    x, _, z = hs.spots.location[0]
    inertia = B * H ** 3 / 12
    closed = -fz * (L - x) * (z - H / 2) / inertia
    sxx = hs.stress[0, :, COMPONENTS.index("xx")]
    peak = np.abs(closed).max()
    err = {"sigma_xx": np.abs(sxx - closed).max() / peak,
           "signed_von_mises": np.abs(hs.signed_von_mises[0] - closed).max() / peak,
           "normal_stress": np.abs(hs.normal_stress[0] - closed).max() / peak}
    print(f"hot spot at x = {x:.4f}, z = {z:.4f} m, peak {peak / 1e6:.2f} MPa, errors "
          + ", ".join(f"{k} {v:.2e}" for k, v in err.items()))
    assert peak > 1e6 and z > H / 2  # a compressive top fibre
    assert np.all(hs.signed_von_mises[0] <= 1e-3 * peak)  # signed: compression
    assert abs(abs(hs.normal[0, 0]) - 1) < 1e-3  # the critical plane is normal to x
    for v in err.values():
        assert v < 0.02


def test_precomputed_stress_equals_full_field_recovery(beam):
    """S_q q + S_f f at the spots equals the stress of the expanded displacement field
    (full strain operator, then Hooke) and its von Mises equals StressEvaluator's at a
    few instants, to 1e-10 relative (with and without the static correction)."""
    fe, red, modes = beam
    t = np.arange(0, 0.01 + 5e-5 / 2, 5e-5)
    f = np.column_stack([3e3 * np.sin(2 * np.pi * 400 * t), 1e3 * np.cos(2 * np.pi * 90 * t),
                         2e3 * np.sin(2 * np.pi * 1500 * t)])
    loads = Loads(t, {"tip": f})
    ev = StressEvaluator(fe)
    lam, mu = ev.lam, ev.mu
    for static in (True, False):
        res = modal_transient(red, modes, loads, static=static, n_instants=8,
                              hot_spots=HotSpotSpec(count=4))
        hs = res.hot_spots
        from shearer.fe.transient import newmark_modal, static_correction

        B_, fh = loads.matrix(red)
        omega = np.sqrt(modes.omega2)
        q, _, _ = newmark_modal(omega, np.full(omega.size, 0.02), fh @ (B_.T @ modes.shapes),
                                loads.dt)
        R = static_correction(red, modes, B_) if static else None
        for i in (37, 101, 180):
            ur = modes.shapes @ q[i] + (R @ fh[i] if static else 0.0)
            u = red.expand(ur)
            field = ev(u)
            eps = (ev.G @ u).reshape(6, *ev.shape)[:, hs.spots.element, hs.spots.point]
            full = 2 * mu * eps
            full[:3] += lam * eps[:3].sum(axis=0)
            mine = hs.stress[:, i, :].T
            scale = np.abs(full).max()
            assert scale > 0
            assert np.abs(mine - full).max() < 1e-10 * scale
            vm = field.von_mises[hs.spots.element, hs.spots.point]
            assert np.abs(von_mises_of(hs.stress[:, i]) - vm).max() < 1e-10 * vm.max()


def test_selected_hot_spots_are_spread(beam):
    """The K peaks are distinct places at least min_distance apart, in descending order
    of the envelope, the first one the envelope's maximum; a named group's spot lies on
    an element touching the group, and excluded groups give no peak."""
    fe, red, modes = beam
    loads, _ = _slow_loads(modes, periods=0.5)
    d = 0.08
    spec = HotSpotSpec(count=4, min_distance=d, groups=("x>=0.45",), exclude=("root",))
    res = modal_transient(red, modes, loads, n_instants=10, hot_spots=spec)
    s = res.hot_spots.spots
    assert s.names == ("peak1", "peak2", "peak3", "peak4", "x>=0.45")
    peaks = s.location[:4]
    gaps = np.linalg.norm(peaks[:, None] - peaks[None], axis=2)[np.triu_indices(4, 1)]
    print("hot spots:", np.round(peaks, 4).tolist(), "least gap", gaps.min())
    assert gaps.min() >= d
    env = res.envelope[s.element, s.point]
    assert np.all(np.diff(env[:4]) <= 0)
    root = fe.mesh.groups["root"]
    allowed = ~np.isin(fe.mesh.tets, root).any(axis=1)
    assert env[0] == res.envelope[allowed].max()
    assert not np.isin(fe.mesh.tets[s.element[:4]], root).any()
    assert np.isin(fe.mesh.tets[s.element[4]], fe.mesh.group("x>=0.45")).any()
    # without the spacing the four highest points crowd one corner
    close = modal_transient(red, modes, loads, n_instants=10,
                            hot_spots=HotSpotSpec(count=4, min_distance=0.0,
                                                  exclude=("root",))).hot_spots.spots
    spread = np.linalg.norm(np.ptp(close.location, axis=0))
    assert spread < d
    # a user point off the part is refused, naming it
    from shearer.errors import ConfigError
    from shearer.fe.hot_spots import select_hot_spots

    with pytest.raises(ConfigError, match="not on the part") as err:
        select_hot_spots(fe.mesh, res.envelope, StressEvaluator(fe).points,
                         HotSpotSpec(count=0, points={"far": (2.0, 0.0, 0.0)}))
    assert err.value.key == "hot_spots.points.far"


def test_bad_hot_spot_input_is_named():
    from shearer.errors import ConfigError

    with pytest.raises(ConfigError, match="no hot spot"):
        HotSpotSpec(count=0)
    with pytest.raises(ConfigError, match="min_distance"):
        HotSpotSpec(min_distance=-1.0)
