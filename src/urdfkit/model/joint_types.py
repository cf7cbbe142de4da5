"""One table per joint type: everything the kinematics, DH and configuration code need.

Each URDF joint type has one [`JointSpec`][urdfkit.model.joint_types.JointSpec] in
[`JOINT_SPECS`][urdfkit.model.joint_types.JOINT_SPECS], keyed by its type name (so a
[`JointType`][urdfkit.model.JointType], a ``str`` enum, looks it up directly).  The
kinematic tree, both forward-kinematics engines, the Jacobians, DH extraction,
configuration parsing, random and neutral configurations, limits and the command line
read the spec instead of testing the type: adding a joint type is one enum member and
one entry here (see docs/architecture.md, "Adding a joint type").

Conventions, shared with [`urdfkit.kinematics.tree`][urdfkit.kinematics.tree]:

* a joint's motion ``M(q)`` is a pose of the child frame in the joint frame (the
  ``<origin>``), so X_PC = X_PJ @ M(q);
* ``axis`` is the joint's unit axis in the joint frame (the plane normal for a planar
  joint); a type without an axis ignores it;
* the motion subspace S is (6, nv), rows (v; omega), in the joint frame: column k is
  the velocity of the child frame's origin and its angular velocity per unit rate of
  velocity coordinate k.  For every type here S does not depend on q.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from enum import Enum
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._so3 import quat_to_matrix, scaled

__all__ = ["JOINT_SPECS", "JointKind", "JointSpec", "joint_spec", "plane_basis"]

F64 = NDArray[np.float64]


class JointKind(str, Enum):
    """How a joint moves, which selects the forward-kinematics fast path.

    ``ROTATION`` turns about the axis by one angle, ``TRANSLATION`` slides along it,
    ``COMPOUND`` applies the spec's general ``transform`` (several coordinates), and
    ``FIXED`` does not move.
    """

    FIXED = "fixed"
    ROTATION = "rotation"
    TRANSLATION = "translation"
    COMPOUND = "compound"


def plane_basis(normal: F64) -> F64:
    """The rotation whose columns are the in-plane basis (e1, e2) and the unit ``normal``.

    Planar joints translate along e1 and e2 and rotate about the normal; revolute and
    prismatic joints use the same rotation to move their axis onto z.  Rule: let k be
    the index of the largest ``|normal[i]|`` (the first on ties) and m = (k + 1) mod 3;
    e1 is the unit projection of the coordinate axis m onto the plane and e2 =
    normal x e1.  So a normal along +z gives e1 = x, e2 = y (the identity); +x gives
    (y, z); +y gives (z, x).

    Args:
        normal: A unit 3-vector.

    Returns:
        A (3, 3) rotation matrix [e1 e2 normal].
    """
    n = np.asarray(normal, dtype=np.float64)
    k = int(np.argmax(np.abs(n)))
    m = (k + 1) % 3
    e = np.zeros(3)
    e[m] = 1.0
    e1 = e - n[m] * n
    e1 /= math.sqrt(float(e1 @ e1))
    e2 = np.cross(n, e1)
    # Exact zeros where the normal is a coordinate axis (keeps constants sparse).
    for v in (e1, e2):
        v[np.abs(v) < 1e-17] = 0.0
    return np.column_stack([e1, e2, n])


# -- local transforms M(q): (..., nq) values and a (3,) axis -> (..., 4, 4) ------------

def _identity(values: F64) -> F64:
    out = np.zeros(values.shape[:-1] + (4, 4))
    out[..., 0, 0] = out[..., 1, 1] = out[..., 2, 2] = out[..., 3, 3] = 1.0
    return out


def _fixed(values: F64, axis: F64) -> F64:
    return _identity(values)


def _rotation(values: F64, axis: F64) -> F64:
    """Rot(axis, q) by Rodrigues: I + sin q K + (1 - cos q) K^2."""
    a = axis
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    t = values[..., 0, None, None]
    out = _identity(values)
    out[..., :3, :3] += np.sin(t) * K + (1.0 - np.cos(t)) * (K @ K)
    return out


def _translation(values: F64, axis: F64) -> F64:
    """Trans(q axis)."""
    out = _identity(values)
    out[..., :3, 3] = values[..., 0, None] * axis
    return out


def _planar(values: F64, axis: F64) -> F64:
    """Trans(x e1 + y e2) @ Rot(n, angle), (e1, e2, n) from `plane_basis`."""
    B = plane_basis(axis)
    out = _rotation(values[..., 2:3], axis)  # B Rz(angle) B^T = Rot(n, angle)
    out[..., :3, 3] = values[..., 0, None] * B[:, 0] + values[..., 1, None] * B[:, 1]
    return out


def _floating(values: F64, axis: F64) -> F64:
    """Trans(x, y, z) @ R(qx, qy, qz, qw), the quaternion normalized (zero: identity)."""
    out = _identity(values)
    out[..., :3, :3] = quat_to_matrix(values[..., 3:7])
    out[..., :3, 3] = values[..., :3]
    return out


# -- the same motions as rows (3, 4, n) over n configurations, for the batched engine --

def _planar_rows(values: F64, axis: F64) -> F64:
    """`_planar` with values (3, n): Rot(n, angle) = I + s K + (1 - c) K^2 entrywise."""
    B = plane_basis(axis)
    a = axis
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    K2 = K @ K
    s, c1 = np.sin(values[2]), 1.0 - np.cos(values[2])
    out = np.empty((3, 4, values.shape[1]))
    for i in range(3):
        for k in range(3):
            out[i, k] = (i == k) + K[i, k] * s + K2[i, k] * c1
        out[i, 3] = B[i, 0] * values[0] + B[i, 1] * values[1]
    return out


def _floating_rows(values: F64, axis: F64) -> F64:
    """`_floating` with values (7, n); the quaternion normalized (zero: identity)."""
    R = _quat_rows(values[3], values[4], values[5], values[6])
    out = np.empty((3, 4, values.shape[1]))
    for r in range(3):
        for c in range(3):
            out[r, c] = R[r][c]
    out[:, 3] = values[:3]
    return out


def _quat_rows(x: F64, y: F64, z: F64, w: F64) -> tuple[tuple[F64, F64, F64], ...]:
    """The rotation of quaternions (x, y, z, w), each of shape (n,), as rows of entries;
    normalized through 2 / |q|^2, a zero quaternion giving the identity."""
    with np.errstate(over="ignore"):  # an overflow to inf is what is looked for
        n2 = x * x + y * y + z * z + w * w
    good = (n2 > 1e-300) & (n2 < 1e300)
    if not good.all():  # |q|^2 overflows or underflows: scale by the largest |component|
        m = np.maximum(np.maximum(np.abs(x), np.abs(y)), np.maximum(np.abs(z), np.abs(w)))
        m = np.where(~good & (m > 0.0), m, 1.0)
        x, y, z, w = x / m, y / m, z / m, w / m
        n2 = x * x + y * y + z * z + w * w
    zero = n2 == 0.0
    s = 2.0 / np.where(zero, 1.0, n2)
    w = np.where(zero, 1.0, w)
    xs, ys, zs = x * s, y * s, z * s
    xx, yy, zz = x * xs, y * ys, z * zs
    xy, xz, yz = x * ys, x * zs, y * zs
    wx, wy, wz = w * xs, w * ys, w * zs
    return ((1.0 - (yy + zz), xy - wz, xz + wy),
            (xy + wz, 1.0 - (xx + zz), yz - wx),
            (xz - wy, yz + wx, 1.0 - (xx + yy)))


# -- the same motions applied in place to pose columns, for the batched engine ---------
# Y (4, 3, n): rows 0..2 of the four columns of a pose over n configurations, in the
# joint frame turned by the spec's constant `frame_fn` rotation A (the engine folds A
# into the pose before and A^T after); values (nq, n); work (4, 3, n) and t1, t2 (3, n)
# are scratch.  The kernel sets Y <- Y @ (A^T M A) without forming M.

def _planar_kernel(Y: F64, values: F64, work: F64, t1: F64, t2: F64) -> None:
    """In the plane basis M = Trans(x, y, 0) @ Rz(angle): two column updates, one turn."""
    Y0, Y1, Y3 = Y[0], Y[1], Y[3]
    np.multiply(Y0, values[0], out=t1)
    Y3 += t1
    np.multiply(Y1, values[1], out=t1)
    Y3 += t1
    # cos and sin from one tangent (numpy's sin and cos cost ten times a tan here):
    # t = tan(angle / 2), sin = 2t / (1 + t^2), cos = 2 / (1 + t^2) - 1.
    t = np.multiply(values[2], 0.5)
    np.tan(t, out=t)
    c = t * t
    c += 1.0
    np.divide(2.0, c, out=c)  # 2 / (1 + t^2)
    s = t * c
    c -= 1.0
    np.multiply(Y1, s, out=t1)
    np.multiply(Y0, s, out=t2)
    Y0 *= c
    Y1 *= c
    Y0 += t1                  # column 0: c Y0 + s Y1
    Y1 -= t2                  # column 1: c Y1 - s Y0


def _floating_kernel(Y: F64, values: F64, work: F64, t1: F64, t2: F64) -> None:
    """M = Trans(x, y, z) @ R(quaternion): three column updates, one 3x3 product."""
    Y3 = Y[3]
    for k in range(3):
        np.multiply(Y[k], values[k], out=t1)
        Y3 += t1
    R = _quat_rows(values[3], values[4], values[5], values[6])
    for col in range(3):
        T = work[col]
        np.multiply(Y[0], R[0][col], out=T)
        for k in (1, 2):
            np.multiply(Y[k], R[k][col], out=t1)
            T += t1
    Y[:3] = work[:3]


# -- motion subspaces S: (3,) axis -> (6, nv), rows (v; omega) ---------------------------

def _s_fixed(axis: F64) -> F64:
    return np.zeros((6, 0))


def _s_rotation(axis: F64) -> F64:
    S = np.zeros((6, 1))
    S[3:, 0] = axis
    return S


def _s_translation(axis: F64) -> F64:
    S = np.zeros((6, 1))
    S[:3, 0] = axis
    return S


def _s_planar(axis: F64) -> F64:
    B = plane_basis(axis)
    S = np.zeros((6, 3))
    S[:3, 0] = B[:, 0]
    S[:3, 1] = B[:, 1]
    S[3:, 2] = B[:, 2]
    return S


def _s_floating(axis: F64) -> F64:
    return np.eye(6)


#: Half-width of the range unlimited coordinates are drawn from, by unit: an angle
#: over one turn (rad), a length over [-1, 1] m; plain numbers (quaternion entries,
#: drawn as a unit quaternion instead) also over [-1, 1].
UNLIMITED_RANGE: Mapping[str, float] = MappingProxyType({"rad": math.pi, "m": 1.0, "": 1.0})


@dataclass(frozen=True, slots=True)
class JointSpec:
    """What one joint type is, for every consumer.

    Attributes:
        name: The URDF ``type`` attribute (``"revolute"``).
        code: The int8 code in [`KinematicTree.jtype`][urdfkit.kinematics.tree.KinematicTree].
        kind: How it moves; selects the forward-kinematics fast path.
        coordinates: Names of its configuration entries, in order (``nq`` of them).
        units: Unit of each entry: ``"rad"``, ``"m"`` or ``""`` (a plain number).
        nv: Degrees of freedom: velocity coordinates, Jacobian columns.
        neutral: The configuration block whose transform is the identity.
        has_axis: It reads ``<axis>`` (for planar, the plane normal).
        limited: ``<limit lower upper>`` bounds its one coordinate.
        quaternion: Index of the first of four entries that are a unit quaternion
            (x, y, z, w), or None.
        dh: A Denavit-Hartenberg row can express it (one rotation or translation along
            its axis).
        transform_fn: M(values (..., nq), unit axis (3,)) -> (..., 4, 4).
        subspace_fn: S(unit axis (3,)) -> (6, nv).
        rows_fn: The same motion for values as rows (nq, n): its top three rows
            (3, 4, n), entry (i, k) over the n configurations (the batched engine's
            layout); None: taken from ``transform_fn``.
        frame_fn: The constant rotation A (3, 3) of the unit axis in whose frame
            ``kernel_fn`` works (planar: `plane_basis`); None: the identity.
        kernel_fn: The batched engine's in-place update Y <- Y @ (A^T M A) of pose
            columns Y (4, 3, n) for values (nq, n), with scratch (4, 3, n), (3, n),
            (3, n); None: the engine applies ``transform_rows`` as a 3x3 product.
    """

    name: str
    code: int
    kind: JointKind
    coordinates: tuple[str, ...]
    units: tuple[str, ...]
    nv: int
    neutral: tuple[float, ...]
    has_axis: bool
    limited: bool
    quaternion: int | None
    dh: bool
    transform_fn: Callable[[F64, F64], F64]
    subspace_fn: Callable[[F64], F64]
    rows_fn: Callable[[F64, F64], F64] | None = None
    frame_fn: Callable[[F64], F64] | None = None
    kernel_fn: Callable[[F64, F64, F64, F64, F64], None] | None = None

    @property
    def nq(self) -> int:
        """Number of configuration entries."""
        return len(self.coordinates)

    def transform(self, values: ArrayLike, axis: ArrayLike = (1.0, 0.0, 0.0)) -> F64:
        """The motion M (..., 4, 4) for configuration blocks ``values`` (..., nq).

        ``axis`` is the unit axis in the joint frame (ignored without ``has_axis``).
        """
        v = np.asarray(values, dtype=np.float64)
        return self.transform_fn(v, np.asarray(axis, dtype=np.float64))

    def transform_rows(self, values: F64, axis: F64) -> F64:
        """The motion's top rows (3, 4, n) for values given as rows (nq, n)."""
        if self.rows_fn is not None:
            return self.rows_fn(values, axis)
        M = self.transform_fn(values.T, axis)
        return np.ascontiguousarray(M[:, :3, :].transpose(1, 2, 0))

    def motion_subspace(self, axis: ArrayLike = (1.0, 0.0, 0.0)) -> F64:
        """S (6, nv) in the joint frame, rows (v; omega) of the child frame's origin."""
        return self.subspace_fn(np.asarray(axis, dtype=np.float64))

    def moves(self, axis: ArrayLike) -> bool:
        """Whether a joint of this type with unit ``axis`` (zero: degenerate) moves."""
        if self.kind is JointKind.FIXED:
            return False
        return not self.has_axis or bool(np.any(np.asarray(axis)))

    def unlimited(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """Per entry, the range (lower, upper) drawn from when it has no finite limit."""
        half = tuple(UNLIMITED_RANGE[u] for u in self.units)
        return tuple(-h for h in half), half

    def normalize(self, values: F64) -> F64:
        """``values`` (..., nq) with any quaternion made unit (zero: identity), in place."""
        if self.quaternion is not None:
            s = self.quaternion
            qv = scaled(values[..., s:s + 4])  # no overflow for huge components
            n = np.linalg.norm(qv, axis=-1, keepdims=True)
            values[..., s:s + 4] = np.where(n > 0, qv / np.where(n > 0, n, 1.0),
                                            [0.0, 0.0, 0.0, 1.0])
        return values

    def random_quaternions(self, rng: np.random.Generator, batch: tuple[int, ...]) -> F64:
        """Uniform random unit quaternions (*batch, 4), (x, y, z, w)."""
        u = rng.standard_normal(batch + (4,))
        u /= np.linalg.norm(u, axis=-1, keepdims=True)
        return u


def _one_angle(name: str, code: int, limited: bool) -> JointSpec:
    return JointSpec(name, code, JointKind.ROTATION, ("angle",), ("rad",), 1, (0.0,),
                     has_axis=True, limited=limited, quaternion=None, dh=True,
                     transform_fn=_rotation, subspace_fn=_s_rotation)


_SPECS = (
    JointSpec("fixed", 0, JointKind.FIXED, (), (), 0, (), has_axis=False, limited=False,
              quaternion=None, dh=False, transform_fn=_fixed, subspace_fn=_s_fixed),
    _one_angle("revolute", 1, limited=True),
    _one_angle("continuous", 2, limited=False),
    JointSpec("prismatic", 3, JointKind.TRANSLATION, ("displacement",), ("m",), 1, (0.0,),
              has_axis=True, limited=True, quaternion=None, dh=True,
              transform_fn=_translation, subspace_fn=_s_translation),
    JointSpec("planar", 4, JointKind.COMPOUND, ("x", "y", "angle"), ("m", "m", "rad"), 3,
              (0.0, 0.0, 0.0), has_axis=True, limited=False, quaternion=None, dh=False,
              transform_fn=_planar, subspace_fn=_s_planar, rows_fn=_planar_rows,
              frame_fn=plane_basis, kernel_fn=_planar_kernel),
    JointSpec("floating", 5, JointKind.COMPOUND, ("x", "y", "z", "qx", "qy", "qz", "qw"),
              ("m", "m", "m", "", "", "", ""), 6, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
              has_axis=False, limited=False, quaternion=3, dh=False,
              transform_fn=_floating, subspace_fn=_s_floating, rows_fn=_floating_rows,
              kernel_fn=_floating_kernel),
)

JOINT_SPECS: Mapping[str, JointSpec] = MappingProxyType({s.name: s for s in _SPECS})
"""The spec of each joint type, by URDF type name (a `JointType` works as the key)."""


def joint_spec(joint_type: str) -> JointSpec:
    """The spec of a joint type (a [`JointType`][urdfkit.model.JointType] or its name)."""
    return JOINT_SPECS[joint_type]
