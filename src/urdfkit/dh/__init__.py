"""Denavit-Hartenberg tables of URDF serial chains, proven by forward kinematics.

[`extract_dh`][urdfkit.dh.extract_dh] (also ``robot.dh(base, tip)``) turns the chain of revolute and
prismatic joints from ``base`` to ``tip`` into a [`DHTable`][urdfkit.dh.DHTable] in the standard
(Spong/Hutchinson/Vidyasagar) or modified (Craig) convention, so that for every
configuration ``q`` within the joint limits (URDF joint values, same sense):

```text
pose of tip in base  ==  base · A_1(q_1) ... A_n(q_n) · tool
```

with, per row, ``A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`` (standard) or
``A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`` (modified, where the row
holds ``a_{i-1}`` and ``alpha_{i-1}`` in its ``a`` and ``alpha`` fields).  A revolute
row's ``theta`` is ``q + offset`` and a prismatic row's ``d`` is ``q + offset``; the
row stores the offset.  Every build checks this identity at q = 0, at the ends of
each joint's range (revolute joints over at most one turn, the table being periodic in
them; prismatic limits clipped to +-10 times the chain's length scale) and at random
configurations, reports the same check over full turns as ``max_error_full``, and
refuses ([`NotDHExpressible`][urdfkit.dh.NotDHExpressible], naming the
nearly parallel axes to blame and a ``snap`` that fixes them) if it is off by more
than 1e-9.

The frames come from the geometric common-normal construction on the joint axes at
q = 0 (each z along the URDF axis direction), handling skew, intersecting, parallel
and coincident axes; fixed joints fold into the constants, ``base`` or ``tool``.
Every non-unique choice is listed in [`DHTable.notes`][urdfkit.dh.DHTable].

[`to_robot`][urdfkit.dh.to_robot] goes back: a DH table to a URDF [`Robot`][urdfkit.model.Robot].
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._json import nulled
from .._so3 import inverse_transform, matrix_to_rpy
from ..edit import unique_name
from ..errors import (
    BAD_ARGUMENT,
    BAD_ARGUMENT_TYPE,
    BAD_DH_TABLE,
    BAD_POSE,
    CONFIG_COUNT,
    DH_ILL_CONDITIONED,
    ETS_SYNTAX,
    BadArgumentError,
    BadArgumentTypeError,
    MissingExtraError,
    NotDHExpressible,
    URDFError,
    install_hint,
)
from ..model import (
    Box,
    Cylinder,
    Joint,
    JointType,
    Limit,
    Link,
    Material,
    Mimic,
    Origin,
    Robot,
    Visual,
)
from ..model._services import provide, service
from . import _build as _b
from . import _format as _f

if TYPE_CHECKING:
    from ..ik import AnalyticIK

__all__ = ["MAX_ERROR", "MAX_SNAP", "DHRow", "DHTable", "NotDHExpressible", "extract_dh",
           "factor", "near_round", "to_robot"]

F64 = NDArray[np.float64]
Convention = Literal["standard", "modified"]
JointKind = Literal["R", "P"]

MAX_ERROR = 1e-9
"""A table whose FK differs from the URDF's by more than this (max abs entry of the
4x4 pose, m or dimensionless) is refused: building it raises NotDHExpressible."""


@dataclass(frozen=True, slots=True)
class DHRow:
    """One joint of a DH table.

    Attributes:
        joint: The URDF joint's name.
        type: ``"R"`` (revolute or continuous) or ``"P"`` (prismatic).
        theta: Rotation about z (rad); for ``R`` the offset added to q.
        d: Translation along z (m); for ``P`` the offset added to q.
        a: Translation along x (m): ``a_i`` (standard) or ``a_{i-1}`` (modified).
        alpha: Rotation about x (rad): ``alpha_i`` or ``alpha_{i-1}``.
        qlim: (lower, upper) joint limits (rad or m), None when unbounded.
        mimic: For a coupled mimic row, ``(leader, multiplier, offset)``: the row's
            joint value is ``multiplier * q[leader] + offset`` (rad or m), where
            ``leader`` is one of [`DHTable.variables`][urdfkit.dh.DHTable]; None for a row with a
            variable of its own.
    """

    joint: str
    type: JointKind
    theta: float
    d: float
    a: float
    alpha: float
    qlim: tuple[float, float] | None = None
    mimic: tuple[str, float, float] | None = None

    @property
    def offset(self) -> float:
        """The joint offset: ``theta`` for ``R``, ``d`` for ``P``."""
        return self.theta if self.type == "R" else self.d


def _frozen(T: ArrayLike) -> F64:
    a = np.array(T, dtype=np.float64)
    if a.shape != (4, 4):
        raise BadArgumentError(f"expected a 4x4 transform, got shape {a.shape}", code=BAD_POSE)
    a.flags.writeable = False
    return a


def _se3(T: F64) -> Any:
    try:
        from ..kinematics.se3 import to_se3
    except ImportError:  # pragma: no cover - se3 ships with urdfkit
        from spatialmath import SE3

        return SE3(np.array(T), check=False)
    return to_se3(np.array(T))


def _is_identity(T: F64) -> bool:
    return bool(np.allclose(T, np.eye(4), rtol=0.0, atol=1e-12))


#: The largest ``snap`` accepted (rad for angles, m for lengths): a larger one would round
#: real geometry away, up to zeroing every component of a unit axis.
MAX_SNAP = 0.1


@dataclass(frozen=True, slots=True, eq=False)
class DHTable:
    """A DH table with its base and tool transforms and how it was checked.

    FK(q) = ``base`` · A_1(q_1) ... A_n(q_n) · ``tool`` (see [`urdfkit.dh`][urdfkit.dh]).

    Attributes:
        rows: One [`DHRow`][urdfkit.dh.DHRow] per movable joint, base to tip.
        convention: ``"standard"`` or ``"modified"``.
        base: (4, 4) pose of DH frame 0 in the base link's frame.
        tool: (4, 4) pose of the tip link in the last DH frame.
        notes: Every non-unique choice made while building the table.
        max_error: Max abs difference of FK(q) and the URDF pose over the checked
            configurations within the joint ranges (revolute limits, at most one
            turn; prismatic limits clipped, see docs/dh.md), NaN when the table was
            not extracted from a URDF.  Building refuses above [`MAX_ERROR`][urdfkit.dh.MAX_ERROR].
        n_checked: Number of configurations checked.
        robot: The robot's name, base_link and tip_link the chain's end links.
        snap: The snapping epsilon used, or None.
        snap_change: With ``snap``, the max FK difference from the unsnapped URDF.
        snapped_joints: Joints whose origin or axis snapping changed.
        max_error_full: The same maximum with every revolute joint over a full turn
            (it may exceed [`MAX_ERROR`][urdfkit.dh.MAX_ERROR]: it is reported, not required).
        variables: The names of q's entries, in order: the joints of the rows
            without ``mimic``, then leaders outside the chain that coupled rows
            follow.  Default: one per row.
        constants: Named constants ``(name, value, unit)`` (unit ``"m"`` or
            ``"rad"``) that the text renderings show in place of a parameter equal
            to one of them (``a = L1``); [`factor`][urdfkit.dh.factor] fills it.
    """

    rows: tuple[DHRow, ...]
    convention: Convention = "standard"
    base: F64 = field(default_factory=lambda: _frozen(np.eye(4)))
    tool: F64 = field(default_factory=lambda: _frozen(np.eye(4)))
    notes: tuple[str, ...] = ()
    max_error: float = math.nan
    n_checked: int = 0
    robot: str | None = None
    base_link: str | None = None
    tip_link: str | None = None
    snap: float | None = None
    snap_change: float | None = None
    snapped_joints: tuple[str, ...] = ()
    max_error_full: float = math.nan
    variables: tuple[str, ...] = ()
    constants: tuple[tuple[str, float, str], ...] = ()
    # The robot extract_dh read the table from; not a constructor argument, so a table
    # built by hand, read from JSON or made by dataclasses.replace has none.
    _source: Robot | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.convention not in ("standard", "modified"):
            raise BadArgumentError(f"convention must be 'standard' or 'modified', not "
                                   f"{self.convention!r}", code=BAD_ARGUMENT)
        object.__setattr__(self, "rows", tuple(self.rows))
        object.__setattr__(self, "base", _frozen(self.base))
        object.__setattr__(self, "tool", _frozen(self.tool))
        for r in self.rows:
            if r.type not in ("R", "P"):
                raise BadArgumentError(f"row {r.joint!r}: type must be 'R' or 'P', not "
                                       f"{r.type!r}", code=BAD_ARGUMENT)
        own = [r.joint for r in self.rows if r.mimic is None]
        if not self.variables:
            lead = [r.mimic[0] for r in self.rows if r.mimic is not None]
            # Without coupling, one variable per row even if row names repeat.
            names = tuple(own) if not lead else tuple(dict.fromkeys([*own, *lead]))
            object.__setattr__(self, "variables", names)
        else:
            object.__setattr__(self, "variables", tuple(self.variables))
        known = set(self.variables)
        for r in self.rows:
            need = r.joint if r.mimic is None else r.mimic[0]
            if need not in known:
                raise BadArgumentError(f"row {r.joint!r}: variable {need!r} is not among the "
                                       f"table's variables {self.variables}", code=BAD_ARGUMENT)

    # -- container ------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self) -> Iterator[DHRow]:
        return iter(self.rows)

    @property
    def dof(self) -> int:
        """Number of variables (entries of ``q``): the rows, unless rows are coupled."""
        return len(self.variables)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The rows' joints, base to tip (the order of ``q`` unless rows are coupled:
        see `variables`)."""
        return tuple(r.joint for r in self.rows)

    @property
    def coupled(self) -> bool:
        """True when some row is driven by another joint's variable (``mimic``)."""
        return any(r.mimic is not None for r in self.rows)

    def row_values(self, q: ArrayLike) -> F64:
        """The rows' joint values ``(..., n_rows)`` for variables ``q`` ``(..., dof)``:
        ``q`` itself unless rows are coupled (``multiplier * q[leader] + offset``)."""
        qa = np.asarray(q, dtype=np.float64)
        if qa.shape[-1:] != (self.dof,):
            raise BadArgumentError(f"q must have {self.dof} values per configuration "
                                   f"({', '.join(self.variables)}), got shape {qa.shape}",
                                   code=CONFIG_COUNT)
        if not self.coupled:
            return qa
        index = {v: k for k, v in enumerate(self.variables)}
        M = np.zeros((len(self.rows), self.dof))
        c = np.zeros(len(self.rows))
        for i, r in enumerate(self.rows):
            if r.mimic is None:
                M[i, index[r.joint]] = 1.0
            else:
                M[i, index[r.mimic[0]]] = r.mimic[1]
                c[i] = r.mimic[2]
        out: F64 = qa @ M.T + c
        return out

    @property
    def source_robot(self) -> Robot | None:
        """The robot the table was extracted from ([`extract_dh`][urdfkit.dh.extract_dh]);
        None for a table built by hand, read from JSON, or changed with
        ``dataclasses.replace``."""
        return self._source

    @property
    def types(self) -> tuple[JointKind, ...]:
        """``"R"`` or ``"P"`` per row."""
        return tuple(r.type for r in self.rows)

    @property
    def params(self) -> F64:
        """(n, 4) array of [theta d a alpha] per row (offsets in theta or d)."""
        return np.array([[r.theta, r.d, r.a, r.alpha] for r in self.rows],
                        dtype=np.float64).reshape(-1, 4)

    @property
    def base_is_identity(self) -> bool:
        """True when ``base`` is the identity (to 1e-12)."""
        return _is_identity(self.base)

    @property
    def tool_is_identity(self) -> bool:
        """True when ``tool`` is the identity (to 1e-12)."""
        return _is_identity(self.tool)

    @property
    def base_se3(self) -> Any:
        """``base`` as a spatialmath ``SE3``."""
        return _se3(self.base)

    @property
    def tool_se3(self) -> Any:
        """``tool`` as a spatialmath ``SE3``."""
        return _se3(self.tool)

    # -- kinematics -------------------------------------------------------------------
    def fk(self, q: ArrayLike) -> F64:
        """Pose of the tip in the base link frame, ``(..., 4, 4)`` for ``q`` ``(..., n)``."""
        qa = self.row_values(q)
        flat = qa.reshape(-1, len(self.rows))
        T = _b.dh_fk(self.params, self.types, self.convention, self.base, self.tool, flat)
        out: F64 = T.reshape(qa.shape[:-1] + (4, 4))
        return out

    def ik(self, *, tol: float = 1e-9, limits: bool = True) -> AnalyticIK:
        """The closed-form IK solver of this chain ([`AnalyticIK`][urdfkit.ik.AnalyticIK]).

        For a table extracted from a robot (``source_robot`` set) it is the solver
        [`urdfkit.ik.analytic`][urdfkit.ik.analytic] returns for the chain, every solution
        checked by the FK of the URDF (a modified-convention table is extracted again in
        the standard one; a table extracted with ``snap`` solves the snapped geometry
        and keeps only what the unsnapped URDF confirms).  For a table without a robot
        (built by hand, read from JSON, edited) the check is the table's own FK (through
        the URDF chain
        [`to_robot`][urdfkit.dh.to_robot] makes of it); the solver's ``checked_against``
        says which.

        Args:
            tol: The FK check every solution passes (m and rad).
            limits: Drop solutions outside the joint limits (the rows' ``qlim`` for a
                table without a robot).

        Raises:
            NotAnalytic: The chain is not one of the closed-form families.
        """
        solver: AnalyticIK = service("dh_ik")(self, tol=tol, limits=limits)
        return solver

    def link_transforms(self, q: ArrayLike) -> F64:
        """The row transforms A_i(q_i), ``(..., n, 4, 4)``."""
        qa = self.row_values(q)
        n = len(self.rows)
        flat = qa.reshape(-1, n)
        A = _b.dh_matrices(self.params, self.types, self.convention, flat)
        out: F64 = A.reshape(qa.shape[:-1] + (n, 4, 4))
        return out

    # -- renderings ---------------------------------------------------------------------
    def to_ets(self, digits: int = 12) -> str:
        """The chain as an elementary-transform string, Robotics Toolbox style, e.g.
        ``Rz(q1) Tx(1) Rz(q2) Tx(1)``; angles that are simple multiples of pi are
        written as such (``Rx(-pi/2)``), others in radians."""
        return _f.ets(self, digits)

    def __str__(self) -> str:
        return self.to_ets()

    def to_text(self) -> str:
        """A plain-text report: table, base, tool, ETS, verification and notes."""
        return _f.text(self)

    def to_markdown(self) -> str:
        """The table as Markdown."""
        return _f.markdown(self)

    def to_latex(self) -> str:
        """The table as a LaTeX ``tabular``."""
        return _f.latex(self)

    def to_matlab(self) -> str:
        """MATLAB code defining ``dh = [theta d a alpha]``, ``sigma``, ``base``, ``tool``."""
        return _f.matlab(self)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict: convention, rows (joint, type, theta, d, a, alpha, qlim),
        base and tool (4x4 nested lists), ets, max_error, and provenance."""
        err = None if math.isnan(self.max_error) else self.max_error
        return {
            "convention": self.convention,
            "rows": [{"joint": r.joint, "type": r.type, "theta": r.theta, "d": r.d,
                      "a": r.a, "alpha": r.alpha,
                      "qlim": None if r.qlim is None else list(r.qlim),
                      **({} if r.mimic is None else {"mimic": list(r.mimic)})}
                     for r in self.rows],
            "variables": list(self.variables),
            "base": self.base.tolist(),
            "tool": self.tool.tolist(),
            "ets": self.to_ets(),
            "max_error": err,
            "max_error_full": (None if math.isnan(self.max_error_full)
                               else self.max_error_full),
            "n_checked": self.n_checked,
            "robot": self.robot,
            "base_link": self.base_link,
            "tip_link": self.tip_link,
            "snap": self.snap,
            "snap_change": self.snap_change,
            "notes": list(self.notes),
            **({"constants": [list(c) for c in self.constants]} if self.constants else {}),
        }

    def to_json(self, indent: int | None = 2) -> str:
        """[`to_dict`][urdfkit.dh.DHTable.to_dict] as JSON text (one line per row and per matrix row);
        a NaN or infinite value is written as ``null`` (JSON has no such numbers)."""
        data, _ = nulled(self.to_dict())
        if indent is None:
            return json.dumps(data, allow_nan=False)
        pad = " " * indent
        parts = {"rows": data.pop("rows"), "base": data.pop("base"), "tool": data.pop("tool")}
        head = {"convention": data.pop("convention")}
        text = json.dumps({**head, **{k: f"@@{k}@@" for k in parts}, **data}, indent=indent,
                          allow_nan=False)
        for key, items in parts.items():
            inner = f",\n{pad * 2}".join(json.dumps(x, allow_nan=False) for x in items)
            text = text.replace(f'"@@{key}@@"', f"[\n{pad * 2}{inner}\n{pad}]")
        return text

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> DHTable:
        """A table from [`to_dict`][urdfkit.dh.DHTable.to_dict]'s form (``rows`` required; ``convention``,
        ``base`` and ``tool`` optional).

        Raises:
            URDFError: a key is missing or a value has the wrong type.
        """
        try:
            rows = []
            if not isinstance(data["rows"], list):
                raise BadArgumentError("'rows' must be a list of row objects",
                                       code=BAD_DH_TABLE)
            for i, r in enumerate(data["rows"], 1):
                if not isinstance(r, Mapping):
                    raise BadArgumentError(f"row {i}: expected an object with theta, d, a, "
                                           f"alpha, got {r!r}", code=BAD_DH_TABLE)
                kind = str(r.get("type", "R")).upper()
                if kind not in ("R", "P"):
                    raise BadArgumentError(f"row {i}: type must be 'R' or 'P', not {kind!r}",
                                           code=BAD_DH_TABLE)
                lim = r.get("qlim")
                qlim = None if lim is None else (float(lim[0]), float(lim[1]))
                mim = r.get("mimic")
                follows = None if mim is None else (str(mim[0]), float(mim[1]), float(mim[2]))
                rows.append(DHRow(str(r.get("joint", f"joint{i}")), kind,  # type: ignore[arg-type]
                                  float(r.get("theta", 0.0)), float(r.get("d", 0.0)),
                                  float(r.get("a", 0.0)), float(r.get("alpha", 0.0)), qlim,
                                  follows))
                last = rows[-1]
                bad = [k for k, v in (("theta", last.theta), ("d", last.d), ("a", last.a),
                                      ("alpha", last.alpha)) if not math.isfinite(v)]
                if bad:
                    raise BadArgumentError(f"row {i}: {', '.join(bad)} "
                                           f"{'is' if len(bad) == 1 else 'are'} not finite "
                                           "(expected numbers, rad or m)", code=BAD_DH_TABLE)
            conv = data.get("convention", "standard")
            base = np.array(data.get("base", np.eye(4)), dtype=np.float64)
            tool = np.array(data.get("tool", np.eye(4)), dtype=np.float64)
            for key, pose in (("base", base), ("tool", tool)):
                if pose.shape != (4, 4) or not np.isfinite(pose).all():
                    raise BadArgumentError(f"{key!r} must be a 4x4 matrix of finite numbers",
                                           code=BAD_DH_TABLE)
            variables = tuple(str(v) for v in data.get("variables") or ())
            consts = tuple((str(c[0]), float(c[1]), str(c[2]))
                           for c in data.get("constants") or ())
            return cls(tuple(rows), conv, base, tool, robot=data.get("robot"),
                       variables=variables, constants=consts)
        except (KeyError, TypeError, ValueError, IndexError) as err:
            what = f"missing key {err}" if isinstance(err, KeyError) else str(err)
            raise URDFError(f"not a DH table: {what}", code=BAD_DH_TABLE) from None

    @classmethod
    def from_json(cls, text: str) -> DHTable:
        """A table from [`to_json`][urdfkit.dh.DHTable.to_json] text."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise URDFError(f"not a DH table: invalid JSON ({err})", code=BAD_DH_TABLE) from None
        if not isinstance(data, dict):
            raise URDFError("not a DH table: expected a JSON object", code=BAD_DH_TABLE)
        return cls.from_dict(data)

    def to_rtb(self, name: str | None = None) -> Any:
        """A robotics-toolbox-python ``DHRobot`` (``RevoluteDH``/``PrismaticDH`` or the
        ``...MDH`` classes) with offsets, limits, base and tool.

        A ``DHRobot`` has one variable per link, so a coupled table (`coupled`)
        exports every row as a joint of its own, with a ``UserWarning`` naming the rows
        to drive by hand: pass ``table.row_values(q)`` to its ``fkine``.

        Raises:
            MissingExtraError: roboticstoolbox-python is not installed (an ImportError).
        """
        try:
            import roboticstoolbox as rtb
        except ImportError as err:
            raise MissingExtraError("to_rtb() needs roboticstoolbox-python: "
                                    f"{install_hint('rtb')}") from err
        from spatialmath import SE3

        mdh = self.convention == "modified"
        links = []
        cls: Any
        for r in self.rows:
            kw: dict[str, Any] = {"a": r.a, "alpha": r.alpha}
            if r.qlim is not None:
                kw["qlim"] = list(r.qlim)
            if r.type == "R":
                cls = rtb.RevoluteMDH if mdh else rtb.RevoluteDH
                links.append(cls(d=r.d, offset=r.theta, **kw))
            else:
                cls = rtb.PrismaticMDH if mdh else rtb.PrismaticDH
                links.append(cls(theta=r.theta, offset=r.d, **kw))
        if self.coupled:
            import warnings

            rel = "; ".join(f"{r.joint} = {r.mimic[1]:g} * {r.mimic[0]} + {r.mimic[2]:g}"
                            for r in self.rows if r.mimic is not None)
            warnings.warn(f"DHRobot has no coupled joints: each row is a joint of its own "
                          f"({rel}); drive it with table.row_values(q)", UserWarning,
                          stacklevel=2)
        return rtb.DHRobot(links, name=name or self.robot or "dh",
                           base=SE3(np.array(self.base), check=False),
                           tool=SE3(np.array(self.tool), check=False))


