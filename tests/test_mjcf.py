"""URDF -> MJCF: MuJoCo compiles the output and its kinematics and mass properties are
urdfkit's (docs/mjcf.md).

MuJoCo is the independent side: body poses come from its ``mj_kinematics``, masses,
COMs and inertias from its compiler, mimic residuals from its constraint rows.  Counts
and coefficients are read from the URDF text with lxml in the test, not through urdfkit.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh
from lxml import etree

import urdfkit
from conftest import erd_file, erd_urdfs, load_quiet, loads_quiet
from urdfkit import mjcf
from urdfkit.cli import main
from urdfkit.errors import BadArgumentError, URDFError

ERD = [p for p in erd_urdfs() if etree.parse(str(p)).getroot().find("link") is not None]


def _xml(text: str) -> str:
    """Test URDF text with ``<I v="x"/>`` standing for a diagonal inertia x, x, x (kg m^2)."""
    return re.sub(r'<I v="([^"]+)"/>',
                  r'<inertia ixx="\1" iyy="\1" izz="\1" ixy="0" ixz="0" iyz="0"/>', text)


def _physical(ixx: float, ixy: float, ixz: float, iyy: float, iyz: float, izz: float) -> bool:
    w = np.linalg.eigvalsh(np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]))
    return bool(w[0] >= -1e-12 * max(abs(w[2]), 1e-300) and w[0] + w[1] >= w[2] * (1 - 1e-12))


def _urdf_facts(path: Path) -> dict[str, object]:
    """Masses, mimic coefficients and actuated joints, read with lxml alone."""
    root = etree.parse(str(path)).getroot()
    masses = {lk.get("name"): float(lk.find("inertial/mass").get("value"))
              for lk in root.findall("link") if lk.find("inertial/mass") is not None}
    nonphysical = set()
    for lk in root.findall("link"):
        ine = lk.find("inertial/inertia")
        if ine is not None and float(lk.find("inertial/mass").get("value")) > 0 and not \
                _physical(*(float(ine.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))):
            nonphysical.add(lk.get("name"))
    mimics = {}
    actuated = []
    names = {j.get("name") for j in root.findall("joint")}
    for j in root.findall("joint"):
        m = j.find("mimic")
        if j.get("type") == "fixed":
            continue
        if m is not None and m.get("joint") in names - {j.get("name")}:
            mimics[j.get("name")] = (m.get("joint"), float(m.get("multiplier", "1")),
                                     float(m.get("offset", "0")))
        elif j.get("type") in ("revolute", "continuous", "prismatic"):
            actuated.append(j.get("name"))
    return {"masses": masses, "mimics": mimics, "actuated": actuated,
            "nonphysical": nonphysical}


@pytest.mark.parametrize("path", ERD, ids=[f"{p.parent.parent.name}/{p.name}" for p in ERD])
def test_every_example_robot_converts_and_matches(path: Path) -> None:
    robot = load_quiet(path)
    facts = _urdf_facts(path)
    if facts["nonphysical"]:
        # MuJoCo cannot represent these inertias: the default refuses, naming a culprit.
        with pytest.raises(URDFError) as err:
            mjcf.convert(robot, geometry="none")
        assert err.value.code == "mjcf-inertia"
        assert any(repr(n) in str(err.value) for n in facts["nonphysical"])
        res = mjcf.convert(robot, geometry="none", inertia="balance")
        assert set(res.changed_inertia) == facts["nonphysical"]
    else:
        res = mjcf.convert(robot, geometry="none")
        assert not res.changed_inertia
    model = mujoco.MjModel.from_xml_string(res.xml)
    report = mjcf.verify(robot, res, n=100, seed=1)
    assert report.configurations == 101 and report.bodies == len(robot.links)
    assert report.max_position_error < 1e-9 and report.max_rotation_error < 1e-9, report
    assert report.max_mass_error < 1e-9 and report.max_inertia_error < 1e-9, report
    assert report.max_com_error < 1e-9 and report.max_equality_error < 1e-9, report
    # Total mass: the file's <mass> values, plus 1e-12 kg per padded massless link.
    padded = sum(d.code == "mjcf-massless" for d in res.diagnostics)
    total = sum(facts["masses"].values())
    if path.name != "quadrotor_base.urdf" or total:
        assert abs(float(np.sum(model.body_mass)) - total) <= 1e-9 + 2e-12 * padded
    # One actuator per actuated joint, on that joint.
    assert model.nu == len(facts["actuated"])
    assert [model.joint(int(model.actuator_trnid[a, 0])).name for a in range(model.nu)] \
        == facts["actuated"]
    # Each mimic is an equality with the file's coefficients.
    eqs = {model.joint(int(model.eq_obj1id[e])).name: e for e in range(model.neq)}
    assert set(eqs) == set(facts["mimics"])
    for name, (leader, mult, off) in facts["mimics"].items():
        e = eqs[name]
        assert model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT
        assert model.joint(int(model.eq_obj2id[e])).name == leader
        assert list(model.eq_data[e, :5]) == [off, mult, 0.0, 0.0, 0.0]


# -- every joint type, by hand --------------------------------------------------------

ALL_TYPES = _xml("""<robot name="all">
  <link name="base"><inertial><mass value="2"/><I v="1"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0.1 0 0.05" rpy="0.3 0.2 0.1"/><mass value="1.5"/>
    <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0015" izz="0.025"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><I v="0.01"/></inertial></link>
  <link name="l3"><inertial><mass value="0.5"/><I v="0.01"/></inertial></link>
  <link name="tool"/>
  <link name="m1"><inertial><mass value="0.2"/><I v="0.001"/></inertial></link>
  <link name="m2"><inertial><mass value="0.2"/><I v="0.001"/></inertial></link>
  <link name="p"><inertial><mass value="3"/><I v="0.1"/></inertial></link>
  <link name="f"><inertial><mass value="1"/>
    <inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="g"><inertial><mass value="1"/><I v="0.1"/></inertial></link>
  <joint name="rev" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0.1 -0.2 0.3"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-1.5" upper="2" effort="40" velocity="2"/>
    <dynamics damping="0.7" friction="0.3"/></joint>
  <joint name="cont" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" quat_xyzw="0.1 0.2 0.3 0.927361849549570"/><axis xyz="1 0 0"/></joint>
  <joint name="pris" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.2 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.4" effort="100" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/>
    <origin xyz="0 0 0.1" rpy="1 0 0"/></joint>
  <joint name="mim1" type="revolute"><parent link="l3"/><child link="m1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="rev" multiplier="2" offset="0.1"/></joint>
  <joint name="mim2" type="continuous"><parent link="m1"/><child link="m2"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/><mimic joint="mim1" multiplier="-0.5" offset="0.2"/></joint>
  <joint name="pl" type="planar"><parent link="base"/><child link="p"/><origin xyz="1 0 0" rpy="0 0.4 0"/>
    <axis xyz="0 1 1"/></joint>
  <joint name="fl" type="floating"><parent link="base"/><child link="f"/>
    <origin xyz="0 1 0" rpy="0.2 0 0"/></joint>
  <joint name="nested" type="floating"><parent link="l2"/><child link="g"/><origin xyz="0 0 0.3"/></joint>
