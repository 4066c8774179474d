"""Figures of a run, and the pieces every sabotsep figure shares.

Figures are `matplotlib.figure.Figure` objects built directly: nothing here
imports pyplot or selects a backend, so a notebook keeps its own (inline)
backend, and a figure is written through its own canvas. Every function that
draws takes ``ax=`` (an Axes to draw into, or, for a figure of several panels,
one Axes per panel in panel order) and returns the figure drawn on.

Axis labels come from one table, `QUANTITIES`, by column name. Computes
nothing: it draws the result's columns and its summary's located events.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from sabotsep.results import SimulationResult

MM_PER_INCH = 25.4  # exact
M_PER_FOOT = 0.3048  # exact
DPI = 120

# column name -> (what it is, in words; its SI unit). The one label table.
QUANTITIES: dict[str, tuple[str, str]] = {
    "t_s": ("time", "s"),
    "x_m": ("downrange distance", "m"),
    "r_m": ("radial position of the cg", "m"),
    "dr_m": ("radial displacement", "m"),
    "alpha_deg": ("angular displacement", "deg"),
    "lift_off_first_t_s": ("time of the first petal's lift-off", "s"),
    "lift_off_last_t_s": ("time of the last petal's lift-off", "s"),
    "free_flight_first_t_s": ("time of the first petal's free flight", "s"),
    "free_flight_last_t_s": ("time of the last petal's free flight", "s"),
    "free_flight_first_x_m": ("downrange distance of the first petal's free flight", "m"),
    "free_flight_last_x_m": ("downrange distance of the last petal's free flight", "m"),
    "end_t_s": ("time at the end of the run", "s"),
    "rod_transverse_velocity_m_s": ("rod transverse velocity", "m/s"),
    "rod_angular_rate_rad_s": ("rod transverse angular rate", "rad/s"),
    "rod_jump_angle_rad": ("rod jump angle", "rad"),
    "min_clearance_m": ("least petal–rod clearance", "m"),
    "n_steps": ("accepted steps", ""),
    "n_rejected": ("rejected steps", ""),
    "n_cut": ("steps ended at a load switch", ""),
    "n_fevals": ("function evaluations", ""),
    "n_branch_evals": ("load-branch evaluations of the switch checks", ""),
    # per-station quantities (the study's `NAME@Xm` columns)
    "dr_min_m": ("least petal radial displacement", "m"),
    "dr_max_m": ("greatest petal radial displacement", "m"),
    "alpha_min_deg": ("least petal angular displacement", "deg"),
    "alpha_max_deg": ("greatest petal angular displacement", "deg"),
    "rod_y_m": ("rod cg Y", "m"),
    "rod_z_m": ("rod cg Z", "m"),
}
_STATION = re.compile(r"^(?P<name>.+)@(?P<x>.+)m$")
_PETAL_COORD = re.compile(r"^petal(?P<k>\d+)_(?P<axis>[yz])_m$")

# SI unit -> display units (factor: SI per display unit), smallest first.
SCALES: dict[str, tuple[tuple[float, str], ...]] = {
    "m": ((1e-6, "µm"), (1e-3, "mm"), (1.0, "m")),
    "rad": ((1e-6, "µrad"), (1e-3, "mrad"), (1.0, "rad")),
    "deg": ((180e-6 / math.pi, "µrad"), (180e-3 / math.pi, "mrad"), (1.0, "deg")),
    "s": ((1e-6, "µs"), (1e-3, "ms"), (1.0, "s")),
    "m/s": ((1e-3, "mm/s"), (1.0, "m/s")),
    "rad/s": ((1e-3, "mrad/s"), (1.0, "rad/s")),
}


class PlotError(ValueError):
    """A figure asked of data that cannot give it."""


# ---------------------------------------------------------------- labels and units


def quantity(column: str) -> tuple[str, str]:
    """(words, SI unit) of a column: a table entry, a per-station column
    `NAME@Xm`, or a case path (`freestream.pressure`, unit unknown)."""
    if column in QUANTITIES:
        return QUANTITIES[column]
    station = _STATION.match(column)
    if station:
        words, unit = quantity(station["name"])
        return f"{words} at {station['x']} m", unit
    petal = _PETAL_COORD.match(column)
    if petal:
        return f"petal {petal['k']} cg {petal['axis'].upper()}", "m"
    return column.replace("_", " ").replace(".", " "), ""


def display_unit(values: Any, si_unit: str) -> tuple[float, str]:
    """(SI per display unit, display unit) putting the largest |value| in
    [1, 1000) where the unit has prefixes; the SI unit otherwise. Degrees
    stay degrees from 1° up."""
    choices = SCALES.get(si_unit)
    finite = np.abs(np.asarray(values, dtype=float))
    finite = finite[np.isfinite(finite)]
    if not choices or finite.size == 0 or finite.max() == 0.0:
        return 1.0, si_unit
    largest = float(finite.max())
    for factor, unit in reversed(choices):
        if largest / factor >= 1.0:
            return factor, unit
    return choices[0]


def axis_label(column: str, unit: str | None = None) -> str:
    """'rod jump angle (µrad)': the column's words and a unit (its SI unit
    unless `unit` is given)."""
    words, si = quantity(column)
    unit = si if unit is None else unit
    return f"{words} ({unit})" if unit else words


# ---------------------------------------------------------------- figures and axes


def new_figure(size: tuple[float, float] = (8.0, 6.0)) -> Figure:
    """A figure with no pyplot state and no backend chosen."""
    return Figure(figsize=size, layout="constrained")


def figure_of(axes: Axes) -> Figure:
    """The (root) figure an Axes is drawn on."""
    figure = axes.get_figure(root=True)
    if figure is None:
        raise PlotError("ax: the Axes given belongs to no figure")
    return figure


def panels(
    ax: Axes | Sequence[Axes] | None,
    count: int,
    rows: int,
    cols: int,
    size: tuple[float, float],
    sharex: bool = False,
) -> list[Axes]:
    """The `count` panels to draw on: those given (checked), else a new figure's."""
    if ax is None:
        grid = new_figure(size).subplots(rows, cols, sharex=sharex, squeeze=False)
        return list(grid.ravel())
    given = [ax] if isinstance(ax, Axes) else list(ax)
    if len(given) != count or not all(isinstance(a, Axes) for a in given):
        raise PlotError(f"ax: expected {count} matplotlib Axes (one per panel), got {ax!r}")
    return given


