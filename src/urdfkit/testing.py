"""Assertions for testing robot descriptions with pytest (or any test runner).

Drop these into the tests of the repository that holds your URDF files:

```python
from urdfkit.testing import assert_valid, assert_meshes_resolve

def test_arm_is_valid():
    assert_valid("urdf/arm.urdf")

def test_arm_meshes_exist():
    assert_meshes_resolve("urdf/arm.urdf", packages={"arm_description": "."})
```

Each helper raises `AssertionError` with a multi-line message whose first
line says what failed and whose next lines list every problem, one per line, in
the ``FILE:LINE: severity: [code] message`` form editors can jump to.  The helpers
never let a [`URDFWarning`][urdfkit.errors.URDFWarning] escape, so they work under
``filterwarnings = error``.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import BAD_POSE, BadArgumentTypeError, Diagnostic, Severity, URDFError, URDFWarning
from .model import Robot
from .model.joint_types import JointKind, joint_spec

__all__ = [
    "assert_joint_limits_sane",
    "assert_meshes_resolve",
    "assert_no_warnings",
    "assert_pose_close",
    "assert_valid",
    "no_urdf_warnings",
]

#: A robot, or the path of a URDF (or xacro) file to load.
Source = Union[str, "os.PathLike[str]", Robot]

_MAX_LISTED = 50


def _listing(items: Sequence[object], indent: str = "  ") -> str:
    lines = [f"{indent}{x}" for x in items[:_MAX_LISTED]]
    if len(items) > _MAX_LISTED:
        lines.append(f"{indent}... and {len(items) - _MAX_LISTED} more")
    return "\n".join(lines)


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'s' * (n != 1)}"


def _name(source: Source) -> str:
    if isinstance(source, Robot):
        return source.source or (f"robot {source.name!r}" if source.name is not None
                                 else "an unnamed robot")
    return os.fspath(source)


def _load(source: Source, load_kwargs: Mapping[str, Any]) -> Robot:
    """The robot of ``source``, loaded leniently and quietly; AssertionError if it cannot."""
    if isinstance(source, Robot):
        return source
    from .parse import _load_quiet

    try:
        return _load_quiet(source, **load_kwargs)
    except URDFError as err:
        diags = list(err.diagnostics)
        body = _listing(diags) if diags else f"  {err}"
        raise AssertionError(f"{_name(source)} does not load:\n{body}") from None


def _count(diags: Sequence[Diagnostic]) -> str:
    errors = sum(d.severity is Severity.ERROR for d in diags)
    return f"{_plural(errors, 'error')}, {_plural(len(diags) - errors, 'warning')}"


def assert_valid(source: Source, *, strict: bool = True, allow: Iterable[str] = (),
                 meshes: bool = False, **load_kwargs: Any) -> Robot:
    """Assert that a URDF file (or loaded robot) has no diagnostics that matter.

    Every error-severity diagnostic fails; with ``strict`` (the default) every
    warning fails too.  The message lists all of them, not only the first.

    Args:
        source: A path, or a [`Robot`][urdfkit.model.Robot] (its ``diagnostics``
            are checked).
        strict: Also fail on warnings.
        allow: Diagnostic codes to accept (e.g. ``{"material-undefined"}``).
        meshes: Also check that every mesh and texture file resolves.
        **load_kwargs: Passed to [`urdfkit.load`][urdfkit.parse.load] (``packages``, ``xacro_args``).

    Returns:
        The loaded robot, for further checks.

    Raises:
        AssertionError: The file does not load, or has a diagnostic not allowed.
    """
    robot = _load(source, load_kwargs)
    diags = list(robot.diagnostics)
    if meshes:
        from .resolve import missing_files

        diags += missing_files(robot, packages=load_kwargs.get("packages"))
    allowed = frozenset(allow)
    bad = [d for d in diags if d.code not in allowed
           and (strict or d.severity is Severity.ERROR)]
    if bad:
        policy = "strict" if strict else "lenient"
        raise AssertionError(f"{_name(source)} is not a valid URDF ({policy} policy): "
                             f"{_count(bad)}\n{_listing(bad)}")
    return robot


@contextmanager
def no_urdf_warnings() -> Iterator[list[Diagnostic]]:
    """A ``with`` block that fails if any [`URDFWarning`][urdfkit.errors.URDFWarning] is issued in it.

    Yields the list the block's diagnostics are collected into (empty on success).

    Raises:
        AssertionError: At the end of the block, listing every warning issued.
    """
    seen: list[Diagnostic] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", URDFWarning)
        yield seen
    others: list[warnings.WarningMessage] = []
    for w in caught:
        if isinstance(w.message, URDFWarning):
            seen.append(w.message.diagnostic)
        else:
            others.append(w)
    for w in others:  # give back what is not ours
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if seen:
        raise AssertionError(f"{_plural(len(seen), 'URDF warning')} issued:\n{_listing(seen)}")


def assert_no_warnings(source: Source, *, allow: Iterable[str] = (),
                       **load_kwargs: Any) -> Robot:
    """Assert that loading ``source`` issues no [`URDFWarning`][urdfkit.errors.URDFWarning].

    Every diagnostic of a document that loads is issued as a warning (errors that
    the lenient policy can represent included), so this asserts that the file is
    clean.  To check a block of your own code instead, use
    [`no_urdf_warnings`][urdfkit.testing.no_urdf_warnings].

    Args:
        source: A path, or a loaded robot (its ``diagnostics`` are checked).
        allow: Diagnostic codes to accept.
        **load_kwargs: Passed to [`urdfkit.load`][urdfkit.parse.load].

    Returns:
        The loaded robot.

    Raises:
        AssertionError: The file does not load, or loading issues a warning.
    """
    robot = _load(source, load_kwargs)
    allowed = frozenset(allow)
    bad = [d for d in robot.diagnostics if d.code not in allowed]
    if bad:
        raise AssertionError(f"loading {_name(source)} issues "
                             f"{_plural(len(bad), 'URDF warning')} ({_count(bad)}):\n"
                             f"{_listing(bad)}")
    return robot


def _as_pose(expected: Any) -> NDArray[np.float64]:
    A = getattr(expected, "A", expected)  # spatialmath SE3
    if isinstance(A, list):
        A = np.stack(A)
    arr = np.asarray(A, dtype=np.float64)
    if arr.shape[-1:] == (3,):
        return arr
    if arr.shape[-2:] != (4, 4):
        raise BadArgumentTypeError(f"expected a 4x4 pose, an SE3 or a 3-vector position, got "
                                   f"shape {arr.shape}", code=BAD_POSE)
    return arr


def _rotation_angle(R_a: NDArray[np.float64], R_b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angle (rad) of the rotation R_a^T R_b, elementwise over leading dimensions."""
    R = np.swapaxes(R_a, -1, -2) @ R_b
    c = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.asarray(np.arccos(np.clip(c, -1.0, 1.0)), dtype=np.float64)


