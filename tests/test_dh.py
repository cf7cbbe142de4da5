"""Denavit-Hartenberg extraction: hand-computed tables, published tables, every serial
chain of the real-robot corpora against pinocchio, failures, exports and the CLI."""

from __future__ import annotations

import json
import math
import re
import sys
import zlib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import urdfkit
from _helpers import dh_reference, pin_chain_fk, rz, serial_chains, tx, tz
from conftest import EXAMPLES, distribution_files, erd_file, load_quiet, loads_quiet
from urdfkit import JointType, NotDHExpressible
from urdfkit.cli import main
from urdfkit.dh import DHRow, DHTable, extract_dh, to_robot
from urdfkit.kinematics import fk

CONVENTIONS = ("standard", "modified")
HALF_PI = math.pi / 2


def sample(table: DHTable, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo = np.array([r.qlim[0] if r.qlim else -math.pi for r in table.rows])
    hi = np.array([r.qlim[1] if r.qlim else math.pi for r in table.rows])
    out: np.ndarray = lo + (hi - lo) * rng.random((n, table.dof))
    return out


# -- the seed arm ---------------------------------------------------------------------

def test_planar_arm_standard_is_exact() -> None:
    robot = load_quiet(EXAMPLES / "planar2.urdf")
    t = robot.dh()
    assert t.convention == "standard"
    assert t.rows == (DHRow("q1", "R", 0.0, 0.0, 1.0, 0.0), DHRow("q2", "R", 0.0, 0.0, 1.0, 0.0))
    assert t.base_is_identity and t.tool_is_identity
    assert np.array_equal(t.base, np.eye(4)) and np.array_equal(t.tool, np.eye(4))
    assert t.to_ets() == "Rz(q1) Tx(1) Rz(q2) Tx(1)"
    assert str(t) == t.to_ets()
    assert t.max_error < 1e-12 and t.n_checked >= 203
    # Hand calculation: tip at (cos q1 + cos(q1 + q2), sin q1 + sin(q1 + q2), 0).
    q = np.array([0.3, -1.1])
    p = t.fk(q)[:3, 3]
    assert p == pytest.approx([math.cos(0.3) + math.cos(-0.8), math.sin(0.3) + math.sin(-0.8), 0])


def test_planar_arm_modified() -> None:
    t = load_quiet(EXAMPLES / "planar2.urdf").dh(convention="modified")
    # Craig: frame i on axis i; row 2 carries a_1 = 1; the last link's 1 m is the tool.
    assert [(r.alpha, r.a, r.theta, r.d) for r in t.rows] == [(0, 0, 0, 0), (0, 1, 0, 0)]
    assert t.base_is_identity and not t.tool_is_identity
    assert np.array_equal(t.tool, tx(1.0))
    assert t.to_ets() == "Rz(q1) Tx(1) Rz(q2) Tx(1)"


def test_robot_dh_forwards_keywords() -> None:
    robot = load_quiet(EXAMPLES / "planar2.urdf")
    t = robot.dh("link1", "end", convention="modified", tol=1e-8)
    assert t.joint_names == ("q2",) and t.base_link == "link1" and t.tip_link == "end"
    assert extract_dh(robot, tip="end").rows == robot.dh().rows


# -- published tables -------------------------------------------------------------------

# Universal Robots' published UR5 table (standard DH), from its "base" frame, which
# ur_description puts at base_link turned by Rz(pi).
UR5_D = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823]
UR5_A = [0, -0.425, -0.39225, 0, 0, 0]
UR5_ALPHA = [HALF_PI, 0, 0, HALF_PI, -HALF_PI, 0]


def test_ur5_matches_the_published_table() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    t = robot.dh("base_link", "tool0")
    assert t.base_is_identity and t.tool_is_identity
    assert [r.d for r in t.rows] == pytest.approx(UR5_D, abs=1e-12)
    assert [abs(r.a) for r in t.rows] == pytest.approx(np.abs(UR5_A), abs=1e-12)
    assert [abs(r.alpha) for r in t.rows] == pytest.approx(np.abs(UR5_ALPHA), abs=1e-10)
    # The published table with base Rz(pi) has our FK, at any configuration.
    Q = sample(t, 50, 1)
    pub = [UR5_ALPHA, UR5_A]
    for q in Q:
        ref = rz(math.pi) @ dh_reference(
            [(0.0, d, a, al) for d, a, al in zip(UR5_D, pub[1], pub[0], strict=True)],
            "RRRRRR", q, "standard")
        assert np.abs(t.fk(q) - ref).max() < 1e-9
    m = robot.dh("base_link", "tool0", convention="modified")
    assert [m.rows[i].d for i in range(6)] == pytest.approx(UR5_D, abs=1e-12)
    assert [abs(m.rows[i + 1].a) for i in range(5)] == pytest.approx(np.abs(UR5_A[:5]),
                                                                     abs=1e-12)


