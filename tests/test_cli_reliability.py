"""The command as a careful user meets it: one folder policy, locked folders,
studies that are refused before they write, fail fast on an unreachable
scheduler and stop cleanly on Ctrl-C, byte-order marks, one warning once,
-q / -v, units on distances, `python -m sabotsep`."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from sabotsep.cli import EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK, EXIT_RUN_FAILED, main
from sabotsep.examples import EXAMPLES
from sabotsep.files import MANIFEST_FILE

SHORT = ["--set", "solver.end_time=0.3 ms"]


def sabotsep(*args: str, cwd: Path | None = None, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "sabotsep", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        **kw,
    )


def test_python_dash_m_is_the_command():
    done = sabotsep("--version")
    assert done.returncode == 0 and done.stdout.startswith("sabotsep ")


def test_run_refuses_a_used_folder_and_force_removes_only_its_old_outputs(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["run", "hvp_009", *SHORT, "--out", str(out), "--plot"]) == EXIT_OK
    assert (out / "trajectory.png").is_file()
    (out / "my_notes.txt").write_text("keep me")
    capsys.readouterr()
    assert main(["run", "hvp_009", *SHORT, "--out", str(out)]) == EXIT_BAD_INPUT
    assert "--force" in capsys.readouterr().err
    assert main(["run", "hvp_009", *SHORT, "--out", str(out), "--force"]) == EXIT_OK
    assert not (out / "trajectory.png").exists()  # the stale picture went with its run
    assert (out / "my_notes.txt").read_text() == "keep me"
    listed = json.loads((out / MANIFEST_FILE).read_text())["files"]
    assert sorted(listed) == ["case.toml", "steps.csv", "summary.json", "trajectory.csv"]


def test_a_second_run_into_a_folder_in_use_is_refused(tmp_path, capsys):
    out = tmp_path / "busy"
    holder = textwrap.dedent(
        f"""
        import time
        from sabotsep.files import OutputFolder
        with OutputFolder({str(out)!r}, "run"):
            print("locked", flush=True)
            time.sleep(60)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", holder], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "locked"
        code = main(["run", "hvp_009", *SHORT, "--out", str(out), "--force"])
        assert code == EXIT_BAD_INPUT
        assert "in use by another sabotsep command" in capsys.readouterr().err
        assert not (out / "trajectory.csv").exists()
    finally:
        proc.kill()
        proc.wait()


def test_files_are_written_with_the_umask_mode(tmp_path):
    old = os.umask(0o022)
    try:
        assert main(["deck", "import", "modified.deck", "-o", str(tmp_path / "c.toml")]) == 0
        assert main(["run", "hvp_009", *SHORT, "--out", str(tmp_path / "r")]) == 0
    finally:
        os.umask(old)
    assert (tmp_path / "c.toml").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "r" / "trajectory.csv").stat().st_mode & 0o777 == 0o644


def test_new_onto_an_existing_file_needs_force(tmp_path):
    target = tmp_path / "c.toml"
    target.write_text("mine")
    done = sabotsep("new", "-o", str(target), input="\n" * 200)
    assert done.returncode == EXIT_BAD_INPUT and "--force" in done.stderr
    assert target.read_text() == "mine"
    done = sabotsep("new", "-o", str(target), "--force", input="\n" * 200)
    assert done.returncode == EXIT_OK, done.stderr
    assert "[petal]" in target.read_text()


@pytest.mark.parametrize(
    "bad", [["--chunk", "0"], ["--chunk", "-3"], ["--workers", "0"], ["--station", "3 kg"]]
)
def test_a_refused_study_writes_nothing(tmp_path, bad, capsys):
    out = tmp_path / "mc"
    argv = ["montecarlo", "hvp_009", "--samples", "4", "--seed", "1", "--out", str(out), *bad]
    assert main(argv) == EXIT_BAD_INPUT
    assert bad[0] in capsys.readouterr().err
    assert not out.exists()


def test_a_study_refused_by_a_row_writes_nothing_and_the_fixed_command_runs(tmp_path, capsys):
    out = tmp_path / "sw"
    argv = ["sweep", "hvp_009", *SHORT, "--out", str(out), "--chunk", "1"]
    assert main([*argv, "--vary", "freestream.pressure=-10torr,380torr"]) == EXIT_BAD_INPUT
    assert "freestream.pressure" in capsys.readouterr().err
    assert not out.exists()
    assert main([*argv, "--vary", "freestream.pressure=370torr,380torr"]) == EXIT_OK


def test_stations_take_units(tmp_path):
    out = tmp_path / "sw"
    argv = ["sweep", "hvp_009", *SHORT, "--vary", "initial.pitch_rate=0,10", "--out", str(out)]
    assert main([*argv, "--station", "3m", "--station", "50 cm", "--station", "0.2"]) == 0
    assert json.loads((out / "study.json").read_text())["stations_m"] == [3.0, 0.5, 0.2]