# -- extraction ----------------------------------------------------------------------------

def extract_dh(robot: Robot, base: str | None = None, tip: str | None = None, *,
               convention: Convention = "standard", tol: float = 1e-9,
               snap: float | None = None, n_check: int = 200, seed: int = 0,
               mimic: _b.MimicMode = "refuse") -> DHTable:
    """The DH table of the chain from link ``base`` to link ``tip``.

    Args:
        robot: The robot.
        base: The base link; default the root.
        tip: The tip link; default the single leaf below ``base``.
        convention: ``"standard"`` or ``"modified"`` (Craig).
        tol: Relative tolerance of the parallel and intersection tests: axes whose
            directions differ by less than ``tol`` (rad) are parallel, lines closer than
            ``tol`` times the chain's length scale (m, at least 1) meet.  Nearly
            parallel axes whose common normal is too far away to place accurately in
            float64 are treated as parallel too (see docs/dh.md).
        snap: If given, round the chain's URDF origin angles within ``snap`` of a
            multiple of pi/2, and origin offsets and axis components within ``snap``
            of 0, before extracting (real files write pi/2 as 1.5708); the FK change
            this causes is reported as [`DHTable.snap_change`][urdfkit.dh.DHTable].
        n_check: Number of random configurations in the FK check (at least 200), run
            once within the joint ranges and, when some revolute joint's limits span
            less than a turn, once more over full turns.
        seed: Seed of those configurations.
        mimic: What a mimic joint in the chain becomes: ``"refuse"`` (raise, the
            default: either other choice changes what ``q`` means), ``"independent"``
            (a variable of its own, as if it were not a mimic; a note says what it
            follows) or ``"coupled"`` (its row is driven by the leader's variable,
            ``multiplier * q[leader] + offset``; a leader outside the chain becomes a
            variable without a row, see [`DHTable.variables`][urdfkit.dh.DHTable]).

    Raises:
        NotDHExpressible: planar or floating joint in the chain, a mimic joint (with
            ``mimic="refuse"``) or one following a fixed joint, a zero axis,
            no movable joint, ``tip`` not below ``base``, or a branched robot without
            ``tip`` (the message lists the tips); or (code ``dh-ill-conditioned``) no
            table passes the FK check (max error above [`MAX_ERROR`][urdfkit.dh.MAX_ERROR]) because two
            axes are nearly parallel: ``.joints``, ``.angle``, and the ``.snap`` that
            fixes it with its ``.fk_change``.
        UnknownNameError: ``base`` or ``tip`` is not a link.
    """
    if convention not in ("standard", "modified"):
        raise BadArgumentError(f"convention must be 'standard' or 'modified', not "
                               f"{convention!r}", code=BAD_ARGUMENT)
    if not 0 < tol < 1:
        raise BadArgumentError(f"tol must be positive and below 1 (a relative tolerance), "
                               f"got {tol!r}", code=BAD_ARGUMENT)
    if snap is not None and not 0 < snap <= MAX_SNAP:
        raise BadArgumentError(f"snap must be positive and at most {MAX_SNAP} (it rounds "
                               f"angles within snap of k*pi/2 and lengths and axis components "
                               f"within snap of 0), got {snap!r}", code=BAD_ARGUMENT)
    if mimic not in ("refuse", "independent", "coupled"):
        raise BadArgumentError(f"mimic must be 'refuse', 'independent' or 'coupled', not "
                               f"{mimic!r}", code=BAD_ARGUMENT)
    out = _extract(robot, base, tip, convention, tol, snap, n_check, seed, mimic)
    if isinstance(out, DHTable):
        if snap is None:
            out = _with_round_note(robot, out, convention, tol, n_check, seed, mimic)
        object.__setattr__(out, "_source", robot)
        return out
    raise _refusal(robot, out, convention, tol, n_check, seed, mimic)


