"""Geometric Jacobians against central finite differences of forward kinematics.

For each velocity coordinate the configuration is moved by +-h: joint values directly;
for a floating joint's rotation, the quaternion is turned by +-h about the parent
frame's axes (left multiplication), as the Jacobian documents.  From the two poses,
v = (p+ - p-) / 2h and omega = vee((R+ - R-) / 2h @ R^T).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import urdfkit
from conftest import erd_urdfs, load_quiet, loads_quiet
from urdfkit.kinematics import fk, jacobian, random_configuration
from urdfkit.model import JointType
from urdfkit.tree import KinematicTree

H = 1e-6


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of (x, y, z, w) quaternions."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz])


def perturbed(tree: KinematicTree, q: np.ndarray, h: float) -> np.ndarray:
    """Configurations (nv, dof): q moved by h along each velocity coordinate."""
    out = np.repeat(q[None], tree.nv, axis=0)
    for j, jt in enumerate(tree.joint_types):
        if tree.q_index[j] < 0:
            continue
        iq, iv = int(tree.q_index[j]), int(tree.v_index[j])
        if jt is JointType.FLOATING:
            for k in range(3):
                out[iv + k, iq + k] += h
                turn = np.zeros(4)
                turn[k] = np.sin(h / 2)
                turn[3] = np.cos(h / 2)
                out[iv + 3 + k, iq + 3:iq + 7] = quat_mul(turn, q[iq + 3:iq + 7])
        else:
            for k in range(jt.nq):
                out[iv + k, iq + k] += h
    return out


def finite_difference(tree: KinematicTree, q: np.ndarray, link: str) -> np.ndarray:
    plus = fk(tree, perturbed(tree, q, H), link)
    minus = fk(tree, perturbed(tree, q, -H), link)
    R = fk(tree, q, link)[:3, :3]
    v = (plus[:, :3, 3] - minus[:, :3, 3]) / (2 * H)
    dR = (plus[:, :3, :3] - minus[:, :3, :3]) / (2 * H) @ R.T
    w = np.stack([dR[:, 2, 1] - dR[:, 1, 2], dR[:, 0, 2] - dR[:, 2, 0],
                  dR[:, 1, 0] - dR[:, 0, 1]], axis=1) / 2
    return np.concatenate([v, w], axis=1).T  # (6, nv)


def check(tree: KinematicTree, Q: np.ndarray, links: tuple[str, ...], tol: float) -> None:
    for link in links:
        J = jacobian(tree, Q, link)
        JL = jacobian(tree, Q, link, frame="local")
        for k in range(len(Q)):
            ref = finite_difference(tree, Q[k], link)
            scale = max(1.0, float(np.abs(ref).max(initial=0.0)))
            assert np.abs(J[k] - ref).max(initial=0.0) < tol * scale, link
            Rt = fk(tree, Q[k], link)[:3, :3].T
            ref_local = np.concatenate([Rt @ ref[:3], Rt @ ref[3:]])
            assert np.abs(JL[k] - ref_local).max(initial=0.0) < tol * scale, link


CORPUS = [p for p in erd_urdfs() if p.name != "ur3.urdf"]  # ur3.urdf has no links


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: f"{p.parent.parent.name}/{p.name}")
def test_corpus_jacobians_match_finite_differences(path: Path) -> None:
    tree = load_quiet(path).tree()
    Q = random_configuration(tree, 2, rng=3)
    check(tree, Q, tree.leaves[:3], 1e-6)


MIXED = """<robot name="mixed">
  <link name="w"/><link name="cart"/><link name="body"/><link name="a"/><link name="b"/>
  <link name="c"/><link name="tip"/>
  <joint name="slide" type="planar"><parent link="w"/><child link="cart"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.4 -0.5 0.6"/><axis xyz="0.3 -0.4 0.5"/></joint>
  <joint name="free" type="floating"><parent link="cart"/><child link="body"/>
    <origin xyz="-0.3 0.1 0.2" rpy="-0.2 0.9 0.1"/></joint>
  <joint name="j1" type="revolute"><parent link="body"/><child link="a"/>
    <origin xyz="0 0 0.3"/><axis xyz="1 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.2 0 0.1" rpy="0.3 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.2"/></joint>
  <joint name="p" type="prismatic"><parent link="b"/><child link="c"/>
    <origin xyz="0 0.1 0"/><axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="c"/><child link="tip"/>
    <origin xyz="0.05 0.05 0.4" rpy="1 2 3"/></joint>
</robot>"""


def test_every_joint_type_and_mimic_match_finite_differences() -> None:
    with pytest.warns(urdfkit.URDFWarning, match="non-unit-axis"):
        tree = urdfkit.loads(MIXED).tree()
    assert tree.joint_order == ("slide", "free", "j1", "p") and tree.nv == 3 + 6 + 1 + 1
    Q = random_configuration(tree, 4, rng=9)
    check(tree, Q, ("cart", "body", "a", "b", "tip"), 1e-6)


def test_mimic_column_credits_source() -> None:
    # Moving j1 by dq moves b both through j1 and through its mimic j2 (-0.5 dq), so
    # the j1 column of b's Jacobian is the sum; only j1's own part for link a.
    with pytest.warns(urdfkit.URDFWarning):
        tree = urdfkit.loads(MIXED).tree()
    q = random_configuration(tree, rng=1)
    col = int(tree.v_index[tree.joint_index("j1")])
    Jb = jacobian(tree, q, "b")[:, col]
    Ja = jacobian(tree, q, "a")[:, col]
    # The angular part adds up: w_j1 - 0.5 * w_j2 in world coordinates.
    X = fk(tree, q)
    w1 = X[tree.link_index("a"), :3, :3] @ tree.axis[tree.joint_index("j1")]
    w2 = X[tree.link_index("b"), :3, :3] @ tree.axis[tree.joint_index("j2")]
    assert np.abs(Ja[3:] - w1).max() < 1e-14
    assert np.abs(Jb[3:] - (w1 - 0.5 * w2)).max() < 1e-14


def test_shapes_and_inputs() -> None:
    tree = loads_quiet("""<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
        <origin xyz="1 0 0"/></joint></robot>""").tree()
    assert jacobian(tree, None, "b").shape == (6, 1)
    assert jacobian(tree, np.zeros((2, 3, 1)), "b").shape == (2, 3, 6, 1)
    assert jacobian(tree, {"j": 0.5}, "a").tolist() == np.zeros((6, 1)).tolist()
    # The root does not move; axis x through the child origin: v = 0, w = x.
    assert jacobian(tree, [0.3], "b")[:, 0].tolist() == [0, 0, 0, 1, 0, 0]
    with pytest.raises(urdfkit.URDFError, match="frame must be"):
        jacobian(tree, None, "b", frame="body")  # type: ignore[arg-type]


def test_zero_axis_joints_have_zero_columns() -> None:
    text = """<robot name="z"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="r" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="p" type="planar"><parent link="b"/><child link="c"/><axis xyz="0 0 0"/>
        <origin xyz="1 0 0"/></joint></robot>"""
    with pytest.warns(urdfkit.URDFWarning, match="zero-axis"):
        tree = urdfkit.loads(text).tree()
    q = np.array([0.5, 1.0, 2.0, 3.0])
    assert np.array_equal(jacobian(tree, q, "c"), np.zeros((6, 4)))
    assert np.abs(finite_difference(tree, q, "c")).max() == 0.0
