"""The explicit (rk4) system of the gear models: the meshes out of K and C and the whole
mesh law in :func:`shearer.models.gear_train.kernel.mesh_explicit`, with its stage-time
cache. Checked against the mesh-force formula (004 Eq. (36)-(38)) and against the split
law of the implicit system (mean meshes in K, C; variation in the force and nonlinear
functions), which the rest of the gear tests verify."""

from __future__ import annotations

import numpy as np
import pytest

from shearer.models.elements import assemble
from shearer.models.gear_train.kernel import mesh_explicit, mesh_force_history
from shearer.models.registry import get_model
from shearer.solvers import RK4, TimeGrid, solve
from shearer.solvers.forcing import table_force

TRAIN = get_model("gear-train")


@pytest.fixture(scope="module")
def train():
    s = TRAIN.load().settings
    gs = TRAIN.assemble(s, run=True)
    return s, gs, TRAIN.simulation(s)


def test_structure_matrices_plus_mean_meshes_are_the_assembled_matrices(train):
    _, gs, sim = train
    M, C, K = gs.matrices()
    Ms, Cs, Ks = gs.structure_matrices()
    _, Cm, Km = assemble([el for m in gs.meshes for el in m.elements()], gs.names)
    assert np.array_equal(Ms, M)
    assert np.max(np.abs(Ks + Km - K)) <= 1e-14 * np.max(np.abs(K))
    assert np.max(np.abs(Cs + Cm - C)) <= 1e-14 * np.max(np.abs(C))
    # the system integrated by rk4 carries the structure only
    assert np.array_equal(sim.system.K, Ks) and np.array_equal(sim.system.C, Cs)
    assert np.count_nonzero(Ks) < np.count_nonzero(K) / 3


def test_mesh_explicit_is_the_mesh_law_and_its_cache_is_keyed_on_time(train):
    """f of mesh_explicit is A^T [k(t) (A q - e) + c (A q' - e')]; a second call at the same
    t with another state uses the cached k(t), e, e' and is still the law; a call at
    another t recomputes them."""
    _, gs, sim = train
    sys_ = sim.system
    p = sys_.params
    n = sys_.n
    A = gs.mesh_matrix()
    rng = np.random.default_rng(11)
    dummy = np.zeros((1, 1))
    for t in (0.0, 0.0123, 0.0123, 0.2961, 0.0123):
        for _ in range(2):
            q = sim.q0 + rng.normal(scale=1e-6, size=n)
            v = rng.normal(scale=1e-3, size=n)
            f = np.zeros(n)
            assert mesh_explicit(t, q, v, p, f, dummy, dummy) == 1
            forces = mesh_force_history(gs.meshes, A, np.array([t]), q[None], v[None])[:, 0]
            expect = A.T @ forces
            assert np.max(np.abs(f - expect)) < 1e-9 * np.max(np.abs(expect))


def test_explicit_and_split_systems_integrate_the_same_equations(train):
    """rk4 on the explicit system and on the implicit system's split law (the same
    equations, arranged differently) agree to round-off over 10 ms of the train."""
    s, gs, sim = train
    split = TRAIN.simulation(TRAIN.load(overrides={"simulation.solver": "hht"}).settings)
    grid = TimeGrid(dt=2e-5, duration=0.01, save_every=5)
    a = solve(sim.system, RK4(), grid, q0=sim.q0, v0=sim.v0)
    b = solve(split.system, RK4(), grid, q0=sim.q0, v0=sim.v0)
    span = b.q.max(0) - b.q.min(0)
    keep = span > 0
    err = np.max(np.abs(a.q - b.q)[:, keep] / span[keep])
    assert err < 1e-9, err
    F = np.zeros(sim.system.n)
    table_force(0.0, sim.system.params, F)  # the explicit system's force is the load table
    assert np.abs(F).max() > 0
