"""Power spectral density of road profiles in spatial frequency (cycles/m).

The estimate is Welch's averaged periodogram, one-sided, scaled as a density so
that its integral over spatial frequency is the variance of the (detrended)
quantity: ``sum(psd) * dn == variance`` (Parseval). The quantities follow
ISO 8608:2016, section 3:

============== =========================== ==================
quantity       PSD                          unit
============== =========================== ==================
``elevation``  ``Gd(n)``                    m^3 (m^2 per cycle/m)
``slope``      ``Gv(n) = (2 pi n)^2 Gd(n)``  m (1 per cycle/m)
``acceleration`` ``Ga(n) = (2 pi n)^4 Gd(n)`` 1/m
============== =========================== ==================

"velocity" and "acceleration" are ISO 8608's names for the first and second
spatial derivatives of elevation; they are obtained by the exact frequency
weighting above (not by finite differences, whose gain falls towards Nyquist).

Characterization parameter 1 of the study notes, the profile PSD at the spatial
frequency that excites the bridge at a reference speed (``n = f_bridge / v``,
v = 50 mph), is :func:`power_at`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from scipy import signal

from .. import _validation as check
from ..units import mph
from .profile import Profile

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["ProfileSpectrum", "octave_bands", "power_at", "profile_psd"]

_WEIGHT_POWER = {"elevation": 0, "slope": 2, "acceleration": 4}
_UNITS = {"elevation": "m^3", "slope": "m", "acceleration": "1/m"}


@dataclass
class ProfileSpectrum:
    """A one-sided PSD of a profile quantity against spatial frequency.

    Attributes
    ----------
    n : numpy.ndarray
        Spatial frequencies (cycles/m), increasing.
    psd : numpy.ndarray
        PSD values (see :attr:`unit`), ``sum(psd * dn)`` = variance.
    quantity : str
        ``"elevation"``, ``"slope"`` or ``"acceleration"``.
    name : str or None
        Name of the profile it came from.
    bandwidth : numpy.ndarray or None
        Width (cycles/m) of each value's frequency band; ``None`` for uniformly
        spaced Welch bins (width ``n[1] - n[0]``).
    metadata : dict
        How it was estimated (``segment_length``, ``window``, ``detrend``;
        ``fraction`` and ``counts`` after band averaging).
    """

    n: np.ndarray
    psd: np.ndarray
    quantity: str = "elevation"
    name: str | None = None
    bandwidth: np.ndarray | None = None
    metadata: dict = field(default_factory=dict)

    @property
    def wavelength(self) -> np.ndarray:
        """Wavelengths ``1/n`` (m); ``inf`` at ``n = 0``."""
        with np.errstate(divide="ignore"):
            return np.where(self.n > 0, 1.0 / np.where(self.n > 0, self.n, 1.0), np.inf)

    @property
    def unit(self) -> str:
        """Unit of :attr:`psd` (``"m^3"`` for elevation)."""
        return _UNITS[self.quantity]

    def _widths(self) -> np.ndarray:
        if self.bandwidth is not None:
            return np.asarray(self.bandwidth, dtype=float)
        dn = self.n[1] - self.n[0] if self.n.size > 1 else 0.0
        return np.full(self.n.shape, dn)

    def variance(self) -> float:
        """Integral of the PSD over spatial frequency (the quantity's variance)."""
        return float(np.sum(self.psd * self._widths()))

    def at(self, n: ArrayLike) -> np.ndarray:
        """PSD at spatial frequency ``n`` (cycles/m), linear in log-log between values.

        Raises ``ValueError`` outside the range of positive frequencies held.
        """
        n = np.asarray(n, dtype=float)
        keep = (self.n > 0) & (self.psd > 0)
        nk, pk = self.n[keep], self.psd[keep]
        if nk.size < 2:
            raise ValueError("the spectrum has fewer than two positive values to interpolate")
        if np.any(n < nk[0]) or np.any(n > nk[-1]):
            raise ValueError(f"spatial frequency must be in [{nk[0]:.6g}, {nk[-1]:.6g}] cycles/m "
                             f"(the spectrum's range), got {n}")
        return np.exp(np.interp(np.log(n), np.log(nk), np.log(pk)))

    def smooth(self, fraction: float = 1.0 / 3.0, n_ref: float = 0.1) -> ProfileSpectrum:
        """Band-averaged copy, see :func:`octave_bands`."""
        return octave_bands(self, fraction=fraction, n_ref=n_ref)

    def to_pandas(self):
        """A DataFrame with columns ``n``, ``wavelength`` and ``psd``."""
        import pandas as pd

        return pd.DataFrame({"n": self.n, "wavelength": self.wavelength, "psd": self.psd})

    def plot(self, **kwargs):
        """Log-log figure with the ISO 8608 class bands (:func:`vbictl.plotting.spectrum_plot`)."""
        from .. import plotting

        return plotting.spectrum_plot(self, **kwargs)


def profile_psd(profile: Profile, *, quantity: str = "elevation",
                segment_length: float | None = None,
                overlap: float = 0.5, window: str = "hann",
                detrend: str = "linear") -> ProfileSpectrum:
    """Welch PSD of a profile's elevation, slope or acceleration in cycles/m.

    Parameters
    ----------
    profile : Profile
        The profile (elevation in m).
    quantity : {"elevation", "slope", "acceleration"}
        ISO 8608's displacement, velocity or acceleration PSD (module docstring).
    segment_length : float, optional
        Welch segment length (m), at most the profile length. Default: a quarter
        of the profile (seven half-overlapping segments), which resolves
        ``dn = 4 / length``.
    overlap : float
        Fraction of a segment shared by its neighbour, in [0, 1).
    window : str
        A :func:`scipy.signal.get_window` name.
    detrend : {"linear", "constant"}
        Trend removed from each segment before its periodogram.

    Returns
    -------
    ProfileSpectrum
        With ``n`` from 0 to the Nyquist frequency ``1/(2 dx)``.

    Examples
    --------
    >>> import numpy as np
    >>> from vbictl.profiles import Profile
    >>> x = np.arange(0, 400, 0.1)
    >>> p = Profile(0.002 * np.sin(2 * np.pi * x / 8.0), dx=0.1)
    >>> s = profile_psd(p, segment_length=200.0)
    >>> float(s.n[np.argmax(s.psd)])            # the peak is at 1/8 cycles/m
    0.125
    >>> round(float(s.variance() / np.var(p.elevation)), 2)
    1.0
    """
    return _profile_psds([profile], quantity=quantity, segment_length=segment_length,
                         overlap=overlap, window=window, detrend=detrend)[0]


def _profile_psds(profiles, **options) -> list[ProfileSpectrum]:
    """:func:`profile_psd` of profiles of one length and spacing, in one Welch call.

    A study's many realisations of one road share their segments, so one 2-D call replaces
    a per-profile loop (5x faster for a few hundred); each row equals its own 1-D call to
    rounding (3e-16 relative, FFTs of a batch).
    """
    n, pxx, quantity, metadata = _psd_rows(profiles, **options)
    return [ProfileSpectrum(n=n, psd=row, quantity=quantity, name=p.name,
                            metadata=dict(metadata)) for p, row in zip(profiles, pxx)]


def _psd_rows(profiles, *, quantity="elevation", segment_length=None, overlap=0.5,
              window="hann", detrend="linear"):
    """``(n, psd, quantity, metadata)`` of :func:`_profile_psds`: the frequencies, one row
    of density per profile, and what each spectrum's fields hold besides."""
    for profile in profiles:
        if not isinstance(profile, Profile):
            raise TypeError(f"profile must be a vbictl Profile, got {type(profile).__name__}")
    first = profiles[0]
    if any(len(p) != len(first) or p.dx != first.dx for p in profiles[1:]):
        raise ValueError("profiles of one Welch call must share their length and spacing")
    return _psd_of_rows(np.stack([p.elevation for p in profiles]), first.dx, quantity=quantity,
                        segment_length=segment_length, overlap=overlap, window=window,
                        detrend=detrend)


def _psd_of_rows(z, dx, *, quantity="elevation", segment_length=None, overlap=0.5,
                 window="hann", detrend="linear"):
    """:func:`_psd_rows` of the rows of ``z`` (``(profiles, samples)``, ``dx`` apart)."""
    check.choice("quantity", quantity, tuple(_WEIGHT_POWER))
    check.choice("detrend", detrend, ("linear", "constant"))
    nperseg, noverlap = _segments(z.shape[-1], dx, segment_length, overlap)
    n, pxx = _welch(z, dx, nperseg, noverlap, window, detrend)
    power = _WEIGHT_POWER[quantity]
    if power:
        pxx = pxx * (2 * np.pi * n) ** power
    return n, pxx, quantity, {"segment_length": nperseg * dx, "window": window,
                              "detrend": detrend}


def _segments(n_samples, dx, segment_length=None, overlap=0.5) -> tuple[int, int]:
    """``(nperseg, noverlap)`` of :func:`profile_psd`'s Welch estimate of ``n_samples``
    samples ``dx`` apart (default segments: a quarter of the profile)."""
    overlap = check.in_range("overlap", overlap, 0.0, 1.0)
    if segment_length is None:
        nperseg = max(8, n_samples // 4)
    else:
        seg = check.positive("segment_length", segment_length)
        nperseg = round(seg / dx)
        if nperseg < 8 or nperseg > n_samples:
            raise ValueError(
                f"segment_length must be between {8 * dx:g} m and the profile length "
                f"{n_samples * dx:g} m, got {seg:g}")
    nperseg = min(nperseg, n_samples)
    if n_samples < 8:
        raise ValueError(f"profile needs at least 8 samples for a PSD, got {n_samples}")
    return nperseg, min(round(overlap * nperseg), nperseg - 1)


#: Bytes of segments :func:`_welch` detrends, windows and transforms in one block of rows.
WELCH_BLOCK_BYTES = 1 << 20


def _welch(z, dx, nperseg, noverlap, window, detrend):
    """``(n, psd)``: Welch's one-sided density of each row of ``z`` (samples ``dx`` apart).

    The estimate of :func:`scipy.signal.welch` (segments ``nperseg - noverlap`` apart, as
    many as fit; each detrended, windowed by ``get_window(window, nperseg)``; the mean of
    their periodograms, scaled by ``1 / (fs sum(w^2))`` and doubled but at zero and
    Nyquist), with the linear trend removed in closed form: scipy fits each segment's line
    by least squares, which was 60 % of a Monte Carlo study's PSDs. Equal to scipy's to
    rounding (``tests/test_spectral.py``).
    """
    step = nperseg - noverlap
    n_seg = 1 + (z.shape[-1] - nperseg) // step
    t = np.arange(nperseg) - 0.5 * (nperseg - 1)
    win = signal.get_window(window, nperseg)
    rows = z.reshape(-1, z.shape[-1])
    pxx = np.empty((rows.shape[0], nperseg // 2 + 1))
    # rows in blocks whose segments (and their windowed copies) stay in the cache: the
    # whole batch's, 20 MB each for 512 roads of 2,880 samples, made each pass a trip to
    # memory (~2x slower); every row's arithmetic is the same in any block
    block = max(1, WELCH_BLOCK_BYTES // (8 * n_seg * nperseg))
    for b0 in range(0, rows.shape[0], block):
        part = rows[b0:b0 + block]
        seg = np.lib.stride_tricks.sliding_window_view(part, nperseg, axis=-1)[:, ::step, :]
        seg = seg[:, :n_seg, :] - seg[:, :n_seg, :].mean(axis=-1, keepdims=True)
        if detrend == "linear":  # the least-squares line: t is orthogonal to the constant
            seg -= ((seg @ t) / (t @ t))[..., None] * t
        spectrum = np.fft.rfft(seg * win, axis=-1)
        pxx[b0:b0 + block] = (spectrum.real ** 2 + spectrum.imag ** 2).mean(axis=-2)
    pxx *= dx / (win @ win)
    pxx[:, 1:(nperseg + 1) // 2] *= 2.0  # one-sided: all but zero and Nyquist
    return np.fft.rfftfreq(nperseg, dx), pxx.reshape(z.shape[:-1] + pxx.shape[-1:])


def _welch_at_bins(z, dx, bins, nperseg, noverlap, window="hann", detrend="linear"):
    """``_welch(z, ...)[1][:, bins]`` -- Welch's density of each row of ``z`` at the
    frequency bins ``bins`` only -- equal to it to rounding.

    Detrending, windowing and the DFT are linear in a segment ``s``: bin ``b`` of the
    detrended, windowed segment is ``s . beta_b`` with ``beta_b = w e_b - (sum w e_b) / N -
    (sum t w e_b) t / (t . t)`` (``e_b`` the DFT's exponentials, ``t`` centred, so the
    least-squares line's slope is ``s . t / t . t``). A few bins are then one matrix
    product of the segments with ``2 len(bins)`` columns: a study's critical power needs
    two bins of each road, for which the 7 segments' FFTs were 40 of ~360 us a Monte
    Carlo sample.
    """
    step = nperseg - noverlap
    n_seg = 1 + (z.shape[-1] - nperseg) // step
    t = np.arange(nperseg) - 0.5 * (nperseg - 1)
    win = signal.get_window(window, nperseg)
    bins = np.asarray(bins, dtype=np.int64)
    # the exponent's product reduced modulo N in integers: exact angles at any bin
    turns = (np.arange(nperseg)[:, None] * bins) % nperseg
    we = win[:, None] * np.exp(-2j * np.pi * turns / nperseg)  # (N, bins)
    beta = we - we.sum(axis=0) / nperseg
    if detrend == "linear":
        beta -= np.outer(t, (t @ we) / (t @ t))
    basis = np.concatenate([beta.real, beta.imag], axis=1)  # (N, 2 bins)
    rows = z.reshape(-1, z.shape[-1])
    out = np.empty((rows.shape[0], bins.size))
    block = max(1, WELCH_BLOCK_BYTES // (8 * n_seg * nperseg))
    for b0 in range(0, rows.shape[0], block):
        part = rows[b0:b0 + block]
        seg = np.lib.stride_tricks.sliding_window_view(part, nperseg, axis=-1)[:, ::step, :]
        x = np.ascontiguousarray(seg[:, :n_seg, :]) @ basis  # (rows, segments, 2 bins)
        out[b0:b0 + block] = (x[..., :bins.size] ** 2 + x[..., bins.size:] ** 2).mean(axis=-2)
    out *= dx / (win @ win)
    out[:, (bins > 0) & (bins < (nperseg + 1) // 2)] *= 2.0  # one-sided, as _welch
    return out.reshape(z.shape[:-1] + (bins.size,))


def octave_bands(spectrum: ProfileSpectrum, fraction: float = 1.0,
                 n_ref: float = 0.1) -> ProfileSpectrum:
    """Average a spectrum over octave or fractional-octave bands.

    Band centres are ``n_ref * 2**(k * fraction)`` (ISO 8608's octave bands are
    centred on ``n0 = 0.1`` cycles/m), edges ``centre * 2**(+-fraction/2)``. Each
    band's value is the mean of the PSD values whose frequency lies in it, so the
    integral (the variance) is kept. Bands holding no value are left out.

    Parameters
    ----------
    spectrum : ProfileSpectrum
        A uniformly spaced spectrum (from :func:`profile_psd`); the zero
        frequency is left out.
    fraction : float
        Band width in octaves, in (0, 1]: 1 (octave), 1/3 (third-octave)...
    n_ref : float
        A band centre (cycles/m), > 0.

    Returns
    -------
    ProfileSpectrum
        ``n`` = band centres, ``bandwidth`` = width of the bins averaged in
        each band (so ``variance()`` is kept).

    Examples
    --------
    >>> import numpy as np
    >>> s = ProfileSpectrum(n=np.linspace(0, 1, 101), psd=np.ones(101))
    >>> b = octave_bands(s)
    >>> [round(float(c), 3) for c in b.n]
    [0.013, 0.025, 0.05, 0.1, 0.2, 0.4, 0.8]
    >>> bool(np.allclose(b.psd, 1.0))
    True
    """
    fraction = check.in_range("fraction", fraction, 1e-3, 1.0, closed_high=True)
    n_ref = check.positive("n_ref", n_ref)
    if spectrum.bandwidth is not None:
        raise ValueError("spectrum is already band-averaged; smooth the uniform Welch spectrum")
    pos = spectrum.n > 0
    n, p = spectrum.n[pos], spectrum.psd[pos]
    if n.size == 0:
        raise ValueError("spectrum has no positive frequencies")
    k = np.rint(np.log2(n / n_ref) / fraction).astype(int)
    ks, inverse, counts = np.unique(k, return_inverse=True, return_counts=True)
    means = np.bincount(inverse, weights=p) / counts
    centres = n_ref * 2.0 ** (ks * fraction)
    # Width actually averaged (whole bins), so that sum(psd * bandwidth) keeps the integral.
    widths = counts * (spectrum.n[1] - spectrum.n[0])
    return ProfileSpectrum(n=centres, psd=means, quantity=spectrum.quantity, name=spectrum.name,
                           bandwidth=widths,
                           metadata={**spectrum.metadata, "fraction": fraction, "counts": counts})


def power_at(profile: Profile | ProfileSpectrum, spatial_frequency: float | None = None, *,
             bridge_frequency: float | None = None, speed: float = 50 * mph,
             **psd_kwargs) -> float:
    """A profile's PSD at one spatial frequency: the notes' "characterization parameter 1".

    The elevation PSD by default (the notes' parameter); the slope or acceleration PSD
    where ``quantity`` says so, or of a spectrum of that quantity.

    Give either ``spatial_frequency`` or ``bridge_frequency``: the profile
    feature that forces a bridge of natural frequency ``f`` at speed ``v`` has
    spatial frequency ``n = f / v`` (wavelength ``v / f``; 3 Hz at 50 mph gives
    7.45 m, 24.4 ft).

    Parameters
    ----------
    profile : Profile or ProfileSpectrum
        A profile (its :func:`profile_psd` is computed with ``psd_kwargs``) or a
        spectrum already computed.
    spatial_frequency : float, optional
        ``n`` (cycles/m), > 0.
    bridge_frequency : float, optional
        Bridge natural frequency (Hz), > 0.
    speed : float
        Vehicle speed (m/s), > 0; default 50 mph.
    **psd_kwargs
        Passed to :func:`profile_psd` (``segment_length``, ``quantity``...).

    Returns
    -------
    float
        The PSD at ``n``, log-log interpolated between bins, in the spectrum's units
        (m^3 for elevation, m for slope, 1/m for acceleration).

    Examples
    --------
    >>> from vbictl.profiles import iso8608_profile
    >>> p = iso8608_profile(2000.0, 0.1, gd0=256e-6, seed=1)
    >>> g = power_at(p, bridge_frequency=3.0)        # n = 3 Hz / 50 mph
    >>> bool(0.5 < g / (256e-6 * (3.0 / 22.352 / 0.1) ** -2) < 2.0)
    True
    """
    if (spatial_frequency is None) == (bridge_frequency is None):
        raise ValueError("give exactly one of spatial_frequency and bridge_frequency")
    if spatial_frequency is not None:
        n = check.positive("spatial_frequency", spatial_frequency)
    else:
        n = check.positive("bridge_frequency", bridge_frequency) / check.positive("speed", speed)
    if isinstance(profile, ProfileSpectrum):
        if psd_kwargs:
            raise TypeError(f"psd options {sorted(psd_kwargs)} need a Profile, not a spectrum")
        spectrum = profile
    else:
        spectrum = profile_psd(profile, **psd_kwargs)
    return float(spectrum.at(n))
