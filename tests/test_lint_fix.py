"""The typo lint (``unknown-element``, ``unknown-attribute``) and ``fix``: one test per
repaired code.

Expected texts are written by hand: the one line each repair should change, and what
it should say (e.g. the axis 0 3 4 normalized is 0 0.6 0.8, a 3-4-5 triangle).
"""

from __future__ import annotations

import difflib
import json
import warnings
from pathlib import Path

import pytest

import urdfkit
from conftest import erd_urdfs, load_quiet, loads_quiet
from urdfkit.cli import main
from urdfkit.parse.fix import FIXABLE


def _codes(robot: urdfkit.Robot) -> list[str]:
    return [d.code for d in robot.diagnostics]


def _diff(a: str, b: str) -> list[str]:
    return [x for x in difflib.unified_diff(a.splitlines(True), b.splitlines(True), n=0)
            if not x.startswith(("---", "+++", "@@"))]


def _doc(joint_body: str, *, head: str = '<robot name="r">', top: str = "",
         jtype: str = "revolute", decl: str = "") -> str:
    return (f"{decl}{head}\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n{top}"
            f"  <joint name=\"j\" type=\"{jtype}\">\n    <parent link=\"a\"/>\n"
            f"    <child link=\"b\"/>\n{joint_body}  </joint>\n</robot>\n")


_LIMIT = '    <limit lower="-1" upper="1" effort="1" velocity="1"/>\n'

# (code, document, the line it has, the line it should have after fix; None: removed)
CASES = [
    ("bad-rgba", _doc(_LIMIT, top='  <material name="m"><color rgba="1 0 0"/></material>\n'),
     '  <material name="m"><color rgba="1 0 0"/></material>',
     '  <material name="m"><color rgba="1 0 0 1"/></material>'),
    ("joint-type-case", _doc(_LIMIT, jtype="Revolute"),
     '  <joint name="j" type="Revolute">', '  <joint name="j" type="revolute">'),
    ("limit-order", _doc('    <limit lower="1" upper="-0.5" effort="1" velocity="1"/>\n'),
     '    <limit lower="1" upper="-0.5" effort="1" velocity="1"/>',
     '    <limit lower="-0.5" upper="1" effort="1" velocity="1"/>'),
    ("non-unit-axis", _doc('    <axis xyz="0 3 4"/>\n' + _LIMIT),
     '    <axis xyz="0 3 4"/>', '    <axis xyz="0 0.6 0.8"/>'),
    ("axis-missing-xyz", _doc('    <axis/>\n' + _LIMIT), "    <axis/>",
     '    <axis xyz="1 0 0"/>'),
    ("unknown-element", _doc('    <orgin xyz="1 0 0"></orgin>\n', jtype="fixed"),
     '    <orgin xyz="1 0 0"></orgin>', '    <origin xyz="1 0 0"></origin>'),
    ("unknown-attribute", _doc('    <origin xzy="1 0 0"/>\n', jtype="fixed"),
     '    <origin xzy="1 0 0"/>', '    <origin xyz="1 0 0"/>'),
    ("bad-version", _doc(_LIMIT, head='<robot name="r" version="1.0.0">'),
     '<robot name="r" version="1.0.0">', '<robot name="r" version="1.0">'),
    ("xml-version", _doc(_LIMIT, decl='<?xml version="0.0"?>\n'), '<?xml version="0.0"?>',
     '<?xml version="1.0"?>'),
    ("empty-dynamics", _doc(_LIMIT + "    <dynamics/>\n"), "    <dynamics/>", None),
    ("empty-texture", _doc(_LIMIT, top='  <material name="m"><color rgba="1 0 0 1"/>\n'
                                       '    <texture/>\n  </material>\n'),
     "    <texture/>", None),
    ("tab-separator", _doc('    <origin xyz="1&#9;0 0"/>\n', jtype="fixed"),
     '    <origin xyz="1&#9;0 0"/>', '    <origin xyz="1 0 0"/>'),
    ("rpy-and-quat", _doc('    <origin rpy="0 0 1" quat_xyzw="0 0 0 1"/>\n', jtype="fixed",
                          head='<robot name="r" version="1.1">'),
     '    <origin rpy="0 0 1" quat_xyzw="0 0 0 1"/>', '    <origin quat_xyzw="0 0 0 1"/>'),
    ("mimic-self", _doc(_LIMIT + '    <mimic joint="j"/>\n'), '    <mimic joint="j"/>', None),
]


def test_at_least_ten_codes_are_fixed_and_each_has_a_case() -> None:
    assert len(FIXABLE) >= 10
    assert {c for c, *_ in CASES} == set(FIXABLE)


