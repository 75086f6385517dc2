"""A tiny study model for the fatigue tests (``model = "python:study_model"``, the hook of
:func:`shearer.studies.engine._model`): a run is a tie-rod force history of the
traction-swing layout, 20 cycles of range ``fault.x`` kN about 880 kN; its summary is
``fault.x`` (plus 1 once the file ``fault.drift`` names exists: the code "changed" since
the study ran)."""

from dataclasses import dataclass
from pathlib import Path

import pandas as pd
from fatigue_support import run_dataset, sine_force

# the engine's own test model supplies the DOF layout and the loading of overrides
from shearer.studies._faults import DOF_NAMES, DOF_UNITS, STATISTICS, _Loaded, load

__all__ = ["DOF_NAMES", "DOF_UNITS", "STATISTICS", "load", "run"]


@dataclass(frozen=True)
class _Result:
    summary: pd.DataFrame
    x: float

    def stored_dataset(self):
        return run_dataset(sine_force(880e3, self.x * 1e3, 20))


def run(loaded: _Loaded) -> _Result:
    x = float(loaded.overrides.get("fault.x", 0.0))
    drift = loaded.overrides.get("fault.drift")
    shown = x + (1.0 if drift and Path(drift).exists() else 0.0)
    return _Result(pd.DataFrame([{"dof": "x", "unit": "m", "mean": shown, "rms": shown}]), x)
