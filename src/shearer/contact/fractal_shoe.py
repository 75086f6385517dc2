"""Tangential stiffness of the sliding shoe on the conveyor middle trough (fractal contact).

Paper ``000_c1c659a3fc205515.txt``, section "Tangential rigidity of coupling between
sliding shoe and middle trough", 000 Eq. (4)-(6): GW/CEB asperity contact, Majumdar-Bhushan
(MB) fractal size distribution of the contact spots and the partial-slip (Mindlin)
tangential law of Li et al. (the paper's ref. 22). Front shoe ``k_qpx`` (000 Eq. (4), loads
``P_iqp``, ``P_nap``) and rear shoe ``k_hpx`` (000 Eq. (5), loads ``P_thp``, ``P_nhp``) are the
same law with different loads; one function serves both.

000 Eq. (4) as printed and implemented (``q = P_t / (mu P_n)``)::

    k = (3/(4 pi))^(1/3) * 4D/(1-D) * G_s P_t/(mu P_n) * (P_n/(E_pz A_pz))
        / (1 - (1 - q)^(2/3))
        * psi^(1 - D/2) * G^((1-D)/3) * a_max^(D/2) * (a_pz^((1-D)/3) - a_muc^((1-D)/3))

    E_pz = ((1 - nu_p^2)/E_p + (1 - nu_z^2)/E_z)^-1                       (000 Eq. (6))

Decisions and checks:

* **Implemented as printed.** The formula is dimensionally consistent: the fractal factor
  ``G^((1-D)/3) a_max^(D/2) a^((1-D)/3)`` is a length (m^((1-D)/3 + D + 2(1-D)/3) = m),
  ``P_n/(E_pz A_pz)`` is dimensionless, so ``k`` is G_s times a length, N/m. The
  parentheses around ``P_n/(E_pz A_pz)`` suggest that an exponent may have been lost in
  the copy; we use exponent 1 as printed (then ``k`` is proportional to ``P_n`` at a
  fixed slip ratio q).
* **Sign.** ``4D/(1-D) < 0`` for 1 < D < 2 and ``a^((1-D)/3)`` decreases with a, so
  ``k > 0`` exactly when ``a_pz > a_muc``: the bracket is the elastic range of spot sizes
  (spots larger than the MB critical area ``a_muc`` deform elastically; the law considers
  only elastic deformation). ``a_pz <= a_muc`` (all spots plastic) raises
  :class:`~shearer.errors.ConfigError`. In the underlying integral over the spot-size
  distribution the upper limit is the largest spot, so ``a_pz = a_max`` is the natural
  choice (:func:`shoe_parameters_for_load` uses it); both are kept as parameters.
* **The slip factor** ``P_t/(mu P_n) / (1 - (1 - q)^(2/3))`` is Mindlin's secant
  (force / displacement) law of a Hertz contact under partial slip,
  ``delta_t = 3 mu P/(16 G* r) (1 - (1 - q)^(2/3))``:

  - ``P_t -> 0``: ``P_t / (1 - (1 - P_t/(mu P_n))^(2/3)) -> 3 mu P_n / 2`` (expand
    ``(1-q)^(2/3) = 1 - 2q/3 + O(q^2)``), so ``k -> 1.5 C P_n`` is finite -- the no-slip
    (initial) stiffness. It is computed with ``expm1``/``log1p`` so small ``P_t`` loses no
    digits (and a series below q = 1e-6).
  - ``P_t -> mu P_n`` (gross slip): the factor -> 1, the secant stiffness -> 2/3 of its
    no-slip value, while the *tangent* stiffness ``dP_t/d delta = k(0) (1 - q)^(1/3)``
    (:func:`tangent_stiffness`) -> 0: at gross slip the shoe slides.
  - ``|P_t| > mu P_n`` is impossible in static friction: the wrappers raise; the compiled
    cores saturate q at 1 (a sliding shoe keeps the gross-slip value), because a model
    kernel cannot raise a ConfigError and sliding is a physical state in a time history.
    The sign of ``P_t`` (traction direction) does not matter: ``|P_t|`` is used.
    ``P_n <= 0`` (shoe lifted off) gives 0 in the cores and raises in the wrappers.
* **Spreading factor psi.** The paper only says psi > 1 and "related to D" (its ref. 24).
  psi is a parameter of the law. :func:`spreading_factor` gives the relation used in the
  fractal-contact literature (Wang and Komvopoulos 1994, "domain extension factor"),
  ``(psi^((2-D)/2) - (1 + psi^(-D/2))^(-(2-D)/D)) / ((2-D)/D) = 1``. It is not a closed
  form (it is solved numerically) and we could not check it against a source in this
  project; we checked only its limits, psi -> ((1+sqrt 5)/2)^2 = 2.618 as D -> 1 and
  psi -> e - 1 = 1.718 as D -> 2, and psi(1.5) = 2.0007. Use it as an option.
* **G_s**, the "equivalent shear modulus of a single asperity", is a parameter;
  :func:`equivalent_shear_modulus` gives Mindlin's contact value
  ``G* = ((2 - nu_p)/G_p + (2 - nu_z)/G_z)^-1`` (G = E/(2(1+nu))), the modulus in the
  Mindlin law whose slip factor the printed formula carries.
* **Areas for a given load** (:func:`contact_areas`), needed because the paper gives no
  values: MB critical spot area ``a_c = G^2 (2 E_pz/H)^(2/(D-1))`` (H hardness), the
  Wang-Komvopoulos size distribution ``n(a) = (D/2) psi^((2-D)/2) a_L^(D/2) a^(-(D+2)/2)``,
  elastic spot load ``(4 sqrt(pi)/3) E_pz G^(D-1) a^((3-D)/2)`` for ``a > a_c``, plastic
  ``H a`` below; the largest spot ``a_L`` is solved from the total load and the real
  area is ``A_r = D/(2-D) psi^((2-D)/2) a_L``. Then ``a_max = a_pz = a_L``,
  ``a_muc = a_c``, ``A_pz = A_r``.

Typical values, steel on machined steel (fractal-contact literature): D = 1.3-1.6,
G = 1e-10 to 1e-9 m, E = 2.1e11 Pa, nu = 0.3 (E_pz = 1.154e11 Pa, G* = 2.376e10 Pa),
hardness H = 2 GPa, mu = 0.2. For a shearer shoe under a normal load of 1e5 N
(:func:`shoe_parameters_for_load`, D = 1.5, G = 1e-9 m): psi = 2.0007,
a_L = 7.38e-5 m^2, a_c = 1.77e-10 m^2, A_r = 2.63e-4 m^2, and

* k = 9.75e8 N/m as P_t -> 0, 8.79e8 N/m at P_t = 0.5 mu P_n, 6.50e8 N/m at gross slip;
* over D = 1.3-1.6, G = 1e-10..1e-9 m the no-slip value spans 9.8e7 N/m (D = 1.3,
  G = 1e-10 m) to 1.1e10 N/m (D = 1.6, G = 1e-10 m); with D = 1.3 and G = 1e-9 m every
  spot is plastic (a_L < a_c) and the elastic law does not apply (ConfigError).

>>> p = shoe_parameters_for_load(1e5, 1.5, 1e-9, 2.1e11, 0.3, 2.1e11, 0.3, 2e9, 0.2)
>>> f"{tangential_stiffness(0.0, 1e5, p):.3g}"
'9.75e+08'
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ..errors import ConfigError
from .roots import brentq  # SciPy's brentq without importing scipy.optimize

PREFACTOR = (3.0 / (4.0 * math.pi)) ** (1.0 / 3.0)
"""(3/(4 pi))^(1/3) of 000 Eq. (4)."""


@dataclass(frozen=True)
class FractalShoeParameters:
    """Parameters of 000 Eq. (4)-(5) for one shoe, SI."""

    fractal_dimension: float  # D, 1 < D < 2
    roughness: float  # G, m
    shear_modulus: float  # G_s, Pa
    friction: float  # mu
    spreading_factor: float  # psi > 1
    modulus: float  # E_pz, Pa (000 Eq. (6))
    real_area: float  # A_pz, m^2
    spot_area: float  # a_pz, m^2
    max_spot_area: float  # a_max, m^2
    critical_spot_area: float  # a_muc, m^2


# ----------------------------------------------------------------------- material helpers
def _check_material(E: float, nu: float, key: str) -> None:
    if not E > 0:
        raise ConfigError(f"modulus of elasticity must be > 0 (got {E} Pa)", key=key)
    if not -1.0 < nu < 0.5:
        raise ConfigError(f"Poisson ratio must lie in (-1, 0.5) (got {nu})", key=key)


def equivalent_modulus(E_p: float, nu_p: float, E_z: float, nu_z: float) -> float:
    """E_pz = ((1 - nu_p^2)/E_p + (1 - nu_z^2)/E_z)^-1, Pa (000 Eq. (6)).

    >>> round(equivalent_modulus(2.1e11, 0.3, 2.1e11, 0.3) / 1e9, 2)
    115.38
    """
    _check_material(E_p, nu_p, "shoe")
    _check_material(E_z, nu_z, "trough")
    return 1.0 / ((1.0 - nu_p**2) / E_p + (1.0 - nu_z**2) / E_z)


def equivalent_shear_modulus(E_p: float, nu_p: float, E_z: float, nu_z: float) -> float:
    """Mindlin's G* = ((2 - nu_p)/G_p + (2 - nu_z)/G_z)^-1 with G = E/(2(1+nu)), Pa."""
    _check_material(E_p, nu_p, "shoe")
    _check_material(E_z, nu_z, "trough")
    G_p = E_p / (2.0 * (1.0 + nu_p))
    G_z = E_z / (2.0 * (1.0 + nu_z))
    return 1.0 / ((2.0 - nu_p) / G_p + (2.0 - nu_z) / G_z)


