"""The format-preserving writer: unedited robots give their file back byte for byte, and
an edit changes only the lines of the edited elements.

Independent references: the file's own bytes; lxml's tree of the file (element tags,
child counts and each element's line span, from ``sourceline`` and the serialized
element's line count); difflib's unified diff of the two texts.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import warnings
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lxml import etree

import urdfkit
from conftest import erd_file, erd_urdfs, load_quiet, loads_quiet
from urdfkit import BadArgumentError, Joint, JointType, Link, Origin
from urdfkit._preserve import decode, tokenize

QUIRKS = Path(__file__).parent / "data" / "quirks"
_WELL_FORMED = [n for n, e in json.loads((QUIRKS / "expectations.json").read_text()).items()
                if "loads" in e["lenient"]]


def _written_bytes(robot: urdfkit.Robot, tmp_path: Path) -> bytes:
    out = tmp_path / "out.urdf"
    urdfkit.dump(robot, out)
    return out.read_bytes()


def _diff(a: str, b: str) -> list[str]:
    return [x for x in difflib.unified_diff(a.splitlines(True), b.splitlines(True), n=0)
            if not x.startswith(("---", "+++", "@@"))]


def _replace_joint(robot: urdfkit.Robot, name: str, **changes: Any) -> urdfkit.Robot:
    return dataclasses.replace(robot, joints=tuple(
        dataclasses.replace(j, **changes) if j.name == name else j for j in robot.joints))


# -- byte-identical round trips --------------------------------------------------------

@pytest.mark.parametrize("path", erd_urdfs(), ids=lambda p: p.parent.parent.name + "/" + p.name)
def test_example_robot_data_round_trips_byte_identically(path: Path, tmp_path: Path) -> None:
    robot = load_quiet(path)
    assert _written_bytes(robot, tmp_path) == path.read_bytes()
    # Every element a copy (equal, not the parsed object): still the file's text.
    copied = dataclasses.replace(
        robot, links=tuple(dataclasses.replace(x) for x in robot.links),
        joints=tuple(dataclasses.replace(x) for x in robot.joints),
        materials=tuple(dataclasses.replace(x) for x in robot.materials))
    assert _written_bytes(copied, tmp_path) == path.read_bytes()


@pytest.mark.parametrize("name", _WELL_FORMED)
def test_quirk_files_round_trip_byte_identically(name: str, tmp_path: Path) -> None:
    path = QUIRKS / f"{name}.urdf"
    robot = load_quiet(path)
    assert _written_bytes(robot, tmp_path) == path.read_bytes()


def _lxml_shape(el: Any) -> tuple[Any, ...]:
    if isinstance(el, etree._Comment):
        return ("c",)
    if isinstance(el, etree._ProcessingInstruction):
        return ("p",)
    return ("e", etree.QName(el).localname, tuple(_lxml_shape(c) for c in el))


def _token_shape(node: Any) -> tuple[Any, ...]:
    if node.kind != "e":
        return (node.kind,)
    local = node.tag.split(":")[-1]
    return ("e", local, tuple(_token_shape(c) for c in node.children if c.kind != "t"))


@pytest.mark.parametrize("path", [*erd_urdfs(), *(QUIRKS / f"{n}.urdf" for n in _WELL_FORMED)],
                         ids=lambda p: p.name)
def test_tokenizer_sees_the_tree_lxml_sees(path: Path) -> None:
    decoded = decode(path.read_bytes())
    assert decoded is not None
    text, encoding = decoded
    assert text.encode(encoding) == path.read_bytes()
    root = tokenize(text)
    # recover: the corpus has an undeclared prefix, which libxml2 otherwise refuses
    reference = etree.parse(str(path), etree.XMLParser(recover=True, resolve_entities=False))
    assert _token_shape(root) == _lxml_shape(reference.getroot())


def test_tokenizer_handles_markup_inside_comments_cdata_pis_and_quotes() -> None:
    text = ('\ufeff<?xml version="1.0"?>\r\n<!DOCTYPE robot [<!ELEMENT robot ANY>]>\r\n'
            '<!-- <link name="not-a-link"/> > -->\r\n'
            "<robot name='r' xmlns:v=\"urn:v\">\r\n\t<?pi a > b?>\r\n"
            "\t<link name='a&amp;b' v:x=\"1 > 0\"><![CDATA[ <not/> ]]></link>\r\n</robot>\r\n")
    root = tokenize(text)
    assert root.tag == "robot"
    assert [c.kind for c in root.children] == ["p", "e"]
    link = root.children[1]
    assert [a[0] for a in link.attrs] == ["name", "v:x"]
    assert [c.kind for c in link.children] == ["t"]  # the CDATA is text, not an element


# -- edits change only their own lines -------------------------------------------------

def test_panda_limit_bump_is_a_one_line_diff() -> None:
    path = erd_file("panda.urdf")
    robot = load_quiet(path)
    original = path.read_text()
    j = robot.joint("panda_joint4")
    assert j.limit is not None and j.limit.upper == -0.0698  # as the file says
    edited = _replace_joint(robot, "panda_joint4",
                            limit=dataclasses.replace(j.limit, upper=0.0))
    out = urdfkit.dumps(edited)
    assert _diff(original, out) == [
        '-        <limit effort="87.0" lower="-3.0718" upper="-0.0698" velocity="2.175"/>\n',
        '+        <limit effort="87.0" lower="-3.0718" upper="0" velocity="2.175"/>\n']
    assert urdfkit.loads(out) == edited


def test_panda_new_link_and_fixed_joint_are_only_added_lines() -> None:
    path = erd_file("panda.urdf")
    robot = load_quiet(path)
    original = path.read_text()
    tool = Link(name="tool")
    joint = Joint(name="tool_joint", type=JointType.FIXED, parent="panda_hand", child="tool",
                  origin=Origin(xyz=(0.0, 0.0, 0.1)))
    edited = dataclasses.replace(robot, links=(*robot.links, tool),
                                 joints=(*robot.joints, joint))
    out = urdfkit.dumps(edited)
    diff = _diff(original, out)
    assert all(x.startswith("+") for x in diff)
    # The file indents by four spaces; the new elements follow the last link and joint.
    assert diff == ['+    <link name="tool"/>\n', '+    <joint name="tool_joint" type="fixed">\n',
                    '+        <origin xyz="0 0 0.1"/>\n', '+        <parent link="panda_hand"/>\n',
                    '+        <child link="tool"/>\n', "+    </joint>\n"]
    lines = out.splitlines()  # panda interleaves links and joints
    last_link = max(i for i, x in enumerate(lines) if x.lstrip().startswith("<link "))
    last_joint = max(i for i, x in enumerate(lines) if x.lstrip().startswith("<joint "))
    assert lines[last_link] == '    <link name="tool"/>'
    assert lines[last_joint] == '    <joint name="tool_joint" type="fixed">'
    assert urdfkit.loads(out) == edited


def test_removed_elements_take_their_lines() -> None:
    text = ('<robot name="r">\n  <link name="a"/>\n  <link name="b"/>  \n'
            '  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>\n'
            '</robot>\n')
    robot = loads_quiet(text)
    edited = dataclasses.replace(robot, links=robot.links[:1], joints=())
    assert urdfkit.dumps(edited) == '<robot name="r">\n  <link name="a"/>\n</robot>\n'


def test_changed_attributes_keep_quotes_order_and_unchanged_spelling() -> None:
    text = ("<robot name='r'>\n\t<link name='a'/>\n\t<link name='b'/>\n"
            "\t<joint type='revolute' name='j'>\n\t\t<parent link='a'/>\n\t\t<child link='b'/>\n"
            "\t\t<origin rpy='0 0 0' xyz='1.50 0 0'/>\n"
            "\t\t<limit velocity='1.0' effort='10.0' upper='1.0' lower='-1.0'/>\n"
            "\t</joint>\n</robot>\n")
    robot = loads_quiet(text)
    j = robot.joint("j")
    assert j.limit is not None
    edited = _replace_joint(robot, "j", limit=dataclasses.replace(j.limit, lower=-2.5),
                            origin=dataclasses.replace(j.origin, rpy=(0.0, 0.0, 0.5)))
    out = urdfkit.dumps(edited)
    assert _diff(text, out) == [
        "-\t\t<origin rpy='0 0 0' xyz='1.50 0 0'/>\n",
        "-\t\t<limit velocity='1.0' effort='10.0' upper='1.0' lower='-1.0'/>\n",
        "+\t\t<origin rpy='0 0 0.5' xyz='1.50 0 0'/>\n",
        "+\t\t<limit velocity='1.0' effort='10.0' upper='1.0' lower='-2.5'/>\n"]
    assert urdfkit.loads(out) == edited


def test_a_new_child_element_uses_the_neighbours_indentation() -> None:
    text = ('<robot name="r">\n   <link name="a"/>\n   <link name="b"/>\n'
            '   <joint name="j" type="continuous">\n      <parent link="a"/>\n'
            '      <child link="b"/>\n   </joint>\n</robot>\n')
    robot = loads_quiet(text)
    edited = _replace_joint(robot, "j", axis=(0.0, 0.0, 1.0))
    out = urdfkit.dumps(edited)
    assert _diff(text, out) == ['+      <axis xyz="0 0 1"/>\n']
    assert urdfkit.loads(out) == edited


def test_crlf_and_utf16_files_keep_their_line_ends_and_encoding(tmp_path: Path) -> None:
    text = ('<?xml version="1.0" encoding="UTF-16"?>\r\n<robot name="r">\r\n'
            '  <link name="bras_\u00e9"/>\r\n</robot>\r\n')
    data = b"\xff\xfe" + text.encode("utf-16-le")
    robot = loads_quiet(data)
    assert _written_bytes(robot, tmp_path) == data
    edited = dataclasses.replace(robot, links=(*robot.links, Link(name="b")))
    got = _written_bytes(edited, tmp_path)
    assert got.startswith(b"\xff\xfe")
    back = got.decode("utf-16")
    assert back == text.replace('\u00e9"/>\r\n', '\u00e9"/>\r\n  <link name="b"/>\r\n')
    assert loads_quiet(got) == edited


def test_code_built_robots_and_the_canonical_style() -> None:
    built = urdfkit.Robot(name="r", links=(Link(name="a"),))
    assert urdfkit.dumps(built) == ('<?xml version="1.0" encoding="utf-8"?>\n<robot name="r">\n'
                                    '  <link name="a"/>\n</robot>\n')
    text = '<robot name="r">\n\n      <link name="a"/><!-- c -->\n</robot>'
    robot = loads_quiet(text)
    assert urdfkit.dumps(robot) == text
    assert urdfkit.dumps(robot, style="canonical") == (
        '<?xml version="1.0" encoding="utf-8"?>\n<robot name="r">\n  <link name="a"/>\n'
        "  <!-- c -->\n</robot>\n")
    with pytest.raises(BadArgumentError) as info:
        urdfkit.dumps(robot, style="pretty")  # type: ignore[arg-type]
    assert info.value.code == "bad-argument"


def test_a_pickled_robot_keeps_its_text() -> None:
    import pickle

    path = erd_file("ur5_robot.urdf")
    robot = load_quiet(path)
    back = pickle.loads(pickle.dumps(robot))
    edited = _replace_joint(back, "shoulder_pan_joint", origin=Origin(xyz=(0.0, 0.0, 0.1)))
    assert len(_diff(path.read_text(), urdfkit.dumps(edited))) == 2


def test_renaming_the_robot_edits_only_its_start_tag() -> None:
    text = "<robot  name='r' version='1.0'>\n  <link name='a'/>\n</robot>\n"
    robot = loads_quiet(text)
    out = urdfkit.dumps(dataclasses.replace(robot, name="s"))
    assert out == "<robot  name='s' version='1.0'>\n  <link name='a'/>\n</robot>\n"


# -- the property: random edits of real robots --------------------------------------------

_ROBOTS = ["panda.urdf", "ur5_robot.urdf", "talos_left_arm.urdf", "kinova.urdf"]
_LOADED: dict[str, urdfkit.Robot] = {}


def _robot(name: str) -> urdfkit.Robot:
    if name not in _LOADED:
        _LOADED[name] = load_quiet(erd_file(name))
    return _LOADED[name]


def _spans(text: str) -> dict[tuple[str, str], tuple[int, int]]:
    """(tag, name) -> (first line, last line) of each top-level element, from lxml: from
    the line after the previous node's ``sourceline`` to the line before the next one's.
    (libxml2 gives the line where a start tag *ends*, and files such as go2 spread their
    start tags over several lines, so a span reaches to its neighbours' lines.)"""
    root = etree.fromstring(text.encode())
    kids = list(root)
    lines = [root.sourceline, *(el.sourceline for el in kids), text.count("\n") + 1]
    out: dict[tuple[str, str], tuple[int, int]] = {}
    for i, el in enumerate(kids):
        if isinstance(el.tag, str) and el.get("name") is not None:
            out.setdefault((el.tag, el.get("name")), (lines[i] + 1, lines[i + 2] - 1))
    return out


_NUM = st.floats(-5, 5, allow_nan=False, allow_infinity=False, width=32).map(float)


@st.composite
def _edits(draw: st.DrawFn) -> tuple[str, urdfkit.Robot, list[tuple[str, str]], bool]:
    """(robot file, edited robot, the (tag, name) of the edited elements, adds elements)."""
    name = draw(st.sampled_from(_ROBOTS))
    robot = _robot(name)
    kind = draw(st.sampled_from(["limit", "origin", "mass", "colour", "add", "remove",
                                 "rename"]))
    if kind == "limit":
        j = draw(st.sampled_from([j for j in robot.joints if j.limit is not None]))
        assert j.limit is not None
        lim = dataclasses.replace(j.limit, upper=draw(_NUM))
        return name, _replace_joint(robot, j.name, limit=lim), [("joint", j.name)], False
    if kind == "origin":
        j = draw(st.sampled_from(robot.joints))
        o = Origin(xyz=(draw(_NUM), draw(_NUM), draw(_NUM)), rpy=j.origin.rpy)
        return name, _replace_joint(robot, j.name, origin=o), [("joint", j.name)], False
    if kind == "mass":
        lk = draw(st.sampled_from([x for x in robot.links if x.inertial is not None]))
        assert lk.inertial is not None
        new = dataclasses.replace(lk, inertial=dataclasses.replace(lk.inertial,
                                                                   mass=abs(draw(_NUM))))
        links = tuple(new if x is lk else x for x in robot.links)
        return name, dataclasses.replace(robot, links=links), [("link", lk.name)], False
    if kind == "colour":
        rgba = (abs(draw(_NUM)) / 5, abs(draw(_NUM)) / 5, abs(draw(_NUM)) / 5, 1.0)
        coloured = [m for m in robot.materials if m.rgba is not None]
        if coloured:
            m = draw(st.sampled_from(coloured))
            mats = tuple(dataclasses.replace(x, rgba=rgba) if x is m else x
                         for x in robot.materials)
            return name, dataclasses.replace(robot, materials=mats), [("material", m.name or "")], \
                False
        lk = draw(st.sampled_from([x for x in robot.links if x.visuals]))
        v = lk.visuals[0]
        mat = dataclasses.replace(v.material, rgba=rgba) if v.material is not None \
            else urdfkit.Material(name="painted", rgba=rgba)
        new = dataclasses.replace(lk, visuals=(dataclasses.replace(v, material=mat),
                                               *lk.visuals[1:]))
        links = tuple(new if x is lk else x for x in robot.links)
        return name, dataclasses.replace(robot, links=links), [("link", lk.name)], False
    if kind == "add":
        parent = draw(st.sampled_from(robot.link_names))
        lk = Link(name="added_link")
        jt = Joint(name="added_joint", type=JointType.FIXED, parent=parent, child="added_link",
                   origin=Origin(xyz=(draw(_NUM), 0.0, 0.0)))
        return name, dataclasses.replace(robot, links=(*robot.links, lk),
                                         joints=(*robot.joints, jt)), [], True
    if kind == "remove":
        leaf = draw(st.sampled_from([x for x in robot.leaves if x != robot.root]))
        j = next(j for j in robot.joints if j.child == leaf)
        return name, dataclasses.replace(
            robot, links=tuple(x for x in robot.links if x.name != leaf),
            joints=tuple(x for x in robot.joints if x is not j)), \
            [("link", leaf), ("joint", j.name)], False
    old = draw(st.sampled_from(robot.link_names))
    new_name = old + "_renamed"
    links = tuple(dataclasses.replace(x, name=new_name) if x.name == old else x
                  for x in robot.links)
    touched = [("link", old)]
    joints = []
    for j in robot.joints:
        if old in (j.parent, j.child):
            touched.append(("joint", j.name))
            j = dataclasses.replace(j, parent=new_name if j.parent == old else j.parent,
                                    child=new_name if j.child == old else j.child)
        joints.append(j)
    return name, dataclasses.replace(robot, links=links, joints=tuple(joints)), touched, False


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_edits())
def test_random_edits_touch_only_the_edited_elements(
        case: tuple[str, urdfkit.Robot, list[tuple[str, str]], bool]) -> None:
    name, edited, touched, adds = case
    original = erd_file(name).read_text()
    out = urdfkit.dumps(edited)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        again = urdfkit.loads(out)
    assert again == edited
    spans = _spans(original)
    allowed = [spans[t] for t in touched]
    a, b = original.splitlines(), out.splitlines()
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, a, b, autojunk=False).get_opcodes():
        if op == "equal":
            continue
        if i2 > i1:  # lines of the file changed or removed: inside an edited element
            assert all(any(lo <= line <= hi for lo, hi in allowed)
                       for line in range(i1 + 1, i2 + 1)), (op, a[i1:i2], b[j1:j2])
        else:  # lines added: new elements, or inside an edited element
            assert adds or any(lo - 1 <= i1 <= hi for lo, hi in allowed), (op, b[j1:j2])
    if not adds and not touched:
        assert out == original
    assert math.isfinite(len(out))


