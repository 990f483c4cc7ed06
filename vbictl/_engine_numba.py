"""The crossing engine's numba kernel (optional: ``pip install vbictl[fast]``).

Private: :func:`vbictl._engine.run` calls :func:`run_kernel` when numba is
importable. The arithmetic is the numpy engine's (classical RK4 in front-axle
position, the same stage tables), written as loops so that

* the batch is the innermost, unit-stride loop: every member runs the same
  instruction sequence, which the compiler turns into SIMD lanes over members
  (member parameters and states are stored batch-last, ``(rows, B)``);
* members are processed in tiles of :data:`TILE` so the tile's states and
  stage derivatives stay in the L1 cache across the whole crossing, instead of
  streaming ``(B, n_states)`` arrays through memory at every stage as the
  numpy engine must;
* shape values that are exactly zero (an axle off the span) skip their
  coupling terms, so approach and exit steps cost little more than the
  vehicle's own equations;
* each pass over a tile's members does several terms (four modes, four
  matrix non-zeros) and touches few arrays, so that LLVM vectorises it (it
  does only where it can check cheaply that no array written overlaps one
  read) and the accumulators are loaded and stored once per four terms; the
  RK4 sums are formed in the pass that forms each derivative;
* the left limits a summary records at the end of a step are the next step's
  first stage wherever the two stages' tables are equal (no breakpoint at the
  node): the kernel then takes that stage's coupling from them;
* summaries of many modes (a few axles) run a second generic kernel,
  :func:`_kernel_lanes`, that advances eight members at a time through the crossing,
  looping over the modes inside the group, so its states stay in L1; blocks of such
  groups run the crossing chunk by chunk, so the chunk's shape tables stay in L2.

The kernels are compiled once and cached on disk (``cache=True``): the generic
kernel once for every layout (its argument types do not depend on the layout),
a generated kernel once per layout. Compiling takes 8 to 40 s of CPU, so
``backend="auto"`` never makes a short call wait for it: :func:`run_auto` runs
the call on what is compiled already (or the numpy engine) and has
:mod:`vbictl._jit` compile the better kernel in the background.
"""

from __future__ import annotations

import contextlib
import functools

import numpy as np
from numba import njit

from ._engine import summary_extremes
from ._numba_codegen import FASTMATH, compile_generated, slp_vectorized

