"""Chip formation per pick and hard inclusions (issue 13, :mod:`shearer.loads.chips`):
each law against its closed form and limits, the random processes by their
distributions (fixed seeds; every goodness-of-fit test at significance 0.001), and the
drum loads they give (mean, chip frequency, zero density = old loads)."""

import math

import numpy as np
import pytest
from scipy import stats
from scipy.signal import welch

from shearer.errors import ConfigError
from shearer.loads.chips import (
    Events,
    broadband_config,
    chip_frequency,
    inclusion_fraction,
    mean_factor,
    peak_to_mean,
)
from shearer.loads.drum import chip_lengths, event_factors, event_key, inclusion_starts
from shearer.loads.run import drum_history, load_histories

ALPHA = 1e-3  # significance of every distribution test
SMOOTH = {"stochastic.cv_cutting": 0.0, "stochastic.cv_advancing": 0.0,
          "stochastic.cv_lateral": 0.0}  # 004 random parts off, chips/inclusions kept
NO_INCL = {"stochastic.inclusions.enabled": False}
NO_CHIPS = {"stochastic.chips.enabled": False}


def _cfg(**over):
    """The broadband loads (crescent chip, chips and inclusions on) with overrides."""
    return broadband_config(over).settings


def _over(*dicts):
    out = {}
    for d in dicts:
        out.update(d)
    return out


# ------------------------------------------------------------------ the laws themselves

@pytest.mark.parametrize(("r", "m", "drop"), [(0.0, 1.0, 0.0), (0.2, 1.0, 0.0),
                                             (0.0, 2.0, 0.0), (0.3, 0.5, 0.0),
                                             (0.0, 1.0, 0.005), (0.2, 2.0, 0.005),
                                             (0.0, 1.0, 0.5)])
def test_chip_factor_has_mean_one_over_every_chip_and_its_peak(r, m, drop):
    """Mean 1 over each chip (midpoint rule on 4000 points per chip, error < 1e-4 for
    m >= 0.5); with no drop length g = r + (1 - r)(m + 1) xi^m, peak r + (1 - r)(m + 1);
    with drop d = min(drop, l/2) the peak r + a, a = l (1 - r)/((l - d)/(m + 1) + d/2),
    is reached at l - d and g falls back to r at l (continuous at the chip's end)."""
    ev = Events(chips=True, chip_length=0.03, chip_spread=0.4, chip_residual=r,
                chip_exponent=m, chip_drop=drop).vector()
    key = event_key(5, 2)
    lengths = chip_lengths(key, 7, 20, ev)
    edges = np.concatenate([[0.0], np.cumsum(lengths)])
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        s = a + (np.arange(4000) + 0.5) / 4000 * (b - a)
        g, q = event_factors(key, np.full(s.size, 7), s, ev)
        assert np.all(q == 1.0)
        assert g.mean() == pytest.approx(1.0, abs=1e-4)
        d = min(drop, 0.5 * (b - a))
        peak = r + (b - a) * (1 - r) / ((b - a - d) / (m + 1) + d / 2)
        assert g.max() == pytest.approx(peak, rel=2e-3)
        if drop == 0.0:
            assert peak == pytest.approx(peak_to_mean(r, m))
            assert g.min() == pytest.approx(r + (1 - r) * (m + 1) / 8000 ** m, rel=1e-6)
        else:
            assert g[-1] == pytest.approx(r, abs=2e-3 * peak)  # back to r at the end
            assert np.max(np.abs(np.diff(g))) < 0.01 * peak  # no step


@pytest.mark.parametrize(("r", "m"), [(0.0, 1.0), (0.2, 2.0)])
def test_chip_factor_standard_deviation(r, m):
    """Along the path (uniform in s, so in time) the position xi in the chip is uniform
    whatever the chip lengths, so for d = 0 the factor's standard deviation is
    (1 - r) sqrt((m + 1)^2 / (2m + 1) - 1) (1/sqrt(3) for the linear saw-tooth):
    1e6 points over 30 m of one pass (about 1000 random chips), to 1 %."""
    ev = Events(chips=True, chip_length=0.03, chip_spread=0.3, chip_residual=r,
                chip_exponent=m).vector()
    s = (np.arange(1_000_000) + 0.5) * 3e-5
    g, _ = event_factors(event_key(2, 9), np.zeros(s.size, dtype=np.int64), s, ev)
    std = (1 - r) * math.sqrt((m + 1) ** 2 / (2 * m + 1) - 1)
    assert g.std() == pytest.approx(std, rel=0.01)
    assert g.mean() == pytest.approx(1.0, abs=0.005)


