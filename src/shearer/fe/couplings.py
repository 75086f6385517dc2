"""Condensed nodes at holes (rigid couplings by exact elimination, or distributing
couplings) and constraints.

004 Section 4.1 puts "condensed nodes, rigidly connected with bearing/articulated holes" at
the centre of each hole, where the gear-train and complete-machine forces are applied. A
rigid coupling here is a multipoint constraint eliminated exactly: each DOF of a hole
surface follows the master node's translation ``t`` and rotation ``theta`` (small
rotations),

    u(x) = t + theta x (x - c),

so with the full DOF vector ``u = T q`` (``q``: the free DOFs that no coupling owns, then
6 DOFs per master: tx, ty, tz, rx, ry, rz) the reduced matrices are ``T^T K T`` and
``T^T M T`` (no Lagrange multipliers, no penalty; the masters carry no mass of their own).
Constraints remove reduced DOFs: a master's directions (``hinge_pivot:xyz``, rotations
``rx ry rz``) or, on an uncoupled group, the group's DOFs in the given directions.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..errors import ConfigError
from .elasticity import FeModel

MASTER_DOFS = ("tx", "ty", "tz", "rx", "ry", "rz")
"""The six DOFs of a condensed (master) node, in order."""
_DIRS = re.compile(r"^(?:x|y|z|rx|ry|rz)+$")


def parse_directions(text: str, key: str = "--fix") -> tuple[str, ...]:
    """``"xz"`` -> ("x", "z"); ``"xyzrxryrz"`` -> all six (rotations only on a coupled
    hole); ``"all"`` -> all six."""
    text = text.strip().lower()
    if text == "all":
        return ("x", "y", "z", "rx", "ry", "rz")
    if not text or not _DIRS.match(text):
        raise ConfigError(f"directions must be x, y, z (or rx, ry, rz on a coupled hole) in "
                          f"any combination, e.g. xyz (got {text!r})", key=key)
    out = re.findall(r"r[xyz]|[xyz]", text)
    return tuple(dict.fromkeys(out))


def parse_fix(spec: str) -> tuple[str, tuple[str, ...]]:
    """``"GROUP:DIRS"`` -> (group, directions); a missing ``:DIRS`` means ``xyz``."""
    group, _, dirs = spec.rpartition(":") if ":" in spec else (spec, "", "xyz")
    if not group:
        raise ConfigError(f"expected GROUP:DIRS such as hinge_pivot:xyz (got {spec!r})",
                          key="--fix")
    return group, parse_directions(dirs or "xyz")


@dataclass(frozen=True)
class Coupling:
    """A coupling of a node group to a master node at ``centre`` (m): ``rigid`` (the
    group moves as a rigid body with the master) or ``distributing`` (RBE3-like: the
    master follows the least-squares rigid motion of the group, ``q_m = G u``,
    ``G = (S^T S)^-1 S^T`` with uniform weights; a master force ``F`` reaches the group
    as ``G^T F`` (same resultant and moment) and adds no stiffness)."""

    group: str
    centre: tuple[float, float, float] | None = None  # None: the group's centroid
    kind: str = "rigid"

    def __post_init__(self):
        if self.kind not in ("rigid", "distributing"):
            raise ConfigError(f"coupling kind must be rigid or distributing (got "
                              f"{self.kind!r})", key=self.group)


@dataclass(frozen=True, eq=False)
class Reduced:
    """The reduced system ``u = T q``: ``K``, ``M`` over ``q``; ``masters[group]`` gives
    the six indices of each coupled hole in ``q`` (-1 where constrained)."""

    fe: FeModel
    T: sp.csr_matrix
    K: sp.csr_matrix
    M: sp.csr_matrix
    masters: dict[str, NDArray[np.int64]] = field(default_factory=dict)
    centres: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    fixed: tuple[tuple[str, tuple[str, ...]], ...] = ()
    distributing: dict[str, sp.csr_matrix] = field(default_factory=dict)
    """group -> G over the reduced DOFs (6, n_dofs): the master's motion ``G q``."""

    @property
    def n_dofs(self) -> int:
        return int(self.K.shape[0])

    def expand(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Full DOF vector(s) from reduced ones (``T q``; columns are vectors)."""
        return self.T @ q

    def load_matrix(self, groups: list[str], moments: bool = False) -> sp.csr_matrix:
        """Columns: unit force (N) in x, y, z (and unit moments, N m) at each coupled
        group's master, in ``q``; a constrained direction gets no column entry."""
        rows, cols = [], []
        per = 6 if moments else 3
        dist = []
        for k, g in enumerate(groups):
            if g in self.distributing:  # virtual work: F . (G q) -> G^T F
                dist.append((k, self.distributing[g][:per].T.tocoo()))
                continue
            if g not in self.masters:
                known = ", ".join([*self.masters, *self.distributing]) or "none"
                raise ConfigError(f"group {g!r} is not a coupled hole (coupled: {known})",
                                  key="loads")
            for j in range(per):
                i = self.masters[g][j]
                if i >= 0:
                    rows.append(i)
                    cols.append(per * k + j)
        B = sp.csr_matrix((np.ones(len(rows)), (rows, cols)),
                          shape=(self.n_dofs, per * len(groups)))
        for k, Gt in dist:
            B = B + sp.csr_matrix((Gt.data, (Gt.row, Gt.col + per * k)), shape=B.shape)
        return B.tocsr()

    def master_motion(self, group: str, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """(tx, ty, tz, rx, ry, rz) of a coupled group's master for reduced vector(s) q."""
        if group in self.distributing:
            return self.distributing[group] @ q
        idx = self.masters[group]
        out = np.zeros((6,) + np.shape(q)[1:])
        out[idx >= 0] = q[idx[idx >= 0]]
        return out


def _rigid_rows(fe: FeModel, dofs: NDArray, centre: NDArray, col0: int):
    """Entries of T for the DOFs of one rigid coupling (master columns col0..col0+5)."""
    comp = fe.component[dofs]
    r = fe.doflocs[:, dofs] - centre[:, None]
    rows, cols, vals = [], [], []
    # u_x = tx + ry rz - rz ry ; u_y = ty + rz rx - rx rz ; u_z = tz + rx ry - ry rx
    rot = {0: ((4, 2, 1.0), (5, 1, -1.0)), 1: ((5, 0, 1.0), (3, 2, -1.0)),
           2: ((3, 1, 1.0), (4, 0, -1.0))}
    for c in range(3):
        sel = comp == c
        d = dofs[sel]
        rows.append(d)
        cols.append(np.full(d.size, col0 + c))
        vals.append(np.ones(d.size))
        for mcol, arm, sign in rot[c]:
            rows.append(d)
            cols.append(np.full(d.size, col0 + mcol))
            vals.append(sign * r[arm, sel])
    return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)


def reduce(fe: FeModel, couplings: list[Coupling] | tuple = (),
           fix: list[tuple[str, tuple[str, ...]]] | tuple = ()) -> Reduced:
    """Eliminate the rigid couplings and the constraints exactly.

    ``fix``: (group, directions) pairs; a coupled group is fixed at its master (all six
    names allowed), any other group on its own DOFs (x, y, z).
    """
    n = fe.n_dofs
    dist = [c for c in couplings if c.kind == "distributing"]
    couplings = [c for c in couplings if c.kind == "rigid"]
    owner = np.full(n, -1, dtype=np.int64)
    group_dofs, centres = {}, {}
    for k, c in enumerate(couplings):
        dofs = fe.group_dofs(c.group)
        clash = owner[dofs] >= 0
        if clash.any():
            other = couplings[int(owner[dofs][clash][0])].group
            raise ConfigError(f"holes {other!r} and {c.group!r} share nodes: a node can "
                              f"follow one rigid coupling only", key=c.group)
        owner[dofs] = k
        group_dofs[c.group] = dofs
        pts = fe.mesh.points[fe.mesh.group(c.group)]
        centres[c.group] = np.asarray(c.centre if c.centre is not None else pts.mean(axis=0),
                                      dtype=float)
    free_fixed = np.zeros(n, dtype=bool)
    master_fixed = {c.group: np.zeros(6, dtype=bool) for c in couplings}
    for group, dirs in fix:
        if any(group == c.group for c in dist):
            raise ConfigError(f"{group!r} has a distributing coupling, whose master cannot "
                              f"be fixed: fix its nodes (no coupling) or make it rigid",
                              key="--fix")
        if group in master_fixed:
            for d in dirs:
                master_fixed[group][("x", "y", "z", "rx", "ry", "rz").index(d)] = True
            continue
        if any(d.startswith("r") for d in dirs):
            raise ConfigError(f"rotations ({', '.join(dirs)}) can be fixed only on a "
                              f"coupled hole; {group!r} is a plain node group", key="--fix")
        dofs = fe.group_dofs(group)
        if np.any(owner[dofs] >= 0):
            raise ConfigError(f"group {group!r} overlaps a coupled hole: fix the hole "
                              f"instead", key="--fix")
        for d in dirs:
            free_fixed[dofs[fe.component[dofs] == "xyz".index(d)]] = True
    keep = np.flatnonzero((owner < 0) & ~free_fixed)
    nq = keep.size + 6 * len(couplings)
    rows = [keep]
    cols = [np.arange(keep.size)]
    vals = [np.ones(keep.size)]
    masters = {}
    for k, c in enumerate(couplings):
        col0 = keep.size + 6 * k
        r, cc, v = _rigid_rows(fe, group_dofs[c.group], centres[c.group], col0)
        rows.append(r)
        cols.append(cc)
        vals.append(v)
        masters[c.group] = np.arange(col0, col0 + 6)
    T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, nq))
    # remove constrained master DOFs and renumber
    drop = np.zeros(nq, dtype=bool)
    for c in couplings:
        drop[masters[c.group][master_fixed[c.group]]] = True
    cols_kept = np.flatnonzero(~drop)
    newidx = -np.ones(nq, dtype=np.int64)
    newidx[cols_kept] = np.arange(cols_kept.size)
    T = T[:, cols_kept].tocsr()
    masters = {g: newidx[m] for g, m in masters.items()}
    Tt = T.T.tocsr()  # CSR: a CSC left factor would convert K and M to CSC first
    Kr = (Tt @ (fe.K @ T)).tocsr()
    Mr = (Tt @ (fe.M @ T)).tocsr()
    distributing = {}
    for c in dist:
        dofs = fe.group_dofs(c.group)
        pts = fe.mesh.points[fe.mesh.group(c.group)]
        centre = np.asarray(c.centre if c.centre is not None else pts.mean(axis=0), float)
        r, cc, v = _rigid_rows(fe, dofs, centre, 0)
        S = sp.csr_matrix((v, (r, cc)), shape=(n, 6))[dofs].toarray()  # u_s = S q_m
        G = np.linalg.solve(S.T @ S, S.T)  # least-squares rigid fit, uniform weights
        Gfull = sp.csr_matrix((G.ravel(), (np.repeat(np.arange(6), dofs.size),
                                           np.tile(dofs, 6))), shape=(6, n))
        distributing[c.group] = (Gfull @ T).tocsr()
        centres[c.group] = centre
    return Reduced(fe, T, Kr, Mr, masters, centres, tuple(fix), distributing)
