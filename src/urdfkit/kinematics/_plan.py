"""Compiled forward-kinematics programs: the batched and single-configuration engines.

A `Plan` is compiled once per (tree, requested links) and cached on the tree.
It lists only the joints that the requested links depend on.

Batched engine.  Poses are kept as structure-of-arrays buffers of shape (4, 4n): for
each of the four columns of a 4x4 pose, its rows 0..3 over a chunk of ``n``
configurations, each entry a contiguous vector (row 3 is the constant bottom row).
A revolute or prismatic joint about a coordinate axis e_k moves two columns (or
one): Rot(e_k, q) mixes columns k+1 and k+2, Trans(q e_k) adds q times column k to
column 3.  Any other axis ``a`` is first turned onto z by a constant rotation A
(columns e1, e2, a; see [`urdfkit.tree.plane_basis`][urdfkit.kinematics.tree.plane_basis]):

    X_WC = X_WP @ X_PJ @ Rot(a, q) = (X_WP @ X_PJ @ A) @ Rz(q) @ A^T

so a link is held as a buffer ``Y`` and a constant ``K`` with X_WC = Y @ K.  Each
moving joint costs one small GEMM with a constant (``K_parent @ X_PJ @ A``, which
also absorbs chains of fixed joints) and then a few vector operations.  When that
constant's rotation only permutes and negates axes (common: rpy multiples of pi/2),
and the joint is the parent's last reader, there is no GEMM: the joint works in
place in the parent's buffer, whose columns are then held permuted and negated
(L = P @ Pi, Pi folded into later constants), and the translation adds one column
multiple per nonzero entry.  Entries within 1e-15 of 0 or +-1 count as exact there,
which moves a pose by about 1e-16; so do an axis's components within 1e-15 of 0 when
deciding that it is a coordinate axis.  Batches run
in chunks of `CHUNK` configurations so the working set stays in cache, and
each requested link's poses are copied out as one block per chunk.

A requested link whose joint is revolute about e_z or e_x, or prismatic, and that
needs no constant after it (K = I) is instead computed in place in the output, as
(n, 4, 4) matrices: one GEMM with the constant, then the rotation as one complex
multiply per row (columns (0, 1) or (1, 2) seen as a complex number, times e^{-iq}).
That avoids the strided copy out of the buffers, which costs more than the joint.

Single-configuration engine.  Each joint's local transform is linear in
(1, sin q, cos q) or (1, q), so all of them come from one batched product with
constant bases; they are then composed level by level down the tree.

Both engines pick a path by the joint spec's kind
([`urdfkit.model.joint_types`][urdfkit.model.joint_types]): rotations and
translations take the paths above; a compound joint (planar, floating) runs its
spec's in-place kernel on the buffer's columns, Y <- Y @ (A^T M(q) A), with the spec's
constant frame A folded into the constant before it and A^T into the one after (a
planar joint in its plane basis is two column updates and one turn).  A compound
spec without a kernel has its transform's rows applied as a 3x3 product.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..model.joint_types import JointKind, JointSpec, joint_spec
from .tree import KinematicTree, plane_basis

F64 = NDArray[np.float64]

#: Configurations per chunk in the batched engine, at most; a plan picks fewer when
#: its buffers would not fit in `_CACHE_BYTES`.
CHUNK = 6144

#: The working set a chunk aims at (about half of a 2 MB L2 cache).
_CACHE_BYTES = 5 << 18

# The fast paths, keyed by the joint spec's kind: a rotation or translation about an
# axis mixes or adds buffer columns; a compound joint (planar, floating) applies its
# spec's transform, (n, nq) -> (n, 4, 4), to the columns.
_REV, _PRI, _GEN = JointKind.ROTATION, JointKind.TRANSLATION, JointKind.COMPOUND
_EYE4 = np.eye(4)


@dataclass(frozen=True, slots=True)
class _Op:
    kind: JointKind  # _REV, _PRI or _GEN
    src: int       # parent buffer slot, -1 for the identity (root)
    dst: int       # buffer slot written
    CT: F64        # (4, 4) C^T for the GEMM, or the (4, 3, 1) initial rows when src == -1
    row: int       # first row in the value table (prismatic: 1 row; compound: nq rows)
    trig: int      # row in the cos/sin tables (revolute), else -1
    cols: tuple[int, int, int]  # (i, j, k): the motion is about/along column k, mixing i, j
    C: F64         # (4, 4) the constant itself (for poses held in the output)
    out_src: int   # the parent pose is held in the output at this position, else -1
    out_dst: int   # the pose is written in the output at this position (dst unused), else -1
    inplace: bool  # no GEMM: dst is the parent's slot, whose columns CT only permutes
    flip: bool     # in place: the turn (or the slide) has the opposite sign
    fma: tuple[tuple[int, float], ...]  # in place: column 3 += value * column c
    spec: JointSpec | None  # compound: the joint's spec (its transform), else None
    axis: F64      # compound: the joint's unit axis


@dataclass(frozen=True, slots=True)
class _Out:
    target: int    # position in the output
    src: int       # buffer slot, -1 for a constant pose
    K: F64 | None   # (4, 4) constant to apply, None when it is the identity
    const: F64     # (4, 4) the pose when src == -1
    out_src: int   # the pose is held in the output at this position (src unused), else -1


class _Rows:
    """A table of scalar joint values, each ``mult * q[qcol] + off`` (q[dof] is 0)."""

    __slots__ = ("mult", "off", "qcol", "tree")

    def __init__(self, tree: KinematicTree) -> None:
        self.tree = tree
        self.qcol: list[int] = []
        self.mult: list[float] = []
        self.off: list[float] = []

    def add(self, j: int, k: int = 0, scale: float = 1.0) -> int:
        """Append coordinate ``k`` of joint ``j`` (times ``scale``); returns its row."""
        t = self.tree
        if t.q_index[j] >= 0:
            self.qcol.append(int(t.q_index[j]) + k)
            self.mult.append(scale)
            self.off.append(0.0)
        else:  # a mimic joint: follow its (folded) source
            src = int(t.mimic_src[j])
            self.qcol.append(int(t.q_index[src]) if src >= 0 else t.dof)
            self.mult.append(scale * float(t.mimic_mult[j]))
            self.off.append(scale * float(t.mimic_off[j]))
        return len(self.qcol) - 1

    def table(self) -> _Table:
        return _Table(np.array(self.qcol, dtype=np.int64), np.array(self.mult)[:, None],
                      np.array(self.off)[:, None],
                      any(m != 1.0 for m in self.mult) or any(o != 0.0 for o in self.off))


@dataclass(frozen=True, slots=True)
class _Table:
    qcol: NDArray[np.int64]
    mult: F64      # (rows, 1)
    off: F64       # (rows, 1)
    affine: bool

    def gather(self, qT: F64) -> F64:
        """The values (rows, n) from transposed configurations qT (dof + 1, n)."""
        V = qT[self.qcol]
        if self.affine:
            V *= self.mult
            V += self.off
        return V


@dataclass(frozen=True, slots=True)
class _RawOp:
    kind: JointKind
    src: int       # parent node, -1 for the identity
    node: int
    C: F64
    row: int
    trig: int
    cols: tuple[int, int, int]
    spec: JointSpec | None
    axis: F64


@dataclass(frozen=True, slots=True)
class _RawOut:
    target: int
    src: int       # node, -1 for a constant pose
    K: F64


@dataclass(frozen=True, slots=True)
class Plan:
    """A compiled forward-kinematics program for a set of target links."""

    targets: tuple[int, ...]
    steps: tuple[_Op | _Out, ...]
    n_slots: int
    chunk: int                # configurations per chunk
    n_cplx: int               # revolute joints turned as complex pairs in the output
    lin: _Table               # values used linearly (prismatic) or by a transform (compound)
    half: _Table              # half angles (revolute)
    single: _Table            # every value, for the single-configuration engine
    # single-configuration engine
    s_P: F64                        # (n, 3, 16) local transform = c0 P0 + c1 P1 + c2 P2
    s_coef: F64                     # (n, 3) coefficient template [1, 0, 0]
    s_rev: NDArray[np.int64]        # local indices of links with a revolute parent joint
    s_rev_row: NDArray[np.int64]    # their value rows
    s_pri: NDArray[np.int64]        # positions of prismatic joints
    s_pri_row: NDArray[np.int64]
    s_gen: tuple[tuple[int, int, int, JointSpec], ...]  # (position, joint, row, spec): compound
    s_steps: tuple[NDArray[np.int64], ...]   # ancestor index of each pointer-jumping step
    s_all: bool                     # the targets are every link in order
    s_out: NDArray[np.int64]        # link index of each target


#: Constant entries this close to 0 or 1 count as exact (cos(pi/2) is 6e-17).
_SNAP = 1e-15


def _signed_permutation(R: F64) -> tuple[list[int], list[float]] | None:
    """``(order, sign)`` with R[order[c], c] = sign[c] = +-1 and zeros elsewhere, or None."""
    A = np.abs(R)
    order = [int(k) for k in np.argmax(A, axis=0)]
    if sorted(order) != [0, 1, 2]:
        return None
    for c, k in enumerate(order):
        if abs(A[k, c] - 1.0) > _SNAP or A[:, c].sum() - A[k, c] > _SNAP:
            return None
    return order, [float(np.sign(R[k, c])) for c, k in enumerate(order)]


def _chunk(n_slots: int, in_out: bool) -> int:
    """Configurations per chunk: the buffers and temporaries (and, when poses are
    computed in the output, about three output blocks) fit in `_CACHE_BYTES`."""
    per_config = 8 * (16 * n_slots + 6) + (384 if in_out else 0)
    return max(1024, min(CHUNK, _CACHE_BYTES // per_config // 1024 * 1024))


def get_plan(tree: KinematicTree, targets: tuple[int, ...]) -> Plan:
    """The cached plan computing the poses of link indices ``targets``."""
    key = ("plan", targets)
    plan = tree._cache.get(key)
    if plan is None:
        plan = _compile(tree, targets)
        tree._cache[key] = plan
    assert isinstance(plan, Plan)
    return plan


def _compile(tree: KinematicTree, targets: tuple[int, ...]) -> Plan:
    needed = np.zeros(tree.n_links, dtype=bool)
    for t in targets:
        cur = t
        while cur >= 0 and not needed[cur]:
            needed[cur] = True
            cur = int(tree.parent[cur])
    want: dict[int, list[int]] = {}
    for pos, t in enumerate(targets):
        want.setdefault(t, []).append(pos)

    # Value tables: linear values, half angles (for the tangent half-angle formulas).
    lin = _Rows(tree)
    half = _Rows(tree)

    # Walk the needed links parents-first: each link is (node, K) with X_WL = Y[node] @ K.
    rep: dict[int, tuple[int, F64]] = {int(tree.topo_order[0]): (-1, _EYE4)}
    raw: list[_RawOp | _RawOut] = []   # steps before buffer-slot allocation
    n_nodes = 0
    for link in tree.topo_order:
        link = int(link)
        if not needed[link]:
            continue
        j = int(tree.parent_joint_index[link])
        if j >= 0:
            node_p, K_p = rep[int(tree.parent[link])]
            spec = joint_spec(tree.joint_types[j])
            a = tree.axis[j]
            if not spec.moves(a):
                rep[link] = (node_p, K_p @ tree.X_PJ[j])
            else:
                kind = spec.kind
                sign = 1.0
                A = np.eye(4)
                cols = (0, 1, 2)
                if kind is _GEN:
                    if spec.kernel_fn is not None and spec.frame_fn is not None:
                        A[:3, :3] = spec.frame_fn(np.asarray(a, dtype=np.float64))
                else:
                    n = np.array(a)
                    k = int(np.argmax(np.abs(n)))
                    if n[k] < 0:
                        n, sign = -n, -1.0     # Rot(-n, q) = Rot(n, -q)
                    if n[k] > 0.0 and float(np.abs(n).sum() - n[k]) <= _SNAP:
                        # A coordinate axis e_k: the motion mixes the other two columns
                        # directly.
                        # The test is on the other components (the 1e-15 rule), not on
                        # n[k] == 1: normalizing (1e-8, -1, 0) gives y = -1 exactly.
                        cols = ((k + 1) % 3, (k + 2) % 3, k)
                    else:
                        A[:3, :3] = plane_basis(n)
                C = K_p @ tree.X_PJ[j] @ A
                t_row = row = -1
                if kind is _REV:
                    t_row = half.add(j, 0, 0.5 * sign)
                elif kind is _PRI:
                    row = lin.add(j, 0, sign)
                else:
                    row = lin.add(j, 0)
                    for k in range(1, spec.nq):
                        lin.add(j, k)
                raw.append(_RawOp(kind, node_p, n_nodes, C, row, t_row, cols,
                                  spec if kind is _GEN else None, np.array(a)))
                rep[link] = (n_nodes, A.T.copy())
                n_nodes += 1
        for pos in want.get(link, ()):
            node, K = rep[link]
            raw.append(_RawOut(pos, node, K))

    # Poses held in the output: a revolute joint about e_z or e_x (its columns pair up
    # as complex numbers) or a prismatic joint whose link is requested as is (K = I).
    kinds = {r.node: r for r in raw if isinstance(r, _RawOp)}
    in_out: dict[int, int] = {}
    for r in raw:
        if isinstance(r, _RawOut) and r.src >= 0 and r.src not in in_out:
            op = kinds[r.src]
            if (np.array_equal(r.K, _EYE4)
                    and (op.kind is _PRI or (op.kind is _REV and op.cols[0] < 2))):
                in_out[r.src] = r.target

    # Buffer slots: a node's slot is reused once its last reader has run.  A buffer
    # holds its pose's columns in some order and with some signs, L = P @ Pi: when a
    # joint's constant only permutes (and negates) the parent's columns and the joint
    # is the parent's last reader, it works in place in the parent's buffer, with no
    # GEMM (the translation adds one column multiple per nonzero entry).
    last: dict[int, int] = {}
    for i, r in enumerate(raw):
        if r.src >= 0:
            last[r.src] = i
    slot_of: dict[int, int] = {-1: -1}
    pi_of: dict[int, F64] = {-1: _EYE4}
    free: list[int] = []
    n_slots = 0
    steps: list[_Op | _Out] = []
    for i, r in enumerate(raw):
        o_src = in_out.get(r.src, -1)
        soa_src = r.src >= 0 and o_src < 0
        G = pi_of[r.src] @ r.C if isinstance(r, _RawOp) and soa_src else None
        if isinstance(r, _RawOp):
            o_dst = in_out.get(r.node, -1)
            perm = None
            if (G is not None and o_dst < 0 and r.kind in (_REV, _PRI)
                    and last[r.src] == i):
                perm = _signed_permutation(G[:3, :3])
            cols = r.cols
            flip = False
            fma: tuple[tuple[int, float], ...] = ()
            if perm is not None and G is not None:
                order, sgn = perm
                slot = slot_of[r.src]
                Pi = np.zeros((4, 4))
                Pi[order, range(3)] = sgn
                Pi[3, 3] = 1.0
                pi_of[r.node] = Pi
                ci, cj, ck = r.cols
                cols = (order[ci], order[cj], order[ck])
                flip = sgn[ci] * sgn[cj] < 0 if r.kind is _REV else sgn[ck] < 0
                fma = tuple((c, float(G[c, 3])) for c in range(3) if G[c, 3] != 0.0)
            elif o_dst >= 0:
                slot = -1
            elif free:
                slot = free.pop()
            else:
                slot = n_slots
                n_slots += 1
            if perm is None:
                pi_of[r.node] = _EYE4
            slot_of[r.node] = slot
            C = r.C if G is None else G
            CT = np.ascontiguousarray(C[:3, :].T[:, :, None] if r.src < 0 else C.T)
            steps.append(_Op(r.kind, slot_of[r.src], slot, CT, r.row, r.trig, cols,
                             C.copy(), o_src, o_dst, perm is not None, flip, fma,
                             r.spec, r.axis))
            if perm is not None:
                continue          # the parent's slot now belongs to this node
        elif o_src != r.target:
            K = pi_of[r.src] @ r.K if soa_src else r.K
            ident = bool(np.array_equal(K, _EYE4))
            steps.append(_Out(r.target, slot_of[r.src],
                              None if ident else np.ascontiguousarray(K), r.K.copy(),
                              o_src))
        if r.src >= 0 and last[r.src] == i and slot_of[r.src] >= 0:
            free.append(slot_of[r.src])

    srows = _Rows(tree)
    single = _single_tables(tree, needed, srows, targets)
    return Plan(
        targets=targets,
        steps=tuple(steps),
        n_slots=n_slots,
        chunk=_chunk(n_slots, bool(in_out)),
        n_cplx=sum(1 for st in steps if isinstance(st, _Op) and st.out_dst >= 0
                   and st.kind is _REV),
        lin=lin.table(),
        half=half.table(),
        single=srows.table(),
        s_all=targets == tuple(range(tree.n_links)),
        **single,  # type: ignore[arg-type]
    )


def _single_tables(tree: KinematicTree, needed: NDArray[np.bool_], rows_: _Rows,
                   targets: tuple[int, ...]) -> dict[str, object]:
    """Tables of the single-configuration engine (its values are added to ``rows_``).

    The needed links are numbered in link order.  Each link's local transform (its
    parent joint's X_PJ @ M(q); the identity for the root) is linear in
    (1, sin q, cos q) for a revolute joint (Rodrigues) and in (1, q) for a prismatic
    one, so all of them come from one batched product of coefficients with constant
    bases.  The poses are then composed by pointer jumping: X_i <- X_anc(i) @ X_i,
    anc(i) <- anc(anc(i)), about log2(depth) batched products in all.
    """
    links = [int(i) for i in np.flatnonzero(needed)]
    local = {lk: i for i, lk in enumerate(links)}
    n = len(links)
    P = np.zeros((n, 3, 4, 4))
    coef = np.zeros((n, 3))
    coef[:, 0] = 1.0
    rev: list[int] = []
    rev_row: list[int] = []
    pri: list[int] = []
    pri_row: list[int] = []
    gen: list[tuple[int, int, int, JointSpec]] = []
    root = int(tree.topo_order[0])
    anc = np.empty(n, dtype=np.int64)
    for i, lk in enumerate(links):
        j = int(tree.parent_joint_index[lk])
        if j < 0:
            P[i, 0] = _EYE4
            anc[i] = i
            continue
        anc[i] = local[int(tree.parent[lk])]
        X = tree.X_PJ[j]
        P[i, 0] = X
        spec = joint_spec(tree.joint_types[j])
        a = tree.axis[j]
        if not spec.moves(a):
            continue
        kind = spec.kind
        if kind is _REV:
            K = np.zeros((4, 4))
            K[:3, :3] = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]
            K2 = K @ K
            P[i, 0] = X @ (np.eye(4) + K2)
            P[i, 1] = X @ K
            P[i, 2] = -(X @ K2)
            rev.append(i)
            rev_row.append(rows_.add(j))
        elif kind is _PRI:
            T = np.zeros((4, 4))
            T[:3, 3] = a
            P[i, 1] = X @ T
            pri.append(i)
            pri_row.append(rows_.add(j))
        else:
            row = rows_.add(j)
            for k in range(1, spec.nq):
                rows_.add(j, k)
            gen.append((i, j, row, spec))
    steps: list[NDArray[np.int64]] = []
    r = local[root]
    while (anc != r).any():
        steps.append(anc.copy())
        anc = anc[anc]
    return {
        "s_P": np.ascontiguousarray(P.reshape(n, 3, 16)),
        "s_coef": coef,
        "s_rev": np.array(rev, dtype=np.int64),
        "s_rev_row": np.array(rev_row, dtype=np.int64),
        "s_pri": np.array(pri, dtype=np.int64),
        "s_pri_row": np.array(pri_row, dtype=np.int64),
        "s_gen": tuple(gen),
        "s_steps": tuple(steps),
        "s_out": np.array([local[t] for t in targets], dtype=np.int64),
    }


def _buffers(n_slots: int, n: int) -> tuple[F64, F64, F64, F64]:
    """Pose buffers (slots, 4, 4n): per column, rows 0..3 of ``n`` configurations.

    Row 3 is the constant bottom row (0, 0, 0, 1) of a homogeneous matrix, so a whole
    4x4 block is copied out at once.
    """
    bufs = np.zeros((max(n_slots, 1) + 1, 4, 4 * n))
    bufs[:, 3, 3 * n:] = 1.0
    return bufs[:-1], bufs[-1], np.empty((3, n)), np.empty((3, n))


def run_batch(plan: Plan, q: F64, out: F64, chunk: int | None = None) -> None:
    """Fill ``out`` (n_targets, N, 4, 4) with the poses for configurations ``q`` (N, dof).

    The output is link-major so that each link's poses for a chunk are one contiguous
    (n, 4, 4) block.  Requested links whose pose needs no constant after the joint
    are computed in place there, as 4x4 matrices (array-of-structures); the others
    live in structure-of-arrays buffers and are written out by BLAS.
    """
    N = q.shape[0]
    if N == 0:
        return
    if chunk is None:
        chunk = plan.chunk
    n0 = min(chunk, N)
    bufs, tmp, t1, t2 = _buffers(plan.n_slots, n0)
    dof = q.shape[1]
    qT = np.zeros((dof + 1, n0))
    matmul, multiply, copyto = np.matmul, np.multiply, np.copyto
    cplx = np.complex128
    for start in range(0, N, chunk):
        stop = min(start + chunk, N)
        n = stop - start
        if n != n0:  # the last, shorter chunk
            n0 = n
            bufs, tmp, t1, t2 = _buffers(plan.n_slots, n)
            qT = np.zeros((dof + 1, n))
        m3 = 3 * n
        qT[:dof] = q[start:stop].T
        V = plan.lin.gather(qT)
        if len(plan.half.qcol):
            # cos and sin from one vectorized tangent: t = tan(q/2),
            # sin q = 2t / (1 + t^2), cos q = 2 / (1 + t^2) - 1.
            TAN = np.tan(plan.half.gather(qT))
            COS = TAN * TAN
            COS += 1.0
            np.divide(2.0, COS, out=COS)
            SIN = TAN * COS
            COS -= 1.0
            if plan.n_cplx:
                # e^{-iq}: multiplying the complex pair (Y_i + i Y_j) by it turns the
                # two columns about the third.
                EXP = np.empty(COS.shape, dtype=cplx)
                copyto(EXP.real, COS)
                np.negative(SIN, out=EXP.imag)
        for st in plan.steps:
            if isinstance(st, _Op):
                kind = st.kind
                ci, cj, ck = st.cols
                if st.out_dst >= 0:  # the pose is computed in the output, (n, 4, 4)
                    D = out[st.out_dst, start:stop]
                    if st.out_src >= 0:
                        S = out[st.out_src, start:stop]
                        matmul(S.reshape(4 * n, 4), st.C, out=D.reshape(4 * n, 4))
                    elif st.src < 0:
                        copyto(D, st.C)
                    else:
                        Ysrc = bufs[st.src].reshape(4, 4, n)
                        for r in range(4):
                            matmul(Ysrc[:, r, :].T, st.C, out=D[:, r, :])
                    if kind is _REV:
                        # Columns (0, 1) or (1, 2) seen as complex numbers, per row.
                        Z = D.reshape(n, 16)[:, ci:ci + 14].view(cplx)
                        e = EXP[st.trig]
                        for r in range(3):
                            z = Z[:, 2 * r]
                            multiply(z, e, out=z)
                    else:  # prismatic
                        v = V[st.row]
                        for r in range(3):
                            multiply(D[:, r, ck], v, out=t1[0])
                            D[:, r, 3] += t1[0]
                    continue
                B = bufs[st.dst]
                Y = B[:, :m3]                       # rows 0..2 of the four columns
                if st.inplace:
                    Y3 = Y[3].reshape(3, n)
                    for c, v in st.fma:
                        multiply(Y[c].reshape(3, n), v, out=t1)
                        Y3 += t1
                elif st.out_src >= 0:
                    S = out[st.out_src, start:stop]
                    Y3 = Y.reshape(4, 3, n)
                    for r in range(3):
                        matmul(st.CT, S[:, r, :].T, out=Y3[:, r, :])
                elif st.src < 0:
                    copyto(Y.reshape(4, 3, n), st.CT)
                else:
                    matmul(st.CT, bufs[st.src][:, :m3], out=Y)
                Y0, Y1 = Y[ci].reshape(3, n), Y[cj].reshape(3, n)
                if kind is _REV:
                    c, s = COS[st.trig], SIN[st.trig]
                    multiply(Y1, s, out=t1)
                    multiply(Y0, s, out=t2)
                    Y0 *= c
                    Y1 *= c
                    if st.flip:
                        Y0 -= t1
                        Y1 += t2
                    else:
                        Y0 += t1
                        Y1 -= t2
                elif kind is _PRI:
                    multiply(Y[ck].reshape(3, n), V[st.row], out=t1)
                    if st.flip:
                        Y[3].reshape(3, n).__isub__(t1)
                    else:
                        Y[3].reshape(3, n).__iadd__(t1)
                else:  # compound: Y <- Y @ M, M from the spec's transform
                    assert st.spec is not None
                    r = st.row
                    kernel = st.spec.kernel_fn
                    if kernel is not None:  # in place, in the spec's frame (in C)
                        kernel(Y.reshape(4, 3, n), V[r:r + st.spec.nq],
                               tmp[:, :m3].reshape(4, 3, n), t1, t2)
                        continue
                    # Entry (k, c) of every configuration's M as one contiguous row.
                    Mt = st.spec.transform_rows(V[r:r + st.spec.nq], st.axis)
                    Yc = [Y[k].reshape(3, n) for k in range(4)]
                    for k in range(3):
                        multiply(Yc[k], Mt[k, 3], out=t1)
                        Yc[3] += t1
                    T = tmp[:, :m3].reshape(4, 3, n)
                    for col in range(3):
                        multiply(Yc[0], Mt[0, col], out=T[col])
                        for k in (1, 2):
                            multiply(Yc[k], Mt[k, col], out=t1)
                            T[col] += t1
                    Y[:3] = tmp[:3, :m3]
            else:
                dst = out[st.target, start:stop]
                if st.src < 0 and st.out_src < 0:
                    dst[...] = st.const
                elif st.out_src >= 0:
                    S = out[st.out_src, start:stop]
                    if st.K is None:
                        copyto(dst, S)
                    else:
                        matmul(S.reshape(4 * n, 4), st.K, out=dst.reshape(4 * n, 4))
                elif st.K is None:
                    copyto(dst, bufs[st.src].reshape(4, 4, n).transpose(2, 1, 0))
                else:  # row r of Y @ K, written straight into the output by BLAS
                    Ysrc = bufs[st.src].reshape(4, 4, n)
                    for r in range(4):
                        matmul(Ysrc[:, r, :].T, st.K, out=dst[:, r, :])


def run_single(tree: KinematicTree, plan: Plan, q: F64) -> F64:
    """Poses (n_targets, 4, 4) of the plan's targets for one configuration ``q`` (dof,)."""
    qe = np.empty(tree.dof + 1)
    qe[:-1] = q
    qe[-1] = 0.0
    tab = plan.single
    V = qe[tab.qcol]
    if tab.affine:
        V = V * tab.mult[:, 0] + tab.off[:, 0]
    coef = plan.s_coef.copy()
    if len(plan.s_rev):
        t = V[plan.s_rev_row]
        coef[plan.s_rev, 1] = np.sin(t)
        coef[plan.s_rev, 2] = np.cos(t)
    if len(plan.s_pri):
        coef[plan.s_pri, 1] = V[plan.s_pri_row]
    X: F64 = np.matmul(coef[:, None, :], plan.s_P).reshape(-1, 4, 4)
    for pos, j, r, spec in plan.s_gen:
        X[pos] = tree.X_PJ[j] @ spec.transform_fn(V[r:r + spec.nq], tree.axis[j])
    for anc in plan.s_steps:
        X = np.matmul(X[anc], X)
    if plan.s_all:
        return X
    out: F64 = X[plan.s_out]
    return out
