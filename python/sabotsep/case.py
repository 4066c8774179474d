"""The case file: schema, loading, validation, overrides, presets, core JSON.

A case is TOML with an explicit unit on every dimensional value (docs/case.md).
Each section is a pydantic model; every validation error becomes one
`CaseError` entry naming the field path, the value and what was expected.
"""

from __future__ import annotations

import functools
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
    field_validator,
    model_validator,
)

from sabotsep import _core
from sabotsep.files import InputFileError, read_text
from sabotsep.problem import (
    CaseProblem,
    QuantityKind,
    perfect_gas_density,
    perfect_gas_sound_speed,
)
from sabotsep.units import (
    Quantity,
    UnitError,
    display_quantity,
    format_quantity,
    parse_quantity,
    pint,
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


def _quantity(kind: str, check: str = "any") -> Any:
    """An annotated pint quantity of `kind`; check is 'any', 'positive' or 'nonnegative'."""

    def in_range(q: pint.Quantity) -> pint.Quantity:
        si = to_si(q, kind)
        if check == "positive" and not si > 0:
            raise ValueError(f"expected a positive {kind}, got '{display_quantity(q)}'")
        if check == "nonnegative" and not si >= 0:
            raise ValueError(f"expected a non-negative {kind}, got '{display_quantity(q)}'")
        return q

    return Annotated[
        pint.Quantity,
        BeforeValidator(lambda v: parse_quantity(v, kind)),
        AfterValidator(in_range),
        PlainSerializer(format_quantity, return_type=str),
        QuantityKind(kind, check),  # how sabotsep.problem converts and re-checks it
    ]


Length = _quantity("length")
PositiveLength = _quantity("length", "positive")
NonNegativeLength = _quantity("length", "nonnegative")
PositiveArea = _quantity("area", "positive")
PositiveTime = _quantity("time", "positive")
NonNegativeTime = _quantity("time", "nonnegative")
PositiveMass = _quantity("mass", "positive")
PositiveVelocity = _quantity("velocity", "positive")
PositivePressure = _quantity("pressure", "positive")
PositiveDensity = _quantity("density", "positive")
PositiveTemperature = _quantity("temperature", "positive")
Angle = _quantity("angle")
AngularVelocity = _quantity("angular velocity")
Inertia = _quantity("moment of inertia")
PositiveInertia = _quantity("moment of inertia", "positive")
PositiveGasConstant = _quantity("specific gas constant", "positive")


def _deg(q: pint.Quantity) -> float:
    return math.degrees(to_si(q, "angle"))


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True, frozen=True)


# ---------------------------------------------------------------------- sections

AIR_GAS_CONSTANT = "287.05 J/(kg*K)"  # dry air, model.md §1.1 (given in the brief)
SPEED_OF_SOUND_TOLERANCE = 0.01  # warn above 1 % between given and derived a


class Meta(_Section):
    name: str
    description: str = ""
    source: str = ""


ROD_FIELDS = ("rod_mass", "rod_inertia", "rod_axial_inertia")


class Projectile(_Section):
    velocity: PositiveVelocity
    rod_radius: PositiveLength
    # The rod as a rigid body, for asymmetric discard (docs/model.md §7.6).
    rod_mass: PositiveMass | None = None
    rod_inertia: PositiveInertia | None = None  # transverse, about the rod cg
    rod_axial_inertia: PositiveInertia | None = None
    petal_station: Length | None = None  # petals' origin O forward of the rod cg


class Freestream(_Section):
    pressure: PositivePressure
    density: PositiveDensity | None = None
    temperature: PositiveTemperature | None = None
    gas_constant: PositiveGasConstant = Field(
        default_factory=lambda: parse_quantity(AIR_GAS_CONSTANT, "specific gas constant")
    )
    gamma: float = Field(default=1.4, gt=1.0)
    speed_of_sound: PositiveVelocity | None = None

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
        return perfect_gas_density(
            self.pressure_si(), r_gas, to_si(self.temperature, "temperature")
        )

    def temperature_si(self) -> float:
        """T as given, or T = p / (ρ R)."""
        if self.temperature is not None:
            return to_si(self.temperature, "temperature")
        r_gas = to_si(self.gas_constant, "specific gas constant")
        return self.pressure_si() / (self.density_si() * r_gas)

    def derived_speed_of_sound_si(self) -> float:
        """a = sqrt(γ p / ρ) (perfect gas, §8.3)."""
        return perfect_gas_sound_speed(self.gamma, self.pressure_si(), self.density_si())

    def speed_of_sound_si(self) -> float:
        if self.speed_of_sound is not None:
            return to_si(self.speed_of_sound, "velocity")
        return self.derived_speed_of_sound_si()


