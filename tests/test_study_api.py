"""Studies from Python: sabotsep.sweep() and sabotsep.montecarlo() in memory
and in a folder (its policy: out=, overwrite=, resume=), the per-station
Dataset, the result's files against the command line's, progress bars, and
the errors a Python user gets."""

from __future__ import annotations

import csv
import fnmatch
import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import sabotsep
from sabotsep.cli import main
from sabotsep.files import MANIFEST_FILE, OutputRefused
from sabotsep.study.defaults import DEFAULT_SEED
from sabotsep.study.executors import ThreadExecutor
from sabotsep.study.paths import StudyError
from sabotsep.study.result import StudyFailed, StudyWarning

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

PRESSURES = ["370 torr", "400 torr", "430 torr"]
PERTURB = [
    {"path": "freestream.pressure", "distribution": "normal", "std": "20 torr"},
    {"path": "initial.pitch_rate", "distribution": "uniform", "low": 0, "high": "300 rad/s"},
]


class Counting(ThreadExecutor):
    """The thread executor, counting the chunks it runs; `stop_after` raises
    KeyboardInterrupt (a Ctrl-C) once that many chunks are done."""

    def __init__(self, stop_after: int | None = None) -> None:
        super().__init__(1)
        self.chunks = 0
        self.stop_after = stop_after

    def run(self, chunks, stations_m, on_done):
        def counted(cid, columns):
            on_done(cid, columns)
            self.chunks += 1
            if self.stop_after is not None and self.chunks >= self.stop_after:
                raise KeyboardInterrupt

        super().run(chunks, stations_m, counted)


def _mc(**kw):
    args = {"samples": 8, "seed": 3, "discard": "symmetric", "progress": False, "chunk": 3}
    return sabotsep.montecarlo("hvp_009", **({"perturb": PERTURB} | args | kw))


def _sweep(**kw):
    args = {"progress": False, "chunk": 1}
    return sabotsep.sweep("hvp_009", {"freestream.pressure": PRESSURES}, **(args | kw))


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    """A Monte Carlo study with a plate, run in a folder."""
    return _mc(plates=[2.0], out=tmp_path_factory.mktemp("ran") / "mc")


def _files(folder):
    return sorted(
        str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file() and p.name[0] != "."
    )


# ---------------------------------------------------------------- in memory


def test_a_sweep_in_memory_matches_single_runs_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    study = sabotsep.sweep("hvp_009", {"freestream.pressure": PRESSURES}, progress=False)
    assert list(tmp_path.iterdir()) == []
    assert study.out is None and study.failed == 0
    assert list(study.table["freestream.pressure"]) == [370.0, 400.0, 430.0]
    assert study.inputs == {"freestream.pressure": "torr"}
    for (_, row), pressure in zip(study.table.iterrows(), PRESSURES, strict=True):
        single = sabotsep.simulate("hvp_009", {"freestream.pressure": pressure})
        assert row["free_flight_last_t_s"] == single.summary["free_flight_last_t_s"]
        assert row["n_steps"] == single.summary["n_steps"]


def test_vary_accepts_a_mapping_of_specs_and_the_command_lines_strings():
    grid = sabotsep.sweep(
        "hvp_009",
        {"freestream.pressure": "370torr:430torr:2", "initial.pitch_rate": [0, "100 rad/s"]},
        progress=False,
    )
    text = sabotsep.sweep(
        "hvp_009",
        ["freestream.pressure=370torr:430torr:2", "initial.pitch_rate=0,100"],
        progress=False,
    )
    pd.testing.assert_frame_equal(grid.table, text.table)
    assert list(grid.table["initial.pitch_rate"]) == [0.0, 100.0, 0.0, 100.0]
    # A pint quantity is read as the text of its value and unit.
    from sabotsep.units import ureg

    rate = ureg.Quantity(100.0, "rad/s").to("deg/s")
    quantity = sabotsep.sweep(
        "hvp_009",
        {"freestream.pressure": "370torr:430torr:2", "initial.pitch_rate": [0, rate]},
        progress=False,
    )
    assert list(quantity.table["initial.pitch_rate"]) == pytest.approx([0.0, 100.0, 0.0, 100.0])


