"""urdfkit.testing: each helper passes on good input and fails with a readable message."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from spatialmath import SE3

import urdfkit
from conftest import EXAMPLES, erd_file, load_quiet
from urdfkit.testing import (
    assert_joint_limits_sane,
    assert_meshes_resolve,
    assert_no_warnings,
    assert_pose_close,
    assert_valid,
    no_urdf_warnings,
)

PLANAR = EXAMPLES / "planar2.urdf"

# Line numbers matter: the messages must point at them.
BROKEN = """<?xml version="1.0"?>
<robot name="broken">
  <link name="a">
    <visual>
      <geometry><box size="1 1 1"/></geometry>
      <material name="m"><color rgba="1 0 0"/></material>
    </visual>
  </link>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="nowhere"/>
  </joint>
</robot>
"""
# line 6: the 3-value rgba (warning bad-rgba); line 9: the joint naming a missing link
# (error unknown-link).

WARN_ONLY = """<robot name="w">
  <link name="a">
    <visual>
      <geometry><sphere radius="-1"/></geometry>
    </visual>
  </link>
</robot>
"""
# line 4: a negative radius (warning bad-size) and nothing else.


def write(tmp_path: Path, text: str, name: str = "robot.urdf") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# -- assert_valid ------------------------------------------------------------------------

def test_valid_passes_and_returns_robot() -> None:
    robot = assert_valid(PLANAR)
    assert isinstance(robot, urdfkit.Robot)
    assert robot.name == "planar2"


def test_valid_lists_every_diagnostic(tmp_path: Path) -> None:
    path = write(tmp_path, BROKEN)
    with pytest.raises(AssertionError) as info:
        assert_valid(path)
    lines = str(info.value).splitlines()
    assert "is not a valid URDF (strict policy)" in lines[0]
    assert "1 error, 1 warning" in lines[0]
    body = "\n".join(lines[1:])
    assert f"{path}:6: warning: [bad-rgba]" in body
    assert f"{path}:9: error: [unknown-link]" in body
    assert len(lines) == 3


def test_valid_lenient_ignores_warnings(tmp_path: Path) -> None:
    assert_valid(write(tmp_path, WARN_ONLY), strict=False)
    with pytest.raises(AssertionError, match=r"robot.urdf:4: warning: \[bad-size\]"):
        assert_valid(write(tmp_path, WARN_ONLY))


def test_valid_lenient_still_fails_on_errors(tmp_path: Path) -> None:
    with pytest.raises(AssertionError) as info:
        assert_valid(write(tmp_path, BROKEN), strict=False)
    text = str(info.value)
    assert "lenient policy" in text and "[unknown-link]" in text
    assert "[bad-rgba]" not in text


def test_valid_allow_codes(tmp_path: Path) -> None:
    assert_valid(write(tmp_path, BROKEN), allow={"bad-rgba", "unknown-link"})


def test_valid_unloadable_file(tmp_path: Path) -> None:
    path = write(tmp_path, "<robot name='x'><link name='a'></robot>")
    with pytest.raises(AssertionError) as info:
        assert_valid(path)
    first, *rest = str(info.value).splitlines()
    assert first == f"{path} does not load:"
    assert "[xml-syntax]" in rest[0]


def test_valid_missing_file(tmp_path: Path) -> None:
    with pytest.raises(AssertionError, match="does not load"):
        assert_valid(tmp_path / "absent.urdf")


def test_valid_accepts_robot() -> None:
    robot = load_quiet(EXAMPLES / "materials.urdf")
    assert assert_valid(robot, strict=False) is robot


def test_valid_meshes(tmp_path: Path) -> None:
    text = WARN_ONLY.replace('<sphere radius="-1"/>', '<mesh filename="meshes/arm.stl"/>')
    path = write(tmp_path, text)
    assert_valid(path)
    with pytest.raises(AssertionError, match=r"\[unresolved-path\].*arm\.stl"):
        assert_valid(path, meshes=True)
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "arm.stl").write_bytes(b"solid x\nendsolid x\n")
    assert_valid(path, meshes=True)


# -- assert_no_warnings / no_urdf_warnings -------------------------------------------------

def test_no_warnings_passes_on_clean_file() -> None:
    assert assert_no_warnings(PLANAR).name == "planar2"


def test_no_warnings_fails_listing_warnings(tmp_path: Path) -> None:
    path = write(tmp_path, WARN_ONLY)
    with pytest.raises(AssertionError) as info:
        assert_no_warnings(path)
    lines = str(info.value).splitlines()
    assert lines[0] == f"loading {path} issues 1 URDF warning (0 errors, 1 warning):"
    assert lines[1].startswith(f"  {path}:4: warning: [bad-size]")
    assert_no_warnings(path, allow={"bad-size"})


def test_no_urdf_warnings_block(tmp_path: Path) -> None:
    path = write(tmp_path, WARN_ONLY)
    with no_urdf_warnings() as seen:
        urdfkit.load(PLANAR)
    assert seen == []
    with pytest.raises(AssertionError, match=r"1 URDF warning issued:\n.*\[bad-size\]"), \
            no_urdf_warnings():
        urdfkit.load(path)


def test_no_urdf_warnings_passes_other_warnings_through() -> None:
    with pytest.warns(DeprecationWarning, match="unrelated"), no_urdf_warnings():
        warnings.warn("unrelated", DeprecationWarning, stacklevel=1)


# -- assert_pose_close ---------------------------------------------------------------------

def planar_tip(q1: float, q2: float) -> np.ndarray:
    """Hand-derived pose of `end`: two 1 m links about z, so the tip is at
    (cos q1 + cos(q1+q2), sin q1 + sin(q1+q2), 0) rotated by q1+q2 about z."""
    a = q1 + q2
    return np.array([[math.cos(a), -math.sin(a), 0, math.cos(q1) + math.cos(a)],
                     [math.sin(a), math.cos(a), 0, math.sin(q1) + math.sin(a)],
                     [0, 0, 1, 0],
                     [0, 0, 0, 1]])


def test_pose_close_passes_on_hand_computed_pose() -> None:
    robot = load_quiet(PLANAR)
    assert_pose_close(robot, [0, math.pi / 4], "end", planar_tip(0, math.pi / 4))
    # the seed document's numbers: (1 + cos 45°, sin 45°, 0)
    s = math.sqrt(0.5)
    assert_pose_close(robot, [0, math.pi / 4], "end", [1 + s, s, 0])
    assert_pose_close(robot, [0, math.pi / 4], "end",
                      SE3(1 + s, s, 0) * SE3.Rz(math.pi / 4))


def test_pose_close_reports_position_and_rotation_error() -> None:
    robot = load_quiet(PLANAR)
    wrong = planar_tip(0, 0)  # (2, 0, 0), unrotated: 0.765 m and pi/4 rad away
    with pytest.raises(AssertionError) as info:
        assert_pose_close(robot, [0, math.pi / 4], "end", wrong, tol=1e-6)
    text = str(info.value)
    lines = text.splitlines()
    assert lines[0] == "pose of link 'end' differs from the expected pose:"
    # |(1+s, s) - (2, 0)| = sqrt((1-s)^2 + s^2) = sqrt(2 - 2s) = 0.765
    assert "position error 0.765 m (tolerance 1e-06 m)" in text
    assert "rotation error 0.785 rad" in text
    assert "actual:" in text and "expected:" in text


def test_pose_close_rotation_only_error() -> None:
    robot = load_quiet(PLANAR)
    T = planar_tip(0, math.pi / 4)
    T[:3, :3] = np.eye(3)
    with pytest.raises(AssertionError, match=r"position error 0 m.*\n.*rotation error 0\.785"):
        assert_pose_close(robot, [0, math.pi / 4], "end", T)
    assert_pose_close(robot, [0, math.pi / 4], "end", T, angle_tol=0.8)


def test_pose_close_batch_names_worst_configuration() -> None:
    robot = load_quiet(PLANAR)
    qs = np.array([[0.0, 0.0], [0.3, -0.2], [1.0, 2.0]])
    want = np.stack([planar_tip(*q) for q in qs])
    assert_pose_close(robot, qs, "end", want)
    want[1, 0, 3] += 1e-3
    with pytest.raises(AssertionError, match=r"configuration \(1,\), 1 of 3 off"):
        assert_pose_close(robot, qs, "end", want, tol=1e-6)


def test_pose_close_bad_expected_shape() -> None:
    robot = load_quiet(PLANAR)
    with pytest.raises(TypeError, match="expected a 4x4 pose"):
        assert_pose_close(robot, [0, 0], "end", np.eye(5))


# -- assert_joint_limits_sane --------------------------------------------------------------

LIMITS = """<robot name="lim">
  <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <link name="l5"/><link name="l6"/>
  <joint name="nolimit" type="revolute">
    <parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="swapped" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/>
  </joint>
  <joint name="stuck" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <limit lower="0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="slow" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <limit lower="-1" upper="1" effort="1" velocity="-2"/>
  </joint>
  <joint name="wide" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <limit lower="-7" upper="7" effort="1" velocity="1"/>
  </joint>
  <joint name="soft" type="revolute">
    <parent link="l5"/><child link="l6"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <safety_controller soft_lower_limit="-2" soft_upper_limit="0.5" k_velocity="1"/>
  </joint>
