"""Legacy AVCO decks: the two Table 1 decks import, run and round-trip; the
imported values agree with Table 2 and with the hand-made hvp_009 case; bad
decks fail cleanly and leave nothing behind."""

from __future__ import annotations

import random

import pytest

from sabotsep import _core, load_case, simulate
from sabotsep.case import CaseError
from sabotsep.cli import EXIT_BAD_INPUT, EXIT_OK, main
from sabotsep.deck import DeckError, case_to_deck_text, deck_to_case, parse_deck, read_deck
from sabotsep.examples import EXAMPLES

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

DECKS = EXAMPLES
# Exact definitions (NIST SP 811), independent of pint: ft, slug, lbf/ft².
FT = 0.3048
SLUG = 4.4482216152605 / FT  # lbf s²/ft in kg
PSF = 4.4482216152605 / FT**2
TORR = 101325.0 / 760.0


def _deck_text(name: str) -> str:
    return (DECKS / f"{name}.deck").read_text(encoding="utf-8")


@pytest.mark.parametrize("name", ["original", "modified"])
def test_fixture_imports_runs_and_round_trips(tmp_path, name):
    case_path, deck_path = tmp_path / "case.toml", tmp_path / "out.deck"
    assert main(["deck", "import", str(DECKS / f"{name}.deck"), "-o", str(case_path)]) == EXIT_OK
    case = load_case(case_path)
    assert case.legacy["layout"] == name
    assert case.models.preset == name
    result = simulate(case)
    assert result.error is None
    assert len(result.to_pandas()) > 10
    assert main(["deck", "export", str(case_path), "-o", str(deck_path)]) == EXIT_OK
    assert deck_path.read_text(encoding="utf-8") == _deck_text(name)
    # the resolved case `sabotsep run` writes keeps [legacy] and exports the same deck
    assert case_to_deck_text(case.resolved()) == _deck_text(name)


def test_imported_values_match_table_2_in_si():
    # Reference: Table 2 (HVP_009) converted with exact unit definitions.
    core = deck_to_case(read_deck(DECKS / "modified.deck"), "m").core_dict()
    petal = core["petal"]
    assert petal["mass"] == pytest.approx(0.003125 * SLUG, rel=1e-4)
    assert petal["ixx"] == pytest.approx(3.877387e-5 * SLUG * FT**2, rel=1e-9)
    assert petal["iyz"] == pytest.approx(8.879214e-7 * SLUG * FT**2, rel=1e-9)
    assert petal["cg_radius"] == pytest.approx(0.0353 * FT, rel=1e-12)
    assert petal["scoop_radii"] == pytest.approx([0.009875 * FT, 0.028267 * FT, 0.057083 * FT])
    assert petal["scoop_angles"] == pytest.approx([1.5707963267948966, 2.792526803190927])
    assert petal["count"] == 4
    # ZBAR = 0.190992 ft forward of the aft end of a 0.3125 ft underside
    # (Table 2 rounds ZBAR to six places; the deck prints 0.19099167)
    assert petal["cg_axial"] == pytest.approx((0.190992 - 0.3125) * FT, abs=0.5e-6 * FT)
    assert core["freestream"]["pressure"] == pytest.approx(
        380 * TORR, rel=2e-4
    )  # printed 1058.0 lbf/ft²
    original = deck_to_case(read_deck(DECKS / "original.deck"), "o").core_dict()
    assert original["freestream"]["pressure"] == pytest.approx(370 * TORR, rel=2e-4)
    assert original["petal"]["scoop_angles"] == pytest.approx([2.6179938779914944])  # 150°


def test_modified_deck_agrees_with_the_hand_made_hvp_009_case():
    # Two paths to the same sabot: the deck reader and the case written from Table 2.
    ours = deck_to_case(read_deck(DECKS / "modified.deck"), "hvp_009").core_dict()
    theirs = load_case("hvp_009").core_dict()
    for key in ("mass", "ixx", "iyy", "izz", "iyz", "cg_radius", "zsep"):
        assert ours["petal"][key] == pytest.approx(theirs["petal"][key], rel=1e-6), key
    # hvp_009 takes ZBAR = 0.190992 ft from Table 2; the deck prints 0.19099167
    assert ours["petal"]["cg_axial"] == pytest.approx(theirs["petal"]["cg_axial"], abs=0.5e-6 * FT)
    for key in ("scoop_angles", "scoop_radii", "underside_length", "outer_length"):
        assert ours["petal"][key] == pytest.approx(theirs["petal"][key], rel=1e-12), key
    for key in ("velocity", "rod_radius"):
        assert ours["projectile"][key] == pytest.approx(theirs["projectile"][key], rel=1e-12)
    assert ours["freestream"]["density"] == pytest.approx(theirs["freestream"]["density"])
    # the deck prints 1058.0 lbf/ft² for the shot's 380 torr
    assert ours["freestream"]["pressure"] == pytest.approx(1058.0 * PSF, rel=1e-12)


def test_case_without_legacy_exports_table_1_values():
    deck = parse_deck(case_to_deck_text(load_case("hvp_009")))
    table1 = read_deck(DECKS / "modified.deck")
    assert deck.layout == "modified"
    for name, value in table1.values.items():
        # 380 torr against the printed 1058.0; Table 2's ZBAR 0.190992 against 0.19099167
        rel = {"p_inf": 2e-4, "zbar": 2e-6, "zbase": 2e-6}.get(name, 1e-6)
        assert deck.values[name] == pytest.approx(value, rel=rel, abs=1e-12), name


