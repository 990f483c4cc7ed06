"""Amplification definitions: the DAF's sense, its output point, its
static reference (a name, a number or a quasi-static crossing: the FE definition) and
windows named by what they are."""

import numpy as np
import pytest

import vbictl as vb
from vbictl.metrics import DAF_WINDOWS


@pytest.fixture(scope="module")
def two_spans():
    # while the truck is on the first span the second lifts; its window (0, 20 m) holds
    # only that lift, so the upward peak there is far larger than the downward one
    bridge = vb.ContinuousBeam([20.0, 20.0], 2e9, 5e3, elements_per_span=8)
    truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.1)
    x = np.arange(-1.0, 60.0, 0.25)
    road = vb.Profile(2e-3 * np.sin(2 * np.pi * x / 6.6), dx=0.25, start=-1.0)
    resp = vb.crossing_response(bridge, truck, road, 20.0)
    return bridge, truck, road, resp


def test_senses_are_the_peaks_they_name(two_spans):
    bridge, truck, road, resp = two_spans
    w = resp.displacement[:, 1]
    on_first = (resp.position >= 0) & (resp.position <= 20.0)
    s = resp.static_displacement("model", 1)
    got = {sense: resp.daf(window=(0.0, 20.0), point=1, sense=sense)
           for sense in ("down", "up", "abs")}
    assert got["down"] == pytest.approx(np.max(-w[on_first]) / s, rel=1e-14)
    assert got["up"] == pytest.approx(np.max(w[on_first]) / s, rel=1e-14)
    assert got["abs"] == pytest.approx(np.max(np.abs(w[on_first])) / s, rel=1e-14)
    # the default is the downward peak, not |w| (which the upward lift governs here)
    assert got["up"] > 2 * got["down"]  # 0.75 and 0.31
    assert resp.daf(window=(0.0, 20.0), point=1) == got["down"] != got["abs"]
    with pytest.raises(ValueError, match="sense must be one of 'down', 'up', 'abs'"):
        resp.daf(sense="both")


def test_point_max_and_the_batch_agree_with_single_runs(two_spans):
    bridge, truck, road, resp = two_spans
    each = resp.daf(point="all", sense="abs")
    assert resp.daf(point="max", sense="abs") == each.max()
    for sense in ("down", "up", "abs"):
        for point, want in (("all", resp.daf(point="all", sense=sense)),
                            ("max", resp.daf(point="max", sense=sense)),
                            (1, resp.daf(point=1, sense=sense))):
            batch = vb.batch_crossings(bridge, truck, road, 20.0, sense=sense, point=point)
            assert np.allclose(batch["daf"], want, rtol=1e-10, atol=0), (sense, point)
    with pytest.raises(ValueError, match="point must be an output point index, 0 to 1, 'all'"):
        resp.daf(point="worst")
    with pytest.raises(ValueError, match="point must be an output point index, 0 to 1, 'all'"):
        vb.batch_crossings(bridge, truck, road, 20.0, point=2)


def test_static_as_a_number_or_a_quasi_static_crossing(two_spans):
    bridge, truck, road, resp = two_spans
    peak = np.max(-resp.displacement[:, 0])
    assert resp.daf(static=0.5e-3) == pytest.approx(peak / 0.5e-3, rel=1e-14)
    assert resp.daf(static=[0.5e-3, 1e-3], point=1) == pytest.approx(
        np.max(-resp.displacement[:, 1]) / 1e-3, rel=1e-14)
    batch = vb.batch_crossings(bridge, truck, road, 20.0, static=[0.5e-3, 1e-3])
    assert np.allclose(batch["daf"], resp.daf(static=[0.5e-3, 1e-3], point="all"), rtol=1e-10)
    # the FE definition: the peak at the same point of a quasi-static run of the same model;
    # a crawl of the modal model is its "model" reference (to the crawl's own 1e-4)
    crawl = vb.crossing_response(bridge, truck, None, 0.5, output_points=[30.0, 10.0])
    assert resp.daf(static=crawl, point="all") == pytest.approx(resp.daf(point="all"),
                                                                rel=2e-4)
    other = vb.crossing_response(vb.scale_bridge(bridge, 2.0), truck, None, 0.5)
    with pytest.raises(ValueError, match="same bridge"):
        resp.daf(static=other)
    elsewhere = vb.crossing_response(bridge, truck, None, 0.5, output_points=[5.0])
    with pytest.raises(ValueError, match="no output point at 10 m"):
        resp.daf(static=elsewhere)


@pytest.mark.parametrize("static, exc, match", [
    (-1.0, ValueError, "must be > 0"),
    ([1.0, 2.0, 3.0], ValueError, "one number or 2"),
    (object(), TypeError, "static must be 'model', 'beam', a static deflection"),
    ("modal", ValueError, "static must be one of 'model', 'beam'"),
])
def test_bad_static_references(two_spans, static, exc, match):
    *_, resp = two_spans
    with pytest.raises(exc, match=match):
        resp.daf(static=static)


def test_windows_are_named_by_what_they_are(two_spans):
    *_, resp = two_spans
    L = resp.bridge.length
    assert DAF_WINDOWS["notes"] == DAF_WINDOWS["notes-0.55L"] == (0.0, 0.55)
    for name, (lo, hi) in DAF_WINDOWS.items():
        assert resp.daf(window=name) == resp.daf(window=(lo * L, hi * L)), name
    assert resp.daf(window="span") == resp.daf(window=(0.0, L))
    with pytest.raises(ValueError, match="'notes-0.9L', 'notes-0.5L'"):
        resp.daf(window="notes-0.6L")


def test_the_cli_offers_the_same_windows_and_senses():
    from vbictl.cli import build_parser

    parser = build_parser()
    assess = parser._subparsers._group_actions[0].choices["assess"]
    options = {a.dest: a for a in assess._actions}
    assert tuple(options["window"].choices) == ("full", *DAF_WINDOWS)
    assert tuple(options["sense"].choices) == vb.metrics.DAF_SENSES


def test_grinding_bounds_the_sense_asked_for():
    # The LP's rows bound the peak in the DAF's sense: with "abs" both directions, and the
    # LP's worst DAF is the re-simulated one to rounding in either sense.
    from vbictl.units import ft, inch

    x = np.arange(0, 180 * ft, 2 * inch)
    road = vb.Profile(0.1 * inch * np.sin(2 * np.pi * x / (20 * ft)) * (x > 20 * ft),
                      dx=2 * inch)
    bridge, truck = vb.examples.notes_bridge_140ft(), vb.examples.notes_test_truck()
    for sense in ("down", "abs"):
        res = vb.grind_for_bridge(road, bridge, truck, [720 * inch], bridge_start=20 * ft,
                                  sense=sense)
        assert res.sense == sense and res.feasible and res.lp_difference < 1e-9
        assert res.worst_daf <= res.target * (1 + 1e-6)
        resp = vb.crossing_response(bridge, truck, res.profile, 720 * inch,
                                    bridge_start=20 * ft)
        assert resp.daf(sense=sense) == pytest.approx(res.worst_daf, rel=1e-12)
