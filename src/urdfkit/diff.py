"""Compare two robots: structural differences and a kinematic comparison.

[`diff`][urdfkit.diff.diff] lists what was added, removed or changed, element by element
(materials, links, joints and transmissions by name, kept top-level content by tag and
reference), down to the attribute, with element paths and the lines in both files; and
it compares the poses of the links both robots have over random configurations, which
is what matters after a `reroot` or `merge_fixed`: a rerooted robot is structurally
different but kinematically the same.  ``urdfkit diff A B`` prints both.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, is_dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from .errors import BAD_ARGUMENT, BadArgumentError
from .kinematics.forward import fk, neutral, random_configuration
from .model import Robot
from .model.joint_types import joint_spec

__all__ = ["Change", "RobotDiff", "diff", "summary"]

F64 = NDArray[np.float64]


@dataclass(slots=True, frozen=True, kw_only=True)
class Change:
    """One structural difference: ``kind`` is added, removed or changed; ``path`` the
    element path (``/robot/joint[@name='q4']/limit/@upper``); ``line_a`` and ``line_b``
    the lines of the element in each file (None when absent or unknown); ``before`` and
    ``after`` the values (None for a side that does not have it)."""

    kind: Literal["added", "removed", "changed"]
    path: str
    line_a: int | None = None
    line_b: int | None = None
    before: str | None = None
    after: str | None = None

    def describe(self, name_a: str = "A", name_b: str = "B") -> str:
        """One line, ``FILE:LINE: kind PATH: before -> after``."""
        where_a = f"{name_a}:{self.line_a}" if self.line_a is not None else name_a
        where_b = f"{name_b}:{self.line_b}" if self.line_b is not None else name_b
        if self.kind == "added":
            return f"{where_b}: added {self.path}"
        if self.kind == "removed":
            return f"{where_a}: removed {self.path}"
        return f"{where_a} -> {where_b}: changed {self.path}: {self.before} -> {self.after}"


@dataclass(slots=True, frozen=True, kw_only=True)
class RobotDiff:
    """What [`diff`][urdfkit.diff.diff] found.

    Attributes:
        changes: The structural differences, in document order of A then B.
        shared_links: Links both robots have.
        n_configurations: How many configurations the poses were compared at.
        max_position: Largest position difference of a shared link (m), with B's poses
            expressed relative to A's root link when B has it.
        max_rotation: Largest rotation difference of a shared link (rad).
        worst_link: The shared link with the largest difference (None when none).
        tol: The tolerance of numbers and poses.
    """

    changes: tuple[Change, ...]
    shared_links: tuple[str, ...]
    n_configurations: int
    max_position: float
    max_rotation: float
    worst_link: str | None
    tol: float

    @property
    def kinematically_equal(self) -> bool:
        """Whether every shared link has the same pose, within ``tol``."""
        return self.max_position <= self.tol and self.max_rotation <= self.tol

    @property
    def equal(self) -> bool:
        """No structural difference beyond ``tol`` and the same poses."""
        return not self.changes and self.kinematically_equal


# -- structure ---------------------------------------------------------------------------

def _fmt(v: object) -> str:
    if isinstance(v, float):
        return repr(v)
    if hasattr(v, "value") and not is_dataclass(v):  # an enum
        return str(v.value)
    if is_dataclass(v):
        return type(v).__name__
    return repr(v) if not isinstance(v, str) else v


def _same(a: object, b: object, tol: float) -> bool:
    if a == b:
        return True
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) \
            and not isinstance(a, bool) and not isinstance(b, bool):
        return math.isclose(float(a), float(b), rel_tol=0.0, abs_tol=tol)
    if isinstance(a, tuple) and isinstance(b, tuple) and len(a) == len(b) and all(
            isinstance(x, (int, float)) for x in (*a, *b)):
        return all(_same(x, y, tol) for x, y in zip(a, b, strict=True))
    return False


def _line(obj: object, default: int | None) -> int | None:
    line = getattr(obj, "line", None)
    return line if isinstance(line, int) else default


class _Walker:
    def __init__(self, tol: float) -> None:
        self.tol = tol
        self.out: list[Change] = []

    def element(self, path: str, a: object, b: object, la: int | None, lb: int | None) -> None:
        """Differences between two versions of one element (dataclasses compared field by
        field, tuples entry by entry)."""
        if a is b or _same(a, b, self.tol):
            return
        la, lb = _line(a, la), _line(b, lb)
        if a is None or b is None:
            if a is None:
                self.out.append(Change(kind="added", path=path, line_b=lb, after=_fmt(b)))
            else:
                self.out.append(Change(kind="removed", path=path, line_a=la, before=_fmt(a)))
            return
        if is_dataclass(a) and type(a) is type(b):
            for f in fields(a):
                if not f.compare or f.name in ("line", "layout"):
                    continue
                va, vb = getattr(a, f.name), getattr(b, f.name)
                if isinstance(va, tuple) and isinstance(vb, tuple) and (
                        any(is_dataclass(x) for x in (*va, *vb))):
                    self.entries(f"{path}/{f.name}", va, vb, la, lb)
                elif is_dataclass(va) or is_dataclass(vb):
                    self.element(f"{path}/{f.name}", va, vb, la, lb)
                elif not _same(va, vb, self.tol):
                    self.out.append(Change(kind="changed", path=f"{path}/@{f.name}", line_a=la,
                                           line_b=lb, before=_fmt(va), after=_fmt(vb)))
            return
        self.out.append(Change(kind="changed", path=path, line_a=la, line_b=lb,
                               before=_fmt(a), after=_fmt(b)))

    def entries(self, path: str, a: tuple[Any, ...], b: tuple[Any, ...], la: int | None,
                lb: int | None) -> None:
        for k in range(max(len(a), len(b))):
            self.element(f"{path}[{k + 1}]", a[k] if k < len(a) else None,
                         b[k] if k < len(b) else None, la, lb)

    def named(self, kind: str, a: tuple[Any, ...], b: tuple[Any, ...]) -> None:
        """Elements matched by name (the first of a name; later duplicates by position)."""
        ka, kb = _keyed(a), _keyed(b)
        for key, x in ka.items():
            path = f"/robot/{kind}[@name={key[0]!r}]" + (f"[{key[1] + 1}]" if key[1] else "")
            if key not in kb:
                self.out.append(Change(kind="removed", path=path, line_a=_line(x, None)))
            else:
                self.element(path, x, kb[key], None, None)
        for key, y in kb.items():
            if key not in ka:
                path = f"/robot/{kind}[@name={key[0]!r}]" + (f"[{key[1] + 1}]" if key[1] else "")
                self.out.append(Change(kind="added", path=path, line_b=_line(y, None)))


def _keyed(items: tuple[Any, ...]) -> dict[tuple[str, int], Any]:
    out: dict[tuple[str, int], Any] = {}
    count: dict[str, int] = {}
    for x in items:
        name = str(getattr(x, "name", None))
        k = count.get(name, 0)
        count[name] = k + 1
        out[(name, k)] = x
    return out


def _raw_key(x: Any) -> str:
    tag = x.tag
    for attr in ("reference", "name"):
        value = x.get(attr)
        if value is not None:
            return f"{tag}[@{attr}={value!r}]"
    return str(tag)


def _extras(w: _Walker, a: Robot, b: Robot) -> None:
    ka: dict[tuple[str, int], Any] = {}
    kb: dict[tuple[str, int], Any] = {}
    for items, keyed in ((a.extras, ka), (b.extras, kb)):
        count: dict[str, int] = {}
        for x in items:
            if x.tag in ("!comment", "!text"):
                continue  # comments and stray text are no structure
            tag = _raw_key(x)
            k = count.get(tag, 0)
            count[tag] = k + 1
            keyed[(tag, k)] = x
    for key, x in ka.items():
        path = f"/robot/{key[0]}" + (f"[{key[1] + 1}]" if key[1] else "")
        if key not in kb:
            w.out.append(Change(kind="removed", path=path, line_a=x.line))
        elif kb[key] != x:
            w.out.append(Change(kind="changed", path=path, line_a=x.line, line_b=kb[key].line,
                                before="(content)", after="(content)"))
    for key, y in kb.items():
        if key not in ka:
            path = f"/robot/{key[0]}" + (f"[{key[1] + 1}]" if key[1] else "")
            w.out.append(Change(kind="added", path=path, line_b=y.line))


def _structure(a: Robot, b: Robot, tol: float) -> list[Change]:
    w = _Walker(tol)
    for field in ("name", "version"):
        va, vb = getattr(a, field), getattr(b, field)
        if va != vb:
            w.out.append(Change(kind="changed", path=f"/robot/@{field}", line_a=a.line,
                                line_b=b.line, before=_fmt(va), after=_fmt(vb)))
    w.named("material", a.materials, b.materials)
    w.named("link", a.links, b.links)
    w.named("joint", a.joints, b.joints)
    w.named("transmission", a.transmissions, b.transmissions)
    _extras(w, a, b)
    return w.out


# -- kinematics ------------------------------------------------------------------------------

def _configurations(robot: Robot, n: int, seed: int) -> F64:
    tree = robot.tree()
    try:
        q: F64 = random_configuration(tree, n, rng=seed)
        return q
    except ValueError:  # limits numpy cannot sample (lower > upper): around neutral instead
        g = np.random.default_rng(seed)
        q = neutral(tree) + g.uniform(-1.0, 1.0, (n, tree.dof))
        for j, jt in enumerate(tree.joint_types):
            spec = joint_spec(jt)
            if spec.quaternion is not None and tree.q_index[j] >= 0:
                s = int(tree.q_index[j]) + spec.quaternion
                q[:, s:s + 4] = spec.random_quaternions(g, (n,))
        return q


def _mapped(a: Robot, b: Robot, qa: F64) -> F64:
    """B's configurations with the values A's configurations give joints of the same
    name (and of the same size); B's other joints neutral."""
    ta, tb = a.tree(), b.tree()
    qb: F64 = np.broadcast_to(neutral(tb), (len(qa), tb.dof)).copy()
    for name in tb.joint_order:
        if name in ta.joint_order:
            sa, sb = ta.q_slice(name), tb.q_slice(name)
            if sa.stop - sa.start == sb.stop - sb.start:
                qb[:, sb] = qa[:, sa]
    return qb


