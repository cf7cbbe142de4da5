"""The editing algebra: operations on a [`Robot`][urdfkit.model.Robot] that return a new robot.

Each operation is also a `Robot` method (``robot.reroot("foot")``).  None of them
mutates anything: the result shares every element object the edit does not change *by
identity* (the same `Link`, `Joint`, `Visual`, `Origin` objects), rebuilds only what
changed, and keeps unknown content (``extras``, vendor attributes, ``<gazebo>`` blocks,
comments).  Writing an edited robot therefore changes only the edited elements.

What each operation preserves is proven in ``tests/test_edit.py`` on every robot of the
test corpus by forward kinematics: the world pose of every surviving link, visual,
collision and inertial frame, the total mass and the composite inertia, to 1e-12.

Units are the model's: metres, radians, kilograms, kg·m².
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, Literal, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._so3 import inverse_transform, matrix_to_rpy, origin_matrix
from .errors import (
    BAD_ARGUMENT,
    BAD_ARGUMENT_TYPE,
    EDIT_NAME_CLASH,
    EDIT_NOT_TREE,
    REROOT_JOINT,
    BadArgumentError,
    BadArgumentTypeError,
    Diagnostic,
    Severity,
    UnknownNameError,
    URDFError,
)
from .model import (
    SHAPES,
    Inertia,
    Inertial,
    Joint,
    JointType,
    Link,
    Material,
    Mesh,
    Origin,
    RawElement,
    Robot,
    Transmission,
)
from .model._services import provide
from .model.joint_types import JointKind, joint_spec

if TYPE_CHECKING:
    from .model import Geometry

__all__ = [
    "add_link",
    "attach",
    "merge_fixed",
    "prefix",
    "remove_subtree",
    "rename",
    "replace_joint",
    "replace_link",
    "reroot",
    "scale",
    "subtree",
]

F64 = NDArray[np.float64]
_T = TypeVar("_T")
_FIXED = JointType("fixed")
_JOINT_FIELDS = frozenset(f.name for f in fields(Joint))
_LINK_FIELDS = frozenset(f.name for f in fields(Link))
_SHAPE_OF: dict[type[Any], Any] = {s.cls: s for s in SHAPES.values()}


# -- frames -------------------------------------------------------------------------------

def _matrix(o: Origin) -> F64:
    return origin_matrix(o.xyz, o.rpy, o.quat_xyzw)


def _vec(a: Iterable[Any]) -> tuple[float, float, float]:
    x, y, z = (float(v) + 0.0 for v in a)  # + 0.0 turns -0.0 into 0.0
    return (x, y, z)


def _origin(T: F64, like: Origin | None = None) -> Origin:
    """The origin of the rigid transform ``T`` (xyz in metres, rpy in radians), keeping
    the extras of ``like`` (the origin it replaces)."""
    R = T[:3, :3]
    rpy = (0.0, 0.0, 0.0) if np.array_equal(R, np.eye(3)) else _vec(matrix_to_rpy(R))
    xyz = _vec(T[:3, 3])
    if like is None:
        return Origin(xyz=xyz, rpy=rpy)
    return dataclasses.replace(like, xyz=xyz, rpy=rpy, quat_xyzw=None)


def _compose(T: F64 | None, o: Origin) -> Origin:
    """``o`` moved into the frame in which its own frame sits at ``T`` (None: identity,
    and ``o`` itself comes back)."""
    if T is None:
        return o
    return _origin(T @ _matrix(o), like=o)


def _as_origin(value: Origin | ArrayLike | None) -> Origin:
    if value is None:
        return Origin()
    if isinstance(value, Origin):
        return value
    try:
        T = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        T = np.zeros(0)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise BadArgumentTypeError(f"origin must be an Origin or a 4x4 pose, got {value!r}",
                                   code=BAD_ARGUMENT_TYPE)
    return _origin(T)


# -- errors and topology --------------------------------------------------------------------

def _located(robot: Robot, code: str, what: str, message: str,
             element: Link | Joint | None = None) -> tuple[Diagnostic]:
    """The diagnostic of a refused edit: its code, the file and line of ``element`` and
    its element path (raised as ``URDFError(diagnostics=...)``)."""
    file = robot.display_source or robot.source or "<string>"
    path = ""
    line = None
    if element is not None:
        kind = "joint" if isinstance(element, Joint) else "link"
        path = f"/robot/{kind}[@name={element.name!r}]"
        line = element.line
    return (Diagnostic(code=code, severity=Severity.ERROR, message=f"{what}: {message}",
                       file=file, line=line, path=path),)


@dataclass(slots=True)
class _Tree:
    """The links and joints of a robot as a tree: each link's parent joint, each link's
    child joints (document order) and the links from the root down (parents first)."""

    root: str
    parent_joint: dict[str, Joint]
    children: dict[str, list[Joint]]
    order: list[str]

    def below(self, link: str) -> list[str]:
        """``link`` and every link below it, parents first."""
        out = [link]
        for name in out:
            out.extend(j.child for j in self.children[name])
        return out


def _tree(robot: Robot, what: str) -> _Tree:
    """The robot's tree, or a located ``edit-not-tree`` error saying why it is none."""
    names = robot.link_names
    seen: set[str] = set()
    for lk in robot.links:
        if lk.name in seen:
            raise URDFError(diagnostics=_located(robot, EDIT_NOT_TREE, what,
                                                 f"two links are named {lk.name!r}", lk))
        seen.add(lk.name)
    parent_joint: dict[str, Joint] = {}
    children: dict[str, list[Joint]] = {n: [] for n in names}
    jnames: set[str] = set()
    for j in robot.joints:
        if j.name in jnames:
            raise URDFError(diagnostics=_located(robot, EDIT_NOT_TREE, what,
                                                 f"two joints are named {j.name!r}", j))
        jnames.add(j.name)
        for end in (j.parent, j.child):
            if end not in children:
                raise URDFError(diagnostics=_located(robot, EDIT_NOT_TREE, what,
                              f"joint {j.name!r} names link {end!r}, which the robot does "
                              "not define", j))
        if j.child in parent_joint:
            raise URDFError(diagnostics=_located(robot, EDIT_NOT_TREE, what,
                          f"link {j.child!r} is the child of two joints, "
                          f"{parent_joint[j.child].name!r} and {j.name!r}", j))
        parent_joint[j.child] = j
        children[j.parent].append(j)
    roots = [n for n in names if n not in parent_joint]
    if len(roots) != 1:
        why = ("every link has a parent joint (the joints form a cycle)" if not roots else
               f"it has {len(roots)} root links ({', '.join(map(repr, roots[:5]))}), "
               "expected one")
        raise URDFError(diagnostics=_located(robot, EDIT_NOT_TREE, what, why))
    order = [roots[0]]
    for name in order:
        order.extend(j.child for j in children[name])
    if len(order) != len(names):
        lost = next(n for n in names if n not in set(order))
        raise URDFError(diagnostics=_located(robot, EDIT_NOT_TREE, what,
                      f"link {lost!r} is in a cycle of joints not connected to the root "
                      f"{roots[0]!r}", robot.link(lost)))
    return _Tree(roots[0], parent_joint, children, order)