def test_chip_lengths_are_uniform_about_the_mean():
    """KS test of 5000 chip lengths (10 passes of one pick) against uniform on
    l_c (1 -+ spread); spread 0 gives l_c exactly."""
    ev = Events(chips=True, chip_length=0.03, chip_spread=0.3).vector()
    key = event_key(0, 11)
    x = np.concatenate([chip_lengths(key, p, 500, ev) for p in range(10)])
    lo, width = 0.03 * 0.7, 0.03 * 0.6
    assert stats.kstest(x, stats.uniform(lo, width).cdf).pvalue > ALPHA
    assert x.mean() == pytest.approx(0.03, rel=5 * 0.3 / math.sqrt(3) / math.sqrt(x.size))
    ev0 = Events(chips=True, chip_length=0.03, chip_spread=0.0).vector()
    assert np.all(chip_lengths(key, 3, 50, ev0) == 0.03)


def test_inclusion_counts_are_poisson_and_gaps_exponential():
    """Inclusions per pass (2000 passes of 3.5 m at 0.8 /m, mean 2.8): chi-square of the
    counts against Poisson(density L) (classes 0..7 and >= 8); KS of the gaps (one pass
    of 5 km) against the exponential law of mean 1 / density."""
    lam, L = 0.8, 3.5
    ev = Events(inclusions=True, inclusion_density=lam).vector()
    key = event_key(3, 0)
    starts = [inclusion_starts(key, p, L, ev) for p in range(2000)]
    counts = np.array([s.size for s in starts])
    k = np.arange(8)
    observed = np.array([np.sum(counts == j) for j in k] + [np.sum(counts >= 8)])
    pmf = stats.poisson(lam * L).pmf(k)
    expected = counts.size * np.append(pmf, 1 - pmf.sum())
    assert stats.chisquare(observed, expected, ddof=0).pvalue > ALPHA
    # gaps from one long pass (those inside a short pass favour the short gaps)
    gaps = np.diff(np.concatenate([[0.0], inclusion_starts(key, 0, 5000.0, ev)]))
    assert gaps.size > 3000
    assert stats.kstest(gaps, stats.expon(scale=1 / lam).cdf).pvalue > ALPHA


@pytest.mark.parametrize("edge", [0.0, 0.01])
def test_inclusion_probability_at_a_point(edge):
    """At a point s >= width the pick is fully inside an inclusion (factor k) with
    probability 1 - exp(-density (width - edge)) (a start in [s - width, s - edge]),
    independently from pass to pass: binomial test over 4000 passes. With edge = 0 the
    factor is 1 or k only; with an edge, values between k and 1 occur on the ramps."""
    lam, w, k = 2.0, 0.1, 3.0
    ev = Events(inclusions=True, inclusion_density=lam, inclusion_width=w,
                inclusion_factor=k, inclusion_edge=edge).vector()
    key = event_key(1, 4)
    passes = np.arange(4000)
    _, q = event_factors(key, passes, np.full(passes.size, 1.7), ev)
    inside = int(np.sum(q == k))
    assert np.all((q >= 1.0) & (q <= k))
    if edge == 0.0:
        assert set(np.unique(q)) <= {1.0, k}
    else:
        assert np.any((q > 1.0) & (q < k))
    p = inclusion_fraction(lam, w - edge)
    assert stats.binomtest(inside, passes.size, p).pvalue > ALPHA
    assert mean_factor(lam, w, k) == pytest.approx(1 + (k - 1) * inclusion_fraction(lam, w))
    assert mean_factor(0.0, w, k) == 1.0


def test_chip_frequency_closed_form():
    """f_c = pi D n / (60 l_c)."""
    w = 32 * 2 * math.pi / 60
    assert chip_frequency(2.24, w, 0.03) == pytest.approx(math.pi * 2.24 * 32 / 60 / 0.03)
    assert chip_frequency(2.24, 2 * w, 0.06) == pytest.approx(chip_frequency(2.24, w, 0.03))


# ------------------------------------------------------------------ the drum loads

T = np.arange(50_001) * 1e-4  # 5 s at 10 kHz


