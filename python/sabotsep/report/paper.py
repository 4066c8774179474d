"""The paper's numerical study (Guillot & Reinecke 1995, §5), rerun.

Figure 9: one case, six time-stepping schemes. Figures 10–13: four shots, each with
the modified code, the original code and the analytical model. Then the paper's
qualitative claims, each measured on these runs with a criterion fixed here, before
any number is seen (docs/report.md). No physics: every number is read from
`sabotsep.simulate` or the analytical model.
"""

from __future__ import annotations

import shlex
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from sabotsep import __version__
from sabotsep.case import Case, load_case
from sabotsep.report.sources import (
    Curve,
    DataFile,
    MeasuredPoint,
    analytic_curve,
    load_measurements,
)
from sabotsep.results import SimulationResult
from sabotsep.simulation import simulate

# The petals of a symmetric discard move alike; the first stands for all.
PETAL = "petal1"

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
NOT_EVALUATED = "not evaluated"

# Criteria of the qualitative claims, fixed before running (docs/report.md §Claims).
SIMILAR_ANGLE_FRACTION = 0.20  # "nearly the same" angular displacement: within 20 %
AGREEMENT_FRACTION = 0.01  # Figure 9's "agree": curves within 1 % of the largest value


@dataclass(frozen=True)
class Scheme:
    """A time-stepping scheme of Figure 9. The paper's "n-th order" names the
    Fehlberg pair n(n+1) that propagates the n-th order solution."""

    key: str
    label: str
    method: str
    controller: str
    paper_steps: int

    @property
    def is_old(self) -> bool:
        return self.controller == "halving"


FIGURE9_CASE = "hvp_009"
# The largest step of the "capped" runs: the case layer's default before the
# tolerance alone set the step (model.md §3.8).
FIGURE9_CAP = "1e-4 s"
FIGURE9_SCHEMES = (
    Scheme("old_rkf56", "old 5th order, doubling/halving", "rkf56", "halving", 189),
    Scheme("new_rkf23", "new 2nd order", "rkf23", "standard", 125),
    Scheme("new_rkf56", "new 5th order", "rkf56", "standard", 141),
    Scheme("new_rkf67", "new 6th order", "rkf67", "standard", 152),
    Scheme("new_rkf78", "new 7th order", "rkf78", "standard", 188),
    Scheme("new_rkf89", "new 8th order", "rkf89", "standard", 139),
)


@dataclass(frozen=True)
class Shot:
    """One of the paper's Figures 10–13."""

    figure: int
    case: str
    sabot: str
    pressure_torr: float
    with_original: bool

    @property
    def name(self) -> str:
        return f"{self.sabot}, {self.pressure_torr:g} torr"

    @property
    def title(self) -> str:
        return f"Figure {self.figure}: {self.name}"


SHOTS = (
    Shot(10, "hvp_009", "HVP_009", 380, True),
    Shot(11, "hvp_015", "HVP_015", 370, True),
    Shot(12, "hvp_015_430", "HVP_015", 430, True),
    # The paper ran HVP_016 with the modified code only: its three-segment scoop
    # cannot be given to the original code.
    Shot(13, "hvp_016", "HVP_016", 500, False),
)


@dataclass
class Run:
    """One simulation: what was asked, what it used (resolved case) and what it gave."""

    key: str
    label: str
    case: Case
    result: SimulationResult
    seconds: float

    @property
    def curve(self) -> Curve:
        track = self.result.body(PETAL)
        return Curve(
            self.label,
            track["x_m"].to_numpy(dtype=float),
            track["dr_m"].to_numpy(dtype=float),
            track["alpha_deg"].to_numpy(dtype=float),
        )

    @property
    def steps(self) -> int:
        return int(self.result.summary["n_steps"])

    @property
    def rejected(self) -> int:
        return int(self.result.summary["n_rejected"])

    @property
    def fevals(self) -> int:
        return int(self.result.summary["n_fevals"])


def run_case(key: str, label: str, case_name: str, overrides: Mapping[str, Any]) -> Run:
    case = load_case(case_name)
    if overrides:
        case = case.with_overrides(dict(overrides))
    resolved = case.resolved()
    start = time.perf_counter()
    result = simulate(resolved)
    return Run(key, label, resolved, result, time.perf_counter() - start)


# Tolerances of the supplementary sweep (rtol; atol keeps the case's atol/rtol ratio).
SWEEP_RTOLS = (1e-5, 1e-7, 1e-9)


