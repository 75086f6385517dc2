"""Modal transient response with a static correction at the loaded points (004 Section 4.2).

004 applies the hinge-hole forces of the complete machine (004 Eq. (1)-(14), Fig. 8) and
the bearing forces of the gear train (004 Eq. (114), Fig. 10) to the condensed nodes of the
FE housing and runs a transient analysis. Here the forces ``f(t)`` (N; moments N m) act on
the masters of named coupled holes, ``F(t) = B f(t)`` (:meth:`Reduced.load_matrix`), and

    u(t) = Phi q(t) + R f(t),   q_i'' + 2 zeta_i w_i q_i' + w_i^2 q_i = phi_i^T B f(t),

with ``R = K^-1 B - Phi_e W_e^-2 Phi_e^T B`` the static correction (mode-acceleration
method: the quasi-static response of the truncated modes; needs a constrained housing).
Each modal equation is integrated by Newmark's average acceleration (gamma = 1/2,
beta = 1/4), vectorised over the modes, so with every mode kept and Rayleigh damping
``zeta_i = a / (2 w_i) + b w_i / 2`` the result equals a direct Newmark solve of
``M u'' + (a M + b K) u' + K u = B f`` (``tests/fe`` checks it). Accelerations are the
modal part ``Phi q''`` (the correction's ``R f''`` is left out: quasi-static).

Stress and deformation maxima (004 Fig. 12-13) are searched at the ``n_instants`` steps of
largest strain energy ``(sum w_i^2 q_i^2 + f^T B^T R f) / 2`` (exact: ``Phi^T K R = 0``).

Hot spots (``hot_spots``, :mod:`shearer.fe.hot_spots`): the points of highest von Mises
stress in the envelope over those instants (spread apart) and user points or groups get
their whole stress history, ``S_q q(t) + S_f f(t)`` with the stress per mode and per load
at the spots precomputed once, and the signed histories a fatigue count needs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..errors import ConfigError
from .couplings import Reduced
from .elasticity import StressEvaluator
from .hot_spots import (
    HotSpotHistory,
    HotSpotSpec,
    hot_spot_history,
    modal_stress,
    select_hot_spots,
    stress_operator,
)
from .modes import Modes, factorise

DIRECTIONS = ("x", "y", "z")


@dataclass(frozen=True)
class Loads:
    """Force histories at coupled holes: ``t`` (nt,) s, ``forces[group]`` (nt, 3) N or
    (nt, 6) with moments N m (x, y, z, then about x, y, z)."""

    t: NDArray[np.float64]
    forces: dict[str, NDArray[np.float64]]

    def __post_init__(self):
        t = np.asarray(self.t, dtype=float)
        if t.ndim != 1 or t.size < 2 or not np.all(np.diff(t) > 0):
            raise ConfigError("time must be an increasing 1-D array of at least 2 samples",
                              key="loads.t")
        dt = np.diff(t)
        if np.ptp(dt) > 1e-6 * dt.mean():
            raise ConfigError("time must be uniformly sampled (resample the histories "
                              "first)", key="loads.t")
        for g, f in self.forces.items():
            f = np.asarray(f, dtype=float)
            if f.shape not in ((t.size, 3), (t.size, 6)):
                raise ConfigError(f"forces must be (nt, 3) or (nt, 6) with nt = {t.size} "
                                  f"(got {f.shape})", key=f"loads.{g}")
            if not np.all(np.isfinite(f)):
                raise ConfigError("forces must be finite", key=f"loads.{g}")

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    def matrix(self, red: Reduced) -> tuple[sp.csr_matrix, NDArray[np.float64]]:
        """``(B, f)``: load matrix over the reduced DOFs and the (nt, nload) histories."""
        groups = list(self.forces)
        moments = any(np.asarray(f).shape[1] == 6 for f in self.forces.values())
        cols = [np.asarray(f, dtype=float) for f in self.forces.values()]
        if moments:
            cols = [c if c.shape[1] == 6 else np.hstack([c, np.zeros_like(c)]) for c in cols]
        per = 6 if moments else 3
        for g, c in zip(groups, cols, strict=True):
            idx = red.masters.get(g)
            if idx is None:
                continue  # load_matrix names the group
            for j in range(per):
                if idx[j] < 0 and np.any(c[:, j] != 0):
                    name = ("fx", "fy", "fz", "mx", "my", "mz")[j]
                    raise ConfigError(f"{name} acts on a constrained direction of {g!r} and "
                                      f"would do nothing: free that direction (fix) or drop "
                                      f"the force", key=f"loads.{g}")
        return red.load_matrix(groups, moments=moments), np.hstack(cols)


def newmark_modal(omega: NDArray, zeta: NDArray, p: NDArray, dt: float):
    """Newmark average acceleration of ``q'' + 2 zeta w q' + w^2 q = p`` from rest, for all
    modes at once; ``p`` (nt, n). Returns q, q', q'' (nt, n)."""
    nt, n = p.shape
    k, c = omega ** 2, 2 * zeta * omega
    keff = k + 2 * c / dt + 4 / dt ** 2
    q, v, a = (np.zeros((nt, n)) for _ in range(3))
    a[0] = p[0]
    for i in range(nt - 1):
        rhs = (p[i + 1] + (4 / dt ** 2) * q[i] + (4 / dt) * v[i] + a[i]
               + c * ((2 / dt) * q[i] + v[i]))
        q[i + 1] = rhs / keff
        v[i + 1] = (2 / dt) * (q[i + 1] - q[i]) - v[i]
        a[i + 1] = (4 / dt ** 2) * (q[i + 1] - q[i]) - (4 / dt) * v[i] - a[i]
    return q, v, a