def test_the_stations_dataset_is_run_by_station_by_body_with_units():
    study = sabotsep.sweep(
        "hvp_009", {"freestream.pressure": PRESSURES}, stations=["1 m", 2.5], progress=False
    )
    ds = study.stations
    assert ds["y"].dims == ("run", "station", "body")
    assert ds["dr_max"].dims == ("run", "station")
    assert list(ds["station"].values) == [1.0, 2.5] and ds["station"].attrs["units"] == "m"
    assert list(ds["body"].values) == ["petal1", "petal2", "petal3", "petal4", "rod"]
    assert ds["y"].attrs["units"] == "m" and ds["alpha_max"].attrs["units"] == "deg"
    assert ds["freestream.pressure"].attrs["units"] == "torr"
    # every cell is its table column
    table = study.table
    np.testing.assert_array_equal(
        ds["z"].sel(station=2.5, body="petal3").values, table["petal3_z_m@2.5m"].to_numpy()
    )
    # and, independently, the crossing point's distance from the axis is the
    # petal's radial position in the single run's trajectory at that station
    single = sabotsep.simulate("hvp_009", {"freestream.pressure": PRESSURES[1]})
    r = single.at_distance(2.5).set_index("body").loc["petal1", "r_m"]
    y, z = ds[["y", "z"]].sel(run=1, station=2.5, body="petal1").to_array().values
    assert np.hypot(y, z) == pytest.approx(r, rel=1e-3)


def test_a_monte_carlo_in_memory_gives_statistics_plates_and_figures():
    study = _mc(plates=["2 m"])
    assert study.stations_m == [1.0, 2.0, 4.0]  # the plate is a station already
    stats = study.stats
    assert stats["samples"] == 8 and stats["failed"] == 0
    ff = stats["outputs"]["free_flight_last_x_m"]
    assert ff["mean"] == pytest.approx(study.table["free_flight_last_x_m"].mean(), rel=1e-12)
    plate = stats["plates"]["2m"]["bodies"]["petal2"]
    points = study.stations[["y", "z"]].sel(station=2.0, body="petal2").to_array().values.T
    np.testing.assert_allclose(plate["mean_m"], points.mean(axis=0), rtol=1e-12)
    assert "png" not in stats["plates"]["2m"]  # written only by save()
    assert len(study.plot.dispersion(2.0).axes) >= 1
    assert len(study.plot.convergence().axes) >= 1
    assert study.plot.xy("freestream.pressure", "free_flight_last_x_m").axes


def test_perturbations_as_a_list_equal_the_same_file(tmp_path):
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"perturb": PERTURB}))
    pd.testing.assert_frame_equal(_mc().table, _mc(perturb=path).table)


def test_the_result_shows_itself_briefly(capsys):
    study = _mc()
    text = repr(study)
    assert text.startswith("<StudyResult montecarlo of hvp_009: 8 runs (0 failed), 2 inputs")
    assert "in memory" in text and "\n" not in text and len(text) < 200
    html = study._repr_html_()
    assert html.startswith("<table>") and "freestream.pressure [torr]" in html
    study.info()
    printed = capsys.readouterr().out
    assert "runs" in printed and "in memory" in printed and "free flight" in printed


# ---------------------------------------------------------------- errors


