"""DH extraction and conversions at the edges: rpy near gimbal lock, joint limits of
+-999999, accuracy over full turns, and mimic joints in the chain.

Expected values come from the matrices the tests start from, from pinocchio's FK, or
from test-local compositions of elementary transforms; URDF text is synthetic.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import urdfkit
import urdfkit.dh._build as dhb
from _helpers import dh_reference, pin_chain_fk
from conftest import loads_quiet
from urdfkit import NotDHExpressible
from urdfkit._so3 import matrix_to_rpy, rpy_to_matrix
from urdfkit.dh import MAX_ERROR, DHRow, DHTable, to_robot
from urdfkit.kinematics import fk

PI = math.pi
ULP = 2.0**-52  # 2.2e-16, the spacing of float64 at 1
LIM = '<limit lower="{lo}" upper="{hi}" effort="0" velocity="0"/>'


def joint(name: str, kind: str, parent: str, child: str, xyz: str = "0 0 0",
          rpy: str = "0 0 0", axis: str = "0 0 1", lim: float | None = 1.0,
          extra: str = "") -> str:
    limit = "" if lim is None else LIM.format(lo=-lim, hi=lim)
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/>'
            f'<axis xyz="{axis}"/>{limit}{extra}</joint>')


def robot_text(n_links: int, *joints: str) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(n_links))
    return f'<robot name="t">{links}{"".join(joints)}</robot>'


def pin_model(text: str) -> pin.Model:
    return pin.buildModelFromXML(text)


# -- 1. rpy at and near gimbal lock -----------------------------------------------------

def noisy(C: np.ndarray, A: np.ndarray) -> np.ndarray:
    """``C`` through a round trip by ``A``: equal to C to about 1e-16, but with noise
    in the entries of size cos(pitch) that exact rpy matrices do not have."""
    out: np.ndarray = A @ (A.T @ C)
    return out


def test_the_reported_rotation_round_trips_to_an_ulp() -> None:
    C = rpy_to_matrix([1, -1.57079632679, 0.2])
    A = rpy_to_matrix([0.3, -1.1, 2.0])
    M = noisy(C, A)
    assert np.abs(M - C).max() < 1e-15  # the input is C, to rounding
    # Before: 6.8e-6 (roll and yaw each taken from entries of size 1e-11).
    assert np.abs(rpy_to_matrix(matrix_to_rpy(M)) - M).max() <= 2 * ULP


near_lock = st.tuples(st.integers(1, 16), st.sampled_from([1.0, -1.0]),
                      st.sampled_from([1.0, -1.0]))
angle = st.floats(-PI, PI, allow_nan=False, allow_subnormal=False)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(near_lock, angle, angle, st.tuples(angle, angle, angle), st.booleans())
def test_rpy_round_trip_near_gimbal_lock(lock: tuple[int, float, float], roll: float,
                                         yaw: float, turn: tuple[float, float, float],
                                         add_noise: bool) -> None:
    """pitch = +-pi/2 +- 10^-k: matrix -> rpy -> matrix reproduces the matrix to a few
    ulp, with or without rounding noise in the small entries."""
    k, side, sign = lock
    pitch = side * PI / 2 + sign * 10.0**-k
    C = rpy_to_matrix([roll, pitch, yaw])
    M = noisy(C, rpy_to_matrix(list(turn))) if add_noise else C
    rpy = matrix_to_rpy(M)
    assert -PI / 2 <= rpy[1] <= PI / 2
    # Measured up to 3.5 ulp over 200,000 random draws (2.25 without the noise).
    assert np.abs(rpy_to_matrix(rpy) - M).max() <= 6 * ULP


@pytest.mark.parametrize("pitch", [PI / 2, -PI / 2])
def test_rpy_at_exact_lock_puts_the_angle_in_yaw(pitch: float) -> None:
    # Rz(0.7) Ry(+-pi/2): at lock only roll -+ yaw is defined; roll 0, yaw takes it.
    M = np.array([[0.0, -math.sin(0.7), math.cos(0.7) * math.copysign(1.0, pitch)],
                  [0.0, math.cos(0.7), math.sin(0.7) * math.copysign(1.0, pitch)],
                  [-math.copysign(1.0, pitch), 0.0, 0.0]])
    rpy = matrix_to_rpy(M)
    assert rpy[0] == 0.0 and rpy[1] == pitch and rpy[2] == pytest.approx(0.7, abs=1e-15)
    assert np.abs(rpy_to_matrix(rpy) - M).max() <= 2 * ULP


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_to_robot_with_frames_near_gimbal_lock(convention: str) -> None:
    """A table whose base and tool (and, with theta = 1.57079632679 next to
    alpha = pi/2, its joint origins) are 1e-11 from gimbal lock: the URDF written by
    to_robot has the table's FK (pinocchio against a test-local composition)."""
    A = rpy_to_matrix([0.3, -1.1, 2.0])
    base = np.eye(4)
    base[:3, :3] = noisy(rpy_to_matrix([1, -1.57079632679, 0.2]), A)
    base[:3, 3] = [0.1, -0.2, 0.3]
    tool = np.eye(4)
    tool[:3, :3] = noisy(rpy_to_matrix([-0.4, 1.57079632679, 2.5]), A)
    tool[:3, 3] = [0.05, 0.0, 0.1]
    params = [(1.57079632679, 0.2, 0.3, PI / 2), (-1.57079632679, 0.1, 0.4, -PI / 2),
              (0.5, 0.3, 0.2, 0.0)]
    rows = tuple(DHRow(f"j{i}", "R", *p) for i, p in enumerate(params, 1))
    table = DHTable(rows, convention, base, tool)  # type: ignore[arg-type]
    text = urdfkit.dumps(to_robot(table))
    Q = np.random.default_rng(3).uniform(-PI, PI, (40, 3))
    got = pin_chain_fk(pin_model(text), "base_link", "tool_link", table.joint_names, Q)
    want = np.array([base @ dh_reference(params, "RRR", q, convention) @ tool for q in Q])
    # Before: 1e-5 (the rpy of base and tool lost their roll/yaw split).
    assert np.abs(got - want).max() < 1e-14


