"""Open a built course site in headless Chromium: what each page requests, logs and shows.

Used by tests/test_site.py and tests/test_book_features.py. The site is served by a local
http.server on 127.0.0.1 (a free port); Debian's /usr/bin/chromium is driven by
/usr/bin/chromedriver through selenium, with a fresh profile and no background networking.
Every request the page makes is read from Chrome's performance log.
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import io
import json
import shutil
import tempfile
import threading
from dataclasses import dataclass, field
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
LOCAL = ("http://127.0.0.1:", "data:", "about:", "blob:")


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@dataclass
class Page:
    url: str
    requests: list[str] = field(default_factory=list)
    console: list[dict] = field(default_factory=list)
    text: str = ""
    raw_math: list[str] = field(default_factory=list)
    math_images: int = 0
    broken_math_images: int = 0


@contextlib.contextmanager
def served(site: Path):
    """(base URL, open(path) -> Page, screenshot(path) -> PNG bytes); stops everything."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By

    assert Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists(), (
        "chromium / chromedriver missing: install the Debian packages chromium and "
        "chromium-driver (tools/system-packages.sh does)")
    handler = functools.partial(_QuietHandler, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    profile = Path(tempfile.mkdtemp(prefix="jerie-chromium-"))
    driver = None
    try:
        opts = webdriver.ChromeOptions()
        opts.binary_location = CHROMIUM
        for flag in ("--headless", "--no-sandbox", "--disable-gpu",
                     "--disable-background-networking", "--disable-component-update",
                     "--disable-sync", "--no-first-run", "--disable-dev-shm-usage",
                     f"--user-data-dir={profile}", "--window-size=1280,1600"):
            opts.add_argument(flag)
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
        driver = webdriver.Chrome(options=opts, service=Service(CHROMEDRIVER))
        driver.set_page_load_timeout(60)
        base = f"http://127.0.0.1:{server.server_address[1]}/"
        driver.get("about:blank")  # the browser's own start-up requests are not the site's

        def open_page(path: str) -> Page:
            driver.get_log("performance")  # forget the previous page's requests
            driver.get_log("browser")
            page = Page(base + path)
            driver.get(page.url)
            driver.execute_script("return document.readyState")
            for entry in driver.get_log("performance"):
                msg = json.loads(entry["message"])["message"]
                if msg.get("method") == "Network.requestWillBeSent":
                    page.requests.append(msg["params"]["request"]["url"])
            page.console = driver.get_log("browser")
            # the text a reader sees, less the code blocks (code may hold "$" or "\\omega")
            page.text = driver.execute_script(
                "const m = (document.querySelector('main') || document.body).cloneNode(true);"
                "m.querySelectorAll('pre, code, .highlight, script, style')"
                ".forEach(e => e.remove()); return m.innerText;")
            page.raw_math = [t for t in ("$", "\\(", "\\[", "\\frac", "\\omega")
                             if t in page.text]
            page.math_images = len(driver.find_elements(By.CSS_SELECTOR, "img.math, div.math img"))
            page.broken_math_images = driver.execute_script(
                "return Array.from(document.querySelectorAll('img.math, div.math img'))"
                ".filter(i => !(i.complete && i.naturalWidth > 0)).length")
            return page

        def screenshot(path: str) -> bytes:
            driver.get(base + path)
            return driver.get_screenshot_as_png()

        yield base, open_page, screenshot
    finally:
        if driver is not None:
            driver.quit()
        server.shutdown()
        server.server_close()
        shutil.rmtree(profile, ignore_errors=True)


def leaving(page: Page) -> list[str]:
    """The requests of ``page`` that go anywhere but this machine."""
    return [u for u in page.requests if not u.startswith(LOCAL)]


def errors(page: Page) -> list[str]:
    return [e["message"] for e in page.console if e.get("level") == "SEVERE"]


def not_blank(png: bytes) -> tuple[int, float]:
    """(distinct colours, share of pixels that are not white) of a screenshot."""
    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    colours = img.getcolors(maxcolors=1 << 24) or []
    white = sum(n for n, c in colours if min(c) >= 250)
    total = img.width * img.height
    return len(colours), 1 - white / total
