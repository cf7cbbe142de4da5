"""Forward kinematics and Jacobians against pinocchio, on every example-robot-data URDF.

pinocchio is an independent implementation (C++, its own URDF reader).  Its defaults
differ from urdfkit's in ways the helpers below undo, by joint name:

* it treats mimic joints as independent joints, so their values are set to
  ``multiplier * source + offset`` here;
* continuous joints take (cos, sin) in its configuration vector;
* a Jacobian column of a mimic joint is added, times the multiplier, to its source's.
"""

from __future__ import annotations

import zlib
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

import urdfkit
from conftest import erd_urdfs, load_quiet, loads_quiet
from urdfkit.kinematics import fk, jacobian, random_configuration
from urdfkit.tree import KinematicTree

FILES = erd_urdfs()
IDS = [f"{p.parent.parent.name}/{p.name}" for p in FILES]
N_CONFIGS = 100


def to_pinocchio(tree: KinematicTree, model: Any, q: np.ndarray) -> np.ndarray:
    """pinocchio's configuration vector for our ``q``, joints matched by name."""
    qp = pin.neutral(model)
    for jid in range(1, model.njoints):
        name = model.names[jid]
        j = tree.joint_index(name)
        if tree.q_index[j] >= 0:
            v = q[tree.q_slice(name)]
        else:
            src = int(tree.mimic_src[j])
            base = q[tree.q_slice(tree.joint_names[src])] if src >= 0 else np.zeros(1)
            v = tree.mimic_mult[j] * base + tree.mimic_off[j]
        jm = model.joints[jid]
        i = jm.idx_q
        if jm.nq == 2:  # continuous: (cos, sin)
            qp[i], qp[i + 1] = np.cos(v[0]), np.sin(v[0])
        else:
            qp[i:i + jm.nq] = v
    return qp


