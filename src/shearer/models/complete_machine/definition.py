"""The complete-machine model of paper 004 (Section 2.2, 004 Eq. (1)-(14), 004 Table 2) on
the model platform (:mod:`shearer.models.base`): ``shearer run complete-machine``.

14 DOFs (x, y of seven lumped masses, :mod:`.elements`), linear springs of the hydraulic
bolts, hinge joints, connection shafts, traction drives and sliding shoes, Rayleigh
damping, stochastic drum forces in straight or oblique cutting (:mod:`.model`). Derived
outputs (names and units: ``docs/models/complete_machine.md``, the list the FE housing
reads):

* ``hinge_force`` (hinge, direction, time), N: force of the traction unit on the cutting
  unit at each articulated (hinge) hole, x and y, deadweight included (004 Fig. 8);
* ``hinge_force_static`` (hinge, direction), N: the same at the initial equilibrium;
* ``hinge_force_spectrum`` (hinge, direction, frequency), N: one-sided amplitude spectrum
  of the hinge forces over the steady window (Hann, mean removed);
* ``joint_force`` (joint, direction, time), N: every two-body joint (bolts, hinges,
  shafts), force of the first body on the second;
* ``drum_force`` (drum, direction, time), N: the applied loads of 004 Eq. (11)-(14);
* ``cutting_depth`` (time), m: d(t) of 004 Eq. (32) (constant in straight cutting);
* ``static_displacement`` (dof), m: the initial equilibrium.
"""

from __future__ import annotations

from ..base import Dof, Model, Output, Simulation, lazy
from ..options import DEPTH, HARDNESS, OBLIQUE, SEED, SPEED, START_DEPTH

PAPER = "004_b050cfbeeb357ad9.txt"


class CompleteMachineModel(Model):
    steady_start_cap = 0.5
    name = "complete-machine"
    title = "14-DOF complete machine of the MG500/1180WD: hinge-hole forces (paper 004)"
    paper = PAPER
    default_preset = "mg500-1180wd-complete-machine"
    schema = lazy("shearer.models.complete_machine.config:CompleteMachineConfig")
    spectra = ("y_lc", "x_lc")
    printed = (("mean", "mean", ".3e"), ("rms", "rms", ".3e"), ("p2p", "p2p", ".3e"),
               ("dominant_hz", "dominant Hz (acc.)", ".2f"))
    options = (SPEED, DEPTH, OBLIQUE, START_DEPTH, HARDNESS, SEED)

    def physics(self, settings):
        from .model import CompleteMachine

        return CompleteMachine(settings)

    def dofs(self, settings) -> tuple[Dof, ...]:
        from .elements import DOF_LONG_NAMES, DOF_NAMES

        return tuple(Dof(n, "m", ln) for n, ln in zip(DOF_NAMES, DOF_LONG_NAMES, strict=True))

    def _parts(self, settings):
        import numpy as np

        from ...solvers import TimeGrid

        sim = settings.simulation
        grid = TimeGrid(dt=sim.dt, duration=sim.duration)
        phys = self.physics(settings)
        tl = phys.load_grid(float(grid.duration))
        L = phys.loads(tl)
        q0 = phys.static_state(phys.initial_loads(tl, L))
        return phys, grid, tl, L, q0, np.zeros_like(q0)

    def simulation(self, settings) -> Simulation:
        from ...solvers import HHT, Newmark

        phys, grid, tl, L, q0, v0 = self._parts(settings)
        solver = Newmark() if settings.simulation.solver == "newmark" else HHT()
        return Simulation(phys.system(tl, L), solver, grid, q0=q0, v0=v0)

    def linearise(self, settings):
        M, _, K = self.physics(settings).matrices()
        return M, K

    def outputs(self, settings, sol) -> list[Output]:
        import numpy as np

        from ...analysis.signal import amplitude_spectrum
        from .model import DRUMS, JOINT_LABELS

        phys, _, tl, L, q0, v0 = self._parts(settings)
        t = sol.t
        F = phys.joint_forces(sol.q, sol.v)
        H = phys.hinge_forces(sol.q, sol.v)
        H0 = phys.hinge_forces(q0[None, :], v0[None, :])[:, :, 0]
        sel = t >= self.steady_start(settings)
        dt = float(t[1] - t[0])
        spec = [[amplitude_spectrum(H[i, j, sel], dt) for j in range(2)] for i in range(2)]
        freq = spec[0][0].freq
        amp = np.array([[s.amplitude for s in row] for row in spec])
        drum = np.stack([np.stack([np.interp(t, tl, L[2 * i + j]) for j in range(2)])
                         for i in range(2)])
        hinges, dirs = {"hinge": list(DRUMS)}, {"direction": ["x", "y"]}
        return [
            Output("hinge_force", ("hinge", "direction", "time"), H, "N",
                   "force of the traction unit on the cutting unit at the articulated "
                   "(hinge) hole, deadweight included (004 Fig. 8)", {**hinges, **dirs}),
            Output("hinge_force_static", ("hinge", "direction"), H0, "N",
                   "hinge-hole force at the initial static equilibrium", {**hinges, **dirs}),
            Output("hinge_force_spectrum", ("hinge", "direction", "frequency"), amp, "N",
                   "one-sided amplitude spectrum of the hinge-hole force over the steady "
                   "window (Hann, mean removed)",
                   {**hinges, **dirs, "frequency": freq.tolist()}),
            Output("joint_force", ("joint", "direction", "time"), F, "N",
                   "force of the first body on the second of each joint (bolt: traction "
                   "unit on housing; hinge: traction unit on cutting unit; shaft: cutting "
                   "unit on drum)", {"joint": list(JOINT_LABELS), **dirs}),
            Output("drum_force", ("drum", "direction", "time"), drum, "N",
                   "force of the coal on the drum, machine frame (004 Eq. (11)-(14))",
                   {"drum": list(DRUMS), **dirs}),
            Output("cutting_depth", ("time",), phys.depth(t), "m",
                   "cutting depth (004 Eq. (32) in oblique cutting)"),
            Output("static_displacement", ("dof",), q0, "m",
                   "initial static equilibrium under gravity and the mean drum loads of "
                   "the first revolution"),
        ]

    def attrs(self, settings) -> dict:
        a, b = self.physics(settings).rayleigh()
        return {"equations": "004 Eq. (1)-(14)", "rayleigh_a_per_s": a,
                "rayleigh_b_s": b, "bolt_reading": settings.joints.bolt_reading,
                "reconstructions": "docs/models/complete_machine.md"}

    def plot(self, result, out):
        from ...results import write_csv
        from .export import hinge_force_table
        from .figures import hinge_force_figure

        paths = super().plot(result, out)
        paths["hinge_forces_table"] = write_csv(hinge_force_table(result.dataset),
                                                out / "hinge_forces.csv")
        paths["hinge_forces"] = hinge_force_figure(result.dataset, out / "hinge_forces.png",
                                                   self.steady_start(result.settings))
        return paths
