"""``urdfkit diff A B``: structural and kinematic differences of two robots."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from ..errors import USAGE, BadArgumentError
from ._common import EXIT_INVALID, EXIT_OK, load_robot, parse_assignments

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``diff`` to the subcommands ``sub``."""
    p = sub.add_parser("diff", help="compare two robots (structure and poses)",
                       description="List what was added, removed or changed between A and B "
                       "(element paths and lines), and compare the poses of the links both "
                       "have over random configurations (B relative to A's root link). Exit "
                       "0 when they are equal within --tol, 1 otherwise.")
    p.add_argument("a", metavar="A", help="the first URDF or xacro file (the reference)")
    p.add_argument("b", metavar="B", help="the second file")
    p.add_argument("xacro_arg", nargs="*", metavar="NAME:=VALUE",
                   help="xacro argument for both files (may stand anywhere)")
    p.add_argument("--package", action="append", default=[], metavar="NAME=DIR",
                   help="where ROS package NAME is (repeatable)")
    p.add_argument("--tol", default="1e-9", metavar="TOL",
                   help="numbers and poses within TOL (metres, radians) are equal "
                   "(default 1e-9)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the configurations")
    p.add_argument("-n", "--configurations", type=int, default=200, metavar="N",
                   help="how many random configurations (default 200)")
    p.add_argument("--kinematic", action="store_true",
                   help="decide by the poses alone (structural changes are still listed)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_cmd_diff)


def _cmd_diff(args: argparse.Namespace) -> int:
    from ..diff import diff, summary

    words = [args.a, args.b, *args.xacro_arg]
    args.xacro_arg = [w for w in words if ":=" in w]
    files = [w for w in words if ":=" not in w]
    if len(files) != 2:
        raise BadArgumentError(f"expected two files A B, got {len(files)}", code=USAGE)
    try:
        tol = float(args.tol)
    except ValueError:
        tol = math.nan
    if not math.isfinite(tol) or tol < 0:
        raise BadArgumentError(f"--tol takes a finite number >= 0, got {args.tol!r}", code=USAGE)
    if args.configurations < 1:
        raise BadArgumentError("--configurations must be at least 1", code=USAGE)
    if args.package:
        parse_assignments(args.package, "=")
    a, b = (load_robot(f, args) for f in files)
    d = diff(a, b, n=args.configurations, seed=args.seed, tol=tol)
    same = d.kinematically_equal if args.kinematic else d.equal
    if args.json:
        print(json.dumps(dict(summary(d, files[0], files[1])), indent=2))
        return EXIT_OK if same else EXIT_INVALID
    for c in d.changes:
        print(c.describe(files[0], files[1]))
    worst = f" (at {d.worst_link!r})" if d.worst_link else ""
    print(f"kinematics: {len(d.shared_links)} shared links, {d.n_configurations} "
          f"configurations (seed {args.seed}): max position difference {d.max_position:.3g} m, "
          f"max rotation difference {d.max_rotation:.3g} rad{worst}")
    verdict = "equal" if same else "different"
    print(f"{verdict} within tol {tol:g}" + (" (kinematics only)" if args.kinematic else "")
          + f": {len(d.changes)} structural change(s)")
    return EXIT_OK if same else EXIT_INVALID