@pytest.mark.parametrize(("code", "text", "before", "after"), CASES, ids=[c[0] for c in CASES])
def test_fix_repairs_one_code_changing_only_its_line(code: str, text: str, before: str,
                                                     after: str | None) -> None:
    robot = loads_quiet(text)
    assert code in _codes(robot)
    fixed, repairs = urdfkit.fix(robot)
    assert [(r.code, r.fixed) for r in repairs] == [(code, True)]
    line = text.splitlines().index(before) + 1
    assert repairs[0].line == line
    assert str(repairs[0]).startswith(f"<string>:{line}: fixed [{code}] ")
    out = urdfkit.dumps(fixed)
    assert _diff(text, out) == [f"-{before}\n"] + ([f"+{after}\n"] if after is not None else [])
    again = urdfkit.check(out, text=True)
    assert code not in [d.code for d in again]
    assert urdfkit.loads(out, strict=code != "rpy-and-quat") == fixed  # (1.1 quat: clean)
    # idempotent: nothing more to do, nothing changes
    second, more = urdfkit.fix(fixed)
    assert not any(r.fixed for r in more)
    assert urdfkit.dumps(second) == out


def test_a_0_255_colour_is_divided_by_255() -> None:
    text = _doc(_LIMIT, top='  <material name="m"><color rgba="255 51 0 255"/></material>\n')
    fixed, repairs = urdfkit.fix(loads_quiet(text))
    assert [r.code for r in repairs] == ["bad-rgba"]
    # 51 / 255 = 0.2 exactly as written to six places
    assert '<color rgba="1 0.2 0 1"/>' in urdfkit.dumps(fixed)


def test_a_zero_scale_is_left_alone_but_reported() -> None:
    text = ('<robot name="r">\n  <link name="a">\n    <visual><geometry>'
            '<mesh filename="m.stl" scale="1 0 1"/></geometry></visual>\n  </link>\n</robot>\n')
    fixed, repairs = urdfkit.fix(loads_quiet(text))
    assert [(r.code, r.fixed) for r in repairs] == [("bad-scale", False)]
    assert str(repairs[0]).startswith("<string>:3: left [bad-scale] ")
    assert urdfkit.dumps(fixed) == text


def test_a_misspelled_tag_is_not_renamed_into_a_duplicate() -> None:
    text = _doc('    <origin xyz="0 0 1"/>\n    <orgin xyz="1 0 0"/>\n', jtype="fixed")
    fixed, repairs = urdfkit.fix(loads_quiet(text))
    assert repairs == ()
    assert urdfkit.dumps(fixed) == text


def test_fix_refuses_an_edited_robot() -> None:
    import dataclasses

    robot = loads_quiet(_doc(_LIMIT, jtype="Revolute"))
    edited = dataclasses.replace(robot, links=robot.links[:1])
    with pytest.raises(urdfkit.BadArgumentError) as info:
        urdfkit.fix(edited)
    assert info.value.code == "bad-argument"


# -- the lint ------------------------------------------------------------------------------

@pytest.mark.parametrize(("body", "code", "hint"), [
    ('<joint name="j" type="fixed"><parent link="a"/><child link="b"/><orgin xyz="1 0 0"/>'
     "</joint>", "unknown-element", "did you mean <origin>?"),
    ('<joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xzy="1 0 0"/>'
     "</joint>", "unknown-attribute", "did you mean 'xyz'?"),
    ('<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>'
     '<link name="c"><inertial><mass value="1"/><inertia ixxx="1" ixx="1" ixy="0" ixz="0" '
     'iyy="1" iyz="0" izz="1"/></inertial></link>', "unknown-attribute", "did you mean 'ixx'?"),
])
def test_typos_are_warned_with_a_suggestion(body: str, code: str, hint: str) -> None:
    text = f'<robot name="r"><link name="a"/><link name="b"/>{body}</robot>'
    with pytest.warns(urdfkit.URDFWarning) as record:
        robot = urdfkit.loads(text)
    found = [d for d in robot.diagnostics if d.code == code]
    assert len(found) == 1 and hint in found[0].message
    assert str(record[0].message).startswith(f"<string>:1: warning: [{code}]")
    with pytest.raises(urdfkit.URDFError):
        urdfkit.loads(text, strict=True)
    # kept and written back
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        assert urdfkit.loads(urdfkit.dumps(robot, style="canonical")) == robot


