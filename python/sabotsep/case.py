"""The case file: schema, loading, validation, overrides, presets, core JSON.

A case is TOML with an explicit unit on every dimensional value (docs/case.md).
Each section is a pydantic model; every validation error becomes one
`CaseError` entry naming the field path, the value and what was expected.
"""

from __future__ import annotations

import functools
import inspect
import math
import re
import tomllib
import typing
import warnings
import weakref
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

import tomli_w
from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainSerializer,
    ValidationError,
    WithJsonSchema,
    field_validator,
    model_validator,
)

from sabotsep import _core
from sabotsep.files import InputFileError, read_text
from sabotsep.problem import CaseProblem, QuantityKind, non_finite
from sabotsep.units import (
    KINDS,
    UnitError,
    Value,
    display_quantity,
    format_quantity,
    parse_quantity,
    to_si,
)

# --------------------------------------------------------------------------- errors


class CaseError(ValueError):
    """A case that cannot be used: each entry is (field path, what is wrong)."""

    def __init__(self, errors: list[tuple[str, str]], origin: str = "") -> None:
        self.errors = errors
        self.origin = origin
        lines = [f"{path}: {message}" if path else message for path, message in errors]
        prefix = f"case {origin}: " if origin else ""
        super().__init__(prefix + "; ".join(lines))


class CaseWarning(UserWarning):
    """A case that is usable but probably not what was meant."""


class FieldError(ValueError):
    """Raised inside validators to point at a sub-path of the validated field."""

    def __init__(self, subpath: tuple[str | int, ...], message: str) -> None:
        self.subpath = subpath
        super().__init__(message)


# ----------------------------------------------------------------- quantity types


def _quantity(kind: str, check: str = "any") -> tuple[Any, ...]:
    """The annotations of a quantity field of `kind` (a `units.Value`):
    parsing, range, serialisation, schema; check is 'any', 'positive' or 'nonnegative'."""

    def in_range(q: Value) -> Value:
        si = to_si(q, kind)
        if check == "positive" and not si > 0:
            raise ValueError(f"expected a positive {kind}, got '{display_quantity(q)}'")
        if check == "nonnegative" and not si >= 0:
            raise ValueError(f"expected a non-negative {kind}, got '{display_quantity(q)}'")
        return q

    # In a JSON Schema a quantity is its TOML form: "<number> <unit>".
    schema = {
        "type": "string",
        "pattern": r"^\s*[-+]?[0-9.]+([eE][-+]?[0-9]+)?\s*\S",
        "examples": [f"1.0 {KINDS[kind].si}"],
        "x-quantity": kind if check == "any" else f"{check} {kind}",
    }
    return (
        BeforeValidator(lambda v: parse_quantity(v, kind)),
        AfterValidator(in_range),
        PlainSerializer(format_quantity, return_type=str),
        WithJsonSchema(schema),
        QuantityKind(kind, check),  # how sabotsep.problem converts and re-checks it
    )


Length = Annotated[Value, *_quantity("length")]
PositiveLength = Annotated[Value, *_quantity("length", "positive")]
NonNegativeLength = Annotated[Value, *_quantity("length", "nonnegative")]
PositiveArea = Annotated[Value, *_quantity("area", "positive")]
PositiveTime = Annotated[Value, *_quantity("time", "positive")]
NonNegativeTime = Annotated[Value, *_quantity("time", "nonnegative")]
PositiveMass = Annotated[Value, *_quantity("mass", "positive")]
PositiveVelocity = Annotated[Value, *_quantity("velocity", "positive")]
PositivePressure = Annotated[Value, *_quantity("pressure", "positive")]
PositiveDensity = Annotated[Value, *_quantity("density", "positive")]
PositiveTemperature = Annotated[Value, *_quantity("temperature", "positive")]
Angle = Annotated[Value, *_quantity("angle")]
AngularVelocity = Annotated[Value, *_quantity("angular velocity")]
Inertia = Annotated[Value, *_quantity("moment of inertia")]
PositiveInertia = Annotated[Value, *_quantity("moment of inertia", "positive")]
PositiveGasConstant = Annotated[Value, *_quantity("specific gas constant", "positive")]


def _deg(q: Value) -> float:
    return math.degrees(to_si(q, "angle"))


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True, frozen=True)

    def model_copy(self, *, update: Mapping[str, Any] | None = None, deep: bool = False) -> Any:
        """A copy; with `update` ({field: value}, values as in a case file or as
        objects), the copy is validated again like a loaded case, and a bad
        value raises `CaseError` naming the field (pydantic's own model_copy
        would not check it)."""
        if not update:
            return super().model_copy(deep=deep)
        fields = type(self).model_fields
        unknown = [name for name in update if name not in fields]
        if unknown:
            known = ", ".join(fields)
            raise CaseError([(name, f"unknown field (known here: {known})") for name in unknown])
        data = {name: getattr(self, name) for name in fields if getattr(self, name) is not None}
        for name in update:  # setting one of an exclusive pair replaces the other
            for pair in EXCLUSIVE_FIELDS.items():
                (_, first), (_, second) = pair
                if name == first and second in fields:
                    data.pop(second, None)
        data.update(update)
        try:
            return type(self).model_validate(data)
        except ValidationError as err:
            raise _case_error(err, "") from None


# ---------------------------------------------------------------------- sections

AIR_GAS_CONSTANT = "287.05 J/(kg*K)"  # dry air, model.md §1.1 (given in the brief)
SPEED_OF_SOUND_TOLERANCE = 0.01  # warn above 1 % between given and derived a


class Meta(_Section):
    """[meta]: what the case is and where its numbers come from."""

    name: str = Field(description="Case name, used for the output folder and in every printout.")
    description: str = Field(
        default="", description="One line shown by `sabotsep cases` (its first line)."
    )
    source: str = Field(default="", description="Where the numbers come from (paper, table, deck).")


ROD_FIELDS = ("rod_mass", "rod_inertia", "rod_axial_inertia")