def _check_name(value: object, what: str) -> str:
    if not isinstance(value, str):
        raise BadArgumentTypeError(f"{what}: a name must be a string, got {value!r}",
                                   code=BAD_ARGUMENT_TYPE)
    if not value:
        raise BadArgumentError(f"{what}: a name must not be empty", code=BAD_ARGUMENT)
    return value


def _clash(robot: Robot, what: str, kind: str, names: Iterable[str]) -> None:
    dup = sorted(set(names))
    if dup:
        shown = ", ".join(map(repr, dup[:5])) + (f", ... ({len(dup) - 5} more)"
                                                   if len(dup) > 5 else "")
        raise URDFError(diagnostics=_located(robot, EDIT_NAME_CLASH, what,
                      f"the robot already has {kind} named {shown} (give a prefix, or "
                      "rename them first)"))


# -- the robot's layout (the order of top-level kinds in the file) ------------------------

def _relayout(robot: Robot, kept: Mapping[str, Sequence[bool]],
              added: Mapping[str, int]) -> str | None:
    """The robot's ``layout`` after dropping the items of each kind whose ``kept`` flag is
    False and appending ``added[kind]`` items after the last of their kind."""
    layout = robot.layout
    groups = {"m": robot.materials, "l": robot.links, "j": robot.joints,
              "t": robot.transmissions, "x": robot.extras}
    if layout is None or any(layout.count(k) != len(v) for k, v in groups.items()) \
            or len(layout) != sum(len(v) for v in groups.values()):
        return None
    out: list[str] = []
    pos = dict.fromkeys(groups, 0)
    for k in layout:
        mask = kept.get(k)
        if mask is None or mask[pos[k]]:
            out.append(k)
        pos[k] += 1
    for k, n in added.items():
        if n <= 0:
            continue
        last = max((i for i, c in enumerate(out) if c == k), default=None)
        at = len(out) if last is None else last + 1
        out[at:at] = [k] * n
    return "".join(out)


def _grow(layout: str | None, letters: str) -> str | None:
    return None if layout is None else layout + letters


# -- references in kept content -------------------------------------------------------------

def _raw_renamed(x: RawElement, links: Mapping[str, str], joints: Mapping[str, str]) -> RawElement:
    """``x`` with ``<gazebo reference=>`` and ros2_control ``<joint name=>`` renamed (the
    same object when nothing in it changes)."""
    tag = x.tag
    if tag == "gazebo":
        ref = x.get("reference")
        if ref is None:
            return x
        new = links.get(ref, joints.get(ref, ref))
        if new == ref:
            return x
        el = x.element()
        el.set("reference", new)
        return RawElement(element=el)
    if tag == "ros2_control":
        el = x.element()
        changed = False
        for j in el.iter("joint"):
            name = j.get("name")
            if name is not None and joints.get(name, name) != name:
                j.set("name", joints[name])
                changed = True
        return RawElement(element=el) if changed else x
    return x


def _raw_without(x: RawElement, links: set[str], joints: set[str]) -> RawElement | None:
    """``x`` without what refers to removed links or joints: None for a ``<gazebo>`` block
    about one, a ros2_control block without the removed ``<joint>`` entries."""
    tag = x.tag
    if tag == "gazebo":
        ref = x.get("reference")
        return None if ref is not None and (ref in links or ref in joints) else x
    if tag == "ros2_control":
        el = x.element()
        gone = [j for j in el.iter("joint") if j.get("name") in joints]
        if not gone:
            return x
        for j in gone:
            parent = j.getparent()
            if parent is not None:
                parent.remove(j)
        return RawElement(element=el)
    return x


