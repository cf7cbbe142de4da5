"""The shape table: primitive shapes are read and written through `SHAPES` alone."""

from __future__ import annotations

import dataclasses
import warnings

import pytest

import urdfkit
from urdfkit.model import SHAPES, RawElement, ShapeAttr, ShapeSpec
from urdfkit.model._common import Attrib


@dataclasses.dataclass(slots=True, frozen=True, kw_only=True)
class Ellipsoid:
    """A shape urdfkit does not have, to show that a table entry is all it takes."""

    radii: tuple[float, float, float]
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = dataclasses.field(default=None, compare=False)


DOC = """<robot name="r"><link name="a"><visual><geometry>
<ellipsoid radii="0.1 0.2 0.3" vendor="x"/></geometry></visual></link></robot>"""


def test_a_new_shape_needs_only_a_class_and_an_entry(monkeypatch: pytest.MonkeyPatch) -> None:
    spec = ShapeSpec("ellipsoid", Ellipsoid,
                     (ShapeAttr("radii", 3, "3 numbers a b c, metres", "positive radii"),),
                     'radii="a b c", metres')
    monkeypatch.setitem(SHAPES, "ellipsoid", spec)
    with pytest.warns(urdfkit.URDFWarning, match=r"unknown-attribute.*'vendor'"):
        robot = urdfkit.loads(DOC)  # the lint comes with the entry too
    g = robot.link("a").visuals[0].geometry
    assert g == Ellipsoid(radii=(0.1, 0.2, 0.3), extra_attrib=(("vendor", "x"),))
    text = urdfkit.dumps(robot, style="canonical")
    assert '<ellipsoid radii="0.1 0.2 0.3" vendor="x"/>' in text
    with pytest.warns(urdfkit.URDFWarning, match="unknown-attribute"):
        assert urdfkit.loads(text) == robot
    # the checks come with the entry: a missing or non-positive attribute is reported
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bad = urdfkit.check(DOC.replace("0.2", "-0.2"), text=True)
    assert [d.code for d in bad] == ["bad-size", "unknown-attribute"]
    assert "ellipsoid radii (0.1, -0.2, 0.3) is zero or negative (expected positive radii)" \
        in bad[0].message


def test_without_the_entry_the_shape_is_unknown() -> None:
    codes = [d.code for d in urdfkit.check(DOC, text=True)]
    assert "unknown-geometry" in codes


@pytest.mark.parametrize("tag", sorted(SHAPES))
def test_every_entry_round_trips(tag: str) -> None:
    spec = SHAPES[tag]
    attrs = " ".join(f'{a.name}="{" ".join(["0.5"] * a.count)}"' for a in spec.attrs)
    version = f' version="1.{spec.since_minor}"' if spec.since_minor else ""
    doc = (f'<robot name="r"{version}><link name="a"><collision><geometry><{tag} {attrs}/>'
           "</geometry></collision></link></robot>")
    robot = urdfkit.loads(doc, strict=True)
    g = robot.link("a").collisions[0].geometry
    assert type(g) is spec.cls
    for a in spec.attrs:
        assert getattr(g, a.name) == ((0.5,) * 3 if a.count == 3 else 0.5)
    assert urdfkit.loads(urdfkit.dumps(robot, style="canonical"), strict=True) == robot
