"""Element-by-element parsing: typed values, defaults, diagnostics with file, line and path."""

from __future__ import annotations

import io
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES, loads_quiet
from urdfkit import JointType, Severity, URDFError, URDFWarning


def wrap(body: str, *, version: str | None = None, name: str = "r") -> str:
    v = f' version="{version}"' if version else ""
    return f'<?xml version="1.0"?>\n<robot name="{name}"{v}>\n{body}\n</robot>\n'


def codes(robot: urdfkit.Robot) -> list[str]:
    return [d.code for d in robot.diagnostics]


def fail_codes(text: str | bytes, **kw: object) -> list[str]:
    with pytest.raises(URDFError) as info:
        loads_quiet(text, **kw)
    return [d.code for d in info.value.diagnostics]


# -- the seed documents -------------------------------------------------------------

def test_planar2() -> None:
    r = urdfkit.load(EXAMPLES / "planar2.urdf")
    assert r.name == "planar2"
    assert r.link_names == ("base_link", "link1", "link2", "end")
    assert r.joint_names == ("q1", "q2", "tool")
    assert r.root == "base_link"
    assert r.leaves == ("end",)
    assert r.joint_order == ("q1", "q2")
    assert r.dof == 2
    q2 = r.joint("q2")
    assert q2.type is JointType.CONTINUOUS
    assert (q2.parent, q2.child) == ("link1", "link2")
    assert q2.origin.xyz == (1.0, 0.0, 0.0)
    assert q2.axis == (0.0, 0.0, 1.0)
    assert r.joint("q1").origin.is_identity
    assert r.joint("tool").axis is None
    assert r.joint("tool").axis_or_default == (1.0, 0.0, 0.0)
    assert r.diagnostics == ()


def test_planar2_visual_materials() -> None:
    r = urdfkit.load(EXAMPLES / "planar2_visual.urdf")
    assert [m.name for m in r.materials] == ["red", "green"]
    assert r.material("red").rgba == (1.0, 0.0, 0.0, 0.8)
    v = r.link("link1").visuals[0]
    assert v.geometry == urdfkit.Box(size=(1.0, 0.1, 0.1))
    assert v.origin.xyz == (0.5, 0.0, 0.0)
    assert v.material is not None and v.material.name == "red" and v.material.rgba is None
    end = r.link("end").visuals[0].geometry
    assert isinstance(end, urdfkit.Cylinder) and (end.radius, end.length) == (0.05, 0.2)


def test_myfirst_and_materials() -> None:
    r = urdfkit.load(EXAMPLES / "myfirst.urdf")
    assert r.dof == 0 and r.joint_order == () and r.root == "base_link"
    g = r.link("base_link").visuals[0].geometry
    assert g == urdfkit.Cylinder(radius=0.2, length=0.6)
    m = urdfkit.load(EXAMPLES / "materials.urdf")
    body, cap = m.link("base_link").visuals
    assert body.name == "body" and cap.name == "cap"
    assert body.origin.rpy == (0.0, math.pi / 2, 0.0)
    assert cap.material is not None and cap.material.rgba == (1.0, 0.5, 0.0, 1.0)


def test_origin_matrix_matches_spatialmath() -> None:
    from spatialmath import SE3

    o = urdfkit.Origin(xyz=(1.0, 2.0, 3.0), rpy=(0.3, -0.7, 2.1))
    # URDF rpy is R = Rz(yaw) Ry(pitch) Rx(roll), spatialmath's order="zyx"; translation first.
    ref = SE3(1, 2, 3) * SE3.RPY(0.3, -0.7, 2.1, order="zyx")
    assert np.allclose(o.matrix(), ref.A, atol=1e-15)


