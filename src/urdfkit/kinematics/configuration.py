"""Configurations written as text: the one grammar that every ``--q`` option reads.

A configuration is a comma-separated list of values, either all in joint order
(``--q 0,pi/4``) or all as ``name=value`` pairs (``--q q1=0.5,q2=90deg``); spaces are
ignored.  Each value is an arithmetic expression of

- numbers, with exponents: ``0.5``, ``-1e-3``, ``2.5E+2``;
- ``pi`` (or ``π``), with ``+ - * /`` and parentheses in any order: ``2*pi``,
  ``pi*2``, ``2pi``, ``pi/2``, ``-pi/4``, ``3*pi/4``, ``pi/2+0.1``, ``-(pi - 1)/2``;
- degrees, a ``deg`` suffix on a number: ``90deg``, ``-45.5deg``, ``45deg+30deg``
  (rad = deg * pi / 180).  Only angles take degrees: a prismatic joint's value, a
  planar joint's x and y and a floating joint's position and quaternion are lengths
  (m) or plain numbers, and ``deg`` there is an error.

Values in joint order must give every one of the robot's ``dof`` values (a planar
joint takes 3: x, y, angle; a floating joint 7: x, y, z, qx, qy, qz, qw).  With
``name=value`` pairs, the joints left out keep their neutral value (0, and the
identity quaternion for a floating joint); a planar or floating joint takes its
values as ``name=x`` followed by the rest, ``base=1,2,pi/2``.  Joint names cannot
contain ``,`` or ``=``.

Everything else is an error with a code from [`urdfkit.errors.CODES`][urdfkit.errors.CODES], naming the
offending text, what was expected and the joint order: ``config-syntax`` (garbage,
unbalanced parentheses, degrees on a length, values and pairs mixed),
``config-count`` (wrong number of values), ``config-value`` (NaN, infinity, overflow,
division by zero), ``config-joint`` (a fixed or mimic joint given a value),
``config-duplicate`` (a joint named twice) and ``unknown-name`` (no such joint).
No text is ever passed to ``eval``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import (
    CONFIG_COUNT,
    CONFIG_DUPLICATE,
    CONFIG_JOINT,
    CONFIG_SYNTAX,
    CONFIG_VALUE,
    BadArgumentError,
    UnknownNameError,
)
from ..model import JointType
from ..model.joint_types import JointKind, joint_spec
from .tree import KinematicTree

__all__ = ["parse_configuration", "parse_value", "parse_values"]

F64 = NDArray[np.float64]

_TOKEN = re.compile(r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
                    r"|(?P<word>[A-Za-z_\u03c0][A-Za-z0-9_]*)|(?P<op>[-+*/()])|(?P<bad>\S))")
_EXPECTED = ("expected a number (0.5, -1e-3), a pi expression (pi/2, -3*pi/4, pi*2), "
             "degrees (90deg) or name=value")


@dataclass(frozen=True, slots=True)
class _Tok:
    kind: str  # "num", "word", "op" or "end"
    text: str
    pos: int


class _Syntax(BadArgumentError):
    """The problem found in one value, before the caller adds where the value stands."""


def _tokens(text: str) -> list[_Tok]:
    out: list[_Tok] = []
    pos = 0
    while True:
        m = _TOKEN.match(text, pos)
        if m is None:  # only trailing spaces are left
            break
        kind = m.lastgroup or "bad"
        tok = _Tok(kind, m.group(kind), m.start(kind))
        if kind == "bad":
            raise _Syntax(f"unexpected {tok.text!r} at position {tok.pos + 1} ({_EXPECTED})",
                          code=CONFIG_SYNTAX)
        out.append(tok)
        pos = m.end()
    out.append(_Tok("end", "", len(text)))
    return out


class _Expr:
    """Recursive descent over one value: sum of products of signed atoms."""

    def __init__(self, text: str) -> None:
        self.toks = _tokens(text)
        self.i = 0
        self.degrees = False

    def peek(self) -> _Tok:
        return self.toks[self.i]

    def take(self) -> _Tok:
        tok = self.toks[self.i]
        self.i += 1
        return tok

    def parse(self) -> float:
        if self.peek().kind == "end":
            raise _Syntax("the value is empty", code=CONFIG_SYNTAX)
        v = self.sum()
        tok = self.peek()
        if tok.kind != "end":
            what = "')' without '('" if tok.text == ")" else repr(tok.text)
            raise _Syntax(f"unexpected {what} at position {tok.pos + 1} (expected an "
                          "operator + - * / or the end of the value; values are separated "
                          "by commas)", code=CONFIG_SYNTAX)
        return v

    def sum(self) -> float:
        v = self.product()
        while self.peek().text in ("+", "-") and self.peek().kind == "op":
            op = self.take().text
            w = self.product()
            v = v + w if op == "+" else v - w
        return v

    def product(self) -> float:
        v = self.unary()
        while self.peek().text in ("*", "/") and self.peek().kind == "op":
            op = self.take()
            w = self.unary()
            if op.text == "*":
                v = v * w
            elif w == 0.0:
                raise _Syntax(f"division by zero at position {op.pos + 1}", code=CONFIG_VALUE)
            else:
                v = v / w
        return v

    def unary(self) -> float:
        tok = self.peek()
        if tok.kind == "op" and tok.text in ("+", "-"):
            self.take()
            v = self.unary()
            return -v if tok.text == "-" else v
        return self.atom()

    def atom(self) -> float:
        tok = self.take()
        if tok.kind == "num":
            v = float(tok.text)
            nxt = self.peek()
            if nxt.kind == "word" and nxt.text.lower() == "deg":
                self.take()
                self.degrees = True
                return v * math.pi / 180.0
            if nxt.kind == "word" and nxt.text.lower() in ("pi", "\u03c0"):
                self.take()  # 2pi: a number right before pi multiplies it
                return v * math.pi
            return v
        if tok.kind == "word":
            word = tok.text.lower()
            if word in ("pi", "\u03c0"):
                return math.pi
            if word in ("nan", "inf", "infinity"):
                raise _Syntax(f"{tok.text!r} is not a finite number (expected a finite "
                              "number)", code=CONFIG_VALUE)
            if word == "deg":
                raise _Syntax(f"'deg' at position {tok.pos + 1} follows no number "
                              "(expected e.g. 90deg)", code=CONFIG_SYNTAX)
            raise _Syntax(f"unknown name {tok.text!r} at position {tok.pos + 1} (the only "
                          f"name a value may use is pi; {_EXPECTED})", code=CONFIG_SYNTAX)
        if tok.kind == "op" and tok.text == "(":
            v = self.sum()
            close = self.take()
            if close.text != ")":
                raise _Syntax(f"'(' at position {tok.pos + 1} is not closed (expected ')')",
                              code=CONFIG_SYNTAX)
            return v
        if tok.kind == "end":
            raise _Syntax("the value ends where a number, pi or '(' was expected",
                          code=CONFIG_SYNTAX)
        raise _Syntax(f"unexpected {tok.text!r} at position {tok.pos + 1} (expected a "
                      "number, pi or '(')", code=CONFIG_SYNTAX)


def _evaluate(text: str) -> tuple[float, bool]:
    """The value of one expression and whether it used degrees; raises _Syntax."""
    e = _Expr(text)
    v = e.parse()
    if not math.isfinite(v):
        raise _Syntax("the value overflows to infinity (expected a finite number)",
                      code=CONFIG_VALUE)
    return v, e.degrees


def parse_value(text: str) -> float:
    """One value of the grammar (rad, m or a plain number), e.g. ``"-3*pi/4"`` or
    ``"90deg"``.

    Raises:
        BadArgumentError: ``config-syntax`` or ``config-value``.
    """
    try:
        return _evaluate(text)[0]
    except _Syntax as err:
        raise BadArgumentError(f"{text!r}: {err}", code=err.code or CONFIG_SYNTAX) from None


def parse_values(text: str) -> list[float]:
    """Comma-separated values of the grammar, without a robot (no names, no count).

    Raises:
        BadArgumentError: ``config-syntax`` or ``config-value``, naming the item.
    """
    items = text.split(",")
    out: list[float] = []
    for k, item in enumerate(items, 1):
        try:
            out.append(_evaluate(item)[0])
        except _Syntax as err:
            raise BadArgumentError(f"value {k} of {len(items)}, {item.strip()!r}: {err}",
                                   code=err.code or CONFIG_SYNTAX) from None
    return out


# -- with a robot ---------------------------------------------------------------------

#: What a configuration value is, by the unit its joint spec gives it.
_KIND_OF_UNIT = {"rad": "angle", "m": "length", "": "number"}


def _kinds(jt: JointType) -> tuple[str, ...]:
    """What each configuration value of a joint type is: angle, length or number."""
    return tuple(_KIND_OF_UNIT[u] for u in joint_spec(jt).units)


def _order_hint(tree: KinematicTree) -> str:
    parts = []
    for name in tree.joint_order:
        jt = tree.joint_types[tree.joint_index(name)]
        parts.append(name if jt.nq == 1 else f"{name} ({jt.value}, {jt.nq} values)")
    return "joint order: " + (", ".join(parts) if parts else "(no actuated joints)")


@dataclass(slots=True)
class _Item:
    text: str  # as written, for messages
    name: str | None
    values: list[str]


def _split(text: str, option: str, hint: str) -> list[_Item]:
    """Items of one option's text; unnamed items after a named one continue it."""
    groups: list[_Item] = []
    for raw in text.split(","):
        name, sep, value = raw.partition("=")
        if sep:
            if not name.strip():
                raise BadArgumentError(f"{option} item {raw.strip()!r} has no joint name "
                                       f"before '=' (expected name=value; {hint})",
                                       code=CONFIG_SYNTAX)
            groups.append(_Item(raw.strip(), name.strip(), [value]))
        elif groups and groups[-1].name is not None:
            groups[-1].values.append(raw)
            groups[-1].text += "," + raw.strip()
        else:
            groups.append(_Item(raw.strip(), None, [raw]))
    named = [g for g in groups if g.name is not None]
    if named and len(named) != len(groups):
        first = next(g for g in groups if g.name is not None)
        raise BadArgumentError(f"{option} mixes values in joint order with name=value "
                               f"({first.text!r}); give either all values in joint order or "
                               f"only name=value pairs ({hint})", code=CONFIG_SYNTAX)
    return groups


