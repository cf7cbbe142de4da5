"""Analytic IK from the DH table: every solution verified by the URDF's FK.

Expected values: the configuration a pose was made from must be among the solutions;
every solution is checked here again by pinocchio's FK of the URDF (independent of the
table and of urdfkit's FK); the solution set is compared with numeric solves started
from many random seeds (a second, independent method).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import rtbdata

from _helpers import pin_chain_fk
from conftest import erd_file, load_quiet
from urdfkit.errors import NotAnalytic
from urdfkit.ik import analytic
from urdfkit.kinematics import random_configuration

PUMA = (Path(rtbdata.__file__).parent / "xacro/unimation_puma560_description/urdf/"
        "puma560_robot.urdf")
# (file, tip, family, share of poses with all 8 branches real).  A Puma pose has 8
# solutions away from singularities; for a UR arm a (joint 1, joint 5) branch can leave
# the planar elbow problem out of reach, so some poses have 6, 4 or 2.
ARMS = {"ur5": (erd_file("ur5_robot.urdf"), "tool0", "three-parallel", 0.6),
        "puma560": (PUMA, None, "spherical-wrist", 0.99)}


def _wrapped(x: np.ndarray) -> np.ndarray:
    return (x + np.pi) % (2 * np.pi) - np.pi


@pytest.mark.parametrize("name", list(ARMS))
def test_all_eight_solutions_verified_by_pinocchio(name: str) -> None:
    path, tip, family, eight = ARMS[name]
    robot = load_quiet(path)
    solver = analytic(robot, None, tip, limits=False)
    assert solver.family == family
    n = 1000
    q = random_configuration(robot, n, rng=0)
    T = robot.fk(q, solver.tip_link, base=solver.base_link)
    Q, valid = solver.solve_batch(T)
    counts = valid.sum(axis=1)
    assert np.mean(counts == 8) >= eight, np.bincount(counts)
    assert np.all(counts % 2 == 0) or name == "puma560"   # UR branches come in pairs
    # The configuration the pose came from is one of them.
    diff = np.abs(_wrapped(Q - q[:, None, solver._cols])).max(axis=-1)
    assert np.mean(np.nanmin(diff, axis=1) < 1e-6) >= 0.995
    # Every solution of 100 poses, by pinocchio.
    model = pin.buildModelFromUrdf(str(path))
    sols = Q[:100][valid[:100]]
    goal = np.repeat(T[:100], valid[:100].sum(axis=1), axis=0)
    X = pin_chain_fk(model, solver.base_link, solver.tip_link, solver.joints, sols)
    assert np.abs(X - goal).max() <= 1e-9


def test_limits_drop_the_branches_outside_them() -> None:
    robot = load_quiet(PUMA)
    solver = analytic(robot)
    q = random_configuration(robot, 300, rng=1)
    T = robot.fk(q, solver.tip_link, base=solver.base_link)
    Q, valid = solver.solve_batch(T)
    t = robot.tree()
    lo, hi = t.lower[solver._cols], t.upper[solver._cols]
    sols = Q[valid]
    assert np.all((sols >= lo) & (sols <= hi))
    assert valid.sum(axis=1).min() >= 1            # the pose's own q is inside


def test_single_pose_solutions_agree_with_numeric_solves_from_many_seeds() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    solver = analytic(robot, None, "tool0")
    q = random_configuration(robot, rng=3)
    T = robot.fk(q, "tool0")
    sols = solver.solve(T)
    assert 1 <= len(sols) <= 8
    # Numeric solves from 64 random seeds each land on one of the analytic solutions.
    res = robot.ik(np.broadcast_to(T, (64, 4, 4)), "tool0",
                   q0=random_configuration(robot, 64, rng=4), seed=0, tol_pos=1e-10,
                   tol_rot=1e-10)
    found = _wrapped(res.q[res.success][:, None, :] - sols[None]).__abs__().max(axis=-1)
    assert res.success.mean() > 0.9
    assert np.all(found.min(axis=1) < 1e-6)
    # And they reach more than one of them: the set is really several branches.
    assert len(set(found.argmin(axis=1).tolist())) >= 2


def test_other_geometries_raise_not_analytic() -> None:
    panda = load_quiet(erd_file("panda.urdf"))
    with pytest.raises(NotAnalytic) as info:
        analytic(panda, None, "panda_link8")
    assert info.value.code == "not-analytic" and "7 joints" in str(info.value)


def test_cli_all_solutions_prints_every_verified_solution(
        capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from urdfkit._so3 import matrix_to_rpy
    from urdfkit.cli import main

    path = erd_file("ur5_robot.urdf")
    robot = load_quiet(path)
    T = robot.fk(random_configuration(robot, rng=21), "tool0")
    xyz = ",".join(repr(float(v)) for v in T[:3, 3])
    rpy = ",".join(repr(float(v)) for v in matrix_to_rpy(T[:3, :3]))
    code = main(["ik", str(path), "--link", "tool0", f"--xyz={xyz}", f"--rpy={rpy}",
                 "--all-solutions", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"] is True and 2 <= len(out["solutions"]) <= 8
    Q = np.array([[s[j] for j in robot.joint_order] for s in out["solutions"]])
    X = robot.fk(Q, "tool0")
    assert np.abs(X - T).max() <= 1e-9
    # Not analytic: a clean coded error, exit 1.
    panda = erd_file("panda.urdf")
    code = main(["ik", str(panda), "--link", "panda_link8", "--xyz=0.3,0,0.5",
                 "--rpy=0,0,0", "--all-solutions"])
    err = capsys.readouterr().err
    assert code == 1 and "[not-analytic]" in err and "Traceback" not in err


# -- DHTable.ik() -------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(ARMS))
def test_table_ik_is_the_solver_analytic_returns(name: str) -> None:
    path, tip, family, _ = ARMS[name]
    robot = load_quiet(path)
    table = robot.dh(None, tip)
    assert table.source_robot is robot
    solver = table.ik(limits=False)
    ref = analytic(robot, None, tip, limits=False)
    assert solver.checked_against == "urdf" and solver.family == family
    assert (solver.base_link, solver.tip_link, solver.joints) == \
        (ref.base_link, ref.tip_link, ref.joints)
    q = random_configuration(robot, 200, rng=7)
    T = robot.fk(q, ref.tip_link, base=ref.base_link)
    Q, valid = solver.solve_batch(T)
    Qr, valid_r = ref.solve_batch(T)
    assert np.array_equal(valid, valid_r) and valid.any(axis=1).all()
    np.testing.assert_array_equal(Q[valid], Qr[valid_r])
    # Verified by pinocchio's FK of the URDF.
    X = pin_chain_fk(pin.buildModelFromUrdf(str(path)), ref.base_link, ref.tip_link,
                     ref.joints, Q[valid])
    assert np.abs(X - np.repeat(T, valid.sum(axis=1), axis=0)).max() <= 1e-9


HALF_PI = np.pi / 2
# Published standard DH tables (d, a, alpha per joint, theta offsets 0): the Puma 560
# (Corke, Robotics Toolbox `mdl_puma560`) and the UR5 (Universal Robots' DH page).
PUBLISHED = {
    "puma560": ("spherical-wrist",
                [(0.0, 0.0, HALF_PI), (0.0, 0.4318, 0.0), (0.15005, 0.0203, -HALF_PI),
                 (0.4318, 0.0, HALF_PI), (0.0, 0.0, -HALF_PI), (0.0, 0.0, 0.0)]),
    "ur5": ("three-parallel",
            [(0.089159, 0.0, HALF_PI), (0.0, -0.425, 0.0), (0.0, -0.39225, 0.0),
             (0.10915, 0.0, HALF_PI), (0.09465, 0.0, -HALF_PI), (0.0823, 0.0, 0.0)]),
    # The same arms with a parallel axis pointing the other way (alpha = pi turns it),
    # and offsets along the parallel axes: the closed forms must follow the sense.
    "puma560-flipped": ("spherical-wrist",
                        [(0.0, 0.0, HALF_PI), (0.05, 0.4318, np.pi), (0.15005, 0.0203, -HALF_PI),
                         (0.4318, 0.0, HALF_PI), (0.0, 0.0, -HALF_PI), (0.0, 0.0, 0.0)]),
    "ur5-flipped": ("three-parallel",
                    [(0.089159, 0.0, HALF_PI), (0.05, -0.425, 0.0), (-0.03, -0.39225, np.pi),
                     (0.10915, 0.0, HALF_PI), (0.09465, 0.0, -HALF_PI), (0.0823, 0.0, 0.0)]),
}


@pytest.mark.parametrize("name", list(PUBLISHED))
def test_a_table_without_a_robot_is_checked_by_its_own_fk(name: str) -> None:
    from urdfkit.dh import DHRow, DHTable

    family, params = PUBLISHED[name]
    table = DHTable(tuple(DHRow(f"j{i}", "R", 0.0, d, a, al)
                          for i, (d, a, al) in enumerate(params, 1)))
    assert table.source_robot is None
    solver = table.ik()
    assert solver.family == family and solver.checked_against == "table"
    assert solver.joints == ("j1", "j2", "j3", "j4", "j5", "j6")
    rng = np.random.default_rng(11)
    q = rng.uniform(-np.pi, np.pi, (300, 6))
    T = table.fk(q)
    Q, valid = solver.solve_batch(T)
    # Each solution reproduces the pose by the table's FK (A_1 ... A_6 composed by the
    # table, not the solver's chain), and the configuration the pose came from is found.
    assert valid.any(axis=1).all()
    X = table.fk(Q[valid])
    assert np.abs(X - np.repeat(T, valid.sum(axis=1), axis=0)).max() <= 1e-9
    diff = np.abs(_wrapped(Q - q[:, None])).max(axis=-1)
    assert np.mean(np.nanmin(diff, axis=1) < 1e-6) >= 0.99
    if name not in ARMS:
        return
    # A JSON round trip or an edit loses the robot too: the same check, the same answer.
    robot_table = load_quiet(ARMS[name][0]).dh(None, ARMS[name][1])
    again = DHTable.from_json(robot_table.to_json()).ik(limits=False)
    assert again.checked_against == "table"
    assert dataclasses.replace(robot_table, notes=()).source_robot is None


def test_modified_tables_and_other_chains() -> None:
    robot = load_quiet(PUMA)
    modified = robot.dh(convention="modified")
    solver = modified.ik()                     # extracted again, standard, from the robot
    assert solver.table.convention == "standard" and solver.checked_against == "urdf"
    from urdfkit.dh import DHTable

    with pytest.raises(NotAnalytic, match="standard-convention") as info:
        DHTable.from_dict(modified.to_dict()).ik()
    assert info.value.code == "not-analytic"
    panda = load_quiet(erd_file("panda.urdf"))
    with pytest.raises(NotAnalytic, match="7 joints"):
        panda.dh(None, "panda_link8").ik()


def test_the_check_rejects_what_it_cannot_confirm() -> None:
    # A tolerance below rounding: the closed form still finds the branches, and the
    # URDF check (errors ~1e-16 m) refuses every one of them instead of passing them on.
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    q = random_configuration(robot, 50, rng=12)
    T = robot.fk(q, "tool0")
    assert not analytic(robot, None, "tool0", tol=1e-300).solve_batch(T)[1].any()
    # A table edited away from the URDF it came from: its own FK is the check, and the
    # solutions it returns are not solutions of the URDF.
    table = robot.dh(None, "tool0")
    rows = list(table.rows)
    rows[1] = dataclasses.replace(rows[1], a=rows[1].a + 1e-3)
    edited = dataclasses.replace(table, rows=tuple(rows))
    solver = edited.ik(limits=False)
    Q, valid = solver.solve_batch(T)
    assert solver.checked_against == "table" and valid.any()
    assert np.abs(edited.fk(Q[valid]) - np.repeat(T, valid.sum(1), axis=0)).max() <= 1e-9
    X = robot.fk(analytic(robot, None, "tool0").full(Q[valid]), "tool0")
    assert np.abs(X - np.repeat(T, valid.sum(1), axis=0)).max() > 1e-4


# -- seeding the numeric solver ------------------------------------------------------------

@pytest.mark.parametrize("name", list(ARMS))
def test_analytic_start_solves_where_a_bad_start_fails(name: str) -> None:
    path, tip, _, _ = ARMS[name]
    robot = load_quiet(path)
    solver = analytic(robot, None, tip)
    q = random_configuration(robot, 200, rng=13)
    T = robot.fk(q, solver.tip_link)
    # A deliberately bad start: every joint at its lower limit, no restarts, few steps.
    bad = np.broadcast_to(robot.tree().lower, q.shape).copy()
    plain = robot.ik(T, solver.tip_link, q0=bad, restarts=0, max_iter=8, analytic=False)
    seeded = robot.ik(T, solver.tip_link, q0=bad, restarts=0, max_iter=8, analytic=True)
    assert (~plain.success).sum() >= 20, plain.success.mean()
    assert seeded.success.all()
    # The start was the verified closed-form solution nearest q0, kept as it is.
    Q, valid = solver.solve_batch(T)
    d = np.where(valid, np.square(Q - bad[:, None, solver._cols]).sum(axis=-1), np.inf)
    nearest = Q[np.arange(len(q)), d.argmin(axis=1)]
    assert np.abs(seeded.q[:, solver._cols] - nearest).max() <= 1e-9
    # Checked by pinocchio's FK of the URDF.
    X = pin_chain_fk(pin.buildModelFromUrdf(str(path)), solver.base_link, solver.tip_link,
                     solver.joints, seeded.q[:, solver._cols])
    assert np.abs(X - T).max() <= 1e-9


def test_analytic_start_is_automatic_without_q0_and_optional() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    T = robot.fk(random_configuration(robot, 100, rng=14), "tool0")
    auto = robot.ik(T, "tool0", restarts=0)
    off = robot.ik(T, "tool0", restarts=0, analytic=False)
    assert auto.success.all() and np.all(auto.iterations == 1)
    assert np.mean(off.iterations) > 2
    # A q0 of one's own is used as given unless analytic=True.
    q0 = random_configuration(robot, 100, rng=15)
    given = robot.ik(T, "tool0", q0=q0, restarts=0, max_iter=1)
    assert not given.success.all()
    # Chains without a closed form: nothing changes by default; True is an error.
    panda = load_quiet(erd_file("panda.urdf"))
    Tp = panda.fk(random_configuration(panda, 5, rng=16), "panda_link8")
    assert panda.ik(Tp, "panda_link8", seed=0).success.all()
    with pytest.raises(NotAnalytic, match="7 joints"):
        panda.ik(Tp, "panda_link8", analytic=True)
    from urdfkit.errors import BadArgumentError

    with pytest.raises(BadArgumentError, match="analytic=True needs") as info:
        robot.ik(T[:, :3, 3], "tool0", mode="position", analytic=True)
    assert info.value.code == "bad-argument"


def _joint(name: str, kind: str, parent: str, child: str, xyz: str, rpy: str = "0 0 0",
           axis: str = "") -> str:
    extra = (f'<axis xyz="{axis}"/><limit lower="-6.2832" upper="6.2832" effort="1" '
             'velocity="1"/>') if kind == "revolute" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child '
            f'link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/>{extra}</joint>')


# A UR5-like arm whose chain is awkward for a specialised FK: the base link is not the
# root, a fixed joint with a turn about the parallel axes sits between two moving joints,
# the elbow axis is negated, and the tool has a generic rotation (dense constants next
# to axis permutations).
AWKWARD = "<robot name='awkward'>" + "".join(
    f'<link name="{n}"/>' for n in ("world", "base", "l1", "l2", "l2b", "l3", "l4", "l5",
                                     "l6", "tool")) + "".join([
    _joint("mount", "fixed", "world", "base", "0.1 0.2 0.3", "0.1 0.2 0.3"),
    _joint("pan", "revolute", "base", "l1", "0 0 0.089159", axis="0 0 1"),
    _joint("lift", "revolute", "l1", "l2", "0 0.13585 0", "0 1.5707963267948966 0", "0 1 0"),
    _joint("bend", "fixed", "l2", "l2b", "0.01 0 0.02", "0 0.3 0"),
    _joint("elbow", "revolute", "l2b", "l3", "0 -0.1197 0.425", axis="0 -1 0"),
    _joint("w1", "revolute", "l3", "l4", "0 0 0.39225", "0 1.5707963267948966 0", "0 1 0"),
    _joint("w2", "revolute", "l4", "l5", "0 0.093 0", axis="0 0 1"),
    _joint("w3", "revolute", "l5", "l6", "0 0 0.09465", axis="0 1 0"),
    _joint("flange", "fixed", "l6", "tool", "0.01 0.0823 0.02", "0.3 -0.2 1.0"),
]) + "</robot>"


def test_the_check_is_the_fk_of_an_awkward_urdf_chain(tmp_path: Path) -> None:
    from conftest import loads_quiet

    robot = loads_quiet(AWKWARD)
    solver = analytic(robot, "base", "tool", limits=False)
    assert solver.family == "three-parallel"
    assert solver.joints == ("pan", "lift", "elbow", "w1", "w2", "w3")
    q = random_configuration(robot, 400, rng=17)
    T = robot.fk(q, "tool", base="base")
    Q, valid = solver.solve_batch(T)
    diff = np.abs(_wrapped(Q - q[:, None, solver._cols])).max(axis=-1)
    assert np.mean(np.nanmin(diff, axis=1) < 1e-6) >= 0.995
    path = tmp_path / "awkward.urdf"
    path.write_text(AWKWARD, encoding="utf-8")
    X = pin_chain_fk(pin.buildModelFromUrdf(str(path)), "base", "tool", solver.joints,
                     Q[valid])
    assert np.abs(X - np.repeat(T, valid.sum(axis=1), axis=0)).max() <= 1e-9


@pytest.mark.parametrize("name", list(ARMS))
def test_singular_poses_return_verified_distinct_solutions(name: str) -> None:
    # Wrist joint 5 at zero: the wrist flips meet and joints 4 and 6 share one turn.
    # What comes back is verified and no solution twice; a pose whose branches all
    # miss the 1e-9 check (rounding at the singularity) returns none, never a wrong one.
    path, tip, _, _ = ARMS[name]
    robot = load_quiet(path)
    solver = analytic(robot, None, tip, limits=False)
    q = random_configuration(robot, 20, rng=18)
    q[:, solver._cols[4]] = 0.0
    T = robot.fk(q, solver.tip_link)
    Q, valid = solver.solve_batch(T)
    assert valid.any(axis=1).mean() >= 0.9
    for sols in (Q[i][valid[i]] for i in range(len(q)) if valid[i].sum() > 1):
        gaps = np.abs(sols[:, None] - sols[None]).max(axis=-1) + np.eye(len(sols))
        assert gaps.min() >= 1e-9
    X = robot.fk(solver.full(Q[valid]), solver.tip_link)
    assert np.abs(X - np.repeat(T, valid.sum(axis=1), axis=0)).max() <= 1e-9


def test_duplicate_branches_are_dropped_once() -> None:
    from urdfkit.ik._analytic import _duplicates

    rng = np.random.default_rng(19)
    Q = rng.uniform(-3, 3, (6, 8, 3))
    valid = np.ones((8, 3), dtype=bool)
    Q[:, 3, 0] = Q[:, 1, 0] + 5e-10          # pose 0: branch 3 repeats branch 1
    Q[:, 5, 1] = Q[:, 2, 1]                  # pose 1: branch 5 repeats branch 2 ...
    valid[2, 1] = False                      # ... which is not a solution: 5 stays
    Q[:, 7, 2] = Q[:, 0, 2] + 2e-9           # pose 2: 2e-9 apart, two solutions
    Q[:, 6, 2] = Q[:, 4, 2]                  # and an exact repeat
    expected = np.zeros((8, 3), dtype=bool)
    expected[3, 0] = expected[6, 2] = True
    np.testing.assert_array_equal(_duplicates(Q, valid), expected)


def test_a_batch_gives_what_each_pose_alone_gives_across_chunks() -> None:
    # 1,030 poses run as chunks of 1,024 and 6; each pose solved alone must agree.
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    solver = analytic(robot, None, "tool0")
    q = random_configuration(robot, 1030, rng=20)
    T = robot.fk(q, "tool0")
    Q, valid = solver.solve_batch(T)
    for i in (0, 1023, 1024, 1029):
        np.testing.assert_array_equal(solver.solve(T[i]), Q[i][valid[i]])
    empty_q, empty_valid = solver.solve_batch(np.zeros((0, 4, 4)))
    assert empty_q.shape == (0, 8, 6) and empty_valid.shape == (0, 8)


def test_near_singular_branches_are_polished_onto_the_pose() -> None:
    # Joint 5 within 1e-9..1e-5 rad of the wrist singularity: the arccos that gives it
    # loses half the digits, and most branches miss 1e-9 by a little.  Gauss-Newton
    # steps on the URDF chain bring them back; pinocchio confirms every one.
    robot = load_quiet(PUMA)
    solver = analytic(robot, limits=False)
    rng = np.random.default_rng(21)
    q = random_configuration(robot, 300, rng=22)
    q[:, solver._cols[4]] = rng.choice([-1.0, 1.0], 300) * 10 ** rng.uniform(-9, -5, 300)
    T = robot.fk(q, solver.tip_link)
    Q, valid = solver.solve_batch(T)
    assert valid.all(axis=1).mean() >= 0.9, valid.sum(axis=1).mean()   # 8 branches each
    X = pin_chain_fk(pin.buildModelFromUrdf(str(PUMA)), solver.base_link, solver.tip_link,
                     solver.joints, Q[valid])
    assert np.abs(X - np.repeat(T, valid.sum(axis=1), axis=0)).max() <= 1e-9
