"""Command-line arguments read the same way by every command.

Regression tests: ``tree --dot FILE`` used to take FILE as the output name, and
``urdfkit dh`` refused the xacro ``NAME:=VALUE`` arguments the other file commands take.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from conftest import EXAMPLES
from urdfkit.cli import main

PLANAR2 = str(EXAMPLES / "planar2.urdf")

# A one-joint arm whose names need the xacro argument `prefix` (undeclared, so a
# command that drops the argument fails) and whose joint offset is `length` along x.
ARM = """<?xml version="1.0"?>
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="length" default="1"/>
  <link name="$(arg prefix)base"/>
  <link name="$(arg prefix)tip"/>
  <joint name="$(arg prefix)q1" type="continuous">
    <parent link="$(arg prefix)base"/><child link="$(arg prefix)tip"/>
    <origin xyz="$(arg length) 0 0"/><axis xyz="0 0 1"/>
  </joint>
</robot>
"""


@pytest.fixture()
def arm(tmp_path: Path) -> str:
    path = tmp_path / "arm.urdf.xacro"
    path.write_text(ARM)
    return str(path)


# -- tree --dot ---------------------------------------------------------------------------

@pytest.mark.parametrize("argv", [["tree", PLANAR2, "--dot"], ["tree", "--dot", PLANAR2]])
def test_tree_dot_before_or_after_file(capsys: pytest.CaptureFixture[str],
                                       argv: list[str]) -> None:
    assert main(argv) == 0
    out = capsys.readouterr().out
    # planar2: links base_link, link1, link2, end; joints q1, q2, tool: three edges.
    assert out.startswith('digraph "planar2" {') and out.count(" -> ") == 3
    assert '"link2" -> "end"' in out


@pytest.mark.parametrize("how", [["--dot", "-o", "{out}", "{file}"],
                                 ["{file}", "-o", "{out}", "--dot"],
                                 ["--dot", "--output", "{out}", "{file}"],
                                 ["--dot={out}", "{file}"],
                                 ["{file}", "--dot={out}"]])
def test_tree_dot_to_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                            how: list[str]) -> None:
    out = tmp_path / "planar2.gv"
    argv = ["tree", *(w.format(out=out, file=PLANAR2) for w in how)]
    assert main(argv) == 0
    assert capsys.readouterr().out == f"wrote {out}\n"
    assert out.read_text().startswith('digraph "planar2" {')


def test_tree_text_to_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "tree.txt"
    assert main(["tree", "-o", str(out), PLANAR2]) == 0
    assert out.read_text().startswith("robot name is: planar2\n")
    assert capsys.readouterr().out == f"wrote {out}\n"


def test_tree_dot_never_swallows_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                        ) -> None:
    # The old spelling `--dot OUT` is now two files: refused, with the fix in the message,
    # and nothing is written.
    out = tmp_path / "x.gv"
    assert main(["tree", PLANAR2, "--dot", str(out)]) == 2
    err = capsys.readouterr().err
    assert "urdfkit tree: error: [usage] expected one FILE, got 2" in err
    assert "use -o OUT" in err and not out.exists()


# -- xacro arguments: the same for every file command ---------------------------------------

def _placements(file: str) -> list[list[str]]:
    return [[file, "prefix:=p_"], ["prefix:=p_", file]]


@pytest.mark.parametrize("where", [0, 1, 2])
def test_dh_takes_xacro_args(arm: str, capsys: pytest.CaptureFixture[str], where: int) -> None:
    opts = ["--format", "json", "--tip", "p_tip"]
    argv = [[arm, "prefix:=p_", "length:=2", *opts],
            ["prefix:=p_", "length:=2", arm, *opts],
            [arm, *opts, "prefix:=p_", "length:=2"]][where]
    assert main(["dh", *argv]) == 0
    table = json.loads(capsys.readouterr().out)
    assert [r["joint"] for r in table["rows"]] == ["p_q1"]
    # One joint about z placed 2 m along x: whatever the split between the row and the
    # base/tool transforms, the tip at q = 0 sits at x = 2.
    from urdfkit.dh import DHTable

    T = DHTable.from_dict(table).fk([0.0])
    assert T[:3, 3].tolist() == pytest.approx([2.0, 0.0, 0.0], abs=1e-12)


@pytest.mark.parametrize("command", ["check", "info", "tree", "fk", "dh", "xacro", "plot"])
@pytest.mark.parametrize("where", ["after", "before", "last"])
def test_every_file_command_takes_xacro_args_anywhere(arm: str, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str],
                                                      command: str, where: str) -> None:
    opts = {"check": ["--strict"], "info": ["--json"], "tree": ["--strict"],
            "fk": ["--link", "p_tip"], "dh": ["--format", "text"], "xacro": [],
            "plot": ["--geometry", "none", "-o", str(tmp_path / "a.png")]}[command]
    words = {"after": [arm, "prefix:=p_", *opts], "before": ["prefix:=p_", arm, *opts],
             "last": [arm, *opts, "prefix:=p_"]}[where]
    assert main([command, *words]) == 0, capsys.readouterr().err
    out = capsys.readouterr().out
    if command not in ("check", "plot"):
        assert "p_tip" in out
    # Without the argument, xacro reports the undefined argument (exit 1).
    assert main([command, arm, *opts]) == 1
    assert "undefined xacro argument 'prefix'" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["info", "dh", "fk", "tree", "xacro"])
def test_a_bad_assignment_or_stray_word_is_a_usage_error(arm: str, command: str,
                                                         capsys: pytest.CaptureFixture[str]
                                                         ) -> None:
    assert main([command, arm, "prefix=p_"]) == 2
    assert "[bad-assignment] expected a FILE or a xacro argument name:=value, got 'prefix=p_'" \
        in capsys.readouterr().err
    assert main([command, arm, "prefix:=p_", "extra.urdf"]) == 2
    assert "[usage] expected one FILE, got 2" in capsys.readouterr().err
    assert main([command, arm, "prefix:=p_", "--bogus"]) == 2
    assert "[usage] unrecognized arguments: --bogus" in capsys.readouterr().err


def test_package_option_is_read_by_one_rule(arm: str, capsys: pytest.CaptureFixture[str]
                                            ) -> None:
    assert main(["dh", arm, "prefix:=p_", "--package", "nodir"]) == 2
    assert "[bad-assignment] expected NAME=VALUE, got 'nodir'" in capsys.readouterr().err


# -- --q values that start with '-' -------------------------------------------------------

def test_q_may_start_with_a_minus(capsys: pytest.CaptureFixture[str]) -> None:
    # q1 = -pi/2, q2 = 0: the arm points along -y, end at (0, -2).
    assert main(["fk", PLANAR2, "--q", "-pi/2,0", "--link", "end", "--json"]) == 0
    T = json.loads(capsys.readouterr().out)["end"]
    assert [T[0][3], T[1][3]] == pytest.approx([0.0, -2.0], abs=1e-12)
    assert main(["fk", PLANAR2, "--q-name", "-q1=1"]) == 2  # joined, then refused by name
    assert "[unknown-name]" in capsys.readouterr().err
