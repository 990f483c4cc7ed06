"""Welch PSD in spatial frequency: normalisation, peaks, weighting, bands, power_at."""

from __future__ import annotations

import numpy as np
import pytest

import vbictl as vb
from vbictl.profiles import Profile
from vbictl.units import mph


def _sine(amplitude=0.003, wavelength=8.0, length=1600.0, dx=0.05):
    x = np.arange(0.0, length, dx)
    return Profile(amplitude * np.sin(2 * np.pi * x / wavelength), dx=dx)


def test_parseval_white_noise():
    # Parseval: integral of the one-sided density = variance; Welch with a Hann window is
    # unbiased for white noise, the estimate's scatter over 8e4 samples is < 1 %; tolerance 2 %.
    rng = np.random.default_rng(0)
    p = Profile(rng.normal(0, 0.004, 80_000), dx=0.1)
    s = vb.profile_psd(p, detrend="constant")
    assert s.variance() == pytest.approx(np.var(p.elevation), rel=0.02)


def test_parseval_iso_profile():
    # A red spectrum (w = 3) leaks through the window sidelobes; with linear detrending the
    # integral still holds the detrended variance within 2 %.
    p = vb.iso8608_profile(5000.0, 0.1, gd0=256e-6, waviness=3.0, seed=5)
    s = vb.profile_psd(p, segment_length=5000.0 / 4)
    assert s.variance() == pytest.approx(np.var(p.elevation), rel=0.02)


@pytest.mark.parametrize("wavelength", [2.0, 8.0, 25.0])
def test_sinusoid_peak_at_inverse_wavelength(wavelength):
    # The segment length (200 m) holds whole periods, so the peak is in the bin n = 1/lambda
    # exactly, and the sinusoid's power A^2/2 is all within the window's main lobe (+-2 bins).
    p = _sine(wavelength=wavelength)
    s = vb.profile_psd(p, segment_length=200.0)
    k = int(np.argmax(s.psd))
    assert s.n[k] == pytest.approx(1.0 / wavelength, rel=1e-12)
    assert s.wavelength[k] == pytest.approx(wavelength, rel=1e-12)
    lobe = np.sum(s.psd[k - 2:k + 3]) * (s.n[1] - s.n[0])
    assert lobe == pytest.approx(0.003**2 / 2, rel=0.01)


def test_slope_and_acceleration_are_frequency_weighted():
    # ISO 8608 section 3: Gv = (2 pi n)^2 Gd, Ga = (2 pi n)^4 Gd (exact weighting).
    p = vb.iso8608_profile(2000.0, 0.1, gd0=64e-6, seed=2)
    d = vb.profile_psd(p)
    v = vb.profile_psd(p, quantity="slope")
    a = vb.profile_psd(p, quantity="acceleration")
    w = 2 * np.pi * d.n
    np.testing.assert_allclose(v.psd, d.psd * w**2, rtol=1e-12)
    np.testing.assert_allclose(a.psd, d.psd * w**4, rtol=1e-12)
    assert (d.unit, v.unit, a.unit) == ("m^3", "m", "1/m")
    # For w = 2 the slope spectrum is white: (2 pi n0)^2 Gd(n0) inside the band; 1/3-octave
    # averages scatter by a few per cent (tolerance 20 %).
    sv = v.smooth(1 / 3)
    inside = (sv.n > 0.05) & (sv.n < 2.0)
    np.testing.assert_allclose(sv.psd[inside], (2 * np.pi * 0.1) ** 2 * 64e-6, rtol=0.2)


def test_octave_bands_keep_variance():
    p = vb.iso8608_profile(2000.0, 0.1, gd0=64e-6, seed=3)
    s = vb.profile_psd(p)
    for fraction in (1.0, 1 / 3, 1 / 12):
        b = vb.octave_bands(s, fraction=fraction)
        k = np.log2(b.n / 0.1) / fraction  # centres n0 2^(k fraction), bands without bins left out
        np.testing.assert_allclose(k, np.round(k), atol=1e-9)
        assert np.all(np.diff(k) >= 1 - 1e-9)
        # Band means times the width they average keep the integral (all but the n = 0 bin).
        assert b.variance() == pytest.approx(s.variance() - s.psd[0] * s.n[1], rel=1e-9)


def test_to_pandas_columns():
    s = vb.profile_psd(_sine(length=200.0))
    df = s.to_pandas()
    assert list(df.columns) == ["n", "wavelength", "psd"]
    assert len(df) == s.n.size


def test_power_at_bridge_frequency():
    # Characterization parameter 1: n = f / v; 3 Hz at 50 mph is lambda = 7.45 m (notes).
    assert 50 * mph / 3.0 == pytest.approx(7.45, abs=0.005)
    p = vb.iso8608_profile(20000.0, 0.1, gd0=256e-6, seed=4)
    s = vb.profile_psd(p)
    g = vb.power_at(s, bridge_frequency=3.0)
    assert g == vb.power_at(s, spatial_frequency=3.0 / (50 * mph))
    assert g == pytest.approx(float(vb.iso8608_psd(3.0 / (50 * mph), 256e-6)), rel=0.5)
    assert vb.power_at(p, bridge_frequency=3.0) == pytest.approx(g, rel=1e-12)


