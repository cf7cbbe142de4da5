"""Forward kinematics: hand-computed poses, every joint type, mimic, batching, inputs, CLI.

Expected values are derived by hand (written beside each test) or come from
spatialmath-python, an independent implementation of the URDF rpy convention.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from spatialmath import SE3

import urdfkit
from conftest import EXAMPLES, erd_file, load_quiet, loads_quiet
from urdfkit import kinematics as K  # noqa: N812
from urdfkit.cli import main
from urdfkit.kinematics._plan import CHUNK
from urdfkit.se3 import as_matrix, fk_se3, to_se3


def Rz(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def Rx(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def pose(R: np.ndarray, p: tuple[float, float, float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def chain_robot(joints: list[tuple[str, str]], name: str = "r") -> str:
    """A serial chain l0 -> l1 -> ...; each entry is (type, inner XML of the joint)."""
    links = "".join(f'<link name="l{i}"/>' for i in range(len(joints) + 1))
    js = "".join(f'<joint name="j{i}" type="{t}"><parent link="l{i}"/><child link="l{i + 1}"/>'
                 f"{inner}</joint>" for i, (t, inner) in enumerate(joints))
    return f'<robot name="{name}">{links}{js}</robot>'


@pytest.fixture(scope="module")
def planar2() -> urdfkit.Robot:
    return urdfkit.load(EXAMPLES / "planar2.urdf")


@pytest.fixture(scope="module")
def panda() -> urdfkit.Robot:
    return load_quiet(erd_file("panda.urdf"))


# -- hand-computed poses --------------------------------------------------------------

def test_planar2_hand_computed(planar2: urdfkit.Robot) -> None:
    # q1 = 0, q2 = pi/4: link2 sits at (1, 0, 0) turned by pi/4; the end is 1 m further
    # along link2's x axis: (1 + cos(pi/4), sin(pi/4), 0), same rotation.
    q = [0.0, math.pi / 4]
    end = planar2.fk(q, link="end")
    c = math.cos(math.pi / 4)
    assert np.abs(end - pose(Rz(math.pi / 4), (1 + c, c, 0.0))).max() < 1e-15
    X = planar2.fk(q)
    assert X.shape == (4, 4, 4)
    assert np.abs(X[2] - pose(Rz(math.pi / 4), (1.0, 0.0, 0.0))).max() < 1e-15
    assert np.array_equal(X[0], np.eye(4))


def test_relative_and_base(planar2: urdfkit.Robot) -> None:
    # link1 -> end at q2 = pi/4: Trans(1,0,0) Rz(pi/4) Trans(1,0,0), whatever q1 is.
    tree = planar2.tree()
    c = math.cos(math.pi / 4)
    want = pose(Rz(math.pi / 4), (1 + c, c, 0.0))
    q = [0.3, math.pi / 4]
    assert np.abs(K.relative(tree, q, "link1", "end") - want).max() < 1e-15
    assert np.abs(K.fk(tree, q, "end", base="link1") - want).max() < 1e-15
    allb = K.fk(tree, np.array([q, q]), base="link1")
    assert allb.shape == (2, 4, 4, 4)
    assert np.abs(allb[:, 3] - want).max() < 1e-15


def test_prismatic_hand_computed() -> None:
    text = chain_robot([("prismatic", '<origin xyz="1 2 3" rpy="0 0 1.5707963267948966"/>'
                                      '<axis xyz="0 1 0"/><limit lower="-1" upper="1" '
                                      'effort="1" velocity="1"/>')])
    tree = loads_quiet(text).tree()
    # Origin turns the frame by +90 deg about z: the joint's y axis is the parent's -x.
    X = K.fk(tree, [0.25], "l1")
    assert np.abs(X[:3, 3] - [1 - 0.25, 2, 3]).max() < 1e-15
    assert np.abs(X[:3, :3] - Rz(math.pi / 2)).max() < 1e-15


def test_planar_axis_x_hand_computed() -> None:
    # Normal +x: in-plane basis e1 = y, e2 = z; q = (x, y, theta) moves the child to
    # (0, x, y) and turns it by theta about x.
    tree = loads_quiet(chain_robot([("planar", '<axis xyz="1 0 0"/>')])).tree()
    X = K.fk(tree, [0.5, -0.25, 0.7], "l1")
    assert np.abs(X - pose(Rx(0.7), (0.0, 0.5, -0.25))).max() < 1e-15
    Xb = K.fk(tree, np.array([[0.5, -0.25, 0.7]] * 3), "l1")
    assert np.abs(Xb - X).max() < 1e-15


def test_floating_quaternion_order() -> None:
    tree = loads_quiet(chain_robot([("floating", "")])).tree()
    assert tree.dof == 7 and tree.nv == 6
    s = math.sin(math.pi / 4)
    # (x y z qx qy qz qw): a quarter turn about z is (0, 0, sin(pi/4), cos(pi/4)).
    q = [1.0, 2.0, 3.0, 0.0, 0.0, s, s]
    want = pose(Rz(math.pi / 2), (1.0, 2.0, 3.0))
    assert np.abs(K.fk(tree, q, "l1") - want).max() < 1e-15
    assert np.abs(K.fk(tree, np.array([q, q]), "l1") - want).max() < 1e-15
    # A non-unit quaternion is normalized; a zero one is the identity.
    q2 = [1.0, 2.0, 3.0, 0.0, 0.0, 3 * s, 3 * s]
    assert np.abs(K.fk(tree, q2, "l1") - want).max() < 1e-15
    assert np.abs(K.fk(tree, np.array([q2]), "l1")[0] - want).max() < 1e-15
    zero = [0.0] * 7
    assert np.array_equal(K.fk(tree, zero, "l1"), np.eye(4))
    assert np.array_equal(K.fk(tree, np.array([zero]), "l1")[0], np.eye(4))
    assert K.neutral(tree).tolist() == [0, 0, 0, 0, 0, 0, 1]


GRIPPER = """<robot name="gripper">
  <link name="palm"/><link name="left"/><link name="right"/>
  <joint name="left_joint" type="prismatic">
    <parent link="palm"/><child link="left"/><origin xyz="0 0.01 0.1"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <joint name="right_joint" type="prismatic">
    <parent link="palm"/><child link="right"/><origin xyz="0 -0.01 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0" effort="10" velocity="0.1"/>
    <mimic joint="left_joint" multiplier="-1" offset="-0.002"/>
  </joint>
