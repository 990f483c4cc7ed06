"""Sweeps and Monte Carlo: every cell equals a direct crossing, dask and resume are exact."""

import pickle
from dataclasses import fields, replace

import numpy as np
import pytest
import xarray as xr

import vbictl as vb
from vbictl import studies
from vbictl.studies import Scenario, monte_carlo, summarize, sweep

# A short bridge and approach keep the crossings quick.
SMALL = Scenario(span=20.0, approach=8.0, bridge_mass=6e4, vehicle_mass=4e3, speed=18.0,
                 iri=150.0, waviness=2.0, profile_dx=0.1)
DT = 1 / 250


def test_sweep_cells_equal_direct_crossings():
    grid = {"bridge_frequency": [3.0, 4.5], "vehicle_mass": [2e3, 6e3],
            "vehicle_damping": [0.05, 0.2]}
    ds = sweep(grid, SMALL, dt=DT)
    assert ds["daf"].dims == ("bridge_frequency", "vehicle_mass", "vehicle_damping")
    assert ds["daf"].attrs["static"] == "model" and ds["max_contact_force"].attrs["units"] == "N"
    for f in grid["bridge_frequency"]:
        for m in grid["vehicle_mass"]:
            for z in grid["vehicle_damping"]:
                bridge, vehicle, profile, speed, start = SMALL.build(
                    bridge_frequency=f, vehicle_mass=m, vehicle_damping=z)
                one = vb.crossing_response(bridge, vehicle, profile, speed, bridge_start=start,
                                           dt=DT)
                cell = ds.sel(bridge_frequency=f, vehicle_mass=m, vehicle_damping=z)
                # same speed and dt: the batch and the single run share their grid exactly
                assert float(cell["daf"]) == pytest.approx(one.daf(), rel=1e-10)
                assert float(cell["max_contact_force"]) == pytest.approx(
                    one.max_contact_force, rel=1e-10)
                assert bool(cell["lift_off"]) == one.lift_off
                assert float(cell["im"]) == pytest.approx(one.daf() - 1, rel=1e-9)
    # IRI of the road crossed (approach + span), in m/km; the profile was scaled to 150 in/mi
    # over its whole length, so the crossed part is near, not exactly at, 150/63.36 m/km
    iri = float(ds["profile_iri"].isel(bridge_frequency=0, vehicle_mass=0, vehicle_damping=0))
    profile = SMALL.build()[2]
    assert iri == pytest.approx(vb.iri(profile, start=0.0, over=(0.0, 28.0)).value, rel=1e-12)


def test_power_at_the_bridge_critical_spatial_frequency():
    # The notes' parameter 1: the crossed road's PSD at n = f_b / v, per cell, equal to
    # power_at on that road (same Welch defaults); it scales with IRI^2 for one phase set.
    grid = {"bridge_frequency": [3.0, 4.5], "speed": [12.0, 18.0], "iri": [75.0, 150.0]}
    ds = sweep(grid, SMALL, dt=DT)
    assert ds["critical_power"].attrs["units"] == "m^3"
    for f in grid["bridge_frequency"]:
        for v in grid["speed"]:
            profile = SMALL.build(iri=150.0)[2]
            road = profile.slice(0.0, 28.0)   # approach 8 m + span 20 m
            want = vb.power_at(road, spatial_frequency=f / v)
            got = float(ds["critical_power"].sel(bridge_frequency=f, speed=v, iri=150.0))
            assert got == pytest.approx(want, rel=1e-12)
    # the generated profile is scaled to the IRI over its whole length: power goes as IRI^2
    ratio = ds["critical_power"].sel(iri=150.0) / ds["critical_power"].sel(iri=75.0)
    np.testing.assert_allclose(ratio, 4.0, rtol=1e-9)
    smooth = sweep({"speed": [15.0]}, Scenario(span=20.0, approach=8.0, iri=None), dt=DT)
    assert float(smooth["critical_power"][0]) == 0.0
    # a road too short for a PSD bin at n: NaN, not an error
    short = sweep({"speed": [40.0]}, replace(SMALL, span=10.0, approach=2.0), dt=DT)
    assert np.isnan(float(short["critical_power"][0]))


def test_power_at_of_many_rows_equals_each_spectrums_own():
    # the study's look-up of a batch of Welch rows equals ProfileSpectrum.at of each row
    # (log-log linear, 1e-12), at grid values, between them and at the ends; NaN outside
    # the band, and, in a batch with a row holding zeros, that row's own positive values
    from vbictl.profiles.spectral import ProfileSpectrum
    from vbictl.studies import _power_at

    rng = np.random.default_rng(5)
    freq = np.linspace(0.0, 4.0, 41)
    psd = np.exp(rng.normal(size=(3, 41)))
    rows = np.array([0, 1, 1, 2, 0, 2, 1])
    n = np.array([0.1, 0.1, 0.25, 1.7, 3.95, 4.0, 5.0])
    for psds in (psd, np.where(np.arange(41) % 7 == 3, 0.0, psd) * [[1], [0], [1]]
                 + [[0], [1], [0]] * psd):
        got = _power_at((freq, psds), rows, n)
        for g, r, q in zip(got, rows, n):
            spectrum = ProfileSpectrum(n=freq, psd=psds[r])
            if q > 4.0:
                assert np.isnan(g)
            else:
                assert g == pytest.approx(float(spectrum.at(q)), rel=1e-12)
    assert np.isnan(_power_at(None, rows, n)).all()


