"""End-to-end runs of the built-in cases through the core."""

import json
import subprocess
import sys

import numpy as np
import pytest

import sabotsep


@pytest.fixture(scope="module")
def hvp_009():
    return sabotsep.simulate("hvp_009")


def test_a_run_reaches_the_end_with_every_body(hvp_009):
    frame = hvp_009.to_pandas()
    assert hvp_009.error is None
    assert sorted(frame["body"].unique()) == ["petal1", "petal2", "petal3", "petal4", "rod"]
    petal = hvp_009.body("petal1")
    assert petal["t_s"].iloc[-1] == pytest.approx(2.25e-3)
    assert petal["x_m"].iloc[-1] == pytest.approx(2.25e-3 * 8530.1 * 0.3048, rel=1e-6)
    # The petal leaves the rod outward and turns its front outward.
    assert np.all(np.diff(petal["dr_m"]) >= -1e-12)
    assert petal["alpha_deg"].iloc[-1] > 1.0


def test_symmetry_relates_the_petals(hvp_009):
    p1, p3 = hvp_009.body("petal1"), hvp_009.body("petal3")
    np.testing.assert_allclose(p1["r_m"], p3["r_m"], rtol=1e-12)
    np.testing.assert_allclose(p1["Y_m"], -p3["Y_m"], atol=1e-15)


def test_the_regime_switch_is_logged_and_latched(hvp_009):
    petal = hvp_009.body("petal1")
    regimes = petal["regime"].tolist()
    first_free = regimes.index("free_flight")
    assert set(regimes[first_free:]) == {"free_flight"}
    switch = hvp_009.summary["free_flight_t_s"]
    assert switch == pytest.approx(petal["t_s"].iloc[first_free], abs=1e-12)
    # Located where the switch margin crosses zero: the last interaction row
    # is at the event; the margin is undefined (NaN) once latched.
    margin = petal["switch_margin_N"].iloc[first_free - 1]
    assert petal["t_s"].iloc[first_free - 1] == pytest.approx(switch, abs=1e-12)
    assert abs(margin) < 1e-3 * np.nanmax(np.abs(petal["switch_margin_N"]))
    assert petal["switch_margin_N"].iloc[first_free:].isna().all()


def test_presets_differ_where_the_paper_says(hvp_009):
    original = sabotsep.simulate("hvp_009", {"models.preset": "original"})
    assert original.error is None
    assert original.summary["final"]["petal1"]["dr_m"] != hvp_009.summary["final"]["petal1"]["dr_m"]


def test_a_failed_integration_keeps_what_it_computed():
    result = sabotsep.simulate("hvp_009", {"solver.max_steps": 5, "solver.max_step": "1e-4 s"})
    assert result.error is not None and "step" in result.error
    petal = result.body("petal1")
    assert 0 < petal["t_s"].iloc[-1] < 2.25e-3


def test_the_core_refuses_a_bad_problem_by_field():
    problem = json.loads(sabotsep.load_case("hvp_009").resolved().to_core_json())
    problem["models"]["newtonian"] = "curved"
    with pytest.raises(sabotsep.ProblemError, match="models.newtonian"):
        sabotsep._core.simulate(json.dumps(problem))


def test_the_readme_command_runs(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "sabotsep.cli", "run", "hvp_009", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "finished"
    assert (tmp_path / "trajectory.csv").exists()
