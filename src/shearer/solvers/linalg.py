"""Small dense LU factorisation for the compiled kernels.

``numpy.linalg.solve`` inside numba allocates and calls LAPACK on every call, which costs
more than the arithmetic for the 1-20 degree-of-freedom systems of shearer models. These
loops factor in place with partial pivoting (Doolittle, Golub & Van Loan Alg. 3.4.1) and
solve without allocating.

The linear terms of the explicit Runge-Kutta kernels (:mod:`.runge_kutta`) live here too:
the constant C and K as compressed rows of the union of their patterns
(:func:`linear_work`, :func:`linear_terms`), the dense product of a time-varying K
(:func:`dense_sub`) and the solve with constant mass factors (:func:`mass_solve`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .signatures import NO_REFCOUNT

# IEEE-safe subset of fast-math: lets LLVM reassociate and vectorise the dot products but
# keeps NaN/Inf semantics, which the divergence checks rely on.
FAST = {"nsz", "arcp", "contract", "reassoc"}


@njit(cache=True, fastmath=FAST, **NO_REFCOUNT)
def lu_factor(A, piv):
    """Factor ``A`` in place as ``P A = L U``; pivots into ``piv``. Returns 0, or k+1 if
    the k-th pivot is exactly zero (singular matrix)."""
    n = A.shape[0]
    for k in range(n):
        p = k
        amax = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > amax:
                amax = abs(A[i, k])
                p = i
        piv[k] = p
        if amax == 0.0:
            return k + 1
        if p != k:
            for j in range(n):
                tmp = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = tmp
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            A[i, k] *= inv
            lik = A[i, k]
            if lik != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= lik * A[k, j]
    return 0


@njit(cache=True, fastmath=FAST, **NO_REFCOUNT)
def lu_solve(LU, piv, b):
    """Solve in place ``A x = b`` with the factors of :func:`lu_factor`; ``b`` becomes x."""
    n = LU.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(n):
        s = b[i]
        for j in range(i):
            if LU[i, j] != 0.0:  # also keeps a NaN in one unknown from spreading
                s -= LU[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            if LU[i, j] != 0.0:
                s -= LU[i, j] * b[j]
        b[i] = s / LU[i, i]


@njit(cache=True, fastmath=FAST, **NO_REFCOUNT)
def matvec(A, x, out):
    """``out = A @ x`` without allocation."""
    n = A.shape[0]
    m = A.shape[1]
    for i in range(n):
        s = 0.0
        for j in range(m):
            s += A[i, j] * x[j]
        out[i] = s


@njit(cache=True, **NO_REFCOUNT)
def linear_terms(lw, q, v, F, f, out, div):  # pragma: no cover - compiled
    """``out = [v, F - C v - f - K q]`` with the constant C and K in one pass over the
    union of their patterns (``lw[4:8]``): the two sums kept apart, each over its own
    nonzero entries in row order plus exact zeros, so the numbers are those of two
    separate products. ``div`` != 0: the accelerations divided by the diagonal mass
    ``lw[8]`` in the same pass (the numbers of :func:`mass_solve`).

    The compressed-row indices are unsigned (:func:`linear_work`): numba tests a signed
    index for a negative value (wrap-around) at every access, which cost half the time of
    these products (gear train and chain, 2026-12-15)."""
    n = F.shape[0]
    Up, Ui, Uc, Uk = lw[4], lw[5], lw[6], lw[7]
    md = lw[8]
    for i in range(n):
        sc = 0.0
        sk = 0.0
        for r in range(Up[i], Up[i + 1]):
            j = Ui[r]
            sc += Uc[r] * v[j]
            sk += Uk[r] * q[j]
        out[i] = v[i]
        a = F[i] - sc - f[i]
        a -= sk
        out[n + i] = a / md[i] if div != 0 else a


@njit(cache=True, **NO_REFCOUNT)
def dense_sub(A, x, acc):  # pragma: no cover - compiled
    """``acc -= A x`` over the nonzero entries in row order: the same sums as
    :func:`linear_terms` for the same matrix (a constant K given as a stiffness function
    gives the constant path's numbers bit for bit)."""
    for i in range(A.shape[0]):
        s = 0.0
        for j in range(A.shape[1]):
            if A[i, j] != 0.0:
                s += A[i, j] * x[j]
        acc[i] -= s


@njit(cache=True, **NO_REFCOUNT)
def mass_solve(Mlu, piv, diag, b):  # pragma: no cover - compiled
    """Solve with the constant mass factors; a diagonal mass (``diag`` != 0) by the
    divisions that :func:`lu_solve` reduces to (the same numbers)."""
    if diag != 0:
        for i in range(b.shape[0]):
            b[i] = b[i] / Mlu[i, i]
    else:
        lu_solve(Mlu, piv, b)


@njit(cache=True)
def csr_rows(A):  # pragma: no cover - compiled
    """Compressed rows (ptr, idx, val) of the nonzero entries of ``A``; ptr and idx
    unsigned (no wrap-around test when they index, :func:`linear_terms`)."""
    n = A.shape[0]
    ptr = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        c = 0
        for j in range(A.shape[1]):
            if A[i, j] != 0.0:
                c += 1
        ptr[i + 1] = ptr[i] + c
    idx = np.zeros(ptr[n], dtype=np.int64)
    val = np.zeros(ptr[n])
    r = 0
    for i in range(n):
        for j in range(A.shape[1]):
            if A[i, j] != 0.0:
                idx[r] = j
                val[r] = A[i, j]
                r += 1
    return ptr.astype(np.uint64), idx.astype(np.uint64), val


@njit(cache=True)
def linear_work(mode, Mlu, piv, C, K):  # pragma: no cover - compiled
    """``lw`` of :func:`.runge_kutta._deriv`: C as compressed rows (beside a time-varying
    K), whether the mass factors are diagonal (no pivoting, no off-diagonal entry), and the union of
    the patterns of C and K with both values (:func:`linear_terms`: the products skip the
    zero entries; the chain model's are all zero, a gear train's meshes couple few
    DOFs), and the diagonal of the mass factors as its own vector (``lw[8]``)."""
    n = Mlu.shape[0]
    diag = 1
    for i in range(n):
        if piv[i] != i:
            diag = 0
        for j in range(n):
            if i != j and Mlu[i, j] != 0.0:
                diag = 0
    if mode != 1:
        C = np.zeros((1, 1))
        K = np.zeros((1, 1))
    Cp, Ci, Cv = csr_rows(C)
    both = np.zeros_like(C)
    for i in range(C.shape[0]):
        for j in range(C.shape[1]):
            if C[i, j] != 0.0 or K[i, j] != 0.0:
                both[i, j] = 1.0
    Up, Ui, _ = csr_rows(both)
    Uc = np.zeros(Ui.shape[0])
    Uk = np.zeros(Ui.shape[0])
    for i in range(C.shape[0]):
        for r in range(Up[i], Up[i + 1]):
            Uc[r] = C[i, Ui[r]]
            Uk[r] = K[i, Ui[r]]
    md = np.zeros(n)
    for i in range(n):
        md[i] = Mlu[i, i]
    return Cp, Ci, Cv, diag, Up, Ui, Uc, Uk, md



def lu_factor_np(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Python-side convenience: factors of a copy of ``A`` (raises on a singular matrix)."""
    LU = np.ascontiguousarray(A, dtype=np.float64).copy()
    piv = np.zeros(LU.shape[0], dtype=np.int64)
    info = lu_factor(LU, piv)
    if info:
        raise np.linalg.LinAlgError(f"matrix is singular (zero pivot at row {info - 1})")
    return LU, piv
