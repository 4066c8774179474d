"""Solid shapes of the rod and the petals, placed along a computed trajectory.

The petal is its meridional profile (r, z) swept over φ ∈ [−φo, φo]: a point
(r sin φ, r cos φ, z) in its body frame B about the geometry origin O
(model.md §1.2). Its attitude in the inertial frame N is the rest-frame turn
ψₖ = 2π(k−1)/n about X after the 3-1-3 Euler angles of the trajectory
(model.md §1.3); its cg position in N is the trajectory's (X, Y, Z). See
docs/view.md §1–§2.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from sabotsep.case import Case, load_case

DEFAULT_PHI_STEPS = 16  # azimuth intervals of a drawn petal (decimated mesh)
DEFAULT_MAX_FRAMES = 120  # animation frames drawn (the trajectory keeps all rows)
ROD_SIDES = 24
TRAJECTORY_CSV = "trajectory.csv"
CASE_TOML = "case.toml"
_PETAL_NAME = re.compile(r"^petal(\d+)$")


class ViewError(ValueError):
    """A result directory or trajectory the viewer cannot draw."""


@dataclass(frozen=True)
class PetalShape:
    """The petal as the core validated it, body frame B about O, SI."""

    profile: np.ndarray  # (m, 2) [r, z], counter-clockwise
    half_angle: float  # φo, rad
    count: int
    cg: np.ndarray  # (3,) in B
    pivot: np.ndarray  # (3,) the XOFF point (cg_z − XOFF), in B
    rod_radius: float

    @property
    def aft_contact(self) -> np.ndarray:
        """The underside's aft end (R1, least z on r = R1), where the petal
        pivots on the rod (model.md §7.3, pivot = "aft_end")."""
        r = self.profile[:, 0]
        inner = np.isclose(r, r.min())
        return np.array([0.0, r.min(), self.profile[inner, 1].min()])


def petal_shape(case: Case) -> PetalShape:
    """The case's petal geometry, from the core (the same profile, φo and cg it flies)."""
    core = case.core_dict()
    outline = case.petal_geometry()
    return PetalShape(
        profile=np.asarray(outline["profile"], dtype=float),
        half_angle=float(outline["half_angle"]),
        count=int(outline["count"]),
        cg=np.asarray(outline["cg"], dtype=float),
        pivot=np.asarray(outline["pivot"], dtype=float),
        rod_radius=float(core["projectile"]["rod_radius"]),
    )


# ---------------------------------------------------------------- meshes


def triangulate_polygon(vertices: np.ndarray) -> np.ndarray:
    """Ear-clipping triangulation of a simple counter-clockwise polygon:
    (m − 2, 3) vertex indices, counter-clockwise."""
    index = list(range(len(vertices)))
    triangles = []

    def cross(a: int, b: int, c: int) -> float:
        (ax, ay), (bx, by), (cx, cy) = vertices[a], vertices[b], vertices[c]
        return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)

    def inside(p: int, a: int, b: int, c: int) -> bool:
        return cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0

    guard = 0
    while len(index) > 3:
        guard += 1
        if guard > 10 * len(vertices) ** 2:
            raise ViewError("petal profile could not be triangulated: is it simple?")
        for n in range(len(index)):
            a, b, c = index[n - 1], index[n], index[(n + 1) % len(index)]
            if cross(a, b, c) <= 0:
                continue  # reflex (or straight) corner: not an ear
            others = (p for p in index if p not in (a, b, c))
            if any(inside(p, a, b, c) for p in others):
                continue
            triangles.append((a, b, c))
            del index[n]
            break
    a, b, c = index  # the last three vertices are the last triangle
    triangles.append((a, b, c))
    return np.asarray(triangles, dtype=int)


