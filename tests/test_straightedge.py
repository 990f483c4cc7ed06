"""Straightedge deviations (rolling, sliding, resting) and checks (grinding: test_grinding)."""

from __future__ import annotations

import numpy as np
import pytest

import vbictl as vb
from vbictl.profiles import Profile
from vbictl.profiles.straightedge import KINDS
from vbictl.units import ft, inch

DX, L, A = 0.05, 3.0, 0.01  # L = 60 samples: troughs, crests and chord ends fall on samples


def _cosine(wavelength, length=48.0):
    x = np.arange(0.0, length + DX / 2, DX)
    return Profile(A * np.cos(2 * np.pi * x / wavelength), dx=DX)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("wavelength", [3.0, 4.0, 6.0, 8.0, 12.0, 24.0])
def test_sinusoid_deviation_closed_form(kind, wavelength):
    # DESIGN ring 1: a sinusoid's largest deviation is A (1 - cos(pi L / lambda)); for the
    # rolling straightedge at every lambda, for the sliding and resting ones for L <= lambda
    # (the chord centred on a trough). Samples hit the extremes exactly: tolerance 1e-9.
    d = vb.straightedge_deviation(_cosine(wavelength), L, kind)
    expected = A * (1 - np.cos(np.pi * L / wavelength))
    assert np.nanmax(np.abs(d)) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("wavelength", [2.0, 2.4, 1.5])
def test_rolling_sinusoid_shorter_than_straightedge(wavelength):
    d = vb.straightedge_deviation(_cosine(wavelength), L, "rolling")
    assert np.nanmax(np.abs(d)) == pytest.approx(A * (1 - np.cos(np.pi * L / wavelength)), rel=1e-9)


def test_rolling_sign_and_nan_ends():
    p = _cosine(8.0)
    d = vb.straightedge_deviation(p, L, "rolling")
    assert d.shape == p.distance.shape
    half = int(L / 2 / DX)
    assert np.isnan(d[:half]).all() and np.isnan(d[-half:]).all()
    assert not np.isnan(d[half:-half]).any()
    # crest (x = 0 mod 8 m) stands above the chord: negative; trough (x = 4 m) is a dip: positive
    assert d[int(8.0 / DX)] < 0 < d[int(4.0 / DX)]


def test_sliding_and_resting_defined_everywhere():
    p = _cosine(8.0)
    for kind in ("sliding", "resting"):
        d = vb.straightedge_deviation(p, L, kind)
        assert d.shape == p.distance.shape and np.isfinite(d).all()
    assert (vb.straightedge_deviation(p, L, "resting") >= 0).all()


@pytest.mark.parametrize("kind", KINDS)
def test_parabola_and_line(kind):
    # A convex parabola z = k x^2 / 2 sags k L^2 / 8 below every chord of length L, at the
    # chord's middle; the first-order hold is exact at the samples used (L = 60 dx).
    x = np.arange(0.0, 20.0 + DX / 2, DX)
    k = 1e-3
    d = vb.straightedge_deviation(Profile(k * x**2 / 2, dx=DX), L, kind)
    assert np.nanmax(d) == pytest.approx(k * L**2 / 8, rel=1e-9)
    assert np.nanmin(d) >= -1e-15
    # a straight line (any slope) has no deviation, also for L a non-integer number of samples
    line = Profile(0.02 * x - 0.3, dx=DX)
    assert np.nanmax(np.abs(vb.straightedge_deviation(line, 3.03, kind))) < 1e-14