def test_quat_xyzw_in_1_1() -> None:
    r = urdfkit.loads(wrap('<link name="a"/><link name="b"/>'
                           '<joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
                           '<origin quat_xyzw="0 0 0.7071067811865476 0.7071067811865476"/>'
                           "</joint>", version="1.1"))
    o = r.joint("j").origin
    assert o.quat_xyzw == (0.0, 0.0, 0.7071067811865476, 0.7071067811865476)
    # A quarter turn about z maps x to y.
    assert np.allclose(o.matrix()[:3, 0], [0, 1, 0])


def test_quat_in_1_0_is_kept_with_warning() -> None:
    text = wrap('<link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/>'
                '<child link="b"/><origin quat_xyzw="0 0 1 0"/></joint>')
    with pytest.warns(URDFWarning, match="version-feature"):
        r = urdfkit.loads(text)
    assert r.joint("j").origin.quat_xyzw == (0.0, 0.0, 1.0, 0.0)
    with pytest.raises(URDFError, match="version-feature"):
        urdfkit.loads(text, strict=True)


def test_limits_and_joint_elements() -> None:
    r = urdfkit.loads(wrap(
        '<link name="a"/><link name="b"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 1 0"/>'
        '<limit lower="-1.5" upper="2.5" effort="10" velocity="3" acceleration="4" '
        'deceleration="5" jerk="6"/>'
        '<dynamics damping="0.1"/><calibration rising="0.5"/>'
        '<safety_controller soft_lower_limit="-1" soft_upper_limit="2" k_position="15" '
        'k_velocity="10"/></joint>', version="1.2"))
    j = r.joint("j")
    assert j.limit == urdfkit.Limit(lower=-1.5, upper=2.5, effort=10.0, velocity=3.0,
                                    acceleration=4.0, deceleration=5.0, jerk=6.0)
    assert j.dynamics == urdfkit.Dynamics(damping=0.1)
    assert j.calibration == urdfkit.Calibration(rising=0.5)
    assert j.safety_controller == urdfkit.SafetyController(
        soft_lower_limit=-1.0, soft_upper_limit=2.0, k_position=15.0, k_velocity=10.0)
    assert r.diagnostics == ()


def test_mimic_defaults_and_joint_order() -> None:
    r = urdfkit.loads(wrap(
        '<link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="j1" type="prismatic"><parent link="a"/><child link="b"/>'
        '<limit lower="0" upper="1" effort="1" velocity="1"/></joint>'
        '<joint name="j2" type="prismatic"><parent link="a"/><child link="c"/>'
        '<limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint>'))
    m = r.joint("j2").mimic
    assert m is not None and m.multiplier is None and (m.factor, m.shift) == (1.0, 0.0)
    assert r.joint_order == ("j1",) and r.dof == 1


def test_dof_counts_planar_and_floating() -> None:
    r = urdfkit.loads(wrap(
        '<link name="w"/><link name="a"/><link name="b"/>'
        '<joint name="f" type="floating"><parent link="w"/><child link="a"/></joint>'
        '<joint name="p" type="planar"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 1"/></joint>'))
    assert r.dof == 7 + 3
    assert [j.type.nv for j in r.joints] == [6, 3]


def test_transmissions_both_styles() -> None:
    r = urdfkit.loads(wrap(
        '<link name="a"/><link name="b"/>'
        '<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>'
        '<transmission name="t1"><type>transmission_interface/SimpleTransmission</type>'
        '<joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>'
        '<actuator name="m"><mechanicalReduction>50</mechanicalReduction></actuator>'
        "</transmission>"
        '<transmission name="t2" type="pr2_mechanism_model/SimpleTransmission">'
        '<actuator name="m2"/><joint name="j"/><mechanicalReduction>2.5</mechanicalReduction>'
        "</transmission>"))
    t1, t2 = r.transmissions
    assert (t1.type, t1.legacy) == ("transmission_interface/SimpleTransmission", False)
    assert t1.joints[0].hardware_interfaces == ("EffortJointInterface",)
    assert t1.actuators[0].mechanical_reduction == 50.0
    assert (t2.type, t2.legacy, t2.mechanical_reduction) == (
        "pr2_mechanism_model/SimpleTransmission", True, 2.5)
    again = urdfkit.loads(urdfkit.dumps(r, style="canonical"))
    assert again == r