class Projectile(_Section):
    """[projectile]: the rod the petals ride on."""

    velocity: PositiveVelocity = Field(
        description=(
            "Launch velocity V of the rod (velocity > 0, e.g. '8530.1 ft/s'); the frame moves "
            "with it, x = V t."
        )
    )
    rod_radius: PositiveLength = Field(
        description=(
            "Rod radius (length > 0): the rod the petals rest on; scoop_radii[0] (R1) must not "
            "lie inside it."
        )
    )
    # The rod as a rigid body, for asymmetric discard (docs/model.md §7.6).
    rod_mass: PositiveMass | None = Field(
        default=None,
        description=(
            "Mass of the rod as a rigid body (mass > 0); required for simulation.discard = "
            "'asymmetric', unused otherwise."
        ),
    )
    rod_inertia: PositiveInertia | None = Field(
        default=None,
        description=(
            "Transverse moment of inertia of the rod about its cg (kg*m**2 kind > 0); asymmetric "
            "discard only."
        ),
    )
    rod_axial_inertia: PositiveInertia | None = Field(
        default=None,
        description="Axial (roll) moment of inertia of the rod (> 0); asymmetric discard only.",
    )
    petal_station: Length | None = Field(
        default=None,
        description=(
            "Axial station of the petals' origin O forward of the rod cg (length); asymmetric "
            "discard only."
        ),
    )


class Freestream(_Section):
    """[freestream]: the range air, a perfect gas at rest (docs/model.md §8.2–8.3)."""

    pressure: PositivePressure = Field(
        description=(
            "Range static pressure p∞ (pressure > 0, e.g. '380 torr'). With temperature given, a "
            "change of it re-derives ρ and a; with density given, T = p/(ρR) moves instead "
            "(warned)."
        )
    )
    density: PositiveDensity | None = Field(
        default=None,
        description=(
            "Range air density ρ∞ (density > 0); give exactly one of density or temperature. Held"
            " fixed when the pressure changes."
        ),
    )
    temperature: PositiveTemperature | None = Field(
        default=None,
        description=(
            "Range air temperature T∞ (temperature > 0); give exactly one of density or "
            "temperature; ρ = p/(R T) (docs/model.md §8.2)."
        ),
    )
    gas_constant: PositiveGasConstant = Field(
        default_factory=lambda: parse_quantity(AIR_GAS_CONSTANT, "specific gas constant"),
        description=(
            "Specific gas constant R (J/(kg*K) kind > 0); dry air 287.05 J/(kg*K) by default."
        ),
    )
    gamma: float = Field(
        default=1.4, gt=1.0, description="Ratio of specific heats γ (number > 1), deck line 14."
    )
    speed_of_sound: PositiveVelocity | None = Field(
        default=None,
        description=(
            "Speed of sound a∞ (velocity > 0); unset: sqrt(γ p/ρ). A given value is used as given"
            " (warned when more than 1 % off sqrt(γ p/ρ)) and held when the pressure changes."
        ),
    )

    @model_validator(mode="after")
    def _one_of_density_temperature(self) -> Freestream:
        if (self.density is None) == (self.temperature is None):
            got = "both" if self.density is not None else "neither"
            raise FieldError(("density",), f"give exactly one of density or temperature, got {got}")
        if self.speed_of_sound is not None:
            given = to_si(self.speed_of_sound, "velocity")
            derived = self.derived_speed_of_sound_si()
            if abs(given - derived) > SPEED_OF_SOUND_TOLERANCE * derived:
                warnings.warn(
                    f"freestream.speed_of_sound: given {given:.2f} m/s differs from "
                    f"sqrt(gamma p / rho) = {derived:.2f} m/s by "
                    f"{100 * abs(given - derived) / derived:.1f} % (more than 1 %)",
                    CaseWarning,
                    stacklevel=2,
                )
        return self

    def pressure_si(self) -> float:
        return to_si(self.pressure, "pressure")

    def density_si(self) -> float:
        """ρ as given, or ρ = p / (R T) (perfect gas, docs/model.md §8.2)."""
        if self.density is not None:
            return to_si(self.density, "density")
        assert self.temperature is not None
        r_gas = to_si(self.gas_constant, "specific gas constant")
        return _core.freestream_density(
            self.pressure_si(), r_gas, to_si(self.temperature, "temperature")
        )

    def temperature_si(self) -> float:
        """T as given, or T = p / (ρ R)."""
        if self.temperature is not None:
            return to_si(self.temperature, "temperature")
        r_gas = to_si(self.gas_constant, "specific gas constant")
        return _core.freestream_temperature(self.pressure_si(), r_gas, self.density_si())

    def derived_speed_of_sound_si(self) -> float:
        """a = sqrt(γ p / ρ) (perfect gas, §8.3)."""
        return _core.freestream_speed_of_sound(self.gamma, self.pressure_si(), self.density_si())

    def speed_of_sound_si(self) -> float:
        if self.speed_of_sound is not None:
            return to_si(self.speed_of_sound, "velocity")
        return self.derived_speed_of_sound_si()


def warn_held_freestream(freestream: Freestream, changed: Any) -> None:
    """Warn once when `changed` (dotted field paths) alters the freestream
    while the case holds what a perfect gas would derive (docs/model.md
    §8.2–8.3): a pressure change with the density given moves the
    temperature T = p/(ρR) instead, and with the speed of sound given too,
    a is not re-derived; a temperature change with the speed of sound given
    leaves a as given. A pressure change with the temperature given keeps
    the state consistent (ρ and a derived) and says nothing."""
    changed = {str(path) for path in changed}
    held: list[str] = []
    pressure = "freestream.pressure" in changed
    if pressure and freestream.density is not None and "freestream.density" not in changed:
        held.append(
            "freestream.density is held, so the temperature T = p/(ρR) changes instead "
            "(give freestream.temperature to hold T and derive ρ)"
        )
    moves_a = held or "freestream.temperature" in changed
    if (
        moves_a
        and freestream.speed_of_sound is not None
        and ("freestream.speed_of_sound" not in changed)
    ):
        held.append("freestream.speed_of_sound is held as given (leave it unset to derive a)")
    if held:
        moved = " and ".join(sorted(changed & {"freestream.pressure", "freestream.temperature"}))
        warnings.warn(f"{moved} changed: {'; '.join(held)}", CaseWarning, stacklevel=3)


class SideFace(_Section):
    """One flat side face of a petal: its area and its centroid (axial, radial)."""

    area: PositiveArea = Field(
        description="Area A_i of one side of the petal (area > 0); its mirror at −φo is implied."
    )
    axial: Length = Field(
        description="X_i: axial position of the face's centroid from O (length; negative aft)."
    )
    radial: NonNegativeLength = Field(
        description="Y_i: radial position of the face's centroid (length ≥ 0)."
    )


