"""Optional extras: without dask.distributed ([cluster]) and plotly ([view])
every module imports and `sabotsep run` works; the features that need them
are refused naming the extra to install."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from sabotsep.cli import main
from sabotsep.extras import MissingExtra, require

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")

BLOCKED = ("distributed", "dask", "plotly")


@pytest.fixture
def without_extras(monkeypatch):
    """As if the extras were not installed: importing them fails."""
    for name in list(sys.modules):
        if name.split(".")[0] in BLOCKED:
            monkeypatch.delitem(sys.modules, name)
    for name in BLOCKED:
        monkeypatch.setitem(sys.modules, name, None)


def test_every_module_imports_and_run_works_without_the_extras(tmp_path):
    script = textwrap.dedent(
        f"""
        import importlib, pkgutil, sys

        # None in sys.modules: `import` fails and importlib.util.find_spec
        # returns None, as for a package that is not installed.
        for name in {BLOCKED!r}:
            sys.modules[name] = None
        import sabotsep
        for m in pkgutil.walk_packages(sabotsep.__path__, "sabotsep."):
            importlib.import_module(m.name)
        from sabotsep.cli import main
        sys.exit(main(["run", "hvp_009", "--out", {str(tmp_path / "run")!r}, "-q"]))
        """
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "run" / "summary.json").is_file()


def test_require_names_the_extra(without_extras):
    with pytest.raises(MissingExtra, match=r"pip install 'sabotsep\[cluster\]'"):
        require("distributed")
    with pytest.raises(MissingExtra, match=r"pip install 'sabotsep\[view\]'"):
        require("plotly")


def test_a_cluster_study_without_the_extra_is_refused_naming_it(without_extras, tmp_path):
    import sabotsep

    with pytest.raises(MissingExtra, match=r"sabotsep\[cluster\]"):
        sabotsep.sweep("hvp_009", {"freestream.pressure": [370, 430]}, client="tcp://x:1")
    argv = ["sweep", "hvp_009", "--vary", "freestream.pressure=370,430", "--scheduler", "tcp://x:1"]
    assert main(argv + ["--out", str(tmp_path / "s")]) == 2


def test_the_viewer_without_the_extra_is_refused_naming_it(without_extras, tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "hvp_009", "--set", "solver.end_time=0.5 ms", "--out", str(out)]) == 0
    assert main(["view", str(out)]) == 2
    assert "pip install 'sabotsep[view]'" in capsys.readouterr().err


def test_run_with_view_is_refused_before_the_run_without_the_extra(without_extras, tmp_path):
    assert main(["run", "hvp_009", "--view", "--out", str(tmp_path / "run")]) == 2
    assert not (tmp_path / "run").exists()


def test_a_submodule_is_reached_as_an_attribute_of_the_package():
    script = "import sabotsep; print(sabotsep.case.builtin_names()[0]); sabotsep.nothing_here"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.stdout.startswith("hvp_"), done.stderr
    assert "has no attribute 'nothing_here'" in done.stderr
