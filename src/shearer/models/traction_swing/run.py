"""Runs of the traction-swing model: time histories, summary, modes."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ...config.loader import LoadedConfig, load_config
from ...results import RunResult, provenance_attrs
from ..common import modes_table as common_modes
from ..common import steady_summary
from .calibration import STATIC_WHEEL_LOAD
from .config import MACHINE_SECTIONS, TractionSwingConfig
from .matrices import DOF_LONG_NAMES, DOF_NAMES, DOF_UNITS
from .model import TractionSwing


def load(preset=None, path=None, overrides=None) -> LoadedConfig:
    return load_config(TractionSwingConfig, preset=None if path else (preset or "mg500-1130wd"),
                       path=path, overrides=overrides, model="traction-swing",
                       known_sections=MACHINE_SECTIONS)


def run(loaded: LoadedConfig) -> RunResult:
    cfg = loaded.settings
    model = TractionSwing(cfg)
    sol, _ = model.simulate()
    t = sol.t
    (Ff, Sf), (Fr, Sr) = model.wheel_forces(t, sol.q, sol.v)
    rod_names, rod_forces = model.tie_rod_forces(sol.q)
    ds = xr.Dataset(
        {"displacement": (("time", "dof"), sol.q), "velocity": (("time", "dof"), sol.v),
         "acceleration": (("time", "dof"), sol.a),
         "wheel_force": (("wheel", "time"), np.stack([Ff, Fr])),
         "wheel_state": (("wheel", "time"), np.stack([Sf, Sr])),
         "tie_rod_force": (("rod_span", "time"), rod_forces)},
        coords={"time": t, "dof": list(DOF_NAMES), "wheel": ["front", "rear"],
                "rod_span": rod_names,
                "unit": ("dof", list(DOF_UNITS)),
                "long_name": ("dof", list(DOF_LONG_NAMES))})
    ds["displacement"].attrs.update(units="m or rad (see coordinate 'unit')")
    ds["velocity"].attrs.update(units="m/s or rad/s")
    ds["acceleration"].attrs.update(units="m/s^2 or rad/s^2")
    ds["wheel_force"].attrs.update(units="N", long_name="driving wheel on pin rail")
    ds["wheel_state"].attrs.update(long_name="0 no contact, 1 contact, 2 impact")
    ds["tie_rod_force"].attrs.update(units="N", long_name="tie-rod span force, pre-tension "
                                     "included; 0 when slack (000 Eq. 16-19)")
    ds["time"].attrs.update(units="s")
    ds.attrs.update(provenance_attrs(loaded, {"paper": "000_c1c659a3fc205515.txt",
                                              "solver": cfg.simulation.solver,
                                              "dt_s": cfg.simulation.dt,
                                              "steady_start_s": cfg.simulation.steady_start}))
    summary = steady_summary(sol, DOF_NAMES, DOF_UNITS, cfg.simulation.steady_start)
    return RunResult(ds, summary)


def modes_table(loaded: LoadedConfig) -> pd.DataFrame:
    model = TractionSwing(loaded.settings)
    M, _, K = model.matrices(model.static_wheel_tangent(STATIC_WHEEL_LOAD))
    return common_modes(M, K, DOF_NAMES)
