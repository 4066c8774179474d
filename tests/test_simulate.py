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


def test_the_symmetric_discard_is_the_asymmetric_one_with_nothing_to_break_it():
    # Two formulations (model.md §7.1, one petal on a rod held on its path;
    # §7.6, four petals on a free rod, each integrated in its own frame and
    # coupled through the rod's contact solve): with identical petals and
    # the frictionless contact the four move as the one, to ten times the
    # tolerance (the steps differ; at the cases' 1e-5 each formulation's own
    # error reaches 1.5e-5, docs/model.md §3.9, so a tighter one is asked),
    # and alike to rounding; the rod stays on its path. A petal released
    # 10 µs late breaks the symmetry and moves the rod.
    over = {"models.contact": "frictionless", "solver.rtol": 1e-8, "solver.atol": 1e-11}
    symmetric = sabotsep.simulate("hvp_009", over)
    asymmetric = sabotsep.simulate("hvp_009", {**over, "simulation.discard": "asymmetric"})
    assert symmetric.error is None and asymmetric.error is None
    one = symmetric.body("petal1")
    for k in range(1, 5):
        petal = asymmetric.body(f"petal{k}")
        assert petal["t_s"].iloc[-1] == one["t_s"].iloc[-1]
        for column in ("r_m", "alpha_deg"):
            assert petal[column].iloc[-1] == pytest.approx(one[column].iloc[-1], rel=1e-7)
            first = asymmetric.body("petal1")[column].iloc[-1]
            assert petal[column].iloc[-1] == pytest.approx(first, rel=1e-12)
    assert asymmetric.summary["rod_jump_angle_rad"] < 1e-12
    late = sabotsep.simulate(
        "hvp_009",
        {
            **over,
            "simulation.discard": "asymmetric",
            "initial.release_delay": ["10 us", "0 us", "0 us", "0 us"],
        },
    )
    assert late.error is None
    assert late.summary["rod_jump_angle_rad"] > 1e-5


def test_the_regime_switch_is_logged_and_latched(hvp_009):
    petal = hvp_009.body("petal1")
    regimes = petal["regime"].tolist()
    first_free = regimes.index("free_flight")
    assert set(regimes[first_free:]) == {"free_flight"}
    switch = hvp_009.summary["petals"]["petal1"]["free_flight_t_s"]
    assert switch == hvp_009.summary["free_flight_last_t_s"]  # symmetric: all alike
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


def test_spin_and_contact_change_the_run(hvp_009):
    # Both inputs do something (model.md §4.4, §7.3.1): the spinning petal
    # leaves its plane, the frictionless contact lets the aft end slide.
    end = {"solver.end_time": "0.5 ms"}
    still = sabotsep.simulate("hvp_009", end)
    spun = sabotsep.simulate("hvp_009", {**end, "petal.spin": "300 rad/s"})
    sliding = sabotsep.simulate("hvp_009", {**end, "models.contact": "frictionless"})
    assert still.error is None and spun.error is None and sliding.error is None
    assert still.body("petal1")["Z_m"].abs().max() == 0.0
    assert spun.body("petal1")["Z_m"].abs().max() > 1e-5
    # The default (symmetric) contact is the hinge; the frictionless one slides.
    assert sliding.body("petal1")["X_m"].iloc[-1] != still.body("petal1")["X_m"].iloc[-1]


def test_a_failed_integration_keeps_what_it_computed():
    result = sabotsep.simulate("hvp_009", {"solver.max_steps": 5, "solver.max_step": "1e-4 s"})
    assert result.error is not None and "step" in result.error
    petal = result.body("petal1")
    assert 0 < petal["t_s"].iloc[-1] < 2.25e-3


def test_the_core_refuses_a_bad_problem_by_field():
    problem = json.loads(sabotsep.load_case("hvp_009").resolved().to_core_json())
    problem["models"]["newtonian"] = "curved"
    with pytest.raises(sabotsep.ProblemError, match="models.newtonian") as caught:
        sabotsep._core.simulate(json.dumps(problem))
    err = caught.value
    assert isinstance(err, sabotsep._core.InvalidFieldError)
    assert (err.field, err.value, err.expected) == (
        "models.newtonian",
        '"curved"',
        'one of "modified", "straight"',
    )


@pytest.mark.parametrize(
    ("spoil", "kind", "field"),
    [
        (lambda p: p["freestream"].update(gamma=0.9), "InvalidFieldError", "freestream.gamma"),
        (
            lambda p: p["initial"].update(release_delay=[0.0]),
            "InvalidFieldError",
            "initial.release_delay",
        ),
        (lambda p: p.pop("petal"), "ProblemJsonError", None),
        (lambda p: p["petal"].update(scoop_radii=[0.02, 0.01]), "PetalGeometryError", None),
    ],
)
def test_each_core_error_kind_is_its_own_problem_error(spoil, kind, field):
    problem = json.loads(sabotsep.load_case("hvp_009").resolved().to_core_json())
    spoil(problem)
    with pytest.raises(sabotsep.ProblemError) as caught:
        sabotsep._core.simulate(json.dumps(problem))
    assert type(caught.value).__name__ == kind
    if field is not None:
        assert caught.value.field == field
    # The viewer's entry point reads the same problem and refuses it alike
    # where the petal is what is wrong.
    if kind in ("ProblemJsonError", "PetalGeometryError"):
        with pytest.raises(sabotsep.ProblemError) as outline:
            sabotsep._core.petal_outline(json.dumps(problem))
        assert type(outline.value) is type(caught.value)


# The paper's two codes written out in full, as the case layer wrote them
# before the presets moved into the core (paper §5).
WRITTEN_OUT = {
    "modified": {
        "models.scoop_geometry": "segments",
        "models.detached_scoop": "linear",
        "models.newtonian": "modified",
        "models.side_faces": "actual",
        "models.pulse": "zukoski",
        "models.pulse_factor": 1.0,
        "models.underside_factor": 1.0,
        "solver.method": "dop853",
        "solver.controller": "standard",
        "solver.propagate": "higher",
    },
    "original": {
        "models.scoop_geometry": "single_cone",
        "models.detached_scoop": "parabolic",
        "models.newtonian": "straight",
        "models.side_faces": "cylinder",
        "models.pulse": "zukoski",
        "models.pulse_factor": 1.0,
        "models.underside_factor": 1.0,
        "solver.method": "rkf56",
        "solver.controller": "halving",
        "solver.propagate": "lower",
    },
}


@pytest.mark.parametrize("name", sabotsep.case.builtin_names())
@pytest.mark.parametrize("preset", ["modified", "original"])
def test_a_preset_runs_as_its_choices_written_out(name, preset):
    # Expanding the preset in the core changes no result: every built-in case
    # gives the trajectory of its choices written out (over the other preset).
    other = "original" if preset == "modified" else "modified"
    by_preset = sabotsep.simulate(name, {"models.preset": preset})
    written = sabotsep.simulate(name, {"models.preset": other, **WRITTEN_OUT[preset]})
    assert by_preset.summary["n_steps"] == written.summary["n_steps"]
    a, b = by_preset.to_pandas(), written.to_pandas()
    for column in ("t_s", "r_m", "dr_m", "alpha_deg"):
        np.testing.assert_allclose(a[column], b[column], rtol=1e-9, atol=0)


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
