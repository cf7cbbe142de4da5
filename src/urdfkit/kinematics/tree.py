"""The kinematic tree: a robot's links and joints compiled into read-only arrays.

[`KinematicTree.from_robot`][urdfkit.kinematics.tree.KinematicTree.from_robot] checks the topology (one root,
every joint naming known links, no cycles), applies the spec defaults the document model leaves out
(axis (1, 0, 0), mimic multiplier 1 and offset 0, limits) and stores what forward
kinematics needs as index-aligned numpy arrays, in the style of pinocchio's model:

* links are indexed in document order (``link_names``), joints too (``joint_names``);
* ``q`` holds the actuated joints
  ([`KinematicTree.joint_order`][urdfkit.kinematics.tree.KinematicTree], the same as
  [`urdfkit.Robot.joint_order`][urdfkit.model.Robot.joint_order]): 1 value per revolute, continuous or
  prismatic joint, 3 per planar joint (x, y, angle) and 7 per floating joint (x, y, z, qx, qy,
  qz, qw);
* a mimic joint follows ``multiplier * source + offset``; chains of mimics are folded
  into one multiplier and offset on the independent joint at the end of the chain.

The tree is immutable: every array has ``writeable = False``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._so3 import origin_matrix
from ..errors import (
    CODES,
    CONFIG_JOINT,
    CYCLE,
    DUPLICATE_JOINT,
    DUPLICATE_LINK,
    MIMIC_TYPE,
    MISSING_CHILD,
    MISSING_PARENT,
    NOT_DESCENDANT,
    BadArgumentError,
    Diagnostic,
    Severity,
    UnknownNameError,
    URDFError,
)
from ..model import Joint, JointType, Robot, independent_joints
from ..model._services import provide
from ..model.joint_types import JointKind, joint_spec, plane_basis
from ..parse.validate import validate_robot

__all__ = ["JOINT_CODES", "KinematicTree", "plane_basis"]

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]

JOINT_CODES: dict[JointType, int] = {t: joint_spec(t).code for t in JointType}
"""Integer codes of the joint types in [`KinematicTree.jtype`][urdfkit.kinematics.tree.KinematicTree]."""

#: Diagnostic codes that concern the tree (the others, e.g. materials, do not).
_TREE_CODES = frozenset({
    "no-links", "unknown-link", "multiple-roots", "no-root", "two-parents", "cycle",
    "self-loop", "mimic-missing", "mimic-self", "mimic-cycle", "mimic-fixed",
    "missing-parent", "missing-child",
})


def _unpickle_tree(values: dict[str, Any]) -> KinematicTree:
    """A pickled [`KinematicTree`][urdfkit.kinematics.tree.KinematicTree], read-only again."""
    for v in values.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    return KinematicTree(**values)


def _frozen(a: Any, dtype: Any = np.float64) -> Any:
    arr = np.array(a, dtype=dtype)
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, slots=True, eq=False)
class KinematicTree:
    """A robot compiled for kinematics: names, topology and per-joint constant arrays.

    Build it with [`from_robot`][urdfkit.kinematics.tree.KinematicTree.from_robot] (or ``robot.tree()``).
    Index-aligned fields:

    Attributes:
        name: The robot's name (None when it has none).
        link_names: Link names in document order; index ``i`` of every per-link array.
        joint_names: Joint names in document order; index of every per-joint array.
        joint_types: The [`JointType`][urdfkit.model.JointType] of each joint.
        joint_order: Names of the actuated joints, the order of ``q``.
        dof: Length of ``q`` (sum of the actuated joints' ``nq``).
        nv: Number of velocity coordinates (``dof`` minus one per floating joint):
            the columns of a Jacobian.
        root: The root link's name.
        parent: (n_links,) index of each link's parent link, -1 for the root.
        parent_joint_index: (n_links,) index of the joint whose child the link is,
            -1 for the root.
        joint_parent: (n_joints,) parent link index of each joint.
        joint_child: (n_joints,) child link index of each joint.
        in_tree: (n_joints,) False for joints that are not tree edges (a self-loop, or
            the extra parents of a link with several, where urdfdom keeps the last joint
            by name); such joints take their ``q`` values but move nothing.
        topo_order: (n_links,) link indices, every parent before its children
            (depth-first, children in document order of their joints).
        X_PJ: (n_joints, 4, 4) pose of each joint frame in its parent link frame at
            zero motion (the ``<origin>``).
        axis: (n_joints, 3) unit axis in the joint frame; zero for a zero axis (the
            joint then does not move), for fixed and for floating joints.
        jtype: (n_joints,) int8 type codes, see [`JOINT_CODES`][urdfkit.kinematics.tree.JOINT_CODES].
        q_index: (n_joints,) first index in ``q`` of each actuated joint, else -1.
        v_index: (n_joints,) first Jacobian column of each actuated joint, else -1.
        mimic_src: (n_joints,) for a mimic joint the index of the independent joint it
            finally follows (-1 if that is a fixed joint, whose value is 0); else -1.
        mimic_mult: (n_joints,) folded multiplier (1 for other joints).
        mimic_off: (n_joints,) folded offset, rad or m (0 for other joints).
        lower: (dof,) lower position limits (rad or m; -inf when unlimited).
        upper: (dof,) upper position limits (rad or m; +inf when unlimited).
        robot: The robot the tree was built from.
    """

    name: str | None
    link_names: tuple[str, ...]
    joint_names: tuple[str, ...]
    joint_types: tuple[JointType, ...]
    joint_order: tuple[str, ...]
    dof: int
    nv: int
    root: str
    parent: I64
    parent_joint_index: I64
    joint_parent: I64
    joint_child: I64
    in_tree: NDArray[np.bool_]
    topo_order: I64
    X_PJ: F64
    axis: F64
    jtype: NDArray[np.int8]
    q_index: I64
    v_index: I64
    mimic_src: I64
    mimic_mult: F64
    mimic_off: F64
    lower: F64
    upper: F64
    robot: Robot = field(repr=False)
    _link_idx: dict[str, int] = field(repr=False)
    _joint_idx: dict[str, int] = field(repr=False)
    _children: tuple[tuple[int, ...], ...] = field(repr=False)
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False)

    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]:
        # Arrays unpickle writeable, and the cache (FK plans) is derived: rebuild from the
        # fields, every array read-only again, with an empty cache.
        values = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "_cache"}
        return (_unpickle_tree, (values,))

    # -- construction ---------------------------------------------------------------
    @classmethod
    def from_robot(cls, robot: Robot, *, strict: bool = False) -> KinematicTree:
        """Compile ``robot`` into a kinematic tree.

        Args:
            robot: The document model.
            strict: Also raise on topology warnings (two parents, detached cycles,
                mimic of a missing joint, ...).

        Raises:
            URDFError: The links do not form a single tree (no or several roots, a
                joint naming an unknown link, a cycle), or a mimic joint cannot be
                represented; it carries located diagnostics naming links and joints.
        """
        diags = [d for d in validate_robot(robot) if d.code in _TREE_CODES]
        src = robot.source or "<robot>"
        for j in robot.joints:
            for role, target in (("parent", j.parent), ("child", j.child)):
                if not target:
                    code = MISSING_PARENT if role == "parent" else MISSING_CHILD
                    diags.append(Diagnostic(code, CODES[code].severity,
                                            f"joint {j.name!r} has no {role} link (expected "
                                            f"<{role} link=\"...\"/>)", src, j.line,
                                            f"/robot/joint[@name={j.name!r}]"))
        errors = [d for d in diags if d.severity is Severity.ERROR]
        if errors or (strict and diags):
            raise URDFError(diagnostics=tuple(errors if not strict else diags))
        return _compile(robot, diags)

    # -- names ----------------------------------------------------------------------
    @property
    def n_links(self) -> int:
        """Number of links."""
        return len(self.link_names)

    @property
    def n_joints(self) -> int:
        """Number of joints (all types, tree edges or not)."""
        return len(self.joint_names)

    def link_index(self, name: str) -> int:
        """Index of link ``name`` in [`link_names`][urdfkit.kinematics.tree.KinematicTree];
        raises UnknownNameError."""
        try:
            return self._link_idx[name]
        except KeyError:
            raise UnknownNameError("link", name, self.link_names) from None

    def joint_index(self, name: str) -> int:
        """Index of joint ``name`` in [`joint_names`][urdfkit.kinematics.tree.KinematicTree];
        raises UnknownNameError."""
        try:
            return self._joint_idx[name]
        except KeyError:
            raise UnknownNameError("joint", name, self.joint_names) from None

    def q_slice(self, joint: str) -> slice:
        """The slice of ``q`` that actuated joint ``joint`` occupies.

        Raises:
            BadArgumentError: The joint is fixed or a mimic joint (it takes no value).
        """
        j = self.joint_index(joint)
        start = int(self.q_index[j])
        if start < 0:
            if joint_spec(self.joint_types[j]).kind is JointKind.FIXED:
                why = "is fixed and takes no value"
            else:
                src = int(self.mimic_src[j])
                follows = self.joint_names[src] if src >= 0 else "a fixed joint"
                why = (f"is a mimic joint (it follows {follows!r}); give the value of the "
                       "joint it follows instead")
            raise BadArgumentError(f"joint {joint!r} {why}; q holds: "
                                   f"{', '.join(self.joint_order)}", code=CONFIG_JOINT)
        return slice(start, start + self.joint_types[j].nq)

    # -- topology -------------------------------------------------------------------
    def parent_joint(self, link: str) -> str | None:
        """Name of the joint whose child ``link`` is (None for the root)."""
        j = int(self.parent_joint_index[self.link_index(link)])
        return None if j < 0 else self.joint_names[j]

    def parent_link(self, link: str) -> str | None:
        """Name of the parent link of ``link`` (None for the root)."""
        p = int(self.parent[self.link_index(link)])
        return None if p < 0 else self.link_names[p]

    def child_joints(self, link: str) -> tuple[str, ...]:
        """Names of the tree joints whose parent is ``link``, in document order."""
        return tuple(self.joint_names[j] for j in self._children[self.link_index(link)])

    def child_links(self, link: str) -> tuple[str, ...]:
        """Names of the child links of ``link``, in document order of their joints."""
        return tuple(self.link_names[self.joint_child[j]]
                     for j in self._children[self.link_index(link)])

    @property
    def topological_order(self) -> tuple[str, ...]:
        """Link names with every parent before its children (depth-first)."""
        return tuple(self.link_names[i] for i in self.topo_order)

    @property
    def leaves(self) -> tuple[str, ...]:
        """Links without child joints, in document order."""
        return tuple(n for i, n in enumerate(self.link_names) if not self._children[i])

    def ancestors(self, link: str) -> tuple[str, ...]:
        """Links from the root down to ``link``'s parent."""
        out: list[str] = []
        p = int(self.parent[self.link_index(link)])
        while p >= 0:
            out.append(self.link_names[p])
            p = int(self.parent[p])
        return tuple(reversed(out))

    def chain(self, base: str, tip: str) -> tuple[str, ...]:
        """Names of the joints from ``base`` down to ``tip``, in that order.

        Raises:
            BadArgumentError: ``tip`` is not ``base`` or a descendant of it.
        """
        b = self.link_index(base)
        t = self.link_index(tip)
        out: list[int] = []
        cur = t
        while cur != b:
            j = int(self.parent_joint_index[cur])
            if j < 0:
                raise BadArgumentError(f"link {tip!r} is not a descendant of link {base!r} "
                                       f"(the path from the root {self.root!r} to {tip!r} "
                                       f"is {' -> '.join(self.ancestors(tip) + (tip,))})",
                                       code=NOT_DESCENDANT)
            out.append(j)
            cur = int(self.parent[cur])
        return tuple(self.joint_names[j] for j in reversed(out))

    def subtree(self, link: str) -> tuple[str, ...]:
        """``link`` and all its descendants, parents before children (depth-first)."""
        return tuple(self.link_names[i] for i in self._subtree(self.link_index(link)))

    def _subtree(self, start: int) -> Iterator[int]:
        stack = [start]
        while stack:
            i = stack.pop()
            yield i
            stack.extend(int(self.joint_child[j]) for j in reversed(self._children[i]))

    def joint_path(self, link: int) -> list[int]:
        """Joint indices from the root down to link index ``link`` (internal use)."""
        out: list[int] = []
        cur = link
        while True:
            j = int(self.parent_joint_index[cur])
            if j < 0:
                break
            out.append(j)
            cur = int(self.parent[cur])
        out.reverse()
        return out

    def __repr__(self) -> str:
        return (f"KinematicTree({self.name!r}, links={self.n_links}, joints={self.n_joints}, "
                f"dof={self.dof}, root={self.root!r})")


def _compile(robot: Robot, diags: list[Diagnostic]) -> KinematicTree:
    links = robot.links
    joints = robot.joints
    link_idx = {lk.name: i for i, lk in enumerate(links)}
    joint_idx = {j.name: i for i, j in enumerate(joints)}
    nl, nj = len(links), len(joints)
    for kind, table, n in (("link", link_idx, nl), ("joint", joint_idx, nj)):
        if len(table) != n:
            names = [x.name for x in (links if kind == "link" else joints)]
            dup = next(x for i, x in enumerate(names) if x in names[:i])
            raise URDFError(f"{robot.source or '<robot>'}: error: two {kind}s are named "
                            f"{dup!r} (expected unique {kind} names)",
                            code=DUPLICATE_LINK if kind == "link" else DUPLICATE_JOINT)

    # Tree edges: per child link, the last joint by name (urdfdom's choice).
    edge_of: dict[int, int] = {}
    for i, j in enumerate(joints):
        if j.parent == j.child:
            continue
        c = link_idx[j.child]
        prev = edge_of.get(c)
        if prev is None or joints[prev].name < j.name:
            edge_of[c] = i
    parent = np.full(nl, -1, dtype=np.int64)
    parent_joint = np.full(nl, -1, dtype=np.int64)
    in_tree = np.zeros(nj, dtype=bool)
    children: list[list[int]] = [[] for _ in range(nl)]
    for c, i in edge_of.items():
        parent[c] = link_idx[joints[i].parent]
        parent_joint[c] = i
        in_tree[i] = True
    for i in range(nj):
        if in_tree[i]:
            children[parent[link_idx[joints[i].child]]].append(i)
    root = next(i for i in range(nl) if parent[i] < 0)
    jparent = np.array([link_idx[j.parent] for j in joints], dtype=np.int64)
    jchild = np.array([link_idx[j.child] for j in joints], dtype=np.int64)

    # Depth-first order from the root, without recursion.
    topo: list[int] = []
    stack = [root]
    while stack:
        i = stack.pop()
        topo.append(i)
        stack.extend(int(jchild[j]) for j in reversed(children[i]))
    if len(topo) != nl:  # links not reachable from the root: a detached cycle
        lost = [links[i].name for i in range(nl) if i not in set(topo)]
        cyc = [d for d in diags if d.code == "cycle"]
        raise URDFError(
            f"{robot.source or '<robot>'}: error: links {', '.join(map(repr, lost))} are "
            f"not connected to the root link {links[root].name!r} (expected a single tree)",
            tuple(cyc), code=CYCLE)

    # Per-joint constants.
    X_PJ = np.empty((nj, 4, 4))
    axis = np.zeros((nj, 3))
    jtype = np.empty(nj, dtype=np.int8)
    for i, j in enumerate(joints):
        o = j.origin
        X_PJ[i] = origin_matrix(o.xyz, o.rpy, o.quat_xyzw)
        spec = joint_spec(j.type)
        jtype[i] = spec.code
        if spec.has_axis:
            x, y, z = (float(v) for v in j.axis_or_default)
            n2 = x * x + y * y + z * z  # Python floats: an overflow is inf, not a warning
            if not 1e-300 < n2 < 1e300 and (x or y or z):
                # |a|^2 overflows (a component of 1e155 or more) or underflows: scale by
                # the largest |component| first, so that (1e200, 0, 0) is (1, 0, 0).
                big = max(abs(x), abs(y), abs(z))
                x, y, z = x / big, y / big, z / big
                n2 = x * x + y * y + z * z
            if n2 > 0.0 or n2 != n2:  # a NaN axis stays NaN (it was warned about)
                axis[i] = np.array((x, y, z)) / math.sqrt(n2)

    # Configuration layout (the robot's joint_order) and limits.
    own = independent_joints(joints)
    q_index = np.full(nj, -1, dtype=np.int64)
    v_index = np.full(nj, -1, dtype=np.int64)
    lower: list[float] = []
    upper: list[float] = []
    order: list[str] = []
    nq = nv = 0
    for i, j in enumerate(joints):
        if j.name not in own or joint_spec(j.type).kind is JointKind.FIXED:
            continue
        order.append(j.name)
        q_index[i] = nq
        v_index[i] = nv
        nq += j.type.nq
        nv += j.type.nv
        lo, hi = _limits(j)
        lower.extend(lo)
        upper.extend(hi)

    # Mimic joints: fold chains onto the independent joint at their end.
    mimic_src = np.full(nj, -1, dtype=np.int64)
    mimic_mult = np.ones(nj)
    mimic_off = np.zeros(nj)
    for i, j in enumerate(joints):
        if joint_spec(j.type).kind is JointKind.FIXED or j.name in own:
            continue
        mult, off = 1.0, 0.0
        cur: Joint = j
        src = -1
        for _ in range(nj + 1):
            m = cur.mimic
            assert m is not None  # dependent joints mimic an existing joint
            off += mult * m.shift
            mult *= m.factor
            nxt = joint_idx[m.joint]
            cur = joints[nxt]
            if joint_spec(cur.type).kind is JointKind.FIXED:
                break
            if cur.name in own:
                src = nxt
                break
        for who in (j, cur):
            if joint_spec(who.type).kind is JointKind.COMPOUND:
                raise URDFError(
                    f"{robot.source or '<robot>'}:{j.line or '?'}: error: mimic joint "
                    f"{j.name!r} follows {cur.name!r}, but {who.name!r} is a {who.type} joint "
                    f"(expected revolute, continuous or prismatic joints on both sides)",
                    code=MIMIC_TYPE)
        mimic_src[i] = src
        mimic_mult[i] = mult
        mimic_off[i] = off

    return KinematicTree(
        name=robot.name,
        link_names=tuple(lk.name for lk in links),
        joint_names=tuple(j.name for j in joints),
        joint_types=tuple(j.type for j in joints),
        joint_order=tuple(order),
        dof=nq,
        nv=nv,
        root=links[root].name,
        parent=_frozen(parent, np.int64),
        parent_joint_index=_frozen(parent_joint, np.int64),
        joint_parent=_frozen(jparent, np.int64),
        joint_child=_frozen(jchild, np.int64),
        in_tree=_frozen(in_tree, bool),
        topo_order=_frozen(topo, np.int64),
        X_PJ=_frozen(X_PJ),
        axis=_frozen(axis),
        jtype=_frozen(jtype, np.int8),
        q_index=_frozen(q_index, np.int64),
        v_index=_frozen(v_index, np.int64),
        mimic_src=_frozen(mimic_src, np.int64),
        mimic_mult=_frozen(mimic_mult),
        mimic_off=_frozen(mimic_off),
        lower=_frozen(lower),
        upper=_frozen(upper),
        robot=robot,
        _link_idx=link_idx,
        _joint_idx=joint_idx,
        _children=tuple(tuple(c) for c in children),
    )


def _limits(j: Joint) -> tuple[list[float], list[float]]:
    """Position limits of an actuated joint's coordinates (spec defaults applied)."""
    inf = math.inf
    spec = joint_spec(j.type)
    lim = j.limit
    if spec.limited and lim is not None:
        # urdfdom: lower and upper default to 0 when <limit> omits them.
        lo = 0.0 if lim.lower is None else lim.lower
        hi = 0.0 if lim.upper is None else lim.upper
        return [lo], [hi]
    # Unlimited: by type (continuous, planar, floating), or a limited type without
    # <limit>, which urdfdom rejects and the lenient reading takes as unlimited.
    return [-inf] * spec.nq, [inf] * spec.nq


# The Robot method of the same name calls this (urdfkit.model._services).
provide("tree", KinematicTree.from_robot)
