"""``shearer run cugh``: 004 end to end as a composite (:mod:`shearer.models.composite`).

Drum loads -> complete machine (hinge-hole forces, 004 Eq. (1)-(14), Fig. 8) and gear
train (bearing-hole forces, 004 Eq. (114), Fig. 10) -> FE housing transient (004 Section
4.2) -> accelerations at the two sensor points (004 Fig. 13, Table 4) and their PSD
(004 Fig. 16), the PSD's dominant frequencies against 004's 950, 1250, 1400 Hz
(004 Section 4.3). The chain is :mod:`shearer.cugh.chain`; decisions: docs/cugh.md.

DOFs of the result: ``<sensor>_<direction>`` (``spur_x`` ... ``planetary_z``, m), the
sensor displacement, velocity and acceleration of the housing frame (x along the arm,
y the bore axes, z up). Derived outputs (:mod:`shearer.cugh.outputs`): ``hole_force``,
``hinge_resultant``, ``natural_frequency``, ``acceleration_psd``, ``peak_acceleration``,
``dominant_frequency``.
"""

from __future__ import annotations

from ..models.base import STEADY_STATISTICS, Dof, Option, lazy, quantity_text
from ..models.composite import Composite

PAPER = "004_b050cfbeeb357ad9.txt"
SENSOR_DIRECTIONS = ("x", "y", "z")


def _oblique(value) -> dict:
    return {"condition.oblique_angle": quantity_text(value, "deg")}


class CughComposite(Composite):
    steady_start_cap = 0.1
    name = "cugh"
    title = ("cutting-unit gearbox housing, 004 end to end: complete machine and gear "
             "train into the FE housing, sensor accelerations and PSD (paper 004)")
    paper = PAPER
    schema = lazy("shearer.cugh.config:CughConfig")
    settings_file = lazy("shearer.cugh.config:SETTINGS")
    statistics = (*STEADY_STATISTICS, "acc_peak")
    spectra = ("planetary_z", "spur_z")
    output_rate = "full"  # the 10 kHz transient grid: the PSD's content reaches 2-4 kHz
    printed = (("acc_rms", "acc rms m/s^2", ".3e"), ("acc_peak", "acc peak m/s^2", ".3e"))
    print_unit = False  # the sensors' DOF unit is m; the printed columns are m/s^2
    options = (
        Option("speed", "condition.traction_speed", "traction speed, m/min", unit="m/min",
               minimum=0.0),
        Option("depth", "condition.depth", "cutting depth, m (or with a unit, '600 mm'); "
               "oblique: the depth the sump-in grows to", unit="m", minimum=0.0),
        Option("oblique", None, "oblique (sump-in) cutting at this angle, deg (004 Eq. "
               "(32)); 0: straight line cutting", kind="quantity", to_overrides=_oblique),
        Option("start-depth", "condition.start_depth", "oblique cutting: the depth at t = 0, "
               "m (or with a unit, '100 mm')", unit="m", minimum=0.0),
        Option("seed", "condition.seed", "random seed of the drum loads", kind="int"),
        Option("mesh-size", "housing.mesh_size", "element size of the FE housing, m (or "
               "with a unit; 0.15 m: a coarse mesh for a quick look)", unit="m",
               minimum=0.0),
        Option("order", "housing.order", "FE element order, 1 or 2", kind="int"),
        Option("modes", "housing.modes", "housing modes kept", kind="int"),
        Option("support", "housing.support", "free (every hole loaded, inertia relief) or "
               "pinned (hinges pinned, bearing holes loaded)", kind="str"),
    )

    def check_options(self, values: dict) -> None:
        from ..errors import ConfigError

        if values.get("solver"):
            raise ConfigError("the housing transient has one integrator (Newmark's average "
                              "acceleration, modal); the sub-models keep their own",
                              file="command line", key="--solver")

    def dofs(self, settings) -> tuple[Dof, ...]:
        from ..fe.config import load_housing

        sensors = load_housing().settings.sensors.names
        return tuple(Dof(f"{s}_{d}", "m", f"{s} sensor, {d} (housing frame)")
                     for s in sensors for d in SENSOR_DIRECTIONS)

    def solve(self, loaded):
        from .outputs import solution

        return solution(self, loaded.settings)

    def summary(self, settings, sol):
        import numpy as np

        df = super().summary(settings, sol)
        sel = sol.t >= self.steady_start(settings)
        df["acc_peak"] = np.abs(sol.a[sel]).max(axis=0)
        return df

    def attrs(self, settings) -> dict:
        return {"equations": "004 Eq. (1)-(14), (114); 004 Section 4.2",
                "sub_models": "complete-machine (mg500-1180wd-complete-machine), gear-train "
                              "(mg500-1180wd-gear-train)",
                "reconstructions": "docs/cugh.md"}

    def plot(self, result, out):
        from .figures import plot_cugh

        return plot_cugh(result, out, self.steady_start(result.settings))
