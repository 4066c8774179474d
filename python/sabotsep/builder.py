"""`sabotsep new`: build a case by answering questions (paper Appendix F).

The questions come in the order an engineer thinks about a sabot: projectile
and range conditions, petals and their front scoop, lengths and the base,
mass properties, contact data, side faces, the code's preset and the run
length. Each shows the kind of unit it expects and accepts any unit pint
knows; Enter takes the default (from `--from`, else hvp_009). An answer is
checked by the case layer at once, and re-asked with the case's own message.
"""

from __future__ import annotations

import copy
import sys
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sabotsep.case import (
    GIVEN_MASS_FIELDS,
    MAX_SCOOP_SEGMENTS,
    Case,
    CaseError,
    CaseWarning,
    load_case,
)
from sabotsep.files import check_target, write_text
from sabotsep.units import KINDS, UnitError, parse_quantity

EXIT_OK, EXIT_CANCELLED = 0, 2


class Answer(ValueError):
    """An answer that cannot be used; the message says why."""


@dataclass(frozen=True)
class Question:
    path: tuple[str | int, ...]  # where the answer goes in the case data
    text: str
    kind: str  # a unit kind of sabotsep.units.KINDS, or "int", "number", "choice", "text"
    choices: tuple[str, ...] = ()


def _dotted(path: tuple[str | int, ...]) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


def _get(data: dict[str, Any], path: tuple[str | int, ...]) -> Any:
    node: Any = data
    for part in path:
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            return None
    return node


def _set(data: dict[str, Any], path: tuple[str | int, ...], value: Any) -> None:
    node: Any = data
    for part in path[:-1]:
        node = node.setdefault(part, {}) if isinstance(part, str) else node[part]
    node[path[-1]] = value


def _resize(data: dict[str, Any], path: tuple[str, ...], n: int, extend: Callable) -> None:
    """Make the list at `path` n long, keeping entries and extending with extend(list)."""
    values = list(_get(data, path) or [])
    del values[n:]
    while len(values) < n:
        values.append(extend(values))
    _set(data, path, values)


def _next_radius(radii: list[Any]) -> str:
    # A placeholder just outside the last radius, so the case stays valid until asked.
    last = parse_quantity(radii[-1], "length") if radii else parse_quantity("1 mm", "length")
    return f"{float(last.to('mm').magnitude) + 1.0!r} mm"


def _parse(question: Question, text: str) -> Any:
    """An answer as the case file holds it (unit string, number or name)."""
    if question.kind == "text":
        if not text:
            raise Answer("expected a name")
        return text
    if question.kind == "choice":
        if text not in question.choices:
            raise Answer(f"expected one of {', '.join(question.choices)}, got {text!r}")
        return text
    if question.kind in ("int", "number"):
        try:
            return int(text) if question.kind == "int" else float(text)
        except ValueError:
            raise Answer(f"expected a plain {question.kind} without unit, got {text!r}") from None
    try:
        parse_quantity(text, question.kind)
    except UnitError as err:
        raise Answer(str(err)) from None
    return text


def _shows(value: Any) -> str:
    return "" if value is None else str(value)


