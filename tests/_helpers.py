"""Helpers shared by several test modules (test modules never import each other).

* DH references: elementary transforms, FK of a DH table composed one transform at a
  time, and pinocchio's pose of a chain's tip (test_dh, test_dh_property);
* the fuzzer's inputs: seed documents and their structural and byte-level mutants
  (test_fuzz, test_parse_fast);
* the fast-versus-general parser comparison (test_parse_fast, test_lossless);
* a two-link planar arm for the IK tests (test_ik, test_ik_numeric).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import os
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from datetime import timedelta
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from lxml import etree

import urdfkit
from conftest import erd_urdfs
from urdfkit import URDFError, URDFWarning
from urdfkit.dh import DHTable
from urdfkit.model import RawElement
from urdfkit.parse import _fast as _parse_fast

# -- a two-link planar arm ---------------------------------------------------------------

_PLANAR_ARM = """<robot name="planar">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
  <joint name="q1" type="{t1}"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/>{lim1}</joint>
  <joint name="q2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="{lo2}" upper="{hi2}" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l2"/><child link="tip"/>
    <origin xyz="1 0 0"/></joint>
</robot>"""


def planar_arm(t1: str = "continuous", lim1: str = "", lo2: float = -3.0,
               hi2: float = 3.0) -> str:
    """URDF text of two 1 m links turning about z (q1 of type ``t1`` with the limit
    element ``lim1``, q2 revolute in [lo2, hi2] rad) and a fixed tool link at the end:
    the tip is Rz(q1) Tx(1) Rz(q2) Tx(1) (test_ik, test_ik_numeric)."""
    return _PLANAR_ARM.format(t1=t1, lim1=lim1, lo2=lo2, hi2=hi2)


# -- DH references ---------------------------------------------------------------------

def rz(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def rx(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def tz(v: float) -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = v
    return T


def tx(v: float) -> np.ndarray:
    T = np.eye(4)
    T[0, 3] = v
    return T


def serial_chains(robot: urdfkit.Robot) -> list[tuple[str, str]]:
    """(base, tip) of each distinct serial chain of independent 1-DoF joints that ends at
    a leaf: walk up from the leaf until the root or a planar, floating or mimic joint."""
    from urdfkit.model import JointType

    parent = {j.child: j for j in sorted(robot.joints, key=lambda j: j.name)}
    own = set(robot.joint_order)
    seen: set[tuple[str, ...]] = set()
    out = []
    for leaf in robot.leaves:
        cur, moving = leaf, []
        while cur in parent:
            j = parent[cur]
            if j.type in (JointType.PLANAR, JointType.FLOATING) or (
                    j.type is not JointType.FIXED and j.name not in own):
                break
            if j.type is not JointType.FIXED:
                moving.append(j.name)
            cur = j.parent
        key = tuple(moving)
        if key and key not in seen:
            seen.add(key)
            out.append((cur, leaf))
    return out


def dh_reference(rows: list[tuple[float, float, float, float]], kinds: str, q: np.ndarray,
                 convention: str) -> np.ndarray:
    """FK of [theta d a alpha] rows by composing elementary transforms one at a time."""
    T = np.eye(4)
    for (theta, d, a, alpha), k, qi in zip(rows, kinds, q, strict=True):
        th = theta + qi if k == "R" else theta
        dd = d + qi if k == "P" else d
        if convention == "standard":
            T = T @ rz(th) @ tz(dd) @ tx(a) @ rx(alpha)
        else:
            T = T @ rx(alpha) @ tx(a) @ rz(th) @ tz(dd)
    return T


def pin_chain_fk(model: Any, base: str, tip: str, joints: tuple[str, ...],
                 Q: np.ndarray) -> np.ndarray:
    """Pose of ``tip`` in ``base`` from pinocchio, the chain's joints set by name."""
    data = model.createData()
    fb, ft = model.getFrameId(base, pin.BODY), model.getFrameId(tip, pin.BODY)
    out = np.empty((len(Q), 4, 4))
    for k, q in enumerate(Q):
        qp = pin.neutral(model)
        for name, v in zip(joints, q, strict=True):
            jm = model.joints[model.getJointId(name)]
            if jm.nq == 2:  # continuous: (cos, sin)
                qp[jm.idx_q], qp[jm.idx_q + 1] = math.cos(v), math.sin(v)
            else:
                qp[jm.idx_q] = v
        pin.framesForwardKinematics(model, data, qp)
        out[k] = (data.oMf[fb].inverse() * data.oMf[ft]).homogeneous
    return out


