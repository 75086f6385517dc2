"""The one run pipeline: any registered model plus a loaded configuration -> RunResult.

``run_model(model, loaded)``:

1. ``model.simulation(settings)`` -- compiled system, solver settings, time grid, initial
   state;
2. :func:`shearer.solvers.solve` -- a run that diverges raises
   :class:`~shearer.errors.SimulationError` with the time and the DOF; the arrays up to
   the failure travel on the error (``err.partial``, ``err.dof_names``) so the command
   line can save them;
3. :func:`dataset` -- displacement, velocity and acceleration over (time, dof) with
   units on every variable, the DOF coordinates ``unit`` and ``long_name``, the model's
   derived :class:`~shearer.models.base.Output` s, and one attrs layout for all models
   (:data:`ATTR_KEYS`);
4. ``model.summary(settings, sol)`` -- one row per DOF with the model's statistics.

Every statistic and every figure is computed from every integration step. What is
*stored* (``result.nc``, :meth:`shearer.results.RunResult.write`) may be thinned to an
output rate (:func:`stored_dataset`: ``shearer run --output-rate``, default the model's
:attr:`~shearer.models.base.Model.output_rate`, :data:`DEFAULT_OUTPUT_RATE` = 1 kHz
unless the model states another; ``full`` keeps every step), after an anti-aliasing
low-pass (:mod:`shearer.analysis.decimate`); its attributes ``output_rate_hz``,
``output_stride`` and ``output_filter`` say which samples were kept and how.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import xarray as xr

from ..errors import ConfigError, SimulationError
from ..results import RunResult, provenance_attrs
from .base import DEFAULT_OUTPUT_RATE, Dof, Model  # noqa: F401 (re-exported)

#: spellings of "store every step"
FULL_RATE = ("full", "all", "every")


class _DaskArrayType(type):
    """``isinstance(x, DaskArrayIfImported)`` is ``isinstance(x, dask.array.Array)`` once
    dask.array is imported, and False before (no object can be a dask array then)."""

    def __instancecheck__(cls, obj) -> bool:
        mod = sys.modules.get("dask.array")
        return mod is not None and isinstance(obj, mod.Array)

    def __subclasscheck__(cls, sub) -> bool:
        mod = sys.modules.get("dask.array")
        return mod is not None and issubclass(sub, mod.Array)


class DaskArrayIfImported(metaclass=_DaskArrayType):
    """The type xarray checks a Variable's data against for "is it a dask array"."""


def lazy_dask_check() -> bool:
    """Let xarray ask "is this a dask array" without importing dask.array.

    Every ``xr.Variable`` asks, and xarray answers by importing ``dask.array`` when dask
    is installed (``xarray.namedarray.pycompat.array_type("dask")``): 0.3-0.7 s of every
    ``shearer run``, which holds numpy arrays only. The answer is given by
    :class:`DaskArrayIfImported` instead, the same answer for every object (nothing is a
    dask array before dask.array is imported; after, the real check). Nothing is changed
    where dask.array is already imported, xarray has already asked, or its layout is not
    the one known here. dask itself is not imported for this (its version is read from
    its installed metadata when nobody has imported it: pint does today, in
    ``shearer.config.units``). True when installed."""
    if "dask.array" in sys.modules:
        return False
    try:
        from importlib.util import find_spec

        from packaging.version import Version
        from xarray.namedarray import pycompat

        cache = pycompat._cached_duck_array_modules
        if "dask" in cache or find_spec("dask") is None:
            return False
        dask = sys.modules.get("dask")
        if dask is not None:
            version = dask.__version__
        else:
            from importlib.metadata import version as installed_version

            version = installed_version("dask")
        entry = object.__new__(pycompat.DuckArrayModule)
        entry.module, entry.version = dask, Version(version)
        entry.type, entry.available = (DaskArrayIfImported,), True
    except (ImportError, AttributeError, TypeError, ValueError):  # pragma: no cover
        return False  # (importlib.metadata's PackageNotFoundError is an ImportError)
    cache["dask"] = entry
    return True


lazy_dask_check()


def output_rate_hz(rate, key: str = "output_rate") -> float | None:
    """An output rate as Hz (a number, or a string with a frequency unit: ``"1 kHz"``,
    ``"500 Hz"``); None for every step (``None`` or ``"full"``). :class:`ConfigError`
    naming ``key`` for anything else."""
    if rate is None or (isinstance(rate, str) and rate.strip().lower() in FULL_RATE):
        return None
    from ..config.units import parse_quantity

    try:
        hz = parse_quantity(rate, "Hz")
    except ValueError as exc:
        raise ConfigError(f"{exc} (an output rate in Hz, e.g. '1 kHz', or 'full' for every "
                          "step)", file="command line", key=key) from None
    if not hz > 0:
        raise ConfigError(f"must be > 0 Hz, or 'full' for every step (got {rate})",
                          file="command line", key=key)
    return hz


