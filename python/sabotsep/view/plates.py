"""Witness plates: what a plate standing across the range at a downrange
distance records of the petals and the rod, and Monte Carlo dispersion on a
plate (docs/view.md §3–§4).

A plate at distance D is the plane fixed on the range whose points are D
downrange; a body's cg reaches it when x(t) + X(t) = D (x = V t is the rod
cg's travel, X the body's cg ahead of the rod cg in N, model.md §1.2). The
picture is the YZ plane seen from downrange looking back at the gun (X toward
the viewer, Y to the right, Z up), in mm.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from sabotsep.plotting import display_unit, figure_of, new_figure, save_figure
from sabotsep.view.scene import Scene, Track, ViewError, petal_mesh

PLATE_PHI_STEPS = 24
SIGMA_LEVELS = (1.0, 2.0)

# Two channels, drawn the same in the 3-D scene and on the plates: the fill
# colour is the aerodynamic regime (model.md §7.4); contact with the rod is
# a dark ◆ at the petal's aft end, where it pivots, in the scene and on a plate.
REGIME_COLOURS = {"interaction": "#e6550d", "free_flight": "#3182bd"}
REGIME_LABELS = {"interaction": "interaction", "free_flight": "free flight"}
UNKNOWN_REGIME_COLOUR = "#8c8c8c"
CONTACT_COLOUR = "#111111"
CONTACT_LABEL = "on the rod"
ROD_COLOUR = "#555555"


def regime_colour(regime: str) -> str:
    return REGIME_COLOURS.get(regime, UNKNOWN_REGIME_COLOUR)


@dataclass
class Crossing:
    """One body where its cg crosses the plate."""

    body: str
    t_s: float
    y_m: float
    z_m: float
    r_m: float
    dr_m: float
    alpha_deg: float
    regime: str
    on_rod: bool
    # (M, 3, 2) projected triangles (Y, Z) in m: their union is the footprint.
    footprint: np.ndarray
    # (2,) the body z axis projected on the plate (Y, Z); zero for the rod.
    axis: np.ndarray
    # (2,) the aft end where a petal pivots on the rod (Y, Z, m); the cg for the rod.
    pivot: np.ndarray


def _unit_quaternion(m: np.ndarray) -> np.ndarray:
    """(w, x, y, z) of a rotation matrix (largest-component branch)."""
    tr = np.trace(m)
    cands = [1 + tr, 1 + 2 * m[0, 0] - tr, 1 + 2 * m[1, 1] - tr, 1 + 2 * m[2, 2] - tr]
    i = int(np.argmax(cands))
    s = 2.0 * math.sqrt(cands[i])
    if i == 0:
        q = [s / 4, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif i == 1:
        q = [(m[2, 1] - m[1, 2]) / s, s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif i == 2:
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s]
    else:
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4]
    return np.asarray(q)


def _matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def interpolate_rotation(r0: np.ndarray, r1: np.ndarray, f: float) -> np.ndarray:
    """Normalised linear interpolation of the quaternions of two nearby attitudes."""
    q0, q1 = _unit_quaternion(r0), _unit_quaternion(r1)
    if q0 @ q1 < 0:
        q1 = -q1
    return _matrix((1 - f) * q0 + f * q1)


def crossing_time(track: Track, distance_m: float) -> tuple[int, float]:
    """(row i, fraction f): the cg reaches the plate between rows i and i+1,
    at t = t_i + f (t_{i+1} − t_i), linear in time (docs/view.md §3)."""
    f = track.frame
    s = f["x_m"].to_numpy(dtype=float) + f["X_m"].to_numpy(dtype=float)
    beyond = np.flatnonzero(s >= distance_m)
    if s[0] > distance_m or beyond.size == 0:
        raise ViewError(
            f"plate at {distance_m} m: {track.name} covers {s[0]:.6g} to {s.max():.6g} m "
            "downrange, expected the plate inside the computed range"
        )
    i = int(beyond[0])
    if i == 0:
        return 0, 0.0
    return i - 1, float((distance_m - s[i - 1]) / (s[i] - s[i - 1]))


def plate_crossings(scene: Scene, distance_m: float) -> list[Crossing]:
    """Every body's crossing of the plate at `distance_m`, petals first."""
    if not math.isfinite(distance_m):
        raise ViewError(f"plate distance must be finite, got {distance_m}")
    mesh = petal_mesh(scene.shape, PLATE_PHI_STEPS)
    return [body_crossing(scene, track, distance_m, mesh) for track in scene.tracks]


