"""The members' road tables as one compiled loop (optional: ``pip install vbictl[fast]``).

Private, and imported only where numba is installed: :func:`vbictl._crossing.member_tables`
calls :func:`fill` for the profiles of one sample grid (a Monte Carlo's realisations).
numpy forms the same tables in blocks of stage points, with a gather, a product and a
copy per block (95 us a member at 2,880 steps, 1 in samples); this loop reads each
elevation pair once and writes both tables in one pass, ~40 us a member, most of it
writing the tables' 140 kB a member (a Monte Carlo of 2,048 samples, in one process).
It rounds every operation as numpy does (no fast-math), so both give the same bits.

It compiles in about 0.7 s of CPU, once per installation (numba's ``cache=True``; ``vbictl
warmup`` covers it); ``backend="auto"`` fills with numpy until it is compiled, in the
background as the engine's kernels are (:mod:`vbictl._jit`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: What :mod:`vbictl._jit` needs to compile :func:`fill` in a child process.
SPEC = {"module": __name__, "kernel": "member tables"}


@njit(cache=True, nogil=True)
def fill(elevations, k, frac, ratio, dx, columns, r, g):  # pragma: no cover - compiled
    """Write each member's road into its column of the tables.

    ``elevations`` ``(G, samples)``: the group's profiles, one row each; ``k``, ``frac``,
    ``ratio`` ``(P,)``: each stage point's sample interval, its fraction of the way
    along it and its axle's speed ratio; ``columns`` ``(G,)``: each profile's member
    column in ``r`` and ``g`` ``(P, members)``, the elevation and its rate per unit
    reference travel: ``e[k] + frac (e[k+1] - e[k])`` and ``(e[k+1] - e[k]) / dx ratio``,
    as :meth:`vbictl.Profile.elevation_at` and ``slope_at`` form them.
    """
    # Point by point, members inner: a point's writes are one stretch of a row of the
    # tables, and the elevation rows' cache lines serve the next points (same or next k).
    for p in range(k.shape[0]):
        kp, f, q = k[p], frac[p], ratio[p]
        for j in range(elevations.shape[0]):
            e0 = elevations[j, kp]
            rise = elevations[j, kp + 1] - e0
            r[p, columns[j]] = e0 + f * rise
            g[p, columns[j]] = rise / dx * q


@njit(cache=True, nogil=True)
def fill_shifted(elevation, x, starts, dx, ratio, columns, r, g):  # pragma: no cover - compiled
    """:func:`fill` for members that read one profile's samples ``elevation`` from starts
    of their own (a Monte Carlo over offsets: the road shifted, its samples shared).

    ``x`` ``(P,)``: each stage point's station; ``starts`` ``(G,)``: each member's first
    station. A member's interval and fraction are :meth:`vbictl.Profile._interval`'s
    arithmetic on its own start, ``u = (x - start) / dx``, ``k = floor(u)`` clipped to
    the samples, ``frac = u - k``, then the values :func:`fill`'s: the tables each
    member's own profile gives, without a lookup and a strided fill of its own (one
    member at a time wrote a cache line a table entry: 340 us a sample).
    """
    last = elevation.shape[0] - 2
    for p in range(x.shape[0]):
        xp, q = x[p], ratio[p]
        for j in range(starts.shape[0]):
            u = (xp - starts[j]) / dx
            k = int(np.floor(u))
            if k < 0:
                k = 0
            elif k > last:
                k = last
            f = u - k
            e0 = elevation[k]
            rise = elevation[k + 1] - e0
            r[p, columns[j]] = e0 + f * rise
            g[p, columns[j]] = rise / dx * q


def dummy_args():
    """Arguments of :func:`fill`'s one signature, the types ``member_tables`` passes: C
    arrays of float64 (``int64`` indices) and a float spacing."""
    e, i, x = np.zeros((1, 2)), np.zeros(1, dtype=np.int64), np.zeros(1)
    return e, i, x, x, 1.0, i, np.zeros((1, 1)), np.zeros((1, 1))


def dummy_shifted_args():
    """Arguments of :func:`fill_shifted`'s one signature, as ``member_tables`` passes them:
    the road's own (read-only) samples, C arrays of float64 and ``int64`` columns."""
    e, i, x = np.zeros(2), np.zeros(1, dtype=np.int64), np.zeros(1)
    e.setflags(write=False)
    return e, x, x, 1.0, x, i, np.zeros((1, 1)), np.zeros((1, 1))


def compile_spec(spec: dict | None = None) -> None:
    """Compile :func:`fill` and :func:`fill_shifted` (or load them from numba's cache) for
    the tables' argument types."""
    fill(*dummy_args())
    fill_shifted(*dummy_shifted_args())


def common_specs() -> list[tuple[str, dict]]:
    """``(label, spec)`` for :func:`vbictl._jit.warmup`."""
    return [("studies: road tables of a profile per member", SPEC)]