def _rotation_angle(Ra: F64, Rb: F64) -> F64:
    """Angles (rad) of the rotations Ra^T Rb, accurate for small angles too."""
    D = np.swapaxes(Ra, -1, -2) @ Rb
    skew = np.stack([D[..., 2, 1] - D[..., 1, 2], D[..., 0, 2] - D[..., 2, 0],
                     D[..., 1, 0] - D[..., 0, 1]], axis=-1)
    s = 0.5 * np.linalg.norm(skew, axis=-1)
    c = 0.5 * (np.trace(D, axis1=-2, axis2=-1) - 1.0)
    out: F64 = np.arctan2(s, c)
    return out


def diff(a: Robot, b: Robot, *, n: int = 200, seed: int = 0, tol: float = 1e-9) -> RobotDiff:
    """Structural and kinematic differences of two robots.

    Args:
        a: The first robot (its configurations and root frame are the reference).
        b: The second robot.
        n: How many random configurations (A's, within its limits) to compare poses at;
            joints of B take the value of A's joint of the same name.
        seed: The random seed.
        tol: Numbers within ``tol`` count as equal (metres, radians, ...); so do poses.

    The poses of the links both have are compared in A's root frame: when B has A's root
    link, B's poses are taken relative to it, so a rerooted robot compares equal.
    """
    if not isinstance(n, int) or n < 1:
        raise BadArgumentError(f"diff: n must be a positive integer, got {n!r}", code=BAD_ARGUMENT)
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol >= 0):
        raise BadArgumentError(f"diff: tol must be a finite number >= 0, got {tol!r}",
                               code=BAD_ARGUMENT)
    changes = _structure(a, b, tol)
    ta, tb = a.tree(), b.tree()
    shared = tuple(x for x in ta.link_names if x in set(tb.link_names))
    worst: str | None = None
    max_p = max_r = 0.0
    if shared:
        qa = _configurations(a, n, seed)
        qb = _mapped(a, b, qa)
        Xa = fk(ta, qa)
        Xb = fk(tb, qb)
        ia = [ta.link_index(x) for x in shared]
        ib = [tb.link_index(x) for x in shared]
        A, B = Xa[:, ia], Xb[:, ib]
        if ta.root in set(tb.link_names):
            base = Xb[:, tb.link_index(ta.root)]
            Ra, pa = base[..., :3, :3], base[..., :3, 3]
            Rt = np.swapaxes(Ra, -1, -2)
            B = B.copy()
            B[..., :3, :3] = Rt[:, None] @ B[..., :3, :3]
            B[..., :3, 3] = np.einsum("nij,nkj->nki", Rt, B[..., :3, 3] - pa[:, None])
        dp = np.linalg.norm(A[..., :3, 3] - B[..., :3, 3], axis=-1).max(axis=0)
        dr = _rotation_angle(A[..., :3, :3], B[..., :3, :3]).max(axis=0)
        k = int(np.argmax(np.maximum(dp, dr)))
        max_p, max_r = float(dp.max()), float(dr.max())
        worst = shared[k] if max(max_p, max_r) > 0 else None
    return RobotDiff(changes=tuple(changes), shared_links=shared, n_configurations=n,
                     max_position=max_p, max_rotation=max_r, worst_link=worst, tol=float(tol))


def summary(d: RobotDiff, name_a: str = "A", name_b: str = "B") -> Mapping[str, Any]:
    """The diff as plain data (what ``urdfkit diff --json`` prints)."""
    return {
        "equal": d.equal,
        "kinematically_equal": d.kinematically_equal,
        "changes": [{"kind": c.kind, "path": c.path, "line_a": c.line_a, "line_b": c.line_b,
                     "before": c.before, "after": c.after} for c in d.changes],
        "shared_links": len(d.shared_links),
        "configurations": d.n_configurations,
        "max_position": d.max_position,
        "max_rotation": d.max_rotation,
        "worst_link": d.worst_link,
        "tol": d.tol,
        "a": name_a,
        "b": name_b,
    }
