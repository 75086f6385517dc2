"""Consistency of the published numbers themselves.

Where a paper gives a displacement amplitude x, an acceleration amplitude a and the
dominant frequency f of one signal, a narrow-band signal obeys a = (2 pi f)^2 x. The
ratio (2 pi f)^2 x / a tells which printed values cannot all be matched at once by any
model: near 1, consistent; below 1, the acceleration carries higher frequencies than the
dominant one (broadband: possible); far above 1, the printed acceleration is too small
for the printed displacement at that frequency (or the displacement too large), and a
model that reproduces one will miss the other.

Rows: ``data/consistency.csv`` (case, source, signal, x_amplitude, x_unit, a_amplitude,
a_unit, frequency, frequency_source, note).
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from ..config.units import ureg
from ..errors import ConfigError
from .cases import DATA

CONSISTENCY = DATA / "consistency.csv"
#: Ratio band within which the three numbers are called consistent.
BAND = (0.5, 2.0)


def consistency_table(path: Path = CONSISTENCY) -> pd.DataFrame:
    """One row per published signal: predicted a = (2 pi f)^2 x in the published
    acceleration unit, and the ratio predicted / published.

    >>> t = consistency_table()
    >>> bool((t.ratio > 0).all())
    True
    """
    try:
        df = pd.read_csv(path)
    except Exception as exc:  # noqa: BLE001 - any unreadable table is bad input
        raise ConfigError(f"cannot read as CSV ({exc})", file=str(path)) from None
    rows = []
    for i, r in df.iterrows():
        try:
            x = ureg.Quantity(float(r.x_amplitude), str(r.x_unit))
            w = 2 * math.pi * float(r.frequency)
            a_pub = float(r.a_amplitude)
            pred = (x * ureg.Quantity(w, "1/s") ** 2).to(str(r.a_unit)).magnitude
        except Exception as exc:  # noqa: BLE001 - pint and float errors alike
            raise ConfigError(f"{exc}", file=str(path), key=f"row {i + 2} ({r.case})") from None
        ratio = pred / a_pub
        rows.append({"case": r.case, "signal": r.signal, "source": r.source,
                     "x_amplitude": float(r.x_amplitude), "x_unit": r.x_unit,
                     "a_amplitude": a_pub, "a_unit": r.a_unit, "frequency_hz": float(r.frequency),
                     "a_predicted": pred, "ratio": ratio,
                     "consistent": bool(BAND[0] <= ratio <= BAND[1]),
                     "frequency_source": r.frequency_source, "note": r.note})
    return pd.DataFrame(rows)
