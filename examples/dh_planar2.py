"""The Denavit-Hartenberg table of the seed planar arm, in both conventions.

Run: python examples/dh_planar2.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import urdfkit

HERE = Path(__file__).resolve().parent


def main() -> None:
    robot = urdfkit.load(HERE / "planar2.urdf")
    for convention in ("standard", "modified"):
        table = robot.dh(convention=convention)
        print(table.to_text())
        print()
    table = robot.dh()
    # The table's FK is the URDF's: tip at (cos q1 + cos(q1 + q2), sin q1 + sin(q1 + q2)).
    q = np.array([0.5, -0.25])
    print("tip at q = (0.5, -0.25):", np.round(table.fk(q)[:3, 3], 6))
    print("ETS:", table)


if __name__ == "__main__":
    main()
