"""Models against measurements (the paper's Figs. 10–13): each model's radial
and angular displacement interpolated at the measured stations, and per model
the RMS error, the largest error and the bias (model − measured).

The models: ``modified`` and ``original`` run the 6-DOF core with that
preset (the case's explicit model fields are kept); ``analytic`` is the
paper's §4 model (sabotsep.analytic).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sabotsep.analytic import analytic
from sabotsep.case import Case, load_case
from sabotsep.files import replacing, write_text
from sabotsep.measurements import Measurements

MODELS = ("modified", "original", "analytic")
STYLE = {"modified": "tab:blue", "original": "tab:orange", "analytic": "tab:green"}


class CompareError(ValueError):
    """A comparison that cannot be made as asked."""


class PointsOutside(CompareError):
    """Measured points beyond a model's run (refused unless dropped)."""


def _case(case: Case | str | Path) -> Case:
    return case if isinstance(case, Case) else load_case(case)


def parse_models(text: str | Sequence[str]) -> list[str]:
    names = [m.strip() for m in text.split(",")] if isinstance(text, str) else list(text)
    names = [m for m in names if m]
    for m in names:
        if m not in MODELS:
            raise CompareError(f"unknown model {m!r}: expected some of {', '.join(MODELS)}")
    if not names:
        raise CompareError(f"no model named: expected some of {', '.join(MODELS)}")
    return names


def model_curve(case: Case | str | Path, model: str, overrides: dict | None = None) -> pd.DataFrame:
    """x_m, dr_m, alpha_deg of the first petal for one model."""
    from sabotsep.simulation import simulate  # late: tests may stand in a fake core

    base = _case(case)
    if overrides:
        base = base.with_overrides(overrides)
    if model == "analytic":
        return analytic(base).to_pandas()[["x_m", "dr_m", "alpha_deg"]]
    if model not in MODELS:
        raise CompareError(f"unknown model {model!r}: expected one of {', '.join(MODELS)}")
    result = simulate(base, {"models.preset": model})
    if result.error is not None:
        raise CompareError(f"model {model!r}: the simulation failed: {result.error}")
    track = result.body(result.bodies[0])
    return track[["x_m", "dr_m", "alpha_deg"]].reset_index(drop=True)


def _at(curve: pd.DataFrame, column: str, x: np.ndarray) -> np.ndarray:
    xs, ys = curve["x_m"].to_numpy(), curve[column].to_numpy()
    order = np.argsort(xs, kind="stable")
    xs, ys = xs[order], ys[order]
    inside = (x >= xs[0]) & (x <= xs[-1])
    return np.where(inside, np.interp(x, xs, ys), np.nan)


def interpolate(curve: pd.DataFrame, data: Measurements) -> pd.DataFrame:
    """The model at the measured stations: dr_m and alpha_deg (NaN outside its range)."""
    x = data.frame["x_m"].to_numpy()
    return pd.DataFrame(
        {"x_m": x, "dr_m": _at(curve, "dr_m", x), "alpha_deg": _at(curve, "alpha_deg", x)}
    )


def _stats(error: np.ndarray, scale: float) -> dict[str, float | int]:
    e = error[np.isfinite(error)] * scale
    if e.size == 0:
        return {"n": 0, "rms": float("nan"), "max_abs": float("nan"), "bias": float("nan")}
    return {
        "n": int(e.size),
        "rms": float(np.sqrt(np.mean(e**2))),
        "max_abs": float(np.max(np.abs(e))),
        "bias": float(np.mean(e)),
    }


def errors(curve: pd.DataFrame, data: Measurements) -> dict[str, dict[str, Any]]:
    """Model − measured at the stations: radial in mm, angular in deg."""
    at = interpolate(curve, data)
    f = data.frame
    dr = _stats(at["dr_m"].to_numpy() - f["dr_m"].to_numpy(), 1e3)
    alpha = _stats(at["alpha_deg"].to_numpy() - f["alpha_deg"].to_numpy(), 1.0)
    return {"dr": {**dr, "unit": "mm"}, "alpha": {**alpha, "unit": "deg"}}


@dataclass
class Comparison:
    case_name: str
    data: Measurements
    curves: dict[str, pd.DataFrame]
    metrics: dict[str, dict[str, dict[str, Any]]]
    dropped: list[str] = field(default_factory=list)  # one line per point left out

    def table(self) -> pd.DataFrame:
        rows = []
        for model, by_quantity in self.metrics.items():
            for quantity, s in by_quantity.items():
                rows.append({"model": model, "quantity": quantity, **s})
        return pd.DataFrame(
            rows, columns=["model", "quantity", "unit", "n", "rms", "max_abs", "bias"]
        )


def outside(curves: dict[str, pd.DataFrame], data: Measurements) -> list[str]:
    """One line per measured point beyond the x range of some model's run."""
    lines = []
    f = data.frame
    for model, curve in curves.items():
        low, high = float(curve["x_m"].min()), float(curve["x_m"].max())
        for i in np.flatnonzero((f["x_m"] < low) | (f["x_m"] > high)):
            label = "/".join(str(f[k].iloc[i]) for k in ("shot", "station") if f[k].iloc[i])
            lines.append(
                f"point {label or i + 1} at x = {f['x_m'].iloc[i]:.4g} m is outside the "
                f"{model} run (x = {low:.4g} to {high:.4g} m)"
            )
    return lines


