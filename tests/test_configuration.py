"""urdfkit.kinematics.configuration: the one grammar of every ``--q``.

Expected values are written by hand from the expression (math.pi arithmetic in the
test), never taken from the parser's output.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES, loads_quiet
from urdfkit.cli import main
from urdfkit.errors import BadArgumentError, UnknownNameError
from urdfkit.kinematics.configuration import parse_configuration, parse_value, parse_values

PI = math.pi
PLANAR2 = EXAMPLES / "planar2.urdf"  # q1, q2 continuous; tool fixed

# Every joint type: revolute r, prismatic p, planar pl (x, y, angle), floating f
# (x, y, z, qx, qy, qz, qw), a mimic m of r and a fixed fx.  dof = 1 + 1 + 3 + 7 = 12.
MIX = """<robot name="mix">
<link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
<link name="e"/><link name="g"/>
<joint name="r" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
  <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="p" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="pl" type="planar"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/></joint>
<joint name="f" type="floating"><parent link="c"/><child link="d"/></joint>
<joint name="m" type="revolute"><parent link="d"/><child link="e"/><axis xyz="0 0 1"/>
  <limit lower="-3" upper="3" effort="1" velocity="1"/><mimic joint="r" multiplier="2"/></joint>
<joint name="fx" type="fixed"><parent link="e"/><child link="g"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def planar2() -> urdfkit.KinematicTree:
    return urdfkit.load(PLANAR2).tree()


@pytest.fixture(scope="module")
def mix() -> urdfkit.KinematicTree:
    return urdfkit.loads(MIX).tree()


@pytest.mark.parametrize(("text", "expected"), [
    ("0.5", 0.5), ("-1e-3", -0.001), ("2.5E+2", 250.0), (".5", 0.5), ("5.", 5.0),
    ("pi", PI), ("π", PI), ("2*pi", 2 * PI), ("pi*2", 2 * PI), ("2pi", 2 * PI),
    ("pi/2", PI / 2), ("-pi/4", -PI / 4), ("3*pi/4", 3 * PI / 4), ("pi/2+0.1", PI / 2 + 0.1),
    (" pi / 2 + 0.1 ", PI / 2 + 0.1), ("-(pi - 1)/2", -(PI - 1) / 2), ("+1", 1.0),
    ("1-2*3", -5.0),     # * binds tighter than -
    ("(1-2)*3", -3.0), ("8/2/2", 2.0),  # / is left-associative: (8/2)/2
    ("2*-1", -2.0), ("90deg", PI / 2), ("-45.5deg", -45.5 * PI / 180),
    ("45deg+30deg", 75 * PI / 180), ("180deg/2", PI / 2),
])
def test_values(text: str, expected: float) -> None:
    assert parse_value(text) == pytest.approx(expected, rel=1e-15, abs=1e-15)


@pytest.mark.parametrize(("text", "code", "says"), [
    ("x", "config-syntax", "unknown name 'x'"),
    ("pi**2", "config-syntax", "unexpected '*' at position 4"),
    ("pi/", "config-syntax", "the value ends where a number"),
    ("(1", "config-syntax", "'(' at position 1 is not closed"),
    ("1)", "config-syntax", "')' without '('"),
    ("0 1", "config-syntax", "values are separated by commas"),
    ("deg", "config-syntax", "'deg' at position 1 follows no number"),
    ("1;2", "config-syntax", "unexpected ';'"),
    ("", "config-syntax", "the value is empty"),
    ("nan", "config-value", "'nan' is not a finite number"),
    ("inf", "config-value", "'inf' is not a finite number"),
    ("1e400", "config-value", "overflows to infinity"),
    ("1e308*10", "config-value", "overflows to infinity"),
    ("1/0", "config-value", "division by zero at position 2"),
    ("pi/(1-1)", "config-value", "division by zero"),
    ("__import__('os')", "config-syntax", 'unexpected "\'" at position 12'),  # no eval
    ("__import__", "config-syntax", "unknown name '__import__'"),
])
def test_bad_values(text: str, code: str, says: str) -> None:
    with pytest.raises(ValueError) as info:
        parse_value(text)
    err = info.value
    assert isinstance(err, BadArgumentError) and err.code == code
    assert says in str(err) and repr(text) in str(err)


def test_values_in_joint_order(planar2: urdfkit.KinematicTree) -> None:
    q = parse_configuration(planar2, "pi*2, -3*pi/4")
    assert q.dtype == np.float64 and q.shape == (2,)
    assert q.tolist() == pytest.approx([2 * PI, -3 * PI / 4], rel=1e-15)
    assert parse_configuration(planar2, None).tolist() == [0.0, 0.0]  # neutral


