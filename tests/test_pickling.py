"""Robots, kinematic trees, DH tables and every urdfkit exception survive pickling.

In 0.1 a robot holding a comment or a vendor tag and a kinematic tree could not be
pickled (so a worker process could not return them), ``UnknownNameError`` could not be
unpickled (a ``ProcessPoolExecutor`` died, ``Pool.get()`` never returned) and
``NotDHExpressible`` came back with its message doubled.  The round trips here go
through ``pickle`` in this process and through a spawned ``ProcessPoolExecutor``
(one pool for the whole module), both ways.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import multiprocessing
import pickle
import pkgutil
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import urdfkit
from conftest import erd_file, loads_quiet
from urdfkit.dh import DHTable
from urdfkit.errors import Diagnostic, Severity
from urdfkit.kinematics.tree import KinematicTree

# A 2-joint arm with a comment, a vendor tag, a <gazebo> extra and a transmission: all
# kept verbatim by the parser.
ARM = """<?xml version="1.0"?>
<robot name="arm" xmlns:acme="http://acme.example/urdf">
  <!-- a comment kept in place -->
  <link name="base"><acme:paint colour="teal"><acme:coat n="2"/></acme:paint></link>
  <joint name="q1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <link name="l1"/>
  <joint name="q2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <link name="l2"/>
  <gazebo reference="l1"><mu1>0.5</mu1><!-- friction --></gazebo>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type>
    <joint name="q1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>
</robot>
"""

D = Diagnostic("bad-number", Severity.ERROR, "'x' is not a number", "arm.urdf", 7,
               "/robot/joint[@name='q1']/origin/@xyz")

#: An instance of every exception class defined in urdfkit, by qualified name.  A new
#: exception class makes test_every_exception_class_has_a_sample fail until it is added.
SAMPLES: dict[str, Any] = {
    "urdfkit.errors.URDFError": lambda m: m.URDFError(diagnostics=(D,)),
    "urdfkit.errors.BadArgumentError": lambda m: m.BadArgumentError("bad --q", code="usage"),
    "urdfkit.errors.BadArgumentTypeError":
        lambda m: m.BadArgumentTypeError("expected str", code="bad-argument-type"),
    "urdfkit.errors.MissingExtraError": lambda m: m.MissingExtraError("needs matplotlib"),
    "urdfkit.errors.UnknownNameError":
        lambda m: m.UnknownNameError("link", "tol", ["tool", "base"], "fk"),
    "urdfkit.errors.ResolveError":
        lambda m: m.ResolveError("not found", ("/a", "/b"), (D,)),
    "urdfkit.errors.XacroError": lambda m: m.XacroError(None, (D,)),
    "urdfkit.errors.NotDHExpressible":
        lambda m: m.NotDHExpressible("axes skew", "q2", (D,), ("q1", "q2"), 1e-9, 1e-6,
                                     (1e-7, 2e-7), code="dh-ill-conditioned"),
    "urdfkit.errors.URDFWarning": lambda m: m.URDFWarning(D),
    "urdfkit.errors.NotAnalytic": lambda m: m.NotAnalytic("the wrist axes do not meet"),
    "urdfkit._preserve._Unreadable": lambda m: m._Unreadable("unexpected markup"),
    "urdfkit.errors.WriteError":
        lambda m: m.WriteError("disk full", code="write-failed", filename="/tmp/x.urdf"),
    "urdfkit.kinematics.configuration._Syntax":
        lambda m: m._Syntax("unexpected '?'", code="config-syntax"),
    "urdfkit.parse._reader._Fatal": lambda m: m._Fatal("already reported"),
    "urdfkit.parse._xacro_child._PackageNotFound":
        lambda m: m._PackageNotFound("pkg", "$(find pkg): not found"),
    "urdfkit.parse._xacro._Timeout": lambda m: m._Timeout(),
    "urdfkit.parse._xacro._Died": lambda m: m._Died(),
    "urdfkit.parse._xacro._TooBig": lambda m: m._TooBig(),
    "urdfkit.parse._xacro._CannotStart": lambda m: m._CannotStart("no fds"),
}


def _exception_classes() -> Iterator[type[BaseException]]:
    """Every exception class defined in a urdfkit module (public or not)."""
    seen: set[type[BaseException]] = set()
    for info in pkgutil.walk_packages(urdfkit.__path__, "urdfkit."):
        if info.name.endswith("__main__"):
            continue
        mod = importlib.import_module(info.name)
        for _, obj in inspect.getmembers(mod, inspect.isclass):
            if issubclass(obj, BaseException) and obj.__module__ == info.name \
                    and obj not in seen:
                seen.add(obj)
                yield obj


def _sample(cls: type[BaseException]) -> BaseException:
    exc: BaseException = SAMPLES[f"{cls.__module__}.{cls.__qualname__}"](
        importlib.import_module(cls.__module__))
    assert type(exc) is cls
    return exc


def _same_exception(a: BaseException, b: BaseException) -> None:
    assert type(a) is type(b)
    assert a.args == b.args
    assert str(a) == str(b)  # not doubled
    assert getattr(a, "__dict__", {}) == getattr(b, "__dict__", {})  # attributes kept
    for attr in ("code", "diagnostics", "diagnostic", "tried", "kind", "name", "reason",
                 "joint", "joints", "angle", "snap", "fk_change"):
        assert getattr(a, attr, None) == getattr(b, attr, None), attr


def _same_tree(a: KinematicTree, b: KinematicTree) -> None:
    for f in dataclasses.fields(KinematicTree):
        if f.name.startswith("_"):
            continue
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and np.array_equal(x, y), f.name
            assert not y.flags.writeable, f.name  # still read-only
        else:
            assert x == y, f.name


def _same_table(a: DHTable, b: DHTable) -> None:
    for f in dataclasses.fields(DHTable):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert np.array_equal(x, y), f.name
        elif isinstance(x, float) and np.isnan(x):
            assert np.isnan(y), f.name
        else:
            assert x == y, f.name


# -- in this process ------------------------------------------------------------------

def test_robot_with_kept_nodes_round_trips() -> None:
    r = loads_quiet(ARM)
    assert r.extras and r.transmissions  # the kept nodes are there to lose
    back = pickle.loads(pickle.dumps(r))
    assert back == r
    assert urdfkit.dumps(back) == urdfkit.dumps(r)  # comment, vendor tag, gazebo written back
    assert "<!-- a comment kept in place -->" in urdfkit.dumps(back)
    assert 'acme:paint colour="teal"' in urdfkit.dumps(back)


def test_real_robot_tree_and_table_round_trip() -> None:
    r = urdfkit.load(erd_file("ur5_robot.urdf"))
    back = pickle.loads(pickle.dumps(r))
    assert back == r
    tree = r.tree()
    _same_tree(tree, pickle.loads(pickle.dumps(tree)))
    table = r.dh(tip="tool0")
    _same_table(table, pickle.loads(pickle.dumps(table)))
    q = np.linspace(-1, 1, r.dof)
    # The unpickled robot computes: the same FK (its caches are rebuilt, not copied).
    np.testing.assert_array_equal(back.fk(q), r.fk(q))


def test_every_exception_class_has_a_sample() -> None:
    names = {f"{c.__module__}.{c.__qualname__}" for c in _exception_classes()}
    assert names - set(SAMPLES) == set(), "add a sample for each new exception class"
    assert "urdfkit.errors.UnknownNameError" in names


@pytest.mark.parametrize("name", sorted(SAMPLES))
def test_exception_round_trips(name: str) -> None:
    mod, _, cls_name = name.rpartition(".")
    cls = getattr(importlib.import_module(mod), cls_name)
    exc = _sample(cls)
    for protocol in (0, pickle.HIGHEST_PROTOCOL):
        _same_exception(exc, pickle.loads(pickle.dumps(exc, protocol)))


def test_not_dh_expressible_message_is_not_doubled() -> None:
    exc = urdfkit.NotDHExpressible("no serial chain", "q3")
    back = pickle.loads(pickle.dumps(exc))
    assert str(back) == "not DH-expressible: joint 'q3': no serial chain"


# -- through a spawned process pool (one for the module) --------------------------------

def echo(obj: Any) -> Any:
    """Runs in the worker: unpickle what came, pickle it back."""
    return obj


def build_in_worker(text: str, tip: str) -> tuple[Any, ...]:
    """Runs in the worker: load, compile and extract there; the parent unpickles."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = urdfkit.loads(text)
    return r, r.tree(), r.dh(tip=tip)