def test_ur5_without_tip_lists_the_tips() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    with pytest.raises(NotDHExpressible, match="choose a tip among") as info:
        robot.dh()
    for leaf in ("ee_link", "tool0"):
        assert leaf in str(info.value)


# Franka Emika's published modified DH parameters (Panda), and the flange Tz(0.107).
PANDA_A = [0, 0, 0, 0.0825, -0.0825, 0, 0.088]
PANDA_D = [0.333, 0, 0.316, 0, 0.384, 0, 0]
PANDA_ALPHA = [0, -HALF_PI, HALF_PI, HALF_PI, -HALF_PI, HALF_PI, HALF_PI]


def test_panda_matches_frankas_modified_table() -> None:
    robot = load_quiet(erd_file("panda.urdf"))
    t = robot.dh("panda_link0", "panda_link7", convention="modified")
    assert t.base_is_identity and t.tool_is_identity
    assert [r.a for r in t.rows] == pytest.approx(PANDA_A, abs=1e-12)
    assert [r.d for r in t.rows] == pytest.approx(PANDA_D, abs=1e-12)
    assert [r.alpha for r in t.rows] == pytest.approx(PANDA_ALPHA, abs=1e-12)
    assert [r.theta for r in t.rows] == [0.0] * 7
    # To the flange: the published table followed by Tz(0.107).
    f = robot.dh("panda_link0", "panda_link8", convention="modified")
    rows = list(zip([0.0] * 7, PANDA_D, PANDA_A, PANDA_ALPHA, strict=True))
    for q in sample(f, 30, 2):
        ref = dh_reference(rows, "R" * 7, q, "modified") @ tz(0.107)
        assert np.abs(f.fk(q) - ref).max() < 1e-12


# -- every serial chain of the corpora -----------------------------------------------------

CORPUS = [p for p in distribution_files("example-robot-data", ".urdf")] + [
    p for p in distribution_files("rtb-data", ".urdf") if p.name != "test.urdf"]
CORPUS_IDS = [f"{p.parent.parent.name}/{p.name}" for p in CORPUS]


@pytest.mark.parametrize("path", CORPUS, ids=CORPUS_IDS)
def test_every_serial_chain_matches_pinocchio(path: Path) -> None:
    robot = load_quiet(path)
    if not robot.links:
        return  # ur3.urdf is empty: nothing to extract
    chains = serial_chains(robot)
    model = pin.buildModelFromUrdf(str(path))
    tree = robot.tree()
    seed = zlib.crc32(path.name.encode())
    for base, tip in chains:
        for conv in CONVENTIONS:
            t = robot.dh(base, tip, convention=conv)
            assert t.max_error < 1e-9, (base, tip, conv)
            Q = sample(t, 20, seed)
            ours = t.fk(Q)
            ref = pin_chain_fk(model, base, tip, t.joint_names, Q)
            assert np.abs(ours - ref).max() < 1e-9, (base, tip, conv)
            kin = fk(tree, {n: Q[:, i] for i, n in enumerate(t.joint_names)}, link=tip,
                     base=base)
            assert np.abs(ours - kin).max() < 1e-9, (base, tip, conv)


def test_corpus_has_the_expected_arms() -> None:
    names = {p.name for p in CORPUS}
    for arm in ("ur3_robot.urdf", "ur5_robot.urdf", "ur10_robot.urdf", "panda.urdf",
                "xarm7.urdf", "kinova.urdf", "z1.urdf", "so100.urdf", "so101.urdf"):
        assert arm in names
    legs = serial_chains(load_quiet(erd_file("solo12.urdf")))
    assert len(legs) == 4  # four 3-joint legs below the base


