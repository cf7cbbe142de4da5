"""Text renderings of a [`urdfkit.dh.DHTable`][urdfkit.dh.DHTable]: ETS string, plain text,
Markdown, LaTeX and MATLAB."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from . import DHRow, DHTable

F64 = NDArray[np.float64]

_PI_DENOMINATORS = (1, 2, 3, 4, 6, 12)


def num(x: float, digits: int = 6) -> str:
    """A compact number: ``digits`` significant digits after rounding to 1e-10 (text
    forms hide float noise from the file; the table keeps every digit), no ``-0``."""
    s = f"{round(x, 10):.{digits}g}"
    return "0" if s in ("-0", "0", "-0.0") else s


def pi_fraction(x: float) -> tuple[int, int] | None:
    """(m, k) with x = m·pi/k (to 1e-10) for a small k, or None."""
    for k in _PI_DENOMINATORS:
        m = round(x * k / math.pi)
        if m != 0 and abs(x - m * math.pi / k) < 1e-10:
            g = math.gcd(m, k)
            return m // g, k // g
    return None


def angle(x: float, digits: int = 6, *, latex: bool = False) -> str:
    """An angle (rad) as ``pi/2``-style text when it is a simple multiple of pi."""
    f = pi_fraction(x)
    if f is None:
        return num(x, digits) if latex is False else _tex_num(x)
    m, k = f
    sign = "-" if m < 0 else ""
    m = abs(m)
    if latex:
        pi = "\\pi"
        top = pi if m == 1 else f"{m}{pi}"
        return f"{sign}{top}" if k == 1 else f"{sign}\\frac{{{top}}}{{{k}}}"
    top = "pi" if m == 1 else f"{m}*pi"
    return f"{sign}{top}" if k == 1 else f"{sign}{top}/{k}"


def _var(i: int | str, offset: str, *, latex: bool = False) -> str:
    """``q<i>`` plus an offset; ``i`` may be a ready-made expression (coupled rows)."""
    q = i if isinstance(i, str) else f"q_{{{i}}}" if latex else f"q{i}"
    if offset == "0":
        return q
    if offset.startswith("-"):
        return f"{q} - {offset[1:]}"
    return f"{q} + {offset}"


def variable(table: DHTable, i: int, *, latex: bool = False) -> int | str:
    """Row ``i`` (1-based)'s variable: its index in ``table.variables`` (1-based), or
    for a coupled row the expression ``m*q<k> + o`` of its leader's variable."""
    row = table.rows[i - 1]
    if row.mimic is None:
        return table.variables.index(row.joint) + 1
    lead, m, o = row.mimic
    k = table.variables.index(lead) + 1
    q = f"q_{{{k}}}" if latex else f"q{k}"
    mul = "\\cdot " if latex else "*"
    expr = q if m == 1 else f"-{q}" if m == -1 else f"{num(m)}{mul}{q}"
    return _var(expr, num(o)) if o else expr


def transform_ets(T: F64, digits: int = 12) -> list[str]:
    """Elementary transforms for a rigid transform: translations, then one rotation
    about a coordinate axis or Rz Ry Rx (URDF's rpy)."""
    from .._so3 import matrix_to_rpy

    out: list[str] = []
    for name, v in zip(("Tx", "Ty", "Tz"), T[:3, 3], strict=True):
        if num(float(v), digits) != "0":
            out.append(f"{name}({num(float(v), digits)})")
    R = T[:3, :3]
    if np.allclose(R, np.eye(3), rtol=0.0, atol=1e-10):
        return out
    for k, name in enumerate(("Rx", "Ry", "Rz")):
        i, j = (k + 1) % 3, (k + 2) % 3
        if abs(R[k, k] - 1.0) < 1e-12 and abs(R[k, i]) < 1e-12 and abs(R[k, j]) < 1e-12:
            out.append(f"{name}({angle(math.atan2(R[j, i], R[i, i]), digits)})")
            return out
    r, p, y = (float(v) for v in matrix_to_rpy(R))
    for name, v in (("Rz", y), ("Ry", p), ("Rx", r)):
        if num(v, digits) != "0":
            out.append(f"{name}({angle(v, digits)})")
    return out


def row_ets(i: int | str, row: DHRow, convention: str, digits: int = 12) -> list[str]:
    """The elementary transforms of one row (variable i, 1-based, or an expression)."""
    th = angle(row.theta, digits)
    dd = num(row.d, digits)
    ta = num(row.a, digits)
    al = angle(row.alpha, digits)
    if row.type == "R":
        rz = f"Rz({_var(i, th)})"
        tz = f"Tz({dd})" if dd != "0" else ""
    else:
        rz = f"Rz({th})" if th != "0" else ""
        tz = f"Tz({_var(i, dd)})"
    tx = f"Tx({ta})" if ta != "0" else ""
    rx = f"Rx({al})" if al != "0" else ""
    seq = [rz, tz, tx, rx] if convention == "standard" else [rx, tx, rz, tz]
    return [s for s in seq if s]


