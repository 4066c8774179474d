"""What a user waits for around the core, against the targets, and beside
the same figures for an earlier revision of the Python package:

- ``sabotsep.simulate("hvp_009")``, median of repeated calls (target ≤ 2 ms),
  and the core's own share of it;
- ``python -c "import sabotsep"`` (≤ 0.3 s) and ``sabotsep run hvp_009``
  (≤ 0.5 s): wall and CPU time of fresh processes, median of 5 (CPU time
  says what the process costs when other work shares the machine);
- a symmetric study of 10,000 runs against the core batch on the same
  problems, run as the study runs them (station-only for a study that uses
  them) (≥ 80 % of its throughput): each study timed between two batches,
  the median of 5 such ratios (``--pairs``), for the machine's speed moves
  within seconds;
- the core batch with station-only outputs against the full output table;
- ``sabotsep montecarlo hvp_009 --samples 10000`` (asymmetric, ≤ 20 s),
  with ``--quick`` on 1,000 samples, scaled.

Run after a release install (``pip install .``), from the repository:
``python benchmarks/edge.py --before REV``. With ``--before``, that
revision's ``python/sabotsep`` is exported (git archive) beside the current
one, given the installed core extension, and every figure is measured for
both, alternately, in fresh processes. Both trees are byte-compiled first,
as an install does. ``--before-python PY`` instead measures an earlier
release installed whole, core included, in another environment (PY its
interpreter, e.g. a venv where ``pip install .`` was run on that revision).
No test times anything; this prints the figures.
"""

from __future__ import annotations

import argparse
import compileall
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

TARGETS = {
    "simulate": 2e-3,
    "import": 0.3,
    "run": 0.5,
    "study_share": 0.8,
    "montecarlo": 20.0,
}
REPO = Path(__file__).resolve().parents[1]

SIMULATE = """
import json, statistics, sys, time
import sabotsep
from sabotsep import _core
repeat = int(sys.argv[1])
sabotsep.simulate("hvp_009")  # the first call loads and validates the case
problem = sabotsep.load_case("hvp_009").resolved().to_core_json()
calls, core = [], []
for _ in range(repeat):
    start = time.perf_counter()
    sabotsep.simulate("hvp_009")
    calls.append(time.perf_counter() - start)
    start = time.perf_counter()
    _core.simulate(problem)
    core.append(time.perf_counter() - start)
print(json.dumps([statistics.median(calls), statistics.median(core)]))
"""

STUDY = """
import json, sys, tempfile, time, warnings
from pathlib import Path
from sabotsep.case import CaseWarning, load_case
from sabotsep.study import CasePatcher, Perturbation
from sabotsep.study.executors import ThreadExecutor, run_chunk
from sabotsep.study.montecarlo import sample_rows
from sabotsep.study.defaults import DEFAULT_STATIONS_M
from sabotsep.study.run import Study, run_study

runs = int(sys.argv[1])
warnings.simplefilter("ignore", CaseWarning)
patcher = CasePatcher(load_case("hvp_009"))
perturb = [
    Perturbation("freestream.pressure", "uniform", {"low": "370 torr", "high": "500 torr"})
]
study = Study("sweep", patcher, sample_rows(perturb, patcher, 1, runs), chunk_size=250)
start = time.perf_counter()
problems = [p for c in range(study.n_chunks) for p in study.problems(c)]
build = time.perf_counter() - start


def core():
    start = time.perf_counter()
    run_chunk(problems, list(DEFAULT_STATIONS_M), 2)  # the core batch as the study runs it
    return time.perf_counter() - start


def whole():
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        run_study(study, Path(tmp) / "s", ThreadExecutor(2), progress=open("/dev/null", "w"))
        return time.perf_counter() - start


# The machine's speed moves within seconds (docs/performance.md §1.0), so
# each study is timed between two core batches and the share is the median
# of those pairs' ratios.
pairs = []
for _ in range(int(sys.argv[2])):
    before, study_s, after = core(), whole(), core()
    pairs.append(((before + after) / 2, study_s))
pairs.sort(key=lambda pair: pair[0] / pair[1])
c, w = pairs[len(pairs) // 2]
print(json.dumps({"build": build, "core": c, "whole": w, "share": c / w}))
"""

STATIONS_ONLY = """
import json, sys, time
import sabotsep
from sabotsep import _core
runs = int(sys.argv[1])
problems = [sabotsep.load_case("hvp_009").resolved().to_core_json()] * runs
out = {}
for only in (False, True):
    start = time.perf_counter()
    _core.simulate_batch(problems, [1.0, 2.0, 4.0], 2, stations_only=only)
    out[str(only)] = time.perf_counter() - start
print(json.dumps(out))
"""


class Tree:
    """A sabotsep to measure: its label, the interpreter that runs it and
    the PYTHONPATH entry it is imported from (None: as installed there)."""

    def __init__(self, label: str, path: Path | None, python: str = sys.executable) -> None:
        self.label, self.path, self.python = label, path, python

    def env(self) -> dict[str, str]:
        if self.path is None:
            return {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        return {**os.environ, "PYTHONPATH": str(self.path)}

    def process(self, argv: list[str]) -> tuple[float, float]:
        """Wall and CPU seconds of one fresh process of `argv` (after the
        interpreter)."""
        argv = [self.python, *argv]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True, env=self.env(), cwd=REPO)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return wall, cpu

    def script(self, code: str, *args: str) -> object:
        done = subprocess.run(
            [self.python, "-c", code, *args],
            check=True,
            capture_output=True,
            text=True,
            env=self.env(),
            cwd=REPO,
        )
        return json.loads(done.stdout.strip().splitlines()[-1])


