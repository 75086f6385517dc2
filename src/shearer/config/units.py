"""Units at the edges, SI inside.

Values in configuration files are either bare numbers, taken in the SI unit the field
documents, or strings with a unit (``"3 m/min"``, ``"27 deg"``, ``"32 rpm"``), parsed by
`pint <https://pint.readthedocs.io>`_ and converted to that SI unit. pint is the
maintained standard for physical units in Python; it checks dimensions, so
``traction_speed = "3 kg"`` is rejected with a clear message instead of being misread.

pint itself is lenient: it drops characters it does not know (``"−15 deg"`` with a
Unicode minus is +15 deg, ``"3,5 m"`` is 35 m, ``"3 m $"`` is 3 m) and evaluates powers
of any size (``"10**10**10 m"`` never ends). So every string is checked here first
(:func:`quantity_text`), and only a string of the grammar below reaches pint:

* typographic characters as pasted from a PDF are read as what they stand for: the
  Unicode minus sign and the dashes (U+2212, U+2010-U+2015, U+FE58, U+FE63, U+FF0D,
  U+2796, U+02D7) as ``-``; no-break and thin spaces as a space; ``·`` ``⋅`` ``×``
  ``∙`` as ``*``; ``∕`` ``÷`` ``⁄`` as ``/``; ``µ`` ``μ`` as the micro prefix ``u``;
  ``°`` as ``deg``; superscript exponents (``m²``, ``s⁻¹``) as ``^2``, ``^-1``;
* after that only ASCII letters, digits, spaces and ``. _ + - * / ^ ( )`` are allowed
  (a comma, a letter of another script, a control or right-to-left character is an
  error naming the character);
* ``+`` and ``-`` are signs, never sums: only before the number (``-15 deg``), in a
  number's exponent (``1e-3``) or before an exponent (``s^-1``), so ``"2 m–3 m"``
  (a range) is refused instead of read as -1 m;
* at most :data:`MAX_LENGTH` characters, brackets nested at most :data:`MAX_DEPTH`
  deep, and a power's exponent a plain number of magnitude at most
  :data:`MAX_EXPONENT`, not itself raised to a power (``m^2``, ``10^6``, ``N/m^1.5``).
"""

from __future__ import annotations

import math
import re
import unicodedata

import pint


def _registry() -> pint.UnitRegistry:
    """pint's registry, from its on-disk cache of the parsed definitions where one can be
    kept (``cache_folder=":auto:"``, the user's cache folder: 0.03 s instead of 0.3-0.7 s
    to build, the largest part of a run's start-up); without, where the folder cannot be
    written."""
    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # noqa: BLE001 - a read-only or missing cache folder, any OS error
        return pint.UnitRegistry()


ureg = _registry()
ureg.define("rpm = revolution / minute")

MAX_LENGTH = 100
"""Longest quantity string accepted (characters); the shipped presets use at most 16."""
MAX_EXPONENT = 30
"""Largest magnitude of a power's exponent (``10^30``, ``m^-30``)."""
MAX_DEPTH = 3
"""Deepest nesting of brackets in a quantity string."""

#: read as an ASCII hyphen-minus: the minus sign and the dashes a PDF or a word processor
#: puts where a minus was meant
MINUS_SIGNS = ("\u2212\u2010\u2011\u2012\u2013\u2014\u2015\ufe58\ufe63\uff0d\u2796\u02d7")
_SPACES = "\u00a0\u2002\u2003\u2004\u2005\u2006\u2007\u2008\u2009\u200a\u202f\u205f\u3000\t"
_TRANSLATE = str.maketrans(
    {**{c: "-" for c in MINUS_SIGNS}, **{c: " " for c in _SPACES},
     **{c: "*" for c in "\u00b7\u22c5\u00d7\u2219"}, **{c: "/" for c in "\u2215\u00f7\u2044"},
     "\u00b5": "u", "\u03bc": "u"})
_SUPERSCRIPT = str.maketrans("\u207b\u207a\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077"
                             "\u2078\u2079", "-+0123456789")
_SUPERSCRIPT_RUN = re.compile("[\u207b\u207a]?[\u2070\u00b9\u00b2\u00b3\u2074-\u2079]+")
_ALLOWED = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 ._+-*/^()")
_TOKEN = re.compile(r"\s*(?:(?P<num>(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)"
                    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>\*\*|[-+*/^()]))")


