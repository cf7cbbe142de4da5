"""URDF to MJCF (MuJoCo): a converter whose output is proven equal to the URDF.

[`convert`][urdfkit.mjcf.convert] writes a robot as MJCF text and returns it with the
diagnostics of everything that could not be carried over; [`to_mjcf`][urdfkit.mjcf.to_mjcf]
returns the text alone and issues those diagnostics as
[`URDFWarning`][urdfkit.errors.URDFWarning]s.  Neither needs MuJoCo.  When MuJoCo is
installed, [`verify`][urdfkit.mjcf.verify] compiles the text and compares every body's
world pose with urdfkit's forward kinematics at random configurations, and every body's
mass, centre of mass and inertia with the URDF's.

The mapping rules are written out on the "MuJoCo (MJCF)" page of the documentation
(docs/mjcf.md).  In short: every link is a ``<body>`` named after it, nested as the
kinematic tree; a joint's ``<origin>`` is the child body's ``pos``/``quat``; each joint
type becomes the MuJoCo joints its motion subspace (from the joint-type table) spells
out; mimic joints become ``<equality><joint>``; one actuator per revolute, continuous or
prismatic joint.  What MJCF cannot express (a kinematic loop, a joint type whose motion
is not a sequence of slides and hinges, a non-physical inertia unless asked to balance
it) raises a coded [`URDFError`][urdfkit.errors.URDFError].
"""

from __future__ import annotations

import math
import os
import shutil
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from lxml import etree
from numpy.typing import NDArray

from .errors import (
    BAD_ARGUMENT,
    CODES,
    MJCF_INERTIA,
    MJCF_UNSUPPORTED,
    BadArgumentError,
    Diagnostic,
    MissingExtraError,
    ResolveError,
    URDFError,
    URDFWarning,
    install_hint,
)
from .model import (
    Box,
    Capsule,
    Collision,
    Cylinder,
    Joint,
    Link,
    Material,
    Mesh,
    Robot,
    Sphere,
    Visual,
)
from .model.joint_types import JointKind, joint_spec

__all__ = ["MjcfJoint", "MjcfResult", "VerifyReport", "convert", "qpos", "to_mjcf", "verify"]

F64 = NDArray[np.float64]

#: Mass (kg) given to a link MuJoCo would refuse as massless (a moving body with nothing
#: massive welded to it); far below the 1e-9 verification tolerance, far above MuJoCo's
#: mjMINVAL (1e-15).
MASSLESS_MASS = 1e-12
#: Principal inertia (kg·m²) added to such a link, and to a moving point mass.
MASSLESS_INERTIA = 1e-12
#: Relative amount by which principal moments may break the triangle inequality through
#: rounding alone; such a tensor is nudged onto the boundary (a change below 1e-12 of it).
_TRIANGLE_ROUNDING = 1e-12
#: Mesh formats MuJoCo reads itself; others are converted to STL through trimesh.
MUJOCO_MESH_FORMATS = frozenset({".stl", ".obj", ".msh"})

_DROPPED = "mjcf-dropped"
#: MuJoCo's name of its world body; a URDF root link of this name becomes it.
_WORLD = "world"
_MESH = "mjcf-mesh"
_MASSLESS = "mjcf-massless"


@dataclass(slots=True, frozen=True, kw_only=True)
class MjcfJoint:
    """How one URDF joint appears in the MJCF.

    Attributes:
        urdf: The URDF joint's name.
        joints: The MuJoCo joints it became, in order (empty for a fixed joint).
        kinds: Their MuJoCo types (``"hinge"``, ``"slide"``, ``"ball"``, ``"free"``).
        free_pose: For a ``free`` joint, the world pose (4, 4) of the joint frame at
            zero motion: MuJoCo's free-joint ``qpos`` is the body's world pose, so
            ``qpos = free_pose @ M(q)``.
        mimic: The equality's (leader joint or None for a constant, multiplier,
            offset) when the joint is a mimic.
    """

    urdf: str
    joints: tuple[str, ...] = ()
    kinds: tuple[str, ...] = ()
    free_pose: tuple[tuple[float, ...], ...] | None = None
    mimic: tuple[str | None, float, float] | None = None


@dataclass(slots=True, frozen=True, kw_only=True)
class MjcfResult:
    """The converted model.

    Attributes:
        xml: The MJCF text.
        diagnostics: Everything not carried over, and every change MuJoCo forced
            (massless links, balanced inertias), each located in the URDF.
        joints: How each URDF joint maps onto MuJoCo joints, in document order.
        actuators: Names of the joints that got an actuator, in order.
        meshes: The mesh files written into ``meshdir`` (copies and conversions).
        changed_inertia: Links whose inertia was balanced (``inertia="balance"``);
            [`verify`][urdfkit.mjcf.verify] reports them apart.
        bodies: ``(link, body)`` name pairs: the MuJoCo body of every link (a root link
            called ``world`` is MuJoCo's world body).
    """

    xml: str
    diagnostics: tuple[Diagnostic, ...] = ()
    joints: tuple[MjcfJoint, ...] = ()
    actuators: tuple[str, ...] = ()
    meshes: tuple[str, ...] = ()
    changed_inertia: tuple[str, ...] = ()
    bodies: tuple[tuple[str, str], ...] = ()

    def body(self, link: str) -> str:
        """The MuJoCo body name of ``link``."""
        return dict(self.bodies)[link]

    def __str__(self) -> str:
        return self.xml


# -- small helpers -------------------------------------------------------------------

def _num(x: float) -> str:
    """A float as the shortest text that reads back to the same double."""
    v = float(x)
    if v == 0.0:
        return "0"
    if v.is_integer() and abs(v) < 1e15:
        return str(int(v))
    return repr(v)


def _vec(xs: Any) -> str:
    return " ".join(_num(x) for x in xs)


def _quat_wxyz(R: F64) -> F64:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    t = R[0, 0] + R[1, 1] + R[2, 2]
    if t > 0:
        s = 2.0 * math.sqrt(t + 1.0)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    out = np.array(q)
    out /= np.linalg.norm(out)
    return out if out[0] >= 0 else -out


def _set_pose(el: etree._Element, T: F64, what: str) -> None:
    if not np.all(np.isfinite(T)):
        raise URDFError(f"{what}: the pose holds a NaN or infinite number, which MJCF cannot "
                        "carry", code=MJCF_UNSUPPORTED)
    p = T[:3, 3]
    if np.any(p != 0.0):
        el.set("pos", _vec(p))
    q = _quat_wxyz(T[:3, :3])
    if not (q[0] == 1.0 and not np.any(q[1:])):
        el.set("quat", _vec(q))


