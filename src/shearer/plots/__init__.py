"""Figures as functions of results (never inside the physics).

The toolkit's own figures are :class:`matplotlib.figure.Figure` objects drawn by the Agg
renderer straight to PNG, without pyplot: no backend is chosen, no GUI is touched, and
matplotlib is imported only by the commands that draw (a run with ``--no-plots`` never
imports it). Long records are drawn as their min-max envelope (:func:`envelope`,
:func:`envelopes` for the columns of a matrix at once), so a trace of 200,000 steps costs
what one of a few thousand points does and keeps every peak; :func:`pixel_buckets` sizes
the envelope to the pixel columns of the panel it is drawn in (two points a column: what
the screen can show). PNG files are written with zlib level :data:`PNG_COMPRESS_LEVEL`
(1: about twice as fast to encode as PIL's default 6, files about 15 % larger).

:func:`draw_figures` draws a list of figure jobs; inside :func:`forked_figures` (what
``shearer run`` uses) the first job is drawn by a forked copy of the process while this
one draws the others, so the figures of one run take about half the wall time on a
machine with a free core (matplotlib is imported once, before the fork; the CPU time is
about 0.1-0.2 s more, for the pages the child copies). Only where ``os.fork`` exists,
the process runs no other Python thread and a core is free (the 1-minute load average
at most the core count less one: on a busy machine a second process only adds to the
queue); elsewhere, and by default (a notebook, the Python API), the jobs run one after
another.
"""

from __future__ import annotations

import contextlib
import math
import os
import threading
from pathlib import Path

import numpy as np

#: default number of envelope buckets of a time trace (two points each)
TRACE_BUCKETS = 2000
#: zlib level of the PNG files (0-9; speed over size)
PNG_COMPRESS_LEVEL = 1


def figure(figsize):
    """A new Figure that belongs to no pyplot state (nothing to close, no backend), on an
    Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def pixel_buckets(ax, dpi: float | None = None) -> int:
    """Envelope buckets for a trace drawn across ``ax``: its width in pixels at ``dpi``
    (default: the figure's), at least 1."""
    fig = ax.figure
    width = ax.get_position().width * fig.get_figwidth() * (dpi or fig.dpi)
    return max(1, int(math.ceil(width)))


def envelope(t: np.ndarray, y: np.ndarray, buckets: int = TRACE_BUCKETS):
    """``(t, y)`` reduced for display to the min-max envelope: the record cut into
    ``buckets`` runs of whole samples, each drawn as its minimum and maximum in time
    order (the samples after the last whole run are kept as they are). A record of at
    most ``2 buckets`` samples is returned unchanged. Every extreme of the record is on
    the line, unlike every ``n`` th sample, which can miss an impact spike."""
    t = np.asarray(t)
    y = np.asarray(y)
    n = y.shape[0]
    if buckets < 1 or n <= 2 * buckets:
        return t, y
    size = n // buckets
    whole = size * buckets
    runs = y[:whole].reshape(buckets, size)
    lo = runs.argmin(axis=1)
    hi = runs.argmax(axis=1)
    base = np.arange(buckets) * size
    idx = np.empty((buckets, 2), dtype=np.intp)
    idx[:, 0] = np.minimum(lo, hi) + base
    idx[:, 1] = np.maximum(lo, hi) + base
    idx = np.concatenate([idx.ravel(), np.arange(whole, n)])
    return t[idx], y[idx]


def envelopes(t: np.ndarray, Y: np.ndarray, buckets: int = TRACE_BUCKETS):
    """:func:`envelope` of every column of ``Y`` (samples x columns) in one pass over the
    matrix: a list of ``(t, y)``, one per column, equal to ``envelope(t, Y[:, j],
    buckets)``."""
    t = np.asarray(t)
    Y = np.asarray(Y)
    n, k = Y.shape
    if buckets < 1 or n <= 2 * buckets:
        return [(t, Y[:, j]) for j in range(k)]
    size = n // buckets
    whole = size * buckets
    runs = Y[:whole].reshape(buckets, size, k)
    lo = runs.argmin(axis=1)  # (buckets, k)
    hi = runs.argmax(axis=1)
    base = (np.arange(buckets) * size)[:, None]
    idx = np.empty((buckets, 2, k), dtype=np.intp)
    idx[:, 0] = np.minimum(lo, hi) + base
    idx[:, 1] = np.maximum(lo, hi) + base
    idx = np.concatenate([idx.reshape(2 * buckets, k),
                          np.broadcast_to(np.arange(whole, n)[:, None], (n - whole, k))])
    cols = np.arange(k)
    return [(t[idx[:, j]], Y[idx[:, j], cols[j]]) for j in range(k)]


_FORKED = {"on": False, "when_idle": True}


@contextlib.contextmanager
def forked_figures(enabled: bool = True, when_idle: bool = True):
    """Within the block, :func:`draw_figures` draws its first job in a forked process
    (see the module docstring); ``when_idle=False``: whatever the machine's load."""
    before = dict(_FORKED)
    _FORKED.update(on=bool(enabled), when_idle=bool(when_idle))
    try:
        yield
    finally:
        _FORKED.update(before)


def _core_free() -> bool:
    cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):  # pragma: no cover - no load average here
        return False
    return cores >= 2 and load <= cores - 1


