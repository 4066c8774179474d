"""The paper's analytical model (§4, eqs. 44–49) of a case.

The physics is in the core (``sabotsep._core.analytic``, docs/model.md §10);
this module resolves the case, picks the stations, and writes the table and
plot of ``sabotsep analytic``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sabotsep import _core
from sabotsep.case import Case, load_case
from sabotsep.files import replacing, save_figure

M_PER_FOOT = 0.3048  # exact
M_PER_INCH = 0.0254  # exact

AnalyticModelError = _core.AnalyticModelError


@dataclass
class AnalyticResult:
    """α(x) and r(x) of the analytical model, with its constants (SI)."""

    x_m: np.ndarray
    dr_m: np.ndarray
    alpha_deg: np.ndarray
    constants: dict[str, Any]
    truncation_error: float
    truncation_m: np.ndarray = field(repr=False)
    case_name: str | None = None

    def to_pandas(self) -> pd.DataFrame:
        return pd.DataFrame(
            {
                "x_m": self.x_m,
                "x_ft": self.x_m / M_PER_FOOT,
                "dr_m": self.dr_m,
                "dr_in": self.dr_m / M_PER_INCH,
                "alpha_deg": self.alpha_deg,
            }
        )


def _resolved(case: Case | str | Path, overrides: Mapping[str, Any] | None) -> Case:
    resolved = case if isinstance(case, Case) else load_case(case)
    if overrides:
        resolved = resolved.with_overrides(dict(overrides))
    return resolved.resolved()


def default_stations(case: Case) -> np.ndarray:
    """The run's output grid as downrange distance: x = V·k·Δt up to the end time."""
    core = case.core_dict()
    velocity = core["projectile"]["velocity"]
    dt, end = core["solver"]["output_interval"], core["solver"]["end_time"]
    steps = int(np.floor(end / dt * (1 + 1e-12)))
    return velocity * dt * np.arange(steps + 1)


def analytic(
    case: Case | str | Path,
    overrides: Mapping[str, Any] | None = None,
    stations_m: Sequence[float] | np.ndarray | None = None,
) -> AnalyticResult:
    """The analytical model of a case (a `Case`, built-in name or path) at the
    downrange stations (m; default: the case's output grid)."""
    resolved = _resolved(case, overrides)
    x = default_stations(resolved) if stations_m is None else np.asarray(stations_m, float)
    raw = _core.analytic(resolved.to_core_json(), np.ascontiguousarray(x, dtype=float))
    return AnalyticResult(
        x_m=np.asarray(raw["x_m"]),
        dr_m=np.asarray(raw["dr_m"]),
        alpha_deg=np.degrees(np.asarray(raw["alpha_rad"])),
        constants=dict(raw["constants"]),
        truncation_error=float(raw["truncation_error_m"]),
        truncation_m=np.asarray(raw["truncation_m"]),
        case_name=resolved.meta.name if resolved.meta else None,
    )


def analytic_figure(result: AnalyticResult) -> Any:
    """Radial (mm | in) and angular (deg) displacement against downrange (m | ft)."""
    from sabotsep.plotting import displacement_axes, finish

    figure, radial, angular = displacement_axes()
    radial.plot(result.x_m, result.dr_m * 1e3, color="tab:green", label="analytical model")
    angular.plot(result.x_m, result.alpha_deg, color="tab:green", label="analytical model")
    return finish(figure, f"{result.case_name} — analytical model (paper §4)")


def write_analytic(result: AnalyticResult, out_dir: Path) -> list[Path]:
    """``analytic.csv`` and ``analytic.png`` in ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    csv = out_dir / "analytic.csv"
    with replacing(csv) as tmp:
        result.to_pandas().to_csv(tmp, index=False)
    png = out_dir / "analytic.png"
    save_figure(analytic_figure(result), png, dpi=120)
    return [csv, png]
