"""The resolver is confined: a ``package://`` path never leaves its package's folder, the
walk up never invents a package, and a name no file system holds is a located
diagnostic, never an ``OSError``.

(That ordinary packages and the real example-robot-data meshes still resolve is
tests/test_resolve.py, which runs unchanged.)
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import urdfkit
from conftest import load_quiet
from urdfkit.errors import BAD_PATH, PATH_ESCAPE, UNRESOLVED_PATH, ResolveError
from urdfkit.resolve import PackageResolver, find_package, missing_files, resolve_uri


@pytest.fixture(autouse=True)
def _no_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)


@pytest.fixture
def pkg(tmp_path: Path) -> Path:
    """tmp/ws/pkg (package.xml 'pkg', meshes/m.stl) and a secret file outside it."""
    root = tmp_path / "ws" / "pkg"
    (root / "meshes").mkdir(parents=True)
    (root / "package.xml").write_text("<package><name>pkg</name></package>")
    (root / "meshes" / "m.stl").write_bytes(b"solid\n")
    (tmp_path / "secret.txt").write_text("outside")
    return root


def _code(uri: str, **kwargs: object) -> str | None:
    with pytest.raises(ResolveError) as info:
        resolve_uri(uri, **kwargs)  # type: ignore[arg-type]
    return info.value.code


@pytest.mark.parametrize("rest", [
    "../../secret.txt",                    # plain ..
    "meshes/../../../secret.txt",          # .. after a real folder
    "%2e%2e/%2e%2e/secret.txt",            # percent-encoded ..
    "%2E%2E%2F%2E%2E%2Fsecret.txt",        # encoded slashes too
    "..\\..\\secret.txt",                  # Windows separators
])
def test_dot_dot_escapes_even_with_an_explicit_mapping(pkg: Path, rest: str) -> None:
    assert (pkg.parent.parent / "secret.txt").is_file()  # the file is there to be found
    r = PackageResolver(packages={"pkg": pkg})
    assert _code(f"package://pkg/{rest}", resolver=r) == PATH_ESCAPE


def test_absolute_rest_escapes(pkg: Path) -> None:
    r = PackageResolver(packages={"pkg": pkg})
    secret = pkg.parent.parent / "secret.txt"
    assert _code(f"package://pkg/{secret}", resolver=r) == PATH_ESCAPE  # pkg//abs
    assert _code("package://pkg//etc/passwd", resolver=r) == PATH_ESCAPE


def test_symlink_out_of_the_package_escapes(pkg: Path) -> None:
    (pkg / "meshes" / "out.stl").symlink_to(pkg.parent.parent / "secret.txt")
    (pkg / "meshes" / "alias.stl").symlink_to(pkg / "meshes" / "m.stl")
    r = PackageResolver(packages={"pkg": pkg})
    assert _code("package://pkg/meshes/out.stl", resolver=r) == PATH_ESCAPE
    # A symlink that stays inside, and .. that stays inside, are fine.
    assert resolve_uri("package://pkg/meshes/alias.stl", resolver=r) == \
        pkg / "meshes" / "alias.stl"
    assert resolve_uri("package://pkg/meshes/../meshes/m.stl", resolver=r).resolve() == \
        (pkg / "meshes" / "m.stl").resolve()


def test_percent_decoding_happens_once(pkg: Path) -> None:
    """%252e%252e decodes to the literal name '%2e%2e', a folder inside the package."""
    odd = pkg / "%2e%2e"
    odd.mkdir()
    (odd / "x.stl").write_bytes(b"")
    r = PackageResolver(packages={"pkg": pkg})
    assert resolve_uri("package://pkg/%252e%252e/x.stl", resolver=r) == odd / "x.stl"


def test_walk_up_does_not_invent_packages(tmp_path: Path) -> None:
    """From tmp/a/b/r.urdf, a folder tmp/a/etc (no package.xml) is not package 'etc',
    nor is the real /etc."""
    (tmp_path / "a" / "b").mkdir(parents=True)
    (tmp_path / "a" / "etc").mkdir()
    (tmp_path / "a" / "etc" / "secret").write_text("x")
    start = tmp_path / "a" / "b"
    assert _code("package://etc/secret", base_dir=start) == UNRESOLVED_PATH
    assert Path("/etc/passwd").exists()
    assert _code("package://etc/passwd", base_dir=start) == UNRESOLVED_PATH
    assert find_package("etc", search_from=start) is None
    # With a package.xml naming it, the same folder is the package.
    (tmp_path / "a" / "etc" / "package.xml").write_text("<package><name>etc</name></package>")
    assert resolve_uri("package://etc/secret", base_dir=start) == \
        (tmp_path / "a" / "etc" / "secret").resolve()
    # A package.xml naming another package does not make it one.
    (tmp_path / "a" / "etc" / "package.xml").write_text("<package><name>x</name></package>")
    assert _code("package://etc/secret", base_dir=start) == UNRESOLVED_PATH


def test_walk_up_accepts_an_ancestor_named_for_the_package(tmp_path: Path) -> None:
    """tmp/my_pkg/urdf/r.urdf: my_pkg is the package, package.xml or not."""
    (tmp_path / "my_pkg" / "urdf").mkdir(parents=True)
    (tmp_path / "my_pkg" / "meshes").mkdir()
    (tmp_path / "my_pkg" / "meshes" / "m.stl").write_bytes(b"")
    got = resolve_uri("package://my_pkg/meshes/m.stl", base_dir=tmp_path / "my_pkg" / "urdf")
    assert got == (tmp_path / "my_pkg" / "meshes" / "m.stl").resolve()


def test_package_xml_that_is_a_pipe_is_not_read(tmp_path: Path) -> None:
    """A named pipe called package.xml beside the walk would block a read forever."""
    (tmp_path / "b").mkdir()
    (tmp_path / "p").mkdir()
    os.mkfifo(tmp_path / "p" / "package.xml")
    assert find_package("p", search_from=tmp_path / "b") is None


@pytest.mark.parametrize("uri", [
    "package://pkg/" + "a" * 300 + ".stl",
    "a" * 300 + ".stl",
    "file:///tmp/" + "b" * 256,
    "package://pkg/meshes/m%00.stl",
    "meshes/m\x00.stl",
    "package://../secret.txt",
    "package://" + "p" * 300 + "/m.stl",
])
def test_impossible_names_are_bad_path_not_oserror(pkg: Path, uri: str) -> None:
    r = PackageResolver(packages={"pkg": pkg}, search_from=pkg / "meshes")
    assert _code(uri, resolver=r, base_dir=pkg) == BAD_PATH


def test_escapes_are_located_diagnostics_and_check_meshes_fails(
        pkg: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf = pkg / "urdf" / "r.urdf"
    urdf.parent.mkdir()
    long = "a" * 300
    urdf.write_text(
        '<robot name="r">\n'
        '  <link name="base">\n'
        '    <visual><geometry><mesh filename="package://pkg/meshes/m.stl"/></geometry>'
        '</visual>\n'
        '    <visual><geometry><mesh filename="package://pkg/../../secret.txt"/>'
        '</geometry></visual>\n'
        f'    <visual><geometry><mesh filename="package://pkg/{long}.stl"/></geometry>'
        '</visual>\n'
        '    <collision><geometry><mesh filename="package://etc/passwd"/></geometry>'
        '</collision>\n'
        '  </link>\n'
        '</robot>\n')
    robot = load_quiet(urdf)
    found = missing_files(robot)
    assert [(d.code, d.line) for d in found] == [(PATH_ESCAPE, 4), (BAD_PATH, 5),
                                                 (UNRESOLVED_PATH, 6)]
    assert all(d.file == str(urdf) and d.path.startswith("/robot/link[@name='base']")
               for d in found)
    assert "secret.txt" in found[0].message and "outside package 'pkg'" in found[0].message
    from urdfkit.cli import main

    capsys.readouterr()
    assert main(["check", "--meshes", str(urdf)]) == 1
    err = capsys.readouterr().err
    assert f"[{PATH_ESCAPE}]" in err and f"[{BAD_PATH}]" in err
    assert robot.resolve("package://pkg/meshes/m.stl") == pkg / "meshes" / "m.stl"
    assert isinstance(robot, urdfkit.Robot)
