"""ISO 8608 classes, random profiles, spectrum fits, IRI scaling and profile libraries."""

from __future__ import annotations

import re

import numpy as np
import pytest

import vbictl as vb
from vbictl.units import ft, inch

needs_iri = pytest.mark.skipif(not hasattr(vb, "iri"), reason="vbictl.iri has not landed yet")


# -- class table --------------------------------------------------------------------------
def test_class_table_values():
    # ISO 8608:2016 Table 1, Gd(n0) in 1e-6 m^3 (confirmed against several public
    # implementations: the geometric means 16 ... 262144, limits a factor 2 either side).
    t = vb.iso8608_classes()
    assert list(t.index) == list("ABCDEFGH")
    np.testing.assert_allclose(t["mean"] * 1e6, [16, 64, 256, 1024, 4096, 16384, 65536, 262144])
    edges = [32, 128, 512, 2048, 8192, 32768, 131072]
    np.testing.assert_allclose(t["upper"].iloc[:-1] * 1e6, edges)
    np.testing.assert_allclose(t["lower"].iloc[1:] * 1e6, edges)
    assert np.isnan(t.loc["A", "lower"]) and np.isnan(t.loc["H", "upper"])
    np.testing.assert_allclose(np.sqrt(t["lower"] * t["upper"]).dropna(), t["mean"].iloc[1:-1])


def test_gd0_conventions_and_classification():
    assert vb.iso8608_gd0("a", "upper") == 32e-6  # the "upper limit" convention of other tools
    assert vb.iso8608_gd0("B") == 64e-6
    with pytest.raises(ValueError, match="no lower limit"):
        vb.iso8608_gd0("A", "lower")
    with pytest.raises(ValueError, match="road_class"):
        vb.iso8608_gd0("I")
    with pytest.raises(ValueError, match="which"):
        vb.iso8608_gd0("C", "median")
    for c in "ABCDEFGH":
        assert vb.iso8608_class(vb.iso8608_gd0(c)) == c
    assert vb.iso8608_class(31.9e-6) == "A" and vb.iso8608_class(32e-6) == "B"
    assert vb.iso8608_class(1.0) == "H"


def test_psd_formula():
    n = np.array([0.05, 0.1, 0.4])
    np.testing.assert_allclose(vb.iso8608_psd(n, 1e-4, 2.5), 1e-4 * (n / 0.1) ** -2.5)
    with pytest.raises(ValueError, match="n must be > 0"):
        vb.iso8608_psd([0.0, 0.1], 1e-4)


# -- generation -----------------------------------------------------------------------------
def test_equal_seeds_equal_profiles():
    a = vb.iso8608_profile(500.0, 0.1, road_class="D", seed=123)
    b = vb.iso8608_profile(500.0, 0.1, road_class="D", seed=np.random.default_rng(123))
    c = vb.iso8608_profile(500.0, 0.1, road_class="D", seed=124)
    np.testing.assert_array_equal(a.elevation, b.elevation)
    assert not np.allclose(a.elevation, c.elevation)
    assert len(a) == 5001 and a.dx == 0.1 and a.metadata["gd0"] == 1024e-6


def test_generator_state_is_not_global():
    np.random.seed(0)
    a = vb.iso8608_profile(100.0, 0.1, gd0=1e-4, seed=1)
    np.random.seed(99)
    b = vb.iso8608_profile(100.0, 0.1, gd0=1e-4, seed=1)
    np.testing.assert_array_equal(a.elevation, b.elevation)


@pytest.mark.parametrize("kwargs", [dict(road_class="C"), dict(gd0=3e-5, waviness=1.0),
                                    dict(road_class="B", band=(0.05, 1.0))])  # Nyquist in band
def test_realisations_made_together_equal_each_made_alone(monkeypatch, kwargs):
    from vbictl.profiles import iso8608

    monkeypatch.setattr(iso8608, "SYNTHESIS_BYTES", 1 << 16)  # several FFT blocks
    seeds = [0, 7, [3, 4, 2000], 2**40]
    for draw_all in (True, False):
        together = iso8608._iso8608_profiles(20.0, 0.5, [np.random.default_rng(s) for s in seeds],
                                             ["a", None, "c", None], draw_all=draw_all, **kwargs)
        for seed, profile in zip(seeds, together):
            alone = vb.iso8608_profile(20.0, 0.5, seed=np.random.default_rng(seed), **kwargs)
            np.testing.assert_array_equal(profile.elevation, alone.elevation)
            assert profile.metadata == alone.metadata
    assert [p.name for p in together][:2] == ["a", alone.name]


