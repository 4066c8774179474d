"""Measured petal displacements: a CSV file with units in its header.

Columns (header ``name [unit]``; any pint-parsable unit; order free):
``shot``, ``station`` (labels), ``x`` (downrange distance, required),
``dr`` and ``dr_unc`` (radial displacement and its 1σ uncertainty),
``alpha`` and ``alpha_unc`` (angular displacement and its 1σ uncertainty),
``source`` (e.g. ``xray``, ``witness_plate``). At least one of ``dr`` and
``alpha`` is needed; an empty cell is a missing value. Lines starting with
``#`` are comments; a comment before the header containing the word
``SYNTHETIC`` marks the file's data as synthetic (figures then say so).
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pint

from sabotsep.files import InputFileError, read_text, replacing
from sabotsep.units import ANGLE_UNIT_WORDS, ureg

# column -> (kind of unit, SI unit it is stored in)
QUANTITIES = {
    "x": ("length", "m"),
    "dr": ("length", "m"),
    "dr_unc": ("length", "m"),
    "alpha": ("angle", "deg"),
    "alpha_unc": ("angle", "deg"),
}
LABELS = ("shot", "station", "source")
HEADER = re.compile(r"^\s*([A-Za-z_]+)\s*(?:\[(.*)\])?\s*$")
SYNTHETIC = re.compile(r"#.*\bSYNTHETIC\b")


class MeasurementError(ValueError):
    """A measurement file that cannot be read: names the line, column and value."""


@dataclass
class Measurements:
    """One row per measured station: shot, station, source, x_m, dr_m,
    dr_unc_m, alpha_deg, alpha_unc_deg (NaN where not measured)."""

    frame: pd.DataFrame
    path: str = ""
    synthetic: bool = False  # a comment before the header says SYNTHETIC

    @property
    def has_radial(self) -> bool:
        return bool(self.frame["dr_m"].notna().any())

    @property
    def has_angular(self) -> bool:
        return bool(self.frame["alpha_deg"].notna().any())


def _unit_factor(name: str, unit: str | None, where: str) -> float:
    kind, si = QUANTITIES[name]
    if unit is None or not unit.strip():
        raise MeasurementError(
            f"{where}: column {name!r} needs a unit in brackets, e.g. {name} [{si}]"
        )
    try:
        quantity = ureg.Quantity(1.0, unit.strip())
        # pint treats angles as dimensionless: ask for an angle unit by name.
        if kind == "angle" and not any(w in str(quantity.units) for w in ANGLE_UNIT_WORDS):
            raise ValueError("not an angle unit")
        factor = quantity.to(si).magnitude
    except (pint.UndefinedUnitError, pint.DimensionalityError, AttributeError, ValueError) as e:
        raise MeasurementError(
            f"{where}: column {name!r} has unit {unit!r}, "
            f"expected {'an' if kind[0] in 'aeiou' else 'a'} {kind} unit ({e})"
        ) from None
    return float(factor)


def load_measurements(path: str | Path) -> Measurements:
    """Read and check a measurement file (see the module docstring)."""
    path = Path(path)
    try:
        text = read_text(path)
    except InputFileError as e:
        raise MeasurementError(str(e)) from None
    lines = [(i + 1, line) for i, line in enumerate(text.splitlines())]
    lines = [(n, line) for n, line in lines if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise MeasurementError(f"{path}: no header line")
    header_no, header = lines[0]
    synthetic = any(SYNTHETIC.match(line.strip()) for line in text.splitlines()[: header_no - 1])
    cells = next(csv.reader([header]))
    columns: list[tuple[str, float | None]] = []
    for cell in cells:
        where = f"{path}, line {header_no}"
        m = HEADER.match(cell)
        if m is None:
            raise MeasurementError(
                f"{where}: cannot read column header {cell!r}: expected 'name [unit]'"
            )
        name, unit = m.group(1), m.group(2)
        if name in QUANTITIES:
            columns.append((name, _unit_factor(name, unit, where)))
        elif name in LABELS:
            columns.append((name, None))
        else:
            known = ", ".join((*QUANTITIES, *LABELS))
            raise MeasurementError(f"{where}: unknown column {name!r}: expected one of {known}")
    names = [c[0] for c in columns]
    for k, name in enumerate(names):
        if name in names[:k]:
            raise MeasurementError(
                f"{path}, line {header_no}: column {name!r} appears twice "
                f"(columns {names.index(name) + 1} and {k + 1})"
            )
    if "x" not in names:
        raise MeasurementError(f"{path}, line {header_no}: a column 'x [unit]' is required")
    if "dr" not in names and "alpha" not in names:
        raise MeasurementError(f"{path}, line {header_no}: need a 'dr' or an 'alpha' column")
    rows: dict[str, list] = {n: [] for n in (*QUANTITIES, *LABELS)}
    for n, line in lines[1:]:
        values = next(csv.reader([line]))
        if len(values) != len(columns):
            raise MeasurementError(
                f"{path}, line {n}: {len(values)} values, expected {len(columns)} "
                f"({', '.join(names)})"
            )
        seen = set()
        for (name, factor), raw in zip(columns, values, strict=True):
            seen.add(name)
            raw = raw.strip()
            if factor is None:
                rows[name].append(raw)
                continue
            if raw == "":
                value = math.nan
            else:
                try:
                    value = float(raw) * factor
                except ValueError:
                    raise MeasurementError(
                        f"{path}, line {n}, column {name!r}: value {raw!r} is not a number"
                    ) from None
                if not math.isfinite(value):
                    raise MeasurementError(
                        f"{path}, line {n}, column {name!r}: value {raw!r} is not finite"
                    )
                if name.endswith("_unc") and value <= 0.0:
                    raise MeasurementError(
                        f"{path}, line {n}, column {name!r}: uncertainty {raw!r} must be positive"
                    )
            rows[name].append(value)
        if math.isnan(rows["x"][-1]) or rows["x"][-1] < 0.0:
            raise MeasurementError(
                f"{path}, line {n}, column 'x': value {values[names.index('x')]!r}: "
                "expected a downrange distance ≥ 0"
            )
        for name in QUANTITIES:
            if name not in seen:
                rows[name].append(math.nan)
        for name in LABELS:
            if name not in seen:
                rows[name].append("")
        for value_col in ("dr", "alpha"):
            has_value = not math.isnan(rows[value_col][-1])
            if (
                has_value
                and f"{value_col}_unc" in seen
                and math.isnan(rows[f"{value_col}_unc"][-1])
            ):
                raise MeasurementError(
                    f"{path}, line {n}, column '{value_col}_unc': "
                    f"a measured {value_col} needs its uncertainty"
                )
    if not rows["x"]:
        raise MeasurementError(f"{path}: no data rows after the header")
    frame = pd.DataFrame(
        {
            "shot": rows["shot"],
            "station": rows["station"],
            "source": rows["source"],
            "x_m": np.asarray(rows["x"], float),
            "dr_m": np.asarray(rows["dr"], float),
            "dr_unc_m": np.asarray(rows["dr_unc"], float),
            "alpha_deg": np.asarray(rows["alpha"], float),
            "alpha_unc_deg": np.asarray(rows["alpha_unc"], float),
        }
    )
    return Measurements(frame=frame, path=str(path), synthetic=synthetic)


def write_measurements(frame: pd.DataFrame, path: Path, comments: list[str] | None = None) -> None:
    """Write a frame with the columns of `Measurements.frame` in the file format (mm, deg)."""
    out = pd.DataFrame(
        {
            "shot": frame["shot"],
            "station": frame["station"],
            "x [m]": frame["x_m"],
            "dr [mm]": frame["dr_m"] * 1e3,
            "dr_unc [mm]": frame["dr_unc_m"] * 1e3,
            "alpha [deg]": frame["alpha_deg"],
            "alpha_unc [deg]": frame["alpha_unc_deg"],
            "source": frame["source"],
        }
    )
    with replacing(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as f:
        for c in comments or []:
            f.write(f"# {c}\n")
        out.to_csv(f, index=False, float_format="%.6g")
