"""``urdfkit check``: validate files and print their diagnostics."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import Severity
from ._common import EXIT_INVALID, EXIT_OK, add_file_arguments, load_kwargs, load_robot, print_diags

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``check`` to the subcommands ``sub``."""
    p = sub.add_parser("check", help="validate URDF files and print their diagnostics",
                       description="Validate URDF files. Exit 0 when every file is a valid "
                       "robot (warnings are printed), 1 when one has an error (with --strict, "
                       "also a warning). A .xacro file is expanded with xacro first, in a "
                       "worker process stopped after --xacro-timeout seconds or "
                       "--xacro-memory MiB; that protects against hangs, memory bombs and "
                       "crashes, not against the file itself: xacro can read files and run "
                       "code, so only check .xacro files you trust.")
    add_file_arguments(p, many=True)
    p.add_argument("--strict", action="store_true", help="fail on warnings too")
    p.add_argument("--meshes", action="store_true",
                   help="also check that every mesh and texture file resolves")
    p.add_argument("-q", "--quiet", action="store_true", help="print only problems")
    p.set_defaults(func=_cmd_check)


def _cmd_check(args: argparse.Namespace) -> int:
    from ..parse import check
    from ..resolve import missing_files

    status = EXIT_OK
    kwargs = load_kwargs(args)
    for path in args.files:
        diags = check(path, **kwargs)
        robot = None
        if not any(d.fatal for d in diags) and args.meshes:
            robot = load_robot(path, args)
            diags = diags + missing_files(robot, packages=kwargs.get("packages"))
        print_diags(diags)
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
