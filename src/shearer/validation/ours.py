"""Our values for the published cases, each model run once at the papers' base condition.

Targets (the ``target`` column of the case tables):

* ``drum-loads``: ``traditional:V:D`` / ``corrected:V:D`` -- our traditional mean drum
  load and that times k_v (000 Eq. (2)) at V m/min in direction D (x, y, z), from
  :func:`shearer.loads.model.table_comparison` (what ``shearer loads compare`` prints), kN.
* any model of the registry (``traction-swing``, ``vertical-pitch``, ``cutting-arm``,
  plug-ins): ``DOF:STAT`` -- a column of the run's summary on the model's default preset
  (in the case's ``variant`` of the printed/physical laws, :mod:`shearer.models.variants`;
  one run per model and variant)
  (machine models at v = 3 m/min, f = 3, pitch 0 on ``mg500-1130wd``): ``dominant_hz``
  and ``welch_hz`` (Hz, of the acceleration for the machine models; every ``*_hz`` in
  Hz), ``acc_mean`` / ``acc_rms`` (DOF unit
  / s^2), ``*_s`` in s, others in the DOF unit; the cutting arm's DOFs are its groups,
  e.g. ``theta_g2:transient_duration_s`` (s).

``config`` (``shearer validate --config FILE``): a user configuration file, typically one
that ``extends`` the ``mg500-1130wd`` machine description (``calibrated.toml`` of
``shearer calibrate``, ``src/shearer/loads/data/average-chip-loads.toml``). It replaces the
default preset of the drum loads and of every model that reads the machine description
(a model with ``known_sections``: traction-swing, vertical-pitch); the other models (the
002 cutting arm, cugh) keep their own presets. A file that does not fit a model is a
ConfigError naming the file, the key and the reason.

``seeds`` (``shearer validate --seeds N``): the models of the machine description run on
N load seeds (``stochastic.seed`` of the configuration and the next N - 1) and every
summary statistic is the mean over them -- the seed mean that ``shearer calibrate``
fits (its objective averages over seeds); 1 (default): one run on the configured seed.
"""

from __future__ import annotations

from collections.abc import Callable

import pandas as pd

from ..config.machine import MACHINE_SECTIONS
from ..errors import ConfigError, ShearerError

#: The base operating condition of 000 Table 6 and 001 Table 7.
BASE = {"condition.traction_speed": "3 m/min", "condition.hardness": 3.0,
        "operation.pitch": "0 deg"}


class Outcome:
    """Our value (SI or the target's unit) or the reason there is none."""

    def __init__(self, value: float | None = None, unit: str = "", error: str = ""):
        self.value, self.unit, self.error = value, unit, error


def _drum_loads(duration, config=None) -> Callable[[str], Outcome]:
    from ..config.loader import load_config
    from ..loads.config import LoadsConfig
    from ..loads.correction import SHIPPED_TABLE, read_correction_table
    from ..loads.model import table_comparison

    loaded = load_config(LoadsConfig, preset=None if config else "mg500-1130wd",
                         path=config, model="loads", known_sections=MACHINE_SECTIONS)
    cmp = table_comparison(loaded.settings, read_correction_table(SHIPPED_TABLE))

    def get(target: str) -> Outcome:
        kind, v, d = _split(target, 3)
        col = {"traditional": "traditional_ours_kN", "corrected": "corrected_ours_kN"}.get(kind)
        sel = cmp[(cmp.speed_m_per_min == float(v)) & (cmp.direction == d)]
        if col is None or sel.empty:
            raise ConfigError(f"no drum-load value {target!r}", key="target")
        return Outcome(float(sel[col].iloc[0]), "kN")

    return get


def _model_run(name: str, duration, variant: str = "", config=None,
               seeds: int = 1) -> Callable[[str], Outcome]:
    """A model of the registry run once on its default preset (or, for a model of the
    machine description, on ``config``) at the base condition (where its configuration
    has the keys), in ``variant``: targets ``DOF:STAT`` of its summary."""
    from ..models.pipeline import run_model
    from ..models.registry import get_model
    from ..models.variants import variant_overrides

    model = get_model(name)
    over = {k: v for k, v in BASE.items() if model.known_sections}
    over.update(variant_overrides(name, variant))
    if model.known_sections:  # --duration: the machine models' runs (the others keep theirs)
        over.update(model.duration_overrides(duration))
    config = config if model.known_sections else None
    loaded = model.load(None, config, over)
    summary = run_model(model, loaded).summary
    if model.known_sections and seeds > 1:  # the seed mean of every statistic
        start = int(loaded.settings.stochastic.seed)
        runs = [summary] + [run_model(model, model.load(None, config, {
            **over, "stochastic.seed": start + i})).summary for i in range(1, seeds)]
        mean = pd.concat(runs).groupby("dof", sort=False).mean(numeric_only=True)
        summary = mean.reset_index().merge(summary[["dof", "unit"]], on="dof")

    def get(target: str) -> Outcome:
        dof, stat = _split(target, 2)
        sel = summary[summary.dof == dof]
        if sel.empty or stat not in summary:
            raise ConfigError(f"no summary value {target!r} of {name}", key="target")
        r = sel.iloc[0]
        unit = ("Hz" if stat.endswith("_hz") else "s" if stat.endswith("_s") else
                f"{r.unit}/s^2" if stat.startswith("acc_") else
                "" if stat in ("damping_ratio", "settled") else r.unit)
        return Outcome(float(r[stat]), unit)

    return get


def _split(target: str, n: int) -> list[str]:
    parts = target.split(":")
    if len(parts) != n:
        raise ConfigError(f"target {target!r} must have {n} parts separated by ':'",
                          key="target")
    return parts


def _runner(model: str, variant: str = "", config=None, seeds: int = 1) -> Callable:
    if model == "drum-loads":
        return lambda d: _drum_loads(d, config)
    if model == "cugh":  # 004 end to end: CONDITION:DOF:STAT (shearer.cugh.validation)
        from ..cugh.validation import runner

        return runner
    return lambda d: _model_run(model, d, variant, config, seeds)


def compute(cases: pd.DataFrame, duration: float | None = None,
            progress: Callable[[str], None] | None = None, config=None,
            seeds: int = 1) -> list[Outcome]:
    """Our value for each case row (in row order). A model that fails to run (divergence,
    an error of the toolkit) gives every case of that model (and variant) an Outcome with
    the error. ``config``: a configuration file for the drum loads and the models of the
    machine description; ``seeds``: the seed mean of their statistics over that many load
    seeds (module docstring)."""
    getters: dict[tuple[str, str], Callable[[str], Outcome] | str] = {}
    out = []
    for r in cases.itertuples():
        variant = getattr(r, "variant", "") or ""
        key = (r.model, variant)
        if key not in getters:
            if progress:
                progress(r.model + (f" ({variant})" if variant else ""))
            try:
                getters[key] = _runner(r.model, variant, config, seeds)(duration)
            except ConfigError:
                raise
            except ShearerError as exc:
                getters[key] = f"{r.model} run failed: {exc}"
        g = getters[key]
        out.append(Outcome(error=g) if isinstance(g, str) else g(r.target))
    return out