def _fmt_matrix(T: NDArray[np.float64], indent: str = "    ") -> str:
    text = np.array2string(np.asarray(T), precision=6, suppress_small=True,
                           floatmode="maxprec")
    return "\n".join(indent + line for line in text.splitlines())


def assert_pose_close(robot: Robot, q: ArrayLike | Mapping[str, float] | None, link: str,
                      expected: Any, *, tol: float = 1e-9,
                      angle_tol: float | None = None) -> None:
    """Assert that ``link`` is at pose ``expected`` at configuration ``q``.

    Args:
        robot: The robot.
        q: Configuration in ``robot.joint_order``, shape ``(dof,)`` or a batch
            ``(..., dof)``, or a ``{joint: value}`` mapping; None for the neutral one.
        link: The link whose pose (in the root frame) is checked.
        expected: A 4x4 pose (or a batch of them, broadcast against ``q``), a
            spatialmath ``SE3``, or a 3-vector position (m) to check position only.
        tol: Largest position error, m.
        angle_tol: Largest rotation error, rad (default: ``tol``).

    Raises:
        AssertionError: Position or orientation is off by more than the tolerance;
            the message gives both errors and both poses of the worst configuration.
    """
    want = _as_pose(expected)
    actual = np.asarray(robot.fk(q, link=link), dtype=np.float64)
    a_tol = tol if angle_tol is None else angle_tol
    pos_only = want.shape[-1] == 3
    want_p = want if pos_only else want[..., :3, 3]
    try:
        dp = np.linalg.norm(actual[..., :3, 3] - want_p, axis=-1)
        dr = (np.zeros_like(dp) if pos_only
              else _rotation_angle(actual[..., :3, :3], want[..., :3, :3]))
    except ValueError:
        raise AssertionError(f"pose of {link!r}: shape {actual.shape} cannot be compared "
                             f"with expected shape {want.shape}") from None
    dp, dr = np.broadcast_arrays(dp, dr)
    bad = (dp > tol) | (dr > a_tol) | ~np.isfinite(dp) | ~np.isfinite(dr)
    if not bad.any():
        return
    worst = np.unravel_index(int(np.argmax(np.where(bad, dp / tol + dr / a_tol, -1.0))),
                             dp.shape) if dp.ndim else ()
    n_bad, n_all = int(bad.sum()), int(bad.size)
    where = f" (configuration {tuple(int(i) for i in worst)}, {n_bad} of {n_all} off)" \
        if dp.ndim else ""
    got = actual[worst] if actual.ndim > 2 else actual
    exp = np.broadcast_to(want, dp.shape + want.shape[-(1 if pos_only else 2):])[worst]
    lines = [f"pose of link {link!r} differs from the expected pose{where}:",
             f"  position error {float(dp[worst]):.3g} m (tolerance {tol:g} m)"]
    if not pos_only:
        lines.append(f"  rotation error {float(dr[worst]):.3g} rad "
                     f"(tolerance {a_tol:g} rad)")
    lines += ["  actual:", _fmt_matrix(got), "  expected:", _fmt_matrix(exp)]
    raise AssertionError("\n".join(lines))


