"""urdfkit.dask: FK and IK on dask arrays, on a LocalCluster with two worker processes.

Expected values: FK blocks against urdfkit's in-process FK of the same array (and the
poses of the IK answers against their targets); IK on the cluster against the same
graph run in-process (block seeds make them identical).  Every wait has a timeout.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from conftest import erd_file, load_quiet
from urdfkit.kinematics import random_configuration

da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")

import urdfkit.dask as udask  # noqa: E402


def test_robot_travels_as_urdf_text() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    ref = udask.RobotText.of(robot)
    blob = pickle.dumps(ref)
    assert len(blob) < 3 * len(ref.text)            # the text, not a compiled tree
    assert pickle.loads(blob).robot() == robot


def test_fk_and_ik_on_a_local_cluster_match_the_in_process_run() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    q = random_configuration(robot, 80, rng=0)
    Q = da.from_array(q, chunks=(20, robot.dof))
    T_lazy = udask.fk(robot, Q, "tool0")
    q0 = da.from_array(random_configuration(robot, 80, rng=1), chunks=(20, robot.dof))
    res = udask.ik(robot, T_lazy, "tool0", q0=q0, seed=3)
    local = udask.ik(robot, T_lazy, "tool0", q0=q0, seed=3)
    want = da.compute(T_lazy, local.q, local.success, scheduler="synchronous")

    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, timeout=60)
    try:
        with distributed.Client(cluster, timeout=60) as client:
            futures = client.compute([T_lazy, res.q, res.success, res.pos_error])
            T, qs, ok, perr = [f.result(timeout=120) for f in futures]
            workers = client.run(lambda: 1, wait=True)
            assert len(workers) == 2
    finally:
        cluster.close(timeout=30)
    np.testing.assert_allclose(T, robot.fk(q, "tool0"), atol=1e-15)
    np.testing.assert_array_equal(T, want[0])
    np.testing.assert_array_equal(qs, want[1])
    np.testing.assert_array_equal(ok, want[2])
    assert ok.mean() >= 0.98
    X = robot.fk(qs[ok], "tool0")
    assert np.linalg.norm(X[:, :3, 3] - T[ok][:, :3, 3], axis=-1).max() <= 1e-6
    assert perr[ok].max() <= 1e-6


def test_bad_shapes_are_refused_before_any_work() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    with pytest.raises(udask.BadArgumentError):
        udask.fk(robot, da.zeros((10, 3), chunks=5), "tool0")
    with pytest.raises(udask.BadArgumentError):
        udask.ik(robot, da.zeros((10, 3, 3), chunks=5), "tool0")