#: Values this close to a multiple of pi/2 (rad) or to 0 (m), but not within the text
#: forms' 1e-10, are near-round: a file wrote pi/2 as 1.5708, and the table shows it.
NEAR_ROUND_ANGLE = 1e-4
NEAR_ROUND_LENGTH = 1e-6
_SHOWN = 1e-10


def near_round(table: DHTable) -> list[tuple[str, float, float]]:
    """The table's near-round values: ``(where, value, deviation)`` for each angle
    within `NEAR_ROUND_ANGLE` of a multiple of pi/2 and each length within
    `NEAR_ROUND_LENGTH` of 0, but not within 1e-10 (which the text forms already
    show round); base and tool included (their translations and rpy angles)."""
    out: list[tuple[str, float, float]] = []

    def angle(where: str, x: float) -> None:
        dev = x - round(x / (math.pi / 2)) * (math.pi / 2)
        if _SHOWN < abs(dev) <= NEAR_ROUND_ANGLE:
            out.append((where, x, dev))

    def length(where: str, x: float) -> None:
        if _SHOWN < abs(x) <= NEAR_ROUND_LENGTH:
            out.append((where, x, x))

    for i, r in enumerate(table.rows, 1):
        angle(f"row {i} theta", r.theta)
        length(f"row {i} d", r.d)
        length(f"row {i} a", r.a)
        angle(f"row {i} alpha", r.alpha)
    for name, T in (("base", table.base), ("tool", table.tool)):
        for axis, v in zip("xyz", T[:3, 3], strict=True):
            length(f"{name} T{axis}", float(v))
        for axis, v in zip("xyz", matrix_to_rpy(T[:3, :3]), strict=True):
            angle(f"{name} R{axis}", float(v))
    return out


