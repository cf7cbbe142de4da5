"""Lenient loading: what the kinematics do not need never stops a load.

Each test builds a minimal URDF text here.  The rule under test (docs/errors.md,
"What can be fatal"): a value that cannot be typed in an element the kinematic
structure does not need (a visual, collision, inertial, colour, dynamics,
calibration, safety controller, a fixed joint's limit, a transmission's reduction)
is an error-severity, non-fatal diagnostic, and the element is kept exactly as
written; in a joint's type, origin, axis, movable-joint limit or mimic it is fatal.
Also: stray text is kept and reported, ``check`` reports every problem of a
document, and malformed XML names the line where the open element began.
"""

from __future__ import annotations

import re
import warnings

import pytest

import urdfkit
from urdfkit import Severity, URDFError, URDFWarning
from urdfkit.model import Actuator

ROBOT = """<robot name="r">
  <link name="base"/>
  <link name="arm">
{link}
  </link>
  <joint name="j" type="{jtype}">
    <parent link="base"/>
    <child link="arm"/>
{joint}
  </joint>
{rest}
</robot>
"""
LIMIT = '    <limit lower="-1" upper="1" effort="10" velocity="1"/>'
BOX = '<collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision>'


def doc(link: str = BOX, joint: str = LIMIT, rest: str = "", jtype: str = "revolute") -> str:
    return ROBOT.format(link=link, joint=joint, rest=rest, jtype=jtype)


def lenient(text: str) -> urdfkit.Robot:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        return urdfkit.loads(text)


def only(robot: urdfkit.Robot, code: str) -> urdfkit.Diagnostic:
    found = [d for d in robot.diagnostics if d.code == code]
    assert len(found) == 1, robot.diagnostics
    return found[0]


# -- 1. the two real-world values ------------------------------------------------

MECH = "<mechanicalReduction>reduction</mechanicalReduction>"
TRANSMISSION = f"""  <transmission name="t">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="motor">
      <hardwareInterface>EffortJointInterface</hardwareInterface>
      {MECH}
    </actuator>
  </transmission>"""


def test_word_as_mechanical_reduction_loads_kept_as_written() -> None:
    text = doc(rest=TRANSMISSION)
    robot = lenient(text)
    d = only(robot, "bad-number")
    assert d.severity is Severity.ERROR and not d.fatal and d.kept
    assert d.line == text.splitlines().index(f"      {MECH}") + 1
    assert "kept as written" in d.message
    t = robot.transmissions[0]
    (act,) = t.actuators
    assert isinstance(act, Actuator) and act.name == "motor"
    assert act.mechanical_reduction is None
    assert act.hardware_interfaces == ("EffortJointInterface",)  # the rest stays typed
    assert [x.xml for x in act.extras] == [MECH]  # the element itself, byte for byte
    assert t.joints[0].name == "j" and t.type == "transmission_interface/SimpleTransmission"
    assert robot.joint("j").limit is not None and robot.link("arm").collisions
    out = urdfkit.dumps(robot, style="canonical")
    assert MECH in out
    assert lenient(out) == robot  # and it reads back to the same model
    with pytest.raises(URDFError) as info:
        urdfkit.loads(text, strict=True)
    assert info.value.diagnostics[0].code == "bad-number"


def test_transmission_level_reduction_kept_in_place() -> None:
    rest = ('  <transmission name="t"><type>x</type><mechanicalReduction>fifty'
            '</mechanicalReduction><joint name="j"/></transmission>')
    robot = lenient(doc(rest=rest))
    t = robot.transmissions[0]
    assert t.mechanical_reduction is None and t.joints[0].name == "j"
    assert [x.xml for x in t.extras] == ["<mechanicalReduction>fifty</mechanicalReduction>"]
    out = urdfkit.dumps(robot, style="canonical")
    # in place: after <type>, before <joint>, as in the file
    assert out.index("<type>x</type>") < out.index("fifty") < out.index('<joint name="j"/>')


MESH_VISUAL = ('<visual><origin xyz="0 0 1"/><geometry><mesh filename="package://p/m.stl" '
               'scale="1 1 1 1"/></geometry></visual>')


