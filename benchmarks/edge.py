"""What a user waits for around the core, as ratios to the targets:

- ``sabotsep.simulate("hvp_009")``, median of repeated calls (target ≤ 2 ms),
  and the core's own share of it;
- ``python -c "import sabotsep"`` (≤ 0.3 s) and ``sabotsep run hvp_009``
  (≤ 0.5 s), wall time of fresh processes, best of a few;
- a symmetric study of 10,000 runs against the core batch on the same
  problems (≥ 80 % of its throughput);
- ``sabotsep montecarlo hvp_009 --samples 10000`` (asymmetric, ≤ 20 s),
  with ``--quick`` on 1,000 samples, scaled.

Run after a release install (``pip install .``): ``python benchmarks/edge.py``.
No test times anything; this prints the figures and the targets.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

TARGETS = {
    "simulate": 2e-3,
    "import": 0.3,
    "run": 0.5,
    "study_share": 0.8,
    "montecarlo": 20.0,
}


def wall(argv: list[str], repeat: int) -> float:
    """Best wall time of `repeat` fresh processes."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        best = min(best, time.perf_counter() - start)
    return best


def simulate_median(repeat: int) -> tuple[float, float]:
    """Median wall time of simulate("hvp_009") and of the core call in it."""
    import sabotsep
    from sabotsep import _core

    sabotsep.simulate("hvp_009")  # the first call loads and validates the case
    calls, core = [], []
    problem = sabotsep.load_case("hvp_009").resolved().to_core_json()
    for _ in range(repeat):
        start = time.perf_counter()
        sabotsep.simulate("hvp_009")
        calls.append(time.perf_counter() - start)
        start = time.perf_counter()
        _core.simulate(problem)
        core.append(time.perf_counter() - start)
    return statistics.median(calls), statistics.median(core)


def study_share(runs: int) -> tuple[float, float]:
    """Seconds for a symmetric study of `runs` (problems built, run, stored)
    and for the core batch alone on the same problems."""
    from sabotsep import _core
    from sabotsep.case import CaseWarning, load_case
    from sabotsep.study import CasePatcher, Perturbation
    from sabotsep.study.executors import ThreadExecutor
    from sabotsep.study.montecarlo import sample_rows
    from sabotsep.study.run import DEFAULT_STATIONS_M, Study, run_study

    warnings.simplefilter("ignore", CaseWarning)
    patcher = CasePatcher(load_case("hvp_009"))
    perturb = [
        Perturbation("freestream.pressure", "uniform", {"low": "370 torr", "high": "500 torr"})
    ]
    study = Study("sweep", patcher, sample_rows(perturb, patcher, 1, runs), chunk_size=250)
    problems = [p for c in range(study.n_chunks) for p in study.problems(c)]
    start = time.perf_counter()
    _core.simulate_batch(problems, list(DEFAULT_STATIONS_M), 2)
    core = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        run_study(study, Path(tmp) / "s", ThreadExecutor(2))
        whole = time.perf_counter() - start
    return whole, core


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="1,000 Monte Carlo samples, scaled")
    parser.add_argument("--repeat", type=int, default=200)
    args = parser.parse_args()
    exe = Path(sys.executable)
    cli = [str(exe), "-m", "sabotsep.cli"]
    rows = []

    call, core = simulate_median(args.repeat)
    rows.append(
        ("simulate('hvp_009') median", call, TARGETS["simulate"], f"core {1e3 * core:.2f} ms")
    )
    rows.append(
        ("import sabotsep", wall([str(exe), "-c", "import sabotsep"], 5), TARGETS["import"], "")
    )
    with tempfile.TemporaryDirectory() as tmp:
        run = wall([*cli, "run", "hvp_009", "--out", f"{tmp}/r"], 5)
        rows.append(("sabotsep run hvp_009", run, TARGETS["run"], ""))
        samples = 1_000 if args.quick else 10_000
        argv = [*cli, "montecarlo", "hvp_009", "--samples", str(samples), "--seed", "1"]
        argv += ["--out", f"{tmp}/mc"]
        seconds = wall(argv, 1) * 10_000 / samples
        note = "scaled from 1,000" if args.quick else ""
        rows.append(("montecarlo hvp_009 10k (asymmetric)", seconds, TARGETS["montecarlo"], note))
    whole, batch = study_share(10_000)
    share = batch / whole
    print(f"{'what':40} {'measured':>10} {'target':>10} {'ratio':>7}")
    for label, value, target, note in rows:
        print(f"{label:40} {value:10.4g} {target:10.4g} {value / target:7.2f}  s  {note}")
    print(
        f"{'symmetric study 10k / core batch':40} {share:10.2%} {TARGETS['study_share']:10.0%} "
        f"{share / TARGETS['study_share']:7.2f}  (study {whole:.2f} s, batch {batch:.2f} s)"
    )


if __name__ == "__main__":
    main()
