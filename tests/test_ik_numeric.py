"""Numeric IK internals that the speed work changed: the compiled serial chain, mimic
joints' own limits, whole-turn joints, restarts, and single vs batched solves.

Expected values come from elsewhere than the solver: the chain's poses from urdfkit's
tree FK and pinocchio, its Jacobian from finite differences of FK, limits and the
reachable ranges computed by hand in the comments.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from _helpers import pin_chain_fk, planar_arm
from conftest import erd_file, load_quiet, loads_quiet
from urdfkit.ik import _chain, rotation_log
from urdfkit.ik import _numeric as num
from urdfkit.kinematics import random_configuration

# A chain with every case the compiler folds: fixed joints between moving ones, a
# non-coordinate axis, a negative axis, a prismatic joint, a mimic joint (of j1,
# multiplier -0.5, offset 0.2) and a tool frame after the last joint.
ODD = """<robot name="odd">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <link name="e"/><link name="f"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0.1 0 0.3" rpy="0.2 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="mount" type="fixed"><parent link="a"/><child link="b"/>
    <origin xyz="0 0.2 0.1" rpy="0 1.5707963267948966 0"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0.3 0 0" rpy="0.1 0.2 0.3"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="c"/><child link="d"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 -1 0"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="follow" type="revolute"><parent link="d"/><child link="e"/>
    <origin xyz="0.2 0.1 0" rpy="-1.5707963267948966 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.2"/></joint>
  <joint name="j3" type="continuous"><parent link="e"/><child link="f"/>
    <origin xyz="0 0 0.15"/><axis xyz="0 0 -1"/></joint>
  <joint name="tool" type="fixed"><parent link="f"/><child link="tip"/>
    <origin xyz="0.05 0 0.1" rpy="0 0 0.4"/></joint>
</robot>"""


def _setup(robot, tip: str, base: str | None = None) -> num._Setup:
    """The solver's compiled problem (what ``ik`` builds and caches)."""
    t = robot.tree()
    base_i = -1 if base is None else t.link_index(base)
    return num._compile(t, (t.link_index(tip),), base_i, frozenset(), frozenset())


def test_chain_pose_and_jacobian_match_fk_and_finite_differences() -> None:
    robot = loads_quiet(ODD)
    t = robot.tree()
    s = _setup(robot, "tip")
    assert s.chain is not None and not s.chain.plain   # the mimic joint maps columns
    q = random_configuration(robot, 5, rng=3)
    x = q[:, s.lin_q].T
    Rc, p, J = _chain.pose_jacobian(s.chain, x, True)
    X = robot.fk(q, "tip")
    np.testing.assert_allclose(p.T, X[:, :3, 3], atol=1e-12)
    np.testing.assert_allclose(np.moveaxis(Rc, -1, 0).transpose(0, 2, 1), X[:, :3, :3],
                               atol=1e-12)
    # Jacobian columns by central differences of FK: linear velocity of the tip origin
    # and angular velocity from the rotation's change (vee of dR R^T).
    h = 1e-6
    for c in range(s.nc):
        dq = np.zeros(t.dof)
        dq[s.lin_q[c]] = h
        Xp, Xm = robot.fk(q + dq, "tip"), robot.fk(q - dq, "tip")
        v = (Xp[:, :3, 3] - Xm[:, :3, 3]) / (2 * h)
        W = (Xp[:, :3, :3] - Xm[:, :3, :3]) / (2 * h) @ np.swapaxes(X[:, :3, :3], -1, -2)
        w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=-1)
        np.testing.assert_allclose(J[:3, c].T, v, atol=1e-7)
        np.testing.assert_allclose(J[3:, c].T, w, atol=1e-7)
    # The single-problem kernel: the same numbers, in its own layout.
    evaluate, _step = _chain.scalar_kernels(s.chain, True)
    T = np.eye(4)
    Tl = T[:3, :3].ravel().tolist() + T[:3, 3].tolist()
    for k in range(5):
        e, Jf, pos, _rot, cost, _far = evaluate(x[:, k].tolist(), Tl)
        np.testing.assert_allclose(np.array(Jf).reshape(s.nc, 6).T, J[:, :, k], atol=1e-12)
        assert pos == pytest.approx(np.linalg.norm(X[k, :3, 3]), abs=1e-12)
        if not _far:
            # The residual against the identity: -p and log(R^T) = -log(R).
            np.testing.assert_allclose(e[:3], -X[k, :3, 3], atol=1e-12)
            np.testing.assert_allclose(e[3:], -rotation_log(X[k, :3, :3]), atol=1e-9)
            assert cost == pytest.approx(float(np.dot(e, e)), rel=1e-12)


