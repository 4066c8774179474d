"""Least-squares calibration of named model parameters to measurements.

Residuals are (model − measured)/uncertainty at every measured station, radial
and angular; the model is the 6-DOF core run of the case (its preset and
model choices) with the parameters set. Parameter covariance from the
Jacobian at the solution: C = s² (JᵀJ)⁻¹, s² = Σr²/(N − p) (docs/model.md §10.6).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sabotsep.case import Case, load_case
from sabotsep.compare import errors, interpolate, model_curve
from sabotsep.files import write_text
from sabotsep.measurements import Measurements
from sabotsep.units import ureg

# A relative finite-difference step well above the integrator's output noise.
DIFF_STEP = 0.02


class CalibrationError(ValueError):
    """A calibration that cannot be set up or carried out."""


@dataclass
class Parameter:
    name: str
    path: str
    initial: float
    unit: str  # "" for a plain number


def parameter_path(name: str) -> str:
    """``pulse_factor`` → ``models.pulse_factor``; a dotted path is kept."""
    return name if "." in name else f"models.{name}"


def _lookup(case: Case, path: str) -> Any:
    node: Any = case.resolved().to_dict()
    # a model factor left to the preset has the value the core gives it
    node["models"] = case.run_choices()["models"] | node["models"]
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            raise CalibrationError(f"case has no field {path!r} to fit")
        node = node[part]
    return node


def make_parameter(case: Case, name: str) -> Parameter:
    path = parameter_path(name)
    value = _lookup(case, path)
    if isinstance(value, bool):
        raise CalibrationError(f"{path} = {value!r}: expected a number to fit")
    if isinstance(value, int | float):
        return Parameter(name, path, float(value), "")
    if isinstance(value, str):
        try:
            q = ureg.Quantity(value)
        except Exception:
            raise CalibrationError(f"{path} = {value!r}: expected a number to fit") from None
        return Parameter(name, path, float(q.magnitude), f"{q.units:~}")
    raise CalibrationError(f"{path} = {value!r}: expected a number to fit")


def _override(p: Parameter, value: float) -> Any:
    return f"{value!r} {p.unit}" if p.unit else float(value)


def _weights(data: Measurements) -> tuple[np.ndarray, np.ndarray]:
    f = data.frame
    for col, unc in (("dr_m", "dr_unc_m"), ("alpha_deg", "alpha_unc_deg")):
        missing = f[col].notna() & ~(f[unc] > 0)
        if missing.any():
            row = int(np.flatnonzero(missing.to_numpy())[0])
            raise CalibrationError(
                f"{data.path}: station {row + 1} has {col.split('_')[0]} but no uncertainty: "
                "calibration weights each point by its uncertainty"
            )
    return f["dr_unc_m"].to_numpy(), f["alpha_unc_deg"].to_numpy()


@dataclass
class Calibration:
    case: Case
    calibrated: Case
    parameters: list[Parameter]
    values: np.ndarray
    uncertainties: np.ndarray
    covariance: np.ndarray
    chi2: float
    dof: int
    before: dict[str, Any]
    after: dict[str, Any]
    n_evaluations: int
    message: str

    def to_dict(self) -> dict[str, Any]:
        sigma = self.uncertainties
        corr = self.covariance / np.outer(sigma, sigma) if np.all(sigma > 0) else self.covariance
        return {
            "case": self.case.meta.name if self.case.meta else None,
            "parameters": [
                {
                    "name": p.name,
                    "path": p.path,
                    "unit": p.unit,
                    "initial": p.initial,
                    "value": float(v),
                    "uncertainty": float(s),
                }
                for p, v, s in zip(self.parameters, self.values, sigma, strict=True)
            ],
            "covariance": self.covariance.tolist(),
            "correlation": corr.tolist(),
            "chi2": self.chi2,
            "dof": self.dof,
            "reduced_chi2": self.chi2 / self.dof if self.dof > 0 else math.nan,
            "before": self.before,
            "after": self.after,
            "n_evaluations": self.n_evaluations,
            "message": self.message,
        }


def calibrate(case: Case | str | Path, data: Measurements, fit: Sequence[str]) -> Calibration:
    """Fit the named parameters (see `parameter_path`) to the measurements."""
    from scipy.optimize import least_squares

    base = case if isinstance(case, Case) else load_case(case)
    if not fit:
        raise CalibrationError("name at least one parameter to fit")
    params = [make_parameter(base, n) for n in fit]
    dr_unc, alpha_unc = _weights(data)
    f = data.frame
    use_dr, use_alpha = f["dr_m"].notna().to_numpy(), f["alpha_deg"].notna().to_numpy()
    n_points = int(use_dr.sum() + use_alpha.sum())
    if n_points <= len(params):
        raise CalibrationError(
            f"{n_points} measured values cannot determine {len(params)} parameters"
        )
    preset = base.resolved().models.preset
    evaluations = 0

    def curve(values: np.ndarray) -> Any:
        overrides = {p.path: _override(p, v) for p, v in zip(params, values, strict=True)}
        return model_curve(base, preset, overrides)

    def residuals(values: np.ndarray) -> np.ndarray:
        nonlocal evaluations
        evaluations += 1
        at = interpolate(curve(values), data)
        r_dr = (at["dr_m"].to_numpy() - f["dr_m"].to_numpy()) / dr_unc
        r_alpha = (at["alpha_deg"].to_numpy() - f["alpha_deg"].to_numpy()) / alpha_unc
        r = np.concatenate([r_dr[use_dr], r_alpha[use_alpha]])
        if not np.all(np.isfinite(r)):
            raise CalibrationError(
                "the model does not reach every measured station (extend solver.end_time)"
            )
        return r

    x0 = np.array([p.initial for p in params])
    lower = np.array([0.0 if p.path.endswith("_factor") else -np.inf for p in params])
    sol = least_squares(residuals, x0, bounds=(lower, np.inf), diff_step=DIFF_STEP, x_scale="jac")
    jac = sol.jac
    dof = n_points - len(params)
    chi2 = float(np.sum(sol.fun**2))
    s2 = chi2 / dof
    try:
        cov = s2 * np.linalg.inv(jac.T @ jac)
    except np.linalg.LinAlgError:
        raise CalibrationError(
            "the Jacobian is singular: the data do not constrain "
            + ", ".join(p.name for p in params)
        ) from None
    calibrated = base.with_overrides(
        {p.path: _override(p, v) for p, v in zip(params, sol.x, strict=True)}
    )
    return Calibration(
        case=base,
        calibrated=calibrated,
        parameters=params,
        values=sol.x,
        uncertainties=np.sqrt(np.diag(cov)),
        covariance=cov,
        chi2=chi2,
        dof=dof,
        before=errors(curve(x0), data),
        after=errors(curve(sol.x), data),
        n_evaluations=evaluations,
        message=str(sol.message),
    )


def _finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


def write_calibration(cal: Calibration, out_dir: Path) -> list[Path]:
    """calibration.json and <case>_calibrated.toml in ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    js = out_dir / "calibration.json"
    write_text(js, json.dumps(_finite(cal.to_dict()), indent=2) + "\n")
    name = cal.case.meta.name if cal.case.meta else "case"
    toml = out_dir / f"{name}_calibrated.toml"
    header = "".join(
        f"# calibrated {p.path} = {v:.6g} ± {s:.2g}\n"
        for p, v, s in zip(cal.parameters, cal.values, cal.uncertainties, strict=True)
    )
    write_text(toml, header + cal.calibrated.to_toml())
    return [js, toml]
