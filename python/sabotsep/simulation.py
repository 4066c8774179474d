"""Run a case through the core and gather what it returns.

The physics is all in the core (``sabotsep._core.simulate``), and so is the
run's summary (core `sim::summary`, docs/model.md §7.5.1); this module only
takes the case's SI problem (`Case.core_problem`) to the core and adds what
only this layer knows: the case's name, the wall time, the mass check.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from sabotsep import _core
from sabotsep.case import Case, load_case
from sabotsep.results import SimulationResult

ProblemError = _core.ProblemError


def _case_from(case: Case | str | Path, overrides: Mapping[str, Any] | None) -> Case:
    if isinstance(case, Case):
        return (case.with_overrides(dict(overrides)) if overrides else case).resolved()
    return load_case(case, overrides).resolved()


def summarise(raw: Mapping[str, Any], case: Case, seconds: float) -> dict[str, Any]:
    """The summary written next to a run's results: the core's summary of
    the run, with the case's name and the wall time."""
    return {"case": case.meta.name if case.meta else None, **raw["summary"], "run_time_s": seconds}


def simulate(
    case: Case | str | Path, overrides: Mapping[str, Any] | None = None
) -> SimulationResult:
    """Simulate a case (a `Case`, a built-in name or a path to a case file).

    ``overrides`` maps dotted case paths to values, as ``--set`` does on the
    command line: ``{"freestream.pressure": "430 torr"}``; for a name or a
    path they are applied before the file is validated.
    """
    resolved = _case_from(case, overrides)
    problem = resolved.to_core_json()
    start = time.perf_counter()
    raw = _core.simulate(problem)
    seconds = time.perf_counter() - start
    data = dict(raw)
    data["summary"] = summarise(raw, resolved, seconds)
    check = _core.mass_check(problem)
    if check is not None:
        # Relative differences, given against computed from the geometry.
        data["summary"]["mass_properties_check"] = check
    result = SimulationResult.from_core(data)
    result.case = resolved
    return result