# -- geometry cases, hand-computed ------------------------------------------------------------

def J(kind: str, xyz: str = "0 0 0", rpy: str = "0 0 0", axis: str = "0 0 1",
      extra: str = "") -> str:
    """The inside of a <joint> after its name: type, origin, axis and ``extra``."""
    return f'type="{kind}"><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>{extra}'


def build(*specs: str) -> urdfkit.Robot:
    """A serial robot l0 -> l1 -> ... with joints j1, j2, ... from :func:`J` specs."""
    joints = list(specs)
    n = len(joints)
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 1))
    body = ""
    for i, s in enumerate(joints):
        kind = re.match(r'type="(\w+)"', s)
        assert kind is not None
        lim = ('<limit lower="-2" upper="2" effort="1" velocity="1"/>'
               if kind.group(1) in ("revolute", "prismatic") else "")
        body += (f'<joint name="j{i + 1}" {s}<parent link="l{i}"/><child link="l{i + 1}"/>'
                 f"{lim}</joint>")
    return loads_quiet(f'<robot name="r">{links}{body}</robot>')


def test_skew_axes_give_the_common_normal() -> None:
    # Axis 1: z through the origin; axis 2: x direction through (0, 0.3, 0.5), i.e. the
    # common normal is y, of length 0.3; d1 = 0.5 and alpha1 = -pi/2 (z onto x about y).
    robot = build(J("revolute"), J("revolute", "0 0.3 0.5", axis="1 0 0"))
    t = robot.dh(convention="standard")
    r = t.rows[0]
    assert (r.d, abs(r.a), abs(r.alpha)) == pytest.approx((0.5, 0.3, HALF_PI))
    assert t.max_error < 1e-12
    m = robot.dh(convention="modified")
    assert (abs(m.rows[1].a), abs(m.rows[1].alpha), m.rows[0].d) == pytest.approx(
        (0.3, HALF_PI, 0.5), abs=1e-12)


def test_intersecting_axes_have_zero_a() -> None:
    robot = build(J("revolute", "0 0 0.2"), J("revolute", "0 0 0.3", axis="0 1 0"))
    t = robot.dh()
    assert (t.rows[0].d, t.rows[0].a, abs(t.rows[0].alpha)) == pytest.approx(
        (0.5, 0.0, HALF_PI))
    assert any("intersect" in n for n in t.notes)


def test_parallel_axes_put_d_to_zero() -> None:
    # Three parallel z axes at x = 0, 0.4 and 0.7.  Frame 0 sits at the base origin
    # (the foot of the base origin on axis 1), the common normals pass through the
    # previous origin (d = 0), and the tip height 0.1 + 0.7 - 0.2 lands in d_3.
    robot = build(J("revolute", "0 0 0.1"), J("revolute", "0.4 0 0.7"),
                  J("revolute", "0.3 0 -0.2"))
    t = robot.dh()
    assert [r.a for r in t.rows] == pytest.approx([0.4, 0.3, 0.0])
    assert [r.d for r in t.rows] == pytest.approx([0.0, 0.0, 0.6])
    assert sum("parallel" in n and "d = 0" in n for n in t.notes) == 2
    assert t.base_is_identity and t.tool_is_identity


def test_coincident_axes() -> None:
    robot = build(J("revolute", "0 0 0.1"), J("revolute", "0 0 0.4"),
                  J("revolute", "0 0 0.3", rpy="3.141592653589793 0 0"))
    for conv in CONVENTIONS:
        t = robot.dh(convention=conv)
        assert t.max_error < 1e-12
        assert any("coincide" in n for n in t.notes)
    # The flipped third axis turns its rotation sense: alpha = pi between joints 2 and 3.
    t = robot.dh()
    assert abs(t.rows[1].alpha) == pytest.approx(math.pi)
    assert sum(r.a for r in t.rows) == 0.0


