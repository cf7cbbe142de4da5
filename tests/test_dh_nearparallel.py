"""DH extraction on nearly parallel axes: every angle from 1e-12 to 1e-2 rad, four pair
geometries, both conventions.  Each case either gives a table whose FK matches
pinocchio's FK of the URDF, or refuses with a coded NotDHExpressible that names the two
joints, their angle, and a snap that makes the chain verify.  Never any other exception,
and never a message blaming urdfkit."""

from __future__ import annotations

import inspect
import math
import pickle
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import urdfkit
import urdfkit.dh
import urdfkit.dh._build
from _helpers import chain_xml, configurations, joint_specs, pin_chain_fk
from conftest import loads_quiet
from urdfkit import NotDHExpressible
from urdfkit.dh import MAX_ERROR, DHTable
from urdfkit.errors import CODES

#: Every half decade from 1e-12 to 1e-2 rad.
ANGLES = [10.0 ** (k / 2) for k in range(-24, -3)]
CONVENTIONS = ("standard", "modified")


def joint(name: str, parent: str, child: str, kind: str, xyz: str, rpy: str,
          axis: str = "0 0 1") -> str:
    lim = '<limit lower="-2" upper="2" effort="1" velocity="1"/>' if kind == "revolute" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f"{lim}</joint>")


def chain_text(j2_xyz: str, j2_rpy: str, j2_axis: str = "0 0 1") -> str:
    """j1 (z through the origin) -> j2 (the pair under test) -> j3 (a well-conditioned
    skew axis along x) -> a fixed tip, so the tilt has a downstream lever."""
    links = "".join(f'<link name="l{i}"/>' for i in range(5))
    return ('<robot name="near">' + links
            + joint("j1", "l0", "l1", "revolute", "0 0 0.1", "0 0 0")
            + joint("j2", "l1", "l2", "revolute", j2_xyz, j2_rpy, j2_axis)
            + joint("j3", "l2", "l3", "revolute", "0.2 0.1 0.3", "0 0 0", "1 0 0")
            + joint("tip", "l3", "l4", "fixed", "0.1 0 0.2", "0 0 0")
            + "</robot>")


#: The pair j1 -> j2 at angle ``eps`` from (anti-)parallel, as j2's origin and axis.
#: Axis 1 is z through the origin; the angles are exact in the file (tilt rpy = eps).
GEOMETRIES = {
    # Offset 0.5 m along x, axis 2 tilted towards x: coplanar lines meeting ~0.5/eps away.
    "parallel": lambda e: ("0.5 0 0", f"0 {e!r} 0", "0 0 1"),
    # The same with axis 2 pointing down: eps from anti-parallel.
    "antiparallel": lambda e: ("0.5 0 0", f"0 {e!r} 0", "0 0 -1"),
    # Both axes through (0, 0, 0.5): intersecting near the joints, at angle eps.
    "intersecting": lambda e: ("0 0 0.4", f"0 {e!r} 0", "0 0 1"),
    # Offset along x, tilted about x: skew, common normal along x (a = 0.5, alpha = eps).
    "skew": lambda e: ("0.5 0 0", f"{e!r} 0 0", "0 0 1"),
}


