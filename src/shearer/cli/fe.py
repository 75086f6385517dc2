"""``shearer fe``: the FE cutting-unit gearbox housing of 004 Section 4 (docs/fe.md).

``shearer fe modes`` (the built-in housing, or any tetrahedral mesh with ``--mesh``),
``shearer fe transient`` (modal transient under bearing/hinge force histories) and
``shearer fe resonance`` (natural frequencies against the gear-mesh excitations of 004
Table 5). Heavy libraries are imported inside the commands.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Annotated

import typer

from ..errors import ConfigError
from .app import app, handles_errors, out_console, say

fe_app = typer.Typer(help="FE gearbox housing (004 Section 4): modes, transient, resonance.",
                     no_args_is_help=True)
app.add_typer(fe_app, name="fe")

_Out = Annotated[Path | None, typer.Option("--out", help="output folder")]
_Size = Annotated[float | None, typer.Option("--size", help="element size of the built-in "
                                             "housing, m (default: housing.toml)")]
_Order = Annotated[int | None, typer.Option("--order", help="element order: 1 or 2 (P2 "
                                            "default)")]
_Housing = Annotated[Path | None, typer.Option("--housing", help="housing file (TOML, "
                                               "default: the built-in housing.toml)")]
_Fact = Annotated[str, typer.Option("--factoriser", help="auto, cholmod, pardiso, superlu")]


def _quantity(value: str | None, unit: str, key: str) -> float | None:
    if value is None:
        return None
    from ..config.units import parse_quantity

    try:
        return float(parse_quantity(value, unit))
    except Exception as exc:
        raise ConfigError(f"not a quantity in {unit} ({exc})", file="command line",
                          key=key) from None


def _out(out: Path | None, default: str) -> Path:
    path = out or Path("results") / default
    path.mkdir(parents=True, exist_ok=True)
    return path


def _write_json(path: Path, data: dict) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=float))
    tmp.replace(path)


def _print_modes(modes, limit: int = 40) -> None:
    for row in modes.table().head(limit).itertuples():
        kind = "  (rigid-body mode)" if row.kind == "rigid" else ""
        say(f"{row.mode:4d}  {row.frequency_hz:12.3f} Hz{kind}")


@fe_app.command("modes")
@handles_errors
def modes_cmd(
    out: _Out = None,
    mesh: Annotated[Path | None, typer.Option("--mesh", help="a tetrahedral mesh "
                                              "(.msh, .inp, .bdf, .vtu, ...)")] = None,
    fix: Annotated[list[str] | None, typer.Option("--fix", help="GROUP:DIRS, e.g. "
                   "left:xyz or x=0:xyz (repeatable; a group of the mesh or a selector)")] = None,
    couple: Annotated[list[str] | None, typer.Option("--couple", help="GROUP or "
                      "GROUP:distributing: a rigid (default) or distributing coupling "
                      "(condensed node) on this group (repeatable; with --mesh)")] = None,
    modulus: Annotated[str | None, typer.Option("--modulus", help="Young's modulus (Pa, or "
                                                "with a unit: '200 GPa')")] = None,
    poisson: Annotated[float | None, typer.Option("--poisson", help="Poisson's ratio")] = None,
    density: Annotated[str | None, typer.Option("--density", help="density (kg/m^3)")] = None,
    order: _Order = None,
    n_modes: Annotated[int, typer.Option("--modes", help="number of modes (rigid-body "
                                         "modes included)")] = 30,
    size: _Size = None,
    housing: _Housing = None,
    free: Annotated[bool, typer.Option(
        "--free", help="built-in housing free-free (six rigid-body modes) instead of "
        "pinned at the hinges")] = False,
    factoriser: _Fact = "auto",
    xdmf: Annotated[bool, typer.Option("--xdmf", help="also write modes.xdmf")] = False,
    figures: Annotated[int, typer.Option("--figures", help="PNG images of the first N "
                                         "elastic modes")] = 0,
) -> None:
    """Natural frequencies and mode shapes: modes.csv (mode, frequency_hz, kind),
    modes.vtu, summary.json."""
    import time

    from ..fe.config import material_from
    from ..fe.couplings import Coupling, parse_fix, reduce
    from ..fe.elasticity import assemble, mass_properties
    from ..fe.export import render_mode, write_modes_vtu, write_modes_xdmf
    from ..fe.mesh import read_mesh
    from ..fe.modes import solve_modes

    folder = _out(out, "fe-modes")
    fixes = [parse_fix(f) for f in (fix or [])]
    info: dict = {}
    t0 = time.perf_counter()
    if mesh is not None:
        material = material_from(_quantity(modulus, "Pa", "--modulus"), poisson,
                                 _quantity(density, "kg/m^3", "--density"))
        fm = read_mesh(mesh)
        fe = assemble(fm, material, order or 2)
        pairs = [c.rsplit(":", 1) if c.endswith((":rigid", ":distributing")) else [c]
                 for c in (couple or [])]
        red = reduce(fe, [Coupling(p[0], kind=p[1] if len(p) > 1 else "rigid")
                          for p in pairs], fixes)
        info["mesh"] = str(mesh)
    else:
        if modulus or poisson is not None or density or couple:
            raise ConfigError("--modulus, --poisson, --density and --couple go with --mesh; "
                              "the built-in housing takes them from --housing FILE",
                              file="command line", key="--mesh")
        from ..fe.housing import prepare

        run = prepare(housing, size=size, order=order, free=free, fix=fixes or None)
        fe, red = run.fe, run.red
        info.update(run.timings)
        info["cad_volume_m3"] = run.housing.cad_volume
        info["cad_centre_m"] = list(run.housing.cad_centre)
        info["provenance"] = run.loaded.provenance
    t1 = time.perf_counter()
    modes = solve_modes(red.K, red.M, n=n_modes, factoriser=factoriser)
    t2 = time.perf_counter()
    mass, centre = mass_properties(fe)
    table = modes.table()
    table.to_csv(folder / "modes.csv", index=False, float_format="%.6f")
    write_modes_vtu(red, modes, folder / "modes.vtu")
    if xdmf:
        write_modes_xdmf(red, modes, folder / "modes.xdmf")
    for k in modes.elastic[:figures]:
        render_mode(red, modes, int(k), folder / f"mode_{k + 1}.png")
    info.update({"factoriser": modes.factoriser, "order": fe.order, "dofs": fe.n_dofs,
                 "reduced_dofs": red.n_dofs, "nodes": fe.mesh.n_nodes,
                 "elements": fe.mesh.n_elements, "mass_kg": mass, "centre_m": centre.tolist(),
                 "rigid_modes": int(modes.rigid.sum()), "setup_s": t1 - t0,
                 "modes_s": t2 - t1, "fixed": [f"{g}:{''.join(d)}" for g, d in fixes],
                 "material": fe.material.model_dump()})
    _write_json(folder / "summary.json", info)
    say(f"{fe.mesh.n_elements} tetrahedra (P{fe.order}), {red.n_dofs} DOFs; factoriser: "
        f"{modes.factoriser}; {t2 - t1:.1f} s")
    _print_modes(modes)
    say(f"wrote {folder / 'modes.csv'} and {folder / 'modes.vtu'}", console=out_console)


def _read_forces(path: Path):
    import numpy as np
    import pandas as pd

    from ..fe.transient import Loads

    try:
        df = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"cannot read the force table ({exc})", file=str(path)) from None
    if "time" not in df.columns:
        raise ConfigError("needs a column 'time' (s) and GROUP_fx, GROUP_fy, GROUP_fz (N)",
                          file=str(path), key="time")
    forces = {}
    for col in df.columns:
        if col == "time":
            continue
        group, _, comp = col.rpartition("_")
        if comp not in ("fx", "fy", "fz", "mx", "my", "mz") or not group:
            raise ConfigError("columns must be GROUP_fx, GROUP_fy, GROUP_fz (N) or "
                              "GROUP_mx.. (N m)", file=str(path), key=col)
        forces.setdefault(group, np.zeros((len(df), 6)))
        forces[group][:, ("fx", "fy", "fz", "mx", "my", "mz").index(comp)] = df[col].to_numpy()
    if not forces:
        raise ConfigError("no force columns", file=str(path))
    has_m = any(c.rpartition("_")[2].startswith("m") for c in df.columns if c != "time")
    forces = {g: f if has_m else f[:, :3] for g, f in forces.items()}
    return Loads(df["time"].to_numpy(dtype=float), forces)


#: the model name an ``fe transient`` folder's hot_spots.nc gives (``shearer fatigue``:
#: its parts say ``model = "fe-transient"``)
FE_TRANSIENT_MODEL = "fe-transient"
_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")


def _cli_error(message: str, key: str) -> ConfigError:
    return ConfigError(message, file="command line", key=key)


def _length_with_unit(value: str, key: str) -> float:
    """A length that states its unit ('0.2 m', '150 mm'): a bare number is refused (m or
    mm would be a guess)."""
    if _NUMBER.match(value):
        raise _cli_error(f"{value!r} has no unit: give a length with its unit, e.g. "
                         f"'{value.strip()} m' or '{value.strip()} mm'", key)
    d = _quantity(value, "m", key)
    if not d >= 0:
        raise _cli_error(f"must be >= 0 m (got {value!r})", key)
    return d


def _points(values: list[str]) -> dict[str, tuple[float, float, float]]:
    """``[NAME=]x,y,z`` (m, or each with a unit) -> name -> (x, y, z) m."""
    out: dict[str, tuple[float, float, float]] = {}
    for k, text in enumerate(values, start=1):
        name, sep, xyz = text.partition("=")
        name = name.strip() if sep else f"point{k}"
        xyz = xyz if sep else text
        parts = xyz.split(",")
        if not name or len(parts) != 3:
            raise _cli_error(f"{text!r}: give x,y,z (m, or each with a unit) or "
                             "NAME=x,y,z", "--hot-spot-point")
        if name in out:
            raise _cli_error(f"the point name {name!r} is given twice", "--hot-spot-point")
        try:
            out[name] = tuple(_quantity(c.strip(), "m", "--hot-spot-point") for c in parts)
        except ConfigError as exc:
            raise _cli_error(f"{text!r}: a coordinate is not a length ({exc.reason})",
                             "--hot-spot-point") from None
    return out


def _hot_spot_spec(count, distance, point, group, coupled, holes):
    """The :class:`~shearer.fe.hot_spots.HotSpotSpec` of the hot-spot options (None: no
    hot spots asked for). Every check that needs no mesh is made here, before the
    housing is built."""
    from ..fe.hot_spots import HotSpotSpec

    if count is None and distance is not None:
        raise _cli_error("goes with --hot-spots K (the least distance between the K "
                         "peaks)", "--hot-spot-distance")
    if count is None and not point and not group:
        return None
    if count is not None and count < 1:
        raise _cli_error(f"must be at least 1 (got {count}): the number of places of "
                         "highest von Mises stress to follow", "--hot-spots")
    d = None if distance is None else _length_with_unit(distance, "--hot-spot-distance")
    points = _points(point or [])
    peaks = {f"peak{i}" for i in range(1, (count or 0) + 1)}
    for name in points:
        if name in peaks or name in (group or []):
            raise _cli_error(f"the name {name!r} is taken by a peak or a group",
                             "--hot-spot-point")
    return HotSpotSpec(count or 0, d, points, tuple(group or ()),
                       () if coupled else tuple(holes))


def _check_hot_spots(fe, spec) -> None:
    """User points on the part and groups that exist, before the transient runs: the
    selection of :func:`~shearer.fe.hot_spots.select_hot_spots` on the rule points."""
    import numpy as np
    from skfem import Basis, ElementTetP1

    from ..fe.hot_spots import HotSpotSpec, select_hot_spots

    basis = Basis(fe.basis.mesh, ElementTetP1(), intorder=2)  # the StressEvaluator's rule
    points = basis.mapping.F(basis.X)
    for key, given in (("--hot-spot-point", {"points": spec.points}),
                       ("--hot-spot-group", {"groups": spec.groups})):
        if not any(given.values()):
            continue
        try:
            select_hot_spots(fe.mesh, np.zeros(points.shape[1:]), points,
                             HotSpotSpec(0, **given))
        except ConfigError as exc:
            name = (exc.key or "").removeprefix("hot_spots.points.")
            raise _cli_error(f"{name}: {exc.reason}" if exc.key != name else exc.reason,
                             key) from None


def _hot_spot_dataset(res, attrs: dict):
    """hot_spots.nc: the hot-spot outputs of a cugh run (:func:`shearer.cugh.outputs.
    hot_spot_outputs`: the same names, dims, units and long names) over this transient's
    time."""
    import xarray as xr

    from ..cugh.outputs import hot_spot_outputs
    from ..fe.transient import DIRECTIONS

    outs = hot_spot_outputs(res.hot_spots, list(DIRECTIONS))
    coords = {"time": ("time", res.data["time"].to_numpy(), {"units": "s",
                                                               "long_name": "time"})}
    for o in outs:
        coords.update({d: (d, list(v)) for d, v in o.coords.items()})
    data = {o.name: (o.dims, o.data, {"units": o.units, "long_name": o.long_name})
            for o in outs}
    data["hot_spot_kind"] = (("hot_spot",), list(res.hot_spots.spots.kind),
                             {"units": "", "long_name": "peak (highest von Mises), point "
                              "or group"})
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _hot_spot_attrs(loads, forces, housing, run, modes, damping, static, spec,
                    steady_start) -> dict:
    """What hot_spots.nc says of its run: the attributes ``shearer fatigue`` reads
    (``model``, ``steady_start_s``, ``dt_s``, ``duration_s``) and how to rerun it."""
    import datetime as dt

    import numpy as np

    from .. import __version__

    return {"software": f"shearer-dynamics {__version__}",
            "created": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "kind": FE_TRANSIENT_MODEL, "model": FE_TRANSIENT_MODEL, "preset": "",
            "command": "shearer fe transient",
            "dt_s": loads.dt, "duration_s": float(loads.t[-1] - loads.t[0]),
            "steady_start_s": float(steady_start),
            "loads": "demo" if forces is None else str(forces),
            "housing": "built-in" if housing is None else str(housing),
            "elements": run.fe.mesh.n_elements, "order": run.fe.order,
            "modes": int(modes.frequencies.size), "damping_ratio": damping,
            "static_correction": int(static), "hot_spot_count": spec.count,
            "hot_spot_min_distance_m": float(
                spec.min_distance if spec.min_distance is not None else  # the default:
                0.1 * np.linalg.norm(np.ptp(run.fe.mesh.points, axis=0))),
            "hot_spot_excluded_groups": ",".join(spec.exclude)}


def _write_hot_spots(folder: Path, res, steady_start: float, attrs: dict) -> dict:
    """hot_spots.nc and hot_spots.csv; the table printed; summary entries returned."""
    from ..cugh.figures import hot_spot_table
    from ..results import write_csv, write_dataset

    ds = _hot_spot_dataset(res, attrs)
    write_dataset(ds, folder / "hot_spots.nc")
    table = hot_spot_table(ds, steady_start)
    table.insert(1, "kind", list(res.hot_spots.spots.kind))
    write_csv(table, folder / "hot_spots.csv")
    say(f"hot spots (from t = {steady_start:g} s; critical-plane normal stress, "
        "hot_spots.nc):")
    say(f"  {'hot spot':<14} {'kind':<6} {'x, y, z (m)':<22} {'max vM MPa':>10} "
        f"{'range MPa':>10} {'peak t (s)':>10}")
    for r in table.itertuples():
        xyz = f"{r.x_m:.3f}, {r.y_m:.3f}, {r.z_m:.3f}"
        say(f"  {r.hot_spot:<14} {r.kind:<6} {xyz:<22} {r.max_von_mises_MPa:10.3f} "
            f"{r.normal_stress_range_MPa:10.3f} {r.peak_time_s:10.4f}")
    return {"hot_spots": table.to_dict("records"), "hot_spots_file": "hot_spots.nc",
            "steady_start_s": steady_start}


@fe_app.command("transient")
@handles_errors
def transient_cmd(
    out: _Out = None,
    forces: Annotated[Path | None, typer.Option("--forces", help="CSV: time (s), "
                      "GROUP_fx, GROUP_fy, GROUP_fz (N) at coupled holes (default: the "
                      "demonstration bearing loads of docs/fe.md)")] = None,
    duration: Annotated[float, typer.Option(help="demo load length, s")] = 0.2,
    dt: Annotated[float, typer.Option(help="demo load step, s")] = 1e-4,
    n_modes: Annotated[int, typer.Option("--modes", help="modes kept")] = 30,
    damping: Annotated[float, typer.Option(help="modal damping ratio (assumed)")] = 0.02,
    size: _Size = None,
    order: _Order = None,
    housing: _Housing = None,
    factoriser: _Fact = "auto",
    fix: Annotated[list[str] | None, typer.Option("--fix", help="GROUP:DIRS replacing the "
                   "default pins at both hinges (e.g. hinge_cylinder:xyzrxrz to load the "
                   "pivot; repeatable)")] = None,
    static: Annotated[bool, typer.Option("--static/--no-static", help="static correction "
                      "at the loaded holes (needs a housing without rigid-body modes)")] = True,
    hot_spots: Annotated[int | None, typer.Option(
        "--hot-spots", metavar="K", help="follow the stress history at the K places of "
        "highest von Mises stress (peak1 ... peakK, spread apart): hot_spots.nc and "
        "hot_spots.csv, for `shearer fatigue`")] = None,
    hot_spot_distance: Annotated[str | None, typer.Option(
        "--hot-spot-distance", help="least distance between two peaks, with its unit "
        "('0.2 m'; default a tenth of the housing's bounding-box diagonal)")] = None,
    hot_spot_point: Annotated[list[str] | None, typer.Option(
        "--hot-spot-point", metavar="[NAME=]X,Y,Z", help="also follow the point of the "
        "housing nearest to x,y,z (m, housing frame, or each with a unit; repeatable)")] = None,
    hot_spot_group: Annotated[list[str] | None, typer.Option(
        "--hot-spot-group", help="also follow the highest point of the elements touching "
        "a node group (a hole, or a selector such as 'x<0.2'; repeatable)")] = None,
    hot_spot_coupled: Annotated[bool, typer.Option(
        "--hot-spot-coupled", help="let peaks sit on the rigidly coupled holes (default: "
        "excluded, their rims are an artefact of the rigid coupling)")] = False,
    steady_start: Annotated[float, typer.Option(
        "--steady-start", help="hot spots: the start of the window `shearer fatigue` "
        "counts and hot_spots.csv sums up, s (default 0: the whole history)")] = 0.0,
) -> None:
    """Modal transient of the built-in housing (pinned at the hinges): sensors.nc
    (displacement, acceleration at the sensors), psd.csv, peak.vtu (deformation and von
    Mises stress at the instant of the largest stress), summary.json; with --hot-spots
    (or --hot-spot-point, --hot-spot-group) the stress histories of the hot spots,
    hot_spots.nc and hot_spots.csv (`shearer fatigue DIR --parts FILE` counts them)."""
    import numpy as np
    import pandas as pd

    from ..fe.housing import demo_loads, prepare
    from ..fe.transient import modal_transient

    if not 0 <= damping < 1:
        raise ConfigError(f"must lie in [0, 1) (got {damping})", file="command line",
                          key="--damping")
    spec_args = (hot_spots, hot_spot_distance, hot_spot_point, hot_spot_group,
                 hot_spot_coupled)
    if _hot_spot_spec(*spec_args, ()) is None and steady_start:
        raise _cli_error("goes with the hot spots (--hot-spots K or a point or group)",
                         "--steady-start")
    loads = _read_forces(forces) if forces else demo_loads(duration, dt)
    if not loads.t[0] <= steady_start < loads.t[-1]:
        raise _cli_error(f"must lie in [{loads.t[0]:g}, {loads.t[-1]:g}) s, the loads' "
                         f"time (got {steady_start:g})", "--steady-start")
    folder = _out(out, "fe-transient")
    from ..fe.couplings import parse_fix

    fixes = [parse_fix(f) for f in fix] if fix else None
    run = prepare(housing, size=size, order=order, fix=fixes)
    hs_spec = _hot_spot_spec(*spec_args, tuple(run.housing.holes))
    if hs_spec is not None:
        _check_hot_spots(run.fe, hs_spec)
    modes = run.modes(n_modes, factoriser)
    res = modal_transient(run.red, modes, loads, sensors=run.sensor_nodes(),
                          damping_ratio=damping, factoriser=factoriser, static=static,
                          hot_spots=hs_spec)
    res.data.to_netcdf(folder / "sensors.nc", engine="h5netcdf")
    from ..fe.export import write_peak_vtu

    write_peak_vtu(run.red, res, folder / "peak.vtu")
    rows = {}
    for s in res.data["sensor"].values:
        for d in ("x", "y", "z"):
            spec = res.psd(str(s), d)
            rows.setdefault("frequency_hz", spec.freq)
            rows[f"{s}_{d}"] = spec.psd
    pd.DataFrame(rows).to_csv(folder / "psd.csv", index=False, float_format="%.6g")
    summary = res.summary() | {"factoriser": modes.factoriser, "modes": n_modes,
                               "damping_ratio": damping,
                               "frequencies_hz": modes.frequencies.tolist(),
                               "loads": "demo" if forces is None else str(forces)}
    if hs_spec is not None:
        summary |= _write_hot_spots(folder, res, steady_start, _hot_spot_attrs(
            loads, forces, housing, run, modes, damping, static, hs_spec, steady_start))
    _write_json(folder / "summary.json", summary)
    vm, at = res.max_von_mises, np.round(res.max_von_mises_at, 3)
    say(f"max von Mises {vm / 1e6:.1f} MPa at {at.tolist()} m, t = "
        f"{res.max_von_mises_time:.4f} s")
    say(f"max deformation {res.max_deformation * 1e3:.3f} mm at "
        f"{np.round(res.max_deformation_at, 3).tolist()} m")
    for k, v in summary["peak_acceleration_m_s2"].items():
        say(f"peak acceleration {k}: {v:.3f} m/s^2")
    say(f"wrote {folder}")


@fe_app.command("resonance")
@handles_errors
def resonance_cmd(
    out: _Out = None,
    frequencies: Annotated[Path | None, typer.Option("--frequencies", help="modes.csv of "
                           "`shearer fe modes` (default: compute the built-in housing)")] = None,
    band: Annotated[float, typer.Option(help="near-coincidence band, fraction")] = 0.10,
    n_modes: Annotated[int, typer.Option("--modes", help="modes when computed")] = 30,
    size: _Size = None,
    order: _Order = None,
) -> None:
    """Natural frequencies against gear-mesh frequencies, harmonics and combinations
    (004 Table 5): resonance.csv and interference.png (over motor speed)."""
    import pandas as pd

    from ..fe import resonance as rs

    if not 0 < band < 1:
        raise ConfigError(f"must lie in (0, 1) (got {band})", file="command line", key="--band")
    if frequencies is not None:
        try:
            freqs = pd.read_csv(frequencies)["frequency_hz"].to_numpy(dtype=float)
        except (OSError, ValueError, KeyError) as exc:
            raise ConfigError(f"needs a column frequency_hz ({exc})", file=str(frequencies),
                              key="frequency_hz") from None
    else:
        from ..fe.housing import prepare

        run = prepare(size=size, order=order)
        freqs = run.modes(n_modes).frequencies
    folder = _out(out, "fe-resonance")
    table = rs.resonance_table(freqs, band=band)
    table.to_csv(folder / "resonance.csv", index=False, float_format="%.4f")
    rs.interference_diagram(freqs, folder / "interference.png", band=band)
    pd.DataFrame(rs.classify_peaks(rs.DOMINANT_004, freqs)).to_csv(folder / "peaks_004.csv",
                                                              index=False)
    for row in table.head(30).itertuples():
        say(f"mode {row.mode:3d} {row.frequency_hz:9.1f} Hz ~ {row.excitation:<12} "
            f"{row.excitation_hz:8.1f} Hz  margin {row.margin:+.1%}")
    say(f"{len(table)} near-coincidences within {band:.0%}; wrote {folder}")
