"""Look at a robot in the browser: an interactive viewer on viser (the ``view`` extra).

[`view`][urdfkit.view.view] starts a local web server (viser, which ships its own web client:
nothing is downloaded at run time) and returns a [`Viewer`][urdfkit.view.Viewer].  The page
shows the robot's visual geometry (meshes read through urdfkit's resolver and trimesh;
boxes, cylinders, spheres and capsules drawn exactly), its collision geometry on request,
and a skeleton (each joint's parent-to-child segment and its axis) that stands in for
missing meshes.  Every pose comes from urdfkit's own forward kinematics, so every joint
type moves as urdfkit computes it: planar and floating joints as several sliders (a
floating joint's rotation as roll, pitch, yaw), mimic followers with their leaders.

The side panel has a slider per configuration entry, "Zero" and "Random" buttons, the
configuration ``q`` (editable: paste ``0, pi/4`` or ``q2=45deg``), the end-effector pose,
toggles for link frames, names, visual, collision and skeleton, the kinematic tree as a
collapsible list and the document's diagnostics, each with its line.  With ``watch=True``
the file (and, for xacro, every file it includes) is polled and reloaded when it changes,
keeping the slider values; a reload that fails shows its error in the diagnostics panel
and keeps the last robot that loaded.
"""

from __future__ import annotations

import contextlib
import html
import io
import math
import os
import threading
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._so3 import matrix_to_rpy, quat_to_matrix
from .errors import (
    BAD_ARGUMENT,
    CONFIG_COUNT,
    UNKNOWN_NAME,
    BadArgumentError,
    MissingExtraError,
    URDFError,
    URDFWarning,
    install_hint,
)
from .model import Box, Capsule, Collision, Cylinder, Mesh, Robot, Sphere, Visual
from .model.joint_types import JointKind, joint_spec
from .plot import COLLISION_COLOR, DEFAULT_COLOR, primitive_mesh

if TYPE_CHECKING:
    import viser

    from .kinematics.tree import KinematicTree

__all__ = ["Viewer", "view"]

F64 = NDArray[np.float64]
PathLike = str | os.PathLike[str]

#: Scene-tree name under which everything the viewer draws lives.
ROOT = "/urdfkit"
_SKELETON_COLOR = (60, 60, 60)
_AXIS_COLOR = (230, 140, 0)
_HUGE = 1e9  # limits at least this large count as unlimited (as random_configuration does)
_UNLIMITED = {"rad": math.pi, "m": 1.0, "": 1.0}


@dataclass(slots=True, frozen=True, kw_only=True)
class _Slider:
    """One slider: a configuration entry, or one angle of a floating joint's rotation."""

    joint: str
    label: str
    index: int  # entry of q; for "rpy" the floating joint's first quaternion entry
    angle: int  # -1 for a plain entry, else 0/1/2 = roll/pitch/yaw
    lower: float
    upper: float
    step: float


def _step(span: float) -> float:
    """A round slider step giving about 1000 positions over ``span``."""
    if not math.isfinite(span) or span <= 0:
        return 1e-3
    return float(10.0 ** math.floor(math.log10(span / 1000.0)))


def _sliders(tree: KinematicTree) -> list[_Slider]:
    """The sliders of ``tree``'s configuration, in ``q`` order."""
    out: list[_Slider] = []
    for name in tree.joint_order:
        j = tree.joint_index(name)
        spec = joint_spec(tree.joint_types[j])
        start = int(tree.q_index[j])
        for k, (coord, unit) in enumerate(zip(spec.coordinates, spec.units, strict=True)):
            if spec.quaternion is not None and spec.quaternion <= k < spec.quaternion + 4:
                continue
            lo, hi = float(tree.lower[start + k]), float(tree.upper[start + k])
            if not (abs(lo) < _HUGE and abs(hi) < _HUGE):
                lo, hi = -_UNLIMITED[unit], _UNLIMITED[unit]
            label = name if spec.nq == 1 else f"{name}.{coord}"
            out.append(_Slider(joint=name, label=label, index=start + k, angle=-1,
                               lower=lo, upper=hi, step=_step(hi - lo)))
        if spec.quaternion is not None:
            for a, coord in enumerate(("roll", "pitch", "yaw")):
                out.append(_Slider(joint=name, label=f"{name}.{coord}",
                                   index=start + spec.quaternion, angle=a, lower=-math.pi,
                                   upper=math.pi, step=_step(2 * math.pi)))
    return out


def _rpy_to_quat(rpy: ArrayLike) -> F64:
    """Unit quaternion ``(x, y, z, w)`` of URDF roll, pitch, yaw (R = Rz(y) Ry(p) Rx(r))."""
    r, p, y = (0.5 * float(v) for v in np.asarray(rpy, dtype=np.float64).reshape(3))
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return np.array([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])


