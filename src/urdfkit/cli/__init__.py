"""The ``urdfkit`` command line: ``check``, ``info``, ``tree``, ``fk``, ``dh``, ``dh2urdf``,
``xacro`` and ``plot``.

Exit codes: 0 success, 1 invalid input (diagnostics are printed to stderr as
``FILE:LINE: severity: [code] message``), 2 usage errors.  Bad input never
produces a Python traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any

from ..errors import (
    BAD_ASSIGNMENT,
    USAGE,
    BadArgumentError,
    Diagnostic,
    Severity,
    URDFError,
    URDFWarning,
)

__all__ = ["main"]

EXIT_OK = 0
EXIT_INVALID = 1
EXIT_USAGE = 2

#: Commands whose --q and --q-name take a configuration (urdfkit.kinematics.configuration).
_Q_COMMANDS = frozenset({"fk", "plot"})


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # exit 2 with a one-line message, as argparse does
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _print_diags(diags: Sequence[Diagnostic]) -> None:
    for d in diags:
        print(str(d), file=sys.stderr)


def _load(path: str, args: argparse.Namespace, *, strict: bool = False) -> Any:
    """Load ``path`` quietly; diagnostics are the caller's to print."""
    from ..parse import load

    kwargs = _load_kwargs(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        return load(path, strict=strict, **kwargs)


def _load_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """``xacro_args`` and ``packages`` for `load`, from ``NAME:=VALUE`` and --package."""
    kwargs: dict[str, Any] = {}
    xacro_args = getattr(args, "xacro_arg", None)
    if xacro_args:
        kwargs["xacro_args"] = _parse_assignments(xacro_args, ":=")
    packages = getattr(args, "package", None)
    if packages:
        kwargs["packages"] = _parse_assignments(packages, "=")
    return kwargs


def _add_file_arguments(p: Any, *, many: bool = False) -> None:
    """FILE (or FILE...), ``NAME:=VALUE`` xacro arguments and ``--package NAME=DIR``: the
    arguments of every command that reads a URDF or xacro file, read the same way.

    ``NAME:=VALUE`` items may stand anywhere on the line (before or after FILE, between
    options); `_gather_files` sorts them out after parsing.
    """
    if many:
        p.add_argument("files", nargs="+", metavar="FILE",
                       help="URDF or xacro files; NAME:=VALUE items are xacro arguments")
    else:
        p.add_argument("file", metavar="FILE", help="URDF or xacro file")
        p.add_argument("xacro_arg", nargs="*", metavar="NAME:=VALUE",
                       help="xacro argument, for .xacro files (like xacro's own command line)")
    p.add_argument("--package", action="append", default=[], metavar="NAME=DIR",
                   help="where ROS package NAME is, for $(find NAME) and package://NAME "
                   "(repeatable)")
    p.set_defaults(_file_command=True, _many_files=many)


def _gather_files(args: argparse.Namespace, extra: Sequence[str]) -> list[str]:
    """Split the positional words of a file command into files and ``NAME:=VALUE`` items
    (``args.xacro_arg``); words argparse left over (``extra``) count too.  Anything left
    that is neither is a usage error, as is a single-file command given several files."""
    words = list(args.files) if args._many_files else [args.file, *args.xacro_arg]
    words += extra
    args.xacro_arg = [w for w in words if ":=" in w]
    files = [w for w in words if ":=" not in w]
    for w in files:
        if "=" in w and not os.path.exists(w):
            raise BadArgumentError(f"expected a FILE or a xacro argument name:=value, got "
                                   f"{w!r}", code=BAD_ASSIGNMENT)
    stray = [w for w in files if w.startswith("-") and w != "-"]
    if stray:
        raise BadArgumentError(f"unrecognized arguments: {' '.join(stray)}", code=USAGE)
    if not files:
        raise BadArgumentError("expected a FILE (NAME:=VALUE items are xacro arguments)",
                               code=USAGE)
    if args._many_files:
        args.files = files
    else:
        if len(files) > 1:
            hint = "; to write the output to a file, use -o OUT" \
                if getattr(args, "command", None) == "tree" else ""
            raise BadArgumentError(f"expected one FILE, got {len(files)}: "
                                   f"{', '.join(map(repr, files))} (xacro arguments are "
                                   f"written NAME:=VALUE{hint})", code=USAGE)
        args.file = files[0]
    return files


def _normalize_argv(argv: Sequence[str]) -> list[str]:
    """Rewrite the spellings argparse cannot read unaided.

    ``--q -pi/4,0`` becomes ``--q=-pi/4,0`` (argparse takes a value that starts with
    ``-`` for an option), for the commands in `_Q_COMMANDS`; ``tree --dot=OUT``
    becomes ``--dot -o OUT``.
    """
    out = list(argv)
    command = next((w for w in out if not w.startswith("-")), None)
    if command in _Q_COMMANDS:
        i = 0
        while i < len(out) - 1:
            if out[i] in ("--q", "--q-name") and out[i + 1].startswith("-") \
                    and not out[i + 1].startswith("--"):
                out[i:i + 2] = [f"{out[i]}={out[i + 1]}"]
            i += 1
    if command == "tree":
        fixed: list[str] = []
        for w in out:
            if w.startswith("--dot="):
                fixed += ["--dot", "-o", w[len("--dot="):]]
            else:
                fixed.append(w)
        out = fixed
    return out


def _parse_assignments(items: Sequence[str], sep: str) -> dict[str, str]:
    """``NAME{sep}VALUE`` items as a mapping; the same rule for xacro arguments (``:=``),
    --package and --q-name (``=``)."""
    out: dict[str, str] = {}
    for item in items:
        k, found, v = item.partition(sep)
        if not found or not k.strip():
            raise BadArgumentError(f"expected NAME{sep}VALUE, got {item!r}",
                                   code=BAD_ASSIGNMENT)
        out[k.strip()] = v
    return out


# -- check ---------------------------------------------------------------------------

def _add_check(sub: Any) -> None:
    p = sub.add_parser("check", help="validate URDF files and print their diagnostics",
                       description="Validate URDF files. Exit 0 when every file is a valid "
                       "robot (warnings are printed), 1 when one has an error (with --strict, "
                       "also a warning).")
    _add_file_arguments(p, many=True)
    p.add_argument("--strict", action="store_true", help="fail on warnings too")
    p.add_argument("--meshes", action="store_true",
                   help="also check that every mesh and texture file resolves")
    p.add_argument("-q", "--quiet", action="store_true", help="print only problems")
    p.set_defaults(func=_cmd_check)


def _cmd_check(args: argparse.Namespace) -> int:
    from ..parse import check
    from ..resolve import missing_files

    status = EXIT_OK
    kwargs = _load_kwargs(args)
    for path in args.files:
        diags = check(path, **kwargs)
        robot = None
        if not any(d.fatal for d in diags) and args.meshes:
            robot = _load(path, args)
            diags = diags + missing_files(robot, packages=kwargs.get("packages"))
        _print_diags(diags)
        errors = sum(d.severity is Severity.ERROR for d in diags)
        warns = len(diags) - errors
        bad = errors > 0 or (args.strict and warns > 0)
        if bad:
            status = EXIT_INVALID
        if not args.quiet:
            verdict = "invalid" if bad else "ok"
            print(f"{path}: {verdict} ({errors} error{'s' * (errors != 1)}, "
                  f"{warns} warning{'s' * (warns != 1)})")
    return status


# -- info ----------------------------------------------------------------------------

def _add_info(sub: Any) -> None:
    p = sub.add_parser("info", help="summarize a robot (name, root, counts, DoF, joints)")
    _add_file_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_cmd_info)


