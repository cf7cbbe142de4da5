"""Forward-kinematics speed: urdfkit next to pinocchio and the Python FK libraries.

For each robot (panda, 7-DoF arm; talos_full_v2, humanoid with 12 mimic joints)
it times, in one run:

* single-configuration FK of all links (median, microseconds);
* batched FK throughput for N = 1,000 and N = 100,000 configurations
  (configurations per second), end effector only and all links.

Ratios are speed relative to a Python loop over pinocchio's C++
``forwardKinematics`` (joint placements only, nothing copied out): above 1 is
faster than that loop.  Tools without a batched API are timed as the loop a
user would write; when such a loop would take long, it runs on the first
configurations of the batch and the rate is marked ``~`` (extrapolated).

Every tool is first checked against pinocchio at one configuration: the
``check`` column is the largest absolute difference of any link pose (all
4x4 entries, metres and unitless), over the links both report, and of the
end-effector pose its end-effector calls return (single, and the first row of
a batched call).

Run:  python benchmarks/bench_fk.py [--quick] [--robot panda|talos]
"""

from __future__ import annotations

import argparse
import math
import time
import warnings
from collections.abc import Callable
from typing import Any

import _common as c
import numpy as np

import urdfkit
from urdfkit import JointType

NDArray = np.ndarray[Any, Any]

#: (file in example-robot-data, end-effector link, note)
ROBOTS: dict[str, tuple[str, str, str]] = {
    "panda": ("panda.urdf", "panda_hand",
              "panda_finger_joint2 mimics panda_finger_joint1"),
    "talos": ("talos_full_v2.urdf", "gripper_left_fingertip_3_link",
              "12 mimic joints (grippers); fixed base at base_link, no free-flyer"),
}


class Case:
    """A robot and a batch of random configurations in every form the tools need.

    ``q_act`` (N, dof) is in urdfkit's ``joint_order``; ``full`` maps every moving
    joint (mimic joints included, at ``multiplier * source + offset``) to its
    column of values, for the tools that treat mimic joints as independent.
    """

    def __init__(self, key: str, n: int, seed: int = 0) -> None:
        fname, self.ee, self.note = ROBOTS[key]
        path = c.example_robot_data_file(fname)
        if path is None:
            raise FileNotFoundError(f"example-robot-data {c.NOT_INSTALLED}")
        self.key, self.path = key, path
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", urdfkit.URDFWarning)
            self.robot = urdfkit.load(path)
        r = self.robot
        joints = {j.name: j for j in r.joints}
        if r.dof != len(r.joint_order):
            raise ValueError("the benchmark robots have 1-DoF joints only")
        rng = np.random.default_rng(seed)
        cols = []
        for name in r.joint_order:
            j = joints[name]
            lo, hi = -math.pi, math.pi
            if j.type in (JointType.REVOLUTE, JointType.PRISMATIC) and j.limit is not None \
                    and j.limit.lower is not None and j.limit.upper is not None \
                    and j.limit.lower < j.limit.upper:
                lo, hi = j.limit.lower, j.limit.upper
            cols.append(rng.uniform(lo, hi, n))
        self.q_act: NDArray = np.ascontiguousarray(np.stack(cols, axis=-1))
        values: dict[str, NDArray] = dict(zip(r.joint_order, cols, strict=True))

        def value(name: str, depth: int = 0) -> NDArray:
            if name in values:
                return values[name]
            j = joints[name]
            if j.mimic is None or depth > len(joints):
                raise ValueError(f"joint {name} has no value")
            v = j.mimic.factor * value(j.mimic.joint, depth + 1) + j.mimic.shift
            values[name] = v
            return v

        self.full = {j.name: value(j.name) for j in r.joints if j.type is not JointType.FIXED}
        self.child_joint = {j.child: j.name for j in r.joints}
        self.links = [lk.name for lk in r.links]
        self.n = n

    def columns(self, names: list[str]) -> NDArray:
        """The (N, len(names)) batch with one column per named joint."""
        return np.ascontiguousarray(np.stack([self.full[x] for x in names], axis=-1))


