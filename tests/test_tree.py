"""The kinematic tree: topology queries, configuration layout, topology errors, CLI."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES, erd_file, erd_urdfs, load_quiet, loads_quiet
from urdfkit.cli import main
from urdfkit.tree import KinematicTree, plane_basis

# base -> a -> b (fixed) ; base -> c -> d  (document order: a, c, b, d)
BRANCHY = """<robot name="branchy">
  <link name="base"/><link name="a"/><link name="c"/><link name="b"/><link name="d"/>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jc" type="prismatic"><parent link="base"/><child link="c"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="jb" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="jd" type="continuous"><parent link="c"/><child link="d"/></joint>
</robot>
"""


def robot_text(links: str, joints: str, name: str = "r") -> str:
    return f'<robot name="{name}">{links}{joints}</robot>'


def link(n: str) -> str:
    return f'<link name="{n}"/>'


def joint(n: str, p: str, c: str, t: str = "continuous", extra: str = "") -> str:
    return (f'<joint name="{n}" type="{t}"><parent link="{p}"/><child link="{c}"/>'
            f"{extra}</joint>")


def test_topology_queries() -> None:
    tree = loads_quiet(BRANCHY).tree()
    assert tree.root == "base"
    assert tree.link_names == ("base", "a", "c", "b", "d")
    assert tree.joint_order == ("ja", "jc", "jd") and tree.dof == 3
    assert tree.parent_joint("base") is None and tree.parent_joint("b") == "jb"
    assert tree.parent_link("d") == "c" and tree.parent_link("base") is None
    assert tree.child_joints("base") == ("ja", "jc")
    assert tree.child_links("a") == ("b",)
    assert tree.leaves == ("b", "d")
    assert tree.chain("base", "b") == ("ja", "jb")
    assert tree.chain("c", "d") == ("jd",)
    assert tree.chain("a", "a") == ()
    assert tree.subtree("c") == ("c", "d")
    assert tree.subtree("base") == ("base", "a", "b", "c", "d")
    assert tree.ancestors("d") == ("base", "c")
    order = tree.topological_order
    for name in tree.link_names:
        p = tree.parent_link(name)
        if p is not None:
            assert order.index(p) < order.index(name)
    assert tree.link_index("d") == 4
    assert tree.q_slice("jd") == slice(2, 3)


def test_chain_rejects_non_descendant() -> None:
    tree = loads_quiet(BRANCHY).tree()
    with pytest.raises(urdfkit.URDFError, match="'b' is not a descendant of link 'c'"):
        tree.chain("c", "b")


def test_unknown_names_suggest() -> None:
    tree = loads_quiet(BRANCHY).tree()
    with pytest.raises(urdfkit.UnknownNameError, match="did you mean 'base'"):
        tree.link_index("bsae")
    with pytest.raises(KeyError):
        tree.parent_joint("nope")
    with pytest.raises(urdfkit.URDFError, match="is fixed"):
        tree.q_slice("jb")


def test_arrays_are_read_only() -> None:
    tree = loads_quiet(BRANCHY).tree()
    for arr in (tree.X_PJ, tree.axis, tree.parent, tree.q_index, tree.lower, tree.mimic_mult):
        assert isinstance(arr, np.ndarray)
        with pytest.raises(ValueError):
            arr[...] = 0


def test_limits_and_spec_defaults() -> None:
    tree = loads_quiet(BRANCHY).tree()
    assert list(tree.lower) == [-1.0, 0.0, -np.inf]
    assert list(tree.upper) == [1.0, 0.5, np.inf]
    # No <axis>: the spec default (1, 0, 0).
    assert tree.axis[tree.joint_index("ja")].tolist() == [1.0, 0.0, 0.0]
    assert tree.axis[tree.joint_index("jb")].tolist() == [0.0, 0.0, 0.0]  # fixed


def test_robot_tree_is_cached_and_wrapped() -> None:
    robot = loads_quiet(BRANCHY)
    assert robot.tree() is robot.tree()
    assert isinstance(robot.tree(), KinematicTree)
    assert robot.fk(None, link="d").shape == (4, 4)


@pytest.mark.parametrize("path", [p for p in erd_urdfs() if p.name != "ur3.urdf"],
                         ids=lambda p: p.name)
def test_joint_order_matches_robot(path: Path) -> None:
    robot = load_quiet(path)
    tree = robot.tree()
    assert tree.joint_order == robot.joint_order
    assert tree.dof == robot.dof
    assert tree.root == robot.root
    assert set(tree.leaves) == set(robot.leaves)


def test_non_unit_and_noisy_axes_are_normalized() -> None:
    text = robot_text(link("a") + link("b") + link("c"),
                      joint("j1", "a", "b", extra='<axis xyz="0 0 2"/>')
                      + joint("j2", "b", "c", extra='<axis xyz="-2.22e-16 -0.9999999999999998 0"/>'))
    with pytest.warns(urdfkit.URDFWarning, match="non-unit-axis"):
        robot = urdfkit.loads(text)
    tree = robot.tree()
    assert tree.axis[0].tolist() == [0.0, 0.0, 1.0]
    assert abs(np.linalg.norm(tree.axis[1]) - 1.0) < 1e-16


def test_plane_basis_is_right_handed() -> None:
    assert np.array_equal(plane_basis(np.array([0.0, 0.0, 1.0])), np.eye(3))
    # +x: e1 = y, e2 = z; +y: e1 = z, e2 = x (cyclic), written out by hand.
    assert np.array_equal(plane_basis(np.array([1.0, 0.0, 0.0])),
                          np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]], dtype=float))
    assert np.array_equal(plane_basis(np.array([0.0, 1.0, 0.0])),
                          np.array([[0, 1, 0], [0, 0, 1], [1, 0, 0]], dtype=float))
    rng = np.random.default_rng(0)
    for _ in range(20):
        n = rng.standard_normal(3)
        n /= np.linalg.norm(n)
        B = plane_basis(n)
        assert np.allclose(B.T @ B, np.eye(3), atol=1e-15)
        assert np.isclose(np.linalg.det(B), 1.0)
        assert np.array_equal(B[:, 2], n)


# -- topology errors -------------------------------------------------------------------

def test_multiple_roots_named() -> None:
    text = robot_text(link("a") + link("b") + link("c") + link("d"), joint("j", "a", "b"))
    robot = loads_quiet(text)
    with pytest.raises(urdfkit.URDFError) as info:
        KinematicTree.from_robot(robot)
    msg = str(info.value)
    assert "multiple-roots" in msg and all(f"'{n}'" in msg for n in "acd")
    assert info.value.diagnostics[0].code == "multiple-roots"


def test_unknown_link_located() -> None:
    text = '<robot name="r">\n<link name="a"/>\n<joint name="j" type="fixed">\n' \
           '<parent link="a"/><child link="zz"/></joint>\n</robot>'
    robot = loads_quiet(text)
    with pytest.raises(urdfkit.URDFError) as info:
        robot.tree()
    d = next(d for d in info.value.diagnostics if d.code == "unknown-link")
    assert d.line == 3 and "'zz'" in d.message and "'j'" in d.message


def test_no_root_cycle() -> None:
    text = robot_text(link("a") + link("b"), joint("j1", "a", "b") + joint("j2", "b", "a"))
    with pytest.raises(urdfkit.URDFError, match="no-root"):
        loads_quiet(text).tree()


def test_detached_cycle_is_an_error() -> None:
    text = robot_text(link("r") + link("a") + link("b"),
                      joint("j1", "a", "b") + joint("j2", "b", "a"))
    with pytest.raises(urdfkit.URDFError, match="not connected to the root link 'r'"):
        loads_quiet(text).tree()


def test_two_parents_warning_and_strict() -> None:
    text = robot_text(link("a") + link("b") + link("c"),
                      joint("j1", "a", "b") + joint("j2", "a", "c") + joint("j3", "b", "c"))
    robot = loads_quiet(text)
    tree = robot.tree()
    # urdfdom keeps the last parent joint by name: j3 (b -> c).
    assert tree.parent_joint("c") == "j3"
    assert not tree.in_tree[tree.joint_index("j2")]
    assert tree.joint_order == ("j1", "j2", "j3")  # j2 still takes its value
    with pytest.raises(urdfkit.URDFError, match="two-parents"):
        robot.tree(strict=True)


def test_mimic_missing_moves_on_its_own_or_strict_error() -> None:
    text = robot_text(link("a") + link("b"),
                      joint("j", "a", "b", extra='<mimic joint="ghost"/>'))
    robot = loads_quiet(text)
    tree = robot.tree()
    assert tree.joint_order == ("j",)
    with pytest.raises(urdfkit.URDFError, match=r"mimic-missing.*'ghost'"):
        robot.tree(strict=True)


def test_mimic_cycle_breaks_at_first_joint() -> None:
    text = robot_text(link("a") + link("b") + link("c"),
                      joint("j1", "a", "b", extra='<mimic joint="j2" multiplier="2"/>')
                      + joint("j2", "b", "c", extra='<mimic joint="j1" multiplier="3"/>'))
    tree = loads_quiet(text).tree()
    assert tree.joint_order == ("j1",)
    j2 = tree.joint_index("j2")
    assert tree.mimic_src[j2] == 0 and tree.mimic_mult[j2] == 3.0


def test_mimic_chain_folds() -> None:
    # j3 = 2 * j2 + 1, j2 = -1 * j1 + 0.5  =>  j3 = -2 * j1 + 2
    text = robot_text(link("a") + link("b") + link("c") + link("d"),
                      joint("j1", "a", "b")
                      + joint("j2", "b", "c", extra='<mimic joint="j1" multiplier="-1" offset="0.5"/>')
                      + joint("j3", "c", "d", extra='<mimic joint="j2" multiplier="2" offset="1"/>'))
    tree = loads_quiet(text).tree()
    j3 = tree.joint_index("j3")
    assert tree.mimic_src[j3] == 0
    assert tree.mimic_mult[j3] == -2.0 and tree.mimic_off[j3] == 2.0


def test_mimic_of_planar_is_rejected() -> None:
    text = robot_text(link("a") + link("b") + link("c"),
                      joint("p", "a", "b", t="planar")
                      + joint("j", "b", "c", extra='<mimic joint="p"/>'))
    with pytest.raises(urdfkit.URDFError, match="'p' is a planar joint"):
        loads_quiet(text).tree()


def test_zero_dof_and_single_link() -> None:
    single = loads_quiet(robot_text(link("only"), ""))
    tree = single.tree()
    assert tree.dof == 0 and tree.root == "only" and tree.leaves == ("only",)
    fixed = loads_quiet(robot_text(link("a") + link("b"),
                                   joint("f", "a", "b", t="fixed", extra='<origin xyz="1 2 3"/>')))
    assert fixed.tree().dof == 0 and fixed.tree().joint_order == ()


def test_deep_chain_without_recursion() -> None:
    n = 10_000
    links = "".join(link(f"l{i}") for i in range(n))
    joints = "".join(joint(f"j{i}", f"l{i}", f"l{i + 1}", extra='<origin xyz="0.001 0 0"/>'
                           '<axis xyz="0 0 1"/>') for i in range(n - 1))
    tree = loads_quiet(robot_text(links, joints)).tree()
    assert tree.dof == n - 1
    assert len(tree.chain("l0", f"l{n - 1}")) == n - 1
    assert tree.subtree("l9990")[-1] == f"l{n - 1}"


# -- CLI -------------------------------------------------------------------------------

def test_cli_tree_text(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tree", str(EXAMPLES / "planar2.urdf")]) == 0
    out = capsys.readouterr().out
    assert "root Link: base_link has 1 child(ren)" in out
    lines = out.splitlines()
    i1 = next(i for i, s in enumerate(lines) if "link1" in s)
    i2 = next(i for i, s in enumerate(lines) if "link2" in s)
    ie = next(i for i, s in enumerate(lines) if " end " in s)
    indent = [len(lines[i]) - len(lines[i].lstrip()) for i in (i1, i2, ie)]
    assert i1 < i2 < ie and indent[0] < indent[1] < indent[2]


def test_cli_tree_dot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out_file = tmp_path / "planar2.gv"
    assert main(["tree", str(EXAMPLES / "planar2.urdf"), "--dot", "-o", str(out_file)]) == 0
    text = out_file.read_text()
    assert text.startswith('digraph "planar2"')
    assert re.search(r'"link1" -> "link2" \[label="q2\\ncontinuous\\nxyz: 1 0 0', text)
    assert main(["tree", str(erd_file("panda.urdf")), "--dot"]) == 0
    assert capsys.readouterr().out.count("->") == 12


def test_cli_tree_invalid(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "two_roots.urdf"
    bad.write_text(robot_text(link("a") + link("b"), ""))
    assert main(["tree", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "two_roots.urdf" in err and "multiple-roots" in err and "Traceback" not in err
