"""Plots of a run. Computes nothing: it draws the result's columns."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display needed

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from sabotsep.files import save_figure  # noqa: E402
from sabotsep.results import SimulationResult  # noqa: E402

MM_PER_INCH = 25.4  # exact
M_PER_FOOT = 0.3048  # exact


def displacement_axes(height: float = 7.0) -> tuple[Figure, Axes, Axes]:
    """A figure of radial displacement (mm | in) over angular displacement
    (deg), against downrange distance (m | ft): the paper's Figs. 9–13 layout."""
    figure, (radial, angular) = plt.subplots(2, 1, sharex=True, figsize=(8, height))
    radial.set_ylabel("radial displacement (mm)")
    radial.secondary_yaxis(
        "right", functions=(lambda mm: mm / MM_PER_INCH, lambda inch: inch * MM_PER_INCH)
    ).set_ylabel("radial displacement (in)")
    radial.secondary_xaxis(
        "top", functions=(lambda m: m / M_PER_FOOT, lambda ft: ft * M_PER_FOOT)
    ).set_xlabel("downrange distance (ft)")
    angular.set_ylabel("angular displacement (deg)")
    angular.set_xlabel("downrange distance (m)")
    for axes in (radial, angular):
        axes.grid(True, alpha=0.3)
    return figure, radial, angular


def finish(figure: Figure, title: str) -> Figure:
    """Legends on every axes with lines, a title, a tight layout."""
    for axes in figure.axes:
        if axes.get_lines():
            axes.legend(loc="best", fontsize="small")
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def trajectory_figure(result: SimulationResult, case_name: str, preset: str) -> Figure:
    """Radial displacement (mm | in) and angular displacement (deg) against
    downrange distance (m | ft), one line per body."""
    figure, radial, angular = displacement_axes()
    for name in result.bodies:
        track = result.body(name)
        radial.plot(track["x_m"], track["dr_m"] * 1e3, label=name)
        angular.plot(track["x_m"], track["alpha_deg"], label=name)
    return finish(figure, f"{case_name} — preset {preset}")


def plot_trajectory(result: SimulationResult, case_name: str, preset: str, path: Path) -> Path:
    figure = trajectory_figure(result, case_name, preset)
    save_figure(figure, path, dpi=120)
    plt.close(figure)
    return path
