"""URDF text -> [`Robot`][urdfkit.model.Robot]: ``load`` and ``loads``.

Parsing is lenient by default: whatever can be typed loads, and every problem
becomes a located [`Diagnostic`][urdfkit.errors.Diagnostic].  Only what the kinematic
structure cannot do without (malformed XML, a root that is not ``<robot>``, an
unknown joint type, a bad number in a joint's origin, axis, limit or mimic, duplicate
link or joint names, an unsupported version) raises [`URDFError`][urdfkit.errors.URDFError],
carrying every diagnostic of the document; a bad value elsewhere keeps its element
as written (docs/errors.md, "What can be fatal").  ``strict=True`` raises on any
diagnostic.

The pipeline: `urdfkit.parse._xml` (hardened lxml) turns the bytes into an element
tree, `urdfkit.parse._build` and `urdfkit.parse._fast` turn its elements into
model objects, reading every value through `urdfkit.parse._reader` (which reports
where each problem is), `urdfkit.parse.validate` checks the whole document, and this module
applies the policy (warn, or raise).
"""

from __future__ import annotations

import gc
import io
import os
import re
import threading
import warnings
from typing import IO, Any, cast

from lxml import etree

from ..errors import (
    BAD_ARGUMENT,
    BAD_ARGUMENT_TYPE,
    BadArgumentError,
    BadArgumentTypeError,
    Diagnostic,
    Severity,
    URDFError,
    URDFWarning,
)
from ..model import Robot
from ..model._services import provide
from ..model._source import SourceDoc
from . import _xml
from ._build import SUPPORTED_VERSIONS, _Parser
from ._reader import _Fatal
from ._xacro import DEFAULT_MEMORY, DEFAULT_TIMEOUT, expand_xacro, expand_xacro_text
from .validate import validate_robot

__all__ = ["SUPPORTED_VERSIONS", "check", "load", "loads", "parse_element"]

PathLike = str | os.PathLike[str]


def parse_element(root: etree._Element, source: str = "<string>",
                  doc: _xml.SourceDocument | None = None) -> tuple[Robot | None,
                                                                   list[Diagnostic]]:
    """Build a Robot from an lxml ``<robot>`` element; returns (robot or None, diagnostics).

    ``doc`` is the document ``root`` was parsed from by `parse_xml` (kept nodes are
    written from it); an element tree from elsewhere is read as it is."""
    p = _Parser(source)
    p.doc = doc
    try:
        robot = p.robot(root)
    except _Fatal:
        return None, p.diags
    except RecursionError:
        p.report("xml-limit", root, "the document nests too deeply to read")
        return None, p.diags
    diags = p.diags + validate_robot(robot, source)
    if p.failed:  # a fatal problem: the robot (with stand-ins) was built only to check it
        return None, diags
    _settle(robot, diagnostics=tuple(diags))
    return robot, diags


def _settle(robot: Robot, **values: Any) -> None:
    """Fill in fields of a robot the parser is still building: it is frozen, but has not
    been handed to anyone yet, so nothing can have seen (or cached) the old values."""
    for name, value in values.items():
        object.__setattr__(robot, name, value)


# -- public entry points ----------------------------------------------------------

def _finish(robot: Robot | None, diags: list[Diagnostic], strict: bool,
            emit: bool = True) -> Robot:
    if robot is None or any(d.fatal for d in diags):
        raise URDFError(diagnostics=tuple(diags))
    if strict and diags:
        raise URDFError(diagnostics=tuple(diags))
    if emit:
        for d in diags:
            warnings.warn(URDFWarning(d), stacklevel=3)
    return robot


