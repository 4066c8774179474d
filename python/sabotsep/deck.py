"""Legacy AVCO input decks ↔ cases (paper §6, Table 1; docs/deck.md).

The core reads and writes the deck (``sabotsep._core.deck_parse`` /
``deck_compose``): every token by line and position, the named fields checked.
This module maps the named fields to a case with units (decks are ft, slug, s,
lbf/ft², deg) and back. The deck's raw tokens ride along in the case's
``[legacy]`` table, so an export restores every value the case has no field
for (and keeps the original text of every value the case did not change).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sabotsep import _core
from sabotsep.case import Case, CaseError, load_case
from sabotsep.files import InputFileError, read_text, write_text
from sabotsep.units import to_si

DeckError = _core.DeckError

LEGACY_FORMAT = "AVCO sabot code input deck (Guillot & Reinecke 1995, Table 1)"
LAYOUTS = ("original", "modified")

# Deck units per case quantity (READING-THE-PAPER §1: ft, slug, s, lbf/ft², deg).
FT, SLUG, SEC, DEG = "ft", "slug", "s", "deg"
INERTIA, PRESSURE, DENSITY, SPEED = "slug*ft**2", "lbf/ft**2", "slug/ft**3", "ft/s"


@dataclass(frozen=True)
class Deck:
    """A parsed deck: layout, raw token lines, named values (deck units), scoop."""

    layout: str
    lines: list[list[str]]
    values: dict[str, float]
    scoop_angles: list[float]
    scoop_radii: list[float]
    carried_lines: list[list[str]]
    fields: list[list[dict[str, Any]]]


def parse_deck(data: bytes | str, layout: str | None = None) -> Deck:
    """Read a deck; `layout` None detects it (the count of values on line 5)."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    parsed = json.loads(_core.deck_parse(raw, layout))
    return Deck(
        layout=parsed["layout"],
        lines=parsed["lines"],
        values=parsed["values"],
        scoop_angles=parsed["scoop_angles"],
        scoop_radii=parsed["scoop_radii"],
        carried_lines=parsed["carried_lines"],
        fields=parsed["fields"],
    )


def read_deck(path: str | Path, layout: str | None = None) -> Deck:
    try:
        data = read_text(path)
    except InputFileError as err:
        raise DeckError(f"deck {err}") from None
    try:
        return parse_deck(data, layout)
    except DeckError as err:
        raise DeckError(f"{Path(path).name}: {err}") from None


def _q(value: float, unit: str) -> str:
    return f"{value!r} {unit}"


def deck_to_case(deck: Deck, name: str, side_faces_from: Case | None = None) -> Case:
    """The case a deck describes; defaults taken where the deck is silent are
    listed in meta.source (docs/deck.md §3)."""
    v = deck.values
    notes = []
    petal: dict[str, Any] = {
        "half_angle": _q(v["phiz"], DEG),
        "scoop_angles": [_q(a, DEG) for a in deck.scoop_angles],
        "scoop_radii": [_q(r, FT) for r in deck.scoop_radii],
        "base_angle": _q(v["thetb"], DEG),
        "underside_length": _q(v["underside_length"], FT),
        "outer_length": _q(v["outer_length"], FT),
        "mass": _q(v["em"], SLUG),
        "cg_radius": _q(v["ebar"], FT),
        # ZBAR is the cg forward of the aft end; cg_axial is measured from O at
        # the forward end of the underside (model.md §5): cg_axial = ZBAR − L.
        "cg_axial": _q(v["zbar"] - v["underside_length"], FT),
        "ixx": _q(v["ixx"], INERTIA),
        "iyy": _q(v["iyy"], INERTIA),
        "izz": _q(v["izz"], INERTIA),
        "iyz": _q(v["iyz"], INERTIA),
        "pivot_offset": _q(v["xoff"], FT),
        "zsep": _q(v["zsep"], FT),
        "spin": _q(v["spin"], "rad/s"),
    }
    models: dict[str, Any] = {"preset": deck.layout}
    if side_faces_from is not None:
        petal["side_faces"] = side_faces_from.to_dict()["petal"].get("side_faces", [])
        notes.append(f"side faces taken from case {side_faces_from.meta.name}")
    elif deck.layout == "modified":
        # The paper prints the deck only up to the side-face areas (§6).
        models["side_faces"] = "cylinder"
        notes.append("the deck shows no side faces: models.side_faces = 'cylinder' (default)")
    solver: dict[str, Any] = {
        "rtol": v["ermax"],
        "first_step": _q(v["first_step"], SEC),
        "output_interval": _q(v["output_interval"], SEC),
        "end_time": _q(v["end_time"] - v["start_time"], SEC),
    }
    if v["start_time"] != 0.0:
        notes.append("the deck starts at t != 0: end_time is the run's duration")
    source = "legacy AVCO input deck (Guillot & Reinecke 1995, §6, Table 1)"
    if notes:
        source += "; defaults taken: " + "; ".join(notes)
    data = {
        "meta": {
            "name": name,
            "description": f"imported from a legacy AVCO deck ({deck.layout} layout)",
            "source": source,
        },
        "projectile": {"velocity": _q(v["velocity"], SPEED), "rod_radius": _q(v["r1"], FT)},
        "freestream": {
            "pressure": _q(v["p_inf"], PRESSURE),
            "density": _q(v["rho_inf"], DENSITY),
            "gamma": v["gamma"],
            "speed_of_sound": _q(v["a_inf"], SPEED),
        },
        "petal": petal,
        "solver": solver,
        "models": models,
        "legacy": {"format": LEGACY_FORMAT, "layout": deck.layout, "lines": deck.lines},
    }
    return Case.from_dict(data, name)


