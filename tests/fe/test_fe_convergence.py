"""Observed order of mesh convergence against theory, and the block Lanczos driver
against ARPACK.

A bar 0.4 m x 50 mm x 50 mm on rollers along its four long faces (each face fixed in its
normal direction only) with free ends: its modes are plane waves along the bar with
smooth eigenfunctions ``u_x = cos(k pi x / L)`` and the exact frequencies
``f_k = k c_p / (2 L)``, ``c_p = sqrt((lam + 2 mu) / rho)`` (laterally constrained
strain). Smooth eigenfunctions give P_p eigenvalues (and frequencies) an error of order
``h^(2p)``: 4 for P2, 2 for P1. Observed at writing (meshes 4, 8, 16 along for P2;
8, 16, 32 for P1; first three elastic modes): P2 4.15, 4.09, 3.98; P1 2.04, 2.04, 2.05.
"""

import math

import numpy as np
import pytest

from shearer.fe.config import Material
from shearer.fe.couplings import reduce
from shearer.fe.elasticity import assemble
from shearer.fe.modes import solve_modes
from shearer.fe.reference import observed_order

L, B = 0.4, 0.05
STEEL = Material()


def _rod_frequencies(box, n, order, k=3):
    fe = assemble(box(L, B, B, n, 1, 1, groups=False), STEEL, order)
    rollers = [("y=0", ("y",)), (f"y={B}", ("y",)), ("z=0", ("z",)), (f"z={B}", ("z",))]
    red = reduce(fe, fix=rollers)
    modes = solve_modes(red.K, red.M, n=k + 1)
    assert modes.rigid.tolist() == [True] + [False] * k  # the axial translation
    return modes.frequencies[1:]


def _exact(k=3):
    E, nu, rho = STEEL.modulus, STEEL.poisson, STEEL.density
    lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))
    return np.arange(1, k + 1) * math.sqrt((lam + 2 * mu) / rho) / (2 * L)


@pytest.mark.parametrize(("order", "levels", "expected", "tol"),
                         [(2, (4, 8, 16), 4.0, 0.4), (1, (8, 16, 32), 2.0, 0.2)])
def test_observed_order_is_the_theoretical_one(box, order, levels, expected, tol):
    f = np.array([_rod_frequencies(box, n, order) for n in levels])
    exact = _exact()
    assert np.all(f > exact)  # a conforming displacement FE is stiff
    assert np.all(np.diff(f, axis=0) < 0)  # monotone from above
    p, extrapolated = observed_order([L / n for n in levels], f)
    assert np.all(np.abs(p - expected) < tol)
    # Richardson's extrapolation is closer to the closed form than the finest mesh
    assert np.all(np.abs(extrapolated / exact - 1) < np.abs(f[-1] / exact - 1))


def test_observed_order_of_a_power_law_and_of_no_convergence():
    h = np.array([0.3, 0.2, 0.12])
    f = 7.0 + np.outer(h ** 1.5, [1.0, -2.0])  # from above and from below
    p, fs = observed_order(h, f)
    np.testing.assert_allclose(p, 1.5, rtol=1e-9)
    np.testing.assert_allclose(fs, 7.0, rtol=1e-12)
    p, _ = observed_order(h, np.array([1.0, 0.9, 0.95]))  # oscillating: no order
    assert np.isnan(p)


def test_block_lanczos_equals_arpack_free_free(box):
    """Free-free bar: six rigid-body modes (a six-fold eigenvalue) and the elastic ones;
    block Lanczos (CHOLMOD) and ARPACK give the frequencies of the dense solution (block:
    Rayleigh quotients, 3e-13 at writing; ARPACK 1e-9 at its tol) and the same shapes."""
    from shearer.fe.modes import available_factorisers

    if "cholmod" not in available_factorisers():
        pytest.skip("CHOLMOD (scikit-sparse) is not installed here")
    fe = assemble(box(0.4, 0.1, 0.07, 4, 2, 2, groups=False), STEEL, 2)  # 675 DOFs
    blk = solve_modes(fe.K, fe.M, n=16, method="block")
    arp = solve_modes(fe.K, fe.M, n=16, method="arpack")
    assert blk.timings["method"] == "block" and arp.timings["method"] == "arpack"
    assert blk.rigid.sum() == 6 and arp.rigid.sum() == 6
    dense = solve_modes(fe.K, fe.M, n=16, dense_below=10 ** 6).frequencies
    np.testing.assert_allclose(blk.frequencies[6:], dense[6:], rtol=1e-11)
    np.testing.assert_allclose(arp.frequencies[6:], dense[6:], rtol=1e-8)
    # elastic shapes agree up to sign (M-normalised), rigid subspaces span the same space
    e = blk.elastic
    dots = np.einsum("ij,ij->j", blk.shapes[:, e], fe.M @ arp.shapes[:, e])
    np.testing.assert_allclose(np.abs(dots), 1.0, atol=1e-7)
    r = ~blk.rigid
    cross = blk.shapes[:, ~r].T @ (fe.M @ arp.shapes[:, ~r])
    np.testing.assert_allclose(np.linalg.svd(cross, compute_uv=False), 1.0, atol=1e-8)
    # mass-orthonormal and K-diagonal
    X = blk.shapes
    np.testing.assert_allclose(X.T @ (fe.M @ X), np.eye(16), atol=1e-10)
    KX = X.T @ (fe.K @ X)
    assert np.abs(KX - np.diag(blk.omega2)).max() < 1e-8 * blk.omega2.max()


def test_refined_mesh_keeps_domain_and_groups(box):
    from shearer.fe.mesh import refine_mesh

    coarse = box(L, B, B, 2, 1, 1)
    fine = refine_mesh(coarse)
    assert fine.n_elements == 8 * coarse.n_elements
    assert abs(fine.volume() / (L * B * B) - 1) < 1e-12  # oriented, the same box
    root = fine.points[fine.group("root")]
    assert np.all(root[:, 0] == 0.0) and len(root) == 9  # the 3 x 3 nodes of the face
    assert np.flatnonzero(fine.points[:, 0] == 0.0).size == 9


def test_nested_refinement_gives_the_theoretical_order(box):
    """The rod on rollers, P2, on nested meshes: a structured mesh refined uniformly once,
    twice and three times (h, h/2, h/4 with the same element shapes; the structured
    mesh itself has other shapes, so it is not one of the three): order 4 (observed at
    writing 3.88, 3.78 for the first two modes, from below)."""
    from shearer.fe.mesh import refine_mesh

    mesh, f = refine_mesh(box(L, B, B, 2, 1, 1, groups=False)), []
    rollers = [("y=0", ("y",)), (f"y={B}", ("y",)), ("z=0", ("z",)), (f"z={B}", ("z",))]
    for _ in range(3):
        fe = assemble(mesh, STEEL, 2)
        f.append(solve_modes(*_kr(reduce(fe, fix=rollers)), n=3).frequencies[1:])
        mesh = refine_mesh(mesh)
    p, _ = observed_order([1.0, 0.5, 0.25], np.array(f))
    assert np.all(np.abs(p - 4.0) < 0.4)


def _kr(red):
    return red.K, red.M
