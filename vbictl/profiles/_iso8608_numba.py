"""The random-phase harmonics' coefficients as one compiled loop (optional: numba).

Private, and imported only where numba is installed: :func:`vbictl.profiles.iso8608.
_realisations` calls :func:`phase_coefficients` (and :func:`chirp_real`) once they are
compiled. A harmonic's coefficient is ``w exp(2 pi i u)`` for its uniform draw ``u`` and
complex weight ``w``;
the C library's ``cos`` and ``sin`` (numpy's complex exp) take ~25-45 ns a harmonic,
55-90 us for a realisation's 2,063 harmonics (1 in spacing, a 75 m road). This loop
evaluates the same polynomials as :func:`vbictl.profiles.iso8608._unit_turns` (a quarter
turn reduction and Taylor series, no library call), which LLVM vectorises: ~1.5 ns a
harmonic. Both are IEEE products and sums in the same order, so they give the same bits on
any platform; :func:`vbictl.profiles.iso8608._compiled_synthesis` checks that once a process
(a compiler that fused multiply-adds would round otherwise) before it uses the loop.

They compile in well under a second, once per installation (``vbictl warmup`` covers
it); until then numpy forms the coefficients and a background process compiles it
(:mod:`vbictl._jit`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._seeded_numba import dummy_args as draws_dummy_args
from ._seeded_numba import uniform_draws

#: What :mod:`vbictl._jit` needs to compile :func:`phase_coefficients` in a child process.
SPEC = {"module": __name__, "kernel": "ISO 8608 phases"}


@njit(cache=True, nogil=True, error_model="numpy")
def phase_coefficients(u, first, weights, taylor, coef):  # pragma: no cover - compiled
    """``coef[i, k] = weights[j] exp(2 pi i u[i, k])`` for ``k = first + j``.

    ``u`` ``(g, draws)``: each realisation's uniform draws in [0, 1); ``weights`` ``(2,
    h)``: the complex weights (real, imaginary rows: contiguous loads, which LLVM
    vectorises where a column's strided ones it did not, 14 -> 1.5 ns) of harmonics
    ``first..first+h-1``; ``taylor`` ``(17,)``:
    :data:`vbictl.profiles.iso8608._QUARTER_TURN_TAYLOR`; ``coef`` ``(>= g, 2 columns)``:
    the complex coefficients viewed as pairs of floats. The
    arithmetic of :func:`vbictl.profiles.iso8608._unit_turns` and ``_weighted``, step
    for step.
    """
    s0, s1, s2, s3, s4, s5, s6, s7 = (taylor[0], taylor[1], taylor[2], taylor[3],
                                      taylor[4], taylor[5], taylor[6], taylor[7])
    c0, c1, c2, c3, c4, c5, c6, c7, c8 = (taylor[8], taylor[9], taylor[10], taylor[11],
                                          taylor[12], taylor[13], taylor[14], taylor[15],
                                          taylor[16])
    n = weights.shape[1]
    for i in range(u.shape[0]):
        turns = u[i, first:first + n]
        out = coef[i, 2 * first:2 * (first + n)]
        for j in range(n):
            t = 4.0 * turns[j]
            quarter = math.floor(t + 0.5)  # the nearest quarter turn, 0..4
            r = t - quarter  # exact, |r| <= 1/2
            z = r * r
            s = (((((((s7 * z + s6) * z + s5) * z + s4) * z + s3) * z + s2) * z + s1) * z
                 + s0) * r
            c = (((((((c8 * z + c7) * z + c6) * z + c5) * z + c4) * z + c3) * z + c2) * z
                 + c1) * z + c0
            # rotate by the quarter turns: selections and signs, so that LLVM vectorises
            half = 0.5 * quarter
            odd = half != math.floor(half)
            q = quarter - 4.0 * math.floor(0.25 * quarter)  # 0..3
            a = s if odd else c
            b = c if odd else s
            cos = -a if (q == 1.0 or q == 2.0) else a
            sin = -b if q >= 2.0 else b
            wr, wi = weights[0, j], weights[1, j]
            out[2 * j] = cos * wr - sin * wi
            out[2 * j + 1] = cos * wi + sin * wr


@njit(cache=True, nogil=True, error_model="numpy")
def chirp_real(y, first, chi, out):  # pragma: no cover - compiled
    """``out[i, j] = Re(y[i, first + j] chi_j)``: the chirp z-transform's last product.

    ``y`` ``(>= g, 2 L)``: the inverse FFT's complex values viewed as pairs of floats;
    ``chi`` ``(2, n)``: the output chirp's real and imaginary rows; ``out`` ``(g, n)``.
    :func:`vbictl.profiles.iso8608._chirp_real` in one pass over the strided view (numpy
    makes three passes and two temporaries: 15 against 6 us a realisation).
    """
    n = out.shape[1]
    for i in range(out.shape[0]):
        row = y[i, 2 * first:2 * (first + n)]
        o = out[i]
        for j in range(n):
            o[j] = row[2 * j] * chi[0, j] - row[2 * j + 1] * chi[1, j]


def dummy_args():
    """Arguments of :func:`phase_coefficients`'s one signature, the types ``_realisations``
    passes: C arrays of float64 and an ``int`` first harmonic."""
    return np.zeros((1, 1)), 0, np.zeros((2, 1)), np.zeros(17), np.zeros((1, 2))


def chirp_dummy_args():
    """Arguments of :func:`chirp_real`'s one signature."""
    return np.zeros((1, 2)), 0, np.zeros((2, 1)), np.zeros((1, 1))


def compile_spec(spec: dict | None = None) -> None:
    """Compile :func:`phase_coefficients`, :func:`chirp_real` and the seeded draws'
    :func:`~vbictl.profiles._seeded_numba.uniform_draws` (or load them from numba's cache)."""
    phase_coefficients(*dummy_args())
    chirp_real(*chirp_dummy_args())
    uniform_draws(*draws_dummy_args())


def common_specs() -> list[tuple[str, dict]]:
    """``(label, spec)`` for :func:`vbictl._jit.warmup`."""
    return [("ISO 8608 profiles: harmonic coefficients", SPEC)]
