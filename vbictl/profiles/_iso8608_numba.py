"""The random-phase harmonics' coefficients as one compiled loop (optional: numba).

Private, and imported only where numba is installed: :func:`vbictl.profiles.iso8608.
_realisations` calls :func:`phase_coefficients` once it is compiled. numpy's
``scaled * np.exp(1j * phases)`` calls the C library's ``cos`` and ``sin`` one after
the other for each harmonic, ~45 ns, 90 us for a realisation's 2,063 harmonics (1 in
spacing, a 75 m road) -- as long as its inverse FFT. This loop makes the same two calls,
which LLVM joins into one ``sincos``, and writes each coefficient in place (~25 ns a
harmonic). The same C functions of the same phases, times the same amplitudes: the same
bits as numpy's (``tests/test_iso8608.py``) -- where that holds (:func:`same_bits`: glibc,
numba without SVML); elsewhere numpy keeps forming them.

It compiles in well under a second, once per installation (``vbictl warmup`` covers
it); until then numpy forms the coefficients and a background process compiles it
(:mod:`vbictl._jit`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: What :mod:`vbictl._jit` needs to compile :func:`phase_coefficients` in a child process.
SPEC = {"module": __name__, "kernel": "ISO 8608 phases"}


@njit(cache=True, nogil=True)
def phase_coefficients(phases, harmonics, scaled, coef):  # pragma: no cover - compiled
    """``coef[i, k] = scaled_j exp(i phases[i, k])`` for ``k = harmonics[j]``.

    ``phases`` ``(g, draws)``: each realisation's phases; ``harmonics`` and ``scaled``
    ``(h,)``: the harmonics that carry power and their amplitudes; ``coef`` ``(>= g,
    2 size)``: the complex coefficients viewed as pairs of floats (real, imaginary).
    """
    for i in range(phases.shape[0]):
        for j in range(harmonics.shape[0]):
            k = harmonics[j]
            phase = phases[i, k]
            coef[i, 2 * k] = scaled[j] * math.cos(phase)
            coef[i, 2 * k + 1] = scaled[j] * math.sin(phase)


def same_bits() -> bool:
    """Whether :func:`phase_coefficients` gives numpy's bits here: on glibc, whose ``cexp``
    of ``i phi`` (numpy's complex exp) is its own ``cos`` and ``sin`` of ``phi``, with a
    numba that does not vectorise the calls with Intel's SVML (other roundings). Elsewhere
    numpy forms the coefficients: a seeded profile must not depend on the path."""
    import platform

    from numba.core import config

    return platform.libc_ver()[0] == "glibc" and not getattr(config, "USING_SVML", False)


def dummy_args():
    """Arguments of :func:`phase_coefficients`'s one signature, the types ``_realisations``
    passes: C arrays of float64 and ``int64`` harmonic numbers."""
    return np.zeros((1, 1)), np.zeros(1, dtype=np.int64), np.zeros(1), np.zeros((1, 2))


def compile_spec(spec: dict | None = None) -> None:
    """Compile :func:`phase_coefficients` (or load it from numba's cache)."""
    phase_coefficients(*dummy_args())


def common_specs() -> list[tuple[str, dict]]:
    """``(label, spec)`` for :func:`vbictl._jit.warmup`."""
    return [("ISO 8608 profiles: harmonic coefficients", SPEC)]
