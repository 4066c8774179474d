"""The standing bad-input suite: the catalogue of tests/bad_inputs.py run
through the command in-process, then property-based tests (hypothesis) over
case fields, measurement files, decks and tableau files: never a traceback,
exit 2, the field named."""

from __future__ import annotations

import contextlib
import io
import math
import sys
import traceback
import warnings
from collections import Counter
from pathlib import Path

import pytest
from bad_inputs import Bad, catalogue
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sabotsep.case import CaseError, CaseWarning, load_case
from sabotsep.cli import main

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

CATALOGUE = catalogue()


def run_entry(entry: Bad, folder: Path) -> tuple[str, int | None, str]:
    """(outcome, exit code, message): clean, unclear, crash or silent."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, content in entry.files.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    argv = [a.replace("{dir}", str(folder)) for a in entry.argv]
    err, out = io.StringIO(), io.StringIO()
    code: int | None
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", CaseWarning)
            try:
                code = main(argv)
            except SystemExit as exit_:  # argparse
                code = exit_.code if isinstance(exit_.code, int) else 2
            except BaseException:  # noqa: BLE001 - any escape is a crash
                return "crash", None, traceback.format_exc()
    message = err.getvalue()
    if "Traceback" in message:
        return "crash", code, message
    if code == 0:
        return "silent", code, out.getvalue()[-300:]
    if code not in (1, 2):
        return "crash", code, message
    named = entry.needle.replace("{dir}", str(folder)).lower() in message.lower()
    return ("clean" if code == entry.exit and named else "unclear"), code, message


def test_the_catalogue_holds_at_least_250_inputs():
    assert len(CATALOGUE) >= 250
    assert len({e.id for e in CATALOGUE}) == len(CATALOGUE), "ids must be unique"


@pytest.mark.parametrize("entry", CATALOGUE, ids=[e.id for e in CATALOGUE])
def test_a_bad_input_is_refused_cleanly(entry, tmp_path):
    outcome, code, message = run_entry(entry, tmp_path)
    assert outcome == "clean", f"{outcome} (exit {code}): {message}"


def tally_catalogue() -> int:
    """Print the tally (and every entry not clean); 1 if any crash or silent."""
    import tempfile

    counts: Counter[str] = Counter()
    with tempfile.TemporaryDirectory() as tmp:
        for i, entry in enumerate(CATALOGUE):
            outcome, code, message = run_entry(entry, Path(tmp) / str(i))
            counts[outcome] += 1
            if outcome != "clean":
                print(f"{outcome:8} {entry.id} (exit {code}): {message.strip()[:300]}")
    total = sum(counts.values())
    print(
        f"{total} bad inputs: "
        + ", ".join(f"{counts[k]} {k}" for k in ("clean", "unclear", "crash", "silent"))
    )
    return 1 if counts["crash"] or counts["silent"] else 0


# ------------------------------------------------------------ property-based

BASE = load_case("hvp_009")
FIELDS = [
    "projectile.velocity",
    "freestream.pressure",
    "freestream.gamma",
    "petal.base_angle",
    "petal.mass",
    "petal.ixx",
    "petal.scoop_radii[2]",
    "solver.rtol",
    "solver.max_step",
    "models.pulse_factor",
    "petal.spin",
]
UNITS = ["ft", "m", "s", "kg", "deg", "rad/s", "torr", "slug", "", "furlong", "1/s", "%"]
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**30), max_value=10**30),
)
VALUES = st.one_of(
    NUMBERS,
    st.tuples(NUMBERS, st.sampled_from(UNITS)).map(lambda t: f"{t[0]} {t[1]}".strip()),
    st.text(max_size=12),
    st.booleans(),
    st.lists(NUMBERS, max_size=3),
)
PROPERTY = settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@PROPERTY
@given(path=st.sampled_from(FIELDS), value=VALUES)
def test_any_value_of_a_case_field_is_taken_or_refused_naming_it(path, value):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CaseWarning)
        try:
            case = BASE.with_overrides({path: value})
            problem = case.to_core_json()
        except CaseError as err:
            assert path.split("[")[0] in str(err) or path in str(err), str(err)
            return
    assert "Infinity" not in problem and "NaN" not in problem


def _csv_cell() -> st.SearchStrategy[str]:
    return st.one_of(
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.sampled_from(["", "x", "1e999", "-1", "0", '"', "1,2"]),
        st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=6),
    )


@PROPERTY
@given(
    header=st.lists(
        st.sampled_from(["x [m]", "dr [mm]", "dr_unc [mm]", "alpha [deg]", "shot", "x", "q [m]"]),
        min_size=1,
        max_size=5,
    ),
    rows=st.lists(st.lists(_csv_cell(), min_size=1, max_size=5), max_size=4),
)
def test_any_measurement_file_is_read_or_refused_naming_the_file(tmp_path, header, rows):
    from sabotsep.measurements import MeasurementError, load_measurements

    path = tmp_path / "m.csv"
    path.write_text(",".join(header) + "\n" + "".join(",".join(r) + "\n" for r in rows))
    try:
        data = load_measurements(path)
    except MeasurementError as err:
        assert "m.csv" in str(err)
        return
    assert all(math.isfinite(x) and x >= 0 for x in data.frame["x_m"])


@PROPERTY
@given(data=st.binary(max_size=300), cut=st.integers(min_value=0, max_value=2000))
def test_any_deck_is_read_or_refused_naming_the_deck(tmp_path, data, cut):
    from sabotsep.deck import DeckError, read_deck
    from sabotsep.examples import EXAMPLES

    good = (EXAMPLES / "modified.deck").read_bytes()
    path = tmp_path / "d.deck"
    path.write_bytes(good[:cut] + data)
    try:
        read_deck(path)
    except DeckError as err:
        assert "d.deck" in str(err)


@PROPERTY
@given(
    c=st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    b=st.lists(st.floats(-2, 2), max_size=4),
    orders=st.tuples(st.integers(-1, 12), st.integers(-1, 12)),
)
def test_any_tableau_file_in_a_case_is_taken_or_refused_naming_the_method(tmp_path, c, b, orders):
    import tomli_w

    path = tmp_path / "t.toml"
    n = len(c)
    table = {
        "name": "t",
        "order_main_b": orders[0],
        "order_embedded_bhat": orders[1],
        "c": c,
        "a": [[0.0] * i for i in range(n)],
        "b": b,
        "bhat": list(reversed(b)),
    }
    try:
        path.write_text(tomli_w.dumps(table))
    except (ValueError, OverflowError):
        return
    try:
        BASE.with_overrides({"solver.method": str(path)})
    except CaseError as err:
        assert "solver.method" in str(err)


if __name__ == "__main__":
    sys.exit(tally_catalogue())
