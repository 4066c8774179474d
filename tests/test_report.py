"""The paper report: it builds from the built-in cases, every figure it shows is a
PNG beside it, its tables have the rows the study defines, and the claims are
measured by their stated criteria (checked on synthetic curves whose verdict is
known in advance)."""

from __future__ import annotations

import math
import os
import struct
import types
import zlib
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

import sabotsep
from sabotsep.cli import EXIT_BAD_INPUT, EXIT_OK, main
from sabotsep.report import paper, sources
from sabotsep.results import SimulationResult

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Page(HTMLParser):
    """Image sources, links and table rows (cell texts) by table id."""

    def __init__(self) -> None:
        super().__init__()
        self.images: list[str] = []
        self.links: list[str] = []
        self.tables: dict[str, list[list[str]]] = {}
        self._table: str | None = None
        self._in_body = False
        self._row: list[str] | None = None
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs["src"])
        elif tag in ("a", "link", "script") and (attrs.get("href") or attrs.get("src")):
            self.links.append(attrs.get("href") or attrs.get("src"))
        elif tag == "table":
            self._table = attrs.get("id", "")
            self.tables.setdefault(self._table, [])
        elif tag == "tbody":
            self._in_body = True
        elif tag == "tr" and self._in_body:
            self._row = []
        elif tag == "td" and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[self._table].append(self._row)
            self._row = None
        elif tag == "tbody":
            self._in_body = False

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def png_size(path: Path) -> tuple[int, int]:
    """Width and height from a PNG's IHDR chunk, checking its signature and CRC."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, f"{path.name} is not a PNG"
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR" and length == 13
    body = data[16 : 16 + length]
    (crc,) = struct.unpack(">I", data[16 + length : 20 + length])
    assert crc == zlib.crc32(kind + body), f"{path.name}: IHDR CRC mismatch"
    assert data.rstrip(b"\x00").endswith(b"IEND\xaeB`\x82"), f"{path.name} is truncated"
    return struct.unpack(">II", body[:8])


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The report built by the command from an empty working directory, into a
    relative output directory (the page's links must not depend on either)."""
    work = tmp_path_factory.mktemp("report")
    here = os.getcwd()
    os.chdir(work)
    try:
        assert main(["report", "paper", "--out", "paper"]) == EXIT_OK
    finally:
        os.chdir(here)
    out = work / "paper"
    text = (out / "index.html").read_text(encoding="utf-8")
    assert "sabotsep report paper --out paper" in text  # the command that regenerates it
    page = Page()
    page.feed(text)
    return out, page


def test_every_figure_the_page_shows_is_a_png_beside_it(built):
    out, page = built
    # Figure 9 (a, b, steps), Figures 10-13 (a, b each) and the readings' spread.
    assert len(page.images) == 3 + 2 * len(paper.SHOTS) + 1
    assert "readings.png" in page.images
    for src in page.images:
        assert not src.startswith(("/", "http:", "https:", "data:")), src
        width, height = png_size(out / src)
        assert width >= 400 and height >= 300, (src, width, height)


def test_the_page_fetches_nothing_and_its_links_exist(built):
    out, page = built
    assert page.links, "the case files should be linked"
    for href in page.links:
        assert "://" not in href and not href.startswith("/"), href
        assert (out / href).is_file(), href


def test_each_linked_case_reruns_the_run_it_names(built):
    out, page = built
    cases = {Path(h).stem: out / h for h in page.links if h.endswith(".toml")}
    assert len(cases) == len(page.tables["runs-table"])
    old = sabotsep.load_case(cases["figure9_free_old_rkf56"]).resolved()
    assert (old.solver.method, old.solver.controller) == ("rkf56", "halving")
    assert sabotsep.load_case(cases["figure11_original"]).models.preset == "original"
    assert "figure13_original" not in cases  # the paper ran HVP_016 modified only


def test_the_step_table_has_the_six_schemes_beside_the_papers_counts(built):
    _, page = built
    rows = page.tables["steps-table"]
    assert len(rows) == 6
    assert [row[1] for row in rows] == ["rkf56", "rkf23", "rkf56", "rkf67", "rkf78", "rkf89"]
    assert [row[2] for row in rows] == ["halving"] + ["standard"] * 5
    assert [int(row[-1]) for row in rows] == [189, 125, 141, 152, 188, 139]
    for row in rows:
        accepted, rejected, attempts = (int(v) for v in row[3:6])
        assert accepted > 0 and attempts == accepted + rejected


def test_the_claims_table_has_one_row_per_claim_with_a_verdict(built):
    _, page = built
    rows = page.tables["claims-table"]
    assert len(rows) == 7
    verdicts = {paper.REPRODUCED, paper.NOT_REPRODUCED, paper.NOT_EVALUATED}
    for row in rows:
        assert len(row) == 5 and row[-1] in verdicts, row
        assert row[3], f"claim without numbers: {row[0]}"


