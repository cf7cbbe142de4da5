"""``urdfkit fk``: the pose of every link (or one) at a configuration."""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from .._json import finite_json
from ..kinematics.forward import fk
from ..kinematics.tree import KinematicTree
from ._common import EXIT_OK, add_file_arguments, add_q_options, configuration, load_robot

__all__ = ["fk_report", "register"]


def register(sub: Any) -> None:
    """Add ``fk`` to the subcommands ``sub``."""
    p = sub.add_parser("fk", help="forward kinematics: link poses for a configuration",
                       description="Print the 4x4 pose of every link (or --link) in the root "
                       "frame.  The configuration is neutral unless --q or --q-name is given.")
    add_file_arguments(p)
    add_q_options(p)
    p.add_argument("--link", metavar="L", help="only this link")
    p.add_argument("--json", action="store_true",
                   help="print a JSON object mapping link names to 4x4 nested lists")
    p.set_defaults(func=_cmd_fk)


def _cmd_fk(args: argparse.Namespace) -> int:
    tree = load_robot(args.file, args).tree()
    q = configuration(tree, args)
    sys.stdout.write(fk_report(tree, q, args.link, args.json))
    return EXIT_OK


def fk_report(tree: KinematicTree, q: Any, link: str | None, as_json: bool) -> str:
    """The output of ``urdfkit fk``: each link's 4x4 pose in the root frame (metres)."""
    if link is not None:
        tree.link_index(link)  # UnknownNameError (unknown-name) for a link it lacks
    with np.errstate(invalid="ignore", over="ignore"):  # a NaN or inf in the file: noted
        X = fk(tree, q, link)
    names = [link] if link is not None else list(tree.link_names)
    poses = X[None] if link is not None else X
    if as_json:  # JSON has no NaN or Infinity: such values are null, with a note
        text, nulls = finite_json({n: poses[i].tolist() for i, n in enumerate(names)},
                                  indent=2)
        if nulls:
            print(f"urdfkit fk: note: {nulls} pose entries are not finite (NaN or "
                  "infinite) and are written as null", file=sys.stderr)
        return text + "\n"
    lines: list[str] = []
    for i, n in enumerate(names):
        T = poses[i]
        lines.append(f"{n}:")
        for row in T:
            lines.append("  " + " ".join(f"{x: .9f}" for x in row))
    return "\n".join(lines) + "\n"
