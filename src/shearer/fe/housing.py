"""The built-in housing end to end: geometry -> mesh -> K, M -> couplings -> modes ->
transient, as the command line and the benchmark use it.

Disk cache (:func:`cache_dir`): the mesh of a housing and its modes are kept on disk,
keyed by a SHA-256 of everything they depend on -- the validated settings, element size,
grading, gmsh's version and the source of the meshing modules for the mesh; that key,
the element order, support, couplings, number of modes, factoriser and the source of
the assembly, coupling and eigensolver modules for the modes -- so a repeated ``shearer
run cugh`` or ``shearer fe transient`` skips meshing, factorisation and Lanczos. A change
of any input or of that code gives a new key (old entries are never read again).

Service boundary condition ("bolted at the hinge holes", issue 16): both articulated
holes are pins, their masters fixed in x, y, z and in the rotations about x and z; the
rotation about the pin axis (y) stays free. ``free=True`` gives the free-free housing
(six rigid-body modes at 0 Hz). Every hole is a rigid coupling (004 Section 4.1).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .config import LoadedHousing, load_housing
from .couplings import Coupling, Reduced, reduce
from .elasticity import FeModel, assemble
from .geometry import Housing, build_housing, holes_of, nearest_node, sensor_points
from .mesh import FeMesh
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

    cache_key: str | None = None
    """Key of the mesh and the reduced system in the disk cache (None: no cache)."""

    def modes(self, n: int = 30, factoriser: str = "auto") -> Modes:
        t = time.perf_counter()
        path = None
        if self.cache_key is not None and (root := cache_dir()) is not None:
            path = root / f"modes-{_digest(self.cache_key, n, factoriser)}.npz"
            m = _load_modes(path, self.red.n_dofs)
            if m is not None:
                self.timings["modes_s"] = time.perf_counter() - t
                self.timings["modes_cached"] = 1.0
                return m
        m = solve_modes(self.red.K, self.red.M, n=n, factoriser=factoriser)
        if path is not None:
            _save(path, omega2=m.omega2, shapes=m.shapes, rigid=m.rigid,
                  meta=json.dumps({"factoriser": m.factoriser, "timings": m.timings}))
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
    order = order or s.mesh.order
    t0 = time.perf_counter()
    root = cache_dir() if workdir is None else None  # a workdir wants its housing.msh
    mesh_key = _digest(repr(s), float(size or s.mesh.size), grading, _gmsh_version(),
                       _source("geometry.py", "mesh.py"))
    housing = _load_housing_mesh(root / f"mesh-{mesh_key}.npz", s) if root else None
    if housing is None:
        housing = build_housing(s, size=size, workdir=workdir, grading=grading)
        if root:
            _save_housing_mesh(root / f"mesh-{mesh_key}.npz", housing)
    t1 = time.perf_counter()
    fe = assemble(housing.mesh, s.material, order)
    t2 = time.perf_counter()
    red = _reduce_housing(housing, fe, free, fix, bearings)
    t3 = time.perf_counter()
    key = None
    if root:
        key = _digest(mesh_key, order, free, repr(fix), bearings,
                      _source("elasticity.py", "couplings.py", "modes.py"))
    return HousingRun(loaded, housing, fe, red, {"mesh_s": t1 - t0, "assembly_s": t2 - t1,
                                                 "reduction_s": t3 - t2}, key)


def cache_dir() -> Path | None:
    """Folder of the FE disk cache: ``$SHEARER_FE_CACHE`` (``off``: no cache), else
    ``$XDG_CACHE_HOME/shearer/fe`` (default ``~/.cache/shearer/fe``); None where it
    cannot be created."""
    env = os.environ.get("SHEARER_FE_CACHE", "")
    if env.lower() in ("off", "0", "no", "false"):
        return None
    root = Path(env) if env else Path(os.environ.get("XDG_CACHE_HOME") or
                                      Path.home() / ".cache") / "shearer" / "fe"
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return root


def _digest(*parts) -> str:
    return hashlib.sha256(json.dumps([str(p) for p in parts]).encode()).hexdigest()[:32]


def _source(*names: str) -> str:
    here = Path(__file__).parent
    return hashlib.sha256(b"".join((here / n).read_bytes() for n in names)).hexdigest()


def _gmsh_version() -> str:
    try:
        from importlib.metadata import version

        return version("gmsh")
    except Exception:
        return "unknown"


CACHE_MB = 2048
"""Default size limit of the FE disk cache, MB (``$SHEARER_FE_CACHE_MB``): a P2 housing's
30 modes take 30-45 MB, so about fifty housings."""


def _save(path: Path, **arrays) -> None:
    """Write an npz atomically (a temporary name, then a rename); a full disk or a
    read-only folder leaves no cache entry and no error. Then the least recently used
    entries go until the cache is under its size limit (:func:`prune_cache`)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, path)
    except OSError:
        tmp.unlink(missing_ok=True)
        return
    prune_cache(path.parent, keep=path)


def _used(path: Path) -> None:
    """Mark a cache entry as used (its modification time: the order of pruning)."""
    try:
        os.utime(path)
    except OSError:
        pass


