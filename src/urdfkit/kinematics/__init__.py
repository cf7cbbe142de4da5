"""Kinematics: the compiled tree, configurations, forward kinematics, Jacobians, SE3.

The step after the document model.  :class:`KinematicTree` compiles a
:class:`~urdfkit.model.Robot` into arrays (:mod:`urdfkit.kinematics.tree`);
:mod:`urdfkit.kinematics.configuration` reads a configuration written as text;
:mod:`urdfkit.kinematics.forward` computes poses and Jacobians for one configuration
or a batch; :mod:`urdfkit.kinematics.se3` converts poses to spatialmath ``SE3``.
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
