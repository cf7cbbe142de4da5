"""Analytic inverse kinematics from a chain's Denavit-Hartenberg table.

Two families of 6-R arms have closed forms, and the DH table (standard convention)
says which one a chain belongs to:

* **spherical wrist** (Pieper; Puma, KUKA KR, ABB IRB, Staubli): joints 2 and 3
  parallel (alpha_2 = 0), the last three axes meeting in one point (a_4 = a_5 = d_5 = 0).
  The wrist centre fixes joint 1 (two roots: the component of the wrist centre along
  axis 2 is a constant), joints 2 and 3 are a planar two-link problem (two elbows),
  and the wrist is a Z-X-Z-like decomposition (two flips): up to 8 solutions.
* **three parallel axes** (the UR family): joints 2, 3 and 4 parallel
  (alpha_2 = alpha_3 = 0, a_4 = a_5 = 0): joint 1 from the component of joint 5's
  origin along the parallel axes (two roots), joint 5 from the angle between axis 6
  and the parallel axes (two roots), joint 6 from the direction of the parallel axes
  seen from the tool, and joints 2 to 4 a planar three-link problem (two elbows).

Every solution is checked by forward kinematics of the URDF (not the table) and
kept only when it matches the pose to ``tol`` (1e-9 by default, m and rad); joint
values are moved by whole turns into the joint limits where that is possible and
dropped where it is not.  Other geometries raise
[`NotAnalytic`][urdfkit.errors.NotAnalytic] with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..dh import DHTable
from ..errors import BAD_POSE, NOT_ANALYTIC, BadArgumentError, NotAnalytic
from ..kinematics import KinematicTree, fk_links, neutral
from ..model import Robot

__all__ = ["AnalyticIK", "analytic"]

F64 = NDArray[np.float64]

#: How close a DH parameter must be to the value a family needs (m or rad).
_GEOM_TOL = 1e-7


def _rz(t: F64) -> F64:
    c, s = np.cos(t), np.sin(t)
    out = np.zeros(t.shape + (4, 4))
    out[..., 0, 0] = c
    out[..., 0, 1] = -s
    out[..., 1, 0] = s
    out[..., 1, 1] = c
    out[..., 2, 2] = out[..., 3, 3] = 1.0
    return out


def _link(d: float, a: float, alpha: float) -> F64:
    """Tz(d) Tx(a) Rx(alpha), the constant part of a standard DH row."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    return np.array([[1.0, 0.0, 0.0, a], [0.0, ca, -sa, 0.0], [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def _inv(T: F64) -> F64:
    out = np.zeros_like(T)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def _two_angles(a: F64, b: F64, c: F64) -> tuple[F64, F64, NDArray[np.bool_]]:
    """Both roots phi of a cos(phi) + b sin(phi) = c, and whether they exist."""
    r = np.hypot(a, b)
    ratio = c / np.where(r > 0.0, r, 1.0)
    ok = (r > 0.0) & (np.abs(ratio) <= 1.0 + 1e-12)
    base = np.arctan2(b, a)
    off = np.arccos(np.clip(ratio, -1.0, 1.0))
    return base + off, base - off, ok


