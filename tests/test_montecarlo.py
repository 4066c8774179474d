"""Monte Carlo: reproducible draws, the distributions, statistics, resume,
and identical results whatever runs the chunks."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pyarrow.feather as feather
import pyarrow.parquet as pq
import pytest
from scipy import stats

from sabotsep.case import load_case
from sabotsep.cli import main
from sabotsep.study import CasePatcher, Perturbation, StudyError, default_perturbations
from sabotsep.study.executors import ProcessExecutor, ThreadExecutor
from sabotsep.study.montecarlo import load_perturbations, monte_carlo_case, sample_rows
from sabotsep.study.run import Study, StudyInterrupted, run_study
from sabotsep.study.stats import describe, sensitivity
from sabotsep.study.store import ChunkStore

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

PERTURB = [
    Perturbation("freestream.pressure", "normal", {"std": "20 torr"}),
    Perturbation("initial.pitch_rate", "uniform", {"low": "0 rad/s", "high": "300 rad/s"}),
    Perturbation("petal.mass", "triangular", {"rel_half_width": 0.01}),
]


def _symmetric_study(n: int, chunk: int) -> Study:
    patcher = CasePatcher(load_case("hvp_009"))
    rows = sample_rows(PERTURB, patcher, seed=7, count=n)
    return Study("montecarlo", patcher, rows, chunk_size=chunk)


def test_a_sample_is_the_same_whatever_the_sample_count():
    patcher = CasePatcher(load_case("hvp_009"))
    few = sample_rows(PERTURB, patcher, seed=11, count=3)
    many = sample_rows(PERTURB, patcher, seed=11, count=50)
    assert few == many[:3]
    assert sample_rows(PERTURB, patcher, seed=12, count=3) != few


def test_draws_follow_their_distributions():
    """Kolmogorov–Smirnov against SciPy's distributions (fixed seed)."""
    patcher = CasePatcher(load_case("hvp_009"))
    rows = pd.DataFrame(sample_rows(PERTURB, patcher, seed=1, count=3000))
    p0 = patcher.nominal("freestream.pressure")
    m0 = patcher.nominal("petal.mass")
    assert patcher.unit_of("freestream.pressure") == "torr"
    tests = [
        ("freestream.pressure", stats.norm(p0, 20).cdf),
        ("initial.pitch_rate", stats.uniform(0, 300).cdf),
        ("petal.mass", stats.triang(0.5, loc=0.99 * m0, scale=0.02 * m0).cdf),
    ]
    for path, cdf in tests:
        assert stats.kstest(rows[path], cdf).pvalue > 1e-3, path


def test_bad_perturbations_are_named(tmp_path):
    patcher = CasePatcher(load_case("hvp_009"))
    with pytest.raises(StudyError, match="low = 2.0, high = 1.0"):
        Perturbation("petal.mass", "uniform", {"low": 2, "high": 1}).bounds(patcher)
    with pytest.raises(StudyError, match="std = -1.0"):
        Perturbation("petal.mass", "normal", {"std": -1}).bounds(patcher)
    bad = tmp_path / "p.toml"
    bad.write_text('[[perturb]]\npath = "petal.mass"\ndistribution = "cauchy"\n')
    with pytest.raises(StudyError, match="cauchy"):
        load_perturbations(bad)
    good = tmp_path / "p.json"
    good.write_text(json.dumps({"perturb": [{"path": "petal.mass", "distribution": "nominal"}]}))
    assert load_perturbations(good)[0].bounds(patcher) == {"value": patcher.nominal("petal.mass")}


def test_default_set_gives_asymmetric_problems_with_per_petal_draws():
    case = monte_carlo_case(load_case("hvp_009"), "asymmetric")
    patcher = CasePatcher(case)
    rows = sample_rows(default_perturbations(4), patcher, seed=3, count=5)
    problem = patcher.problem(rows[2])
    assert problem["simulation"]["discard"] == "asymmetric"
    delays = problem["initial"]["release_delay"]
    assert len(delays) == 4 and delays[0] == 0 and len(set(delays)) == 4
    assert all(0 <= d <= 10e-6 for d in delays)
    # only the petal not held starts with a rate (a held petal starts at rest)
    assert problem["initial"]["pitch_rates"] == [rows[2]["initial.pitch_rates[0]"], 0, 0, 0]


