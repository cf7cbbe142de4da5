"""The xacro front step: expansion without ROS, $(find) through urdfkit's resolver,
located errors, the ``urdfkit xacro`` command, and every robot rtb-data ships as xacro."""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import math
import os
import shutil
import sys
import threading
import warnings
from pathlib import Path
from typing import Any

import pytest
from lxml import etree

import urdfkit
from conftest import DATA, distribution_files, load_quiet
from urdfkit import URDFError, URDFWarning, XacroError
from urdfkit.cli import main
from urdfkit.parse._xacro import INSTALL_HINT, expand_xacro
from urdfkit.resolve import missing_files

X = DATA / "xacro"
ERR = X / "errors"


def first(err: pytest.ExceptionInfo[XacroError]) -> urdfkit.Diagnostic:
    d = err.value.diagnostic
    assert d is not None
    assert d.code == "xacro-error"
    return d


# -- what the xacro language does, checked against hand-written expectations -----------

def test_defaults_expand_to_the_hand_written_urdf() -> None:
    # arm_expected.urdf is written by hand from arm.urdf.xacro's defaults (derivation in
    # its header comment): properties, pi/2, radians(), 2*L, the macro from a relative
    # include that itself includes limits.xacro, and the xacro:if branch.
    got = load_quiet(X / "arm.urdf.xacro")
    want = load_quiet(X / "arm_expected.urdf")
    assert got.name == want.name
    assert got.links == want.links
    assert got.joints == want.joints
    assert got.joint("link2_joint").origin.rpy[2] == math.pi / 2
    assert got.joint("link1_joint").limit.upper == math.radians(170)  # type: ignore[union-attr]


def test_args_override_defaults() -> None:
    r = load_quiet(X / "arm.urdf.xacro",
                   xacro_args={"prefix": "r_", "with_tool": "false", "length": "1"})
    assert r.link_names == ("r_base_link", "r_link1", "r_link2", "r_flange")
    # xacro:unless took over from xacro:if; z = 2 * length = 2.0 (hand calculation).
    assert r.joint("r_link2_joint").origin.xyz == (0.0, 0.0, 2.0)
    cyl = r.link("r_link2").visuals[0].geometry
    assert isinstance(cyl, urdfkit.Cylinder) and cyl.length == 2.0


def test_xacro_args_alone_select_xacro() -> None:
    # load() picks xacro by suffix, or when xacro_args are given; xacro=True forces it.
    copy = X / "arm.urdf.xacro"
    r = load_quiet(copy, xacro=True, xacro_args={"prefix": "p_"})
    assert r.root == "p_base_link"


def test_relative_includes_do_not_depend_on_cwd(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    r = load_quiet(X / "arm.urdf.xacro")
    assert r.joint("link1_joint").limit.lower == -math.radians(170)  # type: ignore[union-attr]
    monkeypatch.chdir(X / "parts")
    r2 = load_quiet(Path("..") / "arm.urdf.xacro")
    assert r2 == r


def test_files_lists_every_file_read() -> None:
    res = expand_xacro(X / "arm.urdf.xacro")
    assert [Path(f).name for f in res.files] == ["arm.urdf.xacro", "link.xacro", "limits.xacro"]
    assert res.source == f"{X / 'arm.urdf.xacro'} (expanded)"


def test_yaml_and_units() -> None:
    # params.yaml: height 0.75, limit !degrees 90 -> pi/2 rad.
    r = load_quiet(X / "yaml_robot.urdf.xacro")
    j = r.joint("j")
    assert j.origin.xyz == (0.0, 0.0, 0.75)
    assert j.limit is not None and j.limit.upper == pytest.approx(math.pi / 2, rel=1e-15)


# -- $(find pkg) without ROS --------------------------------------------------------------

GRIPPER = X / "elsewhere" / "gripper_parts"


def test_find_through_packages_mapping() -> None:
    r = load_quiet(X / "with_gripper.urdf.xacro", packages={"gripper_parts": GRIPPER})
    assert r.joint("finger_joint").parent == "palm"


def test_find_through_ros_package_path(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(GRIPPER.parent))
    r = load_quiet(X / "with_gripper.urdf.xacro")
    assert r.joint("finger_joint").type is urdfkit.JointType.PRISMATIC


def test_find_through_ament_prefix_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    shutil.copytree(GRIPPER, tmp_path / "share" / "gripper_parts")
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path))
    r = load_quiet(X / "with_gripper.urdf.xacro")
    assert "finger" in r.link_names