def petal_mesh(
    shape: PetalShape, phi_steps: int = DEFAULT_PHI_STEPS
) -> tuple[np.ndarray, np.ndarray]:
    """Closed, outward-oriented triangle mesh of the petal in B about O:
    vertices (N, 3) and triangles (M, 3). docs/view.md §1."""
    if phi_steps < 1:
        raise ViewError(f"phi_steps must be at least 1, got {phi_steps}")
    profile = shape.profile
    m = len(profile)
    phis = np.linspace(-shape.half_angle, shape.half_angle, phi_steps + 1)
    r, z = profile[:, 0], profile[:, 1]
    rings = [np.column_stack((r * math.sin(p), r * math.cos(p), z)) for p in phis]
    vertices = np.vstack(rings)
    tris = []
    for j in range(phi_steps):  # the swept surface, one band per profile edge
        for i in range(m):
            a, b = j * m + i, j * m + (i + 1) % m
            c, d = a + m, b + m
            tris += [(a, c, b), (b, c, d)]
    cap = triangulate_polygon(profile)
    last = phi_steps * m
    tris += [(t[0], t[1], t[2]) for t in cap]  # φ = −φo
    tris += [(last + t[0], last + t[2], last + t[1]) for t in cap]  # φ = +φo
    # (r, φ, z) → (r sin φ, r cos φ, z) reverses handedness: flip to outward.
    return vertices, np.asarray(tris, dtype=int)[:, [0, 2, 1]]


def rod_mesh(radius: float, x_aft: float, x_front: float, sides: int = ROD_SIDES):
    """Closed cylinder along X (N frame): vertices and triangles."""
    ang = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
    ring = np.column_stack((np.cos(ang), np.sin(ang))) * radius
    aft = np.column_stack((np.full(sides, x_aft), ring))
    front = np.column_stack((np.full(sides, x_front), ring))
    vertices = np.vstack((aft, front, [[x_aft, 0, 0], [x_front, 0, 0]]))
    tris = []
    for i in range(sides):
        j = (i + 1) % sides
        tris += [(i, j, sides + i), (j, sides + j, sides + i)]
        tris += [(2 * sides, j, i), (2 * sides + 1, sides + i, sides + j)]
    return vertices, np.asarray(tris, dtype=int)


def mesh_volume(vertices: np.ndarray, triangles: np.ndarray) -> float:
    """Enclosed volume of a closed oriented mesh (divergence theorem)."""
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


# ---------------------------------------------------------------- attitude


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# Rest frame of petal 1 in N: x₁ = −Z, y₁ = Y, z₁ = X (model.md §1.2).
_REST1 = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


def rest_rotation(k: int, n: int) -> np.ndarray:
    """Petal k's rest frame Nₖ → N: a turn 2π(k−1)/n about X after petal 1's."""
    return _rx(2.0 * math.pi * (k - 1) / n) @ _REST1


def body_rotation(k: int, n: int, psi: float, theta: float, phi: float) -> np.ndarray:
    """B → N for petal k from its 3-1-3 angles (rad) relative to its rest frame."""
    return rest_rotation(k, n) @ _rz(psi) @ _rx(theta) @ _rz(phi)


def place(points_b: np.ndarray, shape: PetalShape, rotation: np.ndarray, cg_n) -> np.ndarray:
    """Points given in B about O, in N: cg_N + R (p − cg_B)."""
    return np.asarray(cg_n, dtype=float) + (points_b - shape.cg) @ rotation.T


# ---------------------------------------------------------------- trajectory


def petal_index(name: str) -> int | None:
    """k of a body named 'petalk', else None."""
    match = _PETAL_NAME.match(name)
    return int(match.group(1)) if match else None


@dataclass
class Track:
    """One body's rows in time order (all stored rows)."""

    name: str
    frame: pd.DataFrame

    @property
    def k(self) -> int | None:
        return petal_index(self.name)

    def rotation(self, row: int, n: int) -> np.ndarray:
        if self.k is None:
            return np.eye(3)  # the rod is drawn translated only (docs/view.md §2)
        f = self.frame
        angles = (f[c].iloc[row] for c in ("psi_deg", "theta_deg", "phi_deg"))
        return body_rotation(self.k, n, *(math.radians(a) for a in angles))

    def cg(self, row: int) -> np.ndarray:
        return self.frame[["X_m", "Y_m", "Z_m"]].iloc[row].to_numpy(dtype=float)