def test_phase_factors_are_cos_and_sin_of_the_turns_to_the_last_bits():
    # cos(2 pi u), sin(2 pi u) by quarter-turn reduction and Taylor series: against the
    # C library in extended precision, at the quarter turns, next to them and between
    from vbictl.profiles import iso8608

    edges = np.arange(9) / 8.0
    u = np.concatenate([edges[:-1], np.nextafter(edges[1:], 0.0), np.nextafter(edges[:-1], 1.0),
                        np.random.default_rng(0).random(100_000)])
    cos, sin = iso8608._unit_turns(u)
    if np.finfo(np.longdouble).eps < np.finfo(float).eps:  # x86's 80-bit long double
        turn, tol = 2 * np.pi * u.astype(np.longdouble), 4e-16
    else:  # doubles only (arm64, Windows): the library's own rounding of 2 pi u counts too
        turn, tol = 2 * np.pi * u, 1e-15
    # 4e-16: a double's rounding of values up to 1 is 1.1e-16; the series and Horner add ~2
    assert float(np.max(np.abs(cos - np.cos(turn)))) < tol
    assert float(np.max(np.abs(sin - np.sin(turn)))) < tol
    # the quarter turns themselves are exact
    np.testing.assert_array_equal(cos[:8:2], [1.0, 0.0, -1.0, 0.0])
    np.testing.assert_array_equal(np.abs(sin[:8:2]), [0.0, 1.0, 0.0, 1.0])


@pytest.mark.parametrize("kwargs", [dict(road_class="C"), dict(road_class="B", band=(0.05, 1.0))])
def test_compiled_harmonic_coefficients_equal_numpys_bit_for_bit(monkeypatch, kwargs):
    # the compiled loop repeats numpy's products and sums in order: a profile has the same
    # samples whether numba has compiled it yet or is not installed
    pytest.importorskip("numba")
    from vbictl.profiles import _iso8608_numba, iso8608

    _iso8608_numba.compile_spec()
    assert iso8608._same_bits(_iso8608_numba)
    monkeypatch.setattr(iso8608, "SYNTHESIS_BYTES", 1 << 16)  # several blocks
    seeds = [0, 7, [3, 4, 2000], 2**40]
    for length, dx in [(40.0, 0.02), (20.0, 0.5)]:  # class C: chirp z-transform, inverse FFT
        def made(compiled):
            monkeypatch.setattr(iso8608, "_compiled_synthesis", lambda: compiled)
            return iso8608._iso8608_profiles(length, dx, [np.random.default_rng(s) for s in seeds],
                                             [None] * 4, **kwargs)

        fast, slow = made(_iso8608_numba), made(None)
        for a, b in zip(fast, slow):
            np.testing.assert_array_equal(a.elevation, b.elevation)
        # seed words: the compiled loop draws the generators' numbers itself (a study's way)
        words = np.array([[3, 4, 2000], [0, 0, 0], [2**32 - 1, 9, 2000]], dtype=np.uint32)
        alone = [iso8608._iso8608_profiles(length, dx, [np.random.default_rng(w)], [None],
                                           draw_all=False, **kwargs)[0] for w in words]
        for compiled in (_iso8608_numba, None):
            monkeypatch.setattr(iso8608, "_compiled_synthesis", lambda c=compiled: c)
            together = iso8608._iso8608_profiles(length, dx, words, [None] * 3, **kwargs)
            for a, b in zip(together, alone):
                np.testing.assert_array_equal(a.elevation, b.elevation)


