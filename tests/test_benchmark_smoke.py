"""Smoke test of the integrator benchmark's test system (benchmarks/integrators.py).

Checks that the 13-DOF system is well formed and that its contacts engage in a short
Newmark run. Nothing is timed here; the benchmark itself is run with
``.venv/bin/python benchmarks/integrators.py``.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from shearer.solvers import Newmark, TimeGrid, solve

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "integrators.py"


@pytest.fixture(scope="module")
def bench():
    # Registered as "integrators": numba's disk cache records the defining module's name
    # and re-imports it on load; "integrators" is also what `python benchmarks/
    # integrators.py` can import (its folder is sys.path[0]), so cache entries written by
    # either remain loadable by the other.
    name = "integrators"
    if name in sys.modules and getattr(sys.modules[name], "__file__", None) == str(BENCH):
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def _spd(A):
    assert np.allclose(A, A.T, rtol=0, atol=1e-12 * np.abs(A).max())
    assert np.linalg.eigvalsh(A).min() > 0


def test_system_is_well_formed(bench):
    system = bench.build_system()
    assert system.n == 13
    assert len(system.dof_names) == 13
    _spd(system.M)
    _spd(system.K)
    _spd(system.C)
    m = np.diag(system.M)
    assert 500 <= m.min() and m.max() <= 20000
    fn = bench.natural_frequencies(system.M, system.K)
    assert 1.0 <= fn.min() and fn.max() <= 120.0
    assert len(bench.CONTACTS) == 4
    for i, j, kh, gap in bench.CONTACTS:
        assert 0 <= i < 13 and -1 <= j < 13 and i != j
        assert kh > 0 and 1e-4 <= gap <= 1e-3


def test_contacts_engage_in_short_newmark_run(bench):
    system = bench.build_system()
    sol = solve(system, Newmark.average_acceleration(), TimeGrid(dt=1e-4, duration=0.2))
    assert sol.q.shape == (2001, 13)
    assert np.all(np.isfinite(sol.q)) and np.all(np.isfinite(sol.v))
    assert np.all(np.isfinite(sol.a))
    assert sol.stats["newton_iterations"] > 0  # the nonlinear laws were active
    engaged = [
        np.any(np.abs(sol.q[:, i] - (sol.q[:, j] if j >= 0 else 0.0)) > gap)
        for i, j, _, gap in bench.CONTACTS
    ]
    assert any(engaged)


def test_python_rhs_matches_compiled_model(bench):
    """The scipy right-hand side and the compiled functions describe the same model."""
    system = bench.build_system()
    rhs, counter = bench.make_python_rhs(system)
    rng = np.random.default_rng(0)
    n = system.n
    q = rng.normal(scale=1e-3, size=n)
    v = rng.normal(scale=1e-2, size=n)
    t = 0.0123
    F = np.zeros(n)
    bench.harmonic_force(t, system.params, F)
    f = np.zeros(n)
    Kt = np.zeros((n, n))
    Ct = np.zeros((n, n))
    active = bench.gapped_hertz(t, q, v, system.params, f, Kt, Ct)
    assert active != 0
    acc = np.linalg.solve(system.M, F - system.C @ v - system.K @ q - f)
    dydt = rhs(t, np.concatenate((q, v)))
    assert counter[0] == 1
    np.testing.assert_allclose(dydt[:n], v)
    np.testing.assert_allclose(dydt[n:], acc, rtol=1e-9, atol=1e-9 * np.abs(acc).max())
    # tangent: central differences of the compiled contact force
    h = 1e-9
    J = np.zeros((n, n))
    for k in range(n):
        fp, fm = np.zeros(n), np.zeros(n)
        dq = np.zeros(n)
        dq[k] = h
        bench.gapped_hertz(t, q + dq, v, system.params, fp, np.zeros((n, n)), np.zeros((n, n)))
        bench.gapped_hertz(t, q - dq, v, system.params, fm, np.zeros((n, n)), np.zeros((n, n)))
        J[:, k] = (fp - fm) / (2 * h)
    np.testing.assert_allclose(Kt, J, rtol=1e-5, atol=1e-5 * np.abs(Kt).max())


@pytest.fixture(scope="module")
def vp_bench():
    # benchmarks/vertical_pitch.py imports its sibling machine_bench (its folder is
    # sys.path[0] when run as a script)
    folder = str(BENCH.parent)
    if folder not in sys.path:
        sys.path.insert(0, folder)
    import machine_bench
    import vertical_pitch

    return machine_bench, vertical_pitch


def test_vertical_pitch_rhs_matches_compiled_model(vp_bench):
    """The scipy right-hand side of benchmarks/vertical_pitch.py and the compiled Newmark
    describe the same model: a short LSODA run agrees with our Newmark at a fine step."""
    from scipy.integrate import solve_ivp

    machine_bench, vertical_pitch = vp_bench
    model, t, sys_ = vertical_pitch.build(duration=0.2, dt_=1e-4)
    ref = solve(sys_, model.solver_settings(), TimeGrid(dt=2.5e-5, duration=0.2,
                                                        save_every=40))
    rhs = machine_bench.python_rhs(sys_)
    r = solve_ivp(rhs, (0, 0.2), np.zeros(26), method="LSODA", t_eval=ref.t, rtol=1e-8,
                  atol=1e-13)
    scale = np.max(np.abs(ref.q), axis=0) + 1e-12
    assert np.max(np.abs(r.y[:13].T - ref.q) / scale) < 1e-2
    assert np.max(np.abs(ref.q)) > 1e-5  # the drum loads moved the machine
