"""sabotsep in a real Jupyter kernel (nbclient + ipykernel): with the inline
backend, importing every sabotsep module leaves the backend inline, the
user's own plt.show() still draws, and a result and a case display as a
short repr, an HTML table and an inline figure; a sweep and a Monte Carlo
run from Python, show a progress bar, and plot inline."""

from __future__ import annotations

import pytest

nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (pip install .[dev])")
nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (pip install .[dev])")
pytest.importorskip("ipykernel", reason="ipykernel is not installed (pip install .[dev])")

CELLS = [
    "%matplotlib inline\nimport matplotlib\nbefore = matplotlib.get_backend()\nbefore",
    "import importlib, pkgutil, sabotsep\n"
    "for m in pkgutil.walk_packages(sabotsep.__path__, 'sabotsep.'):\n"
    "    importlib.import_module(m.name)\n"
    "assert matplotlib.get_backend() == before, matplotlib.get_backend()",
    "import matplotlib.pyplot as plt\nplt.plot([0, 1], [1, 0])\nplt.show()",
    "import warnings\nwarnings.simplefilter('ignore')\n"
    "result = sabotsep.simulate('hvp_009', {'solver.end_time': '0.6 ms'})\nresult",
    "result.plot()",
    "result.case",
    "result.info()",
    "study = sabotsep.sweep('hvp_009', {'freestream.pressure': ['370 torr', '430 torr']},\n"
    "                       progress=False)\nstudy",
    "study.plot.xy('freestream.pressure', 'free_flight_last_x_m')",
    "mc = sabotsep.montecarlo('hvp_009', samples=6, seed=1, plates=['2 m'])\n"
    "mc.stations['y'].dims, mc.stations['y'].attrs['units']",
    "mc.plot.dispersion(2.0)",
]


@pytest.fixture(scope="module")
def outputs():
    notebook = nbformat.v4.new_notebook()
    notebook.cells = [nbformat.v4.new_code_cell(source) for source in CELLS]
    client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3")
    client.execute()
    return [cell.outputs for cell in notebook.cells]


def _data(outputs, mime):
    return [o["data"][mime] for o in outputs if "data" in o and mime in o["data"]]


def test_the_inline_backend_survives_importing_every_module(outputs):
    (backend,) = _data(outputs[0], "text/plain")
    assert "inline" in backend
    assert not [o for o in outputs[1] if o["output_type"] == "error"]


def test_plt_show_still_draws_inline_after_the_imports(outputs):
    assert len(_data(outputs[2], "image/png")) == 1


def test_a_result_displays_as_a_short_repr_and_an_html_table(outputs):
    (text,) = _data(outputs[3], "text/plain")
    (table,) = _data(outputs[3], "text/html")
    assert text.startswith("<SimulationResult hvp_009: finished, 4 petals") and "\n" not in text
    assert len(text) < 200
    assert "<table>" in table and "free flight" in table


def test_a_result_plots_inline_and_its_case_displays(outputs):
    assert len(_data(outputs[4], "image/png")) == 1
    (case,) = _data(outputs[5], "text/plain")
    assert case.startswith("<Case hvp_009: 4 petals") and len(case) < 200
    assert "<table>" in _data(outputs[5], "text/html")[0]
    printed = "".join(o.get("text", "") for o in outputs[6] if o["output_type"] == "stream")
    assert "status" in printed and "petal1 at the end" in printed


def test_a_sweep_from_python_displays_and_plots_inline(outputs):
    (text,) = _data(outputs[7], "text/plain")
    assert text.startswith("<StudyResult sweep of hvp_009: 2 runs (0 failed)") and "\n" not in text
    assert "<table>" in _data(outputs[7], "text/html")[0]
    assert not [o for o in outputs[7] if o["output_type"] == "stream"]  # progress=False
    assert len(_data(outputs[8], "image/png")) == 1


def test_a_monte_carlo_from_python_shows_its_progress_and_plots_inline(outputs):
    (dims,) = _data(outputs[9], "text/plain")
    assert dims == "(('run', 'station', 'body'), 'm')"
    shown = "".join(
        o.get("text", "") for o in outputs[9] if o["output_type"] == "stream"
    ) + "".join(str(o.get("data", {})) for o in outputs[9] if o["output_type"] == "display_data")
    assert "montecarlo" in shown and "6/6" in shown
    assert len(_data(outputs[10], "image/png")) == 1
