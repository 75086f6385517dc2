"""The model protocol: what every model of the toolkit declares and computes.

A model is a frozen, stateless description (class attributes: name, paper, preset,
schema, statistics, options) plus a few compute methods over its validated settings.
The platform does everything else in one place: loading a configuration
(:meth:`Model.load`), the run pipeline (:func:`shearer.models.pipeline.run_model`:
integrate, build the Dataset with units on every variable, the attrs layout, the summary),
the command line (``shearer run/modes/sweep MODEL``, generated from the registry), the
studies engine, validation and reports. A model is found through
:mod:`shearer.models.registry`; third-party models register through the entry-point
group ``shearer.models``.

What a model must provide (the numbered contract, in the spirit of scipy's ``OdeSolver``):

1. ``name``, ``title``, ``paper``, ``default_preset``, ``schema`` (a frozen pydantic
   model with ``extra="forbid"``) and, for a machine description read by several
   models, ``known_sections``. ``schema`` and ``known_sections`` may be given as
   :class:`lazy` (``schema = lazy("my_package.config:MyConfig")``): imported on first
   use, so that ``shearer --help`` imports no schema (pydantic, pint).
2. :meth:`Model.dofs` -- the degrees of freedom (name, unit, long name); they may depend
   on the settings (the cutting arm's groups).
3. :meth:`Model.simulation` -- the compiled system (:class:`~shearer.solvers.SecondOrderSystem`
   or :class:`~shearer.solvers.FirstOrderSystem`) on its time grid, the solver settings
   and the initial state (the static equilibrium where the model has one).
4. Optional: :meth:`Model.outputs` (derived outputs as :class:`Output`),
   :meth:`Model.summary` (default: :func:`shearer.models.common.steady_summary` over
   ``t >= steady_start``), :meth:`Model.linearise` (M, K for ``modes``),
   :meth:`Model.attrs` (extra result attributes), :meth:`Model.plot` (figures),
   ``options`` (model-specific command-line options as :class:`Option`).

The summary must have one row per DOF with the columns ``dof``, ``unit`` and every name
in ``statistics`` (what studies store). Figures never sit inside physics: ``plot`` is
called by the command line and :class:`shearer.results.RunResult` only.

How to add a model: ``docs/design.md``, section "How to add a model".
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

if TYPE_CHECKING:
    import numpy as np

#: Statistics of :func:`shearer.models.common.steady_summary` (the machine models).
STEADY_STATISTICS = ("mean", "mean_abs", "rms", "p2p", "avg_vibration", "dominant_hz",
                     "welch_hz", "acc_mean", "acc_rms")


class lazy:  # noqa: N801 - used like a value: ``schema = lazy("pkg.config:MyConfig")``
    """A class attribute imported on first use, ``"module:name"`` (``then`` converts the
    value once).

    The registry builds ``shearer --help`` and every ``shearer run/modes/sweep MODEL``
    command from the models' light class attributes (name, title, options); with
    ``schema = lazy("...config:MyConfig")`` that needs no import of the configuration
    schema, and with it of pydantic and pint, until a command loads a configuration.
    """

    def __init__(self, target: str, then: Callable[[Any], Any] | None = None):
        self.target = target
        self.then = then
        self._value: Any = None
        self._done = False

    def __set_name__(self, owner, name: str) -> None:
        self.name = name

    def __get__(self, obj, owner=None):
        if not self._done:
            module, _, attr = self.target.partition(":")
            value = getattr(importlib.import_module(module), attr)
            self._value = value if self.then is None else self.then(value)
            self._done = True
        return self._value


@dataclass(frozen=True)
class Dof:
    """One degree of freedom: name (as in every output), SI unit, long name."""

    name: str
    unit: str
    long_name: str = ""


@dataclass(frozen=True)
class Output:
    """A derived output of a run: data over ``dims`` (``time`` and ``dof`` are the run's
    own axes; other dims take their labels from ``coords``), with units and long name."""

    name: str
    dims: tuple[str, ...]
    data: np.ndarray
    units: str
    long_name: str = ""
    coords: dict[str, Sequence] = field(default_factory=dict)


@dataclass(frozen=True)
class Simulation:
    """What :meth:`Model.simulation` returns: everything :func:`shearer.solvers.solve`
    needs, plus result attributes that describe the numerics."""

    system: Any
    solver: Any
    grid: Any
    q0: np.ndarray | None = None
    v0: np.ndarray | None = None


@dataclass(frozen=True)
class Option:
    """A model-specific option of ``shearer run MODEL`` / ``shearer sweep MODEL``.

    ``--NAME VALUE`` sets the configuration key ``key``; a plain number is read in
    ``unit`` (``"3"`` with unit ``m/min`` becomes ``"3 m/min"``), a string with its own
    unit is passed on as it is. ``minimum``: smallest allowed number (checked on the
    command line). ``kind``: ``"quantity"`` (number or number with unit), ``"int"``,
    ``"float"`` (no unit), ``"str"`` or ``"flag"``; ``to_overrides`` maps the value to overrides
    where one key is not enough.
    """

    name: str
    key: str | None
    help: str
    unit: str = ""
    kind: str = "quantity"
    minimum: float | None = None
    to_overrides: Callable[[Any], dict] | None = None

    def overrides(self, value) -> dict:
        if value is None or value is False:
            return {}
        if self.to_overrides is not None:
            return self.to_overrides(value)
        if self.kind == "quantity" and self.unit:
            return {self.key: quantity_text(value, self.unit)}
        return {self.key: value}


def quantity_text(value, unit: str) -> str | float:
    """``3`` -> ``"3 m/min"``; ``"0.5 ms"`` stays; a float stays a float when no unit."""
    if isinstance(value, int | float):
        return f"{value!r} {unit}" if unit else float(value)
    from ..config.units import UnitParseError, number_text

    text = str(value).strip()
    try:  # a Unicode minus or dash is a minus ("−0.5" read -0.5 rad, not -0.5 deg)
        number = float(number_text(text))
    except (ValueError, UnitParseError):
        return text
    return f"{number!r} {unit}" if unit else number


#: What ``shearer run`` and ``shearer.run`` store in ``result.nc`` by default: 1 kHz, every
#: 10th step of the machine models' 0.1 ms (a 20 s traction-swing run: 8 MB instead of
#: 83 MB), every step of the cutting arm's 1 ms; the statistics and figures use every
#: step (``--output-rate full`` stores them all; :func:`shearer.models.pipeline.stored_dataset`).
DEFAULT_OUTPUT_RATE = "1 kHz"

#: Options every model takes (its ``simulation`` section): time step and duration.
COMMON_OPTIONS = (
    Option("dt", "simulation.dt", "time step, s (or with a unit, e.g. '0.5 ms')", unit="s"),
    Option("duration", "simulation.duration",
           "simulated time, s (or with a unit, e.g. '30 s')", unit="s"),
    Option("solver", "simulation.solver", "integrator (newmark, hht; the cutting arm also "
           "rk4, dopri5)", kind="str"),
)


class Model:
    """Base class of the toolkit's models (see the module docstring for the contract).

    Subclasses are stateless: class attributes describe the model, methods compute from
    the validated settings. One instance is registered per model.
    """

    name: ClassVar[str] = ""
    title: ClassVar[str] = ""
    paper: ClassVar[str] = ""
    default_preset: ClassVar[str] = ""
    schema: ClassVar[type] = object
    known_sections: ClassVar[frozenset[str] | None] = None
    statistics: ClassVar[tuple[str, ...]] = STEADY_STATISTICS
    #: DOFs whose acceleration spectra the run's figures show
    spectra: ClassVar[tuple[str, ...]] = ()
    #: what ``result.nc`` stores by default (``shearer run --output-rate``,
    #: ``shearer.run(output_rate="model")``): above twice the highest frequency of interest
    output_rate: ClassVar[str] = DEFAULT_OUTPUT_RATE
    #: statistics of a single-variable study's figure, and the paper figure it matches
    sweep_statistics: ClassVar[tuple[str, ...]] = ("avg_vibration",)
    sweep_caption: ClassVar[str] = ""
    #: model-specific command-line options (``COMMON_OPTIONS`` come first)
    options: ClassVar[tuple[Option, ...]] = ()
    #: columns printed by ``shearer run`` (column, header, format)
    printed: ClassVar[tuple[tuple[str, str, str], ...]] = (
        ("mean", "mean", ".3e"), ("rms", "rms", ".3e"), ("p2p", "p2p", ".3e"),
        ("dominant_hz", "dominant Hz (acc.)", ".2f"))
    #: print the DOF's unit beside ``printed`` (False where every printed column states
    #: its own unit, e.g. accelerations of a displacement DOF)
    print_unit: ClassVar[bool] = True

    # --- configuration --------------------------------------------------------------
    def load(self, preset: str | None = None, config=None, overrides: dict | None = None):
        """Validate ``preset`` (default :attr:`default_preset`), or a user file ``config``
        (path or :class:`~shearer.config.loader.ConfigText`), plus dotted ``overrides``.
        Raises :class:`~shearer.errors.ConfigError` naming file, key and reason."""
        from ..config.loader import load_config
        from ..errors import ConfigError

        if preset and config:
            raise ConfigError("give a preset or a configuration file, not both",
                              file="command line", key="--preset/--config")
        if not config and not (preset or self.default_preset):  # a plug-in without one
            raise ConfigError(f"the {self.name!r} model ships no preset: give a "
                              "configuration file (--config FILE)", file="command line",
                              key="--config")
        return load_config(self.schema, preset=None if config else (preset or
                                                                     self.default_preset),
                           path=config, overrides=overrides, model=self.name,
                           known_sections=(set(self.known_sections)
                                           if self.known_sections else None))

    #: for a run of another ``--duration``: the steady window starts at
    #: ``min(steady_start_cap, duration / 4)`` s (None: the model's ``simulation`` has no
    #: ``steady_start`` to move)
    steady_start_cap: float | None = None

    def duration_overrides(self, duration) -> dict:
        """Overrides for a shorter or longer run (``--duration``): the duration and,
        where the model has one, a steady window that still fits
        (:attr:`steady_start_cap`)."""
        if duration is None:
            return {}
        if self.steady_start_cap is None:
            return {"simulation.duration": quantity_text(duration, "s")}
        from ..config.units import parse_quantity

        seconds = parse_quantity(quantity_text(duration, "s"), "s")
        return {"simulation.duration": seconds,
                "simulation.steady_start": min(self.steady_start_cap, 0.25 * seconds)}

    def check_options(self, values: dict) -> None:
        """Refuse a combination of command-line options (``values``: option name with
        ``-`` as ``_`` -> value) that cannot go together; :class:`ConfigError`."""

    # --- what a run is ---------------------------------------------------------------
    def dofs(self, settings) -> tuple[Dof, ...]:
        raise NotImplementedError

    def simulation(self, settings) -> Simulation:
        raise NotImplementedError

    def outputs(self, settings, sol) -> list[Output]:
        return []

    def steady_start(self, settings) -> float:
        return float(settings.simulation.steady_start)

    def summary(self, settings, sol):
        from .common import steady_summary

        d = self.dofs(settings)
        start = self.steady_start(settings)
        if not sol.t[-1] >= start:  # an empty window (a shorter --duration, say)
            from ..errors import ConfigError

            raise ConfigError(f"the steady window from {start:g} s starts after the run "
                              f"ends ({sol.t[-1]:g} s; simulation.duration)",
                              key="simulation.steady_start")
        return steady_summary(sol, [x.name for x in d], [x.unit for x in d], start)

    def attrs(self, settings) -> dict:
        """Extra attributes of the result (the platform adds model, paper, solver, dt,
        duration and steady start)."""
        return {}

    def linearise(self, settings):
        """``(M, K)`` of the model linearised about its operating point, or None when
        the model has no modal analysis."""
        return None

    # --- figures (never inside physics) ----------------------------------------------
    def plot(self, result, out: Path) -> dict[str, Path]:
        from ..plots.run import plot_run

        return plot_run(result.dataset, out, self.steady_start(result.settings),
                        spectra=self.spectra or tuple(result.dataset.dof.values[:2]),
                        paper=self.paper[:3])

    def __repr__(self) -> str:
        return f"<model {self.name!r}: {self.title}>"
