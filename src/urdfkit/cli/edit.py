"""``urdfkit attach``, ``reroot``, ``merge-fixed``, ``prefix``, ``rename`` and ``scale``:
the editing algebra (urdfkit.edit) on files; each writes the edited URDF to ``-o OUT``
or standard output."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..errors import USAGE, BadArgumentError
from ._common import load_robot, parse_assignments, write_output

__all__ = ["register"]

_PACKAGE_HELP = ("where ROS package NAME is, for $(find NAME) and package://NAME "
                 "(repeatable)")


def _common(p: Any, names: tuple[str, ...], func: Any) -> None:
    for name in names:
        p.add_argument(f"_w_{name.lower()}", metavar=name)
    p.add_argument("xacro_arg", nargs="*", metavar="NAME:=VALUE",
                   help="xacro argument, for .xacro files (may stand anywhere)")
    p.add_argument("--package", action="append", default=[], metavar="NAME=DIR",
                   help=_PACKAGE_HELP)
    p.add_argument("-o", "--output", metavar="OUT", help="write the URDF to OUT, not stdout")
    p.set_defaults(func=func, _words=names)


def register(sub: Any) -> None:
    """Add the editing commands to the subcommands ``sub``."""
    p = sub.add_parser("attach", help="fix a second robot (a gripper) to a link",
                       description="Attach OTHER's root to LINK of FILE with one fixed joint "
                       "at --xyz/--rpy (metres, radians; pi expressions work) and write the "
                       "combined URDF.")
    _common(p, ("FILE", "OTHER"), _cmd_attach)
    p.add_argument("--at", required=True, metavar="LINK", help="the link of FILE to attach to")
    p.add_argument("--xyz", metavar="X,Y,Z", help="position of OTHER's root in LINK, metres")
    p.add_argument("--rpy", metavar="R,P,Y", help="orientation of OTHER's root, radians")
    p.add_argument("--prefix", default="", help="put before every name of OTHER first")
    p.add_argument("--joint-name", metavar="NAME", help="name of the new fixed joint")

    p = sub.add_parser("reroot", help="make another link the root",
                       description="Make LINK the root: the joints on the path are reversed, "
                       "every link keeps its pose relative to LINK at every configuration.")
    _common(p, ("FILE", "LINK"), _cmd_reroot)
    p.add_argument("--keep-axes", action="store_true",
                   help="keep the reversed joints' axes and negate their values instead "
                   "(limits mirrored)")

    p = sub.add_parser("merge-fixed", help="lump links joined by fixed joints",
                       description="Merge every link joined to its parent by a fixed joint "
                       "into the parent (visuals, collisions, combined inertia), except the "
                       "links named with --keep.")
    _common(p, ("FILE",), _cmd_merge)
    p.add_argument("--keep", action="append", default=[], metavar="NAME",
                   help="a link (or fixed joint) whose frame stays (repeatable)")

    p = sub.add_parser("prefix", help="put a prefix before every name",
                       description="Put PREFIX before every link, joint, material, "
                       "transmission and actuator name, and update every reference.")
    _common(p, ("FILE", "PREFIX"), _cmd_prefix)

    p = sub.add_parser("rename", help="rename a link or joint everywhere",
                       description="Rename the link and/or joint OLD to NEW, with every "
                       "reference (joints, mimic, transmissions, gazebo, ros2_control).")
    _common(p, ("FILE", "OLD", "NEW"), _cmd_rename)
    p.add_argument("--kind", choices=("link", "joint"),
                   help="rename only the link or only the joint of that name")

    p = sub.add_parser("scale", help="scale a robot's lengths (and masses)",
                       description="Scale every length by FACTOR (origins, shapes, mesh "
                       "scales, prismatic limits); --masses also scales masses by FACTOR**3 "
                       "and inertias by FACTOR**5.")
    _common(p, ("FILE", "FACTOR"), _cmd_scale)
    p.add_argument("--masses", action="store_true", help="scale masses and inertias too")


def _split(args: argparse.Namespace, names: tuple[str, ...]) -> list[str]:
    """The positional words in order, wherever the ``NAME:=VALUE`` items (xacro
    arguments) stood among them."""
    words = [getattr(args, f"_w_{n.lower()}") for n in args._words] + list(args.xacro_arg)
    args.xacro_arg = [w for w in words if ":=" in w]
    rest = [w for w in words if ":=" not in w]
    if len(rest) != len(names):
        raise BadArgumentError(f"expected {' '.join(names)}, got {len(rest)} argument(s): "
                               f"{', '.join(map(repr, rest)) or 'none'}", code=USAGE)
    if args.package:
        parse_assignments(args.package, "=")
    return rest


def _write(args: argparse.Namespace, robot: Any) -> int:
    return write_output(args.command, args.output, robot.to_xml())


def _vector(text: str | None, option: str) -> tuple[float, float, float]:
    from ..kinematics.configuration import parse_values

    if text is None:
        return (0.0, 0.0, 0.0)
    values = parse_values(text)
    if len(values) != 3 or not all(np.isfinite(values)):
        raise BadArgumentError(f"{option} takes 3 finite numbers, got {text!r}", code=USAGE)
    return (values[0], values[1], values[2])


def _cmd_attach(args: argparse.Namespace) -> int:
    from ..model import Origin

    path, other_path = _split(args, ("FILE", "OTHER"))
    origin = Origin(xyz=_vector(args.xyz, "--xyz"), rpy=_vector(args.rpy, "--rpy"))
    robot = load_robot(path, args)
    other = load_robot(other_path, args)
    out = robot.attach(other, args.at, origin=origin, prefix=args.prefix,
                       joint_name=args.joint_name)
    return _write(args, out)


def _cmd_reroot(args: argparse.Namespace) -> int:
    path, link = _split(args, ("FILE", "LINK"))
    return _write(args, load_robot(path, args).reroot(link, keep_axes=args.keep_axes))


def _cmd_merge(args: argparse.Namespace) -> int:
    (path,) = _split(args, ("FILE",))
    return _write(args, load_robot(path, args).merge_fixed(keep=tuple(args.keep)))


def _cmd_prefix(args: argparse.Namespace) -> int:
    path, p = _split(args, ("FILE", "PREFIX"))
    return _write(args, load_robot(path, args).prefix(p))


def _cmd_rename(args: argparse.Namespace) -> int:
    path, old, new = _split(args, ("FILE", "OLD", "NEW"))
    return _write(args, load_robot(path, args).rename(old, new, kind=args.kind))


def _cmd_scale(args: argparse.Namespace) -> int:
    from ..kinematics.configuration import parse_value

    path, text = _split(args, ("FILE", "FACTOR"))
    factor = parse_value(text)
    return _write(args, load_robot(path, args).scale(factor, masses=args.masses))