def test_find_through_hook() -> None:
    seen: list[str] = []

    def hook(name: str) -> Path | None:
        seen.append(name)
        return GRIPPER if name == "gripper_parts" else None

    res = expand_xacro(X / "with_gripper.urdf.xacro", hook=hook)
    assert seen == ["gripper_parts"]
    assert '<link name="finger"/>' in res.text


def test_find_by_walking_up_to_package_xml() -> None:
    f = X / "ws" / "arm_description" / "urdf" / "robot.urdf.xacro"
    r = load_quiet(f)
    assert r.link_names == ("base_link",)
    # package:// in the expanded text resolves the same way, relative to the .xacro file.
    assert missing_files(r) == []


def test_mapping_wins_over_walking_up(tmp_path: Path) -> None:
    other = tmp_path / "arm_description"
    shutil.copytree(X / "ws" / "arm_description", other)
    base = other / "urdf" / "base.xacro"
    base.write_text(base.read_text().replace('name="base_link"', 'name="mapped_base"'))
    f = X / "ws" / "arm_description" / "urdf" / "robot.urdf.xacro"
    r = load_quiet(f, packages={"arm_description": other})
    assert r.link_names == ("mapped_base",)


def test_package_not_found(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    with pytest.raises(XacroError) as err:
        urdfkit.load(X / "with_gripper.urdf.xacro")
    d = first(err)
    assert d.file == str(X / "with_gripper.urdf.xacro")
    assert d.line == 3
    assert "$(find gripper_parts)" in d.message and "packages=" in d.message


# -- errors: XacroError names the .xacro file and, where it can, the line --------------------
# Line numbers are counted by hand in each fixture.

@pytest.mark.parametrize(("name", "file", "line", "words"), [
    ("undefined_property", "undefined_property.urdf.xacro", 8, ["'height' is not defined"]),
    ("in_macro", "broken_macro.xacro", 8, ["'wheel_radius'", "in macro wheel",
                                           "included from", "in_macro.urdf.xacro"]),
    ("missing_include", "missing_include.urdf.xacro", 4, ["no_such_file.xacro"]),
    ("undefined_arg", "undefined_arg.urdf.xacro", 3, ["'prefix'", "prefix:=VALUE"]),
    ("missing_package", "missing_package.urdf.xacro", 4, ["no_such_package"]),
    ("bad_xml", "bad_xml.urdf.xacro", 5, ["XML syntax error", "mismatched tag"]),
    ("unknown_macro", "unknown_macro.urdf.xacro", 4, ["unknown macro name: xacro:leg"]),
    ("fatal", "fatal.urdf.xacro", 5, ["only 6 joints are supported"]),
    ("bad_param", "bad_param.urdf.xacro", 5, ['Invalid parameter "link"', "in macro wheel"]),
    ("missing_param", "missing_param.urdf.xacro", 6, ["Undefined parameters [parent]"]),
])
def test_errors_are_located(name: str, file: str, line: int, words: list[str]) -> None:
    with pytest.raises(XacroError) as err:
        urdfkit.load(ERR / f"{name}.urdf.xacro")
    assert isinstance(err.value, URDFError)
    d = first(err)
    assert Path(d.file).name == file
    assert d.line == line
    for w in words:
        assert w in d.message
    assert str(err.value).startswith(f"{d.file}:{line}: error: [xacro-error] ")
    assert "\n" not in str(err.value)


def test_error_names_the_file_as_given(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(X)
    with pytest.raises(XacroError) as err:
        urdfkit.load("errors/in_macro.urdf.xacro")
    assert first(err).file == str(Path("errors") / "broken_macro.xacro")


def test_missing_file() -> None:
    with pytest.raises(XacroError) as err:
        urdfkit.load(X / "nope.urdf.xacro")
    assert "no such file" in first(err).message


def test_missing_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    # A None entry in sys.modules makes `import xacro` raise ImportError.
    monkeypatch.setitem(sys.modules, "xacro", None)
    with pytest.raises(XacroError) as err:
        urdfkit.load(X / "arm.urdf.xacro")
    # The real dependency first (the extra's name alone fails outside PyPI).
    assert "pip install xacro (or, in a urdfkit source tree, pip install -e '.[xacro]')" \
        in str(err.value)
    assert INSTALL_HINT in str(err.value)
    assert first(err).file == str(X / "arm.urdf.xacro")


def test_diagnostics_on_expanded_text_say_so(tmp_path: Path) -> None:
    f = tmp_path / "axis.urdf.xacro"
    f.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                 '  <xacro:property name="k" value="2"/>\n  <link name="a"/><link name="b"/>\n'
                 '  <joint name="j" type="continuous"><parent link="a"/><child link="b"/>\n'
                 '    <axis xyz="0 0 ${k}"/></joint>\n</robot>\n')
    r = load_quiet(f)
    d = next(d for d in r.diagnostics if d.code == "non-unit-axis")
    assert d.file == f"{f} (expanded)"
    # The line refers to the expanded text (what `urdfkit xacro` prints), not to the file.
    text = expand_xacro(f).text
    assert d.line is not None and '<axis xyz="0 0 2"/>' in text.splitlines()[d.line - 1]


def test_fatal_parse_error_after_expansion(tmp_path: Path) -> None:
    f = tmp_path / "num.urdf.xacro"
    f.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                 '  <xacro:property name="r" value="abc"/>\n'
                 '  <link name="a"/><link name="b"/>\n'
                 '  <joint name="j" type="fixed"><origin xyz="${r} 0 0"/><parent link="a"/>'
                 '<child link="b"/></joint>\n</robot>\n')
    with pytest.raises(URDFError) as err:
        urdfkit.load(f)
    assert not isinstance(err.value, XacroError)
    d = err.value.diagnostic
    assert d is not None and d.code == "bad-number" and d.file == f"{f} (expanded)"