def test_default_set_for_symmetric_discard_draws_the_common_pitch_rate(tmp_path):
    # Symmetric discard has no per-petal fields to perturb.
    (only,) = default_perturbations(4, "symmetric")
    assert only.path == "initial.pitch_rate"
    out = tmp_path / "mc"
    argv = ["montecarlo", "hvp_009", "--samples", "3", "--seed", "1", "--out", str(out)]
    assert main(argv + ["--discard", "symmetric", "--set", "solver.end_time=0.3 ms"]) == 0
    samples = pd.read_parquet(out / "samples.parquet")
    assert samples["error"].isna().all(), samples["error"].dropna().tolist()
    rate = load_case("hvp_009").initial.pitch_rate.to("rad/s").magnitude
    drawn = samples["initial.pitch_rate"]
    assert ((drawn >= rate) & (drawn <= rate + 40.0)).all() and drawn.nunique() == 3


def test_default_asymmetric_samples_run_and_disturb_the_rod(tmp_path):
    out = tmp_path / "mc"
    argv = ["montecarlo", "hvp_009", "--samples", "4", "--seed", "1", "--out", str(out)]
    assert main(argv + ["--set", "solver.end_time=0.5 ms"]) == 0
    samples = pd.read_parquet(out / "samples.parquet")
    assert samples["error"].isna().all(), samples["error"].dropna().tolist()
    assert (samples["rod_transverse_velocity_m_s"] > 0).all()


def test_confidence_intervals_cover_at_their_level():
    """Coverage over repeated normal samples of 30: near 95 % (binomial 3σ)."""
    rng = np.random.default_rng(5)
    trials, hits_mean, hits_std, hits_median = 400, 0, 0, 0
    for _ in range(trials):
        d = describe(rng.normal(2.0, 3.0, 30))
        hits_mean += d["mean_ci"][0] <= 2.0 <= d["mean_ci"][1]
        hits_std += d["std_ci"][0] <= 3.0 <= d["std_ci"][1]
        ci = d["percentiles"]["p50"]["ci"]
        hits_median += ci[0] <= 2.0 <= ci[1]
    band = 3 * np.sqrt(0.95 * 0.05 / trials)
    assert abs(hits_mean / trials - 0.95) < band
    assert abs(hits_std / trials - 0.95) < band
    assert hits_median / trials > 0.95 - band  # order-statistic CIs are conservative


def test_sensitivity_ranks_the_input_that_matters_first():
    rng = np.random.default_rng(2)
    frame = pd.DataFrame({"a": rng.normal(size=200), "b": rng.normal(size=200)})
    frame["y"] = np.exp(frame["a"]) + 0.1 * frame["b"]
    ranking = sensitivity(frame, ["b", "a"], "y")
    assert [r["input"] for r in ranking] == ["a", "b"]


def test_serial_threads_processes_identical_and_resume_loses_nothing(tmp_path):
    serial = run_study(_symmetric_study(12, 3), tmp_path / "serial", ThreadExecutor(1))
    threads = run_study(_symmetric_study(12, 3), tmp_path / "threads", ThreadExecutor(2))
    procs = ProcessExecutor(2)
    try:
        processes = run_study(_symmetric_study(12, 3), tmp_path / "procs", procs)
    finally:
        procs.close()
    pd.testing.assert_frame_equal(serial, threads)
    pd.testing.assert_frame_equal(serial, processes)
    assert serial["free_flight_last_x_m"].nunique() >= 8  # the draws reached the core

    out = tmp_path / "resumed"
    with pytest.raises(StudyInterrupted):
        run_study(_symmetric_study(12, 3), out, ThreadExecutor(2), stop_after_chunks=2)
    assert len(list((out / "chunks").glob("*.arrow"))) == 2
    with pytest.raises(StudyError, match="--resume"):
        run_study(_symmetric_study(12, 3), out)
    with pytest.raises(StudyError, match="differs"):
        run_study(_symmetric_study(11, 3), out, resume=True)
    resumed = run_study(_symmetric_study(12, 3), out, ThreadExecutor(2), resume=True)
    pd.testing.assert_frame_equal(serial, resumed)
    # the table returned (this process's chunks kept in memory) is the one on disk
    stored = ChunkStore(tmp_path / "serial", _symmetric_study(12, 3).definition(), resume=True)
    pd.testing.assert_frame_equal(serial, stored.assemble())

    # a folder written before the chunks were Arrow files resumes from its Parquet chunks
    legacy = tmp_path / "legacy"
    with pytest.raises(StudyInterrupted):
        run_study(_symmetric_study(12, 3), legacy, ThreadExecutor(2), stop_after_chunks=2)
    for chunk in (legacy / "chunks").glob("*.arrow"):
        pq.write_table(feather.read_table(chunk), chunk.with_suffix(".parquet"))
        chunk.unlink()
    with open(legacy / "chunks" / "chunk-000000.parquet", "rb") as f:
        assert f.read(4) == b"PAR1"
    resumed = run_study(_symmetric_study(12, 3), legacy, ThreadExecutor(2), resume=True)
    pd.testing.assert_frame_equal(serial, resumed)
    assert {p.suffix for p in (legacy / "chunks").iterdir()} == {".parquet", ".arrow"}
    stored = ChunkStore(legacy, _symmetric_study(12, 3).definition(), resume=True)
    pd.testing.assert_frame_equal(serial, stored.assemble())


