"""The assembled traction-swing model: laws in the matrices, the compiled nonlinear
function against the laws, calibration targets, a short run, classical damping. What
every model must do (DOF names and units, attrs, determinism, dt-halving of the
statistics, bad configurations, the linear limit against modal superposition) is in
tests/models/test_contract.py."""

import math

import numpy as np
import pytest

from shearer.config.loader import load_config
from shearer.contact.tie_rod import rod_force_core
from shearer.contact.wheel_rail import wheel_rail_core
from shearer.models.traction_swing.calibration import dominant_mode_frequency
from shearer.models.traction_swing.config import TractionSwingConfig
from shearer.models.traction_swing.model import TractionSwing


def model(**over):
    return TractionSwing(load_config(TractionSwingConfig, preset="mg500-1130wd",
                                     overrides=over).settings)


@pytest.fixture(scope="module")
def ts():
    return model()


def test_matrices_symmetric_and_definite(ts):
    M, C, K = ts.matrices(ts.static_wheel_tangent(47e3))
    for A in (M, C, K):
        assert np.allclose(A, A.T, rtol=0, atol=1e-9 * np.abs(A).max())
    assert np.linalg.eigvalsh(M).min() > 0
    assert np.linalg.eigvalsh(K).min() > 0  # wheels at their tangent hold the machine
    # without the wheels (the time integration: they are the nonlinear law) K is singular
    # in the haulage direction only: one rigid-body mode, since the shoes slide (gross slip)
    _, _, K0 = ts.matrices(0.0)
    ev = np.linalg.eigvalsh(K0)
    assert np.sum(ev < 1e-6 * ev.max()) == 1


def test_laws_enter_the_matrices(ts):
    p = ts.parameters()
    cfg = ts.config
    assert p.k_x2 == pytest.approx(3 * cfg.arm.modulus * cfg.arm.second_moment
                                   / cfg.geometry.p**3)  # Eq. (15)
    assert p.k_qtx != p.k_htx  # lift cylinders differ at 27 and -15 deg (Eq. 13-14)
    assert p.k_qpx == 0.0  # shoe in gross slip: tangent stiffness vanishes
    A = math.pi * 0.056**2 / 4
    assert p.k_ckx == pytest.approx(2.1e11 * A / 3.46)  # axial tie rod, Table 4 length
    assert p.c_zx4 == pytest.approx(cfg.damping.loss_time * p.k_zx4)


def _welch_peaks(over, seeds):
    """welch_hz per DOF of 20 s runs of the preset (its broadband drum loads) at the base
    condition, one row per load seed."""
    from shearer.models.pipeline import run_model
    from shearer.models.registry import get_model

    m = get_model("traction-swing")
    rows = []
    for seed in seeds:
        s = run_model(m, m.load(overrides={**over, "stochastic.seed": seed})).summary
        rows.append(dict(zip(s.dof, s.welch_hz, strict=True)))
    return rows


def test_calibrated_arm_mode_at_table6(ts):
    """calibrated, 000 Table 6 (issue 13): arm J_e and beta_e are fitted to the spectrum
    peaks under the broadband loads in the variant lift_cylinder=printed, where gamma2
    peaks at the front drum-arm swing on the arm section: the linearised mode with the
    largest beta1 share is near 16.74 Hz there (within 10 %: the broadband peak sits
    above the linear mode), the simulated welch_hz of gamma2 and x4 within 5 % of 16.74
    and 11.23 Hz on load seeds 0 and 1, and in the physical variant x4 still within 5 %
    (there gamma2 takes a drum line: docs/models/traction_swing.md)."""
    printed = model(**{"cylinder.variant": "printed"})
    assert dominant_mode_frequency(printed, "beta1") == pytest.approx(16.74, rel=0.10)
    for row in _welch_peaks({"cylinder.variant": "printed"}, (0, 1)):
        assert row["gamma2"] == pytest.approx(16.74, rel=0.05), row
        assert row["x4"] == pytest.approx(11.23, rel=0.05), row
    for row in _welch_peaks({}, (0,)):
        assert row["x4"] == pytest.approx(11.23, rel=0.05), row


