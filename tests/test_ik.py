"""Numeric IK: convergence, limits, continuous wrap, mimic, floating base, trees, failure.

Expected values never come from the solver: a returned ``q`` is checked by forward
kinematics (pinocchio's for the real robots, elementary transforms written here for the
synthetic ones), errors are recomputed independently (a rotation angle by arccos of the
trace), limits against the numbers written in the URDF.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import rtbdata

import urdfkit
from _helpers import pin_chain_fk, planar_arm, rz, tx
from conftest import erd_file, load_quiet, loads_quiet
from urdfkit.errors import BadArgumentError, UnknownNameError
from urdfkit.ik import IKResult, rotation_error, rotation_log
from urdfkit.kinematics import random_configuration

IIWA = (Path(rtbdata.__file__).parent / "xacro/kuka_description/kuka_lbr_iiwa/urdf/"
        "lbr_iiwa_14_r820.urdf")


def _angle(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Rotation angle between rotations, by arccos of the trace (an independent formula)."""
    c = (np.trace(Ra @ np.swapaxes(Rb, -1, -2), axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.arccos(np.clip(c, -1.0, 1.0))


# (file, tip, base) for the real robots; the talos arm is a sub-chain of the humanoid.
ROBOTS = {
    "panda": (erd_file("panda.urdf"), "panda_hand_tcp", None),
    "ur5": (erd_file("ur5_robot.urdf"), "tool0", None),
    "iiwa14": (IIWA, "tool0", None),
    "talos_arm": (erd_file("talos_reduced.urdf"), "gripper_left_base_link", "torso_2_link"),
}


@pytest.mark.parametrize("name", list(ROBOTS))
def test_batched_full_pose_targets_are_reached_within_limits(name: str) -> None:
    path, tip, base = ROBOTS[name]
    robot = load_quiet(path)
    n = 60
    q_target = random_configuration(robot, n, rng=1)   # reachable by construction
    q_start = random_configuration(robot, n, rng=2)    # not the target's q
    T = robot.fk(q_target, tip, base=base)
    res = robot.ik(T, tip, q0=q_start, base=base, seed=0)
    assert isinstance(res, IKResult)
    assert res.q.shape == (n, robot.dof) and res.success.shape == (n,)
    assert res.success.mean() >= 0.98, res.success.mean()
    ok = res.success
    # Forward kinematics by pinocchio, independent of urdfkit.
    model = pin.buildModelFromUrdf(str(path))
    t = robot.tree()
    chain = t.chain(base or t.root, tip)
    joints = tuple(j for j in chain if j in t.joint_order)
    cols = [t.joint_order.index(j) for j in joints]
    X = pin_chain_fk(model, base or t.root, tip, joints, res.q[ok][:, cols])
    pos = np.linalg.norm(X[:, :3, 3] - T[ok][:, :3, 3], axis=-1)
    rot = _angle(X[:, :3, :3], T[ok][:, :3, :3])
    assert pos.max() <= 1.1e-6
    assert rot.max() <= 2e-6   # arccos loses precision near 0; the solver's own is exact
    # The reported errors are the real ones.
    np.testing.assert_allclose(res.pos_error[ok], pos, atol=1e-9)
    # Every q within the limits written in the URDF.
    for j in t.joint_order:
        lim = robot.joint(j).limit
        if lim is not None and lim.lower is not None and lim.upper is not None:
            k = t.joint_order.index(j)
            assert np.all(res.q[:, k] >= lim.lower) and np.all(res.q[:, k] <= lim.upper)
    # Joints outside the arm keep their starting values.
    other = [k for k, j in enumerate(t.joint_order) if j not in joints]
    np.testing.assert_array_equal(res.q[:, other], q_start[:, other])


def test_single_target_returns_scalars_and_reaches_the_pose() -> None:
    robot = load_quiet(erd_file("panda.urdf"))
    T = robot.fk(random_configuration(robot, rng=5), "panda_hand_tcp")
    res = robot.ik(T, "panda_hand_tcp", seed=1)
    assert res.q.shape == (robot.dof,)
    assert isinstance(res.success, bool) and res.success
    assert isinstance(res.pos_error, float) and isinstance(res.iterations, int)
    X = robot.fk(res.q, "panda_hand_tcp")
    assert np.linalg.norm(X[:3, 3] - T[:3, 3]) <= 1e-6
    assert _angle(X[:3, :3], T[:3, :3]) <= 2e-6


def test_unreachable_target_fails_honestly_with_the_best_error() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    T = np.eye(4)
    T[:3, 3] = (3.0, 0.0, 0.5)   # the UR5 reaches about 0.95 m from the shoulder
    res = robot.ik(T, "tool0", seed=0, restarts=3)
    assert res.success is False
    X = robot.fk(res.q, "tool0")
    # The reported error is the FK error of the returned q, and it is at least the
    # distance beyond the reach (3 m minus the arm length, well over 1.5 m).
    assert res.pos_error == pytest.approx(float(np.linalg.norm(X[:3, 3] - T[:3, 3])), abs=1e-12)
    assert res.pos_error > 1.5
    assert res.restarts == 3
    # A batch: only the unreachable half fails.
    good = robot.fk(random_configuration(robot, 4, rng=3), "tool0")
    batch = np.concatenate([good, np.broadcast_to(T, (4, 4, 4))])
    rb = robot.ik(batch, "tool0", seed=0, restarts=4)
    assert rb.success.tolist() == [True] * 4 + [False] * 4


def test_tolerance_is_never_reported_met_when_it_is_not() -> None:
    robot = load_quiet(erd_file("panda.urdf"))
    T = robot.fk(random_configuration(robot, 20, rng=9), "panda_hand_tcp")
    # One evaluation per attempt, no restarts: almost nothing converges.
    res = robot.ik(T, "panda_hand_tcp", max_iter=1, restarts=0, seed=0)
    X = robot.fk(res.q, "panda_hand_tcp")
    pos = np.linalg.norm(X[:, :3, 3] - T[:, :3, 3], axis=-1)
    rot = _angle(X[:, :3, :3], T[:, :3, :3])
    truly = (pos <= 1e-6) & (rot <= 1e-6)
    assert not np.any(res.success & ~truly)
    assert not res.success.any()


# -- synthetic robots: written here, FK by hand ------------------------------------------

def _planar(t1: str = "continuous", lim1: str = "", lo2: float = -3.0,
            hi2: float = 3.0) -> urdfkit.Robot:
    return loads_quiet(planar_arm(t1, lim1, lo2, hi2))


def _planar_tip(q1: float, q2: float) -> np.ndarray:
    """Tip pose of the two-link planar arm, by elementary transforms."""
    return rz(q1) @ tx(1.0) @ rz(q2) @ tx(1.0)


def test_joint_limits_select_the_allowed_elbow() -> None:
    # Target (1, 1): elbow solutions (q1, q2) = (0, pi/2) and (pi/2, -pi/2).  With q2
    # limited to [0, 3] only the first is allowed.
    robot = _planar(lo2=0.0, hi2=3.0)
    T = _planar_tip(0.0, math.pi / 2)
    res = robot.ik(T, "tip", mode="position", q0=[1.5, -0.0], seed=0)
    assert res.success
    assert 0.0 <= res.q[1] <= 3.0
    np.testing.assert_allclose(res.q, [0.0, math.pi / 2], atol=1e-5)
    np.testing.assert_allclose(_planar_tip(*res.q)[:3, 3], [1.0, 1.0, 0.0], atol=1e-6)


def test_a_target_that_needs_a_joint_beyond_its_limit_fails() -> None:
    robot = _planar(t1="revolute", lim1='<limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>',
                    lo2=-0.5, hi2=0.5)
    # Straight along -x needs q1 = pi: outside [-0.5, 0.5].
    T = _planar_tip(math.pi, 0.0)
    res = robot.ik(T, "tip", mode="position", seed=0, restarts=3)
    assert not res.success
    assert -0.5 <= res.q[0] <= 0.5 and -0.5 <= res.q[1] <= 0.5
    assert res.pos_error > 1.0


def test_continuous_joints_come_back_wrapped() -> None:
    robot = _planar()
    # q1 = 3 + 2 pi far outside [-pi, pi); the answer must be the wrapped angle.
    T = _planar_tip(3.0, 0.4)
    res = robot.ik(T, "tip", q0=[3.0 + 2 * math.pi + 0.2, 0.3], seed=0)
    assert res.success
    assert -math.pi <= res.q[0] < math.pi
    X = _planar_tip(*res.q)
    assert np.linalg.norm(X[:3, 3] - T[:3, 3]) <= 1e-6
    assert _angle(X[:3, :3], T[:3, :3]) <= 2e-6


MIMIC = """<robot name="mimic">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
  <joint name="q1" type="continuous"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="q2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><mimic joint="q1" multiplier="-2" offset="0.3"/></joint>
  <joint name="tool" type="fixed"><parent link="l2"/><child link="tip"/>
    <origin xyz="1 0 0"/></joint>
</robot>"""


def test_mimic_joints_follow_their_source() -> None:
    robot = loads_quiet(MIMIC)
    assert robot.tree().joint_order == ("q1",)
    # q2 = -2 q1 + 0.3 by hand; target from q1 = 0.7.
    T = _planar_tip(0.7, -2 * 0.7 + 0.3)
    res = robot.ik(T, "tip", q0=[0.0], seed=0)
    assert res.success
    np.testing.assert_allclose(res.q, [0.7], atol=1e-6)
    X = _planar_tip(res.q[0], -2 * res.q[0] + 0.3)
    assert np.linalg.norm(X[:3, 3] - T[:3, 3]) <= 1e-6


FLOATING = """<robot name="flyer">
  <link name="world"/><link name="body"/><link name="l1"/><link name="tip"/>
  <joint name="base" type="floating"><parent link="world"/><child link="body"/></joint>
  <joint name="q1" type="revolute"><parent link="body"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l1"/><child link="tip"/>
    <origin xyz="0.5 0 0"/></joint>
</robot>"""


def _flyer_tip(x: np.ndarray) -> np.ndarray:
    """Tip pose: translate, rotate by the unit quaternion, Rz(q1), Tx(0.5)."""
    T = np.eye(4)
    T[:3, 3] = x[:3]
    qx, qy, qz, qw = x[3:7] / np.linalg.norm(x[3:7])
    T[:3, :3] = [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                 [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                 [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]
    return T @ rz(x[7]) @ tx(0.5)


def test_floating_base_is_held_unless_freed() -> None:
    robot = loads_quiet(FLOATING)
    q0 = np.array([0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0, 0.0])
    goal = np.array([1.0, -2.0, 0.5, 0.3, -0.2, 0.5, 0.8, 1.2])
    T = _flyer_tip(goal)
    held = robot.ik(T, "tip", q0=q0, seed=0, restarts=2)
    assert not held.success                        # the arm alone cannot get there
    np.testing.assert_array_equal(held.q[:7], q0[:7])
    free = robot.ik(T, "tip", q0=q0, free=("base",), seed=0)
    assert free.success
    assert abs(np.linalg.norm(free.q[3:7]) - 1.0) <= 1e-12
    X = _flyer_tip(free.q)
    assert np.linalg.norm(X[:3, 3] - T[:3, 3]) <= 1e-6
    assert _angle(X[:3, :3], T[:3, :3]) <= 2e-6


def test_several_end_effectors_of_a_tree_at_once() -> None:
    robot = load_quiet(erd_file("talos_reduced.urdf"))
    hands = ("gripper_left_base_link", "gripper_right_base_link")
    q_goal = random_configuration(robot, 8, rng=4)
    goals = {h: robot.fk(q_goal, h) for h in hands}
    res = robot.ik(targets=goals, q0=random_configuration(robot, 8, rng=5), seed=0)
    assert res.success.mean() >= 0.85   # 2 x 6-D tasks sharing the torso joints
    for h in hands:
        X = robot.fk(res.q[res.success], h)
        pos = np.linalg.norm(X[:, :3, 3] - goals[h][res.success][:, :3, 3], axis=-1)
        assert pos.max() <= 1e-6
        assert _angle(X[:, :3, :3], goals[h][res.success][:, :3, :3]).max() <= 2e-6


def test_weights_decide_which_conflicting_task_wins() -> None:
    robot = _planar()
    # Two position targets for two links that no configuration meets together.
    far = {"l2": np.array([0.0, 1.0, 0.0]), "tip": np.array([-2.0, 0.0, 0.0])}
    heavy_tip = robot.ik(targets=far, mode="position", weights={"tip": 10.0, "l2": 1.0},
                         q0=[0.5, 0.5], seed=0, restarts=0)
    heavy_l2 = robot.ik(targets=far, mode="position", weights={"tip": 1.0, "l2": 10.0},
                        q0=[0.5, 0.5], seed=0, restarts=0)
    assert not heavy_tip.success and not heavy_l2.success

    def err(q: np.ndarray, link: str) -> float:
        X = rz(q[0]) @ tx(1.0) if link == "l2" else _planar_tip(*q)
        return float(np.linalg.norm(X[:3, 3] - far[link]))

    assert err(heavy_tip.q, "tip") < err(heavy_l2.q, "tip")
    assert err(heavy_l2.q, "l2") < err(heavy_tip.q, "l2")


def test_position_mode_takes_points() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    p = robot.fk(random_configuration(robot, 10, rng=7), "tool0")[:, :3, 3]
    res = robot.ik(p, "tool0", mode="position", seed=0)
    assert res.success.all()
    X = robot.fk(res.q, "tool0")
    assert np.linalg.norm(X[:, :3, 3] - p, axis=-1).max() <= 1e-6


PRISMATIC = """<robot name="gantry">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
  <joint name="x" type="prismatic"><parent link="base"/><child link="a"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="a"/><child link="b"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="th" type="revolute"><parent link="b"/><child link="c"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"""


def test_prismatic_and_revolute_together() -> None:
    robot = loads_quiet(PRISMATIC)
    T = np.eye(4)
    T[:3, :3] = rz(0.8)[:3, :3]
    T[:3, 3] = (0.3, -0.6, 0.0)
    res = robot.ik(T, "c", seed=0)
    assert res.success
    np.testing.assert_allclose(res.q, [0.3, -0.6, 0.8], atol=1e-6)


def test_rotation_log_and_error_match_scipy() -> None:
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(0)
    rv = rng.normal(size=(200, 3))
    rv *= (rng.uniform(0, math.pi, 200) / np.linalg.norm(rv, axis=1))[:, None]
    rv[:3] = [[math.pi, 0, 0], [0, 1e-9, 0], [0, 0, 0]]   # the edge cases
    R = Rotation.from_rotvec(rv).as_matrix()
    got = rotation_log(R)
    back = Rotation.from_rotvec(got).as_matrix()
    np.testing.assert_allclose(back, R, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(got, axis=1), np.linalg.norm(rv, axis=1),
                               atol=1e-12)
    np.testing.assert_allclose(rotation_error(R, np.eye(3)), np.linalg.norm(rv, axis=1),
                               atol=1e-12)


@pytest.mark.parametrize(("kwargs", "code"), [
    ({"target": np.eye(3), "link": "tip"}, "bad-pose"),
    ({"target": np.full((4, 4), np.nan), "link": "tip"}, "bad-pose"),
    ({"target": 2 * np.eye(4), "link": "tip"}, "bad-pose"),
    ({"target": np.eye(4), "link": "tip", "mode": "orientation"}, "bad-argument"),
    ({"target": np.eye(4), "link": "tip", "tol_pos": 0.0}, "bad-argument"),
    ({"target": np.eye(4), "link": "tip", "max_iter": 0}, "bad-argument"),
    ({"target": np.eye(4), "link": "tip", "restarts": -1}, "bad-argument"),
    ({"target": np.eye(4)}, "bad-argument"),
    ({"target": np.eye(4), "link": "tip", "targets": {"tip": np.eye(4)}}, "bad-argument"),
    ({"target": np.eye(4), "link": "tip", "q0": [0.0, 0.0, 0.0]}, "config-count"),
    ({"target": np.eye(4), "link": "tip", "free": ("q1",)}, "bad-argument"),
    ({"target": np.eye(4), "link": "tip", "locked": ("tool",)}, "config-joint"),
    ({"targets": {"tip": np.eye(4), "l1": np.eye(4)[None]}}, "bad-pose"),
    ({"target": np.eye(4), "link": "nowhere"}, "unknown-name"),
])
def test_bad_arguments_raise_coded_errors(kwargs: dict, code: str) -> None:
    robot = _planar()
    with pytest.raises(BadArgumentError) as info:
        robot.ik(**kwargs)
    assert info.value.code == code
    if code == "unknown-name":
        assert isinstance(info.value, UnknownNameError)


def test_locked_joints_keep_their_start_values() -> None:
    robot = _planar()
    res = robot.ik(_planar_tip(0.3, 0.9)[:3, 3], "tip", mode="position", q0=[0.3, 0.0],
                   locked=("q1",), seed=0)
    assert res.q[0] == 0.3
    # With q1 held at 0.3 the tip can only reach the circle around (cos .3, sin .3).
    assert res.success
    np.testing.assert_allclose(res.q[1], 0.9, atol=1e-6)


# -- the command line ------------------------------------------------------------------

def test_cli_ik_reaches_a_pose_and_prints_json(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from urdfkit.cli import main

    path = erd_file("ur5_robot.urdf")
    robot = load_quiet(path)
    T = robot.fk(random_configuration(robot, rng=11), "tool0")
    from urdfkit._so3 import matrix_to_rpy

    rpy = matrix_to_rpy(T[:3, :3])
    xyz = ",".join(repr(float(v)) for v in T[:3, 3])
    # VALUE=... keeps argparse from reading a leading minus sign as an option.
    code = main(["ik", str(path), "--link", "tool0", f"--xyz={xyz}",
                 "--rpy=" + ",".join(repr(float(v)) for v in rpy), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"] is True
    q = np.array([out["q"][j] for j in robot.joint_order])
    X = robot.fk(q, "tool0")
    assert np.linalg.norm(X[:3, 3] - T[:3, 3]) <= 1e-6
    assert _angle(X[:3, :3], T[:3, :3]) <= 2e-6


def test_cli_ik_exits_1_with_the_best_error_when_unreachable(
        capsys: pytest.CaptureFixture[str]) -> None:
    from urdfkit.cli import main

    path = erd_file("ur5_robot.urdf")
    code = main(["ik", str(path), "--link", "tool0", "--xyz", "3,0,0"])
    cap = capsys.readouterr()
    assert code == 1
    assert "NOT reached" in cap.out and "best position error" in cap.err
    assert "Traceback" not in cap.err


@pytest.mark.parametrize("extra", [["--xyz", "1,2"], ["--xyz", "0,0,0", "--quat", "0,0,0,0"],
                                   ["--xyz", "0,0,0", "--tol", "0"],
                                   ["--xyz", "0,0,0", "--q0", "1,2"]])
def test_cli_ik_bad_options_exit_2(extra: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    from urdfkit.cli import main

    code = main(["ik", str(erd_file("ur5_robot.urdf")), "--link", "tool0", *extra])
    err = capsys.readouterr().err
    assert code == 2 and "error: [" in err and "Traceback" not in err


PLANAR_BASE = """<robot name="rover">
  <link name="world"/><link name="body"/><link name="arm"/><link name="tip"/>
  <joint name="base" type="planar"><parent link="world"/><child link="body"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="q1" type="revolute"><parent link="body"/><child link="arm"/>
    <origin xyz="0.2 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.5 0 0"/></joint>
</robot>"""


def test_planar_base_joints_are_solved() -> None:
    robot = loads_quiet(PLANAR_BASE)
    assert robot.dof == 4        # x, y, angle of the plane joint, then q1

    def tip(x: np.ndarray) -> np.ndarray:
        """Tx(x) Ty(y) Rz(angle), then the arm: T(0.2, 0, 0.1) Ry(q1) Tx(0.5), by hand."""
        c, s = math.cos(x[3]), math.sin(x[3])
        Ry = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
        B = rz(x[2])
        B[:2, 3] = x[:2]
        off = np.eye(4)
        off[:3, 3] = (0.2, 0.0, 0.1)
        return B @ off @ Ry @ tx(0.5)

    goal = np.array([1.5, -0.7, 2.0, 0.6])
    T = tip(goal)
    res = robot.ik(T, "tip", seed=0)
    assert res.success
    X = tip(res.q)
    assert np.linalg.norm(X[:3, 3] - T[:3, 3]) <= 1e-6
    assert _angle(X[:3, :3], T[:3, :3]) <= 2e-6
    assert -math.pi <= res.q[2] < math.pi
