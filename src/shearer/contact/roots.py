"""A bracketing scalar root finder for the set-up of the contact laws, without SciPy.

:func:`brentq` is Brent's method (R. P. Brent, *Algorithms for Minimization without
Derivatives*, 1973, ch. 4) in the form of SciPy's ``scipy.optimize.brentq`` (its C
implementation ``brentq.c`` by Charles Harris): the same steps, tests and tolerances in the
same order of floating-point operations, so it returns the same root, bit for bit, as
``scipy.optimize.brentq(f, a, b, xtol=..., rtol=...)`` (``tests/contact/test_roots.py``
compares them). It exists so that a run that sets up the fractal shoe law
(:mod:`.fractal_shoe`) does not import ``scipy.optimize`` (about 0.2-0.4 s of every
``shearer run``, for two scalar solves of a few dozen evaluations each); SciPy stays a
dependency of the rest of the toolkit.

Plain Python: the functions solved are Python closures called a few dozen times at set-up,
never inside a time step (a compiled version would have to be compiled for every function
it is handed, which costs more than it saves).

>>> round(brentq(lambda x: x * x - 2.0, 0.0, 2.0), 12)
1.414213562373
"""

from __future__ import annotations

import math

#: SciPy's defaults (``scipy.optimize.brentq``): absolute and relative x tolerance and the
#: iteration limit; ``rtol`` may not be below 4 machine epsilons
XTOL = 2e-12
RTOL = 4 * 2.220446049250313e-16
MAXITER = 100


def brentq(f, a: float, b: float, xtol: float = XTOL, rtol: float = RTOL,
           maxiter: int = MAXITER) -> float:
    """A root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` have opposite signs,
    to within ``xtol + rtol |x|`` (Brent's method, as ``scipy.optimize.brentq``).

    Raises ValueError when the signs at the ends are the same (or a value is NaN), or
    the tolerances are out of range, and RuntimeError when ``maxiter`` iterations do not
    converge (SciPy's messages)."""
    if not xtol > 0:
        raise ValueError(f"xtol too small ({xtol:g} <= 0)")
    if not rtol >= RTOL:
        raise ValueError(f"rtol too small ({rtol:g} < {RTOL:g})")
    if maxiter < 1:
        raise ValueError("maxiter must be greater than 0")
    xpre, xcur = float(a), float(b)
    fpre, fcur = float(f(xpre)), float(f(xcur))
    if math.isnan(fpre) or math.isnan(fcur):
        raise ValueError("The function value at x=%f is NaN; solver cannot continue."
                         % (xpre if math.isnan(fpre) else xcur))
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):
        raise ValueError("f(a) and f(b) must have different signs")
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and (math.copysign(1.0, fpre)
                                            != math.copysign(1.0, fcur)):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate (secant)
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate (inverse quadratic)
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry  # a good short step
            else:
                spre = scur = sbis  # bisect
        else:
            spre = scur = sbis  # bisect
        xpre, fpre = xcur, fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        fcur = float(f(xcur))
        if math.isnan(fcur):
            raise ValueError(f"The function value at x={xcur:f} is NaN; solver cannot "
                             "continue.")
    raise RuntimeError(f"Failed to converge after {maxiter} iterations, value is {xcur}.")