class _GCPause:
    """Pauses the cyclic garbage collector while at least one parse runs (``with``).

    The collector's switch is process-wide: the first parse in turns it off, the last
    out turns it back on if it was on, so concurrent parses never leave it off.  (A
    class rather than a generator context manager: it is entered on every load.)
    """

    __slots__ = ("holders", "lock", "was_enabled")

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.holders = 0  # parses running with the collector paused
        self.was_enabled = False

    def __enter__(self) -> None:
        with self.lock:
            if self.holders == 0:
                self.was_enabled = gc.isenabled()
                gc.disable()
            self.holders += 1

    def __exit__(self, *exc: object) -> None:
        with self.lock:
            self.holders -= 1
            if self.holders == 0 and self.was_enabled:
                gc.enable()


_GC_PAUSE = _GCPause()


def _parse_bytes(data: bytes, source: str, max_bytes: int, keep: str | bytes | None = None
                 ) -> tuple[Robot | None, list[Diagnostic]]:
    """Parse ``data``; the robot keeps ``keep`` (default ``data``) as the text it was
    read from, for the format-preserving writer."""
    doc, diags = _xml.parse_xml(data, source, max_bytes=max_bytes)
    if doc is None:
        return None, diags
    # Building the model allocates many small objects and no reference cycles, so the
    # cyclic garbage collector's passes over them would find nothing: pause it meanwhile.
    with _GC_PAUSE:
        robot, more = parse_element(doc.root, source, doc)
    all_diags = diags + more
    if robot is not None:
        if diags:
            _settle(robot, diagnostics=tuple(all_diags))
        _keep_text(robot, data if keep is None else keep)
    return robot, all_diags


def _reads_back(text: str, robot: Robot) -> bool:
    """Whether ``text`` reads back as ``robot``: the format-preserving writer's check of
    what it merged (it writes canonically otherwise)."""
    again, _diags = _parse_bytes(_to_bytes(text), "<written>", max(_xml.MAX_BYTES,
                                                                  4 * len(text)))
    return again is not None and again == robot


provide("reads_back", _reads_back)


def _keep_text(robot: Robot, data: str | bytes) -> None:
    """Keep the text a robot was read from, and its parsed top-level objects by identity,
    for the format-preserving writer (a reference to text already in memory: no copy)."""
    top = (robot.materials, robot.links, robot.joints, robot.transmissions, robot.extras,
           robot.layout, robot.name, robot.version, robot.extra_attrib, robot.namespaces)
    _settle(robot, _doc=SourceDoc(data, top))


def loads(text: str | bytes, *, strict: bool = False, source: str = "<string>",
          max_bytes: int = _xml.MAX_BYTES, xacro: bool = False,
          xacro_args: dict[str, str] | None = None, packages: dict[str, PathLike] | None = None,
          xacro_timeout: float = DEFAULT_TIMEOUT,
          xacro_memory: int | None = DEFAULT_MEMORY) -> Robot:
    """Parse URDF text (``str`` or ``bytes``) into a [`Robot`][urdfkit.model.Robot].

    Args:
        text: The document.  ``bytes`` honour the XML encoding declaration and BOM.
        strict: Raise on any diagnostic, warnings included.
        source: The name diagnostics give as the file.
        max_bytes: Refuse documents larger than this.
        xacro: The text is xacro: expand it first (relative includes and ``package.xml``
            search start from the working directory).
        xacro_args: ``name: value`` arguments for ``$(arg name)``; only with ``xacro``.
        packages: ``{package: directory}`` for ``$(find pkg)``; only with ``xacro``.
        xacro_timeout: Wall-clock seconds xacro may take (default 30; docs/trust.md).
        xacro_memory: Bytes of address space the xacro worker may use (default 1 GiB).

    Raises:
        URDFError: The document cannot be represented (or, with ``strict``, has any
            diagnostic).  It carries every diagnostic found.  XacroError when xacro
            fails, runs out of time or memory, or crashes.
        BadArgumentError: ``xacro_args`` or ``packages`` without ``xacro``.
    """
    robot, diags = _loads(text, source=source, max_bytes=max_bytes, xacro=xacro,
                          xacro_args=xacro_args, packages=packages,
                          xacro_timeout=xacro_timeout, xacro_memory=xacro_memory)
    return _finish(robot, diags, strict)