def test_prismatic_joint_only_direction_matters() -> None:
    # A prismatic joint along x, off to the side: its line is moved to meet axis 1.
    robot = build(J("revolute"), J("prismatic", "0.2 0.5 0.1", axis="1 0 0"),
                  J("revolute", "0.1 0 0"))
    for conv in CONVENTIONS:
        t = robot.dh(convention=conv)
        assert [r.type for r in t.rows] == ["R", "P", "R"]
        assert t.max_error < 1e-12
        assert any("prismatic 'j2'" in n for n in t.notes)
    # Hand check at q = (0, 0.3, 0): the tip sits at (0.2 + 0.3 + 0.1, 0.5, 0.1).
    t = robot.dh()
    assert t.fk([0.0, 0.3, 0.0])[:3, 3] == pytest.approx([0.6, 0.5, 0.1])


def test_same_sense_as_urdf_never_a_sign_flip() -> None:
    # Axis -z: z of frame 0 points down, so theta = +q still turns the URDF way.
    robot = build(J("continuous", axis="0 0 -1"), J("fixed", "1 0 0"))
    t = robot.dh()
    q = 0.4
    assert t.base[:3, 2] == pytest.approx([0.0, 0.0, -1.0])
    assert t.fk([q])[:3, 3] == pytest.approx([math.cos(q), -math.sin(q), 0.0])


def test_fixed_joints_fold_into_base_and_tool() -> None:
    robot = build(J("fixed", "0 0 1", rpy="0 0 0.5"), J("revolute", axis="0 1 0"),
                  J("fixed", "0 0.2 0", rpy="0.1 0 0"))
    t = robot.dh()
    # The tip's origin lies on the last axis (0.2 along y) and its x axis is
    # perpendicular to it, so the tip is DH frame 1 itself; its roll 0.1 is in alpha.
    assert not t.base_is_identity and t.tool_is_identity
    assert t.rows[0].alpha == pytest.approx(HALF_PI + 0.1)
    assert t.max_error < 1e-12
    # base maps z onto the joint axis: frame 0's z is the URDF axis y turned by yaw 0.5.
    assert t.base[:3, 2] == pytest.approx([-math.sin(0.5), math.cos(0.5), 0.0])
    assert t.base[:3, 3] == pytest.approx([0, 0, 1])


# -- snapping -----------------------------------------------------------------------------

def test_snap_rounds_file_angles_and_reports_the_change() -> None:
    robot = build(J("revolute"), J("revolute", "0 0 0.3", rpy="1.5708 0 0"),
                  J("fixed", "0 0 0.5"))
    raw = robot.dh()
    assert raw.rows[0].alpha == pytest.approx(1.5708, abs=1e-12)
    assert raw.snap_change is None
    t = robot.dh(snap=1e-4)
    assert t.rows[0].alpha == HALF_PI
    assert t.snapped_joints == ("j2",)
    # Turning the tip by the 3.67e-6 rad difference changes its rotation entries by
    # about that much (more than the 0.5 m lever moves its origin: 0.5 * 3.67e-6).
    assert t.snap_change == pytest.approx(1.5708 - HALF_PI, rel=0.05)
    assert any("snapped" in n for n in t.notes)


# -- failures ---------------------------------------------------------------------------------

def test_planar_and_floating_joints_are_refused() -> None:
    for kind in ("planar", "floating"):
        robot = build(J("revolute"), J(kind, "0 0 1"))
        with pytest.raises(NotDHExpressible) as info:
            robot.dh()
        assert info.value.joint == "j2"
        assert kind in info.value.reason


def test_mimic_joint_is_refused() -> None:
    robot = build(J("revolute"), J("revolute", "1 0 0", extra='<mimic joint="j1"/>'))
    with pytest.raises(NotDHExpressible) as info:
        robot.dh()
    assert info.value.joint == "j2" and "mimic" in info.value.reason


def test_zero_axis_is_refused() -> None:
    robot = build(J("revolute"), J("revolute", "1 0 0", axis="0 0 0"))
    with pytest.raises(NotDHExpressible) as info:
        robot.dh()
    assert info.value.joint == "j2" and "zero" in info.value.reason


def test_no_movable_joint_is_refused() -> None:
    robot = build(J("fixed", "1 0 0"), J("fixed", "0 1 0"))
    with pytest.raises(NotDHExpressible, match="no movable joint") as info:
        robot.dh()
    assert info.value.joint is None


def test_tip_must_be_below_base() -> None:
    robot = load_quiet(EXAMPLES / "planar2.urdf")
    with pytest.raises(NotDHExpressible, match="not a descendant"):
        robot.dh(base="link2", tip="link1")
    with pytest.raises(urdfkit.UnknownNameError):
        robot.dh(tip="nowhere")


