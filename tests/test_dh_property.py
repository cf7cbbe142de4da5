"""Property tests of DH extraction: random DH tables round-trip through URDF, and random
URDF chains (parallel, intersecting, coincident axes, prismatic and fixed joints) give
tables whose FK matches pinocchio's."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import urdfkit
from _helpers import (
    angles,
    chain_xml,
    configurations,
    dh_reference,
    joint_specs,
    lengths,
    pin_chain_fk,
)
from conftest import loads_quiet
from urdfkit import NotDHExpressible
from urdfkit.dh import DHRow, DHTable, to_robot
from urdfkit.kinematics import fk

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])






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
