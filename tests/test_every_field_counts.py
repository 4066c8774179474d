"""Every input does something or is refused: each field of a case, changed
a little, changes the run's trajectory or is refused by the case layer;
the few that change neither are listed here with the reason they may not."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from sabotsep import ProblemError, simulate
from sabotsep.case import Case, CaseError, CaseWarning, load_case

warnings.simplefilter("ignore", CaseWarning)

# Fields that by design leave the trajectory unchanged, and why.
DISPLAY_ONLY = {
    "meta.name": "a label",
    "meta.description": "a label",
    "meta.source": "a label",
    "models.preset": "a name, not a number: test_simulate runs each preset against its choices",
    "petal.pivot_offset": "the deck's XOFF, carried for the deck round trip (model.md §5.8)",
    "petal.zsep": "the deck's ZSEP, carried for the deck round trip (model.md §5.8)",
    "solver.max_steps": "a limit: changes a run only when reached",
    "solver.end_time": "the runs are compared over their common span",
    "petal.count": "derived from half_angle; a count that disagrees is refused",
    "petal.half_angle": "another half angle is another petal count (refused or a new sabot)",
}
# Fields that count only in some configurations: tested in one where they do.
ASYMMETRIC = {"simulation.discard": "asymmetric"}
CONDITIONAL = {
    "projectile.rod_mass": ASYMMETRIC,  # the rod is a body only in asymmetric discard
    "projectile.rod_inertia": ASYMMETRIC,
    # frictionless contact forces pass through the rod's axis: its roll inertia
    # counts through the gyroscopic terms of a spinning rod
    "projectile.rod_axial_inertia": {**ASYMMETRIC, "petal.spin": "300 rad/s"},
    "projectile.petal_station": ASYMMETRIC,
    "petal.iyy": ASYMMETRIC,  # the planar (symmetric) form turns about one axis only
    "petal.izz": ASYMMETRIC,
    "petal.iyz": ASYMMETRIC,
    # a face's radial station moves its out-of-plane moment: it counts only
    # once the petals leave their planes (spin; the hinge keeps an unspun
    # asymmetric run in them)
    **{
        f"petal.side_faces[{i}].radial": {**ASYMMETRIC, "petal.spin": "300 rad/s"} for i in range(5)
    },
    "petal.base_angle": {"solver.end_time": "6 ms"},  # the base is exposed late
    # with T, not ρ, given, and a derived (not a given) speed of sound
    "freestream.gas_constant": {
        "freestream.temperature": "300 K",
        "freestream.speed_of_sound": None,
    },
}
# Fields found to change nothing in any configuration tried: silent inputs,
# marked expected-to-fail until they count or are refused (some are being
# made to count elsewhere: spin as an initial angular velocity, the
# profile's closure as a checked constraint).
KNOWN_IGNORED = {}

QUANTITY = re.compile(r"^(-?[0-9.eE+-]+) (.+)$")


def leaves(data, prefix=""):
    if isinstance(data, dict):
        for k, v in data.items():
            yield from leaves(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(data, list) and data and isinstance(data[0], dict | list):
        for i, v in enumerate(data):
            yield from leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, data


def nudged(value):
    """A value a little different from `value`, of the same kind."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int | float):
        return value * 1.1 if value else 0.1
    if isinstance(value, str):
        m = QUANTITY.match(value)
        if m:
            number = float(m.group(1))
            return f"{number * 1.1 if number else 0.1} {m.group(2)}"
    if isinstance(value, list) and value:
        return [nudged(value[0]), *value[1:]]
    return None


BASE = load_case("hvp_009").resolved()
FIELDS = [(p, v) for p, v in leaves(BASE.to_dict()) if nudged(v) is not None or p in DISPLAY_ONLY]


def configured(overrides):
    """BASE with fields set, or removed where the value is None."""
    data = BASE.with_overrides({k: v for k, v in overrides.items() if v is not None}).to_dict()
    for path in (k for k, v in overrides.items() if v is None):
        section, name = path.split(".")
        data[section].pop(name)
    return Case.from_dict(data).resolved()


def trajectory(case):
    result = simulate(case)
    frame = result.to_pandas()
    return frame[["body", "t_s", "x_m", "r_m", "alpha_deg"]].reset_index(drop=True)


@pytest.fixture(scope="module")
def baseline():
    return trajectory(BASE)


def params():
    for path, value in FIELDS:
        marks = []
        if path in KNOWN_IGNORED:
            marks = [pytest.mark.xfail(reason=KNOWN_IGNORED[path], strict=True)]
        yield pytest.param(path, value, id=path, marks=marks)


def test_the_walk_covers_the_case():
    assert len(FIELDS) >= 40


@pytest.mark.parametrize("path,value", params())
def test_a_changed_field_changes_the_run_or_is_refused(path, value, baseline):
    if path in DISPLAY_ONLY:
        pytest.skip(f"display-only: {DISPLAY_ONLY[path]}")
    base = BASE
    if path in CONDITIONAL:
        base = configured(CONDITIONAL[path])
        baseline = trajectory(base)
    try:
        case = base.with_overrides({path: nudged(value)})
        changed = trajectory(case)
    except (CaseError, ProblemError):
        return  # refused: the field is checked against the others (here or in the core)
    n = min(len(changed), len(baseline))
    same = (
        len(changed) == len(baseline)
        and changed["body"].equals(baseline["body"])
        and np.allclose(
            changed.iloc[:n, 1:].to_numpy(float),
            baseline.iloc[:n, 1:].to_numpy(float),
            rtol=0,
            atol=0,
        )
    )
    assert not same, f"{path}: {value!r} -> {nudged(value)!r} changed nothing"
