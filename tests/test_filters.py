"""Zero-phase band-stop and band-pass filters in spatial frequency."""

from __future__ import annotations

import numpy as np
import pytest

import vbictl as vb
from vbictl.profiles import Profile
from vbictl.profiles.filters import band_edges
from vbictl.units import ft, inch

DX = 0.05
X = np.arange(0.0, 1200.0, DX)
INTERIOR = slice(X.size // 5, 4 * X.size // 5)  # filter transients decay well before 240 m


def _amplitude(z, wavelength):
    """Least-squares amplitude of the sinusoid of ``wavelength`` over the interior."""
    x = X[INTERIOR]
    basis = np.vstack([np.sin(2 * np.pi * x / wavelength), np.cos(2 * np.pi * x / wavelength)]).T
    coef, *_ = np.linalg.lstsq(basis, z[INTERIOR], rcond=None)
    return float(np.hypot(*coef))


def _through(filt, wavelength, *args, **kwargs):
    """Interior amplitude of one sinusoid after the filter (the filter is linear, so each
    component is measured alone; a sum would leak into the least-squares fit)."""
    out = filt(Profile(0.003 * np.sin(2 * np.pi * X / wavelength + 0.3), dx=DX), *args, **kwargs)
    return _amplitude(out.elevation, wavelength) / 0.003


@pytest.mark.parametrize("centre", [5 * ft, 20 * ft, 50 * ft])
def test_bandstop_attenuates_centre_keeps_passband(centre):
    # The filters' accuracy target: a stop-band component is attenuated below 1e-3 while a
    # pass-band component keeps its amplitude within 1 %. Components: the centre wavelength
    # (stop band) and wavelengths 3x longer / shorter (well outside n_c (1 +- 0.2)).
    assert _through(vb.bandstop, centre, centre) < 1e-3
    assert _through(vb.bandstop, 3 * centre, centre) == pytest.approx(1.0, abs=0.01)
    assert _through(vb.bandstop, centre / 3, centre) == pytest.approx(1.0, abs=0.01)
    # the band edges are attenuated to one half (Butterworth -3 dB per pass, applied twice)
    lo, hi = band_edges(centre)
    assert _through(vb.bandstop, 1 / hi, centre) == pytest.approx(0.5, abs=0.01)
    assert _through(vb.bandstop, 1 / lo, centre) == pytest.approx(0.5, abs=0.01)


def test_bandpass_keeps_centre_removes_rest():
    centre, speed = 720 * inch / 3.0, 720 * inch  # the notes: 3 Hz at 720 in/s (20 ft)
    kw = {"frequency": 3.0, "speed": speed}
    assert _through(vb.bandpass, centre, **kw) == pytest.approx(1.0, abs=0.01)
    assert _through(vb.bandpass, 4 * centre, **kw) < 1e-3
    assert _through(vb.bandpass, centre / 4, **kw) < 1e-3
    out = vb.bandpass(Profile(np.sin(X), dx=DX), centre)
    assert out.metadata["filter"]["type"] == "bandpass"


def test_zero_phase_and_stations_kept():
    z = 0.002 * np.sin(2 * np.pi * X / 2.0)
    p = Profile(z, dx=DX, start=10.0, name="s")
    out = vb.bandstop(p, 20 * ft)
    np.testing.assert_array_equal(out.distance, p.distance)
    assert out.name == "s"
    # no phase shift: the pass-band sinusoid is unchanged sample by sample in the interior
    np.testing.assert_allclose(out.elevation[INTERIOR], z[INTERIOR], atol=2e-6)


def test_notes_stopband_table():
    # Study notes, "Targeting spatial frequencies": stopbands +-20 % around 1/lambda; the printed
    # values (cycles/in, 2 digits) are the lower and upper band edges for each wavelength.
    table = {50: (0.0013, 0.0020), 30: (0.0022, 0.0033), 20: (0.0033, 0.0050),
             10: (0.0067, 0.010), 5: (0.0133, 0.020)}
    for feet, printed in table.items():
        lo, hi = band_edges(feet * ft, rel_width=0.2)
        assert lo * inch == pytest.approx(printed[0], abs=0.00005)
        assert hi * inch == pytest.approx(printed[1], abs=0.00005)
        # specified as the forcing frequency at either speed the band is the same
        for speed in (720 * inch, 1080 * inch):
            f = speed / (feet * ft)
            np.testing.assert_allclose(band_edges(frequency=f, speed=speed), (lo, hi), rtol=1e-12)


def test_bad_input():
    p = Profile(np.zeros(1000), dx=0.25)
    with pytest.raises(ValueError, match="Nyquist"):
        vb.bandstop(p, 0.5)
    with pytest.raises(ValueError, match="rel_width"):
        vb.bandstop(p, 10.0, rel_width=1.5)
    with pytest.raises(ValueError, match="wavelength"):
        vb.bandpass(p)
    with pytest.raises(ValueError, match="not both"):
        vb.bandpass(p, 10.0, frequency=3.0, speed=20.0)
    with pytest.raises(TypeError, match="order"):
        vb.bandpass(p, 10.0, order=2.5)
    with pytest.raises(TypeError, match="Profile"):
        vb.bandpass(np.zeros(100), 10.0)
    with pytest.raises(ValueError, match="padtype"):
        vb.bandpass(p, 10.0, padtype="mirror")


def test_edge_length_says_how_far_the_ends_keep_band_content():
    # The odd reflection is symmetric about the end sample, so a band-stop keeps each end's
    # value: a stop-band sinusoid comes out whole at the last sample. edge_length had said
    # 0 m with full padding; it is the slowest pole's decay to 1e-6 whatever the padding
    # (4,302 samples of 0.05 m for a 20 ft band), and beyond it the wave is gone.
    dx, lam = 0.05, 20 * ft
    x = np.arange(0.0, 601.5, dx)
    z = 1e-3 * np.sin(2 * np.pi * x / lam + 0.7)  # the band's centre
    out = vb.bandstop(Profile(z, dx=dx), lam)
    info = out.metadata["filter"]
    assert info["edge_length"] == pytest.approx(4302 * dx, rel=1e-12)
    assert out.elevation[-1] == pytest.approx(z[-1], rel=1e-6)
    inner = (x > info["edge_length"]) & (x < x[-1] - info["edge_length"])
    assert np.max(np.abs(out.elevation[inner])) < 1e-9  # 1e-8 of the 1 mm amplitude (guide)
    # with no padding nothing was padded, and the metadata says so
    bare = vb.bandstop(Profile(z, dx=dx), lam, padtype=None).metadata["filter"]
    assert bare["padlen"] == 0 and bare["edge_length"] == info["edge_length"]


def test_short_profile_reports_edge_length():
    p = Profile(np.random.default_rng(1).normal(0, 1e-3, 400), dx=0.1)
    out = vb.bandstop(p, 50 * ft)
    info = out.metadata["filter"]
    assert info["padlen"] == 399 and info["edge_length"] > 0
