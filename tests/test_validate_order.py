"""The whole-document checks find the same problems whatever order a file lists its
joints in: they test whole sets first and walk element by element only when that
test finds something, so these files are built to pass the quick tests where they can
and still hold a problem (a cycle away from the root, a second root, an undefined
material, a transmission or gazebo block naming nothing)."""

from __future__ import annotations

import dataclasses

import pytest

from conftest import erd_file, load_quiet, loads_quiet
from urdfkit.parse.validate import validate_robot


def _chain(n: int, reverse: bool, extra: str = "") -> str:
    """Links l0..l{n-1} joined l0 -> l1 -> ... by joints j1..j{n-1}, listed from the
    tip up when ``reverse`` (each joint before its parent's joint)."""
    links = "".join(f'<link name="l{i}"/>' for i in range(n))
    joints = [f'<joint name="j{i}" type="fixed"><parent link="l{i - 1}"/>'
              f'<child link="l{i}"/></joint>' for i in range(1, n)]
    if reverse:
        joints.reverse()
    return f'<robot name="r">{links}{"".join(joints)}{extra}</robot>'


def _codes(text: str) -> list[str]:
    return [d.code for d in loads_quiet(text).diagnostics]


@pytest.mark.parametrize("reverse", [False, True])
@pytest.mark.parametrize("n", [2, 5, 40])
def test_a_chain_in_any_order_is_a_tree(n: int, reverse: bool) -> None:
    # A chain of n links has one root and no cycle, listed from the root down or (more
    # than the quick test's three passes need, for n = 40) from the tip up.
    assert _codes(_chain(n, reverse)) == []


@pytest.mark.parametrize("n", [2, 20])  # (a small robot is walked; a large one tested first)
@pytest.mark.parametrize("reverse", [False, True])
def test_a_cycle_away_from_the_root_is_found(reverse: bool, n: int) -> None:
    # l0 -> l1 is the tree; a and b are each other's parent: every joint names two
    # defined, different links and no link has two parents, yet a and b never reach
    # the root.  Walking up from a: a -> b -> a, reported once, as the walk sees it.
    cycle = ('<link name="a"/><link name="b"/>'
             '<joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>'
             '<joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>')
    robot = loads_quiet(_chain(n, reverse, cycle))
    diags = [d for d in robot.diagnostics if d.code == "cycle"]
    assert len(diags) == 1
    assert "'b' -> 'a' -> 'b' form a cycle" in diags[0].message


@pytest.mark.parametrize("n", [3, 20])
def test_a_link_below_a_cycle_is_no_second_cycle(n: int) -> None:
    # c hangs from the cycle a <-> b: it never reaches a root, but the cycle is the
    # only problem (one diagnostic, not two).
    cycle = ('<link name="a"/><link name="b"/><link name="c"/>'
             '<joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>'
             '<joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>'
             '<joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>')
    assert _codes(_chain(n, True, cycle)) == ["cycle"]


@pytest.mark.parametrize("n", [3, 20])
def test_a_second_root_is_reported_with_clean_joints(n: int) -> None:
    # Every joint is clean, but link "x" hangs from nothing: two roots, l0 and x.
    codes = _codes(_chain(n, False, '<link name="x"/>'))
    assert codes == ["multiple-roots"]


@pytest.mark.parametrize("n", [2, 20])
def test_material_transmission_and_gazebo_names_are_checked(n: int) -> None:
    extra = ('<material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>'
             '<link name="v"><visual><geometry><box size="1 1 1"/></geometry>'
             '<material name="blue"/></visual></link>'
             '<joint name="jv" type="fixed"><parent link="l0"/><child link="v"/></joint>'
             '<transmission name="t"><joint name="nowhere"/></transmission>'
             '<gazebo reference="l1"/><gazebo reference="jv"/><gazebo reference="ghost"/>')
    # blue is neither defined nor inline; the transmission drives a joint that does not
    # exist; one gazebo block of three names nothing (l1 is a link, jv a joint).
    assert sorted(_codes(_chain(n, False, extra))) == [
        "gazebo-reference", "material-undefined", "transmission-joint"]


