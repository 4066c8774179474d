"""The sabotsep command: cases, show, run (with a stand-in simulate), exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib
import types

import pytest
from test_outputs import fake_result

from sabotsep import load_case
from sabotsep.cli import EXIT_BAD_INPUT, EXIT_OK, EXIT_RUN_FAILED, main

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")


@pytest.fixture
def fake_simulation(monkeypatch):
    """Stand in for sabotsep.simulation (the lead's module): records the cases it gets."""
    module = types.ModuleType("sabotsep.simulation")
    module.calls = []
    module.error = None

    def simulate(case):
        module.calls.append(case)
        return fake_result(error=module.error)

    module.simulate = simulate
    monkeypatch.setitem(sys.modules, "sabotsep.simulation", module)
    return module


def test_cases_lists_the_builtins(capsys):
    assert main(["cases"]) == EXIT_OK
    out = capsys.readouterr().out
    for name in ("hvp_009", "hvp_015", "hvp_015_430", "hvp_016"):
        assert name in out
    assert "380 torr" in out


def test_show_prints_the_resolved_case_as_toml(capsys):
    assert main(["show", "hvp_009"]) == EXIT_OK
    text = capsys.readouterr().out
    printed = tomllib.loads(text)
    assert printed == load_case("hvp_009").resolved().to_dict()
    # the preset's choices are stated, as comments: they follow the preset
    assert printed["models"] == {"preset": "modified"}
    assert '# scoop_geometry = "segments"' in text


def test_show_applies_preset_and_set(capsys):
    args = ["show", "hvp_015", "--preset", "original", "--set", "freestream.pressure=430 torr"]
    assert main(args) == EXIT_OK
    printed = tomllib.loads(capsys.readouterr().out)
    assert printed["freestream"]["pressure"] == "430.0 torr"
    assert printed["models"]["preset"] == "original"


def test_run_writes_outputs_and_prints_a_summary(tmp_path, capsys, fake_simulation):
    out_dir = tmp_path / "out"
    assert main(["run", "hvp_009", "--out", str(out_dir), "--plot"]) == EXIT_OK
    out = capsys.readouterr().out
    assert "steps: 10" in out
    assert "petal1: free flight from x = 2.6 m" in out  # t = 1 ms × 2599.97 m/s
    assert "alpha = 40 deg" in out  # petal2: 2e4 deg/s × 2 ms
    for name in ("trajectory.csv", "steps.csv", "summary.json", "case.toml", "trajectory.png"):
        assert (out_dir / name).is_file()
    (case,) = fake_simulation.calls
    assert case.petal.count == 4  # simulate gets the resolved case


def test_an_option_that_would_do_nothing_is_refused(tmp_path, capsys, fake_simulation):
    # --plotly says how view.html carries plotly.js: without --view there is no page
    assert main(["run", "hvp_009", "--plotly", "directory", "--out", str(tmp_path)]) == 2
    assert "--plotly: is for --view" in capsys.readouterr().err
    assert fake_simulation.calls == []


@pytest.mark.parametrize("where", ["before", "after"])
def test_quiet_leaves_errors_only(tmp_path, capsys, fake_simulation, where):
    # -q before or after the subcommand: the files are written, nothing is said
    quiet = ["run", "-q", "hvp_009"] if where == "after" else ["-q", "run", "hvp_009"]
    assert main([*quiet, "--out", str(tmp_path / "q")]) == EXIT_OK
    assert (tmp_path / "q" / "summary.json").is_file()
    assert capsys.readouterr() == ("", "")
    # a command whose output is its content prints it whatever -q says
    assert main(["cases", "-q"]) == EXIT_OK
    assert "hvp_009" in capsys.readouterr().out
    # an error is still said
    assert main(["run", "-q", "hvp_009", "--set", "freestream.gamma=-1"]) == EXIT_BAD_INPUT
    assert "freestream.gamma" in capsys.readouterr().err


def test_run_printout_is_the_summary_for_petals_starting_in_free_flight(tmp_path, capsys):
    """hvp_015's petals meet the free-flight switch at rest (t = 0) under the
    literal, gauge reading: the printout and summary.json say so alike, from
    the one summary."""
    literal = ["--set", "models.scoop_loading=literal", "--set", "models.reference_pressure=gauge"]
    assert main(["run", "hvp_015", *literal, "--out", str(tmp_path)]) == EXIT_OK
    out = capsys.readouterr().out
    summary = json.loads((tmp_path / "summary.json").read_text())
    for name, petal in summary["petals"].items():
        assert petal["free_flight_t_s"] == 0.0, name
        assert f"{name}: free flight from x = 0 m (t = 0 ms)" in out
    assert summary["free_flight_first_t_s"] == summary["free_flight_last_t_s"] == 0.0
    assert "rod: final r = 0 mm" in out


def test_set_repairs_a_case_file_before_it_is_validated(tmp_path, fake_simulation):
    broken = load_case("hvp_009").to_dict()
    broken["petal"]["mass"] = "-1 kg"
    path = tmp_path / "broken.toml"
    import tomli_w

    path.write_text(tomli_w.dumps(broken))
    assert main(["run", str(path), "--out", str(tmp_path / "a")]) == EXIT_BAD_INPUT
    fixed = ["--set", "petal.mass=0.1 kg"]
    assert main(["run", str(path), "--out", str(tmp_path / "b"), *fixed]) == EXIT_OK


def test_run_default_out_dir_is_runs_case(tmp_path, monkeypatch, fake_simulation):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "hvp_016"]) == EXIT_OK
    assert (tmp_path / "runs" / "hvp_016" / "summary.json").is_file()