def test_sweep_over_speed_iri_waviness_realisation_and_offset():
    grid = {"speed": [12.0, 20.0], "iri": [80.0, 160.0], "waviness": [2.0, 3.0],
            "realisation": [0, 1], "offset": [0.0, 3.0]}
    ds = sweep(grid, SMALL, dt=DT, chunk_size=7)
    assert ds["daf"].shape == (2, 2, 2, 2, 2)
    # DAF - 1 scales with the profile amplitude only approximately (the smooth-road part
    # stays), but the dynamic contact force is exactly linear in the IRI for one phase set
    w = ds.sel(speed=12.0, waviness=2.0, realisation=0, offset=0.0)
    weight = SMALL.build()[1].weight
    low, high = (float(w["max_contact_force"].sel(iri=i)) - weight for i in (80.0, 160.0))
    assert high > low > 0
    # different realisations and offsets really are different profiles
    assert not np.isclose(float(ds["daf"][0, 0, 0, 0, 0]), float(ds["daf"][0, 0, 0, 1, 0]))
    assert not np.isclose(float(ds["daf"][0, 0, 0, 0, 0]), float(ds["daf"][0, 0, 0, 0, 1]))


def test_sweep_saves_and_reopens(tmp_path):
    ds = sweep({"bridge_frequency": [2.0, 3.0]}, SMALL, dt=DT)
    path = tmp_path / "study.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        xr.testing.assert_identical(back.load(), ds)


def test_resume_after_interruption_is_identical(tmp_path, monkeypatch):
    grid = {"bridge_frequency": [2.0, 3.0, 4.0], "vehicle_mass": [2e3, 5e3]}
    whole = sweep(grid, SMALL, dt=DT, chunk_size=2)
    real = studies._run_chunk
    calls = []

    def dies_after_two(*args, **kwargs):
        if len(calls) == 2:
            raise KeyboardInterrupt("injected")
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(studies, "_run_chunk", dies_after_two)
    with pytest.raises(KeyboardInterrupt):
        sweep(grid, SMALL, dt=DT, chunk_size=2, checkpoint=tmp_path)
    assert len(list(tmp_path.glob("chunk-*.npz"))) == 2
    counted = []

    def counting(*args, **kwargs):
        counted.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(studies, "_run_chunk", counting)
    resumed = sweep(grid, SMALL, dt=DT, chunk_size=2, checkpoint=tmp_path)
    assert len(counted) == 1  # only the missing third chunk
    xr.testing.assert_identical(resumed, whole)
    # resumed without a chunk size: the checkpoint's own, whatever today's default
    again = sweep(grid, SMALL, dt=DT, checkpoint=tmp_path)
    assert len(counted) == 1  # nothing recomputed
    xr.testing.assert_identical(again, whole)
    with pytest.raises(ValueError, match="different sweep"):
        sweep({"bridge_frequency": [2.0]}, SMALL, dt=DT, chunk_size=2, checkpoint=tmp_path)


def test_a_chunk_runs_with_the_cyclic_collector_paused_and_restores_it(monkeypatch):
    # The collector's full passes over the process (~180 ms each at 2.4e5 objects) were 9 %
    # of a 20,000-sample Monte Carlo: a chunk's objects die by reference counting, so it
    # runs paused, and the collector is left as the caller had it, also after an error.
    import gc

    real = studies._chunk_metrics
    seen = []

    def spy(*args, **kwargs):
        seen.append(gc.isenabled())
        return real(*args, **kwargs)

    monkeypatch.setattr(studies, "_chunk_metrics", spy)
    was = gc.isenabled()
    try:
        gc.enable()
        sweep({"bridge_frequency": [2.0, 3.0]}, SMALL, dt=DT, chunk_size=1)
        assert seen == [False, False] and gc.isenabled()
        gc.disable()  # a caller's own choice stays
        sweep({"bridge_frequency": [2.0]}, SMALL, dt=DT)
        assert not gc.isenabled()
        gc.enable()

        def fails(*args, **kwargs):
            raise RuntimeError("injected")

        monkeypatch.setattr(studies, "_chunk_metrics", fails)
        with pytest.raises(RuntimeError, match="injected"):
            sweep({"bridge_frequency": [2.0]}, SMALL, dt=DT)
        assert gc.isenabled()
    finally:
        (gc.enable if was else gc.disable)()


def test_checkpoint_is_keyed_on_the_profile_content(tmp_path):
    # Once: two measured profiles of one name and length had the same repr, so the second
    # sweep got the first one's DAFs back from the checkpoint. The identity is the samples.
    base = vb.iso8608_profile(40.0, 0.1, road_class="C", seed=1, name="measured")
    other = vb.Profile(3.0 * base.elevation, base.dx, name="measured")
    grid = {"bridge_frequency": [3.0, 4.0]}
    a = sweep(grid, Scenario(span=20.0, approach=8.0, profile=base), dt=DT,
              checkpoint=tmp_path / "ck")
    with pytest.raises(ValueError, match="different sweep"):
        sweep(grid, Scenario(span=20.0, approach=8.0, profile=other), dt=DT,
              checkpoint=tmp_path / "ck")
    fresh = sweep(grid, Scenario(span=20.0, approach=8.0, profile=other), dt=DT)
    assert not np.allclose(fresh["daf"], a["daf"])
    # and the same sweep again resumes from it, identically
    again = sweep(grid, Scenario(span=20.0, approach=8.0, profile=base), dt=DT,
                  checkpoint=tmp_path / "ck")
    xr.testing.assert_identical(again, a)


