"""Batched FK equals single-configuration FK, and both equal an independent reference.

The reference below composes the URDF semantics joint by joint in plain numpy
(origin xyz, then rpy as Rz(yaw) Ry(pitch) Rx(roll) or the normalized quat_xyzw,
then the motion about or along the normalized axis); it shares no code with
urdfkit.  Pinocchio checks the regression case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import loads_quiet

# -- the independent reference ---------------------------------------------------------


def _rot(axis: np.ndarray, t: float) -> np.ndarray:
    """Rotation by t about the unit ``axis`` (Rodrigues' formula)."""
    x, y, z = axis
    c, s, v = math.cos(t), math.sin(t), 1.0 - math.cos(t)
    return np.array([[c + x * x * v, x * y * v - z * s, x * z * v + y * s],
                     [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
                     [z * x * v - y * s, z * y * v + x * s, c + z * z * v]])


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF rpy: fixed-axis roll, pitch, yaw, R = Rz(y) Ry(p) Rx(r)."""
    return (_rot(np.array([0.0, 0.0, 1.0]), y) @ _rot(np.array([0.0, 1.0, 0.0]), p)
            @ _rot(np.array([1.0, 0.0, 0.0]), r))


def _quat(x: float, y: float, z: float, w: float) -> np.ndarray:
    """Rotation of the quaternion (x, y, z, w), normalized."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _hom(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def _plane(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The in-plane basis of a planar joint (docs/kinematics.md): k = argmax |n_i|,
    e1 = unit projection of e_(k+1 mod 3) onto the plane, e2 = n x e1."""
    m = (int(np.argmax(np.abs(n))) + 1) % 3
    e1 = -n[m] * n
    e1[m] += 1.0
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


@dataclass
class _J:
    name: str
    type: str
    parent: int
    child: int
    xyz: tuple[float, float, float]
    rot: tuple[str, tuple[float, ...]]     # ("rpy", r p y) or ("quat_xyzw", x y z w)
    axis: tuple[float, float, float]
    mimic: tuple[int, float, float] | None = None   # (source joint, multiplier, offset)


def _urdf(joints: list[_J]) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(len(joints) + 1))
    body = []
    for j in joints:
        kind, vals = j.rot
        origin = (f'<origin xyz="{" ".join(map(repr, j.xyz))}" '
                  f'{kind}="{" ".join(map(repr, vals))}"/>')
        axis = f'<axis xyz="{" ".join(map(repr, j.axis))}"/>'
        limit = ('<limit lower="-4" upper="4" effort="1" velocity="1"/>'
                 if j.type in ("revolute", "prismatic") else "")
        mimic = ""
        if j.mimic is not None:
            src, mult, off = j.mimic
            mimic = f'<mimic joint="j{src}" multiplier="{mult!r}" offset="{off!r}"/>'
        body.append(f'<joint name="{j.name}" type="{j.type}"><parent link="l{j.parent}"/>'
                    f'<child link="l{j.child}"/>{origin}{axis}{limit}{mimic}</joint>')
    return f'<robot name="r" version="1.1">{links}{"".join(body)}</robot>'


def _reference(joints: list[_J], values: dict[str, np.ndarray]) -> list[np.ndarray]:
    """Pose of every link l0..ln in l0, joint by joint (parents come first)."""
    X = [np.eye(4)] * (len(joints) + 1)
    for j in joints:
        kind, vals = j.rot
        R0 = _rpy(*vals) if kind == "rpy" else _quat(*vals)
        M = np.eye(4)
        a = np.array(j.axis)
        n = a / np.linalg.norm(a)
        if j.mimic is not None:
            src, mult, off = j.mimic
            v = np.array([mult * float(values[f"j{src}"][0]) + off])
        else:
            v = values.get(j.name, np.zeros(0))
        if j.type in ("revolute", "continuous"):
            M = _hom(_rot(n, float(v[0])), np.zeros(3))
        elif j.type == "prismatic":
            M = _hom(np.eye(3), float(v[0]) * n)
        elif j.type == "planar":
            e1, e2 = _plane(n)
            M = _hom(_rot(n, float(v[2])), v[0] * e1 + v[1] * e2)
        elif j.type == "floating":
            M = _hom(_quat(*v[3:7]), v[:3])
        X[j.child] = X[j.parent] @ _hom(R0, np.array(j.xyz)) @ M
    return X


# -- regression: an axis a few 1e-8 off a coordinate axis, slightly non-unit ------------

HAND = """<robot name="hand">
  <link name="palm"/><link name="f1"/><link name="f2"/><link name="tip"/>
  <joint name="a" type="revolute"><parent link="palm"/><child link="f1"/>
    <origin xyz="0.02 -0.01 0.09" rpy="0.1 -0.2 0.3"/>
    <axis xyz="-1.2968763e-08 -1.0000002970337007 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="b" type="revolute"><parent link="f1"/><child link="f2"/>
    <origin xyz="0 0 0.05"/><axis xyz="3.1e-08 0 0.99999971"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="c" type="prismatic"><parent link="f2"/><child link="tip"/>
    <origin xyz="0 0.01 0.04"/><axis xyz="0 2.2e-08 -1.0000004"/>
    <limit lower="-0.05" upper="0.05" effort="1" velocity="1"/></joint>
</robot>"""


def test_axis_just_off_a_coordinate_axis_batch_single_pinocchio() -> None:
    robot = loads_quiet(HAND)
    model = pin.buildModelFromXML(HAND)
    data = model.createData()
    rng = np.random.default_rng(3)
    Q = np.column_stack([rng.uniform(-3, 3, (40, 2)), rng.uniform(-0.05, 0.05, 40)])
    # pinocchio orders q by its joint tree, which here is a, b, c as in urdfkit.
    assert robot.joint_order == ("a", "b", "c")
    assert [model.names[i] for i in range(1, model.njoints)] == ["a", "b", "c"]
    for link in ("f1", "f2", "tip"):
        batch = robot.fk(Q, link=link)
        fid = model.getFrameId(link)
        for k, q in enumerate(Q):
            single = robot.fk(q, link=link)
            pin.framesForwardKinematics(model, data, q)
            want = data.oMf[fid].homogeneous
            assert np.abs(batch[k] - single).max() < 1e-13
            assert np.abs(single - want).max() < 1e-12
            assert np.abs(batch[k] - want).max() < 1e-12
    # Before the fix the batch turned f1 about exactly -y: 2.4e-8 off here.
    every = robot.fk(Q)
    assert np.abs(every[:, 1] - robot.fk(Q, link="f1")).max() < 1e-13


# -- the property ----------------------------------------------------------------------

_TYPES = ["revolute", "continuous", "prismatic", "fixed", "planar", "floating", "mimic"]


@st.composite
def _axes(draw: st.DrawFn) -> tuple[float, float, float]:
    """Near a coordinate axis (with 1e-9..1e-7 noise on some components) or anywhere,
    scaled to a norm in 0.5..2."""
    if draw(st.booleans()):
        a = np.zeros(3)
        a[draw(st.integers(0, 2))] = draw(st.sampled_from([1.0, -1.0]))
    else:
        a = np.array([draw(st.floats(-1, 1)) for _ in range(3)])
        if np.linalg.norm(a) < 0.1:
            a = np.array([0.0, 0.0, 1.0])
    for i in range(3):
        if draw(st.booleans()):
            a[i] += draw(st.sampled_from([1.0, -1.0])) * draw(st.floats(1e-9, 1e-7))
    a *= draw(st.floats(0.5, 2.0)) / np.linalg.norm(a)
    return (float(a[0]), float(a[1]), float(a[2]))


@st.composite
def _rotations(draw: st.DrawFn) -> tuple[str, tuple[float, ...]]:
    angle = st.floats(-math.pi, math.pi)
    special = st.sampled_from([0.0, math.pi / 2, -math.pi / 2, math.pi])
    if draw(st.booleans()):
        return "rpy", tuple(draw(st.one_of(angle, special)) for _ in range(3))
    q = [draw(st.floats(-1, 1)) for _ in range(4)]
    if sum(v * v for v in q) < 0.01:
        q = [0.0, 0.0, 0.0, 1.0]
    return "quat_xyzw", tuple(q)


@st.composite
def _robots(draw: st.DrawFn) -> list[_J]:
    n = draw(st.integers(1, 7))
    joints: list[_J] = []
    for i in range(n):
        kind = draw(st.sampled_from(_TYPES))
        mimic = None
        sources = [j for j, jj in enumerate(joints)
                   if jj.type in ("revolute", "continuous", "prismatic") and jj.mimic is None]
        if kind == "mimic":
            if not sources:
                kind = "continuous"
            else:
                mimic = (draw(st.sampled_from(sources)),
                         draw(st.floats(-2, 2)), draw(st.floats(-1, 1)))
                kind = draw(st.sampled_from(["revolute", "continuous", "prismatic"]))
        xyz = tuple(draw(st.floats(-1, 1)) for _ in range(3))
        joints.append(_J(f"j{i}", kind, draw(st.integers(0, i)), i + 1,
                         xyz, draw(_rotations()), draw(_axes()), mimic))  # type: ignore[arg-type]
    return joints


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(joints=_robots(), seed=st.integers(0, 2**32 - 1))
def test_batch_equals_single_equals_reference(joints: list[_J], seed: int) -> None:
    robot = loads_quiet(_urdf(joints))
    tree = robot.tree()
    rng = np.random.default_rng(seed)
    Q = rng.uniform(-3.5, 3.5, (5, tree.dof))
    by_name = {j.name: j for j in joints}
    for name in tree.joint_order:   # floating: a random non-unit quaternion
        if by_name[name].type == "floating":
            i = int(tree.q_index[tree.joint_names.index(name)])
            Q[:, i + 3:i + 7] = rng.normal(size=(5, 4)) + [0, 0, 0, 0.1]
    every = robot.fk(Q)
    names = [f"l{i}" for i in range(len(joints) + 1)]
    order = [tree.link_index(n) for n in names]
    for k, q in enumerate(Q):
        single = robot.fk(q)
        assert np.abs(every[k] - single).max() < 1e-13
        values: dict[str, np.ndarray] = {}
        for name in tree.joint_order:
            i = int(tree.q_index[tree.joint_names.index(name)])
            values[name] = q[i:i + tree.joint_types[tree.joint_names.index(name)].nq]
        want = _reference(joints, values)
        for link, pos in zip(names, order, strict=True):
            assert np.abs(single[pos] - want[int(link[1:])]).max() < 1e-12, link
    for link in names:  # one-link plans take other paths through the batch engine
        one = robot.fk(Q, link=link)
        for k, q in enumerate(Q):
            assert np.abs(one[k] - robot.fk(q, link=link)).max() < 1e-13, link


def test_reference_matches_a_hand_computed_pose() -> None:
    # Guards the reference itself: origin (1, 0, 0) with yaw pi/2, then a turn of pi/2
    # about z (axis 0 0 2, normalized): x of the child points along -x of l0.
    j = _J("j0", "revolute", 0, 1, (1.0, 0.0, 0.0), ("rpy", (0.0, 0.0, math.pi / 2)),
           (0.0, 0.0, 2.0))
    X = _reference([j], {"j0": np.array([math.pi / 2])})[1]
    assert np.abs(X - _hom(np.diag([-1.0, -1.0, 1.0]), np.array([1.0, 0.0, 0.0]))).max() < 1e-15
    assert np.abs(loads_quiet(_urdf([j])).fk([math.pi / 2], link="l1") - X).max() < 1e-15