# What mass_properties = "given" needs and "computed" refuses (the core's list).
GIVEN_MASS_FIELDS: tuple[str, ...] = tuple(_core.GIVEN_MASS_FIELDS)
MAX_SCOOP_SEGMENTS: int = _core.MAX_SCOOP_SEGMENTS  # the core's limit (geometry::petal)
PETAL_COUNT_TOLERANCE = 1e-6  # π/φo must be this close to an integer


class Petal(_Section):
    """[petal]: one petal (all alike): geometry, mass properties, side faces (docs/model.md §5)."""

    count: int | None = Field(
        default=None,
        description=(
            "Number of petals n (integer ≥ 2); one of count / half_angle needed, both must agree "
            "(φo = π/n)."
        ),
    )
    half_angle: Angle | None = Field(
        default=None,
        description=(
            "PHIZ: half-angle φo of one petal (angle in (0, 90] deg); π/φo must be a whole number"
            " of petals."
        ),
    )
    scoop_angles: list[Angle] = Field(
        description=(
            "THETF1..3: angle θf of each front-scoop segment, inner to outer (1 to 3 angles in "
            "(0, 180) deg; angle of the surface normal from radial, 90 deg a flat face)."
        )
    )
    scoop_radii: list[PositiveLength] = Field(
        description=(
            "R1..R(n+1): radius of each scoop segment's inner end and the last one's outer end "
            "(lengths, strictly increasing, one more than scoop_angles); R1 is the underside, the"
            " last the outer surface."
        )
    )
    base_angle: Angle = Field(
        description=(
            "THETB: angle θb of the base cone (angle in (0, 180) deg, the scoop angles' "
            "convention)."
        )
    )
    underside_length: PositiveLength = Field(
        description=(
            "Length of the petal's underside along the rod, from O aft (length > 0); with "
            "outer_length and base_angle it must close the profile to 1 %."
        )
    )
    outer_length: PositiveLength = Field(
        description="Length of the petal's outer surface, aft from the front lip (length > 0)."
    )
    mass: PositiveMass | None = Field(
        default=None,
        description=(
            "EM: mass of one petal (mass > 0); required when mass_properties = 'given', refused "
            "when 'computed'."
        ),
    )
    cg_radius: PositiveLength | None = Field(
        default=None,
        description="EBAR: radial position of the petal's cg (length > 0); 'given' only.",
    )
    cg_axial: Length | None = Field(
        default=None,
        description=(
            "Axial position of the cg from O, negative aft: −(underside_length − ZBAR) (length); "
            "'given' only (docs/model.md §5.8)."
        ),
    )
    ixx: PositiveInertia | None = Field(
        default=None,
        description=(
            "Ixx: moment of inertia about the body x axis at the cg (the pitch axis; > 0); "
            "'given' only."
        ),
    )
    iyy: PositiveInertia | None = Field(
        default=None,
        description=(
            "Iyy: moment of inertia about the body y axis (radial) at the cg (> 0); 'given' only."
        ),
    )
    izz: PositiveInertia | None = Field(
        default=None,
        description=(
            "Izz: moment of inertia about the body z axis (axial) at the cg (> 0); 'given' only."
        ),
    )
    iyz: Inertia | None = Field(
        default=None,
        description=(
            "Iyz: product of inertia ∫ y z dm at the cg (enters the tensor with a minus sign; Iyy"
            " Izz − Iyz² > 0); 'given' only."
        ),
    )
    pivot_offset: Length = Field(
        description=(
            "XOFF (deck): an axial offset aft of the cg (length); cg_axial − pivot_offset must "
            "lie on the underside. No model reads it: carried for the deck round trip, and "
            "with ZSEP it marks one axial station (docs/model.md §5.8)."
        )
    )
    zsep: Length = Field(
        description=(
            "ZSEP (deck): an axial station measured from the aft end of the underside (length; "
            "ZSEP ≈ ZBAR − XOFF for the paper's sabots). Carried for the deck round trip; no "
            "model reads it (docs/model.md §5.8)."
        )
    )
    spin: AngularVelocity = Field(
        default_factory=lambda: Value(0.0, "rad/s"),
        description=(
            "SPIN: the whole package's spin about the rod axis at t = 0 (angular velocity; "
            "docs/model.md §7.3.1)."
        ),
    )
    side_faces: list[SideFace] = Field(
        default_factory=list,
        description=(
            "Side faces A1..An with their centroids (X, Y) (Tables 2–4); none given: five cut "
            "from the profile by the core (docs/model.md §5.5.1)."
        ),
    )
    profile: list[tuple[NonNegativeLength, Length]] | None = Field(
        default=None,
        description=(
            "The petal's meridional section as [r, z] length pairs about O (≥ 3 points, a simple "
            "polygon); unset: the simple profile of the scoop, outer surface, base and underside "
            "(docs/model.md §5.2)."
        ),
    )
    density: PositiveDensity | None = Field(
        default=None,
        description=(
            "Material density (density > 0): required when mass_properties = 'computed'; with "
            "'given', the given values are compared with the solid at this density."
        ),
    )
    mass_properties: Literal["given", "computed"] = Field(
        default="given",
        description=(
            "'given': mass, cg and inertia as given; 'computed': the core computes them from the "
            "profile at the density (the given values are then refused)."
        ),
    )

    @field_validator("count", mode="before")
    @classmethod
    def _at_least_two(cls, value: Any) -> Any:
        if isinstance(value, int) and not isinstance(value, bool) and value < 2:
            raise ValueError(f"expected at least 2 petals, got {value}")
        return value

    @field_validator("scoop_angles", mode="after")
    @classmethod
    def _scoop_angles(cls, angles: list[Value]) -> list[Value]:
        if not 1 <= len(angles) <= MAX_SCOOP_SEGMENTS:
            raise ValueError(
                f"expected 1 to {MAX_SCOOP_SEGMENTS} scoop segments, got {len(angles)}"
            )
        for i, angle in enumerate(angles):
            if not 0.0 < _deg(angle) < 180.0:
                raise FieldError(
                    (i,),
                    f"expected a scoop angle between 0 and 180 deg, "
                    f"got '{display_quantity(angle)}'",
                )
        return angles

    @field_validator("scoop_radii", mode="after")
    @classmethod
    def _radii_increase(cls, radii: list[Value]) -> list[Value]:
        for i in range(1, len(radii)):
            if not to_si(radii[i], "length") > to_si(radii[i - 1], "length"):
                raise FieldError(
                    (i,),
                    f"radii must increase: {display_quantity(radii[i])} ≤ "
                    f"{display_quantity(radii[i - 1])}",
                )
        return radii

    @field_validator("half_angle", mode="after")
    @classmethod
    def _half_angle(cls, angle: Value | None) -> Value | None:
        if angle is not None and not 0.0 < _deg(angle) <= 90.0:
            raise ValueError(
                f"expected a petal half-angle in (0, 90] deg, got '{display_quantity(angle)}'"
            )
        return angle

    @field_validator("base_angle", mode="after")
    @classmethod
    def _base_angle(cls, angle: Value) -> Value:
        if not 0.0 < _deg(angle) < 180.0:
            raise ValueError(
                f"expected a base angle between 0 and 180 deg, got '{display_quantity(angle)}'"
            )
        return angle

    @field_validator("profile", mode="after")
    @classmethod
    def _profile(cls, points: list[Any] | None) -> list[Any] | None:
        if points is not None and len(points) < 3:
            raise ValueError(f"expected at least 3 profile points [r, z], got {len(points)}")
        return points

    @model_validator(mode="after")
    def _consistent(self) -> Petal:
        n_angles, n_radii = len(self.scoop_angles), len(self.scoop_radii)
        if n_radii != n_angles + 1:
            raise FieldError(
                ("scoop_radii",),
                f"expected {n_angles + 1} radii (one more than the {n_angles} scoop angles), "
                f"got {n_radii}",
            )
        self._check_count()
        if self.mass_properties == "computed":
            self._check_computed()
            return self
        missing = [name for name in GIVEN_MASS_FIELDS if getattr(self, name) is None]
        if missing:
            raise FieldError(
                (missing[0],),
                f"mass_properties = 'given' needs {', '.join(missing)}; or set "
                "mass_properties = 'computed' and give the material density",
            )
        iyy, izz, iyz = (
            to_si(q, "moment of inertia") for q in (self.iyy, self.izz, self.iyz) if q is not None
        )  # none is None: checked just above
        if not iyy * izz - iyz**2 > 0:
            raise FieldError(
                ("iyz",),
                f"the inertia tensor is not positive definite: Iyy Izz - Iyz² = "
                f"{iyy * izz - iyz**2:.6g} kg²m⁴, expected > 0",
            )
        self._warn_triangle_inequality()
        return self

    def _check_computed(self) -> None:
        """Computed mass properties: the density is needed, the given values refused
        (the core computes them from the profile, docs/model.md §5.7)."""
        if self.density is None:
            raise FieldError(("density",), "mass_properties = 'computed' needs the density")
        given = [name for name in GIVEN_MASS_FIELDS if getattr(self, name) is not None]
        if given:
            raise FieldError(
                (given[0],),
                f"mass_properties = 'computed' computes {', '.join(given)} from the profile "
                "and density: remove them, or set mass_properties = 'given'",
            )

    def _check_count(self) -> None:
        if self.half_angle is None:
            if self.count is None:
                raise FieldError(("count",), "give the petal count or half_angle, got neither")
            return
        implied = math.pi / to_si(self.half_angle, "angle")
        nearest = round(implied)
        if abs(implied - nearest) > PETAL_COUNT_TOLERANCE * implied or nearest < 2:
            raise FieldError(
                ("half_angle",),
                f"expected 180 deg / half_angle to be a whole number of at least 2 petals, "
                f"got '{display_quantity(self.half_angle)}' ({implied:.4g} petals)",
            )
        if self.count is not None and self.count != nearest:
            raise FieldError(
                ("count",),
                f"count = {self.count} disagrees with half_angle "
                f"'{display_quantity(self.half_angle)}' ({nearest} petals)",
            )

    def _warn_triangle_inequality(self) -> None:
        if self.ixx is None or self.iyy is None or self.izz is None:
            return
        # Ixx ≤ Iyy + Izz etc. hold for any real body (Iyy + Izz − Ixx = 2∫x² dm);
        # Table 3 violates it by 0.05 %, so this warns instead of rejecting.
        ixx, iyy, izz = (to_si(q, "moment of inertia") for q in (self.ixx, self.iyy, self.izz))
        for name, a, b, c in (
            ("ixx", ixx, iyy, izz),
            ("iyy", iyy, ixx, izz),
            ("izz", izz, ixx, iyy),
        ):
            if a > b + c:
                warnings.warn(
                    f"petal.{name}: {a:.6g} kg m² exceeds the sum of the other two moments "
                    f"({b + c:.6g} kg m²), impossible for a real body",
                    CaseWarning,
                    stacklevel=2,
                )

    def petal_count(self) -> int:
        if self.count is not None:
            return self.count
        assert self.half_angle is not None
        return round(math.pi / to_si(self.half_angle, "angle"))

    def half_angle_si(self) -> float:
        """φo = π / n when only the count was given (petals fill the circle)."""
        if self.half_angle is not None:
            return to_si(self.half_angle, "angle")
        return math.pi / self.petal_count()


