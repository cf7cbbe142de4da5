"""``urdfkit mjcf``: convert a URDF (or xacro) robot to MuJoCo's MJCF, optionally verified."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from ._common import (
    EXIT_INVALID,
    EXIT_OK,
    add_file_arguments,
    load_kwargs,
    load_robot,
    print_diags,
    write_output,
)

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``mjcf`` to the subcommands ``sub``."""
    p = sub.add_parser("mjcf", help="convert to MuJoCo MJCF (mimic, actuators, meshes)",
                       description="Write the robot as MuJoCo MJCF: one body per link, joints "
                       "from the joint types, mimic joints as equality constraints, one "
                       "actuator per revolute, continuous or prismatic joint. What cannot be "
                       "carried over is reported on stderr. --verify compiles the result with "
                       "MuJoCo and compares body poses, masses and inertias with urdfkit "
                       "(exit 1 on a mismatch).")
    add_file_arguments(p)
    p.add_argument("-o", "--output", metavar="OUT", help="write the MJCF to OUT, not stdout")
    p.add_argument("--meshdir", metavar="DIR",
                   help="copy meshes into DIR, converting those MuJoCo cannot read (.dae) to "
                   "STL (default: reference meshes in place; .dae meshes are then left out)")
    p.add_argument("--no-copy", action="store_true",
                   help="with --meshdir: reference readable meshes in place, convert only")
    p.add_argument("--actuators", choices=("position", "motor", "none"), default="position",
                   help="actuator kind (default: position)")
    p.add_argument("--kp", type=float, default=100.0, help="position actuator gain")
    p.add_argument("--floating-base", choices=("fixed", "free"), default="fixed",
                   help="weld the root link to the world (default) or give it a free joint")
    p.add_argument("--inertia", choices=("exact", "balance"), default="exact",
                   help="refuse (default) or balance inertias MuJoCo cannot represent")
    p.add_argument("--geometry", choices=("all", "visual", "collision", "none"),
                   default="all", help="which geometry to write (default: all)")
    p.add_argument("--verify", action="store_true",
                   help="compile with MuJoCo and compare with urdfkit's FK and mass properties")
    p.set_defaults(func=_cmd_mjcf)


def _cmd_mjcf(args: argparse.Namespace) -> int:
    from ..mjcf import convert, verify

    robot = load_robot(args.file, args)
    meshdir_attr = None
    if args.meshdir and args.output:
        out_dir = Path(args.output).resolve().parent
        meshdir_attr = os.path.relpath(Path(args.meshdir).resolve(), out_dir)
    elif args.meshdir:
        meshdir_attr = str(Path(args.meshdir).resolve())
    result = convert(robot, meshdir=args.meshdir, copy_meshes=not args.no_copy,
                     actuators=args.actuators, kp=args.kp, floating_base=args.floating_base,
                     inertia=args.inertia, geometry=args.geometry,
                     meshdir_attribute=meshdir_attr, packages=load_kwargs(args).get("packages"))
    print_diags(result.diagnostics)
    code = write_output("mjcf", args.output, result.xml)
    if code != EXIT_OK or not args.verify:
        return code
    report = verify(robot, result, xml_path=args.output or None)
    print(f"urdfkit mjcf: verify: {report}", file=sys.stderr)
    return EXIT_OK if report.ok else EXIT_INVALID
