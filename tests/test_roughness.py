"""IRI to ASTM E1926: published coefficients, a closed form, real files, segment logic."""

from __future__ import annotations

import re

import control as ct
import numpy as np
import pytest

import vbictl as vb
from vbictl import GoldenCar, Profile, continuous_iri, hri, iri, mri, read_erd, read_profile_csv
from vbictl.profiles.roughness import IRI_INIT_OPTIONS, iri_state_transition
from vbictl.units import ft, iri_to_in_per_mi, mile
from vbictl.vehicles import GOLDEN_CAR

# World Bank Technical Paper 46 (Sayers, Gillespie & Paterson 1986) and ASTM E1926
# tabulate the state transition matrix ST and input vector PR for dx = 0.25 m.
ST_025 = np.array([
    [0.9966071, 0.01091514, -0.002083274, 0.0003190145],
    [-0.5563044, 0.9438768, -0.8324718, 0.05064701],
    [0.02153176, 0.002126763, 0.7508714, 0.008221888],
    [3.335013, 0.3376467, -39.12762, 0.4347564],
])
PR_025 = np.array([0.005476107, 1.388776, 0.2275968, 35.79262])


def reference_iri_loop(z, dx, init="e1926", base=None):
    """Per-sample recursion written straight from ASTM E1926 (the slow reference)."""
    return reference_slopes(z, dx, init, base).mean()


def reference_slopes(z, dx, init="e1926", base=None):
    """Each step's |x3 - x1| from the E1926 recursion, one sample at a time."""
    st, pr = iri_state_transition(dx)
    k = max(1, round(0.25 / dx)) if base is None else base
    a = round(11.0 / dx)
    if init == "e1926":
        s = (z[a] - z[0]) / 11.0
    elif init == "getpi":
        s = (z[a] - z[0]) / (a * dx)
    else:
        b = round(0.5 * GOLDEN_CAR["speed"] / dx)
        s = (z[b] - z[0]) / (b * dx)
    x = np.array([s, 0.0, s, 0.0])
    n = len(z) - k
    out = np.empty(n)
    for i in range(n):
        x = st @ x + pr * (z[i + k] - z[i]) / (k * dx)
        out[i] = abs(x[2] - x[0])
    return out


try:
    import numba  # noqa: F401
except ImportError:
    HAVE_NUMBA = False
else:
    HAVE_NUMBA = True
needs_numba = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")
BACKENDS = ["numpy", pytest.param("numba", marks=needs_numba)]


def sinusoid(amplitude, wavelength, length, dx):
    x = np.arange(0.0, length + 0.5 * dx, dx)
    return Profile(amplitude * np.sin(2 * np.pi * x / wavelength), dx=dx)


# -- coefficients ----------------------------------------------------------------------
def test_published_state_transition_dx_025():
    st, pr = iri_state_transition(0.25)
    # ST: every entry to 1e-6 relative (the table gives 7 significant digits)
    np.testing.assert_allclose(st, ST_025, rtol=1e-6, atol=0)
    # PR: x2..x4 to 1e-6 relative. The table's PR[0] = 0.005476107 differs from the
    # exact zero-order-hold integral 0.0054762056 (agreed by expm of the augmented
    # matrix, A^-1 (ST - I) B and a 60-term series) by 1.8e-5 relative: a small
    # entry formed by cancellation, evidently computed in single precision in 1986.
    np.testing.assert_allclose(pr[1:], PR_025[1:], rtol=1e-6, atol=0)
    np.testing.assert_allclose(pr[0], PR_025[0], rtol=2e-5)
    a, b = GoldenCar().linear_model().A, GoldenCar().linear_model().Bz[:, 0]
    np.testing.assert_allclose(pr, np.linalg.solve(a, (st - np.eye(4)) @ b), rtol=1e-10)