def _can_fork(jobs) -> bool:
    return (_FORKED["on"] and len(jobs) > 1 and hasattr(os, "fork")
            and threading.active_count() == 1
            and (not _FORKED["when_idle"] or _core_free()))


def draw_figures(jobs) -> dict[str, Path]:
    """Draw ``jobs``, ``(name, path, draw)`` with ``draw()`` writing the figure to
    ``path``; ``{name: path}`` in the order of the jobs. Inside :func:`forked_figures`
    the first job runs in a forked child process beside the others; an error there is
    raised here as RuntimeError naming the figure (after the other jobs ended)."""
    jobs = list(jobs)
    if not _can_fork(jobs):
        for _, _, draw in jobs:
            draw()
        return {name: Path(path) for name, path, _ in jobs}
    import matplotlib.backends.backend_agg  # noqa: F401  (imported once, for both)
    import matplotlib.figure  # noqa: F401

    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child (its coverage is not collected)
        os.close(read)
        status = 0
        try:
            jobs[0][2]()
        except BaseException as exc:  # noqa: BLE001 - reported to the parent
            os.write(write, f"{type(exc).__name__}: {exc}".encode()[:8000])
            status = 1
        finally:
            os._exit(status)  # no atexit handlers, no second flush of inherited buffers
    os.close(write)
    try:
        for _, _, draw in jobs[1:]:
            draw()
    finally:
        with os.fdopen(read, "rb") as pipe:
            message = pipe.read().decode(errors="replace")
        _, status = os.waitpid(pid, 0)
    if status != 0:
        raise RuntimeError(f"the figure {jobs[0][0]!r} ({jobs[0][1]}) failed in the drawing "
                           f"process: {message or f'exit status {status}'}")
    return {name: Path(path) for name, path, _ in jobs}


def save_figure(fig, path, dpi: int = 100) -> Path:
    """Write ``fig`` to ``path`` and release it (a pyplot figure is closed); the path.
    A PNG is written with zlib level :data:`PNG_COMPRESS_LEVEL`."""
    kw = {}
    if str(path).lower().endswith(".png"):
        kw["pil_kwargs"] = {"compress_level": PNG_COMPRESS_LEVEL}
    fig.savefig(path, dpi=dpi, **kw)
    manager = getattr(fig.canvas, "manager", None)
    if manager is not None:  # made by pyplot: let it forget the figure
        import matplotlib.pyplot as plt

        plt.close(fig)
    return Path(path)
