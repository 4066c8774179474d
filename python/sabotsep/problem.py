"""The one mapping from a validated case to the SI problem the core reads.

A resolved case is converted once into its SI inputs (one float, list or
None per numeric field, keyed by the field's dotted path) and the problem is
assembled from those: the freestream quantities that are derived (by the
core's perfect-gas relations, docs/model.md §8.2–8.3), the run length, the JSON layout of
docs/case.md. A study changes a few fields many times: `CaseProblem.patched`
replaces their SI inputs, re-checks each against the field's own range in
the case schema, and assembles again, so a derived quantity follows the
field it derives from without a second mapping. The cross-field rules are
the core's (`Problem::from_spec` checks every problem it is given).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from sabotsep.case import Case


# ------------------------------------------------------------ field kinds


@dataclass(frozen=True)
class QuantityKind:
    """Marks a case field as a quantity of `kind` whose SI value must pass
    `check` ('any', 'positive', 'nonnegative')."""

    kind: str
    check: str = "any"

    def refuse(self, si: float) -> str | None:
        """What is wrong with an SI value of this field, or None."""
        if not math.isfinite(si):
            return f"expected a finite {self.kind}, got {si!r} (SI)"
        if self.check == "positive" and not si > 0:
            return f"expected a positive {self.kind}, got {si!r} (SI)"
        if self.check == "nonnegative" and not si >= 0:
            return f"expected a non-negative {self.kind}, got {si!r} (SI)"
        return None


@dataclass(frozen=True)
class NumberBounds:
    """A plain number's bounds from the schema (pydantic's gt/ge/lt/le)."""

    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None

    def refuse(self, value: float) -> str | None:
        bounds = (
            ("gt", "greater than", float.__gt__),
            ("ge", "at least", float.__ge__),
            ("lt", "less than", float.__lt__),
            ("le", "at most", float.__le__),
        )
        if not math.isfinite(value):
            return f"expected a finite number, got {value!r}"
        for name, words, holds in bounds:
            limit = getattr(self, name)
            if limit is not None and not holds(float(value), float(limit)):
                return f"expected a number {words} {limit}, got {value!r}"
        return None


def _metadata(field: Any) -> list[Any]:
    """A field's annotation metadata, also from inside `X | None` and `list[X]`."""
    import types
    import typing

    found = list(field.metadata)
    stack = [field.annotation]
    while stack:
        annotation = stack.pop()
        found.extend(getattr(annotation, "__metadata__", ()))
        origin = typing.get_origin(annotation)
        if origin in (list, typing.Union, types.UnionType):
            stack.extend(typing.get_args(annotation))
        elif hasattr(annotation, "__metadata__"):
            stack.append(typing.get_args(annotation)[0])
    return found


def field_check(field: Any) -> QuantityKind | NumberBounds | None:
    """How a numeric case field is converted and checked; None if it is not one."""
    meta = _metadata(field)
    for item in meta:
        if isinstance(item, QuantityKind):
            return item
    if field.annotation in (float, int, float | None, int | None):
        limits = {k: getattr(m, k) for m in meta for k in ("gt", "ge", "lt", "le") if hasattr(m, k)}
        return NumberBounds(**limits)
    return None


# ------------------------------------------------------------- SI inputs

SECTIONS = ("projectile", "freestream", "petal", "initial", "solver")


def si_inputs(case: Case) -> tuple[dict[str, Any], dict[str, QuantityKind | NumberBounds]]:
    """Every numeric field of a case in SI by dotted path, and its check."""
    from sabotsep.units import to_si

    values: dict[str, Any] = {}
    checks: dict[str, QuantityKind | NumberBounds] = {}
    for section in SECTIONS:
        model = getattr(case, section)
        for name, field in type(model).model_fields.items():
            check = field_check(field)
            if check is None:
                continue
            path = f"{section}.{name}"
            value = getattr(model, name)
            checks[path] = check
            if isinstance(check, QuantityKind) and value is not None:
                kind = check.kind
                value = (
                    [to_si(v, kind) for v in value]
                    if isinstance(value, list)
                    else to_si(value, kind)
                )
            values[path] = value
    return values, checks


# --------------------------------------------------------------- problem


def _end_time(si: Mapping[str, Any]) -> float:
    """The run length: end_time, or end_distance / V (x = V t, model.md §1.2, §8.4)."""
    if si["solver.end_time"] is not None:
        return si["solver.end_time"]
    return si["solver.end_distance"] / si["projectile.velocity"]


def _freestream(si: Mapping[str, Any]) -> dict[str, float]:
    """The freestream state, ρ and a derived by the core's perfect-gas
    relations where not given (model.md §8.2–8.3), so a changed pressure
    or temperature carries them along."""
    from sabotsep import _core

    pressure, gamma = si["freestream.pressure"], si["freestream.gamma"]
    density = si["freestream.density"]
    if density is None:
        density = _core.freestream_density(
            pressure, si["freestream.gas_constant"], si["freestream.temperature"]
        )
    sound = si["freestream.speed_of_sound"]
    if sound is None:
        sound = _core.freestream_speed_of_sound(gamma, pressure, density)
    return {"pressure": pressure, "density": density, "gamma": gamma, "speed_of_sound": sound}


PETAL_NUMBERS = (
    "scoop_angles",
    "scoop_radii",
    "base_angle",
    "underside_length",
    "outer_length",
    "mass",
    "cg_radius",
    "cg_axial",
    "ixx",
    "iyy",
    "izz",
    "iyz",
    "pivot_offset",
    "zsep",
)
ROD_NUMBERS = ("rod_mass", "rod_inertia", "rod_axial_inertia", "petal_station")
STEP_NUMBERS = ("rtol", "atol", "first_step", "max_step", "output_interval")


