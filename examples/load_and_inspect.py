"""Load a URDF, walk its links and joints, and read its diagnostics.

Run: python examples/load_and_inspect.py [FILE]   (default: the planar arm with visuals)
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import urdfkit

HERE = Path(__file__).resolve().parent


def main(path: Path) -> None:
    robot = urdfkit.load(path)
    print(f"robot {robot.name!r}: {len(robot.links)} links, {len(robot.joints)} joints, "
          f"dof {robot.dof}")
    print(f"root link: {robot.root}; leaves: {', '.join(robot.leaves)}")
    print(f"configuration order: {', '.join(robot.joint_order)}")

    for joint in robot.joints:
        axis = joint.axis_or_default
        print(f"  joint {joint.name:<6} {joint.type.value:<10} {joint.parent} -> {joint.child}"
              f"  xyz={joint.origin.xyz} axis={axis}")

    for link in robot.links:
        for visual in link.visuals:
            material = visual.material.name if visual.material else None
            print(f"  link {link.name:<9} visual {type(visual.geometry).__name__:<8} "
                  f"material={material}")

    # Materials are top-level definitions; visuals refer to them by name.
    for m in robot.materials:
        print(f"  material {m.name}: rgba={m.rgba}")

    # The document model is lossless: write it and read it back.
    again = urdfkit.loads(urdfkit.dumps(robot))
    print(f"round trip equal: {again == robot}")

    # A broken variant: diagnostics name file, line, element and a stable code.
    broken = path.read_text(encoding="utf-8").replace('rgba="1 0 0 0.8"', 'rgba="1 0 0"')
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        diags = urdfkit.check(broken, text=True)
    for d in diags:
        print(f"diagnostic: {d}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "planar2_visual.urdf")