class Initial(_Section):
    """[initial]: the petals' initial rates and release."""

    pitch_rate: AngularVelocity = Field(
        default_factory=lambda: Value(0.0, "rad/s"),
        description="Initial pitch rate of every petal (angular velocity).",
    )
    release_delay: list[NonNegativeTime] | None = Field(
        default=None,
        description=(
            "Asymmetric discard only: the time each petal stays held rigidly to the rod (list of "
            "times ≥ 0, one per petal)."
        ),
    )
    pitch_rates: list[AngularVelocity] | None = Field(
        default=None,
        description=(
            "Asymmetric discard only: the initial pitch rate of each petal (list of angular "
            "velocities, one per petal)."
        ),
    )


@functools.cache
def tableau_names() -> tuple[str, ...]:
    """The core's built-in tables (sabotsep.integrate.tableaus()), loaded
    when a case names a method (loading checks every table's order conditions)."""
    return tuple(t.key for t in _core.builtin_tableaus())


DEFAULT_END_TIME = "2.25 ms"  # Table 1 deck line 4 (inferred)


# The core's model choices, {"models.newtonian": ["modified", "straight"], ...},
# and its presets: both have their one home in the core (its models.rs).
MODEL_CHOICES: dict[str, list[str]] = _core.model_choices()


def _choice(field: str) -> AfterValidator:
    """A check that a name is in the core's list for `field` (e.g.
    "models.newtonian"): `Annotated[str, _choice(field)]`."""
    names = MODEL_CHOICES[field]

    def known(value: str) -> str:
        if value not in names:
            expected = ", ".join(repr(n) for n in names)
            raise ValueError(f"expected one of {expected}, got {value!r}")
        return value

    return AfterValidator(known)


