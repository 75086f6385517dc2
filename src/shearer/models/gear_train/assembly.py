"""Assembly of the three gear models from their configurations: element lists by DOF
name (:mod:`shearer.models.elements`), the meshes' laws, the loads, and the compiled
system (004 Eq. (113)-(114): ``M = M_g + M_c + M_d``, ``K = K_g + K_s + K_t``, C of the
same form, ``M x'' + C x' + K x = F``).

The matrices are not typed: each element contributes its energy (bodies,
:mod:`.bodies`; meshes, :mod:`.spur_mesh`; bearings, :mod:`.bearings`; shafts,
:mod:`.shafts`) and :func:`shearer.models.elements.assemble` sums them (Lagrange's
equations of the energies), so M, C and K are symmetric by construction.

Loads (virtual work, :class:`~shearer.models.elements.ForcePoint`): the input torque on
the driver in its sense of rotation, the load torque against the output's rotation, and
for the train the drum's traction and vertical loads on the drum translations. Where the
train can turn as a rigid body (no torsional support), the output (or input) torque is
the one that balances the mean load on that rigid-body mode (:meth:`GearSystem.balance`),
so that the mean response is a static twist, not a spin-up; the initial state is the
static equilibrium under the mean loads (:meth:`GearSystem.static_state`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg as sl

from ...errors import ConfigError
from ..base import Dof
from ..elements import ForcePoint, SpringDamper, assemble, gap_table, load_matrix
from .bearings import support, torsional_support
from .bodies import BodyParams, body_elements, dofs
from .kernel import mesh_explicit, mesh_force, mesh_nonlinear, pack_meshes, stage_cache
from .phasing import chain_phases, planetary_phases
from .planetary import StageParams, inertias, mesh_vectors, stage_dofs, structure_elements
from .shafts import shaft
from .spur_mesh import MeshLaw, equivalent_mass, external_mesh_vector, mesh_damping
from .transmission_error import harmonic_te
from .tvms_fourier import periodic_coefficients, rectangular_coefficients


@dataclass(frozen=True)
class GearSystem:
    """An assembled gear model: DOFs, elements, meshes, load names, housing bearings
    ``(label, body, k, c)`` and planetary stages ``(prefix, N)``."""

    dofs: tuple[Dof, ...]
    elements: tuple
    meshes: tuple[MeshLaw, ...]
    load_names: tuple[str, ...]
    bearings: tuple[tuple[str, str, float, float], ...] = ()
    stages: tuple[tuple[str, int], ...] = ()
    info: dict = field(default_factory=dict)

    @property
    def names(self) -> list[str]:
        return [d.name for d in self.dofs]

    def matrices(self):
        """(M, C, K) with the mean mesh stiffnesses."""
        return assemble(self.elements, self.names)

    def load_matrix(self) -> np.ndarray:
        return load_matrix(self.elements, self.names, self.load_names)

    def mesh_matrix(self) -> np.ndarray:
        """(n_mesh, n): row m is the mesh's coefficient vector a (delta = a . q)."""
        return gap_table(self.elements, self.names, law="mesh").dense(len(self.dofs))

    def rigid_modes(self) -> np.ndarray:
        """Null space of K (columns): rigid-body motions of the train."""
        _, _, K = self.matrices()
        scale = np.sqrt(np.abs(np.diag(K))) + 1e-300
        Ks = K / np.outer(scale, scale)
        Z = sl.null_space(Ks, rcond=1e-9)
        return Z / scale[:, None]

    def balance(self, L_mean: np.ndarray, j: int) -> float:
        """Value of load ``j`` that makes the mean loads do no work on the rigid-body
        modes (keeps the others)."""
        Z = self.rigid_modes()
        if Z.shape[1] == 0:
            return float(L_mean[j])
        B = self.load_matrix()
        L = np.array(L_mean, dtype=float)
        L[j] = 0.0
        w_other = Z.T @ (B @ L)
        w_j = Z.T @ B[:, j]
        if np.max(np.abs(w_j)) == 0:
            raise ConfigError(f"load {self.load_names[j]!r} cannot balance the rigid-body "
                              "motion", key="model")
        return float(-np.dot(w_j, w_other) / np.dot(w_j, w_j))

    def static_state(self, L_mean: np.ndarray) -> np.ndarray:
        """Static deflection under the mean loads and the mean transmission errors
        (least squares: no rigid-body part)."""
        _, _, K = self.matrices()
        F = self.load_matrix() @ np.asarray(L_mean, dtype=float)
        A = self.mesh_matrix()
        for i, m in enumerate(self.meshes):
            F = F + m.k_mean * m.te_mean * A[i]
        q, *_ = np.linalg.lstsq(K, F, rcond=None)
        return q

    def system(self, L: np.ndarray, dt: float, q0: np.ndarray | None = None,
               tangents: bool = True):
        """The compiled :class:`~shearer.solvers.SecondOrderSystem` with the loads ``L``
        (n_load x nt) sampled every ``dt`` s; ``q0`` the static state about which the
        mesh variation is split (:mod:`.kernel`; default 0); ``tangents`` False for an
        explicit integrator (:func:`.kernel.pack_meshes`).

        The explicit system (``tangents`` False) keeps the meshes out of K and C (the
        matrices of :meth:`structure_matrices`) and evaluates the whole mesh law in
        :func:`.kernel.mesh_explicit`, with the generic load table as its force: the
        same equations (to 1e-13 of each DOF's range), 6 coefficients per mesh instead
        of its 36 entries in K and C, and the harmonics once per stage instead of in the
        force and the nonlinear function (benchmarks/gear_train.py)."""
        from ...solvers import SecondOrderSystem
        from ...solvers.forcing import table_block, table_force
        from ...solvers.params import pack_params

        table = gap_table(self.elements, self.names, law="mesh")
        d0 = None if q0 is None else table.dense(len(self.dofs)) @ q0
        nl, csr = pack_meshes(self.meshes, table, d0, tangents)
        p = pack_params(force=table_block(self.load_matrix(), L, dt), nonlinear=nl,
                        model0=csr,
                        model1=None if tangents else stage_cache(len(self.meshes)))
        if not tangents:
            M, C, K = self.structure_matrices()
            return SecondOrderSystem(M=M, C=C, K=K, nonlinear=mesh_explicit,
                                     force=table_force, params=p, dof_names=self.names)
        M, C, K = self.matrices()
        return SecondOrderSystem(M=M, C=C, K=K, nonlinear=mesh_nonlinear, force=mesh_force,
                                 params=p, dof_names=self.names)

    def structure_matrices(self):
        """(M, C, K) without the meshes' mean springs and dampers: bodies, bearings,
        shafts (assembled from the element list less the meshes' SpringDampers)."""
        names = {m.name for m in self.meshes}
        rest = [el for el in self.elements
                if not (isinstance(el, SpringDamper) and el.name in names)]
        return assemble(rest, self.names)

    def highest_frequency(self) -> float:
        """Highest harmonic frequency of the meshes' series (Hz)."""
        return max([m.frequency * max(m.harmonics, 1) for m in self.meshes] or [0.0])