class Tool:
    """One library's FK entry points for one robot.

    ``convert`` turns the case's batch into the tool's own input (outside the
    timer); ``row`` picks one configuration of it.  ``batch_*`` is None when the
    library has no batched call.
    """

    name = "?"
    native_batch = True

    def __init__(self, case: Case) -> None:
        self.case = case
        self.X: Any = None

    def convert(self) -> Any:
        raise NotImplementedError

    def row(self, i: int) -> Any:
        return self.X[i]

    def one_all(self, x: Any) -> object:
        raise NotImplementedError

    def one_ee(self, x: Any) -> object:
        raise NotImplementedError

    def batch_all(self, X: Any) -> object:
        raise NotImplementedError

    def batch_ee(self, X: Any) -> object:
        raise NotImplementedError

    def poses(self, x: Any) -> dict[str, NDArray]:
        """Link name -> 4x4 pose in the root frame, for the agreement check."""
        raise NotImplementedError

    def ee_matrix(self, out: Any) -> NDArray | None:
        """The 4x4 end-effector pose in what ``one_ee`` or ``batch_ee`` returned
        (the first configuration of a batch)."""
        if callable(getattr(out, "matrix", None)):  # kinpy Transform
            out = out.matrix()
        if hasattr(out, "A"):  # spatialmath SE3: an array, or a list for many poses
            out = out.A
        if isinstance(out, list):
            out = out[0]
        if hasattr(out, "numpy"):  # torch tensor
            out = out.numpy()
        a = np.asarray(out, dtype=np.float64)
        return a[0] if a.ndim == 3 else a


class Urdfkit(Tool):
    name = "urdfkit"

    def __init__(self, case: Case) -> None:
        super().__init__(case)
        try:
            from urdfkit import kinematics
        except ImportError as err:  # an older checkout
            raise RuntimeError("urdfkit.kinematics not available") from err

        self.fk = kinematics.fk
        self.tree = case.robot.tree()
        self.names = list(self.tree.link_names)

    def convert(self) -> Any:
        return self.case.q_act

    def one_all(self, x: Any) -> object:
        return self.fk(self.tree, x)

    def one_ee(self, x: Any) -> object:
        return self.fk(self.tree, x, link=self.case.ee)

    def batch_all(self, X: Any) -> object:
        return self.fk(self.tree, X)

    def batch_ee(self, X: Any) -> object:
        return self.fk(self.tree, X, link=self.case.ee)

    def poses(self, x: Any) -> dict[str, NDArray]:
        return dict(zip(self.names, np.asarray(self.fk(self.tree, x)), strict=True))


class PinLoop(Tool):
    """Python loop over pinocchio; ``frames`` adds the link-frame update."""

    native_batch = False

    def __init__(self, case: Case, frames: bool) -> None:
        super().__init__(case)
        import pinocchio as pin

        self.pin = pin
        self.frames = frames
        self.name = "pinocchio loop, fk+frames" if frames else "pinocchio loop, fk"
        self.model = pin.buildModelFromUrdf(str(case.path))
        self.data = self.model.createData()
        self.fid = {lk: self.model.getFrameId(lk, pin.BODY) for lk in case.links
                    if self.model.existFrame(lk, pin.BODY)}
        self.ee_id = self.fid[case.ee]

    def convert(self) -> Any:
        m = self.model
        X = np.zeros((self.case.n, m.nq))
        X[:] = self.pin.neutral(m)
        for jid in range(1, m.njoints):
            name, jm = m.names[jid], m.joints[jid]
            v = self.case.full[name]
            if jm.nq == 1:
                X[:, jm.idx_q] = v
            elif jm.nq == 2:  # continuous: (cos, sin)
                X[:, jm.idx_q] = np.cos(v)
                X[:, jm.idx_q + 1] = np.sin(v)
            else:
                raise ValueError(f"unexpected pinocchio joint {name}")
        return X

    def one_all(self, x: Any) -> object:
        self.pin.forwardKinematics(self.model, self.data, x)
        if self.frames:
            self.pin.updateFramePlacements(self.model, self.data)
        return self.data

    def one_ee(self, x: Any) -> object:
        self.pin.forwardKinematics(self.model, self.data, x)
        if self.frames:
            self.pin.updateFramePlacement(self.model, self.data, self.ee_id)
        return self.data

    def ee_matrix(self, out: Any) -> NDArray | None:
        # The plain loop computes joint placements only, not the end-effector frame.
        return self.data.oMf[self.ee_id].homogeneous.copy() if self.frames else None

    def poses(self, x: Any) -> dict[str, NDArray]:
        self.pin.forwardKinematics(self.model, self.data, x)
        self.pin.updateFramePlacements(self.model, self.data)
        return {lk: self.data.oMf[f].homogeneous.copy() for lk, f in self.fid.items()}