# -- the filter against the per-sample recursion ---------------------------------------
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("dx", [0.025, 0.0631, 0.25, 0.3])
@pytest.mark.parametrize("init", IRI_INIT_OPTIONS)
def test_filter_matches_loop(dx, init, backend):
    rng = np.random.default_rng(7)
    z = np.cumsum(rng.normal(0, 1e-3, int(120 / dx)))
    p = Profile(z, dx=dx)
    for ma in (True, False):
        ref = reference_iri_loop(z, dx, init, base=None if ma else 1)
        got = iri(p, init=init, moving_average=ma, backend=backend).value / 1000
        # the same recursion in modal coordinates: agreement to rounding, 1e-12
        # relative (the real second-order filters used before lost three digits
        # at dx = 25 mm, where the poles crowd z = 1)
        assert got == pytest.approx(ref, rel=1e-12)


# -- the compiled kernel's lanes ---------------------------------------------------------
@needs_numba
@pytest.mark.parametrize("grade", [0.0, 0.04])
def test_lanes_join_into_the_single_recursion(grade):
    # 3.5 km at dx = 0.25 m: 14000 steps, beyond two warm-ups (about 356 m each),
    # so the kernel filters 8 stretches side by side. Every step, and the
    # segment sums around the joins, must equal the one-sample-at-a-time
    # recursion to rounding.
    from vbictl.profiles import _iri_numba

    dx = 0.25
    rng = np.random.default_rng(11)
    n = 14000
    z = np.cumsum(rng.normal(0, 2e-3, n)) + grade * dx * np.arange(n)
    p = Profile(z, dx=dx)
    base = round(0.25 / dx)
    lanes, _, starts, counted = _iri_numba.layout(n - base, _iri_numba._prepared(dx, base)[2])
    assert lanes == _iri_numba.LANES
    ref = reference_slopes(z, dx)
    s0 = (z[round(11.0 / dx)] - z[0]) / 11.0  # the e1926 initial slope
    got = _iri_numba.slopes(z, np.array([s0, 0.0, s0, 0.0]), base, dx)
    scale = ref.mean()
    assert np.abs(got - ref).max() <= 1e-12 * scale
    # segments: 8 joins, 100 m segments, a counted range that starts and ends mid-lane
    r = iri(p, segment_length=100.0, over=(130.0, 3300.0), backend="numba")
    for _, row in r.segments.iterrows():
        lo, hi = round(row.start / dx), round(row.end / dx)
        assert row.iri / 1000 == pytest.approx(ref[lo:hi].mean(), rel=1e-12, abs=1e-12 * scale)
    assert r.value / 1000 == pytest.approx(ref[round(130 / dx):round(3300 / dx)].mean(),
                                           rel=1e-12)


@needs_numba
@pytest.mark.parametrize("tracks", [1, 7, 9])
def test_short_tracks_filtered_side_by_side_equal_each_alone(tracks):
    # Tracks shorter than two warm-ups run one to a lane, eight a call (the last call's
    # spare lanes refilter a track and flush nothing): every track's segment sums equal,
    # bit for bit, those of the track filtered alone (that kernel has no fast-math, so a
    # lane's arithmetic does not depend on its position), and to rounding the one-lane
    # fast-math kernel and the recursion of the reference.
    from vbictl.profiles import _iri_numba

    dx, n = 0.05, 3000
    base = round(0.25 / dx)
    assert _iri_numba.layout(n - base, _iri_numba._prepared(dx, base)[2])[0] == 1
    rng = np.random.default_rng(12)
    zs = [np.cumsum(rng.normal(0, 1e-3, n)) for _ in range(tracks)]
    x0s = [np.array([s, 0.0, s, 0.0]) for s in
           ((z[round(11.0 / dx)] - z[0]) / 11.0 for z in zs)]
    cuts = [0, 100, 1234, n - base]
    got = _iri_numba.sums_many(zs, x0s, base, dx, cuts)
    for z, x0, row in zip(zs, x0s, got, strict=True):
        np.testing.assert_array_equal(row, _iri_numba.sums_many([z], [x0], base, dx, cuts)[0])
        np.testing.assert_allclose(row, _iri_numba.sums(z, x0, base, dx, cuts), rtol=1e-14)
        ref = reference_slopes(z, dx)
        want = [ref[a:b].sum() for a, b in zip(cuts[:-1], cuts[1:])]
        np.testing.assert_allclose(row, want, rtol=1e-12)