def _wxyz(R: F64) -> F64:
    """Unit quaternions ``(..., 4)`` as (w, x, y, z) of rotation matrices ``(..., 3, 3)``."""
    R = np.asarray(R, dtype=np.float64)
    w = np.sqrt(np.maximum(0.0, 1.0 + R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2])) / 2
    x = np.sqrt(np.maximum(0.0, 1.0 + R[..., 0, 0] - R[..., 1, 1] - R[..., 2, 2])) / 2
    y = np.sqrt(np.maximum(0.0, 1.0 - R[..., 0, 0] + R[..., 1, 1] - R[..., 2, 2])) / 2
    z = np.sqrt(np.maximum(0.0, 1.0 - R[..., 0, 0] - R[..., 1, 1] + R[..., 2, 2])) / 2
    x = np.copysign(x, R[..., 2, 1] - R[..., 1, 2])
    y = np.copysign(y, R[..., 0, 2] - R[..., 2, 0])
    z = np.copysign(z, R[..., 1, 0] - R[..., 0, 1])
    q = np.stack([w, x, y, z], axis=-1)
    out: F64 = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return out


def _triangles(faces: Sequence[Sequence[int]]) -> NDArray[np.int64]:
    """Polygon faces as triangles (fans)."""
    tris = [(f[0], f[i], f[i + 1]) for f in faces for i in range(1, len(f) - 1)]
    return np.asarray(tris, dtype=np.int64).reshape(-1, 3)


def _rgb(rgba: Sequence[float]) -> tuple[int, int, int]:
    return (round(255 * rgba[0]), round(255 * rgba[1]), round(255 * rgba[2]))


def _material_rgba(robot: Robot, visual: Visual) -> tuple[float, float, float, float] | None:
    """A visual's colour (the top-level material of its name, else inline), or None."""
    mat = visual.material
    if mat is None:
        return None
    if mat.name:
        try:
            top = robot.material(mat.name)
        except KeyError:
            top = None
        if top is not None and top.rgba is not None:
            return _clip(top.rgba)
    return _clip(mat.rgba) if mat.rgba is not None else None


def _clip(rgba: Sequence[float]) -> tuple[float, float, float, float]:
    r, g, b, a = (min(max(float(x), 0.0), 1.0) if math.isfinite(x) else 1.0 for x in rgba)
    return (r, g, b, a)


def _end_effector(tree: KinematicTree) -> str:
    """The deepest leaf (the first in document order among equals)."""
    leaves = tree.leaves or (tree.root,)
    return max(leaves, key=lambda name: (len(tree.ancestors(name)),
                                         -tree.link_index(name)))


def _pose_text(T: F64) -> tuple[str, str, str]:
    """Position (m), roll-pitch-yaw (rad) and quaternion (x y z w) of a pose, as text."""
    xyz = ", ".join(f"{v:.6f}" for v in T[:3, 3])
    rpy = ", ".join(f"{v:.6f}" for v in matrix_to_rpy(T[:3, :3]))
    w, x, y, z = _wxyz(T[:3, :3])
    quat = ", ".join(f"{v:.6f}" for v in (x, y, z, w))
    return xyz, rpy, quat


def _tree_html(tree: KinematicTree) -> str:
    """The kinematic tree as nested ``<details>`` lists (collapsible), joints named."""
    def node(link: str) -> str:
        joint = tree.parent_joint(link)
        label = html.escape(link)
        if joint is not None:
            jt = tree.joint_types[tree.joint_index(joint)]
            label += f" <small>({html.escape(joint)}: {html.escape(str(jt.value))})</small>"
        kids = tree.child_links(link)
        if not kids:
            return f"<li>{label}</li>"
        inner = "".join(node(c) for c in kids)
        return (f"<li><details open><summary>{label}</summary>"
                f"<ul style='margin:0;padding-left:1em'>{inner}</ul></details></li>")
    return (f"<ul class='urdfkit-tree' style='margin:0;padding-left:0.5em;font-size:0.85em'>"
            f"{node(tree.root)}</ul>")


def _diagnostics_html(lines: Sequence[str], error: str | None) -> str:
    parts: list[str] = []
    if error is not None:
        parts.append("<div class='urdfkit-reload-error' style='color:#c92a2a'><b>reload "
                     f"failed</b>, showing the last robot that loaded:<br>{error}</div>")
    if lines:
        parts.append("".join(f"<div class='urdfkit-diagnostic'>{ln}</div>" for ln in lines))
    elif error is None:
        parts.append("<div class='urdfkit-no-diagnostics'>no diagnostics</div>")
    return ("<div class='urdfkit-diagnostics' style='font-family:monospace;font-size:0.78em;"
            "white-space:pre-wrap;word-break:break-all'>" + "".join(parts) + "</div>")


