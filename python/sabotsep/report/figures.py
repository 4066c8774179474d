"""The report's figures, drawn from the study's curves. Computes nothing.

Each figure carries one message; displacement is in mm with inches on the right,
downrange distance in m with feet on top, angles in degrees. Figures are built
without pyplot (sabotsep.plotting): each function takes ``ax=`` and returns
the figure; the `*_png` writers save them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from sabotsep.plotting import (
    add_feet_axis,
    add_inch_axis,
    axis_label,
    figure_of,
    new_figure,
    save_figure,
)
from sabotsep.report.paper import Comparison, Figure9, Study
from sabotsep.report.sources import Curve, MeasuredPoint

DPI = 110
SIZE = (7.0, 4.6)

# Figure 9: six overlapping curves, told apart by style as well as colour.
SCHEME_STYLES: dict[str, dict[str, Any]] = {
    "old_rkf56": {"color": "black", "linestyle": "-", "linewidth": 3.0, "alpha": 0.35},
    "new_rkf23": {"color": "tab:blue", "linestyle": "--"},
    "new_rkf56": {"color": "tab:orange", "linestyle": "-."},
    "new_rkf67": {"color": "tab:green", "linestyle": ":"},
    "new_rkf78": {"color": "tab:red", "linestyle": (0, (5, 2, 1, 2))},
    "new_rkf89": {"color": "tab:purple", "linestyle": (0, (1, 3))},
}
MODEL_STYLES: dict[str, dict[str, Any]] = {
    "modified code": {"color": "tab:blue", "linestyle": "-"},
    "original code": {"color": "tab:red", "linestyle": "--"},
    "analytical model": {"color": "tab:green", "linestyle": "-."},
}


def _axes(quantity: str, ax: Axes | None) -> Axes:
    """Downrange distance (m, ft on top) and the quantity's axis."""
    axes = ax if ax is not None else new_figure(SIZE).subplots()
    axes.set_xlabel(axis_label("x_m"))
    add_feet_axis(axes)
    if quantity == "radial":
        axes.set_ylabel(axis_label("dr_m", "mm"))
        add_inch_axis(axes)
    else:
        axes.set_ylabel(axis_label("alpha_deg"))
    axes.grid(True, alpha=0.3)
    return axes


def _values(curve: Curve, quantity: str) -> np.ndarray:
    return curve.dr_m * 1e3 if quantity == "radial" else curve.alpha_deg


def _titled(axes: Axes, title: str) -> Figure:
    axes.set_title(title, fontsize="medium")
    axes.legend(loc="upper left", fontsize="small")
    return figure_of(axes)


def figure9_panel(fig9: Figure9, quantity: str, ax: Axes | None = None) -> Figure:
    """Figure 9a/9b: one displacement of HVP_009 by integration scheme."""
    axes = _axes(quantity, ax)
    for scheme, run in fig9.runs:
        curve = run.curve
        label = f"{scheme.label} ({scheme.method}, {run.steps} steps)"
        axes.plot(curve.x_m, _values(curve, quantity), label=label, **SCHEME_STYLES[scheme.key])
    spread = (
        f"{1e3 * fig9.spread_dr_m:.2g} mm"
        if quantity == "radial"
        else f"{fig9.spread_alpha_deg:.2g}°"
    )
    panel, what = ("a", "radial") if quantity == "radial" else ("b", "angular")
    title = (
        f"Figure 9{panel}: HVP_009, 380 torr — {what} displacement by scheme\n"
        f"(largest difference between any two schemes: {spread})"
    )
    return _titled(axes, title)


