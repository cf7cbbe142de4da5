"""xacro runs in a worker process with a wall-clock timeout and a memory limit.

A hostile or broken xacro file (an exponential ``${...}``, a macro bomb, an include of a
named pipe, a file that kills its interpreter) ends in a coded, located ``XacroError``
within the limit; what xacro prints is captured in the worker, never by swapping this
process's ``sys.stdout``; ``NAME:=VALUE`` arguments are refused for a file that is not
expanded.  The timeouts here are short (2 s); each case asserts it ended within the
timeout plus a start-up margin.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from pathlib import Path

import pytest

import urdfkit
from urdfkit import BadArgumentError, XacroError
from urdfkit.cli import main
from urdfkit.parse._xacro import DEFAULT_MEMORY, DEFAULT_TIMEOUT, expand_xacro

HEAD = '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n<link name="a"/>\n'
TIMEOUT = 2.0
# A fresh worker interpreter starts in well under a second on an idle machine; the
# margin covers a loaded CI machine.
MARGIN = 8.0


def _write(tmp_path: Path, name: str, body: str) -> Path:
    f = tmp_path / name
    f.write_text(HEAD + body + "</robot>\n", encoding="utf-8")
    return f


def _code_within(f: Path, codes: set[str], **kwargs: object) -> XacroError:
    t0 = time.monotonic()
    with pytest.raises(XacroError) as err:
        urdfkit.load(f, xacro_timeout=TIMEOUT, **kwargs)  # type: ignore[arg-type]
    elapsed = time.monotonic() - t0
    d = err.value.diagnostic
    assert d is not None and d.code in codes, str(err.value)
    assert err.value.code == d.code
    assert d.file == str(f)  # located: names the file as given
    assert elapsed < TIMEOUT + MARGIN, elapsed
    return err.value


def _still_works() -> None:
    # After a worker was killed, the next expansion gets a healthy one.
    r = urdfkit.load(Path(__file__).parent / "data" / "xacro" / "with_gripper.urdf.xacro",
                     packages={"gripper_parts": Path(__file__).parent / "data" / "xacro"
                               / "elsewhere" / "gripper_parts"})
    assert r.joint("finger_joint").parent == "palm"


def test_defaults_are_documented_values() -> None:
    assert DEFAULT_TIMEOUT == 30.0
    assert DEFAULT_MEMORY == 1 << 30


def test_exponential_expression_is_stopped(tmp_path: Path) -> None:
    # 10**10**10 has 10**10 digits (about 4 GB): it can only run out of time or memory.
    f = _write(tmp_path, "pow.urdf.xacro", '<link name="${10**10**10}"/>\n')
    err = _code_within(f, {"xacro-timeout", "xacro-memory"})
    assert "xacro_timeout=" in str(err) or "xacro_memory=" in str(err)  # says what fixes it
    _still_works()


def test_macro_bomb_is_stopped(tmp_path: Path) -> None:
    # m40 calls m39 twice, ... : 2**40 links if it ran to the end.
    macros = ['<xacro:macro name="m0"><link name="z"/></xacro:macro>']
    macros += [f'<xacro:macro name="m{i}"><xacro:m{i - 1}/><xacro:m{i - 1}/></xacro:macro>'
               for i in range(1, 41)]
    f = _write(tmp_path, "bomb.urdf.xacro", "\n".join(macros) + "\n<xacro:m40/>\n")
    _code_within(f, {"xacro-timeout", "xacro-memory"})
    _still_works()


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes are POSIX")
def test_include_of_a_named_pipe_times_out(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "pipe.xacro")  # opening it for reading blocks until a writer comes
    f = _write(tmp_path, "fifo.urdf.xacro", '<xacro:include filename="pipe.xacro"/>\n')
    err = _code_within(f, {"xacro-timeout"})
    message = str(err)
    assert f"limit of {TIMEOUT:g} s" in message and "--xacro-timeout" in message
    _still_works()


def test_memory_limit(tmp_path: Path) -> None:
    # A 10 GB string is refused at once under a 256 MiB address-space limit.
    f = _write(tmp_path, "mem.urdf.xacro", "<link name=\"${'x' * 10**10}\"/>\n")
    err = _code_within(f, {"xacro-memory"}, xacro_memory=256 << 20)
    assert "256 MiB" in str(err) and "xacro_memory=" in str(err)
    _still_works()


def test_a_crashing_worker_is_reported(tmp_path: Path) -> None:
    # The double-underscore rule does not keep ${...} from reaching the os module:
    # this file aborts its interpreter (SIGABRT).  Only the worker dies.
    f = _write(tmp_path, "crash.urdf.xacro", """