def body_crossing(scene: Scene, track: Track, distance_m: float, mesh=None) -> Crossing:
    """One body's crossing of the plate at `distance_m` (docs/view.md §3)."""
    vertices_b, triangles = mesh if mesh is not None else petal_mesh(scene.shape, PLATE_PHI_STEPS)
    i, f = crossing_time(track, distance_m)
    j = min(i + 1, len(track.frame) - 1)
    a, b = track.frame.iloc[i], track.frame.iloc[j]

    def lerp(col: str) -> float:
        return float((1 - f) * a[col] + f * b[col])

    cg = np.array([lerp("X_m"), lerp("Y_m"), lerp("Z_m")])
    if track.k is None:
        footprint = _disc(cg[1:], scene.shape.rod_radius)
        axis = np.zeros(2)
        pivot = cg[1:]
    else:
        n = scene.shape.count
        rot = interpolate_rotation(track.rotation(i, n), track.rotation(j, n), f)
        points = cg + (vertices_b - scene.shape.cg) @ rot.T
        footprint = points[triangles][:, :, 1:]
        axis = rot[1:, 2]
        pivot = (cg + (scene.shape.aft_contact - scene.shape.cg) @ rot.T)[1:]
    return Crossing(
        body=track.name,
        t_s=lerp("t_s"),
        y_m=float(cg[1]),
        z_m=float(cg[2]),
        r_m=lerp("r_m"),
        dr_m=lerp("dr_m"),
        alpha_deg=lerp("alpha_deg"),
        regime=str(a["regime"] if f < 0.5 else b["regime"]),
        on_rod=track.k is not None and on_rod_at(track, i if f < 0.5 else j),
        footprint=footprint,
        axis=axis,
        pivot=pivot,
    )


def on_rod_at(track: Track, row: int) -> bool:
    """Whether a petal touches the rod at a stored row (the core's `on_rod`)."""
    f = track.frame
    return "on_rod" in f and bool(f["on_rod"].iloc[row] > 0.5)


def _disc(centre: np.ndarray, radius: float, sides: int = 48) -> np.ndarray:
    ang = np.linspace(0, 2 * math.pi, sides + 1)
    ring = centre + radius * np.column_stack((np.cos(ang), np.sin(ang)))
    return np.stack([np.broadcast_to(centre, (sides, 2)), ring[:-1], ring[1:]], axis=1)


def distance_label(distance_m: float) -> str:
    """File-name-safe label of a plate distance: 3.0 → '3m', 0.25 → '0.25m'."""
    return f"{distance_m:g}m".replace("-", "minus")


def _plate_axes(ax: Axes | None, title: str) -> Axes:
    axes = ax if ax is not None else new_figure((6.4, 6.4)).subplots()
    axes.set_aspect("equal")
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    return axes


def plate_picture(crossings: list[Crossing], distance_m: float, ax: Axes | None = None) -> Figure:
    """The plate with matplotlib: footprints filled by regime, a ◆ at the
    pivot of a petal on the rod; cg marks; the rod; seen from downrange, in mm."""
    from matplotlib.artist import Artist
    from matplotlib.collections import PolyCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    axes = _plate_axes(ax, f"witness plate at {distance_m:g} m (seen from downrange)")
    for c in crossings:
        is_rod = c.body == "rod"
        colour = ROD_COLOUR if is_rod else regime_colour(c.regime)
        polys = PolyCollection(
            list(1e3 * c.footprint), facecolors=colour, edgecolors=colour, linewidths=0.3
        )
        axes.add_collection(polys)
        y, z = 1e3 * c.y_m, 1e3 * c.z_m
        axes.plot(y, z, "k+", ms=8)
        if c.on_rod:
            axes.plot(*(1e3 * c.pivot), "D", color=CONTACT_COLOUR, ms=6)
        if is_rod:
            axes.annotate("rod", (y, z), textcoords="offset points", xytext=(6, 6))
            continue
        axes.annotate(
            f"{c.body}\nr = {1e3 * c.r_m:.1f} mm\nα = {c.alpha_deg:.1f}°",
            (y, z),
            textcoords="offset points",
            xytext=(8, -8),
            fontsize=8,
        )
        ay, az = 1e3 * c.axis * 20  # the body axis direction, 20 mm per unit
        axes.annotate("", (y + ay, z + az), (y, z), arrowprops={"arrowstyle": "->"})
    seen = list(dict.fromkeys(c.regime for c in crossings if c.body != "rod"))
    legend: list[Artist] = [
        Patch(color=regime_colour(r), label=REGIME_LABELS.get(r, r)) for r in seen
    ]
    if any(c.on_rod for c in crossings):
        legend.append(
            Line2D([], [], marker="D", color=CONTACT_COLOUR, ls="none", label=CONTACT_LABEL)
        )
    if legend:
        axes.legend(handles=legend, loc="upper right", fontsize="small")
    axes.set_xlabel("Y (mm)")
    axes.set_ylabel("Z (mm)")
    axes.autoscale_view()
    return figure_of(axes)


def write_plate_png(crossings: list[Crossing], distance_m: float, path: str | Path) -> Path:
    return save_figure(plate_picture(crossings, distance_m), path, dpi=110)


# ---------------------------------------------------------------- Monte Carlo


