"""Settings of the 004 end-to-end chain ``shearer run cugh`` (docs/cugh.md). SI inside.

The shipped settings ``cugh.toml`` (beside this module) hold every value as ``{value,
provenance, source}``; the command line overrides them by dotted keys. Sections:
``[condition]`` (the working condition of 004 Table 4, passed on to the complete machine
and the gear train), ``[simulation]`` (the common time grid of the housing transient),
``[housing]`` (FE mesh, modes, damping, support), ``[hinge]`` (the statics rule that splits
the complete machine's hinge resultant onto the housing's two articulated holes),
``[hot_spots]`` (the housing points whose stress histories the run stores for fatigue,
:mod:`shearer.fe.hot_spots`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from ..config.schema import Angle, Length, Quantity, Section, Speed, Time

SETTINGS = Path(__file__).with_name("cugh.toml")
"""The shipped settings of the chain."""

Frequency = Quantity["Hz"]


class Condition(Section):
    """One working condition of 004 Table 4 (004 Section 4.2)."""

    traction_speed: Speed = Field(gt=0, description="traction speed v_q")
    depth: Length = Field(gt=0, description="cutting depth (straight), or the depth the "
                          "sump-in grows to (oblique)")
    oblique_angle: Angle = Field(ge=0, lt=math.pi / 2, description="oblique (sump-in) "
                                 "angle of 004 Eq. (32); 0: straight line cutting")
    start_depth: Length = Field(ge=0, description="oblique cutting: the depth at t = 0 "
                                "(the compared depth of 004 Table 4)")
    seed: int = Field(ge=0, description="random seed of the drum loads (both models)")
    side: Literal["right", "left"] = Field(description="whose cutting unit the housing is: "
                                           "the right one leads (the load library's front "
                                           "drum in both models)")

    @model_validator(mode="after")
    def _depths(self):
        if self.start_depth > self.depth:
            raise ValueError(f"start_depth ({self.start_depth:g} m) exceeds depth "
                             f"({self.depth:g} m)")
        return self


class Simulation(Section):
    """The time grid of the housing transient (the sub-models keep their own steps and
    are sampled onto it)."""

    dt: Time = Field(gt=0, description="time step of the housing transient")
    duration: Time = Field(gt=0, description="simulated time (all three models)")
    steady_start: Time = Field(ge=0, description="start of the window the peaks, PSD and "
                               "statistics are taken over")

    @model_validator(mode="after")
    def _window(self):
        if self.steady_start >= self.duration:
            raise ValueError(f"steady_start ({self.steady_start:g} s) must be before the "
                             f"end ({self.duration:g} s)")
        if self.duration < 20 * self.dt:
            raise ValueError(f"duration ({self.duration:g} s) holds fewer than 20 steps of "
                             f"dt ({self.dt:g} s)")
        return self


class Housing(Section):
    """The FE housing of :mod:`shearer.fe.housing` and how it is solved."""

    mesh_size: Length = Field(gt=0, description="element size of the built-in housing")
    order: Literal[1, 2] = Field(description="P1 or P2 tetrahedra")
    modes: int = Field(ge=2, le=400, description="modes kept (rigid-body modes included "
                       "when the housing is free)")
    damping_ratio: float = Field(gt=0, lt=1, description="modal damping ratio of every "
                                 "elastic mode")
    support: Literal["free", "pinned"] = Field(
        description="free: no constraint, every hole loaded, the response relative to the "
        "rigid-body motion (inertia relief); pinned: both hinge holes pinned (the FE's "
        "service condition), only the bearing holes loaded")


class Hinge(Section):
    """Statics rule of the split of the hinge resultant (docs/cugh.md)."""

    cylinder_angle: Angle = Field(ge=-math.pi / 2, le=math.pi / 2, description="line of "
                                  "action of the lift cylinder at the cylinder eye, from "
                                  "the vertical towards +x of the housing")


class HotSpots(Section):
    """The hot spots of the housing whose stress histories the run stores
    (:class:`shearer.fe.hot_spots.HotSpotSpec`)."""

    count: int = Field(ge=0, le=50, description="hot spots of highest von Mises stress "
                       "(peak1 ... peakN)")
    min_distance: Length = Field(ge=0, description="least distance between two peak hot "
                                 "spots")
    exclude_coupled: bool = Field(description="no peak hot spot on an element touching a "
                                  "coupled hole (the rigid coupling's rim is an artefact)")
    names: list[str] = Field(description="user points, one name each")
    x: list[Length] = Field(description="user points: x in the housing frame")
    y: list[Length] = Field(description="user points: y in the housing frame")
    z: list[Length] = Field(description="user points: z in the housing frame")
    groups: list[str] = Field(description="node groups of the housing mesh (or selectors "
                              "such as 'x<0.2'): the highest point of each")

    @model_validator(mode="after")
    def _points(self):
        if not len(self.names) == len(self.x) == len(self.y) == len(self.z):
            raise ValueError("names, x, y and z must have one entry per point")
        if len(set(self.names)) != len(self.names):
            raise ValueError("names: every point needs its own name")
        if self.count == 0 and not self.names and not self.groups:
            raise ValueError("count: no hot spot (give count > 0, points or groups)")
        return self

    def spec(self, coupled: tuple[str, ...] = ()):
        """The :class:`~shearer.fe.hot_spots.HotSpotSpec` (``coupled``: the hole groups
        excluded when ``exclude_coupled``)."""
        from ..fe.hot_spots import HotSpotSpec

        points = {n: (x, y, z) for n, x, y, z in zip(self.names, self.x, self.y, self.z,
                                                     strict=True)}
        return HotSpotSpec(self.count, self.min_distance, points, tuple(self.groups),
                           tuple(coupled) if self.exclude_coupled else ())


class CughConfig(Section):
    condition: Condition
    simulation: Simulation
    housing: Housing
    hinge: Hinge
    hot_spots: HotSpots
