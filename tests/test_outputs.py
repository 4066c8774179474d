"""SimulationResult and the run writers, on a small synthetic result."""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pandas as pd
import pytest

from sabotsep import Case, __version__, load_case
from sabotsep.outputs import write_run
from sabotsep.results import ResultError, SimulationResult

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

VELOCITY = 2599.97448  # m/s
FREE_FLIGHT_T = 1.0e-3  # s, when the fake petals switch regime
N_TIMES = 11


def fake_result(error: str | None = None, bodies=("petal1", "petal2")) -> SimulationResult:
    """Two petals with known closed-form tracks: dr = k t², alpha = c t."""
    t = np.linspace(0.0, 2.0e-3, N_TIMES)
    columns: dict[str, list] = {
        name: [] for name in ("body", "t_s", "x_m", "r_m", "dr_m", "alpha_deg", "regime", "fy_N")
    }
    for k, name in enumerate(bodies, start=1):
        dr = 1.0e3 * k * t**2
        columns["body"] += [name] * len(t)
        columns["t_s"] += list(t)
        columns["x_m"] += list(VELOCITY * t)
        columns["r_m"] += list(0.0107 + dr)
        columns["dr_m"] += list(dr)
        columns["alpha_deg"] += list(1.0e4 * k * t)
        columns["regime"] += ["free_flight" if ti >= FREE_FLIGHT_T else "interaction" for ti in t]
        columns["fy_N"] += list(np.full_like(t, 10.0 * k))
    step_log = {
        "t_s": t,
        "dt_s": np.full_like(t, 2e-4),
        "error": np.full_like(t, 1e-6),
        "accepted": np.array([True] * (len(t) - 1) + [False]),
    }
    # shaped as the core's run summary (docs/model.md §7.5.1)
    summary = {
        "n_steps": int(step_log["accepted"].sum()),
        "free_flight_last_t_s": FREE_FLIGHT_T,
        "petals": {
            name: {
                "lift_off_t_s": None,
                "free_flight_t_s": FREE_FLIGHT_T,
                "free_flight_x_m": VELOCITY * FREE_FLIGHT_T,
            }
            for name in bodies
        },
        "final": {
            name: {
                "t_s": t[-1],
                "x_m": VELOCITY * t[-1],
                "r_m": 0.0107 + 1.0e3 * k * t[-1] ** 2,
                "dr_m": 1.0e3 * k * t[-1] ** 2,
                "alpha_deg": 1.0e4 * k * t[-1],
                "vr_m_s": 2.0e3 * k * t[-1],
            }
            for k, name in enumerate(bodies, start=1)
        },
    }
    return SimulationResult(
        {k: np.asarray(v) for k, v in columns.items()}, step_log, summary, error
    )


# ----------------------------------------------------------------------- results


def test_long_frame_has_one_row_per_body_and_time():
    frame = fake_result().to_pandas()
    assert len(frame) == 2 * N_TIMES
    assert list(frame["body"].unique()) == ["petal1", "petal2"]


def test_body_selects_one_track_in_time_order():
    track = fake_result().body("petal2")
    assert len(track) == N_TIMES
    assert np.all(np.diff(track["t_s"]) > 0)
    assert np.allclose(track["fy_N"], 20.0)


def test_unknown_body_is_a_key_error_naming_the_bodies():
    with pytest.raises(KeyError, match="petal1, petal2"):
        fake_result().body("rod")


def test_at_distance_interpolates_linear_columns_exactly():
    x = 0.37 * VELOCITY * 2.0e-3  # between output points
    rows = fake_result().at_distance(x)
    t = x / VELOCITY
    assert list(rows["body"]) == ["petal1", "petal2"]
    assert rows["t_s"].to_numpy() == pytest.approx([t, t])
    assert rows["alpha_deg"].to_numpy() == pytest.approx([1.0e4 * t, 2.0e4 * t])
    assert list(rows["regime"]) == ["interaction", "interaction"]


def test_at_distance_on_an_output_point_and_after_the_switch():
    x = VELOCITY * 1.6e-3
    rows = fake_result().at_distance(x)
    assert rows["dr_m"].to_numpy() == pytest.approx([1e3 * 1.6e-3**2, 2e3 * 1.6e-3**2])
    assert list(rows["regime"]) == ["free_flight", "free_flight"]


def test_at_distance_outside_the_run_is_an_error():
    with pytest.raises(ValueError, match="outside the computed range"):
        fake_result().at_distance(100.0)


def test_step_log_frame():
    steps = fake_result().step_log_frame()
    assert list(steps.columns) == ["t_s", "dt_s", "error", "accepted"]
    assert steps["accepted"].sum() == N_TIMES - 1


def test_missing_columns_are_a_result_error():
    with pytest.raises(ResultError, match="alpha_deg"):
        SimulationResult(
            {"body": ["a"], "t_s": [0.0], "x_m": [0.0], "r_m": [0], "dr_m": [0], "regime": ["x"]}
        )


