"""Sweeps: field paths, designs, the sweep and plot commands."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd
import pytest

from sabotsep import simulate
from sabotsep.case import CaseError, CaseWarning, load_case
from sabotsep.cli import main
from sabotsep.study import CasePatcher, StudyError, grid_design, lhs_design, parse_vary
from sabotsep.study.montecarlo import monte_carlo_case


def _close(a, b, path=""):
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{path}[{i}]")
    elif isinstance(a, float):
        assert math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300), (path, a, b)
    else:
        assert a == b, (path, a, b)


def _patched_paths(patcher):
    for field, value in patcher.base.si.items():
        if not patcher.is_patched(field) or value is None:
            continue
        if isinstance(value, list):
            yield from (f"{field}[{i}]" for i in range(len(value)))
        else:
            yield field


def _both_routes(base, path, patcher):
    nominal = patcher.nominal(path)
    unit = patcher.unit_of(path)
    for value in (nominal * 1.01, nominal * 0.99) if nominal else (3.0,):
        text = f"{value!r} {unit}" if unit else value
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", CaseWarning)
                slow = base.with_overrides({path: text}).core_dict()
            return patcher.problem({path: value}), slow
        except CaseError:  # e.g. a rod wider than the scoop: try the other side
            continue
    return None  # tied to another field (half_angle to count): the core refuses it too


@pytest.mark.parametrize("freestream", ["density", "temperature"])
def test_patched_problem_equals_the_revalidated_case_for_every_numeric_field(freestream):
    """Patching the SI problem and re-validating the whole case give the same
    problem, derived quantities included (with a temperature, the pressure
    also sets the density; without a given a, p and ρ set it)."""
    base = monte_carlo_case(load_case("hvp_009"), "asymmetric")
    if freestream == "temperature":
        base = base.with_overrides({"freestream.temperature": "290 K"}).with_overrides(
            {"freestream.speed_of_sound": None}
        )
    patcher = CasePatcher(base)
    checked = 0
    for path in _patched_paths(patcher):
        routes = _both_routes(base, path, patcher)
        if routes is None:
            assert path == "petal.half_angle"
            continue
        _close(*routes, path)
        checked += 1
    assert checked >= 30


def test_derived_fields_follow_the_patched_field():
    """With a temperature, pressure also sets the density."""
    case = load_case("hvp_009").with_overrides(
        {"freestream.temperature": "290 K", "freestream.speed_of_sound": "341.376 m/s"}
    )
    patcher = CasePatcher(case)
    assert patcher.is_patched("freestream.pressure")
    low = patcher.problem({"freestream.pressure": 300.0})["freestream"]
    high = patcher.problem({"freestream.pressure": 600.0})["freestream"]
    assert high["density"] == pytest.approx(2 * low["density"], rel=1e-12)


def test_a_patched_value_outside_its_range_is_named():
    patcher = CasePatcher(load_case("hvp_009"))
    with pytest.raises(StudyError, match=r"petal.mass: expected a positive mass"):
        patcher.problem({"petal.mass": -1.0})
    with pytest.raises(StudyError, match=r"freestream.gamma: expected a number greater than 1"):
        patcher.problem({"freestream.gamma": 0.9})


def test_grid_specs_with_units_and_lists():
    patcher = CasePatcher(load_case("hvp_009"))
    axis = parse_vary("freestream.pressure=370torr:500torr:5", patcher)
    assert axis.unit == "torr"
    assert axis.values == pytest.approx([370, 402.5, 435, 467.5, 500])
    angles = parse_vary("petal.scoop.angles[1]=150 deg:170 deg:11", patcher)
    assert angles.path == "petal.scoop_angles[1]"
    assert angles.values == pytest.approx(np.linspace(150, 170, 11))
    # a length given in ft in the case, varied in metres
    radius = parse_vary("projectile.rod_radius=0.003 m,0.0031 m", patcher)
    assert radius.values == pytest.approx([0.003 / 0.3048, 0.0031 / 0.3048])
    assert len(grid_design([axis, angles])) == 55
    for bad, words in [
        ("freestream.pressure=1:2", "start:stop:count"),
        ("freestream.pressure=1 m:2 m:3", "'torr'"),
        ("freestream.pressure=1:2:0", "count"),
        ("freestream.nope=1,2", "no such field"),
    ]:
        with pytest.raises(StudyError, match=words):
            parse_vary(bad, patcher)


def test_latin_hypercube_puts_one_point_in_every_stratum():
    patcher = CasePatcher(load_case("hvp_009"))
    axes = [
        parse_vary("freestream.pressure=370torr:500torr:2", patcher),
        parse_vary("projectile.velocity=8000:9000:2", patcher),
    ]
    n = 16
    rows = lhs_design(axes, n, seed=3)
    assert rows == lhs_design(axes, n, seed=3)
    for axis in axes:
        lo, hi = axis.bounds
        bins = np.floor((np.array([r[axis.path] for r in rows]) - lo) / (hi - lo) * n)
        assert sorted(bins.astype(int)) == list(range(n))


def test_sweep_command_rows_match_single_runs(tmp_path):
    out = tmp_path / "sweep"
    argv = ["sweep", "hvp_009", "--vary", "freestream.pressure=370torr,430torr", "--out", str(out)]
    assert main(argv + ["--vary", "initial.pitch_rate=0,200", "--chunk", "3"]) == 0
    frame = pd.read_parquet(out / "results.parquet")
    csv = pd.read_csv(out / "results.csv")
    assert len(frame) == len(csv) == 4
    assert list(frame["freestream.pressure"]) == [370, 370, 430, 430]
    assert frame["error"].isna().all()
    # the batch's fast route and the single-run case route agree
    for _, row in frame.iterrows():
        single = simulate(
            "hvp_009",
            {
                "freestream.pressure": f"{row['freestream.pressure']} torr",
                "initial.pitch_rate": f"{row['initial.pitch_rate']} rad/s",
            },
        )
        assert single.summary["free_flight_last_t_s"] == row["free_flight_last_t_s"]
        assert single.summary["n_steps"] == row["n_steps"]
    assert (
        main(["plot", str(out), "--x", "freestream.pressure", "--y", "free_flight_last_x_m"]) == 0
    )
    assert (out / "freestream.pressure_vs_free_flight_last_x_m.png").stat().st_size > 0
    # the same directory again without --resume is refused
    assert main(argv + ["--vary", "initial.pitch_rate=0,200"]) == 2


def test_a_range_the_case_refuses_is_named_before_running():
    patcher = CasePatcher(load_case("hvp_009"))
    with pytest.raises(StudyError, match="scoop_radii"):
        patcher.validate([{"projectile.rod_radius": v} for v in (0.009, 0.0101)])
    patcher.validate([{"projectile.rod_radius": v} for v in (0.009, 0.0098)])


def test_a_patched_problems_json_is_the_patched_problem_encoded_whole():
    # patched_json reuses the encoding of each section a patch leaves equal.
    import json

    patcher = CasePatcher(load_case("hvp_009"))
    for values in (
        {"freestream.pressure": 430.0},
        {"petal.scoop_angles[1]": 150.0, "projectile.velocity": 8000.0},
        {"initial.pitch_rate": -3.5, "solver.rtol": 1e-7},
    ):
        assert patcher.problem_json(values) == json.dumps(patcher.problem(values))
    assert json.loads(patcher.problem_json({"freestream.pressure": 430.0})) != json.loads(
        patcher.base.problem_json()
    )


def test_station_only_batch_columns_are_the_full_batchs_at_the_stations():
    # Same steps, so the events and step counts agree exactly; the stations are read
    # from the dense output instead of between 10 µs grid rows (core
    # BatchOptions::stations_only, tested against the grid in batch_runs.rs).
    from sabotsep import _core

    problem = load_case("hvp_009").resolved().to_core_json()
    full = _core.simulate_batch([problem], [1.0, 3.0], 1)
    only = _core.simulate_batch([problem], [1.0, 3.0], 1, stations_only=True)
    assert set(full) - set(only) == {"min_clearance_m"}
    for name in ("n_steps", "free_flight_first_t_s", "end_t_s"):
        assert np.array_equal(full[name], only[name]), name
    # The grid's rows read the dense output's extra stages, which a
    # station-only run forms only where it reads them (model.md §12).
    assert 0 < only["n_fevals"][0] <= full["n_fevals"][0]
    for name in ("dr_max_m@3m", "alpha_max_deg@1m"):
        assert only[name][0] == pytest.approx(full[name][0], rel=2e-4)