def test_compiled_harmonics_are_left_out_where_their_bits_differ(monkeypatch):
    # a compiler that fused multiply-adds would round otherwise (and numpy could change its
    # generators' streams): numpy then forms the coefficients, the chirp's last product and
    # the draws, whether or not the loops are compiled
    from types import SimpleNamespace

    pytest.importorskip("numba")
    from vbictl.profiles import _iso8608_numba, iso8608

    _iso8608_numba.compile_spec()
    monkeypatch.setattr(iso8608, "_COMPILED_SAME_BITS", None)
    assert iso8608._compiled_synthesis() is _iso8608_numba

    def one_bit_off(kernel):
        def changed(*args):
            kernel(*args)
            out = args[-1]
            out[0, 1] = np.nextafter(out[0, 1], np.inf)
        return changed

    for name in ("phase_coefficients", "chirp_real", "uniform_draws"):
        fused = SimpleNamespace(phase_coefficients=_iso8608_numba.phase_coefficients,
                                chirp_real=_iso8608_numba.chirp_real,
                                uniform_draws=_iso8608_numba.uniform_draws)
        setattr(fused, name, one_bit_off(getattr(_iso8608_numba, name)))
        assert not iso8608._same_bits(fused), name
    monkeypatch.setattr(iso8608, "_COMPILED_SAME_BITS", False)
    assert iso8608._compiled_synthesis() is None


def test_profiles_scaled_together_equal_each_scaled_alone():
    from vbictl.profiles import iso8608, roughness

    roads = [vb.iso8608_profile(120.0, 0.05, road_class="B", seed=k) for k in range(4)]
    for unit in ("m/km", "in/mi"):
        together = iso8608._scaled_to_iri_many(roads, [1.0, 2.0, 3.0, 150.0], unit)
        for road, target, profile in zip(roads, [1.0, 2.0, 3.0, 150.0], together):
            alone = vb.scale_to_iri(road, target, unit=unit)
            np.testing.assert_array_equal(profile.elevation, alone.elevation)
            assert profile.metadata == alone.metadata
    values = roughness._iri_values(roads, start=10.0, over=(10.0, 90.0))
    assert values.tolist() == [vb.iri(r, start=10.0, over=(10.0, 90.0)).value for r in roads]
    with pytest.raises(ValueError, match="target"):
        iso8608._scaled_to_iri_many(roads[:1], [0.0])
    # rows of one block (a study's realisations): scaled as one block, into a new one or,
    # for a caller that drops the raw rows, over them -- the same profiles either way
    words = np.array([[2, k, 2000] for k in range(4)], dtype=np.uint32)
    rows = iso8608._iso8608_profiles(120.0, 0.05, words, [None] * 4, gd0=1e-4)
    raw = [p.elevation.copy() for p in rows]
    alone = [vb.scale_to_iri(p._detached(), t) for p, t in zip(rows, [1.0, 2.0, 3.0, 4.0])]
    kept = iso8608._scaled_to_iri_many(rows, [1.0, 2.0, 3.0, 4.0])
    assert all(np.array_equal(p.elevation, z) for p, z in zip(rows, raw))  # left as they were
    over = iso8608._scaled_to_iri_many(rows, [1.0, 2.0, 3.0, 4.0], overwrite=True)
    assert np.shares_memory(over[0].elevation, rows[0].elevation)  # written over the rows
    for a, b, c in zip(alone, kept, over):
        np.testing.assert_array_equal(b.elevation, a.elevation)
        np.testing.assert_array_equal(c.elevation, a.elevation)
        assert b.metadata == c.metadata == a.metadata
        assert b._rows is not None and c._rows is not None  # rows of one block again


def test_a_generator_passed_in_advances_by_one_phase_per_harmonic():
    # what the caller's generator draws next does not depend on how many harmonics carry power
    from vbictl.profiles import iso8608

    rng = np.random.default_rng(5)
    p = vb.iso8608_profile(20.0, 0.1, road_class="A", seed=rng)
    m, amplitude = iso8608._amplitudes(len(p), 0.1, p.metadata["gd0"], 2.0, p.metadata["band"],
                                       vb.ISO8608_N0)
    twin = np.random.default_rng(5)
    twin.uniform(size=amplitude.size)
    assert rng.random() == twin.random()


