"""Numeric inverse kinematics: batched Levenberg-Marquardt on the geometric Jacobian.

One solver serves one problem and N problems: every array carries a leading batch
axis, and each problem has its own damping, its own convergence test and its own
restart count.  Problems leave the working set as soon as they converge (or run out of
restarts), so the vectorized loop only ever touches the unsolved ones.

Two engines run the same algorithm.  A single serial chain (one tip, a base that is
the root or an ancestor of the tip, revolute and prismatic joints, mimic joints
allowed) is compiled by `urdfkit.ik._chain`: pose and Jacobian in one pass, batches with
the batch axis last, one target on generated straight-line code (`_solve_chain`,
`_solve_chain_one`).  Anything else takes the general engine (`_solve`, `_solve_one`):

Per iteration, for each unsolved problem: the poses of the links the tasks depend on
come from one batched FK call on the compiled tree; the residual is the position error
(m) and the rotation error log(R_target R^T) (rad), both in the base frame; the
geometric Jacobian is assembled from those poses; the step solves
(J^T J + lambda I) dv = J^T e (in the smaller of the two equivalent forms); joints that
sit on a limit and are pushed past it are taken out of that step; the result is clipped
to the limits, continuous angles are wrapped to [-pi, pi), floating-base quaternions are
integrated on the sphere.  A step that lowers the cost is kept and lambda shrinks; one
that does not is refused and lambda grows.  When lambda explodes (a local minimum, or a
limit the solver cannot leave), its cost stalls, or ``max_iter`` evaluations pass, the
problem restarts from a random configuration in a box around the middle of the joint
ranges that widens with each restart (`_SPREAD0`).  A mimic joint's own limits narrow
its source's range (`_bounds`).  ``success`` is only ever
True when every task's position error is <= ``tol_pos`` and (in pose mode) its rotation
error <= ``tol_rot`` at the returned ``q``, checked by forward kinematics.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import (
    BAD_ARGUMENT,
    BAD_ARGUMENT_TYPE,
    BAD_POSE,
    CONFIG_JOINT,
    BadArgumentError,
    BadArgumentTypeError,
)
from ..kinematics import KinematicTree, as_configuration, fk_links, random_configuration
from ..kinematics._plan import Plan, get_plan, run_single
from ..kinematics.forward import TreeLike, _sampling_bounds
from ..kinematics.tree import _limits
from ..model import Robot
from ..model._services import provide
from ..model.joint_types import JointKind, joint_spec
from ._analytic import nearest_start
from ._chain import (
    Chain,
    advance_kernel,
    compile_chain,
    damped_step,
    pose_jacobian,
    rotation_residual,
    scalar_kernels,
)

__all__ = ["IKResult", "ik", "rotation_error", "rotation_log"]

F64 = NDArray[np.float64]
Target = Union[ArrayLike, Mapping[str, ArrayLike]]

#: Damping at the start of each attempt, its floor and the value past which an attempt
#: counts as stuck (a local minimum, or limits it cannot leave).
_LAMBDA0 = 5e-2
_LAMBDA_MIN = 1e-12
_LAMBDA_MAX = 1e6
#: How lambda changes after a kept and after a refused step (0.4 rather than 0.5: on
#: the four benchmark arms 4-9 % fewer evaluations per problem, success unchanged).
_SHRINK = 0.4
_GROW = 4.0
#: How many attempts from random configurations replace a stuck first attempt (one:
#: restarts converge often enough that running two side by side costs more than the
#: extra passes of the loop).
_FAN = 1
#: ... and how many when at most `_FEW` attempts are in progress.
_FAN_FEW = 8
_FEW = 64
#: Restarts are drawn in a box around the middle of the joint ranges: from there far
#: more attempts converge than from anywhere in the ranges (on panda about 70 % instead
#: of 43 %; fewer get caught on a limit).  Its half-width is this fraction of the half
#: range at the first restart and grows by the next per restart, up to the full range.
_SPREAD0 = 0.25
_SPREAD_STEP = 0.05
#: The compiled chain's loop (`_solve_chain`) costs about 2 ms per pass plus a few
#: microseconds per attempt: once at most `_CHAIN_FEW` attempts are in progress, a
#: stuck attempt fans out so that about `_CHAIN_FILL` attempts run side by side (at
#: least two, within the problem's restart budget).  The last problems, which need
#: many restarts, then take far fewer passes (on panda about half as many).  512
#: rather than 1024 side by side: fewer evaluations spent on attempts that another
#: attempt of the same problem makes useless (batched N = 10,000, paired runs: panda,
#: ur5, iiwa14, talos arm 3-14 % more solves per second, the same success).
_CHAIN_FEW = 512
_CHAIN_FILL = 512
#: An attempt counts as stuck when its cost has not dropped by a fifth in this many
#: evaluations (checking every two catches a local minimum sooner than halving in four:
#: on panda 9 % fewer evaluations per problem, 3-7 % on the other benchmark arms).
_STALL_EVERY = 2
_STALL_RATIO = 0.8


@dataclass(frozen=True, slots=True, kw_only=True)
class IKResult:
    """What an IK solve returned.

    For one target the fields are a (dof,) array and Python scalars; for a batch of
    targets (..., 4, 4) they are arrays with that batch shape.

    Attributes:
        q: The configuration(s) reached, (..., dof) in ``joint_order``; every entry
            within the joint limits, continuous angles in [-pi, pi).  When a solve
            fails, the best configuration found (lowest weighted error).
        success: True only where every task's error meets the tolerances at ``q``.
        pos_error: The largest position error over the tasks (m), by FK at ``q``.
        rot_error: The largest rotation error over the tasks (rad), by FK at ``q``
            (reported in position mode too, where it does not decide success).
        iterations: Forward-kinematics evaluations spent, restarts included.
        restarts: How many times the solve started again from a random configuration.
    """

    q: F64
    success: Any
    pos_error: Any
    rot_error: Any
    iterations: Any
    restarts: Any

    @property
    def success_rate(self) -> float:
        """The fraction of problems solved (1.0 or 0.0 for a single one)."""
        return float(np.mean(self.success))


# -- rotations -------------------------------------------------------------------------

def _quat_from_matrix(R: F64) -> F64:
    """Unit quaternions (..., 4), (x, y, z, w) with w >= 0, of rotations (..., 3, 3).

    Shepperd's method, vectorized: the largest of the four candidate denominators is
    used, so the result is accurate for every rotation (also near pi).
    """
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    tr = m00 + m11 + m22
    cand = np.stack([tr, m00, m11, m22], axis=-1)
    k = np.argmax(cand, axis=-1)
    q = np.empty(R.shape[:-2] + (4,))
    # w largest
    s0 = np.sqrt(np.maximum(1.0 + tr, 1e-300)) * 2.0
    q0 = np.stack([(R[..., 2, 1] - R[..., 1, 2]) / s0, (R[..., 0, 2] - R[..., 2, 0]) / s0,
                   (R[..., 1, 0] - R[..., 0, 1]) / s0, 0.25 * s0], axis=-1)
    s1 = np.sqrt(np.maximum(1.0 + m00 - m11 - m22, 1e-300)) * 2.0
    q1 = np.stack([0.25 * s1, (R[..., 0, 1] + R[..., 1, 0]) / s1,
                   (R[..., 0, 2] + R[..., 2, 0]) / s1, (R[..., 2, 1] - R[..., 1, 2]) / s1],
                  axis=-1)
    s2 = np.sqrt(np.maximum(1.0 + m11 - m00 - m22, 1e-300)) * 2.0
    q2 = np.stack([(R[..., 0, 1] + R[..., 1, 0]) / s2, 0.25 * s2,
                   (R[..., 1, 2] + R[..., 2, 1]) / s2, (R[..., 0, 2] - R[..., 2, 0]) / s2],
                  axis=-1)
    s3 = np.sqrt(np.maximum(1.0 + m22 - m00 - m11, 1e-300)) * 2.0
    q3 = np.stack([(R[..., 0, 2] + R[..., 2, 0]) / s3, (R[..., 1, 2] + R[..., 2, 1]) / s3,
                   0.25 * s3, (R[..., 1, 0] - R[..., 0, 1]) / s3], axis=-1)
    q = np.choose(k[..., None], [q0, q1, q2, q3])
    q = q * np.where(q[..., 3:4] < 0.0, -1.0, 1.0)
    out: F64 = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return out


def _log_batch(R: F64) -> tuple[F64, F64]:
    """Rotation vectors (n, 3) and angles (n,) of rotations (n, 3, 3).

    From the skew part v = sin(angle) u and the trace, angle = atan2(|v|, (tr - 1) / 2),
    accurate except near pi, where v vanishes: those (angle > 3) go through the
    quaternion (`_quat_from_matrix`)."""
    vx = 0.5 * (R[:, 2, 1] - R[:, 1, 2])
    vy = 0.5 * (R[:, 0, 2] - R[:, 2, 0])
    vz = 0.5 * (R[:, 1, 0] - R[:, 0, 1])
    sv = np.sqrt(vx * vx + vy * vy + vz * vz)
    c = 0.5 * (R[:, 0, 0] + R[:, 1, 1] + R[:, 2, 2] - 1.0)
    ang = np.arctan2(sv, c)
    k = np.where(sv > 1e-300, ang / np.where(sv > 1e-300, sv, 1.0), 1.0)
    rv = np.stack([vx * k, vy * k, vz * k], axis=-1)
    far = np.nonzero(ang > 3.0)[0]
    if len(far):
        rv[far] = rotation_log(R[far])
        ang[far] = np.linalg.norm(rv[far], axis=-1)
    return rv, ang


def rotation_log(R: ArrayLike) -> F64:
    """The rotation vectors (..., 3) (axis times angle, rad, angle in [0, pi]) of
    rotation matrices (..., 3, 3): the inverse of the exponential map."""
    q = _quat_from_matrix(np.asarray(R, dtype=np.float64))
    v = q[..., :3]
    s = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 3])
    # angle / s -> 2 as s -> 0 (the first-order term of 2 atan2(s, w) / s with w ~ 1).
    scale = np.where(s > 1e-300, angle / np.where(s > 1e-300, s, 1.0), 2.0)
    out: F64 = v * scale[..., None]
    return out


def rotation_error(R_a: ArrayLike, R_b: ArrayLike) -> F64:
    """The angle (rad) of the rotation between ``R_a`` and ``R_b`` (..., 3, 3),
    accurate to the last bits for small angles (no arccos)."""
    a = np.asarray(R_a, dtype=np.float64)
    b = np.asarray(R_b, dtype=np.float64)
    q = _quat_from_matrix(a @ np.swapaxes(b, -1, -2))
    out: F64 = 2.0 * np.arctan2(np.linalg.norm(q[..., :3], axis=-1), q[..., 3])
    return out


def _quat_exp_mul(omega: F64, quat: F64) -> F64:
    """exp(omega) (a rotation vector (n, 3) in the parent frame) times the unit
    quaternions ``quat`` (n, 4) (x, y, z, w), normalized."""
    th = np.linalg.norm(omega, axis=-1)
    half = 0.5 * th
    k = np.where(th > 1e-300, np.sin(half) / np.where(th > 1e-300, th, 1.0), 0.5)
    ax, ay, az = (omega * k[:, None]).T
    aw = np.cos(half)
    bx, by, bz, bw = quat.T
    out = np.stack([aw * bx + ax * bw + ay * bz - az * by,
                    aw * by - ax * bz + ay * bw + az * bx,
                    aw * bz + ax * by - ay * bx + az * bw,
                    aw * bw - ax * bx - ay * by - az * bz], axis=-1)
    res: F64 = out / np.linalg.norm(out, axis=-1, keepdims=True)
    return res


# -- the compiled problem --------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class _Frame:
    """How one frame's (a task tip's or the base's) Jacobian is assembled.

    ``slot``/``axis``/``cols``/``scale`` list the contributing motion columns: one per
    revolute or prismatic joint, one per column of a compound joint's subspace.
    """

    tip_slot: int
    slot: NDArray[np.int64]         # (R,) slot of the joint's child link pose
    parent_slot: NDArray[np.int64]  # (R,) slot of the parent link (-1: the root)
    R_PJ: F64                       # (R, 3, 3) joint origin rotation (compound only)
    ang: F64                        # (R, 3) angular part in the frame used
    lin: F64                        # (R, 3) linear part
    compound: NDArray[np.bool_]     # (R,) whether the joint frame is the parent's @ X_PJ
    select: F64                     # (R, nc) column map with mimic multipliers


@dataclass(frozen=True, slots=True)
class _Setup:
    tree: KinematicTree
    links: tuple[str, ...]        # the FK links, slot order
    frames: tuple[_Frame, ...]    # one per task
    base: _Frame | None           # None: the base does not move with the active joints
    base_slot: int                # -1: the root
    nc: int                       # active velocity columns
    lin_cols: NDArray[np.int64]   # active columns that add to one q entry
    lin_q: NDArray[np.int64]      # ... the q entry of each
    quats: tuple[tuple[int, int], ...]  # (first angular column, q index of x) per free floating joint
    wrap_q: NDArray[np.int64]     # q entries that are unlimited angles
    lo: F64                       # (len(lin_q),) limits of lin_q entries
    hi: F64
    active_q: NDArray[np.bool_]   # (dof,) entries the solver may change
    plan: Plan                    # the FK program of ``links``
    slo: F64                      # (len(lin_q),) where restarts are drawn (finite)
    shi: F64
    mimic_chk: tuple[tuple[int, float, float, float, float], ...]
    # ^ (q index of the source, multiplier, offset, lower, upper) per limited mimic joint
    wrap_c: NDArray[np.int64]     # positions in lin_q of the wrap_q entries
    turn_c: NDArray[np.int64]     # positions in lin_q of angles with a range >= 2 pi
    turn_m: NDArray[np.bool_]     # (len(lin_q),) the same as a mask
    chain: Chain | None           # the compiled serial chain, when the problem is one


def _ancestors_joints(t: KinematicTree, link: int) -> list[int]:
    return t.joint_path(link)


def _compile(t: KinematicTree, tips: tuple[int, ...], base: int,
             free: frozenset[int], locked: frozenset[int]) -> _Setup:
    base_path = _ancestors_joints(t, base) if base >= 0 else []
    tip_paths = [_ancestors_joints(t, k) for k in tips]
    # Joints above both the base and a tip move both together: they do not change the
    # tip's pose in the base frame and are left out.
    base_set = set(base_path)

    def relevant(path: list[int]) -> list[int]:
        return [j for j in path if j not in base_set]

    chains = [relevant(p) for p in tip_paths]
    common = set.union(*(set(p) for p in tip_paths)) if tip_paths else set()
    base_chain = [j for j in base_path if j not in common]

    def credited(j: int) -> tuple[int, float] | None:
        """(independent joint, multiplier) whose column joint j's motion goes to."""
        if t.q_index[j] >= 0:
            src, mult = j, 1.0
        else:
            src = int(t.mimic_src[j])
            if src < 0:
                return None
            mult = float(t.mimic_mult[j])
        spec = joint_spec(t.joint_types[src])
        if src in locked or (spec.quaternion is not None and src not in free):
            return None
        return src, mult

    moving: list[int] = []  # independent joints solved, in joint order
    for j in sorted({j for c in chains + [base_chain] for j in c}):
        spec = joint_spec(t.joint_types[j])
        if not spec.moves(t.axis[j]):
            continue
        got = credited(j)
        if got is not None and got[0] not in moving:
            moving.append(got[0])
    moving.sort(key=lambda j: int(t.v_index[j]))
    col0: dict[int, int] = {}
    nc = 0
    lin_cols: list[int] = []
    lin_q: list[int] = []
    quats: list[tuple[int, int]] = []
    wrap_q: list[int] = []
    active_q = np.zeros(t.dof, dtype=bool)
    for j in moving:
        spec = joint_spec(t.joint_types[j])
        col0[j] = nc
        qi = int(t.q_index[j])
        active_q[qi:qi + spec.nq] = True
        qa = spec.quaternion
        for c in range(spec.nv):
            if qa is not None and c >= qa:
                continue
            lin_cols.append(nc + c)
            lin_q.append(qi + c)
            if spec.units[c] == "rad" and not (math.isfinite(float(t.lower[qi + c]))
                                               and math.isfinite(float(t.upper[qi + c]))):
                wrap_q.append(qi + c)
        if qa is not None:
            quats.append((nc + qa, qi + qa))
        nc += spec.nv

    slots: dict[int, int] = {}

    def slot(link: int) -> int:
        if link not in slots:
            slots[link] = len(slots)
        return slots[link]

    def frame(chain: list[int], tip: int) -> _Frame:
        rows: list[tuple[int, int, F64, F64, F64, bool, int, float]] = []
        for j in chain:
            spec = joint_spec(t.joint_types[j])
            if not spec.moves(t.axis[j]):
                continue
            got = credited(j)
            if got is None:
                continue
            src, mult = got
            S = spec.motion_subspace(t.axis[j])
            comp = spec.kind is JointKind.COMPOUND
            child = slot(int(t.joint_child[j]))
            # The root's pose from FK is the identity, so it needs no special case.
            pslot = slot(int(t.joint_parent[j])) if comp else -1
            for c in range(S.shape[1]):
                rows.append((child, pslot, t.X_PJ[j][:3, :3].copy(), S[3:, c].copy(),
                             S[:3, c].copy(), comp, col0[src] + c, mult))
        n = len(rows)
        select = np.zeros((n, nc))
        for r, row in enumerate(rows):
            select[r, row[6]] += row[7]
        return _Frame(
            tip_slot=slot(tip),
            slot=np.array([r[0] for r in rows], dtype=np.int64),
            parent_slot=np.array([r[1] for r in rows], dtype=np.int64),
            R_PJ=np.array([r[2] for r in rows]).reshape(n, 3, 3),
            ang=np.array([r[3] for r in rows]).reshape(n, 3),
            lin=np.array([r[4] for r in rows]).reshape(n, 3),
            compound=np.array([r[5] for r in rows], dtype=bool),
            select=select)

    frames = tuple(frame(c, k) for c, k in zip(chains, tips, strict=False))
    base_frame = None
    if base >= 0:
        bf = frame(base_chain, base)
        base_frame = bf if len(bf.slot) else None
        base_slot = bf.tip_slot
    else:
        base_slot = -1
    links = tuple(t.link_names[k] for k, _ in sorted(slots.items(), key=lambda kv: kv[1]))
    lq = np.array(lin_q, dtype=np.int64)
    lo, hi, slo, shi, wrap, chk = _bounds(t, lq, set(wrap_q))
    turn = _full_turns(t, lq, lo, hi, set(wrap))
    chain = None
    if len(tips) == 1 and base_frame is None and not quats:
        chain = _chain_of(t, tips[0], base, col0, credited, nc)
    return _Setup(tree=t, links=links, frames=frames, base=base_frame, base_slot=base_slot,
                  nc=nc, lin_cols=np.array(lin_cols, dtype=np.int64), lin_q=lq,
                  quats=tuple(quats), wrap_q=np.array(wrap, dtype=np.int64),
                  lo=lo, hi=hi, active_q=active_q,
                  plan=get_plan(t, tuple(t.link_index(n) for n in links)),
                  slo=slo, shi=shi, mimic_chk=chk,
                  wrap_c=np.array([lin_q.index(qi) for qi in wrap], dtype=np.int64),
                  turn_c=turn, turn_m=np.isin(np.arange(len(lin_q)), turn),
                  chain=chain)