# --------------------------------------------------------------------- mesh series
def series(method: str, harmonics: int, contact_ratio: float | None, key: str,
           pair=None) -> tuple[float | None, tuple, tuple, float | None]:
    """(mean from geometry or None, a_l, b_l, contact ratio) of one mesh."""
    if method == "constant" or harmonics == 0:
        return None, (), (), contact_ratio
    if method == "fourier":
        if contact_ratio is None:
            raise ConfigError("the fourier mesh stiffness needs the contact ratio",
                              key=key)
        a, b = rectangular_coefficients(contact_ratio, harmonics)
        return None, tuple(a), tuple(b), contact_ratio
    if pair is None:
        raise ConfigError("the energy mesh stiffness needs the tooth geometry ([...tooth]) "
                          "and the teeth of both gears", key=key)
    from .tvms_energy import mesh_stiffness_period

    k, eps = mesh_stiffness_period(*pair, samples=max(64, 8 * harmonics))
    mean, a, b = periodic_coefficients(k, harmonics)
    return mean, tuple(a), tuple(b), eps


def internal_series(planet, ring, harmonics: int):
    """(mean, a_l, b_l, contact ratio) of a ring-planet mesh by the potential-energy
    method for internal teeth (:mod:`.tvms_internal`)."""
    from .tvms_internal import internal_mesh_stiffness_period

    k, eps = internal_mesh_stiffness_period(planet, ring, samples=max(64, 8 * harmonics))
    mean, a, b = periodic_coefficients(k, harmonics)
    return mean, tuple(a), tuple(b), eps


