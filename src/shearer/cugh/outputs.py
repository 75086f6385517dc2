"""The chain's result as a composite solution (:class:`shearer.models.composite.
CompositeSolution`): sensor histories over the DOFs ``<sensor>_<direction>`` and the
derived outputs, each with its units.

* ``hole_force`` (hole, direction, time), N: the force on each loaded hole of the housing,
  housing frame, relative to t = 0 (:func:`shearer.cugh.chain.hole_forces`);
* ``hinge_resultant`` (direction, time), N: the complete machine's hinge force of the
  chain's side in the housing frame (deadweight included), before its split;
* ``natural_frequency`` (mode), Hz: the housing's modes (rigid-body modes at 0 Hz);
* ``acceleration_psd`` (sensor, direction, frequency), (m/s^2)^2/Hz: Welch PSD of the
  sensor accelerations over the steady window (004 Fig. 16);
* ``peak_acceleration`` (sensor, direction), m/s^2: the largest |a| in the steady window
  (004 Table 4);
* ``dominant_frequency`` (sensor, rank), Hz: the three highest PSD peaks of the vertical
  (z) acceleration, at least 50 Hz apart (004 Section 4.3.1);
* hot spots of the housing (``[hot_spots]``, :mod:`shearer.fe.hot_spots`), labelled
  ``peak1 ...`` and by the user's names: ``hot_spot_stress`` (hot_spot, time), Pa, the
  critical-plane normal stress (what ``shearer fatigue`` counts, part kind ``stress``);
  ``hot_spot_signed_von_mises`` (hot_spot, time), Pa; ``hot_spot_tensor`` (hot_spot,
  component, time), Pa, the six components xx yy zz xy yz xz; ``hot_spot_location``
  (hot_spot, direction), m; ``hot_spot_normal`` (hot_spot, direction), 1, the
  critical plane's normal; ``hot_spot_peak_time`` (hot_spot), s, the instant of its peak
  von Mises that fixes the normal. The histories are relative to the state at t = 0
  (the hole forces are).
"""

from __future__ import annotations

import json

import numpy as np

from ..models.base import Output, Simulation
from ..models.composite import CompositeSolution

#: peaks of the PSD reported per sensor, their least separation (Hz) and band (Hz)
N_DOMINANT = 3
PEAK_SEPARATION_HZ = 50.0
PEAK_BAND_HZ = (100.0, 4000.0)


class _Numerics:
    """The ``solver`` of the result's attributes."""

    name = "modal newmark (average acceleration), shearer.fe.transient"


def dominant_peaks(freq: np.ndarray, psd: np.ndarray, n: int = N_DOMINANT,
                   separation: float = PEAK_SEPARATION_HZ,
                   band: tuple[float, float] = PEAK_BAND_HZ) -> np.ndarray:
    """The ``n`` highest local maxima of ``psd`` in ``band``, at least ``separation`` Hz
    apart, in descending order of height (NaN where fewer exist).

    >>> f = np.arange(0.0, 2000.0, 10.0)
    >>> p = np.exp(-((f - 950) / 20) ** 2) + 0.5 * np.exp(-((f - 1400) / 20) ** 2)
    >>> dominant_peaks(f, p, 2).tolist()
    [950.0, 1400.0]
    """
    from scipy.signal import find_peaks

    df = float(freq[1] - freq[0]) if freq.size > 1 else 1.0
    inband = (freq >= band[0]) & (freq <= band[1])
    idx, _ = find_peaks(np.where(inband, psd, 0.0), distance=max(1, int(separation / df)))
    idx = idx[np.argsort(psd[idx])[::-1]][:n]
    out = np.full(n, np.nan)
    out[:idx.size] = freq[idx]
    return out


