"""urdfkit.view in a real headless browser (Debian's chromium, driven over the DevTools
protocol): the page's slider moves the robot, and the pose the page shows and the pose
the browser renders both equal urdfkit's FK; screenshots are not blank; --watch reloads.

Every wait has a timeout, and the browser and the servers are always stopped (module
fixtures with ``finally``).  ``URDFKIT_UPDATE_SCREENSHOTS=1`` writes the screenshots to
docs/images/ (the pictures of docs/viewer.md); otherwise they go to a temporary folder.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import os
import shutil
import socket
import subprocess
import tempfile
import time
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import urdfkit
from conftest import ROOT

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                      "--no-first-run", "--disable-background-networking",
                      "--disable-component-update", "--disable-sync",
                      "--enable-unsafe-swiftshader", "--window-size=1100,760",
                      "--hide-scrollbars", "--mute-audio")
SHOTS = ROOT / "docs" / "images" if os.environ.get("URDFKIT_UPDATE_SCREENSHOTS") else None

needs_browser = pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed (apt-get install chromium "
    "chromium-driver; .ci/run does this)")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_for(predicate: Callable[[], Any], timeout: float, what: str,
             interval: float = 0.05) -> Any:
    """Poll ``predicate`` until it returns something truthy; fail after ``timeout`` s."""
    end = time.monotonic() + timeout
    last: Any = None
    while time.monotonic() < end:
        last = predicate()
        if last:
            return last
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout} s waiting for {what} (last: {last!r})")


class Page:
    """One browser tab over the DevTools protocol (websockets, synchronous)."""

    def __init__(self, ws_url: str) -> None:
        from websockets.sync.client import connect

        self.ws = connect(ws_url, max_size=None, open_timeout=10, close_timeout=2)
        self.n = 0

    def call(self, method: str, timeout: float = 20.0, **params: Any) -> dict[str, Any]:
        self.n += 1
        ident = self.n
        self.ws.send(json.dumps({"id": ident, "method": method, "params": params}))
        end = time.monotonic() + timeout
        while True:
            left = end - time.monotonic()
            if left <= 0:
                raise AssertionError(f"DevTools {method} did not answer in {timeout} s")
            msg = json.loads(self.ws.recv(timeout=left))
            if msg.get("id") == ident:
                if "error" in msg:
                    raise AssertionError(f"DevTools {method}: {msg['error']}")
                return dict(msg.get("result", {}))

    def js(self, expression: str) -> Any:
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                      awaitPromise=True)
        if "exceptionDetails" in r:
            raise AssertionError(f"page script failed: {r['exceptionDetails']}")
        return r["result"].get("value")

    def open(self, url: str) -> None:
        self.call("Page.navigate", url=url)
        wait_for(lambda: self.js("document.readyState") == "complete", 20, "the page")

    def click(self, x: float, y: float) -> None:
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left",
                      clickCount=1)

    def screenshot(self) -> bytes:
        return base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])

    def close(self) -> None:
        self.ws.close()


# JavaScript: the value of the text input whose label is ``label`` (viser renders a
# label and its input in one row), and the slider track of a slider by label.
_FIND_ROW = """
(label) => {
  const labels = Array.from(document.querySelectorAll('label, p, div'))
    .filter(e => e.childElementCount === 0 && e.textContent.trim() === label);
  for (const l of labels) {
    let row = l;
    for (let k = 0; k < 5 && row; k++) {
      row = row.parentElement;
      if (row && row.querySelector('input, [class*=Slider-root]')) return row;
    }
  }
  return null;
}
"""


def field(page: Page, label: str) -> str:
    value = page.js("(() => { const row = (" + _FIND_ROW + ")(" + json.dumps(label) + ");"
                    " const i = row && row.querySelector('input');"
                    " return i ? i.value : null; })()")
    assert value is not None, f"no input labelled {label!r} on the page"
    return str(value)


def slider_track(page: Page, label: str) -> tuple[float, float, float, float]:
    rect = page.js("(() => { const row = (" + _FIND_ROW + ")(" + json.dumps(label) + ");"
                   " const t = row && row.querySelector('[class*=Slider-track]');"
                   " if (!t) return null; const r = t.getBoundingClientRect();"
                   " return [r.x, r.y, r.width, r.height]; })()")
    assert rect is not None, f"no slider labelled {label!r} on the page"
    return (float(rect[0]), float(rect[1]), float(rect[2]), float(rect[3]))


# The pose the browser renders: the three.js world matrix of a scene node, relative to
# viser's root node (which turns z-up into three.js's y-up).
_RENDERED = """
(name) => {
  const m = window.__viserMutable;
  if (!m || !m.nodeRefFromName) return null;
  const node = m.nodeRefFromName[name];
  const root = m.nodeRefFromName[''] || m.nodeRefFromName['/'];
  const obj = node && (node.current !== undefined ? node.current : node);
  if (!obj || !obj.matrixWorld) return null;
  obj.updateWorldMatrix(true, false);
  const out = {node: Array.from(obj.matrixWorld.elements)};
  const robj = root && (root.current !== undefined ? root.current : root);
  if (robj && robj.matrixWorld) { robj.updateWorldMatrix(true, false);
    out.root = Array.from(robj.matrixWorld.elements); }
  return out;
}
"""


def rendered_pose(page: Page, name: str) -> np.ndarray | None:
    got = page.js(f"({_RENDERED})({json.dumps(name)})")
    if not got:
        return None
    node = np.array(got["node"]).reshape(4, 4).T  # three.js stores column-major
    root = np.array(got["root"]).reshape(4, 4).T if "root" in got else np.eye(4)
    out: np.ndarray = np.linalg.inv(root) @ node
    return out


def pixel_stats(png: bytes) -> tuple[float, int]:
    """Variance of the grey levels and the number of distinct colours of an image."""
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.float64)
    grey = img.mean(axis=2)
    colours = len(np.unique(img.reshape(-1, 3).astype(np.int64) @ [65536, 256, 1]))
    return float(grey.var()), colours


def save_shot(png: bytes, name: str, tmp: Path) -> Path:
    folder = SHOTS if SHOTS is not None else tmp
    folder.mkdir(parents=True, exist_ok=True)
    out = folder / name
    out.write_bytes(png)
    return out


@pytest.fixture(scope="module")
def browser() -> Iterator[Callable[[], Page]]:
    """A headless chromium for the whole module; yields a function opening a new tab."""
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (apt-get install chromium chromium-driver)")
    profile = tempfile.mkdtemp(prefix="urdfkit-chromium-")
    proc = subprocess.Popen([CHROMIUM, *CHROMEDRIVER_FLAGS, f"--user-data-dir={profile}",
                             "--remote-debugging-port=0", "about:blank"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    pages: list[Page] = []
    try:
        active = Path(profile) / "DevToolsActivePort"

        def port() -> int | None:
            if proc.poll() is not None:
                raise AssertionError(f"chromium exited with {proc.returncode}")
            text = active.read_text() if active.exists() else ""
            return int(text.split()[0]) if text.split() else None

        devtools = wait_for(port, 30, "chromium's DevTools port")

        def new_page() -> Page:
            req = urllib.request.Request(f"http://127.0.0.1:{devtools}/json/new?about:blank",
                                         method="PUT")
            with urllib.request.urlopen(req, timeout=10) as r:
                target = json.load(r)
            page = Page(target["webSocketDebuggerUrl"])
            page.call("Page.enable")
            page.call("Emulation.setDeviceMetricsOverride", width=1100, height=760,
                      deviceScaleFactor=1, mobile=False)
            pages.append(page)
            return page

        yield new_page
    finally:
        for page in pages:
            try:
                page.close()
            except Exception:
                pass
        proc.kill()
        proc.wait(timeout=10)
        shutil.rmtree(profile, ignore_errors=True)


@pytest.fixture()
def serve() -> Iterator[Callable[..., Any]]:
    """Start viewers on free ports on 127.0.0.1; every one is closed afterwards."""
    from urdfkit.view import view

    started: list[Any] = []

    def start(robot: Any, **kwargs: Any) -> Any:
        v = view(robot, host="127.0.0.1", port=free_port(), **kwargs)
        started.append(v)
        return v

    try:
        yield start
    finally:
        for v in started:
            v.close()


def open_viewer(page: Page, url: str, ready_label: str) -> None:
    page.open(url)
    wait_for(lambda: page.js(f"!!({_FIND_ROW})({json.dumps(ready_label)})"), 30,
             f"the panel ({ready_label!r})")