@needs_numba
@pytest.mark.parametrize("n", [3000, 40_000])  # one lane a track; a long track's eight lanes
def test_peeks_read_the_first_pieces_running_sum_from_the_same_run(n):
    # sums_many(..., peeks): the sums over [cuts[0], p) alongside the pieces, from one run
    # (a study's crossed stretch and its whole road); the pieces keep their bits, a peek
    # equals the piece [cuts[0], p) run alone, and both the recursion of the reference
    from vbictl.profiles import _iri_numba

    dx = 0.05
    base = round(0.25 / dx)
    rng = np.random.default_rng(5)
    zs = [np.cumsum(rng.normal(0, 1e-3, n)) for _ in range(9)]
    x0s = [np.array([s, 0.0, s, 0.0]) for s in
           ((z[round(11.0 / dx)] - z[0]) / 11.0 for z in zs)]
    steps = n - base
    cuts, peeks = [0, steps - 7, steps], [steps - 7, 1234, steps - 500]  # unsorted, one on a cut
    got = _iri_numba.sums_many(zs, x0s, base, dx, cuts, peeks)
    assert got.shape == (9, 2 + 3)
    np.testing.assert_array_equal(got[:, :2], _iri_numba.sums_many(zs, x0s, base, dx, cuts))
    for k, p in enumerate(peeks):
        alone = _iri_numba.sums_many(zs, x0s, base, dx, [0, p])[:, 0]
        if n == 3000:  # one running sum, stopped at p or read on its way: the same additions
            np.testing.assert_array_equal(got[:, 2 + k], alone)
        np.testing.assert_allclose(got[:, 2 + k], alone, rtol=1e-13)
    ref = reference_slopes(zs[3], dx)
    np.testing.assert_allclose(got[3, 2:], [ref[:p].sum() for p in peeks], rtol=1e-12)
    with pytest.raises(ValueError, match="first piece"):
        _iri_numba.sums_many(zs, x0s, base, dx, [0, 100, steps], [200])


def test_iri_values_to_stations_are_the_iri_over_each_stretch():
    # _iri_values(..., to=...): the IRIs from the start to each station, from the run of
    # the whole profiles' (numba and numpy backends alike), as iri(over=...) gives them
    from vbictl.profiles import roughness

    rng = np.random.default_rng(8)
    profiles = [Profile(np.cumsum(rng.normal(0, 5e-4, 1600)), dx=0.05) for _ in range(3)]
    whole, part = roughness._iri_values(profiles, unit="in/mi", to=[30.0, 60.0])
    assert part.shape == (3, 2)
    for p, w, row in zip(profiles, whole, part, strict=True):
        assert w == iri(p, unit="in/mi").value  # the scaling's value keeps its bits
        for e, value in zip((30.0, 60.0), row):
            assert value == pytest.approx(iri(p, over=(0.0, e), unit="in/mi").value,
                                          rel=1e-13)
    with pytest.raises(ValueError, match="within over"):
        roughness._iri_values(profiles, over=(0.0, 40.0), to=[50.0])
    run, steps, _, end = roughness._simulate(profiles, start=None, init="e1926",
                                             moving_average=True, backend="numpy")
    ends = [roughness._count_range(steps, (None, e), end)[1] for e in (30.0, 60.0)]
    sums = run.sums([0, steps.n], ends)  # the numpy filter's peeks
    np.testing.assert_allclose(sums[:, 1:] / np.array(ends) * roughness._unit_factor("in/mi"),
                               part, rtol=1e-12)


