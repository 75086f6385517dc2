"""``shearer validate``: every published comparison of the papers' copies that the models
implemented so far support, against our values, with a tolerance per source (issue 7).

The published values live in ``data/*.csv``, each row citing the paper file, the table
(or section) and the cell. :func:`run_validation` runs each model once at the base
condition and returns one row per case: published, ours, relative error, tolerance, pass.
:func:`shearer.validation.consistency.consistency_table` checks the published numbers
against each other.

>>> from shearer.validation import read_cases
>>> cases = read_cases()
>>> sorted(cases.model.unique())
['cugh', 'cutting-arm', 'drum-loads', 'traction-swing', 'vertical-pitch']
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from ..config.units import ureg
from ..results import _atomic, write_csv
from .cases import read_cases
from .consistency import consistency_table
from .ours import compute

__all__ = ["basis_counts", "consistency_table", "read_cases", "run_validation",
           "write_validation"]

OUTPUT_COLUMNS = ["case", "source", "quantity", "published", "ours", "rel_error", "tolerance",
                  "pass", "basis", "variant"]


def _convert(value: float, unit: str, to: str) -> float:
    if unit == to or not to:
        return value
    return float(ureg.Quantity(value, unit).to(to).magnitude)


def judge(published: float, ours: float, tolerance: float, check: str) -> tuple[float, bool]:
    """(relative error, pass) of one case; a missing value fails.

    >>> judge(-0.2, -0.19, 0.1, "sign_rel")
    (0.05, True)
    >>> judge(-0.2, 0.19, 0.1, "sign_rel")[1], judge(-0.2, 0.19, 0.1, "rel")[1]
    (False, False)
    """
    if ours is None or not math.isfinite(ours):
        return float("nan"), False
    rel = (ours - published) / abs(published) if published != 0 else float("inf")
    ok = abs(rel) <= tolerance
    if check == "sign_rel":
        ok = ok and (ours > 0) == (published > 0)
    return round(rel, 12), bool(ok)


def run_validation(cases: pd.DataFrame | None = None, duration: float | None = None,
                   progress=None, config=None, seeds: int = 1) -> pd.DataFrame:
    """One row per case: the output columns plus unit, description, note and error.
    ``config``: a configuration file (path) for the drum loads and the models of the
    machine description instead of the ``mg500-1130wd`` preset
    (:mod:`shearer.validation.ours`); ``seeds``: the machine models' statistics as the mean
    over that many load seeds."""
    cases = read_cases() if cases is None else cases
    outcomes = compute(cases, duration, progress, config, seeds)
    rows = []
    for r, o in zip(cases.itertuples(), outcomes, strict=True):
        ours, error = None, o.error
        if o.value is not None:
            try:
                ours = _convert(o.value, o.unit, r.unit)
            except Exception as exc:  # noqa: BLE001 - pint: incompatible units
                error = f"cannot convert our {o.unit} to {r.unit}: {exc}"
        rel, ok = judge(r.published, ours, r.tolerance, r.check)
        rows.append({"case": r.case, "source": r.source, "quantity": r.quantity,
                     "published": r.published, "ours": float("nan") if ours is None else ours,
                     "rel_error": rel, "tolerance": r.tolerance, "pass": ok, "unit": r.unit,
                     "check": r.check, "description": r.description, "note": r.note,
                     "error": error, "basis": r.basis, "variant": r.variant})
    return pd.DataFrame(rows)


def basis_counts(table: pd.DataFrame) -> pd.DataFrame:
    """Cases and passes per basis (input, calibrated, predicted), in that order: only the
    predicted cases test the model; input and calibrated ones are true by construction or
    by fit.

    >>> t = pd.DataFrame({"basis": ["input", "predicted", "predicted"],
    ...                   "pass": [True, False, True]})
    >>> basis_counts(t).to_dict("records")[2]
    {'basis': 'predicted', 'cases': 2, 'passed': 1}
    """
    from .cases import BASES

    return pd.DataFrame([{"basis": b, "cases": int((table["basis"] == b).sum()),
                          "passed": int(table.loc[table["basis"] == b, "pass"].sum())}
                         for b in BASES])


def write_validation(table: pd.DataFrame, out: Path,
                     consistency: pd.DataFrame | None = None) -> dict[str, Path]:
    """``out/validation.csv`` (the issue's columns, then unit and note) and
    ``out/validation.html`` (cases and the consistency of the published numbers)."""
    from .html import validation_html

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    consistency = consistency_table() if consistency is None else consistency
    csv = write_csv(table[OUTPUT_COLUMNS + ["unit", "note", "error"]], out / "validation.csv")
    text = validation_html(table, consistency)
    html = _atomic(out / "validation.html", lambda tmp: Path(tmp).write_text(text, "utf-8"))
    return {"csv": csv, "html": html}