def _chain_of(t: KinematicTree, tip: int, base: int,
              col0: dict[int, int], credited: Any, nc: int) -> Chain | None:
    """The problem as a serial chain (`urdfkit.ik._chain`), when the base is the root or
    an ancestor of the tip and only revolute and prismatic joints move the tip."""
    tip_path = t.joint_path(tip)
    base_path = t.joint_path(base) if base >= 0 else []
    if tip_path[:len(base_path)] != base_path:
        return None
    drive: dict[int, tuple[int, float, float]] = {}
    for j in tip_path[len(base_path):]:
        got = credited(j)
        if got is None:
            continue
        src, mult = got
        source_spec = joint_spec(t.joint_types[src])
        if src not in col0 or source_spec.nv != 1:  # one coordinate drives the joint
            return None
        off = float(t.mimic_off[j]) if t.q_index[j] < 0 else 0.0
        drive[j] = (col0[src], mult, off)
    return compile_chain(t, tip_path[len(base_path):], np.eye(4), drive, nc)


def _bounds(t: KinematicTree, lq: NDArray[np.int64], wrap: set[int]
            ) -> tuple[F64, F64, F64, F64, list[int], tuple[tuple[int, float, float, float,
                                                                    float], ...]]:
    """Limits of the solved entries ``lq`` with the mimic joints' own limits mapped back
    onto their sources, where restarts are drawn, the entries still wrapped, and the
    mimic limits to check at the end.

    A mimic joint's value is m = mult * x + off, so lo_m <= m <= hi_m bounds x by
    (lo_m - off) / mult and (hi_m - off) / mult, swapped when mult < 0 (nothing when
    mult == 0).  A continuous source that gets a finite range this way is no longer
    wrapped; it keeps [-pi, pi] within that range when they overlap."""
    lo = np.asarray(t.lower, dtype=np.float64)[lq].copy()
    hi = np.asarray(t.upper, dtype=np.float64)[lq].copy()
    slo, shi = (b[lq].copy() for b in _sampling_bounds(t))
    where = {int(qi): k for k, qi in enumerate(lq)}
    chk: list[tuple[int, float, float, float, float]] = []
    narrowed: set[int] = set()
    for j in range(len(t.joint_names)):
        src = int(t.mimic_src[j])
        if t.q_index[j] >= 0 or src < 0 or not joint_spec(t.joint_types[j]).limited:
            continue  # not a mimic joint, or one whose <limit> bounds no single coordinate
        mlo, mhi = (v[0] for v in _limits(t.robot.joint(t.joint_names[j])))
        if not (math.isfinite(mlo) or math.isfinite(mhi)):
            continue
        mult, off, qi = float(t.mimic_mult[j]), float(t.mimic_off[j]), int(t.q_index[src])
        chk.append((qi, mult, off, mlo, mhi))
        k = where.get(qi)
        if k is None or mult == 0.0:
            continue
        a = _inward((mlo - off) / mult, mult, off, mlo, mhi)
        b = _inward((mhi - off) / mult, mult, off, mlo, mhi)
        a, b = (a, b) if mult > 0.0 else (b, a)
        lo[k] = max(lo[k], a)
        hi[k] = min(hi[k], b)
        narrowed.add(k)
    keep_wrap = []
    for qi in sorted(wrap):
        k = where[qi]
        if k not in narrowed:
            keep_wrap.append(qi)
        elif max(lo[k], -math.pi) <= min(hi[k], math.pi):
            lo[k], hi[k] = max(lo[k], -math.pi), min(hi[k], math.pi)
    slo = np.clip(slo, lo, hi)
    shi = np.clip(shi, lo, hi)
    return lo, hi, slo, shi, keep_wrap, tuple(chk)