def ets(table: DHTable, digits: int = 12) -> str:
    """The whole chain as a Robotics-Toolbox-style ETS string."""
    parts = transform_ets(table.base, digits)
    for i, row in enumerate(table.rows, 1):
        parts += row_ets(variable(table, i), row, table.convention, digits)
    parts += transform_ets(table.tool, digits)
    return " ".join(parts)


def named(x: float, table: DHTable, unit: str, default: str,
          taken: set[str] | None = None) -> str:
    """``default``, or the name of a constant of ``table`` (of that unit) that ``x``
    equals to 1e-12 relative (``L1``, ``-L1``), or of a sum or difference of two
    (``L2+L5``), as DHFactor prints its rows.  Of
    several constants with that value, the first not yet in ``taken`` (the names
    already printed, which this adds to) is chosen, so that equal lengths read
    ``L1`` then ``L2`` down the table."""
    same = [(name, value) for name, value, u in table.constants if u == unit and value != 0.0]

    def close(v: float) -> bool:
        return abs(x - v) <= 1e-12 * max(1.0, abs(v))

    hits = [prefix + name for name, value in same
            for sign, prefix in ((1.0, ""), (-1.0, "-")) if close(sign * value)]
    if not hits and x != 0.0:  # a sum of two, as DHFactor writes d3 = L2+L5
        for i, (n1, v1) in enumerate(same):
            for n2, v2 in same[i + 1:]:
                for v, text in ((v1 + v2, f"{n1}+{n2}"), (v1 - v2, f"{n1}-{n2}"),
                                (v2 - v1, f"{n2}-{n1}"), (-v1 - v2, f"-{n1}-{n2}")):
                    if close(v):
                        return text
    if not hits:
        return default
    if taken is None:
        return hits[0]
    pick = next((h for h in hits if h.lstrip("-") not in taken), hits[0])
    taken.add(pick.lstrip("-"))
    return pick


def _columns(table: DHTable) -> tuple[list[str], list[list[str]]]:
    std = table.convention == "standard"
    head = (["i", "joint", "type", "theta", "d", "a", "alpha", "qlim"] if std else
            ["i", "joint", "type", "alpha(i-1)", "a(i-1)", "theta", "d", "qlim"])
    body: list[list[str]] = []
    taken: set[str] = set()
    for i, r in enumerate(table.rows, 1):
        v = variable(table, i)
        th0 = named(r.theta, table, "rad", angle(r.theta), taken)
        d0 = named(r.d, table, "m", num(r.d), taken)
        th = _var(v, th0) if r.type == "R" else th0
        dd = _var(v, d0) if r.type == "P" else d0
        lim = "-" if r.qlim is None else f"[{num(r.qlim[0], 4)}, {num(r.qlim[1], 4)}]"
        al = named(r.alpha, table, "rad", angle(r.alpha), taken)
        a = named(r.a, table, "m", num(r.a), taken)
        vals = [th, dd, a, al] if std else [al, a, th, dd]
        body.append([str(i), r.joint, r.type, *vals, lim])
    return head, body


def _transform_text(T: F64, identity: bool) -> str:
    if identity:
        return "identity"
    return " ".join(transform_ets(T, 6)) or "identity (to 1e-10)"


def _title(table: DHTable) -> str:
    who = f" of {table.robot}" if table.robot else ""
    where = f", {table.base_link} -> {table.tip_link}" if table.base_link else ""
    n = len(table.rows)
    return f"{table.convention} DH table{who}{where}: {n} joint{'s' * (n != 1)}"


def _variables_text(table: DHTable) -> str | None:
    """``q1 = j1, q2 = j2, ...`` when q's entries are not simply the rows' joints."""
    if table.variables == table.joint_names:
        return None
    rows = set(table.joint_names)
    return ", ".join(f"q{k} = {v}" + ("" if v in rows else " (not in the chain)")
                     for k, v in enumerate(table.variables, 1))


def _check_text(table: DHTable) -> str:
    if table.n_checked == 0:
        return "not verified against a URDF"
    text = (f"verified: max FK error {table.max_error:.2g} over {table.n_checked} "
            "configurations")
    full = table.max_error_full
    if not math.isnan(full):
        text += (" (within the joint limits; the same over full turns)" if full <= table.max_error
                 else f" ({full:.2g} with the revolute joints over full turns)")
    if table.snap_change is not None:
        text += (f"; snapping (eps {table.snap:g}) moved the FK by up to "
                 f"{table.snap_change:.2g} from the unsnapped URDF")
    return text


