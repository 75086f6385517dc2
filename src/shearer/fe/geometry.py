"""The parametric cutting-unit gearbox housing (004 Section 4.1, Fig. 11), built with
gmsh's OpenCASCADE kernel and meshed with linear tetrahedra.

004 gives the housing only as a picture; our housing is a box-section arm (hollow box of
wall ``arm.wall``) with bearing bores through both side walls, each with a boss outside,
placed from the gear train's centre distances, a planetary head's bore on the axis of the
central gear, and two articulated (hinge) eyes: the arm pivot behind the hinge-end face
and the lift-cylinder eye under the arm, each a pair of lugs (``housing.toml``, every
dimension ``assumed`` or ``derived``). The mesh carries one node group per hole surface
(``bore_*``, ``bore_planetary``, ``hinge_pivot``, ``hinge_cylinder``); the mesh reaches
:class:`FeMesh` through a Gmsh file read by meshio, the same path as a user mesh.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from .config import HousingConfig
from .mesh import FeMesh, read_mesh


@dataclass(frozen=True)
class Hole:
    """A cylindrical hole: its node group, axis centre (m) and radius (m); kind is
    ``bearing`` or ``hinge`` (004's bearing and articulated holes)."""

    name: str
    centre: tuple[float, float, float]
    radius: float
    kind: str


@dataclass(frozen=True)
class Housing:
    """The meshed housing: mesh, holes, sensor points and the CAD volume and centre of
    gravity (from OpenCASCADE) that the mesh is checked against."""

    mesh: FeMesh
    holes: dict[str, Hole]
    sensors: dict[str, tuple[float, float, float]]
    cad_volume: float
    cad_centre: tuple[float, float, float]
    settings: HousingConfig


def holes_of(s: HousingConfig) -> list[Hole]:
    """The housing's holes from its settings (bearing bores, planetary bore, hinges)."""
    b, h = s.bores, s.hinges
    out = [Hole(n, (x, 0.0, b.z), r, "bearing") for n, x, r in zip(b.names, b.x, b.radius,
                                                                      strict=True)]
    out.append(Hole("bore_planetary", (s.planetary.x, 0.0, b.z), s.planetary.radius,
                    "bearing"))
    out.append(Hole("hinge_pivot", (h.pivot_x, 0.0, h.pivot_z), h.hole_radius, "hinge"))
    out.append(Hole("hinge_cylinder", (h.cylinder_x, 0.0, h.cylinder_z), h.hole_radius,
                    "hinge"))
    return out


def _gmsh():
    try:
        import gmsh
    except (ImportError, OSError) as exc:  # OSError: a shared library of gmsh is missing
        raise ConfigError(f"gmsh is not usable here ({exc}); install the Python package "
                          f"'gmsh' (and, on Debian, libglu1-mesa libxcursor1 libxinerama1 "
                          f"libxft2), or give a mesh file with --mesh", key="gmsh") from None
    return gmsh


def _build_solid(occ, s: HousingConfig) -> int:
    a, hg = s.arm, s.hinges
    L, W, H, t = a.length, a.width, a.height, a.wall
    bh, bw, lt, er = a.boss_height, a.boss_wall, hg.lug_thickness, hg.eye_radius
    outer = occ.addBox(0, -W / 2, 0, L, W, H)
    inner = occ.addBox(t, -W / 2 + t, t, L - 2 * t, W - 2 * t, H - 2 * t)
    body, _ = occ.cut([(3, outer)], [(3, inner)])
    parts = []
    bores = [(x, r) for x, r in zip(s.bores.x, s.bores.radius, strict=True)]
    bores.append((s.planetary.x, s.planetary.radius))
    for x, r in bores:
        parts.append(occ.addCylinder(x, -W / 2 - bh, s.bores.z, 0, bh + t / 2, 0, r + bw))
        parts.append(occ.addCylinder(x, W / 2 - t / 2, s.bores.z, 0, bh + t / 2, 0, r + bw))
    for y0 in (-W / 2, W / 2 - lt):
        px, pz = hg.pivot_x, hg.pivot_z
        parts.append(occ.addBox(px, y0, pz - er, -px + t, lt, 2 * er))
        parts.append(occ.addCylinder(px, y0, pz, 0, lt, 0, er))
        cx, cz = hg.cylinder_x, hg.cylinder_z
        parts.append(occ.addBox(cx - er, y0, cz, 2 * er, lt, -cz + t))
        parts.append(occ.addCylinder(cx, y0, cz, 0, lt, 0, er))
    fused, _ = occ.fuse(body, [(3, p) for p in parts])
    span = W + 2 * bh + 0.02
    cutters = [occ.addCylinder(x, -span / 2, s.bores.z, 0, span, 0, r) for x, r in bores]
    for x, z in ((hg.pivot_x, hg.pivot_z), (hg.cylinder_x, hg.cylinder_z)):
        cutters.append(occ.addCylinder(x, -span / 2, z, 0, span, 0, hg.hole_radius))
    solid, _ = occ.cut(fused, [(3, c) for c in cutters])
    occ.synchronize()
    if len(solid) != 1:
        raise ConfigError(f"the housing's parts do not join into one solid ({len(solid)} "
                          f"solids): check the arm, bore and hinge dimensions",
                          file="housing.toml", key="arm")
    return solid[0][1]


def _hole_surfaces(gmsh, hole: Hole, half_span: float) -> list[int]:
    x, _, z = hole.centre
    e = 1e-4 + 1e-3 * hole.radius
    r = hole.radius
    tags = gmsh.model.getEntitiesInBoundingBox(x - r - e, -half_span - e, z - r - e,
                                               x + r + e, half_span + e, z + r + e, 2)
    return [t for _, t in tags]


GRADINGS = ("curvature", "scaled")
CURVATURE_ELEMENTS = 16
"""Elements per 2 pi of a hole's circumference at the preset's element size (assumed:
16 keeps the chord's area error of a bore below 3 %)."""


def build_housing(settings: HousingConfig, size: float | None = None,
                  workdir: str | Path | None = None, grading: str = "curvature") -> Housing:
    """Build, mesh (element size ``size``, default ``settings.mesh.size``) and read the
    housing. The Gmsh file goes to ``workdir`` (default: a temporary folder).

    ``grading``: how the holes are resolved. ``curvature``: a fixed
    :data:`CURVATURE_ELEMENTS` elements per circle at every ``size`` (the holes keep
    their mesh when ``size`` changes); ``scaled``: ``CURVATURE_ELEMENTS x
    settings.mesh.size / size`` per circle, so the whole size field scales with ``size``
    (a uniformly refined family, for mesh convergence; both give the same mesh at the
    preset's size)."""
    if grading not in GRADINGS:
        raise ConfigError(f"must be one of {', '.join(GRADINGS)} (got {grading!r})",
                          key="grading")
    gmsh = _gmsh()
    size = float(size or settings.mesh.size)
    holes = holes_of(settings)
    was = gmsh.isInitialized()
    if not was:
        gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("cugh")
        occ = gmsh.model.occ
        vol = _build_solid(occ, settings)
        cad_volume = float(occ.getMass(3, vol))
        cad_centre = tuple(float(c) for c in occ.getCenterOfMass(3, vol))
        half = settings.arm.width / 2 + settings.arm.boss_height
        gmsh.model.addPhysicalGroup(3, [vol], name="housing")
        for hole in holes:
            surfaces = _hole_surfaces(gmsh, hole, half)
            if not surfaces:
                raise ConfigError(f"hole {hole.name} has no surface in the solid",
                                  file="housing.toml", key=hole.name)
            gmsh.model.addPhysicalGroup(2, surfaces, name=hole.name)
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.option.setNumber("Mesh.MeshSizeMin", size / 5)
        per_circle = CURVATURE_ELEMENTS * (settings.mesh.size / size
                                           if grading == "scaled" else 1.0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", per_circle)
        gmsh.option.setNumber("Mesh.ElementOrder", 1)
        gmsh.option.setNumber("Mesh.Optimize", 1)
        gmsh.model.mesh.generate(3)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(workdir or tmp) / "housing.msh"
            path.parent.mkdir(parents=True, exist_ok=True)
            gmsh.write(str(path))
            mesh = read_mesh(path)
        gmsh.model.remove()
    finally:
        if not was:
            gmsh.finalize()
    return Housing(mesh, {h.name: h for h in holes}, sensor_points(settings), cad_volume,
                   cad_centre, settings)


def sensor_points(settings: HousingConfig) -> dict[str, tuple[float, float, float]]:
    """The sensor points (m) on the outer face of the side wall (y = -width / 2)."""
    ys = -settings.arm.width / 2
    return {n: (x, ys, z) for n, x, z in zip(settings.sensors.names, settings.sensors.x,
                                              settings.sensors.z, strict=True)}


def nearest_node(mesh: FeMesh, point) -> int:
    """Index of the vertex nearest to ``point`` (m)."""
    d = np.linalg.norm(mesh.points - np.asarray(point, dtype=float), axis=1)
    return int(np.argmin(d))