class Builder:
    """Asks the questions against a starting case's data, validating as it goes."""

    def __init__(self, start: Case, ask: Callable[[str], str], say: Callable[[str], None]):
        self.data = copy.deepcopy(start.to_dict())
        self.data.pop("legacy", None)  # a new case carries no deck tokens
        self.start_count = start.petal.petal_count()
        self.ask, self.say = ask, say

    def question(self, q: Question, default: Any = None) -> Any:
        """Ask until the answer parses and the case accepts it at q.path."""
        default = _get(self.data, q.path) if default is None else default
        unit = "" if q.kind in ("int", "number", "choice", "text") else q.kind
        hint = f" [{unit}, e.g. {KINDS[unit].si}]" if unit else ""
        if q.choices:
            hint = f" [{' | '.join(q.choices)}]"
        while True:
            shown = f" ({_shows(default)})" if default is not None else ""
            text = self.ask(f"{q.text}{hint}{shown}: ").strip()
            if not text:
                if default is None:
                    self.say("  an answer is needed here")
                    continue
                text = str(default)
            try:
                value = _parse(q, text)
                if len(q.path) > 0 and q.path[0] != "_":
                    self._accept(q.path, value)
                return value
            except Answer as err:
                self.say(f"  {err}; try again")

    def _accept(self, path: tuple[str | int, ...], value: Any) -> None:
        trial = copy.deepcopy(self.data)
        _set(trial, path, value)
        errors = self.errors_at(trial, path)
        if errors:
            raise Answer("; ".join(errors))
        self.data = trial

    @staticmethod
    def errors_at(data: dict[str, Any], path: tuple[str | int, ...]) -> list[str]:
        """The case layer's messages about `path` (or inside it) for this data."""
        where = _dotted(path)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", CaseWarning)
                Case.from_dict(data)
        except CaseError as err:
            return [
                message
                for p, message in err.errors
                if p == where or p.startswith(where + ".") or p.startswith(where + "[")
            ]
        return []

    def run(self) -> Case:
        q = self.question
        q(Question(("meta", "name"), "Case name", "text"))
        self.say("-- projectile and range conditions")
        q(Question(("projectile", "velocity"), "Projectile velocity V", "velocity"))
        q(Question(("projectile", "rod_radius"), "Rod radius", "length"))
        fs = self.data["freestream"]
        q(Question(("freestream", "pressure"), "Range static pressure", "pressure"))
        if "temperature" in fs:
            q(Question(("freestream", "temperature"), "Range temperature", "temperature"))
        else:
            q(Question(("freestream", "density"), "Range air density", "density"))
        q(Question(("freestream", "gamma"), "Ratio of specific heats gamma", "number"))
        if "speed_of_sound" in fs:
            q(Question(("freestream", "speed_of_sound"), "Range speed of sound", "velocity"))
        self.say("-- petals and front scoop")
        self._petal_count()
        self._scoop()
        self.say("-- lengths and base")
        q(Question(("petal", "base_angle"), "Base-cone angle THETB", "angle"))
        q(Question(("petal", "underside_length"), "Underside length", "length"))
        q(Question(("petal", "outer_length"), "Outer-surface length", "length"))
        self._mass_properties()
        self.say("-- contact with the rod")
        q(Question(("petal", "pivot_offset"), "Pivot offset XOFF", "length"))
        q(Question(("petal", "zsep"), "Separation distance ZSEP", "length"))
        q(Question(("petal", "spin"), "Spin SPIN", "angular velocity"))
        self._side_faces()
        self.say("-- code and run")
        q(Question(("models", "preset"), "Models preset", "choice", ("modified", "original")))
        q(Question(("solver", "end_time"), "End time", "time"))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", CaseWarning)
            return Case.from_dict(self.data, self.data["meta"]["name"])

    def _petal_count(self) -> None:
        petal = self.data["petal"]
        petal.pop("half_angle", None)  # the count fixes φo = π / n
        petal["count"] = self.start_count
        self.question(Question(("petal", "count"), "Number of petals", "int"))

    def _scoop(self) -> None:
        n_start = len(self.data["petal"]["scoop_angles"])
        limit = f"1 to {MAX_SCOOP_SEGMENTS}"
        while True:
            n = self.question(Question(("_",), f"Front-scoop segments ({limit})", "int"), n_start)
            if 1 <= n <= MAX_SCOOP_SEGMENTS:
                break
            self.say(f"  expected {limit} scoop segments, got {n}; try again")
        _resize(self.data, ("petal", "scoop_angles"), n, lambda a: a[-1] if a else "90 deg")
        _resize(self.data, ("petal", "scoop_radii"), n + 1, _next_radius)
        for i in range(n):
            text = f"Scoop angle {i + 1} (normal from radial, inner to outer)"
            self.question(Question(("petal", "scoop_angles", i), text, "angle"))
        for i in range(n + 1):
            text = f"Scoop radius R{i + 1} (inner to outer)"
            self.question(Question(("petal", "scoop_radii", i), text, "length"))

    def _mass_properties(self) -> None:
        self.say("-- mass properties")
        petal = self.data["petal"]
        petal.setdefault("mass_properties", "given")
        choice = Question(
            ("petal", "mass_properties"), "Mass properties", "choice", ("given", "computed")
        )
        if self.question(choice) == "computed":
            q = Question(("petal", "density"), "Material density", "density")
            self.question(q, petal.get("density", "2700 kg/m**3"))
            for name in GIVEN_MASS_FIELDS:  # computed by the core; given ones are refused
                petal.pop(name, None)
            return
        for name, text, kind in (
            ("mass", "Petal mass EM", "mass"),
            ("cg_radius", "Radial position of the cg EBAR", "length"),
            ("cg_axial", "Axial position of the cg from O (negative aft)", "length"),
            ("ixx", "Moment of inertia Ixx", "moment of inertia"),
            ("iyy", "Moment of inertia Iyy", "moment of inertia"),
            ("izz", "Moment of inertia Izz", "moment of inertia"),
            ("iyz", "Product of inertia Iyz", "moment of inertia"),
        ):
            self.question(Question(("petal", name), text, kind))

    def _side_faces(self) -> None:
        self.say("-- side faces A1..An")
        petal = self.data["petal"]
        faces = petal.setdefault("side_faces", [])
        count = Question(("_",), "Number of side faces", "int")
        while True:
            n = self.question(count, len(faces))
            if n < 0:
                self.say(f"  expected 0 or more side faces, got {n}; try again")
                continue
            trial = copy.deepcopy(self.data)
            template = (
                faces[-1] if faces else {"area": "1 mm**2", "axial": "0 mm", "radial": "0 mm"}
            )
            _resize(
                trial, ("petal", "side_faces"), n, lambda f, t=template: dict(f[-1] if f else t)
            )
            errors = self.errors_at(trial, ("petal", "side_faces"))
            if n == 0 and errors:
                self.say(f"  {'; '.join(errors)}; try again")
                continue
            self.data = trial
            break
        for i in range(n):
            for name, text, kind in (
                ("area", f"Side face A{i + 1}: area", "area"),
                ("axial", f"Side face A{i + 1}: centroid, axial", "length"),
                ("radial", f"Side face A{i + 1}: centroid, radial", "length"),
            ):
                self.question(Question(("petal", "side_faces", i, name), text, kind))