def test_four_value_mesh_scale_loads_kept_as_written() -> None:
    text = doc(link=f"    {MESH_VISUAL}\n    {BOX}")
    robot = lenient(text)
    d = only(robot, "bad-count")
    assert d.severity is Severity.ERROR and not d.fatal
    assert d.path == "/robot/link[@name='arm']/visual/geometry/mesh/@scale"
    assert d.line == 4
    arm = robot.link("arm")
    assert arm.visuals == ()  # not typed with a made-up scale
    assert [x.xml for x in arm.extras] == [MESH_VISUAL]  # byte for byte
    (col,) = arm.collisions  # the rest of the link is typed
    assert col.geometry is not None and col.geometry.size == (0.1, 0.2, 0.3)  # type: ignore[union-attr]
    out = urdfkit.dumps(robot, style="canonical")
    assert MESH_VISUAL in out
    assert out.index("scale=") < out.index("<collision>")  # in its place, before the collision
    assert lenient(out) == robot
    with pytest.raises(URDFError) as info:
        urdfkit.loads(text, strict=True)
    assert info.value.diagnostics[0].code == "bad-count"


@pytest.mark.parametrize(("where", "body", "code"), [
    ("collision", '<collision><origin xyz="0 0,5 0"/><geometry><box size="1 1 1"/>'
                  '</geometry></collision>', "bad-number"),
    ("visual", '<visual><geometry><box/></geometry></visual>', "missing-attribute"),
    ("visual", '<visual><geometry><cylinder radius="0.1"/></geometry></visual>',
     "missing-attribute"),
    ("inertial", '<inertial><mass value="heavy"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" '
                 'iyz="0" izz="1"/></inertial>', "bad-number"),
    ("inertial", '<inertial><origin xyz="0 0"/><mass value="1"/><inertia ixx="1" ixy="0" '
                 'ixz="0" iyy="1" iyz="0" izz="1"/></inertial>', "bad-count"),
])
def test_bad_value_in_a_link_part_keeps_that_part(where: str, body: str, code: str) -> None:
    text = doc(link=f"    {body}\n    {BOX}")
    robot = lenient(text)
    d = only(robot, code)
    assert not d.fatal and d.severity is Severity.ERROR
    arm = robot.link("arm")
    assert [x.xml for x in arm.extras] == [body]
    assert arm.inertial is None and len(arm.collisions) == 1
    assert body in urdfkit.dumps(robot, style="canonical")
    with pytest.raises(URDFError):
        urdfkit.loads(text, strict=True)


def test_bad_colour_keeps_the_colour_and_types_the_material() -> None:
    color = '<color rgba="1 0 0 1 1"/>'
    rest = f'  <material name="red">{color}<texture filename="t.png"/></material>'
    robot = lenient(doc(rest=rest))
    d = only(robot, "bad-count")
    assert not d.fatal
    (m,) = robot.materials
    assert m.name == "red" and m.rgba is None and m.texture == "t.png"
    assert [x.xml for x in m.extras] == [color]
    out = urdfkit.dumps(robot, style="canonical")
    assert out.index(color) < out.index("t.png")  # written back first, where it was


@pytest.mark.parametrize("part", [
    '<dynamics damping="low" friction="0"/>',
    '<calibration rising="r"/>',
    '<safety_controller k_velocity="1,5" k_position="2"/>',
])
def test_bad_joint_part_outside_kinematics_is_kept(part: str) -> None:
    text = doc(joint=f"{LIMIT}\n    {part}")
    robot = lenient(text)
    d = only(robot, "bad-number")
    assert not d.fatal
    j = robot.joint("j")
    assert j.dynamics is None and j.calibration is None and j.safety_controller is None
    assert j.limit is not None and j.limit.upper == 1.0  # the kinematics stay typed
    assert [x.xml for x in j.extras] == [part]
    assert part in urdfkit.dumps(robot, style="canonical")
    assert lenient(urdfkit.dumps(robot, style="canonical")) == robot


def test_limit_of_a_fixed_joint_is_kept_but_of_a_revolute_joint_is_fatal() -> None:
    bad = '<limit lower="-1" upper="one" effort="1" velocity="1"/>'
    robot = lenient(doc(joint=f"    {bad}", jtype="fixed"))
    assert not only(robot, "bad-number").fatal
    assert robot.joint("j").limit is None
    assert [x.xml for x in robot.joint("j").extras] == [bad]
    with pytest.raises(URDFError) as info:
        lenient(doc(joint=f"    {bad}", jtype="revolute"))
    assert [d.code for d in info.value.diagnostics if d.fatal] == ["bad-number"]


