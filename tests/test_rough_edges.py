"""What a new user of 0.1 hit: near-round DH values, install and package hints, "did you
mean", cause before cascade, submodules as attributes, fk formats, short reprs, one note
per missing dependency, plot view presets."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import tomllib
from spatialmath import SE3, UnitQuaternion

import urdfkit
from conftest import EXAMPLES, ROOT, erd_file, load_quiet, loads_quiet
from urdfkit import model as md
from urdfkit.cli import main
from urdfkit.dh import near_round
from urdfkit.errors import EXTRA_PACKAGES, install_hint

PLANAR_1_5708 = """<robot name="p">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="continuous"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="1 0 0" rpy="1.5708 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"""


# -- 2. near-round values ---------------------------------------------------------------------

def test_near_round_values_get_a_note_with_the_snap_that_cleans_them() -> None:
    robot = loads_quiet(PLANAR_1_5708)
    t = robot.dh()
    # 1.5708 - pi/2 = 3.67e-6 rad (hand calculation): alpha of row 1 shows it.
    dev = 1.5708 - math.pi / 2
    found = near_round(t)
    assert [w for w, _, _ in found] == ["row 1 alpha"]
    assert found[0][2] == pytest.approx(dev, rel=1e-9)
    note = t.notes[-1]
    assert note.startswith("near-round values") and "row 1 alpha = pi/2 + 3.7e-06 rad" in note
    # The snap it names: the deviation rounded up to two digits, 3.7e-6.
    assert "snap 3.7e-06 (--snap 3.7e-06; snap=3.7e-06 in Python)" in note
    snapped = robot.dh(snap=3.7e-6)
    assert snapped.rows[0].alpha == math.pi / 2 and not near_round(snapped)
    assert not any(n.startswith("near-round") for n in snapped.notes)
    # What it changes: the second axis tilts by dev, so the pose entries change by about
    # dev (the sine of a small angle; the tip sits on that axis, so no lever arm).
    assert f"moves the FK by up to {snapped.snap_change:.2g}" in note
    assert snapped.snap_change == pytest.approx(abs(dev), rel=0.05)
    assert "near-round values" in t.to_text()


def test_round_values_get_no_note() -> None:
    t = load_quiet(EXAMPLES / "planar2.urdf").dh()
    assert not near_round(t) and not any("near-round" in n for n in t.notes)


def test_puma560_xacro_note(capsys: pytest.CaptureFixture[str]) -> None:
    import rtbdata

    puma = (Path(rtbdata.__file__).parent / "xacro" / "unimation_puma560_description"
            / "urdf" / "puma560_robot.urdf.xacro")
    assert main(["dh", str(puma)]) == 0
    out = capsys.readouterr().out
    # The file writes pi/2 as 1.570796325 (1.8e-9 short, read from the file).
    assert "near-round values" in out and "alpha = pi/2 - 1.8e-09 rad" in out
    assert "--snap 1.8e-09" in out
    assert main(["dh", str(puma), "--snap", "1.8e-09"]) == 0
    out = capsys.readouterr().out
    assert "near-round" not in out and "base: identity" in out


# -- 3. hints that work --------------------------------------------------------------------------

def test_install_hints_name_the_real_packages() -> None:
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    for extra, pkgs in EXTRA_PACKAGES.items():
        names = {p.split(">")[0].split("=")[0].split("[")[0] for p in extras[extra]}
        assert set(pkgs.split()) == names, extra
        assert install_hint(extra).startswith(f"pip install {pkgs} ")
        assert f"pip install -e '.[{extra}]'" in install_hint(extra)
    # No hint in the sources, docs or examples tells users to install "urdfkit[...]",
    # which fails from a clone (No matching distribution found for urdfkit).
    for folder in ("src", "docs", "examples"):
        for path in (ROOT / folder).rglob("*"):
            if path.suffix in (".py", ".md"):
                assert "install 'urdfkit[" not in path.read_text() and \
                    'install "urdfkit[' not in path.read_text(), path
    assert 'install "urdfkit[' not in (ROOT / "README.md").read_text()