# -- what xacro prints becomes diagnostics; nothing reaches the terminal -------------------

def test_printed_warnings_become_diagnostics(capfd: pytest.CaptureFixture[str]) -> None:
    with pytest.warns(URDFWarning) as rec:
        r = urdfkit.load(ERR / "warns.urdf.xacro")
    assert r.link_names == ("a",)
    got = [(w.message.diagnostic.code, w.message.diagnostic.line, w.message.diagnostic.message)
           for w in rec.list if isinstance(w.message, URDFWarning)]
    assert got == [("xacro-warning", 3, "redefining global symbol: pi"),
                   ("xacro-warning", 5, "this robot is a test")]
    assert [(d.code, d.line) for d in r.diagnostics] == [("xacro-warning", 3), ("xacro-warning", 5)]
    assert all(d.file == str(ERR / "warns.urdf.xacro") for d in r.diagnostics)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_strict_raises_on_xacro_warnings() -> None:
    with pytest.raises(URDFError) as err:
        urdfkit.load(ERR / "warns.urdf.xacro", strict=True)
    assert [d.code for d in err.value.diagnostics] == ["xacro-warning", "xacro-warning"]
    assert [d.code for d in urdfkit.check(ERR / "warns.urdf.xacro")] == ["xacro-warning"] * 2