def presets() -> dict[str, dict[str, dict[str, Any]]]:
    """The core's presets: each a complete model set and its integrator."""
    return _core.presets()


class Solver(_Section):
    """[solver]: the Runge-Kutta pair, its tolerances and the run length (docs/model.md §3)."""

    method: str | None = Field(
        default=None,
        description=(
            "Runge-Kutta pair: a built-in tableau name or a .json/.toml tableau file; unset: the "
            "preset's."
        ),
    )
    controller: Annotated[str, _choice("solver.controller")] | None = Field(
        default=None,
        description="Step-size controller ('standard', 'pi' or 'halving'); unset: the preset's.",
    )
    propagate: Annotated[str, _choice("solver.propagate")] | None = Field(
        default=None,
        description=(
            "Which solution of the pair is carried on ('lower' or 'higher'); unset: the preset's."
        ),
    )
    rtol: float = Field(
        default=1e-5,
        gt=0.0,
        description="Relative error tolerance on the scaled states (number > 0).",
    )
    atol: float = Field(
        default=1e-8,
        gt=0.0,
        description="Absolute error tolerance on the scaled states (number > 0).",
    )
    first_step: PositiveTime = Field(
        default_factory=lambda: Value(5e-5, "s"),
        description="First step size (time > 0, ≤ max_step); deck line 3.",
    )
    # None: no cap, the tolerance alone sets the step (model.md §3.8).
    max_step: PositiveTime | None = Field(
        default=None,
        description=(
            "Largest step (time > 0); unset: no cap, the tolerances alone set the step "
            "(docs/model.md §3.8)."
        ),
    )
    output_interval: PositiveTime = Field(
        default_factory=lambda: Value(1e-5, "s"),
        description="Spacing of the output rows (time > 0); deck line 4.",
    )
    end_time: PositiveTime | None = Field(
        default=None,
        description=(
            "End of the run (time > 0); give one of end_time / end_distance; default 2.25 ms."
        ),
    )
    end_distance: PositiveLength | None = Field(
        default=None,
        description="End of the run by downrange distance (length > 0); t_end = x_end / V.",
    )
    max_steps: int = Field(
        default=100_000, ge=1, description="Step budget (integer ≥ 1): the run fails past it."
    )

    @field_validator("method", mode="after")
    @classmethod
    def _known_method(cls, method: str | None) -> str | None:
        if method is None:
            return None
        user_file = method.endswith((".json", ".toml"))
        if method not in tableau_names() and not user_file:
            raise ValueError(
                f"expected a tableau name ({', '.join(tableau_names())}) or a .json/.toml tableau "
                f"file, got {method!r}"
            )
        if user_file:  # refused here, as bad input, rather than when the run starts
            try:
                read_text(method)
                _core.Tableau.from_file(method)
            except (InputFileError, ValueError, OSError) as err:
                raise ValueError(f"tableau file: {err}") from None
        return method

    @model_validator(mode="after")
    def _one_end(self) -> Solver:
        if self.end_time is not None and self.end_distance is not None:
            raise FieldError(("end_time",), "give end_time or end_distance, not both")
        if self.end_time is None and self.end_distance is None:
            object.__setattr__(self, "end_time", parse_quantity(DEFAULT_END_TIME, "time"))
        if self.max_step is not None and to_si(self.first_step, "time") > to_si(
            self.max_step, "time"
        ):
            raise FieldError(
                ("first_step",),
                f"first_step '{display_quantity(self.first_step)}' exceeds max_step "
                f"'{display_quantity(self.max_step)}'",
            )
        return self


class Models(_Section):
    """The preset and the choices written over it; the core expands the
    preset at run time, so changing it changes every choice left unset."""

    preset: Annotated[str, _choice("models.preset")] = Field(
        default="modified",
        description=(
            "The paper's two codes ('modified' or 'original'): the core expands it at run time "
            "into every model and solver choice left unset."
        ),
    )
    scoop_geometry: Annotated[str, _choice("models.scoop_geometry")] | None = Field(
        default=None,
        description=(
            "Scoop in the interaction region: 'segments' (multi-segment) or 'single_cone' (one "
            "cone from the first to the last scoop point); unset: the preset's."
        ),
    )
    detached_scoop: Annotated[str, _choice("models.detached_scoop")] | None = Field(
        default=None,
        description=(
            "Pressure on the scoop once its shock detaches ('linear' or 'parabolic'); unset: the "
            "preset's."
        ),
    )
    newtonian: Annotated[str, _choice("models.newtonian")] | None = Field(
        default=None,
        description=(
            "Newtonian flavour in free flight ('modified' or 'straight'); unset: the preset's."
        ),
    )
    side_faces: Annotated[str, _choice("models.side_faces")] | None = Field(
        default=None,
        description=(
            "Side faces in free flight: 'actual' (the petal's, given or computed) or 'cylinder' "
            "(a plain cylindrical petal's); unset: the preset's."
        ),
    )
    pulse: Annotated[str, _choice("models.pulse")] | None = Field(
        default=None,
        description="Underside pressure pulse ('zukoski' or 'none'); unset: the preset's.",
    )
    pulse_factor: float | None = Field(
        default=None,
        ge=0.0,
        description=(
            "Multiplies the underside pressure pulse (number ≥ 0); unset: the preset's (1.0)."
        ),
    )
    underside_factor: float | None = Field(
        default=None,
        ge=0.0,
        description="Multiplies the underside pressure (number ≥ 0); unset: the preset's (1.0).",
    )
    underside_choking: Annotated[str, _choice("models.underside_choking")] | None = Field(
        default=None,
        description=(
            "Underside channel choking judgement ('never' or 'exit_narrower', docs/model.md "
            "§6.3.4); unset: the preset's."
        ),
    )
    attached_corner: Annotated[str, _choice("models.attached_corner")] | None = Field(
        default=None,
        description=(
            "Corner behind an attached single cone: 'scoop_state' or 'sonic_pitot' (docs/model.md"
            " §6.4.1); unset: the preset's."
        ),
    )
    scoop_loading: Annotated[str, _choice("models.scoop_loading")] | None = Field(
        default=None,
        description=(
            "Scoop loading in the interaction region: 'literal' or 'cavity' (docs/model.md "
            "§6.4.1); unset: the preset's."
        ),
    )
    reference_pressure: Annotated[str, _choice("models.reference_pressure")] | None = Field(
        default=None,
        description=(
            "Pressure the interaction-region loads are referred to: 'gauge' (p − p∞ everywhere) or "
            "'absolute' (outer surface and base at their own leeward levels, docs/model.md "
            "§6.4.4); unset: the preset's."
        ),
    )
    pulse_base: Annotated[str, _choice("models.pulse_base")] | None = Field(
        default=None,
        description=(
            "Level the underside pressure pulse is scaled on: 'corner' (P2 behind the corner) or "
            "'stagnation' (the underside stream's pitot level, docs/model.md §6.3.3); unset: the "
            "preset's."
        ),
    )
    # unset, the attitude form follows the discard (the core's rule)
    attitude: Annotated[str, _choice("models.attitude")] | None = Field(
        default=None,
        description=(
            "Attitude form ('planar', 'quaternion' or 'euler313'); unset: planar for symmetric "
            "discard without spin, quaternion otherwise."
        ),
    )
    # "analytic": paper §4's constant P0/P2 pressures in the interaction region (model.md §10.1)
    interaction: Annotated[str, _choice("models.interaction")] | None = Field(
        default=None,
        description=(
            "Interaction-region pressures: 'paper' (the code's) or 'analytic' (paper §4's "
            "constant P0/P2, docs/model.md §10.1); unset: the preset's."
        ),
    )
    pivot: Annotated[str, _choice("models.pivot")] | None = Field(
        default=None,
        description=(
            "Where the petal rests on the rod ('aft_end', docs/model.md §7.3); unset: the preset's."
        ),
    )
    # how the petal is held on the rod (model.md §4.4)
    contact: Annotated[str, _choice("models.contact")] | None = Field(
        default=None,
        description=(
            "How the petal is held on the rod: 'frictionless', 'hinge' or 'springs' "
            "(docs/model.md §4.4); unset: the hinge, in both discards (§14.2)."
        ),
    )