def test_checkpoint_refuses_corrupt_and_foreign_chunks(tmp_path):
    grid = {"bridge_frequency": [2.0, 3.0, 4.0]}
    sweep(grid, SMALL, dt=DT, chunk_size=1, checkpoint=tmp_path / "a")
    sweep({"bridge_frequency": [5.0, 6.0, 7.0]}, SMALL, dt=DT, chunk_size=1,
          checkpoint=tmp_path / "b")
    chunk = tmp_path / "a" / "chunk-000001.npz"
    chunk.write_bytes(chunk.read_bytes()[:40])  # truncated by a crash of the disk, say
    with pytest.raises(ValueError, match="chunk-000001.npz cannot be read"):
        sweep(grid, SMALL, dt=DT, chunk_size=1, checkpoint=tmp_path / "a")
    # a chunk of another sweep, copied in (or left over after its manifest was deleted)
    (tmp_path / "b" / "chunk-000001.npz").replace(chunk)
    with pytest.raises(ValueError, match="chunk-000001.npz belongs to a different sweep"):
        sweep(grid, SMALL, dt=DT, chunk_size=1, checkpoint=tmp_path / "a")
    (tmp_path / "a" / "manifest.json").write_text("{not json")
    with pytest.raises(ValueError, match="manifest.json is not readable"):
        sweep(grid, SMALL, dt=DT, chunk_size=1, checkpoint=tmp_path / "a")
    assert not list((tmp_path / "a").glob(".chunk-*"))  # no temporary file left behind


def test_a_cached_road_reports_the_crossed_iri_it_was_made_with():
    # A generated road's profile_iri comes from its scaling's own IRI run (the scale factor
    # times the raw road's); a chunk that found the road in the scenario's cache recomputed
    # it from the scaled road, 2e-15 away, so the value depended on the chunking (and on
    # which dask worker had made the road). Each chunk of one cell, after the first, finds
    # the road cached: the dataset equals one chunk of all cells, and a second run's.
    grid = {"bridge_frequency": [2.0, 3.0, 4.0], "speed": [15.0, 20.0]}
    whole = sweep(grid, SMALL, dt=DT, chunk_size=6)
    again = sweep(grid, SMALL, dt=DT, chunk_size=1)
    xr.testing.assert_identical(again, whole)
    s = replace(SMALL)
    first = sweep(grid, s, dt=DT)
    xr.testing.assert_identical(sweep(grid, s, dt=DT), first)


