"""The writer never emits XML its own reader rejects.

Names and texts are drawn from the whole of Unicode (lone surrogates, control characters,
U+FFFE and U+FFFF included, plus XML's own special characters).  Whatever ``dumps``
returns, ``loads`` reads, with the names as they were; what it refuses, it refuses with
``xml-char`` before writing anything, and only when a string holds a character that XML
1.0 (section 2.2) cannot hold.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import urdfkit
from conftest import loads_quiet
from urdfkit import JointType
from urdfkit.dh import DHTable, to_robot
from urdfkit.errors import XML_CHAR, BadArgumentError


def _xml_ok(ch: str) -> bool:
    """XML 1.0's Char production, written out from the spec (independent of the code)."""
    c = ord(ch)
    return (c in (0x9, 0xA, 0xD) or 0x20 <= c <= 0xD7FF or 0xE000 <= c <= 0xFFFD
            or 0x10000 <= c <= 0x10FFFF)


_SPECIAL = ["\x00", "\x01", "\x08", "\x0b", "\x1f", "\x7f", "\x85", "\ufffe", "\uffff",
            "\ud800", "\udcff", "\t", "\n", "&", "<", ">", '"', "'", "]]>", "--", "&amp;",
            "\U0010ffff", "\ufeff", " "]
# hypothesis's characters() never draws surrogates, so lone surrogates come separately.
any_char = (st.characters(min_codepoint=0, max_codepoint=0x10FFFF, exclude_categories=())
            | st.integers(0xD800, 0xDFFF).map(chr))
strings = st.lists(any_char | st.sampled_from(_SPECIAL), min_size=1, max_size=8).map("".join)
# The reader keeps a carriage return in an attribute only as a reference, which the writer
# writes; in a name a bare "\r" is fine too.  Names must be non-empty to be names at all.
names = strings.filter(lambda s: s.strip() != "")


@st.composite
def robots(draw: st.DrawFn) -> tuple[urdfkit.Robot, list[str]]:
    link_names = draw(st.lists(names, min_size=2, max_size=4, unique=True))
    mat = draw(names)
    texts: list[str] = [*link_names, mat]
    links = []
    for i, ln in enumerate(link_names):
        visuals: tuple[urdfkit.Visual, ...] = ()
        if i == 0:
            fn = draw(strings)
            vname = draw(names)
            texts += [fn, vname]
            visuals = (urdfkit.Visual(name=vname, geometry=urdfkit.Mesh(filename=fn),
                                      material=urdfkit.Material(name=mat)),)
        links.append(urdfkit.Link(name=ln, visuals=visuals))
    joints = []
    for parent, child in itertools.pairwise(link_names):
        jn = draw(names)
        texts.append(jn)
        joints.append(urdfkit.Joint(name=jn, type=JointType.CONTINUOUS, parent=parent,
                                    child=child, axis=(0.0, 0.0, 1.0)))
    rname = draw(names)
    texture = draw(strings)
    texts += [rname, texture]
    robot = urdfkit.Robot(name=rname, links=tuple(links), joints=tuple(joints),
                          materials=(urdfkit.Material(name=mat, rgba=(1.0, 0.0, 0.0, 1.0),
                                                      texture=texture),))
    return robot, texts


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(robots())
def test_whatever_dumps_returns_loads_reads(case: tuple[urdfkit.Robot, list[str]]) -> None:
    robot, texts = case
    writable = all(_xml_ok(ch) for s in texts for ch in s)
    try:
        text = urdfkit.dumps(robot)
    except BadArgumentError as err:
        assert err.code == XML_CHAR
        assert not writable, f"refused a writable robot: {err}"
        return
    assert writable, "wrote a character XML 1.0 cannot hold"
    back = loads_quiet(text)
    assert back.name == robot.name
    assert [lk.name for lk in back.links] == [lk.name for lk in robot.links]
    assert [j.name for j in back.joints] == [j.name for j in robot.joints]
    mesh = back.links[0].visuals[0].geometry
    assert isinstance(mesh, urdfkit.Mesh)
    assert mesh.filename == robot.links[0].visuals[0].geometry.filename  # type: ignore[union-attr]
    assert back.materials[0].texture == robot.materials[0].texture


@pytest.mark.parametrize("bad", ["a\x01b", "a\ufffe", "a\uffff", "\ud800", "x\x00"])
def test_refused_before_anything_is_written(tmp_path: Path, bad: str) -> None:
    robot = urdfkit.Robot(name="r", links=(urdfkit.Link(name=bad),))
    target = tmp_path / "r.urdf"
    target.write_bytes(b"the user's file")
    with pytest.raises(BadArgumentError) as info:
        urdfkit.dump(robot, target)
    assert info.value.code == XML_CHAR
    assert f"U+{ord(next(c for c in bad if not _xml_ok(c))):04X}" in str(info.value)
    assert "line 3" in str(info.value)  # declaration, <robot>, then the link
    assert target.read_bytes() == b"the user's file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.urdf"]


@settings(max_examples=60, deadline=None)
@given(st.lists(names, min_size=1, max_size=3, unique=True))
def test_dh2urdf_names_write_or_refuse(joint_names: list[str]) -> None:
    """Joint names from a DH table: the URDF made from it is written and read, or refused
    with xml-char when a name holds a character XML cannot hold."""
    rows = [{"joint": n, "type": "R", "theta": 0.0, "d": 0.1, "a": 0.2, "alpha": 0.0}
            for n in joint_names]
    doc = json.dumps({"convention": "standard", "rows": rows})
    # JSON joins a lone high and a lone low surrogate written in turn into one character
    # (\ud800\udc00 is U+10000): the names are what the table's JSON reads back as.
    joint_names = [r["joint"] for r in json.loads(doc)["rows"]]
    table = DHTable.from_json(doc)
    robot = to_robot(table, "dh")
    writable = all(_xml_ok(ch) for n in joint_names for ch in n)
    try:
        text = urdfkit.dumps(robot)
    except BadArgumentError as err:
        assert err.code == XML_CHAR and not writable
        return
    assert writable
    back = loads_quiet(text)
    assert [j.name for j in back.joints if j.name in joint_names] == joint_names


def test_dh2urdf_cli_refuses_a_control_character(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    from urdfkit.cli import main

    table = tmp_path / "t.json"
    table.write_text(json.dumps({"convention": "standard", "rows": [
        {"joint": "j\u0001", "type": "R", "theta": 0.0, "d": 0.1, "a": 0.2, "alpha": 0.0}]}))
    out = tmp_path / "r.urdf"
    capsys.readouterr()
    assert main(["dh2urdf", str(table), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "[xml-char]" in err and "t.json" in err and "U+0001" in err
    assert not out.exists()
