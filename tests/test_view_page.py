"""The viewer page's content (docs/view.md §5): contact and aerodynamic
regime in separate channels, the same in the scene and on the plates; a
legend entry per petal and a rod trace in the 2-D plots; plotly.js inline or
in one file beside the page."""

from __future__ import annotations

import math

import pytest

from sabotsep.cli import main
from sabotsep.outputs import write_run
from sabotsep.simulation import simulate
from sabotsep.view import ViewError, load_scene, plate_crossings, write_view
from sabotsep.view.page import PLOTLY_JS, plate_figure, scene_figure
from sabotsep.view.plates import CONTACT_COLOUR, REGIME_COLOURS, on_rod_at
from sabotsep.view.scene import frame_rows

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")
MAX_FRAMES = 24
LITERAL_ON_ROD = {
    "models.scoop_loading": "literal",
    "models.reference_pressure": "gauge",
    "models.contact": "frictionless",
}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    # The whole hvp_009 run under the literal, gauge reading with the
    # frictionless contact: free flight from 4.32 m with the petals still
    # pivoting on the rod, so both channels show at once.
    out = tmp_path_factory.mktemp("view_page")
    result = simulate("hvp_009", LITERAL_ON_ROD)
    write_run(result, result.case, out)
    return out


@pytest.fixture(scope="module")
def scene(run_dir):
    return load_scene(run_dir)


@pytest.fixture(scope="module")
def figure(scene):
    return scene_figure(scene, MAX_FRAMES, 4)


def _frame_meshes(frame):
    """A frame's petal meshes: vertices and colour only (the triangles stay)."""
    meshes = [d for d in frame.data if d.type == "mesh3d"]
    assert all(d.i is None and d.name is None for d in meshes)
    return meshes


def test_mesh_colour_is_the_regime_and_the_contact_marker_is_the_contact(scene, figure):
    rows = frame_rows(scene.petals[0], MAX_FRAMES)
    assert len(figure.frames) == len(rows)
    seen = set()
    for frame, row in zip(figure.frames, rows, strict=True):
        meshes = _frame_meshes(frame)
        contact = next(d for d in frame.data if d.type == "scatter3d")
        for mesh, track, x in zip(meshes, scene.petals, contact.x, strict=True):
            regime = track.frame["regime"].iloc[row]
            assert mesh.color == REGIME_COLOURS[regime]
            assert (x is not None) == on_rod_at(track, row)
            seen.add((regime, x is not None))
    # hvp_009 shows both channels at once: in free flight while on the rod
    assert ("free_flight", True) in seen and ("interaction", True) in seen


def test_the_plate_uses_the_same_channels(scene):
    crossings = plate_crossings(scene, 4.5)  # past the free-flight switch
    fig = plate_figure(crossings, 4.5)
    footprints = [t for t in fig.data if t.fill == "toself"]
    diamonds = {t.name for t in fig.data if t.marker.symbol == "diamond"}
    assert any(c.on_rod for c in crossings)
    for trace, c in zip(footprints, crossings, strict=True):
        if c.body == "rod":
            continue
        assert c.regime == "free_flight"
        assert trace.fillcolor == REGIME_COLOURS["free_flight"]
        assert (f"{c.body} on the rod" in diamonds) == c.on_rod
        diamond = next(t for t in fig.data if t.name == f"{c.body} on the rod")
        assert diamond.marker.color == CONTACT_COLOUR
        # at the petal's aft end, which pivots on the rod's surface r = R1
        r = math.hypot(diamond.x[0], diamond.y[0])
        assert r == pytest.approx(1e3 * scene.shape.rod_radius, rel=1e-3)


def test_each_petal_and_the_rod_have_a_legend_entry_and_lines(scene, figure):
    lines = [d for d in figure.data if d.type == "scatter" and d.mode == "lines"]
    names = [t.name for t in scene.tracks]
    assert sorted({d.name for d in lines}) == sorted(names)
    for name in names:
        mine = [d for d in lines if d.name == name]
        assert {d.xaxis for d in mine} == {"x", "x2"}  # radial and angular plots
        assert sum(bool(d.showlegend) for d in mine) == 1  # one entry toggles both
        assert len({d.line.color for d in mine}) == 1
    key = [d.name for d in figure.data if d.legendgroup == "key"]
    assert key == ["interaction", "free flight", "on the rod"]


def test_plotly_directory_writes_the_library_once_beside_a_small_page(run_dir, tmp_path):
    from plotly.offline import get_plotlyjs

    paths = write_view(run_dir, max_frames=4, phi_steps=2, plotly="directory")
    page, library = paths["view.html"], paths[PLOTLY_JS]
    assert library == run_dir / PLOTLY_JS
    assert library.read_text(encoding="utf-8") == get_plotlyjs()
    text = page.read_text(encoding="utf-8")
    assert f'src="{PLOTLY_JS}"' in text
    assert page.stat().st_size < len(get_plotlyjs()) / 4
    inline = write_view(run_dir, max_frames=4, phi_steps=2)["view.html"]
    assert inline.stat().st_size > len(get_plotlyjs())
    assert f'src="{PLOTLY_JS}"' not in inline.read_text(encoding="utf-8")
    with pytest.raises(ViewError, match="expected one of inline, directory"):
        write_view(run_dir, plotly="cdn")


def test_view_command_takes_plotly_directory(tmp_path, capsys):
    result = simulate("hvp_009", {"solver.end_time": "0.3 ms"})
    write_run(result, result.case, tmp_path)
    assert main(["view", str(tmp_path), "--plotly", "directory"]) == 0
    assert (tmp_path / PLOTLY_JS).is_file()
    assert PLOTLY_JS in capsys.readouterr().out
    refused = main(["view", str(tmp_path), "--plotly", "cdn"])  # argparse refuses it
    assert refused == 2
    assert "invalid choice: 'cdn'" in capsys.readouterr().err


def test_dotted_lines_mark_where_each_petal_enters_free_flight(scene, figure):
    lines = [shape for shape in figure.layout.shapes if shape.line.dash == "dot"]
    assert len(lines) == 2 * len(scene.petals)  # in both 2-D plots
    for track in scene.petals:
        first = track.frame[track.frame["regime"] == "free_flight"]["x_m"].iloc[0]
        assert 4.2 < first < 4.4  # this reading of hvp_009: 4.32 m, to the output spacing
        assert sum(shape.x0 == first for shape in lines) >= 2