# -- the fuzzer's inputs ------------------------------------------------------------

EXAMPLES = int(os.environ.get("URDFKIT_FUZZ_EXAMPLES", "0")) or None
FUZZ = settings(
    max_examples=EXAMPLES or 3000,
    deadline=timedelta(seconds=5),  # a hang guard, not a speed test
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                           HealthCheck.filter_too_much],
)

QUIRKS = Path(__file__).parent / "data" / "quirks"
_SEED_PATHS = [p for p in erd_urdfs() if p.stat().st_size <= 60_000] + sorted(QUIRKS.glob("*.urdf"))
SEEDS: dict[str, bytes] = {p.name: p.read_bytes() for p in _SEED_PATHS}
SEED_NAMES = sorted(SEEDS)
_PLAIN = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)

# Values that have broken URDF parsers, and the attributes worth corrupting.
BAD_VALUES = [
    "", " ", "0", "-0", "1 0", "1 0 0 0", "1,5 0 0", "1.0f", "${pi/2}", "pi", "inf", "-inf",
    "nan", "1e400", "-1e-400", "0x10", "1_0", "\u0661", "\t", "0\t0\t0", "0\n0 0", "1e", "--1",
    "+", ".", "1..0", "None", "true", "[1, 2, 3]", "\x00", "\ud7ff", "a" * 300, "-1", "-1 -1 -1",
    "0 0 0", "1e308 1e308 1e308", "9" * 400, "Revolute", "REVOLUTE", "hinge", "fixed ",
]
TAGS = ["robot", "link", "joint", "material", "color", "texture", "inertial", "origin", "mass",
        "inertia", "visual", "collision", "geometry", "box", "cylinder", "sphere", "mesh",
        "capsule", "parent", "child", "axis", "limit", "dynamics", "calibration", "mimic",
        "safety_controller", "transmission", "type", "actuator", "hardwareInterface",
        "mechanicalReduction", "gazebo", "sensor", "plugin", "{urn:x}vendor", "robotx"]
ATTRS = ["name", "type", "link", "xyz", "rpy", "quat_xyzw", "size", "radius", "length",
         "filename", "scale", "rgba", "value", "ixx", "ixy", "izz", "lower", "upper", "effort",
         "velocity", "joint", "multiplier", "offset", "damping", "friction", "k_velocity",
         "reference", "version", "acceleration"]
DOCTYPES = [
    '<!DOCTYPE robot [<!ENTITY a "0">]>',
    '<!DOCTYPE robot [<!ENTITY a0 "lol"><!ENTITY a1 "&a0;&a0;&a0;&a0;&a0;&a0;&a0;&a0;">'
    '<!ENTITY a2 "&a1;&a1;&a1;&a1;&a1;&a1;&a1;&a1;&a1;">]>',
    '<!DOCTYPE robot SYSTEM "file:///etc/passwd">',
    '<!DOCTYPE robot [<!ENTITY % p SYSTEM "file:///etc/hostname"> %p;]>',
    '<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/hostname">]>',
    "<!DOCTYPE robot>",
]
ENTITY_REFS = ["&a;", "&a2;", "&x;", "&lt;", "&#9;", "&#0;", "&#x10FFFF;", "&undefined;"]


def _elements(root: etree._Element) -> list[etree._Element]:
    return [e for e in root.iter() if isinstance(e.tag, str)]


def _pick(data: st.DataObject, items: list[etree._Element]) -> etree._Element:
    return items[data.draw(st.integers(0, len(items) - 1))]


