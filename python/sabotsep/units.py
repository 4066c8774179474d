"""Unit strings: one shared pint registry, dimension checks, conversion to SI.

Every dimensional value in a case is a string "<number> <unit>" (model.md §1.1:
SI inside the core, conversion at the edges). A bare number where a unit is
needed is an error, and so is a unit of the wrong kind.

pint does all the unit work. Importing it and building its registry is most
of a short command's cost (~0.4 s, against ~1 ms for the run itself), and a
case repeats a handful of unit strings, so what pint answers about each one
(its name, its symbol, its factor to each SI unit it converts to) is kept in
a small file in the user's cache folder (`UnitFacts`). A case whose units
are all there is read without importing pint; any other unit, any error
message and any arithmetic on a value go to pint.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import sys
import tempfile
from dataclasses import dataclass
from importlib import util
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pint
    from pint import Quantity as PintQuantity
    from pint.facets.plain import PlainUnit


def _import_pint() -> Any:
    """pint, imported on first need. pint imports dask at its own import when
    dask is installed (for dask arrays of quantities, which sabotsep never
    makes), doubling its cost; while dask is not yet imported, pint is shown
    it as absent (`find_spec` reads a None entry in sys.modules as "not
    installed"), and dask stays importable for the study executors."""
    if "pint" in sys.modules or "dask" in sys.modules:
        import pint
    else:
        sys.modules["dask"] = None  # type: ignore[assignment]
        try:
            import pint
        finally:
            del sys.modules["dask"]
    return pint


def _registry() -> pint.UnitRegistry:
    """pint's default units. Parsing its definitions file is costly, so the
    parsed form is kept in pint's own user cache; where that cannot be
    written the registry is built afresh."""
    pint = _import_pint()
    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except OSError:
        return pint.UnitRegistry()


_REGISTRY: list[pint.UnitRegistry] = []


def registry() -> pint.UnitRegistry:
    """The one shared pint registry, built on first use."""
    if not _REGISTRY:
        _REGISTRY.append(_registry())
    return _REGISTRY[0]


def __getattr__(name: str) -> Any:
    # `ureg` and pint's `Quantity` class: built when first asked for.
    if name == "ureg":
        return registry()
    if name == "Quantity":
        return registry().Quantity
    if name == "pint":
        return _import_pint()
    raise AttributeError(f"module 'sabotsep.units' has no attribute {name!r}")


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


# ------------------------------------------------------------ pint's answers


class UnitFacts:
    """What pint says about each unit string seen: {unit text: {"name":
    str(units), "symbol": f"{units:~}", "si": {kind: factor to the kind's SI
    unit, or None for a unit with an offset (°C), or absent if the kind does
    not take it}}}. Kept in memory and in the user's cache folder, tagged
    with the installed pint (its location and modification time), so a new
    pint starts afresh."""

    def __init__(self, path: Path | None) -> None:
        self.path = path
        self.tag = _pint_tag()
        self.units: dict[str, dict[str, Any]] = {}
        if path is not None and self.tag is not None:
            try:
                stored = json.loads(path.read_text(encoding="utf-8"))
                if stored.get("pint") == self.tag:
                    self.units = stored["units"]
            except (OSError, ValueError, KeyError, TypeError, AttributeError):
                pass  # no file yet, or not ours: start afresh

    def get(self, unit: str) -> dict[str, Any] | None:
        return self.units.get(unit)

    def learn(self, unit: str, kind: str | None) -> dict[str, Any]:
        """pint's answers for `unit` (and for its conversion to `kind`'s SI
        unit), recorded. The unit must parse (`_units`)."""
        units = _units(unit)
        facts = self.units.get(unit) or {"name": str(units), "symbol": f"{units:~}", "si": {}}
        if kind is not None and kind not in facts["si"]:
            if registry().Quantity(1.0, units).is_compatible_with(_units(KINDS[kind].si)):
                facts["si"][kind] = _si_factor(units, kind)
        self.units[unit] = facts
        self._save()
        return facts

    def _save(self) -> None:
        if self.path is None or self.tag is None:
            return
        try:  # written whole or not at all; a cache that cannot be written is skipped
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=".units-", suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as out:
                json.dump({"pint": self.tag, "units": self.units}, out)
            os.replace(tmp, self.path)
        except OSError:
            pass


def _pint_tag() -> list[Any] | None:
    """The installed pint: where it is and when it was installed (found
    without importing it); None without pint."""
    spec = util.find_spec("pint")
    if spec is None or spec.origin is None:
        return None
    try:
        return [spec.origin, os.stat(spec.origin).st_mtime_ns]
    except OSError:
        return None


def _cache_file() -> Path | None:
    """The cached answers of the installed pint: a file per pint
    installation, so that environments with their own pint (two venvs used
    in turn) do not overwrite each other's and import pint again."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    tag = _pint_tag()
    if not base or tag is None:
        return None
    digest = hashlib.sha256(json.dumps(tag).encode()).hexdigest()[:16]
    return Path(base) / "sabotsep" / f"units-{digest}.json"


_FACTS: list[UnitFacts] = []


def facts() -> UnitFacts:
    """The unit facts of this process, read from the cache on first use."""
    if not _FACTS:
        _FACTS.append(UnitFacts(_cache_file()))
    return _FACTS[0]


# ------------------------------------------------------------------- values


class Value:
    """A case's dimensional value: its number and its unit as written
    ("0.0353 ft"). It converts to SI through pint's factor for the unit
    (`to_si`); for anything else (`.to("mm")`, `.units`, arithmetic,
    comparison) it is the pint quantity `.pint`, built on first use."""

    __slots__ = ("_pint", "magnitude", "unit")

    def __init__(self, magnitude: float, unit: str) -> None:
        self.magnitude = float(magnitude)
        self.unit = unit
        self._pint: Any = None

    @property
    def pint(self) -> PintQuantity:
        if self._pint is None:
            self._pint = registry().Quantity(self.magnitude, _units(self.unit))
        return self._pint

    @property
    def units(self) -> PlainUnit:
        return self.pint.units

    def to(self, unit: Any) -> PintQuantity:
        return self.pint.to(unit)

    def m_as(self, unit: Any) -> float:
        return float(self.pint.m_as(unit))

    def __getattr__(self, name: str) -> Any:  # the rest of pint's quantity interface
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.pint, name)

    def __reduce__(self) -> tuple[Any, ...]:
        return (Value, (self.magnitude, self.unit))

    def __str__(self) -> str:
        return format_quantity(self)

    def __repr__(self) -> str:
        return f"Value({format_quantity(self)!r})"

    def __format__(self, spec: str) -> str:
        return format(self.pint, spec) if spec else str(self)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Value) and (other.magnitude, other.unit) == (
            self.magnitude,
            self.unit,
        ):
            return True
        return bool(self.pint == _pint_of(other))

    def __hash__(self) -> int:
        return hash((self.magnitude, self.unit))


def _pint_of(value: Any) -> Any:
    return value.pint if isinstance(value, Value) else value


def _delegate(name: str) -> Any:
    def method(self: Value, *args: Any) -> Any:
        return getattr(self.pint, name)(*(_pint_of(a) for a in args))

    method.__name__ = name
    return method


for _name in (
    "__add__ __radd__ __sub__ __rsub__ __mul__ __rmul__ __truediv__ __rtruediv__ "
    "__pow__ __neg__ __pos__ __abs__ __lt__ __le__ __gt__ __ge__ __float__ __round__"
).split():
    setattr(Value, _name, _delegate(_name))


def is_pint_quantity(value: Any) -> bool:
    """Whether `value` is a pint Quantity (only if pint is imported already)."""
    pint = sys.modules.get("pint")
    return pint is not None and isinstance(value, pint.Quantity)


# ------------------------------------------------------------------ parsing


def parse_quantity(value: object, kind: str) -> Value:
    """Parse "<number> <unit>" and check that it is of `kind` (a key of KINDS)."""
    spec = KINDS[kind]
    expected = f"expected {_article(kind)} {kind}"
    bare = f"{expected} with a unit (e.g. '1.0 {spec.si}'), got the bare number"
    if isinstance(value, Value):
        number, unit = value.magnitude, value.unit
    elif is_pint_quantity(value):
        number, unit = float(value.magnitude), str(value.units)  # type: ignore[attr-defined]
    elif isinstance(value, bool) or not isinstance(value, str | int | float):
        raise UnitError(f"{expected}, got {value!r}")
    elif isinstance(value, int | float):
        raise UnitError(f"{bare} {value!r}")
    else:
        match = _NUMBER_AND_UNIT.match(value)
        if match is None:
            raise UnitError(f"{expected}, got {value!r} (not '<number> <unit>')")
        text, unit = match.groups()
        if not unit:
            raise UnitError(f"{bare} {value!r}")
        number = float(text)
    known = facts().get(unit)
    if known is None or kind not in known["si"]:
        known = _learn(value, unit, kind, expected)
    if not _has_angle_unit(known["name"]) and kind in ("angle", "angular velocity"):
        raise UnitError(f"{expected}, got {value!r} (an angle needs an angle unit)")
    if not math.isfinite(number):
        raise UnitError(f"{expected}, got {value!r} (not a finite number)")
    return Value(number, unit)


def magnitude_in(text: str, unit: str) -> float | None:
    """The number of "<number> <unit>" when its unit is `unit` (the same
    symbol as pint writes it, from the unit facts): no conversion, so no
    pint. None for any other text, which pint reads."""
    match = _NUMBER_AND_UNIT.match(text)
    if match is None:
        return None
    number, written = match.groups()
    known = facts().get(written) if written else None
    if known is None or known["symbol"] != unit:
        return None
    return float(number)


def _learn(value: object, unit: str, kind: str, expected: str) -> dict[str, Any]:
    """pint's answers for a unit not yet known, or the error it gives."""
    pint = _import_pint()
    try:
        _units(unit)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as err:
        raise UnitError(f"{expected}, got {value!r} (unknown unit {unit!r})") from err
    except Exception as err:  # pint raises assorted errors on malformed units
        raise UnitError(f"{expected}, got {value!r} ({err})") from err
    known = facts().learn(unit, kind)
    if kind not in known["si"]:
        raise UnitError(f"{expected}, got {value!r}")
    return known


ANGLE_UNIT_WORDS = ("radian", "degree", "revolution", "turn", "arcminute", "arcsecond", "grade")


def _has_angle_unit(name: str) -> bool:
    """False for angle-kind values without an angle unit ('2 m/m', '3 1/s'): pint
    treats angles as dimensionless, so the dimension check alone lets them through."""
    return any(word in name for word in ANGLE_UNIT_WORDS)


_PARSED: dict[str, pint.Unit] = {}


def _units(text: str) -> pint.Unit:
    """A unit string parsed by pint once (a case repeats a few units many times)."""
    if text not in _PARSED:
        _PARSED[text] = registry().parse_units(text)
    return _PARSED[text]


def _si_factor(units: PlainUnit, kind: str) -> float | None:
    """The factor taking a value in `units` to the SI unit of `kind`, or
    None for a unit with an offset (°C, °F), which pint converts itself."""
    quantity = registry().Quantity
    si = _units(KINDS[kind].si)
    if quantity(0.0, units).to(si).magnitude != 0.0:
        return None
    return float(quantity(1.0, units).to(si).magnitude)


# --------------------------------------------------------------- conversion


def to_si(quantity: Value | pint.Quantity, kind: str) -> float:
    """The magnitude of `quantity` in the SI unit of `kind` (radians for angles):
    its number times pint's factor for its unit, or pint's own conversion for
    a unit with an offset."""
    if isinstance(quantity, Value):
        known = facts().get(quantity.unit)
        if known is None or kind not in known["si"]:
            known = facts().learn(quantity.unit, kind)
        factor = known["si"].get(kind)
        if factor is not None:
            return quantity.magnitude * factor
        quantity = quantity.pint
    si = _units(KINDS[kind].si)
    factor = _si_factor(quantity.units, kind)
    if factor is None:
        return float(quantity.to(si).magnitude)
    return float(quantity.magnitude) * factor


def _named(quantity: Value | pint.Quantity) -> tuple[float, str, str]:
    """(number, pint's name of the unit, its symbol)."""
    if isinstance(quantity, Value):
        known = facts().get(quantity.unit) or facts().learn(quantity.unit, None)
        return quantity.magnitude, known["name"], known["symbol"]
    return quantity.magnitude, str(quantity.units), f"{quantity.units:~}"


def format_quantity(quantity: Value | pint.Quantity) -> str:
    """A unit string that parses back to the same quantity: '0.0353 foot'."""
    magnitude, name, _ = _named(quantity)
    number = repr(float(magnitude)) if not isinstance(magnitude, int) else str(magnitude)
    return f"{number} {name}"


def display_quantity(quantity: Value | pint.Quantity) -> str:
    """A short form for messages: '0.028 ft'."""
    magnitude, _, symbol = _named(quantity)
    return f"{float(magnitude):g} {symbol}"


def unit_symbol(quantity: Value | pint.Quantity) -> str:
    """The unit's short symbol ('ft', 'deg'; '' for a plain number's)."""
    return _named(quantity)[2]
