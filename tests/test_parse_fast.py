"""The parser's fast builders give exactly what the general builders give.

``urdfkit.parse._fast`` reads the everyday shapes of elements and hands everything
else to the general builders in ``urdfkit.parse._build``.  Every test here loads the same
input twice, once as shipped and once with the fast builders switched off, and
compares the two results field by field: every value (floats by their bits, so
-0.0 is not 0.0), every line number, every kept unknown element, and every
diagnostic with its order, or the same error.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lxml import etree

import urdfkit
from _helpers import BUILDERS, FUZZ, assert_same, byte_mutants, tree_mutant
from conftest import EXAMPLES, erd_urdfs
from urdfkit.parse import _construct
from urdfkit.parse import _fast as _parse_fast

QUIRKS = Path(__file__).parent / "data" / "quirks"
# test_fuzz.py fuzzes the loader's contract at length; here each input is parsed twice.
EQUAL_FUZZ = settings(FUZZ, max_examples=FUZZ.max_examples // 3)
BUILD_SRC = Path(urdfkit.__file__).parent / "parse" / "_build.py"


def test_builders_cover_what_the_parser_calls() -> None:
    """Switching off BUILDERS switches off every fast builder the parser uses."""
    called = set(re.findall(r"\bfast\.(\w+)\(", BUILD_SRC.read_text(encoding="utf-8")))
    assert called == set(BUILDERS)


def _real_files() -> list[Path]:
    return [*erd_urdfs(), *sorted(QUIRKS.glob("*.urdf")), *sorted(EXAMPLES.glob("*.urdf"))]


@pytest.mark.parametrize("path", _real_files(), ids=lambda p: p.name)
def test_real_files(path: Path) -> None:
    assert_same(path.read_bytes())


def test_the_fast_builders_do_the_work() -> None:
    """On a real robot nearly every element goes the fast way (else this is all moot)."""
    root = etree.parse(str(next(p for p in erd_urdfs() if p.name == "panda.urdf"))).getroot()
    from urdfkit.parse._build import _Parser

    p = _Parser("panda.urdf")
    joints = [c for c in root if c.tag == "joint"]
    visuals = [v for lk in root if lk.tag == "link" for v in lk
               if v.tag in ("visual", "collision")]
    inertials = [v for lk in root if lk.tag == "link" for v in lk if v.tag == "inertial"]
    assert all(_parse_fast.joint(p, j) is not None for j in joints)
    assert all(_parse_fast.visual(p, v, v.tag == "collision") is not None for v in visuals)
    assert all(_parse_fast.inertial(p, i) is not None for i in inertials)
    assert not p.diags


# Hand-made variants of each fast shape, each a step off the everyday form.
_LINK = """<robot name="r"><link name="a">{}</link><link name="b"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
<limit effort="1" velocity="1"/></joint></robot>"""
_JOINT = """<robot name="r"><link name="a"/><link name="b"/>{}</robot>"""
VARIANTS = [
    _LINK.format(body) for body in [
        '<visual><geometry><box size="1 2 3"/></geometry></visual>',
        '<visual name="v"><origin xyz="1 2 3"/><geometry><box size="1 2 3"/></geometry>'
        '<material name="m"><color rgba="1 0 0 1"/></material></visual>',
        '<visual><origin rpy="0 0 1" xyz="1 2 3"/><geometry><sphere radius="-1"/></geometry>'
        '</visual>',
        '<visual><origin xyz="1 2&#9;3"/><geometry><box size="1 2 3"/></geometry></visual>',
        '<visual><origin xyz="1 2"/><geometry><box size="1 2 3"/></geometry></visual>',
        '<visual><origin xyz="1 2 3" foo="x"/><geometry><box size="1 2 3"/></geometry></visual>',
        '<visual><geometry><!-- c --><mesh filename="m.stl" scale="1 1 1"/></geometry></visual>',
        '<visual><geometry><mesh filename="" scale="1 1 1"/></geometry></visual>',
        '<visual><geometry><mesh scale="1 0 1" filename="a.stl"/></geometry></visual>',
        '<visual><geometry><cylinder length="1" radius="0.1"/></geometry>'
        '<material name="m"><color rgba="2 0 0 1"/></material></visual>',
        '<visual><geometry><cylinder radius="1e400" length="1"/></geometry></visual>',
        '<visual><geometry><box size="1 2 3"/><box size="1 2 3"/></geometry></visual>',
        '<visual><geometry/></visual>',
        '<visual><geometry vendor="x" xmlns:v="urn:v" v:y="1"><box size="1 1 1"/></geometry>'
        '</visual>',
        '<collision><geometry a="1"/></collision>',
        '<visual><origin/><origin xyz="1 1 1"/><geometry><box size="1 1 1"/></geometry></visual>',
        '<collision><geometry><box size="1 1 1"/></geometry><material name="m"/></collision>',
        '<collision name="c"><!-- x --><geometry><sphere radius="0.5"/></geometry></collision>',
        '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
        'izz="1"/></inertial>',
        '<inertial><origin xyz="0 0 1"/><mass value="-0.0"/><inertia ixx="1" ixy="0.5" ixz="0" '
        'iyy="1" iyz="0" izz="5"/></inertial>',
        '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0"/>'
        '</inertial>',
        '<inertial><mass value="1,5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
        'izz="1"/></inertial>',
        '<inertial><mass value="1" extra="y"/></inertial>',
        '<inertial><mass value="1"/><inertia ixx="1&#9;" ixy="0" ixz="0" iyy="2&#10;" '
        'iyz="0" izz="1"/></inertial>',
        '<inertial><mass value="1"/><inertia ixx="1&#9;" ixy="0" ixz="x" iyy="1" iyz="0" '
        'izz="1"/></inertial>',
        '<inertial><!-- c --><mass value="1"/><inertia izz="1" ixx="1" ixy="0" ixz="0" iyy="1" '
        'iyz="0"/><mass value="2"/></inertial>',
        # kept as written (not kinematics), and stray text, in each kind of element
        '<visual><geometry><mesh filename="m.stl" scale="1 1 1 1"/></geometry></visual>'
        '<visual><geometry><box size="1 1 1"/></geometry></visual>',
        '<collision><origin xyz="1 0,5 0"/><geometry><box size="1 1 1"/></geometry></collision>',
        '<visual><geometry><box/></geometry></visual><inertial><mass value="x"/></inertial>'
        '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
        'izz="1"/></inertial>',
        '<visual><geometry><box size="1 1 1"/></geometry><material name="m">'
        '<color rgba="1 0 0 1 1"/><texture filename="t.png"/></material></visual>',
        'name="a">  <visual><geometry><box size="1 1 1"/></geometry></visual>',
        '<visual><origin xyz="1 2 3">  </origin><geometry><box size="1 1 1">\n</box>'
        '</geometry><material name="m">junk</material></visual>',
        '<collision>x<origin xyz="0 0 1">y</origin><geometry>z<box size="1 1 1">w</box>'
        '</geometry>v</collision>tail',
        '<inertial><mass value="1">kg</mass><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
        'izz="1"/>i</inertial><visual><geometry><box size="1 1 1"/></geometry>'
        '<material name="m">q<color rgba="1 0 0 1">c</color></material></visual>',
    ]
] + [
    _JOINT.format(body) for body in [
        '<joint type="fixed" name="j"><parent link="a"/><child link="b"/></joint>',
        '<joint name="j" type="revolute"><origin xyz="0 0 1" rpy="0 0 0"/><parent link="a"/>'
        '<child link="b"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" '
        'velocity="2"/><dynamics damping="0.1" friction="0" D="1"/>'
        '<calibration rising="0.1"/><safety_controller k_velocity="1" k_position="2" '
        'soft_lower_limit="-1" soft_upper_limit="1"/><!-- c --></joint>',
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        '<limit lower="1" upper="-1" effort="1" velocity="1"/></joint>',
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        '<limit effort="1" velocity="1" acceleration="2"/></joint>',
        '<joint name="j" type="prismatic"><parent link="a"/><child link="b"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 0.5"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 0.999995"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 0.99"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0.6 0.80001"/></joint>',
        '<joint name="j" type="fixed"><parent link="a"/><child link=""/></joint>',
        '<joint name="j" type="Fixed"><parent link="a"/><child link="b"/></joint>',
        '<joint name="" type="fixed"><parent link="a"/><child link="b"/></joint>',
        '<joint name="j" type="fixed" x="1"><parent link="a"/><child link="b"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<mimic joint="k" multiplier="2" offset="0.5"/><dynamics/></joint>'
        '<joint name="k" type="continuous"><parent link="b"/><child link="c"/></joint>'
        '<link name="c"/>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<mimic multiplier="2"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<safety_controller k_position="1"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<dynamics damping="x"/></joint>',
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
        '<dynamics damping="1&#9;"/><limit effort="1" velocity="nan"/></joint>',
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        '<limit effort="1" velocity="1"/><calibration rising="r"/><safety_controller '
        'k_velocity="1,0"/><dynamics friction="0" damping="-"/><dynamics damping="1"/></joint>',
        '<joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
        '<limit effort="e" velocity="1"/></joint>',
        '<joint name="j" type="fixed">j<parent link="a">p</parent><child link="b"/>'
        '<axis xyz="1 0 0">a</axis>z</joint>',
        'robot-level text<joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
        '</joint>',
    ]
]

_TRANS = """<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="continuous">
<parent link="a"/><child link="b"/></joint>{}</robot>"""
VARIANTS += [
    _TRANS.format(body) for body in [
        '<transmission name="t"><type>transmission_interface/SimpleTransmission</type>'
        '<actuator name="m"><mechanicalReduction>1.0</mechanicalReduction></actuator>'
        '<joint name="j"><hardwareInterface>hw/Effort</hardwareInterface>'
        '<hardwareInterface> hw/State </hardwareInterface></joint></transmission>',
        '<transmission name="t"><!-- c --><type>x</type><joint name="j"><!-- d -->'
        '<hardwareInterface>hw</hardwareInterface></joint><actuator name="m">'
        '<hardwareInterface>hw</hardwareInterface><mechanicalReduction>50</mechanicalReduction>'
        '<!-- e --></actuator><mechanicalReduction>2</mechanicalReduction></transmission>',
        '<transmission name="t" type="pr2_mechanism_model/SimpleTransmission">'
        '<joint name="j"/><actuator name="m"/><mechanicalReduction>1</mechanicalReduction>'
        '</transmission>',
        '<transmission name="t"><type>x</type><type>y</type></transmission>',
        '<transmission name="t"><type a="1">x</type></transmission>',
        '<transmission><type>x</type></transmission>',
        '<transmission name="t"><actuator name="m"><mechanicalReduction>1</mechanicalReduction>'
        '<mechanicalReduction>2</mechanicalReduction></actuator></transmission>',
        '<transmission name="t"><actuator name="m"><mechanicalReduction>1,5'
        '</mechanicalReduction></actuator></transmission>',
        '<transmission name="t"><actuator name="m"><mechanicalReduction>	1'
        '</mechanicalReduction></actuator></transmission>',
        '<transmission name="t"><joint name="j"><mechanicalReduction>1</mechanicalReduction>'
        '</joint><leftActuator name="l"/><rightActuator name="r"/></transmission>',
        '<transmission name="t"><joint><hardwareInterface>hw</hardwareInterface></joint>'
        '</transmission>',
        '<transmission name="t"><joint name="j"><offset>0.0</offset><hardwareInterface a="1">'
        'hw</hardwareInterface></joint><actuator name="m" x="1"/><joint name="j2" y="2"/>'
        '<vendor/><actuator name="m2"><mechanicalReduction a="b">3</mechanicalReduction>'
        '<mechanicalReduction>4</mechanicalReduction></actuator></transmission>',
        '<transmission name="t"><type>x</type><joint name="j"/><actuator name="m">'
        '<mechanicalReduction>reduction</mechanicalReduction><mechanicalReduction>2'
        '</mechanicalReduction></actuator><mechanicalReduction>r</mechanicalReduction>'
        '</transmission>',
        '<transmission name="t">t<type>x</type>u<joint name="j">v<hardwareInterface>hw'
        '</hardwareInterface>w</joint><actuator name="m">x</actuator></transmission>',
    ]
]


@pytest.mark.parametrize("text", VARIANTS)
def test_variants(text: str) -> None:
    assert_same(text.encode())
    assert_same(text.replace('name="r"', 'name="r" version="1.2"').encode())


@EQUAL_FUZZ
@given(data=st.data())
def test_structural_mutations(data: st.DataObject) -> None:
    assert_same(tree_mutant(data))


@EQUAL_FUZZ
@given(data=byte_mutants())
def test_byte_mutations(data: bytes) -> None:
    assert_same(data)


@pytest.mark.parametrize("cls", [c for c in vars(urdfkit.model).values()
                                 if dataclasses.is_dataclass(c) and isinstance(c, type)
                                 and c.__module__.startswith("urdfkit.model.")
                                 and c not in (urdfkit.model.Robot, urdfkit.model.ShapeSpec,
                                               urdfkit.model.ShapeAttr)],
                         ids=lambda c: c.__name__)
def test_positional_constructor_sets_every_field(cls: type) -> None:
    fields = dataclasses.fields(cls)
    values = [object() for _ in fields]
    made = _construct.positional(cls)(*values)
    assert type(made) is cls
    assert [getattr(made, f.name) for f in fields] == values
    assert not hasattr(made, "__dict__")


def test_positional_constructor_refuses_robot() -> None:
    with pytest.raises(TypeError, match="needs its __init__"):
        _construct.positional(urdfkit.model.Robot)


def test_positional_constructor_of_some_fields_defaults_the_rest() -> None:
    new = _construct.positional(urdfkit.model.Limit, "effort", "velocity", "line")
    made = new(3.0, 4.0, 17)
    assert made == urdfkit.model.Limit(effort=3.0, velocity=4.0)
    assert (made.line, made.lower, made.extras, made.extra_attrib) == (17, None, (), ())


@pytest.mark.parametrize(("names", "message"), [
    (("nonsense",), "has no field 'nonsense'"),
    (("name", "name"), "named twice"),
    (("name",), "Joint.type has no plain default"),
    (("name", "type"), "Joint.origin has no plain default"),  # a default_factory field
])
def test_positional_constructor_refuses_bad_field_lists(names: tuple[str, ...],
                                                        message: str) -> None:
    with pytest.raises(TypeError, match=message):
        _construct.positional(urdfkit.model.Joint, *names)