def velocity_map(tree: KinematicTree, model: Any) -> np.ndarray:
    """Matrix P (model.nv, tree.nv) with J_ours = J_pin @ P (revolute/prismatic robots)."""
    P = np.zeros((model.nv, tree.nv))
    for jid in range(1, model.njoints):
        name = model.names[jid]
        j = tree.joint_index(name)
        iv = model.joints[jid].idx_v
        if tree.v_index[j] >= 0:
            P[iv, tree.v_index[j]] = 1.0
        elif tree.mimic_src[j] >= 0:
            P[iv, tree.v_index[tree.mimic_src[j]]] += tree.mimic_mult[j]
    return P


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_fk_matches_pinocchio(path: Path) -> None:
    robot = load_quiet(path)
    if not robot.links:
        # ur3.urdf is an empty, unnamed robot: both libraries refuse it.
        with pytest.raises(urdfkit.URDFError):
            robot.tree()
        with pytest.raises(ValueError):
            pin.buildModelFromUrdf(str(path))
        return
    tree = robot.tree()
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    frames = [model.getFrameId(name, pin.BODY) for name in tree.link_names]
    Q = random_configuration(tree, N_CONFIGS, rng=zlib.crc32(path.name.encode()))
    X = fk(tree, Q)
    assert X.shape == (N_CONFIGS, tree.n_links, 4, 4)
    worst = 0.0
    for k in range(N_CONFIGS):
        pin.framesForwardKinematics(model, data, to_pinocchio(tree, model, Q[k]))
        ref = np.array([data.oMf[f].homogeneous for f in frames])
        single = fk(tree, Q[k])
        worst = max(worst, float(np.abs(single - ref).max()), float(np.abs(X[k] - ref).max()))
    assert worst < 1e-10


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_jacobian_matches_pinocchio(path: Path) -> None:
    robot = load_quiet(path)
    if not robot.links:
        return  # ur3.urdf: see test_fk_matches_pinocchio
    tree = robot.tree()
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    P = velocity_map(tree, model)
    Q = random_configuration(tree, 3, rng=7)
    for link in tree.leaves[:4] + (tree.link_names[len(tree.link_names) // 2],):
        fid = model.getFrameId(link, pin.BODY)
        J = jacobian(tree, Q, link)
        JL = jacobian(tree, Q, link, frame="local")
        assert J.shape == JL.shape == (len(Q), 6, tree.nv)
        if model.nv == 0:
            continue  # pinocchio's getFrameJacobian crashes on a model without joints
        for k in range(len(Q)):
            qp = to_pinocchio(tree, model, Q[k])
            pin.computeJointJacobians(model, data, qp)
            pin.updateFramePlacements(model, data)
            ref = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED) @ P
            ref_local = pin.getFrameJacobian(model, data, fid, pin.LOCAL) @ P
            assert np.abs(J[k] - ref).max() < 1e-10
            assert np.abs(JL[k] - ref_local).max() < 1e-10


FLOATING_PLANAR = """<robot name="fp">
  <link name="world"/><link name="cart"/><link name="body"/><link name="arm"/>
  <joint name="slide" type="planar">
    <parent link="world"/><child link="cart"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.1"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="free" type="floating">
    <parent link="cart"/><child link="body"/>
    <origin xyz="0.5 0.25 -0.125" rpy="1.0 0.5 -0.25"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="body"/><child link="arm"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
</robot>
"""


def test_planar_and_floating_match_pinocchio() -> None:
    # pinocchio reads a URDF planar joint as motion in the joint frame's xy plane
    # (q = x, y, cos, sin) and a floating joint as a free flyer (x y z qx qy qz qw).
    tree = loads_quiet(FLOATING_PLANAR).tree()
    model = pin.buildModelFromXML(FLOATING_PLANAR)
    data = model.createData()
    assert tree.dof == 3 + 7 + 1 and tree.nv == 3 + 6 + 1
    Q = random_configuration(tree, 50, rng=3)
    X = fk(tree, Q)
    for k in range(len(Q)):
        x, y, th = Q[k, 0:3]
        qp = np.concatenate([[x, y, np.cos(th), np.sin(th)], Q[k, 3:]])
        pin.framesForwardKinematics(model, data, qp)
        for i, name in enumerate(tree.link_names):
            ref = data.oMf[model.getFrameId(name, pin.BODY)].homogeneous
            assert np.abs(X[k, i] - ref).max() < 1e-10
            assert np.abs(fk(tree, Q[k], name) - ref).max() < 1e-10


def test_free_flyer_root_matches_pinocchio() -> None:
    # A robot whose root is attached to the world by a floating joint, against
    # pinocchio's model built with a JointModelFreeFlyer root.
    arm = erd_urdfs()
    path = next(p for p in arm if p.name == "solo12.urdf")
    robot = load_quiet(path)
    text = robot.to_xml().replace(
        "</robot>",
        '<link name="world_frame"/><joint name="root_joint" type="floating">'
        f'<parent link="world_frame"/><child link="{robot.root}"/></joint></robot>')
    tree = loads_quiet(text).tree()
    assert tree.root == "world_frame" and tree.joint_order[-1] == "root_joint"
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = model.createData()
    Q = random_configuration(tree, 30, rng=5)
    X = fk(tree, Q)
    ff = tree.q_slice("root_joint")
    sub = KinematicTree.from_robot(robot)
    sub_model = pin.buildModelFromUrdf(str(path))
    for k in range(len(Q)):
        rest = np.delete(Q[k], np.arange(ff.start, ff.stop))
        qp = np.concatenate([Q[k, ff], to_pinocchio(sub, sub_model, rest)])
        pin.framesForwardKinematics(model, data, qp)
        for i, name in enumerate(tree.link_names):
            if name == "world_frame":
                continue
            ref = data.oMf[model.getFrameId(name, pin.BODY)].homogeneous
            assert np.abs(X[k, i] - ref).max() < 1e-10
