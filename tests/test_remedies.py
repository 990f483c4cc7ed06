"""Bridge-aware grinding (vbictl.remedies) and the crossing as an affine map of the profile
(vbictl._linear_crossing) it rests on."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from _reference import head_paths_miss

import vbictl as vb
from vbictl import examples
from vbictl._linear_crossing import CrossingOperator
from vbictl.units import ft, inch, mph

BRIDGE = examples.notes_bridge_140ft()      # 3 Hz
TRUCK = examples.notes_test_truck()         # 3.2 Hz, 20 %
SPEED = 720 * inch                          # the notes' 720 in/s: critical wavelength 20 ft


def _bump_road(height=0.2 * inch, dx=2 * inch, waves=(20 * ft, 120 * ft)):
    """A raised cosine train of the critical wavelength (20 ft) on the first 100 ft of the
    span, on a flat road: z >= 0, so scaling it down is a grind."""
    x = np.arange(0, 180 * ft, dx)
    lam = 20 * ft
    on = (x >= waves[0]) & (x <= waves[1])
    z = np.where(on, 0.5 * height * (1 - np.cos(2 * np.pi * (x - waves[0]) / lam)), 0.0)
    return vb.Profile(z, dx=dx, name="critical bumps")


def _grind(road, **options):
    options.setdefault("bridge_start", 20 * ft)
    return vb.grind_for_bridge(road, BRIDGE, TRUCK, [SPEED], **options)


# --------------------------------------------------------------------------- the operator
CASES = {
    "sprung mass, 1 mode": (BRIDGE, TRUCK, 60 * mph),
    "golden car, 3 modes": (vb.SimplySupportedBeam(140 * ft, BRIDGE.EI, BRIDGE.mass_per_length,
                                                   damping_ratio=0.02, n_modes=3),
                            vb.GoldenCar(200 * vb.units.slinch), 40 * mph),
    "two-axle truck, two spans": (vb.ContinuousBeam([60 * ft, 80 * ft], EI=BRIDGE.EI,
                                                    mass_per_length=BRIDGE.mass_per_length,
                                                    n_modes=2, elements_per_span=8),
                                  vb.TwoAxleTruck(2e4, 8e4, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4),
                                  25.0),
}


@pytest.mark.parametrize("case", list(CASES))
def test_operator_is_the_engine_and_linear(case):
    # The RK4 step written as matrices runs the engine's arithmetic: every node's
    # deflection and both limits of the contact force agree with crossing_response to
    # rounding (1e-12 of the peak), and the adjoint rows are the exact derivative:
    # response(z + e) - response(z) = R e for a unit change at any sample (linearity).
    bridge, vehicle, speed = CASES[case]
    gen = vb.iso8608_profile(bridge.length + 80 * ft, 1 * inch, road_class="A", seed=5)
    road = vb.Profile(gen.elevation, gen.dx, start=-20 * ft)  # the rear axle starts at -5 m
    op = CrossingOperator(bridge, vehicle, road, speed, bridge_start=30 * ft)
    out = op.response()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        ref = vb.crossing_response(bridge, vehicle, road, speed, bridge_start=30 * ft)
    np.testing.assert_array_equal(op.x, ref.position)
    for mine, theirs in [(out["deflection"], ref.displacement),
                         (out["contact_force"], ref.contact_force),
                         (out["contact_force_left"], ref.contact_force_left)]:
        theirs = theirs.reshape(op.x.size, -1)  # (T,) or (T, k), as the response holds them
        assert np.abs(mine - theirs).max() <= 1e-12 * np.abs(theirs).max()
    rng = np.random.default_rng(1)
    nodes = np.sort(rng.choice(np.arange(1, op.x.size), 6, replace=False))
    axles = range(vehicle.n_axles)
    R = op.rows(deflection=[(k, 0) for k in nodes],
                contact=[(k, a) for k in nodes for a in axles],
                contact_left=[(k, a) for k in nodes for a in axles])
    for i in [0, 1, 7, *rng.choice(len(road), 5, replace=False)]:
        e = np.zeros(len(road))
        e[i] = 1e-3
        o = op.response(road.elevation + e)
        change = np.concatenate([
            o["deflection"][nodes, 0] - out["deflection"][nodes, 0],
            (o["contact_force"][nodes] - out["contact_force"][nodes]).ravel(),
            (o["contact_force_left"][nodes] - out["contact_force_left"][nodes]).ravel()])
        scale = np.abs(R).max(axis=1) * 1e-3 + 1e-300
        assert np.all(np.abs(change - R[:, i] * 1e-3) <= 1e-9 * scale), i


# --------------------------------------------------------------------------- the program
def test_smooth_road_needs_no_grinding():
    res = _grind(vb.Profile(np.zeros(1081), dx=2 * inch))
    assert res.feasible and res.volume == 0.0 and np.all(res.depth == 0.0)
    assert res.worst_daf <= vb.remedies.AASHTO_DAF
    assert res.lp["rounds"] == 1
    # a target above the road's own worst DAF is lowered to it: grinding never raises it
    assert res.target == pytest.approx(res.cases["daf_original"].max(), rel=3e-6)


def _check_solution(res, road, target):
    assert res.feasible
    # the re-simulated DAF (crossing_response on the ground profile) is the LP's to
    # rounding, and the target holds to HiGHS's 1e-7 feasibility (rows aim 1e-6 inside)
    assert res.lp_difference < 1e-9
    assert np.all(res.cases["daf"] <= target * (1 + 1e-6))
    assert not res.cases["lift_off"].any()
    assert np.all(res.profile.elevation <= road.elevation) and np.all(res.depth >= 0)
    assert vb.DEFAULT_MACHINE.excess_sag(road, res.profile) <= 1e-9
    assert head_paths_miss(road, res.profile, vb.DEFAULT_MACHINE) == []
    steep = np.abs(np.diff(road.elevation)).max()
    assert np.abs(np.diff(res.profile.elevation)).max() <= steep * (1 + 1e-9)
    assert res.iri <= res.iri_original * (1 + 1e-9)
    assert res.volume == pytest.approx(np.trapezoid(res.depth, dx=road.dx), rel=1e-12)


def test_critical_bumps_least_material_beats_every_uniform_cut():
    # Bumps of the critical wavelength on the span raise the DAF to 1.69. The LP meets 1.33
    # with the constraints holding on its solution; it removes no more than the least
    # uniform cut of the bumps (ground (1 - t) z, which meets every machine, ride and
    # lift-off constraint, so it is a feasible point of the LP): optimality, checked.
    road = _bump_road()
    res = _grind(road)
    assert res.cases["daf_original"][0] == pytest.approx(1.690, abs=2e-3)
    _check_solution(res, road, 1.33)
    op = CrossingOperator(BRIDGE, TRUCK, vb.Profile(road.elevation, road.dx), SPEED,
                          bridge_start=20 * ft)
    static = vb.simulate.static_reference(BRIDGE, TRUCK, "model", BRIDGE.length / 2)

    def daf(t):
        return np.abs(op.response((1 - t) * road.elevation)["deflection"]).max() / static

    lo, hi = 0.0, 1.0
    for _ in range(60):
        lo, hi = (lo, (lo + hi) / 2) if daf((lo + hi) / 2) <= 1.33 else ((lo + hi) / 2, hi)
    uniform = hi * np.trapezoid(road.elevation, dx=road.dx)
    assert res.volume <= uniform * (1 + 1e-9)
    assert res.volume < 0.8 * uniform  # and by a margin: it cuts where it matters


def test_target_out_of_reach_reports_the_best_achievable():
    road = _bump_road()
    res = _grind(road, max_depth=0.5e-3)
    assert not res.feasible
    assert 1.33 < res.best_achievable < res.cases["daf_original"][0]
    # the least material that reaches the best achievable DAF: the re-simulated worst DAF
    # is it (the second program aims 1e-4 above it)
    assert res.worst_daf == pytest.approx(res.best_achievable, rel=2e-4)
    assert res.max_depth <= 0.5e-3 * (1 + 1e-9)
    assert "cannot meet" in res.summary() and res.lp["phases"] == 2


def test_reduction_spec_and_window():
    road = _bump_road()
    res = _grind(road, reduction=0.1)
    target = 0.9 * res.cases["daf_original"].max()
    assert res.target == pytest.approx(target, rel=1e-12)
    _check_solution(res, road, target)
    # a window the LP checks is the one the re-simulation reads
    alone = _grind(road, window="notes", target=1.2)
    _check_solution(alone, road, 1.2)
    # with a specification too: it holds, and costs at least the bridge alone
    spec = (10 * ft, inch / 32)
    assert not vb.check_straightedge(road, *spec).passed
    both = _grind(road, spec=spec, window="notes", target=1.2)
    _check_solution(both, road, 1.2)
    assert vb.check_straightedge(both.profile, *spec).passed
    assert both.volume >= alone.volume * (1 - 1e-9) and both.specs == [spec]


def test_lift_off_is_kept_away():
    # A sharp bump on the approach bounces the truck off the road at 60 mph; the program
    # keeps every contact force >= 0 (to 1e-6 of the static load) as well as the DAF.
    x = np.arange(0, 180 * ft, 1 * inch)
    z = np.where(np.abs(x - 10 * ft) < 3 * inch, 0.6 * inch, 0.0)
    road = vb.Profile(z, dx=1 * inch)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        before = vb.crossing_response(BRIDGE, TRUCK, road, 60 * mph, bridge_start=20 * ft)
    assert before.lift_off
    res = vb.grind_for_bridge(road, BRIDGE, TRUCK, [60 * mph], bridge_start=20 * ft)
    assert not res.cases["lift_off"].any()
    assert res.cases["min_contact_force"].min() >= -1e-6 * TRUCK.weight
    free = vb.grind_for_bridge(road, BRIDGE, TRUCK, [60 * mph], bridge_start=20 * ft,
                               lift_off=False)
    assert free.volume <= res.volume * (1 + 1e-9)


def test_bad_input():
    road = _bump_road()
    with pytest.raises(ValueError, match="target"):
        _grind(road, target=0.9)
    with pytest.raises(ValueError, match="target or reduction"):
        _grind(road, target=1.2, reduction=0.1)
    with pytest.raises(ValueError, match="reduction"):
        _grind(road, reduction=1.5)
    with pytest.raises(TypeError, match="spec"):
        _grind(road, spec=[(3.0, 0.003), 5])
    with pytest.raises(TypeError, match="machine"):
        _grind(road, machine="PGS")
    with pytest.raises(TypeError, match="Profile"):
        vb.grind_for_bridge(road.elevation, BRIDGE, TRUCK, [SPEED], bridge_start=0.0)
    with pytest.raises(ValueError, match="speeds"):
        vb.grind_for_bridge(road, BRIDGE, TRUCK, [0.0], bridge_start=0.0)


def test_plot():
    import matplotlib.pyplot as plt

    res = _grind(_bump_road())
    assert res.bridge_start == 20 * ft and res.bridge_length == BRIDGE.length
    cplt = res.plot()
    assert cplt.axes.shape == (3, 1)
    assert len(cplt.lines[2, 0]) == 2  # original and ground DAF of the one vehicle
    plt.close(cplt.figure)
