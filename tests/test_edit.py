"""The editing algebra (urdfkit.edit), proven by forward kinematics on the test corpus.

Each operation must keep, at random configurations, the world pose of every surviving
link, visual, collision and inertial frame (for reroot: relative to the new root; for
scale: with translations scaled), the total mass and the composite inertia about the
world origin, to 1e-12.  Poses of links come from urdfkit's FK; the frames of visuals,
collisions and inertials on them, and the mass and inertia sums, are computed here from
the model's numbers with a rotation formula of this file (R = Rz(y) Ry(p) Rx(r), or the
quaternion's), independent of urdfkit's own origin code.

The corpus: every example-robot-data URDF, the quirk files that form a tree, the examples.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import urdfkit
from conftest import DATA, EXAMPLES, erd_file, erd_urdfs, load_quiet, loads_quiet
from urdfkit import Joint, Link, Origin, Robot, UnknownNameError, URDFError
from urdfkit.errors import BadArgumentError

TOL = 1e-12
N = 200


def _corpus() -> list[Path]:
    files = list(erd_urdfs()) + sorted((DATA / "quirks").glob("*.urdf")) \
        + sorted(EXAMPLES.glob("*.urdf"))
    out = []
    for p in files:
        try:
            r = load_quiet(p)
            r.tree()
        except URDFError:
            continue  # does not load or is no tree: nothing to preserve
        if r.links:
            out.append(p)
    return out


CORPUS = _corpus()
IDS = [f"{p.parent.name}/{p.name}" for p in CORPUS]
_ROBOTS: dict[Path, Robot] = {}


def robot_of(p: Path) -> Robot:
    if p not in _ROBOTS:
        _ROBOTS[p] = load_quiet(p)
    return _ROBOTS[p]


# -- an independent reading of the model's frames and masses ------------------------------

def rot(origin: Origin) -> np.ndarray:
    if origin.quat_xyzw is not None:
        x, y, z, w = origin.quat_xyzw
        n = math.sqrt(x * x + y * y + z * z + w * w)
        if n == 0.0:
            return np.eye(3)
        x, y, z, w = x / n, y / n, z / n, w / n
        return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    r, p, y = origin.rpy
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def mat(origin: Origin) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rot(origin)
    T[:3, 3] = origin.xyz
    return T


_LOCALS: dict[int, tuple[Robot, list[tuple[Any, ...]], np.ndarray, np.ndarray]] = {}


def _locals(robot: Robot) -> tuple[list[tuple[Any, ...]], np.ndarray, np.ndarray]:
    """Every frame's key, its link's index in the FK output and its pose in the link."""
    hit = _LOCALS.get(id(robot))
    if hit is not None and hit[0] is robot:
        return hit[1], hit[2], hit[3]
    tree = robot.tree()
    keys: list[tuple[Any, ...]] = []
    idx: list[int] = []
    local: list[np.ndarray] = []
    for lk in robot.links:
        i = tree.link_index(lk.name)
        keys.append(("link", lk.name))
        idx.append(i)
        local.append(np.eye(4))
        for kind, items in (("visual", lk.visuals), ("collision", lk.collisions)):
            for k, v in enumerate(items):
                keys.append((kind, lk.name, k))
                idx.append(i)
                local.append(mat(v.origin))
        if lk.inertial is not None:
            keys.append(("inertial", lk.name))
            idx.append(i)
            local.append(mat(lk.inertial.origin))
    out = (keys, np.array(idx, dtype=int), np.array(local).reshape(-1, 4, 4))
    _LOCALS[id(robot)] = (robot, *out)
    return out


class Frames:
    """Every link, visual, collision and inertial frame of a robot at configurations q:
    ``array`` (N, K, 4, 4) and ``index`` {key: k}, keys like ("visual", link, k)."""

    def __init__(self, robot: Robot, q: np.ndarray, base: np.ndarray | None = None) -> None:
        keys, idx, local = _locals(robot)
        X = robot.fk(q)
        F = X[:, idx] @ local
        if base is not None:
            F = base[:, None] @ F
        self.robot = robot
        self.array = F
        self.keys = keys
        self.index = {key: k for k, key in enumerate(keys)}

    def __getitem__(self, key: tuple[Any, ...]) -> np.ndarray:
        return self.array[:, self.index[key]]

    def take(self, keys: list[tuple[Any, ...]]) -> np.ndarray:
        return self.array[:, [self.index[k] for k in keys]]

    def mass_and_inertia(self) -> tuple[float, np.ndarray]:
        """Total mass (kg) and composite inertia about the world origin (kg m^2, (N,3,3)):
        the sum over links of R I R^T + m (|c|^2 E - c c^T)."""
        parts = [(self.index[("inertial", lk.name)], lk.inertial) for lk in self.robot.links
                 if lk.inertial is not None]
        N = self.array.shape[0]
        if not parts:
            return 0.0, np.zeros((N, 3, 3))
        F = self.array[:, [k for k, _ in parts]]
        m = np.array([i.mass for _, i in parts])
        inertia = np.array([[[i.inertia.ixx, i.inertia.ixy, i.inertia.ixz],
                       [i.inertia.ixy, i.inertia.iyy, i.inertia.iyz],
                       [i.inertia.ixz, i.inertia.iyz, i.inertia.izz]] for _, i in parts])
        R, c = F[..., :3, :3], F[..., :3, 3]
        rot_part = np.einsum("nkij,kjl,nkml->nim", R, inertia, R)
        cc = np.einsum("nki,nki->nk", c, c)
        shift = np.einsum("k,nk->n", m, cc)[:, None, None] * np.eye(3) \
            - np.einsum("k,nki,nkj->nij", m, c, c)
        return float(m.sum()), rot_part + shift


def close(a: np.ndarray, b: np.ndarray, tol: float = TOL) -> float:
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    assert err <= tol, err
    return err


def assert_mass_inertia(m0: float, I0: np.ndarray, m1: float, I1: np.ndarray) -> None:
    assert abs(m1 - m0) <= TOL * max(1.0, abs(m0)), (m0, m1)
    scale = float(np.max(np.abs(I0))) if I0.size else 0.0
    assert float(np.max(np.abs(I1 - I0))) <= TOL * max(scale, 1.0), (
        float(np.max(np.abs(I1 - I0))), scale)


def assert_shared(old: Robot, new: Robot) -> None:
    """Every link, joint, material and kept top-level node of ``new`` that equals the one of
    the same name in ``old`` is that very object (what makes an edit a small diff)."""
    for kind in ("links", "joints", "materials", "transmissions"):
        mine = {x.name: x for x in getattr(old, kind)}
        for x in getattr(new, kind):
            y = mine.get(x.name)
            if y is not None and y == x:
                assert x is y, (kind, x.name)
    if len(new.extras) == len(old.extras):
        for x, y in zip(new.extras, old.extras, strict=True):
            assert x is y or x != y, x


def configurations(robot: Robot, n: int = N, seed: int = 7) -> np.ndarray:
    """Random configurations, angles and lengths uniform in [-pi, pi] (limits do not
    matter to the proofs), floating joints' quaternions normalized."""
    tree = robot.tree()
    g = np.random.default_rng(seed)
    q = g.uniform(-math.pi, math.pi, (n, tree.dof))
    for name in tree.joint_order:
        if robot.joint(name).type.value == "floating":
            s = tree.q_slice(name).start + 3
            q[:, s:s + 4] /= np.linalg.norm(q[:, s:s + 4], axis=-1, keepdims=True)
    return q