@pytest.mark.parametrize("backend", ["numpy", "auto"])
@pytest.mark.parametrize("start", [None, 1.0])
def test_rows_of_one_block_are_filtered_as_their_own_copies(backend, start):
    # a Monte Carlo chunk's roads are rows of one array, filtered end to end without being
    # copied (start None: the block itself; 1 m on: its columns, copied as the list was):
    # the same bits as the same profiles with samples of their own
    from vbictl.profiles import iso8608, roughness

    rows = iso8608._iso8608_profiles(60.0, 0.05, np.array([[5, k, 2000] for k in range(11)],
                                                          dtype=np.uint32), [None] * 11, gd0=1e-4)
    assert np.shares_memory(roughness._check_tracks(rows)[0], rows[0]._rows[0])  # no copy
    alone = [p._detached() for p in rows]
    assert all(p._rows is None for p in alone)
    for got, ref in zip(roughness._iri_values(rows, start=start, to=[30.0]),
                        roughness._iri_values(alone, start=start, to=[30.0])):
        np.testing.assert_array_equal(got, ref)
    run, steps, _, _ = roughness._simulate(rows, start=start, init="e1926", moving_average=True,
                                           backend=backend)
    ref, _, _, _ = roughness._simulate(alone, start=start, init="e1926", moving_average=True,
                                       backend=backend)
    np.testing.assert_array_equal(run.sums([0, steps.n]), ref.sums([0, steps.n]))
    np.testing.assert_array_equal(run.x0, ref.x0)  # the initial slopes, vectorised
    # a profile whose elevation is assigned since is read from its samples, not its row
    rows[3].elevation = 2 * rows[3].elevation
    doubled = Profile(rows[3].elevation, rows[3].dx)
    assert roughness._iri_values(rows, start=start)[3] == roughness._iri_values(
        [doubled], start=start)[0]
    assert iri(rows[3], start=start, backend=backend).value == iri(
        doubled, start=start, backend=backend).value


@needs_numba
def test_a_generated_profiles_row_reaches_the_kernels_as_any_profiles_samples():
    # a generated profile's samples are a row of its synthesis' writeable block: the
    # one-track kernels get them read-only, as every profile's, so that they are compiled
    # (and cached) for one type of array, not two (a writeable row compiled another, ~2 s)
    from vbictl.profiles import _iri_numba

    p = vb.iso8608_profile(4000.0, 0.05, road_class="C", seed=1)  # a long track: 8 lanes
    assert p._rows is not None and p._rows[0].flags.writeable
    iri(p, backend="numba")
    continuous_iri(p, 100.0, backend="numba")
    # (lanes, write, exact): the one-track kernels, not sums_many's side-by-side ones
    types = {str(sig[0]) for (lanes, _, exact), kernel in _iri_numba._KERNELS.items()
             if lanes > 1 and not exact for sig in kernel.signatures}
    assert types == {"readonly array(float64, 1d, C)"}


@needs_numba
def test_lane_layout_invariants():
    from vbictl.profiles._iri_numba import LANES, layout

    warm = 1424
    for steps in [1, 100, 2 * warm - 1, 2 * warm, 2 * warm + 1, 3001, 9999, 12345, 10 ** 6 + 7]:
        lanes, T, starts, counted = layout(steps, warm)
        assert lanes in (1, LANES)
        assert counted[0] == 0 and counted[-1] == steps
        assert all(a < b for a, b in zip(counted[:-1], counted[1:], strict=True))
        assert all(a < b for a, b in zip(starts[:-1], starts[1:], strict=True))
        for j in range(lanes):
            # each lane counts only steps it runs, after a full warm-up (lane 0: none needed)
            assert starts[j] >= 0 and starts[j] + T <= steps
            assert starts[j] <= counted[j] and counted[j + 1] <= starts[j] + T
            assert j == 0 or counted[j] - starts[j] >= warm
        assert (lanes == 1) == (steps < 2 * warm)