def _tooth(geom, teeth: int, alpha: float):
    from .tvms_energy import Tooth

    return Tooth(teeth, geom.module, alpha, geom.face_width, geom.addendum, geom.dedendum,
                 geom.modulus, geom.poisson, geom.hub_ratio)


def _te(mean, amplitudes):
    k, p = harmonic_te(amplitudes)
    return float(mean or 0.0), tuple(k), tuple(p)


def _mesh(name, u, k_mean, zeta, inert, frequency, phase, ser, te, stage, kind):
    mean, a, b, c = ser
    k = mean if mean is not None else k_mean
    te0, tk, tp = te
    return MeshLaw(name, u, k, mesh_damping(k, equivalent_mass(u, inert), zeta), frequency,
                   phase, a, b, te0, tk, tp, stage, kind,
                   {"contact_ratio": float(c) if c is not None else float("nan")})


def _contact(meshes, mm, run: bool) -> tuple:
    """The meshes with the contact law of ``[mesh]`` (:mod:`.contact`) in a run."""
    if not (run and mm is not None and mm.contact_loss):
        return tuple(meshes)
    return tuple(replace(m, contact_loss=True, backlash=mm.backlash) for m in meshes)


def _sense(text: str) -> int:
    return 1 if text == "ccw" else -1


# --------------------------------------------------------------------- spur pair
def spur_pair(cfg, run: bool = False) -> GearSystem:
    """The pair of model ``spur-pair`` (pinion drives gear)."""
    pr = cfg.pair
    planar = pr.planar
    pin, gear = BodyParams.of(cfg.pinion), BodyParams.of(cfg.gear)
    op = cfg.operation
    s = _sense(op.sense) if op is not None else 1
    eta = cfg.damping.loss_time if cfg.damping is not None else 0.0
    els = []
    for b, p in (("pinion", pin), ("gear", gear)):
        els += body_elements(b, p, planar)
        if planar:
            els += support(b, p.bearing_stiffness, eta * p.bearing_stiffness)
        els += torsional_support(b, p.torsional_stiffness, eta * p.torsional_stiffness)
    u = external_mesh_vector("pinion", "gear", pr.centre_angle, s, pr.pressure_angle,
                             pin.base_radius, gear.base_radius, planar)
    meshes = []
    freq = 0.0
    if run:
        if pin.teeth is None or pin.teeth == 0:
            raise ConfigError("a run needs the pinion's teeth (mesh frequency)",
                              key="pinion.teeth")
        freq = op.speed / (2 * math.pi) * pin.teeth
    mm = cfg.mesh
    method = mm.tvms if (run and mm is not None) else "constant"
    H = mm.harmonics if mm is not None else 0
    pair = None
    if method == "energy" and pr.tooth is not None and pin.teeth and gear.teeth:
        pair = (_tooth(pr.tooth, pin.teeth, pr.pressure_angle),
                _tooth(pr.tooth, gear.teeth, pr.pressure_angle))
    ser = series(method, H, pr.contact_ratio, "pair.contact_ratio", pair)
    te = _te(pr.te_mean, pr.te_amplitudes) if run else (0.0, (), ())
    zeta = mm.damping_ratio if mm is not None else 0.0
    inert = {"pinion_th": pin.inertia, "gear_th": gear.inertia}
    meshes.append(_mesh("mesh", u, pr.mesh_stiffness, zeta, inert, freq, 0.0, ser, te,
                        "pair", "spur"))
    for m in meshes:
        els += m.elements()
    els += [ForcePoint("input torque", "T_in", {"pinion_th": float(s)}),
            ForcePoint("output torque", "T_out", {"gear_th": float(s)})]
    dof = dofs("pinion", "pinion", planar) + dofs("gear", "gear", planar)
    brg = (("pinion", "pinion", pin.bearing_stiffness, eta * pin.bearing_stiffness),
           ("gear", "gear", gear.bearing_stiffness, eta * gear.bearing_stiffness)
           ) if planar else ()
    return GearSystem(dof, tuple(els), _contact(meshes, mm, run), ("T_in", "T_out"), brg,
                      info={"sense": s, "mesh_frequency": freq})