# -- 2. huge joint limits -------------------------------------------------------------

BIG = 999999.0


def mobile_arm(L: float) -> str:
    """A mobile base (x, y rails and a yaw joint) with a three-joint arm of links
    ``L`` m long, every limit +-999999."""
    return robot_text(
        8,
        joint("x", "prismatic", "l0", "l1", axis="1 0 0", lim=BIG),
        joint("y", "prismatic", "l1", "l2", axis="0 1 0", lim=BIG),
        joint("th", "revolute", "l2", "l3", lim=BIG),
        joint("a1", "revolute", "l3", "l4", f"{L} 0.1 0.5", "1.2 0 0", lim=BIG),
        joint("a2", "revolute", "l4", "l5", f"{L} 0 0.1", "0 0.7 0", "0 1 0", lim=BIG),
        joint("a3", "revolute", "l5", "l6", f"{L} 0 0.1", "0.3 0.7 0", "0 1 0", lim=BIG),
        '<joint name="t" type="fixed"><parent link="l6"/><child link="l7"/>'
        f'<origin xyz="{L} 0 0"/></joint>')


@pytest.mark.parametrize("L", [1.0, 30.0])
def test_limits_of_999999_build_and_match_pinocchio(L: float) -> None:
    # Before: the check sampled q near 1e6, where float64 FK resolves only ~1e-10 per
    # metre of lever, and with 30 m links refused with 1.3e-9, blaming the table.
    text = mobile_arm(L)
    table = loads_quiet(text).dh("l0", "l7")
    assert table.max_error <= 1e-12
    # The checked range: revolute joints over one turn, prismatic ones within
    # +-PRISMATIC_RANGE times the chain's length scale (origins add up to about 3 L).
    Q = dhb.check_configurations([r.qlim for r in table.rows], table.types, 3 * L, 50)
    assert np.all(np.abs(Q[:, 2:]) <= PI)
    assert np.all(np.abs(Q[:, :2]) <= dhb.PRISMATIC_RANGE * 3 * L)
    assert np.abs(Q[:, :2]).max() > 1.0
    model = pin_model(text)
    rng = np.random.default_rng(0)
    Qr = np.concatenate([rng.uniform(-20 * L, 20 * L, (30, 2)), rng.uniform(-PI, PI, (30, 4))],
                        axis=1)
    want = pin_chain_fk(model, "l0", "l7", table.joint_names, Qr)
    assert np.abs(table.fk(Qr) - want).max() < 1e-12
    # Far out the table still agrees with pinocchio as well as float64 allows there
    # (both evaluate sin(1e6) and sums of 1e6 m).
    Qf = np.concatenate([rng.uniform(-BIG, BIG, (30, 2)), rng.uniform(-BIG, BIG, (30, 4))],
                        axis=1)
    far = pin_chain_fk(model, "l0", "l7", table.joint_names, Qf)
    assert np.abs(table.fk(Qf) - far).max() < 1e-8 * max(1.0, L)


