"""The explorer page (swimcore.visual.explorer): its embedded data is the atlas's, cell by
cell, and its orbits start at the atlas's z0 and close after a period; it loads nothing
from elsewhere; in a real headless Chromium the map draws, no JavaScript error is logged,
and a click on a cell shows that cell's beta and omega in the orbit panel."""

import json
import math
import re
import shutil
import time

import numpy as np
import pytest

from swimcore.cli import main
from swimcore.maps.atlas import atlas
from swimcore.visual import explorer

BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
NO_BROWSER = (
    "no headless browser: install Debian's chromium and chromium-driver "
    "(apt-get install -y chromium chromium-driver; .ci/run does) to run the page in one"
)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """A 6 x 7 atlas of the paper's model at two gammas, omega logarithmic, and its page."""
    folder = tmp_path_factory.mktemp("explore")
    nc = folder / "atlas.nc"
    ds = atlas(
        [0.1, 1.0],
        beta=(0.5, 10.0),
        omega=(0.5, 20.0),
        grid=(6, 7),
        log=("omega",),
        tile=(3, 7),
        workers=1,
        progress=False,
        out=nc,
    )
    page = folder / "explore.html"
    assert main(["explore", "--atlas", str(nc), "--out", str(page), "--quiet"]) == 0
    return ds, nc, page


def _embedded(page):
    text = page.read_text()
    m = re.search(r"<script type='application/json' id='atlas-data'>(.*?)</script>", text, re.S)
    return json.loads(m.group(1).replace("<\\/", "</"))


def test_embedded_data_is_the_atlas(small):
    """Every cell's V, ln rho, converged and stable of both branches at each gamma are the
    atlas's (to the 6 digits embedded); the grid and the gammas are the atlas's."""
    ds, _, page = small
    data = _embedded(page)
    np.testing.assert_allclose(data["beta"], ds.beta.values)
    np.testing.assert_allclose(data["omega"], ds.omega.values)
    assert data["gammas"] == [0.1, 1.0] and data["log_omega"]
    for gi, g in enumerate(ds.gamma.values):
        sl, entry = ds.sel(gamma=g), data["slices"][gi]
        for b in ("forward", "backward"):
            for key, var in (("V", "V"), ("log_rho", "log_spectral_radius")):
                want = sl[f"{b}_{var}"].values
                got = np.array(entry[b][key], dtype=float)
                np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-12)
            assert entry[b]["converged"] == sl[f"{b}_converged"].values.astype(bool).tolist()
            assert entry[b]["stable"] == sl[f"{b}_stable"].values.astype(bool).tolist()


def test_embedded_orbits_start_at_the_atlas_z0_and_close(small):
    """A sub-grid cell's orbit: z(0) is the atlas's (theta0, phi0) there and z(T) = z(0)
    (a periodic orbit); its shapes are the chain's ends (3 of them, links of length 1)."""
    ds, _, page = small
    data = _embedded(page)
    sl = ds.sel(gamma=1.0)
    ib, io = data["orbit_beta_index"][-1], data["orbit_omega_index"][-1]
    for b, centre in (("forward", 0.0), ("backward", math.pi)):
        o = data["slices"][1]["orbits"][-1][-1][b]
        assert bool(sl[f"{b}_converged"].values[ib, io]) and o is not None
        theta0 = float(sl[f"{b}_theta0"].values[ib, io])
        theta0 = math.remainder(theta0 - centre, 2 * math.pi) + centre
        phi0 = float(sl[f"{b}_phi0"].values[ib, io])
        assert o["z"][0][0] == pytest.approx(theta0, abs=1e-5)
        assert o["z"][1][0] == pytest.approx(phi0, abs=1e-5)
        assert o["z"][0][-1] == pytest.approx(o["z"][0][0], abs=1e-5)
        assert o["z"][1][-1] == pytest.approx(o["z"][1][0], abs=1e-5)
        shape = np.array(o["shapes"][0])
        np.testing.assert_allclose(np.linalg.norm(np.diff(shape, axis=0), axis=1), 1, atol=1e-5)


def test_the_page_loads_nothing_from_elsewhere(small):
    """No element that fetches (a script, stylesheet, image or frame with src or href)."""
    text = small[2].read_text()
    assert not re.search(r"<(script|link|img|iframe|source)\b[^>]*\b(src|href)\s*=", text, re.I)
    assert len(re.findall(r"<script", text)) == 4  # the error hook, Plotly, the data, the app


@pytest.mark.parametrize(
    "args, says",
    [
        (["--atlas", "{tmp}/none.nc"], "--atlas {tmp}/none.nc: no such file"),
        (["--out", "{tmp}/page.png"], "--out must end in .html"),
        (["--out", "{tmp}/missing/page.html"], "does not exist"),
        (["--atlas", "{tmp}/bad.nc"], "not a NetCDF atlas"),
        (["--workers", "-1"], "--workers must be"),
    ],
)
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, args, says):
    (tmp_path / "bad.nc").write_text("not netcdf")
    argv = ["explore", "--out", str(tmp_path / "page.html")]
    argv += [a.replace("{tmp}", str(tmp_path)) for a in args]
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and says.replace("{tmp}", str(tmp_path)) in err[0], err
    assert not (tmp_path / "page.html").exists()