class Yourdfpy(Tool):
    name = "yourdfpy"
    native_batch = False

    def __init__(self, case: Case) -> None:
        super().__init__(case)
        import yourdfpy

        self.r = yourdfpy.URDF.load(str(case.path), build_scene_graph=True,
                                    load_meshes=False, build_collision_scene_graph=False,
                                    load_collision_meshes=False)
        self.names = [lk for lk in case.links if lk in self.r.link_map]

    def convert(self) -> Any:
        return self.case.columns(list(self.r.actuated_joint_names))

    def one_all(self, x: Any) -> object:
        self.r.update_cfg(x)
        return [self.r.get_transform(lk) for lk in self.names]

    def one_ee(self, x: Any) -> object:
        self.r.update_cfg(x)
        return self.r.get_transform(self.case.ee)

    def poses(self, x: Any) -> dict[str, NDArray]:
        return dict(zip(self.names, self.one_all(x), strict=True))  # type: ignore[call-overload]


class Urchin(Tool):
    name = "urchin"

    def __init__(self, case: Case) -> None:
        super().__init__(case)
        import urchin

        self.r = urchin.URDF.load(str(case.path), lazy_load_meshes=True)

    def convert(self) -> Any:
        return self.case.columns([j.name for j in self.r.actuated_joints])

    def one_all(self, x: Any) -> object:
        return self.r.link_fk(x, use_names=True)

    def one_ee(self, x: Any) -> object:
        return self.r.link_fk(x, link=self.case.ee)

    def batch_all(self, X: Any) -> object:
        return self.r.link_fk_batch(X, use_names=True)

    def batch_ee(self, X: Any) -> object:
        return self.r.link_fk_batch(X, link=self.case.ee)

    def poses(self, x: Any) -> dict[str, NDArray]:
        return dict(self.r.link_fk(x, use_names=True))


class RTB(Tool):
    """roboticstoolbox: ``fkine`` (batched over q for one link) and ``fkine_all``."""

    name = "roboticstoolbox"

    def __init__(self, case: Case) -> None:
        super().__init__(case)
        import roboticstoolbox as rtb
        from roboticstoolbox.models.URDF.URDFRobot import URDF_file

        root = c.example_robot_data_root()
        packages = c.peer("xacrodoc.packages")
        if packages is not None and root is not None:
            packages.update_package_cache({"example-robot-data": str(root)})
        # Its xacro step fails on talos' "package:///pkg/..." mesh paths: pass them as
        # "package://pkg/..." (geometry only; kinematics unchanged).
        elinks, name, _ = URDF_file(str(case.path),
                                    patch=lambda t: t.replace("package:///", "package://"))
        self.r = rtb.Robot(elinks, name=name)
        self.n_q = self.r.n
        self.joint_of = {lk.jindex: case.child_joint[lk.name] for lk in self.r.links
                         if lk.isjoint}

    def convert(self) -> Any:
        return self.case.columns([self.joint_of[i] for i in range(self.n_q)])

    def one_all(self, x: Any) -> object:
        return self.r.fkine_all(x)

    def one_ee(self, x: Any) -> object:
        return self.r.fkine(x, end=self.case.ee)

    def batch_ee(self, X: Any) -> object:
        return self.r.fkine(X, end=self.case.ee)

    def poses(self, x: Any) -> dict[str, NDArray]:
        T = self.r.fkine_all(x)
        return {lk.name: np.asarray(T[lk.number].A) for lk in self.r.links}


