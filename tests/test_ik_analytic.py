"""Analytic IK from the DH table: every solution verified by the URDF's FK.

Expected values: the configuration a pose was made from must be among the solutions;
every solution is checked here again by pinocchio's FK of the URDF (independent of the
table and of urdfkit's FK); the solution set is compared with numeric solves started
from many random seeds (a second, independent method).
"""

from __future__ import annotations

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
