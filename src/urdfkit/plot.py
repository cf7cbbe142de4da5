"""Draw a robot in 3-D with matplotlib (the ``plot`` extra).

[`plot`][urdfkit.plot.plot] draws a robot at a configuration: each link frame as three short axes
(x red, y green, z blue), each joint as a marker at its frame, each joint's
parent-to-child offset as a grey line, and the visual (or collision) geometry as
surfaces in the material colours.  Boxes, cylinders, spheres and capsules are drawn
exactly; meshes are drawn through trimesh when it is installed (the ``mesh`` extra)
and can read the file, else as a marker at the mesh origin (listed in
[`PlotResult.skipped`][urdfkit.plot.PlotResult]).  The axes are scaled equally.

matplotlib is imported only when [`plot`][urdfkit.plot.plot] runs.  Without a display (and when
pyplot is not in use) the figure is drawn on an Agg canvas, so no GUI is needed.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import BAD_ARGUMENT, CONFIG_COUNT, BadArgumentError, MissingExtraError, install_hint
from .model import Box, Capsule, Collision, Cylinder, Geometry, Mesh, Robot, Sphere, Visual
from .model.joint_types import JointKind, joint_spec

#: Camera presets of ``plot(view=...)``: (elevation, azimuth) in degrees, and the axis
#: seen end-on (its ticks are dropped; None for the oblique iso view).
VIEWS: dict[str, tuple[float, float, str | None]] = {
    "top": (90.0, -90.0, "z"),
    "front": (0.0, -90.0, "y"),
    "side": (0.0, 0.0, "x"),
    "iso": (35.264, -45.0, None),
}

#: Why a mesh is drawn as a marker when trimesh is missing (the same for every mesh, so
#: the command line prints it once).
NO_TRIMESH = f"trimesh is not installed: {install_hint('mesh')}"

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.figure import Figure

__all__ = ["GeometryArtist", "PlotResult", "parse_q", "plot", "primitive_mesh"]

F64 = NDArray[np.float64]
RGBA = tuple[float, float, float, float]

#: Colour of geometry without a material (light grey).
DEFAULT_COLOR: RGBA = (0.7, 0.7, 0.72, 1.0)
#: Colour of collision geometry (translucent orange).
COLLISION_COLOR: RGBA = (1.0, 0.55, 0.1, 0.45)
_AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")
_JOINT_COLOR = "#222222"
_LINK_COLOR = "#7f7f7f"


@dataclass(slots=True, kw_only=True)
class GeometryArtist:
    """One drawn visual or collision.

    Attributes:
        link: The link it belongs to.
        kind: ``"visual"`` or ``"collision"``.
        index: Its position among the link's visuals (or collisions).
        shape: ``"box"``, ``"cylinder"``, ``"sphere"``, ``"capsule"`` or ``"mesh"``.
        artist: The matplotlib artist: the ``Poly3DCollection`` holding its faces
            (all geometry shares one, so that faces are depth-sorted together), or a
            marker ``Line3D`` for a mesh that could not be read.
        vertices: The drawn vertices in the root frame, shape ``(n, 3)``, metres.
        color: The RGBA colour used.
    """

    link: str
    kind: Literal["visual", "collision"]
    index: int
    shape: str
    artist: Any
    vertices: F64
    color: RGBA


@dataclass(slots=True, kw_only=True)
class PlotResult:
    """What [`plot`][urdfkit.plot.plot] drew.

    Attributes:
        fig: The matplotlib figure.
        ax: The 3-D axes.
        artists: Every artist drawn, in drawing order.
        poses: Pose of each link in the root frame, ``{link: (4, 4)}``.
        frames: The three axis lines (x, y, z) of each link frame, by link name.
        joints: The marker of each joint, at the joint (= child link) frame origin.
        links: The line of each joint from its parent link's origin to its own.
        geometry: The drawn visuals or collisions.
        skipped: Meshes drawn as a marker only, each ``"link: filename (reason)"``.
    """

    fig: Figure
    ax: Any
    artists: list[Artist] = field(default_factory=list)
    poses: dict[str, F64] = field(default_factory=dict)
    frames: dict[str, tuple[Any, Any, Any]] = field(default_factory=dict)
    joints: dict[str, Any] = field(default_factory=dict)
    links: dict[str, Any] = field(default_factory=dict)
    geometry: list[GeometryArtist] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)

    def savefig(self, path: str | os.PathLike[str] | IO[bytes], **kwargs: Any) -> None:
        """Write the figure to a path (format from the suffix) or a binary file object
        (give ``format=``); keyword arguments go to matplotlib's ``savefig``."""
        kwargs.setdefault("dpi", 150)
        kwargs.setdefault("bbox_inches", "tight")
        import numpy as np

        def save(target: Any) -> None:
            # matplotlib's 3-D projection multiplies small matrices; some OpenBLAS kernels
            # set a spurious floating-point overflow flag there, which numpy turns into a
            # warning.
            with np.errstate(over="ignore", invalid="ignore"):
                self.fig.savefig(target, **kwargs)

        if not isinstance(path, (str, os.PathLike)):
            save(path)
            return
        # A path is written atomically (a temporary file renamed over it), so a failure
        # leaves the old image; the format comes from the suffix, as matplotlib's would.
        from matplotlib import rcParams

        from ._fileio import write_atomic_with

        target = os.fspath(path)
        suffix = os.path.splitext(target)[1][1:].lower()
        if "format" not in kwargs:
            if not suffix:
                kwargs["format"] = str(rcParams["savefig.format"])
                target += "." + kwargs["format"]
            else:
                kwargs["format"] = suffix
        write_atomic_with(target, save)