def _loads(text: str | bytes, *, source: str = "<string>", max_bytes: int = _xml.MAX_BYTES,
           xacro: bool = False, xacro_args: dict[str, str] | None = None,
           packages: dict[str, PathLike] | None = None, xacro_timeout: float = DEFAULT_TIMEOUT,
           xacro_memory: int | None = DEFAULT_MEMORY) -> tuple[Robot | None, list[Diagnostic]]:
    """`loads` without its policy: the robot (or None) and every diagnostic."""
    if not xacro:
        if xacro_args or packages:
            raise BadArgumentError("xacro_args and packages need xacro=True (the text is "
                                   "parsed as URDF, not expanded)", code=BAD_ARGUMENT)
        # A str is kept as given (its declaration not rewritten).
        return _parse_bytes(_to_bytes(text), source, max_bytes, text)
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as err:
            raise BadArgumentError(f"xacro text given as bytes must be UTF-8 ({err})",
                                   code=BAD_ARGUMENT) from None
    expanded = expand_xacro_text(text, xacro_args, source=source, packages=packages,
                                 timeout=xacro_timeout, memory=xacro_memory)
    robot, diags = _parse_bytes(expanded.text.encode("utf-8"), expanded.source, max_bytes)
    diags = [*expanded.diagnostics, *diags]
    if robot is not None:
        _settle(robot, diagnostics=tuple(diags), display_source=expanded.source)
        if packages:
            _settle(robot, packages=tuple((str(k), os.fspath(v)) for k, v in packages.items()))
    return robot, diags


def _to_bytes(text: str | bytes) -> bytes:
    if isinstance(text, bytes):
        return text
    if isinstance(text, str):
        stripped = text.lstrip("\ufeff")
        if stripped.startswith("<?xml"):
            end = stripped.find("?>")
            if end >= 0:
                # The text is already decoded: its encoding declaration no longer applies.
                decl = re.sub(r"encoding\s*=\s*[\"'][^\"']*[\"']", 'encoding="utf-8"',
                              stripped[:end])
                stripped = decl + stripped[end:]
        # A lone surrogate cannot be UTF-8: pass it through so libxml2 reports it, located.
        return stripped.encode("utf-8", "surrogatepass")
    raise BadArgumentTypeError(f"expected str or bytes, got {type(text).__name__}",
                               code=BAD_ARGUMENT_TYPE)


def _read_source(source: PathLike | IO[Any], max_bytes: int = _xml.MAX_BYTES
                 ) -> tuple[bytes, str]:
    if hasattr(source, "read"):
        name = str(getattr(source, "name", "<stream>"))
        return _read_stream(cast("IO[Any]", source), name, max_bytes), name
    try:
        fd = os.open(os.fspath(source), os.O_RDONLY)
        try:
            size = os.fstat(fd).st_size
            if size > max_bytes:  # refused unread
                raise URDFError(diagnostics=(Diagnostic(
                    "xml-limit", Severity.ERROR, f"the file is {size} bytes, more than the "
                    f"limit of {max_bytes} bytes (raise it with max_bytes=)", str(source), None,
                    ""),))
            # Ask for the size the file has (a 64 MiB request costs a large allocation);
            # read on, bounded, when it has grown or is a device or pipe (st_size 0).
            data = os.read(fd, size + 1) if size else b""
            if len(data) != size or not size:  # grown, short read, device or pipe
                chunks = [data]
                total = len(data)
                while total <= max_bytes:
                    chunk = os.read(fd, min(1 << 20, max_bytes + 1 - total))
                    if not chunk:
                        break
                    chunks.append(chunk)
                    total += len(chunk)
                data = b"".join(chunks)
            return data, str(source)
        finally:
            os.close(fd)
    except OSError as err:
        raise URDFError(diagnostics=(Diagnostic(
            "xml-syntax", Severity.ERROR, f"cannot read the file: {err.strerror or err}",
            str(source), None, ""),)) from None