def _without(robot: Robot, links: set[str], joints: set[str], *,
             link_kept: Sequence[bool], joint_kept: Sequence[bool],
             added: Mapping[str, int] | None = None) -> Robot:
    """The robot without the named links and joints (masks of the kept ones given) and
    what refers only to them: transmissions of removed joints (a transmission that also
    drives a kept joint keeps that joint), ``<gazebo reference=>`` blocks, ros2_control
    joint entries."""
    new_links = tuple(lk for lk, k in zip(robot.links, link_kept, strict=True) if k)
    new_joints = tuple(j for j, k in zip(robot.joints, joint_kept, strict=True) if k)
    trans: list[Transmission] = []
    t_kept: list[bool] = []
    for t in robot.transmissions:
        left = tuple(tj for tj in t.joints if tj.name not in joints)
        if len(left) == len(t.joints):
            trans.append(t)
            t_kept.append(True)
        elif left:
            trans.append(dataclasses.replace(t, joints=left, layout=None))
            t_kept.append(True)
        else:
            t_kept.append(False)
    extras: list[RawElement] = []
    x_kept: list[bool] = []
    for x in robot.extras:
        y = _raw_without(x, links, joints)
        x_kept.append(y is not None)
        if y is not None:
            extras.append(y)
    layout = _relayout(robot, {"l": link_kept, "j": joint_kept, "t": t_kept, "x": x_kept},
                       added or {})
    return dataclasses.replace(robot, links=new_links, joints=new_joints,
                               transmissions=tuple(trans), extras=tuple(extras),
                               layout=layout)


# -- renaming -----------------------------------------------------------------------------

def _renamed(robot: Robot, *, link: Callable[[str], str], joint: Callable[[str], str],
             material: Callable[[str], str] | None = None,
             transmission: Callable[[str], str] | None = None) -> Robot:
    """Every name and every reference to it renamed by the given functions: links
    (joint parent and child, ``<gazebo reference>``), joints (mimic, transmissions,
    ``<gazebo reference>``, ros2_control), and optionally materials (visual references)
    and transmissions (their names and their actuators')."""
    lmap = {n: link(n) for n in robot.link_names}
    lmap = {k: v for k, v in lmap.items() if k != v}
    jmap = {n: joint(n) for n in robot.joint_names}
    jmap = {k: v for k, v in jmap.items() if k != v}
    mfn = material

    def mat(m: Material | None) -> Material | None:
        if m is None or m.name is None or mfn is None:
            return m
        new = mfn(m.name)
        return m if new == m.name else dataclasses.replace(m, name=new)

    materials = tuple(mat(m) or m for m in robot.materials)
    links: list[Link] = []
    for lk in robot.links:
        visuals = tuple(v if mat(v.material) is v.material
                        else dataclasses.replace(v, material=mat(v.material))
                        for v in lk.visuals)
        changed = lk.name in lmap or any(a is not b for a, b in zip(visuals, lk.visuals,
                                                                      strict=True))
        links.append(dataclasses.replace(lk, name=lmap.get(lk.name, lk.name), visuals=visuals)
                     if changed else lk)
    joints: list[Joint] = []
    for j in robot.joints:
        changes: dict[str, Any] = {}
        if j.name in jmap:
            changes["name"] = jmap[j.name]
        if j.parent in lmap:
            changes["parent"] = lmap[j.parent]
        if j.child in lmap:
            changes["child"] = lmap[j.child]
        if j.mimic is not None and j.mimic.joint in jmap:
            changes["mimic"] = dataclasses.replace(j.mimic, joint=jmap[j.mimic.joint])
        joints.append(dataclasses.replace(j, **changes) if changes else j)
    trans: list[Transmission] = []
    for t in robot.transmissions:
        tjs = tuple(tj if tj.name not in jmap else dataclasses.replace(tj, name=jmap[tj.name])
                    for tj in t.joints)
        tch: dict[str, Any] = {}
        if any(a is not b for a, b in zip(tjs, t.joints, strict=True)):
            tch["joints"] = tjs
        if transmission is not None:
            if transmission(t.name) != t.name:
                tch["name"] = transmission(t.name)
            acts = tuple(a if transmission(a.name) == a.name
                         else dataclasses.replace(a, name=transmission(a.name))
                         for a in t.actuators)
            if any(a is not b for a, b in zip(acts, t.actuators, strict=True)):
                tch["actuators"] = acts
        trans.append(dataclasses.replace(t, **tch) if tch else t)
    extras = tuple(_raw_renamed(x, lmap, jmap) for x in robot.extras)
    return dataclasses.replace(robot, materials=materials, links=tuple(links),
                               joints=tuple(joints), transmissions=tuple(trans),
                               extras=extras)


def rename(robot: Robot, old: str, new: str, *,
           kind: Literal["link", "joint"] | None = None) -> Robot:
    """The robot with the link and/or joint ``old`` called ``new``, and every reference
    to it updated: joint parent and child, mimic, transmissions, ``<gazebo reference>``
    and ros2_control joint names.

    ``kind`` limits the rename to the link or the joint when both have the name (URDF
    allows a link and a joint to share one); by default both are renamed.

    Raises:
        UnknownNameError: No link or joint is called ``old``.
        URDFError: ``edit-name-clash``, when ``new`` is taken.
    """
    what = f"rename({old!r}, {new!r})"
    _check_name(new, what)
    if kind not in (None, "link", "joint"):
        raise BadArgumentError(f"{what}: kind must be 'link', 'joint' or None, got {kind!r}",
                               code=BAD_ARGUMENT)
    is_link = kind != "joint" and robot.has_link(old)
    is_joint = kind != "link" and robot.has_joint(old)
    if not (is_link or is_joint):
        known = ((robot.link_names if kind != "joint" else ())
                 + (robot.joint_names if kind != "link" else ()))
        raise UnknownNameError(kind or "link or joint", old, known, context="rename")
    if old == new:
        return robot
    if is_link:
        _clash(robot, what, "a link", [new] if robot.has_link(new) else [])
    if is_joint:
        _clash(robot, what, "a joint", [new] if robot.has_joint(new) else [])

    def lf(n: str) -> str:
        return new if is_link and n == old else n

    def jf(n: str) -> str:
        return new if is_joint and n == old else n

    return _renamed(robot, link=lf, joint=jf)