def test_failure_prints_nothing(capfd: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(XacroError):
        expand_xacro(ERR / "in_macro.urdf.xacro")
    assert capfd.readouterr() == ("", "")


# -- no global state left behind ---------------------------------------------------------

def _xacro_globals() -> dict[str, Any]:
    import xacro
    import xacro.substitution_args as sa

    yaml = importlib.import_module("yaml")

    return {
        "find": sa._eval_find, "eval_find": sa._eval_dict.get("find"),
        "filestack": xacro.filestack, "macrostack": xacro.macrostack,
        "includes": (id(xacro.all_includes), list(xacro.all_includes)),
        "context": dict(xacro.substitution_args_context), "verbosity": xacro.verbosity,
        "yaml": dict(yaml.SafeLoader.yaml_constructors),
        "stdout": sys.stdout, "stderr": sys.stderr,
    }


@pytest.mark.parametrize("name", ["yaml_robot.urdf.xacro", "errors/in_macro.urdf.xacro",
                                  "errors/bad_xml.urdf.xacro", "with_gripper.urdf.xacro"])
def test_xacro_globals_are_restored(name: str) -> None:
    before = _xacro_globals()
    with contextlib.suppress(XacroError):
        expand_xacro(X / name, {"unused": "1"})
    assert _xacro_globals() == before
    import xacro

    assert xacro._empty_text_node.parentNode is None  # no document kept alive


def test_yaml_safe_loader_is_left_alone() -> None:
    yaml = importlib.import_module("yaml")

    expand_xacro(X / "yaml_robot.urdf.xacro")
    # xacro registers !degrees on yaml.SafeLoader; after expand it is gone again.
    with pytest.raises(yaml.constructor.ConstructorError):
        yaml.safe_load("!degrees 90")


def test_concurrent_expansions_do_not_mix() -> None:
    results: dict[str, tuple[str, ...]] = {}

    def run(prefix: str) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", URDFWarning)
            results[prefix] = urdfkit.load(X / "arm.urdf.xacro",
                                           xacro_args={"prefix": prefix}).link_names

    threads = [threading.Thread(target=run, args=(f"t{i}_",)) for i in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in range(6):
        p = f"t{i}_"
        assert results[p] == (f"{p}base_link", f"{p}link1", f"{p}link2", f"{p}tool")


# -- the command line ------------------------------------------------------------------------

def test_cli_xacro_prints_the_expansion(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["xacro", str(X / "arm.urdf.xacro"), "prefix:=c_", "with_tool:=false"]) == 0
    out = capsys.readouterr().out
    assert out == expand_xacro(X / "arm.urdf.xacro", {"prefix": "c_", "with_tool": "false"}).text
    root = etree.fromstring(out.encode())
    assert [e.get("name") for e in root.iter("link")] == ["c_base_link", "c_link1", "c_link2",
                                                          "c_flange"]


def test_cli_xacro_output_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "arm.urdf"
    assert main(["xacro", str(X / "arm.urdf.xacro"), "-o", str(out)]) == 0
    assert capsys.readouterr().out == ""
    assert load_quiet(out).joints == load_quiet(X / "arm_expected.urdf").joints


def test_cli_xacro_package_option(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["xacro", str(X / "with_gripper.urdf.xacro"),
                 "--package", f"gripper_parts={GRIPPER}"])
    assert code == 0
    assert '<link name="finger"/>' in capsys.readouterr().out


def test_cli_xacro_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["xacro", str(ERR / "undefined_property.urdf.xacro")]) == 1
    cap = capsys.readouterr()
    assert cap.out == ""
    assert cap.err.startswith(f"{ERR / 'undefined_property.urdf.xacro'}:8: error: [xacro-error]")
    assert "Traceback" not in cap.err


def test_cli_bad_assignment_is_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["xacro", str(X / "arm.urdf.xacro"), "prefix=x"]) == 2
    assert "name:=value" in capsys.readouterr().err


