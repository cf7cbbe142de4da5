"""``urdfkit dh`` and ``urdfkit dh2urdf``: a chain's Denavit-Hartenberg table, and back."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import BAD_DH_TABLE, USAGE, XML_CHAR, BadArgumentError, URDFError
from ._common import EXIT_INVALID, EXIT_OK, add_file_arguments, load_robot, write_output

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``dh`` and ``dh2urdf`` to the subcommands ``sub``."""
    p = sub.add_parser("dh", help="print the Denavit-Hartenberg table of a serial chain",
                       description="Extract the DH table (standard or modified) of the chain "
                       "from --base to --tip, proven by forward kinematics; or, with --ets "
                       "and no FILE, of a chain written as elementary transforms (Corke's "
                       "DHFactor). Exit 1 with a one-line reason when the chain is not "
                       "DH-expressible.")
    add_file_arguments(p, optional=True)
    p.add_argument("--ets", metavar="'Rz(q1) Tx(L1) ...'",
                   help="factor this transform string instead of reading FILE: Rx Ry Rz "
                   "(rad, or 90deg) and Tx Ty Tz (m) of numbers, pi expressions, --let "
                   "constants and joint variables q1, q2, ... (offsets like q2+pi/2)")
    p.add_argument("--let", action="append", default=[], metavar="L1=1,L2=0.5",
                   help="values of the named constants of --ets (repeatable); rows "
                   "print a parameter equal to one by its name")
    p.add_argument("--base", help="base link (default: the root)")
    p.add_argument("--tip", help="tip link (default: the single leaf below the base)")
    p.add_argument("--convention", choices=("standard", "modified"), default="standard",
                   help="standard (Spong) or modified (Craig) DH; default standard")
    p.add_argument("--format", choices=("text", "markdown", "latex", "json", "matlab", "ets"),
                   default="text", help="output format (default: text)")
    p.add_argument("--snap", type=float, metavar="EPS",
                   help="round URDF origin angles within EPS of k*pi/2 (and offsets, axis "
                   "components within EPS of 0) first; the FK change is reported")
    p.add_argument("--tol", type=float, default=1e-9,
                   help="relative tolerance of the parallel/intersecting axis tests "
                   "(default 1e-9)")
    p.add_argument("--mimic", choices=("refuse", "independent", "coupled"),
                   default="refuse", help="a mimic joint in the chain: refuse (default), "
                   "give it its own variable, or drive its row from its leader's variable")
    p.set_defaults(func=_cmd_dh)

    p = sub.add_parser("dh2urdf", help="build a URDF robot from a DH table (JSON)",
                       description="Read a DH table in the JSON form 'urdfkit dh --format "
                       "json' prints (convention, rows of joint/type/theta/d/a/alpha, "
                       "optional qlim, base, tool) and write a URDF with simple visuals.")
    p.add_argument("table", metavar="TABLE.json")
    p.add_argument("-o", "--output", metavar="OUT", help="write the URDF to OUT, not stdout")
    p.add_argument("--name", help="robot name (default: the table's robot, or the file's stem)")
    p.add_argument("--no-visuals", action="store_true", help="links without geometry")
    p.set_defaults(func=_cmd_dh2urdf)


def _cmd_dh(args: argparse.Namespace) -> int:
    from ..dh import MAX_SNAP

    if args.snap is not None and not 0 < args.snap <= MAX_SNAP:
        raise BadArgumentError(f"--snap must be positive and at most {MAX_SNAP} (rad or m), "
                               f"got {args.snap!r}", code=USAGE)
    if not 0 < args.tol < 1:
        raise BadArgumentError(f"--tol must be positive and below 1 (a relative "
                               f"tolerance), got {args.tol!r}", code=USAGE)
    if args.ets is not None:
        table = _factor(args)
    else:
        if args.file is None:
            raise BadArgumentError("expected a FILE, or --ets 'Rz(q1) Tx(1) ...'", code=USAGE)
        if args.let:
            raise BadArgumentError("--let gives the constants of --ets; without --ets it "
                                   "has nothing to do", code=USAGE)
        robot = load_robot(args.file, args)
        table = robot.dh(args.base, args.tip, convention=args.convention, tol=args.tol,
                         snap=args.snap, mimic=args.mimic)
    render = {"text": table.to_text, "markdown": table.to_markdown, "latex": table.to_latex,
              "json": table.to_json, "matlab": table.to_matlab, "ets": table.to_ets}
    print(render[args.format]())
    return EXIT_OK


def _factor(args: argparse.Namespace) -> Any:
    """``dh --ets``: the table of the transform string, with the --let constants."""
    from ..dh import factor
    from ..dh._ets import parse_constants

    clash = [opt for opt, given in (("FILE", args.file is not None),
                                    ("--base", args.base is not None),
                                    ("--tip", args.tip is not None),
                                    ("--package", bool(args.package)),
                                    ("NAME:=VALUE", bool(args.xacro_arg))) if given]
    if clash:
        raise BadArgumentError(f"--ets reads the chain from its string; {', '.join(clash)} "
                               "cannot go with it", code=USAGE)
    if args.mimic != "refuse":
        raise BadArgumentError("--mimic is for a FILE's mimic joints; in --ets a variable "
                               "that appears again is a coupled row already", code=USAGE)
    constants: dict[str, float] = {}
    for item in args.let:
        constants.update(parse_constants(item))
    return factor(args.ets, constants, convention=args.convention, tol=args.tol,
                  snap=args.snap)


def _cmd_dh2urdf(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..dh import DHTable, to_robot
    from ..write import dumps

    try:
        text = Path(args.table).read_text(encoding="utf-8")
    except OSError as err:
        print(f"urdfkit dh2urdf: error: cannot read {args.table!r}: {err.strerror or err}",
              file=sys.stderr)
        return EXIT_INVALID
    except UnicodeDecodeError as err:
        print(f"urdfkit dh2urdf: error: [{BAD_DH_TABLE}] {args.table}: not UTF-8 text (byte "
              f"{err.start}: {err.reason}); expected the JSON that 'urdfkit dh --format "
              "json' prints", file=sys.stderr)
        return EXIT_INVALID
    try:
        table = DHTable.from_json(text)
        name = args.name or table.robot or Path(args.table).stem
        out = dumps(to_robot(table, name, visuals=not args.no_visuals))
    except BadArgumentError as err:
        if err.code != XML_CHAR:
            raise
        print(f"urdfkit dh2urdf: error: [{err.code}] {args.table}: {err}", file=sys.stderr)
        return EXIT_INVALID
    except URDFError as err:
        if err.diagnostics:
            raise
        print(f"urdfkit dh2urdf: error: [{err.code}] {args.table}: {err}", file=sys.stderr)
        return EXIT_INVALID
    return write_output("dh2urdf", args.output, out)
