"""A pose in its parent frame: `Origin` (xyz in metres, rpy in radians or a quaternion)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ._common import _LINE, Attrib, Vec3, Vec4, nan_equal
from .raw import RawElement

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

__all__ = ["Origin"]


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Origin:
    """A pose: translation ``xyz`` (m) then fixed-axis rotation.

    The rotation is ``rpy`` (rad), R = Rz(yaw)·Ry(pitch)·Rx(roll), unless
    ``quat_xyzw`` (URDF 1.1) is given, which then takes precedence.
    """

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    quat_xyzw: Vec4 | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE

    def matrix(self) -> NDArray[np.float64]:
        """The 4x4 homogeneous transform of this origin."""
        from .._so3 import origin_matrix

        return origin_matrix(self.xyz, self.rpy, self.quat_xyzw)

    @property
    def is_identity(self) -> bool:
        """True when the origin is exactly the identity pose."""
        if self.quat_xyzw is not None:
            q = self.quat_xyzw
            return self.xyz == (0.0, 0.0, 0.0) and q[0] == q[1] == q[2] == 0.0 and q[3] > 0
        return self.xyz == (0.0, 0.0, 0.0) and self.rpy == (0.0, 0.0, 0.0)
