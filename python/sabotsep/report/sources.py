"""Where the report's non-simulation numbers come from: the analytical model
(`sabotsep.analytic`) and measurement files (`sabotsep.measurements`). This is the
one place that knows their interfaces; where a package has no analytical model the
report marks those parts "not available".

No physics here: every number is the other module's.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sabotsep import measurements
from sabotsep.case import Case


@dataclass(frozen=True)
class Curve:
    """One model's displacement history of a petal against downrange distance."""

    label: str
    x_m: np.ndarray
    dr_m: np.ndarray
    alpha_deg: np.ndarray

    def at(self, x_m: float) -> tuple[float, float]:
        """(dr_m, alpha_deg) interpolated linearly at x_m, which must lie in range."""
        if not self.x_m[0] <= x_m <= self.x_m[-1]:
            raise ValueError(
                f"{self.label}: x = {x_m} m is outside the curve ({self.x_m[0]} to "
                f"{self.x_m[-1]} m)"
            )
        return float(np.interp(x_m, self.x_m, self.dr_m)), float(
            np.interp(x_m, self.x_m, self.alpha_deg)
        )


@dataclass(frozen=True)
class MeasuredPoint:
    """One measured station of one shot; NaN where a quantity was not measured."""

    x_m: float
    dr_m: float
    alpha_deg: float
    dr_sigma_m: float
    alpha_sigma_deg: float
    source: str
    shot: str
    case: str
    file: str = ""  # the measurement file's name, shown in the legend
    synthetic: bool = False  # the file says its data are synthetic, not measured

    def belongs_to(self, case_name: str) -> bool:
        """A point is a case's when its case (or, without one, its shot) names it."""
        return (self.case or self.shot) == case_name


def _module_attribute(module: str, name: str) -> Any | None:
    try:
        found = importlib.import_module(module)
    except ImportError:
        return None
    return getattr(found, name, None)


def analytic_function() -> Any | None:
    """`sabotsep.analytic` as a callable `analytic(case)`, or None when the package
    has no analytical model. Accepts either a function exported by the package or
    a module `sabotsep.analytic` holding a function `analytic`."""
    target = _module_attribute("sabotsep", "analytic")
    if target is not None and not callable(target):
        target = getattr(target, "analytic", None)
    return target if callable(target) else None


def analytic_curve(case: Case, label: str = "analytical model") -> Curve | None:
    """The analytical model's α(x), Δr(x) for a case, or None when not available."""
    model = analytic_function()
    if model is None:
        return None
    result = model(case)
    x = np.asarray(result.x_m, dtype=float)
    order = np.argsort(x)
    return Curve(
        label,
        x[order],
        np.asarray(result.dr_m, dtype=float)[order],
        np.asarray(result.alpha_deg, dtype=float)[order],
    )


@dataclass(frozen=True)
class DataFile:
    """A measurement file and the case its points belong to; without a case, each
    point belongs to the case its shot label names (docs/report.md)."""

    path: Path
    case: str | None = None

    @classmethod
    def parse(cls, text: str | Path, cases: tuple[str, ...]) -> DataFile:
        """`FILE` or `CASE=FILE`, CASE one of `cases`."""
        name, sep, rest = str(text).partition("=")
        if sep and name in cases:
            return cls(Path(rest), name)
        return cls(Path(text))

    def __str__(self) -> str:
        return f"{self.case}={self.path}" if self.case else str(self.path)


def load_measurements(data: DataFile) -> list[MeasuredPoint]:
    """Every measured point of a file, read by `sabotsep.measurements` (its
    `Measurements.frame`: shot, station, source, x_m, dr_m, dr_unc_m, alpha_deg,
    alpha_unc_deg, NaN where not measured)."""
    loaded = measurements.load_measurements(data.path)
    frame = loaded.frame
    return [
        MeasuredPoint(
            x_m=float(row["x_m"]),
            dr_m=float(row["dr_m"]),
            alpha_deg=float(row["alpha_deg"]),
            dr_sigma_m=_sigma(row["dr_unc_m"]),
            alpha_sigma_deg=_sigma(row["alpha_unc_deg"]),
            source=str(row["source"]),
            shot=str(row["shot"]),
            case=data.case or "",
            file=data.path.name,
            synthetic=loaded.synthetic,
        )
        for row in frame.to_dict("records")
    ]


def _sigma(value: float) -> float:
    """An uncertainty not given is drawn as none."""
    return float(value) if np.isfinite(value) else 0.0
