"""The model contract (:mod:`shearer.models.base`), checked for every registered model.

Parametrised over :func:`shearer.models.registry.names`, so a new model (built in or an
installed plug-in) is covered without a line here. Each case runs the model's own
preset for a short time (:func:`short`); a model without a shipped preset cannot be run
without a user file and is checked by ``tests/models/test_plugin.py`` instead.

1. the Dataset: DOF names, units and long names as declared, units on every variable,
   displacement/velocity/acceleration units from the DOF units, the attrs layout of
   :data:`shearer.models.pipeline.ATTR_KEYS` (also after a netCDF round trip);
   the summary: one row per DOF with ``dof``, ``unit`` and every ``model.statistics``;
2. determinism: the same configuration (and load seed) gives bit-identical arrays, a
   different seed other loads (where the configuration has ``stochastic.seed``);
3. dt-halving: the summary statistics at dt and dt/2 agree within the tolerances of
   :data:`DT_TOLERANCES` (reasons there);
4. bad input: ``shearer run MODEL --config bad.toml`` with an unknown key, or with a
   negative value of a positive field, exits 2 naming the file and the dotted key, with
   no traceback and no result;
5. the linear limit (where ``model.linearise`` gives (M, K)): free vibration of the
   linearised system from a modal initial state stays in its modes at the modal
   frequencies (to the known dispersion of the average-acceleration rule), and the
   proportionally damped, harmonically forced response equals the sum of the
   closed-form modal responses, converging at second order in dt.
"""

from __future__ import annotations

import functools
import json
import math

import numpy as np
import pytest
import scipy.linalg as sl
import xarray as xr
from pydantic import BaseModel
from typer.testing import CliRunner

from shearer.models.pipeline import ATTR_KEYS, run_model
from shearer.models.registry import get_model, names

MODELS = names()

#: the short run of a model that is not listed in :data:`SHORT` (s; its preset's
#: duration when that is shorter)
SHORT_S = 2.0


def _cutting_arm_short(model, settings) -> float:
    """The shortest run the cutting arm summarises: the transient criterion needs one
    excitation period before its steady window of ``simulation.steady_periods``
    periods (:func:`shearer.analysis.transient_duration`), rounded up to 0.1 s."""
    T = model.arms(settings)[0].excitation_period
    return math.ceil((settings.simulation.steady_periods + 1) * T * 10.0) / 10.0


#: per-model short duration (s) from the model and its preset's settings
SHORT = {"cutting-arm": _cutting_arm_short}


def model_of(name):
    model = get_model(name)
    if not model.default_preset:
        pytest.skip(f"{name!r} ships no preset; the contract runs presets (a plug-in "
                    "without one: tests/models/test_plugin.py)")
    return model


@functools.cache
def short(name: str) -> tuple:
    """Overrides (as sorted items) of the short run of model ``name``."""
    model = model_of(name)
    settings = model.load().settings
    if name in SHORT:
        duration = SHORT[name](model, settings)
    else:
        duration = min(float(settings.simulation.duration), SHORT_S)
    return tuple(sorted(model.duration_overrides(duration).items()))


@functools.cache
def _run(name: str, extra: tuple = ()):
    model = model_of(name)
    loaded = model.load(overrides={**dict(short(name)), **dict(extra)})
    return loaded, run_model(model, loaded)


def run(name: str, **extra):
    """The short run of ``name`` with ``extra`` overrides (dotted keys), cached."""
    return _run(name, tuple(sorted(extra.items())))


def dt_of(name: str) -> float:
    return float(run(name)[0].settings.simulation.dt)


# --- 1. Dataset and summary layout -----------------------------------------------------


