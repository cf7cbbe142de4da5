"""The joint-type table (urdfkit.model.joint_types) against independent formulas.

Every expected value is built here from first principles: rotations from the matrix
exponential of a skew matrix (scipy's expm, not Rodrigues), the plane basis from the
rule that tree.plane_basis documents, quaternions through their axis-angle form; the
motion subspace from central finite differences of the table's own transform.  The
last tests read the source: no joint-type literal or per-type test is left outside
the table, and the table is the one place a new joint type is described.
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import expm

from conftest import loads_quiet
from urdfkit.kinematics.forward import neutral, random_configuration, within_limits
from urdfkit.kinematics.tree import JOINT_CODES
from urdfkit.model import JointType
from urdfkit.model.joint_types import JOINT_SPECS, JointKind, JointSpec, joint_spec

SRC = Path(__file__).resolve().parents[1] / "src" / "urdfkit"
RNG = np.random.default_rng(20261217)


def _skew(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _hom(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def _rot(axis: np.ndarray, t: float) -> np.ndarray:
    """Rotation by t about the unit axis: exp(t [axis]x), by scipy's Pade expm."""
    return np.asarray(expm(t * _skew(axis)))


def _plane(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(e1, e2) by tree.plane_basis's documented rule: k = argmax |n_i|, m = k + 1 mod 3,
    e1 = unit projection of coordinate axis m onto the plane, e2 = n x e1."""
    k = int(np.argmax(np.abs(n)))
    m = (k + 1) % 3
    e = np.eye(3)[m]
    e1 = e - (e @ n) * n
    e1 = e1 / np.linalg.norm(e1)
    return e1, np.cross(n, e1)


def _quat_rot(q: np.ndarray) -> np.ndarray:
    """Rotation of a quaternion (x, y, z, w), any norm, through its axis-angle form."""
    v, w = q[:3], q[3]
    s = np.linalg.norm(v)
    if s == 0.0:
        return np.eye(3)
    return _rot(v / s, 2.0 * math.atan2(s, w))


def _reference(name: str, v: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The motion M(v) of joint type ``name``, written out by hand."""
    if name == "fixed":
        return np.eye(4)
    if name in ("revolute", "continuous"):
        return _hom(_rot(axis, v[0]), np.zeros(3))
    if name == "prismatic":
        return _hom(np.eye(3), v[0] * axis)
    if name == "planar":  # translation in the plane, then rotation about the normal
        e1, e2 = _plane(axis)
        return _hom(np.eye(3), v[0] * e1 + v[1] * e2) @ _hom(_rot(axis, v[2]), np.zeros(3))
    assert name == "floating"
    return _hom(_quat_rot(v[3:7]), v[:3])


def _axes() -> list[np.ndarray]:
    """Coordinate axes of both signs and a few random unit axes."""
    out = [s * e for e in np.eye(3) for s in (1.0, -1.0)]
    for _ in range(4):
        a = RNG.standard_normal(3)
        out.append(a / np.linalg.norm(a))
    return out


def _values(spec: JointSpec, shape: tuple[int, ...]) -> np.ndarray:
    v = RNG.uniform(-2.0, 2.0, shape + (spec.nq,))
    if spec.quaternion is not None:  # any nonzero quaternion; the table normalizes
        v[..., spec.quaternion:spec.quaternion + 4] = RNG.standard_normal(shape + (4,))
    return v


SPECS = sorted(JOINT_SPECS.values(), key=lambda s: s.code)


def test_the_table_has_every_joint_type_with_the_spec_sizes() -> None:
    # URDF: revolute, continuous and prismatic take one value; planar x, y, angle
    # (3 values, 3 DoF); floating x, y, z and a quaternion (7 values, 6 DoF).
    expected = {"revolute": (1, 1), "continuous": (1, 1), "prismatic": (1, 1),
                "fixed": (0, 0), "planar": (3, 3), "floating": (7, 6)}
    assert set(JOINT_SPECS) == {t.value for t in JointType} == set(expected)
    for t in JointType:
        assert (t.nq, t.nv) == expected[t.value]
        assert joint_spec(t) is JOINT_SPECS[t.value]
        assert JOINT_CODES[t] == joint_spec(t).code
    assert len({s.code for s in SPECS}) == len(SPECS)
    assert joint_spec(JointType.FLOATING).coordinates == ("x", "y", "z", "qx", "qy", "qz", "qw")
    assert joint_spec(JointType.PLANAR).coordinates == ("x", "y", "angle")


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.name)
def test_transform_matches_the_hand_formula(spec: JointSpec) -> None:
    for axis in _axes():
        v = _values(spec, (4, 3))
        got = spec.transform(v, axis)
        assert got.shape == (4, 3, 4, 4)
        for idx in np.ndindex(4, 3):
            want = _reference(spec.name, v[idx], axis)
            assert np.abs(got[idx] - want).max() < 1e-12, (spec.name, axis, v[idx])


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.name)
def test_neutral_is_the_identity(spec: JointSpec) -> None:
    for axis in _axes():
        assert np.abs(spec.transform(spec.neutral, axis) - np.eye(4)).max() < 1e-15
    assert len(spec.neutral) == len(spec.units) == spec.nq


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of quaternions (x, y, z, w)."""
    av, aw, bv, bw = a[:3], a[3], b[:3], b[3]
    return np.concatenate([aw * bv + bw * av + np.cross(av, bv), [aw * bw - av @ bv]])


def _step(spec: JointSpec, v: np.ndarray, k: int, h: float) -> np.ndarray:
    """The configuration moved by h along velocity coordinate k.  For a quaternion's
    angular coordinates: turned by h about joint-frame axis k (left product)."""
    out = v.copy()
    if spec.quaternion is None or k < spec.quaternion:
        out[k] += h
        return out
    s = spec.quaternion
    w = np.eye(3)[k - s]
    dq = np.concatenate([math.sin(h / 2) * w, [math.cos(h / 2)]])
    q = v[s:s + 4] / np.linalg.norm(v[s:s + 4])
    out[s:s + 4] = _quat_mul(dq, q)
    return out


def _finite_difference_subspace(spec: JointSpec, v: np.ndarray, axis: np.ndarray,
                                h: float = 1e-6) -> np.ndarray:
    """Columns (dp; omega) of the child frame per unit rate, by central differences."""
    M = spec.transform(v, axis)
    S = np.zeros((6, spec.nv))
    for k in range(spec.nv):
        dM = (spec.transform(_step(spec, v, k, h), axis)
              - spec.transform(_step(spec, v, k, -h), axis)) / (2 * h)
        W = dM[:3, :3] @ M[:3, :3].T  # [omega]x
        S[:3, k] = dM[:3, 3]
        S[3:, k] = (W[2, 1], W[0, 2], W[1, 0])
    return S


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.name)
def test_motion_subspace_is_the_derivative_of_the_transform(spec: JointSpec) -> None:
    for axis in _axes():
        S = spec.motion_subspace(axis)
        assert S.shape == (6, spec.nv)
        for _ in range(3 if spec.nv else 0):
            v = _values(spec, ())
            fd = _finite_difference_subspace(spec, v, axis)
            assert np.abs(S - fd).max() < 1e-8, (spec.name, axis, v)


_ALL_TYPES = """<robot name="all">
  <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <link name="l5"/><link name="l6"/><link name="l7"/>
  <joint name="rev" type="revolute"><parent link="l0"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-0.5" upper="1.25" effort="1" velocity="1"/></joint>
  <joint name="cont" type="continuous"><parent link="l1"/><child link="l2"/>
    <axis xyz="0 1 0"/></joint>
  <joint name="pri" type="prismatic"><parent link="l2"/><child link="l3"/>
    <axis xyz="1 0 0"/><limit lower="0.1" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="free_pri" type="prismatic"><parent link="l3"/><child link="l4"/>
    <axis xyz="1 0 0"/></joint>
  <joint name="fix" type="fixed"><parent link="l4"/><child link="l5"/></joint>
  <joint name="plane" type="planar"><parent link="l5"/><child link="l6"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="free" type="floating"><parent link="l6"/><child link="l7"/></joint>