def hot_spot_outputs(hs, dirs) -> list[Output]:
    """The hot-spot outputs (module docstring) of a
    :class:`~shearer.fe.hot_spots.HotSpotHistory`."""
    from ..fe.hot_spots import COMPONENTS

    if hs is None:
        return []
    names = list(hs.spots.names)
    spot = {"hot_spot": names}
    return [
        Output("hot_spot_stress", ("hot_spot", "time"), hs.normal_stress, "Pa",
               "normal stress on the critical plane of the hot spot (normal: the direction "
               "of its largest principal stress at its peak instant), for fatigue", spot),
        Output("hot_spot_signed_von_mises", ("hot_spot", "time"), hs.signed_von_mises, "Pa",
               "von Mises stress at the hot spot, signed as its dominant principal stress",
               spot),
        Output("hot_spot_tensor", ("hot_spot", "component", "time"),
               np.transpose(hs.stress, (0, 2, 1)), "Pa",
               "stress tensor at the hot spot (housing frame)",
               {**spot, "component": list(COMPONENTS)}),
        Output("hot_spot_location", ("hot_spot", "direction"), hs.spots.location, "m",
               "location of the hot spot (a point of the 4-point rule of its tetrahedron), "
               "housing frame", {**spot, "direction": dirs}),
        Output("hot_spot_normal", ("hot_spot", "direction"), hs.normal, "1",
               "normal of the hot spot's critical plane (unit vector, housing frame)",
               {**spot, "direction": dirs}),
        Output("hot_spot_peak_time", ("hot_spot",), hs.peak_time, "s",
               "instant of the hot spot's largest von Mises stress", spot),
    ]


def solution(model, settings) -> CompositeSolution:
    """Run the chain (:func:`shearer.cugh.chain.run_chain`) and arrange its result."""
    from ..analysis.signal import psd_welch
    from ..solvers import TimeGrid
    from .chain import run_chain

    res = run_chain(settings)
    data = res.transient.data
    sensors = [str(s) for s in data.sensor.values]
    dirs = [str(d) for d in data.direction.values]
    t = data.time.values
    nt = t.size
    q = data.displacement.values.reshape(nt, -1)
    a = data.acceleration.values.reshape(nt, -1)
    dt = float(t[1] - t[0])
    v = np.gradient(q, dt, axis=0)
    sel = t >= settings.simulation.steady_start
    spectra = [[psd_welch(data.acceleration.sel(sensor=s, direction=d).values[sel], dt)
                for d in dirs] for s in sensors]
    freq = spectra[0][0].freq
    psd = np.array([[sp.psd for sp in row] for row in spectra])
    peak = np.abs(data.acceleration.values[sel]).max(axis=0)
    iz = dirs.index("z")
    dom = np.array([dominant_peaks(freq, psd[i, iz]) for i in range(len(sensors))])
    hf = res.loads
    holes = list(hf.forces)
    outputs = [
        Output("hole_force", ("hole", "direction", "time"),
               np.stack([hf.forces[h].T for h in holes]), "N",
               "force on the hole of the housing (housing frame), relative to t = 0",
               {"hole": holes, "direction": dirs}),
        Output("hinge_resultant", ("direction", "time"), hf.hinge_resultant.T, "N",
               "hinge force of the complete machine on this cutting unit, housing frame, "
               "deadweight included (004 Fig. 8), before its split onto the two holes",
               {"direction": dirs}),
        Output("natural_frequency", ("mode",), res.housing.all_frequencies, "Hz",
               "natural frequency of the housing (rigid-body modes at 0 Hz)",
               {"mode": list(range(1, res.housing.all_frequencies.size + 1))}),
        Output("acceleration_psd", ("sensor", "direction", "frequency"), psd,
               "(m/s^2)^2/Hz", "Welch PSD of the sensor acceleration over the steady "
               "window (004 Fig. 16)", {"sensor": sensors, "direction": dirs,
                                        "frequency": freq.tolist()}),
        Output("peak_acceleration", ("sensor", "direction"), peak, "m/s^2",
               "largest |acceleration| at the sensor over the steady window (004 Table 4)",
               {"sensor": sensors, "direction": dirs}),
        Output("dominant_frequency", ("sensor", "rank"), dom, "Hz",
               "highest PSD peaks of the vertical (z) acceleration, 100-4000 Hz, at least "
               "50 Hz apart (004 Section 4.3.1)",
               {"sensor": sensors, "rank": list(range(1, N_DOMINANT + 1))}),
    ]
    outputs += hot_spot_outputs(res.transient.hot_spots, dirs)
    h = settings.housing
    red = res.housing.run.red
    attrs = {"housing_dofs": int(red.n_dofs), "factoriser": res.housing.modes.factoriser,
             "support": h.support, "timings_json": json.dumps(
                 {**res.timings, "housing_prepared_s": res.housing.seconds}),
             "fe_summary_json": json.dumps(res.transient.summary()),
             "hinge_split": "docs/cugh.md (shearer.cugh.split)"}
    numerics = Simulation(None, _Numerics(), TimeGrid(dt=dt, duration=float(t[-1] - t[0])))
    return CompositeSolution(t, q, v, a, numerics, outputs, attrs, extra=res)