def test_bad_arguments() -> None:
    robot = load_quiet(EXAMPLES / "planar2.urdf")
    with pytest.raises(ValueError, match="convention"):
        robot.dh(convention="craig")
    with pytest.raises(ValueError, match="tol"):
        robot.dh(tol=0)


# -- exports ------------------------------------------------------------------------------------

def test_text_markdown_latex_matlab() -> None:
    t = load_quiet(erd_file("panda.urdf")).dh(tip="panda_link8", convention="modified")
    text = t.to_text()
    assert "panda_joint7" in text and "verified: max FK error" in text
    md = t.to_markdown().splitlines()
    assert sum(line.startswith("| ") for line in md) == 1 + 7
    tex = t.to_latex()
    assert tex.startswith("\\begin{tabular}") and tex.count("\\\\") == 1 + 7
    assert "\\frac{\\pi}{2}" in tex and "panda\\_joint1" in tex
    # MATLAB: the numbers read back exactly.
    ml = t.to_matlab()
    body = ml[ml.index("\ndh = [") + 7:ml.index("];")]
    values = [[float(v) for v in line.split("%")[0].replace(";", "").split()]
              for line in body.strip().splitlines()]
    assert np.array_equal(np.array(values), t.params)
    assert "sigma = [0 0 0 0 0 0 0];" in ml


def test_ets_of_a_prismatic_and_offset_chain() -> None:
    rows = (DHRow("a", "R", -HALF_PI, 0.2, 0.0, HALF_PI), DHRow("b", "P", 0.0, 0.1, 0.3, 0.0))
    t = DHTable(rows, "standard")
    assert t.to_ets() == "Rz(q1 - pi/2) Tz(0.2) Rx(pi/2) Tz(q2 + 0.1) Tx(0.3)"
    m = DHTable(rows, "modified")
    assert m.to_ets() == "Rx(pi/2) Rz(q1 - pi/2) Tz(0.2) Tx(0.3) Tz(q2 + 0.1)"


def test_json_round_trip() -> None:
    t = load_quiet(erd_file("ur5_robot.urdf")).dh("base_link", "tool0")
    back = DHTable.from_json(t.to_json())
    assert back.rows == t.rows and back.convention == t.convention
    assert np.array_equal(back.base, t.base) and np.array_equal(back.tool, t.tool)
    with pytest.raises(urdfkit.URDFError, match="not a DH table"):
        DHTable.from_json('{"convention": "standard"}')
    with pytest.raises(urdfkit.URDFError, match="not a DH table"):
        DHTable.from_json("[1, 2")


def test_se3_accessors() -> None:
    from spatialmath import SE3

    t = load_quiet(erd_file("ur5_robot.urdf")).dh("base_link", "ee_link")
    assert isinstance(t.tool_se3, SE3)
    assert np.array_equal(t.tool_se3.A, t.tool)
    assert np.array_equal(t.base_se3.A, t.base)


def test_to_rtb_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "roboticstoolbox", None)
    t = load_quiet(EXAMPLES / "planar2.urdf").dh()
    with pytest.raises(ImportError, match="roboticstoolbox-python"):
        t.to_rtb()


# -- and back ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("conv", CONVENTIONS)
def test_to_robot_round_trip_through_pinocchio(conv: str) -> None:
    src = load_quiet(erd_file("ur5_robot.urdf")).dh("base_link", "ee_link", convention=conv)
    robot = to_robot(src, "ur5_dh")
    text = urdfkit.dumps(robot)
    model = pin.buildModelFromXML(text)
    back = loads_quiet(text)
    assert back.root == "base_link" and "tool_link" in back.leaves
    assert all(lk.visuals for lk in back.links if lk.name.startswith("link")
               and lk.name != "link0")
    Q = sample(src, 20, 3)
    ref = pin_chain_fk(model, "base_link", "tool_link", src.joint_names, Q)
    assert np.abs(src.fk(Q) - ref).max() < 1e-12
    for conv2 in CONVENTIONS:
        again = back.dh(convention=conv2)
        assert np.abs(again.fk(Q) - ref).max() < 1e-12
        assert [r.qlim for r in again.rows] == [r.qlim for r in src.rows]


