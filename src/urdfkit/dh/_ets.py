"""Reading elementary-transform strings (ETS), Robotics Toolbox notation.

``Rz(q1) Tx(L1) Rz(q2 + pi/2) Tz(0.5)``: a product, left to right, of rotations
``Rx Ry Rz`` (rad) and translations ``Tx Ty Tz`` (m) about and along the axes of the
current frame.  Each argument is an expression of numbers (``90deg`` in a rotation),
``pi``, named constants and at most one joint variable ``q<digits>``, which must enter
linearly (``q2``, ``-q2``, ``q2 + pi/2``, ``2*q1`` for a variable seen before).  The
elements may be separated by spaces, ``.`` (MATLAB's DHFactor), ``*``, ``·`` or ``⊕``
(robotics-toolbox-python's printout); names of transforms are read in either case
(``tx`` as well as ``Tx``).  Every error names the column of the string it found and
what it expected there.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass

from ..errors import ETS_SYNTAX, BadArgumentError, did_you_mean

__all__ = ["Element", "Linear", "parse_constants", "parse_ets"]

_TRANSFORMS = ("Rx", "Ry", "Rz", "Tx", "Ty", "Tz")
_SEPARATORS = ".*\u00b7\u2295"  # . * middle dot, circled plus
_NUMBER = re.compile(r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_VARIABLE = re.compile(r"q\d+")
_DEG = ("deg", "\u00b0")


@dataclass(frozen=True, slots=True)
class Linear:
    """``coef * var + const`` (``var`` None: a constant), and whether degrees appear."""

    const: float
    var: str | None = None
    coef: float = 0.0
    deg: bool = False


@dataclass(frozen=True, slots=True, kw_only=True)
class Element:
    """One elementary transform: ``kind`` ``"R"`` (rad) or ``"T"`` (m) about or along
    coordinate axis ``axis`` (0, 1, 2 for x, y, z) by ``coef * var + const``; ``pos``
    is its column (0-based) in the string, ``names`` the named constants it uses."""

    kind: str
    axis: int
    const: float
    var: str | None
    coef: float
    pos: int
    names: tuple[str, ...]


def _fail(reader: _Reader, message: str, at: int | None = None) -> BadArgumentError:
    """The located error: column (1-based), what was wrong, and the string with a caret."""
    at = reader.i if at is None else at
    caret = " " * at + "^"
    return BadArgumentError(f"{reader.what}: column {at + 1}: {message}\n  {reader.text}\n"
                            f"  {caret}", code=ETS_SYNTAX)


class _Reader:
    """A recursive-descent reader over one string, raising located errors."""

    def __init__(self, text: str, constants: Mapping[str, float], what: str) -> None:
        self.text = text
        self.i = 0
        self.constants = constants
        self.what = what
        self.names: list[str] = []

    def skip(self) -> None:
        while self.i < len(self.text) and self.text[self.i].isspace():
            self.i += 1

    def peek(self) -> str:
        self.skip()
        return self.text[self.i] if self.i < len(self.text) else ""

    def expect(self, ch: str, what: str) -> None:
        if self.peek() != ch:
            got = self.peek()
            raise _fail(self, f"expected {what}, found {got!r}" if got else
                            f"expected {what}, found the end of the string")
        self.i += 1

    # expr := term (('+'|'-') term)*
    def expr(self) -> Linear:
        left = self.term()
        while self.peek() in ("+", "-") and self.peek():
            op = self.text[self.i]
            at = self.i
            self.i += 1
            right = self.term()
            left = self.add(left, right, -1.0 if op == "-" else 1.0, at)
        return left

    def add(self, a: Linear, b: Linear, sign: float, at: int) -> Linear:
        if a.var is not None and b.var is not None:
            if a.var != b.var:
                raise _fail(self, f"two joint variables ({a.var}, {b.var}) in one transform; "
                                "expected at most one", at)
            coef = a.coef + sign * b.coef
            return Linear(a.const + sign * b.const, a.var, coef, a.deg or b.deg)
        var = a.var if a.var is not None else b.var
        coef = a.coef if a.var is not None else sign * b.coef
        return Linear(a.const + sign * b.const, var, coef, a.deg or b.deg)

    # term := unary (('*'|'/') unary)*
    def term(self) -> Linear:
        left = self.unary()
        while self.peek() in ("*", "/") and self.peek():
            op = self.text[self.i]
            at = self.i
            self.i += 1
            if op == "*" and not self._starts_operand():
                # '*' separating two elements, as in Rz(q1)*Tx(1), is not ours to read.
                raise _fail(self, "expected a number, a name or '(' after '*'")
            right = self.unary()
            if op == "*":
                if left.var is not None and right.var is not None:
                    raise _fail(self, "a product of joint variables; expected the variable "
                                    "to enter linearly (like 2*q1)", at)
                if left.var is None:
                    left, right = right, left
                # left may hold the variable, right is constant
                left = Linear(left.const * right.const, left.var, left.coef * right.const,
                              left.deg or right.deg)
            else:
                if right.var is not None:
                    raise _fail(self, "a division by a joint variable; expected the variable "
                                    "to enter linearly", at)
                if right.const == 0.0:
                    raise _fail(self, "a division by zero", at)
                left = Linear(left.const / right.const, left.var, left.coef / right.const,
                              left.deg or right.deg)
        return left

    def _starts_operand(self) -> bool:
        ch = self.peek()
        return bool(ch) and (ch.isalnum() or ch in "_(.+-")

    # unary := ('-'|'+') unary | atom
    def unary(self) -> Linear:
        ch = self.peek()
        if ch in ("-", "+") and ch:
            self.i += 1
            inner = self.unary()
            if ch == "+":
                return inner
            return Linear(-inner.const, inner.var, -inner.coef, inner.deg)
        return self.atom()

    # atom := NUMBER [deg] | pi | NAME | '(' expr ')'
    def atom(self) -> Linear:
        self.skip()
        at = self.i
        if self.peek() == "(":
            self.i += 1
            inner = self.expr()
            self.expect(")", "')' closing the '(' at column " + str(at + 1))
            return inner
        m = _NUMBER.match(self.text, self.i)
        if m:
            self.i = m.end()
            value = float(m.group())
            for unit in _DEG:
                if self.text.startswith(unit, self.i):
                    self.i += len(unit)
                    return Linear(math.radians(value), deg=True)
            return Linear(value)
        m = _NAME.match(self.text, self.i)
        if m:
            name = m.group()
            self.i = m.end()
            if name == "pi":
                return Linear(math.pi)
            if _VARIABLE.fullmatch(name):
                return Linear(0.0, name, 1.0)
            if name in self.constants:
                self.names.append(name)
                return Linear(float(self.constants[name]))
            known = ["pi", *self.constants]
            hint = did_you_mean(name, known)
            given = (f"the constants given are {', '.join(self.constants)}"
                     if self.constants else "no constants were given")
            raise _fail(self, f"unknown name {name!r} ({given}; joint variables are "
                            f"q1, q2, ...){hint}", at)
        got = self.peek()
        raise _fail(self, f"expected a number, pi, a named constant, a joint variable or "
                        f"'(', found {got!r}" if got else
                        "expected a number, pi, a named constant, a joint variable or '(', "
                        "found the end of the string", at)


def parse_ets(text: str, constants: Mapping[str, float] | None = None) -> list[Element]:
    """The elements of an ETS string, left to right.

    Raises:
        BadArgumentError: (code ``ets-syntax``) the string cannot be read; the message
            gives the column and what was expected there.
    """
    consts = _check_constants(constants)
    r = _Reader(text, consts, "ETS")
    out: list[Element] = []
    while True:
        r.skip()
        if r.i >= len(r.text):
            break
        if out and r.text[r.i] in _SEPARATORS:
            r.i += 1
            r.skip()
            if r.i >= len(r.text):
                raise _fail(r, "expected a transform after the separator, found the end of "
                             "the string")
        at = r.i
        m = _NAME.match(r.text, r.i)
        word = m.group() if m else r.text[r.i]
        name = word[:1].upper() + word[1:].lower() if m else word
        if name not in _TRANSFORMS:
            hint = did_you_mean(name, _TRANSFORMS) if m else ""
            raise _fail(r, f"expected a transform Rx, Ry, Rz, Tx, Ty or Tz, found {word!r}"
                         f"{hint}", at)
        r.i = at + len(word)
        if r.peek() != "(":
            raise _fail(r, f"expected '(' after {word!r}")
        open_at = r.i
        r.i += 1
        r.names = []
        value = r.expr()
        r.expect(")", f"')' closing {word}( at column {open_at + 1}")
        kind, axis = name[0], "xyz".index(name[1])
        if value.deg and kind == "T":
            raise _fail(r, f"degrees in a translation {word}(...); expected metres", at)
        if value.var is not None and value.coef == 0.0:
            value = Linear(value.const)
        out.append(Element(kind=kind, axis=axis, const=value.const, var=value.var,
                           coef=value.coef, pos=at, names=tuple(dict.fromkeys(r.names))))
    return out


def _check_constants(constants: Mapping[str, float] | None) -> dict[str, float]:
    out: dict[str, float] = {}
    for name, value in (constants or {}).items():
        if not isinstance(name, str) or not _NAME.fullmatch(name) or name == "pi" \
                or _VARIABLE.fullmatch(name):
            raise BadArgumentError(f"constant name {name!r}: expected an identifier other "
                                   "than pi and q<digits>", code=ETS_SYNTAX)
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise BadArgumentError(f"constant {name!r}: expected a number, got {value!r}",
                                   code=ETS_SYNTAX) from None
        if not math.isfinite(v):
            raise BadArgumentError(f"constant {name!r}: expected a finite number, got {v!r}",
                                   code=ETS_SYNTAX)
        out[name] = v
    return out


def parse_constants(text: str) -> dict[str, float]:
    """``L1=1,L2=0.5*pi`` as a mapping; each value is a number or a pi expression and
    may use the constants before it.

    Raises:
        BadArgumentError: (code ``ets-syntax``) an item is not ``NAME=VALUE``.
    """
    out: dict[str, float] = {}
    start = 0
    for item in text.split(","):
        name, found, expr = item.partition("=")
        if not item.strip():
            start += len(item) + 1
            continue
        if not found or not _NAME.fullmatch(name.strip()):
            raise BadArgumentError(f"constants {text!r}: column {start + 1}: expected "
                                   f"NAME=VALUE, found {item.strip()!r}", code=ETS_SYNTAX)
        r = _Reader(expr, out, f"constant {name.strip()}")
        value = r.expr()
        r.skip()
        if r.i < len(expr):
            raise _fail(r, f"expected the end of the value, found {expr[r.i]!r}")
        if value.var is not None:
            raise BadArgumentError(f"constant {name.strip()}: a joint variable "
                                   f"({value.var}) in a constant", code=ETS_SYNTAX)
        out.update(_check_constants({name.strip(): value.const}))
        start += len(item) + 1
    return out
