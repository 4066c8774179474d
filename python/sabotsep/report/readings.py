"""The readings study: which open reading of the paper produced a number, and how
much it matters (docs/model.md §14).

A *reading* is a set of model choices that the paper leaves open (§14 names each).
The study runs the default reading, every alternative one at a time, and the cross
product of the choices that move results most; for each it records the
trajectory at fixed stations and measures the paper's trends with the same
criteria as the paper report (`report.paper.claims`, one home). No physics here:
every number is read from `sabotsep.simulate` and the analytical model.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sabotsep.case import MODEL_CHOICES, Case, load_case
from sabotsep.report.paper import (
    NOT_REPRODUCED,
    SHOTS,
    Claim,
    Comparison,
    Figure9,
    Run,
    Shot,
    claims,
    comparison,
    figure9,
)

# The choices the paper leaves open (docs/model.md §14), in the order shown.
OPEN_CHOICES = ("attached_corner", "scoop_loading", "contact", "reference_pressure", "pulse_base")
# Those that move results most: run as a full cross product.
CROSSED = ("scoop_loading", "contact", "reference_pressure")
STATIONS_M = (1.0, 2.0, 3.0, 4.0, 5.0)

# The paper's trends and Figure 9's claim, by the index of their Claim in
# `report.paper.claims`.
TRENDS = (
    ("a: modified Δr < original Δr", 0),
    ("b: modified α ≈ original α", 1),
    ("c: analytical Δr < code Δr", 2),
    ("c: analytical α > code α", 3),
    ("Fig. 9: error control fewer steps than doubling/halving", 4),
)


# Why a trend can fail under the defaults (docs/model.md §14.2), shown with
# the trends the default reading does not reproduce.
WHY_NOT = {
    "c: analytical α > code α": (
        "under cavity loading the code loads the scoop at the pitot pressure as the "
        "analytical model does (eq. 44), about the same aft pivot, so the two rotate "
        "nearly alike; the code's underside, side faces and leeward faces add a little pitch"
    ),
    "Fig. 9: error control fewer steps than doubling/halving": (
        "with the exact contact the motion is smooth and every scheme takes about ten "
        "steps; the paper's step counts are those of the deck's stiff contact springs "
        "(contact = springs), under which the claim holds"
    ),
    "b: modified α ≈ original α": (
        "under the literal loading the two codes' scoops carry different attached-shock "
        "moments; the cavity loading, a uniform pressure, depends only on their shared edges"
    ),
}


@dataclass(frozen=True)
class Reading:
    """A named set of model choices; `choices` holds only what differs from the
    case's own (preset) reading."""

    name: str
    choices: tuple[tuple[str, str], ...]

    @property
    def overrides(self) -> dict[str, str]:
        return {f"models.{key}": value for key, value in self.choices}


def choice_names() -> dict[str, list[str]]:
    """The valid names of every open choice, as the core lists them."""
    return {key: list(MODEL_CHOICES[f"models.{key}"]) for key in OPEN_CHOICES}


def default_reading(case: Case) -> dict[str, str]:
    """The value of every open choice in the case as it runs (its preset expanded)."""
    models = case.run_choices()["models"]
    return {key: str(models[key]) for key in OPEN_CHOICES}


def readings_of(default: Mapping[str, str]) -> list[Reading]:
    """The default, each alternative one at a time, then the cross product of
    `CROSSED`; each distinct set of choices once."""
    names = choice_names()
    sets: list[dict[str, str]] = [{}]
    for key in OPEN_CHOICES:
        sets += [{key: v} for v in names[key] if v != default[key]]
    for values in itertools.product(*(names[key] for key in CROSSED)):
        sets.append({k: v for k, v in zip(CROSSED, values, strict=True) if v != default[k]})
    out: list[Reading] = []
    seen: set[tuple[tuple[str, str], ...]] = set()
    for choice in sets:
        signature = tuple(sorted(choice.items()))
        if signature in seen:
            continue
        seen.add(signature)
        name = "default" if not choice else ", ".join(f"{k}={v}" for k, v in choice.items())
        out.append(Reading(name, tuple((k, choice[k]) for k in OPEN_CHOICES if k in choice)))
    return out