@pytest.mark.parametrize("name", MODELS)
def test_dataset_dofs_units_and_attrs(name, tmp_path):
    model = model_of(name)
    loaded, res = run(name)
    ds = res.dataset
    dofs = model.dofs(loaded.settings)
    assert len(dofs) >= 1 and len({d.name for d in dofs}) == len(dofs)
    assert list(ds.dof.values) == [d.name for d in dofs]
    assert list(ds["unit"].values) == [d.unit for d in dofs]
    assert list(ds["long_name"].values) == [d.long_name for d in dofs]
    assert all(d.unit for d in dofs), "every DOF needs its unit"

    for var in ("displacement", "velocity", "acceleration"):
        assert ds[var].dims == ("time", "dof"), var
        assert np.all(np.isfinite(ds[var].values)), var
    for var in ds.data_vars:
        assert ds[var].attrs.get("units"), f"data variable {var!r} has no units"
    assert ds.time.attrs.get("units") == "s"
    t = ds.time.values
    assert np.allclose(np.diff(t), dt_of(name), rtol=1e-9)  # every step kept

    # displacement, velocity and acceleration units follow from the DOF units
    units = sorted({d.unit for d in dofs})
    ud, uv, ua = (ds[v].attrs["units"] for v in ("displacement", "velocity", "acceleration"))
    if len(units) == 1:
        (u,) = units
        assert (ud, uv, ua) == (u, f"{u}/s", f"{u}/s^2")
    else:
        # the pattern the report reads: "m or rad (see coordinate 'unit')"
        assert ud.endswith(" (see coordinate 'unit')"), ud
        assert ud.removesuffix(" (see coordinate 'unit')").split(" or ") == units
        assert uv.split(" or ") == [f"{u}/s" for u in units]
        assert ua.split(" or ") == [f"{u}/s^2" for u in units]

    # the attrs layout, the same for every model
    s = loaded.settings
    assert list(ds.attrs)[: len(ATTR_KEYS)] == list(ATTR_KEYS)
    assert ds.attrs["model"] == name == model.name
    assert ds.attrs["model_title"] == model.title and ds.attrs["paper"] == model.paper
    assert ds.attrs["dt_s"] == pytest.approx(float(s.simulation.dt), rel=1e-12)
    assert ds.attrs["duration_s"] == pytest.approx(float(s.simulation.duration), rel=1e-12)
    assert ds.attrs["steady_start_s"] == pytest.approx(model.steady_start(s), rel=1e-12)
    assert 0.0 <= ds.attrs["steady_start_s"] < ds.attrs["duration_s"]
    assert json.loads(ds.attrs["config_json"]) == s.model_dump(mode="json")
    prov = json.loads(ds.attrs["provenance_json"])
    assert {p["key"] for p in prov} == set(loaded.params)
    assert all({"key", "value", "unit", "provenance", "source"} <= set(p) for p in prov)

    # what `shearer run` writes reads back with the same layout
    res.write(tmp_path)
    with xr.open_dataset(tmp_path / "result.nc", engine="h5netcdf") as back:
        assert list(back.dof.values) == [d.name for d in dofs]
        assert list(back.attrs)[: len(ATTR_KEYS)] == list(ATTR_KEYS)
        for var in ds.data_vars:
            assert back[var].attrs["units"] == ds[var].attrs["units"]


@pytest.mark.parametrize("name", MODELS)
def test_summary_one_row_per_dof(name):
    model = model_of(name)
    loaded, res = run(name)
    dofs = model.dofs(loaded.settings)
    s = res.summary
    assert {"dof", "unit", *model.statistics} <= set(s.columns)
    assert list(s.dof) == [d.name for d in dofs]
    assert list(s.unit) == [d.unit for d in dofs]
    values = s[list(model.statistics)].to_numpy(dtype=np.float64)  # what studies store
    assert values.shape == (len(dofs), len(model.statistics))
    assert np.all(np.isfinite(values)), s


# --- 2. determinism ----------------------------------------------------------------------


def _arrays(ds: xr.Dataset) -> dict:
    return {k: ds[k].values for k in [*ds.data_vars, "time"]}


@pytest.mark.parametrize("name", MODELS)
def test_same_configuration_same_arrays(name):
    model = model_of(name)
    loaded, first = run(name)
    again = run_model(model, model.load(overrides=dict(short(name))))  # not the cache
    a, b = _arrays(first.dataset), _arrays(again.dataset)
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    assert first.summary.equals(again.summary)


