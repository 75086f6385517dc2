"""The assembled vertical-pitch model (paper 001): assembly, compiled pin law against the
law, a short run in which the pins bear on their flanks, the calibration target of 001
Table 7 that the linear model meets, the zero-clearance limit of the compiled pin law
against the modes of ``shearer modes vertical-pitch`` (docs/models/vertical_pitch.md).
What every model must do (DOF names and units, attrs, determinism, dt-halving of the
statistics, bad configurations, the linear limit of the linearisation against modal
superposition) is in tests/models/test_contract.py."""

import numpy as np
import pytest

from shearer.config.loader import load_config
from shearer.contact.pin_clearance import pin_contact_core
from shearer.models.vertical_pitch.config import VerticalPitchConfig
from shearer.models.vertical_pitch.model import VerticalPitch, static_pin_load
from shearer.models.vertical_pitch.parameters import DOF_NAMES


def model(**over):
    return VerticalPitch(load_config(VerticalPitchConfig, preset="mg500-1130wd",
                                     overrides=over).settings)


@pytest.fixture(scope="module")
def vp():
    return model()


def test_matrices(vp):
    M, C, K = vp.matrices(vp.pin_tangent(static_pin_load(vp)))
    for A in (M, C, K):
        assert np.allclose(A, A.T, atol=1e-9 * np.abs(A).max())
    assert np.linalg.eigvalsh(M).min() > 0
    assert np.linalg.eigvalsh(K).min() > 0


def test_pin_tangent_matches_law(vp):
    c, EL = vp.pin()
    k = vp.pin_tangent(35e3)
    # finite difference of the law around the deformation carrying 35 kN
    from scipy.optimize import brentq

    from shearer.contact.pin_clearance import liu_force_core

    d = brentq(lambda x: liu_force_core(x, c, EL)[0] - 35e3, 1e-15, 1.0)
    h = 1e-9
    fd = (liu_force_core(d + h, c, EL)[0] - liu_force_core(d - h, c, EL)[0]) / (2 * h)
    assert k == pytest.approx(fd, rel=1e-5)


def test_compiled_pins_match_law(vp):
    t = np.linspace(0, 0.01, 11)
    sys = vp.system(t, loads=np.zeros((4, t.size)))
    c, EL = vp.pin()
    r = vp.config.vertical.traction_length
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.normal(scale=3e-4, size=13)
        f = np.zeros(13)
        sys.nonlinear(0.0, q, np.zeros(13), sys.params, f, np.zeros((13, 13)),
                      np.zeros((13, 13)))
        expect = np.zeros(13)
        for i, j, e in ((1, 2, 3), (9, 6, 7)):
            F, _, _ = pin_contact_core(q[i] - q[j] - 0.5 * r * q[e], c, EL)
            expect[i] += F
            expect[j] -= F
            expect[e] -= 0.5 * r * F
        assert np.allclose(f, expect, rtol=1e-12, atol=1e-9)


def test_short_run_pins_bear(vp):
    sol, _ = vp.simulate(duration=1.0)
    assert np.all(np.isfinite(sol.q))
    c, _ = vp.pin()
    r = vp.config.vertical.traction_length
    q = sol.q + vp.equilibrium().q  # the state is measured from the static equilibrium
    s = q[:, 1] - q[:, 2] - 0.5 * r * q[:, 3]
    # weight of drum and rocker arm plus the drum load: the front pin bears on its lower
    # flank throughout, from the start
    assert np.all(s < -c)


def test_calibrated_modes_match_table7(vp):
    """calibrated, 001 Table 7. The arm J is fitted to the mode: the front drum-arm swing
    mode is at 14.24 Hz and calibrate_arm returns the preset's J. The traction-part -
    support joint k_zy5 is fitted (issue 13) to the spectrum peak of y12 under the
    broadband loads, seed mean of load seeds 0-3 (20 s, base condition): that mean is
    within 5 % of 8.76 Hz; the front-end heave mode (largest y12 share) stays within 5 %
    of it too, below the mode fit of k_zy5 = k_zy12 (calibrate_supports). The simulated
    rocker arm does not meet 14.24 Hz (docs/models/vertical_pitch.md)."""
    from shearer.models.pipeline import run_model
    from shearer.models.registry import get_model
    from shearer.models.vertical_pitch.calibration import (
        TABLE7,
        calibrate_arm,
        calibrate_supports,
        mode_frequency,
    )

    v = vp.config.vertical
    assert mode_frequency(vp, "beta1") == pytest.approx(TABLE7["y2"], rel=0.005)
    assert calibrate_arm(vp) == pytest.approx(v.arm_second_moment, rel=0.01)  # the preset
    assert mode_frequency(vp, "y12") == pytest.approx(TABLE7["y12"], rel=0.05)
    assert calibrate_supports(vp) > v.support_traction  # the mode fit is stiffer
    m = get_model("vertical-pitch")
    peaks = []
    for seed in range(4):
        s = run_model(m, m.load(overrides={"stochastic.seed": seed})).summary
        peaks.append(float(s.loc[s.dof == "y12", "welch_hz"].iloc[0]))
    assert np.mean(peaks) == pytest.approx(TABLE7["y12"], rel=0.05), peaks


def test_zero_clearance_linear_limit_matches_modes():
    """With zero pin clearance the pin law is linear (F = pi E L delta / (2 sqrt 2)) and the
    shoes are linear springs: the model is linear. Undamped free vibration of the compiled
    nonlinear model started from a combination of the low modes printed by
    ``shearer modes vertical-pitch`` (run.modes_table) equals their modal superposition."""
    import dataclasses

    from shearer.models.vertical_pitch.run import load, modes_table
    from shearer.solvers import TimeGrid, solve

    over = {"vertical.pin_hole_radius": "80 mm", "vertical.pin_radius": "80 mm"}
    table = modes_table(load(overrides=over))
    m = VerticalPitch(load(overrides=over).settings)
    c, EL = m.pin()
    assert c == 0.0
    assert m.pin_tangent(1e3) == pytest.approx(m.pin_tangent(1e5), rel=1e-9)  # linear
    low = table[table.frequency_hz < 20.0]
    assert len(low) >= 3
    Phi = low[[f"phi_{d}" for d in DOF_NAMES]].to_numpy().T
    w = 2 * np.pi * low.frequency_hz.to_numpy()
    amp = 1e-4 * np.array([1.0, -0.7, 0.5, 0.3, -0.2][: len(low)])
    amp = amp / np.abs(Phi @ amp).max() * 1e-4
    dt, T = 2e-5, 0.5
    t = np.arange(int(round(T / dt)) + 1) * dt
    # about the static equilibrium under the weights alone (zero drum load): with zero
    # clearance the pin law is linear, so the tangent (the modes of `shearer modes`) is
    # the same at every state, and about an equilibrium the motion is free vibration
    eq = m.equilibrium(np.zeros(4))
    sys_ = m.system(t, loads=np.zeros((4, t.size)), about=eq.q)
    sys_ = dataclasses.replace(sys_, C=np.zeros_like(sys_.C))
    sol = solve(sys_, m.solver_settings(), TimeGrid(dt=dt, duration=T, save_every=10),
                q0=Phi @ amp)
    assert sol.stats["newton_iterations"] > 0  # the compiled pin law was in the loop
    expect = (np.cos(np.outer(sol.t, w)) * amp) @ Phi.T
    err = np.max(np.abs(sol.q - expect)) / np.abs(expect).max()
    assert err < 1e-3, err
