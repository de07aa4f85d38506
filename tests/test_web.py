"""The page in headless Chromium (Debian's ``chromium``, driven by Playwright, WebGL on
SwiftShader): served by ``python -m pourkit web``'s server, the cup dragged under the stream
with scripted pointer events (a mouse; then touch in a phone's emulation), the volume shown
checked against the ledger shown, the stream's pixels found where the stream is, the cup
tilted over the beaker until the beaker fills, and no console errors.

The wasm is built by ``scripts/wasm`` (``scripts/test`` runs it first); this test builds it
itself if it is missing, and skips only when it cannot be built on the machine.
"""

from __future__ import annotations

import io
import math
import shutil
import subprocess
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from PIL import Image
from playwright.sync_api import CDPSession, Page, Playwright, sync_playwright

from pourkit import web

ROOT = Path(__file__).resolve().parents[1]
WEB = ROOT / "web"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
#: WebGL without a GPU: Chromium's SwiftShader (it asks to be allowed explicitly).
CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"]
TAP = (0.0, 0.35, 0.0)
UNDER_TAP = (0.0, 0.13, 0.0)  # the cup under the stream
OVER_BEAKER = (0.25, 0.2, 0.0)  # where the lab's track tips it into the beaker
CUP_HEIGHT = 0.09


