"""Designs: which values each varied field takes, run by run.

`--vary PATH=SPEC`: a grid `start:stop:count` (units allowed on the ends,
`370torr:500torr:5`, `"150 deg:170 deg:11"`) or a list `a,b,c`. Several grids
combine as their Cartesian product; `--design lhs --samples N` instead draws a
Latin hypercube over each field's [start, stop] (scipy.stats.qmc, seeded).
Values are numbers in the unit of the case's own value of the field.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from sabotsep import units
from sabotsep.study.limits import check_run_count
from sabotsep.study.paths import CasePatcher, StudyError, canonical


@dataclass(frozen=True)
class Axis:
    """One varied field: its path, its values (grid or list), its range."""

    path: str
    values: tuple[float, ...]
    unit: str

    @property
    def bounds(self) -> tuple[float, float]:
        return min(self.values), max(self.values)


def _number(text: str, unit: str, where: str) -> float:
    text = text.strip()
    try:
        return float(text)
    except ValueError:
        pass
    same = units.magnitude_in(text, unit)
    if same is not None:
        return same
    # A quantity to convert: pint's registry, built on this first need.
    try:
        q = units.Quantity(text)
        return float(q.to(unit).magnitude) if unit else float(q.to("dimensionless").magnitude)
    except (units.pint.errors.PintError, ValueError, TypeError, AttributeError) as err:
        expected = f"a number or a quantity convertible to {unit!r}" if unit else "a number"
        raise StudyError(f"{where}: {text!r}: expected {expected} ({err})") from None


def option(name: str, python: bool = False) -> str:
    """How a message names an argument: `--samples` on the command line, `samples` in Python."""
    return name if python else f"--{name}"


def parse_vary(item: str, patcher: CasePatcher, python: bool = False) -> Axis:
    """One `PATH=SPEC` into an axis."""
    vary = option("vary", python)
    path, sep, spec = item.partition("=")
    if not sep or not path.strip() or not spec.strip():
        raise StudyError(f"{vary} {item!r}: expected PATH=SPEC (start:stop:count or a,b,c)")
    path = canonical(path)
    unit = patcher.unit_of(path)
    where = f"{vary} {path}"
    if ":" in spec:
        parts = spec.split(":")
        if len(parts) != 3:
            raise StudyError(f"{where}: {spec!r}: expected start:stop:count")
        start, stop = (_number(p, unit, where) for p in parts[:2])
        try:
            count = int(parts[2])
        except ValueError:
            count = 0
        if count < 1:
            raise StudyError(f"{where}: count {parts[2]!r}: expected a whole number ≥ 1")
        check_run_count(count, f"{where}: count {count}")
        values = tuple(float(v) for v in np.linspace(start, stop, count))
    else:
        values = tuple(_number(p, unit, where) for p in spec.split(","))
    return Axis(path, values, unit)


def grid_design(axes: list[Axis], python: bool = False) -> list[dict[str, float]]:
    """Every combination of the axes' values, the last axis fastest."""
    if not axes:
        return [{}]
    check_run_count(math.prod(len(a.values) for a in axes), f"{option('vary', python)}: the grid's")
    return [
        dict(zip([a.path for a in axes], combo, strict=True))
        for combo in itertools.product(*(a.values for a in axes))
    ]


def lhs_design(
    axes: list[Axis], samples: int, seed: int, python: bool = False
) -> list[dict[str, float]]:
    """A Latin hypercube of `samples` points over each axis's [min, max]."""
    from scipy.stats import qmc

    name = option("samples", python)
    if samples < 1:
        raise StudyError(f"{name} {samples}: expected at least 1")
    check_run_count(samples, f"{name} {samples}")
    if not axes:
        raise StudyError(
            f"{option('design', python)} lhs: expected at least one {option('vary', python)}"
        )
    unit = qmc.LatinHypercube(d=len(axes), seed=np.random.default_rng(seed)).random(samples)
    low = np.array([a.bounds[0] for a in axes])
    high = np.array([a.bounds[1] for a in axes])
    points = qmc.scale(unit, low, high) if np.all(high > low) else low + unit * (high - low)
    return [{a.path: float(row[j]) for j, a in enumerate(axes)} for row in points]