def compare(
    case: Case | str | Path,
    data: Measurements,
    models: Sequence[str] = MODELS,
    drop_outside: bool = False,
) -> Comparison:
    """The models at the measured points. A point beyond a model's run is an
    error (PointsOutside, naming each) unless `drop_outside` leaves it out
    of every model's statistics (then listed in `dropped`)."""
    base = _case(case)
    curves = {m: model_curve(base, m) for m in parse_models(models)}
    beyond = outside(curves, data)
    if beyond and not drop_outside:
        more = f" (and {len(beyond) - 5} more)" if len(beyond) > 5 else ""
        raise PointsOutside(
            f"{data.path or 'the measurements'}: {'; '.join(beyond[:5])}{more}; "
            "extend the run (solver.end_time or end_distance) or pass --drop-outside"
        )
    if beyond:
        f = data.frame
        keep = np.ones(len(f), bool)
        for curve in curves.values():
            keep &= (f["x_m"] >= curve["x_m"].min()) & (f["x_m"] <= curve["x_m"].max())
        if not keep.any():
            raise PointsOutside(f"{data.path}: every measured point is outside the runs")
        data = Measurements(frame=f[keep].reset_index(drop=True), path=data.path)
    metrics = {m: errors(c, data) for m, c in curves.items()}
    name = base.meta.name if base.meta else "case"
    return Comparison(case_name=name, data=data, curves=curves, metrics=metrics, dropped=beyond)


def comparison_figure(cmp: Comparison) -> Any:
    from sabotsep.plotting import displacement_axes

    figure, radial, angular = displacement_axes(height=7.5)
    for model, curve in cmp.curves.items():
        colour = STYLE.get(model)
        radial.plot(curve["x_m"], curve["dr_m"] * 1e3, color=colour, label=f"{model}")
        angular.plot(curve["x_m"], curve["alpha_deg"], color=colour, label=f"{model}")
    f = cmp.data.frame
    markers = {"xray": "o", "witness_plate": "s"}
    for source, group in f.groupby("source", sort=True):
        what = "synthetic data" if cmp.data.synthetic else "measured"
        label = f"{what} ({source})" if source else what
        marker = markers.get(str(source), "D")
        ok = group["dr_m"].notna()
        if ok.any():
            radial.errorbar(
                group["x_m"][ok],
                group["dr_m"][ok] * 1e3,
                yerr=group["dr_unc_m"][ok] * 1e3,
                fmt=marker,
                color="black",
                ms=4,
                capsize=3,
                label=label,
            )
        ok = group["alpha_deg"].notna()
        if ok.any():
            angular.errorbar(
                group["x_m"][ok],
                group["alpha_deg"][ok],
                yerr=group["alpha_unc_deg"][ok],
                fmt=marker,
                color="black",
                ms=4,
                capsize=3,
                label=label,
            )
    xmax = max(float(f["x_m"].max()) * 1.1, 1e-3)
    for axes in (radial, angular):
        axes.set_xlim(0.0, xmax)
        axes.legend(loc="upper left", fontsize="small")
    radial.set_ylim(bottom=0.0, top=_top(cmp, "dr_m", 1e3, xmax))
    angular.set_ylim(bottom=0.0, top=_top(cmp, "alpha_deg", 1.0, xmax))
    against = "synthetic data" if cmp.data.synthetic else "measurements"
    figure.suptitle(f"{cmp.case_name}: models against {against}")
    return figure


def _top(cmp: Comparison, column: str, scale: float, xmax: float) -> float:
    values = [float(np.nanmax(cmp.data.frame[column].to_numpy() * scale, initial=0.0))]
    for curve in cmp.curves.values():
        inside = curve[curve["x_m"] <= xmax][column].to_numpy() * scale
        values.append(float(np.nanmax(inside, initial=0.0)))
    return 1.1 * max(values) if max(values) > 0 else 1.0


def write_comparison(cmp: Comparison, out_dir: Path) -> list[Path]:
    """compare.png, compare.json and compare.csv in ``out_dir``."""
    from sabotsep.plotting import save_figure

    out_dir.mkdir(parents=True, exist_ok=True)
    png, js, csv = out_dir / "compare.png", out_dir / "compare.json", out_dir / "compare.csv"
    save_figure(comparison_figure(cmp), png)
    payload = {
        "case": cmp.case_name,
        "data": cmp.data.path,
        "models": _finite(cmp.metrics),
        "dropped": cmp.dropped,
    }
    write_text(js, json.dumps(payload, indent=2) + "\n")
    with replacing(csv) as tmp:
        cmp.table().to_csv(tmp, index=False)
    return [png, js, csv]


def _finite(value: Any) -> Any:
    """NaN (no points) as JSON null."""
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    return value