def test_resting_fractional_length_cosine_closed_form():
    # Module docstring: a sinusoid's largest deviation is A (1 - cos(pi L / lambda)) =
    # 10.2513 mm for a 10 ft edge on lambda = 6 m, A = 10 mm, here at L / dx = 12.192; the
    # trough is put 1.524 m (L / 2) after a sample, so the edge centred on it starts on one.
    # The samples then miss the closed form by two first-order-hold errors, both making the
    # gap smaller: the trough is 0.024 m from the nearest sample (A k^2 0.024^2 / 2 = 3.2e-6
    # m, k = 2 pi / lambda), and the far end is read on the chord between the samples 1.476
    # and 1.726 m past the trough, where the profile is concave (f (1 - f) dx^2 / 2 max|z''|
    # = 1.25e-5 m, f = 0.192, about half of it at the trough): within 1e-5 m. An edge cut to
    # 12 samples (the old reading) gives A (1 - cos(pi 3 / 6)) = 10.000 mm, 25 times further.
    dx, wavelength, length = 0.25, 6.0, 10 * ft
    x = np.arange(0.0, 30.0 + dx / 2, dx)
    trough = 12.0 + length / 2
    p = Profile(-A * np.cos(2 * np.pi * (x - trough) / wavelength), dx=dx)
    expected = A * (1 - np.cos(np.pi * length / wavelength))
    got = vb.straightedge_deviation(p, length, "resting").max()
    assert expected - 1e-5 < got <= expected


def test_resting_fractional_length_parabola_by_hand():
    # L = 3.03 m at dx = 0.05 m: r = L / dx = 60.6, f = 0.6. Every edge on the convex parabola
    # z = k x^2 / 2 rests on its two ends; its far end lies on the first-order hold, which is
    # k/2 f (1 - f) dx^2 above the parabola. The gap at sample j of an edge is then
    # k/2 dx^2 (j (r - j) + f (1 - f) j / r), largest at j = 30:
    # k/2 dx^2 (30 * 30.6 + 0.24 * 30 / 60.6) = 1.25e-6 * 918.118812 m, the same for every
    # edge; the sliding chords (from a sample to the same far end) measure the same gaps.
    k = 1e-3
    x = np.arange(0.0, 20.0 + DX / 2, DX)
    p = Profile(k * x**2 / 2, dx=DX)
    d = vb.straightedge_deviation(p, 3.03, "resting")
    assert d.max() == pytest.approx(1.25e-6 * (918 + 0.24 * 30 / 60.6), rel=1e-9)
    np.testing.assert_allclose(d, vb.straightedge_deviation(p, 3.03, "sliding"), rtol=0,
                               atol=1e-15)

def test_check_straightedge_locates_bumps():
    # 1/8 in over 10 ft on a flat profile with a 1/4 in bump 2 in wide at 20 ft and a 1/16 in one
    # (within tolerance) at 40 ft.
    n = int(60 * ft / inch) + 1
    z = np.zeros(n)
    z[240:243] = 0.25 * inch
    z[480] = inch / 16
    p = Profile(z, dx=1 * inch)
    res = vb.check_straightedge(p, 10 * ft, inch / 8)
    assert not res.passed
    assert list(res.violations.columns) == ["start", "end", "station", "max_deviation"]
    (row,) = res.violations.itertuples()
    assert row.start == pytest.approx(240 * inch) and row.end == pytest.approx(242 * inch)
    assert row.max_deviation == pytest.approx(-0.25 * inch)
    assert res.max_deviation == pytest.approx(0.25 * inch)
    assert "FAIL" in res.summary()
    ok = vb.check_straightedge(Profile(np.zeros(n), dx=1 * inch), 10 * ft, inch / 8)
    assert ok.passed and ok.violations.empty


def test_bad_input():
    p = _cosine(8.0)
    with pytest.raises(ValueError, match="kind"):
        vb.straightedge_deviation(p, L, "floating")
    with pytest.raises(ValueError, match="length"):
        vb.straightedge_deviation(p, DX, "rolling")
    with pytest.raises(ValueError, match="longer than the profile"):
        vb.straightedge_deviation(p, 100.0, "rolling")
    with pytest.raises(ValueError, match="tolerance"):
        vb.check_straightedge(p, L, 0.0)
    with pytest.raises(TypeError, match="Profile"):
        vb.straightedge_deviation(np.zeros(10), L)


def test_plot():
    import matplotlib.pyplot as plt

    p = vb.iso8608_profile(10.0, 2 * inch, gd0=2048e-6, seed=1)
    res = vb.check_straightedge(p, 10 * ft, inch / 8)
    cplt = res.plot(distance_unit="ft", deviation_unit="in")
    assert len(cplt.figure.axes[0].patches) == len(res.violations)  # one span per violation
    plt.close(cplt.figure)
