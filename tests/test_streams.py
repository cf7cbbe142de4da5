"""File objects: read in bounded chunks under the same size limit as paths, and text-mode
streams of UTF-16 or Latin-1 files load or fail with a coded error."""

from __future__ import annotations

import os
import threading
import time
import tracemalloc
from pathlib import Path

import pytest

import urdfkit
from conftest import EXAMPLES, load_quiet
from urdfkit import URDFError

PLANAR = (EXAMPLES / "planar2.urdf").read_text(encoding="utf-8")
# The body without its declaration, so each test can give its own.
BODY = PLANAR.split("?>", 1)[1] if PLANAR.startswith("<?xml") else PLANAR


def test_dev_zero_binary_is_refused_quickly_without_memory_error() -> None:
    tracemalloc.start()
    t0 = time.perf_counter()
    with open("/dev/zero", "rb") as fh, pytest.raises(URDFError) as info:
        urdfkit.load(fh)
    elapsed = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert info.value.code == "xml-limit" and "/dev/zero" in str(info.value)
    assert elapsed < 10  # about 0.2 s here: 64 MiB read in 1 MiB chunks
    # Chunks of the limit (64 MiB) and their join: bounded by a small multiple of it.
    assert peak < 4 * (64 << 20)


def test_dev_zero_text_mode_is_refused_too() -> None:
    with open("/dev/zero", encoding="utf-8") as fh, pytest.raises(URDFError) as info:
        urdfkit.load(fh, max_bytes=1 << 20)
    assert info.value.code == "xml-limit"


def test_streams_have_the_limit_paths_have(tmp_path: Path) -> None:
    path = tmp_path / "r.urdf"
    path.write_text(PLANAR, encoding="utf-8")
    size = path.stat().st_size
    for limit, ok in ((size, True), (size - 1, False)):
        outcomes = []
        for source in (lambda: path, lambda: open(path, "rb")):  # noqa: SIM115
            src = source()
            try:
                load_quiet(src, max_bytes=limit)
                outcomes.append(True)
            except URDFError as err:
                assert err.code == "xml-limit"
                outcomes.append(False)
            finally:
                if hasattr(src, "close"):
                    src.close()
        assert outcomes == [ok, ok]


def test_endless_pipe_is_refused() -> None:
    """A writer that never stops: the reader stops at the limit and says so."""
    r, w = os.pipe()
    stop = threading.Event()

    def feed() -> None:
        try:
            os.write(w, b"<robot name='r'>")
            while not stop.is_set():
                os.write(w, b"<!-- x -->" * 1000)
        except OSError:  # the reader closed its end
            pass
        finally:
            os.close(w)

    t = threading.Thread(target=feed, daemon=True)
    t.start()
    try:
        with os.fdopen(r, "rb") as fh, pytest.raises(URDFError) as info:
            urdfkit.load(fh, max_bytes=2 << 20)
        assert info.value.code == "xml-limit"
    finally:
        stop.set()
        t.join(5)


@pytest.mark.parametrize(("encoding", "declared"), [
    ("utf-16", "UTF-16"), ("utf-16", None), ("latin-1", "ISO-8859-1"),
    ("cp1252", "windows-1252")])
def test_text_mode_stream_of_another_encoding_loads(tmp_path: Path, encoding: str,
                                                    declared: str | None) -> None:
    """Opened with open(path) (UTF-8 text): read again as bytes, the BOM or declaration
    decides.  The name holds an e-acute, which the three encodings spell differently."""
    decl = f'<?xml version="1.0" encoding="{declared}"?>' if declared else ""
    text = decl + BODY.replace('name="planar2"', 'name="plan\u00e9"')
    path = tmp_path / "r.urdf"
    path.write_bytes(text.encode(encoding))
    with open(path, encoding="utf-8") as fh:
        robot = load_quiet(fh)
    assert robot.name == "plan\u00e9"
    with open(path, "rb") as fh:
        assert load_quiet(fh) == robot
    with open(path, encoding=encoding) as fh:  # the right encoding given: works as well
        assert load_quiet(fh) == robot


def test_undeclared_latin1_is_a_coded_error(tmp_path: Path) -> None:
    path = tmp_path / "r.urdf"
    path.write_bytes(BODY.replace('name="planar2"', 'name="plan\u00e9"').encode("latin-1"))
    with open(path, encoding="utf-8") as fh, pytest.raises(URDFError) as info:
        urdfkit.load(fh)
    assert info.value.code == "xml-syntax" and str(path) in str(info.value)


def test_unseekable_text_stream_that_cannot_decode_is_a_coded_error() -> None:
    r, w = os.pipe()
    os.write(w, BODY.replace('name="planar2"', 'name="plan\u00e9"').encode("latin-1"))
    os.close(w)
    with os.fdopen(r, encoding="utf-8") as fh, pytest.raises(URDFError) as info:
        urdfkit.load(fh)
    assert info.value.code == "xml-syntax"
    assert "binary mode" in str(info.value) and "utf-8" in str(info.value)
    assert not isinstance(info.value, UnicodeDecodeError)
