"""The DH table of a Universal Robots UR5 (example-robot-data's URDF), with the
published table's base rotation, and the round trip back to a URDF.

Run: python examples/dh_ur5.py   (needs example-robot-data: pip install example-robot-data)
"""

from __future__ import annotations

import importlib.metadata
import math
import warnings

import numpy as np

import urdfkit
from urdfkit.dh import to_robot


def ur5_urdf() -> str:
    files = importlib.metadata.distribution("example-robot-data").files or []
    for f in files:
        if str(f).endswith("ur_description/urdf/ur5_robot.urdf"):
            return str(f.locate())
    raise FileNotFoundError("ur5_robot.urdf is not in example-robot-data")


def main() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)  # the file has inertia quirks
        robot = urdfkit.load(ur5_urdf())
    std = robot.dh("base_link", "tool0")
    print(std.to_text())
    print()
    print(robot.dh("base_link", "tool0", convention="modified").to_markdown())
    print()
    # Universal Robots publishes its table from a frame turned by Rz(pi) about base_link
    # (the URDF's "base" link): the same d values, a and alpha up to sign.
    print("d:", [round(r.d, 6) for r in std.rows])
    print("|a|:", [round(abs(r.a), 6) for r in std.rows])
    # Back to a URDF: same FK from base_link to tool_link.
    back = urdfkit.loads(urdfkit.dumps(to_robot(std, "ur5_dh"))).dh()
    q = np.linspace(-1.0, 1.0, 6)
    err = float(np.abs(back.fk(q) - std.fk(q)).max())
    print(f"round trip through URDF: FK differs by {err:.1e} at q = {np.round(q, 2)}")
    assert err < 1e-9 and math.isclose(std.rows[0].d, 0.089159)


if __name__ == "__main__":
    main()
