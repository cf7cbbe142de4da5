"""Atomic file writes: the target holds its old content or the whole new one, never a part.

Every file urdfkit writes (``dump``, each command's ``-o``) goes through
[`write_atomic`][urdfkit._fileio.write_atomic]: the text is encoded first (so an
unencodable character fails before anything is touched), written to a temporary file in
the target's folder, flushed and fsynced, then renamed over the target with
`os.replace` (atomic on POSIX and Windows within one file system).  On any failure the
temporary file is removed and the target is left as it was.  A target that exists keeps
its permission bits; one that is not a regular file (``/dev/stdout``, a named pipe) is
written to directly, as there is nothing to replace.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
from collections.abc import Callable
from typing import IO

from .errors import UNENCODABLE, WRITE_FAILED, WriteError

__all__ = ["encode_text", "write_atomic", "write_atomic_with"]


def encode_text(text: str, encoding: str = "utf-8", *, target: str = "<output>") -> bytes:
    """``text`` encoded, or a [`WriteError`][urdfkit.errors.WriteError] (``unencodable``)
    naming the first character the encoding cannot hold and where it is."""
    try:
        return text.encode(encoding)
    except UnicodeEncodeError as err:
        bad = text[err.start:err.end]
        line = text.count("\n", 0, err.start) + 1
        raise WriteError(
            f"cannot write {target!r}: {bad!r} at line {line} cannot be encoded as "
            f"{encoding} (a lone surrogate comes from a name that was not valid UTF-8); "
            "nothing was written", code=UNENCODABLE, filename=target) from None


def write_atomic(path: str | os.PathLike[str], data: str | bytes,
                 encoding: str = "utf-8") -> None:
    """Write ``data`` (text is encoded with ``encoding`` first) to ``path`` atomically.

    Raises:
        WriteError: ``unencodable`` when text cannot be encoded, ``write-failed`` when
            the file cannot be written; in both cases ``path`` is as it was.
    """
    target = os.fspath(path)
    payload = data if isinstance(data, bytes) else encode_text(data, encoding,
                                                                target=target)
    write_atomic_with(target, lambda fh: fh.write(payload))


def write_atomic_with(path: str | os.PathLike[str], produce: Callable[[IO[bytes]], object]
                      ) -> None:
    """Call ``produce`` with a binary file object for a temporary file next to ``path``,
    then fsync it and rename it over ``path`` (for writers that need a file object, such
    as matplotlib's ``savefig``).  Exceptions other than ``OSError`` raised by
    ``produce`` propagate unchanged, after the temporary file is removed.

    Raises:
        WriteError: ``write-failed``; ``path`` is as it was.
    """
    target = os.fspath(path)
    real = os.path.realpath(target)  # a symlink is written through, not replaced
    folder = os.path.dirname(real)
    mode: int | None = None
    try:
        st = os.stat(target)  # through symlinks (/dev/stdout to a pipe has no real path)
        if stat.S_ISDIR(st.st_mode):
            raise WriteError(f"cannot write {target!r}: it is a folder", filename=target)
        if stat.S_ISREG(st.st_mode) and not _is_device_path(target):
            mode = stat.S_IMODE(st.st_mode)
        else:  # a device or pipe (-o /dev/stdout): there is nothing to replace
            _write_through(target, produce)
            return
    except FileNotFoundError:
        pass
    except OSError as err:
        raise _failed(target, err) from None
    fd, tmp = _create_temp(folder, target)
    try:
        with os.fdopen(fd, "wb") as fh:
            produce(fh)
            fh.flush()
            os.fsync(fh.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, real)
    except BaseException as err:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(err, OSError) and not isinstance(err, WriteError):
            raise _failed(target, err) from None
        raise
    _sync_folder(folder)


def _is_device_path(target: str) -> bool:
    """``/dev/stdout``, ``/dev/fd/3``, ``/proc/self/fd/1``: names of open descriptors,
    which must be written through even when they lead to a regular file."""
    return os.path.abspath(target).startswith(("/dev/", "/proc/"))


def _write_through(target: str, produce: Callable[[IO[bytes]], object]) -> None:
    try:
        with open(target, "wb") as fh:
            produce(fh)
    except OSError as err:
        if isinstance(err, WriteError):
            raise
        raise _failed(target, err) from None


def _create_temp(folder: str, target: str) -> tuple[int, str]:
    """A new, empty temporary file in ``folder``, created with the mode a new file gets
    (0o666 less the umask, which is never changed), as (descriptor, path)."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    for _ in range(100):
        tmp = os.path.join(folder, f".{os.path.basename(target)[:40]}.{secrets.token_hex(6)}.tmp")
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue
        except OSError as err:
            raise _failed(target, err) from None
    raise WriteError(f"cannot write {target!r}: no free temporary name in {folder!r}",
                     filename=target)


def _failed(target: str, err: OSError) -> WriteError:
    why = err.strerror or str(err)
    return WriteError(f"cannot write {target!r}: {why}; the file was left as it was",
                      code=WRITE_FAILED, filename=target)


def _sync_folder(folder: str) -> None:
    """Make the rename durable where the platform allows (POSIX folders can be fsynced)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        with contextlib.suppress(OSError):
            os.fsync(fd)
    finally:
        os.close(fd)
