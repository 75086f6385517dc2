"""The crescent chip against 000 Table 1 and the lines-against-broadband spectrum of
R_x1 (issue 13; :mod:`shearer.loads.spectrum`)."""

import math

import numpy as np
import pytest

from shearer.config.loader import load_config
from shearer.loads.chips import BROADBAND_LOADS, average_chip_config, broadband_config
from shearer.loads.config import LoadsConfig
from shearer.loads.correction import SHIPPED_TABLE, read_correction_table
from shearer.loads.model import calibrate_traditional, traditional_match
from shearer.loads.spectrum import bin_table, old_loads, rx1_comparison


def _max_errors(m):
    return {d: float(m[m.direction == d].rel_error.abs().max()) for d in "xyz"}


def test_crescent_chip_fits_table1_as_well_as_the_average_chip():
    """calibrated, 000 Table 1: the picks of the preset (= broadband-loads.toml), fitted
    with the crescent chip, meet the 15 traditional values of 000 Table 1 per direction at
    least as well (largest |error|, to 0.1 percentage point) as the best average-chip fit
    of the same parameters, refitted here from the values of average-chip-loads.toml (the
    preset's before issue 13, which hold that fit)."""
    tab = read_correction_table(SHIPPED_TABLE)
    cfg = broadband_config().settings
    assert cfg.condition.chip_mode == "local"
    local = _max_errors(traditional_match(cfg, tab))
    assert cfg == load_config(LoadsConfig, preset="mg500-1130wd").settings
    avg = average_chip_config().settings
    assert avg.condition.chip_mode == "average"
    values, res = calibrate_traditional(avg, tab)
    assert res.success
    average = _max_errors(traditional_match(avg, tab, **values))
    assert average == pytest.approx(_max_errors(traditional_match(avg, tab)), abs=2e-3)
    for d in "xyz":
        assert local[d] <= average[d] + 1e-3, (d, local, average)
    assert local["x"] < 0.05  # the traction column within 5 %, as before


def test_bin_table_separates_a_line_from_white_noise():
    """White noise of variance s^2 (fs = 1 kHz) plus a sine of amplitude a at 123 Hz: the
    bin 100-200 Hz holds line power a^2/2 and broadband power s^2 (100 Hz)/(fs/2)
    (one-sided PSD of white noise: 2 s^2 / fs), within 10 %; a bin without the line has
    line power near 0 and the broadband level of the noise."""
    rng = np.random.default_rng(0)
    fs, s, a = 1000.0, 2e3, 5e3  # N
    t = np.arange(2 ** 18) / fs
    x = s * rng.standard_normal(t.size) + a * np.sin(2 * math.pi * 123.0 * t)
    tab = bin_table(x, fs).set_index("f_low_Hz")
    line = tab.loc[100.0]
    assert line.line_power_kN2 == pytest.approx((a / 1e3) ** 2 / 2, rel=0.1)
    assert line.broadband_power_kN2 == pytest.approx((s / 1e3) ** 2 * 100 / (fs / 2),
                                                     rel=0.1)
    assert line.peak_Hz == pytest.approx(123.0, abs=0.1)
    flat = tab.loc[20.0]
    assert flat.broadband_power_kN2 == pytest.approx((s / 1e3) ** 2 * 30 / (fs / 2), rel=0.1)
    assert flat.line_power_kN2 < 0.1 * flat.broadband_power_kN2
    assert tab.f_high_Hz.max() <= fs / 2


def test_new_loads_turn_the_drum_lines_into_broadband():
    """The broadband loads' R_x1 against the old loads (10 s): in the bins 2-50 Hz, where
    the machine modes of 000 Table 6 and 001 Table 7 lie, the lines stand less far above
    the broadband level (line/broadband power, dB) than with the average chip."""
    cfg = broadband_config().settings
    old = old_loads(cfg)
    assert old.condition.chip_mode == "average" and old.stochastic.chips is None
    assert cfg.stochastic.chips is not None  # the original is untouched
    t = np.arange(100_001) * 1e-4
    tab = rx1_comparison(cfg, t)
    band = tab[(tab.f_low_Hz >= 2.0) & (tab.f_high_Hz <= 50.0)]
    assert len(band) == 4
    assert np.all(band.after_line_over_broadband_dB < band.before_line_over_broadband_dB)


def test_shearer_loads_writes_the_spectrum_and_the_report_shows_it(tmp_path):
    """``shearer loads --out DIR`` (4 s) writes rx1_spectrum.csv (one row per bin up to the
    Nyquist frequency, both models) and rx1_psd.csv; ``shearer report DIR`` reads the
    folder as a drum-load folder and shows the table and the PSD figure."""
    import pandas as pd
    from typer.testing import CliRunner

    from shearer.cli import app

    out = tmp_path / "loads"
    r = CliRunner().invoke(app, ["loads", "--out", str(out), "--duration", "4", "--dt",
                                 "0.0005", "--config", str(BROADBAND_LOADS)],
                           env={"COLUMNS": "200"})
    assert r.exit_code == 0, r.output
    assert "lines against the broadband level" in r.output
    spec = pd.read_csv(out / "rx1_spectrum.csv")
    assert spec.f_high_Hz.max() <= 1000.0  # Nyquist of 2 kHz
    assert {"before_line_over_broadband_dB", "after_line_over_broadband_dB"} <= set(spec)
    psd = pd.read_csv(out / "rx1_psd.csv")
    assert psd.freq_Hz.max() <= 500.0 and (psd.before_kN2_per_Hz > 0).all()
    r = CliRunner().invoke(app, ["report", str(out)])
    assert r.exit_code == 0, r.output
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "Spectrum of R_x1" in html and "PSD of R_x1" in html


def test_vertical_column_fits_no_straight_line_within_5_percent():
    """The second half of the proof in docs/loads.md ('no smooth model meets the axial and
    vertical columns'), on the shipped numbers of 000 Table 1: the best straight line in
    the minimax sense (a linear programme: minimise e with |a + b v - y| <= e y) misses
    the vertical column by more than 5 %, while one exists for the traction column."""
    from scipy.optimize import linprog

    tab = read_correction_table(SHIPPED_TABLE)

    def minimax(d):
        t = tab[tab.direction == d].sort_values("speed_m_per_min")
        v, y = t.speed_m_per_min.to_numpy(), t.traditional_kN.to_numpy()
        one = np.ones(v.size)
        A = np.vstack([np.c_[one, v, -y], np.c_[-one, -v, -y]])
        r = linprog([0, 0, 1], A_ub=A, b_ub=np.r_[y, -y], bounds=[(None, None)] * 3)
        assert r.success
        return r.x[2]

    assert minimax("y") > 0.05
    assert minimax("x") < 0.05