def _is_angle(where: str) -> bool:
    """Whether a `near_round` entry is an angle (rad) rather than a length (m)."""
    return where.endswith(("theta", "alpha")) or " R" in where


def _with_round_note(robot: Robot, table: DHTable, convention: Convention, tol: float,
                     n_check: int, seed: int, mimic: _b.MimicMode) -> DHTable:
    """``table`` with a note on its near-round values, naming the smallest ``snap``
    (tried among the chain's own deviations up to 1e-4) that cleans them and what it
    changes in FK; unchanged when nothing is near-round."""
    found = near_round(table)
    if not found:
        return table

    def shown(where: str, v: float, dev: float) -> str:
        if not _is_angle(where):
            return f"{v:.2g} m"
        if v == dev:
            return f"{dev:.2g} rad"
        return f"{_f.angle(v - dev)} {'+' if dev > 0 else '-'} {abs(dev):.2g} rad"

    what = ", ".join(f"{w} = {shown(w, v, d)}" for w, v, d in found[:6])
    if len(found) > 6:
        what += f" and {len(found) - 6} more"
    chain = _b.build_chain(robot, table.base_link, table.tip_link, None, mimic)
    # Angles off pi/2 cause the small lengths; a snap must reach the angles' deviation.
    angles = [abs(d) for w, _, d in found if _is_angle(w)]
    worst = max(angles or [abs(d) for _, _, d in found])
    tries = [e for e in _snap_candidates(robot, chain)
             if e <= 1.1 * NEAR_ROUND_ANGLE and e >= 0.5 * worst][:3]
    advice = "no snap up to 1e-4 rounds them"
    for eps in tries:
        try:
            got = _extract(robot, table.base_link, table.tip_link, convention, tol, eps,
                           n_check, seed, mimic)
        except NotDHExpressible:  # snapping made the chain inexpressible: try the next
            continue
        if isinstance(got, DHTable) and not near_round(got):
            change = got.snap_change if got.snap_change is not None else 0.0
            advice = (f"snap {eps:g} (--snap {eps:g}; snap={eps:g} in Python) rounds them "
                      f"and moves the FK by up to {change:.2g} (4x4 pose entries, m) from "
                      "this table's, which reproduces the file as written")
            break
    note = (f"near-round values, probably pi/2 or 0 written in few digits: {what}; "
            f"{advice}")
    return replace(table, notes=(*table.notes, note))