def export(rev: str, into: Path) -> Tree:
    """`rev`'s python/sabotsep, with the installed core extension copied in."""
    from sabotsep import _core

    archive = into / "before.tar"
    with archive.open("wb") as out:
        subprocess.run(
            ["git", "-C", str(REPO), "archive", rev, "python/sabotsep"], check=True, stdout=out
        )
    with tarfile.open(archive) as tar:
        tar.extractall(into / "before", filter="data")
    package = into / "before" / "python" / "sabotsep"
    shutil.copy2(_core.__file__, package / Path(_core.__file__).name)
    return Tree(f"before ({rev})", package.parent)


def medians(samples: list[tuple[float, float]]) -> tuple[float, float]:
    return statistics.median(s[0] for s in samples), statistics.median(s[1] for s in samples)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--before", metavar="REV", help="also measure this git revision")
    parser.add_argument(
        "--before-python",
        metavar="PY",
        help="also measure the sabotsep installed for this interpreter (an earlier release)",
    )
    parser.add_argument("--quick", action="store_true", help="1,000 Monte Carlo samples, scaled")
    parser.add_argument("--skip-montecarlo", action="store_true")
    parser.add_argument("--repeat", type=int, default=200)
    parser.add_argument("--runs", type=int, default=10_000, help="runs of the symmetric study")
    parser.add_argument(
        "--pairs", type=int, default=5, help="symmetric studies, each between two core batches"
    )
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        trees = [Tree("now (installed)", None)]
        if args.before:
            trees.insert(0, export(args.before, tmp))
        if args.before_python:
            trees.insert(0, Tree("before (installed)", None, args.before_python))
        for tree in trees:
            if tree.path is not None:
                compileall.compile_dir(tree.path / "sabotsep", quiet=1)
        rows: dict[str, dict[str, str]] = {}

        def put(what: str, tree: Tree, text: str) -> None:
            rows.setdefault(what, {})[tree.label] = text

        processes = {
            "import sabotsep (wall / cpu s)": (["-c", "import sabotsep"], "import"),
            "sabotsep run hvp_009 (wall / cpu s)": (
                ["-m", "sabotsep.cli", "run", "hvp_009", "--out", str(tmp / "r"), "--force"],
                "run",
            ),
        }
        for what, (argv, target) in processes.items():
            for tree in trees:  # warm: the unit cache, the OS's file cache
                tree.process(argv)
            samples: dict[str, list[tuple[float, float]]] = {t.label: [] for t in trees}
            for _ in range(5):  # alternately, so both see the same load
                for tree in trees:
                    samples[tree.label].append(tree.process(argv))
            for tree in trees:
                wall, cpu = medians(samples[tree.label])
                put(what, tree, f"{wall:.3f} / {cpu:.3f}  (≤ {TARGETS[target]})")

        for tree in trees:
            call, core = tree.script(SIMULATE, str(args.repeat))  # type: ignore[misc]
            put(
                "simulate('hvp_009') median (ms)",
                tree,
                f"{1e3 * call:.2f}, core {1e3 * core:.2f}  (≤ {1e3 * TARGETS['simulate']:g})",
            )
            study = tree.script(STUDY, str(args.runs), str(args.pairs))
            assert isinstance(study, dict)
            put(
                f"symmetric study {args.runs} / core batch (median of {args.pairs})",
                tree,
                f"{study['share']:.1%}  (study {study['whole']:.2f} s, "
                f"batch {study['core']:.2f} s, "
                f"problems {1e6 * study['build'] / args.runs:.0f} µs/run; ≥ 80 %)",
            )
        now = trees[-1]
        only = now.script(STATIONS_ONLY, "2000")
        assert isinstance(only, dict)
        put(
            "core batch, full table / stations only (ms/run)",
            now,
            f"{only['False'] / 2:.3f} / {only['True'] / 2:.3f}",
        )
        if not args.skip_montecarlo:
            samples_n = 1_000 if args.quick else 10_000
            argv = ["-m", "sabotsep.cli", "montecarlo", "hvp_009", "--samples", str(samples_n)]
            argv += ["--seed", "1", "--out", str(tmp / "mc")]
            for tree in trees:
                shutil.rmtree(tmp / "mc", ignore_errors=True)
                wall, _ = tree.process(argv)
                scaled = wall * 10_000 / samples_n
                note = ", scaled from 1,000" if args.quick else ""
                put("montecarlo hvp_009 10k, asymmetric (s)", tree, f"{scaled:.1f}{note}  (≤ 20)")

    labels = [t.label for t in trees]
    width = max(len(w) for w in rows)
    print(f"{'what':{width}}  " + "  |  ".join(labels))
    for what, by_tree in rows.items():
        print(f"{what:{width}}  " + "  |  ".join(by_tree.get(label, "—") for label in labels))
    print(f"(load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
