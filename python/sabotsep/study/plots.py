"""Study figures: any output against any input, the Monte Carlo convergence,
dispersion on a witness plate. Built without pyplot (sabotsep.plotting);
each takes ``ax=`` and returns its figure. `StudyPlots` gathers them as the
``.plot`` of a study's results: ``study.plot.xy("freestream.pressure",
"dr_max_m@4m")``, ``study.plot.dispersion(3.0)``."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from sabotsep.plotting import (
    axis_label,
    display_unit,
    figure_of,
    new_figure,
    panels,
    quantity,
    save_figure,
)
from sabotsep.study.paths import StudyError
from sabotsep.study.stats import OUTPUTS, convergence


def _finished(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["error"].isna()] if "error" in frame else frame


def _scaled(column: str, values: pd.Series, unit: str | None) -> tuple[pd.Series, str]:
    """Values and label: an input in the unit it was given in, an output in
    a unit fitted to its range."""
    if unit is not None:
        return values, axis_label(column, unit)
    factor, shown = display_unit(values, quantity(column)[1])
    return values / factor, axis_label(column, shown)


def xy_figure(
    frame: pd.DataFrame,
    x: str,
    y: str,
    x_unit: str | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Column y against column x over the finished runs. `x_unit`: the unit
    an input column was given in (the study's `inputs` record)."""
    for name in (x, y):
        if name not in frame:
            raise StudyError(f"{name!r}: not a column of the results ({', '.join(frame.columns)})")
    axes = ax if ax is not None else new_figure((6.0, 4.0)).subplots()
    ok = _finished(frame)
    xs, x_label = _scaled(x, ok[x], x_unit)
    ys, y_label = _scaled(y, ok[y], None)
    axes.plot(xs, ys, "o", ms=3)
    axes.set_xlabel(x_label)
    axes.set_ylabel(y_label)
    axes.grid(alpha=0.3)
    return figure_of(axes)


def convergence_figure(frame: pd.DataFrame, ax: Sequence[Axes] | None = None) -> Figure:
    """Mean, mean ± std and the mean's 95 % interval of each summary output
    over the first n samples, for growing n. `ax`: one Axes per output."""
    ok = _finished(frame)
    names = [n for n in OUTPUTS if n in frame]
    if not names:
        raise StudyError(f"no summary output among the columns ({', '.join(OUTPUTS)} expected)")
    grid = panels(ax, len(names), len(names), 1, (6.0, 2.4 * len(names)), sharex=True)
    for axes, name in zip(grid, names, strict=True):
        c = convergence(ok[name].to_numpy())
        factor, unit = display_unit(ok[name], quantity(name)[1])
        if not c.empty:
            low, high = c["ci_low"] / factor, c["ci_high"] / factor
            axes.fill_between(c["n"], low, high, alpha=0.3, label="95 % CI of mean")
            axes.plot(c["n"], c["mean"] / factor, label="mean")
            axes.plot(c["n"], (c["mean"] + c["std"]) / factor, "--", lw=0.8, label="mean ± std")
            axes.plot(c["n"], (c["mean"] - c["std"]) / factor, "--", lw=0.8)
        axes.set_xscale("log")
        axes.set_ylabel(axis_label(name, unit), fontsize=8)
        axes.grid(alpha=0.3)
    grid[-1].set_xlabel("samples")
    grid[0].legend(fontsize=7)
    return figure_of(grid[0])


def dispersion_figure(
    frame: pd.DataFrame, distance_m: float, ax: Sequence[Axes] | None = None
) -> Figure:
    """Each body's crossing points at a station (the study's per-station
    columns), at its own scale with its 1σ and 2σ ellipses."""
    from sabotsep.study.plates import plate_points
    from sabotsep.view.plates import dispersion_figure as draw

    points = {b: p for b, p in plate_points(frame, distance_m).items() if len(p) >= 3}
    if not points:
        raise StudyError(
            f"dispersion at {distance_m:g} m: no body has 3 crossing points there "
            "(is the distance one of the study's stations?)"
        )
    return draw(points, distance_m, ax)


class StudyPlots:
    """The figures of one study's table, as methods (the ``.plot`` of a study)."""

    def __init__(self, frame: pd.DataFrame, input_units: Mapping[str, str] | None = None):
        self._frame = frame
        self._units = dict(input_units or {})

    def xy(self, x: str, y: str, ax: Axes | None = None) -> Figure:
        return xy_figure(self._frame, x, y, self._units.get(x), ax)

    def convergence(self, ax: Sequence[Axes] | None = None) -> Figure:
        return convergence_figure(self._frame, ax)

    def dispersion(self, distance_m: float, ax: Sequence[Axes] | None = None) -> Figure:
        return dispersion_figure(self._frame, distance_m, ax)


def plot_xy(frame: pd.DataFrame, x: str, y: str, path: Path, x_unit: str = "") -> Path:
    return save_figure(xy_figure(frame, x, y, x_unit or None), path)


def plot_convergence(frame: pd.DataFrame, path: Path) -> Path:
    return save_figure(convergence_figure(frame), path)
