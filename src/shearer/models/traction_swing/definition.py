"""The traction-swing model (paper 000) on the model platform (:mod:`shearer.models.base`).

DOFs, compiled system and outputs of the 13-DOF model of 000 Eq. (3): the physics is in
:mod:`.model` (:class:`~.model.TractionSwing`), :mod:`.matrices` and :mod:`.kernel`.
"""

from __future__ import annotations

from ..base import Dof, Model, Output, Simulation, lazy
from ..options import HARDNESS, PITCH, SEED, SPEED

#: options of both 13-DOF machine models: the operating condition and the load seed
MACHINE_OPTIONS = (SPEED, HARDNESS, PITCH, SEED)


class MachineModel(Model):
    """What the two 13-DOF models of the MG500/1130WD share: the machine description
    (``mg500-1130wd``), the operating-condition options and the steady window."""
    steady_start_cap = 5.0

    default_preset = "mg500-1130wd"
    known_sections = lazy("shearer.models.traction_swing.config:MACHINE_SECTIONS", frozenset)
    options = MACHINE_OPTIONS

    def dofs(self, settings) -> tuple[Dof, ...]:
        return tuple(Dof(n, u, ln) for n, u, ln in zip(self.dof_names, self.dof_units,
                                                       self.dof_long_names, strict=True))

    def simulation(self, settings) -> Simulation:
        """The compiled system about the static equilibrium on the time grid of
        ``[simulation]`` (dt, duration), the integrator of :meth:`solver_settings`, and the
        initial state of ``simulation.initial_state`` (``equilibrium``: zero displacement
        and velocity about it; ``rest``: the assembly reference)."""
        import numpy as np

        from ...solvers import TimeGrid

        sim = settings.simulation
        grid = TimeGrid(dt=sim.dt, duration=sim.duration)
        t = grid.t0 + grid.dt * np.arange(grid.nsteps + 1)
        physics = self.physics(settings)
        setup = physics.setup(t)
        return Simulation(setup.system, self.solver_settings(settings, physics), grid,
                          setup.q0, setup.v0)

    def equilibrium(self, settings):
        """The static equilibrium of ``settings`` (absolute state from the assembly
        reference; :class:`shearer.models.equilibrium.Equilibrium`) under gravity and the
        mean drum loads of one drum revolution: the state runs start from and are
        measured from, and the operating point of :meth:`linearise`."""
        return self.physics(settings).equilibrium()

    def static_output(self, settings) -> Output:
        """The static equilibrium as an output over the DOFs."""
        return Output("static_displacement", ("dof",), self.equilibrium(settings).q,
                      "m or rad (see coordinate 'unit')",
                      "static equilibrium under gravity and the mean loads, from the "
                      "assembly reference; displacement is measured from it")

    def summary(self, settings, sol):
        """The steady-window statistics of the vibration about the static equilibrium,
        plus its value per DOF (column ``static``, not a study statistic)."""
        out = super().summary(settings, sol)
        out["static"] = self.equilibrium(settings).q
        return out

    def solver_settings(self, settings, physics):
        """The integrator (Newmark or HHT, ``simulation.solver``) for ``physics``, the
        model's :meth:`physics` object: its own ``solver_settings()``."""
        return physics.solver_settings()


class TractionSwingModel(MachineModel):
    name = "traction-swing"
    title = "13-DOF traction-swing model of the MG500/1130WD (paper 000)"
    paper = "000_c1c659a3fc205515.txt"
    schema = lazy("shearer.models.traction_swing.config:TractionSwingConfig")
    spectra = ("gamma2", "x4")
    sweep_caption = "000 Fig. 9"
    dof_names = lazy("shearer.models.traction_swing.matrices:DOF_NAMES")
    dof_units = lazy("shearer.models.traction_swing.matrices:DOF_UNITS")
    dof_long_names = lazy("shearer.models.traction_swing.matrices:DOF_LONG_NAMES")

    def physics(self, settings):
        from .model import TractionSwing

        return TractionSwing(settings)

    def outputs(self, settings, sol) -> list[Output]:
        import numpy as np

        model = self.physics(settings)
        q = sol.q + self.equilibrium(settings).q  # absolute state for the laws
        (Ff, Sf), (Fr, Sr) = model.wheel_forces(sol.t, q, sol.v)
        rod_names, rod_forces = model.tie_rod_forces(q)
        wheels = {"wheel": ["front", "rear"]}
        return [self.static_output(settings),
            Output("wheel_force", ("wheel", "time"), np.stack([Ff, Fr]), "N",
                   "driving wheel on pin rail (000 Eq. (7)-(10))", wheels),
            Output("wheel_state", ("wheel", "time"), np.stack([Sf, Sr]), "1",
                   "0 no contact, 1 contact, 2 impact", wheels),
            Output("tie_rod_force", ("rod_span", "time"), rod_forces, "N",
                   "tie-rod span force, pre-tension included; 0 when slack "
                   "(000 Eq. (16)-(19))", {"rod_span": rod_names}),
        ]

    def linearise(self, settings):
        """(M, K + df_nl/dq) at the static equilibrium: the wheels at the tangent of their
        static contact forces, slack rod spans out."""
        M, _, K = self.physics(settings).tangent_matrices()
        return M, K
