"""Case files: built-ins, units, validation errors, overrides, presets, round trips, core JSON."""

from __future__ import annotations

import math
import tomllib
import warnings

import pytest

from sabotsep import Case, CaseError, _core, list_cases, load_case
from sabotsep.case import CaseWarning, presets
from sabotsep.units import UnitError, parse_quantity, to_si

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

BUILTINS = ("hvp_009", "hvp_015", "hvp_015_430", "hvp_016")

# Independent conversion factors (NIST SP 811): 1 ft = 0.3048 m exactly,
# 1 torr = 101325/760 Pa exactly, 1 slug = 14.5939 kg, 1 lbf/ft² = 47.880 26 Pa.
FT = 0.3048
TORR = 101325.0 / 760.0
SLUG = 14.593903
LBF_PER_FT2 = 47.880259


def quiet_load(name: str) -> Case:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CaseWarning)
        return load_case(name)


def error_paths(excinfo: pytest.ExceptionInfo[CaseError]) -> dict[str, str]:
    return dict(excinfo.value.errors)


# ---------------------------------------------------------------- built-in cases


def test_list_cases_names_every_builtin_with_a_description():
    cases = dict(list_cases())
    assert set(cases) == set(BUILTINS)
    assert all(description for description in cases.values())


@pytest.mark.parametrize("name", BUILTINS)
def test_every_builtin_loads_and_converts(name):
    case = quiet_load(name)
    assert case.meta.name == name
    core = case.core_dict()
    assert core["petal"]["count"] == 4  # φo = 45° in Tables 2–4
    assert core["solver"]["end_time"] == pytest.approx(2.25e-3)


def test_builtin_loads_by_path_too():
    from importlib import resources

    path = resources.files("sabotsep") / "cases" / "hvp_009.toml"
    assert load_case(str(path)) == load_case("hvp_009")


def test_unknown_case_name_is_a_case_error():
    with pytest.raises(CaseError, match="unknown case 'hvp_999'"):
        load_case("hvp_999")


def test_missing_file_is_a_case_error(tmp_path):
    with pytest.raises(CaseError, match="cannot read"):
        load_case(tmp_path / "nope.toml")


