"""Spread of the statistics over the load seeds (summary_seeds.csv)."""

import math

import numpy as np
import pandas as pd
import pytest

from shearer.studies import StudyDefinition, run_study, seed_spread
from shearer.studies.spread import SPREAD_COLUMNS


def test_spread_of_a_known_sample(tmp_path):
    """_faults gives x + seed: over seeds 0..4 the mean is x + 2, the sample std
    sqrt(2.5), the percentiles those of 0..4 shifted by x."""
    d = StudyDefinition.from_specs(["fault.x=10,20"], kind="single", seeds=5,
                                   model="python:shearer.studies._faults", preset="none")
    r = run_study(d, tmp_path, workers=1, progress=False)
    assert r.n_done == 10 and r.seeds_csv == tmp_path / "summary_seeds.csv"
    s = pd.read_csv(r.seeds_csv)
    assert list(s.columns) == ["fault.x", "dof", "unit", "statistic", *SPREAD_COLUMNS]
    assert len(s) == 2 * 2  # two points x two statistics (mean, rms), one DOF
    for x in (10.0, 20.0):
        row = s[(s["fault.x"] == x) & (s.statistic == "mean")].iloc[0]
        assert row.n == 5
        assert row["mean"] == pytest.approx(x + 2.0)
        assert row["std"] == pytest.approx(math.sqrt(2.5))
        assert row["sem"] == pytest.approx(math.sqrt(2.5 / 5))
        assert (row["min"], row["median"], row["max"]) == (x, x + 2.0, x + 4.0)
        assert row["p05"] == pytest.approx(x + 0.2) and row["p95"] == pytest.approx(x + 3.8)
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "summary_seeds.parquet"), s)


def test_spread_skips_failed_runs_and_nan(tmp_path):
    t = pd.DataFrame({
        "run_index": [0, 1, 2, 3], "run_id": list("abcd"), "seed": [0, 1, 2, 3],
        "status": ["done", "done", "failed", "done"], "error": ["", "", "boom", ""],
        "dof": ["x", "x", None, "x"], "unit": ["m", "m", None, "m"],
        "rms": [1.0, 3.0, np.nan, np.nan]})
    s = seed_spread(t)
    row = s.iloc[0]
    assert (row.n, row["mean"], row["std"]) == (2, 2.0, pytest.approx(math.sqrt(2.0)))
    one = seed_spread(t[t.run_index != 1])
    assert one.iloc[0].n == 1 and math.isnan(one.iloc[0]["std"])


def test_monte_carlo_of_the_traction_swing_model(tmp_path):
    """Three realisations of the stochastic resistances really differ; their spread is
    written beside the study table and holds one row per DOF and statistic."""
    d = StudyDefinition.from_specs([], seeds=3, base={
        "simulation.duration": 1.0, "simulation.dt": 2e-4, "simulation.steady_start": 0.5})
    r = run_study(d, tmp_path, workers=1, progress=False)
    assert d.kind == "monte-carlo" and r.n_done == 3
    s = pd.read_csv(r.seeds_csv)
    assert len(s) == 13 * len(r.table.columns[r.table.columns.get_loc("unit") + 1:])
    x4 = s[(s.dof == "x4") & (s.statistic == "rms")].iloc[0]
    rms = r.table[r.table.dof == "x4"].rms.to_numpy()
    assert x4.n == 3 and x4["mean"] == pytest.approx(rms.mean())
    assert x4["std"] > 0 and x4["min"] < x4["max"]  # the seeds give other loads