@dataclass(slots=True)
class _Failed:
    """An extraction whose table failed the FK check, kept to explain why."""

    chain: _b.Chain
    near: list[_b.Suspect]
    err: float
    Q: F64
    far: bool


def _extract(robot: Robot, base: str | None, tip: str | None, convention: Convention,
             tol: float, snap: float | None, n_check: int, seed: int,
             mimic: _b.MimicMode = "refuse") -> DHTable | _Failed:
    chain = _b.build_chain(robot, base, tip, snap, mimic)
    out = _attempt(robot, chain, _b.construct(chain, convention, tol), convention, snap,
                   n_check, seed)
    if isinstance(out, _Failed) and out.far:
        # The accuracy prediction treated a far-normal pair as parallel and was wrong:
        # place it on its common normal after all (modified tables often allow it).
        again = _attempt(robot, chain, _b.construct(chain, convention, tol, far=False),
                         convention, snap, n_check, seed)
        if isinstance(again, DHTable):
            return again
    return out


def _attempt(robot: Robot, chain: _b.Chain, cons: _b.Construction,
             convention: Convention, snap: float | None, n_check: int,
             seed: int) -> DHTable | _Failed:
    raw = _b.params_from_frames(cons.frames, convention)
    scale = chain.scale
    steps = chain.steps
    rows = tuple(
        DHRow(s.name, s.kind, _b.clean_angle(float(p[0])), _b.clean_length(float(p[1]), scale),
              _b.clean_length(float(p[2]), scale), _b.clean_angle(float(p[3])), s.qlim,
              s.follows)
        for s, p in zip(steps, raw, strict=True))
    kinds = tuple(s.kind for s in steps)
    params = np.array([[r.theta, r.d, r.a, r.alpha] for r in rows])
    base_T = _b.clean_transform(cons.frames[0], scale)
    _, tip_T = chain.frames()
    zero = np.zeros((1, chain.n))
    reach = _b.dh_fk(params, kinds, convention, base_T, np.eye(4), zero)[0]
    tool_T = _b.clean_transform(inverse_transform(reach) @ tip_T, scale)
    # Sample the variables (coupled rows follow theirs), verify within the joint
    # ranges, then over full turns of the revolute joints when that differs.
    lims = [v.qlim for v in chain.variables]
    vkinds = tuple(v.kind for v in chain.variables)
    M, c = chain.coupling()
    n_rand = max(200, n_check)
    V = _b.check_configurations(lims, vkinds, scale, n_rand, seed)
    Q = V @ M.T + c
    got = _b.dh_fk(params, kinds, convention, base_T, tool_T, Q)
    err = float(np.max(np.abs(got - chain.fk(Q))))
    if not err <= MAX_ERROR:
        return _Failed(chain, cons.near, err, Q, cons.far)
    err_full, n_checked = err, Q.shape[0]
    if _b.limited_turn(lims, vkinds):
        Qf = _b.check_configurations(lims, vkinds, scale, n_rand, seed + 1, full=True) @ M.T + c
        full = _b.dh_fk(params, kinds, convention, base_T, tool_T, Qf)
        err_full = max(err, float(np.max(np.abs(full - chain.fk(Qf)))))
        n_checked += Qf.shape[0]
    snap_change = None
    if snap is not None:
        plain = _b.build_chain(robot, chain.base, chain.tip, None, _chain_mode(chain))
        snap_change = float(np.max(np.abs(got - plain.fk(Q))))
        notes = [*cons.notes, f"snapped (eps {snap:g}) the origins or axes of: "
                 + (", ".join(chain.snapped) or "nothing")]
    else:
        notes = cons.notes
    notes = [*notes, *chain.notes]
    return DHTable(rows, convention, base_T, tool_T, tuple(notes), err, n_checked,
                   robot.name, chain.base, chain.tip, snap, snap_change, chain.snapped,
                   err_full, tuple(v.name for v in chain.variables))


