"""Runs of the cutting-arm model: one group or the four-group comparison of 002 Fig. 4.

Statistics are taken over the steady window (the last ``simulation.steady_periods``
excitation periods). ``steady_period_s`` is 1 / dominant frequency of the steady window
(sub-bin estimate, :func:`shearer.analysis.dominant_frequency`); ``transient_duration_s``
is the time after which the response stays within ``simulation.transient_tolerance`` of
the steady half-amplitude, the steady response being the last periods extended backwards
with the excitation period (:func:`shearer.analysis.transient_duration`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ...analysis import steady_period, steady_window, summary_stats, transient_duration
from ...config.loader import LoadedConfig
from ...results import RunResult, provenance_attrs
from .model import CuttingArm

QUANTITIES = {
    "theta": ("rad", "swing angle of the cutting arm about hinge O"),
    "theta_rate": ("rad/s", "swing angular velocity"),
    "theta_acc": ("rad/s^2", "swing angular acceleration"),
}


def _group_run(arm: CuttingArm):
    sol = arm.simulate()
    t = sol.t
    series = {"theta": sol.q[:, 0], "theta_rate": sol.v[:, 0], "theta_acc": sol.a[:, 0]}
    parts = arm.closed_form(t)
    sim = arm.config.simulation
    T = arm.excitation_period
    dt = float(t[1] - t[0])
    mask = steady_window(t, periods=sim.steady_periods, period=T)
    rows = []
    exact = parts.total
    cf_err = float(np.max(np.abs(series["theta"] - exact)) / np.max(np.abs(exact)))
    for name, (unit, _long) in QUANTITIES.items():
        x = series[name]
        st = summary_stats(x[mask], dt)
        rows.append({
            "group": arm.group, "quantity": name, "unit": unit, **st,
            "steady_period_s": steady_period(x, dt, window_mask=mask),
            "transient_duration_s": transient_duration(
                t, x, T, tol=sim.transient_tolerance, steady_periods=sim.steady_periods),
            "natural_hz": arm.natural_frequency,
            "damping_ratio": arm.damping_ratio,
            "excitation_period_s": T,
            "closed_form_rel_error": cf_err if name == "theta" else np.nan,
        })
    data = {
        **{k: ("time", v) for k, v in series.items()},
        "theta_forced": ("time", parts.forced),
        "theta_damped_free": ("time", parts.damped_free),
        "theta_free": ("time", parts.free),
        "cylinder_displacement": ("time", arm.lever * series["theta"]),
        "cylinder_force": ("time", arm.cylinder_force(series["theta"], series["theta_rate"])),
    }
    return t, data, rows, sol.stats


_VAR_ATTRS = {
    **{k: {"units": u, "long_name": ln} for k, (u, ln) in QUANTITIES.items()},
    "theta_forced": {"units": "rad", "long_name": "closed form: forced part (002 Eq. 16)"},
    "theta_damped_free": {"units": "rad",
                          "long_name": "closed form: damped free part from initial state"},
    "theta_free": {"units": "rad", "long_name": "closed form: free vibration excited by the load"},
    "cylinder_displacement": {"units": "m", "long_name": "lift cylinder displacement x_h (Eq. 23)"},
    "cylinder_force": {"units": "N",
                       "long_name": "lift cylinder force (static + k_h x_h + c_h x_h')"},
}


def run_groups(loaded: LoadedConfig, groups: list[int]) -> RunResult:
    """Simulate each group; one Dataset with a ``group`` dimension."""
    all_rows = []
    per_group = []
    t_ref = None
    stats = {}
    for g in groups:
        arm = CuttingArm.from_loaded(loaded, g)
        t, data, rows, st = _group_run(arm)
        t_ref = t if t_ref is None else t_ref
        per_group.append(data)
        all_rows.extend(rows)
        stats[g] = st
    ds = xr.Dataset(
        {k: (("group", "time"), np.stack([d[k][1] for d in per_group])) for k in per_group[0]},
        coords={"group": ("group", np.array(groups)), "time": ("time", t_ref)},
    )
    for k, a in _VAR_ATTRS.items():
        ds[k].attrs.update(a)
    ds["time"].attrs.update(units="s", long_name="time")
    ds["group"].attrs.update(long_name="cylinder stiffness/damping group (002 Table 2)")
    sim = loaded.settings.simulation
    ds.attrs.update(provenance_attrs(loaded, {
        "solver": sim.solver, "dt_s": sim.dt, "duration_s": sim.duration,
        "paper": "002_b21e3076289ec13e.txt",
        "equations": "002 Eq. (18)-(27), closed form Eq. (16)",
        "transient_criterion": f"stays within {sim.transient_tolerance:g} of the steady "
                               "half-amplitude (docs/models/cutting_arm.md)",
    }))
    return RunResult(dataset=ds, summary=pd.DataFrame(all_rows))