def test_unknown_content_is_kept_everywhere() -> None:
    text = wrap(
        '<gazebo reference="a"><mu1>0.5</mu1></gazebo>'
        '<link name="a" vendor="x"><my:thing xmlns:my="urn:my" value="1"/>'
        "<visual><geometry><!-- note --><box size=\"1 1 1\"/></geometry></visual></link>"
        "<!-- top comment --><ros2_control name=\"rc\" type=\"system\"/>")
    with pytest.warns(urdfkit.URDFWarning, match=r"unknown-attribute.*'vendor'"):
        r = urdfkit.loads(text)  # the plain vendor= is linted, the namespaced tag is not
    assert [x.tag for x in r.extras] == ["gazebo", "!comment", "ros2_control"]
    lk = r.link("a")
    assert lk.extra_attrib == (("vendor", "x"),)
    assert lk.extras[0].tag == "{urn:my}thing" and lk.extras[0].get("value") == "1"
    assert lk.visuals[0].geometry_extras[0].tag == "!comment"
    out = urdfkit.dumps(r, style="canonical")
    assert "<mu1>0.5</mu1>" in out and "<!-- top comment -->" in out
    with pytest.warns(urdfkit.URDFWarning, match="unknown-attribute"):
        assert urdfkit.loads(out) == r


def test_layout_is_kept() -> None:
    text = wrap('<link name="a"/><joint name="j" type="fixed"><parent link="a"/>'
                '<child link="b"/></joint><material name="m"><color rgba="1 0 0 1"/></material>'
                '<link name="b"/>')
    out = urdfkit.dumps(urdfkit.loads(text), style="canonical")
    tags = [line.strip().split()[0] for line in out.splitlines()[2:-1]
            if line.strip().startswith(("<link", "<joint", "<material"))]
    assert tags == ["<link", "<joint", "<material", "<link"]


def test_floats_round_trip_bit_identical() -> None:
    vals = (0.1, 1e-17, 123456789.123456789, -2.220446049250313e-16)
    text = wrap(f'<link name="a"><visual><origin xyz="{vals[0]!r} {vals[1]!r} {vals[2]!r}" '
                f'rpy="{vals[3]!r} 0 0"/><geometry><sphere radius="0.3"/></geometry></visual>'
                "</link>")
    r = urdfkit.loads(text)
    r2 = urdfkit.loads(urdfkit.dumps(r, style="canonical"))
    assert r2.link("a").visuals[0].origin.xyz == vals[:3]
    assert r2.link("a").visuals[0].origin.rpy[0] == vals[3]


def test_programmatic_robot_writes_and_reads() -> None:
    robot = urdfkit.Robot(
        name="built",
        links=[urdfkit.Link(name="base"), urdfkit.Link(name="tip")],
        joints=[urdfkit.Joint(name="j", type=JointType.PRISMATIC, parent="base", child="tip",
                              axis=(0.0, 0.0, 1.0),
                              limit=urdfkit.Limit(lower=0.0, upper=0.5, effort=1.0,
                                                  velocity=1.0))])
    assert isinstance(robot.links, tuple)
    back = urdfkit.loads(urdfkit.dumps(robot, style="canonical"))
    assert back == robot and back.diagnostics == ()


# -- encodings --------------------------------------------------------------------------

def test_utf8_names_bom_and_utf16() -> None:
    body = wrap('<link name="bras_épaule_肩"/>')
    r = urdfkit.loads(body.encode("utf-8"))
    assert r.links[0].name == "bras_épaule_肩"
    r = urdfkit.loads(b"\xef\xbb\xbf" + body.encode("utf-8"))
    assert r.links[0].name == "bras_épaule_肩"
    u16 = body.replace('version="1.0"', 'version="1.0" encoding="UTF-16"').encode("utf-16")
    assert urdfkit.loads(u16).links[0].name == "bras_épaule_肩"
    latin = body.replace('version="1.0"', 'version="1.0" encoding="ISO-8859-1"')
    latin = latin.replace("_肩", "")
    assert urdfkit.loads(latin.encode("latin-1")).links[0].name == "bras_épaule"


