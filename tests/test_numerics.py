"""Numbers at the edges: huge and tiny axes and quaternions, -0.0, NaN and infinities.

Expected values are hand rotations (Rx, Ry, a half turn), the same robot written with a
unit axis, and a strict JSON parser.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES, loads_quiet
from urdfkit.dh import DHTable


def _rx(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _arm(axis: str, jtype: str = "revolute", origin: str = 'xyz="1 0 0"') -> str:
    limit = '<limit lower="-3" upper="3" effort="1" velocity="1"/>' \
        if jtype in ("revolute", "prismatic") else ""
    return (f'<robot name="r"><link name="a"/><link name="b"/>'
            f'<joint name="j" type="{jtype}"><parent link="a"/><child link="b"/>'
            f'<origin {origin}/><axis xyz="{axis}"/>{limit}</joint></robot>')


@pytest.mark.parametrize(("axis", "unit"), [
    ("1e200 0 0", (1.0, 0.0, 0.0)),          # |a|^2 overflows float64
    ("0 -1e300 0", (0.0, -1.0, 0.0)),
    ("1e300 1e300 0", (1.0, 1.0, 0.0)),       # the sum of squares overflows too
    ("0 0 1e-200", (0.0, 0.0, 1.0)),         # |a|^2 underflows to 0
    ("3e-170 4e-170 0", (0.6, 0.8, 0.0)),
])
def test_huge_and_tiny_axes_move_the_joint(axis: str, unit: tuple[float, ...]) -> None:
    robot = loads_quiet(_arm(axis))
    ref = loads_quiet(_arm(" ".join(repr(v) for v in unit)))
    assert "zero-axis" not in [d.code for d in robot.diagnostics]
    n = np.array(unit) / np.linalg.norm(unit)
    np.testing.assert_allclose(robot.tree().axis[0], n, rtol=0, atol=1e-15)
    q = np.array([[0.0], [0.7], [-2.0]])
    np.testing.assert_allclose(robot.fk(q, link="b"), ref.fk(q, link="b"), atol=1e-14)
    np.testing.assert_allclose(robot.fk([0.7], link="b"), ref.fk([0.7], link="b"),
                               atol=1e-14)
    J = robot.jacobian([0.3], link="b")
    np.testing.assert_allclose(J[3:, 0], n, atol=1e-14)  # the joint's angular column
    # The DH table sees the same axis (its FK check passes and matches the unit arm's).
    np.testing.assert_allclose(robot.dh().fk([0.7]), ref.dh().fk([0.7]), atol=1e-12)


def test_huge_prismatic_axis_slides() -> None:
    robot = loads_quiet(_arm("0 0 1e250", "prismatic"))
    np.testing.assert_allclose(robot.fk([0.5], link="b")[:3, 3], [1.0, 0.0, 0.5],
                               atol=1e-15)


@pytest.mark.parametrize(("quat", "R"), [
    ("1e200 0 0 0", _rx(math.pi)),                    # a half turn about x
    ("1e300 0 0 1e300", _rx(math.pi / 2)),            # (1, 0, 0, 1)/sqrt2
    ("1e-200 0 0 1e-200", _rx(math.pi / 2)),          # |q|^2 underflows
    ("0 0 0 1e-320", np.eye(3)),                      # subnormal w
])
def test_huge_and_tiny_origin_quaternions(quat: str, R: np.ndarray) -> None:
    text = _arm("0 0 1", origin=f'xyz="0 0 0" quat_xyzw="{quat}"').replace(
        'name="r"', 'name="r" version="1.1"')
    robot = loads_quiet(text)
    np.testing.assert_allclose(robot.fk([0.0], link="b")[:3, :3], R, atol=1e-15)
    np.testing.assert_allclose(robot.links[0] and robot.joints[0].origin.matrix()[:3, :3],
                               R, atol=1e-15)


def test_floating_joint_quaternion_in_the_configuration() -> None:
    robot = loads_quiet('<robot name="r"><link name="a"/><link name="b"/>'
                        '<joint name="f" type="floating"><parent link="a"/><child link="b"/>'
                        "</joint></robot>")
    q = np.array([[1.0, 2.0, 3.0, 1e200, 0.0, 0.0, 0.0],
                  [1.0, 2.0, 3.0, 1e300, 0.0, 0.0, 1e300],
                  [1.0, 2.0, 3.0, 1e-200, 0.0, 0.0, 1e-200]])
    Rs = [_rx(math.pi), _rx(math.pi / 2), _rx(math.pi / 2)]
    batched = robot.fk(q, link="b")
    for i, R in enumerate(Rs):
        for T in (batched[i], robot.fk(q[i], link="b")):  # both engines
            np.testing.assert_allclose(T[:3, :3], R, atol=1e-15)
            np.testing.assert_allclose(T[:3, 3], [1.0, 2.0, 3.0])
    from urdfkit.kinematics.forward import clamp

    np.testing.assert_allclose(clamp(robot.tree(), q)[0, 3:], [1.0, 0.0, 0.0, 0.0])


_NEG_ZERO_MASS = ('<robot name="r"><link name="a"><inertial>{c}<mass value="-0.0"/>'
                  '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
                  "</link></robot>")


@pytest.mark.parametrize("comment", ["", "<!-- kept -->"])  # the fast and general builders
def test_negative_zero_mass_survives_the_round_trip(comment: str) -> None:
    robot = loads_quiet(_NEG_ZERO_MASS.format(c=comment))
    assert robot.links[0].inertial is not None
    assert math.copysign(1.0, robot.links[0].inertial.mass) == -1.0
    assert '<mass value="-0.0"/>' in urdfkit.dumps(robot)  # the file's own spelling
    text = urdfkit.dumps(robot, style="canonical")
    assert '<mass value="-0"/>' in text
    back = loads_quiet(text)
    assert back.links[0].inertial is not None
    assert math.copysign(1.0, back.links[0].inertial.mass) == -1.0


_NAN_ROBOT = """<robot name="r" version="1.1">
  <material name="m"><color rgba="nan 0 0 1"/></material>
  <link name="a">
    <inertial><mass value="nan"/>
      <inertia ixx="nan" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="nan 0 0"/><geometry><sphere radius="nan"/></geometry></visual>
    <collision><geometry><mesh filename="m.stl" scale="nan 1 1"/></geometry></collision>
  </link>
  <link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 nan 0" quat_xyzw="0 0 0 nan"/><axis xyz="0 0 1"/>
    <limit lower="nan" upper="1" effort="1" velocity="nan"/>
    <dynamics damping="nan"/><mimic joint="x" multiplier="nan"/></joint>
