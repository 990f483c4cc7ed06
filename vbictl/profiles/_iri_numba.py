"""The IRI filter as a compiled kernel (optional: ``pip install vbictl[fast]``).

Private: :mod:`vbictl.profiles.roughness` calls :func:`sums` and
:func:`slopes` when numba is importable. The recursion is the golden car's
``x[i+1] = ST x[i] + PR u[i]`` in the modal form of
:func:`vbictl.profiles.roughness._modes`: two complex modes ``w`` scaled so
that the suspension slope is ``|Re w1 + Re w2|``, i.e. twelve multiply-adds a
step on four real states.

A recursion is a chain: each step waits for the one before, so one track
runs at the latency of its arithmetic, not at the machine's throughput. The
kernel therefore cuts a long track into :data:`LANES` stretches filtered side
by side, each in its own scalar locals, which the compiler packs into SIMD
registers (numba's SLP vectorizer, switched on for this kernel by
:func:`vbictl._numba_codegen.slp_vectorized`). A stretch other than the first
starts ``warm`` steps early from the local slope (the ``[s, 0, s, 0]`` state
of a car at rest on the grade) and is counted only once those steps have
passed: the error of its starting state then decays by ``|lam|^warm`` below
:data:`WARM_DECAY` of itself -- beneath double-precision rounding -- so the
stretches join into the single recursion's result to rounding (the tests hold
them to 1e-12). Profiles too short to pay for the warm-up run as one lane.
"""

from __future__ import annotations

import bisect
from functools import lru_cache
from itertools import pairwise

import numpy as np

from .._numba_codegen import compile_generated, slp_vectorized

#: Stretches of one track filtered side by side (SIMD lanes).
LANES = 8
#: Decay of a stretch's start-up error before its steps are counted.
WARM_DECAY = 1e-18
#: Steps whose inputs the kernel forms ahead of its recursion, per lane (see
#: :func:`_gen_source`): 8 lanes' fit the first-level cache (16 KB). Measured on a
#: Monte Carlo chunk's 512 roads (2026-12-25, alternated): 128, 256, 512 and 1,024 steps
#: within the host's noise of each other, all 1.2-1.4x faster than without the buffer.
CHUNK = 256

_KERNELS = {}


