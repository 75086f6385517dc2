"""Force and stress histories of a stored run (``result.nc``, or the ``hot_spots.nc`` of a
``shearer fe transient`` folder) for the parts of a part file.

A part names a variable of the run (``tie_rod_force (rod_span, time)``, ``pin_force (pin,
time)``, ``mesh_force (mesh, time)``, a hot-spot stress) with a selection of its other
coordinates, or a spring element of the model whose force ``k (a . (q_s + q) + offset)``
is rebuilt from the stored displacements ``q`` and the static equilibrium ``q_s`` (the
arm's cantilever spring, whose force no model stores). The element lists come from the
models' own element functions (:data:`ELEMENT_LISTS`), on the settings stored with the run
(``config_json``), so they are the springs the run integrated.
"""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import numpy as np

from ..errors import ConfigError

#: model -> "module:function" returning its spring elements from the physics parameters
ELEMENT_LISTS = {
    "traction-swing": "shearer.models.traction_swing.matrices:elements",
    "vertical-pitch": "shearer.models.vertical_pitch.elements:elements",
}
RESULT_FILE = "result.nc"
#: the hot-spot histories of a ``shearer fe transient`` folder (its sensors in FE_SENSORS_FILE)
FE_HOT_SPOT_FILE = "hot_spots.nc"
FE_SENSORS_FILE = "sensors.nc"


def run_file(folder) -> Path | None:
    """The file a run folder's histories are read from: ``result.nc`` of a ``shearer
    run`` (or of a record), else ``hot_spots.nc`` of a ``shearer fe transient --hot-spots
    K`` (its attrs name the model ``fe-transient`` and the steady start); None if neither."""
    folder = Path(folder)
    for name in (RESULT_FILE, FE_HOT_SPOT_FILE):
        if (folder / name).is_file():
            return folder / name
    return None


def check_run_folder(folder) -> Path:
    """:func:`run_file`, or a :class:`ConfigError` that says what the folder lacks."""
    path = run_file(folder)
    if path is not None:
        return path
    if (Path(folder) / FE_SENSORS_FILE).is_file():
        raise ConfigError(f"a `shearer fe transient` folder without hot spots (no "
                          f"{FE_HOT_SPOT_FILE}): run it again with --hot-spots K (or "
                          "--hot-spot-point X,Y,Z) for stress histories to count",
                          file=str(folder))
    raise ConfigError(f"no {RESULT_FILE} here: give the folder of a `shearer run` (or a "
                      f"study folder with study.zarr, or a `shearer fe transient "
                      f"--hot-spots K` folder with {FE_HOT_SPOT_FILE})", file=str(folder))


def open_run(folder) -> object:
    """The run's Dataset (loaded, file closed) of :func:`run_file`; :class:`ConfigError`
    for a folder that holds no run."""
    import xarray as xr

    path = check_run_folder(folder)
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()
    except (OSError, ValueError) as exc:
        raise ConfigError(f"cannot be read as a run ({exc})", file=str(path)) from None


def steady_slice(ds) -> slice:
    """The samples from the run's steady start (``steady_start_s``) on."""
    t = ds["time"].to_numpy()
    t0 = float(ds.attrs.get("steady_start_s", t[0]))
    i = int(np.searchsorted(t, t0 - 1e-12))
    if i >= t.size - 1:
        i = 0
    return slice(i, None)


def variable_history(ds, variable: str, select: dict, where: str) -> tuple[np.ndarray, str]:
    """The 1-D time history of ``variable`` at ``select`` and its unit."""
    if variable not in ds.data_vars:
        have = ", ".join(v for v in ds.data_vars if "time" in ds[v].dims)
        raise ConfigError(f"the run has no variable {variable!r} (its histories: {have})",
                          file=where, key="source.variable")
    da = ds[variable]
    for dim, label in select.items():
        if dim not in da.dims:
            raise ConfigError(f"{variable} has no dimension {dim!r} (dims: "
                              f"{', '.join(da.dims)})", file=where, key="source.select")
        labels = [str(x) for x in da[dim].to_numpy()]
        if label not in labels:
            raise ConfigError(f"{variable} has no {dim} {label!r} (one of "
                              f"{', '.join(labels)})", file=where, key="source.select")
        da = da.isel({dim: labels.index(label)})
    if da.dims != ("time",):
        raise ConfigError(f"{variable} still has the dimensions {da.dims}: select one "
                          "label of each dimension but time", file=where, key="source.select")
    unit = str(da.attrs.get("units", ""))
    if " or " in unit and "unit" in da.coords:  # mixed m/rad: the selected DOF's own unit
        base = str(da.coords["unit"].item())
        unit = {"displacement": base, "velocity": f"{base}/s",
                "acceleration": f"{base}/s^2"}.get(variable, unit)
    return da.to_numpy().astype(float), unit


def _elements(ds, model_name: str, where: str):
    from ..models.registry import models

    target = ELEMENT_LISTS.get(model_name)
    if target is None:
        raise ConfigError(f"element forces are known for {', '.join(ELEMENT_LISTS)}, not "
                          f"{model_name!r}: name a variable instead", file=where,
                          key="source.element")
    from pydantic import ValidationError

    model = models()[model_name]
    if "displacement" not in ds or "config_json" not in ds.attrs:
        raise ConfigError("element forces need a simulated run's displacements and "
                          "configuration (config_json); this folder has none (a record?)",
                          file=where, key="source.element")
    stored = json.loads(ds.attrs["config_json"])
    try:
        settings = model.schema.model_validate(stored)
    except (ValueError, ValidationError) as exc:
        settings = _over_preset(model, stored, str(ds.attrs.get("preset", "")))
        if settings is None:
            raise ConfigError(f"the run's stored configuration is not one of {model_name} "
                              f"({str(exc).splitlines()[0]})", file=where,
                              key="source.element") from None
    mod, fn = target.split(":")
    elements = getattr(importlib.import_module(mod), fn)(model.physics(settings).parameters())
    return {e.name: e for e in elements if hasattr(e, "k")}


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(base[k], v) if isinstance(v, dict) and isinstance(
            base.get(k), dict) else v
    return out


def _over_preset(model, stored: dict, preset: str):
    """The stored configuration over the run's preset as the schema is now: a run made
    before a setting was added to the schema still gives its springs (every value the
    run stored is kept; only the new settings come from the preset). None if that fails
    too."""
    from pydantic import ValidationError

    try:
        base = model.load(preset or None).settings.model_dump(mode="json")
        return model.schema.model_validate(_merge(base, stored))
    except (ConfigError, ValueError, ValidationError):
        return None


def element_force(ds, element: str, where: str) -> np.ndarray:
    """Force history ``k (a . (q_s + q) + offset)`` (N) of the spring ``element``."""
    model_name = str(ds.attrs.get("model", ""))
    springs = _elements(ds, model_name, where)
    if element not in springs:
        raise ConfigError(f"the {model_name} model has no spring {element!r} (its springs: "
                          f"{', '.join(springs)})", file=where, key="source.element")
    e = springs[element]
    rate = {e.u: 1.0} if isinstance(e.u, str) else dict(e.u)
    dofs = [str(d) for d in ds["dof"].to_numpy()]
    q = ds["displacement"].to_numpy()
    qs = (ds["static_displacement"].to_numpy() if "static_displacement" in ds
          else np.zeros(len(dofs)))
    u = np.full(q.shape[0], float(getattr(e, "offset", 0.0)))
    for dof, a in rate.items():
        j = dofs.index(dof)
        u += a * (q[:, j] + qs[j])
    return e.k * u
