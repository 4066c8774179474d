"""Writing a new sabot: computed mass properties and side faces, the
freestream from pressure and temperature, `sabotsep draw`, field
descriptions, the JSON Schema and a validated `model_copy`.

The references are independent: closed forms of an annular-sector petal
written out here, and the perfect-gas relations written out here.
"""

from __future__ import annotations

import json
import math
import warnings

import pytest

from sabotsep import simulate
from sabotsep.case import (
    Case,
    CaseError,
    CaseWarning,
    Freestream,
    Meta,
    Petal,
    load_case,
)
from sabotsep.cli import main, run_summary
from sabotsep.draw import label_texts, petal_figure
from sabotsep.study.paths import CasePatcher

FT = 0.3048  # exact

# An annular-sector petal: R1 = ri, R3 = ro, underside and outer lengths
# equal, base at 90°, so that the simple profile is the rectangle
# r ∈ [ri, ro] × z ∈ [−L, 0] and the petal is a cylinder-shell sector.
RI, RO, L, RHO = 0.01, 0.05, 0.1, 2700.0
SECTOR = f"""
[meta]
name = "sector"

[projectile]
velocity = "2600 m/s"
rod_radius = "{RI} m"

[freestream]
pressure = "50000 Pa"
temperature = "290 K"

[petal]
count = 3
scoop_angles = ["90 deg"]
scoop_radii = ["{RI} m", "{RO} m"]
base_angle = "90 deg"
underside_length = "{L} m"
outer_length = "{L} m"
pivot_offset = "0.01 m"
zsep = "0.04 m"
density = "{RHO} kg/m**3"
mass_properties = "computed"
"""


def sector() -> Case:
    return Case.from_toml(SECTOR, "sector")


def sector_closed_form() -> dict[str, float]:
    """Mass, cg and inertia about the cg of a cylinder-shell sector of full
    angle φ = 2φo: m = ρ φo (R² − r²) L, cg radius 2(R³ − r³) sin(φ/2) /
    (3 (R² − r²)(φ/2)), and the sector's ∫x² dm, ∫y² dm = ρ L (R⁴ − r⁴)/4
    (φo ∓ sin φo cos φo) with the slab's m L²/12 about the mid-length."""
    phi_o = math.pi / 3
    s, c = math.sin(phi_o), math.cos(phi_o)
    mass = RHO * phi_o * (RO**2 - RI**2) * L
    yc = 2 * (RO**3 - RI**3) * s / (3 * (RO**2 - RI**2) * phi_o)
    quartic = RHO * L * (RO**4 - RI**4) / 4
    x2, y2 = quartic * (phi_o - s * c), quartic * (phi_o + s * c)
    slab = mass * L**2 / 12
    return {
        "mass": mass,
        "cg_radius": yc,
        "cg_axial": -L / 2,
        "ixx": y2 - mass * yc**2 + slab,
        "iyy": x2 + slab,
        "izz": x2 + y2 - mass * yc**2,
        "iyz": 0.0,
    }


# ------------------------------------------------------ computed mass properties


def test_computed_mass_properties_match_the_cylinder_shell_sector():
    computed = sector().petal_geometry()["mass_properties"]
    assert computed["source"] == "computed"
    for key, value in sector_closed_form().items():
        assert computed[key] == pytest.approx(value, rel=1e-12, abs=1e-15), key


def test_the_run_uses_the_computed_mass():
    """Loads do not depend on the density, so the accelerations and the
    displacement early in the run scale as 1/ρ (model.md §4.2)."""
    light = simulate(sector().with_overrides({"solver.end_time": "0.2 ms"}))
    heavy = simulate(
        sector().with_overrides(
            {"solver.end_time": "0.2 ms", "petal.density": f"{2 * RHO} kg/m**3"}
        )
    )
    dr = [float(r.summary["final"]["petal1"]["r_m"]) for r in (light, heavy)]
    r0 = sector_closed_form()["cg_radius"]
    assert (dr[0] - r0) == pytest.approx(2 * (dr[1] - r0), rel=0.02)


