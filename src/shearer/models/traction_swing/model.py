"""The 13-DOF traction-swing model of the MG500/1130WD (paper 000) as data plus compute.

Assembly (details and every decision in ``docs/models/traction_swing.md``):

* M, C, K: the resolved element list of :mod:`.matrices` (000 Eq. (3)) with the stiffnesses
  of the laws in :mod:`shearer.contact`: ranging arm (000 Eq. (15)), lift cylinders at the lift
  angles (000 Eq. (11)-(14)), shoe tangential stiffness (000 Eq. (4)-(6)), tie
  rods (000 Eq. (16)-(19), 000 Table 4). Element damping c = eta k (the paper gives none).
* The wheels on the pin rail (000 Eq. (7)-(10)) are not in K: they are the gapped Hertz law of the
  compiled nonlinear function (:mod:`.kernel`); so is the slackening of the tie rods.
* F(t): the drum loads of the load library (000 Eq. (1)-(2), corrected) on both drums, mapped
  to the 13 generalised forces by the resolved force vector (virtual work), plus the
  weights: the virtual work of m g of every point mass of :func:`.matrices.mass_elements`
  through its velocity rows (:func:`shearer.models.elements.gravity_force`), in the
  machine frame pitched by lambda, ``g_t = -g sin(lambda)`` along the traction axis and
  ``g_n = -g cos(lambda)`` normal to it: the arms and drums hang on the lift cylinders
  (gamma) and arm sections (beta), and at a pitch the whole machine weighs on its wheels.
* Static equilibrium (:meth:`TractionSwing.equilibrium`): ``K q + f_nl(q, 0) = B L_mean +
  G`` with the mean drum loads of the run and the mean gear error, solved by
  :func:`shearer.models.equilibrium.static_equilibrium`; the machine rests on the back
  flank of both wheels (x4, x9 about -d_xz/2 - (F/k_h)^(2/3), -5.2 mm at the base
  condition). The system is integrated *about* it (:meth:`TractionSwing.system`,
  ``about``): q is the vibration displacement, the equilibrium the output
  ``static_displacement``, and the run starts there at rest (``simulation.initial_state =
  "equilibrium"``) or at the assembly reference q_abs = 0 (``"rest"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ...contact.fractal_shoe import (
    shoe_parameters_for_load,
    tangent_stiffness,
    tangential_stiffness,
)
from ...contact.lift_cylinder import LiftCylinder, stiffness_at_angle
from ...contact.ranging_arm import ranging_arm_stiffness
from ...contact.tie_rod import TieRod, machine_rods
from ...contact.wheel_rail import wheel_rail_core
from ...solvers import HHT, Newmark, SecondOrderSystem
from ...solvers.forcing import table_force
from ..elements import STANDARD_GRAVITY, gravity_force
from ..equilibrium import Equilibrium, EquilibriumStart, static_equilibrium
from .config import TractionSwingConfig
from .kernel import traction_nonlinear
from .matrices import (
    DOF_NAMES,
    ROD_LEVER_SIGN,
    TractionSwingParameters,
    damping_matrix,
    force_vector,
    mass_elements,
    mass_matrix,
    stiffness_matrix,
)

I_X4, I_X9 = 4, 9
#: phases of the gear error e0 + ea sin(w_mesh t + phase) of the front and rear wheel at
#: t = 0 (not given by 000): both start at their mean, so a run started in the static
#: equilibrium (mean gear error) has no step in a wheel contact at t = 0 (with the rear
#: phase pi/2 of earlier versions the rear contact started 0.1 mm = ea deeper, a 34 kN
#: kick); the two meshes are in antiphase
MESH_PHASES = (0.0, math.pi)


@njit(cache=True)
def _wheel_post(t, x, v, half_gap, k_h, alpha, v_imp, e0, ea, w_mesh, phase):  # pragma: no cover
    n = t.shape[0]
    F = np.empty(n)
    S = np.empty(n, dtype=np.int64)
    for i in range(n):
        f, _, _, s = wheel_rail_core(x[i], v[i], t[i], half_gap, k_h, alpha, v_imp, e0, ea,
                                     w_mesh, phase)
        F[i] = f
        S[i] = s
    return F, S


@dataclass(frozen=True)
class TractionSwing(EquilibriumStart):
    ndof = 13
    config: TractionSwingConfig

    # --- stiffness laws -----------------------------------------------------------------
    def cylinder(self) -> LiftCylinder:
        c = self.config.cylinder
        return LiftCylinder(bulk_modulus=c.bulk_modulus, bore=c.bore, rod=c.rod,
                            stroke=c.stroke, dead_volume_cap=c.dead_volume,
                            dead_volume_rod=c.dead_volume, hinge_radius=self.config.geometry.b,
                            reference_travel=c.reference_travel)

    def rods(self) -> list[tuple[TieRod, float]]:
        return machine_rods(self.config.tie_rods, self.config.tie_rods.form)

    def shoe_stiffness(self) -> float:
        s = self.config.shoe
        sp = shoe_parameters_for_load(s.normal_load, s.fractal_dimension, s.roughness,
                                      s.modulus, s.poisson, s.modulus, s.poisson, s.hardness,
                                      s.friction)
        law = tangential_stiffness if s.stiffness_form == "secant" else tangent_stiffness
        return law(s.tangential_load, s.normal_load, sp)

    def parameters(self, wheel_stiffness: float = 0.0) -> TractionSwingParameters:
        """Paper symbols; the wheels enter K only with ``wheel_stiffness`` (linearised
        modes), in the time integration they are the nonlinear law."""
        c = self.config
        m, g, op = c.masses, c.geometry, c.operation
        eta = c.damping.loss_time
        k_arm = ranging_arm_stiffness(c.arm.modulus, c.arm.second_moment, g.p)
        cyl = self.cylinder()
        form = "printed" if c.cylinder.variant == "printed" else "two_chamber"
        k_qt = stiffness_at_angle(op.front_lift_angle, cyl, form)
        k_ht = stiffness_at_angle(op.rear_lift_angle, cyl, form)
        k_shoe = self.shoe_stiffness()
        kz4, kz5 = c.couplings.walking_haulage, c.couplings.supporting_haulage
        rods = {r.name: k for r, k in self.rods()}
        return TractionSwingParameters(
            m1=m.drum, m2=m.arm, m3=m.haulage, m4=m.walking, m5=m.supporting, m6=m.body,
            m7=m.haulage, m8=m.supporting, m9=m.walking, m10=m.arm, m11=m.drum,
            I_z3=m.haulage_yaw_inertia, I_z7=m.haulage_yaw_inertia, e=g.e, p=g.p, j=g.j, b=g.b,
            alpha1=op.front_lift_angle, alpha11=op.rear_lift_angle, d_xz=c.wheel.gap,
            k_x2=k_arm, k_x10=k_arm, k_qtx=k_qt, k_htx=k_ht, k_zx4=kz4, k_zx5=kz5, k_zx8=kz5,
            k_zx9=kz4, k_qdx=wheel_stiffness, k_hdx=wheel_stiffness, k_qpx=k_shoe,
            k_hpx=k_shoe, k_cms=rods["cms"], k_cmx=rods["cmx"], k_cks=rods["cks"],
            k_ckx=rods["ckx"], c_qtx=c.cylinder.loss_time * k_qt,
            c_htx=c.cylinder.loss_time * k_ht, c_zx4=eta * kz4,
            c_zx5=eta * kz5, c_zx8=eta * kz5, c_zx9=eta * kz4, c_qdx=eta * wheel_stiffness,
            c_hdx=eta * wheel_stiffness, c_qpx=eta * k_shoe, c_hpx=eta * k_shoe,
            c_cms=eta * rods["cms"], c_cmx=eta * rods["cmx"], c_cks=eta * rods["cks"],
            c_ckx=eta * rods["ckx"], c_x2=eta * k_arm, c_x10=eta * k_arm,
            zx5_lever_sign=-1.0)

    def matrices(self, wheel_stiffness: float = 0.0):
        p = self.parameters(wheel_stiffness)
        return mass_matrix(p), damping_matrix(p), stiffness_matrix(p)

    def load_matrix(self) -> np.ndarray:
        """(13, 4): generalised forces per unit Rx1, Ry1, Rx11, Ry11 (N)."""
        p = self.parameters()
        lam = self.config.operation.pitch
        cols = []
        for unit in np.eye(4):
            cols.append(force_vector(p, *unit, lam, flank=(0.0, 0.0)))
        return np.array(cols).T

    # --- wheel -----------------------------------------------------------------------
    def wheel_arguments(self) -> tuple:
        w = self.config.wheel
        omega = self.config.condition.traction_speed / w.pitch_radius
        w_mesh = omega * w.teeth
        return (0.5 * w.gap, w.hertz_constant, w.damping_alpha, w.impact_velocity,
                w.error_mean, w.error_amplitude, w_mesh)

    def static_wheel_tangent(self, mean_traction: float) -> float:
        """Tangent stiffness of a wheel carrying half the mean traction load (N) on its
        flank: delta = (F/k_h)^(2/3), k = 1.5 k_h sqrt(delta)."""
        w = self.config.wheel
        delta = (abs(mean_traction) / w.hertz_constant) ** (2.0 / 3.0)
        return 1.5 * w.hertz_constant * math.sqrt(delta)

    # --- compute ----------------------------------------------------------------------
    def loads(self, t: np.ndarray) -> np.ndarray:
        """(4, nt): Rx1, Ry1, Rx11, Ry11 (N), corrected loads of the load library, in the
        convention of :func:`.matrices.force_vector` (Rx outwards along the traction axis,
        Ry downwards). The machine hauls in +x; the cutting resistance pushes both drums
        backwards (-x): Rx1 = -R_gx(front), Rx11 = +R_gx(rear); the coal pushes the drums
        down: Ry = -R_gy (R_gy < 0 in the load library's frame)."""
        from ...loads.run import load_histories

        h = load_histories(self.config, t)  # (drum, model, time, component)
        corr = h[:, 1]
        return np.array([-np.abs(corr[0, :, 0]) * np.sign(corr[0, :, 0].mean()),
                         -corr[0, :, 1],
                         np.abs(corr[1, :, 0]) * np.sign(corr[1, :, 0].mean()),
                         -corr[1, :, 1]])

    def gravity_force(self) -> np.ndarray:
        """(13,) generalised weights, N on translations and N m on swings (module
        docstring): the arms and drums on gamma, beta; at a pitch lambda also the weight
        component ``-m g sin(lambda)`` of every mass along the traction axis."""
        lam = self.config.operation.pitch
        g = (-STANDARD_GRAVITY * math.sin(lam), -STANDARD_GRAVITY * math.cos(lam))
        return gravity_force(mass_elements(self.parameters()), DOF_NAMES,
                             lambda m: g[:len(m.velocity)])

    def _rods_packed(self) -> list[tuple[float, float, float, float]]:
        h = 0.5 * self.config.geometry.j
        return [(2 * k, 0.5 * r.pretension_travel, ROD_LEVER_SIGN[r.name], h)
                for r, k in self.rods()]

    def mean_loads(self) -> np.ndarray:
        """(R_x1, R_y1, R_x11, R_y11), N: the mean drum loads over one drum revolution
        (sampled every 1 ms; the random part, when on, with the configured seed)."""
        T = 2 * math.pi / self.config.condition.drum_speed
        return self.loads(np.arange(0.0, T, 1e-3)).mean(axis=1)

    def _static_params(self) -> np.ndarray:
        """Parameters of the nonlinear laws at rest: gear error at its mean e0."""
        from .kernel import pack

        w = self.wheel_arguments()
        static = w[:5] + (0.0,) + w[6:] + MESH_PHASES  # ea = 0
        return pack(np.zeros((13, 1)), np.zeros((1, 2)), 1.0, static, self._rods_packed())

    def equilibrium(self, mean_loads: np.ndarray | None = None) -> Equilibrium:
        """The static equilibrium (absolute state, from the assembly reference) under the
        weights and the mean drum loads ``mean_loads`` = (R_x1, R_y1, R_x11, R_y11), N
        (default :meth:`mean_loads`), at the mean gear error e0."""
        M, _, K = self.matrices()
        L = self.mean_loads() if mean_loads is None else np.asarray(mean_loads, float)
        F = self.load_matrix() @ L + self.gravity_force()
        return static_equilibrium(K, traction_nonlinear, self._static_params(), F, M,
                                 dof_names=DOF_NAMES)

    def tangent_matrices(self, q: np.ndarray | None = None):
        """(M, C, K + df_nl/dq) at the absolute state q (default: the static
        equilibrium): the wheels at the tangent of their contact, slack rod spans out."""
        M, C, K = self.matrices()
        q = self.equilibrium().q if q is None else np.asarray(q, float)
        f, Kt, Ct = np.zeros(13), np.zeros((13, 13)), np.zeros((13, 13))
        traction_nonlinear(0.0, q, np.zeros(13), self._static_params(), f, Kt, Ct)
        return M, C, K + Kt

    def system(self, t: np.ndarray, loads: np.ndarray | None = None,
               about: np.ndarray | None = None) -> SecondOrderSystem:
        """The compiled system on the load grid t: ``F = B L(t) + G - K q_ref`` and the
        nonlinear laws shifted to ``q_ref`` = ``about`` (13,), so that the state is the
        displacement from q_ref (default zeros: the absolute state from the assembly
        reference; the platform passes the static equilibrium)."""
        from .kernel import pack

        M, C, K = self.matrices()
        L = self.loads(t) if loads is None else loads
        q_ref = np.zeros(13) if about is None else np.asarray(about, dtype=float)
        wheel = self.wheel_arguments() + MESH_PHASES
        B = np.column_stack([self.load_matrix(), self.gravity_force() - K @ q_ref])
        L1 = np.vstack([L, np.ones((1, L.shape[1]))])
        p = pack(B, L1, float(t[1] - t[0]), wheel, self._rods_packed(), offset=q_ref)
        return SecondOrderSystem(M=M, C=C, K=K, nonlinear=traction_nonlinear,
                                 force=table_force, params=p, dof_names=DOF_NAMES)

    def solver_settings(self):
        """Newmark (or HHT, ``simulation.solver``) with the default Newton tolerance."""
        solver = Newmark if self.config.simulation.solver == "newmark" else HHT
        return solver(max_abs=10.0)

    def tie_rod_forces(self, q) -> tuple[list[str], np.ndarray]:
        """Total force (N, pre-tension included) in the front and rear span of each rod,
        ``k max(u + u0, 0)`` (000 Eq. (16)-(19); span stiffness 2 k_r, half the pre-tension
        travel per span). Returns names ``rod_span`` and an array (8, nt)."""
        h = 0.5 * self.config.geometry.j
        names, out = [], []
        for r, k in self.rods():
            s = ROD_LEVER_SIGN[r.name]
            u0 = 0.5 * r.pretension_travel
            for span, (a, b, e) in (("front", (3, 6, 2)), ("rear", (6, 7, 10))):
                u = q[:, b] - q[:, a] + s * h * q[:, e]
                names.append(f"{r.name}_{span}")
                out.append(2 * k * np.maximum(u + u0, 0.0))
        return names, np.array(out)

    def wheel_forces(self, t, q, v):
        """(force N, state) of the front and rear wheels on the pin rail."""
        args = self.wheel_arguments()
        out = []
        for i, ph in zip((I_X4, I_X9), MESH_PHASES, strict=True):
            out.append(_wheel_post(np.ascontiguousarray(t), np.ascontiguousarray(q[:, i]),
                                   np.ascontiguousarray(v[:, i]), *args, ph))
        return out