def test_run_passes_preset_and_overrides(tmp_path, fake_simulation):
    args = ["run", "hvp_015", "--out", str(tmp_path), "--preset", "original"]
    args += ["--set", "freestream.pressure=430 torr", "--set", "solver.rtol=1e-7"]
    assert main(args) == EXIT_OK
    (case,) = fake_simulation.calls
    assert case.run_choices()["method"] == "rkf56" and case.solver.rtol == 1e-7
    assert case.core_dict()["freestream"]["pressure"] == pytest.approx(430 * 101325 / 760)


def test_failed_integration_exits_non_zero_and_still_writes(tmp_path, capsys, fake_simulation):
    fake_simulation.error = "step size 1e-15 s below the minimum at t = 1.2e-3 s"
    assert main(["run", "hvp_009", "--out", str(tmp_path)]) == EXIT_RUN_FAILED
    err = capsys.readouterr().err
    assert "integration failed: step size 1e-15 s" in err
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["error"] == fake_simulation.error


def test_simulate_raising_is_a_one_line_failure(tmp_path, capsys, fake_simulation):
    def broken(case):
        raise RuntimeError("core rejected the problem: petal.mass = 0")

    fake_simulation.simulate = broken
    assert main(["run", "hvp_009", "--out", str(tmp_path)]) == EXIT_RUN_FAILED
    assert capsys.readouterr().err.strip() == (
        "sabotsep: simulation failed: core rejected the problem: petal.mass = 0"
    )


def test_planar_with_asymmetric_discard_exits_2_naming_the_field(tmp_path, capsys):
    # The rule's one home is the core (Problem::from_spec); the CLI reports it as bad input.
    args = ["run", "hvp_009", "--out", str(tmp_path / "r")]
    args += ["--set", "simulation.discard=asymmetric", "--set", "models.attitude=planar"]
    assert main(args) == EXIT_BAD_INPUT
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith('sabotsep: error: models.attitude = "planar"')
    assert '"quaternion" or "euler313"' in line and 'discard = "asymmetric"' in line
    assert "plane of symmetry" in line
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["run", "hvp_999"], "unknown case 'hvp_999'"),
        (["run", "hvp_009", "--set", "freestream.pressure"], "expected PATH=VALUE"),
        (["run", "hvp_009", "--set", "petal.colour=red"], "unknown field 'petal.colour'"),
        (
            ["run", "hvp_009", "--set", "petal.cg_radius=0.0353 s"],
            "petal.cg_radius: expected a length, got '0.0353 s'",
        ),
        (["show", "hvp_009", "--set", "petal.mass=3"], "petal.mass: expected a mass"),
    ],
)
def test_bad_input_exits_2_with_one_clear_line(args, message, capsys, fake_simulation):
    assert main(args) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert message in err
    assert len(err.strip().splitlines()) == 1 and err.startswith("sabotsep: error: ")
    assert fake_simulation.calls == []


