"""Whole-document checks on a [`Robot`][urdfkit.model.Robot]: references and topology.

These run after parsing (and again when a kinematic tree is built from a robot
made in code).  They need the whole document: which links joints name, whether
the links form a single tree, which joints mimics name, which materials visuals
name.  Each problem is a [`Diagnostic`][urdfkit.errors.Diagnostic] located by the
element's line and a name-based path.
"""

from __future__ import annotations

from ..errors import CODES, Diagnostic, did_you_mean
from ..model import Joint, JointType, Robot

__all__ = ["validate_robot"]

#: Codes that follow from another problem (a misspelt child link leaves its link without
#: a parent): listed after every other diagnostic, so the cause comes first.
CASCADE = frozenset({"multiple-roots"})


def _path(kind: str, name: str, rest: str = "") -> str:
    return f"/robot/{kind}[@name={name!r}]{rest}"


def validate_robot(robot: Robot, source: str | None = None) -> list[Diagnostic]:
    """Reference and topology diagnostics of ``robot``, in a stable order."""
    src = source if source is not None else (robot.source or "<robot>")
    out: list[Diagnostic] = []

    def add(code: str, line: int | None, path: str, message: str) -> None:
        out.append(Diagnostic(code, CODES[code].severity, message, src, line, path))

    if not robot.links:
        add("no-links", robot.line, "/robot", "the robot has no <link> (expected at least one; "
            "urdfdom rejects it)")
    link_names = {lk.name for lk in robot.links}
    joints_by_name: dict[str, Joint] = {}
    for j in robot.joints:
        joints_by_name.setdefault(j.name, j)

    # Joint references and parents (one pass also collects what the later checks need).
    parents_of: dict[str, list[Joint]] = {}
    parent_link: dict[str, str] = {}  # child link -> its first parent link, both defined
    mimics: list[Joint] = []
    unknown_children: list[tuple[str, str]] = []  # (joint, the child link it names)
    for j in robot.joints:
        parent, child = j.parent, j.child
        if j.mimic is not None:
            mimics.append(j)
        if parent in link_names and child in link_names:
            if child != parent and child not in parent_link:
                parent_link[child] = parent
        elif (parent and parent not in link_names) or (child and child not in link_names):
            for role, target in (("parent", parent), ("child", child)):
                if target and target not in link_names:
                    if role == "child":
                        unknown_children.append((j.name, target))
                    add("unknown-link", j.line, _path("joint", j.name, f"/{role}/@link"),
                        f"joint {j.name!r} names {role} link {target!r}, which this document "
                        "does not define (expected a <link> of that name; a fragment of a "
                        f"larger robot?){did_you_mean(target, link_names)}")
        if parent and parent == child:
            add("self-loop", j.line, _path("joint", j.name),
                f"joint {j.name!r} connects link {parent!r} to itself (expected two "
                "different links)")
        if child:
            known = parents_of.get(child)
            if known is None:
                parents_of[child] = [j]
            else:
                known.append(j)
    for child, js in parents_of.items():
        if len(js) > 1 and child in link_names:
            names = ", ".join(repr(j.name) for j in js)
            add("two-parents", js[1].line, _path("joint", js[1].name),
                f"link {child!r} is the child of {len(js)} joints ({names}); urdfdom keeps the "
                "last by name (expected one parent joint per link)")

    # Roots.
    if robot.links:
        roots = [lk for lk in robot.links if lk.name not in parents_of]
        if len(roots) > 1:
            names = ", ".join(repr(lk.name) for lk in roots)
            cause = "".join(f"; probably because joint {jn!r} names child link {target!r} "
                            f"(meant {lk.name!r}?)"
                            for jn, target in unknown_children for lk in roots[1:]
                            if did_you_mean(target, [lk.name]))
            add("multiple-roots", roots[1].line, _path("link", roots[1].name),
                f"{len(roots)} links have no parent joint: {names} (expected exactly one root "
                f"link){cause}")
        elif not roots and all(j.parent in link_names for j in robot.joints if j.parent):
            # (a link hanging from a link defined elsewhere is a fragment, not a cycle)
            add("no-root", robot.links[0].line, "/robot",
                "every link has a parent joint, so the links form a cycle (expected one root "
                "link)")

    # Cycles not connected to the root: walk up from each link.
    reported: set[str] = set()
    state: dict[str, int] = {}
    for lk in robot.links:
        if lk.name in state:
            continue  # reached from a link below it
        path: list[str] = []
        cur: str | None = lk.name
        while cur is not None and state.get(cur, 0) == 0:
            state[cur] = 1
            path.append(cur)
            cur = parent_link.get(cur)
        if cur is not None and state.get(cur) == 1 and cur in path:
            cyc = path[path.index(cur):]
            if not reported.intersection(cyc):
                reported.update(cyc)
                first = robot.link(cyc[0])
                add("cycle", first.line, _path("link", cyc[0]),
                    f"links {' -> '.join(repr(x) for x in reversed(cyc))} -> {cyc[-1]!r} form "
                    "a cycle of joints (expected a tree)")
        for x in path:
            state[x] = 2

    # Mimic references.
    for j in mimics:
        m = j.mimic
        if m is None:
            continue
        where = _path("joint", j.name, "/mimic/@joint")
        if m.joint == j.name:
            add("mimic-self", m.line, where, f"joint {j.name!r} mimics itself (expected another "
                "joint); it moves on its own")
        elif m.joint not in joints_by_name:
            add("mimic-missing", m.line, where, f"joint {j.name!r} mimics {m.joint!r}, which this "
                "document does not define (expected a joint of that name); it moves on its own"
                + did_you_mean(m.joint, joints_by_name))
        elif joints_by_name[m.joint].type is JointType.FIXED:
            add("mimic-fixed", m.line, where, f"joint {j.name!r} mimics fixed joint "
                f"{m.joint!r}, whose value is always 0 (expected a moving joint)")
    seen_cycle: set[str] = set()
    for j in mimics:
        chain: list[str] = []
        cur_j: Joint | None = j
        while cur_j is not None and cur_j.mimic is not None and cur_j.name not in chain:
            chain.append(cur_j.name)
            nxt = joints_by_name.get(cur_j.mimic.joint)
            cur_j = nxt if nxt is not None and nxt.name != cur_j.name else None
        if cur_j is not None and cur_j.name in chain:
            cyc = chain[chain.index(cur_j.name):]
            if not seen_cycle.intersection(cyc):
                seen_cycle.update(cyc)
                add("mimic-cycle", j.mimic.line if j.mimic else j.line,
                    _path("joint", cyc[0], "/mimic"),
                    f"joints {' -> '.join(repr(x) for x in cyc)} -> {cyc[0]!r} mimic each other "
                    f"in a cycle (expected a chain ending in an independent joint); "
                    f"{min(cyc, key=list(joints_by_name).index)!r} moves on its own")

    # Materials.
    material_names = {m.name for m in robot.materials if m.name is not None}
    for lk in robot.links:
        for v in lk.visuals:
            mat = v.material
            if mat is None:
                continue
            if mat.name is None:
                add("material-unnamed", mat.line, _path("link", lk.name, "/visual/material"),
                    f"a visual of link {lk.name!r} has a material without a name (expected "
                    "name=\"...\"; urdfdom drops the visual)")
            elif mat.name not in material_names and (mat.rgba is not None
                                                     or mat.texture is not None):
                material_names.add(mat.name)  # urdfdom promotes an inline definition
            elif mat.name not in material_names:
                add("material-undefined", mat.line, _path("link", lk.name, "/visual/material"),
                    f"a visual of link {lk.name!r} uses material {mat.name!r}, which no "
                    "top-level <material> defines (expected a definition, or an inline "
                    "<color>)")

    # Transmissions and gazebo references.
    for t in robot.transmissions:
        for tj in t.joints:
            if tj.name not in joints_by_name:
                add("transmission-joint", tj.line, _path("transmission", t.name, "/joint"),
                    f"transmission {t.name!r} drives joint {tj.name!r}, which this document "
                    "does not define (expected a joint of that name)"
                    + did_you_mean(tj.name, joints_by_name))
    for extra in robot.extras:
        el = extra._el
        if (el.tag if el is not None else extra.tag) == "gazebo":
            ref = extra.get("reference")
            if ref is not None and ref not in link_names and ref not in joints_by_name:
                add("gazebo-reference", extra.line,
                    f"/robot/gazebo[@reference={ref!r}]",
                    f"<gazebo reference={ref!r}> names neither a link nor a joint (expected "
                    "the name of one)" + did_you_mean(ref, [*link_names, *joints_by_name]))
    out.sort(key=lambda d: d.code in CASCADE)  # stable: causes first, in document order
    return out