def test_columns_of_unequal_length_are_a_result_error():
    columns = {name: np.zeros(3) for name in ("t_s", "x_m", "r_m", "dr_m", "alpha_deg")}
    columns |= {"body": np.array(["a", "a"]), "regime": np.array(["i", "i", "i"])}
    with pytest.raises(ResultError, match="differ in length"):
        SimulationResult(columns)


def test_from_core_dict():
    fake = fake_result()
    result = SimulationResult.from_core(
        {"columns": fake.columns, "step_log": fake.step_log, "summary": {"steps": 3}, "error": None}
    )
    assert result.ok and result.summary == {"steps": 3}
    assert result.bodies == ["petal1", "petal2"]


# ----------------------------------------------------------------------- writers


def test_write_run_writes_every_file(tmp_path):
    case = load_case("hvp_009")
    paths = write_run(fake_result(), case, tmp_path / "run")
    assert set(paths) == {"trajectory.csv", "steps.csv", "summary.json", "case.toml"}
    assert all(p.is_file() and p.stat().st_size > 0 for p in paths.values())


def test_trajectory_and_steps_csv_round_trip(tmp_path):
    result = fake_result()
    paths = write_run(result, load_case("hvp_009"), tmp_path)
    frame = pd.read_csv(paths["trajectory.csv"])
    pd.testing.assert_frame_equal(frame, result.to_pandas(), check_dtype=False)
    steps = pd.read_csv(paths["steps.csv"])
    assert len(steps) == N_TIMES and steps["accepted"].dtype == bool


def test_csv_is_what_pandas_writes(tmp_path):
    """The CSV writer (no pandas import on `sabotsep run`) against pandas'
    own to_csv, byte for byte, NaN and text columns included."""
    result = fake_result()
    result.columns["dr_m"][3] = np.nan
    result.columns["x_m"][4] = -0.0
    result.write_csv(tmp_path / "ours.csv")
    result.to_pandas().to_csv(tmp_path / "pandas.csv", index=False)
    assert (tmp_path / "ours.csv").read_bytes() == (tmp_path / "pandas.csv").read_bytes()
    result.write_step_log_csv(tmp_path / "steps.csv")
    result.step_log_frame().to_csv(tmp_path / "steps_pandas.csv", index=False)
    assert (tmp_path / "steps.csv").read_bytes() == (tmp_path / "steps_pandas.csv").read_bytes()


def test_case_toml_is_the_resolved_case_and_reloads(tmp_path):
    case = load_case("hvp_009").with_overrides({"models.preset": "original"})
    paths = write_run(fake_result(), case, tmp_path)
    reloaded = load_case(paths["case.toml"])
    assert reloaded == case.resolved()
    assert reloaded.run_choices()["method"] == "rkf56"
    assert '# method = "rkf56"' in paths["case.toml"].read_text()  # from the preset


def test_summary_json_carries_case_models_and_version(tmp_path):
    case = load_case("hvp_015")
    paths = write_run(fake_result(error="step size underflow at t = 1e-3 s"), case, tmp_path)
    summary = json.loads(paths["summary.json"].read_text())
    assert summary["sabotsep_version"] == __version__
    assert summary["n_steps"] == N_TIMES - 1
    assert summary["free_flight_last_t_s"] == 1e-3
    assert summary["error"].startswith("step size underflow")
    assert summary["models"]["scoop_geometry"] == "segments"
    # the attitude form as run, though the resolved case leaves it unset
    assert summary["models"]["attitude"] == "planar"
    assert summary["solver"]["method"] == "dop853"
    assert Case.from_dict(summary["case"]) == case.resolved()
    assert tomllib.loads(paths["case.toml"].read_text()) == summary["case"]


def test_plot_writes_a_png(tmp_path):
    paths = write_run(fake_result(), load_case("hvp_016"), tmp_path, plot=True)
    png = paths["trajectory.png"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000


def test_plot_has_labelled_axes_legend_and_title():
    from sabotsep.plotting import trajectory_figure

    figure = trajectory_figure(fake_result(), "hvp_009 — preset modified")
    radial, angular = figure.axes[:2]
    assert "mm" in radial.get_ylabel() and "deg" in angular.get_ylabel()
    assert "(m)" in angular.get_xlabel()
    secondary = radial.child_axes  # the inch and foot axes
    labels = [axes.get_ylabel() for axes in secondary] + [axes.get_xlabel() for axes in secondary]
    assert any("(in)" in label for label in labels) and any("(ft)" in label for label in labels)
    assert [t.get_text() for t in radial.get_legend().get_texts()] == ["petal1", "petal2"]
    assert "hvp_009" in figure._suptitle.get_text() and "modified" in figure._suptitle.get_text()
    line = radial.get_lines()[1]  # petal2, dr in mm
    assert line.get_ydata()[-1] == pytest.approx(2e3 * (2e-3) ** 2 * 1e3)