def assemble(si: Mapping[str, Any], fixed: Mapping[str, Any]) -> dict[str, Any]:
    """The core's problem (docs/case.md) from SI inputs and the non-numeric rest."""

    def copy(value: Any) -> Any:
        return list(value) if isinstance(value, list) else value

    return {
        "name": fixed["name"],
        "projectile": {
            "velocity": si["projectile.velocity"],
            "rod_radius": si["projectile.rod_radius"],
            **{key: si[f"projectile.{key}"] for key in ROD_NUMBERS},
        },
        "freestream": _freestream(si),
        "petal": {
            "count": si["petal.count"],
            "half_angle": si["petal.half_angle"],
            **{key: copy(si[f"petal.{key}"]) for key in PETAL_NUMBERS},
            "side_faces": fixed["side_faces"],
            "profile": fixed["profile"],
            "density": si["petal.density"],
            "mass_properties": fixed["mass_properties"],
        },
        "initial": {
            "pitch_rate": si["initial.pitch_rate"],
            "spin": si["petal.spin"],
            "release_delay": copy(si["initial.release_delay"]),
            "pitch_rates": copy(si["initial.pitch_rates"]),
        },
        "solver": {
            "method": fixed["method"],
            "controller": fixed["controller"],
            "propagate": fixed["propagate"],
            **{key: si[f"solver.{key}"] for key in STEP_NUMBERS},
            "end_time": _end_time(si),
            "max_steps": si["solver.max_steps"],
        },
        "models": dict(fixed["models"]),
        "simulation": {"discard": fixed["discard"]},
    }


def non_finite(data: Any, path: str = "") -> list[tuple[str, float]]:
    """(path, value) of every inf or nan number in nested dicts and lists."""
    if isinstance(data, float):
        return [] if math.isfinite(data) else [(path, data)]
    if isinstance(data, Mapping):
        return [bad for k, v in data.items() for bad in non_finite(v, f"{path}.{k}".lstrip("."))]
    if isinstance(data, list | tuple):
        return [bad for i, v in enumerate(data) for bad in non_finite(v, f"{path}[{i}]")]
    return []


class ProblemPatchError(ValueError):
    """A changed field the problem cannot take: names the field, the value and why."""


class CaseProblem:
    """A resolved case's SI problem, and that problem with numeric fields changed.
    The problem is checked for non-finite numbers once, here."""

    def __init__(self, case: Case) -> None:
        from sabotsep.units import to_si

        self.si, self.checks = si_inputs(case)
        petal = case.petal
        self.fixed = {
            "name": case.meta.name,
            "side_faces": [
                {
                    "area": to_si(face.area, "area"),
                    "axial": to_si(face.axial, "length"),
                    "radial": to_si(face.radial, "length"),
                }
                for face in petal.side_faces
            ],
            "profile": None
            if petal.profile is None
            else [[to_si(r, "length"), to_si(z, "length")] for r, z in petal.profile],
            "mass_properties": petal.mass_properties,
            "method": case.solver.method,
            "controller": case.solver.controller,
            "propagate": case.solver.propagate,
            "models": case.core_models(),
            "discard": case.simulation.discard,
        }
        self._problem = assemble(self.si, self.fixed)
        bad = non_finite(self._problem)  # e.g. a huge value that overflows in SI units
        if bad:
            from sabotsep.case import CaseError

            raise CaseError(
                [(p, f"is {v!r} in SI units: expected a finite number") for p, v in bad],
                case.meta.name,
            )
        self._json = json.dumps(self._problem)
        # each section's JSON, reused by `patched_json` where a patch leaves it equal
        self._keys_json = {key: f"{json.dumps(key)}: " for key in self._problem}
        self._section_json = {key: json.dumps(value) for key, value in self._problem.items()}

    def problem(self) -> dict[str, Any]:
        """The problem (a fresh copy)."""
        return json.loads(self._json)

    def problem_json(self) -> str:
        return self._json

    def patchable(self, field: str) -> bool:
        """True for a numeric field (a quantity or a plain float) of the case."""
        return field in self.checks and field != "petal.count" and field != "solver.max_steps"

    def patched_json(self, changes: Mapping[tuple[str, int | None], float]) -> str:
        """`patched` as the core's JSON. A study changes a few fields, so most
        sections come out equal (==) to the case's own and keep their encoding
        (so a zero patched in as -0.0 where the case has 0.0 is sent as 0.0)."""
        problem = self.patched(changes)
        base = self._problem
        parts = (
            self._keys_json[key]
            + (self._section_json[key] if value == base[key] else json.dumps(value))
            for key, value in problem.items()
        )
        return "{" + ", ".join(parts) + "}"

    def patched(self, changes: Mapping[tuple[str, int | None], float]) -> dict[str, Any]:
        """The problem with fields (path, list index or None) set to SI values,
        each checked against its field's range in the case schema."""
        from sabotsep.case import EXCLUSIVE_FIELDS

        si = dict(self.si)
        for (field, index), value in changes.items():
            refused = self.checks[field].refuse(float(value))
            shown = field if index is None else f"{field}[{index}]"
            if refused is not None:
                raise ProblemPatchError(f"{shown}: {refused}")
            if index is None:
                si[field] = float(value)
            else:
                target = si[field]
                if target is None or index >= len(target):
                    raise ProblemPatchError(f"{shown}: index out of range for the case's list")
                si[field] = [*target[:index], float(value), *target[index + 1 :]]
            other = EXCLUSIVE_FIELDS.get(tuple(field.split(".")))  # type: ignore[arg-type]
            if other is not None:
                si[".".join(other)] = None
        return assemble(si, self.fixed)
