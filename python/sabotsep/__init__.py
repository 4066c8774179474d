"""sabotsep: sabot-separation design tool.

The physics lives in the Rust core (``sabotsep._core``); this package holds the
case format with units, the command line, plots and reports.
"""

from __future__ import annotations

from typing import Any

from sabotsep._core import DetachedShockError as DetachedShockError
from sabotsep._core import __version__
from sabotsep.analytic import analytic
from sabotsep.case import Case, CaseError, list_cases, load_case
from sabotsep.simulation import ProblemError, simulate


def readings(case: str = "hvp_009") -> Any:
    """The readings study of a case: every open reading of the paper, its spread and
    the trends' verdicts (docs/model.md §14); see `report.readings.ReadingsStudy`."""
    from sabotsep.report.readings import readings as run

    return run(case)


__all__ = [
    "Case",
    "CaseError",
    "DetachedShockError",
    "ProblemError",
    "__version__",
    "analytic",
    "list_cases",
    "load_case",
    "readings",
    "simulate",
]
