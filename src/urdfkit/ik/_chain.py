"""A serial chain compiled for the numeric IK inner loop: pose and Jacobian in one pass.

The generic solver path runs the tree's FK engine and assembles the Jacobian from the
link poses it returns.  For the common problem (one tip, a base that is the root or an
ancestor of the tip, only revolute and prismatic joints on the path, mimic joints
allowed) this module does both at once, with everything the loop needs precomputed:

    X_BT = F_0 Rz(th_0) F_1 Rz(th_1) ... F_{k-1} Rz(th_{k-1}) F_k

Each joint's axis a is turned onto z by a constant rotation A (columns e1, e2, a), so
Rot(a, th) = A Rz(th) A^T and Trans(a, d) = A Tz(d) A^T; the constants F_i absorb the
joint origins, the runs of fixed joints between moving ones, and the A, A^T pairs.  A
joint's world axis is then the third column of the pose right after F_i, its origin
that pose's translation, which is all the geometric Jacobian needs.

Batched layout: a pose is kept as H (4, 3, n), the three columns of R and then p, each
over the n problems (batch axis last, every entry a contiguous vector), so that the
constant factor is one GEMM, H <- G_i @ H (G_i = [[R_F^T, 0], [p_F^T, 1]] applied to
the (4, 3n) view), and Rz(th) mixes rows 0 and 1.  For one problem the same
products are generated as straight-line Python code on floats (`scalar_kernels`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..kinematics import KinematicTree, plane_basis
from ..model.joint_types import JointKind, joint_spec

F64 = NDArray[np.float64]

#: Entries of a constant factor this close to 0 are dropped in the scalar products
#: (a pose moves by about 1e-16, far below any IK tolerance; success is decided by the
#: tree's own FK anyway).
_ZERO = 1e-15


@dataclass(frozen=True, slots=True)
class Chain:
    """The compiled chain from the base to one tip (see the module docstring).

    Joint i's value is ``mult[i] * x[col[i]] + off[i]`` where x (nc,) holds the solved
    coordinates (the solver's columns).
    """

    G: F64                       # (k + 1, 4, 4) constant factors in the transposed form
    prismatic: tuple[bool, ...]  # (k,) slides instead of turns
    col: NDArray[np.int64]       # (k,) solved coordinate each joint follows
    mult: F64                    # (k,) multiplier (1 unless a mimic joint)
    off: F64                     # (k,) offset, rad or m (0 unless a mimic joint)
    plain: bool                  # col == 0..k-1, mult == 1, off == 0 (no mimic)
    nc: int
    cache: dict[Any, Any]        # the compiled single-problem kernels

    @property
    def n_joints(self) -> int:
        return len(self.prismatic)


def compile_chain(t: KinematicTree, path: list[int], tip_pose: F64,
                  drive: dict[int, tuple[int, float, float]], nc: int) -> Chain | None:
    """The chain over the joints ``path`` (base to tip order), or None when a joint on it
    is neither fixed (or not moving) nor a revolute/prismatic joint in ``drive``
    (joint index -> (column, multiplier, offset)).  ``tip_pose`` is the constant pose of
    the tip in the last joint's child frame (the identity for a link)."""
    F = np.eye(4)      # the constant accumulated since the last moving joint
    Gs: list[F64] = []
    prism: list[bool] = []
    cols: list[int] = []
    mults: list[float] = []
    offs: list[float] = []
    for j in path:
        spec = joint_spec(t.joint_types[j])
        if spec.kind is JointKind.FIXED or not spec.moves(t.axis[j]):
            F = F @ t.X_PJ[j]
            continue
        if spec.kind not in (JointKind.ROTATION, JointKind.TRANSLATION) or j not in drive:
            return None
        A = np.eye(4)
        A[:3, :3] = plane_basis(t.axis[j])
        F = F @ t.X_PJ[j] @ A
        Gs.append(_transposed(F))
        c, m, o = drive[j]
        prism.append(spec.kind is JointKind.TRANSLATION)
        cols.append(c)
        mults.append(m)
        offs.append(o)
        F = np.eye(4)
        F[:3, :3] = A[:3, :3].T
    F = F @ tip_pose
    Gs.append(_transposed(F))
    k = len(prism)
    col = np.array(cols, dtype=np.int64)
    mult = np.array(mults)
    off = np.array(offs)
    plain = (k == nc and bool(np.all(col == np.arange(k))) and bool(np.all(mult == 1.0))
             and bool(np.all(off == 0.0)))
    return Chain(G=np.array(Gs), prismatic=tuple(prism), col=col, mult=mult, off=off,
                 plain=plain, nc=nc, cache={})


def _transposed(F: F64) -> F64:
    """G with H' = G @ H for H = (columns of R, p) stacked as rows: H' = pose @ F."""
    G = np.zeros((4, 4))
    G[:3, :3] = F[:3, :3].T
    G[3, :3] = F[:3, 3]
    G[3, 3] = 1.0
    return G


# -- batched: structure of arrays, batch axis last -----------------------------------

def pose_jacobian(ch: Chain, x: F64, pose: bool) -> tuple[F64, F64, F64]:
    """Tip rotation columns (3, 3, n) (``R[:, j]`` is ``out[j]``), tip position (3, n)
    and the Jacobian (6 or 3, nc, n) (rows: linear, then angular velocity, base frame)
    for solved coordinates x (nc, n)."""
    n = x.shape[1]
    k = ch.n_joints
    th = x if ch.plain else ch.mult[:, None] * x[ch.col] + ch.off[:, None]
    # cos and sin from t = tan(th / 2): numpy's tan is vectorized, its cos and sin
    # (float64) are not, and the two cost five times the tan and the four products
    # (the same values to 2.2e-16).
    t = np.tan(0.5 * th)
    d = t * t
    c = 1.0 - d
    d += 1.0
    np.reciprocal(d, out=d)
    c *= d
    s = t * d
    s *= 2.0
    rows = 6 if pose else 3
    J = np.empty((rows, k, n))
    # The joint axes go straight into the angular rows (component, joint, problem).
    Z = J[3:] if pose else np.empty((3, k, n))
    Og = np.empty((3, k, n))
    H = np.empty((4, 3, n))
    H[...] = ch.G[0][:, :3, None]
    for i in range(k):
        if i:
            H = (ch.G[i] @ H.reshape(4, 3 * n)).reshape(4, 3, n)
        Z[:, i] = H[2]
        Og[:, i] = H[3]
        if ch.prismatic[i]:
            H[3] += th[i] * H[2]
        else:
            h0 = H[0] * c[i]
            h0 += H[1] * s[i]
            h1 = H[1] * c[i]
            h1 -= H[0] * s[i]
            H[0] = h0
            H[1] = h1
    H = (ch.G[k] @ H.reshape(4, 3 * n)).reshape(4, 3, n)
    p = H[3]
    r = p[:, None] - Og                                  # (3, k, n)
    np.multiply(Z[1], r[2], out=J[0])
    J[0] -= Z[2] * r[1]
    np.multiply(Z[2], r[0], out=J[1])
    J[1] -= Z[0] * r[2]
    np.multiply(Z[0], r[1], out=J[2])
    J[2] -= Z[1] * r[0]
    for i in range(k):
        if ch.prismatic[i]:
            J[:3, i] = Z[:, i]
            if pose:
                J[3:, i] = 0.0
    if not ch.plain:
        Jc = np.zeros((rows, ch.nc, n))
        for i in range(k):
            Jc[:, ch.col[i]] += ch.mult[i] * J[:, i]
        J = Jc
    return H[:3], p, J


def rotation_residual(TR: F64, Rc: F64) -> tuple[F64, F64, F64]:
    """Rotation vectors (3, n) and angles (n,) of M = TR R^T, and M (3, 3, n), for
    target rotations TR (3, 3, n) and rotations given by their columns Rc (3, 3, n)
    (``R[:, j] = Rc[j]``).

    From the trace and the skew part of M (M[a, b] = sum_j TR[a, j] R[b, j]), accurate
    except near pi, where the skew part vanishes: the caller redoes angles > 3 from
    the full matrix."""
    M = np.einsum("ajn,jbn->abn", TR, Rc)
    vx = 0.5 * (M[2, 1] - M[1, 2])
    vy = 0.5 * (M[0, 2] - M[2, 0])
    vz = 0.5 * (M[1, 0] - M[0, 1])
    sv = np.sqrt(vx * vx + vy * vy + vz * vz)
    cth = 0.5 * (M[0, 0] + M[1, 1] + M[2, 2] - 1.0)
    ang = np.arctan2(sv, cth)
    kk = np.where(sv > 1e-300, ang / np.where(sv > 1e-300, sv, 1.0), 1.0)
    rv = np.stack([vx * kk, vy * kk, vz * kk])
    return rv, ang, M


def spd_solve(A: F64, b: F64) -> F64:
    """x (m, n) with A x = b for symmetric positive definite A (m, m, n), b (m, n).

    A Cholesky factorization written over the batch vectors (only A's lower triangle
    is read): numpy's batched solve pays a per-matrix overhead that dominates 6 x 6
    systems.  Few systems go to LAPACK, where this code's fixed cost dominates."""
    m, _, n = A.shape
    if n < _FEW_SYSTEMS:
        At = np.ascontiguousarray(A.transpose(2, 0, 1))
        res: F64 = np.linalg.solve(At, b.T[:, :, None])[:, :, 0].T
        return res
    L: list[list[F64]] = [[] for _ in range(m)]
    inv_d: list[F64] = []
    for i in range(m):
        Li = L[i]
        for j in range(i + 1):
            Lj = L[j]
            if j:
                acc = A[i, j] - Li[0] * Lj[0]
                for q in range(1, j):
                    acc -= Li[q] * Lj[q]
            else:
                acc = A[i, j]
            if i == j:
                inv_d.append(1.0 / np.sqrt(np.maximum(acc, 1e-300)))
            else:
                Li.append(acc * inv_d[j])
    y: list[F64] = []
    for i in range(m):
        acc = b[i]
        if i:
            acc = acc - L[i][0] * y[0]
            for q in range(1, i):
                acc -= L[i][q] * y[q]
        y.append(acc * inv_d[i])
    x: list[F64] = [y[0]] * m
    for i in reversed(range(m)):
        acc = y[i]
        if i + 1 < m:
            acc = acc - L[i + 1][i] * x[i + 1]
            for q in range(i + 2, m):
                acc -= L[q][i] * x[q]
        x[i] = acc * inv_d[i]
    return np.stack(x)


#: Below this many systems `spd_solve` calls LAPACK.
_FEW_SYSTEMS = 32
#: Below this many problems `damped_step` uses batched matrix products and LAPACK.
_FEW_PROBLEMS = 128
#: From this many problems on, `damped_step` forms only the lower triangle of J J^T
#: (one call per entry; fewer calls, the full product, pay below).
_WIDE = 2048


def damped_step(J: F64, e: F64, lam: F64) -> F64:
    """dx (nc, n) minimizing |J dx - e|^2 + lam |dx|^2 for J (m, nc, n), e (m, n),
    lam (n,): in the m x m form J^T (J J^T + lam I)^-1 e when m <= nc, else
    (J^T J + lam I)^-1 J^T e."""
    m, nc, n = J.shape
    if n < _FEW_PROBLEMS:
        # Few problems: numpy's batched matrix products and LAPACK, three calls in all
        # (the column-wise code below costs a fixed ~200 numpy calls).
        Jt = np.ascontiguousarray(np.moveaxis(J, 2, 0))          # (n, m, nc)
        JtT = Jt.transpose(0, 2, 1)
        if m <= nc:
            A = Jt @ JtT
            A += lam[:, None, None] * np.eye(m)
            small: F64 = (JtT @ np.linalg.solve(A, e.T[:, :, None]))[:, :, 0].T
            return small
        A = JtT @ Jt
        A += lam[:, None, None] * np.eye(nc)
        res: F64 = np.linalg.solve(A, JtT @ e.T[:, :, None])[:, :, 0].T
        return res
    if m <= nc:
        if n >= _WIDE:
            # Only the lower triangle, which is all `spd_solve` reads.
            A = np.empty((m, m, n))
            for i in range(m):
                for j in range(i + 1):
                    np.einsum("kn,kn->n", J[i], J[j], out=A[i, j])
        else:
            A = np.einsum("ikn,jkn->ijn", J, J)
        for i in range(m):
            A[i, i] += lam
        y = spd_solve(A, e)
        out: F64 = np.einsum("ikn,in->kn", J, y)
        return out
    A = np.einsum("ikn,iln->kln", J, J)
    for i in range(nc):
        A[i, i] += lam
    return spd_solve(A, np.einsum("ikn,in->kn", J, e))


# -- one problem: straight-line code for this chain ------------------------------------
#
# At one problem per call numpy's per-call overhead dominates, and even a loop over the
# chain's factors in Python costs more than the arithmetic.  So the pose, Jacobian and
# residual of this chain, and the damped solve of its size, are written out as Python
# source once per chain (floats by repr, which round-trips exactly; entries of the
# constants within 1e-15 of 0 dropped), compiled, and cached on the chain.  The same
# technique as `dataclasses` uses for ``__init__``; the source holds numbers only.

def _lin(terms: list[tuple[float, str]]) -> str:
    """Source of sum(coefficient * variable), 0.0 when empty."""
    out: list[str] = []
    for g, v in terms:
        if g == 1.0:
            s = v
        elif g == -1.0:
            s = f"-{v}"
        else:
            s = f"{g!r}*{v}"
        out.append(s if not out or s.startswith("-") else "+" + s)
    return "".join(out).replace("+-", "-") if out else "0.0"


def _fk_source(ch: Chain, pose: bool) -> str:
    """Source of ``evaluate(x, T)``: x the solved coordinates (a sequence of nc
    floats), T the target as 12 floats (rotation rows, then position) -> (residual,
    Jacobian columns flat (nc * m, column after column), position error (m), rotation
    angle (rad), unweighted cost |e|^2, whether the angle is near pi (then the residual
    holds the tip rotation instead, and the rotation part and cost are to be redone))."""
    k = ch.n_joints
    L = ["def evaluate(x, T, cos=cos, sin=sin, sqrt=sqrt, atan2=atan2):"]
    L.append("    " + ", ".join(f"x{i}" for i in range(ch.nc)) + ", = x")
    for i in range(k):
        src = f"x{int(ch.col[i])}"
        m, o = float(ch.mult[i]), float(ch.off[i])
        th = src if (m == 1.0 and o == 0.0) else f"({m!r}*{src}+{o!r})"
        if ch.prismatic[i]:
            L.append(f"    t{i} = {th}")
        else:
            L.append(f"    C{i} = cos({th}); S{i} = sin({th})")
    cols = ("a", "b", "c")
    L.append("    a0, a1, a2, b0, b1, b2, c0, c1, c2, p0, p1, p2 = "
             "1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0")
    for f in range(k + 1):
        G = ch.G[f]
        lhs: list[str] = []
        rhs: list[str] = []
        for r in range(4):
            for comp in range(3):
                terms = [(float(G[r, m]), f"{cols[m]}{comp}") for m in range(3)
                         if abs(G[r, m]) > _ZERO]
                if r == 3:
                    terms.append((1.0, f"p{comp}"))
                    var = f"p{comp}"
                else:
                    var = f"{cols[r]}{comp}"
                expr = _lin(terms)
                if expr != var:
                    lhs.append(var)
                    rhs.append(expr)
        if lhs:
            L.append(f"    {', '.join(lhs)} = {', '.join(rhs)}")
        if f == k:
            break
        L.append(f"    z{f}_0, z{f}_1, z{f}_2, o{f}_0, o{f}_1, o{f}_2 = c0, c1, c2, p0, p1, p2")
        if ch.prismatic[f]:
            L.append(f"    p0, p1, p2 = p0+t{f}*c0, p1+t{f}*c1, p2+t{f}*c2")
        else:
            C, S = f"C{f}", f"S{f}"
            L.append(f"    a0, a1, a2, b0, b1, b2 = {C}*a0+{S}*b0, {C}*a1+{S}*b1, {C}*a2+{S}*b2, "
                     f"{C}*b0-{S}*a0, {C}*b1-{S}*a1, {C}*b2-{S}*a2")
    # Joint columns (linear, angular), then the solver's columns.
    m = 6 if pose else 3
    jc: list[list[str]] = []
    for i in range(k):
        z = [f"z{i}_{d}" for d in range(3)]
        if ch.prismatic[i]:
            jc.append(z + ["0.0"] * 3)
            continue
        L.append(f"    r0, r1, r2 = p0-o{i}_0, p1-o{i}_1, p2-o{i}_2")
        L.append(f"    v{i}_0, v{i}_1, v{i}_2 = {z[1]}*r2-{z[2]}*r1, {z[2]}*r0-{z[0]}*r2, "
                 f"{z[0]}*r1-{z[1]}*r0")
        jc.append([f"v{i}_{d}" for d in range(3)] + z)
    flat: list[str] = []
    for cidx in range(ch.nc):
        members = [i for i in range(k) if int(ch.col[i]) == cidx]
        for row in range(m):
            terms = [(float(ch.mult[i]), jc[i][row]) for i in members if jc[i][row] != "0.0"]
            flat.append(_lin(terms))
    L.append("    e0, e1, e2 = T[9]-p0, T[10]-p1, T[11]-p2")
    L.append("    pos = sqrt(e0*e0+e1*e1+e2*e2)")
    L.append("    J = (" + ", ".join(flat) + ",)")
    if not pose:
        L.append("    return (e0, e1, e2), J, pos, 0.0, pos*pos, False")
    else:
        # M = T_R R^T: M[a][b] = row a of T_R . row b of R; R's row i is (a_i, b_i, c_i).
        L.append("    m01 = T[0]*a1+T[1]*b1+T[2]*c1; m10 = T[3]*a0+T[4]*b0+T[5]*c0")
        L.append("    m02 = T[0]*a2+T[1]*b2+T[2]*c2; m20 = T[6]*a0+T[7]*b0+T[8]*c0")
        L.append("    m12 = T[3]*a2+T[4]*b2+T[5]*c2; m21 = T[6]*a1+T[7]*b1+T[8]*c1")
        L.append("    tr = T[0]*a0+T[1]*b0+T[2]*c0+T[3]*a1+T[4]*b1+T[5]*c1+T[6]*a2+T[7]*b2"
                 "+T[8]*c2")
        L.append("    vx = 0.5*(m21-m12); vy = 0.5*(m02-m20); vz = 0.5*(m10-m01)")
        L.append("    sv = sqrt(vx*vx+vy*vy+vz*vz)")
        L.append("    ang = atan2(sv, 0.5*(tr-1.0))")
        L.append("    kk = ang/sv if sv > 1e-300 else 1.0")
        L.append("    if ang > 3.0:")
        L.append("        return ((e0, e1, e2, (a0, b0, c0, a1, b1, c1, a2, b2, c2)), J, pos, ang,"
                 " 0.0, True)")
        L.append("    r0, r1, r2 = vx*kk, vy*kk, vz*kk")
        L.append("    return (e0, e1, e2, r0, r1, r2), J, pos, ang, "
                 "pos*pos+r0*r0+r1*r1+r2*r2, False")
    return "\n".join(L) + "\n"


def _gram_terms(m: int, nc: int) -> list[tuple[int, int, str]]:
    """(i, j, sum) for the lower triangle of the step's matrix, J J^T when m <= nc
    (J given column after column as j<c>_<row>), J^T J otherwise."""
    out = []
    n = min(m, nc)
    for i in range(n):
        for j in range(i + 1):
            if m <= nc:
                terms = "+".join(f"j{c}_{i}*j{c}_{j}" for c in range(nc))
            else:
                terms = "+".join(f"j{i}_{r}*j{j}_{r}" for r in range(m))
            out.append((i, j, terms))
    return out


def _solve_lines(m: int, nc: int) -> list[str]:
    """The right-hand side b (e, or J^T e), the Cholesky factors of the matrix named
    A<i>_<j> (pivots clamped at 1e-300), then L y = b and L^T z = y."""
    n = min(m, nc)
    L = []
    if m <= nc:
        L.append("    " + ", ".join(f"b{i}" for i in range(n)) + ", = e")
    else:
        for c in range(nc):
            L.append(f"    b{c} = " + "+".join(f"j{c}_{r}*e{r}" for r in range(m)))
    for i in range(n):
        for j in range(i + 1):
            acc = f"A{i}_{j}" + "".join(f"-L{i}_{q}*L{j}_{q}" for q in range(j))
            if i == j:
                L.append(f"    d{i} = {acc}")
                L.append(f"    d{i} = 1.0/sqrt(1e-300 if d{i} < 1e-300 else d{i})")
            else:
                L.append(f"    L{i}_{j} = ({acc})*d{j}")
    for i in range(n):
        acc = f"b{i}" + "".join(f"-L{i}_{q}*y{q}" for q in range(i))
        L.append(f"    y{i} = ({acc})*d{i}")
    for i in reversed(range(n)):
        acc = f"y{i}" + "".join(f"-L{q}_{i}*z{q}" for q in range(i + 1, n))
        L.append(f"    z{i} = ({acc})*d{i}")
    return L


def _step_outputs(m: int, nc: int) -> list[str]:
    """The step, joint by joint: J^T z when m <= nc, else z."""
    if m <= nc:
        return ["+".join(f"j{c}_{i}*z{i}" for i in range(m)) for c in range(nc)]
    return [f"z{c}" for c in range(nc)]


def _solve_source(m: int, nc: int) -> str:
    """Source of ``step(J, e, lam)``: the damped least-squares step (nc floats) for a
    Jacobian given column after column (nc * m floats) and a residual (m floats)."""
    L = ["def step(J, e, lam, sqrt=sqrt):"]
    L.append("    " + ", ".join(f"j{c}_{i}" for c in range(nc) for i in range(m)) + ", = J")
    L.append("    " + ", ".join(f"e{i}" for i in range(m)) + ", = e")
    for i, j, terms in _gram_terms(m, nc):
        L.append(f"    A{i}_{j} = {terms}" + ("+lam" if i == j else ""))
    L += _solve_lines(m, nc)
    L.append("    return [" + ", ".join(_step_outputs(m, nc)) + "]")
    return "\n".join(L) + "\n"


def _advance_source(m: int, nc: int, walls: list[int], lo: list[float], hi: list[float],
                    turns: set[int], wrap: list[int]) -> str:
    """Source of ``advance(x, e, J, lam, G, hold)``: the damped step of `_solve_source`
    from x with the columns of J in ``hold`` (joint positions) zeroed, and the limits
    applied (whole turns for ``turns``, then clipping to [lo, hi], then wrapping to
    [-pi, pi) for ``wrap``); returned with the Gram entries G of the step's matrix
    (J J^T or J^T J, without lambda) for the next call with the same J and ``hold``
    (pass None to compute them) and the step itself (before the limits).  With ``hold``
    None, None when a joint in ``walls`` sits on a limit: the caller then decides which
    joints to hold.  The same operations, in the same order, as `_solve_source` on the
    held J followed by the limits."""
    L = ["def advance(x, e, J, lam, G, hold, sqrt=sqrt, ceil=ceil):"]
    L.append("    " + ", ".join(f"x{c}" for c in range(nc)) + ", = x")
    tests = ([f"x{k} <= {lo[k] + 1e-12!r}" for k in walls if math.isfinite(lo[k])]
             + [f"x{k} >= {hi[k] - 1e-12!r}" for k in walls if math.isfinite(hi[k])])
    if tests:
        L.append("    if hold is None and (" + " or ".join(tests) + "):")
        L.append("        return None")
    L.append("    " + ", ".join(f"j{c}_{i}" for c in range(nc) for i in range(m)) + ", = J")
    L.append("    if hold is not None:")
    for c in range(nc):
        L.append(f"        if {c} in hold:")
        L.append("            " + " = ".join(f"j{c}_{i}" for i in range(m)) + " = 0.0")
    L.append("    " + ", ".join(f"e{i}" for i in range(m)) + ", = e")
    gram = _gram_terms(m, nc)
    names = [f"A{i}_{j}" for i, j, _ in gram]
    L.append("    if G is None:")
    L += [f"        A{i}_{j} = {terms}" for i, j, terms in gram]
    L.append("        G = (" + ", ".join(names) + ",)")
    L.append("    else:")
    L.append("        " + ", ".join(names) + ", = G")
    for i in range(min(m, nc)):
        L.append(f"    A{i}_{i} = A{i}_{i}+lam")
    L += _solve_lines(m, nc)
    two_pi = 2.0 * math.pi
    for c, d in enumerate(_step_outputs(m, nc)):
        L.append(f"    u{c} = {d}")
        L.append(f"    v{c} = x{c}+u{c}")
        if c in turns:
            L.append(f"    if v{c} > {hi[c]!r}:")
            L.append(f"        v{c} -= {two_pi!r}*ceil((v{c}-{hi[c]!r})/{two_pi!r})")
            L.append(f"    elif v{c} < {lo[c]!r}:")
            L.append(f"        v{c} += {two_pi!r}*ceil(({lo[c]!r}-v{c})/{two_pi!r})")
        # (An infinite limit never clips.)
        clip = [(f"v{c} < {lo[c]!r}", lo[c])] if math.isfinite(lo[c]) else []
        clip += [(f"v{c} > {hi[c]!r}", hi[c])] if math.isfinite(hi[c]) else []
        for k, (cond, val) in enumerate(clip):
            L.append(f"    {'if' if k == 0 else 'elif'} {cond}:")
            L.append(f"        v{c} = {val!r}")
        if c in wrap:
            L.append(f"    v{c} = (v{c}+{math.pi!r})%{two_pi!r}-{math.pi!r}")
    L.append("    return [" + ", ".join(f"v{c}" for c in range(nc)) + "], G, ["
             + ", ".join(f"u{c}" for c in range(nc)) + "]")
    return "\n".join(L) + "\n"


def advance_kernel(ch: Chain, pose: bool, walls: list[int], lo: list[float],
                   hi: list[float], turns: set[int], wrap: list[int]) -> Any:
    """``advance`` (`_advance_source`) for one problem on this chain with these limits,
    compiled once and cached on the chain (a chain belongs to one solver setup)."""
    key = ("advance", pose)
    got = ch.cache.get(key)
    if got is None:
        env: dict[str, Any] = {"sqrt": math.sqrt, "ceil": math.ceil}
        src = _advance_source(6 if pose else 3, ch.nc, walls, lo, hi, turns, wrap)
        exec(compile(src, "<urdfkit.ik advance>", "exec"), env)
        got = ch.cache[key] = env["advance"]
    return got


def scalar_kernels(ch: Chain, pose: bool) -> tuple[Any, Any]:
    """``(evaluate, step)`` for one problem on this chain (see `_fk_source` and
    `_solve_source`), compiled once and cached on the chain."""
    key = ("scalar", pose)
    got = ch.cache.get(key)
    if got is None:
        env: dict[str, Any] = {"cos": math.cos, "sin": math.sin, "sqrt": math.sqrt,
                               "atan2": math.atan2}
        exec(compile(_fk_source(ch, pose), "<urdfkit.ik chain>", "exec"), env)
        exec(compile(_solve_source(6 if pose else 3, ch.nc), "<urdfkit.ik step>", "exec"),
             env)
        got = ch.cache[key] = (env["evaluate"], env["step"])
    return got
