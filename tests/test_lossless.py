"""Whatever an element holds beyond what the spec types is written back where it was.

Every element of a document that uses every typed URDF element gets, in turn, a
vendor attribute, a comment, or a namespaced vendor child.  The document must load
with no new diagnostic, and writing it must put the addition back inside the same
element (found by the same path in the written file), once: no second copy of the
element, and a re-read that reports nothing new and gives the same model.  Both
parser paths (fast and general) must agree on each document.
"""

from __future__ import annotations

import dataclasses
import pickle
import warnings
from typing import Any

import pytest
from lxml import etree

import urdfkit
from _helpers import assert_same

BASE = """<robot name="r" version="1.2">
  <material name="m"><color rgba="1 0 0 1"/><texture filename="t.png"/></material>
  <link name="a">
    <inertial>
      <origin xyz="0 0 1" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual name="v">
      <origin xyz="0 0 1"/>
      <geometry><mesh filename="a.stl" scale="1 1 1"/></geometry>
      <material name="m"/>
    </visual>
    <visual>
      <origin xyz="0 0 1" quat_xyzw="0 0 0 1"/>
      <geometry><box size="1 1 1"/></geometry>
      <material name="q"><color rgba="0 1 0 1"/></material>
    </visual>
    <collision><geometry><cylinder radius="1" length="2"/></geometry></collision>
    <collision><geometry><sphere radius="1"/></geometry></collision>
    <collision><geometry><capsule radius="1" length="2"/></geometry></collision>
  </link>
  <link name="b"/>
  <link name="c"/>
  <joint name="j" type="revolute">
    <origin xyz="0 0 1"/><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <calibration rising="0.1"/><dynamics damping="0.1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1" acceleration="2"/>
    <safety_controller k_velocity="1"/>
  </joint>
  <joint name="k" type="revolute">
    <parent link="b"/><child link="c"/><limit effort="1" velocity="1"/>
    <mimic joint="j" multiplier="2"/>
  </joint>
  <transmission name="t">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
"""

_ROOT = etree.fromstring(BASE)
PATHS = [_ROOT.getroottree().getpath(e) for e in _ROOT.iter()
         if isinstance(e.tag, str) and e is not _ROOT]
# Elements whose text is their value (a child would end it), so only attributes.
_TEXT_VALUED = {"type", "hardwareInterface", "mechanicalReduction"}
CASES = [(p, kind) for p in PATHS for kind in ("attribute", "comment", "vendor child")
         if kind == "attribute" or p.rsplit("/", 1)[-1].split("[")[0] not in _TEXT_VALUED]


def _load(text: str | bytes) -> urdfkit.Robot:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        return urdfkit.loads(text)


def _codes(robot: urdfkit.Robot) -> list[str]:
    return [d.code for d in robot.diagnostics]


def _typed(x: Any) -> Any:
    """The typed content of a model value: everything but kept nodes, unknown attributes
    and lines."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return (type(x).__name__, *((f.name, _typed(getattr(x, f.name)))
                                    for f in dataclasses.fields(x)
                                    if f.compare and f.name not in ("line", "namespaces")
                                    and not f.name.endswith(("extras", "attrib"))))
    if isinstance(x, tuple):
        return tuple(_typed(v) for v in x)
    return x


def _enriched(path: str, kind: str) -> str:
    root = etree.fromstring(BASE)
    el = root.getroottree().xpath(path)[0]
    if kind == "attribute":
        el.set("{urn:vendor}note", "kept")
    elif kind == "comment":
        el.append(etree.Comment(" kept "))
    else:
        etree.SubElement(el, "{urn:vendor}note", {"v": "kept"})
    return etree.tostring(root, encoding="unicode")


def _addition(el: etree._Element, kind: str) -> int:
    """How many copies of the addition ``el`` itself holds."""
    if kind == "attribute":
        return sum(1 for k, v in el.attrib.items() if k == "{urn:vendor}note" and v == "kept")
    if kind == "comment":
        return sum(1 for c in el if isinstance(c, etree._Comment) and c.text == " kept ")
    return sum(1 for c in el if c.tag == "{urn:vendor}note" and c.get("v") == "kept")


def test_base_loads_cleanly() -> None:
    assert _codes(_load(BASE)) == []
    assert len(CASES) > 100


@pytest.mark.parametrize(("path", "kind"), CASES, ids=[f"{p}:{k}" for p, k in CASES])
def test_addition_is_kept_in_place(path: str, kind: str) -> None:
    text = _enriched(path, kind)
    robot = _load(text)
    assert _codes(robot) == [], path
    # The addition does not change what is typed (the element is not set aside as unknown),
    # except for the elements whose text is their value: with attributes, those are kept
    # whole as unknown elements of their parent.
    if path.rsplit("/", 1)[-1].split("[")[0] not in _TEXT_VALUED:
        assert _typed(robot) == _typed(_load(BASE))
    out = urdfkit.dumps(robot, style="canonical")
    written = etree.fromstring(out.encode())
    # Same path, same element: the writer keeps the order of same-named siblings.
    (el,) = written.getroottree().xpath(path, namespaces={"v": "urn:vendor"})
    assert _addition(el, kind) == 1, out
    everywhere = sum(_addition(e, kind) for e in written.iter() if isinstance(e.tag, str))
    assert everywhere == 1, out
    again = _load(out)
    assert again == robot
    assert _codes(again) == []
    assert urdfkit.dumps(again, style="canonical") == out
    assert_same(text.encode())


def test_edited_value_is_written_with_the_kept_children() -> None:
    """The typed value stays the one source of truth: an edit is written, and the
    comment inside the edited element stays with it."""
    robot = _load(_enriched("/robot/joint[1]/limit", "comment"))
    j = robot.joint("j")
    assert j.limit is not None and len(j.limit.extras) == 1
    edited = dataclasses.replace(j, limit=dataclasses.replace(j.limit, upper=0.5))
    robot2 = dataclasses.replace(robot, joints=(edited, *robot.joints[1:]))
    out = urdfkit.dumps(robot2, style="canonical")
    (lim,) = etree.fromstring(out.encode()).xpath("/robot/joint[1]/limit")
    assert lim.get("upper") == "0.5"
    assert _addition(lim, "comment") == 1


ORDERED = """<robot name="r">
  <material name="red"><!-- the signal colour --><color rgba="1 0 0 1"/></material>
  <link name="a">
    <!-- the body -->
    <visual><geometry><box size="1 1 1"/></geometry></visual>
    <!-- its collision -->
    <collision><geometry><box size="1 1 1"/></geometry></collision>
  </link>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="a"/><!-- from a --><child link="b"/><origin xyz="0 0 1"/>
  </joint>
  <transmission name="t">
    <type>transmission_interface/SimpleTransmission</type>
    <actuator name="m"/><!-- drives j --><joint name="j"/>
  </transmission>