TRACK_COLUMNS = ("body", "t_s", "x_m", "X_m", "Y_m", "Z_m", "r_m", "dr_m", "alpha_deg")
ANGLE_COLUMNS = ("psi_deg", "theta_deg", "phi_deg")


def tracks_from_frame(frame: pd.DataFrame) -> list[Track]:
    """Split a long trajectory table into tracks, petals first, in body order."""
    missing = [c for c in TRACK_COLUMNS + ANGLE_COLUMNS + ("regime",) if c not in frame]
    if missing:
        raise ViewError(f"trajectory has no column(s) {', '.join(missing)}")
    names = list(dict.fromkeys(frame["body"].astype(str)))
    tracks = []
    for name in names:
        rows = frame[frame["body"].astype(str) == name].sort_values("t_s")
        tracks.append(Track(name, rows.reset_index(drop=True)))
    if not any(t.k is not None for t in tracks):
        raise ViewError(f"trajectory has no petal (bodies: {', '.join(names)})")
    return tracks


def frame_rows(track: Track, max_frames: int = DEFAULT_MAX_FRAMES) -> np.ndarray:
    """Row indices drawn: evenly spaced in time, plus the first, the last and
    every change of regime or contact, so no transition is skipped."""
    if max_frames < 2:
        raise ViewError(f"max_frames must be at least 2, got {max_frames}")
    f = track.frame
    n = len(f)
    rows = set(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int).tolist())
    regime = f["regime"].astype(str).to_numpy()
    changes = np.flatnonzero(regime[1:] != regime[:-1]) + 1
    rows.update(changes.tolist())
    if "on_rod" in f:
        on = f["on_rod"].to_numpy()
        rows.update((np.flatnonzero(on[1:] != on[:-1]) + 1).tolist())
    return np.asarray(sorted(rows), dtype=int)


@dataclass
class Scene:
    """A result ready to draw: the case, its petal shape and the body tracks."""

    case: Case
    shape: PetalShape
    tracks: list[Track]

    @property
    def petals(self) -> list[Track]:
        return [t for t in self.tracks if t.k is not None]

    @property
    def rod(self) -> Track | None:
        return next((t for t in self.tracks if t.name == "rod"), None)

    @property
    def velocity(self) -> float:
        return float(self.case.core_dict()["projectile"]["velocity"])

    def petal_vertices(self, track: Track, row: int, vertices_b: np.ndarray) -> np.ndarray:
        """The petal mesh's vertices in N at one stored row."""
        return place(vertices_b, self.shape, track.rotation(row, self.shape.count), track.cg(row))

    def rod_extent(self) -> tuple[float, float]:
        """Axial span drawn for the rod: the case gives only its radius, so it
        is drawn from the petals' aft end at rest to as far again in front."""
        vertices, _ = petal_mesh(self.shape, 2)
        xs = [self.petal_vertices(t, 0, vertices)[:, 0] for t in self.petals]
        lo, hi = float(np.min(xs)), float(np.max(xs))
        return lo - 0.1 * (hi - lo), hi + (hi - lo)


def scene_from_frame(case: Case, frame: pd.DataFrame) -> Scene:
    return Scene(case.resolved(), petal_shape(case), tracks_from_frame(frame))


def load_scene(result_dir: str | Path) -> Scene:
    """The scene of a `sabotsep run` output directory (trajectory.csv, case.toml)."""
    out = Path(result_dir)
    paths = out / TRAJECTORY_CSV, out / CASE_TOML
    for path in paths:
        if not path.is_file():
            raise ViewError(f"{path} not found: expected the output directory of 'sabotsep run'")
    return scene_from_frame(load_case(paths[1]), pd.read_csv(paths[0]))
