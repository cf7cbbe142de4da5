"""Analytic inverse kinematics from a chain's Denavit-Hartenberg table.

Two families of 6-R arms have closed forms, and the DH table (standard convention)
says which one a chain belongs to:

* **spherical wrist** (Pieper; Puma, KUKA KR, ABB IRB, Staubli): joints 2 and 3
  parallel (alpha_2 = 0 or pi), the last three axes meeting in one point (a_4 = a_5 = d_5 = 0).
  The wrist centre fixes joint 1 (two roots: the component of the wrist centre along
  axis 2 is a constant), joints 2 and 3 are a planar two-link problem (two elbows),
  and the wrist is a Z-X-Z-like decomposition (two flips): up to 8 solutions.
* **three parallel axes** (the UR family): joints 2, 3 and 4 parallel
  (alpha_2, alpha_3 = 0 or pi, a_4 = a_5 = 0): joint 1 from the component of joint 5's
  origin along the parallel axes (two roots), joint 5 from the angle between axis 6
  and the parallel axes (two roots), joint 6 from the direction of the parallel axes
  seen from the tool, and joints 2 to 4 a planar three-link problem (two elbows).

Every solution is checked by forward kinematics of the URDF chain (not the table)
and kept only when it matches the pose to ``tol`` (1e-9 by default, m and rad);
joint values are moved by whole turns into the joint limits where that is possible
and dropped where it is not.  Other geometries raise
[`NotAnalytic`][urdfkit.errors.NotAnalytic] with the reason.

How it is fast.  The N poses and their 8 branches are solved at once, as arrays of
shape (2, 2, 2, N): one axis per binary choice (joint 1's two roots, then the elbow
and the wrist flip in the order the family meets them) and the poses last, so that a
quantity that depends on the first choice only is computed on (2, 1, 1, N) and
broadcast.  Angles are carried as cosines and sines (the roots of ``a cos + b sin =
c`` and of an arccos give them algebraically) and turned into angles only for the
joint values.  The check is a forward kinematics of the URDF chain specialised to it:
with each revolute axis turned onto z by a constant rotation A (columns e1, e2, axis;
Rot(axis, q) = A Rz(q) A^T), the pose of the tip in the base is

    P_0 Rz(q_1) P_1 Rz(q_2) ... Rz(q_6) P_6

where each constant P_k is the product of the tree's joint origins between two moving
joints (fixed joints included) with those A's; entries within 1e-15 of 0 or +-1
count as exact, as in the tree's FK engine (it moves a pose by about 1e-16 m).  Each
factor Rz(q_k) P_k mixes two columns and applies a constant, on structure-of-arrays
columns; cos and sin of the returned q_k (after the whole-turn shifts) come from
tan(q_k / 2), which numpy evaluates several times faster than cos and sin.  Poses go
in chunks of 1,024 so that the working arrays stay in the cache, and the check writes
into buffers kept from one chunk to the next (fresh large arrays cost page faults).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..dh import DHTable, to_robot
from ..errors import (
    BAD_ARGUMENT,
    BAD_POSE,
    NOT_ANALYTIC,
    BadArgumentError,
    NotAnalytic,
    NotDHExpressible,
    URDFError,
)
from ..kinematics import KinematicTree, neutral
from ..kinematics.tree import plane_basis
from ..model import Robot
from ..model._services import provide
from ..model.joint_types import JointKind, joint_spec

__all__ = ["AnalyticIK", "analytic"]

F64 = NDArray[np.float64]
Bool = NDArray[np.bool_]
Family = Literal["spherical-wrist", "three-parallel"]

#: How close a DH parameter must be to the value a family needs (m or rad).
_GEOM_TOL = 1e-7
#: Slack on |cos| <= 1 before a root counts as missing.
_ROOT_SLACK = 1e-12
#: Two branches of a pose closer than this in every joint (rad) are one solution.
_SAME = 1e-9
#: Constant entries this close to 0 or +-1 are taken as exact in the FK check.
_EXACT = 1e-15
#: Poses solved together: their (2, 2, 2, n) working arrays stay in the cache.
_CHUNK = 1024
#: A branch this close to the pose (max entry, m and rad) but not within tol is polished.
_POLISH_FROM = 1e-6
#: Three parallel axes: below this |sin(phi5)| axes 4 and 6 count as aligned and
#: joint 6 is set to 0.
_WRIST_FLAT = 1e-12

_TWO_PI = 2.0 * math.pi
# The sign of each binary choice, on its axis of the (2, 2, 2, N) branch arrays.
_S1 = np.array([1.0, -1.0]).reshape(2, 1, 1, 1)
_S2 = np.array([1.0, -1.0]).reshape(1, 2, 1, 1)
_S3 = np.array([1.0, -1.0]).reshape(1, 1, 2, 1)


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


_EYE4 = np.eye(4)


def _is_identity(T: F64) -> bool:
    return bool(np.array_equal(T, _EYE4))


def _cos_sin(x: F64) -> tuple[F64, F64]:
    """cos x and sin x from t = tan(x / 2): (1 - t^2) / (1 + t^2) and 2 t / (1 + t^2)."""
    t = np.tan(0.5 * x)
    t2 = t * t
    d = 1.0 / (1.0 + t2)
    return (1.0 - t2) * d, (t + t) * d


def _two_angles(a: F64, b: F64, c: F64) -> tuple[F64, F64, F64, Bool]:
    """Both roots phi of a cos(phi) + b sin(phi) = c on a first axis of two, with their
    cosines and sines, and whether they exist: (phi, cos, sin, ok), (2, 1, 1, N)."""
    r = np.sqrt(a * a + b * b)
    pos = r > 0.0
    r = np.where(pos, r, 1.0)
    ratio = c / r
    ok = pos & (np.abs(ratio) <= 1.0 + _ROOT_SLACK)
    co = np.clip(ratio, -1.0, 1.0)
    so = np.sqrt(1.0 - co * co)
    cb, sb = a / r, b / r
    phi = np.arctan2(b, a) + _S1 * np.arccos(co)
    return phi, cb * co - _S1 * (sb * so), sb * co + _S1 * (cb * so), np.broadcast_to(ok, phi.shape)


@dataclass(frozen=True, slots=True, eq=False)
class _Geom:
    """The DH parameters of a family and the constants its closed form uses."""

    d: F64
    a: F64
    sa: F64
    ca: F64
    off: F64
    L1: F64
    L6i: F64
    C: tuple[F64, F64, F64]
    #: cos(alpha_2), cos(alpha_3) rounded to +-1: a parallel axis may point either way.
    e2: float
    e3: float

    @staticmethod
    def of(d: F64, a: F64, al: F64) -> _Geom:
        sa, ca = np.sin(al), np.cos(al)
        # Frame 6's origin moved back along the last row: Rx(al6)^T (a6, 0, d6).
        off = np.array([a[5], sa[5] * d[5], ca[5] * d[5]])
        L1, L4, L5 = (_inv(_link(d[k], a[k], al[k])) for k in (0, 3, 4))
        # Three parallel axes: L5^-1 Rz(-phi5) L4^-1 applied to e_x (a direction) and
        # the origin (a point) is cos(phi5) C_c + sin(phi5) C_s + C_1, as (3, 2).
        v = np.stack([L4[:3, 0], L4[:3, 3]], axis=1)
        Cc = L5[:3, :3] @ v
        Cs = L5[:3, :3] @ np.stack([v[1], -v[0], np.zeros(2)])
        C1 = L5[:3, :3] @ np.stack([np.zeros(2), np.zeros(2), v[2]])
        C1[:, 1] += L5[:3, 3]
        return _Geom(d=d, a=a, sa=sa, ca=ca, off=off, L1=L1,
                     L6i=_inv(_link(d[5], a[5], al[5])), C=(Cc, Cs, C1),
                     e2=1.0 if ca[1] > 0 else -1.0, e3=1.0 if ca[2] > 0 else -1.0)


def _joint1(g: _Geom, p: F64, h: float) -> tuple[F64, F64, F64, Bool]:
    """phi1 such that the component of p - o1 along axis 2 is h (two roots)."""
    # sin(al1) (sin(phi) px - cos(phi) py) = h - cos(al1) (pz - d1)
    return _two_angles(-g.sa[0] * p[1], g.sa[0] * p[0], h - g.ca[0] * (p[2] - g.d[0]))


def _rot_t(c: Any, s: Any, v: F64) -> F64:
    """Rz(phi)^T v for the cosine and sine of phi, v (3, ...) its components."""
    x, y = c * v[0] + s * v[1], c * v[1] - s * v[0]
    out = np.empty((3,) + x.shape)
    out[0], out[1], out[2] = x, y, v[2]
    return out


def _wrist(g: _Geom, T: F64) -> tuple[list[F64], Bool]:
    """Spherical wrist: the DH angles (broadcastable to (2, 2, 2, N)) and which exist,
    for T (4, 4, N) the entries of the poses of DH frame 6 in frame 0."""
    d, a, sa, ca = g.d, g.a, g.sa, g.ca
    R, p = T[:3, :3], T[:3, 3]
    pw = p - (R[:, 0] * g.off[0] + R[:, 1] * g.off[1] + R[:, 2] * g.off[2])  # wrist centre
    # With alpha_2 = pi axis 3 points against axis 2: Rx(pi) Rz(phi) = Rz(-phi) Rx(pi).
    e2 = g.e2
    h = d[1] + e2 * (d[2] + ca[2] * d[3])
    phi1, c1, s1, ok = _joint1(g, pw, h)
    # The wrist centre in frame 1, then the planar two-link problem: links a2 and
    # (a3, -sin(al3) d4).
    dx, dy, dz = pw[0] - a[0] * c1, pw[1] - a[0] * s1, pw[2] - d[0]
    px = c1 * dx + s1 * dy
    py = ca[0] * (c1 * dy - s1 * dx) + sa[0] * dz
    l3x, l3y = a[2], -e2 * sa[2] * d[3]
    l3 = math.hypot(l3x, l3y)
    beta = math.atan2(l3y, l3x)
    denom = 2.0 * a[1] * l3
    if denom == 0.0:
        ok = np.zeros_like(ok)
        denom = 1.0
    cg = (px * px + py * py - (a[1] ** 2 + l3 ** 2)) / denom
    ok = ok & (np.abs(cg) <= 1.0 + _ROOT_SLACK)
    cg = np.clip(cg, -1.0, 1.0)
    sg = _S2 * np.sqrt(1.0 - cg * cg)                         # (2, 2, 1, N)
    gamma = _S2 * np.arccos(cg)
    phi3 = e2 * (gamma - beta)
    phi2 = np.arctan2(py, px) - np.arctan2(l3 * sg, a[1] + l3 * cg)
    c2, s2 = _cos_sin(phi2)
    c3, s3 = _cos_sin(phi3)
    # R03^T B for the columns B of R06 Rx(al6)^T (M = R36 Rx(al6)^T), as (3, 3, ...):
    # components, then the columns.
    B = np.empty((3, 3, 1, 1, 1, T.shape[-1]))
    B[:, 0, 0, 0, 0] = R[:, 0]
    B[:, 1, 0, 0, 0] = ca[5] * R[:, 1] - sa[5] * R[:, 2]
    B[:, 2, 0, 0, 0] = sa[5] * R[:, 1] + ca[5] * R[:, 2]
    v = B
    for c, s, k in ((c1, s1, 0), (c2, s2, 1), (c3, s3, 2)):
        v = _rot_t(c, s, v)
        v[1], v[2] = ca[k] * v[1] + sa[k] * v[2], ca[k] * v[2] - sa[k] * v[1]
    m0, m1, m2 = v[0, 2], v[1, 2], v[2, 2]
    m20, m21 = v[2, 0], v[2, 1]
    # Both (phi4, phi5, phi6) with Rz(phi4) Rx(al4) Rz(phi5) Rx(al5) Rz(phi6) = M.
    s4, c4, s5, c5 = sa[3], ca[3], sa[4], ca[4]
    cf5 = (c4 * c5 - m2) / (s4 * s5)
    ok = ok & (np.abs(cf5) <= 1.0 + _ROOT_SLACK)
    cf5 = np.clip(cf5, -1.0, 1.0)
    sf5 = _S3 * np.sqrt(1.0 - cf5 * cf5)                      # sin(phi5), (2, 2, 2, N)
    phi5 = _S3 * np.arccos(cf5)
    phi4 = np.arctan2(m1, m0) - np.arctan2(-c4 * s5 * cf5 - s4 * c5, s5 * sf5)
    phi6 = np.arctan2(c5 * s4 * cf5 + s5 * c4, s4 * sf5) - np.arctan2(m21, m20)
    return [phi1, phi2, phi3, phi4, phi5, phi6], ok


def _parallel(g: _Geom, T: F64) -> tuple[list[F64], Bool]:
    """Three parallel axes: the DH angles (broadcastable to (2, 2, 2, N)) and which
    exist, for T (4, 4, N) the entries of the poses of DH frame 6 in frame 0."""
    d, a, sa, ca = g.d, g.a, g.sa, g.ca
    R, p = T[:3, :3], T[:3, 3]
    p5 = p - (R[:, 0] * g.off[0] + R[:, 1] * g.off[1] + R[:, 2] * g.off[2])  # joint 5
    # With alpha_2 or alpha_3 = pi the parallel axes alternate in sense:
    # Rx(pi) Rz(phi) = Rz(-phi) Rx(pi); e23 is the sense of axis 4 against axis 2.
    e2, e23 = g.e2, g.e2 * g.e3
    h = d[1] + e2 * d[2] + e23 * (d[3] + ca[3] * d[4])
    phi1, c1, s1, ok = _joint1(g, p5, h)
    z1 = [e23 * s1 * sa[0], -e23 * c1 * sa[0], e23 * ca[0]]   # axis 4 in the base
    z6 = R[:, 1] * sa[5] + R[:, 2] * ca[5]                    # axis 6 in the base
    s4, c4, s5, c5 = sa[3], ca[3], sa[4], ca[4]
    cf5 = (c4 * c5 - (z1[0] * z6[0] + z1[1] * z6[1] + z1[2] * z6[2])) / (s4 * s5)
    ok = ok & (np.abs(cf5) <= 1.0 + _ROOT_SLACK)
    cf5 = np.clip(cf5, -1.0, 1.0)
    sf5 = _S2 * np.sqrt(1.0 - cf5 * cf5)                      # sin(phi5), (2, 2, 1, N)
    phi5 = _S2 * np.arccos(cf5)
    # y: axis 4 seen from frame 6 (before Rz(phi6)), Rx(al6) R6^T z1.
    u = [R[0, k] * z1[0] + R[1, k] * z1[1] + R[2, k] * z1[2] for k in range(3)]
    y0, y1 = u[0], ca[5] * u[1] - sa[5] * u[2]
    # w = Rx(al5)^T Rz(phi5)^T Rx(al4)^T e_z
    wx, wy = s4 * sf5, s4 * c5 * cf5 + c4 * s5
    phi6 = np.where(np.abs(sf5) < _WRIST_FLAT, 0.0, np.arctan2(wy, wx) - np.arctan2(y1, y0))
    c6, s6 = _cos_sin(phi6)
    # K = T01^-1 T06 T56^-1 T45^-1 L4^-1 = A2 A3 Rz(phi4) (planar): its first column
    # and its origin (3, 2, ...), right to left, T56^-1 = L6^-1 Rz(-phi6).
    Cc, Cs, C1 = (x.reshape(3, 2, 1, 1, 1, 1) for x in g.C)
    V = Cc * cf5 + Cs * sf5 + C1                               # L5^-1 Rz(-phi5) L4^-1
    V = _rot_t(c6, s6, V)                                      # Rz(-phi6)
    G = np.einsum("ikn,kj->ijn", T[:3], g.L6i)                # T06 L6^-1, (3, 4, N)
    Gk = G.reshape(3, 4, 1, 1, 1, 1, -1)
    W = Gk[:, 0] * V[0] + Gk[:, 1] * V[1] + Gk[:, 2] * V[2]
    W[:, 1] += Gk[:, 3, 0]
    W = _rot_t(c1, s1, W)                                      # Rz(-phi1)
    L1 = g.L1
    K0 = L1[0, 0] * W[0] + L1[0, 1] * W[1] + L1[0, 2] * W[2]
    K1 = L1[1, 0] * W[0] + L1[1, 1] * W[1] + L1[1, 2] * W[2]
    k00, k10 = K0[0], K1[0]
    px, py = K0[1] + L1[0, 3], K1[1] + L1[1, 3]
    c3 = (px * px + py * py - (a[1] ** 2 + a[2] ** 2)) / (2.0 * a[1] * a[2])
    ok = ok & (np.abs(c3) <= 1.0 + _ROOT_SLACK)
    c3 = np.clip(c3, -1.0, 1.0)
    # The planar three-link problem in the angles phi2, e2 phi3, e23 phi4.
    psi3 = _S3 * np.arccos(c3)                                # (2, 2, 2, N)
    s3 = _S3 * np.sqrt(1.0 - c3 * c3)
    phi2 = np.arctan2(py, px) - np.arctan2(a[2] * s3, a[1] + a[2] * c3)
    phi3 = e2 * psi3
    phi4 = e23 * (np.arctan2(k10, k00) - phi2 - psi3)
    return [phi1, phi2, phi3, phi4, phi5, phi6], ok


# -- the check: forward kinematics of the URDF chain ------------------------------------

def _snap(x: F64) -> F64:
    out: F64 = x.copy()
    for v in (0.0, 1.0, -1.0):
        out[np.abs(out - v) <= _EXACT] = v
    return out


def _signed_permutation(R: F64) -> tuple[tuple[int, ...], tuple[float, ...]] | None:
    """(k_j, R[k_j, j]) for each column j when R only permutes and negates axes."""
    rows: list[int] = []
    for j in range(3):
        nz = np.flatnonzero(R[:, j])
        if len(nz) != 1 or abs(R[nz[0], j]) != 1.0:
            return None
        rows.append(int(nz[0]))
    return tuple(rows), tuple(float(R[k, j]) for j, k in enumerate(rows))


@dataclass(frozen=True, slots=True, eq=False)
class _Chain:
    """The URDF chain from base to tip as P_0 Rz(q_1) P_1 ... Rz(q_6) P_6 (see the module
    docstring): ``consts`` holds the seven constants' first three rows (3, 4)."""

    consts: tuple[F64, ...]
    joints: tuple[str, ...]
    perms: tuple[tuple[tuple[int, ...], tuple[float, ...]] | None, ...]

    @staticmethod
    def of(tree: KinematicTree, base: str, tip: str) -> _Chain:
        pre = np.eye(4)
        consts: list[F64] = []
        moving: list[str] = []
        for name in tree.chain(base, tip):
            j = tree.joint_index(name)
            kind = joint_spec(tree.joint_types[j]).kind
            pre = pre @ tree.X_PJ[j]
            if kind is JointKind.FIXED:
                continue
            if kind is not JointKind.ROTATION or tree.q_index[j] < 0:
                raise NotAnalytic(f"joint {name!r} of the chain is not an independent "
                                  "revolute joint", code=NOT_ANALYTIC)
            A = np.eye(4)
            A[:3, :3] = plane_basis(tree.axis[j])
            consts.append(pre @ A)
            pre = A.T.copy()
            moving.append(name)
        consts.append(pre)
        snapped = tuple(_snap(P[:3]) for P in consts)
        return _Chain(consts=snapped, joints=tuple(moving),
                      perms=tuple(_signed_permutation(P[:, :3]) for P in snapped[1:]))

    def error(self, q: list[F64], target: F64, ws: dict[Any, F64] | None = None) -> F64:
        """max |FK(q) - target| over the pose entries, for joint values q (arrays that
        broadcast to one shape S) and target (4, 3, ...), its columns, broadcasting with S."""
        M, N = self._pose(q, ws)
        np.subtract(M, target, out=N)
        np.abs(N, out=N)
        err: F64 = N.max(axis=(0, 1))
        return err

    def pose(self, q: list[F64]) -> F64:
        """FK(q) as its four columns (4, 3, S), a new array."""
        out: F64 = self._pose(q, None)[0].copy()
        return out

    def _pose(self, q: list[F64], ws: dict[Any, F64] | None) -> tuple[F64, F64]:
        """FK(q) as (4, 3, S) columns in a buffer of ``ws``, and a second buffer.

        The pose is held as its four columns (4, 3, S).  Rz(q) mixes the first two; a
        constant whose rotation only permutes and negates axes (rpy multiples of pi/2,
        common) moves columns and adds its translation, any other is one (4, 3) by
        (3, 3 S) product.  Every step writes into buffers of ``ws`` (kept by the caller
        across chunks of one call): fresh large arrays cost page faults."""
        S = np.broadcast_shapes(*(x.shape for x in q))
        ws = {} if ws is None else ws
        key = ("fk", S)
        if key not in ws:
            ws[key] = np.empty((3, 4, 3) + S)
            ws[key + ("tmp",)] = np.empty((3,) + S)
        buf, tmp = ws[key], ws[key + ("tmp",)]
        M, N, Y = buf[0], buf[1], buf[2][:3]
        np.copyto(M, self.consts[0].T.reshape((4, 3) + (1,) * len(S)))
        for qk, P, perm in zip(q, self.consts[1:], self.perms, strict=True):
            c, s = _cos_sin(qk)
            # The columns of M Rz(q): (c m0 + s m1, c m1 - s m0, m2).
            np.multiply(c, M[0], out=Y[0])
            np.multiply(s, M[1], out=tmp)
            Y[0] += tmp
            np.multiply(c, M[1], out=Y[1])
            np.multiply(s, M[0], out=tmp)
            Y[1] -= tmp
            Y[2] = M[2]
            # (M Rz(q)) P into N.
            if perm is not None:
                for j, (k, f) in enumerate(zip(perm[0], perm[1], strict=True)):
                    if f > 0:
                        N[j] = Y[k]
                    else:
                        np.negative(Y[k], out=N[j])
                N[3] = M[3]
                for k in range(3):
                    if P[k, 3] != 0.0:
                        np.multiply(Y[k], float(P[k, 3]), out=tmp)
                        N[3] += tmp
            else:
                np.matmul(P.T, Y.reshape(3, -1), out=N.reshape(4, -1))
                N[3] += M[3]
            M, N = N, M
        return M, N


