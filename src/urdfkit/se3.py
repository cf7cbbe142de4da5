"""spatialmath ``SE3`` conversions under their 0.1 name: [`urdfkit.kinematics.se3`][urdfkit.kinematics.se3]
is their home now.

Kept so that ``from urdfkit.se3 import to_se3`` goes on working.
"""

from __future__ import annotations

from .kinematics.se3 import as_matrix, fk_se3, to_se3

__all__ = ["as_matrix", "fk_se3", "to_se3"]
