"""Compiled explicit Runge-Kutta integrators: fixed-step (any tableau) and adaptive
Dormand-Prince 5(4) with dense output on a fixed grid.

A Runge-Kutta method is just its Butcher tableau (as in ``scipy.integrate._ivp.rk``):
classical RK4 (Kutta 1901) and Dormand & Prince (1980) RK5(4)7M, whose dense-output
coefficients are those of Shampine (1986) as used by scipy's ``RK45``.

Both kernels integrate either a first-order system ``y' = rhs(t, y)`` (``mode = 0``) or a
second-order system ``M q'' + C q' + K q + f_nl = F(t)`` written as ``y = [q, v]``,
``y' = [v, M^-1 (F - C v - K q - f_nl)]`` (``mode = 1``, M given as its LU factors).

Variable matrices (``var``: bit 1 mass, bit 2 stiffness): at every stage the kernels
evaluate ``M(t, q)`` with the compiled ``mass`` function and solve
``M(t, q) a = F - C v - K q - f_nl`` with a small LU (:mod:`.linalg`) whenever the
function reports a matrix other than the constant one (003 Eq. (29), ``M q'' = Q``).
The stiffness needs no factorisation. The fixed-step kernel queries it at each step's
midpoint: a segment id >= 0 holds over the whole step (a piecewise-constant mesh
stiffness with its switching instants on the step grid: each segment at the method's
full order; the first stage is re-evaluated where K jumps), -1 makes every stage evaluate
K(t) at its own time. The adaptive kernel evaluates K(t) at every stage (its error
control shortens the step at a jump). Without variable matrices the kernels run the
constant-matrix code, compiled apart (the work tuple ``vm`` is None).

Step monitor: with a non-empty accumulator ``mon_acc`` both kernels call the compiled
``monitor(t, h, y, dydt, p, mon_acc)`` once at t0 (h = 0) and after every accepted step, so
that a model can integrate and record at the full step rate what a thinned output grid
would miss (:mod:`.signatures`).

Status codes: 0 ok, 1 non-finite value, 2 |q| (or |y|) above ``max_abs``, 5 step size
underflow, 6 too many steps, 7 singular mass matrix M(t, q).
"""

from __future__ import annotations

import numpy as np
from numba import njit, types

from .linalg import dense_sub, linear_terms, linear_work, lu_factor, lu_solve, mass_solve
from .signatures import (
    NO_REFCOUNT,
    ForceFn,
    MassFn,
    MonitorFn,
    NonlinearFn,
    RhsFn,
    StiffnessFn,
)
from .tableaus import DP_A, DP_B, DP_B_HAT, DP_C, DP_E, DP_P, RK4_A, RK4_B, RK4_C

__all__ = ["DP_A", "DP_B", "DP_B_HAT", "DP_C", "DP_E", "DP_P", "RK4_A", "RK4_B", "RK4_C",
           "dopri_kernel", "erk_fixed_kernel"]

_vec = types.float64[::1]
_mat = types.float64[:, ::1]
_ivec = types.int64[::1]