def _gen_source(lanes: int, write: bool) -> str:
    """Source of the kernel for ``lanes`` stretches.

    ``write=False``: ``kernel(z, base, coef, w0, starts, T, ev_i, ev_lane, ev_slot,
    sums, buf)`` -- at the iteration ``ev_i[e]`` (before it runs) the running sum of
    lane ``ev_lane[e]`` is added to ``sums[ev_slot[e]]`` (dropped when the slot
    is -1) and restarted; a slot ``-2 - k`` adds it to ``sums[k]`` and lets it run
    on (a peek: the sum so far, from the same run). ``write=True``: ``kernel(z, base,
    coef, w0, starts, T, out, buf)`` stores every step's ``|y|`` instead: a step written by
    two lanes keeps the value of the lane that started first (it writes it at
    a later iteration), which is past its warm-up there.
    Lane ``j`` runs the steps ``starts[j] + i`` for ``i < T`` with the input
    ``z[k + base] - z[k]`` (``coef`` carries the ``1/(base dx)``).

    The inputs of :data:`CHUNK` steps go first, lane after lane, into ``buf`` (``lanes *
    CHUNK`` floats, :func:`_buffer`), then the lanes' recursions run over them. Read in
    the recursion itself, the lanes' elevations came as SIMD gathers from ``2 lanes``
    places of memory, which the prefetchers did not follow once the tracks had left the
    caches: the kernel went 2x slower on a 100-mile track than on a 10-mile one, and on a
    Monte Carlo chunk's roads than on a hot one. Each lane's inputs are now one
    sequential pass (the same differences, so the same bits), and the recursion's
    gathers read the buffer in the first-level cache.
    """
    J = range(lanes)
    args = "z, base, coef, w0, starts, T, out, buf" if write else \
        "z, base, coef, w0, starts, T, ev_i, ev_lane, ev_slot, sums, buf"
    lines = [f"def kernel({args}):",
             "    lr1, li1, gr1, gi1 = coef[0], coef[1], coef[2], coef[3]",
             "    lr2, li2, gr2, gi2 = coef[4], coef[5], coef[6], coef[7]"]
    for j in J:
        lines += [f"    a1_{j}, b1_{j}, a2_{j}, b2_{j} = w0[{j}, 0], w0[{j}, 1], w0[{j}, 2], "
                  f"w0[{j}, 3]",
                  f"    s_{j} = 0.0"]
    if write:
        lines += ["    n_ev = 0", "    i0 = 0", "    for e in range(1):", "        i1 = T"]
    else:
        lines += ["    n_ev = ev_i.shape[0]", "    i0 = 0",
                  "    for e in range(n_ev + 1):",
                  "        i1 = ev_i[e] if e < n_ev else T"]
    lines += [f"        for c0 in range(i0, i1, {CHUNK}):",
              f"            c = min({CHUNK}, i1 - c0)"]
    # views that start at this chunk's first step, so the loop index counts
    # up from 0 and the compiler drops numba's negative-index wraparound
    for j in J:
        lines += [f"            za = z[starts[{j}] + c0:]",
                  f"            zb = z[starts[{j}] + c0 + base:]",
                  f"            uj = buf[{j * CHUNK}:]",
                  "            for i in range(c):",
                  "                uj[i] = zb[i] - za[i]"]
    for j in J:
        lines += [f"            u_{j} = buf[{j * CHUNK}:]"]
        if write:
            lines += [f"            o_{j} = out[starts[{j}] + c0:]"]
    lines += ["            for i in range(c):"]
    for j in J:
        lines += [f"                u = u_{j}[i]",
                  f"                t1 = lr1 * a1_{j} - li1 * b1_{j} + gr1 * u",
                  f"                b1_{j} = li1 * a1_{j} + lr1 * b1_{j} + gi1 * u",
                  f"                t2 = lr2 * a2_{j} - li2 * b2_{j} + gr2 * u",
                  f"                b2_{j} = li2 * a2_{j} + lr2 * b2_{j} + gi2 * u",
                  f"                a1_{j} = t1",
                  f"                a2_{j} = t2"]
        lines += [f"                o_{j}[i] = abs(t1 + t2)" if write else
                  f"                s_{j} += abs(t1 + t2)"]
    lines += ["        i0 = i1"]
    if not write:
        lines += ["        if e < n_ev:", "            lane = ev_lane[e]",
                  "            slot = ev_slot[e]", "            v = 0.0"]
        for j in J:
            lines += [f"            {'if' if j == 0 else 'elif'} lane == {j}:",
                      f"                v = s_{j}", "                if slot >= -1:",
                      f"                    s_{j} = 0.0"]
        lines += ["            if slot >= 0:", "                sums[slot] += v",
                  "            elif slot <= -2:", "                sums[-2 - slot] += v"]
    lines += ["    return i0"]
    return "\n".join(lines) + "\n"


def _buffer(lanes: int) -> np.ndarray:
    """The kernel's scratch for one call: :data:`CHUNK` inputs of each lane."""
    return np.empty(lanes * CHUNK)


def _kernel(lanes: int, write: bool, exact: bool = False):
    """The compiled kernel for ``lanes`` lanes (:func:`_gen_source`).

    ``exact``: without fast-math, so that a recursion gives the same bits in whichever
    lane it runs -- what :func:`sums_many` needs, as it puts tracks side by side (fused or
    reordered operations, which the vectorizer chooses lane group by lane group, left
    them 1e-15 apart). The stretches of one long track keep fast-math: they join to
    rounding anyway, and its fused multiply-adds are 1.3-1.5x faster there.
    """
    key = (lanes, write, exact)
    if key not in _KERNELS:
        _KERNELS[key] = compile_generated(
            _gen_source(lanes, write),
            label=f"vbictl.profiles._iri_numba (lanes={lanes}, write={write}, exact={exact})",
            fastmath=not exact)
    return _KERNELS[key]


@lru_cache(maxsize=64)
def _prepared(dx: float, base: int):
    """``(coef, to_w, warm)`` for a spacing and moving-average base.

    ``coef``: the modes' ``[Re lam, Im lam, Re g, Im g]`` with the input gains
    ``g`` times ``1/(base dx)``, so that a step's input is the bare elevation
    difference; ``to_w``: state to modal coordinates; ``warm``: steps after
    which the modes' free response has decayed by :data:`WARM_DECAY`.
    """
    from .roughness import _modes

    modes = _modes(dx)
    coef = modes.coef.copy()
    coef[[2, 3, 6, 7]] /= base * dx
    warm = int(np.ceil(np.log(WARM_DECAY) / np.log(np.abs(modes.lam).max())))
    return coef, modes.to_w, warm


