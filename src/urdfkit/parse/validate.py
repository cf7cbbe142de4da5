"""Whole-document checks on a [`Robot`][urdfkit.model.Robot]: references and topology.

These run after parsing (and again when a kinematic tree is built from a robot
made in code).  They need the whole document: which links joints name, whether
the links form a single tree, which joints mimics name, which materials visuals
name.  Each problem is a [`Diagnostic`][urdfkit.errors.Diagnostic] located by the
element's line and a name-based path.
"""

from __future__ import annotations

from itertools import chain as _chain
from operator import eq

from ..errors import CODES, Diagnostic, did_you_mean
from ..model import Joint, JointType, Robot

__all__ = ["validate_robot"]

#: Codes that follow from another problem (a misspelt child link leaves its link without
#: a parent): listed after every other diagnostic, so the cause comes first.
CASCADE = frozenset({"multiple-roots"})

#: From this many joints (or transmissions) on, each check first tests whole sets.
_FEW = 16


def _path(kind: str, name: str, rest: str = "") -> str:
    return f"/robot/{kind}[@name={name!r}]{rest}"


def validate_robot(robot: Robot, source: str | None = None) -> list[Diagnostic]:
    """Reference and topology diagnostics of ``robot``, in a stable order.

    Each check first asks, in a few whole-set operations, whether it can find anything,
    and walks the elements one by one (in document order, as it reports) only then.
    """
    src = source if source is not None else (robot.source or "<robot>")
    out: list[Diagnostic] = []

    def add(code: str, line: int | None, path: str, message: str) -> None:
        out.append(Diagnostic(code, CODES[code].severity, message, src, line, path))

    links = robot.links
    joints = robot.joints
    if not links:
        add("no-links", robot.line, "/robot", "the robot has no <link> (expected at least one; "
            "urdfdom rejects it)")
    link_names = {lk.name for lk in links}
    # The whole-set tests cost more than they save on a small robot: it is walked.
    big = len(joints) >= _FEW
    joints_by_name: dict[str, Joint] = {}
    if big:
        joints_by_name = dict(zip([j.name for j in joints], joints, strict=True))
    if len(joints_by_name) != len(joints):  # small, or a name given twice: the first of each
        joints_by_name = {}
        for j in joints:
            joints_by_name.setdefault(j.name, j)
    mimics = [j for j in joints if j.mimic is not None]

    # Joint references and parents: one pass over the joints when whole-set tests say
    # that there is something to report.
    unknown_children: list[tuple[str, str]] = []  # (joint, the child link it names)
    if big:
        parents = [j.parent for j in joints]
        children = [j.child for j in joints]
        child_set = set(children)
        named = child_set.union(parents)
    if big and len(child_set) == len(children) and "" not in named \
            and named <= link_names and not any(map(eq, parents, children)):
        # The usual document: every joint joins two different links it defines, and no
        # link has two parent joints; none of the checks below can find anything.
        parent_link = dict(zip(children, parents, strict=True))  # child link -> its parent link
        has_parent: set[str] | dict[str, list[Joint]] = child_set
    else:
        parents_of: dict[str, list[Joint]] = {}
        parent_link = {}  # child link -> its first parent link, both defined
        for j in joints:
            parent, child = j.parent, j.child
            if parent in link_names and child in link_names:
                if child != parent and child not in parent_link:
                    parent_link[child] = parent
            elif (parent and parent not in link_names) or (child and child not in link_names):
                for role, target in (("parent", parent), ("child", child)):
                    if target and target not in link_names:
                        if role == "child":
                            unknown_children.append((j.name, target))
                        add("unknown-link", j.line, _path("joint", j.name, f"/{role}/@link"),
                            f"joint {j.name!r} names {role} link {target!r}, which this "
                            "document does not define (expected a <link> of that name; a "
                            f"fragment of a larger robot?){did_you_mean(target, link_names)}")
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
                    f"link {child!r} is the child of {len(js)} joints ({names}); urdfdom "
                    "keeps the last by name (expected one parent joint per link)")
        has_parent = parents_of

    # Roots.
    if links and (len(link_names) != len(links)
                  or len(link_names.difference(has_parent)) != 1):  # (one: nothing to say)
        roots = [lk for lk in links if lk.name not in has_parent]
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
    for lk in links if not big or not _reaches_roots(parent_link) else ():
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
    used = {vm.name for lk in links for v in lk.visuals if (vm := v.material) is not None} \
        if big else {None}
    for lk in links if None in used or not used <= material_names else ():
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
    transmissions = robot.transmissions
    if len(transmissions) >= _FEW:
        driven = {tj.name for t in transmissions for tj in t.joints}
        if joints_by_name.keys() >= driven:
            transmissions = ()  # each drives a joint of this document
    for t in transmissions:
        for tj in t.joints:
            if tj.name not in joints_by_name:
                add("transmission-joint", tj.line, _path("transmission", t.name, "/joint"),
                    f"transmission {t.name!r} drives joint {tj.name!r}, which this document "
                    "does not define (expected a joint of that name)"
                    + did_you_mean(tj.name, joints_by_name))
    for extra in robot.extras:
        el = extra._el
        if (el.tag if el is not None else extra.tag) == "gazebo":
            ref = el.get("reference") if el is not None else extra.get("reference")
            if ref is not None and ref not in link_names and ref not in joints_by_name:
                add("gazebo-reference", extra.line,
                    f"/robot/gazebo[@reference={ref!r}]",
                    f"<gazebo reference={ref!r}> names neither a link nor a joint (expected "
                    "the name of one)" + did_you_mean(ref, _chain(link_names, joints_by_name)))
    if out:
        out.sort(key=lambda d: d.code in CASCADE)  # stable: causes first, in document order
    return out


def _reaches_roots(up: dict[str, str]) -> bool:
    """Whether walking up ``up`` (child link -> parent link) from every link ends at a
    link without a parent: True when the links form no cycle.  False says only that
    this quick test did not show it.

    Files list a parent joint before its children, mostly, so one pass in that order
    sees each link's parent already known to reach a root; a few more passes take what
    came before its parent, and anything left is for the walk from each link."""
    reached: set[str] = set()  # links whose walk up ends at a root
    add = reached.add
    pending = list(up.items())
    for _ in range(3):
        left = []
        for c, p in pending:
            if p in reached or p not in up:
                add(c)
            else:
                left.append((c, p))
        if not left:
            return True
        if len(left) == len(pending):
            return False  # no progress: a cycle (or what leads into one)
        pending = left
    return False