def test_text_given_as_str_is_written_in_its_declared_encoding(tmp_path: Path) -> None:
    text = ('<?xml version="1.0" encoding="ISO-8859-1"?>\n'
            '<robot name="r"><link name="bras_\u00e9"/></robot>\n')
    robot = loads_quiet(text)
    assert urdfkit.dumps(robot) == text
    assert _written_bytes(robot, tmp_path) == text.encode("latin-1")  # as the file says


def test_what_does_not_read_back_is_written_canonically(monkeypatch: pytest.MonkeyPatch
                                                        ) -> None:
    # The merged text is read back before it is trusted.  A robot holding a NaN reads
    # back equal (model equality holds NaN equal to NaN), so its edit is merged; when the
    # read-back check says no (forced here), the canonical text is written instead.
    text = ('<robot name="r">\n  <link name="a"/>\n  <link name="b"/>\n'
            '  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
            '<limit lower="-1" upper="1" effort="nan" velocity="1"/></joint>\n</robot>\n')
    robot = loads_quiet(text)
    assert urdfkit.dumps(robot) == text  # unedited: the text itself
    edited = dataclasses.replace(robot, links=(*robot.links, Link(name="c")))
    merged = urdfkit.dumps(edited)
    assert _diff(text, merged) == ['+  <link name="c"/>\n']
    assert loads_quiet(merged) == edited
    from urdfkit.model import _services

    monkeypatch.setitem(_services._SERVICES, "reads_back", lambda text, robot: False)
    out = urdfkit.dumps(edited)
    assert out == urdfkit.dumps(edited, style="canonical")
    assert out.startswith('<?xml version="1.0" encoding="utf-8"?>\n<robot name="r">\n  <link')