@pytest.mark.parametrize("about", [False, True])
def test_compiled_nonlinear_matches_laws(ts, about):
    """The compiled laws against the laws, in absolute coordinates and about a reference
    state q_ref (the model integrates about its static equilibrium): f(u) = f_abs(q_ref +
    u)."""
    from shearer.models.traction_swing.model import MESH_PHASES

    t = np.linspace(0, 0.01, 11)
    rng = np.random.default_rng(3)
    q_ref = rng.normal(scale=4e-3, size=13) if about else np.zeros(13)
    sys = ts.system(t, loads=np.zeros((4, t.size)), about=q_ref if about else None)
    w = ts.wheel_arguments()
    for _ in range(20):
        x = rng.normal(scale=6e-3, size=13)  # the state about q_ref
        q = q_ref + x
        v = rng.normal(scale=0.05, size=13)
        f = np.zeros(13)
        Kt = np.zeros((13, 13))
        Ct = np.zeros((13, 13))
        sys.nonlinear(0.003, x, v, sys.params, f, Kt, Ct)
        expect = np.zeros(13)
        for i, ph in zip((4, 9), MESH_PHASES, strict=True):
            expect[i] += wheel_rail_core(q[i], v[i], 0.003, *w, ph)[0]
        h = 0.5 * ts.config.geometry.j
        from shearer.models.traction_swing.matrices import ROD_LEVER_SIGN

        for r, k in ts.rods():
            s = ROD_LEVER_SIGN[r.name]
            for a, b, e in ((3, 6, 2), (6, 7, 10)):
                u = q[b] - q[a] + s * h * q[e]
                F, _ = rod_force_core(u, 2 * k, 0.5 * r.pretension_travel)
                corr = (F - 2 * k * 0.5 * r.pretension_travel) - 2 * k * u  # beyond linear
                expect[b] += corr
                expect[a] -= corr
                expect[e] += s * h * corr
        assert np.allclose(f, expect, rtol=1e-10, atol=1e-6)
        # tangent: finite differences of f
        dq = 1e-9
        for i in (3, 4, 6):
            qp = x.copy()
            qp[i] += dq
            fp = np.zeros(13)
            sys.nonlinear(0.003, qp, v, sys.params, fp, np.zeros((13, 13)), np.zeros((13, 13)))
            fd = (fp - f) / dq
            assert np.allclose(fd, Kt[:, i], rtol=1e-3, atol=1e-3 * np.abs(Kt).max() + 1.0)


def test_short_run_from_rest_engages_the_wheels():
    """Started at the assembly reference (``simulation.initial_state = "rest"``: wheels
    centred in their gap), the machine is pushed onto the flanks with impacts."""
    m = model(**{"simulation.duration": "4 s", "simulation.steady_start": "1 s",
                 "simulation.initial_state": "rest"})
    sol, t = m.simulate()
    assert sol.q.shape == (40001, 13)
    assert np.all(np.isfinite(sol.q))
    q = sol.q + m.equilibrium().q  # the state is measured from the static equilibrium
    assert np.abs(q[0]).max() == 0.0  # started at the assembly reference
    (Ff, Sf), (Fr, Sr) = m.wheel_forces(sol.t, q, sol.v)
    early = sol.t < 1.0
    assert np.any(Sf[early] == 2) or np.any(Sr[early] == 2)  # start-up impacts (000 Fig. 7c)
    late = sol.t > 2.5
    # after the start-up impacts the wheels stay on their flank nearly all the time
    assert np.mean(Sf[late] >= 1) > 0.9 and np.mean(Sr[late] >= 1) > 0.9
    # static equilibrium in the haulage direction: the shoes slide (no tangential
    # stiffness), so the two wheels carry the two drums' traction loads between them
    L = m.loads(sol.t)
    drums = np.abs(L[0, late]).mean() + np.abs(L[2, late]).mean()
    assert -(Ff[late].mean() + Fr[late].mean()) == pytest.approx(drums, rel=0.15)


def test_damping_is_stiffness_proportional():
    """With the cylinders' loss time equal to the machine's, the damping is classical,
    C = eta K at the wheels' static tangent: the modes of ``shearer modes`` diagonalise C
    too (the linear limit against modal superposition is in tests/models/test_contract.py)."""
    m = model(**{"cylinder.loss_time": "1 ms"})
    M, C, K = m.matrices(m.static_wheel_tangent(47e3))
    eta = m.config.damping.loss_time
    assert np.allclose(C, eta * K, rtol=1e-12, atol=1e-9 * np.abs(C).max())
