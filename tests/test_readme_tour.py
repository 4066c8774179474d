"""Every command of the README's tour, as written, in an empty folder, in
order (later commands read earlier outputs, as a reader's would)."""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).parent.parent / "README.md"


def tour_commands() -> list[str]:
    text = README.read_text(encoding="utf-8")
    section = text[text.index("## A short tour") :]
    start = section.index("```sh") + len("```sh")
    block = section[start : section.index("```", start)]
    block = block.replace("\\\n", " ")
    commands = []
    for line in block.splitlines():
        words = shlex.split(line, comments=True)
        if words:
            commands.append(shlex.join(words))
    return commands


def test_the_tour_is_found():
    commands = tour_commands()
    assert len(commands) >= 14
    assert all(c.startswith("sabotsep ") for c in commands)


def test_every_tour_command_runs_from_an_empty_folder(tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    for command in tour_commands():
        words = shlex.split(command)
        # `new` asks questions: Enter takes every default.
        answers = "\n" * 200 if words[1] == "new" else ""
        done = subprocess.run(
            [sys.executable, "-m", "sabotsep", *words[1:]],
            cwd=tmp_path,
            input=answers,
            capture_output=True,
            text=True,
            env=env,
            timeout=600,
        )
        assert done.returncode == 0, f"{command}\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
        assert "Traceback" not in done.stderr, command
    for made in ("runs/009/trajectory.png", "runs/009/view.html", "runs/cmp", "report/index.html"):
        assert (tmp_path / made).exists(), made
    assert (tmp_path / "runs/mc/statistics.json").is_file()
    assert (tmp_path / "case.toml").is_file() and (tmp_path / "my_sabot.toml").is_file()


@pytest.mark.parametrize("name", ["hvp_009_synthetic", "modified.deck"])
def test_the_examples_command_copies_the_built_in_inputs(tmp_path, name):
    done = subprocess.run(
        [sys.executable, "-m", "sabotsep", "examples", "--out", "ex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert any(p.name.startswith(name) for p in (tmp_path / "ex").iterdir())