class SideFace(_Section):
    """One flat side face of a petal: its area and its centroid (axial, radial)."""

    area: PositiveArea
    axial: Length
    radial: NonNegativeLength


MAX_SCOOP_SEGMENTS: int = _core.MAX_SCOOP_SEGMENTS  # the core's limit (geometry::petal)
PETAL_COUNT_TOLERANCE = 1e-6  # π/φo must be this close to an integer


class Petal(_Section):
    count: int | None = None
    half_angle: Angle | None = None
    scoop_angles: list[Angle]
    scoop_radii: list[PositiveLength]
    base_angle: Angle
    underside_length: PositiveLength
    outer_length: PositiveLength
    mass: PositiveMass
    cg_radius: PositiveLength
    cg_axial: Length
    ixx: PositiveInertia
    iyy: PositiveInertia
    izz: PositiveInertia
    iyz: Inertia
    pivot_offset: Length
    zsep: Length
    spin: AngularVelocity = Field(default_factory=lambda: Quantity(0.0, "rad/s"))
    side_faces: list[SideFace] = Field(default_factory=list)
    profile: list[tuple[NonNegativeLength, Length]] | None = None
    density: PositiveDensity | None = None
    mass_properties: Literal["given", "computed"] = "given"

    @field_validator("count", mode="before")
    @classmethod
    def _at_least_two(cls, value: Any) -> Any:
        if isinstance(value, int) and not isinstance(value, bool) and value < 2:
            raise ValueError(f"expected at least 2 petals, got {value}")
        return value

    @field_validator("scoop_angles", mode="after")
    @classmethod
    def _scoop_angles(cls, angles: list[pint.Quantity]) -> list[pint.Quantity]:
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
    def _radii_increase(cls, radii: list[pint.Quantity]) -> list[pint.Quantity]:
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
    def _half_angle(cls, angle: pint.Quantity | None) -> pint.Quantity | None:
        if angle is not None and not 0.0 < _deg(angle) <= 90.0:
            raise ValueError(
                f"expected a petal half-angle in (0, 90] deg, got '{display_quantity(angle)}'"
            )
        return angle

    @field_validator("base_angle", mode="after")
    @classmethod
    def _base_angle(cls, angle: pint.Quantity) -> pint.Quantity:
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
        iyy, izz, iyz = (to_si(q, "moment of inertia") for q in (self.iyy, self.izz, self.iyz))
        if not iyy * izz - iyz**2 > 0:
            raise FieldError(
                ("iyz",),
                f"the inertia tensor is not positive definite: Iyy Izz - Iyz² = "
                f"{iyy * izz - iyz**2:.6g} kg²m⁴, expected > 0",
            )
        self._warn_triangle_inequality()
        if self.mass_properties == "computed" and self.density is None:
            raise FieldError(("density",), "mass_properties = 'computed' needs the density")
        return self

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
    pitch_rate: AngularVelocity = Field(default_factory=lambda: Quantity(0.0, "rad/s"))
    release_delay: list[NonNegativeTime] | None = None
    pitch_rates: list[AngularVelocity] | None = None


# The core's built-in tables (sabotsep.integrate.tableaus()).
TABLEAU_NAMES = tuple(t.key for t in _core.builtin_tableaus())
DEFAULT_END_TIME = "2.25 ms"  # Table 1 deck line 4 (inferred)


# The core's model choices, {"models.newtonian": ["modified", "straight"], ...},
# and its presets: both have their one home in the core (its models.rs).
MODEL_CHOICES: dict[str, list[str]] = _core.model_choices()


def _choice(field: str) -> Any:
    """A name from the core's list for `field` (e.g. "models.newtonian")."""
    names = MODEL_CHOICES[field]

    def known(value: str) -> str:
        if value not in names:
            expected = ", ".join(repr(n) for n in names)
            raise ValueError(f"expected one of {expected}, got {value!r}")
        return value

    return Annotated[str, AfterValidator(known)]


def presets() -> dict[str, dict[str, dict[str, Any]]]:
    """The core's presets: each a complete model set and its integrator."""
    return _core.presets()  # type: ignore[no-any-return]