@dataclass(frozen=True, eq=False)
class TransientResult:
    """Sensor histories and the stress and deformation maxima of a modal transient."""

    data: object  # xarray.Dataset: displacement, acceleration (time, sensor, direction)
    max_von_mises: float
    max_von_mises_at: NDArray[np.float64]
    max_von_mises_time: float
    max_deformation: float
    max_deformation_at: NDArray[np.float64]
    max_deformation_time: float
    peak_displacement: NDArray[np.float64] | None = None  # full DOF vector, m
    peak_von_mises: NDArray[np.float64] | None = None  # per tetrahedron (max over points), Pa
    hot_spots: HotSpotHistory | None = None  # stress histories at the hot spots
    envelope: NDArray[np.float64] | None = None  # von Mises max over the instants (ne, nq)

    def psd(self, sensor: str, direction: str = "z", nperseg: int | None = None):
        """Welch PSD of a sensor's acceleration, (m/s^2)^2/Hz (:func:`psd_welch`)."""
        from ..analysis.signal import psd_welch

        a = self.data["acceleration"].sel(sensor=sensor, direction=direction).values
        dt = float(self.data["time"][1] - self.data["time"][0])
        return psd_welch(a, dt, nperseg=nperseg)

    def summary(self) -> dict:
        acc = self.data["acceleration"]
        peaks = {f"{s}_{d}": float(np.abs(acc.sel(sensor=s, direction=d)).max())
                 for s in acc["sensor"].values for d in DIRECTIONS}
        return {"max_von_mises_pa": self.max_von_mises,
                "max_von_mises_at_m": self.max_von_mises_at.tolist(),
                "max_von_mises_time_s": self.max_von_mises_time,
                "max_deformation_m": self.max_deformation,
                "max_deformation_at_m": self.max_deformation_at.tolist(),
                "max_deformation_time_s": self.max_deformation_time,
                "peak_acceleration_m_s2": peaks}


def static_correction(red: Reduced, modes: Modes, B: sp.spmatrix,
                      factoriser: str = "auto") -> NDArray[np.float64]:
    """``R = K^-1 B - Phi_e W_e^-2 Phi_e^T B`` over the reduced DOFs (n_dofs, nload)."""
    if modes.rigid.any():
        raise ConfigError("the static correction needs a constrained housing (this one has "
                          "rigid-body modes): fix the hinge holes or go without it "
                          "(static=False, --no-static)", key="static_correction")
    solve, _ = factorise(red.K.tocsc(), factoriser)
    Bd = B.toarray()
    KinvB = np.column_stack([solve(Bd[:, j]) for j in range(Bd.shape[1])])
    e = modes.elastic
    phi = modes.shapes[:, e]
    return KinvB - phi @ ((phi.T @ Bd) / modes.omega2[e][:, None])