def test_zero_density_and_disabled_events_give_the_old_loads_exactly():
    """Inclusions of density 0, or both processes disabled, or the sections absent: the
    loads are those of the kernel without them, bit for bit (random parts on)."""
    t = T[:8000]
    old = load_histories(_cfg(**_over(NO_CHIPS, NO_INCL)), t)
    zero = load_histories(_cfg(**_over(NO_CHIPS, {"stochastic.inclusions.density": "0 /m"})),
                          t)
    assert np.array_equal(old, zero)
    chips_only = load_histories(_cfg(**NO_INCL), t)
    zero_chips = load_histories(_cfg(**{"stochastic.inclusions.density": "0 /m"}), t)
    assert np.array_equal(chips_only, zero_chips)
    assert not np.array_equal(old, chips_only)


def test_chip_formation_keeps_the_smooth_mean():
    """5 s, both drums: the mean of every component with chip formation equals the smooth
    (crescent-chip) mean to 0.5 % -- the chips' own mean is 1 exactly, the rest is the
    incomplete chip at each exit and the sampling of the saw-teeth."""
    smooth = load_histories(_cfg(**_over(SMOOTH, NO_CHIPS, NO_INCL)), T)[:, 0].mean(axis=1)
    chips = load_histories(_cfg(**_over(SMOOTH, NO_INCL)), T)[:, 0].mean(axis=1)
    np.testing.assert_allclose(chips, smooth, rtol=5e-3)
    assert not np.allclose(chips, smooth, rtol=1e-9)  # it did something


def test_inclusions_raise_the_mean_by_their_closed_form():
    """With inclusions only, the mean pick force grows by 1 + (k - 1)(1 - exp(-density w))
    far from the entry; over the drum the first width of each pass sees fewer (a
    fraction w / arc = 3 % of the path here), so the ratio lies between 1 and the closed
    form, within 25 % of the increase (5 s, 31 picks, 2 /m, 50 mm, k = 3)."""
    over = {"stochastic.inclusions.density": "2 /m", "stochastic.inclusions.width": "50 mm",
            "stochastic.inclusions.strength_factor": 3.0}
    smooth = drum_history(_cfg(**_over(SMOOTH, NO_CHIPS, NO_INCL)), 0, T).mean(axis=0)
    incl = drum_history(_cfg(**_over(SMOOTH, NO_CHIPS, over)), 0, T).mean(axis=0)
    rise = mean_factor(2.0, 0.05, 3.0) - 1.0
    ratio = incl / smooth - 1.0
    assert np.all(ratio > 0.75 * rise) and np.all(ratio < 1.25 * rise)


@pytest.mark.parametrize(("length_mm", "rpm"), [(30.0, 32.0), (20.0, 26.0)])
def test_chip_frequency_is_the_spectral_peak(length_mm, rpm):
    """PSD of the chip part of R_x1 (with chips minus without, narrow spread 0.1, no
    other random part): its peak above 20 Hz is at pi D n / (60 l_c) within 2 %."""
    over = {"stochastic.chips.mean_length": f"{length_mm} mm",
            "stochastic.chips.length_spread": 0.1, "condition.drum_speed": f"{rpm} rpm"}
    cfg = _cfg(**_over(SMOOTH, NO_INCL, over))
    ref = _cfg(**_over(SMOOTH, NO_INCL, NO_CHIPS, over))
    x = drum_history(cfg, 0, T)[:, 0] - drum_history(ref, 0, T)[:, 0]
    f, p = welch(x, fs=1e4, nperseg=2 ** 13)
    sel = f > 20
    peak = f[sel][np.argmax(p[sel])]
    fc = chip_frequency(cfg.drum.diameter, cfg.condition.drum_speed, length_mm / 1e3)
    assert peak == pytest.approx(fc, rel=0.02)


def test_events_are_reproducible_and_do_not_depend_on_the_instants():
    """Same seed, same loads; on every other instant, the same values there (counter-based
    draws, cursors that restart a pass); another seed, other loads."""
    cfg = _cfg()
    t = T[:6000]
    a = drum_history(cfg, 0, t)
    assert np.array_equal(a, drum_history(cfg, 0, t))
    assert np.array_equal(a[::3], drum_history(cfg, 0, t[::3]))
    smooth = _cfg(**SMOOTH)  # (the 004 sequences are sampled up to the last instant)
    b = drum_history(smooth, 0, t)
    rev = drum_history(smooth, 0, t[::-1])[::-1]  # backwards: every step restarts a pass
    assert np.array_equal(rev, b)
    assert not np.array_equal(a, drum_history(_cfg(**{"stochastic.seed": 1}), 0, t))


