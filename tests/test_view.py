"""The viewer's geometry, placement, witness plates and dispersion, verified
against closed forms and invariants of the model (docs/view.md)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from sabotsep.cli import main
from sabotsep.outputs import write_run
from sabotsep.simulation import simulate
from sabotsep.view import ViewError, dispersion_ellipse, load_scene, plate_crossings, write_view
from sabotsep.view.page import scene_figure
from sabotsep.view.plates import body_crossing
from sabotsep.view.scene import (
    PetalShape,
    body_rotation,
    mesh_volume,
    petal_mesh,
    rest_rotation,
    triangulate_polygon,
)

CASE = "hvp_009"
SHORT_RUN = {"solver.end_time": "0.6 ms"}


def rectangle_shape(a=0.01, b=0.03, length=0.05, n=4) -> PetalShape:
    profile = np.array([[a, 0.0], [b, 0.0], [b, length], [a, length]])
    return PetalShape(profile, math.pi / n, n, np.zeros(3), np.zeros(3), a)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("view_run")
    result = simulate(CASE, SHORT_RUN)
    write_run(result, result.case, out)
    return out


@pytest.fixture(scope="module")
def scene(run_dir):
    return load_scene(run_dir)


# ---------------------------------------------------------------- meshes


@pytest.mark.parametrize("steps", [1, 4, 16, 64])
def test_swept_rectangle_volume_is_the_chordal_closed_form(steps):
    # Each azimuth step of angle Δ replaces the sector ½r²Δ by the triangle
    # ½r² sin Δ, so the mesh encloses exactly sin(Δ)/Δ of φo(b² − a²)L.
    a, b, length, n = 0.01, 0.03, 0.05, 4
    shape = rectangle_shape(a, b, length, n)
    v, t = petal_mesh(shape, steps)
    delta = 2 * shape.half_angle / steps
    exact = shape.half_angle * (b * b - a * a) * length
    assert mesh_volume(v, t) == pytest.approx(exact * math.sin(delta) / delta, rel=1e-12)


def test_petal_mesh_is_closed_and_consistently_oriented():
    shape = rectangle_shape()
    _, tris = petal_mesh(shape, 7)
    edges: dict[tuple[int, int], int] = {}
    for tri in tris:
        for e in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges[e] = edges.get(e, 0) + 1
    # every directed edge once, and its reverse once: a closed oriented surface
    assert all(count == 1 for count in edges.values())
    assert all((b, a) in edges for a, b in edges)


def test_ear_clipping_covers_a_non_convex_profile():
    # an L-shaped profile (a reflex corner), area 3 by the shoelace formula
    poly = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
    tris = triangulate_polygon(poly)
    p = poly[tris]
    u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    areas = 0.5 * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
    assert len(tris) == len(poly) - 2
    assert (areas > 0).all()
    assert areas.sum() == pytest.approx(3.0, rel=1e-14)


def test_rest_frames_follow_model_conventions():
    # model.md §1.2: y_k = cos ψk Y + sin ψk Z, z_k = X, x_k = y_k × z_k.
    n = 5
    for k in range(1, n + 1):
        psi = 2 * math.pi * (k - 1) / n
        y = np.array([0.0, math.cos(psi), math.sin(psi)])
        z = np.array([1.0, 0.0, 0.0])
        expected = np.column_stack((np.cross(y, z), y, z))
        np.testing.assert_allclose(rest_rotation(k, n), expected, atol=1e-15)


def test_euler_313_is_z_x_z():
    # θ alone about the body x axis tips body z away from X toward −y_k...
    # whatever the sign, the angle between body z and X equals |θ|, and ψ, φ
    # turn about X-parallel axes only at θ = 0 (so body z stays along X).
    r = body_rotation(1, 4, 0.3, 0.0, -0.7)
    np.testing.assert_allclose(r[:, 2], [1, 0, 0], atol=1e-15)
    r = body_rotation(2, 4, 0.0, 0.2, 0.0)
    assert math.acos(r[0, 2]) == pytest.approx(0.2, rel=1e-12)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-15)


# ---------------------------------------------------------------- placement


def test_petals_tile_the_ring_at_rest(scene):
    # At t = 0 petal k fills the sector ψk ± φo about X between R1 and the lip radius.
    shape = scene.shape
    v_b, _ = petal_mesh(shape, 8)
    r_lo, r_hi = shape.profile[:, 0].min(), shape.profile[:, 0].max()
    for track in scene.petals:
        v = scene.petal_vertices(track, 0, v_b)
        psi = 2 * math.pi * (track.k - 1) / shape.count
        az = np.angle(np.exp(1j * (np.arctan2(v[:, 2], v[:, 1]) - psi)))
        assert np.abs(az).max() <= shape.half_angle + 1e-9
        radius = np.hypot(v[:, 1], v[:, 2])
        assert radius.min() >= r_lo - 1e-9 and radius.max() <= r_hi + 1e-9


def test_pivot_stays_on_the_rod_surface_while_on_rod(scene):
    # The contact constraint (model.md §7.3): the aft pivot sits on r = R1.
    # The pivot is placed from the trajectory's cg and Euler angles, so this
    # checks the reconstructed attitude against the core's constraint. Rows
    # between steps come from the dense output (model.md §3.5, §3.8), which
    # holds the constraint only to its own accuracy.
    shape = scene.shape
    track = scene.petals[1]
    on = np.flatnonzero(track.frame["on_rod"].to_numpy() > 0.5)
    assert on.size > 3
    for row in on:
        p = scene.petal_vertices(track, row, shape.aft_contact[None, :])[0]
        assert math.hypot(p[1], p[2]) == pytest.approx(shape.rod_radius, rel=1e-5)


def test_attitude_reproduces_the_core_pitch(scene):
    # α is the angle between body z and X (model.md §1.5), positive outward.
    for track in scene.petals:
        f = track.frame
        for row in range(0, len(f), 7):
            r = track.rotation(row, scene.shape.count)
            alpha = math.degrees(math.acos(np.clip(r[0, 2], -1, 1)))
            assert alpha == pytest.approx(abs(f["alpha_deg"].iloc[row]), abs=1e-6)
            radial = r[1:, 2] @ np.array([f["Y_m"].iloc[row], f["Z_m"].iloc[row]])
            if abs(f["alpha_deg"].iloc[row]) > 0.01:
                assert np.sign(radial) == np.sign(f["alpha_deg"].iloc[row])


# ---------------------------------------------------------------- plates


def _union_area(triangles: np.ndarray, cells: int = 300) -> float:
    """Area covered by the union of 2-D triangles, by point sampling."""
    lo, hi = triangles.reshape(-1, 2).min(axis=0), triangles.reshape(-1, 2).max(axis=0)
    gy, gz = np.meshgrid(*(np.linspace(a, b, cells) for a, b in zip(lo, hi, strict=True)))
    pts = np.column_stack((gy.ravel(), gz.ravel()))
    covered = np.zeros(len(pts), dtype=bool)
    for a, b, c in triangles:
        ab, ac, ap = b - a, c - a, pts - a
        d = ab[0] * ac[1] - ab[1] * ac[0]
        if abs(d) < 1e-30:
            continue
        u = (ap[:, 0] * ac[1] - ap[:, 1] * ac[0]) / d
        w = (ab[0] * ap[:, 1] - ab[1] * ap[:, 0]) / d
        covered |= (u >= 0) & (w >= 0) & (u + w <= 1)
    return covered.mean() * np.prod(hi - lo)


def test_footprint_at_rest_is_the_annular_sector(scene):
    # A plate met at t = 0: the petal's shadow along X is the sector
    # 2φo between its innermost and outermost radius, area φo (rmax² − rmin²).
    lead = scene.petals[0]
    first = lead.frame.iloc[0]
    c = body_crossing(scene, lead, float(first["x_m"] + first["X_m"]))
    r = scene.shape.profile[:, 0]
    exact = scene.shape.half_angle * (r.max() ** 2 - r.min() ** 2)
    assert _union_area(c.footprint) == pytest.approx(exact, rel=0.02)


def synthetic_frame(h: float, velocity=2500.0, end=1e-3) -> pd.DataFrame:
    """Petal 1 (of 4) on a known path: X = −c t², Y = y0 + e t², pitch w t."""
    t = np.arange(0.0, end + h / 2, h)
    c, y0, e, w = 4.0e3, 0.0108, 2.0e3, 2.0e3
    rows = {
        "body": ["petal1"] * len(t),
        "t_s": t,
        "x_m": velocity * t,
        "X_m": -c * t * t,
        "Y_m": y0 + e * t * t,
        "Z_m": np.zeros_like(t),
        "r_m": y0 + e * t * t,
        "dr_m": e * t * t,
        "alpha_deg": w * t,
        "psi_deg": np.full_like(t, 180.0),
        "theta_deg": w * t,
        "phi_deg": np.full_like(t, -180.0),
        "regime": ["interaction"] * len(t),
        "on_rod": np.zeros_like(t),
    }
    return pd.DataFrame(rows)


def test_plate_crossing_converges_at_second_order(scene):
    # On the known path the cg meets a plate at D when V t − c t² = D (a
    # quadratic); linear interpolation in time errs by O(h²): halving the
    # output interval quarters the largest error over many plates, in t, r, α.
    from sabotsep.view.scene import scene_from_frame

    velocity, c, e, w, y0 = 2500.0, 4.0e3, 2.0e3, 2.0e3, 0.0108
    distances = np.linspace(0.3, 2.2, 97)
    t_exact = (velocity - np.sqrt(velocity**2 - 4 * c * distances)) / (2 * c)
    exact = np.column_stack((t_exact, y0 + e * t_exact**2, w * t_exact))
    mesh = petal_mesh(scene.shape, 2)
    worst = []
    for h in (4e-5, 2e-5, 1e-5):
        s = scene_from_frame(scene.case, synthetic_frame(h))
        got = [body_crossing(s, s.petals[0], d, mesh) for d in distances]
        values = np.array([[g.t_s, g.r_m, g.alpha_deg] for g in got])
        worst.append(np.abs(values - exact).max(axis=0))
    worst = np.array(worst)
    assert (worst[0] > 0).all()
    for coarse, fine in zip(worst[:-1], worst[1:], strict=True):
        np.testing.assert_allclose(coarse / fine, 4.0, rtol=0.1)


def test_rod_on_the_plate_is_its_section(scene):
    crossings = plate_crossings(scene, 1.0)
    rod = next(c for c in crossings if c.body == "rod")
    assert (rod.y_m, rod.z_m) == (0.0, 0.0)
    u = rod.footprint[:, 1] - rod.footprint[:, 0]
    v = rod.footprint[:, 2] - rod.footprint[:, 0]
    area = 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]).sum()
    assert area == pytest.approx(math.pi * scene.shape.rod_radius**2, rel=0.01)


def test_plate_outside_the_computed_range_is_a_clear_error(scene):
    with pytest.raises(ViewError, match=r"plate at 500.0 m: petal1 covers .* expected the plate"):
        plate_crossings(scene, 500.0)


# ---------------------------------------------------------------- dispersion


def test_dispersion_ellipses_of_a_known_gaussian():
    # Semi-axes are n·sqrt(eigenvalues of C); a 2-D Gaussian puts
    # 1 − exp(−n²/2) of its mass inside the n-σ ellipse (39.3 %, 86.5 %).
    rng = np.random.default_rng(7)
    angle = 0.6
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    cov = rot @ np.diag([4e-6, 1e-6]) @ rot.T
    pts = rng.multivariate_normal([0.01, -0.02], cov, size=40000)
    for n in (1.0, 2.0):
        e = dispersion_ellipse(pts, n)
        np.testing.assert_allclose(e.semi_axes, n * np.array([2e-3, 1e-3]), rtol=0.02)
        assert math.tan(e.angle_rad) == pytest.approx(math.tan(angle), rel=0.03)
        assert e.contains(pts).mean() == pytest.approx(1 - math.exp(-n * n / 2), abs=0.01)


def test_dispersion_rejects_bad_points():
    with pytest.raises(ViewError, match=r"\(N, 2\) array, got shape \(4,\)"):
        dispersion_ellipse(np.zeros(4))
    with pytest.raises(ViewError, match="at least 3 points, got 2"):
        dispersion_ellipse(np.zeros((2, 2)))


# ---------------------------------------------------------------- page and CLI


def test_frames_are_decimated_not_the_data(scene):
    fig = scene_figure(scene, max_frames=20, phi_steps=6)
    lead = scene.petals[0]
    assert 2 <= len(fig.frames) <= 20 + 4  # + regime and contact changes
    line = next(d for d in fig.data if d.type == "scatter" and d.name == lead.name)
    assert len(line.x) == len(lead.frame)  # every stored row still drawn in the plots
    meshes = [d for d in fig.data if d.type == "mesh3d"]
    assert len(meshes) == len(scene.petals) + 1


def test_view_command_writes_offline_page_and_plates(run_dir, capsys):
    assert main(["view", str(run_dir), "--plate", "1 m", "--plate", "40 in"]) == 0
    page = (run_dir / "view.html").read_text(encoding="utf-8")
    assert 'id="scene"' in page and 'id="plate-1m"' in page
    assert "<script src=" not in page  # nothing fetched at view time
    for name in ("plate_1m.png", "plate_1.016m.png"):
        data = (run_dir / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_view_command_bad_plate_unit(run_dir, capsys):
    assert main(["view", str(run_dir), "--plate", "3 kg"]) == 2
    err = capsys.readouterr().err
    assert "--plate: '3 kg'" in err and "expected a length" in err


def test_view_command_missing_directory(tmp_path, capsys):
    assert main(["view", str(tmp_path / "nowhere")]) == 2
    assert "nowhere: no such folder" in capsys.readouterr().err


def test_write_view_is_callable_directly(run_dir):
    paths = write_view(run_dir, [0.8], max_frames=10, phi_steps=4)
    assert set(paths) == {"plate_0.8m.png", "view.html"}