# -- the solver ------------------------------------------------------------------------

@dataclass(frozen=True, slots=True, eq=False)
class AnalyticIK:
    """A closed-form IK solver for one chain; build it with [`analytic`][urdfkit.ik.analytic]
    or [`DHTable.ik`][urdfkit.dh.DHTable.ik].

    Attributes:
        family: ``"spherical-wrist"`` or ``"three-parallel"``.
        table: The chain's DH table (standard convention).
        joints: The chain's six joint names, the columns of each solution.
        base_link: The frame the poses are given in.
        tip_link: The link placed at the pose.
        tol: The FK check every returned solution passes: the largest entry of the
            difference of the chain's tip pose and the target (m, and unitless for the
            rotation entries, which bounds the rotation error in rad).
        checked_against: ``"urdf"``: the check is the FK of the URDF chain the table
            was extracted from; ``"table"``: the table has no robot behind it (built by
            hand, read from JSON, or edited), and the check is the FK of the URDF
            chain [`to_robot`][urdfkit.dh.to_robot] makes of it, which is the table's
            own FK (then ``base_link`` and ``tip_link`` name that robot's links).
    """

    family: Family
    table: DHTable
    joints: tuple[str, ...]
    base_link: str
    tip_link: str
    tol: float
    checked_against: Literal["urdf", "table"]
    _tree: KinematicTree
    _cols: NDArray[np.int64]
    _lo: F64
    _hi: F64
    _chain: _Chain
    _geom: _Geom
    _theta: F64
    _base_inv: F64
    _tool_inv: F64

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

    def solve_batch(self, T: ArrayLike) -> tuple[F64, Bool]:
        """All solutions for poses (N, 4, 4): ``q`` (N, 8, 6), NaN where a branch has
        no valid solution, and ``valid`` (N, 8)."""
        a = np.asarray(T, dtype=np.float64)
        if a.ndim != 3 or a.shape[1:] != (4, 4) or not np.all(np.isfinite(a)):
            raise BadArgumentError(f"solve_batch takes finite poses (N, 4, 4), got shape "
                                   f"{a.shape}", code=BAD_POSE)
        N = a.shape[0]
        q = np.full((N, 8, 6), np.nan)
        valid = np.zeros((N, 8), dtype=bool)
        # In chunks, so that the (2, 2, 2, n) working arrays stay in the cache, and with
        # the largest of them kept from one chunk to the next.
        ws: dict[Any, F64] = {}
        for i in range(0, N, _CHUNK):
            self._solve_chunk(a[i:i + _CHUNK], q[i:i + _CHUNK], valid[i:i + _CHUNK], ws)
        return q, valid

    def _solve_chunk(self, a: F64, q_out: F64, v_out: Bool, ws: dict[Any, F64]) -> None:
        n = a.shape[0]
        shape = (2, 2, 2, n)
        with np.errstate(all="ignore"):
            # The pose of the last DH frame in the first one's base, as (4, 4, n) entries.
            # (An identity base or tool, the usual case, is not multiplied in.)
            B = a if _is_identity(self._base_inv) else self._base_inv @ a
            B = B if _is_identity(self._tool_inv) else B @ self._tool_inv
            T06 = np.ascontiguousarray(B.transpose(1, 2, 0))
            solver = _wrist if self.family == "spherical-wrist" else _parallel
            phi, ok = solver(self._geom, T06)
            q, valid = self._joint_values(phi, ok)
            valid = np.broadcast_to(valid, shape)
            # The check against the URDF chain, on the candidates only when few are left.
            target = np.ascontiguousarray(a[:, :3, :].transpose(2, 1, 0))   # (4, 3, n)
            if valid.mean() < 0.5:
                idx = np.nonzero(valid)
                err = np.full(shape, np.inf)
                err[idx] = self._chain.error([np.broadcast_to(v, shape)[idx] for v in q],
                                             target[:, :, idx[3]], ws)
            else:
                err = np.where(valid, self._chain.error(q, target.reshape(4, 3, 1, 1, 1, n),
                                                        ws), np.inf)
            good = err <= self.tol
            # Near a singularity an arccos loses digits: a branch that misses the check by
            # a little gets Gauss-Newton steps on the URDF chain, then the check again.
            near = (err > self.tol) & (err < _POLISH_FROM)
            if near.any():
                q = [np.array(np.broadcast_to(v, shape)) for v in q]
                idx = np.nonzero(near)
                qs, ok_p = self._polish(np.stack([v[idx] for v in q], axis=-1),
                                        target[:, :, idx[3]])
                for k in range(6):
                    q[k][idx] = qs[:, k]
                good[idx] = ok_p
        if ("Q", n) not in ws:
            ws["Q", n] = np.empty((6,) + shape)
        Q = ws["Q", n]
        for k in range(6):
            Q[k] = q[k]
        Q8 = Q.reshape(6, 8, n)
        v8 = good.reshape(8, n)
        v8 = v8 & ~_duplicates(Q8, v8)
        v_out[:] = v8.T
        q_out[:] = Q8.transpose(2, 1, 0)
        np.copyto(q_out, np.nan, where=~v_out[..., None])

    def full(self, solutions: ArrayLike, q: ArrayLike | None = None) -> F64:
        """Solutions (..., 6) as whole-robot configurations (..., dof): the other
        joints from ``q`` (default neutral)."""
        s = np.asarray(solutions, dtype=np.float64)
        base = neutral(self._tree) if q is None else np.asarray(q, dtype=np.float64)
        out: F64 = np.broadcast_to(base, s.shape[:-1] + (self._tree.dof,)).copy()
        out[..., self._cols] = s
        return out

    def _polish(self, qs: F64, target: F64) -> tuple[F64, Bool]:
        """Three Gauss-Newton steps on the chain's FK (central differences) for joint
        values qs (K, 6) and targets (4, 3, K); the new values and which pass the check
        inside the limits."""
        h = 1e-6
        for _ in range(3):
            r = (self._chain.pose(list(qs.T)) - target).reshape(12, -1).T       # (K, 12)
            J = np.empty(r.shape + (6,))
            for k in range(6):
                dq = np.zeros(6)
                dq[k] = h
                plus = self._chain.pose(list((qs + dq).T))
                minus = self._chain.pose(list((qs - dq).T))
                J[:, :, k] = ((plus - minus) / (2.0 * h)).reshape(12, -1).T
            qs = qs - (np.linalg.pinv(J, rcond=1e-10) @ r[..., None])[..., 0]
        free = ~(np.isfinite(self._lo) | np.isfinite(self._hi))   # kept in [-pi, pi)
        qs[:, free] -= _TWO_PI * np.floor((qs[:, free] + math.pi) * (1.0 / _TWO_PI))
        err = self._chain.error(list(qs.T), target)
        inside = np.all((qs >= self._lo) & (qs <= self._hi), axis=-1)
        return qs, (err <= self.tol) & inside

    def _joint_values(self, phi: list[F64], ok: Bool) -> tuple[list[F64], Bool]:
        """DH angles to joint values, wrapped to [-pi, pi) and moved by a whole turn
        into the limits where that is possible; and which are (still) valid."""
        out = []
        for k in range(6):
            v = phi[k] - self._theta[k]
            v = v - _TWO_PI * np.floor((v + math.pi) * (1.0 / _TWO_PI))
            lo, hi = float(self._lo[k]), float(self._hi[k])
            if math.isfinite(lo) or math.isfinite(hi):
                v = np.where(v < lo, v + _TWO_PI, np.where(v > hi, v - _TWO_PI, v))
                ok = ok & (v >= lo) & (v <= hi)
            out.append(v)
        return out, ok