</robot>""")


def _set(model: mujoco.MjModel, data: mujoco.MjData, name: str, values: np.ndarray) -> None:
    adr = int(model.joint(name).qposadr[0])
    data.qpos[adr:adr + len(values)] = values


def _wxyz(R: np.ndarray) -> np.ndarray:
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, R.reshape(9))
    return q


def test_every_joint_type_matches_fk_with_qpos_set_by_hand() -> None:
    robot = loads_quiet(ALL_TYPES)
    res = mjcf.convert(robot)
    model = mujoco.MjModel.from_xml_string(res.xml)
    data = mujoco.MjData(model)
    tree = robot.tree()
    # The MuJoCo joints each URDF joint became: planar = two slides and a hinge, the
    # floating joint under the (welded) root a free joint, the nested one slides + ball.
    kinds = {m.urdf: m.kinds for m in res.joints}
    assert kinds["pl"] == ("slide", "slide", "hinge")
    assert kinds["fl"] == ("free",)
    assert kinds["nested"] == ("slide", "slide", "slide", "ball")
    assert kinds["tool_joint"] == ()
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = urdfkit.kinematics.random_configuration(tree, rng=rng)
        data.qpos[:] = model.qpos0
        v = {name: q[tree.q_slice(name)] for name in tree.joint_order}
        for name in ("rev", "cont", "pris"):
            _set(model, data, name, v[name])
        _set(model, data, "mim1", 2 * v["rev"] + 0.1)
        _set(model, data, "mim2", -0.5 * (2 * v["rev"] + 0.1) + 0.2)
        for k, coord in enumerate(("x", "y", "angle")):
            _set(model, data, f"pl_{coord}", v["pl"][k:k + 1])
        xyz, quat = v["nested"][:3], v["nested"][3:] / np.linalg.norm(v["nested"][3:])
        for k, coord in enumerate(("x", "y", "z")):
            _set(model, data, f"nested_{coord}", xyz[k:k + 1])
        _set(model, data, "nested_rotation", quat[[3, 0, 1, 2]])
        # A free joint's qpos is the body's world pose: origin of fl, then its motion.
        T = robot.joint("fl").origin.matrix()
        M = np.eye(4)
        M[:3, 3] = v["fl"][:3]
        M[:3, :3] = _rot_xyzw(v["fl"][3:])
        P = T @ M
        _set(model, data, "fl", np.r_[P[:3, 3], _wxyz(P[:3, :3])])
        mujoco.mj_kinematics(model, data)
        X = urdfkit.kinematics.fk(tree, q)
        for i, link in enumerate(tree.link_names):
            b = model.body(link).id
            np.testing.assert_allclose(data.xpos[b], X[i, :3, 3], atol=1e-9, err_msg=link)
            np.testing.assert_allclose(data.xmat[b].reshape(3, 3), X[i, :3, :3], atol=1e-9,
                                       err_msg=link)
    # verify() agrees (it maps qpos itself)
    assert mjcf.verify(robot, res).ok


def _rot_xyzw(q: np.ndarray) -> np.ndarray:
    """Rotation of a quaternion (x, y, z, w), by MuJoCo's own conversion."""
    R = np.empty(9)
    u = q / np.linalg.norm(q)
    mujoco.mju_quat2Mat(R, u[[3, 0, 1, 2]])
    return R.reshape(3, 3)