@needs_numba
def test_backends_agree_on_a_long_network_profile():
    # 20 km at the shared ERD spacing: every entry point, numba against numpy
    dx = 0.2069167 * ft
    rng = np.random.default_rng(5)
    n = int(20000 / dx)
    left = Profile(np.cumsum(rng.normal(0, 2e-4, n)), dx=dx)
    right = Profile(np.cumsum(rng.normal(0, 2e-4, n)), dx=dx)
    for fn, args, kw in [(iri, (left,), {"segment_length": 0.1 * mile}),
                         (mri, (left, right), {"segment_length": 0.1 * mile, "start": 33.0}),
                         (hri, (left, right), {"over": (500.0, None)})]:
        a, b = fn(*args, backend="numpy", **kw), fn(*args, backend="numba", **kw)
        assert b.value == pytest.approx(a.value, rel=1e-12)
        np.testing.assert_allclose(b.segments["iri"], a.segments["iri"], rtol=1e-12)
    a = continuous_iri(left, 25 * ft, backend="numpy")["iri"].to_numpy()
    b = continuous_iri(left, 25 * ft, backend="numba")["iri"].to_numpy()
    # windows of 25 ft: differences of a running sum over 20 km, so absolute
    # agreement relative to the typical value
    assert np.abs(a - b).max() <= 1e-11 * a.mean()


def test_spacing_too_coarse_for_the_initial_slope():
    # E1926 takes the slope to the sample nearest 11 m: round(11/dx) = 0 from dx = 22 m,
    # which was reported as a profile too short ("needs 30 m ..., the profile has 2970 m")
    p = Profile(np.zeros(100), dx=30.0)
    with pytest.raises(ValueError, match=r"needs dx <= 22 m; got dx = 30 m"):
        iri(p)
    assert iri(p, init="getpi").value == 0.0  # getpi spans at least one interval


def test_backend_choice(monkeypatch):
    from vbictl import _backend

    p = sinusoid(0.002, 10.0, 200.0, 0.05)
    with pytest.raises(ValueError, match="backend must be one of"):
        iri(p, backend="gpu")
    monkeypatch.setattr(_backend, "_NUMBA", False)
    with pytest.raises(ImportError, match=r"vbictl\[fast\]"):
        iri(p, backend="numba")
    assert iri(p, backend="auto").value == pytest.approx(iri(p, backend="numpy").value, rel=0)


# -- closed forms ----------------------------------------------------------------------
def golden_car_slope_response(wavelength):
    """|H(j 2 pi V / lambda)| from profile slope to x3 - x1, from the GoldenCar system.

    The slope-state model shares the elevation model's matrices (differentiate the
    LTI equations with respect to distance), so H is the transfer function from the
    contact elevation ``zc`` to the suspension deflection ``zu - zs``; equivalently
    the elevation-to-deflection-rate function divided by ``j omega``.
    """
    sys = GoldenCar(inputs=("zc", "zc_dot"))  # no tyre damping: zc_dot's column is zero
    deflection = ct.ss(sys.A, sys.B[:, [0]], np.array([[-1.0, 0.0, 1.0, 0.0]]), 0.0)
    omega = 2 * np.pi * GOLDEN_CAR["speed"] / wavelength
    return abs(complex(deflection(1j * omega)))


@pytest.mark.parametrize("wavelength", [1.5, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 30.0])
def test_sinusoid_closed_form(wavelength):
    # IRI of A sin(2 pi x / lambda): slope amplitude 2 pi A / lambda, times the car's
    # gain, times the 250 mm moving average's sinc(pi b / lambda), times mean|sin| = 2/pi.
    amplitude, dx, b = 0.002, 0.025, 0.25  # dx divides b: 10 samples
    periods = int(np.ceil(400 / wavelength))
    p = sinusoid(amplitude, wavelength, 60 + periods * wavelength, dx)
    u = np.pi * b / wavelength
    expected = (2 / np.pi) * (2 * np.pi * amplitude / wavelength) \
        * golden_car_slope_response(wavelength) * np.sin(u) / u * 1000
    # skip 60 m of start transient, count whole periods; measured deviation <= 0.06 %
    got = iri(p, over=(60, 60 + periods * wavelength)).value
    assert got == pytest.approx(expected, rel=5e-3)


