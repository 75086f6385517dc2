"""Runs of the vertical-pitch model: time histories, summary, modes."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ...config.loader import LoadedConfig, load_config
from ...results import RunResult, provenance_attrs
from ..common import modes_table as common_modes
from ..common import steady_summary
from .config import VerticalPitchConfig
from .kernel import pin_forces_core
from .matrices_generated import DOF_NAMES
from .model import VerticalPitch, static_pin_load
from .parameters import DOF_LONG_NAMES, DOF_UNITS


def load(preset=None, path=None, overrides=None) -> LoadedConfig:
    return load_config(VerticalPitchConfig, preset=None if path else (preset or "mg500-1130wd"),
                       path=path, overrides=overrides, model="vertical-pitch")


def pin_forces(model: VerticalPitch, q: np.ndarray) -> np.ndarray:
    """(2, nt) contact force of the front and rear rocker-arm pins, N."""
    c, EL = model.pin()
    r = model.config.vertical.traction_length
    out = np.zeros((2, q.shape[0]))
    for k, (i, j, e) in enumerate(((1, 2, 3), (9, 6, 7))):
        s = q[:, i] - q[:, j] - 0.5 * r * q[:, e]
        out[k] = pin_forces_core(np.ascontiguousarray(s), c, EL)
    return out


def run(loaded: LoadedConfig) -> RunResult:
    cfg = loaded.settings
    model = VerticalPitch(cfg)
    sol, _ = model.simulate()
    t = sol.t
    ds = xr.Dataset(
        {"displacement": (("time", "dof"), sol.q), "velocity": (("time", "dof"), sol.v),
         "acceleration": (("time", "dof"), sol.a),
         "pin_force": (("pin", "time"), pin_forces(model, sol.q))},
        coords={"time": t, "dof": list(DOF_NAMES), "pin": ["front", "rear"],
                "unit": ("dof", list(DOF_UNITS)), "long_name": ("dof", list(DOF_LONG_NAMES))})
    ds["displacement"].attrs.update(units="m or rad (see coordinate 'unit')")
    ds["acceleration"].attrs.update(units="m/s^2 or rad/s^2")
    ds["pin_force"].attrs.update(units="N", long_name="rocker-arm pin contact force "
                                 "(001 Eq. 9-14)")
    ds["time"].attrs.update(units="s")
    ds.attrs.update(provenance_attrs(loaded, {"paper": "001_f12735600ecbeec0.txt"}))
    return RunResult(
        ds, steady_summary(sol, DOF_NAMES, DOF_UNITS, cfg.simulation.steady_start))


def modes_table(loaded: LoadedConfig) -> pd.DataFrame:
    model = VerticalPitch(loaded.settings)
    M, _, K = model.matrices(model.pin_tangent(static_pin_load(model)))
    return common_modes(M, K, DOF_NAMES)