</robot>"""


def test_random_values_respect_limits_and_the_documented_ranges() -> None:
    robot = loads_quiet(_ALL_TYPES)
    tree = robot.tree()
    q = random_configuration(tree, 4000, rng=7)
    assert within_limits(tree, q).all()
    col = {n: tree.q_slice(n) for n in tree.joint_order}
    rev, cont, pri = q[:, col["rev"]], q[:, col["cont"]], q[:, col["pri"]]
    assert rev.min() >= -0.5 and rev.max() <= 1.25
    assert pri.min() >= 0.1 and pri.max() <= 0.3
    # Unlimited: an angle over one turn, a length over [-1, 1] m; and they spread out.
    assert cont.min() >= -math.pi and cont.max() <= math.pi and np.ptp(cont) > 6.0
    free_pri = q[:, col["free_pri"]]
    assert free_pri.min() >= -1.0 and free_pri.max() <= 1.0 and np.ptp(free_pri) > 1.9
    plane = q[:, col["plane"]]
    assert np.abs(plane[:, :2]).max() <= 1.0 and np.abs(plane[:, 2]).max() <= math.pi
    free = q[:, col["free"]]
    assert np.abs(free[:, :3]).max() <= 1.0
    assert np.abs(np.linalg.norm(free[:, 3:], axis=1) - 1.0).max() < 1e-12
    # Uniform on the unit sphere S^3: E[qw^2] = 1/4 (each component alike).
    assert abs(float(np.mean(free[:, 6] ** 2)) - 0.25) < 0.02


def test_neutral_configuration_gives_identity_motions() -> None:
    robot = loads_quiet(_ALL_TYPES)
    tree = robot.tree()
    q0 = neutral(tree)
    # floating's neutral block is the identity quaternion (0, 0, 0, 1): q holds
    # rev, cont, pri, free_pri (1 each), plane (3), free (7), so qw is the last value.
    assert q0.tolist() == [0.0] * 13 + [1.0]
    X = robot.fk(q0)
    # All joints at rest and every origin the identity: every link at the root.
    assert np.abs(X - np.eye(4)).max() < 1e-15


# -- the source: no joint-type literals outside the table ---------------------------

_MEMBERS = {t.name for t in JointType}
_NAMES = {t.value for t in JointType}
#: Modules that may name joint types: the parser and validator (they read the URDF's
#: type attribute and its per-type rules), the writer, and dh/__init__.py, which
#: builds joints of a chosen type from a DH table (dh2urdf) and never tests one.
ALLOWED = ("parse/", "write.py", "dh/__init__.py", "model/joint_types.py")


def _is_member(node: ast.AST) -> bool:
    return (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
            and node.value.id == "JointType" and node.attr in _MEMBERS)


def _names_in(node: ast.AST) -> set[str]:
    out: set[str] = set()
    for n in ast.walk(node):
        if isinstance(n, ast.Name):
            out.add(n.id.lower())
        elif isinstance(n, ast.Attribute):
            out.add(n.attr.lower())
    return out


def _is_int(node: ast.AST) -> bool:
    if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
        return bool(node.elts) and all(_is_int(e) for e in node.elts)
    return (isinstance(node, ast.Constant) and type(node.value) is int) or (
        isinstance(node, ast.UnaryOp) and _is_int(node.operand))


def _is_type_name(node: ast.AST) -> bool:
    if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
        return bool(node.elts) and all(_is_type_name(e) for e in node.elts)
    return isinstance(node, ast.Constant) and node.value in _NAMES


def offenders(source: str) -> list[str]:
    """Joint-type tests in ``source``: comparisons of type codes with int literals,
    comparisons with JointType members or type-name strings, and dicts keyed by them."""
    found: list[str] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Compare):
            sides = [node.left, *node.comparators]
            members = [s for s in sides for e in ast.walk(s) if _is_member(e)]
            coded = any("jtype" in n or "code" in n or "joint_type" in n
                        for s in sides for n in _names_in(s))
            typed = any(isinstance(e, ast.Attribute) and e.attr in ("type", "value")
                        for s in sides for e in ast.walk(s))
            if members or (coded and any(_is_int(s) for s in sides)) \
                    or (typed and any(_is_type_name(s) for s in sides)):
                found.append(f"{node.lineno}: {ast.unparse(node)}")
        elif isinstance(node, ast.Dict) and node.keys:
            keys = [k for k in node.keys if k is not None]
            if keys and (all(_is_member(k) for k in keys) or all(
                    _is_type_name(k) for k in keys)):
                found.append(f"{node.lineno}: a dict keyed by joint type")
    return found


@pytest.mark.parametrize("snippet", [
    "if code == 5: pass",
    "moving = code in (1, 2, 3)",
    "why = 'fixed' if self.jtype[j] == 0 else 'mimic'",
    "ok = jt is JointType.FLOATING",
    "ok = j.type in (JointType.PLANAR, JointType.FLOATING)",
    "fixed = j.type.value == 'fixed'",
    "_NQ = {JointType.REVOLUTE: 1, JointType.FIXED: 0}",
])
def test_the_checker_finds_the_old_patterns(snippet: str) -> None:
    assert offenders(snippet)


def test_no_joint_type_literal_outside_the_table() -> None:
    bad: list[str] = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel.startswith(ALLOWED):
            continue
        bad.extend(f"{rel}:{o}" for o in offenders(path.read_text(encoding="utf-8")))
    assert not bad, "joint types tested outside the table:\n" + "\n".join(bad)


def _modules(pred: str) -> set[str]:
    return {p.relative_to(SRC).as_posix() for p in SRC.rglob("*.py")
            if pred in p.read_text(encoding="utf-8")}


def test_a_new_joint_type_changes_two_source_files() -> None:
    """The exercise: what adding a joint type (say a screw joint) touches.

    Its per-type knowledge is one `JointType` member (model/joint.py) and one
    `JointSpec` (model/joint_types.py).  Everything else reads the table, so it
    follows; the parser builds its name map from `JointType` itself.
    """
    members = {p.relative_to(SRC).as_posix() for p in SRC.rglob("*.py")
               if any(_is_member(n) for n in ast.walk(ast.parse(p.read_text("utf-8"))))}
    # Naming a member is confined to the parser, writer and dh2urdf's construction.
    assert all(m.startswith(ALLOWED) for m in members), members
    readers = _modules("joint_types import")
    consumers = {"model/joint.py", "kinematics/tree.py", "kinematics/_plan.py",
                 "kinematics/forward.py", "kinematics/configuration.py", "dh/_build.py",
                 "testing.py", "plot.py", "cli/_common.py"}
    assert consumers <= readers, consumers - readers
    # The table itself: kinematics knowledge lives there and nowhere below it.
    table = (SRC / "model" / "joint_types.py").read_text("utf-8")
    assert "kinematics" not in {n.split(".")[0] for n in _imports(table)}


def _imports(source: str) -> set[str]:
    out: set[str] = set()
    for n in ast.walk(ast.parse(source)):
        if isinstance(n, ast.ImportFrom):
            out.add((n.module or "").lstrip("."))
        elif isinstance(n, ast.Import):
            out.update(a.name for a in n.names)
    return out


def _screw(values: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """A hypothetical screw joint, pitch 0.1 m/rad: Rot(axis, q) and Trans(0.1 q axis)."""
    M = joint_spec("revolute").transform(values, axis)
    M[..., :3, 3] = 0.1 * values[..., 0, None] * axis
    return M


def _s_screw(axis: np.ndarray) -> np.ndarray:
    return np.concatenate([0.1 * axis, axis])[:, None]


def test_a_new_spec_needs_only_its_own_entries() -> None:
    # The table's contract, checked for a spec written outside it exactly as for the
    # real ones: transform, neutral and motion subspace are all a consumer needs.
    screw = JointSpec("screw", 6, JointKind.COMPOUND, ("angle",), ("rad",), 1, (0.0,),
                      has_axis=True, limited=True, quaternion=None, dh=False,
                      transform_fn=_screw, subspace_fn=_s_screw)
    axis = np.array([0.0, 0.6, 0.8])
    assert np.abs(screw.transform(screw.neutral, axis) - np.eye(4)).max() == 0.0
    v = np.array([0.7])
    want = _hom(_rot(axis, 0.7), 0.07 * axis)
    assert np.abs(screw.transform(v, axis) - want).max() < 1e-12
    assert np.abs(screw.motion_subspace(axis)
                  - _finite_difference_subspace(screw, v, axis)).max() < 1e-8
    assert screw.unlimited() == ((-math.pi,), (math.pi,))


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.name)
def test_rows_layout_is_the_same_motion(spec: JointSpec) -> None:
    # The batched engine's layout (3, 4, n) holds the top rows of the same matrices.
    for axis in _axes():
        v = _values(spec, (50,))
        rows = spec.transform_rows(np.ascontiguousarray(v.T), axis)
        assert rows.shape == (3, 4, 50)
        for i in range(50):
            want = _reference(spec.name, v[i], axis)[:3]
            assert np.abs(rows[..., i] - want).max() < 1e-12


@pytest.mark.parametrize("spec", [s for s in SPECS if s.kernel_fn is not None],
                         ids=lambda s: s.name)
def test_in_place_kernel_is_the_same_motion(spec: JointSpec) -> None:
    # The batched engine holds P @ A (A the spec's frame) as columns Y (4, 3, n) and the
    # kernel must leave P @ M @ A there, M from the hand formulas.
    assert spec.kernel_fn is not None
    rng = np.random.default_rng(3)
    n = 40
    for axis in _axes():
        v = _values(spec, (n,))
        if spec.name == "planar":  # the half-angle tangent at and near a half turn
            v[:4, 2] = [math.pi, -math.pi, math.pi - 1e-9, 0.0]
        A = np.eye(4)
        if spec.frame_fn is not None:
            A[:3, :3] = spec.frame_fn(axis)
        P = np.zeros((n, 4, 4))
        P[:, :3, :] = rng.standard_normal((n, 3, 4))
        P[:, 3, 3] = 1.0
        Y = np.ascontiguousarray((P @ A)[:, :3, :].transpose(2, 1, 0))
        spec.kernel_fn(Y, np.ascontiguousarray(v.T), np.empty((4, 3, n)),
                       np.empty((3, n)), np.empty((3, n)))
        for i in range(n):
            want = (P[i] @ _reference(spec.name, v[i], axis) @ A)[:3]
            assert np.abs(Y[..., i].T - want).max() < 1e-12
