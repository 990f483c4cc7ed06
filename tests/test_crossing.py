"""The crossing builder (``vbictl/_crossing.py``): one contact kinematics for every path.

The numpy engine, the start state, the left limits and :func:`vbictl.interconnect` call
:func:`~vbictl._crossing.contact_kinematics`; the numba kernels write the same sums out as
loops. These tests hold the written-out forms to the function.
"""

from __future__ import annotations

import numpy as np
import pytest

from vbictl._crossing import contact_kinematics


def _random_contact(rng, n, na, rows=()):
    return (rng.normal(size=rows + (na,)), rng.normal(size=rows + (na,)),
            rng.normal(size=(na, n)), rng.normal(size=(na, n)),
            rng.normal(size=rows + (n,)), rng.normal(size=rows + (n,)))


def test_contact_kinematics_is_the_design_formula():
    rng = np.random.default_rng(1)
    r, g, phi, dphi, q, qd = _random_contact(rng, 3, 2)
    zc, zcd = contact_kinematics(r, g, phi, dphi, q, qd, 17.0)
    np.testing.assert_allclose(zc, r + phi @ q, rtol=1e-14)
    np.testing.assert_allclose(zcd, 17.0 * (g + dphi @ q) + phi @ qd, rtol=1e-14)
    # one set of shapes per row (the recorded nodes) gives each row's own result
    rows = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    shapes = np.broadcast_to(phi, (5, 2, 3)), np.broadcast_to(dphi, (5, 2, 3))
    each = contact_kinematics(np.tile(r, (5, 1)), np.tile(g, (5, 1)), *shapes, *rows, 17.0)
    for k in range(5):
        one = contact_kinematics(r, g, phi, dphi, rows[0][k], rows[1][k], 17.0)
        np.testing.assert_allclose(each[0][k], one[0], rtol=1e-14)
        np.testing.assert_allclose(each[1][k], one[1], rtol=1e-14)


@pytest.mark.parametrize("n, na", [(1, 1), (3, 2), (5, 4)])
def test_generated_kernel_lines_mirror_contact_kinematics(n, na):
    pytest.importorskip("numba")
    from vbictl import _engine_numba

    nv = 2 * na
    nu = nv + 2 * na
    vpat = tuple(tuple(True for _ in range(nu)) for _ in range(nv + na))
    apat = (tuple(True for _ in range(nu)),)
    source = _engine_numba._gen_source(n, nv, na, 1, 1, False, 1, vpat, apat)
    lines: dict = {}  # the first assignment of each name: stage 0 of the coupled step
    for raw in source.splitlines():
        if " = " in raw:
            name, expr = raw.strip().split(" = ", 1)
            lines.setdefault(name, expr)
    rng = np.random.default_rng(n * 10 + na)
    r, g, phi, dphi, q, qd = _random_contact(rng, n, na)
    speed = 23.0
    scope = {"sp_0": speed}
    scope.update({f"y{j}_0": q[j] for j in range(n)})
    scope.update({f"y{n + j}_0": qd[j] for j in range(n)})
    for i in range(na):
        scope[f"r0_{i}"], scope[f"g0_{i}"] = r[i], g[i]
        for j in range(n):
            scope[f"p0_{i}_{j}"], scope[f"dp0_{i}_{j}"] = phi[i, j], dphi[i, j]
    zc = [eval(lines[f"zc1_{i}_0"], {}, scope) for i in range(na)]  # noqa: S307
    zcd = [eval(lines[f"zd1_{i}_0"], {}, scope) for i in range(na)]  # noqa: S307
    want = contact_kinematics(r, g, phi, dphi, q, qd, speed)
    np.testing.assert_allclose(zc, want[0], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(zcd, want[1], rtol=1e-13, atol=1e-13)


def test_generic_kernel_mirrors_contact_kinematics():
    pytest.importorskip("numba")
    from vbictl import _engine_numba

    n, na, nv, nt = 3, 2, 2, 4
    rng = np.random.default_rng(7)
    phi = rng.normal(size=(3, 1, na, n))
    dphi = rng.normal(size=(3, 1, na, n))
    r, g = rng.normal(size=(3, 1, na, nt)), rng.normal(size=(3, 1, na, nt))
    yt = rng.normal(size=(2 * n + nv, nt))
    spd = rng.uniform(5.0, 30.0, nt)
    u = np.zeros((nv + 2 * na, nt))
    on = np.ones((3, 1, na), dtype=np.bool_)  # every axle on the span
    _engine_numba._couple.py_func(yt, 1, 0, 0, nt, n, nv, na, phi, dphi, on, r, g, spd, u)
    for bb in range(nt):
        zc, zcd = contact_kinematics(r[1, 0, :, bb], g[1, 0, :, bb], phi[1, 0], dphi[1, 0],
                                     yt[:n, bb], yt[n:2 * n, bb], spd[bb])
        np.testing.assert_allclose(u[nv:nv + na, bb], zc, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(u[nv + na:, bb], zcd, rtol=1e-13, atol=1e-13)

