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
import math
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES, ROOT, erd_file, load_quiet

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                      "--no-first-run", "--disable-background-networking",
                      "--disable-component-update", "--disable-sync",
                      "--enable-unsafe-swiftshader", "--window-size=1000,700",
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
        if isinstance(last, np.ndarray) or bool(last):  # an array (a pose) counts as found
            return last
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout} s waiting for {what} (last: {last!r})")


class Page:
    """One browser tab over the DevTools protocol (websockets, synchronous)."""

    def __init__(self, ws_url: str) -> None:
        from websockets.sync.client import connect

        self.ws = connect(ws_url, max_size=None, open_timeout=10, close_timeout=2)
        self.n = 0
        self.requests: list[str] = []  # every URL the page asked for (Network domain)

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
            if msg.get("method") == "Network.requestWillBeSent":
                self.requests.append(str(msg["params"]["request"]["url"]))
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
        self.call("Input.dispatchMouseEvent", type="mouseMoved", x=x, y=y)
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
    .filter(e => e.childElementCount === 0 && e.textContent.trim() === label
            && e.getBoundingClientRect().width > 0);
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


def click_slider(page: Page, label: str, fraction: float, moved: Callable[[], Any],
                 timeout: float = 30.0) -> Any:
    """Click a slider's track ``fraction`` along until ``moved()`` says it moved (the
    panel may still be laying itself out when the first click lands)."""
    end = time.monotonic() + timeout
    while True:
        # wait for the track to stop moving (the folders open with an animation)
        rect, same = slider_track(page, label), 0
        while same < 2 and time.monotonic() < end:
            time.sleep(0.15)
            rect, before = slider_track(page, label), rect
            same = same + 1 if rect == before else 0
        x, y, w, h = rect
        page.click(x + fraction * w, y + h / 2)
        try:
            return wait_for(moved, min(3.0, max(end - time.monotonic(), 0.1)),
                            f"slider {label!r} to move")
        except AssertionError:
            if time.monotonic() > end:
                raise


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
    if SHOTS is None:
        out.write_bytes(png)
        return out
    from PIL import Image  # for the docs: 800 px wide, 256 colours (small files)

    img = Image.open(io.BytesIO(png)).convert("RGB")
    img = img.resize((800, round(img.height * 800 / img.width)), Image.Resampling.LANCZOS)
    img.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(out, optimize=True)
    return out


