"""xacro -> URDF text, without ROS: the front step of the pipeline.

The PyPI ``xacro`` package (the ``xacro`` extra) does the expansion; it is imported
when a file is expanded, never at import time.  Its ``$(find pkg)`` asks ROS's
``ament_index_python``, which is not on PyPI, so for the duration of one expansion
it is pointed at urdfkit's [`PackageResolver`][urdfkit.resolve.PackageResolver] instead
(explicit mapping, ``ROS_PACKAGE_PATH``, ``AMENT_PREFIX_PATH``, a walk up to a
folder with a ``package.xml``).  Everything else (``$(arg)``, includes,
properties, macros, conditionals, ``${...}`` maths) is xacro's own.

xacro keeps its state in module globals.  `expand_xacro` saves every global
it or xacro touches and restores it in a ``finally`` block, serializes expansions
with a lock, and captures what xacro prints (warnings become ``xacro-warning``
diagnostics).  xacro evaluates Python expressions from the file: only expand
trusted input.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import os
import re
import threading
import xml.parsers.expat
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import CODES, Diagnostic, XacroError
from ..resolve import PackageHook, PackageResolver, _named_beside

__all__ = ["INSTALL_HINT", "XacroResult", "expand_xacro"]

#: The command that installs xacro support.
INSTALL_HINT = 'pip install "urdfkit[xacro]"'

# xacro's globals are process-wide, so two expansions must not overlap.
_LOCK = threading.RLock()

_PathLike = str | os.PathLike[str]


@dataclass(frozen=True, slots=True)
class XacroResult:
    """One expanded xacro document.

    Attributes:
        text: The URDF text, exactly as ``urdfkit xacro FILE`` prints it.
        source: The name diagnostics on ``text`` show, e.g. ``arm.urdf.xacro (expanded)``;
            their line numbers refer to ``text``, not to the ``.xacro`` file.
        diagnostics: What xacro printed while expanding (``xacro-warning``), located
            in the ``.xacro`` file that caused it when xacro says which.
        files: Every file xacro read (the input first, then includes and YAML files).
    """

    text: str
    source: str
    diagnostics: tuple[Diagnostic, ...] = ()
    files: tuple[str, ...] = ()


class _PackageNotFound(LookupError):
    def __init__(self, name: str, tried: list[str]) -> None:
        self.name = name
        self.tried = tried
        where = f"; looked in {', '.join(tried[:6])}" + (" ..." if len(tried) > 6 else "") \
            if tried else ""
        super().__init__(f"$(find {name}): package {name!r} not found (give packages="
                         f"{{{name!r}: DIR}}, or set ROS_PACKAGE_PATH){where}")


def _import_xacro(path: Path) -> tuple[Any, Any]:
    try:
        xacro = importlib.import_module("xacro")
        subst = importlib.import_module("xacro.substitution_args")
    except ImportError as err:
        msg = (f"expanding a xacro file needs the 'xacro' package ({err}); install it with: "
               f"{INSTALL_HINT}")
        raise XacroError(msg, (_error(msg, str(path), None),)) from None
    return xacro, subst


def _error(message: str, file: str, line: int | None) -> Diagnostic:
    return Diagnostic("xacro-error", CODES["xacro-error"].severity, message, file, line, "")


# -- the one expansion entry point --------------------------------------------------------

def expand_xacro(path: _PathLike, args: Mapping[str, str] | None = None, *,
                 packages: Mapping[str, _PathLike] | None = None,
                 hook: PackageHook | None = None, use_env: bool = True) -> XacroResult:
    """Expand a xacro file into URDF text.

    Args:
        path: The ``.xacro`` file.
        args: Values for ``$(arg name)`` (like ``name:=value`` on xacro's command line);
            they override the files' ``<xacro:arg default=...>``.
        packages: ``{package: directory}`` for ``$(find package)``; wins over everything.
        hook: Called with a package name the mapping lacks; returns a directory or None.
        use_env: Also look in ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``.

    Returns:
        The expanded text with its diagnostics.

    Raises:
        XacroError: The ``xacro`` extra is missing, or xacro failed; the diagnostic
            (code ``xacro-error``) names the ``.xacro`` file and, where it can be
            found, the line.
    """
    src = Path(os.fspath(path))
    shown = str(path)
    if not src.is_file():
        msg = "cannot read the file: " + ("it is a directory" if src.is_dir() else
                                          "no such file")
        raise XacroError(None, (_error(msg, shown, None),))
    xacro, subst = _import_xacro(src)
    top = str(src.resolve())
    resolver = PackageResolver(packages=dict(packages or {}), hook=hook, use_env=use_env,
                               search_from=src.parent)
    mappings = {str(k): str(v) for k, v in (args or {}).items()}
    with _LOCK, _xacro_state(xacro, subst, resolver) as files:
        out, err = io.StringIO(), io.StringIO()
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                doc = xacro.process_file(top, mappings=mappings, verbosity=1)
                text: str = doc.toprettyxml(indent="  ")
        except Exception as exc:  # xacro raises many kinds; all become XacroError
            raise _to_error(exc, xacro, top, shown, err.getvalue()) from exc
        finally:
            _detach_shared_node(xacro)
        read = [top, *(str(f) for f in files)]
    diags = _printed_diagnostics(err.getvalue() + out.getvalue(), top, shown)
    return XacroResult(text, f"{shown} (expanded)", tuple(diags), tuple(dict.fromkeys(read)))


# -- xacro's global state -----------------------------------------------------------------

@contextlib.contextmanager
def _xacro_state(xacro: Any, subst: Any, resolver: PackageResolver) -> Iterator[list[str]]:
    """Point ``$(find)`` at ``resolver`` and restore every xacro global afterwards.

    Yields the list xacro appends the files it includes to.
    """
    saved = {name: getattr(xacro, name) for name in
             ("filestack", "macrostack", "all_includes", "verbosity")}
    saved_args = dict(xacro.substitution_args_context)
    saved_find = subst._eval_find
    saved_eval_find = subst._eval_dict.get("find")
    saved_yaml = _yaml_constructors()

    def find(name: str) -> str:
        # What the caller names (mapping, then hook) is trusted as is; the rest must
        # look like the package (package.xml or folder name), as PackageResolver decides.
        given = resolver.packages.get(name)
        if given is None and resolver.hook is not None:
            given = resolver.hook(name)
        found = Path(given) if given is not None else resolver.find(name)
        if found is None and xacro.filestack:
            # A package next to an included file (the walk up starts from it too).
            here = PackageResolver(packages={}, use_env=False,
                                   search_from=Path(str(xacro.filestack[-1])).parent)
            found = here.find(name)
        if found is None and xacro.filestack:  # trusted code: a folder so named beside
            found = _named_beside(name, Path(str(xacro.filestack[-1])).parent)
        if found is None and resolver.search_from is not None:
            found = _named_beside(name, resolver.search_from)
        if found is None:
            raise _PackageNotFound(name, list(dict.fromkeys(resolver.tried(name))))
        return str(found)

    includes: list[str] = []
    xacro.all_includes = includes
    subst._eval_find = find
    subst._eval_dict["find"] = find
    try:
        yield includes
    finally:
        for name, value in saved.items():
            setattr(xacro, name, value)
        xacro.substitution_args_context.clear()
        xacro.substitution_args_context.update(saved_args)
        subst._eval_find = saved_find
        if saved_eval_find is None:
            subst._eval_dict.pop("find", None)
        else:
            subst._eval_dict["find"] = saved_eval_find
        _restore_yaml_constructors(saved_yaml)


def _yaml_constructors() -> tuple[bool, dict[Any, Any]] | None:
    # xacro's load_yaml registers !degrees, !radians, ... on yaml.SafeLoader for everyone.
    try:
        yaml = importlib.import_module("yaml")
    except ImportError:
        return None
    own = "yaml_constructors" in yaml.SafeLoader.__dict__
    return own, dict(yaml.SafeLoader.yaml_constructors)


def _restore_yaml_constructors(saved: tuple[bool, dict[Any, Any]] | None) -> None:
    if saved is None:
        return
    yaml = importlib.import_module("yaml")

    own, table = saved
    if own:
        yaml.SafeLoader.yaml_constructors = table
    elif "yaml_constructors" in yaml.SafeLoader.__dict__:
        del yaml.SafeLoader.yaml_constructors


def _detach_shared_node(xacro: Any) -> None:
    # xacro moves one module-level text node into every document it processes;
    # unlink it so the module does not keep the last document alive.
    node = getattr(xacro, "_empty_text_node", None)
    parent = getattr(node, "parentNode", None)
    if parent is not None:
        parent.removeChild(node)


# -- errors and printed messages ----------------------------------------------------------

_CALL_ERROR = re.compile(r"Invalid parameter|Undefined parameters|Not enough blocks|"
                         r"Unused block")
_EXPR_SUFFIX = re.compile(r"when evaluating expression '(.*)'\s*\Z", re.S)
_PRINTED_PREFIX = re.compile(r"\A(warning|error): ", re.I)
_LOCATION = re.compile(r"\A(when processing file|in file|included from): (.+)\Z")
_MACRO_LOCATION = re.compile(r"\A(when instantiating macro|instantiated from): (\S+) \((.*)\)\Z")


def _to_error(exc: BaseException, xacro: Any, top: str, shown: str, printed: str) -> XacroError:
    """Turn whatever xacro raised into a located XacroError."""
    filestack = [str(f) for f in (xacro.filestack or []) if f]
    macros = [m for m in (xacro.macrostack or []) if getattr(m, "history", None)]
    line: int | None = None
    if isinstance(exc, xml.parsers.expat.ExpatError):
        file = filestack[-1] if filestack else top
        line = getattr(exc, "lineno", None)
        col = getattr(exc, "offset", None)
        code = xml.parsers.expat.ErrorString(exc.code) if getattr(exc, "code", None) else str(exc)
        msg = f"XML syntax error: {code}" + (f" (column {col + 1})" if col is not None else "")
    else:
        msg = _message(exc)
        callers = list(reversed(filestack)) or [top]
        needles = _needles(exc)
        if macros and _CALL_ERROR.search(str(exc)):
            # A bad call: look for the call, in the files being processed.
            candidates = callers
            needles = [f"<xacro:{macros[-1].body.getAttribute('name')}"]
        else:
            # The macro body (in the file that defines it) first, then the callers.
            last = macros[-1].history[-1] if macros else None
            candidates = ([str(last[-1])] if last and last[-1] else []) + callers
        file, line = _find_line(needles, candidates)
        if macros:
            names = " <- ".join(str(m.body.getAttribute("name")) for m in reversed(macros))
            msg += f" (in macro {names})"
    if len(filestack) > 1 or file != top:
        chain = [f for f in reversed(filestack) if f != file]
        if chain:
            msg += f"; included from {' <- '.join(_show(f, top, shown) for f in chain)}"
    extra = [s for s in _clean_lines(printed) if not _LOCATION.match(s)
             and not _MACRO_LOCATION.match(s)]
    if extra:
        msg += "; xacro also said: " + " | ".join(extra[:5])
    return XacroError(None, (_error(msg, _show(file, top, shown), line),))


def _message(exc: BaseException) -> str:
    inner = getattr(exc, "exc", None)
    if isinstance(inner, _PackageNotFound):
        return str(inner)
    if type(inner).__name__ == "ArgException" and inner is not None and inner.args:
        name = inner.args[0]
        return (f"undefined xacro argument {name!r} (give it as {name}:=VALUE, or declare "
                f'<xacro:arg name="{name}" default="..."/>)')
    if isinstance(inner, OSError) and inner.filename:
        return f"cannot include {inner.filename!r}: {inner.strerror or inner}"
    text = str(exc).strip() or type(exc).__name__
    if type(exc).__name__ != "XacroException":
        text = f"{type(exc).__name__}: {text}"
    # xacro prefixes wrapped exceptions with their class: "<class 'NameError'>: ..."
    text = re.sub(r"<class '(?:[\w.]+\.)?(\w+)'>: ", r"\1: ", text)
    return re.sub(r"\s*\n\s*", "; ", text)


def _needles(exc: BaseException) -> list[str]:
    """Strings whose first occurrence in the source marks where ``exc`` happened."""
    inner = getattr(exc, "exc", None)
    text = str(exc)
    out: list[str] = []
    if isinstance(inner, _PackageNotFound):
        out.append(f"$(find {inner.name})")
    if isinstance(inner, OSError) and inner.filename:
        out.append(os.path.basename(str(inner.filename)))
    m = _EXPR_SUFFIX.search(text)
    if m:
        out.append("${" + m.group(1) + "}")
    arg = getattr(inner, "args", None)
    if type(inner).__name__ == "ArgException" and arg:
        out.append(f"$(arg {arg[0]})")
    m = re.search(r"unknown macro name: (\S+)", text)
    if m:
        out.append(f"<{m.group(1)}")
    m = re.search(r"Undefined block \"(\w+)\"", text)
    if m:
        out.append(f'name="{m.group(1)}"')
    return out


def _find_line(needles: list[str], files: list[str]) -> tuple[str, int | None]:
    """The first of ``files`` holding one of ``needles``, and the needle's first line."""
    for f in files:
        line = _line_of(f, needles) if needles else None
        if line is not None:
            return f, line
    return files[0], None


def _show(file: str, top: str, shown: str) -> str:
    """A file name as the user gave it: relative to the top file's name where possible."""
    if file == top:
        return shown
    try:
        rel = Path(file).relative_to(Path(top).parent)
    except ValueError:
        return file
    return str(Path(shown).parent / rel)


def _clean_lines(printed: str) -> list[str]:
    out = []
    for raw in printed.splitlines():
        s = re.sub(r"\x1b\[[0-9;]*m", "", raw).strip()
        if s:
            out.append(s)
    return out


def _warning_needles(text: str) -> list[str]:
    m = re.search(r"redefining global symbol: (\w+)", text)
    if m:
        return [f'name="{m.group(1)}"', f"name='{m.group(1)}'"]
    m = re.search(r"unknown attribute\(s\): ([\w:.-]+)", text)
    if m:
        return [f" {m.group(1)}="]
    return [text] if len(text) >= 4 else []


def _line_of(file: str, needles: list[str]) -> int | None:
    try:
        lines = Path(file).read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return None
    for needle in needles:
        for i, line in enumerate(lines, 1):
            if needle in line:
                return i
    return None


def _printed_diagnostics(printed: str, top: str, shown: str) -> list[Diagnostic]:
    """Group what xacro printed into one ``xacro-warning`` per message.

    xacro prints a message line, then where it was (``when processing file: F``,
    ``included from: G``, ``when instantiating macro: m (F)``); the line is the
    first one in F that holds the symbol or text the message names.
    """
    sev = CODES["xacro-warning"].severity
    groups: list[tuple[str, str | None]] = []
    for s in _clean_lines(printed):
        loc = _LOCATION.match(s)
        mloc = _MACRO_LOCATION.match(s)
        if loc or mloc:
            if groups and groups[-1][1] is None:
                file = mloc.group(3) if mloc else loc.group(2) if loc else None
                groups[-1] = (groups[-1][0], file)
            continue
        groups.append((_PRINTED_PREFIX.sub("", s), None))
    seen: set[tuple[str, str]] = set()
    out: list[Diagnostic] = []
    for text, file in groups:
        real = file if file and file != "???" else top
        where = _show(real, top, shown)
        if (text, where) in seen:
            continue
        seen.add((text, where))
        line = _line_of(real, _warning_needles(text))
        out.append(Diagnostic("xacro-warning", sev, text, where, line, ""))
    return out
