"""``urdfkit fmt`` (the canonical writer) and ``urdfkit fix`` (minimal-diff repairs)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import USAGE, BadArgumentError
from ._common import EXIT_INVALID, EXIT_OK, add_file_arguments, load_robot, print_diags

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``fmt`` and ``fix`` to the subcommands ``sub``."""
    p = sub.add_parser("fmt", help="rewrite a URDF in the canonical style",
                       description="Write the robot in urdfkit's canonical style (two-space "
                       "indentation, links before joints, numbers in their shortest exact "
                       "form); the model is unchanged. To stdout, or -o OUT, or --in-place.")
    add_file_arguments(p)
    _output_options(p)
    p.set_defaults(func=_cmd_fmt)
    p = sub.add_parser("fix", help="repair the problems whose repair is unambiguous",
                       description="Repair a URDF in place of its problems that have one "
                       "right repair (a 3-value rgba, a joint type in the wrong case, swapped "
                       "limits, a non-unit axis, a misspelled tag or attribute, ...), changing "
                       "only those attributes and elements; each repair is printed to stderr "
                       "as FILE:LINE: fixed [code] .... The text goes to stdout, or -o OUT, "
                       "or --in-place. A second run changes nothing.")
    p.add_argument("file", metavar="FILE", help="a URDF file")
    _output_options(p)
    p.set_defaults(func=_cmd_fix)


def _output_options(p: Any) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("-o", "--output", metavar="OUT", help="write to OUT, not stdout")
    g.add_argument("--in-place", action="store_true", help="rewrite FILE itself")


def _target(args: argparse.Namespace) -> str | None:
    if args.in_place:
        if str(args.file).endswith(".xacro"):
            raise BadArgumentError("--in-place would replace the xacro source with its "
                                   "expansion (use -o OUT)", code=USAGE)
        return str(args.file)
    out: str | None = args.output
    return out


def _write(command: str, target: str | None, data: bytes) -> int:
    if target is None:
        sys.stdout.buffer.write(data) if hasattr(sys.stdout, "buffer") else \
            sys.stdout.write(data.decode("utf-8", "replace"))
        sys.stdout.flush()
        return EXIT_OK
    try:
        with open(target, "wb") as fh:
            fh.write(data)
    except OSError as err:
        print(f"urdfkit {command}: error: cannot write {target!r}: {err.strerror or err}",
              file=sys.stderr)
        return EXIT_INVALID
    return EXIT_OK


def _cmd_fmt(args: argparse.Namespace) -> int:
    from ..write import dumps

    target = _target(args)
    robot = load_robot(args.file, args)
    print_diags(robot.diagnostics)
    return _write("fmt", target, dumps(robot, style="canonical").encode("utf-8"))


def _cmd_fix(args: argparse.Namespace) -> int:
    from ..parse.fix import fix
    from ..write import _render

    if str(args.file).endswith(".xacro"):
        raise BadArgumentError("fix repairs URDF text; for a .xacro file, fix the xacro "
                               "source (urdfkit xacro FILE shows the expansion)", code=USAGE)
    target = _target(args)
    robot = load_robot(args.file, args)
    fixed, repairs = fix(robot)
    for r in repairs:
        print(str(r), file=sys.stderr)
    text, encoding = _render(fixed)
    return _write("fix", target, text.encode(encoding, "xmlcharrefreplace"))
