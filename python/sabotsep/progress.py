"""Progress bars for the long commands (studies, their statistics, the
report), through tqdm.auto: a text bar in a terminal, a widget in a notebook
(a text bar there too when ipywidgets is missing). `enabled=False` (the
command line's -q, the functions' progress=False) shows nothing."""

from __future__ import annotations

import warnings
from typing import Any


def progress_bar(
    total: int | None, description: str, enabled: bool = True, unit: str = "run", initial: int = 0
) -> Any:
    """A tqdm bar; `update(n)` after each piece of work, `close()` at the end
    (or use it as a context manager)."""
    with warnings.catch_warnings():
        # Without ipywidgets tqdm.auto warns, then falls back to the text bar,
        # which works in a notebook as well: the fallback is fine, the warning noise.
        warnings.simplefilter("ignore")
        from tqdm.auto import tqdm

    return tqdm(
        total=total,
        initial=initial,
        desc=description,
        unit=unit,
        disable=not enabled,
        dynamic_ncols=True,
        leave=True,
    )


def advance(bar: Any, done: str) -> None:
    """One stage finished: named in the bar's postfix."""
    bar.set_postfix_str(done, refresh=False)
    bar.update(1)