</robot>"""


def test_mimic_gripper() -> None:
    tree = loads_quiet(GRIPPER).tree()
    assert tree.joint_order == ("left_joint",) and tree.dof == 1
    # left at y = 0.01 + 0.03; right follows -1 * 0.03 - 0.002: y = -0.01 - 0.032.
    X = K.fk(tree, [0.03])
    assert np.abs(X[1, :3, 3] - [0, 0.04, 0.1]).max() < 1e-15
    assert np.abs(X[2, :3, 3] - [0, -0.042, 0.1]).max() < 1e-15
    Xb = K.fk(tree, np.array([[0.03], [0.0]]))
    assert np.abs(Xb[0] - X).max() < 1e-15
    assert np.abs(Xb[1, 2, :3, 3] - [0, -0.012, 0.1]).max() < 1e-15
    with pytest.raises(urdfkit.URDFError, match=r"mimic joint .*follows 'left_joint'"):
        K.fk(tree, {"right_joint": 0.1})


def test_talos_mimic_joints_follow_their_source() -> None:
    robot = load_quiet(erd_file("talos_full_v2.urdf"))
    tree = robot.tree()
    mimics = [j for j in robot.joints if j.mimic is not None]
    assert len(mimics) == 12
    q = K.random_configuration(tree, rng=11)
    X = K.fk(tree, q)
    for j in mimics:
        src = robot.joint(j.mimic.joint)
        # Follow the chain by hand: value = multiplier * source + offset.
        value_of_src = q[tree.q_slice(src.name)][0] if src.name in tree.joint_order else (
            src.mimic.factor * q[tree.q_slice(src.mimic.joint)][0] + src.mimic.shift)
        value = j.mimic.factor * value_of_src + j.mimic.shift
        ax = np.array(j.axis_or_default) / np.linalg.norm(j.axis_or_default)
        want = (X[tree.link_index(j.parent)] @ j.origin.matrix()
                @ SE3.AngleAxis(value, ax).A)
        assert np.abs(X[tree.link_index(j.child)] - want).max() < 1e-12


# -- joint-axis and precision traps -------------------------------------------------------

def test_noisy_axis_matches_exact_axis() -> None:
    noisy = chain_robot([("revolute", '<axis xyz="-2.22e-16 -0.9999999999999998 0"/>'
                                      '<limit lower="-3" upper="3" effort="1" velocity="1"/>'),
                         ("fixed", '<origin xyz="1 0 0"/>')])
    tree = loads_quiet(noisy).tree()
    for t in (0.3, -2.5, 1.5707963267948966):
        # Rotation about -y by t is rotation about y by -t: x maps to (cos t, 0, sin t).
        X = K.fk(tree, [t], "l2")
        assert np.abs(X[:3, 3] - [math.cos(t), 0.0, math.sin(t)]).max() < 1e-15
        assert np.abs(X - SE3.Ry(-t).A @ pose(np.eye(3), (1, 0, 0))).max() < 1e-15


def test_non_unit_axis_is_normalized() -> None:
    inner = '<axis xyz="0 0 {}"/>'
    a = chain_robot([("continuous", inner.format(1)), ("fixed", '<origin xyz="1 0 0"/>')])
    b = chain_robot([("continuous", inner.format(5)), ("fixed", '<origin xyz="1 0 0"/>')])
    with pytest.warns(urdfkit.URDFWarning, match="non-unit-axis"):
        rb = urdfkit.loads(b)
    Q = K.random_configuration(rb.tree(), 7, rng=0)
    assert np.abs(K.fk(loads_quiet(a).tree(), Q) - K.fk(rb.tree(), Q)).max() < 1e-15


def test_zero_axis_does_not_move() -> None:
    text = chain_robot([("revolute", '<axis xyz="0 0 0"/><origin xyz="0 1 0"/>'
                                     '<limit lower="-3" upper="3" effort="1" velocity="1"/>')])
    with pytest.warns(urdfkit.URDFWarning, match="zero-axis"):
        robot = urdfkit.loads(text)
    tree = robot.tree()
    assert tree.dof == 1
    want = pose(np.eye(3), (0, 1, 0))
    assert np.array_equal(K.fk(tree, [2.0], "l1"), want)
    assert np.array_equal(K.fk(tree, np.array([[2.0], [-1.0]]), "l1")[1], want)


@pytest.mark.parametrize("rpy", [(0.3, math.pi / 2, -0.7), (0.3, math.pi / 2 - 1e-9, -0.7),
                                 (-1.2, -math.pi / 2 + 1e-12, 2.9), (math.pi, 0.0, math.pi)])
def test_rpy_near_gimbal_lock_matches_spatialmath(rpy: tuple[float, float, float]) -> None:
    r, p, y = rpy
    text = chain_robot([("fixed", f'<origin xyz="0.1 0.2 0.3" rpy="{r!r} {p!r} {y!r}"/>'),
                        ("revolute", '<axis xyz="0 0 1"/><origin xyz="0 0 0.5" '
                                     f'rpy="{y!r} {p!r} {r!r}"/><limit lower="-3" upper="3" '
                                     'effort="1" velocity="1"/>')])
    tree = loads_quiet(text).tree()
    want1 = SE3(0.1, 0.2, 0.3) * SE3.RPY(r, p, y, order="zyx")
    want2 = want1 * SE3(0, 0, 0.5) * SE3.RPY(y, p, r, order="zyx") * SE3.Rz(0.4)
    X = K.fk(tree, [0.4])
    assert np.abs(X[1] - want1.A).max() < 1e-15
    assert np.abs(X[2] - want2.A).max() < 1e-14
    assert np.abs(K.fk(tree, np.array([[0.4]]))[0] - X).max() < 1e-15


def test_float64_precision() -> None:
    # A 1000 m lever turned by 1e-9 rad moves its tip by 1000 * sin(1e-9) ~ 1e-6 m along y
    # and by 1000 * (1 - cos(1e-9)) ~ 5e-16 m along x; float32 constants would lose it.
    text = chain_robot([("continuous", '<axis xyz="0 0 1"/>'),
                        ("fixed", '<origin xyz="1000 0 0"/>')])
    tree = loads_quiet(text).tree()
    assert tree.X_PJ.dtype == np.float64
    for X in (K.fk(tree, [1e-9], "l2"), K.fk(tree, np.array([[1e-9]]), "l2")[0]):
        assert X.dtype == np.float64
        assert abs(X[1, 3] - 1000 * math.sin(1e-9)) < 1e-18
        assert abs(X[0, 3] - 1000 * math.cos(1e-9)) < 1e-12


def test_deep_chain_fk() -> None:
    # 10,000 links, each joint 1 mm along x then a turn t about z: the tip is at
    # 0.001 * sum_{k<n} (cos kt, sin kt) = 0.001 * (1 - e^{i n t}) / (1 - e^{i t}).
    n = 10_000
    text = chain_robot([("continuous", '<origin xyz="0.001 0 0"/><axis xyz="0 0 1"/>')] * n)
    tree = loads_quiet(text).tree()
    t = 1e-3
    z = 0.001 * (1 - np.exp(1j * n * t)) / (1 - np.exp(1j * t))
    for X in (K.fk(tree, np.full(n, t), f"l{n}"),
              K.fk(tree, np.full((2, n), t), f"l{n}")[1]):
        assert abs(X[0, 3] - z.real) < 1e-11 and abs(X[1, 3] - z.imag) < 1e-11
        assert np.abs(X[:3, :3] - Rz(n * t)).max() < 1e-11


# -- batching and inputs ---------------------------------------------------------------------

@pytest.mark.parametrize("name", ["panda.urdf", "talos_full_v2.urdf", "tiago_dual.urdf",
                                  "pr2.urdf", "icub.urdf"])
def test_batched_equals_stacked_single(name: str) -> None:
    tree = load_quiet(erd_file(name)).tree()
    Q = K.random_configuration(tree, (2, 3), rng=1)
    X = K.fk(tree, Q)
    assert X.shape == (2, 3, tree.n_links, 4, 4)
    for a in range(2):
        for b in range(3):
            assert np.abs(X[a, b] - K.fk(tree, Q[a, b])).max() < 1e-13
    tip = tree.leaves[-1]
    Xt = K.fk(tree, Q, tip)
    assert Xt.shape == (2, 3, 4, 4)
    assert np.abs(Xt - X[..., tree.link_index(tip), :, :]).max() < 1e-13
    two = K.fk_links(tree, Q, [tip, tree.root])
    assert np.abs(two[..., 0, :, :] - Xt).max() < 1e-13


def test_batches_across_chunks(panda: urdfkit.Robot) -> None:
    tree = panda.tree()
    n = 2 * CHUNK + 3
    Q = K.random_configuration(tree, n, rng=2)
    X = K.fk(tree, Q, "panda_hand")
    for k in (0, CHUNK - 1, CHUNK, 2 * CHUNK, n - 1):
        assert np.abs(X[k] - K.fk(tree, Q[k], "panda_hand")).max() < 1e-13


def test_q_shape_error_names_joints(planar2: urdfkit.Robot) -> None:
    with pytest.raises(urdfkit.URDFError, match=r"q has shape \(3,\), expected \(\.\.\., 2\): "
                       "q1, q2"):
        planar2.fk([1, 2, 3])
    with pytest.raises(urdfkit.URDFError, match=r"shape \(\)"):
        planar2.fk(1.0)
    with pytest.raises(urdfkit.URDFError, match="not an array of numbers"):
        planar2.fk(["a", "b"])


def test_mapping_configurations(planar2: urdfkit.Robot) -> None:
    tree = planar2.tree()
    assert np.array_equal(K.fk(tree, {"q2": 0.5}), K.fk(tree, [0.0, 0.5]))
    Xb = K.fk(tree, {"q1": np.array([0.1, 0.2]), "q2": 0.5}, "end")
    assert Xb.shape == (2, 4, 4)
    assert np.abs(Xb[1] - K.fk(tree, [0.2, 0.5], "end")).max() < 1e-15
    with pytest.raises(urdfkit.UnknownNameError, match="did you mean 'q1'"):
        K.fk(tree, {"q_1": 0.0})
    with pytest.raises(urdfkit.URDFError, match="'tool' is fixed"):
        K.fk(tree, {"tool": 0.0})


def test_zero_dof_and_single_link() -> None:
    single = loads_quiet('<robot name="s"><link name="only"/></robot>').tree()
    assert np.array_equal(K.fk(single), np.eye(4)[None])
    assert K.fk(single, np.zeros((5, 0))).shape == (5, 1, 4, 4)
    fixed = loads_quiet(chain_robot([("fixed", '<origin xyz="1 2 3"/>')])).tree()
    assert np.array_equal(K.fk(fixed, [], "l1"), pose(np.eye(3), (1, 2, 3)))
    assert K.random_configuration(fixed, 4).shape == (4, 0)


def test_random_configurations_within_limits(panda: urdfkit.Robot) -> None:
    tree = panda.tree()
    Q = K.random_configuration(tree, 1000, rng=0)
    assert Q.shape == (1000, tree.dof)
    assert bool(K.within_limits(tree, Q).all())
    assert np.array_equal(Q, K.random_configuration(tree, 1000, rng=0))
    assert K.random_configuration(tree).shape == (tree.dof,)
    lower = np.array([j.limit.lower for j in panda.actuated_joints])
    upper = np.array([j.limit.upper for j in panda.actuated_joints])
    assert (lower <= Q).all() and (upper >= Q).all()
    bad = Q[0] + 10
    assert not K.within_limits(tree, bad)
    assert np.array_equal(K.clamp(tree, bad), upper)


def test_random_unlimited_and_floating() -> None:
    text = chain_robot([("continuous", ""), ("floating", ""), ("planar", "")])
    tree = loads_quiet(text).tree()
    Q = K.random_configuration(tree, 500, rng=4)
    assert (np.abs(Q[:, 0]) <= math.pi).all() and (np.abs(Q[:, 8:10]) <= 1).all()
    assert np.allclose(np.linalg.norm(Q[:, 4:8], axis=1), 1.0)
    assert (np.abs(Q[:, 10]) <= math.pi).all()
    assert K.within_limits(tree, Q).all()
    q = K.clamp(tree, np.r_[0.0, 0, 0, 0, 0, 0, 0, 2.0, 0, 0, 0])
    assert q[4:8].tolist() == [0.0, 0.0, 0.0, 1.0]


def test_geometry_poses() -> None:
    robot = urdfkit.load(EXAMPLES / "planar2_visual.urdf")
    # q1 = pi/2: link1 points along +y; its bar's centre is 0.5 m along it: (0, 0.5, 0).
    poses = K.geometry_poses(robot, [math.pi / 2, 0.0])
    assert [(g.link, g.kind, g.index) for g in poses] == [
        ("link1", "visual", 0), ("link2", "visual", 0), ("end", "visual", 0)]
    assert np.abs(poses[0].pose[:3, 3] - [0.0, 0.5, 0.0]).max() < 1e-15
    # link2 at (0, 1, 0) also along +y: bar centre (0, 1.5, 0); end at (0, 2, 0).
    assert np.abs(poses[1].pose[:3, 3] - [0.0, 1.5, 0.0]).max() < 1e-15
    assert np.abs(poses[2].pose[:3, 3] - [0.0, 2.0, 0.0]).max() < 1e-15
    assert K.geometry_poses(robot, kind="collision") == []
    batch = K.geometry_poses(robot.tree(), np.zeros((3, 2)), kind="visual")
    assert batch[0].pose.shape == (3, 4, 4)


# -- SE3 edge -------------------------------------------------------------------------------

def test_se3_conversions(planar2: urdfkit.Robot) -> None:
    tree = planar2.tree()
    q = [0.0, math.pi / 4]
    one = fk_se3(tree, q, "end")
    assert isinstance(one, SE3) and len(one) == 1
    c = math.cos(math.pi / 4)
    assert np.abs(one.A - (SE3(1 + c, c, 0) * SE3.Rz(math.pi / 4)).A).max() < 1e-15
    many = fk_se3(tree, np.zeros((5, 2)), "end")
    assert len(many) == 5 and np.abs(many[4].t - [2, 0, 0]).max() < 1e-15
    per_link = fk_se3(tree, q)
    assert set(per_link) == set(tree.link_names)
    X = K.fk(tree, np.zeros((5, 2)), "end")
    assert np.array_equal(as_matrix(to_se3(X)), X)
    assert np.array_equal(as_matrix(to_se3(X[0])), X[0])
    assert np.array_equal(as_matrix(X[0]), X[0])
    with pytest.raises(ValueError, match="expected poses"):
        to_se3(np.eye(3))


# -- CLI ----------------------------------------------------------------------------------

def test_cli_fk_json(capsys: pytest.CaptureFixture[str]) -> None:
    path = str(EXAMPLES / "planar2.urdf")
    assert main(["fk", path, "--q", "0,pi/4", "--link", "end", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == ["end"]
    c = math.cos(math.pi / 4)
    assert np.abs(np.array(data["end"]) - pose(Rz(math.pi / 4), (1 + c, c, 0))).max() < 1e-15
    assert main(["fk", path, "--q-name", "q2=0.7853981633974483", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == ["base_link", "link1", "link2", "end"]
    assert np.abs(np.array(data["end"])[:3, 3] - [1 + c, c, 0]).max() < 1e-15


def test_cli_fk_text_and_errors(capsys: pytest.CaptureFixture[str]) -> None:
    path = str(EXAMPLES / "planar2.urdf")
    assert main(["fk", path]) == 0
    out = capsys.readouterr().out
    assert "end:" in out and "2.000000000" in out
    # Every wrong argument is a usage error (exit 2) with its code, wherever it is found.
    assert main(["fk", path, "--q", "1"]) == 2
    assert "[config-count] --q '1' has 1 value, expected 2 (joint order: q1, q2" \
        in capsys.readouterr().err
    assert main(["fk", path, "--q", "1,abc"]) == 2
    assert "[config-syntax] --q value 2 (joint 'q2'), 'abc': unknown name 'abc'" \
        in capsys.readouterr().err
    assert main(["fk", path, "--link", "nowhere"]) == 2
    assert "[unknown-name] no link named 'nowhere'" in capsys.readouterr().err
    assert main(["fk", path, "--q-name", "tool=1"]) == 2
    assert "[config-joint] --q-name 'tool=1': joint 'tool' is fixed" in capsys.readouterr().err


def test_cli_fk_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["fk", str(tmp_path / "none.urdf")])
    assert code == 1
    assert "Traceback" not in capsys.readouterr().err


def test_empty_batch(planar2: urdfkit.Robot) -> None:
    tree = planar2.tree()
    assert K.fk(tree, np.zeros((0, 2))).shape == (0, 4, 4, 4)
    assert K.fk(tree, np.zeros((3, 0, 2)), "end").shape == (3, 0, 4, 4)
    assert K.jacobian(tree, np.zeros((0, 2)), "end").shape == (0, 6, 2)


def test_mimic_of_fixed_joint_sits_at_offset() -> None:
    # A fixed joint's value is 0, so the mimic's value is multiplier * 0 + offset = 0.5:
    # the child of the continuous joint about z is turned by 0.5 rad.
    text = chain_robot([("fixed", ""), ("continuous", '<axis xyz="0 0 1"/>'
                                      '<mimic joint="j0" multiplier="3" offset="0.5"/>')])
    with pytest.warns(urdfkit.URDFWarning, match="mimic-fixed"):
        tree = urdfkit.loads(text).tree()
    assert tree.dof == 0
    assert np.abs(K.fk(tree, [], "l2")[:3, :3] - Rz(0.5)).max() < 1e-15
    assert np.abs(K.fk(tree, np.zeros((2, 0)), "l2")[1, :3, :3] - Rz(0.5)).max() < 1e-15
