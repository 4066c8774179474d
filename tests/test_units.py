"""The unit facts kept from pint (sabotsep.units.UnitFacts): the same numbers
as pint's own conversions, and a case read without importing pint once its
units are known."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pint
import pytest

from sabotsep import units
from sabotsep.case import load_case
from sabotsep.units import UnitError, UnitFacts, Value, parse_quantity, to_si

# pint's own registry, built here without the package's cache
PINT = pint.UnitRegistry()


@pytest.mark.parametrize(
    ("text", "kind", "si"),
    [
        ("380 torr", "pressure", "Pa"),
        ("0.0353 ft", "length", "m"),
        ("3.877387e-5 slug*ft**2", "moment of inertia", "kg*m**2"),
        ("45 deg", "angle", "rad"),
        ("300 rpm", "angular velocity", "rad/s"),
        ("1716.5 ft*lbf/(slug*degR)", "specific gas constant", "J/(kg*K)"),
        ("0.0765 lb/ft**3", "density", "kg/m**3"),
    ],
)
def test_a_known_unit_converts_as_pint_does(tmp_path, text, kind, si):
    number, unit = text.split(" ", 1)
    expected = PINT.Quantity(float(number), unit).to(si).magnitude
    first = UnitFacts(tmp_path / "units.json")
    first.learn(unit, kind)
    again = UnitFacts(tmp_path / "units.json")  # read back from the file
    factor = again.get(unit)["si"][kind]
    assert float(number) * factor == pytest.approx(expected, rel=1e-15)
    assert to_si(parse_quantity(text, kind), kind) == pytest.approx(expected, rel=1e-15)
    assert again.get(unit)["name"] == str(PINT.Unit(unit))


def test_an_offset_unit_is_converted_by_pint():
    q = parse_quantity("15 degC", "temperature")
    assert to_si(q, "temperature") == pytest.approx(288.15, rel=1e-12)


def test_a_unit_of_the_wrong_kind_is_refused_though_known():
    parse_quantity("1 ft", "length")
    with pytest.raises(UnitError, match="expected a time, got '1 ft'"):
        parse_quantity("1 ft", "time")
    with pytest.raises(UnitError, match="an angle needs an angle unit"):
        parse_quantity("2 m/m", "angle")


def test_a_cache_of_another_pint_is_not_read(tmp_path):
    path = tmp_path / "units.json"
    path.write_text(json.dumps({"pint": ["elsewhere", 1], "units": {"ft": {"si": {}}}}))
    assert UnitFacts(path).get("ft") is None


def test_each_pint_installation_has_its_own_cache_file(tmp_path, monkeypatch):
    # Two environments used in turn must not overwrite each other's cache.
    from sabotsep import units

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(units, "_pint_tag", lambda: ["/venv-a/pint/__init__.py", 1])
    a = units._cache_file()
    monkeypatch.setattr(units, "_pint_tag", lambda: ["/venv-b/pint/__init__.py", 1])
    b = units._cache_file()
    assert a is not None and b is not None and a != b
    assert a.parent == b.parent == tmp_path / "sabotsep"


def test_a_value_is_a_pint_quantity_for_everything_else():
    q = parse_quantity("0.0353 ft", "length")
    assert isinstance(q, Value) and q.magnitude == 0.0353
    assert q.to("mm").magnitude == pytest.approx(0.0353 * 304.8)
    assert (2 * q).to("ft").magnitude == pytest.approx(0.0706)
    assert q == PINT.Quantity(0.0353, "ft").to("m")  # equal in value, as pint says
    assert q < parse_quantity("1 m", "length")
    assert str(q) == "0.0353 foot" and units.display_quantity(q) == "0.0353 ft"


def _twice_with_one_unit_cache(tmp_path, command: str) -> list[list[str]]:
    """The stdout lines of `main([...command, '--out', <folder>])` run in two
    fresh processes sharing one user cache (folders `first`, `second`), each
    ending with whether pint was imported."""
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    script = (
        "import sys\n"
        "from sabotsep.cli import main\n"
        f"code = main([{command}, '--out', sys.argv[1]])\n"
        "print('pint' in sys.modules)\n"
        "sys.exit(code)\n"
    )
    return [
        subprocess.run(
            [sys.executable, "-c", script, str(tmp_path / name)],
            env=env,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.splitlines()
        for name in ("first", "second")
    ]


def test_a_run_with_known_units_does_not_import_pint(tmp_path):
    # The first process learns hvp_009's units from pint; the second reads
    # them from the cache and leaves pint unimported, with the same outputs.
    (*first, first_pint), (*second, second_pint) = _twice_with_one_unit_cache(
        tmp_path, "'run', 'hvp_009'"
    )
    summaries = []
    for name in ("first", "second"):
        summary = json.loads((tmp_path / name / "summary.json").read_text())
        summary.pop("run_time_s")
        summaries.append(summary)
    assert (first_pint, second_pint) == ("True", "False")
    assert first[:-1] == second[:-1] and summaries[0] == summaries[1]
    assert (tmp_path / "first" / "case.toml").read_text() == (
        tmp_path / "second" / "case.toml"
    ).read_text()


def test_a_monte_carlo_with_known_units_does_not_import_pint(tmp_path):
    # The default perturbations are written in the fields' own units, so
    # their numbers need no conversion: once the units are known (the first
    # process), the command leaves pint unimported, with the same samples.
    runs = _twice_with_one_unit_cache(
        tmp_path, "'montecarlo', 'hvp_009', '--samples', '4', '--seed', '3'"
    )
    assert [lines[-1] for lines in runs] == ["True", "False"]
    first, second = (
        (tmp_path / name / "samples.csv").read_text().splitlines() for name in ("first", "second")
    )
    assert first == second


def test_a_number_in_the_fields_own_unit_is_read_without_conversion():
    parse_quantity("1 rad/s", "angular velocity")  # the unit's facts, learnt
    assert units.magnitude_in("40.0 rad/s", "rad / s") == 40.0
    assert units.magnitude_in("40.0 rad/s", "deg / s") is None
    assert units.magnitude_in("40.0", "rad / s") is None
    assert units.magnitude_in("forty rad/s", "rad / s") is None


def test_a_case_holds_values_that_round_trip_through_its_toml():
    case = load_case("hvp_009")
    again = type(case).from_toml(case.to_toml())
    assert again.core_dict() == case.core_dict()
