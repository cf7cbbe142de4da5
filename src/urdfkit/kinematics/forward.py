"""Forward kinematics and geometric Jacobians on a [`KinematicTree`][urdfkit.kinematics.tree.KinematicTree].

Arrays in, arrays out (float64).  A configuration ``q`` is an array of shape
``(dof,)`` or ``(..., dof)`` in the tree's ``joint_order``, a ``{joint_name: value}``
mapping (missing joints take their neutral value), or None for the neutral
configuration.  Batch dimensions are kept exactly:

* ``fk(tree, q)`` gives ``(..., n_links, 4, 4)``, links in ``tree.link_names`` order;
* ``fk(tree, q, link="tool")`` gives ``(..., 4, 4)``;
* ``jacobian(tree, q, "tool")`` gives ``(..., 6, nv)``, rows (v; omega).

Poses are of each link frame in the root link frame (or in ``base``).  Large batches
are processed in cache-sized chunks and only the requested links and their
ancestors are computed, so the end-effector poses of 10^6 configurations take
128 MB.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._so3 import inverse_transform
from ..errors import (
    BAD_ARGUMENT,
    BAD_ARGUMENT_TYPE,
    CONFIG_COUNT,
    CONFIG_VALUE,
    BadArgumentError,
    BadArgumentTypeError,
    UnknownNameError,
)
from ..model import Collision, Robot, Visual
from ..model._services import provide
from ..model.joint_types import JointKind, joint_spec
from ._plan import get_plan, run_batch, run_single
from .tree import KinematicTree

if TYPE_CHECKING:
    from collections.abc import Iterable

__all__ = [
    "GeometryPose",
    "as_configuration",
    "clamp",
    "fk",
    "fk_link",
    "geometry_poses",
    "jacobian",
    "neutral",
    "random_configuration",
    "relative",
    "within_limits",
]

F64 = NDArray[np.float64]
QLike = Union[ArrayLike, Mapping[str, Any], None]
TreeLike = Union[KinematicTree, Robot]


def _tree(obj: TreeLike) -> KinematicTree:
    if isinstance(obj, KinematicTree):
        return obj
    if isinstance(obj, Robot):
        tree: KinematicTree = obj.tree()
        return tree
    raise BadArgumentTypeError(f"expected a KinematicTree or Robot, got {type(obj).__name__}",
                               code=BAD_ARGUMENT_TYPE)


# -- configurations ------------------------------------------------------------------

def neutral(tree: TreeLike) -> F64:
    """The neutral configuration (dof,): each joint's neutral block from its spec (zeros,
    and the identity quaternion (0, 0, 0, 1) for floating joints)."""
    t = _tree(tree)
    key = "neutral"
    q = t._cache.get(key)
    if q is None:
        q = np.zeros(t.dof)
        for j, jt in enumerate(t.joint_types):
            s = int(t.q_index[j])
            if s >= 0:
                spec = joint_spec(jt)
                q[s:s + spec.nq] = spec.neutral
        q.flags.writeable = False
        t._cache[key] = q
    out: F64 = np.array(q)
    return out


def _names_hint(names: Sequence[str], limit: int = 12) -> str:
    if not names:
        return "(no actuated joints)"
    shown = list(names[:limit])
    more = f", ... ({len(names) - limit} more)" if len(names) > limit else ""
    return ", ".join(shown) + more


def as_configuration(tree: TreeLike, q: QLike = None) -> F64:
    """Check ``q`` and return it as a float64 array of shape (..., dof).

    Args:
        tree: The kinematic tree (or a robot).
        q: None (neutral), an array (dof,) or (..., dof), or a mapping from actuated
            joint names to values (scalars, batches (...), or for planar and floating
            joints arrays (..., 3) and (..., 7)); missing joints take neutral values.

    Raises:
        BadArgumentError: Wrong shape, a non-numeric value, or a mapping naming a joint
            that takes no value (fixed, mimic) or does not exist.
    """
    t = _tree(tree)
    if q is None:
        return neutral(t)
    if isinstance(q, Mapping):
        return _from_mapping(t, q)
    try:
        a = np.asarray(q)
        if a.dtype.kind not in "biuf":
            raise BadArgumentTypeError(f"dtype {a.dtype}", code=BAD_ARGUMENT_TYPE)
        arr = a.astype(np.float64, copy=False)
    except (TypeError, ValueError) as err:
        raise BadArgumentError(f"q is not an array of numbers ({err}); expected (..., "
                               f"{t.dof}): {_names_hint(t.joint_order)}",
                               code=CONFIG_VALUE) from None
    if arr.ndim == 0 or arr.shape[-1] != t.dof:
        raise BadArgumentError(f"q has shape {arr.shape}, expected (..., {t.dof}): "
                               f"{_names_hint(t.joint_order)}", code=CONFIG_COUNT)
    return arr


def _from_mapping(t: KinematicTree, q: Mapping[str, Any]) -> F64:
    parts: list[tuple[slice, F64, int]] = []
    batch: tuple[int, ...] = ()
    for name, value in q.items():
        if not isinstance(name, str) or name not in t._joint_idx:
            raise UnknownNameError("joint", str(name), t.joint_order)
        where = t.q_slice(name)  # raises for a fixed or mimic joint
        nq = where.stop - where.start
        try:
            v = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise BadArgumentError(f"value of joint {name!r} is not a number: {value!r}",
                                   code=CONFIG_VALUE) from None
        if nq > 1 and (v.ndim == 0 or v.shape[-1] != nq):
            kind = t.joint_types[t._joint_idx[name]]
            raise BadArgumentError(f"value of {kind} joint {name!r} has shape {v.shape}, "
                                   f"expected (..., {nq})", code=CONFIG_COUNT)
        vb = v.shape[:-1] if nq > 1 else v.shape
        try:
            batch = np.broadcast_shapes(batch, vb)
        except ValueError:
            raise BadArgumentError(f"value of joint {name!r} has batch shape {vb}, which "
                                   f"does not broadcast with {batch}",
                                   code=CONFIG_COUNT) from None
        parts.append((where, v, nq))
    out: F64 = np.broadcast_to(neutral(t), batch + (t.dof,)).copy()
    for sl, v, nq in parts:
        out[..., sl] = v if nq > 1 else v[..., None]
    return out


def random_configuration(tree: TreeLike, n: int | tuple[int, ...] | None = None,
                         rng: np.random.Generator | int | None = None) -> F64:
    """Random configurations inside the joint limits, uniformly.

    Unlimited angles (continuous joints, revolute joints without ``<limit>``, planar
    angles) are drawn in [-pi, pi]; unlimited translations (planar x, y, floating
    x, y, z, prismatic without ``<limit>``) in [-1, 1] m; floating rotations as uniform
    random unit quaternions.  A limit of magnitude 1e9 or more counts as unlimited.

    Args:
        tree: The kinematic tree (or a robot).
        n: Batch shape; None for a single configuration (dof,).
        rng: A numpy Generator or a seed.

    Returns:
        An array (dof,) or (n, dof) / (*n, dof).
    """
    t = _tree(tree)
    g = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    batch = () if n is None else (n,) if isinstance(n, int) else tuple(n)
    lo, hi = _sampling_bounds(t)
    reversed_ = np.flatnonzero(lo > hi)
    if reversed_.size:  # no configuration is inside such limits: say which joint, not numpy
        names = [t.joint_names[j] for j in range(len(t.joint_names))
                 if t.q_index[j] >= 0 and int(t.q_index[j]) <= reversed_[0]
                 < int(t.q_index[j]) + joint_spec(t.joint_types[j]).nq]
        raise BadArgumentError(
            f"joint {names[0] if names else int(reversed_[0])!r} has its lower limit above "
            f"its upper one ({lo[reversed_[0]]:g} > {hi[reversed_[0]]:g}), so no configuration "
            "is inside its limits (expected lower <= upper; 'urdfkit fix' swaps them)",
            code=BAD_ARGUMENT)
    q = g.uniform(lo, hi, size=batch + (t.dof,))
    for j, jt in enumerate(t.joint_types):
        spec = joint_spec(jt)
        if spec.quaternion is not None and t.q_index[j] >= 0:
            s = int(t.q_index[j]) + spec.quaternion
            q[..., s:s + 4] = spec.random_quaternions(g, batch)
    return q


#: Limits at least this large (some exporters write 1e16 for "unlimited") are sampled
#: as if unlimited.
_HUGE = 1e9


def _sampling_bounds(t: KinematicTree) -> tuple[F64, F64]:
    lo = np.array(t.lower)
    hi = np.array(t.upper)
    free_lo = np.zeros(t.dof)
    free_hi = np.zeros(t.dof)
    for j, jt in enumerate(t.joint_types):
        s = int(t.q_index[j])
        if s < 0:
            continue
        spec = joint_spec(jt)
        free_lo[s:s + spec.nq], free_hi[s:s + spec.nq] = spec.unlimited()
    lo = np.where(np.abs(lo) < _HUGE, lo, free_lo)
    hi = np.where(np.abs(hi) < _HUGE, hi, free_hi)
    return lo, hi


def within_limits(tree: TreeLike, q: QLike, tol: float = 0.0) -> NDArray[np.bool_]:
    """Whether each configuration respects every position limit (within ``tol``).

    Floating-joint quaternions are not checked.  Returns a bool array of the batch
    shape (a 0-d array for a single configuration).
    """
    t = _tree(tree)
    a = as_configuration(t, q)
    ok = (a >= t.lower - tol) & (a <= t.upper + tol)
    result: NDArray[np.bool_] = np.all(ok, axis=-1)
    return result


def clamp(tree: TreeLike, q: QLike) -> F64:
    """``q`` clipped to the position limits, with floating quaternions normalized."""
    t = _tree(tree)
    a = np.clip(as_configuration(t, q), t.lower, t.upper)
    for j, jt in enumerate(t.joint_types):
        spec = joint_spec(jt)
        if spec.quaternion is not None and t.q_index[j] >= 0:
            s = int(t.q_index[j])
            a[..., s:s + spec.nq] = spec.normalize(a[..., s:s + spec.nq])
    return a


# -- forward kinematics -------------------------------------------------------------

def _poses(t: KinematicTree, q: F64, targets: tuple[int, ...]) -> F64:
    """Poses (..., len(targets), 4, 4) in the root frame."""
    plan = get_plan(t, targets)
    if q.ndim == 1:
        return run_single(t, plan, q)
    batch = q.shape[:-1]
    flat = np.ascontiguousarray(q.reshape(int(np.prod(batch)), t.dof))
    out = np.empty((len(targets), flat.shape[0], 4, 4))
    run_batch(plan, flat, out)
    # Link-major storage, seen as (..., n_targets, 4, 4): a view, not a copy.
    X: F64 = np.moveaxis(out.reshape((len(targets),) + batch + (4, 4)), 0, -3)
    return X


def _rebase(t: KinematicTree, q: F64, X: F64, base: str | None) -> F64:
    if base is None or base == t.root:
        return X
    X_WB = _poses(t, q, (t.link_index(base),))[..., 0, :, :]
    inv = inverse_transform(X_WB)
    if X.ndim == inv.ndim + 1:  # all-links output
        inv = inv[..., None, :, :]
    rebased: F64 = np.matmul(inv, X)
    return rebased


def fk(tree: TreeLike, q: QLike = None, link: str | None = None, *,
       base: str | None = None) -> F64:
    """Forward kinematics: link poses as 4x4 homogeneous matrices (m).

    Args:
        tree: The kinematic tree (or a robot).
        q: Configuration(s), see [`as_configuration`][urdfkit.kinematics.forward.as_configuration].
        link: One link's name, or None for every link.
        base: Express poses in this link's frame instead of the root's.

    Returns:
        ``(..., n_links, 4, 4)`` in ``tree.link_names`` order, or ``(..., 4, 4)`` for
        one link.
    """
    t = _tree(tree)
    a = as_configuration(t, q)
    if link is None:
        return _rebase(t, a, _poses(t, a, tuple(range(t.n_links))), base)
    X = _poses(t, a, (t.link_index(link),))[..., 0, :, :]
    return _rebase(t, a, X, base)


def fk_link(tree: TreeLike, q: QLike, link: str, *, base: str | None = None) -> F64:
    """Pose (..., 4, 4) of one link; see [`fk`][urdfkit.kinematics.forward.fk]."""
    return fk(tree, q, link, base=base)


def fk_links(tree: TreeLike, q: QLike, links: Iterable[str], *,
             base: str | None = None) -> F64:
    """Poses (..., len(links), 4, 4) of the named links, in the given order."""
    t = _tree(tree)
    a = as_configuration(t, q)
    targets = tuple(t.link_index(n) for n in links)
    return _rebase(t, a, _poses(t, a, targets), base)


def relative(tree: TreeLike, q: QLike, frm: str, to: str) -> F64:
    """Pose (..., 4, 4) of link ``to`` in the frame of link ``frm``."""
    t = _tree(tree)
    a = as_configuration(t, q)
    X = _poses(t, a, (t.link_index(frm), t.link_index(to)))
    rel: F64 = np.matmul(inverse_transform(X[..., 0, :, :]), X[..., 1, :, :])
    return rel


@dataclass(frozen=True, slots=True)
class GeometryPose:
    """The pose of one visual or collision element.

    Attributes:
        link: The link's name.
        kind: ``"visual"`` or ``"collision"``.
        index: Position in ``link.visuals`` or ``link.collisions``.
        element: The [`Visual`][urdfkit.model.Visual] or [`Collision`][urdfkit.model.Collision].
        pose: ``(..., 4, 4)`` link pose times the element's origin, in the root frame.
    """

    link: str
    kind: Literal["visual", "collision"]
    index: int
    element: Visual | Collision
    pose: F64


def geometry_poses(tree: TreeLike, q: QLike = None, *,
                   kind: Literal["visual", "collision", "all"] = "all") -> list[GeometryPose]:
    """Poses of every visual and/or collision element, in document order.

    Each pose is the link pose times the element's ``<origin>``; mesh ``scale`` is not
    included.
    """
    t = _tree(tree)
    X = fk(t, q)
    out: list[GeometryPose] = []
    for i, lk in enumerate(t.robot.links):
        groups: list[tuple[Literal["visual", "collision"], tuple[Visual | Collision, ...]]] = []
        if kind in ("visual", "all"):
            groups.append(("visual", lk.visuals))
        if kind in ("collision", "all"):
            groups.append(("collision", lk.collisions))
        for k, elements in groups:
            for n, e in enumerate(elements):
                pose = X[..., i, :, :] @ e.origin.matrix()
                out.append(GeometryPose(lk.name, k, n, e, pose))
    return out


# -- Jacobians ----------------------------------------------------------------------

_Column = tuple[int, "F64 | None", "F64 | None"]


def _subspace(t: KinematicTree, j: int) -> tuple[bool, tuple[_Column, ...]]:
    """Whether joint ``j`` is compound, and its motion subspace as columns (k, linear,
    angular) in the joint frame, a zero part given as None; no columns when the joint
    does not move.  Cached on the tree."""
    key = ("subspace", j)
    got = t._cache.get(key)
    if got is None:
        spec = joint_spec(t.joint_types[j])
        S = spec.motion_subspace(t.axis[j]) if spec.moves(t.axis[j]) else np.zeros((6, 0))
        cols = tuple((k, S[:3, k].copy() if S[:3, k].any() else None,
                      S[3:, k].copy() if S[3:, k].any() else None) for k in range(S.shape[1]))
        got = (spec.kind is JointKind.COMPOUND, cols)
        t._cache[key] = got
    out: tuple[bool, tuple[_Column, ...]] = got
    return out


def jacobian(tree: TreeLike, q: QLike, link: str, *,
             frame: Literal["world", "local"] = "world") -> F64:
    """Geometric Jacobian (..., 6, nv) of a link's origin: rows (v; omega).

    ``J @ qdot`` is the spatial velocity of the link: the linear velocity of its
    origin and its angular velocity.  ``frame="world"`` expresses both in the root
    frame; ``frame="local"`` in the link's own frame.

    Columns follow ``joint_order``: one per revolute, continuous or prismatic joint;
    three per planar joint (the rates of x, y and the angle); six per floating joint:
    the rates of x, y, z and then the angular velocity of the floating frame relative
    to its parent, expressed in the parent (joint origin) frame, so the quaternion
    rate is qdot_xyzw = 0.5 * (omega, 0) * q_xyzw (quaternion product).  A mimic
    joint's motion is credited to the joint it follows, times its multiplier.

    Args:
        tree: The kinematic tree (or a robot).
        q: Configuration(s), see [`as_configuration`][urdfkit.kinematics.forward.as_configuration].
        link: The link whose origin's velocity is mapped.
        frame: ``"world"`` (root frame) or ``"local"`` (the link's frame).

    Returns:
        ``(..., 6, nv)``: linear velocity (m/s per unit rate) over angular velocity.
    """
    if frame not in ("world", "local"):
        raise BadArgumentError(f"frame must be 'world' or 'local', got {frame!r}",
                               code=BAD_ARGUMENT)
    t = _tree(tree)
    a = as_configuration(t, q)
    tip = t.link_index(link)
    path = t.joint_path(tip)
    targets = tuple(int(t.joint_child[j]) for j in path) + (tip,)
    X = _poses(t, a, targets)
    batch = a.shape[:-1]
    J = np.zeros(batch + (6, t.nv))
    p_tip = X[..., -1, :3, 3]
    for k, j in enumerate(path):
        compound, columns = _subspace(t, j)
        if not columns:
            continue  # fixed, or a zero axis: the joint does not move
        if t.q_index[j] >= 0:
            col, scale = int(t.v_index[j]), 1.0
        else:
            src = int(t.mimic_src[j])
            if src < 0:
                continue
            col, scale = int(t.v_index[src]), float(t.mimic_mult[j])
        if compound:
            # The joint frame (before the motion): the parent link's pose times
            # <origin>; path[0]'s parent is the root, whose pose is the identity.
            X_WJ = t.X_PJ[j] if k == 0 else X[..., k - 1, :, :] @ t.X_PJ[j]
            R = X_WJ[..., :3, :3]
        else:
            # A rotation about the axis or a translation leaves the subspace fixed, so
            # the child's rotation maps it as the joint frame's would.
            R = X[..., k, :3, :3]
        for c, lin, ang in columns:
            if ang is not None:
                w = R @ ang                          # the angular velocity
                J[..., 3:, col + c] += scale * w
                # The child origin's velocity moved to the tip: w x (p_tip - p_child).
                J[..., :3, col + c] += scale * np.cross(w, p_tip - X[..., k, :3, 3])
            if lin is not None:
                J[..., :3, col + c] += scale * (R @ lin)
    if frame == "local":
        Rt = np.swapaxes(X[..., -1, :3, :3], -1, -2)
        J[..., :3, :] = Rt @ J[..., :3, :]
        J[..., 3:, :] = Rt @ J[..., 3:, :]
    return J


# The Robot method of the same name calls this (urdfkit.model._services).
provide("fk", fk)
provide("jacobian", jacobian)