def output_stride(rate, dt: float, key: str = "output_rate") -> int:
    """Steps between stored samples: the largest whole number of steps of ``dt`` whose
    rate is still at least ``rate`` (1: every step; a rate above 1/dt keeps every
    step)."""
    hz = output_rate_hz(rate, key)
    if hz is None:
        return 1
    return max(1, int(math.floor(1.0 / (hz * float(dt)) * (1.0 + 1e-9))))


def stored_dataset(ds: xr.Dataset, rate=None, key: str = "output_rate") -> xr.Dataset:
    """``ds`` as written to ``result.nc``: every ``stride`` th sample of every variable
    over ``time`` (the first sample, t0, always kept; ``stride`` from the spacing of the
    samples ``ds`` holds, which is the integrator's step ``dt_s`` unless the model keeps
    fewer, as the chain haulage's ``simulation.max_samples`` does), with the attributes
    ``output_rate_hz`` (of what is stored), ``output_stride`` (integration steps per
    stored sample) and ``output_filter``. Thinned histories are low-pass filtered first
    (:func:`shearer.analysis.decimate.decimate`: nothing above the stored Nyquist
    frequency folds into what is stored; content above about 0.6 of it is removed).
    ``ds`` itself is not changed."""
    n = ds.sizes.get("time", 0)
    dt = float(ds.attrs.get("dt_s", float("nan")))
    h = float(ds.time[1] - ds.time[0]) if n > 1 else dt  # spacing of the samples held
    if not (math.isfinite(h) and h > 0):
        h = dt
    kept = max(1, round(h / dt)) if math.isfinite(dt) and dt > 0 else 1  # by the model
    stride = output_stride(rate, h, key) if math.isfinite(h) and h > 0 else 1
    out = ds.isel(time=slice(None, None, stride)) if stride > 1 else ds.copy(deep=False)
    note = "none (every sample held)"
    if stride > 1:
        from ..analysis.decimate import CUTOFF, decimate, lowpass_taps

        for name, var in ds.data_vars.items():
            if "time" in var.dims:
                out[name] = var.copy(data=None, deep=False).isel(
                    time=slice(None, None, stride)).copy(
                    data=decimate(var.values, stride, var.dims.index("time")))
        note = (f"zero-phase FIR low-pass before thinning (Hamming windowed sinc, "
                f"{lowpass_taps(stride).size} taps, cut-off "
                f"{CUTOFF * 0.5 / (stride * h):.6g} Hz = {CUTOFF:g} x the stored Nyquist "
                "frequency, unit gain at 0 Hz; shearer.analysis.decimate)")
    out.attrs = {**ds.attrs, "output_rate_hz": 1.0 / (stride * h),
                 "output_stride": stride * kept, "output_filter": note}
    return out


#: attributes every run result carries (in this order), whatever the model
ATTR_KEYS = ("software", "created", "python", "config_origin", "preset", "preset_model",
             "model", "model_title", "paper", "solver", "dt_s", "duration_s",
             "steady_start_s", "config_json", "provenance_json")


def _units(dofs: tuple[Dof, ...]) -> tuple[str, str, str]:
    """Units of displacement, velocity and acceleration: one unit when every DOF shares
    it, else the pattern the report reads (``m or rad (see coordinate 'unit')``)."""
    units = sorted({d.unit for d in dofs})
    if len(units) == 1:
        u = units[0]
        return u, f"{u}/s", f"{u}/s^2"
    return (" or ".join(units) + " (see coordinate 'unit')",
            " or ".join(f"{u}/s" for u in units), " or ".join(f"{u}/s^2" for u in units))