def test_scalar_step_solves_the_damped_normal_equations() -> None:
    # (J J^T + lam I) y = e, dx = J^T y, checked against numpy's solve; and the
    # (J^T J + lam I) form when there are more rows than columns.
    rng = np.random.default_rng(0)
    for m, nc in ((6, 7), (6, 6), (3, 7), (6, 4)):
        src = _chain._solve_source(m, nc)
        env: dict = {"sqrt": math.sqrt}
        exec(compile(src, "<test>", "exec"), env)
        J = rng.normal(size=(m, nc))
        e = rng.normal(size=m)
        lam = 0.3
        want = np.linalg.solve(J.T @ J + lam * np.eye(nc), J.T @ e)
        got = env["step"](J.T.ravel().tolist(), e.tolist(), lam)
        np.testing.assert_allclose(got, want, atol=1e-12)
        # The batched solver agrees (few problems: LAPACK; many: the column-wise code;
        # a wide batch: only the lower triangle of the matrix formed).
        for n in (40, 200, _chain._WIDE + 3):
            Jb = np.repeat(J[:, :, None], n, axis=2)
            eb = np.repeat(e[:, None], n, axis=1)
            got_b = _chain.damped_step(Jb, eb, np.full(n, lam))
            np.testing.assert_allclose(got_b, np.repeat(want[:, None], n, axis=1), atol=1e-12)


# j1 turns about z; the tip sits on a slide along the turned x axis that mimics j1:
# slide = -2 j1 + 0.5, so the tip is at (1 + slide) (cos j1, sin j1) =
# (1.5 - 2 j1) (cos j1, sin j1).  The slide's own limits [-1, 1.5] bound j1 by hand:
# -1 <= -2 j1 + 0.5 <= 1.5  <=>  -1.5 <= -2 j1 <= 1  <=>  -0.5 <= j1 <= 0.75
# (the bounds swap because the multiplier is negative), inside j1's own [-2, 2].
MIMIC_LIMITS = """<robot name="m">
  <link name="base"/><link name="l1"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="l1"/><child link="tip"/>
    <origin xyz="1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1.5" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="-2" offset="0.5"/></joint>
</robot>"""


def _slide_tip(j1: np.ndarray) -> np.ndarray:
    r = 1.5 - 2.0 * j1
    return np.stack([r * np.cos(j1), r * np.sin(j1), 0.0 * j1], axis=-1)


def test_a_mimic_joints_own_limits_bound_its_source() -> None:
    robot = loads_quiet(MIMIC_LIMITS)
    s = _setup(robot, "tip")
    np.testing.assert_allclose([s.lo[0], s.hi[0]], [-0.5, 0.75], atol=1e-15)
    # Inside the mapped range every target is reached, from starts all over j1's range.
    # (16 problems run the vectorized loop; up to 12 are solved one by one.)
    j_in = np.linspace(-0.45, 0.7, 16)
    starts = np.linspace(-2.0, 2.0, 16)[:, None]
    res = robot.ik(_slide_tip(j_in), "tip", q0=starts, mode="position", seed=0)
    assert res.success.all()
    np.testing.assert_allclose(_slide_tip(res.q[:, 0]), _slide_tip(j_in), atol=1e-6)
    # Outside it (0.75 < j1 <= 2) the tip is (1.5 - 2 j1) (cos j1, sin j1) with a
    # negative radius; the same point with j1' in [-0.5, 0.75] (radius >= 0) needs
    # j1' = j1 - pi (mod 2 pi), which is below -0.5: unreachable within the limits.
    j_out = np.linspace(0.9, 1.9, 8)
    res = robot.ik(_slide_tip(j_out), "tip", q0=np.zeros((8, 1)), mode="position", seed=0)
    assert not res.success.any()
    res16 = robot.ik(_slide_tip(np.r_[j_out, j_out]), "tip", q0=np.zeros((16, 1)),
                     mode="position", seed=0)
    assert not res16.success.any()
    # Every returned q is within the limits, the mimic's (as FK expands it) included.
    for r in (robot.ik(_slide_tip(j_in), "tip", q0=starts, mode="position", seed=1), res,
              res16):
        q = r.q[:, 0]
        assert np.all((q >= -2.0) & (q <= 2.0))
        slide = -2.0 * q + 0.5
        assert np.all((slide >= -1.0) & (slide <= 1.5))


