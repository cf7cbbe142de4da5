"""What the command groups share: exit codes, the file arguments every reading command takes
(FILE, xacro ``NAME:=VALUE`` items, ``--package NAME=DIR``), loading a robot, the
configuration options of ``fk`` and ``plot``, writing to ``-o``, and printing diagnostics.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Sequence
from typing import Any

from ..errors import BAD_ASSIGNMENT, USAGE, BadArgumentError, Diagnostic, URDFWarning
from ..model.joint_types import JOINT_SPECS

__all__ = [
    "EXIT_INVALID",
    "EXIT_OK",
    "EXIT_USAGE",
    "Q_COMMANDS",
    "add_file_arguments",
    "add_q_options",
    "configuration",
    "gather_files",
    "load_kwargs",
    "load_robot",
    "normalize_argv",
    "parse_assignments",
    "print_diags",
    "write_output",
]

EXIT_OK = 0
EXIT_INVALID = 1
EXIT_USAGE = 2

#: Commands whose --q and --q-name take a configuration (urdfkit.kinematics.configuration).
Q_COMMANDS = frozenset({"fk", "plot", "view"})


def print_diags(diags: Sequence[Diagnostic]) -> None:
    """Each diagnostic on its own stderr line, ``FILE:LINE: severity: [code] message``."""
    for d in diags:
        print(str(d), file=sys.stderr)


def load_robot(path: str, args: argparse.Namespace, *, strict: bool = False) -> Any:
    """Load ``path`` quietly; diagnostics are the caller's to print."""
    from ..parse import load

    kwargs = load_kwargs(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        return load(path, strict=strict, **kwargs)


def load_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """``xacro_args`` and ``packages`` for `load`, from ``NAME:=VALUE`` and --package."""
    kwargs: dict[str, Any] = {}
    xacro_args = getattr(args, "xacro_arg", None)
    if xacro_args:
        kwargs["xacro_args"] = parse_assignments(xacro_args, ":=")
    packages = getattr(args, "package", None)
    if packages:
        kwargs["packages"] = parse_assignments(packages, "=")
    return kwargs


def add_file_arguments(p: Any, *, many: bool = False) -> None:
    """FILE (or FILE...), ``NAME:=VALUE`` xacro arguments and ``--package NAME=DIR``: the
    arguments of every command that reads a URDF or xacro file, read the same way.

    ``NAME:=VALUE`` items may stand anywhere on the line (before or after FILE, between
    options); `gather_files` sorts them out after parsing.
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


def gather_files(args: argparse.Namespace, extra: Sequence[str]) -> list[str]:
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


def normalize_argv(argv: Sequence[str]) -> list[str]:
    """Rewrite the spellings argparse cannot read unaided.

    ``--q -pi/4,0`` becomes ``--q=-pi/4,0`` (argparse takes a value that starts with
    ``-`` for an option), for the commands in `Q_COMMANDS`; ``tree --dot=OUT``
    becomes ``--dot -o OUT``.
    """
    out = list(argv)
    command = next((w for w in out if not w.startswith("-")), None)
    if command in Q_COMMANDS:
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


def parse_assignments(items: Sequence[str], sep: str) -> dict[str, str]:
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


def write_output(command: str, output: str | None, text: str) -> int:
    """Write ``text`` to ``output`` (``-o``), or to stdout when there is none.

    Returns `EXIT_OK`, or `EXIT_INVALID` after a one-line
    ``urdfkit COMMAND: error: cannot write ...`` on stderr.
    """
    if not output:
        sys.stdout.write(text)
        return EXIT_OK
    try:
        with open(output, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as err:
        print(f"urdfkit {command}: error: cannot write {output!r}: {err.strerror or err}",
              file=sys.stderr)
        return EXIT_INVALID
    return EXIT_OK


# -- configurations (fk, plot) --------------------------------------------------------

_Q_HELP = ("configuration: values in joint order, or NAME=VALUE pairs (others stay "
           "neutral); numbers, pi expressions (pi/2, -3*pi/4, 2*pi) and degrees (90deg), "
           "e.g. --q 0,pi/4 or --q q2=45deg")


def add_q_options(p: Any) -> None:
    """--q and --q-name, read by `urdfkit.kinematics.configuration.parse_configuration`."""
    p.add_argument("--q", metavar="V1,V2,...", help=_Q_HELP)
    p.add_argument("--q-name", action="append", default=[], metavar="NAME=VALUE",
                   help="value of one joint by name (repeatable; overrides --q; "
                   + multi_value_help() + ")")


def multi_value_help() -> str:
    """The joint types that take several values, with their entries, from the table."""
    multi = [f"{s.name} NAME={','.join(s.coordinates)}" for s in JOINT_SPECS.values()
             if s.nq > 1]
    return "; ".join(multi)


def configuration(tree: Any, args: argparse.Namespace) -> Any:
    """The configuration --q and --q-name give, for ``tree``'s joints."""
    from ..kinematics.configuration import parse_configuration

    return parse_configuration(tree, args.q, args.q_name)