#: Positive weights of the joints in a branch's signature (duplicates have the same one).
_SIG = np.array([1.0, 0.7071, 0.5774, 0.4472, 0.3780, 0.3015])


def _duplicates(Q: F64, valid: Bool) -> Bool:
    """Branches (8, n) that repeat an earlier valid branch of the same pose to _SAME in
    every joint (at singularities), for joint values Q (6, 8, n): pairs whose weighted
    sums of joint values differ by more than the weights' sum times _SAME cannot repeat
    each other, and only the poses with a closer pair are compared joint by joint."""
    sig = Q[0] * _SIG[0]                                                   # (8, n)
    for k in range(1, 6):
        sig = sig + Q[k] * _SIG[k]
    later, earlier = np.triu_indices(8, 1)[::-1]
    near = np.abs(sig[later] - sig[earlier]) <= _SIG.sum() * _SAME * (1 + 1e-6) + 1e-12
    near &= valid[earlier]
    dup = np.zeros(valid.shape, dtype=bool)
    poses = np.nonzero(near.any(axis=0))[0]
    if len(poses):
        sub, ok = Q[:, :, poses], valid[:, poses]
        for i in range(1, 8):
            for j in range(i):
                dup[i, poses] |= ok[j] & (np.abs(sub[:, i] - sub[:, j]).max(axis=0) < _SAME)
    return dup