@pytest.mark.parametrize(("joint", "code"), [
    ('    <origin xyz="0 0 0,1"/>\n' + LIMIT, "bad-number"),
    ('    <origin rpy="0 0"/>\n' + LIMIT, "bad-count"),
    ('    <axis xyz="0 0 one"/>\n' + LIMIT, "bad-number"),
    ('    <axis xyz="0 1"/>\n' + LIMIT, "bad-count"),
    ('    <limit lower="-1" upper="1" effort="lots" velocity="1"/>', "bad-number"),
    ('    <limit lower="-1,0" upper="1" effort="1" velocity="1"/>', "bad-number"),
    (LIMIT + '\n    <mimic joint="j0" multiplier="two"/>', "bad-number"),
    (LIMIT + '\n    <mimic multiplier="2"/>', "missing-attribute"),
])
def test_bad_value_the_kinematics_need_is_fatal(joint: str, code: str) -> None:
    text = doc(joint=joint)
    with pytest.raises(URDFError) as info:
        lenient(text)
    fatal = [d for d in info.value.diagnostics if d.fatal]
    assert [d.code for d in fatal] == [code]
    assert fatal[0].path.startswith("/robot/joint[@name='j']/")
    tag = fatal[0].path.split("/")[3]  # origin, axis, limit or mimic
    assert fatal[0].line is not None and f"<{tag} " in text.splitlines()[fatal[0].line - 1]
    # urdfkit.check returns the same diagnostics rather than raising
    assert urdfkit.check(text, text=True) == list(info.value.diagnostics)


def test_unknown_joint_type_stays_fatal() -> None:
    with pytest.raises(URDFError) as info:
        lenient(doc(jtype="hinge"))
    assert info.value.diagnostics[0].code == "unknown-joint-type"


# -- 2. stray text -------------------------------------------------------------

STRAY = """<robot name="r">
  <link name="base"/>
  <link name="arm">name="arm">
    <collision>
      <geometry><box size="1 1 1"/></geometry> leftover &amp; more
    </collision>
  </link>
  <joint name="j" type="fixed"><parent link="base"/><child link="arm"/></joint>
</robot>
"""


def test_stray_text_is_kept_in_place_and_reported() -> None:
    robot = lenient(STRAY)
    stray = [d for d in robot.diagnostics if d.code == "stray-text"]
    assert [(d.line, d.path, d.severity) for d in stray] == [
        (3, "/robot/link[@name='arm']/text()", Severity.WARNING),
        (5, "/robot/link[@name='arm']/collision/text()", Severity.WARNING)]
    assert "'name=\"arm\">'" in stray[0].message and not stray[0].fatal
    arm = robot.link("arm")
    assert arm.collisions[0].geometry is not None  # still typed
    assert [x.xml for x in arm.extras] == ['name="arm">']
    assert [x.tag for x in arm.extras] == ["!text"]
    assert [x.xml for x in arm.collisions[0].extras] == ["leftover &amp; more"]
    out = urdfkit.dumps(robot, style="canonical")
    lines = [ln.strip() for ln in out.splitlines()]
    # written back where it was: first in the link, and after the collision's geometry
    assert lines[lines.index('<link name="arm">') + 1] == 'name="arm">'
    assert lines.index("leftover &amp; more") == lines.index("</geometry>") + 1
    again = lenient(out)
    assert again == robot
    assert [d.code for d in again.diagnostics] == ["stray-text", "stray-text"]
    with pytest.raises(URDFError) as info:
        urdfkit.loads(STRAY, strict=True)
    assert info.value.diagnostics[0].code == "stray-text"


def test_whitespace_only_text_is_not_stray() -> None:
    text = doc(link="  \t\n    " + BOX + "\n\n  ")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = urdfkit.loads(text)
    assert robot.diagnostics == () and robot.link("arm").extras == ()


def test_text_of_kept_and_text_valued_elements_is_not_stray() -> None:
    rest = ('  <gazebo reference="arm">some <b>vendor</b> text</gazebo>\n'
            '  <transmission name="t"><type>x</type><joint name="j"><hardwareInterface>hw'
            '</hardwareInterface></joint></transmission>')
    robot = lenient(doc(rest=rest))
    assert [d.code for d in robot.diagnostics] == []


def test_stray_text_in_leaves_and_joints() -> None:
    joint = ('    <origin xyz="0 0 1">o</origin>\n    <axis xyz="0 0 1">a</axis>\n'
             + LIMIT + "\n    after the limit")
    robot = lenient(doc(joint=joint))
    j = robot.joint("j")
    assert [x.xml for x in j.origin.extras] == ["o"] and [x.xml for x in j.axis_extras] == ["a"]
    assert [x.xml for x in j.extras] == ["after the limit"]
    assert j.origin.xyz == (0.0, 0.0, 1.0) and j.axis == (0.0, 0.0, 1.0)
    stray = [(d.line, d.path) for d in robot.diagnostics if d.code == "stray-text"]
    assert stray == [(9, "/robot/joint[@name='j']/origin/text()"),
                     (10, "/robot/joint[@name='j']/axis/text()"),
                     (12, "/robot/joint[@name='j']/text()")]  # in document order
    assert lenient(urdfkit.dumps(robot, style="canonical")) == robot


