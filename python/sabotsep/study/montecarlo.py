"""Monte Carlo perturbations: per-field distributions around the case's values.

Each sample's draws come from its own stream, `numpy.random.default_rng([seed,
index])`, taken in the order the perturbations are listed: sample i is the same
whichever worker computes it, in whatever order, with however many threads.
Parameters are numbers in the unit of the case's value of the field, or
quantities with a unit ("5 torr"); `rel_` parameters are fractions of the
nominal value.
"""

from __future__ import annotations

import json
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sabotsep.case import Case
from sabotsep.files import InputFileError, read_text
from sabotsep.study.designs import _number, option
from sabotsep.study.limits import check_run_count
from sabotsep.study.paths import CasePatcher, StudyError, canonical
from sabotsep.units import format_quantity

DISTRIBUTIONS = ("normal", "uniform", "triangular", "nominal")

# The default release asymmetries (docs/study.md): petals 2..n are let go up
# to 10 µs after petal 1, uniformly (only the offsets matter: a common delay is
# no asymmetry), and petal 1, the one not held, starts with a pitch rate
# up to 40 rad/s above the case's, uniformly (a held petal must start at
# rest, docs/model.md §7.6), outward only (an inward rate turns the front onto
# the rod). Our choice of scale, not a measured one.
DEFAULT_RELEASE_DELAY_S = 10e-6
DEFAULT_PITCH_RATE_SPREAD_RAD_S = 40.0


@dataclass(frozen=True)
class Perturbation:
    path: str
    distribution: str
    params: dict[str, Any] = field(default_factory=dict)

    def bounds(self, patcher: CasePatcher) -> dict[str, float]:
        """The distribution's parameters as numbers in the field's unit."""
        nominal = patcher.nominal(self.path)
        unit = patcher.unit_of(self.path)
        where = f"perturbation {self.path}"
        p = {}
        for key, value in self.params.items():
            if key.startswith("rel_"):
                p[key[4:]] = float(value) * abs(nominal)
            else:
                p[key] = _number(str(value), unit, f"{where}.{key}")
        d = self.distribution
        if d == "normal":
            out = {"mean": p.get("mean", nominal), "std": p.get("std", 0.0)}
            if out["std"] < 0:
                raise StudyError(f"{where}: std = {out['std']}: expected ≥ 0")
            return out
        if d in ("uniform", "triangular"):
            half, above = p.get("half_width"), p.get("above")
            low: float | None
            high: float | None
            if above is not None:  # [nominal, nominal + above]
                low, high = nominal, nominal + above
            else:
                low = p.get("low", nominal - half if half is not None else None)
                high = p.get("high", nominal + half if half is not None else None)
            if low is None or high is None or not low <= high:
                raise StudyError(
                    f"{where}: low = {low}, high = {high}: expected low ≤ high "
                    "(give low and high, half_width / rel_half_width, or above)"
                )
            out = {"low": low, "high": high}
            if d == "triangular":
                out["mode"] = p.get("mode", min(max(nominal, low), high))
            return out
        if d == "nominal":
            return {"value": nominal}
        raise StudyError(f"{where}: distribution {d!r}: expected one of {', '.join(DISTRIBUTIONS)}")


def draw(rng: np.random.Generator, distribution: str, b: dict[str, float]) -> float:
    if distribution == "normal":
        return float(rng.normal(b["mean"], b["std"]))
    if distribution == "uniform":
        return float(rng.uniform(b["low"], b["high"]))
    if distribution == "triangular":
        if b["low"] == b["high"]:
            return b["low"]
        return float(rng.triangular(b["low"], b["mode"], b["high"]))
    return b["value"]


