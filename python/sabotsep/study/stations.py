"""A study's per-station outputs as an xarray Dataset (run × station × body).

The core's batch names each per-station column `QUANTITY_UNIT@Xm`, a body's
own prefixed by the body (`petal2_y_m@3m`, `rod_z_m@3m`) and the petals'
extremes not (`dr_max_m@3m`, `alpha_min_deg@3m`); this module is where that
naming is read. Units go in each variable's attributes, inputs become
coordinates along `run` with their units.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

_COLUMN = re.compile(r"^(?:(?P<body>rod|petal\d+)_)?(?P<name>[a-z_]+?)_(?P<unit>m|deg)@(?P<x>.+)m$")

# What each per-station quantity is (the Dataset's long_name attributes).
DESCRIPTIONS = {
    "y": "crossing point y of the body at the station",
    "z": "crossing point z of the body at the station",
    "dr_min": "least radial displacement of the petals at the station",
    "dr_max": "greatest radial displacement of the petals at the station",
    "alpha_min": "least pitch angle of the petals at the station",
    "alpha_max": "greatest pitch angle of the petals at the station",
}


@dataclass(frozen=True)
class StationColumn:
    """One per-station column of a study's table, read from its name."""

    name: str  # the quantity: "y", "dr_max", ...
    unit: str  # "m" or "deg"
    distance_m: float
    body: str | None  # "petal1" ... "rod", or None for the petals' extremes


def station_column(column: str) -> StationColumn | None:
    """The column's quantity, unit, station and body; None for other columns."""
    m = _COLUMN.match(column)
    if m is None:
        return None
    try:
        distance = float(m.group("x"))
    except ValueError:
        return None
    return StationColumn(m.group("name"), m.group("unit"), distance, m.group("body"))


def _body_order(body: str) -> tuple[int, int]:
    return (1, 0) if body == "rod" else (0, int(body[5:]))


def stations_dataset(
    frame: pd.DataFrame, inputs: Mapping[str, str], attrs: Mapping[str, Any] | None = None
) -> xr.Dataset:
    """The per-station columns of `frame` as a Dataset: a body's own
    quantities over (run, station, body), the petals' extremes over (run,
    station); NaN where a run failed or a body did not reach the station.
    `inputs` (path → unit) become coordinates along run."""
    import xarray as xr

    parsed = [(c, station_column(str(c))) for c in frame.columns]
    columns = [(c, p) for c, p in parsed if p is not None]
    stations = sorted({p.distance_m for _, p in columns})
    bodies = sorted({p.body for _, p in columns if p.body is not None}, key=_body_order)
    runs = frame["run"].to_numpy() if "run" in frame else np.arange(len(frame))
    s_index = {x: i for i, x in enumerate(stations)}
    b_index = {b: i for i, b in enumerate(bodies)}
    per_body: dict[str, np.ndarray] = {}
    extremes: dict[str, np.ndarray] = {}
    units: dict[str, str] = {}
    for column, p in columns:
        values = frame[column].to_numpy(dtype=float)
        units[p.name] = p.unit
        if p.body is None:
            grid = extremes.setdefault(p.name, np.full((len(runs), len(stations)), np.nan))
            grid[:, s_index[p.distance_m]] = values
        else:
            shape = (len(runs), len(stations), len(bodies))
            cube = per_body.setdefault(p.name, np.full(shape, np.nan))
            cube[:, s_index[p.distance_m], b_index[p.body]] = values
    variables: dict[str, Any] = {}
    for name, cube in per_body.items():
        variables[name] = (("run", "station", "body"), cube, _attrs(name, units[name]))
    for name, grid in extremes.items():
        variables[name] = (("run", "station"), grid, _attrs(name, units[name]))
    coords: dict[str, Any] = {
        "run": ("run", runs, {"long_name": "run number in the study"}),
        "station": ("station", np.array(stations), {"units": "m", "long_name": "downrange"}),
        "body": ("body", np.array(bodies, dtype=object)),
    }
    for path, unit in inputs.items():
        if path in frame:
            coords[path] = ("run", frame[path].to_numpy(dtype=float), {"units": unit})
    if "error" in frame:
        failed = frame["error"].notna().to_numpy()
        coords["failed"] = ("run", failed, {"long_name": "the run stopped with an error"})
    return xr.Dataset(variables, coords=coords, attrs=dict(attrs or {}))


def _attrs(name: str, unit: str) -> dict[str, str]:
    return {"units": unit, "long_name": DESCRIPTIONS.get(name, name.replace("_", " "))}


def station_names(stations_m: Sequence[float]) -> str:
    return ", ".join(f"{x:g}" for x in stations_m) + " m" if stations_m else "none"
