"""``urdfkit xacro``: expand a xacro file without ROS."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import add_file_arguments, load_kwargs, print_diags, write_output

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``xacro`` to the subcommands ``sub``."""
    p = sub.add_parser("xacro", help="expand a xacro file and print the URDF",
                       description="Expand a xacro file without ROS and print the URDF "
                       "(line numbers in diagnostics on .xacro files refer to this text). "
                       "xacro runs code from the file (in a worker process with a time and "
                       "memory limit, not a sandbox: it can still read files and run "
                       "commands): expand trusted files only.")
    add_file_arguments(p)
    p.add_argument("-o", "--output", metavar="OUT", help="write the URDF to OUT, not stdout")
    p.set_defaults(func=_cmd_xacro)


def _cmd_xacro(args: argparse.Namespace) -> int:
    from ..parse._xacro import expand_xacro

    kwargs = load_kwargs(args)
    limits = {k: kwargs[n] for k, n in (("timeout", "xacro_timeout"),
                                         ("memory", "xacro_memory")) if n in kwargs}
    res = expand_xacro(args.file, kwargs.get("xacro_args"), packages=kwargs.get("packages"),
                       **limits)
    print_diags(res.diagnostics)
    return write_output("xacro", args.output, res.text)
