"""`SimulationResult.save(dir)` writes what `sabotsep run` writes (the command
calls it), under the same folder policy in Python terms."""

from __future__ import annotations

import json

import pytest

import sabotsep
from sabotsep.cli import main
from sabotsep.files import OutputRefused

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")


def _files(folder):
    return sorted(p.name for p in folder.iterdir() if not p.name.startswith("."))


def test_save_writes_the_files_of_the_run_command(tmp_path):
    cli, py = tmp_path / "cli", tmp_path / "py"
    assert main(["run", "hvp_009", "--out", str(cli), "--plot", "-q"]) == 0
    paths = sabotsep.simulate("hvp_009").save(py, plot=True)
    assert sorted(paths) == _files(py) == _files(cli)
    for name in ("trajectory.csv", "steps.csv", "case.toml"):
        assert (py / name).read_bytes() == (cli / name).read_bytes(), name
    ours, theirs = (json.loads((d / "summary.json").read_text()) for d in (py, cli))
    ours.pop("run_time_s"), theirs.pop("run_time_s")  # the wall time of each run
    assert ours == theirs


def test_save_refuses_a_used_folder_unless_overwrite_which_clears_the_last_run(tmp_path):
    result = sabotsep.simulate("hvp_009", {"solver.end_time": "0.5 ms"})
    result.save(tmp_path, plot=True)
    with pytest.raises(OutputRefused) as refused:
        result.save(tmp_path)
    assert "overwrite=True" in str(refused.value) and "--force" not in str(refused.value)
    result.save(tmp_path, overwrite=True)  # no plot this time: the old one is gone
    assert "trajectory.png" not in _files(tmp_path)
