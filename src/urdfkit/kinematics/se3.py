"""spatialmath-python ``SE3`` at the edge of the API (the only module importing it).

``spatialmath`` is imported inside the functions, so importing urdfkit stays cheap.
A batch of poses becomes one multi-valued ``SE3`` (``len(x) == N``); a pose made by
urdfkit is orthonormal by construction, so no check is paid for.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import BAD_POSE, BadArgumentError
from .forward import QLike, TreeLike, fk

__all__ = ["as_matrix", "fk_se3", "to_se3"]

F64 = NDArray[np.float64]


def to_se3(T: Any) -> Any:
    """A spatialmath ``SE3`` holding the pose(s) ``T``.

    Args:
        T: A (4, 4) pose, or (..., 4, 4) poses (batch dimensions are flattened, in
            C order).

    Returns:
        ``SE3``: single-valued for (4, 4), else one SE3 holding every pose.
    """
    from spatialmath import SE3

    a = np.asarray(T, dtype=np.float64)
    if a.ndim < 2 or a.shape[-2:] != (4, 4):
        raise BadArgumentError(f"expected poses of shape (..., 4, 4), got {a.shape}",
                               code=BAD_POSE)
    if a.ndim == 2:
        return SE3(a, check=False)
    return SE3(list(a.reshape(-1, 4, 4)), check=False)


def as_matrix(x: Any) -> F64:
    """Poses as a float64 array: (4, 4) for one pose, (N, 4, 4) for a multi-valued SE3.

    Accepts a spatialmath ``SE3`` (or any object with an ``.A`` matrix or list of
    matrices) or anything array-like of shape (..., 4, 4).
    """
    A = getattr(x, "A", None)
    if A is not None and not isinstance(x, np.ndarray):
        if isinstance(A, list):
            return np.array(A, dtype=np.float64)
        return np.array(A, dtype=np.float64)
    a = np.array(x, dtype=np.float64)
    if a.ndim < 2 or a.shape[-2:] != (4, 4):
        raise BadArgumentError(f"expected poses of shape (..., 4, 4), got {a.shape}",
                               code=BAD_POSE)
    return a


def fk_se3(tree: TreeLike, q: QLike = None, link: str | None = None, *,
           base: str | None = None) -> Any:
    """[`urdfkit.kinematics.fk`][urdfkit.kinematics.forward.fk] returned as ``SE3``.

    With ``link`` the result holds one pose per configuration; without it, a dict
    mapping each link name to such an ``SE3``.
    """
    X = fk(tree, q, link, base=base)
    if link is not None:
        return to_se3(X)
    from .forward import _tree

    t = _tree(tree)
    return {name: to_se3(X[..., i, :, :]) for i, name in enumerate(t.link_names)}
