"""The part file: which parts a run's histories load, their sections, detail categories
and S-N curves, every value with its provenance (``docs/fatigue.md``).

A TOML file of its own (``shearer fatigue --parts FILE``), with one ``[fatigue]``
section, read by the toolkit's loader (:func:`shearer.config.loader.load_config`: value
tables ``{value, provenance, source}``, units, errors naming file, key and reason). It is
not a section of the machine preset, so no model's schema changes; the shipped part files
(``shearer/fatigue/parts/<preset>.toml``) are chosen by the preset a run was made with::

    [fatigue]
    mean_stress = "goodman"          # goodman | walker | none: for parts that say nothing

    [fatigue.parts.tie_rod_ckx]
    kind = "axial"                   # axial | bending | pin | tooth | stress
    model = "traction-swing"         # runs of this model load the part
    source = { variable = "tie_rod_force", select = { rod_span = "ckx_front" } }
    area = { value = "2144 mm^2", provenance = "derived", source = "ISO 898-1 ..." }
    ultimate_strength = { value = "800 MPa", provenance = "assumed", source = "..." }
    sn = { curve = "ec3-direct", category = "50 MPa", size_factor = 0.855 }
"""


import math
import typing
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from ..config.schema import Angle, Area, Force, Length, Pressure, Section, Volume
from ..errors import ConfigError
from .sn_curve import SNCurve, eurocode_direct, eurocode_shear

Method = Literal["goodman", "walker", "none"]


class Ec3Direct(Section):
    """EN 1993-1-9 Fig. 7.1 (direct stress): m = 3 to 5e6, m = 5 to the cut-off at 1e8."""

    curve: Literal["ec3-direct"]
    category: Pressure = Field(gt=0, description="detail category, range at 2e6 cycles")
    size_factor: float = Field(1.0, gt=0, le=1, description="size reduction k_s")

    def build(self) -> SNCurve:
        return eurocode_direct(self.category, self.size_factor)


class Ec3Shear(Section):
    """EN 1993-1-9 Fig. 7.2 (shear): m = 5 to the cut-off at 1e8."""

    curve: Literal["ec3-shear"]
    category: Pressure = Field(gt=0, description="shear detail category at 2e6")

    def build(self) -> SNCurve:
        return eurocode_shear(self.category)


class MaterialCurve(Section):
    """A material's curve: range at reference cycles, slope to the knee, slope after the
    knee to the cut-off ("none": no knee / no cut-off)."""

    curve: Literal["material"]
    reference_range: Pressure = Field(gt=0)
    reference_cycles: float = Field(gt=0, lt=1e15)
    slope: float = Field(gt=0, lt=100)
    knee_cycles: float | Literal["none"] = "none"
    slope_after_knee: float = Field(0.0, ge=0, lt=200,
                                    description="0: the same slope as before the knee")
    cutoff_cycles: float | Literal["none"] = "none"

    def build(self) -> SNCurve:
        knee = math.inf if self.knee_cycles == "none" else float(self.knee_cycles)
        cut = math.inf if self.cutoff_cycles == "none" else float(self.cutoff_cycles)
        try:
            return SNCurve(self.reference_range, self.reference_cycles, self.slope, knee,
                           self.slope_after_knee or self.slope, cut, "material curve")
        except ValueError as exc:
            raise ValueError(str(exc)) from None


def _tagged(key: str, *classes):
    """A union chosen by the field ``key`` (a callable discriminator: the sections'
    number validator runs before every field, which pydantic's plain discriminator
    refuses)."""

    def which(v):
        return v.get(key) if isinstance(v, dict) else getattr(v, key, None)

    members = tuple(Annotated[c, Tag(c.model_fields[key].annotation.__args__[0])]
                    for c in classes)
    tags = ", ".join(repr(c.model_fields[key].annotation.__args__[0]) for c in classes)
    return Annotated[typing.Union[members], Discriminator(  # noqa: UP007
        which, custom_error_type="unknown_kind",
        custom_error_message=f"{key} must be one of {tags}")]