# -- building a solver -----------------------------------------------------------------

def _params(tb: DHTable) -> tuple[F64, F64, F64]:
    d = np.array([r.d for r in tb.rows])
    a = np.array([r.a for r in tb.rows])
    al = np.array([r.alpha for r in tb.rows])
    return d, a, al


def _close(x: float, v: float) -> bool:
    return abs(x - v) <= _GEOM_TOL


def _family(tb: DHTable) -> Family:
    if len(tb.rows) != 6:
        raise NotAnalytic(f"the chain has {len(tb.rows)} joints; the closed forms are for "
                          "six", code=NOT_ANALYTIC)
    if any(t != "R" for t in tb.types):
        raise NotAnalytic("the closed forms are for six revolute joints; the chain has a "
                          "prismatic joint", code=NOT_ANALYTIC)
    if tb.coupled:
        raise NotAnalytic("the chain has mimic-coupled rows", code=NOT_ANALYTIC)
    if tb.convention != "standard":
        raise NotAnalytic("the closed forms read a standard-convention DH table; this one "
                          "is modified (extract it with convention='standard')",
                          code=NOT_ANALYTIC)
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
        "the chain is neither a spherical-wrist arm (alpha_2 = 0 or pi, a_4 = a_5 = d_5 = 0) nor "
        "a three-parallel-axes arm (alpha_2, alpha_3 = 0 or pi, a_4 = a_5 = 0); its DH table is "
        f"{tb.to_ets()}", code=NOT_ANALYTIC)


