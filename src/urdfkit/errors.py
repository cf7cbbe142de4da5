"""Diagnostics, the error classes and the warning class of urdfkit.

Every problem urdfkit finds in a document becomes a [`Diagnostic`][urdfkit.errors.Diagnostic]: a stable
code, a severity, the file, the XML line, the element path and a message that says
what was found and what was expected.  Diagnostics are collected on the loaded
robot (``robot.diagnostics``), issued through `warnings` as
[`URDFWarning`][urdfkit.errors.URDFWarning], and carried by [`URDFError`][urdfkit.errors.URDFError]
when loading fails.

The table [`CODES`][urdfkit.errors.CODES] lists every code urdfkit can emit; the documentation's
error table is generated from it.  Errors that are not about a document (a bad
argument, a configuration that cannot be read, a chain that has no DH table) carry a
code from the same table as ``.code``; bad arguments raise
[`BadArgumentError`][urdfkit.errors.BadArgumentError] (a ``ValueError``) everywhere, and the codes
raised by name are the module-level constants below (``CONFIG_COUNT``, ``UNKNOWN_NAME``, ...).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from enum import Enum
from typing import Any

__all__ = [
    "CODES",
    "BadArgumentError",
    "BadArgumentTypeError",
    "Code",
    "Diagnostic",
    "MissingExtraError",
    "NotAnalytic",
    "NotDHExpressible",
    "ResolveError",
    "Severity",
    "URDFError",
    "URDFWarning",
    "UnknownNameError",
    "WriteError",
    "XacroError",
]


class Severity(str, Enum):
    """How bad a diagnostic is.

    ``error`` marks what the reference parser (urdfdom) rejects, ``warning`` what it
    accepts but is suspicious.  ``strict=True`` raises on both.
    """

    ERROR = "error"
    WARNING = "warning"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True, slots=True)
class Code:
    """One entry of the diagnostic-code table.

    Attributes:
        code: The stable identifier, e.g. ``"bad-number"``.
        severity: The severity diagnostics of this code are reported with.
        fatal: True when the default (lenient) policy cannot represent the problem
            and must raise.
        summary: What the code means, in one sentence.
        example: A minimal input that triggers it.
        kinematic_only: For a fatal code: fatal only in what the kinematic structure
            needs (joint type, origin, axis, limit of a movable joint, mimic); elsewhere
            the element is kept as written and loading goes on (see docs/errors.md).
    """

    code: str
    severity: Severity
    fatal: bool
    summary: str
    example: str
    kinematic_only: bool = False


_E = Severity.ERROR
_W = Severity.WARNING

# Codes that raise sites name directly (module-level constants, so a typo is a NameError
# and a test can check that every raised code is in CODES).
BAD_ARGUMENT = "bad-argument"
BAD_ARGUMENT_TYPE = "bad-argument-type"
BAD_ASSIGNMENT = "bad-assignment"
BAD_POSE = "bad-pose"
USAGE = "usage"
CONFIG_SYNTAX = "config-syntax"
CONFIG_COUNT = "config-count"
CONFIG_VALUE = "config-value"
CONFIG_JOINT = "config-joint"
CONFIG_DUPLICATE = "config-duplicate"
UNKNOWN_NAME = "unknown-name"
NOT_DESCENDANT = "not-descendant"
MIMIC_TYPE = "mimic-type"
#: Code of [`NotDHExpressible`][urdfkit.errors.NotDHExpressible] when the chain has no DH form at all.
DH_NOT_EXPRESSIBLE = "dh-not-expressible"
#: Code of [`NotDHExpressible`][urdfkit.errors.NotDHExpressible] when float64 cannot build a table
#: that verifies.
DH_ILL_CONDITIONED = "dh-ill-conditioned"
BAD_DH_TABLE = "bad-dh-table"
#: Code of a transform string (ETS, ``urdfkit.dh.factor``) that cannot be read.
ETS_SYNTAX = "ets-syntax"
#: Code of [`NotAnalytic`][urdfkit.errors.NotAnalytic]: a chain without a closed-form IK.
NOT_ANALYTIC = "not-analytic"
MISSING_EXTRA = "missing-extra"
#: Code of a robot that MJCF cannot express (urdfkit.mjcf).
MJCF_UNSUPPORTED = "mjcf-unsupported"
#: Code of an inertia MuJoCo cannot represent (urdfkit.mjcf).
MJCF_INERTIA = "mjcf-inertia"
DUPLICATE_LINK = "duplicate-link"
DUPLICATE_JOINT = "duplicate-joint"
CYCLE = "cycle"
MISSING_PARENT = "missing-parent"
MISSING_CHILD = "missing-child"
UNRESOLVED_PATH = "unresolved-path"
XACRO_ERROR = "xacro-error"
XACRO_TIMEOUT = "xacro-timeout"
XACRO_MEMORY = "xacro-memory"
XACRO_CRASH = "xacro-crash"
PATH_ESCAPE = "path-escape"
BAD_PATH = "bad-path"
WRITE_FAILED = "write-failed"
UNENCODABLE = "unencodable"
XML_CHAR = "xml-char"
EDIT_NOT_TREE = "edit-not-tree"
EDIT_NAME_CLASH = "edit-name-clash"
REROOT_JOINT = "reroot-joint"

CODES: dict[str, Code] = {
    c.code: c
    for c in (
        # --- document level -------------------------------------------------
        Code("xml-syntax", _E, True, "The text is not well-formed XML.", "<robot><link></robot>"),
        Code("xml-version", _W, False,
             "The XML declaration names an XML version libxml2 does not know; the "
             "document is read as XML 1.0 (tinyxml2, used by urdfdom, ignores it).",
             '<?xml version="0.0"?>'),
        Code("xml-limit", _E, True,
             "The document exceeds a safety limit (size, depth or entity expansion).",
             "a billion-laughs entity bomb"),
        Code("xml-entity", _E, True,
             "The document declares an entity or DTD; urdfkit never expands or fetches them.",
             '<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>'),
        Code("not-robot", _E, True, "The root element is not <robot>.", "<sdf/>"),
        Code("undeclared-prefix", _W, False,
             "A namespace prefix is used without a declaration; it was declared and the "
             "document parsed again.",
             '<limit drake:acceleration="1"/>'),
        Code("bad-version", _E, False,
             "The version attribute is not of the form <int>.<int>; it is read leniently "
             "when it names a supported version, else loading fails.",
             '<robot version="1.0.0">'),
        Code("unsupported-version", _E, True,
             "The URDF version is newer than urdfkit supports (1.0, 1.1, 1.2).",
             '<robot version="2.0">'),
        Code("version-feature", _W, False,
             "A feature of a later URDF version is used in a file that declares an earlier "
             "one; urdfdom silently ignores it, urdfkit keeps it.",
             '<robot version="1.0"> ... <origin quat_xyzw="0 0 0 1"/>'),
        Code("nested-robot", _W, False,
             "A <robot> element inside <robot>; it is kept as an unknown element.",
             "<robot><robot/></robot>"),
        Code("no-links", _E, False, "The robot has no <link> (urdfdom requires one).",
             '<robot name="r"/>'),
        # --- attributes and numbers -----------------------------------------
        Code("missing-attribute", _E, True,
             "A required attribute is missing and has no default.", '<cylinder radius="1"/>',
             True),
        Code("missing-name", _E, True,
             "An element that is looked up by name has no name.", "<link/>"),
        Code("empty-name", _W, False, "A name attribute is empty or missing where urdfdom "
             "does not need it.", '<link name=""/>'),
        Code("unnamed-robot", _E, False, "<robot> has no name; urdfdom rejects it.", "<robot>"),
        Code("bad-number", _E, True,
             "An attribute that must hold numbers holds something else.", 'xyz="1,5 0 0"',
             True),
        Code("bad-count", _E, True,
             "A vector attribute holds the wrong number of values.", 'xyz="1 0"', True),
        Code("non-finite", _W, False, "A number is NaN or infinite.", 'radius="inf"'),
        Code("tab-separator", _W, False,
             "Numbers are separated by a tab or newline character reference; urdfdom splits "
             "on spaces only and rejects them.",
             'xyz="0&#9;0 1"'),
        Code("unknown-joint-type", _E, True,
             "The joint type is not one of revolute, continuous, prismatic, fixed, floating, "
             "planar.",
             '<joint type="hinge">'),
        Code("joint-type-case", _E, False,
             "The joint type is a known type written with different letter case.",
             '<joint type="Revolute">'),
        # --- duplicates --------------------------------------------------------
        Code("duplicate-link", _E, True, "Two links share a name.", '<link name="a"/><link name="a"/>'),
        Code("duplicate-joint", _E, True, "Two joints share a name.", "two <joint name=\"j\">"),
        Code("duplicate-material", _E, False,
             "Two top-level materials share a name; the first is used.",
             "two <material name=\"red\">"),
        Code("stray-text", _W, False,
             "Text inside an element that holds only elements (a leftover of hand editing); "
             "it is kept and written back in place.",
             '<link name="a">name="x"><visual>...'),
        Code("unknown-element", _W, False,
             "An element of URDF holds a plain element URDF does not know there (a typo such "
             "as <orgin>); it is kept and written back, and the message suggests the known "
             "name closest to it.",
             '<joint ...><orgin xyz="1 0 0"/>'),
        Code("unknown-attribute", _W, False,
             "An element of URDF has a plain attribute URDF does not know there (a typo such "
             "as xzy=); it is kept and written back, and the message suggests the known name "
             "closest to it.",
             '<origin xzy="1 0 0"/>'),
        Code("duplicate-element", _W, False,
             "An element that may appear once appears again; the first is used and the rest "
             "kept as unknown elements.",
             "two <origin> in one joint"),
        # --- links, geometry, materials -------------------------------------
        Code("empty-geometry", _E, False,
             "<geometry> has no shape; urdfdom drops the visual or collision.", "<geometry/>"),
        Code("missing-geometry", _E, False,
             "A visual or collision has no <geometry>.", "<visual/>"),
        Code("unknown-geometry", _E, False,
             "<geometry> holds an element that is not a shape; it is kept as unknown.",
             "<geometry><cone/></geometry>"),
        Code("bad-size", _W, False,
             "A geometry size is zero or negative.", '<sphere radius="-1"/>'),
        Code("bad-scale", _W, False, "A mesh scale has a zero factor (a negative one mirrors "
             "the mesh and is fine).", 'scale="0 1 1"'),
        Code("missing-filename", _E, False, "A mesh has no filename.", "<mesh/>"),
        Code("empty-texture", _W, False,
             "A <texture> has no filename; urdfdom ignores it.", "<texture/>"),
        Code("bad-rgba", _W, False,
             "An rgba colour does not hold four values in [0, 1]; urdfdom turns a 3-value "
             "colour into black.",
             'rgba="1 0 0"'),
        Code("material-undefined", _W, False,
             "A visual names a material that no top-level material defines and that has no "
             "inline colour or texture.",
             '<material name="steel"/>'),
        Code("material-unnamed", _E, False,
             "A material has no name; urdfdom rejects a visual's unnamed material.",
             "<material><color rgba=\"1 0 0 1\"/></material>"),
        Code("material-empty", _E, False,
             "A top-level material has neither colour nor texture.", '<material name="m"/>'),
        Code("bad-mass", _W, False, "The mass is negative.", '<mass value="-1"/>'),
        Code("bad-inertia", _W, False,
             "The inertia matrix is not positive semi-definite or breaks the triangle "
             "inequality.",
             '<inertia ixx="-1" .../>'),
        Code("incomplete-inertial", _E, False,
             "<inertial> lacks <mass>, <inertia> or one of the six inertia terms; urdfdom "
             "rejects it (and drops the link's visuals).",
             "<inertial><mass value=\"1\"/></inertial>"),
        # --- joints ------------------------------------------------------------
        Code("missing-limit", _E, False,
             "A revolute or prismatic joint has no <limit>.", '<joint type="revolute">'),
        Code("limit-effort", _W, False,
             "<limit> lacks effort or velocity; urdfdom rejects the file, the spec's XSD "
             "gives no default.",
             '<limit lower="0" upper="1"/>'),
        Code("limit-order", _W, False, "A joint's lower limit exceeds its upper limit.",
             '<limit lower="1" upper="-1" .../>'),
        Code("bad-limit", _W, False, "A limit effort, velocity or acceleration is negative.",
             '<limit effort="-1" .../>'),
        Code("empty-dynamics", _W, False,
             "<dynamics/> with neither damping nor friction; urdfdom rejects it, both default "
             "to 0.",
             "<dynamics/>"),
        Code("safety-k-velocity", _E, False,
             "<safety_controller> lacks k_velocity, which urdfdom requires.",
             '<safety_controller k_position="1"/>'),
        Code("axis-missing-xyz", _W, False,
             "<axis/> has no xyz; urdfkit uses (1, 0, 0) as the spec says, urdfdom uses "
             "(0, 0, 0).",
             "<axis/>"),
        Code("zero-axis", _W, False, "A joint axis is the zero vector.", '<axis xyz="0 0 0"/>'),
        Code("non-unit-axis", _W, False,
             "A joint axis is not a unit vector; urdfkit normalizes it for kinematics.",
             '<axis xyz="0 0 2"/>'),
        Code("rpy-and-quat", _E, False,
             "An origin gives both rpy and quat_xyzw; quat_xyzw is used.",
             '<origin rpy="0 0 0" quat_xyzw="0 0 0 1"/>'),
        Code("missing-parent", _E, False, "A joint has no parent link.", "<joint> without <parent>"),
        Code("missing-child", _E, False, "A joint has no child link.", "<joint> without <child>"),
        # --- references and topology -------------------------------------------
        Code("unknown-link", _E, False,
             "A joint names a link the document does not define (a fragment).",
             '<parent link="elsewhere"/>'),
        Code("multiple-roots", _E, False,
             "More than one link has no parent joint.", "two unconnected links"),
        Code("no-root", _E, False, "Every link has a parent joint: the links form a cycle.",
             "a->b, b->a"),
        Code("two-parents", _W, False,
             "A link is the child of more than one joint; urdfdom keeps the last by name.",
             "j1: a->c, j2: b->c"),
        Code("cycle", _W, False, "Joints form a cycle not connected to the root.",
             "root r, and b->c, c->b"),
        Code("self-loop", _W, False, "A joint's parent and child are the same link.",
             '<parent link="a"/><child link="a"/>'),
        Code("mimic-missing", _W, False,
             "A mimic names a joint the document lacks; the joint moves on its own.",
             '<mimic joint="nowhere"/>'),
        Code("mimic-self", _W, False, "A joint mimics itself; it moves on its own.",
             '<joint name="j"><mimic joint="j"/>'),
        Code("mimic-cycle", _W, False,
             "Mimic joints follow each other in a cycle; the cycle is broken.",
             "a mimics b, b mimics a"),
        Code("mimic-fixed", _W, False, "A joint mimics a fixed joint (value always 0).",
             "mimic of a fixed joint"),
        Code("transmission-joint", _W, False,
             "A transmission names a joint the document lacks.", '<joint name="nowhere"/>'),
        Code("gazebo-reference", _W, False,
             "A <gazebo reference> names neither a link nor a joint.",
             '<gazebo reference="nowhere">'),
        # --- DH extraction (raised by robot.dh, never found in a document) -------
        Code(DH_NOT_EXPRESSIBLE, _E, True,
             "The chain has no Denavit-Hartenberg form (a planar, floating or mimic joint, "
             "a zero axis, no movable joint, or no serial chain from base to tip).",
             'robot.dh() through <joint type="planar">'),
        Code(DH_ILL_CONDITIONED, _E, True,
             "Two consecutive joint axes are so nearly parallel that no DH table passes the "
             "1e-9 FK check in float64; the error names them, their angle and the snap "
             "value that makes them parallel.",
             'robot.dh() with rpy="0 1e-8 0" between parallel axes 0.5 m apart'),
        Code(NOT_ANALYTIC, _E, True,
             "A chain has no closed-form inverse kinematics (not six revolute joints, or "
             "neither a spherical wrist nor three parallel axes in its DH table).",
             'urdfkit.ik.analytic(panda)'),
        # --- files -------------------------------------------------------------
        Code("unresolved-path", _E, False,
             "A mesh or texture filename does not resolve to an existing file.",
             'filename="package://pkg/missing.stl"'),
        Code(PATH_ESCAPE, _E, False,
             "A package:// filename resolves outside its package's folder (through .., "
             "%2e%2e, an absolute rest or a symlink); it is not resolved.",
             'filename="package://pkg/../../etc/passwd"'),
        Code(BAD_PATH, _E, False,
             "A mesh or texture filename cannot name a file (a component longer than 255 "
             "bytes, a NUL character, an empty package name); it is not resolved.",
             'filename="package://pkg/aaaa...(300 a).stl"'),
        Code("xacro-error", _E, True, "xacro failed to expand the file.", "<xacro:undefined/>"),
        Code(XACRO_TIMEOUT, _E, True,
             "xacro expansion ran longer than its wall-clock limit (xacro_timeout=, "
             "default 30 s) and its worker process was killed.",
             "${10**10**10}, or an include of a named pipe"),
        Code(XACRO_MEMORY, _E, True,
             "xacro expansion needed more memory than its limit (xacro_memory=, default "
             "1 GiB of address space) and was stopped.",
             "${'x' * 10**10}"),
        Code(XACRO_CRASH, _E, True,
             "The worker process expanding a xacro file died (killed, or the interpreter "
             "crashed).",
             "a ${...} that reaches os.abort()"),
        Code("xacro-warning", _W, False,
             "xacro printed a warning or message while expanding the file.",
             '<xacro:property name="pi" value="3"/> (redefines a global symbol)'),
        # --- arguments, configurations, kinematics, DH (raised, never collected) ----
        Code(BAD_ARGUMENT, _E, True,
             "An argument of a urdfkit function or command has a value outside its domain.",
             'extract_dh(robot, convention="craig")'),
        Code(BAD_ARGUMENT_TYPE, _E, True,
             "An argument of a urdfkit function has the wrong type (also a TypeError).",
             "loads(42)"),
        Code(BAD_ASSIGNMENT, _E, True,
             "A NAME=VALUE or NAME:=VALUE item lacks its separator or its name.",
             "urdfkit fk arm.xacro prefix"),
        Code(BAD_POSE, _E, True, "An array that must hold 4x4 poses has another shape.",
             "to_se3(np.eye(3))"),
        Code(USAGE, _E, True, "Command-line options that do not go together, or an option "
             "value out of range.", "urdfkit dh arm.urdf --tol 0"),
        Code(CONFIG_SYNTAX, _E, True,
             "A configuration written as text cannot be read (not a number or a pi "
             "expression, unbalanced parentheses, deg on a length, values and "
             "name=value mixed).",
             "--q 0,pi**2"),
        Code(ETS_SYNTAX, _E, True,
             "An elementary-transform string (ETS, as dh.factor and dh --ets read it) "
             "cannot be read: an unknown transform or name, a missing parenthesis, a "
             "joint variable that is not a plain +-q or appears where it cannot.",
             "Rz(q1) Tq(1)"),
        Code(CONFIG_COUNT, _E, True,
             "A configuration has the wrong number of values (or array shape) for the "
             "robot's joint order.", "--q 0 for a 2-DoF robot"),
        Code(CONFIG_VALUE, _E, True,
             "A configuration value is NaN or infinite, or divides by zero.", "--q nan,0"),
        Code(CONFIG_JOINT, _E, True,
             "A configuration gives a value to a joint that takes none (fixed, mimic).",
             "--q tool=1 (a fixed joint)"),
        Code(CONFIG_DUPLICATE, _E, True, "A configuration names a joint twice.",
             "--q q1=0,q1=1"),
        Code(UNKNOWN_NAME, _E, True,
             "A link, joint or material name that the robot does not have (also a KeyError).",
             'robot.fk(q, link="nowhere")'),
        Code(NOT_DESCENDANT, _E, True,
             "A chain was asked for from a link to one that is not below it.",
             "tree.chain(base=tip, tip=base)"),
        Code(MIMIC_TYPE, _E, True,
             "A mimic joint, or the joint it follows, is not revolute, continuous or "
             "prismatic, so kinematics cannot use it.",
             '<joint type="planar"><mimic joint="q1"/>'),
        Code(BAD_DH_TABLE, _E, True, "A DH table (JSON or mapping) is malformed.",
             '{"rows": [{"type": "X"}]}'),
        Code(MISSING_EXTRA, _E, True,
             "An optional dependency is not installed (also an ImportError).",
             "plot() without matplotlib"),
        Code(WRITE_FAILED, _E, True,
             "A file could not be written (disk full, file too large, no permission, no "
             "such folder); the file that was there is left as it was (also an OSError).",
             "dump(robot, '/full-disk/arm.urdf')"),
        Code(UNENCODABLE, _E, True,
             "Text to be written holds a character its encoding cannot hold (a lone "
             "surrogate from a non-UTF-8 argument); nothing is written.",
             "dump(robot with name '\\udcff', 'arm.urdf')"),
        Code(XML_CHAR, _E, True,
             "A name, attribute or text to be written holds a character XML 1.0 cannot hold "
             "(a control character, U+FFFE, U+FFFF, a lone surrogate); nothing is written.",
             "dumps(robot with a link named 'a\\x01')"),
        # --- editing (raised by the operations of urdfkit.edit) -------------------
        Code(EDIT_NOT_TREE, _E, True,
             "An editing operation needs a kinematic tree (one root, one parent joint per "
             "link, joints naming defined links, unique names) and the robot is not one.",
             "robot.reroot(link) on a robot with two root links"),
        Code(EDIT_NAME_CLASH, _E, True,
             "An edit would give two links, two joints or two materials the same name.",
             'robot.attach(robot, "tool") without a prefix'),
        Code(REROOT_JOINT, _E, True,
             "reroot would reverse a planar or floating joint, whose inverse motion has "
             "other coordinates than the motion.",
             'robot.reroot(link) through <joint type="floating">'),
        # --- MJCF export (urdfkit.mjcf) -------------------------------------------
        Code(MJCF_UNSUPPORTED, _E, True,
             "The robot has something MJCF cannot express (a kinematic loop, a joint whose "
             "motion is not a sequence of slides and hinges), or MuJoCo cannot compile the "
             "MJCF given to verify.",
             "to_mjcf() of a link that is the child of two joints"),
        Code(MJCF_INERTIA, _E, True,
             "A link's inertia is not physical (negative mass, or principal moments that "
             "break A + B >= C), which MuJoCo refuses; raised unless inertia='balance', "
             "which reports the change instead.",
             '<inertia ixx="1" iyy="1" izz="3" .../> in to_mjcf()'),
        Code("mjcf-dropped", _W, False,
             "Something the MJCF cannot carry (a <gazebo> block, a transmission, a texture, "
             "a velocity limit, a safety controller) was left out of the conversion.",
             "to_mjcf() of a robot with <gazebo> plugins"),
        Code("mjcf-mesh", _W, False,
             "A mesh was left out of the conversion: it does not resolve, or it is in a "
             "format MuJoCo cannot read and could not be converted to STL.",
             "to_mjcf() of a .dae mesh without meshdir"),
        Code("mjcf-massless", _W, False,
             "A moving link has no mass (or no rotational inertia) with the links welded to "
             "it, which MuJoCo refuses; the conversion gives it 1e-12 kg and 1e-12 kg·m².",
             "to_mjcf() of a massless link between two revolute joints"),
    )
}
"""Every diagnostic code urdfkit emits, keyed by code (the table on the "Errors and
policies" page lists them)."""

RAISED_CODES: frozenset[str] = frozenset({
    BAD_ARGUMENT, BAD_ARGUMENT_TYPE, BAD_ASSIGNMENT, BAD_POSE, USAGE, CONFIG_SYNTAX,
    CONFIG_COUNT, CONFIG_VALUE, CONFIG_JOINT, CONFIG_DUPLICATE, UNKNOWN_NAME,
    NOT_DESCENDANT, MIMIC_TYPE, DH_NOT_EXPRESSIBLE, DH_ILL_CONDITIONED, BAD_DH_TABLE,
    MISSING_EXTRA, ETS_SYNTAX, WRITE_FAILED, UNENCODABLE, XML_CHAR,
    EDIT_NOT_TREE, EDIT_NAME_CLASH, REROOT_JOINT, MJCF_UNSUPPORTED, NOT_ANALYTIC,
})
"""Codes of errors raised for an argument or a use of a robot (a configuration, a name,
a DH chain, a missing extra); they are never collected as a document's diagnostics."""


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One problem found in a document.

    Attributes:
        code: Stable identifier from [`CODES`][urdfkit.errors.CODES].
        severity: ``error`` or ``warning``.
        message: What was found and what was expected.
        file: The file name (``<string>`` for text input).
        line: The 1-based XML line, when known.
        path: The element path, e.g. ``/robot/joint[@name='q2']/origin/@xyz``.
        kept: True when the element at fault was kept as written (its container's
            unknown content) and loading went on, so a code that is fatal in what the
            kinematics needs is not fatal here.
    """

    code: str
    severity: Severity
    message: str
    file: str = "<string>"
    line: int | None = None
    path: str = ""
    kept: bool = False

    @property
    def fatal(self) -> bool:
        """Whether the lenient policy must raise on this diagnostic."""
        if self.kept:
            return False
        entry = CODES.get(self.code)
        return entry.fatal if entry is not None else self.severity is Severity.ERROR

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line is not None else self.file
        at = f"{self.path}: " if self.path else ""
        return f"{where}: {self.severity.value}: [{self.code}] {at}{self.message}"


class URDFWarning(UserWarning):
    """Issued for each diagnostic of a document that loads.

    Filter it like any warning, e.g. ``warnings.simplefilter("ignore", URDFWarning)``.
    The diagnostic is available as ``.diagnostic``.
    """

    def __init__(self, diagnostic: Diagnostic) -> None:
        super().__init__(str(diagnostic))
        self.diagnostic = diagnostic


class URDFError(ValueError):
    """A document could not be loaded or used.

    Carries every diagnostic found (``.diagnostics``), not only the first; ``str()``
    lists them, one compiler-style line each, so the first line names file and line.
    ``.code`` is the code from [`CODES`][urdfkit.errors.CODES]: the one given, else the first
    diagnostic's, else the class's own (``UnknownNameError`` is ``unknown-name``).
    """

    #: The code of errors of this class raised without one (None: must be given).
    default_code: str | None = None

    def __init__(self, message: str | None = None, diagnostics: tuple[Diagnostic, ...] = (),
                 *, code: str | None = None) -> None:
        self.diagnostics = tuple(diagnostics)
        self._code = code
        if message is None:
            message = "\n".join(str(d) for d in self.diagnostics) or "invalid URDF"
        super().__init__(message)

    def __reduce__(self) -> tuple[Any, ...]:
        # Subclasses' __init__ take other arguments than ``args`` holds (UnknownNameError
        # takes a kind, a name and the known names): rebuild without calling __init__, from
        # the message and the attributes, so every subclass pickles as it is.
        return (_rebuild_error, (type(self), self.args, dict(self.__dict__)))

    @property
    def diagnostic(self) -> Diagnostic | None:
        """The first diagnostic, if any."""
        return self.diagnostics[0] if self.diagnostics else None

    @property
    def code(self) -> str | None:
        """The code of this error in [`CODES`][urdfkit.errors.CODES] (None only for an uncoded error)."""
        if self._code is not None:
            return self._code
        if self.diagnostics:
            return self.diagnostics[0].code
        return self.default_code


def _rebuild_error(cls: type[URDFError], args: tuple[Any, ...], state: dict[str, Any]
                   ) -> URDFError:
    """An unpickled urdfkit error (see ``URDFError.__reduce__``)."""
    err = cls.__new__(cls, *args)
    err.args = args
    err.__dict__.update(state)
    return err


class BadArgumentError(URDFError):
    """An argument of a urdfkit function or command is wrong: a configuration that does
    not fit the robot, an unknown name, an option out of range.

    A ``ValueError`` (through [`URDFError`][urdfkit.errors.URDFError]); ``.code`` says which problem it is,
    e.g. ``config-count``.  The command line exits 2 on it.
    """

    default_code = BAD_ARGUMENT

    def __init__(self, message: str, *, code: str) -> None:
        super().__init__(message, code=code)


class BadArgumentTypeError(BadArgumentError, TypeError):
    """An argument has the wrong type; also a ``TypeError``, as Python's own are."""

    default_code = BAD_ARGUMENT_TYPE


class MissingExtraError(URDFError, ImportError):
    """An optional dependency (an extra such as ``plot`` or ``rtb``) is not installed;
    also an ``ImportError``."""

    default_code = MISSING_EXTRA

    def __init__(self, message: str) -> None:
        super().__init__(message, code=MISSING_EXTRA)


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """``"; did you mean 'a', 'b'?"`` for the up to three names of ``known`` closest to
    ``name`` (difflib's ratio, cutoff 0.6), or ``""``: the one suggestion helper that
    lookups, diagnostics and the command line share.

    A name that still holds xacro template text (``wheel_{side}_joint``, ``${prefix}x``)
    is a file that was not expanded, not a typo: it gets no suggestion (and costs no
    search, which over a few hundred names takes milliseconds)."""
    if "{" in name and "}" in name:
        return ""
    close = close_names(name, known, 3)
    return f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""


def close_names(name: str, known: Iterable[str], n: int = 3) -> list[str]:
    """The up to ``n`` names of ``known`` closest to ``name``, best first (difflib's
    ratio, cutoff 0.6): what every suggestion of urdfkit is drawn from."""
    import difflib

    return difflib.get_close_matches(name, list(known), n=n, cutoff=0.6)


#: The packages each optional extra of urdfkit installs (pyproject.toml's extras).
EXTRA_PACKAGES: dict[str, str] = {
    "xacro": "xacro",
    "plot": "matplotlib",
    "mesh": "trimesh pycollada",
    "rtb": "roboticstoolbox-python",
    "mujoco": "mujoco",
    "view": "viser trimesh pycollada",
    "dask": "dask distributed",
}


def install_hint(extra: str) -> str:
    """How to install an extra's packages, in a form that works both from PyPI and from
    a source tree: ``pip install xacro (or, in a urdfkit source tree,
    pip install -e '.[xacro]')``."""
    return (f"pip install {EXTRA_PACKAGES[extra]} (or, in a urdfkit source tree, "
            f"pip install -e '.[{extra}]')")


class UnknownNameError(BadArgumentError, KeyError):
    """A link, joint or material name that the robot does not have."""

    default_code = UNKNOWN_NAME

    def __init__(self, kind: str, name: str, known: list[str] | tuple[str, ...],
                 context: str = "") -> None:
        self.kind = kind
        self.name = name
        hint = did_you_mean(name, known)
        where = f"{context}: " if context else ""
        super().__init__(f"{where}no {kind} named {name!r}{hint}", code=UNKNOWN_NAME)

    def __str__(self) -> str:  # KeyError would repr() the message otherwise
        return str(self.args[0])


class ResolveError(URDFError):
    """A ``package://``, ``file://`` or relative path that does not resolve.

    ``.tried`` lists every place that was looked at.  ``.code`` is ``unresolved-path``,
    ``path-escape`` (a ``package://`` path that leaves its package) or ``bad-path`` (a
    name no file system holds).
    """

    default_code = UNRESOLVED_PATH

    def __init__(self, message: str, tried: tuple[str, ...] = (),
                 diagnostics: tuple[Diagnostic, ...] = (), *,
                 code: str = UNRESOLVED_PATH) -> None:
        self.tried = tried
        super().__init__(message, diagnostics, code=code)


class WriteError(URDFError, OSError):
    """A file could not be written, or the text for it could not be encoded.

    Also an ``OSError``.  urdfkit writes through a temporary file renamed over the
    target, so when this is raised the target holds what it held before.  ``.code`` is
    ``write-failed``, ``unencodable`` or ``xml-char``; ``.filename`` is the target.
    """

    default_code = WRITE_FAILED

    def __init__(self, message: str, *, code: str = WRITE_FAILED,
                 filename: str | None = None) -> None:
        super().__init__(message, code=code)
        self.filename = filename

    def __str__(self) -> str:  # OSError would format its own (errno, strerror)
        return str(self.args[0])

    def __reduce__(self) -> tuple[type[WriteError], tuple[str], dict[str, object]]:
        return (type(self), (str(self.args[0]),), {"_code": self._code,
                                                    "filename": self.filename})


class XacroError(URDFError):
    """xacro could not expand a file (or the ``xacro`` extra is missing)."""

    default_code = XACRO_ERROR


class NotDHExpressible(URDFError):
    """A chain cannot be written as a Denavit-Hartenberg table.

    Attributes:
        reason: Why, in words.
        joint: The joint at fault, or None.
        code: ``"dh-not-expressible"`` (no DH form) or ``"dh-ill-conditioned"``
            (nearly parallel axes: no table passes the FK check in float64).
        joints: The two consecutive joints whose axes are to blame, or None.
        angle: How far their axes are from parallel or anti-parallel (rad), or None.
        snap: A ``snap`` value that makes the chain expressible, or None if none
            was found.
        fk_change: What that snap does to the FK: (max tip position change (m),
            max tip rotation change (rad)) over the verification configurations.
    """

    default_code = DH_NOT_EXPRESSIBLE

    def __init__(self, reason: str, joint: str | None = None,
                 diagnostics: tuple[Diagnostic, ...] = (),
                 joints: tuple[str, str] | None = None, angle: float | None = None,
                 snap: float | None = None, fk_change: tuple[float, float] | None = None,
                 code: str = DH_NOT_EXPRESSIBLE) -> None:
        self.reason = reason
        self.joint = joint
        self.joints = joints
        self.angle = angle
        self.snap = snap
        self.fk_change = fk_change
        text = f"joint {joint!r}: {reason}" if joint else reason
        extra = []
        if joints is not None:
            extra.append(f"joints {joints[0]!r} and {joints[1]!r}")
        if angle is not None:
            extra.append(f"angle {angle:.3g} rad")
        if snap is not None:
            move = ("" if fk_change is None else
                    f", which moves the tip by up to {fk_change[0]:.2g} m and "
                    f"{fk_change[1]:.2g} rad")
            extra.append(f"snap={snap:g} makes it expressible{move}")
        elif code == DH_ILL_CONDITIONED:
            extra.append("no snap value up to 0.01 makes it expressible")
        tail = f" [{'; '.join(extra)}]" if extra else ""
        super().__init__(f"not DH-expressible: {text}{tail}", diagnostics, code=code)

    def __reduce__(self) -> tuple[type[NotDHExpressible], tuple[object, ...]]:
        # The default would call NotDHExpressible(message) and prefix it a second time.
        return (type(self), (self.reason, self.joint, self.diagnostics, self.joints,
                             self.angle, self.snap, self.fk_change, self.code))


class NotAnalytic(URDFError):
    """A chain has no closed-form inverse kinematics; the message says why (use the
    numeric solver, ``robot.ik``, instead)."""

    default_code = NOT_ANALYTIC