def test_duplicate_joint_names_keep_the_first_for_mimic() -> None:
    # Two joints called "m": the first is fixed, so a mimic of "m" mimics a fixed
    # joint, which urdfdom's rule (the first of a name) makes the one that counts.
    text = ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
            '<link name="d"/>'
            '<joint name="m" type="fixed"><parent link="a"/><child link="b"/></joint>'
            '<joint name="m" type="continuous"><parent link="b"/><child link="c"/>'
            '<axis xyz="0 0 1"/></joint>'
            '<joint name="f" type="continuous"><parent link="c"/><child link="d"/>'
            '<axis xyz="0 0 1"/><mimic joint="m"/></joint></robot>')
    # (the parser refuses a duplicate name, so the robot is edited after loading)
    built = loads_quiet(text.replace('name="m" type="continuous"', 'name="m2" type="continuous"'))
    joints = tuple(dataclasses.replace(j, name="m") if j.name == "m2" else j
                   for j in built.joints)
    robot = dataclasses.replace(built, joints=joints)
    assert [d.code for d in validate_robot(robot)] == ["mimic-fixed"]


def test_real_files_give_no_tree_diagnostics() -> None:
    # example-robot-data's panda and talos are single trees: none of the reference or
    # topology codes apply (their other diagnostics come from the element readers).
    for name in ("panda.urdf", "talos_full_v2.urdf"):
        robot = load_quiet(erd_file(name))
        topology = {"unknown-link", "self-loop", "two-parents", "multiple-roots",
                    "no-root", "cycle", "no-links"}
        assert not topology & {d.code for d in validate_robot(robot)}


def test_stray_text_is_found_in_whichever_link_or_joint_holds_it() -> None:
    # The builders look for stray text only inside the top-level elements that hold
    # some: here the second link (in a visual's origin, line 4) and the joint (in its
    # axis, line 8), between clean ones.
    text = """<robot name="r">
  <link name="a"><visual><origin xyz="1 0 0"/><geometry><box size="1 1 1"/></geometry></visual></link>
  <link name="b"><visual>
    <origin xyz="0 1 0">left over</origin><geometry><box size="1 1 1"/></geometry></visual></link>
  <link name="c"><visual><origin xyz="0 0 1"/><geometry><box size="1 1 1"/></geometry></visual></link>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bc" type="continuous"><parent link="b"/><child link="c"/>
    <axis xyz="0 0 1">x</axis></joint>
</robot>"""
    robot = loads_quiet(text)
    stray = [(d.line, d.path) for d in robot.diagnostics if d.code == "stray-text"]
    assert stray == [(4, "/robot/link[@name='b']/visual/origin/text()"),
                     (8, "/robot/joint[@name='bc']/axis/text()")]
    # the clean links were built as usual, and the text is written back where it was
    assert robot.link("a").visuals[0].origin.xyz == (1.0, 0.0, 0.0)
    assert robot.link("c").visuals[0].origin.xyz == (0.0, 0.0, 1.0)
    written = robot.to_xml()
    assert "left over" in written and ">x</axis>" in written


@pytest.mark.parametrize("n", [3, 20])
def test_one_transmission_of_many_naming_nothing_is_reported(n: int) -> None:
    # n - 1 transmissions drive the chain's joints j1..j{n-1}; one more drives "ghost".
    names = [f"j{i}" for i in range(1, n)] + ["ghost"]
    extra = "".join(f'<transmission name="t_{x}"><joint name="{x}"/></transmission>'
                    for x in names)
    robot = loads_quiet(_chain(n, False, extra))
    found = [d.path for d in robot.diagnostics if d.code == "transmission-joint"]
    assert found == ["/robot/transmission[@name='t_ghost']/joint"]