def robot_info(robot: Any) -> dict[str, Any]:
    """The summary ``urdfkit info --json`` prints."""
    types = Counter(j.type.value for j in robot.joints)
    return {
        "name": robot.name,
        "version": robot.version,
        "root": robot.root,
        "roots": list(robot.roots),
        "links": len(robot.links),
        "joints": len(robot.joints),
        "dof": robot.dof,
        "joint_types": dict(sorted(types.items())),
        "joint_order": list(robot.joint_order),
        "leaves": list(robot.leaves),
        "materials": len(robot.materials),
        "transmissions": len(robot.transmissions),
        "mimic_joints": [j.name for j in robot.joints if j.mimic is not None],
        "diagnostics": {"errors": sum(d.severity is Severity.ERROR for d in robot.diagnostics),
                        "warnings": sum(d.severity is Severity.WARNING
                                        for d in robot.diagnostics)},
    }


def _cmd_info(args: argparse.Namespace) -> int:
    robot = _load(args.file, args)
    info = robot_info(robot)
    if args.json:
        print(json.dumps(info, indent=2))
        return EXIT_OK
    named = "an unnamed robot" if info["name"] is None else f"robot {info['name']!r}"
    print(named + (f" (URDF {info['version']})" if info["version"] else ""))
    print(f"  root:        {info['root']}")
    print(f"  links:       {info['links']}")
    print(f"  joints:      {info['joints']} "
          f"({', '.join(f'{n} {t}' for t, n in info['joint_types'].items()) or 'none'})")
    print(f"  dof:         {info['dof']}")
    print(f"  joint order: {', '.join(info['joint_order']) or '-'}")
    print(f"  leaves:      {', '.join(info['leaves']) or '-'}")
    d = info["diagnostics"]
    if d["errors"] or d["warnings"]:
        print(f"  diagnostics: {d['errors']} errors, {d['warnings']} warnings "
              "(run 'urdfkit check' to list them)")
    return EXIT_OK