#: Members per tile: with up to ~30 states, the tile's six work arrays
#: (6 x 30 x 128 doubles = 180 kB) stay in L1/L2; for the common 4-state
#: crossing they use 24 kB.
TILE = 128


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _couple(Y, s, k, b0, nt, n, nv, na, phi, dphi, on, r, g, spd, u):
    """The vehicle inputs ``u = [x_v; zc; zc_dot]`` of the tile's members at stage ``s`` of
    step ``k``, from the stage's states ``Y``.

    The modes go in blocks of four: one pass over the members loads and stores the two
    accumulators once per four mode terms, and the stage's shape values are scalars of
    the pass. Axles off the span (``on`` false: every shape value zero) add nothing.
    """
    Bp = r.shape[3]
    for c in range(nv):
        for bb in range(nt):
            u[c, bb] = Y[2 * n + c, bb]
    # zc, zc_dot: mirrors contact_kinematics in _crossing.py (tests/test_crossing.py
    # compares them); the sums run term by term, so they agree to rounding
    for i in range(na):
        zc, zd = nv + i, nv + na + i
        if Bp == 1:
            ri = r[s, k, i, 0]
            gi = g[s, k, i, 0]
            for bb in range(nt):
                u[zc, bb] = ri
                u[zd, bb] = spd[bb] * gi
        else:
            for bb in range(nt):
                u[zc, bb] = r[s, k, i, b0 + bb]
                u[zd, bb] = spd[bb] * g[s, k, i, b0 + bb]
        if not on[s, k, i]:
            continue
        j = 0
        while j + 4 <= n:
            p0, p1, p2, p3 = (phi[s, k, i, j], phi[s, k, i, j + 1], phi[s, k, i, j + 2],
                              phi[s, k, i, j + 3])
            d0, d1, d2, d3 = (dphi[s, k, i, j], dphi[s, k, i, j + 1], dphi[s, k, i, j + 2],
                              dphi[s, k, i, j + 3])
            for bb in range(nt):
                q0, q1, q2, q3 = Y[j, bb], Y[j + 1, bb], Y[j + 2, bb], Y[j + 3, bb]
                u[zc, bb] += p0 * q0 + p1 * q1 + p2 * q2 + p3 * q3
                u[zd, bb] += (spd[bb] * (d0 * q0 + d1 * q1 + d2 * q2 + d3 * q3)
                              + p0 * Y[n + j, bb] + p1 * Y[n + j + 1, bb]
                              + p2 * Y[n + j + 2, bb] + p3 * Y[n + j + 3, bb])
            j += 4
        while j < n:
            p, d = phi[s, k, i, j], dphi[s, k, i, j]
            for bb in range(nt):
                u[zc, bb] += p * Y[j, bb]
                u[zd, bb] += spd[bb] * d * Y[j, bb] + p * Y[n + j, bb]
            j += 1


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _sparse_rows(lo, hi, ptr, col, Mc, u, nt, out, o0):
    """``out[o0 + row] = sum_e Mc[e] * u[col[e]]`` over the non-zeros ``e`` of rows ``lo`` to
    ``hi`` (compressed rows: ``ptr``, ``col``; ``Mc`` the tile's non-zero values), four
    non-zeros a pass over the members."""
    for row in range(lo, hi):
        o = o0 + row
        e = ptr[row]
        end = ptr[row + 1]
        if e + 4 <= end:  # the first pass sets the sum, the others add to it
            c0, c1, c2, c3 = col[e], col[e + 1], col[e + 2], col[e + 3]
            for bb in range(nt):
                out[o, bb] = (Mc[e, bb] * u[c0, bb] + Mc[e + 1, bb] * u[c1, bb]
                              + Mc[e + 2, bb] * u[c2, bb] + Mc[e + 3, bb] * u[c3, bb])
            e += 4
        elif e < end:
            c0 = col[e]
            for bb in range(nt):
                out[o, bb] = Mc[e, bb] * u[c0, bb]
            e += 1
        else:
            for bb in range(nt):
                out[o, bb] = 0.0
        while e + 4 <= end:
            c0, c1, c2, c3 = col[e], col[e + 1], col[e + 2], col[e + 3]
            for bb in range(nt):
                out[o, bb] += (Mc[e, bb] * u[c0, bb] + Mc[e + 1, bb] * u[c1, bb]
                               + Mc[e + 2, bb] * u[c2, bb] + Mc[e + 3, bb] * u[c3, bb])
            e += 4
        while e < end:
            c0 = col[e]
            for bb in range(nt):
                out[o, bb] += Mc[e, bb] * u[c0, bb]
            e += 1


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _rk(d, dr, yt, row, kacc, yo, dt, nt, mode):
    """The RK4 sums of state ``row`` given its derivative ``d[dr]`` at a stage: ``mode`` 0
    (the first stage) ``kacc = d``, ``yo = yt + dt d / 2``; 1: ``kacc += 2 d``, ``yo = yt +
    dt d / 2``; 2: the same with ``dt d``; 3 (the last): ``yo = yt + dt (kacc + d) / 6``.

    One loop for one row, touching few arrays: LLVM vectorises a loop only when it can
    check cheaply at run time that the arrays it writes overlap none it reads.
    """
    if mode == 0:
        for bb in range(nt):
            kacc[row, bb] = d[dr, bb]
            yo[row, bb] = yt[row, bb] + 0.5 * dt[bb] * d[dr, bb]
    elif mode == 3:
        for bb in range(nt):
            yo[row, bb] = yt[row, bb] + (dt[bb] / 6.0) * (kacc[row, bb] + d[dr, bb])
    else:
        c = 0.5 if mode == 1 else 1.0
        for bb in range(nt):
            kacc[row, bb] += 2.0 * d[dr, bb]
            yo[row, bb] = yt[row, bb] + c * dt[bb] * d[dr, bb]


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _advance(Y, s, k, nt, n, nv, na, phi, on, Minv, CM, KM, W, vf, fw, qdd, onl, yt, kacc,
             dt, mode, yo):
    """The rest of the stage once the vehicle rows ``vf = [x_v'; f]`` are known: the modal
    accelerations, and the RK4 sums (:func:`_rk`, ``mode``) of every state.

    The modal force ``sum_i phi_ij (f_i - W_i)`` runs over the axles on the span (their
    ``f_i - W_i`` first formed in ``fw``), the last two in the pass that forms the
    acceleration, any others first into ``qdd[1]``. ``onl``: scratch for the axles'
    indices.
    """
    m = 0
    for i in range(na):
        if on[s, k, i]:
            onl[m] = i
            for bb in range(nt):
                fw[m, bb] = vf[nv + i, bb] - W[i, bb]
            m += 1
    if m == 0:
        for bb in range(nt):
            fw[0, bb] = 0.0
    ta = max(m - 2, 0)
    tb = max(m - 1, 0)
    for j in range(n):
        pa = phi[s, k, onl[ta], j] if m >= 2 else 0.0
        pb = phi[s, k, onl[tb], j] if m >= 1 else 0.0
        if m > 2:
            p = phi[s, k, onl[0], j]
            for bb in range(nt):
                qdd[1, bb] = p * fw[0, bb]
            for t in range(1, m - 2):
                p = phi[s, k, onl[t], j]
                for bb in range(nt):
                    qdd[1, bb] += p * fw[t, bb]
            for bb in range(nt):
                qdd[0, bb] = ((qdd[1, bb] + pa * fw[ta, bb] + pb * fw[tb, bb]) * Minv[j, bb]
                              - CM[j, bb] * Y[n + j, bb] - KM[j, bb] * Y[j, bb])
        else:
            for bb in range(nt):
                qdd[0, bb] = ((pa * fw[ta, bb] + pb * fw[tb, bb]) * Minv[j, bb]
                              - CM[j, bb] * Y[n + j, bb] - KM[j, bb] * Y[j, bb])
        _rk(Y, n + j, yt, j, kacc, yo, dt, nt, mode)
        _rk(qdd, 0, yt, n + j, kacc, yo, dt, nt, mode)
    for r_ in range(nv):
        _rk(vf, r_, yt, 2 * n + r_, kacc, yo, dt, nt, mode)


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _note(k, yt, u, f, b0, nt, n, nu, phi_out, Ac, aptr, acol, W, window,
          full, ys, us, fs, w_max, w_min, w_wmax, w_wmin, c_max, c_min, a_max, tmp,
          forces_only):
    """Record node ``k``: every signal (``full``) or the running extremes
    (``forces_only``: of the contact forces and accelerations only); ``Ac``, ``aptr``,
    ``acol``: the tile's non-zeros of the acceleration rows (as :func:`_sparse_rows`
    takes them), ``W`` the tile's copy, the records the whole batch's; ``f``: the road
    forces are its rows ``f0`` on; ``tmp``: scratch of ``max(n_out, n_acc)`` rows."""
    na = W.shape[0]
    nx = yt.shape[0]
    if full:
        for c in range(nx):
            for bb in range(nt):
                ys[k, c, b0 + bb] = yt[c, bb]
        for c in range(nu):
            for bb in range(nt):
                us[k, c, b0 + bb] = u[c, bb]
        for i in range(na):
            for bb in range(nt):
                fs[k, i, b0 + bb] = f[nu - 2 * na + i, bb]
        return
    if not forces_only:
        for o in range(phi_out.shape[0]):
            for bb in range(nt):
                tmp[o, bb] = 0.0
            j = 0
            while j + 4 <= n:  # four modes a pass, as in _couple
                p0, p1, p2, p3 = phi_out[o, j], phi_out[o, j + 1], phi_out[o, j + 2], \
                    phi_out[o, j + 3]
                for bb in range(nt):
                    tmp[o, bb] += (p0 * yt[j, bb] + p1 * yt[j + 1, bb] + p2 * yt[j + 2, bb]
                                   + p3 * yt[j + 3, bb])
                j += 4
            while j < n:
                po = phi_out[o, j]
                for bb in range(nt):
                    tmp[o, bb] += po * yt[j, bb]
                j += 1
            for bb in range(nt):
                w = tmp[o, bb]
                b = b0 + bb
                w_max[o, b] = max(w_max[o, b], w)
                w_min[o, b] = min(w_min[o, b], w)
            if window[k]:
                for bb in range(nt):
                    w = tmp[o, bb]
                    b = b0 + bb
                    w_wmax[o, b] = max(w_wmax[o, b], w)
                    w_wmin[o, b] = min(w_wmin[o, b], w)
    nv = nu - 2 * na
    for i in range(na):
        for bb in range(nt):
            b = b0 + bb
            contact = W[i, bb] - f[nv + i, bb]
            c_max[i, b] = max(c_max[i, b], contact)
            c_min[i, b] = min(c_min[i, b], contact)
    n_acc = aptr.size - 1
    _sparse_rows(0, n_acc, aptr, acol, Ac, u, nt, tmp, 0)
    for a in range(n_acc):
        for bb in range(nt):
            b = b0 + bb
            a_max[a, b] = max(a_max[a, b], abs(tmp[a, bb]))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _kernel(h, phi, dphi, on, reuse, r, g, phi_out, Minv, CM, KM, spd, Vc, vptr, vcol, Ac,
            aptr, acol, W, y, window, full, ys, us, fs, w_max, w_min, w_wmax, w_wmin, c_max,
            c_min, a_max, cl_max, cl_min, al_max):
    S = h.size
    n = Minv.shape[0]
    na = W.shape[0]
    nx = y.shape[0]
    nv = nx - 2 * n
    nu = nv + 2 * na
    nr = nv + na
    B = y.shape[1]
    T = min(TILE, B)
    yt = np.empty((nx, T))
    ya = np.empty((nx, T))  # stage states, alternately: no array is read and written
    yb = np.empty((nx, T))  # at once, so LLVM's overlap checks pass and it vectorises
    kacc = np.empty((nx, T))
    u = np.empty((nu, T))
    vf = np.empty((nr, T))
    ul = np.empty((nu, T))  # the left limits' (kept for the next step's first stage)
    vfl = np.empty((nr, T))
    fw = np.empty((max(na, 1), T))
    qdd = np.empty((2, T))
    onl = np.zeros(max(na, 1), dtype=np.int64)
    dt = np.empty(T)
    tmp = np.empty((max(phi_out.shape[0], aptr.size - 1, 1), T))
    # the tile's member parameters, copied contiguous and indexed from 0: indices b0 + bb
    # kept LLVM from vectorising the member loops
    spd_t = np.empty(T)
    Minv_t = np.empty((n, T))
    CM_t = np.empty((n, T))
    KM_t = np.empty((n, T))
    Vc_t = np.empty((Vc.shape[0], T))
    Ac_t = np.empty((Ac.shape[0], T))
    W_t = np.empty((na, T))
    for b0 in range(0, B, T):
        nt = min(T, B - b0)
        for c in range(nx):
            for bb in range(nt):
                yt[c, bb] = y[c, b0 + bb]
                kacc[c, bb] = 0.0
        for bb in range(nt):
            spd_t[bb] = spd[b0 + bb]
        for j in range(n):
            for bb in range(nt):
                Minv_t[j, bb] = Minv[j, b0 + bb]
                CM_t[j, bb] = CM[j, b0 + bb]
                KM_t[j, bb] = KM[j, b0 + bb]
        for e in range(Vc.shape[0]):
            for bb in range(nt):
                Vc_t[e, bb] = Vc[e, b0 + bb]
        for e in range(Ac.shape[0]):
            for bb in range(nt):
                Ac_t[e, bb] = Ac[e, b0 + bb]
        for i in range(na):
            for bb in range(nt):
                W_t[i, bb] = W[i, b0 + bb]
        for k in range(S):
            for bb in range(nt):
                dt[bb] = h[k] / spd_t[bb]
            if not full and k > 0 and reuse[k]:
                # the stage-0 tables equal the last step's stage-2 ones: its left limits
                # are this stage's inputs and road forces; only x_v' is left to form
                u, ul = ul, u
                vf, vfl = vfl, vf
                _sparse_rows(0, nv, vptr, vcol, Vc_t, u, nt, vf, 0)
            else:
                _couple(yt, 0, k, b0, nt, n, nv, na, phi, dphi, on, r, g, spd_t, u)
                _sparse_rows(0, nr, vptr, vcol, Vc_t, u, nt, vf, 0)
            _note(k, yt, u, vf, b0, nt, n, nu, phi_out, Ac_t, aptr, acol, W_t, window,
                  full, ys, us, fs, w_max, w_min, w_wmax, w_wmin, c_max, c_min, a_max, tmp,
                  False)
            _advance(yt, 0, k, nt, n, nv, na, phi, on, Minv_t, CM_t, KM_t, W_t, vf, fw, qdd,
                     onl, yt, kacc, dt, 0, ya)
            src, dst = ya, yb
            for mode in range(1, 4):  # the middle stages (at the step's middle), the end
                s = 1 if mode < 3 else 2
                _couple(src, s, k, b0, nt, n, nv, na, phi, dphi, on, r, g, spd_t, ul)
                _sparse_rows(0, nr, vptr, vcol, Vc_t, ul, nt, vfl, 0)
                _advance(src, s, k, nt, n, nv, na, phi, on, Minv_t, CM_t, KM_t, W_t, vfl, fw,
                         qdd, onl, yt, kacc, dt, mode, dst)
                src, dst = dst, src
            yt, yb = yb, yt  # the last stage wrote the new state to yb
            if not full:  # left limits at the end node (stage 2 at the new state)
                _couple(yt, 2, k, b0, nt, n, nv, na, phi, dphi, on, r, g, spd_t, ul)
                _sparse_rows(nv, nr, vptr, vcol, Vc_t, ul, nt, vfl, 0)
                _note(k, yt, ul, vfl, b0, nt, n, nu, phi_out, Ac_t, aptr, acol, W_t, window,
                      full, ys, us, fs, w_max, w_min, w_wmax, w_wmin, cl_max, cl_min, al_max,
                      tmp, True)
        if full:
            _couple(yt, 2, S - 1, b0, nt, n, nv, na, phi, dphi, on, r, g, spd_t, u)
            _sparse_rows(nv, nr, vptr, vcol, Vc_t, u, nt, vf, 0)
        else:  # the end node's signals are the last left limits
            u, ul = ul, u
            vf, vfl = vfl, vf
        _note(S, yt, u, vf, b0, nt, n, nu, phi_out, Ac_t, aptr, acol, W_t, window,
              full, ys, us, fs, w_max, w_min, w_wmax, w_wmin, c_max, c_min, a_max, tmp,
              False)
        for c in range(nx):
            for bb in range(nt):
                y[c, b0 + bb] = yt[c, bb]


# --------------------------------------------------------------------------- lanes of members
# The generic kernel above streams a tile's states through every pass over its members,
# one or four modes a pass: for 30 modes the tile's ~350 kB run from the L2 cache. The
# kernel below advances a group of LANES_WIDE members at a time through the whole
# crossing and loops over the modes inside the group, so the group's states and
# parameters (~20 kB for 30 modes) stay in L1. A group's value is a tuple of LANES_WIDE
# floats: in LLVM a register, not memory, so an output stored never has to be proven
# apart from an input loaded (the tuple is loaded whole before it is stored), and the SLP
# vectoriser packs each tuple operation into two AVX2 instructions, with no run-time
# overlap check and no loop set-up. All of a group's arrays are rows of LANES_WIDE in one
# flat workspace ``w``, named by their offsets: one base pointer (the 2-D arrays' strides
# and shapes took a register each and spilled), and the offsets unsigned, which spares
# every lane numba's negative-index wrap-around (which kept the loads from being packed).

