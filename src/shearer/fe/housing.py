"""The built-in housing end to end: geometry -> mesh -> K, M -> couplings -> modes ->
transient, as the command line and the benchmark use it.

Service boundary condition ("bolted at the hinge holes", issue 16): both articulated
holes are pins, their masters fixed in x, y, z and in the rotations about x and z; the
rotation about the pin axis (y) stays free. ``free=True`` gives the free-free housing
(six rigid-body modes at 0 Hz). Every hole is a rigid coupling (004 Section 4.1).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .config import LoadedHousing, load_housing
from .couplings import Coupling, Reduced, reduce
from .elasticity import FeModel, assemble
from .geometry import Housing, build_housing, nearest_node
from .modes import Modes, solve_modes

PIN = ("x", "y", "z", "rx", "rz")
"""Directions fixed at a hinge pin (the rotation about its axis y stays free)."""
DEFAULT_BEARING_FORCE = {"bore_planetary": (702.5e3, 178.0), "bore_g1": (50e3, 686.0),
                         "bore_g3": (50e3, 463.0)}
"""Demonstration bearing loads (amplitude N, frequency Hz) for ``shearer fe transient``
without a force file: the planetary bore at the 702.5 kN peak of 004 Section 3.3 (Fig. 10,
second planetary stage, given) at f_m1 (004 Table 5); the spur bores at an assumed 50 kN
at f_z1 and f_z2 (004 Table 5). Real histories come from the gear-train and
complete-machine models (docs/fe.md)."""


@dataclass(eq=False)
class HousingRun:
    """One prepared housing: geometry, assembled FE model, reduced system, timings."""

    loaded: LoadedHousing
    housing: Housing
    fe: FeModel
    red: Reduced
    timings: dict[str, float] = field(default_factory=dict)

    def sensor_nodes(self) -> dict[str, int]:
        return {n: nearest_node(self.fe.mesh, p) for n, p in self.housing.sensors.items()}

    def modes(self, n: int = 30, factoriser: str = "auto") -> Modes:
        t = time.perf_counter()
        m = solve_modes(self.red.K, self.red.M, n=n, factoriser=factoriser)
        self.timings["modes_s"] = time.perf_counter() - t
        return m


def prepare(path=None, size: float | None = None, order: int | None = None,
            free: bool = False, fix=None, workdir=None,
            bearings: str = "rigid", grading: str = "curvature") -> HousingRun:
    """Build, mesh, assemble and reduce the housing of ``path`` (default built-in).
    ``bearings``: coupling of the bearing bores, ``rigid`` (004 Section 4.1) or
    ``distributing``; the hinge eyes are always rigid (they are pinned); ``grading``:
    how the mesh resolves the holes (:func:`~shearer.fe.geometry.build_housing`)."""
    loaded = load_housing(path)
    s = loaded.settings
    t0 = time.perf_counter()
    housing = build_housing(s, size=size, workdir=workdir, grading=grading)
    t1 = time.perf_counter()
    fe = assemble(housing.mesh, s.material, order or s.mesh.order)
    t2 = time.perf_counter()
    couplings = [Coupling(h.name, h.centre, bearings if h.kind == "bearing" else "rigid")
                 for h in housing.holes.values()]
    if fix is None:
        fix = [] if free else [(h.name, PIN) for h in housing.holes.values()
                               if h.kind == "hinge"]
    red = reduce(fe, couplings, fix)
    t3 = time.perf_counter()
    return HousingRun(loaded, housing, fe, red, {"mesh_s": t1 - t0, "assembly_s": t2 - t1,
                                                 "reduction_s": t3 - t2})


def demo_loads(duration: float = 0.2, dt: float = 1e-4, groups=None):
    """Harmonic radial bearing forces of :data:`DEFAULT_BEARING_FORCE` in the arm's plane
    (x and z, z a quarter period ahead; y is the bore axis), ramped in over 10 ms."""
    from .transient import Loads

    t = np.arange(0.0, duration + dt / 2, dt)
    ramp = np.clip(t / 0.01, 0, 1)
    forces = {}
    for g, (amp, f) in (groups or DEFAULT_BEARING_FORCE).items():
        w = 2 * np.pi * f
        forces[g] = np.column_stack([amp * ramp * np.sin(w * t), np.zeros_like(t),
                                     amp * ramp * np.cos(w * t)])
    return Loads(t, forces)


def convergence_study(sizes=(0.09, 0.0636, 0.045, 0.0318), n_modes: int = 10,
                      order: int = 2, grading: str = "scaled", path=None,
                      free: bool = False) -> dict:
    """Mesh convergence of the housing's first ``n_modes`` frequencies (service support
    unless ``free``; the elastic modes only).

    Each size is meshed with ``grading`` (default ``scaled``: the whole size field, holes
    included, scales with the size, so the meshes are one uniformly refined family), and
    every three consecutive sizes give the observed order and the Richardson
    extrapolation of each frequency (:func:`~shearer.fe.reference.observed_order`).
    Frequencies are paired by their rank: two modes that swap places between meshes
    spoil that pair's order. Returns sizes, DOFs, frequencies (Hz, one row per size),
    ``observed_order`` and ``extrapolated_hz`` (one row per triple) and the relative
    error of each mesh against the finest triple's extrapolation."""
    from .reference import observed_order

    sizes = sorted((float(x) for x in sizes), reverse=True)
    if len(sizes) < 3:
        raise ValueError("a convergence study needs at least three sizes")
    f, dofs, wall = [], [], []
    for size in sizes:
        t = time.perf_counter()
        run = prepare(path, size=size, order=order, free=free, grading=grading)
        modes = run.modes(n_modes + (6 if free else 0))
        f.append(modes.frequencies[modes.elastic][:n_modes])
        dofs.append(run.red.n_dofs)
        wall.append(time.perf_counter() - t)
        del run, modes
    f = np.array(f)
    orders, extra = [], []
    for k in range(len(sizes) - 2):
        p, fs = observed_order(sizes[k:k + 3], f[k:k + 3])
        orders.append(p)
        extra.append(fs)
    best = extra[-1]
    return {"sizes_m": sizes, "grading": grading, "order": order, "reduced_dofs": dofs,
            "wall_s": wall, "frequencies_hz": f.tolist(),
            "observed_order": [_nan_to_none(p) for p in orders],
            "extrapolated_hz": [_nan_to_none(x) for x in extra],
            "relative_error": [_nan_to_none(row / best - 1) for row in f]}


def _nan_to_none(a) -> list:
    return [None if not np.isfinite(x) else float(x) for x in np.asarray(a, dtype=float)]
