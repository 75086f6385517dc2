"""Load presets and user configuration files (TOML), with provenance and clear errors.

File format: sections of the model's schema; each value is either plain (a number in the
field's SI unit, or a string with units) or a table carrying its provenance::

    [cylinder]
    stiffness = { value = "3.5e6 N/m", provenance = "given",
                  source = "002 Sect. 4.2: '3.5x10^6' (printed N s/m, a stiffness: N/m)" }

Provenance kinds: ``given`` (cite paper file and table/equation), ``derived`` (say how),
``assumed`` (say why), ``calibrated`` (say to what). Plain values in a user file get the
provenance ``user`` with the file name. A file may start from a shipped preset and change
only some values::

    [preset]
    extends = "yang2018-cutting-arm"

    [cylinder]
    stiffness = "5e6 N/m"

Every error names the file, the dotted key and the reason (:class:`ConfigError`).
"""

from __future__ import annotations

import copy
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ..errors import ConfigError
from .schema import iter_values

PROVENANCE_KINDS = ("given", "derived", "assumed", "calibrated")
_PARAM_KEYS = {"value", "provenance", "source"}


@dataclass(frozen=True)
class Param:
    """One configuration value with its unit and provenance."""

    key: str
    value: Any
    unit: str | None
    provenance: str
    source: str

    def as_dict(self) -> dict:
        return {"key": self.key, "value": self.value, "unit": self.unit or "",
                "provenance": self.provenance, "source": self.source}


@dataclass(frozen=True)
class LoadedConfig:
    """Validated settings plus the provenance of every leaf value."""

    settings: BaseModel
    params: dict[str, Param]
    origin: str
    preset: dict

    def provenance_table(self) -> list[dict]:
        return [p.as_dict() for p in self.params.values()]


# --- presets --------------------------------------------------------------------------


def _preset_dir():
    return resources.files("shearer.config") / "presets"


def list_presets() -> list[dict]:
    """Name, model and one-line description of every shipped preset."""
    out = []
    for entry in sorted(_preset_dir().iterdir(), key=lambda e: e.name):
        if entry.name.endswith(".toml"):
            raw = tomllib.loads(entry.read_text(encoding="utf-8"))
            head = raw.get("preset", {})
            out.append({"name": head.get("name", entry.name[:-5]),
                        "model": head.get("model", ""),
                        "description": head.get("description", "")})
    return out


def preset_text(name: str) -> str:
    entry = _preset_dir() / f"{name}.toml"
    if not entry.is_file():
        names = ", ".join(p["name"] for p in list_presets())
        raise ConfigError(f"no preset named {name!r} (available: {names})", key="preset")
    return entry.read_text(encoding="utf-8")


def _read_toml(text: str, origin: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"not valid TOML: {exc}", file=origin) from None


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and not (_PARAM_KEYS >= set(v) and "value" in v) and isinstance(
            out.get(k), dict
        ):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def _strip_provenance(raw: dict, origin: str, default_prov: str, default_src: str,
                      prefix: str = "") -> tuple[dict, dict[str, tuple[str, str]]]:
    """Replace {value, provenance, source} tables by their value; collect provenance."""
    plain: dict = {}
    prov: dict[str, tuple[str, str]] = {}
    for k, v in raw.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and "value" in v:
            extra = set(v) - _PARAM_KEYS
            if extra:
                raise ConfigError(
                    f"unknown entries {sorted(extra)} in a value table "
                    "(allowed: value, provenance, source)", file=origin, key=key)
            kind = v.get("provenance", default_prov)
            if kind not in PROVENANCE_KINDS and kind != default_prov:
                raise ConfigError(
                    f"provenance must be one of {', '.join(PROVENANCE_KINDS)} (got {kind!r})",
                    file=origin, key=key)
            src = v.get("source", "")
            if kind in PROVENANCE_KINDS and not str(src).strip():
                raise ConfigError(f"provenance {kind!r} needs a source (cite or explain)",
                                  file=origin, key=key)
            plain[k] = v["value"]
            prov[key] = (kind, str(src) if src else default_src)
        elif isinstance(v, dict):
            sub, subprov = _strip_provenance(v, origin, default_prov, default_src, key + ".")
            plain[k] = sub
            prov.update(subprov)
        else:
            plain[k] = v
            prov[key] = (default_prov, default_src)
    return plain, prov