def test_mimic_limits_with_a_continuous_source_and_a_positive_multiplier() -> None:
    # q2 = 0.5 q1 + 0.1 with its own limits [-0.4, 0.6]: by hand q1 in [-1, 1];
    # q1 is continuous, so it is no longer wrapped but held to that range.
    xml = """<robot name="c">
      <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
      <joint name="q1" type="continuous"><parent link="base"/><child link="l1"/>
        <axis xyz="0 0 1"/></joint>
      <joint name="q2" type="revolute"><parent link="l1"/><child link="l2"/>
        <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
        <limit lower="-0.4" upper="0.6" effort="1" velocity="1"/>
        <mimic joint="q1" multiplier="0.5" offset="0.1"/></joint>
      <joint name="tool" type="fixed"><parent link="l2"/><child link="tip"/>
        <origin xyz="1 0 0"/></joint>
    </robot>"""
    robot = loads_quiet(xml)
    s = _setup(robot, "tip")
    np.testing.assert_allclose([s.lo[0], s.hi[0]], [-1.0, 1.0], atol=1e-15)
    assert len(s.wrap_q) == 0
    q_goal = np.linspace(-0.95, 0.95, 19)[:, None]
    T = robot.fk(q_goal, "tip")
    res = robot.ik(T, "tip", q0=np.full((19, 1), 3.0), seed=0)
    assert res.success.all()
    q = res.q[:, 0]
    assert np.all((q >= -1.0) & (q <= 1.0))
    q2 = 0.5 * q + 0.1
    assert np.all((q2 >= -0.4) & (q2 <= 0.6))


def test_a_joint_with_a_full_turn_of_range_passes_its_limit_by_a_turn() -> None:
    # One joint with limits [-2 pi, 2 pi] and an arm of 1 m: the target at angle 0.5
    # from a start at 2 pi - 0.05 lies "beyond" the upper limit (0.5 + 2 pi), so a
    # clipped step would stop at the limit; the same pose at 0.5 is inside.
    xml = """<robot name="u">
      <link name="base"/><link name="l1"/><link name="tip"/>
      <joint name="q1" type="revolute"><parent link="base"/><child link="l1"/>
        <axis xyz="0 0 1"/>
        <limit lower="-6.283185307179586" upper="6.283185307179586" effort="1"
               velocity="1"/></joint>
      <joint name="tool" type="fixed"><parent link="l1"/><child link="tip"/>
        <origin xyz="1 0 0"/></joint>
    </robot>"""
    robot = loads_quiet(xml)
    T = robot.fk([0.5], "tip")
    for N in (None, 3, 20):
        q0 = [2 * math.pi - 0.05] if N is None else np.full((N, 1), 2 * math.pi - 0.05)
        target = T if N is None else np.repeat(T[None], N, axis=0)
        res = robot.ik(target, "tip", q0=q0, restarts=0)
        assert np.all(res.success)
        q = np.atleast_1d(res.q[..., 0])
        assert np.all(np.abs(q) <= 2 * math.pi)
        # The angle is 0.5 up to whole turns.
        np.testing.assert_allclose(np.cos(q - 0.5), 1.0, atol=1e-12)


PANDA = erd_file("panda.urdf")


def test_single_and_batched_agree_without_restarts() -> None:
    robot = load_quiet(PANDA)
    n = 40
    T = robot.fk(random_configuration(robot, n, rng=11), "panda_hand_tcp")
    q0 = random_configuration(robot, n, rng=12)
    batch = robot.ik(T, "panda_hand_tcp", q0=q0, restarts=0)
    single = [robot.ik(T[i], "panda_hand_tcp", q0=q0[i], restarts=0) for i in range(n)]
    ok1 = np.array([r.success for r in single])
    # From random starts without restarts some attempts converge and some do not.
    assert 0 < ok1.sum() < n
    np.testing.assert_array_equal(batch.success, ok1)
    np.testing.assert_array_equal(batch.iterations, [r.iterations for r in single])
    q1 = np.array([r.q for r in single])
    np.testing.assert_allclose(batch.q[ok1], q1[ok1], atol=1e-7)


