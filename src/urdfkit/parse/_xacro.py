"""xacro -> URDF text, without ROS, in a child process: the front step of the pipeline.

The PyPI ``xacro`` package (the ``xacro`` extra) does the expansion, in a worker
process (`urdfkit.parse._xacro_child`, a fresh interpreter that imports only the
standard library and xacro), never in the calling process.  Each expansion has a
wall-clock timeout (`DEFAULT_TIMEOUT`, 30 s) and an address-space limit
(`DEFAULT_MEMORY`, 1 GiB, ``RLIMIT_AS`` in the worker); a runaway expression, a macro
bomb, an include of a named pipe or a crash of the worker ends in a located
`XacroError` (``xacro-timeout``, ``xacro-memory``, ``xacro-crash``) and the worker is
killed.  What xacro prints is captured in the worker, so nothing in the calling process
(its ``sys.stdout``, its other threads, xacro's module globals, ``yaml.SafeLoader``)
changes.

Workers are kept for reuse (a fresh interpreter costs about a third of a second; a
reused worker expands a small file in a few milliseconds), up to `_IDLE` idle ones;
concurrent expansions each get their own.  Xacro's globals are reset in the worker after
every expansion.

``$(find pkg)`` asks back: the worker sends the package name to this process, which
answers through urdfkit's [`PackageResolver`][urdfkit.resolve.PackageResolver]
(explicit mapping, a ``hook``, ``ROS_PACKAGE_PATH``, ``AMENT_PREFIX_PATH``, a walk up to
a folder with a ``package.xml``).  Everything else (``$(arg)``, includes, properties,
macros, conditionals, ``${...}`` maths) is xacro's own.  The worker is a limit, not a
sandbox: xacro evaluates Python from the file with this process's rights (see
docs/trust.md); only expand trusted input.
"""

from __future__ import annotations

import atexit
import contextlib
import importlib.util
import json
import math
import os
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from ..errors import (
    BAD_ARGUMENT,
    BAD_ARGUMENT_TYPE,
    CODES,
    XACRO_CRASH,
    XACRO_MEMORY,
    XACRO_TIMEOUT,
    BadArgumentError,
    BadArgumentTypeError,
    Diagnostic,
    XacroError,
    install_hint,
)
from ..resolve import PackageHook, PackageResolver, _named_beside
from . import _xacro_child as _child

__all__ = ["DEFAULT_MEMORY", "DEFAULT_TIMEOUT", "INSTALL_HINT", "XacroResult", "expand_xacro",
           "expand_xacro_text"]

#: The command that installs xacro support.
INSTALL_HINT = install_hint("xacro")

#: Wall-clock seconds one expansion may take before its worker is killed.
DEFAULT_TIMEOUT = 30.0
#: Bytes of address space (``RLIMIT_AS``) the worker may use while expanding.
DEFAULT_MEMORY = 1 << 30

# Idle workers kept for the next expansion; a reply larger than _MAX_REPLY bytes is
# refused (the parser would refuse the text anyway, at 64 MiB by default).
_IDLE = 8
_MAX_REPLY = 1 << 28

_PathLike = str | os.PathLike[str]

# Run the worker file as a script without the working directory on sys.path (a file
# there named like a module xacro imports must not be picked up).
_BOOT = ("import sys\n"
         "if not getattr(sys.flags, 'safe_path', False): del sys.path[0]\n"
         "import runpy; runpy.run_path(sys.argv[1], run_name='__main__')")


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


def _error(message: str, file: str, line: int | None, code: str = "xacro-error"
           ) -> Diagnostic:
    return Diagnostic(code, CODES[code].severity, message, file, line, "")


def _have_xacro() -> bool:
    if "xacro" in sys.modules:  # a None entry means "cannot be imported"
        return sys.modules["xacro"] is not None
    try:
        return importlib.util.find_spec("xacro") is not None
    except (ImportError, ValueError):
        return False


def _missing(detail: str, shown: str) -> XacroError:
    msg = (f"expanding a xacro file needs the 'xacro' package ({detail}); install it with: "
           f"{INSTALL_HINT}")
    return XacroError(msg, (_error(msg, shown, None),))