def random_q(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    out: np.ndarray = rng.uniform(-2.0, 2.0, (n, 3))
    return out


def pin_fk(text: str, joints: tuple[str, ...], Q: np.ndarray) -> np.ndarray:
    return pin_chain_fk(pin.buildModelFromXML(text), "l0", "l4", joints, Q)


def assert_matches_pinocchio(table: DHTable, text: str, seed: int) -> None:
    Q = random_q(20, seed)
    err = float(np.abs(table.fk(Q) - pin_fk(text, table.joint_names, Q)).max())
    assert err <= MAX_ERROR, err


def check_refusal(err: NotDHExpressible, robot: urdfkit.Robot, text: str, eps: float,
                  conv: str, seed: int) -> None:
    assert "bug" not in str(err).lower()
    assert err.code == "dh-ill-conditioned" and err.code in CODES
    assert err.joints == ("j1", "j2")
    assert err.angle == pytest.approx(eps, rel=1e-6, abs=1e-15)
    assert "'j1'" in str(err) and "'j2'" in str(err) and f"{err.angle:.3g} rad" in str(err)
    anti = "anti-parallel" in str(err)
    assert anti == (robot.joint("j2").axis_or_default[2] < 0)
    # The suggestion: a snap that makes the chain verify, and what it does to the FK.
    assert err.snap is not None and err.fk_change is not None
    assert f"snap={err.snap:g}" in str(err)
    table = robot.dh(convention=conv, snap=err.snap)
    assert table.max_error <= MAX_ERROR
    assert "j2" in table.snapped_joints
    # Snapping rounds the tilt eps away, so the tip turns by about eps; at q = 0 exactly
    # eps (the j2 origin's rotation), elsewhere at most eps (the tilt moves the rotated
    # axis, the rotation between the frames stays eps) plus the j1-j2 coupling, <= 3 eps.
    dp, dr = err.fk_change
    assert 0.5 * eps <= dr <= 3 * eps
    # ... and its position by at most the tilt times the lever (< 1.5 m here).
    assert dp <= 3 * 1.5 * eps
    # Against pinocchio's FK of the unsnapped URDF, the snapped table is off by about
    # that change (checked at other configurations: allow a factor 2).
    Q = random_q(20, seed)
    T, ref = table.fk(Q), pin_fk(text, table.joint_names, Q)
    assert float(np.linalg.norm(T[:, :3, 3] - ref[:, :3, 3], axis=-1).max()) <= 2 * dp + 1e-9


@pytest.mark.parametrize("conv", CONVENTIONS)
@pytest.mark.parametrize("geometry", list(GEOMETRIES))
def test_every_angle_builds_or_refuses_with_a_working_snap(geometry: str, conv: str) -> None:
    built, refused = [], []
    for k, eps in enumerate(ANGLES):
        text = chain_text(*GEOMETRIES[geometry](eps))
        robot = loads_quiet(text)
        try:
            table = robot.dh(convention=conv)
        except NotDHExpressible as err:
            check_refusal(err, robot, text, eps, conv, k)
            refused.append(eps)
            continue
        assert table.max_error <= MAX_ERROR
        assert_matches_pinocchio(table, text, k)
        built.append(eps)
    # The clear cases always build: 1e-3 rad and more, and the smallest angles (treated
    # as parallel, the tilt moves the FK by less than 1e-9).
    assert all(e in built for e in ANGLES if e >= 1e-3 or e <= 1e-11), refused
    if geometry in ("intersecting", "skew"):
        # The common normal is near the joints: nothing is ill-conditioned.
        assert not refused, refused


def test_the_reported_case_builds_or_refuses_but_never_blames_urdfkit() -> None:
    # Two z axes 0.5 m apart at 1e-7 rad: the common normal is 5e6 m away, which the
    # exact construction places to about 1e-9 (it used to be off by 8e-4 and called a bug).
    links = "".join(f'<link name="l{i}"/>' for i in range(4))
    text = ('<robot name="r">' + links
            + joint("j1", "l0", "l1", "revolute", "0 0 0", "0 0 0")
            + joint("j2", "l1", "l2", "revolute", "0.5 0 0", "0 1e-7 0")
            + joint("tip", "l2", "l3", "fixed", "0.3 0 0.2", "0 0 0") + "</robot>")
    robot = loads_quiet(text)
    for conv in CONVENTIONS:
        try:
            table = robot.dh(convention=conv)
        except NotDHExpressible as err:
            assert err.joints == ("j1", "j2") and err.snap is not None
            assert robot.dh(convention=conv, snap=err.snap).max_error <= MAX_ERROR
        else:
            Q = random_q(20, 7)[:, :2]
            ref = pin_chain_fk(pin.buildModelFromXML(text), "l0", "l3", ("j1", "j2"), Q)
            assert float(np.abs(table.fk(Q) - ref).max()) <= MAX_ERROR
            assert any("nearly parallel" in n for n in table.notes)
    assert "bug in urdfkit" not in inspect.getsource(urdfkit.dh)
    assert "bug in urdfkit" not in inspect.getsource(urdfkit.dh._build)


def test_a_refusal_in_the_ill_conditioned_window() -> None:
    # 1e-8 rad, 0.5 m apart, standard convention: the common normal is 5e7 m away
    # (placed there, the table is off by ~5e7 * 2.2e-16 = 1e-8), and treating the axes
    # as parallel moves the tip by ~1e-8 * 0.5 m: both above 1e-9, so it must refuse.
    text = chain_text("0.5 0 0", "0 1e-08 0")
    robot = loads_quiet(text)
    with pytest.raises(NotDHExpressible) as info:
        robot.dh()
    err = info.value
    check_refusal(err, robot, text, 1e-8, "standard", 3)
    # snap rounds 1e-8 up to two digits: exactly the deviation in the file.
    assert err.snap == 1e-8
    assert err.reason in str(err)


def test_leg_with_1_57075_for_half_pi() -> None:
    # A hip written with rpy 1.57075 (pi/2 - 4.6e-5) turns the pitch axis 4.6e-5 rad off
    # the knee's, in the plane of the 0.3 m thigh: their lines meet 0.3 / 4.6e-5 = 6.5 km
    # away, far enough for float64 (6.5e3 * 2.2e-16 = 1.4e-12): the table is exact for
    # the file, and snap rounds it to the intended pi/2.
    links = "".join(f'<link name="l{i}"/>' for i in range(5))
    text = ('<robot name="leg">' + links
            + joint("hip_roll", "l0", "l1", "revolute", "0 0 0", "0 0 0", "1 0 0")
            + joint("hip_pitch", "l1", "l2", "revolute", "0 0.05 0", "1.57075 0 0")
            + joint("knee", "l2", "l3", "revolute", "0 -0.3 0", "-1.5707963267948966 0 0",
                    "0 -1 0")
            + joint("foot", "l3", "l4", "fixed", "0 0 -0.3", "0 0 0") + "</robot>")
    robot = loads_quiet(text)
    for conv in CONVENTIONS:
        table = robot.dh(convention=conv)
        Q = random_q(20, 11)
        ref = pin_chain_fk(pin.buildModelFromXML(text), "l0", "l4", table.joint_names, Q)
        assert float(np.abs(table.fk(Q) - ref).max()) <= MAX_ERROR
        snapped = robot.dh(convention=conv, snap=1e-4)
        assert snapped.snapped_joints == ("hip_pitch",)
        # The knee and hip pitch axes are parallel once snapped: a = thigh length.
        assert any("'hip_pitch' and 'knee' are parallel" in n for n in snapped.notes)


def test_hand_with_3_1416_for_pi() -> None:
    # A finger joint flipped by rpy 3.1416 (pi + 7.3e-6) about x: its axis is 7.3e-6 rad
    # from anti-parallel to the previous one, tilted in the plane of their 0.03 m offset.
    links = "".join(f'<link name="l{i}"/>' for i in range(5))
    text = ('<robot name="hand">' + links
            + joint("f1", "l0", "l1", "revolute", "0 0 0", "0 0 0")
            + joint("f2", "l1", "l2", "revolute", "0 0.03 0.04", "3.1416 0 0")
            + joint("f3", "l2", "l3", "revolute", "0 0.02 0.03", "0 0 0")
            + joint("tipf", "l3", "l4", "fixed", "0.02 0 0", "0 0 0") + "</robot>")
    robot = loads_quiet(text)
    for conv in CONVENTIONS:
        table = robot.dh(convention=conv)
        Q = random_q(20, 13)
        ref = pin_chain_fk(pin.buildModelFromXML(text), "l0", "l4", table.joint_names, Q)
        assert float(np.abs(table.fk(Q) - ref).max()) <= MAX_ERROR
        assert robot.dh(convention=conv, snap=1e-5).snapped_joints == ("f2",)


def test_not_dh_expressible_pickles_with_the_same_message() -> None:
    robot = loads_quiet(chain_text("0.5 0 0", "0 1e-08 0"))
    with pytest.raises(NotDHExpressible) as info:
        robot.dh()
    for err in (info.value, NotDHExpressible("a zero axis", "j2")):
        back = pickle.loads(pickle.dumps(err))
        assert type(back) is NotDHExpressible and str(back) == str(err)
        assert (back.reason, back.joint, back.joints, back.angle, back.snap,
                back.fk_change, back.code) == (err.reason, err.joint, err.joints, err.angle,
                                               err.snap, err.fk_change, err.code)
    assert isinstance(info.value, urdfkit.URDFError) and isinstance(info.value, ValueError)


def test_structural_refusals_keep_their_code_and_no_near_parallel_fields() -> None:
    text = chain_text("0.5 0 0", "0 0 0").replace('name="j2" type="revolute"',
                                                  'name="j2" type="planar"')
    with pytest.raises(NotDHExpressible) as info:
        loads_quiet(text).dh()
    err = info.value
    assert err.code == "dh-not-expressible" and err.code in CODES
    assert (err.joint, err.joints, err.angle, err.snap) == ("j2", None, None, None)


def test_exact_cross_product_keeps_the_normal_orthogonal_to_both_axes() -> None:
    # Two unit vectors 1e-9 rad apart: the float cross product's direction is off by
    # ~1e-16 / 1e-9 = 1e-7 rad; the exact one is orthogonal to both to ~1e-16.
    e = 1e-9
    u1 = np.array([0.0, 0.0, 1.0])
    u2 = np.array([math.sin(e) * 0.6, math.sin(e) * 0.8, math.cos(e)])
    c, _ = urdfkit.dh._build._exact_cross(u1, u2)
    n = c / np.linalg.norm(c)
    assert abs(float(n @ u1)) < 1e-15 and abs(float(n @ u2)) < 1e-15
    # Hand value: z x (0.6 s, 0.8 s, c) = (-0.8 s, 0.6 s, 0).
    assert n == pytest.approx([-0.8, 0.6, 0.0], abs=1e-15)


def test_a_wrong_accuracy_prediction_is_retried_on_the_far_normal() -> None:
    # Two axes 0.5 m apart at 1e-8 rad: placed on their common normal (5e7 m away) the
    # table is predicted off by ~2.2e-16 * 5e7 = 1.1e-8, so they are treated as parallel,
    # which moves the tip by ~1e-8 * 0.36 m and fails the check.  In the modified
    # convention this table evaluates far better than predicted (measured 2.5e-16), so
    # the retry on the far normal verifies: the table is returned, and matches pinocchio.
    links = "".join(f'<link name="l{i}"/>' for i in range(4))
    text = ('<robot name="r">' + links
            + joint("j1", "l0", "l1", "revolute", "0 0 0", "0 0 0")
            + joint("j2", "l1", "l2", "revolute", "0.5 0 0", "0 1e-8 0")
            + joint("tip", "l2", "l3", "fixed", "0.3 0 0.2", "0 0 0") + "</robot>")
    table = loads_quiet(text).dh(convention="modified")
    assert any("nearly parallel (1e-08 rad)" in n and "5e+07 m away" in n
               for n in table.notes), table.notes
    Q = random_q(20, 5)[:, :2]
    ref = pin_chain_fk(pin.buildModelFromXML(text), "l0", "l3", ("j1", "j2"), Q)
    assert float(np.abs(table.fk(Q) - ref).max()) <= MAX_ERROR


@st.composite
def parallel_prone_specs(draw: Any) -> tuple[str, tuple[float, ...], tuple[float, ...],
                                              tuple[float, ...]]:
    """A joint whose axis is often parallel to the previous one: axes along the base
    axes, origins turned by multiples of pi/2 or not at all, offsets up to 1 m."""
    kind = draw(st.sampled_from(["revolute", "revolute", "continuous", "prismatic", "fixed"]))
    axis = draw(st.sampled_from([(0.0, 0.0, 1.0), (0.0, 0.0, -1.0), (1.0, 0.0, 0.0),
                                 (0.0, 1.0, 0.0)]))
    quarter = st.sampled_from([0.0, 0.0, 0.0, math.pi / 2, -math.pi / 2, math.pi])
    rpy = draw(st.tuples(quarter, quarter, quarter))
    xyz = draw(st.tuples(*[st.floats(-1.0, 1.0, allow_subnormal=False)] * 3))
    return kind, xyz, rpy, axis


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.one_of(parallel_prone_specs(), joint_specs()), min_size=2, max_size=5),
       st.sampled_from(CONVENTIONS),
       st.lists(st.tuples(st.integers(0, 4), st.integers(0, 2), st.floats(-12, -2),
                          st.booleans()), min_size=1, max_size=3),
       st.integers(0, 2**31 - 1))