def prefix(robot: Robot, p: str) -> Robot:
    """The robot with ``p`` put before every link, joint, top-level material,
    transmission and actuator name, and every reference updated (as
    [`rename`][urdfkit.edit.rename] does); the robot's own name is kept."""
    if not isinstance(p, str):
        raise BadArgumentTypeError(f"prefix must be a string, got {p!r}", code=BAD_ARGUMENT_TYPE)
    if not p:
        return robot

    def add(n: str) -> str:
        return p + n

    return _renamed(robot, link=add, joint=add, material=add, transmission=add)


_prefixed = prefix  # for attach, whose ``prefix`` argument hides the function


# -- replacing, adding, removing ------------------------------------------------------------

def _changes(what: str, allowed: frozenset[str], changes: dict[str, Any]) -> None:
    bad = sorted(set(changes) - allowed)
    if bad:
        raise BadArgumentError(f"{what}: no field {', '.join(map(repr, bad))}; fields are "
                               f"{', '.join(sorted(allowed - {'line', 'layout'}))}",
                               code=BAD_ARGUMENT)


def _replaced(robot: Robot, kind: Literal["joint", "link"], name: str, what: str,
              changes: dict[str, Any]) -> Robot:
    """The tail of replace_joint and replace_link: rename first (everywhere), then swap
    the one element for its replaced copy, keeping every other element as it is."""
    new_name = changes.pop("name", name)
    if new_name != name:
        robot = rename(robot, name, _check_name(new_name, what), kind=kind)
        name = new_name
    if not changes:
        return robot
    if kind == "joint":
        j = robot.joint(name)
        nj = dataclasses.replace(j, **changes)
        return dataclasses.replace(robot, joints=tuple(nj if e is j else e for e in robot.joints))
    lk = robot.link(name)
    nl = dataclasses.replace(lk, **changes)
    return dataclasses.replace(robot, links=tuple(nl if e is lk else e for e in robot.links))


def replace_joint(robot: Robot, name: str, /, **changes: Any) -> Robot:
    """The robot with the joint ``name`` replaced by ``dataclasses.replace(joint,
    **changes)``; every other element is kept as it is.

    A new ``name`` renames the joint everywhere (as [`rename`][urdfkit.edit.rename]); a
    ``type`` may be given as its name (``type="fixed"``).  Example:
    ``robot.replace_joint("q4", limit=dataclasses.replace(robot.joint("q4").limit, upper=0.1))``.
    """
    robot.joint(name)
    what = f"replace_joint({name!r})"
    _changes(what, _JOINT_FIELDS, changes)
    if "type" in changes and not isinstance(changes["type"], JointType):
        try:
            changes["type"] = JointType(str(changes["type"]))
        except ValueError:
            raise BadArgumentError(f"{what}: unknown joint type {changes['type']!r}; "
                                   f"expected one of {', '.join(t.value for t in JointType)}",
                                   code=BAD_ARGUMENT) from None
    return _replaced(robot, "joint", name, what, changes)


def replace_link(robot: Robot, name: str, /, **changes: Any) -> Robot:
    """The robot with the link ``name`` replaced by ``dataclasses.replace(link,
    **changes)`` (a new ``name`` renames it everywhere)."""
    robot.link(name)
    what = f"replace_link({name!r})"
    _changes(what, _LINK_FIELDS, changes)
    return _replaced(robot, "link", name, what, changes)


def add_link(robot: Robot, link: Link, joint: Joint) -> Robot:
    """The robot with ``link`` added below ``joint.parent`` through ``joint``, whose child
    must be the new link (both are appended after their kind's last element)."""
    if not isinstance(link, Link) or not isinstance(joint, Joint):
        raise BadArgumentTypeError("add_link(link, joint) takes a Link and a Joint, got "
                                   f"{type(link).__name__} and {type(joint).__name__}",
                                   code=BAD_ARGUMENT_TYPE)
    what = f"add_link({link.name!r})"
    if joint.child != link.name:
        raise BadArgumentError(f"{what}: the joint's child is {joint.child!r}, expected the new "
                               f"link {link.name!r}", code=BAD_ARGUMENT)
    if not robot.has_link(joint.parent):
        raise UnknownNameError("link", joint.parent, robot.link_names,
                               context=f"{what}: joint {joint.name!r}'s parent")
    _clash(robot, what, "a link", [link.name] if robot.has_link(link.name) else [])
    _clash(robot, what, "a joint", [joint.name] if robot.has_joint(joint.name) else [])
    return dataclasses.replace(robot, links=(*robot.links, link), joints=(*robot.joints, joint),
                               layout=_relayout(robot, {}, {"l": 1, "j": 1}))


def remove_subtree(robot: Robot, link: str) -> Robot:
    """The robot without ``link``, the links below it and the joints into them, and
    without what refers only to them (transmissions, ``<gazebo reference>`` blocks,
    ros2_control joint entries)."""
    robot.link(link)
    tree = _tree(robot, f"remove_subtree({link!r})")
    if link == tree.root:
        raise BadArgumentError(f"remove_subtree({link!r}): {link!r} is the root; removing it "
                               "would leave no robot", code=BAD_ARGUMENT)
    gone = set(tree.below(link))
    gone_joints = {j.name for j in robot.joints if j.child in gone}
    return _without(robot, gone, gone_joints,
                    link_kept=[lk.name not in gone for lk in robot.links],
                    joint_kept=[j.child not in gone for j in robot.joints])


