"""Closed-form references for the FE verification: cantilever bending frequencies.

Euler-Bernoulli: ``f_k = (beta_k L)^2 / (2 pi L^2) sqrt(E I / (rho A))`` with
``cos(bL) cosh(bL) = -1`` (beta_1 L = 1.8751).

Timoshenko (shear deformation and rotary inertia): the clamped-free frequency equation of
Huang (1961, J. Appl. Mech. 28), as written by Han, Benaroya & Wei (1999, J. Sound Vib.
225(5)) (reconstructed here from those definitions; it reduces to Euler-Bernoulli's
``1 + cos cosh = 0`` as r, s -> 0, which the doctest checks):
with ``b^2 = rho A L^4 omega^2 / (E I)``, ``r^2 = I / (A L^2)``, ``s^2 = E I / (kappa A G
L^2)``,

    2 + [b^2 (r^2 - s^2)^2 + 2] cosh(b alpha) cos(b beta)
      - b (r^2 + s^2) / sqrt(1 - b^2 r^2 s^2) sinh(b alpha) sin(b beta) = 0,

    alpha, beta = (1/sqrt 2) [ -/+ (r^2 + s^2) + sqrt((r^2 - s^2)^2 + 4 / b^2) ]^(1/2),

valid below the second spectrum (``b^2 r^2 s^2 < 1``); it tends to Euler-Bernoulli as
``r, s -> 0``. Shear coefficient of a rectangle ``kappa = 10 (1 + nu) / (12 + 11 nu)``
(Cowper 1966).
"""

from __future__ import annotations

import math

from scipy.optimize import brentq


def _eb_root(k: int) -> float:
    f = lambda x: math.cos(x) * math.cosh(x) + 1.0  # noqa: E731
    guess = (k - 0.5) * math.pi
    return brentq(f, guess - 0.5 * math.pi + 1e-9 if k > 1 else 1.0, guess + 0.5)


def euler_bernoulli_cantilever(E: float, rho: float, L: float, area: float,
                               inertia: float, k: int = 1) -> float:
    """k-th bending frequency (Hz) of a clamped-free Euler-Bernoulli beam.

    >>> round(_eb_root(1), 6)
    1.875104
    """
    bl = _eb_root(k)
    return bl ** 2 / (2 * math.pi * L ** 2) * math.sqrt(E * inertia / (rho * area))


def cowper_rectangle(nu: float) -> float:
    """Shear coefficient of a rectangular section (Cowper 1966)."""
    return 10 * (1 + nu) / (12 + 11 * nu)


def timoshenko_cantilever(E: float, nu: float, rho: float, L: float, area: float,
                          inertia: float, kappa: float | None = None) -> float:
    """First bending frequency (Hz) of a clamped-free Timoshenko beam (module docstring).

    >>> fe = euler_bernoulli_cantilever(2e11, 7800, 10.0, 1e-4, 1e-9)
    >>> ft = timoshenko_cantilever(2e11, 0.3, 7800, 10.0, 1e-4, 1e-9)
    >>> bool(0 < 1 - ft / fe < 1e-6)  # slender: Euler-Bernoulli
    True
    """
    G = E / (2 * (1 + nu))
    kappa = cowper_rectangle(nu) if kappa is None else kappa
    r2 = inertia / (area * L ** 2)
    s2 = E * inertia / (kappa * area * G * L ** 2)

    def eq(b: float) -> float:
        root = math.sqrt((r2 - s2) ** 2 + 4 / b ** 2)
        alpha = math.sqrt(max(-(r2 + s2) + root, 0.0) / 2)
        beta = math.sqrt(((r2 + s2) + root) / 2)
        return (2 + (b ** 2 * (r2 - s2) ** 2 + 2) * math.cosh(b * alpha) * math.cos(b * beta)
                - b * (r2 + s2) / math.sqrt(1 - b ** 2 * r2 * s2)
                * math.sinh(b * alpha) * math.sin(b * beta))

    b_eb = _eb_root(1) ** 2
    b = brentq(eq, 0.5 * b_eb, b_eb * (1 + 1e-12))
    omega = b * math.sqrt(E * inertia / (rho * area * L ** 4))
    return omega / (2 * math.pi)


def observed_order(h, f):
    """Observed convergence order and Richardson extrapolation from three meshes.

    ``h``: three element sizes (any ratios), ``f``: the quantity on each, shape (3, ...)
    (e.g. several frequencies per mesh). With ``f_i = f* + C h_i^p`` (Richardson;
    Roache 1998, Verification and Validation in Computational Science and Engineering,
    generalised to unequal ratios) ``p`` solves

        (f_1 - f_2) / (f_2 - f_3) = (h_1^p - h_2^p) / (h_2^p - h_3^p),

    and ``f* = f_3 - (f_2 - f_3) h_3^p / (h_2^p - h_3^p)``. Returns ``(p, f*)``; ``p`` is
    NaN where the differences change sign (no monotone convergence) or no root lies in
    0.05 .. 20.

    >>> import numpy as np
    >>> p, fs = observed_order([0.4, 0.2, 0.1], 3.0 + 0.5 * np.array([0.4, 0.2, 0.1]) ** 4)
    >>> round(float(p), 9), round(float(fs), 9)
    (4.0, 3.0)
    """
    import numpy as np

    h = np.asarray(h, dtype=float)
    f = np.asarray(f, dtype=float)
    if h.shape != (3,) or f.shape[0] != 3 or not (h[0] > h[1] > h[2] > 0):
        raise ValueError("observed_order needs three decreasing sizes and (3, ...) values")
    d12, d23 = f[0] - f[1], f[1] - f[2]
    flat_p = np.full(np.shape(d12), np.nan).ravel()
    flat_s = np.full(flat_p.shape, np.nan)
    for k, (a, b) in enumerate(zip(np.ravel(d12), np.ravel(d23), strict=True)):
        if a * b <= 0:
            continue
        ratio = a / b

        def g(p, ratio=ratio):
            return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - ratio

        lo, hi = 0.05, 20.0
        if g(lo) * g(hi) > 0:
            continue
        p = brentq(g, lo, hi, xtol=1e-12)
        flat_p[k] = p
        flat_s[k] = np.ravel(f[2])[k] - b * h[2] ** p / (h[1] ** p - h[2] ** p)
    shape = np.shape(d12)
    return flat_p.reshape(shape), flat_s.reshape(shape)
