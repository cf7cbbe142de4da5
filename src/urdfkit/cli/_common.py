"""What the command groups share: exit codes, the file arguments every reading command takes
(FILE, xacro ``NAME:=VALUE`` items, ``--package NAME=DIR``), loading a robot, the
configuration options of ``fk`` and ``plot``, writing to ``-o``, and printing diagnostics.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from collections.abc import Sequence
from typing import Any

from ..errors import BAD_ASSIGNMENT, USAGE, BadArgumentError, Diagnostic
from ..model.joint_types import JOINT_SPECS

__all__ = [
    "EXIT_INVALID",
    "EXIT_OK",
    "EXIT_USAGE",
    "Q_COMMANDS",
    "add_file_arguments",
    "add_q_options",
    "cli_text",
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


_PACKAGES_HINT = re.compile(r"packages=\{'([^'{}]*)': DIR\}")


def cli_text(message: str) -> str:
    """A message as the command line says it: the Python hint ``packages={'NAME': DIR}``
    becomes the option ``--package NAME=DIR``."""
    return _PACKAGES_HINT.sub(r"--package \1=DIR", message)


def print_diags(diags: Sequence[Diagnostic]) -> None:
    """Each diagnostic on its own stderr line, ``FILE:LINE: severity: [code] message``."""
    for d in diags:
        print(cli_text(str(d)), file=sys.stderr)


def load_robot(path: str, args: argparse.Namespace, *, strict: bool = False) -> Any:
    """Load ``path`` quietly; diagnostics are the caller's to print."""
    from ..parse import _load_quiet

    return _load_quiet(path, strict=strict, **load_kwargs(args))


def load_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """``xacro_args`` and ``packages`` for `load`, from ``NAME:=VALUE`` and --package."""
    kwargs: dict[str, Any] = {}
    xacro_args = getattr(args, "xacro_arg", None)
    if xacro_args:
        kwargs["xacro_args"] = parse_assignments(xacro_args, ":=")
    packages = getattr(args, "package", None)
    if packages:
        kwargs["packages"] = parse_assignments(packages, "=")
    timeout = getattr(args, "xacro_timeout", None)
    if timeout is not None:
        kwargs["xacro_timeout"] = _seconds(timeout)
    memory = getattr(args, "xacro_memory", None)
    if memory is not None:
        kwargs["xacro_memory"] = _mebibytes(memory) << 20
    return kwargs


def _seconds(text: str) -> float:
    """--xacro-timeout: a positive, finite number of seconds."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise BadArgumentError(f"--xacro-timeout: expected a positive number of seconds, got "
                               f"{text!r}", code=USAGE)
    return value


def _mebibytes(text: str) -> int:
    """--xacro-memory: a positive whole number of MiB."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 0 < value <= 1 << 40:
        raise BadArgumentError(f"--xacro-memory: expected a positive whole number of MiB, "
                               f"got {text!r}", code=USAGE)
    return value


def add_file_arguments(p: Any, *, many: bool = False, optional: bool = False) -> None:
    """FILE (or FILE...), ``NAME:=VALUE`` xacro arguments and ``--package NAME=DIR``: the
    arguments of every command that reads a URDF or xacro file, read the same way.

    ``NAME:=VALUE`` items may stand anywhere on the line (before or after FILE, between
    options); `gather_files` sorts them out after parsing.  With ``optional`` (one
    file), FILE may be left out: ``args.file`` is then None (``dh --ets``).
    """
    if many:
        p.add_argument("files", nargs="+", metavar="FILE",
                       help="URDF or xacro files; NAME:=VALUE items are xacro arguments")
    else:
        p.add_argument("file", metavar="FILE", nargs="?" if optional else None,
                       help="URDF or xacro file")
        p.add_argument("xacro_arg", nargs="*", metavar="NAME:=VALUE",
                       help="xacro argument, for .xacro files (like xacro's own command line)")
    p.add_argument("--package", action="append", default=[], metavar="NAME=DIR",
                   help="where ROS package NAME is, for $(find NAME) and package://NAME "
                   "(repeatable)")
    p.add_argument("--xacro-timeout", metavar="SECONDS",
                   help="stop a xacro expansion after this many seconds (default 30)")
    p.add_argument("--xacro-memory", metavar="MIB",
                   help="memory limit of a xacro expansion, in MiB (default 1024)")
    p.set_defaults(_file_command=True, _many_files=many, _file_optional=optional)


def gather_files(args: argparse.Namespace, extra: Sequence[str]) -> list[str]:
    """Split the positional words of a file command into files and ``NAME:=VALUE`` items
    (``args.xacro_arg``); words argparse left over (``extra``) count too.  Anything left
    that is neither is a usage error, as is a single-file command given several files."""
    words = list(args.files) if args._many_files else [args.file, *args.xacro_arg]
    words = [w for w in words if w is not None]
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
    if not files and getattr(args, "_file_optional", False):
        args.file = None
        return files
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
    if args.xacro_arg:
        plain = [w for w in files if not w.endswith(".xacro")]
        if plain:
            raise BadArgumentError(f"NAME:=VALUE arguments ({', '.join(args.xacro_arg)}) are "
                                   f"for .xacro files; {plain[0]!r} is not one (expand it with "
                                   f"xacro under a .xacro name, or drop the arguments)",
                                   code=USAGE)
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
    """Write ``text`` to ``output`` (``-o``, replaced atomically: on failure it keeps
    what it held), or to stdout when there is none or it is ``-``.

    Returns `EXIT_OK`, or `EXIT_INVALID` after a one-line
    ``urdfkit COMMAND: error: [code] cannot write ...`` on stderr.
    """
    from .._fileio import encode_text, write_atomic
    from ..errors import WriteError

    try:
        if not output or output == "-":
            if getattr(sys.stdout, "errors", "strict") == "strict":
                # What stdout cannot encode is refused before anything is printed.
                encode_text(text, getattr(sys.stdout, "encoding", None) or "utf-8",
                            target="<stdout>")
            sys.stdout.write(text)
        else:
            write_atomic(output, text)
    except WriteError as err:
        print(f"urdfkit {command}: error: [{err.code}] {err}", file=sys.stderr)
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