def test_name_value_pairs_default_to_neutral(planar2: urdfkit.KinematicTree,
                                             mix: urdfkit.KinematicTree) -> None:
    assert parse_configuration(planar2, "q2=90deg").tolist() == pytest.approx([0, PI / 2])
    assert parse_configuration(planar2, "q2=1, q1=0.5").tolist() == [0.5, 1.0]
    # A planar joint takes x, y, angle; the floating joint keeps the identity quaternion.
    q = parse_configuration(mix, "pl=1,2,90deg, r=pi/2")
    assert q.tolist() == pytest.approx([PI / 2, 0, 1, 2, PI / 2, 0, 0, 0, 0, 0, 0, 1])
    q = parse_configuration(mix, "f=0.1,0.2,0.3,0,0,1,0")
    assert q[5:].tolist() == [0.1, 0.2, 0.3, 0, 0, 1, 0]


def test_q_name_overrides_values_in_order(planar2: urdfkit.KinematicTree) -> None:
    q = parse_configuration(planar2, "1,2", ["q2=-pi"])
    assert q.tolist() == pytest.approx([1.0, -PI])
    q = parse_configuration(planar2, None, ["q1=45deg", "q2=pi*2"])
    assert q.tolist() == pytest.approx([PI / 4, 2 * PI])


@pytest.mark.parametrize(("text", "named", "code", "says"), [
    ("0", [], "config-count", "--q '0' has 1 value, expected 2 (joint order: q1, q2"),
    ("0,0,0", [], "config-count", "has 3 values, expected 2"),
    ("", [], "config-count", "has 0 values, expected 2"),
    ("0,", [], "config-syntax", "--q value 2 (joint 'q2'), '': the value is empty; joint order: q1, q2"),
    ("0,abc", [], "config-syntax", "value 2 (joint 'q2'), 'abc': unknown name 'abc'"),
    ("nan,0", [], "config-value", "value 1 (joint 'q1'), 'nan'"),
    ("0,inf", [], "config-value", "'inf' is not a finite number"),
    ("0,1/0", [], "config-value", "division by zero"),
    ("q1=1,q1=2", [], "config-duplicate", "joint 'q1' is already given ('q1=1')"),
    ("q1=1", ["q1=2"], "config-duplicate", "--q-name 'q1=2': joint 'q1' is already given"),
    ("tool=1", [], "config-joint", "joint 'tool' is fixed and takes no value"),
    ("0,q2=1", [], "config-syntax", "mixes values in joint order with name=value ('q2=1')"),
    ("=1", [], "config-syntax", "has no joint name before '='"),
    (None, ["1"], "config-syntax", "--q-name '1': expected name=value"),
    ("q2=1deg1", [], "config-syntax", "unexpected 'deg1' at position 2"),
])
def test_configuration_errors(planar2: urdfkit.KinematicTree, text: str | None,
                              named: list[str], code: str, says: str) -> None:
    with pytest.raises(BadArgumentError) as info:
        parse_configuration(planar2, text, named)
    assert info.value.code == code
    assert says in str(info.value)
    if code != "config-duplicate":
        assert "q1, q2" in str(info.value)  # the joint order


def test_unknown_joint_is_a_key_error_with_the_joint_order(planar2: urdfkit.KinematicTree
                                                           ) -> None:
    with pytest.raises(KeyError) as info:
        parse_configuration(planar2, "q3=1")
    err = info.value
    assert isinstance(err, UnknownNameError) and err.code == "unknown-name"
    assert str(err) == "--q 'q3=1' (joint order: q1, q2): no joint named 'q3'"
    with pytest.raises(KeyError, match=r"no joint named 'q_1'; did you mean 'q1'\?"):
        parse_configuration(planar2, "q_1=1")


@pytest.mark.parametrize(("text", "code", "says"), [
    ("p=90deg", "config-syntax", "degrees given for a length (m)"),
    ("pl=1deg,0,0", "config-syntax", "degrees given for a length (m)"),
    ("f=0,0,0,0,0,0,1deg", "config-syntax", "degrees given for a plain number"),
    ("m=1", "config-joint", "joint 'm' is a mimic joint"),
    ("fx=1", "config-joint", "joint 'fx' is fixed"),
    ("pl=1,2", "config-count", "the planar joint 'pl' takes 3 values, got 2"),
    ("r=1,2", "config-count", "the revolute joint 'r' takes 1 value, got 2"),
])
def test_joint_types(mix: urdfkit.KinematicTree, text: str, code: str, says: str) -> None:
    with pytest.raises(BadArgumentError) as info:
        parse_configuration(mix, text)
    assert info.value.code == code and says in str(info.value)
    assert "pl (planar, 3 values), f (floating, 7 values)" in str(info.value)


