"""Joints: the six types, limits, dynamics, calibration, mimic and safety controllers."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from ._common import _LAYOUT, _LINE, Attrib, Vec3, nan_equal
from .joint_types import JointKind, JointSpec, joint_spec
from .origin import Origin
from .raw import RawElement

__all__ = ["Calibration", "Dynamics", "Joint", "JointType", "Limit", "Mimic", "SafetyController",
           "independent_joints"]


class JointType(str, Enum):
    """The six URDF joint types."""

    REVOLUTE = "revolute"
    CONTINUOUS = "continuous"
    PRISMATIC = "prismatic"
    FIXED = "fixed"
    FLOATING = "floating"
    PLANAR = "planar"

    @property
    def nq(self) -> int:
        """Number of configuration values: 1, 0, 3 (planar x, y, angle) or 7 (floating)."""
        return joint_spec(self).nq

    @property
    def nv(self) -> int:
        """Number of velocity values (degrees of freedom): 1, 0, 3 or 6."""
        return joint_spec(self).nv

    def __str__(self) -> str:
        return self.value


def _fixed(t: JointType) -> bool:
    spec: JointSpec = joint_spec(t)
    return spec.kind is JointKind.FIXED


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Limit:
    """Joint limits: position (rad or m), effort (N·m or N), velocity, and URDF 1.2's
    acceleration, deceleration and jerk.  None means the file does not say."""

    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    velocity: float | None = None
    acceleration: float | None = None
    deceleration: float | None = None
    jerk: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Dynamics:
    """Joint damping (N·s/m or N·m·s/rad) and static friction (N or N·m)."""

    damping: float | None = None
    friction: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Calibration:
    """Joint positions of the calibration edges (rad or m)."""

    rising: float | None = None
    falling: float | None = None
    reference_position: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Mimic:
    """This joint's value is ``multiplier * value(joint) + offset``.

    ``multiplier`` and ``offset`` are None when absent (defaults 1 and 0); use
    [`factor`][urdfkit.model.Mimic.factor] and [`shift`][urdfkit.model.Mimic.shift] for the effective values.
    """

    joint: str
    multiplier: float | None = None
    offset: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE

    @property
    def factor(self) -> float:
        """The effective multiplier (1 when absent)."""
        return 1.0 if self.multiplier is None else self.multiplier

    @property
    def shift(self) -> float:
        """The effective offset (0 when absent), in rad or m."""
        return 0.0 if self.offset is None else self.offset


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class SafetyController:
    """Soft limits (rad or m) and the gains of the PR2-style safety controller."""

    soft_lower_limit: float | None = None
    soft_upper_limit: float | None = None
    k_position: float | None = None
    k_velocity: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Joint:
    """A joint from ``parent`` to ``child``; its frame is ``origin`` in the parent frame.

    ``axis`` is None when the file has no ``<axis>`` (the spec default is (1, 0, 0));
    it is expressed in the joint frame and, for planar joints, is the plane normal.
    ``axis_*``, ``parent_*`` and ``child_*`` keep what ``<axis>``, ``<parent>`` and
    ``<child>`` hold besides the xyz or link name (vendor attributes, comments, tags).
    """

    name: str
    type: JointType
    parent: str = ""
    child: str = ""
    origin: Origin = field(default_factory=Origin)
    axis: Vec3 | None = None
    limit: Limit | None = None
    dynamics: Dynamics | None = None
    calibration: Calibration | None = None
    mimic: Mimic | None = None
    safety_controller: SafetyController | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    axis_extras: tuple[RawElement, ...] = ()
    axis_extra_attrib: Attrib = ()
    parent_extras: tuple[RawElement, ...] = ()
    parent_extra_attrib: Attrib = ()
    child_extras: tuple[RawElement, ...] = ()
    child_extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT

    @property
    def axis_or_default(self) -> Vec3:
        """The axis as written, or the spec default (1, 0, 0) when absent."""
        return (1.0, 0.0, 0.0) if self.axis is None else self.axis

    @property
    def is_actuated(self) -> bool:
        """True when the joint moves and does not mimic another joint."""
        return not _fixed(self.type) and self.mimic is None


def independent_joints(joints: tuple[Joint, ...]) -> frozenset[str]:
    """Names of the joints that move on their own (the actuated joints).

    A joint is dependent when it is fixed, or mimics a joint that exists and is not
    itself.  Mimic cycles are broken at the first joint of the cycle in document
    order, which then moves on its own.
    """
    by_name: dict[str, Joint] = {}
    for j in joints:
        by_name.setdefault(j.name, j)
    own: set[str] = set()
    for j in joints:
        if _fixed(j.type):
            continue
        m = j.mimic
        if m is None or m.joint not in by_name or m.joint == j.name:
            own.add(j.name)
    # Mimic cycles: follow each chain; a chain that comes back breaks at its first
    # member in document order.
    order = {j.name: i for i, j in reversed(list(enumerate(joints)))}
    for j in joints:
        if j.name in own or _fixed(j.type):
            continue
        seen: list[str] = []
        cur: Joint | None = j
        while cur is not None and cur.name not in own and cur.mimic is not None:
            if cur.name in seen:
                cycle = seen[seen.index(cur.name):]
                own.add(min(cycle, key=order.__getitem__))
                break
            seen.append(cur.name)
            cur = by_name.get(cur.mimic.joint)
            if cur is not None and _fixed(cur.type):
                break
    return frozenset(own)
