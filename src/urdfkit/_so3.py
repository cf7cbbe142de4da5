"""Rotation and homogeneous-transform helpers on plain numpy arrays (float64).

URDF's rpy is fixed-axis roll-pitch-yaw: R = Rz(yaw) @ Ry(pitch) @ Rx(roll).
Quaternions are (x, y, z, w), the order of URDF 1.1's ``quat_xyzw``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

F64 = NDArray[np.float64]


def rpy_to_matrix(rpy: ArrayLike) -> F64:
    """Rotation matrices ``(..., 3, 3)`` from roll, pitch, yaw ``(..., 3)`` in radians."""
    a = np.asarray(rpy, dtype=np.float64)
    r, p, y = a[..., 0], a[..., 1], a[..., 2]
    cr, sr = np.cos(r), np.sin(r)
    cp, sp = np.cos(p), np.sin(p)
    cy, sy = np.cos(y), np.sin(y)
    out = np.empty(a.shape[:-1] + (3, 3))
    out[..., 0, 0] = cy * cp
    out[..., 0, 1] = cy * sp * sr - sy * cr
    out[..., 0, 2] = cy * sp * cr + sy * sr
    out[..., 1, 0] = sy * cp
    out[..., 1, 1] = sy * sp * sr + cy * cr
    out[..., 1, 2] = sy * sp * cr - cy * sr
    out[..., 2, 0] = -sp
    out[..., 2, 1] = cp * sr
    out[..., 2, 2] = cp * cr
    return out


def scaled(v: F64) -> F64:
    """``v`` (..., n) divided by its largest |component| along the last axis where its
    squared norm would overflow or underflow float64 (a component of about 1e155 or
    more, or 1e-150 or less), so that normalizing it afterwards is exact in direction;
    other vectors, zero ones included, are returned as they are (the same object when
    none needs it)."""
    with np.errstate(over="ignore"):  # an overflow to inf is what is looked for
        n2 = np.sum(v * v, axis=-1, keepdims=True)
    good = (n2 > 1e-300) & (n2 < 1e300)
    if good.all():
        return v
    off = ~good & np.any(v != 0.0, axis=-1, keepdims=True)  # a zero vector stays zero
    m = np.max(np.abs(v), axis=-1, keepdims=True)
    out: F64 = np.where(off & (m > 0.0), v / np.where(m > 0.0, m, 1.0), v)
    return out


def quat_to_matrix(quat_xyzw: ArrayLike) -> F64:
    """Rotation matrices ``(..., 3, 3)`` from quaternions ``(..., 4)`` (x, y, z, w).

    Quaternions are normalized first (scaled by their largest component when their
    squared norm would overflow, so that (1e200, 0, 0, 0) is a half turn about x); an
    all-zero quaternion gives the identity, as urdfdom does.
    """
    q = scaled(np.asarray(quat_xyzw, dtype=np.float64))
    n = np.sqrt(np.sum(q * q, axis=-1, keepdims=True))
    zero = n[..., 0] == 0.0
    q = np.where(zero[..., None], np.array([0.0, 0.0, 0.0, 1.0]), q / np.where(n == 0.0, 1.0, n))
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty(q.shape[:-1] + (3, 3))
    out[..., 0, 0] = 1 - 2 * (y * y + z * z)
    out[..., 0, 1] = 2 * (x * y - z * w)
    out[..., 0, 2] = 2 * (x * z + y * w)
    out[..., 1, 0] = 2 * (x * y + z * w)
    out[..., 1, 1] = 1 - 2 * (x * x + z * z)
    out[..., 1, 2] = 2 * (y * z - x * w)
    out[..., 2, 0] = 2 * (x * z - y * w)
    out[..., 2, 1] = 2 * (y * z + x * w)
    out[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return out


def matrix_to_quat(R: ArrayLike) -> F64:
    """Unit quaternions ``(..., 4)`` (x, y, z, w) of rotation matrices ``(..., 3, 3)``,
    with w >= 0 (of the two signs, the one URDF files usually write).

    Shepperd's method, vectorized: each quaternion comes from the largest of w², x², y²
    and z² (from the trace and the diagonal), so no division is by a small number.
    """
    m = np.asarray(R, dtype=np.float64)
    d0, d1, d2 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    cand = np.stack([1 + d0 + d1 + d2, 1 + d0 - d1 - d2, 1 - d0 + d1 - d2,
                     1 - d0 - d1 + d2], axis=-1)  # 4 w², 4 x², 4 y², 4 z²
    k = np.argmax(cand, axis=-1)
    s = 2.0 * np.sqrt(np.maximum(np.take_along_axis(cand, k[..., None], -1)[..., 0], 0.0))
    a = m[..., 2, 1] - m[..., 1, 2]  # 4 w x
    b = m[..., 0, 2] - m[..., 2, 0]  # 4 w y
    c = m[..., 1, 0] - m[..., 0, 1]  # 4 w z
    e = m[..., 0, 1] + m[..., 1, 0]  # 4 x y
    f = m[..., 0, 2] + m[..., 2, 0]  # 4 x z
    g = m[..., 1, 2] + m[..., 2, 1]  # 4 y z
    rows = np.stack([
        np.stack([a, b, c, s * s / 4], -1),      # from w
        np.stack([s * s / 4, e, f, a], -1),      # from x
        np.stack([e, s * s / 4, g, b], -1),      # from y
        np.stack([f, g, s * s / 4, c], -1),      # from z
    ], -2)  # (..., 4 choices, 4 entries x y z w), each 4 * q_k * q
    q = np.take_along_axis(rows, k[..., None, None], -2)[..., 0, :] / s[..., None]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    out: F64 = np.where(q[..., 3:4] < 0.0, -q, q)
    return out


def matrix_to_rpy(R: ArrayLike) -> F64:
    """Roll, pitch, yaw ``(..., 3)`` with R = Rz(y) Ry(p) Rx(r); pitch in [-pi/2, pi/2].

    Accurate to a few ulp at and near gimbal lock (|pitch| = pi/2): roll comes from the
    last row, then yaw from R Rx(roll)^T = Rz(yaw) Ry(pitch), whose column y is
    (-sin yaw, cos yaw, 0) whatever the pitch, so yaw makes up exactly for the poorly
    determined roll.  (Taking roll and yaw separately from entries of size cos(pitch)
    loses 1e-16 / cos(pitch) in each, e.g. 6.8e-6 at 1e-11 from lock.)  At exact lock
    (cos pitch = 0) roll is 0 and yaw takes the whole angle.
    """
    m = np.asarray(R, dtype=np.float64)
    r21, r22 = m[..., 2, 1], m[..., 2, 2]
    cp = np.hypot(r21, r22)  # cos(pitch) >= 0, to an absolute ulp
    roll = np.where(cp > 0.0, np.arctan2(r21, r22), 0.0)
    pitch = np.arctan2(-m[..., 2, 0], cp)
    cr, sr = np.cos(roll), np.sin(roll)
    # Column y of R Rx(roll)^T: (-sin yaw, cos yaw, 0).
    k01 = m[..., 0, 1] * cr - m[..., 0, 2] * sr
    k11 = m[..., 1, 1] * cr - m[..., 1, 2] * sr
    yaw = np.arctan2(-k01, k11)
    return np.stack([roll, pitch, yaw], axis=-1)


def origin_matrix(xyz: Sequence[float], rpy: Sequence[float],
                  quat_xyzw: Sequence[float] | None = None) -> F64:
    """The 4x4 transform of an origin: translate by ``xyz`` (m), rotate by rpy or quaternion."""
    T = np.eye(4)
    if quat_xyzw is not None:
        T[:3, :3] = quat_to_matrix(quat_xyzw)
    elif rpy[0] != 0.0 or rpy[1] != 0.0 or rpy[2] != 0.0:
        T[:3, :3] = rpy_to_matrix(rpy)
    T[0, 3], T[1, 3], T[2, 3] = xyz
    return T


def axis_angle_matrix(axis: ArrayLike, angle: ArrayLike) -> F64:
    """Rotations ``(..., 3, 3)`` by ``angle`` (rad, ``(...)``) about unit ``axis`` (3,)."""
    k = np.asarray(axis, dtype=np.float64)
    t = np.asarray(angle, dtype=np.float64)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    K2 = K @ K
    s = np.sin(t)[..., None, None]
    c = np.cos(t)[..., None, None]
    out: F64 = np.eye(3) + s * K + (1.0 - c) * K2
    return out


def inverse_transform(T: ArrayLike) -> F64:
    """Inverse of rigid transforms ``(..., 4, 4)``."""
    a = np.asarray(T, dtype=np.float64)
    out = np.zeros_like(a)
    Rt = np.swapaxes(a[..., :3, :3], -1, -2)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, a[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out