def _values(tree: KinematicTree, texts: Sequence[str], kinds: Sequence[str],
            where: Sequence[str], option: str) -> list[float]:
    out: list[float] = []
    for text, kind, label in zip(texts, kinds, where, strict=True):
        try:
            v, deg = _evaluate(text)
        except _Syntax as err:
            raise BadArgumentError(f"{option} {label}, {text.strip()!r}: {err}; "
                                   f"{_order_hint(tree)}", code=err.code or CONFIG_SYNTAX) from None
        if deg and kind != "angle":
            raise BadArgumentError(f"{option} {label}, {text.strip()!r}: degrees given for a "
                                   f"{'length (m)' if kind == 'length' else 'plain number'} "
                                   f"(deg is for angles only; {_order_hint(tree)})",
                                   code=CONFIG_SYNTAX)
        out.append(v)
    return out


def _labels(tree: KinematicTree) -> tuple[list[str], list[str]]:
    """Per configuration value: its kind and a label for messages."""
    kinds: list[str] = []
    labels: list[str] = []
    for name in tree.joint_order:
        jt = tree.joint_types[tree.joint_index(name)]
        ks = _kinds(jt)
        kinds.extend(ks)
        labels.extend(f"value {len(labels) + k + 1} (joint {name!r}"
                      + (f" value {k + 1} of {jt.nq})" if jt.nq > 1 else ")")
                      for k in range(len(ks)))
    return kinds, labels


