"""Case fields by path, and problems with some of them changed.

A study changes a few fields of one case many times. A numeric field is
patched into the case's SI problem (`sabotsep.problem.CaseProblem.patched`:
its value converted, checked against the field's range, the derived
quantities assembled again); any other field (a model choice, a side face)
goes through `Case.with_overrides`. Both build the problem through the one
mapping of `sabotsep.problem`.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

from sabotsep.case import Case, CaseError, CaseWarning, warn_held_freestream
from sabotsep.problem import CaseProblem, ProblemPatchError
from sabotsep.units import Value, to_si, unit_symbol

# The spelling of the scoop lists, accepted as well.
ALIASES = {"petal.scoop.angles": "petal.scoop_angles", "petal.scoop.radii": "petal.scoop_radii"}

_INDEX = re.compile(r"^(.*?)\[(\d+)\]$")


class StudyError(ValueError):
    """A study definition that cannot be run: names the item, the value and what was expected."""


def canonical(path: str) -> str:
    path = path.strip()
    for alias, name in ALIASES.items():
        if path == alias or path.startswith(alias + "["):
            return name + path[len(alias) :]
    return path


def split_index(path: str) -> tuple[str, int | None]:
    match = _INDEX.match(path)
    return (match.group(1), int(match.group(2))) if match else (path, None)


def case_value(case: Case, path: str) -> Any:
    """The value of a field of the case (a `units.Value` or a plain value)."""
    node: Any = case
    for part in re.findall(r"[A-Za-z_][A-Za-z0-9_]*|\[\d+\]", path):
        try:
            node = node[int(part[1:-1])] if part.startswith("[") else getattr(node, part)
        except (AttributeError, IndexError, TypeError):
            raise StudyError(f"{path}: no such field in case {case.meta.name!r}") from None
        if node is None:
            raise StudyError(f"{path}: not set in case {case.meta.name!r}; set it in the case")
    return node


class CasePatcher:
    """Core problems of one case with some fields changed.

    Values are plain numbers in the unit of the case's own value of the field
    (`unit_of`): degrees for an angle given in degrees, torr for a pressure
    given in torr.
    """

    def __init__(self, case: Case) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", CaseWarning)
            self.case = case.resolved()
            self.base = self.case.core_problem
        self._units: dict[str, str] = {}
        # (scale, offset) from a value in `unit_of(path)` to SI, per field
        self._to_si: dict[str, tuple[float, float]] = {}
        self._plans: dict[str, tuple[tuple[str, int | None], bool]] = {}

    def unit_of(self, path: str) -> str:
        path = canonical(path)
        if path not in self._units:
            value = case_value(self.case, path)
            if isinstance(value, Value):
                self._units[path] = unit_symbol(value)
            elif isinstance(value, int | float) and not isinstance(value, bool):
                self._units[path] = ""
            else:
                raise StudyError(f"{path} = {value!r}: expected a numeric field to vary")
        return self._units[path]

    def nominal(self, path: str) -> float:
        """The case's value of the field, in `unit_of(path)`."""
        value = case_value(self.case, canonical(path))
        return value.magnitude if isinstance(value, Value) else float(value)

    def quantity(self, path: str, value: float) -> Any:
        unit = self.unit_of(path)
        return Value(value, unit) if unit else value

    def is_patched(self, path: str) -> bool:
        """True when the field is patched into the SI problem (a numeric field),
        False when it goes through `Case.with_overrides`."""
        field, _ = split_index(canonical(path))
        return self.base.patchable(field)

    def si_value(self, path: str, value: float) -> float:
        """The value (in `unit_of(path)`) in SI: affine in the value, the two
        coefficients from the unit registry once per field."""
        if path not in self._to_si:
            field, _ = split_index(canonical(path))
            check = self.base.checks[field]
            unit = self.unit_of(path)
            if not unit:
                self._to_si[path] = (1.0, 0.0)
            else:
                kind = getattr(check, "kind", None)
                zero = to_si(Value(0.0, unit), kind) if kind else 0.0
                one = to_si(Value(1.0, unit), kind) if kind else 1.0
                self._to_si[path] = (one - zero, zero)
        scale, offset = self._to_si[path]
        return offset + scale * float(value)

    def validate(self, rows: Sequence[Mapping[str, float]]) -> None:
        """Put each varied field's least and greatest value through the case's
        whole validation once (each run re-checks only its fields' ranges);
        cross-field limits between two varied fields are the core's checks."""
        paths = dict.fromkeys(p for row in rows for p in row)
        for path in paths:
            values = [row[path] for row in rows if path in row]
            for value in {min(values), max(values)}:
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", CaseWarning)
                        self.case.with_overrides(
                            {canonical(path): _as_text(self.quantity(path, value))}
                        )
                except CaseError as err:
                    raise StudyError(f"{path} = {value:g} {self.unit_of(path)}: {err}") from None
        warn_held_freestream(self.case.freestream, map(canonical, paths))  # once per study

    def _plan(self, path: str) -> tuple[tuple[str, int | None], bool]:
        """(field, list index) of a study path, and whether it is patched;
        worked out once per path (a study asks for every run)."""
        plan = self._plans.get(path)
        if plan is None:
            plan = self._plans[path] = (split_index(canonical(path)), self.is_patched(path))
        return plan

    def _split(
        self, values: Mapping[str, float]
    ) -> tuple[CaseProblem, dict[tuple[str, int | None], float]]:
        """The problem to patch (the case's own, or one with the non-numeric
        fields overridden) and the SI changes to patch into it."""
        changes, slow = {}, {}
        for path, value in values.items():
            where, patched = self._plan(path)
            if patched:
                changes[where] = self.si_value(path, value)
            else:
                slow[path] = value
        if not slow:
            return self.base, changes
        overrides = {canonical(p): _as_text(self.quantity(p, v)) for p, v in slow.items()}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", CaseWarning)
                return self.case.with_overrides(overrides).core_problem, changes
        except CaseError as err:
            raise StudyError(str(err)) from None

    def problem(self, values: Mapping[str, float]) -> dict[str, Any]:
        """The core problem (SI dict) with the fields set to the values."""
        base, changes = self._split(values)
        try:
            return base.patched(changes)
        except ProblemPatchError as err:
            raise StudyError(str(err)) from None

    def problem_json(self, values: Mapping[str, float]) -> str:
        """`problem` as the core's JSON."""
        base, changes = self._split(values)
        try:
            return base.patched_json(changes)
        except ProblemPatchError as err:
            raise StudyError(str(err)) from None


def _as_text(value: Any) -> Any:
    return f"{value.magnitude!r} {value.unit}" if isinstance(value, Value) else value
