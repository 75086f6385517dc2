"""contact.roots.brentq: the root SciPy's brentq finds, bit for bit, and its limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq as scipy_brentq

from shearer.contact import fractal_shoe as F
from shearer.contact.roots import brentq


def _cases():
    rng = np.random.default_rng(12)
    for c in rng.uniform(0.1, 50.0, 40):  # x^3 - c, bracketed
        yield (lambda x, c=c: x**3 - c), 0.0, 10.0, {}
    for c in rng.uniform(-0.9, 0.9, 40):  # cos x - c on [0, pi]
        yield (lambda x, c=c: math.cos(x) - c), 0.0, math.pi, {"xtol": 1e-14, "rtol": 1e-14}
    yield (lambda x: math.exp(x) - 1e-30), -100.0, 10.0, {"xtol": 1e-13, "rtol": 1e-13}
    yield (lambda x: math.tanh(50 * (x - 0.3))), -1.0, 1.0, {}  # steep
    yield (lambda x: (x - 1.0) ** 3), 0.0, 3.0, {"xtol": 1e-6}  # flat root: bisections
    for D in (1.05, 1.3, 1.5, 1.8, 1.95):  # the fractal shoe's own equations
        r = (2.0 - D) / D
        yield ((lambda p, D=D, r=r: (p ** ((2 - D) / 2) - (1 + p ** (-D / 2)) ** (-r)) / r
                - 1.0), 1.0 + 1e-12, 10.0, {"xtol": 1e-14, "rtol": 1e-14})


@pytest.mark.parametrize("k", range(len(list(_cases()))))
def test_same_root_as_scipy(k):
    f, a, b, kw = list(_cases())[k]
    x = brentq(f, a, b, **kw)
    assert x == scipy_brentq(f, a, b, **kw)  # the same floating-point steps
    tol = kw.get("xtol", 2e-12) + kw.get("rtol", 8.9e-16) * abs(x)
    assert f(x - 2 * tol) * f(x + 2 * tol) <= 0.0  # and it is a root


def test_known_roots_and_ends():
    assert brentq(lambda x: x * x - 2.0, 0.0, 2.0) == pytest.approx(math.sqrt(2), abs=4e-12)
    assert brentq(lambda x: x, 0.0, 1.0) == 0.0  # a root at an end is returned as is
    assert brentq(lambda x: x - 1.0, 0.0, 1.0) == 1.0


def test_refusals():
    with pytest.raises(ValueError, match="different signs"):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="rtol too small"):
        brentq(lambda x: x, -1.0, 1.0, rtol=1e-17)
    with pytest.raises(ValueError, match="NaN"):
        brentq(lambda x: math.nan, -1.0, 1.0)
    with pytest.raises(RuntimeError, match="converge"):
        brentq(lambda x: (x - 1.0) ** 3, 0.0, 3.0, maxiter=3)


def test_fractal_shoe_law_unchanged_from_scipy():
    """The law's two solves give what scipy.optimize.brentq gave them."""
    D, G, E, H = 1.5, 1e-9, 1.154e11, 2e9
    r = (2.0 - D) / D
    psi = scipy_brentq(lambda p: (p ** ((2 - D) / 2) - (1 + p ** (-D / 2)) ** (-r)) / r - 1,
                       1.0 + 1e-12, 10.0, xtol=1e-14, rtol=1e-14)
    assert F.spreading_factor(D) == psi
    a_c = F.critical_spot_area(G, D, E, H)
    log_aL = scipy_brentq(
        lambda la: math.log(F._load_of_largest_spot(math.exp(la), a_c, D, G, E, H, psi)
                            / 1e5), math.log(1e-40), math.log(1e3), xtol=1e-13, rtol=1e-13)
    assert F.contact_areas(1e5, D, G, E, H, psi)[0] == math.exp(log_aL)
