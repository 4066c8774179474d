"""Studies: design sweeps and Monte Carlo discard studies over the core's batch
runner, from the local thread pool to a Dask cluster (docs/study.md).

The names below are imported when first used, so that a light module of the
package (`sabotsep.study.defaults`, read by the command line's options) does
not load the study's libraries (pandas, pyarrow)."""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from sabotsep.study.designs import Axis, grid_design, lhs_design, parse_vary
    from sabotsep.study.montecarlo import (
        Perturbation,
        default_perturbations,
        load_perturbations,
    )
    from sabotsep.study.paths import CasePatcher, StudyError
    from sabotsep.study.run import Study, run_study

# public name -> the module that defines it
_LAZY = {
    "Axis": "sabotsep.study.designs",
    "grid_design": "sabotsep.study.designs",
    "lhs_design": "sabotsep.study.designs",
    "parse_vary": "sabotsep.study.designs",
    "Perturbation": "sabotsep.study.montecarlo",
    "default_perturbations": "sabotsep.study.montecarlo",
    "load_perturbations": "sabotsep.study.montecarlo",
    "CasePatcher": "sabotsep.study.paths",
    "StudyError": "sabotsep.study.paths",
    "Study": "sabotsep.study.run",
    "run_study": "sabotsep.study.run",
}

__all__ = [
    "Axis",
    "CasePatcher",
    "Perturbation",
    "Study",
    "StudyError",
    "default_perturbations",
    "grid_design",
    "lhs_design",
    "load_perturbations",
    "parse_vary",
    "run_study",
]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'sabotsep.study' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