def save_figure(figure: Figure, path: str | Path, dpi: int = DPI) -> Path:
    """Write through the figure's own canvas (no pyplot, nothing to close)."""
    from sabotsep.files import save_figure as write_whole

    return write_whole(figure, path, dpi=dpi)


Scale = Callable[[ArrayLike], np.ndarray]


def _scaling(factor: float) -> tuple[Scale, Scale]:
    """A secondary axis's (forward, inverse) functions for a unit `factor`
    times the primary's."""

    def forward(values: ArrayLike) -> np.ndarray:
        return np.asarray(values, dtype=float) / factor

    def inverse(values: ArrayLike) -> np.ndarray:
        return np.asarray(values, dtype=float) * factor

    return forward, inverse


def add_feet_axis(axes: Axes) -> None:
    """Downrange distance in feet on top of a metre axis."""
    axes.secondary_xaxis("top", functions=_scaling(M_PER_FOOT)).set_xlabel(
        "downrange distance (ft)"
    )


def add_inch_axis(axes: Axes) -> None:
    """Radial displacement in inches on the right of a millimetre axis."""
    axes.secondary_yaxis("right", functions=_scaling(MM_PER_INCH)).set_ylabel(
        "radial displacement (in)"
    )


def displacement_axes(
    ax: Sequence[Axes] | None = None, height: float = 7.0
) -> tuple[Figure, Axes, Axes]:
    """Radial displacement (mm | in) over angular displacement (deg), against
    downrange distance (m | ft): the paper's Figs. 9–13 layout."""
    radial, angular = panels(ax, 2, 2, 1, (8.0, height), sharex=True)
    radial.set_ylabel(axis_label("dr_m", "mm"))
    add_inch_axis(radial)
    add_feet_axis(radial)
    angular.set_ylabel(axis_label("alpha_deg"))
    angular.set_xlabel(axis_label("x_m"))
    for axes in (radial, angular):
        axes.grid(True, alpha=0.3)
    return figure_of(radial), radial, angular


def finish(figure: Figure, title: str) -> Figure:
    """Legends on every axes with labelled artists, and a title."""
    for axes in figure.axes:
        handles, _ = axes.get_legend_handles_labels()
        if handles:
            axes.legend(loc="best", fontsize="small")
    figure.suptitle(title)
    return figure


# ---------------------------------------------------------------- a run