@pytest.mark.parametrize("init", IRI_INIT_OPTIONS)
@pytest.mark.parametrize("slope", [0.0, 0.01, -0.05, 0.2])
def test_straight_line_is_smooth(init, slope):
    # dx = 0.05 m puts a sample exactly 11 m ahead, so every initialisation starts
    # the car in its steady state on the grade (ASTM's nominal 11 m denominator is
    # then exact too); the result is zero to rounding
    p = Profile(3.0 + slope * np.arange(0.0, 200.0, 0.05), dx=0.05)
    assert iri(p, init=init).value == pytest.approx(0.0, abs=1e-9)


def test_linear_in_amplitude():
    rng = np.random.default_rng(1)
    p = Profile(np.cumsum(rng.normal(0, 1e-3, 4000)), dx=0.05)
    base = iri(p).value
    for factor in (0.1, 3.0, 250.0):
        assert iri(p.scale(factor)).value == pytest.approx(factor * base, rel=1e-12)


def test_units():
    p = sinusoid(0.003, 7.0, 200.0, 0.05)
    si, us = iri(p).value, iri(p, unit="in/mi").value
    assert us == pytest.approx(float(iri_to_in_per_mi(si)), rel=1e-12)
    assert us == pytest.approx(63.36 * si, rel=1e-12)


# -- real data -------------------------------------------------------------------------
def test_basic_erd_matches_stored_iri(shared_data):
    # the header's IRILWP/IRIRWP (183, 163 in/mi) are rounded to whole in/mi;
    # measured 183.22 / 162.95 with e1926 and the 250 mm moving average (4 samples of
    # 0.2069 ft); without the moving average 187.1 / 166.4, which would not round
    left, right = read_erd(shared_data / "erd" / "basic.erd")
    stored = (int(left.metadata["header"]["IRILWP"]), int(left.metadata["header"]["IRIRWP"]))
    for init in IRI_INIT_OPTIONS:
        r = mri(left, right, init=init, unit="in/mi")
        assert (round(r.tracks["left"]), round(r.tracks["right"])) == stored
        assert abs(r.tracks["left"] - stored[0]) < 0.5 and abs(r.tracks["right"] - stored[1]) < 0.5
    raw = mri(left, right, moving_average=False, unit="in/mi")
    assert round(raw.tracks["left"]) != stored[0]


ISO_IRI_FILES = ["ISO_IRI50-w2_1.csv", "ISO_IRI100-w2_1.csv", "ISO_IRI150-w1.5_1.csv",
                 "ISO_IRI200-w3_1.csv", "ISO_IRI400-w2_1.csv"]


@pytest.mark.parametrize("name", ISO_IRI_FILES)
def test_iso_iri_files(shared_data, name):
    # README: scaled to the IRI in the name (in/mi), counted after the first 100 ft
    # with the simulation started at 0. Measured deviations: +0.09, -0.09, -0.19,
    # -0.69, +0.18 % (in file order above). The generator scaled with its own (MATLAB)
    # IRI code, not this one; the elevations are printed to 5 significant digits.
    # Counting from 0 instead, or dropping the moving average, misses by 2-8 %, so a
    # 1 % tolerance still pins down the convention.
    p = read_profile_csv(shared_data / "iso-iri" / name)
    target = float(re.search(r"IRI(\d+(?:\.\d+)?)-", name).group(1))
    got = iri(p, start=0, over=(100 * ft, p.end), unit="in/mi").value
    assert got == pytest.approx(target, rel=0.01)


# -- segments, over, start ---------------------------------------------------------------
@pytest.fixture(scope="module")
def rough():
    rng = np.random.default_rng(3)
    return Profile(np.cumsum(rng.normal(0, 2e-3, 20000)) * 0.1, dx=0.08, start=12.0, name="R")