def test_bad_case_file_names_the_field(tmp_path, capsys):
    text = load_case("hvp_009").to_toml().replace('"0.0353 foot"', '"0.0353 s"')
    path = tmp_path / "mine.toml"
    path.write_text(text)
    assert main(["show", str(path)]) == EXIT_BAD_INPUT
    assert "case mine.toml: petal.cg_radius: expected a length" in capsys.readouterr().err


def test_warnings_are_one_line_each(capsys):
    assert main(["show", "hvp_015"]) == EXIT_OK
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [line for line in err if line.startswith("sabotsep: warning: petal.ixx")]
    assert len(err) == 1


def test_no_traceback_from_a_real_process():
    run = subprocess.run(
        [sys.executable, "-m", "sabotsep.cli", "run", "no_such_case"],
        capture_output=True,
        text=True,
    )
    assert run.returncode == EXIT_BAD_INPUT
    assert "Traceback" not in run.stderr
    assert run.stderr.startswith("sabotsep: error: unknown case 'no_such_case'")


def test_run_help_lists_the_options(capsys):
    assert main(["run", "--help"]) == 0
    out = capsys.readouterr().out
    assert all(option in out for option in ("--preset", "--set", "--out", "--plot"))


def test_unwritable_out_dir_is_a_one_line_failure(tmp_path, capsys, fake_simulation):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    assert main(["run", "hvp_009", "--out", str(blocker / "sub")]) == EXIT_RUN_FAILED
    err = capsys.readouterr().err
    assert err.startswith("sabotsep: error: --out") and "Not a directory" in err


def test_package_exports_the_simulation_entry_point():
    import sabotsep
    from sabotsep.simulation import simulate

    assert sabotsep.simulate is simulate
    with pytest.raises(AttributeError, match="simulat"):
        sabotsep.simulat  # noqa: B018


@pytest.mark.parametrize(
    ("preset", "free_flight_x_m", "r_mm", "alpha_deg"),
    # References: each preset's default readings (model.md §14.2: scoop_state,
    # cavity, hinge, absolute, corner) run to convergence (DOP853, rtol 1e-10,
    # atol 1e-12: 2.6418 m, 117.704 mm, 135.963° and 2.7754 m, 109.985 mm,
    # 131.985°); the tolerances are what the presets' own integrators reach at
    # rtol 1e-5.
    [("original", 2.6418, 117.704, 135.963), ("modified", 2.7754, 109.985, 131.985)],
)
def test_a_shown_case_runs_under_the_preset_it_is_given(
    tmp_path, capsys, preset, free_flight_x_m, r_mm, alpha_deg
):
    # The preset defect: `sabotsep show hvp_009 > c.toml; sabotsep run c.toml
    # --preset original` ran the modified models. The shown file and the
    # built-in case must give the same run under either preset, and the
    # paper's two codes their known HVP_009 results (model.md §8.9).
    assert main(["show", "hvp_009"]) == EXIT_OK
    shown = tmp_path / "c.toml"
    shown.write_text(capsys.readouterr().out)
    summaries = []
    for source in (str(shown), "hvp_009"):
        out = tmp_path / f"run_{len(summaries)}"
        assert main(["run", source, "--preset", preset, "--out", str(out)]) == EXIT_OK
        summaries.append(json.loads((out / "summary.json").read_text()))
    from_file, built_in = summaries
    assert from_file["final"] == built_in["final"]
    assert from_file["models"] == built_in["models"]
    assert from_file["models"]["preset"] == preset
    petal = built_in["final"]["petal1"]
    assert built_in["free_flight_first_x_m"] == pytest.approx(free_flight_x_m, abs=1e-3)
    assert 1e3 * petal["r_m"] == pytest.approx(r_mm, abs=0.1)
    assert petal["alpha_deg"] == pytest.approx(alpha_deg, abs=0.06)


@pytest.mark.parametrize(
    ("field", "names"),
    [
        ("models.attached_corner", "'scoop_state', 'sonic_pitot'"),
        ("models.scoop_loading", "'literal', 'cavity'"),
    ],
)
def test_a_wrong_reading_is_refused_with_the_valid_names(capsys, field, names):
    assert main(["run", "hvp_009", "--set", f"{field}=bogus"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert field in err and f"expected one of {names}, got 'bogus'" in err
