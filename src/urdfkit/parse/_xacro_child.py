"""The xacro worker: expands xacro files in a child process of urdfkit.

`urdfkit.parse._xacro` starts this file as a script in a fresh interpreter
(``python -c BOOT _xacro_child.py``).  It imports only the standard library and the
``xacro`` package, never urdfkit, so that it starts in little more than the
interpreter's own start-up time, and a worker serves one expansion after another.

The protocol is one JSON object per line.  The parent sends a request (the file, the
``$(arg)`` values, the environment and working directory to use, the memory limit);
while expanding, the worker may ask back for a package (``{"op": "find"}``, answered
with ``{"dir": ...}``), and it ends with ``{"op": "done"}`` (the text, what xacro
printed, the files read) or ``{"op": "error"}`` (a located message, and whether memory
ran out).  The worker's own stdout and stderr are never the protocol: it speaks on a
duplicate of the stdout it was given, and points fds 1 and 2 elsewhere, so a ``print`` in
the file, xacro's own messages and C-level output cannot corrupt the channel by
accident (a file that runs code can still do anything the process can: see
docs/trust.md).

This module also holds the helpers that locate xacro's errors and printed messages in
the source files; the parent uses the same helpers for printed messages.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import json
import os
import re
import stat
import sys
import xml.parsers.expat
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

__all__: list[str] = []


class _PackageNotFound(LookupError):
    """Raised inside xacro's ``$(find)`` when the parent found no such package."""

    def __init__(self, name: str, message: str) -> None:
        self.name = name
        super().__init__(message)

    def __reduce__(self) -> tuple[type[_PackageNotFound], tuple[str, str]]:
        return (type(self), (self.name, str(self)))


# -- the worker loop ----------------------------------------------------------------------

def _serve(requests: IO[bytes], replies: IO[str]) -> None:
    """Answer requests until the parent closes stdin (or a memory error poisons us)."""
    while True:
        line = requests.readline()
        if not line:
            return
        req = json.loads(line)
        reply, poisoned = _expand(req, requests, replies)
        _send(replies, reply)
        if poisoned:
            return


def _send(replies: IO[str], message: dict[str, Any]) -> None:
    replies.write(json.dumps(message) + "\n")
    replies.flush()


def _expand(req: dict[str, Any], requests: IO[bytes], replies: IO[str]
            ) -> tuple[dict[str, Any], bool]:
    """One expansion; returns the reply and whether the worker must exit afterwards."""
    top, shown = str(req["path"]), str(req["shown"])
    os.environ.clear()
    os.environ.update(req.get("env") or {})
    try:
        os.chdir(str(req.get("cwd") or "/"))
    except OSError:
        os.chdir("/")
    try:
        import xacro
        import xacro.substitution_args as subst
    except ImportError as err:
        return {"op": "error", "kind": "missing", "message": str(err), "file": shown,
                "line": None}, False

    def find(name: str) -> str:
        here = str(Path(str(xacro.filestack[-1])).parent) if xacro.filestack else None
        _send(replies, {"op": "find", "name": name, "from": here})
        answer = json.loads(requests.readline() or "{}")
        if answer.get("dir") is None:
            raise _PackageNotFound(name, str(answer.get("message") or name))
        return str(answer["dir"])

    printed = io.StringIO()
    error: BaseException | None = None
    with _xacro_state(xacro, subst, find) as files:
        try:
            with _memory_limit(req.get("memory")), contextlib.redirect_stdout(printed), \
                    contextlib.redirect_stderr(printed):
                mappings = dict(req.get("args") or {})
                if req.get("text") is None:
                    doc = xacro.process_file(top, mappings=mappings, verbosity=1)
                else:  # text given directly: includes are relative to the working directory
                    xacro.init_stacks(None)
                    del xacro.all_includes[:]
                    doc = xacro.parse(str(req["text"]))
                    xacro.process_doc(doc, mappings=mappings, verbosity=1)
                text: str = doc.toprettyxml(indent="  ")
                del doc
        except MemoryError as exc:
            error = exc
        except Exception as exc:  # xacro raises many kinds; all become a located message
            error = exc
        else:
            read = [top, *(str(f) for f in files)] if req.get("text") is None else \
                [str(f) for f in files]
            return {"op": "done", "text": text, "printed": printed.getvalue(),
                    "files": list(dict.fromkeys(read))}, False
        if _is_memory_error(error):
            return {"op": "error", "kind": "memory", "message": "", "file": shown,
                    "line": None}, True
        # Located while xacro's file and macro stacks still say where it was.
        message, file, line = _locate_error(error, xacro, top, shown, printed.getvalue(),
                                            req.get("text"))
    return {"op": "error", "kind": "xacro", "message": message, "file": file,
            "line": line}, False


def _is_memory_error(exc: BaseException) -> bool:
    seen: set[int] = set()
    cur: BaseException | None = exc
    while cur is not None and id(cur) not in seen:
        if isinstance(cur, MemoryError):
            return True
        seen.add(id(cur))
        inner = getattr(cur, "exc", None)
        cur = inner if isinstance(inner, BaseException) else (cur.__cause__ or
                                                               cur.__context__)
    return False