def test_a_narrow_range_far_from_zero_is_checked_in_one_turn() -> None:
    lo, hi = dhb._range((100.0, 101.0), "R", 1.0, False)
    assert -PI <= lo <= PI and hi - lo == pytest.approx(1.0)
    assert (lo - 100.0) / (2 * PI) == pytest.approx(round((lo - 100.0) / (2 * PI)), abs=1e-12)
    assert dhb._range((100.0, 101.0), "R", 1.0, True) == (-PI, PI)
    assert dhb._range((-BIG, BIG), "P", 2.0, False) == (-20.0, 20.0)
    assert dhb._range((5000.0, 6000.0), "P", 1.0, False) == (5000.0, 6000.0)


# -- 3. full turns ---------------------------------------------------------------------

def pi_chain(lim: float | None) -> str:
    """Two revolute joints; the second's origin writes pi as 3.141592653, which turns
    its axis 5.9e-10 rad from anti-parallel in the plane of their offset: parallel
    within tol, so the table inherits the tilt."""
    return robot_text(
        4, joint("j1", "revolute", "l0", "l1", lim=lim),
        joint("j2", "revolute", "l1", "l2", "0.5 0 0", "0 3.141592653 0", lim=lim),
        '<joint name="t" type="fixed"><parent link="l2"/><child link="l3"/>'
        '<origin xyz="0.5 0 0"/></joint>')


def dense_error(table: DHTable, text: str, lo: float, hi: float) -> float:
    g = np.linspace(lo, hi, 41)
    Q = np.stack(np.meshgrid(g, g), -1).reshape(-1, 2)
    want = pin_chain_fk(pin_model(text), "l0", "l3", table.joint_names, Q)
    return float(np.abs(table.fk(Q) - want).max())


def test_pi_as_3_141592653_reports_the_full_turn_error() -> None:
    text = pi_chain(1.0)
    table = loads_quiet(text).dh("l0", "l3")
    inside = dense_error(table, text, -1.0, 1.0)
    full = dense_error(table, text, -PI, PI)
    # The tilt delta = pi - 3.141592653 = 5.9e-10 rad changes the tip's rotation by
    # up to 2 delta sin(q2 / 2): 5.6e-10 at |q2| = 1, 1.18e-9 at q2 = pi.
    delta = PI - 3.141592653
    assert full == pytest.approx(2 * delta, rel=0.01)
    assert inside == pytest.approx(2 * delta * math.sin(0.5), rel=0.01)
    assert table.max_error <= MAX_ERROR < table.max_error_full
    assert table.max_error == pytest.approx(inside, rel=0.01)
    assert table.max_error_full == pytest.approx(full, rel=0.01)
    assert f"({table.max_error_full:.2g} with the revolute joints over full turns)" \
        in table.to_text()
    assert table.to_dict()["max_error_full"] == table.max_error_full


def test_continuous_joints_are_checked_over_full_turns_once() -> None:
    text = pi_chain(None).replace('type="revolute"', 'type="continuous"')
    exact = text.replace("3.141592653", "0.5")
    table = loads_quiet(exact).dh("l0", "l3")
    # Within the limits = over full turns: one check.
    assert table.n_checked == 205 and table.max_error == table.max_error_full
    assert table.max_error == pytest.approx(dense_error(table, exact, -PI, PI), abs=1e-15)
    assert "(within the joint limits; the same over full turns)" in table.to_text()
    # With the tilt, the full turn (1.18e-9) is the joints' range: refused, and
    # snapping the written pi fixes it.
    with pytest.raises(NotDHExpressible) as err:
        loads_quiet(text).dh("l0", "l3")
    assert err.value.code == "dh-ill-conditioned" and err.value.snap is not None


def test_cli_prints_the_full_turn_error(tmp_path: Path) -> None:
    f = tmp_path / "pi.urdf"
    f.write_text(pi_chain(1.0), encoding="utf-8")
    src = Path(__file__).resolve().parents[1] / "src"
    out = subprocess.run([sys.executable, "-m", "urdfkit", "dh", str(f), "--tip", "l3"],
                         capture_output=True, text=True, check=False,
                         env={"PYTHONPATH": str(src), "PATH": ""})
    assert out.returncode == 0, out.stderr
    m = re.search(r"verified: max FK error (\S+) over 410 configurations \((\S+) with the "
                  r"revolute joints over full turns\)", out.stdout)
    assert m is not None, out.stdout
    assert float(m.group(1)) < 1e-9 < float(m.group(2))


