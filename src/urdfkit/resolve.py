"""Resolve mesh and texture filenames to files, without ROS.

A filename in a URDF is one of ``package://pkg/rest``, ``file:///abs/path``,
an absolute path, or a path relative to the URDF file's folder.  ``package://``
names are found, in this order, through an explicit ``{package: directory}``
mapping, a user hook, ``ROS_PACKAGE_PATH``, ``AMENT_PREFIX_PATH``
(``<prefix>/share/<pkg>``), and finally by walking up from the URDF file to a
folder with a ``package.xml`` naming that package (or a folder of that name).

Parsing never resolves anything: resolution happens when it is asked for, and
environment variables are read at that moment, not at import.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING
from urllib.parse import unquote, urlsplit

from .errors import CODES, Diagnostic, ResolveError
from .model._services import provide

if TYPE_CHECKING:
    from .model import Robot

__all__ = ["PackageResolver", "find_package", "missing_files", "resolve_for_robot", "resolve_uri"]

#: A hook maps a package name to its directory, or returns None to pass.
PackageHook = Callable[[str], "str | os.PathLike[str] | None"]

_PKG_NAME = re.compile(r"<name>\s*([^<\s]+)\s*</name>")


def _package_xml_name(folder: Path) -> str | None:
    try:
        text = (folder / "package.xml").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return None
    m = _PKG_NAME.search(text)
    return m.group(1) if m else None


@dataclass(slots=True)
class PackageResolver:
    """Finds ROS packages by name, the way ``rospack``/``ament_index`` would.

    Args:
        packages: Explicit ``{package: directory}`` mapping; it wins over everything.
        hook: Called with a package name when the mapping lacks it.
        use_env: Consult ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``.
        search_from: A file or folder to walk up from, looking for the package.
    """

    packages: Mapping[str, str | os.PathLike[str]] = field(default_factory=dict)
    hook: PackageHook | None = None
    use_env: bool = True
    search_from: str | os.PathLike[str] | None = None

    def candidates(self, name: str) -> Iterator[Path]:
        """Every directory that could be package ``name``, in search order.

        An explicit mapping is authoritative: a mapped package is looked for nowhere else.
        """
        if name in self.packages:
            yield Path(self.packages[name])
            return
        if self.hook is not None:
            found = self.hook(name)
            if found is not None:
                yield Path(found)
        if self.use_env:
            for entry in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep):
                if entry:
                    base = Path(entry)
                    yield base / name
                    yield base
            for entry in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
                if entry:
                    yield Path(entry) / "share" / name
        if self.search_from is not None:
            start = Path(self.search_from).resolve()
            for folder in [start, *start.parents]:
                yield folder
                yield folder / name

    def tried(self, name: str) -> list[str]:
        """Where [`find`][urdfkit.resolve.PackageResolver.find] looks for ``name`` (for error messages)."""
        return [str(p) for p in self.candidates(name)]

    def find(self, name: str) -> Path | None:
        """The directory of package ``name``, or None."""
        for cand in self.candidates(name):
            if self.accepts(name, cand):
                return cand
        return None

    def accepts(self, name: str, cand: Path) -> bool:
        """Whether directory ``cand`` is package ``name``.

        An explicitly mapped directory always is; otherwise the directory must exist and
        either be named so (as ament's ``share/<pkg>`` folders are) or declare that name in
        its ``package.xml``.
        """
        if name in self.packages and cand == Path(self.packages[name]):
            return cand.is_dir()
        if self.hook is not None:
            hooked = self.hook(name)
            if hooked is not None and Path(hooked) == cand:
                return cand.is_dir()  # the hook's answer is trusted like a mapping
        if not cand.is_dir():
            return False
        return cand.name == name or _package_xml_name(cand) == name


def find_package(name: str, *, packages: Mapping[str, str | os.PathLike[str]] | None = None,
                 search_from: str | os.PathLike[str] | None = None) -> Path | None:
    """The directory of ROS package ``name`` (see
    [`PackageResolver`][urdfkit.resolve.PackageResolver]), or None."""
    return PackageResolver(packages=dict(packages or {}), search_from=search_from).find(name)


def resolve_uri(uri: str, *, base_dir: str | os.PathLike[str] | None = None,
                resolver: PackageResolver | None = None, must_exist: bool = True) -> Path:
    """Resolve a URDF filename to a local path.

    Args:
        uri: ``package://pkg/rest``, ``file://...``, an absolute or a relative path
            (Windows backslashes and percent-encoding are accepted).
        base_dir: The folder relative paths are taken from (the URDF's folder).
        resolver: How packages are found; by default the environment and a walk up
            from ``base_dir``.
        must_exist: Raise when the file does not exist.

    Raises:
        ResolveError: The path cannot be resolved; ``.tried`` lists where it looked.
    """
    if resolver is None:
        resolver = PackageResolver(search_from=base_dir)
    text = uri.strip()
    tried: list[str] = []
    if text.startswith("package://"):
        rest = text[len("package://"):].lstrip("/")
        rest = unquote(rest.replace("\\", "/"))
        if "/" not in rest:
            raise ResolveError(f"{uri!r}: expected package://<package>/<path>", ())
        pkg, sub = rest.split("/", 1)
        for cand in resolver.candidates(pkg):
            if resolver.accepts(pkg, cand):
                path = cand / sub
                tried.append(str(path))
                if not must_exist or path.exists():
                    return path
            else:
                tried.append(str(cand))
        raise ResolveError(f"{uri!r}: package {pkg!r} not found or file missing (give "
                           f"packages={{{pkg!r}: DIR}}, or set ROS_PACKAGE_PATH)",
                           tuple(tried))
    if text.startswith(("http://", "https://", "model://")):
        raise ResolveError(f"{uri!r}: {text.split(':', 1)[0]}:// filenames are not resolved "
                           "(expected package://, file:// or a path)", ())
    if text.startswith("file://"):
        parts = urlsplit(text)
        local = unquote(parts.path)
        if parts.netloc and parts.netloc != "localhost":
            local = f"//{parts.netloc}{local}"
        if re.match(r"^/[A-Za-z]:[/\\]", local):
            local = local[1:]
        path = Path(local)
    else:
        raw = unquote(text) if "%" in text else text
        if "\\" in raw and not Path(raw).exists():
            raw = raw.replace("\\", "/")
        path = Path(raw)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    tried.append(str(path))
    if must_exist and not path.exists():
        raise ResolveError(f"{uri!r}: no file at {str(path)!r}", tuple(tried))
    return path


def _robot_resolver(robot: Robot, packages: Mapping[str, str | os.PathLike[str]] | None,
                    hook: PackageHook | None) -> tuple[PackageResolver, Path | None]:
    base_dir = Path(robot.source).parent if robot.source and not robot.source.startswith("<") \
        else None
    stored = robot.package_map
    merged = {**stored, **(packages or {})}
    return PackageResolver(packages=merged, hook=hook, search_from=base_dir), base_dir


def resolve_for_robot(robot: Robot, filename: str, *,
                      packages: Mapping[str, str | os.PathLike[str]] | None = None,
                      hook: PackageHook | None = None, must_exist: bool = True) -> Path:
    """Resolve ``filename`` as it appears in ``robot`` (relative to its file)."""
    resolver, base_dir = _robot_resolver(robot, packages, hook)
    return resolve_uri(filename, base_dir=base_dir, resolver=resolver, must_exist=must_exist)


def missing_files(robot: Robot, *, packages: Mapping[str, str | os.PathLike[str]] | None = None,
                  hook: PackageHook | None = None) -> list[Diagnostic]:
    """One ``unresolved-path`` diagnostic per mesh or texture that does not resolve."""
    from .model import Mesh

    resolver, base_dir = _robot_resolver(robot, packages, hook)
    src = robot.display_source or robot.source or "<robot>"
    out: list[Diagnostic] = []
    seen: set[str] = set()
    entries: list[tuple[str, int | None, str]] = []
    for lk, g in robot.iter_geometry():
        geom = g.geometry
        kind = "visual" if hasattr(g, "material") else "collision"
        if isinstance(geom, Mesh) and geom.filename:
            entries.append((geom.filename, geom.line,
                            f"/robot/link[@name={lk.name!r}]/{kind}/geometry/mesh/@filename"))
        mat = getattr(g, "material", None)
        if mat is not None and mat.texture:
            entries.append((mat.texture, mat.line,
                            f"/robot/link[@name={lk.name!r}]/visual/material/texture/@filename"))
    for m in robot.materials:
        if m.texture:
            entries.append((m.texture, m.line, f"/robot/material[@name={m.name!r}]/texture"))
    for fn, line, path in entries:
        if fn in seen:
            continue
        seen.add(fn)
        try:
            resolve_uri(fn, base_dir=base_dir, resolver=resolver)
        except ResolveError as err:
            where = f"; looked in {', '.join(err.tried[:4])}" if err.tried else ""
            out.append(Diagnostic("unresolved-path", CODES["unresolved-path"].severity,
                                  f"{err}{where}", src, line, path))
    return out


# The Robot method of the same name calls this (urdfkit.model._services).
provide("resolve", resolve_for_robot)