# -- the one expansion entry point --------------------------------------------------------

def expand_xacro(path: _PathLike, args: Mapping[str, str] | None = None, *,
                 packages: Mapping[str, _PathLike] | None = None,
                 hook: PackageHook | None = None, use_env: bool = True,
                 timeout: float = DEFAULT_TIMEOUT, memory: int | None = DEFAULT_MEMORY
                 ) -> XacroResult:
    """Expand a xacro file into URDF text, in a worker process.

    Args:
        path: The ``.xacro`` file.
        args: Values for ``$(arg name)`` (like ``name:=value`` on xacro's command line);
            they override the files' ``<xacro:arg default=...>``.
        packages: ``{package: directory}`` for ``$(find package)``; wins over everything.
        hook: Called (in this process) with a package name the mapping lacks; returns a
            directory or None.
        use_env: Also look in ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``.
        timeout: Wall-clock seconds the expansion may take (default 30).
        memory: Bytes of address space the worker may use (default 1 GiB; None: no
            limit).  It counts the worker's whole interpreter, about 20 MB before xacro
            runs.

    Returns:
        The expanded text with its diagnostics.

    Raises:
        XacroError: The ``xacro`` extra is missing, or xacro failed (``xacro-error``,
            naming the ``.xacro`` file and, where it can be found, the line), or the
            expansion ran out of time (``xacro-timeout``) or memory (``xacro-memory``),
            or the worker died (``xacro-crash``).
        BadArgumentError: ``timeout`` or ``memory`` is not a positive number.
    """
    _check_limits(timeout, memory)
    src = Path(os.fspath(path))
    shown = str(path)
    if not src.is_file():
        msg = "cannot read the file: " + ("it is a directory" if src.is_dir() else
                                          "not a regular file" if src.exists() else
                                          "no such file")
        raise XacroError(None, (_error(msg, shown, None),))
    if not _have_xacro():
        raise _missing("No module named 'xacro'", shown)
    return _expand(str(src.resolve()), shown, None, args, packages, hook, use_env, timeout,
                   memory, src.parent)


def expand_xacro_text(text: str, args: Mapping[str, str] | None = None, *,
                      source: str = "<string>",
                      packages: Mapping[str, _PathLike] | None = None,
                      hook: PackageHook | None = None, use_env: bool = True,
                      timeout: float = DEFAULT_TIMEOUT, memory: int | None = DEFAULT_MEMORY
                      ) -> XacroResult:
    """Expand xacro text (the content of a ``.xacro`` file) in a worker process.

    As [`expand_xacro`][urdfkit.parse._xacro.expand_xacro], but relative includes and the
    walk up to a ``package.xml`` start from the working directory; ``source`` is the name
    errors give.
    """
    _check_limits(timeout, memory)
    if not isinstance(text, str):
        raise BadArgumentTypeError(f"xacro text must be str, got {type(text).__name__}",
                                   code=BAD_ARGUMENT_TYPE)
    if not _have_xacro():
        raise _missing("No module named 'xacro'", source)
    return _expand(source, source, text, args, packages, hook, use_env, timeout, memory,
                   Path.cwd())


def _check_limits(timeout: float, memory: int | None) -> None:
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) \
            or not math.isfinite(timeout) or timeout <= 0:
        raise BadArgumentError(f"xacro timeout must be a positive number of seconds, got "
                               f"{timeout!r}", code=BAD_ARGUMENT)
    if memory is not None and (isinstance(memory, bool) or not isinstance(memory, int)
                               or memory <= 0):
        raise BadArgumentError(f"xacro memory limit must be a positive number of bytes (or "
                               f"None), got {memory!r}", code=BAD_ARGUMENT)


