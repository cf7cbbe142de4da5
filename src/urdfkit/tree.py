"""The kinematic tree under its 0.1 name:
[`urdfkit.kinematics.tree`][urdfkit.kinematics.tree] is its home now.

Kept so that ``from urdfkit.tree import KinematicTree`` goes on working.
"""

from __future__ import annotations

from .kinematics.tree import JOINT_CODES, KinematicTree, plane_basis

__all__ = ["JOINT_CODES", "KinematicTree", "plane_basis"]
