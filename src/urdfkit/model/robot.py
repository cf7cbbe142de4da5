"""`Robot`: the document, its lookups and the convenience methods of the later steps."""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any, Literal, Union

from ..errors import Diagnostic, UnknownNameError
from ._common import _LINE, Attrib
from ._services import service
from ._source import SourceDoc
from .joint import Joint, independent_joints
from .link import Collision, Link, Material, Visual
from .origin import Origin
from .raw import RawElement
from .transmission import Transmission

if TYPE_CHECKING:
    from pathlib import Path

    import numpy as np
    from numpy.typing import ArrayLike, NDArray

    from ..dh import DHTable
    from ..ik import IKResult
    from ..kinematics.forward import QLike
    from ..kinematics.tree import KinematicTree
    from ..resolve import PackageHook

__all__ = ["Robot"]


TopLevel = Union[Material, Link, Joint, Transmission, RawElement]


class _Derived:
    """The slot a [`Robot`][urdfkit.model.Robot] keeps derived data in (name tables, independent joints,
    compiled trees): not a dataclass field, so it is never compared, copied by
    `dataclasses.replace` or pickled, and never stale, since the robot is frozen."""

    __slots__ = ("_cache",)
    _cache: dict[Any, Any]


@dataclass(slots=True, frozen=True, kw_only=True, repr=False)
class Robot(_Derived):
    """A URDF robot: the document model, immutable (edit with `dataclasses.replace`).

    ``materials``, ``links``, ``joints`` and ``transmissions`` keep document order;
    ``extras`` holds every other top-level node (``<gazebo>``, ``ros2_control``,
    comments).  ``layout`` records how these kinds interleave in the file so writing
    reproduces it; it is optional and ignored in comparisons.  ``name`` is None when
    the ``<robot>`` has none.

    Look elements up by name with [`link`][urdfkit.model.Robot.link],
    [`joint`][urdfkit.model.Robot.joint] and [`material`][urdfkit.model.Robot.material]
    (O(1)).  Where the robot came from is kept, not compared, and carried over by
    `dataclasses.replace`: ``diagnostics`` (what the parser found), ``source``
    (the file), ``packages`` (the ``{package: directory}`` map it was loaded with, as
    pairs; see [`package_map`][urdfkit.model.Robot.package_map]) and ``display_source`` (the name
    diagnostics give for xacro-expanded text, whose lines are not the file's).
    """

    name: str | None
    version: str | None = None
    materials: tuple[Material, ...] = ()
    links: tuple[Link, ...] = ()
    joints: tuple[Joint, ...] = ()
    transmissions: tuple[Transmission, ...] = ()
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    namespaces: tuple[tuple[str | None, str], ...] = ()
    layout: str | None = field(default=None, compare=False, repr=False)
    diagnostics: tuple[Diagnostic, ...] = field(default=(), compare=False, repr=False)
    source: str | None = field(default=None, compare=False, repr=False)
    packages: tuple[tuple[str, str], ...] = field(default=(), compare=False, repr=False)
    display_source: str | None = field(default=None, compare=False, repr=False)
    line: int | None = _LINE
    #: The text the robot was read from (format-preserving writing; see docs/writing.md).
    _doc: SourceDoc | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        _set = object.__setattr__
        for attr in ("materials", "links", "joints", "transmissions", "extras", "diagnostics"):
            value = getattr(self, attr)
            if not isinstance(value, tuple):
                _set(self, attr, tuple(value))
        packages: Any = self.packages
        if not isinstance(packages, tuple):  # a {package: directory} mapping
            items = packages.items() if hasattr(packages, "items") else packages
            _set(self, "packages", tuple((str(k), os.fspath(v)) for k, v in items))
        _set(self, "_cache", {})

    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]:
        # The fields only: derived data is rebuilt on demand, so a pickle stays small.
        # (A __reduce__ rather than __getstate__, which dataclasses replaces on 3.10.)
        return (_unpickle_robot, ({f.name: getattr(self, f.name) for f in fields(self)},))

    def __repr__(self) -> str:
        # A summary: the full dataclass repr of a real robot runs to hundreds of kilobytes.
        version = f", version={self.version!r}" if self.version is not None else ""
        src = f", source={self.source!r}" if self.source else ""
        return (f"Robot(name={self.name!r}{version}, links={len(self.links)}, "
                f"joints={len(self.joints)}, dof={self.dof}, materials={len(self.materials)}, "
                f"transmissions={len(self.transmissions)}, extras={len(self.extras)}{src})")

    @property
    def package_map(self) -> dict[str, str]:
        """The package map it was loaded with, ``{package: directory}`` (a copy)."""
        return dict(self.packages)

    # -- lookups -------------------------------------------------------------
    def _lookup(self, kind: str, items: tuple[Any, ...]) -> dict[str, Any]:
        table: dict[str, Any] | None = self._cache.get(kind)
        if table is None:
            table = {}
            for item in items:
                if item.name is not None:
                    table.setdefault(item.name, item)
            self._cache[kind] = table
        return table

    def link(self, name: str) -> Link:
        """The link called ``name``.

        Raises [`UnknownNameError`][urdfkit.errors.UnknownNameError] (a KeyError) if there is none.
        """
        try:
            found: Link = self._lookup("link", self.links)[name]
        except KeyError:
            raise UnknownNameError("link", name, [x.name for x in self.links]) from None
        return found

    def joint(self, name: str) -> Joint:
        """The joint called ``name``.

        Raises [`UnknownNameError`][urdfkit.errors.UnknownNameError] (a KeyError) if there is none.
        """
        try:
            found: Joint = self._lookup("joint", self.joints)[name]
        except KeyError:
            raise UnknownNameError("joint", name, [x.name for x in self.joints]) from None
        return found

    def material(self, name: str) -> Material:
        """The top-level material called ``name``.

        Raises [`UnknownNameError`][urdfkit.errors.UnknownNameError] if there is none.
        """
        try:
            found: Material = self._lookup("material", self.materials)[name]
        except KeyError:
            names = [m.name for m in self.materials if m.name is not None]
            raise UnknownNameError("material", name, names) from None
        return found

    def has_link(self, name: str) -> bool:
        """Whether a link called ``name`` exists."""
        return name in self._lookup("link", self.links)

    def has_joint(self, name: str) -> bool:
        """Whether a joint called ``name`` exists."""
        return name in self._lookup("joint", self.joints)

    @property
    def link_names(self) -> tuple[str, ...]:
        """Link names in document order."""
        return tuple(x.name for x in self.links)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names in document order."""
        return tuple(x.name for x in self.joints)

    # -- structure -------------------------------------------------------------
    @property
    def roots(self) -> tuple[str, ...]:
        """Links that are no joint's child, in document order (a valid robot has one)."""
        children = {j.child for j in self.joints}
        return tuple(x.name for x in self.links if x.name not in children)

    @property
    def root(self) -> str | None:
        """The root link: the first link that is no joint's child (None if there is none)."""
        roots = self.roots
        return roots[0] if roots else None

    @property
    def leaves(self) -> tuple[str, ...]:
        """Links that are no joint's parent, in document order."""
        parents = {j.parent for j in self.joints}
        return tuple(x.name for x in self.links if x.name not in parents)

    @property
    def actuated_joints(self) -> tuple[Joint, ...]:
        """The joints that take configuration values, in [`joint_order`][urdfkit.model.Robot.joint_order]."""
        own = self._independent()
        return tuple(j for j in self.joints if j.name in own)

    @property
    def joint_order(self) -> tuple[str, ...]:
        """Names of the actuated joints, in document order: the order of ``q``.

        A joint is actuated when it is not fixed and does not mimic another joint
        of this robot (a mimic of a missing joint, or of itself, moves on its own).
        """
        return tuple(j.name for j in self.actuated_joints)

    @property
    def dof(self) -> int:
        """Length of a configuration vector: 1 per revolute, continuous or prismatic
        joint, 3 per planar and 7 per floating joint (xyz + quaternion)."""
        return sum(j.type.nq for j in self.actuated_joints)

    def _independent(self) -> frozenset[str]:
        names: frozenset[str] | None = self._cache.get("independent")
        if names is None:
            names = self._cache["independent"] = independent_joints(self.joints)
        return names

    # -- iteration helpers ------------------------------------------------------
    def iter_geometry(self) -> Iterator[tuple[Link, Visual | Collision]]:
        """Every visual and collision with its link, in document order."""
        for lk in self.links:
            for v in lk.visuals:
                yield lk, v
            for c in lk.collisions:
                yield lk, c

    # -- writing, paths, kinematics (thin wrappers over later pipeline steps) ------
    # Each later step registers its function in `_services` when it is imported, so
    # the model imports none of them (docs/architecture.md).
    def to_xml(self) -> str:
        """The robot as URDF text (see [`urdfkit.dumps`][urdfkit.write.dumps])."""
        text: str = service("dumps")(self)
        return text

    def resolve(self, filename: str, *,
                packages: Mapping[str, str | os.PathLike[str]] | None = None,
                hook: PackageHook | None = None, must_exist: bool = True) -> Path:
        """Resolve a mesh or texture filename to a path (see [`urdfkit.resolve`][urdfkit.resolve])."""
        path: Path = service("resolve")(self, filename, packages=packages, hook=hook,
                                        must_exist=must_exist)
        return path

    def tree(self, *, strict: bool = False) -> KinematicTree:
        """The compiled kinematic tree, built once per robot (the robot is immutable)."""
        key = ("tree", strict)
        tree: KinematicTree | None = self._cache.get(key)
        if tree is None:
            tree = self._cache[key] = service("tree")(self, strict=strict)
        return tree

    def fk(self, q: QLike = None, link: str | None = None, *,
           base: str | None = None) -> NDArray[np.float64]:
        """Forward kinematics: link poses ``(..., n_links, 4, 4)``, or ``(..., 4, 4)`` with
        ``link`` (metres); see [`urdfkit.kinematics.fk`][urdfkit.kinematics.forward.fk]."""
        poses: NDArray[np.float64] = service("fk")(self.tree(), q, link, base=base)
        return poses

    def jacobian(self, q: QLike, link: str, *,
                 frame: Literal["world", "local"] = "world") -> NDArray[np.float64]:
        """Geometric Jacobian ``(..., 6, nv)`` of ``link``, rows (v; omega); see
        [`urdfkit.kinematics.jacobian`][urdfkit.kinematics.forward.jacobian]."""
        J: NDArray[np.float64] = service("jacobian")(self.tree(), q, link, frame=frame)
        return J

    def ik(self, target: Any = None, link: str | None = None, *,
           targets: Mapping[str, Any] | None = None, q0: Any = None,
           mode: Literal["pose", "position"] = "pose",
           weights: float | Mapping[str, float] | None = None, tol_pos: float = 1e-6,
           tol_rot: float = 1e-6, max_iter: int = 30, restarts: int = 50,
           seed: int | np.random.Generator | None = None, base: str | None = None,
           free: Sequence[str] | str | None = None,
           locked: Sequence[str] | str | None = None,
           analytic: bool | None = None) -> IKResult:
        """Inverse kinematics for one target (4, 4) or a batch (..., 4, 4) (metres); see
        [`urdfkit.ik.ik`][urdfkit.ik.ik]."""
        result: IKResult = service("ik")(self.tree(), target, link, targets=targets, q0=q0,
                                         mode=mode, weights=weights, tol_pos=tol_pos,
                                         tol_rot=tol_rot, max_iter=max_iter,
                                         restarts=restarts, seed=seed, base=base,
                                         free=free, locked=locked, analytic=analytic)
        return result

    def dh(self, base: str | None = None, tip: str | None = None, *,
           convention: Literal["standard", "modified"] = "standard", tol: float = 1e-9,
           snap: float | None = None, n_check: int = 200, seed: int = 0,
           mimic: Literal["refuse", "independent", "coupled"] = "refuse") -> DHTable:
        """Denavit-Hartenberg table of the chain from ``base`` to ``tip``; see
        [`urdfkit.dh.extract_dh`][urdfkit.dh.extract_dh]."""
        table: DHTable = service("dh")(self, base, tip, convention=convention, tol=tol,
                                       snap=snap, n_check=n_check, seed=seed, mimic=mimic)
        return table

    # -- editing (urdfkit.edit): each returns a new robot -------------------------------
    def replace_joint(self, name: str, /, **changes: Any) -> Robot:
        """The robot with joint ``name`` changed by ``dataclasses.replace``; see
        [`urdfkit.edit.replace_joint`][urdfkit.edit.replace_joint]."""
        out: Robot = service("replace_joint")(self, name, **changes)
        return out

    def replace_link(self, name: str, /, **changes: Any) -> Robot:
        """The robot with link ``name`` changed; see
        [`urdfkit.edit.replace_link`][urdfkit.edit.replace_link]."""
        out: Robot = service("replace_link")(self, name, **changes)
        return out

    def add_link(self, link: Link, joint: Joint) -> Robot:
        """The robot with ``link`` added through ``joint``; see
        [`urdfkit.edit.add_link`][urdfkit.edit.add_link]."""
        out: Robot = service("add_link")(self, link, joint)
        return out

    def remove_subtree(self, link: str) -> Robot:
        """The robot without ``link`` and what is below it; see
        [`urdfkit.edit.remove_subtree`][urdfkit.edit.remove_subtree]."""
        out: Robot = service("remove_subtree")(self, link)
        return out

    def rename(self, old: str, new: str, *,
               kind: Literal["link", "joint"] | None = None) -> Robot:
        """The robot with ``old`` renamed everywhere; see [`urdfkit.edit.rename`][urdfkit.edit.rename]."""
        out: Robot = service("rename")(self, old, new, kind=kind)
        return out

    def prefix(self, p: str) -> Robot:
        """The robot with ``p`` before every name; see [`urdfkit.edit.prefix`][urdfkit.edit.prefix]."""
        out: Robot = service("prefix")(self, p)
        return out

    def attach(self, other: Robot, at_link: str, *, origin: Origin | ArrayLike | None = None,
               prefix: str = "", joint_name: str | None = None) -> Robot:
        """The robot with ``other`` fixed to ``at_link``; see [`urdfkit.edit.attach`][urdfkit.edit.attach]."""
        out: Robot = service("attach")(self, other, at_link, origin=origin, prefix=prefix,
                                       joint_name=joint_name)
        return out

    def subtree(self, root_link: str) -> Robot:
        """The part from ``root_link`` down; see [`urdfkit.edit.subtree`][urdfkit.edit.subtree]."""
        out: Robot = service("subtree")(self, root_link)
        return out

    def reroot(self, link: str, *, keep_axes: bool = False) -> Robot:
        """The robot with ``link`` as root; see [`urdfkit.edit.reroot`][urdfkit.edit.reroot]."""
        out: Robot = service("reroot")(self, link, keep_axes=keep_axes)
        return out

    def merge_fixed(self, keep: Iterable[str] = ()) -> Robot:
        """The robot with fixed-joint links lumped; see
        [`urdfkit.edit.merge_fixed`][urdfkit.edit.merge_fixed]."""
        out: Robot = service("merge_fixed")(self, keep)
        return out

    def scale(self, factor: float, *, masses: bool = False) -> Robot:
        """The robot ``factor`` times bigger; see [`urdfkit.edit.scale`][urdfkit.edit.scale]."""
        out: Robot = service("scale")(self, factor, masses=masses)
        return out


def _unpickle_robot(values: dict[str, Any]) -> Robot:
    """A pickled [`Robot`][urdfkit.model.Robot] from its fields (see ``Robot.__reduce__``)."""
    return Robot(**values)
