"""Mutation fuzzing of the loader and the CLI against the error contract.

The contract, for any input:

* ``urdfkit.loads`` returns a :class:`~urdfkit.Robot` or raises :class:`~urdfkit.URDFError`;
  nothing else escapes (no AttributeError, KeyError, IndexError, TypeError, RecursionError,
  MemoryError, UnicodeError ...), in either policy;
* the time per input is bounded (hypothesis' deadline, with a generous margin);
* when it returns, writing and reading again gives an equal model;
* ``urdfkit check FILE`` never prints a traceback and exits 0 or 1.

Inputs are real URDFs (example-robot-data and the quirks corpus) mutated structurally
(delete, duplicate, move and swap elements; delete, copy and corrupt attributes; rename
tags) and as bytes (truncate, splice, insert random bytes or Unicode, inject a DOCTYPE with
entities).  The default run is bounded for CI; set ``URDFKIT_FUZZ_EXAMPLES`` to run longer,
and see ``fuzz/`` for the coverage-guided harness.
"""

from __future__ import annotations

import copy
import io
import math
import os
import warnings
from collections.abc import Callable
from contextlib import redirect_stderr, redirect_stdout
from datetime import timedelta
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lxml import etree

import urdfkit
from conftest import erd_urdfs
from urdfkit import URDFError, URDFWarning
from urdfkit.cli import main as cli_main

EXAMPLES = int(os.environ.get("URDFKIT_FUZZ_EXAMPLES", "0")) or None
FUZZ = settings(
    max_examples=EXAMPLES or 3000,
    deadline=timedelta(seconds=5),  # a hang guard, not a speed test
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                           HealthCheck.filter_too_much],
)

QUIRKS = Path(__file__).parent / "data" / "quirks"
_SEED_PATHS = [p for p in erd_urdfs() if p.stat().st_size <= 60_000] + sorted(QUIRKS.glob("*.urdf"))
SEEDS: dict[str, bytes] = {p.name: p.read_bytes() for p in _SEED_PATHS}
SEED_NAMES = sorted(SEEDS)
_PLAIN = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)

# Values that have broken URDF parsers, and the attributes worth corrupting.
BAD_VALUES = [
    "", " ", "0", "-0", "1 0", "1 0 0 0", "1,5 0 0", "1.0f", "${pi/2}", "pi", "inf", "-inf",
    "nan", "1e400", "-1e-400", "0x10", "1_0", "\u0661", "\t", "0\t0\t0", "0\n0 0", "1e", "--1",
    "+", ".", "1..0", "None", "true", "[1, 2, 3]", "\x00", "\ud7ff", "a" * 300, "-1", "-1 -1 -1",
    "0 0 0", "1e308 1e308 1e308", "9" * 400, "Revolute", "REVOLUTE", "hinge", "fixed ",
]
TAGS = ["robot", "link", "joint", "material", "color", "texture", "inertial", "origin", "mass",
        "inertia", "visual", "collision", "geometry", "box", "cylinder", "sphere", "mesh",
        "capsule", "parent", "child", "axis", "limit", "dynamics", "calibration", "mimic",
        "safety_controller", "transmission", "type", "actuator", "hardwareInterface",
        "mechanicalReduction", "gazebo", "sensor", "plugin", "{urn:x}vendor", "robotx"]
ATTRS = ["name", "type", "link", "xyz", "rpy", "quat_xyzw", "size", "radius", "length",
         "filename", "scale", "rgba", "value", "ixx", "ixy", "izz", "lower", "upper", "effort",
         "velocity", "joint", "multiplier", "offset", "damping", "friction", "k_velocity",
         "reference", "version", "acceleration"]