def test_planar_angle_takes_degrees(mix: urdfkit.KinematicTree) -> None:
    q = parse_configuration(mix, "0,0.5,1,2,-90deg,0,0,0,0,0,0,1")
    assert q.tolist() == pytest.approx([0, 0.5, 1, 2, -PI / 2, 0, 0, 0, 0, 0, 0, 1])


def test_parse_values_without_a_robot() -> None:
    assert parse_values("0, pi/4, 90deg") == pytest.approx([0, PI / 4, PI / 2])
    with pytest.raises(BadArgumentError, match=r"value 2 of 3, 'x'"):
        parse_values("0,x,1")


# -- every command that takes --q reads it the same way ---------------------------------

SAME = [
    "0,0", "2*pi,pi*2", "pi/2,-pi/4", "3*pi/4,pi/2+0.1", "90deg,-45.5deg", "1e-3,2.5E+2",
    "q1=0.5,q2=90deg", "q2=pi", "-pi/4,0",
    "0", "0,0,0", "0 0", "pi**2,0", "nan,0", "0,inf", "1/0,0", "q1=1,q1=2", "qx=1", "tool=1",
    "0,q2=1", "x,0", "90deg*deg,0", "",
]


def _run(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str]:
    code = main(argv)
    err = capsys.readouterr().err
    return code, err.split(": error: ", 1)[-1] if err else ""


@pytest.mark.parametrize("text", SAME)
def test_fk_and_plot_accept_and_refuse_alike(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                             text: str) -> None:
    out = tmp_path / "p.png"
    fk = _run(capsys, ["fk", str(PLANAR2), "--q", text, "--link", "end"])
    plot = _run(capsys, ["plot", str(PLANAR2), "--q", text, "--geometry", "none",
                         "--no-frames", "-o", str(out)])
    assert fk == plot
    assert fk[0] in (0, 2) and out.exists() == (fk[0] == 0)
    if fk[0]:
        assert fk[1].startswith("[config-") or fk[1].startswith("[unknown-name]")


def test_fk_end_pose_from_text(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    # planar2: two unit links about z, so end = (cos q1 + cos(q1+q2), sin q1 + sin(q1+q2)).
    assert main(["fk", str(PLANAR2), "--q", "-pi/4,90deg", "--link", "end", "--json"]) == 0
    T = np.array(json.loads(capsys.readouterr().out)["end"])
    q1, q12 = -PI / 4, PI / 4
    assert T[:2, 3] == pytest.approx([math.cos(q1) + math.cos(q12),
                                      math.sin(q1) + math.sin(q12)], abs=1e-12)


def test_random_configuration_of_reversed_limits_names_the_joint() -> None:
    # lower 1 > upper -1: no configuration is inside these limits, so sampling refuses,
    # naming the joint (numpy's own error said only "high - low < 0").
    from urdfkit.errors import BadArgumentError
    from urdfkit.kinematics import random_configuration

    text = ('<robot name="r"><link name="a"/><link name="b"/>'
            '<joint name="elbow" type="revolute"><parent link="a"/><child link="b"/>'
            '<axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="1" velocity="1"/>'
            '</joint></robot>')
    robot = loads_quiet(text)
    with pytest.raises(BadArgumentError, match="'elbow' has its lower limit above"):
        random_configuration(robot, 3)


def test_a_mimic_joint_names_the_joint_to_give_instead(mix: urdfkit.KinematicTree) -> None:
    # m mimics r (see MIX): the slice lookup and an FK mapping both say which joint to set.
    with pytest.raises(BadArgumentError, match="'m' is a mimic joint \\(it follows 'r'\\)") as a:
        mix.q_slice("m")
    with pytest.raises(BadArgumentError, match="'m' is a mimic joint \\(it follows 'r'\\)") as b:
        urdfkit.kinematics.fk(mix, {"m": 0.5})
    assert a.value.code == b.value.code == "config-joint"
    assert mix.q_slice("r") == slice(0, 1)  # r is the first actuated joint