def layout(steps: int, warm: int, lanes: int = LANES):
    """Lanes for a track of ``steps`` steps: ``(lanes, T, starts, counted)``.

    Lane ``j`` runs the steps ``[starts[j], starts[j] + T)`` and counts
    ``[counted[j], counted[j + 1])`` (``counted[0] = 0``, ``counted[-1] =
    steps``), at least ``warm`` steps after its start (lane 0 from its true
    initial state at step 0); the starts increase. One lane when the warm-up
    would cost more than the lanes save: a step of ``lanes`` lanes costs
    about 1.4 single-lane steps, so lanes pay from about 1.5 ``warm`` steps.
    """
    if steps < 2 * warm or warm < lanes * lanes:
        return 1, steps, [0], [0, steps]
    T = warm + -(-(steps - warm) // lanes)
    starts = [j * (T - warm) for j in range(lanes - 1)] + [steps - T]
    counted = [0] + [j * (T - warm) + warm for j in range(1, lanes)] + [steps]
    return lanes, T, starts, counted


def _events(starts, counted, cuts):
    """Flush events of the lanes for the pieces ``[cuts[p], cuts[p + 1])``.

    Each lane's running sum is flushed at its own counted boundaries and at
    the cuts inside its counted range; a flushed stretch goes to the piece
    holding it, or nowhere (slot -1) for the warm-up and steps outside
    ``[cuts[0], cuts[-1])``. Plain Python: a handful of events per lane.
    """
    cuts = [int(c) for c in cuts]
    ev = []
    for j, s in enumerate(starts):
        a, b = counted[j], counted[j + 1]
        bounds = [a] + cuts[bisect.bisect_right(cuts, a):bisect.bisect_left(cuts, b)] + [b]
        ev.append((a - s, j, -1))  # the warm-up (nothing for lane 0)
        for lo, hi in pairwise(bounds):
            piece = bisect.bisect_right(cuts, lo) - 1
            ev.append((hi - s, j, piece if 0 <= piece < len(cuts) - 1 else -1))
    ev.sort(key=lambda t: t[0])
    ev = np.array(ev, dtype=np.int64).reshape(-1, 3)
    return ev[:, 0].copy(), ev[:, 1].copy(), ev[:, 2].copy()


def _lane_states(z, base, dx, starts, x0, to_w):
    """Modal starting states ``(lanes, 4)``: the true ``x0`` for lane 0, the
    local slope ``[s, 0, s, 0]`` for the others."""
    starts = np.asarray(starts)
    s = (z[starts + base] - z[starts]) / (base * dx)
    x = np.zeros((starts.size, 4))
    x[:, 0] = x[:, 2] = s
    x[0] = x0
    return np.ascontiguousarray(x @ to_w.T)


def _read_only(z) -> np.ndarray:
    """One track as the one-track kernels take it: a C array of floats, read-only, as a
    profile's samples are -- a writeable one (a row of a synthesis' block) would compile
    another specialization of them (~1.8 s, once)."""
    z = np.ascontiguousarray(z, dtype=float)
    if z.flags.writeable:
        z = z.view()
        z.flags.writeable = False
    return z


def sums(z, x0, base, dx, cuts) -> np.ndarray:
    """Sums of ``|y|`` over the pieces ``[cuts[p], cuts[p + 1])`` of one track.

    ``z`` the track's elevations (1-D), ``x0`` the car's initial state (4,),
    ``base`` the moving average's samples, ``dx`` the spacing (m), ``cuts``
    increasing step indices.
    """
    z = _read_only(z)
    coef, to_w, warm = _prepared(dx, base)
    lanes, T, starts, counted = layout(z.size - base, warm)
    w0 = _lane_states(z, base, dx, starts, x0, to_w)
    ev_i, ev_lane, ev_slot = _events(starts, counted, cuts)
    out = np.zeros(len(cuts) - 1)
    with slp_vectorized():
        _kernel(lanes, False)(z, base, coef, w0, np.array(starts, np.int64), T, ev_i, ev_lane,
                              ev_slot, out, _buffer(lanes))
    return out


def sums_many(zs, x0s, base, dx, cuts, peeks=()) -> np.ndarray:
    """:func:`sums` of tracks of one length, ``(tracks, len(cuts) - 1 + len(peeks))``.

    ``peeks``: steps ``cuts[0] < p <= cuts[1]``; column ``len(cuts) - 1 + k`` is the sum
    over ``[cuts[0], peeks[k])``, the first piece's running sum read on its way (the
    pieces' sums are those without peeks, bit for bit).

    A track that :func:`layout` runs as one lane (up to about ``2 warm`` steps: the
    profiles of a crossing, a Monte Carlo's roads) is one lane of the kernel here, eight
    tracks a call, on the tracks laid end to end: each lane does the arithmetic of the
    one-lane recursion and its sums reach only its own track's slots, without a call (and
    its set-up, several times the filtering of a short track) per track. One track runs
    in the same kernel (its spare lanes filter it again and flush nothing), which has no
    fast-math, so a track's sums do not depend on how many were filtered with it. Longer
    tracks fill the lanes alone, one call each (:func:`sums`).
    """
    coef, to_w, warm = _prepared(dx, base)
    n = zs[0].size
    lanes, T, starts, counted = layout(n - base, warm)
    peeks = [int(p) for p in peeks]
    if any(not cuts[0] < p <= cuts[1] for p in peeks):
        raise ValueError(f"peeks {peeks} must lie in the first piece ({cuts[0]}, {cuts[1]}]")
    if lanes != 1:  # a long track's lanes restart their sums: the peeks as pieces of their own
        return np.vstack([np.concatenate([sums(zt, xt, base, dx, cuts)]
                                         + [sums(zt, xt, base, dx, [cuts[0], p]) for p in peeks])
                          for zt, xt in zip(zs, x0s, strict=True)])
    # the tracks end to end: rows of one C array already are (a Monte Carlo chunk's roads,
    # whose copy was ~5 us a sample)
    z = (zs.reshape(-1) if isinstance(zs, np.ndarray) and zs.flags.c_contiguous
         and zs.dtype == float else np.ascontiguousarray(np.concatenate(zs), dtype=float))
    pieces = len(cuts) - 1 + len(peeks)
    ev_i, _, ev_slot = _events(starts, counted, cuts)  # the one lane's events, in order
    # a peek before the flush at its step (the sum of the steps before it), in order
    order = np.argsort(peeks, kind="stable")
    at = np.searchsorted(ev_i, np.take(peeks, order), side="left")
    ev_i = np.insert(ev_i, at, np.take(peeks, order))
    ev_slot = np.insert(ev_slot, at, -2 - (len(cuts) - 1 + order))
    out = np.zeros(len(zs) * pieces)
    # lane 0 starts from the true state; each row summed on its own, not by a BLAS product
    # whose rounding can depend on how many rows it is given
    w0 = np.ascontiguousarray((np.asarray(x0s, dtype=float)[:, None, :] * to_w).sum(axis=-1))
    kernel = _kernel(LANES, False, exact=True)

    def side_by_side(lanes):
        """The events of ``lanes`` tracks, stably by step (each track's keep their order):
        ``(steps, lanes, slots of lane 0's track at 0)``, the same for every call."""
        order = np.argsort(np.tile(ev_i, lanes), kind="stable")
        return (np.tile(ev_i, lanes)[order], np.repeat(np.arange(lanes), ev_i.size)[order],
                np.tile(ev_slot, lanes)[order])

    full = side_by_side(LANES)
    buf = _buffer(LANES)
    with slp_vectorized():
        for t0 in range(0, len(zs), LANES):
            real = min(LANES, len(zs) - t0)
            tracks = np.arange(t0, t0 + LANES)
            tracks[real:] = t0  # spare lanes refilter the first track and flush nothing
            steps, lane, slot = full if real == LANES else side_by_side(real)
            t = t0 + lane  # each event's track, whose pieces' slots start at t * pieces
            slots = np.where(slot >= 0, t * pieces + slot,
                             np.where(slot == -1, -1, -2 - (t * pieces - 2 - slot)))
            kernel(z, base, coef, w0[tracks], tracks * n, T, steps, lane, slots, out, buf)
    return out.reshape(len(zs), pieces)


def slopes(z, x0, base, dx) -> np.ndarray:
    """Every step's ``|y|`` for one track (``z.size - base`` values)."""
    z = _read_only(z)
    coef, to_w, warm = _prepared(dx, base)
    steps = z.size - base
    lanes, T, starts, _ = layout(steps, warm)
    w0 = _lane_states(z, base, dx, starts, x0, to_w)
    out = np.empty(steps)
    with slp_vectorized():
        _kernel(lanes, True)(z, base, coef, w0, np.array(starts, np.int64), T, out,
                             _buffer(lanes))
    return out
