"""Optional dependencies, installed with an extra: `pip install sabotsep[cluster]`
(dask.distributed, for studies on a Dask cluster) and `sabotsep[view]`
(plotly, for the 3-D viewer). The package imports them only where a feature
needs them; without them that feature alone is refused, naming the extra."""

from __future__ import annotations

import importlib
from types import ModuleType

# module -> (the extra that installs it, what needs it)
EXTRAS = {
    "distributed": ("cluster", "a study on a Dask cluster"),
    "plotly": ("view", "the 3-D viewer (view.html)"),
}


class MissingExtra(ImportError):
    """A feature whose optional dependency is not installed."""


def require(module: str) -> ModuleType:
    """Import `module` (a key of EXTRAS), or refuse naming the extra to install."""
    try:
        return importlib.import_module(module)
    except ImportError:
        extra, feature = EXTRAS[module]
        raise MissingExtra(
            f"{feature} needs the {module} package, which is not installed: "
            f"pip install 'sabotsep[{extra}]' (or pip install {module})"
        ) from None
