"""urdfkit: typed, lossless URDF parsing, batched forward kinematics and DH extraction.

Load a robot with [`load`][urdfkit.parse.load] (or [`loads`][urdfkit.parse.loads] for text), inspect the typed
model, write it back with [`dumps`][urdfkit.write.dumps], and compute poses with ``robot.fk(q)``.
"""

from __future__ import annotations

from . import diff as diff
from . import edit as edit
from ._version import __version__
from .dh import DHRow, DHTable, extract_dh
from .errors import (
    CODES,
    BadArgumentError,
    BadArgumentTypeError,
    Diagnostic,
    MissingExtraError,
    NotDHExpressible,
    ResolveError,
    Severity,
    UnknownNameError,
    URDFError,
    URDFWarning,
    WriteError,
    XacroError,
)
from .ik import IKResult
from .kinematics.tree import KinematicTree
from .mjcf import to_mjcf
from .model import (
    Actuator,
    Box,
    Calibration,
    Capsule,
    Collision,
    Cylinder,
    Dynamics,
    Inertia,
    Inertial,
    Joint,
    JointType,
    Limit,
    Link,
    Material,
    Mesh,
    Mimic,
    Origin,
    RawElement,
    Robot,
    SafetyController,
    Sphere,
    Transmission,
    TransmissionJoint,
    Visual,
)
from .parse import check, load, loads
from .parse._xacro import XacroResult, expand_xacro
from .parse.fix import Repair, fix
from .plot import PlotResult, plot
from .resolve import PackageResolver, find_package
from .view import Viewer, view
from .write import dump, dumps

#: Public submodules that importing urdfkit does not load (the command line, the test
#: helpers and the 0.1 module names): ``urdfkit.cli`` and the others import on first use.
_LAZY_SUBMODULES = frozenset({"cli", "testing", "tree", "se3"})


def __getattr__(name: str) -> object:
    """``urdfkit.cli``, ``urdfkit.testing``, ...: import a public submodule on first access
    (a module ``__getattr__``, so ``import urdfkit`` stays as cheap as it was)."""
    if name in _LAZY_SUBMODULES:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY_SUBMODULES})

__all__ = [
    "CODES",
    "Actuator",
    "BadArgumentError",
    "BadArgumentTypeError",
    "Box",
    "Calibration",
    "Capsule",
    "Collision",
    "Cylinder",
    "DHRow",
    "DHTable",
    "Diagnostic",
    "Dynamics",
    "IKResult",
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
    "MissingExtraError",
    "NotDHExpressible",
    "Origin",
    "PackageResolver",
    "PlotResult",
    "RawElement",
    "Repair",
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
    "Viewer",
    "Visual",
    "WriteError",
    "XacroError",
    "XacroResult",
    "__version__",
    "check",
    "dump",
    "dumps",
    "expand_xacro",
    "extract_dh",
    "find_package",
    "fix",
    "load",
    "loads",
    "plot",
    "to_mjcf",
    "view",
]
