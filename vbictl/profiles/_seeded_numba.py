"""numpy's seeded uniform draws for many seeds at once, as one compiled loop (optional: numba).

Private, and imported only where numba is installed; compiled with the synthesis's other
loops (:mod:`vbictl.profiles._iso8608_numba`), and used by
:func:`vbictl.profiles.iso8608._realisations` once they are. :func:`uniform_draws` gives,
bit for bit, ``np.random.default_rng(words).random(n)`` for each row of entropy words. numpy makes a
:class:`~numpy.random.SeedSequence` and a :class:`~numpy.random.PCG64` per seed, ~7.7 us (2.1
+ 4.7 us of Python-level set-up), and its ``random(out=row)`` of 2,070 doubles another ~6-7 us;
this loop repeats the same integer arithmetic without the objects, ~0.03 us a seed for the set-up
and ~1.1 ns a draw. Measured on 2 cores (x86-64), 1,000 seeds of 3 words and 2,070 draws each,
best of 7: 12.3 us a seed for numpy, 2.3 us here.

The algorithms, written from numpy's sources (``numpy/random/bit_generator.pyx``:
``SeedSequence``'s ``hashmix``, ``mix``, ``mix_entropy`` and ``generate_state``;
``numpy/random/_pcg64.pyx`` and ``src/pcg64/pcg64.c``, ``pcg64.h``: ``pcg64_set_seed``,
``pcg_setseq_128_srandom_r``, the LCG multiplier and the XSL-RR output; ``_common.pxd``:
``uint64_to_double``) and checked against numpy by ``tests/test_seeded_draws.py``:

* a ``uint32`` array is the assembled entropy as it is (no spawn key, no padding); its first
  four words are hashed into a pool of four (``hashmix(0)`` where there are fewer), every pool
  word is mixed with every other, and words beyond the fourth are mixed into each pool word;
* ``generate_state(4, np.uint64)`` hashes the pool cyclically into 8 ``uint32`` words, paired
  little-endian into 4 ``uint64`` ``v``; the 128-bit seed is ``v[0] << 64 | v[1]`` and the
  stream ``v[2] << 64 | v[3]``, whose increment is ``stream << 1 | 1``;
* seeding: ``state = inc``, ``state += seed``, one LCG step; each draw steps the LCG first,
  then outputs ``rotr64(hi ^ lo, hi >> 58)``; a double is ``(u >> 11) * 2**-53``.

The 128-bit LCG ``state * a + inc`` is an LLVM ``i128`` multiply-add (:func:`_lcg`, a numba
intrinsic: one ``mulx`` and two ``imul`` on x86-64); 64-bit halves with the high product formed
from 32-bit pieces took 2.2 against 1.1 ns a draw. The draws of one seed run as
:data:`LANES` interleaved streams, each stepped by ``a**LANES``, so that the multiplications'
latencies overlap (one stream: 1.7 ns a draw). It compiles in ~1.2 s (1.1 s of CPU), once per
installation, and loads from numba's cache in ~5 ms; until then callers use numpy, and
:func:`vbictl.profiles.iso8608._same_bits` checks it against numpy once a process.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

#: Interleaved streams of one seed's draws (1: 1.7, 2: 1.16, 4: 1.09, 6: 1.10, 8: 1.13 ns a
#: draw); the loop of :func:`uniform_draws` is written out for 4.
LANES = 4

_U64 = (1 << 64) - 1
_MULT = (2549297995355413924 << 64) + 4865540595714422341  # PCG_DEFAULT_MULTIPLIER_128


def _halves(x: int) -> tuple[np.uint64, np.uint64]:
    return np.uint64((x >> 64) & _U64), np.uint64(x & _U64)


# the LCG's multiplier, and a**LANES and 1 + a + ... + a**(LANES-1) (mod 2**128): LANES steps
# at once are state * a**LANES + inc * (1 + a + ... + a**(LANES-1))
_A_HI, _A_LO = _halves(_MULT)
_AL_HI, _AL_LO = _halves(pow(_MULT, LANES, 1 << 128))
_SL_HI, _SL_LO = _halves(sum(pow(_MULT, k, 1 << 128) for k in range(LANES)) % (1 << 128))

# SeedSequence's hash constants (numpy/random/bit_generator.pyx), as uint64 holding uint32 values
_INIT_A = np.uint64(0x43b0d7e5)
_MULT_A = np.uint64(0x931e8875)
_INIT_B = np.uint64(0x8b51f9dd)
_MULT_B = np.uint64(0x58f38ded)
_MIX_MULT_L = np.uint64(0xca01f9dd)
_MIX_MULT_R = np.uint64(0x4973f715)
_MASK32 = np.uint64(0xFFFFFFFF)
_ZERO = np.uint64(0)
_ONE = np.uint64(1)
_S11 = np.uint64(11)
_S16 = np.uint64(16)
_S32 = np.uint64(32)
_S58 = np.uint64(58)
_S63 = np.uint64(63)
_TWO_M53 = 2.0 ** -53


@intrinsic
def _lcg(typingctx, s_hi, s_lo, m_hi, m_lo, c_hi, c_lo):
    """``(s * m + c) mod 2**128`` of 128-bit numbers given as ``uint64`` (high, low) halves:
    LLVM's ``i128`` arithmetic, returned as a (high, low) tuple."""
    u64 = types.uint64
    sig = types.UniTuple(u64, 2)(u64, u64, u64, u64, u64, u64)

    def codegen(context, builder, signature, args):
        i128 = ir.IntType(128)
        shift = ir.Constant(i128, 64)

        def join(hi, lo):
            return builder.or_(builder.shl(builder.zext(hi, i128), shift),
                               builder.zext(lo, i128))

        s, m, c = join(args[0], args[1]), join(args[2], args[3]), join(args[4], args[5])
        r = builder.add(builder.mul(s, m), c)
        hi = builder.trunc(builder.lshr(r, shift), ir.IntType(64))
        lo = builder.trunc(r, ir.IntType(64))
        return context.make_tuple(builder, signature.return_type, [hi, lo])

    return sig, codegen