</robot>
"""


def _order(text: str, xpath: str) -> list[str]:
    (el,) = etree.fromstring(text.encode()).xpath(xpath)
    return [f"<!--{c.text}-->" if isinstance(c, etree._Comment) else str(c.tag) for c in el]


def test_children_are_written_in_the_file_order() -> None:
    out = urdfkit.dumps(_load(ORDERED), style="canonical")
    assert _order(out, "/robot/link[1]") == [
        "<!-- the body -->", "visual", "<!-- its collision -->", "collision"]
    assert _order(out, "/robot/joint") == ["parent", "<!-- from a -->", "child", "origin"]
    assert _order(out, "/robot/material") == ["<!-- the signal colour -->", "color"]
    assert _order(out, "/robot/transmission") == ["type", "actuator", "<!-- drives j -->",
                                                  "joint"]


def test_an_edit_keeps_the_order_while_it_still_fits() -> None:
    robot = _load(ORDERED)
    j = robot.joint("j")
    moved = dataclasses.replace(j, origin=urdfkit.Origin(xyz=(0.0, 0.0, 2.0)))
    out = urdfkit.dumps(dataclasses.replace(robot, joints=(moved,)), style="canonical")
    assert _order(out, "/robot/joint") == ["parent", "<!-- from a -->", "child", "origin"]
    assert 'xyz="0 0 2"' in out


def test_an_edit_that_changes_the_children_falls_back_to_the_usual_order() -> None:
    """A removed comment or an added visual no longer fits the recorded order: the
    element is written in the usual order, with nothing lost or doubled."""
    robot = _load(ORDERED)
    a = robot.link("a")
    box = urdfkit.Visual(geometry=urdfkit.Box(size=(2.0, 2.0, 2.0)))
    for link in (dataclasses.replace(a, extras=a.extras[:1]),
                 dataclasses.replace(a, visuals=(*a.visuals, box))):
        out = urdfkit.dumps(dataclasses.replace(robot, links=(link, robot.links[1])), style="canonical")
        kids = _order(out, "/robot/link[1]")
        assert kids == ["visual"] * len(link.visuals) + ["collision"] + [
            x.xml for x in link.extras]
        assert _load(out).link("a") == link


NESTED = """<robot name="r">
  <link name="a"/>
  <gazebo reference="a">
    <material>Gazebo/Red</material>

    <plugin name="p" filename="x.so">
      <!-- a note -->
      <rate>  100 </rate>
    </plugin>
  </gazebo>
</robot>
"""


def test_kept_elements_keep_their_inner_whitespace() -> None:
    # The gazebo block, as the file writes it (from "<gazebo" to "</gazebo>").
    start = NESTED.index("<gazebo")
    block = NESTED[start:NESTED.index("</gazebo>") + len("</gazebo>")]
    robot = urdfkit.loads(NESTED)
    (gz,) = [x for x in robot.extras if x.tag == "gazebo"]
    assert gz.xml == block
    assert etree.tostring(gz.element(), encoding="unicode", with_tail=False) == block
    assert gz.line == 3 and gz.get("reference") == "a"
    assert block in urdfkit.dumps(robot)
    assert pickle.loads(pickle.dumps(robot)).extras == robot.extras
