"""The ``bad-inertia`` check judges principal moments, in whatever frame a tensor is written.

Expected verdicts come from the principal moments the tests build the tensors from
(R diag(d) R^T has eigenvalues d), checked against numpy's eigenvalues of the
matrix as written.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import urdfkit
from conftest import loads_quiet


def _robot(terms: tuple[float, ...]) -> str:
    ixx, ixy, ixz, iyy, iyz, izz = (repr(float(v)) for v in terms)
    return ('<robot name="r"><link name="arm"><inertial><mass value="1"/>'
            f'<inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" '
            f'izz="{izz}"/></inertial></link></robot>')


def _reports(terms: tuple[float, ...]) -> list[urdfkit.Diagnostic]:
    robot = loads_quiet(_robot(terms))
    return [d for d in robot.diagnostics if d.code == "bad-inertia"]


def test_principal_frame_triangle_violation() -> None:
    # Moments 1, 1, 2.2: 1 + 1 = 2 < 2.2.
    (d,) = _reports((1.0, 0.0, 0.0, 1.0, 0.0, 2.2))
    assert "triangle inequality" in d.message and "1 + 1 = 2 < 2.2" in d.message
    assert d.line == 1 and d.path == "/robot/link[@name='arm']/inertial/inertia"


def test_rotated_triangle_violation() -> None:
    # The same tensor turned 45 degrees about x: the (y, z) block [[1.6, 0.6], [0.6, 1.6]]
    # has eigenvalues 1.6 -+ 0.6 = 1, 2.2, so the moments are again 1, 1, 2.2, though
    # every diagonal sum (1 + 1.6 >= 1.6, 1.6 + 1.6 >= 1) passes.
    (d,) = _reports((1.0, 0.0, 0.0, 1.6, 0.6, 1.6))
    assert "triangle inequality" in d.message
    assert "principal moments 1, 1, 2.2 kg m^2" in d.message and "< 2.2" in d.message
    with pytest.warns(urdfkit.URDFWarning, match=r"\[bad-inertia\].*triangle"):
        robot = urdfkit.loads(_robot((1.0, 0.0, 0.0, 1.6, 0.6, 1.6)))
    assert [x.code for x in robot.diagnostics] == ["bad-inertia"]


def test_rotated_indefinite_tensor() -> None:
    # [[1, 2], [2, 1]] in (x, y) has eigenvalues -1 and 3: not positive semi-definite.
    (d,) = _reports((1.0, 2.0, 0.0, 1.0, 0.0, 3.0))
    assert "not positive semi-definite" in d.message and "include -1 < 0" in d.message


def test_rounded_physical_tensors_pass() -> None:
    # A thin disc (moments a, a, 2a: on the triangle boundary) turned by 30 degrees about
    # x and written to six significant digits: the rounding must not raise an alarm.
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    M = R @ np.diag([0.25e-3, 0.25e-3, 0.5e-3]) @ R.T
    terms = tuple(float(f"{v:.6g}") for v in (M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2],
                                               M[2, 2]))
    assert terms != (M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2], M[2, 2])  # rounded
    assert _reports(terms) == []
    # A zero tensor (a massless link) is physical.
    assert _reports((0.0,) * 6) == []


def _rotation(q: np.ndarray) -> np.ndarray:
    """The rotation of the quaternion q = (x, y, z, w), normalized here."""
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@settings(max_examples=150, deadline=None)
@given(d=st.lists(st.floats(-0.5, 3.0), min_size=3, max_size=3),
       scale=st.sampled_from([1e-7, 1e-4, 1.0, 50.0]),
       q=st.lists(st.floats(-1, 1), min_size=4, max_size=4))
def test_rotated_diagonal_tensors(d: list[float], scale: float, q: list[float]) -> None:
    qa = np.array(q)
    if np.linalg.norm(qa) < 0.1:
        qa = np.array([0.0, 0.0, 0.0, 1.0])
    m = np.sort(np.array(d)) * scale
    top = float(np.abs(m).max())
    if top < 1e-3 * scale:
        return  # (terms all below 1e-15 kg m^2 are round-off and not judged)
    # Stay clear of the boundaries, where the verdict is the tolerance's to make.
    margins = (m[0], m[0] + m[1] - m[2])
    if min(abs(x) for x in margins) < 1e-3 * top:
        return
    R = _rotation(qa)
    M = R @ np.diag(np.array(d) * scale) @ R.T
    terms = (M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2], M[2, 2])
    lam = np.linalg.eigvalsh(M)
    assert np.abs(lam - m).max() < 1e-12 * top      # the moments it was built from
    unphysical = m[0] < 0.0 or m[0] + m[1] < m[2]
    got = _reports(terms)
    assert bool(got) == unphysical, (m, terms)
    if got:
        want = "not positive semi-definite" if m[0] < 0.0 else "triangle inequality"
        assert want in got[0].message