def _expand(top: str, shown: str, text: str | None, args: Mapping[str, str] | None,
            packages: Mapping[str, _PathLike] | None, hook: PackageHook | None,
            use_env: bool, timeout: float, memory: int | None, search_from: Path
            ) -> XacroResult:
    resolver = PackageResolver(packages=dict(packages or {}), hook=hook, use_env=use_env,
                               search_from=search_from)
    try:
        cwd = os.getcwd()
    except OSError:
        cwd = str(search_from)
    request = {"op": "expand", "path": top, "shown": shown, "cwd": cwd, "text": text,
               "args": {str(k): str(v) for k, v in (args or {}).items()},
               "env": dict(os.environ), "memory": memory}
    reply = _run(request, timeout, memory, shown, lambda name, here: _find(resolver, name, here))
    if reply.get("kind") == "missing":
        raise _missing(str(reply.get("message")), shown)
    if reply["op"] == "error":
        line = reply.get("line")
        raise XacroError(None, (_error(str(reply["message"]), str(reply["file"]),
                                       line if isinstance(line, int) else None),))
    diags = _printed_diagnostics(str(reply.get("printed", "")), top, shown, text)
    files = tuple(str(f) for f in reply.get("files", []))
    return XacroResult(str(reply["text"]), f"{shown} (expanded)", tuple(diags), files)


def _find(resolver: PackageResolver, name: str, here: str | None) -> dict[str, Any]:
    """The answer to the worker's ``$(find name)``: a directory, or why there is none.

    What the caller names (mapping, then hook) is trusted as is; the rest must look like
    the package (package.xml or folder name), as PackageResolver decides.
    """
    try:
        given = resolver.packages.get(name)
        if given is None and resolver.hook is not None:
            given = resolver.hook(name)
        found = Path(given) if given is not None else resolver.find(name)
        if found is None and here is not None:
            # A package next to an included file (the walk up starts from it too).
            found = PackageResolver(packages={}, use_env=False,
                                    search_from=Path(here)).find(name)
        if found is None and here is not None:  # trusted code: a folder so named beside
            found = _named_beside(name, Path(here))
        if found is None and resolver.search_from is not None:
            found = _named_beside(name, resolver.search_from)
        if found is not None:
            return {"dir": str(found)}
        tried = list(dict.fromkeys(resolver.tried(name)))
    except Exception as exc:  # a hook or a path the OS refuses: the package is not found
        return {"dir": None, "message": f"$(find {name}): {type(exc).__name__}: {exc}"}
    where = f"; looked in {', '.join(tried[:6])}" + (" ..." if len(tried) > 6 else "") \
        if tried else ""
    return {"dir": None, "message": f"$(find {name}): package {name!r} not found (give "
            f"packages={{{name!r}: DIR}}, or set ROS_PACKAGE_PATH){where}"}


# -- workers ------------------------------------------------------------------------------

class _Timeout(Exception):
    pass


class _Died(Exception):
    pass


class _TooBig(Exception):
    pass


class _CannotStart(Exception):
    pass