class UnitParseError(ValueError):
    """A value could not be read as a quantity of the expected dimension."""


_BIDI_RTL = {"R", "AL", "RLE", "RLO", "LRE", "LRO", "PDF", "RLI", "LRI", "FSI", "PDI"}


def escape(text: str) -> str:
    """``text`` safe for a terminal: control, invisible and right-to-left characters as
    ``\\x..``/``\\u..`` escapes (they could hide or reorder what a message says)."""
    return "".join(c if c.isprintable() and unicodedata.bidirectional(c) not in _BIDI_RTL
                   else ascii(c)[1:-1] for c in text)


def quoted(text: str, limit: int = 40) -> str:
    """``'text'`` escaped (:func:`escape`), cut to ``limit`` characters."""
    if len(text) > limit:
        text = text[:limit - 3] + "..."
    return "'" + escape(text).replace("'", "\\'") + "'"


def char_name(c: str) -> str:
    """``'§' (U+00A7 SECTION SIGN)``; a control, invisible or right-to-left character
    escaped."""
    name = unicodedata.name(c, "")
    return f"{quoted(c)} (U+{ord(c):04X}{' ' + name if name else ''})"


def quantity_text(text: str) -> str:
    """The ASCII form of a quantity or number string, checked against the grammar of the
    module docstring; :class:`UnitParseError` naming the limit or the character.

    >>> quantity_text("\u221215\u00a0deg")
    '-15 deg'
    >>> quantity_text("3 m\u00b7s\u207b\u00b2")
    '3 m*s^-2'
    """
    shown = quoted(text)
    if len(text) > MAX_LENGTH:
        raise UnitParseError(f"a quantity of {len(text)} characters (limit {MAX_LENGTH}): "
                             f"{shown}")
    s = text.translate(_TRANSLATE)
    s = s.replace("\u00b0C", "degC").replace("\u00b0F", "degF").replace("\u00b0", " deg")
    s = _SUPERSCRIPT_RUN.sub(lambda m: "^" + m.group(0).translate(_SUPERSCRIPT), s)
    s = re.sub(" {2,}", " ", s).strip()
    for c in s:
        if c not in _ALLOWED:
            hint = (" (a decimal comma? write 3.5; no thousands separators)" if c == ","
                    else "")
            raise UnitParseError(f"{shown}: character {char_name(c)} is not allowed in a "
                                 "quantity (ASCII letters, digits, spaces and . _ + - * / ^ "
                                 f"( ) only){hint}")
    if not s:
        raise UnitParseError("an empty value (give a number, with a unit if it has one)")
    _check_grammar(s, shown)
    return s


def _check_grammar(s: str, shown: str) -> None:
    tokens: list[tuple[str, str]] = []
    pos = 0
    while pos < len(s):
        m = _TOKEN.match(s, pos)
        if not m or m.end() == pos:  # only a lone "." or "_" can get here
            raise UnitParseError(f"{shown}: cannot read {s[pos:].strip()[:20]!r}")
        kind = m.lastgroup
        tokens.append((kind, m.group(kind)))
        pos = m.end()
        while pos < len(s) and s[pos] == " ":
            pos += 1
    depth = 0
    for i, (kind, tok) in enumerate(tokens):
        prev = tokens[i - 1] if i else ("", "")
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ("", "")
        if kind == "num" and i and prev[0] != "op":
            raise UnitParseError(f"{shown}: a number after {prev[1]!r} without an operator "
                                 "(one number, then the unit; '3.5e6 N/m' or '3.5*10^6 N/m')")
        if kind == "num" and prev[1] == ")":
            raise UnitParseError(f"{shown}: a number after ')' without an operator")
        if tok in ("+", "-") and kind == "op":
            if i and prev[1] not in ("^", "**"):
                raise UnitParseError(
                    f"{shown}: {tok!r} may stand only before the number or an exponent; a "
                    "quantity is one number and a unit, not a sum or a range (e.g. "
                    "'-15 deg', 'm*s^-2')")
            if nxt[0] != "num":
                raise UnitParseError(f"{shown}: {tok!r} must be followed by a number")
        elif tok in ("^", "**"):
            j = i + 1
            if j < len(tokens) and tokens[j][1] in ("+", "-"):
                j += 1
            if prev[0] not in ("num", "name") and prev[1] != ")":
                raise UnitParseError(f"{shown}: {tok!r} needs a unit or a number before it")
            if j >= len(tokens) or tokens[j][0] != "num":
                raise UnitParseError(f"{shown}: the exponent after {tok!r} must be a plain "
                                     "number (e.g. 'm^2', 's^-1', 'm^1.5')")
            if abs(float(tokens[j][1])) > MAX_EXPONENT:
                raise UnitParseError(f"{shown}: exponent {tokens[j][1]} is beyond the limit "
                                     f"of {MAX_EXPONENT}")
            if j + 1 < len(tokens) and tokens[j + 1][1] in ("^", "**"):
                raise UnitParseError(f"{shown}: a power of a power; write one exponent")
        elif tok in ("*", "/"):
            if not i or prev[1] in ("(", "*", "/", "^", "**", "+", "-"):
                raise UnitParseError(f"{shown}: {tok!r} needs a unit or a number before it")
            if nxt[0] not in ("num", "name") and nxt[1] != "(":
                raise UnitParseError(f"{shown}: {tok!r} needs a unit or a number after it")
        elif tok == "(":
            depth += 1
            if depth > MAX_DEPTH:
                raise UnitParseError(f"{shown}: brackets nested more than {MAX_DEPTH} deep")
            if nxt[1] == ")" or not nxt[1]:
                raise UnitParseError(f"{shown}: an empty or unclosed bracket")
        elif tok == ")":
            depth -= 1
            if depth < 0:
                raise UnitParseError(f"{shown}: a ')' without its '('")
    if depth:
        raise UnitParseError(f"{shown}: a '(' without its ')'")