def test_stray_text_after_a_multiline_last_child_is_located() -> None:
    # "tail text" follows </visual> on line 8; the visual spans lines 4-8, so the line is
    # counted through the visual's own text, which the file writes over five lines.
    text = ('<robot name="r">\n  <link name="base"/>\n  <link name="arm">\n    <visual>\n'
            '      <geometry>\n        <box size="1 1 1"/>\n      </geometry>\n'
            '    </visual> tail text\n  </link>\n'
            '  <joint name="j" type="fixed"><parent link="base"/><child link="arm"/></joint>\n'
            '</robot>\n')
    robot = lenient(text)
    stray = [(d.line, d.path) for d in robot.diagnostics if d.code == "stray-text"]
    assert stray == [(8, "/robot/link[@name='arm']/text()")]


# -- 3. check reports everything --------------------------------------------------

MANY = """<robot name="r">
  <link name="base"/>
  <link name="arm"/>
  <joint name="a" type="revolute"><origin xyz="0 0,1 0"/><parent link="base"/>
    <child link="arm"/></joint>
  <joint name="b" type="hinge"><parent link="base"/><child link="hand"/></joint>
  <link name="arm"/>
  <joint name="c" type="fixed"><child link="tool"/></joint>
  <link name="tool"><visual><geometry><mesh filename="m.stl" scale="1"/></geometry></visual>
  </link>
</robot>
"""


def test_check_reports_every_problem_in_document_order() -> None:
    diags = urdfkit.check(MANY, text=True)
    got = [(d.line, d.code) for d in diags]
    # Found by hand: joint a's origin (line 4) and its missing limit, joint b's type (6),
    # the second link "arm" (7), joint c's missing parent (8), the mesh scale (9, kept);
    # then the whole-document checks: b names a link "hand" nobody defines.
    assert got == [(4, "bad-number"), (4, "missing-limit"), (6, "unknown-joint-type"),
                   (7, "duplicate-link"), (8, "missing-parent"), (9, "bad-count"),
                   (6, "unknown-link")]
    fatal = [d.code for d in diags if d.fatal]
    assert fatal == ["bad-number", "unknown-joint-type", "duplicate-link"]  # >= 3, independent
    with pytest.raises(URDFError) as info:
        lenient(MANY)
    assert list(info.value.diagnostics) == diags  # loading raises with all of them


def test_check_cli_prints_every_problem(tmp_path: object, capsys: pytest.CaptureFixture[str]
                                       ) -> None:
    from pathlib import Path

    from urdfkit.cli import main

    path = Path(str(tmp_path)) / "many.urdf"
    path.write_text(MANY, encoding="utf-8")
    code = main(["check", str(path)])
    err = capsys.readouterr().err
    assert code == 1
    for needle in ("[bad-number]", "[unknown-joint-type]", "[duplicate-link]",
                   "[missing-parent]", "[unknown-link]"):
        assert needle in err
    assert "Traceback" not in err


# -- 4. malformed XML: where the element was opened ----------------------------------

def test_unclosed_element_names_its_opening_line() -> None:
    text = ('<robot name="r">\n  <link name="a"/>\n  <link name="b">\n'
            '    <visual><geometry><box size="1 1 1"/></geometry></visual>\n</robot>\n')
    (d,) = urdfkit.check(text, text=True)
    assert d.code == "xml-syntax" and d.fatal
    assert d.line == 5  # where libxml2 noticed: </robot>
    assert re.search(r"<link> opened on line 3 is not closed before </robot>", d.message)


def test_document_ending_inside_an_element_names_its_opening_line() -> None:
    text = '<robot name="r">\n  <link name="a"/>\n  <link name="b">\n'
    (d,) = urdfkit.check(text, text=True)
    assert d.code == "xml-syntax"
    assert "<link> opened on line 3 is never closed" in d.message


def test_whitespace_in_a_leaf_is_not_stray_and_text_in_a_visual_material_is() -> None:
    link = ('<visual><origin xyz="0 0 1">  </origin><geometry><box size="1 1 1"/></geometry>'
            '<material name="m">junk<color rgba="1 0 0 1"/></material></visual>')
    robot = lenient(doc(link=link))
    (d,) = robot.diagnostics
    assert (d.code, d.path) == ("stray-text",
                              "/robot/link[@name='arm']/visual/material[@name='m']/text()")
    v = robot.link("arm").visuals[0]
    assert v.origin.extras == () and v.origin.xyz == (0.0, 0.0, 1.0)
    assert v.material is not None and v.material.rgba == (1.0, 0.0, 0.0, 1.0)
    assert [x.xml for x in v.material.extras] == ["junk"]
