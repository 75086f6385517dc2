"""Tetrahedral meshes with named node groups, read and written through meshio.

Any format meshio reads (Gmsh ``.msh``, Abaqus ``.inp``, Nastran ``.bdf``/``.nas``, VTU,
...) gives a :class:`FeMesh`: vertices, linear tetrahedra (a ``tetra10`` mesh keeps its
four corner nodes: scikit-fem's P2 element places its own mid-edge nodes, so curved
edges become straight) and node groups. Groups come from the file's named sets: Gmsh
physical groups and Abaqus element sets (``cell_sets``, any cell type: its nodes) and
Abaqus node sets (``point_sets``). Formats without named sets (Nastran, VTU) are still
usable through coordinate selectors (:func:`select_nodes`: ``x=0``, ``z<0.1``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import ConfigError

_SELECTOR = re.compile(r"^\s*([xyz])\s*(=|<=|>=|<|>)\s*([-+0-9.eE]+)\s*$")


@dataclass(frozen=True)
class FeMesh:
    """Vertices ``points`` (n, 3) in m, tetrahedra ``tets`` (ne, 4) and node groups
    (name -> sorted vertex indices)."""

    points: NDArray[np.float64]
    tets: NDArray[np.int64]
    groups: dict[str, NDArray[np.int64]] = field(default_factory=dict)
    origin: str = ""

    @property
    def n_nodes(self) -> int:
        return int(self.points.shape[0])

    @property
    def n_elements(self) -> int:
        return int(self.tets.shape[0])

    def volume(self) -> float:
        """Sum of the tetrahedra's volumes, m^3."""
        return float(_tet_volumes(self.points, self.tets).sum())

    def group(self, name: str) -> NDArray[np.int64]:
        """Vertex indices of a named group or of a coordinate selector (``x=0``)."""
        if name in self.groups:
            return self.groups[name]
        if _SELECTOR.match(name):
            return select_nodes(self, name)
        known = ", ".join(sorted(self.groups)) or "none"
        raise ConfigError(f"no group {name!r} in the mesh (groups: {known}; or a "
                          f"selector such as x=0, z<0.1)", file=self.origin or None,
                          key="group")