def test_a_few_problems_solved_one_by_one_match_the_vectorized_loop() -> None:
    robot = load_quiet(PANDA)
    T = robot.fk(random_configuration(robot, 10, rng=31), "panda_hand_tcp")
    q0 = random_configuration(robot, 10, rng=32)
    few = robot.ik(T, "panda_hand_tcp", q0=q0, restarts=0)          # one by one
    # The same ten among thirty run the vectorized loop.
    pad = robot.ik(np.concatenate([T, T, T]), "panda_hand_tcp",
                   q0=np.concatenate([q0, q0, q0]), restarts=0)
    np.testing.assert_array_equal(few.success, pad.success[:10])
    np.testing.assert_array_equal(few.iterations, pad.iterations[:10])


def test_restarts_of_stalled_attempts_still_find_solutions() -> None:
    robot = load_quiet(PANDA)
    n = 40
    q_goal = random_configuration(robot, n, rng=21)
    T = robot.fk(q_goal, "panda_hand_tcp")
    q0 = random_configuration(robot, n, rng=22)
    alone = robot.ik(T, "panda_hand_tcp", q0=q0, restarts=0)
    stuck = ~alone.success
    assert stuck.sum() >= 5   # these first attempts stall (mostly on a joint limit)
    again = robot.ik(T[stuck], "panda_hand_tcp", q0=q0[stuck], seed=0)
    assert again.success.all()
    assert np.all(again.restarts >= 1)
    for i in np.nonzero(stuck)[0][:3]:
        one = robot.ik(T[i], "panda_hand_tcp", q0=q0[i], seed=int(i))
        assert one.success and one.restarts >= 1
    # Verified independently: pinocchio's FK of the returned joint values.
    model = pin.buildModelFromUrdf(str(PANDA))
    t = robot.tree()
    joints = tuple(j for j in t.chain(t.root, "panda_hand_tcp") if j in t.joint_order)
    cols = [t.joint_order.index(j) for j in joints]
    X = pin_chain_fk(model, t.root, "panda_hand_tcp", joints, again.q[:, cols])
    assert np.linalg.norm(X[:, :3, 3] - T[stuck][:, :3, 3], axis=-1).max() <= 1.1e-6
    lo, hi = t.lower[cols], t.upper[cols]
    assert np.all((again.q[:, cols] >= lo) & (again.q[:, cols] <= hi))


def test_restart_starts_lie_inside_the_limits_around_the_middle() -> None:
    robot = load_quiet(PANDA)
    s = _setup(robot, "panda_hand_tcp")
    rng = np.random.default_rng(0)
    mid, half = 0.5 * (s.slo + s.shi), 0.5 * (s.shi - s.slo)
    first = num._fresh(s, np.zeros(2000), rng)
    later = num._fresh(s, np.full(2000, 100), rng)
    for x in (first, later):
        assert np.all((x >= s.lo) & (x <= s.hi))
    # The first restart's box is a quarter of each half range; after many restarts the
    # whole range is sampled.
    assert np.all(np.abs(first - mid) <= 0.25 * half + 1e-12)
    assert np.all(np.abs(later - mid).max(axis=0) > 0.9 * half)


def test_a_tip_that_no_joint_moves_is_evaluated_once() -> None:
    # b hangs on a fixed joint 1 m along x; the only joint moves another branch.
    robot = loads_quiet("""<robot name="f">
      <link name="a"/><link name="b"/><link name="c"/>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
        <origin xyz="1 0 0"/></joint>
      <joint name="k" type="revolute"><parent link="a"/><child link="c"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>""")
    T = np.eye(4)
    T[0, 3] = 1.0
    far = T.copy()
    far[0, 3] = 2.0
    for target, want in ((T, True), (far, False)):
        one = robot.ik(target, "b")
        many = robot.ik(np.stack([target, target]), "b")
        assert one.success is want and one.iterations == 1
        assert list(many.success) == [want, want]


def test_a_single_restart_draws_the_same_start_as_the_batched_draw() -> None:
    # The single solve draws restarts on floats; the batched loop through numpy.  From
    # the same generator state both must give the same start, for every restart number
    # (the box widens by 0.05 of the half range per restart and stops at the full range).
    s = _setup(load_quiet(PANDA), "panda_hand_tcp")
    c = num._scalar_consts(s)
    for done in (0, 1, 7, 15, 40):
        a = num._fresh(s, np.array([done]), np.random.default_rng(done))[0]
        b = num._fresh_one(c, done, np.random.default_rng(done))
        np.testing.assert_array_equal(a, b)
        assert np.all((s.lo <= a) & (a <= s.hi))
        # Inside the box: |start - middle| <= spread * half range.
        spread = min(1.0, 0.25 + 0.05 * done)
        mid, half = 0.5 * (s.slo + s.shi), 0.5 * (s.shi - s.slo)
        assert np.all(np.abs(a - mid) <= spread * half + 1e-12)