# --------------------------------------------------------------------- planetary stage
def stage_params(core, sense: int) -> StageParams:
    return StageParams(core.n_planets, BodyParams.of(core.sun), BodyParams.of(core.ring),
                       BodyParams.of(core.carrier), BodyParams.of(core.planet),
                       core.mesh_stiffness_sun, core.mesh_stiffness_ring,
                       core.pressure_angle_sun, core.pressure_angle_ring, sense)


def stage_meshes(prefix: str, core, sp: StageParams, mm, smesh, sun_hz: float | None,
                 key: str) -> list[MeshLaw]:
    """The 2N meshes of a stage (sun-planet n, then ring-planet n) with their stiffness
    and error series and phases (:func:`.phasing.planetary_phases`)."""
    run = sun_hz is not None and mm is not None
    method = mm.tvms if run else "constant"
    H = mm.harmonics if mm is not None else 0
    zeta = mm.damping_ratio if mm is not None else 0.0
    inert = inertias(prefix, sp)
    freq = 0.0
    gs = gr = np.zeros(sp.n_planets)
    c_s = smesh.contact_ratio_sun if smesh is not None else None
    c_r = smesh.contact_ratio_ring if smesh is not None else None
    pair = None
    if method == "energy":
        tooth = smesh.tooth if smesh is not None else None
        if tooth is None:
            raise ConfigError("the energy mesh stiffness needs the stage's tooth geometry",
                              key=f"{key}stage_mesh.tooth")
        from .tvms_energy import internal_contact_ratio

        pair = (_tooth(tooth, sp.sun.teeth, sp.alpha_sun),
                _tooth(tooth, sp.planet.teeth, sp.alpha_sun))
        c_r = internal_contact_ratio(_tooth(tooth, sp.planet.teeth, sp.alpha_ring),
                                     sp.ring.teeth)
    ser_s = series(method, H, c_s, f"{key}stage_mesh.contact_ratio_sun", pair)
    if method == "energy" and H > 0:  # the ring meshes from their geometry too
        ser_r = internal_series(_tooth(tooth, sp.planet.teeth, sp.alpha_ring),
                                _tooth(tooth, sp.ring.teeth, sp.alpha_ring), H)
    else:
        ser_r = series(method, H, c_r, f"{key}stage_mesh.contact_ratio_ring")
    te_s = te_r = (0.0, (), ())
    if run:
        for b in ("sun", "planet", "ring"):
            if not getattr(sp, b).teeth:
                raise ConfigError("a run needs the teeth of sun, planet and ring",
                                  key=f"{key}{b}.teeth")
        carrier = sun_hz * sp.sun.teeth / (sp.sun.teeth + sp.ring.teeth)
        freq = sp.ring.teeth * carrier  # 004 Eq. (116)
        cs = ser_s[3] if ser_s[3] is not None else 1.0
        cr = ser_r[3] if ser_r[3] is not None else 1.0
        gs, gr = planetary_phases(sp.n_planets, sp.sun.teeth, sp.ring.teeth,
                                  sp.planet.teeth, sp.sense, cs, cr)
        if smesh is not None:
            te_s = _te(smesh.te_mean_sun, smesh.te_amplitudes_sun)
            te_r = _te(smesh.te_mean_ring, smesh.te_amplitudes_ring)
    out = []
    vecs = mesh_vectors(prefix, sp)
    N = sp.n_planets
    for i, (name, kind, u) in enumerate(vecs):
        if kind == "sun-planet":
            out.append(_mesh(name, u, sp.k_sun, zeta, inert, freq, float(gs[i]), ser_s, te_s,
                             prefix.rstrip("_") or "stage", kind))
        else:
            out.append(_mesh(name, u, sp.k_ring, zeta, inert, freq, float(gr[i - N]), ser_r,
                             te_r, prefix.rstrip("_") or "stage", kind))
    return out


