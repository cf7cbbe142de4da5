"""The machinery behind [`urdfkit.dh`][urdfkit.dh]: the serial chain, its axis lines, the
common-normal construction of the DH frames (both conventions) and the FK used to
prove a table.

Everything here works on the document model directly and on plain numpy arrays;
[`urdfkit.dh`][urdfkit.dh] wraps the results in its public types.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .._so3 import axis_angle_matrix, inverse_transform, origin_matrix
from ..errors import NotDHExpressible
from ..model import Joint, Origin, Robot
from ..model.joint_types import JointKind, joint_spec

F64 = NDArray[np.float64]
Kind = Literal["R", "P"]
Convention = Literal["standard", "modified"]
MimicMode = Literal["refuse", "independent", "coupled"]

_HALF_PI = math.pi / 2
#: |x . u| below this counts as "x has no useful component off u" (cosmetic choices only).
_DEGENERATE = 1e-3
#: A reference direction within this of a candidate counts as "the URDF already chose it".
_ALIGNED = 1.0 - 1e-6
#: Axis pairs closer than this to parallel (but not parallel) get a warning note.
_NEAR_PARALLEL = 1e-4


# -- the chain -------------------------------------------------------------------------

@dataclass(slots=True)
class Step:
    """One movable joint of the chain, with the constant transform before it.

    ``pre`` is the pose of the joint frame in the frame of the previous movable joint
    (or of the base link) at q = 0: fixed joints in between are folded into it.
    """

    name: str
    kind: Kind
    pre: F64
    axis: F64
    qlim: tuple[float, float] | None
    #: With mimic="coupled": (leader, multiplier, offset), the value being
    #: ``multiplier * leader + offset`` (mimics of mimics resolved to the first leader
    #: that moves on its own).
    follows: tuple[str, float, float] | None = None


@dataclass(frozen=True, slots=True)
class Variable:
    """One independent variable of a chain: a joint of the chain or, with
    mimic="coupled", a leader outside it that some joint of the chain follows."""

    name: str
    kind: Kind
    qlim: tuple[float, float] | None
    in_chain: bool = True


@dataclass(slots=True)
class Chain:
    """A serial chain of 1-DoF joints from ``base`` to ``tip``.

    ``post`` is the pose of the tip link in the frame of the last movable joint.
    ``scale`` (m, >= 1) is the length scale for relative distance tests.
    """

    base: str
    tip: str
    steps: tuple[Step, ...]
    post: F64
    snapped: tuple[str, ...] = ()
    scale: float = field(default=1.0)
    path: tuple[str, ...] = ()  # every joint from base to tip, fixed ones too
    variables: tuple[Variable, ...] = ()  # q's entries: the steps without ``follows``, then leaders
    notes: tuple[str, ...] = ()  # on mimic joints

    def coupling(self) -> tuple[F64, F64]:
        """(M, c) with step values = q_vars @ M.T + c: M (n, n_vars), c (n,)."""
        index = {v.name: k for k, v in enumerate(self.variables)}
        M = np.zeros((self.n, len(self.variables)))
        c = np.zeros(self.n)
        for i, s in enumerate(self.steps):
            if s.follows is None:
                M[i, index[s.name]] = 1.0
            else:
                M[i, index[s.follows[0]]] = s.follows[1]
                c[i] = s.follows[2]
        return M, c

    @property
    def n(self) -> int:
        """Number of movable joints."""
        return len(self.steps)

    def frames(self) -> tuple[list[F64], F64]:
        """Joint frames (child frames at q = 0) in the base frame, and the tip pose."""
        out: list[F64] = []
        T = np.eye(4)
        for s in self.steps:
            T = T @ s.pre
            out.append(T)
        return out, T @ self.post

    def fk(self, q: F64) -> F64:
        """Pose (N, 4, 4) of the tip in the base frame for configurations ``q`` (N, n)."""
        N = q.shape[0]
        T = np.broadcast_to(np.eye(4), (N, 4, 4)).copy()
        for i, s in enumerate(self.steps):
            M = np.broadcast_to(np.eye(4), (N, 4, 4)).copy()
            if s.kind == "R":
                M[:, :3, :3] = axis_angle_matrix(s.axis, q[:, i])
            else:
                M[:, :3, 3] = q[:, i, None] * s.axis
            T = T @ s.pre @ M
        out: F64 = T @ self.post
        return out


def _parent_joints(robot: Robot) -> dict[str, Joint]:
    """Child link -> parent joint; with several parents the last by name wins (urdfdom)."""
    out: dict[str, Joint] = {}
    for j in sorted(robot.joints, key=lambda j: j.name):
        out[j.child] = j
    return out


def _descendant_leaves(robot: Robot, base: str) -> list[str]:
    kids: dict[str, list[str]] = {}
    parent = _parent_joints(robot)
    for child, j in parent.items():
        kids.setdefault(j.parent, []).append(child)
    out: list[str] = []
    stack, seen = [base], set()
    while stack:
        cur = stack.pop()
        if cur in seen:
            continue
        seen.add(cur)
        if cur not in kids:
            out.append(cur)
        stack.extend(kids.get(cur, ()))
    order = {name: i for i, name in enumerate(robot.link_names)}
    return sorted(out, key=lambda n: order.get(n, 0))


def _snap_value(v: float, eps: float, unit: float) -> float:
    k = round(v / unit)
    return k * unit if abs(v - k * unit) <= eps else v


def _snap_origin(o: Origin, eps: float) -> tuple[Origin, bool]:
    xyz = tuple(0.0 if abs(v) <= eps else v for v in o.xyz)
    rpy = tuple(_snap_value(v, eps, _HALF_PI) for v in o.rpy)
    changed = xyz != o.xyz or rpy != o.rpy
    return Origin(xyz=(xyz[0], xyz[1], xyz[2]), rpy=(rpy[0], rpy[1], rpy[2]),
                  quat_xyzw=o.quat_xyzw), changed


def _snap_axis(axis: tuple[float, float, float], eps: float) -> tuple[float, ...]:
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    return tuple(0.0 if abs(v) <= eps else float(v) for v in a)


def _dh_kind(kind: JointKind) -> Kind:
    """The DH row type of a joint kind that DH expresses: R (rotation), P (translation)."""
    return "P" if kind is JointKind.TRANSLATION else "R"


def _leader(robot: Robot, j: Joint, own: set[str]) -> tuple[Joint, float, float]:
    """The joint that ``j`` (a mimic) finally follows, with the composed multiplier and
    offset: value(j) = m * value(leader) + o."""
    m, o = 1.0, 0.0
    cur, seen = j, {j.name}
    while cur.name not in own and cur.mimic is not None:
        f, sh = cur.mimic.factor, cur.mimic.shift
        o += m * sh
        m *= f
        cur = robot.joint(cur.mimic.joint)
        if cur.name in seen:  # pragma: no cover - independent_joints breaks cycles
            break
        seen.add(cur.name)
    if joint_spec(cur.type).kind is JointKind.FIXED or cur.name not in own:
        raise NotDHExpressible(f"a mimic joint that follows {cur.name!r}, which does not "
                               "move on its own", j.name)
    return cur, m, o


def _mimic_note(name: str, leader: str, m: float, o: float, mode: str) -> str:
    rel = f"{leader} * {m:.12g}" + (f" + {o:.12g}" if o > 0 else f" - {-o:.12g}" if o else "")
    if mode == "coupled":
        return f"mimic {name!r} = {rel}: its row is driven by the variable of {leader!r}"
    return (f"mimic {name!r} follows {rel} in the URDF; here it is an independent "
            "variable (mimic='independent')")


def build_chain(robot: Robot, base: str | None, tip: str | None,
                snap: float | None = None, mimic: MimicMode = "refuse") -> Chain:
    """Walk the model from ``tip`` up to ``base`` and fold it into `Chain` steps.

    ``mimic`` says what a mimic joint in the chain becomes: an error (``"refuse"``),
    a variable of its own (``"independent"``), or a row driven by its leader's
    variable (``"coupled"``).

    Raises:
        NotDHExpressible: the chain cannot be a DH table (see [`urdfkit.dh`][urdfkit.dh]).
        UnknownNameError: ``base`` or ``tip`` is not a link of the robot.
    """
    if base is None:
        roots = robot.roots
        if not robot.links:
            raise NotDHExpressible("the robot has no links (expected at least a base link "
                                   "and a chain of joints below it)")
        if not roots:
            raise NotDHExpressible("the robot has no root link (its links form a cycle)")
        base = roots[0]
    else:
        robot.link(base)
    if tip is None:
        leaves = _descendant_leaves(robot, base)
        if len(leaves) != 1:
            raise NotDHExpressible(
                f"the robot branches below {base!r}; choose a tip among: "
                + ", ".join(leaves))
        tip = leaves[0]
    else:
        robot.link(tip)
    parent = _parent_joints(robot)
    path: list[Joint] = []
    cur, seen = tip, {tip}
    while cur != base:
        j = parent.get(cur)
        if j is None:
            raise NotDHExpressible(f"link {tip!r} is not a descendant of link {base!r}")
        path.append(j)
        cur = j.parent
        if cur in seen:
            raise NotDHExpressible(f"the joints above link {tip!r} form a cycle", j.name)
        seen.add(cur)
    path.reverse()
    own = set(robot.joint_order)
    steps: list[Step] = []
    T = np.eye(4)
    snapped: list[str] = []
    reach = 0.0
    notes: list[str] = []
    for j in path:
        origin = j.origin
        if snap is not None:
            origin, changed = _snap_origin(origin, snap)
            if changed:
                snapped.append(j.name)
        X = origin_matrix(origin.xyz, origin.rpy, origin.quat_xyzw)
        reach += float(np.linalg.norm(X[:3, 3]))
        T = T @ X
        spec = joint_spec(j.type)
        if spec.kind is JointKind.FIXED:
            continue
        if not spec.dh:
            raise NotDHExpressible(f"a {j.type.value} joint has more than one degree of "
                                   "freedom", j.name)
        follows: tuple[str, float, float] | None = None
        if j.mimic is not None and j.name not in own:
            if mimic == "refuse":
                raise NotDHExpressible(
                    f"a mimic joint (it follows {j.mimic.joint!r}) is not an independent "
                    "variable; pass mimic='independent' to give it a variable of its own "
                    "or mimic='coupled' to drive it from its leader", j.name)
            lead, m, o = _leader(robot, j, own)
            notes.append(_mimic_note(j.name, lead.name, m, o, mimic))
            if mimic == "coupled":
                follows = (lead.name, m, o)
        raw = j.axis_or_default
        norm = math.hypot(*raw)  # no overflow for huge components
        if not norm > 0.0 or not math.isfinite(norm):
            raise NotDHExpressible("the joint axis is the zero vector", j.name)
        axis_t = _snap_axis(raw, snap) if snap is not None else tuple(v / norm for v in raw)
        if snap is not None and axis_t != tuple(v / norm for v in raw):
            snapped.append(j.name)
        axis = np.asarray(axis_t, dtype=np.float64)
        axis = axis / np.linalg.norm(axis)
        kind = _dh_kind(spec.kind)
        qlim: tuple[float, float] | None = None
        lim = j.limit
        if spec.limited and lim is not None \
                and lim.lower is not None and lim.upper is not None:
            qlim = (float(lim.lower), float(lim.upper))
        steps.append(Step(j.name, kind, T, axis, qlim, follows))
        T = np.eye(4)
    if not steps:
        raise NotDHExpressible(f"no movable joint between {base!r} and {tip!r}")
    variables = [Variable(s.name, s.kind, s.qlim) for s in steps if s.follows is None]
    names = {v.name for v in variables}
    for s in steps:
        if s.follows is not None and s.follows[0] not in names:
            lead = robot.joint(s.follows[0])
            names.add(lead.name)
            lim = lead.limit
            lspec = joint_spec(lead.type)
            qlim = None if not lspec.limited or lim is None \
                or lim.lower is None or lim.upper is None \
                else (float(lim.lower), float(lim.upper))
            variables.append(Variable(lead.name, _dh_kind(lspec.kind), qlim, in_chain=False))
    return Chain(base, tip, tuple(steps), T, tuple(dict.fromkeys(snapped)),
                 scale=max(1.0, reach), path=tuple(j.name for j in path),
                 variables=tuple(variables), notes=tuple(notes))


# -- DH forward kinematics ---------------------------------------------------------------

def dh_matrices(params: F64, kinds: tuple[Kind, ...], convention: Convention,
                q: F64) -> F64:
    """Link transforms (N, n, 4, 4) for DH ``params`` (n, 4) = [theta d a alpha]."""
    N, n = q.shape
    theta = np.broadcast_to(params[:, 0], (N, n)).copy()
    d = np.broadcast_to(params[:, 1], (N, n)).copy()
    for i, k in enumerate(kinds):
        if k == "R":
            theta[:, i] += q[:, i]
        else:
            d[:, i] += q[:, i]
    a = np.broadcast_to(params[:, 2], (N, n))
    alpha = params[:, 3]
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.broadcast_to(np.cos(alpha), (N, n)), np.broadcast_to(np.sin(alpha), (N, n))
    A = np.zeros((N, n, 4, 4))
    A[..., 3, 3] = 1.0
    if convention == "standard":  # Rz(theta) Tz(d) Tx(a) Rx(alpha)
        A[..., 0, 0], A[..., 0, 1], A[..., 0, 2], A[..., 0, 3] = ct, -st * ca, st * sa, a * ct
        A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = st, ct * ca, -ct * sa, a * st
        A[..., 2, 1], A[..., 2, 2], A[..., 2, 3] = sa, ca, d
    else:  # Rx(alpha) Tx(a) Rz(theta) Tz(d)
        A[..., 0, 0], A[..., 0, 1], A[..., 0, 3] = ct, -st, a
        A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = st * ca, ct * ca, -sa, -sa * d
        A[..., 2, 0], A[..., 2, 1], A[..., 2, 2], A[..., 2, 3] = st * sa, ct * sa, ca, ca * d
    return A


def dh_fk(params: F64, kinds: tuple[Kind, ...], convention: Convention, base: F64,
          tool: F64, q: F64) -> F64:
    """base · A_1(q_1) ... A_n(q_n) · tool, batched: ``q`` (N, n) -> (N, 4, 4)."""
    A = dh_matrices(params, kinds, convention, q)
    T = np.broadcast_to(base, (q.shape[0], 4, 4)).copy()
    for i in range(len(kinds)):
        T = T @ A[:, i]
    out: F64 = T @ tool
    return out


#: Prismatic joints are verified within their limits clipped to +-this times the
#: chain's length scale (m): limits like +-999999 mark "unbounded", and float64 FK at
#: 1e6 m resolves only about 1e-10 m, which is the arithmetic, not the table.
PRISMATIC_RANGE = 10.0


def _range(lim: tuple[float, float] | None, kind: Kind, scale: float,
           full: bool) -> tuple[float, float]:
    """The interval a joint is verified over.

    A DH table and the URDF are both periodic (2 pi) in a revolute joint's value, so a
    revolute joint is checked over one turn: its limits when they span less (shifted
    by whole turns to start within (-pi, pi]), else, or with ``full``, [-pi, pi].
    A prismatic joint is checked within its limits clipped to +-PRISMATIC_RANGE times
    ``scale``, +-``scale`` without limits.
    """
    ok = lim is not None and math.isfinite(lim[0]) and math.isfinite(lim[1]) \
        and lim[0] < lim[1]
    if kind == "R":
        if full or not ok or lim is None or lim[1] - lim[0] >= 2 * math.pi:
            return -math.pi, math.pi
        lo = math.remainder(lim[0], 2 * math.pi)
        return lo, lo + (lim[1] - lim[0])
    if not ok or lim is None:
        return -scale, scale
    cap = PRISMATIC_RANGE * scale
    lo, hi = max(lim[0], -cap), min(lim[1], cap)
    return (lo, hi) if lo < hi else lim


def check_configurations(qlims: list[tuple[float, float] | None], kinds: tuple[Kind, ...],
                        scale: float, n_random: int = 200, seed: int = 0,
                        full: bool = False) -> F64:
    """q = 0, the lower and upper ends of each joint's range (see `_range`; with
    ``full``, revolute joints over a whole turn), both alternations, and ``n_random``
    draws."""
    n = len(kinds)
    lo = np.empty(n)
    hi = np.empty(n)
    for i, (lim, k) in enumerate(zip(qlims, kinds, strict=True)):
        lo[i], hi[i] = _range(lim, k, scale, full)
    rng = np.random.default_rng(seed)
    alt = np.arange(n) % 2 == 0
    fixed = np.stack([np.zeros(n), lo, hi, np.where(alt, lo, hi), np.where(alt, hi, lo)])
    rand = lo + (hi - lo) * rng.random((n_random, n))
    out: F64 = np.concatenate([fixed, rand])
    return out


def limited_turn(qlims: list[tuple[float, float] | None], kinds: tuple[Kind, ...]) -> bool:
    """True when some revolute joint's limits span less than a full turn (so checking
    within the limits and over full turns differ)."""
    return any(k == "R" and lim is not None and math.isfinite(lim[0])
               and math.isfinite(lim[1]) and lim[1] - lim[0] < 2 * math.pi
               for lim, k in zip(qlims, kinds, strict=True))


# -- geometry ----------------------------------------------------------------------------

def _unit(v: F64) -> F64:
    out: F64 = v / np.linalg.norm(v)
    return out


def _foot(p: F64, point: F64, u: F64) -> F64:
    """The foot of ``p`` on the line through ``point`` along unit ``u``."""
    out: F64 = point + float((p - point) @ u) * u
    return out


def _perp(v: F64, u: F64) -> F64 | None:
    """The unit component of ``v`` orthogonal to unit ``u``, or None if negligible."""
    w = v - float(v @ u) * u
    nw = float(np.linalg.norm(w))
    return w / nw if nw > _DEGENERATE * max(1.0, float(np.linalg.norm(v))) else None


def _first_perp(u: F64, *candidates: F64) -> F64:
    for c in candidates:
        w = _perp(c, u)
        if w is not None:
            return w
    # Any unit vector orthogonal to u (u cannot be parallel to both x and y).
    w = _perp(np.array([1.0, 0.0, 0.0]), u)
    return w if w is not None else _unit(np.cross(u, np.array([0.0, 1.0, 0.0])))


def _frame(o: F64, x: F64, z: F64, keep: Literal["x", "z"] = "z") -> F64:
    """The pose with origin ``o`` and axes ``x``, ``z``; the one not kept is made
    orthogonal to the kept one."""
    if keep == "z":
        z = _unit(z)
        x = _unit(x - float(x @ z) * z)
    else:
        x = _unit(x)
        z = _unit(z - float(z @ x) * x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, o
    return T


@dataclass(slots=True)
class _Pair:
    kind: Literal["skew", "intersect", "parallel", "coincident"]
    f1: F64  # foot of the common normal on the first line (skew / intersect)
    f2: F64  # ... on the second line
    n: F64  # unit u1 x u2 (skew / intersect)
    angle: float
    #: True when the axes are not parallel but their common normal lies so far away
    #: that treating them as parallel is predicted to be more accurate (see
    #: `_pair`); the FK check then decides.
    far: bool = False
    foot: float = 0.0  # distance of the common normal's feet from the joint origins (m)

    @property
    def off(self) -> float:
        """How far the axes are from parallel or anti-parallel (rad)."""
        return min(self.angle, math.pi - self.angle)

    def predicted(self, scale: float) -> float:
        """The FK error this pair is predicted to cause (m): ``off * scale`` when
        treated as parallel, ``_EPS * foot`` when placed on its common normal."""
        if self.kind in ("parallel", "coincident"):
            return self.off * scale
        return _EPS * self.foot


#: float64 machine epsilon (2.2e-16): a DH table whose lengths reach L (m) evaluates its
#: FK with errors of about this times L (the rounding of d_i and d_(i+1) = -d_i + ...,
#: which cancel; measured 0.2 to 0.7 times this in the standard convention on the
#: nearly parallel pairs of tests/test_dh_nearparallel.py, less in the modified one).
_EPS = 2.0 * 2.0 ** -53


def _exact_cross(u: F64, v: F64) -> tuple[F64, list[Fraction]]:
    """``u x v`` correctly rounded, and exactly (as fractions).

    The float cross product of nearly parallel unit vectors loses about
    log10(1/angle) digits to cancellation, which tilts the common normal off both
    axes by 1e-16/angle rad; the exact product keeps it orthogonal to both to 1e-16.
    """
    a = [Fraction(float(x)) for x in u]
    b = [Fraction(float(x)) for x in v]
    c = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    return np.array([float(x) for x in c]), c


def _parallel_pair(p1: F64, u1: F64, p2: F64, tol: float, scale: float, angle: float,
                   far: bool = False) -> _Pair:
    w = p2 - p1
    off = float(np.linalg.norm(w - float(w @ u1) * u1))
    kind: Literal["skew", "intersect", "parallel", "coincident"] = (
        "coincident" if off < tol * scale else "parallel")
    return _Pair(kind, p1, p2, np.zeros(3), angle, far)


def _pair(p1: F64, u1: F64, p2: F64, u2: F64, tol: float, scale: float,
          far: bool = True) -> _Pair:
    c, cx = _exact_cross(u1, u2)
    s = float(np.linalg.norm(c))
    angle = math.atan2(s, float(u1 @ u2))
    if s < tol:
        return _parallel_pair(p1, u1, p2, tol, scale, angle)
    n = c / s
    # Feet p1 + t1 u1 and p2 + t2 u2 with t1 = (w x u2).c / |c|^2, t2 = (w x u1).c / |c|^2
    # (w = p2 - p1), in exact arithmetic: no 1 - cos^2 cancellation.
    w = [Fraction(float(b)) - Fraction(float(a)) for a, b in zip(p1, p2, strict=True)]
    a1 = [Fraction(float(x)) for x in u1]
    a2 = [Fraction(float(x)) for x in u2]
    cc = cx[0] * cx[0] + cx[1] * cx[1] + cx[2] * cx[2]

    def _t(v: list[Fraction]) -> float:
        wx = [w[1] * v[2] - w[2] * v[1], w[2] * v[0] - w[0] * v[2], w[0] * v[1] - w[1] * v[0]]
        return float((wx[0] * cx[0] + wx[1] * cx[1] + wx[2] * cx[2]) / cc)

    t1, t2 = _t(a2), _t(a1)
    foot = max(abs(t1), abs(t2))
    # Nearly parallel lines tilted within the plane of their offset meet far away, at
    # foot ~ offset / angle.  Placed there, the table is accurate to ~ _EPS * foot;
    # treated as parallel, it is off by ~ angle * scale (the tilt times the lever).
    # Take the smaller; the FK check proves the result either way.
    # With ``far`` False the pair is always placed on its common normal (the retry).
    if far and _EPS * foot > min(angle, math.pi - angle) * scale:
        out = _parallel_pair(p1, u1, p2, tol, scale, angle, far=True)
        out.foot = foot
        return out
    f1, f2 = p1 + t1 * u1, p2 + t2 * u2
    dist = abs(float((f2 - f1) @ n))
    return _Pair("intersect" if dist < tol * scale else "skew", f1, f2, n, angle,
                 foot=foot)


def _normal_sign(pair: _Pair, ref_x: F64) -> tuple[F64, str]:
    """x along the common normal: the URDF frame's own x when it already lies on it,
    else pointing from the first axis to the second (a > 0) or along u1 x u2."""
    dot = float(pair.n @ ref_x)
    if abs(dot) >= _ALIGNED:
        return (pair.n if dot > 0 else -pair.n), "as in the URDF frame"
    if pair.kind == "skew":
        sign = 1.0 if float((pair.f2 - pair.f1) @ pair.n) >= 0 else -1.0
        return sign * pair.n, "from one axis to the next (a > 0)"
    return pair.n, "along z(i-1) x z(i)"


@dataclass(slots=True)
class Construction:
    """The DH frames of one chain and the notes on the choices made."""

    frames: list[F64]  # F_0 .. F_n in the base frame
    notes: list[str]
    #: Nearly parallel consecutive pairs, the suspects when the FK check fails.
    near: list[Suspect] = field(default_factory=list)
    far: bool = False  # some pair was treated as parallel for being far (see _pair)


@dataclass(frozen=True, slots=True)
class Suspect:
    """A nearly parallel pair of consecutive axes, as built."""

    joints: tuple[str, str]
    off: float  # angle from parallel or anti-parallel (rad)
    anti: bool  # nearly anti-parallel
    predicted: float  # predicted FK error of the choice made (m)
    foot: float  # distance of the common normal from the joints (m), 0 if not computed


def _suspect(out: list[Suspect], pair: _Pair, a: str, b: str, scale: float) -> None:
    if 0.0 < pair.off < _NEAR_PARALLEL:
        out.append(Suspect((a, b), pair.off, pair.angle > _HALF_PI, pair.predicted(scale),
                           pair.foot))


def _axis_lines(chain: Chain) -> tuple[list[F64], list[F64], list[F64], F64, list[str]]:
    """Joint axes as lines (points, unit directions) at q = 0, the joint frames, the tip
    frame, and the notes on choices made: a first prismatic axis is moved through the base
    origin, since only its direction matters."""
    frames, tip = chain.frames()
    points = [F[:3, 3].copy() for F in frames]
    dirs = [_unit(F[:3, :3] @ s.axis) for F, s in zip(frames, chain.steps, strict=True)]
    notes: list[str] = []
    if chain.steps[0].kind == "P":
        points[0] = np.zeros(3)
        notes.append(f"prismatic {chain.steps[0].name!r}: axis line placed through the base "
                     "origin (only its direction matters)")
    return points, dirs, frames, tip, notes


def _pair_note(pair: _Pair, a: str, b: str, what: str) -> str:
    if pair.kind in ("skew", "intersect") and pair.off < _NEAR_PARALLEL:
        anti = "anti-" if pair.angle > _HALF_PI else ""
        return (f"axes of {a!r} and {b!r} are nearly {anti}parallel ({pair.off:.2g} rad): "
                f"their common normal is {pair.foot:.2g} m away; {what}. If they are meant "
                "to be parallel, use snap to round the URDF angles")
    return what


def _within(pair: _Pair) -> str:
    """For axes parallel only to within tol: how far off (the table inherits it)."""
    off = pair.off
    if pair.far:
        return (f" to within {off:.2g} rad (their common normal lies {pair.foot:.2g} m "
                "away, beyond what float64 places accurately; snap rounds the file's "
                "angles)")
    return f" to within {off:.2g} rad (not exactly: snap rounds the file's angles)" \
        if off > 0 else ""


def construct(chain: Chain, convention: Convention, tol: float,
              far: bool = True) -> Construction:
    """DH frames by the common-normal construction, in the base frame at q = 0.

    ``far`` lets a nearly parallel pair whose common normal is far away be treated as
    parallel when that is predicted to be more accurate (see `_pair`).
    """
    if convention == "standard":
        return _construct_standard(chain, tol, far)
    return _construct_modified(chain, tol, far)


def _construct_standard(chain: Chain, tol: float, far: bool) -> Construction:
    p, u, C, tip, notes = _axis_lines(chain)
    near: list[Suspect] = []
    far_pairs: list[bool] = []
    names = [s.name for s in chain.steps]
    kinds = [s.kind for s in chain.steps]
    n, scale = chain.n, chain.scale
    ex, ey = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    o0 = _foot(np.zeros(3), p[0], u[0])
    F = [_frame(o0, _first_perp(u[0], ex, ey), u[0])]
    if float(np.linalg.norm(o0)) > tol * scale or float(u[0] @ np.array([0, 0, 1.0])) < 1 - tol:
        notes.append(f"frame 0: z on the axis of {names[0]!r}, origin at the foot of the "
                     "base origin, x from the base x axis (the base transform holds the rest)")
    for i in range(1, n):  # frame i: z along joint i+1 (index i), x on the normal from L_i
        o_prev, x_prev = F[i - 1][:3, 3], F[i - 1][:3, 0]
        if kinds[i] == "P":
            p[i] = o_prev.copy()
            notes.append(f"prismatic {names[i]!r}: axis line placed through the origin of "
                         f"frame {i - 1}")
        pair = _pair(p[i - 1], u[i - 1], p[i], u[i], tol, scale, far)
        a, b = names[i - 1], names[i]
        _suspect(near, pair, a, b, scale)
        far_pairs.append(pair.far)
        if pair.kind in ("skew", "intersect"):
            x, why = _normal_sign(pair, C[i - 1][:3, 0])
            o = pair.f2
            what = (f"frame {i}: axes of {a!r} and {b!r} "
                    + ("intersect" if pair.kind == "intersect" else "are skew")
                    + f"; x {why}")
            notes.append(_pair_note(pair, a, b, what))
        elif pair.kind == "parallel":
            o = _foot(o_prev, p[i], u[i])
            x = _unit(o - o_prev)
            ref = float(x @ C[i - 1][:3, 0])
            if ref <= -_ALIGNED:
                x = -x
            notes.append(f"frame {i}: axes of {a!r} and {b!r} are parallel{_within(pair)}; "
                         f"common normal through the origin of frame {i - 1} (d = 0)"
                         + ("; x as in the URDF frame (a < 0)" if ref <= -_ALIGNED else ""))
        else:
            o, x = _foot(o_prev, p[i], u[i]), x_prev
            notes.append(f"frame {i}: axes of {a!r} and {b!r} coincide{_within(pair)}; "
                         "origin and x kept "
                         f"from frame {i - 1} (a = 0, d = 0)")
        F.append(_frame(o, x, u[i]))
    # Last frame: on the tip when the tip frame is a valid DH frame, else near it.
    o_prev = F[n - 1][:3, 3]
    pt, xt, zt = tip[:3, 3], tip[:3, 0], tip[:3, 2]
    foot = _foot(pt, p[n - 1], u[n - 1])
    off = pt - foot
    if float(np.linalg.norm(off)) > tol * scale:
        x = _unit(off)
        if abs(float(x @ xt)) >= _ALIGNED and float(x @ xt) < 0:
            x = -x
        o = pt
    else:
        x = _first_perp(u[n - 1], xt, tip[:3, 1], F[n - 1][:3, 0])
        o = foot
    zc = _perp(zt, x)
    last = _frame(o, x, zc if zc is not None else u[n - 1], keep="x")
    F.append(last)
    valid = np.allclose(last, tip, atol=max(tol, 1e-12) * scale)
    where = ("origin at the tip, x on the normal from the last axis" if o is pt else
             "origin on the last axis at the tip, x from the tip's axes made normal to it")
    notes.append(f"frame {n}: " + ("the tip frame itself (tool = identity)" if valid else
                 f"{where}, z as close as possible to the tip's z (the tool transform holds "
                 "the rest)"))
    return Construction(F, notes, near, any(pf for pf in far_pairs))


def _construct_modified(chain: Chain, tol: float, far: bool) -> Construction:
    p, u, C, tip, notes = _axis_lines(chain)
    near: list[Suspect] = []
    far_pairs: list[bool] = []
    names = [s.name for s in chain.steps]
    kinds = [s.kind for s in chain.steps]
    n, scale = chain.n, chain.scale
    ex, ey = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    zero = np.zeros(3)
    # Frame 0: the base frame itself when its x axis is a common normal with axis 1.
    pair0 = _pair(zero, ex, p[0], u[0], tol, scale)
    if abs(float(ex @ u[0])) < tol and pair0.kind == "intersect":
        # The base frame, made exact: x orthogonal to axis 1, through the point P of
        # axis 1 nearest the base x axis, origin nearest the base origin.
        P = pair0.f2
        x0 = _perp(ex, u[0])
        assert x0 is not None
        ez = np.array([0.0, 0.0, 1.0])
        z0 = _perp(ez, x0)
        F = [_frame(P - float(P @ x0) * x0, x0, z0 if z0 is not None else u[0], keep="x")]
        P = pair0.f2
        notes.append("frame 0: the base frame (its x axis meets the first axis at a right "
                     "angle)")
    else:
        P = _foot(zero, p[0], u[0])
        F = [_frame(P, _first_perp(u[0], ex, ey), u[0])]
        notes.append(f"frame 0: z on the axis of {names[0]!r}, origin at the foot of the base "
                     "origin, x from the base x axis (the base transform holds the rest)")
    for i in range(1, n):  # frame i (on axis i, index i-1); normal towards axis i+1 (index i)
        if kinds[i] == "P":
            p[i] = P.copy()
            notes.append(f"prismatic {names[i]!r}: axis line placed through the origin of "
                         f"frame {i}")
        pair = _pair(p[i - 1], u[i - 1], p[i], u[i], tol, scale, far)
        a, b = names[i - 1], names[i]
        _suspect(near, pair, a, b, scale)
        far_pairs.append(pair.far)
        if pair.kind in ("skew", "intersect"):
            x, why = _normal_sign(pair, C[i - 1][:3, 0])
            o, P = pair.f1, pair.f2
            what = (f"frame {i}: axes of {a!r} and {b!r} "
                    + ("intersect" if pair.kind == "intersect" else "are skew")
                    + f"; x {why}")
            notes.append(_pair_note(pair, a, b, what))
        elif pair.kind == "parallel":
            o = P
            f = _foot(P, p[i], u[i])
            x = _unit(f - P)
            ref = float(x @ C[i - 1][:3, 0])
            if ref <= -_ALIGNED:
                x = -x
            P = f
            notes.append(f"frame {i}: axes of {a!r} and {b!r} are parallel{_within(pair)}; "
                         "common normal through the foot of the previous one (d = 0)"
                         + ("; x as in the URDF frame (a < 0)" if ref <= -_ALIGNED else ""))
        else:
            o = P
            x = _first_perp(u[i - 1], F[i - 1][:3, 0])
            notes.append(f"frame {i}: axes of {a!r} and {b!r} coincide{_within(pair)}; x kept "
                         f"from frame {i - 1} (a = 0, d = 0)")
        F.append(_frame(o, x, u[i - 1]))
    pt = tip[:3, 3]
    o = _foot(pt, p[n - 1], u[n - 1])
    x = _first_perp(u[n - 1], tip[:3, 0], tip[:3, 1])
    last = _frame(o, x, u[n - 1])
    F.append(last)
    valid = np.allclose(last, tip, atol=max(tol, 1e-12) * scale)
    notes.append(f"frame {n}: " + ("the tip frame itself (tool = identity)" if valid else
                 "z on the last axis, origin at the foot of the tip origin, x from the tip's "
                 "x axis (the tool transform holds the rest)"))
    return Construction(F, notes, near, any(pf for pf in far_pairs))


# -- parameters ----------------------------------------------------------------------------

def params_from_frames(frames: list[F64], convention: Convention) -> F64:
    """[theta d a alpha] (n, 4) of consecutive frames (the constant parts, at q = 0)."""
    out = np.empty((len(frames) - 1, 4))
    for i in range(1, len(frames)):
        T = inverse_transform(frames[i - 1]) @ frames[i]
        R, t = T[:3, :3], T[:3, 3]
        if convention == "standard":
            theta = math.atan2(R[1, 0], R[0, 0])
            alpha = math.atan2(R[2, 1], R[2, 2])
            a = t[0] * math.cos(theta) + t[1] * math.sin(theta)
            d = t[2]
        else:
            theta = math.atan2(-R[0, 1], R[0, 0])
            alpha = math.atan2(-R[1, 2], R[2, 2])
            a = t[0]
            d = -math.sin(alpha) * t[1] + math.cos(alpha) * t[2]
        out[i - 1] = theta, d, a, alpha
    return out


def clean_angle(x: float) -> float:
    """Wrap to (-pi, pi] and round float noise at multiples of pi/2."""
    x = math.remainder(x, 2 * math.pi)
    k = round(x / _HALF_PI)
    if abs(x - k * _HALF_PI) < 1e-12:
        x = k * _HALF_PI
    return math.pi if x <= -math.pi else x


def clean_length(x: float, scale: float) -> float:
    """Round float noise (below 1e-13 of the chain's scale) to 0."""
    return 0.0 if abs(x) < 1e-13 * scale else float(x)


def clean_transform(T: F64, scale: float) -> F64:
    """Round float noise in a rigid transform: rotation entries at 0 and +-1, small
    translations to 0."""
    out: F64 = T.copy()
    R = out[:3, :3]
    for v in (0.0, 1.0, -1.0):
        R[np.abs(R - v) < 1e-14] = v
    t = out[:3, 3]
    t[np.abs(t) < 1e-13 * scale] = 0.0
    out[3] = (0.0, 0.0, 0.0, 1.0)
    return out
