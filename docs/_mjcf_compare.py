"""The comparison table of docs/mjcf.md: urdfkit, MuJoCo's own URDF import and kscale's
urdf2mjcf on the same example-robot-data robots.

Each robot's geometry is stripped first (kinematics and mass only, so that mesh folders
do not decide the outcome).  For each converter: does MuJoCo compile the result, the
largest body pose error against urdfkit's FK over 20 random configurations (poses in the
root body's frame, bodies matched by link name, joints by joint name, mimic joints set
from the URDF), how many mimic joints became equality constraints, how many actuators.
Needs ``pip install urdf2mjcf``; run ``python docs/_mjcf_compare.py``.
"""

from __future__ import annotations

import dataclasses
import importlib.metadata
import sys
import tempfile
import warnings
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

import urdfkit
from urdfkit import mjcf

ROBOTS = ("ur5_robot.urdf", "panda.urdf", "baxter.urdf", "pr2.urdf", "romeo.urdf",
          "tiago.urdf", "talos_reduced.urdf")


def _file(name: str) -> Path:
    for f in importlib.metadata.distribution("example-robot-data").files or []:
        if str(f).endswith("/" + name):
            return Path(str(f.locate()))
    raise FileNotFoundError(name)


def _bare(robot: urdfkit.Robot) -> urdfkit.Robot:
    links = tuple(dataclasses.replace(lk, visuals=(), collisions=()) for lk in robot.links)
    return dataclasses.replace(robot, links=links, extras=(), transmissions=())


def _pose_error(model: Any, robot: urdfkit.Robot, root_body: str) -> float:
    tree = robot.tree()
    data = mujoco.MjData(model)
    Q = urdfkit.kinematics.random_configuration(tree, 20, rng=0)
    X = urdfkit.kinematics.fk(tree, Q)
    names = {model.body(b).name for b in range(model.nbody)}
    links = [lk for lk in tree.link_names if lk in names]
    err = 0.0
    for k in range(len(Q)):
        data.qpos[:] = model.qpos0
        for j in robot.joints:
            if model.njnt and j.name in {model.joint(i).name for i in range(model.njnt)}:
                if tree.q_index[tree.joint_index(j.name)] >= 0:
                    v = Q[k, tree.q_slice(j.name)][0]
                else:  # a mimic: its value from the URDF
                    i = tree.joint_index(j.name)
                    src = tree.mimic_src[i]
                    v = tree.mimic_off[i] + (tree.mimic_mult[i] * Q[k, tree.q_index[src]]
                                             if src >= 0 else 0.0)
                data.qpos[model.joint(j.name).qposadr[0]] = v
        mujoco.mj_kinematics(model, data)
        rb = model.body(root_body).id
        R0, p0 = data.xmat[rb].reshape(3, 3), data.xpos[rb]
        T0 = X[k, tree.link_index(root_body)]
        for lk in links:
            b = model.body(lk).id
            p = R0.T @ (data.xpos[b] - p0)
            R = R0.T @ data.xmat[b].reshape(3, 3)
            Tu = np.linalg.inv(T0) @ X[k, tree.link_index(lk)]
            err = max(err, float(np.max(np.abs(p - Tu[:3, 3]))),
                      float(np.max(np.abs(R - Tu[:3, :3]))))
    return err


def _row(tool: str, make: Any, robot: urdfkit.Robot) -> str:
    try:
        model = make()
    except Exception as e:  # what the tool or MuJoCo said
        return f"| {tool} | no: {str(e).splitlines()[0][:70]} | | | |"
    names = {model.body(b).name for b in range(model.nbody)}
    root = next(lk for lk in robot.tree().topological_order if lk in names)
    mimics = sum(1 for j in robot.joints if j.mimic is not None
                 and j.name not in robot.joint_order and j.type.nq)
    return (f"| {tool} | yes | {_pose_error(model, robot, root):.1e} | "
            f"{model.neq} of {mimics} | {model.nu} |")


def main() -> None:
    from urdf2mjcf.convert import convert_urdf_to_mjcf

    print("| converter | compiles | max pose error | mimic equalities | actuators |")
    print("|---|---|---|---|---|")
    for name in ROBOTS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            robot = _bare(urdfkit.load(_file(name)))
        print(f"| **{name}** ({len(robot.joint_order)} actuated joints) | | | | |")
        with tempfile.TemporaryDirectory() as tmp:
            urdf = Path(tmp) / name
            urdf.write_text(robot.to_xml())

            def ours(robot: urdfkit.Robot = robot) -> Any:
                res = mjcf.convert(robot, inertia="balance")
                return mujoco.MjModel.from_xml_string(res.xml)

            def mujoco_import(urdf: Path = urdf) -> Any:
                return mujoco.MjModel.from_xml_path(str(urdf))

            def kscale(urdf: Path = urdf) -> Any:
                out = urdf.with_name("k.xml")
                convert_urdf_to_mjcf(urdf, out)
                return mujoco.MjModel.from_xml_path(str(out))

            for tool, make in (("urdfkit", ours), ("MuJoCo URDF import", mujoco_import),
                               ("urdf2mjcf", kscale)):
                print(_row(tool, make, robot))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