# -- configurations -------------------------------------------------------------------

def parse_q(text: str) -> list[float]:
    """Read a configuration written as ``"0, pi/4, -0.5"``: the grammar of
    [`urdfkit.kinematics.configuration`][urdfkit.kinematics.configuration] (``pi`` expressions
    such as ``pi/2``, ``2*pi``,
    ``pi*2``, degrees ``90deg``), comma-separated, without a robot to check the count
    against; angles in rad, lengths in m.

    Raises:
        BadArgumentError: A value does not follow the grammar (``config-syntax``) or is
            not finite (``config-value``).
    """
    from .kinematics.configuration import parse_values

    return parse_values(text)


# -- geometry ------------------------------------------------------------------------

def _circle(n: int) -> tuple[F64, F64]:
    a = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    return np.cos(a), np.sin(a)


def _box(size: Sequence[float]) -> tuple[F64, list[list[int]]]:
    h = 0.5 * np.asarray(size, dtype=np.float64)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)],
                     dtype=np.float64)
    faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4],
             [1, 5, 7, 3]]
    return signs * h, faces


def _revolved(profile: F64, n: int) -> tuple[F64, list[list[int]]]:
    """A surface of revolution about z from ``profile`` rows (r, z), as quads."""
    c, s = _circle(n)
    m = len(profile)
    verts = np.empty((m * n, 3))
    for i, (r, z) in enumerate(profile):
        verts[i * n:(i + 1) * n] = np.column_stack([r * c, r * s, np.full(n, z)])
    faces = [[i * n + k, i * n + (k + 1) % n, (i + 1) * n + (k + 1) % n, (i + 1) * n + k]
             for i in range(m - 1) for k in range(n)]
    return verts, faces


def _cylinder(radius: float, length: float, n: int) -> tuple[F64, list[list[int]]]:
    h = 0.5 * length
    verts, faces = _revolved(np.array([[radius, -h], [radius, h]]), n)
    faces.append(list(range(n - 1, -1, -1)))  # bottom cap
    faces.append(list(range(n, 2 * n)))  # top cap
    return verts, faces


def _sphere_profile(radius: float, z0: float, a0: float, a1: float, m: int) -> F64:
    a = np.linspace(a0, a1, m)
    return np.column_stack([radius * np.cos(a), z0 + radius * np.sin(a)])


