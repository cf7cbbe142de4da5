"""``urdfkit fk``: the pose of every link (or one) at a configuration."""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from .._json import finite_json
from .._so3 import matrix_to_quat, matrix_to_rpy
from ..errors import BAD_ARGUMENT, USAGE, BadArgumentError
from ..kinematics.forward import fk
from ..kinematics.tree import KinematicTree
from ._common import EXIT_OK, add_file_arguments, add_q_options, configuration, load_robot

__all__ = ["FORMATS", "fk_report", "register"]


def register(sub: Any) -> None:
    """Add ``fk`` to the subcommands ``sub``."""
    p = sub.add_parser("fk", help="forward kinematics: link poses for a configuration",
                       description="Print the pose of every link (or --link) in the root "
                       "frame: a 4x4 matrix, position and URDF rpy, position and quaternion, "
                       "or JSON.  The configuration is neutral unless --q or --q-name is "
                       "given.")
    add_file_arguments(p)
    add_q_options(p)
    p.add_argument("--link", metavar="L", help="only this link")
    p.add_argument("--format", choices=FORMATS, default=None, dest="fk_format",
                   help="matrix (default): the 4x4 pose; xyzrpy: x y z (m) and roll pitch "
                   "yaw (rad, URDF's R = Rz(yaw) Ry(pitch) Rx(roll)); xyzquat: x y z (m) and "
                   "the quaternion qx qy qz qw (w >= 0); json: link names to 4x4 nested "
                   "lists")
    p.add_argument("--json", action="store_true", help="the same as --format json")
    p.set_defaults(func=_cmd_fk)


def _cmd_fk(args: argparse.Namespace) -> int:
    if args.json and args.fk_format not in (None, "json"):
        raise BadArgumentError(f"--json and --format {args.fk_format} ask for two formats; "
                               "give one", code=USAGE)
    tree = load_robot(args.file, args).tree()
    q = configuration(tree, args)
    fmt = "json" if args.json else (args.fk_format or "matrix")
    sys.stdout.write(fk_report(tree, q, args.link, fmt == "json", fmt=fmt))
    return EXIT_OK


def _num(v: float) -> str:
    """Nine decimals, without the sign of a value that rounds to zero."""
    text = f"{v: .9f}"
    return " 0.000000000" if text == "-0.000000000" else text


#: The output formats of ``urdfkit fk --format``.
FORMATS = ("matrix", "xyzrpy", "xyzquat", "json")


def fk_report(tree: KinematicTree, q: Any, link: str | None, as_json: bool = False, *,
              fmt: str | None = None) -> str:
    """The output of ``urdfkit fk``: each link's pose in the root frame (metres,
    radians) in format ``fmt`` (one of `FORMATS`; default ``"json"`` with ``as_json``,
    else ``"matrix"``)."""
    fmt = fmt or ("json" if as_json else "matrix")
    if fmt not in FORMATS:
        raise BadArgumentError(f"format must be one of {', '.join(FORMATS)}, not {fmt!r}",
                               code=BAD_ARGUMENT)
    if link is not None:
        tree.link_index(link)  # UnknownNameError (unknown-name) for a link it lacks
    with np.errstate(invalid="ignore", over="ignore"):  # a NaN or inf in the file: noted
        X = fk(tree, q, link)
    names = [link] if link is not None else list(tree.link_names)
    poses = X[None] if link is not None else X
    if fmt == "json":  # JSON has no NaN or Infinity: such values are null, with a note
        text, nulls = finite_json({n: poses[i].tolist() for i, n in enumerate(names)},
                                  indent=2)
        if nulls:
            print(f"urdfkit fk: note: {nulls} pose entries are not finite (NaN or "
                  "infinite) and are written as null", file=sys.stderr)
        return text + "\n"
    lines: list[str] = []
    if fmt == "matrix":
        for i, n in enumerate(names):
            T = poses[i]
            lines.append(f"{n}:")
            for row in T:
                lines.append("  " + " ".join(f"{x: .9f}" for x in row))
        return "\n".join(lines) + "\n"
    rot = matrix_to_rpy(poses[:, :3, :3]) if fmt == "xyzrpy" else \
        matrix_to_quat(poses[:, :3, :3])
    head = ["link", "x", "y", "z", *(("roll", "pitch", "yaw") if fmt == "xyzrpy"
                                     else ("qx", "qy", "qz", "qw"))]
    rows = [[n, *(_num(v) for v in poses[i, :3, 3]), *(_num(v) for v in rot[i])]
            for i, n in enumerate(names)]
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(len(head))]
    unit = ("# x y z in m; roll pitch yaw in rad, R = Rz(yaw) Ry(pitch) Rx(roll) (URDF rpy)"
            if fmt == "xyzrpy" else "# x y z in m; quaternion qx qy qz qw (unit, qw >= 0)")
    lines.append(unit)
    for r in [head, *rows]:
        lines.append("  ".join([r[0].ljust(widths[0]), *(c.rjust(w) for c, w in
                                                         zip(r[1:], widths[1:], strict=True))])
                     .rstrip())
    return "\n".join(lines) + "\n"
