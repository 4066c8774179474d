"""Monte Carlo dispersion on witness plates: every sample's petal crossing
points and rod jump at a downrange station (the core's per-station `rod_y_m`,
`rod_z_m`, `petalK_y_m`, `petalK_z_m` columns), their means, covariances and
1σ/2σ ellipses, and the scatter picture (docs/study.md)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sabotsep.study.stations import station_column
from sabotsep.view.plates import (
    SIGMA_LEVELS,
    dispersion_ellipse,
    distance_label,
    write_dispersion_png,
)


def plate_points(frame: pd.DataFrame, distance_m: float) -> dict[str, np.ndarray]:
    """(N, 2) Y, Z in m of each body ("petal1"… then "rod") at the station
    `distance_m`, finished runs only, rows where a coordinate is not finite
    left out."""
    ok = frame[frame["error"].isna()] if "error" in frame else frame
    found: dict[str, dict[str, str]] = {}
    for name in frame.columns:
        c = station_column(str(name))
        if c and c.body and c.name in ("y", "z") and c.distance_m == distance_m:
            found.setdefault(c.body, {})[c.name] = name
    bodies = sorted((b for b in found if b != "rod"), key=lambda b: int(b[5:]))
    bodies += ["rod"] if "rod" in found else []
    out = {}
    for body in bodies:
        cols = found[body]
        if set(cols) != {"y", "z"}:
            continue
        pts = ok[[cols["y"], cols["z"]]].to_numpy(dtype=float)
        out[body] = pts[np.isfinite(pts).all(axis=1)]
    return out


def group_statistics(points: np.ndarray) -> dict[str, Any]:
    """Count, mean, covariance and the 1σ/2σ ellipses of (N, 2) points in m."""
    n = len(points)
    out: dict[str, Any] = {"n": n}
    if n < 3:  # too few for a covariance and its ellipses
        return out
    cov = np.cov(points, rowvar=False)
    out["mean_m"] = points.mean(axis=0).tolist()
    out["covariance_m2"] = cov.tolist()
    out["std_m"] = np.sqrt(np.diag(cov)).tolist()
    out["ellipses"] = []
    for level in SIGMA_LEVELS:
        e = dispersion_ellipse(points, level)
        out["ellipses"].append(
            {
                "n_sigma": level,
                "semi_axes_m": e.semi_axes.tolist(),
                "major_axis_angle_deg": math.degrees(e.angle_rad),
            }
        )
    return out


def plate_statistics(frame: pd.DataFrame, distance_m: float) -> dict[str, Any]:
    """The plate's statistics: each body's count, mean, covariance and ellipses."""
    points = plate_points(frame, distance_m)
    return {
        "distance_m": distance_m,
        "bodies": {body: group_statistics(p) for body, p in points.items()},
    }


def write_plate_picture(frame: pd.DataFrame, distance_m: float, directory: Path) -> str | None:
    """The scatter in DIR/plate_<distance>_dispersion.png, its file name (None
    when no body has the 3 crossing points a picture needs)."""
    shown = {b: p for b, p in plate_points(frame, distance_m).items() if len(p) >= 3}
    if not shown:
        return None
    path = directory / f"plate_{distance_label(distance_m)}_dispersion.png"
    petals = {b: p for b, p in shown.items() if b != "rod"}
    write_dispersion_png(petals, shown.get("rod"), distance_m, path)
    return path.name


def write_plate(frame: pd.DataFrame, distance_m: float, directory: Path) -> dict[str, Any]:
    """The plate's statistics and, as "png", its picture's file name (bodies
    with fewer than 3 crossing points are left out of the picture)."""
    entry = plate_statistics(frame, distance_m)
    png = write_plate_picture(frame, distance_m, directory)
    if png is not None:
        entry["png"] = png
    return entry


def write_plates(
    frame: pd.DataFrame, distances_m: list[float], directory: Path
) -> dict[str, dict[str, Any]]:
    """Every plate, keyed by its distance label ('3m')."""
    return {distance_label(d): write_plate(frame, d, directory) for d in distances_m}