def test_ranges_damping_friction_and_actuators_are_mapped() -> None:
    robot = loads_quiet(ALL_TYPES)
    model = mujoco.MjModel.from_xml_string(mjcf.convert(robot, kp=25.0).xml)
    rev, cont, pris = model.joint("rev"), model.joint("cont"), model.joint("pris")
    assert rev.limited[0] and list(rev.range) == [-1.5, 2.0]
    assert not cont.limited[0]
    assert pris.limited[0] and list(pris.range) == [-0.1, 0.4]
    assert model.dof_damping[rev.dofadr[0]] == 0.7
    assert model.dof_frictionloss[rev.dofadr[0]] == 0.3
    np.testing.assert_allclose(rev.axis, [0, 0.6, 0.8])
    # One position actuator per actuated 1-DoF joint (not the mimics, planar, floating).
    names = [model.actuator(a).name for a in range(model.nu)]
    assert names == ["rev", "cont", "pris"]
    a = model.actuator("rev")
    assert list(a.ctrlrange) == [-1.5, 2.0] and list(a.forcerange) == [-40.0, 40.0]
    assert a.gainprm[0] == 25.0 and a.biasprm[1] == -25.0
    assert not model.actuator("cont").ctrllimited[0]
    motor = mujoco.MjModel.from_xml_string(mjcf.convert(robot, actuators="motor").xml)
    assert list(motor.actuator("pris").ctrlrange) == [-100.0, 100.0]
    assert motor.actuator("pris").biasprm[1] == 0.0  # a motor has no position feedback
    none = mujoco.MjModel.from_xml_string(mjcf.convert(robot, actuators="none").xml)
    assert none.nu == 0


def test_mass_and_inertia_of_a_rotated_inertial_frame() -> None:
    robot = loads_quiet(ALL_TYPES)
    model = mujoco.MjModel.from_xml_string(mjcf.convert(robot).xml)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    b = model.body("l1").id
    assert model.body_mass[b] == 1.5
    # URDF: inertia about the COM in the inertial frame, rotated by rpy (0.3, 0.2, 0.1)
    # and the joint origin; MuJoCo: principal moments and the principal frame.
    inertia = np.array([[0.02, 0.001, -0.002], [0.001, 0.03, 0.0015], [-0.002, 0.0015, 0.025]])
    assert np.allclose(sorted(model.body_inertia[b]), np.linalg.eigvalsh(inertia), atol=1e-15)
    X = urdfkit.kinematics.fk(robot.tree(), _neutral(robot), "l1")
    R = X[:3, :3] @ urdfkit.Origin(rpy=(0.3, 0.2, 0.1)).matrix()[:3, :3]
    Rm = data.ximat[b].reshape(3, 3)
    np.testing.assert_allclose(Rm @ np.diag(model.body_inertia[b]) @ Rm.T, R @ inertia @ R.T,
                               atol=1e-15)
    np.testing.assert_allclose(data.xipos[b], X[:3, :3] @ [0.1, 0, 0.05] + X[:3, 3], atol=1e-15)