@dataclass
class Figure9:
    """The six schemes on one case. `runs` is the comparison itself: the case's
    tolerance with the largest step lifted to the run's length, so that the
    controller alone sets the step (docs/report.md §Figure 9). `capped` are the same
    schemes with a largest step of FIGURE9_CAP; `sweep` the step counts at tighter
    tolerances."""

    runs: list[tuple[Scheme, Run]]
    capped: list[tuple[Scheme, Run]]
    sweep: list[tuple[float, list[tuple[Scheme, Run]]]]
    case_max_step: str
    spread_dr_m: float  # largest difference between any two schemes' Δr at one x
    spread_alpha_deg: float
    largest_dr_m: float  # largest |Δr| of any scheme, the scale of "agree"
    largest_alpha_deg: float

    @property
    def old(self) -> tuple[Scheme, Run]:
        return next(pair for pair in self.runs if pair[0].is_old)

    @property
    def new(self) -> list[tuple[Scheme, Run]]:
        return [pair for pair in self.runs if not pair[0].is_old]

    @property
    def all_runs(self) -> list[Run]:
        extra = [p for _, pairs in self.sweep if pairs is not self.runs for p in pairs]
        return [r for _, r in self.runs + self.capped + extra]


def largest_spread(curves: list[Curve]) -> tuple[float, float]:
    """The largest difference between any two curves at one downrange distance, for
    Δr and α, on the first curve's x samples inside the range all curves share
    (docs/model.md §11.2)."""
    low = max(c.x_m[0] for c in curves)
    high = min(c.x_m[-1] for c in curves)
    x = curves[0].x_m[(curves[0].x_m >= low) & (curves[0].x_m <= high)]
    dr = np.array([np.interp(x, c.x_m, c.dr_m) for c in curves])
    alpha = np.array([np.interp(x, c.x_m, c.alpha_deg) for c in curves])
    return float(np.ptp(dr, axis=0).max()), float(np.ptp(alpha, axis=0).max())


def _schemes(case_name: str, tag: str, overrides: Mapping[str, Any]) -> list[tuple[Scheme, Run]]:
    return [
        (
            s,
            run_case(
                f"figure9_{tag}_{s.key}",
                s.label,
                case_name,
                {"solver.method": s.method, "solver.controller": s.controller, **overrides},
            ),
        )
        for s in FIGURE9_SCHEMES
    ]


def figure9(
    case_name: str = FIGURE9_CASE,
    overrides: Mapping[str, Any] | None = None,
    sweep: bool = True,
) -> Figure9:
    """Figure 9's schemes on a case; `overrides` (model choices) apply to every run;
    without `sweep` only the comparison runs (no capped runs, no tolerance sweep)."""
    extra = dict(overrides or {})
    case = load_case(case_name)
    resolved = (case.with_overrides(extra) if extra else case).resolved()
    solver = resolved.to_dict()["solver"]
    core_solver = resolved.core_dict()["solver"]
    lifted = {**extra, "solver.max_step": f"{core_solver['end_time']!r} s"}
    runs = _schemes(case_name, "free", lifted)
    capped = (
        _schemes(case_name, "capped", {**extra, "solver.max_step": FIGURE9_CAP}) if sweep else []
    )
    ratio = solver["atol"] / solver["rtol"]
    rtols = SWEEP_RTOLS if sweep else ()
    sweeps = [(solver["rtol"], runs)] + [
        (
            rtol,
            _schemes(
                case_name,
                f"rtol{rtol:.0e}",
                {**lifted, "solver.rtol": rtol, "solver.atol": rtol * ratio},
            ),
        )
        for rtol in rtols
        if rtol != solver["rtol"]
    ]
    curves = [r.curve for _, r in runs]
    spread_dr, spread_alpha = largest_spread(curves)
    return Figure9(
        runs,
        capped,
        sweeps,
        FIGURE9_CAP,
        spread_dr,
        spread_alpha,
        max(float(np.abs(c.dr_m).max()) for c in curves),
        max(float(np.abs(c.alpha_deg).max()) for c in curves),
    )


@dataclass
class Comparison:
    """One of Figures 10–13: the models side by side, and the points measured."""

    shot: Shot
    modified: Run
    original: Run | None
    analytic: Curve | None
    measured: list[MeasuredPoint]
    analytic_error: str | None = None  # why the analytical model gave no curve

    @property
    def curves(self) -> list[Curve]:
        runs = [r for r in (self.modified, self.original) if r is not None]
        return [r.curve for r in runs] + ([self.analytic] if self.analytic else [])

    @property
    def station_x_m(self) -> float:
        """The last station: the farthest measured point inside every curve's range,
        or without measurements the end of the range all curves share (§11.3)."""
        end = min(c.x_m[-1] for c in self.curves)
        inside = [p.x_m for p in self.measured if p.x_m <= end]
        return max(inside) if inside else end