def test_bad_arguments_raise_python_errors_before_anything_runs(tmp_path):
    out = tmp_path / "never"
    with pytest.raises(StudyError, match="no such field"):
        sabotsep.sweep("hvp_009", {"freestream.presure": [1, 2]}, out=out, progress=False)
    with pytest.raises(StudyError, match="design lhs needs samples N"):
        sabotsep.sweep("hvp_009", {"freestream.pressure": PRESSURES}, design="lhs")
    with pytest.raises(StudyError, match="expected a non-empty list"):
        sabotsep.montecarlo("hvp_009", [], samples=3, seed=1)
    with pytest.raises(StudyError, match="distribution 'gauss'"):
        sabotsep.montecarlo(
            "hvp_009", [{"path": "petal.mass", "distribution": "gauss"}], samples=3, seed=1
        )
    with pytest.raises(StudyError, match="stations: '-1 m'"):
        sabotsep.sweep("hvp_009", {"freestream.pressure": PRESSURES}, stations=["-1 m"])
    # an argument another one would leave unused
    grid = {"freestream.pressure": PRESSURES}
    with pytest.raises(StudyError, match="seed is for design lhs"):
        sabotsep.sweep("hvp_009", grid, seed=3, out=out)
    with pytest.raises(StudyError, match="workers= with client="):
        sabotsep.sweep("hvp_009", grid, client="tcp://127.0.0.1:1", workers=2, out=out)
    with pytest.raises(StudyError, match="threads= with executor="):
        sabotsep.sweep("hvp_009", grid, executor=ThreadExecutor, threads=1, out=out)
    assert not out.exists()


def test_a_study_of_which_every_run_fails_raises_with_its_result():
    # no run reaches its end in 2 or 3 step attempts: the core stops each
    with pytest.raises(StudyFailed) as caught:
        sabotsep.sweep("hvp_009", {"solver.max_steps": [2, 3]}, progress=False)
    assert caught.value.result.failed == 2
    assert caught.value.result.table["error"].str.contains("maximum of").all()


def test_some_failed_runs_warn_and_stay_in_the_table():
    with pytest.warns(StudyWarning, match="1 of 2 runs failed"):
        study = sabotsep.sweep("hvp_009", {"solver.max_steps": [2, 100000]}, progress=False)
    assert study.failed == 1 and study.table["error"].isna().iloc[1]
    assert study.stations["failed"].values.tolist() == [True, False]