# Two 1 m links, both revolute in [-3, 3] rad, and a fixed tool at the end.
TWO_LINK = planar_arm("revolute", '<limit lower="-3" upper="3" effort="1" velocity="1"/>')


@pytest.mark.parametrize("n", [None, 20])
def test_the_last_attempt_on_an_unreachable_target_runs_to_the_closest_point(
        n: int | None) -> None:
    # Two 1 m links and a point 3 m away along (0.6, 0.8): the closest the tip gets is
    # the stretched arm q = (atan2(0.8, 0.6), 0), 1 m short.  With no restart left the
    # attempt is not stopped for slow progress, so it ends there, not on the way.
    robot = loads_quiet(TWO_LINK)
    p = np.array([1.8, 2.4, 0.0])
    q0 = [0.2, 1.0]
    target = p if n is None else np.repeat(p[None], n, axis=0)
    start = q0 if n is None else np.repeat([q0], n, axis=0)
    res = robot.ik(target, "tip", mode="position", q0=start, restarts=0, max_iter=200)
    assert not np.any(res.success)
    np.testing.assert_allclose(res.pos_error, 1.0, atol=1e-6)
    q = np.atleast_2d(res.q)
    np.testing.assert_allclose(q[:, 0], math.atan2(0.8, 0.6), atol=1e-3)
    np.testing.assert_allclose(q[:, 1], 0.0, atol=1e-3)


def test_the_final_check_composes_the_tip_pose_from_the_tree() -> None:
    # The single solve's success check (`_tip_pose_one`) against two other FKs: the
    # tree's general engine on the odd chain (mimic, slide, folded fixed joints, axes
    # off the coordinate axes) and pinocchio on panda.
    robot = loads_quiet(ODD)
    s = _setup(robot, "tip")
    q = random_configuration(robot, 20, rng=41)
    X = robot.fk(q, "tip")
    for k in range(len(q)):
        R, p = num._tip_pose_one(s, q[k].tolist())
        np.testing.assert_allclose(np.array(R), X[k, :3, :3], atol=1e-12)
        np.testing.assert_allclose(np.array(p), X[k, :3, 3], atol=1e-12)
    panda = load_quiet(PANDA)
    t = panda.tree()
    s = _setup(panda, "panda_hand_tcp")
    q = random_configuration(panda, 20, rng=42)
    joints = tuple(j for j in t.chain(t.root, "panda_hand_tcp") if j in t.joint_order)
    cols = [t.joint_order.index(j) for j in joints]
    Xp = pin_chain_fk(pin.buildModelFromUrdf(str(PANDA)), t.root, "panda_hand_tcp", joints,
                      q[:, cols])
    for k in range(len(q)):
        R, p = num._tip_pose_one(s, q[k].tolist())
        np.testing.assert_allclose(np.array(R), Xp[k, :3, :3], atol=1e-12)
        np.testing.assert_allclose(np.array(p), Xp[k, :3, 3], atol=1e-12)


def test_the_final_check_of_a_tip_below_the_base_link_uses_the_relative_pose() -> None:
    # The odd chain's tip in the frame of link b (below j1 and the fixed mount): only
    # j2 and later move it; the check must give T_b^-1 T_tip by the tree's FK.
    robot = loads_quiet(ODD)
    s = _setup(robot, "tip", base="b")
    q = random_configuration(robot, 10, rng=43)
    Xb, Xt = robot.fk(q, "b"), robot.fk(q, "tip")
    for k in range(len(q)):
        rel = np.linalg.inv(Xb[k]) @ Xt[k]
        R, p = num._tip_pose_one(s, q[k].tolist())
        np.testing.assert_allclose(np.array(R), rel[:3, :3], atol=1e-12)
        np.testing.assert_allclose(np.array(p), rel[:3, 3], atol=1e-12)