MISSING_PKG = """<robot name="m"><link name="a"><visual><geometry>
  <mesh filename="package://no_such_pkg/m.stl"/></geometry></visual></link></robot>"""


def test_missing_package_hint_speaks_each_interface(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "m.urdf"
    f.write_text(MISSING_PKG)
    robot = load_quiet(f)
    with pytest.raises(urdfkit.ResolveError) as info:
        robot.resolve("package://no_such_pkg/m.stl")
    assert "packages={'no_such_pkg': DIR}" in str(info.value)
    assert main(["check", "--meshes", str(f)]) == 1
    err = capsys.readouterr().err
    assert "--package no_such_pkg=DIR" in err and "packages={" not in err


def test_xacro_find_hint_on_the_command_line(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "r.urdf.xacro"
    f.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                 '<xacro:include filename="$(find kuka_kr6_support)/urdf/x.xacro"/></robot>')
    assert main(["info", str(f)]) == 1
    err = capsys.readouterr().err
    assert "--package kuka_kr6_support=DIR" in err and "packages={" not in err
    with pytest.raises(urdfkit.URDFError) as info:
        urdfkit.load(f)
    assert "packages={'kuka_kr6_support': DIR}" in str(info.value)


# -- 4. did you mean; cause before cascade -------------------------------------------------------

TYPO = """<robot name="r">
  <link name="base"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <joint name="j1" type="revolut">
    <parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="fixed">
    <parent link="link1"/><child link="link_2"/>
  </joint>
  <joint name="j3" type="fixed"><mimic joint="j_1"/>
    <parent link="link1"/><child link="link3"/>
  </joint>
</robot>"""


def test_check_suggests_joint_types_and_names(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "typo.urdf"
    f.write_text(TYPO)
    assert main(["check", str(f)]) == 1
    lines = capsys.readouterr().err.splitlines()
    by_code = {ln.split("[")[1].split("]")[0]: ln for ln in lines}
    assert by_code["unknown-joint-type"].endswith("did you mean 'revolute'?")
    assert "names child link 'link_2'" in by_code["unknown-link"]
    assert "did you mean 'link2'" in by_code["unknown-link"]
    assert by_code["mimic-missing"].endswith("did you mean 'j1'?")
    # The misspelt child leaves link2 without a parent: the cascade comes after its cause
    # and names it.
    codes = [ln.split("[")[1].split("]")[0] for ln in lines]
    assert codes.index("unknown-link") < codes.index("multiple-roots")
    assert "probably because joint 'j2' names child link 'link_2' (meant 'link2'?)" \
        in by_code["multiple-roots"]


def test_cause_before_cascade_in_the_loaded_diagnostics() -> None:
    # The orphaned link comes first in the file (line 2), its cause later (line 4).
    text = ('<robot name="r">\n<link name="lost"/>\n<link name="base"/>\n'
            '<joint name="j" type="fixed"><parent link="base"/><child link="lots"/></joint>'
            '\n</robot>')
    codes = [d.code for d in loads_quiet(text).diagnostics]
    assert codes.index("unknown-link") < codes.index("multiple-roots")


# -- 5. submodules as attributes -----------------------------------------------------------------

def test_public_submodules_are_attributes_without_import_cost() -> None:
    code = ("import sys, urdfkit\n"
            "lazy = ['urdfkit.cli', 'urdfkit.testing', 'urdfkit.tree', 'urdfkit.se3']\n"
            "assert not [m for m in lazy if m in sys.modules], 'imported eagerly'\n"
            "import types\n"
            "for name in ('cli', 'testing', 'tree', 'se3', 'kinematics', 'dh', 'parse',"
            " 'model', 'errors', 'resolve', 'write'):\n"
            "    assert isinstance(getattr(urdfkit, name), types.ModuleType), name\n"
            "assert urdfkit.kinematics.forward.fk and urdfkit.cli.main\n"
            "assert 'cli' in dir(urdfkit)\n"
            "try:\n    urdfkit.nope\nexcept AttributeError as e:\n    print('ok', e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, check=False)
    assert out.returncode == 0, out.stderr
    assert "ok module 'urdfkit' has no attribute 'nope'" in out.stdout


# -- 6. fk formats -----------------------------------------------------------------------------

def _table(text: str) -> dict[str, list[float]]:
    rows = [ln.split() for ln in text.splitlines() if ln and not ln.startswith("#")]
    return {r[0]: [float(v) for v in r[1:]] for r in rows[1:]}


def test_fk_formats(capsys: pytest.CaptureFixture[str]) -> None:
    f = str(erd_file("ur5_robot.urdf"))
    q = "0.3,-1.1,0.7,0.2,-0.5,1.3"
    robot = load_quiet(f)
    T = robot.fk([0.3, -1.1, 0.7, 0.2, -0.5, 1.3], link="tool0")
    assert main(["fk", f, "--q", q, "--link", "tool0", "--format", "xyzrpy"]) == 0
    got = _table(capsys.readouterr().out)["tool0"]
    # spatialmath's RPY with order zyx is URDF's rpy (an independent conversion).
    assert got[:3] == pytest.approx(T[:3, 3], abs=1e-9)
    assert got[3:] == pytest.approx(SE3(T, check=False).rpy(order="zyx"), abs=1e-9)
    assert main(["fk", f, "--q", q, "--link", "tool0", "--format", "xyzquat"]) == 0
    got = _table(capsys.readouterr().out)["tool0"]
    s, v = UnitQuaternion(SE3(T, check=False)).s, UnitQuaternion(SE3(T, check=False)).v
    ref = np.array([*v, s]) * (1 if s >= 0 else -1)
    assert got[3:] == pytest.approx(ref, abs=1e-9) and got[6] >= 0
    assert main(["fk", f, "--q", q, "--format", "json"]) == 0
    data = __import__("json").loads(capsys.readouterr().out)
    assert np.allclose(data["tool0"], T, atol=1e-12)
    assert main(["fk", f, "--q", q, "--link", "tool0", "--format", "matrix"]) == 0
    mat = capsys.readouterr().out.splitlines()
    assert mat[0] == "tool0:" and [float(x) for x in mat[1].split()] == pytest.approx(
        T[0], abs=1e-9)
    assert main(["fk", f, "--json", "--format", "xyzrpy"]) == 2


def test_matrix_to_quat_round_trips_everywhere() -> None:
    from urdfkit._so3 import matrix_to_quat, quat_to_matrix

    rng = np.random.default_rng(0)
    q = rng.normal(size=(2000, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    # Also the half-turns, where w = 0 and one of x, y, z carries the rotation.
    q = np.vstack([q, np.eye(4)])
    R = quat_to_matrix(q)
    back = matrix_to_quat(R)
    assert np.abs(quat_to_matrix(back) - R).max() < 1e-15 * 8
    assert np.allclose(np.abs(np.sum(back * q, axis=-1)), 1.0, atol=1e-12)
    assert (back[:, 3] >= 0).all()


# -- 7. reprs, notes, views -------------------------------------------------------------------------

def test_reprs_hide_defaults_and_read_back() -> None:
    robot = load_quiet(erd_file("ur5_robot.urdf"))
    ns = {k: getattr(md, k) for k in md.__all__}
    for item in [*robot.links, *robot.joints]:
        text = repr(item)
        for noise in ("extras=()", "extra_attrib=()", "color_extras=()", "=None"):
            assert noise not in text, text
        if "RawElement" not in text:
            assert eval(text, ns) == item
    j = md.Joint(name="q", type=md.JointType.FIXED, parent="a", child="b")
    assert repr(j) == "Joint(name='q', type=JointType.FIXED, parent='a', child='b')"
    assert repr(md.Origin()) == "Origin()"
    assert repr(md.Origin(xyz=(1.0, 0.0, 0.0))) == "Origin(xyz=(1.0, 0.0, 0.0))"
    # Equality still compares every field, default or not.
    assert md.Link(name="a") != md.Link(name="a", extra_attrib=(("k", "v"),))
    assert hash(md.Origin()) == hash(md.Origin(xyz=(0.0, 0.0, 0.0)))


MESHES = """<robot name="m">
  <link name="a"><visual><geometry><mesh filename="t1.stl"/></geometry></visual>
    <visual><geometry><mesh filename="t2.stl"/></geometry></visual></link>
  <link name="b"><visual><geometry><mesh filename="t3.stl"/></geometry></visual></link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>"""


def test_one_note_per_missing_dependency(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    for k in (1, 2, 3):
        (tmp_path / f"t{k}.stl").write_text("solid t\nendsolid t\n")
    (tmp_path / "m.urdf").write_text(MESHES)
    monkeypatch.setitem(sys.modules, "trimesh", None)  # import trimesh -> ImportError
    assert main(["plot", str(tmp_path / "m.urdf"), "-o", str(tmp_path / "m.png")]) == 0
    err = capsys.readouterr().err.splitlines()
    notes = [ln for ln in err if "trimesh" in ln]
    assert len(notes) == 1 and "3 meshes drawn as markers" in notes[0]
    assert "pip install trimesh pycollada" in notes[0]


@pytest.mark.parametrize(("view", "end_on"), [("top", "z"), ("front", "y"), ("side", "x")])
def test_plot_view_presets(view: str, end_on: str) -> None:
    res = urdfkit.plot(load_quiet(EXAMPLES / "planar2.urdf"), [0.5, 0.8], view=view)
    ax = res.ax
    assert ax._focal_length == np.inf  # matplotlib's mark of an orthographic projection
    assert list(getattr(ax, f"get_{end_on}ticks")()) == []
    others = [a for a in "xyz" if a != end_on]
    assert all(len(getattr(ax, f"get_{a}ticks")()) > 1 for a in others)
    elev, azim = {"top": (90, -90), "front": (0, -90), "side": (0, 0)}[view]
    assert (ax.elev, ax.azim) == (elev, azim)
    with pytest.raises(urdfkit.BadArgumentError):
        urdfkit.plot(load_quiet(EXAMPLES / "planar2.urdf"), view="under")  # type: ignore[arg-type]


def test_straight_down_by_hand_drops_the_z_ticks_too() -> None:
    res = urdfkit.plot(load_quiet(EXAMPLES / "planar2.urdf"), [0.5, 0.8], elev=90, azim=-90)
    assert list(res.ax.get_zticks()) == [] and len(res.ax.get_xticks()) > 1
    res = urdfkit.plot(load_quiet(EXAMPLES / "planar2.urdf"), [0.5, 0.8])
    assert len(res.ax.get_zticks()) > 1  # the default oblique view keeps all three


def test_plot_view_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p.png"
    assert main(["plot", str(EXAMPLES / "planar2.urdf"), "--q", "0.5,0.8", "--view", "top",
                 "-o", str(out)]) == 0
    assert out.stat().st_size > 1000
    assert main(["plot", str(EXAMPLES / "planar2.urdf"), "--view", "iso", "--elev", "3",
                 "-o", str(out)]) == 2
    assert "cannot go with it" in capsys.readouterr().err


def test_template_names_get_no_suggestion() -> None:
    # A name still holding xacro template text comes from an unexpanded file, not a typo:
    # no "did you mean"; a real typo of the same name still gets one.
    from urdfkit.errors import did_you_mean

    known = ["wheel_left_joint", "wheel_right_joint"]
    assert did_you_mean("wheel_{side}_joint", known) == ""
    assert did_you_mean("${prefix}wheel_left_joint", known) == ""
    assert "'wheel_left_joint'" in did_you_mean("wheel_lef_joint", known)