def _format_validation(exc: ValidationError, origin: str,
                       override_keys=()) -> ConfigError:
    lines = []
    first_key = None
    for err in exc.errors():
        key = ".".join(str(p) for p in err["loc"]) or "(top level)"
        first_key = first_key or key
        msg = err["msg"]
        for pre in ("Value error, ", "Assertion failed, "):
            if msg.startswith(pre):
                msg = msg[len(pre):]
        if err["type"] == "missing":
            msg = "missing (this key is required)"
        elif err["type"] == "extra_forbidden":
            msg = "unknown key (check the spelling; see `shearer presets show`)"
        elif "input" in err and err["type"] not in ("value_error",):
            msg = f"{msg} (got {err['input']!r})"
        where = "command line" if key in override_keys else origin
        lines.append(f"{where}: {key}: {msg}")
    ce = ConfigError("\n".join(lines))
    ce.file, ce.key = origin, first_key
    return ce


@dataclass(frozen=True)
class ConfigText:
    """A configuration file's contents held in memory, accepted by :func:`load_config`
    wherever a path is: a study carries its user file to the workers (and into its store,
    for resuming) this way. ``name`` stands for the file in errors and provenance."""

    name: str
    text: str

    @classmethod
    def read(cls, path: str | Path) -> ConfigText:
        path = Path(path)
        try:
            return cls(str(path), path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise ConfigError(f"cannot read the file ({exc.strerror})",
                              file=str(path)) from None


def load_config(schema: type[BaseModel], *, preset: str | None = None,
                path: str | Path | ConfigText | None = None, overrides: dict | None = None,
                model: str | None = None,
                known_sections: set[str] | None = None) -> LoadedConfig:
    """Validate a preset, a user file (which may ``extends`` a preset), and command-line
    ``overrides`` (dotted keys) against ``schema``.

    ``known_sections``: for a machine description read by several models, the top-level
    sections any of them uses. Sections in it that ``schema`` does not use are dropped
    before validation; a section outside it is still an error (a misspelt section is not
    silently ignored).

    Raises :class:`ConfigError` naming file, key and reason.
    """
    if isinstance(path, ConfigText):
        origin, text, file_name = path.name, path.text, Path(path.name).name
    elif path is not None:
        path = Path(path)
        origin, file_name = str(path), path.name
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ConfigError(f"cannot read the file ({exc.strerror})", file=origin) from None
    if path is not None:
        raw_user = _read_toml(text, origin)
        head = raw_user.get("preset", {})
        if not isinstance(head, dict):
            raise ConfigError("must be a table", file=origin, key="preset")
        base_name = head.get("extends") or preset
        plain, prov = _strip_provenance(
            {k: v for k, v in raw_user.items() if k != "preset"}, origin, "user",
            f"set in {file_name}")
        if base_name:
            base_origin = f"preset {base_name}"
            raw_base = _read_toml(preset_text(base_name), base_origin)
            bplain, bprov = _strip_provenance(
                {k: v for k, v in raw_base.items() if k != "preset"}, base_origin, "preset",
                base_name)
            bprov.update(prov)
            plain, prov = _merge(bplain, plain), bprov
            head = {**raw_base.get("preset", {}), **{k: v for k, v in head.items()
                                                     if k != "extends"}}
    elif preset is not None:
        origin = f"preset {preset}"
        raw = _read_toml(preset_text(preset), origin)
        head = raw.get("preset", {})
        plain, prov = _strip_provenance({k: v for k, v in raw.items() if k != "preset"},
                                        origin, "preset", preset)
    else:
        raise ConfigError("give a preset name or a configuration file")
    if known_sections is None and head.get("model") == "machine":
        from .machine import MACHINE_SECTIONS

        known_sections = MACHINE_SECTIONS
    if known_sections is not None:
        unknown = sorted(set(plain) - known_sections - set(schema.model_fields))
        if unknown:
            raise ConfigError(f"unknown section(s) {', '.join(unknown)} (known: "
                              f"{', '.join(sorted(known_sections))})", file=origin,
                              key=unknown[0])
        plain = {k: v for k, v in plain.items() if k in schema.model_fields}
    if model is not None and head.get("model") not in (None, model, "machine"):
        raise ConfigError(f"is a preset for the {head.get('model')!r} model, not {model!r}",
                          file=origin, key="preset.model")
    for key, value in (overrides or {}).items():
        node = plain
        parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ConfigError("is not a section", file="command line", key=key)
        node[parts[-1]] = value
        prov[key] = ("user", "command line")
    try:
        settings = schema.model_validate(plain)
    except ValidationError as exc:
        raise _format_validation(exc, origin, set(overrides or {})) from None
    params: dict[str, Param] = {}
    for key, value, unit, _desc in iter_values(settings):
        kind, src = prov.get(key, ("default", "schema default"))
        params[key] = Param(key, value, unit, kind, src)
    return LoadedConfig(settings=settings, params=params, origin=origin, preset=dict(head))


def load_preset(name: str, schema: type[BaseModel]) -> LoadedConfig:
    """Shortcut for ``load_config(schema, preset=name)``."""
    return load_config(schema, preset=name)