def test_load_from_path_file_and_stream(tmp_path: Path) -> None:
    p = tmp_path / "x.urdf"
    p.write_text(wrap('<link name="a"/>'), encoding="utf-8")
    assert urdfkit.load(p).source == str(p)
    assert urdfkit.load(str(p)).links[0].name == "a"
    with open(p, "rb") as fh:
        assert urdfkit.load(fh).links[0].name == "a"
    assert urdfkit.load(io.StringIO(wrap('<link name="s"/>'))).links[0].name == "s"


# -- hostile input -------------------------------------------------------------------

def test_malformed_xml_located() -> None:
    with pytest.raises(URDFError) as info:
        urdfkit.loads('<robot name="r">\n<link name="a">\n</robot>', source="bad.urdf")
    d = info.value.diagnostic
    assert d is not None and d.code == "xml-syntax" and d.file == "bad.urdf" and d.line == 3
    assert str(info.value).startswith("bad.urdf:3: error: [xml-syntax]")
    assert isinstance(info.value, ValueError)


def test_not_xml_and_empty() -> None:
    assert fail_codes("just some text") == ["xml-syntax"]
    assert fail_codes(b"") == ["xml-syntax"]


def test_wrong_root() -> None:
    assert fail_codes('<sdf version="1.6"><model name="m"/></sdf>') == ["not-robot"]


def test_duplicate_names_raise_with_all_diagnostics() -> None:
    text = wrap('<link name="a"/><link name="a"/><link name="b"/>'
                '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>'
                '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>')
    found = fail_codes(text)
    assert "duplicate-link" in found and "duplicate-joint" in found


def test_missing_parent_and_child_are_errors_not_crashes() -> None:
    r = loads_quiet(wrap('<link name="a"/><joint name="j" type="fixed"></joint>'))
    assert {"missing-parent", "missing-child"} <= set(codes(r))
    assert r.joint("j").parent == "" and r.joint("j").child == ""
    assert all(d.severity is Severity.ERROR for d in r.diagnostics if d.code.startswith("missing"))


@pytest.mark.parametrize("value", ["1 0", "1,5 0 0", "${pi/2} 0 0", "pi 0 0", "1.0f 0 0",
                                   "0x10 0 0", "", "1 2 3 4", "1_0 0 0", "١ 0 0"])
def test_bad_numbers_are_located_errors(value: str) -> None:
    text = wrap('<link name="a"/><link name="b"/>\n<joint name="q2" type="fixed">'
                f'<parent link="a"/><child link="b"/>\n<origin xyz="{value}"/></joint>')
    with pytest.raises(URDFError) as info:
        loads_quiet(text, source="n.urdf")
    d = info.value.diagnostics[0]
    assert d.code in ("bad-number", "bad-count")
    assert (d.file, d.line) == ("n.urdf", 5)  # <?xml?>, <robot>, links, joint, origin
    assert d.path == "/robot/joint[@name='q2']/origin/@xyz"
    assert "expected 3 numbers" in d.message


def test_tabs_and_character_references() -> None:
    # Literal tabs are normalized to spaces by XML; &#9; survives as a tab.
    lit = wrap('<link name="a"><visual><origin xyz="1\t2\t3"/><geometry><sphere radius="1"/>'
               "</geometry></visual></link>")
    assert urdfkit.loads(lit).link("a").visuals[0].origin.xyz == (1.0, 2.0, 3.0)
    ref = lit.replace("\t", "&#9;")
    with pytest.warns(URDFWarning, match="tab-separator"):
        r = urdfkit.loads(ref)
    assert r.link("a").visuals[0].origin.xyz == (1.0, 2.0, 3.0)