</robot>
"""


def test_nan_values_compare_equal_after_a_round_trip() -> None:
    robot = loads_quiet(_NAN_ROBOT)
    assert "non-finite" in {d.code for d in robot.diagnostics}
    back = loads_quiet(urdfkit.dumps(robot))
    assert back == robot
    assert hash(back.joints[0]) == hash(robot.joints[0])
    assert hash(back.links[0]) == hash(robot.links[0])
    # A robot built in code with its own NaN objects: equal after the round trip too.
    built = urdfkit.Robot(name="r", links=(
        urdfkit.Link(name="a", inertial=urdfkit.Inertial(mass=float("nan"))),))
    assert loads_quiet(urdfkit.dumps(built)) == built
    # NaN equals only NaN: not 0, not another number.
    lk = robot.links[0]
    assert lk.inertial is not None
    other = dataclasses.replace(lk, inertial=dataclasses.replace(lk.inertial, mass=0.0))
    assert other != lk and lk != other
    j = robot.joints[0]
    moved = dataclasses.replace(j, origin=dataclasses.replace(j.origin, xyz=(0.0, 1.0, 0.0)))
    assert moved != j
    # -0.0 and 0.0 stay equal, as floats are.
    assert urdfkit.Origin(xyz=(-0.0, 0.0, 0.0)) == urdfkit.Origin(xyz=(0.0, 0.0, 0.0))


def _strict_json(text: str) -> object:
    def refuse(name: str) -> object:
        raise AssertionError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def _cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """Run the command line in this process: (exit code, stdout, stderr)."""
    from urdfkit.cli import main

    capsys.readouterr()
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_fk_json_never_holds_nan_or_infinity(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "nan.urdf"
    path.write_text(_arm("0 0 1", origin='xyz="nan 0 0"'))
    code, out, err = _cli(capsys, "fk", str(path), "--q", "0.5", "--json")
    assert code == 0, err
    data = _strict_json(out)
    assert isinstance(data, dict)
    assert data["b"][0][3] is None and data["b"][3] == [0.0, 0.0, 0.0, 1.0]
    assert data["a"] == np.eye(4).tolist()
    assert "null" in err
    inf = tmp_path / "inf.urdf"
    inf.write_text(_arm("0 0 1", origin='xyz="inf 0 0"'))
    code, out, err = _cli(capsys, "fk", str(inf), "--json", "--link", "b")
    assert code == 0
    data = _strict_json(out)
    assert isinstance(data, dict)
    # Row 0 meets inf (and inf * 0 = NaN in the product): null; the others are exact.
    assert data["b"][0][3] is None
    assert data["b"][1:] == [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    code, out, _ = _cli(capsys, "info", str(path), "--json")
    assert code == 0 and isinstance(_strict_json(out), dict)


def test_dh_json_writes_infinite_limits_as_null() -> None:
    table = DHTable.from_dict({"convention": "standard", "rows": [
        {"joint": "j", "type": "R", "theta": 0.0, "d": 0.0, "a": 1.0, "alpha": 0.0,
         "qlim": [-math.inf, math.inf]}]})
    data = _strict_json(table.to_json())
    assert isinstance(data, dict) and data["rows"][0]["qlim"] == [None, None]
    assert _strict_json(table.to_json(indent=None)) == data


@pytest.mark.parametrize("q", ["--q=nan,0", "--q=0,inf", "--q=-inf,0", "--q-name=q2=nan",
                               "--q=1e309,0"])
def test_non_finite_q_is_a_usage_error(q: str, capsys: pytest.CaptureFixture[str]) -> None:
    for command in ("fk", "plot"):
        code, out, err = _cli(capsys, command, str(EXAMPLES / "planar2.urdf"), q)
        assert code == 2, (command, q, err)
        assert "[config-value]" in err and out == ""