def _escape_lines(diags: Sequence[Any]) -> list[str]:
    return [html.escape(str(d)) for d in diags]


class Viewer:
    """A robot shown in the browser; made by [`view`][urdfkit.view.view].

    The viewer holds the current robot (the last that loaded) and its configuration;
    it can be moved from Python ([`set_q`][urdfkit.view.Viewer.set_q]), exported as one
    offline HTML file ([`to_html`][urdfkit.view.Viewer.to_html]) and displayed inline in
    a notebook (its ``_repr_html_`` is an iframe of the page).  Close it with
    [`close`][urdfkit.view.Viewer.close] (or use it as a context manager).
    """

    def __init__(self, server: viser.ViserServer, robot: Robot, *,
                 source: Path | None, load: Callable[[], tuple[Robot, tuple[str, ...]]] | None,
                 watched: tuple[str, ...], collision: bool, end_effector: str | None,
                 watch: bool, interval: float) -> None:
        self.server = server
        self._lock = threading.RLock()
        self._quiet = 0
        self._source = source
        self._load = load
        self._watched = watched
        self._robot = robot
        self._tree = robot.tree()
        self._q: F64 = self._neutral(self._tree)
        self._sliders: list[_Slider] = []
        self._slider_handles: list[Any] = []
        self._links: list[Any] = []
        self._labels: list[Any] = []
        self._geometry: dict[str, list[Any]] = {"visual": [], "collision": []}
        self._skeleton: Any = None
        self._axes: Any = None
        self._axes_local: list[tuple[int, F64]] = []
        self._axis_len = 0.1
        self._joint_folder: Any = None
        self._error: str | None = None
        self._stop = threading.Event()
        self._watcher: threading.Thread | None = None
        self.reloads = 0
        """How many times the robot was reloaded from its file (successful reloads)."""
        self.skipped: list[str] = []
        """Meshes that could not be drawn, each ``"link: filename (reason)"``."""
        self._build_gui(collision, end_effector)
        self._build_robot(self._q, first=True)
        if watch:
            if self._source is None:
                raise BadArgumentError("watch needs a robot loaded from a file (give a path)",
                                       code=BAD_ARGUMENT)
            self._mtimes = self._stat()
            self._watcher = threading.Thread(target=self._watch, args=(interval,),
                                             name="urdfkit-view-watch", daemon=True)
            self._watcher.start()

    # -- public -----------------------------------------------------------------------
    @property
    def robot(self) -> Robot:
        """The robot shown (the last one that loaded)."""
        return self._robot

    @property
    def q(self) -> F64:
        """The configuration shown, in ``robot.joint_order`` (a copy), rad or m."""
        with self._lock:
            out: F64 = np.array(self._q, dtype=np.float64)
            return out

    @property
    def url(self) -> str:
        """The page's address, ``http://HOST:PORT``."""
        return f"http://{self.server.get_host()}:{self.server.get_port()}"

    @property
    def port(self) -> int:
        """The port the server listens on."""
        return int(self.server.get_port())

    @property
    def end_effector(self) -> str:
        """The link whose pose the panel shows."""
        return str(self._ee.value)

    @property
    def error(self) -> str | None:
        """The last reload's error (None after a reload that worked)."""
        return self._error

    def pose(self, link: str | None = None) -> F64:
        """The shown pose (4, 4) of ``link`` (default: the end effector), root frame, m."""
        with self._lock:
            out: F64 = np.asarray(self._tree.robot.fk(self._q, link=link or self.end_effector))
            return out

    def set_q(self, q: ArrayLike | Mapping[str, float] | str) -> None:
        """Move the robot: a configuration ``(dof,)``, a ``{joint: value}`` mapping or
        text as ``urdfkit fk --q`` reads it (``"0, pi/4"``, ``"q2=45deg"``)."""
        with self._lock:
            self._set_q(self._configuration(q))

    def zero(self) -> None:
        """The neutral configuration (zero, identity rotations)."""
        with self._lock:
            self._set_q(self._neutral(self._tree))

    def randomize(self, rng: np.random.Generator | int | None = None) -> None:
        """A random configuration inside the joint limits (angles without limits in
        [-pi, pi], translations without limits in [-1, 1] m)."""
        from .kinematics.forward import random_configuration

        with self._lock:
            q = random_configuration(self._tree, rng=rng)
            lo = np.array([s.lower for s in self._sliders if s.angle < 0])
            hi = np.array([s.upper for s in self._sliders if s.angle < 0])
            idx = [s.index for s in self._sliders if s.angle < 0]
            q[idx] = np.clip(q[idx], lo, hi)
            self._set_q(q)

    def reload(self) -> bool:
        """Load the file again, keeping the slider values of joints that remain.

        Returns True when it loaded; on failure the error is shown in the diagnostics
        panel (and kept in [`error`][urdfkit.view.Viewer.error]) and the last robot stays.
        """
        if self._load is None:
            raise BadArgumentError("reload needs a robot loaded from a file (give a path)",
                                   code=BAD_ARGUMENT)
        try:
            robot, watched = self._load()
            tree = robot.tree()
        except URDFError as err:
            lines = _escape_lines(err.diagnostics) or [html.escape(f"[{err.code}] {err}")]
            with self._lock:
                self._error = "<br>".join(lines)
                self._diag.content = _diagnostics_html(_escape_lines(self._robot.diagnostics),
                                                       self._error)
            return False
        except OSError as err:
            with self._lock:
                self._error = html.escape(f"cannot read {self._source}: {err}")
                self._diag.content = _diagnostics_html(_escape_lines(self._robot.diagnostics),
                                                       self._error)
            return False
        with self._lock:
            old = {s.label: h.value for s, h in zip(self._sliders, self._slider_handles, strict=True)}
            self._robot, self._tree, self._watched = robot, tree, watched
            self._error = None
            self._remove_robot()
            self._build_joint_sliders(old)
            self._q = self._from_sliders()
            self._build_robot(self._q)
            self.reloads += 1
        return True

    def to_html(self, *, dark_mode: bool = False) -> str:
        """The current scene as one self-contained HTML document (viser's client with
        the scene embedded), which opens offline; the panel's controls are not in it."""
        with self._lock:
            return str(self.server.scene.as_html(dark_mode=dark_mode))

    def export(self, path: PathLike, *, dark_mode: bool = False) -> Path:
        """Write [`to_html`][urdfkit.view.Viewer.to_html] to ``path``; returns the path."""
        out = Path(path)
        out.write_text(self.to_html(dark_mode=dark_mode), encoding="utf-8")
        return out

    def wait(self, timeout: float | None = None) -> None:
        """Block until [`close`][urdfkit.view.Viewer.close] (or ``timeout`` seconds)."""
        self._stop.wait(timeout)

    def close(self) -> None:
        """Stop watching and stop the server (idempotent)."""
        self._stop.set()
        if self._watcher is not None and self._watcher is not threading.current_thread():
            self._watcher.join(timeout=5.0)
        with contextlib.suppress(Exception), contextlib.redirect_stdout(io.StringIO()):
            self.server.stop()  # (viser's shutdown races are not the caller's)

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _repr_html_(self) -> str:
        return (f"<iframe src='{html.escape(self.url)}' style='width:100%;height:520px;"
                "border:1px solid #ddd' title='urdfkit viewer'></iframe>")

    def __repr__(self) -> str:
        return f"Viewer({self._robot.name!r}, url={self.url!r}, dof={self._tree.dof})"

    # -- configuration ----------------------------------------------------------------
    @staticmethod
    def _neutral(tree: KinematicTree) -> F64:
        from .kinematics.forward import neutral

        return np.array(neutral(tree), dtype=np.float64)

    def _configuration(self, q: ArrayLike | Mapping[str, float] | str) -> F64:
        from .kinematics.configuration import parse_configuration
        from .kinematics.forward import as_configuration

        if isinstance(q, str):
            return np.array(parse_configuration(self._tree, q), dtype=np.float64)
        out = np.array(as_configuration(self._tree, q), dtype=np.float64)
        if out.shape != (self._tree.dof,):
            raise BadArgumentError(f"the viewer shows one configuration, but q has shape "
                                   f"{out.shape} (expected ({self._tree.dof},))",
                                   code=CONFIG_COUNT)
        return out

    def _from_sliders(self) -> F64:
        q = self._neutral(self._tree)
        rpy: dict[int, list[float]] = {}
        for s, h in zip(self._sliders, self._slider_handles, strict=True):
            if s.angle < 0:
                q[s.index] = float(h.value)
            else:
                rpy.setdefault(s.index, [0.0, 0.0, 0.0])[s.angle] = float(h.value)
        for start, angles in rpy.items():
            q[start:start + 4] = _rpy_to_quat(angles)
        return q

    def _set_q(self, q: F64) -> None:
        """Show ``q`` and put the sliders where it is."""
        self._quiet += 1
        try:
            for s, h in zip(self._sliders, self._slider_handles, strict=True):
                if s.angle < 0:
                    v = float(q[s.index])
                else:
                    v = float(matrix_to_rpy(quat_to_matrix(q[s.index:s.index + 4]))[s.angle])
                h.value = min(max(v, s.lower), s.upper)
        finally:
            self._quiet -= 1
        self._q = np.array(q, dtype=np.float64)
        self._draw()

    def _on_slider(self, _event: object) -> None:
        if self._quiet:
            return
        with self._lock:
            self._q = self._from_sliders()
            self._draw()

    def _on_q_text(self, _event: object) -> None:
        if self._quiet:
            return
        with self._lock:
            text = str(self._q_text.value)
            try:
                q = self._configuration(text)
            except (URDFError, ValueError) as err:
                self._q_note.content = (f"<small style='color:#c92a2a'>"
                                        f"{html.escape(str(err))}</small>")
                return
            self._q_note.content = ""
            self._set_q(q)

    # -- GUI ----------------------------------------------------------------------------
    def _build_gui(self, collision: bool, end_effector: str | None) -> None:
        gui = self.server.gui
        with gui.add_folder("Joints", order=0):
            row = gui.add_button_group("Configuration", ("Zero", "Random"), order=0)
            row.on_click(self._on_buttons)
            self._joint_folder = gui.add_folder("Sliders", order=1)
        self._build_joint_sliders({})
        with gui.add_folder("Pose", order=1):
            self._q_text: Any = gui.add_text("q", "", hint="the configuration in joint order "
                                        "(rad, m); edit or paste one")
            self._q_text.on_update(self._on_q_text)
            self._q_note: Any = gui.add_html("")
            links = list(self._tree.link_names)
            ee = end_effector if end_effector in links else _end_effector(self._tree)
            if end_effector is not None and end_effector not in links:
                raise BadArgumentError(f"no link named {end_effector!r} (links: "
                                       f"{', '.join(links[:12])})", code=UNKNOWN_NAME)
            self._ee: Any = gui.add_dropdown("end effector", links, initial_value=ee)
            self._ee.on_update(lambda _e: self._draw())
            self._xyz: Any = gui.add_text("xyz (m)", "")
            self._rpy: Any = gui.add_text("rpy (rad)", "")
            self._quat: Any = gui.add_text("quat xyzw", "")
        with gui.add_folder("Display", order=2):
            self._show_frames = gui.add_checkbox("link frames", True)
            self._show_names = gui.add_checkbox("link names", False)
            self._show_visual = gui.add_checkbox("visual", True)
            self._show_collision = gui.add_checkbox("collision", collision)
            self._show_skeleton = gui.add_checkbox("skeleton", True)
            for box in (self._show_frames, self._show_names, self._show_visual,
                        self._show_collision, self._show_skeleton):
                box.on_update(lambda _e: self._apply_visibility())
        with gui.add_folder("Tree", order=3, expand_by_default=False):
            self._tree_view: Any = gui.add_html("")
        with gui.add_folder("Diagnostics", order=4):
            self._diag: Any = gui.add_html("")

    def _on_buttons(self, event: Any) -> None:
        value = getattr(event.target, "value", None)
        if value == "Zero":
            self.zero()
        elif value == "Random":
            self.randomize()

    def _build_joint_sliders(self, keep: Mapping[str, float]) -> None:
        gui = self.server.gui
        for h in self._slider_handles:
            h.remove()
        self._sliders = _sliders(self._tree)
        self._slider_handles = []
        self._quiet += 1
        try:
            with self._joint_folder:
                for i, s in enumerate(self._sliders):
                    start = keep.get(s.label, 0.0)
                    start = min(max(float(start), s.lower), s.upper)
                    upper = s.upper if s.upper > s.lower else s.lower + s.step
                    h = gui.add_slider(s.label, min=s.lower, max=upper, step=s.step,
                                       initial_value=start, disabled=s.upper <= s.lower,
                                       order=i)
                    h.on_update(self._on_slider)
                    self._slider_handles.append(h)
        finally:
            self._quiet -= 1

    # -- scene ----------------------------------------------------------------------------
    def _remove_robot(self) -> None:
        # removing a link frame removes its children (name, visuals, collisions)
        for h in [*self._links, self._skeleton, self._axes]:
            if h is not None:
                h.remove()
        self._links, self._labels = [], []
        self._geometry = {"visual": [], "collision": []}
        self._skeleton = self._axes = None
        self.skipped = []

    def _size(self, X: F64) -> float:
        pts = X[:, :3, 3]
        extent = float(np.max(pts.max(axis=0) - pts.min(axis=0))) if len(pts) else 0.0
        return extent if extent > 0 else 1.0

    def _build_robot(self, q: F64, *, first: bool = False) -> None:
        from .kinematics.forward import fk

        scene = self.server.scene
        tree, robot = self._tree, self._robot
        X = np.asarray(fk(tree, q), dtype=np.float64)
        size = self._size(X)
        with self.server.atomic():
            for i, name in enumerate(tree.link_names):
                frame = scene.add_frame(f"{ROOT}/links/{i}", show_axes=True,
                                        axes_length=0.12 * size, axes_radius=0.006 * size,
                                        origin_radius=0.012 * size)
                self._links.append(frame)
                self._labels.append(scene.add_label(f"{ROOT}/links/{i}/name", name,
                                                    visible=False))
            by_name = {lk.name: lk for lk in robot.links}
            for i, name in enumerate(tree.link_names):
                lk = by_name.get(name)
                if lk is None:
                    continue
                for k, item in enumerate(lk.visuals):
                    self._add_geometry(i, name, "visual", k, item)
                for k, coll in enumerate(lk.collisions):
                    self._add_geometry(i, name, "collision", k, coll)
            # the skeleton: each joint's segment from its parent link's origin to its
            # child's, and each moving joint's axis through the child frame (world
            # coordinates, redrawn with q)
            self._skeleton = scene.add_line_segments(
                f"{ROOT}/skeleton", self._segments(X), colors=_SKELETON_COLOR,
                thickness=3.0, thickness_units="screen")
            self._axes_local = [(int(tree.joint_child[j]), np.asarray(tree.axis[j]))
                                for j in range(tree.n_joints)
                                if joint_spec(tree.joint_types[j]).kind is not JointKind.FIXED
                                and joint_spec(tree.joint_types[j]).has_axis]
            self._axis_len = 0.1 * size
            axes = self._axis_segments(X)
            self._axes = scene.add_line_segments(
                f"{ROOT}/axes", axes, colors=_AXIS_COLOR,
                thickness=4.0, thickness_units="screen")
            self._tree_view.content = _tree_html(tree)
            self._diag.content = _diagnostics_html(_escape_lines(robot.diagnostics),
                                                   self._error)
            links = list(tree.link_names)
            ee = self._ee.value if self._ee.value in links else _end_effector(tree)
            self._quiet += 1
            try:
                self._ee.options = links
                self._ee.value = ee
            finally:
                self._quiet -= 1
        self._apply_visibility()
        self._draw()
        if first:
            self._frame_camera(X, size)

    def _frame_camera(self, X: F64, size: float) -> None:
        """Look at the robot's link origins from the front-right, above."""
        pts = X[:, :3, 3]
        centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
        reach = max(size, 0.3)
        cam = self.server.initial_camera
        cam.look_at = centre
        cam.position = centre + reach * np.array([1.3, -1.8, 1.1])
        self._grid = self.server.scene.add_grid(f"{ROOT}/grid", width=3 * reach, height=3 * reach,
                                   cell_size=_round_cell(reach / 5),
                                   position=(centre[0], centre[1], float(pts[:, 2].min())))

    def _axis_segments(self, X: F64) -> F64:
        """Each moving joint's axis as a segment (n, 2, 3) through its child frame, m."""
        if not self._axes_local:
            return np.zeros((1, 2, 3))  # viser draws nothing for a zero-length segment
        c = np.array([k for k, _ in self._axes_local])
        a = np.stack([ax for _, ax in self._axes_local])
        d = self._axis_len * np.einsum("nij,nj->ni", X[c, :3, :3], a)
        p = X[c, :3, 3]
        out: F64 = np.stack([p - d, p + d], axis=1)
        return out

    def _segments(self, X: F64) -> F64:
        t = self._tree
        idx = [j for j in range(t.n_joints) if t.in_tree[j]]
        if not idx:
            return np.zeros((1, 2, 3))  # viser draws nothing for a zero-length segment
        par = X[t.joint_parent[idx], :3, 3]
        chi = X[t.joint_child[idx], :3, 3]
        return np.stack([par, chi], axis=1)

    def _add_geometry(self, i: int, link: str, kind: Literal["visual", "collision"],
                      k: int, item: Visual | Collision) -> None:
        geom = item.geometry
        if geom is None:
            return
        scene = self.server.scene
        name = f"{ROOT}/links/{i}/{kind}{k}"
        T = item.origin.matrix()
        wxyz = _wxyz(T[:3, :3])
        pos = T[:3, 3]
        color = (_material_rgba(self._robot, item) if isinstance(item, Visual)
                 else COLLISION_COLOR)
        opacity = None if kind == "visual" else COLLISION_COLOR[3]
        handle: Any
        if isinstance(geom, Mesh):
            loaded = self._load_mesh(geom)
            if isinstance(loaded, str):
                self.skipped.append(f"{link}: {geom.filename} ({loaded})")
                return
            if kind == "visual" and color is None and _has_texture(loaded):
                handle = scene.add_mesh_trimesh(name, loaded, wxyz=wxyz, position=pos,
                                                cast_shadow=False, receive_shadow=False)
            else:
                rgba = color or DEFAULT_COLOR
                handle = scene.add_mesh_simple(
                    name, np.asarray(loaded.vertices, dtype=np.float32),
                    np.asarray(loaded.faces, dtype=np.uint32), color=_rgb(rgba),
                    opacity=opacity if opacity is not None else
                    (rgba[3] if rgba[3] < 1 else None), wxyz=wxyz, position=pos,
                    side="double", cast_shadow=False, receive_shadow=False)
        elif isinstance(geom, (Box, Cylinder, Sphere, Capsule)):
            verts, faces = primitive_mesh(geom, 32)
            rgba = color or DEFAULT_COLOR
            handle = scene.add_mesh_simple(
                name, verts.astype(np.float32), _triangles(faces).astype(np.uint32),
                color=_rgb(rgba), opacity=opacity if opacity is not None else
                (rgba[3] if rgba[3] < 1 else None), wxyz=wxyz, position=pos, side="double",
                cast_shadow=False, receive_shadow=False)
        else:  # a shape this viewer does not know: say so rather than guess
            self.skipped.append(f"{link}: {type(geom).__name__} (not drawn)")
            return
        self._geometry[kind].append(handle)

    def _load_mesh(self, geom: Mesh) -> Any:
        """The mesh (scaled) as a trimesh object, or the reason it cannot be drawn."""
        from .errors import ResolveError

        try:
            path = self._robot.resolve(geom.filename)
        except ResolveError as err:
            return f"not found: {err}"
        try:
            import trimesh
        except ImportError:
            return f"trimesh is not installed ({install_hint('mesh')})"
        try:
            mesh: Any = trimesh.load(str(path), force="mesh")
        except Exception as err:  # trimesh raises many types
            return f"trimesh cannot read it: {type(err).__name__}: {err}"
        if len(mesh.vertices) == 0 or len(mesh.faces) == 0:
            return "the mesh is empty"
        if geom.scale is not None:
            mesh.apply_scale(np.asarray(geom.scale, dtype=np.float64))
        return mesh

    def _apply_visibility(self) -> None:
        frames = bool(self._show_frames.value)
        for h in self._links:
            h.show_axes = frames
        for h in self._labels:
            h.visible = bool(self._show_names.value)
        for h in self._geometry["visual"]:
            h.visible = bool(self._show_visual.value)
        for h in self._geometry["collision"]:
            h.visible = bool(self._show_collision.value)
        for h in (self._skeleton, self._axes):
            if h is not None:
                h.visible = bool(self._show_skeleton.value)

    def _draw(self) -> None:
        """Move every link frame to urdfkit's FK at the current ``q`` and update the panel."""
        from .kinematics.forward import fk

        with self._lock:
            tree, q = self._tree, self._q
            X = np.asarray(fk(tree, q), dtype=np.float64)
            wxyz = _wxyz(X[:, :3, :3])
            with self.server.atomic():
                for i, h in enumerate(self._links):
                    h.wxyz = wxyz[i]
                    h.position = X[i, :3, 3]
                if self._skeleton is not None:
                    self._skeleton.points = self._segments(X)
                if self._axes is not None:
                    self._axes.points = self._axis_segments(X)
                self._quiet += 1
                try:
                    self._q_text.value = ", ".join(repr(float(v)) for v in q)
                    ee = str(self._ee.value)
                    xyz, rpy, quat = _pose_text(X[tree.link_index(ee)])
                    self._xyz.value, self._rpy.value, self._quat.value = xyz, rpy, quat
                finally:
                    self._quiet -= 1

    # -- watching -----------------------------------------------------------------------
    def _stat(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for f in self._watched:
            try:
                out[f] = os.stat(f).st_mtime_ns
            except OSError:
                out[f] = -1.0
        return out

    def _watch(self, interval: float) -> None:
        while not self._stop.wait(interval):
            now = self._stat()
            if now != self._mtimes:
                self._mtimes = now
                try:
                    self.reload()
                except Exception as err:  # the watcher must not die
                    with self._lock:
                        self._error = html.escape(f"{type(err).__name__}: {err}")
                        self._diag.content = _diagnostics_html(
                            _escape_lines(self._robot.diagnostics), self._error)
                self._mtimes = self._stat()


def _round_cell(x: float) -> float:
    """A round grid cell size (1, 2 or 5 times a power of ten) near ``x``, m."""
    p = 10.0 ** math.floor(math.log10(x))
    return float(min((c * p for c in (1, 2, 5, 10)), key=lambda c: abs(c - x)))


def _has_texture(mesh: Any) -> bool:
    """Whether a trimesh mesh carries a texture (drawn as it is, not in one colour)."""
    return getattr(getattr(mesh, "visual", None), "kind", None) == "texture"


def _loader(path: Path, xacro_args: Mapping[str, str] | None,
            packages: Mapping[str, PathLike] | None
            ) -> Callable[[], tuple[Robot, tuple[str, ...]]]:
    """A function that loads ``path`` quietly and says which files to watch."""
    from .parse import load

    is_xacro = path.name.endswith(".xacro") or bool(xacro_args)
    pk = {k: os.fspath(v) for k, v in packages.items()} if packages else None

    def run() -> tuple[Robot, tuple[str, ...]]:
        files: tuple[str, ...] = (str(path),)
        if is_xacro:
            from .parse._xacro import expand_xacro

            files = tuple(dict.fromkeys((str(path), *expand_xacro(
                path, xacro_args, packages=pk).files)))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", URDFWarning)
            robot = load(path, xacro_args=dict(xacro_args) if xacro_args else None,
                         packages=dict(pk) if pk else None)
        return robot, files

    return run


def view(robot: Robot | PathLike, q: ArrayLike | Mapping[str, float] | str | None = None, *,
         host: str = "127.0.0.1", port: int = 8080, watch: bool = False,
         interval: float = 0.5, collision: bool = False, end_effector: str | None = None,
         xacro_args: Mapping[str, str] | None = None,
         packages: Mapping[str, PathLike] | None = None) -> Viewer:
    """Show ``robot`` in the browser at ``http://HOST:PORT`` and return the viewer.

    Args:
        robot: A robot, or the path of a URDF (or xacro) file.
        q: The configuration to start at: ``(dof,)`` in ``robot.joint_order``, a
            ``{joint: value}`` mapping, or text (``"0, pi/4"``); None for neutral.
        host: Address to listen on (the default serves this machine only).
        port: Port; viser takes the next free one when it is taken (see
            [`Viewer.port`][urdfkit.view.Viewer.port]).
        watch: Reload when the file (or a file a xacro file includes) changes.
        interval: How often ``watch`` looks at the files, seconds.
        collision: Show the collision geometry from the start.
        end_effector: The link whose pose the panel shows (default: the deepest leaf).
        xacro_args: ``name: value`` arguments for a xacro file.
        packages: ``{package: directory}`` for ``package://`` and ``$(find pkg)``.

    Returns:
        The running [`Viewer`][urdfkit.view.Viewer]; it serves until closed.

    Raises:
        URDFError: The file cannot be loaded or the robot is not a kinematic tree.
        BadArgumentError: ``q`` or ``end_effector`` is invalid, or ``watch`` without a file.
        MissingExtraError: viser is not installed (``pip install viser``).
    """
    try:
        import viser
    except ImportError:
        raise MissingExtraError(f"urdfkit.view needs viser: {install_hint('view')}"
                                ) from None
    source: Path | None = None
    load: Callable[[], tuple[Robot, tuple[str, ...]]] | None = None
    watched: tuple[str, ...] = ()
    if not isinstance(robot, Robot):
        source = Path(os.fspath(robot))
        load = _loader(source, xacro_args, packages)
        robot, watched = load()
    elif watch:
        raise BadArgumentError("watch needs the robot's file: give its path, not a Robot",
                               code=BAD_ARGUMENT)
    robot.tree()  # a robot that is not a tree fails here, before a server starts
    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner; we print the URL
        server = viser.ViserServer(host=host, port=port, verbose=False)
    try:
        server.scene.set_up_direction("+z")
        # no image-based lighting: building it from the HDR image is slow in software
        # WebGL (headless browsers, remote desktops), and the canvas stays dimmed until then
        server.scene.configure_environment_map(None)
        # no share button: sharing goes through viser's relay on the internet
        server.gui.configure_theme(show_share_button=False, control_width="large")
        viewer = Viewer(server, robot, source=source, load=load, watched=watched,
                        collision=collision, end_effector=end_effector, watch=watch,
                        interval=interval)
        if q is not None:
            viewer.set_q(q)
    except BaseException:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()
        raise
    return viewer