@contextlib.contextmanager
def _memory_limit(limit: int | None) -> Iterator[None]:
    """Cap this process's address space at ``limit`` bytes while expanding."""
    try:
        import resource
    except ImportError:  # not POSIX: no limit
        yield
        return
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    if limit:
        cap = limit if hard == resource.RLIM_INFINITY else min(limit, hard)
        resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


@contextlib.contextmanager
def _xacro_state(xacro: Any, subst: Any, find: Any) -> Iterator[list[str]]:
    """Point ``$(find)`` at ``find`` and reset xacro's globals afterwards, so the next
    expansion in this worker starts as the first did.

    Yields the list xacro appends the files it includes to.
    """
    saved = {name: getattr(xacro, name) for name in
             ("filestack", "macrostack", "all_includes", "verbosity")}
    saved_args = dict(xacro.substitution_args_context)
    saved_find = subst._eval_find
    saved_eval_find = subst._eval_dict.get("find")
    saved_yaml = _yaml_constructors()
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
        _detach_shared_node(xacro)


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
PRINTED_PREFIX = re.compile(r"\A(warning|error): ", re.I)
LOCATION = re.compile(r"\A(when processing file|in file|included from): (.+)\Z")
MACRO_LOCATION = re.compile(r"\A(when instantiating macro|instantiated from): (\S+) \((.*)\)\Z")


def _locate_error(exc: BaseException, xacro: Any, top: str, shown: str,
                  printed: str, text: str | None = None) -> tuple[str, str, int | None]:
    """What xacro raised as (message, file as the user named it, line or None).

    ``text`` is the input when it was given as text (named ``top``), not as a file.
    """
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
        file, line = _find_line(needles, candidates, top, text)
        if macros:
            names = " <- ".join(str(m.body.getAttribute("name")) for m in reversed(macros))
            msg += f" (in macro {names})"
    if len(filestack) > 1 or file != top:
        chain = [f for f in reversed(filestack) if f != file]
        if chain:
            msg += f"; included from {' <- '.join(show(f, top, shown) for f in chain)}"
    extra = [s for s in clean_lines(printed) if not LOCATION.match(s)
             and not MACRO_LOCATION.match(s)]
    if extra:
        msg += "; xacro also said: " + " | ".join(extra[:5])
    return msg, show(file, top, shown), line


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


def _find_line(needles: list[str], files: list[str], top: str = "",
               text: str | None = None) -> tuple[str, int | None]:
    """The first of ``files`` holding one of ``needles``, and the needle's first line
    (``top`` given as ``text`` is searched in the text)."""
    for f in files:
        if not needles:
            line = None
        elif f == top and text is not None:
            line = line_in(text, needles)
        else:
            line = line_of(f, needles)
        if line is not None:
            return f, line
    return files[0], None


def show(file: str, top: str, shown: str) -> str:
    """A file name as the user gave it: relative to the top file's name where possible."""
    if file == top:
        return shown
    try:
        rel = Path(file).relative_to(Path(top).parent)
    except ValueError:
        return file
    return str(Path(shown).parent / rel)


def clean_lines(printed: str) -> list[str]:
    """The non-empty lines of what xacro printed, without terminal colour codes."""
    out = []
    for raw in printed.splitlines():
        s = re.sub(r"\x1b\[[0-9;]*m", "", raw).strip()
        if s:
            out.append(s)
    return out


def warning_needles(text: str) -> list[str]:
    """What to look for in the source to find the line a printed warning is about."""
    m = re.search(r"redefining global symbol: (\w+)", text)
    if m:
        return [f'name="{m.group(1)}"', f"name='{m.group(1)}'"]
    m = re.search(r"unknown attribute\(s\): ([\w:.-]+)", text)
    if m:
        return [f" {m.group(1)}="]
    return [text] if len(text) >= 4 else []


def line_of(file: str, needles: list[str]) -> int | None:
    """The first line of ``file`` that holds one of ``needles`` (in their order)."""
    try:  # a regular file only: opening a named pipe must never block
        fd = os.open(file, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                return None
            lines = fh.read(1 << 26).decode("utf-8", "replace").splitlines()
    except OSError:
        return None
    return line_in(lines, needles)


def line_in(text: str | list[str], needles: list[str]) -> int | None:
    """The first line of ``text`` (a string or its lines) holding one of ``needles``."""
    lines = text.splitlines() if isinstance(text, str) else text
    for needle in needles:
        for i, line in enumerate(lines, 1):
            if needle in line:
                return i
    return None


def _main() -> None:
    # Speak on a private copy of stdout; whatever else writes to fd 1 or 2 goes nowhere
    # (fd 2 is the parent's crash log, read only when this process dies).
    replies = os.fdopen(os.dup(1), "w", encoding="utf-8")
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.close(null)
    sys.stdout = open(os.devnull, "w", encoding="utf-8")  # noqa: SIM115
    _serve(sys.stdin.buffer, replies)


if __name__ == "__main__":
    _main()
