"""Hostile input: XXE, DTDs, entity bombs, oversized and deeply nested documents.

Each test checks that the document is refused with a located :class:`urdfkit.URDFError`
of a stable code (or loaded, for the large-but-legal chain), and, for the external
references, that the referenced file is never even opened: the target is a named pipe,
and a watcher thread notices if anyone opens its reading end.
"""

from __future__ import annotations

import os
import socket
import sys
import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from lxml import etree

import urdfkit
from urdfkit import URDFError, URDFWarning

SECRET = "URDFKIT-SECRET-7f3a9c"


def _first(err: pytest.ExceptionInfo[URDFError]) -> urdfkit.Diagnostic:
    d = err.value.diagnostic
    assert d is not None
    return d


@contextmanager
def _watched_pipe(tmp_path: Path) -> Iterator[tuple[Path, threading.Event]]:
    """A named pipe, and an event set if anything opens it for reading.

    Opening a FIFO's write end with O_NONBLOCK fails (ENXIO) while nobody reads it, so
    a thread that keeps trying learns whether the parser opened the file.  If it did,
    the thread writes the secret and closes, so a faulty parser gets content instead of
    hanging the test.
    """
    fifo = tmp_path / "secret.fifo"
    os.mkfifo(fifo)
    opened = threading.Event()
    stop = threading.Event()

    def watch() -> None:
        while not stop.is_set():
            try:
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
            except OSError:
                stop.wait(0.001)
                continue
            opened.set()
            try:
                os.write(fd, f'<!ENTITY secret "{SECRET}">'.encode())
            finally:
                os.close(fd)
            return

    t = threading.Thread(target=watch, daemon=True)
    t.start()
    try:
        yield fifo, opened
    finally:
        stop.set()
        t.join(timeout=5)


pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="named pipes are POSIX")


@pytest.fixture
def secret_file(tmp_path: Path) -> Path:
    p = tmp_path / "secret.txt"
    p.write_text(SECRET)
    return p


@pytest.mark.parametrize("template", [
    # general external entity, used in an attribute and in text
    '<!DOCTYPE robot [<!ENTITY x SYSTEM "{url}">]>\n<robot name="&x;"><link name="a"/></robot>',
    '<!DOCTYPE robot [<!ENTITY x SYSTEM "{url}">]>\n<robot name="r"><link name="a">&x;</link>'
    "</robot>",
    # parameter entity pulled into the internal subset
    '<!DOCTYPE robot [<!ENTITY % p SYSTEM "{url}"> %p;]>\n<robot name="&secret;">'
    '<link name="a"/></robot>',
    # external DTD subset, with and without a public id
    '<!DOCTYPE robot SYSTEM "{url}">\n<robot name="&secret;"><link name="a"/></robot>',
    '<!DOCTYPE robot PUBLIC "-//x//DTD x//EN" "{url}">\n<robot name="r"><link name="a"/></robot>',
])
def test_external_references_are_never_opened(tmp_path: Path, template: str) -> None:
    with _watched_pipe(tmp_path) as (fifo, opened):
        doc = template.format(url=fifo.as_uri())
        with pytest.raises(URDFError) as err:
            urdfkit.loads(doc)
        plain = template.format(url=str(fifo))
        with pytest.raises(URDFError) as err2:
            urdfkit.loads(plain)
    assert not opened.is_set(), "the parser opened the external file"
    for e in (err, err2):
        assert _first(e).code == "xml-entity"
        assert SECRET not in str(e.value)


def test_xxe_to_a_readable_file_leaks_nothing(secret_file: Path) -> None:
    # Reference: lxml's default parser *does* expand this entity, so the test can fail.
    doc = (f'<!DOCTYPE robot [<!ENTITY x SYSTEM "{secret_file.as_uri()}">]>\n'
           '<robot name="r"><link name="a"><visual><geometry><box size="1 1 1"/></geometry>'
           "</visual>&x;</link></robot>")
    expanded = etree.fromstring(doc.encode(), etree.XMLParser(resolve_entities=True))
    assert SECRET in etree.tostring(expanded, encoding="unicode")
    with pytest.raises(URDFError) as err:
        urdfkit.loads(doc)
    assert _first(err).code == "xml-entity"
    assert SECRET not in str(err.value)
    # The file path form too, through load().
    path = secret_file.parent / "xxe.urdf"
    path.write_text(doc)
    with pytest.raises(URDFError) as err2:
        urdfkit.load(path)
    assert SECRET not in str(err2.value)


