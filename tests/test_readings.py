"""The readings study: it enumerates what it says it does, each reading reaches the
core, its station values are the runs' own, and its files are written."""

from __future__ import annotations

import itertools

import pandas as pd
import pytest

import sabotsep
from sabotsep.case import load_case
from sabotsep.cli import EXIT_BAD_INPUT, EXIT_OK, main
from sabotsep.report import readings as rd

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")


def test_the_readings_are_the_default_each_alternative_and_the_cross_product():
    default = rd.default_reading(load_case("hvp_009"))
    found = rd.readings_of(default)
    assert found[0].name == "default" and found[0].choices == ()
    keys = [tuple(sorted(r.choices)) for r in found]
    assert len(keys) == len(set(keys)), "a reading is run twice"
    names = rd.choice_names()
    for key in rd.OPEN_CHOICES:
        for value in names[key]:
            if value != default[key]:
                assert ((key, value),) in keys, f"{key}={value} alone is missing"
    for values in itertools.product(*(names[k] for k in rd.CROSSED)):
        want = tuple(
            sorted((k, v) for k, v in zip(rd.CROSSED, values, strict=True) if v != default[k])
        )
        assert want in keys, f"cross product {values} is missing"


def test_every_open_choice_of_the_core_is_studied_and_the_issues_three_are_crossed():
    assert set(rd.OPEN_CHOICES) == {
        "attached_corner",
        "scoop_loading",
        "contact",
        "reference_pressure",
        "pulse_base",
    }
    assert rd.CROSSED == ("scoop_loading", "contact", "reference_pressure")
    names = rd.choice_names()
    assert names["reference_pressure"] == ["gauge", "absolute"]
    assert names["pulse_base"] == ["corner", "stagnation"]
    default = rd.default_reading(load_case("hvp_009"))
    found = rd.readings_of(default)
    crossed = 1
    for key in rd.CROSSED:
        crossed *= len(names[key])
    alone = sum(len(names[k]) - 1 for k in rd.OPEN_CHOICES)
    # The default and the one-at-a-time alternatives are members of the cross
    # product unless they change a choice outside it.
    outside = sum(len(names[k]) - 1 for k in rd.OPEN_CHOICES if k not in rd.CROSSED)
    assert len(found) == crossed + outside
    assert alone >= outside


@pytest.fixture(scope="module")
def small():
    default = rd.default_reading(load_case("hvp_009"))
    alternative = next(
        rd.Reading(f"scoop_loading={v}", (("scoop_loading", v),))
        for v in rd.choice_names()["scoop_loading"]
        if v != default["scoop_loading"]
    )
    return rd.readings("hvp_009", only=[rd.Reading("default", ()), alternative])


def test_the_default_row_is_a_plain_run_of_the_case(small):
    row = small.table().iloc[0]
    direct = sabotsep.simulate("hvp_009")
    at3 = direct.at_distance(3.0)
    petal = at3[at3["body"] == "petal1"].iloc[0]
    assert row["dr_mm@3m"] == pytest.approx(1e3 * petal["dr_m"], rel=1e-9)
    assert row["alpha_deg@3m"] == pytest.approx(petal["alpha_deg"], rel=1e-9)
    assert row["n_steps"] == direct.summary["n_steps"]


def test_an_alternative_reading_reaches_the_core(small):
    table = small.table()
    assert table.iloc[1]["dr_mm@end"] != table.iloc[0]["dr_mm@end"]


def test_every_reading_has_a_verdict_on_every_trend(small):
    trends = small.trends()
    assert len(trends) == len(small.runs) * len(rd.TRENDS)
    assert set(trends["verdict"]) <= {"reproduced", "not reproduced", "not evaluated"}


def test_the_trends_failing_under_the_default_are_its_own_verdicts(small):
    trends = small.trends()
    default = trends[trends["reading"] == "default"].set_index("trend")["verdict"]
    failing = small.failing_under_default()
    assert failing == [label for label, _ in rd.TRENDS if default[label] == "not reproduced"]
    labels = {label for label, _ in rd.TRENDS}
    assert set(rd.WHY_NOT) <= labels, "an explanation names no trend"


def test_the_report_section_names_the_failing_trends(small, tmp_path):
    from html import escape
    from types import SimpleNamespace

    from sabotsep.report.html import readings_html

    page = readings_html(SimpleNamespace(readings=small), tmp_path)
    assert " × ".join(k.replace("_", " ") for k in rd.CROSSED) in page
    for label in small.failing_under_default():
        assert escape(label) in page


def test_the_cli_writes_the_three_files(tmp_path, monkeypatch, small):
    monkeypatch.setattr(rd, "readings", lambda case, only=None: small)
    out = tmp_path / "r"
    assert main(["readings", "hvp_009", "--out", str(out)]) == EXIT_OK
    assert (out / "readings.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    table = pd.read_csv(out / "readings.csv")
    assert list(table["reading"]) == [r.reading.name for r in small.runs]
    assert len(pd.read_csv(out / "trends.csv")) == len(small.runs) * len(rd.TRENDS)


def test_a_wrong_model_name_is_refused_listing_the_valid_ones(capsys):
    code = main(["run", "hvp_009", "--set", "models.contact=glued", "--out", "unused"])
    assert code == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "models.contact" in err and "frictionless" in err
