"""The benchmark scripts run (``--quick``) and print a table; no timing is asserted.

Peers that this environment lacks must appear as "not installed", never as a crash.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from typing import Any

BENCH = Path(__file__).resolve().parent.parent / "benchmarks"


def _run(script: str, *args: str) -> str:
    proc = subprocess.run([sys.executable, str(BENCH / script), "--quick", *args],
                          capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    return proc.stdout


def _row(out: str, label: str) -> list[str]:
    for line in out.splitlines():
        cells = [x.strip() for x in line.strip().strip("|").split("|")]
        if cells and cells[0] == label:
            return cells
    raise AssertionError(f"no table row {label!r} in:\n{out}")


def _installed(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


def test_bench_parse_quick_prints_table() -> None:
    out = _run("bench_parse.py")
    header = _row(out, "file")
    assert header[2] == "lxml ms"
    panda = _row(out, "panda.urdf")
    assert len(panda) == len(header)
    assert panda[1] == "13"  # links in example-robot-data's panda.urdf
    for tool, module in [("urdfkit", "urdfkit"), ("pinocchio", "pinocchio"),
                         ("yourdfpy", "yourdfpy"), ("urdf_parser_py", "urdf_parser_py"),
                         ("urchin", "urchin")]:
        cell = panda[header.index(f"{tool} ms (x lxml)")]
        if _installed(module):
            assert cell.endswith("x)") and float(cell.split()[0]) > 0, cell
        else:
            assert cell == "not installed", cell
    walk = panda[header.index("lxml+walk ms (x lxml)")]
    # A ratio is printed; its size is a timing, which a loaded machine can invert, so
    # only its form is checked here (the benchmark itself reports the numbers).
    assert walk.endswith("x)") and float(walk.split("(")[1].rstrip("x)")) > 0, walk
    assert _row(out, "generated 200 links")[1] == "200"


def test_bench_parse_warm_option() -> None:
    out = _run("bench_parse.py", "--warm", "--links", "50")
    assert "--warm: an untimed load" in out
    assert _row(out, "generated 50 links")[1] == "50"


def test_bench_fk_quick_prints_table() -> None:
    out = _run("bench_fk.py", "--robot", "panda")
    header = _row(out, "tool")
    assert header[1] == "check"
    for tool, module in [("urdfkit", "urdfkit"), ("pinocchio loop, fk", "pinocchio"),
                         ("urchin", "urchin"), ("yourdfpy", "yourdfpy"),
                         ("roboticstoolbox", "roboticstoolbox"), ("kinpy", "kinpy"),
                         ("pytorch_kinematics (CPU)", "pytorch_kinematics")]:
        row = _row(out, tool)
        if not _installed(module):
            assert row[1] == "not installed", row
            continue
        assert len(row) == len(header), row
        # The poses agree with pinocchio at the checked configuration (pytorch_kinematics
        # keeps float32 constants, hence its looser bound).
        err = float(row[1].split()[0])
        assert err < (1e-6 if module == "pytorch_kinematics" else 1e-9), row
        assert "13 links" in row[1], row
        assert float(row[2].split()[0]) > 0, row


def _floor_module() -> object:
    sys.path.insert(0, str(BENCH))
    try:
        import _floor  # type: ignore[import-not-found]
    finally:
        sys.path.remove(str(BENCH))
    return _floor


def test_floor_builds_the_same_objects(tmp_path: Path) -> None:
    """The ``lxml+objects`` column is a fair floor: for links, joints and materials it
    builds what urdfkit builds (field by field, lines included), only unchecked."""
    from conftest import erd_file, load_quiet

    sys.path.insert(0, str(BENCH))
    try:
        from bench_parse import generate_robot  # type: ignore[import-not-found]
    finally:
        sys.path.remove(str(BENCH))
    floor: Any = _floor_module()
    files = [erd_file("tiago_dual.urdf"), erd_file("panda.urdf"),
             generate_robot(60, tmp_path / "gen.urdf")]

    def origin(o: Any) -> tuple[Any, ...]:
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, None) if o is None else (*o.xyz, *o.rpy, o.line)

    for path in files:
        robot = load_quiet(path)
        links, joints, materials = floor.build(path)
        assert len(links) == len(robot.links) and len(joints) == len(robot.joints)
        assert [(m.name, m.rgba, m.line) for m in materials] == \
            [(m.name, m.rgba, m.line) for m in robot.materials]
        for a, b in zip(links, robot.links, strict=True):
            assert (a.name, a.line, len(a.visuals), len(a.collisions)) == \
                (b.name, b.line, len(b.visuals), len(b.collisions))
            if b.inertial is not None:
                ia, ib = a.inertial, b.inertial
                assert (ia.mass, ia.inertia, ia.line) == (ib.mass, ib.inertia, ib.line)
                if ia.origin is not None:
                    assert origin(ia.origin) == origin(ib.origin)
            for va, vb in zip(a.visuals + a.collisions, b.visuals + b.collisions, strict=True):
                assert (va.name, va.geometry, va.line) == (vb.name, vb.geometry, vb.line)
                if va.origin is not None:
                    assert origin(va.origin) == origin(vb.origin)
            for va, vb in zip(a.visuals, b.visuals, strict=True):
                ma, mb = va.material, vb.material
                assert (ma is None) == (mb is None)
                if ma is not None:
                    assert (ma.name, ma.rgba, ma.line) == (mb.name, mb.rgba, mb.line)
        for ja, jb in zip(joints, robot.joints, strict=True):
            assert (ja.name, ja.type, ja.parent, ja.child, ja.axis, ja.limit, ja.calibration,
                    ja.mimic, ja.safety_controller, ja.line) == \
                (jb.name, jb.type, jb.parent, jb.child, jb.axis, jb.limit, jb.calibration,
                 jb.mimic, jb.safety_controller, jb.line)
            da, db = ja.dynamics, jb.dynamics
            assert (da is None) == (db is None)
            if da is not None:
                assert (da.damping, da.friction, da.line) == (db.damping, db.friction, db.line)
            if ja.origin is not None:
                assert origin(ja.origin) == origin(jb.origin)