Curve = _tagged("curve", Ec3Direct, Ec3Shear, MaterialCurve)


class Source(Section):
    """Where the part's force (or stress) history comes from: a variable of the run
    (``variable`` with ``select`` of its other coordinates), or a spring ``element`` of the
    model, its force ``k (a . q + offset)`` rebuilt from the stored displacements."""

    variable: str = ""
    select: dict[str, str] = {}
    element: str = ""
    scale: str = Field("", description="a quantity that turns the variable into the part's "
                       "force (N) or stress (Pa), e.g. '1.7e8 N/m' for a measured extension "
                       "of a record; empty: the variable is a force (or stress) already")

    @model_validator(mode="after")
    def _one(self):
        if bool(self.variable) == bool(self.element):
            raise ValueError("give either variable or element")
        return self


class _Part(Section):
    model: str = Field(description="registry name of the model whose runs load the part "
                       "('record': a measured record mapped to no model)")
    description: str = ""
    source: Source
    sn: Curve
    mean_stress: Method | None = None
    ultimate_strength: Pressure = Field(0.0, ge=0, description="for Goodman")
    walker_gamma: float = Field(0.5, gt=0, le=1)


class AxialPart(_Part):
    kind: Literal["axial"]
    area: Area = Field(gt=0)
    preload: Force = 0.0
    concentration: float = Field(1.0, gt=0, le=20)


class BendingPart(_Part):
    kind: Literal["bending"]
    lever: Length = Field(gt=0)
    section_modulus: Volume = Field(gt=0)
    concentration: float = Field(1.0, gt=0, le=20)


class PinPart(_Part):
    kind: Literal["pin"]
    diameter: Length = Field(gt=0)
    planes: int = Field(2, ge=1, le=8)
    factor: float = Field(1.0, gt=0, le=5)


class ToothPart(_Part):
    kind: Literal["tooth"]
    gear: str = Field(description="gear whose load cycles count (the run's load_cycles)")
    face_width: Length = Field(gt=0)
    module: Length = Field(gt=0)
    form: float = Field(gt=0, le=10, description="Y_F (Y_Fa at the tip)")
    stress_correction: float = Field(gt=0, le=10, description="Y_S (Y_Sa at the tip)")
    contact_ratio: float = Field(ge=1, le=3)
    pressure_angle: Angle = Field(0.3490658503988659, gt=0, lt=0.8)
    helix: float = Field(1.0, gt=0, le=2, description="Y_beta")
    face_load: float = Field(1.0, ge=1, le=5, description="K_Fbeta")
    transverse_load: float = Field(1.0, ge=1, le=5, description="K_Falpha")


class StressPart(_Part):
    """An FE hot spot (or any stress history in Pa): the hook for ``shearer.fe``."""

    kind: Literal["stress"]
    factor: float = Field(1.0, gt=0, le=100)


Part = _tagged("kind", AxialPart, BendingPart, PinPart, ToothPart, StressPart)


class FatigueSection(Section):
    mean_stress: Method = "goodman"
    range_bins: int = Field(32, ge=2, le=1000)
    mean_bins: int = Field(16, ge=1, le=1000)
    parts: dict[str, Part]

    @model_validator(mode="after")
    def _goodman_needs_strength(self):
        for name, p in self.parts.items():
            if (p.mean_stress or self.mean_stress) == "goodman" and not p.ultimate_strength:
                raise ValueError(f"parts.{name}: Goodman's correction needs "
                                 "ultimate_strength (or set mean_stress)")
            try:
                p.sn.build()
            except ValueError as exc:
                raise ValueError(f"parts.{name}.sn: {exc}") from None
        return self


class FatigueFile(Section):
    fatigue: FatigueSection


def shipped_parts(preset: str) -> Path | None:
    """The shipped part file of a preset, None if there is none."""
    f = resources.files("shearer.fatigue") / "parts" / f"{preset}.toml"
    return Path(str(f)) if preset and f.is_file() else None