@njit(inline="always")
def _hashmix(value, hash_const):  # pragma: no cover - compiled
    """SeedSequence's ``hashmix``: the hashed ``value`` and the next ``hash_const``."""
    value = (value ^ hash_const) & _MASK32
    hash_const = (hash_const * _MULT_A) & _MASK32
    value = (value * hash_const) & _MASK32
    return value ^ (value >> _S16), hash_const


@njit(inline="always")
def _mix(x, y):  # pragma: no cover - compiled
    """SeedSequence's ``mix`` of two ``uint32`` values (held in ``uint64``)."""
    r = (_MIX_MULT_L * x - _MIX_MULT_R * y) & _MASK32
    return r ^ (r >> _S16)


@njit(inline="always")
def _double(s_hi, s_lo):  # pragma: no cover - compiled
    """The XSL-RR output of the LCG state ``(s_hi, s_lo)`` as numpy's double in [0, 1)."""
    x = s_hi ^ s_lo
    rot = s_hi >> _S58
    x = (x >> rot) | (x << ((_ZERO - rot) & _S63))
    return np.int64(x >> _S11) * _TWO_M53


@njit(cache=True, nogil=True)
def uniform_draws(words, out):  # pragma: no cover - compiled
    """``out[g] = np.random.default_rng(words[g]).random(out.shape[1])``.

    Parameters
    ----------
    words : ndarray of uint32, shape (G, W)
        Row ``g``: seed ``g``'s ``W >= 1`` entropy words.
    out : ndarray of float64, shape (>= G, n_draw)
        Receives each seed's first ``n_draw`` uniform draws in [0, 1); rows from ``G`` on are
        left as they are.
    """
    n = out.shape[1]
    pool = np.empty(4, np.uint64)
    v4 = np.empty(4, np.uint64)
    nw = words.shape[1]
    for g in range(words.shape[0]):
        # SeedSequence(words).pool: mix_entropy
        h = _INIT_A
        for i in range(4):
            v = np.uint64(words[g, i]) if i < nw else _ZERO
            pool[i], h = _hashmix(v, h)
        for i_src in range(4):
            for i_dst in range(4):
                if i_src != i_dst:
                    v, h = _hashmix(pool[i_src], h)
                    pool[i_dst] = _mix(pool[i_dst], v)
        for i_src in range(4, nw):
            for i_dst in range(4):
                v, h = _hashmix(np.uint64(words[g, i_src]), h)
                pool[i_dst] = _mix(pool[i_dst], v)
        # generate_state(4, np.uint64): 8 words, paired little-endian
        h = _INIT_B
        for i in range(8):
            d = pool[i & 3] ^ h
            h = (h * _MULT_B) & _MASK32
            d = (d * h) & _MASK32
            d ^= d >> _S16
            if i & 1:
                v4[i >> 1] |= d << _S32
            else:
                v4[i >> 1] = d
        # PCG64: pcg64_set_seed, pcg_setseq_128_srandom_r
        inc_hi = (v4[2] << _ONE) | (v4[3] >> _S63)
        inc_lo = (v4[3] << _ONE) | _ONE
        s_lo = inc_lo + v4[1]
        s_hi = inc_hi + v4[0] + (_ONE if s_lo < inc_lo else _ZERO)
        s_hi, s_lo = _lcg(s_hi, s_lo, _A_HI, _A_LO, inc_hi, inc_lo)
        # the draws: LANES (4) interleaved streams, each stepped by a**4
        row = out[g]
        j = 0
        if n >= 4:
            c_hi, c_lo = _lcg(inc_hi, inc_lo, _SL_HI, _SL_LO, _ZERO, _ZERO)
            h0, l0 = _lcg(s_hi, s_lo, _A_HI, _A_LO, inc_hi, inc_lo)
            h1, l1 = _lcg(h0, l0, _A_HI, _A_LO, inc_hi, inc_lo)
            h2, l2 = _lcg(h1, l1, _A_HI, _A_LO, inc_hi, inc_lo)
            h3, l3 = _lcg(h2, l2, _A_HI, _A_LO, inc_hi, inc_lo)
            row[0] = _double(h0, l0)
            row[1] = _double(h1, l1)
            row[2] = _double(h2, l2)
            row[3] = _double(h3, l3)
            j = 4
            while j + 4 <= n:
                h0, l0 = _lcg(h0, l0, _AL_HI, _AL_LO, c_hi, c_lo)
                h1, l1 = _lcg(h1, l1, _AL_HI, _AL_LO, c_hi, c_lo)
                h2, l2 = _lcg(h2, l2, _AL_HI, _AL_LO, c_hi, c_lo)
                h3, l3 = _lcg(h3, l3, _AL_HI, _AL_LO, c_hi, c_lo)
                row[j] = _double(h0, l0)
                row[j + 1] = _double(h1, l1)
                row[j + 2] = _double(h2, l2)
                row[j + 3] = _double(h3, l3)
                j += 4
            s_hi, s_lo = h3, l3
        while j < n:  # the last (or only) n % 4 draws, one step at a time
            s_hi, s_lo = _lcg(s_hi, s_lo, _A_HI, _A_LO, inc_hi, inc_lo)
            row[j] = _double(s_hi, s_lo)
            j += 1


def dummy_args():
    """Arguments of :func:`uniform_draws`'s one signature: C arrays of ``uint32`` words and
    ``float64`` draws."""
    return np.zeros((1, 1), np.uint32), np.zeros((1, 1))