def number_text(value):
    """A plain number field's string in ASCII (the minus signs and dashes as ``-``), for
    pydantic to parse; anything else unchanged. :class:`UnitParseError` for a character
    that has no place in a number."""
    if not isinstance(value, str):
        return value
    if len(value) > MAX_LENGTH:
        return quantity_text(value)  # the length message
    s = value.translate(_TRANSLATE).strip()
    for c in s:
        if not c.isascii() or not c.isprintable():
            raise UnitParseError(f"{quoted(value)}: character {char_name(c)} is not allowed "
                                 "in a number")
    return s


def parse_quantity(value, unit: str) -> float:
    """Return ``value`` as a float in ``unit`` (the field's SI unit).

    >>> parse_quantity("3 m/min", "m/s")
    0.05
    >>> round(parse_quantity("27 deg", "rad"), 6)
    0.471239
    >>> parse_quantity(2.5, "m")
    2.5
    >>> parse_quantity("\u22122.5 m", "m")
    -2.5
    """
    if isinstance(value, bool):
        raise UnitParseError(f"expected a number or a quantity in {unit}, got a boolean")
    if isinstance(value, int | float):
        try:
            x = float(value)
        except OverflowError:
            raise UnitParseError(f"an integer of {len(str(abs(value)))} digits is too large "
                                 "for a number") from None
    elif isinstance(value, str):
        text = quantity_text(value)
        x = _parse_text(text, value, unit)
    else:
        raise UnitParseError(
            f"expected a number or a quantity in {unit}, got {_type_name(value)}"
        )
    if not math.isfinite(x):
        raise UnitParseError(f"{value!r} is not a finite number")
    return x


def _type_name(value) -> str:
    return {dict: "a table", list: "an array"}.get(type(value), type(value).__name__)


def _parse_text(text: str, value: str, unit: str) -> float:
    if _is_number(text):
        return float(text)
    try:
        q = ureg.Quantity(text)
    except Exception as exc:  # pint raises several types for bad text
        reason = str(exc).strip() or f"{type(exc).__name__}: not a quantity pint can read"
        raise UnitParseError(f"cannot read {value!r} as a quantity ({reason})") from None
    try:
        if isinstance(q, int | float):
            return float(q)
        if q.dimensionless and unit in ("", "1"):
            return float(q.to("").magnitude)
        return float(q.to(unit).magnitude)
    except pint.DimensionalityError:
        have = f"units of {q.units:~}" if not q.dimensionless else "no units"
        raise UnitParseError(f"{value!r} has {have} but {unit} is expected") from None
    except (OverflowError, ZeroDivisionError, ArithmeticError):
        raise UnitParseError(f"{value!r} is out of the range of a number") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
