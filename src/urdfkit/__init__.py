"""urdfkit: typed, lossless URDF parsing, batched forward kinematics and DH extraction.

Load a robot with [`load`][urdfkit.parse.load] (or [`loads`][urdfkit.parse.loads] for text), inspect the typed
model, write it back with [`dumps`][urdfkit.write.dumps], and compute poses with ``robot.fk(q)``.
"""

from __future__ import annotations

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
    XacroError,
)
from .kinematics.tree import KinematicTree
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
from .write import dump, dumps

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
    "fix",
    "load",
    "loads",
    "plot",
]