def assert_joint_limits_sane(source: Source, *, max_revolute_range: float | None = 2 * math.pi,
                             max_velocity: float | None = None,
                             max_effort: float | None = None, **load_kwargs: Any) -> Robot:
    """Assert that every movable joint has usable limits.

    Checked, for each joint: revolute and prismatic joints have a ``<limit>``; limits
    are finite, ``lower < upper`` (a joint whose limits are equal cannot move),
    effort and velocity are positive when given (and at most ``max_effort``,
    ``max_velocity``), a revolute range is at most ``max_revolute_range`` (rad), and
    safety-controller soft limits lie inside the hard limits.

    Args:
        source: A path or a loaded robot.
        max_revolute_range: Largest ``upper - lower`` for a revolute joint, rad
            (None: unchecked).
        max_velocity: Largest velocity limit, rad/s or m/s (None: unchecked).
        max_effort: Largest effort limit, N·m or N (None: unchecked).
        **load_kwargs: Passed to [`urdfkit.load`][urdfkit.parse.load].

    Returns:
        The loaded robot.

    Raises:
        AssertionError: Listing every joint problem, with the file and line.
    """
    robot = _load(source, load_kwargs)
    problems: list[str] = []
    src = robot.source or "<robot>"
    for j in robot.joints:
        spec = joint_spec(j.type)
        if spec.kind not in (JointKind.ROTATION, JointKind.TRANSLATION):
            continue  # one coordinate along an axis is what <limit> describes
        lim = j.limit
        where = f"{src}:{(lim.line if lim is not None and lim.line else j.line) or '?'}: " \
                f"joint {j.name!r} ({j.type.value})"
        if lim is None:
            if spec.limited:
                problems.append(f"{where}: no <limit> (required for {j.type.value} joints)")
            continue
        bounded = spec.limited
        lo = lim.lower if lim.lower is not None else 0.0
        hi = lim.upper if lim.upper is not None else 0.0
        if bounded:
            if not (math.isfinite(lo) and math.isfinite(hi)):
                problems.append(f"{where}: limits are not finite (lower={lo!r}, upper={hi!r})")
            elif lo > hi:
                problems.append(f"{where}: lower limit {lo!r} exceeds upper limit {hi!r}")
            elif lo == hi:
                problems.append(f"{where}: lower and upper limits are both {lo!r}, "
                                "so the joint cannot move")
            elif (spec.kind is JointKind.ROTATION and max_revolute_range is not None
                  and hi - lo > max_revolute_range + 1e-12):
                problems.append(f"{where}: range {hi - lo:.6g} rad exceeds "
                                f"{max_revolute_range:.6g} rad")
        for what, value, cap, unit in (("effort", lim.effort, max_effort, "N·m or N"),
                                       ("velocity", lim.velocity, max_velocity,
                                        "rad/s or m/s")):
            if value is None:
                continue
            if not math.isfinite(value) or value <= 0:
                problems.append(f"{where}: {what} limit {value!r} is not positive")
            elif cap is not None and value > cap:
                problems.append(f"{where}: {what} limit {value!r} exceeds {cap!r} {unit}")
        sc = j.safety_controller
        if bounded and sc is not None and lo < hi:
            for what, soft in (("soft_lower_limit", sc.soft_lower_limit),
                               ("soft_upper_limit", sc.soft_upper_limit)):
                if soft is not None and not lo <= soft <= hi:
                    problems.append(f"{where}: safety controller {what} {soft!r} is outside "
                                    f"the limits [{lo!r}, {hi!r}]")
    if problems:
        raise AssertionError(f"{_name(source)}: {_plural(len(problems), 'joint limit problem')}"
                             f":\n{_listing(problems)}")
    return robot


def assert_meshes_resolve(source: Source, *,
                          packages: Mapping[str, str | os.PathLike[str]] | None = None,
                          **load_kwargs: Any) -> Robot:
    """Assert that every mesh and texture filename resolves to an existing file.

    ``package://`` names are found as [`PackageResolver`][urdfkit.resolve.PackageResolver]
    does: ``packages`` first, then ``ROS_PACKAGE_PATH``, ``AMENT_PREFIX_PATH`` and a
    walk up from the URDF's folder.

    Args:
        source: A path or a loaded robot.
        packages: ``{package: directory}`` for ``package://`` names.
        **load_kwargs: Passed to [`urdfkit.load`][urdfkit.parse.load].

    Returns:
        The loaded robot.

    Raises:
        AssertionError: Listing every file that does not resolve and where it looked.
    """
    from .resolve import missing_files

    if packages is not None and not isinstance(source, Robot):
        load_kwargs = {**load_kwargs, "packages": packages}
    robot = _load(source, load_kwargs)
    missing = missing_files(robot, packages=packages)
    if missing:
        raise AssertionError(f"{_name(source)}: {_plural(len(missing), 'file')} "
                             f"do{'es' * (len(missing) == 1)} not resolve:\n"
                             f"{_listing(missing)}")
    return robot