def test_residual_one_is_the_smooth_load():
    """r = 1: g = 1 everywhere, the smooth loads to rounding."""
    cfg = _cfg(**_over(NO_INCL, {"stochastic.chips.residual": 0.999999999}))
    ref = _cfg(**_over(NO_INCL, NO_CHIPS))
    a, b = drum_history(cfg, 0, T[:5000]), drum_history(ref, 0, T[:5000])
    np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-8 * np.abs(b).max())


def test_the_preset_carries_the_broadband_loads():
    """Since issue 13 mg500-1130wd is the broadband loads: crescent chip, chip formation
    and inclusions on, the same settings as broadband-loads.toml (which extends it and
    changes nothing), and loads that differ from those with both processes off."""
    from shearer.config.loader import load_config
    from shearer.loads.chips import events_from_config
    from shearer.loads.config import LoadsConfig

    cfg = load_config(LoadsConfig, preset="mg500-1130wd").settings
    assert cfg.condition.chip_mode == "local"
    assert cfg.stochastic.chips.enabled and cfg.stochastic.inclusions.enabled
    assert cfg == _cfg()
    ev = events_from_config(cfg.stochastic, 0)
    assert ev is not None and ev.chips and ev.inclusions and ev.active
    off = _cfg(**_over(NO_CHIPS, NO_INCL))
    assert not np.array_equal(load_histories(cfg, T[:3000]), load_histories(off, T[:3000]))


def test_the_options_off_keep_the_old_loads():
    """The loads of before issue 13, with the options set off explicitly
    (average-chip-loads.toml: the average chip, the chip and inclusion sections switched
    off, the average-chip pick fit): bit for bit the loads without the sections."""
    from shearer.loads.chips import average_chip_config, events_from_config

    cfg = average_chip_config().settings
    assert cfg.condition.chip_mode == "average"
    assert not cfg.stochastic.chips.enabled and not cfg.stochastic.inclusions.enabled
    assert events_from_config(cfg.stochastic, 0) is None
    bare = cfg.model_copy(update={"stochastic": cfg.stochastic.model_copy(
        update={"chips": None, "inclusions": None})})
    assert np.array_equal(load_histories(cfg, T[:3000]), load_histories(bare, T[:3000]))
    assert cfg.picks != _cfg().picks  # its own (average-chip) fit to 000 Table 1


def test_deterministic_switch_turns_the_events_off():
    """stochastic.enabled = false (``shearer loads --deterministic``): no chips, no
    inclusions, no 004 random parts."""
    from shearer.loads.chips import events_from_config

    cfg = _cfg(**{"stochastic.enabled": False})
    assert events_from_config(cfg.stochastic, 0) is None
    assert events_from_config(_cfg().stochastic, 1).drum == 1


@pytest.mark.parametrize(("key", "value"), [
    ("stochastic.inclusions.density", "-1 /m"),
    ("stochastic.inclusions.width", "0 m"),
    ("stochastic.chips.mean_length", "0 mm"),
    ("stochastic.chips.length_spread", 1.0),
    ("stochastic.chips.residual", -0.1),
    ("stochastic.chips.colour", 1.0),
])
def test_bad_event_settings_are_config_errors(key, value):
    with pytest.raises(ConfigError) as e:
        _cfg(**{key: value})
    assert key.split(".")[-1] in str(e.value)


def test_event_keys_take_every_uint64_seed():
    """A seed of 2**64 - 1 (the largest the configuration accepts) gives keys after an
    int64 seed has compiled the key function (it raised OverflowError), and the keys of a
    small seed are the key function's own on the same numbers."""
    import numpy as np

    from shearer.loads.chips import Events
    from shearer.loads.drum import event_key

    small = Events(seed=5, drum=1).keys(4)
    assert [int(k) for k in small] == [int(event_key(5, 4 + j)) for j in range(4)]
    big = Events(seed=2**64 - 1, drum=0).keys(4)
    assert big.dtype == np.uint64 and len(set(big.tolist())) == 4
    assert int(big[0]) == int(event_key(np.uint64(2**64 - 1), np.uint64(0)))
