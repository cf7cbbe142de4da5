"""Forward kinematics of the planar two-link arm at q = [0, pi/4].

Both links are 1 m long and turn about z, so the end link is at
(cos q1 + cos(q1 + q2), sin q1 + sin(q1 + q2), 0) = (1 + cos 45°, sin 45°, 0),
turned by 45° about z.  The script prints urdfkit's pose and checks it against this.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import urdfkit

HERE = Path(__file__).resolve().parent


def main() -> None:
    robot = urdfkit.load(HERE / "planar2.urdf")
    q = np.array([0.0, math.pi / 4])

    T = robot.fk(q, link="end")  # (4, 4), in the frame of the root link
    np.set_printoptions(precision=6, suppress=True)
    print(f"pose of 'end' at q = {q.tolist()}:")
    print(T)

    c = s = math.sqrt(0.5)
    expected = np.array([[c, -s, 0, 1 + c],
                         [s, c, 0, s],
                         [0, 0, 1, 0],
                         [0, 0, 0, 1]])
    error = float(np.abs(T - expected).max())
    print(f"max abs error against the hand calculation: {error:.1e}")
    assert error < 1e-12

    # Every link at once: (n_links, 4, 4) in robot order.
    poses = robot.fk(q)
    for name, pose in zip(robot.tree().link_names, poses, strict=True):
        print(f"  {name:<9} at {pose[:3, 3].round(6).tolist()}")

    # A configuration can also be given by joint name.
    T_named = robot.fk({"q2": math.pi / 4}, link="end")
    assert np.allclose(T_named, T)
    print(f"end position x = 1 + cos(pi/4) = {T[0, 3]:.6f}, y = sin(pi/4) = {T[1, 3]:.6f}")


if __name__ == "__main__":
    main()