class Solver(_Section):
    method: str | None = None  # unset: the preset's
    controller: _choice("solver.controller") | None = None  # unset: the preset's
    propagate: _choice("solver.propagate") | None = None  # unset: the preset's
    rtol: float = Field(default=1e-5, gt=0.0)
    atol: float = Field(default=1e-8, gt=0.0)
    first_step: PositiveTime = Field(default_factory=lambda: Quantity(5e-5, "s"))
    # None: no cap, the tolerance alone sets the step (model.md §3.8).
    max_step: PositiveTime | None = None
    output_interval: PositiveTime = Field(default_factory=lambda: Quantity(1e-5, "s"))
    end_time: PositiveTime | None = None
    end_distance: PositiveLength | None = None
    max_steps: int = Field(default=100_000, ge=1)

    @field_validator("method", mode="after")
    @classmethod
    def _known_method(cls, method: str | None) -> str | None:
        user_file = method is not None and method.endswith((".json", ".toml"))
        if method is not None and method not in TABLEAU_NAMES and not user_file:
            raise ValueError(
                f"expected a tableau name ({', '.join(TABLEAU_NAMES)}) or a .json/.toml tableau "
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

    preset: _choice("models.preset") = "modified"
    scoop_geometry: _choice("models.scoop_geometry") | None = None
    detached_scoop: _choice("models.detached_scoop") | None = None
    newtonian: _choice("models.newtonian") | None = None
    side_faces: _choice("models.side_faces") | None = None
    pulse: _choice("models.pulse") | None = None
    pulse_factor: float | None = Field(default=None, ge=0.0)
    underside_factor: float | None = Field(default=None, ge=0.0)
    underside_choking: _choice("models.underside_choking") | None = None
    attached_corner: _choice("models.attached_corner") | None = None
    scoop_loading: _choice("models.scoop_loading") | None = None
    reference_pressure: _choice("models.reference_pressure") | None = None
    pulse_base: _choice("models.pulse_base") | None = None
    # unset, the attitude form follows the discard (the core's rule)
    attitude: _choice("models.attitude") | None = None
    # "analytic": paper §4's constant P0/P2 pressures in the interaction region (model.md §10.1)
    interaction: _choice("models.interaction") | None = None
    pivot: _choice("models.pivot") | None = None
    # how the petal is held on the rod (model.md §4.4)
    contact: _choice("models.contact") | None = None


class Simulation(_Section):
    discard: _choice("simulation.discard") = "symmetric"


# -------------------------------------------------------------------------- case


class Case(_Section):
    meta: Meta
    projectile: Projectile
    freestream: Freestream
    petal: Petal
    initial: Initial = Field(default_factory=Initial)
    solver: Solver = Field(default_factory=Solver)
    models: Models = Field(default_factory=Models)
    simulation: Simulation = Field(default_factory=Simulation)
    legacy: dict[str, Any] | None = None  # a legacy deck's raw tokens (docs/deck.md)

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
        if self.simulation.discard == "asymmetric" and self.models.attitude == "planar":
            raise FieldError(
                ("models", "attitude"),
                "'planar' holds a petal in its plane of symmetry, which asymmetric discard "
                "does not: expected 'quaternion' or 'euler313'",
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
        side_model = self.models.side_faces or presets()[self.models.preset]["models"]["side_faces"]
        if side_model == "actual" and not self.petal.side_faces:
            raise FieldError(
                ("petal", "side_faces"),
                "models.side_faces = 'actual' needs at least one side face, got none",
            )
        return self

    # ---- construction

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], origin: str = "") -> Case:
        """Validate a parsed TOML document; errors become one CaseError."""
        bad = _non_finite(data)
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
        half_angle = Quantity(math.degrees(self.petal.half_angle_si()), "deg")
        petal.setdefault("half_angle", format_quantity(half_angle))
        out = Case.from_dict(data, self.meta.name)
        _RESOLVED[id(out)] = out
        return out

    def run_choices(self) -> dict[str, Any]:
        """Every model and solver choice this case runs with, as the core
        resolves them: {"preset", "models": {...}, "attitude", "method", ...}."""
        return _core.run_choices(self.to_core_json())  # type: ignore[no-any-return]

    def show_toml(self) -> str:
        """The resolved case as TOML, the values its preset supplies stated
        as comments under [models] and [solver] (they follow the preset)."""
        text = self.resolved().to_toml()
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
        return Case.from_dict(data, self.meta.name)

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
        bad = _non_finite(self.core_dict())  # e.g. a huge value that overflows in SI units
        if bad:
            raise CaseError(
                [(p, f"is {v!r} in SI units: expected a finite number") for p, v in bad],
                self.meta.name,
            )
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


# Cases that are the result of `resolved()` (by id, held weakly): resolving
# one again gives an equal case, so it is not validated again.
_RESOLVED: weakref.WeakValueDictionary[int, Case] = weakref.WeakValueDictionary()


def _non_finite(data: Any, path: str = "") -> list[tuple[str, float]]:
    """(path, value) of every inf or nan number in nested dicts and lists."""
    if isinstance(data, float):
        return [] if math.isfinite(data) else [(path, data)]
    if isinstance(data, Mapping):
        return [bad for k, v in data.items() for bad in _non_finite(v, f"{path}.{k}".lstrip("."))]
    if isinstance(data, list | tuple):
        return [bad for i, v in enumerate(data) for bad in _non_finite(v, f"{path}[{i}]")]
    return []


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
        key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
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
    return Case.from_dict(data, origin)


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