def dataset(model: Model, loaded, sol, sim) -> xr.Dataset:
    """The run's Dataset (see the module docstring)."""
    settings = loaded.settings
    dofs = model.dofs(settings)
    names = [d.name for d in dofs]
    ud, uv, ua = _units(dofs)
    data = {
        "displacement": (("time", "dof"), sol.q, {"units": ud, "long_name": "displacement"}),
        "velocity": (("time", "dof"), sol.v, {"units": uv, "long_name": "velocity"}),
        "acceleration": (("time", "dof"), sol.a, {"units": ua, "long_name": "acceleration"}),
    }
    coords = {"time": ("time", sol.t, {"units": "s", "long_name": "time"}),
              "dof": ("dof", names),
              "unit": ("dof", [d.unit for d in dofs]),
              "long_name": ("dof", [d.long_name for d in dofs])}
    for out in model.outputs(settings, sol):
        if out.name in data:
            raise ValueError(f"{model.name}: output {out.name!r} defined twice")
        for dim in out.dims:
            if dim in ("time", "dof"):
                continue
            labels = out.coords.get(dim)
            if labels is None:
                raise ValueError(f"{model.name}: output {out.name!r} has no labels for "
                                 f"dimension {dim!r}")
            if dim in coords and list(coords[dim][1]) != list(labels):
                raise ValueError(f"{model.name}: dimension {dim!r} labelled twice "
                                 "differently")
            coords[dim] = (dim, list(labels))
        data[out.name] = (out.dims, np.asarray(out.data),
                          {"units": out.units, "long_name": out.long_name})
    ds = xr.Dataset({k: xr.Variable(d, v, a) for k, (d, v, a) in data.items()},
                    coords={k: xr.Variable(c[0], c[1], *(c[2:] or ())) for k, c in
                            coords.items()})
    grid = sim.grid
    extra = {"preset_model": loaded.preset.get("model", ""), "model": model.name,
             "model_title": model.title, "paper": model.paper,
             "solver": getattr(sim.solver, "name", type(sim.solver).__name__),
             "dt_s": float(grid.dt), "duration_s": float(grid.duration)}
    try:
        extra["steady_start_s"] = float(model.steady_start(settings))
    except AttributeError:
        extra["steady_start_s"] = float("nan")
    attrs = provenance_attrs(loaded, extra)
    attrs.update({k: v for k, v in model.attrs(settings).items() if k not in attrs})
    ds.attrs.update({k: attrs[k] for k in ATTR_KEYS if k in attrs})
    ds.attrs.update({k: v for k, v in attrs.items() if k not in ATTR_KEYS})
    return ds


def _built(build, settings, name: str):
    """``build(settings)``, a numerical failure while the system is built (a law outside
    its range, a matrix that is not finite) turned into a ConfigError: the values are
    legal one by one but give no system to integrate (the command line: exit 2)."""
    try:
        return build(settings)
    except (ArithmeticError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(f"the configuration gives no valid {name} system "
                          f"({type(exc).__name__}: {exc})", key="model") from None


def simulate(model: Model, settings):
    """Integrate the model's system; returns ``(Solution, Simulation)``."""
    from ..solvers import solve

    sim = _built(model.simulation, settings, model.name)
    dofs = model.dofs(settings)
    if len(dofs) != sim.system.n:
        raise ValueError(f"{model.name}: {len(dofs)} DOFs declared, the system has "
                         f"{sim.system.n}")
    try:
        sol = solve(sim.system, sim.solver, sim.grid, q0=sim.q0, v0=sim.v0)
    except SimulationError as exc:
        exc.dof_names = [d.name for d in dofs]
        raise
    return sol, sim


#: the output rate that stands for the model's own (:attr:`Model.output_rate`)
MODEL_RATE = "model"


def model_rate(model: Model, rate):
    """``rate``, or the model's default output rate where ``rate`` is ``"model"``
    (:data:`MODEL_RATE`; a model without one: :data:`DEFAULT_OUTPUT_RATE`)."""
    if isinstance(rate, str) and rate.strip().lower() == MODEL_RATE:
        return getattr(model, "output_rate", DEFAULT_OUTPUT_RATE)
    return rate


def run_model(model: Model, loaded, *, output_rate=None, compression: int = 0) -> RunResult:
    """One run of ``model`` on ``loaded`` (a :class:`~shearer.config.loader.LoadedConfig`
    of the model's schema). The result holds every step; ``output_rate`` (Hz, ``"1 kHz"``;
    None or ``"full"``: every step; ``"model"``: the model's :attr:`Model.output_rate`)
    and ``compression`` (zlib level 0-9, 0 none) are what
    :meth:`~shearer.results.RunResult.write` stores (checked here, before the run)."""
    if not isinstance(loaded.settings, model.schema):
        raise ConfigError(f"is a configuration of {type(loaded.settings).__name__}, not of "
                          f"the {model.name!r} model", file=loaded.origin, key="model")
    output_rate = model_rate(model, output_rate)
    output_rate_hz(output_rate)
    compression = compression_level(compression)
    try:
        sol, sim = simulate(model, loaded.settings)
        ds = dataset(model, loaded, sol, sim)
        summary = model.summary(loaded.settings, sol)
    except ConfigError as exc:  # a value the model refuses: say where it came from
        if exc.file:
            raise
        param = loaded.params.get(exc.key or "")
        cli = param is not None and param.source == "command line"
        raise ConfigError(exc.reason, file="command line" if cli else loaded.origin,
                          key=exc.key) from None
    missing = [c for c in ("dof", "unit", *model.statistics) if c not in summary]
    if missing:
        raise ValueError(f"{model.name}: summary lacks {', '.join(missing)}")
    return RunResult(ds, summary, model=model.name, loaded=loaded, output_rate=output_rate,
                     compression=compression)


def compression_level(level, key: str = "compression") -> int:
    """A zlib level 0-9 (0: no compression); :class:`ConfigError` naming ``key``."""
    if isinstance(level, bool) or not isinstance(level, int) or not 0 <= level <= 9:
        raise ConfigError(f"must be a zlib level from 0 (none) to 9 (got {level!r})",
                          file="command line", key=key)
    return level
