"""One error system: every ``raise`` in urdfkit raises a coded urdfkit error.

An AST walk over ``src/urdfkit`` finds every ``raise`` statement and accepts it only if it
raises a :class:`~urdfkit.errors.URDFError` subclass whose code is a module-level
constant (or a literal) in ``CODES``, re-raises, or is on the short allowlist below with
its reason.  Then behavioural tests check that a sample of the converted raises give the
documented class and code.
"""

from __future__ import annotations

import ast
import builtins
import importlib
import inspect
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_type_hints

import numpy as np
import pytest

import urdfkit
from conftest import EXAMPLES
from urdfkit import errors
from urdfkit.errors import (
    CODES,
    BadArgumentError,
    BadArgumentTypeError,
    MissingExtraError,
    NotDHExpressible,
    UnknownNameError,
    URDFError,
)

SRC = Path(urdfkit.__file__).resolve().parent
DOCS = Path(__file__).resolve().parents[1] / "docs"

#: (module, raised name) -> why it may raise something that is not a coded urdfkit error.
ALLOWED: dict[tuple[str, str], str] = {
    ("testing", "AssertionError"): "pytest helpers: an assertion failure is their contract",
    ("parse._construct", "TypeError"): "guards urdfkit's own dataclass definitions at import "
                                 "time; no user input reaches it",
    ("parse._reader", "ValueError"): "caught a few lines below in the same function and reported "
                               "as bad-number",
    ("parse._xacro_child", "_PackageNotFound"): "raised inside xacro's $(find) callback in the "
                                          "xacro worker process; reported as xacro-error",
    ("parse._xacro", "_Died"): "signals between the worker's reader and _run, which turns each "
                               "into a XacroError (xacro-crash)",
    ("parse._xacro", "_Timeout"): "the same, turned into xacro-timeout",
    ("parse._xacro", "_TooBig"): "the same, turned into xacro-memory",
    ("parse._xacro", "_CannotStart"): "the same, turned into xacro-crash",
    ("_preserve", "_Unreadable"): "the format-preserving writer's internal signal that the "
                                  "text cannot be reused; caught in the module, which then "
                                  "writes canonically",
    ("model.raw", "FrozenInstanceError"): "RawElement refuses assignment as the frozen dataclasses "
                                      "do: the same class, so one except clause catches both",
}

USED: set[tuple[str, str]] = set()

#: Methods that report a diagnostic and return the exception to raise; the first
#: argument is the code.
REPORTERS = {"fatal"}


@dataclass
class Problem:
    where: str
    why: str

    def __str__(self) -> str:
        return f"{self.where}: {self.why}"