@pytest.mark.parametrize("name", MODELS)
def test_other_seed_other_loads(name):
    loaded, base = run(name)
    if "stochastic.seed" not in loaded.params:
        pytest.skip(f"{name!r} has no load seed (stochastic.seed)")
    seed = int(loaded.settings.stochastic.seed)
    extra = {"stochastic.seed": seed + 1}
    if "stochastic.enabled" in loaded.params:
        extra["stochastic.enabled"] = True
        if not loaded.settings.stochastic.enabled:  # the base run must be random too
            _, base = run(name, **{"stochastic.enabled": True})
    _, other = run(name, **extra)
    q0, q1 = base.dataset.displacement.values, other.dataset.displacement.values
    # other loads, another response: not a rounding difference
    assert np.max(np.abs(q1 - q0)) > 1e-3 * np.max(np.abs(q0))


# --- 3. dt-halving ------------------------------------------------------------------------

#: How far a statistic may move when dt is halved: (rule, tolerance[, scale column]).
#: Measured at the presets' steps (13-DOF models 0.1 ms over 2 s, steady from 0.5 s;
#: cutting arm 1 ms over 10.3 s), the largest changes were: displacement statistics
#: 4.4e-4 relative (vertical-pitch avg_vibration), acc_rms 1.6e-2 (vertical-pitch
#: eta_y3, whose acceleration is the ~300 Hz pin rattle at 33 steps per period: the
#: least resolved signal of all), acc_mean 8e-5 of acc_rms, dominant frequencies
#: 0.045 bin, the cutting arm's transient end 3e-4 s. The tolerances are a few times
#: those, so that a model whose statistics depend on the step (an unresolved mode, a
#: contact law that needs a smaller step) fails:
#:
#: * ``rel``: ``|a - b| <= tol |b|``. Displacement statistics 2e-3: the average-
#:   acceleration rule is second order and the displacement content lies below 40 Hz,
#:   > 250 steps per period, where its error is ~1e-5; 2e-3 is 4.5x the largest change
#:   seen. acc_rms 5e-2 (3x the largest, the pin rattle above).
#: * ``scaled``: ``|a - b| <= tol |b[scale]|`` for means that may cross zero (mean of
#:   the displacement against its rms, of the acceleration against its rms).
#: * ``bins``: ``|a - b| <= tol / window``, a fraction of the frequency bin of the
#:   steady window (the sub-bin estimator places a clean peak to ~1e-3 bin; a peak that
#:   moves by a quarter bin is not converged, one that jumps to another spectral line
#:   moves by about a bin or more). ``period_bins``: the same on 1 / value.
#: * ``steps``: ``|a - b| <= tol dt`` (dt the larger step): a time found on the record
#:   (the transient end) may move by the sampling, not more.
#: * ``exact``: a constant of the configuration (natural frequency, damping ratio) or a
#:   flag (settled) must not change at all.
DT_TOLERANCES = {
    "mean": ("scaled", 2e-3, "rms"),
    "mean_abs": ("rel", 2e-3),
    "rms": ("rel", 2e-3),
    "p2p": ("rel", 2e-3),
    "avg_vibration": ("rel", 2e-3),
    "dominant_hz": ("bins", 0.25),
    "welch_hz": ("bins", 0.25),
    "acc_mean": ("scaled", 2e-3, "acc_rms"),
    "acc_rms": ("rel", 5e-2),
    "steady_period_s": ("period_bins", 0.25),
    "transient_duration_s": ("steps", 2.0),
    "natural_hz": ("exact", 0.0),
    "damping_ratio": ("exact", 0.0),
    "settled": ("exact", 0.0),
    # chain-haulage (003): mean and peak-to-peak of the DOF rates, the least chain tension
    # at every step; measured over its 2 s start-up at 0.8 ms 7.3e-5 (vel_mean against
    # vel_p2p), 8.4e-4, 1e-8
    "vel_mean": ("scaled", 2e-3, "vel_p2p"),
    "vel_p2p": ("rel", 2e-3),
    "min_tension_n": ("rel", 2e-3),
}