def test_the_step_counts_shown_are_the_simulations_own():
    """The table reports what the core counted, not a number of the report's."""
    fig9 = paper.figure9()
    (old, old_run) = fig9.old
    again = sabotsep.simulate(
        "hvp_009",
        {
            "solver.method": "rkf56",
            "solver.controller": "halving",
            "solver.max_step": "2.25e-3 s",
        },
    )
    assert old.paper_steps == 189
    assert old_run.steps == again.summary["n_steps"]
    assert old_run.rejected == again.summary["n_rejected"]
    # With the case's own largest step, every scheme is held to the same cap:
    # at least the run's length over the cap. (Steps ended at a switch of the
    # loads, model.md §3.9, regrow over several steps, so there is no upper
    # bound of one step per switch.)
    cap_steps = math.ceil(2.25e-3 / 1e-4 - 1e-9)
    for _, run in fig9.capped:
        assert run.steps >= cap_steps, run.label


# ---------------------------------------------------------------- the measuring logic


def fake_run(key: str, x: np.ndarray, dr: np.ndarray, alpha: np.ndarray, steps=10) -> paper.Run:
    n = len(x)
    columns = {
        "body": np.array([paper.PETAL] * n),
        "t_s": x / 2600.0,
        "x_m": x,
        "r_m": dr + 0.01,
        "dr_m": dr,
        "alpha_deg": alpha,
        "regime": np.array(["free_flight"] * n),
    }
    summary = {"n_steps": steps, "n_rejected": 0, "n_fevals": 13 * steps}
    result = SimulationResult(columns=columns, summary=summary)
    return paper.Run(key, key, sabotsep.load_case("hvp_009").resolved(), result, 0.0)


X = np.linspace(0.0, 6.0, 61)


def fake_comparison(dr_mod, dr_orig, a_mod, a_orig, analytic=None, measured=()):
    shot = paper.Shot(10, "hvp_009", "HVP_009", 380, True)
    return paper.Comparison(
        shot,
        fake_run("modified", X, dr_mod * X**2, a_mod * X**2),
        fake_run("original", X, dr_orig * X**2, a_orig * X**2),
        analytic,
        list(measured),
    )


def fake_figure9(steps: list[int]) -> paper.Figure9:
    runs = [
        (s, fake_run(s.key, X, 1e-3 * X**2, X**2, steps=n))
        for s, n in zip(paper.FIGURE9_SCHEMES, steps, strict=True)
    ]
    return paper.Figure9(runs, runs, [(1e-5, runs)], "1e-4 s", 0.0, 0.0, 0.036, 36.0)


def verdicts(claims: list[paper.Claim]) -> list[str]:
    return [c.verdict for c in claims]


def test_claims_follow_their_criteria_on_known_curves():
    analytic = sources.Curve("analytical model", X, 0.5e-3 * X**2, 1.5 * X**2)
    agree = fake_comparison(1e-3, 2e-3, 1.0, 1.1, analytic)  # α 9 % apart
    fig9 = fake_figure9([189, 125, 141, 152, 188, 139])  # the paper's counts
    assert verdicts(paper.claims(fig9, [agree])) == [paper.REPRODUCED] * 7

    # Reversed: the modified code above the original, angles 50 % apart, the
    # analytical model above in Δr and below in α, one new scheme slower.
    analytic = sources.Curve("analytical model", X, 3e-3 * X**2, 0.5 * X**2)
    disagree = fake_comparison(2e-3, 1e-3, 1.5, 1.0, analytic)
    fig9 = fake_figure9([189, 125, 190, 152, 188, 100])
    assert verdicts(paper.claims(fig9, [disagree])) == [paper.NOT_REPRODUCED] * 6 + [
        paper.REPRODUCED
    ]


def test_similar_angle_criterion_sits_at_twenty_percent():
    fig9 = fake_figure9([189, 125, 141, 152, 188, 139])
    inside = paper.claims(fig9, [fake_comparison(1e-3, 2e-3, 1.19, 1.0)])[1]
    outside = paper.claims(fig9, [fake_comparison(1e-3, 2e-3, 1.21, 1.0)])[1]
    assert (inside.verdict, outside.verdict) == (paper.REPRODUCED, paper.NOT_REPRODUCED)


def test_without_an_analytical_model_its_claims_are_not_evaluated():
    fig9 = fake_figure9([189, 125, 141, 152, 188, 139])
    out = paper.claims(fig9, [fake_comparison(1e-3, 2e-3, 1.0, 1.0)])
    assert [c.verdict for c in out[2:4]] == [paper.NOT_EVALUATED] * 2


def test_the_last_station_is_the_farthest_measured_point_in_range():
    point = sources.MeasuredPoint(4.0, 0.01, 10.0, 0.001, 1.0, "X-ray", "s1", "hvp_009")
    beyond = sources.MeasuredPoint(7.0, 0.01, 10.0, 0.001, 1.0, "X-ray", "s1", "hvp_009")
    assert fake_comparison(1e-3, 2e-3, 1, 1, measured=[point, beyond]).station_x_m == 4.0
    assert fake_comparison(1e-3, 2e-3, 1, 1).station_x_m == X[-1]