def test_show_and_the_run_printout_state_the_computed_values(capsys):
    case = sector()
    shown = case.show_toml()
    mass = sector_closed_form()["mass"]
    assert "# mass properties computed from the profile at density 2700" in shown
    assert f"#   mass = {mass:.6g} kg" in shown
    assert "# side faces computed from the profile" in shown
    Case.from_toml(shown)  # the comments keep it a valid case
    printout = run_summary(simulate(case.with_overrides({"solver.end_time": "0.05 ms"})), case)
    assert f"  mass = {mass:.6g} kg" in printout


def test_given_values_with_computed_are_refused_naming_the_field():
    with pytest.raises(CaseError, match="petal.iyy: mass_properties = 'computed' computes iyy"):
        Case.from_toml(
            SECTOR.replace(
                'mass_properties = "computed"',
                "iyy = '1 kg*m**2'\n" + 'mass_properties = "computed"',
            )
        )
    given = SECTOR.replace('mass_properties = "computed"', 'mass_properties = "given"')
    with pytest.raises(
        CaseError, match="petal.mass: mass_properties = 'given' needs mass, cg_radius"
    ):
        Case.from_toml(given)


# -------------------------------------------------------- computed side faces


def test_side_faces_of_the_sector_are_five_equal_slabs():
    geometry = sector().petal_geometry()
    assert geometry["side_faces_source"] == "computed"
    faces = geometry["side_faces"]
    assert len(faces) == 5
    for i, face in enumerate(faces):
        assert face["area"] == pytest.approx((RO - RI) * L / 5, rel=1e-12)
        assert face["radial"] == pytest.approx((RI + RO) / 2, rel=1e-12)
        assert face["axial"] == pytest.approx(-L / 5 * (i + 0.5), rel=1e-12)


def test_given_side_faces_stay_as_given():
    case = load_case("hvp_009")
    geometry = case.petal_geometry()
    assert geometry["side_faces_source"] == "given"
    assert geometry["side_faces"][0]["area"] == pytest.approx(0.0029034 * FT**2, rel=1e-12)


# ------------------------------------------------------------- freestream


def test_a_pressure_change_with_temperature_given_re_derives_density_and_sound_speed():
    base = sector()
    gamma, r_gas, temperature = 1.4, 287.05, 290.0
    for pressure in (30_000.0, 80_000.0):
        changed = base.with_overrides({"freestream.pressure": f"{pressure} Pa"})
        fs = changed.core_dict()["freestream"]
        assert fs["density"] == pytest.approx(pressure / (r_gas * temperature), rel=1e-12)
        assert fs["speed_of_sound"] == pytest.approx(math.sqrt(gamma * r_gas * temperature), 1e-12)
        # A study patches the same field into the SI problem: the same state.
        patched = CasePatcher(base).problem({"freestream.pressure": pressure})["freestream"]
        assert patched == pytest.approx(fs, rel=1e-12)


def test_a_pressure_change_with_temperature_given_says_nothing():
    with warnings.catch_warnings():
        warnings.simplefilter("error", CaseWarning)
        sector().with_overrides({"freestream.pressure": "30000 Pa"})
        CasePatcher(sector()).validate([{"freestream.pressure": p} for p in (3e4, 4e4, 5e4)])


def test_a_pressure_change_holding_density_warns_once():
    case = load_case("hvp_015").with_overrides(
        {"freestream.density": "1.15e-3 slug/ft**3"}
    )  # hvp_015 gives T; this one holds ρ
    with pytest.warns(CaseWarning, match="freestream.density is held") as caught:
        case.with_overrides({"freestream.pressure": "430 torr"})
    assert len([w for w in caught if "is held" in str(w.message)]) == 1
    patcher = CasePatcher(case)
    rows = [{"freestream.pressure": p} for p in (360.0, 380.0, 400.0, 420.0)]
    with pytest.warns(CaseWarning, match="freestream.density is held") as caught:
        patcher.validate(rows)
    assert len([w for w in caught if "is held" in str(w.message)]) == 1


def test_the_perfect_gas_state_comes_from_the_core():
    from sabotsep import _core

    assert _core.freestream_density(101_325.0, 287.05, 288.15) == pytest.approx(
        101_325.0 / (287.05 * 288.15), rel=1e-15
    )
    with pytest.raises(ValueError, match="freestream.temperature must be finite and positive"):
        _core.freestream_density(101_325.0, 287.05, -1.0)


# ---------------------------------------------------------------- draw