def _solver(table: DHTable, tree: KinematicTree, base: str, tip: str, tol: float,
            limits: bool, against: Literal["urdf", "table"]) -> AnalyticIK:
    if not (isinstance(tol, (int, float)) and 0.0 < tol < math.inf):
        raise BadArgumentError(f"tol must be a positive number (m and rad), got {tol!r}",
                               code=BAD_ARGUMENT)
    fam = _family(table)
    chain = _Chain.of(tree, base, tip)
    if len(chain.joints) != 6:
        raise NotAnalytic(f"the chain from {base!r} to {tip!r} has {len(chain.joints)} "
                          "moving joints; the closed forms are for six", code=NOT_ANALYTIC)
    cols = np.array([tree.joint_order.index(j) for j in chain.joints], dtype=np.int64)
    lo = np.asarray(tree.lower)[cols] if limits else np.full(6, -np.inf)
    hi = np.asarray(tree.upper)[cols] if limits else np.full(6, np.inf)
    return AnalyticIK(family=fam, table=table, joints=tuple(table.joint_names),
                      base_link=base, tip_link=tip, tol=float(tol), checked_against=against,
                      _tree=tree, _cols=cols, _lo=lo, _hi=hi, _chain=chain,
                      _geom=_Geom.of(*_params(table)),
                      _theta=np.array([r.theta for r in table.rows]),
                      _base_inv=_inv(np.asarray(table.base)),
                      _tool_inv=_inv(np.asarray(table.tool)))