def _check_dimension(D: float) -> None:
    if not 1.0 < D < 2.0:
        raise ConfigError(f"fractal dimension D must lie in (1, 2) (got {D})",
                          key="fractal_dimension")


def spreading_factor(D: float) -> float:
    """psi(D) from Wang and Komvopoulos' relation (see the module docstring; optional)."""
    _check_dimension(D)
    r = (2.0 - D) / D

    def f(psi):
        return (psi ** ((2.0 - D) / 2.0) - (1.0 + psi ** (-D / 2.0)) ** (-r)) / r - 1.0

    return brentq(f, 1.0 + 1e-12, 10.0, xtol=1e-14, rtol=1e-14)


# ------------------------------------------------------------------------ fractal areas
def critical_spot_area(G: float, D: float, E_pz: float, hardness: float) -> float:
    """MB critical spot area a_c = G^2 (2 E_pz / H)^(2/(D-1)), m^2."""
    _check_dimension(D)
    if not (G > 0 and E_pz > 0 and hardness > 0):
        raise ConfigError("G, E_pz and the hardness must be > 0")
    return G * G * (2.0 * E_pz / hardness) ** (2.0 / (D - 1.0))


def _load_of_largest_spot(a_L, a_c, D, G, E_pz, H, psi):
    c = 0.5 * D * psi ** ((2.0 - D) / 2.0) * a_L ** (D / 2.0)
    P = 0.0
    if a_L > a_c:
        if abs(D - 1.5) < 1e-12:
            integral = math.log(a_L / a_c)
        else:
            e = (3.0 - 2.0 * D) / 2.0
            integral = (a_L**e - a_c**e) / e
        P += 4.0 * math.sqrt(math.pi) / 3.0 * E_pz * G ** (D - 1.0) * c * integral
    a_p = min(a_c, a_L)
    P += H * c * a_p ** ((2.0 - D) / 2.0) / ((2.0 - D) / 2.0)
    return P