class Kinpy(Tool):
    name = "kinpy"
    native_batch = False

    def __init__(self, case: Case) -> None:
        super().__init__(case)
        import kinpy

        data = case.path.read_bytes()
        with c.silenced():  # its parser reports every unknown attribute
            self.chain = kinpy.build_chain_from_urdf(data)
            self.serial = kinpy.build_serial_chain_from_urdf(data, case.ee)
        self.names = list(self.chain.get_joint_parameter_names())
        self.snames = list(self.serial.get_joint_parameter_names())

    def convert(self) -> Any:
        return (self.case.columns(self.names), self.case.columns(self.snames))

    def row(self, i: int) -> Any:
        return self.X[0][i], self.X[1][i]

    def one_all(self, x: Any) -> object:
        return self.chain.forward_kinematics(x[0])

    def one_ee(self, x: Any) -> object:
        return self.serial.forward_kinematics(x[1], end_only=True)

    def poses(self, x: Any) -> dict[str, NDArray]:
        return {k: np.asarray(t.matrix()) for k, t in self.chain.forward_kinematics(x[0]).items()}


class PytorchKinematics(Tool):
    name = "pytorch_kinematics (CPU)"

    def __init__(self, case: Case) -> None:
        super().__init__(case)
        import pytorch_kinematics as pk
        import torch

        self.torch = torch
        with c.silenced():
            self.chain = pk.build_chain_from_urdf(case.path.read_bytes()).to(
                dtype=torch.float64, device="cpu")
        self.names = list(self.chain.get_joint_parameter_names())
        self.ee_idx = self.chain.get_frame_indices(case.ee)

    def convert(self) -> Any:
        return self.torch.from_numpy(self.case.columns(self.names))

    def row(self, i: int) -> Any:
        return self.X[i:i + 1]

    def one_all(self, x: Any) -> object:
        return self.batch_all(x)

    def one_ee(self, x: Any) -> object:
        return self.batch_ee(x)

    def batch_all(self, X: Any) -> object:
        with self.torch.no_grad():
            r = self.chain.forward_kinematics(X)
            return [t.get_matrix() for t in r.values()]

    def batch_ee(self, X: Any) -> object:
        with self.torch.no_grad():
            r = self.chain.forward_kinematics(X, frame_indices=self.ee_idx)
            return r[self.case.ee].get_matrix()

    def poses(self, x: Any) -> dict[str, NDArray]:
        with self.torch.no_grad():
            r = self.chain.forward_kinematics(x)
        return {k: t.get_matrix()[0].numpy() for k, t in r.items()}


#: (row label, distribution, factory)
TOOLS: list[tuple[str, str, Callable[[Case], Tool]]] = [
    ("urdfkit", "urdfkit", Urdfkit),
    ("pinocchio loop, fk", "pin", lambda k: PinLoop(k, frames=False)),
    ("pinocchio loop, fk+frames", "pin", lambda k: PinLoop(k, frames=True)),
    ("urchin", "urchin", Urchin),
    ("yourdfpy", "yourdfpy", Yourdfpy),
    ("roboticstoolbox", "roboticstoolbox-python", RTB),
    ("kinpy", "kinpy", Kinpy),
    ("pytorch_kinematics (CPU)", "pytorch-kinematics", PytorchKinematics),
]
REFERENCE = "pinocchio loop, fk"


def _single_call(tool: Tool) -> Callable[[], object]:
    """A call of all-links FK at the first configuration."""
    x = tool.row(0)
    return lambda: tool.one_all(x)


def _batch_call(tool: Tool, kind: str, n: int, budget: float) -> tuple[Callable[[], object], int]:
    """A call that computes FK (``kind`` "ee" or "all") for the first ``n``
    configurations, and how many it covers.

    Tools with a batched API get the whole batch.  The others get the Python loop a
    user would write, over all ``n`` configurations when that takes under ``budget``
    seconds, otherwise over as many as fit (at least 20).
    """
    if tool.native_batch and type(tool).__dict__.get(f"batch_{kind}"):
        fn = getattr(tool, f"batch_{kind}")
        X = _head(tool.X, n)
        return (lambda: fn(X)), n
    one = getattr(tool, f"one_{kind}")
    rows = [tool.row(i) for i in range(min(n, 20))]
    t0 = time.perf_counter()
    for x in rows:
        one(x)
    per = (time.perf_counter() - t0) / len(rows)
    m = n if per * n <= budget else min(n, max(20, int(budget / per)))
    rows = [tool.row(i) for i in range(m)]

    def loop() -> None:
        for x in rows:
            one(x)

    return loop, m