def _neutral(robot: urdfkit.Robot) -> np.ndarray:
    return urdfkit.kinematics.neutral(robot.tree())


def test_mimic_equalities_hold_in_mujoco() -> None:
    robot = loads_quiet(ALL_TYPES)
    res = mjcf.convert(robot)
    model = mujoco.MjModel.from_xml_string(res.xml)
    data = mujoco.MjData(model)
    # The definition: at a consistent qpos the residual is 0; off by d it is d.
    _set(model, data, "rev", np.array([0.4]))
    _set(model, data, "mim1", np.array([0.9]))           # 2 * 0.4 + 0.1
    _set(model, data, "mim2", np.array([-0.25]))         # -0.5 * 0.9 + 0.2
    mujoco.mj_forward(model, data)
    eq = data.efc_type[:data.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert eq.sum() == 2 and np.allclose(data.efc_pos[:data.nefc][eq], 0.0, atol=1e-15)
    _set(model, data, "mim2", np.array([-0.25 + 0.01]))
    mujoco.mj_forward(model, data)
    assert sorted(np.round(data.efc_pos[:data.nefc][eq], 12)) == [0.0, 0.01]
    # Stepping with the constraint solver: drive rev, the chain follows.
    mujoco.mj_resetData(model, data)
    model.opt.gravity[:] = 0
    for _ in range(1500):
        data.ctrl[model.actuator("rev").id] = 0.5
        mujoco.mj_step(model, data)
    q = {n: data.qpos[model.joint(n).qposadr[0]] for n in ("rev", "mim1", "mim2")}
    assert abs(q["rev"] - 0.5) < 0.05  # it moved
    assert abs(q["mim1"] - (2 * q["rev"] + 0.1)) < 1e-2
    assert abs(q["mim2"] - (-0.5 * q["mim1"] + 0.2)) < 1e-2


def test_mimic_of_a_fixed_joint_is_a_constant() -> None:
    text = _xml("""<robot name="r"><link name="a"/><link name="b"/><link name="c">
      <inertial><mass value="1"/><I v="1"/></inertial></link>
      <joint name="fx" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="m" type="continuous"><parent link="b"/><child link="c"/>
        <mimic joint="fx" multiplier="3" offset="0.25"/></joint></robot>""")
    robot = loads_quiet(text)
    model = mujoco.MjModel.from_xml_string(mjcf.convert(robot).xml)
    assert model.neq == 1 and model.eq_obj2id[0] == -1
    assert list(model.eq_data[0, :5]) == [0.25, 0, 0, 0, 0]   # m = 3 * 0 + 0.25
    assert mjcf.verify(robot, mjcf.convert(robot)).ok


def test_floating_base_free_adds_a_free_joint_to_the_root() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    res = mjcf.convert(robot, floating_base="free", geometry="none")
    model = mujoco.MjModel.from_xml_string(res.xml)
    assert model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE and model.nq == 7 + 6
    assert mjcf.verify(robot, res, n=20).ok
    fixed = mujoco.MjModel.from_xml_string(mjcf.convert(robot, geometry="none").xml)
    assert fixed.nq == 6


def test_a_root_link_called_world_is_the_world_body() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    assert robot.root == "world"
    res = mjcf.convert(robot, geometry="none")
    assert res.body("world") == "world" and res.body("base_link") == "base_link"
    assert mjcf.verify(robot, res, n=10).ok


# -- what MuJoCo refuses or cannot carry -----------------------------------------------

def test_a_kinematic_loop_is_refused() -> None:
    text = """<robot name="loop"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <joint name="ab" type="revolute"><parent link="a"/><child link="b"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="ac" type="revolute"><parent link="a"/><child link="c"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="bd" type="revolute"><parent link="b"/><child link="d"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="cd" type="revolute"><parent link="c"/><child link="d"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"""
    with pytest.raises(URDFError) as err:
        mjcf.convert(loads_quiet(text))
    assert err.value.code == "mjcf-unsupported" and "loop" in str(err.value)


NONPHYSICAL = """<robot name="r"><link name="a"/>
  <link name="b"><inertial><mass value="1"/>
  <inertia ixx="1" iyy="1" izz="3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"""


def test_a_nonphysical_inertia_is_refused_or_balanced_on_request() -> None:
    robot = loads_quiet(NONPHYSICAL)
    with pytest.raises(URDFError) as err:
        mjcf.convert(robot)
    assert err.value.code == "mjcf-inertia" and "'b'" in str(err.value)
    res = mjcf.convert(robot, inertia="balance")
    (d,) = [d for d in res.diagnostics if d.code == "mjcf-inertia"]
    assert d.line == 2 and "b" in d.path
    model = mujoco.MjModel.from_xml_string(res.xml)
    # A + B >= C with C kept: 1 + 1 raised to 1.5 + 1.5 = 3 (hand calculation).
    np.testing.assert_allclose(sorted(model.body_inertia[model.body("b").id]), [1.5, 1.5, 3])
    assert res.changed_inertia == ("b",)


def test_massless_moving_links_get_the_documented_pad() -> None:
    robot = urdfkit.load(Path(__file__).resolve().parents[1] / "examples" / "planar2.urdf")
    res = mjcf.convert(robot)
    pads = [d for d in res.diagnostics if d.code == "mjcf-massless"]
    assert [d.path for d in pads] == ["/robot/link[@name='link1']", "/robot/link[@name='link2']"]
    model = mujoco.MjModel.from_xml_string(res.xml)  # MuJoCo refuses it without the pad
    assert model.body_mass[model.body("link1").id] == mjcf.MASSLESS_MASS == 1e-12
    assert model.body_mass[model.body("end").id] == 0.0  # welded to link2: no pad needed
    bare = res.xml.replace('mass="1e-12"', 'mass="0"').replace(
        'diaginertia="1e-12 1e-12 1e-12"', 'diaginertia="0 0 0"')
    with pytest.raises(ValueError, match="mjMINVAL"):
        mujoco.MjModel.from_xml_string(bare)


def test_what_cannot_be_carried_over_is_reported_with_its_line() -> None:
    text = _xml("""<robot name="r">
  <material name="tex"><texture filename="wood.png"/></material>
  <link name="a"/>
  <link name="b"><inertial><mass value="1"/><I v="1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="3"/>
    <safety_controller k_velocity="1"/></joint>
  <transmission name="t"><type>transmission_interface/SimpleTransmission</type>
    <joint name="j"/></transmission>
  <gazebo reference="b"><sensor name="cam" type="camera"/></gazebo>
</robot>""")
    res = mjcf.convert(loads_quiet(text))
    got = {(d.code, d.line, d.path) for d in res.diagnostics}
    assert ("mjcf-dropped", 10, "/robot/gazebo") in got
    assert ("mjcf-dropped", 8, "/robot/transmission[@name='t']") in got
    assert ("mjcf-dropped", 2, "/robot/material[@name='tex']") in got
    assert ("mjcf-dropped", 7, "/robot/joint[@name='j']/safety_controller") in got
    assert ("mjcf-dropped", 6, "/robot/joint[@name='j']/limit/@velocity") in got
    with pytest.warns(urdfkit.URDFWarning) as caught:
        xml = mjcf.to_mjcf(loads_quiet(text))
    assert xml == res.xml
    assert sorted(str(w.message) for w in caught) == sorted(str(d) for d in res.diagnostics)


def test_bad_options_are_coded_argument_errors() -> None:
    robot = loads_quiet(NONPHYSICAL)
    for kwargs in ({"actuators": "servo"}, {"floating_base": "yes"}, {"kp": -1.0},
                   {"inertia": "fix"}, {"geometry": "some"}):
        with pytest.raises(BadArgumentError) as err:
            mjcf.convert(robot, **kwargs)
        assert err.value.code == "bad-argument"


def test_verify_finds_a_wrong_model() -> None:
    robot = loads_quiet(ALL_TYPES)
    res = mjcf.convert(robot)
    moved = res.xml.replace('<body name="l2" pos="0.3 0 0"', '<body name="l2" pos="0.3 0 1e-6"')
    assert moved != res.xml
    bad = mjcf.verify(robot, moved, result=res, n=5)
    assert not bad.ok and 0.9e-6 < bad.max_position_error < 2e-6
    heavier = res.xml.replace('mass="0.5"', 'mass="0.5000001"')
    assert not mjcf.verify(robot, heavier, result=res, n=2).ok
    for other in ("<mujoco><worldbody><body/></worldbody>",  # not well-formed
                  "<mujoco><worldbody><body name='x'/></worldbody></mujoco>"):  # no such bodies
        with pytest.raises(URDFError) as err:
            mjcf.verify(robot, other, result=res)
        assert err.value.code == "mjcf-unsupported"


# -- meshes ------------------------------------------------------------------------------

def _mesh_robot(tmp_path: Path) -> Path:
    box = trimesh.creation.box(extents=(0.1, 0.2, 0.3))
    box.export(tmp_path / "box.stl")
    dae = trimesh.exchange.dae.export_collada(trimesh.creation.box(extents=(100, 200, 300)))
    text = dae.decode() if isinstance(dae, bytes) else dae
    text = text.replace("<asset>", '<asset><unit meter="0.001" name="millimeter"/>', 1)
    (tmp_path / "mm_box.dae").write_text(text)
    (tmp_path / "ogre.mesh").write_bytes(b"\x00\x10not a mesh trimesh can read")
    urdf = tmp_path / "meshy.urdf"
    urdf.write_text(_xml("""<robot name="meshy" version="1.1">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base"/>
  <link name="arm"><inertial><mass value="1"/><I v="0.01"/></inertial>
    <visual><origin xyz="0.1 0 0" rpy="0 0 0.5"/>
      <geometry><mesh filename="box.stl" scale="2 3 0.5"/></geometry>
      <material name="red"/></visual>
    <visual><geometry><mesh filename="mm_box.dae"/></geometry></visual>
    <visual><geometry><mesh filename="ogre.mesh"/></geometry></visual>
    <visual><geometry><mesh filename="missing.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
    <collision><geometry><capsule radius="0.02" length="0.1"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="5" velocity="1"/></joint>
</robot>"""))
    return urdf


def _world_vertices(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> np.ndarray:
    m = model.geom_dataid[g]
    v = model.mesh_vert[model.mesh_vertadr[m]:model.mesh_vertadr[m] + model.mesh_vertnum[m]]
    return v @ data.geom_xmat[g].reshape(3, 3).T + data.geom_xpos[g]


def _same_points(a: np.ndarray, b: np.ndarray) -> float:
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def test_meshes_are_copied_scaled_converted_or_reported(tmp_path: Path) -> None:
    urdf = _mesh_robot(tmp_path)
    robot = urdfkit.load(urdf)
    out = tmp_path / "mj"
    res = mjcf.convert(robot, meshdir=out)
    assert sorted(Path(m).name for m in res.meshes) == ["box.stl", "mm_box.stl"]
    assert all(Path(m).parent == out for m in res.meshes)
    problems = {d.path: d.message for d in res.diagnostics if d.code == "mjcf-mesh"}
    assert "cannot convert" in problems["/robot/link[@name='arm']/visual[3]"]
    assert "missing.stl" in problems["/robot/link[@name='arm']/visual[4]"]
    model = mujoco.MjModel.from_xml_string(res.xml)
    data = mujoco.MjData(model)
    data.qpos[0] = 0.7
    mujoco.mj_kinematics(model, data)
    T = urdfkit.kinematics.fk(robot.tree(), [0.7], "arm")
    meshes = [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH]
    assert len(meshes) == 2
    # The scaled box, placed by the visual origin: corners (+-0.1, +-0.3, +-0.075).
    corners = np.array([[x, y, z] for x in (-0.1, 0.1) for y in (-0.3, 0.3)
                        for z in (-0.075, 0.075)])
    Tv = T @ urdfkit.Origin(xyz=(0.1, 0, 0), rpy=(0, 0, 0.5)).matrix()
    want = corners @ Tv[:3, :3].T + Tv[:3, 3]
    assert _same_points(_world_vertices(model, data, meshes[0]), want) < 1e-6
    # The Collada box, 100 x 200 x 300 mm: 0.1 x 0.2 x 0.3 m.
    mm = np.array([[x, y, z] for x in (-0.05, 0.05) for y in (-0.1, 0.1) for z in (-0.15, 0.15)])
    assert _same_points(_world_vertices(model, data, meshes[1]), mm @ T[:3, :3].T + T[:3, 3]) \
        < 1e-6
    # Visuals do not collide, collisions do; material colour carried over.
    vis = model.geom(meshes[0])
    assert vis.contype[0] == 0 and vis.conaffinity[0] == 0 and vis.group[0] == 2
    assert list(vis.rgba) == [1, 0, 0, 1]
    prims = [g for g in range(model.ngeom) if model.geom_group[g] == 3]
    assert [model.geom_type[g] for g in prims] == [mujoco.mjtGeom.mjGEOM_CYLINDER,
                                                   mujoco.mjtGeom.mjGEOM_CAPSULE]
    assert list(model.geom_size[prims[0]][:2]) == [0.05, 0.2]      # radius, half length
    assert list(model.geom_size[prims[1]][:2]) == [0.02, 0.05]
    assert model.geom_contype[prims[0]] == 1
    # The cylinder sits 0.2 m along the arm's z (its collision origin), axes as the arm's.
    np.testing.assert_allclose(data.geom_xpos[prims[0]], T[:3, :3] @ [0, 0, 0.2] + T[:3, 3],
                               atol=1e-12)
    np.testing.assert_allclose(data.geom_xmat[prims[0]].reshape(3, 3), T[:3, :3], atol=1e-12)


def test_meshes_referenced_in_place_and_dae_without_meshdir(tmp_path: Path) -> None:
    urdf = _mesh_robot(tmp_path)
    res = mjcf.convert(urdfkit.load(urdf))
    assert res.meshes == ()
    assert f'file="{(tmp_path / "box.stl").resolve()}"' in res.xml
    problems = {d.path: d.message for d in res.diagnostics if d.code == "mjcf-mesh"}
    assert "give meshdir" in problems["/robot/link[@name='arm']/visual[2]"]
    mujoco.MjModel.from_xml_string(res.xml)
    ref = mjcf.convert(urdfkit.load(urdf), meshdir=tmp_path / "conv", copy_meshes=False)
    assert [Path(m).name for m in ref.meshes] == ["mm_box.stl"]  # only the conversion
    assert f'file="{(tmp_path / "box.stl").resolve()}"' in ref.xml
    assert mujoco.MjModel.from_xml_string(ref.xml).nmesh == 2


def test_real_meshes_compile(tmp_path: Path) -> None:
    robot = load_quiet(erd_file("so100.urdf"))
    res = mjcf.convert(robot, meshdir=tmp_path)
    assert not [d for d in res.diagnostics if d.code == "mjcf-mesh"]
    model = mujoco.MjModel.from_xml_string(res.xml)
    n_mesh = sum(isinstance(g.geometry, urdfkit.Mesh) for _, g in robot.iter_geometry())
    assert sum(model.geom_type == mujoco.mjtGeom.mjGEOM_MESH) == n_mesh
    assert mjcf.verify(robot, res, n=10).ok


# -- the command line ----------------------------------------------------------------------

def test_cli_writes_meshes_and_verifies(tmp_path: Path, capsys: pytest.CaptureFixture[str]) \
        -> None:
    urdf = _mesh_robot(tmp_path)
    out = tmp_path / "out" / "robot.xml"
    out.parent.mkdir()
    assert main(["mjcf", str(urdf), "-o", str(out), "--meshdir", str(tmp_path / "out" / "m"),
                 "--verify"]) == 0
    err = capsys.readouterr().err
    assert "verify: ok" in err and "[mjcf-mesh]" in err
    assert 'meshdir="m"' in out.read_text()
    assert (tmp_path / "out" / "m" / "mm_box.stl").exists()
    mujoco.MjModel.from_xml_path(str(out))


def test_cli_reads_xacro_and_refuses_with_a_code(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    xacro = tmp_path / "arm.urdf.xacro"
    xacro.write_text(_xml("""<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="m" default="1"/>
  <link name="a"/><link name="b"><inertial><mass value="$(arg m)"/>
  <I v="1"/></inertial></link>
  <joint name="j" type="prismatic"><parent link="a"/><child link="b"/>
  <limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"""))
    assert main(["mjcf", str(xacro), "m:=2.5"]) == 0
    text = capsys.readouterr().out
    assert 'mass="2.5"' in text and 'type="slide"' in text
    bad = tmp_path / "bad.urdf"
    bad.write_text(NONPHYSICAL)
    assert main(["mjcf", str(bad)]) == 1
    assert "[mjcf-inertia]" in capsys.readouterr().err
    assert main(["mjcf", str(bad), "--inertia", "balance", "--verify"]) == 0


def test_output_numbers_read_back_exactly() -> None:
    robot = loads_quiet(ALL_TYPES)
    root = etree.fromstring(mjcf.convert(robot).xml)
    body = root.find(".//body[@name='l3']")
    assert body.get("pos") == "0 0.2 0"
    rev = root.find(".//joint[@name='rev']")
    assert [float(x) for x in rev.get("range").split()] == [-1.5, 2.0]
    assert math.isclose(float(root.find(".//body[@name='l1']/inertial").get("mass")), 1.5)


def test_a_zero_axis_joint_is_fixed_and_reported_and_comments_are_not() -> None:
    text = _xml("""<robot name="r"><!-- kept, not reported -->
  <link name="a"/><link name="b"><inertial><mass value="1"/><I v="1"/></inertial></link>
  <link name="c"><inertial><mass value="1"/><I v="1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="k" type="revolute"><parent link="b"/><child link="c"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>""")
    robot = loads_quiet(text)
    res = mjcf.convert(robot)
    model = mujoco.MjModel.from_xml_string(res.xml)
    assert [model.joint(i).name for i in range(model.njnt)] == ["k"]
    assert res.actuators == ("k",)
    paths = [d.path for d in res.diagnostics]
    assert "/robot/joint[@name='j']" in paths and not any("comment" in p for p in paths)
    assert mjcf.verify(robot, res, n=10).ok  # urdfkit's FK does not move j either
    mimic = text.replace('<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n</robot>',
                         '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
                         '<mimic joint="j"/></joint>\n</robot>')
    assert mimic != text
    with pytest.raises(URDFError) as err:
        mjcf.convert(loads_quiet(mimic))
    assert err.value.code == "mjcf-unsupported"


def test_an_ascii_stl_is_converted_to_binary(tmp_path: Path) -> None:
    # MuJoCo reads binary STL only; the file is a 0.1 x 0.2 x 0.3 m box as ASCII STL.
    (tmp_path / "box.stl").write_text(trimesh.exchange.stl.export_stl_ascii(
        trimesh.creation.box(extents=(0.1, 0.2, 0.3))))
    (tmp_path / "r.urdf").write_text("""<robot name="r"><link name="a">
      <visual><geometry><mesh filename="box.stl"/></geometry></visual></link></robot>""")
    robot = urdfkit.load(tmp_path / "r.urdf")
    bare = mjcf.convert(robot)
    (d,) = [d for d in bare.diagnostics if d.code == "mjcf-mesh"]
    assert "ASCII STL" in d.message and d.path == "/robot/link[@name='a']/visual[1]"
    res = mjcf.convert(robot, meshdir=tmp_path / "m")
    assert [Path(m).name for m in res.meshes] == ["box.stl"]
    model = mujoco.MjModel.from_xml_string(res.xml)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    corners = np.array([[x, y, z] for x in (-0.05, 0.05) for y in (-0.1, 0.1)
                        for z in (-0.15, 0.15)])
    assert _same_points(_world_vertices(model, data, 0), corners) < 1e-6


def test_cli_meshdir_that_cannot_be_made_is_a_usage_error(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf = _mesh_robot(tmp_path)
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert main(["mjcf", str(urdf), "--meshdir", str(blocker / "m")]) == 2
    err = capsys.readouterr().err
    assert "[bad-argument]" in err and "Traceback" not in err


def test_non_finite_numbers_are_refused_or_reported() -> None:
    def robot(origin: str, limit: str = 'lower="-1" upper="1"', dyn: str = "") -> urdfkit.Robot:
        return loads_quiet(_xml(f"""<robot name="r"><link name="a"/>
  <link name="b"><inertial><mass value="1"/><I v="1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin {origin}/>
    <limit {limit} effort="inf" velocity="1"/>{dyn}</joint></robot>"""))

    with pytest.raises(URDFError) as err:
        mjcf.convert(robot('xyz="nan 0 0"'))
    assert err.value.code == "mjcf-unsupported" and "'j'" in str(err.value)
    # An infinite bound or effort is no bound (urdfkit's kinematics reads it so too).
    res = mjcf.convert(robot('xyz="0 0 1"', 'lower="-inf" upper="1"',
                             '<dynamics damping="-1"/>'))
    model = mujoco.MjModel.from_xml_string(res.xml)
    assert not model.jnt_limited[0] and not model.actuator_forcelimited[0]
    assert model.dof_damping[0] == 0
    assert any("damping -1.0" in d.message for d in res.diagnostics)
