"""Writers: everything a run used and produced, side by side in one directory,
so that any result can be rerun from its own folder. Each file is written
whole or not at all (sabotsep.files)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from sabotsep import __version__
from sabotsep.case import Case
from sabotsep.files import replacing, write_text
from sabotsep.results import SimulationResult

TRAJECTORY_CSV = "trajectory.csv"
STEPS_CSV = "steps.csv"
SUMMARY_JSON = "summary.json"
CASE_TOML = "case.toml"
TRAJECTORY_PNG = "trajectory.png"


def write_run(
    result: SimulationResult, case: Case, out_dir: str | Path, plot: bool = False
) -> dict[str, Path]:
    """Write trajectory.csv, steps.csv, summary.json, case.toml (resolved) and,
    with plot, trajectory.png. Returns the paths by file name."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    resolved = case.resolved()
    choices = resolved.run_choices()
    paths = {name: out / name for name in (TRAJECTORY_CSV, STEPS_CSV, SUMMARY_JSON, CASE_TOML)}
    with replacing(paths[TRAJECTORY_CSV]) as tmp:
        result.write_csv(tmp)
    with replacing(paths[STEPS_CSV]) as tmp:
        result.write_step_log_csv(tmp)
    header = f"# The resolved case of this run (sabotsep {__version__}): rerun it with\n"
    header += f"# sabotsep run {CASE_TOML}\n\n"
    write_text(paths[CASE_TOML], header + resolved.show_toml())
    summary = {
        **result.summary,
        "error": result.error,
        "sabotsep_version": __version__,
        # every choice as run: the preset expanded by the core
        "models": {"preset": choices["preset"], **choices["models"]}
        | {"attitude": choices["attitude"]},
        "solver": {key: choices[key] for key in ("method", "controller", "propagate")},
        "case": resolved.to_dict(),
    }
    write_text(paths[SUMMARY_JSON], json.dumps(summary, indent=2, default=_json_default) + "\n")
    if plot:
        from sabotsep.plotting import plot_trajectory

        paths[TRAJECTORY_PNG] = plot_trajectory(
            result, resolved.meta.name, resolved.models.preset, out / TRAJECTORY_PNG
        )
    return paths


def _json_default(value: Any) -> Any:
    """NumPy scalars and arrays from the core's summary."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"summary value of type {type(value).__name__} is not JSON-serialisable")