def test_an_edited_case_changes_only_the_edited_token():
    case = deck_to_case(read_deck(DECKS / "modified.deck"), "m")
    edited = case.with_overrides({"freestream.pressure": "430 torr"})
    out = parse_deck(case_to_deck_text(edited))
    before = read_deck(DECKS / "modified.deck")
    assert out.values["p_inf"] == pytest.approx(430 * TORR / PSF, rel=1e-12)
    diffs = [
        (i, j)
        for i, (a, b) in enumerate(zip(out.lines, before.lines, strict=True))
        for j, (x, y) in enumerate(zip(a, b, strict=True))
        if x != y
    ]
    assert diffs == [(12, 2)]  # line 13, value 3


def test_layouts_convert_and_refuse_what_they_cannot_hold():
    original = deck_to_case(read_deck(DECKS / "original.deck"), "o")
    as_modified = parse_deck(case_to_deck_text(original, "modified"))
    assert as_modified.layout == "modified" and as_modified.scoop_angles == [150.0]
    with pytest.raises(DeckError, match="one scoop segment"):
        case_to_deck_text(load_case("hvp_009"), "original")


def test_side_faces_from_a_case(tmp_path):
    out = tmp_path / "c.toml"
    args = ["deck", "import", str(DECKS / "modified.deck"), "-o", str(out)]
    assert main([*args, "--side-faces", "hvp_009"]) == EXIT_OK
    case = load_case(out)
    assert len(case.petal.side_faces) == 5 and case.models.side_faces is None
    plain = deck_to_case(read_deck(DECKS / "modified.deck"), "m")
    assert plain.models.side_faces == "cylinder" and "side_faces" in plain.meta.source


@pytest.mark.parametrize(
    ("line", "replacement", "words"),
    [
        (5, "45.0\tabc\t0.3125", ["line 5", "thetb", "abc"]),
        (19, "90.0\t160.0\t170.0", ["line 19", "expected 2 values, got 3"]),
        (20, "9.875E-03\t5.7083E-02", ["line 20", "expected 3 values, got 2"]),
        (14, "-1.18305E-03\t1120.0\t1.0", ["line 14", "rho_inf", "positive"]),
        (18, "7", ["line 18", "n_segments"]),
    ],
)
def test_malformed_deck_names_line_and_field_and_writes_nothing(
    tmp_path, capsys, line, replacement, words
):
    lines = _deck_text("modified").splitlines()
    lines[line - 1] = replacement
    bad = tmp_path / "bad.deck"
    bad.write_text("\n".join(lines) + "\n", encoding="utf-8")
    out = tmp_path / "out" / "case.toml"
    out.parent.mkdir()
    assert main(["deck", "import", str(bad), "-o", str(out)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    for word in words:
        assert word in err
    assert list(out.parent.iterdir()) == []


def test_missing_line_and_failed_export_leave_nothing(tmp_path, capsys):
    short = tmp_path / "short.deck"
    short.write_text("\n".join(_deck_text("original").splitlines()[:9]) + "\n")
    assert main(["deck", "import", str(short), "-o", str(tmp_path / "c.toml")]) == EXIT_BAD_INPUT
    assert "line 10" in capsys.readouterr().err
    target = tmp_path / "x.deck"
    args = ["deck", "export", "hvp_009", "-o", str(target), "--layout", "original"]
    assert main(args) == EXIT_BAD_INPUT
    assert "one scoop segment" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["short.deck"]


def test_legacy_table_of_the_wrong_shape_is_a_case_error():
    case = deck_to_case(read_deck(DECKS / "modified.deck"), "m")
    broken = case.model_copy(update={"legacy": {"layout": "modified", "lines": [1, 2]}})
    with pytest.raises(CaseError, match="legacy"):
        case_to_deck_text(broken)


def test_byte_mutations_give_decks_or_deck_errors():
    rng = random.Random(1995)
    base = [(DECKS / f"{n}.deck").read_bytes() for n in ("original", "modified")]
    outcomes = {"ok": 0, "error": 0}
    for _ in range(1500):
        data = bytearray(rng.choice(base))
        for _ in range(rng.randint(1, 4)):
            i = rng.randrange(len(data))
            data[i] = rng.choice(b"0123456789.-eE\t\n x\xff")
        try:
            _core.deck_parse(bytes(data), None)
            outcomes["ok"] += 1
        except DeckError:
            outcomes["error"] += 1
    assert outcomes["ok"] > 0 and outcomes["error"] > 0


def test_modified_deck_with_table_2_faces_flies_like_hvp_009():
    # Same sabot by two routes; they differ only by 1058.0 lbf/ft² against 380 torr
    # (0.01 %) and ZBAR's last digits, so the final states agree closely.
    donor = load_case("hvp_009")
    ours = simulate(deck_to_case(read_deck(DECKS / "modified.deck"), "deck", donor))
    theirs = simulate(donor)
    a, b = ours.body("petal1").iloc[-1], theirs.body("petal1").iloc[-1]
    assert a["r_m"] == pytest.approx(b["r_m"], rel=2e-3)
    assert a["alpha_deg"] == pytest.approx(b["alpha_deg"], rel=2e-3)