def prune_cache(root: Path, limit_mb: float | None = None, keep: Path | None = None) -> int:
    """Delete the least recently used entries (``mesh-*.npz``, ``modes-*.npz``) of the
    cache folder ``root`` until it holds at most ``limit_mb`` (default
    ``$SHEARER_FE_CACHE_MB``, else :data:`CACHE_MB`); ``keep`` is never deleted. Returns
    the number of entries deleted."""
    if limit_mb is None:
        try:
            limit_mb = float(os.environ.get("SHEARER_FE_CACHE_MB", CACHE_MB))
        except ValueError:
            limit_mb = CACHE_MB
    entries = []
    for f in [*root.glob("mesh-*.npz"), *root.glob("modes-*.npz")]:
        try:
            st = f.stat()
        except OSError:
            continue
        entries.append((st.st_mtime, st.st_size, f))
    total = sum(size for _, size, _ in entries)
    deleted = 0
    for _, size, f in sorted(entries, key=lambda e: e[0]):
        if total <= limit_mb * 1e6:
            break
        if keep is not None and f == keep:
            continue
        try:
            f.unlink()
        except OSError:
            continue
        total -= size
        deleted += 1
    return deleted


def _save_housing_mesh(path: Path, h: Housing) -> None:
    groups = {f"group_{k}": v for k, v in h.mesh.groups.items()}
    _save(path, points=h.mesh.points, tets=h.mesh.tets, cad=np.array(
        [h.cad_volume, *h.cad_centre]), origin=np.array(h.mesh.origin), **groups)


def _load_housing_mesh(path: Path, s) -> Housing | None:
    try:
        with np.load(path) as z:
            groups = {k[6:]: z[k] for k in z.files if k.startswith("group_")}
            mesh = FeMesh(z["points"], z["tets"], groups, str(z["origin"]))
            cad = z["cad"]
    except (OSError, KeyError, ValueError):
        return None
    _used(path)
    holes = holes_of(s)
    return Housing(mesh, {h.name: h for h in holes}, sensor_points(s), float(cad[0]),
                   tuple(float(c) for c in cad[1:]), s)


def _load_modes(path: Path, n_dofs: int) -> Modes | None:
    try:
        with np.load(path) as z:
            shapes, omega2, rigid = z["shapes"], z["omega2"], z["rigid"]
            meta = json.loads(str(z["meta"]))
    except (OSError, KeyError, ValueError):
        return None
    if shapes.shape[0] != n_dofs:
        return None
    _used(path)
    timings = meta["timings"] | {"cached": 1.0}
    return Modes(omega2, shapes, rigid, meta["factoriser"], timings)


def _reduce_housing(housing: Housing, fe: FeModel, free: bool, fix, bearings: str) -> Reduced:
    couplings = [Coupling(h.name, h.centre, bearings if h.kind == "bearing" else "rigid")
                 for h in housing.holes.values()]
    if fix is None:
        fix = [] if free else [(h.name, PIN) for h in housing.holes.values()
                               if h.kind == "hinge"]
    return reduce(fe, couplings, fix)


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
    return _richardson(sizes, np.array(f)) | {
        "sizes_m": sizes, "grading": grading, "order": order, "reduced_dofs": dofs,
        "wall_s": wall}


def nested_convergence(size: float = 0.25, levels: int = 3, n_modes: int = 10,
                       order: int = 2, path=None, free: bool = False) -> dict:
    """Mesh convergence on nested meshes: the housing meshed once at ``size`` (holes at
    the ``curvature`` grading), then refined uniformly ``levels - 1`` times
    (:func:`~shearer.fe.mesh.refine_mesh`: ``h, h/2, h/4``, the same polyhedral domain).
    Unlike :func:`convergence_study` this measures the discretisation error alone: no
    remeshing noise, no change of the chords of the holes, the same number of element
    layers through a wall at every level in proportion. Same outputs (``sizes_m``: the
    nominal ``size / 2^k``)."""
    from .mesh import refine_mesh

    loaded = load_housing(path)
    s = loaded.settings
    housing = build_housing(s, size=size)
    mesh = housing.mesh
    f, dofs, wall, sizes, tets = [], [], [], [], []
    for k in range(levels):
        t = time.perf_counter()
        if k:
            mesh = refine_mesh(mesh)
        fe = assemble(mesh, s.material, order)
        red = _reduce_housing(housing, fe, free, None, "rigid")
        del fe
        modes = solve_modes(red.K, red.M, n=n_modes + (6 if free else 0))
        f.append(modes.frequencies[modes.elastic][:n_modes])
        dofs.append(red.n_dofs)
        tets.append(mesh.n_elements)
        sizes.append(size / 2 ** k)
        wall.append(time.perf_counter() - t)
        del red, modes
    return _richardson(sizes, np.array(f)) | {
        "sizes_m": sizes, "grading": "nested", "order": order, "reduced_dofs": dofs,
        "tetrahedra": tets, "wall_s": wall}


def _richardson(sizes, f) -> dict:
    """Observed order and extrapolation of every three consecutive sizes; the relative
    error of each mesh against the finest triple's extrapolation (none for two sizes)."""
    from .reference import observed_order

    orders, extra = [], []
    for k in range(len(sizes) - 2):
        p, fs = observed_order(sizes[k:k + 3], f[k:k + 3])
        orders.append(p)
        extra.append(fs)
    rel = [_nan_to_none(row / extra[-1] - 1) for row in f] if extra else []
    return {"frequencies_hz": f.tolist(),
            "observed_order": [_nan_to_none(p) for p in orders],
            "extrapolated_hz": [_nan_to_none(x) for x in extra],
            "relative_error": rel}


def _nan_to_none(a) -> list:
    return [None if not np.isfinite(x) else float(x) for x in np.asarray(a, dtype=float)]
