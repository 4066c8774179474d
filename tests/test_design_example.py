"""The worked example examples/design_a_sabot runs as shipped: it designs a
three-petal sabot from its geometry alone and takes it through a run, a
sweep, a Monte Carlo study and a witness plate."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd

import sabotsep

EXAMPLE = Path(sabotsep.__file__).parent / "examples" / "design_a_sabot"


def test_the_worked_example_runs_and_writes_what_it_says(tmp_path):
    script = EXAMPLE / "design_a_sabot.py"
    done = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=300,  # a hang guard, not a timing assertion
    )
    assert done.returncode == 0, done.stderr
    out = tmp_path / "out"
    for name in ("three_petal.toml", "petal.png", "trajectory.png"):
        assert (out / name).stat().st_size > 0, name
    sweep = pd.read_csv(out / "sweep" / "results.csv")
    assert len(sweep) == 3 and sweep["dr_max_m@2m"].notna().all()
    stats = json.loads((out / "montecarlo" / "statistics.json").read_text())
    assert stats
    assert (out / "montecarlo" / "plate_2m_dispersion.png").stat().st_size > 0
    # The shipped transcript is this script's: the same steps, in order.
    steps = [line for line in done.stdout.splitlines() if line.startswith("== ")]
    shipped = (EXAMPLE / "design_a_sabot.out.txt").read_text(encoding="utf-8").splitlines()
    assert steps == [line for line in shipped if line.startswith("== ")]
    assert "mass properties computed from the profile" in done.stdout
    assert "side faces computed from the profile" in done.stdout
