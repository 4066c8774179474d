"""sabotsep: sabot-separation design tool.

The physics lives in the Rust core (``sabotsep._core``); this package holds the
case format with units, the command line, plots and reports. The names below
are imported when first used, so that ``import sabotsep`` stays cheap.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import types
from typing import TYPE_CHECKING, Any

from sabotsep._core import DetachedShockError as DetachedShockError
from sabotsep._core import __version__

if TYPE_CHECKING:
    from sabotsep.analytic import analytic
    from sabotsep.case import Case, CaseError, list_cases, load_case
    from sabotsep.report.readings import readings
    from sabotsep.simulation import ProblemError, simulate
    from sabotsep.study.api import montecarlo, sweep
    from sabotsep.study.paths import StudyError
    from sabotsep.study.result import StudyFailed, StudyResult

# public name -> the module that defines it
_LAZY = {
    "analytic": "sabotsep.analytic",
    "Case": "sabotsep.case",
    "CaseError": "sabotsep.case",
    "list_cases": "sabotsep.case",
    "load_case": "sabotsep.case",
    "ProblemError": "sabotsep.simulation",
    "simulate": "sabotsep.simulation",
    "readings": "sabotsep.report.readings",
    "sweep": "sabotsep.study.api",
    "montecarlo": "sabotsep.study.api",
    "StudyError": "sabotsep.study.paths",
    "StudyFailed": "sabotsep.study.result",
    "StudyResult": "sabotsep.study.result",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        # A submodule not imported yet (`sabotsep.case.load_case`), as when
        # the package imported its submodules eagerly.
        if importlib.util.find_spec(f"sabotsep.{name}") is not None:
            return importlib.import_module(f"sabotsep.{name}")
        raise AttributeError(f"module 'sabotsep' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    if name != "analytic":  # (kept by _Package)
        globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])


class _Package(types.ModuleType):
    """`sabotsep.analytic` is the function, though a submodule of the same
    name exists: importing a submodule sets it as the package's attribute,
    which this data descriptor (found before the instance's dict) keeps off."""

    @property
    def analytic(self) -> Any:
        return _SET.get("analytic") or __getattr__("analytic")

    @analytic.setter
    def analytic(self, value: Any) -> None:
        if not (isinstance(value, types.ModuleType) and value.__name__ == "sabotsep.analytic"):
            _SET["analytic"] = value  # set by a user (or a test), not by the import


_SET: dict[str, Any] = {}


sys.modules[__name__].__class__ = _Package


__all__ = [
    "Case",
    "CaseError",
    "DetachedShockError",
    "ProblemError",
    "StudyError",
    "StudyFailed",
    "StudyResult",
    "__version__",
    "analytic",
    "list_cases",
    "load_case",
    "montecarlo",
    "readings",
    "simulate",
    "sweep",
]