def run_builder(output: Path, start: str = "hvp_009", force: bool = False) -> int:
    """The `sabotsep new` command: ask, validate, write the case file. An
    existing output file is replaced only when forced or confirmed."""
    check_target(output)  # refuses a folder, a device, a fifo
    if output.exists() and not force and not _confirm_overwrite(output):
        print(f"sabotsep: {output} exists; nothing written (--force replaces it)", file=sys.stderr)
        return EXIT_CANCELLED
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", CaseWarning)
            start_case = load_case(start)
    except CaseError as err:
        print(f"sabotsep: error: {err}", file=sys.stderr)
        return EXIT_CANCELLED
    print(f"New case from {start_case.meta.name}: Enter takes the value in parentheses.")
    print("Give dimensional values with a unit, e.g. '10.7 mm' or '2600 m/s'.")
    builder = Builder(start_case, input, print)
    try:
        case = builder.run()
    except (EOFError, KeyboardInterrupt):
        print("\nsabotsep: cancelled, nothing written", file=sys.stderr)
        return EXIT_CANCELLED
    except CaseError as err:  # answers that only fail together
        print(f"sabotsep: error: {err}; nothing written", file=sys.stderr)
        return EXIT_CANCELLED
    write_text(output, case.to_toml())
    print(f"case {case.meta.name} written to {output}")
    return EXIT_OK


def _confirm_overwrite(output: Path) -> bool:
    """Ask on a terminal; elsewhere (a pipe, a script) the answer is no."""
    if not sys.stdin.isatty():
        return False
    try:
        answer = input(f"{output} exists: replace it? [y/N] ")
    except (EOFError, KeyboardInterrupt):
        return False
    return answer.strip().lower() in ("y", "yes")
