"""``urdfkit check`` and ``urdfkit info``: output, exit codes, no tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import EXAMPLES
from urdfkit.cli import main


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "urdfkit", *args], capture_output=True,
                          text=True, check=False)


def test_info_json_planar2() -> None:
    res = run("info", "--json", str(EXAMPLES / "planar2.urdf"))
    assert res.returncode == 0
    info = json.loads(res.stdout)
    # Read off the seed document: 4 links, 3 joints (2 continuous, 1 fixed), 2 DoF.
    assert info["name"] == "planar2"
    assert info["root"] == "base_link"
    assert (info["links"], info["joints"], info["dof"]) == (4, 3, 2)
    assert info["joint_types"] == {"continuous": 2, "fixed": 1}
    assert info["joint_order"] == ["q1", "q2"]
    assert info["leaves"] == ["end"]


def test_info_text(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", str(EXAMPLES / "myfirst.urdf")]) == 0
    out = capsys.readouterr().out
    assert "robot 'myfirst'" in out and "dof:         0" in out


def test_check_ok_warning_error_and_strict(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    warn = tmp_path / "warn.urdf"
    warn.write_text('<robot name="w">\n<link name="a"><visual><geometry>'
                    '<sphere radius="-1"/></geometry></visual></link>\n</robot>')
    err = tmp_path / "err.urdf"
    err.write_text('<robot name="e">\n<link name="a"/>\n<link name="b"/>\n</robot>')
    assert main(["check", str(EXAMPLES / "planar2.urdf")]) == 0
    assert main(["check", str(warn)]) == 0
    captured = capsys.readouterr()
    assert f"{warn}:2: warning: [bad-size]" in captured.err
    assert main(["check", "--strict", str(warn)]) == 1
    assert main(["check", str(err)]) == 1
    captured = capsys.readouterr()
    assert f"{err}:3: error: [multiple-roots]" in captured.err
    # Several files: one bad file makes the whole run fail, every file is reported.
    assert main(["check", str(EXAMPLES / "planar2.urdf"), str(err)]) == 1


@pytest.mark.parametrize("content", ["", "not xml", "<robot><link></robot>", "<sdf/>",
                                     '<robot name="r"><joint name="j" type="hinge"/></robot>',
                                     "\x00\x01\x02", '<robot name="r" version="9.9"/>'])
def test_check_bad_input_exit_1_without_traceback(tmp_path: Path, content: str) -> None:
    p = tmp_path / "bad.urdf"
    p.write_text(content)
    res = run("check", str(p))
    assert res.returncode == 1
    assert "Traceback" not in res.stderr
    assert res.stderr.startswith(f"{p}")
    res = run("info", str(p))
    assert res.returncode == 1 and "Traceback" not in res.stderr


def test_missing_file_and_usage_errors(tmp_path: Path) -> None:
    res = run("check", str(tmp_path / "nope.urdf"))
    assert res.returncode == 1 and "cannot read the file" in res.stderr
    assert run().returncode == 2
    assert run("frobnicate").returncode == 2
    assert run("info").returncode == 2
    assert run("check", "--bogus", "x.urdf").returncode == 2


def test_check_meshes(tmp_path: Path) -> None:
    p = tmp_path / "m.urdf"
    p.write_text('<robot name="m"><link name="a"><visual><geometry>'
                 '<mesh filename="meshes/none.stl"/></geometry></visual></link></robot>')
    assert run("check", str(p)).returncode == 0
    res = run("check", "--meshes", str(p))
    assert res.returncode == 1 and "[unresolved-path]" in res.stderr