def expected_labels(case: Case) -> set[str]:
    petal = case.petal
    faces = len(case.petal_geometry()["side_faces"])
    return {
        "rod_radius",
        "count",
        "half_angle",
        "base_angle",
        "underside_length",
        "outer_length",
        "cg_radius",
        "cg_axial",
        "pivot_offset",
        "zsep",
        *(f"scoop_angles[{i}]" for i in range(len(petal.scoop_angles))),
        *(f"scoop_radii[{i}]" for i in range(len(petal.scoop_radii))),
        *(f"side_faces[{i}]" for i in range(faces)),
    }


@pytest.mark.parametrize("name", ["hvp_009", "hvp_016"])
def test_the_drawing_labels_exactly_the_geometry_fields(name):
    case = load_case(name)
    labels = label_texts(petal_figure(case))
    assert len(labels) == len(set(labels))
    assert set(labels) == expected_labels(case)


def test_draw_writes_a_png(tmp_path, capsys):
    out = tmp_path / "petal.png"
    assert main(["draw", "hvp_016", "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["draw", "hvp_016", "-o", str(out)]) == 2  # exists: needs --force
    assert "--force" in capsys.readouterr().err
    assert main(["draw", "hvp_016", "-o", str(out), "--force"]) == 0


# ------------------------------------------- descriptions, schema, model_copy


SECTIONS = (
    Meta,
    Freestream,
    Petal,
    *(
        type(getattr(load_case("hvp_009"), s))
        for s in ("projectile", "initial", "solver", "models", "simulation")
    ),
    Case,
)


@pytest.mark.parametrize("model", SECTIONS, ids=lambda m: m.__name__)
def test_every_field_is_described(model):
    for name, field in model.model_fields.items():
        assert field.description and len(field.description) > 15, f"{model.__name__}.{name}"
        assert name in (model.__doc__ or ""), "help() lists the field"


def test_xoff_and_zsep_say_what_they_are():
    for name in ("pivot_offset", "zsep"):
        text = Petal.model_fields[name].description or ""
        assert ("XOFF" if name == "pivot_offset" else "ZSEP") in text
        assert "no model reads it" in text.lower() and "station" in text


def test_the_json_schema_is_printed(capsys):
    schema = Case.model_json_schema()
    petal = schema["$defs"]["Petal"]["properties"]
    assert petal["underside_length"]["type"] == "string"
    assert "XOFF" in petal["pivot_offset"]["description"]
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(json.dumps(schema))


def test_model_copy_is_validated():
    case = load_case("hvp_015")
    petal = case.petal.model_copy(update={"base_angle": "130 deg"})
    assert petal.base_angle.to("deg").magnitude == pytest.approx(130.0)
    changed = case.model_copy(
        update={"freestream": case.freestream.model_copy(update={"pressure": "430 torr"})}
    )
    assert simulate(changed.with_overrides({"solver.end_time": "0.05 ms"})).summary
    solver = case.solver.model_copy(update={"end_distance": "1 m"})  # replaces end_time
    assert solver.end_time is None


def test_model_copy_refuses_a_bad_value_naming_the_field():
    case = load_case("hvp_015")
    with pytest.raises(CaseError, match="base_angle: expected a base angle between 0 and 180"):
        case.petal.model_copy(update={"base_angle": "200 deg"})
    with pytest.raises(CaseError, match="colour: unknown field"):
        case.petal.model_copy(update={"colour": "red"})
    with pytest.raises(CaseError, match=r"petal.scoop_radii\[0\]: the inner scoop radius"):
        case.model_copy(
            update={"projectile": case.projectile.model_copy(update={"rod_radius": "1 ft"})}
        )


def test_a_computed_case_exports_the_computed_mass_properties_to_a_deck():
    from sabotsep.deck import values_in_deck_units

    slug, slug_ft2 = 14.593902937206364, 1.3558179483314003  # kg, kg m² (exact definitions)
    values = values_in_deck_units(sector())
    closed = sector_closed_form()
    assert values["em"] == pytest.approx(closed["mass"] / slug, rel=1e-12)
    assert values["ixx"] == pytest.approx(closed["ixx"] / slug_ft2, rel=1e-12)
    assert values["ebar"] == pytest.approx(closed["cg_radius"] / FT, rel=1e-12)
