"""Every file urdfkit writes is replaced atomically: a full disk, an unencodable name or a
bad folder leaves the target byte-identical and no temporary file behind.

The full disk is simulated in a child process with ``RLIMIT_FSIZE`` (the kernel refuses
a write past the limit with EFBIG once SIGXFSZ is ignored), over a good file that is
already there.
"""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import urdfkit
from conftest import EXAMPLES, ROOT, erd_file
from urdfkit._fileio import write_atomic
from urdfkit.errors import UNENCODABLE, WRITE_FAILED, WriteError

resource = pytest.importorskip("resource")  # POSIX only, as RLIMIT_FSIZE is

SRC = str(ROOT / "src")
LIMIT = 4096  # bytes: far below what a real robot's URDF takes


def _limited() -> None:
    """In the child, before exec: writes past LIMIT bytes fail with EFBIG, not a signal."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT, LIMIT))


def _run_limited(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": SRC}
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=120, preexec_fn=_limited)


def _good_file(folder: Path) -> tuple[Path, bytes]:
    """An existing, loadable URDF smaller than the limit (the user's file to protect)."""
    target = folder / "robot.urdf"
    good = (EXAMPLES / "planar2.urdf").read_bytes()
    assert len(good) < LIMIT
    target.write_bytes(good)
    return target, good


def _leftovers(folder: Path, keep: set[str]) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)


def test_dump_full_disk_keeps_the_original(tmp_path: Path) -> None:
    target, good = _good_file(tmp_path)
    big = erd_file("talos_full_v2.urdf")  # a URDF far over the limit
    assert big.stat().st_size > 10 * LIMIT
    script = textwrap.dedent(f"""
        import sys, warnings
        import urdfkit
        from urdfkit.errors import WriteError
        warnings.simplefilter("ignore")
        robot = urdfkit.load({str(big)!r})
        try:
            urdfkit.dump(robot, {str(target)!r})
        except WriteError as err:
            print(err.code, isinstance(err, OSError))
            print(err)
            sys.exit(3)
        sys.exit(0)
    """)
    res = _run_limited(["-c", script], tmp_path)
    assert res.returncode == 3, res.stderr
    code, is_oserror = res.stdout.splitlines()[0].split()
    assert code == WRITE_FAILED and is_oserror == "True"
    assert "robot.urdf" in res.stdout and "left as it was" in res.stdout
    assert target.read_bytes() == good
    assert _leftovers(tmp_path, {"robot.urdf"}) == []
    urdfkit.loads(target.read_bytes())  # still the good robot


@pytest.mark.parametrize("command", ["xacro", "tree", "dh2urdf"])
def test_cli_output_full_disk_keeps_the_original(tmp_path: Path, command: str) -> None:
    target, good = _good_file(tmp_path)
    big = str(erd_file("talos_full_v2.urdf"))
    if command == "xacro":  # a plain URDF expands to itself: ~100 kB of output
        args = ["xacro", big, "-o", str(target)]
    elif command == "tree":
        args = ["tree", big, "--dot", "-o", str(target)]
    else:  # a 200-row table makes a URDF far over the limit
        rows = [{"joint": f"j{i}", "type": "R", "theta": 0.0, "d": 0.1, "a": 0.2,
                 "alpha": 0.5} for i in range(200)]
        table = tmp_path / "table.json"
        table.write_text(json.dumps({"convention": "standard", "rows": rows}))
        args = ["dh2urdf", str(table), "-o", str(target)]
    res = _run_limited(["-m", "urdfkit", *args], tmp_path)
    assert res.returncode == 1, res.stderr
    assert f"[{WRITE_FAILED}]" in res.stderr and "Traceback" not in res.stderr
    assert target.read_bytes() == good
    assert _leftovers(tmp_path, {"robot.urdf", "table.json"}) == []