def test_invalid_toml_is_a_case_error(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[meta\nname = 1")
    with pytest.raises(CaseError, match="not valid TOML"):
        load_case(path)


# ------------------------------------------------------------------------ units


def test_torr_against_pascal_and_lbf_per_ft2():
    q = parse_quantity("380 torr", "pressure")
    assert to_si(q, "pressure") == pytest.approx(50662.5, rel=1e-12)
    assert q.to("lbf/ft**2").magnitude == pytest.approx(1058.1, abs=0.01)
    assert to_si(q, "pressure") / LBF_PER_FT2 == pytest.approx(1058.1, abs=0.01)


def test_slug_and_slug_ft2():
    assert to_si(parse_quantity("1 slug", "mass"), "mass") == pytest.approx(14.5939, rel=1e-5)
    inertia = to_si(
        parse_quantity("3.877387e-5 slug*ft**2", "moment of inertia"), "moment of inertia"
    )
    assert inertia == pytest.approx(3.877387e-5 * SLUG * FT**2, rel=1e-6)


def test_length_velocity_angle_temperature():
    assert to_si(parse_quantity("0.0353 ft", "length"), "length") == pytest.approx(0.0353 * FT)
    assert to_si(parse_quantity("2600 m/s", "velocity"), "velocity") == 2600.0
    assert to_si(parse_quantity("45 deg", "angle"), "angle") == pytest.approx(math.pi / 4)
    assert to_si(parse_quantity("15 degC", "temperature"), "temperature") == pytest.approx(288.15)
    assert to_si(parse_quantity("521.67 degR", "temperature"), "temperature") == pytest.approx(
        521.67 * 5 / 9
    )


@pytest.mark.parametrize(
    ("text", "kind", "expected"),
    [
        ("0.0353 s", "length", "expected a length, got '0.0353 s'"),
        ("45", "angle", "bare number '45'"),
        (45.0, "angle", "bare number 45.0"),
        ("3 m/m", "angle", "needs an angle unit"),
        ("1 furlongz", "length", "unknown unit"),
        ("fast", "velocity", "not '<number> <unit>'"),
        ("1 m", "pressure", "expected a pressure"),
    ],
)
def test_unit_errors_say_what_was_expected(text, kind, expected):
    with pytest.raises(UnitError, match=expected):
        parse_quantity(text, kind)


# ------------------------------------------------------------ validation errors


def base_data() -> dict:
    return tomllib.loads(quiet_load("hvp_009").to_toml())


def rejected(mutate) -> dict[str, str]:
    data = base_data()
    mutate(data)
    with pytest.raises(CaseError) as excinfo:
        Case.from_dict(data)
    assert isinstance(excinfo.value, ValueError)
    return error_paths(excinfo)


def test_wrong_unit_names_field_and_value():
    errors = rejected(lambda d: d["petal"].update(cg_radius="0.0353 s"))
    assert errors == {"petal.cg_radius": "expected a length, got '0.0353 s'"}


def test_bare_number_is_rejected():
    errors = rejected(lambda d: d["freestream"].update(pressure=1058.0))
    assert "bare number 1058.0" in errors["freestream.pressure"]


def test_radii_out_of_order_point_at_the_offending_radius():
    errors = rejected(lambda d: d["petal"].update(scoop_radii=["0.03 ft", "0.028 ft", "0.05 ft"]))
    assert errors == {"petal.scoop_radii[1]": "radii must increase: 0.028 ft ≤ 0.03 ft"}


def test_radii_count_must_be_one_more_than_angles():
    errors = rejected(lambda d: d["petal"].update(scoop_radii=["0.01 ft", "0.05 ft"]))
    assert "expected 3 radii" in errors["petal.scoop_radii"]


def test_missing_field():
    errors = rejected(lambda d: d["petal"].pop("mass"))
    assert errors == {
        "petal.mass": "mass_properties = 'given' needs mass; or set mass_properties = "
        "'computed' and give the material density"
    }


def test_unknown_field():
    errors = rejected(lambda d: d["petal"].update(colour="red"))
    assert "unknown field" in errors["petal.colour"]
    assert "'red'" in errors["petal.colour"]


def test_unknown_section():
    errors = rejected(lambda d: d.update(wind={"speed": "1 m/s"}))
    assert "unknown field" in errors["wind"]


def test_scoop_angle_out_of_range():
    errors = rejected(lambda d: d["petal"].update(scoop_angles=["90 deg", "200 deg"]))
    assert "between 0 and 180 deg, got '200 deg'" in errors["petal.scoop_angles[1]"]


def test_base_angle_out_of_range():
    errors = rejected(lambda d: d["petal"].update(base_angle="-5 deg"))
    assert "petal.base_angle" in errors


def test_fewer_than_two_petals_by_count():
    def one_petal(d):
        d["petal"].pop("half_angle")
        d["petal"]["count"] = 1

    errors = rejected(one_petal)
    assert errors == {"petal.count": "expected at least 2 petals, got 1"}


def set_half_angle(value: str):
    def mutate(d):
        d["petal"].pop("count", None)
        d["petal"]["half_angle"] = value

    return mutate


def test_fewer_than_two_petals_by_half_angle():
    errors = rejected(set_half_angle("120 deg"))
    assert "half-angle in (0, 90] deg, got '120 deg'" in errors["petal.half_angle"]


def test_half_angle_must_divide_the_circle():
    errors = rejected(set_half_angle("50 deg"))
    assert "whole number" in errors["petal.half_angle"]


def test_count_and_half_angle_must_agree():
    errors = rejected(lambda d: d["petal"].update(count=3))
    assert "disagrees" in errors["petal.count"]


def test_four_scoop_segments_are_too_many():
    def four(d):
        d["petal"]["scoop_angles"] = ["10 deg", "90 deg", "120 deg", "160 deg"]
        d["petal"]["scoop_radii"] = ["0.01 ft", "0.02 ft", "0.03 ft", "0.04 ft", "0.05 ft"]

    errors = rejected(four)
    assert errors == {"petal.scoop_angles": "expected 1 to 3 scoop segments, got 4"}


def test_density_and_temperature_are_exclusive():
    errors = rejected(lambda d: d["freestream"].update(temperature="290 K"))
    assert "exactly one of density or temperature" in errors["freestream.density"]


def test_several_errors_are_reported_together():
    def two(d):
        d["petal"]["mass"] = "1 m"
        d["projectile"]["velocity"] = "-3 m/s"

    errors = rejected(two)
    assert set(errors) == {"petal.mass", "projectile.velocity"}
    assert "positive velocity" in errors["projectile.velocity"]


def test_inertia_must_be_positive_definite():
    errors = rejected(lambda d: d["petal"].update(iyz="1e-5 slug*ft**2"))
    assert "positive definite" in errors["petal.iyz"]


def test_per_petal_lists_need_asymmetric_discard_and_one_value_per_petal():
    errors = rejected(lambda d: d["initial"].update(release_delay=["0 s"] * 4))
    assert "asymmetric" in errors["initial.release_delay"]

    def short(d):
        d["simulation"]["discard"] = "asymmetric"
        d["initial"]["pitch_rates"] = ["0 rad/s", "1 rad/s"]

    errors = rejected(short)
    assert "one value per petal (4), got 2" in errors["initial.pitch_rates"]


def test_attitude_follows_the_discard_and_planar_needs_symmetric():
    # Symmetric discard keeps the petal in its plane (model.md §4.5).
    symmetric = quiet_load("hvp_009").resolved()
    assert symmetric.run_choices()["attitude"] == "planar"
    chosen = quiet_load("hvp_009").with_overrides({"models.attitude": "quaternion"})
    assert chosen.resolved().run_choices()["attitude"] == "quaternion"
    # unset, it stays unset when resolved: a resolved case may change its discard
    asymmetric = symmetric.with_overrides({"simulation.discard": "asymmetric"})
    assert "attitude" not in asymmetric.resolved().core_dict()["models"]
    assert asymmetric.resolved().run_choices()["attitude"] == "quaternion"
    # planar with asymmetric discard: refused by the core (tests/test_cli.py)


def test_a_spinning_case_defaults_to_the_quaternion_form():
    # The planar form cannot carry a spin (model.md §7.3.1); the rule's home is the core.
    from sabotsep._core import InvalidFieldError
    from sabotsep.simulation import simulate

    spinning = quiet_load("hvp_009").with_overrides({"petal.spin": "300 rad/s"})
    assert spinning.run_choices()["attitude"] == "quaternion"
    assert spinning.resolved().core_dict()["initial"]["spin"] == pytest.approx(300.0)
    planar = spinning.with_overrides({"models.attitude": "planar"})
    with pytest.raises(InvalidFieldError) as err:
        simulate(planar)
    assert err.value.field == "models.attitude" and "initial.spin" in err.value.expected


def test_the_contact_model_reaches_the_core():
    from sabotsep.simulation import simulate

    case = quiet_load("hvp_009")
    # Unset, the contact is the preset's hinge, in both discards.
    assert case.run_choices()["models"]["contact"] == "hinge"
    asym_rod = {
        "simulation.discard": "asymmetric",
        "projectile.rod_mass": "0.05 kg",
        "projectile.rod_inertia": "4.2e-5 kg*m^2",
        "projectile.rod_axial_inertia": "2.3e-7 kg*m^2",
    }
    assert case.with_overrides(asym_rod).run_choices()["models"]["contact"] == "hinge"
    sliding = case.with_overrides({"models.contact": "frictionless"})
    assert sliding.resolved().core_dict()["models"]["contact"] == "frictionless"
    assert sliding.run_choices()["models"]["contact"] == "frictionless"
    hinged = case.with_overrides({"models.contact": "hinge"})
    assert hinged.resolved().core_dict()["models"]["contact"] == "hinge"
    errors = rejected(lambda d: d["models"].update(contact="glue"))
    assert "frictionless" in errors["models.contact"] and "glue" in errors["models.contact"]
    asymmetric = hinged.with_overrides(
        {
            "simulation.discard": "asymmetric",
            "projectile.rod_mass": "0.05 kg",
            "projectile.rod_inertia": "4.2e-5 kg*m^2",
            "projectile.rod_axial_inertia": "2.3e-7 kg*m^2",
        }
    )
    # Asymmetric discard carries the hinge in its coupled solve.
    assert simulate(asymmetric, {"solver.end_time": "1e-4 s"}).error is None


def test_unknown_model_choice():
    errors = rejected(lambda d: d["models"].update(newtonian="bent"))
    assert errors == {"models.newtonian": "expected one of 'modified', 'straight', got 'bent'"}


@pytest.mark.parametrize("field", sorted(_core.model_choices()))
def test_every_core_choice_is_checked_by_the_case(field):
    # Each name list the core publishes is the one the case layer checks.
    section, key = field.split(".")
    errors = rejected(lambda d: d.setdefault(section, {}).update({key: "no-such-model"}))
    names = _core.model_choices()[field]
    assert errors == {field: f"expected one of {', '.join(map(repr, names))}, got 'no-such-model'"}


def test_unknown_tableau():
    errors = rejected(lambda d: d["solver"].update(method="rk4"))
    assert "rkf78" in errors["solver.method"]


def test_end_time_and_end_distance_are_exclusive():
    errors = rejected(lambda d: d["solver"].update(end_distance="5 m"))
    assert "solver.end_time" in errors


# -------------------------------------------------------------------- freestream


def test_speed_of_sound_warns_only_beyond_one_percent():
    case = quiet_load("hvp_009")
    with warnings.catch_warnings():
        warnings.simplefilter("error", CaseWarning)
        case.with_overrides({"freestream.speed_of_sound": "1125 ft/s"})  # 0.5 %: quiet
        with pytest.raises(CaseWarning, match="speed_of_sound"):
            case.with_overrides({"freestream.speed_of_sound": "1200 ft/s"})  # 7 %


def test_derived_speed_of_sound_matches_the_deck():
    # Reading notes §1: sqrt(γRT) = 1119 ft/s for the HVP_009 deck; the deck prints 1120.
    case = quiet_load("hvp_015")
    assert case.freestream.speed_of_sound is None
    assert case.core_dict()["freestream"]["speed_of_sound"] / FT == pytest.approx(1119.0, abs=0.5)


def test_temperature_reproduces_the_original_decks_density():
    # Table 1's original deck at 370 torr: p = 1030.15 lbf/ft², ρ = 1.1519171e-3 slug/ft³.
    core = quiet_load("hvp_015").core_dict()["freestream"]
    slug_per_ft3 = SLUG / FT**3
    assert core["density"] / slug_per_ft3 == pytest.approx(1.1519171e-3, rel=1e-6)
    assert core["pressure"] / LBF_PER_FT2 == pytest.approx(1030.15, rel=2e-4)


def test_density_scales_with_pressure_at_fixed_temperature():
    base = quiet_load("hvp_015").core_dict()["freestream"]
    shot = quiet_load("hvp_015_430").core_dict()["freestream"]
    assert shot["density"] / base["density"] == pytest.approx(430 / 370, rel=1e-12)
    assert shot["pressure"] == pytest.approx(430 * TORR)


def test_inertia_triangle_violation_of_table_3_is_a_warning():
    with pytest.warns(CaseWarning, match="petal.ixx"):
        load_case("hvp_015")


# --------------------------------------------------------------------- overrides


def test_overrides_by_dotted_path_and_index():
    case = quiet_load("hvp_015")
    new = case.with_overrides(
        {"freestream.pressure": "430 torr", "petal.scoop_angles[1]": "150 deg"}
    )
    core = new.core_dict()
    assert core["freestream"]["pressure"] == pytest.approx(430 * TORR)
    assert core["petal"]["scoop_angles"][1] == pytest.approx(math.radians(150))
    assert case.core_dict()["freestream"]["pressure"] == pytest.approx(370 * TORR)  # unchanged


def test_the_430_torr_override_equals_the_430_torr_builtin():
    overridden = quiet_load("hvp_015").with_overrides({"freestream.pressure": "430 torr"})
    builtin = quiet_load("hvp_015_430")
    a, b = overridden.core_dict(), builtin.core_dict()
    a.pop("name"), b.pop("name")
    assert a == b


def test_override_values_are_read_as_toml_when_they_are():
    case = quiet_load("hvp_009").with_overrides(
        {
            "solver.rtol": "1e-7",
            "solver.max_steps": "500",
            "models.preset": "original",
            "petal.scoop_angles": '["90 deg", "150 deg"]',
            "petal.side_faces[2].area": "0.002 ft**2",
        }
    )
    assert case.solver.rtol == 1e-7
    assert case.solver.max_steps == 500
    assert case.models.preset == "original"
    assert to_si(case.petal.side_faces[2].area, "area") == pytest.approx(0.002 * FT**2)


def test_override_of_one_exclusive_field_replaces_the_other():
    case = quiet_load("hvp_009").with_overrides({"solver.end_distance": "5 m"})
    assert case.core_dict()["solver"]["end_time"] == pytest.approx(5 / (8530.1 * FT))
    case = quiet_load("hvp_009").with_overrides({"freestream.temperature": "289.46723 K"})
    assert case.freestream.density is None


@pytest.mark.parametrize(
    ("path", "message"),
    [
        ("petal.colour", "unknown field 'petal.colour'"),
        ("nosuch.thing", "unknown field 'nosuch'"),
        ("petal.scoop_angles[7]", "index out of range"),
        ("petal.mass[0]", "not a list"),
        ("petal..mass", "not a field path"),
    ],
)
def test_bad_override_paths_name_the_path(path, message):
    with pytest.raises(CaseError, match=message) as excinfo:
        quiet_load("hvp_009").with_overrides({path: "1 kg"})
    assert excinfo.value.errors[0][0] == path


def test_override_values_are_revalidated():
    with pytest.raises(CaseError) as excinfo:
        quiet_load("hvp_009").with_overrides({"freestream.pressure": "430 m"})
    assert error_paths(excinfo) == {"freestream.pressure": "expected a pressure, got '430 m'"}


# ----------------------------------------------------------------------- presets


@pytest.mark.parametrize("preset", ["modified", "original"])
def test_preset_expands_into_every_choice(preset):
    # The core expands the preset at run time; the case stores only the preset.
    case = quiet_load("hvp_009").with_overrides({"models.preset": preset}).resolved()
    assert case.core_dict()["models"] == {"preset": preset}
    choices = case.run_choices()
    assert choices["models"] == presets()[preset]["models"]
    assert choices["method"] == presets()[preset]["solver"]["method"]
    assert choices["controller"] == presets()[preset]["solver"]["controller"]


def test_original_preset_is_the_papers_old_code():
    choices = quiet_load("hvp_009").with_overrides({"models.preset": "original"}).run_choices()
    models = choices["models"]
    assert models["scoop_geometry"] == "single_cone"
    assert models["newtonian"] == "straight"
    assert models["side_faces"] == "cylinder"
    assert models["detached_scoop"] == "parabolic"
    assert (choices["method"], choices["controller"]) == ("rkf56", "halving")


def test_explicit_fields_override_the_preset():
    case = quiet_load("hvp_009").with_overrides(
        {"models.preset": "original", "models.newtonian": "modified", "solver.method": "rkf45"}
    )
    choices = case.resolved().run_choices()
    assert choices["models"]["newtonian"] == "modified"
    assert choices["models"]["detached_scoop"] == "parabolic"
    assert choices["method"] == "rkf45"
    assert choices["controller"] == "halving"


@pytest.mark.parametrize("name", BUILTINS)
def test_a_shown_case_changes_preset_as_the_built_in_does(name):
    # The preset defect: `sabotsep show` then another preset ran the first
    # preset's models, because the shown case had every choice written out.
    shown = Case.from_toml(quiet_load(name).show_toml())
    for preset in ("modified", "original"):
        direct = quiet_load(name).with_overrides({"models.preset": preset})
        switched = shown.with_overrides({"models.preset": preset})
        assert switched.run_choices() == direct.run_choices()
        assert switched.core_dict() == direct.core_dict()


def test_show_states_what_the_preset_supplies():
    text = quiet_load("hvp_009").with_overrides({"models.newtonian": "straight"}).show_toml()
    models = text.split("[models]\n", 1)[1].split("\n\n", 1)[0].splitlines()
    assert models[0] == '# from preset "modified" (they follow models.preset):'
    assert '# scoop_geometry = "segments"' in models
    assert 'newtonian = "straight"' in models  # explicit: written, not a comment
    assert not any(line.startswith("# newtonian") for line in models)
    solver = text.split("[solver]\n", 1)[1].split("\n\n", 1)[0].splitlines()
    assert '# method = "dop853"' in solver and '# controller = "standard"' in solver


def test_no_side_faces_are_cut_from_the_profile_by_the_core():
    data = base_data()
    data["petal"]["side_faces"] = []
    case = Case.from_dict(data)
    assert case.petal.side_faces == []
    geometry = case.petal_geometry()
    assert geometry["side_faces_source"] == "computed"
    assert len(geometry["side_faces"]) == 5
    data["models"]["side_faces"] = "cylinder"
    assert Case.from_dict(data).petal.side_faces == []


# ------------------------------------------------------------------- round trips


@pytest.mark.parametrize("name", BUILTINS)
def test_toml_round_trip(name):
    case = quiet_load(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CaseWarning)
        assert Case.from_toml(case.to_toml()) == case
        resolved = case.resolved()
        again = Case.from_toml(resolved.to_toml())
    assert again == resolved
    assert again.to_toml() == resolved.to_toml()
    assert again.core_dict() == case.core_dict()


def test_resolved_is_idempotent_and_keeps_the_preset_unexpanded():
    resolved = quiet_load("hvp_009").resolved()
    assert resolved.resolved() == resolved
    set_ = {key for key, value in resolved.models.model_dump().items() if value is not None}
    # the preset is expanded by the core at run time, not written into the case
    assert set_ == {"preset"}
    assert resolved.petal.count == 4 and resolved.petal.half_angle is not None


# --------------------------------------------------------------------- core JSON


def test_core_json_is_si_and_radians():
    import json

    core = json.loads(quiet_load("hvp_009").to_core_json())
    assert core["projectile"]["velocity"] == pytest.approx(2599.97, abs=0.01)
    assert core["projectile"]["rod_radius"] == pytest.approx(0.009875 * FT)
    assert core["freestream"]["pressure"] == pytest.approx(50662.5, abs=0.5)
    assert core["freestream"]["density"] == pytest.approx(1.18305e-3 * SLUG / FT**3, rel=1e-6)
    assert core["freestream"]["speed_of_sound"] == pytest.approx(1120 * FT)
    petal = core["petal"]
    assert petal["half_angle"] == pytest.approx(math.pi / 4)
    assert petal["scoop_angles"] == pytest.approx([math.pi / 2, math.radians(160)])
    assert petal["base_angle"] == pytest.approx(math.radians(137))
    assert petal["mass"] == pytest.approx(3.125173e-3 * SLUG, rel=1e-6)
    # ZBAR (Table 2) is the cg forward of the underside's aft end (docs/model.md §5).
    assert petal["cg_axial"] == pytest.approx(-(0.3125 - 0.190992) * FT, rel=1e-5)
    assert petal["iyz"] == pytest.approx(8.879214e-7 * SLUG * FT**2, rel=1e-6)
    assert petal["side_faces"][1] == pytest.approx(
        {"area": 0.0011944 * FT**2, "axial": -0.0475498 * FT, "radial": 0.0249896 * FT}
    )
    assert petal["profile"] is None and petal["density"] is None
    assert core["initial"] == {
        "pitch_rate": 0.0,
        "spin": 0.0,
        "release_delay": None,
        "pitch_rates": None,
    }
    assert core["solver"]["first_step"] == pytest.approx(5e-5)
    assert core["solver"]["output_interval"] == pytest.approx(1e-5)
    assert core["simulation"] == {"discard": "symmetric"}
    assert set(core) == {
        "name",
        "projectile",
        "freestream",
        "petal",
        "initial",
        "solver",
        "models",
        "simulation",
    }


def test_core_json_of_the_three_segment_sabot():
    petal = quiet_load("hvp_016").core_dict()["petal"]
    assert petal["scoop_angles"] == pytest.approx([math.radians(a) for a in (10, 90, 160)])
    assert petal["scoop_radii"] == pytest.approx(
        [r * FT for r in (0.0142, 0.02105, 0.03092, 0.05567)]
    )
    assert petal["cg_axial"] < 0  # Table 4's +ZBAR sign slip corrected


def test_asymmetric_lists_reach_the_core_in_si():
    case = quiet_load("hvp_009").with_overrides(
        {
            "simulation.discard": "asymmetric",
            "initial.release_delay": '["0 s", "0.1 ms", "0 s", "0 s"]',
            "initial.pitch_rates": '["0 rad/s", "10 deg/s", "0 rad/s", "0 rad/s"]',
        }
    )
    initial = case.core_dict()["initial"]
    assert initial["release_delay"] == pytest.approx([0, 1e-4, 0, 0])
    assert initial["pitch_rates"][1] == pytest.approx(math.radians(10))


def test_profile_and_computed_mass_properties():
    profile = '[["0.01 ft", "0 ft"], ["0.05 ft", "0 ft"], ["0.05 ft", "-0.3 ft"]]'
    case = load_case("hvp_009").with_overrides(
        {"petal.profile": profile, "petal.density": "2700 kg/m**3"}
    )
    core = case.core_dict()["petal"]
    expected = [(0.01, 0.0), (0.05, 0.0), (0.05, -0.3)]
    for (r, z), (r_ft, z_ft) in zip(core["profile"], expected, strict=True):
        assert (r, z) == pytest.approx((r_ft * FT, z_ft * FT))
    assert core["density"] == 2700.0
    # Setting "computed" removes the given values (they would be refused).
    computed = case.with_overrides({"petal.mass_properties": "computed"})
    assert computed.petal.mass_properties == "computed"
    assert computed.petal.mass is None and computed.petal.ixx is None
    with pytest.raises(CaseError, match="petal.density: mass_properties = 'computed' needs"):
        load_case("hvp_009").with_overrides({"petal.mass_properties": "computed"})
    data = computed.to_dict()
    data["petal"]["ixx"] = "1e-5 kg*m**2"
    with pytest.raises(CaseError, match="petal.ixx: mass_properties = 'computed' computes ixx"):
        Case.from_dict(data)
    with pytest.raises(CaseError, match=r"petal.profile\[1\]\[0\]: expected a length"):
        load_case("hvp_009").with_overrides({"petal.profile": '[["0 m", "0 m"], ["1 s", "0 m"]]'})
