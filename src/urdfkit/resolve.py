"""Resolve mesh and texture filenames to files, without ROS.

A filename in a URDF is one of ``package://pkg/rest``, ``file:///abs/path``,
an absolute path, or a path relative to the URDF file's folder.  ``package://``
names are found, in this order, through an explicit ``{package: directory}``
mapping, a user hook, ``ROS_PACKAGE_PATH``, ``AMENT_PREFIX_PATH``
(``<prefix>/share/<pkg>``), and finally by walking up from the URDF file: a folder
on the way (or a sub-folder of one) counts when its ``package.xml`` names that package,
and a folder on the way up counts when it is named for the package.

Resolution is confined: the ``rest`` of ``package://pkg/rest`` is percent-decoded once
and must stay inside the package's folder once symlinks and ``..`` are followed
(``path-escape`` otherwise); a name no file system could hold (a component over 255
bytes, a NUL) is ``bad-path``, never an ``OSError``.  docs/trust.md has the rules.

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

from .errors import BAD_PATH, CODES, PATH_ESCAPE, Diagnostic, ResolveError
from .model._services import provide

if TYPE_CHECKING:
    from .model import Robot

__all__ = ["PackageResolver", "find_package", "missing_files", "resolve_for_robot", "resolve_uri"]

#: A hook maps a package name to its directory, or returns None to pass.
PackageHook = Callable[[str], "str | os.PathLike[str] | None"]

_PKG_NAME = re.compile(r"<name>\s*([^<\s]+)\s*</name>")


#: The most of a package.xml that is read for its <name> (real ones are a few kB).
_PACKAGE_XML_BYTES = 1 << 16
#: The longest file-name component POSIX file systems (and NTFS, in UTF-16) hold.
_NAME_MAX = 255


def _package_xml_name(folder: Path) -> str | None:
    """The <name> of ``folder``'s package.xml: a regular file, read bounded (a named pipe
    or a device there is never opened for reading)."""
    import stat

    path = folder / "package.xml"
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return None
        with open(path, "rb") as fh:
            text = fh.read(_PACKAGE_XML_BYTES).decode("utf-8", errors="replace")
    except (OSError, ValueError):
        return None
    m = _PKG_NAME.search(text)
    return m.group(1) if m else None


def _is_dir(path: Path) -> bool:
    try:
        return path.is_dir()
    except (OSError, ValueError):  # a name too long, a NUL: no such folder
        return False


def _bad_name(text: str) -> str | None:
    """Why ``text`` cannot name a file (None when it can): a NUL, a component longer
    than 255 bytes, or characters the file system encoding cannot hold."""
    if "\x00" in text:
        return "it holds a NUL character"
    try:
        raw = os.fsencode(text)
    except UnicodeError:
        return "it holds characters the file system encoding cannot hold"
    for part in raw.replace(b"\\", b"/").split(b"/"):
        if len(part) > _NAME_MAX:
            return (f"a component is {len(part)} bytes long, more than the {_NAME_MAX} "
                    "a file system holds")
    return None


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
        for cand, _ in self._candidates(name):
            yield cand

    def _candidates(self, name: str) -> Iterator[tuple[Path, str]]:
        """(directory, how it was found): ``given`` (mapping, hook), ``env``, ``above``
        (a folder the walk up passes) or ``beside`` (a sub-folder of one)."""
        if name in self.packages:
            yield Path(self.packages[name]), "given"
            return
        if self.hook is not None:
            found = self.hook(name)
            if found is not None:
                yield Path(found), "given"
        if self.use_env:
            for entry in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep):
                if entry:
                    base = Path(entry)
                    yield base / name, "env"
                    yield base, "env"
            for entry in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
                if entry:
                    yield Path(entry) / "share" / name, "env"
        if self.search_from is not None:
            start = Path(self.search_from).resolve()
            for folder in [start, *start.parents]:
                yield folder, "above"
                yield folder / name, "beside"

    def tried(self, name: str) -> list[str]:
        """Where [`find`][urdfkit.resolve.PackageResolver.find] looks for ``name`` (for error messages)."""
        return [str(p) for p in self.candidates(name)]

    def find(self, name: str) -> Path | None:
        """The directory of package ``name``, or None."""
        if _bad_package(name) is not None:
            return None
        for cand, how in self._candidates(name):
            if self._accepts(name, cand, how):
                return cand
        return None

    def accepts(self, name: str, cand: Path) -> bool:
        """Whether directory ``cand`` is package ``name``.

        An explicitly mapped directory always is; otherwise the directory must exist and
        declare that name in its ``package.xml``, or be named so and be either a
        ``ROS_PACKAGE_PATH``/``AMENT_PREFIX_PATH`` entry (ament's ``share/<pkg>``) or a
        folder the walk up from ``search_from`` passes through.  A folder of that name
        merely beside the walk (``/etc`` for ``package://etc/passwd``) is not.
        """
        if _bad_package(name) is not None:
            return False
        return any(c == cand and self._accepts(name, c, how)
                   for c, how in self._candidates(name))

    def _accepts(self, name: str, cand: Path, how: str) -> bool:
        if how == "given":  # the caller's answer is trusted as it is
            return _is_dir(cand)
        if not _is_dir(cand):
            return False
        if how in ("env", "above") and cand.name == name:
            return True
        return _package_xml_name(cand) == name


def _named_beside(name: str, start: str | os.PathLike[str]) -> Path | None:
    """The first folder named ``name`` beside the walk up from ``start`` (package.xml or
    not), for xacro's ``$(find)`` only: a xacro file is trusted code anyway, and
    data sets such as rtb-data ship their xacro packages without a package.xml."""
    if _bad_package(name) is not None:
        return None
    here = Path(start).resolve()
    for folder in [here, *here.parents]:
        if _is_dir(folder / name):
            return folder / name
    return None


def _bad_package(name: str) -> str | None:
    """Why ``name`` cannot be a ROS package name (None when it can)."""
    if not name or name in (".", "..") or any(c in name for c in "/\\\x00"):
        return f"{name!r} is not a package name"
    return _bad_name(name)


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
        rest = unquote(rest.replace("\\", "/"))  # decoded once: %252e stays %2e
        if "/" not in rest:
            raise ResolveError(f"{uri!r}: expected package://<package>/<path>", ())
        pkg, sub = rest.split("/", 1)
        why = _bad_package(pkg) or _bad_name(sub)
        if why is not None:
            raise ResolveError(f"{uri!r}: cannot name a file: {why}", (), code=BAD_PATH)
        if Path(sub).is_absolute() or sub.startswith("/"):
            raise ResolveError(f"{uri!r}: the path inside package {pkg!r} is absolute "
                               f"({sub!r}); it must stay inside the package's folder",
                               (), code=PATH_ESCAPE)
        for cand, how in resolver._candidates(pkg):
            if resolver._accepts(pkg, cand, how):
                path = _inside(uri, pkg, cand, sub)
                tried.append(str(path))
                if not must_exist or _exists(path):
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
        raw = local
    else:
        raw = unquote(text) if "%" in text else text
    why = _bad_name(raw)
    if why is not None:
        raise ResolveError(f"{uri!r}: cannot name a file: {why}", (), code=BAD_PATH)
    if "\\" in raw and not _exists(Path(raw)):
        raw = raw.replace("\\", "/")
    path = Path(raw)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    tried.append(str(path))
    if must_exist and not _exists(path):
        raise ResolveError(f"{uri!r}: no file at {str(path)!r}", tuple(tried))
    return path


def _exists(path: Path) -> bool:
    try:
        return path.exists()
    except (OSError, ValueError):  # too long a path in all, a loop of symlinks
        return False


def _inside(uri: str, pkg: str, root: Path, sub: str) -> Path:
    """``root / sub``, or a ``path-escape`` ResolveError when it leaves ``root`` once
    ``..`` and symlinks are followed (real paths compared)."""
    path = root / sub
    real = str(path)
    try:
        real_root = os.path.realpath(root)
        real = os.path.realpath(path)
        inside = os.path.commonpath([real_root, real]) == real_root
    except (OSError, ValueError):
        inside = False
    if not inside:
        raise ResolveError(f"{uri!r}: resolves to {real!r}, outside package {pkg!r} "
                           f"({str(root)!r}); a package:// path must stay inside its "
                           "package (no .., %2e%2e or symlinks out)", (str(path),),
                           code=PATH_ESCAPE)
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
            code = err.code or "unresolved-path"
            out.append(Diagnostic(code, CODES[code].severity, f"{err}{where}", src, line,
                                  path))
    return out


# The Robot method of the same name calls this (urdfkit.model._services).
provide("resolve", resolve_for_robot)
