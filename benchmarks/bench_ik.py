"""Inverse-kinematics success and speed: urdfkit next to ikpy, pink, pinocchio CLIK and
pytorch_kinematics, on the same targets.

Robots: panda (7-DoF, full 6-D targets), UR5 (6-DoF), KUKA iiwa14 (7-DoF, from rtb-data)
and a talos arm (7-DoF sub-chain of the humanoid, targets in the torso frame).  Targets
are the FK of uniformly random in-limit configurations (reachable by construction);
every solver starts from its own random in-limit configuration (the same starts for
all), never from the target's q.

Every tool's answer is judged the same way, by urdfkit's FK of the returned q: a solve
succeeds when the position error is <= 1e-6 m, the rotation error <= 1e-6 rad and every
joint is inside its limits.  ``solves/s`` is targets divided by wall time (batched tools:
one call on all targets; the others: a loop); ``cpu ms/solve`` is the process's CPU
time per solve, which other work on a shared machine inflates less than wall time.
Slow peers run on the first targets only (the ``n`` column).  The analytic
rows solve every branch (up to 8, joint limits off) of UR5 and Puma 560 poses; a pose
counts as solved when it has a solution that the URDF's FK verifies to 1e-9, and "own q"
is how often the configuration the pose came from is among the solutions.

Run:  python benchmarks/bench_ik.py [--quick] [--robot panda|ur5|iiwa14|talos_arm]
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import _common as c
import numpy as np

import urdfkit
from urdfkit.ik import analytic, rotation_error
from urdfkit.kinematics import random_configuration, within_limits

NDArray = np.ndarray[Any, Any]
TOL = 1e-6


def _rtb(rel: str) -> Path | None:
    mod = c.peer("rtbdata")
    if mod is None:
        return None
    p = Path(mod.__file__).parent / rel
    return p if p.exists() else None


#: name -> (file finder, tip link, base link or None)
ROBOTS: dict[str, tuple[Callable[[], Path | None], str, str | None]] = {
    "panda": (lambda: c.example_robot_data_file("panda.urdf"), "panda_hand_tcp", None),
    "ur5": (lambda: c.example_robot_data_file("ur5_robot.urdf"), "tool0", None),
    "iiwa14": (lambda: _rtb("xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf"),
               "tool0", None),
    "talos_arm": (lambda: c.example_robot_data_file("talos_reduced.urdf"),
                  "gripper_left_base_link", "torso_2_link"),
}


class Case:
    """A robot, its chain, N targets and N starting configurations."""

    def __init__(self, key: str, n: int) -> None:
        self.key = key
        find, self.tip, self.base = ROBOTS[key]
        path = find()
        if path is None:
            raise FileNotFoundError(key)
        self.path = path
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.robot = urdfkit.load(path)
        self.tree = self.robot.tree()
        t = self.tree
        self.base_link = self.base or t.root
        self.chain = tuple(j for j in t.chain(self.base_link, self.tip) if j in t.joint_order)
        self.cols = [t.joint_order.index(j) for j in self.chain]
        self.q_goal = random_configuration(t, n, rng=1)
        self.q_start = random_configuration(t, n, rng=2)
        # Only the chain moves: the other joints stay at neutral for every tool.
        neutral = urdfkit.kinematics.neutral(t)
        other = [k for k in range(t.dof) if k not in self.cols]
        self.q_goal[:, other] = neutral[other]
        self.q_start[:, other] = neutral[other]
        self.T = self.robot.fk(self.q_goal, self.tip, base=self.base)
        self.neutral = neutral

    def judge(self, q_chain: NDArray, k: int) -> tuple[NDArray, NDArray, NDArray]:
        """(success, position error, rotation error) of chain values (k, n_chain)."""
        q = np.broadcast_to(self.neutral, (k, self.tree.dof)).copy()
        q[:, self.cols] = q_chain
        X = self.robot.fk(q, self.tip, base=self.base)
        pos = np.linalg.norm(X[:, :3, 3] - self.T[:k, :3, 3], axis=-1)
        rot = rotation_error(X[:, :3, :3], self.T[:k, :3, :3])
        ok = (pos <= TOL) & (rot <= TOL) & within_limits(self.tree, q, tol=1e-12)
        return ok, pos, rot


# -- the tools ---------------------------------------------------------------------------

def urdfkit_batched(case: Case, k: int) -> NDArray:
    res = case.robot.ik(case.T[:k], case.tip, q0=case.q_start[:k], base=case.base, seed=0)
    out: NDArray = res.q[:, case.cols]
    return out


#: robot -> (median wall ms, median CPU ms) of one urdfkit single solve, load average
SINGLE: dict[str, tuple[float, float, float]] = {}


def urdfkit_single(case: Case, k: int) -> NDArray:
    out = np.empty((k, len(case.cols)))
    wall = np.empty(k)
    cpu = np.empty(k)
    for i in range(k):
        t0, c0 = time.perf_counter(), time.process_time()
        res = case.robot.ik(case.T[i], case.tip, q0=case.q_start[i], base=case.base, seed=i)
        wall[i], cpu[i] = time.perf_counter() - t0, time.process_time() - c0
        out[i] = res.q[case.cols]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    SINGLE[case.key] = (1e3 * float(np.median(wall)), 1e3 * float(np.median(cpu)), load)
    return out


def ikpy_solve(case: Case, k: int) -> NDArray:
    chain_mod = c.peer("ikpy.chain")
    if chain_mod is None:
        raise ImportError(c.NOT_INSTALLED)
    with c.silenced(), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # The whole path as base_elements (link, joint, link, ...): ikpy otherwise
        # follows the first child at every branch.
        elements = [case.base_link]
        for j in case.tree.chain(case.base_link, case.tip):
            elements += [j, case.robot.joint(j).child]
        chain = chain_mod.Chain.from_urdf_file(str(case.path), base_elements=elements,
                                               last_link_vector=None)
    names = [lk.name for lk in chain.links]
    mask = [n in case.chain for n in names]
    chain.active_links_mask = np.array(mask)
    idx = [names.index(j) for j in case.chain]
    out = np.empty((k, len(case.cols)))
    for i in range(k):
        init = np.zeros(len(names))
        init[idx] = case.q_start[i, case.cols]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            q = chain.inverse_kinematics_frame(case.T[i], initial_position=init,
                                               orientation_mode="all")
        out[i] = q[idx]
    return out


def _pin_reduced(case: Case) -> tuple[Any, Any, list[int], int]:
    pin = c.peer("pinocchio")
    if pin is None:
        raise ImportError(c.NOT_INSTALLED)
    full = pin.buildModelFromUrdf(str(case.path))
    lock = [full.getJointId(n) for n in full.names[1:] if n not in case.chain]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    idx = [model.joints[model.getJointId(j)].idx_q for j in case.chain]
    fid = model.getFrameId(case.tip)
    return pin, model, idx, fid


def _base_pose(case: Case) -> NDArray:
    """Pose of the base link in the root frame with the non-chain joints at neutral."""
    if case.base is None:
        return np.eye(4)
    out: NDArray = case.robot.fk(case.neutral, case.base)
    return out


def pin_clik(case: Case, k: int) -> NDArray:
    """The classic closed-loop IK of pinocchio's examples: damped pseudo-inverse on
    log6 of the frame error, joint values clipped to the limits, 1000 steps at most."""
    pin, model, idx, fid = _pin_reduced(case)
    data = model.createData()
    XB = _base_pose(case)
    out = np.empty((k, len(case.cols)))
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    for i in range(k):
        goal = pin.SE3(XB @ case.T[i])
        q = pin.neutral(model)
        q[idx] = case.q_start[i, case.cols]
        for _ in range(1000):
            pin.framesForwardKinematics(model, data, q)
            err = pin.log6(data.oMf[fid].actInv(goal)).vector
            if np.linalg.norm(err) < 1e-8:
                break
            J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)
            v = J.T @ np.linalg.solve(J @ J.T + 1e-8 * np.eye(6), err)
            q = np.clip(pin.integrate(model, q, v * 0.5), lo, hi)
        out[i] = q[idx]
    return out


def pink_solve(case: Case, k: int) -> NDArray:
    pink = c.peer("pink")
    qpsolvers = c.peer("qpsolvers")
    if pink is None or qpsolvers is None or not qpsolvers.available_solvers:
        raise ImportError(c.NOT_INSTALLED + " (pink or a QP solver)")
    from pink.tasks import FrameTask

    pin, model, idx, _fid = _pin_reduced(case)
    data = model.createData()
    XB = _base_pose(case)
    solver = qpsolvers.available_solvers[0]
    out = np.empty((k, len(case.cols)))
    for i in range(k):
        q = pin.neutral(model)
        q[idx] = case.q_start[i, case.cols]
        # pink starts only inside the limits: random starts are.
        conf = pink.Configuration(model, data, q)
        task = FrameTask(case.tip, position_cost=1.0, orientation_cost=1.0)
        task.set_target(pin.SE3(XB @ case.T[i]))
        dt = 0.05
        for _ in range(400):
            err = task.compute_error(conf)
            if np.linalg.norm(err) < 1e-8:
                break
            vel = pink.solve_ik(conf, [task], dt, solver=solver, damping=1e-12)
            conf.integrate_inplace(vel, dt)
        out[i] = conf.q[idx]
    return out


def pytorch_kinematics_solve(case: Case, k: int) -> NDArray:
    pk = c.peer("pytorch_kinematics")
    torch = c.peer("torch")
    if pk is None or torch is None:
        raise ImportError(c.NOT_INSTALLED)
    with c.silenced(), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        chain = pk.build_serial_chain_from_urdf(Path(case.path).read_bytes(), case.tip,
                                                case.base_link)
    torch.set_num_threads(1)   # like every other tool here: one thread
    chain = chain.to(dtype=torch.float64)
    names = chain.get_joint_parameter_names()
    idx = [names.index(j) for j in case.chain]
    lim = torch.tensor(np.stack([case.tree.lower[case.cols], case.tree.upper[case.cols]]),
                       dtype=torch.float64)
    T = torch.tensor(case.T[:k], dtype=torch.float64)
    goal = pk.Transform3d(matrix=T, dtype=torch.float64)
    init = torch.tensor(case.q_start[:k][:, case.cols][:, np.argsort(idx)][None],
                        dtype=torch.float64)
    ik = pk.PseudoInverseIK(chain, max_iterations=200, num_retries=1, joint_limits=lim.T,
                            early_stopping_any_converged=False, lr=0.2,
                            retry_configs=init[0], pos_tolerance=TOL, rot_tolerance=TOL)
    with c.silenced():
        sol = ik.solve(goal)
    q = sol.solutions[:, 0, :].detach().numpy()
    out: NDArray = q[:, idx]
    return out


TOOLS: dict[str, tuple[Callable[[Case, int], NDArray], bool]] = {
    # name: (function, slow: runs on the first targets only)
    "urdfkit batched": (urdfkit_batched, False),
    "urdfkit single": (urdfkit_single, True),
    "pinocchio CLIK": (pin_clik, True),
    "pink": (pink_solve, True),
    "ikpy": (ikpy_solve, True),
    "pytorch_kinematics": (pytorch_kinematics_solve, True),
}


class _Budget:
    """Interrupt a tool that runs longer than ``seconds`` (SIGALRM; Unix main thread)."""

    def __init__(self, seconds: float) -> None:
        self.seconds = seconds

    def __enter__(self) -> None:
        if hasattr(signal, "SIGALRM"):
            signal.signal(signal.SIGALRM, self._fire)
            signal.setitimer(signal.ITIMER_REAL, self.seconds)

    def __exit__(self, *exc: object) -> None:
        if hasattr(signal, "SIGALRM"):
            signal.setitimer(signal.ITIMER_REAL, 0.0)

    def _fire(self, signum: int, frame: object) -> None:
        raise TimeoutError(f"over the {self.seconds:g} s budget")


def bench_robot(key: str, n: int, n_slow: int, budget: float) -> list[list[str]]:
    try:
        case = Case(key, n)
    except FileNotFoundError:
        return [[key, name, "-", c.NOT_INSTALLED, "", "", "", "", "", ""] for name in TOOLS]
    rows = []
    for name, (fn, slow) in TOOLS.items():
        k = n_slow if slow else n
        print(f"  {key}: {name} on {k} targets ...", file=sys.stderr, flush=True)
        try:
            t0, c0 = time.perf_counter(), time.process_time()
            with _Budget(budget):
                q = fn(case, k)
            dt, cpu = time.perf_counter() - t0, time.process_time() - c0
        except Exception as err:  # a peer that is missing or fails
            rows.append([key, name, str(k), c.short_error(err) if not isinstance(err, ImportError)
                         else str(err), "", "", "", "", "", ""])
            continue
        ok, pos, rot = case.judge(q, k)
        load = f"{os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else ""
        rows.append([key, name, str(k), f"{100 * ok.mean():.2f} %", f"{np.median(pos):.2g}",
                     f"{np.median(rot):.2g}", c.fmt_rate(k / dt),
                     c.fmt_ms(dt / k), c.fmt_ms(cpu / k), load])
    return rows


def bench_analytic(n: int) -> list[list[str]]:
    rows = []
    puma = _rtb("xacro/unimation_puma560_description/urdf/puma560_robot.urdf")
    arms = [("ur5", c.example_robot_data_file("ur5_robot.urdf"), "tool0"),
            ("puma560", puma, None)]
    for key, path, tip in arms:
        if path is None:
            rows.append([key, "urdfkit analytic", "-", c.NOT_INSTALLED, "", "", "", "", "",
                         ""])
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            robot = urdfkit.load(path)
        solver = analytic(robot, None, tip, limits=False)
        q = random_configuration(robot, n, rng=0)
        T = robot.fk(q, solver.tip_link, base=solver.base_link)
        # The best of five runs of one batched call on all n poses.
        dt = cpu = math.inf
        for _ in range(5):
            t0, c0 = time.perf_counter(), time.process_time()
            Q, valid = solver.solve_batch(T)
            dt = min(dt, time.perf_counter() - t0)
            cpu = min(cpu, time.process_time() - c0)
        d = np.abs((Q - q[:, None, solver._cols] + math.pi) % (2 * math.pi) - math.pi)
        own = np.nanmin(d.max(axis=-1), axis=1) < 1e-6
        # Every returned solution again through urdfkit's general FK of the URDF (not
        # the solver's own check): the largest entry of the pose difference.
        X = robot.fk(solver.full(Q[valid]), solver.tip_link, base=solver.base_link)
        err = float(np.abs(X - np.repeat(T, valid.sum(axis=1), axis=0)).max())
        # A pose is solved when it has a solution that the URDF's FK verifies (to 1e-9);
        # "own q" says how often the configuration it came from is among them (near a
        # singularity another configuration can reach the pose as well).
        rows.append([key, "urdfkit analytic", str(n), f"{100 * valid.any(axis=1).mean():.2f} %",
                     f"{valid.sum() / n:.2f} sol/pose, 8: {np.mean(valid.sum(1) == 8):.0%}",
                     f"max FK err {err:.1g}, own q: {own.mean():.1%}",
                     f"{c.fmt_rate(n / dt)} poses ({c.fmt_rate(n / cpu)} cpu)",
                     c.fmt_ms(dt / n), c.fmt_ms(cpu / n),
                     f"{os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else ""])
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="few targets (a smoke run)")
    ap.add_argument("--robot", choices=list(ROBOTS), action="append")
    ap.add_argument("-n", type=int, default=None, help="targets for the batched tools")
    ap.add_argument("--n-slow", type=int, default=None, help="targets for the slow tools")
    ap.add_argument("--budget", type=float, default=None, help="seconds per tool and robot")
    ap.add_argument("--analytic-only", action="store_true", help="only the analytic rows")
    args = ap.parse_args(argv)
    n = args.n or (100 if args.quick else 10_000)
    n_slow = args.n_slow or (5 if args.quick else 100)
    print(c.environment(["urdfkit", "ikpy", "pin-pink", "pin", "pytorch-kinematics", "torch"]))
    print(f"\nsuccess: FK of the returned q within {TOL:g} m and {TOL:g} rad of the target, "
          "every joint inside its limits\n")
    rows: list[list[str]] = []
    for key in [] if args.analytic_only else args.robot or list(ROBOTS):
        rows += bench_robot(key, n, n_slow, args.budget or (60.0 if args.quick else 600.0))
    rows += bench_analytic(1000 if args.quick else 10_000)
    print(c.table(["robot", "tool", "n", "success", "median pos err (m)",
                   "median rot err (rad)", "solves/s", "ms/solve", "cpu ms/solve", "load"],
                  rows))
    for key, (wall, cpu, load) in SINGLE.items():
        print(f"urdfkit single on {key}: median {wall:.3g} ms/solve (CPU {cpu:.3g} ms), "
              f"load average {load:.2f}")
    c.exit_now(0)
    return 0


if __name__ == "__main__":
    main()
