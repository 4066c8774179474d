"""sabotsep: sabot-separation design tool.

The physics lives in the Rust core (``sabotsep._core``); this package holds the
case format with units, the command line, plots and reports. The names below
are imported when first used, so that ``import sabotsep`` stays cheap.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from sabotsep._core import DetachedShockError as DetachedShockError
from sabotsep._core import __version__

if TYPE_CHECKING:
    from sabotsep.analytic import analytic
    from sabotsep.case import Case, CaseError, list_cases, load_case
    from sabotsep.simulation import ProblemError, simulate

# public name -> the module that defines it
_LAZY = {
    "analytic": "sabotsep.analytic",
    "Case": "sabotsep.case",
    "CaseError": "sabotsep.case",
    "list_cases": "sabotsep.case",
    "load_case": "sabotsep.case",
    "ProblemError": "sabotsep.simulation",
    "simulate": "sabotsep.simulation",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'sabotsep' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])


__all__ = [
    "Case",
    "CaseError",
    "DetachedShockError",
    "ProblemError",
    "__version__",
    "analytic",
    "list_cases",
    "load_case",
    "simulate",
]