def planetary_stage(cfg, run: bool = False) -> GearSystem:
    """The stage of model ``planetary-stage`` (sun input, carrier output, ring braked)."""
    op = cfg.operation
    s = _sense(op.sense) if op is not None else 1
    sp = stage_params(cfg, s)
    eta = cfg.damping.loss_time if cfg.damping is not None else 0.0
    els = structure_elements("", sp, eta)
    meshes = stage_meshes("", cfg, sp, cfg.mesh, cfg.stage_mesh,
                          op.sun_speed / (2 * math.pi) if (run and op) else None, "")
    for m in meshes:
        els += m.elements()
    els += [ForcePoint("input torque", "T_sun", {"sun_th": float(s)}),
            ForcePoint("output torque", "T_carrier", {"carrier_th": float(-s)})]
    brg = tuple((b, b, getattr(sp, b).bearing_stiffness,
                 eta * getattr(sp, b).bearing_stiffness) for b in ("sun", "ring", "carrier"))
    return GearSystem(stage_dofs("", cfg.n_planets), tuple(els), _contact(meshes, cfg.mesh, run),
                      ("T_sun", "T_carrier"), brg, (("", cfg.n_planets),),
                      info={"sense": s, "mesh_frequency": meshes[0].frequency})


# --------------------------------------------------------------------- the gear train
#: senses of rotation (counter-clockwise +1) of the train's bodies with the motor
#: counter-clockwise: each external spur mesh reverses, a shaft keeps the sense, a
#: planetary stage with a fixed ring turns its carrier with its sun
TRAIN_SENSE = {"motor": 1, "g1": 1, "g2": -1, "g3": 1, "g4": 1, "g5": -1, "g6": 1, "g7": -1,
               "pl1": -1, "pl2": -1, "drum": -1}


