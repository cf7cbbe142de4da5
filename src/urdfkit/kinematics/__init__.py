"""Kinematics: the compiled tree, configurations, forward kinematics, Jacobians, SE3.

The step after the document model.  [`KinematicTree`][urdfkit.kinematics.tree.KinematicTree] compiles a
[`Robot`][urdfkit.model.Robot] into arrays ([`urdfkit.kinematics.tree`][urdfkit.kinematics.tree]);
[`urdfkit.kinematics.configuration`][urdfkit.kinematics.configuration] reads a configuration written as text;
[`urdfkit.kinematics.forward`][urdfkit.kinematics.forward] computes poses and Jacobians for one configuration
or a batch; [`urdfkit.kinematics.se3`][urdfkit.kinematics.se3] converts poses to spatialmath ``SE3``.
Lengths are in metres, angles in radians.
"""

from __future__ import annotations

from .configuration import parse_configuration, parse_value, parse_values
from .forward import (
    GeometryPose,
    QLike,
    TreeLike,
    as_configuration,
    clamp,
    fk,
    fk_link,
    fk_links,
    geometry_poses,
    jacobian,
    neutral,
    random_configuration,
    relative,
    within_limits,
)
from .se3 import as_matrix, fk_se3, to_se3
from .tree import KinematicTree, plane_basis

__all__ = [
    "GeometryPose",
    "KinematicTree",
    "QLike",
    "TreeLike",
    "as_configuration",
    "as_matrix",
    "clamp",
    "fk",
    "fk_link",
    "fk_links",
    "fk_se3",
    "geometry_poses",
    "jacobian",
    "neutral",
    "parse_configuration",
    "parse_value",
    "parse_values",
    "plane_basis",
    "random_configuration",
    "relative",
    "to_se3",
    "within_limits",
]