class Simulation(_Section):
    """[simulation]: symmetric or asymmetric discard."""

    discard: Annotated[str, _choice("simulation.discard")] = Field(
        default="symmetric",
        description=(
            "'symmetric' (all petals alike) or 'asymmetric' (each with its own release delay and "
            "pitch rate, the rod a body)."
        ),
    )


# -------------------------------------------------------------------------- case


class Case(_Section):
    """A sabot-separation case (docs/case.md): TOML sections whose dimensional
    values are "<number> <unit>" strings. `load_case("hvp_009")` or a path
    loads one; `with_overrides` and `model_copy(update=...)` change it,
    validated again; `sabotsep schema` prints its JSON Schema."""

    meta: Meta = Field(description="Name, description and source of the case.")
    projectile: Projectile = Field(
        description="The rod: launch velocity and radius, and its body data for asymmetric discard."
    )
    freestream: Freestream = Field(
        description="The range air: pressure and density or temperature."
    )
    petal: Petal = Field(
        description="One petal's geometry, mass properties and side faces (all petals alike)."
    )
    initial: Initial = Field(
        default_factory=Initial,
        description="Initial rates and, for asymmetric discard, per-petal release.",
    )
    solver: Solver = Field(
        default_factory=Solver,
        description="The integrator and its tolerances, step limits and run length.",
    )
    models: Models = Field(
        default_factory=Models, description="The preset and the model choices written over it."
    )
    simulation: Simulation = Field(
        default_factory=Simulation, description="Symmetric or asymmetric discard."
    )
    legacy: dict[str, Any] | None = Field(
        default=None,
        description=(
            "A legacy deck's raw tokens, carried for the deck round trip (docs/deck.md); read by "
            "no model."
        ),
    )

    @model_validator(mode="after")
    def _across_sections(self) -> Case:
        rod = to_si(self.projectile.rod_radius, "length")
        inner = to_si(self.petal.scoop_radii[0], "length")
        if inner < rod * (1 - 1e-9):
            raise FieldError(
                ("petal", "scoop_radii", 0),
                f"the inner scoop radius {display_quantity(self.petal.scoop_radii[0])} lies "
                f"inside the rod (rod_radius {display_quantity(self.projectile.rod_radius)})",
            )
        if self.simulation.discard == "asymmetric":
            for name in ROD_FIELDS:
                if getattr(self.projectile, name) is None:
                    raise FieldError(
                        ("projectile", name),
                        "required for simulation.discard = 'asymmetric' (the rod is a body)",
                    )
        n = self.petal.petal_count()
        for name in ("release_delay", "pitch_rates"):
            values = getattr(self.initial, name)
            if values is None:
                continue
            if self.simulation.discard != "asymmetric":
                raise FieldError(
                    ("initial", name),
                    "per-petal lists need simulation.discard = 'asymmetric', "
                    f"got '{self.simulation.discard}'",
                )
            if len(values) != n:
                raise FieldError(
                    ("initial", name), f"expected one value per petal ({n}), got {len(values)}"
                )
        return self

    # ---- construction

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], origin: str = "") -> Case:
        """Validate a parsed TOML document; errors become one CaseError."""
        bad = non_finite(data)
        if bad:
            raise CaseError([(p, f"expected a finite number, got {v!r}") for p, v in bad], origin)
        try:
            return cls.model_validate(data)
        except ValidationError as err:
            raise _case_error(err, origin) from None

    @classmethod
    def from_toml(cls, text: str, origin: str = "") -> Case:
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise CaseError([("", f"not valid TOML: {err}")], origin) from None
        return cls.from_dict(data, origin)

    # ---- views

    def to_dict(self) -> dict[str, Any]:
        """The case as TOML-ready data: unit strings, unset options left out."""
        return self.model_dump(mode="json", exclude_none=True)

    def to_toml(self) -> str:
        return tomli_w.dumps(self.to_dict())

    def resolved(self) -> Case:
        """Every derived setting explicit. The models stay the preset and the
        explicit choices: the core expands the preset at run time, so a
        resolved case can still change its preset (see `show_toml`)."""
        if _RESOLVED.get(id(self)) is self:  # resolving again gives an equal case
            return self
        return self.resolved_case

    @functools.cached_property
    def resolved_case(self) -> Case:
        """`resolved()`, kept: a case is immutable, so it is resolved once."""
        data = self.to_dict()
        petal = data["petal"]
        petal.setdefault("count", self.petal.petal_count())
        half_angle = Value(math.degrees(self.petal.half_angle_si()), "deg")
        petal.setdefault("half_angle", format_quantity(half_angle))
        out = Case.from_dict(data, self.meta.name)
        _RESOLVED[id(out)] = out
        return out

    def run_choices(self) -> dict[str, Any]:
        """Every model and solver choice this case runs with, as the core
        resolves them: {"preset", "models": {...}, "attitude", "method", ...}."""
        return _core.run_choices(self.to_core_json())

    def petal_geometry(self) -> dict[str, Any]:
        """The petal as the core builds it, in SI about O: profile, front
        outline, surfaces, cg, pivot, and the mass properties and side faces
        the run uses with their sources ("given" or "computed")."""
        return self._petal_geometry

    @functools.cached_property
    def _petal_geometry(self) -> dict[str, Any]:
        return _core.petal_outline(self.to_core_json())

    def computed_notes(self) -> list[str]:
        """What the core computes for this petal, one line each, in SI: the
        mass properties (mass_properties = "computed") and the side faces
        (none given). Shown by `sabotsep show` and the run printout."""
        geometry = self.petal_geometry()
        lines = []
        mass = geometry["mass_properties"]
        if mass["source"] == "computed":
            density = display_quantity(self.petal.density) if self.petal.density else "?"
            lines.append(f"mass properties computed from the profile at density {density}:")
            units = {"mass": "kg", "cg_radius": "m", "cg_axial": "m"}
            lines += [
                f"  {key} = {mass[key]:.6g} {units.get(key, 'kg*m**2')}"
                for key in GIVEN_MASS_FIELDS
            ]
        if geometry["side_faces_source"] == "computed":
            lines.append("side faces computed from the profile (none given; docs/model.md §5.5.1):")
            lines += [
                f"  A{i + 1}: area {f['area']:.6g} m**2, axial {f['axial']:.6g} m, "
                f"radial {f['radial']:.6g} m"
                for i, f in enumerate(geometry["side_faces"])
            ]
        return lines

    def show_toml(self) -> str:
        """The resolved case as TOML, the values its preset supplies stated
        as comments under [models] and [solver] (they follow the preset), and
        what the core computes for the petal as comments under [petal]."""
        text = self.resolved().to_toml()
        notes = self.computed_notes()
        if notes:
            comment = "\n".join(f"# {line}" for line in notes)
            text = text.replace("[petal]\n", f"[petal]\n{comment}\n", 1)
        preset = presets()[self.models.preset]
        for section, explicit in (("models", self.models), ("solver", self.solver)):
            supplied = [
                f"# {key} = {tomli_w.dumps({'v': value})[4:].strip()}"
                for key, value in preset[section].items()
                if getattr(explicit, key) is None
            ]
            if supplied:
                note = f'# from preset "{self.models.preset}" (they follow models.preset):'
                header = f"[{section}]\n"
                text = text.replace(header, header + "\n".join([note, *supplied]) + "\n", 1)
        return text

    def with_overrides(self, overrides: Mapping[str, Any]) -> Case:
        """A new case with fields replaced by dotted path, re-validated:
        {"freestream.pressure": "430 torr", "petal.scoop_angles[1]": "150 deg"}."""
        data = self.to_dict()
        for path, value in overrides.items():
            try:
                _set_path(data, path, _override_value(value))
            except CaseError as err:
                raise CaseError(err.errors, self.meta.name) from None
        case = Case.from_dict(data, self.meta.name)
        warn_held_freestream(case.freestream, overrides)
        return case

    @functools.cached_property
    def core_problem(self) -> CaseProblem:
        """The SI problem of the resolved case (sabotsep.problem), built once."""
        return CaseProblem(self.resolved())

    def core_dict(self) -> dict[str, Any]:
        """The problem the core reads: SI floats, radians, snake_case (docs/case.md)."""
        return self.core_problem.problem()

    def core_models(self) -> dict[str, Any]:
        """The problem's model choices: the preset and the explicit choices (the
        core expands the preset, and sets the attitude form when it is unset)."""
        return self.models.model_dump(exclude_none=True)

    def to_core_json(self) -> str:
        """The problem as the core's JSON (checked for non-finite numbers when built)."""
        return self.core_problem.problem_json()

    # ---- notebook display (sabotsep.display)

    def __repr__(self) -> str:
        from sabotsep.display import case_repr

        return case_repr(self)

    def _repr_html_(self) -> str:
        from sabotsep.display import case_rows, html_table

        return html_table(repr(self), case_rows(self))

    def info(self) -> None:
        """Print the case's main choices: freestream, petals, discard, models, solver."""
        from sabotsep.display import case_rows, text_table

        print(text_table(repr(self), case_rows(self)))