def _sphere(radius: float, n: int) -> tuple[F64, list[list[int]]]:
    return _revolved(_sphere_profile(radius, 0.0, -math.pi / 2, math.pi / 2, n // 2 + 1), n)


def _capsule(radius: float, length: float, n: int) -> tuple[F64, list[list[int]]]:
    h = 0.5 * length
    m = n // 4 + 1
    profile = np.vstack([_sphere_profile(radius, -h, -math.pi / 2, 0.0, m),
                         _sphere_profile(radius, h, 0.0, math.pi / 2, m)])
    return _revolved(profile, n)


def primitive_mesh(geom: Box | Cylinder | Sphere | Capsule, resolution: int = 24
                   ) -> tuple[F64, list[list[int]]]:
    """Vertices ``(n, 3)`` (m, in the geometry frame) and polygon faces of a primitive.

    Cylinders and capsules lie along z, centred on the origin, as URDF defines them;
    ``resolution`` is the number of segments around the axis.
    """
    n = max(int(resolution), 6)
    if isinstance(geom, Box):
        return _box(geom.size)
    if isinstance(geom, Cylinder):
        return _cylinder(geom.radius, geom.length, n)
    if isinstance(geom, Sphere):
        return _sphere(geom.radius, n)
    return _capsule(geom.radius, geom.length, n)


def _load_mesh(robot: Robot, geom: Mesh, packages: Mapping[str, Any] | None
               ) -> tuple[F64, list[list[int]]] | str:
    """The mesh's vertices (scaled) and faces, or the reason it cannot be drawn."""
    from .errors import ResolveError

    try:
        path = robot.resolve(geom.filename, packages=packages)
    except ResolveError as err:
        return f"not found: {err}"
    try:
        import trimesh
    except ImportError:
        return NO_TRIMESH
    try:
        mesh: Any = trimesh.load(str(path), force="mesh")
        verts = np.asarray(mesh.vertices, dtype=np.float64)
        faces = np.asarray(mesh.faces, dtype=np.int64)
    except Exception as err:  # trimesh raises many types for unreadable files
        return f"trimesh cannot read it: {type(err).__name__}: {err}"
    if verts.size == 0 or faces.size == 0:
        return "the mesh is empty"
    scale = np.asarray(geom.scale if geom.scale is not None else (1.0, 1.0, 1.0))
    return verts * scale, faces.tolist()


def _material_rgba(robot: Robot, visual: Visual) -> RGBA:
    """A visual's colour: the top-level material of its name, else its inline colour."""
    mat = visual.material
    if mat is None:
        return DEFAULT_COLOR
    if mat.name:
        try:
            top = robot.material(mat.name)
        except KeyError:
            top = None
        if top is not None and top.rgba is not None:
            return _clip_rgba(top.rgba)
    if mat.rgba is not None:
        return _clip_rgba(mat.rgba)
    return DEFAULT_COLOR


def _clip_rgba(rgba: Sequence[float]) -> RGBA:
    r, g, b, a = (min(max(float(x), 0.0), 1.0) if math.isfinite(x) else 1.0 for x in rgba)
    return (r, g, b, a)


def _shape_name(geom: Geometry) -> str:
    return type(geom).__name__.lower()


_LIGHT = np.array([-0.4, -0.5, 0.77]) / np.linalg.norm([-0.4, -0.5, 0.77])


def _shade(polys: Sequence[F64], colors: Sequence[RGBA]) -> F64:
    """Face colours ``(n, 4)`` dimmed by the angle between face normal and a fixed light."""
    rgba = np.array(colors, dtype=np.float64).reshape(-1, 4)
    if not len(polys):
        return rgba
    tri = np.array([p[:3] for p in polys])  # (n, 3, 3): the first three corners
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(normal, axis=1)
    cos = np.divide(np.abs(normal @ _LIGHT), norm, out=np.ones_like(norm), where=norm > 0)
    rgba[:, :3] *= (0.45 + 0.55 * cos)[:, None]
    return rgba


def _padded(polys: Sequence[F64]) -> F64:
    """Polygons as one ``(n, k, 3)`` array, each padded to ``k`` corners by repeating its
    last corner (a zero-length edge draws nothing).

    Given polygons of different sizes (quads and cylinder caps), matplotlib pads them
    itself with uninitialized memory, and ``add_collection3d`` then reads that memory
    when it computes the data limits: garbage limits and, now and then, an overflow
    warning.
    """
    k = max(len(p) for p in polys)
    out = np.empty((len(polys), k, 3))
    for i, p in enumerate(polys):
        out[i, :len(p)] = p
        out[i, len(p):] = p[-1]
    return out


def _transform(T: F64, verts: F64) -> F64:
    out: F64 = verts @ T[:3, :3].T + T[:3, 3]
    return out


# -- figure --------------------------------------------------------------------------

def _has_display() -> bool:
    if sys.platform in ("win32", "darwin"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _new_axes(figsize: tuple[float, float]) -> tuple[Figure, Any]:
    if "matplotlib.pyplot" in sys.modules or (_has_display()
                                              and os.environ.get("MPLBACKEND") != "Agg"):
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=figsize)
    else:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=figsize)
        FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    ax.computed_zorder = False  # frames and markers (drawn last) stay on top of surfaces
    return fig, ax


def _set_equal(ax: Any, points: F64) -> None:
    lo = points.min(axis=0)
    hi = points.max(axis=0)
    centre = 0.5 * (lo + hi)
    half = 0.5 * float(np.max(hi - lo))
    half = half * 1.05 if half > 0 else 0.5
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1.0, 1.0, 1.0))