def test_largest_spread_is_the_offset_between_shifted_curves():
    x = np.linspace(0.0, 5.0, 51)
    a = sources.Curve("a", x, np.sin(x), x**2)
    b = sources.Curve("b", x, np.sin(x) + 2e-4, x**2 - 3e-2)
    c = sources.Curve("c", x[5:], np.sin(x[5:]) - 1e-4, x[5:] ** 2)
    dr, alpha = paper.largest_spread([a, b, c])
    assert dr == pytest.approx(3e-4, rel=1e-9)
    assert alpha == pytest.approx(3e-2, rel=1e-9)


# ---------------------------------------------------------------- the adapters


def test_the_analytic_adapter_takes_a_function_or_a_module(monkeypatch):
    class Answer:
        x_m = np.array([2.0, 0.0, 1.0])
        dr_m = np.array([4.0, 0.0, 1.0])
        alpha_deg = np.array([8.0, 0.0, 2.0])

    monkeypatch.setattr(sabotsep, "analytic", lambda case: Answer(), raising=False)
    curve = sources.analytic_curve(sabotsep.load_case("hvp_009"))
    np.testing.assert_array_equal(curve.x_m, [0.0, 1.0, 2.0])  # sorted by x
    np.testing.assert_array_equal(curve.dr_m, [0.0, 1.0, 4.0])
    module = types.SimpleNamespace(analytic=lambda case: Answer())
    monkeypatch.setattr(sabotsep, "analytic", module)
    assert sources.analytic_curve(sabotsep.load_case("hvp_009")).at(1.5) == (2.5, 5.0)


def test_bad_data_is_a_usage_error_naming_it(tmp_path, capsys):
    assert main(["report", "paper", "--out", str(tmp_path), "--data", "none.csv"]) == (
        EXIT_BAD_INPUT
    )
    assert "none.csv" in capsys.readouterr().err
    data = tmp_path / "points.csv"
    data.write_text("x [m],dr [kg]\n1,2\n")
    args = ["report", "paper", "--out", str(tmp_path / "r"), "--data", f"hvp_009={data}"]
    assert main(args) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "dr" in err and "kg" in err
    assert not (tmp_path / "r" / "index.html").exists()


def test_measured_points_reach_their_figure_and_set_the_station(tmp_path):
    """Points of a file given as CASE=FILE are drawn on that case's figure, and the
    farthest one inside the models' range becomes the last station."""
    from sabotsep.plotting import save_figure
    from sabotsep.report.figures import comparison_panel

    data = tmp_path / "shots.csv"
    data.write_text(
        "shot,x [ft],dr [in],dr_unc [in],alpha [deg],alpha_unc [deg],source\n"
        "S1,10,0.2,0.01,5,0.5,xray\n"
        "S1,15,0.5,0.01,,,witness_plate\n"
    )
    files = paper.data_files([f"hvp_015={data}"])
    assert files == [sources.DataFile(data, "hvp_015")]
    points = sources.load_measurements(files[0])
    assert [p.x_m for p in points] == pytest.approx([3.048, 4.572])  # ft -> m, exact
    assert points[0].dr_m == pytest.approx(5.08e-3)
    assert points[0].dr_sigma_m == pytest.approx(2.54e-4)
    assert np.isnan(points[1].alpha_deg) and points[1].alpha_sigma_deg == 0.0
    hvp_015 = paper.comparison(paper.SHOTS[1], points)
    hvp_009 = paper.comparison(paper.SHOTS[0], points)
    assert len(hvp_015.measured) == 2 and hvp_009.measured == []
    assert hvp_015.station_x_m == pytest.approx(4.572)
    png = save_figure(comparison_panel(hvp_015, "radial"), tmp_path / "f.png")
    assert png_size(png)[0] > 0


def test_a_file_without_a_case_places_points_by_their_shot(tmp_path):
    data = tmp_path / "shots.csv"
    data.write_text("shot,x [m],dr [mm]\nhvp_016,2,10\nS7,3,12\n")
    (file,) = paper.data_files(str(data))
    points = sources.load_measurements(file)
    assert [p.belongs_to("hvp_016") for p in points] == [True, False]
    assert sources.DataFile.parse("hvp_099=x.csv", paper.SHOT_CASES).case is None


def test_a_failing_analytical_model_is_shown_and_leaves_its_claims_open(monkeypatch):
    def analytic(case):
        raise ValueError("petal.scoop_angles: three segments not supported")

    monkeypatch.setattr(sabotsep, "analytic", analytic, raising=False)
    c = paper.comparison(paper.SHOTS[3], [])
    assert c.analytic is None and "three segments" in c.analytic_error
    out = paper.claims(fake_figure9([189, 125, 141, 152, 188, 139]), [c])
    assert [claim.verdict for claim in out[2:4]] == [paper.NOT_EVALUATED] * 2
    assert "failed" in out[2].numbers[0]