def test_short_roads_sum_their_harmonics_by_the_chirp_transform():
    # a 75 m road at 1 in (the studies' default) has a 28,800-point grid and 2,959 samples:
    # its harmonics are summed by Bluestein's chirp z-transform (5,120 points); that must be
    # the inverse real FFT of the same coefficients to rounding, and the harmonic sum
    # z_j = sum_k a_k cos(2 pi j k / m + phi_k) itself (the docstring's formula, summed
    # directly here) -- 1e-12 of the rms, against ~4e-15 seen
    from vbictl.profiles import iso8608

    dx, length = 0.0254, 75.152
    seeds = [1, 2, 3]
    fast = iso8608._iso8608_profiles(length, dx, seeds, [None] * 3, gd0=1e-4)
    n = len(fast[0])
    m, amplitude = iso8608._amplitudes(n, dx, 1e-4, 2.0, (0.011, 2.83), vb.ISO8608_N0)
    used = np.flatnonzero(amplitude)
    assert iso8608._chirp_plan(m, n, int(used[0]), int(used[-1])) is not None  # it is used
    original = iso8608._chirp_plan
    try:
        iso8608._chirp_plan = lambda *args: None
        plain = iso8608._iso8608_profiles(length, dx, seeds, [None] * 3, gd0=1e-4)
    finally:
        iso8608._chirp_plan = original
    for a, b in zip(fast, plain):
        assert np.max(np.abs(a.elevation - b.elevation)) <= 1e-12 * np.std(b.elevation)
    # the first 200 samples of seed 1, summed harmonic by harmonic
    phases = np.random.default_rng(1).uniform(0.0, 2 * np.pi, size=amplitude.size)
    j = np.arange(200)[:, None]
    direct = np.sum(amplitude[used] * np.cos(2 * np.pi * j * used / m + phases[used]), axis=1)
    assert np.max(np.abs(fast[0].elevation[:200] - direct)) <= 1e-12 * np.std(direct)


def test_the_nyquist_harmonic_carries_its_power():
    # dx = 0.25 m puts Nyquist (2 cycles/m) in the band; in a band around it of one
    # harmonic, that harmonic is +-sqrt(P) (-1)^j, of variance P = the band integral
    # (it had a quarter of it: P / 4). Exact but for the mean of 1,601 alternating signs.
    from vbictl.profiles import iso8608

    band = (1.999, 2.0)
    expected = iso8608._power_between(band[0], band[1], 1e-4, 2.0, vb.ISO8608_N0)
    for seed in (0, 1):
        p = vb.iso8608_profile(400.0, 0.25, gd0=1e-4, band=band, seed=seed)
        assert np.var(p.elevation) == pytest.approx(expected, rel=1e-6)


def test_variance_is_band_integral():
    # Harmonic powers are exact integrals of Gd over the band, so the expected variance is
    # Gd(n0) n0^2 (1/n_min - 1/n_max) for w = 2; a 50 km realisation scatters by ~3 %
    # (the lowest octave dominates): tolerance 10 %.
    band = (0.011, 2.83)
    p = vb.iso8608_profile(50_000.0, 0.1, gd0=256e-6, band=band, seed=8)
    expected = 256e-6 * 0.1**2 * (1 / band[0] - 1 / band[1])
    assert np.var(p.elevation) == pytest.approx(expected, rel=0.1)


@pytest.mark.parametrize("w", [2.0, 3.0])
def test_psd_of_generated_profile_matches_target(w):
    # 20 km, Welch (seven 5 km segments), 1/3-octave bands from 0.011 to 2.5 cycles/m: each
    # band holds >= 20 x 7 chi^2 degrees of freedom, scatter < 8 %; tolerance 20 % per band.
    p = vb.iso8608_profile(20_000.0, 0.1, gd0=256e-6, waviness=w, seed=11)
    s = vb.profile_psd(p).smooth(1 / 3)
    m = (s.n >= 0.011) & (s.n <= 2.5)
    np.testing.assert_allclose(s.psd[m], vb.iso8608_psd(s.n[m], 256e-6, w), rtol=0.2)


@pytest.mark.parametrize("w", [1.5, 2.0, 3.5])
def test_fit_recovers_gd0_and_waviness(w):
    # The fit's accuracy target: it recovers Gd(n0) within 10 % and w within 0.1 (20 km profile).
    p = vb.iso8608_profile(20_000.0, 0.1, gd0=256e-6, waviness=w, seed=21)
    f = vb.fit_iso8608(p)
    assert f.gd0 == pytest.approx(256e-6, rel=0.10)
    assert f.waviness == pytest.approx(w, abs=0.1)
    assert f.road_class == "C" and f.waviness2 is None
    assert f.psd(0.1) == pytest.approx(f.gd0)


