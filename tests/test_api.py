"""The public API is pinned: names and signatures, so that moving code cannot break users.

``tests/data/api.txt`` is the API as text (``tests/_api_snapshot.py`` writes it).  A
change to it is a change to what users import: regenerate it with
``python tests/_api_snapshot.py --update`` and say so in the changelog.
"""

from __future__ import annotations

import difflib
import importlib
import subprocess
import sys

import pytest

from _api_snapshot import PUBLIC_MODULES, SNAPSHOT, snapshot

# urdfkit 0.1's ``__all__``: every one of these must go on working.
API_0_1 = (
    "Actuator",
    "Box",
    "CODES",
    "Calibration",
    "Capsule",
    "Collision",
    "Cylinder",
    "DHRow",
    "DHTable",
    "Diagnostic",
    "Dynamics",
    "Inertia",
    "Inertial",
    "Joint",
    "JointType",
    "KinematicTree",
    "Limit",
    "Link",
    "Material",
    "Mesh",
    "Mimic",
    "NotDHExpressible",
    "Origin",
    "PackageResolver",
    "PlotResult",
    "RawElement",
    "ResolveError",
    "Robot",
    "SafetyController",
    "Severity",
    "Sphere",
    "Transmission",
    "TransmissionJoint",
    "URDFError",
    "URDFWarning",
    "UnknownNameError",
    "Visual",
    "XacroError",
    "XacroResult",
    "__version__",
    "check",
    "dump",
    "dumps",
    "expand_xacro",
    "extract_dh",
    "find_package",
    "load",
    "loads",
    "plot",
)


def test_the_api_matches_its_snapshot() -> None:
    now = snapshot()
    pinned = SNAPSHOT.read_text(encoding="utf-8")
    diff = "".join(difflib.unified_diff(pinned.splitlines(True), now.splitlines(True),
                                        "tests/data/api.txt", "the code now"))
    assert not diff, ("the public API changed; if you meant it, run "
                      "python tests/_api_snapshot.py --update\n" + diff)


def test_every_0_1_name_still_works() -> None:
    import urdfkit

    missing = [n for n in API_0_1 if not hasattr(urdfkit, n) or n not in urdfkit.__all__]
    assert not missing


@pytest.mark.parametrize("module", PUBLIC_MODULES)
def test_public_modules_import_on_their_own(module: str) -> None:
    # In a fresh interpreter, so no earlier import hides a missing one.
    code = "import importlib, sys; print(importlib.import_module(sys.argv[1]).__all__)"
    res = subprocess.run([sys.executable, "-c", code, module],
                         capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stderr
    assert importlib.import_module(module).__all__


def test_robot_methods_work_after_importing_only_the_model() -> None:
    # The methods of the later steps are registered when urdfkit is imported, which any
    # import of a submodule does first.
    code = ("from urdfkit.model import Robot, Link, Joint, JointType, Origin\n"
            "r = Robot(name='r', links=(Link(name='a'), Link(name='b')), joints=(Joint(\n"
            "    name='j', type=JointType.PRISMATIC, parent='a', child='b', axis=(0.0, 0.0, 1.0),\n"
            "    origin=Origin(xyz=(1.0, 0.0, 0.0))),))\n"
            "print(r.fk([0.25], link='b')[:3, 3].tolist())")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False)
    assert res.returncode == 0, res.stderr
    # b sits 1 m along x from a, then slides 0.25 m along z.
    assert res.stdout.strip() == "[1.0, 0.0, 0.25]"