def _line(ax: Any, a: ArrayLike, b: ArrayLike, **kwargs: Any) -> Any:
    p = np.stack([np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)])
    (artist,) = ax.plot(p[:, 0], p[:, 1], p[:, 2], **kwargs)
    return artist


def plot(robot: Robot | str | os.PathLike[str], q: ArrayLike | Mapping[str, float] | None = None,
         ax: Any = None, *, geometry: Literal["visual", "collision", "none"] = "visual",
         frames: bool = True, joints: bool = True, links: bool = True,
         frame_size: float | None = None, resolution: int = 24,
         packages: Mapping[str, str | os.PathLike[str]] | None = None,
         elev: float = 25.0, azim: float = -60.0, title: str | None = None,
         figsize: tuple[float, float] = (6.0, 6.0),
         view: Literal["top", "front", "side", "iso"] | None = None) -> PlotResult:
    """Draw ``robot`` in 3-D at configuration ``q``.

    Args:
        robot: A robot, or the path of a URDF (or xacro) file.
        q: Configuration in ``robot.joint_order``, shape ``(dof,)``, or a
            ``{joint: value}`` mapping (rad, m); None for the neutral configuration.
        ax: 3-D axes to draw into (``projection="3d"``); by default a new figure.
        geometry: Which geometry to draw: visuals, collisions or none.
        frames: Draw each link frame as three axes (x red, y green, z blue).
        joints: Draw each joint as a marker.
        links: Draw a line from each joint's parent link frame to its own.
        frame_size: Length of the frame axes, m (default: 12 % of the robot's size).
        resolution: Segments around cylinders, spheres and capsules.
        packages: ``{package: directory}`` for ``package://`` meshes.
        view: A camera preset instead of ``elev`` and ``azim`` (see `VIEWS`):
            ``"top"`` (looking down z: a planar arm's angles show true), ``"front"``
            (along +y), ``"side"`` (along -x) or ``"iso"``; the axis-aligned ones use an
            orthographic projection and drop the tick labels of the axis seen end-on
            (which would pile up on one spot).
        elev: Camera elevation, degrees.
        azim: Camera azimuth, degrees.
        title: Axes title (default: the robot's name).
        figsize: Size of a new figure, inches.

    Returns:
        The figure, the axes and every artist (see [`PlotResult`][urdfkit.plot.PlotResult]).

    Raises:
        URDFError: The robot does not form a kinematic tree, or ``q`` is invalid.
        MissingExtraError: matplotlib is not installed (``pip install matplotlib``);
            an ImportError.
    """
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise MissingExtraError(f"urdfkit.plot needs matplotlib: {install_hint('plot')}") \
            from None
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from .kinematics.forward import fk

    if not isinstance(robot, Robot):
        robot = _load_quiet(robot, packages)
    tree = robot.tree()
    T_all = np.asarray(fk(tree, q), dtype=np.float64)
    if T_all.ndim != 3:
        raise BadArgumentError(f"plot draws one configuration, but q has batch shape "
                               f"{T_all.shape[:-3]} (expected shape ({tree.dof},) or a "
                               "mapping)", code=CONFIG_COUNT)
    names = tuple(tree.link_names)
    poses = {name: T_all[i] for i, name in enumerate(names)}

    if ax is None:
        fig, ax = _new_axes(figsize)
    else:
        fig = ax.get_figure()
    result = PlotResult(fig=fig, ax=ax, poses=poses)
    origins = np.array([T[:3, 3] for T in poses.values()]).reshape(-1, 3)
    points: list[F64] = [origins]

    # geometry first, so that frames and markers stay visible on top
    pending: list[tuple[GeometryArtist, list[list[int]]]] = []
    if geometry != "none":
        for lk in robot.links:
            if lk.name not in poses:
                continue
            T_link = poses[lk.name]
            items: Sequence[Visual | Collision] = (lk.visuals if geometry == "visual"
                                                   else lk.collisions)
            for index, item in enumerate(items):
                geom = item.geometry
                if geom is None:
                    continue
                T = T_link @ item.origin.matrix()
                if isinstance(item, Visual):
                    color = _material_rgba(robot, item)
                    kind: Literal["visual", "collision"] = "visual"
                else:
                    color, kind = COLLISION_COLOR, "collision"
                if isinstance(geom, Mesh):
                    loaded = _load_mesh(robot, geom, packages)
                    if isinstance(loaded, str):
                        result.skipped.append(f"{lk.name}: {geom.filename} ({loaded})")
                        marker = ax.plot([T[0, 3]], [T[1, 3]], [T[2, 3]], marker="s",
                                         markersize=5, linestyle="", color=color[:3],
                                         alpha=max(color[3], 0.3))[0]
                        result.artists.append(marker)
                        result.geometry.append(GeometryArtist(
                            link=lk.name, kind=kind, index=index, shape="mesh",
                            artist=marker, vertices=T[:3, 3].reshape(1, 3).copy(),
                            color=color))
                        continue
                    verts, faces = loaded
                else:
                    verts, faces = primitive_mesh(geom, resolution)
                world = _transform(T, verts)
                drawn = GeometryArtist(link=lk.name, kind=kind, index=index,
                                       shape=_shape_name(geom), artist=None, vertices=world,
                                       color=color)
                result.geometry.append(drawn)
                pending.append((drawn, faces))
                points.append(world)
        if pending:
            polys = [g.vertices[f] for g, faces in pending for f in faces]
            colors = _shade(polys, [g.color for g, faces in pending for _ in faces])
            coll = Poly3DCollection(_padded(polys), facecolors=colors, edgecolors="none",
                                    linewidths=0.0, zorder=1)
            ax.add_collection3d(coll)
            result.artists.append(coll)
            for g, _ in pending:
                g.artist = coll

    cloud = np.vstack(points)
    extent = float(np.max(cloud.max(axis=0) - cloud.min(axis=0))) if len(cloud) else 0.0
    size = frame_size if frame_size is not None else 0.12 * (extent if extent > 0 else 1.0)

    by_child = {j.child: j for j in robot.joints}
    if links:
        for j in robot.joints:
            if j.parent in poses and j.child in poses:
                line = _line(ax, poses[j.parent][:3, 3], poses[j.child][:3, 3],
                             color=_LINK_COLOR, linewidth=2.0, solid_capstyle="round", zorder=2)
                result.links[j.name] = line
                result.artists.append(line)
    if frames:
        for name, T in poses.items():
            axes = tuple(_line(ax, T[:3, 3], T[:3, 3] + size * T[:3, k], color=c,
                               linewidth=1.5, zorder=3) for k, c in enumerate(_AXIS_COLORS))
            result.frames[name] = (axes[0], axes[1], axes[2])
            result.artists.extend(axes)
    if joints:
        for child, j in by_child.items():
            if child not in poses:
                continue
            p = poses[child][:3, 3]
            fixed = joint_spec(j.type).kind is JointKind.FIXED
            marker = ax.plot([p[0]], [p[1]], [p[2]], linestyle="",
                             marker="s" if fixed else "o", markersize=4 if fixed else 6,
                             color=_JOINT_COLOR, markerfacecolor="white" if fixed
                             else _JOINT_COLOR, zorder=4)[0]
            result.joints[j.name] = marker
            result.artists.append(marker)

    _set_equal(ax, cloud if len(cloud) else np.zeros((1, 3)))
    along: str | None = None
    if view is not None:
        if view not in VIEWS:
            raise BadArgumentError(f"view must be one of {', '.join(VIEWS)}, not {view!r}",
                                   code=BAD_ARGUMENT)
        elev, azim, along = VIEWS[view]
    elif abs(abs(elev) - 90.0) < 1e-9:
        along = "z"  # looking straight down (or up) by hand: z is seen end-on too
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    if along is not None:  # the axis seen end-on: its ticks would pile up on one spot
        ax.set_proj_type("ortho")
        getattr(ax, f"set_{along}ticks")([])
        getattr(ax, f"set_{along}label")("")
    ax.set_title((robot.name or "") if title is None else title)
    return result


def _load_quiet(path: str | os.PathLike[str],
                packages: Mapping[str, str | os.PathLike[str]] | None) -> Robot:
    from .parse import _load_quiet as load_quiet

    return load_quiet(Path(path), packages=dict(packages) if packages else None)


