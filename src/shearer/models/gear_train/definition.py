"""The gear models of paper 004 (Section 3) on the model platform
(:mod:`shearer.models.base`): ``spur-pair``, ``planetary-stage`` and ``gear-train``.

Each model assembles its element list (:mod:`.assembly`), integrates ``M q'' + C q' + K q
+ f_mesh(t, q) = F(t)`` (004 Eq. (114), the time-varying meshes in the compiled kernel
:mod:`.kernel`) from the static equilibrium under the mean loads, and derives mesh forces,
dynamic factors, bearing forces and load cycles (:mod:`.outputs`). ``shearer modes``
classifies the modes (``type``, ``multiplicity``; :mod:`.modal`). Decisions:
``docs/models/gear_train.md``.
"""

from __future__ import annotations

import json
import math
from typing import TYPE_CHECKING

from ...errors import ConfigError
from ..base import Model, Output, Simulation, lazy
from ..options import DEPTH, HARDNESS, OBLIQUE, SEED, SPEED

if TYPE_CHECKING:
    import numpy as np

PAPER = "004_b050cfbeeb357ad9.txt"
#: fewest time steps per period of the highest mesh harmonic a run accepts
MIN_STEPS_PER_PERIOD = 8


def _need(settings, section: str, model: str):
    if getattr(settings, section, None) is None:
        raise ConfigError(f"a {model} run needs the [{section}] section (modal analysis "
                          "does not)", key=section)
    return getattr(settings, section)