def bench_robot(key: str, sizes: list[int], quick: bool) -> tuple[str, list[str]]:
    """Run every tool on one robot; return (table, notes)."""
    case = Case(key, max(sizes))
    notes = [f"{key}: {case.path.name}, {len(case.links)} links, dof {case.robot.dof} "
             f"(urdfkit joint_order), end effector {case.ee}; {case.note}"]
    single_opts = {"repeats": 5, "min_sample": 0.01, "budget": 1.0} if quick else \
        {"repeats": 9, "min_sample": 0.1, "budget": 5.0}
    budget = 0.2 if quick else 3.0
    results: dict[str, dict[str, Any]] = {}
    tools: dict[str, Tool] = {}
    for label, _dist, factory in TOOLS:
        results[label] = {}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                tool = factory(case)
                tool.X = tool.convert()
            tools[label] = tool
        except ImportError:
            results[label]["error"] = c.NOT_INSTALLED
        except Exception as err:
            results[label]["error"] = c.short_error(err)
    ref_poses: dict[str, NDArray] | None = None
    for label in [REFERENCE, *tools]:
        if ref_poses is None and label in tools:
            try:
                ref_poses = tools[label].poses(tools[label].row(0))
                notes.append(f"check reference: {label}")
            except Exception as err:
                results[label]["error"] = c.short_error(err)
    for label, tool in tools.items():
        res = results[label]
        if ref_poses is None:
            continue
        try:
            x0 = tool.row(0)
            poses = tool.poses(x0)
            common = [k for k in poses if k in ref_poses]
            diffs = [float(np.max(np.abs(np.asarray(poses[k]) - ref_poses[k]))) for k in common]
            # The end-effector calls too: single, and the first row of a batched call.
            ee_ref = ref_poses[case.ee]
            ee = [tool.ee_matrix(tool.one_ee(x0))]
            if tool.native_batch and type(tool).__dict__.get("batch_ee"):
                ee.append(tool.ee_matrix(tool.batch_ee(_head(tool.X, 2))))
            diffs += [float(np.max(np.abs(m - ee_ref))) for m in ee if m is not None]
            worst = max(diffs, default=float("nan"))
            flag = " MISMATCH" if not worst <= 1e-6 else ""
            res["check"] = f"{worst:.0e} ({len(common)} links){flag}"
        except Exception as err:
            res["error"] = c.short_error(err)
    live = {k: t for k, t in tools.items() if "error" not in results[k]}
    # Single configuration: every tool's samples interleaved.
    single = c.measure_many({k: _single_call(t) for k, t in live.items()}, **single_opts)
    for k, v in single.items():
        results[k]["single" if isinstance(v, float) else "error"] = v
    for n in sizes:
        for kind in ("ee", "all"):
            fns: dict[str, Callable[[], object]] = {}
            counts: dict[str, int] = {}
            for k, t in live.items():
                if "error" in results[k]:
                    continue
                try:
                    fns[k], counts[k] = _batch_call(t, kind, n, budget)
                except Exception as err:
                    results[k]["error"] = c.short_error(err)
            times = c.measure_many(fns, repeats=3 if quick else 5,
                                   min_sample=0.02 if quick else 0.2, budget=3 * budget,
                                   warm_each=True)
            for k, v in times.items():
                if isinstance(v, float):
                    results[k][(kind, n)] = (counts[k] / v, counts[k] < n)
                else:
                    results[k]["error"] = v
    return _table(results, sizes) + "\n\ntargets:\n" + _targets(results, max(sizes)), notes


#: Peers written in Python (no compiled FK kernel): the single-configuration target.
PURE_PYTHON = ("urchin", "yourdfpy", "kinpy")


