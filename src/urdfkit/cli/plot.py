"""``urdfkit plot``: draw the robot at a configuration to an image file."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import (
    EXIT_INVALID,
    EXIT_OK,
    add_file_arguments,
    add_q_options,
    configuration,
    load_kwargs,
    load_robot,
)

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``plot`` to the subcommands ``sub``."""
    p = sub.add_parser("plot", help="draw the robot at a configuration to an image",
                       description="Draw the robot in 3-D (link frames, joints, visual "
                       "geometry) at a configuration and write an image (PNG, SVG, PDF by "
                       "suffix). Needs matplotlib: pip install 'urdfkit[plot]'.")
    add_file_arguments(p)
    add_q_options(p)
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

    from ..errors import MissingExtraError, WriteError
    from ..plot import plot

    out = Path(args.output) if args.output else Path(Path(args.file).name.split(".")[0]
                                                      + ".png")
    robot = load_robot(args.file, args)
    q = configuration(robot.tree(), args)
    try:
        result = plot(robot, q, geometry=args.geometry, frames=not args.no_frames,
                      packages=load_kwargs(args).get("packages"), elev=args.elev,
                      azim=args.azim, title=args.title)
    except MissingExtraError as err:
        print(f"urdfkit plot: error: {err}", file=sys.stderr)
        return EXIT_INVALID
    for note in result.skipped:
        print(f"urdfkit plot: note: mesh drawn as a marker: {note}", file=sys.stderr)
    try:
        result.savefig(out, dpi=args.dpi)
    except WriteError as err:  # the old image, if any, is left as it was
        print(f"urdfkit plot: error: [{err.code}] {err}", file=sys.stderr)
        return EXIT_INVALID
    except (OSError, ValueError) as err:
        print(f"urdfkit plot: error: cannot write {str(out)!r}: {err}", file=sys.stderr)
        return EXIT_INVALID
    print(f"wrote {out}")
    return EXIT_OK