@njit(cache=True, **NO_REFCOUNT)
def _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, t, y, out, F, f, Kt, Ct, tmp, vm):
    """Right-hand side of the first- or second-order system (see module docstring).

    ``lw``: the constant C and K as compressed rows and the diagonal flag of the mass
    factors (:func:`.linalg.linear_work`); ``K`` the dense stiffness (the start of a
    variable K).

    ``vm``: None (constant M and K; numba compiles this case without the branches below)
    or the variable-matrix work tuple ``(var, mass, stiff, M0, Mw, pivw, Kw, cnt)`` of
    :func:`_variable_work`: ``var`` bit 1 variable mass, bit 2 time-varying stiffness;
    ``cnt[0]`` counts mass factorisations, ``cnt[1]`` is set when a mass matrix was
    singular (the acceleration is then NaN), ``cnt[2]`` = 1 while ``Kw`` holds the
    stiffness of the whole step (segment ``cnt[3]``, :func:`_step_stiffness`), 0 when K(t)
    is evaluated at every stage."""
    if mode == 0:
        rhs(t, y, p, out)
        return
    n = F.shape[0]
    q = y[:n]
    v = y[n:]
    force(t, p, F)
    for i in range(n):
        f[i] = 0.0
    nl(t, q, v, p, f, Kt, Ct)  # tangents unused: scratch (signatures.py)
    diag = lw[3]
    acc = out[n:]
    if vm is None:
        linear_terms(lw, q, v, F, f, out, diag)
        if diag == 0:
            lu_solve(Mlu, piv, acc)
    else:
        var, mass, stiff, M0, Mw, pivw, Kw, cnt = vm
        if var & 2:
            Cp, Ci, Cv = lw[0], lw[1], lw[2]
            for i in range(n):
                s = 0.0
                for r in range(Cp[i], Cp[i + 1]):
                    s += Cv[r] * v[Ci[r]]
                out[i] = v[i]
                out[n + i] = F[i] - s - f[i]
            if cnt[2] == 0:
                for i in range(n):
                    for j in range(n):
                        Kw[i, j] = K[i, j]
                stiff(t, p, Kw)
            dense_sub(Kw, q, acc)
        else:
            linear_terms(lw, q, v, F, f, out, 0)
        if var & 1:
            for i in range(n):
                for j in range(n):
                    Mw[i, j] = M0[i, j]
            if mass(t, q, p, Mw) != 0:
                cnt[0] += 1
                if lu_factor(Mw, pivw) != 0:
                    cnt[1] = 1
                    for i in range(n):
                        acc[i] = np.nan
                    return
                lu_solve(Mw, pivw, acc)
                return
        mass_solve(Mlu, piv, diag, acc)


@njit(cache=True)
def _variable_work(var, mass, stiff, M0, n):
    """Work tuple of :func:`_deriv` for variable matrices."""
    cnt = np.zeros(4, dtype=np.int64)
    cnt[3] = -1
    return (var, mass, stiff, M0, np.zeros((n, n)), np.zeros(n, dtype=np.int64),
            np.zeros((n, n)), cnt)


@njit(cache=True, **NO_REFCOUNT)
def _step_stiffness(vm, tm, p, K):
    """Fixed-step kernels: query the stiffness at the step's midpoint ``tm``. An id >= 0
    holds over the whole step (``Kw`` keeps it); -1 makes the stages evaluate K(t).
    Returns 1 when the step's stiffness differs from the previous step's (K jumps at the
    step's start: the first stage must be re-evaluated), else 0."""
    var, mass, stiff, M0, Mw, pivw, Kw, cnt = vm
    if not (var & 2):
        return 0
    n = K.shape[0]
    for i in range(n):
        for j in range(n):
            Kw[i, j] = K[i, j]
    seg = stiff(tm, p, Kw)
    prev_fixed = cnt[2]
    prev_id = cnt[3]
    if seg >= 0:
        cnt[2] = 1
        cnt[3] = seg
        return 1 if (prev_fixed == 0 or prev_id != seg) else 0
    cnt[2] = 0
    cnt[3] = -1
    return 1 if prev_fixed == 1 else 0


@njit(cache=True, **NO_REFCOUNT)
def _variable_info(cnt, info, slot):
    """Mass factorisations into info[slot]; status 7 for a NaN from a singular mass."""
    info[slot] = cnt[0]
    if info[0] == 1 and cnt[1] != 0:
        info[0] = 7


@njit(cache=True, **NO_REFCOUNT)
def _check(y, nq, max_abs):
    """Return (code, index): 1 non-finite, 2 above bound, 0 fine. A first pass counts
    the entries that fail (vectorised, no early exit); only then are they looked up."""
    bad = 0
    for i in range(nq):
        bad += not (abs(y[i]) <= max_abs)
    for i in range(nq, y.shape[0]):
        bad += not (abs(y[i]) < np.inf)
    if bad == 0:
        return 0, -1
    for i in range(y.shape[0]):
        if not np.isfinite(y[i]):
            return 1, i
    for i in range(nq):
        if abs(y[i]) > max_abs:
            return 2, i
    return 0, -1


