"""Text output of the ``urdfkit tree`` and ``urdfkit fk`` commands."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from ..kinematics.forward import fk
from ..kinematics.tree import KinematicTree

__all__ = ["fk_report", "tree_dot", "tree_text"]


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


def fk_report(tree: KinematicTree, q: Any, link: str | None, as_json: bool) -> str:
    """The output of ``urdfkit fk``."""
    if link is not None:
        tree.link_index(link)  # UnknownNameError (unknown-name) for a link it lacks
    X = fk(tree, q, link)
    names = [link] if link is not None else list(tree.link_names)
    poses = X[None] if link is not None else X
    if as_json:
        return json.dumps({n: poses[i].tolist() for i, n in enumerate(names)}, indent=2) + "\n"
    lines: list[str] = []
    for i, n in enumerate(names):
        T = poses[i]
        lines.append(f"{n}:")
        for row in T:
            lines.append("  " + " ".join(f"{x: .9f}" for x in row))
    return "\n".join(lines) + "\n"
