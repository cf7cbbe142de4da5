"""``urdfkit view``: look at the robot in the browser (an interactive viewer on viser)."""

from __future__ import annotations

import argparse
import contextlib
import sys
from typing import Any

from ..errors import USAGE, BadArgumentError
from ._common import (
    EXIT_INVALID,
    EXIT_OK,
    add_file_arguments,
    add_q_options,
    configuration,
    load_kwargs,
)

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``view`` to the subcommands ``sub``."""
    p = sub.add_parser("view", help="look at the robot in the browser (joint sliders, "
                       "frames, diagnostics)",
                       description="Serve an interactive viewer at http://HOST:PORT: the "
                       "robot's meshes (or a skeleton), a slider per joint, link frames and "
                       "names, the tree, q and the end-effector pose, and the diagnostics. "
                       "Needs viser: pip install viser (in a source tree: pip install -e '.[view]'). "
                       "Stop it with Ctrl-C.")
    add_file_arguments(p)
    add_q_options(p)
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=int, default=8080,
                   help="port (default 8080; the next free one when it is taken)")
    p.add_argument("--watch", action="store_true",
                   help="reload when the file (or a file it includes) changes, keeping the "
                   "slider values")
    p.add_argument("--collision", action="store_true",
                   help="show the collision geometry from the start")
    p.add_argument("--link", metavar="LINK",
                   help="the end effector whose pose is shown (default: the deepest leaf)")
    p.add_argument("--export", metavar="OUT.html",
                   help="write the scene as one HTML file that opens offline, and exit")
    p.set_defaults(func=_cmd_view)


def _cmd_view(args: argparse.Namespace) -> int:
    from ..errors import MissingExtraError
    from ..view import view

    kwargs = load_kwargs(args)
    if not 0 <= args.port <= 65535:
        raise BadArgumentError(f"--port must be 0..65535, got {args.port}", code=USAGE)
    try:
        viewer = view(args.file, host=args.host, port=args.port,
                      watch=bool(args.watch) and not args.export, collision=args.collision,
                      end_effector=args.link, xacro_args=kwargs.get("xacro_args"),
                      packages=kwargs.get("packages"))
    except MissingExtraError as err:
        print(f"urdfkit view: error: {err}", file=sys.stderr)
        return EXIT_INVALID
    try:
        if args.q or args.q_name:
            viewer.set_q(configuration(viewer.robot.tree(), args))
        for note in viewer.skipped:
            print(f"urdfkit view: note: not drawn: {note}", file=sys.stderr)
        if args.export:
            try:
                out = viewer.export(args.export)
            except OSError as err:
                print(f"urdfkit view: error: cannot write {args.export!r}: "
                      f"{err.strerror or err}", file=sys.stderr)
                return EXIT_INVALID
            print(f"wrote {out}")
            return EXIT_OK
        print(f"urdfkit view: {viewer.robot.name or args.file} at {viewer.url} "
              f"({'watching the file; ' if args.watch else ''}Ctrl-C stops)", flush=True)
        with contextlib.suppress(KeyboardInterrupt):
            viewer.wait()
        return EXIT_OK
    finally:
        viewer.close()
