"""The document model is immutable: frozen classes, caches that cannot go stale,
``dataclasses.replace`` keeping where a robot came from, pickling, unnamed robots."""

from __future__ import annotations

import dataclasses
import inspect
import pickle
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES
from urdfkit import model
from urdfkit.errors import URDFWarning
from urdfkit.resolve import missing_files

MODEL_CLASSES = sorted((obj for _, obj in inspect.getmembers(model, inspect.isclass)
                        if dataclasses.is_dataclass(obj)
                        and obj.__module__.startswith(model.__name__ + ".")
                        and obj.__name__ in model.__all__
                        and obj.__name__ not in ("ShapeSpec", "ShapeAttr")), key=lambda c: c.__name__)

# One valid instance of each class (required fields filled in).
REQUIRED: dict[str, dict[str, Any]] = {
    "Box": {"size": (1.0, 2.0, 3.0)}, "Cylinder": {"radius": 1.0, "length": 2.0},
    "Sphere": {"radius": 1.0}, "Capsule": {"radius": 1.0, "length": 2.0},
    "Mesh": {"filename": "m.stl"}, "Link": {"name": "a"},
    "Joint": {"name": "j", "type": model.JointType.FIXED}, "Mimic": {"joint": "j"},
    "TransmissionJoint": {"name": "j"}, "Actuator": {"name": "a"},
    "Transmission": {"name": "t"}, "Robot": {"name": "r"},
}

PACKAGE_ROBOT = """<robot name="r">
  <link name="base"><visual><geometry><mesh filename="package://my_pkg/meshes/base.stl"/>
  </geometry></visual></link>
  <link name="tip"/>
  <joint name="j" type="continuous"><parent link="base"/><child link="tip"/>
    <axis xyz="0 0 1"/></joint>
</robot>
"""


def _quiet_loads(text: str, **kwargs: Any) -> urdfkit.Robot:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        return urdfkit.loads(text, **kwargs)


def test_model_exports_every_class_checked() -> None:
    # The parametrized test below must really cover the model: 22 dataclasses today
    # (26 exports less RawElement, JointType and the aliases Attrib and Geometry).
    assert len(MODEL_CLASSES) == 22
    assert {c.__name__ for c in MODEL_CLASSES} >= {"Robot", "Origin", "Joint", "Link"}


@pytest.mark.parametrize("cls", MODEL_CLASSES, ids=lambda c: c.__name__)
def test_every_field_rejects_assignment(cls: type[Any]) -> None:
    obj = cls(**REQUIRED.get(cls.__name__, {}))
    names = [f.name for f in dataclasses.fields(cls)]
    assert names
    for name in names:
        before = getattr(obj, name)
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, name, before)
        with pytest.raises(dataclasses.FrozenInstanceError):
            delattr(obj, name)
        assert getattr(obj, name) == before


def test_loaded_objects_are_frozen_too() -> None:
    # The parser builds through its own constructors: their objects must be frozen as well.
    robot = urdfkit.load(EXAMPLES / "planar2.urdf")
    q2 = robot.joint("q2")
    assert type(q2) is model.Joint and type(q2.origin) is model.Origin
    with pytest.raises(dataclasses.FrozenInstanceError):
        q2.origin = model.Origin(xyz=(5.0, 0.0, 0.0))  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        q2.origin.xyz = (5.0, 0.0, 0.0)  # type: ignore[misc]
    # The cache slot is no field; Python's frozen __setattr__ refuses it with a TypeError.
    with pytest.raises((dataclasses.FrozenInstanceError, TypeError)):
        robot._cache = {}  # type: ignore[misc]
    assert q2.origin.xyz == (1.0, 0.0, 0.0)


def test_general_builders_objects_are_frozen_and_complete() -> None:
    # A second <geometry>, <mass> or <origin> sends an element past the fast builders to
    # the general ones, which make their objects through generated constructors as well.
    text = """<robot name="r">
      <link name="a">
        <inertial><mass value="2"/><mass value="3"/>
          <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
        <visual><origin xyz="1 2 3"/><origin xyz="9 9 9"/>
          <geometry><box size="1 1 1"/></geometry></visual>
        <collision><geometry><sphere radius="0.5"/></geometry><geometry/></collision>
      </link></robot>"""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)  # the duplicates are reported
        link = urdfkit.loads(text).link("a")
    assert link.inertial is not None
    inertial, visual, collision = link.inertial, link.visuals[0], link.collisions[0]
    for obj, cls in ((inertial, model.Inertial), (visual, model.Visual),
                     (collision, model.Collision), (inertial.origin, model.Origin),
                     (visual.origin, model.Origin), (collision.origin, model.Origin)):
        assert type(obj) is cls
        with pytest.raises(dataclasses.FrozenInstanceError):
            obj.line = 1  # type: ignore[misc]
    # the first of each is used (urdfdom's rule); absent origins are the identity
    assert inertial.mass == 2.0 and inertial.origin == model.Origin()
    assert visual.origin == model.Origin(xyz=(1.0, 2.0, 3.0)) and visual.origin.line == 5
    assert collision.origin == model.Origin() and collision.origin.quat_xyzw is None
    assert collision.geometry == model.Sphere(radius=0.5)
    assert len(collision.extras) == 1  # the second <geometry>, kept as written


