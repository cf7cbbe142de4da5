"""Property tests: random valid robots built from the dataclasses survive dumps/loads."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import urdfkit
from urdfkit import JointType

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
positive = st.floats(min_value=1e-9, max_value=1e6, allow_nan=False)
unit = st.floats(min_value=0.0, max_value=1.0)
vec3 = st.tuples(finite, finite, finite)
name_chars = st.characters(blacklist_categories=("Cs", "Cc"), blacklist_characters='\x00')
names = st.text(name_chars, min_size=1, max_size=12)
# What a typed element may hold besides its values: comments and vendor tags, kept in it.
kept = st.lists(st.sampled_from([urdfkit.RawElement("<!-- note -->"),
                                 urdfkit.RawElement('<v:x xmlns:v="urn:v" k="1"/>')]),
                max_size=2).map(tuple)


@st.composite
def origins(draw: st.DrawFn) -> urdfkit.Origin:
    if draw(st.booleans()):
        q = draw(st.tuples(finite, finite, finite, finite))
        return urdfkit.Origin(xyz=draw(vec3), quat_xyzw=q, extras=draw(kept))
    return urdfkit.Origin(xyz=draw(vec3), rpy=draw(vec3), extras=draw(kept))


@st.composite
def geometries(draw: st.DrawFn) -> urdfkit.Box | urdfkit.Cylinder | urdfkit.Sphere | urdfkit.Mesh:
    kind = draw(st.sampled_from(["box", "cylinder", "sphere", "mesh", "capsule"]))
    extras = draw(kept)
    if kind == "box":
        return urdfkit.Box(size=draw(st.tuples(positive, positive, positive)), extras=extras)
    if kind == "cylinder":
        return urdfkit.Cylinder(radius=draw(positive), length=draw(positive), extras=extras)
    if kind == "capsule":
        return urdfkit.Capsule(radius=draw(positive), length=draw(positive),  # type: ignore[return-value]
                               extras=extras)
    if kind == "sphere":
        return urdfkit.Sphere(radius=draw(positive), extras=extras)
    scale = draw(st.none() | st.tuples(positive, positive, positive))
    return urdfkit.Mesh(filename="package://pkg/" + draw(names), scale=scale, extras=extras)


@st.composite
def materials(draw: st.DrawFn) -> urdfkit.Material:
    rgba = draw(st.none() | st.tuples(unit, unit, unit, unit))
    # A <color> only exists with its rgba, so only then can it keep anything.
    color_extras = draw(kept) if rgba is not None else ()
    return urdfkit.Material(name=draw(names), rgba=rgba, color_extras=color_extras)


@st.composite
def links(draw: st.DrawFn, name: str) -> urdfkit.Link:
    visuals = tuple(
        urdfkit.Visual(name=draw(st.none() | names), origin=draw(origins()),
                       geometry=draw(geometries()),
                       material=draw(st.none() | materials()))
        for _ in range(draw(st.integers(0, 2))))
    collisions = tuple(
        urdfkit.Collision(name=draw(st.none() | names), origin=draw(origins()),
                          geometry=draw(geometries()))
        for _ in range(draw(st.integers(0, 2))))
    inertial = None
    if draw(st.booleans()):
        inertial = urdfkit.Inertial(origin=draw(origins()), mass=draw(positive),
                                    inertia=urdfkit.Inertia(ixx=1.0, iyy=2.0, izz=2.5,
                                                            ixy=draw(finite), extras=draw(kept)),
                                    mass_extras=draw(kept))
    return urdfkit.Link(name=name, inertial=inertial, visuals=visuals, collisions=collisions)


opt = st.none() | finite


@st.composite
def robots(draw: st.DrawFn) -> urdfkit.Robot:
    n = draw(st.integers(1, 6))
    link_names = draw(st.lists(names, min_size=n, max_size=n, unique=True))
    joint_names = draw(st.lists(names, min_size=n - 1, max_size=n - 1, unique=True))
    lks = [draw(links(nm)) for nm in link_names]
    joints = []
    for i in range(1, n):
        jtype = draw(st.sampled_from(list(JointType)))
        limit = None
        if jtype in (JointType.REVOLUTE, JointType.PRISMATIC) or draw(st.booleans()):
            limit = urdfkit.Limit(lower=draw(opt), upper=draw(opt), effort=draw(finite),
                                  velocity=draw(finite), jerk=draw(opt), extras=draw(kept))
        mimic = None
        if i > 1 and draw(st.booleans()):
            mimic = urdfkit.Mimic(joint=joint_names[0], multiplier=draw(opt), offset=draw(opt),
                                  extras=draw(kept))
        joints.append(urdfkit.Joint(
            name=joint_names[i - 1], type=jtype,
            parent=link_names[draw(st.integers(0, i - 1))], child=link_names[i],
            origin=draw(origins()), axis=draw(st.none() | vec3), limit=limit, mimic=mimic,
            dynamics=draw(st.none() | st.builds(urdfkit.Dynamics, damping=finite,
                                                friction=opt, extras=kept)),
            axis_extras=draw(kept), parent_extras=draw(kept), child_extras=draw(kept)))
    return urdfkit.Robot(name=draw(names), version="1.2", links=lks, joints=joints)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(robots())
def test_random_robots_round_trip(robot: urdfkit.Robot) -> None:
    import warnings

    text = urdfkit.dumps(robot, style="canonical")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        back = urdfkit.loads(text)
    assert back == robot
    # And floats are bit-identical, including signed zeros.
    for a, b in zip(robot.joints, back.joints, strict=True):
        signs = [math.copysign(1, x) for x in (*a.origin.xyz, *a.origin.rpy)]
        assert signs == [math.copysign(1, x) for x in (*b.origin.xyz, *b.origin.rpy)]


@settings(max_examples=200, deadline=None)
@given(st.floats(allow_nan=False, width=64))
def test_format_float_is_exact(x: float) -> None:
    from urdfkit.write import format_float

    assert float(format_float(x)) == x