def test_two_slope_fit():
    # Sum of two independent ISO profiles: w = 3 dominates below n_x and w = 1.5 above, where
    # the two PSDs cross: 1e-4 (n/0.1)^-3 = 2e-5 (n/0.1)^-1.5 at n_x = 0.1 * 5^(2/3) = 0.29.
    a = vb.iso8608_profile(20_000.0, 0.1, gd0=1e-4, waviness=3.0, seed=1)
    b = vb.iso8608_profile(20_000.0, 0.1, gd0=2e-5, waviness=1.5, seed=2)
    p = vb.Profile(a.elevation + b.elevation, dx=0.1)
    f = vb.fit_iso8608(p, two_slopes=True)
    assert f.waviness > 2.6 and f.waviness2 < 1.9
    assert 0.1 < f.n_break < 0.8
    assert f.gd0 == pytest.approx(1.2e-4, rel=0.25)  # the sum's PSD at n0
    one = vb.fit_iso8608(p)
    assert 1.5 < one.waviness < 3.0


def test_bad_input():
    with pytest.raises(ValueError, match="exactly one"):
        vb.iso8608_profile(100.0, 0.1)
    with pytest.raises(ValueError, match="Nyquist"):
        vb.iso8608_profile(100.0, 0.25, gd0=1e-4, band=(0.01, 3.0))
    with pytest.raises(ValueError, match="n_min < n_max"):
        vb.iso8608_profile(100.0, 0.1, gd0=1e-4, band=(0.5, 0.1))
    with pytest.raises(TypeError, match="seed"):
        vb.iso8608_profile(100.0, 0.1, gd0=1e-4, seed=1.5)
    with pytest.raises(ValueError, match=r"seed must be None, an int >= 0, .*got -1"):
        vb.iso8608_profile(100.0, 0.1, gd0=1e-4, seed=-1)  # numpy: "expected non-negative"
    with pytest.raises(ValueError, match="dx"):
        vb.iso8608_profile(100.0, -0.1, gd0=1e-4)
    with pytest.raises(ValueError, match="spectrum bands"):
        vb.fit_iso8608(vb.iso8608_profile(100.0, 0.1, gd0=1e-4, seed=1), band=(1.0, 1.1))
    # dx = 50 m: Nyquist 0.01 cycles/m, below the band's 0.011: said so, not as a band the
    # caller never gave
    with pytest.raises(ValueError, match=r"dx = 50 m samples no part of the ISO 8608 band"
                                         r".*dx must be below 45.5 m"):
        vb.iso8608_profile(5000.0, 50.0, road_class="C")


# -- shared data: the study notes' validation profiles ----------------------------------------
def _read(path):
    from vbictl.profiles.io import read_profile_csv

    return read_profile_csv(path, distance_unit="in", elevation_unit="in")


def test_validation_files_waviness(shared_data):
    # Names: ISO_C10-<Gd(n0)>_w-<w>_<k>.csv (200 m at ~1 in). 40 of vbictl's own 200 m
    # profiles at this spacing fit w with sigma = 0.07 and Gd(n0) with sigma = 17 %; allow
    # 3 sigma: |w - w_name| <= 0.2, Gd(n0) within a factor 1.5. Measured on the files:
    # w 2.05-2.10 (w=2), 3.09-3.11 (w=3), 4.05-4.14 (w=4); Gd(n0) 324-370e-6 (name 300e-6),
    # 601-693e-6 (600e-6): classes C and D as the names' Gd(n0) imply.
    files = sorted((shared_data / "iso8608-validation").glob("ISO_*.csv"))
    assert len(files) == 12
    for path in files:
        m = re.fullmatch(r"ISO_C10-(\d+)e-06_w-(\d+)_\d\.csv", path.name)
        gd_name, w_name = float(m.group(1)) * 1e-6, float(m.group(2))
        f = vb.fit_iso8608(_read(path))
        assert abs(f.waviness - w_name) <= 0.2, (path.name, f.waviness)
        assert 1 / 1.5 < f.gd0 / gd_name < 1.5, (path.name, f.gd0)
        assert f.road_class == vb.iso8608_class(gd_name)