_CHUNK = 1 << 20  # bytes (or characters) per read of a stream


def _read_stream(stream: IO[Any], name: str, max_bytes: int) -> bytes:
    """A file object's content, read in bounded chunks and refused (``xml-limit``) once
    it passes ``max_bytes``, so an endless stream (``/dev/zero``) costs at most that.

    A text-mode stream that cannot decode the file (a UTF-16 or Latin-1 file opened
    with the default UTF-8) is read again as bytes from its start when it can be, so
    that the BOM or the XML declaration picks the encoding; else a coded
    ``xml-syntax`` error says to open it in binary mode.
    """
    try:
        start = stream.tell() if stream.seekable() else None
    except (OSError, ValueError, AttributeError):
        start = None
    try:
        return _to_bytes(_read_chunks(stream, name, max_bytes))
    except UnicodeDecodeError as err:
        binary = getattr(stream, "buffer", None)
        if start == 0 and binary is not None:
            try:
                stream.seek(0)
                data = _read_chunks(binary, name, max_bytes)
            except (OSError, ValueError):
                data = None
            if isinstance(data, bytes):
                return data
        encoding = getattr(stream, "encoding", None) or "its encoding"
        raise URDFError(diagnostics=(Diagnostic(
            "xml-syntax", Severity.ERROR, f"cannot read the stream as {encoding}: {err.reason} "
            f"at byte {err.start} (open the file in binary mode, 'rb', so that its XML "
            "declaration or BOM gives the encoding)", name, None, ""),)) from None


def _read_chunks(stream: IO[Any], name: str, max_bytes: int) -> Any:
    chunks: list[Any] = []
    total = 0
    while True:
        chunk = stream.read(_CHUNK)
        if not chunk:  # b"", "", or None from a non-blocking stream with nothing ready
            break
        chunks.append(chunk)
        total += len(chunk)
        if total > max_bytes:  # characters of a text stream count as at least a byte
            raise URDFError(diagnostics=(Diagnostic(
                "xml-limit", Severity.ERROR, f"the stream holds more than the limit of "
                f"{max_bytes} bytes (raise it with max_bytes=); it was not read further",
                name, None, ""),))
    if not chunks:
        return b"" if not isinstance(stream, io.TextIOBase) else ""
    if all(isinstance(c, bytes) for c in chunks):
        return b"".join(chunks)
    if all(isinstance(c, str) for c in chunks):
        return "".join(chunks)
    raise BadArgumentTypeError(f"the stream's read() gave {type(chunks[0]).__name__}, "
                               "expected str or bytes", code=BAD_ARGUMENT_TYPE)


def load(source: PathLike | IO[Any], *, strict: bool = False, xacro: bool | None = None,
         xacro_args: dict[str, str] | None = None, packages: dict[str, PathLike] | None = None,
         max_bytes: int = _xml.MAX_BYTES, xacro_timeout: float = DEFAULT_TIMEOUT,
         xacro_memory: int | None = DEFAULT_MEMORY) -> Robot:
    """Load a URDF (or xacro) file into a [`Robot`][urdfkit.model.Robot].

    Args:
        source: A path or an open file (text or binary).
        strict: Raise on any diagnostic, warnings included.
        xacro: Expand with xacro first; by default chosen by a ``.xacro`` suffix.
        xacro_args: ``name: value`` arguments for xacro's ``$(arg name)``; only for a file
            that is expanded (a ``.xacro`` file, or ``xacro=True``).
        packages: ``{package: directory}`` for ``package://`` and ``$(find pkg)``.
        max_bytes: Refuse documents larger than this.
        xacro_timeout: Wall-clock seconds xacro may take (default 30; docs/trust.md).
        xacro_memory: Bytes of address space the xacro worker may use (default 1 GiB).

    Raises:
        URDFError: The document cannot be represented (or, with ``strict``, has any
            diagnostic); XacroError when xacro fails, runs out of time or memory, or
            crashes.
        BadArgumentError: ``xacro_args`` for a file that is not expanded.
    """
    robot, diags = _load(source, xacro=xacro, xacro_args=xacro_args, packages=packages,
                         max_bytes=max_bytes, xacro_timeout=xacro_timeout,
                         xacro_memory=xacro_memory)
    return _finish(robot, diags, strict)


