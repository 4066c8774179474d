"""What a simulation returns: per-body trajectory columns, the step log, a summary.

Columns are long format (one row per body and output time) and carry their
unit in their name (model.md §1.1: `r_m`, `alpha_deg`, `t_s`).
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from sabotsep.case import Case
    from sabotsep.files import FolderOptions

REQUIRED_COLUMNS = ("body", "t_s", "x_m", "r_m", "dr_m", "alpha_deg", "regime")
STEP_LOG_COLUMNS = ("t_s", "dt_s", "error", "accepted")
TEXT_COLUMNS = ("body", "regime")


class ResultError(ValueError):
    """A result whose columns are missing or inconsistent."""


@dataclass
class SimulationResult:
    """One run: trajectory columns, step log, summary, and the error if it stopped early."""

    columns: dict[str, np.ndarray]
    step_log: dict[str, np.ndarray] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)
    error: str | None = None
    case: Case | None = field(default=None, repr=False)  # the resolved case it ran

    def __post_init__(self) -> None:
        self.columns = _as_arrays(self.columns, "columns")
        self.step_log = _as_arrays(self.step_log, "step_log")
        missing = [name for name in REQUIRED_COLUMNS if name not in self.columns]
        if missing:
            raise ResultError(f"trajectory columns missing: {', '.join(missing)}")
        missing_log = [name for name in STEP_LOG_COLUMNS if name not in self.step_log]
        if self.step_log and missing_log:
            raise ResultError(f"step_log columns missing: {', '.join(missing_log)}")

    @classmethod
    def from_core(cls, data: Mapping[str, Any]) -> SimulationResult:
        """Build from the core's dict: columns (text columns given as codes
        into `text_columns`), step_log, summary, error."""
        columns = dict(data["columns"])
        for name, names in (data.get("text_columns") or {}).items():
            columns[name] = np.asarray(names, dtype=str)[np.asarray(columns[name])]
        return cls(
            columns=columns,
            step_log=dict(data.get("step_log") or {}),
            summary=dict(data.get("summary") or {}),
            error=data.get("error"),
        )

    @property
    def ok(self) -> bool:
        return self.error is None

    @property
    def bodies(self) -> list[str]:
        """Body names in order of first appearance."""
        names = self.columns["body"]
        _, first = np.unique(names, return_index=True)
        return [str(names[i]) for i in sorted(first)]

    def to_pandas(self) -> pd.DataFrame:
        """The long trajectory table."""
        import pandas as pd  # only when a table is asked for (import cost)

        return pd.DataFrame(self.columns)

    def step_log_frame(self) -> pd.DataFrame:
        import pandas as pd

        return pd.DataFrame(self.step_log, columns=list(self.step_log) or list(STEP_LOG_COLUMNS))

    def write_csv(self, path: str | Path) -> None:
        """The long trajectory table as CSV, as `to_pandas().to_csv(path,
        index=False)` writes it, without importing pandas."""
        write_columns_csv(self.columns, path)

    def write_step_log_csv(self, path: str | Path) -> None:
        """The step log as CSV (as `step_log_frame().to_csv(index=False)`)."""
        log = self.step_log or {name: np.array([]) for name in STEP_LOG_COLUMNS}
        write_columns_csv(log, path)

    def body(self, name: str) -> pd.DataFrame:
        """The rows of one body, in time order."""
        frame = self.to_pandas()
        rows = frame[frame["body"] == name]
        if rows.empty:
            raise KeyError(f"no body {name!r} in the result (bodies: {', '.join(self.bodies)})")
        return rows.sort_values("t_s").reset_index(drop=True)

    def at_distance(self, x_m: float) -> pd.DataFrame:
        """One row per body at downrange distance x_m: numbers interpolated linearly
        in x, text columns (body, regime) from the last output at or before x_m."""
        rows = []
        for name in self.bodies:
            track = self.body(name)
            x = track["x_m"].to_numpy(dtype=float)
            if not x[0] <= x_m <= x[-1]:
                raise ValueError(
                    f"x_m = {x_m} m is outside the computed range of body {name!r} "
                    f"({x[0]} to {x[-1]} m)"
                )
            before = int(np.searchsorted(x, x_m, side="right")) - 1
            row: dict[str, Any] = {}
            for column in track.columns:
                values = track[column].to_numpy()
                if values.dtype.kind in "fiu":
                    row[column] = float(np.interp(x_m, x, values.astype(float)))
                else:
                    row[column] = values[before]
            rows.append(row)
        import pandas as pd

        return pd.DataFrame(rows, columns=list(self.columns))

    def save(
        self,
        directory: str | Path,
        overwrite: bool = False,
        plot: bool = False,
        options: FolderOptions | None = None,
    ) -> dict[str, Path]:
        """Write the run as `sabotsep run` writes it (the command calls this):
        trajectory.csv, steps.csv, summary.json, case.toml and, with `plot`,
        trajectory.png. A folder holding files is refused unless
        `overwrite=True`, which first removes what sabotsep wrote there
        before. Returns the paths by file name."""
        from sabotsep.files import PYTHON, OutputFolder
        from sabotsep.outputs import write_run

        if self.case is None:
            raise ResultError("save needs the result's case (simulate() sets it)")
        folder_options = options if options is not None else PYTHON
        with OutputFolder(directory, "run", force=overwrite, options=folder_options):
            return write_run(self, self.case, directory, plot=plot)

    # ---- notebook and figures (sabotsep.display, sabotsep.plotting)

    def __repr__(self) -> str:
        from sabotsep.display import result_repr

        return result_repr(self)

    def _repr_html_(self) -> str:
        from sabotsep.display import html_table, result_rows

        return html_table(repr(self), result_rows(self))

    def info(self) -> None:
        """Print what the run did: status, steps, free flight, final states, rod."""
        from sabotsep.display import result_rows, text_table

        print(text_table(repr(self), result_rows(self)))

    def plot(self, ax: Sequence[Axes] | None = None) -> Figure:
        """Radial and angular displacement against downrange distance (and
        the rod at its own scale when it moved): `sabotsep.plotting`."""
        from sabotsep.plotting import trajectory_figure

        return trajectory_figure(self, ax=ax)

    def plot_plate(self, distance: float | str, ax: Axes | None = None) -> Figure:
        """The witness plate at a downrange distance (metres, or a length
        with its unit: "3 m", "118 in"), seen from downrange."""
        from sabotsep.plotting import PlotError
        from sabotsep.units import UnitError, parse_quantity, to_si
        from sabotsep.view.plates import plate_crossings, plate_picture
        from sabotsep.view.scene import scene_from_frame

        if self.case is None:
            raise PlotError("plot_plate needs the result's case (simulate() sets it)")
        try:
            metres = to_si(parse_quantity(distance, "length"), "length")
        except UnitError as err:
            raise PlotError(f"plate distance {distance!r}: {err}") from None
        scene = scene_from_frame(self.case, self.to_pandas())
        return plate_picture(plate_crossings(scene, metres), metres, ax)


def write_columns_csv(columns: Mapping[str, np.ndarray], path: str | Path) -> None:
    """Equal-length columns as CSV in pandas' default form: a header, no
    index, floats by repr, NaN as an empty cell."""

    def cells(values: np.ndarray) -> list[Any]:
        if values.dtype.kind == "f":
            return ["" if v != v else v for v in values.tolist()]
        return values.tolist()

    with open(path, "w", newline="", encoding="utf-8") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(list(columns))
        writer.writerows(zip(*(cells(np.asarray(v)) for v in columns.values()), strict=True))


def _as_arrays(columns: Mapping[str, Any], what: str) -> dict[str, np.ndarray]:
    arrays = {name: np.asarray(values) for name, values in columns.items()}
    lengths = {name: len(a) for name, a in arrays.items() if a.ndim == 1}
    not_1d = [name for name, a in arrays.items() if a.ndim != 1]
    if not_1d:
        raise ResultError(f"{what}: columns must be 1-D arrays: {', '.join(not_1d)}")
    if len(set(lengths.values())) > 1:
        raise ResultError(f"{what}: columns differ in length: {lengths}")
    for name in TEXT_COLUMNS:
        if name in arrays:
            arrays[name] = arrays[name].astype(str)
    return arrays
