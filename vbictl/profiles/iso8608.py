"""ISO 8608 road classes, random profiles, spectrum fits and IRI-scaled libraries.

ISO 8608:2016 ("Mechanical vibration -- Road surface profiles -- Reporting of
measured data") models the one-sided displacement PSD of a road as

    Gd(n) = Gd(n0) * (n / n0) ** (-w),     n0 = 0.1 cycles/m,

with waviness ``w = 2`` for its classification, and classes A (very good) to H
by ``Gd(n0)``: class A has geometric mean 16e-6 m^3, each further class is 4
times rougher, and the class limits are a factor 2 either side of the mean.
A has no lower and H no upper limit in the standard.

For the Gaussian profiles of the model with ``w = 2`` (white slope spectrum)
the IRI follows from the golden car's transfer function alone:
``IRI = 0.5431 * sqrt(Gd(n0) / 1e-6)`` m/km (mean absolute suspension rate
of a Gaussian process, ``sqrt(2/pi)`` times its RMS; checked in the tests).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import fft

from .. import _validation as check
from .profile import Profile, _grid_size, _row_block
from .spectral import ProfileSpectrum, octave_bands, profile_psd

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike

__all__ = [
    "ISO8608_BAND",
    "ISO8608_N0",
    "ISO8608Fit",
    "fit_iso8608",
    "iso8608_class",
    "iso8608_classes",
    "iso8608_gd0",
    "iso8608_profile",
    "iso8608_psd",
    "profile_library",
    "scale_to_iri",
]

#: Reference spatial frequency of ISO 8608 (cycles/m).
ISO8608_N0 = 0.1
#: Spatial-frequency range of ISO 8608's class spectra (cycles/m): wavelengths 90 m to 0.35 m.
ISO8608_BAND = (0.011, 2.83)

_CLASSES = "ABCDEFGH"
_WHICH = ("lower", "mean", "upper")


def _class_index(road_class) -> int:
    if (not isinstance(road_class, str) or len(road_class) != 1
            or road_class.upper() not in _CLASSES):
        raise ValueError(f"road_class must be one of A, B, C, D, E, F, G, H; got {road_class!r}")
    return _CLASSES.index(road_class.upper())


def iso8608_gd0(road_class: str, which: str = "mean") -> float:
    """``Gd(n0)`` (m^3) of an ISO 8608 road class.

    ISO 8608:2016 Table 1 (in 1e-6 m^3): A < 32 (mean 16), B 32-128 (64),
    C 128-512 (256), D 512-2048 (1024), E 2048-8192 (4096), F 8192-32768
    (16384), G 32768-131072 (65536), H > 131072 (262144). The mean is the
    geometric mean of the limits.

    Conventions differ between tools; say which one you mean. vbictl's default,
    ``which="mean"``, is the standard's class value. Several generators take the
    **upper** limit as "the" class value (e.g. the ``roadprofile`` package on
    PyPI: A = 32e-6 ... F = 32768e-6 m^3; also Agostinacchio et al. 2014's
    MATLAB generator): use ``which="upper"`` to match them, which makes a class's
    profile twice the PSD (sqrt(2) the amplitude) of vbictl's default.

    Parameters
    ----------
    road_class : str
        ``"A"`` ... ``"H"`` (case-insensitive).
    which : {"mean", "lower", "upper"}
        Which value of the class. A has no lower limit and H no upper limit
        (``ValueError``).

    Examples
    --------
    >>> iso8608_gd0("C")
    0.000256
    >>> iso8608_gd0("C", "upper"), iso8608_gd0("C", "lower")
    (0.000512, 0.000128)
    """
    k = _class_index(road_class)
    check.choice("which", which, _WHICH)
    if (k == 0 and which == "lower") or (k == 7 and which == "upper"):
        raise ValueError(f"ISO 8608 class {road_class.upper()} has no {which} limit")
    mean = 16e-6 * 4.0**k
    return round({"lower": mean / 2, "mean": mean, "upper": mean * 2}[which], 12)


def iso8608_classes():
    """The ISO 8608 class table as a DataFrame (index class A-H; m^3).

    Columns ``lower``, ``mean``, ``upper`` (NaN for A's lower and H's upper
    limit, which the standard leaves open); see :func:`iso8608_gd0`.

    Examples
    --------
    >>> t = iso8608_classes()
    >>> [round(v * 1e6) for v in t.loc["D"]]
    [512, 1024, 2048]
    """
    import pandas as pd

    rows = {}
    for c in _CLASSES:
        rows[c] = [np.nan if (c == "A" and w == "lower") or (c == "H" and w == "upper")
                   else iso8608_gd0(c, w) for w in _WHICH]
    frame = pd.DataFrame.from_dict(rows, orient="index", columns=list(_WHICH))
    frame.index.name = "class"
    return frame


def iso8608_class(gd0: float) -> str:
    """The ISO 8608 class whose limits hold ``Gd(n0)``; limits belong to the rougher class.

    Parameters
    ----------
    gd0 : float
        ``Gd(n0)`` (m^3), > 0.

    Returns
    -------
    str
        ``"A"`` ... ``"H"``.

    Examples
    --------
    >>> iso8608_class(300e-6), iso8608_class(600e-6), iso8608_class(1e-6)
    ('C', 'D', 'A')
    """
    gd0 = check.positive("gd0", gd0)
    upper = 32e-6 * 4.0 ** np.arange(7)
    return _CLASSES[int(np.searchsorted(upper, gd0 * (1 + 1e-12), side="right"))]


def iso8608_psd(n: ArrayLike, gd0: float, waviness: float = 2.0, n0: float = ISO8608_N0):
    """The ISO 8608 displacement PSD ``Gd(n) = Gd(n0) (n / n0)^(-w)`` (m^3).

    Parameters
    ----------
    n : array_like
        Spatial frequencies (cycles/m), > 0.
    gd0 : float
        ``Gd(n0)`` (m^3), > 0.
    waviness : float
        ``w``.
    n0 : float
        Reference spatial frequency (cycles/m), > 0.

    Examples
    --------
    >>> float(iso8608_psd(0.2, 256e-6))
    6.4e-05
    """
    n = np.asarray(n, dtype=float)
    if np.any(~(n > 0)):
        raise ValueError("n must be > 0 cycles/m")
    gd0 = check.positive("gd0", gd0)
    waviness = check.real("waviness", waviness)
    n0 = check.positive("n0", n0)
    return gd0 * (n / n0) ** (-waviness)


def _power_between(a, b, gd0, w, n0):
    """Exact integral of the ISO PSD from ``a`` to ``b`` (arrays, 0 < a <= b)."""
    if abs(w - 1.0) < 1e-12:
        return gd0 * n0 * np.log(b / a)
    return gd0 * n0**w * (b ** (1 - w) - a ** (1 - w)) / (1 - w)


#: Bytes of spectral coefficients synthesised by one FFT call (a block of realisations):
#: small enough that a block's coefficients, spectra and samples stay in the cache from
#: one pass to the next; it also bounds :func:`_realisations`' memory whatever the number
#: of realisations. Measured over roads of 40 m to 2 km (2026-12-25): 384 KB to 1 MB
#: equally fast, 4 MB 1.3-1.8x slower (a 75 m road at 1 in: 139 against 84 us), 32 MB
#: slower still; below 256 KB a block is one road and the calls' overhead shows.
SYNTHESIS_BYTES = 512 << 10


@functools.lru_cache(maxsize=64)
def _amplitudes(n_samples, dx, gd, waviness, band, n0):
    """``(m, amplitudes)`` of the harmonic superposition: the FFT length and the real
    coefficient ``sqrt(2 P_k)`` of each harmonic (the Nyquist one ``sqrt(P_k)``), the same
    for every realisation of one spectrum and grid."""
    lo, hi = band
    m = fft.next_fast_len(max(n_samples, int(np.ceil(8.0 / (lo * dx)))), real=True)
    m += m % 2  # even M: harmonic k = M/2 sits at Nyquist and is handled below
    dn = 1.0 / (m * dx)
    k = np.arange(m // 2 + 1)
    edge_lo = np.clip((k - 0.5) * dn, lo, hi)
    edge_hi = np.clip((k + 0.5) * dn, lo, hi)
    power = np.zeros(k.size)
    inside = edge_hi > edge_lo
    power[inside] = _power_between(edge_lo[inside], edge_hi[inside], gd, waviness, n0)
    amplitude = np.sqrt(2 * power)
    amplitude[-1] = np.sqrt(power[-1])
    amplitude.flags.writeable = False  # shared by every caller of the cache
    return m, amplitude


@functools.lru_cache(maxsize=16)
def _chirp_plan(m, n_samples, k_lo, k_hi):
    """What :func:`_realisations` needs to sum harmonics ``k_lo..k_hi`` of an ``m``-point
    grid at samples ``0..n_samples-1`` as a convolution (Bluestein's chirp z-transform), or
    None where one inverse real FFT of ``m`` points is cheaper.

    ``y_j = sum_k d_k W^(jk)`` with ``W = exp(2 pi i / m)`` and ``jk = (j^2 + k^2 -
    (j - k)^2) / 2`` is ``chi_j sum_k (d_k chi_k) conj(chi_(j-k))``, ``chi_t = exp(i pi t^2 /
    m)``: a convolution of the ``S = k_hi - k_lo + 1`` harmonics with ``n_samples + S - 1``
    chirp values, two complex FFTs of ``L >= n_samples + S - 1`` points. A short road's
    grid is long (``m dx >= 8 / n_min``: 28,800 points for a 75 m road at 1 in, 2,959
    samples) and only one harmonic in seven carries power, so ``L`` (5,120 there) is a
    fraction of ``m``: two 5,120-point complex FFTs took 49 us against 112 us for the
    28,800-point real one. ``t^2`` is reduced modulo ``2 m`` in integers first, so each
    chirp value is accurate to its last bit whatever ``t``.

    Returns ``(L, chi_k (S,), kernel (L,): the FFT of the chirp column, chi_j
    (n_samples,))``, read-only, or None.
    """
    size = k_hi - k_lo + 1
    length = fft.next_fast_len(n_samples + size - 1, real=True)  # 2^a 3^b 5^c points
    # two complex FFTs of L points and the products against one real FFT of m points:
    # measured a realisation (phases included) at rho = 4 L log L / (m log m), 13 %
    # faster at rho = 0.59, even at 0.84, 20 % slower at 0.97; taken below rho = 0.73
    if 5.5 * length * np.log2(length) >= m * np.log2(m):
        return None

    def chirp(t):
        t = np.asarray(t, dtype=np.int64)
        return np.exp(1j * np.pi * ((t * t) % (2 * m)) / m)

    column = np.zeros(length, dtype=complex)
    column[:n_samples + size - 1] = np.conj(chirp(np.arange(n_samples + size - 1)
                                                  - (size - 1) - k_lo))
    plan = (length, chirp(np.arange(k_lo, k_hi + 1)), fft.fft(column), chirp(np.arange(
        n_samples)))
    for a in plan[1:]:
        a.flags.writeable = False  # shared by every caller of the cache
    return plan


#: Taylor coefficients of ``sin(pi r / 2)`` (8, odd powers of ``r``) and ``cos(pi r / 2)``
#: (9, even powers) for ``|r| <= 1/2``, a quarter turn's half either side of a multiple of
#: ``pi / 2``; the first terms left out, ``x^17 / 17!`` and ``x^18 / 18!`` at ``x = pi /
#: 4``, are 5e-17 and 2e-18 (Abramowitz & Stegun 4.3.65-66).
_QUARTER_TURN_TAYLOR = np.array(
    [(-1) ** k * (np.pi / 2) ** (2 * k + 1) / math.factorial(2 * k + 1) for k in range(8)]
    + [(-1) ** k * (np.pi / 2) ** (2 * k) / math.factorial(2 * k) for k in range(9)])
_QUARTER_TURN_TAYLOR.flags.writeable = False


def _unit_turns(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``cos(2 pi u)`` and ``sin(2 pi u)`` of turns ``u`` in [0, 1), to 4e-16.

    The nearest quarter turn ``q`` is taken off exactly (``r = 4 u - q``, ``|r| <= 1/2``),
    the Taylor series of :data:`_QUARTER_TURN_TAYLOR` give ``cos`` and ``sin`` of ``pi r /
    2``, and ``q`` rotates them. Only IEEE products, sums, floors and selections, in an
    order that :func:`vbictl.profiles._iso8608_numba.phase_coefficients` repeats: both
    give the same bits on every platform, which the C library's ``cos`` and ``sin`` do not
    promise.
    """
    t = u * 4.0
    quarter = np.floor(t + 0.5)
    r = t
    r -= quarter
    z = r * r
    coef = _QUARTER_TURN_TAYLOR
    s = coef[7] * z
    for k in range(6, 0, -1):
        s += coef[k]
        s *= z
    s += coef[0]
    s *= r
    c = coef[16] * z
    for k in range(15, 8, -1):
        c += coef[k]
        c *= z
    c += coef[8]
    q = quarter.astype(np.intp)
    q &= 3
    minus_s, minus_c = -s, -c
    return np.choose(q, (c, minus_s, minus_c, s)), np.choose(q, (s, c, minus_s, minus_c))


def _weighted(u: np.ndarray, weights: np.ndarray, out: np.ndarray) -> None:
    """``out = weights exp(2 pi i u)``, ``weights`` ``(2, n)`` rows (real, imaginary) and
    ``out`` complex, as the compiled loop computes it."""
    cos, sin = _unit_turns(u)
    wr, wi = weights
    out.real = cos * wr - sin * wi
    out.imag = cos * wi + sin * wr


def _chirp_real(y, first, chi, out) -> None:
    """``out[i, j] = Re(y[i, first + j] chi_j)``, ``y`` complex values viewed as pairs of
    floats and ``chi`` ``(2, n)`` rows (real, imaginary), as the compiled pass computes it."""
    z = y.view(complex)[:, first:first + out.shape[1]]
    out[:] = z.real * chi[0] - z.imag * chi[1]


def _realisations(n_samples, dx, gd, waviness, band, n0, rngs, *,
                  draw_all=True) -> np.ndarray:
    """Elevations ``(len(rngs), n_samples)`` of random-phase realisations, one per generator.

    Each generator draws its phases as :func:`iso8608_profile` does for one profile, so a
    row equals the profile of that seed. ``rngs`` may also be a ``(G, W)`` ``uint32`` array,
    each row the entropy words of ``np.random.default_rng(row)``, a generator of this
    call's own (as with ``draw_all=False``): the compiled loop then draws those generators'
    numbers itself, numpy's bits at ~1 ns a draw, without the generators (numpy's
    ``default_rng`` and ``random`` took ~13 us a realisation).

    Only the harmonics inside the band carry power (at 1 in spacing about one in seven):
    their phase factors alone are computed (:func:`_unit_turns`), and with
    ``draw_all=False`` (generators that are not used afterwards) only the phases up to the
    last of them are drawn -- the first values of a longer draw. The sums run as batched FFT
    calls of at most :data:`SYNTHESIS_BYTES` of coefficients, in one buffer that is zero
    outside the band once and overwritten inside it for each block: the chirp z-transform of
    :func:`_chirp_plan` where it is cheaper (short roads), else one inverse real FFT of the
    whole grid.
    """
    m, amplitude = _amplitudes(n_samples, dx, gd, waviness, band, n0)
    size = amplitude.size
    used = np.flatnonzero(amplitude)
    words = rngs if isinstance(rngs, np.ndarray) else None
    if words is not None:
        if words.dtype != np.uint32 or words.ndim != 2:
            raise TypeError(f"seed words must be a 2-D uint32 array, got {words.dtype} "
                            f"{words.shape}")
        draw_all = False
    # the Nyquist harmonic's sign needs the last phase when it carries power
    draw = size if draw_all or amplitude[-1] != 0 else (int(used[-1]) + 1 if used.size else 0)
    inner = used[used < size - 1]
    first = int(inner[0]) if inner.size else 0
    if inner.size and inner[-1] - first + 1 != inner.size:
        raise AssertionError("the harmonics inside a band are consecutive")
    # The Nyquist harmonic cos(pi j + phi) = cos(phi) (-1)^j: its power P as a real
    # coefficient +-sqrt(P), of variance P, as the band integral needs
    nyquist = amplitude[-1]
    plan = _chirp_plan(m, n_samples, first, int(inner[-1])) if inner.size else None
    weights = np.zeros((2, inner.size))
    if plan is None:
        # the inverse FFT's 1/m (and the real part's 1/2) undone in the amplitudes
        weights[0], columns = amplitude[inner] * (m / 2), size
    else:
        # the chirp z-transform's first product, chi_k, taken into the weights
        length, chi_k, kernel, chi_j = plan
        weighted = amplitude[inner] * chi_k
        weights[0], weights[1] = weighted.real, weighted.imag
        chi_rows = np.stack([chi_j.real, chi_j.imag])
        columns = first + length
    out = np.empty((len(rngs), n_samples))
    block = max(1, min(len(rngs), SYNTHESIS_BYTES // (16 * columns)))
    coef = np.zeros((block, columns), dtype=complex)
    turns = np.empty((block, draw))
    compiled = _compiled_synthesis()
    for b0 in range(0, len(rngs), block):
        group = rngs[b0:b0 + block]
        g = len(group)
        # rng.uniform(0, 2 pi) is 0 + 2 pi u of the same doubles u: the phases in turns
        if words is not None and compiled is not None:
            compiled.uniform_draws(group, turns)
        else:
            for row, rng in zip(turns, group):
                (np.random.default_rng(rng) if words is not None else rng).random(out=row)
        if compiled is not None:  # the same bits, ~10x faster
            compiled.phase_coefficients(turns[:g], first, weights, _QUARTER_TURN_TAYLOR,
                                        coef.view(float))
        elif inner.size:
            _weighted(turns[:g, first:first + inner.size], weights,
                      coef[:g, first:first + inner.size])
        # 2 pi u < pi exactly where u < 1/2 (2 pi and pi are one power of 2 apart)
        sign = np.where(turns[:g, -1] < 0.5, nyquist, -nyquist) if nyquist != 0 else None
        if plan is None:
            if sign is not None:
                coef[:g, -1] = sign * m  # the inverse FFT's 1/m undone
            out[b0:b0 + g] = fft.irfft(coef[:g], n=m, axis=-1)[:, :n_samples]
            continue
        spectrum = fft.fft(coef[:g, first:], axis=-1)  # harmonic first + p in column p
        spectrum *= kernel
        y = fft.ifft(spectrum, axis=-1, overwrite_x=True)
        # Re(y chi_j), compiled: the same bits in one pass
        (_chirp_real if compiled is None else compiled.chirp_real)(
            y.view(float), chi_k.size - 1, chi_rows, out[b0:b0 + g])
        if sign is not None:
            out[b0:b0 + g] += sign[:, None] * (1.0 - 2.0 * (np.arange(n_samples) % 2))
    return out


#: Whether the compiled loops were found equal to numpy's in this process (None: not
#: checked yet).
_COMPILED_SAME_BITS = None


def _compiled_synthesis():
    """:mod:`vbictl.profiles._iso8608_numba` once its loops are compiled (else they start
    compiling in the background), or None: numpy forms the coefficients and the chirp's
    last product.

    Only where they give numpy's bits (:func:`_weighted`'s and :func:`_chirp_real`'s, and
    numpy's generators' draws), checked once a process on turns at and between the
    quarter-turn boundaries (a compiler that fused multiply-adds would round otherwise), so
    that a seeded profile never depends on whether the loops were compiled."""
    global _COMPILED_SAME_BITS
    from .._backend import numba_available

    if not numba_available() or _COMPILED_SAME_BITS is False:
        return None
    from .. import _jit
    from . import _iso8608_numba as kernels

    if not all([_jit.ready_or_background(kernels.phase_coefficients, kernels.dummy_args(),
                                         kernels.SPEC),
                _jit.ready_or_background(kernels.chirp_real, kernels.chirp_dummy_args(),
                                         kernels.SPEC),
                _jit.ready_or_background(kernels.uniform_draws, kernels.draws_dummy_args(),
                                         kernels.SPEC)]):
        return None
    if _COMPILED_SAME_BITS is None:
        _COMPILED_SAME_BITS = _same_bits(kernels)
    return kernels if _COMPILED_SAME_BITS else None


def _same_bits(compiled) -> bool:
    """Whether the loops of ``compiled`` (a module like
    :mod:`~vbictl.profiles._iso8608_numba`) give numpy's bits."""
    edges = np.arange(9) / 8.0
    u = np.concatenate([edges[:-1], np.nextafter(edges[1:], 0.0), np.nextafter(edges[:-1], 1.0),
                        np.random.default_rng(8608).random(229)])[None, :]
    rng = np.random.default_rng(1)
    weights = rng.normal(size=(2, u.shape[1]))
    fast = np.zeros((1, u.shape[1]), dtype=complex)
    slow = fast.copy()
    compiled.phase_coefficients(u, 0, weights, _QUARTER_TURN_TAYLOR, fast.view(float))
    _weighted(u, weights, slow)
    y = rng.normal(size=(3, 40)) + 1j * rng.normal(size=(3, 40))
    chi = rng.normal(size=(2, 30))
    product, numpy_product = np.empty((3, 30)), np.empty((3, 30))
    compiled.chirp_real(y.view(float), 7, chi, product)
    _chirp_real(y.view(float), 7, chi, numpy_product)
    # the seeded draws: numpy's generators' own numbers (SeedSequence, PCG64, random())
    words = np.array([[0, 0, 0], [2**32 - 1, 1, 2000], [12345, 2**31, 7]], dtype=np.uint32)
    draws = np.empty((3, 41))
    compiled.uniform_draws(words, draws)
    numpy_draws = np.array([np.random.default_rng(w).random(41) for w in words])
    return (fast.tobytes() == slow.tobytes() and product.tobytes() == numpy_product.tobytes()
            and draws.tobytes() == numpy_draws.tobytes())


def _resolve_gd0(road_class, gd0, which) -> float:
    if (road_class is None) == (gd0 is None):
        raise ValueError("give exactly one of road_class and gd0")
    if gd0 is not None:
        return check.positive("gd0", gd0)
    return iso8608_gd0(road_class, which)


def _check_band(band, nyquist=None, name="band") -> tuple[float, float]:
    try:
        lo, hi = band
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a pair (n_min, n_max) in cycles/m, got {band!r}") from None
    lo, hi = check.positive(f"{name}[0]", lo), check.positive(f"{name}[1]", hi)
    if not lo < hi:
        raise ValueError(f"{name} must have n_min < n_max, got {band!r}")
    if nyquist is not None and hi > nyquist * (1 + 1e-12):
        raise ValueError(f"{name}[1] = {hi:g} cycles/m exceeds the Nyquist frequency "
                         f"1/(2 dx) = {nyquist:g} cycles/m; use a smaller dx or a lower n_max")
    return lo, hi


def iso8608_profile(length: float, dx: float, *, road_class: str | None = None,
                    gd0: float | None = None, waviness: float = 2.0,
                    band: tuple[float, float] | None = None,
                    seed: int | np.random.Generator | None = None, which: str = "mean",
                    start: float = 0.0, name: str | None = None, n0: float = ISO8608_N0) -> Profile:
    """A random ISO 8608 profile by random-phase harmonic superposition.

    ``z(x) = sum_k a_k cos(2 pi n_k x + phi_k)`` with harmonics ``n_k = k dn``
    on a fine grid (``dn <= n_min / 8``), amplitudes ``a_k = sqrt(2 P_k)``
    where ``P_k`` is the exact integral of ``Gd(n)`` over harmonic ``k``'s share
    of ``band`` (so the variance is exactly ``integral Gd dn`` over the band), and
    phases uniform on ``[0, 2 pi)``. The sum is evaluated by one inverse real FFT
    (``O(M log M)``, no loop over harmonics) -- or, for a road much shorter than the
    grid's period, by a chirp z-transform of the samples needed only (the same sum to
    rounding); the profile is the first part of one period ``M dx >= length``.

    Parameters
    ----------
    length : float
        Profile length (m), > 0; the last sample is at or before ``start + length``.
    dx : float
        Spacing (m), > 0.
    road_class : str, optional
        ISO class ``"A"``-``"H"``, with ``which`` (see :func:`iso8608_gd0`).
    gd0 : float, optional
        ``Gd(n0)`` (m^3) instead of a class.
    waviness : float
        ``w``, the PSD's log-log slope is ``-w`` (real, typically 1.5 to 3.5).
    band : (float, float), optional
        ``(n_min, n_max)`` (cycles/m), ``n_max`` at most Nyquist ``1/(2 dx)``.
        Default :data:`ISO8608_BAND` ``(0.011, 2.83)`` with ``n_max`` lowered to
        Nyquist when ``dx > 0.177`` m.
    seed : int, numpy.random.Generator or None
        Source of the phases; equal seeds give equal profiles, sample for sample, on
        every platform and with or without numba (the phase factors are IEEE
        arithmetic of our own, not the C library's ``cos`` and ``sin``).
    which : {"mean", "lower", "upper"}
        Class value used with ``road_class``.
    start : float
        Station of the first sample (m).
    name : str, optional
        Profile name (default e.g. ``"ISO 8608 Gd(n0)=2.56e-04 w=2"``).
    n0 : float
        Reference spatial frequency (cycles/m).

    Returns
    -------
    Profile
        Metadata holds ``gd0``, ``waviness``, ``band`` and ``n0``.

    Examples
    --------
    >>> p = iso8608_profile(1000.0, 0.25, road_class="C", seed=42)
    >>> len(p), p.dx
    (4001, 0.25)
    >>> q = iso8608_profile(1000.0, 0.25, road_class="C", seed=42)
    >>> bool((p.elevation == q.elevation).all())
    True
    """
    return _iso8608_profiles(length, dx, [seed], [name], road_class=road_class, gd0=gd0,
                             waviness=waviness, band=band, which=which, start=start, n0=n0)[0]


def _iso8608_profiles(length, dx, seeds, names, *, road_class=None, gd0=None,
                      waviness=2.0, band=None, which="mean", start=0.0,
                      n0=ISO8608_N0, draw_all=True) -> list[Profile]:
    """:func:`iso8608_profile` for each of ``seeds`` (with its ``names``), the
    realisations synthesised together (:func:`_realisations`, which says what
    ``draw_all`` leaves out): equal to the profiles made one by one, sample for sample.
    ``seeds`` may be a ``(G, W)`` ``uint32`` array of entropy words, a row a seed
    (``default_rng(row)``, drawn as with ``draw_all=False``)."""
    length = check.positive("length", length)
    dx = check.positive("dx", dx)
    waviness = check.positive("waviness", waviness)  # w <= 0 is no road spectrum
    n0 = check.positive("n0", n0)
    gd = _resolve_gd0(road_class, gd0, which)
    nyquist = 0.5 / dx
    if band is None:
        if nyquist <= ISO8608_BAND[0]:
            raise ValueError(f"dx = {dx:g} m samples no part of the ISO 8608 band "
                             f"({ISO8608_BAND[0]:g}-{ISO8608_BAND[1]:g} cycles/m): its Nyquist "
                             f"frequency 1/(2 dx) = {nyquist:.3g} cycles/m; dx must be below "
                             f"{0.5 / ISO8608_BAND[0]:.3g} m")
        band = (ISO8608_BAND[0], min(ISO8608_BAND[1], nyquist))
    lo, hi = _check_band(band, nyquist)
    # seed words (a uint32 array, a row each) go as they are: _realisations draws for them
    rngs = (seeds if isinstance(seeds, np.ndarray)
            else [check.generator("seed", seed) for seed in seeds])
    _grid_size(length, dx, "dx")  # refuses a unit mistake (1e11 samples) before allocating
    n_samples = int(np.floor(length / dx + 1e-9)) + 1
    if n_samples < 2:
        raise ValueError(f"length must be at least dx = {dx:g} m, got {length:g}")
    rows = _realisations(n_samples, dx, gd, waviness, (lo, hi), n0, rngs, draw_all=draw_all)
    default = f"ISO 8608 Gd(n0)={gd:.3g} w={waviness:g}"
    start = check.real("start", start)
    # the rows of one synthesis, finite by construction (the profiles share its storage)
    return [Profile._trusted(z, dx, start, default if name is None else name,
                             {"gd0": gd, "waviness": waviness, "band": (lo, hi), "n0": n0,
                              "road_class": road_class}, rows=(rows, i))
            for i, (z, name) in enumerate(zip(rows, names, strict=True))]


#: The waviness range of a spectrum taken as ISO 8608-like (:attr:`ISO8608Fit.iso_like`).
ISO_LIKE_WAVINESS = (1.0, 4.0)


@dataclass
class ISO8608Fit:
    """Result of :func:`fit_iso8608`.

    Attributes
    ----------
    gd0 : float
        Fitted ``Gd(n0)`` (m^3).
    waviness : float
        ``w`` (the only slope, or the slope below ``n_break``).
    waviness2 : float or None
        Slope above ``n_break`` for a two-slope fit.
    n_break : float or None
        Break frequency (cycles/m) of a two-slope fit.
    road_class : str
        ISO class holding ``gd0`` (strictly meaningful for ``w`` near 2).
    iso_like : bool
        Whether the spectrum looks like an ISO 8608 road: a waviness in
        :data:`ISO_LIKE_WAVINESS` (ISO 8608's 2, and the 1.5-3.5 of measured roads,
        Kropac & Mucka 2009, widened to 1-4) and a ``Gd(n0)`` no smoother than ten
        times below class A's mean. White noise (w near 0) or a constant road fit
        a line too; their "class" means nothing.
    band : (float, float)
        Frequency range of the fit (cycles/m).
    spectrum : ProfileSpectrum
        The band-averaged spectrum that was fitted (all bands).
    n0 : float
        Reference frequency.
    """

    gd0: float
    waviness: float
    road_class: str
    band: tuple
    spectrum: ProfileSpectrum
    waviness2: float | None = None
    n_break: float | None = None
    n0: float = ISO8608_N0

    @property
    def iso_like(self) -> bool:
        lo, hi = ISO_LIKE_WAVINESS
        return bool(lo <= self.waviness <= hi and self.gd0 >= 0.1 * iso8608_gd0("A"))

    def psd(self, n: ArrayLike):
        """The fitted PSD (m^3) at ``n`` (cycles/m)."""
        n = np.asarray(n, dtype=float)
        if self.n_break is None:
            return iso8608_psd(n, self.gd0, self.waviness, self.n0)
        u, ub = np.log(n / self.n0), np.log(self.n_break / self.n0)
        w_at_n0 = self.waviness if ub >= 0 else self.waviness2
        # Line through (n0, gd0) on the segment containing n0, continuous at n_break.
        g_b = np.log(self.gd0) - w_at_n0 * ub
        log = np.where(u < ub, g_b - self.waviness * (u - ub), g_b - self.waviness2 * (u - ub))
        return np.exp(log)

    def plot(self, **kwargs):
        """The fitted spectrum and line over the ISO class bands."""
        from .. import plotting

        return plotting.spectrum_plot(self.spectrum, fit=self, **kwargs)


def _line_fit(u, y):
    a = np.vstack([u, np.ones_like(u)]).T
    coef, res, *_ = np.linalg.lstsq(a, y, rcond=None)
    sse = float(res[0]) if res.size else float(np.sum((a @ coef - y) ** 2))
    return coef, sse


def fit_iso8608(profile: Profile, *, band: tuple[float, float] | None = None,
                two_slopes: bool = False, fraction: float = 1.0 / 3.0,
                segment_length: float | None = None, n0: float = ISO8608_N0) -> ISO8608Fit:
    """Fit ``Gd(n0)`` and waviness to a profile's spectrum (ISO 8608 Annex C style).

    The Welch elevation PSD (:func:`~vbictl.profiles.spectral.profile_psd`) is
    averaged in ``fraction``-octave bands (equal weight per band, as ISO 8608's
    octave-band reporting), and ``log Gd`` is fitted by least squares as a
    straight line in ``log n`` over ``band`` -- or, with ``two_slopes``, as two
    lines meeting at a break frequency chosen (among band centres) to minimise
    the squared error.

    Parameters
    ----------
    profile : Profile
        Elevation in m.
    band : (float, float), optional
        Fit range (cycles/m). Default: from ``max(0.011, 4 / segment_length)``
        (Welch bins below about 4 per segment are biased by detrending) to
        ``min(2.83, Nyquist / 2)``.
    two_slopes : bool
        Fit ``w`` below and ``waviness2`` above a break frequency.
    fraction : float
        Band width in octaves used to average the spectrum.
    segment_length : float, optional
        Welch segment length (m); default a quarter of the profile.
    n0 : float
        Reference frequency (cycles/m).

    Returns
    -------
    ISO8608Fit

    Examples
    --------
    >>> p = iso8608_profile(4000.0, 0.1, gd0=256e-6, waviness=2.0, seed=3)
    >>> f = fit_iso8608(p)
    >>> f.road_class, round(f.waviness, 1)
    ('C', 2.0)
    """
    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a vbictl Profile, got {type(profile).__name__}")
    n0 = check.positive("n0", n0)
    spectrum = profile_psd(profile, segment_length=segment_length)
    seg = spectrum.metadata["segment_length"]
    nyquist = 0.5 / profile.dx
    if band is None:
        band = (max(ISO8608_BAND[0], 4.0 / seg), min(ISO8608_BAND[1], nyquist / 2))
    lo, hi = _check_band(band, nyquist)
    smooth = octave_bands(spectrum, fraction=fraction, n_ref=n0)
    use = (smooth.n >= lo) & (smooth.n <= hi) & (smooth.psd > 0)
    need = 5 if two_slopes else 3
    if use.sum() < need:
        raise ValueError(f"band {band!r} holds {int(use.sum())} spectrum bands; at least {need} "
                         f"are needed (widen band, lengthen segment_length or the profile)")
    u, y = np.log(smooth.n[use] / n0), np.log(smooth.psd[use])
    (slope, icpt), _ = _line_fit(u, y)
    result = {"gd0": float(np.exp(icpt)), "waviness": float(-slope)}
    if two_slopes:
        best = None
        for ub in u[2:-2]:
            hinge = np.minimum(u - ub, 0.0), np.maximum(u - ub, 0.0)
            a = np.vstack([hinge[0], hinge[1], np.ones_like(u)]).T
            coef, *_ = np.linalg.lstsq(a, y, rcond=None)
            sse = float(np.sum((a @ coef - y) ** 2))
            if best is None or sse < best[0]:
                best = (sse, ub, coef)
        _, ub, (s1, s2, g_b) = best
        at_n0 = g_b + (s1 if ub >= 0 else s2) * (0.0 - ub)
        result = {"gd0": float(np.exp(at_n0)), "waviness": float(-s1), "waviness2": float(-s2),
                      "n_break": float(n0 * np.exp(ub))}
    return ISO8608Fit(road_class=iso8608_class(result["gd0"]), band=(lo, hi), spectrum=smooth,
                      n0=n0, **result)


def _scaled(profile: Profile, factor: float, samples=None, **meta) -> Profile:
    """The profile times ``factor``; ``samples``: ``(row, (block, i))``, that product
    already formed as row ``i`` of a block (:func:`_scaled_to_iri_many`)."""
    if not np.isfinite(factor):  # a finite profile times a finite factor stays finite
        raise ValueError(f"cannot scale profile {profile.name or ''} by {factor!r}")
    elevation, rows = (profile.elevation * factor, None) if samples is None else samples
    return Profile._trusted(elevation, profile.dx, profile.start, profile.name,
                            {**profile.metadata, **meta}, rows=rows)


def scale_to_iri(profile: Profile, target: float, *, over: tuple[float, float | None] | None = None,
                 unit: str = "m/km", **iri_kwargs) -> Profile:
    """The profile scaled so that its IRI equals ``target``.

    The golden car is linear, so the IRI is proportional to the amplitude: the
    profile is multiplied by ``target / iri(profile)``.

    Parameters
    ----------
    profile : Profile
        The profile to scale (not modified).
    target : float
        Target IRI in ``unit``, > 0.
    over : (float, float or None), optional
        Stations (m) over which the IRI counts (e.g. ``(100 * ft, None)`` to
        skip a 100 ft lead-in while the simulation starts at the profile's start).
    unit : {"m/km", "in/mi"}
        Unit of ``target``.
    **iri_kwargs
        Passed to :func:`vbictl.iri` (``init``, ``moving_average``, ``start``).

    Returns
    -------
    Profile
        The scaled copy; ``metadata["iri_scale"]`` holds the factor.

    Examples
    --------
    >>> import vbictl as vb
    >>> p = iso8608_profile(500.0, 0.25, gd0=64e-6, seed=7)
    >>> q = scale_to_iri(p, 2.0)
    >>> round(vb.iri(q).value, 6)
    2.0
    """
    from .roughness import iri

    target = check.positive("target", target)
    return _scaled_to(profile, target, iri(profile, over=over, unit=unit, **iri_kwargs).value,
                      unit)


def _scaled_to(profile: Profile, target: float, current: float, unit: str,
               samples=None) -> Profile:
    """:func:`scale_to_iri` from the profile's IRI ``current`` (in ``unit``); ``samples``
    as for :func:`_scaled`."""
    if not current > 0:
        raise ValueError(f"profile {profile.name or ''} has IRI {current!r}; cannot scale it "
                         f"to a target IRI")
    factor = target / current
    return _scaled(profile, factor, samples, iri_scale=factor, iri_target=(target, unit))


def _scaled_to_iri_many(profiles, targets, unit: str = "m/km", to=None, *,
                        overwrite: bool = False):
    """:func:`scale_to_iri` (default options) of profiles on one set of stations, their
    IRIs computed in one call (:func:`vbictl.profiles.roughness._iri_values`).

    ``to``: stations; then also the scaled profiles' IRIs (in ``unit``) from their start
    to each, ``(profiles, len(to))``, from the same run (the filter is linear: the scale
    factor times the raw profile's). ``overwrite``: the profiles are the caller's own,
    dropped after this call (a study's raw realisations), so where they are rows of one
    block the scaled rows are written over them (a new 12 MB block a Monte Carlo chunk,
    its pages first written, was ~5 us a sample)."""
    from .roughness import _iri_values

    for t in dict.fromkeys(targets):  # each distinct value's check once: a study repeats them
        check.positive("target", t)
    values = np.array(targets, dtype=float)
    if values.shape != (len(profiles),):
        raise ValueError(f"{len(profiles)} profiles need as many targets, got {values.shape}")
    currents = _iri_values(profiles, unit=unit, to=to)
    if to is not None:
        currents, partial = currents
    samples = [None] * len(profiles)
    found = _row_block(profiles)
    with np.errstate(divide="ignore", over="ignore"):  # a flat road: refused below
        factors = values / currents  # _scaled_to's factors, element by element
    if found is not None and np.all((currents > 0) & np.isfinite(factors)):
        # rows of one synthesis scaled as one block (a profile each was ~5 us a sample)
        block, a = found
        rows = block[a:a + len(profiles)]
        if overwrite:
            rows *= factors[:, None]
        else:
            rows = rows * factors[:, None]
        samples = [(z, (rows, i)) for i, z in enumerate(rows)]
    # _scaled_to names a flat road, _scaled an infinite factor
    scaled = [_scaled_to(p, float(t), float(c), unit, s)
              for p, t, c, s in zip(profiles, values, currents, samples, strict=True)]
    if to is None:
        return scaled
    return scaled, partial * factors[:, None]


def profile_library(iris: Sequence[float], wavinesses: Sequence[float], realisations: int, *,
                    length: float, dx: float, seed: int | np.random.Generator | None = None,
                    unit: str = "in/mi", over: tuple[float, float | None] | None = None,
                    gd0: float = 256e-6, band: tuple[float, float] | None = None, **iri_kwargs
                    ) -> dict:
    """Profiles over (IRI, waviness, realisation), as in the study notes.

    For each waviness ``w`` and realisation ``r`` one ISO 8608 profile is drawn
    (its own child seed of ``seed``); it is then scaled to every target IRI, so
    profiles with the same ``(w, r)`` share their phases and differ only in
    amplitude -- the notes' "constant phase" comparison -- while different ``r``
    give the phase variability.

    Parameters
    ----------
    iris : sequence of float
        Target IRIs in ``unit`` (the notes: 50 to 400 in/mi).
    wavinesses : sequence of float
        Waviness values (the notes: 1.5 to 4.0 by 0.5).
    realisations : int
        Profiles (phase sets) per waviness, >= 1.
    length, dx : float
        Profile length and spacing (m).
    seed : int, numpy.random.Generator or None
        Equal seeds give equal libraries.
    unit : {"in/mi", "m/km"}
        Unit of ``iris``.
    over : tuple, optional
        IRI range passed to :func:`scale_to_iri`.
    gd0 : float
        ``Gd(n0)`` of the unscaled profiles (irrelevant after scaling).
    band : tuple, optional
        Passed to :func:`iso8608_profile`.
    **iri_kwargs
        Passed to :func:`vbictl.iri`.

    Returns
    -------
    dict
        ``{(iri, w, r): Profile}`` in the order IRI, waviness, realisation.

    Examples
    --------
    >>> lib = profile_library([80, 160], [2.0, 3.0], 2, length=300.0, dx=0.25, seed=1)
    >>> len(lib), sorted(lib)[0]
    (8, (80, 2.0, 0))
    >>> a, b = lib[(80, 2.0, 0)], lib[(160, 2.0, 0)]
    >>> round(float(b.elevation[10] / a.elevation[10]), 6)
    2.0
    """
    realisations = check.positive_int("realisations", realisations)
    iris, wavinesses = list(iris), list(wavinesses)
    for v in iris:
        check.positive("iris", v)
    for w in wavinesses:
        check.real("wavinesses", w)
    if not iris or not wavinesses:
        raise ValueError("iris and wavinesses must each hold at least one value")
    rng = check.generator("seed", seed)
    children = np.random.SeedSequence(int(rng.integers(0, 2**63))).spawn(
        len(wavinesses) * realisations)
    base = {}
    for i, w in enumerate(wavinesses):
        for r in range(realisations):
            p = iso8608_profile(length, dx, gd0=gd0, waviness=w, band=band,
                                seed=np.random.default_rng(children[i * realisations + r]),
                                name=f"ISO 8608 w={w:g} #{r}")
            unit_iri = scale_to_iri(p, 1.0, over=over, unit=unit, **iri_kwargs)
            base[w, r] = unit_iri
    library = {}
    for target in iris:
        for w in wavinesses:
            for r in range(realisations):
                p = base[w, r]
                factor = p.metadata["iri_scale"] * target
                q = _scaled(p, target, iri_scale=factor, iri_target=(target, unit))
                q.name = f"ISO 8608 IRI={target:g} {unit} w={w:g} #{r}"
                library[target, w, r] = q
    return library
