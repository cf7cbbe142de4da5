"""Concurrent loads and checks give the sequential results and change no process-wide state.

Before 0.2, ``check()`` switched the warning filters of the whole process
(``warnings.catch_warnings`` is not thread-safe), so concurrent checks could leave an
"ignore URDFWarning" filter behind or make another thread's ``load()`` lose its
warnings, and xacro swapped ``sys.stdout``.  Here 8 threads run 200 loads or checks each,
over files with and without warnings (and a xacro file), and every result, every warning
issued and the process's state afterwards are compared with a sequential run.
"""

from __future__ import annotations

import gc
import os
import sys
import threading
import warnings
from pathlib import Path
from typing import Any

import urdfkit
from conftest import DATA, erd_file
from urdfkit import URDFWarning

THREADS = 8
ROUNDS = 200

# Two documents with warnings, written here: a non-unit axis and a negative mass; an
# unknown material reference, an empty dynamics element and a zero-size box.
WARN_A = """<robot name="wa">
  <link name="a"><inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0"
    izz="1"/></inertial></link>
  <link name="b"/>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 2"/></joint>
</robot>
"""
WARN_B = """<robot name="wb">
  <link name="a"><visual><geometry><box size="0 1 1"/></geometry>
    <material name="nowhere"/></visual></link>
  <link name="b"/>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/><dynamics/></joint>
</robot>
"""


def _files(tmp: Path) -> list[Path]:
    (tmp / "warn_a.urdf").write_text(WARN_A, encoding="utf-8")
    (tmp / "warn_b.urdf").write_text(WARN_B, encoding="utf-8")
    return [tmp / "warn_a.urdf", erd_file("TwoDofs.urdf"), tmp / "warn_b.urdf",
            erd_file("double_pendulum.urdf"), erd_file("ur5_robot.urdf")]


XACRO = DATA / "xacro" / "arm.urdf.xacro"


def _job(k: int, files: list[Path]) -> tuple[str, Path]:
    """The k-th operation of a thread: a load or a check, every 25th of the xacro file."""
    f = XACRO if k % 25 == 24 else files[k % len(files)]
    return ("load" if k % 2 else "check"), f


def _run(op: str, f: Path) -> tuple[Any, ...]:
    if op == "check":
        return ("check", tuple(str(d) for d in urdfkit.check(f)))
    r = urdfkit.load(f)
    return ("load", r.name, r.link_names, r.joint_order, tuple(str(d) for d in r.diagnostics))


def _state() -> dict[str, Any]:
    return {"filters": list(warnings.filters), "gc": gc.isenabled(), "stdout": sys.stdout,
            "stderr": sys.stderr, "cwd": os.getcwd(), "env": dict(os.environ),
            "showwarning": warnings.showwarning}


def test_concurrent_loads_and_checks_match_sequential(tmp_path: Path) -> None:
    files = _files(tmp_path)
    issued: list[str] = []

    def record(message: Warning | str, category: type[Warning], *args: Any,
               **kwargs: Any) -> None:
        if isinstance(message, URDFWarning):
            issued.append(str(message))  # list.append is atomic

    with warnings.catch_warnings():  # set up once, before any thread runs
        warnings.simplefilter("always", URDFWarning)
        warnings.showwarning = record
        before = _state()

        # The sequential reference: what each thread's 200 operations give one by one.
        reference = {}
        for k in range(len(files) * 50):
            op, f = _job(k, files)
            reference[(op, f)] = _run(op, f)
        # Every load issues one warning per diagnostic; checks issue none.
        issued.clear()

        results: dict[int, list[tuple[Any, ...]]] = {}
        errors: list[BaseException] = []
        start = threading.Barrier(THREADS)

        def worker(t: int) -> None:
            try:
                start.wait()
                results[t] = [_run(*_job(t + k, files)) for k in range(ROUNDS)]
            except BaseException as exc:  # reported below, with the thread's number
                errors.append(exc)

        threads = [threading.Thread(target=worker, args=(t,)) for t in range(THREADS)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        after = _state()

    assert errors == []
    expected_warnings = 0
    for t in range(THREADS):
        for k, got in enumerate(results[t]):
            op, f = _job(t + k, files)
            assert got == reference[(op, f)], (t, k, op, f)
            if op == "load":
                expected_warnings += len(got[-1])
    # Not one warning lost or duplicated, though checks ran alongside every load.
    assert expected_warnings > 0
    assert len(issued) == expected_warnings
    assert after == before


def test_check_leaves_the_warning_filters_alone() -> None:
    before = list(warnings.filters)
    urdfkit.check(WARN_A, text=True)
    urdfkit.check(DATA / "xacro" / "arm.urdf.xacro")
    assert list(warnings.filters) == before