#: Members advanced together by :func:`_kernel_lanes` (the helpers below are written out
#: for this many: two AVX2 registers of doubles).
LANES_WIDE = 8


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _ld(a, o):
    """The lanes ``a[o:o + 8]`` of the 1-D array ``a`` as a tuple."""
    p = np.uint64(o)
    return (a[p], a[p + np.uint64(1)], a[p + np.uint64(2)], a[p + np.uint64(3)],
            a[p + np.uint64(4)], a[p + np.uint64(5)], a[p + np.uint64(6)], a[p + np.uint64(7)])


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _st(a, o, v):
    """Store the lanes ``v`` to ``a[o:o + 8]``."""
    p = np.uint64(o)
    a[p], a[p + np.uint64(1)], a[p + np.uint64(2)], a[p + np.uint64(3)] = v[0], v[1], v[2], v[3]
    a[p + np.uint64(4)], a[p + np.uint64(5)], a[p + np.uint64(6)], a[p + np.uint64(7)] = \
        v[4], v[5], v[6], v[7]


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _bc(s):
    """The scalar ``s`` in every lane."""
    return (s, s, s, s, s, s, s, s)


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _add(x, y):
    """The lanes' sums ``x + y``."""
    return (x[0] + y[0], x[1] + y[1], x[2] + y[2], x[3] + y[3], x[4] + y[4], x[5] + y[5],
            x[6] + y[6], x[7] + y[7])


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _sub(x, y):
    """The lanes' differences ``x - y``."""
    return (x[0] - y[0], x[1] - y[1], x[2] - y[2], x[3] - y[3], x[4] - y[4], x[5] - y[5],
            x[6] - y[6], x[7] - y[7])


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _mul(x, y):
    """The lanes' products ``x * y``."""
    return (x[0] * y[0], x[1] * y[1], x[2] * y[2], x[3] * y[3], x[4] * y[4], x[5] * y[5],
            x[6] * y[6], x[7] * y[7])


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _div(x, y):
    """The lanes' quotients ``x / y``."""
    return (x[0] / y[0], x[1] / y[1], x[2] / y[2], x[3] / y[3], x[4] / y[4], x[5] / y[5],
            x[6] / y[6], x[7] / y[7])


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _fma(a, x, y):
    """``a * x + y`` lane by lane."""
    return (a[0] * x[0] + y[0], a[1] * x[1] + y[1], a[2] * x[2] + y[2], a[3] * x[3] + y[3],
            a[4] * x[4] + y[4], a[5] * x[5] + y[5], a[6] * x[6] + y[6], a[7] * x[7] + y[7])


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _vmax(x, y):
    """The lanes' maxima of ``x`` and ``y``."""
    return (max(x[0], y[0]), max(x[1], y[1]), max(x[2], y[2]), max(x[3], y[3]),
            max(x[4], y[4]), max(x[5], y[5]), max(x[6], y[6]), max(x[7], y[7]))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _vmin(x, y):
    """The lanes' minima of ``x`` and ``y``."""
    return (min(x[0], y[0]), min(x[1], y[1]), min(x[2], y[2]), min(x[3], y[3]),
            min(x[4], y[4]), min(x[5], y[5]), min(x[6], y[6]), min(x[7], y[7]))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH)
def _vabs(x):
    """The lanes' absolute values."""
    return (abs(x[0]), abs(x[1]), abs(x[2]), abs(x[3]), abs(x[4]), abs(x[5]), abs(x[6]),
            abs(x[7]))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_in(a, b0, w, o):
    """Copy the group's lanes (columns ``b0`` on) of every row of the batch-last ``a`` to
    the workspace rows from ``o``."""
    for row in range(a.shape[0]):
        _st(w, o + LANES_WIDE * row, _ld(a[row], b0))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_out(w, o, a, b0):
    """The reverse of :func:`_lanes_in`."""
    for row in range(a.shape[0]):
        _st(a[row], b0, _ld(w, o + LANES_WIDE * row))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_sum(p, row, n, w, o):
    """``sum_j p[row, j] w-row[o + j]`` over ``j`` < ``n`` (the rows the workspace's from
    offset ``o``), in four partial sums: one sum's additions are a chain, each waiting
    4-5 cycles for the one before (fast-math LLVM turns any tree of them written in one
    expression into a chain), and four chains keep the FMA units busy."""
    L = LANES_WIDE
    a0 = a1 = a2 = a3 = _bc(0.0)
    j = 0
    while j + 4 <= n:
        a0 = _fma(_bc(p[row, j]), _ld(w, o + L * j), a0)
        a1 = _fma(_bc(p[row, j + 1]), _ld(w, o + L * (j + 1)), a1)
        a2 = _fma(_bc(p[row, j + 2]), _ld(w, o + L * (j + 2)), a2)
        a3 = _fma(_bc(p[row, j + 3]), _ld(w, o + L * (j + 3)), a3)
        j += 4
    while j < n:
        a0 = _fma(_bc(p[row, j]), _ld(w, o + L * j), a0)
        j += 1
    return _add(_add(a0, a1), _add(a2, a3))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_sums(phi, dphi, s, k, i, n, w, oq, oqd):
    """``(sum_j p_j q_j, sum_j d_j q_j, sum_j p_j qd_j)`` of the rows ``q_j``, ``qd_j``
    from ``oq``, ``oqd``, with ``p_j = phi[k, s, i, j]``, ``d_j = dphi[k, s, i, j]``.

    :func:`_lanes_sum`'s chains: two for each of the first two sums, one for the third;
    with two for every sum the accumulators and the loads did not fit the 16 AVX2
    registers, and the spills cost more than the shorter chain gained.
    """
    L = LANES_WIDE
    pq0 = pq1 = dq0 = dq1 = pv = _bc(0.0)
    j = 0
    while j + 2 <= n:
        q0, q1 = _ld(w, oq + L * j), _ld(w, oq + L * (j + 1))
        p0, p1 = _bc(phi[k, s, i, j]), _bc(phi[k, s, i, j + 1])
        pq0, pq1 = _fma(p0, q0, pq0), _fma(p1, q1, pq1)
        dq0, dq1 = _fma(_bc(dphi[k, s, i, j]), q0, dq0), _fma(_bc(dphi[k, s, i, j + 1]), q1, dq1)
        pv = _fma(p1, _ld(w, oqd + L * (j + 1)), _fma(p0, _ld(w, oqd + L * j), pv))
        j += 2
    if j < n:
        q0, p0 = _ld(w, oq + L * j), _bc(phi[k, s, i, j])
        pq0, dq0 = _fma(p0, q0, pq0), _fma(_bc(dphi[k, s, i, j]), q0, dq0)
        pv = _fma(p0, _ld(w, oqd + L * j), pv)
    return _add(pq0, pq1), _add(dq0, dq1), pv


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_couple(w, oY, s, k, b0, n, nv, na, phi, dphi, on, rf, gf, Bp, sp):
    """:func:`_couple` for the group of members from ``b0``: the contact kinematics of the
    stage's states (workspace rows from ``oY``), into the rows after them, which make the
    inputs ``u`` with the vehicle states (:func:`_lanes_layout`); ``sp``: the speeds;
    ``rf``, ``gf``: the profile tables ``(S, 3, na, Bp)`` flat (``Bp`` 1 for a shared
    profile)."""
    L = LANES_WIDE
    ou = oY + L * 2 * n
    for i in range(na):
        o = np.uint64(((3 * k + s) * na + i) * Bp)  # unsigned: no wrap-around (_ld)
        if Bp == 1:
            zc, gi = _bc(rf[o]), _bc(gf[o])
        else:
            zc, gi = _ld(rf, o + b0), _ld(gf, o + b0)
        zd = _mul(sp, gi)
        if on[k, s, i]:  # mirrors contact_kinematics in _crossing.py, as _couple
            pq, dq, pv = _lanes_sums(phi, dphi, s, k, i, n, w, oY, oY + L * n)
            zc = _add(zc, pq)
            zd = _add(_fma(sp, dq, zd), pv)
        _st(w, ou + L * (nv + i), zc)
        _st(w, ou + L * (nv + na + i), zd)


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_row(w, ptr, row, col, oM, ou):
    """``sum_e M[e] u[col[e]]`` over the non-zeros ``e`` of the compressed row ``row``
    (``ptr``, ``col``: unsigned; the group's values ``M`` and inputs ``u``: workspace rows
    from ``oM``, ``ou``). Every index is unsigned: a signed one loaded from an array cost
    numba's negative-index wrap-around, five instructions an index, on each entry."""
    L, one = np.uint64(LANES_WIDE), np.uint64(1)
    oM, ou, p = np.uint64(oM), np.uint64(ou), np.uint64(row)
    e, end = ptr[p], ptr[p + one]
    if end - e == one:  # a row that copies an input (_compressed): no product, no padding
        return _ld(w, ou + L * col[e])
    acc = _bc(0.0)
    while e < end:  # the other rows come padded to pairs (_compressed)
        acc = _fma(_ld(w, oM + L * e), _ld(w, ou + L * col[e]),
                   _fma(_ld(w, oM + L * (e + one)), _ld(w, ou + L * col[e + one]), acc))
        e += np.uint64(2)
    return acc


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_rows(w, lo, hi, ptr, col, oM, ou, oout):
    """:func:`_sparse_rows` for the group: its rows ``lo`` to ``hi`` into the workspace
    rows from ``oout``."""
    for row in range(lo, hi):
        _st(w, oout + LANES_WIDE * row, _lanes_row(w, ptr, row, col, oM, ou))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_rk(w, d, row, oyt, okacc, oyo, c, mode):
    """:func:`_rk` for the group's state ``row`` given its derivative ``d`` (lanes); ``c``:
    ``dt / 2``, ``dt`` or (``mode`` 3) ``dt / 6``."""
    L = LANES_WIDE
    y0 = _ld(w, oyt + L * row)
    ka = okacc + L * row
    if mode == 0:
        _st(w, ka, d)
        _st(w, oyo + L * row, _fma(c, d, y0))
    elif mode == 3:
        _st(w, oyo + L * row, _fma(c, _add(_ld(w, ka), d), y0))
    else:
        _st(w, ka, _fma(_bc(2.0), d, _ld(w, ka)))
        _st(w, oyo + L * row, _fma(c, d, y0))


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_advance(w, oY, s, k, n, nv, na, phi, on, oP, oW, ovf, ofw, onl, oyt, okacc, c,
                   mode, oyo, oV, vptr, vcol, ou):
    """:func:`_advance` for the group: the modal accelerations and the RK4 sums, one mode
    at a time over all of the group's lanes (``oP``: the modal parameters, rows ``Minv``,
    ``C/M``, ``K/M`` of each mode in turn; ``ovf``: the road forces are its rows ``nv``
    on). The vehicle states' derivatives, rows ``0`` to ``nv`` of the vehicle matrix
    (non-zeros from ``oV``) times the stage's inputs (from ``ou``), go straight into their
    RK4 sums, never stored."""
    L = LANES_WIDE
    m = 0
    for i in range(na):
        if on[k, s, i]:
            onl[np.uint64(m)] = i
            _st(w, ofw + L * m, _sub(_ld(w, ovf + L * (nv + i)), _ld(w, oW + L * i)))
            m += 1
    # the last two axles' f - W stay in registers across the modes (and their indices
    # in scalars); any others are summed first, from the workspace
    zero = _bc(0.0)
    ia, ib = onl[max(m - 2, 0)], onl[max(m - 1, 0)]
    fa = _ld(w, ofw + L * (m - 2)) if m >= 2 else zero
    fb = _ld(w, ofw + L * (m - 1)) if m >= 1 else zero
    for j in range(n):
        force = zero
        for t in range(m - 2):
            force = _fma(_bc(phi[k, s, onl[t], j]), _ld(w, ofw + L * t), force)
        pa = phi[k, s, ia, j] if m >= 2 else 0.0
        pb = phi[k, s, ib, j] if m >= 1 else 0.0
        force = _fma(_bc(pa), fa, _fma(_bc(pb), fb, force))
        q, qd = _ld(w, oY + L * j), _ld(w, oY + L * (n + j))
        pj = oP + 3 * L * j
        qdd = _sub(_mul(force, _ld(w, pj)),
                   _fma(_ld(w, pj + L), qd, _mul(_ld(w, pj + 2 * L), q)))
        _lanes_rk(w, qd, j, oyt, okacc, oyo, c, mode)
        _lanes_rk(w, qdd, n + j, oyt, okacc, oyo, c, mode)
    for r_ in range(nv):
        _lanes_rk(w, _lanes_row(w, vptr, r_, vcol, oV, ou), 2 * n + r_, oyt,
                  okacc, oyo, c, mode)


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, inline="always")
def _lanes_note(w, k, oyt, ou, of, n, nv, na, phi_out, oA, aptr, acol, oW, window, orec,
                left):
    """:func:`_note` of a summary for the group: the running extremes in the workspace
    rows from ``orec`` (the kernel's records in its argument order); ``left``: the contact
    forces and accelerations of the left limits."""
    L = LANES_WIDE
    no = phi_out.shape[0]
    n_acc = aptr.size - 1
    oc = orec + L * (4 * no)  # c_max, c_min, a_max, then cl_max, cl_min, al_max
    if left:
        oc += L * (2 * na + n_acc)
    else:
        for o in range(no):
            v = _lanes_sum(phi_out, o, n, w, oyt)
            for t in range(4 if window[k] else 2):  # w_max, w_min, w_wmax, w_wmin
                ot = orec + L * (t * no + o)
                old = _ld(w, ot)
                _st(w, ot, _vmax(old, v) if t % 2 == 0 else _vmin(old, v))
    for i in range(na):
        contact = _sub(_ld(w, oW + L * i), _ld(w, of + L * (nv + i)))
        ot = oc + L * i
        _st(w, ot, _vmax(_ld(w, ot), contact))
        ot += L * na
        _st(w, ot, _vmin(_ld(w, ot), contact))
    for a in range(n_acc):
        acc = _vabs(_lanes_row(w, aptr, a, acol, oA, ou))
        ot = oc + L * (2 * na + a)
        _st(w, ot, _vmax(_ld(w, ot), acc))


