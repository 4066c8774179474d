"""Study throughput on this machine: 10,000 hvp_009 symmetric trajectories and
1,000 asymmetric Monte Carlo samples; 1 → 2 thread scaling; the Dask path
(LocalCluster, processes) against the core's thread pool.

Run after a release install (`pip install .`): `python benchmarks/study.py`.
"""

from __future__ import annotations

import tempfile
import time
import warnings

from sabotsep import _core
from sabotsep.case import CaseWarning, load_case
from sabotsep.study import CasePatcher, Perturbation, default_perturbations
from sabotsep.study.defaults import DEFAULT_STATIONS_M
from sabotsep.study.executors import DaskExecutor, ThreadExecutor
from sabotsep.study.montecarlo import monte_carlo_case, sample_rows
from sabotsep.study.run import Study, run_study

SYMMETRIC_RUNS = 10_000
SCALING_RUNS = 2_000
MC_SAMPLES = 1_000
STATIONS = list(DEFAULT_STATIONS_M)


def symmetric_study(n: int) -> Study:
    patcher = CasePatcher(load_case("hvp_009"))
    perturb = [
        Perturbation("freestream.pressure", "uniform", {"low": "370 torr", "high": "500 torr"}),
    ]
    return Study("montecarlo", patcher, sample_rows(perturb, patcher, 1, n), chunk_size=250)


def asymmetric_study(n: int) -> Study:
    case = monte_carlo_case(load_case("hvp_009"), "asymmetric")
    patcher = CasePatcher(case)
    rows = sample_rows(default_perturbations(4), patcher, 2, n)
    return Study("montecarlo", patcher, rows, chunk_size=50)


def timed(label: str, runs: int, f) -> tuple[str, int, float, object]:
    start = time.perf_counter()
    out = f()
    return label, runs, time.perf_counter() - start, out


def main() -> None:
    warnings.simplefilter("ignore", CaseWarning)
    rows = []
    sym = symmetric_study(SYMMETRIC_RUNS)
    label, n, seconds, problems = timed(
        "build 10k problem JSON",
        SYMMETRIC_RUNS,
        lambda: [p for c in range(sym.n_chunks) for p in sym.problems(c)],
    )
    rows.append((label, n, seconds))
    for threads in (1, 2):
        subset = problems[:SCALING_RUNS]
        rows.append(
            timed(
                f"core batch, {threads} thread(s)",
                len(subset),
                lambda t=threads, s=subset: _core.simulate_batch(s, STATIONS, t),
            )[:3]
        )
    rows.append(
        timed(
            "core batch 10k, 2 threads",
            SYMMETRIC_RUNS,
            lambda: _core.simulate_batch(problems, STATIONS, 2),
        )[:3]
    )
    with tempfile.TemporaryDirectory() as tmp:
        rows.append(
            timed(
                "study 10k (threads, stored)",
                SYMMETRIC_RUNS,
                lambda: run_study(sym, f"{tmp}/t", ThreadExecutor(2)),
            )[:3]
        )
        from distributed import Client, LocalCluster

        with (
            LocalCluster(
                n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
            ) as cluster,
            Client(cluster) as client,
        ):
            client.run(lambda: _core.simulate_batch(problems[:4], STATIONS, 1))  # warm
            rows.append(
                timed(
                    "study 10k (Dask 2 workers)",
                    SYMMETRIC_RUNS,
                    lambda: run_study(sym, f"{tmp}/d", DaskExecutor(client)),
                )[:3]
            )
            asym = asymmetric_study(MC_SAMPLES)
            t_label, t_n, t_s, t_frame = timed(
                "MC 1k asymmetric (threads)",
                MC_SAMPLES,
                lambda: run_study(asym, f"{tmp}/at", ThreadExecutor(2)),
            )
            rows.append((t_label, t_n, t_s))
            rows.append(
                timed(
                    "MC 1k asymmetric (Dask)",
                    MC_SAMPLES,
                    lambda: run_study(asym, f"{tmp}/ad", DaskExecutor(client)),
                )[:3]
            )
            failed = int(t_frame["error"].notna().sum())
    print(f"{'what':34} {'runs':>6} {'s':>8} {'runs/s':>9}")
    for label, n, seconds in rows:
        print(f"{label:34} {n:6d} {seconds:8.2f} {n / seconds:9.1f}")
    by = {label: s for label, _, s in rows}
    print(
        f"1→2 thread speed-up: {by['core batch, 1 thread(s)'] / by['core batch, 2 thread(s)']:.2f}"
    )
    print(
        "Dask overhead vs threads, 10k symmetric: "
        f"{100 * (by['study 10k (Dask 2 workers)'] / by['study 10k (threads, stored)'] - 1):.1f} %"
    )
    print(
        "Dask overhead vs threads, 1k asymmetric: "
        f"{100 * (by['MC 1k asymmetric (Dask)'] / by['MC 1k asymmetric (threads)'] - 1):.1f} %"
    )
    if failed:
        print(
            f"note: {failed} of {MC_SAMPLES} asymmetric samples failed "
            f"(first error: {t_frame['error'].dropna().iloc[0][:120]})"
        )


if __name__ == "__main__":
    main()
