"""urdfkit.plot: what is drawn where, checked on the returned artists (no image comparison)."""

from __future__ import annotations

import math
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES, erd_file, load_quiet, loads_quiet
from urdfkit.cli import main
from urdfkit.errors import BadArgumentError
from urdfkit.plot import COLLISION_COLOR, DEFAULT_COLOR, parse_q, plot

S = math.sqrt(0.5)  # cos 45° = sin 45°


@pytest.fixture(scope="module")
def planar() -> urdfkit.PlotResult:
    robot = load_quiet(EXAMPLES / "planar2_visual.urdf")
    return urdfkit.plot(robot, [0.0, math.pi / 4])


def point(line: object) -> np.ndarray:
    """The single point of a marker Line3D."""
    xs, ys, zs = line.get_data_3d()  # type: ignore[attr-defined]
    assert len(xs) == 1
    return np.array([xs[0], ys[0], zs[0]])


def ends(line: object) -> np.ndarray:
    xs, ys, zs = line.get_data_3d()  # type: ignore[attr-defined]
    return np.column_stack([xs, ys, zs])


def test_end_effector_marker_at_hand_computed_position(planar: urdfkit.PlotResult) -> None:
    # q1 = 0 keeps link1 on x; q2 = 45° turns link2, 1 m long: the tool joint (end frame)
    # is at (1 + cos 45°, sin 45°, 0); q2's joint at the end of link1, (1, 0, 0).
    np.testing.assert_allclose(point(planar.joints["tool"]), [1 + S, S, 0], atol=1e-12)
    np.testing.assert_allclose(point(planar.joints["q2"]), [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(point(planar.joints["q1"]), [0, 0, 0], atol=1e-12)


def test_link_lines_join_parent_and_child_frames(planar: urdfkit.PlotResult) -> None:
    np.testing.assert_allclose(ends(planar.links["q2"]), [[0, 0, 0], [1, 0, 0]], atol=1e-12)
    np.testing.assert_allclose(ends(planar.links["tool"]), [[1, 0, 0], [1 + S, S, 0]],
                               atol=1e-12)


def test_frames_are_rotated_axes(planar: urdfkit.PlotResult) -> None:
    x, y, z = (ends(a) for a in planar.frames["link2"])
    for axis, direction in ((x, [S, S, 0]), (y, [-S, S, 0]), (z, [0, 0, 1])):
        np.testing.assert_allclose(axis[0], [1, 0, 0], atol=1e-12)
        d = axis[1] - axis[0]
        np.testing.assert_allclose(d / np.linalg.norm(d), direction, atol=1e-12)
    assert set(planar.frames) == {"base_link", "link1", "link2", "end"}


def test_box_vertex_extents(planar: urdfkit.PlotResult) -> None:
    by_link = {g.link: g for g in planar.geometry}
    box1 = by_link["link1"]
    assert box1.shape == "box" and box1.kind == "visual"
    # a 1 x 0.1 x 0.1 box centred 0.5 m along x of an unrotated link
    np.testing.assert_allclose(box1.vertices.min(axis=0), [0, -0.05, -0.05], atol=1e-12)
    np.testing.assert_allclose(box1.vertices.max(axis=0), [1, 0.05, 0.05], atol=1e-12)
    # link2's box: centre (1, 0, 0) + R(45°)(0.5, 0, 0) = (1 + 0.5 s, 0.5 s, 0); half
    # extents (0.5, 0.05) rotated by 45° reach 0.5 s + 0.05 s = 0.55 s along x and y.
    box2 = by_link["link2"].vertices
    np.testing.assert_allclose(box2.min(axis=0), [1 + 0.5 * S - 0.55 * S, 0.5 * S - 0.55 * S,
                                                  -0.05], atol=1e-12)
    np.testing.assert_allclose(box2.max(axis=0), [1 + 0.5 * S + 0.55 * S, 0.5 * S + 0.55 * S,
                                                  0.05], atol=1e-12)
    assert len(box2) == 8


def test_material_colours_by_name_and_default(planar: urdfkit.PlotResult) -> None:
    by_link = {g.link: g for g in planar.geometry}
    assert by_link["link1"].color == (1.0, 0.0, 0.0, 0.8)  # <material name="red"> at top
    assert by_link["link2"].color == (0.0, 1.0, 0.0, 0.8)
    assert by_link["end"].color == DEFAULT_COLOR  # no material
    # drawn: the shared collection holds every face (6 per box)
    coll = by_link["link1"].artist
    assert coll in planar.artists and coll is by_link["end"].artist


def test_inline_material_colour() -> None:
    res = plot(load_quiet(EXAMPLES / "materials.urdf"))
    colors = {g.index: g.color for g in res.geometry}
    assert colors == {0: (0.0, 0.0, 0.8, 1.0), 1: (1.0, 0.5, 0.0, 1.0)}


def test_cylinder_surface(planar: urdfkit.PlotResult) -> None:
    cyl = next(g for g in planar.geometry if g.link == "end")
    assert cyl.shape == "cylinder"
    v = cyl.vertices
    radial = np.linalg.norm(v[:, :2] - [1 + S, S], axis=1)
    np.testing.assert_allclose(radial, 0.05, atol=1e-12)  # radius 0.05, axis along z
    np.testing.assert_allclose([v[:, 2].min(), v[:, 2].max()], [-0.1, 0.1], atol=1e-12)


SHAPES = """<robot name="shapes" version="1.1">
  <link name="a">
    <visual><origin xyz="0 0 1"/><geometry><sphere radius="0.3"/></geometry></visual>
    <visual><origin xyz="1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.1" length="0.4"/></geometry></visual>
    <collision><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
  </link>
</robot>
"""


def test_sphere_and_capsule() -> None:
    res = plot(loads_quiet(SHAPES))
    sphere, capsule = res.geometry
    assert (sphere.shape, capsule.shape) == ("sphere", "capsule")
    np.testing.assert_allclose(np.linalg.norm(sphere.vertices - [0, 0, 1], axis=1), 0.3,
                               atol=1e-12)
    # the capsule's axis is turned from z onto x by pitch 90°: it spans x in
    # 1 +- (0.4 / 2 + 0.1), with radius 0.1 around the x axis
    v = capsule.vertices
    np.testing.assert_allclose([v[:, 0].min(), v[:, 0].max()], [0.7, 1.3], atol=1e-12)
    assert np.linalg.norm(v[:, 1:], axis=1).max() == pytest.approx(0.1, abs=1e-12)


def test_collision_geometry() -> None:
    res = plot(loads_quiet(SHAPES), geometry="collision")
    (box,) = res.geometry
    assert box.kind == "collision" and box.color == COLLISION_COLOR
    np.testing.assert_allclose(box.vertices.max(axis=0), [0.1, 0.2, 0.3], atol=1e-12)
    assert plot(loads_quiet(SHAPES), geometry="none").geometry == []


def test_equal_axis_scaling_and_view(planar: urdfkit.PlotResult) -> None:
    ax = planar.ax
    spans = [hi - lo for lo, hi in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    assert spans[0] == pytest.approx(spans[1]) == pytest.approx(spans[2])
    assert spans[0] >= 1 + S  # the arm reaches x = 1.74
    assert (ax.elev, ax.azim) == (25.0, -60.0)
    assert ax.get_title() == "planar2"


def test_draws_into_given_axes() -> None:
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot(projection="3d")
    res = plot(load_quiet(EXAMPLES / "planar2.urdf"), {"q2": math.pi / 2}, ax=ax, frames=False)
    assert res.ax is ax and res.fig is fig
    assert res.frames == {}
    np.testing.assert_allclose(point(res.joints["tool"]), [1, 1, 0], atol=1e-12)


def test_batch_q_is_refused() -> None:
    with pytest.raises(urdfkit.URDFError, match="one configuration"):
        plot(load_quiet(EXAMPLES / "planar2.urdf"), np.zeros((3, 2)))


STL = """solid tet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tet
"""

MESHES = """<robot name="m">
  <link name="a">
    <visual><origin xyz="0 0 1"/>
      <geometry><mesh filename="tet.stl" scale="2 2 2"/></geometry></visual>
    <visual><origin xyz="5 0 0"/>
      <geometry><mesh filename="missing.stl"/></geometry></visual>
  </link>
</robot>
"""


def test_meshes_through_trimesh_and_missing(tmp_path: Path) -> None:
    (tmp_path / "tet.stl").write_text(STL)
    (tmp_path / "m.urdf").write_text(MESHES)
    res = plot(load_quiet(tmp_path / "m.urdf"))
    tet, missing = res.geometry
    # the unit tetrahedron scaled by 2 and lifted by 1 m
    assert tet.shape == "mesh"
    np.testing.assert_allclose(np.unique(tet.vertices, axis=0),
                               [[0, 0, 1], [0, 0, 3], [0, 2, 1], [2, 0, 1]], atol=1e-12)
    np.testing.assert_allclose(missing.vertices, [[5, 0, 0]])
    assert len(res.skipped) == 1 and "missing.stl (not found" in res.skipped[0]


def test_meshes_without_trimesh(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "tet.stl").write_text(STL)
    (tmp_path / "m.urdf").write_text(MESHES)
    monkeypatch.setitem(sys.modules, "trimesh", None)  # import trimesh -> ImportError
    res = plot(load_quiet(tmp_path / "m.urdf"))
    assert [g.vertices.shape for g in res.geometry] == [(1, 3), (1, 3)]
    np.testing.assert_allclose(res.geometry[0].vertices, [[0, 0, 1]])
    assert "pip install trimesh pycollada" in res.skipped[0]


def test_real_ur5_collision_meshes() -> None:
    path = erd_file("ur5_robot.urdf")
    robot = load_quiet(path, packages={"example-robot-data": path.parents[3]})
    res = plot(robot, [0, -1, 1.5, -1.5, -1.5, 0], geometry="collision")
    assert res.skipped == []
    meshes = [g for g in res.geometry if g.shape == "mesh"]
    assert [g.link for g in meshes] == ["base_link", "shoulder_link", "upper_arm_link",
                                        "forearm_link", "wrist_1_link", "wrist_2_link",
                                        "wrist_3_link"]
    assert all(len(g.vertices) > 100 for g in meshes)


def test_parse_q() -> None:
    # The shared grammar (urdfkit.kinematics.configuration): commas separate values.
    assert parse_q("0, pi/4, -pi/2,2pi, 0.5*pi, pi*2, 1e-3, -π") == pytest.approx(
        [0, math.pi / 4, -math.pi / 2, 2 * math.pi, 0.5 * math.pi, 2 * math.pi, 1e-3, -math.pi])
    for bad, code in (("x", "config-syntax"), ("0 1", "config-syntax"), ("1,,2", "config-syntax"),
                      ("pi/", "config-syntax"), ("pi/0", "config-value")):
        with pytest.raises(ValueError) as info:
            parse_q(bad)
        assert isinstance(info.value, BadArgumentError) and info.value.code == code


# -- the command -------------------------------------------------------------------------

def png_size(path: Path) -> tuple[int, int]:
    """Width and height from a PNG's signature and IHDR chunk."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert data[12:16] == b"IHDR"
    w, h = struct.unpack(">II", data[16:24])
    return int(w), int(h)


def test_cli_writes_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "robot.png"
    code = main(["plot", str(EXAMPLES / "planar2_visual.urdf"), "--q", "0,pi/4", "-o",
                 str(out)])
    assert code == 0
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    w, h = png_size(out)
    assert w > 100 and h > 100
    assert out.stat().st_size > 1000


def test_cli_default_output_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["plot", str(EXAMPLES / "myfirst.urdf")]) == 0
    assert png_size(tmp_path / "myfirst.png")[0] > 0


@pytest.mark.parametrize(("args", "code", "message"), [
    (["--q", "1"], 2, "[config-count] --q '1' has 1 value, expected 2 (joint order: q1, q2"),
    (["--q", "1,x"], 2, "[config-syntax] --q value 2 (joint 'q2'), 'x': unknown name 'x'"),
    (["--q", "q1=0", "--q-name", "q1=1"], 2, "[config-duplicate] --q-name 'q1=1': joint 'q1'"),
    (["--q-name", "q9=1"], 2, "[unknown-name] --q-name 'q9=1' (joint order: q1, q2): no joint"),
])
def test_cli_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str],
                    code: int, message: str) -> None:
    out = tmp_path / "x.png"
    assert main(["plot", str(EXAMPLES / "planar2.urdf"), *args, "-o", str(out)]) == code
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not out.exists()


def test_ragged_faces_reach_matplotlib_padded_with_their_own_corners() -> None:
    # Cylinder caps have more corners than the side quads; padding them ourselves keeps
    # matplotlib from padding with uninitialized memory (which it then autoscales on).
    from urdfkit.plot import _padded

    quad = np.arange(12, dtype=float).reshape(4, 3)
    tri = np.array([[9.0, 9.0, 9.0], [1.0, 2.0, 3.0], [-1.0, -2.0, -3.0]])
    out = _padded([quad, tri])
    assert out.shape == (2, 4, 3)
    assert np.array_equal(out[0], quad)
    assert np.array_equal(out[1], np.vstack([tri, tri[-1:]]))


def test_cylinder_plot_data_limits_are_the_geometry() -> None:
    result = plot(load_quiet(EXAMPLES / "myfirst.urdf"), frames=False)
    cloud = np.vstack([g.vertices for g in result.geometry])
    lim = result.ax.xy_dataLim
    assert np.all(np.isfinite(lim.get_points()))
    assert lim.x0 >= cloud[:, 0].min() - 1e-12 and lim.x1 <= cloud[:, 0].max() + 1e-12
