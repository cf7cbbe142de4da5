"""``urdfkit plot``: draw the robot at a configuration to an image file."""

from __future__ import annotations

import argparse
import math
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
    load_robot,
)

__all__ = ["MAX_DPI", "register"]

#: The largest --dpi: the default 6.4 x 4.8 inch figure is then 15360 x 11520 pixels.
MAX_DPI = 2400


def register(sub: Any) -> None:
    """Add ``plot`` to the subcommands ``sub``."""
    p = sub.add_parser("plot", help="draw the robot at a configuration to an image",
                       description="Draw the robot in 3-D (link frames, joints, visual "
                       "geometry) at a configuration and write an image (PNG, SVG, PDF by "
                       "suffix). Needs matplotlib: pip install matplotlib.")
    add_file_arguments(p)
    add_q_options(p)
    p.add_argument("-o", "--output", metavar="OUT",
                   help="image to write (default: FILE's name with .png, in the current "
                   "folder)")
    p.add_argument("--geometry", choices=("visual", "collision", "none"), default="visual",
                   help="which geometry to draw (default: visual)")
    p.add_argument("--no-frames", action="store_true", help="do not draw link frames")
    p.add_argument("--view", choices=("top", "front", "side", "iso"),
                   help="camera preset: top (down z; a planar arm's angles show true), front "
                   "(along +y), side (along -x), iso; instead of --elev/--azim")
    p.add_argument("--elev", type=float, default=None,
                   help="camera elevation, degrees (default 25)")
    p.add_argument("--azim", type=float, default=None,
                   help="camera azimuth, degrees (default -60)")
    p.add_argument("--dpi", type=int, default=150, help="image resolution (default 150)")
    p.add_argument("--title", help="title (default: the robot's name)")
    p.set_defaults(func=_cmd_plot)


def _cmd_plot(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..errors import MissingExtraError, WriteError
    from ..plot import NO_TRIMESH, plot

    if not 1 <= args.dpi <= MAX_DPI:
        raise BadArgumentError(f"--dpi must be between 1 and {MAX_DPI}, got {args.dpi}",
                               code=USAGE)
    for option, value in (("--elev", args.elev), ("--azim", args.azim)):
        if value is not None and not math.isfinite(value):
            raise BadArgumentError(f"{option} must be a finite angle in degrees, got "
                                   f"{value!r}", code=USAGE)
    if args.view is not None and (args.elev is not None or args.azim is not None):
        raise BadArgumentError(f"--view {args.view} sets the camera; --elev and --azim "
                               "cannot go with it", code=USAGE)
    out = Path(args.output) if args.output else Path(Path(args.file).name.split(".")[0]
                                                      + ".png")
    robot = load_robot(args.file, args)
    q = configuration(robot.tree(), args)
    try:
        result = plot(robot, q, geometry=args.geometry, frames=not args.no_frames,
                      packages=load_kwargs(args).get("packages"),
                      elev=25.0 if args.elev is None else args.elev,
                      azim=-60.0 if args.azim is None else args.azim, title=args.title,
                      view=args.view)
    except MissingExtraError as err:
        print(f"urdfkit plot: error: {err}", file=sys.stderr)
        return EXIT_INVALID
    missing = [n for n in result.skipped if n.endswith(f"({NO_TRIMESH})")]
    if missing:  # one note for the missing package, not one per mesh
        print(f"urdfkit plot: note: {NO_TRIMESH}; {len(missing)} mesh"
              f"{'es' * (len(missing) != 1)} drawn as markers", file=sys.stderr)
    for note in result.skipped:
        if note not in missing:
            print(f"urdfkit plot: note: mesh drawn as a marker: {note}", file=sys.stderr)
    try:
        result.savefig(out, dpi=args.dpi)
    except WriteError as err:  # the old image, if any, is left as it was
        print(f"urdfkit plot: error: [{err.code}] {err}", file=sys.stderr)
        return EXIT_INVALID
    except (OSError, ValueError, MemoryError) as err:
        print(f"urdfkit plot: error: cannot write {str(out)!r}: {err or type(err).__name__}", file=sys.stderr)
        return EXIT_INVALID
    print(f"wrote {out}")
    return EXIT_OK