# -- dh, dh2urdf ---------------------------------------------------------------------

def _add_dh(sub: Any) -> None:
    p = sub.add_parser("dh", help="print the Denavit-Hartenberg table of a serial chain",
                       description="Extract the DH table (standard or modified) of the chain "
                       "from --base to --tip, proven by forward kinematics. Exit 1 with a "
                       "one-line reason when the chain is not DH-expressible.")
    _add_file_arguments(p)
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


def _cmd_dh(args: argparse.Namespace) -> int:
    if args.snap is not None and not args.snap > 0:
        raise BadArgumentError(f"--snap must be positive, got {args.snap!r}", code=USAGE)
    if not args.tol > 0:
        raise BadArgumentError(f"--tol must be positive, got {args.tol!r}", code=USAGE)
    robot = _load(args.file, args)
    table = robot.dh(args.base, args.tip, convention=args.convention, tol=args.tol,
                     snap=args.snap, mimic=args.mimic)
    render = {"text": table.to_text, "markdown": table.to_markdown, "latex": table.to_latex,
              "json": table.to_json, "matlab": table.to_matlab, "ets": table.to_ets}
    print(render[args.format]())
    return EXIT_OK


def _add_dh2urdf(sub: Any) -> None:
    p = sub.add_parser("dh2urdf", help="build a URDF robot from a DH table (JSON)",
                       description="Read a DH table in the JSON form 'urdfkit dh --format "
                       "json' prints (convention, rows of joint/type/theta/d/a/alpha, "
                       "optional qlim, base, tool) and write a URDF with simple visuals.")
    p.add_argument("table", metavar="TABLE.json")
    p.add_argument("-o", "--output", metavar="OUT", help="write the URDF to OUT, not stdout")
    p.add_argument("--name", help="robot name (default: the table's robot, or the file's stem)")
    p.add_argument("--no-visuals", action="store_true", help="links without geometry")
    p.set_defaults(func=_cmd_dh2urdf)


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
    table = DHTable.from_json(text)
    name = args.name or table.robot or Path(args.table).stem
    out = dumps(to_robot(table, name, visuals=not args.no_visuals))
    if args.output:
        try:
            Path(args.output).write_text(out, encoding="utf-8")
        except OSError as err:
            print(f"urdfkit dh2urdf: error: cannot write {args.output!r}: "
                  f"{err.strerror or err}", file=sys.stderr)
            return EXIT_INVALID
    else:
        sys.stdout.write(out)
    return EXIT_OK


# -- registry --------------------------------------------------------------------------
# Each command adds its parser here; the later pipeline steps (tree, fk, dh, xacro, plot)
# register theirs in the same way.

# -- xacro ---------------------------------------------------------------------------