def resolved_hz(dt: float, window: float, tol: float = DT_TOLERANCES["dominant_hz"][1]):
    """Highest frequency whose peak can meet the ``bins`` rule at step ``dt``.

    The average-acceleration rule shifts a mode at f by the relative frequency error
    ``(2 pi f dt)^2 / 12`` (its period elongation); halving dt removes 3/4 of it, so a
    peak moves by ``pi^2 f^3 dt^2 window / 4`` bins from dt to dt/2 even in a linear
    system. Above ``f_res = (4 tol / (pi^2 window dt^2))^(1/3)`` (189 Hz for the machine
    models' 0.1 ms over their 1.5 s steady window) the quarter-bin rule cannot hold at dt,
    whatever the model: such a peak is compared one halving further (dt/2 against dt/4),
    where the same shift is 16x smaller, with that shift allowed on top of the tolerance.
    """
    return (4.0 * tol / (math.pi**2 * window * dt**2)) ** (1.0 / 3.0)


def _dt_failures(model, coarse, fine, dt, finer=None) -> tuple[list[str], list[str]]:
    """Statistics of ``coarse`` (dt) and ``fine`` (dt/2) outside :data:`DT_TOLERANCES`;
    and the DOFs whose dominant peak lies above :func:`resolved_hz` (checked against
    ``finer`` (dt/4) when given)."""
    a = coarse.summary.set_index("dof")
    b = fine.summary.set_index("dof")
    window = coarse.dataset.attrs["duration_s"] - coarse.dataset.attrs["steady_start_s"]
    f_res = resolved_hz(dt, window)
    bad, above = [], []
    for stat in model.statistics:
        rule, tol, *scale = DT_TOLERANCES[stat]
        x, y = a[stat].to_numpy(float), b[stat].to_numpy(float)
        if rule == "rel":
            ok, err = np.abs(x - y) <= tol * np.abs(y), np.abs(x - y) / np.abs(y)
        elif rule == "scaled":
            ref = np.abs(b[scale[0]].to_numpy(float))
            ok, err = np.abs(x - y) <= tol * ref, np.abs(x - y) / ref
        elif rule in ("bins", "period_bins"):
            if rule == "period_bins":
                x, y = 1.0 / x, 1.0 / y
            err = np.abs(x - y) * window
            ok = err <= tol
            if stat == "dominant_hz":  # above the band the step resolves: one halving on
                high = np.maximum(x, y) > f_res
                above += [d for d, h in zip(a.index, high, strict=True) if h]
                if finer is not None:
                    z = finer.summary.set_index("dof")[stat].to_numpy(float)
                    shift = math.pi**2 * np.maximum(y, z) ** 3 * (dt / 2) ** 2 * window / 4
                    err = np.where(high, np.abs(y - z) * window - shift, err)
                    ok = np.where(high, err <= tol, ok)
        elif rule == "steps":
            err = np.abs(x - y) / dt
            ok = err <= tol
        else:
            ok, err = x == y, np.abs(x - y)
        for dof, good, e, u, v in zip(a.index, ok, err, x, y, strict=True):
            if not good:
                bad.append(f"{dof} {stat}: {u:.6g} at dt, {v:.6g} at dt/2 ({rule} {e:.3g} "
                           f"> {tol:g})")
    return bad, above


def _check_dt_halving(model, runner, dt):
    """Fail on any statistic of ``runner(dt)`` against ``runner(dt/2)`` outside its
    tolerance; a dominant peak above :func:`resolved_hz` is judged at dt/2 against dt/4."""
    coarse, fine = runner(dt), runner(dt / 2)
    assert fine.dataset.attrs["dt_s"] == pytest.approx(dt / 2)
    missing = [s for s in model.statistics if s not in DT_TOLERANCES]
    assert not missing, f"give {missing} a dt-halving tolerance in DT_TOLERANCES"
    bad, above = _dt_failures(model, coarse, fine, dt)
    if above:
        bad, _ = _dt_failures(model, coarse, fine, dt, finer=runner(dt / 4))
    assert not bad, "\n".join(bad)
    return above


