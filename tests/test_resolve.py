"""Mesh and texture path resolution without ROS."""

from __future__ import annotations

from pathlib import Path

import pytest

import urdfkit
from conftest import erd_file, erd_urdfs, load_quiet
from urdfkit.errors import ResolveError
from urdfkit.resolve import PackageResolver, missing_files, resolve_uri


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """ws/src/my_robot (package.xml 'my_robot') with meshes and a urdf folder."""
    pkg = tmp_path / "ws" / "src" / "my_robot"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "urdf").mkdir()
    (pkg / "package.xml").write_text("<package><name>my_robot</name></package>")
    (pkg / "meshes" / "base.stl").write_bytes(b"solid x\nendsolid x\n")
    (pkg / "meshes" / "with space.stl").write_bytes(b"")
    return pkg


def test_explicit_mapping_wins(tree: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    other = tmp_path / "elsewhere" / "my_robot"
    (other / "meshes").mkdir(parents=True)
    (other / "meshes" / "base.stl").write_bytes(b"")
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tree.parent))
    r = PackageResolver(packages={"my_robot": other})
    assert resolve_uri("package://my_robot/meshes/base.stl", resolver=r) == \
        other / "meshes" / "base.stl"


def test_ros_package_path(tree: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tree.parent))
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    assert resolve_uri("package://my_robot/meshes/base.stl") == tree / "meshes" / "base.stl"


def test_ament_prefix_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    share = tmp_path / "install" / "share" / "arm_description" / "meshes"
    share.mkdir(parents=True)
    (share / "a.dae").write_bytes(b"")
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path / "install"))
    assert resolve_uri("package://arm_description/meshes/a.dae") == share / "a.dae"


def test_walk_up_to_package_xml(tree: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    got = resolve_uri("package://my_robot/meshes/base.stl", base_dir=tree / "urdf")
    assert got == tree / "meshes" / "base.stl"


def test_three_slashes_percent_and_backslashes(tree: Path) -> None:
    r = PackageResolver(packages={"my_robot": tree})
    assert resolve_uri("package:///my_robot/meshes/base.stl", resolver=r).name == "base.stl"
    assert resolve_uri("package://my_robot/meshes/with%20space.stl", resolver=r).name == \
        "with space.stl"
    assert resolve_uri("package://my_robot\\meshes\\base.stl", resolver=r).name == "base.stl"
    assert resolve_uri("..\\meshes\\base.stl", base_dir=tree / "urdf").resolve() == \
        (tree / "meshes" / "base.stl").resolve()


def test_file_uri_absolute_and_relative(tree: Path) -> None:
    target = tree / "meshes" / "base.stl"
    assert resolve_uri(f"file://{target}") == target
    assert resolve_uri(str(target)) == target
    assert resolve_uri("../meshes/base.stl", base_dir=tree / "urdf").resolve() == target.resolve()


def test_errors_list_where_they_looked(tree: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    with pytest.raises(ResolveError) as info:
        resolve_uri("package://my_robot/meshes/missing.stl", base_dir=tree / "urdf")
    assert str(tree / "meshes" / "missing.stl") in info.value.tried
    assert isinstance(info.value, urdfkit.URDFError)
    for uri in ("http://example.com/a.stl", "model://arm/meshes/a.stl"):
        with pytest.raises(ResolveError, match="not resolved"):
            resolve_uri(uri)
    with pytest.raises(ResolveError, match="expected package://<package>/<path>"):
        resolve_uri("package://only")


def test_robot_resolve_and_missing_files(tree: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    urdf = tree / "urdf" / "r.urdf"
    urdf.write_text(
        '<robot name="r"><link name="a"><visual><geometry>'
        '<mesh filename="package://my_robot/meshes/base.stl"/></geometry></visual>'
        '<visual><geometry><mesh filename="package://my_robot/meshes/gone.stl"/></geometry>'
        '</visual><collision><geometry><mesh filename="../meshes/nope.stl"/></geometry>'
        "</collision></link></robot>")
    robot = urdfkit.load(urdf)
    assert robot.resolve("package://my_robot/meshes/base.stl") == tree / "meshes" / "base.stl"
    missing = missing_files(robot)
    assert [d.code for d in missing] == ["unresolved-path", "unresolved-path"]
    assert [d.line for d in missing] == [1, 1]
    assert "gone.stl" in missing[0].message and "nope.stl" in missing[1].message
    # The loader never touched the filesystem for meshes: a missing mesh is not a load error.
    assert robot.diagnostics == ()


def test_example_robot_data_meshes_resolve_without_configuration(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    # The files say package://example-robot-data/...; walking up from each URDF finds the
    # installed example-robot-data folder.  romeo_laas_small.urdf names absolute
    # /usr/Romeo/... paths of a vendor SDK that is not installed: those are really missing.
    unresolved = {}
    for path in erd_urdfs():
        found = missing_files(load_quiet(path))
        if found:
            unresolved[path.name] = len(found)
    assert set(unresolved) == {"romeo_laas_small.urdf"}
    panda = load_quiet(erd_file("panda.urdf"))
    mesh = panda.link("panda_link0").visuals[0].geometry
    assert isinstance(mesh, urdfkit.Mesh)
    assert panda.resolve(mesh.filename).is_file()