def test_an_unreachable_scheduler_is_one_line_naming_it(tmp_path):
    out = tmp_path / "mc"
    argv = ["montecarlo", "hvp_009", "--samples", "2", "--seed", "1", "--out", str(out)]
    done = sabotsep(*argv, "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "1 s")
    assert done.returncode == EXIT_RUN_FAILED
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "tcp://127.0.0.1:1" in lines[0] and "1 s" in lines[0], done.stderr
    assert not out.exists()


def test_a_scheduler_file_is_accepted(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False) as cluster:
        scheduler_file = tmp_path / "scheduler.json"
        scheduler_file.write_text(json.dumps({"address": cluster.scheduler_address}))
        out = tmp_path / "mc"
        argv = ["montecarlo", "hvp_009", *SHORT, "--samples", "3", "--seed", "1", "--out", str(out)]
        assert main([*argv, "--scheduler-file", str(scheduler_file)]) == EXIT_OK
    assert (out / "samples.parquet").is_file()


def test_ctrl_c_says_how_to_resume_and_resume_finishes(tmp_path):
    out = tmp_path / "mc"
    argv = ["montecarlo", "hvp_009", *SHORT, "--samples", "120", "--seed", "1", "--chunk", "2"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "sabotsep", *argv, "--out", str(out)],
        stderr=subprocess.PIPE,
        text=True,
        # As in a terminal: a suite started in the background inherits
        # SIGINT ignored, and Python then never raises KeyboardInterrupt.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    chunks = out / "chunks"
    while proc.poll() is None and not (chunks.is_dir() and any(chunks.glob("chunk-*"))):
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    err = proc.communicate(timeout=120)[1]
    if proc.returncode == EXIT_OK:
        pytest.skip("the study finished before the interrupt arrived")
    assert proc.returncode == EXIT_INTERRUPTED
    assert "Traceback" not in err and "--resume" in err.strip().splitlines()[-1]
    done = sabotsep(*argv, "--out", str(out), "--resume")
    assert done.returncode == EXIT_OK, done.stderr
    assert (out / "statistics.json").is_file()


def test_compare_refuses_points_beyond_the_run_unless_dropped(tmp_path, capsys):
    data = tmp_path / "m.csv"
    data.write_text("shot,x [m],dr [mm],dr_unc [mm]\nnear,0.1,1.0,0.2\nfar,90,2.0,0.2\n")
    argv = ["compare", "hvp_009", *SHORT, "--data", str(data), "--models", "modified"]
    assert main([*argv, "--out", str(tmp_path / "c1")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "far" in err and "x = 90 m" in err and "--drop-outside" in err
    assert main([*argv, "--out", str(tmp_path / "c2"), "--drop-outside"]) == EXIT_OK
    err = capsys.readouterr().err
    assert "far" in err and "near" not in err
    written = json.loads((tmp_path / "c2" / "compare.json").read_text())
    assert written["models"]["modified"]["dr"]["n"] == 1 and len(written["dropped"]) == 1


def test_byte_order_marks_are_accepted(tmp_path):
    bom = b"\xef\xbb\xbf"
    case = tmp_path / "bom.toml"
    from importlib import resources

    text = (resources.files("sabotsep") / "cases" / "hvp_009.toml").read_bytes()
    case.write_bytes(bom + text)
    assert main(["show", str(case)]) == EXIT_OK
    data = tmp_path / "m.csv"
    data.write_bytes(bom + (EXAMPLES / "hvp_009_synthetic.csv").read_bytes())
    assert main(["compare", "hvp_009", "--data", str(data), "--out", str(tmp_path / "c")]) == 0
    deck = tmp_path / "d.deck"
    deck.write_bytes(bom + (EXAMPLES / "modified.deck").read_bytes())
    assert main(["deck", "import", str(deck), "-o", str(tmp_path / "d.toml")]) == EXIT_OK


def test_each_warning_is_printed_once_and_quiet_hides_it(tmp_path):
    argv = ["run", "hvp_009", *SHORT, "--set", "freestream.speed_of_sound=1000 ft/s"]
    done = sabotsep(*argv, "--out", str(tmp_path / "a"))
    assert done.returncode == 0, done.stderr
    warned = [line for line in done.stderr.splitlines() if "speed_of_sound" in line]
    assert len(warned) == 1 and warned[0].startswith("sabotsep: warning: ")
    done = sabotsep("-q", *argv, "--out", str(tmp_path / "b"))
    assert done.returncode == 0 and "warning" not in done.stderr
    done = sabotsep(*argv, "-v", "--out", str(tmp_path / "c"))
    assert done.returncode == 0


def test_a_non_finite_value_names_the_field(tmp_path, capsys):
    assert main(["run", "hvp_009", "--set", "freestream.gamma=inf", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "freestream.gamma" in err and "finite" in err and "JSON" not in err


def test_a_missing_tableau_file_is_bad_input(tmp_path, capsys):
    argv = ["run", "hvp_009", "--set", f'solver.method="{tmp_path / "t.toml"}"']
    assert main([*argv, "--out", str(tmp_path / "o")]) == EXIT_BAD_INPUT
    assert "solver.method" in capsys.readouterr().err


def test_concurrent_runs_into_one_folder_leave_one_whole_result(tmp_path):
    """Two runs of different cases into one folder at once (the race that
    once mixed their files): each is refused or done, and the folder holds
    one run's files, whole."""
    cases = {"a": ("hvp_009", "370 torr"), "b": ("hvp_009", "420 torr")}
    reference = {}
    for key, (case, pressure) in cases.items():
        out = tmp_path / f"ref-{key}"
        assert main(["run", case, *SHORT, "--set", f"freestream.pressure={pressure}",
                     "--out", str(out)]) == 0  # fmt: skip
        reference[key] = (out / "trajectory.csv").read_bytes()
    for attempt in range(3):
        out = tmp_path / f"shared-{attempt}"
        procs = [
            subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "sabotsep",
                    "run",
                    case,
                    *SHORT,
                    "--set",
                    f"freestream.pressure={pressure}",
                    "--out",
                    str(out),
                    "--force",
                ],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
                text=True,
            )  # fmt: skip
            for case, pressure in cases.values()
        ]
        results = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
        for code, err in results:
            assert code == EXIT_OK or (code == EXIT_BAD_INPUT and "in use" in err), err
        assert (out / "trajectory.csv").read_bytes() in reference.values()