def test_a_single_solve_does_not_take_the_chain_kernels_word_for_success() -> None:
    # Kernels that place the tip 1 mm off along x: the loop converges on its own
    # residual, but the final check (the tree's joint origins and axes) sees the
    # real error and reports failure with it.
    robot = load_quiet(PANDA)
    q_goal = random_configuration(robot, 1, rng=44)[0]
    T = robot.fk(q_goal, "panda_hand_tcp")
    good = robot.ik(T, "panda_hand_tcp", q0=q_goal, restarts=0)
    assert good.success and good.iterations == 1
    s = robot.tree()._cache[("ik-setup", (robot.tree().link_index("panda_hand_tcp"),), -1,
                             frozenset(), frozenset())]
    evaluate, step = _chain.scalar_kernels(s.chain, True)

    def shifted(x, Tl):
        # The kernels' tip 1 mm short along x is the target 1 mm further along x.
        return evaluate(x, Tl[:9] + [Tl[9] + 1e-3] + Tl[10:])

    key = ("scalar", True)
    s.chain.cache[key] = (shifted, step)
    try:
        bad = robot.ik(T, "panda_hand_tcp", q0=q_goal, restarts=0, max_iter=15)
    finally:
        s.chain.cache[key] = (evaluate, step)
    assert not bad.success
    # The pose it reached, by the general FK, is about 1 mm from the target.
    X = robot.fk(bad.q, "panda_hand_tcp")
    err = float(np.linalg.norm(X[:3, 3] - T[:3, 3]))
    assert 5e-4 < err < 2e-3
    assert bad.pos_error == pytest.approx(err, rel=1e-9)


def test_the_generated_single_step_applies_the_limits_and_reuses_its_gram_matrix() -> None:
    # advance(x, e, J, lam, G, hold): x + dx clipped, dx = (J^T J + lam I)^-1 J^T e by
    # numpy with the held columns of J zeroed; coordinate 1 passes its limits by whole
    # turns (range 5 pi), coordinate 2 is wrapped to [-pi, pi) (no limits), the others
    # are clipped to [-1, 1].
    rng = np.random.default_rng(5)
    two_pi = 2 * math.pi
    for m, nc in ((6, 7), (6, 4), (3, 5)):
        lo = [-1.0] * nc
        hi = [1.0] * nc
        lo[1], hi[1] = -2.5 * math.pi, 2.5 * math.pi
        lo[2], hi[2] = -math.inf, math.inf
        walls = [k for k in range(nc) if k != 1]
        src = _chain._advance_source(m, nc, walls, lo, hi, {1}, [2])
        env: dict = {"sqrt": math.sqrt, "ceil": math.ceil}
        exec(compile(src, "<test>", "exec"), env)
        advance = env["advance"]
        for trial in range(20):
            J = rng.normal(size=(m, nc))
            e = rng.normal(size=m) * 3.0
            x = rng.uniform(-0.9, 0.9, size=nc)
            lam = 0.05
            hold = None if trial % 2 else (0, nc - 1)
            Jh = J.copy()
            if hold is not None:
                Jh[:, list(hold)] = 0.0
            dx = np.linalg.solve(Jh.T @ Jh + lam * np.eye(nc), Jh.T @ e)
            want = x + dx
            if want[1] > hi[1]:
                want[1] -= two_pi * math.ceil((want[1] - hi[1]) / two_pi)
            elif want[1] < lo[1]:
                want[1] += two_pi * math.ceil((lo[1] - want[1]) / two_pi)
            keep = [k for k in range(nc) if k != 2]
            want[keep] = np.clip(want[keep], np.array(lo)[keep], np.array(hi)[keep])
            want[2] = (want[2] + math.pi) % two_pi - math.pi
            args = (x.tolist(), e.tolist(), J.T.ravel().tolist())
            got, G, d = advance(*args, lam, None, hold)
            np.testing.assert_allclose(got, want, atol=1e-10)
            np.testing.assert_allclose(d, dx, atol=1e-10)     # the step before the limits
            if hold is not None:
                assert d[0] == 0.0 and d[nc - 1] == 0.0
            assert -math.pi <= got[2] < math.pi and lo[1] <= got[1] <= hi[1]
            # The same J with another lambda: the kept Gram entries give the same step
            # as computing them again.
            again = advance(*args, 4 * lam, G, hold)[0]
            fresh = advance(*args, 4 * lam, None, hold)[0]
            assert again == fresh
        # A joint on a limit, nothing held: no step, the caller decides what to hold.
        x = np.zeros(nc)
        x[0] = 1.0
        assert advance(x.tolist(), e.tolist(), J.T.ravel().tolist(), 0.1, None, None) is None
        assert advance(x.tolist(), e.tolist(), J.T.ravel().tolist(), 0.1, None, ()) is not None