def text(table: DHTable) -> str:
    """A plain-text report: the table, base, tool, ETS, verification and notes."""
    head, body = _columns(table)
    widths = [max(len(h), *(len(r[k]) for r in body)) for k, h in enumerate(head)]
    lines = [_title(table)]
    for r in [head, *body]:
        lines.append("  " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    lines.append(f"base: {_transform_text(table.base, table.base_is_identity)}")
    lines.append(f"tool: {_transform_text(table.tool, table.tool_is_identity)}")
    lines.append(f"ETS:  {ets(table, 6)}")
    var = _variables_text(table)
    if var:
        lines.append(f"variables: {var}")
    if table.constants:
        lines.append("constants: " + ", ".join(f"{n} = {num(v)} {u}"
                                               for n, v, u in table.constants))
    lines.append(_check_text(table))
    if table.notes:
        lines.append("notes:")
        lines += [f"  - {n}" for n in table.notes]
    return "\n".join(lines)


def markdown(table: DHTable) -> str:
    """A Markdown table with base, tool and verification below it."""
    head, body = _columns(table)
    units = {"theta": "theta (rad)", "alpha": "alpha (rad)", "d": "d (m)", "a": "a (m)",
             "alpha(i-1)": "alpha(i-1) (rad)", "a(i-1)": "a(i-1) (m)"}
    head = [units.get(h, h) for h in head]
    lines = [f"**{_title(table)}**", "", "| " + " | ".join(head) + " |",
             "|" + "|".join("---" for _ in head) + "|"]
    for r in body:
        r = [*r]
        r[1] = f"`{r[1]}`"
        lines.append("| " + " | ".join(r) + " |")
    lines += ["", f"- base: `{_transform_text(table.base, table.base_is_identity)}`",
              f"- tool: `{_transform_text(table.tool, table.tool_is_identity)}`",
              f"- ETS: `{ets(table, 6)}`", f"- {_check_text(table)}"]
    var = _variables_text(table)
    if var:
        lines.append(f"- variables: {var}")
    return "\n".join(lines)


def _tex_num(x: float) -> str:
    s = num(x)
    if "e" in s:
        m, e = s.split("e")
        return f"{m} \\times 10^{{{int(e)}}}"
    return s


def latex(table: DHTable) -> str:
    """A LaTeX ``tabular`` (angles as fractions of pi where exact)."""
    std = table.convention == "standard"
    head = (["$i$", "joint", "$\\theta_i$", "$d_i$", "$a_i$", "$\\alpha_i$"] if std else
            ["$i$", "joint", "$\\alpha_{i-1}$", "$a_{i-1}$", "$\\theta_i$", "$d_i$"])
    lines = ["\\begin{tabular}{clcccc}", "\\hline", " & ".join(head) + " \\\\", "\\hline"]
    for i, r in enumerate(table.rows, 1):
        th = angle(r.theta, latex=True)
        v = variable(table, i, latex=True)
        if r.type == "R":
            th = _var(v, th, latex=True)
        dd = _tex_num(r.d)
        if r.type == "P":
            dd = _var(v, dd, latex=True)
        al = angle(r.alpha, latex=True)
        vals = [th, dd, _tex_num(r.a), al] if std else [al, _tex_num(r.a), th, dd]
        name = r.joint.replace("\\", "\\textbackslash{}").replace("_", "\\_")
        lines.append(f"{i} & \\texttt{{{name}}} & " + " & ".join(f"${v}$" for v in vals)
                     + " \\\\")
    lines += ["\\hline", "\\end{tabular}"]
    return "\n".join(lines)


def _mat(T: F64) -> str:
    rows = ["  " + " ".join(repr(float(v)) for v in row) for row in T]
    return "[\n" + ";\n".join(rows) + "\n]"


def matlab(table: DHTable) -> str:
    """MATLAB code: ``dh = [theta d a alpha]`` (one row per joint), ``sigma`` (1 for
    prismatic), ``base`` and ``tool`` (4x4), all at full precision."""
    mod = table.convention == "modified"
    lines = [f"% {_title(table)}",
             "% dh = [theta d a alpha], one row per joint" +
             (" (Craig: a and alpha are a(i-1), alpha(i-1))" if mod else "") + ";",
             "% theta holds the offset of a revolute joint, d that of a prismatic joint.",
             "dh = ["]
    for r in table.rows:
        vals = " ".join(repr(float(v)) for v in (r.theta, r.d, r.a, r.alpha))
        follows = "" if r.mimic is None else (f", driven by {r.mimic[0]}: "
                                              f"{r.mimic[1]!r} * {r.mimic[0]} + {r.mimic[2]!r}")
        lines.append(f"  {vals};  % {r.joint} ({r.type}{follows})")
    lines.append("];")
    lines.append("sigma = [" + " ".join("1" if r.type == "P" else "0" for r in table.rows)
                 + "];")
    lines.append(f"base = {_mat(table.base)};")
    lines.append(f"tool = {_mat(table.tool)};")
    return "\n".join(lines)