def comparison(
    shot: Shot, measured: list[MeasuredPoint], overrides: Mapping[str, Any] | None = None
) -> Comparison:
    """One shot's runs; `overrides` (model choices) apply to both codes' runs."""
    extra = dict(overrides or {})
    modified = run_case(
        f"figure{shot.figure}_modified",
        "modified code",
        shot.case,
        {"models.preset": "modified", **extra},
    )
    original = (
        run_case(
            f"figure{shot.figure}_original",
            "original code",
            shot.case,
            {"models.preset": "original", **extra},
        )
        if shot.with_original
        else None
    )
    try:
        analytic, analytic_error = analytic_curve(modified.case), None
    except (ValueError, RuntimeError, ArithmeticError) as err:  # shown on the page
        analytic, analytic_error = None, f"{type(err).__name__}: {err}"
    return Comparison(
        shot,
        modified,
        original,
        analytic,
        [p for p in measured if p.belongs_to(shot.case)],
        analytic_error,
    )


@dataclass
class Claim:
    """One of the paper's statements, the criterion it is measured by, the numbers
    and the verdict."""

    claim: str
    source: str
    criterion: str
    numbers: list[str]
    verdict: str


def _verdict(holds: list[bool]) -> str:
    if not holds:
        return NOT_EVALUATED
    return REPRODUCED if all(holds) else NOT_REPRODUCED


def _mark(holds: bool) -> str:
    return " — holds" if holds else " — does not hold"


def _mm(dr_m: float) -> str:
    return f"{1e3 * dr_m:.2f} mm"


def claims(fig9: Figure9, comparisons: list[Comparison]) -> list[Claim]:
    """The paper's claims measured by the criteria of docs/model.md §11.4."""
    with_original = [c for c in comparisons if c.original is not None]
    out = []

    numbers, holds = [], []
    for c in with_original:
        x = c.station_x_m
        mod, orig = c.modified.curve.at(x)[0], c.original.curve.at(x)[0]  # type: ignore[union-attr]
        holds.append(mod < orig)
        numbers.append(
            f"{c.shot.case} at x = {x:.2f} m: modified {_mm(mod)}, original {_mm(orig)}"
            + _mark(holds[-1])
        )
    out.append(
        Claim(
            "The modified code predicts less radial displacement than the original code.",
            "§5, Figures 10–12; conclusions",
            "Δr(modified) < Δr(original) at the last station, in every shot run with both",
            numbers,
            _verdict(holds),
        )
    )

    numbers, holds = [], []
    for c in with_original:
        x = c.station_x_m
        mod, orig = c.modified.curve.at(x)[1], c.original.curve.at(x)[1]  # type: ignore[union-attr]
        relative = abs(mod - orig) / abs(orig) if orig != 0 else float("inf")
        holds.append(relative <= SIMILAR_ANGLE_FRACTION)
        numbers.append(
            f"{c.shot.case} at x = {x:.2f} m: modified {mod:.2f}°, original {orig:.2f}° "
            f"({100 * relative:.1f} % apart)" + _mark(holds[-1])
        )
    out.append(
        Claim(
            "The modified and original codes predict nearly the same angular displacement.",
            "§5, Figures 10–12",
            f"|α(modified) − α(original)| ≤ {100 * SIMILAR_ANGLE_FRACTION:.0f} % of "
            "|α(original)| at the last station, in every shot run with both",
            numbers,
            _verdict(holds),
        )
    )

    for index, (quantity, word, symbol, relation) in enumerate(
        (("radial", "less", "Δr", "<"), ("angular", "more", "α", ">"))
    ):
        numbers, holds = [], []
        for c in comparisons:
            if c.analytic is None:
                if c.analytic_error:
                    numbers.append(f"{c.shot.case}: the analytical model failed")
                continue
            x = c.station_x_m
            code, model = c.modified.curve.at(x)[index], c.analytic.at(x)[index]
            holds.append(bool(model < code) if index == 0 else bool(model > code))
            fmt = _mm if index == 0 else (lambda v: f"{v:.2f}°")
            numbers.append(
                f"{c.shot.case} at x = {x:.2f} m: analytical {fmt(model)}, code {fmt(code)}"
                + _mark(holds[-1])
            )
        if not numbers:
            numbers = ["the analytical model is not available in this sabotsep"]
        # "In every shot": a shot without the analytical curve leaves the claim open.
        complete = all(c.analytic is not None for c in comparisons)
        out.append(
            Claim(
                f"The analytical model predicts {word} {quantity} displacement than the code.",
                "§5, Figures 10–13",
                f"{symbol}(analytical) {relation} {symbol}(modified code) at the last station, "
                "in every shot",
                numbers,
                _verdict(holds) if complete else NOT_EVALUATED,
            )
        )

    old_scheme, old_run = fig9.old
    numbers = [f"{old_scheme.label}: {old_run.steps} accepted steps"]
    holds = []
    for s, r in fig9.new:
        holds.append(r.steps < old_run.steps)
        numbers.append(f"{s.label} ({s.method}): {r.steps}")
    out.append(
        Claim(
            "The error-controlled schemes take fewer time steps than doubling/halving.",
            "§5, Figure 9",
            "accepted steps of each new scheme < accepted steps of the old scheme",
            numbers,
            _verdict(holds),
        )
    )

    fewest = min(fig9.runs, key=lambda pair: pair[1].steps)
    second = next(pair for pair in fig9.new if pair[0].method == "rkf23")
    out.append(
        Claim(
            "The 2nd-order scheme takes the fewest time steps.",
            "§5, Figure 9",
            "accepted steps of rkf23 ≤ those of every other scheme",
            [f"rkf23: {second[1].steps}; fewest: {fewest[0].label} with {fewest[1].steps}"],
            _verdict([all(second[1].steps <= r.steps for _, r in fig9.runs)]),
        )
    )

    out.append(
        Claim(
            "The new schemes' results agree with the old scheme's.",
            "§5, Figure 9",
            f"largest difference between any two schemes ≤ {100 * AGREEMENT_FRACTION:.0f} % of "
            "the largest value, for Δr and for α",
            [
                f"Δr: {1e3 * fig9.spread_dr_m:.3g} mm of {_mm(fig9.largest_dr_m)}",
                f"α: {fig9.spread_alpha_deg:.3g}° of {fig9.largest_alpha_deg:.2f}°",
            ],
            _verdict(
                [
                    fig9.spread_dr_m <= AGREEMENT_FRACTION * fig9.largest_dr_m,
                    fig9.spread_alpha_deg <= AGREEMENT_FRACTION * fig9.largest_alpha_deg,
                ]
            ),
        )
    )
    return out