def free_flight_marks(result: SimulationResult) -> dict[str, float]:
    """Downrange distance (m) of each located free-flight switch, by body
    ('all' when one event stands for every petal), from the run's summary."""
    marks: dict[str, float] = {}
    for event in result.summary.get("events") or []:
        kind, _, body = str(event.get("name", "")).partition(":")
        if kind == "free_flight" and event.get("x_m") is not None:
            marks.setdefault(body or "all", float(event["x_m"]))
    if not marks and result.summary.get("free_flight_first_x_m") is not None:
        marks["all"] = float(result.summary["free_flight_first_x_m"])
    return marks


def _mark_free_flight(axes: Axes, marks: dict[str, float], colours: dict[str, str]) -> None:
    """A dotted line per switch, in its petal's colour; one legend entry."""
    for n, (body, x) in enumerate(marks.items()):
        label = f"free flight at {x:.3g} m" if body == "all" else "free flight (each petal)"
        axes.axvline(
            x,
            color=colours.get(body, "0.3"),
            linestyle=":",
            linewidth=1.2,
            label=label if n == 0 else None,
        )


def has_rod_motion(result: SimulationResult) -> bool:
    """Whether the run moved the rod (an asymmetric discard)."""
    if "rod" not in result.bodies:
        return False
    track = result.body("rod")
    return bool(np.any(track["dr_m"].to_numpy() != 0.0) or np.any(track["alpha_deg"] != 0.0))


def trajectory_figure(
    result: SimulationResult, title: str | None = None, ax: Sequence[Axes] | None = None
) -> Figure:
    """Radial (mm | in) and angular (deg) displacement of each petal against
    downrange distance (m | ft), a dotted line where free flight begins.
    When the rod moved (asymmetric discard) two more panels draw the rod in
    units fitted to its own motion (µm, µrad …), which would be a flat line
    on the petals' axes. `ax`: 2 Axes, or 4 when the rod moved."""
    rod = has_rod_motion(result)
    if ax is None:
        figure = new_figure((13.0, 7.0) if rod else (8.0, 7.0))
        grid = figure.subplots(2, 2 if rod else 1, sharex=True, squeeze=False)
        ax = list(grid[:, 0]) + (list(grid[:, 1]) if rod else [])
    elif len(ax) != (4 if rod else 2):
        raise PlotError(f"ax: this run needs {4 if rod else 2} Axes, got {len(ax)}")
    figure, radial, angular = displacement_axes(ax[:2])
    colours: dict[str, str] = {}
    for name in result.bodies:
        if name == "rod":
            continue
        track = result.body(name)
        (line,) = radial.plot(track["x_m"], 1e3 * track["dr_m"], label=name)
        angular.plot(track["x_m"], track["alpha_deg"], color=line.get_color(), label=name)
        colours[name] = str(line.get_color())
    marks = free_flight_marks(result)
    for axes in (radial, angular):
        _mark_free_flight(axes, marks, colours)
    if rod:
        rod_panels(result, ax[2:])
    case = getattr(result, "case", None)
    name = result.summary.get("case") or (case.meta.name if case is not None else "run")
    return finish(figure, title or str(name))


def rod_panels(result: SimulationResult, ax: Sequence[Axes] | None = None) -> Figure:
    """The rod's radial displacement and its angle to the flight axis
    against downrange distance, each in units fitted to its range."""
    radial, angular = panels(ax, 2, 2, 1, (6.0, 7.0), sharex=True)
    track = result.body("rod")
    x = track["x_m"].to_numpy()
    dr = track["dr_m"].to_numpy()
    alpha = track["alpha_deg"].to_numpy()
    factor, unit = display_unit(dr, "m")
    radial.plot(x, dr / factor, color="0.25", label="rod")
    radial.set_ylabel(f"rod {axis_label('dr_m', unit)}")
    factor, unit = display_unit(alpha, "deg")
    angular.plot(x, alpha / factor, color="0.25", label="rod")
    angular.set_ylabel(f"rod {axis_label('alpha_deg', unit)}")
    angular.set_xlabel(axis_label("x_m"))
    radial.set_title("the rod, at its own scale", fontsize="medium")
    for axes in (radial, angular):
        axes.grid(True, alpha=0.3)
    return figure_of(radial)


def plot_trajectory(result: SimulationResult, case_name: str, preset: str, path: Path) -> Path:
    """trajectory.png of a run."""
    return save_figure(trajectory_figure(result, f"{case_name} — preset {preset}"), path)