def _chain_mode(chain: _b.Chain) -> _b.MimicMode:
    """The mimic mode a chain was built with, as far as it matters for rebuilding it."""
    if any(s.follows is not None for s in chain.steps):
        return "coupled"
    return "independent" if chain.notes else "refuse"


#: The largest ``snap`` a refusal suggests (rad or m): beyond it snapping is editing.
SNAP_LIMIT = 1e-2


def _snap_candidates(robot: Robot, chain: _b.Chain) -> list[float]:
    """Each small deviation in the chain's origins and axes that ``snap`` can round
    (an rpy angle off a multiple of pi/2, an axis component or offset off 0), rounded
    up to two significant digits, ascending."""
    devs: set[float] = set()
    for name in chain.path:
        j = robot.joint(name)
        for v in j.origin.rpy:
            k = round(v / (math.pi / 2))
            devs.add(abs(v - k * (math.pi / 2)))
        devs.update(abs(v) for v in j.origin.xyz)
        raw = j.axis_or_default
        norm = math.hypot(*raw)  # no overflow for huge components
        if norm > 0.0 and math.isfinite(norm):
            devs.update(abs(v / norm) for v in raw)
    out: set[float] = set()
    for d in devs:
        if 0.0 < d <= SNAP_LIMIT:
            step = 10.0 ** (math.floor(math.log10(d)) - 1)
            up = float(f"{math.ceil(d / step) * step:.2g}")
            out.add(up if up >= d else float(f"{up + step:.2g}"))
    return sorted(out)


def _pose_change(A: F64, B: F64) -> tuple[float, float]:
    """Max tip position change (m) and rotation change (rad) between pose batches."""
    dp = float(np.max(np.linalg.norm(A[:, :3, 3] - B[:, :3, 3], axis=-1)))
    R = np.swapaxes(A[:, :3, :3], -1, -2) @ B[:, :3, :3]
    w = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], -1)
    ang = np.arctan2(np.linalg.norm(w, axis=-1) / 2, (np.trace(R, axis1=1, axis2=2) - 1) / 2)
    return dp, float(np.max(ang))


def _refusal(robot: Robot, failed: _Failed, convention: Convention, tol: float,
             n_check: int, seed: int, mimic: _b.MimicMode = "refuse") -> NotDHExpressible:
    """The coded error for a table that failed its FK check: the worst nearly parallel
    pair, and the smallest snap (with its FK change) that makes the chain verify."""
    chain = failed.chain
    snap: float | None = None
    change: tuple[float, float] | None = None
    worst = max(failed.near, key=lambda t: t.predicted) if failed.near else None
    # Rounding values of at most eps turns an axis by at most about 6 eps per joint
    # (three rpy angles, three axis components): smaller snaps cannot remove the tilt.
    least = worst.off / (6 * len(chain.path)) if worst is not None else 0.0
    for eps in [e for e in _snap_candidates(robot, chain) if e >= least][:16]:
        try:
            got = _extract(robot, chain.base, chain.tip, convention, tol, eps, n_check, seed,
                           mimic)
        except NotDHExpressible:
            continue
        if isinstance(got, DHTable):
            snap = eps
            rows_fk = _b.dh_fk(got.params, got.types, convention, got.base, got.tool, failed.Q)
            change = _pose_change(rows_fk, chain.fk(failed.Q))
            break
    what = (f"no DH table of {chain.base!r} -> {chain.tip!r} reproduces the URDF's FK to "
            f"{MAX_ERROR:g} in float64 (the one built is off by {failed.err:.3g})")
    if worst is None:
        return NotDHExpressible(f"{what}: the chain is too ill-conditioned (its origins "
                                f"add up to {chain.scale:.3g} m, which float64 resolves "
                                f"to about {chain.scale * _b._EPS:.2g} m)",
                                snap=snap, fk_change=change, code=DH_ILL_CONDITIONED)
    a, b = worst.joints
    where = f" ({worst.foot:.2g} m away)" if worst.foot > 0 else ""
    return NotDHExpressible(
        f"{what}: the axes of {a!r} and {b!r} are {worst.off:.3g} rad from "
        f"{'anti-' if worst.anti else ''}parallel, too much to treat them as parallel and "
        f"too little to place their common normal{where} accurately",
        joints=(a, b), angle=worst.off, snap=snap, fk_change=change,
        code=DH_ILL_CONDITIONED)