def subtree(robot: Robot, root_link: str) -> Robot:
    """The part of the robot from ``root_link`` down, as a robot whose root it is (its
    frame becomes the world frame; the poses of its links relative to it are kept)."""
    robot.link(root_link)
    tree = _tree(robot, f"subtree({root_link!r})")
    keep = set(tree.below(root_link))
    gone = {lk.name for lk in robot.links if lk.name not in keep}
    kept_j = [j.parent in keep and j.child in keep for j in robot.joints]
    gone_joints = {j.name for j, k in zip(robot.joints, kept_j, strict=True) if not k}
    return _without(robot, gone, gone_joints,
                    link_kept=[lk.name in keep for lk in robot.links], joint_kept=kept_j)


def attach(robot: Robot, other: Robot, at_link: str, *, origin: Origin | ArrayLike | None = None,
           prefix: str = "", joint_name: str | None = None) -> Robot:
    """The robot with ``other`` (a gripper, a second arm) fixed to ``at_link``.

    One fixed joint ``joint_name`` (default ``"<at_link>_to_<other's root>"``) places
    other's root at ``origin`` (an [`Origin`][urdfkit.model.Origin] or a 4x4 pose in
    ``at_link``'s frame, metres; default identity).  ``prefix`` is put before other's
    names first (see [`prefix`][urdfkit.edit.prefix]).  Other's links, joints,
    transmissions and kept content are appended; its materials are added unless the
    robot defines an equal one of the same name.

    Raises:
        URDFError: ``edit-name-clash`` when a link, joint or material name is taken (use
            ``prefix``), ``edit-not-tree`` when other is not a tree.
    """
    robot.link(at_link)
    if not isinstance(other, Robot):
        raise BadArgumentTypeError(f"attach: other must be a Robot, got {type(other).__name__}",
                                   code=BAD_ARGUMENT_TYPE)
    what = f"attach(at {at_link!r})"
    _check_name(at_link, what)
    if prefix:
        other = _prefixed(other, prefix)
    top = _check_name(_tree(other, what).root, f"{what}: the attached robot's root")
    name = _check_name(joint_name if joint_name is not None else f"{at_link}_to_{top}", what)
    _clash(robot, what, "links", [n for n in other.link_names if robot.has_link(n)])
    _clash(robot, what, "joints", [n for n in (*other.joint_names, name) if robot.has_joint(n)])
    mats: list[Material] = []
    ours = {m.name: m for m in robot.materials if m.name is not None}
    clashing = []
    for m in other.materials:
        mine = ours.get(m.name) if m.name is not None else None
        if mine is None:
            mats.append(m)
        elif mine != m:
            clashing.append(m.name or "")
    _clash(robot, what, "materials (defined differently)", clashing)
    fix = Joint(name=name, type=_FIXED, parent=at_link, child=top, origin=_as_origin(origin))
    spaces = dict(robot.namespaces)
    for k, v in other.namespaces:
        spaces.setdefault(k, v)
    layout = _relayout(robot, {}, {"m": len(mats), "l": len(other.links),
                                   "j": len(other.joints) + 1,
                                   "t": len(other.transmissions), "x": len(other.extras)})
    return dataclasses.replace(
        robot, materials=(*robot.materials, *mats), links=(*robot.links, *other.links),
        joints=(*robot.joints, fix, *other.joints),
        transmissions=(*robot.transmissions, *other.transmissions),
        extras=(*robot.extras, *other.extras), namespaces=tuple(spaces.items()), layout=layout)


# -- reroot ------------------------------------------------------------------------------

def unique_name(name: str, taken: set[str]) -> str:
    """``name``, or ``name_2``, ``name_3``, ... : the first not in ``taken``, which it joins."""
    out, k = name, 1
    while out in taken:
        k += 1
        out = f"{name}_{k}"
    taken.add(out)
    return out


def _negated(j: Joint, changes: dict[str, Any]) -> dict[str, Any]:
    """``changes`` plus what negating the joint's value mirrors: position limits, soft
    limits and calibration (a rising edge seen moving the other way is a falling one)."""
    def neg(x: float | None) -> float | None:
        return None if x is None else -x + 0.0

    if j.limit is not None:
        changes["limit"] = dataclasses.replace(j.limit, lower=neg(j.limit.upper),
                                               upper=neg(j.limit.lower))
    sc = j.safety_controller
    if sc is not None:
        changes["safety_controller"] = dataclasses.replace(
            sc, soft_lower_limit=neg(sc.soft_upper_limit),
            soft_upper_limit=neg(sc.soft_lower_limit))
    cal = j.calibration
    if cal is not None:
        changes["calibration"] = dataclasses.replace(
            cal, rising=neg(cal.falling), falling=neg(cal.rising),
            reference_position=neg(cal.reference_position))
    return changes