def test_montecarlo_command_writes_samples_statistics_and_plot(tmp_path):
    perturb = tmp_path / "p.toml"
    perturb.write_text(
        '[[perturb]]\npath = "freestream.pressure"\ndistribution = "normal"\nstd = "30 torr"\n'
        '[[perturb]]\npath = "petal.zsep"\ndistribution = "nominal"\n'
    )
    out = tmp_path / "mc"
    argv = ["montecarlo", "hvp_009", "--samples", "10", "--seed", "4", "--out", str(out)]
    assert main(argv + ["--perturb", str(perturb), "--discard", "symmetric"]) == 0
    samples = pd.read_parquet(out / "samples.parquet")
    assert len(samples) == len(pd.read_csv(out / "samples.csv")) == 10
    st = json.loads((out / "statistics.json").read_text())
    assert st["samples"] == 10 and st["failed"] == 0
    rod = st["outputs"]["rod_transverse_velocity_m_s"]
    assert rod["mean"] == 0.0 and rod["std"] == 0.0  # symmetric: the rod is undisturbed
    ff = st["outputs"]["free_flight_last_x_m"]
    assert ff["mean_ci"][0] <= ff["mean"] <= ff["mean_ci"][1]
    assert [r["input"] for r in ff["sensitivity"]] == ["freestream.pressure"]
    assert (out / "convergence.png").stat().st_size > 0


def test_plate_dispersion_picture_and_statistics(tmp_path):
    out = tmp_path / "mc"
    argv = ["montecarlo", "hvp_009", "--samples", "12", "--seed", "2", "--out", str(out)]
    argv += ["--set", "solver.end_time=0.5 ms", "--plate", "100 cm", "--station", "0.5"]
    assert main(argv) == 0
    png = out / "plate_1m_dispersion.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 1000
    study = json.loads((out / "study.json").read_text())
    assert study["stations_m"] == [0.5, 1.0]  # the plate joined the stations
    samples = pd.read_parquet(out / "samples.parquet")
    assert samples["error"].isna().all(), samples["error"].dropna().tolist()
    plate = json.loads((out / "statistics.json").read_text())["plates"]["1m"]
    assert plate["distance_m"] == 1.0 and plate["png"] == png.name
    assert list(plate["bodies"]) == ["petal1", "petal2", "petal3", "petal4", "rod"]
    rod = plate["bodies"]["rod"]
    assert rod["n"] == 12
    np.testing.assert_allclose(
        rod["mean_m"], samples[["rod_y_m@1m", "rod_z_m@1m"]].mean().to_numpy(), rtol=1e-12
    )
    # asymmetric release: the rod's jump on the plate scatters
    assert min(rod["std_m"]) > 0 and rod["ellipses"][0]["semi_axes_m"][0] > 0
    one, two = rod["ellipses"]
    assert (one["n_sigma"], two["n_sigma"]) == (1.0, 2.0)
    np.testing.assert_allclose(two["semi_axes_m"], 2 * np.asarray(one["semi_axes_m"]))
    cov = np.asarray(rod["covariance_m2"])
    np.testing.assert_allclose(
        sorted(np.linalg.eigvalsh(cov)), sorted(np.square(one["semi_axes_m"]))
    )
    petal = plate["bodies"]["petal1"]
    assert petal["n"] == 12 and np.hypot(*petal["mean_m"]) > 1e-3  # petals fly outward


def test_a_negative_plate_distance_is_refused(tmp_path, capsys):
    argv = ["montecarlo", "hvp_009", "--samples", "3", "--seed", "1", "--out", str(tmp_path)]
    assert main(argv + ["--plate=-1 m"]) != 0
    assert "--plate: '-1 m': expected a distance ≥ 0" in capsys.readouterr().err


