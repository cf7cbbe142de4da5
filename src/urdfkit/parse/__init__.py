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
import os
import re
import warnings
from typing import IO, Any

from lxml import etree

from ..errors import (
    BAD_ARGUMENT_TYPE,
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
from .validate import validate_robot

__all__ = ["SUPPORTED_VERSIONS", "check", "load", "loads", "parse_element"]

PathLike = str | os.PathLike[str]


def parse_element(root: etree._Element, source: str = "<string>") -> tuple[Robot | None,
                                                                            list[Diagnostic]]:
    """Build a Robot from an lxml ``<robot>`` element; returns (robot or None, diagnostics)."""
    p = _Parser(source)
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


def _parse_bytes(data: bytes, source: str, max_bytes: int) -> tuple[Robot | None,
                                                                   list[Diagnostic]]:
    root, diags = _xml.parse_xml(data, source, max_bytes=max_bytes)
    if root is None:
        return None, diags
    # Building the model allocates many small objects and no reference cycles, so the
    # cyclic garbage collector's passes over them would find nothing: pause it meanwhile.
    collecting = gc.isenabled()
    gc.disable()
    try:
        robot, more = parse_element(root, source)
    finally:
        if collecting:
            gc.enable()
    all_diags = diags + more
    if robot is not None:
        if diags:
            _settle(robot, diagnostics=tuple(all_diags))
        _keep_text(robot, data)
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
          max_bytes: int = _xml.MAX_BYTES) -> Robot:
    """Parse URDF text (``str`` or ``bytes``) into a [`Robot`][urdfkit.model.Robot].

    Args:
        text: The document.  ``bytes`` honour the XML encoding declaration and BOM.
        strict: Raise on any diagnostic, warnings included.
        source: The name diagnostics give as the file.
        max_bytes: Refuse documents larger than this.

    Raises:
        URDFError: The document cannot be represented (or, with ``strict``, has any
            diagnostic).  It carries every diagnostic found.
    """
    data = _to_bytes(text)
    robot, diags = _parse_bytes(data, source, max_bytes)
    if robot is not None and isinstance(text, str):
        _keep_text(robot, text)  # the text as given (its declaration not rewritten)
    return _finish(robot, diags, strict)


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
        data = source.read()
        name = str(getattr(source, "name", "<stream>"))
        return _to_bytes(data), name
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


def load(source: PathLike | IO[Any], *, strict: bool = False, xacro: bool | None = None,
         xacro_args: dict[str, str] | None = None, packages: dict[str, PathLike] | None = None,
         max_bytes: int = _xml.MAX_BYTES) -> Robot:
    """Load a URDF (or xacro) file into a [`Robot`][urdfkit.model.Robot].

    Args:
        source: A path or an open file (text or binary).
        strict: Raise on any diagnostic, warnings included.
        xacro: Expand with xacro first; by default chosen by a ``.xacro`` suffix.
        xacro_args: ``name: value`` arguments for xacro's ``$(arg name)``.
        packages: ``{package: directory}`` for ``package://`` and ``$(find pkg)``.
        max_bytes: Refuse documents larger than this.

    Raises:
        URDFError: The document cannot be represented (or, with ``strict``, has any
            diagnostic); XacroError when xacro fails.
    """
    is_path = not hasattr(source, "read")
    name = str(source) if is_path else str(getattr(source, "name", "<stream>"))
    if xacro is None:
        xacro = name.endswith(".xacro") or bool(xacro_args)
    if xacro:
        from ._xacro import expand_xacro

        if not is_path:
            raise BadArgumentTypeError("xacro expansion needs a path, not an open file",
                                       code=BAD_ARGUMENT_TYPE)
        expanded = expand_xacro(os.fspath(source), xacro_args,  # type: ignore[arg-type]
                                packages=packages)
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
    return _finish(robot, diags, strict)


def check(source: PathLike | IO[Any] | str | bytes, *, text: bool = False,
          **kwargs: Any) -> list[Diagnostic]:
    """Every diagnostic of a document, never raising for content problems.

    ``source`` is a path or open file; with ``text=True`` it is the document itself.
    Keyword arguments go to [`load`][urdfkit.parse.load].
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", URDFWarning)
            robot = loads(source, **kwargs) if text else load(source, **kwargs)  # type: ignore[arg-type]
    except URDFError as err:
        return list(err.diagnostics)
    return list(robot.diagnostics)