def test_raw_element_is_immutable() -> None:
    raw = model.RawElement('<gazebo reference="a"><x>1</x></gazebo>')
    for name in ("xml", "_xml", "_el", "tag", "anything"):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(raw, name, "<other/>")
    with pytest.raises(dataclasses.FrozenInstanceError):
        del raw._xml
    assert raw.xml == '<gazebo reference="a"><x>1</x></gazebo>'
    # element() hands out a copy: changing it does not change the kept node.
    el = raw.element()
    el.set("reference", "b")
    assert raw.get("reference") == "a" and raw.attrib == {"reference": "a"}


def test_edited_robot_gets_new_fk_and_original_keeps_old() -> None:
    robot = urdfkit.load(EXAMPLES / "planar2.urdf")
    # planar2 at q = 0: q2's origin is 1 m along x of link1 and the tool 1 m further
    # along x of link2, so the end is at x = 1 + 1 = 2.
    assert np.allclose(robot.fk(link="end")[:3, 3], [2.0, 0.0, 0.0], atol=1e-15)
    q2 = dataclasses.replace(robot.joint("q2"), origin=urdfkit.Origin(xyz=(5.0, 0.0, 0.0)))
    edited = dataclasses.replace(
        robot, joints=tuple(q2 if j.name == "q2" else j for j in robot.joints))
    # Moving q2 to 5 m: the end is at x = 5 + 1 = 6 at q = 0, and at q = (0, pi/2)
    # link2 points along +y, so the end is at (5, 1, 0).
    assert np.allclose(edited.fk(link="end")[:3, 3], [6.0, 0.0, 0.0], atol=1e-15)
    assert np.allclose(edited.fk([0.0, np.pi / 2], link="end")[:3, 3], [5.0, 1.0, 0.0],
                       atol=1e-12)
    assert 'xyz="5.0 0.0 0.0"' in urdfkit.dumps(edited, style="canonical") or 'xyz="5 0 0"' in \
        urdfkit.dumps(edited, style="canonical")
    # The original, computed after the edited one, still has its own tree: the old FK,
    # (1 + cos(pi/2), sin(pi/2)) = (1, 1) at q = (0, pi/2).
    assert np.allclose(robot.fk(link="end")[:3, 3], [2.0, 0.0, 0.0], atol=1e-15)
    assert np.allclose(robot.fk([0.0, np.pi / 2], link="end")[:3, 3], [1.0, 1.0, 0.0],
                       atol=1e-12)
    assert robot.tree() is not edited.tree()
    assert robot.joint("q2").origin.xyz == (1.0, 0.0, 0.0)
    assert edited.joint("q2").origin.xyz == (5.0, 0.0, 0.0)
    assert robot != edited


def test_replace_gives_fresh_derived_data() -> None:
    # A renamed joint and a new joint order after replace: the name table and the
    # independent joints are built for the new robot, not taken from the old one.
    robot = urdfkit.load(EXAMPLES / "planar2.urdf")
    assert robot.joint_order == ("q1", "q2") and robot.has_joint("q2")
    renamed = dataclasses.replace(robot.joint("q2"), name="elbow")
    fixed = dataclasses.replace(robot.joint("q1"), type=urdfkit.JointType.FIXED)
    edited = dataclasses.replace(robot, joints=(fixed, renamed, robot.joints[2]))
    assert edited.joint_order == ("elbow",) and edited.dof == 1
    assert edited.has_joint("elbow") and not edited.has_joint("q2")
    assert edited.tree().joint_order == ("elbow",)
    assert robot.joint_order == ("q1", "q2") and robot.dof == 2


def test_tree_is_read_only() -> None:
    tree = urdfkit.load(EXAMPLES / "planar2.urdf").tree()
    for f in dataclasses.fields(tree):
        value = getattr(tree, f.name)
        if isinstance(value, np.ndarray):
            assert not value.flags.writeable, f.name
            with pytest.raises(ValueError):
                value[...] = 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        tree.dof = 3  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        tree.X_PJ = np.zeros_like(tree.X_PJ)  # type: ignore[misc]


def _package_robot(tmp_path: Path) -> tuple[Path, Path]:
    pkg = tmp_path / "elsewhere" / "my_pkg"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "meshes" / "base.stl").write_bytes(b"solid x\nendsolid x\n")
    urdf = tmp_path / "robot" / "r.urdf"
    urdf.parent.mkdir()
    urdf.write_text(PACKAGE_ROBOT, encoding="utf-8")
    return urdf, pkg