class _Worker:
    """One child interpreter running `urdfkit.parse._xacro_child`."""

    def __init__(self) -> None:
        self.log: IO[bytes] = tempfile.TemporaryFile()  # noqa: SIM115 (closed in close())
        env = dict(os.environ)
        # The worker imports what this process can import (xacro may come from sys.path).
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
        try:
            self.proc = subprocess.Popen(
                [sys.executable, "-c", _BOOT, _child.__file__], stdin=subprocess.PIPE,
                stdout=subprocess.PIPE, stderr=self.log, env=env, close_fds=True)
        except (OSError, ValueError) as err:  # no interpreter, no processes or fds left
            self.log.close()
            raise _CannotStart(str(err)) from err
        self.buf = bytearray()
        self.pid = os.getpid()
        self.received = 0  # messages read (a reused worker that dies before any is retried)

    def send(self, message: dict[str, Any]) -> None:
        stdin = self.proc.stdin
        assert stdin is not None
        try:
            stdin.write(json.dumps(message).encode("utf-8") + b"\n")
            stdin.flush()
        except OSError as err:  # the worker is gone
            raise _Died from err

    def receive(self, deadline: float) -> dict[str, Any]:
        """The next message, waiting until ``deadline`` (time.monotonic())."""
        stdout = self.proc.stdout
        assert stdout is not None
        fd = stdout.fileno()
        while True:
            end = self.buf.find(b"\n")
            if end >= 0:
                line = bytes(self.buf[:end])
                del self.buf[:end + 1]
                try:
                    message = json.loads(line)
                except ValueError as err:
                    raise _Died from err
                if not isinstance(message, dict):
                    raise _Died
                self.received += 1
                return message
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise _Timeout
            ready, _, _ = select.select([fd], [], [], remaining)
            if not ready:
                raise _Timeout
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                raise _Died
            self.buf += chunk
            if len(self.buf) > _MAX_REPLY:
                raise _TooBig

    def crash_report(self) -> str:
        """How the worker ended, and the last lines it wrote to its stderr."""
        self.kill()
        rc = self.proc.returncode
        if rc is not None and rc < 0:
            try:
                how = f"killed by signal {signal.Signals(-rc).name}"
            except ValueError:
                how = f"killed by signal {-rc}"
        else:
            how = f"exited with status {rc}"
        try:
            self.log.seek(0, os.SEEK_END)
            size = self.log.tell()
            self.log.seek(max(0, size - 2000))
            tail = self.log.read().decode("utf-8", "replace")
        except (OSError, ValueError):
            tail = ""
        lines = _child.clean_lines(tail)
        return how + (f" ({' | '.join(lines[-3:])})" if lines else "")

    def kill(self) -> None:
        if self.proc.returncode is None:
            with contextlib.suppress(OSError):
                self.proc.kill()
            self.proc.wait()
        self.close_files()

    def close_files(self) -> None:
        for f in (self.proc.stdin, self.proc.stdout):
            if f is not None:
                with contextlib.suppress(OSError):
                    f.close()

    def close(self) -> None:
        """End an idle worker (closing its stdin ends its loop; it is killed anyway)."""
        self.kill()
        self.log.close()


_POOL: list[_Worker] = []
_POOL_LOCK = threading.Lock()


def _take() -> _Worker | None:
    """An idle worker of this process, or None."""
    with _POOL_LOCK:
        while _POOL:
            w = _POOL.pop()
            if w.pid != os.getpid():
                continue  # inherited through fork: the parent's, not ours to use or end
            if w.proc.poll() is None:
                return w
            w.close()
    return None


def _give_back(w: _Worker) -> None:
    with _POOL_LOCK:
        if w.pid == os.getpid() and len(_POOL) < _IDLE and w.proc.poll() is None:
            _POOL.append(w)
            return
    w.close()


@atexit.register
def _close_all() -> None:
    with _POOL_LOCK:
        workers = [w for w in _POOL if w.pid == os.getpid()]
        _POOL.clear()
    for w in workers:
        w.close()


def _run(request: dict[str, Any], timeout: float, memory: int | None, shown: str,
         find: Any) -> dict[str, Any]:
    """Send one request to a worker and serve its ``find`` questions until it replies."""
    worker = _take()
    fresh = worker is None
    try:
        if worker is None:
            worker = _Worker()
    except _CannotStart as err:
        raise _start_error(shown, str(err)) from None
    while True:
        try:
            reply = _exchange(worker, request, timeout, find)
        except _Died:
            if not fresh and not worker.received:
                # An idle worker that died (killed from outside): start a fresh one.
                worker.close()
                try:
                    worker, fresh = _Worker(), True
                except _CannotStart as err:
                    raise _start_error(shown, str(err)) from None
                continue
            diag = _crash_error(worker, shown)
            worker.close()
            raise XacroError(None, (diag,)) from None
        except _Timeout:
            worker.close()
            raise XacroError(None, (_error(
                f"expanding the file took longer than the limit of {timeout:g} s and was "
                "stopped (a runaway ${...} expression, a macro that expands too often, or "
                "an include of a named pipe or device); if the file is trusted and only "
                "slow, raise the limit with xacro_timeout= (--xacro-timeout on the command "
                "line)", shown, None, XACRO_TIMEOUT),)) from None
        except _TooBig:
            worker.close()
            raise _memory_error(shown, memory, f"the expanded text is larger than "
                                f"{_MAX_REPLY >> 20} MiB") from None
        except BaseException:  # KeyboardInterrupt, or a bug: the worker's state is unknown
            worker.close()
            raise
        return _settle_reply(worker, reply, memory, shown)