DOCTYPES = [
    '<!DOCTYPE robot [<!ENTITY a "0">]>',
    '<!DOCTYPE robot [<!ENTITY a0 "lol"><!ENTITY a1 "&a0;&a0;&a0;&a0;&a0;&a0;&a0;&a0;">'
    '<!ENTITY a2 "&a1;&a1;&a1;&a1;&a1;&a1;&a1;&a1;&a1;">]>',
    '<!DOCTYPE robot SYSTEM "file:///etc/passwd">',
    '<!DOCTYPE robot [<!ENTITY % p SYSTEM "file:///etc/hostname"> %p;]>',
    '<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/hostname">]>',
    "<!DOCTYPE robot>",
]
ENTITY_REFS = ["&a;", "&a2;", "&x;", "&lt;", "&#9;", "&#0;", "&#x10FFFF;", "&undefined;"]

_counts = {"tree": 0, "bytes": 0, "cli": 0, "loaded": 0, "raised": 0}


@pytest.fixture(scope="module", autouse=True)
def _report_counts() -> object:
    yield
    total = _counts["tree"] + _counts["bytes"] + _counts["cli"]
    print(f"\nfuzz: {total} mutated inputs ({_counts['tree']} structural, {_counts['bytes']} "
          f"byte-level, {_counts['cli']} through the CLI); {_counts['loaded']} loaded, "
          f"{_counts['raised']} raised URDFError")


def _equal_models(a: urdfkit.Robot, b: urdfkit.Robot) -> bool:
    if a == b:
        return True
    # NaN != NaN: a model holding NaN compares unequal to itself; its text is the fixed point.
    ta, tb = urdfkit.dumps(a), urdfkit.dumps(b)
    return ta == tb and "nan" in ta.lower()


def check_contract(data: bytes) -> None:
    """Load ``data`` in both policies; assert the error contract holds."""
    robot: urdfkit.Robot | None = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        try:
            robot = urdfkit.loads(data, source="fuzz.urdf")
        except URDFError as err:
            assert err.diagnostics, "a URDFError carries its diagnostics"
            assert str(err).startswith("fuzz.urdf")
            _counts["raised"] += 1
        try:
            strict = urdfkit.loads(data, source="fuzz.urdf", strict=True)
        except URDFError:
            pass
        else:
            assert robot is not None and not strict.diagnostics
        if robot is None:
            return
        _counts["loaded"] += 1
        text = urdfkit.dumps(robot)
        again = urdfkit.loads(text, source="fuzz-written.urdf")
    assert _equal_models(again, robot), "loads(dumps(robot)) != robot"
    assert math.isfinite(len(robot.links))


# -- structural mutations (on an lxml tree) ------------------------------------------------

def _elements(root: etree._Element) -> list[etree._Element]:
    return [e for e in root.iter() if isinstance(e.tag, str)]


def _pick(data: st.DataObject, items: list[etree._Element]) -> etree._Element:
    return items[data.draw(st.integers(0, len(items) - 1))]


