"""Property tests of DH extraction: random DH tables round-trip through URDF, and random
URDF chains (parallel, intersecting, coincident axes, prismatic and fixed joints) give
tables whose FK matches pinocchio's."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import urdfkit
from _helpers import dh_reference, pin_chain_fk
from conftest import loads_quiet
from urdfkit import NotDHExpressible
from urdfkit.dh import DHRow, DHTable, to_robot
from urdfkit.kinematics import fk

PI = math.pi
SPECIAL_ANGLES = [0.0, PI / 2, -PI / 2, PI, PI / 4, -PI / 3]
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def _clear(x: float) -> bool:
    """Away from multiples of pi/2 by 1e-3 unless exactly on one.

    Axes parallel to within about 1e-9..1e-7 rad are not DH-expressible to 1e-9 in
    floating point (their common normal is thousands of km away); real files reach that
    only through rounded angles, which ``snap`` handles.  The generators avoid that
    window; tests/test_dh_nearparallel.py covers it.
    """
    k = round(x / (PI / 2))
    off = abs(x - k * PI / 2)
    return off == 0.0 or off > 1e-3


angles = st.one_of(st.sampled_from(SPECIAL_ANGLES),
                   st.floats(-PI, PI, allow_subnormal=False).filter(_clear))
lengths = st.one_of(st.just(0.0), st.floats(-1.0, 1.0, allow_subnormal=False))


@st.composite
def transforms(draw: Any) -> np.ndarray:
    if draw(st.booleans()):
        return np.eye(4)
    from urdfkit._so3 import origin_matrix

    xyz = [draw(lengths) for _ in range(3)]
    rpy = [draw(angles) for _ in range(3)]
    out: np.ndarray = origin_matrix(xyz, rpy)
    return out


@st.composite
def dh_tables(draw: Any) -> DHTable:
    n = draw(st.integers(1, 6))
    rows = []
    for i in range(n):
        kind = draw(st.sampled_from("RP"))
        qlim = draw(st.sampled_from([None, (-2.0, 2.0)])) if kind == "R" else (-0.5, 0.5)
        rows.append(DHRow(f"j{i + 1}", kind, draw(angles), draw(lengths), draw(lengths),
                          draw(angles), qlim))
    return DHTable(tuple(rows), draw(st.sampled_from(["standard", "modified"])),
                   draw(transforms()), draw(transforms()))


def configurations(table: DHTable, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo = np.array([r.qlim[0] if r.qlim else -PI for r in table.rows])
    hi = np.array([r.qlim[1] if r.qlim else PI for r in table.rows])
    out: np.ndarray = lo + (hi - lo) * rng.random((n, table.dof))
    return out


@SETTINGS
@given(dh_tables(), st.integers(0, 2**31 - 1))
def test_dh_table_to_urdf_and_back(table: DHTable, seed: int) -> None:
    robot = loads_quiet(urdfkit.dumps(to_robot(table, "random")))
    Q = configurations(table, 25, seed)
    rows = [(r.theta, r.d, r.a, r.alpha) for r in table.rows]
    kinds = "".join(table.types)
    ref = np.array([table.base @ dh_reference(rows, kinds, q, table.convention) @ table.tool
                    for q in Q])
    assert np.abs(table.fk(Q) - ref).max() < 1e-12
    for conv in ("standard", "modified"):
        back = robot.dh(convention=conv)
        assert back.joint_names == table.joint_names
        assert back.max_error < 1e-9
        assert np.abs(back.fk(Q) - ref).max() < 1e-9


axes = st.one_of(
    st.sampled_from([(0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 0, -1), (-1, 0, 0), (1, 1, 0)]),
    st.tuples(*[st.floats(-1, 1).filter(lambda v: v == 0 or abs(v) > 1e-3)] * 3)
    .filter(lambda a: math.sqrt(sum(v * v for v in a)) > 0.1))


@st.composite
def joint_specs(draw: Any) -> tuple[str, tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    kind = draw(st.sampled_from(["revolute", "continuous", "prismatic", "fixed"]))
    axis = draw(axes)
    # Origins that make the axes meet (xyz = 0), run parallel (rpy = 0, same axis) or
    # coincide (both, and xyz along the axis), or anything.
    shape = draw(st.sampled_from(["zero", "along", "any"]))
    if shape == "zero":
        xyz: tuple[float, ...] = (0.0, 0.0, 0.0)
    elif shape == "along":
        s = draw(lengths)
        xyz = tuple(s * v for v in axis)
    else:
        xyz = tuple(draw(lengths) for _ in range(3))
    rpy = draw(st.one_of(st.just((0.0, 0.0, 0.0)), st.tuples(angles, angles, angles)))
    return kind, xyz, rpy, tuple(float(v) for v in axis)


def chain_xml(specs: list[tuple[str, tuple[float, ...], tuple[float, ...],
                                tuple[float, ...]]]) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(len(specs) + 1))
    joints = ""
    for i, (kind, xyz, rpy, axis) in enumerate(specs):
        lim = ('<limit lower="-2" upper="2" effort="1" velocity="1"/>'
               if kind in ("revolute", "prismatic") else "")
        joints += (f'<joint name="j{i + 1}" type="{kind}"><parent link="l{i}"/>'
                   f'<child link="l{i + 1}"/><origin xyz="{" ".join(map(repr, xyz))}" '
                   f'rpy="{" ".join(map(repr, rpy))}"/><axis xyz="{" ".join(map(repr, axis))}"/>'
                   f"{lim}</joint>")
    return f'<robot name="chain">{links}{joints}</robot>'


@SETTINGS
@given(st.lists(joint_specs(), min_size=1, max_size=6),
       st.sampled_from(["standard", "modified"]), st.integers(0, 2**31 - 1))
def test_random_urdf_chains_match_pinocchio(specs: list[Any], conv: str, seed: int) -> None:
    xml = chain_xml(specs)
    robot = loads_quiet(xml)
    tip = f"l{len(specs)}"
    if all(s[0] == "fixed" for s in specs):
        try:
            robot.dh(convention=conv)
        except NotDHExpressible as err:
            assert err.reason.startswith("no movable joint")
            return
        raise AssertionError("a chain of fixed joints gave a table")
    table = robot.dh(convention=conv)
    assert table.max_error < 1e-9
    assert table.tip_link == tip
    Q = configurations(table, 20, seed)
    ref = pin_chain_fk(pin.buildModelFromXML(xml), "l0", tip, table.joint_names, Q)
    assert np.abs(table.fk(Q) - ref).max() < 1e-9
    kin = fk(robot.tree(), {n: Q[:, i] for i, n in enumerate(table.joint_names)}, link=tip)
    assert np.abs(table.fk(Q) - kin).max() < 1e-9