def _tet_volumes(p: NDArray, t: NDArray) -> NDArray:
    a, b, c, d = (p[t[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6.0


def select_nodes(mesh: FeMesh, selector: str, tol: float | None = None) -> NDArray[np.int64]:
    """Vertices satisfying ``x=VALUE`` (within ``tol``, default 1e-6 of the mesh size),
    ``x<VALUE``, ``x>=VALUE`` ... (axes x, y, z; metres).

    >>> import numpy as np
    >>> m = FeMesh(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]),
    ...            np.array([[0, 1, 2, 3]]))
    >>> select_nodes(m, "x=0").tolist()
    [0, 2, 3]
    """
    match = _SELECTOR.match(selector)
    if not match:
        raise ConfigError(f"not a group selector: {selector!r} (e.g. x=0, z<0.1)", key="group")
    axis, op, value = "xyz".index(match[1]), match[2], float(match[3])
    x = mesh.points[:, axis]
    span = float(np.ptp(mesh.points, axis=0).max()) or 1.0
    tol = 1e-6 * span if tol is None else tol
    hit = {"=": np.abs(x - value) <= tol, "<": x < value, ">": x > value,
           "<=": x <= value + tol, ">=": x >= value - tol}[op]
    nodes = np.flatnonzero(hit)
    if nodes.size == 0:
        raise ConfigError(f"selector {selector!r} selects no node", key="group")
    return nodes


def from_meshio(m, origin: str = "") -> FeMesh:
    """A :class:`FeMesh` from a :class:`meshio.Mesh` (tetra or tetra10 cells)."""
    blocks = [(i, c) for i, c in enumerate(m.cells) if c.type in ("tetra", "tetra10")]
    if not blocks:
        types = ", ".join(sorted({c.type for c in m.cells})) or "none"
        raise ConfigError(f"the mesh has no tetrahedra (cell types: {types}); the FE "
                          f"housing needs a solid tetrahedral mesh", file=origin or None)
    tets = np.vstack([c.data[:, :4] for _, c in blocks]).astype(np.int64)
    points = np.asarray(m.points, dtype=float)
    if points.shape[1] == 2:
        raise ConfigError("the mesh is two-dimensional", file=origin or None)
    groups: dict[str, NDArray[np.int64]] = {}
    for name, per_block in (m.cell_sets or {}).items():
        if name.startswith("gmsh:"):
            continue
        nodes = [np.asarray(m.cells[i].data)[np.asarray(idx, dtype=np.int64)].ravel()
                 for i, idx in enumerate(per_block) if idx is not None and len(idx)]
        if nodes:
            groups[name] = np.unique(np.concatenate(nodes))
    for name, idx in (m.point_sets or {}).items():
        if name.startswith("gmsh:"):
            continue
        groups[name] = np.unique(np.asarray(idx, dtype=np.int64))
    # drop vertices no tetrahedron uses (the mid-edge nodes of tetra10, stray points)
    used = np.unique(tets)
    if used.size != points.shape[0]:
        new = -np.ones(points.shape[0], dtype=np.int64)
        new[used] = np.arange(used.size)
        tets, points = new[tets], points[used]
        groups = {k: np.unique(new[v][new[v] >= 0]) for k, v in groups.items()}
        groups = {k: v for k, v in groups.items() if v.size}
    vol = _tet_volumes(points, tets)
    if np.any(vol < 0):  # orient every tetrahedron positively
        bad = vol < 0
        tets[bad] = tets[bad][:, [0, 2, 1, 3]]
    return FeMesh(points, tets, groups, origin)


def read_mesh(path: str | Path, file_format: str | None = None) -> FeMesh:
    """Read a tetrahedral mesh with its named groups through meshio."""
    import meshio

    path = Path(path)
    if not path.is_file():
        raise ConfigError("no such mesh file", file=str(path), key="--mesh")
    try:
        m = meshio.read(path, file_format=file_format)
    except (Exception, SystemExit) as exc:  # meshio raises many types (and exits) on bad files
        raise ConfigError(f"meshio could not read the mesh ({type(exc).__name__}: {exc})",
                          file=str(path), key="--mesh") from None
    return from_meshio(m, origin=str(path))


def to_meshio(mesh: FeMesh, point_data: dict | None = None, with_sets: bool = True):
    """A meshio mesh of the linear tetrahedra, groups as point sets."""
    import meshio

    kwargs = {}
    if with_sets and mesh.groups:
        kwargs["point_sets"] = {k: np.asarray(v) for k, v in mesh.groups.items()}
    return meshio.Mesh(mesh.points, [("tetra", mesh.tets)], point_data=point_data or {},
                       **kwargs)


def write_mesh(mesh: FeMesh, path: str | Path, file_format: str | None = None,
               point_data: dict | None = None) -> Path:
    """Write through meshio (format from the suffix: .msh, .inp, .bdf, .vtu, ...).
    Abaqus keeps the groups as node sets; Gmsh, Nastran and VTU keep none (use selectors
    or a Gmsh mesh with physical groups)."""
    path = Path(path)
    fmt = file_format or {".inp": "abaqus", ".msh": "gmsh22", ".bdf": "nastran",
                          ".nas": "nastran", ".vtu": "vtu"}.get(path.suffix)
    sets = fmt == "abaqus"
    m = to_meshio(mesh, point_data, with_sets=sets)
    import meshio

    if fmt in ("gmsh22", "gmsh"):
        m.cell_data = {"gmsh:physical": [np.ones(mesh.n_elements, dtype=int)],
                       "gmsh:geometrical": [np.ones(mesh.n_elements, dtype=int)]}
        meshio.write(path, m, file_format="gmsh22", binary=False)
    else:
        meshio.write(path, m, file_format=fmt)
    return path


def refine_mesh(mesh: FeMesh) -> FeMesh:
    """Uniform refinement (each tetrahedron into eight, scikit-fem ``MeshTet.refined``):
    the new vertices are the edge midpoints, so the refined mesh covers the same
    polyhedral domain (curved surfaces stay at the coarse mesh's chords) and the meshes
    of repeated refinement are nested, ``h, h/2, h/4``. A group gains the midpoints of
    the edges of the boundary faces whose three vertices are in the group.

    >>> import numpy as np
    >>> tet = FeMesh(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]),
    ...              np.array([[0, 1, 2, 3]]), {"base": np.array([0, 1, 2])})
    >>> fine = refine_mesh(tet)
    >>> fine.n_elements, fine.n_nodes, fine.group("base").size, round(fine.volume(), 12)
    (8, 10, 6, 0.166666666667)
    """
    from skfem import MeshTet

    m = MeshTet(np.ascontiguousarray(mesh.points.T), np.ascontiguousarray(mesh.tets.T))
    r = m.refined()
    n0 = m.p.shape[1]
    if r.p.shape[1] != n0 + m.edges.shape[1] or not np.allclose(
            r.p[:, n0:], 0.5 * (m.p[:, m.edges[0]] + m.p[:, m.edges[1]])):
        raise RuntimeError("scikit-fem's refinement no longer numbers the new vertices "
                           "as the edge midpoints")
    edge_key = m.edges[0].astype(np.int64) * n0 + m.edges[1]  # sorted pairs
    order = np.argsort(edge_key)
    bf = m.facets[:, m.boundary_facets()]
    groups = {}
    for name, nodes in mesh.groups.items():
        inside = np.zeros(n0, dtype=bool)
        inside[nodes] = True
        faces = bf[:, np.all(inside[bf], axis=0)]
        pairs = np.concatenate([np.sort(faces[[a, b]], axis=0) for a, b in
                                ((0, 1), (1, 2), (0, 2))], axis=1)
        keys = np.unique(pairs[0].astype(np.int64) * n0 + pairs[1])
        edges = order[np.searchsorted(edge_key, keys, sorter=order)]
        groups[name] = np.unique(np.concatenate([nodes, n0 + edges]))
    points = np.ascontiguousarray(r.p.T)
    tets = np.ascontiguousarray(r.t.T).astype(np.int64)
    bad = _tet_volumes(points, tets) < 0  # orient every tetrahedron positively
    tets[bad] = tets[bad][:, [0, 2, 1, 3]]
    return FeMesh(points, tets, groups, mesh.origin)
