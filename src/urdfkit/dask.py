"""Forward and inverse kinematics on ``dask.array``: dataset-scale runs, one machine or many.

``fk(robot, q)`` and ``ik(robot, targets, link, ...)`` take dask arrays chunked along
the first axis (configurations or targets) and return dask arrays, built with
``map_blocks``: each block is solved by the batched numpy code of
[`urdfkit.ik`][urdfkit.ik] and [`urdfkit.kinematics.forward`][urdfkit.kinematics.forward].  The same
graph runs on the threaded scheduler or unchanged on a ``dask.distributed`` cluster
(``Client("tcp://scheduler:8786")``).  The robot travels to the workers as its URDF
text (a few kilobytes), not as a compiled tree; each worker process parses it once.

Needs dask and distributed: ``pip install dask distributed`` (in a urdfkit source tree,
``pip install -e '.[dask]'``).
"""

from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from .errors import BAD_ARGUMENT, BAD_POSE, BadArgumentError, MissingExtraError, install_hint
from .ik import ik as _ik
from .kinematics import fk as _fk
from .model import Robot
from .parse import loads
from .write import dumps

__all__ = ["DaskIKResult", "RobotText", "fk", "ik"]


def _da() -> Any:
    try:
        import dask.array as da
    except ImportError:
        raise MissingExtraError(f"urdfkit.dask needs dask: {install_hint('dask')}") from None
    return da


_ROBOTS: dict[str, Robot] = {}
_LOCK = threading.Lock()


@dataclass(frozen=True, slots=True)
class RobotText:
    """A robot as its URDF text, which is what a task graph carries to the workers.

    ``robot()`` parses it once per process (cached by the text's SHA-256).
    """

    text: str
    digest: str

    @classmethod
    def of(cls, robot: Robot) -> RobotText:
        """The URDF text of ``robot`` (written losslessly)."""
        text = dumps(robot)
        return cls(text, hashlib.sha256(text.encode()).hexdigest())

    def robot(self) -> Robot:
        """The parsed robot, from this process's cache."""
        with _LOCK:
            got = _ROBOTS.get(self.digest)
            if got is None:
                import warnings

                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    got = _ROBOTS[self.digest] = loads(self.text)
            return got


def _ref(robot: Robot | RobotText) -> RobotText:
    if isinstance(robot, RobotText):
        return robot
    if isinstance(robot, Robot):
        return RobotText.of(robot)
    raise BadArgumentError(f"expected a Robot, got {type(robot).__name__}", code=BAD_ARGUMENT)


def _rows(x: Any, what: str, tail: tuple[int, ...]) -> Any:
    da = _da()
    a = x if isinstance(x, da.Array) else da.from_array(np.asarray(x, dtype=np.float64))
    if a.ndim != 1 + len(tail) or tuple(a.shape[1:]) != tail:
        raise BadArgumentError(f"{what} has shape {a.shape}, expected (N, "
                               f"{', '.join(map(str, tail))})", code=BAD_POSE)
    if any(len(c) != 1 for c in a.chunks[1:]):
        a = a.rechunk({i: -1 for i in range(1, a.ndim)})
    return a


def _fk_block(block: NDArray[np.float64], ref: RobotText, link: str,
              base: str | None) -> NDArray[np.float64]:
    out: NDArray[np.float64] = _fk(ref.robot(), block, link, base=base)
    return out


def fk(robot: Robot | RobotText, q: Any, link: str, *, base: str | None = None) -> Any:
    """Poses (N, 4, 4) of ``link`` (in ``base``'s frame) for configurations (N, dof).

    ``q`` is a dask array (or anything array-like, wrapped in one chunk) chunked along
    its first axis; the result has the same chunks.
    """
    ref = _ref(robot)
    r = ref.robot()
    r.tree().link_index(link)  # an unknown link fails here, not on a worker
    a = _rows(q, "q", (r.dof,))
    return a.map_blocks(_fk_block, ref, link, base, dtype=np.float64,
                        chunks=(a.chunks[0], (4,), (4,)), new_axis=2)


@dataclass(frozen=True, slots=True, kw_only=True)
class DaskIKResult:
    """The lazy arrays of a Dask IK run (compute them together with ``dask.compute``)."""

    q: Any
    success: Any
    pos_error: Any
    rot_error: Any
    iterations: Any


def _ik_block(flat: NDArray[np.float64], q0: NDArray[np.float64] | None = None, *,
              ref: RobotText, link: str, seed: int, kwargs: dict[str, Any],
              tail: tuple[int, ...], block_id: tuple[int, ...] | None = None
              ) -> NDArray[np.float64]:
    # One seed per block, so a run gives the same answer on any scheduler.
    index = 0 if not block_id else int(block_id[0])
    T = flat.reshape((flat.shape[0],) + tail)
    res = _ik(ref.robot().tree(), T, link, q0=q0, seed=np.random.default_rng([seed, index]),
              **kwargs)
    n = len(flat)
    return np.concatenate([res.q.reshape(n, -1), np.asarray(res.success, float).reshape(n, 1),
                           np.asarray(res.pos_error).reshape(n, 1),
                           np.asarray(res.rot_error).reshape(n, 1),
                           np.asarray(res.iterations, float).reshape(n, 1)], axis=1)


def ik(robot: Robot | RobotText, targets: Any, link: str, *, q0: Any = None,
       mode: Literal["pose", "position"] = "pose", seed: int = 0,
       **kwargs: Any) -> DaskIKResult:
    """Numeric IK for targets (N, 4, 4) (or (N, 3) in position mode), block by block.

    Args:
        robot: The robot (sent to the workers as URDF text).
        targets: A dask array chunked along its first axis.
        link: The link to place.
        q0: Starting configurations (N, dof), chunked like ``targets`` (rechunked if
            not), or None (neutral).
        mode: ``"pose"`` or ``"position"``.
        seed: The base seed; block ``i`` restarts from ``default_rng([seed, i])``.
        **kwargs: The other options of [`urdfkit.ik.ik`][urdfkit.ik.ik] (tolerances,
            ``max_iter``, ``restarts``, ``base``, ``free``, ``locked``, ``weights``).

    Returns:
        A [`DaskIKResult`][urdfkit.dask.DaskIKResult] of lazy arrays: q (N, dof),
        success (N,), pos_error (N,), rot_error (N,), iterations (N,).
    """
    ref = _ref(robot)
    r = ref.robot()
    r.tree().link_index(link)
    tail = (4, 4) if mode == "pose" else (3,)
    T = _rows(targets, "targets", tail)
    kw = dict(kwargs, mode=mode)
    dof = r.dof
    # Flat rows (N, 16) or (N, 3): every input is 2-D, blocks only along axis 0.
    flat = T.reshape(T.shape[0], -1) if T.ndim == 3 else T
    args: list[Any] = [flat]
    if q0 is not None:
        args.append(_rows(q0, "q0", (dof,)).rechunk({0: T.chunks[0]}))
    packed = _da().map_blocks(_ik_block, *args, ref=ref, link=link, seed=seed, kwargs=kw,
                              tail=tail, dtype=np.float64, chunks=(T.chunks[0], (dof + 4,)))
    return DaskIKResult(q=packed[:, :dof], success=packed[:, dof] > 0.5,
                        pos_error=packed[:, dof + 1], rot_error=packed[:, dof + 2],
                        iterations=packed[:, dof + 3].astype(np.int64))