def sample_rows(
    perturbations: list[Perturbation],
    patcher: CasePatcher,
    seed: int,
    count: int,
    python: bool = False,
) -> list[dict[str, float]]:
    """The draws of samples 0..count-1, each from default_rng([seed, index])."""
    samples = option("samples", python)
    if count < 1:
        raise StudyError(f"{samples} {count}: expected at least 1")
    if seed < 0:
        raise StudyError(f"{option('seed', python)} {seed}: expected a whole number ≥ 0")
    check_run_count(count, f"{samples} {count}")
    bounds = [(p.path, p.distribution, p.bounds(patcher)) for p in perturbations]
    rows = []
    for index in range(count):
        rng = np.random.default_rng([seed, index])
        rows.append({path: draw(rng, d, b) for path, d, b in bounds})
    return rows


def default_perturbations(petals: int, discard: str = "asymmetric") -> list[Perturbation]:
    """Release asymmetries: time offsets of petals 2..n, petal 1's pitch rate.
    Symmetric discard has no per-petal quantities: there the petals' common
    pitch rate is drawn on the same outward spread."""
    if discard != "asymmetric":
        return [
            Perturbation(
                "initial.pitch_rate",
                "uniform",
                {"above": f"{DEFAULT_PITCH_RATE_SPREAD_RAD_S} rad/s"},
            )
        ]
    out = [
        Perturbation(
            "initial.pitch_rates[0]",
            "uniform",
            {"above": f"{DEFAULT_PITCH_RATE_SPREAD_RAD_S} rad/s"},
        )
    ]
    for k in range(1, petals):
        out.append(
            Perturbation(
                f"initial.release_delay[{k}]",
                "uniform",
                {"low": "0 s", "high": f"{DEFAULT_RELEASE_DELAY_S} s"},
            )
        )
    return out


def load_perturbations(path: str | Path) -> list[Perturbation]:
    """A TOML or JSON file: a list `perturb` of {path, distribution, parameters}."""
    path = Path(path)
    try:
        text = read_text(path)
        data = json.loads(text) if path.suffix == ".json" else tomllib.loads(text)
    except InputFileError as err:
        raise StudyError(f"--perturb {err}") from None
    except ValueError as err:
        raise StudyError(f"--perturb {path}: cannot read: {err}") from None
    items = data if isinstance(data, list) else data.get("perturb")
    return parse_perturbations(items, f"--perturb {path}")


def parse_perturbations(items: Any, where: str = "perturb") -> list[Perturbation]:
    """Perturbations from a list of {path, distribution, parameters...}
    mappings (the entries of a perturbation file); Perturbations pass as they are."""
    if not isinstance(items, list | tuple) or not items:
        raise StudyError(f"{where}: expected a non-empty list 'perturb'")
    out = []
    for n, item in enumerate(items):
        if isinstance(item, Perturbation):
            item = {"path": item.path, "distribution": item.distribution, **item.params}
        if not isinstance(item, dict) or "path" not in item or "distribution" not in item:
            raise StudyError(f"{where}: entry {n}: expected path and distribution")
        params = {k: v for k, v in item.items() if k not in ("path", "distribution")}
        if item["distribution"] not in DISTRIBUTIONS:
            raise StudyError(
                f"{where}: entry {n}: distribution {item['distribution']!r}: "
                f"expected one of {', '.join(DISTRIBUTIONS)}"
            )
        out.append(Perturbation(canonical(item["path"]), item["distribution"], params))
    return out


def monte_carlo_case(case: Case, discard: str = "asymmetric") -> Case:
    """The case every sample perturbs: the chosen discard and, for asymmetric
    discard, per-petal release delays (0) and pitch rates (the case's)."""
    n = case.petal.petal_count()
    rate = case.initial.pitch_rate
    overrides: dict[str, Any] = {"simulation.discard": discard}
    if discard != "asymmetric":  # per-petal lists are for asymmetric discard only
        return case.with_overrides(overrides)
    if case.initial.release_delay is None:
        overrides["initial.release_delay"] = ["0 s"] * n
    if case.initial.pitch_rates is None:
        overrides["initial.pitch_rates"] = [format_quantity(rate)] * n
    return case.with_overrides(overrides)
