"""Every CLI command: no traceback for any bad argument or file.

The subcommands are listed from the CLI parser itself, so a command added later is
driven too.  Each gets bad files (missing, a directory, non-UTF-8 bytes, empty, binary
junk), and the commands with options get bad values (division by zero, huge numbers,
NaN, wrong counts).  The contract (README, ``urdfkit --help``): exit 2 for a usage
error, 1 for a file that is invalid or cannot do what was asked, a one-line message
naming the file or the option, and never a Python traceback.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

from conftest import EXAMPLES
from urdfkit.cli import _build_parser, main

PLANAR = str(EXAMPLES / "planar2.urdf")


def _subcommands() -> dict[str, argparse.ArgumentParser]:
    parser = _build_parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    raise AssertionError("the CLI parser has no subcommands")


COMMANDS = _subcommands()

#: Options a command needs besides its file, so that the file is what goes wrong.
EXTRA: dict[str, list[str]] = {"fk": ["--q", "0,0"], "plot": ["--q", "0,0"]}

#: The commands documented to exit 1 on a bad file (the others must still fail
#: cleanly: nonzero, no traceback).
DOCUMENTED = {"check", "info", "tree", "fk", "dh", "xacro", "plot", "dh2urdf"}


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code if isinstance(exc.code, int) else 2
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    return code, err


def _bad_files(tmp: Path) -> dict[str, Path]:
    (tmp / "missing").mkdir()
    (tmp / "folder.urdf").mkdir()
    latin = tmp / "latin1.urdf"
    latin.write_bytes(b'<robot name="r"><link name="caf\xe9"/>\xff\xfe</robot>')
    empty = tmp / "empty.urdf"
    empty.write_bytes(b"")
    junk = tmp / "junk.urdf"
    junk.write_bytes(bytes(range(256)) * 4)
    return {"missing": tmp / "missing" / "nope.urdf", "directory": tmp / "folder.urdf",
            "non-utf8": latin, "empty": empty, "binary": junk}


def test_every_command_is_listed() -> None:
    assert set(COMMANDS) >= DOCUMENTED


@pytest.mark.parametrize("kind", ["missing", "directory", "non-utf8", "empty", "binary"])
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_bad_file(command: str, kind: str, tmp_path: Path,
                  capsys: pytest.CaptureFixture[str],
                  monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # plot writes next to the cwd by default
    path = str(_bad_files(tmp_path)[kind])
    code, err = _run([command, path, *EXTRA.get(command, [])], capsys)
    if command in DOCUMENTED:
        assert code == 1, err
        assert path in err, err  # the message names the file
        assert "error" in err
    else:
        assert code in (1, 2), err
        assert err.strip()


# -- bad option values --------------------------------------------------------------------

def _tables(tmp: Path) -> dict[str, Path]:
    out = {}
    for name, text in {
        "nan.json": '{"convention": "standard", "rows": [{"theta": NaN, "d": 0, "a": 1, '
                    '"alpha": 0}]}',
        "inf.json": '{"rows": [{"theta": 0, "d": Infinity, "a": 1, "alpha": 0}]}',
        "string_row.json": '{"rows": ["R 0 0 1 0"]}',
        "rows_not_list.json": '{"rows": 5}',
        "bad_type.json": '{"rows": [{"type": "X"}]}',
        "not_object.json": "[1, 2]",
        "bad_base.json": '{"rows": [{"theta": 0, "d": 0, "a": 1, "alpha": 0}], '
                         '"base": [[1, 0], [0, 1]]}',
        "truncated.json": '{"rows": [',
    }.items():
        (tmp / name).write_text(text, encoding="utf-8")
        out[name] = tmp / name
    (tmp / "latin1.json").write_bytes(b'{"robot": "caf\xe9", "rows": []}')
    out["latin1.json"] = tmp / "latin1.json"
    return out


@pytest.mark.parametrize("table", ["nan.json", "inf.json", "string_row.json",
                                   "rows_not_list.json", "bad_type.json", "not_object.json",
                                   "bad_base.json", "truncated.json", "latin1.json"])
def test_dh2urdf_bad_table_names_the_file(table: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    path = str(_tables(tmp_path)[table])
    code, err = _run(["dh2urdf", path, "-o", str(tmp_path / "out.urdf")], capsys)
    assert code == 1, err
    assert path in err and "[bad-dh-table]" in err
    assert not (tmp_path / "out.urdf").exists()


@pytest.mark.parametrize(("argv", "words"), [
    (["fk", PLANAR, "--q", "pi/0"], ["--q", "division by zero"]),
    (["plot", PLANAR, "--q", "pi/0"], ["--q", "division by zero"]),
    (["fk", PLANAR, "--q", "1"], ["--q", "expected 2"]),
    (["fk", PLANAR, "--q", "1,2,3"], ["--q", "expected 2"]),
    (["fk", PLANAR, "--q", "1e400,0"], ["--q"]),
    (["fk", PLANAR, "--q-name", "q1=1,2"], ["--q-name", "'q1'", "takes 1 value"]),
    (["fk", PLANAR, "--q-name", "nowhere=1"], ["--q-name", "nowhere"]),
    (["fk", PLANAR, "--q", "0,0", "--link", "nowhere"], ["nowhere"]),
    (["dh", PLANAR, "--snap", "1e308"], ["--snap"]),
    (["dh", PLANAR, "--snap", "nan"], ["--snap"]),
    (["dh", PLANAR, "--snap", "-1"], ["--snap"]),
    (["dh", PLANAR, "--tol", "1e308"], ["--tol"]),
    (["dh", PLANAR, "--tol", "nan"], ["--tol"]),
    (["dh", PLANAR, "--tol", "0"], ["--tol"]),
    (["dh", PLANAR, "--tip", "nowhere"], ["nowhere"]),
    (["plot", PLANAR, "--q", "0,0", "--dpi", "100000"], ["--dpi"]),
    (["plot", PLANAR, "--q", "0,0", "--dpi", "0"], ["--dpi"]),
    (["plot", PLANAR, "--q", "0,0", "--elev", "nan"], ["--elev"]),
    (["plot", PLANAR, "--q", "0,0", "--azim", "inf"], ["--azim"]),
    (["check", "n:=1"], ["FILE"]),
    (["check", PLANAR, "n:=1"], ["n:=1", "planar2.urdf", ".xacro"]),
    (["info", PLANAR, "--package", "=dir"], ["NAME=VALUE"]),
    (["check", PLANAR, "--xacro-timeout", "0"], ["--xacro-timeout"]),
    (["check", PLANAR, "--xacro-memory", "-5"], ["--xacro-memory"]),
])
def test_bad_argument_is_a_usage_error(argv: list[str], words: list[str], tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str],
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, err = _run(argv, capsys)
    assert code == 2, err
    for w in words:
        assert w in err, (w, err)
    assert not list(tmp_path.iterdir())  # nothing written


def test_check_with_only_xacro_args_does_not_exit_0(capsys: pytest.CaptureFixture[str]
                                                    ) -> None:
    code, err = _run(["check", "n:=1", "m:=2"], capsys)
    assert code == 2 and "expected a FILE" in err


def test_dh_of_a_robot_without_links_says_so(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "empty_robot.urdf"
    f.write_text('<robot name="nothing"/>', encoding="utf-8")
    code, err = _run(["dh", str(f)], capsys)
    assert code == 1
    assert "no links" in err and "cycle" not in err


def test_dh2urdf_good_table_still_works(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    # One R row a = 1: the tip of the single link sits 1 m along x at q = 0.
    table = tmp_path / "one.json"
    table.write_text(json.dumps({"convention": "standard",
                                 "rows": [{"theta": 0, "d": 0, "a": 1, "alpha": 0}]}),
                     encoding="utf-8")
    code, err = _run(["dh2urdf", str(table), "-o", str(tmp_path / "one.urdf")], capsys)
    assert code == 0, err
    code, err = _run(["fk", str(tmp_path / "one.urdf"), "--q", "0", "--json"], capsys)
    assert code == 0, err