def test_segments_carry_state_and_average_to_overall(rough):
    r = iri(rough, segment_length=100.0)
    seg = r.segments
    assert list(seg.columns[:3]) == ["start", "end", "iri"]
    # length-weighted mean of the segments is the overall value (same steps, same state)
    weighted = np.sum(seg["iri"] * (seg["end"] - seg["start"])) / np.sum(seg["end"] - seg["start"])
    assert weighted == pytest.approx(r.value, rel=1e-12)
    np.testing.assert_allclose(seg["end"] - seg["start"], seg["length"])
    # state carried across: each segment equals counting only its range of one run
    for _, row in seg.iloc[[0, 3, -1]].iterrows():
        assert iri(rough, over=(row.start, row.end)).value == pytest.approx(row.iri, rel=1e-12)
    # a restarted simulation would differ: segment 4 is not the IRI of its slice alone
    s3 = seg.iloc[3]
    assert iri(rough.slice(s3.start, s3.end + 0.24)).value != pytest.approx(s3.iri, rel=1e-6)
    # the last segment is partial and reported, not dropped
    assert seg["partial"].tolist() == [False] * (len(seg) - 1) + [True]
    assert seg["end"].iloc[-1] == pytest.approx(r.end)
    assert r.end == pytest.approx(rough.end - 2 * rough.dx)  # 3-sample moving average
    assert seg["start"].iloc[0] == rough.start


def test_whole_segments_are_not_partial():
    # 200 m in 50 m segments: four full segments. The moving average's look-ahead
    # leaves the last (k - 1) dx = 0.2 m uncounted; that does not make a segment partial.
    rng = np.random.default_rng(4)
    p = Profile(np.cumsum(rng.normal(0, 1e-3, 4001)), dx=0.05)
    seg = iri(p, segment_length=50.0).segments
    assert len(seg) == 4 and not seg["partial"].any()
    assert seg["end"].iloc[-1] == pytest.approx(200.0 - 4 * 0.05)
    assert iri(p, segment_length=60.0).segments["partial"].tolist() == [False] * 3 + [True]


def test_start_and_over(rough):
    s = 500.0
    a = iri(rough, start=s)
    assert a.start == pytest.approx(s) and a.value == pytest.approx(
        iri(rough.slice(s, None)).value, rel=1e-12)
    # a start between samples begins at the next sample
    assert iri(rough, start=s + 0.01).start == pytest.approx(s + 0.08)
    b = iri(rough, start=s, over=(700.0, 900.0), segment_length=50.0)
    assert (b.start, b.counted_from, b.end) == pytest.approx((s, 700.0, 900.0))
    assert b.segments["start"].iloc[0] == pytest.approx(700.0)
    assert b.segments["end"].iloc[-1] == pytest.approx(900.0)
    assert not b.segments["partial"].any()
    with pytest.raises(ValueError, match="over"):
        iri(rough, start=s, over=(100.0, 900.0))
    with pytest.raises(ValueError, match="over"):
        iri(rough, over=(100.0, rough.end + 1.0))
    with pytest.raises(ValueError, match="start must be in"):
        iri(rough, start=rough.start - 1.0)


def test_mri_hri(rough):
    other = Profile(np.roll(rough.elevation, 500), rough.dx, rough.start)
    m = mri(rough, other, segment_length=200.0, unit="in/mi")
    assert m.value == pytest.approx(0.5 * (iri(rough, unit="in/mi").value
                                           + iri(other, unit="in/mi").value), rel=1e-12)
    np.testing.assert_allclose(m.segments["iri"], 0.5 * (m.segments["left"] + m.segments["right"]))
    assert hri(rough, rough).value == pytest.approx(iri(rough).value, rel=1e-12)
    assert hri(rough, rough.scale(-1.0)).value == pytest.approx(0.0, abs=1e-12)
    assert hri(rough, other).value < m.value  # averaging tracks removes roll
    with pytest.raises(ValueError, match="share stations"):
        mri(rough, rough.slice(20.0, None))


