"""Inverse kinematics: numeric (every robot, batched) and analytic (from the DH table).

[`ik`][urdfkit.ik.ik] solves one target or N targets at once by damped least squares
on the geometric Jacobian, inside the joint limits, with restarts; ``robot.ik(...)``
calls it.  Lengths are in metres, angles in radians.  See docs/ik.md.
"""

from __future__ import annotations

from ..errors import NotAnalytic
from ._analytic import AnalyticIK, analytic
from ._numeric import IKResult, ik, rotation_error, rotation_log

__all__ = ["AnalyticIK", "IKResult", "NotAnalytic", "analytic", "ik", "rotation_error",
           "rotation_log"]
