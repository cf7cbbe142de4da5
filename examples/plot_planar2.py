"""Draw the planar two-link arm at q = [0, pi/4] and write planar2.png.

Needs the plot extra: pip install matplotlib.  The same from the command line:
urdfkit plot examples/planar2_visual.urdf --q 0,pi/4 -o planar2.png
"""

from __future__ import annotations

import math
from pathlib import Path

import urdfkit

HERE = Path(__file__).resolve().parent


def main() -> None:
    robot = urdfkit.load(HERE / "planar2_visual.urdf")
    result = urdfkit.plot(robot, [0.0, math.pi / 4], elev=35, azim=-70)

    tip = result.poses["end"][:3, 3]
    print(f"end link drawn at {tip.round(6).tolist()} (expected [1 + cos 45°, sin 45°, 0])")
    for g in result.geometry:
        print(f"  {g.link}: {g.shape} in rgba {g.color}")

    out = Path("planar2.png")
    result.savefig(out)
    print(f"wrote {out} ({out.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