def test_to_robot_unbounded_joints() -> None:
    t = DHTable((DHRow("r", "R", 0.1, 0.2, 0.3, 0.4), DHRow("p", "P", 0.5, 0.0, 0.1, 0.0)))
    robot = to_robot(t)
    assert robot.joint("r").type is JointType.CONTINUOUS
    lim = robot.joint("p").limit
    assert lim is not None and lim.lower is not None and lim.lower < 0 < (lim.upper or 0)


# -- CLI --------------------------------------------------------------------------------------------

def test_cli_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dh", str(EXAMPLES / "planar2.urdf"), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"convention", "rows", "base", "tool", "ets", "max_error"} <= set(data)
    assert data["convention"] == "standard"
    assert data["rows"] == [
        {"joint": "q1", "type": "R", "theta": 0.0, "d": 0.0, "a": 1.0, "alpha": 0.0,
         "qlim": None},
        {"joint": "q2", "type": "R", "theta": 0.0, "d": 0.0, "a": 1.0, "alpha": 0.0,
         "qlim": None}]
    assert data["base"] == np.eye(4).tolist() and data["tool"] == np.eye(4).tolist()
    assert data["ets"] == "Rz(q1) Tx(1) Rz(q2) Tx(1)"
    assert isinstance(data["max_error"], float) and data["max_error"] < 1e-9


def test_cli_options(capsys: pytest.CaptureFixture[str]) -> None:
    path = str(erd_file("panda.urdf"))
    assert main(["dh", path, "--tip", "panda_link8", "--convention", "modified",
                 "--format", "markdown"]) == 0
    out = capsys.readouterr().out
    assert out.count("`panda_joint") == 7
    assert main(["dh", path, "--base", "panda_link2", "--tip", "panda_link5", "--format",
                 "latex", "--snap", "1e-6"]) == 0
    assert "\\begin{tabular}" in capsys.readouterr().out
    assert main(["dh", path, "--tip", "panda_link8", "--format", "text"]) == 0
    assert "standard DH table of panda" in capsys.readouterr().out
    assert main(["dh", path, "--tip", "panda_link8", "--format", "ets"]) == 0
    assert capsys.readouterr().out.startswith("Rz(q1) Tz(0.333) Rx(-pi/2) Rz(q2)")
    assert main(["dh", path, "--tip", "panda_link8", "--format", "matlab"]) == 0
    assert "sigma = [0 0 0 0 0 0 0];" in capsys.readouterr().out
    assert main(["dh", path, "--tip", "panda_link8", "--snap", "-1"]) == 2
    assert "--snap must be positive" in capsys.readouterr().err


def test_cli_not_expressible_is_one_line(capsys: pytest.CaptureFixture[str],
                                         tmp_path: Path) -> None:
    f = tmp_path / "planar_joint.urdf"
    f.write_text(urdfkit.dumps(build(J("revolute"), J("planar", "0 0 1"))))
    assert main(["dh", str(f)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "not DH-expressible" in err and "'j2'" in err
    assert main(["dh", str(erd_file("panda.urdf"))]) == 1
    assert "choose a tip among" in capsys.readouterr().err


def test_cli_dh2urdf(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    src = str(erd_file("ur5_robot.urdf"))
    assert main(["dh", src, "--base", "base_link", "--tip", "tool0", "--format", "json"]) == 0
    table = tmp_path / "ur5.json"
    table.write_text(capsys.readouterr().out)
    out = tmp_path / "ur5_dh.urdf"
    assert main(["dh2urdf", str(table), "-o", str(out)]) == 0
    model = pin.buildModelFromUrdf(str(out))
    t = DHTable.from_json(table.read_text())
    Q = sample(t, 10, 4)
    ref = pin_chain_fk(model, "base_link", "tool_link", t.joint_names, Q)
    orig = pin_chain_fk(pin.buildModelFromUrdf(src), "base_link", "tool0", t.joint_names, Q)
    assert np.abs(ref - orig).max() < 1e-9
    bad = tmp_path / "bad.json"
    bad.write_text('{"rows": [{"type": "X"}]}')
    assert main(["dh2urdf", str(bad)]) == 1
    assert "not a DH table" in capsys.readouterr().err
