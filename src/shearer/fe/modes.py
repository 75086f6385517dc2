"""Natural frequencies and mode shapes by shift-invert Lanczos.

``K phi = omega^2 M phi`` (004 Section 4.3.2) for the first ``n`` modes by Lanczos on
the shift-inverted operator ``(K - sigma M)^-1 M``, which needs one sparse factorisation
of ``K - sigma M``. The shift ``sigma = -(2 pi f_shift)^2`` lies below zero, so
``K - sigma M`` is positive definite even for a free-free solid (six zero eigenvalues)
and a Cholesky factor exists. The best factoriser available runs and the result says
which: CHOLMOD (scikit-sparse, supernodal Cholesky, nested-dissection ordering), else MKL
PARDISO (pypardiso), else SuperLU (scipy, for small meshes).

Two Lanczos drivers:

* ``block`` (default with CHOLMOD): block Lanczos with full reorthogonalisation on the
  symmetric operator ``C = L^-1 (P M P^T) L^-T`` (``P A P^T = L L^T``; ``C`` has the
  eigenvalues ``mu = 1 / (omega^2 - sigma)`` and the eigenvectors ``z = L^T P phi``), a
  block of ``b`` vectors per step, Rayleigh-Ritz on the projected block-tridiagonal
  matrix, stop when every wanted Ritz pair's residual ``|C z - mu z| / mu`` is below
  ``tol``. A triangular solve with ``b`` right-hand sides reads the factor once for all
  of them: on the 168k-DOF housing (2 cores) 8 right-hand sides cost 2x one, so 30 modes
  take 17 block solves instead of ARPACK's 78-94 single ones (docs/fe.md);
* ``arpack``: :func:`scipy.sparse.linalg.eigsh` in shift-invert mode (``OPinv`` the
  factor's solve; any factoriser), also the fallback where the block driver's basis
  limit is reached.

Rigid-body modes come out at ``omega^2`` of round-off size; a mode with
``omega^2 < RIGID_TOL * median(diag K / diag M)`` is reported as rigid at 0 Hz.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..errors import ConfigError

FACTORISERS = ("cholmod", "pardiso", "superlu")
LANCZOS_TOL = 1e-9
"""Relative residual ``|C z - mu z| / mu`` of each shift-inverted eigenpair at which the
Lanczos iteration stops (assumed: the eigenvalue's relative error is about its square,
far below the mesh's discretisation error; the mode shapes to about 1e-9 of the gap)."""
RIGID_TOL = 1e-9
"""omega^2 below this fraction of the mesh's diagonal ratio diag K / diag M (about the
square of its highest frequency) is a rigid-body mode (assumed: round-off of the shifted
factorisation is below 1e-11 of it; the first elastic mode of a practical mesh above 1e-6)."""


def available_factorisers() -> tuple[str, ...]:
    """The factorisers that import here, best first."""
    out = []
    try:
        from sksparse.cholmod import cholesky  # noqa: F401

        out.append("cholmod")
    except Exception:  # ImportError, or an OSError from a missing libcholmod
        pass
    try:
        import pypardiso  # noqa: F401

        out.append("pardiso")
    except Exception:
        pass
    out.append("superlu")
    return tuple(out)


def factorise(A: sp.spmatrix, which: str = "auto"):
    """``(solve, name)``: a solver of ``A x = b`` for a symmetric positive definite ``A``."""
    have = available_factorisers()
    if which == "auto":
        which = have[0]
    if which not in FACTORISERS:
        raise ConfigError(f"unknown factoriser {which!r} (one of {', '.join(FACTORISERS)}, "
                          f"auto)", key="--factoriser")
    if which not in have:
        raise ConfigError(f"factoriser {which!r} is not installed here (available: "
                          f"{', '.join(have)})", key="--factoriser")
    if which == "cholmod":
        from sksparse.cholmod import cholesky

        A = A if sp.isspmatrix_csc(A) or isinstance(A, sp.csc_array) else A.tocsc()
        try:  # nested dissection: less fill and one ordering instead of AMD + METIS
            factor = cholesky(A, mode="supernodal", ordering_method="nesdis")
        except Exception:  # a CHOLMOD built without its partition module
            factor = cholesky(A, mode="supernodal")
        return factor, which
    if which == "pardiso":
        import pypardiso

        solver = pypardiso.PyPardisoSolver(mtype=2)  # real symmetric positive definite
        upper = sp.triu(A, format="csr")
        solver.factorize(upper)

        def solve(b):
            return solver.solve(upper, np.ascontiguousarray(b))

        return solve, which
    from scipy.sparse.linalg import splu

    lu = splu(sp.csc_matrix(A))
    return lu.solve, which


@dataclass(frozen=True, eq=False)
class Modes:
    """Modes of a reduced system: ``omega2`` (rad^2/s^2), mass-normalised ``shapes``
    (n_dofs, n) over the reduced DOFs, the rigid-body flags, the factoriser that ran and
    the wall time of the factorisation and of the Lanczos iteration."""

    omega2: NDArray[np.float64]
    shapes: NDArray[np.float64]
    rigid: NDArray[np.bool_]
    factoriser: str
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def frequencies(self) -> NDArray[np.float64]:
        """Natural frequencies, Hz (rigid-body modes at exactly 0)."""
        f = np.sqrt(np.abs(self.omega2)) / (2 * np.pi)
        return np.where(self.rigid, 0.0, f)

    @property
    def omega(self) -> NDArray[np.float64]:
        return 2 * np.pi * self.frequencies

    @property
    def elastic(self) -> NDArray[np.int64]:
        """Indices of the elastic (non-rigid) modes."""
        return np.flatnonzero(~self.rigid)

    def data(self):
        """``xarray.Dataset`` with ``frequency`` (Hz) and ``rigid`` per mode."""
        import xarray as xr

        mode = np.arange(1, self.omega2.size + 1)
        return xr.Dataset(
            {"frequency": ("mode", self.frequencies, {"units": "Hz",
                                                      "long_name": "natural frequency"}),
             "rigid": ("mode", self.rigid, {"long_name": "rigid-body mode (0 Hz)"})},
            coords={"mode": mode}, attrs={"factoriser": self.factoriser})

    def table(self):
        """``pandas.DataFrame``: mode, frequency_hz, kind (``rigid`` or ``elastic``)."""
        import pandas as pd

        return pd.DataFrame({"mode": np.arange(1, self.omega2.size + 1),
                             "frequency_hz": self.frequencies,
                             "kind": np.where(self.rigid, "rigid", "elastic")})


def solve_modes(K: sp.spmatrix, M: sp.spmatrix, n: int = 30, shift_hz: float = 1.0,
                factoriser: str = "auto", dense_below: int = 0, method: str = "auto",
                tol: float = LANCZOS_TOL, block: int | None = None) -> Modes:
    """The ``n`` lowest modes of ``K phi = omega^2 M phi`` (``n`` counts rigid modes).

    ``method``: ``block`` (block Lanczos, CHOLMOD only), ``arpack`` (eigsh, any
    factoriser) or ``auto`` (block where CHOLMOD runs); ``tol``: relative residual of
    the shift-inverted eigenpairs; ``block``: vectors per Lanczos step (default
    :func:`block_size`). ``dense_below``: systems with fewer DOFs are solved densely
    (all modes, LAPACK), the reference for the small meshes of the tests.

    >>> import scipy.sparse as sp
    >>> K = sp.diags([2.0, -1.0, -1.0], [0, -1, 1], shape=(50, 50)).tocsr()
    >>> modes = solve_modes(K, sp.identity(50, format="csr"), n=3)
    >>> bool(abs(modes.omega2[0] - 2 * (1 - np.cos(np.pi / 51))) < 1e-12)
    True
    """
    N = K.shape[0]
    if not 1 <= n:
        raise ConfigError(f"must be at least 1 (got {n})", key="--modes")
    if method not in ("auto", "block", "arpack"):
        raise ConfigError(f"must be auto, block or arpack (got {method!r})", key="method")
    scale = float(np.median(K.diagonal() / np.maximum(M.diagonal(), 1e-300)))
    t0, c0 = time.perf_counter(), time.process_time()
    info: dict[str, float] = {}
    if N <= max(dense_below, n + 1):
        from scipy.linalg import eigh

        w, v = eigh(K.toarray(), M.toarray())
        w, v = w[:n], v[:, :n]
        name, t1, c1 = "lapack (dense)", time.perf_counter(), time.process_time()
    else:
        sigma = -(2 * np.pi * shift_hz) ** 2
        A = (K - sigma * M).tocsc()
        solve, name = factorise(A, factoriser)
        del A
        t1, c1 = time.perf_counter(), time.process_time()
        # one BLAS thread while the Lanczos loop (numpy's OpenBLAS) and the factor's
        # solves (the system BLAS of CHOLMOD) alternate: two pools of spinning threads
        # on the same cores made the iteration 3.7x slower (90k DOFs, 2 cores; docs/fe.md)
        from threadpoolctl import threadpool_limits

        b = block or block_size(n)
        use_block = method == "block" or (method == "auto" and name == "cholmod")
        if use_block and name != "cholmod":
            raise ConfigError(f"the block Lanczos driver needs CHOLMOD's triangular "
                              f"solves (factoriser here: {name}); use method='arpack'",
                              key="method")
        out = None
        with threadpool_limits(limits=1, user_api="blas"):
            if use_block and N > 2 * (n + 2 * b):
                out = block_lanczos(solve, M, n, sigma, b, tol)
            if out is None:
                w, v, info = _arpack(K, M, solve, n, sigma, tol)
                name = name if not use_block else f"{name} (arpack)"
            else:
                w, v, info = out
    if info.get("method") == "block":
        v, w = _rayleigh_ritz(K, M, v)
    else:
        v /= np.sqrt(np.einsum("ij,ij->j", v, M @ v))
    order = np.argsort(w)
    w, v = w[order], v[:, order]
    t2, c2 = time.perf_counter(), time.process_time()
    rigid = w < RIGID_TOL * scale
    return Modes(w, v, rigid, name, {"factorisation_s": t1 - t0, "lanczos_s": t2 - t1,
                                     "factorisation_cpu_s": c1 - c0,
                                     "lanczos_cpu_s": c2 - c1} | info)


def _rayleigh_ritz(K, M, X):
    """Rayleigh-Ritz of ``(K, M)`` on the span of ``X``: exactly M-orthonormal shapes and
    ``omega^2`` to the square of their error (``sigma + 1/mu`` loses digits where ``mu``
    spans many decades, as rigid against elastic modes of a free-free solid: ~1e7)."""
    from scipy.linalg import eigh

    Kx, Mx = X.T @ (K @ X), X.T @ (M @ X)
    w, Y = eigh(0.5 * (Kx + Kx.T), 0.5 * (Mx + Mx.T))
    return X @ Y, w


def block_size(n: int) -> int:
    """Vectors per block Lanczos step for ``n`` modes: ``n / 4`` within 8..16 (assumed:
    at least 8 so that the six-fold rigid-body eigenvalue of a free-free solid and the
    multiple eigenvalues of symmetric parts are found; 16 at most, where a wider block
    costs more in reorthogonalisation than it saves in solves; 168k DOFs, 30 modes:
    b = 4, 8, 12, 16 took 27, 17, 15, 13 block solves)."""
    return int(min(16, max(8, -(-n // 4))))


def _arpack(K, M, solve, n, sigma, tol):
    from scipy.sparse.linalg import LinearOperator, eigsh

    N = K.shape[0]
    calls = [0]

    def mv(x):
        calls[0] += 1
        return solve(x)

    op = LinearOperator((N, N), matvec=mv, dtype=float)
    v0 = np.random.default_rng(0).standard_normal(N)
    w, v = eigsh(K, k=n, M=M, sigma=sigma, which="LM", OPinv=op, v0=v0, tol=tol)
    return w, v, {"solves": calls[0], "method": "arpack"}


def block_lanczos(factor, M: sp.spmatrix, n: int, sigma: float, b: int,
                  tol: float = LANCZOS_TOL, max_basis: int | None = None):
    """``(omega2, shapes, info)`` of the ``n`` lowest modes by block Lanczos on
    ``C = L^-1 P M P^T L^-T`` (CHOLMOD factor ``P (K - sigma M) P^T = L L^T``), or None
    where ``max_basis`` vectors (default ``10 n + 20 b``) do not converge.

    Block Lanczos with full (twice) reorthogonalisation: ``C V_k = V H_k + V_k+1 R_k``,
    ``H = V^T C V`` symmetric; Ritz pairs ``(mu, V y)`` of ``H``; the residual of a pair
    is ``|R_k y_k|`` (``y_k``: the rows of the last block). ``omega^2 = sigma + 1/mu``,
    ``phi = P^T L^-T V y``."""
    N = M.shape[0]
    m_max = int(min(N - b, max_basis or 10 * n + 20 * b))
    perm = np.asarray(factor.P())
    Mp = M[perm][:, perm].tocsr()

    def apply_c(Z):
        return factor.solve_L(Mp @ factor.solve_Lt(Z, use_LDLt_decomposition=False),
                              use_LDLt_decomposition=False)

    V = np.empty((m_max + b, N))  # rows: basis vectors (contiguous blocks)
    H = np.zeros((m_max + b, m_max + b))
    Q = _orthonormal(np.random.default_rng(0).standard_normal((b, N)), V[:0])[0]
    m, solves = 0, 0
    while True:
        bk = Q.shape[0]
        V[m:m + bk] = Q
        cur = slice(m, m + bk)
        m += bk
        Y = np.ascontiguousarray(apply_c(np.ascontiguousarray(Q.T)).T)
        solves += 1
        Q, C, R = _orthonormal(Y, V[:m])
        H[:m, cur] = C
        H[m:m + R.shape[0], cur] = R
        if m >= n + b or m + Q.shape[0] > m_max:
            Hm = 0.5 * (H[:m, :m] + H[:m, :m].T)
            mu, Yr = np.linalg.eigh(Hm)
            mu, Yr = mu[::-1][:n], Yr[:, ::-1][:, :n]
            res = np.linalg.norm(R @ Yr[cur], axis=0) / np.abs(mu)
            if mu.size == n and res.max() < tol:
                break
            if m + Q.shape[0] > m_max or Q.shape[0] == 0:
                return None
    Z = V[:m].T @ Yr  # (N, n)
    del V
    X = np.empty_like(Z)
    X[perm] = factor.solve_Lt(Z, use_LDLt_decomposition=False)
    return sigma + 1.0 / mu, X, {"solves": solves, "basis": m, "block": b,
                                 "residual": float(res.max()), "method": "block"}


def _orthonormal(Y, V):
    """``(Q, C, R)`` with ``Y = C^T V + R^T Q`` (rows are vectors): classical
    Gram-Schmidt against the orthonormal rows ``V``, twice, then ``Q`` orthonormal by a
    Householder QR with column pivoting (stable where the block's vectors differ in size
    by many orders, as after the rigid-body modes of a free-free solid; a Gram-matrix
    factorisation would square that spread); a block vector whose pivot falls below
    1e-13 of the largest is dependent and dropped."""
    from scipy.linalg import qr

    C = np.zeros((V.shape[0], Y.shape[0]))
    for _ in range(2):
        if V.shape[0]:
            c = V @ Y.T
            Y -= c.T @ V
            C += c
    q, r, piv = qr(Y.T, mode="economic", pivoting=True)
    d = np.abs(np.diag(r))
    keep = d > 1e-13 * max(float(d[0]) if d.size else 0.0, 1e-300)
    R = np.empty_like(r)
    R[:, piv] = r  # Y^T = q r P^T
    return np.ascontiguousarray(q[:, keep].T), C, R[keep]