def test_power_at_sinusoid_peak():
    p = _sine(wavelength=7.45)
    s = vb.profile_psd(p, segment_length=400.0)
    peak = vb.power_at(s, spatial_frequency=1 / 7.45)
    off = vb.power_at(s, spatial_frequency=1 / 3.0)
    assert peak > 1e6 * off


def test_bad_input():
    p = _sine(length=100.0)
    with pytest.raises(ValueError, match="quantity"):
        vb.profile_psd(p, quantity="velocity")
    with pytest.raises(ValueError, match="segment_length"):
        vb.profile_psd(p, segment_length=1000.0)
    with pytest.raises(TypeError, match="profile"):
        vb.profile_psd(np.zeros(100))
    with pytest.raises(ValueError, match="exactly one"):
        vb.power_at(p)
    with pytest.raises(ValueError, match="spatial frequency must be in"):
        vb.power_at(p, spatial_frequency=100.0)
    with pytest.raises(ValueError, match="speed"):
        vb.power_at(p, bridge_frequency=3.0, speed=-1.0)


def test_plots_with_iso_classes():
    import matplotlib.pyplot as plt

    p = vb.iso8608_profile(1000.0, 0.1, road_class="B", seed=9)
    cplt = vb.profile_psd(p).smooth().plot()
    assert cplt.figure.axes[0].get_xscale() == "log"
    plt.close(cplt.figure)
    cplt = vb.fit_iso8608(p).plot(title="fit")
    assert cplt.figure._suptitle.get_text() == "fit"
    plt.close(cplt.figure)


def test_many_profiles_in_one_welch_call_equal_their_own_calls():
    # the studies' batched PSD (one 2-D Welch call for a chunk's roads) against
    # profile_psd of each road: the FFTs of a batch round differently, by a few eps of the
    # segments' energy (measured 6e-16 of the peak), which is large relative to the bins
    # far down the spectrum's tail (4e-10 there); 1e-14 of the peak allowed.
    # Roads of another length cannot share the call.
    from vbictl.profiles.spectral import _profile_psds

    roads = [vb.iso8608_profile(60.0, 0.05, road_class="B", seed=s) for s in range(5)]
    batch = _profile_psds(roads, segment_length=12.0)
    for road, got in zip(roads, batch):
        want = vb.profile_psd(road, segment_length=12.0)
        assert np.array_equal(got.n, want.n)
        np.testing.assert_allclose(got.psd, want.psd, rtol=0, atol=1e-14 * want.psd.max())
        assert got.metadata == want.metadata and got.name == want.name
    with pytest.raises(ValueError, match="share their length and spacing"):
        _profile_psds([roads[0], roads[1].slice(0.0, 30.0)])


@pytest.mark.parametrize("window", ["hann", "hamming", "boxcar"])
@pytest.mark.parametrize("n,nperseg,noverlap,detrend",
                         [(3000, 750, 375, "linear"), (2881, 720, 360, "constant"),
                          (999, 249, 124, "linear"), (100, 100, 50, "linear"),
                          (64, 8, 7, "constant")])
def test_welch_is_scipys(window, n, nperseg, noverlap, detrend):
    # vbictl's Welch (the closed-form linear detrend; 5-9x faster on a study's chunk) is
    # scipy.signal.welch's estimate: even and odd segments (the Nyquist bin is not doubled),
    # one segment or many, both trends. Measured at most 1.7e-15 of the peak; 1e-13 allowed.
    from scipy import signal

    from vbictl.profiles.spectral import _welch

    z = 1e-3 * np.cumsum(np.random.default_rng(n).normal(size=(4, n)), axis=1)
    want_n, want = signal.welch(z, fs=1 / 0.05, window=window, nperseg=nperseg,
                                noverlap=noverlap, detrend=detrend, scaling="density", axis=-1)
    got_n, got = _welch(z, 0.05, nperseg, noverlap, window, detrend)
    np.testing.assert_allclose(got_n, want_n, rtol=1e-15)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * want.max())


@pytest.mark.parametrize("detrend", ["linear", "constant"])
@pytest.mark.parametrize("nperseg, noverlap, samples", [(720, 360, 2881), (101, 50, 1000),
                                                         (64, 0, 640)])
def test_welch_at_a_few_bins_equals_the_whole_spectrums(detrend, nperseg, noverlap, samples):
    # the bins as products of the segments with the detrended, windowed exponentials: the
    # whole Welch spectrum's values to rounding (7e-14 seen at 720 points; 1e-12 asked),
    # zero and Nyquist included (one-sided doubling as the spectrum's)
    from vbictl.profiles.spectral import _welch, _welch_at_bins

    rng = np.random.default_rng(3)
    z = np.cumsum(rng.normal(size=(4, samples)), axis=1) * 1e-3
    bins = np.array([0, 1, 2, 17, nperseg // 2 - 1, nperseg // 2])
    _, whole = _welch(z, 0.0254, nperseg, noverlap, "hann", detrend)
    few = _welch_at_bins(z, 0.0254, bins, nperseg, noverlap, "hann", detrend)
    np.testing.assert_allclose(few, whole[:, bins], rtol=1e-12)