<xacro:property name="U" value="${'_' * 2}"/>
<xacro:property name="F" value="${xacro.load_yaml}"/>
<xacro:property name="D" value="${python.vars(python.type(F))[U + 'globals' + U]}"/>
<xacro:property name="G" value="${python.vars(python.type(D))[U + 'get' + U](D, F)}"/>
<link name="${G['os'].abort()}"/>
""")
    err = _code_within(f, {"xacro-crash"})
    assert "SIGABRT" in str(err) and "trust" in str(err)
    _still_works()


def test_eval_has_the_full_builtins_as_trust_md_says(tmp_path: Path) -> None:
    # docs/trust.md: "$(eval ...) runs Python with the full builtins (open, exec)".
    f = _write(tmp_path, "eval.urdf.xacro", '<link name="$(eval open)"/>\n')
    assert '<link name="&lt;built-in function open&gt;"/>' in expand_xacro(f).text


def test_cli_check_reports_a_timeout(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                     ) -> None:
    f = _write(tmp_path, "pow.urdf.xacro", '<link name="${10**10**10}"/>\n')
    assert main(["check", str(f), "--xacro-timeout", "1"]) == 1
    err = capsys.readouterr().err
    assert f"{f}: error: [xacro-" in err and "Traceback" not in err


def test_check_help_says_what_the_limits_do(capsys: pytest.CaptureFixture[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "200")
    with pytest.raises(SystemExit):
        main(["check", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "hangs, memory bombs and crashes" in text
    assert "only check .xacro files you trust" in text
    assert "--xacro-timeout" in text and "default 30" in text


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes are POSIX")
def test_a_named_pipe_as_the_file_is_refused_unopened(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "pipe.urdf.xacro")
    with pytest.raises(XacroError, match="not a regular file"):
        expand_xacro(tmp_path / "pipe.urdf.xacro", timeout=TIMEOUT)


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "soon"])
def test_cli_timeout_must_be_positive(tmp_path: Path, value: str,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    f = _write(tmp_path, "ok.urdf.xacro", "")
    assert main(["check", str(f), f"--xacro-timeout={value}"]) == 2
    err = capsys.readouterr().err
    assert "--xacro-timeout" in err and "positive number of seconds" in err


@pytest.mark.parametrize(("kwargs", "word"), [({"timeout": 0}, "timeout"),
                                             ({"timeout": float("nan")}, "timeout"),
                                             ({"memory": 0}, "memory"),
                                             ({"memory": 1.5}, "memory")])
def test_library_limits_must_be_positive(tmp_path: Path, kwargs: dict[str, float],
                                         word: str) -> None:
    f = _write(tmp_path, "ok.urdf.xacro", "")
    with pytest.raises(BadArgumentError, match=word) as err:
        expand_xacro(f, **kwargs)  # type: ignore[arg-type]
    assert err.value.code == "bad-argument"


# -- nothing process-wide changes ---------------------------------------------------------

def test_prints_of_other_threads_are_not_captured(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    # The hook answers $(find pkg) in this process while the worker waits in the middle of
    # its expansion; a thread printing right then must reach this process's stdout, and
    # xacro's own message (xacro.message) must still become a diagnostic.
    (tmp_path / "pkg").mkdir()
    f = _write(tmp_path, "talk.urdf.xacro",
               '<link name="$(find pkg)"/>\n'
               "${xacro.message('hello from xacro')}\n")
    stdout_before = sys.stdout

    def hook(name: str) -> str:
        t = threading.Thread(target=lambda: print("marker from another thread", flush=True))
        t.start()
        t.join()
        return str(tmp_path / name)

    res = expand_xacro(f, hook=hook)
    assert sys.stdout is stdout_before
    out, err = capsys.readouterr()
    assert out == "marker from another thread\n" and err == ""
    assert [d.message for d in res.diagnostics] == ["hello from xacro"]
    assert [d.code for d in res.diagnostics] == ["xacro-warning"]


def test_environment_and_cwd_are_the_callers(tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    # A reused worker sees the caller's environment and working directory of the moment.
    f = _write(tmp_path, "env.urdf.xacro", '<link name="$(env URDFKIT_TEST_NAME)"/>\n'
               '<xacro:include filename="part.xacro"/>\n')
    (tmp_path / "sub").mkdir()
    for name in ("first", "second"):
        monkeypatch.setenv("URDFKIT_TEST_NAME", name)
        # A relative include resolves next to the including file, wherever the caller is.
        (tmp_path / "part.xacro").write_text(
            f'<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="{name}_part"/>'
            "</robot>", encoding="utf-8")
        monkeypatch.chdir(tmp_path / "sub")
        text = expand_xacro(Path("..") / f.name).text
        assert f'<link name="{name}"/>' in text and f'<link name="{name}_part"/>' in text
    assert "URDFKIT_TEST_NAME" in os.environ  # this process's environment is untouched


# -- NAME:=VALUE only for files that are expanded -----------------------------------------

def test_xacro_args_on_a_plain_urdf_are_refused(tmp_path: Path) -> None:
    f = tmp_path / "plain.urdf"
    f.write_text('<robot name="r"><link name="a"/></robot>', encoding="utf-8")
    with pytest.raises(BadArgumentError, match=r"not a \.xacro file") as err:
        urdfkit.load(f, xacro_args={"n": "1"})
    assert err.value.code == "bad-argument"


@pytest.mark.parametrize("command", ["check", "info", "tree", "fk", "dh", "xacro", "plot"])
def test_cli_xacro_args_on_a_plain_urdf_are_a_usage_error(
        tmp_path: Path, command: str, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "plain.urdf"
    f.write_text('<robot name="r"><link name="a"/></robot>', encoding="utf-8")
    assert main([command, str(f), "n:=1"]) == 2
    err = capsys.readouterr().err
    assert "[usage]" in err and repr(str(f)) in err and "n:=1" in err


# -- loads(text, xacro=True): the same worker and limits ----------------------------------

X = Path(__file__).parent / "data" / "xacro"


def test_loads_xacro_text_matches_the_file(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(X)  # relative includes of text start from the working directory
    text = (X / "arm.urdf.xacro").read_text(encoding="utf-8")
    from_text = urdfkit.loads(text, xacro=True, xacro_args={"prefix": "t_"})
    from_file = urdfkit.load(X / "arm.urdf.xacro", xacro_args={"prefix": "t_"})
    assert from_text == from_file
    assert from_text.display_source == "<string> (expanded)"


def test_loads_xacro_text_is_limited_and_located() -> None:
    t0 = time.monotonic()
    with pytest.raises(XacroError) as err:
        urdfkit.loads(HEAD + '<link name="${10**10**10}"/></robot>', xacro=True,
                      xacro_timeout=TIMEOUT, source="mine.xacro")
    assert time.monotonic() - t0 < TIMEOUT + MARGIN
    assert err.value.code in ("xacro-timeout", "xacro-memory")
    assert err.value.diagnostic is not None and err.value.diagnostic.file == "mine.xacro"
    # An error in text is located in the text: HEAD is two lines, 'height' is on line 4.
    with pytest.raises(XacroError) as err2:
        urdfkit.loads(HEAD + '<link name="l">\n<x v="${height}"/></link></robot>', xacro=True)
    d = err2.value.diagnostic
    assert d is not None and d.file == "<string>" and d.line == 4


def test_check_xacro_text_locates_printed_warnings() -> None:
    # The same lines as for the file (test_xacro: 3 and 5).
    text = (X / "errors" / "warns.urdf.xacro").read_text(encoding="utf-8")
    got = [(d.code, d.file, d.line) for d in urdfkit.check(text, text=True, xacro=True)]
    assert got == [("xacro-warning", "<string>", 3), ("xacro-warning", "<string>", 5)]


def test_loads_xacro_args_need_xacro() -> None:
    with pytest.raises(BadArgumentError, match="xacro=True"):
        urdfkit.loads('<robot name="r"><link name="a"/></robot>', xacro_args={"n": "1"})


def test_a_worker_that_cannot_start_is_a_coded_error(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    from urdfkit.parse import _xacro

    _xacro._close_all()  # no idle worker to reuse
    monkeypatch.setattr(_xacro.sys, "executable", str(tmp_path / "no-python-here"))
    with pytest.raises(XacroError) as err:
        expand_xacro(_write(tmp_path, "ok.urdf.xacro", ""))
    assert err.value.code == "xacro-crash" and "cannot start the xacro worker" in str(err.value)
