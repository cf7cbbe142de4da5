"""``urdfkit.dh.factor`` and ``urdfkit dh --ets``: DH tables of ETS strings (DHFactor).

Expected values come from the published tables (the seed tutorial's planar arm, the
Puma 560 of Corke & Armstrong-Helouvry, the Stanford arm of Paul), from composing the
string's elementary transforms one at a time in numpy, and from robotics-toolbox-python's
own models (its ``fkine``) as an oracle.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import roboticstoolbox as rtb

import urdfkit
from _helpers import rx, rz, serial_chains, tx, tz
from conftest import EXAMPLES, erd_urdfs, load_quiet
from urdfkit.cli import main
from urdfkit.dh import DHRow, NotDHExpressible, factor
from urdfkit.dh._ets import parse_constants, parse_ets
from urdfkit.errors import BadArgumentError

HALF_PI = math.pi / 2


def ry(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def ty(v: float) -> np.ndarray:
    T = np.eye(4)
    T[1, 3] = v
    return T


_ELEM = {"Rx": rx, "Ry": ry, "Rz": rz, "Tx": tx, "Ty": ty, "Tz": tz}


def compose(steps: list[tuple[str, object]], q: np.ndarray) -> np.ndarray:
    """FK of an ETS written as (transform, value) pairs, composed one at a time;
    a value is a number or a function of q."""
    T = np.eye(4)
    for name, v in steps:
        T = T @ _ELEM[name](v(q) if callable(v) else v)  # type: ignore[operator]
    return T


def cells(text: str) -> list[list[str]]:
    """The cells of the table rows of ``DHTable.to_text()`` (columns: i, joint, type,
    theta, d, a, alpha, qlim)."""
    return [re.split(r"\s{2,}", ln.strip()) for ln in text.splitlines()
            if re.match(r"\s+\d+\s", ln)]


# -- the seed's planar arm ----------------------------------------------------------------

def test_planar_arm_gives_the_seed_table() -> None:
    # The seed tutorial's table for Rz(q1) Tx(1) Rz(q2) Tx(1): two rows theta = q,
    # d = 0, a = 1, alpha = 0, base and tool identity.
    t = factor("Rz(q1) Tx(1) Rz(q2) Tx(1)")
    assert t.rows == (DHRow("q1", "R", 0.0, 0.0, 1.0, 0.0), DHRow("q2", "R", 0.0, 0.0, 1.0, 0.0))
    assert t.base_is_identity and t.tool_is_identity
    assert t.variables == ("q1", "q2") and t.max_error < 1e-12
    seed = load_quiet(EXAMPLES / "planar2.urdf").dh()
    assert t.rows == seed.rows and t.to_ets() == seed.to_ets()


def test_named_constants_print_by_name() -> None:
    t = factor("Rz(q1) Tx(L1) Rz(q2) Tx(L2)", constants={"L1": 1.0, "L2": 1.0})
    assert [r.a for r in t.rows] == [1.0, 1.0]
    assert ("L1", 1.0, "m") in t.constants and ("L2", 1.0, "m") in t.constants
    text = t.to_text()
    # DHFactor prints a = L1 in row 1 and a = L2 in row 2 (equal values go in order).
    assert [c[5] for c in cells(text)] == ["L1", "L2"]
    assert "constants: L1 = 1 m, L2 = 1 m" in text
    # Unequal values: each row names its own constant; the ETS stays numeric.
    t = factor("Rz(q1) Tx(L1) Rz(q2) Tx(L2)", {"L1": 0.5, "L2": 0.25})
    assert [c[5] for c in cells(t.to_text())] == ["L1", "L2"]
    assert t.to_ets() == "Rz(q1) Tx(0.5) Rz(q2) Tx(0.25)"
    assert factor.__module__ == "urdfkit.dh"


def test_modified_convention_and_offsets() -> None:
    # Craig: the planar arm's second row carries a_1 = 1, the last 1 m is the tool.
    t = factor("Rz(q1) Tx(1) Rz(q2) Tx(1)", convention="modified")
    assert [(r.alpha, r.a, r.theta, r.d) for r in t.rows] == [(0, 0, 0, 0), (0, 1, 0, 0)]
    assert np.allclose(t.tool, tx(1.0))
    # An offset and a negative variable: Rz(pi/2 - q1) is the joint about -z.
    t = factor("Rz(-q1 + pi/2) Tx(2) Tz(q2 + 0.5)")
    q = np.array([[0.3, 0.1], [-1.2, -0.4]])
    for qi in q:
        ref = compose([("Rz", lambda x: HALF_PI - x[0]), ("Tx", 2.0),
                       ("Tz", lambda x: x[1] + 0.5)], qi)
        assert np.allclose(t.fk(qi), ref, atol=1e-12)
    assert t.types == ("R", "P")


# -- published arms ------------------------------------------------------------------------

# Puma 560 as Corke writes it for DHFactor ("A simple and systematic approach to assigning
# Denavit-Hartenberg parameters", IEEE T-RO 23(3), 2007; Robotics, Vision and Control,
# section 7.1), with the dimensions of robotics-toolbox-python's ETS.Puma560 (m).
PUMA = "Tz(L1) Rz(q1) Ty(L2) Ry(q2) Tz(L3) Ry(q3) Tx(L4) Ty(L5) Tz(L6) Rz(q4) Ry(q5) Rz(q6)"
PUMA_L = {"L1": 0.672, "L2": -0.2337, "L3": 0.4318, "L4": 0.0203, "L5": 0.0837, "L6": 0.4318}


def test_puma560_gives_the_published_table() -> None:
    t = factor(PUMA, PUMA_L)
    L = PUMA_L
    # The published standard table (Corke & Armstrong-Helouvry 1994): a2 = 0.4318,
    # a3 = 0.0203, d3 = 0.15005 (here L2 + L5 = -0.15), d4 = 0.4318, alphas +-pi/2 except
    # rows 2 and 6; the shoulder height L1 is d1 because the string starts at the floor.
    assert [abs(r.a) for r in t.rows] == pytest.approx([0, L["L3"], L["L4"], 0, 0, 0], abs=1e-12)
    assert [abs(r.d) for r in t.rows] == pytest.approx(
        [L["L1"], 0, abs(L["L2"] + L["L5"]), L["L6"], 0, 0], abs=1e-12)
    assert [abs(r.alpha) for r in t.rows] == pytest.approx(
        [HALF_PI, 0, HALF_PI, HALF_PI, HALF_PI, 0], abs=1e-12)
    assert t.base_is_identity and t.tool_is_identity
    rows = cells(t.to_text())
    assert rows[0][4] == "L1" and rows[1][5] == "L3" and rows[2][5] == "L4"
    assert rows[3][4] == "L6"  # equal to L3 too; L3 is taken by then
    assert rows[2][4] == "L2+L5"  # DHFactor's d3: the two y offsets add up
    # FK: the string composed one transform at a time.
    vals = [("Tz", L["L1"]), ("Rz", 0), ("Ty", L["L2"]), ("Ry", 1), ("Tz", L["L3"]),
            ("Ry", 2), ("Tx", L["L4"]), ("Ty", L["L5"]), ("Tz", L["L6"]), ("Rz", 3),
            ("Ry", 4), ("Rz", 5)]
    steps = [(n, (lambda x, k=v: x[k]) if n[0] == "R" else v) for n, v in vals]
    for q in np.random.default_rng(3).uniform(-math.pi, math.pi, (20, 6)):
        assert np.allclose(t.fk(q), compose(steps, q), atol=1e-12)


def test_robotics_toolbox_printout_of_its_puma560_factors_to_its_fk() -> None:
    # RTB prints its ETS Puma as "tz(0.672) ⊕ Rz(q0) ⊕ ty(-0.2337) ⊕ ...": read as is.
    robot = rtb.models.ETS.Puma560()
    text = str(robot.ets())
    assert "\u2295" in text and "q0" in text
    t = factor(text)
    assert t.variables == tuple(f"q{i}" for i in range(6))
    for q in np.random.default_rng(4).uniform(-math.pi, math.pi, (20, 6)):
        assert np.allclose(t.fk(q), robot.fkine(q).A, atol=1e-12)


# The Stanford arm (Paul 1981; RTB's DH.Stanford: d1 = 0.412, d2 = 0.154, a3 = 0.0203,
# q3 prismatic), written physically: base column, shoulder about y, the boom sliding
# along z, offset -a3 along y, then the wrist.  Derived from the DH product by
# Rx(-pi/2) Rz(q) Rx(pi/2) = Ry(q) and Rx(-pi/2) Tz(d) Rx(pi/2) = Ty(d).
STANFORD = "Rz(q1) Tz(L1) Ry(q2) Ty(L2) Tz(q3) Ty(-L3) Rz(q4 - pi/2) Ry(q5) Rz(q6)"
STANFORD_L = {"L1": 0.412, "L2": 0.154, "L3": 0.0203}


def test_stanford_arm_matches_the_published_model() -> None:
    t = factor(STANFORD, STANFORD_L)
    assert t.types == ("R", "R", "P", "R", "R", "R")
    assert [abs(r.alpha) for r in t.rows] == pytest.approx(
        [HALF_PI, HALF_PI, 0, HALF_PI, HALF_PI, 0], abs=1e-12)
    assert t.rows[0].d == pytest.approx(0.412, abs=1e-12)
    ref = rtb.models.DH.Stanford()
    rng = np.random.default_rng(5)
    for q in rng.uniform(-math.pi, math.pi, (20, 6)):
        q[2] = rng.uniform(0.3048, 1.27)
        assert np.allclose(t.fk(q), ref.fkine(q).A, atol=1e-12)


def test_coupled_variable_makes_a_coupled_row() -> None:
    t = factor("Rz(q1) Tx(1) Rz(2*q1) Tx(1)")
    assert t.variables == ("q1",) and t.coupled and t.rows[1].mimic == ("q1", 2.0, 0.0)
    for q1 in (0.3, -1.0):
        ref = compose([("Rz", q1), ("Tx", 1.0), ("Rz", 2 * q1), ("Tx", 1.0)], np.zeros(0))
        assert np.allclose(t.fk([q1]), ref, atol=1e-12)


# -- agreement with robot.dh() ----------------------------------------------------------

def test_every_example_robot_round_trips_through_its_ets() -> None:
    """table.to_ets() -> factor -> the same FK, on every DH-expressible serial chain of
    every example-robot-data URDF (rows rounded to 1e-10 by the ETS text)."""
    done = 0
    for path in erd_urdfs():
        robot = load_quiet(path)
        for base, tip in serial_chains(robot)[:2]:
            try:
                table = robot.dh(base, tip)
            except NotDHExpressible:
                continue
            back = factor(table.to_ets())
            assert back.dof == table.dof, path.name
            q = np.random.default_rng(done).uniform(-math.pi, math.pi, (30, table.dof))
            assert np.max(np.abs(back.fk(q) - table.fk(q))) < 1e-9, (path.name, tip)
            done += 1
    assert done >= 40


# -- the same refusals, and located errors ----------------------------------------------------

def test_refusals_are_those_of_robot_dh() -> None:
    with pytest.raises(NotDHExpressible) as info:
        factor("Tx(1) Rz(pi/2)")
    assert info.value.code == "dh-not-expressible" and "no movable joint" in str(info.value)
    # Offsets of 1e8 m: float64 resolves them to about 1e8 * 2.2e-16 m, above the 1e-9
    # check (the same chain test_dh_nearparallel refuses as a URDF).
    with pytest.raises(NotDHExpressible) as info:
        factor("Rz(q1) Tx(1e8) Ty(0.3) Rz(0.1) Ry(0.2) Rx(0.3) Rx(q2) Tx(0.3) Ty(1e7) Tz(0.2)")
    assert info.value.code == "dh-ill-conditioned" and "float64" in str(info.value)


@pytest.mark.parametrize(("text", "column", "what"), [
    ("Rz(q1) Tq(1)", 8, "expected a transform Rx, Ry, Rz, Tx, Ty or Tz, found 'Tq'"),
    ("Rz(q1 Tx(1)", 7, "expected ')' closing Rz( at column 3"),
    ("Rz(q1) Tx(len2)", 11, "unknown name 'len2' (the constants given are len1"),
    ("Rz(q1*q2)", 6, "a product of joint variables"),
    ("Rz(q1+q2)", 6, "two joint variables (q1, q2)"),
    ("Rz(q1/q1)", 6, "a division by a joint variable"),
    ("Rz(2*q1)", 1, "q1 first enters as 2*q1; expected q1 or -q1"),
    ("Tx(90deg)", 1, "degrees in a translation"),
    ("Rz(q1) .", 9, "expected a transform after the separator"),
    ("Rz(q1) Tx", 10, "expected '(' after 'Tx'"),
    ("Rz()", 4, "expected a number, pi, a named constant, a joint variable or '('"),
    ("Rz(1/0)", 5, "a division by zero"),
])
def test_bad_strings_name_the_column_and_what_was_expected(text: str, column: int,
                                                           what: str) -> None:
    with pytest.raises(BadArgumentError) as info:
        factor(text, {"len1": 1.0})
    msg = str(info.value)
    assert info.value.code == "ets-syntax"
    assert f"column {column}: {what}" in msg
    # The caret line points at that column under the string.
    lines = msg.splitlines()
    assert lines[1] == f"  {text}" and lines[2] == "  " + " " * (column - 1) + "^"


def test_unknown_name_suggests_a_constant() -> None:
    with pytest.raises(BadArgumentError, match=r"did you mean 'len1'\?"):
        factor("Rz(q1) Tx(len2)", {"len1": 1.0})


def test_notations_read_alike() -> None:
    # MATLAB's '.' separator, '*', degrees, nested parentheses and lower-case names.
    a = factor("Rz(q1).Rx(90deg).Tx(0.5*(1+1))*rz(q2)")
    b = factor("Rz(q1) Rx(pi/2) Tx(1) Rz(q2)")
    q = np.array([0.4, -0.7])
    assert np.allclose(a.fk(q), b.fk(q), atol=1e-15)
    assert [(e.kind, e.axis) for e in parse_ets("tx(1) Ry(2) TZ(3)")] == [
        ("T", 0), ("R", 1), ("T", 2)]
    assert parse_ets("Rz(q2 - pi/4)")[0].const == pytest.approx(-math.pi / 4)


def test_constants_text() -> None:
    assert parse_constants("L1=1,L2=0.5*pi, L3=2*L1") == {
        "L1": 1.0, "L2": pytest.approx(math.pi / 2), "L3": 2.0}
    for bad in ("L1", "L1=q1", "L1=1+", "pi=3", "1x=2"):
        with pytest.raises(BadArgumentError) as info:
            parse_constants(bad)
        assert info.value.code == "ets-syntax", bad
    with pytest.raises(BadArgumentError) as info:
        factor("Tx(L)", {"L": float("nan")})
    assert info.value.code == "ets-syntax"
    with pytest.raises(urdfkit.errors.BadArgumentTypeError):
        factor(42)  # type: ignore[arg-type]


# -- the command line ---------------------------------------------------------------------------

def test_cli_dh_ets(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dh", "--ets", "Rz(q1) Tx(L1) Rz(q2) Tx(L2)", "--let", "L1=1,L2=1"]) == 0
    out = capsys.readouterr().out
    assert "ETS:  Rz(q1) Tx(1) Rz(q2) Tx(1)" in out and "constants: L1 = 1 m" in out
    assert main(["dh", "--ets", PUMA, "--let", ",".join(f"{k}={v}" for k, v in
                                                           PUMA_L.items()),
                 "--format", "json"]) == 0
    data = urdfkit.dh.DHTable.from_json(capsys.readouterr().out)
    assert len(data.rows) == 6 and ("L6", 0.4318, "m") in data.constants


def test_cli_dh_ets_errors(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dh", "--ets", "Rz(q1) Tq(1)"]) == 2
    err = capsys.readouterr().err
    assert "[ets-syntax]" in err and "column 8" in err
    assert main(["dh", "--ets", "Tx(1)"]) == 1
    assert "[dh-not-expressible]" in capsys.readouterr().err
    assert main(["dh", str(EXAMPLES / "planar2.urdf"), "--ets", "Rz(q1)"]) == 2
    assert "cannot go with it" in capsys.readouterr().err
    assert main(["dh"]) == 2
    assert "expected a FILE, or --ets" in capsys.readouterr().err
    assert main(["dh", str(EXAMPLES / "planar2.urdf"), "--let", "L=1"]) == 2
    assert main(["dh", "--ets", "Rz(q1)", "--let", "L"]) == 2
    assert "expected NAME=VALUE" in capsys.readouterr().err