# -- IRI of generated profiles (uses vbictl.iri) --------------------------------------------
@needs_iri
def test_mean_iri_of_w2_profiles():
    # Closed form: for w = 2 the slope PSD is white, (2 pi n0)^2 Gd(n0); the golden car's
    # suspension rate is Gaussian, mean |.| = sqrt(2/pi) RMS, which integrating |H|^2 with the
    # 250 mm moving average gives IRI = 0.5431 sqrt(Gd(n0)/1e-6) m/km (band 0.011-2.83 loses
    # 0.002 %). Eight 5 km realisations at dx = 0.05 m (moving average exactly 5 samples)
    # scatter by 0.2 % each; tolerance 1 % (the IRI's accuracy target).
    gd0 = 256e-6
    values = [vb.iri(vb.iso8608_profile(5000.0, 0.05, gd0=gd0, seed=s)).value for s in range(8)]
    assert np.mean(values) == pytest.approx(0.5431 * np.sqrt(gd0 / 1e-6), rel=0.01)


@needs_iri
def test_scale_to_iri_is_linear():
    p = vb.iso8608_profile(1000.0, 0.25, gd0=64e-6, seed=3)
    q = vb.scale_to_iri(p, 150.0, unit="in/mi")
    assert vb.iri(q, unit="in/mi").value == pytest.approx(150.0, rel=1e-9)
    np.testing.assert_allclose(q.elevation / p.elevation, q.metadata["iri_scale"])
    with pytest.raises(ValueError, match="target"):
        vb.scale_to_iri(p, 0.0)


@needs_iri
def test_scale_to_iri_reproduces_iso_iri_files(shared_data):
    # README: ISO_IRI<IRI>-w<w>_1.csv are scaled to the IRI in the name (in/mi), counted after
    # the first 100 ft with the simulation started at 0. Scaling each file to its name's IRI
    # must leave it nearly unchanged. Measured (vbictl.iri, 250 mm moving average): 50.05,
    # 99.91, 149.71, 198.62, 400.73 in/mi for names 50, 100, 150, 200, 400; the names come
    # from the notes' own IRI program, which the notes compare with ProVAL to 0.37 % at worst:
    # tolerance 1 % on the scale factor.
    files = sorted((shared_data / "iso-iri").glob("ISO_IRI*.csv"))
    assert files
    for path in files:
        target = float(re.fullmatch(r"ISO_IRI([\d.]+)-w[\d.]+_1\.csv", path.name).group(1))
        p = _read(path)
        over = (p.start + 100 * ft, p.end)
        q = vb.scale_to_iri(p, target, over=over, unit="in/mi")
        assert q.metadata["iri_scale"] == pytest.approx(1.0, abs=0.01), path.name
        assert vb.iri(q, over=over, unit="in/mi").value == pytest.approx(target, rel=1e-9)


@needs_iri
def test_profile_library():
    over = (100 * ft, 3000 * inch)  # the profile spans 0 to 300 ft - 1 in at 1 in spacing
    kwargs = {"length": 300 * ft, "dx": 1 * inch, "seed": 5, "over": over}
    lib = vb.profile_library([50, 200], [1.5, 3.0], 2, **kwargs)
    assert list(lib) == [(i, w, r) for i in (50, 200) for w in (1.5, 3.0) for r in (0, 1)]
    for (target, _, _), p in lib.items():
        assert vb.iri(p, over=over, unit="in/mi").value == pytest.approx(target)
    again = vb.profile_library([50, 200], [1.5, 3.0], 2, **kwargs)
    for key in lib:
        np.testing.assert_array_equal(lib[key].elevation, again[key].elevation)
    # different realisations differ in phase; IRIs of one (w, r) differ in amplitude only
    assert not np.allclose(lib[50, 3.0, 0].elevation, lib[50, 3.0, 1].elevation)
    np.testing.assert_allclose(lib[200, 3.0, 1].elevation, 4 * lib[50, 3.0, 1].elevation)