# -- 4. mimic joints -------------------------------------------------------------------

MIMIC = '<mimic joint="{lead}" multiplier="{m}" offset="{o}"/>'


def finger_chain() -> str:
    """A two-joint chain whose second joint follows ``jx``, a joint outside it (as a
    gripper finger follows the other finger's actuator)."""
    return robot_text(
        5, joint("j1", "revolute", "l0", "l1", "0.1 0 0.2"),
        joint("j2", "revolute", "l1", "l2", "0.5 0 0", axis="0 1 0",
              extra=MIMIC.format(lead="jx", m=2, o=0.1)),
        '<joint name="t" type="fixed"><parent link="l2"/><child link="l3"/>'
        '<origin xyz="0.3 0.1 0"/></joint>',
        joint("jx", "revolute", "l0", "l4", axis="1 0 0", lim=0.5))


def without_mimic(text: str) -> str:
    return re.sub(r"<mimic [^>]*/>", "", text)


def test_mimic_refused_by_default_with_the_ways_out() -> None:
    with pytest.raises(NotDHExpressible) as err:
        loads_quiet(finger_chain()).dh("l0", "l3")
    assert err.value.joint == "j2" and err.value.code == "dh-not-expressible"
    assert "mimic='independent'" in str(err.value) and "mimic='coupled'" in str(err.value)
    with pytest.raises(ValueError, match="mimic must be"):
        loads_quiet(finger_chain()).dh("l0", "l3", mimic="follow")  # type: ignore[arg-type]


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_mimic_independent(convention: str) -> None:
    text = finger_chain()
    table = loads_quiet(text).dh("l0", "l3", mimic="independent", convention=convention)
    assert table.variables == ("j1", "j2") and not table.coupled and table.dof == 2
    assert any("mimic 'j2' follows jx * 2 + 0.1" in n for n in table.notes)
    # Reference: the same chain with the mimic removed, j2 driven on its own.
    Q = np.random.default_rng(1).uniform(-PI, PI, (30, 2))
    want = pin_chain_fk(pin_model(without_mimic(text)), "l0", "l3", ("j1", "j2"), Q)
    assert np.abs(table.fk(Q) - want).max() < 1e-12


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_mimic_coupled_to_a_leader_outside_the_chain(convention: str) -> None:
    text = finger_chain()
    table = loads_quiet(text).dh("l0", "l3", mimic="coupled", convention=convention)
    assert table.variables == ("j1", "jx") and table.coupled and table.dof == 2
    assert table.rows[1].mimic == ("jx", 2.0, 0.1)
    assert table.max_error <= 1e-12
    # Reference: the mimic removed and applied by hand, j2 = 2 jx + 0.1.
    V = np.random.default_rng(2).uniform(-0.5, 0.5, (30, 2))
    Q = np.stack([V[:, 0], 2 * V[:, 1] + 0.1], axis=1)
    want = pin_chain_fk(pin_model(without_mimic(text)), "l0", "l3", ("j1", "j2"), Q)
    assert np.abs(table.fk(V) - want).max() < 1e-12
    assert "2*q2 + 0.1" in table.to_ets()
    text_out = table.to_text()
    assert "variables: q1 = j1, q2 = jx (not in the chain)" in text_out
    assert "2*q2 + 0.1" in text_out and "2\\cdot q_{2} + 0.1" in table.to_latex()
    assert "driven by jx" in table.to_matlab()
    back = DHTable.from_json(table.to_json())
    assert back.variables == table.variables and back.rows[1].mimic == ("jx", 2.0, 0.1)
    assert np.abs(back.fk(V) - table.fk(V)).max() == 0.0
    with pytest.raises(ValueError, match="2 values per configuration"):
        table.fk(np.zeros(3))