def _full_turns(t: KinematicTree, lq: NDArray[np.int64], lo: F64, hi: F64,
                wrap: set[int]) -> NDArray[np.int64]:
    """Positions in ``lq`` of the limited angles whose range spans a full turn or more
    and that no mimic joint follows: any value of such a joint has an equivalent
    (the same pose) inside its limits, so a step past a limit is moved by whole turns
    instead of being clipped (UR arms: +-2 pi)."""
    followed = {int(t.q_index[int(t.mimic_src[j])]) for j in range(len(t.joint_names))
                if t.q_index[j] < 0 and t.mimic_src[j] >= 0}
    out: list[int] = []
    for k, qi in enumerate(lq.tolist()):
        j = next(j for j in range(len(t.joint_names))
                 if t.q_index[j] >= 0 and int(t.q_index[j]) <= qi
                 < int(t.q_index[j]) + joint_spec(t.joint_types[j]).nq)
        spec = joint_spec(t.joint_types[j])
        if (spec.kind is JointKind.ROTATION and qi not in wrap and qi not in followed
                and hi[k] - lo[k] >= 2.0 * math.pi):
            out.append(k)
    return np.array(out, dtype=np.int64)


def _into_range(v: F64, lo: F64, hi: F64) -> F64:
    """Angles ``v`` moved by whole turns into [lo, hi] (a range of a full turn or more)
    when they are outside it."""
    two_pi = 2.0 * math.pi
    v = np.where(v > hi, v - two_pi * np.ceil((v - hi) / two_pi), v)
    out: F64 = np.where(v < lo, v + two_pi * np.ceil((lo - v) / two_pi), v)
    return out


def _inward(x: float, mult: float, off: float, mlo: float, mhi: float) -> float:
    """``x`` moved by ulps, if rounding put ``mult * x + off`` just outside [mlo, mhi]."""
    if not math.isfinite(x):
        return x
    for _ in range(8):
        m = mult * x + off
        if m < mlo:
            x = math.nextafter(x, math.inf if mult > 0.0 else -math.inf)
        elif m > mhi:
            x = math.nextafter(x, -math.inf if mult > 0.0 else math.inf)
        else:
            break
    return x


def _frame_jacobian(f: _Frame, X: F64) -> F64:
    """Jacobian (n, 6, nc) of frame ``f``'s origin, world frame, from slot poses X
    (n, L, 4, 4).  Computed component-wise over (columns, n) vectors."""
    n = X.shape[0]
    if len(f.slot) == 0:
        return np.zeros((n, 6, f.select.shape[1]))
    Xs = np.moveaxis(X, 0, -1)                               # (L, 4, 4, n) view
    Rj = Xs[f.slot, :3, :3]                                  # (R, 3, 3, n)
    if f.compound.any():
        # Compound joints: their subspace is in the joint frame (parent pose @ origin).
        c = np.nonzero(f.compound)[0]
        Rp = Xs[f.parent_slot[c], :3, :3]
        Rj[c] = np.einsum("rikn,rkj->rijn", Rp, f.R_PJ[c])
    w = (Rj * f.ang[:, None, :, None]).sum(axis=2)           # (R, 3, n)
    v = (Rj * f.lin[:, None, :, None]).sum(axis=2)
    r = Xs[f.tip_slot, None, :3, 3] - Xs[f.slot, :3, 3]      # (R, 3, n)
    C = np.empty((6,) + w.shape[::2])                        # (6, R, n)
    C[0] = v[:, 0] + w[:, 1] * r[:, 2] - w[:, 2] * r[:, 1]
    C[1] = v[:, 1] + w[:, 2] * r[:, 0] - w[:, 0] * r[:, 2]
    C[2] = v[:, 2] + w[:, 0] * r[:, 1] - w[:, 1] * r[:, 0]
    C[3:] = np.moveaxis(w, 1, 0)
    J: F64 = np.tensordot(C, f.select, axes=([1], [0])).transpose(1, 0, 2)
    return J


@dataclass(frozen=True, slots=True)
class _Eval:
    e: F64          # (n, m) residual in the base frame, unweighted
    J: F64          # (n, m, nc)
    pos: F64        # (n,) max position error (m)
    rot: F64        # (n,) max rotation error (rad)


def _evaluate(s: _Setup, q: F64, T: F64, pose: bool, want_j: bool = True) -> _Eval:
    """Residuals, Jacobians and errors for configurations q (n, dof), targets T
    (n, k, 4, 4) (position mode: only the translations are used)."""
    X = fk_links(s.tree, q, s.links)                         # (n, L, 4, 4)
    n = q.shape[0]
    if s.base_slot >= 0:
        XB = X[:, s.base_slot]
        RBt = np.swapaxes(XB[:, :3, :3], -1, -2)
        pB = XB[:, :3, 3]
    else:
        RBt = None
        pB = None
    JB = _frame_jacobian(s.base, X) if (want_j and s.base is not None) else None
    es: list[F64] = []
    Js: list[F64] = []
    pos = np.zeros(n)
    rot = np.zeros(n)
    for k, f in enumerate(s.frames):
        Xt = X[:, f.tip_slot]
        p = Xt[:, :3, 3]
        R = Xt[:, :3, :3]
        if RBt is not None:
            assert pB is not None
            p = np.einsum("nij,nj->ni", RBt, p - pB)
            R = RBt @ R
        ep = T[:, k, :3, 3] - p
        rv, ang = _log_batch(T[:, k, :3, :3] @ np.swapaxes(R, -1, -2))
        pos = np.maximum(pos, np.sqrt(np.einsum("ni,ni->n", ep, ep)))
        rot = np.maximum(rot, ang)
        if pose:
            es.append(np.concatenate([ep, rv], axis=-1))
        else:
            es.append(ep)
        if want_j:
            J = _frame_jacobian(f, X)
            if JB is not None:
                assert pB is not None
                rr = Xt[:, :3, 3] - pB
                lin = J[:, :3] - JB[:, :3] + np.cross(rr[:, :, None], JB[:, 3:], axis=1)
                J = np.concatenate([lin, J[:, 3:] - JB[:, 3:]], axis=1)
            if RBt is not None:
                J = np.concatenate([RBt @ J[:, :3], RBt @ J[:, 3:]], axis=1)
            Js.append(J if pose else J[:, :3])
    e = np.concatenate(es, axis=-1)
    Jall = np.concatenate(Js, axis=1) if want_j else np.zeros((n, 0, s.nc))
    return _Eval(e=e, J=Jall, pos=pos, rot=rot)


def _step(s: _Setup, q: F64, ev: _Eval, w: F64, lam: F64) -> F64:
    """The damped least-squares step from q (n, dof): a new configuration (n, dof)."""
    Jw = ev.J * w[None, :, None]
    ew = ev.e * w[None, :]
    _n, m, nc = Jw.shape
    small = m <= nc
    dv = _Step(Jw, ew, lam).solve(small)
    if len(s.lin_q):
        # Joints on a limit that the step pushes further out are held for this step.
        qv = q[:, s.lin_q]
        d = dv[:, s.lin_cols]
        tol = 1e-12
        blocked = (((qv <= s.lo + tol) & (d < 0.0)) | ((qv >= s.hi - tol) & (d > 0.0)))
        blocked &= ~s.turn_m
        rows = np.nonzero(blocked.any(axis=1))[0]
        if len(rows):
            Jb = Jw[rows].copy()
            colmask = np.zeros((len(rows), nc), dtype=bool)
            colmask[:, s.lin_cols] = blocked[rows]
            Jb[np.broadcast_to(colmask[:, None, :], Jb.shape)] = 0.0
            sub = _Step(Jb, ew[rows], lam[rows])
            dv[rows] = sub.solve(small)
    out: F64 = q.copy()
    if len(s.lin_q):
        v = q[:, s.lin_q] + dv[:, s.lin_cols]
        if len(s.turn_c):
            tc = s.turn_c
            v[:, tc] = _into_range(v[:, tc], s.lo[tc], s.hi[tc])
        out[:, s.lin_q] = np.clip(v, s.lo, s.hi)
    for c, qi in s.quats:
        out[:, qi:qi + 4] = _quat_exp_mul(dv[:, c:c + 3], q[:, qi:qi + 4])
    if len(s.wrap_q):
        out[:, s.wrap_q] = _wrap(out[:, s.wrap_q])
    return out


@dataclass(frozen=True, slots=True)
class _Step:
    J: F64
    e: F64
    lam: F64

    def solve(self, small: bool) -> F64:
        J, e, lam = self.J, self.e, self.lam
        _n, m, nc = J.shape
        Jt = np.swapaxes(J, 1, 2)
        if small:
            A = J @ Jt
            A[:, np.arange(m), np.arange(m)] += lam[:, None]
            out: F64 = np.einsum("nij,nj->ni", Jt, _spd_solve(A, e))
            return out
        A = Jt @ J
        A[:, np.arange(nc), np.arange(nc)] += lam[:, None]
        return _spd_solve(A, np.einsum("nij,nj->ni", Jt, e))


#: Up to this size the batched solves use the column-wise Cholesky below; larger
#: systems go to LAPACK.
_SOA_MAX = 8


def _spd_solve(A: F64, b: F64) -> F64:
    """x with A x = b for symmetric positive definite A (n, m, m), b (n, m).

    For small m a Cholesky factorization written over (n,) vectors, entry by entry:
    numpy's batched solve pays a per-matrix overhead that dominates 6 x 6 systems."""
    n, m, _ = A.shape
    if m > _SOA_MAX or n < 16:
        res: F64 = np.asarray(np.linalg.solve(A, b[..., None])[..., 0], dtype=np.float64)
        return res
    a = [[np.ascontiguousarray(A[:, i, j]) for j in range(i + 1)] for i in range(m)]
    L: list[list[F64]] = [[] for _ in range(m)]
    inv_d: list[F64] = []
    for i in range(m):
        for j in range(i + 1):
            acc = a[i][j].copy()
            for k in range(j):
                acc -= L[i][k] * L[j][k]
            if i == j:
                d = np.sqrt(np.maximum(acc, 1e-300))
                L[i].append(d)
                inv_d.append(1.0 / d)
            else:
                L[i].append(acc * inv_d[j])
    y: list[F64] = []
    for i in range(m):
        acc = b[:, i].copy()
        for k in range(i):
            acc -= L[i][k] * y[k]
        y.append(acc * inv_d[i])
    x: list[F64] = [np.empty(0)] * m
    for i in reversed(range(m)):
        acc = y[i].copy()
        for k in range(i + 1, m):
            acc -= L[k][i] * x[k]
        x[i] = acc * inv_d[i]
    out: F64 = np.stack(x, axis=-1)
    return out


def _wrap(a: F64) -> F64:
    """Angles wrapped to [-pi, pi)."""
    out: F64 = np.remainder(a + math.pi, 2.0 * math.pi) - math.pi
    return out


# -- arguments ---------------------------------------------------------------------------