def _add_xacro(sub: Any) -> None:
    p = sub.add_parser("xacro", help="expand a xacro file and print the URDF",
                       description="Expand a xacro file without ROS and print the URDF "
                       "(line numbers in diagnostics on .xacro files refer to this text). "
                       "xacro evaluates Python expressions from the file: expand trusted "
                       "files only.")
    _add_file_arguments(p)
    p.add_argument("-o", "--output", metavar="OUT", help="write the URDF to OUT, not stdout")
    p.set_defaults(func=_cmd_xacro)


def _cmd_xacro(args: argparse.Namespace) -> int:
    from ..parse._xacro import expand_xacro

    kwargs = _load_kwargs(args)
    res = expand_xacro(args.file, kwargs.get("xacro_args"), packages=kwargs.get("packages"))
    _print_diags(res.diagnostics)
    if args.output:
        try:
            with open(args.output, "w", encoding="utf-8") as fh:
                fh.write(res.text)
        except OSError as err:
            print(f"urdfkit xacro: error: cannot write {args.output!r}: "
                  f"{err.strerror or err}", file=sys.stderr)
            return EXIT_INVALID
    else:
        sys.stdout.write(res.text)
    return EXIT_OK


# -- configurations (fk, plot) --------------------------------------------------------

_Q_HELP = ("configuration: values in joint order, or NAME=VALUE pairs (others stay "
           "neutral); numbers, pi expressions (pi/2, -3*pi/4, 2*pi) and degrees (90deg), "
           "e.g. --q 0,pi/4 or --q q2=45deg")


def _add_q_options(p: Any) -> None:
    """--q and --q-name, read by `urdfkit.kinematics.configuration.parse_configuration`."""
    p.add_argument("--q", metavar="V1,V2,...", help=_Q_HELP)
    p.add_argument("--q-name", action="append", default=[], metavar="NAME=VALUE",
                   help="value of one joint by name (repeatable; overrides --q; "
                   + _multi_value_help() + ")")


def _multi_value_help() -> str:
    """The joint types that take several values, with their entries, from the table."""
    from ..model.joint_types import JOINT_SPECS

    multi = [f"{s.name} NAME={','.join(s.coordinates)}" for s in JOINT_SPECS.values()
             if s.nq > 1]
    return "; ".join(multi)


def _configuration(tree: Any, args: argparse.Namespace) -> Any:
    from ..kinematics.configuration import parse_configuration

    return parse_configuration(tree, args.q, args.q_name)


# -- plot ----------------------------------------------------------------------------

def _add_plot(sub: Any) -> None:
    p = sub.add_parser("plot", help="draw the robot at a configuration to an image",
                       description="Draw the robot in 3-D (link frames, joints, visual "
                       "geometry) at a configuration and write an image (PNG, SVG, PDF by "
                       "suffix). Needs matplotlib: pip install 'urdfkit[plot]'.")
    _add_file_arguments(p)
    _add_q_options(p)
    p.add_argument("-o", "--output", metavar="OUT",
                   help="image to write (default: FILE's name with .png, in the current "
                   "folder)")
    p.add_argument("--geometry", choices=("visual", "collision", "none"), default="visual",
                   help="which geometry to draw (default: visual)")
    p.add_argument("--no-frames", action="store_true", help="do not draw link frames")
    p.add_argument("--elev", type=float, default=25.0, help="camera elevation, degrees")
    p.add_argument("--azim", type=float, default=-60.0, help="camera azimuth, degrees")
    p.add_argument("--dpi", type=int, default=150, help="image resolution (default 150)")
    p.add_argument("--title", help="title (default: the robot's name)")
    p.set_defaults(func=_cmd_plot)