def test_network_dtd_is_never_fetched() -> None:
    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    server.setblocking(False)
    port = server.getsockname()[1]
    try:
        doc = (f'<!DOCTYPE robot SYSTEM "http://127.0.0.1:{port}/robot.dtd">\n'
               '<robot name="r"><link name="a"/></robot>')
        with pytest.raises(URDFError) as err:
            urdfkit.loads(doc)
        assert _first(err).code == "xml-entity"
        with pytest.raises(BlockingIOError):
            server.accept()  # nobody connected
    finally:
        server.close()


def _billion_laughs(levels: int = 10) -> str:
    ents = ['<!ENTITY lol0 "lol">'] + [
        f'<!ENTITY lol{i} "{f"&lol{i - 1};" * 10}">' for i in range(1, levels)]
    return ("<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n" + "\n".join(ents) + "\n]>\n"
            f'<robot name="r"><link name="a">&lol{levels - 1};</link></robot>')


def test_billion_laughs_is_refused() -> None:
    # 10 levels of 10x expansion: 3 * 10^9 characters if expanded.
    with pytest.raises(URDFError) as err:
        urdfkit.loads(_billion_laughs())
    assert _first(err).code in ("xml-limit", "xml-entity")


def test_billion_laughs_in_an_attribute_is_refused() -> None:
    doc = _billion_laughs().replace('<robot name="r"><link name="a">&lol9;</link>',
                                    '<robot name="&lol9;"><link name="a"/>')
    with pytest.raises(URDFError) as err:
        urdfkit.loads(doc)
    assert _first(err).code in ("xml-limit", "xml-entity")


def test_quadratic_blowup_is_refused() -> None:
    # One 100 kB entity referenced 10^4 times: 1 GB if expanded, 0.1 MB of input.
    big = "x" * 100_000
    doc = (f'<!DOCTYPE robot [<!ENTITY b "{big}">]>\n<robot name="r">'
           f'<link name="{"&b;" * 10_000}"/></robot>')
    with pytest.raises(URDFError) as err:
        urdfkit.loads(doc)
    assert _first(err).code in ("xml-limit", "xml-entity")


def test_internal_entity_that_is_harmless_is_still_refused() -> None:
    # urdfkit never expands entities, even small ones: a URDF never needs them.
    doc = '<!DOCTYPE robot [<!ENTITY n "base">]>\n<robot name="r"><link name="&n;"/></robot>'
    with pytest.raises(URDFError) as err:
        urdfkit.loads(doc)
    d = _first(err)
    assert (d.code, d.line) == ("xml-entity", 1)


def test_undefined_entity_is_a_syntax_error() -> None:
    with pytest.raises(URDFError) as err:
        urdfkit.loads('<robot name="&nbsp;"><link name="a"/></robot>')
    assert _first(err).code == "xml-syntax"
    assert "nbsp" in _first(err).message


def test_100_mb_file_is_refused_unread(tmp_path: Path) -> None:
    path = tmp_path / "huge.urdf"
    with path.open("wb") as f:  # a sparse file: 100 MB on paper, nothing on disk
        f.write(b'<robot name="r"><link name="a"/><!--')
        f.truncate(100 * 2**20)
    assert path.stat().st_size == 100 * 2**20
    with pytest.raises(URDFError) as err:
        urdfkit.load(path)
    d = _first(err)
    assert d.code == "xml-limit"
    assert str(100 * 2**20) in d.message and str(urdfkit.parse._xml.MAX_BYTES) in d.message


def test_100_mb_text_is_refused() -> None:
    data = b'<robot name="r"><link name="a"/><!--' + b"x" * (100 * 2**20) + b"--></robot>"
    with pytest.raises(URDFError) as err:
        urdfkit.loads(data)
    assert _first(err).code == "xml-limit"