def _exchange(worker: _Worker, request: dict[str, Any], timeout: float, find: Any
              ) -> dict[str, Any]:
    deadline = time.monotonic() + timeout
    worker.received = 0
    worker.send(request)
    while True:
        message = worker.receive(deadline)
        if message.get("op") == "find":
            worker.send(find(str(message.get("name")), message.get("from")))
            continue
        if message.get("op") in ("done", "error"):
            return message
        raise _Died


def _settle_reply(worker: _Worker, reply: dict[str, Any], memory: int | None, shown: str
                  ) -> dict[str, Any]:
    if reply.get("kind") == "memory":  # the worker exits after a memory error
        worker.close()
        raise _memory_error(shown, memory, "")
    _give_back(worker)
    return reply


def _crash_error(worker: _Worker, shown: str) -> Diagnostic:
    report = worker.crash_report()
    if "MemoryError" in report or "Cannot allocate memory" in report:
        return _error(f"the xacro worker ran out of memory while expanding the file "
                      f"({report}); if the file is trusted, raise the limit with "
                      "xacro_memory= (--xacro-memory on the command line)", shown, None,
                      XACRO_MEMORY)
    return _error(f"the xacro worker process died while expanding the file ({report}); the "
                  "file, or a Python module it runs, crashed the interpreter: expand it with "
                  "the xacro command to see more, and only expand files you trust", shown,
                  None, XACRO_CRASH)


def _start_error(shown: str, detail: str) -> XacroError:
    return XacroError(None, (_error(
        f"cannot start the xacro worker process ({detail}); check that {sys.executable!r} "
        "runs and that the system has processes and file descriptors to spare", shown, None,
        XACRO_CRASH),))


def _memory_error(shown: str, memory: int | None, detail: str) -> XacroError:
    limit = "its memory limit" if memory is None else \
        f"the memory limit of {memory / (1 << 20):g} MiB"
    more = f" ({detail})" if detail else ""
    return XacroError(None, (_error(
        f"expanding the file needed more than {limit} and was stopped{more} (a huge "
        "${...} value, or a macro that expands too often); if the file is trusted, raise "
        "the limit with xacro_memory= (--xacro-memory on the command line)", shown, None,
        XACRO_MEMORY),))


# -- what xacro printed -------------------------------------------------------------------

def _printed_diagnostics(printed: str, top: str, shown: str, text: str | None = None
                         ) -> list[Diagnostic]:
    """Group what xacro printed into one ``xacro-warning`` per message.

    xacro prints a message line, then where it was (``when processing file: F``,
    ``included from: G``, ``when instantiating macro: m (F)``); the line is the
    first one in F that holds the symbol or text the message names.
    """
    sev = CODES["xacro-warning"].severity
    groups: list[tuple[str, str | None]] = []
    for s in _child.clean_lines(printed):
        loc = _child.LOCATION.match(s)
        mloc = _child.MACRO_LOCATION.match(s)
        if loc or mloc:
            if groups and groups[-1][1] is None:
                file = mloc.group(3) if mloc else loc.group(2) if loc else None
                groups[-1] = (groups[-1][0], file)
            continue
        groups.append((_child.PRINTED_PREFIX.sub("", s), None))
    seen: set[tuple[str, str]] = set()
    out: list[Diagnostic] = []
    for message, file in groups:
        # xacro names text input "string" (its file stack holds None).
        unnamed = file in (None, "???") or (text is not None and file == "string")
        real = top if unnamed or file is None else file
        where = _child.show(real, top, shown)
        if (message, where) in seen:
            continue
        seen.add((message, where))
        needles = _child.warning_needles(message)
        line = _child.line_in(text, needles) if text is not None and real == top else \
            _child.line_of(real, needles)
        out.append(Diagnostic("xacro-warning", sev, message, where, line, ""))
    return out