def _as_poses(name: str, value: ArrayLike, pose: bool) -> F64:
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise BadArgumentTypeError(f"target for {name!r} is not an array of numbers",
                                   code=BAD_ARGUMENT_TYPE) from None
    if pose or a.shape[-2:] == (4, 4):
        if a.ndim < 2 or a.shape[-2:] != (4, 4):
            want = "(..., 4, 4) poses" if pose else "(..., 3) positions or (..., 4, 4) poses"
            raise BadArgumentError(f"target for {name!r} has shape {a.shape}, expected "
                                   f"{want} (metres)", code=BAD_POSE)
        rows = a.tolist() if a.ndim == 2 else None
        finite = (all(map(math.isfinite, rows[0] + rows[1] + rows[2] + rows[3]))
                  if rows is not None else np.all(np.isfinite(a)))
        if not finite:
            raise BadArgumentError(f"target for {name!r} holds NaN or infinite values",
                                   code=BAD_POSE)
        R = a[..., :3, :3]
        if rows is not None:
            # One pose: the same checks on floats (numpy's per-call cost dominates).
            (r00, r01, r02, _), (r10, r11, r12, _), (r20, r21, r22, _), _ = rows
            dev = max(abs(r00 * r00 + r01 * r01 + r02 * r02 - 1.0),
                      abs(r10 * r10 + r11 * r11 + r12 * r12 - 1.0),
                      abs(r20 * r20 + r21 * r21 + r22 * r22 - 1.0),
                      abs(r00 * r10 + r01 * r11 + r02 * r12),
                      abs(r00 * r20 + r01 * r21 + r02 * r22),
                      abs(r10 * r20 + r11 * r21 + r12 * r22))
            det = (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
                   + r02 * (r10 * r21 - r11 * r20))
        else:
            dev = np.abs(R @ np.swapaxes(R, -1, -2) - np.eye(3)).max(initial=0.0)
            det = np.linalg.det(R) if R.size else np.ones(())
        if pose and (dev > 1e-6 or np.any(det < 0.0)):
            raise BadArgumentError(f"target for {name!r} is not a rigid transform: its "
                                   f"rotation part is off orthonormal by {dev:.2g} "
                                   "(expected R R^T = I, det R = 1)", code=BAD_POSE)
        return a
    if a.ndim < 1 or a.shape[-1] != 3:
        raise BadArgumentError(f"target for {name!r} has shape {a.shape}, expected (..., 3) "
                               "positions or (..., 4, 4) poses (metres)", code=BAD_POSE)
    if not np.all(np.isfinite(a)):
        raise BadArgumentError(f"target for {name!r} holds NaN or infinite values",
                               code=BAD_POSE)
    T: F64 = np.broadcast_to(np.eye(4), a.shape[:-1] + (4, 4)).copy()
    T[..., :3, 3] = a
    return T