def test_size_limit_is_adjustable() -> None:
    doc = '<robot name="r"><link name="a"/></robot>'
    with pytest.raises(URDFError) as err:
        urdfkit.loads(doc, max_bytes=10)
    assert _first(err).code == "xml-limit"
    assert urdfkit.loads(doc, max_bytes=len(doc)).links[0].name == "a"


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
def test_endless_device_is_read_only_up_to_the_limit() -> None:
    # st_size is 0: the reader goes on, bounded by max_bytes, and the document is refused.
    with pytest.raises(URDFError) as err:
        urdfkit.load("/dev/zero", max_bytes=100_000)
    assert _first(err).code == "xml-limit"
    assert "100001 bytes" in _first(err).message


def test_file_larger_than_a_read_is_read_whole(tmp_path: Path) -> None:
    doc = tmp_path / "r.urdf"
    doc.write_text('<robot name="r">' + "<link name='a'/>" + " " * 70_000 + "</robot>")
    assert len(urdfkit.load(doc).links) == 1


def test_huge_text_node_is_refused() -> None:
    # libxml2's own limit (10 MB per text node without huge_tree) stays on.
    data = b'<robot name="r"><link name="a">' + b"x" * (20 * 2**20) + b"</link></robot>"
    with pytest.raises(URDFError) as err:
        urdfkit.loads(data)
    assert _first(err).code == "xml-limit"


def test_deep_nesting_is_refused_cleanly() -> None:
    n = 100_000
    doc = '<robot name="r"><link name="a"/>' + "<x>" * n + "</x>" * n + "</robot>"
    with pytest.raises(URDFError) as err:
        urdfkit.loads(doc)
    d = _first(err)
    assert d.code == "xml-limit"
    assert d.line == 1 and "depth" in d.message


def test_nesting_within_the_limit_loads_and_round_trips() -> None:
    # 200 levels of vendor content (libxml2's limit is 256): kept verbatim, no RecursionError.
    doc = ('<robot name="r"><link name="a"/><gazebo>' + "<x>" * 200 + "</x>" * 200
           + "</gazebo></robot>")
    robot = urdfkit.loads(doc, strict=True)
    again = urdfkit.loads(urdfkit.dumps(robot, style="canonical"), strict=True)
    assert again == robot
    assert urdfkit.dumps(again, style="canonical").count("<x") == 200  # the innermost is written <x/>


def _chain(n: int) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(n))
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for i in range(n - 1))
    return f'<robot name="chain">{links}{joints}</robot>'


def test_10000_link_chain_loads() -> None:
    n = 10_000
    text = _chain(n)
    with warnings.catch_warnings():
        warnings.simplefilter("error", URDFWarning)
        robot = urdfkit.loads(text, strict=True)
    # Reference: lxml counts the elements independently of urdfkit.
    tree = etree.fromstring(text.encode())
    assert len(robot.links) == len(tree.findall("link")) == n
    assert len(robot.joints) == len(tree.findall("joint")) == n - 1
    assert robot.root == "l0"
    assert robot.dof == n - 1
    assert robot.leaves == ("l9999",)
    assert urdfkit.loads(urdfkit.dumps(robot, style="canonical")) == robot


def test_10000_link_chain_compiles_and_moves() -> None:
    import numpy as np

    from urdfkit.tree import KinematicTree

    robot = urdfkit.loads(_chain(10_000), strict=True)
    tree = KinematicTree.from_robot(robot)
    assert tree.dof == 9_999
    # Hand calculation: every joint turns about z at the same point, so the tip is
    # Rz(sum(q)) at the origin.
    q = np.full(9_999, 1e-4)
    T = robot.fk(q, link="l9999")
    c, s = np.cos(q.sum()), np.sin(q.sum())
    np.testing.assert_allclose(T[:3, :3], [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-9)
    np.testing.assert_allclose(T[:3, 3], 0.0, atol=1e-12)


def test_xinclude_is_not_processed(secret_file: Path) -> None:
    doc = ('<robot name="r" xmlns:xi="http://www.w3.org/2001/XInclude">'
           f'<xi:include href="{secret_file}" parse="text"/><link name="a"/></robot>')
    robot = urdfkit.loads(doc, strict=True)
    assert SECRET not in urdfkit.dumps(robot, style="canonical")
    assert len(robot.extras) == 1  # kept as an opaque element