def test_plot_full_disk_keeps_the_original(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "robot.png"
    good = b"\x89PNG not really, but the user's bytes"
    target.write_bytes(good)
    # The planar arm's image at 100 dpi is about 85 kB, far over the limit.
    res = _run_limited(["-m", "urdfkit", "plot", str(EXAMPLES / "planar2.urdf"),
                        "--geometry", "none", "--dpi", "100", "-o", str(target)], tmp_path)
    assert res.returncode == 1, res.stderr
    assert f"[{WRITE_FAILED}]" in res.stderr and "Traceback" not in res.stderr
    assert target.read_bytes() == good
    assert _leftovers(tmp_path, {"robot.png"}) == []


def test_unencodable_name_leaves_the_target(tmp_path: Path) -> None:
    """A lone surrogate (what a non-UTF-8 argv byte becomes) is refused before writing."""
    target, good = _good_file(tmp_path)
    robot = urdfkit.load(EXAMPLES / "planar2.urdf")
    import dataclasses

    bad = dataclasses.replace(robot, name="arm\udcff")
    with pytest.raises(urdfkit.URDFError) as info:
        urdfkit.dump(bad, target)
    assert info.value.code == "xml-char"
    assert "U+DCFF" in str(info.value)
    assert target.read_bytes() == good
    # The layer below: text the encoding cannot hold is refused before the file is opened.
    with pytest.raises(WriteError) as info2:
        write_atomic(target, "<robot name='\udcff'/>")
    assert info2.value.code == UNENCODABLE and "line 1" in str(info2.value)
    assert target.read_bytes() == good
    assert _leftovers(tmp_path, {"robot.urdf"}) == []


def test_cli_unencodable_argument_leaves_the_target(tmp_path: Path) -> None:
    """``dh2urdf --name`` with a non-UTF-8 byte: refused, coded, the old file kept."""
    target, good = _good_file(tmp_path)
    table = tmp_path / "table.json"
    table.write_text(json.dumps({"convention": "standard", "rows": [
        {"joint": "j1", "type": "R", "theta": 0.0, "d": 0.1, "a": 0.2, "alpha": 0.0}]}))
    env = {**os.environ, "PYTHONPATH": SRC}
    res = subprocess.run([os.fsencode(sys.executable), b"-m", b"urdfkit", b"dh2urdf",
                          os.fsencode(table), b"--name", b"arm\xff", b"-o",
                          os.fsencode(target)], env=env, capture_output=True, timeout=60)
    assert res.returncode in (1, 2), res.stderr
    assert b"xml-char" in res.stderr and b"Traceback" not in res.stderr
    assert target.read_bytes() == good
    assert _leftovers(tmp_path, {"robot.urdf", "table.json"}) == []


def test_permissions_kept_and_new_file_gets_umask_mode(tmp_path: Path) -> None:
    target, _ = _good_file(tmp_path)
    target.chmod(0o640)
    robot = urdfkit.load(EXAMPLES / "planar2.urdf")
    urdfkit.dump(robot, target)
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    fresh = tmp_path / "new.urdf"
    urdfkit.dump(robot, fresh)
    umask = os.umask(0o022)  # read the umask (set back at once); the test runs alone here
    os.umask(umask)
    assert stat.S_IMODE(fresh.stat().st_mode) == 0o666 & ~umask
    assert urdfkit.load(fresh) == robot


def test_symlink_is_written_through(tmp_path: Path) -> None:
    real, _ = _good_file(tmp_path)
    link = tmp_path / "link.urdf"
    link.symlink_to(real)
    robot = urdfkit.load(erd_file("ur5_robot.urdf"))
    urdfkit.dump(robot, link)
    assert link.is_symlink() and urdfkit.load(real) == robot


def test_missing_folder_and_folder_target_are_coded(tmp_path: Path) -> None:
    robot = urdfkit.load(EXAMPLES / "planar2.urdf")
    with pytest.raises(WriteError) as info:
        urdfkit.dump(robot, tmp_path / "no" / "such" / "robot.urdf")
    assert info.value.code == WRITE_FAILED and "robot.urdf" in str(info.value)
    with pytest.raises(WriteError) as info2:
        urdfkit.dump(robot, tmp_path)
    assert info2.value.code == WRITE_FAILED and "folder" in str(info2.value)
    assert list(tmp_path.iterdir()) == []


def test_json_surrogate_in_a_dh_table_leaves_the_target(tmp_path: Path) -> None:
    """A JSON ``"\\udcff"`` joint name: refused (xml-char), the old file kept."""
    from urdfkit.cli import main

    target, good = _good_file(tmp_path)
    table = tmp_path / "table.json"
    table.write_text('{"convention": "standard", "rows": [{"joint": "j\\udcff", "type": "R", '
                     '"theta": 0, "d": 0.1, "a": 0.2, "alpha": 0}]}', encoding="ascii")
    assert main(["dh2urdf", str(table), "-o", str(target)]) == 1
    assert target.read_bytes() == good
    assert _leftovers(tmp_path, {"robot.urdf", "table.json"}) == []


def test_xacro_argument_from_non_utf8_argv_leaves_the_target(tmp_path: Path) -> None:
    """``urdfkit xacro arm.urdf.xacro prefix:=<byte 0xff>``: the expanded text holds a
    lone surrogate, which cannot be written as UTF-8: unencodable, exit 1, file kept."""
    pytest.importorskip("xacro")
    target, good = _good_file(tmp_path)
    env = {**os.environ, "PYTHONPATH": SRC}
    xacro_file = ROOT / "tests" / "data" / "xacro" / "arm.urdf.xacro"
    res = subprocess.run([os.fsencode(sys.executable), b"-m", b"urdfkit", b"xacro",
                          os.fsencode(xacro_file), b"prefix:=\xff", b"-o",
                          os.fsencode(target)], env=env, capture_output=True, timeout=120)
    assert res.returncode == 1, res.stderr
    assert b"[unencodable]" in res.stderr and b"Traceback" not in res.stderr
    assert target.read_bytes() == good
    assert _leftovers(tmp_path, {"robot.urdf"}) == []


def test_device_targets_are_written_through(tmp_path: Path) -> None:
    """``-o /dev/stdout`` (a pipe or a redirected file): written to, not replaced."""
    out = tmp_path / "captured.txt"
    env = {**os.environ, "PYTHONPATH": SRC}
    with open(out, "wb") as fh:
        res = subprocess.run([sys.executable, "-m", "urdfkit", "tree",
                              str(EXAMPLES / "planar2.urdf"), "-o", "/dev/stdout"],
                             stdout=fh, stderr=subprocess.PIPE, env=env, timeout=60)
    assert res.returncode == 0, res.stderr
    text = out.read_text()  # (opening /dev/stdout anew starts at offset 0, as open() does)
    assert "root Link: base_link" in text and "dof: 2 (q1, q2)" in text
    piped = subprocess.run([sys.executable, "-m", "urdfkit", "tree",
                            str(EXAMPLES / "planar2.urdf"), "-o", "/dev/stdout"],
                           capture_output=True, text=True, env=env, timeout=60)
    assert piped.returncode == 0 and piped.stdout.startswith("robot name is: planar2")
