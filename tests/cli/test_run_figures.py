"""The run figures' helpers (issue 12, "Fast end to end"): the min-max envelope of every
column at once, the envelope sized to pixels, and figure jobs drawn on two processes."""

from __future__ import annotations

import os

import numpy as np
import pytest

from shearer import plots


@pytest.mark.parametrize("n, buckets", [(200_001, 330), (1000, 330), (660, 330),
                                        (5000, 7), (12_345, 1)])
def test_envelopes_equal_the_envelope_of_each_column(n, buckets):
    rng = np.random.default_rng(n)
    t = np.arange(n) * 1e-4
    Y = rng.normal(size=(n, 5))
    Y[n // 3, 2] = 50.0  # a spike: on the line
    for j, (tj, yj) in enumerate(plots.envelopes(t, Y, buckets)):
        te, ye = plots.envelope(t, Y[:, j], buckets)
        assert np.array_equal(tj, te) and np.array_equal(yj, ye)
        assert yj.max() == Y[:, j].max() and yj.min() == Y[:, j].min()
        assert np.all(np.diff(tj) > 0)  # time order
        assert len(tj) == (n if n <= 2 * buckets else 2 * buckets + n % buckets)


def test_pixel_buckets_is_the_panel_width_in_pixels():
    fig = plots.figure((10.0, 4.0))  # 100 dpi: 1000 px wide
    fig.subplots_adjust(left=0.1, right=0.6)
    ax = fig.subplots()
    assert plots.pixel_buckets(ax) == 500
    assert plots.pixel_buckets(ax, dpi=200) == 1000


def _job(path, fail=False):
    def draw():
        if fail:
            raise ValueError("no such variable")
        path.write_text(str(os.getpid()))
    return draw


def test_figure_jobs_in_order_by_default(tmp_path):
    jobs = [(f"f{i}", tmp_path / f"f{i}.txt", _job(tmp_path / f"f{i}.txt")) for i in range(3)]
    assert plots.draw_figures(jobs) == {name: path for name, path, _ in jobs}
    assert {p.read_text() for _, p, _ in jobs} == {str(os.getpid())}  # all drawn here


def _one_thread(monkeypatch):
    """The fork is refused while other threads run (a test run may have started some:
    dask, numba); these tests are about the fork itself, so they see one thread."""
    monkeypatch.setattr(plots.threading, "active_count", lambda: 1)


def test_no_fork_while_another_thread_runs(tmp_path):
    import threading

    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    try:
        jobs = [(f"f{i}", tmp_path / f"f{i}.txt", _job(tmp_path / f"f{i}.txt"))
                for i in range(2)]
        with plots.forked_figures(when_idle=False):
            plots.draw_figures(jobs)
        assert {p.read_text() for _, p, _ in jobs} == {str(os.getpid())}  # all drawn here
    finally:
        stop.set()
        other.join()


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no os.fork on this platform")
def test_forked_figures_draw_the_first_job_in_a_child(tmp_path, monkeypatch):
    _one_thread(monkeypatch)
    jobs = [(f"f{i}", tmp_path / f"f{i}.txt", _job(tmp_path / f"f{i}.txt")) for i in range(3)]
    with plots.forked_figures(when_idle=False):
        paths = plots.draw_figures(jobs)
    assert list(paths) == ["f0", "f1", "f2"]
    pids = [p.read_text() for _, p, _ in jobs]
    assert pids[0] != str(os.getpid()) and pids[1:] == [str(os.getpid())] * 2
    assert not plots._FORKED["on"]  # the block ended: serial again


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no os.fork on this platform")
def test_a_failure_in_the_child_is_raised_naming_the_figure(tmp_path, monkeypatch):
    _one_thread(monkeypatch)
    jobs = [("spectra", tmp_path / "a.txt", _job(tmp_path / "a.txt", fail=True)),
            ("other", tmp_path / "b.txt", _job(tmp_path / "b.txt"))]
    with plots.forked_figures(when_idle=False), pytest.raises(
            RuntimeError, match="'spectra'.*ValueError: no such variable"):
        plots.draw_figures(jobs)
    assert (tmp_path / "b.txt").read_text() == str(os.getpid())  # the others still drawn