@pytest.mark.parametrize("name", MODELS)
def test_statistics_converge_when_dt_halved(name):
    """Every statistic at the preset's step against half of it. The machine models run
    the broadband drum loads of issue 13 (the preset's default): there the vertical-pitch
    model's eta_y3 / eta_y7 acceleration peaks at its local mode of the traction part on
    the rocker-arm pin (389.98 / 393.48 Hz linearised), above the 189 Hz the 0.1 ms step
    resolves (:func:`resolved_hz`): such a peak must converge at dt/2 against dt/4
    (docs/models/vertical_pitch.md, 'Step size'); every statistic below that band,
    welch_hz (0.5-100 Hz) included, at dt."""
    model = model_of(name)
    dt = dt_of(name)

    def runner(step):
        return run(name)[1] if step == dt else run(name, **{"simulation.dt": step})[1]

    _check_dt_halving(model, runner, dt)


# --- 4. bad configuration: exit 2 naming file and key ------------------------------------


def _leaves(schema: type[BaseModel], prefix: str = ""):
    for field, info in schema.model_fields.items():
        ann = info.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            yield from _leaves(ann, f"{prefix}{field}.")
        else:
            yield f"{prefix}{field}", info


def _positive_key(schema) -> str:
    """A numeric field that must be positive (gt/ge a non-negative bound), outside the
    ``simulation`` section where the model has one."""
    found = []
    for key, info in _leaves(schema):
        if info.annotation not in (float, int):
            continue
        for m in info.metadata:
            bound = getattr(m, "gt", getattr(m, "ge", None))
            if bound is not None and bound >= 0:
                found.append(key)
                break
    assert found, "the schema has no positive numeric field"
    return next((k for k in found if not k.startswith("simulation.")), found[0])


def _toml_file(model, key: str, value: str) -> str:
    section, _, leaf = key.rpartition(".")
    return (f'[preset]\nextends = "{model.default_preset}"\n\n[{section}]\n'
            f"{leaf} = {value}\n")


@pytest.mark.parametrize("case", ["unknown key", "negative value"])
@pytest.mark.parametrize("name", MODELS)
def test_bad_configuration_exits_2_naming_file_and_key(name, case, tmp_path):
    from shearer.cli import app

    model = model_of(name)
    positive = _positive_key(model.schema)
    if case == "unknown key":
        key = positive.rpartition(".")[0] + ".no_such_key"
        text = _toml_file(model, key, "1")
    else:
        key = positive
        text = _toml_file(model, key, "-1")
    cfg = tmp_path / "bad.toml"
    cfg.write_text(text)
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["run", name, "--config", str(cfg), "--out", str(out),
                                 "--no-plots"], env={"COLUMNS": "200"})
    assert r.exit_code == 2, (r.exit_code, r.output, r.exception)
    assert isinstance(r.exception, SystemExit)  # handled, not an uncaught exception
    assert "Traceback" not in r.output
    assert "bad.toml" in r.output and key in r.output, r.output
    assert not (out / "result.nc").exists()


@pytest.mark.parametrize("factor", [0.5, 0.9])
@pytest.mark.parametrize("name", MODELS)
def test_shorter_run_finishes_or_exits_2(name, factor, tmp_path):
    """``--duration`` below the short run: a result, or exit 2 naming the duration, never
    a traceback (the cutting arm's 9 s, between its steady window and the window plus
    the period the transient criterion needs, was a ValueError)."""
    from shearer.cli import app

    model_of(name)
    duration = dict(short(name))["simulation.duration"]
    seconds = float(str(duration).split()[0]) * factor
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["run", name, "--duration", f"{seconds:.4g}", "--out",
                                 str(out), "--no-plots"], env={"COLUMNS": "200"})
    assert r.exit_code in (0, 2), (r.exit_code, r.output, r.exception)
    if r.exit_code == 2:
        assert isinstance(r.exception, SystemExit) and "simulation.duration" in r.output
        assert not (out / "result.nc").exists()
    else:
        assert (out / "result.nc").is_file()


# --- 5. the linear limit against modal superposition -------------------------------------