class GearModel(Model):
    """What the three gear models share."""
    steady_start_cap = 0.1

    paper = PAPER
    output_rate = "10 kHz"  # > 2 x the highest mesh harmonic kept (3.5 kHz planetary, 2.1 kHz spur)
    printed = (("rms", "rms", ".3e"), ("p2p", "p2p", ".3e"),
               ("dominant_hz", "dominant Hz (acc.)", ".1f"))

    # --- to be given by each model ---------------------------------------------------
    def assemble(self, settings, run: bool = False):
        raise NotImplementedError

    def loads(self, settings, gs, t: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def required(self) -> tuple[str, ...]:
        return ("simulation",)

    # --- the protocol ----------------------------------------------------------------
    def dofs(self, settings):
        return self.assemble(settings).dofs

    def linearise(self, settings):
        M, _, K = self.assemble(settings).matrices()
        return M, K

    def modes_figures(self, settings, tab, out):
        """``shearer modes gear-train --out DIR``: the Campbell diagram
        (:mod:`.campbell`: ``campbell.png``, the resonance speeds in ``campbell.csv``)."""
        if self.name != "gear-train":
            return {}
        from . import campbell

        return campbell.write(self, settings, out)

    def annotate_modes(self, settings, tab):
        """``type`` and ``multiplicity`` of each mode (:mod:`.modal`)."""
        from .modal import annotate, classify, classify_train

        gs = self.assemble(settings)
        M, _ = self.linearise(settings)
        shapes = tab[[f"phi_{d.name}" for d in gs.dofs]].to_numpy().T
        if self.name == "planetary-stage":
            kinds = classify(shapes, M, gs.names)
        else:
            kinds = classify_train(shapes, M, gs.names, gs.stages)
        return annotate(tab, kinds)

    def _run_parts(self, settings):
        import numpy as np

        for s in self.required():
            _need(settings, s, self.name)
        from ...solvers import TimeGrid

        gs = self.assemble(settings, run=True)
        sim = settings.simulation
        grid = TimeGrid(dt=sim.dt, duration=sim.duration)
        fmax = gs.highest_frequency()
        if fmax > 0 and sim.dt * fmax * MIN_STEPS_PER_PERIOD > 1.0:
            raise ConfigError(f"{sim.dt:g} s resolves the highest mesh harmonic ({fmax:.1f} "
                              f"Hz) with {1 / (sim.dt * fmax):.1f} steps per period; give "
                              f"dt <= {1 / (MIN_STEPS_PER_PERIOD * fmax):.3g} s or fewer "
                              "harmonics", key="simulation.dt")
        if sim.solver == "rk4":  # explicit: stable for omega_max dt < 2.78
            import scipy.linalg as sl

            M, _, K = gs.matrices()
            w_max = math.sqrt(max(sl.eigh(K, M, eigvals_only=True)[-1], 0.0))
            if w_max * sim.dt > 2.7:
                raise ConfigError(f"rk4 is unstable at {sim.dt:g} s: the highest mode "
                                  f"({w_max / (2 * math.pi):.0f} Hz) needs dt < "
                                  f"{2.7 / w_max:.3g} s (or newmark/hht)", key="simulation.dt")
        t = grid.t0 + grid.dt * np.arange(grid.nsteps + 1)
        L, ldt = self.load_table(settings, gs, t)
        q0 = gs.static_state(L.mean(axis=1))
        return gs, grid, t, (L, ldt), q0

    def load_table(self, settings, gs, t):
        """(L, dt) of the table force: constant loads, two samples over the run."""
        return self.loads(settings, gs, t), float(t[-1] - t[0])

    def simulation(self, settings) -> Simulation:
        import numpy as np

        from ...solvers import HHT, RK4, Newmark

        gs, grid, t, (L, ldt), q0 = self._run_parts(settings)
        # Newton tolerance 1e-8 (default 1e-10): 3 instead of 4 iterations a step, 2.5e-6 of
        # each DOF's range from the 1e-10 run (MG500 train, docs/models/gear_train.md)
        solver = {"newmark": Newmark(rtol=1e-8), "hht": HHT(rtol=1e-8),
                  "rk4": RK4()}[settings.simulation.solver]
        explicit = settings.simulation.solver == "rk4"
        return Simulation(gs.system(L, ldt, q0, tangents=not explicit), solver, grid, q0=q0,
                          v0=np.zeros_like(q0))

    def outputs(self, settings, sol) -> list[Output]:
        from .outputs import bearing_outputs, cycle_outputs, mesh_outputs

        gs, _, _, _, q0 = self._run_parts(settings)
        out = mesh_outputs(gs, sol.t, sol.q, sol.v, q0, self.steady_start(settings))
        out += bearing_outputs(gs, sol.q, sol.v)
        cycles, stage_cycles = self.cycles(settings, gs, float(sol.t[-1] - sol.t[0]))
        out += cycle_outputs(cycles, stage_cycles)
        return out

    def cycles(self, settings, gs, duration: float):
        m = gs.meshes[0]
        return {}, {m.stage or "pair": m.frequency * duration}

    def attrs(self, settings) -> dict:
        gs = self.assemble(settings, run=settings.simulation is not None)
        return {"equations": "004 Eq. (33)-(116)",
                "mesh_stages": ",".join(m.stage for m in gs.meshes),
                "mesh_frequencies_json": json.dumps({m.name: m.frequency for m in gs.meshes}),
                "reconstructions": "docs/models/gear_train.md"}

    def frequency_rows(self, settings, gs) -> list:
        return [(m.stage, m.name, m.frequency) for m in gs.meshes]

    def spectrum_spec(self, result):
        """(signal, dt, [(f, label)], title, unit) of the labelled spectrum: the first
        mesh's force over the steady window, its mesh orders marked."""
        from .figures import spectrum_lines

        ds = result.dataset
        gs = self.assemble(result.settings, run=True)
        freqs = {}
        for m in gs.meshes:
            freqs.setdefault(m.stage or "mesh", m.frequency)
        t = ds.time.values
        sel = t >= self.steady_start(result.settings)
        name = gs.meshes[0].name
        H = max(max(m.harmonics for m in gs.meshes), 1)
        return (ds.mesh_force.sel(mesh=name).values[sel], float(t[1] - t[0]),
                spectrum_lines(freqs, orders=range(1, H + 1)),
                f"spectrum of the mesh force {name} (004 Fig. 18-19 style)", "N")

    def tables(self, result) -> dict:
        """Tables of a run beside the Dataset: ``mesh_frequencies`` (stage, mesh,
        frequency_hz). Written by :meth:`plot` (the platform writes no model tables of
        its own yet), so ``--no-plots`` leaves it out; the same numbers are in
        ``result.nc`` (attribute ``mesh_frequencies_json``)."""
        from .outputs import frequency_table

        gs = self.assemble(result.settings, run=True)
        return {"mesh_frequencies": frequency_table(self.frequency_rows(result.settings, gs))}

    def plot(self, result, out):
        from ...results import write_csv
        from .figures import (
            bearing_figure,
            labelled_spectrum_figure,
            mesh_force_figure,
        )

        ds = result.dataset
        paths = {name: write_csv(table, out / f"{name}.csv")
                 for name, table in self.tables(result).items()}
        paths["mesh_forces"] = mesh_force_figure(ds, out / "mesh_forces.png")
        if "bearing_force" in ds:
            paths["bearing_forces"] = bearing_figure(ds, out / "bearing_forces.png")
        x, dt, lines, title, unit = self.spectrum_spec(result)
        paths["spectrum"] = labelled_spectrum_figure(x, dt, lines, out / "spectrum.png",
                                                     title, unit)
        return paths


# ============================================================================== models
class SpurPairModel(GearModel):
    name = "spur-pair"
    title = "spur gear pair with time-varying mesh stiffness and error (paper 004)"
    default_preset = "mg500-1180wd-spur-pair"
    schema = lazy("shearer.models.gear_train.config:SpurPairConfig")
    spectra = ("pinion_th", "gear_th")

    def required(self):
        return ("simulation", "operation", "mesh", "damping")

    def assemble(self, settings, run: bool = False):
        from .assembly import spur_pair

        return spur_pair(settings, run)

    def loads(self, settings, gs, t):
        import numpy as np

        T = settings.operation.torque
        j = gs.load_names.index("T_out")
        L0 = np.array([T, 0.0])
        L0[j] = gs.balance(L0, j)
        if gs.rigid_modes().shape[1] == 0:  # no rigid body: the kinematic ratio
            L0[j] = T * settings.gear.base_radius / settings.pinion.base_radius
        return np.repeat(L0[:, None], 2, axis=1)

    def cycles(self, settings, gs, duration):
        f = settings.operation.speed / (2 * math.pi)
        zp, zg = settings.pinion.teeth, settings.gear.teeth or settings.pinion.teeth
        return ({"pinion": f * duration, "gear": f * zp / zg * duration},
                {"pair": gs.meshes[0].frequency * duration})

    def frequency_rows(self, settings, gs):
        return [("pinion", "rotation", settings.operation.speed / (2 * math.pi)),
                ("pair", "mesh", gs.meshes[0].frequency)]


class PlanetaryStageModel(GearModel):
    name = "planetary-stage"
    title = "planetary gear stage, N equally spaced planets, mesh phasing (paper 004)"
    default_preset = "lin-parker-1999-planetary"
    schema = lazy("shearer.models.gear_train.config:PlanetaryStageConfig")
    spectra = ("sun_th", "carrier_th")

    def required(self):
        return ("simulation", "operation", "mesh", "stage_mesh", "damping")

    def assemble(self, settings, run: bool = False):
        from .assembly import planetary_stage

        return planetary_stage(settings, run)

    def loads(self, settings, gs, t):
        import numpy as np

        T = settings.operation.sun_torque
        L0 = np.array([T, 0.0])
        if gs.rigid_modes().shape[1]:
            L0[1] = gs.balance(L0, 1)
        else:
            rs, rr = settings.sun.base_radius, settings.ring.base_radius
            L0[1] = T * (rs + rr) / rs
        return np.repeat(L0[:, None], 2, axis=1)

    def cycles(self, settings, gs, duration):
        z = {b: getattr(settings, b).teeth for b in ("sun", "planet", "ring")}
        fs = settings.operation.sun_speed / (2 * math.pi)
        fc = fs * z["sun"] / (z["sun"] + z["ring"])
        N = settings.n_planets
        fm = gs.meshes[0].frequency
        return ({"sun": (fs - fc) * N * duration, "planet": fm / z["planet"] * 2 * duration,
                 "ring": fc * N * duration}, {"stage": fm * duration})

    def frequency_rows(self, settings, gs):
        fs = settings.operation.sun_speed / (2 * math.pi)
        z = settings
        fc = fs * z.sun.teeth / (z.sun.teeth + z.ring.teeth)
        return [("stage", "sun rotation", fs), ("stage", "carrier rotation", fc),
                *[("stage", m.name, m.frequency) for m in gs.meshes]]


class GearTrainModel(GearModel):
    name = "gear-train"
    title = "MG500/1180WD cutting-unit gear train: two spur, two planetary stages (paper 004)"
    default_preset = "mg500-1180wd-gear-train"
    schema = lazy("shearer.models.gear_train.config:GearTrainConfig")
    spectra = ("g1_y", "pl1_ring_y")
    options = (SPEED, DEPTH, OBLIQUE, HARDNESS, SEED)

    def required(self):
        return ()

    def assemble(self, settings, run: bool = False):
        from .assembly import gear_train

        return gear_train(settings, run)

    def kinematic_drum_speed(self, settings, gs) -> float:
        return 2 * math.pi * gs.info["shaft_hz"]["drum"]

    #: sampling interval of the drum loads (s): fixed, so that the load history does not
    #: depend on the time step (the table force interpolates linearly between samples)
    load_dt = 1e-4

    def load_table(self, settings, gs, t):
        """(L, dt): the drum and motor loads on their own grid of :attr:`load_dt`."""
        import numpy as np

        n = int(math.ceil(float(t[-1]) / self.load_dt)) + 1
        tl = self.load_dt * np.arange(n + 1)
        return self.loads(settings, gs, tl), self.load_dt

    def loads(self, settings, gs, t):
        import numpy as np

        from ...loads.model import drum_condition, drum_model
        from ...loads.run import stochastic_coefficients

        w = self.kinematic_drum_speed(settings, gs)
        given = settings.condition.drum_speed
        if abs(given / w - 1.0) > 0.02:
            raise ConfigError(f"the drum speed {given * 30 / math.pi:.2f} r/min differs by "
                              f"more than 2 % from the train's {w * 30 / math.pi:.2f} r/min "
                              "(motor speed and teeth)", key="condition.drum_speed")
        u = settings.excitation.oblique_angle
        extra = {"depth_start": settings.excitation.oblique_start_depth,
                 "oblique_angle": u} if u > 0 else {}
        model = drum_model(settings, "front")
        st = settings.stochastic
        npk = model.geometry.n_picks
        k = stochastic_coefficients(settings, npk, float(t[-1]) + st.sample_interval)
        sto = None if k is None else np.ascontiguousarray(k[:, :npk, :])
        h = model.forces(t, drum_condition(settings, "front", drum_speed=w, **extra),
                         stochastic=sto, sample_dt=st.sample_interval,
                         cv=(st.cv_cutting, st.cv_advancing, st.cv_lateral))
        L = np.zeros((4, t.size))
        L[1] = h[:, 3]
        if settings.excitation.drum_forces:
            L[2], L[3] = h[:, 0], h[:, 1]
        L[0] = gs.balance(L.mean(axis=1), 0)
        return L

    def cycles(self, settings, gs, duration):
        f = gs.info["shaft_hz"]
        z = gs.info["teeth"]
        meshes_per_tooth = {"g1": 1, "g2": 2, "g3": 1, "g4": 1, "g5": 2, "g6": 2, "g7": 1}
        out = {g: f[g] * n * duration for g, n in meshes_per_tooth.items()}
        for s in ("pl1", "pl2"):
            N = z[f"{s}_n"]
            out[f"{s}_sun"] = (f[f"{s}_sun"] - f[f"{s}_carrier"]) * N * duration
            out[f"{s}_planet"] = f[f"{s}_planet"] * 2 * duration
            out[f"{s}_ring"] = f[f"{s}_carrier"] * N * duration
        stages = {}
        for m in gs.meshes:
            stages.setdefault(m.stage, m.frequency * duration)
        return out, stages

    def frequency_rows(self, settings, gs):
        rows = [("motor", "rotation", gs.info["shaft_hz"]["motor"])]
        rows += [(m.stage, m.name, m.frequency) for m in gs.meshes]
        return rows

    def table5(self, settings) -> dict[str, float]:
        """004 Table 5 of this configuration (Hz)."""
        from .kinematics import mesh_frequencies

        gs = self.assemble(settings)
        return mesh_frequencies(gs.info["teeth"], settings.motor.speed * 30 / math.pi)

    def spectrum_spec(self, result):
        """The y force on the first carrier's bearing hole with 004 Table 5's mesh orders,
        the sidebands f_z1 +- f_r and the couplings of 004 Fig. 18 (2 f_z2 + 2 f_m1,
        2 f_z1 + f_z2) marked."""
        from .figures import spectrum_lines

        ds = result.dataset
        s = result.settings
        f = self.table5(s)
        t = ds.time.values
        sel = t >= self.steady_start(s)
        lines = spectrum_lines({k: f[k] for k in ("fz1", "fz2", "fm1", "fm2")},
                               orders=range(1, max(s.mesh.harmonics, 1) + 1),
                               sidebands={"fz1": (f["fr"], "fr")},
                               combos=[("2fz2+2fm1", 2 * f["fz2"] + 2 * f["fm1"]),
                                       ("2fz1+fz2", 2 * f["fz1"] + f["fz2"])])
        x = ds.bearing_force.sel(bearing="pl1_carrier", direction="y").values[sel]
        return (x, float(t[1] - t[0]), lines,
                "force on the first carrier's bearing hole, y (004 Fig. 18-19 style)", "N")

    def plot(self, result, out):
        from . import campbell

        paths = super().plot(result, out)
        paths.update(campbell.write(self, result.settings, out))
        return paths