# variable matrices: var flags (1 mass, 2 stiffness), mass fn, stiffness fn, constant M
_VAR_ARGS = (types.int64, MassFn, StiffnessFn, _mat)
# step monitor and its accumulator (empty: no monitor)
_MON_ARGS = (MonitorFn, _vec)

_FIXED_SIG = types.Tuple((_vec, _mat, _mat, _ivec))(
    _mat, _vec, _vec,  # A b c
    types.int64, RhsFn, _mat, _ivec, _mat, _mat, NonlinearFn, ForceFn, _vec,
    _vec, types.float64, types.float64, types.int64, types.int64, types.float64,
    *_VAR_ARGS, *_MON_ARGS,
)


@njit(cache=True, **NO_REFCOUNT)
def _store(T, Y, D, i, t, y, d):  # pragma: no cover - compiled
    """Sample ``i``: t, y and dy/dt, element by element (a slice assignment may
    allocate)."""
    T[i] = t
    for j in range(y.shape[0]):
        Y[i, j] = y[j]
        D[i, j] = d[j]


@njit(cache=True, **NO_REFCOUNT)
def _stage_state(A, i, y, k, h, ys):  # pragma: no cover - compiled
    """``ys = y + h sum_l A[i, l] k[l]``: the state at stage ``i`` of a step ``h``, one
    pass over the state per nonzero coefficient (vectorised; the sums in the order of
    ``l``, as element by element)."""
    m = y.shape[0]
    first = True
    for l in range(i):
        a = A[i, l]
        if a != 0.0:
            ha = h * a
            kl = k[l]
            if first:
                for j in range(m):
                    ys[j] = y[j] + ha * kl[j]
                first = False
            else:
                for j in range(m):
                    ys[j] += ha * kl[j]
    if first:
        for j in range(m):
            ys[j] = y[j]


@njit(cache=True, **NO_REFCOUNT)
def _combine(b, k, h, y, w):  # pragma: no cover - compiled
    """``y += h sum_i b[i] k[i]`` (every i, zeros too: a NaN slope still spreads), the sum
    accumulated in ``w`` one stage at a time (vectorised; the order of i)."""
    m = y.shape[0]
    for j in range(m):
        w[j] = 0.0
    for i in range(b.shape[0]):
        bi = b[i]
        ki = k[i]
        for j in range(m):
            w[j] += bi * ki[j]
    for j in range(m):
        y[j] += h * w[j]


@njit(cache=True)
def _workspace(mode, y0, stages, nsave, ninfo):  # pragma: no cover - compiled
    """Output arrays (T, Y, D, info) and the scratch of a Runge-Kutta kernel: load and
    nonlinear-force vectors and tangents of the n = m/2 DOFs (mode 1), stage slopes k,
    the state y and the stage state ys."""
    m = y0.shape[0]
    n = m // 2 if mode == 1 else 1
    return (np.empty(nsave), np.empty((nsave, m)), np.empty((nsave, m)),
            np.zeros(ninfo, dtype=np.int64), np.zeros(n), np.zeros(n), np.zeros((n, n)),
            np.zeros((n, n)), np.zeros(n), np.zeros((stages, m)), y0.copy(), np.zeros(m))