def test_the_csv_holds_the_tables_values_with_empty_cells_for_nan_and_no_error(tmp_path):
    # read by the standard csv module, not the library that wrote it
    with pytest.warns(StudyWarning):
        study = sabotsep.sweep("hvp_009", {"solver.max_steps": [2, 100000]}, progress=False)
    study.save(tmp_path / "s")
    with open(tmp_path / "s" / "results.csv", newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    frame = study.table
    assert header == list(frame.columns) and len(rows) == len(frame)
    nan_cells = 0
    for i, row in enumerate(rows):
        for name, cell in zip(header, row, strict=True):
            value = frame[name].iloc[i]
            if frame[name].dtype.kind == "f":
                nan_cells += cell == ""
                assert (cell == "" and np.isnan(value)) or float(cell) == value, (name, cell)
            elif frame[name].dtype.kind == "i":
                assert int(cell) == value
            else:
                assert cell == ("" if value is None else value)
    assert nan_cells > 0  # the failed run's outputs


# ---------------------------------------------------------------- folders


def test_out_writes_what_the_command_line_writes(tmp_path, ran):
    cli = tmp_path / "cli"
    argv = ["montecarlo", "hvp_009", "--samples", "8", "--seed", "3", "--discard", "symmetric"]
    perturb = tmp_path / "p.json"
    perturb.write_text(json.dumps(PERTURB))
    argv += ["--perturb", str(perturb), "--plate", "2m", "--chunk", "3", "--out", str(cli), "-q"]
    assert main(argv) == 0
    assert _files(ran.out) == _files(cli)
    assert "plate_2m_dispersion.png" in _files(cli) and "chunks/chunk-000002.arrow" in _files(cli)
    pd.testing.assert_frame_equal(
        pd.read_parquet(cli / "samples.parquet"), pd.read_parquet(ran.out / "samples.parquet")
    )
    assert json.loads((ran.out / "study.json").read_text()) == json.loads(
        (cli / "study.json").read_text()
    )
    py, line = (json.loads((d / "statistics.json").read_text()) for d in (ran.out, cli))
    assert py["plates"] == line["plates"] and py["outputs"] == line["outputs"]


def test_save_writes_the_folder_of_a_run_in_memory_less_its_chunks(tmp_path, ran):
    study = _mc(plates=[2.0])
    paths = study.save(tmp_path / "saved")
    assert sorted(p.name for p in paths) == [
        "convergence.png",
        "plate_2m_dispersion.png",
        "samples.csv",
        "samples.parquet",
        "statistics.json",
        "study.json",
    ]
    assert _files(tmp_path / "saved") == [f for f in _files(ran.out) if not f.startswith("chunks")]
    pd.testing.assert_frame_equal(study.table, pd.read_parquet(tmp_path / "saved/samples.parquet"))
    # the plot command reads a saved folder
    argv = ["plot", str(tmp_path / "saved"), "--x", "freestream.pressure"]
    assert main(argv + ["--y", "free_flight_last_x_m"]) == 0


def test_a_folder_holding_other_files_is_refused_in_python_terms(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(OutputRefused) as refused:
        _sweep(out=tmp_path)
    message = str(refused.value)
    assert "overwrite=True" in message and "--" not in message
    # forced: sabotsep's own earlier files would go, another's file stays
    _sweep(out=tmp_path, overwrite=True)
    assert (tmp_path / "notes.txt").read_text() == "mine"
    with pytest.raises(OutputRefused, match="overwrite=True"):
        _sweep().save(tmp_path)


def test_a_rerun_of_a_finished_study_returns_it_without_running(ran):
    before = {p: p.stat().st_mtime_ns for p in ran.out.rglob("*") if p.is_file()}
    again = Counting()
    second = _mc(plates=[2.0], out=ran.out, executor=lambda: again)
    assert again.chunks == 0
    pd.testing.assert_frame_equal(ran.table, second.table)
    assert second.stats == ran.stats
    written = [p.name for p, t in before.items() if p.stat().st_mtime_ns != t]
    assert not [n for n in written if not n.startswith(".sabotsep")]  # nothing rewritten


def test_a_stopped_study_continues_where_it_stopped(tmp_path):
    whole = _sweep().table
    out = tmp_path / "sweep"
    stopping = Counting(stop_after=1)
    with pytest.raises(KeyboardInterrupt):
        _sweep(out=out, executor=lambda: stopping)
    assert len(list((out / "chunks").glob("*.arrow"))) == 1
    assert not (out / "results.parquet").exists()
    rest = Counting()
    resumed = _sweep(out=out, executor=lambda: rest)
    assert rest.chunks == 2  # 3 runs in chunks of 1: the two not on disk
    pd.testing.assert_frame_equal(whole, resumed.table)
    pd.testing.assert_frame_equal(whole, pd.read_parquet(out / "results.parquet"))


def test_a_different_study_in_the_folder_is_named_not_resumed(tmp_path):
    out = tmp_path / "sweep"
    _sweep(out=out)
    with pytest.raises(StudyError) as differs:
        _sweep(out=out, stations=[3.0])
    message = str(differs.value)
    assert "differs in stations_m" in message and "overwrite=True" in message
    assert "--" not in message
    with pytest.raises(OutputRefused, match="resume=True to continue"):
        _sweep(out=out, resume=False)
    replaced = _sweep(out=out, stations=[3.0], overwrite=True)
    assert json.loads((out / "study.json").read_text())["stations_m"] == [3.0]
    pd.testing.assert_frame_equal(replaced.table, _sweep(stations=[3.0]).table)
    # the manifest lists every file there (the chunks by their pattern), and no other
    manifest = json.loads((out / MANIFEST_FILE).read_text())["files"]
    files = set(_files(out))
    listed = {f for f in files for entry in manifest if fnmatch.fnmatch(f, entry)}
    assert listed == files and "chunks/chunk-*.arrow" in manifest
    assert all(any(fnmatch.fnmatch(f, entry) for f in files) for entry in manifest)


# ---------------------------------------------------------------- progress


def test_progress_bars_show_unless_disabled(capfd):
    sabotsep.sweep("hvp_009", {"freestream.pressure": PRESSURES}, progress=False)
    assert _mc(progress=False).stats["samples"] == 8
    assert capfd.readouterr().err == ""
    assert _mc(progress=True).stats["samples"] == 8
    err = capfd.readouterr().err
    assert "montecarlo: 100%" in err and "8/8" in err and "statistics: 100%" in err


def test_the_command_lines_quiet_flag_hides_the_bar(tmp_path, capfd):
    argv = ["sweep", "hvp_009", "--vary", "freestream.pressure=370torr,430torr"]
    assert main(argv + ["--out", str(tmp_path / "a")]) == 0
    assert "sweep: 100%" in capfd.readouterr().err
    assert main(argv + ["--out", str(tmp_path / "b"), "-q"]) == 0
    assert "sweep" not in capfd.readouterr().err


def test_partial_failures_warn_once_through_the_command_lines_log(tmp_path, capsys):
    argv = ["sweep", "hvp_009", "--vary", "solver.max_steps=2,100000", "--out", str(tmp_path)]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert err.count("sabotsep: warning: 1 of 2 runs failed; the first: ") == 1


def test_the_report_shows_a_bar_over_its_stages(monkeypatch, tmp_path, capfd):
    import sabotsep.report as report
    from sabotsep.report.paper import SHOTS, paper_stages

    seen = []

    def stand_in(data, done):  # the stages as the study reports them, without the runs
        for stage in paper_stages():
            seen.append(stage)
            done(stage)

    monkeypatch.setattr(report, "paper_study", stand_in)
    monkeypatch.setattr(report, "write_report", lambda study, out: tmp_path / "index.html")
    report.build_paper_report(tmp_path, progress=True)
    total = len(paper_stages()) + 1
    err = capfd.readouterr().err
    assert "report: 100%" in err and f"{total}/{total}" in err and "figures and page" in err
    assert seen[0] == "Figure 9" and seen[-1] == "readings" and len(seen) == 2 + len(SHOTS)
    report.build_paper_report(tmp_path, progress=False)
    assert capfd.readouterr().err == ""


def test_messages_name_the_python_arguments_not_the_flags():
    for call in (
        lambda: sabotsep.sweep("hvp_009", ["freestream.pressure"]),
        lambda: sabotsep.sweep("hvp_009", {"freestream.pressure": "1:2"}),
        lambda: sabotsep.sweep(
            "hvp_009", {"freestream.pressure": "1:2:3"}, design="lhs", samples=0
        ),
        lambda: sabotsep.montecarlo("hvp_009", samples=0, seed=1),
        lambda: sabotsep.montecarlo("hvp_009", samples=2, seed=-1),
    ):
        with pytest.raises(StudyError) as refused:
            call()
        assert "--" not in str(refused.value), str(refused.value)


def test_the_command_line_and_the_functions_share_their_defaults(tmp_path, monkeypatch):
    # a Monte Carlo without --chunk and --station is the function's default study
    argv = ["montecarlo", "hvp_009", "--samples", "2", "--seed", "1", "--discard", "symmetric"]
    assert main([*argv, "--out", str(tmp_path / "mc"), "-q"]) == 0
    written = json.loads((tmp_path / "mc" / "study.json").read_text())
    study = sabotsep.montecarlo("hvp_009", samples=2, seed=1, discard="symmetric", progress=False)
    for key in ("chunk_size", "stations_m"):
        assert written[key] == study.definition[key]
    # without --seed and --out: the function's default seed, in the command's default folder
    monkeypatch.chdir(tmp_path)
    assert main(["montecarlo", "hvp_009", "--samples", "2", "--discard", "symmetric", "-q"]) == 0
    written = json.loads((tmp_path / "runs" / "hvp_009-montecarlo" / "study.json").read_text())
    study = sabotsep.montecarlo("hvp_009", samples=2, discard="symmetric", progress=False)
    assert written["seed"] == study.definition["seed"] == DEFAULT_SEED
    assert main(["sweep", "hvp_009", "--vary", "freestream.pressure=370torr,380torr", "-q"]) == 0
    assert (tmp_path / "runs" / "hvp_009-sweep" / "results.parquet").is_file()
    # and the command line's options read them without loading pandas
    code = (
        "import sys, contextlib, io\n"
        "from sabotsep.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['montecarlo', '--help'])\n"
        "print('pandas' in sys.modules)\n"
    )
    shown = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert shown.stdout.split() == ["False"]