def _m_delete(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if els:
        el = _pick(data, els)
        el.getparent().remove(el)  # type: ignore[union-attr]


def _m_duplicate(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if els:
        el = _pick(data, els)
        el.addnext(copy.deepcopy(el))


def _m_move(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if not els:
        return
    el = _pick(data, els)
    inside = set(el.iter())
    targets = [t for t in _elements(root) if t not in inside]
    if targets:
        _pick(data, targets).append(el)


def _m_swap(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if len(els) < 2:
        return
    a, b = _pick(data, els), _pick(data, els)
    if a is b or a in set(b.iter()) or b in set(a.iter()):
        return
    pa = a.getparent()
    assert pa is not None
    marker = etree.Element("marker")
    a.addprevious(marker)
    b.addprevious(a)
    marker.addprevious(b)
    pa.remove(marker)


def _m_delete_attr(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.attrib]
    if els:
        el = _pick(data, els)
        keys = list(el.attrib)
        del el.attrib[keys[data.draw(st.integers(0, len(keys) - 1))]]


def _m_corrupt_attr(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    keys = list(el.attrib) or ATTRS
    key = data.draw(st.sampled_from(keys + ATTRS[:4]))
    value = data.draw(st.one_of(st.sampled_from(BAD_VALUES),
                                st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]),
                                        max_size=12)))
    try:
        el.set(key, value)
    except ValueError:  # lxml refuses control characters in attribute values
        el.set(key, "0")


def _m_copy_attr(root: etree._Element, data: st.DataObject) -> None:
    els = _elements(root)
    src = _pick(data, els)
    if src.attrib:
        k = data.draw(st.sampled_from(list(src.attrib)))
        _pick(data, els).set(k, src.attrib[k])


def _m_rename(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    el.tag = data.draw(st.sampled_from(TAGS))


def _m_text(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    el.text = data.draw(st.one_of(st.sampled_from(BAD_VALUES[:20]), st.just("")))


def _m_comment(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    node = data.draw(st.sampled_from([etree.Comment(" c "), etree.PI("cad", 'x="1"')]))
    el.insert(data.draw(st.integers(0, len(el))), node)


TREE_OPS: list[Callable[[etree._Element, st.DataObject], None]] = [
    _m_delete, _m_duplicate, _m_move, _m_swap, _m_delete_attr, _m_corrupt_attr, _m_copy_attr,
    _m_rename, _m_text, _m_comment,
]


def tree_mutant(data: st.DataObject) -> bytes:
    """A seed document after one to five structural mutations."""
    seed = SEEDS[data.draw(st.sampled_from(SEED_NAMES), label="seed")]
    try:
        root = etree.fromstring(seed, _PLAIN)
    except etree.XMLSyntaxError:
        root = etree.fromstring(b'<robot name="r"><link name="a"/></robot>', _PLAIN)
    for _ in range(data.draw(st.integers(1, 5), label="n_mutations")):
        data.draw(st.sampled_from(TREE_OPS), label="op")(root, data)
    return etree.tostring(root, encoding="utf-8", xml_declaration=True)


@st.composite
def byte_mutants(draw: st.DrawFn) -> bytes:
    data = SEEDS[draw(st.sampled_from(SEED_NAMES))]
    for _ in range(draw(st.integers(1, 4))):
        n = len(data)
        pos = draw(st.integers(0, n))
        op = draw(st.sampled_from(["truncate", "delete", "insert", "unicode", "doctype",
                                   "entity", "digit", "splice"]))
        if op == "truncate":
            data = data[:pos]
        elif op == "delete":
            data = data[:pos] + data[pos + draw(st.integers(1, 64)):]
        elif op == "insert":
            data = data[:pos] + draw(st.binary(min_size=1, max_size=16)) + data[pos:]
        elif op == "unicode":
            data = data[:pos] + draw(st.text(min_size=1, max_size=8)).encode(
                "utf-8", "surrogatepass") + data[pos:]
        elif op == "doctype":
            start = data.find(b"<robot")
            start = start if start >= 0 else 0
            data = data[:start] + draw(st.sampled_from(DOCTYPES)).encode() + data[start:]
        elif op == "entity":
            data = data[:pos] + draw(st.sampled_from(ENTITY_REFS)).encode() + data[pos:]
        elif op == "digit":
            digits = [i for i in range(max(0, pos - 200), min(n, pos + 200))
                      if 48 <= data[i] <= 57]
            if digits:
                i = draw(st.sampled_from(digits))
                data = data[:i] + draw(st.sampled_from([b",", b"e", b"-", b" ", b"x", b"\t",
                                                         b"9" * 400])) + data[i + 1:]
        else:  # splice: duplicate a slice elsewhere
            a = draw(st.integers(0, n))
            b = min(n, a + draw(st.integers(1, 200)))
            data = data[:pos] + data[a:b] + data[pos:]
    return data


# -- the fast builders against the general ones -------------------------------------

BUILDERS = ("inertial", "joint", "transmission", "visual")


@contextmanager
def general_only() -> Iterator[None]:
    saved = {name: getattr(_parse_fast, name) for name in BUILDERS}
    try:
        for name in BUILDERS:
            setattr(_parse_fast, name, lambda *args: None)
        yield
    finally:
        for name, fn in saved.items():
            setattr(_parse_fast, name, fn)


def _state(x: Any) -> Any:
    """Everything about a model value, lines and kept XML included."""
    if isinstance(x, RawElement):
        return ("raw", x.xml, x.line)
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return (type(x).__name__, *((f.name, _state(getattr(x, f.name)))
                                    for f in dataclasses.fields(x)
                                    if f.name != "diagnostics" and f.name != "_doc"))
    if isinstance(x, tuple):
        return tuple(_state(v) for v in x)
    if isinstance(x, float):
        return ("float", x.hex()) if x == x else ("float", "nan")
    return x


def _outcome(data: bytes, strict: bool = False) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        try:
            robot = urdfkit.loads(data, source="in.urdf", strict=strict)
        except URDFError as err:
            return ("error", [dataclasses.astuple(d) for d in err.diagnostics])
    return ("robot", _state(robot), [dataclasses.astuple(d) for d in robot.diagnostics])


def assert_same(data: bytes) -> None:
    fast = _outcome(data)
    with general_only():
        general = _outcome(data)
    assert fast == general


# -- random serial chains for the DH property tests ---------------------------------

PI = math.pi


SPECIAL_ANGLES = [0.0, PI / 2, -PI / 2, PI, PI / 4, -PI / 3]


def _clear(x: float) -> bool:
    """Away from multiples of pi/2 by 1e-3 unless exactly on one.

    Axes parallel to within about 1e-9..1e-7 rad are not DH-expressible to 1e-9 in
    floating point (their common normal is thousands of km away); real files reach that
    only through rounded angles, which ``snap`` handles.  The generators avoid that
    window; tests/test_dh_nearparallel.py covers it.
    """
    k = round(x / (PI / 2))
    off = abs(x - k * PI / 2)
    return off == 0.0 or off > 1e-3


angles = st.one_of(st.sampled_from(SPECIAL_ANGLES),
                   st.floats(-PI, PI, allow_subnormal=False).filter(_clear))


lengths = st.one_of(st.just(0.0), st.floats(-1.0, 1.0, allow_subnormal=False))


def configurations(table: DHTable, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo = np.array([r.qlim[0] if r.qlim else -PI for r in table.rows])
    hi = np.array([r.qlim[1] if r.qlim else PI for r in table.rows])
    out: np.ndarray = lo + (hi - lo) * rng.random((n, table.dof))
    return out


axes = st.one_of(
    st.sampled_from([(0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 0, -1), (-1, 0, 0), (1, 1, 0)]),
    st.tuples(*[st.floats(-1, 1).filter(lambda v: v == 0 or abs(v) > 1e-3)] * 3)
    .filter(lambda a: math.sqrt(sum(v * v for v in a)) > 0.1))


@st.composite
def joint_specs(draw: Any) -> tuple[str, tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    kind = draw(st.sampled_from(["revolute", "continuous", "prismatic", "fixed"]))
    axis = draw(axes)
    # Origins that make the axes meet (xyz = 0), run parallel (rpy = 0, same axis) or
    # coincide (both, and xyz along the axis), or anything.
    shape = draw(st.sampled_from(["zero", "along", "any"]))
    if shape == "zero":
        xyz: tuple[float, ...] = (0.0, 0.0, 0.0)
    elif shape == "along":
        s = draw(lengths)
        xyz = tuple(s * v for v in axis)
    else:
        xyz = tuple(draw(lengths) for _ in range(3))
    rpy = draw(st.one_of(st.just((0.0, 0.0, 0.0)), st.tuples(angles, angles, angles)))
    return kind, xyz, rpy, tuple(float(v) for v in axis)


def chain_xml(specs: list[tuple[str, tuple[float, ...], tuple[float, ...],
                                tuple[float, ...]]]) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(len(specs) + 1))
    joints = ""
    for i, (kind, xyz, rpy, axis) in enumerate(specs):
        lim = ('<limit lower="-2" upper="2" effort="1" velocity="1"/>'
               if kind in ("revolute", "prismatic") else "")
        joints += (f'<joint name="j{i + 1}" type="{kind}"><parent link="l{i}"/>'
                   f'<child link="l{i + 1}"/><origin xyz="{" ".join(map(repr, xyz))}" '
                   f'rpy="{" ".join(map(repr, rpy))}"/><axis xyz="{" ".join(map(repr, axis))}"/>'
                   f"{lim}</joint>")
    return f'<robot name="chain">{links}{joints}</robot>'