@njit(cache=True)
def _erk_fixed(A, b, c, mode, rhs, Mlu, piv, C, K, nl, force, p,
               y0, t0, dt, nsteps, save_every, max_abs, vm, monitor,
               mon_acc):  # pragma: no cover
    """Body of :func:`erk_fixed_kernel`; ``vm`` as in :func:`_deriv`; ``monitor`` called
    when its accumulator ``mon_acc`` is not empty."""
    ws = _workspace(mode, y0, b.shape[0], nsteps // save_every + 1, 5)
    lw = linear_work(mode, Mlu, piv, C, K)
    ks = _erk_fixed_loop(A, b, c, mode, rhs, Mlu, piv, lw, K, nl, force, p, t0, dt, nsteps,
                         save_every, max_abs, vm, monitor, mon_acc, ws)
    T, Y, D, info = ws[0], ws[1], ws[2], ws[3]
    return T[:ks], Y[:ks], D[:ks], info


@njit(cache=True, **NO_REFCOUNT)
def _erk_fixed_loop(A, b, c, mode, rhs, Mlu, piv, lw, K, nl, force, p, t0, dt, nsteps,
                    save_every, max_abs, vm, monitor, mon_acc, ws):  # pragma: no cover
    """The steps of :func:`_erk_fixed` in the arrays ``ws`` of :func:`_workspace`;
    returns the number of stored samples. Compiled without reference counting
    (``_nrt=False``: the atomic increments and decrements of every array handed to a
    function took 45 % of the chain-haulage model's time, perf); allocates nothing."""
    T, Y, D, info, F, f, Kt, Ct, tmp, k, y, ys = ws
    m = y.shape[0]
    nq = m // 2 if mode == 1 else m
    s = b.shape[0]
    if vm is not None:
        _step_stiffness(vm, t0 + 0.5 * dt, p, K)
    _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, t0, y, k[0], F, f, Kt, Ct, tmp, vm)
    info[3] += 1
    mon = mon_acc.shape[0] > 0
    if mon:
        monitor(t0, 0.0, y, k[0], p, mon_acc)
    _store(T, Y, D, 0, t0, y, k[0])
    ks = 1
    until_save = save_every  # a countdown instead of step % save_every (an integer divide)
    for step in range(1, nsteps + 1):
        t = t0 + (step - 1) * dt
        if vm is not None:
            if _step_stiffness(vm, t + 0.5 * dt, p, K) != 0:
                _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, t, y, k[0], F, f, Kt, Ct,
                       tmp, vm)
                info[3] += 1
        for i in range(1, s):
            _stage_state(A, i, y, k, dt, ys)
            _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, t + c[i] * dt, ys, k[i],
                   F, f, Kt, Ct, tmp, vm)
        _combine(b, k, dt, y, ys)
        info[3] += s - 1
        code, idx = _check(y, nq, max_abs)
        if code != 0:
            info[0] = code
            info[1] = step
            info[2] = idx
            break
        t1 = t0 + step * dt
        _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, t1, y, k[0], F, f, Kt, Ct, tmp, vm)
        info[3] += 1
        if mon:
            monitor(t1, dt, y, k[0], p, mon_acc)
        until_save -= 1
        if until_save == 0:
            _store(T, Y, D, ks, t1, y, k[0])
            ks += 1
            until_save = save_every
    if vm is not None:
        _variable_info(vm[7], info, 4)
    return ks


