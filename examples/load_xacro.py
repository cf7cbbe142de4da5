"""Load xacro robots without ROS: arguments, $(find pkg), and the expanded text.

Needs the ``xacro`` extra and the rtb-data package (real xacro files):
``pip install xacro rtb-data``.  Run: ``python examples/load_xacro.py``.
"""

from __future__ import annotations

import importlib.metadata
import warnings
from pathlib import Path

import urdfkit


def rtb_data_file(name: str) -> Path:
    """A file that the rtb-data package ships, by file name."""
    for f in importlib.metadata.distribution("rtb-data").files or []:
        if f.name == name:
            return Path(str(f.locate()))
    raise FileNotFoundError(name)


def main() -> None:
    warnings.simplefilter("ignore", urdfkit.URDFWarning)  # diagnostics stay on robot

    # 1. $(arg ...): xacro_args play the part of `name:=value` on xacro's command line.
    px100 = rtb_data_file("px100.urdf.xacro")
    robot = urdfkit.load(px100, xacro_args={"robot_name": "px100"})
    print(f"{robot.name}: {len(robot.links)} links, {robot.dof} dof, root {robot.root}")

    # 2. $(find pkg): found by walking up to the package folder (here
    #    $(find qut_frankie_description) from the file's own folder) ...
    panda = urdfkit.load(rtb_data_file("panda_arm_hand.urdf.xacro"))
    print(f"{panda.name}: joints {', '.join(panda.joint_order)}")

    # ... or given explicitly when the folder does not carry the package's name:
    # rtb-data ships ROS's kuka_kr6_support as kuka_description/kuka_kr6.
    kr6 = rtb_data_file("kr6r700sixx.xacro")
    kr6_dir = kr6.parent.parent
    robot = urdfkit.load(kr6, packages={"kuka_kr6_support": kr6_dir})
    print(f"{robot.name}: {len(robot.joints)} joints")

    # 3. The expanded text: diagnostics on a xacro-loaded robot give line numbers in
    #    this text (their file reads "... (expanded)"); `urdfkit xacro FILE` prints it.
    result = urdfkit.expand_xacro(px100, {"robot_name": "px100"})
    print(f"{result.source}: {len(result.text.splitlines())} lines from "
          f"{len(result.files)} file(s)")

    # 4. Errors name the .xacro file and line.
    try:
        urdfkit.load(kr6)  # without the mapping, kuka_kr6_support is unknown
    except urdfkit.XacroError as err:
        print("as expected:", str(err).split(";")[0])


if __name__ == "__main__":
    main()
