"""Linear elasticity on tetrahedra with scikit-fem: stiffness and mass matrices, von Mises
stress, mass and centre of gravity.

Isotropic steel of 004 Section 4.1 (E = 200 GPa, nu = 0.3, rho = 7800 kg/m^3):
``K = int eps(v) : C : eps(u) dV`` with Lame's parameters of (E, nu), and the consistent
mass ``M = int rho u . v dV``, on Lagrange P1 or P2 tetrahedra (P2 by default: P1 stays
several per cent too stiff at practical element sizes; ``tests/fe`` measures both).
Degrees of freedom are scikit-fem's (``basis.doflocs`` gives each one's location,
:attr:`FeModel.component` its direction 0, 1, 2 for x, y, z).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..errors import ConfigError
from .config import Material
from .mesh import FeMesh


@dataclass(frozen=True, eq=False)
class FeModel:
    """An assembled solid: mesh, material, element order, scikit-fem basis, K (N/m) and
    M (kg) as CSR matrices over every DOF."""

    mesh: FeMesh
    material: Material
    order: int
    basis: object
    K: sp.csr_matrix
    M: sp.csr_matrix

    @property
    def n_dofs(self) -> int:
        return int(self.K.shape[0])

    @cached_property
    def component(self) -> NDArray[np.int64]:
        """Direction of each DOF: 0, 1, 2 for x, y, z."""
        comp = np.empty(self.n_dofs, dtype=np.int64)
        every = self.basis.get_dofs(elements=np.arange(self.mesh.n_elements))
        for i, name in enumerate(("u^1", "u^2", "u^3")):
            comp[every.all(name)] = i
        return comp

    @property
    def doflocs(self) -> NDArray[np.float64]:
        """Location of each DOF, (3, n_dofs), m."""
        return self.basis.doflocs

    def node_dofs(self) -> NDArray[np.int64]:
        """DOFs of the mesh vertices, (3, n_nodes): row = direction."""
        return self.basis.nodal_dofs

    def group_dofs(self, name: str) -> NDArray[np.int64]:
        """Every DOF (all directions) on a node group: the group's vertices and, for P2,
        the mid-edge nodes of the mesh faces whose three vertices are in the group."""
        nodes = self.mesh.group(name)
        m = self.basis.mesh
        in_group = np.zeros(m.p.shape[1], dtype=bool)
        in_group[nodes] = True
        facets = np.flatnonzero(np.all(in_group[m.facets], axis=0))
        dofs = [self.basis.get_dofs(nodes=nodes).all()]
        if facets.size:
            dofs.append(self.basis.get_dofs(facets=facets).all())
        return np.unique(np.concatenate(dofs)).astype(np.int64)


def assemble(mesh: FeMesh, material: Material | None = None, order: int = 2) -> FeModel:
    """Stiffness and mass of a tetrahedral mesh (P1 or P2).

    >>> import numpy as np
    >>> from shearer.fe.mesh import FeMesh
    >>> tet = FeMesh(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]),
    ...              np.array([[0, 1, 2, 3]]))
    >>> fe = assemble(tet, order=1)
    >>> round(mass_properties(fe)[0], 6)  # 7800 kg/m^3 x 1/6 m^3
    1300.0
    """
    from skfem import Basis, ElementTetP1, ElementTetP2, ElementVector, MeshTet

    material = material or Material()
    if order not in (1, 2):
        raise ConfigError(f"must be 1 or 2 (got {order})", key="--order")
    if mesh.n_elements == 0:
        raise ConfigError("the mesh has no tetrahedra", file=mesh.origin or None)
    m = MeshTet(np.ascontiguousarray(mesh.points.T), np.ascontiguousarray(mesh.tets.T))
    scalar = ElementTetP2() if order == 2 else ElementTetP1()
    basis = Basis(m, ElementVector(scalar), intorder=1)  # DOF numbering and locations
    K, M = _assemble_blocks(m, scalar, material, order)
    return FeModel(mesh, material, order, basis, K, M)


def _assemble_blocks(m, scalar, material: Material, order: int):
    """K and M from scalar blocks: with G_ab[i, j] = int d_a phi_i d_b phi_j dV,

        K_ab = lam G_ab + mu G_ba + mu delta_ab (G_xx + G_yy + G_zz),
        M_ab = delta_ab rho int phi_i phi_j dV,

    interleaved as scikit-fem numbers a vector DOF (3 x scalar DOF + direction). Six
    scalar gradient forms cost far less than the 3 x 3-tensor vector form (and its
    30 x 30 local pairs for P2); ``tests/fe`` checks the identity with scikit-fem's
    ``linear_elasticity`` to round-off. Quadrature exact for straight-sided tetrahedra:
    order 2 (p - 1) for K, 2 p for M.

    The element contributions of every form share one list of (row, column) pairs, so
    the scalar sparsity pattern and each pair's place in it are found once (one sort);
    each form is then summed into the pattern (``bincount``) and the nine blocks are
    written straight into the CSR arrays of the vector matrix (no sparse additions, no
    Kronecker products; 332k DOFs: 23 s -> see docs/fe.md). K and M come out as CSR
    with int32 indices, sorted, symmetric (so also their own CSC)."""
    from skfem import Basis, BilinearForm
    from skfem.models.elasticity import lame_parameters

    lam, mu = lame_parameters(material.modulus, material.poisson)
    kb = Basis(m, scalar, intorder=max(2 * (order - 1), 1))
    ns = kb.N
    pattern = None
    G = {}
    for a in range(3):
        for b in range(a, 3):
            coo = BilinearForm(lambda u, v, w, a=a, b=b: v.grad[a] * u.grad[b]).coo_data(kb)
            if pattern is None:
                pattern = _Pattern(coo.indices[0], coo.indices[1], ns)
            G[a, b] = pattern.sum(coo.data)
            del coo
    for a in range(3):
        for b in range(a):
            G[a, b] = G[b, a][pattern.transpose]
    trace = G[0, 0] + G[1, 1] + G[2, 2]
    blocks = {}
    for a in range(3):
        for b in range(3):
            blocks[a, b] = lam * G[a, b] + mu * G[b, a]
            if a == b:
                blocks[a, b] += mu * trace
    del G, trace
    K = pattern.vector(blocks)
    del blocks
    mb = Basis(m, scalar, intorder=2 * order)
    rho = material.density
    ms = pattern.sum(BilinearForm(lambda u, v, w: rho * u * v).coo_data(mb).data)
    M = pattern.vector({(a, a): ms for a in range(3)}, diagonal_only=True)
    return K, M


class _Pattern:
    """The scalar sparsity pattern of element pairs ``(rows, cols)`` over ``n`` DOFs:
    sorted unique pairs (CSR order), each element pair's place in it, the place of each
    entry's transpose."""

    def __init__(self, rows, cols, n: int):
        keys = rows.astype(np.int64) * n + cols
        uniq, self.place = np.unique(keys, return_inverse=True)
        del keys
        self.n, self.nnz = n, uniq.size
        self.row = (uniq // n).astype(np.int32)
        self.col = (uniq % n).astype(np.int32)
        self.transpose = np.searchsorted(uniq, self.col.astype(np.int64) * n + self.row)
        self.indptr = np.searchsorted(self.row, np.arange(n + 1)).astype(np.int64)

    def sum(self, data):
        """Element contributions (ordered as the pairs) summed into the pattern."""
        return np.bincount(self.place.ravel(), weights=data, minlength=self.nnz)

    def vector(self, blocks, diagonal_only: bool = False) -> sp.csr_matrix:
        """CSR of the vector matrix: entry (3 i + a, 3 j + b) = ``blocks[a, b]`` at the
        pattern's (i, j) (``diagonal_only``: the blocks a = b only)."""
        nb = 1 if diagonal_only else 3
        length = np.diff(self.indptr)
        start = (nb * 3 * self.indptr[:-1, None]
                 + nb * np.arange(3)[None, :] * length[:, None])  # row 3 i + a
        indptr = np.append(start.ravel(), nb * 3 * self.nnz)
        local = np.arange(self.nnz) - self.indptr[self.row]
        data = np.empty(nb * 3 * self.nnz)
        if nb * 3 * self.nnz + 3 * self.n >= 2 ** 31:
            raise ConfigError("the mesh is too large for 32-bit sparse indices", key="mesh")
        indices = np.empty(nb * 3 * self.nnz, dtype=np.int32)
        for a in range(3):
            base = start[self.row, a] + nb * local
            for k, b in enumerate(range(3) if nb == 3 else (a,)):
                pos = base + k
                data[pos] = blocks[a, b]
                indices[pos] = 3 * self.col + b
        shape = (3 * self.n, 3 * self.n)
        if indptr[-1] < 2 ** 31:
            indptr = indptr.astype(np.int32)
        return sp.csr_matrix((data, indices, indptr), shape=shape)


def mass_properties(fe: FeModel) -> tuple[float, NDArray[np.float64]]:
    """Mass (kg) and centre of gravity (m) of the mesh from the consistent mass matrix:
    ``m = e_x^T M e_x``, ``m c_i = e_x^T M (x_i on the x DOFs)`` (exact for the mesh's
    straight-sided tetrahedra, since P1 and P2 reproduce linear fields)."""
    ex = (fe.component == 0).astype(float)
    Mx = fe.M @ ex
    mass = float(ex @ Mx)
    centre = np.array([float((fe.doflocs[i] * ex) @ Mx) for i in range(3)]) / mass
    return mass, centre


@dataclass(frozen=True)
class StressField:
    """Von Mises stress (Pa) at the quadrature points (ne, nq) and their locations (3, ne, nq)."""

    von_mises: NDArray[np.float64]
    points: NDArray[np.float64]

    def maximum(self) -> tuple[float, NDArray[np.float64]]:
        """The largest von Mises stress (Pa) and where it occurs (m)."""
        i = np.unravel_index(int(np.argmax(self.von_mises)), self.von_mises.shape)
        return float(self.von_mises[i]), self.points[:, i[0], i[1]]


class StressEvaluator:
    """Von Mises stress of displacement fields, at a 4-point rule in each tetrahedron
    (the strain of P2 is linear in an element; its maximum sits on a corner, the rule
    finds it to O(h))."""

    def __init__(self, fe: FeModel):
        from skfem import Basis

        self.fe = fe
        basis = Basis(fe.basis.mesh, fe.basis.elem, intorder=2)
        self.points = basis.mapping.F(basis.X)
        E, nu = fe.material.modulus, fe.material.poisson
        self.lam = E * nu / ((1 + nu) * (1 - 2 * nu))
        self.mu = E / (2 * (1 + nu))
        ne, nq = fe.mesh.n_elements, basis.X.shape[1]
        self.shape = (ne, nq)
        # sparse strain operator: (6 components x ne x nq) rows, one column per DOF
        pairs = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))
        base = np.arange(ne * nq).reshape(ne, nq)
        rows, cols, vals = [], [], []
        for j in range(basis.Nbfun):
            g = basis.basis[j][0].grad  # (3, 3, ne, nq)
            dof = np.broadcast_to(basis.element_dofs[j][:, None], (ne, nq))
            for c, (a, b) in enumerate(pairs):
                v = 0.5 * (g[a, b] + g[b, a])
                nz = v != 0
                rows.append((c * ne * nq + base)[nz])
                cols.append(dof[nz])
                vals.append(v[nz])
        self.G = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows),
                                                       np.concatenate(cols))),
                               shape=(6 * ne * nq, fe.n_dofs))

    def __call__(self, u: NDArray[np.float64]) -> StressField:
        e = (self.G @ u).reshape(6, *self.shape)
        eps = np.empty((3, 3, *self.shape))
        for c, (a, b) in enumerate(((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))):
            eps[a, b] = eps[b, a] = e[c]
        tr = eps[0, 0] + eps[1, 1] + eps[2, 2]
        s = 2 * self.mu * eps
        for i in range(3):
            s[i, i] += self.lam * tr
        vm = np.sqrt(0.5 * ((s[0, 0] - s[1, 1]) ** 2 + (s[1, 1] - s[2, 2]) ** 2
                            + (s[2, 2] - s[0, 0]) ** 2)
                     + 3 * (s[0, 1] ** 2 + s[1, 2] ** 2 + s[0, 2] ** 2))
        return StressField(vm, self.points)


def von_mises(fe: FeModel, u: NDArray[np.float64]) -> StressField:
    """Von Mises stress of one displacement field (``u`` over every DOF, m)."""
    return StressEvaluator(fe)(u)