def test_cli_fk_takes_xacro_args(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    assert main(["fk", str(X / "arm.urdf.xacro"), "prefix:=f_", "length:=1", "--json",
                 "--link", "f_tool"]) == 0
    T = json.loads(capsys.readouterr().out)["f_tool"]
    # Joints along z: 0.1 (link1) + 2 * length (link2) + length + 0.05 (tool) = 3.15.
    assert T[2][3] == pytest.approx(3.15, abs=1e-12)
    assert main(["tree", str(X / "arm.urdf.xacro"), "with_tool:=false"]) == 0
    assert "flange" in capsys.readouterr().out


def test_cli_info_and_check_take_xacro_args(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", "--json", str(X / "arm.urdf.xacro"), "prefix:=i_"]) == 0
    out = capsys.readouterr().out
    assert '"root": "i_base_link"' in out
    assert main(["check", str(X / "arm.urdf.xacro"), str(ERR / "warns.urdf.xacro"),
                 "with_tool:=false"]) == 0
    cap = capsys.readouterr()
    assert "redefining global symbol: pi" in cap.err
    assert f"{ERR / 'warns.urdf.xacro'}: ok (0 errors, 2 warnings)" in cap.out
    assert main(["check", str(ERR / "fatal.urdf.xacro")]) == 1
    assert "only 6 joints are supported" in capsys.readouterr().err


# -- rtb-data: every xacro robot it ships ------------------------------------------------------

XACRO_NS = {"http://www.ros.org/wiki/xacro", "http://ros.org/wiki/xacro",
            "http://wiki.ros.org/xacro"}
DIRECTIVES = {"macro", "property", "include", "arg", "element", "attribute", "if", "unless",
              "insert_block", "call"}


def instantiates_something(path: Path) -> bool:
    """Whether a xacro file describes a robot rather than only defining things.

    The rule: its root is <robot> and it has a direct <link> child or a direct macro
    call (a xacro:NAME element whose NAME is not a xacro directive).  Files holding only
    macro, property, include and arg definitions (with, at most, top-level materials)
    expand to a robot with no links: they exist to be included.
    """
    root = etree.parse(str(path)).getroot()
    if etree.QName(root).localname != "robot":
        return False
    for child in root:
        if not isinstance(child.tag, str):
            continue
        q = etree.QName(child)
        if q.namespace is None and q.localname == "link":
            return True
        if q.namespace in XACRO_NS and q.localname not in DIRECTIVES:
            return True
    return False


RTB_XACRO = distribution_files("rtb-data", ".xacro")
RTB_ROBOTS = [p for p in RTB_XACRO if instantiates_something(p)]
RTB_ROOT = next(p for p in RTB_XACRO[0].parents if p.name == "rtbdata")
KUKA = RTB_ROOT / "xacro" / "kuka_description"
ABB = RTB_ROOT / "xacro" / "abb_irb140_description"

# rtb-data renamed the ROS packages its xacro files name in $(find ...) and dropped their
# package.xml: kuka_experimental's kuka_kr6_support ships as kuka_description/kuka_kr6,
# ros-industrial's abb_irb140 as abb_irb140_description.  As in a ROS workspace, the user
# says where those packages are; everything else ($(find qut_frankie_description),
# $(find kuka_resources), $(find armer_xarm), package://...) is found by walking up.
RTB_PACKAGES: dict[str, str | os.PathLike[str]] = {
    f"{d.name}_support": d for d in KUKA.iterdir() if d.is_dir() and d.name != "kuka_resources"}
RTB_PACKAGES["abb_irb140"] = ABB

# kr210l150_macro.xacro uses <property> without the xacro: prefix, which xacro removed in
# 1.14 (2019); the PyPI xacro therefore never defines `deg` and fails, as ROS 2 xacro does.
LEGACY = {"kr210l150.xacro"}


def test_rtb_data_robot_count() -> None:
    assert len(RTB_XACRO) == 60
    names = sorted(p.name for p in RTB_ROBOTS)
    assert len(names) == 37, names
    # Spot checks of the rule in both directions.
    assert "ridgeback.urdf.xacro" in names and "panda_arm_hand.urdf.xacro" in names
    assert "common_materials.xacro" not in names and "panda_arm.xacro" not in names


@pytest.mark.parametrize("path", [p for p in RTB_ROBOTS if p.name not in LEGACY],
                         ids=lambda p: p.name)
def test_rtb_data_robot_loads(path: Path) -> None:
    robot = load_quiet(path, packages=RTB_PACKAGES)
    assert robot.links, "a robot file must expand to at least one link"
    assert len(robot.roots) == 1
    assert not [d for d in robot.diagnostics if d.severity is urdfkit.Severity.ERROR]
    missing = [d.message for d in missing_files(robot)]
    if path.name == "vx300.urdf.xacro":  # rtb-data lacks meshes/trossen_black.png
        assert len(missing) == 1 and "trossen_black.png" in missing[0]
    else:
        assert missing == []


def test_rtb_data_loaded_count() -> None:
    loaded = [p for p in RTB_ROBOTS if p.name not in LEGACY]
    assert len(loaded) == 36


def test_rtb_data_legacy_property_fails_clearly() -> None:
    with pytest.raises(XacroError) as err:
        urdfkit.load(KUKA / "kuka_kr210" / "urdf" / "kr210l150.xacro", packages=RTB_PACKAGES)
    d = first(err)
    assert Path(d.file).name == "kr210l150_macro.xacro"
    assert d.line == 172
    assert "'deg' is not defined" in d.message


def migrated_kr210(tmp_path: Path) -> Path:
    """A copy of rtb-data's KUKA tree with kr210's <property> migrated to <xacro:property>."""
    kuka = tmp_path / "kuka_description"
    shutil.copytree(KUKA, kuka)
    macro = kuka / "kuka_kr210" / "urdf" / "kr210l150_macro.xacro"
    macro.write_text(macro.read_text().replace("<property ", "<xacro:property "))
    return kuka


# -- comparing with the .urdf files rtb-data ships next to the xacro ---------------------

def canonical(obj: Any, *, mesh_tail: bool = False) -> Any:
    """A comparable form of a model object.

    Dropped: comments (xacro keeps them, the shipped .urdf files have none) and the
    ``xmlns:xacro`` declaration the older xacro that wrote the .urdf files left behind.
    Floats are rounded to 11 significant digits: the .urdf files were written by xacro
    under Python 2, whose str(float) printed 12.  With ``mesh_tail``, package:// mesh
    names keep only their part from ``meshes/`` on (the package was renamed).
    """
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = []
        for f in dataclasses.fields(obj):
            if not f.compare or f.name in ("namespaces", "line"):
                continue
            value = getattr(obj, f.name)
            if f.name == "extras":
                value = tuple(e for e in value if e.tag != "!comment")
            if f.name == "filename" and mesh_tail and isinstance(value, str):
                value = value[value.index("meshes/"):]
            out.append((f.name, canonical(value, mesh_tail=mesh_tail)))
        return (type(obj).__name__, tuple(out))
    if isinstance(obj, tuple):
        return tuple(canonical(v, mesh_tail=mesh_tail) for v in obj)
    if isinstance(obj, float):
        return float(f"{obj:.11g}")
    if isinstance(obj, urdfkit.RawElement):
        return obj.xml
    return obj


def same_robot(a: urdfkit.Robot, b: urdfkit.Robot, *, mesh_tail: bool = False) -> None:
    for kind in ("materials", "links", "joints", "transmissions"):  # the first that differs
        ca = canonical(getattr(a, kind), mesh_tail=mesh_tail)
        assert ca == canonical(getattr(b, kind), mesh_tail=mesh_tail), kind
    assert canonical(a, mesh_tail=mesh_tail) == canonical(b, mesh_tail=mesh_tail)


@pytest.mark.parametrize(("xacro", "urdf", "mesh_tail"), [
    ("kuka_kr16/urdf/kr16_2.xacro", "kuka_kr16/urdf/kr16_2.urdf", False),
    ("kuka_kr120/urdf/kr120r2500pro.xacro", "kuka_kr120/urdf/kr120r2500pro.urdf", False),
    # The xacro's meshes were re-pointed at package://kuka_description/kuka_lbr_iiwa/...;
    # the .urdf still names package://kuka_lbr_iiwa_support/...
    ("kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.xacro", "kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf",
     True),
])
def test_rtb_data_matches_shipped_urdf(xacro: str, urdf: str, mesh_tail: bool) -> None:
    a = load_quiet(KUKA / xacro, packages=RTB_PACKAGES)
    b = load_quiet(KUKA / urdf)
    same_robot(a, b, mesh_tail=mesh_tail)


def test_rtb_data_migrated_kr210_matches_shipped_urdf(tmp_path: Path) -> None:
    kuka = migrated_kr210(tmp_path)
    packages: dict[str, str | os.PathLike[str]] = {
        f"{d.name}_support": d for d in kuka.iterdir() if d.is_dir()}
    with pytest.warns(URDFWarning, match="redefining global symbol: pi"):
        a = urdfkit.load(kuka / "kuka_kr210" / "urdf" / "kr210l150.xacro", packages=packages)
    same_robot(a, load_quiet(KUKA / "kuka_kr210" / "urdf" / "kr210l150.urdf"))


def structure(r: urdfkit.Robot) -> tuple[Any, ...]:
    """Names, joint types, the tree, axes and limits: everything but the geometry."""
    return (r.link_names, tuple((j.name, j.type, j.parent, j.child, j.axis, j.limit)
                                for j in r.joints))


@pytest.mark.parametrize(("xacro", "urdf"), [
    ("abb_irb140_description/urdf/irb140.xacro", "abb_irb140_description/urdf/irb140.urdf"),
    ("unimation_puma560_description/urdf/puma560_robot.urdf.xacro",
     "unimation_puma560_description/urdf/puma560_robot.urdf"),
])
def test_rtb_data_other_generation_urdf(xacro: str, urdf: str) -> None:
    """irb140.urdf and puma560_robot.urdf were not generated from the xacro rtb-data ships.

    irb140.urdf has other joint origins (joint_2 at 0.28 0 1.38, where the xacro says
    0.1 0 0.615) with the link meshes offset to match; puma560_robot.urdf uses other
    meshes (puma_link*.stl scaled 0.0254) and other origins.  What is comparable, the
    kinematic structure, must agree; the geometry must (still) differ, so that a fixed
    rtb-data release makes this test ask for the full comparison.
    """
    a = load_quiet(RTB_ROOT / "xacro" / xacro, packages=RTB_PACKAGES)
    b = load_quiet(RTB_ROOT / "xacro" / urdf)
    assert structure(a) == structure(b)
    assert [j.origin for j in a.joints] != [j.origin for j in b.joints]