def contact_areas(P_n: float, D: float, G: float, E_pz: float, hardness: float,
                  psi: float) -> tuple[float, float, float]:
    """(a_L, a_c, A_r) in m^2 of a fractal contact carrying the normal load P_n (N).

    a_L largest spot, a_c MB critical spot, A_r real contact area (module docstring).
    """
    if not P_n > 0:
        raise ConfigError(f"normal load must be > 0 (got {P_n} N)", key="P_n")
    if not psi > 1:
        raise ConfigError(f"spreading factor psi must be > 1 (got {psi})", key="psi")
    a_c = critical_spot_area(G, D, E_pz, hardness)

    def g(log_a):
        return math.log(_load_of_largest_spot(math.exp(log_a), a_c, D, G, E_pz, hardness,
                                              psi) / P_n)

    a_L = math.exp(brentq(g, math.log(1e-40), math.log(1e3), xtol=1e-13, rtol=1e-13))
    A_r = D / (2.0 - D) * psi ** ((2.0 - D) / 2.0) * a_L
    return a_L, a_c, A_r


def shoe_parameters_for_load(P_n: float, D: float, G: float, E_p: float, nu_p: float,
                             E_z: float, nu_z: float, hardness: float, mu: float,
                             psi: float | None = None) -> FractalShoeParameters:
    """A self-consistent parameter set for a shoe under the normal load P_n (N).

    E_pz from 000 Eq. (6), G_s = Mindlin's G*, psi from :func:`spreading_factor` unless given,
    areas from :func:`contact_areas` with a_max = a_pz = a_L, a_muc = a_c, A_pz = A_r.
    """
    E_pz = equivalent_modulus(E_p, nu_p, E_z, nu_z)
    psi = spreading_factor(D) if psi is None else psi
    a_L, a_c, A_r = contact_areas(P_n, D, G, E_pz, hardness, psi)
    p = FractalShoeParameters(D, G, equivalent_shear_modulus(E_p, nu_p, E_z, nu_z), mu, psi,
                              E_pz, A_r, a_L, a_L, a_c)
    check_parameters(p)
    return p


