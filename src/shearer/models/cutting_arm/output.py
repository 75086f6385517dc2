"""Write a cutting-arm result folder: result.nc, summary.csv and the PNG figures."""

from __future__ import annotations

from pathlib import Path

from ...results import RunResult, write_csv, write_dataset


def write_outputs(result: RunResult, out: Path) -> dict[str, Path]:
    from ...plots.cutting_arm import plot_closed_form_split, plot_groups, plot_spectrum

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "dataset": write_dataset(result.dataset, out / "result.nc"),
        "summary": write_csv(result.summary, out / "summary.csv"),
        "responses": plot_groups(result.dataset, out / "responses.png", result.summary),
        "split": plot_closed_form_split(result.dataset, out / "closed_form_split.png"),
        "spectrum": plot_spectrum(result.dataset, out / "spectrum.png"),
    }
    return paths
