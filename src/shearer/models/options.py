"""Command-line options of the operating condition, shared by the machine models
(``shearer run MODEL --speed ... --depth ...``; :class:`~shearer.models.base.Option`).

One definition per option, so the models that take it (the two 13-DOF machines of 000 and
001, the complete machine and the gear train of 004) read it the same way and say the
same in ``--help``.
"""

from __future__ import annotations

from .base import Option, quantity_text


def _oblique(value) -> dict:
    """``--oblique A``: the sump-in angle of oblique cutting (004 Eq. (32))."""
    return {"excitation.oblique_angle": quantity_text(value, "deg")}


SPEED = Option("speed", "condition.traction_speed", "traction speed, m/min", unit="m/min",
               minimum=0.0)
HARDNESS = Option("hardness", "condition.hardness", "coal hardness f", kind="float")
PITCH = Option("pitch", "operation.pitch", "pitch angle, deg", unit="deg")
SEED = Option("seed", "stochastic.seed", "random seed of the loads", kind="int")
DEPTH = Option("depth", "condition.depth", "cutting depth, m (or with a unit, '600 mm')",
               unit="m", minimum=0.0)
OBLIQUE = Option("oblique", None, "oblique (sump-in) cutting at this angle, deg "
                 "(004 Eq. (32)); 0: straight cutting", kind="quantity",
                 to_overrides=_oblique)
START_DEPTH = Option("start-depth", "excitation.oblique_start_depth", "oblique cutting: "
                     "depth at t = 0, m (or with a unit, '300 mm'); it grows to --depth",
                     unit="m", minimum=0.0)
