"""What `sabotsep.sweep()` and `sabotsep.montecarlo()` return: the table, the
per-station Dataset, the statistics and the figures of one study, shown
briefly in a notebook, and written to a folder as the command line writes it."""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sabotsep.files import PYTHON, FolderOptions, OutputFolder, replacing, write_text
from sabotsep.study.stations import station_names, stations_dataset
from sabotsep.study.store import write_csv, write_definition

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

    from sabotsep.case import Case
    from sabotsep.study.plots import StudyPlots

# The table's file name (parquet and csv) per kind of study.
TABLES = {"sweep": "results", "montecarlo": "samples"}
STATISTICS_JSON = "statistics.json"
CONVERGENCE_PNG = "convergence.png"


class StudyFailed(RuntimeError):
    """Every run of a study failed: nothing to make statistics of. The
    result (its table holds each run's error) is `.result`."""

    def __init__(self, message: str, result: StudyResult) -> None:
        super().__init__(message)
        self.result = result


class StudyWarning(UserWarning):
    """Some runs of a study failed (their rows hold the error)."""


@dataclass
class StudyResult:
    """One study's outcome. `table`: one row per run (inputs, summary
    outputs, per-station columns, `error`); `stations`: the per-station
    outputs as an xarray Dataset; `stats`: moments, intervals and
    sensitivities; `plot`: its figures; `save(dir)`: its files."""

    kind: str  # "sweep" or "montecarlo"
    table: pd.DataFrame
    case: Case
    definition: dict[str, Any]  # what a resumed study must match (study.json)
    plates_m: list[float] = field(default_factory=list)
    out: Path | None = None  # the folder it was run in, if any
    seconds: float = 0.0
    progress: bool = field(default=False, repr=False)

    @property
    def inputs(self) -> dict[str, str]:
        """The varied or perturbed fields, each with the unit of its values."""
        return dict(self.definition["inputs"])

    @property
    def stations_m(self) -> list[float]:
        return list(self.definition["stations_m"])

    @property
    def failed(self) -> int:
        return int(self.table["error"].notna().sum()) if "error" in self.table else 0

    @cached_property
    def stations(self) -> xr.Dataset:
        """Per-station outputs over (run, station, body), units in attributes."""
        attrs = {"case": self.case.meta.name, "study": self.kind}
        return stations_dataset(self.table, self.inputs, attrs)

    @cached_property
    def stats(self) -> dict[str, Any]:
        """The statistics of statistics.json: per output the mean, std,
        percentiles with their 95 % intervals and the inputs ranked by
        Spearman ρ; per witness plate each body's mean, covariance and ellipses."""
        from sabotsep.progress import advance, progress_bar
        from sabotsep.study.plates import plate_statistics
        from sabotsep.study.stats import OUTPUTS, statistics
        from sabotsep.view.plates import distance_label

        steps = sum(n in self.table for n in OUTPUTS) + len(self.plates_m)
        with progress_bar(steps, "statistics", self.progress, unit="step") as bar:
            stats = statistics(self.table, list(self.inputs), lambda name: advance(bar, name))
            if self.plates_m:
                stats["plates"] = {}
                for d in self.plates_m:
                    stats["plates"][distance_label(d)] = plate_statistics(self.table, d)
                    advance(bar, f"plate {d:g} m")
        return stats

    @property
    def plot(self) -> StudyPlots:
        """The study's figures: `.xy(x, y)`, `.convergence()`, `.dispersion(distance_m)`."""
        from sabotsep.study.plots import StudyPlots

        return StudyPlots(self.table, self.inputs)

    # ---- files

    def save(
        self, directory: str | Path, overwrite: bool = False, options: FolderOptions = PYTHON
    ) -> list[Path]:
        """Write the study as `sabotsep sweep`/`montecarlo` writes it: study.json,
        the table as .parquet and .csv and, for a Monte Carlo study,
        statistics.json, convergence.png and each plate's picture. A folder
        holding files is refused unless `overwrite=True` (which removes what
        sabotsep wrote there before). Returns the paths written."""
        directory = Path(directory)
        with OutputFolder(directory, self.kind, force=overwrite, options=options):
            paths = self.save_table(directory)
            if self.kind == "montecarlo":
                paths += self.save_statistics(directory)
        return paths

    def save_table(self, directory: Path) -> list[Path]:
        """study.json and the table (.parquet, .csv)."""
        paths = [write_definition(directory, self.definition)]
        name = TABLES[self.kind]
        for path in (directory / f"{name}.parquet", directory / f"{name}.csv"):
            with replacing(path) as tmp:
                if path.suffix == ".csv":
                    write_csv(self.table, tmp)
                else:
                    self.table.to_parquet(tmp, index=False)
            paths.append(path)
        return paths

    def save_statistics(self, directory: Path) -> list[Path]:
        """statistics.json, convergence.png and the plates' pictures."""
        from sabotsep.files import save_figure
        from sabotsep.study.plates import write_plate_picture

        stats = copy.deepcopy(self.stats)
        paths = []
        for d, entry in zip(self.plates_m, stats.get("plates", {}).values(), strict=True):
            png = write_plate_picture(self.table, d, directory)
            if png is not None:
                entry["png"] = png
                paths.append(directory / png)
        paths.insert(0, write_text(directory / STATISTICS_JSON, json.dumps(stats, indent=1)))
        paths.insert(1, save_figure(self.plot.convergence(), directory / CONVERGENCE_PNG))
        return paths

    # ---- notebook

    def rows(self) -> list[tuple[str, str]]:
        """(label, value) rows of repr, _repr_html_ and info()."""
        from sabotsep.plotting import axis_label, display_unit, quantity
        from sabotsep.study.stats import OUTPUTS

        inputs = (
            ", ".join(f"{p} [{u}]" if u else p for p, u in self.inputs.items()) or "none (one run)"
        )
        rows = [
            ("study", f"{self.kind} of {self.case.meta.name}"),
            ("runs", f"{len(self.table)} ({self.failed} failed)"),
            ("inputs", inputs),
            ("stations", station_names(self.stations_m)),
        ]
        if self.plates_m:
            rows.append(("plates", station_names(self.plates_m)))
        ok = self.table[self.table["error"].isna()] if "error" in self.table else self.table
        for name in OUTPUTS:
            if name in ok and len(ok):
                values = ok[name].astype(float)
                factor, unit = display_unit(values, quantity(name)[1])
                spread = f"mean {values.mean() / factor:.4g}, std {values.std() / factor:.3g}"
                rows.append((axis_label(name, unit), spread))
        rows.append(("folder", str(self.out) if self.out is not None else "in memory"))
        rows.append(("run time", f"{self.seconds:.3g} s"))
        return rows

    def __repr__(self) -> str:
        where = f"in {self.out}" if self.out is not None else "in memory"
        return (
            f"<StudyResult {self.kind} of {self.case.meta.name}: {len(self.table)} runs "
            f"({self.failed} failed), {len(self.inputs)} inputs, stations "
            f"{station_names(self.stations_m)}, {where}>"
        )

    def _repr_html_(self) -> str:
        from sabotsep.display import html_table

        return html_table(repr(self), self.rows())

    def info(self) -> None:
        """Print the study: its runs, inputs, stations, outputs' spread, folder."""
        from sabotsep.display import text_table

        print(text_table(repr(self), self.rows()))