# -- from an ETS string (Corke's DHFactor) ----------------------------------------------------

def _elementary(kind: str, axis: int, value: float) -> F64:
    """Rx/Ry/Rz (rad) or Tx/Ty/Tz (m) as a 4x4 transform."""
    T = np.eye(4)
    if kind == "T":
        T[axis, 3] = value
        return T
    c, s = math.cos(value), math.sin(value)
    i, j = (axis + 1) % 3, (axis + 2) % 3
    T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def _ets_robot(text: str, constants: Mapping[str, float] | None,
               name: str) -> tuple[Robot, dict[str, tuple[float, str]]]:
    """A URDF robot (links ``base``, ``link_<joint>``..., ``tip``) whose chain is the
    ETS string, and the named constants the string uses with their units."""
    from ._ets import parse_ets

    elems = parse_ets(text, constants)
    used: dict[str, tuple[float, str]] = {}
    consts = dict(constants or {})
    T = np.eye(4)
    links = [Link(name="base")]
    joints: list[Joint] = []
    leaders: dict[str, str] = {}
    parent = "base"
    for e in elems:
        for n in e.names:
            used.setdefault(n, (float(consts[n]), "rad" if e.kind == "R" else "m"))
        M = _elementary(e.kind, e.axis, e.const)
        if e.var is None:
            T = T @ M
            continue
        # The constant part of a joint's transform commutes with its motion.
        T = T @ M
        unit = [0.0, 0.0, 0.0]
        unit[e.axis] = 1.0
        mimic: Mimic | None = None
        if e.var not in leaders:
            if abs(abs(e.coef) - 1.0) > 1e-15:
                raise BadArgumentError(
                    f"ETS: column {e.pos + 1}: {e.var} first enters as {e.coef:g}*{e.var}; "
                    f"expected {e.var} or -{e.var} (a multiple is allowed only where a "
                    "variable appears again, as a coupled joint)\n  "
                    f"{text}\n  {' ' * e.pos}^", code=ETS_SYNTAX)
            jname = e.var
            leaders[e.var] = jname
            axis = tuple(math.copysign(v, e.coef) if v else 0.0 for v in unit)
        else:
            k = 2
            while f"{e.var}_{k}" in {j.name for j in joints}:
                k += 1
            jname = f"{e.var}_{k}"
            axis = tuple(unit)
            mimic = Mimic(joint=leaders[e.var], multiplier=e.coef, offset=0.0)
        child = f"link_{jname}"
        jtype = JointType.CONTINUOUS if e.kind == "R" else JointType.PRISMATIC
        joints.append(Joint(name=jname, type=jtype, parent=parent, child=child,
                            origin=_origin_exact(T), axis=(axis[0], axis[1], axis[2]),
                            mimic=mimic))
        links.append(Link(name=child))
        parent = child
        T = np.eye(4)
    joints.append(Joint(name="tip_joint", type=JointType.FIXED, parent=parent, child="tip",
                        origin=_origin_exact(T)))
    links.append(Link(name="tip"))
    return Robot(name=name, links=tuple(links), joints=tuple(joints)), used


def _origin_exact(T: F64) -> Origin:
    """The URDF origin of a transform, every digit kept (no rounding)."""
    r, p, y = (float(v) for v in matrix_to_rpy(T[:3, :3]))
    return Origin(xyz=(float(T[0, 3]), float(T[1, 3]), float(T[2, 3])), rpy=(r, p, y))


def factor(ets: str, constants: Mapping[str, float] | None = None, *,
           convention: Convention = "standard", tol: float = 1e-9,
           snap: float | None = None, n_check: int = 200, seed: int = 0,
           name: str = "ets") -> DHTable:
    """The DH table of a chain written as an elementary-transform string (Corke's
    DHFactor): ``factor("Rz(q1) Tx(L1) Rz(q2) Tx(L2)", {"L1": 1, "L2": 1})``.

    The string is Robotics Toolbox notation (see ``urdfkit.dh._ets``): ``Rx Ry Rz``
    (rad) and ``Tx Ty Tz`` (m) with numbers, ``pi`` expressions, ``90deg``, the named
    ``constants`` and joint variables ``q1, q2, ...``, each entering as ``+q`` or
    ``-q`` plus a constant offset (``q2 + pi/2``); a variable that appears again makes
    a coupled row (``2*q1``).  The chain becomes a URDF robot (a continuous joint per
    rotation variable, a prismatic one per translation variable, the constants folded
    into the joint origins) and goes through [`extract_dh`][urdfkit.dh.extract_dh], so
    the table has base and tool transforms, is verified by FK, and a chain without a
    DH form is refused the same way.  q's entries are the variables in order of first
    appearance.  The text renderings show a parameter equal to a named constant by
    its name (``a = L1``); `DHTable.constants` lists them.

    Args:
        ets: The transform string.
        constants: Values of the names the string uses (m or rad).
        convention: ``"standard"`` or ``"modified"``.
        tol: As for [`extract_dh`][urdfkit.dh.extract_dh].
        snap: As for [`extract_dh`][urdfkit.dh.extract_dh] (origins and axes of the
            chain the string becomes).
        n_check: As for [`extract_dh`][urdfkit.dh.extract_dh].
        seed: As for [`extract_dh`][urdfkit.dh.extract_dh].
        name: The table's robot name.

    Raises:
        BadArgumentError: (code ``ets-syntax``) the string cannot be read: the message
            gives the column and what was expected.
        NotDHExpressible: the chain has no DH table (no joint variable, or nearly
            parallel axes; see [`extract_dh`][urdfkit.dh.extract_dh]).
    """
    if not isinstance(ets, str):
        raise BadArgumentTypeError(f"ets must be a string, not {type(ets).__name__}",
                                   code=BAD_ARGUMENT_TYPE)
    robot, used = _ets_robot(ets, constants, name)
    mode: _b.MimicMode = "coupled" if any(j.mimic for j in robot.joints) else "refuse"
    table = extract_dh(robot, "base", "tip", convention=convention, tol=tol, snap=snap,
                       n_check=n_check, seed=seed, mimic=mode)
    return replace(table, base_link=None, tip_link=None, constants=tuple(
        (k, v, u) for k, (v, u) in used.items()))


# -- and back --------------------------------------------------------------------------------