class _Names:
    """Unique MuJoCo names per kind.  URDF names (unique per kind already) are reserved
    first, so that a generated name (``j_x`` for a planar joint ``j``) never takes one."""

    def __init__(self) -> None:
        self._used: dict[str, set[str]] = {}
        self._reserved: dict[str, set[str]] = {}

    def take(self, kind: str, wanted: str, *, own: bool = False) -> str:
        used = self._used.setdefault(kind, set())
        reserved = self._reserved.get(kind, set())
        name, k = wanted, 1
        while name in used or (name in reserved and not (own and name == wanted)):
            name, k = f"{wanted}_{k}", k + 1
        used.add(name)
        return name

    def reserve(self, kind: str, names: Any) -> None:
        self._reserved.setdefault(kind, set()).update(names)


@dataclass(slots=True)
class _Ctx:
    robot: Robot
    src: str
    diags: list[Diagnostic] = field(default_factory=list)
    names: _Names = field(default_factory=_Names)

    def report(self, code: str, message: str, line: int | None, path: str) -> None:
        self.diags.append(Diagnostic(code, CODES[code].severity, message, self.src, line, path))


# -- joints ----------------------------------------------------------------------------

def _decompose(j: Joint) -> list[tuple[str, F64]]:
    """The MuJoCo joints (type, axis in the joint frame) whose sequence is ``j``'s motion.

    Read from the joint-type table: each column of the motion subspace that is a pure
    translation is a slide along it, each pure rotation a hinge about it; a quaternion
    block of three rotations is one ball joint.  The composition is checked against the
    table's transform at a sample configuration; a joint type that does not decompose so
    (a screw, say) is refused.
    """
    spec = joint_spec(j.type)
    axis = np.asarray(j.axis_or_default, dtype=np.float64)
    n = float(np.linalg.norm(axis))
    unit = axis / n if n > 0 else axis
    if not spec.moves(unit):
        return []  # fixed, or a zero axis: urdfkit's kinematics does not move it either
    S = spec.motion_subspace(unit)
    parts: list[tuple[str, F64]] = []
    k = 0
    while k < S.shape[1]:
        col = S[:, k]
        if spec.quaternion is not None and k == spec.quaternion:
            parts.append(("ball", np.zeros(3)))
            k += 3
            continue
        if np.any(col[:3]) and not np.any(col[3:]):
            parts.append(("slide", col[:3]))
        elif np.any(col[3:]) and not np.any(col[:3]):
            parts.append(("hinge", col[3:]))
        else:
            raise URDFError(f"joint {j.name!r} ({j.type.value}): its motion is not a "
                            "sequence of MuJoCo slides and hinges", code=MJCF_UNSUPPORTED)
        k += 1
    if spec.nq and n > 0:
        _check_decomposition(j, spec, unit, parts)
    return parts


def _motion(parts: list[tuple[str, F64]], values: F64) -> F64:
    """The pose the MuJoCo joint sequence gives for configuration values (URDF order)."""
    T = np.eye(4)
    i = 0
    for kind, ax in parts:
        M = np.eye(4)
        if kind == "slide":
            M[:3, 3] = values[i] * ax
            i += 1
        elif kind == "hinge":
            M = joint_spec("revolute").transform(values[i:i + 1], ax)
            i += 1
        else:  # ball: the quaternion (x, y, z, w) of the table
            M = joint_spec("floating").transform(np.r_[0.0, 0.0, 0.0, values[i:i + 4]])
            i += 4
        T = T @ M
    return T


def _check_decomposition(j: Joint, spec: Any, unit: F64, parts: list[tuple[str, F64]]) -> None:
    rng = np.random.default_rng(7)
    values = rng.uniform(-1.0, 1.0, spec.nq)
    spec.normalize(values)
    if not np.allclose(_motion(parts, values), spec.transform(values, unit), atol=1e-12):
        raise URDFError(f"joint {j.name!r} ({j.type.value}): its motion is not the "
                        "sequence of MuJoCo joints its motion subspace names",
                        code=MJCF_UNSUPPORTED)


# -- inertia ---------------------------------------------------------------------------

def _principal(inertia: F64) -> tuple[F64, F64]:
    """Principal moments (ascending) and a right-handed rotation whose columns are the axes."""
    w, V = np.linalg.eigh(0.5 * (inertia + inertia.T))
    if np.linalg.det(V) < 0:
        V[:, 0] = -V[:, 0]
    return w, V


def _balanced(w: F64) -> F64:
    """The smallest change of ascending principal moments that makes them physical:
    negatives clipped to zero, then the two smaller raised equally until A + B = C."""
    a, b, c = np.maximum(w, 0.0)
    gap = c - a - b
    if gap > 0:
        a, b = a + gap / 2, b + gap / 2
        c = min(c, a + b)  # A + B >= C must hold in floating point too
    return np.array(sorted((a, b, c)))


# -- geometry and meshes ---------------------------------------------------------------

@dataclass(slots=True)
class _Meshes:
    robot: Robot
    packages: Mapping[str, str | os.PathLike[str]] | None
    meshdir: Path | None
    copy: bool
    assets: dict[tuple[str, tuple[float, float, float]], str] = field(default_factory=dict)
    files: dict[str, str] = field(default_factory=dict)
    written: list[str] = field(default_factory=list)
    elements: list[etree._Element] = field(default_factory=list)

    def asset(self, ctx: _Ctx, m: Mesh, where: str) -> str | None:
        """The name of the ``<mesh>`` asset for ``m`` (made on first use), or None (reported)."""
        sx, sy, sz = (float(s) for s in (m.scale or (1.0, 1.0, 1.0)))
        scale = (sx, sy, sz)
        key = (m.filename, scale)
        if key in self.assets:
            return self.assets[key]
        file = self._file(ctx, m, where)
        if file is None:
            return None
        stem = Path(m.filename.replace("\\", "/")).stem or "mesh"
        name = ctx.names.take("mesh", stem)
        # The inertia mode matters only for MuJoCo's mesh checks (inertiafromgeom is
        # off): "shell" accepts the open and thin meshes real robots ship.
        el = etree.Element("mesh", name=name, file=file, inertia="shell")
        if scale != (1.0, 1.0, 1.0):
            el.set("scale", _vec(scale))
        self.elements.append(el)
        self.assets[key] = name
        return name

    def _file(self, ctx: _Ctx, m: Mesh, where: str) -> str | None:
        if m.filename in self.files:
            return self.files[m.filename]
        try:
            path = self.robot.resolve(m.filename, packages=self.packages)
        except ResolveError as err:
            ctx.report(_MESH, f"mesh left out: {err}", m.line, where)
            return None
        ext = path.suffix.lower()
        unreadable = _unreadable_stl(path) if ext == ".stl" else None
        if ext in MUJOCO_MESH_FORMATS and unreadable is None:
            if self.meshdir is None or not self.copy:
                out = str(path.resolve())
            else:
                out = self._unique(path.stem, ext)
                try:
                    shutil.copyfile(path, self.meshdir / out)
                except OSError as err:
                    ctx.report(_MESH, f"mesh left out: cannot copy {str(path)!r} into "
                               f"{str(self.meshdir)!r} ({err.strerror or err})", m.line, where)
                    return None
                self.written.append(str(self.meshdir / out))
        else:
            what = unreadable or f"{ext or 'extensionless'}, which MuJoCo cannot read"
            if self.meshdir is None:
                ctx.report(_MESH, f"mesh left out: {str(path)!r} is {what}; give meshdir to "
                           "convert it", m.line, where)
                return None
            out = self._unique(path.stem, ".obj" if unreadable and "faces" in unreadable
                               else ".stl")
            problem, note = _convert_mesh(path, self.meshdir / out)
            if problem is not None:
                ctx.report(_MESH, f"mesh left out: cannot convert {str(path)!r} ({problem})",
                           m.line, where)
                return None
            if note is not None:
                ctx.report(_MESH, f"{str(path)!r} converted; {note}", m.line, where)
            self.written.append(str(self.meshdir / out))
        self.files[m.filename] = out
        return out

    def _unique(self, stem: str, ext: str) -> str:
        taken = {Path(w).name for w in self.written}
        name, k = f"{stem}{ext}", 1
        while name in taken:
            name, k = f"{stem}_{k}{ext}", k + 1
        return name


