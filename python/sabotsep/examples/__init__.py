"""Example input files shipped with sabotsep, so the README's tour runs from
an empty folder: legacy AVCO decks and a synthetic measurement file.

`--data` and `deck import` take a file path or, when no such file exists,
an example's name (`hvp_009_synthetic`, `modified.deck`); `sabotsep examples
--out DIR` copies them all out to look at or edit.
"""

from __future__ import annotations

from pathlib import Path

from sabotsep.files import write_bytes

EXAMPLES = Path(__file__).parent
# kind -> suffix of its example files
KINDS = {"measurements": ".csv", "decks": ".deck"}


def example_names(kind: str | None = None) -> list[str]:
    suffixes = [KINDS[kind]] if kind else list(KINDS.values())
    return sorted(p.name for p in EXAMPLES.iterdir() if p.suffix in suffixes)


def example_path(given: str, kind: str) -> Path:
    """`given` if it names a file, else the example it names (with or without
    its suffix); a name that is neither stays as given, for the reader to
    refuse with its own message."""
    path = Path(given)
    if path.exists():
        return path
    for name in example_names(kind):
        if given in (name, name.removesuffix(KINDS[kind])):
            return EXAMPLES / name
    return path


def copy_examples(out: str | Path) -> list[Path]:
    """Copy every example into `out`; returns the files written."""
    return [
        write_bytes(Path(out) / name, (EXAMPLES / name).read_bytes()) for name in example_names()
    ]