def _targets(results: dict[str, dict[str, Any]], n: int) -> str:
    """urdfkit's standing against the project's speed targets, one line each."""
    u, ref = results.get("urdfkit", {}), results.get(REFERENCE, {})
    lines = []

    def rate(res: dict[str, Any], kind: str) -> float | None:
        v = res.get((kind, n))
        return None if v is None else float(v[0])

    def line(what: str, value: float | None, goal: float) -> None:
        if value is None:
            lines.append(f"- {what}: not measured (target >= {goal:g}x)")
        else:
            ok = "met" if value >= goal else "NOT met"
            lines.append(f"- {what}: {value:.2f}x (target >= {goal:g}x: {ok})")

    ue, ua, re_, ra = rate(u, "ee"), rate(u, "all"), rate(ref, "ee"), rate(ref, "all")
    line(f"urdfkit end-effector batch N={n:,} vs {REFERENCE}",
         ue / re_ if ue and re_ else None, 3)
    line(f"urdfkit all-links batch N={n:,} vs {REFERENCE}",
         ua / ra if ua and ra else None, 1)
    pk = rate(results.get("pytorch_kinematics (CPU)", {}), "all")
    line(f"urdfkit all-links batch N={n:,} vs pytorch_kinematics (CPU)",
         ua / pk if ua and pk else None, 5)
    peers = {k: results[k]["single"] for k in PURE_PYTHON if "single" in results.get(k, {})}
    if peers and "single" in u:
        best = min(peers, key=peers.__getitem__)
        line(f"urdfkit single-configuration all links vs the fastest pure-Python peer ({best})",
             peers[best] / u["single"], 4)
    else:
        line("urdfkit single-configuration all links vs the fastest pure-Python peer", None, 4)
    return "\n".join(lines)


def _head(X: Any, n: int) -> Any:
    if isinstance(X, tuple):
        return tuple(a[:n] for a in X)
    return X[:n]


def _table(results: dict[str, dict[str, Any]], sizes: list[int]) -> str:
    ref = results.get(REFERENCE, {})
    headers = ["tool", "check", "single all-links us (x pin)"]
    for n in sizes:
        headers += [f"ee N={n:,}/s (x pin)", f"all N={n:,}/s (x pin)"]
    rows = []
    for label, res in results.items():
        if "error" in res and "single" not in res:
            rows.append([label, res["error"]] + [""] * (len(headers) - 2))
            continue
        row = [label, res.get("check", "")]
        if "single" in res:
            s = res["single"]
            r = ref.get("single")
            row.append(f"{c.fmt_us(s)} ({r / s:.2g}x)" if r else c.fmt_us(s))
        else:
            row.append(res.get("error", ""))
        for n in sizes:
            for kind in ("ee", "all"):
                v = res.get((kind, n))
                if v is None:
                    row.append(res.get("error", ""))
                    continue
                rate, approx = v
                rr = ref.get((kind, n))
                cell = ("~" if approx else "") + c.fmt_rate(rate)
                row.append(f"{cell} ({rate / rr[0]:.2g}x)" if rr else cell)
        rows.append(row)
    return c.table(headers, rows)


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse arguments, run each robot, print the environment and tables."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="small batches, few repeats (a smoke run; numbers are rough)")
    ap.add_argument("--robot", choices=sorted(ROBOTS), action="append",
                    help="robot(s) to run (default: all)")
    ap.add_argument("--torch-threads", type=int, default=1,
                    help="torch intra-op threads for pytorch_kinematics (default 1: on a "
                         "small or shared machine torch's one-per-core default was up to "
                         "50x slower on small batches; 0 keeps torch's default)")
    args = ap.parse_args(argv)
    sizes = [100] if args.quick else [1_000, 100_000]
    dists = ["urdfkit", "numpy", *dict.fromkeys(d for _, d, _ in TOOLS if d != "urdfkit"),
             "torch"]
    print("# urdfkit forward-kinematics benchmark" + (" (--quick: rough numbers)"
                                                    if args.quick else ""))
    print(c.environment(dists))
    print("single: median time of one all-links FK; ee/all N: configurations per second "
          "for a batch of N (end effector only / every link); (x pin) = speed relative to "
          f"'{REFERENCE}'; ~ = Python loop timed on the first configurations only; "
          "check = max |pose - pinocchio| over common links at one configuration")
    torch = c.peer("torch")
    if torch is not None:
        default = torch.get_num_threads()
        if args.torch_threads > 0:
            torch.set_num_threads(args.torch_threads)
        print(f"torch intra-op threads: {torch.get_num_threads()} (torch's default here: "
              f"{default}; --torch-threads 0 keeps it)")
    for key in args.robot or list(ROBOTS):
        print()
        try:
            text, notes = bench_robot(key, sizes, args.quick)
        except FileNotFoundError as err:
            print(f"{key}: {err}, skipped")
            continue
        for n in notes:
            print(n)
        print(text)
    return 0


if __name__ == "__main__":
    c.exit_now(main())