# ------------------------------------------------------------------------------ the law
def check_parameters(p: FractalShoeParameters) -> FractalShoeParameters:
    _check_dimension(p.fractal_dimension)
    for name in ("roughness", "shear_modulus", "friction", "modulus", "real_area",
                 "spot_area", "max_spot_area", "critical_spot_area"):
        v = getattr(p, name)
        if not v > 0:
            raise ConfigError(f"must be > 0 (got {v})", key=name)
    if not p.spreading_factor > 1:
        raise ConfigError(f"psi must be > 1 (got {p.spreading_factor})",
                          key="spreading_factor")
    if not p.spot_area > p.critical_spot_area:
        raise ConfigError(
            f"a_pz = {p.spot_area:.3g} m^2 must exceed the elastic-plastic critical area "
            f"a_muc = {p.critical_spot_area:.3g} m^2: otherwise no spot deforms "
            "elastically and 000 Eq. (4) gives no positive stiffness", key="spot_area")
    return p


def stiffness_constant(p: FractalShoeParameters) -> float:
    """C (1/m) with k = C P_n q/(1 - (1-q)^(2/3)): every load-independent factor of 000 Eq. (4)."""
    check_parameters(p)
    D = p.fractal_dimension
    e = (1.0 - D) / 3.0
    fractal = (p.spreading_factor ** (1.0 - 0.5 * D) * p.roughness**e
               * p.max_spot_area ** (0.5 * D) * (p.spot_area**e - p.critical_spot_area**e))
    return (PREFACTOR * 4.0 * D / (1.0 - D) * p.shear_modulus / (p.modulus * p.real_area)
            * fractal)


@njit(cache=True)
def slip_factor(q):  # pragma: no cover - compiled
    """q / (1 - (1 - q)^(2/3)) for 0 <= q <= 1: 1.5 at q = 0, 1 at q = 1.

    Below q = 1e-6 the series 1.5 - q/4 - 5 q^2/72 (error O(q^3)); log1p loses digits on
    subnormal q.
    """
    if q <= 0.0:
        return 1.5
    if q >= 1.0:
        return 1.0
    if q < 1e-6:
        return 1.5 - 0.25 * q - 5.0 / 72.0 * q * q
    return q / (-math.expm1((2.0 / 3.0) * math.log1p(-q)))


@njit(cache=True)
def shoe_stiffness_core(P_t, P_n, mu, C):  # pragma: no cover - compiled
    """Compiled secant stiffness of 000 Eq. (4)-(5), N/m; q saturates at 1, 0 if P_n <= 0."""
    if P_n <= 0.0:
        return 0.0
    q = min(abs(P_t) / (mu * P_n), 1.0)
    return C * P_n * slip_factor(q)


@njit(cache=True)
def shoe_tangent_stiffness_core(P_t, P_n, mu, C):  # pragma: no cover - compiled
    """Compiled tangent stiffness dP_t/d delta = 1.5 C P_n (1 - q)^(1/3), N/m."""
    if P_n <= 0.0:
        return 0.0
    q = min(abs(P_t) / (mu * P_n), 1.0)
    return 1.5 * C * P_n * (1.0 - q) ** (1.0 / 3.0)


def _check_loads(P_t: float, P_n: float, mu: float) -> None:
    if not P_n > 0:
        raise ConfigError(f"normal load must be > 0 (got {P_n} N)", key="P_n")
    if abs(P_t) > mu * P_n:
        raise ConfigError(
            f"tangential load |P_t| = {abs(P_t):.6g} N exceeds the static friction limit "
            f"mu P_n = {mu * P_n:.6g} N: the shoe slides", key="P_t")


def tangential_stiffness(P_t: float, P_n: float, p: FractalShoeParameters) -> float:
    """k_qpx / k_hpx of 000 Eq. (4)-(5) (secant, as printed), N/m."""
    _check_loads(P_t, P_n, p.friction)
    return shoe_stiffness_core(P_t, P_n, p.friction, stiffness_constant(p))


def tangent_stiffness(P_t: float, P_n: float, p: FractalShoeParameters) -> float:
    """Tangent dP_t/d delta of the same law (Mindlin), N/m: 0 at gross slip."""
    _check_loads(P_t, P_n, p.friction)
    return shoe_tangent_stiffness_core(P_t, P_n, p.friction, stiffness_constant(p))