def test_check_strict_fails_on_a_typo(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "t.urdf"
    path.write_text(_doc('    <orgin xyz="1 0 0"/>\n', jtype="fixed"))
    assert main(["check", str(path)]) == 0
    assert main(["check", "--strict", str(path)]) == 1
    err = capsys.readouterr().err
    assert f"{path}:7: warning: [unknown-element]" in err and "did you mean <origin>?" in err


def test_extension_vocabularies_are_not_warned() -> None:
    text = ('<robot name="r" xmlns:drake="urn:drake" xmlns:v="urn:v">\n'
            '  <link name="a" drake:x="1"><v:thing/></link>\n'
            '  <link name="b"/>\n'
            '  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1" drake:acceleration="2"/>'
            "</joint>\n"
            '  <gazebo reference="a"><mu1>1</mu1><anything at="all"/></gazebo>\n'
            '  <transmission name="t"><type>x</type><joint name="j"><role>r</role>'
            "<hardwareInterface>h</hardwareInterface></joint>"
            '<actuator name="m"><mechanicalReduction>1</mechanicalReduction><gear/></actuator>'
            "<custom/></transmission>\n"
            '  <ros2_control name="rc" type="system"><hardware/></ros2_control>\n'
            '  <sensor name="s"/>\n  <mujoco><compiler/></mujoco>\n</robot>\n')
    with warnings.catch_warnings():
        warnings.simplefilter("error", urdfkit.URDFWarning)
        robot = urdfkit.loads(text)
    assert robot.diagnostics == ()


def test_a_repeated_unknown_name_is_reported_once() -> None:
    joints = "".join(f'<joint name="j{i}" type="fixed" vendor_flag="1"><parent link="a"/>'
                     f'<child link="b{i}"/></joint><link name="b{i}"/>' for i in range(5))
    robot = loads_quiet(f'<robot name="r"><link name="a"/>{joints}</robot>')
    assert _codes(robot) == ["unknown-attribute"]


def test_real_robots_do_not_drown_in_lint_warnings() -> None:
    counts = {}
    for path in erd_urdfs():
        robot = load_quiet(path)
        n = sum(d.code in ("unknown-element", "unknown-attribute") for d in robot.diagnostics)
        if n:
            counts[path.name] = n
    assert max(counts.values()) <= 3, counts
    assert len(counts) <= 8, counts
    # so101 puts an <origin> straight into a <link>, where URDF ignores it: a real mistake
    so101 = next(p for p in erd_urdfs() if p.name == "so101.urdf")
    msgs = [d.message for d in load_quiet(so101).diagnostics if d.code == "unknown-element"]
    assert len(msgs) == 1 and "<link> holds an unknown element <origin>" in msgs[0]


# -- the commands --------------------------------------------------------------------------

def test_cli_fix_in_place_prints_each_repair_and_a_second_run_changes_nothing(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "arm.urdf"
    text = _doc('    <orgin xyz="1 0 0"/>\n    <axis xyz="0 0 2"/>\n' + _LIMIT, jtype="Revolute")
    path.write_text(text)
    assert main(["fix", str(path), "--in-place"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err == [f"{path}:4: fixed [joint-type-case] type 'Revolute' -> 'revolute'",
                   f"{path}:7: fixed [unknown-element] <orgin> -> <origin>",
                   f"{path}:8: fixed [non-unit-axis] axis '0 0 2' -> '0 0 1' (normalized)"]
    once = path.read_bytes()
    assert len(_diff(text, once.decode())) == 6
    assert main(["check", "--strict", str(path)]) == 0
    capsys.readouterr()
    assert main(["fix", str(path), "--in-place"]) == 0
    assert capsys.readouterr().err == ""
    assert path.read_bytes() == once


def test_cli_fix_to_stdout_and_to_a_file(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "arm.urdf"
    text = _doc(_LIMIT, jtype="Revolute")
    path.write_text(text)
    assert main(["fix", str(path)]) == 0
    assert capsys.readouterr().out == text.replace('"Revolute"', '"revolute"')
    out = tmp_path / "out.urdf"
    assert main(["fix", str(path), "-o", str(out)]) == 0
    assert out.read_text() == text.replace('"Revolute"', '"revolute"')
    assert path.read_text() == text
    with pytest.raises(SystemExit) as info:  # argparse: the two go not together
        main(["fix", str(path), "-o", str(out), "--in-place"])
    assert info.value.code == 2
    (tmp_path / "a.urdf.xacro").write_text(text)
    assert main(["fix", str(tmp_path / "a.urdf.xacro")]) == 2


def test_cli_fmt_writes_the_canonical_style(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "arm.urdf"
    path.write_text("<robot name='r'>\n\n\t<link name='a'/>   <!-- c -->\n</robot>")
    canonical = ('<?xml version="1.0" encoding="utf-8"?>\n<robot name="r">\n  <link name="a"/>\n'
                 "  <!-- c -->\n</robot>\n")
    assert main(["fmt", str(path)]) == 0
    assert capsys.readouterr().out == canonical
    assert main(["fmt", str(path), "--in-place"]) == 0
    assert path.read_text() == canonical


QUIRKS = Path(__file__).parent / "data" / "quirks"
_LOADING = [n for n, e in json.loads((QUIRKS / "expectations.json").read_text()).items()
            if "loads" in e["lenient"]]


@pytest.mark.parametrize("name", _LOADING)
def test_fix_over_the_quirks_corpus_repairs_for_good(name: str) -> None:
    robot = load_quiet(QUIRKS / f"{name}.urdf")
    fixed, repairs = urdfkit.fix(robot)
    done = {r.code for r in repairs if r.fixed}
    assert not done & {d.code for d in fixed.diagnostics}
    assert len({d.code for d in fixed.diagnostics} - {d.code for d in robot.diagnostics}) == 0
    again, more = urdfkit.fix(fixed)
    assert not any(r.fixed for r in more)
    assert urdfkit.dumps(again) == urdfkit.dumps(fixed)
