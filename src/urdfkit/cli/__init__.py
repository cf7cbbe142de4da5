"""The ``urdfkit`` command line: ``check``, ``info``, ``tree``, ``fk``, ``ik``, ``dh``,
``dh2urdf``, ``xacro``, ``plot``, ``view``, the editing commands (``attach``, ``reroot``,
``merge-fixed``, ``prefix``, ``rename``, ``scale``), ``diff``, ``mjcf``, ``fmt`` and ``fix``.

Exit codes: 0 success, 1 invalid input (diagnostics are printed to stderr as
``FILE:LINE: severity: [code] message``), 2 usage errors.  Bad input never
produces a Python traceback.

Each command group is a module with a ``register(sub)`` that adds its subcommands and their
handlers (``check``; ``inspect``: info, tree; ``fk``; ``ik``; ``xacro``; ``plot``; ``view``;
``dh``: dh, dh2urdf; ``edit``: attach, reroot, merge-fixed, prefix, rename, scale; ``diff``;
``mjcf``; ``fmt``: fmt, fix); what they share is in ``_common``.  This module builds the
parser, dispatches and turns errors into exit codes.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import Any

from .._version import __version__
from ..errors import USAGE, BadArgumentError, URDFError
from . import check, dh, diff, edit, fk, fmt, ik, inspect, mjcf, plot, view, xacro
from ._common import (
    EXIT_INVALID,
    EXIT_OK,
    EXIT_USAGE,
    cli_text,
    gather_files,
    normalize_argv,
    print_diags,
)

__all__ = ["main"]

#: The command groups' ``register`` functions, in the order ``urdfkit --help`` lists them.
_GROUPS: tuple[Callable[[Any], None], ...] = (check.register, inspect.register, fk.register,
                                              ik.register, xacro.register, plot.register,
                                              view.register, dh.register, edit.register,
                                              diff.register, mjcf.register, fmt.register)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # exit 2 with a one-line message, as argparse does
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="urdfkit", description="Inspect, check and compute with URDF robots.")
    parser.add_argument("--version", action="version", version=f"urdfkit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for register in _GROUPS:
        register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    Exit 2 for a wrong command line (argparse's own errors, and every
    [`BadArgumentError`][urdfkit.errors.BadArgumentError]: a bad --q, an unknown link or joint
    name, an option out of range), 1 for a file that is invalid or cannot do what was
    asked (not a tree, not DH-expressible).
    """
    parser = _build_parser()
    words = normalize_argv(sys.argv[1:] if argv is None else argv)
    args, extra = parser.parse_known_args(words)
    try:
        if getattr(args, "_file_command", False):
            gather_files(args, extra)
        elif extra:
            raise BadArgumentError(f"unrecognized arguments: {' '.join(extra)}", code=USAGE)
        code: int = args.func(args)
        return code
    except BadArgumentError as err:
        print(f"urdfkit {args.command}: error: [{err.code}] {cli_text(str(err))}",
              file=sys.stderr)
        return EXIT_USAGE
    except URDFError as err:
        if err.diagnostics:
            print_diags(err.diagnostics)
        else:
            print(f"urdfkit {args.command}: error: [{err.code}] {cli_text(str(err))}",
                  file=sys.stderr)
        return EXIT_INVALID
    except BrokenPipeError:
        return EXIT_OK
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