def test_random_chains_with_small_tilts_build_or_refuse_with_a_working_snap(
        specs: list[Any], conv: str, tilts: list[tuple[int, int, float, bool]],
        seed: int) -> None:
    # Random chains (parallel, intersecting, coincident, skew axes, prismatic and fixed
    # joints) with 1e-12..1e-2 rad added to some origin angles: the tilts that make
    # nearly parallel pairs out of parallel ones.
    specs = [list(s) for s in specs]
    for k, comp, log_eps, neg in tilts:
        spec = specs[k % len(specs)]
        rpy = list(spec[2])
        rpy[comp] += (-1.0 if neg else 1.0) * 10.0 ** log_eps
        spec[2] = tuple(rpy)
    xml = chain_xml([tuple(s) for s in specs])  # type: ignore[misc]
    robot = loads_quiet(xml)
    if all(s[0] == "fixed" for s in specs):
        return
    tip = f"l{len(specs)}"
    try:
        table = robot.dh(convention=conv)
    except NotDHExpressible as err:
        assert err.code == "dh-ill-conditioned" and "bug" not in str(err).lower()
        assert err.joints is not None and err.angle is not None and 0 < err.angle < 1e-4
        assert err.snap is not None and err.fk_change is not None
        table = robot.dh(convention=conv, snap=err.snap)
        assert table.max_error <= MAX_ERROR
        return
    assert table.max_error <= MAX_ERROR
    Q = configurations(table, 10, seed)
    ref = pin_chain_fk(pin.buildModelFromXML(xml), "l0", tip, table.joint_names, Q)
    assert float(np.abs(table.fk(Q) - ref).max()) <= MAX_ERROR


def test_huge_lengths_refuse_with_a_coded_error_too() -> None:
    # Offsets of 1e8 m: float64 resolves them to ~1e8 * 2.2e-16 = 2.2e-8 m, above the
    # 1e-9 check, with no nearly parallel pair to blame.
    links = "".join(f'<link name="l{i}"/>' for i in range(4))
    text = ('<robot name="big">' + links
            + joint("j1", "l0", "l1", "revolute", "0 0 0", "0 0 0")
            + joint("j2", "l1", "l2", "revolute", "1e8 0.3 0", "0.3 0.2 0.1")
            + joint("tip", "l2", "l3", "fixed", "0.3 1e7 0.2", "0.1 0.7 0") + "</robot>")
    robot = loads_quiet(text)
    for conv in CONVENTIONS:
        with pytest.raises(NotDHExpressible) as info:
            robot.dh(convention=conv)
        err = info.value
        assert err.code == "dh-ill-conditioned" and err.joints is None and err.snap is None
        assert "ill-conditioned" in str(err) and "bug" not in str(err).lower()