@njit(_FIXED_SIG, cache=True)
def erk_fixed_kernel(A, b, c, mode, rhs, Mlu, piv, C, K, nl, force, p,
                     y0, t0, dt, nsteps, save_every, max_abs,
                     var, mass, stiff, M0, monitor, mon_acc):  # pragma: no cover
    """Fixed-step explicit Runge-Kutta with tableau (A, b, c). Returns T, Y, dY/dt, info
    (info = status, step, index, rhs evaluations, mass factorisations). ``var``: 0 for
    constant matrices, else bit 1 variable mass, bit 2 time-varying stiffness;
    ``monitor`` is called at every step when ``mon_acc`` is not empty."""
    if var == 0 or mode == 0:
        return _erk_fixed(A, b, c, mode, rhs, Mlu, piv, C, K, nl, force, p, y0, t0, dt,
                          nsteps, save_every, max_abs, None, monitor, mon_acc)
    vm = _variable_work(var, mass, stiff, M0, y0.shape[0] // 2)
    return _erk_fixed(A, b, c, mode, rhs, Mlu, piv, C, K, nl, force, p, y0, t0, dt,
                      nsteps, save_every, max_abs, vm, monitor, mon_acc)


@njit(cache=True)
def DP_C_(i):
    """Nodes c_i of the Dormand-Prince tableau."""
    if i == 1:
        return 0.2
    if i == 2:
        return 0.3
    if i == 3:
        return 0.8
    if i == 4:
        return 8.0 / 9.0
    return 1.0


_DP_SIG = types.Tuple((_vec, _mat, _mat, _ivec, _vec))(
    types.int64, RhsFn, _mat, _ivec, _mat, _mat, NonlinearFn, ForceFn, _vec,
    _vec, types.float64, types.float64, types.int64,  # y0 t0 dt_out nout
    types.float64, types.float64, types.float64, types.float64,  # rtol atol h0 h_max
    types.float64, types.float64, types.float64, types.int64, types.float64,
    _mat, _vec, _vec, _mat,  # A, b, e, P
    *_VAR_ARGS, *_MON_ARGS,
)


@njit(cache=True)
def _dopri(mode, rhs, Mlu, piv, C, K, nl, force, p, y0, t0, dt_out, nout,
           rtol, atol, h0, h_max, safety, min_factor, max_factor, max_steps,
           max_abs, A, b, e, P, vm, monitor, mon_acc):  # pragma: no cover
    """Adaptive Dormand-Prince 5(4) (local extrapolation, FSAL), error norm of Hairer et al.
    (RMS of err / (atol + rtol max(|y0|, |y1|))), step factor safety * err^(-1/5) bounded by
    [min_factor, max_factor], dense output of order 4 at t0 + k dt_out, k = 0..nout.
    Returns T, Y, dY/dt at the grid, info = status, accepted steps, index, rhs evaluations,
    rejected steps, mass factorisations, and [t] reached."""
    ws = _workspace(mode, y0, 7, nout + 1, 6)
    lw = linear_work(mode, Mlu, piv, C, K)
    m = y0.shape[0]
    extra = (np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(1), np.zeros(A.shape[0]))
    iout = _dopri_loop(mode, rhs, Mlu, piv, lw, K, nl, force, p, t0, dt_out, nout,
                       rtol, atol, h0, h_max, safety, min_factor, max_factor, max_steps,
                       max_abs, A, b, e, P, vm, monitor, mon_acc, ws, extra)
    T, Y, D, info = ws[0], ws[1], ws[2], ws[3]
    return T[:iout], Y[:iout], D[:iout], info, extra[3]


@njit(cache=True, **NO_REFCOUNT)
def _dopri_loop(mode, rhs, Mlu, piv, lw, K, nl, force, p, t0, dt_out, nout,
                rtol, atol, h0, h_max, safety, min_factor, max_factor, max_steps,
                max_abs, A, b, e, P, vm, monitor, mon_acc, ws, extra):  # pragma: no cover
    """The steps of :func:`_dopri` in the arrays ``ws`` and ``extra`` (compiled without
    reference counting, as :func:`_erk_fixed_loop`); returns the number of samples."""
    T, Y, D, info, F, f, Kt, Ct, tmp, k, y, ys = ws
    ynew, yout, dout, tinfo, wq = extra
    m = y.shape[0]
    nq = m // 2 if mode == 1 else m
    s = 7
    _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, t0, y, k[0], F, f, Kt, Ct, tmp, vm)
    info[3] += 1
    mon = mon_acc.shape[0] > 0
    if mon:
        monitor(t0, 0.0, y, k[0], p, mon_acc)
    _store(T, Y, D, 0, t0, y, k[0])
    t = t0
    t_end = t0 + nout * dt_out
    h = h0
    if h <= 0.0:
        # Hairer's starting step estimate (simplified)
        d0 = 0.0
        d1 = 0.0
        for j in range(m):
            sc = atol + rtol * abs(y[j])
            d0 += (y[j] / sc) ** 2
            d1 += (k[0, j] / sc) ** 2
        d0 = np.sqrt(d0 / m)
        d1 = np.sqrt(d1 / m)
        h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    if h > h_max:
        h = h_max
    iout = 1
    nsteps = 0
    bad_idx = -1
    while iout <= nout:
        if nsteps >= max_steps:
            info[0] = 6
            info[2] = -1
            break
        if t + h > t_end:
            h = t_end - t
        if h < 1e-14 * max(abs(t), 1.0):
            info[0] = 5 if bad_idx < 0 else 1
            info[2] = bad_idx
            break
        for i in range(1, s):
            _stage_state(A, i, y, k, h, ys)
            if i == s - 1:
                for j in range(m):
                    ynew[j] = ys[j]
            _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, t + DP_C_(i) * h, ys, k[i],
                   F, f, Kt, Ct, tmp, vm)
        info[3] += s - 1
        err = 0.0
        finite = True
        # sum_i e_i k_i, one vectorised pass per stage into yout (free until the output)
        for j in range(m):
            yout[j] = 0.0
        for i in range(s):
            ei = e[i]
            ki = k[i]
            for j in range(m):
                yout[j] += ei * ki[j]
        for j in range(m):
            ej = yout[j] * h
            sc = atol + rtol * max(abs(y[j]), abs(ynew[j]))
            err += (ej / sc) ** 2
            if finite and not np.isfinite(ynew[j]):
                finite = False
                bad_idx = j
        err = np.sqrt(err / m)
        if not finite:
            err = np.inf
        if err <= 1.0:
            t_new = t + h
            # dense output for every grid point in (t, t_new]
            while iout <= nout and t0 + iout * dt_out <= t_new * (1.0 + 1e-15) + 1e-300:
                tg = t0 + iout * dt_out
                if iout == nout:
                    tg = t_end
                th = (tg - t) / h
                for i in range(s):  # the weights of the stages, once per output point
                    q_ = 0.0
                    pw = th
                    for c_ in range(4):
                        q_ += P[i, c_] * pw
                        pw *= th
                    wq[i] = q_
                for j in range(m):
                    acc = 0.0
                    for i in range(s):
                        acc += k[i, j] * wq[i]
                    yout[j] = y[j] + h * acc
                if th == 1.0:
                    for j in range(m):
                        dout[j] = k[s - 1, j]
                else:
                    _deriv(mode, rhs, Mlu, piv, lw, K, nl, force, p, tg, yout, dout,
                           F, f, Kt, Ct, tmp, vm)
                    info[3] += 1
                _store(T, Y, D, iout, tg, yout, dout)
                iout += 1
            for j in range(m):
                y[j] = ynew[j]
                k[0, j] = k[s - 1, j]
            if mon:
                monitor(t_new, h, y, k[0], p, mon_acc)
            t = t_new
            nsteps += 1
            info[1] = nsteps
            code, idx = _check(y, nq, max_abs)
            if code != 0:
                info[0] = code
                info[2] = idx
                break
            fac = max_factor if err == 0.0 else min(max_factor, safety * err ** -0.2)
            h = min(h * fac, h_max)
        else:
            info[4] += 1
            if not np.isfinite(err):
                h *= min_factor
            else:
                h *= max(min_factor, safety * err ** -0.2)
    if vm is not None:
        _variable_info(vm[7], info, 5)
    tinfo[0] = t
    return iout


@njit(_DP_SIG, cache=True)
def dopri_kernel(mode, rhs, Mlu, piv, C, K, nl, force, p, y0, t0, dt_out, nout,
                 rtol, atol, h0, h_max, safety, min_factor, max_factor, max_steps,
                 max_abs, A, b, e, P, var, mass, stiff, M0, monitor,
                 mon_acc):  # pragma: no cover
    """Entry point of :func:`_dopri` (``var``, ``monitor``, ``mon_acc`` as in
    :func:`erk_fixed_kernel`)."""
    if var == 0 or mode == 0:
        return _dopri(mode, rhs, Mlu, piv, C, K, nl, force, p, y0, t0, dt_out, nout,
                      rtol, atol, h0, h_max, safety, min_factor, max_factor, max_steps,
                      max_abs, A, b, e, P, None, monitor, mon_acc)
    vm = _variable_work(var, mass, stiff, M0, y0.shape[0] // 2)
    return _dopri(mode, rhs, Mlu, piv, C, K, nl, force, p, y0, t0, dt_out, nout,
                  rtol, atol, h0, h_max, safety, min_factor, max_factor, max_steps,
                  max_abs, A, b, e, P, vm, monitor, mon_acc)