@dataclass(frozen=True, slots=True, eq=False)
class AnalyticIK:
    """A closed-form IK solver for one chain; build it with [`analytic`][urdfkit.ik.analytic].

    Attributes:
        family: ``"spherical-wrist"`` or ``"three-parallel"``.
        table: The chain's DH table (standard convention).
        joints: The chain's six joint names, the columns of each solution.
        base_link: The frame the poses are given in.
        tip_link: The link placed at the pose.
        tol: The FK check every returned solution passes: the largest entry of the
            difference of the URDF's tip pose and the target (m, and unitless for the
            rotation entries, which bounds the rotation error in rad).
    """

    family: Literal["spherical-wrist", "three-parallel"]
    table: DHTable
    joints: tuple[str, ...]
    base_link: str
    tip_link: str
    tol: float
    _tree: KinematicTree
    _cols: NDArray[np.int64]
    _lo: F64
    _hi: F64

    def solve(self, T: ArrayLike) -> F64:
        """Every solution for one pose (4, 4) of the tip in the base frame (metres):
        a (k, 6) array, k <= 8, each row FK-verified against the URDF and in limits."""
        a = np.asarray(T, dtype=np.float64)
        if a.shape != (4, 4):
            raise BadArgumentError(f"solve takes one pose (4, 4), got shape {a.shape}; use "
                                   "solve_batch for many", code=BAD_POSE)
        q, ok = self.solve_batch(a[None])
        out: F64 = q[0][ok[0]]
        return out

    def solve_batch(self, T: ArrayLike) -> tuple[F64, NDArray[np.bool_]]:
        """All solutions for poses (N, 4, 4): ``q`` (N, 8, 6), NaN where a branch has
        no valid solution, and ``valid`` (N, 8)."""
        a = np.asarray(T, dtype=np.float64)
        if a.ndim != 3 or a.shape[1:] != (4, 4) or not np.all(np.isfinite(a)):
            raise BadArgumentError(f"solve_batch takes finite poses (N, 4, 4), got shape "
                                   f"{a.shape}", code=BAD_POSE)
        tb = self.table
        # The pose of the last DH frame in the first one's base.
        T06 = _inv(np.asarray(tb.base))[None] @ a @ _inv(np.asarray(tb.tool))[None]
        solver = _wrist if self.family == "spherical-wrist" else _parallel
        q = solver(tb, T06)                                   # (N, 8, 6) joint values
        q = q - np.array([r.theta for r in tb.rows])          # DH angle -> joint value
        q, inside = self._into_limits(q)
        valid = inside & np.all(np.isfinite(q), axis=-1)
        # The check against the URDF, not the table.
        N = a.shape[0]
        full = np.broadcast_to(neutral(self._tree), (N * 8, self._tree.dof)).copy()
        flat = np.where(valid[..., None], q, 0.0).reshape(N * 8, 6)
        full[:, self._cols] = flat
        if self.base_link == self._tree.root:
            X_BT = fk_links(self._tree, full, (self.tip_link,))[:, 0]
        else:
            X = fk_links(self._tree, full, (self.base_link, self.tip_link))
            X_BT = _inv(X[:, 0]) @ X[:, 1]
        # Every entry of the pose within tol: positions in m, rotation entries (a
        # rotation error of angle e changes entries by at most e).
        diff = np.abs(X_BT.reshape(N, 8, 4, 4) - a[:, None]).max(axis=(-2, -1))
        good = diff <= self.tol
        valid &= good
        valid &= ~_duplicates(q, valid)
        q = np.where(valid[..., None], q, np.nan)
        return q, valid

    def full(self, solutions: ArrayLike, q: ArrayLike | None = None) -> F64:
        """Solutions (..., 6) as whole-robot configurations (..., dof): the other
        joints from ``q`` (default neutral)."""
        s = np.asarray(solutions, dtype=np.float64)
        base = neutral(self._tree) if q is None else np.asarray(q, dtype=np.float64)
        out: F64 = np.broadcast_to(base, s.shape[:-1] + (self._tree.dof,)).copy()
        out[..., self._cols] = s
        return out

    def _into_limits(self, q: F64) -> tuple[F64, NDArray[np.bool_]]:
        """Angles wrapped to [-pi, pi), then moved by whole turns into the limits."""
        q = np.remainder(q + math.pi, 2.0 * math.pi) - math.pi
        lo, hi = self._lo, self._hi
        for k in (0.0, 2.0 * math.pi, -2.0 * math.pi):
            shifted = q + k
            fix = (q < lo) | (q > hi)
            q = np.where(fix & (shifted >= lo) & (shifted <= hi), shifted, q)
        inside = np.all((q >= lo) & (q <= hi), axis=-1)
        return q, inside