def _describe_fields(model: type[BaseModel]) -> None:
    """Append each field's description to the section's docstring, so that
    `help(Petal)` lists what every field is (the descriptions' one home is
    the field)."""
    summary = inspect.cleandoc(model.__doc__ or model.__name__)
    lines = [f"    {name}: {field.description}" for name, field in model.model_fields.items()]
    model.__doc__ = f"{summary}\n\nFields:\n" + "\n".join(lines)
    # The schema keeps the summary: its fields carry their own descriptions.
    model.model_config["json_schema_extra"] = {"description": summary}


for _model in (Meta, Projectile, Freestream, SideFace, Petal, Initial, Solver, Models, Simulation):
    _describe_fields(_model)
_describe_fields(Case)


# Cases that are the result of `resolved()` (by id, held weakly): resolving
# one again gives an equal case, so it is not validated again.
_RESOLVED: weakref.WeakValueDictionary[int, Case] = weakref.WeakValueDictionary()


# ---------------------------------------------------------------- loading cases

CASES_PACKAGE = "sabotsep"
CASES_DIR = "cases"


@functools.cache
def _builtin_dir() -> Any:
    return resources.files(CASES_PACKAGE) / CASES_DIR


def builtin_names() -> list[str]:
    return sorted(
        entry.name.removesuffix(".toml")
        for entry in _builtin_dir().iterdir()
        if entry.name.endswith(".toml")
    )


def list_cases() -> list[tuple[str, str]]:
    """The built-in cases: (name, one-line description)."""
    out = []
    for name in builtin_names():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", CaseWarning)
            case = load_case(name)
        out.append((name, case.meta.description.strip().splitlines()[0]))
    return out