def analytic(robot: Robot, base: str | None = None, tip: str | None = None, *,
             tol: float = 1e-9, limits: bool = True) -> AnalyticIK:
    """The closed-form IK solver of the 6-R chain from ``base`` to ``tip``.

    The same solver as ``robot.dh(base, tip).ik(tol=tol, limits=limits)``.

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
    try:
        table = robot.dh(base, tip, convention="standard")
    except NotDHExpressible as err:
        raise NotAnalytic(f"no DH table: {err}", code=NOT_ANALYTIC) from None
    t = robot.tree()
    return _solver(table, t, table.base_link or t.root, table.tip_link or tip or "", tol,
                   limits, "urdf")


def _table_ik(table: DHTable, *, tol: float = 1e-9, limits: bool = True) -> AnalyticIK:
    """``DHTable.ik``: the solver checked against the table's robot, or its own FK."""
    robot = table.source_robot
    if robot is not None and table.base_link and table.tip_link:
        if table.convention != "standard":
            return analytic(robot, table.base_link, table.tip_link, tol=tol, limits=limits)
        return _solver(table, robot.tree(), table.base_link, table.tip_link, tol, limits,
                       "urdf")
    _family(table)
    own = to_robot(table, visuals=False)
    return _solver(table, own.tree(), "base_link", "tool_link", tol, limits, "table")


