"""The quirks corpus: one small file per real-world quirk, with its exact outcome in both policies.

``tests/data/quirks/expectations.json`` records, for each ``<case>.urdf``:

* ``lenient``: either ``{"loads": [codes...]}`` (the file loads with exactly these diagnostic
  codes, in order) or ``{"raises": "<first diagnostic line>"}``;
* ``strict``: ``"loads"`` or the exact first diagnostic line ``file:line: severity: [code] ...``.

The outcomes were written from urdfdom's documented behaviour and the URDF spec, then each
message was reviewed (it must say what was found and what was expected).  Pinning the full
line means a message, a line number or a severity can only change on purpose: update the
expectations file in the same commit.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path
from typing import Any

import pytest

import urdfkit
from urdfkit import CODES, Severity, URDFError, URDFWarning
from urdfkit.errors import RAISED_CODES

QUIRKS = Path(__file__).parent / "data" / "quirks"
EXPECT: dict[str, dict[str, Any]] = json.loads(
    (QUIRKS / "expectations.json").read_text(encoding="utf-8"))
CASES = sorted(EXPECT)


def _load(name: str, *, strict: bool = False) -> urdfkit.Robot:
    data = (QUIRKS / f"{name}.urdf").read_bytes()
    return urdfkit.loads(data, source=f"{name}.urdf", strict=strict)


def _has_nan(robot: urdfkit.Robot) -> bool:
    return "nan" in urdfkit.dumps(robot, style="canonical").lower()


def test_corpus_is_complete() -> None:
    files = {p.stem for p in QUIRKS.glob("*.urdf")}
    assert files == set(EXPECT), "every corpus file needs an expectation, and vice versa"
    assert len(files) >= 80


def test_corpus_exercises_every_document_code() -> None:
    # Every code the parser can emit for a single document is driven by at least one case;
    # the rest belong to other steps (mesh resolution, xacro) or to tests/test_security.py.
    seen = set()
    for exp in EXPECT.values():
        seen.update(exp["lenient"].get("loads", []))
        for line in (exp["lenient"].get("raises"), exp["strict"]):
            if line and line != "loads":
                seen.add(line.split("[", 1)[1].split("]", 1)[0])
    # (dh-* codes are raised by robot.dh, mjcf-* by the MJCF export, not found in
    # documents: tests/test_dh*.py, tests/test_mjcf.py)
    not_here = {"unresolved-path", "path-escape", "bad-path", "xml-limit"} | {c for c in CODES
                                                   if c.startswith(("xacro", "dh-", "mjcf-"))}
    not_here |= RAISED_CODES  # arguments and uses of a robot, not documents
    assert set(CODES) - not_here <= seen, sorted(set(CODES) - not_here - seen)


@pytest.mark.parametrize("name", CASES)
def test_lenient(name: str) -> None:
    exp = EXPECT[name]["lenient"]
    if "raises" in exp:
        with pytest.raises(URDFError) as info:
            _load(name)
        assert str(info.value).splitlines()[0] == exp["raises"]
        return
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = _load(name)
    codes = [d.code for d in robot.diagnostics]
    assert codes == exp["loads"]
    # Each diagnostic is issued once as a URDFWarning carrying it, and nothing else is warned.
    assert all(issubclass(w.category, URDFWarning) for w in caught)
    assert [w.message.diagnostic for w in caught] == list(robot.diagnostics)  # type: ignore[attr-defined]
    for d in robot.diagnostics:
        assert d.severity is CODES[d.code].severity
        assert d.file == f"{name}.urdf"
        assert d.line is not None and d.line >= 1
        assert not d.fatal


@pytest.mark.parametrize("name", CASES)
def test_strict(name: str) -> None:
    exp = EXPECT[name]["strict"]
    if exp == "loads":
        robot = _load(name, strict=True)
        assert robot.diagnostics == ()
        return
    with pytest.raises(URDFError) as info:
        _load(name, strict=True)
    assert str(info.value).splitlines()[0] == exp
    first = info.value.diagnostics[0]
    assert str(first) == exp
    assert first.severity in (Severity.ERROR, Severity.WARNING)


@pytest.mark.parametrize("name", [n for n in CASES if "loads" in EXPECT[n]["lenient"]])
def test_loaded_quirks_round_trip(name: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        robot = _load(name)
        text = urdfkit.dumps(robot, style="canonical")
        again = urdfkit.loads(text, source=f"{name}.urdf")
    if _has_nan(robot):
        # Model equality holds NaN equal to NaN, so the NaN came back and compares equal.
        assert urdfkit.dumps(again, style="canonical") == text
        assert any(isinstance(v, float) and math.isnan(v)
                   for j in again.joints if j.limit for v in (j.limit.effort,))
    assert again == robot


def test_utf16_and_latin1_names_decode() -> None:
    # Independent reference: the names as Python decodes the bytes written in the file.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        utf16 = _load("utf16")
        latin1 = _load("latin1_declared")
    raw16 = (QUIRKS / "utf16.urdf").read_bytes().decode("utf-16")
    raw1 = (QUIRKS / "latin1_declared.urdf").read_bytes().decode("latin-1")
    assert "bras_é" in raw16 and "bras_é" in raw1
    assert [lk.name for lk in utf16.links] == ["base", "bras_é"]
    assert [lk.name for lk in latin1.links] == ["base", "bras_é"]


def test_quaternion_and_noise_semantics() -> None:
    # version 1.1 quat (0, 0, sin(pi/4), cos(pi/4)) is a yaw of pi/2: written, kept as given.
    robot = _load("version_1_1_quat", strict=True)
    assert robot.joint("j1").origin.quat_xyzw == (0.0, 0.0, 0.7071067811865476, 0.7071067811865476)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        noisy = _load("axis_float_noise")
    assert noisy.joint("j1").axis == (-1.2246467991473532e-16, 0.0, 0.99999999999)


def test_axis_defaults() -> None:
    # The spec's default axis is (1, 0, 0) when <axis> is absent; urdfkit keeps "absent" as None
    # in the document model and reads <axis/> without xyz the same way (with a warning).
    assert _load("axis_absent").joint("j1").axis is None
    with pytest.warns(URDFWarning, match="axis-missing-xyz"):
        assert _load("axis_no_xyz").joint("j1").axis is None


def test_fragment_and_vendor_content_survive() -> None:
    with pytest.warns(URDFWarning, match="unknown-link"):
        frag = _load("fragment_unknown_link")
    assert frag.joint("mount").parent == "arm_tip"
    robot = _load("vendor_tags_every_level", strict=True)
    text = urdfkit.dumps(robot, style="canonical")
    for piece in ("drake:collision_filter_group", "mj:hint", "ros2_control", 'mj:armature="0.1"',
                  'drake:acceleration="3"', "drake:rotor_inertia"):
        assert piece in text, piece
