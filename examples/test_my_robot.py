"""Tests for a robot description: copy this file into your robot's repository.

Point ``URDF`` at your file and ``PACKAGES`` at the packages its ``package://`` meshes
live in, then run ``pytest``.  Each check fails with a message that lists every problem
with its file and line.  (As it stands it tests the planar arm that ships with urdfkit.)
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import urdfkit
from urdfkit.testing import (
    assert_joint_limits_sane,
    assert_meshes_resolve,
    assert_no_warnings,
    assert_pose_close,
    assert_valid,
)

HERE = Path(__file__).resolve().parent
URDF = HERE / "planar2_visual.urdf"  # your robot, e.g. HERE.parent / "urdf" / "arm.urdf"
PACKAGES: dict[str, Path] = {}  # e.g. {"arm_description": HERE.parent}


@pytest.fixture(scope="module")
def robot() -> urdfkit.Robot:
    return assert_valid(URDF, packages=PACKAGES)


def test_valid_under_the_strict_policy() -> None:
    # Every error and every warning fails, listed with file and line.
    assert_valid(URDF, strict=True, packages=PACKAGES)


def test_loads_without_warnings() -> None:
    assert_no_warnings(URDF, packages=PACKAGES)


def test_meshes_resolve() -> None:
    assert_meshes_resolve(URDF, packages=PACKAGES)


def test_joint_limits_are_sane(robot: urdfkit.Robot) -> None:
    assert_joint_limits_sane(robot)


def test_round_trip_through_the_writer(robot: urdfkit.Robot) -> None:
    assert urdfkit.loads(urdfkit.dumps(robot)) == robot


def test_expected_structure(robot: urdfkit.Robot) -> None:
    # What your robot must keep: its root, its joint order, its tool link.
    assert robot.root == "base_link"
    assert robot.joint_order == ("q1", "q2")
    assert robot.has_link("end")


# Poses you know independently: from the drawings, a measurement or a hand calculation.
# For the planar arm (two 1 m links about z) the tool is at
# (cos q1 + cos(q1 + q2), sin q1 + sin(q1 + q2), 0), turned by q1 + q2 about z.
KNOWN_POSES = [
    ([0.0, 0.0], [2.0, 0.0, 0.0]),
    ([0.0, math.pi / 4], [1 + math.sqrt(0.5), math.sqrt(0.5), 0.0]),
    ([math.pi / 2, -math.pi / 2], [1.0, 1.0, 0.0]),
]


@pytest.mark.parametrize(("q", "position"), KNOWN_POSES)
def test_tool_position(robot: urdfkit.Robot, q: list[float], position: list[float]) -> None:
    assert_pose_close(robot, q, "end", position, tol=1e-9)


def test_tool_pose_at_q_0_pi_4(robot: urdfkit.Robot) -> None:
    c = s = math.sqrt(0.5)  # rotation of 45 degrees about z
    expected = np.array([[c, -s, 0, 1 + c],
                         [s, c, 0, s],
                         [0, 0, 1, 0],
                         [0, 0, 0, 1]])
    assert_pose_close(robot, [0.0, math.pi / 4], "end", expected)


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q", "-p", "no:cacheprovider"]))