def test_statistics_quantiles_agree_with_scipy_stats():
    # The study's statistics use scipy.special (cheaper to import); these
    # are the scipy.stats distributions they stand for.
    from scipy import stats

    from sabotsep.study.stats import binomial_quantile, spearman

    for n in (3, 30, 1000, 10_000):
        for q in (0.025, 0.5, 0.975):
            for p in (0.05, 0.5, 0.95):
                assert binomial_quantile(q, n, p) == int(stats.binom.ppf(q, n, p)), (q, n, p)
    rng = np.random.default_rng(3)
    x = rng.normal(size=50)
    y = np.round(x + rng.normal(size=50), 1)  # with ties
    rho, p = spearman(x, y)
    ref = stats.spearmanr(x, y)
    assert abs(rho - ref.statistic) < 1e-12 and abs(p - ref.pvalue) < 1e-12 * max(ref.pvalue, 1)
    d = describe(x)
    t = stats.t.ppf(0.975, 49)
    assert abs(d["mean_ci"][1] - (x.mean() + t * x.std(ddof=1) / np.sqrt(50))) < 1e-12
    chi_hi = stats.chi2.ppf(0.975, 49)
    assert abs(d["std_ci"][0] - x.std(ddof=1) * np.sqrt(49 / chi_hi)) < 1e-12


def test_the_failure_table_names_each_failures_kind(tmp_path):
    # One run finishes; one the core refuses (a spinning petal in the planar
    # form: a cross-field rule only the core checks); one stops early (its
    # step budget spent before the end).
    patcher = CasePatcher(load_case("hvp_009").with_overrides({"models.attitude": "planar"}))
    steps = patcher.nominal("solver.max_steps")
    rows = [
        {"petal.spin": 0.0, "solver.max_steps": steps},
        {"petal.spin": 50.0, "solver.max_steps": steps},
        {"petal.spin": 0.0, "solver.max_steps": 1.0},
    ]
    frame = run_study(Study("montecarlo", patcher, rows, chunk_size=3), tmp_path / "s")
    kinds = frame["error_kind"]
    assert kinds.isna()[0] and frame["error"].isna()[0]
    assert kinds[1] == "invalid_field" and "models.attitude" in frame["error"][1]
    assert kinds[2] == "run" and "step" in frame["error"][2], frame["error"][2]


@pytest.mark.parametrize("discard", ["symmetric", "asymmetric"])
def test_study_rows_are_the_full_runs_summaries_at_the_stations(discard):
    # A study's runs output only at the stations (model.md §12): the same
    # steps as a run with the full output table, so every scalar of its
    # summary is that run's exactly; its station values are the dense
    # output's. The reference for those is a full run on a grid 100× finer
    # (its linear interpolation 10⁴× closer to the trajectory); the study's
    # usual 10 µs grid differs from them by its own interpolation error,
    # Δt²·f''/8 = p(p−1)/8·(Δt/t)²·f for f growing as t^p: ≤ 2(Δt/t)²·f
    # for p ≤ 4.5 (the petals' drift across the axis grows faster than t²).
    from sabotsep import _core

    case = monte_carlo_case(load_case("hvp_009"), discard)
    patcher = CasePatcher(case)
    rows = sample_rows(default_perturbations(4, discard), patcher, seed=5, count=2)
    stations = [1.0, 3.0]
    study = Study("montecarlo", patcher, rows, stations_m=stations)
    table = run_study(study, None, ThreadExecutor(1))
    grid = _core.simulate_batch(study.problems(0), stations, 1)
    fine_case = case.with_overrides({"solver.output_interval": "0.1 us"})
    fine_patcher = CasePatcher(fine_case)
    fine = _core.simulate_batch([fine_patcher.problem_json(r) for r in rows], stations, 1)

    assert table["error"].isna().any()  # a finished run (one may strike the rod)
    assert "min_clearance_m" not in table  # reads the grid (docs/study.md)
    assert set(grid) - set(table) == {"min_clearance_m"}
    problem = patcher.problem(rows[0])
    dt, velocity = problem["solver"]["output_interval"], problem["projectile"]["velocity"]
    for name, values in grid.items():
        if name == "min_clearance_m":
            continue
        if name.startswith("error"):
            assert table[name].tolist() == list(values), name
            continue
        study_values = table[name].to_numpy()
        if name == "n_fevals":
            # The grid's rows read the dense output, whose extra stages the
            # station-only run forms only where it reads it (model.md §12).
            assert (study_values <= values).all() and (study_values > 0).all(), name
            continue
        if "@" not in name:
            assert np.array_equal(study_values, values, equal_nan=True), name
            continue
        x = float(name.split("@")[1].rstrip("m"))
        t = x / velocity
        np.testing.assert_allclose(study_values, fine[name], rtol=1e-7, atol=1e-12, err_msg=name)
        # The grid's linear interpolation errs relative to the motion's scale
        # (the petals' radial displacement there), not to a small sideways part.
        rtol = 2 * (dt / t) ** 2
        scale = np.nanmax(np.abs(grid[f"dr_max_m@{name.split('@')[1]}"]))
        np.testing.assert_allclose(study_values, values, rtol=rtol, atol=rtol * scale, err_msg=name)