def nearest_start(tree: KinematicTree, link: str, base: str | None, T: F64, Q0: F64, *,
                  required: bool) -> F64:
    """Starting configurations for the numeric solver: ``Q0`` (N, dof) with the joints of
    the chain from ``base`` to ``link`` set, for each target pose ``T`` (N, 4, 4) that
    has one, to its analytic solution nearest ``Q0`` (in limits, FK-verified).

    The solver is built once per tree and chain.  When the chain has no closed form,
    ``required`` raises [`NotAnalytic`][urdfkit.errors.NotAnalytic]; otherwise ``Q0`` is
    returned as it is.
    """
    key = ("analytic-ik", base, link)
    got: AnalyticIK | URDFError | None = tree._cache.get(key)
    if got is None:
        try:
            got = analytic(tree.robot, base, link)
        except URDFError as err:
            got = err
        tree._cache[key] = got
    if isinstance(got, URDFError):
        if required:
            raise NotAnalytic(f"no closed form for the chain to {link!r}: {got}",
                              code=NOT_ANALYTIC) from None
        return Q0
    Q, valid = got.solve_batch(T)
    d = np.where(valid, np.square(Q - Q0[:, None, got._cols]).sum(axis=-1), np.inf)
    best = np.argmin(d, axis=1)
    has = valid.any(axis=1)
    out: F64 = Q0.copy()
    out[np.ix_(has, got._cols)] = Q[has, best[has]]
    return out


# DHTable.ik calls this (urdfkit.model._services).
provide("dh_ik", _table_ik)