def test_new_elements_take_the_files_quotes() -> None:
    text = "<robot name='r'>\n  <link name='a'/>\n  <link name='b'/>\n</robot>\n"
    robot = loads_quiet(text)
    joint = Joint(name="j", type=JointType.FIXED, parent="a", child="b",
                  origin=Origin(xyz=(1.0, 0.0, 0.0)))
    edited = dataclasses.replace(robot, joints=(joint,))
    out = urdfkit.dumps(edited)
    assert _diff(text, out) == ["+  <joint name='j' type='fixed'>\n", "+    <origin xyz='1 0 0'/>\n",
                                "+    <parent link='a'/>\n", "+    <child link='b'/>\n",
                                "+  </joint>\n"]
    assert loads_quiet(out) == edited


def test_an_element_inserted_first_goes_before_the_first_of_its_kind() -> None:
    text = '<robot name="r">\n  <!-- links -->\n  <link name="a"/>\n</robot>\n'
    robot = loads_quiet(text)
    edited = dataclasses.replace(robot, links=(Link(name="z"), *robot.links))
    out = urdfkit.dumps(edited)
    assert out == '<robot name="r">\n  <!-- links -->\n  <link name="z"/>\n  <link name="a"/>\n</robot>\n'
    assert loads_quiet(out) == edited