def modal_transient(red: Reduced, modes: Modes, loads: Loads,
                    sensors: dict[str, int] | None = None,
                    damping_ratio: float | NDArray = 0.02,
                    rayleigh: tuple[float, float] | None = None,
                    static: bool = True, n_instants: int = 40,
                    factoriser: str = "auto",
                    hot_spots: HotSpotSpec | None = None) -> TransientResult:
    """Modal transient of the reduced housing under force histories at coupled holes.

    ``sensors``: name -> mesh vertex; ``damping_ratio`` per mode (assumed 2 % by default:
    004 gives no housing damping) or ``rayleigh = (a, b)`` for ``C = a M + b K``;
    ``hot_spots``: the stress histories to follow (:class:`~shearer.fe.hot_spots.
    HotSpotSpec`; None: none).
    """
    import xarray as xr

    B, f = loads.matrix(red)
    omega = np.sqrt(np.maximum(modes.omega2, 0.0))
    if rayleigh is not None:
        a, b = rayleigh
        zeta = np.where(omega > 0, a / (2 * np.where(omega > 0, omega, 1)) + b * omega / 2,
                        0.0)
    else:
        zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), omega.shape)
    phi = modes.shapes
    p = f @ (B.T @ phi)  # (nt, n): modal forces
    q, _, qdd = newmark_modal(omega, zeta, p, loads.dt)
    R = static_correction(red, modes, B, factoriser) if static else None
    sensors = sensors or {}
    names = list(sensors)
    fe = red.fe
    rows = np.array([[fe.node_dofs()[d, sensors[s]] for d in range(3)] for s in names],
                    dtype=np.int64).reshape(-1)
    Ts = red.T[rows] if rows.size else sp.csr_matrix((0, red.n_dofs))
    phis = Ts @ phi
    disp = q @ phis.T
    if R is not None:
        disp = disp + f @ (Ts @ R).T
    acc = qdd @ phis.T
    nt = loads.t.size
    shape = (nt, len(names), 3)
    ds = xr.Dataset(
        {"displacement": (("time", "sensor", "direction"), disp.reshape(shape),
                          {"units": "m", "long_name": "displacement at the sensor"}),
         "acceleration": (("time", "sensor", "direction"), acc.reshape(shape),
                          {"units": "m/s^2", "long_name": "acceleration at the sensor "
                                                          "(modal part)"})},
        coords={"time": ("time", loads.t, {"units": "s"}), "sensor": names,
                "direction": list(DIRECTIONS)},
        attrs={"modes": int(omega.size), "static_correction": int(static),
               "factoriser": modes.factoriser, "loaded_groups": ",".join(loads.forces)})
    # instants of largest strain energy
    energy = 0.5 * (q ** 2 @ modes.omega2.clip(min=0))
    if R is not None:
        BtR = (B.T @ R)
        energy += 0.5 * np.einsum("ti,ij,tj->t", f, BtR, f)
    picks = np.sort(np.argsort(energy)[-max(1, min(n_instants, nt)):])
    stress = StressEvaluator(fe)
    best = (-1.0, None, 0.0)
    bestu = (-1.0, None, 0.0)
    peak_u = peak_vm = None
    envelope = np.zeros(stress.shape)
    nd = fe.node_dofs()
    for i in picks:
        ur = phi @ q[i] + (R @ f[i] if R is not None else 0.0)
        u = red.expand(ur)
        field = stress(u)
        vm, where = field.maximum()
        np.maximum(envelope, field.von_mises, out=envelope)
        if vm > best[0]:
            best = (vm, where, float(loads.t[i]))
            peak_u, peak_vm = u, field.von_mises.max(axis=1)
        mag = np.linalg.norm(u[nd], axis=0)
        j = int(np.argmax(mag))
        if mag[j] > bestu[0]:
            bestu = (float(mag[j]), fe.mesh.points[j], float(loads.t[i]))
    history = None
    if hot_spots is not None:
        spots = select_hot_spots(fe.mesh, envelope, stress.points, hot_spots)
        Sq, Sf = modal_stress(stress_operator(stress, spots), red, phi, R)
        history = hot_spot_history(spots, Sq, q, Sf, f if R is not None else None, loads.t)
    return TransientResult(ds, best[0], np.asarray(best[1]), best[2],
                           bestu[0], np.asarray(bestu[1]), bestu[2], peak_u, peak_vm,
                           history, envelope)
