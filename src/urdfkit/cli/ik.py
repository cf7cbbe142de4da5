"""``urdfkit ik``: a configuration that puts a link at a pose (or a point)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import numpy as np

from ..errors import USAGE, BadArgumentError
from ..ik import ik
from ..kinematics.configuration import parse_configuration, parse_values
from ..model import Origin
from ._common import EXIT_INVALID, EXIT_OK, add_file_arguments, load_robot

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``ik`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "ik", help="inverse kinematics: joint values that put a link at a pose",
        description="Solve for a configuration that puts --link at --xyz (metres) with the "
        "orientation --rpy or --quat (without either, only the position counts), in the "
        "frame of --base (default: the root).  Exit 0 when the tolerances are met, 1 when "
        "the target is not reached (the best errors found are printed).")
    add_file_arguments(p)
    p.add_argument("--link", required=True, metavar="L", help="the link to place")
    p.add_argument("--xyz", required=True, metavar="X,Y,Z", help="target position (m)")
    rot = p.add_mutually_exclusive_group()
    rot.add_argument("--rpy", metavar="R,P,Y", help="target roll, pitch, yaw (rad; deg works)")
    rot.add_argument("--quat", metavar="QX,QY,QZ,QW", help="target orientation quaternion")
    p.add_argument("--base", metavar="B", help="the frame the target is given in")
    p.add_argument("--q0", metavar="V1,V2,...", help="starting configuration (as --q of fk)")
    p.add_argument("--tol", type=float, default=1e-6, metavar="T",
                   help="position (m) and rotation (rad) tolerance (default 1e-6)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random restarts")
    p.add_argument("--all-solutions", action="store_true",
                   help="every solution of the analytic solver (spherical-wrist and UR arms)")
    p.add_argument("--json", action="store_true", help="print a JSON object")
    p.set_defaults(func=_cmd_ik)


def _vector(text: str, n: int, what: str) -> list[float]:
    values = parse_values(text)
    if len(values) != n:
        raise BadArgumentError(f"--{what} takes {n} comma-separated values, got {len(values)}",
                               code=USAGE)
    return values


def _target(args: argparse.Namespace) -> tuple[Any, bool]:
    """The target (4, 4) and whether the orientation counts."""
    x, y, z = _vector(args.xyz, 3, "xyz")
    if args.rpy is not None:
        r, p, w = _vector(args.rpy, 3, "rpy")
        return Origin(xyz=(x, y, z), rpy=(r, p, w)).matrix(), True
    if args.quat is not None:
        qx, qy, qz, qw = _vector(args.quat, 4, "quat")
        n2 = qx * qx + qy * qy + qz * qz + qw * qw
        if not math.isfinite(n2) or n2 == 0.0:
            raise BadArgumentError("--quat must be a nonzero quaternion x,y,z,w", code=USAGE)
        return Origin(xyz=(x, y, z), quat_xyzw=(qx, qy, qz, qw)).matrix(), True
    return Origin(xyz=(x, y, z)).matrix(), False


def _cmd_ik(args: argparse.Namespace) -> int:
    if not args.tol > 0.0 or not math.isfinite(args.tol):
        raise BadArgumentError(f"--tol must be a positive number, got {args.tol}", code=USAGE)
    tree = load_robot(args.file, args).tree()
    T, pose = _target(args)
    q0 = parse_configuration(tree, args.q0, []) if args.q0 is not None else None
    if args.all_solutions:
        return _all_solutions(tree, args, T, pose)
    res = ik(tree, T if pose else T[:3, 3], args.link, q0=q0,
             mode="pose" if pose else "position", tol_pos=args.tol, tol_rot=args.tol,
             seed=args.seed, base=args.base)
    q = {name: float(res.q[k]) for k, name in enumerate(tree.joint_order)}
    if args.json:
        out: dict[str, Any] = {"success": res.success, "q": q, "pos_error": res.pos_error,
                               "rot_error": res.rot_error, "iterations": res.iterations,
                               "restarts": res.restarts, "mode": "pose" if pose else "position"}
        sys.stdout.write(json.dumps(out, indent=2) + "\n")
    else:
        status = "reached" if res.success else "NOT reached"
        lines = [f"target {status}: position error {res.pos_error:.3g} m, rotation error "
                 f"{res.rot_error:.3g} rad ({'pose' if pose else 'position'} mode, "
                 f"{res.iterations} iterations, {res.restarts} restarts)"]
        lines += [f"  {name} = {v:.12g}" for name, v in q.items()]
        lines.append("q: " + ",".join(f"{v:.12g}" for v in q.values()))
        sys.stdout.write("\n".join(lines) + "\n")
    if not res.success:
        print(f"urdfkit ik: target not reached within {args.tol:g} (best position error "
              f"{res.pos_error:.3g} m, rotation error {res.rot_error:.3g} rad)",
              file=sys.stderr)
    return EXIT_OK if res.success else EXIT_INVALID


def _all_solutions(tree: Any, args: argparse.Namespace, T: Any, pose: bool) -> int:
    from ..ik import analytic

    if not pose:
        raise BadArgumentError("--all-solutions needs an orientation (--rpy or --quat)",
                               code=USAGE)
    solver = analytic(tree.robot, args.base, args.link)
    sols = solver.solve(T)
    full = solver.full(sols) if len(sols) else np.zeros((0, tree.dof))
    rows = [{name: float(s[k]) for k, name in enumerate(tree.joint_order)} for s in full]
    if args.json:
        sys.stdout.write(json.dumps({"success": bool(len(rows)), "solutions": rows},
                                    indent=2) + "\n")
    else:
        lines = [f"{len(rows)} solution(s), each verified by FK to 1e-9"]
        lines += ["q: " + ",".join(f"{v:.12g}" for v in r.values()) for r in rows]
        sys.stdout.write("\n".join(lines) + "\n")
    if not rows:
        print("urdfkit ik: the pose is outside the workspace or the joint limits "
              "(no analytic solution)", file=sys.stderr)
    return EXIT_OK if rows else EXIT_INVALID