def _linearised(name):
    model = model_of(name)
    loaded = model.load()
    lin = model.linearise(loaded.settings)
    if lin is None:
        pytest.skip(f"{name!r} has no linearisation (no `shearer modes`)")
    M, K = (np.array(x, dtype=np.float64) for x in lin)
    return model, loaded, M, K


def _low_modes(M, K, count=3):
    """Eigenvalues, mass-normalised shapes and the indices of the lowest ``count``
    elastic modes (rigid-body modes left out)."""
    lam, Phi = sl.eigh(K, M)
    elastic = np.flatnonzero(lam > 1e-9 * lam.max())
    return lam, Phi, elastic[:count]


@pytest.mark.parametrize("name", MODELS)
def test_linearisation_is_a_modal_system(name):
    from shearer.models.modes import modes_of

    model, loaded, M, K = _linearised(name)
    n = len(model.dofs(loaded.settings))
    assert M.shape == K.shape == (n, n)
    assert np.allclose(M, M.T, rtol=0, atol=1e-12 * np.abs(M).max())
    assert np.allclose(K, K.T, rtol=0, atol=1e-12 * np.abs(K).max())
    assert np.linalg.eigvalsh(M).min() > 0
    lam, Phi, low = _low_modes(M, K)
    assert lam.min() > -1e-9 * lam.max() and low.size >= 1
    # the table `shearer modes` prints: the same frequencies, mass-normalised shapes
    tab = modes_of(model, loaded)
    assert np.allclose(tab.frequency_hz, np.sqrt(np.abs(lam)) / (2 * np.pi), rtol=1e-9)
    shapes = tab[[f"phi_{d.name}" for d in model.dofs(loaded.settings)]].to_numpy().T
    assert np.allclose(shapes.T @ M @ shapes, np.eye(n), atol=1e-8)


def _solve(M, C, K, dt, duration, q0, force=None, save_every=1):
    from shearer.solvers import Newmark, SecondOrderSystem, TimeGrid, solve
    from shearer.solvers.forcing import harmonic_block, harmonic_force
    from shearer.solvers.params import pack_params

    kw = {}
    if force is not None:
        F0, w = force
        kw = {"force": harmonic_force,
              "params": pack_params(force=harmonic_block(F0, [(0.0, 1.0, w, 0.0)]))}
    system = SecondOrderSystem(M=M, C=C, K=K, **kw)
    return solve(system, Newmark(max_abs=1e3), TimeGrid(dt=dt, duration=duration,
                                                         save_every=save_every), q0=q0)


@pytest.mark.parametrize("name", MODELS)
def test_free_vibration_stays_in_its_modes(name):
    """Undamped free vibration from a combination of the lowest modes: the toolkit's
    Newmark (average acceleration, the trapezoidal rule) turns each modal coordinate by
    exactly ``2 arctan(w dt / 2)`` per step, so the response is the modal superposition
    sum_k phi_k a_k cos(w~_k t) to rounding, and the closed form with the modal
    frequencies w_k within the rule's phase lag (w_k - w~_k) t."""
    _, _, M, K = _linearised(name)
    lam, Phi, low = _low_modes(M, K)
    w = np.sqrt(lam[low])
    amp = np.array([1.0, -0.6, 0.4])[: low.size]
    shapes = Phi[:, low]
    q0 = shapes @ amp
    scale = 1e-3 / np.abs(q0).max()  # 1 mm (or mrad) at most
    amp, q0 = amp * scale, q0 * scale
    duration = 3 * 2 * np.pi / w.min()  # three periods of the lowest
    # 100 steps per period of the highest mode used, and fewer where the lowest modes are
    # far apart (003's chain: 0.37, 6.8, 17 Hz): a phase lag (w dt)^2 w t / 12 of the
    # highest mode below 1 % over the run
    dt = min(2 * np.pi / w.max() / 100, math.sqrt(0.12 / (w.max() ** 3 * duration)))
    sol = _solve(M, np.zeros_like(M), K, dt, duration, q0)
    peak = np.abs(q0).max()
    w_discrete = 2.0 / dt * np.arctan(w * dt / 2.0)
    exact = np.cos(np.outer(sol.t, w_discrete)) * amp @ shapes.T
    assert np.max(np.abs(sol.q - exact)) < 1e-8 * peak
    closed = np.cos(np.outer(sol.t, w)) * amp @ shapes.T
    lag = np.sum(np.abs(amp) * np.abs(shapes).max(axis=0) * (w - w_discrete) * sol.t[-1])
    err = np.max(np.abs(sol.q - closed))
    assert err <= 1.01 * lag + 1e-8 * peak and lag < 0.05 * peak, (err, lag, peak)
    # nothing leaks into the other modes
    modal = sol.q @ M @ Phi  # modal coordinates (Phi^T M Phi = I)
    others = np.setdiff1d(np.arange(M.shape[0]), low)
    if others.size:
        assert np.abs(modal[:, others]).max() < 1e-8 * np.abs(amp).max()


