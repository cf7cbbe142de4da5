"""Editing robots: bump a limit, attach a gripper to the UR5, reroot TALOS on a foot and
merge the fixed links of a CAD-style export; each result is checked by forward kinematics.

Run: python examples/edit_robot.py   (needs example-robot-data: pip install example-robot-data)
"""

from __future__ import annotations

import dataclasses
import difflib
import importlib.metadata
import warnings

import numpy as np

import urdfkit
from urdfkit.diff import diff


def erd(suffix: str) -> str:
    """A URDF of example-robot-data by the end of its path."""
    for f in importlib.metadata.distribution("example-robot-data").files or []:
        if str(f).endswith(suffix):
            return str(f.locate())
    raise FileNotFoundError(suffix)


def load(path: str) -> urdfkit.Robot:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)  # inertia quirks of real files
        return urdfkit.load(path)


GRIPPER = """<robot name="gripper">
  <link name="palm"><inertial><mass value="0.4"/>
    <inertia ixx="4e-4" ixy="0" ixz="0" iyy="4e-4" iyz="0" izz="2e-4"/></inertial>
    <visual><geometry><box size="0.08 0.04 0.04"/></geometry></visual></link>
  <link name="finger"><visual><geometry><box size="0.01 0.02 0.06"/></geometry></visual></link>
  <joint name="finger_joint" type="prismatic"><parent link="palm"/><child link="finger"/>
    <origin xyz="0 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/></joint>
</robot>
"""

# A CAD exporter's style: every part a link, glued with fixed joints.
CAD = """<robot name="cad_arm">
  <link name="base"><inertial><mass value="3"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="base_cover"><inertial><origin xyz="0 0 0.1"/><mass value="0.5"/>
    <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><geometry><cylinder radius="0.08" length="0.02"/></geometry></visual></link>
  <link name="arm"><inertial><origin xyz="0 0 0.2"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="1e-3"/></inertial></link>
  <link name="arm_bracket"><inertial><mass value="0.2"/>
    <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <link name="tool_frame"/>
  <joint name="cover_glue" type="fixed"><parent link="base"/><child link="base_cover"/>
    <origin xyz="0 0 0.05"/></joint>
  <joint name="shoulder" type="revolute"><parent link="base_cover"/><child link="arm"/>
    <origin xyz="0 0 0.12"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="1"/></joint>
  <joint name="bracket_glue" type="fixed"><parent link="arm"/><child link="arm_bracket"/>
    <origin xyz="0 0 0.4" rpy="0 1.5707963267948966 0"/></joint>
  <joint name="tool_glue" type="fixed"><parent link="arm_bracket"/><child link="tool_frame"/>
    <origin xyz="0.05 0 0"/></joint>
</robot>
"""


def bump_a_limit() -> None:
    panda = load(erd("panda_description/urdf/panda.urdf"))
    j4 = panda.joint("panda_joint4")
    bumped = panda.replace_joint("panda_joint4", limit=dataclasses.replace(j4.limit, upper=0.1))
    lines = [ln for ln in difflib.unified_diff(panda.to_xml().splitlines(),
                                               bumped.to_xml().splitlines(), lineterm="", n=0)
             if ln[:1] in "+-" and not ln.startswith(("+++", "---"))]
    print("bump panda_joint4's upper limit:", *lines, sep="\n  ")
    untouched = sum(a is b for a, b in zip(panda.joints, bumped.joints, strict=True))
    print(f"joints kept as the same objects: {untouched} of {len(panda.joints)}")


def attach_a_gripper() -> None:
    ur5 = load(erd("ur_description/urdf/ur5_robot.urdf"))
    gripper = urdfkit.loads(GRIPPER)
    arm = ur5.attach(gripper, "tool0", origin=urdfkit.Origin(xyz=(0.0, 0.0, 0.02)), prefix="g_")
    print(f"ur5 + gripper: {len(arm.links)} links, joint order {', '.join(arm.joint_order)}")
    q = np.zeros(arm.dof)
    q[-1] = 0.03
    # at q = 0 the finger sits 0.02 + 0.05 m beyond tool0 along its z and 0.03 m along x
    local = np.linalg.inv(arm.fk(q, "tool0")) @ arm.fk(q, "g_finger")
    print("finger in tool0:", np.round(local[:3, 3], 6).tolist())


def reroot_talos() -> None:
    talos = load(erd("talos_data/robots/talos_reduced.urdf"))
    standing = talos.reroot("left_sole_link")
    d = diff(talos, standing, n=200, seed=1)
    same = standing.joint_order == talos.joint_order
    ok = d.kinematically_equal and max(d.max_position, d.max_rotation) < 1e-12
    print(f"talos rerooted on {standing.root}: same joint order {same}, "
          f"poses kept to 1e-12 over 200 configurations: {ok}")


def merge_cad() -> None:
    cad = urdfkit.loads(CAD)
    lumped = cad.merge_fixed(keep=("tool_frame",))
    print(f"CAD export: {len(cad.links)} links -> {len(lumped.links)}: "
          f"{', '.join(lumped.link_names)}")
    arm = lumped.link("arm").inertial
    assert arm is not None
    # arm (1.5 kg at z 0.2) and its bracket (0.2 kg at z 0.4) lump to 1.7 kg with the
    # centre of mass at (1.5 * 0.2 + 0.2 * 0.4) / 1.7 = 0.223529 m
    print(f"arm + bracket: {arm.mass:g} kg, centre of mass z = {arm.origin.xyz[2]:.6f} m")
    d = diff(cad, lumped)
    print(f"tool_frame moved by {d.max_position:.1e} m")


def main() -> None:
    bump_a_limit()
    attach_a_gripper()
    reroot_talos()
    merge_cad()


if __name__ == "__main__":
    main()