def _duplicates(q: F64, valid: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Branches that repeat an earlier valid branch of the same pose (at singularities)."""
    dup = np.zeros(valid.shape, dtype=bool)
    for i in range(1, q.shape[1]):
        for j in range(i):
            same = valid[:, j] & (np.abs(q[:, i] - q[:, j]).max(axis=-1, initial=0.0) < 1e-9)
            dup[:, i] |= same
    return dup


# -- the two families ------------------------------------------------------------------

def _params(tb: DHTable) -> tuple[F64, F64, F64]:
    d = np.array([r.d for r in tb.rows])
    a = np.array([r.a for r in tb.rows])
    al = np.array([r.alpha for r in tb.rows])
    return d, a, al


def _joint1(d: F64, al: F64, p: F64, h: float) -> tuple[F64, F64, NDArray[np.bool_]]:
    """phi1 such that the component of p - o1 along axis 2 is h (two roots)."""
    s1, c1 = math.sin(al[0]), math.cos(al[0])
    # sin(al1) (sin(phi) px - cos(phi) py) = h - cos(al1) (pz - d1)
    return _two_angles(-s1 * p[..., 1], s1 * p[..., 0], h - c1 * (p[..., 2] - d[0]))


def _wrist(tb: DHTable, T06: F64) -> F64:
    d, a, al = _params(tb)
    N = T06.shape[0]
    out = np.full((N, 8, 6), np.nan)
    # The wrist centre: frame 6's origin moved back along the last row.
    off = np.array([a[5], -math.sin(al[5]) * 0.0 + d[5] * math.sin(al[5]),
                    d[5] * math.cos(al[5])])
    pw = T06[:, :3, 3] - np.einsum("nij,j->ni", T06[:, :3, :3], off)
    s3, c3 = math.sin(al[2]), math.cos(al[2])
    h = d[1] + d[2] + c3 * d[3]
    f1a, f1b, ok1 = _joint1(d, al, pw, h)
    # The planar two-link problem in frame 1: links a2 and (a3, -sin(al3) d4).
    l3x, l3y = a[2], -s3 * d[3]
    l3 = math.hypot(l3x, l3y)
    beta = math.atan2(l3y, l3x)
    for i1, phi1 in enumerate((f1a, f1b)):
        T01 = _rz(phi1) @ _link(d[0], a[0], al[0])
        p1 = np.einsum("nij,nj->ni", np.swapaxes(T01[:, :3, :3], 1, 2), pw - T01[:, :3, 3])
        px, py = p1[:, 0], p1[:, 1]
        r2 = px * px + py * py
        denom = 2.0 * a[1] * l3 if a[1] * l3 != 0.0 else np.nan
        cg = (r2 - a[1] ** 2 - l3 ** 2) / denom
        ok = ok1 & (np.abs(cg) <= 1.0 + 1e-12)
        g = np.arccos(np.clip(cg, -1.0, 1.0))
        for i3, gamma in enumerate((g, -g)):
            phi3 = gamma - beta
            phi2 = np.arctan2(py, px) - np.arctan2(l3 * np.sin(gamma), a[1] + l3 * np.cos(gamma))
            T03 = T01 @ _rz(phi2) @ _link(d[1], a[1], al[1]) @ _rz(phi3) @ _link(d[2], a[2], al[2])
            R36 = np.swapaxes(T03[:, :3, :3], 1, 2) @ T06[:, :3, :3]
            w = _wrist_angles(R36, al[3], al[4], al[5])
            for i5, (phi4, phi5, phi6, okw) in enumerate(w):
                k = i1 * 4 + i3 * 2 + i5
                good = ok & okw
                vals = np.stack([phi1, phi2, phi3, phi4, phi5, phi6], axis=-1)
                out[:, k] = np.where(good[:, None], vals, np.nan)
    return out


def _wrist_angles(R36: F64, al4: float, al5: float, al6: float
                  ) -> list[tuple[F64, F64, F64, NDArray[np.bool_]]]:
    """Both (phi4, phi5, phi6) with Rz(phi4) Rx(al4) Rz(phi5) Rx(al5) Rz(phi6) Rx(al6) = R36."""
    s4, c4, s5, c5 = math.sin(al4), math.cos(al4), math.sin(al5), math.cos(al5)
    M = R36 @ np.array([[1.0, 0.0, 0.0], [0.0, math.cos(al6), math.sin(al6)],
                        [0.0, -math.sin(al6), math.cos(al6)]])  # R36 Rx(al6)^T
    m = M[:, :, 2]
    cf5 = (c4 * c5 - m[:, 2]) / (s4 * s5)
    ok = np.abs(cf5) <= 1.0 + 1e-12
    f5 = np.arccos(np.clip(cf5, -1.0, 1.0))
    out = []
    for phi5 in (f5, -f5):
        vx = s5 * np.sin(phi5)
        vy = -c4 * s5 * np.cos(phi5) - s4 * c5
        phi4 = np.arctan2(m[:, 1], m[:, 0]) - np.arctan2(vy, vx)
        ux = s4 * np.sin(phi5)
        uy = c5 * s4 * np.cos(phi5) + s5 * c4
        phi6 = np.arctan2(uy, ux) - np.arctan2(M[:, 2, 1], M[:, 2, 0])
        out.append((phi4, phi5, phi6, ok))
    return out


def _parallel(tb: DHTable, T06: F64) -> F64:
    d, a, al = _params(tb)
    N = T06.shape[0]
    out = np.full((N, 8, 6), np.nan)
    s4, c4, s5, c5 = math.sin(al[3]), math.cos(al[3]), math.sin(al[4]), math.cos(al[4])
    ca6, sa6 = math.cos(al[5]), math.sin(al[5])
    Rx6t = np.array([[1.0, 0.0, 0.0], [0.0, ca6, sa6], [0.0, -sa6, ca6]])  # Rx(al6)^T
    R6 = T06[:, :3, :3]
    # Joint 5's origin: frame 6's origin moved back along the last row.
    p5 = T06[:, :3, 3] - np.einsum("nij,j->ni", R6, Rx6t @ np.array([a[5], 0.0, d[5]]))
    h = d[1] + d[2] + d[3] + c4 * d[4]
    f1a, f1b, ok1 = _joint1(d, al, p5, h)
    z5 = R6 @ (Rx6t @ np.array([0.0, 0.0, 1.0]))           # axis 6 in the base
    for i1, phi1 in enumerate((f1a, f1b)):
        T01 = _rz(phi1) @ _link(d[0], a[0], al[0])
        z1 = T01[:, :3, 2]
        cf5 = (c4 * c5 - np.einsum("ni,ni->n", z1, z5)) / (s4 * s5)
        ok5 = ok1 & (np.abs(cf5) <= 1.0 + 1e-12)
        g5 = np.arccos(np.clip(cf5, -1.0, 1.0))
        # y: axis 2 seen from frame 6 (before Rz(phi6)), Rx(al6) R6^T z1.
        y = np.einsum("ij,nkj,nk->ni", Rx6t.T, R6, z1)
        for i5, phi5 in enumerate((g5, -g5)):
            # w = Rx(al5)^T Rz(phi5)^T Rx(al4)^T e_z
            wx = s4 * np.sin(phi5)
            wy = s4 * c5 * np.cos(phi5) + c4 * s5
            singular = np.abs(np.sin(phi5)) < 1e-12
            phi6 = np.where(singular, 0.0, np.arctan2(wy, wx) - np.arctan2(y[:, 1], y[:, 0]))
            T56 = _rz(phi6) @ _link(d[5], a[5], al[5])
            T45 = _rz(phi5) @ _link(d[4], a[4], al[4])
            T14 = _inv(T01) @ T06 @ _inv(T56) @ _inv(T45)
            K = T14 @ _inv(_link(d[3], a[3], al[3]))
            px, py = K[:, 0, 3], K[:, 1, 3]
            denom = 2.0 * a[1] * a[2] if a[1] * a[2] != 0.0 else np.nan
            c3 = (px * px + py * py - a[1] ** 2 - a[2] ** 2) / denom
            ok = ok5 & (np.abs(c3) <= 1.0 + 1e-12)
            g3 = np.arccos(np.clip(c3, -1.0, 1.0))
            for i3, phi3 in enumerate((g3, -g3)):
                phi2 = np.arctan2(py, px) - np.arctan2(a[2] * np.sin(phi3),
                                                       a[1] + a[2] * np.cos(phi3))
                phi4 = np.arctan2(K[:, 1, 0], K[:, 0, 0]) - phi2 - phi3
                k = i1 * 4 + i5 * 2 + i3
                vals = np.stack([phi1, phi2, phi3, phi4, phi5, phi6], axis=-1)
                out[:, k] = np.where(ok[:, None], vals, np.nan)
    return out


# -- building a solver -----------------------------------------------------------------

def _close(x: float, v: float) -> bool:
    return abs(x - v) <= _GEOM_TOL


def _family(tb: DHTable) -> Literal["spherical-wrist", "three-parallel"]:
    if len(tb.rows) != 6:
        raise NotAnalytic(f"the chain has {len(tb.rows)} joints; the closed forms are for "
                          "six", code=NOT_ANALYTIC)
    if any(t != "R" for t in tb.types):
        raise NotAnalytic("the closed forms are for six revolute joints; the chain has a "
                          "prismatic joint", code=NOT_ANALYTIC)
    if tb.coupled:
        raise NotAnalytic("the chain has mimic-coupled rows", code=NOT_ANALYTIC)
    d, a, al = _params(tb)
    wrapped = np.remainder(al + math.pi, 2 * math.pi) - math.pi
    sin_al = np.sin(al)
    if _close(math.sin(wrapped[1]), 0.0) and _close(math.sin(wrapped[2]), 0.0) and \
            _close(a[3], 0.0) and _close(a[4], 0.0) and abs(sin_al[0]) > 1e-6 and \
            abs(sin_al[3]) > 1e-6 and abs(sin_al[4]) > 1e-6 and a[1] != 0.0 and a[2] != 0.0:
        return "three-parallel"
    if _close(math.sin(wrapped[1]), 0.0) and _close(a[3], 0.0) and _close(a[4], 0.0) and \
            _close(d[4], 0.0) and abs(sin_al[0]) > 1e-6 and abs(sin_al[3]) > 1e-6 and \
            abs(sin_al[4]) > 1e-6 and a[1] != 0.0:
        return "spherical-wrist"
    raise NotAnalytic(
        "the chain is neither a spherical-wrist arm (alpha_2 = 0, a_4 = a_5 = d_5 = 0) nor a "
        "three-parallel-axes arm (alpha_2 = alpha_3 = 0, a_4 = a_5 = 0); its DH table is "
        f"{tb.to_ets()}", code=NOT_ANALYTIC)


def analytic(robot: Robot, base: str | None = None, tip: str | None = None, *,
             tol: float = 1e-9, limits: bool = True) -> AnalyticIK:
    """The closed-form IK solver of the 6-R chain from ``base`` to ``tip``.

    Args:
        robot: The robot.
        base: The chain's base link (None: the root).
        tip: The link to place (None: the single leaf below ``base``, as for ``dh``).
        tol: The FK check every solution passes (m and rad).
        limits: Drop solutions outside the joint limits (False: keep every branch,
            angles in [-pi, pi)).

    Raises:
        NotAnalytic: The chain has no DH table, or it is not one of the two families
            (the message says which parameter is in the way).
    """
    from ..errors import NotDHExpressible

    try:
        table = robot.dh(base, tip, convention="standard")
    except NotDHExpressible as err:
        raise NotAnalytic(f"no DH table: {err}", code=NOT_ANALYTIC) from None
    fam = _family(table)
    t = robot.tree()
    cols = np.array([t.joint_order.index(j) for j in table.joint_names], dtype=np.int64)
    lo = np.asarray(t.lower)[cols] if limits else np.full(6, -np.inf)
    hi = np.asarray(t.upper)[cols] if limits else np.full(6, np.inf)
    return AnalyticIK(family=fam, table=table, joints=tuple(table.joint_names),
                      base_link=table.base_link or t.root, tip_link=table.tip_link or tip or "",
                      tol=tol, _tree=t, _cols=cols, _lo=lo, _hi=hi)
