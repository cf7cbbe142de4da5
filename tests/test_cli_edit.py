"""The editing commands (attach, reroot, merge-fixed, prefix, rename, scale) and ``urdfkit diff``:
output files, exit codes, and errors without tracebacks."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import DATA, erd_file, load_quiet, loads_quiet
from urdfkit.cli import main

PANDA = str(erd_file("panda.urdf"))
UR5 = str(erd_file("ur5_robot.urdf"))

GRIPPER = """<robot name="gripper">
  <link name="palm"><inertial><mass value="0.5"/>
    <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <link name="finger"/>
  <joint name="slide" type="prismatic"><parent link="palm"/><child link="finger"/>
    <origin xyz="0 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
</robot>
"""


def _q(robot: object, n: int = 25, seed: int = 3) -> np.ndarray:
    from urdfkit.kinematics import random_configuration

    return random_configuration(robot.tree(), n, rng=seed)  # type: ignore[attr-defined]


def test_reroot_writes_a_robot_with_the_same_relative_poses(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p7.urdf"
    assert main(["reroot", PANDA, "panda_link7", "-o", str(out)]) == 0
    a, b = load_quiet(PANDA), load_quiet(out)
    assert b.root == "panda_link7" and b.joint_order == a.joint_order
    q = _q(a)
    base = np.linalg.inv(a.fk(q, "panda_link7"))
    for name in a.link_names:
        assert np.max(np.abs(b.fk(q, name) - base @ a.fk(q, name))) < 1e-12
    # diff: structurally different, kinematically equal
    assert main(["diff", PANDA, str(out)]) == 1
    text = capsys.readouterr().out
    assert "changed /robot/joint[@name='panda_joint7']/@parent: panda_link6 -> panda_link7" in text
    assert "different within tol" in text
    assert main(["diff", PANDA, str(out), "--kinematic"]) == 0
    assert "equal within tol 1e-09 (kinematics only)" in capsys.readouterr().out


def test_merge_fixed_prefix_rename_and_scale_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["merge-fixed", PANDA, "--keep", "panda_hand"]) == 0
    merged = loads_quiet(capsys.readouterr().out)
    # panda: link8 (fixed on link7) is merged, the hand is kept, the fingers move
    assert "panda_link8" not in merged.link_names and "panda_hand" in merged.link_names
    assert merged.joint("panda_hand_joint").parent == "panda_link7"
    assert main(["prefix", PANDA, "left_"]) == 0
    pre = loads_quiet(capsys.readouterr().out)
    assert pre.root == "left_panda_link0" and pre.joint_order[0] == "left_panda_joint1"
    assert main(["rename", PANDA, "panda_joint4", "elbow"]) == 0
    ren = loads_quiet(capsys.readouterr().out)
    assert "elbow" in ren.joint_order and "panda_joint4" not in ren.joint_names
    assert main(["scale", PANDA, "2", "--masses"]) == 0
    big = loads_quiet(capsys.readouterr().out)
    a = load_quiet(PANDA)
    # 2x the lengths: joint 4's origin is 0.0825 m out along x, so 0.165 m; masses x8
    assert big.joint("panda_joint4").origin.xyz[0] == pytest.approx(2 * 0.0825, abs=1e-15)
    assert big.link("panda_link1").inertial.mass == pytest.approx(
        8 * a.link("panda_link1").inertial.mass, rel=1e-15)


def test_attach_a_gripper_to_the_ur5(tmp_path: Path) -> None:
    grip = tmp_path / "gripper.urdf"
    grip.write_text(GRIPPER)
    out = tmp_path / "ur5_gripper.urdf"
    assert main(["attach", UR5, str(grip), "--at", "tool0", "--xyz", "0,0,0.01",
                 "--rpy", "0,0,pi/2", "--prefix", "g_", "-o", str(out)]) == 0
    ur5, both = load_quiet(UR5), load_quiet(out)
    assert both.joint("tool0_to_g_palm").type.value == "fixed"
    assert both.joint_order == (*ur5.joint_order, "g_slide")
    q = np.array([0.1, -0.4, 0.7, 0.2, -0.3, 0.5, 0.02])
    # hand calculation: finger = tool0 . Tz(0.01) Rz(pi/2) . Tz(0.05) . Tx(0.02)
    c, s = math.cos(math.pi / 2), math.sin(math.pi / 2)
    mount = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0.01], [0, 0, 0, 1.0]])
    slide = np.eye(4)
    slide[:3, 3] = (0.02, 0.0, 0.05)
    expected = ur5.fk(q[:6], "tool0") @ mount @ slide
    assert np.max(np.abs(both.fk(q, "g_finger") - expected)) < 1e-12


def test_diff_of_a_bumped_limit_and_a_moved_origin(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    a = load_quiet(PANDA)
    j4 = a.joint("panda_joint4")
    import dataclasses

    bumped = a.replace_joint("panda_joint4", limit=dataclasses.replace(j4.limit, upper=0.1))
    f = tmp_path / "bumped.urdf"
    f.write_text(bumped.to_xml())
    assert main(["diff", PANDA, str(f), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert [c["path"] for c in report["changes"]] == [
        "/robot/joint[@name='panda_joint4']/limit/@upper"]
    change = report["changes"][0]
    assert (change["before"], change["after"]) == (repr(j4.limit.upper), "0.1")
    assert change["line_a"] == j4.limit.line  # the line of <limit> in panda.urdf
    assert report["kinematically_equal"] and report["max_position"] == 0.0
    # a number within --tol is no difference
    tiny = a.replace_joint("panda_joint4", limit=dataclasses.replace(
        j4.limit, upper=j4.limit.upper + 1e-12))
    f.write_text(tiny.to_xml())
    assert main(["diff", PANDA, str(f), "--tol", "1e-9"]) == 0
    assert "0 structural change(s)" in capsys.readouterr().out
    # joint 4's origin 0.01 m further along x of link 3: every link below moves by exactly
    # 0.01 m at every configuration (a translation in link 3's frame), the others not at all
    o = j4.origin
    moved = a.replace_joint("panda_joint4", origin=dataclasses.replace(
        o, xyz=(o.xyz[0] + 0.01, o.xyz[1], o.xyz[2])))
    f.write_text(moved.to_xml())
    assert main(["diff", PANDA, str(f), "--json", "--seed", "5", "-n", "50"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["max_position"] == pytest.approx(0.01, abs=1e-12)
    assert report["max_rotation"] < 1e-12 and report["configurations"] == 50
    assert report["changes"][0]["path"] == "/robot/joint[@name='panda_joint4']/origin/@xyz"


def test_diff_added_and_removed_elements(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a = load_quiet(PANDA)
    cut = a.remove_subtree("panda_hand")
    f = tmp_path / "cut.urdf"
    f.write_text(cut.to_xml())
    assert main(["diff", PANDA, str(f)]) == 1
    lines = capsys.readouterr().out.splitlines()
    removed = [ln for ln in lines if " removed " in ln]
    # read off panda.urdf: the hand, its two fingers and the hand_tcp frame, and the four
    # joints into them
    assert len(removed) == 8
    assert any(ln.endswith("removed /robot/link[@name='panda_hand']") and
               f"panda.urdf:{a.link('panda_hand').line}:" in ln for ln in removed)
    assert main(["diff", str(f), PANDA]) == 1
    assert sum(" added " in ln for ln in capsys.readouterr().out.splitlines()) == 8


def test_edit_commands_fail_with_coded_one_line_errors(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reroot", PANDA, "panda_lnk7"]) == 2
    err = capsys.readouterr().err
    assert "[unknown-name]" in err and "did you mean 'panda_link7'" in err
    assert "Traceback" not in err
    floating = str(DATA / "quirks" / "joint_floating_planar.urdf")
    assert main(["reroot", floating, "slider"]) == 1
    err = capsys.readouterr().err
    assert "joint_floating_planar.urdf:" in err and "[reroot-joint]" in err
    with pytest.raises(SystemExit) as exc:
        main(["reroot", PANDA])
    assert exc.value.code == 2 and "LINK" in capsys.readouterr().err
    assert main(["reroot", PANDA, "panda_link3", "extra"]) == 2
    assert "expected FILE LINK, got 3" in capsys.readouterr().err
    assert main(["diff", PANDA, PANDA, "--tol", "-1"]) == 2
    assert "[usage]" in capsys.readouterr().err
    assert main(["attach", UR5, UR5, "--at", "tool0"]) == 1
    assert "[edit-name-clash]" in capsys.readouterr().err
    assert main(["scale", PANDA, "0"]) == 2
    assert "[bad-argument]" in capsys.readouterr().err
    assert main(["attach", UR5, UR5, "--at", "tool0", "--xyz", "1,2"]) == 2
    assert "--xyz takes 3 finite numbers" in capsys.readouterr().err
    out = tmp_path / "no" / "such" / "dir.urdf"
    assert main(["prefix", PANDA, "x_", "-o", str(out)]) == 1
    assert "cannot write" in capsys.readouterr().err