def shipped_names() -> list[str]:
    d = resources.files("shearer.fatigue") / "parts"
    return sorted(e.name[:-5] for e in d.iterdir() if e.name.endswith(".toml"))


def _part_models(path: Path) -> set[str]:
    """The ``model`` of every part of a shipped part file (read as plain TOML)."""
    import tomllib

    raw = tomllib.loads(path.read_text(encoding="utf-8"))
    parts = raw.get("fatigue", {}).get("parts", {})
    return {str(p.get("model", "")) for p in parts.values() if isinstance(p, dict)}


def shipped_for_model(model: str) -> Path | None:
    """The shipped part file whose parts are for runs of ``model`` (the fallback when the
    run's preset has none: a run of a user file that names another preset, or none).
    Several such files: the one named after the model, else a :class:`ConfigError`."""
    if not model:
        return None
    hits = [f for f in map(shipped_parts, shipped_names()) if model in _part_models(f)]
    named = [f for f in hits if f.stem == model]
    if len(hits) > 1 and not named:
        raise ConfigError(f"the shipped part files {', '.join(f.name for f in hits)} all "
                          f"have parts for {model!r} runs: give --parts FILE",
                          file="command line", key="--parts")
    return (named or hits or [None])[0]


def choose_parts(path=None, *, preset: str | None = None,
                 model: str | None = None) -> tuple[Path | None, str]:
    """Which part file a run is counted with, and why: ``path`` (``--parts``), else the
    shipped file of the run's ``preset``, else the shipped file for the run's ``model``
    (:func:`shipped_for_model`). Returns ``(file, reason)``; ``file`` is None for
    ``path`` given (the caller holds it)."""
    if path is not None:
        return None, "given by --parts"
    f = shipped_parts(preset or "")
    if f is not None:
        return f, f"the shipped part file of the run's preset {preset!r}"
    g = shipped_for_model(model or "")
    if g is not None:
        why = (f"the run's preset {preset!r} has none" if preset else
               "the run names no preset")
        return g, f"the shipped part file for {model!r} runs: {why}"
    shipped = ", ".join(shipped_names())
    if not preset:
        raise ConfigError("the run names no preset (a record, an `fe transient` folder or "
                          "a run of a user file)"
                          + (f" and no shipped part file has parts for {model!r} runs"
                             if model else "")
                          + f": give --parts FILE (shipped part files: {shipped})",
                          file="command line", key="--parts")
    raise ConfigError(f"no shipped part file for the preset {preset!r}"
                      + (f" nor for {model!r} runs" if model else "")
                      + f" (shipped: {shipped}); give --parts FILE",
                      file="command line", key="--parts")


def load_parts(path=None, *, preset: str | None = None, model: str | None = None):
    """The validated part file (``LoadedConfig`` of :class:`FatigueFile`): ``path``, or
    the shipped one of ``preset``, or of ``model`` (:func:`choose_parts`)."""
    return load_parts_why(path, preset=preset, model=model)[0]


def load_parts_why(path=None, *, preset: str | None = None, model: str | None = None):
    """``(LoadedConfig, reason)``: :func:`load_parts` and why that file
    (:func:`choose_parts`)."""
    from ..config.loader import ConfigText, load_config

    f, why = choose_parts(path, preset=preset, model=model)
    if f is None:
        return load_config(FatigueFile, path=path), why
    return load_config(FatigueFile, path=ConfigText(f"fatigue/parts/{f.name}",
                                                    f.read_text(encoding="utf-8"))), why


def _hot_spot_of(part, model: str) -> str | None:
    """The hot spot a part reads (a ``stress`` part of ``model`` over a ``hot_spot_*``
    variable with ``select.hot_spot``), None for any other part."""
    src = part.source
    if (part.kind == "stress" and part.model == model and src.variable.startswith("hot_spot")
            and "hot_spot" in src.select):
        return src.select["hot_spot"]
    return None