def _load(source: PathLike | IO[Any], *, xacro: bool | None, xacro_args: dict[str, str] | None,
          packages: dict[str, PathLike] | None, max_bytes: int, xacro_timeout: float,
          xacro_memory: int | None) -> tuple[Robot | None, list[Diagnostic]]:
    """`load` without its policy: the robot (or None) and every diagnostic."""
    is_path = not hasattr(source, "read")
    name = str(source) if is_path else str(getattr(source, "name", "<stream>"))
    if xacro is None:
        xacro = name.endswith(".xacro")
        if xacro_args and not xacro:
            raise BadArgumentError(f"xacro arguments given for {name!r}, which is not a "
                                   ".xacro file (pass xacro=True to expand it with xacro)",
                                   code=BAD_ARGUMENT)
    if xacro:
        if not is_path:
            raise BadArgumentTypeError("xacro expansion needs a path, not an open file",
                                       code=BAD_ARGUMENT_TYPE)
        expanded = expand_xacro(os.fspath(source), xacro_args,  # type: ignore[arg-type]
                                packages=packages, timeout=xacro_timeout,
                                memory=xacro_memory)
        robot, diags = _parse_bytes(expanded.text.encode("utf-8"), expanded.source, max_bytes)
        diags = [*expanded.diagnostics, *diags]  # what xacro printed, then the URDF's own
        if robot is not None:  # lines refer to the expanded text
            _settle(robot, diagnostics=tuple(diags), display_source=expanded.source)
    else:
        data, name = _read_source(source, max_bytes)
        robot, diags = _parse_bytes(data, name, max_bytes)
    if robot is not None and is_path:
        _settle(robot, source=str(source))
        if packages:
            _settle(robot, packages=tuple((str(k), os.fspath(v)) for k, v in packages.items()))
    return robot, diags


def check(source: PathLike | IO[Any] | str | bytes, *, text: bool = False,
          **kwargs: Any) -> list[Diagnostic]:
    """Every diagnostic of a document, never raising for content problems.

    ``source`` is a path or open file; with ``text=True`` it is the document itself.
    Keyword arguments go to [`load`][urdfkit.parse.load].
    """
    # Nothing is issued through `warnings`, so nothing needs filtering (the filters are
    # process-wide, and `warnings.catch_warnings` is not thread-safe).
    strict = bool(kwargs.pop("strict", False))
    try:
        if text:
            robot, diags = _loads(source, **kwargs)  # type: ignore[arg-type]
        else:
            robot, diags = _load(source, **{**_LOAD_DEFAULTS, **kwargs})  # type: ignore[arg-type]
        robot = _finish(robot, diags, strict, emit=False)
    except BadArgumentError:
        raise
    except URDFError as err:
        return list(err.diagnostics)
    return list(robot.diagnostics)


def _load_quiet(source: PathLike, *, strict: bool = False, **kwargs: Any) -> Robot:
    """`load` without issuing warnings (its diagnostics stay on the robot): for callers
    that print diagnostics themselves, without touching the process's warning filters."""
    robot, diags = _load(source, **{**_LOAD_DEFAULTS, **kwargs})
    return _finish(robot, diags, strict, emit=False)


#: `_load`'s keyword arguments as `load` defaults them.
_LOAD_DEFAULTS: dict[str, Any] = {
    "xacro": None, "xacro_args": None, "packages": None, "max_bytes": _xml.MAX_BYTES,
    "xacro_timeout": DEFAULT_TIMEOUT, "xacro_memory": DEFAULT_MEMORY}