def test_unknown_joint_type_and_case() -> None:
    joint = '<link name="a"/><link name="b"/><joint name="j" type="{}"><parent link="a"/>' \
            '<child link="b"/><limit effort="1" velocity="1"/></joint>'
    assert fail_codes(wrap(joint.format("hinge"))) == ["unknown-joint-type"]
    r = loads_quiet(wrap(joint.format("Revolute")))
    assert r.joint("j").type is JointType.REVOLUTE and "joint-type-case" in codes(r)


def test_two_roots_and_cycles_are_diagnosed() -> None:
    r = loads_quiet(wrap('<link name="a"/><link name="b"/>'))
    assert codes(r) == ["multiple-roots"]
    assert "'a', 'b'" in r.diagnostics[0].message
    r = loads_quiet(wrap('<link name="r"/><link name="b"/><link name="c"/>'
                         '<joint name="j1" type="fixed"><parent link="b"/><child link="c"/></joint>'
                         '<joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint>'))
    assert "cycle" in codes(r)


def test_empty_geometry_dynamics_and_limit_without_effort() -> None:
    r = loads_quiet(wrap(
        '<link name="a"><visual><geometry/></visual></link><link name="b"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><dynamics/>'
        '<limit lower="0" upper="1"/></joint>'))
    assert {"empty-geometry", "empty-dynamics", "limit-effort"} <= set(codes(r))
    assert r.link("a").visuals[0].geometry is None
    assert r.joint("j").dynamics == urdfkit.Dynamics()
    assert r.joint("j").limit == urdfkit.Limit(lower=0.0, upper=1.0)


def test_revolute_without_limit_and_rgba_forms() -> None:
    r = loads_quiet(wrap('<material name="m"><color rgba="1 0 0"/></material>'
                         '<material name="n"><color rgba="255 0 0 1"/></material>'
                         '<link name="a"/><link name="b"/><joint name="j" type="revolute">'
                         '<parent link="a"/><child link="b"/></joint>'))
    assert codes(r).count("bad-rgba") == 2 and "missing-limit" in codes(r)
    assert r.material("m").rgba == (1.0, 0.0, 0.0, 1.0)


def test_undeclared_prefix_is_declared_and_kept() -> None:
    text = wrap('<link name="a"/><link name="b"/><joint name="j" type="revolute">'
                '<parent link="a"/><child link="b"/>'
                '<limit lower="0" upper="1" effort="1" velocity="1" drake:acceleration="3"/>'
                "</joint>")
    with pytest.warns(URDFWarning, match="undeclared-prefix"):
        r = urdfkit.loads(text)
    assert r.joint("j").limit is not None
    assert r.joint("j").limit.extra_attrib == (("drake:acceleration", "3"),)
    out = urdfkit.dumps(r, style="canonical")
    assert 'drake:acceleration="3"' in out
    assert urdfkit.loads(out) == r


def test_versions() -> None:
    assert loads_quiet(wrap('<link name="a"/>', version="1.2")).version == "1.2"
    assert fail_codes(wrap('<link name="a"/>', version="2.0")) == ["unsupported-version"]
    r = loads_quiet(wrap('<link name="a"/>', version="1"))
    assert codes(r) == ["bad-version"]
    assert fail_codes(wrap('<link name="a"/>', version="one")) == ["bad-version"]


def test_strict_raises_on_warning_and_lists_all() -> None:
    text = wrap('<link name="a"><visual><geometry><sphere radius="-1"/></geometry></visual>'
                '<visual><geometry><box size="0 1 1"/></geometry></visual></link>')
    with pytest.raises(URDFError) as info:
        urdfkit.loads(text, strict=True)
    assert [d.code for d in info.value.diagnostics] == ["bad-size", "bad-size"]
    assert len(str(info.value).splitlines()) == 2


def test_check_never_raises() -> None:
    diags = urdfkit.check("<robot", text=True)
    assert diags and diags[0].code == "xml-syntax"


