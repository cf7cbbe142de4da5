"""Batched forward kinematics: 10,000 configurations of a real arm in one call.

Uses the Franka Panda from the example-robot-data package.  A batch of configurations
``(N, dof)`` gives poses ``(N, 4, 4)`` without a Python loop per configuration; the
script checks a few of them against one-at-a-time calls.
"""

from __future__ import annotations

import importlib.metadata
import time
import warnings
from pathlib import Path

import numpy as np

import urdfkit
from urdfkit.kinematics import fk, random_configuration


def example_robot_data(name: str) -> Path:
    """The path of one URDF that the example-robot-data package ships."""
    for f in importlib.metadata.distribution("example-robot-data").files or []:
        if str(f).endswith("/" + name):
            return Path(str(f.locate()))
    raise FileNotFoundError(name)


def main() -> None:
    with warnings.catch_warnings():  # real files often carry harmless diagnostics
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        robot = urdfkit.load(example_robot_data("panda.urdf"))
    tree = robot.tree()
    print(f"{robot.name}: dof {tree.dof}, joints {', '.join(tree.joint_order)}")

    rng = np.random.default_rng(0)
    n = 10_000
    q = random_configuration(tree, n, rng=rng)  # (n, dof), inside the joint limits
    print(f"q batch: shape {q.shape}")

    t0 = time.perf_counter()
    T = fk(tree, q, link="panda_hand")  # (n, 4, 4)
    dt = time.perf_counter() - t0
    print(f"end-effector poses: shape {T.shape}, {n / dt:,.0f} configurations/s")

    all_links = fk(tree, q[:100])  # (100, n_links, 4, 4)
    print(f"all links for 100 configurations: shape {all_links.shape}")

    for i in (0, 1, n - 1):  # the batch agrees with single calls
        assert np.allclose(T[i], fk(tree, q[i], link="panda_hand"), atol=1e-12)
    reach = np.linalg.norm(T[:, :3, 3], axis=1)
    print(f"hand distance from the base: {reach.min():.3f} .. {reach.max():.3f} m")


if __name__ == "__main__":
    main()
