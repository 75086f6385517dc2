"""The 004 end-to-end chain (004 Sections 2-4): drum loads -> complete machine (hinge-hole
forces, 004 Eq. (1)-(14), Fig. 8) and gear train (bearing-hole forces, 004 Eq. (114),
Fig. 10) -> FE housing transient (004 Section 4.2) -> sensor accelerations (004 Fig. 13,
Table 4) and their PSD (004 Fig. 16), and the stress histories at the housing's hot spots
(:mod:`shearer.fe.hot_spots`, for ``shearer fatigue``).

Every step uses the public functions of the parts: the registry's models through the run
pipeline (:func:`shearer.models.pipeline.run_model`), the built-in housing of
:func:`shearer.fe.housing.prepare` and the modal transient of
:func:`shearer.fe.transient.modal_transient`. Decisions: docs/cugh.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .split import cylinder_direction, split_hinge

#: gear-train bodies -> the housing hole their bearing force enters (docs/cugh.md):
#: a shaft's gears share its bore; the planetary head (central gear g7 on the first sun's
#: shaft, both stages' suns, rings and carriers) sits in the planetary bore. The motor's
#: bearing is in the motor casing, not in the housing: left out.
BEARING_HOLES = {
    "g1": "bore_g1", "g2": "bore_g2", "g3": "bore_g3", "g4": "bore_g3", "g5": "bore_g5",
    "g6": "bore_g6", "g7": "bore_planetary", "pl1_sun": "bore_planetary",
    "pl1_ring": "bore_planetary", "pl1_carrier": "bore_planetary",
    "pl2_sun": "bore_planetary", "pl2_ring": "bore_planetary",
    "pl2_carrier": "bore_planetary",
}
HINGE_HOLES = ("hinge_pivot", "hinge_cylinder")


def sub_overrides(settings) -> dict[str, dict]:
    """Overrides of the complete machine's and the gear train's presets for the chain's
    condition and duration (both read the same load-library keys)."""
    c, s = settings.condition, settings.simulation
    common = {"condition.traction_speed": c.traction_speed, "condition.depth": c.depth,
              "excitation.oblique_angle": c.oblique_angle,
              "excitation.oblique_start_depth": c.start_depth if c.oblique_angle > 0
              else 0.0, "stochastic.seed": c.seed, "simulation.duration": s.duration}
    return {"complete-machine": {**common, "simulation.steady_start":
                                 min(0.5, 0.25 * s.duration)},
            "gear-train": {**common, "simulation.steady_start": min(0.1, 0.25 * s.duration)}}


def run_submodels(settings):
    """``{name: RunResult}`` of the complete machine and the gear train (every step)."""
    from ..models.pipeline import run_model
    from ..models.registry import get_model

    out = {}
    for name, over in sub_overrides(settings).items():
        model = get_model(name)
        out[name] = run_model(model, model.load(None, None, over))
    return out


@dataclass(eq=False)
class PreparedHousing:
    """The housing of one mesh and support, its modes (the elastic ones where free)."""

    run: object  # shearer.fe.housing.HousingRun
    modes: object  # shearer.fe.modes.Modes as passed to the transient
    all_frequencies: np.ndarray
    seconds: float


_HOUSINGS: dict[tuple, PreparedHousing] = {}


def prepared_housing(h) -> PreparedHousing:
    """The built-in housing at ``h.mesh_size``, ``h.order`` with ``h.modes`` modes, kept
    in this process for the next run with the same keys (validation runs three
    conditions on one housing)."""
    import time

    from ..fe.housing import prepare
    from ..fe.modes import Modes

    key = (h.mesh_size, h.order, h.modes, h.support)
    if key in _HOUSINGS:
        return _HOUSINGS[key]
    t0 = time.perf_counter()
    run = prepare(size=h.mesh_size, order=h.order, free=h.support == "free")
    modes = run.modes(h.modes)
    freqs = modes.frequencies.copy()
    if h.support == "free":  # inertia relief: the elastic modes only
        e = modes.elastic
        modes = Modes(modes.omega2[e], modes.shapes[:, e], modes.rigid[e],
                      modes.factoriser, dict(modes.timings))
    _HOUSINGS[key] = PreparedHousing(run, modes, freqs, time.perf_counter() - t0)
    return _HOUSINGS[key]


def _on(t, t_src, x):
    """``x`` (..., nt_src) sampled at ``t`` (linear interpolation)."""
    x = np.asarray(x, dtype=float)
    return np.stack([np.interp(t, t_src, row) for row in x.reshape(-1, x.shape[-1])]
                    ).reshape(*x.shape[:-1], t.size)


@dataclass(eq=False)
class HoleForces:
    """Force histories (nt, 3) N in the housing frame at each loaded hole, the hinge
    resultant and its split (docs/cugh.md)."""

    t: np.ndarray
    forces: dict[str, np.ndarray]
    hinge_resultant: np.ndarray
    hinge_split: dict[str, np.ndarray] = field(default_factory=dict)


def hole_forces(settings, runs, housing) -> HoleForces:
    """The forces on the housing's holes on the chain's time grid.

    * gear train: ``bearing_force`` (force of each body on its bearing hole) summed per
      hole of :data:`BEARING_HOLES`; its x (along the spur row) and y (up) are the
      housing's x and z;
    * complete machine: ``hinge_force`` of the chain's side (the force of the traction unit
      on the cutting unit, x along the face, y up) is the housing's (x, 0, z), x mirrored
      for the left unit (its arm points the other way), split onto the two articulated
      holes by :func:`~shearer.cugh.split.split_hinge` about the housing's centre of mass.

    Each history is taken relative to its value at t = 0: both models start in their
    static state, the housing starts at rest in its static deformation under those forces
    (which produce no acceleration).
    """
    s = settings.simulation
    t = s.dt * np.arange(int(round(s.duration / s.dt)) + 1)
    gt = runs["gear-train"].dataset
    cm = runs["complete-machine"].dataset
    forces: dict[str, np.ndarray] = {}
    bf = gt.bearing_force
    for body, hole in BEARING_HOLES.items():
        xy = _on(t, gt.time.values, bf.sel(bearing=body).values)  # (2, nt)
        f = np.column_stack([xy[0], np.zeros_like(t), xy[1]])
        forces[hole] = forces.get(hole, 0.0) + f
    side = settings.condition.side
    hxy = _on(t, cm.time.values, cm.hinge_force.sel(hinge=side).values)
    sign = 1.0 if side == "right" else -1.0
    H = np.column_stack([sign * hxy[0], np.zeros_like(t), hxy[1]])
    holes = housing.holes
    Fp, Fc = split_hinge(H, holes["hinge_pivot"].centre, holes["hinge_cylinder"].centre,
                         housing.cad_centre, cylinder_direction(settings.hinge.cylinder_angle))
    split = {"hinge_pivot": Fp, "hinge_cylinder": Fc}
    if settings.housing.support == "free":
        forces.update(split)
    forces = {g: f - f[0] for g, f in forces.items()}
    return HoleForces(t, forces, H, split)


@dataclass(eq=False)
class ChainResult:
    """Everything the chain computed: the sub-model runs, the hole forces, the housing and
    the transient (:class:`shearer.fe.transient.TransientResult`)."""

    runs: dict
    loads: HoleForces
    housing: PreparedHousing
    transient: object
    timings: dict[str, float]


def run_chain(settings) -> ChainResult:
    """The chain for one validated :class:`~shearer.cugh.config.CughConfig`."""
    import time

    from ..fe.transient import Loads, modal_transient

    t0 = time.perf_counter()
    runs = run_submodels(settings)
    t1 = time.perf_counter()
    ph = prepared_housing(settings.housing)
    t2 = time.perf_counter()
    hf = hole_forces(settings, runs, ph.run.housing)
    holes = tuple(ph.run.housing.holes)
    res = modal_transient(ph.run.red, ph.modes, Loads(hf.t, hf.forces),
                          sensors=ph.run.sensor_nodes(),
                          damping_ratio=settings.housing.damping_ratio,
                          static=settings.housing.support == "pinned",
                          hot_spots=settings.hot_spots.spec(holes))
    t3 = time.perf_counter()
    return ChainResult(runs, hf, ph, res, {"submodels_s": t1 - t0, "housing_s": t2 - t1,
                                           "transient_s": t3 - t2})