def test_lookup_errors_suggest_names() -> None:
    r = urdfkit.load(EXAMPLES / "planar2.urdf")
    with pytest.raises(urdfkit.UnknownNameError, match=r"did you mean .*'link1'") as info:
        r.link("linkl")
    assert isinstance(info.value, KeyError) and isinstance(info.value, URDFError)


def test_robot_repr_is_a_summary() -> None:
    r = urdfkit.loads(wrap('<link name="a"/><link name="b"/><joint name="j" type="continuous">'
                           '<parent link="a"/><child link="b"/></joint>'), source="s.urdf")
    # 2 links, 1 continuous joint (1 DoF), nothing else; the source name given to loads().
    assert repr(r) == ("Robot(name='r', links=2, joints=1, dof=1, materials=0, "
                       "transmissions=0, extras=0, source='s.urdf')")


def test_threads_parse_independently() -> None:
    """Each thread has its own XML parser: concurrent loads give what serial loads give,
    errors included."""
    from concurrent.futures import ThreadPoolExecutor

    from conftest import erd_urdfs

    files = [p for p in erd_urdfs() if p.stat().st_size < 200_000][:12]
    texts = [p.read_bytes() for p in files] + [b"<robot name='r'><link name='a'></robot>"]

    def outcome(data: bytes) -> object:
        try:
            return urdfkit.dumps(urdfkit.loads(data), style="canonical")
        except URDFError as err:
            return str(err)

    # The warnings filters are process-wide (and catch_warnings is not thread-safe): set
    # them once, around the threads.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        serial = [outcome(t) for t in texts]
        with ThreadPoolExecutor(max_workers=4) as pool:
            for _ in range(3):
                assert list(pool.map(outcome, texts * 2)) == serial * 2
    assert serial[-1].startswith("<string>:1: error: [xml-syntax]")


@pytest.mark.parametrize("tag, attrs", [
    ("limit", 'effort="1" velocity="1"'), ("dynamics", 'damping="1"'),
    ("calibration", 'rising="0"'), ("mimic", 'joint="k"'),
    ("safety_controller", 'k_velocity="1"'),
])
def test_children_of_joint_elements_are_kept(tag: str, attrs: str) -> None:
    doc = (f'<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
           f'<joint name="k" type="continuous"><parent link="a"/><child link="c"/></joint>'
           f'<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
           f'<limit effort="1" velocity="1" lower="0" upper="1"/>'
           f'<{tag} {attrs}><!-- note --><vendor:x xmlns:vendor="urn:v" v="1"/></{tag}>'
           f'</joint></robot>')
    if tag == "limit":
        doc = doc.replace('<limit effort="1" velocity="1" lower="0" upper="1"/>', "")
    robot = loads_quiet(doc)
    j = robot.joint("j")
    element = getattr(j, tag)
    assert element is not None and not j.extras  # kept in the element, not beside it
    kept = [x.xml for x in element.extras]
    assert kept[0] == "<!-- note -->" and "urn:v" in kept[1] and len(kept) == 2, kept
    text = urdfkit.dumps(robot, style="canonical")
    assert "urn:v" in text and "<!-- note -->" in text
    again = loads_quiet(text)
    assert again == robot and again.diagnostics == ()


def test_attributes_of_geometry_are_kept() -> None:
    doc = ('<robot name="r" xmlns:v="urn:v"><link name="a"><visual>'
           '<geometry v:quality="high" lod="2"><box size="1 1 1"/></geometry></visual>'
           '<collision><geometry lod="0"><sphere radius="1"/></geometry></collision>'
           '</link></robot>')
    robot = loads_quiet(doc)
    lk = robot.link("a")
    assert lk.visuals[0].geometry_attrib == (("v:quality", "high"), ("lod", "2"))
    assert lk.collisions[0].geometry_attrib == (("lod", "0"),)
    text = urdfkit.dumps(robot, style="canonical")
    assert 'v:quality="high"' in text and 'lod="0"' in text
    assert loads_quiet(text) == robot