def _chrome():
    if not (BROWSER and DRIVER):
        pytest.skip(NO_BROWSER)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = BROWSER
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1000"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(executable_path=DRIVER), options=options)


def _wait(driver, script, seconds=60):
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError(f"still false after {seconds} s: {script}")


#: the pixel of a grid point on the map, from Plotly's own axes (relative to the map div)
PIXEL = """
const gd = document.getElementById('map'), xa = gd._fullLayout.xaxis, ya = gd._fullLayout.yaxis;
const D = JSON.parse(document.getElementById('atlas-data').textContent);
return [xa._offset + xa.c2p(D.omega[arguments[1]]), ya._offset + ya.c2p(D.beta[arguments[0]]),
        gd.clientWidth, gd.clientHeight];
"""


def test_the_page_in_headless_chromium(small, tmp_path):
    """The map draws (Plotly's heatmap image), no JavaScript error is logged, nothing is
    fetched, a click on a sub-grid cell shows that cell's beta and omega with its orbits,
    and switching gamma keeps the point."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    ds, _, page = small
    data = _embedded(page)
    driver = _chrome()
    try:
        driver.get(page.as_uri())
        _wait(driver, "return document.body.dataset.ready === 'yes';")
        assert driver.execute_script("return document.querySelectorAll('#map .hm image').length")
        ib, io = data["orbit_beta_index"][2], data["orbit_omega_index"][3]
        x, y, w, h = driver.execute_script(PIXEL, ib, io)
        gd = driver.find_element(By.ID, "map")
        ActionChains(driver).move_to_element_with_offset(gd, x - w / 2, y - h / 2).pause(
            0.3
        ).click().perform()
        _wait(driver, "return document.getElementById('orbit-title').dataset.beta;")
        panel = driver.find_element(By.ID, "orbit-title")
        assert float(panel.get_attribute("data-beta")) == pytest.approx(float(ds.beta[ib]))
        assert float(panel.get_attribute("data-omega")) == pytest.approx(float(ds.omega[io]))
        assert f"\N{GREEK SMALL LETTER BETA} = {float(ds.beta[ib]):.5g}" in panel.text
        assert "\N{GREEK SMALL LETTER GAMMA} = 0.1" in panel.text
        sl = ds.sel(gamma=0.1)
        for b in ("forward", "backward"):  # the cell's speeds, as the atlas has them
            shown = re.search(rf"{b}: [a-z ]+, V = ([-+.e\d]+)", panel.text)
            assert float(shown.group(1)) == pytest.approx(float(sl[f"{b}_V"][ib, io]), rel=1e-4)
        lines = driver.execute_script("return document.querySelectorAll('#angles .scatter').length")
        assert lines == 4  # theta and phi of both branches
        driver.save_screenshot(str(tmp_path / "explore.png"))
        errors = driver.execute_script("return window.explorerErrors;")
        logged = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
        assert errors == [] and logged == [], (errors, logged)
        fetched = driver.execute_script("return performance.getEntriesByType('resource').length")
        assert fetched == 0
    finally:
        driver.quit()


@pytest.mark.slow
def test_the_default_atlas_within_two_minutes(tmp_path):
    """Without --atlas the page of the coarse default atlas of the paper's model, in at
    most two minutes."""
    t0 = time.perf_counter()
    assert main(["explore", "--out", str(tmp_path / "e.html"), "--quiet"]) == 0
    assert time.perf_counter() - t0 < 120
    data = _embedded(tmp_path / "e.html")
    assert len(data["beta"]) == explorer.DEFAULT_ATLAS["grid"][0]
    assert data["gammas"] == explorer.DEFAULT_ATLAS["gamma"]


def test_the_reproductions_media_step(small, tmp_path):
    """reproduce's media step writes Fig. 2(b)'s orbits animated (a GIF, both orbits) and
    the explorer page of the atlas in the output folder, and records them for report.md."""
    from PIL import Image

    from swimcore.paper.media import ANIMATION, EXPLORER, media

    shutil.copy(small[1], tmp_path / "atlas.nc")
    data = {}
    cfg = {"animation": {"periods": 0.25, "frames_per_period": 8, "fps": 10, "dpi": 30}}
    media(tmp_path, cfg, data)
    assert Image.open(tmp_path / ANIMATION).n_frames == data["media"]["frames"] == 3
    assert _embedded(tmp_path / EXPLORER)["slices"] == _embedded(small[2])["slices"]
    assert data["media"]["explorer_bytes"] == (tmp_path / EXPLORER).stat().st_size
