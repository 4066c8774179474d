"""The viewer page in a real headless browser (Debian's chromium via Selenium):
it loads without console errors, draws one mesh per body, the slider moves
the petals, and the plate figure renders. A screenshot is kept in
tests/artifacts/. The whole hvp_009 run checks the colour channels: fill by
aerodynamic regime, a marker for contact with the rod, the same on the plate."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from sabotsep.outputs import write_run
from sabotsep.simulation import simulate
from sabotsep.view import load_scene, write_view
from sabotsep.view.plates import REGIME_COLOURS, on_rod_at

ARTIFACTS = Path(__file__).parent / "artifacts"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")

webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None or DRIVER is None,
    reason="chromium and chromium-driver are not installed "
    "(apt-get install chromium chromium-driver)",
)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    out = tmp_path_factory.mktemp("view_browser")
    result = simulate("hvp_009", {"solver.end_time": "0.6 ms"})
    write_run(result, result.case, out)
    write_view(out, [1.0], max_frames=30)
    return out / "view.html"


@pytest.fixture(scope="module")
def browser():
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-dev-shm-usage",
        "--disable-gpu",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--window-size=1400,1000",
    ):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    driver.set_script_timeout(30)
    yield driver
    driver.quit()


def _loaded(browser, page):
    browser.get(page.as_uri())
    browser.execute_async_script(
        "const done = arguments[0];"
        "const wait = () => { const g = document.getElementById('scene');"
        " if (g && g._fullLayout && g._fullLayout.scene) done(); else setTimeout(wait, 100); };"
        "wait();"
    )


def _petal_xs(browser):
    return browser.execute_script(
        "const g = document.getElementById('scene');"
        "return g._fullData.filter(d => d.type === 'mesh3d' && d.name.startsWith('petal'))"
        ".map(d => Array.from(d.x));"
    )


def test_page_loads_without_console_errors(browser, page):
    _loaded(browser, page)
    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == []


def test_scene_has_one_mesh_per_body(browser, page):
    _loaded(browser, page)
    names = browser.execute_script(
        "return document.getElementById('scene').data"
        ".filter(d => d.type === 'mesh3d').map(d => d.name);"
    )
    assert sorted(names) == ["petal1", "petal2", "petal3", "petal4", "rod"]


def test_slider_moves_the_petals(browser, page):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    _loaded(browser, page)
    before = _petal_xs(browser)
    # click the slider's rail near its end: plotly snaps to the nearest step
    rail = browser.find_element(By.CSS_SELECTOR, "#scene .slider-rail-rect")
    width = rail.size["width"]
    ActionChains(browser).move_to_element_with_offset(rail, int(width * 0.45), 0).click().perform()
    browser.execute_async_script("const done = arguments[0]; setTimeout(done, 1500);")
    after = _petal_xs(browser)
    active = browser.execute_script(
        "return document.getElementById('scene')._fullLayout.sliders[0].active;"
    )
    assert active > 0
    assert len(after) == len(before) == 4
    moved = max(
        abs(a - b)
        for xa, xb in zip(after, before, strict=True)
        for a, b in zip(xa, xb, strict=True)
    )
    assert moved > 1e-4  # metres: the petals have drifted aft in N
    ARTIFACTS.mkdir(exist_ok=True)
    browser.save_screenshot(str(ARTIFACTS / "view_scene.png"))


def test_plate_figure_renders(browser, page):
    from selenium.webdriver.common.by import By

    _loaded(browser, page)
    plate = browser.find_element(By.ID, "plate-1m")
    browser.execute_script("arguments[0].scrollIntoView();", plate)
    n_paths = browser.execute_script(
        "return document.querySelectorAll('#plate-1m .scatterlayer path').length;"
    )
    assert n_paths >= 5  # four petal footprints and the rod
    ARTIFACTS.mkdir(exist_ok=True)
    plate.screenshot(str(ARTIFACTS / "view_plate.png"))


# ------------------------------------------------ the colour channels, whole run


@pytest.fixture(scope="module")
def full_page(tmp_path_factory):
    """The whole hvp_009 run under the literal, gauge reading with the
    frictionless contact (free flight from 4.32 m while the petals still
    pivot on the rod), plotly.js in its own file beside the page."""
    out = tmp_path_factory.mktemp("view_browser_full")
    on_rod = {
        "models.scoop_loading": "literal",
        "models.reference_pressure": "gauge",
        "models.contact": "frictionless",
    }
    result = simulate("hvp_009", on_rod)
    write_run(result, result.case, out)
    write_view(out, [4.5], max_frames=30, phi_steps=4, plotly="directory")
    return out / "view.html", load_scene(out)


def _show_frame(browser, which):
    """Animate the scene to its first (0) or last (-1) slider step."""
    browser.execute_async_script(
        "const done = arguments[1]; const g = document.getElementById('scene');"
        "const steps = g.layout.sliders[0].steps;"
        "const step = steps[arguments[0] < 0 ? steps.length - 1 : arguments[0]];"
        "Plotly.animate(g, step.args[0], {mode: 'immediate',"
        " frame: {duration: 0, redraw: true}, transition: {duration: 0}}).then(() => done());",
        which,
    )
    return browser.execute_script(
        "const g = document.getElementById('scene');"
        "const meshes = g._fullData.filter(d => d.type === 'mesh3d' && d.name.startsWith('petal'));"
        "const contact = g._fullData.find(d => d.type === 'scatter3d');"
        "return {colours: meshes.map(d => d.color.toLowerCase()),"
        " contact: Array.from(contact.x).map(v => v !== null && !Number.isNaN(v))};"
    )


def test_directory_page_loads_plotly_from_beside_it(browser, full_page):
    page, _ = full_page
    _loaded(browser, page)
    assert (page.parent / "plotly.min.js").is_file()
    assert browser.execute_script("return typeof window.Plotly.animate;") == "function"
    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == []


def test_scene_colours_show_regime_and_contact_separately(browser, full_page):
    page, scene = full_page
    _loaded(browser, page)
    for which in (0, -1):
        shown = _show_frame(browser, which)
        row = -1 if which < 0 else 0
        expected = [REGIME_COLOURS[t.frame["regime"].iloc[row]] for t in scene.petals]
        assert shown["colours"] == [c.lower() for c in expected]
        on_rod = [on_rod_at(t, len(t.frame) - 1 if row < 0 else 0) for t in scene.petals]
        assert shown["contact"] == on_rod
    # at the end every petal is in free flight (blue), still pivoting on the rod
    assert set(shown["colours"]) == {REGIME_COLOURS["free_flight"].lower()}
    assert all(shown["contact"])
    ARTIFACTS.mkdir(exist_ok=True)
    browser.save_screenshot(str(ARTIFACTS / "view_scene_free_flight.png"))


def test_plate_panel_colours_match_the_scene(browser, full_page):
    page, scene = full_page
    _loaded(browser, page)
    fills = browser.execute_script(
        "return document.getElementById('plate-4.5m')._fullData"
        ".filter(d => d.fill === 'toself' && d.name.startsWith('petal'))"
        ".map(d => d.fillcolor.toLowerCase());"
    )
    assert fills == [REGIME_COLOURS["free_flight"].lower()] * len(scene.petals)