def fit_hot_spots(loaded, ds, *, given: bool = False):
    """The part file made to fit the hot spots of the run ``ds`` (its ``hot_spot``
    coordinate). Returns ``(LoadedConfig, notes)``.

    * A hot spot of the run that no part reads gets a part generated from the file's
      first hot-spot part (the template): the same kind, curve, detail category,
      correction and strength, their provenance copied (the source says from which
      part), named as the template with the spot's label (``housing_peak6``,
      ``housing_bottom_mid``).
    * A hot-spot part whose spot the run lacks (a run with fewer peaks than the file):
      dropped from a shipped file; from a file the user gave (``given``) a
      :class:`ConfigError` naming the part (it was asked for by name).

    Files without hot-spot parts for the run's model, and runs without hot spots, are
    returned unchanged."""
    import dataclasses

    if "hot_spot" not in ds.coords:
        return loaded, []
    model = str(ds.attrs.get("model", ""))
    spots = [str(h) for h in ds["hot_spot"].to_numpy()]
    fat = loaded.settings.fatigue
    hot = {n: h for n, p in fat.parts.items() if (h := _hot_spot_of(p, model)) is not None}
    if not hot:
        return loaded, []
    absent = [n for n, h in hot.items() if h not in spots]
    if absent and given:
        n = absent[0]
        raise ConfigError(f"reads the hot spot {hot[n]!r}, which the run does not have (its "
                          f"hot spots: {', '.join(spots)}): remove the part, or rerun with "
                          "that hot spot", file=loaded.origin,
                          key=f"fatigue.parts.{n}.source.select.hot_spot")
    template = next(n for n, h in hot.items() if h in spots) if len(absent) < len(hot) \
        else next(iter(hot))
    tpart, tspot = fat.parts[template], hot[template]
    prefix = template[:-len(tspot)] if template.endswith(tspot) else f"{template}_"
    covered = set(hot.values())
    parts = {n: p for n, p in fat.parts.items() if n not in absent}
    params = {k: v for k, v in loaded.params.items()
              if not any(k.startswith(f"fatigue.parts.{n}.") for n in absent)}
    made = []
    for spot in (h for h in spots if h not in covered):
        name = f"{prefix}{spot}"
        while name in parts:
            name += "_"
        src = tpart.source.model_copy(update={"select": {**tpart.source.select,
                                                         "hot_spot": spot}})
        parts[name] = tpart.model_copy(update={"source": src, "description": (
            f"FE hot spot {spot} of the run, generated from {template} (same curve, "
            "category and provenance)")})
        head = f"fatigue.parts.{template}."
        for k, v in loaded.params.items():
            if k.startswith(head) and not k.startswith((f"{head}source.",
                                                         f"{head}description")):
                key = f"fatigue.parts.{name}.{k[len(head):]}"
                params[key] = dataclasses.replace(
                    v, key=key, source=f"{v.source} [copied from {template} for the "
                    f"run's hot spot {spot}]")
        made.append(name)
    notes = []
    if made:
        notes.append(f"{loaded.origin} has no part for the run's hot spots "
                     f"{', '.join(hot_spot for hot_spot in spots if hot_spot not in covered)}"
                     f": generated {', '.join(made)} from {template} (same curve, "
                     f"category {_category(tpart)}, provenance)")
    if absent:
        notes.append(f"the run has no hot spot {', '.join(hot[n] for n in absent)}: "
                     f"{', '.join(absent)} of {loaded.origin} left out")
    if not notes:
        return loaded, []
    settings = loaded.settings.model_copy(update={"fatigue": fat.model_copy(
        update={"parts": parts})})
    return dataclasses.replace(loaded, settings=settings, params=params), notes


def _category(part) -> str:
    sn = part.sn
    if getattr(sn, "category", None):
        return f"{sn.curve} {sn.category / 1e6:g} MPa"
    return sn.curve
