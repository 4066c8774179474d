import importlib.metadata
import subprocess
import sys

import sabotsep


def test_version_matches_core():
    # sabotsep.__version__ is the core crate's (Cargo.toml); the installed
    # distribution's is pyproject.toml's: a release bumps both.
    assert sabotsep.__version__ == importlib.metadata.version("sabotsep")


def test_cli_help_runs():
    out = subprocess.run(
        [sys.executable, "-m", "sabotsep.cli", "--help"], capture_output=True, text=True
    )
    assert out.returncode == 0
    assert "sabotsep" in out.stdout