def _origin(T: F64) -> Origin:
    xyz = tuple(_b.clean_length(float(v), 1.0) for v in T[:3, 3])
    rpy = tuple(_b.clean_angle(float(v)) if abs(float(v)) > 1e-15 else 0.0
                for v in matrix_to_rpy(T[:3, :3]))
    return Origin(xyz=(xyz[0], xyz[1], xyz[2]), rpy=(rpy[0], rpy[1], rpy[2]))


def _elem(kind: str, v: float) -> F64:
    T = np.eye(4)
    c, s = math.cos(v), math.sin(v)
    if kind == "Rz":
        T[:2, :2] = [[c, -s], [s, c]]
    elif kind == "Rx":
        T[1:3, 1:3] = [[c, -s], [s, c]]
    elif kind == "Tz":
        T[2, 3] = v
    else:
        T[0, 3] = v
    return T


def _box_along(t: F64, width: float) -> Visual:
    L = float(np.linalg.norm(t))
    x = t / L
    z = _b._first_perp(x, np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]))
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, t / 2
    return Visual(origin=_origin(T), geometry=Box(size=(L, width, width)),
                  material=Material(name="dh_link"))


def to_robot(table: DHTable, name: str = "dh_robot", *, visuals: bool = True) -> Robot:
    """A URDF robot whose chain ``base_link`` -> ``tool_link`` has the table's FK.

    Links: ``base_link`` -(fixed ``base_joint``: base)-> ``link0`` -(row 1)-> ``link1``
    ... ``link<n>`` -(fixed ``tool_joint``)-> ``tool_link``.  Each movable joint
    moves about (or along) its link frame's z axis, so ``link<i>`` sits on the axis of
    joint i: it is DH frame i in the modified convention; in the standard one it is
    DH frame i-1 turned by theta_i and moved by d_i (the ``Tx(a_i) Rx(alpha_i)`` part
    moves into the next joint's origin).  Revolute rows with limits become revolute
    joints, without them continuous; prismatic rows without limits get +-(the table's
    length scale) because URDF requires prismatic limits.  ``<limit>`` effort and
    velocity are written as 0 (unknown).  A coupled row whose leader is another row
    gets a ``<mimic>`` of that row's joint; one whose leader is outside the chain
    becomes an ordinary joint (the generated robot has no leader to follow).  With
    ``visuals``, each link gets a cylinder along its joint axis and a box to the next
    joint.

    Args:
        table: The DH table (either convention).
        name: The robot's name.
        visuals: Add simple visual geometry.
    """
    std = table.convention == "standard"
    rows = table.rows
    n = len(rows)
    scale = max(1.0, sum(abs(r.a) + abs(r.d) for r in rows))
    taken = {"base_joint", "tool_joint"}
    origins: list[F64] = []
    for i, r in enumerate(rows):
        T = np.eye(4)
        if std:
            if i > 0:
                T = _elem("Tx", rows[i - 1].a) @ _elem("Rx", rows[i - 1].alpha)
            T = T @ _elem("Rz", r.theta) @ _elem("Tz", r.d)
        else:
            T = _elem("Rx", r.alpha) @ _elem("Tx", r.a) @ _elem("Rz", r.theta) @ _elem("Tz", r.d)
        origins.append(T)
    last = np.eye(4)
    if std and n:
        last = _elem("Tx", rows[-1].a) @ _elem("Rx", rows[-1].alpha)
    tool = last @ np.asarray(table.tool)
    lengths = [float(np.linalg.norm(T[:3, 3])) for T in [*origins[1:], tool]]
    nonzero = [v for v in lengths if v > 1e-9]
    radius = 0.08 * (sum(nonzero) / len(nonzero)) if nonzero else 0.05
    radius = float(f"{min(max(radius, 0.005), 0.1 * scale):.2g}")

    link_names = ["base_link", *(f"link{i}" for i in range(n + 1)), "tool_link"]
    nexts = [*origins[1:], tool]  # the next joint's origin in link<i>, i = 1..n
    links: list[Link] = []
    for k, lname in enumerate(link_names):
        vis: list[Visual] = []
        if visuals and 2 <= k <= n + 1:  # link1 .. link<n>
            i = k - 1
            vis.append(Visual(geometry=Cylinder(radius=radius, length=4 * radius),
                              material=Material(name="dh_joint")))
            t = nexts[i - 1][:3, 3]
            if float(np.linalg.norm(t)) > 1e-9:
                vis.append(_box_along(t, radius))
        elif visuals and k == 1 and n and float(np.linalg.norm(origins[0][:3, 3])) > 1e-9:
            vis.append(_box_along(origins[0][:3, 3], radius))
        links.append(Link(name=lname, visuals=tuple(vis)))
    joints = [Joint(name="base_joint", type=JointType.FIXED, parent="base_link",
                    child="link0", origin=_origin(np.asarray(table.base)))]
    renamed = {r.joint: unique_name(r.joint, taken) for r in rows if r.mimic is None}
    for i, (r, T) in enumerate(zip(rows, origins, strict=True), 1):
        jname = renamed[r.joint] if r.mimic is None else unique_name(r.joint, taken)
        mimic = None
        if r.mimic is not None and r.mimic[0] in renamed:
            mimic = Mimic(joint=renamed[r.mimic[0]], multiplier=r.mimic[1], offset=r.mimic[2])
        limit: Limit | None = None
        if r.type == "R":
            jtype = JointType.CONTINUOUS if r.qlim is None else JointType.REVOLUTE
            if r.qlim is not None:
                limit = Limit(lower=r.qlim[0], upper=r.qlim[1], effort=0.0, velocity=0.0)
        else:
            jtype = JointType.PRISMATIC
            lo, hi = r.qlim if r.qlim is not None else (-scale, scale)
            limit = Limit(lower=lo, upper=hi, effort=0.0, velocity=0.0)
        joints.append(Joint(name=jname, type=jtype, parent=f"link{i - 1}", child=f"link{i}",
                            origin=_origin(T), axis=(0.0, 0.0, 1.0), limit=limit,
                            mimic=mimic))
    joints.append(Joint(name="tool_joint", type=JointType.FIXED, parent=f"link{n}",
                        child="tool_link", origin=_origin(tool)))
    materials = (Material(name="dh_joint", rgba=(0.9, 0.45, 0.1, 1.0)),
                 Material(name="dh_link", rgba=(0.6, 0.6, 0.65, 1.0))) if visuals else ()
    return Robot(name=name, materials=materials, links=tuple(links), joints=tuple(joints))


# The Robot method of the same name calls this (urdfkit.model._services).
provide("dh", extract_dh)