def _modules() -> list[tuple[str, Path]]:
    """(dotted name below urdfkit, path) of every module but ``__main__``."""
    out = []
    for p in SRC.rglob("*.py"):
        parts = list(p.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        if parts and parts != ["__main__"]:
            out.append((".".join(parts), p))
    return sorted(out)


def _code_value(node: ast.expr, module: Any, caught: set[str]) -> list[str] | None:
    """The codes a ``code=`` expression can take, or None when it is not a constant."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return [node.value]
    if isinstance(node, ast.Name):
        if node.id.isupper() and hasattr(errors, node.id) and getattr(module, node.id, None) \
                is getattr(errors, node.id):
            return [getattr(errors, node.id)]
        return None
    if isinstance(node, ast.IfExp):
        a, b = _code_value(node.body, module, caught), _code_value(node.orelse, module, caught)
        return None if a is None or b is None else a + b
    if isinstance(node, ast.BoolOp):  # err.code or FALLBACK
        parts = [_code_value(v, module, caught) for v in node.values]
        return None if any(p is None for p in parts) else [c for p in parts for c in p or []]
    if isinstance(node, ast.Attribute) and node.attr == "code" and \
            isinstance(node.value, ast.Name) and node.value.id in caught:
        return []  # the code of a caught urdfkit error, carried on with more context
    return None


def _lookup(module: Any, name: str) -> Any:
    return getattr(module, name, getattr(builtins, name, None))


def _urdf_class(node: ast.expr, module: Any) -> type | None:
    obj: Any = None
    if isinstance(node, ast.Name):
        obj = _lookup(module, node.id)
    elif isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
        obj = getattr(getattr(module, node.value.id, None), node.attr, None)
    return obj if isinstance(obj, type) and issubclass(obj, URDFError) else None


class _Walker(ast.NodeVisitor):
    def __init__(self, name: str, module: Any) -> None:
        self.name = name
        self.module = module
        self.problems: list[Problem] = []
        self.codes: set[str] = set()
        self.raises = 0
        self.caught: list[set[str]] = [set()]

    def visit_ExceptHandler(self, node: ast.ExceptHandler) -> None:
        names: set[str] = set()
        types = node.type.elts if isinstance(node.type, ast.Tuple) else [node.type]
        if node.name and all(t is not None and _urdf_class(t, self.module) for t in types):
            names.add(node.name)
        self.caught.append(self.caught[-1] | names)
        self.generic_visit(node)
        self.caught.pop()

    def visit_Raise(self, node: ast.Raise) -> None:
        self.raises += 1
        where = f"{self.name}.py:{node.lineno}"
        why = self._check(node)
        if why:
            self.problems.append(Problem(where, why))
        self.generic_visit(node)

    def _check(self, node: ast.Raise) -> str | None:
        exc = node.exc
        caught = self.caught[-1]
        if exc is None:
            return None  # bare re-raise
        if isinstance(exc, ast.Name) and not isinstance(_lookup(self.module, exc.id), type):
            return None if exc.id in caught else f"raises the variable {exc.id!r}"
        if not isinstance(exc, ast.Call):  # a class raised without arguments
            raised = ast.unparse(exc).split(".")[-1]
            if (self.name, raised) in ALLOWED:
                USED.add((self.name, raised))
                return None
            cls = _urdf_class(exc, self.module)
            if cls is not None and cls.default_code is not None:
                self.codes.add(cls.default_code)
                return None
            return f"raises {raised}, not a coded urdfkit error"
        func = exc.func
        if isinstance(func, ast.Attribute) and func.attr in REPORTERS:
            codes = _code_value(exc.args[0], self.module, caught) if exc.args else None
            if not codes:
                return f"{ast.unparse(func)}() without a constant code"
            self.codes.update(codes)
            return None
        cls = _urdf_class(func, self.module)
        if cls is None:
            target = getattr(self.module, func.id, None) if isinstance(func, ast.Name) else None
            if inspect.isfunction(target):
                ret = get_type_hints(target).get("return")
                if isinstance(ret, type) and issubclass(ret, URDFError) and ret.default_code:
                    self.codes.add(ret.default_code)
                    return None
            raised = ast.unparse(func).split(".")[-1]
            if (self.name, raised) in ALLOWED:
                USED.add((self.name, raised))
                return None
            return f"raises {raised}, not a coded urdfkit error"
        kw = {k.arg: k.value for k in exc.keywords}
        if "code" in kw:
            codes = _code_value(kw["code"], self.module, caught)
            if codes is None:
                return f"{cls.__name__}(code={ast.unparse(kw['code'])}) is not a code constant"
            self.codes.update(codes)
            return None
        if "diagnostics" in kw or (cls is URDFError and len(exc.args) >= 2):
            return None  # the codes are on the diagnostics, which the reporter made
        if cls.default_code is not None and "code" not in [
                p.name for p in inspect.signature(cls).parameters.values()
                if p.kind is p.KEYWORD_ONLY and p.default is p.empty]:
            self.codes.add(cls.default_code)  # e.g. UnknownNameError: unknown-name
            return None
        return f"{cls.__name__}(...) without code="


def _walk_all() -> tuple[list[Problem], set[str], int]:
    problems: list[Problem] = []
    codes: set[str] = set()
    total = 0
    for name, path in _modules():
        module = importlib.import_module(f"urdfkit.{name}")
        walker = _Walker(name, module)
        walker.visit(ast.parse(path.read_text(encoding="utf-8"), str(path)))
        problems += walker.problems
        codes |= walker.codes
        total += walker.raises
    return problems, codes, total


def test_every_raise_is_a_coded_urdfkit_error() -> None:
    problems, _, total = _walk_all()
    assert total > 100  # the walk really sees the package's raises
    assert not problems, "\n".join(map(str, problems))
    assert set(ALLOWED) == USED, f"stale allowlist entries: {set(ALLOWED) - USED}"


def test_every_raised_code_is_in_codes() -> None:
    _, codes, _ = _walk_all()
    assert {"config-count", "unknown-name", "bad-number", "dh-not-expressible"} <= codes
    assert codes <= set(CODES), sorted(codes - set(CODES))


def test_the_walk_rejects_what_it_should(tmp_path: Path) -> None:
    """The checker itself: free-text and run-time-built codes are refused."""
    src = (
        "from urdfkit.errors import URDFError, BadArgumentError, CONFIG_COUNT\n"
        "def f(x):\n"
        "    if x == 1:\n"
        "        raise ValueError('free text')\n"
        "    if x == 2:\n"
        "        raise URDFError('no code')\n"
        "    if x == 3:\n"
        "        raise BadArgumentError('built', code=f'config-{x}')\n"
        "    raise BadArgumentError('fine', code=CONFIG_COUNT)\n")
    ns: dict[str, Any] = {}
    exec(compile(src, "fake.py", "exec"), ns)  # the module namespace the walker resolves in
    fake = type(sys)("fake")
    fake.__dict__.update(ns)
    walker = _Walker("fake", fake)
    walker.visit(ast.parse(src))
    assert [p.where for p in walker.problems] == ["fake.py:4", "fake.py:6", "fake.py:8"]
    assert walker.codes == {"config-count"}


def test_raised_code_constants_are_module_level_in_errors() -> None:
    consts = {k: v for k, v in vars(errors).items()
              if k.isupper() and not k.startswith("_") and type(v) is str}
    assert consts, "errors.py defines its codes as constants"
    assert set(consts.values()) <= set(CODES), sorted(set(consts.values()) - set(CODES))
    assert set(consts.values()) >= errors.RAISED_CODES
    for c in ("BadArgumentError", "BadArgumentTypeError", "MissingExtraError"):
        assert c in urdfkit.__all__ and c in errors.__all__


def test_every_code_is_in_the_generated_docs_table() -> None:
    sys.path.insert(0, str(DOCS))
    try:
        import _gen_codes
    finally:
        sys.path.remove(str(DOCS))
    table = _gen_codes.table()
    for code in CODES:
        assert f"| `{code}` |" in table, code
    md = (DOCS / "errors.md").read_text(encoding="utf-8")
    assert table in md, "docs/errors.md is stale: run python docs/_gen_codes.py"


# -- the classes keep their bases -------------------------------------------------------

def test_class_hierarchy_keeps_users_except_clauses() -> None:
    assert issubclass(BadArgumentError, ValueError) and issubclass(BadArgumentError, URDFError)
    assert issubclass(UnknownNameError, KeyError) and issubclass(UnknownNameError, URDFError)
    assert issubclass(UnknownNameError, BadArgumentError)
    assert issubclass(BadArgumentTypeError, TypeError)
    assert issubclass(MissingExtraError, ImportError) and issubclass(MissingExtraError, URDFError)
    assert issubclass(NotDHExpressible, URDFError)


# -- behaviour: a sample of converted raises ---------------------------------------------

PLANAR2 = EXAMPLES / "planar2.urdf"


def _raises(fn: Any, cls: type[BaseException], code: str) -> URDFError:
    with pytest.raises(cls) as info:
        fn()
    err = info.value
    assert isinstance(err, URDFError), type(err)
    assert err.code == code, (err.code, str(err))
    return err


def test_fk_wrong_q_length() -> None:
    robot = urdfkit.load(PLANAR2)
    err = _raises(lambda: robot.fk([0.0, 0.0, 0.0]), BadArgumentError, "config-count")
    assert "q has shape (3,), expected (..., 2): q1, q2" in str(err)


def test_fk_unknown_link() -> None:
    robot = urdfkit.load(PLANAR2)
    err = _raises(lambda: robot.fk([0.0, 0.0], link="nowhere"), KeyError, "unknown-name")
    assert isinstance(err, UnknownNameError) and isinstance(err, BadArgumentError)


def test_fk_mapping_with_fixed_joint_and_bad_frame() -> None:
    robot = urdfkit.load(PLANAR2)
    _raises(lambda: robot.fk({"tool": 1.0}), ValueError, "config-joint")
    from urdfkit.kinematics import jacobian

    _raises(lambda: jacobian(robot.tree(), [0.0, 0.0], "end", frame="body"), ValueError,
            "bad-argument")


def test_wrong_types_are_type_errors_too() -> None:
    from urdfkit.kinematics import fk

    _raises(lambda: urdfkit.loads(42), TypeError, "bad-argument-type")  # type: ignore[arg-type]
    _raises(lambda: fk("not a tree", None), TypeError, "bad-argument-type")  # type: ignore[arg-type]


def test_tree_on_a_detached_cycle() -> None:
    # Root r, and b -> c -> b: urdfdom finds exactly one root (r) and loads it.
    text = ('<robot name="c"><link name="r"/><link name="b"/><link name="c"/>'
            '<joint name="j1" type="fixed"><parent link="b"/><child link="c"/></joint>'
            '<joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint></robot>')
    with pytest.warns(urdfkit.URDFWarning):
        robot = urdfkit.loads(text)
    err = _raises(robot.tree, URDFError, "cycle")
    assert "'b', 'c' are not connected to the root link 'r'" in str(err)


def test_tree_on_a_cycle_without_root() -> None:
    # a -> b and b -> a: every link has a parent, so there is no root (urdfdom: "No root").
    text = ('<robot name="c"><link name="a"/><link name="b"/>'
            '<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>'
            '<joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>')
    with pytest.warns(urdfkit.URDFWarning) as seen:
        robot = urdfkit.loads(text)  # lenient: loads, warns
    assert {w.message.diagnostic.code for w in seen  # type: ignore[union-attr]
            } == {"no-root", "cycle"}
    _raises(robot.tree, URDFError, "no-root")


def test_dh_on_a_branched_robot() -> None:
    # base -> a and base -> b: two tips, so no single serial chain without --tip.
    text = ('<robot name="y"><link name="base"/><link name="a"/><link name="b"/>'
            '<joint name="ja" type="continuous"><parent link="base"/><child link="a"/></joint>'
            '<joint name="jb" type="continuous"><parent link="base"/><child link="b"/></joint>'
            '</robot>')
    robot = urdfkit.loads(text)
    _raises(robot.dh, NotDHExpressible, "dh-not-expressible")


def test_chain_to_a_link_that_is_not_below() -> None:
    tree = urdfkit.load(PLANAR2).tree()
    err = _raises(lambda: tree.chain("link2", "link1"), BadArgumentError, "not-descendant")
    assert "'link1' is not a descendant of link 'link2'" in str(err)


def test_dh_table_and_argument_errors() -> None:
    from urdfkit.dh import DHTable

    _raises(lambda: DHTable.from_json("[1]"), URDFError, "bad-dh-table")
    _raises(lambda: DHTable.from_json('{"rows": [{"type": "X"}]}'), URDFError, "bad-dh-table")
    robot = urdfkit.load(PLANAR2)
    _raises(lambda: robot.dh(convention="craig"), ValueError, "bad-argument")  # type: ignore[arg-type]
    table = robot.dh()
    _raises(lambda: table.fk(np.zeros(3)), ValueError, "config-count")


def test_se3_bad_pose() -> None:
    from urdfkit.se3 import to_se3

    _raises(lambda: to_se3(np.eye(3)), ValueError, "bad-pose")


def test_resolve_and_unknown_material_codes(tmp_path: Path) -> None:
    from urdfkit.resolve import resolve_uri

    _raises(lambda: resolve_uri("package://nopkg_here/x.stl", base_dir=tmp_path),
            urdfkit.ResolveError, "unresolved-path")
    robot = urdfkit.load(PLANAR2)
    _raises(lambda: robot.material("steel"), KeyError, "unknown-name")


def test_cli_prints_the_code() -> None:
    res = subprocess.run([sys.executable, "-m", "urdfkit", "fk", str(PLANAR2), "--q", "1"],
                         capture_output=True, text=True, check=False)
    assert res.returncode == 2
    assert res.stderr.startswith("urdfkit fk: error: [config-count] ")
    assert "Traceback" not in res.stderr