def test_replace_keeps_packages_source_and_display(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    urdf, pkg = _package_robot(tmp_path)
    robot = urdfkit.load(urdf, packages={"my_pkg": pkg})
    uri = "package://my_pkg/meshes/base.stl"
    want = pkg / "meshes" / "base.stl"
    assert robot.resolve(uri) == want
    assert robot.source == str(urdf)
    assert robot.package_map == {"my_pkg": str(pkg)}
    edited = dataclasses.replace(robot, name="renamed")
    assert edited.resolve(uri) == want  # the package map came along
    assert missing_files(edited) == []
    assert edited.source == robot.source and edited.packages == robot.packages
    # Without the map the package is nowhere to be found (no ROS paths, no package.xml).
    bare = urdfkit.loads(urdf.read_text(encoding="utf-8"))
    assert [d.code for d in missing_files(bare)] == ["unresolved-path"]
    # The display name survives too, and is what missing-file diagnostics name.
    shown = dataclasses.replace(bare, display_source="r.urdf.xacro (expanded)")
    again = dataclasses.replace(shown, version="1.0")
    assert again.display_source == "r.urdf.xacro (expanded)"
    assert [d.file for d in missing_files(again)] == ["r.urdf.xacro (expanded)"]
    # == ignores where a robot came from.
    assert robot == bare == shown
    assert dataclasses.replace(robot, packages=(), source=None, display_source=None,
                               diagnostics=()) == robot
    assert dataclasses.replace(robot, name="other") != robot


def test_xacro_display_source_survives_replace(tmp_path: Path) -> None:
    path = tmp_path / "r.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<xacro:property name="m" value="missing.stl"/>'
                    '<link name="a"><visual><geometry><mesh filename="${m}"/></geometry>'
                    '</visual></link></robot>', encoding="utf-8")
    robot = urdfkit.load(path)
    assert robot.source == str(path)
    shown = robot.display_source
    assert shown is not None and shown != robot.source
    edited = dataclasses.replace(robot, name="x")
    assert edited.display_source == shown
    assert [d.file for d in missing_files(edited)] == [shown]


def test_packages_given_as_mapping_become_pairs(tmp_path: Path) -> None:
    robot = model.Robot(name="r", packages={"b": tmp_path, "a": "/x"})  # type: ignore[arg-type]
    assert robot.packages == (("b", str(tmp_path)), ("a", "/x"))
    assert robot.package_map == {"b": str(tmp_path), "a": "/x"}


def test_pickle_round_trip_is_equal_and_small() -> None:
    text = """<robot name="r" xmlns:v="http://example.com/vendor">
  <!-- a comment at the top -->
  <link name="a"><v:tag k="1">text<v:inner/></v:tag></link>
  <link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <!-- inside the joint --><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <gazebo reference="a"><mu1>0.2</mu1></gazebo>
  <?vendor-pi data?>
</robot>
"""
    robot = urdfkit.loads(text, source="r.urdf")
    empty = pickle.dumps(robot)
    assert robot.joint_order == ("j",)
    robot.fk([0.3])  # fills the cache: tables and the compiled tree
    data = pickle.dumps(robot)
    assert len(data) == len(empty)  # the cache is not pickled
    assert b"KinematicTree" not in data
    back = pickle.loads(data)
    assert back == robot
    assert back.source == "r.urdf" and back.diagnostics == robot.diagnostics
    # comments, PI and vendor tags kept
    assert urdfkit.dumps(back, style="canonical") == urdfkit.dumps(robot, style="canonical")
    kept = [x.tag for x in back.extras]
    assert kept == ["!comment", "gazebo", "!pi"]
    assert back.link("a").extras[0].tag == "{http://example.com/vendor}tag"
    assert np.allclose(back.fk([0.3], link="b"), robot.fk([0.3], link="b"))
    # The unpickled robot builds its own derived data.
    assert back.tree() is not robot.tree()


def test_raw_element_pickles_as_its_xml() -> None:
    robot = urdfkit.loads('<robot name="r"><link name="a"/><!-- c --><gazebo a="1"/></robot>')
    for raw in robot.extras:
        back = pickle.loads(pickle.dumps(raw))
        assert back == raw and back.xml == raw.xml and back.tag == raw.tag
        assert back.line is None  # the line belongs to the file, not to the node


def test_unnamed_robot_round_trip() -> None:
    robot = _quiet_loads('<robot><link name="a"/></robot>')
    assert robot.name is None
    assert "unnamed-robot" in [d.code for d in robot.diagnostics]
    out = urdfkit.dumps(robot, style="canonical")
    assert "name=" not in out.split("<robot", 1)[1].split(">", 1)[0]
    again = _quiet_loads(out)
    assert again.name is None and again == robot
    assert "unnamed-robot" in [d.code for d in again.diagnostics]
    # What shows the name copes with None.
    assert "unnamed" in repr(robot) or "name=None" in repr(robot)
    assert robot.tree().name is None


def test_unnamed_robot_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from urdfkit.cli import main

    path = tmp_path / "u.urdf"
    path.write_text('<robot><link name="a"/><link name="b"/><joint name="j" '
                    'type="continuous"><parent link="a"/><child link="b"/></joint></robot>',
                    encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        assert main(["info", str(path)]) == 0
        assert "an unnamed robot" in capsys.readouterr().out
        assert main(["tree", str(path)]) == 0
        out = capsys.readouterr().out
        assert "robot name is: \n" in out and "child(0):  b  [j: continuous]" in out
        assert main(["tree", str(path), "--dot"]) == 0
        assert capsys.readouterr().out.startswith('digraph "" {')