def test_continuous_iri(rough):
    base = 25 * ft
    df = continuous_iri(rough, base, unit="in/mi")
    m = round(base / rough.dx)
    assert len(df) == len(rough) - 3 - m + 1 and df.attrs["unit"] == "in/mi"
    np.testing.assert_allclose(df["end"] - df["start"], m * rough.dx)
    for i in (0, 1234, len(df) - 1):
        row = df.iloc[i]
        ref = iri(rough, over=(row.start, row.end), unit="in/mi").value
        assert row.iri == pytest.approx(ref, rel=1e-9)
    assert df["iri"].mean() == pytest.approx(iri(rough, unit="in/mi").value, rel=0.05)
    with pytest.raises(ValueError, match="base_length"):
        continuous_iri(rough, 10 * mile)


@pytest.mark.parametrize("kwargs, err, match", [
    ({"unit": "mm/m"}, ValueError, "unit"),
    ({"init": "zero"}, ValueError, "init"),
    ({"moving_average": "yes"}, TypeError, "moving_average"),
    ({"segment_length": -1.0}, ValueError, "segment_length"),
    ({"over": 5.0}, TypeError, "over"),
])
def test_bad_arguments(rough, kwargs, err, match):
    with pytest.raises(err, match=match):
        iri(rough, **kwargs)


def test_short_profiles():
    with pytest.raises(ValueError, match="11 m"):
        iri(Profile(np.zeros(50), dx=0.1))
    with pytest.raises(TypeError, match="Profile"):
        iri(np.zeros(500))


def test_over_accepts_open_ends():
    # over=(x0, None) counts to the profile's end, (None, x1) from the simulation start.
    x = np.arange(0, 300.0, 0.25)
    p = Profile(0.003 * np.sin(2 * np.pi * x / 12.0), dx=0.25)
    closed = iri(p, over=(30.0, p.end)).value
    assert iri(p, over=(30.0, None)).value == closed
    assert iri(p, over=(None, 200.0)).value == iri(p, over=(0.0, 200.0)).value


@needs_numba
def test_slp_switch_is_restored(monkeypatch):
    # the IRI kernel compiles with numba's SLP vectorizer on; numba's setting is restored
    # afterwards, also after an error, and a numba without the setting is left alone
    from numba.core import config

    from vbictl._numba_codegen import slp_vectorized

    monkeypatch.setattr(config, "SLP_VECTORIZE", 0)
    with pytest.raises(RuntimeError), slp_vectorized():
        assert config.SLP_VECTORIZE == 1
        raise RuntimeError
    assert config.SLP_VECTORIZE == 0
    monkeypatch.delattr(config, "SLP_VECTORIZE")
    with slp_vectorized():
        assert not hasattr(config, "SLP_VECTORIZE")


def test_result_plot_shows_each_segment_and_the_index():
    import matplotlib.pyplot as plt

    p = sinusoid(0.002, 5.0, 260.0, 0.05)
    res = iri(p, segment_length=100.0)
    cplt = res.plot(distance_unit="ft")
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (1, 1)
    steps, overall = cplt.lines[0, 0]
    seg = res.segments
    # one level per segment from its start to its end (a step drawn "post")
    np.testing.assert_allclose(steps.get_xdata(), np.r_[seg["start"], seg["end"].iloc[-1]] / ft)
    np.testing.assert_allclose(steps.get_ydata()[:-1], seg["iri"])
    assert overall.get_ydata().tolist() == [res.value, res.value]
    assert cplt.axes[0, 0].get_ylabel() == "IRI (m/km)"
    both = mri(p, p.scale(1.5), segment_length=100.0).plot()
    assert len(both.lines[0, 0]) == 4          # MRI, left, right, overall
    plt.close("all")