</robot>
"""


def test_joint_limits_lists_every_problem(tmp_path: Path) -> None:
    path = write(tmp_path, LIMITS)
    with pytest.raises(AssertionError) as info:
        assert_joint_limits_sane(path)
    lines = str(info.value).splitlines()
    assert lines[0] == f"{path}: 6 joint limit problems:"
    body = lines[1:]
    assert body[0] == (f"  {path}:4: joint 'nolimit' (revolute): no <limit> "
                       "(required for revolute joints)")
    assert body[1] == f"  {path}:9: joint 'swapped' (prismatic): lower limit 1.0 exceeds " \
                      "upper limit -1.0"
    assert "joint 'stuck'" in body[2] and "cannot move" in body[2]
    assert "joint 'slow'" in body[3] and "velocity limit -2.0 is not positive" in body[3]
    assert "joint 'wide'" in body[4] and "range 14 rad exceeds 6.28319 rad" in body[4]
    assert "joint 'soft'" in body[5] and "soft_lower_limit -2.0 is outside" in body[5]


def test_joint_limits_caps(tmp_path: Path) -> None:
    text = LIMITS.split('  <joint name="nolimit"')[0] + """  <joint name="fast" type="revolute">
    <parent link="l0"/><child link="l1"/>
    <limit lower="-1" upper="1" effort="500" velocity="10"/>
  </joint>
