"""Unit strings: one shared pint registry, dimension checks, conversion to SI.

Every dimensional value in a case is a string "<number> <unit>" (model.md §1.1:
SI inside the core, conversion at the edges). A bare number where a unit is
needed is an error, and so is a unit of the wrong kind.
"""

from __future__ import annotations

import functools
import math
import re
import sys
from dataclasses import dataclass

# pint imports dask at its own import when dask is installed (for dask arrays
# of quantities, which sabotsep never makes), doubling the cost of every short
# command. While dask is not yet imported, pint is shown it as absent
# (`find_spec` reads a None entry in sys.modules as "not installed"); dask
# stays importable for the study executors afterwards. Modules that need
# pint import it from here, so that this runs first.
if "dask" in sys.modules:
    import pint
else:
    sys.modules["dask"] = None  # type: ignore[assignment]
    try:
        import pint
    finally:
        del sys.modules["dask"]


def _registry() -> pint.UnitRegistry:
    """pint's default units. Parsing its definitions file is most of the cost
    of a short command (~0.3 s), so the parsed form is kept in pint's own
    user cache; where that cannot be written the registry is built afresh."""
    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except OSError:
        return pint.UnitRegistry()


ureg = _registry()
Quantity = ureg.Quantity


@dataclass(frozen=True)
class Kind:
    """A physical kind of quantity: its name and its SI unit."""

    name: str
    si: str


# Dimensions are checked by converting to the kind's SI unit. Angles are
# dimensionless in pint, so they are also checked by name (see parse_quantity).
KINDS: dict[str, Kind] = {
    k.name: k
    for k in (
        Kind("length", "m"),
        Kind("area", "m**2"),
        Kind("time", "s"),
        Kind("mass", "kg"),
        Kind("velocity", "m/s"),
        Kind("pressure", "Pa"),
        Kind("density", "kg/m**3"),
        Kind("temperature", "K"),
        Kind("angle", "rad"),
        Kind("angular velocity", "rad/s"),
        Kind("moment of inertia", "kg*m**2"),
        Kind("specific gas constant", "J/(kg*K)"),
    )
}

_NUMBER_AND_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


class UnitError(ValueError):
    """A unit string that does not parse or is not of the expected kind."""


def _article(name: str) -> str:
    return "an" if name[0] in "aeiou" else "a"


def parse_quantity(value: object, kind: str) -> pint.Quantity:
    """Parse "<number> <unit>" and check that it is of `kind` (a key of KINDS)."""
    spec = KINDS[kind]
    expected = f"expected {_article(kind)} {kind}"
    bare = f"{expected} with a unit (e.g. '1.0 {spec.si}'), got the bare number"
    if isinstance(value, pint.Quantity):
        quantity = value
    elif isinstance(value, bool) or not isinstance(value, str | int | float):
        raise UnitError(f"{expected}, got {value!r}")
    elif isinstance(value, int | float):
        raise UnitError(f"{bare} {value!r}")
    else:
        match = _NUMBER_AND_UNIT.match(value)
        if match is None:
            raise UnitError(f"{expected}, got {value!r} (not '<number> <unit>')")
        number, unit = match.groups()
        if not unit:
            raise UnitError(f"{bare} {value!r}")
        try:
            quantity = Quantity(float(number), _units(unit))
        except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as err:
            raise UnitError(f"{expected}, got {value!r} (unknown unit {unit!r})") from err
        except Exception as err:  # pint raises assorted errors on malformed units
            raise UnitError(f"{expected}, got {value!r} ({err})") from err
    if not quantity.is_compatible_with(_units(spec.si)):
        raise UnitError(f"{expected}, got {value!r}")
    if kind in ("angle", "angular velocity") and not _has_angle_unit(quantity):
        raise UnitError(f"{expected}, got {value!r} (an angle needs an angle unit)")
    if not math.isfinite(float(quantity.magnitude)):
        raise UnitError(f"{expected}, got {value!r} (not a finite number)")
    return quantity


ANGLE_UNIT_WORDS = ("radian", "degree", "revolution", "turn", "arcminute", "arcsecond", "grade")


def _has_angle_unit(quantity: pint.Quantity) -> bool:
    """False for angle-kind values without an angle unit ('2 m/m', '3 1/s'): pint
    treats angles as dimensionless, so the dimension check alone lets them through."""
    return any(word in str(quantity.units) for word in ANGLE_UNIT_WORDS)


@functools.cache
def _units(text: str) -> pint.Unit:
    """A unit string parsed once (a case repeats a few units many times)."""
    return ureg.parse_units(text)


@functools.cache
def _si_factor(units: pint.Unit, kind: str) -> float | None:
    """The factor taking a value in `units` to the SI unit of `kind`, or
    None for a unit with an offset (°C, °F), which pint converts itself."""
    si = _units(KINDS[kind].si)
    if Quantity(0.0, units).to(si).magnitude != 0.0:
        return None
    return float(Quantity(1.0, units).to(si).magnitude)


def to_si(quantity: pint.Quantity, kind: str) -> float:
    """The magnitude of `quantity` in the SI unit of `kind` (radians for angles).
    pint multiplies by the same factor; it is looked up once per unit."""
    factor = _si_factor(quantity.units, kind)
    if factor is None:
        return float(quantity.to(_units(KINDS[kind].si)).magnitude)
    return float(quantity.magnitude) * factor


def format_quantity(quantity: pint.Quantity) -> str:
    """A unit string that parses back to the same quantity: '0.0353 foot'."""
    magnitude = quantity.magnitude
    number = repr(float(magnitude)) if not isinstance(magnitude, int) else str(magnitude)
    return f"{number} {quantity.units}"


def display_quantity(quantity: pint.Quantity) -> str:
    """A short form for messages: '0.028 ft'."""
    return f"{float(quantity.magnitude):g} {quantity.units:~}"