def _named_slot(tree: KinematicTree, item: _Item, option: str) -> tuple[slice, list[str]]:
    name = item.name or ""
    if name not in tree.joint_order:
        if name not in tree.joint_names:
            raise UnknownNameError("joint", name, tree.joint_order,
                                   f"{option} {item.text!r} ({_order_hint(tree)})")
        jt = tree.joint_types[tree.joint_index(name)]
        why = ("is fixed" if joint_spec(jt).kind is JointKind.FIXED
               else "is a mimic joint (it follows another)")
        raise BadArgumentError(f"{option} {item.text!r}: joint {name!r} {why} and takes no "
                               f"value ({_order_hint(tree)})", code=CONFIG_JOINT)
    sl = tree.q_slice(name)
    jt = tree.joint_types[tree.joint_index(name)]
    if len(item.values) != jt.nq:
        raise BadArgumentError(f"{option} {item.text!r}: the {jt.value} joint {name!r} takes "
                               f"{jt.nq} value{'s' * (jt.nq != 1)}, got {len(item.values)} "
                               f"({_order_hint(tree)})", code=CONFIG_COUNT)
    return sl, list(_kinds(jt))


def parse_configuration(tree: KinematicTree, text: str | None = None,
                        named: Sequence[str] = (), *, option: str = "--q") -> F64:
    """The configuration ``(dof,)`` that ``text`` and ``named`` describe (rad, m).

    Args:
        tree: The robot's kinematic tree; its joint order says what each value is.
        text: Values in joint order, or ``name=value`` pairs (see the module's grammar);
            None for the neutral configuration.
        named: More ``name=value`` items (the ``--q-name`` option), applied after
            ``text``: they override a value in joint order, and naming a joint that
            ``text`` also names is an error.
        option: How messages call the text (``--q``).

    Raises:
        BadArgumentError: a ``config-*`` code, naming the offending text, what was
            expected and the joint order.
        UnknownNameError: A name that is no joint of the robot (``unknown-name``).
    """
    from .forward import neutral

    q: F64 = neutral(tree)
    seen: dict[str, str] = {}
    pairs: list[tuple[_Item, str]] = []
    if text is not None:
        items = _split(text, option, _order_hint(tree)) if text.strip() else []
        if not items or items[0].name is None:
            kinds, labels = _labels(tree)
            if len(items) != tree.dof:
                for k, it in enumerate(items, 1):  # a syntax error explains a count best
                    try:
                        _evaluate(it.values[0])
                    except _Syntax as err:
                        raise BadArgumentError(
                            f"{option} value {k}, {it.text!r}: {err}; {_order_hint(tree)}",
                            code=err.code or CONFIG_SYNTAX) from None
                raise BadArgumentError(
                    f"{option} {text.strip()!r} has {len(items)} value"
                    f"{'s' * (len(items) != 1)}, expected {tree.dof} ({_order_hint(tree)}; "
                    "or give name=value pairs)", code=CONFIG_COUNT)
            q[:] = _values(tree, [it.values[0] for it in items], kinds, labels, option)
        else:
            pairs.extend((it, option) for it in items)
    for entry in named:
        items = _split(entry, "--q-name", _order_hint(tree))
        if items[0].name is None:
            raise BadArgumentError(f"--q-name {entry.strip()!r}: expected name=value "
                                   f"({_order_hint(tree)})", code=CONFIG_SYNTAX)
        pairs.extend((it, "--q-name") for it in items)
    for item, opt in pairs:
        sl, kinds = _named_slot(tree, item, opt)
        name = item.name or ""
        if name in seen:
            raise BadArgumentError(f"{opt} {item.text!r}: joint {name!r} is already "
                                   f"given ({seen[name]!r}); name each joint once "
                                   f"({_order_hint(tree)})", code=CONFIG_DUPLICATE)
        seen[name] = item.text
        labels = [f"item {item.text!r}" + (f" value {k + 1}" if len(kinds) > 1 else "")
                  for k in range(len(kinds))]
        q[sl] = _values(tree, item.values, kinds, labels, opt)
    return q
