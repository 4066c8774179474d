"""Asymmetric discard from Python: the rod fields of the case, the command
line, and the rod's numbers in summary.json (docs/model.md §7.6)."""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from sabotsep import load_case, simulate
from sabotsep.case import CaseError
from sabotsep.cli import EXIT_OK, main

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

DELAYED = {
    "simulation.discard": "asymmetric",
    "initial.release_delay": ["0 s", "10 us", "0 s", "0 s"],
}


def test_builtin_rod_is_the_assumed_tungsten_rod():
    # 17 600 kg/m³, radius R1, length 0.1 m (assumed; not in the paper).
    core = load_case("hvp_009").to_core_json()
    rod = json.loads(core)["projectile"]
    r1, length = rod["rod_radius"], 0.1
    mass = 17_600.0 * math.pi * r1**2 * length
    assert rod["rod_mass"] == pytest.approx(mass, rel=1e-5)
    assert rod["rod_inertia"] == pytest.approx(mass * (3 * r1**2 + length**2) / 12, rel=1e-5)
    assert rod["rod_axial_inertia"] == pytest.approx(mass * r1**2 / 2, rel=1e-5)
    assert rod["petal_station"] == 0.0


def test_asymmetric_without_rod_mass_names_the_field():
    data = load_case("hvp_009").to_dict()
    del data["projectile"]["rod_mass"]
    data["simulation"]["discard"] = "asymmetric"
    with pytest.raises(CaseError, match="projectile.rod_mass"):
        type(load_case("hvp_009")).from_dict(data)


def test_symmetric_summary_has_an_undisturbed_rod():
    summary = simulate("hvp_009", {"solver.end_time": "0.2 ms"}).summary
    assert summary["rod_transverse_velocity_m_s"]["magnitude"] == 0.0
    assert summary["rod_angular_rate_rad_s"]["magnitude"] == 0.0
    assert summary["rod_jump_angle_rad"] == 0.0


def test_run_writes_the_rod_disturbance(tmp_path):
    sets = ["--set", "simulation.discard=asymmetric"]
    sets += ["--set", 'initial.release_delay=["0 s", "10 us", "0 s", "0 s"]']
    assert main(["run", "hvp_009", "--out", str(tmp_path), *sets]) == EXIT_OK
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "finished"
    v = summary["rod_transverse_velocity_m_s"]
    w = summary["rod_angular_rate_rad_s"]
    # Petal 2 (+Z) held: the rod is pushed towards +Z (model.md §7.6).
    assert v["Z"] > 1e-3 and abs(v["Y"]) < 1e-9 * v["Z"]
    assert v["magnitude"] == pytest.approx(math.hypot(v["Y"], v["Z"]))
    assert w["magnitude"] > 0.0
    assert any(e["name"] == "release:petal2" for e in summary["events"])
    frame = pd.read_csv(tmp_path / "trajectory.csv")
    assert set(frame["body"]) == {"petal1", "petal2", "petal3", "petal4", "rod"}
    rod_rows = frame[frame["body"] == "rod"]
    assert rod_rows["vZ_m_s"].iloc[-1] == pytest.approx(v["Z"])
    # the jump angle: the rod cg's velocity against the axis (model.md §7.5.1)
    velocity = load_case("hvp_009").core_dict()["projectile"]["velocity"]
    axial = velocity + rod_rows["vX_m_s"].iloc[-1]
    assert summary["rod_jump_angle_rad"] == pytest.approx(math.atan2(v["magnitude"], axial))


def test_simulate_overrides_give_the_same_rod_numbers():
    result = simulate("hvp_009", {**DELAYED, "solver.end_time": "0.1 ms"})
    rod = result.body("rod")
    assert rod["vZ_m_s"].iloc[-1] > 0.0
    assert result.summary["rod_transverse_velocity_m_s"]["Z"] == pytest.approx(
        rod["vZ_m_s"].iloc[-1]
    )


def test_run_summary_is_the_batch_summary_for_an_uneven_discard():
    """One summary: the single run and the study table report the same
    numbers for a discard whose petals differ (first and last differ)."""
    from sabotsep import _core

    pitching = {**DELAYED, "initial.pitch_rates": ["0 rad/s", "0 rad/s", "150 rad/s", "0 rad/s"]}
    single = simulate("hvp_009", pitching)
    summary = single.summary
    assert summary["free_flight_first_t_s"] < summary["free_flight_last_t_s"]
    batch = _core.simulate_batch([single.case.to_core_json()], [], 1)
    for name in (
        "lift_off_first_t_s",
        "lift_off_last_t_s",
        "free_flight_first_t_s",
        "free_flight_last_t_s",
        "free_flight_first_x_m",
        "free_flight_last_x_m",
        "rod_jump_angle_rad",
    ):
        got = summary[name]
        assert batch[name][0] == (math.nan if got is None else got) or (
            got is None and math.isnan(batch[name][0])
        ), name
    for name in ("rod_transverse_velocity_m_s", "rod_angular_rate_rad_s"):
        assert batch[name][0] == summary[name]["magnitude"], name
    times = [p["free_flight_t_s"] for p in summary["petals"].values()]
    assert summary["free_flight_first_t_s"] == min(times)
    assert summary["free_flight_last_t_s"] == max(times)