def reroot(robot: Robot, link: str, *, keep_axes: bool = False) -> Robot:
    """The robot with ``link`` as its root; every link's pose relative to ``link`` is
    what it was, at every configuration.

    The joints on the path from the old root to ``link`` are reversed (parent and child
    swapped) and their origins re-expressed.  A reversed joint keeps its name.  By
    default its axis is negated, so it keeps its configuration value and with it its
    limits, mimic, calibration and transmissions: the same ``q`` gives the same relative
    poses.  With ``keep_axes=True`` the axis keeps its direction and the joint's value
    changes sign instead: its limits, soft limits and calibration are mirrored (lower,
    upper = -upper, -lower) and mimic multipliers and offsets follow, so the same ``q``
    with the reversed joints' entries negated gives the same poses.

    A revolute or continuous joint whose axis does not pass through the origin of its
    parent link's frame cannot carry that frame as its child (a URDF joint turns its
    child about the child's own origin); such a joint gets a frame link
    ``<joint>_reversed`` on its axis, with a fixed joint ``<joint>_reversed_fixed`` to
    the link, so no link frame moves.

    Raises:
        URDFError: ``reroot-joint`` for a planar or floating joint on the path (the
            inverse of its motion has other coordinates), ``edit-not-tree`` for a robot
            that is not a tree; both name the element and its line.
    """
    what = f"reroot({link!r})"
    robot.link(link)
    tree = _tree(robot, what)
    if link == tree.root:
        return robot
    path: list[Joint] = []
    cur = link
    while cur != tree.root:
        j = tree.parent_joint[cur]
        path.append(j)
        cur = j.parent
    for j in path:
        if joint_spec(j.type).kind is JointKind.COMPOUND:
            raise URDFError(diagnostics=_located(
                robot, REROOT_JOINT, what,
                f"the {j.type.value} joint {j.name!r} lies on the path from {tree.root!r} "
                f"to {link!r}; the inverse of its motion has other coordinates than the "
                "motion, so it cannot be reversed with the same configuration (replace "
                "the joint first, or choose a root on the same side of it)", j))
    sign = -1.0 if keep_axes else 1.0
    taken_l, taken_j = set(robot.link_names), set(robot.joint_names)
    swapped: dict[int, Joint] = {}
    flipped: set[str] = set()
    new_links: list[Link] = []
    new_joints: list[Joint] = []
    for j in path:
        kind = joint_spec(j.type).kind
        X = _matrix(j.origin)
        inv = inverse_transform(X)
        ends: dict[str, Any] = dict(parent=j.child, child=j.parent,
                                    parent_extras=j.child_extras,
                                    parent_extra_attrib=j.child_extra_attrib,
                                    child_extras=j.parent_extras,
                                    child_extra_attrib=j.parent_extra_attrib)
        if kind is JointKind.FIXED:
            swapped[id(j)] = dataclasses.replace(j, origin=_origin(inv, like=j.origin), **ends)
            continue
        if keep_axes:
            flipped.add(j.name)
            ends = _negated(j, ends)
        a = np.asarray(j.axis_or_default, dtype=np.float64)
        b = X[:3, :3] @ a  # the axis in the parent frame
        p = X[:3, 3]
        n = float(np.linalg.norm(b))
        on_axis = n == 0.0 or float(np.linalg.norm(np.cross(p, b / n))) <= 1e-15 * max(
            1.0, float(np.linalg.norm(p)))
        if kind is JointKind.TRANSLATION or on_axis:
            # Tr(-q R a) O^-1 = O^-1 . Tr(-q R_O a) (slide), and R(a, -q) O^-1 =
            # O^-1 . R(R_O a, -q) when the axis passes through the parent's origin.
            swapped[id(j)] = dataclasses.replace(j, origin=_origin(inv, like=j.origin),
                                                 axis=_vec(-sign * b), **ends)
            continue
        # R(a, -q) O^-1: turn about -a at the old child's origin into a frame link on the
        # axis, then a fixed joint O^-1 to the old parent.
        frame = unique_name(f"{j.name}_reversed", taken_l)
        fixed = unique_name(f"{j.name}_reversed_fixed", taken_j)
        ends.update(child=frame, child_extras=(), child_extra_attrib=())
        swapped[id(j)] = dataclasses.replace(j, origin=Origin(), axis=_vec(-sign * a), **ends)
        new_links.append(Link(name=frame))
        new_joints.append(Joint(name=fixed, type=_FIXED, parent=frame, child=j.parent,
                                origin=_origin(inv), child_extras=j.parent_extras,
                                child_extra_attrib=j.parent_extra_attrib))
    if flipped:
        # q'_J = s_J q_J and q_J = m q_L + o give q'_J = s_J s_L m q'_L + s_J o.
        for j in robot.joints:
            m = j.mimic
            if m is None or (j.name not in flipped and m.joint not in flipped):
                continue
            sj = -1.0 if j.name in flipped else 1.0
            sl = -1.0 if m.joint in flipped else 1.0
            base = swapped.get(id(j), j)
            mult = m.multiplier if m.multiplier is not None or sj * sl == 1.0 else 1.0
            swapped[id(j)] = dataclasses.replace(base, mimic=dataclasses.replace(
                m, multiplier=None if mult is None else sj * sl * mult + 0.0,
                offset=None if m.offset is None else sj * m.offset + 0.0))
    joints = tuple(swapped.get(id(j), j) for j in robot.joints) + tuple(new_joints)
    return dataclasses.replace(robot, links=(*robot.links, *new_links), joints=joints,
                               layout=_relayout(robot, {}, {"l": len(new_links),
                                                            "j": len(new_joints)}))


# -- merge_fixed ------------------------------------------------------------------------------

def _inertial_in(T: F64 | None, i: Inertial) -> tuple[float, F64, F64]:
    """Mass (kg), centre of mass (m) and inertia about it (kg·m²) of ``i``, in the frame in
    which its link's frame sits at ``T``."""
    M = _matrix(i.origin)
    if T is not None:
        M = T @ M
    R = M[:3, :3]
    return float(i.mass), M[:3, 3].copy(), R @ i.inertia.matrix() @ R.T