def _cmd_plot(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..errors import MissingExtraError
    from ..plot import plot

    out = Path(args.output) if args.output else Path(Path(args.file).name.split(".")[0]
                                                      + ".png")
    robot = _load(args.file, args)
    q = _configuration(robot.tree(), args)
    try:
        result = plot(robot, q, geometry=args.geometry, frames=not args.no_frames,
                      packages=_load_kwargs(args).get("packages"), elev=args.elev,
                      azim=args.azim, title=args.title)
    except MissingExtraError as err:
        print(f"urdfkit plot: error: {err}", file=sys.stderr)
        return EXIT_INVALID
    for note in result.skipped:
        print(f"urdfkit plot: note: mesh drawn as a marker: {note}", file=sys.stderr)
    try:
        result.savefig(out, dpi=args.dpi)
    except (OSError, ValueError) as err:
        print(f"urdfkit plot: error: cannot write {str(out)!r}: {err}", file=sys.stderr)
        return EXIT_INVALID
    print(f"wrote {out}")
    return EXIT_OK


# -- tree, fk ------------------------------------------------------------------------

def _add_tree(sub: Any) -> None:
    p = sub.add_parser("tree", help="print the kinematic tree (like check_urdf)",
                       description="Print the link tree as indented text, or with --dot as "
                       "Graphviz (links are nodes, joints edges labelled type/xyz/rpy).")
    _add_file_arguments(p)
    p.add_argument("--dot", action="store_true", help="print Graphviz text instead")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="write the text (or with --dot, the Graphviz file) to OUT, not "
                   "standard output")
    p.add_argument("--strict", action="store_true", help="fail on topology warnings too")
    p.set_defaults(func=_cmd_tree)


def _cmd_tree(args: argparse.Namespace) -> int:
    from ._fk import tree_dot, tree_text

    tree = _load(args.file, args).tree(strict=args.strict)
    text = tree_dot(tree) if args.dot else tree_text(tree)
    if args.output is None or args.output == "-":
        sys.stdout.write(text)
        return EXIT_OK
    try:
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as err:
        print(f"urdfkit tree: error: cannot write {args.output!r}: {err}", file=sys.stderr)
        return EXIT_INVALID
    print(f"wrote {args.output}")
    return EXIT_OK


def _add_fk(sub: Any) -> None:
    p = sub.add_parser("fk", help="forward kinematics: link poses for a configuration",
                       description="Print the 4x4 pose of every link (or --link) in the root "
                       "frame.  The configuration is neutral unless --q or --q-name is given.")
    _add_file_arguments(p)
    _add_q_options(p)
    p.add_argument("--link", metavar="L", help="only this link")
    p.add_argument("--json", action="store_true",
                   help="print a JSON object mapping link names to 4x4 nested lists")
    p.set_defaults(func=_cmd_fk)


def _cmd_fk(args: argparse.Namespace) -> int:
    from ._fk import fk_report

    tree = _load(args.file, args).tree()
    q = _configuration(tree, args)
    sys.stdout.write(fk_report(tree, q, args.link, args.json))
    return EXIT_OK


_COMMANDS: list[Callable[[Any], None]] = [_add_check, _add_info, _add_tree, _add_fk,
                                          _add_xacro, _add_plot, _add_dh, _add_dh2urdf]


def _build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(prog="urdfkit", description="Inspect, check and compute with URDF robots.")
    parser.add_argument("--version", action="version", version=f"urdfkit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for add in _COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    Exit 2 for a wrong command line (argparse's own errors, and every
    [`BadArgumentError`][urdfkit.errors.BadArgumentError]: a bad --q, an unknown link or joint
    name, an option out of range), 1 for a file that is invalid or cannot do what was
    asked (not a tree, not DH-expressible).
    """
    parser = _build_parser()
    words = _normalize_argv(sys.argv[1:] if argv is None else argv)
    args, extra = parser.parse_known_args(words)
    try:
        if getattr(args, "_file_command", False):
            _gather_files(args, extra)
        elif extra:
            raise BadArgumentError(f"unrecognized arguments: {' '.join(extra)}", code=USAGE)
        code: int = args.func(args)
        return code
    except BadArgumentError as err:
        print(f"urdfkit {args.command}: error: [{err.code}] {err}", file=sys.stderr)
        return EXIT_USAGE
    except URDFError as err:
        if err.diagnostics:
            _print_diags(err.diagnostics)
        else:
            print(f"urdfkit {args.command}: error: [{err.code}] {err}", file=sys.stderr)
        return EXIT_INVALID
    except BrokenPipeError:
        return EXIT_OK
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