def load_case(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None) -> Case:
    """A built-in case by name (`hvp_009`) or a case file by path, with
    `overrides` (dotted path -> value, as `with_overrides`) applied to the
    file's data before it is validated, so that they can repair it. A case
    is immutable: the same file loads to the same, shared `Case`."""
    text_name = str(name_or_path)
    path = Path(text_name)
    if path.suffix == ".toml" or path.exists():
        try:
            stat = path.stat()
        except OSError as err:
            raise CaseError([("", f"cannot read {text_name!r}: {err.strerror}")]) from None
        key: tuple[Any, ...] = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
        source: tuple[Any, str] = (lambda: _read_text(path, text_name), path.name)
    else:
        entry = _builtin_dir() / f"{text_name}.toml"
        if not entry.is_file():
            known = ", ".join(builtin_names())
            raise CaseError(
                [("", f"unknown case {text_name!r}: not a .toml file and not a built-in ({known})")]
            )
        key = ("builtin", text_name)
        source = (lambda: entry.read_text(encoding="utf-8"), text_name)
    if overrides:
        return _validated(*source, overrides)
    if key not in _LOADED:
        if len(_LOADED) >= _LOADED_MAX:
            _LOADED.pop(next(iter(_LOADED)))
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            case = _validated(*source, {})
        _LOADED[key] = (case, [(w.message, w.category) for w in caught])
    case, said = _LOADED[key]
    for message, category in said:  # each load warns as the first did
        warnings.warn(message, category, stacklevel=2)
    return case


_LOADED: dict[tuple[Any, ...], tuple[Case, list[tuple[Any, Any]]]] = {}
_LOADED_MAX = 64


def _read_text(path: Path, shown: str) -> str:
    """The file's text (a BOM accepted; bad bytes or a read error named, sabotsep.files)."""
    try:
        return read_text(path)
    except InputFileError as err:
        raise CaseError([("", str(err))], shown) from None


def _validated(read: Any, origin: str, overrides: Mapping[str, Any]) -> Case:
    text = read()
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise CaseError([("", f"not valid TOML: {err}")], origin) from None
    for field, value in overrides.items():
        try:
            _set_path(data, field, _override_value(value))
        except CaseError as err:
            raise CaseError(err.errors, origin) from None
    case = Case.from_dict(data, origin)
    warn_held_freestream(case.freestream, overrides)
    return case


# -------------------------------------------------------------------- overrides

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


def _parse_path(path: str) -> list[str | int]:
    parts: list[str | int] = []
    for segment in path.split("."):
        match = _SEGMENT.match(segment.strip())
        if match is None:
            raise CaseError([(path, "not a field path like 'section.field' or 'a.b[1]'")])
        parts.append(match.group(1))
        parts.extend(int(i) for i in re.findall(r"\[(\d+)\]", match.group(2)))
    return parts


def _override_value(value: Any) -> Any:
    """A string is read as a TOML value if it is one (1e-6, true, [..]), else kept as text."""
    if not isinstance(value, str):
        return value
    try:
        return tomllib.loads(f"v = {value}")["v"]
    except tomllib.TOMLDecodeError:
        return value


def _nested_model(annotation: Any) -> type[BaseModel] | None:
    """The section model a field holds directly or in a list, if any."""
    candidates = [annotation, *typing.get_args(annotation)]
    for candidate in candidates:
        if isinstance(candidate, type) and issubclass(candidate, BaseModel):
            return candidate
        for inner in typing.get_args(candidate):
            if isinstance(inner, type) and issubclass(inner, BaseModel):
                return inner
    return None


# Setting one of a pair that excludes the other replaces the other.
EXCLUSIVE_FIELDS = {
    ("freestream", "density"): ("freestream", "temperature"),
    ("freestream", "temperature"): ("freestream", "density"),
    ("solver", "end_time"): ("solver", "end_distance"),
    ("solver", "end_distance"): ("solver", "end_time"),
}


def _set_path(data: dict[str, Any], path: str, value: Any) -> None:
    parts = _parse_path(path)
    other = EXCLUSIVE_FIELDS.get(tuple(parts))  # type: ignore[arg-type]
    if other is not None:
        data.get(other[0], {}).pop(other[1], None)
    if parts == ["petal", "mass_properties"] and value == "computed":
        for name in GIVEN_MASS_FIELDS:  # computed replaces the given values
            data.get("petal", {}).pop(name, None)
    model: type[BaseModel] | None = Case
    node: Any = data
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        shown = _format_path(parts[: depth + 1])
        if isinstance(part, int):
            if not isinstance(node, list):
                raise CaseError([(path, f"{_format_path(parts[:depth])} is not a list")])
            if part >= len(node):
                raise CaseError([(path, f"index out of range: {shown} (the list has {len(node)})")])
            if last:
                node[part] = value
            else:
                node = node[part]
            continue
        if model is None or part not in model.model_fields or not isinstance(node, dict):
            allowed = ", ".join(model.model_fields) if model is not None else "none"
            raise CaseError([(path, f"unknown field {shown!r} (known here: {allowed})")])
        if last:
            node[part] = value
            return
        model = _nested_model(model.model_fields[part].annotation)
        node = node.setdefault(part, {} if model is not None else None)


# ---------------------------------------------------------- pydantic → CaseError


def _format_path(loc: list[Any] | tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _allowed_fields(loc: list[Any]) -> list[str]:
    model: type[BaseModel] | None = Case
    for part in loc:
        if model is None:
            return []
        if isinstance(part, int):
            continue
        field = model.model_fields.get(part)
        model = None if field is None else _nested_model(field.annotation)
    return list(model.model_fields) if model is not None else []


def _case_error(err: ValidationError, origin: str) -> CaseError:
    entries = []
    for item in err.errors():
        loc = list(item["loc"])
        cause = item.get("ctx", {}).get("error")
        kind = item["type"]
        if isinstance(cause, FieldError):
            loc += list(cause.subpath)
            message = str(cause)
        elif isinstance(cause, UnitError | ValueError):
            message = str(cause)
        elif kind == "missing":
            message = "missing required field"
        elif kind == "extra_forbidden":
            allowed = ", ".join(_allowed_fields(loc[:-1]))
            message = f"unknown field (got {item['input']!r}; known here: {allowed})"
        elif kind == "literal_error":
            message = f"expected {item['ctx']['expected']}, got {item['input']!r}"
        else:
            text = item["msg"]
            message = f"{text[0].lower()}{text[1:]}, got {item['input']!r}"
        entries.append((_format_path(loc), message))
    return CaseError(entries, origin)
