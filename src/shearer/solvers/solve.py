"""One front door for every integrator: :func:`solve` returns a :class:`Solution`.

Example
-------
>>> import numpy as np
>>> from shearer.solvers import SecondOrderSystem, Newmark, TimeGrid, solve
>>> sys = SecondOrderSystem(M=[[1.0]], C=[[0.0]], K=[[4 * np.pi**2]])
>>> sol = solve(sys, Newmark(), TimeGrid(dt=1e-3, duration=1.0), q0=[1.0], v0=[0.0])
>>> round(float(sol.q[-1, 0]), 4)   # one period of a 1 Hz oscillator
1.0

The kernels' modules (:mod:`.newmark`, :mod:`.runge_kutta`) are imported by the branch
of :func:`solve` that uses them, so a Newmark run does not load the compiled
Runge-Kutta kernels from numba's cache (about 0.04 s) and vice versa.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ConvergenceError, DivergenceError, SimulationError
from .linalg import lu_factor_np
from .settings import HHT, RK4, DormandPrince, Newmark, TimeGrid
from .signatures import (
    constant_mass,
    constant_stiffness,
    no_monitor,
    no_nonlinear,
    no_rhs,
    zero_force,
)
from .system import FirstOrderSystem, SecondOrderSystem

_DUMMY_MAT = np.zeros((1, 1))


def _or(fn, default):
    return default if fn is None else fn
_DUMMY_PIV = np.zeros(1, dtype=np.int64)


@dataclass(frozen=True)
class Solution:
    """Arrays of a run. Second-order: ``q``, ``v``, ``a`` (time x dof); first-order: ``y``,
    ``dydt``. ``stats``: counters of the kernel as a dict -- Newmark/HHT:
    ``newton_iterations``, ``factorizations`` (Jacobians of full Newton),
    ``linear_factorizations`` (iteration matrix S: 1 for a constant K, one per distinct
    segment id of a time-varying K), ``steps``; Runge-Kutta: ``rhs_evaluations``,
    ``mass_factorizations`` (of a variable mass matrix), ``steps`` or
    ``accepted_steps``/``rejected_steps``. ``monitor``: the accumulator of the system's
    step monitor after the last step (None without a monitor)."""

    t: np.ndarray
    names: tuple[str, ...]
    solver: str
    q: np.ndarray | None = None
    v: np.ndarray | None = None
    a: np.ndarray | None = None
    y: np.ndarray | None = None
    dydt: np.ndarray | None = None
    stats: dict = field(default_factory=dict)
    monitor: np.ndarray | None = None


_MESSAGES = {
    1: "the response became NaN or infinite",
    2: "the response grew past the divergence bound max_abs = {max_abs:g}",
    3: "Newton-Raphson did not converge in {max_iter} iterations",
    4: "the iteration matrix is singular (check the mass and stiffness matrices)",
    5: "the adaptive step size fell below round-off",
    6: "the adaptive integrator exceeded max_steps = {max_steps}",
    7: "the mass matrix M(t, q) of the model's mass function is singular",
}


def _raise(code: int, time: float, dof: str | None, step: int, settings, partial) -> None:
    msg = _MESSAGES.get(code, f"kernel status {code}").format(
        max_abs=settings.max_abs,
        max_iter=getattr(settings, "max_iter", 0),
        max_steps=getattr(settings, "max_steps", 0),
    )
    where = f" in degree of freedom '{dof}'" if dof else ""
    text = (
        f"{settings.name}: {msg}{where} at t = {time:.6g} s (step {step}); "
        "the results up to the previous step are kept"
    )
    cls = ConvergenceError if code == 3 else (DivergenceError if code in (1, 2) else
                                              SimulationError)
    err = cls(text, time=time, dof=dof, step=step)
    err.partial = partial
    raise err


def solve(system, settings, grid: TimeGrid, q0=None, v0=None, y0=None) -> Solution:
    """Integrate ``system`` over ``grid`` with ``settings``.

    Second-order systems take ``q0`` and ``v0`` (default zeros); first-order ones ``y0``.
    Raises :class:`~shearer.errors.DivergenceError` (NaN/Inf or growth past
    ``settings.max_abs``) or :class:`~shearer.errors.ConvergenceError` naming the simulated
    time and the degree of freedom; the arrays computed so far are in ``err.partial``.
    """
    if isinstance(system, SecondOrderSystem):
        n = system.n
        q0 = np.zeros(n) if q0 is None else np.ascontiguousarray(q0, dtype=np.float64)
        v0 = np.zeros(n) if v0 is None else np.ascontiguousarray(v0, dtype=np.float64)
        if q0.shape != (n,) or v0.shape != (n,):
            raise ValueError(f"q0, v0: need {n} values each")
        names = system.dof_names
        if isinstance(settings, Newmark | HHT):
            if system.monitor is not None:
                raise ValueError(f"{settings.name}: a step monitor "
                                 "(SecondOrderSystem.monitor) is not supported by the "
                                 "Newmark/HHT kernel; integrate it with RK4() or "
                                 "DormandPrince()")
            if system.mass is not None:
                raise ValueError(
                    f"{settings.name}: a state- or time-dependent mass matrix "
                    "(SecondOrderSystem.mass) is not supported by the Newmark/HHT kernel; "
                    "integrate it with RK4() or DormandPrince()")
            from .newmark import newmark_kernel

            T, Q, V, A, info = newmark_kernel(
                system.M, system.C, system.K, system.nonlinear, system.force,
                system.params, q0, v0, float(grid.t0), float(grid.dt), grid.nsteps,
                grid.save_every, float(settings.beta), float(settings.gamma),
                float(settings.alpha), float(settings.rtol), float(settings.atol),
                int(settings.max_iter), float(settings.max_abs),
                int(settings.newton == "full"), float(settings.contraction_limit),
                _or(system.stiffness, constant_stiffness), int(system.stiffness is not None),
                int(system.stiffness_segments),
            )
            stats = {"newton_iterations": int(info[3]), "factorizations": int(info[4]),
                     "linear_factorizations": int(info[5]), "steps": grid.nsteps}
            sol = Solution(t=T, names=names, solver=settings.name, q=Q, v=V, a=A,
                           stats=stats)
            if info[0] != 0:
                step = int(info[1])
                dof = names[int(info[2])] if info[2] >= 0 and info[0] != 4 else None
                _raise(int(info[0]), grid.t0 + step * grid.dt, dof, step, settings, sol)
            return sol
        Mlu, piv = lu_factor_np(system.M)
        y0_ = np.concatenate([q0, v0])
        args = (1, no_rhs, Mlu, piv, system.C, system.K, system.nonlinear, system.force,
                system.params, y0_)
        var = (1 if system.mass is not None else 0) | (2 if system.stiffness is not None
                                                        else 0)
        var_args = (var, _or(system.mass, constant_mass),
                    _or(system.stiffness, constant_stiffness), system.M)
        acc = np.zeros(system.monitor_size if system.monitor is not None else 0)
        mon_args = (_or(system.monitor, no_monitor), acc)
        state_names = names
    elif isinstance(system, FirstOrderSystem):
        if isinstance(settings, Newmark | HHT):
            raise ValueError(f"{settings.name}: needs a second-order system")
        y0_ = np.zeros(system.n) if y0 is None else np.ascontiguousarray(y0, dtype=np.float64)
        if y0_.shape != (system.n,):
            raise ValueError(f"y0: need {system.n} values")
        args = (0, system.rhs, _DUMMY_MAT, _DUMMY_PIV, _DUMMY_MAT, _DUMMY_MAT, no_nonlinear,
                zero_force, system.params, y0_)
        var_args = (0, constant_mass, constant_stiffness, _DUMMY_MAT)
        acc = np.zeros(0)
        mon_args = (no_monitor, acc)
        state_names = system.state_names
    else:
        raise TypeError(f"unknown system type {type(system).__name__}")

    if isinstance(settings, RK4) or (isinstance(settings, DormandPrince)
                                     and not settings.adaptive):
        from .runge_kutta import DP_A, DP_B, DP_C, RK4_A, RK4_B, RK4_C, erk_fixed_kernel

        if isinstance(settings, RK4):
            tab = (RK4_A, RK4_B, RK4_C)
        else:
            tab = (np.ascontiguousarray(DP_A), np.ascontiguousarray(DP_B), DP_C)
        T, Y, D, info = erk_fixed_kernel(*tab, *args, float(grid.t0), float(grid.dt),
                                         grid.nsteps, grid.save_every,
                                         float(settings.max_abs), *var_args, *mon_args)
        stats = {"rhs_evaluations": int(info[3]), "mass_factorizations": int(info[4]),
                 "steps": grid.nsteps}
        t_fail = grid.t0 + int(info[1]) * grid.dt
    elif isinstance(settings, DormandPrince):
        from .runge_kutta import DP_A, DP_B, DP_E, DP_P, dopri_kernel

        dt_out = grid.dt * grid.save_every
        nout = grid.nsteps // grid.save_every
        T, Y, D, info, tinfo = dopri_kernel(
            *args, float(grid.t0), float(dt_out), int(nout), float(settings.rtol),
            float(settings.atol), float(settings.h0), float(min(settings.h_max, 1e300)),
            float(settings.safety), float(settings.min_factor), float(settings.max_factor),
            int(settings.max_steps), float(settings.max_abs), DP_A, DP_B, DP_E,
            np.ascontiguousarray(DP_P, dtype=np.float64), *var_args, *mon_args,
        )
        stats = {"rhs_evaluations": int(info[3]), "accepted_steps": int(info[1]),
                 "rejected_steps": int(info[4]), "mass_factorizations": int(info[5])}
        t_fail = float(tinfo[0])
    else:
        raise TypeError(f"unknown solver settings {type(settings).__name__}")

    if isinstance(system, SecondOrderSystem):
        n = system.n
        sol = Solution(t=T, names=state_names, solver=settings.name, q=Y[:, :n],
                       v=Y[:, n:], a=D[:, n:], stats=stats,
                       monitor=acc if acc.size else None)
    else:
        sol = Solution(t=T, names=state_names, solver=settings.name, y=Y, dydt=D,
                       stats=stats)
    if info[0] != 0:
        idx = int(info[2])
        if isinstance(system, SecondOrderSystem) and idx >= 0:
            n = system.n
            dof = state_names[idx % n] + ("" if idx < n else " (velocity)")
        else:
            dof = state_names[idx] if idx >= 0 else None
        _raise(int(info[0]), t_fail, dof, int(info[1]), settings, sol)
    return sol