@dataclass
class ReadingRun:
    """One reading: its runs, the paper's claims measured on them."""

    reading: Reading
    choices: dict[str, str]  # every open choice, as run
    comparison: Comparison
    figure9: Figure9
    claims: list[Claim]

    @property
    def modified(self) -> Run:
        return self.comparison.modified

    def row(self) -> dict[str, Any]:
        curve = self.modified.curve
        track = self.modified.result.body("petal1")
        summary = self.modified.result.summary
        row: dict[str, Any] = {"reading": self.reading.name, **self.choices}
        end = float(curve.x_m[-1])
        for x in (*STATIONS_M, end):
            label = "end" if x == end else f"{x:g}m"
            dr, alpha = curve.at(x) if x <= end else (None, None)
            row[f"dr_mm@{label}"] = None if dr is None else 1e3 * dr
            row[f"alpha_deg@{label}"] = alpha
        row["end_x_m"] = end
        margin = float(track["switch_margin_N"].iloc[0])
        radial = float(track["Fy_body_N"].iloc[0])
        row["free_flight_x_m"] = summary.get("free_flight_first_x_m")
        row["switch_margin_t0_N"] = margin
        row["switch_margin_t0_fraction"] = margin / abs(radial) if radial else None
        row["n_steps"] = int(summary["n_steps"])
        if self.comparison.original is not None:
            original = self.comparison.original.curve
            odr, oalpha = original.at(min(end, float(original.x_m[-1])))
            row["original_dr_mm@end"] = 1e3 * odr
            row["original_alpha_deg@end"] = oalpha
        for label, index in TRENDS:
            row[f"trend {label}"] = self.claims[index].verdict
        return row


@dataclass
class ReadingsStudy:
    case: str
    runs: list[ReadingRun]
    seconds: float

    @property
    def default(self) -> ReadingRun:
        return self.runs[0]

    def failing_under_default(self) -> list[str]:
        """The trends (their labels) the default reading does not reproduce."""
        return [
            label for label, index in TRENDS if self.default.claims[index].verdict == NOT_REPRODUCED
        ]

    def table(self) -> Any:
        import pandas as pd

        return pd.DataFrame([r.row() for r in self.runs])

    def trends(self) -> Any:
        import pandas as pd

        return pd.DataFrame(
            [
                {
                    "reading": r.reading.name,
                    "trend": label,
                    "verdict": r.claims[index].verdict,
                    "numbers": "; ".join(r.claims[index].numbers),
                }
                for r in self.runs
                for label, index in TRENDS
            ]
        )

    def figure(self) -> Any:
        """Δr and α against x: every reading in grey, their band shaded, the
        default reading in black."""
        from matplotlib.figure import Figure

        fig = Figure(figsize=(10, 4.2), layout="constrained")
        axes = fig.subplots(1, 2)
        default = self.default.modified.curve
        x = default.x_m
        curves = [r.modified.curve for r in self.runs]
        for ax, index, scale, label in (
            (axes[0], 0, 1e3, "radial displacement of the cg Δr (mm)"),
            (axes[1], 1, 1.0, "pitch α (deg)"),
        ):
            values = np.array(
                [
                    np.interp(x, c.x_m, (c.dr_m, c.alpha_deg)[index], right=np.nan) * scale
                    for c in curves
                ]
            )
            for row in values[1:]:
                ax.plot(x, row, color="0.7", lw=0.7)
            ax.fill_between(
                x,
                np.nanmin(values, axis=0),
                np.nanmax(values, axis=0),
                color="tab:blue",
                alpha=0.15,
                label=f"band of {len(curves)} readings",
            )
            ax.plot(x, values[0], color="black", lw=1.8, label="default reading")
            switch = self.default.modified.result.summary.get("free_flight_first_x_m")
            if switch is not None:
                ax.axvline(switch, color="tab:orange", ls="--", lw=1, label="free flight (default)")
            ax.set_xlabel("downrange distance x (m)")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[0].legend(loc="upper left", fontsize=8)
        fig.suptitle(f"{self.case}: the spread of the paper's open readings (modified code)")
        return fig

    def save(self, out_dir: str | Path) -> list[Path]:
        """Write readings.csv, trends.csv and readings.png into out_dir."""
        from sabotsep.files import write_text
        from sabotsep.plotting import save_figure

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = [out / "readings.csv", out / "trends.csv", out / "readings.png"]
        write_text(paths[0], self.table().to_csv(index=False))
        write_text(paths[1], self.trends().to_csv(index=False))
        save_figure(self.figure(), paths[2])
        return paths


def _shot(case_name: str) -> Shot:
    """The paper's shot of this case, or one built for a case of the user's."""
    for shot in SHOTS:
        if shot.case == case_name:
            return shot
    return Shot(0, case_name, case_name, float("nan"), True)


def readings(
    case: str | Path = "hvp_009",
    only: Sequence[Reading] | None = None,
) -> ReadingsStudy:
    """Run the readings study on a case (a built-in name or a case file)."""
    start = time.perf_counter()
    name = str(case)
    base = load_case(name)
    shot = _shot(name)
    runs = []
    for reading in only if only is not None else readings_of(default_reading(base)):
        overrides = reading.overrides
        comp = comparison(shot, [], overrides)
        fig9 = figure9(name, overrides, sweep=False)
        # A shot without the original code leaves trends a and b not evaluated.
        found = claims(fig9, [comp])
        runs.append(ReadingRun(reading, default_reading(comp.modified.case), comp, fig9, found))
    return ReadingsStudy(name, runs, time.perf_counter() - start)
