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

import io
import math
import warnings
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import urdfkit
from _helpers import EXAMPLES, FUZZ, byte_mutants, tree_mutant
from urdfkit import URDFError, URDFWarning
from urdfkit.cli import main as cli_main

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
    ta, tb = urdfkit.dumps(a, style="canonical"), urdfkit.dumps(b, style="canonical")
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
        text = urdfkit.dumps(robot, style="canonical")
        again = urdfkit.loads(text, source="fuzz-written.urdf")
    assert _equal_models(again, robot), "loads(dumps(robot)) != robot"
    assert math.isfinite(len(robot.links))


# -- structural mutations (on an lxml tree) ------------------------------------------------

@FUZZ
@given(data=st.data())
def test_structural_mutations(data: st.DataObject) -> None:
    mutant = tree_mutant(data)
    _counts["tree"] += 1
    check_contract(mutant)


# -- byte-level mutations -----------------------------------------------------------------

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