def by_name(robot: Robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """The value of every moving joint by name: the configuration's, and for a mimic
    joint multiplier * leader + offset (a fixed leader counts 0), so that a part cut
    off its leader can be given the value it had."""
    tree = robot.tree()
    own = {name: q[..., tree.q_slice(name)] for name in tree.joint_order}
    out = dict(own)

    def value(name: str, depth: int = 0) -> np.ndarray:
        if name in out:
            return out[name]
        j = robot.joint(name)
        if j.type.value == "fixed" or depth > len(robot.joints):
            return np.zeros(q.shape[:-1] + (1,))
        m = j.mimic
        assert m is not None
        return m.factor * value(m.joint, depth + 1) + m.shift

    for j in robot.joints:
        if j.mimic is not None and j.type.value != "fixed" and robot.has_joint(j.mimic.joint):
            out[j.name] = value(j.name)
    return out


def q_for(robot: Robot, values: dict[str, np.ndarray], n: int) -> np.ndarray:
    tree = robot.tree()
    q = np.zeros((n, tree.dof))
    for name in tree.joint_order:
        q[:, tree.q_slice(name)] = values[name]
    return q


# -- the proofs on the corpus -----------------------------------------------------------

#: Prove every link of every robot (slow); by default reroot proves its poses on every
#: link of robots with up to SMALL links and on a spread of SAMPLE links (the deepest
#: leaf included) of the larger ones; every link is still rerooted.
FULL = bool(os.environ.get("URDFKIT_EDIT_FULL"))
SMALL, SAMPLE = 12, 4


def is_tree(robot: Robot) -> bool:
    """One root, one parent joint per link, joints between defined links, unique names."""
    names = robot.link_names
    children = [j.child for j in robot.joints]
    if len(set(names)) != len(names) or len(set(robot.joint_names)) != len(robot.joint_names):
        return False
    if len(set(children)) != len(children) or not set(children) | {
            j.parent for j in robot.joints} <= set(names):
        return False
    roots = [n for n in names if n not in children]
    if len(roots) != 1:
        return False
    kids: dict[str, list[str]] = {}
    for j in robot.joints:
        kids.setdefault(j.parent, []).append(j.child)
    seen = [roots[0]]
    for n in seen:
        seen += kids.get(n, [])
    return len(seen) == len(names)


def _reroot_proof(robot: Robot, before: Frames, q: np.ndarray, new_root: str,
                  prove: bool) -> None:
    try:
        moved = robot.reroot(new_root)
    except URDFError as err:
        # The refusals: a robot that is no tree, a planar or floating joint on the path;
        # each located.
        assert err.diagnostic is not None, err
        if err.code == "edit-not-tree":
            assert not is_tree(robot), err
            return
        assert err.code == "reroot-joint", err
        assert err.diagnostic.line is not None
        tree = robot.tree()
        path = {robot.joint(tree.parent_joint(n)).type.value
                for n in (*tree.ancestors(new_root), new_root) if tree.parent_joint(n)}
        assert path & {"planar", "floating"}, path
        return
    assert moved.root == new_root
    assert moved.joint_order == robot.joint_order  # the same configuration vector
    if not prove:
        return
    assert_shared(robot, moved)
    base = np.linalg.inv(before[("link", new_root)])
    after = Frames(moved, q)
    close(after.take(before.keys), base[:, None] @ before.array)
    m0, I0 = Frames(robot, q, base=base).mass_and_inertia()
    assert_mass_inertia(m0, I0, *after.mass_and_inertia())


@pytest.mark.parametrize("path", CORPUS, ids=IDS)
def test_reroot_every_link_keeps_relative_poses_mass_and_inertia(path: Path) -> None:
    robot = robot_of(path)
    names = robot.link_names
    tree = robot.tree()
    deepest = max(names, key=lambda n: len(tree.ancestors(n)))
    step = max(1, len(names) // SAMPLE)
    proved = set(names) if FULL or len(names) <= SMALL else set(names[::step]) | {deepest}
    q = configurations(robot, 4)
    before = Frames(robot, q)
    for name in names:
        _reroot_proof(robot, before, q, name, name in proved and name != deepest)
    q = configurations(robot)  # 200 configurations for the longest reversed path
    before = Frames(robot, q)
    _reroot_proof(robot, before, q, deepest, True)
    # keep_axes: the reversed joints' values change sign, the poses do not
    try:
        mirrored = robot.reroot(deepest, keep_axes=True)
    except URDFError as err:
        assert err.code in ("reroot-joint", "edit-not-tree"), err
        return
    path = {tree.parent_joint(n) for n in (*tree.ancestors(deepest), deepest)} - {None}
    qm = q.copy()
    for name in tree.joint_order:
        if name in path:
            qm[:, tree.q_slice(name)] *= -1.0
    base = np.linalg.inv(before[("link", deepest)])
    close(Frames(mirrored, qm).take(before.keys), base[:, None] @ before.array)


def _surviving_parent(robot: Robot, link: str, keep: set[str]) -> str:
    """Where ``link`` goes under merge_fixed: up through fixed joints to the first link
    that is the root, kept, or below a moving joint."""
    parent_joint = {j.child: j for j in robot.joints}
    cur = link
    while cur in parent_joint and parent_joint[cur].type.value == "fixed" and cur not in keep:
        cur = parent_joint[cur].parent
    return cur


@pytest.mark.parametrize("path", CORPUS, ids=IDS)
def test_merge_fixed_keeps_every_frame_mass_and_inertia(path: Path) -> None:
    robot = robot_of(path)
    try:
        merged = robot.merge_fixed()
    except URDFError as err:
        assert err.code == "edit-not-tree" and err.diagnostic is not None, err
        assert not is_tree(robot)
        return
    q = configurations(robot)
    mimicked = {j.mimic.joint for j in robot.joints if j.mimic is not None} | {
        tj.name for t in robot.transmissions for tj in t.joints}
    keep = {j.child for j in robot.joints if j.name in mimicked}
    home = {lk.name: _surviving_parent(robot, lk.name, keep) for lk in robot.links}
    assert set(merged.link_names) == set(home.values())
    assert_shared(robot, merged)
    assert all(j.type.value != "fixed" or j.name in mimicked for j in merged.joints)
    assert merged.joint_order == robot.joint_order
    before, after = Frames(robot, q), Frames(merged, q)
    links = [("link", n) for n in merged.link_names]
    close(after.take(links), before.take(links))
    for kind in ("visual", "collision"):
        # each original visual/collision is found, with its geometry, at its world pose
        pool = {k: getattr(merged.link(k[1]), kind + "s")[k[2]].geometry
                for k in after.keys if k[0] == kind}
        for key in before.keys:
            if key[0] != kind:
                continue
            T = before[key]
            geom = getattr(robot.link(key[1]), kind + "s")[key[2]].geometry
            cands = [k for k, g in pool.items() if k[1] == home[key[1]] and g == geom]
            best = min(cands, key=lambda k: float(np.max(np.abs(after[k] - T))))
            close(after[best], T)
            del pool[best]
        assert not pool  # nothing invented
    receivers = {home[lk.name] for lk in robot.links
                 if home[lk.name] != lk.name and lk.inertial is not None}
    for name in merged.link_names:
        if name not in receivers and robot.link(name).inertial is not None:
            close(after[("inertial", name)], before[("inertial", name)])
    assert_mass_inertia(*before.mass_and_inertia(), *after.mass_and_inertia())


# translation coordinates of each joint type in q (the rest are angles or quaternions)
_METRES = {"prismatic": [0], "planar": [0, 1], "floating": [0, 1, 2]}


@pytest.mark.parametrize("path", CORPUS, ids=IDS)
def test_scale_scales_translations_masses_and_inertias(path: Path) -> None:
    robot = robot_of(path)
    f = 2.5
    big = robot.scale(f, masses=True)
    q = configurations(robot)
    qs = q.copy()
    tree = robot.tree()
    for name in tree.joint_order:
        start = tree.q_slice(name).start
        for k in _METRES.get(robot.joint(name).type.value, []):
            qs[:, start + k] *= f
    before, after = Frames(robot, q), Frames(big, qs)
    A = after.take(before.keys)
    close(A[..., :3, :3], before.array[..., :3, :3])
    close(A[..., :3, 3], f * before.array[..., :3, 3], TOL * f)
    m0, I0 = before.mass_and_inertia()
    assert_mass_inertia(m0 * f ** 3, I0 * f ** 5, *after.mass_and_inertia())
    for lk, lb in zip(robot.links, big.links, strict=True):
        for v, w in zip(lk.visuals + lk.collisions, lb.visuals + lb.collisions, strict=True):
            g, h = v.geometry, w.geometry
            if isinstance(g, urdfkit.Mesh):
                assert h.scale == tuple(f * s for s in (g.scale or (1.0, 1.0, 1.0)))
            elif isinstance(g, urdfkit.Box):
                assert h.size == tuple(f * s for s in g.size)
            elif isinstance(g, (urdfkit.Sphere, urdfkit.Cylinder, urdfkit.Capsule)):
                assert h.radius == f * g.radius


def _renamed_key(key: tuple[Any, ...], p: str) -> tuple[Any, ...]:
    return (key[0], p + key[1], *key[2:])


@pytest.mark.parametrize("path", CORPUS, ids=IDS)
def test_prefix_subtree_remove_attach_keep_poses(path: Path) -> None:
    robot = robot_of(path)
    q = configurations(robot, 50)
    before = Frames(robot, q)
    # prefix: the same frames under the new names, the same configuration vector
    pre = robot.prefix("left_")
    assert pre.joint_order == tuple("left_" + n for n in robot.joint_order)
    close(Frames(pre, q).take([_renamed_key(k, "left_") for k in before.keys]), before.array)
    try:
        robot.subtree(robot.root or "")
    except URDFError as err:
        assert err.code == "edit-not-tree" and not is_tree(robot), err
        return
    tree = robot.tree()
    m_all, I_all = before.mass_and_inertia()
    kids = tree.child_links(tree.root)
    if kids:
        # subtree at the root's first child: poses relative to it; remove_subtree: the
        # rest, unchanged; the two parts' masses and inertias add up to the whole
        top = kids[0]
        sub = robot.subtree(top)
        assert sub.root == top and set(sub.link_names) == set(tree.subtree(top))
        assert_shared(robot, sub)
        qs = q_for(sub, by_name(robot, q), len(q))
        T0 = before[("link", top)]
        after = Frames(sub, qs)
        close(after.array, np.linalg.inv(T0)[:, None] @ before.take(after.keys))
        rest = robot.remove_subtree(top)
        assert set(rest.link_names) == set(robot.link_names) - set(tree.subtree(top))
        assert_shared(robot, rest)
        qr = q_for(rest, by_name(robot, q), len(q))
        left = Frames(rest, qr)
        close(left.array, before.take(left.keys))
        m_sub, I_sub = Frames(sub, qs, base=T0).mass_and_inertia()
        m_rest, I_rest = left.mass_and_inertia()
        assert_mass_inertia(m_all, I_all, m_rest + m_sub, I_rest + I_sub)
    # attach a copy of itself under a prefix at its last link, 0.1 m out along z
    at = robot.link_names[-1]
    if not at or not robot.root:
        with pytest.raises(BadArgumentError, match="must not be empty"):
            robot.attach(robot, at, prefix="tool_")
        return
    pose = np.eye(4)
    pose[:3, 3] = (0.0, 0.0, 0.1)
    both = robot.attach(robot, at, origin=pose, prefix="tool_")
    assert_shared(robot, both)
    assert both.joint(f"{at}_to_tool_{robot.root}").type.value == "fixed"
    values = by_name(robot, q)
    values.update({"tool_" + k: v for k, v in by_name(robot, q[::-1]).items()})
    qb = q_for(both, values, len(q))
    after = Frames(both, qb)
    close(after.take(before.keys), before.array)
    mount = before[("link", at)] @ pose
    second = Frames(robot, q[::-1], base=mount)
    close(after.take([_renamed_key(k, "tool_") for k in before.keys]), second.array)
    assert_mass_inertia(m_all + second.mass_and_inertia()[0],
                        I_all + second.mass_and_inertia()[1], *after.mass_and_inertia())


# -- the unit behaviour of each operation --------------------------------------------------

ARM = """<?xml version="1.0"?>
<robot name="arm" xmlns:drake="http://drake.mit.edu">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base"><inertial><mass value="2"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.5"/><mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><box size="0.1 0.1 1"/></geometry><material name="red"/></visual>
    <drake:vendor value="1"/>
  </link>
  <link name="flange"><visual><origin xyz="0 0 0.02"/><geometry>
    <cylinder radius="0.05" length="0.04"/></geometry></visual></link>
  <link name="tool"><inertial><origin xyz="0 0 0.1"/><mass value="0.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0.1 0 0.3" rpy="0 0.2 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="wrist" type="fixed"><parent link="upper"/><child link="flange"/>
    <origin xyz="0 0 1" rpy="0.3 0 0"/></joint>
  <joint name="tool_joint" type="prismatic">
    <parent link="flange"/><child link="tool"/><origin xyz="0 0.1 0.05"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.2" effort="5" velocity="0.5"/>
    <mimic joint="shoulder" multiplier="0.1" offset="0.05"/>
  </joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="upper"><material>Gazebo/Red</material></gazebo>
  <gazebo reference="shoulder"><provideFeedback>true</provideFeedback></gazebo>
  <gazebo><plugin name="p" filename="libp.so"/></gazebo>
  <ros2_control name="hw" type="system"><joint name="shoulder"><command_interface name="effort"/>
    </joint></ros2_control>
</robot>
"""


@pytest.fixture()
def arm() -> Robot:
    return loads_quiet(ARM)


def test_operations_never_mutate_and_keep_untouched_objects(arm: Robot) -> None:
    text = arm.to_xml()
    out = arm.replace_joint("shoulder", limit=dataclasses.replace(arm.joint("shoulder").limit,
                                                                 upper=1.5))
    assert out.joint("shoulder").limit.upper == 1.5 and arm.joint("shoulder").limit.upper == 2
    assert arm.to_xml() == text
    # everything but the edited joint is the very same object
    assert all(a is b for a, b in zip(out.links, arm.links, strict=True))
    assert out.joints[1] is arm.joints[1] and out.joints[2] is arm.joints[2]
    assert out.extras == arm.extras and all(a is b for a, b in zip(out.extras, arm.extras,
                                                                   strict=True))
    assert out.joint("shoulder").origin is arm.joint("shoulder").origin
    rerooted = arm.reroot("tool")
    assert rerooted.link("upper") is arm.link("upper")
    merged = arm.merge_fixed()
    assert merged.link("base") is arm.link("base")
    assert merged.joint("shoulder") is arm.joint("shoulder")


def test_rename_updates_every_reference(arm: Robot) -> None:
    out = arm.rename("shoulder", "sh").rename("upper", "arm_link")
    assert out.joint("sh").child == "arm_link" and out.joint("wrist").parent == "arm_link"
    assert out.joint("tool_joint").mimic.joint == "sh"
    assert out.transmissions[0].joints[0].name == "sh"
    refs = [x.get("reference") for x in out.extras if x.tag == "gazebo"]
    assert refs == ["arm_link", "sh", None]
    ros2 = next(x for x in out.extras if x.tag == "ros2_control")
    assert ros2.element().find("joint").get("name") == "sh"
    # the reloaded text says the same, and the kinematics did not change
    back = loads_quiet(out.to_xml())
    q = configurations(arm, 20)
    close(back.fk(q, "tool"), arm.fk(q, "tool"))
    with pytest.raises(UnknownNameError, match="did you mean 'shoulder'"):
        arm.rename("shoulderr", "x")
    with pytest.raises(URDFError) as err:
        arm.rename("upper", "tool")
    assert err.value.code == "edit-name-clash"


def test_prefix_names_materials_transmissions_and_references(arm: Robot) -> None:
    out = arm.prefix("r_")
    assert out.link_names == tuple("r_" + n for n in arm.link_names)
    assert out.materials[0].name == "r_red"
    assert out.link("r_upper").visuals[0].material.name == "r_red"
    t = out.transmissions[0]
    assert (t.name, t.joints[0].name, t.actuators[0].name) == ("r_t1", "r_shoulder", "r_m1")
    assert [x.get("reference") for x in out.extras if x.tag == "gazebo"] == [
        "r_upper", "r_shoulder", None]
    assert not [d for d in urdfkit.check(out.to_xml()) if d.code in (
        "unknown-link", "mimic-missing", "transmission-joint", "gazebo-reference",
        "material-undefined")]


def test_attach_a_gripper_with_one_fixed_joint(arm: Robot) -> None:
    gripper = loads_quiet("""<robot name="g"><material name="red"><color rgba="1 0 0 1"/></material>
      <link name="palm"/><link name="finger"/>
      <joint name="slide" type="prismatic"><parent link="palm"/><child link="finger"/>
      <axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint></robot>""")
    out = arm.attach(gripper, "tool", origin=Origin(xyz=(0.0, 0.0, 0.2)))
    j = out.joint("tool_to_palm")
    assert (j.type.value, j.parent, j.child, j.origin.xyz) == ("fixed", "tool", "palm",
                                                               (0.0, 0.0, 0.2))
    assert [m.name for m in out.materials] == ["red"]  # the equal material is shared
    assert out.joint_order == ("shoulder", "slide")
    q = np.array([0.3, 0.01])
    # hand calculation: finger = tool . Tz(0.2) . Tx(0.01)
    T = arm.fk([0.3], "tool") @ np.array([[1, 0, 0, 0.01], [0, 1, 0, 0], [0, 0, 1, 0.2],
                                          [0, 0, 0, 1.0]])
    close(out.fk(q, "finger"), T)
    with pytest.raises(URDFError) as err:
        arm.attach(arm, "tool")
    assert err.value.code == "edit-name-clash" and "prefix" in str(err.value)
    other = loads_quiet('<robot name="g"><material name="red"><color rgba="0 1 0 1"/>'
                        '</material><link name="x"/></robot>')
    with pytest.raises(URDFError, match="materials"):
        arm.attach(other, "tool")


def test_add_link_and_remove_subtree(arm: Robot) -> None:
    cam = Link(name="camera")
    j = Joint(name="cam_joint", type=urdfkit.JointType("fixed"), parent="upper", child="camera",
              origin=Origin(xyz=(0.0, 0.05, 0.5)))
    out = arm.add_link(cam, j)
    assert out.links[-1] is cam and out.joints[-1] is j
    close(out.fk([0.4], "camera"), arm.fk([0.4], "upper") @ mat(j.origin))
    with pytest.raises(URDFError) as err:
        out.add_link(cam, j)
    assert err.value.code == "edit-name-clash"
    with pytest.raises(UnknownNameError):
        arm.add_link(cam, dataclasses.replace(j, parent="nowhere"))
    with pytest.raises(BadArgumentError):
        arm.add_link(cam, dataclasses.replace(j, child="other"))
    cut = arm.remove_subtree("upper")
    assert cut.link_names == ("base",) and cut.joints == ()
    assert cut.transmissions == ()  # it drove only the removed shoulder
    assert [x.get("reference") for x in cut.extras if x.tag == "gazebo"] == [None]
    assert next(x for x in cut.extras if x.tag == "ros2_control").element().find("joint") is None
    with pytest.raises(BadArgumentError, match="root"):
        arm.remove_subtree("base")


def test_replace_refuses_unknown_fields_and_renames(arm: Robot) -> None:
    with pytest.raises(BadArgumentError, match="no field 'uper'"):
        arm.replace_joint("shoulder", uper=1.0)
    with pytest.raises(UnknownNameError):
        arm.replace_link("uper", visuals=())
    out = arm.replace_joint("wrist", name="elbow", type="revolute", axis=(1.0, 0.0, 0.0),
                            limit=urdfkit.Limit(lower=-1, upper=1, effort=1, velocity=1))
    assert out.joint("elbow").type.value == "revolute" and out.joint_order == (
        "shoulder", "elbow")
    with pytest.raises(BadArgumentError, match="unknown joint type"):
        arm.replace_joint("wrist", type="hinge")
    light = arm.replace_link("tool", inertial=None)
    assert light.link("tool").inertial is None and light.link("base") is arm.link("base")


def test_reroot_by_hand_and_its_refusals(arm: Robot) -> None:
    out = arm.reroot("tool")
    # the prismatic joint turns into tool -> flange, same value; the fixed wrist reverses;
    # the shoulder's axis (0 1 0 in upper) passes through upper's origin? upper is at the
    # joint, so its frame is on the axis and the base's origin, 0.1 0 0.3 away, is not:
    # a frame link carries base.
    assert out.root == "tool"
    assert out.joint("tool_joint").parent == "tool" and out.joint("tool_joint").child == "flange"
    assert out.joint("tool_joint").limit == arm.joint("tool_joint").limit
    assert out.joint("tool_joint").mimic == arm.joint("tool_joint").mimic
    assert out.joint("shoulder").child == "shoulder_reversed"
    assert out.joint("shoulder_reversed_fixed").child == "base"
    q = configurations(arm, 30)
    before = Frames(arm, q)
    base = np.linalg.inv(before[("link", "tool")])
    close(Frames(out, q).take(before.keys), base[:, None] @ before.array)
    # rerooting back gives the original poses again
    back = out.reroot("base")
    close(Frames(back, q).take(before.keys), before.array)
    # keep_axes: the axes stay, the values change sign: limits mirrored, and the mimic
    # tool = 0.1 shoulder + 0.05 becomes -tool = 0.1 (-shoulder) + 0.05, offset -0.05
    mirrored = arm.reroot("tool", keep_axes=True)
    tj = mirrored.joint("tool_joint")
    assert (tj.limit.lower, tj.limit.upper) == (-0.2, 0.0)
    assert (tj.mimic.multiplier, tj.mimic.offset) == (0.1, -0.05)
    assert mirrored.joint("shoulder").limit.lower == -2.0
    assert mirrored.joint("shoulder").limit.upper == 1.0
    close(Frames(mirrored, -q).take(before.keys), base[:, None] @ before.array)
    floating = load_quiet(DATA / "quirks" / "joint_floating_planar.urdf")
    with pytest.raises(URDFError) as err:
        floating.reroot("slider")
    d = err.value.diagnostic
    assert err.value.code == "reroot-joint" and d is not None and d.line is not None
    assert "floating joint 'free'" in str(err.value) or "planar joint 'plane'" in str(err.value)
    two_roots = loads_quiet('<robot name="r"><link name="a"/><link name="b"/></robot>')
    with pytest.raises(URDFError) as err:
        two_roots.reroot("b")
    assert err.value.code == "edit-not-tree" and "2 root links" in str(err.value)


def test_merge_fixed_by_hand(arm: Robot) -> None:
    out = arm.merge_fixed()
    assert out.link_names == ("base", "upper", "tool")
    upper = out.link("upper")
    assert upper.visuals[0] is arm.link("upper").visuals[0]
    # flange's cylinder: Tz(1) Rx(0.3) then Tz(0.02): at z = 1 + 0.02 cos 0.3, y = -0.02 sin 0.3
    v = upper.visuals[1].origin
    assert v.xyz == pytest.approx((0.0, -0.02 * math.sin(0.3), 1 + 0.02 * math.cos(0.3)),
                                  abs=1e-15)
    assert v.rpy == pytest.approx((0.3, 0.0, 0.0), abs=1e-15)
    # the vendor tag stays; the prismatic joint now hangs from upper with the composed origin
    assert upper.extras == arm.link("upper").extras
    tj = out.joint("tool_joint")
    assert tj.parent == "upper"
    close(mat(tj.origin), mat(arm.joint("wrist").origin) @ mat(arm.joint("tool_joint").origin))
    kept = arm.merge_fixed(keep=("flange",))
    assert kept is arm or kept.link_names == arm.link_names
    with pytest.raises(UnknownNameError):
        arm.merge_fixed(keep=("flang",))


def test_merge_fixed_lumps_inertia_by_the_parallel_axis_theorem() -> None:
    # Two 1 kg point-like bodies 1 m apart on x (each with I = diag(0.1)): lumped, the
    # centre of mass is at x = 0.5 and Iyy = Izz = 2 * (0.1 + 1 * 0.5**2) = 0.7, Ixx = 0.2.
    r = loads_quiet("""<robot name="r">
      <link name="a"><inertial><mass value="1"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
      <link name="b"><inertial><mass value="1"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
        <origin xyz="1 0 0" rpy="0 0 1"/></joint>
    </robot>""")
    i = r.merge_fixed().link("a").inertial
    assert i.mass == 2.0 and i.origin.xyz == pytest.approx((0.5, 0, 0), abs=1e-15)
    m = i.inertia
    assert (m.ixx, m.iyy, m.izz) == pytest.approx((0.2, 0.7, 0.7), abs=1e-15)
    assert (m.ixy, m.ixz, m.iyz) == pytest.approx((0, 0, 0), abs=1e-15)


def test_scale_by_hand_and_refusals(arm: Robot) -> None:
    big = arm.scale(2.0, masses=True)
    assert big.joint("shoulder").origin.xyz == (0.2, 0.0, 0.6)
    assert big.joint("shoulder").limit == arm.joint("shoulder").limit  # angles stay
    lim = big.joint("tool_joint").limit
    assert (lim.lower, lim.upper, lim.velocity, lim.effort) == (0.0, 0.4, 1.0, 5.0)
    mim = big.joint("tool_joint").mimic  # metres per radian doubles, the offset in metres too
    assert (mim.multiplier, mim.offset) == (0.2, 0.1)
    assert big.link("upper").visuals[0].geometry.size == (0.2, 0.2, 2.0)
    assert big.link("base").inertial.mass == 16.0 and big.link("base").inertial.inertia.ixx == 32.0
    assert arm.scale(2.0).link("base").inertial.mass == 2.0
    for bad in (0, -1.0, float("nan"), float("inf")):
        with pytest.raises(BadArgumentError):
            arm.scale(bad)
    with pytest.raises(TypeError):
        arm.scale("2")  # type: ignore[arg-type]


def test_erd_examples_of_the_docs() -> None:
    talos = load_quiet(erd_file("talos_reduced.urdf"))
    foot = talos.reroot("left_sole_link")
    assert foot.root == "left_sole_link" and foot.joint_order == talos.joint_order


def _changed_lines(a: Robot, b: Robot) -> list[str]:
    import difflib

    return [ln for ln in difflib.unified_diff(a.to_xml().splitlines(), b.to_xml().splitlines(),
                                              lineterm="", n=0)
            if ln[:1] in "+-" and not ln.startswith(("+++", "---"))]


def test_small_edits_write_small_diffs() -> None:
    panda = load_quiet(erd_file("panda.urdf"))
    j4 = panda.joint("panda_joint4")
    bumped = panda.replace_joint("panda_joint4", limit=dataclasses.replace(j4.limit, upper=0.1))
    lines = _changed_lines(panda, bumped)
    assert len(lines) == 2 and lines[0].startswith("-") and 'upper="0.1"' in lines[1]
    gripper = loads_quiet('<robot name="g"><link name="palm"/><link name="finger"/>'
                          '<joint name="slide" type="prismatic"><parent link="palm"/>'
                          '<child link="finger"/><axis xyz="1 0 0"/><limit lower="0" '
                          'upper="0.04" effort="1" velocity="1"/></joint></robot>')
    added = _changed_lines(panda, panda.attach(gripper, "panda_hand_tcp", prefix="g_"))
    # only added lines: two links, the fixed joint (4 lines) and the slide (6 lines)
    assert len(added) == 12 and all(ln.startswith("+") for ln in added)
