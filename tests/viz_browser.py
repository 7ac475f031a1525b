"""Headless Chromium for the viewer's and the report's tests (and the docs' screenshots): Debian's ``chromium`` and
``chromium-driver`` packages, driven by selenium without selenium-manager (nothing is downloaded).

Where they are missing the browser tests are skipped, naming the two packages, unless the environment asks for
them (``CI=true``, or ``SDS_OMPL_BROWSER_TESTS=1``, which ``.ci/run`` sets): then a missing browser is a failure.
``.ci/run`` installs them when missing: ``apt-get install -y --no-install-recommends chromium chromium-driver``.
"""

import io
import os
import time
from pathlib import Path

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
#: WebGL in a headless browser without a GPU: ANGLE on SwiftShader (Chromium's software Vulkan).
FLAGS = ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--use-gl=angle", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--disable-gpu-sandbox", "--hide-scrollbars", "--mute-audio",
         "--no-first-run", "--disable-background-networking", "--disable-extensions")


def missing() -> str:
    """str: why no browser can run here (empty when both binaries are present)."""
    absent = [str(path) for path in (CHROMIUM, CHROMEDRIVER) if not path.exists()]
    if not absent:
        return ""
    return (f"{' and '.join(absent)} missing: the browser tests need Debian's chromium and chromium-driver "
            "(apt-get install -y --no-install-recommends chromium chromium-driver)")


#: The environment variables any one of which makes a missing browser a failure instead of a skip.
REQUIRED_BY = ("CI", "SDS_OMPL_BROWSER_TESTS")


def required(environ=None) -> bool:
    """bool: whether the environment asks for the browser tests (``CI`` or ``SDS_OMPL_BROWSER_TESTS`` set to a true
    value: 1, true, yes or on)."""
    environ = os.environ if environ is None else environ
    return any(environ.get(name, "").strip().lower() in ("1", "true", "yes", "on") for name in REQUIRED_BY)


def start(width: int = 1200, height: int = 800):
    """selenium.webdriver.Chrome: headless Chromium with the console log kept, its viewport ``width`` x ``height``."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    problem = missing()
    if problem:
        raise RuntimeError(problem)
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--window-size={width},{height}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=str(CHROMEDRIVER)), options=options)
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
    driver.set_page_load_timeout(120)
    driver.set_script_timeout(120)
    return driver


def open_page(driver, page: Path, plots: int, timeout: float = 120.0) -> float:
    """Load ``page`` (file://) and wait until ``plots`` figures are drawn; returns the seconds from ``driver.get``."""
    started = time.perf_counter()
    driver.get(Path(page).resolve().as_uri())
    deadline = started + timeout
    while True:
        ready = driver.execute_script("return window.sdsViz ? window.sdsViz.ready : -1")
        if ready >= plots:
            return time.perf_counter() - started
        if time.perf_counter() > deadline:
            raise TimeoutError(f"{page}: {ready} of {plots} figures drawn after {timeout} s")
        time.sleep(0.02)


def severe_console_entries(driver) -> list:
    """list of dict: the console's SEVERE entries since the last call (JavaScript errors, failed loads)."""
    return [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def screenshot_colours(driver, path: Path | None = None) -> tuple[int, float]:
    """Take a screenshot (saved to ``path`` if given): (distinct colours, share of pixels not the background)."""
    import numpy as np
    from PIL import Image

    png = driver.get_screenshot_as_png()
    if path is not None:
        Path(path).write_bytes(png)
    pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).reshape(-1, 3)
    colours, counts = np.unique(pixels, axis=0, return_counts=True)
    return len(colours), 1.0 - counts.max() / len(pixels)