def _positive(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise BadArgumentTypeError(f"{name} must be a number, got {value!r}",
                                   code=BAD_ARGUMENT_TYPE) from None
    if not (v > 0.0 and math.isfinite(v)):
        raise BadArgumentError(f"{name} must be a positive finite number, got {value!r}",
                               code=BAD_ARGUMENT)
    return v


def _count(name: str, value: int, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise BadArgumentTypeError(f"{name} must be an integer, got {value!r}",
                                   code=BAD_ARGUMENT_TYPE)
    if value < least:
        raise BadArgumentError(f"{name} must be >= {least}, got {value}", code=BAD_ARGUMENT)
    return int(value)


def _joints(t: KinematicTree, names: Sequence[str] | str | None, what: str) -> frozenset[int]:
    if names is None:
        return frozenset()
    if isinstance(names, str):
        names = (names,)
    out: set[int] = set()
    for n in names:
        j = t.joint_index(n)
        if t.q_index[j] < 0:
            raise BadArgumentError(f"{what}: joint {n!r} takes no value in q (fixed or mimic); "
                                   f"q holds: {', '.join(t.joint_order)}", code=CONFIG_JOINT)
        out.add(j)
    return frozenset(out)


# -- the solver --------------------------------------------------------------------------

def ik(tree: TreeLike, target: Target | None = None, link: str | None = None, *,
       targets: Mapping[str, ArrayLike] | None = None, q0: Any = None,
       mode: Literal["pose", "position"] = "pose",
       weights: float | Mapping[str, float] | None = None,
       tol_pos: float = 1e-6, tol_rot: float = 1e-6, max_iter: int = 30,
       restarts: int = 50, seed: int | np.random.Generator | None = None,
       base: str | None = None, free: Sequence[str] | str | None = None,
       locked: Sequence[str] | str | None = None, analytic: bool | None = None) -> IKResult:
    """Solve inverse kinematics for one target or a batch of targets.

    Args:
        tree: The kinematic tree (or a robot).
        target: The pose of ``link``: (4, 4) or a batch (..., 4, 4), in the frame of
            ``base`` (metres); in position mode also (3,) or (..., 3).
        link: The link whose origin should reach ``target``.
        targets: Instead of ``target``/``link``: ``{link: pose(s)}``, one task per link
            (trees: both feet, both hands), all with the same batch shape.
        q0: Starting configuration(s), (dof,) or (..., dof) (or a mapping, see
            [`as_configuration`][urdfkit.kinematics.forward.as_configuration]); None:
            the neutral configuration.  Joints the solver does not move keep their q0
            values.
        mode: ``"pose"`` (position and orientation) or ``"position"`` (orientation free).
        weights: A weight per task (a float for one task, ``{link: weight}`` for
            several): how much its residual counts in the step when tasks conflict.
        tol_pos: Position tolerance (m) every task must meet for success.
        tol_rot: Rotation tolerance (rad), pose mode only.
        max_iter: FK evaluations per attempt before a restart.
        restarts: Random restarts (inside the limits) allowed per problem.
        seed: Seed or Generator for the restarts (reproducible results).
        base: The link whose frame targets are given in (None: the root).  Only joints
            that move a tip relative to the base are solved.
        free: Floating joints to solve too (by default a floating base is held at q0).
        locked: Joints to hold at their q0 values.
        analytic: Start from the closed-form solution ([`analytic`][urdfkit.ik.analytic])
            nearest q0 where the chain has one: True requires it (NotAnalytic if the
            chain has no closed form), False never uses it, None (default) uses it
            when q0 is None, for one pose target with nothing locked or free.  A
            target with no analytic solution in the limits starts from q0.

    Returns:
        An [`IKResult`][urdfkit.ik.IKResult]: scalars for one target, arrays with the
        targets' batch shape for many.

    Raises:
        BadArgumentError: A malformed target or option, an unknown link or joint.
    """
    t = tree if isinstance(tree, KinematicTree) else _as_tree(tree)
    if mode not in ("pose", "position"):
        raise BadArgumentError(f"mode must be 'pose' or 'position', got {mode!r}",
                               code=BAD_ARGUMENT)
    pose = mode == "pose"
    if targets is None:
        if target is None or link is None:
            raise BadArgumentError("give target and link, or targets={link: pose}",
                                   code=BAD_ARGUMENT)
        if isinstance(target, Mapping):
            raise BadArgumentTypeError("a mapping of targets goes in targets=, not target=",
                                       code=BAD_ARGUMENT_TYPE)
        tasks: dict[str, ArrayLike] = {link: target}
    else:
        if target is not None or link is not None:
            raise BadArgumentError("give either target and link, or targets, not both",
                                   code=BAD_ARGUMENT)
        if not isinstance(targets, Mapping) or not targets:
            raise BadArgumentError("targets must be a non-empty mapping {link: pose}",
                                   code=BAD_ARGUMENT)
        tasks = dict(targets)
    poses = {name: _as_poses(name, v, pose) for name, v in tasks.items()}
    shapes = {p.shape[:-2] for p in poses.values()}
    if len(shapes) != 1:
        raise BadArgumentError(f"targets have different batch shapes {sorted(shapes)}",
                               code=BAD_POSE)
    batch = shapes.pop()
    tips = tuple(t.link_index(name) for name in poses)
    base_i = -1 if base is None or base == t.root else t.link_index(base)
    tol_p = _positive("tol_pos", tol_pos)
    tol_r = _positive("tol_rot", tol_rot)
    iters = _count("max_iter", max_iter, 1)
    n_restarts = _count("restarts", restarts, 0)
    if weights is None:
        wt = {name: 1.0 for name in poses}
    elif isinstance(weights, Mapping):
        for name in weights:
            if name not in poses:
                raise BadArgumentError(f"weights names {name!r}, which is not a task "
                                       f"({', '.join(poses)})", code=BAD_ARGUMENT)
        wt = {name: _positive(f"weight of {name!r}", weights.get(name, 1.0)) for name in poses}
    else:
        if len(poses) != 1:
            raise BadArgumentError("with several targets give weights={link: weight}",
                                   code=BAD_ARGUMENT)
        wt = {name: _positive("weights", weights) for name in poses}
    rows = 6 if pose else 3
    w = (np.full(rows, wt[link]) if len(poses) == 1 and link is not None else
         np.repeat(np.array([wt[name] for name in poses]), rows))

    free_j = _joints(t, free, "free")
    for j in free_j:
        if joint_spec(t.joint_types[j]).quaternion is None:
            raise BadArgumentError(f"free: joint {t.joint_names[j]!r} is not a floating "
                                   "joint (other joints are solved unless locked)",
                                   code=BAD_ARGUMENT)
    key = ("ik-setup", tips, base_i, free_j, _joints(t, locked, "locked"))
    setup: _Setup | None = t._cache.get(key)
    if setup is None:
        setup = t._cache[key] = _compile(t, tips, base_i, free_j, key[4])

    N = math.prod(batch) if batch else 1
    T = (next(iter(poses.values())).reshape(N, 1, 4, 4) if len(poses) == 1 else
         np.stack([poses[name].reshape(N, 4, 4) for name in poses], axis=1))  # (N, k, 4, 4)
    start = as_configuration(t, q0)
    if start.ndim == 1:
        Q0 = start[None].copy() if N == 1 else np.repeat(start[None], N, axis=0)
    else:
        try:
            Q0 = np.broadcast_to(start, batch + (t.dof,)).reshape(N, t.dof).copy()
        except ValueError:
            raise BadArgumentError(f"q0 has shape {start.shape}, which does not fit the "
                                   f"targets' batch shape {batch}", code=BAD_ARGUMENT) from None
    if analytic or (analytic is None and q0 is None):
        if len(poses) != 1 or not pose or free_j or key[4]:
            if analytic:
                raise BadArgumentError("analytic=True needs one pose target (mode='pose') "
                                       "and no locked or free joints", code=BAD_ARGUMENT)
        else:
            Q0 = nearest_start(t, next(iter(poses)), base, T[:, 0], Q0, required=bool(analytic))
    one = _pick(setup, N)
    if one is not _solve_chain_one:   # (which does the same on floats)
        if len(setup.lin_q):
            Q0[:, setup.lin_q] = np.minimum(np.maximum(Q0[:, setup.lin_q], setup.lo),
                                            setup.hi)
        if len(setup.wrap_q):
            Q0[:, setup.wrap_q] = _wrap(Q0[:, setup.wrap_q])
    rng = seed if isinstance(seed, np.random.Generator) else _LazyRng(seed)
    q, ok, perr, rerr, nit, nrs = one(setup, T, Q0, w, pose, tol_p, tol_r, iters,
                                      n_restarts, rng)
    if not batch:
        return IKResult(q=q[0], success=bool(ok[0]), pos_error=float(perr[0]),
                        rot_error=float(rerr[0]), iterations=int(nit[0]),
                        restarts=int(nrs[0]))
    return IKResult(q=q.reshape(batch + (t.dof,)), success=ok.reshape(batch),
                    pos_error=perr.reshape(batch), rot_error=rerr.reshape(batch),
                    iterations=nit.reshape(batch), restarts=nrs.reshape(batch))


#: Up to this many problems on a chain are solved one after another: the vectorized
#: loop's fixed cost per pass is more than a few single solves.
_FEW_ALONE = 12


def _solve_chain_few(s: _Setup, T: F64, Q0: F64, w: F64, pose: bool, tol_p: float,
                     tol_r: float, max_iter: int, restarts: int, rng: Any
                     ) -> tuple[F64, NDArray[np.bool_], F64, F64, NDArray[np.int64],
                                NDArray[np.int64]]:
    """A few chain problems, each by `_solve_chain_one` (the same steps as the batch)."""
    out = [_solve_chain_one(s, T[i:i + 1], Q0[i:i + 1], w, pose, tol_p, tol_r, max_iter,
                            restarts, rng) for i in range(Q0.shape[0])]
    q, ok, perr, rerr, nit, nrs = (np.concatenate(parts) for parts in zip(*out, strict=True))
    return q, ok, perr, rerr, nit, nrs


class _LazyRng:
    """A seed that becomes a numpy Generator when a restart first needs one (making a
    Generator costs more than a whole easy single solve)."""

    __slots__ = ("_gen", "_seed")

    def __init__(self, seed: int | None) -> None:
        self._seed = seed
        self._gen: np.random.Generator | None = None

    def get(self) -> np.random.Generator:
        if self._gen is None:
            self._gen = np.random.default_rng(self._seed)
        return self._gen

    def uniform(self, *args: Any, **kwargs: Any) -> Any:
        return self.get().uniform(*args, **kwargs)


def _gen(rng: Any) -> np.random.Generator:
    g: np.random.Generator = rng.get() if isinstance(rng, _LazyRng) else rng
    return g


def _pick(s: _Setup, N: int) -> Any:
    """The solver for N problems of setup ``s``."""
    if not s.nc:
        return _solve   # nothing can move: q0 is evaluated once
    if s.chain is not None:
        return _solve_chain_one if N == 1 else _solve_chain_few if N <= _FEW_ALONE \
            else _solve_chain
    return _solve_one if N == 1 and s.base is None and not s.quats else _solve


def _as_tree(obj: Any) -> KinematicTree:
    if isinstance(obj, Robot):
        tree: KinematicTree = obj.tree()
        return tree
    raise BadArgumentTypeError(f"expected a KinematicTree or Robot, got {type(obj).__name__}",
                               code=BAD_ARGUMENT_TYPE)


def _first_per_owner(own: NDArray[np.int64], key: F64) -> NDArray[np.int64]:
    """Positions of the entry with the smallest ``key`` for each distinct owner."""
    order = np.lexsort((key, own))
    o = own[order]
    first = np.ones(len(o), dtype=bool)
    first[1:] = o[1:] != o[:-1]
    out: NDArray[np.int64] = order[first]
    return out


def _rank_in_owner(own: NDArray[np.int64]) -> NDArray[np.int64]:
    """For each entry, how many earlier entries have the same owner."""
    order = np.argsort(own, kind="stable")
    o = own[order]
    start = np.r_[0, np.nonzero(o[1:] != o[:-1])[0] + 1]
    counts = np.diff(np.r_[start, len(o)])
    rank_sorted = np.arange(len(o)) - np.repeat(start, counts)
    out = np.empty(len(o), dtype=np.int64)
    out[order] = rank_sorted
    return out


def _solve(s: _Setup, T: F64, Q0: F64, w: F64, pose: bool, tol_p: float, tol_r: float,
           max_iter: int, restarts: int, rng: np.random.Generator
           ) -> tuple[F64, NDArray[np.bool_], F64, F64, NDArray[np.int64], NDArray[np.int64]]:
    N = Q0.shape[0]
    best_q = Q0.copy()
    best_cost = np.full(N, np.inf)
    ok = np.zeros(N, dtype=bool)
    nit = np.zeros(N, dtype=np.int64)
    nrs = np.zeros(N, dtype=np.int64)
    if s.nc == 0:  # nothing can move: evaluate q0 once
        ok, perr, rerr = _finish(s, T, Q0, pose, tol_p, tol_r)
        return Q0, ok, perr, rerr, np.ones(N, dtype=np.int64), nrs

    # The working set: one entry per attempt in progress.  An entry belongs to a
    # problem (``own``); a problem's first attempt starts from q0 and, when it gets
    # stuck, fans out into `_FAN` attempts from random configurations that run side by
    # side (each restart after that replaces one attempt), so the last unsolved
    # problems need few loop iterations.
    own = np.arange(N)
    first = np.ones(N, dtype=bool)
    q = Q0.copy()                      # each entry's accepted configuration
    cost = np.full(N, np.inf)
    lam = np.full(N, _LAMBDA0)
    att = np.zeros(N, dtype=np.int64)  # evaluations in this attempt
    ref = np.full(N, np.inf)           # the cost at the last progress check
    ev: _Eval | None = None
    trial = Q0.copy()                  # what to evaluate next
    while len(own):
        ev_t = _evaluate(s, trial, T[own], pose)
        c_t = np.sum((ev_t.e * w) ** 2, axis=-1)
        np.add.at(nit, own, 1)
        att += 1
        keep = c_t < cost
        q = np.where(keep[:, None], trial, q)
        cost = np.where(keep, c_t, cost)
        if ev is None:
            ev = ev_t
        else:
            for name in ("e", "J", "pos", "rot"):
                getattr(ev, name)[keep] = getattr(ev_t, name)[keep]
        # An attempt's first evaluation is no step: its damping stays.
        lam = np.where(att == 1, lam,
                       np.where(keep, np.maximum(lam * _SHRINK, _LAMBDA_MIN), lam * _GROW))
        better = np.nonzero(cost < best_cost[own])[0]
        if len(better):
            sel = better[_first_per_owner(own[better], cost[better])]
            best_q[own[sel]] = q[sel]
            best_cost[own[sel]] = cost[sel]
        conv = (ev.pos <= tol_p) & ((ev.rot <= tol_r) if pose else True)
        if conv.any():
            ci = np.nonzero(conv)[0]
            sel = ci[_first_per_owner(own[ci], cost[ci])]
            best_q[own[sel]] = q[sel]
            best_cost[own[sel]] = -1.0
            ok[own[sel]] = True
        done = ok[own]
        # An attempt with no restart left to give way to is not stopped for slow
        # progress: it runs until its damping explodes or max_iter.
        check = (att % _STALL_EVERY == 0) & (nrs[own] < restarts)
        slow = check & (cost > _STALL_RATIO * ref)
        ref = np.where(check, cost, ref)
        stuck = ~done & ((lam > _LAMBDA_MAX) | (att >= max_iter) | slow)
        budget = restarts - nrs[own]
        cand = stuck & (budget > 0)
        # A stuck first attempt fans out; so does any stuck attempt once few are left
        # (then the loop's cost is its fixed overhead).  One fan per problem at a time;
        # the problem's other stuck attempts stop.
        fan = cand & (first | (len(own) <= _FEW))
        if fan.any():
            fi = np.nonzero(fan)[0]
            fan[fi[_rank_in_owner(own[fi]) > 0]] = False
        fanned = np.zeros(N, dtype=bool)
        fanned[own[fan]] = True
        again = cand & ~fan & ~fanned[own]
        if again.any():
            # Several attempts of one problem may stop at once: only as many restart
            # as its budget allows.
            ai = np.nonzero(again)[0]
            again[ai[_rank_in_owner(own[ai]) >= budget[ai]]] = False
        stay = ~done & ~(stuck & ~fan & ~again)
        nxt = _step(s, q, ev, w, lam)
        # Restarts: replace a stuck attempt by one from a random configuration ...
        if again.any():
            ri = np.nonzero(again)[0]
            nxt[ri] = _random_starts(s, Q0[own[ri]], rng, nrs[own[ri]])
            cost[ri] = np.inf
            ref[ri] = np.inf
            lam[ri] = _LAMBDA0
            att[ri] = 0
            np.add.at(nrs, own[ri], 1)
        keep_idx = np.nonzero(stay)[0]
        parts = [keep_idx]
        # ... and a stuck first attempt by up to _FAN of them.
        extra = np.zeros(0, dtype=np.int64)
        if fan.any():
            fi = np.nonzero(fan)[0]
            # Few problems left: the loop's cost is its fixed overhead, so run more
            # attempts side by side.
            fan_width = _FAN if len(own) > _FEW else _FAN_FEW
            width = np.minimum(fan_width, budget[fi])
            rep = np.repeat(fi, width - 1)
            extra = rep
            nxt[fi] = _random_starts(s, Q0[own[fi]], rng, nrs[own[fi]])
            cost[fi] = np.inf
            ref[fi] = np.inf
            lam[fi] = _LAMBDA0
            att[fi] = 0
            first[fi] = False
            np.add.at(nrs, own[fi], width)
            parts.append(rep)
        sel_all = np.concatenate(parts)
        own, q, cost, lam, att, first, ref = (own[sel_all], q[sel_all], cost[sel_all],
                                              lam[sel_all], att[sel_all], first[sel_all],
                                              ref[sel_all])
        trial = nxt[sel_all]
        if len(extra):
            # The copies need their own random starts.
            trial[len(keep_idx):] = _random_starts(s, Q0[own[len(keep_idx):]], rng,
                                                   nrs[own[len(keep_idx):]])
        ev = _Eval(e=ev.e[sel_all], J=ev.J[sel_all], pos=ev.pos[sel_all],
                   rot=ev.rot[sel_all])

    ok, perr, rerr = _finish(s, T, best_q, pose, tol_p, tol_r)
    return best_q, ok, perr, rerr, nit, nrs


# -- serial chains: the same algorithm on the compiled chain ------------------------------

def _eval_chain(ch: Chain, x: F64, TR: F64, Tp: F64, pose: bool
                ) -> tuple[F64, F64, F64, F64]:
    """Residual (m, n), Jacobian (m, nc, n), position and rotation errors (n,) at solved
    coordinates x (nc, n), targets TR (3, 3, n), Tp (3, n); batch axis last."""
    Rc, p, J = pose_jacobian(ch, x, pose)
    ep = Tp - p
    pos = np.sqrt(np.einsum("in,in->n", ep, ep))
    if not pose:
        return ep, J, pos, np.zeros(x.shape[1])
    rv, ang, M = rotation_residual(TR, Rc)
    far = np.nonzero(ang > 3.0)[0]
    if len(far):
        rv[:, far] = rotation_log(np.moveaxis(M[:, :, far], -1, 0)).T
        ang[far] = np.sqrt(np.einsum("in,in->n", rv[:, far], rv[:, far]))
    return np.concatenate([ep, rv]), J, pos, ang


def _step_chain(s: _Setup, x: F64, e: F64, J: F64, w: F64 | None, lam: F64) -> F64:
    """`_step` on the compiled chain, batch axis last: x (nc, n) -> the trial (nc, n)."""
    if w is not None:
        J = J * w[:, None, None]
        e = e * w[:, None]
    lo, hi = s.lo[:, None], s.hi[:, None]
    tol = 1e-12
    at_lo = x <= lo + tol
    at_hi = x >= hi - tol
    if len(s.turn_c):
        # A full turn's range is never a wall: those joints are not held.
        at_lo[s.turn_c] = False
        at_hi[s.turn_c] = False
    # Joints on a limit that the step pushes further out are held for this step.  Which
    # ones is first guessed from the gradient J^T e (the step's direction for large
    # damping), so that usually one solve suffices; a joint the solved step still
    # pushes out is added and that problem solved again.
    held = np.zeros(x.shape, dtype=bool)
    cand = np.nonzero((at_lo | at_hi).any(axis=0))[0]
    if 4 * len(cand) > x.shape[1]:
        g = np.einsum("ikn,in->kn", J, e)
        held = (at_lo & (g < 0.0)) | (at_hi & (g > 0.0))
    elif len(cand):
        g = np.einsum("ikn,in->kn", J[:, :, cand], e[:, cand])
        held[:, cand] = (at_lo[:, cand] & (g < 0.0)) | (at_hi[:, cand] & (g > 0.0))
    hr = np.nonzero(held.any(axis=0))[0]
    Js = J
    if 2 * len(hr) > x.shape[1]:
        Js = J * ~held[None]
    elif len(hr):
        Js = J.copy()
        Js[:, :, hr] *= ~held[None, :, hr]
    dv = damped_step(Js, e, lam)
    more = ((at_lo & (dv < 0.0)) | (at_hi & (dv > 0.0))) & ~held
    rows = np.nonzero(more.any(axis=0))[0]
    if len(rows):
        Jb = J[:, :, rows] * ~(held[None, :, rows] | more[None, :, rows])
        dv[:, rows] = damped_step(Jb, e[:, rows], lam[rows])
    out: F64 = x + dv
    if len(s.turn_c):
        tc = s.turn_c
        out[tc] = _into_range(out[tc], lo[tc], hi[tc])
    np.maximum(out, lo, out=out)
    np.minimum(out, hi, out=out)
    if len(s.wrap_q):
        wc = s.wrap_c
        out[wc] = _wrap(out[wc])
    return out


def _solve_chain(s: _Setup, T: F64, Q0: F64, w: F64, pose: bool, tol_p: float, tol_r: float,
                 max_iter: int, restarts: int, rng: np.random.Generator
                 ) -> tuple[F64, NDArray[np.bool_], F64, F64, NDArray[np.int64],
                            NDArray[np.int64]]:
    """`_solve` on a compiled serial chain: the same attempts, damping, stall test, fans
    and restarts, with every array laid out batch axis last."""
    ch = s.chain
    assert ch is not None
    N = Q0.shape[0]
    lq = s.lin_q
    nc = len(lq)
    TR_all = np.ascontiguousarray(T[:, 0, :3, :3].transpose(1, 2, 0))
    Tp_all = np.ascontiguousarray(T[:, 0, :3, 3].T)
    ww = None if np.all(w == 1.0) else w
    X0 = np.ascontiguousarray(Q0[:, lq].T)            # (nc, N)
    best_x = X0.copy()
    best_cost = np.full(N, np.inf)
    ok = np.zeros(N, dtype=bool)
    nit = np.zeros(N, dtype=np.int64)
    nrs = np.zeros(N, dtype=np.int64)

    def fresh(owners: NDArray[np.int64]) -> F64:
        # nrs already counts the restart being drawn.
        out: F64 = _fresh(s, np.maximum(nrs[owners] - 1, 0), rng).T
        return out

    def first_each(idx: NDArray[np.int64], key: F64) -> NDArray[np.int64]:
        """Of entries ``idx``, the one with the smallest key per problem."""
        if unique:
            return idx
        return idx[_first_per_owner(own[idx], key[idx])]

    own = np.arange(N)
    unique = True                      # one attempt per problem in the working set
    first = np.ones(N, dtype=bool)
    cost = np.full(N, np.inf)
    lam = np.full(N, _LAMBDA0)
    att = np.zeros(N, dtype=np.int64)
    ref = np.full(N, np.inf)
    x = trial = X0.copy()
    TR, Tp = TR_all, Tp_all
    m = 6 if pose else 3
    e, J, pos, rot = np.zeros((m, N)), np.zeros((m, nc, N)), np.zeros(N), np.zeros(N)
    while True:
        e_t, J_t, pos_t, rot_t = _eval_chain(ch, trial, TR, Tp, pose)
        ew = e_t if ww is None else e_t * ww[:, None]
        c_t = np.einsum("in,in->n", ew, ew)
        nit += np.bincount(own, minlength=N)
        att += 1
        # Keep the trial where it lowers the cost; elsewhere restore the accepted state
        # (usually the smaller part).
        rej = np.nonzero(~(c_t < cost))[0]
        grown = lam[rej] * _GROW
        # An attempt's first evaluation is no step: its damping stays.
        lam = np.where(att == 1, lam, np.maximum(lam * _SHRINK, _LAMBDA_MIN))
        if len(rej):
            trial[:, rej] = x[:, rej]
            e_t[:, rej] = e[:, rej]
            J_t[:, :, rej] = J[:, :, rej]
            pos_t[rej] = pos[rej]
            rot_t[rej] = rot[rej]
            c_t[rej] = cost[rej]
            lam[rej] = grown
        x, e, J, pos, rot, cost = trial, e_t, J_t, pos_t, rot_t, c_t
        better = np.nonzero(cost < best_cost[own])[0]
        if len(better):
            sel = first_each(better, cost)
            best_x[:, own[sel]] = x[:, sel]
            best_cost[own[sel]] = cost[sel]
        conv = (pos <= tol_p) & ((rot <= tol_r) if pose else True)
        if conv.any():
            sel = first_each(np.nonzero(conv)[0], cost)
            best_x[:, own[sel]] = x[:, sel]
            best_cost[own[sel]] = -1.0
            ok[own[sel]] = True
        done = ok[own]
        # An attempt with no restart left to give way to is not stopped for slow
        # progress: it runs until its damping explodes or max_iter.
        check = (att % _STALL_EVERY == 0) & (nrs[own] < restarts)
        slow = check & (cost > _STALL_RATIO * ref)
        ref = np.where(check, cost, ref)
        stuck = ~done & ((lam > _LAMBDA_MAX) | (att >= max_iter) | slow)
        if not (done.any() or stuck.any()):
            trial = _step_chain(s, x, e, J, ww, lam)
            continue
        budget = restarts - nrs[own]
        cand = stuck & (budget > 0)
        # A stuck first attempt restarts (fans out into `_FAN` attempts); so does any
        # stuck attempt once at most `_CHAIN_FEW` are left, wide enough to fill about
        # `_CHAIN_FILL` entries (then the loop's cost is its fixed overhead).  One fan
        # per problem at a time; the problem's other stuck attempts stop.
        fan = cand & (first | (len(own) <= _CHAIN_FEW))
        if fan.any() and not unique:
            fi = np.nonzero(fan)[0]
            fan[fi[_rank_in_owner(own[fi]) > 0]] = False
        fanned = np.zeros(N, dtype=bool)
        fanned[own[fan]] = True
        again = cand & ~fan & ~fanned[own]
        if again.any() and not unique:
            ai = np.nonzero(again)[0]
            again[ai[_rank_in_owner(own[ai]) >= budget[ai]]] = False
        stay = ~done & ~(stuck & ~fan & ~again)
        fresh_m = again | fan           # entries that start again from a random point
        if again.any():
            ri = np.nonzero(again)[0]
            np.add.at(nrs, own[ri], 1)
        keep_idx = np.nonzero(stay)[0]
        parts = [keep_idx]
        if fan.any():
            fi = np.nonzero(fan)[0]
            fan_width = (_FAN if len(own) > _CHAIN_FEW
                         else max(2, _CHAIN_FILL // len(own)))
            width = np.minimum(fan_width, budget[fi])
            first[fi] = False
            np.add.at(nrs, own[fi], width)
            if np.any(width > 1):
                parts.append(np.repeat(fi, width - 1))
                unique = False
        sel_all = np.concatenate(parts)
        if not len(sel_all):
            break
        n_keep = len(keep_idx)
        restart = fresh_m[sel_all]
        restart[n_keep:] = True
        own, lam, att, first, ref, cost = (own[sel_all], lam[sel_all], att[sel_all],
                                           first[sel_all], ref[sel_all], cost[sel_all])
        x, e, J, pos, rot = (x[:, sel_all], e[:, sel_all], J[:, :, sel_all], pos[sel_all],
                             rot[sel_all])
        ri = np.nonzero(restart)[0]
        ci = np.nonzero(~restart)[0]
        trial = np.empty_like(x)
        if 4 * len(ri) <= len(own):
            # Few restart: stepping every entry (the restarted ones' steps are thrown
            # away) costs less than gathering the others' Jacobians.
            trial = _step_chain(s, x, e, J, ww, lam)
        elif len(ci):
            trial[:, ci] = _step_chain(s, x[:, ci], e[:, ci], J[:, :, ci], ww, lam[ci])
        if len(ri):
            trial[:, ri] = fresh(own[ri])
            cost[ri] = np.inf
            ref[ri] = np.inf
            lam[ri] = _LAMBDA0
            att[ri] = 0
        TR, Tp = TR_all[:, :, own], Tp_all[:, own]

    best_q = Q0.copy()
    best_q[:, lq] = best_x.T
    ok, perr, rerr = _finish(s, T, best_q, pose, tol_p, tol_r)
    return best_q, ok, perr, rerr, nit, nrs


def _damped_restarts(ev: Callable[[Any], tuple[Any, Any, float, float, float]],
                     advance: Callable[[Any, Any, Any, float], Any], x0: Any,
                     fresh: Callable[[int], Any], pose: bool, tol_p: float, tol_r: float,
                     max_iter: int, restarts: int) -> tuple[Any, int, int]:
    """One problem's damped least squares with restarts one after another, the same
    steps as the batched loops: ``ev(x)`` gives (error, Jacobian, position error m,
    rotation error rad, weighted cost), ``advance(x, e, J, lambda)`` the next trial,
    ``fresh(done)`` the start after ``done`` restarts.  Returns the best x (the first
    within tolerance, else the least cost), evaluations and restarts."""
    best_x, best_cost = x0, math.inf
    done = False
    nit = nrs = 0
    start = x0
    while True:
        x = start
        e, J, pos, rot, cost = ev(x)
        nit += 1
        lam, ref = _LAMBDA0, math.inf
        att = 1
        while True:
            if cost < best_cost:
                best_x, best_cost = x, cost
            if pos <= tol_p and (rot <= tol_r or not pose):
                best_x, done = x, True
                break
            if att % _STALL_EVERY == 0 and nrs < restarts:
                if cost > _STALL_RATIO * ref:
                    break
                ref = cost
            if lam > _LAMBDA_MAX or att >= max_iter:
                break
            trial = advance(x, e, J, lam)
            e_t, J_t, pos_t, rot_t, c_t = ev(trial)
            nit += 1
            att += 1
            if c_t < cost:
                x, e, J, pos, rot, cost = trial, e_t, J_t, pos_t, rot_t, c_t
                lam = max(lam * _SHRINK, _LAMBDA_MIN)
            else:
                lam *= _GROW
        if done or nrs >= restarts:
            break
        start = fresh(nrs)
        nrs += 1
    return best_x, nit, nrs


def _solve_chain_one(s: _Setup, T: F64, Q0: F64, w: F64, pose: bool, tol_p: float,
                     tol_r: float, max_iter: int, restarts: int, rng: np.random.Generator
                     ) -> tuple[F64, NDArray[np.bool_], F64, F64, NDArray[np.int64],
                                NDArray[np.int64]]:
    """`_solve_chain` for one problem, on Python floats with the chain's generated
    kernels (`urdfkit.ik._chain.scalar_kernels`): the same steps, the same damping,
    stall test and limits; restarts one after another."""
    ch = s.chain
    assert ch is not None
    evaluate, _step = scalar_kernels(ch, pose)
    Tk = T[0, 0]
    r0, r1, r2, _ = Tk.tolist()
    Tl = r0[:3] + r1[:3] + r2[:3] + [r0[3], r1[3], r2[3]]
    TR = Tk[:3, :3]
    c = _scalar_consts(s)
    lo, hi, wrap, turns, lin_q = c.lo, c.hi, c.wrap, c.turns, c.lin_q
    w_list: list[float] = w.tolist()
    wl = None if w_list.count(1.0) == len(w_list) else w_list
    m = len(w)
    two_pi, pi = 2.0 * math.pi, math.pi

    def ev(x: list[float]) -> tuple[Any, Any, float, float, float]:
        e, J, pos, rot, cost, far = evaluate(x, Tl)
        if not far and wl is None:
            return e, J, pos, rot, cost
        if far:
            Rr = np.array(e[3]).reshape(3, 3)
            rv, rot = _log3(TR @ Rr.T)
            e = (e[0], e[1], e[2], rv[0], rv[1], rv[2])
        if wl is not None:
            e = [a * b for a, b in zip(e, wl, strict=True)]
            J = [J[i] * wl[i % m] for i in range(len(J))]
        cost = 0.0
        for a in e:
            cost += a * a
        return e, J, pos, rot, cost

    lo_in, hi_in, walls, bounds = c.lo_in, c.hi_in, c.walls, c.bounds
    fast = advance_kernel(ch, pose, walls, lo, hi, turns, c.wrap)
    gram: list[Any] = [None, None, None]   # the last J, the joints held, the Gram entries

    def advance(x: list[float], e: Any, J: Any, lam: float) -> list[float]:
        # The generated step.  After a refused step (the same J and x, a larger lambda)
        # the Gram entries of the same J and held joints are reused.
        same = J is gram[0]
        if not same or gram[1] is None:
            got = fast(x, e, J, lam, gram[2] if same else None, None)
            if got is not None:
                gram[0], gram[1], gram[2] = J, None, got[1]
                out: list[float] = got[0]
                return out
        # A joint on a limit.  As in `_step_chain`: the joints held are guessed from
        # the gradient, then checked against the step.
        at = [k for k in walls if x[k] <= lo_in[k] or x[k] >= hi_in[k]]
        held: list[int] = []
        for k in at:
            g = 0.0
            for i in range(m):
                g += J[k * m + i] * e[i]
            if (g < 0.0) if x[k] <= lo_in[k] else (g > 0.0):
                held.append(k)
        hold = tuple(held)
        out, G, dv = fast(x, e, J, lam, gram[2] if same and gram[1] == hold else None, hold)
        gram[0], gram[1], gram[2] = J, hold, G
        more = [k for k in at if k not in held
                and (dv[k] < 0.0 if x[k] <= lo_in[k] else dv[k] > 0.0)]
        if more:
            out = fast(x, e, J, lam, None, hold + tuple(more))[0]
        return out

    q0 = Q0[0]
    q0l = q0.tolist()
    # The start clipped to the limits and wrapped, as `ik` does for the other solvers.
    x0 = [min(max(q0l[i], a), b) for i, (a, b) in zip(lin_q, bounds, strict=True)]
    for k in wrap:
        x0[k] = (x0[k] + pi) % two_pi - pi
    best_x, nit, nrs = _damped_restarts(ev, advance, x0, lambda done: _fresh_one(c, done, rng),
                                        pose, tol_p, tol_r, max_iter, restarts)
    best_q = q0.copy()
    best_q[s.lin_q] = best_x
    ok, perr, rerr = _finish_one(s, Tl, best_q, pose, tol_p, tol_r)
    return best_q[None], ok, perr, rerr, np.array([nit]), np.array([nrs])


@dataclass(frozen=True, slots=True)
class _Scalars:
    """A chain setup's limits and index lists as Python objects, for `_solve_chain_one`
    (numpy's per-call cost dominates one problem's work)."""

    lo: list[float]
    hi: list[float]
    wrap: list[int]
    turns: set[int]
    lin_q: list[int]
    lo_in: list[float]      # at or below: on the lower limit
    hi_in: list[float]
    walls: list[int]        # solved entries whose limits are walls (not full turns)
    bounds: list[tuple[float, float]]
    mid: list[float]        # middle and half-width of where restarts are drawn
    half: list[float]
    lower: list[float]      # the tree's limits, all of q
    upper: list[float]


def _scalar_consts(s: _Setup) -> _Scalars:
    """`_Scalars` of a chain setup, cached on the chain."""
    assert s.chain is not None
    got: _Scalars | None = s.chain.cache.get("consts")
    if got is None:
        lo, hi = s.lo.tolist(), s.hi.tolist()
        turns = set(s.turn_c.tolist())
        got = s.chain.cache["consts"] = _Scalars(
            lo=lo, hi=hi, wrap=s.wrap_c.tolist(), turns=turns, lin_q=s.lin_q.tolist(),
            lo_in=[v + 1e-12 for v in lo], hi_in=[v - 1e-12 for v in hi],
            walls=[k for k in range(len(lo)) if k not in turns],
            bounds=list(zip(lo, hi, strict=True)),
            mid=(0.5 * (s.slo + s.shi)).tolist(), half=(0.5 * (s.shi - s.slo)).tolist(),
            lower=s.tree.lower.tolist(), upper=s.tree.upper.tolist())
    return got


def _fresh_one(c: _Scalars, done: int, rng: Any) -> list[float]:
    """`_fresh` for one restart on floats: the same draw from ``rng`` and the same
    values."""
    f = min(1.0, _SPREAD0 + _SPREAD_STEP * done)
    u: list[float] = rng.uniform(-1.0, 1.0, size=len(c.lo)).tolist()
    return [min(max(m + h * f * v, a), b)
            for m, h, v, (a, b) in zip(c.mid, c.half, u, c.bounds, strict=True)]


def _finish_one(s: _Setup, Tl: list[float], q: F64, pose: bool, tol_p: float, tol_r: float
                ) -> tuple[NDArray[np.bool_], F64, F64]:
    """`_finish` for one configuration on a chain, the target given as 12 floats
    (rotation rows, then position): the tip's pose by `_tip_pose_one` (the tree's joint
    origins and axes, not the chain's kernels)."""
    ql: list[float] = q.tolist()
    R, p = _tip_pose_one(s, ql)
    t00, t01, t02, t10, t11, t12, t20, t21, t22, tp0, tp1, tp2 = Tl
    e0, e1, e2 = tp0 - p[0], tp1 - p[1], tp2 - p[2]
    pos = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    # M = T_R R^T: M[a][b] = row a of T_R . row b of R.
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    rot = _log3_rows(
        (t00 * r00 + t01 * r01 + t02 * r02, t00 * r10 + t01 * r11 + t02 * r12,
         t00 * r20 + t01 * r21 + t02 * r22),
        (t10 * r00 + t11 * r01 + t12 * r02, t10 * r10 + t11 * r11 + t12 * r12,
         t10 * r20 + t11 * r21 + t12 * r22),
        (t20 * r00 + t21 * r01 + t22 * r02, t20 * r10 + t21 * r11 + t22 * r12,
         t20 * r20 + t21 * r21 + t22 * r22))[1]
    c = _scalar_consts(s)
    inside = all(a <= v <= b for a, v, b in zip(c.lower, ql, c.upper, strict=True))
    for qi, mult, off, mlo, mhi in s.mimic_chk:
        inside = inside and mlo <= mult * ql[qi] + off <= mhi
    ok = pos <= tol_p and (rot <= tol_r or not pose) and inside
    return np.array([ok]), np.array([pos]), np.array([rot])


#: One step of `_tip_pose_one`'s program: a constant pose (rotation rows, None for the
#: identity, and position: a joint origin, with the fixed joints before it folded in),
#: then the joint's motion: 0 (none: the last step), 1 (turn) or 2 (slide), K and K @ K
#: of its axis (rows), the axis, and the q index, multiplier and offset of its value.
_TipStep = tuple[Union[tuple[tuple[float, ...], ...], None], tuple[float, ...], int,
                 tuple[tuple[float, ...], ...], tuple[tuple[float, ...], ...],
                 tuple[float, ...], int, float, float]


def _tip_program(s: _Setup) -> list[_TipStep]:
    """The joints from the base to the tip of a chain setup, read from the tree (cached
    on the chain)."""
    assert s.chain is not None
    got: list[_TipStep] | None = s.chain.cache.get("tip")
    if got is not None:
        return got
    t = s.tree
    tip = t.link_index(s.links[s.frames[0].tip_slot])
    path = t.joint_path(tip)
    if s.base_slot >= 0:
        path = path[len(t.joint_path(t.link_index(s.links[s.base_slot]))):]
    prog: list[_TipStep] = []
    F = np.eye(4)
    zero3 = ((0.0,) * 3,) * 3

    def const(F: F64) -> tuple[Any, tuple[float, ...]]:
        XR = None if np.array_equal(F[:3, :3], np.eye(3)) else tuple(map(tuple, F[:3, :3].tolist()))
        return XR, tuple(F[:3, 3].tolist())

    for j in path:
        spec = joint_spec(t.joint_types[j])
        F = F @ t.X_PJ[j]
        u = t.axis[j]
        if t.q_index[j] >= 0:
            qi, mult, off = int(t.q_index[j]), 1.0, 0.0
        else:
            src = int(t.mimic_src[j])
            qi = int(t.q_index[src]) if src >= 0 else -1
            mult, off = float(t.mimic_mult[j]), float(t.mimic_off[j])
        if not spec.moves(u) or qi < 0:
            continue
        # A chain holds only turning and sliding joints (`_chain_of`).
        assert spec.kind in (JointKind.ROTATION, JointKind.TRANSLATION)
        K = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
        XR, Xp = const(F)
        prog.append((XR, Xp, 1 if spec.kind is JointKind.ROTATION else 2,
                     tuple(map(tuple, K.tolist())), tuple(map(tuple, (K @ K).tolist())),
                     tuple(u.tolist()), qi, mult, off))
        F = np.eye(4)
    XR, Xp = const(F)
    prog.append((XR, Xp, 0, zero3, zero3, (0.0, 0.0, 0.0), 0, 0.0, 0.0))
    s.chain.cache["tip"] = prog
    return prog


def _tip_pose_one(s: _Setup, q: list[float]) -> tuple[tuple[tuple[float, ...], ...],
                                                      tuple[float, float, float]]:
    """The tip's pose (rotation rows, position) in the base frame at configuration q,
    composed joint by joint from the tree's joint origins and axes (Rodrigues'
    formula), on floats: the check of success does not rest on the chain's kernels."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
    p0 = p1 = p2 = 0.0
    for XR, Xp, kind, K, K2, u, qi, mult, off in _tip_program(s):
        # T <- T @ X (a joint origin with the fixed joints before it)
        y0, y1, y2 = Xp
        p0, p1, p2 = (p0 + r00 * y0 + r01 * y1 + r02 * y2, p1 + r10 * y0 + r11 * y1 + r12 * y2,
                      p2 + r20 * y0 + r21 * y1 + r22 * y2)
        # The rotations to append, in order: the origin's, then a turn's.
        rots = [] if XR is None else [XR]
        v = mult * q[qi] + off if kind else 0.0
        if kind == 1:
            # Rot(u, v) = I + sin v K + (1 - cos v) K^2
            sv, cv = math.sin(v), 1.0 - math.cos(v)
            (_, k01, k02), (k10, _, k12), (k20, k21, _) = K
            (h00, h01, h02), (h10, h11, h12), (h20, h21, h22) = K2
            rots.append(((1.0 + cv * h00, sv * k01 + cv * h01, sv * k02 + cv * h02),
                         (sv * k10 + cv * h10, 1.0 + cv * h11, sv * k12 + cv * h12),
                         (sv * k20 + cv * h20, sv * k21 + cv * h21, 1.0 + cv * h22)))
        for (x00, x01, x02), (x10, x11, x12), (x20, x21, x22) in rots:
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = (
                r00 * x00 + r01 * x10 + r02 * x20, r00 * x01 + r01 * x11 + r02 * x21,
                r00 * x02 + r01 * x12 + r02 * x22, r10 * x00 + r11 * x10 + r12 * x20,
                r10 * x01 + r11 * x11 + r12 * x21, r10 * x02 + r11 * x12 + r12 * x22,
                r20 * x00 + r21 * x10 + r22 * x20, r20 * x01 + r21 * x11 + r22 * x21,
                r20 * x02 + r21 * x12 + r22 * x22)
        if kind == 0:
            break
        if kind == 2:
            u0, u1, u2 = u
            p0, p1, p2 = (p0 + v * (r00 * u0 + r01 * u1 + r02 * u2),
                          p1 + v * (r10 * u0 + r11 * u1 + r12 * u2),
                          p2 + v * (r20 * u0 + r21 * u1 + r22 * u2))
    return ((r00, r01, r02), (r10, r11, r12), (r20, r21, r22)), (p0, p1, p2)


# -- one problem: the same algorithm without the batch bookkeeping ----------------------

def _log3(R: F64) -> tuple[list[float], float]:
    """Rotation vector and angle of one rotation matrix (Shepperd's method, floats)."""
    r0, r1, r2 = R.tolist()
    return _log3_rows(r0, r1, r2)


def _log3_rows(r0: Sequence[float], r1: Sequence[float], r2: Sequence[float]
               ) -> tuple[list[float], float]:
    """`_log3` of the rotation with rows r0, r1, r2."""
    m00, m01, m02 = r0
    m10, m11, m12 = r1
    m20, m21, m22 = r2
    tr = m00 + m11 + m22
    if tr >= m00 and tr >= m11 and tr >= m22:
        s = 2.0 * math.sqrt(max(1.0 + tr, 1e-300))
        x, y, z, w = (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s
    elif m00 >= m11 and m00 >= m22:
        s = 2.0 * math.sqrt(max(1.0 + m00 - m11 - m22, 1e-300))
        x, y, z, w = 0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s
    elif m11 >= m22:
        s = 2.0 * math.sqrt(max(1.0 + m11 - m00 - m22, 1e-300))
        x, y, z, w = (m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s
    else:
        s = 2.0 * math.sqrt(max(1.0 + m22 - m00 - m11, 1e-300))
        x, y, z, w = (m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    sv = math.sqrt(x * x + y * y + z * z)
    angle = 2.0 * math.atan2(sv, w)
    k = angle / sv if sv > 1e-300 else 2.0
    return [x * k, y * k, z * k], angle


def _cross(a: F64, b: F64) -> F64:
    """Row-wise cross products of (n, 3) arrays (np.cross costs more for small n)."""
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    out: F64 = np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=1)
    return out


def _evaluate_one(s: _Setup, q: F64, T: F64, pose: bool, XB_inv: F64 | None
                  ) -> tuple[F64, F64, float, float]:
    """Residual (m,), Jacobian (m, nc), max position and rotation error at one q."""
    # The single-configuration FK engine directly (q is already checked).
    X = run_single(s.tree, s.plan, q)                         # (L, 4, 4)
    es: list[float] = []
    Js: list[F64] = []
    pos = rot = 0.0
    for k, f in enumerate(s.frames):
        Xt = X[f.tip_slot] if XB_inv is None else XB_inv @ X[f.tip_slot]
        ep = T[k, :3, 3] - Xt[:3, 3]
        pos = max(pos, math.sqrt(float(ep @ ep)))
        rv, ang = _log3(T[k, :3, :3] @ Xt[:3, :3].T)
        rot = max(rot, ang)
        es.extend(ep.tolist())
        if pose:
            es.extend(rv)
        if f.compound.any():
            J = _frame_jacobian(f, X[None])[0]
        elif len(f.slot):
            Rj = X[f.slot, :3, :3]
            w = np.matmul(Rj, f.ang[:, :, None])[:, :, 0]
            v = np.matmul(Rj, f.lin[:, :, None])[:, :, 0]
            v += _cross(w, X[f.tip_slot, :3, 3] - X[f.slot, :3, 3])
            J = np.concatenate([v, w], axis=1).T @ f.select
        else:
            J = np.zeros((6, s.nc))
        if XB_inv is not None:
            RBt = XB_inv[:3, :3]
            J = np.concatenate([RBt @ J[:3], RBt @ J[3:]])
        Js.append(J if pose else J[:3])
    return np.array(es), np.concatenate(Js), pos, rot


def _step_one(s: _Setup, q: F64, e: F64, J: F64, w: F64, lam: float) -> F64:
    """The damped least-squares step for one problem (see `_step`)."""
    Jw = J * w[:, None]
    ew = e * w
    m, nc = Jw.shape

    def solve(Jm: F64) -> F64:
        if m <= nc:
            A = Jm @ Jm.T
            A.flat[::m + 1] += lam
            out: F64 = Jm.T @ np.linalg.solve(A, ew)
            return out
        A = Jm.T @ Jm
        A.flat[::nc + 1] += lam
        res: F64 = np.linalg.solve(A, Jm.T @ ew)
        return res

    dv = solve(Jw)
    out: F64 = q.copy()
    if len(s.lin_q):
        qv = q[s.lin_q]
        d = dv[s.lin_cols]
        blocked = ((qv <= s.lo + 1e-12) & (d < 0.0)) | ((qv >= s.hi - 1e-12) & (d > 0.0))
        blocked &= ~s.turn_m
        if blocked.any():
            Jb = Jw.copy()
            Jb[:, s.lin_cols[blocked]] = 0.0
            dv = solve(Jb)
        v = qv + dv[s.lin_cols]
        if len(s.turn_c):
            tc = s.turn_c
            v[tc] = _into_range(v[tc], s.lo[tc], s.hi[tc])
        out[s.lin_q] = np.clip(v, s.lo, s.hi)
    if len(s.wrap_q):
        out[s.wrap_q] = _wrap(out[s.wrap_q])
    return out


def _solve_one(s: _Setup, T: F64, Q0: F64, w: F64, pose: bool, tol_p: float, tol_r: float,
               max_iter: int, restarts: int, rng: np.random.Generator
               ) -> tuple[F64, NDArray[np.bool_], F64, F64, NDArray[np.int64], NDArray[np.int64]]:
    """`_solve` for one problem whose base does not move with the solved joints and that
    has no free floating joint: the same steps, restarts one after another."""
    t = s.tree
    q0 = Q0[0]
    Tk = T[0]
    XB_inv = None
    if s.base_slot >= 0:
        XB_inv = _inv_one(fk_links(t, q0, (s.links[s.base_slot],))[0])

    def ev(q: F64) -> tuple[F64, F64, float, float, float]:
        e, J, pos, rot = _evaluate_one(s, q, Tk, pose, XB_inv)
        return e, J, pos, rot, float(np.sum((e * w) ** 2))

    best_q, nit, nrs = _damped_restarts(
        ev, lambda q, e, J, lam: _step_one(s, q, e, J, w, lam), q0.copy(),
        lambda done: _random_starts(s, q0[None], rng, done)[0], pose, tol_p, tol_r,
        max_iter, restarts)
    ok, perr, rerr = _finish(s, T, best_q[None], pose, tol_p, tol_r)
    return best_q[None], ok, perr, rerr, np.array([nit]), np.array([nrs])


def _inv_one(X: F64) -> F64:
    out = np.eye(4)
    out[:3, :3] = X[:3, :3].T
    out[:3, 3] = -X[:3, :3].T @ X[:3, 3]
    return out


def _spread(done: Any) -> Any:
    """Half-width (a fraction of the half range) of the box restart number ``done + 1``
    is drawn from (see `_SPREAD0`)."""
    return np.minimum(1.0, _SPREAD0 + _SPREAD_STEP * np.asarray(done, dtype=np.float64))


def _fresh(s: _Setup, done: Any, rng: np.random.Generator) -> F64:
    """Random solved entries (k, len(lin_q)) for restarts after ``done`` (k,) earlier
    ones: uniform in a box around the middle of the ranges (mimic limits included)."""
    f = _spread(done)[:, None]
    mid = 0.5 * (s.slo + s.shi)
    half = 0.5 * (s.shi - s.slo)
    out: F64 = mid + half * f * rng.uniform(-1.0, 1.0, size=(len(f), len(s.lin_q)))
    return np.clip(out, s.lo, s.hi)


def _random_starts(s: _Setup, base: F64, rng: np.random.Generator,
                   done: Any = 0) -> F64:
    """``base`` (n, dof) with the solved entries drawn for a restart (`_fresh`); free
    floating joints get uniform random orientations."""
    out: F64 = base.copy()
    if s.quats:
        fresh = random_configuration(s.tree, len(base), _gen(rng))
        out[:, s.active_q] = fresh[:, s.active_q]
    if len(s.lin_q):
        out[:, s.lin_q] = _fresh(s, np.broadcast_to(done, (len(base),)), rng)
    return out


def _inside(s: _Setup, q: F64) -> NDArray[np.bool_]:
    """Whether configurations q (n, dof) respect every limit, the mimic joints' own
    limits (as FK expands them) included."""
    t = s.tree
    ok: NDArray[np.bool_] = np.all((q >= t.lower) & (q <= t.upper), axis=-1)
    for qi, mult, off, mlo, mhi in s.mimic_chk:
        m = mult * q[:, qi] + off
        ok &= (m >= mlo) & (m <= mhi)
    return ok


def _finish(s: _Setup, T: F64, best_q: F64, pose: bool, tol_p: float, tol_r: float
            ) -> tuple[NDArray[np.bool_], F64, F64]:
    """The honest check: success and errors of the returned configurations, by the
    tree's FK (not the solver's own model of the chain)."""
    final = _evaluate(s, best_q, T, pose, want_j=False)
    ok = (final.pos <= tol_p) & ((final.rot <= tol_r) if pose else True) & _inside(s, best_q)
    return np.asarray(ok, dtype=bool), final.pos, final.rot


# The Robot method of the same name calls this (urdfkit.model._services).
provide("ik", ik)
