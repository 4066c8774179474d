"""The asymmetric Monte Carlo command, ``sabotsep montecarlo hvp_009
--samples 10000`` (target ≤ 20 s wall on a 2-core machine), and where its
time goes: imports, drawing the samples, building the problems, the core
batch, the statistics and the convergence figure. Each figure is printed
with the previous version's beside it (docs/performance.md §1.0, §1.2).

Run after a release install (``pip install .``):
``python benchmarks/montecarlo.py`` (``--samples N`` to scale from fewer).
No test times anything; this prints the figures.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

# The previous version (docs/performance.md §1.0.9): revision ad791fd, the
# last stop that landed, installed in its own environment and run
# alternating with this tree in one of the machine's slow spells: the
# command wall the median of six runs, the phases the mean of the two runs
# of this script. The machine's speed moves by a fifth within minutes.
PREVIOUS = {
    "command wall": 20.72,
    "imports (case, study)": 0.61,
    "case": 0.01,
    "draws": 0.28,
    "problem JSON": 0.38,
    "core batch, 2 threads": 15.30,
    "statistics": 0.18,
    "convergence figure": 1.27,
}
TARGET_S = 20.0


def phases(samples: int) -> dict[str, float]:
    """Seconds of each phase of the command, run in this process."""
    start = time.perf_counter()
    from sabotsep.case import CaseWarning, load_case
    from sabotsep.study import CasePatcher, default_perturbations
    from sabotsep.study.defaults import DEFAULT_STATIONS_M
    from sabotsep.study.executors import run_chunk
    from sabotsep.study.montecarlo import monte_carlo_case, sample_rows
    from sabotsep.study.run import Study

    warnings.simplefilter("ignore", CaseWarning)
    out = {"imports (case, study)": time.perf_counter() - start}
    start = time.perf_counter()
    patcher = CasePatcher(monte_carlo_case(load_case("hvp_009"), "asymmetric"))
    out["case"] = time.perf_counter() - start
    start = time.perf_counter()
    rows = sample_rows(default_perturbations(4), patcher, 1, samples)
    study = Study("montecarlo", patcher, rows)
    out["draws"] = time.perf_counter() - start
    start = time.perf_counter()
    problems = [p for c in range(study.n_chunks) for p in study.problems(c)]
    out["problem JSON"] = time.perf_counter() - start
    start = time.perf_counter()
    columns = run_chunk(problems, list(DEFAULT_STATIONS_M), 2)  # what the study runs
    out["core batch, 2 threads"] = time.perf_counter() - start
    import pandas as pd

    frame = pd.DataFrame(columns)
    for path in study.inputs:
        frame[path] = [row[path] for row in rows]
    start = time.perf_counter()
    from sabotsep.study.stats import statistics

    statistics(frame, study.inputs)
    out["statistics"] = time.perf_counter() - start
    start = time.perf_counter()
    from sabotsep.study.plots import plot_convergence

    with tempfile.TemporaryDirectory() as tmp:
        plot_convergence(frame, Path(tmp) / "c.png")
    out["convergence figure"] = time.perf_counter() - start
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--samples", type=int, default=10_000)
    args = parser.parse_args()
    scale = 10_000 / args.samples
    with tempfile.TemporaryDirectory() as tmp:
        argv = [sys.executable, "-m", "sabotsep.cli", "montecarlo", "hvp_009"]
        argv += ["--samples", str(args.samples), "--seed", "1", "--out", f"{tmp}/mc"]
        start = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        wall = time.perf_counter() - start
    per_phase = phases(args.samples)
    note = "" if scale == 1 else f" (core and draws scaled from {args.samples:,} samples)"
    print(f"sabotsep montecarlo hvp_009 --samples 10000{note}; target ≤ {TARGET_S:g} s")
    print(f"{'what':28} {'now (s)':>9} {'previous (s)':>13}")
    scaled = {"draws", "problem JSON", "core batch, 2 threads"}
    wall_10k = (
        wall
        if scale == 1
        else wall + sum(v * (scale - 1) for k, v in per_phase.items() if k in scaled)
    )
    rows = [("command wall", wall_10k)] + [
        (k, v * scale if k in scaled else v) for k, v in per_phase.items()
    ]
    for label, value in rows:
        before = PREVIOUS.get(label)
        shown = f"{before:13.1f}" if before is not None else f"{'not measured':>13}"
        print(f"{label:28} {value:9.2f} {shown}")


if __name__ == "__main__":
    main()