def raise_in_worker(link: str) -> None:
    """Runs in the worker: an UnknownNameError crosses the process boundary."""
    r = urdfkit.loads('<robot name="r"><link name="base"/><link name="tool"/>'
                      '<joint name="j" type="fixed"><parent link="base"/><child link="tool"/>'
                      '</joint></robot>')
    r.link(link)


@pytest.fixture(scope="module")
def pool() -> Iterator[ProcessPoolExecutor]:
    with ProcessPoolExecutor(max_workers=1,
                             mp_context=multiprocessing.get_context("spawn")) as ex:
        yield ex


def test_spawned_pool_round_trips_everything(pool: ProcessPoolExecutor,
                                             tmp_path: Path) -> None:
    r = loads_quiet(ARM)
    tree, table = r.tree(), r.dh(tip="l2")
    exceptions = [_sample(c) for c in _exception_classes()]
    sent = pool.submit(echo, (r, tree, table, exceptions)).result(timeout=120)
    r2, tree2, table2, exceptions2 = sent
    assert r2 == r and urdfkit.dumps(r2) == urdfkit.dumps(r)
    _same_tree(tree, tree2)
    _same_table(table, table2)
    assert len(exceptions2) == len(exceptions)
    for a, b in zip(exceptions, exceptions2, strict=True):
        _same_exception(a, b)
    # Built in the worker, returned to us.
    r3, tree3, table3 = pool.submit(build_in_worker, ARM, "l2").result(timeout=120)
    assert r3 == r
    _same_tree(tree, tree3)
    _same_table(table, table3)


def test_spawned_pool_returns_an_unknown_name_error(pool: ProcessPoolExecutor) -> None:
    future = pool.submit(raise_in_worker, "tol")
    with pytest.raises(urdfkit.UnknownNameError) as err:
        future.result(timeout=120)
    assert err.value.name == "tol" and err.value.kind == "link"
    assert "did you mean 'tool'" in str(err.value)
    # The pool survived it: the next job runs.
    assert pool.submit(echo, 42).result(timeout=120) == 42