@pytest.mark.parametrize("name", MODELS)
def test_forced_damped_response_is_the_modal_superposition(name):
    """Rayleigh damping C = alpha M + beta K (2 % at the lowest and the highest mode
    used), a harmonic load F0 sin(w t) through the solvers' harmonic_force that drives
    the lowest modes, and a modal initial displacement: the Newmark response equals the
    sum of the closed-form single-DOF responses of the modes (002 Eq. (16) per mode),
    and its error falls as dt^2."""
    from shearer.models.sdof import sdof_response

    _, _, M, K = _linearised(name)
    lam, Phi, low = _low_modes(M, K)
    w = np.sqrt(lam[low])
    zeta = 0.02
    if low.size > 1:
        lo, hi = w.min(), w.max()
        alpha, beta = 2 * zeta * lo * hi / (lo + hi), 2 * zeta / (lo + hi)
    else:
        alpha, beta = 2 * zeta * w[0], 0.0
    C = alpha * M + beta * K
    shapes = Phi[:, low]
    static = 1e-3 / np.abs(shapes).max()
    g = w**2 * static * np.array([1.0, 0.7, 0.5])[: low.size]  # modal load amplitudes
    F0 = M @ shapes @ g  # drives exactly these modes (Phi^T M Phi = I)
    x0 = static * np.array([0.5, -0.3, 0.2])[: low.size]
    wf = 0.75 * w.min()  # below the first resonance
    duration = 2 * 2 * np.pi / w.min()
    errors = []
    for steps in (100, 200):
        dt = 2 * np.pi / w.max() / steps
        sol = _solve(M, C, K, dt, duration, shapes @ x0, force=(F0, wf))
        expect = np.zeros_like(sol.q)
        for j, k in enumerate(low):
            c_k = alpha + beta * lam[k]
            part = sdof_response(sol.t, 1.0, c_k, lam[k], x0=x0[j], F0=g[j], w=wf)
            expect += np.outer(part.total, Phi[:, k])
        errors.append(np.max(np.abs(sol.q - expect)) / np.abs(expect).max())
    coarse, fine = errors
    # 100 steps per period of the highest mode used: a phase lag of (w dt)^2 / 12 =
    # 3.3e-4 rad per radian, about 1e-3 of the response over the run (measured 3e-4 to
    # 8e-4); halving dt divides the error by 4 (measured 3.99 to 4.00)
    assert coarse < 2e-3, errors
    assert 0.2 < fine / coarse < 0.3, errors


@pytest.mark.parametrize("name", names())
def test_another_duration_moves_the_steady_window_inside_it(name):
    """``--duration``: the run is that long and, where the model has a steady window to
    move (``Model.steady_start_cap``), it starts at min(cap, duration / 4)."""
    m = get_model(name)
    for seconds in (0.2, 1e4):
        over = m.duration_overrides(f"{seconds:g} s")
        s = m.load(overrides=over).settings.simulation
        assert s.duration == pytest.approx(seconds)
        if m.steady_start_cap is not None:
            assert s.steady_start == pytest.approx(min(m.steady_start_cap, seconds / 4))
    assert m.duration_overrides(None) == {}