</robot>
"""
    path = write(tmp_path, text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        assert_joint_limits_sane(path)
    with pytest.raises(AssertionError) as info:
        assert_joint_limits_sane(path, max_velocity=5, max_effort=100)
    text = str(info.value)
    assert "effort limit 500.0 exceeds 100" in text
    assert "velocity limit 10.0 exceeds 5" in text


def test_joint_limits_real_ur5() -> None:
    # UR5's joint-limited description restricts joints to +-pi; the other to +-2pi
    # (a range of 4pi: multi-turn joints, which max_revolute_range=None accepts).
    assert_joint_limits_sane(erd_file("ur5_joint_limited_robot.urdf"))
    with pytest.raises(AssertionError, match=r"range 12\.5664 rad exceeds"):
        assert_joint_limits_sane(erd_file("ur5_robot.urdf"))
    assert_joint_limits_sane(erd_file("ur5_robot.urdf"), max_revolute_range=None)


def test_joint_limits_continuous_without_limit_is_fine() -> None:
    assert_joint_limits_sane(PLANAR)


# -- assert_meshes_resolve ------------------------------------------------------------------

def test_meshes_resolve_real_ur5(tmp_path: Path) -> None:
    path = erd_file("ur5_robot.urdf")
    share = path.parents[3]  # .../share/example-robot-data (robots/ur_description/urdf/..)
    assert share.name == "example-robot-data"
    assert_meshes_resolve(path, packages={"example-robot-data": share})
    # A copy away from its package: nothing to find by walking up.
    copy = tmp_path / "ur5.urdf"
    copy.write_bytes(path.read_bytes())
    with pytest.raises(AssertionError) as info:
        assert_meshes_resolve(copy, packages={"example-robot-data": tmp_path / "nowhere"})
    lines = str(info.value).splitlines()
    # 7 links, each with a visual .dae and a collision .stl
    assert lines[0] == f"{copy}: 14 files do not resolve:"
    assert all("[unresolved-path]" in line for line in lines[1:])
    assert any("visual/base.dae" in line for line in lines[1:])
    assert_meshes_resolve(copy, packages={"example-robot-data": share})


def test_meshes_resolve_accepts_robot_and_no_meshes() -> None:
    assert_meshes_resolve(load_quiet(EXAMPLES / "planar2_visual.urdf"))