@pytest.fixture(scope="module")
def address() -> Iterator[str]:
    if not web.is_built(WEB):
        build = subprocess.run([str(ROOT / "scripts" / "wasm")], capture_output=True, text=True)
        if build.returncode != 0 or not web.is_built(WEB):
            pytest.skip(f"the wasm cannot be built on this machine: {build.stderr[-2000:]}")
    server = web.make_server(WEB, port=0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def playwright() -> Iterator[Playwright]:
    if not Path(CHROMIUM).exists():
        pytest.fail("Debian's chromium is missing: apt-get install chromium")
    with sync_playwright() as p:
        yield p


def open_page(page: Page, address: str) -> list[str]:
    """Loads the page and waits for its world; returns the list console errors land in."""
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(address)
    page.wait_for_function("window.pourkit && window.pourkit.ready && window.pourkit.times.frame > 0", timeout=60_000)
    return errors


def project(page: Page, p: tuple[float, float, float]) -> tuple[float, float]:
    x, y = page.evaluate("(p) => window.pourkit.project(p)", list(p))
    return float(x), float(y)


def cup_centre(page: Page) -> tuple[float, float, float]:
    x, y, z = page.evaluate("() => window.pourkit.hand.position")
    return (float(x), float(y) + CUP_HEIGHT / 2, float(z))


def shown(page: Page) -> dict[str, float]:
    """What the panel shows (each cell's full value), read in one go: one frame's."""
    ids = ["cup-volume", "beaker-volume", "emitted", "held", "falling", "spilled", "imbalance", "time"]
    values: dict[str, str] = page.evaluate(
        "(ids) => Object.fromEntries(ids.map((id) => [id, document.getElementById(id).dataset.value]))", ids
    )
    return {k: float(v) for k, v in values.items()}


def wait_sim(page: Page, seconds: float) -> None:
    """Waits until the page's world has run `seconds` more."""
    t = page.evaluate("() => window.pourkit.scene.world.time")
    page.wait_for_function(f"window.pourkit.scene.world.time > {t + seconds}", timeout=120_000)


def rgb(image: Image.Image, x: float, y: float) -> tuple[int, int, int]:
    """The screenshot's pixel nearest (x, y), CSS pixels."""
    c = image.getpixel((round(x), round(y)))
    assert isinstance(c, tuple)
    return int(c[0]), int(c[1]), int(c[2])


def stream_is_drawn(page: Page) -> None:
    """The screenshot's pixels on the stream's line are blue, and white beside it."""
    image = Image.open(io.BytesIO(page.screenshot(scale="css"))).convert("RGB")
    for y in (0.31, 0.28):
        sx, sy = project(page, (TAP[0], y, TAP[2]))
        on = [rgb(image, sx + dx, sy) for dx in range(-2, 3)]
        bluest = max(on, key=lambda c: c[2] - c[0])
        assert bluest[2] - bluest[0] > 25, f"no stream at ({sx:.0f}, {sy:.0f}): {on}"
        bx, by = project(page, (TAP[0] + 0.05, y, TAP[2]))
        beside = rgb(image, bx, by)
        assert min(beside) > 235, f"not the white background beside the stream at ({bx:.0f}, {by:.0f}): {beside}"


def held_matches_ledger(page: Page) -> dict[str, float]:
    s = shown(page)
    assert math.isclose(s["held"], s["cup-volume"] + s["beaker-volume"], rel_tol=1e-12)
    assert s["imbalance"] < 1e-12
    assert math.isclose(s["emitted"], s["held"] + s["falling"] + s["spilled"], rel_tol=1e-12)
    return s


def pour(page: Page, drag: Any, tilt: Any) -> None:
    """The experiment: under the stream, then over the beaker, tipped until it fills."""
    drag(project(page, cup_centre(page)), project(page, (UNDER_TAP[0], UNDER_TAP[1] + CUP_HEIGHT / 2, 0.0)))
    wait_sim(page, 2.0)
    caught = held_matches_ledger(page)
    assert caught["cup-volume"] > 20e-6, caught
    stream_is_drawn(page)
    drag(project(page, cup_centre(page)), project(page, (OVER_BEAKER[0], OVER_BEAKER[1] + CUP_HEIGHT / 2, 0.0)))
    tilt()
    page.wait_for_function("Number(document.getElementById('beaker-volume').dataset.value) > 5e-6", timeout=120_000)
    poured = held_matches_ledger(page)
    assert poured["beaker-volume"] > 5e-6 and poured["cup-volume"] < caught["cup-volume"], poured


def test_pour_with_the_mouse(playwright: Playwright, address: str) -> None:
    browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
    page = browser.new_page(viewport={"width": 1280, "height": 720})
    errors = open_page(page, address)

    def drag(start: tuple[float, float], end: tuple[float, float]) -> None:
        page.mouse.move(*start)
        page.mouse.down()
        page.mouse.move(*end, steps=12)
        page.mouse.up()

    def tilt() -> None:
        page.mouse.move(*project(page, cup_centre(page)))
        for _ in range(7):  # 7 × 150 × 0.003 rad: 180°, held at the page's limit of 140°
            page.mouse.wheel(0, 150)

    pour(page, drag, tilt)
    assert errors == []
    browser.close()


def touch(cdp: CDPSession, kind: str, points: list[tuple[float, float]]) -> None:
    """One touch event of Chromium's input domain (Chromium makes the pointer events)."""
    touch_points = [{"x": x, "y": y, "id": i} for i, (x, y) in enumerate(points)]
    cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": touch_points})


def test_pour_with_fingers_on_a_phone(playwright: Playwright, address: str) -> None:
    browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
    context = browser.new_context(**playwright.devices["Pixel 5"])
    page = context.new_page()
    errors = open_page(page, address)
    cdp = context.new_cdp_session(page)

    def drag(start: tuple[float, float], end: tuple[float, float]) -> None:
        touch(cdp, "touchStart", [start])
        for i in range(1, 13):
            s = i / 12
            touch(cdp, "touchMove", [(start[0] + s * (end[0] - start[0]), start[1] + s * (end[1] - start[1]))])
        touch(cdp, "touchEnd", [])

    def tilt() -> None:
        # A second finger turns around the first: the line between them turns 120° clockwise.
        a = project(page, cup_centre(page))
        touch(cdp, "touchStart", [a])
        touch(cdp, "touchStart", [a, (a[0] + 60, a[1])])
        for i in range(1, 13):
            angle = math.radians(120 * i / 12)
            touch(cdp, "touchMove", [a, (a[0] + 60 * math.cos(angle), a[1] + 60 * math.sin(angle))])
        touch(cdp, "touchEnd", [])

    pour(page, drag, tilt)
    assert errors == []
    context.close()
    browser.close()


def figures(address: str, screenshot: Path | None) -> dict[str, Any]:
    """The README's figures from the page at 1280×720 in headless Chromium: the cup under the
    stream for 3 s (then the panel's smoothed step, meshes, draw and frame times, ms) and the
    lab scene's step benchmark in wasm (``window.pourkit.bench()``, µs); optionally a
    screenshot of that moment."""
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 720})
        open_page(page, address)
        page.mouse.move(*project(page, cup_centre(page)))
        page.mouse.down()
        page.mouse.move(*project(page, (UNDER_TAP[0], UNDER_TAP[1] + CUP_HEIGHT / 2, 0.0)), steps=12)
        page.mouse.up()
        wait_sim(page, 3.0)
        out: dict[str, Any] = {"panel_ms": page.evaluate("() => ({...window.pourkit.times})")}
        out["browser"] = browser.version
        if screenshot is not None:
            page.screenshot(path=str(screenshot))
        out["bench"] = page.evaluate("() => window.pourkit.bench(600)")
        browser.close()
    return out


if __name__ == "__main__":
    import json
    import sys

    server = web.make_server(WEB, port=0)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    shot = Path(sys.argv[1]) if len(sys.argv) > 1 else None
    page_address = f"http://127.0.0.1:{server.server_address[1]}/"
    # As drawn (4× MSAA), then without antialiasing (`?noaa`), which software WebGL draws faster.
    drawn = {"msaa": figures(page_address, shot), "noaa": figures(page_address + "?noaa", None)}
    print(json.dumps(drawn, indent=1))
