"""Fixtures the Rust tests and benchmarks read must match what the case layer
produces today (regenerate with the snippet in the assertion message)."""

import json
import math
from pathlib import Path

import sabotsep

CORE_DATA = Path(__file__).parent.parent / "crates" / "sabotsep-core" / "tests" / "data"


def test_hvp_009_problem_fixture_is_current():
    fixture = json.loads((CORE_DATA / "hvp_009.json").read_text())
    current = json.loads(sabotsep.load_case("hvp_009").resolved().to_core_json())
    # pint's conversion factors may differ by an ulp with the order in which
    # unit spellings were first met in the process: compare floats to 1e-12.
    assert _same(fixture, current), (
        "regenerate: python -c \"import sabotsep; print(sabotsep.load_case('hvp_009')"
        '.resolved().to_core_json())" > crates/sabotsep-core/tests/data/hvp_009.json'
    )


def test_hvp_015_monte_carlo_sample_fixture_is_current():
    # Run 1 of `sabotsep montecarlo hvp_015 --seed 2` (default perturbations),
    # the regression sample of sim_asymmetric.rs.
    from sabotsep.study import CasePatcher, default_perturbations
    from sabotsep.study.montecarlo import monte_carlo_case, sample_rows
    from sabotsep.study.run import Study

    fixture = json.loads((CORE_DATA / "hvp_015_asymmetric_sample.json").read_text())
    patcher = CasePatcher(monte_carlo_case(sabotsep.load_case("hvp_015"), "asymmetric"))
    rows = sample_rows(default_perturbations(4), patcher, 2, 2)
    current = json.loads(Study("montecarlo", patcher, rows).problems(0)[1])
    assert _same(fixture, current), (
        "regenerate: write Study('montecarlo', patcher, rows).problems(0)[1] as built here"
        " to crates/sabotsep-core/tests/data/hvp_015_asymmetric_sample.json"
    )


def _same(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)
    return a == b