def _lumped(parts: list[tuple[F64 | None, Inertial]]) -> Inertial:
    """One inertial for the rigid union of ``parts`` (each an inertial and where its link
    sits), about the combined centre of mass by the parallel-axis theorem, with axes of
    the frame they are expressed in.  A single part is only re-expressed."""
    if len(parts) == 1:
        T, i = parts[0]
        return i if T is None else dataclasses.replace(i, origin=_compose(T, i.origin))
    each = [_inertial_in(T, i) for T, i in parts]
    mass = sum(m for m, _, _ in each)
    com = (sum((m * c for m, c, _ in each), np.zeros(3)) / mass if mass != 0.0
           else np.zeros(3))  # massless parts: inertia about the frame origin
    total = np.zeros((3, 3))
    for m, c, inertia_c in each:
        d = c - com
        total += inertia_c + m * (float(d @ d) * np.eye(3) - np.outer(d, d))
    base = parts[0][1]
    inertia = dataclasses.replace(
        base.inertia, ixx=float(total[0, 0]), ixy=float(total[0, 1]), ixz=float(total[0, 2]),
        iyy=float(total[1, 1]), iyz=float(total[1, 2]), izz=float(total[2, 2]))
    origin = dataclasses.replace(base.origin, xyz=_vec(com), rpy=(0.0, 0.0, 0.0),
                                 quat_xyzw=None)
    return dataclasses.replace(base, origin=origin, mass=mass, inertia=inertia)


def _moved(T: F64 | None, v: _T) -> _T:
    origin: Origin = v.origin  # type: ignore[attr-defined]
    new = _compose(T, origin)
    return v if new is origin else dataclasses.replace(v, origin=new)  # type: ignore[type-var]


def merge_fixed(robot: Robot, keep: Iterable[str] = ()) -> Robot:
    """The robot with every link joined to its parent by a fixed joint lumped into the
    parent (CAD exports produce dozens of them).

    The merged link's visuals and collisions move to the surviving link with composed
    origins, its mass properties are combined with the survivor's about the joint
    centre of mass (parallel-axis theorem), its kept content and ``<gazebo
    reference>`` blocks go to the survivor, and the joints below it hang from the
    survivor with composed origins.  Materials are kept.

    ``keep`` names links (or fixed joints) whose frames must stay: a kept link is not
    merged into its parent (links may still be merged into it).  A fixed joint that
    another joint mimics or a transmission drives is kept too.
    """
    what = "merge_fixed()"
    if isinstance(keep, str):
        keep = (keep,)
    tree = _tree(robot, what)
    keep_links: set[str] = set()
    keep_joints: set[str] = set()
    for name in keep:
        if robot.has_link(name):
            keep_links.add(name)
        elif robot.has_joint(name):
            keep_joints.add(name)
        else:
            raise UnknownNameError("link or joint", str(name),
                                   robot.link_names + robot.joint_names, context="merge_fixed keep")
    used = {j.mimic.joint for j in robot.joints if j.mimic is not None}
    used |= {tj.name for t in robot.transmissions for tj in t.joints}
    target: dict[str, str] = {tree.root: tree.root}
    where: dict[str, F64 | None] = {tree.root: None}
    merged: set[str] = set()
    for name in tree.order:
        for j in tree.children[name]:
            c = j.child
            if joint_spec(j.type).kind is JointKind.FIXED and c not in keep_links \
                    and j.name not in keep_joints and j.name not in used:
                target[c] = target[name]
                T = where[name]
                X = None if j.origin.is_identity else _matrix(j.origin)
                where[c] = X if T is None else T if X is None else T @ X
                merged.add(j.name)
            else:
                target[c] = c
                where[c] = None
    if not merged:
        return robot
    into: dict[str, list[Link]] = {}
    for lk in robot.links:
        if target[lk.name] != lk.name:
            into.setdefault(target[lk.name], []).append(lk)
    links: list[Link] = []
    for lk in robot.links:
        if target[lk.name] != lk.name:
            continue
        extra = into.get(lk.name)
        if not extra:
            links.append(lk)
            continue
        visuals = list(lk.visuals)
        collisions = list(lk.collisions)
        extras = list(lk.extras)
        parts: list[tuple[F64 | None, Inertial]] = []
        if lk.inertial is not None:
            parts.append((None, lk.inertial))
        for m in extra:
            T = where[m.name]
            visuals += [_moved(T, v) for v in m.visuals]
            collisions += [_moved(T, c) for c in m.collisions]
            extras += m.extras
            if m.inertial is not None:
                parts.append((T, m.inertial))
        inertial = _lumped(parts) if parts else None
        if inertial is not None and inertial == lk.inertial:
            inertial = lk.inertial  # e.g. a massless sensor frame merged in
        if inertial is lk.inertial and len(visuals) == len(lk.visuals) \
                and len(collisions) == len(lk.collisions) and len(extras) == len(lk.extras):
            links.append(lk)  # the merged links bring nothing
            continue
        layout = _grow(lk.layout, ("i" if lk.inertial is None and inertial is not None else "")
                       + "v" * (len(visuals) - len(lk.visuals))
                       + "c" * (len(collisions) - len(lk.collisions))
                       + "x" * (len(extras) - len(lk.extras)))
        links.append(dataclasses.replace(lk, inertial=inertial, visuals=tuple(visuals),
                                         collisions=tuple(collisions), extras=tuple(extras),
                                         layout=layout))
    joints: list[Joint] = []
    for j in robot.joints:
        if j.name in merged:
            continue
        if target[j.parent] != j.parent:
            j = dataclasses.replace(j, parent=target[j.parent],
                                    origin=_compose(where[j.parent], j.origin))
        joints.append(j)
    gone = {name for name, t in target.items() if t != name}
    retarget = {n: target[n] for n in gone}
    kept = tuple(_raw_renamed(x, retarget, {}) for x in robot.extras)
    layout = _relayout(robot, {"l": [lk.name not in gone for lk in robot.links],
                               "j": [j.name not in merged for j in robot.joints]}, {})
    return dataclasses.replace(robot, links=tuple(links), joints=tuple(joints), extras=kept,
                               layout=layout)