def _in(quantity: Any, unit: str) -> float:
    return float(quantity.to(unit).magnitude)


def _legacy(case: Case) -> tuple[str | None, list[list[str]] | None]:
    legacy = case.legacy
    if legacy is None:
        return None, None
    layout, lines = legacy.get("layout"), legacy.get("lines")
    ok_lines = isinstance(lines, list) and all(
        isinstance(line, list) and all(isinstance(t, str) for t in line) for line in lines
    )
    if layout not in LAYOUTS or not ok_lines:
        raise CaseError(
            [("legacy", "expected {layout = 'original'|'modified', lines = [[text, ...], ...]}")],
            case.meta.name,
        )
    return layout, lines


def case_to_deck_text(case: Case, layout: str | None = None) -> str:
    """The deck of a case: named fields from the case, the rest from its
    [legacy] tokens, or from Table 1's modified deck when it has none."""
    base_layout, base_lines = _legacy(case)
    if layout is None:
        single = len(case.petal.scoop_angles) == 1
        layout = base_layout or (
            "original" if case.models.preset == "original" and single else "modified"
        )
    p, fs, sol = case.petal, case.freestream, case.solver
    velocity_fps = _in(case.projectile.velocity, SPEED)
    base = parse_deck(_text_of(base_lines), base_layout) if base_lines is not None else None
    start = base.values["start_time"] if base is not None else 0.0
    if sol.end_time is not None:
        duration = _in(sol.end_time, SEC)
    else:  # x = V t (model.md §1.2)
        duration = _in(sol.end_distance, FT) / velocity_fps

    def deck_value(key: str, unit: str) -> float:
        """A mass property as given, or as the core computed it (SI)."""
        given = getattr(p, key)
        if given is not None:
            return _in(given, unit)
        computed = case.petal_geometry()["mass_properties"][key]
        return float(computed) / float(_one(unit).to_base_units().magnitude)

    underside = _in(p.underside_length, FT)
    zbar = underside + deck_value("cg_axial", FT)
    values = {
        "em": deck_value("mass", SLUG),
        "ixx": deck_value("ixx", INERTIA),
        "iyy": deck_value("iyy", INERTIA),
        "izz": deck_value("izz", INERTIA),
        "iyz": deck_value("iyz", INERTIA),
        "ermax": sol.rtol,
        "first_step": _in(sol.first_step, SEC),
        "ebar": deck_value("cg_radius", FT),
        "spin": _in(p.spin, "rad/s"),
        "end_time": start + duration,
        "output_interval": _in(sol.output_interval, SEC),
        "phiz": math.degrees(p.half_angle_si()),
        "thetb": _in(p.base_angle, DEG),
        "underside_length": underside,
        "outer_length": _in(p.outer_length, FT),
        "r1": _in(case.projectile.rod_radius, FT),
        "outer_radius": _in(p.scoop_radii[-1], FT),
        "velocity": velocity_fps,
        "zbar": zbar,
        "xoff": _in(p.pivot_offset, FT),
        "zsep": _in(p.zsep, FT),
        "gamma": fs.gamma,
        "p_inf": _in(fs.pressure, PRESSURE),
        "rho_inf": _in(fs.density, DENSITY)
        if fs.density is not None
        else fs.density_si() / to_si(_one(DENSITY), "density"),
        "a_inf": fs.speed_of_sound_si() / to_si(_one(SPEED), "velocity"),
    }
    # ZBASE = −ZBAR in both Table 1 decks (inferred); keep a base deck's own
    # ZBASE when it does not follow that rule.
    if base is None or base.values["zbase"] == -base.values["zbar"]:
        values["zbase"] = -zbar
    request = {
        "layout": layout,
        "values": values,
        "scoop_angles": [_in(a, DEG) for a in p.scoop_angles],
        "scoop_radii": [_in(r, FT) for r in p.scoop_radii],
        "base_lines": base_lines,
        "base_layout": base_layout,
    }
    return _core.deck_compose(json.dumps(request))


def _one(unit: str) -> Any:
    from sabotsep.units import Quantity

    return Quantity(1.0, unit)


def _text_of(lines: list[list[str]]) -> str:
    return "".join("\t".join(line) + "\n" for line in lines)


def import_deck(
    deck_path: str | Path,
    case_path: str | Path,
    layout: str | None = None,
    side_faces_from: str | None = None,
    name: str | None = None,
) -> Case:
    """`sabotsep deck import`: read a deck, write its case TOML."""
    deck = read_deck(deck_path, layout)
    donor = load_case(side_faces_from) if side_faces_from else None
    case = deck_to_case(deck, name or Path(deck_path).stem, donor)
    write_text(case_path, case.to_toml())
    return case


def export_deck(case: Case | str | Path, deck_path: str | Path, layout: str | None = None) -> str:
    """`sabotsep deck export`: write a case as a deck; returns the text."""
    loaded = case if isinstance(case, Case) else load_case(case)
    text = case_to_deck_text(loaded, layout)
    write_text(deck_path, text)
    return text


def values_in_deck_units(case: Case) -> Mapping[str, float]:
    """The named deck values a case implies (for comparisons and tests)."""
    return parse_deck(case_to_deck_text(case)).values