@njit(cache=True, nogil=True)
def _lanes_layout(n, nx, na, nnz_v, nnz_a, n_rec):
    """The rows of :func:`_kernel_lanes`'s workspace: the offsets of the states (now, the
    two stage states), the RK4 sum, the road forces (this stage's, the left limits'),
    ``f - W`` of the axles on the span, the modal parameters, the vehicle and
    acceleration non-zeros, the static loads, the speeds, the records; and their total.

    Each state is followed by its stage's contact kinematics and a row of zeros
    (:func:`_compressed`'s padding), so that its rows from ``2 n`` on are the inputs ``u =
    [x_v; zc; zc_dot]`` with no copy of the vehicle states (they were ~5 % of the time)."""
    nv = nx - 2 * n
    nr = nv + na
    ny = nx + 2 * na + 1
    oyt, oya, oyb, okacc = 0, ny, 2 * ny, 3 * ny
    ovf, ovfl = okacc + nx, okacc + nx + nr
    ofw = ovf + 2 * nr
    oP = ofw + max(na, 1)
    oV = oP + 3 * n
    oA = oV + nnz_v
    oW = oA + nnz_a
    osp = oW + na
    orec = osp + 1
    return (oyt, oya, oyb, okacc, ovf, ovfl, ofw, oP, oV, oA, oW, osp, orec, orec + n_rec)


@njit(cache=True, nogil=True, error_model="numpy", fastmath=FASTMATH, _nrt=False)
def _kernel_lanes(h, phi, dphi, on, reuse, rf, gf, phi_out, P3, spd, Vc, vptr, vcol, Ac,
                  aptr, acol, W, y, window, w, onl, chunk, w_max, w_min, w_wmax, w_wmin,
                  c_max, c_min, a_max, cl_max, cl_min, al_max):
    """A summary run of :func:`_kernel`'s arithmetic, :data:`LANES_WIDE` members at a time
    (see the section comment); the batch (every per-member array's last axis) is a
    multiple of them. ``P3``: the modal parameters ``1/M, C/M, K/M`` of each mode in
    turn, ``(3 n, B)``; ``phi``, ``dphi``, ``on``: as :func:`_kernel`'s, but step first,
    ``(S, 3, na, n)`` (a step's tables are one stretch of memory: read at every step of
    every group, they streamed from memory in six strided streams, and the loads of the
    shape values stalled); ``rf``, ``gf``: the profile tables ``(S, 3, na, B or 1)`` flat;
    ``w``: the workspaces (:func:`_lanes_layout`) of the groups run together, one after
    the other; ``onl``: scratch of ``na`` indices.

    The groups whose workspaces ``w`` holds go through the crossing together, ``chunk``
    steps at a time (:func:`_lanes_chunk`): each group runs the chunk in turn, so the
    chunk's shape tables, read by every group, come from the cache after the first (a
    crossing's tables are MB: read from memory by every group, they cost 10 modes x 8
    vehicles ~15 % of its time).

    Compiled without numba's reference counting (``_nrt=False``; the arrays are all the
    caller's, and none is kept): every call of a helper with a loop counted its array
    arguments up and down, two atomic operations each, ~30 % of the time.
    """
    S = h.size
    n = P3.shape[0] // 3
    na = W.shape[0]
    nx = y.shape[0]
    nv = nx - 2 * n
    nr = nv + na
    L = LANES_WIDE
    # the profile's members, 1 for a shared profile: once here, not in every stage (an
    # integer division)
    Bp = rf.size // (3 * S * max(na, 1))
    rec = (w_max, w_min, w_wmax, w_wmin, c_max, c_min, a_max, cl_max, cl_min, al_max)
    n_rec = 0
    for a in rec:
        n_rec += a.shape[0]
    (oyt, oya, oyb, okacc, ovf, ovfl, ofw, oP, oV, oA, oW, osp, orec,
     rows) = _lanes_layout(n, nx, na, Vc.shape[0], Ac.shape[0], n_rec)
    G = w.size // (L * rows)  # groups run together
    n_groups = y.shape[1] // L
    for first in range(0, n_groups, G):
        last = min(first + G, n_groups)
        for g in range(first, last):
            ow, b0 = L * rows * (g - first), L * g  # the group's workspace, first member
            for oy in (oyt, oya, oyb):  # the zero input after each state's (the RK4 sums
                _st(w, ow + L * (oy + nx + 2 * na), _bc(0.0))  # write rows below nx only)
            _lanes_in(y, b0, w, ow + L * oyt)
            _lanes_in(P3, b0, w, ow + L * oP)
            _lanes_in(Vc, b0, w, ow + L * oV)
            _lanes_in(Ac, b0, w, ow + L * oA)
            _lanes_in(W, b0, w, ow + L * oW)
            _st(w, ow + L * osp, _ld(spd, b0))
            o = orec
            for a in rec:
                _lanes_in(a, b0, w, ow + L * o)
                o += a.shape[0]
        # the rows that hold the state and the road forces swap as the steps go, the same
        # for every group: where they are at the start of a chunk
        cyt, cyb, cvf, cvfl = L * oyt, L * oyb, L * ovf, L * ovfl
        for k0 in range(0, S, chunk):
            for g in range(first, last):
                ow, b0 = L * rows * (g - first), L * g
                sp = _ld(w, ow + L * osp)
                ya = ow + L * oya
                yt, yb, vf, vfl = ow + cyt, ow + cyb, ow + cvf, ow + cvfl
                oV_, oP_, oW_, oA_ = ow + L * oV, ow + L * oP, ow + L * oW, ow + L * oA
                ofw_, okacc_, orec_ = ow + L * ofw, ow + L * okacc, ow + L * orec
                u2 = L * 2 * n  # a state's inputs, from its offset (_lanes_layout)
                for k in range(k0, min(k0 + chunk, S)):
                    dt = _div(_bc(h[k]), sp)
                    half = _mul(_bc(0.5), dt)
                    if k > 0 and reuse[k]:  # as in _kernel: the left limits are stage 0's
                        vf, vfl = vfl, vf  # (the kinematics are yt's already)
                    else:
                        _lanes_couple(w, yt, 0, k, b0, n, nv, na, phi, dphi, on, rf, gf, Bp,
                                      sp)
                        _lanes_rows(w, nv, nr, vptr, vcol, oV_, yt + u2, vf)
                    _lanes_note(w, k, yt, yt + u2, vf, n, nv, na, phi_out, oA_, aptr, acol,
                                oW_, window, orec_, False)
                    _lanes_advance(w, yt, 0, k, n, nv, na, phi, on, oP_, oW_, vf, ofw_, onl,
                                   yt, okacc_, half, 0, ya, oV_, vptr, vcol, yt + u2)
                    src, dst = ya, yb
                    for mode in range(1, 4):
                        s = 1 if mode < 3 else 2
                        c = half if mode == 1 else (dt if mode == 2 else
                                                    _mul(_bc(1.0 / 6.0), dt))
                        _lanes_couple(w, src, s, k, b0, n, nv, na, phi, dphi, on, rf, gf, Bp,
                                      sp)
                        _lanes_rows(w, nv, nr, vptr, vcol, oV_, src + u2, vfl)
                        _lanes_advance(w, src, s, k, n, nv, na, phi, on, oP_, oW_, vfl, ofw_,
                                       onl, yt, okacc_, c, mode, dst, oV_, vptr, vcol,
                                       src + u2)
                        src, dst = dst, src
                    yt, yb = yb, yt
                    _lanes_couple(w, yt, 2, k, b0, n, nv, na, phi, dphi, on, rf, gf, Bp, sp)
                    _lanes_rows(w, nv, nr, vptr, vcol, oV_, yt + u2, vfl)
                    _lanes_note(w, k, yt, yt + u2, vfl, n, nv, na, phi_out, oA_, aptr, acol,
                                oW_, window, orec_, True)
            cyt, cyb, cvf, cvfl = yt - ow, yb - ow, vf - ow, vfl - ow
        for g in range(first, last):
            ow, b0 = L * rows * (g - first), L * g
            yt, vf = ow + cyt, ow + cvfl  # the end node's signals: the last left limits
            _lanes_note(w, S, yt, yt + L * 2 * n, vf, n, nv, na, phi_out, ow + L * oA, aptr,
                        acol, ow + L * oW, window, ow + L * orec, False)
            _lanes_out(w, yt, y, b0)
            o = orec
            for a in rec:
                _lanes_out(w, ow + L * o, a, b0)
                o += a.shape[0]