def test_mimic_coupled_within_the_chain_and_nested() -> None:
    """j3 follows j2x, which follows j1: j3 = 0.5 (-1.5 j1 + 0.2) - 0.3; j2 is its own."""
    text = robot_text(
        6, joint("j1", "revolute", "l0", "l1", "0 0 0.3"),
        joint("j2", "prismatic", "l1", "l2", "0.4 0 0", axis="1 0 0", lim=0.2),
        joint("j3", "revolute", "l2", "l3", "0.2 0 0", "0.3 0 0", axis="0 1 0", lim=3.0,
              extra=MIMIC.format(lead="j2x", m=0.5, o=-0.3)),
        '<joint name="t" type="fixed"><parent link="l3"/><child link="l4"/>'
        '<origin xyz="0.2 0 0.1"/></joint>',
        joint("j2x", "revolute", "l0", "l5", lim=3.0,
              extra=MIMIC.format(lead="j1", m=-1.5, o=0.2)))
    table = loads_quiet(text).dh("l0", "l4", mimic="coupled")
    assert table.variables == ("j1", "j2") and len(table.rows) == 3
    lead, m, o = table.rows[2].mimic or ("", 0.0, 0.0)
    assert lead == "j1" and m == pytest.approx(-0.75) and o == pytest.approx(-0.2)
    V = np.random.default_rng(4).uniform(-0.2, 0.2, (30, 2))
    Q = np.stack([V[:, 0], V[:, 1], 0.5 * (-1.5 * V[:, 0] + 0.2) - 0.3], axis=1)
    want = pin_chain_fk(pin_model(without_mimic(text)), "l0", "l4", ("j1", "j2", "j3"), Q)
    assert np.abs(table.fk(V) - want).max() < 1e-12
    # Back to a URDF: j3 mimics j1 there, and that robot's FK (mimic applied) is the
    # table's.
    robot = to_robot(table)
    j3 = robot.joint("j3")
    assert j3.mimic is not None and j3.mimic.joint == "j1"
    got = fk(robot, {"j1": V[:, 0], "j2": V[:, 1]}, "tool_link")
    assert np.abs(got - table.fk(V)).max() < 1e-12


def test_mimic_of_a_fixed_joint_is_refused() -> None:
    text = robot_text(
        4, joint("j1", "revolute", "l0", "l1"),
        joint("j2", "revolute", "l1", "l2", "0.5 0 0", extra=MIMIC.format(lead="f", m=1, o=0)),
        '<joint name="f" type="fixed"><parent link="l0"/><child link="l3"/></joint>')
    with pytest.raises(NotDHExpressible, match="which does not move on its own") as err:
        loads_quiet(text).dh("l0", "l2", mimic="coupled")
    assert err.value.joint == "j2"


def test_dh_table_rejects_a_row_whose_variable_is_missing() -> None:
    rows = (DHRow("j1", "R", 0.0, 0.0, 1.0, 0.0), DHRow("j2", "R", 0.0, 0.0, 1.0, 0.0,
                                                       mimic=("jz", 1.0, 0.0)))
    assert DHTable(rows).variables == ("j1", "jz")
    with pytest.raises(ValueError, match="'jz' is not among"):
        DHTable(rows, variables=("j1",))


def test_to_rtb_of_a_coupled_table_warns_with_the_relation(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """DHRobot has no coupled joints: every row is exported and a warning says how to
    drive the coupled one (a stand-in module records what would be built)."""
    import types

    made: dict[str, object] = {}

    class Link:
        def __init__(self, **kw: object) -> None:
            self.kw = kw

    def robot(links: list[Link], **kw: object) -> str:
        made["links"] = links
        return "bot"

    fake = types.ModuleType("roboticstoolbox")
    for name in ("RevoluteDH", "PrismaticDH", "RevoluteMDH", "PrismaticMDH"):
        setattr(fake, name, Link)
    fake.DHRobot = robot  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "roboticstoolbox", fake)
    table = loads_quiet(finger_chain()).dh("l0", "l3", mimic="coupled")
    with pytest.warns(UserWarning, match=r"j2 = 2 \* jx \+ 0.1.*row_values"):
        assert table.to_rtb() == "bot"
    assert len(made["links"]) == 2  # type: ignore[arg-type]
    assert np.allclose(table.row_values([0.3, 0.2]), [0.3, 0.5])


def test_rows_with_the_same_name_keep_one_variable_each() -> None:
    rows = (DHRow("j", "R", 0.0, 0.0, 1.0, 0.0), DHRow("j", "R", 0.0, 0.0, 1.0, 0.0))
    table = DHTable(rows)
    assert table.dof == 2
    # Two unit links at q = (pi/2, -pi/2): the tip at (1, 1) (hand calculation).
    assert np.allclose(table.fk([PI / 2, -PI / 2])[:3, 3], [1.0, 1.0, 0.0], atol=1e-15)