def figure9_steps(fig9: Figure9, ax: Axes | None = None) -> Figure:
    """Steps taken by each scheme here and in the paper."""
    labels = [f"{s.label}\n({s.method})" for s, _ in fig9.runs]
    accepted = [r.steps for _, r in fig9.runs]
    rejected = [r.rejected for _, r in fig9.runs]
    paper = [s.paper_steps for s, _ in fig9.runs]
    y = np.arange(len(labels))
    axes = ax if ax is not None else new_figure((7.0, 4.6)).subplots()
    axes.barh(
        y - 0.2, accepted, height=0.4, color="tab:blue", label="this implementation: accepted"
    )
    axes.barh(
        y - 0.2,
        rejected,
        left=accepted,
        height=0.4,
        color="tab:blue",
        alpha=0.4,
        label="this implementation: rejected",
    )
    axes.barh(y + 0.2, paper, height=0.4, color="tab:gray", label="paper (time steps)")
    axes.set_yticks(y, labels, fontsize="small")
    axes.invert_yaxis()
    axes.set_xlabel("time steps to the end of the run")
    axes.grid(True, axis="x", alpha=0.3)
    axes.set_title("Figure 9: steps taken by each scheme, here and in the paper", fontsize="medium")
    for row, (done, redone, printed) in enumerate(zip(accepted, rejected, paper, strict=True)):
        axes.annotate(
            f"{done} + {redone}",
            (done + redone, row - 0.2),
            xytext=(3, 0),
            textcoords="offset points",
            va="center",
            fontsize="x-small",
        )
        axes.annotate(
            str(printed),
            (printed, row + 0.2),
            xytext=(3, 0),
            textcoords="offset points",
            va="center",
            fontsize="x-small",
        )
    axes.set_xlim(
        0, 1.12 * max(max(paper), max(a + r for a, r in zip(accepted, rejected, strict=True)))
    )
    axes.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize="small")
    return figure_of(axes)


def data_label(points: list[MeasuredPoint]) -> str:
    """'measured (file.csv)', or 'synthetic data (file.csv)' when the file
    says it is synthetic."""
    files = ", ".join(dict.fromkeys(p.file for p in points if p.file))
    what = "synthetic data" if all(p.synthetic for p in points) else "measured"
    return f"{what} ({files})" if files else what


def comparison_panel(c: Comparison, quantity: str, ax: Axes | None = None) -> Figure:
    """Figures 10–13 a/b: one displacement of a shot by model, with its data."""
    axes = _axes(quantity, ax)
    for curve in c.curves:
        axes.plot(
            curve.x_m, _values(curve, quantity), label=curve.label, **MODEL_STYLES[curve.label]
        )
    points = [p for p in c.measured if np.isfinite(p.dr_m if quantity == "radial" else p.alpha_deg)]
    if points:
        x = [p.x_m for p in points]
        if quantity == "radial":
            y = [1e3 * p.dr_m for p in points]
            err = [1e3 * p.dr_sigma_m for p in points]
        else:
            y = [p.alpha_deg for p in points]
            err = [p.alpha_sigma_deg for p in points]
        axes.errorbar(
            x, y, yerr=err, fmt="ko", markersize=5, capsize=3, label=data_label(points), zorder=5
        )
    panel = "a" if quantity == "radial" else "b"
    what = "radial" if quantity == "radial" else "angular"
    title = f"Figure {c.shot.figure}{panel}: {c.shot.name} — {what} displacement by model"
    return _titled(axes, title)


def draw_all(study: Study, out_dir: Path) -> dict[str, Path]:
    """Every figure of the report, as PNG files in out_dir, by key."""
    out_dir.mkdir(parents=True, exist_ok=True)
    figures = {
        "figure9a": (figure9_panel(study.figure9, "radial"), "figure9a_radial.png"),
        "figure9b": (figure9_panel(study.figure9, "angular"), "figure9b_angular.png"),
        "figure9c": (figure9_steps(study.figure9), "figure9c_steps.png"),
    }
    for c in study.comparisons:
        n = c.shot.figure
        figures[f"figure{n}a"] = (comparison_panel(c, "radial"), f"figure{n}a_radial.png")
        figures[f"figure{n}b"] = (comparison_panel(c, "angular"), f"figure{n}b_angular.png")
    return {key: save_figure(fig, out_dir / name, DPI) for key, (fig, name) in figures.items()}
