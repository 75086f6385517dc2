"""Stress histories at hot spots of the FE housing, for fatigue (issue 17; docs/fe.md).

The modal transient (:func:`shearer.fe.transient.modal_transient`, 004 Section 4.2) gives
``u(t) = T (Phi q(t) + R f(t))``. The strain at a point is linear in ``u`` (the rows of
:attr:`shearer.fe.elasticity.StressEvaluator.G`) and the stress linear in the strain
(isotropic Hooke, ``sigma = 2 mu eps + lam tr(eps) I``), so the stress tensor at K hot
spots is

    sigma(t) = S_q q(t) + S_f f(t),   S_q = D G_h T Phi  (K x 6 x n_modes),
                                      S_f = D G_h T R    (K x 6 x n_loads),

precomputed once: no full-field stress per time step (``tests/fe/test_fe_hot_spots.py``
checks it against the full-field recovery to 1e-10).

Hot spots (:func:`select_hot_spots`) are points of the evaluator's 4-point rule in each
tetrahedron (where the P2 strain is sampled; the point's own location is stored):

* ``peak1 ... peakK``: the K points of highest von Mises stress in the envelope over the
  instants the transient searched (its ``n_instants`` steps of largest strain energy),
  taken greedily in descending order and skipping any point closer than ``min_distance``
  to one already taken, so the K spots are K places, not K points of one corner;
* user points (``points``: name -> (x, y, z), m): the rule point nearest to it (refused
  farther than 5 % of the mesh's bounding-box diagonal: a point off the part);
* user node groups (``groups``): the highest-envelope point of the elements that touch
  the group's nodes (a named set of the mesh or a selector such as ``x<0.1``).

``exclude`` removes the elements touching the named node groups from the ``peak``
candidates (the rigidly coupled hole surfaces: a rigid coupling is infinitely stiff, and
the stress at its rim is an artefact of the idealisation, not of the housing).

Signed histories for rainflow counting (von Mises is never negative, its range halves
the range of a reversing stress):

* ``signed_von_mises``: von Mises with the sign of the principal stress of largest
  magnitude (the dominant one: + where the point is mostly in tension). In uniaxial
  stress it is the stress itself; near pure shear the sign flips on noise (both principal
  stresses have the same size), so it over-counts there;
* ``normal_stress``: the normal stress ``n^T sigma(t) n`` on the plane whose normal ``n``
  is the direction of the principal stress of largest magnitude at the spot's peak
  instant (its largest von Mises) -- a critical-plane-style normal stress, the quantity
  the nominal/hot-spot S-N curves of cast and welded details are made for. It ignores the
  rotation of principal axes over time (non-proportional loading), shear on that plane
  and the stress gradient (no notch or hot-spot extrapolation: the FE point stress of a
  coarse mesh). Limits: docs/fatigue.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..errors import ConfigError

COMPONENTS = ("xx", "yy", "zz", "xy", "yz", "xz")
"""Stress components in the order of :class:`shearer.fe.elasticity.StressEvaluator`."""
_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))


@dataclass(frozen=True)
class HotSpotSpec:
    """Which hot spots to follow: the ``count`` highest of the envelope at least
    ``min_distance`` m apart (None: a tenth of the mesh's bounding-box diagonal), user
    ``points`` (name -> (x, y, z) m) and node ``groups``; ``exclude``: node groups whose
    elements are no ``peak`` candidates."""

    count: int = 5
    min_distance: float | None = None
    points: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    groups: tuple[str, ...] = ()
    exclude: tuple[str, ...] = ()

    def __post_init__(self):
        if self.count < 0:
            raise ConfigError(f"must be >= 0 (got {self.count})", key="hot_spots.count")
        if self.min_distance is not None and not self.min_distance >= 0:
            raise ConfigError(f"must be >= 0 m (got {self.min_distance})",
                              key="hot_spots.min_distance")
        if self.count == 0 and not self.points and not self.groups:
            raise ConfigError("no hot spot: give count > 0, points or groups",
                              key="hot_spots")


@dataclass(frozen=True)
class HotSpots:
    """Selected hot spots: ``names``, tetrahedron ``element`` and rule point ``point``
    indices, ``location`` (K, 3) m, ``kind`` (peak, point, group)."""

    names: tuple[str, ...]
    element: NDArray[np.int64]
    point: NDArray[np.int64]
    location: NDArray[np.float64]
    kind: tuple[str, ...]


def _excluded(mesh, groups) -> NDArray[np.bool_]:
    bad = np.zeros(mesh.n_elements, dtype=bool)
    for g in groups:
        nodes = mesh.group(g)
        bad |= np.isin(mesh.tets, nodes).any(axis=1)
    return bad


def select_hot_spots(mesh, envelope: NDArray, locations: NDArray,
                     spec: HotSpotSpec) -> HotSpots:
    """The hot spots of ``spec`` on ``envelope`` (von Mises, (ne, nq) Pa) at
    ``locations`` (3, ne, nq) m (module docstring)."""
    ne, nq = envelope.shape
    flat = envelope.ravel()
    xyz = locations.reshape(3, -1).T
    names, elems, pts, kinds = [], [], [], []

    def add(name, i, kind):
        if name in names:
            raise ConfigError(f"hot spot {name!r} named twice", key="hot_spots")
        names.append(name)
        elems.append(i // nq)
        pts.append(i % nq)
        kinds.append(kind)

    if spec.count:
        d = spec.min_distance
        if d is None:
            d = 0.1 * float(np.linalg.norm(np.ptp(mesh.points, axis=0)))
        ok = ~np.repeat(_excluded(mesh, spec.exclude), nq)
        order = np.argsort(-flat, kind="stable")
        order = order[ok[order]]
        taken: list[int] = []
        for i in order:
            if len(taken) == spec.count:
                break
            if taken and np.min(np.linalg.norm(xyz[taken] - xyz[i], axis=1)) < d:
                continue
            taken.append(int(i))
        for k, i in enumerate(taken):
            add(f"peak{k + 1}", i, "peak")
    diagonal = float(np.linalg.norm(np.ptp(mesh.points, axis=0)))
    for name, p in spec.points.items():
        p = np.asarray(p, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ConfigError("a point is (x, y, z) in m", key=f"hot_spots.points.{name}")
        dist = np.linalg.norm(xyz - p, axis=1)
        i = int(np.argmin(dist))
        if dist[i] > 0.05 * diagonal:
            raise ConfigError(f"({p[0]:g}, {p[1]:g}, {p[2]:g}) m is {dist[i]:.3g} m from the "
                              "nearest point of the mesh's material: not on the part",
                              key=f"hot_spots.points.{name}")
        add(name, i, "point")
    for g in spec.groups:
        nodes = mesh.group(g)
        touch = np.flatnonzero(np.isin(mesh.tets, nodes).any(axis=1))
        if touch.size == 0:
            raise ConfigError(f"group {g!r} touches no element", key="hot_spots.groups")
        cand = (touch[:, None] * nq + np.arange(nq)).ravel()
        add(g, int(cand[np.argmax(flat[cand])]), "group")
    e, q = np.asarray(elems, dtype=np.int64), np.asarray(pts, dtype=np.int64)
    return HotSpots(tuple(names), e, q, locations[:, e, q].T.copy(), tuple(kinds))


def stress_operator(evaluator, spots: HotSpots) -> sp.csr_matrix:
    """``D G_h``: the stress (Pa, :data:`COMPONENTS`, hot spot by hot spot) per full
    displacement vector, (6 K, n_dofs)."""
    ne, nq = evaluator.shape
    K = len(spots.names)
    flat = spots.element * nq + spots.point
    rows = (np.arange(6)[None, :] * ne * nq + flat[:, None]).ravel()  # (K, 6) order
    strain = evaluator.G[rows]  # eps_ab rows, spot-major
    lam, mu = evaluator.lam, evaluator.mu
    D = np.zeros((6, 6))
    D[:3, :3] = lam
    D[np.arange(6), np.arange(6)] += 2 * mu
    return (sp.kron(sp.identity(K), sp.csr_matrix(D)) @ strain).tocsr()


def modal_stress(op: sp.csr_matrix, red, phi: NDArray, R: NDArray | None):
    """``(S_q, S_f)``: stress per modal coordinate (K, 6, n) and per load (K, 6, nload)
    (None without a static correction)."""
    A = op @ red.T  # (6K, n_red)
    K = op.shape[0] // 6
    Sq = np.asarray(A @ phi).reshape(K, 6, -1)
    Sf = None if R is None else np.asarray(A @ R).reshape(K, 6, -1)
    return Sq, Sf


def tensor(vec: NDArray) -> NDArray:
    """(..., 6) Voigt -> (..., 3, 3) symmetric tensors."""
    out = np.empty((*vec.shape[:-1], 3, 3))
    for c, (a, b) in enumerate(_PAIRS):
        out[..., a, b] = out[..., b, a] = vec[..., c]
    return out


def von_mises_of(s: NDArray) -> NDArray:
    """Von Mises of Voigt stresses (..., 6), Pa."""
    return np.sqrt(0.5 * ((s[..., 0] - s[..., 1]) ** 2 + (s[..., 1] - s[..., 2]) ** 2
                          + (s[..., 2] - s[..., 0]) ** 2)
                   + 3 * (s[..., 3] ** 2 + s[..., 4] ** 2 + s[..., 5] ** 2))


def signed_von_mises(s: NDArray) -> NDArray:
    """Von Mises of (..., 6) with the sign of the principal stress of largest magnitude."""
    w = np.linalg.eigvalsh(tensor(s))
    dominant = np.where(np.abs(w[..., 2]) >= np.abs(w[..., 0]), w[..., 2], w[..., 0])
    return np.where(dominant < 0, -1.0, 1.0) * von_mises_of(s)


def critical_plane(s: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """For histories ``s`` (K, nt, 6): the normal stress (K, nt) on the plane normal to
    the principal direction of largest magnitude at each spot's peak instant (largest
    von Mises), the normals (K, 3) and the peak steps (K,)."""
    vm = von_mises_of(s)
    peak = np.argmax(vm, axis=1)
    K = s.shape[0]
    normals = np.empty((K, 3))
    for k in range(K):  # once per hot spot, not per step
        w, v = np.linalg.eigh(tensor(s[k, peak[k]]))
        j = 2 if abs(w[2]) >= abs(w[0]) else 0
        normals[k] = v[:, j] * (1.0 if v[np.argmax(np.abs(v[:, j])), j] > 0 else -1.0)
    n = normals
    proj = np.stack([n[:, a] * n[:, b] * (1.0 if a == b else 2.0) for a, b in _PAIRS],
                    axis=1)  # (K, 6): n^T sigma n = sum proj_c s_c
    return np.einsum("ktc,kc->kt", s, proj), normals, peak


@dataclass(frozen=True, eq=False)
class HotSpotHistory:
    """Stress histories at the hot spots: ``stress`` (K, nt, 6) Pa (:data:`COMPONENTS`),
    ``signed_von_mises`` and ``normal_stress`` (K, nt) Pa, the critical-plane ``normal``
    (K, 3) and the time of each spot's peak von Mises ``peak_time`` (K,) s."""

    spots: HotSpots
    stress: NDArray[np.float64]
    signed_von_mises: NDArray[np.float64]
    normal_stress: NDArray[np.float64]
    normal: NDArray[np.float64]
    peak_time: NDArray[np.float64]

    @property
    def von_mises(self) -> NDArray[np.float64]:
        return np.abs(self.signed_von_mises)


def hot_spot_history(spots: HotSpots, Sq: NDArray, q: NDArray, Sf: NDArray | None,
                     f: NDArray | None, t: NDArray) -> HotSpotHistory:
    """The histories of ``sigma = S_q q + S_f f`` for modal histories ``q`` (nt, n) and
    loads ``f`` (nt, nload)."""
    s = np.einsum("kcm,tm->ktc", Sq, q)
    if Sf is not None:
        s += np.einsum("kcj,tj->ktc", Sf, f)
    normal_stress, normals, peak = critical_plane(s)
    return HotSpotHistory(spots, s, signed_von_mises(s), normal_stress, normals,
                          np.asarray(t)[peak])