@pytest.fixture(scope="module")
def browser() -> Iterator[Callable[[], Page]]:
    """A headless chromium for the whole module; yields a function opening a new tab."""
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (apt-get install chromium chromium-driver)")
    profile = tempfile.mkdtemp(prefix="urdfkit-chromium-")
    proc = subprocess.Popen([CHROMIUM, *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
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
            page.call("Network.enable")
            page.call("Emulation.setDeviceMetricsOverride", width=1000, height=700,
                      deviceScaleFactor=1, mobile=False)
            pages.append(page)
            return page

        yield new_page
    finally:
        for page in pages:
            with contextlib.suppress(Exception):  # a dead tab must not hide the error
                page.close()
        proc.kill()
        proc.wait(timeout=10)
        shutil.rmtree(profile, ignore_errors=True)


@pytest.fixture()
def serve() -> Iterator[Callable[..., Any]]:
    """Start viewers on free ports on 127.0.0.1; every one is closed afterwards."""
    from urdfkit.view import view

    started: list[Any] = []

    def start(robot: Any, q: Any = None, **kwargs: Any) -> Any:
        v = view(robot, q, host="127.0.0.1", port=free_port(), **kwargs)
        started.append(v)
        # shadows cost most of a software-rendered frame (headless chromium has no GPU)
        v.server.scene.configure_default_lights(cast_shadow=False)
        return v

    try:
        yield start
    finally:
        for v in started:
            v.close()


def open_viewer(page: Page, url: str, ready_label: str) -> None:
    page.open(url)
    wait_for(lambda: page.js(f"!!({_FIND_ROW})({json.dumps(ready_label)})"
                             " && !!document.querySelector('.urdfkit-diagnostics')"), 30,
             f"the panel ({ready_label!r})")


def q_field(page: Page) -> np.ndarray:
    return np.array([float(v) for v in field(page, "q").split(",")])


def numbers(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.split(",")])


def planar2_end(q1: float, q2: float) -> np.ndarray:
    # Hand calculation: two 1 m links turning about z, end = R(q1) [1 + R(q2) [1, 0]].
    return np.array([math.cos(q1) + math.cos(q1 + q2), math.sin(q1) + math.sin(q1 + q2), 0.0])


def link_node(viewer: Any, link: str) -> str:
    return f"/urdfkit/links/{viewer.robot.tree().link_index(link)}"


def dismiss_notifications(page: Page) -> None:
    page.js("document.querySelectorAll('[class*=Notification-root]')"
            ".forEach(e => e.remove())")


# -- in the browser ---------------------------------------------------------------------

@needs_browser
def test_slider_in_the_page_moves_the_robot_to_urdfkits_fk(
        browser: Callable[[], Page], serve: Callable[..., Any], tmp_path: Path) -> None:
    viewer = serve(EXAMPLES / "planar2.urdf")
    page = browser()
    open_viewer(page, viewer.url, "xyz (m)")
    assert np.allclose(numbers(field(page, "xyz (m)")), [2.0, 0.0, 0.0], atol=1e-6)

    # Click the q2 slider's track three quarters along: its range is -pi..pi
    # (continuous joint), so q2 lands near -pi + 0.75 * 2 pi = pi/2.
    q = click_slider(page, "q2", 0.75,
                     lambda: (lambda v: v if abs(v[1]) > 0.1 else None)(q_field(page)))
    assert q[0] == 0.0
    assert abs(q[1] - math.pi / 2) < 0.15
    assert np.allclose(viewer.q, q, atol=1e-12)

    expected = planar2_end(q[0], q[1])
    wait_for(lambda: np.allclose(numbers(field(page, "xyz (m)")), expected, atol=2e-6), 10,
             "the pose shown to follow q")
    T = viewer.robot.fk(q, link="end")
    assert np.allclose(T[:3, 3], expected, atol=1e-12)
    # rpy shown is yaw q2 (hand: a rotation about z by q1 + q2)
    assert np.allclose(numbers(field(page, "rpy (rad)")), [0.0, 0.0, q[1]], atol=2e-6)
    # what the browser renders: three.js's world matrix of the end link's frame
    rendered = wait_for(lambda: (lambda R: R if R is not None and np.allclose(
        R[:3, 3], expected, atol=1e-5) else None)(rendered_pose(page, link_node(viewer, "end"))),
        10, "the rendered end frame to move")
    assert np.allclose(rendered, T, atol=1e-5)

    # the page's "Zero" button takes the robot back to q = 0: the end at (2, 0, 0)
    rect = page.js("(() => { const b = Array.from(document.querySelectorAll('button'))"
                   ".find(e => e.textContent.trim() === 'Zero'); if (!b) return null;"
                   " const r = b.getBoundingClientRect(); return [r.x, r.y, r.width, r.height];"
                   " })()")
    assert rect is not None, "no Zero button on the page"
    page.click(rect[0] + rect[2] / 2, rect[1] + rect[3] / 2)
    wait_for(lambda: np.allclose(numbers(field(page, "xyz (m)")), [2.0, 0.0, 0.0],
                                 atol=2e-6), 10, "the Zero button")
    assert np.allclose(viewer.q, [0.0, 0.0])
    viewer.set_q(q)  # back where the slider put it, for the screenshot

    # nothing came from anywhere but the viewer's own server (no downloads at run time)
    page.js("1")  # flush the DevTools events received so far
    foreign = [u for u in page.requests if not u.startswith((viewer.url, "data:", "blob:",
                                                             "ws://127.0.0.1"))]
    assert page.requests and not foreign, foreign

    dismiss_notifications(page)
    time.sleep(0.3)
    png = page.screenshot()
    variance, colours = pixel_stats(png)
    assert variance > 50.0 and colours > 50, (variance, colours)  # not a blank page
    save_shot(png, "viewer-planar2.png", tmp_path)


@needs_browser
def test_mesh_robot_renders_its_meshes(browser: Callable[[], Page], serve: Callable[..., Any],
                                       tmp_path: Path) -> None:
    # Solo-12 (a quadruped, 17 STL meshes), legs bent: hip flexion 0.6, knee -1.2
    path = erd_file("solo12.urdf")
    q = [0.0, 0.6, -1.2] * 2 + [0.0, -0.6, 1.2] * 2
    viewer = serve(path, q)
    robot = viewer.robot
    assert viewer.skipped == []  # every mesh resolved and read
    n_visuals = sum(len(lk.visuals) for lk in robot.links)
    assert n_visuals == 17
    page = browser()
    open_viewer(page, viewer.url, "xyz (m)")
    names = wait_for(lambda: (lambda k: k if sum("/visual" in n for n in k) == n_visuals
                              else None)(page.js("Object.keys(window.__viserMutable"
                                                 ".nodeRefFromName)")), 30, "the meshes")
    assert sum("/collision" in n for n in names) == sum(len(lk.collisions)
                                                        for lk in robot.links)
    T = load_quiet(path).fk(q, link="FL_FOOT")
    assert np.allclose(numbers(field(page, "xyz (m)")), T[:3, 3], atol=2e-6)
    rendered = wait_for(lambda: rendered_pose(page, link_node(viewer, "FL_FOOT")), 10,
                        "the rendered FL_FOOT")
    assert np.allclose(rendered, T, atol=1e-5)
    dismiss_notifications(page)
    time.sleep(0.3)
    png = page.screenshot()
    variance, colours = pixel_stats(png)
    assert variance > 50.0 and colours > 50, (variance, colours)
    save_shot(png, "viewer-solo12.png", tmp_path)


_WATCHED = """<?xml version="1.0"?>
<robot name="watched">
  <link name="base"/>
  <link name="tip"/>
  <joint name="j" type="revolute">
    <parent link="base"/>
    <child link="tip"/>
    <origin xyz="{length} 0 0"/>
    <axis xyz="0 0 2"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
</robot>
"""


@needs_browser
def test_watch_reloads_keeping_the_slider_and_survives_a_broken_file(
        browser: Callable[[], Page], serve: Callable[..., Any], tmp_path: Path) -> None:
    path = tmp_path / "watched.urdf"
    path.write_text(_WATCHED.format(length="1"), encoding="utf-8")
    viewer = serve(path, watch=True, interval=0.1)
    page = browser()
    open_viewer(page, viewer.url, "xyz (m)")
    # the document's diagnostics, each with its line: the axis of length 2 (line 9)
    diag = page.js("Array.from(document.querySelectorAll('.urdfkit-diagnostic'))"
                   ".map(e => e.textContent)")
    assert any(f"{path}:9: warning: [non-unit-axis]" in d for d in diag), diag

    # -1.5 + 0.9 * 3 = 1.2 rad
    q = click_slider(page, "j", 0.9,
                     lambda: (lambda v: v if abs(v[0]) > 0.1 else None)(q_field(page)))
    assert abs(q[0] - 1.2) < 0.1
    # the tip sits at the joint origin (rotation about z leaves it there): (1, 0, 0)
    assert np.allclose(numbers(field(page, "xyz (m)")), [1.0, 0.0, 0.0], atol=2e-6)

    path.write_text(_WATCHED.format(length="2.5"), encoding="utf-8")
    wait_for(lambda: np.allclose(numbers(field(page, "xyz (m)")), [2.5, 0.0, 0.0],
                                 atol=2e-6), 15, "the reloaded robot")
    assert np.allclose(q_field(page), q, atol=1e-12)  # the slider value was kept
    rpy = numbers(field(page, "rpy (rad)"))
    assert abs(rpy[2] - q[0]) < 2e-6  # still turned by q

    path.write_text(_WATCHED.format(length="oops"), encoding="utf-8")
    err = wait_for(lambda: page.js("(() => { const e = document.querySelector("
                                   "'.urdfkit-reload-error'); return e && e.textContent; })()"),
                   15, "the reload error")
    assert f"{path}:8: error: [bad-number]" in err, err  # the <origin> line
    assert np.allclose(numbers(field(page, "xyz (m)")), [2.5, 0.0, 0.0], atol=2e-6)
    assert viewer.robot.joint("j").origin.xyz == (2.5, 0.0, 0.0)  # the last good robot


@needs_browser
def test_export_is_one_file_that_renders_offline(browser: Callable[[], Page], tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    from urdfkit.cli import main

    out = tmp_path / "planar2.html"
    code = main(["view", str(EXAMPLES / "planar2_visual.urdf"), "--q", "0,pi/2",
                 "--port", str(free_port()), "--export", str(out)])
    assert code == 0
    assert f"wrote {out}" in capsys.readouterr().out
    text = out.read_text(encoding="utf-8")
    assert "__VISER_EMBED_DATA__" in text
    urls = set(re.findall(r"https?://[A-Za-z0-9./_-]+", text))
    assert urls <= {"http://www.w3.org/2000/svg"}, urls  # nothing to fetch
    page = browser()
    page.requests.clear()
    page.open(out.as_uri())
    names = wait_for(lambda: page.js("window.__viserMutable && Object.keys(window."
                                     "__viserMutable.nodeRefFromName)"), 30, "the scene")
    assert "/urdfkit/links/3" in names and any("/visual" in n for n in names)
    # the exported end frame is where FK puts it at q = (0, pi/2): (1, 1, 0) by hand
    rendered = wait_for(lambda: rendered_pose(page, "/urdfkit/links/3"), 10, "the frame")
    assert np.allclose(rendered[:3, 3], planar2_end(0.0, math.pi / 2), atol=1e-5)
    assert all(u.startswith(("file:", "data:", "blob:")) for u in page.requests), \
        page.requests
    png = page.screenshot()
    variance, colours = pixel_stats(png)
    assert variance > 20.0 and colours > 20, (variance, colours)


# -- the viewer without a browser --------------------------------------------------------

_ALL_TYPES = """<robot name="all">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <link name="e"><visual><geometry><box size="0.1 0.2 0.3"/></geometry></visual>
    <collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="float" type="floating"><parent link="base"/><child link="a"/></joint>
  <joint name="plane" type="planar"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="turn" type="continuous"><parent link="c"/><child link="d"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/></joint>
  <joint name="follow" type="revolute"><parent link="d"/><child link="e"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1"
    velocity="1"/><mimic joint="turn" multiplier="-2" offset="0.1"/></joint>
</robot>
"""


def rot(axis: str, t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    m = {"x": [[1, 0, 0], [0, c, -s], [0, s, c]], "y": [[c, 0, s], [0, 1, 0], [-s, 0, c]],
         "z": [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[axis]
    return np.array(m, dtype=float)


def frame_pose(handle: Any) -> np.ndarray:
    w, x, y, z = handle.wxyz
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, handle.position
    return T


def test_every_joint_type_has_its_sliders_and_moves_by_urdfkits_fk(
        serve: Callable[..., Any], tmp_path: Path) -> None:
    path = tmp_path / "all.urdf"
    path.write_text(_ALL_TYPES, encoding="utf-8")
    viewer = serve(path)
    labels = [s.label for s in viewer._sliders]
    # floating: x, y, z and roll, pitch, yaw; planar: x, y, angle; mimic "follow": none
    assert labels == ["float.x", "float.y", "float.z", "float.roll", "float.pitch",
                      "float.yaw", "plane.x", "plane.y", "plane.angle", "slide", "turn"]
    slide = viewer._sliders[labels.index("slide")]
    assert (slide.lower, slide.upper) == (0.0, 0.5)
    turn = viewer._sliders[labels.index("turn")]
    assert (turn.lower, turn.upper) == (-math.pi, math.pi)  # continuous: -pi..pi

    values = {"float.x": 0.3, "float.y": -0.2, "float.z": 0.5, "float.roll": 0.4,
              "float.pitch": -0.3, "float.yaw": 1.1, "plane.x": 0.25, "plane.y": -0.4,
              "plane.angle": 0.7, "slide": 0.2, "turn": 0.6}
    for s, h in zip(viewer._sliders, viewer._slider_handles, strict=True):
        h.value = values[s.label]  # as the page does: one slider at a time
    q = viewer.q
    # the floating joint's quaternion is roll-pitch-yaw's: Rz(yaw) Ry(pitch) Rx(roll)
    R_float = rot("z", 1.1) @ rot("y", -0.3) @ rot("x", 0.4)
    assert np.allclose(viewer.robot.fk(q, link="a")[:3, :3], R_float, atol=1e-12)

    # Hand-composed chain: float, planar (x, y in the plane z=0, angle about z),
    # prismatic along x, continuous about y after 1 m up, mimic about z after 1 m along x
    # with angle -2 * turn + 0.1.
    def tf(R: np.ndarray, p: Any) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, p
        return T
    A = tf(R_float, [0.3, -0.2, 0.5])
    B = A @ tf(rot("z", 0.7), [0.25, -0.4, 0.0])
    C = B @ tf(np.eye(3), [0.2, 0.0, 0.0])
    D = C @ tf(rot("y", 0.6), [0.0, 0.0, 1.0])
    E = D @ tf(rot("z", -2 * 0.6 + 0.1), [1.0, 0.0, 0.0])
    expected = {"a": A, "b": B, "c": C, "d": D, "e": E}
    tree = viewer.robot.tree()
    for link, T in expected.items():
        sent = frame_pose(viewer._links[tree.link_index(link)])  # what the page is sent
        assert np.allclose(sent, T, atol=1e-9), link
    # the skeleton: the joint axis of "turn" runs through d's origin along d's y axis
    axes = np.asarray(viewer._axes.points)
    mid = axes.mean(axis=1)
    (k,) = np.flatnonzero(np.linalg.norm(mid - D[:3, 3], axis=1) < 1e-5)  # float32
    direction = axes[k, 1] - axes[k, 0]
    assert np.allclose(np.cross(direction, D[:3, 1]), 0.0, atol=1e-6)
    # and the segment of "follow" goes from d's origin to e's
    segs = np.asarray(viewer._skeleton.points)
    assert any(np.allclose(sg, [D[:3, 3], E[:3, 3]], atol=1e-6) for sg in segs)
    # geometry under its link's frame; the collision toggle
    assert len(viewer._geometry["visual"]) == 1 and viewer._geometry["visual"][0].visible
    (coll,) = viewer._geometry["collision"]
    assert not coll.visible  # hidden until asked for
    viewer._show_collision.value = True
    assert coll.visible and coll.name.startswith(f"/urdfkit/links/{tree.link_index('e')}/")
    # the zero and random buttons
    viewer.zero()
    assert np.allclose(viewer.q, [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0])
    viewer.randomize(rng=3)
    q = viewer.q
    assert 0.0 <= q[10] <= 0.5 and -math.pi <= q[11] <= math.pi
    assert abs(np.linalg.norm(q[3:7]) - 1.0) < 1e-12
    sent = frame_pose(viewer._links[tree.link_index("e")])
    assert np.allclose(sent, viewer.robot.fk(q, link="e"), atol=1e-9)


def test_q_text_and_end_effector_and_notebook(serve: Callable[..., Any]) -> None:
    viewer = serve(EXAMPLES / "planar2.urdf", "0, pi/4")
    assert viewer.end_effector == "end"  # the deepest leaf
    assert np.allclose(viewer.pose()[:3, 3], planar2_end(0.0, math.pi / 4))
    viewer._q_text.value = "q1=90deg"  # typed or pasted into the page's q field
    assert np.allclose(viewer.q, [math.pi / 2, 0.0])
    assert np.allclose(viewer.pose()[:3, 3], [0.0, 2.0, 0.0])
    viewer._q_text.value = "1, 2, 3"  # wrong count: says so, keeps q
    assert "expected" in viewer._q_note.content and np.allclose(viewer.q, [math.pi / 2, 0])
    # the display toggles reach the scene nodes the page draws
    assert all(not h.visible for h in viewer._labels)
    viewer._show_names.value = True
    assert len(viewer._labels) == 4 and all(h.visible for h in viewer._labels)
    viewer._show_frames.value = False
    assert not any(h.show_axes for h in viewer._links)
    viewer._show_skeleton.value = False
    assert not viewer._skeleton.visible and not viewer._axes.visible
    html = viewer._repr_html_()
    assert html.startswith("<iframe") and viewer.url in html


def test_bad_arguments_are_coded_errors(serve: Callable[..., Any]) -> None:
    from urdfkit.errors import BadArgumentError

    with pytest.raises(BadArgumentError) as err:
        serve(EXAMPLES / "planar2.urdf", end_effector="nope")
    assert err.value.code == "unknown-name"
    with pytest.raises(BadArgumentError) as err:
        serve(load_quiet(EXAMPLES / "planar2.urdf"), watch=True)
    assert err.value.code == "bad-argument"
    with pytest.raises(BadArgumentError) as err:
        serve(EXAMPLES / "planar2.urdf", [[0.0, 0.0], [1.0, 1.0]])
    assert err.value.code == "config-count"


def test_cli_errors_have_no_traceback(tmp_path: Path) -> None:
    from urdfkit.cli import main

    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>"
                   "</robot>", encoding="utf-8")
    assert main(["view", str(bad), "--export", str(tmp_path / "x.html")]) == 1
    assert main(["view", str(EXAMPLES / "planar2.urdf"), "--port", "70000"]) == 2
    assert main(["view", str(EXAMPLES / "planar2.urdf"), "--q", "1,2,3", "--port",
                 str(free_port()), "--export", str(tmp_path / "y.html")]) == 2
    assert not (tmp_path / "x.html").exists()


_XACRO_TOP = """<?xml version="1.0"?>
<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="part.xacro"/>
  <link name="base"/>
  <xacro:arm length="1.0"/>
</robot>
"""
_XACRO_PART = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="arm" params="length">
    <link name="tip"/>
    <joint name="j" type="continuous"><parent link="base"/><child link="tip"/>
      <origin xyz="${{length * {scale}}} 0 0"/><axis xyz="0 0 1"/></joint>
  </xacro:macro>
</robot>
"""


def test_watch_sees_a_change_in_an_included_xacro_file(serve: Callable[..., Any],
                                                       tmp_path: Path) -> None:
    top, part = tmp_path / "robot.urdf.xacro", tmp_path / "part.xacro"
    top.write_text(_XACRO_TOP, encoding="utf-8")
    part.write_text(_XACRO_PART.format(scale="1"), encoding="utf-8")
    viewer = serve(top, "0.3", watch=True, interval=0.05)
    assert np.allclose(viewer.pose("tip")[:3, 3], [1.0, 0.0, 0.0])
    part.write_text(_XACRO_PART.format(scale="3"), encoding="utf-8")  # only the include
    wait_for(lambda: viewer.reloads == 1, 20, "the reload")
    assert viewer.error is None
    assert np.allclose(viewer.q, [0.3])  # the slider value was kept
    assert np.allclose(viewer.pose("tip")[:3, 3], [3.0, 0.0, 0.0])  # 1.0 * 3 m


def test_a_robot_without_moving_joints_has_no_sliders(serve: Callable[..., Any]) -> None:
    robot = urdfkit.loads('<robot name="f"><link name="a"/><link name="b"/>'
                          '<joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
                          '<origin xyz="0 0 0.5"/></joint></robot>')
    viewer = serve(robot)
    assert viewer._sliders == [] and viewer.q.shape == (0,)
    assert viewer.end_effector == "b"
    assert np.allclose(viewer.pose()[:3, 3], [0.0, 0.0, 0.5])  # the fixed offset
    viewer.randomize(rng=1)  # nothing to move, and no error
    assert viewer.q.shape == (0,)


def test_cli_serves_the_page_and_stops_on_ctrl_c() -> None:
    import signal

    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "urdfkit", "view",
                             str(EXAMPLES / "planar2.urdf"), "--port", str(port)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT / "src")})
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()  # printed once the server listens
        assert line.startswith(f"urdfkit view: planar2 at http://127.0.0.1:{port} "), line
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=10) as r:
            page = r.read().decode("utf-8", "replace")
        assert page.lstrip().lower().startswith("<!doctype html>")  # viser's own client
        time.sleep(0.2)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
        assert proc.returncode in (0, 130) and "Traceback" not in err, err
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)