def _m_delete(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if els:
        el = _pick(data, els)
        el.getparent().remove(el)  # type: ignore[union-attr]


def _m_duplicate(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if els:
        el = _pick(data, els)
        el.addnext(copy.deepcopy(el))


def _m_move(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if not els:
        return
    el = _pick(data, els)
    inside = set(el.iter())
    targets = [t for t in _elements(root) if t not in inside]
    if targets:
        _pick(data, targets).append(el)


def _m_swap(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.getparent() is not None]
    if len(els) < 2:
        return
    a, b = _pick(data, els), _pick(data, els)
    if a is b or a in set(b.iter()) or b in set(a.iter()):
        return
    pa = a.getparent()
    assert pa is not None
    marker = etree.Element("marker")
    a.addprevious(marker)
    b.addprevious(a)
    marker.addprevious(b)
    pa.remove(marker)


def _m_delete_attr(root: etree._Element, data: st.DataObject) -> None:
    els = [e for e in _elements(root) if e.attrib]
    if els:
        el = _pick(data, els)
        keys = list(el.attrib)
        del el.attrib[keys[data.draw(st.integers(0, len(keys) - 1))]]


def _m_corrupt_attr(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    keys = list(el.attrib) or ATTRS
    key = data.draw(st.sampled_from(keys + ATTRS[:4]))
    value = data.draw(st.one_of(st.sampled_from(BAD_VALUES),
                                st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]),
                                        max_size=12)))
    try:
        el.set(key, value)
    except ValueError:  # lxml refuses control characters in attribute values
        el.set(key, "0")


def _m_copy_attr(root: etree._Element, data: st.DataObject) -> None:
    els = _elements(root)
    src = _pick(data, els)
    if src.attrib:
        k = data.draw(st.sampled_from(list(src.attrib)))
        _pick(data, els).set(k, src.attrib[k])


def _m_rename(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    el.tag = data.draw(st.sampled_from(TAGS))


def _m_text(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    el.text = data.draw(st.one_of(st.sampled_from(BAD_VALUES[:20]), st.just("")))


def _m_comment(root: etree._Element, data: st.DataObject) -> None:
    el = _pick(data, _elements(root))
    node = data.draw(st.sampled_from([etree.Comment(" c "), etree.PI("cad", 'x="1"')]))
    el.insert(data.draw(st.integers(0, len(el))), node)


TREE_OPS: list[Callable[[etree._Element, st.DataObject], None]] = [
    _m_delete, _m_duplicate, _m_move, _m_swap, _m_delete_attr, _m_corrupt_attr, _m_copy_attr,
    _m_rename, _m_text, _m_comment,
]


def tree_mutant(data: st.DataObject) -> bytes:
    """A seed document after one to five structural mutations."""
    seed = SEEDS[data.draw(st.sampled_from(SEED_NAMES), label="seed")]
    try:
        root = etree.fromstring(seed, _PLAIN)
    except etree.XMLSyntaxError:
        root = etree.fromstring(b'<robot name="r"><link name="a"/></robot>', _PLAIN)
    for _ in range(data.draw(st.integers(1, 5), label="n_mutations")):
        data.draw(st.sampled_from(TREE_OPS), label="op")(root, data)
    return etree.tostring(root, encoding="utf-8", xml_declaration=True)


@FUZZ
@given(data=st.data())
def test_structural_mutations(data: st.DataObject) -> None:
    mutant = tree_mutant(data)
    _counts["tree"] += 1
    check_contract(mutant)


# -- byte-level mutations -----------------------------------------------------------------

@st.composite
def byte_mutants(draw: st.DrawFn) -> bytes:
    data = SEEDS[draw(st.sampled_from(SEED_NAMES))]
    for _ in range(draw(st.integers(1, 4))):
        n = len(data)
        pos = draw(st.integers(0, n))
        op = draw(st.sampled_from(["truncate", "delete", "insert", "unicode", "doctype",
                                   "entity", "digit", "splice"]))
        if op == "truncate":
            data = data[:pos]
        elif op == "delete":
            data = data[:pos] + data[pos + draw(st.integers(1, 64)):]
        elif op == "insert":
            data = data[:pos] + draw(st.binary(min_size=1, max_size=16)) + data[pos:]
        elif op == "unicode":
            data = data[:pos] + draw(st.text(min_size=1, max_size=8)).encode(
                "utf-8", "surrogatepass") + data[pos:]
        elif op == "doctype":
            start = data.find(b"<robot")
            start = start if start >= 0 else 0
            data = data[:start] + draw(st.sampled_from(DOCTYPES)).encode() + data[start:]
        elif op == "entity":
            data = data[:pos] + draw(st.sampled_from(ENTITY_REFS)).encode() + data[pos:]
        elif op == "digit":
            digits = [i for i in range(max(0, pos - 200), min(n, pos + 200))
                      if 48 <= data[i] <= 57]
            if digits:
                i = draw(st.sampled_from(digits))
                data = data[:i] + draw(st.sampled_from([b",", b"e", b"-", b" ", b"x", b"\t",
                                                         b"9" * 400])) + data[i + 1:]
        else:  # splice: duplicate a slice elsewhere
            a = draw(st.integers(0, n))
            b = min(n, a + draw(st.integers(1, 200)))
            data = data[:pos] + data[a:b] + data[pos:]
    return data


@FUZZ
@given(data=byte_mutants())
def test_byte_mutations(data: bytes) -> None:
    _counts["bytes"] += 1
    check_contract(data)


@FUZZ
@given(text=st.text(st.characters(exclude_categories=()), max_size=200))  # surrogates too
def test_arbitrary_text(text: str) -> None:
    _counts["bytes"] += 1
    check_contract(text.encode("utf-8", "surrogatepass"))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", URDFWarning)
            urdfkit.loads(text)  # str input takes another path (declaration rewriting)
    except URDFError:
        pass


# -- the command line -----------------------------------------------------------------

def _run_cli(argv: list[str]) -> tuple[int, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err), warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        try:
            code = cli_main(argv)
        except SystemExit as exc:  # argparse exits for usage errors
            code = exc.code if isinstance(exc.code, int) else 2
    return code, err.getvalue() + out.getvalue()


@settings(FUZZ, max_examples=(EXAMPLES or 3000) // 6)
@given(data=byte_mutants())
def test_cli_check_never_tracebacks(tmp_path_factory: pytest.TempPathFactory,
                                    data: bytes) -> None:
    path = tmp_path_factory.mktemp("cli") / "mutant.urdf"
    path.write_bytes(data)
    _counts["cli"] += 1
    code, output = _run_cli(["check", str(path)])
    assert code in (0, 1), output
    assert "Traceback" not in output
    # Independent of the CLI: exit 1 exactly when loading fails or finds an error.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        diags = urdfkit.check(path)
    assert code == (1 if any(d.severity is urdfkit.Severity.ERROR for d in diags) else 0)
    for argv in (["check", "--strict", str(path)], ["info", "--json", str(path)]):
        code2, output2 = _run_cli(argv)
        assert code2 in (0, 1), output2
        assert "Traceback" not in output2


def test_cli_exit_codes(tmp_path: Path) -> None:
    good = tmp_path / "good.urdf"
    good.write_text('<robot name="r"><link name="a"/></robot>')
    warn = tmp_path / "warn.urdf"
    warn.write_text('<robot name="r"><link name="a"><visual><geometry><sphere radius="-1"/>'
                    "</geometry></visual></link></robot>")
    bad = tmp_path / "bad.urdf"
    bad.write_bytes(b"\xff\xfe<robot")
    assert _run_cli(["check", str(good)])[0] == 0
    assert _run_cli(["check", str(warn)])[0] == 0
    assert _run_cli(["check", "--strict", str(warn)])[0] == 1
    code, output = _run_cli(["check", str(bad)])
    assert code == 1 and "bad.urdf" in output and "Traceback" not in output
    code, output = _run_cli(["check", str(tmp_path / "missing.urdf")])
    assert code == 1 and "Traceback" not in output
    code, output = _run_cli(["check", str(tmp_path)])  # a directory
    assert code == 1 and "Traceback" not in output
    assert _run_cli(["check"])[0] == 2
    assert _run_cli(["no-such-command"])[0] == 2
    assert _run_cli(["check", "--no-such-flag", str(good)])[0] == 2


def test_str_with_lone_surrogate_is_a_located_error() -> None:
    # Found by the fuzzer: str input holding a lone surrogate escaped as UnicodeEncodeError.
    with pytest.raises(URDFError) as err:
        urdfkit.loads('<robot name="\ud800"><link name="a"/></robot>', source="s.urdf")
    d = err.value.diagnostic
    assert d is not None and (d.code, d.file, d.line) == ("xml-syntax", "s.urdf", 1)