# -- scale ---------------------------------------------------------------------------------

def scale(robot: Robot, factor: float, *, masses: bool = False) -> Robot:
    """The robot ``factor`` times bigger: every origin's translation, primitive size and
    mesh scale, and what prismatic joints measure in metres (position limits, velocity,
    acceleration, deceleration and jerk limits, soft limits, calibration, mimic offsets;
    a mimic between a prismatic and a rotating joint has its multiplier scaled).  With
    ``masses=True`` masses scale by ``factor**3`` and inertias by ``factor**5`` (the same
    density); otherwise mass properties stay.  Rotations and angles do not change.
    """
    if isinstance(factor, bool) or not isinstance(factor, (int, float, np.floating, np.integer)):
        raise BadArgumentTypeError(f"scale factor must be a number, got {factor!r}",
                                   code=BAD_ARGUMENT_TYPE)
    f = float(factor)
    if not math.isfinite(f) or f <= 0.0:
        raise BadArgumentError(f"scale factor must be finite and positive, got {factor!r} "
                               "(a mirror image is no rigid motion)", code=BAD_ARGUMENT)
    if f == 1.0 and not masses:
        return robot

    def org(o: Origin) -> Origin:
        if o.xyz == (0.0, 0.0, 0.0):
            return o
        return dataclasses.replace(o, xyz=_vec(v * f for v in o.xyz))

    def geo(g: Geometry | None) -> Geometry | None:
        if g is None:
            return None
        if isinstance(g, Mesh):
            s = g.scale if g.scale is not None else (1.0, 1.0, 1.0)
            return dataclasses.replace(g, scale=_vec(v * f for v in s))
        spec = _SHAPE_OF.get(type(g))
        if spec is None:
            return g
        ch: dict[str, Any] = {}
        for a in spec.attrs:
            v = getattr(g, a.name)
            ch[a.name] = _vec(x * f for x in v) if a.count == 3 else float(v) * f
        out: Geometry = dataclasses.replace(g, **ch)
        return out

    def part(v: _T) -> _T:
        return dataclasses.replace(v, origin=org(v.origin),  # type: ignore[type-var, attr-defined]
                                   geometry=geo(v.geometry))  # type: ignore[attr-defined]

    def inert(i: Inertial | None) -> Inertial | None:
        if i is None:
            return None
        if not masses:
            return dataclasses.replace(i, origin=org(i.origin))
        f5 = f ** 5
        it: Inertia = i.inertia
        return dataclasses.replace(
            i, origin=org(i.origin), mass=i.mass * f ** 3,
            inertia=dataclasses.replace(it, ixx=it.ixx * f5, ixy=it.ixy * f5, ixz=it.ixz * f5,
                                        iyy=it.iyy * f5, iyz=it.iyz * f5, izz=it.izz * f5))

    links = tuple(dataclasses.replace(
        lk, inertial=inert(lk.inertial), visuals=tuple(part(v) for v in lk.visuals),
        collisions=tuple(part(c) for c in lk.collisions)) for lk in robot.links)

    def metres(j: Joint) -> bool:
        return joint_spec(j.type).kind is JointKind.TRANSLATION

    by_name = {j.name: j for j in robot.joints}

    def times(x: float | None, k: float) -> float | None:
        return None if x is None else x * k

    joints: list[Joint] = []
    for j in robot.joints:
        ch: dict[str, Any] = {"origin": org(j.origin)}
        if metres(j):
            if j.limit is not None:
                lim = j.limit
                ch["limit"] = dataclasses.replace(
                    lim, lower=times(lim.lower, f), upper=times(lim.upper, f),
                    velocity=times(lim.velocity, f), acceleration=times(lim.acceleration, f),
                    deceleration=times(lim.deceleration, f), jerk=times(lim.jerk, f))
            if j.safety_controller is not None:
                sc = j.safety_controller
                ch["safety_controller"] = dataclasses.replace(
                    sc, soft_lower_limit=times(sc.soft_lower_limit, f),
                    soft_upper_limit=times(sc.soft_upper_limit, f))
            if j.calibration is not None:
                cal = j.calibration
                ch["calibration"] = dataclasses.replace(
                    cal, rising=times(cal.rising, f), falling=times(cal.falling, f),
                    reference_position=times(cal.reference_position, f))
        if j.mimic is not None and j.mimic.joint in by_name:
            leader = by_name[j.mimic.joint]
            k = f ** (int(metres(j)) - int(metres(leader)))
            mult = j.mimic.multiplier
            if k != 1.0 and mult is None:
                mult = 1.0
            ch["mimic"] = dataclasses.replace(
                j.mimic, multiplier=times(mult, k),
                offset=times(j.mimic.offset, f if metres(j) else 1.0))
        joints.append(dataclasses.replace(j, **ch))
    return dataclasses.replace(robot, links=links, joints=tuple(joints))


# The Robot methods of the same names call these (urdfkit.model._services).
for _name in __all__:
    provide(_name, globals()[_name])
del _name
