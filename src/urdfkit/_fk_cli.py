"""Text output of the ``urdfkit tree`` and ``urdfkit fk`` commands."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import URDFError
from .kinematics import fk
from .tree import KinematicTree

__all__ = ["fk_report", "parse_q", "tree_dot", "tree_text"]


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


def parse_q(tree: KinematicTree, values: str | None, named: Sequence[str] | None) -> Any:
    """A configuration from ``--q v1,v2,...`` and ``--q-name name=value`` arguments.

    Values are in joint_order; ``pi`` expressions such as ``pi/4`` or ``-pi`` are
    accepted.  Raises ValueError with a one-line reason on bad input.
    """
    q: Any = None
    if values is not None:
        items = [s for s in values.replace(" ", ",").split(",") if s]
        q = np.array([_number(s) for s in items], dtype=np.float64)
        if q.shape != (tree.dof,):
            raise ValueError(f"--q has {len(items)} values, expected {tree.dof}: "
                             f"{', '.join(tree.joint_order) or '(no actuated joints)'}")
    if named:
        from .kinematics import as_configuration

        mapping: dict[str, Any] = {}
        for item in named:
            if "=" not in item:
                raise ValueError(f"expected name=value, got {item!r}")
            k, v = item.split("=", 1)
            parts = [_number(s) for s in v.split(",") if s]
            mapping[k.strip()] = parts[0] if len(parts) == 1 else parts
        base = as_configuration(tree, q)
        over = as_configuration(tree, mapping)
        for name in mapping:
            sl = tree.q_slice(name)
            base[sl] = over[sl]
        q = base
    return q


def _number(s: str) -> float:
    t = s.strip().lower()
    try:
        return float(t)
    except ValueError:
        pass
    sign = -1.0 if t.startswith("-") else 1.0
    t = t.lstrip("+-")
    if t.startswith("pi"):
        rest = t[2:]
        try:
            if rest == "":
                return sign * math.pi
            if rest[0] == "/":
                return sign * math.pi / float(rest[1:])
            if rest[0] == "*":
                return sign * math.pi * float(rest[1:])
        except (ValueError, ZeroDivisionError):
            pass
    raise ValueError(f"{s!r} is not a number (expected e.g. 0.5, -1e-3, pi/4)")


def fk_report(tree: KinematicTree, q: Any, link: str | None, as_json: bool) -> str:
    """The output of ``urdfkit fk``."""
    try:
        if link is not None:
            tree.link_index(link)
        X = fk(tree, q, link)
    except KeyError as err:
        raise URDFError(str(err)) from None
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