def gear_train(cfg, run: bool = False) -> GearSystem:
    """The MG500/1180WD cutting-unit train of 004 Fig. 9 (004 Eq. (55)-(105))."""
    from .kinematics import shaft_speeds

    eta = cfg.damping.loss_time
    mm = cfg.mesh
    teeth = {k: getattr(cfg.gears, k).teeth for k in ("g1", "g2", "g3", "g4", "g5", "g6",
                                                       "g7")}
    for s in ("pl1", "pl2"):
        st = getattr(cfg, s)
        teeth.update({f"{s}_sun": st.sun.teeth, f"{s}_planet": st.planet.teeth,
                      f"{s}_ring": st.ring.teeth, f"{s}_n": st.n_planets})
    motor_rpm = cfg.motor.speed * 60 / (2 * math.pi)
    f = shaft_speeds(teeth, motor_rpm)
    els, dof, meshes, brg = [], [], [], []
    mot = cfg.motor
    mp = BodyParams(mot.mass, mot.inertia, 1.0, mot.bearing_stiffness, 0.0)
    els += body_elements("motor", mp)
    els += support("motor", mp.bearing_stiffness, eta * mp.bearing_stiffness)
    dof += dofs("motor", "motor rotor")
    if mp.bearing_stiffness > 0:
        brg.append(("motor", "motor", mp.bearing_stiffness, eta * mp.bearing_stiffness))
    # electrical damping of the induction motor at its operating point: dT/domega
    w_sync = mot.speed / (1.0 - mot.rated_slip)
    c_e = (mot.rated_power / mot.speed) / (mot.rated_slip * w_sync)
    from ..elements import GROUND, Damper, relative

    els.append(Damper("motor.slip", c_e, relative("motor_th", GROUND),
                      "induction motor torque-speed slope at the operating point"))
    gears = {k: BodyParams.of(getattr(cfg.gears, k)) for k in teeth if k.startswith("g")}
    for k, p in gears.items():
        els += body_elements(k, p)
        els += support(k, p.bearing_stiffness, eta * p.bearing_stiffness)
        dof += dofs(k, f"gear {k[1:]}")
        brg.append((k, k, p.bearing_stiffness, eta * p.bearing_stiffness))
    inert = {f"{k}_th": p.inertia for k, p in gears.items()}
    # spur stages: chains 1-2-3 and 4-5-6-7 along x (004 Eq. (58)-(78))
    for stage, chain, sec in (("spur1", ("g1", "g2", "g3"), cfg.spur1),
                              ("spur2", ("g4", "g5", "g6", "g7"), cfg.spur2)):
        freq = f[chain[0]] * teeth[chain[0]] if run else 0.0
        senses = [TRAIN_SENSE[g] for g in chain]
        cr = sec.contact_ratio
        method = mm.tvms if run else "constant"
        phases = chain_phases([teeth[g] for g in chain], senses,
                              [cr or 1.0] * (len(chain) - 1)) if run else \
            np.zeros(len(chain) - 1)
        for i in range(len(chain) - 1):
            a, b = chain[i], chain[i + 1]
            u = external_mesh_vector(a, b, 0.0, TRAIN_SENSE[a], sec.pressure_angle,
                                     gears[a].base_radius, gears[b].base_radius)
            pair = None
            if method == "energy" and sec.tooth is not None:
                pair = (_tooth(sec.tooth, teeth[a], sec.pressure_angle),
                        _tooth(sec.tooth, teeth[b], sec.pressure_angle))
            ser = series(method, mm.harmonics, cr, f"{stage}.contact_ratio", pair)
            te = _te(sec.te_mean, sec.te_amplitudes) if run else (0.0, (), ())
            meshes.append(_mesh(f"{a}{b[1:]}", u, sec.mesh_stiffness, mm.damping_ratio,
                                inert, freq, float(phases[i]), ser, te, stage, "spur"))
    # shafts and planetary stages
    els += shaft("motor", "g1", cfg.shafts.motor_g1, eta * cfg.shafts.motor_g1,
                 cfg.shafts.lateral, eta * cfg.shafts.lateral)
    els += shaft("g3", "g4", cfg.shafts.g3_g4, eta * cfg.shafts.g3_g4, cfg.shafts.lateral,
                 eta * cfg.shafts.lateral)
    stages = []
    for s, inp in (("pl1", "g7"), ("pl2", "pl1_carrier")):
        st = getattr(cfg, s)
        sp = stage_params(st, TRAIN_SENSE[s])
        pre = f"{s}_"
        els += structure_elements(pre, sp, eta)
        dof += stage_dofs(pre, st.n_planets, f"stage {s[-1]}")
        ms = stage_meshes(pre, st, sp, mm, st.stage_mesh, f[f"{s}_sun"] if run else None,
                          f"{s}.")
        for i, m in enumerate(ms):
            ms[i] = MeshLaw(m.name, m.u, m.k_mean, m.damping, m.frequency, m.phase, m.a, m.b,
                            m.te_mean, m.te_cos, m.te_sin, s, m.kind, m.extra)
        meshes += ms
        k_in = cfg.shafts.g7_sun1 if s == "pl1" else cfg.shafts.carrier1_sun2
        els += shaft(inp, f"{pre}sun", k_in, eta * k_in, cfg.shafts.lateral,
                     eta * cfg.shafts.lateral)
        for b in ("sun", "ring", "carrier"):
            kb = getattr(sp, b).bearing_stiffness
            if kb > 0:
                brg.append((f"{s}_{b}", f"{pre}{b}", kb, eta * kb))
        stages.append((pre, st.n_planets))
    dr = cfg.cutting_drum
    els += body_elements("drum", BodyParams(dr.mass, dr.inertia, 1.0))
    dof += dofs("drum", "cutting drum")
    els += shaft("pl2_carrier", "drum", cfg.shafts.carrier2_drum,
                 eta * cfg.shafts.carrier2_drum, cfg.shafts.lateral, eta * cfg.shafts.lateral)
    # order the DOFs as the bodies were listed: motor, g1..g7, pl1, pl2, drum
    order = ["motor"] + list(gears) + ["pl1", "pl2", "drum"]
    key = {b: i for i, b in enumerate(order)}
    dof = sorted(dof, key=lambda d: key[d.name.split("_")[0]])
    for m in meshes:
        els += m.elements()
    els += [ForcePoint("motor torque", "T_motor", {"motor_th": float(TRAIN_SENSE["motor"])}),
            ForcePoint("drum torque", "T_drum", {"drum_th": float(-TRAIN_SENSE["drum"])}),
            ForcePoint("drum traction load", "F_x", {"drum_x": 1.0}),
            ForcePoint("drum vertical load", "F_y", {"drum_y": 1.0})]
    return GearSystem(tuple(dof), tuple(els), _contact(meshes, mm, run),
                      ("T_motor", "T_drum", "F_x", "F_y"), tuple(brg),
                      tuple(stages), info={"shaft_hz": f, "motor_damping": c_e,
                                           "teeth": teeth})
