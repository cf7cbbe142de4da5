"""``urdfkit info`` and ``urdfkit tree``: what a robot is made of, as a summary or a tree."""

from __future__ import annotations

import argparse
from collections import Counter
from collections.abc import Sequence
from typing import Any

from .._json import finite_json
from ..errors import Severity
from ..kinematics.tree import KinematicTree
from ._common import EXIT_OK, add_file_arguments, load_robot, write_output

__all__ = ["register", "robot_info", "tree_dot", "tree_text"]


def register(sub: Any) -> None:
    """Add ``info`` and ``tree`` to the subcommands ``sub``."""
    p = sub.add_parser("info", help="summarize a robot (name, root, counts, DoF, joints)")
    add_file_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_cmd_info)

    p = sub.add_parser("tree", help="print the kinematic tree (like check_urdf)",
                       description="Print the link tree as indented text, or with --dot as "
                       "Graphviz (links are nodes, joints edges labelled type/xyz/rpy).")
    add_file_arguments(p)
    p.add_argument("--dot", action="store_true", help="print Graphviz text instead")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="write the text (or with --dot, the Graphviz file) to OUT, not "
                   "standard output")
    p.add_argument("--strict", action="store_true", help="fail on topology warnings too")
    p.set_defaults(func=_cmd_tree)


# -- info ----------------------------------------------------------------------------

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
    robot = load_robot(args.file, args)
    info = robot_info(robot)
    if args.json:
        print(finite_json(info, indent=2)[0])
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


# -- tree ----------------------------------------------------------------------------

def _cmd_tree(args: argparse.Namespace) -> int:
    tree = load_robot(args.file, args).tree(strict=args.strict)
    text = tree_dot(tree) if args.dot else tree_text(tree)
    code = write_output("tree", args.output, text)
    if code == EXIT_OK and args.output not in (None, "-"):
        print(f"wrote {args.output}")
    return code


def tree_text(tree: KinematicTree) -> str:
    """The tree as indented text, in the manner of urdfdom's ``check_urdf``."""
    lines = [f"robot name is: {tree.name or ''}",
             "---------- Successfully Parsed XML ---------------",
             f"root Link: {tree.root} has {len(tree.child_joints(tree.root))} child(ren)"]
    # Depth-first without recursion: (link, depth).
    stack = [(c, 1) for c in reversed(tree.child_links(tree.root))]
    while stack:
        link, depth = stack.pop()
        j = tree.parent_joint(link)
        jt = tree.joint_types[tree.joint_index(j)] if j else None
        kids = tree.child_links(link)
        lines.append(f"{'    ' * depth}child({len(kids)}):  {link}  [{j}: {jt}]")
        stack.extend((c, depth + 1) for c in reversed(kids))
    lines.append(f"dof: {tree.dof} ({', '.join(tree.joint_order) or 'no actuated joints'})")
    return "\n".join(lines) + "\n"


def _fmt(v: Sequence[float]) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def _q(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def tree_dot(tree: KinematicTree) -> str:
    """Graphviz text: links as nodes, joints as edges labelled with type, xyz and rpy."""
    robot = tree.robot
    out = [f"digraph {_q(tree.name or '')} {{", "  node [shape=box];"]
    for name in tree.link_names:
        out.append(f"  {_q(name)};")
    for i, j in enumerate(robot.joints):
        o = j.origin
        label = f"{j.name}\\n{j.type}\\nxyz: {_fmt(o.xyz)}\\nrpy: {_fmt(o.rpy)}"
        style = "" if tree.in_tree[i] else ", style=dashed"
        quoted = '"' + label.replace('"', '\\"') + '"'  # keep the \n line breaks
        out.append(f"  {_q(j.parent)} -> {_q(j.child)} [label={quoted}{style}];")
    out.append("}")
    return "\n".join(out) + "\n"