def test_dask_local_cluster_equals_in_process():
    distributed = pytest.importorskip("distributed")
    grid = {"bridge_frequency": [2.0, 3.0, 4.0], "speed": [15.0, 20.0]}
    local = sweep(grid, SMALL, dt=DT, chunk_size=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = sweep(grid, SMALL, dt=DT, chunk_size=2, client=client)
    xr.testing.assert_identical(remote, local)


def test_monte_carlo_is_seeded_and_reports_the_spread():
    a = monte_carlo(6, SMALL, vary=("phase", "offset"), offset_range=(0.0, 5.0), seed=11,
                    dt=DT)
    b = monte_carlo(6, SMALL, vary=("phase", "offset"), offset_range=(0.0, 5.0), seed=11,
                    dt=DT)
    xr.testing.assert_identical(a, b)
    assert a["daf"].dims == ("sample",) and a["realisation"].dims == ("sample",)
    table = summarize(a)
    assert table.loc["daf", "n"] == 6
    assert table.loc["daf", "max"] > table.loc["daf", "min"]  # phases matter (the notes)
    assert table.loc["daf", "std"] > 0
    assert 0.0 <= table.loc["im", "P(IM > 33%)"] <= 1.0
    assert table.loc["im", "P(IM > 33%)"] == pytest.approx(float((a["im"] > 0.33).mean()))
    # a sample equals the sweep cell with the same realisation and offset
    r, o = int(a["realisation"][2]), float(a["offset"][2])
    assert o == pytest.approx(round(o / SMALL.profile_dx) * SMALL.profile_dx, abs=1e-12)
    same = Scenario(**{**{f: getattr(SMALL, f) for f in Scenario.parameters()},
                       "max_offset": float(a["offset"].max())})
    cell = sweep({"realisation": [r], "offset": [o]}, same, dt=DT)
    assert float(cell["daf"].squeeze()) == pytest.approx(float(a["daf"][2]), rel=1e-10)


def test_bad_study_arguments():
    with pytest.raises(ValueError, match="unknown parameter"):
        sweep({"bridge_colour": [1, 2]}, SMALL)
    with pytest.raises(ValueError, match="non-empty"):
        sweep({"speed": []}, SMALL)
    with pytest.raises(ValueError, match="rough road"):
        monte_carlo(3, Scenario(span=20.0))
    with pytest.raises(ValueError, match="offset_range"):
        monte_carlo(3, SMALL, vary="offset")
    with pytest.raises(ValueError, match="n_samples"):
        monte_carlo(0, SMALL)


# A measured road stands in as a fixed profile: 601 samples, stations 0 to 60 m, so that the
# crossing (approach 8 m + span 20 m = 28 m) can move along it by up to 60 - 28 = 32 m
# (class B: the wheel stays on it).
FIXED_ROAD = vb.iso8608_profile(60.0, 0.1, road_class="B", seed=11)
FIXED = replace(SMALL, iri=None, profile=FIXED_ROAD)


def test_an_offset_shifts_a_fixed_profile_as_a_generated_one():
    # Once: a fixed profile ignored offset, every cell and sample crossing it unshifted. It
    # moves as a generated one does, shift(-offset) (the vehicle starts at its station
    # offset): each cell is the single crossing of the shifted road, on one grid (same dt)
    offsets = [0.0, 5.0, 10.0, 31.9]  # 31.9 m: the last station then is the span's end
    ds = sweep({"offset": offsets}, FIXED, dt=DT)
    bridge, vehicle, _, speed, start = FIXED.build()
    for off in offsets:
        road = FIXED_ROAD.shift(-off)
        one = vb.crossing_response(bridge, vehicle, road, speed, bridge_start=start, dt=DT)
        cell = ds.sel(offset=off)
        assert float(cell["daf"]) == pytest.approx(one.daf(), rel=1e-10)
        assert float(cell["max_contact_force"]) == pytest.approx(one.max_contact_force,
                                                                 rel=1e-10)
        assert float(cell["profile_iri"]) == pytest.approx(
            vb.iri(road, start=0.0, over=(0.0, 28.0)).value, rel=1e-12)
    assert len(set(ds["daf"].values.round(6))) == len(offsets)  # four roads, four DAFs
    # the sign a generated road is shifted with: its station 0 is the unshifted road's 5 m
    gen = replace(SMALL, max_offset=5.0)
    assert gen.build(offset=5.0)[2].elevation_at(0.0) == pytest.approx(
        float(gen.build()[2].elevation_at(5.0)), abs=1e-15)
    assert FIXED.build(offset=5.0)[2].elevation_at(0.0) == pytest.approx(
        float(FIXED_ROAD.elevation_at(5.0)), abs=1e-15)
    # the notes' "profile position" study on a measured road: a sample is the single
    # crossing of the road shifted by its drawn offset
    mc = monte_carlo(3, FIXED, vary="offset", offset_range=(0.0, 30.0), seed=2, dt=DT)
    # drawn as monte_carlo draws them: uniform in the range (no phases drawn first), on
    # the profile's 0.1 m sample grid
    assert mc["offset"].values.tolist() == pytest.approx(
        np.round(np.random.default_rng(2).uniform(0.0, 30.0, 3) / 0.1) * 0.1, abs=1e-12)
    for k in range(3):
        road = FIXED_ROAD.shift(-float(mc["offset"][k]))
        one = vb.crossing_response(bridge, vehicle, road, speed, bridge_start=start, dt=DT)
        assert float(mc["daf"][k]) == pytest.approx(one.daf(), rel=1e-10)
        # the stretches of the three grids are filtered together: each road's own values
        assert float(mc["profile_iri"][k]) == pytest.approx(
            vb.iri(road, start=0.0, over=(0.0, 28.0)).value, rel=1e-12)
        assert float(mc["critical_power"][k]) == pytest.approx(vb.power_at(
            road.slice(0.0, 28.0), spatial_frequency=bridge.frequencies[0] / speed), rel=1e-12)
    assert float(summarize(mc).loc["daf", "std"]) > 0


def test_an_offset_off_the_end_of_a_fixed_profile_is_named():
    # shifted by more than 60 - 28 = 32 m (FIXED_ROAD), the road ends before the span does:
    # the error names the offset and its range, not the engine's coverage of the shift
    with pytest.raises(ValueError, match=r"^offset=32\.5 m moves the fixed profile \(stations "
                       r"0 to 60 m\) off the crossing \(stations 0 to 28 m\): on it offset "
                       r"must be in \[0, 32\] m$"):
        sweep({"offset": [0.0, 32.5]}, FIXED, dt=DT)
    # a Monte Carlo's range is checked before anything is drawn or run
    with pytest.raises(ValueError, match=r"^offset_range=40 m moves .* offset_range must be in "
                       r"\[0, 32\] m$"):
        monte_carlo(3, FIXED, vary="offset", offset_range=(0.0, 40.0), seed=1)
    # a road starting at 5 m needs an offset of 5 m at least; one of 20 m none will do
    late = replace(FIXED, profile=FIXED_ROAD.shift(5.0))
    with pytest.raises(ValueError, match=r"offset=2 m .* offset must be in \[5, 37\] m$"):
        late.build(offset=2.0)
    short = replace(FIXED, profile=FIXED_ROAD.slice(0.0, 20.0))
    with pytest.raises(ValueError, match="no offset makes it cover the crossing"):
        short.build(offset=1.0)


def test_what_cannot_apply_to_a_fixed_profile_is_refused():
    # a fixed profile is crossed as given: the parameters of generated roads changed nothing
    # (a sweep over iri gave one DAF twice); each is refused, with what to do instead
    assert studies.GENERATED_ROAD_PARAMETERS == {"iri", "iri_unit", "waviness", "realisation",
                                                 "seed", "profile_dx", "max_offset"}
    for name, value in [("iri", 100.0), ("iri_unit", "m/km"), ("waviness", 3.0),
                        ("realisation", 1), ("seed", 3), ("profile_dx", 0.2),
                        ("max_offset", 5.0)]:
        with pytest.raises(ValueError, match=f"^{name} cannot apply to the scenario's fixed "
                           "profile .* vary offset to move it"):
            sweep({name: [value]}, FIXED, dt=DT)
        with pytest.raises(ValueError, match=f"^{name} cannot apply"):
            FIXED.build(**{name: value})
    with pytest.raises(ValueError, match=r"^iri, waviness cannot apply"):
        sweep({"waviness": [2.0], "speed": [15.0], "iri": [50.0]}, FIXED)
    # random phases are draws of generated roads; the default vary is ("phase",)
    for vary in ("phase", ("phase", "offset")):
        with pytest.raises(ValueError, match=r"monte_carlo with a fixed profile needs "
                           r"vary=\('offset',\)"):
            monte_carlo(3, FIXED, vary=vary, offset_range=(0.0, 5.0))
    with pytest.raises(ValueError, match=r"fixed profile and iri=100\.0: .* give iri=None"):
        sweep({"speed": [15.0]}, replace(FIXED, iri=100.0))
    with pytest.raises(ValueError, match=r"fixed profile and iri=100\.0"):
        replace(FIXED, iri=100.0).build()


def test_monte_carlo_argument_checks():
    with pytest.raises(ValueError, match=r"^vary needs at least one of 'phase', 'offset', "
                       r"got \(\)$"):
        monte_carlo(3, SMALL, vary=())
    with pytest.raises(ValueError, match=r"^offset_range=\(0, 10\) applies to vary='offset' "
                       r"only, got vary=\('phase',\)$"):
        monte_carlo(3, SMALL, offset_range=(0, 10))
    for bad in ((10,), (0, 5, 10), 10.0):
        with pytest.raises(ValueError, match=r"^offset_range must be a pair \(min, max\) in "
                           "m, got"):
            monte_carlo(3, SMALL, vary="offset", offset_range=bad)
    text = ("seed must be None, an int >= 0, a numpy.random.SeedSequence or a "
            "numpy.random.Generator, got ")
    with pytest.raises(TypeError, match=f"^{text}1.5$"):
        monte_carlo(3, SMALL, seed=1.5)
    with pytest.raises(TypeError, match=f"^{text}True$"):
        monte_carlo(3, SMALL, seed=True)
    with pytest.raises(ValueError, match=f"^{text}-1$"):
        monte_carlo(3, SMALL, seed=-1)
    # a Generator is a seed too (DESIGN.md 5): default_rng(4)'s draws are seed=4's
    a = monte_carlo(2, SMALL, seed=np.random.default_rng(4), dt=DT)
    b = monte_carlo(2, SMALL, seed=4, dt=DT)
    np.testing.assert_array_equal(a["realisation"], b["realisation"])
    np.testing.assert_array_equal(a["daf"], b["daf"])


def test_offset_only_monte_carlo_of_a_generated_road_keeps_its_realisation():
    # with vary=("offset",) a sample's cell no longer sets the realisation (a fixed profile
    # has none); a generated road's sample is still the scenario's own realisation, shifted:
    # the sweep cell of that offset (max_offset as the Monte Carlo sets it), to rounding
    s = replace(SMALL, realisation=3)
    mc = monte_carlo(3, s, vary="offset", offset_range=(0.0, 4.0), seed=5, dt=DT)
    assert mc["realisation"].values.tolist() == [3, 3, 3]
    same = replace(s, max_offset=float(mc["offset"].max()))
    cells = sweep({"offset": mc["offset"].values}, same, dt=DT)
    np.testing.assert_allclose(cells["daf"].values, mc["daf"].values, rtol=1e-12)


def test_grid_values_are_checked_and_named():
    # numpy took "fast" to float without the key, and True as 1 m/s
    with pytest.raises(TypeError, match=r"^grid\['speed'\] must be an array of real numbers, "
                       "got strings$"):
        sweep({"speed": ["fast"]}, SMALL)
    with pytest.raises(TypeError, match=r"^grid\['speed'\] must be an array of real numbers, "
                       "got booleans$"):
        sweep({"speed": [True]}, SMALL)
    with pytest.raises(ValueError, match=r"^grid\['vehicle_mass'\] must be finite; value "
                       r"np.float64\(nan\) at index 1$"):
        sweep({"vehicle_mass": [1e3, np.nan]}, SMALL)
    # numpy's SeedSequence said "expected non-negative integer", the generator "target"
    # and "dx": the cell's own parameter is named
    for name, value, message in [("seed", -1, "seed must be a whole number >= 0, got -1"),
                                 ("realisation", -1,
                                  "realisation must be a whole number >= 0, got -1"),
                                 ("iri", -50.0, r"iri must be > 0, got -50\.0"),
                                 ("profile_dx", 0.0, r"profile_dx must be > 0, got 0\.0")]:
        with pytest.raises(ValueError, match=f"^{message}$"):
            sweep({name: [value]}, SMALL)
    # words where words are meant, and iri None (a smooth road: IRI 0) among numbers
    ds = sweep({"iri": [None, 150.0], "start": ["slope"]}, SMALL, dt=DT)
    assert float(ds["profile_iri"][0, 0]) == 0.0 and float(ds["profile_iri"][1, 0]) > 0


def test_generated_profiles_are_cached_within_bounds():
    # Once: the scenario kept every generated profile, one per Monte Carlo realisation
    # (24 KB a sample: 3 GB at 10^5); it keeps the most recently used PROFILE_CACHE.
    s = Scenario(span=20.0, approach=8.0, iri=100.0, profile_dx=0.5)
    first = s.build(realisation=0)[2]
    for r in range(1, studies.PROFILE_CACHE + 20):
        s.build(realisation=r)
    assert len(s._cache) == studies.PROFILE_CACHE
    again = s.build(realisation=0)[2]  # evicted, generated again: the same road
    np.testing.assert_array_equal(again.elevation, first.elevation)
    assert s.build(realisation=0)[2] is again  # and now cached (a row that is its block)


def test_the_cache_holds_rows_not_the_blocks_they_were_made_in():
    # A chunk's realisations are rows of one block (scaled in one product, read by the
    # engine and the PSD as views of it); the cache keeps its last PROFILE_CACHE profiles
    # with samples of their own, so it holds 64 rows, not 64 chunks' blocks.
    s = Scenario(span=20.0, approach=8.0, iri=100.0, profile_dx=0.5)
    cells = [{"realisation": r} for r in range(3 * studies.PROFILE_CACHE)]
    roads = [m[2] for m in s._build_many(cells)]
    block = roads[0]._rows[0]
    assert all(p._rows[0] is block for p in roads)  # one block, a row each
    assert np.shares_memory(studies._stacked(roads), block)  # read without a copy
    assert len(s._cache) == studies.PROFILE_CACHE
    for key, p in s._cache.items():  # key[3]: the realisation (Scenario._key)
        assert p._rows is None and p.elevation.base is None  # its own samples
        np.testing.assert_array_equal(p.elevation, roads[key[3]].elevation)
    assert pickle.loads(pickle.dumps(roads[0])).__dict__.keys() == {
        "elevation", "dx", "start", "name", "metadata"}  # a pickled row: its samples alone


def test_the_crossed_iri_comes_from_the_scaling_run(monkeypatch):
    # a generated road is scaled by its IRI over the whole profile and reports the IRI of
    # the stretch crossed (station 0 to the span's end): both from one run of the filter,
    # the second the iri() of that stretch to rounding; a shifted road has its own run
    from vbictl.profiles import roughness

    calls = []
    values = roughness._iri_values

    def spy(*args, **kwargs):
        calls.append(kwargs.get("to"))
        return values(*args, **kwargs)

    monkeypatch.setattr(roughness, "_iri_values", spy)
    s = Scenario(span=20.0, approach=8.0, iri=100.0, profile_dx=0.5)
    ds = monte_carlo(5, s, seed=2, dt=DT)
    assert calls == [[28.0]]  # one run: the chunk's five roads, scaled and crossed
    for k in range(5):
        road = s.build(realisation=int(ds["realisation"][k]))[2]
        assert float(ds["profile_iri"][k]) == pytest.approx(
            vb.iri(road, start=0.0, over=(0.0, 28.0)).value, rel=1e-12)
    calls.clear()
    shifted = monte_carlo(3, s, vary=("phase", "offset"), offset_range=(1.0, 2.0), seed=2,
                          dt=DT)
    # scaled in one run, then the shifted roads (a start each) crossed in one more: their
    # stretches filtered together (one run a road was 1.1 ms a sample)
    assert calls == [[28.0], None]
    k = 1
    road = s.build(realisation=int(shifted["realisation"][k]),
                   offset=float(shifted["offset"][k]), max_offset=2.0)[2]
    assert float(shifted["profile_iri"][k]) == pytest.approx(
        vb.iri(road, start=0.0, over=(0.0, 28.0)).value, rel=1e-12)


def test_a_realisation_shared_by_cells_is_generated_once(monkeypatch):
    # cells of a sweep share a realisation: one synthesis for the whole sweep, whatever
    # its chunks (each chunk's cells once took the cached road out and made it again)
    s = Scenario(span=20.0, approach=8.0, iri=100.0, profile_dx=0.5)
    made = []
    generate = Scenario._generate

    def spy(self, ps, keys, crossed=None):
        made.extend(keys)
        return generate(self, ps, keys, crossed)

    monkeypatch.setattr(Scenario, "_generate", spy)
    ds = sweep({"speed": np.linspace(10.0, 20.0, 12), "realisation": [0, 1]}, s, dt=DT,
               chunk_size=8)
    assert len(made) == 2 and len(set(made)) == 2
    assert ds["daf"].shape == (12, 2) and np.isfinite(ds["daf"]).all()


def test_the_road_depends_on_the_road_parameters_only():
    # cells that set none of ROAD_PARAMETERS take the scenario's own road without a key of
    # their own: for a cell setting any one field, the road must be that of a scenario
    # holding the value as its own (which keys its road from all its fields)
    s = Scenario(span=20.0, approach=8.0, iri=100.0, profile_dx=0.5, max_offset=1.0)

    def road(profile):
        return None if profile is None else (profile.start, len(profile),
                                             profile.elevation[:50].tolist())

    for f in fields(Scenario):
        value = getattr(s, f.name)
        if not f.init or isinstance(value, (str, type(None))):
            continue
        cell = {f.name: value + 1 if isinstance(value, int) else value * 1.5 + 0.5}
        own = replace(s, **cell)
        assert road(s._build_many([cell])[0][2]) == road(own.build()[2]), f.name
    for cell in ({"iri_unit": "m/km"}, {"iri": None}, {"start": "rest"}):
        assert road(s._build_many([cell])[0][2]) == road(replace(s, **cell).build()[2])


def test_generated_profile_is_the_seeded_iso8608_profile_scaled_to_the_iri():
    # the realisations of a chunk are synthesised together; each stays the public
    # generator's profile for its seed sequence, sample for sample -- seeds of one 32-bit
    # word each drawn by the synthesis itself, a larger one by numpy's generators
    for seed in (3, 2**40):
        s = Scenario(span=20.0, approach=8.0, iri=100.0, profile_dx=0.5, waviness=2.5,
                     seed=seed)
        built = s._build_many([{"realisation": r} for r in (4, 9, 4)])
        for r, (_, _, profile, _, _) in zip((4, 9, 4), built):
            raw = vb.iso8608_profile(s._length(s), 0.5, gd0=1e-4, waviness=2.5,
                                     seed=np.random.default_rng([seed, r, 2500]))
            expected = vb.scale_to_iri(raw, 100.0, unit="in/mi")
            np.testing.assert_array_equal(profile.elevation, expected.elevation)
        assert built[0][2] is built[2][2]


def test_resume_with_another_chunk_size_is_refused(tmp_path):
    # 13 cells make 3 chunks of 5 or of 6: same count, other cells in each chunk
    grid = {"bridge_frequency": np.linspace(2.0, 5.0, 13).tolist()}
    sweep(grid, SMALL, dt=DT, chunk_size=5, checkpoint=tmp_path)
    with pytest.raises(ValueError, match="different sweep"):
        sweep(grid, SMALL, dt=DT, chunk_size=6, checkpoint=tmp_path)


def test_two_writers_on_one_checkpoint(tmp_path):
    # Once: two processes on one checkpoint shared a temporary name and one died. Each
    # chunk is now written under a name of its own and renamed atomically: both finish, with
    # the same results, and no temporary file is left.
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent(f"""
        import numpy as np
        from vbictl.studies import Scenario, sweep
        s = Scenario(span=20.0, approach=8.0, bridge_mass=6e4, vehicle_mass=4e3, speed=18.0,
                     iri=150.0, waviness=2.0, profile_dx=0.1)
        ds = sweep({{"bridge_frequency": [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]}}, s, dt=1 / 250,
                   chunk_size=1, checkpoint={str(tmp_path)!r})
        print(repr(ds["daf"].values.tolist()))
    """)
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    assert all(p.returncode == 0 for p in procs), [err[-500:] for _, err in outs]
    assert outs[0][0] == outs[1][0]
    assert not list(tmp_path.glob(".chunk-*"))


def test_studies_run_the_compiled_kernel_whatever_the_cache_holds(monkeypatch):
    # backend="auto" may run a call on a stand-in kernel while the layout's own compiles;
    # a study names its backend, so its chunks all run one kernel and repeat exactly
    seen = []
    real = studies.batch_crossings

    def spy(*args, **kwargs):
        seen.append(kwargs.get("backend", "auto"))
        return real(*args, **kwargs)

    monkeypatch.setattr(studies, "batch_crossings", spy)
    sweep({"speed": [15.0, 20.0]}, SMALL, dt=DT, chunk_size=1)
    assert seen and set(seen) == {vb.simulate._engine.resolve_backend("auto")}


# -- DAF-speed maps (vbictl.studies.daf_vs_speed) ------------------------------------------
def test_daf_vs_speed_peaks_at_bridge_frequency_times_wavelength():
    # 4 Hz, 40 m span, 2 % damping; a soft 1.2 Hz car rides a 3 m, 5 mm sinusoid, so
    # v = f_b lambda = 12 m/s is the bridge resonance speed (13 waves on the span).
    bridge = vb.SimplySupportedBeam.from_frequency(40.0, 4.0, mass=4e4, damping_ratio=0.02)
    car = vb.SprungMass.from_frequency(2e3, 1.2, 0.1)
    lam = 3.0
    x = np.arange(0.0, 100.0, 0.05)
    road = vb.Profile(0.005 * np.sin(2 * np.pi * x / lam), dx=0.05)
    speeds = np.arange(8.0, 16.01, 0.25)
    res = vb.daf_vs_speed(bridge, car, road, speeds, bridge_start=30.0)
    np.testing.assert_allclose(res.dominant_wavelengths, [lam], rtol=1e-4)
    np.testing.assert_allclose(res.resonance_speeds, [[4.0 * lam]], rtol=1e-4)
    # Measured: peak DAF 1.39 at 11.75 m/s (12.0 m/s within 0.001), 1.07 at the ends.
    assert res.peak_speed == pytest.approx(12.0, rel=0.05)
    assert res.daf.max() > 1.2 * max(res.daf[0], res.daf[-1])
    # Each member is the single crossing's DAF (the batch shares the finest member's step).
    one = vb.crossing_response(bridge, car, road, 12.0, bridge_start=30.0)
    assert res.daf[speeds == 12.0][0] == pytest.approx(one.daf(), rel=1e-3)
    da = res.to_xarray()
    assert da.dims == ("speed",) and da.attrs["static"] == "model"
    np.testing.assert_allclose(res.to_pandas().to_numpy(), res.daf)


def test_daf_vs_speed_given_wavelengths_and_bad_input():
    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    res = vb.daf_vs_speed(bridge, vb.MovingForce(1e5), None, [10.0, 20.0], wavelengths=[2.5, 5.0])
    np.testing.assert_allclose(res.resonance_speeds, [[10.0, 20.0]])
    with pytest.raises(ValueError, match="speeds must be > 0"):
        vb.daf_vs_speed(bridge, vb.MovingForce(1e5), None, [0.0, 20.0])
    with pytest.raises(ValueError, match="static must be one of"):
        vb.daf_vs_speed(bridge, vb.MovingForce(1e5), None, [20.0], static="crawl")


def test_daf_vs_speed_start_is_each_crossings():
    # a record with no approach: how the car starts changes the DAFs, and each member's is
    # the single crossing's with that start (the batch shares the finest member's step)
    bridge = vb.SimplySupportedBeam.from_frequency(40.0, 4.0, mass=4e4, damping_ratio=0.02)
    car = vb.SprungMass.from_frequency(2e3, 1.2, 0.1)
    x = np.arange(0.0, 40.01, 0.05)
    road = vb.Profile(0.005 * np.sin(2 * np.pi * x / 3.0) + 0.01 * x / 40.0, dx=0.05)
    speeds = [10.0, 12.0]
    rest = vb.daf_vs_speed(bridge, car, road, speeds, start="rest")
    slope = vb.daf_vs_speed(bridge, car, road, speeds)
    for res, start in ((rest, "rest"), (slope, "slope")):
        one = vb.crossing_response(bridge, car, road, 12.0, start=start)
        assert res.daf[1] == pytest.approx(one.daf(), rel=1e-3)
    assert np.all(np.abs(rest.daf - slope.daf) > 1e-3)
    with pytest.raises(ValueError, match="start must be one of"):
        vb.daf_vs_speed(bridge, car, road, speeds, start="parked")


def test_seed_words_make_the_generator_of_the_list():
    # the uint32 words are numpy's own conversion of a list of small ints: the same
    # generator, so each sample's road is the one default_rng([seed, realisation, w]) gives
    from vbictl.studies import _seed_words

    for values in [(0, 0, 2000), (7, 2**31 - 1, 1500), (2**32 - 1, 3, 0), (2**40, 1, 2000)]:
        a = np.random.default_rng(_seed_words(*values)).random(4)
        b = np.random.default_rng(list(values)).random(4)
        np.testing.assert_array_equal(a, b)
    assert isinstance(_seed_words(2**40, 1, 2), list)


def test_critical_power_from_two_bins_equals_the_whole_spectrums(monkeypatch):
    # a Monte Carlo's critical power reads two Welch bins of each road: the look-up of the
    # whole spectra to rounding (1e-12), with NaN outside the band; more bins than
    # CRITICAL_BINS, or a zero among the two, take the whole spectra (the same numbers)
    from vbictl import studies
    from vbictl.studies import _critical_power, _crossed_psds, _power_at

    bins = []
    original = studies._welch_at_bins
    monkeypatch.setattr(studies, "_welch_at_bins",
                        lambda z, dx, b, *a: bins.append(len(b)) or original(z, dx, b, *a))
    roads = [vb.iso8608_profile(75.0, 0.0254, road_class="B", seed=k) for k in range(6)]
    rows = np.array([0, 1, 2, 3, 4, 5, 2, 0])
    for n in (np.full(8, 0.2), np.array([0.2, 0.2, 0.21, 0.2, 0.5, 0.2, 1e-3, 30.0]),
              np.geomspace(0.05, 3.0, 8)):
        want = _power_at(_crossed_psds(roads, 0.0, 73.0), rows, n)
        got = _critical_power(roads, 0.0, 73.0, rows, n)
        np.testing.assert_allclose(got, want, rtol=1e-12)
        assert np.array_equal(np.isnan(got), np.isnan(want))
    assert bins[0] == 2 and 2 < bins[1] <= studies.CRITICAL_BINS and len(bins) == 2
    flat = [vb.Profile(np.zeros(len(roads[0])), 0.0254)] + roads[1:]
    want = _power_at(_crossed_psds(flat, 0.0, 73.0), rows, np.full(8, 0.2))
    got = _critical_power(flat, 0.0, 73.0, rows, np.full(8, 0.2))
    assert np.isnan(got[0]) and np.isnan(want[0])
    np.testing.assert_allclose(got[1:], want[1:], rtol=1e-12)