#: The most triangles MuJoCo reads from a binary STL; larger ones are converted to OBJ.
_STL_MAX_FACES = 200_000


def _unreadable_stl(path: Path) -> str | None:
    """Why MuJoCo cannot read this STL (it reads binary STL of at most 200000 faces), or None."""
    try:
        size = path.stat().st_size
        with path.open("rb") as fh:
            head = fh.read(84)
    except OSError as err:
        return f"unreadable ({err.strerror or err})"
    if len(head) < 84:
        return "too short for a binary STL"
    faces = int.from_bytes(head[80:84], "little")
    if size != 84 + 50 * faces:
        return "an ASCII STL (MuJoCo reads binary STL only)" if head[:5].lower() == b"solid" \
            else "not a binary STL"
    if faces > _STL_MAX_FACES:
        return f"a binary STL of {faces} faces (MuJoCo reads at most {_STL_MAX_FACES})"
    return None


def _convert_mesh(src: Path, dst: Path) -> tuple[str | None, str | None]:
    """Write ``src`` as a binary STL (or an OBJ, by ``dst``'s suffix) through trimesh.

    The file's own scene graph (Collada node transforms) is applied, and a Collada
    ``<unit meter>`` scales the vertices, as ROS tools do, so the STL is in metres in
    the mesh frame.  Returns (why it failed or None, a note for the report or None).
    """
    try:
        import trimesh
    except ImportError:
        return f"trimesh is not installed: {install_hint('mesh')}", None
    note = None
    try:
        loaded: Any = trimesh.load(str(src), force="scene")
        mesh: Any = loaded.to_geometry() if hasattr(loaded, "to_geometry") else loaded.dump(
            concatenate=True)
        if not hasattr(mesh, "faces") or len(mesh.faces) == 0:
            return "no triangles", None
        if src.suffix.lower() == ".dae":
            unit, up = _collada_unit(src)
            if unit != 1.0:
                mesh.apply_scale(unit)
            if up not in (None, "Z_UP"):
                note = (f"its <up_axis> {up} is not applied (the vertices are written as the "
                        "scene graph places them)")
        mesh.export(str(dst), file_type=dst.suffix.lstrip(".").lower())
    except Exception as err:  # any reader failure is reported, not raised
        return f"{type(err).__name__}: {err}", None
    return None, note