@dataclass(frozen=True)
class Ellipse:
    """The n-σ dispersion ellipse of 2-D points."""

    centre: np.ndarray  # (2,)
    semi_axes: np.ndarray  # (2,) major first
    angle_rad: float  # of the major axis from the first coordinate axis
    n_sigma: float

    def outline(self, points: int = 73) -> np.ndarray:
        t = np.linspace(0, 2 * math.pi, points)
        c, s = math.cos(self.angle_rad), math.sin(self.angle_rad)
        u = np.column_stack((self.semi_axes[0] * np.cos(t), self.semi_axes[1] * np.sin(t)))
        return self.centre + u @ np.array([[c, s], [-s, c]])

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Mask of the points inside (Mahalanobis distance ≤ n σ)."""
        d = np.asarray(points, dtype=float) - self.centre
        c, s = math.cos(self.angle_rad), math.sin(self.angle_rad)
        u = d @ np.array([[c, -s], [s, c]])
        return (u[:, 0] / self.semi_axes[0]) ** 2 + (u[:, 1] / self.semi_axes[1]) ** 2 <= 1.0


def dispersion_ellipse(points, n_sigma: float = 1.0) -> Ellipse:
    """The ellipse of Mahalanobis radius n_sigma about the mean, from the
    eigen-decomposition of the sample covariance (docs/view.md §4)."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ViewError(f"points must be an (N, 2) array, got shape {p.shape}")
    if len(p) < 3:
        raise ViewError(f"dispersion needs at least 3 points, got {len(p)}")
    if not np.isfinite(p).all():
        raise ViewError("dispersion points must be finite, got NaN or infinity")
    if not n_sigma > 0:
        raise ViewError(f"n_sigma must be positive, got {n_sigma}")
    values, vectors = np.linalg.eigh(np.cov(p, rowvar=False))
    values = np.clip(values[::-1], 0.0, None)
    major = vectors[:, 1]
    return Ellipse(
        centre=p.mean(axis=0),
        semi_axes=n_sigma * np.sqrt(values),
        angle_rad=math.atan2(major[1], major[0]),
        n_sigma=n_sigma,
    )


def dispersion_figure(
    points: dict[str, np.ndarray], distance_m: float, ax: Sequence[Axes] | None = None
) -> Figure:
    """One panel per body (petals, then the rod): its crossing points on a
    plate as offsets from their mean, in units fitted to its own spread, with
    the 1σ (solid) and 2σ (dashed) ellipses. A common scale would shrink
    the rod's sub-millimetre cloud and each petal's ellipse to a dot beside
    the petals' tens of millimetres of separation. `points`: (N, 2) Y, Z in
    m by body, at least 3 each. `ax`: one Axes per body."""
    if not points:
        raise ViewError("dispersion: no body has crossing points")
    names = list(points)
    cols = min(len(names), 3)
    rows = -(-len(names) // cols)
    if ax is None:
        figure = new_figure((4.2 * cols, 4.2 * rows + 0.4))
        grid = figure.subplots(rows, cols, squeeze=False).ravel()
        for extra in grid[len(names) :]:
            extra.set_visible(False)
        ax = list(grid[: len(names)])
    elif len(ax) != len(names):
        raise ViewError(f"ax: expected {len(names)} Axes (one per body), got {len(ax)}")
    for axes, name in zip(ax, names, strict=True):
        pts = np.asarray(points[name], dtype=float)
        centre = pts.mean(axis=0)
        ellipses = [dispersion_ellipse(pts, level) for level in SIGMA_LEVELS]
        offsets = pts - centre
        reach = np.vstack([offsets] + [e.outline() - centre for e in ellipses])
        factor, unit = display_unit(reach, "m")
        axes.plot(offsets[:, 0] / factor, offsets[:, 1] / factor, ".", ms=3, color="0.35")
        for e in ellipses:
            line = (e.outline() - centre) / factor
            style = "-" if e.n_sigma == 1 else "--"
            axes.plot(line[:, 0], line[:, 1], style, color="tab:red", label=f"{e.n_sigma:g}σ")
        axes.set_aspect("equal", adjustable="datalim")
        axes.grid(True, alpha=0.3)
        axes.set_xlabel(f"Y − mean ({unit})")
        axes.set_ylabel(f"Z − mean ({unit})")
        at, at_unit = display_unit(centre, "m")
        axes.set_title(
            f"{name}: {len(pts)} points, mean (Y, Z) = "
            f"({centre[0] / at:.3g}, {centre[1] / at:.3g}) {at_unit}",
            fontsize="small",
        )
        axes.legend(fontsize="x-small", loc="upper right")
    figure = figure_of(ax[0])
    figure.suptitle(f"dispersion at {distance_m:g} m, each body at its own scale")
    return figure


def write_dispersion_png(
    petal_points: dict[str, np.ndarray],
    rod_points: np.ndarray | None,
    distance_m: float,
    path: str | Path,
) -> Path:
    """The dispersion figure of petal crossing points (per petal, (N, 2) Y, Z
    in m) and of the rod's jump on a plate, written as PNG."""
    groups = dict(petal_points)
    if rod_points is not None:
        groups["rod"] = np.asarray(rod_points)
    return save_figure(dispersion_figure(groups, distance_m), path, dpi=110)
