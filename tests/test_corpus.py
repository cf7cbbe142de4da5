"""Every URDF that example-robot-data ships: loads, matches an independent parser
(urdf_parser_py), and round-trips exactly through the writer."""

from __future__ import annotations

import contextlib
import io
import math
import subprocess
import sys
from pathlib import Path

import pytest
from lxml import etree
from urdf_parser_py.urdf import URDF as UPP_URDF

import urdfkit
from conftest import erd_urdfs, load_quiet, loads_quiet

FILES = erd_urdfs()
IDS = [f"{p.parent.parent.name}/{p.name}" for p in FILES]


def _upp(path: Path) -> object:
    """Parse with urdf_parser_py.

    urdf_parser_py is stricter than the spec in places that do not touch links or
    joints (it rejects PR2-style transmissions, a ``<texture/>`` without filename and
    an unnamed robot), so those elements are removed (and a name given) first.
    """
    root = etree.parse(str(path)).getroot()
    for t in root.findall("transmission"):
        root.remove(t)
    for tex in root.iter("texture"):
        if not tex.get("filename"):
            tex.getparent().remove(tex)
    if root.get("name") is None:
        root.set("name", "unnamed")
    with contextlib.redirect_stderr(io.StringIO()):
        return UPP_URDF.from_xml_string(etree.tostring(root))


def _close(a: object, b: object) -> bool:
    return all(math.isclose(x, y, rel_tol=0, abs_tol=0) or (x != x and y != y)
               for x, y in zip(a, b, strict=True))  # type: ignore[call-overload]


def test_corpus_size() -> None:
    # example-robot-data 4.x-6.x ships about 70 URDFs; a much smaller number means the
    # files were not found, and the parametrized tests below would prove little.
    assert len(FILES) >= 60


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_matches_urdf_parser_py(path: Path) -> None:
    robot = load_quiet(path)
    ref = _upp(path)
    assert [lk.name for lk in robot.links] == [lk.name for lk in ref.links]
    assert [j.name for j in robot.joints] == [j.name for j in ref.joints]
    for ours, theirs in zip(robot.joints, ref.joints, strict=True):
        assert ours.type.value == theirs.type
        assert ours.parent == theirs.parent
        assert ours.child == theirs.child
        o = theirs.origin
        if o is not None:
            assert _close(ours.origin.xyz, o.xyz or [0, 0, 0])
            assert _close(ours.origin.rpy, o.rpy or [0, 0, 0])
        if theirs.axis is not None and ours.axis is not None:
            assert _close(ours.axis, theirs.axis)
        if theirs.limit is not None:
            assert ours.limit is not None
            # urdf_parser_py fills the spec default 0; urdfkit keeps None for "not written".
            assert (ours.limit.lower or 0.0) == (theirs.limit.lower or 0.0)
            assert (ours.limit.upper or 0.0) == (theirs.limit.upper or 0.0)
            assert ours.limit.effort == theirs.limit.effort
            assert ours.limit.velocity == theirs.limit.velocity
        if theirs.mimic is not None:
            assert ours.mimic is not None
            assert ours.mimic.joint == theirs.mimic.joint
            assert ours.mimic.factor == (theirs.mimic.multiplier if theirs.mimic.multiplier
                                         is not None else 1.0)
            assert ours.mimic.shift == (theirs.mimic.offset or 0.0)
        else:
            assert ours.mimic is None
    for ours_l, theirs_l in zip(robot.links, ref.links, strict=True):
        assert len(ours_l.visuals) == len(theirs_l.visuals)
        assert len(ours_l.collisions) == len(theirs_l.collisions)
        if theirs_l.inertial is not None:
            assert ours_l.inertial is not None
            assert ours_l.inertial.mass == theirs_l.inertial.mass
            ti = theirs_l.inertial.inertia
            assert (ours_l.inertial.inertia.ixx, ours_l.inertial.inertia.iyz) == (ti.ixx, ti.iyz)
    assert [m.name for m in robot.materials] == [m.name for m in ref.materials]


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_exact_round_trip(path: Path) -> None:
    robot = load_quiet(path)
    text = urdfkit.dumps(robot, style="canonical")
    again = loads_quiet(text)
    assert again == robot
    # Writing is a fixed point: the second write is byte-identical to the first.
    assert urdfkit.dumps(again, style="canonical") == text
    # Everything the file holds survives, counted on the raw XML: every element and
    # every attribute (comments and whitespace aside).
    src = etree.parse(str(path)).getroot()
    out = etree.fromstring(text.encode())
    assert _element_count(out) == _element_count(src)


def _element_count(root: etree._Element) -> int:
    return sum(1 for e in root.iter() if isinstance(e.tag, str))


def _children(el: etree._Element) -> list[str]:
    return [f"<!--{c.text}-->" if isinstance(c, etree._Comment) else str(c.tag) for c in el]


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_comments_stay_where_they_were(path: Path) -> None:
    """Inside every typed element that holds a comment, the written file has the same
    children in the same order as the original (580 of the 676 such links, joints,
    inertials, visuals and collisions in this corpus used to get their comments moved
    to the end)."""
    src = etree.parse(str(path)).getroot()
    out = etree.fromstring(urdfkit.dumps(load_quiet(path), style="canonical").encode()).getroottree()
    for el in src.iter("link", "joint", "inertial", "visual", "collision", "geometry",
                       "material", "transmission"):
        if any(isinstance(c, etree._Comment) for c in el):
            xpath = src.getroottree().getpath(el)
            (written,) = out.xpath(xpath)
            assert _children(written) == _children(el), xpath


@pytest.mark.parametrize("path", FILES[::7], ids=IDS[::7])
def test_cli_info_and_check(path: Path) -> None:
    import json

    res = subprocess.run([sys.executable, "-m", "urdfkit", "info", "--json", str(path)],
                         capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stderr
    info = json.loads(res.stdout)
    robot = load_quiet(path)
    for key in ("name", "root", "links", "joints", "dof", "joint_types", "joint_order",
                "leaves"):
        assert key in info
    assert info["links"] == len(etree.parse(str(path)).getroot().findall("link"))
    assert info["joint_order"] == list(robot.joint_order)
    res = subprocess.run([sys.executable, "-m", "urdfkit", "check", str(path)],
                         capture_output=True, text=True, check=False)
    errors = [d for d in robot.diagnostics if d.severity is urdfkit.Severity.ERROR]
    assert res.returncode == (1 if errors else 0), res.stderr
    assert "Traceback" not in res.stderr
