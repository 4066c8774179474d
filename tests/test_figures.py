"""Figures as objects that show the answer (sabotsep.plotting, report and
study figures): no backend switching, `ax=` everywhere, units fitted to
what is drawn, the rod at its own scale, dispersion ellipses that can be
seen, a marker at the free-flight switch, synthetic data called synthetic."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from sabotsep import simulate
from sabotsep.compare import comparison_figure
from sabotsep.measurements import load_measurements
from sabotsep.plotting import (
    PlotError,
    axis_label,
    display_unit,
    free_flight_marks,
    new_figure,
    save_figure,
    trajectory_figure,
)
from sabotsep.study.plots import StudyPlots, xy_figure
from sabotsep.view.plates import SIGMA_LEVELS, dispersion_ellipse, dispersion_figure

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

DATA = Path(__file__).parent.parent / "python" / "sabotsep" / "examples" / "hvp_009_synthetic.csv"
ASYMMETRIC = {
    "simulation.discard": "asymmetric",
    "initial.release_delay": ["0 s", "10 us", "0 s", "0 s"],
    "solver.end_time": "1 ms",
}


@pytest.fixture(scope="module")
def full_run():
    return simulate("hvp_009")


@pytest.fixture(scope="module")
def asymmetric_run():
    return simulate("hvp_009", ASYMMETRIC)


# ---------------------------------------------------------------- no backend switching


def test_importing_and_drawing_leave_the_backend_and_pyplot_alone(tmp_path):
    # A fresh interpreter with a backend chosen (as a notebook chooses inline):
    # importing every sabotsep module and drawing every kind of figure must
    # neither switch it nor start pyplot's figure manager.
    script = textwrap.dedent(
        f"""
        import importlib, pkgutil, sys
        import matplotlib
        matplotlib.use("svg")
        import sabotsep
        for m in pkgutil.walk_packages(sabotsep.__path__, "sabotsep."):
            importlib.import_module(m.name)
        from sabotsep import simulate
        result = simulate("hvp_009", {{"solver.end_time": "0.6 ms"}})
        result.plot().savefig(r"{tmp_path / "run.png"}")
        result.plot_plate("0.5 m").savefig(r"{tmp_path / "plate.png"}")
        assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
        assert "matplotlib.pyplot" not in sys.modules
        print("ok")
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith("ok")
    for name in ("run.png", "plate.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"


# ---------------------------------------------------------------- labels and units


def test_labels_are_words_with_units():
    assert axis_label("rod_jump_angle_rad", "µrad") == "rod jump angle (µrad)"
    assert axis_label("dr_max_m@4m", "mm") == "greatest petal radial displacement at 4 m (mm)"
    assert axis_label("petal3_z_m@1.5m") == "petal 3 cg Z at 1.5 m (m)"
    assert axis_label("freestream.pressure", "torr") == "freestream pressure (torr)"
    assert axis_label("x_m") == "downrange distance (m)"


@pytest.mark.parametrize(
    ("value", "si", "unit", "shown"),
    [
        (1.0e-4, "m", "µm", 100.0),  # the rod's 0.1 mm
        (1.5e-2, "m", "mm", 15.0),
        (2.3e-4, "rad", "µrad", 230.0),
        (0.13, "deg", "mrad", math.radians(0.13) * 1e3),  # 2.27 mrad
        (20.0, "deg", "deg", 20.0),
        (3.0, "m/s", "m/s", 3.0),
    ],
)
def test_display_unit_puts_the_largest_value_between_1_and_1000(value, si, unit, shown):
    factor, got = display_unit([-value, 0.5 * value, np.nan], si)
    assert got == unit
    assert value / factor == pytest.approx(shown, rel=1e-12)


def test_display_unit_of_nothing_or_zeros_is_the_si_unit():
    assert display_unit([], "m") == (1.0, "m")
    assert display_unit([0.0, 0.0], "rad") == (1.0, "rad")
    assert display_unit([5.0], "torr") == (1.0, "torr")


# ---------------------------------------------------------------- a run


def test_every_figure_is_a_figure_and_draws_into_given_axes(full_run):
    figure = new_figure((8, 6))
    axes = figure.subplots(2, 1)
    assert trajectory_figure(full_run, ax=list(axes)) is figure
    assert axes[0].get_lines() and axes[1].get_lines()
    assert isinstance(full_run.plot(), Figure)
    plate = new_figure().subplots()
    assert full_run.plot_plate("3 m", ax=plate) is plate.figure
    with pytest.raises(PlotError, match="expected 2 matplotlib Axes|needs 2 Axes"):
        trajectory_figure(full_run, ax=[axes[0]])


def test_a_dotted_line_marks_the_free_flight_switch(full_run):
    x = full_run.summary["free_flight_first_x_m"]
    assert 0.0 < x < full_run.body("petal1")["x_m"].iloc[-1]  # the switch is inside the run
    assert free_flight_marks(full_run) == {"all": pytest.approx(x)}
    radial, angular = full_run.plot().axes[:2]
    for axes in (radial, angular):
        marks = [line for line in axes.get_lines() if line.get_linestyle() == ":"]
        assert len(marks) == 1
        assert marks[0].get_xdata()[0] == pytest.approx(x)
    assert any("free flight" in t.get_text() for t in radial.get_legend().get_texts())


def test_the_rod_gets_panels_at_its_own_scale(asymmetric_run):
    rod = asymmetric_run.body("rod")
    assert np.ptp(rod["dr_m"]) > 0  # the delayed petal disturbs the rod
    figure = asymmetric_run.plot()
    rod_radial, rod_angular = [a for a in figure.axes if a.get_ylabel().startswith("rod ")]
    for axes, column, si in ((rod_radial, "dr_m", "m"), (rod_angular, "alpha_deg", "deg")):
        factor, unit = display_unit(rod[column], si)
        assert axes.get_ylabel().endswith(f"({unit})")
        drawn = axes.get_lines()[0].get_ydata()
        np.testing.assert_allclose(drawn * factor, rod[column].to_numpy())
        # the rod's motion fills its axis instead of a flat line on the petals'
        assert 1.0 <= np.max(np.abs(drawn)) < 1000.0
    petal_radial = figure.axes[0]
    low, high = petal_radial.get_ylim()
    assert 1e3 * np.ptp(rod["dr_m"]) < 0.02 * (high - low)  # invisible there
    with pytest.raises(PlotError, match="needs 4 Axes"):
        trajectory_figure(asymmetric_run, ax=new_figure().subplots(2, 1))


def test_plot_plate_takes_units_and_refuses_bad_ones(full_run):
    a = full_run.plot_plate("118 in").axes[0]
    assert "2.9972 m" in a.get_title()  # 118 in = 2.9972 m exactly
    with pytest.raises(PlotError, match="plate distance 'three metres'"):
        full_run.plot_plate("three metres")


# ---------------------------------------------------------------- dispersion


def _cloud(rng, centre, sigma, n=400):
    return np.asarray(centre) + rng.normal(scale=sigma, size=(n, 2))


def test_dispersion_draws_each_body_at_its_own_scale_so_the_ellipses_show():
    rng = np.random.default_rng(5)
    points = {
        "petal1": _cloud(rng, [0.015, 0.0], [1e-3, 0.5e-3]),
        "petal2": _cloud(rng, [0.0, 0.015], [2e-3, 1e-3]),
        "rod": _cloud(rng, [0.0, 0.0], [5e-6, 3e-6]),
    }
    figure = dispersion_figure(points, 3.0)
    panels = [a for a in figure.axes if a.get_visible()]
    assert [a.get_title().split(":")[0] for a in panels] == list(points)
    for axes, (name, pts) in zip(panels, points.items(), strict=True):
        factor, unit = display_unit(
            np.vstack(
                [pts - pts.mean(axis=0)]
                + [dispersion_ellipse(pts, s).outline() - pts.mean(axis=0) for s in SIGMA_LEVELS]
            ),
            "m",
        )
        assert f"({unit})" in axes.get_xlabel()
        assert unit == ("µm" if name == "rod" else "mm")
        one_sigma = axes.get_lines()[1]
        width = np.ptp(one_sigma.get_xdata())
        axes.apply_aspect()
        low, high = axes.get_xlim()
        # the 1σ ellipse spans a good part of its panel (on one common
        # ±15 mm axis the rod's would be a 0.1 % dot)
        assert width / (high - low) > 0.2
        major = dispersion_ellipse(pts, 1.0).semi_axes[0]
        assert width * factor <= 2 * major * (1 + 1e-9)
    with pytest.raises(ValueError, match="one per body"):
        dispersion_figure(points, 3.0, ax=[panels[0]])


def test_study_plots_label_outputs_in_words_and_fitted_units():
    import pandas as pd

    frame = pd.DataFrame(
        {
            "freestream.pressure": [300.0, 380.0, 460.0],
            "rod_jump_angle_rad": [1e-4, 2e-4, 3e-4],
            "error": [None, None, None],
        }
    )
    plots = StudyPlots(frame, {"freestream.pressure": "torr"})
    axes = plots.xy("freestream.pressure", "rod_jump_angle_rad").axes[0]
    assert axes.get_xlabel() == "freestream pressure (torr)"
    assert axes.get_ylabel() == "rod jump angle (µrad)"
    np.testing.assert_allclose(axes.get_lines()[0].get_ydata(), [100.0, 200.0, 300.0])
    given = new_figure().subplots()
    assert xy_figure(frame, "freestream.pressure", "rod_jump_angle_rad", ax=given) is given.figure


# ---------------------------------------------------------------- synthetic data


def test_synthetic_data_are_labelled_synthetic_not_measured(tmp_path):
    from sabotsep.compare import compare

    data = load_measurements(DATA)
    assert data.synthetic
    figure = comparison_figure(compare("hvp_009", data, ["modified"]))
    labels = [t.get_text() for t in figure.axes[0].get_legend().get_texts()]
    assert "synthetic data (xray)" in labels
    assert not any(label.startswith("measured") for label in labels)
    assert "synthetic" in figure._suptitle.get_text()
    real = tmp_path / "shots.csv"
    real.write_text("# shots of 12 May\n" + DATA.read_text().split("\n", 4)[4])
    measured = load_measurements(real)
    assert not measured.synthetic
    figure = comparison_figure(compare("hvp_009", measured, ["modified"]))
    labels = [t.get_text() for t in figure.axes[0].get_legend().get_texts()]
    assert "measured (xray)" in labels


def test_report_panels_say_synthetic_too():
    from sabotsep.report import sources
    from sabotsep.report.figures import data_label

    points = sources.load_measurements(sources.DataFile(DATA, "hvp_009"))
    assert data_label(points) == f"synthetic data ({DATA.name})"


def test_save_figure_writes_through_the_figures_own_canvas(tmp_path, full_run):
    path = save_figure(full_run.plot(), tmp_path / "t.png")
    assert path.read_bytes()[:4] == b"\x89PNG"


def test_convergence_panels_are_labelled_in_words_and_fitted_units():
    import pandas as pd

    rng = np.random.default_rng(3)
    frame = pd.DataFrame(
        {
            "rod_jump_angle_rad": 3e-5 + 1e-6 * rng.standard_normal(50),
            "free_flight_last_x_m": 4.3 + 0.01 * rng.standard_normal(50),
            "error": [None] * 50,
        }
    )
    figure = StudyPlots(frame).convergence()
    labels = [a.get_ylabel() for a in figure.axes]
    assert labels == [
        "rod jump angle (µrad)",
        "downrange distance of the last petal's free flight (m)",
    ]
    mean = figure.axes[0].get_lines()[0].get_ydata()[-1]
    assert mean == pytest.approx(1e6 * frame["rod_jump_angle_rad"].mean())