#: Bytes of tables (shapes, slopes, profile) that a chunk of :func:`_kernel_lanes`'s steps
#: reads: the chunk's tables stay in the L2 cache (512 kB a core on the machine measured)
#: while each group of the block runs it.
LANES_CHUNK_BYTES = 1 << 18

#: Bytes of the workspaces of the groups that :func:`_kernel_lanes` runs together, chunk
#: by chunk.
LANES_BLOCK_BYTES = 1 << 22


def _lanes_chunk(S: int, step_bytes: int) -> int:
    """The steps of a chunk of :func:`_kernel_lanes` (:data:`LANES_CHUNK_BYTES`), given the
    bytes of tables a step reads for every group."""
    return max(1, min(S, LANES_CHUNK_BYTES // max(step_bytes, 1)))


def _empty_lines(size: int) -> np.ndarray:
    """``np.empty(size)`` that starts a 64-byte cache line, for :func:`_kernel_lanes`'s
    workspace: each of its rows of eight doubles is then one line, and none of the
    kernel's 32-byte loads and stores spans two (off by 16 or 48 bytes, as ``np.empty``
    may give, half of them did: 10 modes x 8 vehicles 239-249 ns a member-step against
    200-209)."""
    buf = np.empty(size + 8)
    start = (-buf.ctypes.data % 64) // 8  # numpy's data are 8-byte aligned at least
    return buf[start:start + size]


def _nonzero_columns(a) -> tuple[np.ndarray, np.ndarray]:
    """``(ptr, col)``: the columns of the ``(B, rows, cols)`` member matrices ``a`` that are
    non-zero for some member, row ``i``'s in ``col[ptr[i]:ptr[i + 1]]``."""
    used = np.any(np.asarray(a) != 0, axis=0)
    ptr = np.concatenate([[0], np.cumsum(used.sum(axis=1))]).astype(np.int64)
    return ptr, np.nonzero(used)[1].astype(np.int64)


def _compressed(a, pad: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(values, ptr, col)``: the ``(B, rows, cols)`` member matrices ``a`` as compressed
    rows of the entries non-zero for some member (:func:`_nonzero_columns`), the values
    batch-last, ``(non-zeros, B)``. With ``pad`` > 1 every row has a multiple of ``pad``
    entries, at least ``pad``, for a kernel that takes them ``pad`` at a time with no
    loop for the rest: the added ones are zeros in a column ``cols`` (one past the last,
    where :func:`_kernel_lanes` keeps a zero input), except in a row whose one non-zero is
    1 for every member (a kinematic row, ``x' = v``): it keeps its one entry, which tells
    the kernel to copy the input."""
    a = np.asarray(a, dtype=float)
    ptr, col = _nonzero_columns(a)
    if pad > 1:
        a = np.concatenate([a, np.zeros(a.shape[:2] + (1,))], axis=2)
        counts = np.diff(ptr)
        padded = np.maximum(-(-counts // pad), 1) * pad
        # a row whose one non-zero is 1 for every member copies an input (x' = v): its
        # single entry, unpadded, tells the kernel so
        copies = counts == 1
        copies[copies] = np.all(a[:, np.flatnonzero(copies), col[ptr[:-1][copies]]] == 1.0,
                                axis=0)
        padded[copies] = 1
        col = np.concatenate([np.concatenate([col[ptr[i]:ptr[i + 1]],
                                              np.full(padded[i] - counts[i], a.shape[2] - 1)])
                              for i in range(counts.size)]).astype(np.int64)
        ptr = np.concatenate([[0], np.cumsum(padded)]).astype(np.int64)
    rows = np.repeat(np.arange(ptr.size - 1), np.diff(ptr))
    return np.ascontiguousarray(a[:, rows, col].T), ptr, col


def _on_span(P) -> np.ndarray:
    """``(3, S, na)``: whether an axle has a non-zero shape value or slope at a stage."""
    return np.any(P.phi != 0, axis=3) | np.any(P.dphi != 0, axis=3)


def _continuous(P) -> np.ndarray:
    """``(S,)``: whether step ``k``'s stage-0 tables (shapes, slopes, profile) equal step
    ``k - 1``'s stage-2 ones exactly, so that the left limits at node ``k`` are the first
    RK4 stage of step ``k`` (false for the first step)."""
    same = np.ones(P.h.size - 1, dtype=np.bool_)
    for t in (P.phi, P.dphi, *P.tables()):
        same &= np.all((t[2, :-1] == t[0, 1:]).reshape(same.size, -1), axis=1)
    return np.concatenate([[False], same])


def _generic_call(P, full: bool, window, lanes: int = 1):
    """``(args, finish)``: :func:`_kernel`'s arguments for a problem, and the function that
    turns the filled arrays into the numpy engine's outputs; with ``lanes`` > 1 (a
    summary), :func:`_kernel_lanes`'s, the batch padded to a multiple of them by repeating
    its last member (the padding is dropped from the results)."""
    S = P.h.size
    B = P.M.shape[0]
    na = P.W.shape[1]
    nu = P.vehicle.shape[2]
    Bpad = -(-B // lanes) * lanes
    take = np.minimum(np.arange(Bpad), B - 1)

    def padded(a, axis=0):
        a = np.asarray(a, dtype=float)
        # no copy of the (large) per-member tables when nothing is padded
        return a if Bpad == B or a.shape[axis] == 1 else np.take(a, take, axis=axis)

    def batch_last(a):
        return np.ascontiguousarray(np.moveaxis(padded(a), 0, -1))

    # the state the kernel overwrites with the final state: always a copy (for one member
    # the batch-last view of y0 is already contiguous, and the caller's y0 was overwritten)
    y = np.array(np.moveaxis(padded(P.y0), 0, -1), dtype=float, order="C")
    if full:
        ys, us, fs = np.empty((S + 1, y.shape[0], B)), np.empty((S + 1, nu, B)), \
            np.empty((S + 1, na, B))
    else:
        ys = us = fs = np.empty((1, 1, 1))
    extremes = summary_extremes(P, Bpad, rows_first=True)
    window = np.ones(S + 1, dtype=np.bool_) if window is None else np.asarray(window, bool)
    M = padded(P.M)
    modal = (1.0 / M, padded(P.C) / M, padded(P.K) / M)
    # the profile tables with the members last
    r, g = (np.swapaxes(padded(a, 2), 2, 3) for a in P.tables())
    tables = (P.phi, P.dphi, _on_span(P))
    if lanes == 1:
        vehicle, accel = _compressed(padded(P.vehicle)), _compressed(padded(P.accel))
        modal, records = tuple(batch_last(a) for a in modal), (window, full, ys, us, fs)
    else:
        # two entries a pass, the columns unsigned (numba then leaves out the wrap-around
        # of negative indices); the modal parameters one (3 n, B) array, the three of each
        # mode in turn; the tables step first, the profile's flat
        vehicle, accel = ((v, p.astype(np.uint64), c.astype(np.uint64))
                          for v, p, c in (_compressed(padded(a), 2) for a in (P.vehicle, P.accel)))
        modal = (batch_last(np.stack(modal, axis=2).reshape(Bpad, -1)),)
        tables = tuple(np.swapaxes(a, 0, 1) for a in tables)
        r, g = (np.ascontiguousarray(np.swapaxes(a, 0, 1), dtype=float).reshape(-1)
                for a in (r, g))
        rows = _lanes_layout(M.shape[1], y.shape[0], na, vehicle[0].shape[0],
                             accel[0].shape[0], sum(a.shape[0] for a in extremes.values()))
        # the groups run together chunk by chunk (_kernel_lanes): as many workspaces as
        # LANES_BLOCK_BYTES hold
        together = min(Bpad // lanes, max(1, LANES_BLOCK_BYTES // (8 * lanes * rows[-1])))
        # the bytes of a step's tables that every group reads: the shapes, slopes and
        # flags, and a shared profile (a profile per member is read once whatever the order)
        shared = 16 * tables[0][0].size + tables[2][0].size + (
            16 * 3 * na if P.tables()[0].shape[2] == 1 else 0)
        records = (window, _empty_lines(together * lanes * rows[-1]),
                   np.zeros(max(na, 1), dtype=np.uint64), _lanes_chunk(S, shared))
    phi, dphi, on = (np.ascontiguousarray(a, dtype=a.dtype if a.dtype == bool else float)
                     for a in tables)
    args = (np.ascontiguousarray(P.h, dtype=float), phi, dphi, on, _continuous(P),
            np.ascontiguousarray(r, dtype=float), np.ascontiguousarray(g, dtype=float),
            np.ascontiguousarray(P.phi_out, dtype=float), *modal,
            np.ascontiguousarray(padded(P.speed), dtype=float), *vehicle, *accel,
            batch_last(P.W), y, *records, *extremes.values())

    def finish():
        if full:
            return {"y": np.moveaxis(ys, 2, 1), "u": np.moveaxis(us, 2, 1),
                    "f": np.moveaxis(fs, 2, 1)}
        return {**{k: v[:, :B].T for k, v in extremes.items()}, "final_state": y[:, :B].T}

    return args, finish


def run_kernel(P, full: bool, window) -> dict:
    """Run :func:`_kernel` on an :class:`~vbictl._engine.EngineProblem`; numpy-engine outputs."""
    args, finish = _generic_call(P, full, window)
    _kernel(*args)
    return finish()


def run_lanes(P, window) -> dict:
    """A summary run of :func:`_kernel_lanes` (compiled with LLVM's SLP vectoriser, which
    packs its lanes into SIMD registers); numpy-engine outputs."""
    args, finish = _generic_call(P, False, window, LANES_WIDE)
    with slp_vectorized(loops=False):
        _kernel_lanes(*args)
    return finish()


# --------------------------------------------------------------------------- specialised kernels
# The generic kernel above loops over modes, axles and vehicle states at run
# time, so each stage walks small arrays in memory. For summary runs (the
# batches that matter for speed) we generate, once per layout, a kernel whose
# member loop body is the whole RK4 step written out for that layout: states,
# member parameters and stage values are scalar locals, the body is
# branch-free straight-line code, and the compiler vectorises it across
# members. Steps with every axle off the span use a second body without the
# coupling terms (phi = phi' = 0 there exactly, so the result is unchanged).

_SPECIAL = {}
#: The road of a generated kernel's key (its sixth entry) given as the members' samples
#: (:class:`vbictl._crossing.RoadSamples`): 0 is one shared table, 1 a table per member.
ROAD_SAMPLES = 2
#: Largest n_modes * n_axles written out; beyond it the generic kernel runs.
SPECIAL_MAX_TERMS = 40
#: Members advanced together by one generated kernel: independent chains of
#: arithmetic that keep the floating-point units busy (a single member's RK4
#: stages are one long dependency chain).
LANES = 4



def _gen_source(n, nv, na, n_out, n_acc, per_member_profile, lanes, vpat, apat):
    """Python source of the kernel for one layout (see the section comment).

    ``per_member_profile``: the road as one table shared by the batch (0), a table per
    member (1) or the members' samples (:data:`ROAD_SAMPLES`). ``vpat``, ``apat``: which
    entries of the vehicle and acceleration blocks are non-zero for some member; the
    others are left out of the written-out sums (a group of vehicles has a
    block-diagonal model, so this keeps the cost linear in the number of vehicles).
    """
    nx, nu, nr = 2 * n + nv, nv + 2 * na, nv + na
    samples = per_member_profile == ROAD_SAMPLES

    def dot(prefix, x, terms, pattern):
        """``sum_c {prefix}{c}{x} * terms[c]`` over the pattern's non-zero entries."""
        used = [f"{prefix}{c}{x} * {t}" for c, t in enumerate(terms) if pattern[c]]
        return " + ".join(used) if used else "0.0"

    def stage(s, Y, coupled, t, x):
        """Lines for the derivative d{t}_c (with u and the road forces f{t}) at stage s.

        ``x`` is the lane suffix; ``Y`` the stage's state expressions.
        """
        out = []
        # zc, zd: mirrors contact_kinematics in _crossing.py (tests/test_crossing.py
        # evaluates these lines against it)
        for i in range(na):
            if samples:  # interpolated at the step's start (road_lines)
                r, g = f"r{s}_{i}{x}", f"g{s}_{i}{x}"
            else:
                r = f"R[{s}, k, {i}, b{x}]" if per_member_profile else f"r{s}_{i}"
                g = f"G[{s}, k, {i}, b{x}]" if per_member_profile else f"g{s}_{i}"
            zc, zcd, zqd = [r], [g], []
            if coupled:
                zc += [f"p{s}_{i}_{j} * {Y[j]}" for j in range(n)]
                zcd += [f"dp{s}_{i}_{j} * {Y[j]}" for j in range(n)]
                zqd = [f" + p{s}_{i}_{j} * {Y[n + j]}" for j in range(n)]
            out.append(f"zc{t}_{i}{x} = " + " + ".join(zc))
            out.append(f"zd{t}_{i}{x} = sp{x} * ({' + '.join(zcd)})" + "".join(zqd))
        u = ([Y[2 * n + c] for c in range(nv)] + [f"zc{t}_{i}{x}" for i in range(na)]
             + [f"zd{t}_{i}{x}" for i in range(na)])
        for row in range(nr):
            name = f"d{t}_{2 * n + row}{x}" if row < nv else f"f{t}_{row - nv}{x}"
            out.append(f"{name} = " + dot(f"V{row}_", x, u, vpat[row]))
        for j in range(n):
            out.append(f"d{t}_{j}{x} = {Y[n + j]}")
            force = ""
            if coupled:
                force = "(" + " + ".join(f"p{s}_{i}_{j} * (f{t}_{i}{x} - W{i}{x})"
                                         for i in range(na)) + f") * Mi{j}{x}"
            out.append(f"d{t}_{n + j}{x} = {force} - CM{j}{x} * {Y[n + j]} - KM{j}{x} * {Y[j]}")
        return out, u

    def note(x, u, t="1", left=False):
        """Running extremes of the node: right limits (stage-0 signals), or with ``left``
        the contact forces and accelerations as left limits (stage 2 at the new state)."""
        out = []
        if left:
            for i in range(na):
                out += [f"cf{x} = W{i}{x} - f{t}_{i}{x}",
                        f"clmax{i}{x} = max(clmax{i}{x}, cf{x})",
                        f"clmin{i}{x} = min(clmin{i}{x}, cf{x})"]
            for a in range(n_acc):
                acc = dot(f"A{a}_", x, u, apat[a])
                out += [f"almax{a}{x} = max(almax{a}{x}, abs({acc}))"]
            return out
        for o in range(n_out):
            w = " + ".join(f"po{o}_{j} * y{j}{x}" for j in range(n))
            out += [f"w{x} = {w}", f"wmax{o}{x} = max(wmax{o}{x}, w{x})",
                    f"wmin{o}{x} = min(wmin{o}{x}, w{x})",
                    # branch-free, as the rest of the lane (a branch here changed how the
                    # lanes vectorise, and a member's result with the batch's size):
                    # off the window the value is pushed out of reach, on it exactly w
                    f"wwmax{o}{x} = max(wwmax{o}{x}, w{x} - off)",
                    f"wwmin{o}{x} = min(wwmin{o}{x}, w{x} + off)"]
        for i in range(na):
            out += [f"cf{x} = W{i}{x} - f1_{i}{x}", f"cmax{i}{x} = max(cmax{i}{x}, cf{x})",
                    f"cmin{i}{x} = min(cmin{i}{x}, cf{x})"]
        for a in range(n_acc):
            acc = dot(f"A{a}_", x, u, apat[a])
            out += [f"amax{a}{x} = max(amax{a}{x}, abs({acc}))"]
        return out

    def road_lines(x, stages=(0, 1, 2)):
        """A member's road at the step's stage points, from its samples: the elevation
        ``e[k] + frac (e[k+1] - e[k])`` and rate ``(e[k+1] - e[k]) / dx ratio``, as
        member_tables."""
        if not samples:
            return []
        out = []
        for s in stages:
            for i in range(na):
                kk = f"ki{s}_{i}"
                out += [f"r{s}_{i}{x}, g{s}_{i}{x} = road_at(R[b{x}, {kk}], R[b{x}, {kk} + 1], "
                        f"dxr, fr{s}_{i}, qr{i})"]
        return out

    def step(coupled, x):
        Y = [f"y{c}{x}" for c in range(nx)]
        st, u = stage(0, Y, coupled, "1", x)
        out = road_lines(x) + st + note(x, u) + [f"dt{x} = hk / sp{x}"]
        for t, s, frac, prev in (("2", 1, "0.5 * ", "1"), ("3", 1, "0.5 * ", "2"),
                                 ("4", 2, "", "3")):
            Ys = [f"(y{c}{x} + {frac}dt{x} * d{prev}_{c}{x})" for c in range(nx)]
            out += stage(s, Ys, coupled, t, x)[0]
        out += [f"y{c}{x} = y{c}{x} + (dt{x} / 6.0) * (d1_{c}{x} + 2.0 * d2_{c}{x}"
                f" + 2.0 * d3_{c}{x} + d4_{c}{x})" for c in range(nx)]
        # left limits at the end node; the unused derivative lines are dead code
        st, u = stage(2, Y, coupled, "5", x)
        return out + st + note(x, u, "5", left=True)

    def hoist(kk):
        out = ["hk = h[k]", "off = 0.0 if window[k] else 1e300"] if kk == "k" else \
              ["off = 0.0 if window[S] else 1e300"]
        for s in range(3):
            for i in range(na):
                if samples:
                    out += [f"ki{s}_{i} = KI[{s}, {kk}, {i}]", f"fr{s}_{i} = FR[{s}, {kk}, {i}]"]
                elif not per_member_profile:
                    out += [f"r{s}_{i} = R[{s}, {kk}, {i}, 0]", f"g{s}_{i} = G[{s}, {kk}, {i}, 0]"]
                for j in range(n):
                    out += [f"p{s}_{i}_{j} = PHI[{s}, {kk}, {i}, {j}]",
                            f"dp{s}_{i}_{j} = DPHI[{s}, {kk}, {i}, {j}]"]
        return out

    summary = ([("wmax", o, "w_max") for o in range(n_out)]
               + [("wmin", o, "w_min") for o in range(n_out)]
               + [("wwmax", o, "w_wmax") for o in range(n_out)]
               + [("wwmin", o, "w_wmin") for o in range(n_out)]
               + [("cmax", i, "c_max") for i in range(na)]
               + [("cmin", i, "c_min") for i in range(na)]
               + [("amax", a, "a_max") for a in range(n_acc)]
               + [("clmax", i, "cl_max") for i in range(na)]
               + [("clmin", i, "cl_min") for i in range(na)]
               + [("almax", a, "al_max") for a in range(n_acc)])
    # with the road as samples, R is the members' elevations (B, samples) and G their
    # spacing (1,): the slopes are formed where they are read (a pass over the samples and
    # half the kernel's reads fewer); KI, FR, QR where the stage points lie: (3, S, na)
    # intervals and fractions, the axles' speed ratios
    lines = ["def kernel(h, PHI, DPHI, R, G, phi_out, Minv, CM, KM, spd, V, A, W, y, window,",
             "           coupled, w_max, w_min, w_wmax, w_wmin, c_max, c_min, a_max, cl_max,",
             "           cl_min, al_max" + (", KI, FR, QR):" if samples else "):"),
             "    S = h.size"]
    lines += [f"    qr{i} = QR[{i}]" for i in range(na) if samples]
    lines += ["    dxr = G[0]"] if samples else []
    lines += [f"    po{o}_{j} = phi_out[{o}, {j}]" for o in range(n_out) for j in range(n)]
    lines += [f"    for b0 in range(0, y.shape[1], {lanes}):"]
    load = []
    for lane in range(lanes):
        x = f"_{lane}"
        load += [f"b{x} = b0 + {lane}", f"sp{x} = spd[b{x}]"]
        load += [f"y{c}{x} = y[{c}, b{x}]" for c in range(nx)]
        load += [f"V{r_}_{c}{x} = V[{r_}, {c}, b{x}]" for r_ in range(nr) for c in range(nu)
                 if vpat[r_][c]]
        load += [f"A{a}_{c}{x} = A[{a}, {c}, b{x}]" for a in range(n_acc) for c in range(nu)
                 if apat[a][c]]
        load += [f"W{i}{x} = W[{i}, b{x}]" for i in range(na)]
        load += [f"{nm}{j}{x} = {arr}[{j}, b{x}]" for j in range(n)
                 for nm, arr in (("Mi", "Minv"), ("CM", "CM"), ("KM", "KM"))]
        load += [f"{nm}{idx}{x} = {arr}[{idx}, b{x}]" for nm, idx, arr in summary]
    lines += ["        " + ln for ln in load]
    lines += ["        for k in range(S):"]
    lines += ["            " + ln for ln in hoist("k")]
    lines += ["            if coupled[k]:"]
    lines += ["                " + ln for lane in range(lanes) for ln in step(True, f"_{lane}")]
    lines += ["            else:"]
    lines += ["                " + ln for lane in range(lanes) for ln in step(False, f"_{lane}")]
    # the end node: left limit of the last step (stage 2), recorded like the others
    lines += ["        k = S - 1"] + ["        " + ln for ln in hoist("k")[2:]]
    lines += ["        off = 0.0 if window[S] else 1e300"]
    for lane in range(lanes):
        x = f"_{lane}"
        st, u = stage(2, [f"y{c}{x}" for c in range(nx)], True, "1", x)
        lines += ["        " + ln for ln in road_lines(x, (2,)) + st + note(x, u)]
        lines += [f"        y[{c}, b{x}] = y{c}{x}" for c in range(nx)]
        lines += [f"        {arr}[{idx}, b{x}] = {nm}{idx}{x}" for nm, idx, arr in summary]
    if samples:
        # Without fast-math: in the kernel's own arithmetic, reassociation and fused
        # products rounded these values by where a lane sat in the batch (a member's DAF
        # changed in its 16th digit with the batch's size). Here they are the tables'
        # values, bit for bit, leaves of the kernel's sums. LLVM inlines the function; the
        # flags are the instructions' own.
        lines += ["", "", "@njit(cache=True, nogil=True, error_model='numpy', fastmath=False)",
                  "def road_at(e0, e1, dx, frac, ratio):",
                  "    rise = e1 - e0",
                  "    return e0 + frac * rise, (rise / dx) * ratio"]
    return "\n".join(lines) + "\n"


def _lanes(n, nv, na):
    """Lanes for a layout: 4 for small systems; 1 where 4 copies of the
    written-out step would take long to compile (tens of seconds)."""
    return LANES if (2 * n + nv) * (nv + 2 * na) <= 64 else 1


#: Fewest modes for which a layout too wide for four lanes runs the generic kernel.
GENERIC_MIN_MODES = 5


def written_out(n, nv, na) -> bool:
    """Whether a summary run of the layout takes its generated kernel (else the generic one).

    Up to :data:`SPECIAL_MAX_TERMS` mode-axle terms, except layouts of
    :data:`GENERIC_MIN_MODES` modes or more that are too wide for four lanes: one lane
    is scalar code, and the generic kernel, vectorised over the members of a tile, ran
    those faster (per member-step, 512 members: 10 modes x 1 vehicle 140 ns against
    158, 20 x 1 206 against 394, 10 x 2 186 against 265; but 1 x 4 272 against 98 and
    2 x 8 359 against 293) without a 20-40 s compile per layout. The generic kernel's
    four-term passes (1,024 members) brought 10 x 1 to 109 ns, 1 x 4 to 170 and 2 x 8
    to 344: the same choices still hold.
    """
    if n * na > SPECIAL_MAX_TERMS:
        return False
    return _lanes(n, nv, na) > 1 or n < GENERIC_MIN_MODES


#: Fewest modes per axle for which a summary of a layout the generic kernel takes runs the
#: lanes kernel instead, whatever its mode-axle terms (:data:`LANES_MAX_TERMS`).
LANES_MIN_MODES_PER_AXLE = 4

#: Most mode-axle terms for which such a summary runs the lanes kernel with fewer modes
#: an axle than :data:`LANES_MIN_MODES_PER_AXLE`.
LANES_MAX_TERMS = 120


def lanes_fit(n, na, B=None) -> bool:
    """Whether a summary run of a layout that is not written out (:func:`written_out`)
    takes :func:`_kernel_lanes` rather than the generic kernel.

    Where the modes outnumber the axles :data:`LANES_MIN_MODES_PER_AXLE` times or more
    (per member-step, 256 members, 2,000 steps: 30 modes x 1 vehicle 139-150 ns against
    206-210, 10 x 1 72-75 against 95-97, 10 x 2 98-104 against 123-125, 20 x 4 224-236
    against 266-284), or there are at most :data:`LANES_MAX_TERMS` mode-axle terms (since
    the vehicle rows' indices are unsigned, in one process: 10 x 8 250-276 against
    276-284, 5 x 8 172-176 against 228-241, 10 x 4 148-153 against 176, 8 x 4 129-132
    against 147-150, 4 x 16 299-325 against 397-401, 2 x 24 449-484 against 567-570).
    With more terms and fewer modes an axle the two are even or the generic kernel is
    ahead (20 x 8 371-406 against 379-384, 10 x 16 437-511 against 473-475, 30 x 8
    503-520 against 485-498). Given the batch ``B`` (``backend="auto"``), also at least
    two groups of lanes: the padding of the last group is work for nothing. Without it
    (``backend="numba"``) the layout alone decides, so that the chunks of a sweep, which
    must repeat exactly, all run one kernel whatever their size.
    """
    return ((n >= LANES_MIN_MODES_PER_AXLE * na or n * na <= LANES_MAX_TERMS)
            and (B is None or B >= 2 * LANES_WIDE))


def _special_kernel(*key):
    """The compiled kernel for ``(n, nv, na, n_out, n_acc, per_member_profile, lanes,
    vpat, apat)`` (see :func:`_gen_source`).

    Compiled by :func:`vbictl._numba_codegen.compile_generated` (cached on
    disk: a written-out kernel takes several seconds to compile).
    """
    if key in _SPECIAL:
        return _SPECIAL[key]
    kernel = compile_generated(_gen_source(*key),
                               label=f"vbictl._engine_numba for the layout {key}")
    _SPECIAL[key] = kernel
    return kernel


def _layout(P, lanes=None) -> tuple:
    """The :func:`_special_kernel` key of a problem."""
    B, n = P.M.shape
    na = P.W.shape[1]
    nv = P.y0.shape[1] - 2 * n

    def pattern(a):
        return tuple(tuple(bool(v) for v in row) for row in np.any(np.asarray(a) != 0, axis=0))

    # the road: 0 shared (one table row), 1 a table per member, 2 a member's samples
    road = ROAD_SAMPLES if P.road is not None else int(P.r.shape[2] > 1)
    return (n, nv, na, P.phi_out.shape[0], P.accel.shape[1], road,
            _lanes(n, nv, na) if lanes is None else lanes, pattern(P.vehicle), pattern(P.accel))


def _special_call(P, window, key):
    """``(args, finish)`` of the generated kernel ``key`` for a problem (see
    :func:`_generic_call`). The batch is padded to a multiple of the lanes by repeating
    its last member; the padding is dropped from the results."""
    B = P.M.shape[0]
    S = P.h.size
    lanes, per_member = key[6], key[5]
    Bpad = -(-B // lanes) * lanes
    take = np.minimum(np.arange(Bpad), B - 1)

    def batch_last(a, axis=0):
        a = np.asarray(a, dtype=float)
        if Bpad != B:  # no copy of the (large) per-member tables when nothing is padded
            a = np.take(a, take, axis=axis)
        return np.ascontiguousarray(np.moveaxis(a, axis, -1))

    y = np.array(batch_last(P.y0), order="C")  # a copy: the kernel writes the final state
    M = np.asarray(P.M, float)
    extremes = summary_extremes(P, Bpad, rows_first=True)
    window = np.ones(S + 1, dtype=np.bool_) if window is None else np.asarray(window, bool)
    coupled = np.any(P.phi != 0, axis=(0, 2, 3)) | np.any(P.dphi != 0, axis=(0, 2, 3))
    road = ()
    if per_member == ROAD_SAMPLES:  # the members' samples, a row each, and the points
        R = P.road.elevation if Bpad == B else np.take(P.road.elevation, take, axis=0)
        G = np.array([P.road.dx])
        road = (P.road.k, P.road.frac, P.road.ratio)
    elif per_member:
        R, G = batch_last(P.r, 2), batch_last(P.g, 2)  # (3, S, na, Bpad)
    else:
        R = np.ascontiguousarray(np.swapaxes(P.r, 2, 3), dtype=float)
        G = np.ascontiguousarray(np.swapaxes(P.g, 2, 3), dtype=float)
    # Compiled without LLVM's SLP vectorizer (numba's default): it made this kernel
    # faster for 10 modes but up to 1.9x slower for 1-5 modes or 4 vehicles.
    args = (np.ascontiguousarray(P.h, dtype=float), np.ascontiguousarray(P.phi, dtype=float),
            np.ascontiguousarray(P.dphi, dtype=float), R, G,
            np.ascontiguousarray(P.phi_out, dtype=float), batch_last(1.0 / M),
            batch_last(P.C / M), batch_last(P.K / M), batch_last(P.speed),
            batch_last(P.vehicle), batch_last(P.accel), batch_last(P.W), y, window, coupled,
            *extremes.values(), *road)

    def finish():  # the padding members are dropped
        return {**{k: v[:, :B].T for k, v in extremes.items()}, "final_state": y[:, :B].T}

    return args, finish


def run_special(P, window, lanes=None) -> dict:
    """Summary run through the generated kernel for the problem's layout."""
    key = _layout(P, lanes)
    args, finish = _special_call(P, window, key)
    _special_kernel(*key)(*args)
    return finish()


# --------------------------------------------------------------------------- which kernel runs
# backend="auto" runs a call on the best kernel that is compiled -- in this process or in
# numba's on-disk cache (vbictl._jit.ready) -- and otherwise on the next best: the generic
# kernel, or the numpy engine. The best one is then compiled in a background process, or
# here, once running elsewhere would cost more than compiling: for a call too long to
# run on the fallback, or when the time the fallback has lost over the calls so far
# reaches the compile time (the ski-rental rule: at most twice the best total). The
# estimates below only choose; every kernel gives the same results to rounding.

#: Estimated CPU seconds per member-step, ``a + b * nx * nu`` (``nx`` states, ``nu``
#: vehicle inputs), and per step of the batch, measured on a 2-core Xeon:
#: ``(a, b, per_step)``. The generic kernel's ``b`` from wide layouts on an AMD EPYC
#: (512 members: 30 modes x 1 vehicle 0.21-0.26 us, 10 x 8 0.31-0.37 us; the estimate
#: errs high for many vehicles, whose axles are mostly off the span).
COST_NUMPY = (4e-7, 8e-9, 2e-4)
COST_GENERIC = (2e-8, 1e-9, 1.2e-6)
COST_SPECIAL = (8e-9, 1.2e-9, 0.0)
#: The lanes kernel's (30 modes x 1 vehicle 0.14-0.18 us on the EPYC).
COST_LANES = (2e-8, 0.55e-9, 0.0)
#: Estimated CPU seconds to compile the generic kernel (18-20 s: its four-term passes are
#: more loops than the 11 s kernel before them), and a generated one from the length of
#: its source, ``a + (chars / 1e4) ** b`` (8 s for one mode and a sprung mass, 40 kB of
#: source; 23 s for five modes, 85 kB).
COMPILE_GENERIC = 20.0
#: Estimated CPU seconds to compile the lanes kernel (14.3-14.9 s measured, empty cache).
COMPILE_LANES = 15.0
COMPILE_SPECIAL = (2.0, 1.4)

#: CPU seconds lost so far on a fallback, per kernel not yet compiled (ski rental).
_LOST: dict = {}


def _cost(coef, P, full=False) -> float:
    """Estimated CPU seconds of a run with the cost coefficients ``coef``."""
    B, n = P.M.shape
    S = P.h.size
    nx, nu = P.y0.shape[1], P.vehicle.shape[2]
    a, b, per_step = coef
    if full and coef is COST_NUMPY:
        per_step /= 2  # no left limits to evaluate
    tiles = -(-B // TILE) if coef is COST_GENERIC else 1
    if coef is COST_LANES:  # the padding members cost as much as the others
        B = -(-B // LANES_WIDE) * LANES_WIDE
    return S * (B * (a + b * nx * nu) + per_step * tiles)


class _Candidate:
    """One way to run a call: a compiled kernel, its arguments and its estimated costs;
    ``compiling``: the context its first call compiles in (its LLVM passes)."""

    def __init__(self, spec, dispatcher, call, cost, compile_cost,
                 compiling=contextlib.nullcontext):
        self.spec, self.dispatcher, self._call = spec, dispatcher, call
        self.cost, self.compile_cost = cost, compile_cost
        self._compiling = compiling
        self._prepared = None

    def prepared(self):
        if self._prepared is None:
            self._prepared = self._call()
        return self._prepared

    def ready(self) -> bool:
        from . import _jit

        return _jit.ready(self.dispatcher, _jit.signature(self.dispatcher, self.prepared()[0]))

    def run(self) -> dict:
        args, finish = self.prepared()
        with self._compiling():
            self.dispatcher(*args)
        return finish()


@functools.lru_cache(maxsize=256)
def _special_compile_cost(key) -> float:
    """Estimated CPU seconds to compile the generated kernel ``key`` (:data:`COMPILE_SPECIAL`);
    remembered, since writing the source takes a millisecond and every call asks."""
    chars = len(_gen_source(*key))
    return COMPILE_SPECIAL[0] + (chars / 1e4) ** COMPILE_SPECIAL[1]


def _candidates(P, full, window) -> list:
    """The compiled ways to run a call, best first."""
    B, n = P.M.shape
    na = P.W.shape[1]
    out = []
    if not full and written_out(n, P.y0.shape[1] - 2 * n, na):
        key = _layout(P)
        out.append(_Candidate({"module": __name__, "kernel": "special", "key": key},
                              _special_kernel(*key), lambda: _special_call(P, window, key),
                              _cost(COST_SPECIAL, P), _special_compile_cost(key)))
    elif not full and lanes_fit(n, na, B):
        out.append(_Candidate({"module": __name__, "kernel": "lanes"}, _kernel_lanes,
                              lambda: _generic_call(P, False, window, LANES_WIDE),
                              _cost(COST_LANES, P), COMPILE_LANES,
                              lambda: slp_vectorized(loops=False)))
    out.append(_Candidate({"module": __name__, "kernel": "generic"}, _kernel,
                          lambda: _generic_call(P, full, window), _cost(COST_GENERIC, P, full),
                          COMPILE_GENERIC))
    return out


def run_auto(P, full: bool, window):
    """The call on the best kernel worth running now (see the section comment), or None:
    run it on the numpy engine."""
    from . import _jit

    best, *others = _candidates(P, full, window)
    if best.ready():
        return best.run()
    fallback = next((c for c in others if c.ready()), None)
    fallback_cost = fallback.cost if fallback is not None else _cost(COST_NUMPY, P, full)
    name = _jit._name(best.spec)
    _LOST[name] = _LOST.get(name, 0.0) + max(0.0, fallback_cost - best.cost)
    if _LOST[name] >= best.compile_cost:
        # the fallback has cost as much as compiling: take what a background compiler
        # has left in the cache (waiting for it if it is still at work), else compile here
        _jit.wait(best.spec, timeout=2 * best.compile_cost)
        _LOST.pop(name, None)
        return best.run()
    _jit.compile_in_background(best.spec)
    return fallback.run() if fallback is not None else None


def _dummy_problem(key=None):
    """A two-member, two-step problem whose arguments have the types of any real call,
    of the generated kernel ``key`` (its layout and sparsity) or, without one, of
    the generic kernel: what the background compiler and :func:`~vbictl._jit.warmup`
    compile for."""
    from ._engine import EngineProblem

    n, nv, na, n_out, n_acc, per_member, lanes, vpat, apat = key or (
        1, 2, 1, 1, 1, False, 1, None, None)
    B, S = max(2, lanes), 2
    vehicle = np.array(vpat, float) if vpat is not None else np.ones((nv + na, nv + 2 * na))
    accel = np.array(apat, float) if apat is not None else np.ones((n_acc, nv + 2 * na))
    Bp = B if per_member else 1
    table = np.full((3, S, na, n), 0.5)
    road, r = None, np.zeros((3, S, Bp, na))
    if per_member == ROAD_SAMPLES:  # two samples a member, every stage point on the first
        from ._crossing import RoadSamples

        road, r = RoadSamples(np.zeros((B, 2)), 1.0,
                              np.zeros((3, S, na), dtype=np.int64), np.zeros((3, S, na)),
                              np.ones(na), [], None, None, "numpy"), None
    return EngineProblem(
        h=np.full(S, 0.1), phi=table, dphi=table, r=r, g=r, road=road,
        phi_out=np.ones((n_out, n)), M=np.ones((B, n)),
        C=np.zeros((B, n)), K=np.ones((B, n)), speed=np.ones(B),
        vehicle=np.broadcast_to(-1e-3 * vehicle, (B,) + vehicle.shape).copy(),
        accel=np.broadcast_to(accel, (B,) + accel.shape).copy(), W=np.ones((B, na)),
        y0=np.zeros((B, 2 * n + nv)))


def compile_spec(spec: dict) -> None:
    """Compile (or load from the cache) the kernel a spec of :func:`_candidates` names."""
    if spec["kernel"] == "generic":
        run_kernel(_dummy_problem(), False, None)
        return
    if spec["kernel"] == "lanes":
        run_lanes(_dummy_problem(), None)
        return
    key = tuple(spec["key"])
    key = key[:7] + tuple(tuple(tuple(bool(v) for v in row) for row in pat) for pat in key[7:])
    run_special(_dummy_problem(key), None, lanes=key[6])


def common_specs() -> list[tuple[str, dict]]:
    """``(label, spec)`` of the kernels :func:`vbictl._jit.warmup` compiles: the generic
    kernel (every :func:`~vbictl.crossing_response`), the generated kernels of the
    studies' layouts -- one, two and three modes under a :class:`~vbictl.SprungMass`, a
    shared road and one per member -- and the lanes kernel (batches of many modes, or
    of many modes and vehicles, :func:`lanes_fit`)."""
    from .vehicles import MovingForce, SprungMass

    specs = [("crossing_response (any layout)", {"module": __name__, "kernel": "generic"})]
    for vehicle in (SprungMass(1e4, 4e5, 1e4), MovingForce(1e5)):
        lm = vehicle.linear_model()
        nv, na = lm.A.shape[0], lm.static_load.size
        from ._engine import vehicle_block

        block, acc = vehicle_block(lm)
        for n in ((1, 2, 3) if isinstance(vehicle, SprungMass) else (1,)):
            for per_member in (0, ROAD_SAMPLES):  # a Monte Carlo's roads: one sample grid
                P = _dummy_problem((n, nv, na, 1, acc.shape[0], per_member, 1, None, None))
                P.vehicle = np.broadcast_to(block, P.vehicle.shape[:1] + block.shape).copy()
                P.accel = np.broadcast_to(acc, P.accel.shape[:1] + acc.shape).copy()
                key = _layout(P)
                label = (f"batch: {n} mode{'s' * (n > 1)}, {type(vehicle).__name__}, "
                         f"{'a profile per member' if per_member else 'shared profile'}")
                specs.append((label, {"module": __name__, "kernel": "special", "key": key}))
    # the batches of many modes or of many modes and vehicles (lanes_fit), any layout
    specs.append(("batch: many modes or vehicles (any layout)",
                  {"module": __name__, "kernel": "lanes"}))
    return specs