def _collada_unit(src: Path) -> tuple[float, str | None]:
    """The ``<asset><unit meter>`` factor (1 when absent) and ``<up_axis>`` of a Collada file."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False,
                             load_dtd=False)
    root = etree.parse(str(src), parser).getroot()
    unit, up = 1.0, None
    for el in root.iter("{*}unit"):
        try:
            unit = float(el.get("meter", "1"))
        except ValueError:
            unit = 1.0
        break
    for el in root.iter("{*}up_axis"):
        up = (el.text or "").strip() or None
        break
    return (unit if math.isfinite(unit) and unit > 0 else 1.0), up


def _rgba(robot: Robot, mat: Material | None) -> tuple[float, ...] | None:
    if mat is None:
        return None
    if mat.name is not None and robot.materials:
        try:
            glob = robot.material(mat.name)
        except KeyError:
            glob = None
        if glob is not None and (glob.rgba is not None or glob.texture is not None):
            mat = glob
    return tuple(mat.rgba) if mat.rgba is not None else None


def _geom(ctx: _Ctx, meshes: _Meshes, geometry: Any, where: str) -> dict[str, str] | None:
    if isinstance(geometry, Box):
        return {"type": "box", "size": _vec(0.5 * float(s) for s in geometry.size)}
    if isinstance(geometry, Sphere):
        return {"type": "sphere", "size": _num(geometry.radius)}
    if isinstance(geometry, Cylinder):
        return {"type": "cylinder", "size": f"{_num(geometry.radius)} {_num(geometry.length / 2)}"}
    if isinstance(geometry, Capsule):
        return {"type": "capsule", "size": f"{_num(geometry.radius)} {_num(geometry.length / 2)}"}
    if isinstance(geometry, Mesh):
        name = meshes.asset(ctx, geometry, where)
        return None if name is None else {"type": "mesh", "mesh": name}
    ctx.report(_DROPPED, "geometry left out: no shape", None, where)
    return None


# -- the conversion --------------------------------------------------------------------

Actuators = Literal["position", "motor", "none"]
FloatingBase = Literal["fixed", "free"]
InertiaPolicy = Literal["exact", "balance"]
Geometry = Literal["all", "visual", "collision", "none"]


def convert(robot: Robot, *, meshdir: str | os.PathLike[str] | None = None,
            copy_meshes: bool = True, actuators: Actuators = "position",
            floating_base: FloatingBase = "fixed", kp: float = 100.0,
            inertia: InertiaPolicy = "exact", geometry: Geometry = "all",
            armature: float = 0.0, meshdir_attribute: str | None = None,
            packages: Mapping[str, str | os.PathLike[str]] | None = None,
            model_name: str | None = None) -> MjcfResult:
    """Convert ``robot`` to MJCF; no MuJoCo needed.

    Args:
        robot: The robot (a single kinematic tree).
        meshdir: Folder the meshes are copied into (``copy_meshes``) and meshes MuJoCo
            cannot read (``.dae``, ...) are converted into, as STL; created if missing.
            Without it meshes are referenced where they are, by absolute path, and
            meshes that need conversion are left out (reported).
        copy_meshes: Copy readable meshes into ``meshdir`` (else reference them in place).
        actuators: ``"position"`` (a position servo with gain ``kp``), ``"motor"``
            (a torque or force input) or ``"none"``; one per revolute, continuous or
            prismatic joint that moves on its own.
        floating_base: ``"fixed"``: the root link is welded to the world, as urdfkit's
            kinematics and the URDF have it; ``"free"``: it gets a ``<freejoint>``.
        kp: Position gain of position actuators (N·m/rad or N/m).
        inertia: ``"exact"`` refuses an inertia MuJoCo cannot represent (principal
            moments breaking the triangle inequality, or negative) with code
            ``mjcf-inertia``; ``"balance"`` makes it physical with the smallest change of
            its principal moments and reports the change.
        geometry: Which geometry to write: ``"all"``, ``"visual"``, ``"collision"`` or
            ``"none"`` (kinematics and inertia only).
        armature: Rotor inertia added to every joint (URDF has none), kg·m² or kg.
        meshdir_attribute: The ``<compiler meshdir>`` to write (default: ``meshdir`` as
            given); the command line writes it relative to the output file.
        packages: Extra ``{package: directory}`` entries for resolving ``package://``.
        model_name: The ``<mujoco model>`` name (default: the robot's name).

    Returns:
        The text and what it could not carry over; see [`MjcfResult`][urdfkit.mjcf.MjcfResult].

    Raises:
        URDFError: ``mjcf-unsupported`` for what MJCF cannot express (a kinematic loop:
            a link with two parent joints), ``mjcf-inertia`` for a non-physical inertia
            with ``inertia="exact"``, or the tree's own errors (no single root, cycles).
        BadArgumentError: An option out of its domain.
    """
    _check_options(actuators, floating_base, inertia, geometry, kp, armature)
    tree = robot.tree()
    ctx = _Ctx(robot, robot.display_source or robot.source or "<robot>")
    loops = [robot.joint_names[i] for i in range(len(robot.joints)) if not tree.in_tree[i]]
    if loops:
        raise URDFError(f"joints {', '.join(map(repr, loops))} close a kinematic loop (a link "
                        "with two parents, or a self-loop); an MJCF body tree cannot express "
                        "it (remove them, or model the loop with an equality constraint by "
                        "hand)", code=MJCF_UNSUPPORTED)
    out_dir = Path(meshdir) if meshdir is not None else None
    if out_dir is not None:
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise BadArgumentError(f"meshdir {str(out_dir)!r} cannot be created: "
                                   f"{err.strerror or err}", code=BAD_ARGUMENT) from None
    meshes = _Meshes(robot, packages, out_dir, copy_meshes)
    ctx.names.reserve("body", robot.link_names)
    ctx.names.reserve("joint", [j.name for j in robot.joints])

    root = etree.Element("mujoco", model=model_name or robot.name or "robot")
    comp = etree.SubElement(root, "compiler", angle="radian", inertiafromgeom="false",
                            autolimits="false")
    if out_dir is not None or meshdir_attribute is not None:
        comp.set("meshdir", meshdir_attribute if meshdir_attribute is not None
                 else str(out_dir))
    etree.SubElement(root, "option", integrator="implicitfast")
    default = etree.SubElement(root, "default")
    etree.SubElement(etree.SubElement(default, "default", attrib={"class": "visual"}), "geom",
                     contype="0", conaffinity="0", group="2")
    etree.SubElement(etree.SubElement(default, "default", attrib={"class": "collision"}),
                     "geom", group="3")
    asset = etree.SubElement(root, "asset")
    world = etree.SubElement(root, "worldbody")

    children: dict[str, list[int]] = {}
    for i, j in enumerate(robot.joints):
        children.setdefault(j.parent, []).append(i)
    X_world = tree.X_PJ  # joint frames in parents, at zero motion
    mapped: list[MjcfJoint] = []
    actuated: list[tuple[str, Joint]] = []
    changed: list[str] = []
    bodies: list[tuple[str, str]] = []
    welded = _welded_groups(robot, children)
    own = set(robot.joint_order)  # the joints that move on their own

    # Depth first, children in document order, without recursion (chains may be long).
    stack: list[tuple[etree._Element, Link, F64, Joint | None, F64, bool]] = [
        (world, robot.link(tree.root), np.eye(4), None, np.eye(4), True)]
    while stack:
        parent_el, link, T_parent, joint, T_world_parent, static_chain = stack.pop()
        T_world_joint = T_world_parent @ T_parent
        parts = _decompose(joint) if joint is not None else []
        free = static_chain and [k for k, _ in parts] == ["slide", "slide", "slide", "ball"]
        root_free = joint is None and floating_base == "free"
        as_world = joint is None and link.name == _WORLD and not root_free
        if as_world:
            body = world
            bodies.append((link.name, _WORLD))
        else:
            name = ctx.names.take("body", link.name, own=True) if link.name != _WORLD \
                else ctx.names.take("body", "world_link")
            body = etree.SubElement(world if free else parent_el, "body", name=name)
            _set_pose(body, T_world_joint if free else T_parent,
                      f"joint {joint.name!r}" if joint is not None else f"link {link.name!r}")
            bodies.append((link.name, name))
        if root_free:
            etree.SubElement(body, "freejoint", name=ctx.names.take("joint", f"{link.name}_free"))
        if joint is not None:
            if not parts and joint_spec(joint.type).nq:
                ctx.report(_DROPPED, f"joint {joint.name!r} has a zero axis and does not move; "
                           "written as a fixed joint", joint.line,
                           f"/robot/joint[@name={joint.name!r}]")
            mapped.append(_write_joints(ctx, body, joint, parts, free, T_world_joint, armature))
            one_dof = joint_spec(joint.type).kind in (JointKind.ROTATION, JointKind.TRANSLATION)
            if parts and joint.name in own and one_dof:
                actuated.append((mapped[-1].joints[0], joint))
        if as_world:
            if link.inertial is not None and link.inertial.mass:
                ctx.report(_DROPPED, f"mass of the root link {link.name!r} dropped: it is "
                           "MuJoCo's world body", link.inertial.line,
                           f"/robot/link[@name={link.name!r}]/inertial")
        else:
            _write_inertial(ctx, body, link, bool(parts) or root_free, welded, inertia,
                            changed)
        _write_geoms(ctx, meshes, body, link, geometry)
        still = static_chain and not parts and not root_free
        for ci in reversed(children.get(link.name, [])):
            cj = robot.joints[ci]
            stack.append((body, robot.link(cj.child), X_world[ci], cj, T_world_joint, still))

    order = {n: i for i, n in enumerate(robot.joint_names)}
    mapped.sort(key=lambda m: order[m.urdf])
    for el in meshes.elements:
        asset.append(el)
    if not len(asset):
        root.remove(asset)
    _write_equalities(ctx, root, mapped)
    actuated.sort(key=lambda a: order[a[1].name])
    names = _write_actuators(root, actuated, actuators, kp)
    _report_dropped(ctx, robot, geometry)
    text = etree.tostring(root, pretty_print=True, encoding="unicode")
    return MjcfResult(xml=text, diagnostics=tuple(ctx.diags), joints=tuple(mapped),
                      actuators=names, meshes=tuple(meshes.written),
                      changed_inertia=tuple(changed), bodies=tuple(bodies))


def _check_options(actuators: str, floating_base: str, inertia: str, geometry: str,
                   kp: float, armature: float) -> None:
    for name, value, allowed in (("actuators", actuators, ("position", "motor", "none")),
                                 ("floating_base", floating_base, ("fixed", "free")),
                                 ("inertia", inertia, ("exact", "balance")),
                                 ("geometry", geometry, ("all", "visual", "collision", "none"))):
        if value not in allowed:
            raise BadArgumentError(f"{name}={value!r}: expected one of "
                                   f"{', '.join(map(repr, allowed))}", code=BAD_ARGUMENT)
    for name, num in (("kp", kp), ("armature", armature)):
        if not (isinstance(num, (int, float)) and math.isfinite(num) and num >= 0):
            raise BadArgumentError(f"{name}={num!r}: expected a finite number >= 0",
                                   code=BAD_ARGUMENT)


def _welded_groups(robot: Robot, children: dict[str, list[int]]) -> dict[str, list[str]]:
    """For each link, the links welded to it below (through fixed joints), itself first."""
    out: dict[str, list[str]] = {}
    for lk in robot.links:
        members, todo = [], [lk.name]
        while todo:
            name = todo.pop()
            members.append(name)
            todo += [robot.joints[ci].child for ci in reversed(children.get(name, []))
                     if joint_spec(robot.joints[ci].type).kind is JointKind.FIXED]
        out[lk.name] = members
    return out


def _write_joints(ctx: _Ctx, body: etree._Element, j: Joint, parts: list[tuple[str, F64]],
                  free: bool, T_world_joint: F64, armature: float) -> MjcfJoint:
    spec = joint_spec(j.type)
    where = f"/robot/joint[@name={j.name!r}]"
    if free:
        etree.SubElement(body, "freejoint", name=j.name)
        return MjcfJoint(urdf=j.name, joints=(j.name,), kinds=("free",),
                         free_pose=tuple(tuple(float(x) for x in row) for row in T_world_joint))
    names: list[str] = []
    kinds: list[str] = []
    lim = j.limit
    dyn = j.dynamics
    for k, (kind, ax) in enumerate(parts):
        if len(parts) == 1:
            name = j.name
        else:
            coord = spec.coordinates[k] if kind != "ball" else "rotation"
            name = ctx.names.take("joint", f"{j.name}_{coord}")
        el = etree.SubElement(body, "joint", name=name, type=kind)
        if kind != "ball":
            el.set("axis", _vec(ax))
        if spec.limited and lim is not None and lim.lower is not None \
                and lim.upper is not None and len(parts) == 1:
            lo, hi = float(lim.lower), float(lim.upper)
            if not (math.isfinite(lo) and math.isfinite(hi)):
                el.set("limited", "false")  # an infinite bound is no bound (as in urdfkit)
            elif lo < hi:
                el.set("limited", "true")
                el.set("range", f"{_num(lo)} {_num(hi)}")
            else:
                ctx.report(_DROPPED, f"limit lower={lo!r} upper={hi!r} is not an interval; "
                           "the joint is written unlimited", lim.line, f"{where}/limit")
        else:
            el.set("limited", "false")
        if dyn is not None and len(parts) == 1:
            for attr, value in (("damping", dyn.damping), ("frictionloss", dyn.friction)):
                if value is None or value == 0:
                    continue
                if math.isfinite(value) and value > 0:
                    el.set(attr, _num(value))
                else:
                    ctx.report(_DROPPED, f"{attr} {value!r} not carried over (MuJoCo needs a "
                               "finite value >= 0)", dyn.line, f"{where}/dynamics")
        if armature:
            el.set("armature", _num(armature))
        names.append(name)
        kinds.append(kind)
    if dyn is not None and len(parts) > 1 and (dyn.damping or dyn.friction):
        ctx.report(_DROPPED, f"dynamics of {j.type.value} joint {j.name!r} not carried over "
                   "(one value for several MuJoCo joints)", dyn.line, f"{where}/dynamics")
    mimic = None
    if j.mimic is not None and spec.kind is not JointKind.FIXED \
            and j.name not in ctx.robot.joint_order:
        leader = ctx.robot.joint(j.mimic.joint)
        lead = None if joint_spec(leader.type).kind is JointKind.FIXED else leader.name
        if lead is not None and not _decompose(leader):
            raise URDFError(f"joint {j.name!r} mimics {leader.name!r}, whose zero axis gives "
                            "it no MuJoCo joint to follow", code=MJCF_UNSUPPORTED)
        if not parts:
            return MjcfJoint(urdf=j.name)
        mimic = (lead, j.mimic.factor, j.mimic.shift)
    return MjcfJoint(urdf=j.name, joints=tuple(names), kinds=tuple(kinds), mimic=mimic)


def _write_inertial(ctx: _Ctx, body: etree._Element, link: Link, moving: bool,
                    welded: dict[str, list[str]], policy: str, changed: list[str]) -> None:
    where = f"/robot/link[@name={link.name!r}]/inertial"
    ine = link.inertial
    mass = float(ine.mass) if ine is not None else 0.0
    if ine is not None and not (np.all(np.isfinite(ine.inertia.matrix())) and math.isfinite(mass)
                                and np.all(np.isfinite(ine.origin.matrix()))):
        raise URDFError(f"link {link.name!r}: the inertial holds a NaN or infinite number",
                        code=MJCF_INERTIA)
    if ine is not None and mass < 0:
        raise URDFError(f"link {link.name!r}: negative mass {mass!r} kg; MuJoCo needs mass "
                        ">= 0", code=MJCF_INERTIA)
    T = ine.origin.matrix() if ine is not None else np.eye(4)
    w, V = _principal(ine.inertia.matrix()) if ine is not None else (np.zeros(3), np.eye(3))
    if ine is not None and not np.any(ine.inertia.matrix()):
        V = np.eye(3)
    scale = max(float(np.max(np.abs(w))), 1e-300)
    bad = w[0] < -_TRIANGLE_ROUNDING * scale or w[0] + w[1] < w[2] * (1 - _TRIANGLE_ROUNDING)
    if mass > 0 or np.any(w != 0):
        if bad:
            new = _balanced(w)
            if policy == "exact":
                raise URDFError(f"link {link.name!r}: principal inertia {_vec(w)} kg·m² is not "
                                "physical (A + B >= C and all >= 0 is what MuJoCo accepts); "
                                f"inertia='balance' would write {_vec(new)}",
                                code=MJCF_INERTIA)
            ctx.report(MJCF_INERTIA, f"principal inertia {_vec(w)} kg·m² is not physical; "
                       f"balanced to {_vec(new)}", ine.line if ine else link.line, where)
            changed.append(link.name)
            w = new
        else:  # rounding: onto the boundary
            w = np.maximum(w, 0.0)
            if w[0] + w[1] < w[2]:
                w[2] = w[0] + w[1]
    if moving and _refused_as_massless(ctx.robot, welded[link.name], mass, w):
        what = "no mass" if sum(_mass(ctx.robot.link(x)) for x in welded[link.name]) <= \
            _MINVAL else "no rotational inertia"
        ctx.report(_MASSLESS, f"moving link {link.name!r} has {what} (with the links welded "
                   f"to it), which MuJoCo refuses; given {_num(MASSLESS_MASS)} kg and "
                   f"{_num(MASSLESS_INERTIA)} kg·m² more", ine.line if ine else link.line,
                   f"/robot/link[@name={link.name!r}]")
        if mass <= 0:
            mass = MASSLESS_MASS
        w = w + MASSLESS_INERTIA
    if mass <= 0 and not np.any(w):
        return
    el = etree.SubElement(body, "inertial", pos=_vec(T[:3, 3]), mass=_num(mass))
    R = T[:3, :3] @ V
    el.set("quat", _vec(_quat_wxyz(R)))
    el.set("diaginertia", _vec(w))


#: Below this a group's mass or principal inertia counts as none (MuJoCo's mjMINVAL is
#: 1e-15; a margin keeps rounding from deciding).
_MINVAL = 1e-14


def _refused_as_massless(robot: Robot, group: list[str], mass: float, w: F64) -> bool:
    """Whether MuJoCo would refuse a moving body: the mass, or the smallest principal
    inertia, summed over it and the bodies welded to it, is (nearly) zero."""
    total_mass = max(mass, 0.0)
    total_min = float(np.min(w)) if np.any(w) else 0.0
    for name in group[1:]:
        lk = robot.link(name)
        if lk.inertial is not None:
            total_mass += max(float(lk.inertial.mass), 0.0)
            total_min += max(float(_principal(lk.inertial.inertia.matrix())[0][0]), 0.0)
    return total_mass <= _MINVAL or total_min <= _MINVAL


def _mass(link: Link) -> float:
    return float(link.inertial.mass) if link.inertial is not None else 0.0


def _write_geoms(ctx: _Ctx, meshes: _Meshes, body: etree._Element, link: Link,
                 which: str) -> None:
    if which in ("all", "visual"):
        for k, v in enumerate(link.visuals):
            where = f"/robot/link[@name={link.name!r}]/visual[{k + 1}]"
            el = _write_geom(ctx, meshes, body, v, "visual", where)
            if el is None:
                continue
            rgba = _rgba(ctx.robot, v.material)
            if rgba is not None:
                el.set("rgba", _vec(rgba))
            mat = v.material
            if mat is not None and (mat.texture or (mat.name and ctx.robot.materials and any(
                    m.name == mat.name and m.texture for m in ctx.robot.materials))):
                ctx.report(_DROPPED, "texture not carried over (the colour is)", mat.line,
                           f"{where}/material")
    if which in ("all", "collision"):
        for k, c in enumerate(link.collisions):
            where = f"/robot/link[@name={link.name!r}]/collision[{k + 1}]"
            _write_geom(ctx, meshes, body, c, "collision", where)


def _write_geom(ctx: _Ctx, meshes: _Meshes, body: etree._Element, item: Visual | Collision,
                cls: str, where: str) -> etree._Element | None:
    """One visual or collision as a ``<geom>`` of class ``cls``, placed by its origin; None
    when its geometry is left out (reported by `_geom`)."""
    attrs = _geom(ctx, meshes, item.geometry, where)
    if attrs is None:
        return None
    el = etree.SubElement(body, "geom", attrib={"class": cls, **attrs})
    if item.name:
        el.set("name", ctx.names.take("geom", item.name))
    _set_pose(el, item.origin.matrix(), f"{where}/origin")
    return el


def _write_equalities(ctx: _Ctx, root: etree._Element, mapped: list[MjcfJoint]) -> None:
    rows = [m for m in mapped if m.mimic is not None]
    if not rows:
        return
    eq = etree.SubElement(root, "equality")
    by_urdf = {m.urdf: m for m in mapped}
    for m in rows:
        assert m.mimic is not None
        leader, mult, off = m.mimic
        el = etree.SubElement(eq, "joint", name=ctx.names.take("equality", f"mimic_{m.urdf}"),
                              joint1=m.joints[0])
        if leader is None:
            el.set("polycoef", f"{_num(off)} 0 0 0 0")
        else:
            el.set("joint2", by_urdf[leader].joints[0])
            el.set("polycoef", f"{_num(off)} {_num(mult)} 0 0 0")


def _write_actuators(root: etree._Element, actuated: list[tuple[str, Joint]], kind: str,
                     kp: float) -> tuple[str, ...]:
    if kind == "none" or not actuated:
        return ()
    act = etree.SubElement(root, "actuator")
    names: list[str] = []
    for mj_name, j in actuated:
        lim = j.limit
        el = etree.SubElement(act, kind, name=mj_name, joint=mj_name)
        effort = None if lim is None or lim.effort is None or not 0 < lim.effort < math.inf \
            else lim.effort
        if kind == "position":
            el.set("kp", _num(kp))
            if joint_spec(j.type).limited and lim is not None and lim.lower is not None \
                    and lim.upper is not None and lim.lower < lim.upper \
                    and math.isfinite(lim.lower) and math.isfinite(lim.upper):
                el.set("ctrllimited", "true")
                el.set("ctrlrange", f"{_num(lim.lower)} {_num(lim.upper)}")
            else:
                el.set("ctrllimited", "false")
        elif effort is not None:
            el.set("ctrllimited", "true")
            el.set("ctrlrange", f"{_num(-effort)} {_num(effort)}")
        else:
            el.set("ctrllimited", "false")
        if effort is not None:
            el.set("forcelimited", "true")
            el.set("forcerange", f"{_num(-effort)} {_num(effort)}")
        names.append(mj_name)
    return tuple(names)


def _element_tag(raw: Any) -> str | None:
    """The local tag of a kept element; None for comments, PIs and kept text."""
    tag = raw.tag
    if not isinstance(tag, str) or tag.startswith("!"):
        return None
    return tag.rpartition("}")[2]


def _report_dropped(ctx: _Ctx, robot: Robot, geometry: str) -> None:
    for raw in robot.extras:
        tag = _element_tag(raw)
        if tag is None:
            continue
        ref = raw.get("reference")
        what = f"<{tag}{f' reference={ref!r}' if ref else ''}>"
        ctx.report(_DROPPED, f"{what} not carried over (simulator plugins, sensors and "
                   "controllers have no MJCF counterpart here)", raw.line, f"/robot/{tag}")
    for t in robot.transmissions:
        ctx.report(_DROPPED, f"transmission {t.name!r} not carried over (actuators are made "
                   "per joint)", t.line, f"/robot/transmission[@name={t.name!r}]")
    for m in robot.materials:
        if m.texture:
            ctx.report(_DROPPED, f"texture of material {m.name!r} not carried over", m.line,
                       f"/robot/material[@name={m.name!r}]")
    velocity = [j for j in robot.joints if j.limit is not None and j.limit.velocity]
    if velocity:
        first = velocity[0]
        assert first.limit is not None
        names = ", ".join(j.name for j in velocity[:6]) + (", ..." if len(velocity) > 6 else "")
        ctx.report(_DROPPED, f"velocity limits of {len(velocity)} joints not carried over "
                   f"(MuJoCo has no joint velocity limit): {names}", first.limit.line,
                   f"/robot/joint[@name={first.name!r}]/limit/@velocity")
    for j in robot.joints:
        where = f"/robot/joint[@name={j.name!r}]"
        if j.safety_controller is not None:
            ctx.report(_DROPPED, "safety controller not carried over", j.safety_controller.line,
                       f"{where}/safety_controller")
        if j.calibration is not None:
            ctx.report(_DROPPED, "calibration not carried over", j.calibration.line,
                       f"{where}/calibration")
        for raw in j.extras:
            tag = _element_tag(raw)
            if tag is not None:
                ctx.report(_DROPPED, f"<{tag}> not carried over", raw.line, f"{where}/{tag}")
    for lk in robot.links:
        for raw in lk.extras:
            tag = _element_tag(raw)
            if tag is not None:
                ctx.report(_DROPPED, f"<{tag}> not carried over", raw.line,
                           f"/robot/link[@name={lk.name!r}]/{tag}")
    if geometry != "all":
        ctx.report(_DROPPED, f"geometry={geometry!r}: other geometry not written", robot.line,
                   "/robot")


def to_mjcf(robot: Robot, *, meshdir: str | os.PathLike[str] | None = None,
            copy_meshes: bool = True, actuators: Actuators = "position",
            floating_base: FloatingBase = "fixed", kp: float = 100.0,
            inertia: InertiaPolicy = "exact", geometry: Geometry = "all",
            armature: float = 0.0, meshdir_attribute: str | None = None,
            packages: Mapping[str, str | os.PathLike[str]] | None = None,
            model_name: str | None = None) -> str:
    """The robot as MJCF text (the options are [`convert`][urdfkit.mjcf.convert]'s).

    Each diagnostic of the conversion (what could not be carried over) is issued as a
    [`URDFWarning`][urdfkit.errors.URDFWarning]; use [`convert`][urdfkit.mjcf.convert] to
    get them as data.
    """
    result = convert(robot, meshdir=meshdir, copy_meshes=copy_meshes, actuators=actuators,
                     floating_base=floating_base, kp=kp, inertia=inertia, geometry=geometry,
                     armature=armature, meshdir_attribute=meshdir_attribute,
                     packages=packages, model_name=model_name)
    for d in result.diagnostics:
        warnings.warn(URDFWarning(d), stacklevel=2)
    return result.xml


# -- verification (needs MuJoCo) ---------------------------------------------------------

@dataclass(slots=True, frozen=True, kw_only=True)
class VerifyReport:
    """What [`verify`][urdfkit.mjcf.verify] measured (metres, kg, kg·m²).

    Attributes:
        configurations: How many configurations were compared (q = 0 and the random ones).
        bodies: How many bodies were compared.
        max_position_error: Largest body-origin coordinate difference from urdfkit's FK (m).
        max_rotation_error: Largest rotation-matrix entry difference.
        max_mass_error: Largest body mass difference (kg).
        total_mass_error: |total MuJoCo mass - total URDF mass| (kg).
        max_com_error: Largest centre-of-mass coordinate difference (m).
        max_inertia_error: Largest entry difference of the inertia about the COM in
            the world frame (kg·m²), over the unchanged links.
        max_equality_error: Largest mimic equality residual at the compared
            configurations, from MuJoCo's own constraint rows.
        actuators: The number of actuators in the compiled model.
        changed: Links whose inertia the conversion balanced (left out of the inertia
            maximum).
        tol: The tolerance ``ok`` uses.
    """

    configurations: int
    bodies: int
    max_position_error: float
    max_rotation_error: float
    max_mass_error: float
    total_mass_error: float
    max_com_error: float
    max_inertia_error: float
    max_equality_error: float
    actuators: int
    changed: tuple[str, ...] = ()
    tol: float = 1e-9

    @property
    def ok(self) -> bool:
        """Every error within ``tol``."""
        return max(self.max_position_error, self.max_rotation_error, self.max_mass_error,
                   self.max_com_error, self.max_inertia_error,
                   self.max_equality_error) <= self.tol and \
            self.total_mass_error <= self.tol + MASSLESS_MASS * self.bodies

    def __str__(self) -> str:
        return (f"{'ok' if self.ok else 'MISMATCH'}: {self.bodies} bodies at "
                f"{self.configurations} configurations; pose error {self.max_position_error:.2e} "
                f"m, rotation {self.max_rotation_error:.2e}; mass {self.max_mass_error:.2e} kg "
                f"(total {self.total_mass_error:.2e}), COM {self.max_com_error:.2e} m, inertia "
                f"{self.max_inertia_error:.2e} kg·m²; mimic equality {self.max_equality_error:.2e}"
                f"; {self.actuators} actuators"
                + (f"; inertia balanced on {len(self.changed)} links" if self.changed
                   else ""))


def qpos(model: Any, result: MjcfResult, robot: Robot, q: F64) -> F64:
    """MuJoCo ``qpos`` for urdfkit configurations ``q`` (n, dof): values by joint name,
    ball quaternions reordered to (w, x, y, z), free joints as world poses, mimic joints
    from their equality, a free root at the identity."""
    tree = robot.tree()
    n = q.shape[0]
    out = np.tile(np.asarray(model.qpos0, dtype=np.float64), (n, 1))
    values = {}
    for m in result.joints:
        j = tree.joint_index(m.urdf)
        if tree.q_index[j] < 0:
            continue
        s = tree.q_slice(m.urdf)
        block = q[:, s]
        values[m.urdf] = block
        spec = joint_spec(robot.joint(m.urdf).type)
        i = 0
        for name, kind in zip(m.joints, m.kinds, strict=True):
            adr = int(model.joint(name).qposadr[0])
            if kind in ("hinge", "slide"):
                out[:, adr] = block[:, i]
                i += 1
            elif kind == "ball":
                quat = block[:, i:i + 4]
                norm = np.linalg.norm(quat, axis=1, keepdims=True)
                unit = np.where(norm > 0, quat / np.where(norm > 0, norm, 1.0),
                                [0.0, 0.0, 0.0, 1.0])
                out[:, adr:adr + 4] = unit[:, [3, 0, 1, 2]]
                i += 4
            else:  # free: world pose of the body
                vals = spec.normalize(block.copy())
                M = spec.transform(vals)
                P = np.asarray(m.free_pose) @ M
                out[:, adr:adr + 3] = P[:, :3, 3]
                out[:, adr + 3:adr + 7] = np.array([_quat_wxyz(R) for R in P[:, :3, :3]])
    # mimic joints, in dependency order (a chain follows its leader)
    pending = [m for m in result.joints if m.mimic is not None]
    done: dict[str, F64] = {k: v[:, 0] for k, v in values.items() if v.shape[1] == 1}
    for _ in range(len(pending) + 1):
        rest = []
        for m in pending:
            assert m.mimic is not None
            leader, mult, off = m.mimic
            if leader is None:
                val = np.full(n, off)
            elif leader in done:
                val = mult * done[leader] + off
            else:
                rest.append(m)
                continue
            done[m.urdf] = val
            out[:, int(model.joint(m.joints[0]).qposadr[0])] = val
        pending = rest
    return out


def verify(robot: Robot, mjcf: str | MjcfResult, *, n: int = 100, seed: int = 0,
           tol: float = 1e-9, result: MjcfResult | None = None,
           xml_path: str | os.PathLike[str] | None = None) -> VerifyReport:
    """Compile ``mjcf`` with MuJoCo and compare it with ``robot``.

    At q = 0 and ``n`` random in-limit configurations (set through ``qpos`` by joint
    name, mimic joints by their equality), every body's world pose after
    ``mj_kinematics`` is compared with urdfkit's FK of the link of the same name, and
    MuJoCo's mimic equality residuals are read after ``mj_forward``; every body's mass,
    world COM and world inertia about the COM is compared with the URDF's.

    Args:
        robot: The URDF robot.
        mjcf: The result of [`convert`][urdfkit.mjcf.convert] (or its text, with
            ``result`` giving the joint map; text alone only works for robots whose
            joints all map one-to-one).
        n: Number of random configurations.
        seed: Their seed.
        tol: The tolerance of [`VerifyReport.ok`][urdfkit.mjcf.VerifyReport].
        result: The joint map, when ``mjcf`` is text.
        xml_path: Compile this file (the written MJCF, so that relative mesh paths
            resolve from its folder) instead of the text.

    Raises:
        MissingExtraError: MuJoCo is not installed.
        URDFError: ``mjcf-unsupported`` when MuJoCo cannot compile the text (its
            message is included).
    """
    try:
        import mujoco
    except ImportError:
        raise MissingExtraError("urdfkit.mjcf.verify needs MuJoCo: pip install mujoco") \
            from None
    res = mjcf if isinstance(mjcf, MjcfResult) else result
    text = mjcf.xml if isinstance(mjcf, MjcfResult) else mjcf
    if res is None:
        res = convert(robot, geometry="none", inertia="balance")
    try:
        model = (mujoco.MjModel.from_xml_path(os.fspath(xml_path)) if xml_path is not None
                 else mujoco.MjModel.from_xml_string(text))
    except ValueError as err:
        raise URDFError(f"MuJoCo cannot compile the MJCF: {err}", code=MJCF_UNSUPPORTED) \
            from None
    data = mujoco.MjData(model)
    tree = robot.tree()
    from .kinematics.forward import fk, random_configuration

    Q = np.vstack([np.zeros((1, tree.dof)), random_configuration(tree, n, rng=seed)])
    for j, jt in enumerate(tree.joint_types):  # q = 0 with unit quaternions
        spec = joint_spec(jt)
        if spec.quaternion is not None and tree.q_index[j] >= 0:
            Q[0, int(tree.q_index[j]) + spec.quaternion + 3] = 1.0
    X = fk(tree, Q)  # (n+1, n_links, 4, 4)
    body_of = dict(res.bodies)
    try:
        P = qpos(model, res, robot, Q)
        bodies = [(tree.link_index(lk), int(model.body(body_of[lk]).id))
                  for lk in tree.link_names]
    except KeyError as err:
        raise URDFError(f"the MJCF does not fit the robot: {err}", code=MJCF_UNSUPPORTED) \
            from None
    li = np.array([b[0] for b in bodies])
    bi = np.array([b[1] for b in bodies])
    pos_err = rot_err = eq_err = 0.0
    for k in range(Q.shape[0]):
        data.qpos[:] = P[k]
        mujoco.mj_forward(model, data)
        pos_err = max(pos_err, float(np.max(np.abs(data.xpos[bi] - X[k, li, :3, 3]))))
        R = data.xmat[bi].reshape(-1, 3, 3)
        rot_err = max(rot_err, float(np.max(np.abs(R - X[k, li, :3, :3]))))
        rows = np.asarray(data.efc_type[:data.nefc]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        if np.any(rows):
            eq_err = max(eq_err, float(np.max(np.abs(data.efc_pos[:data.nefc][rows]))))
    # mass properties, at the last configuration
    changed = set(res.changed_inertia)
    mass_err = com_err = inertia_err = 0.0
    total_urdf = 0.0
    for name in tree.link_names:
        lk = robot.link(name)
        b = int(model.body(body_of[name]).id)
        m_urdf = _mass(lk)
        total_urdf += m_urdf
        mass_err = max(mass_err, abs(float(model.body_mass[b]) - m_urdf))
        if name in changed:  # balanced: mass and COM as written, the inertia not
            if m_urdf > 0 and lk.inertial is not None:
                T = X[-1, tree.link_index(name)] @ lk.inertial.origin.matrix()
                com_err = max(com_err, float(np.max(np.abs(data.xipos[b] - T[:3, 3]))))
            continue
        if lk.inertial is None or (m_urdf == 0 and not np.any(lk.inertial.inertia.matrix())):
            continue
        T = X[-1, tree.link_index(name)] @ lk.inertial.origin.matrix()
        I_urdf = T[:3, :3] @ lk.inertial.inertia.matrix() @ T[:3, :3].T
        Rm = data.ximat[b].reshape(3, 3)
        I_mj = Rm @ np.diag(model.body_inertia[b]) @ Rm.T
        inertia_err = max(inertia_err, float(np.max(np.abs(I_mj - I_urdf))))
        if m_urdf > 0:
            com_err = max(com_err, float(np.max(np.abs(data.xipos[b] - T[:3, 3]))))
    total_err = abs(float(np.sum(model.body_mass)) - total_urdf)
    return VerifyReport(configurations=Q.shape[0], bodies=len(bodies),
                        max_position_error=pos_err, max_rotation_error=rot_err,
                        max_mass_error=mass_err, total_mass_error=total_err,
                        max_com_error=com_err, max_inertia_error=inertia_err,
                        max_equality_error=eq_err, actuators=int(model.nu),
                        changed=tuple(res.changed_inertia), tol=tol)