@dataclass
class Study:
    figure9: Figure9
    comparisons: list[Comparison]
    claims: list[Claim]
    data: list[DataFile]
    unplaced: list[MeasuredPoint]  # points whose case is none of the shots'
    version: str = __version__
    started: str = ""
    seconds: float = 0.0
    runs: list[Run] = field(default_factory=list)
    # The open readings' spread on Figure 9's case (report/readings.py); None if not run.
    readings: Any = None

    def command(self, out_dir: str | Path = "DIR") -> str:
        """The command line that regenerates this report into out_dir."""
        words = ["sabotsep", "report", "paper", "--out", str(out_dir)]
        for item in self.data:
            words += ["--data", str(item)]
        return shlex.join(words)


SHOT_CASES = tuple(shot.case for shot in SHOTS)


def data_files(
    data: str | Path | DataFile | Sequence[str | Path | DataFile] | None,
) -> list[DataFile]:
    """Measurement files as given: one or many, each `FILE`, `CASE=FILE` or a DataFile."""
    if data is None:
        return []
    items = [data] if isinstance(data, str | Path | DataFile) else list(data)
    return [d if isinstance(d, DataFile) else DataFile.parse(d, SHOT_CASES) for d in items]


def paper_study(
    data: str | Path | DataFile | Sequence[str | Path | DataFile] | None = None,
    with_readings: bool = True,
    done: Callable[[str], None] | None = None,
) -> Study:
    """Rerun the paper's study: Figure 9, Figures 10–13, the claims, and the open
    readings' spread on Figure 9's case. `data`: the measurement files (`FILE` or
    `CASE=FILE`, see DataFile). `done(stage)` after each of `paper_stages()`
    (a progress bar's step)."""
    from sabotsep.report.readings import readings

    step = done if done is not None else (lambda stage: None)
    started = datetime.now(UTC).isoformat(timespec="seconds")
    start = time.perf_counter()
    files = data_files(data)
    measured = [p for f in files for p in load_measurements(f)]
    fig9 = figure9()
    step("Figure 9")
    comparisons = []
    for shot in SHOTS:
        comparisons.append(comparison(shot, measured))
        step(shot.case)
    runs = fig9.all_runs + [
        r for c in comparisons for r in (c.modified, c.original) if r is not None
    ]
    unplaced = [p for p in measured if not any(p.belongs_to(case) for case in SHOT_CASES)]
    found = readings(FIGURE9_CASE) if with_readings else None
    step("readings")
    return Study(
        fig9,
        comparisons,
        claims(fig9, comparisons),
        files,
        unplaced,
        started=started,
        seconds=time.perf_counter() - start,
        runs=runs,
        readings=found,
    )


def paper_stages(with_readings: bool = True) -> list[str]:
    """What `paper_study` reports as done, in order."""
    return ["Figure 9", *(shot.case for shot in SHOTS)] + (["readings"] if with_readings else [])
