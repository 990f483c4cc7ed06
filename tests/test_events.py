"""Decoupled method, event sequences, platoons and traffic."""

import re
from pathlib import Path

import control as ct
import numpy as np
import pandas as pd
import pytest
from _reference import fryba_midspan

import vbictl as vb
from vbictl.events import (
    decoupled_response,
    event_sequence,
    moving_load_response,
    platoon_response,
    random_traffic,
)
from vbictl.vehicles import VehicleGroup

L, EI, MBAR = 30.0, 2e10, 8e3
V = 25.0


def bridge(**kw):
    return vb.SimplySupportedBeam.from_frequency(L, 4.0, mass=2.4e5, **kw)


def truck(mass=2.4e4, f=3.2, zeta=0.1):
    return vb.SprungMass.from_frequency(mass, f, zeta)


def lattice_profile(start, end, dx, seed, flat_until=None):
    """A rough profile on a lattice of spacing dx; flat (zero) up to station flat_until."""
    x = np.arange(round((end - start) / dx) + 1) * dx + start
    z = np.cumsum(np.random.default_rng(seed).normal(0, 2e-4, x.size))
    if flat_until is not None:
        z = np.where(x <= flat_until + 1e-9, 0.0, z - z[np.searchsorted(x, flat_until)])
    return vb.Profile(z, dx, start=start)


# -- the bridge-alone solver ---------------------------------------------------------------------


@pytest.mark.parametrize("n_modes", [1, 3])
def test_moving_load_solver_matches_fryba_and_is_second_order(n_modes):
    # A constant force through moving_load_response against Fryba's closed form
    # (tests/_reference.py), on the default crossing grid (50 steps per period). The force is
    # integrated exactly when linear on a sub-step, so the error is the interpolation of
    # phi(v t), O(h^2): measured 1.9e-6 (1 mode) and 2.5e-8 (3 modes) of the peak with 4
    # sub-steps, falling 4x per doubling of the sub-steps.
    b = vb.SimplySupportedBeam(L, EI, MBAR, n_modes=n_modes, damping_ratio=0.02)
    t = vb.crossing_response(b, vb.MovingForce(1e5), speed=V, duration=1.5 * L / V).time
    exact = fryba_midspan(t, L=L, EI=EI, mbar=MBAR, P=1e5, v=V, n_modes=n_modes, zeta=0.02)
    peak = np.max(np.abs(exact))
    errs = [np.max(np.abs(moving_load_response(b, t, np.full(t.size, 1e5), V, substeps=m)
                          .displacement - exact)) / peak for m in (2, 4)]
    assert errs[1] < 5e-6
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.05)


# -- the decoupled method ------------------------------------------------------------------------


def test_coupled_force_on_the_bridge_alone_reproduces_the_coupled_crossing():
    # The notes' middle row: the coupled contact force applied to the bridge alone must give
    # the coupled deflection back; what is left is the solver's O(h^2) error (left and right
    # limits of the force handled at profile breakpoints): measured 4e-6..6e-6 of the peak.
    road = lattice_profile(0.0, 60.0, 0.1, seed=2)
    res = decoupled_response(bridge(n_modes=2), truck(), road, speed=V, bridge_start=10.0)
    peak = np.max(np.abs(res.coupled.displacement))
    assert np.max(np.abs(res.coupled_force.displacement - res.coupled.displacement)) < 2e-5 * peak
    assert np.array_equal(res.time, res.vehicle_only.time)
    table = res.comparison(static="beam", window="notes")
    assert list(table.index) == ["contact force: vehicle only",
                                 "contact force: vehicle with bridge", "vehicle-bridge model"]
    assert table.loc["vehicle-bridge model", "DAF"] == pytest.approx(
        res.coupled.daf("beam", "notes"), rel=1e-12)
    assert abs(table.loc["contact force: vehicle with bridge", "error (%)"]) < 1e-2


def test_decoupled_equals_coupled_for_a_very_stiff_bridge():
    # Smooth road: the vehicle-only force is the weight, so the decoupled method is Fryba's
    # moving force; the coupled vehicle bounces on the bridge deflection, ~1/sqrt(stiffness)
    # in relative terms. Measured max history difference / peak: 0.114 (x1), 2.4e-3 (x100),
    # 2.2e-4 (x10^4 stiffness, 200 Hz bridge).
    diffs = []
    for factor in (1.0, 1e2, 1e4):
        b = vb.SimplySupportedBeam.from_frequency(L, 4.0 * np.sqrt(factor), mass=2.4e5)
        res = decoupled_response(b, truck(), None, speed=V)
        w, wc = res.displacement, res.coupled.displacement
        diffs.append(np.max(np.abs(w - wc)) / np.max(np.abs(wc)))
    assert diffs[0] > diffs[1] > diffs[2]
    assert diffs[2] < 5e-4


def test_decoupled_error_grows_with_vehicle_to_bridge_mass_ratio():
    # Same bridge (4 Hz, 240 t) and truck frequency (3.2 Hz), truck mass 1 % .. 30 % of the
    # bridge. Measured history error 0.023, 0.059, 0.114, 0.141 of the peak (monotone); the
    # peak (DAF) error alone is not monotone (0.9, 2.1, 3.5, 2.1 %), so the test uses histories.
    diffs = []
    for ratio in (0.01, 0.03, 0.1, 0.3):
        res = decoupled_response(bridge(), truck(mass=ratio * 2.4e5), None, speed=V)
        w, wc = res.displacement, res.coupled.displacement
        diffs.append(np.max(np.abs(w - wc)) / np.max(np.abs(wc)))
    assert np.all(np.diff(diffs) > 0)
    assert diffs[0] < 0.03 and diffs[-1] > 0.1


def test_notes_decoupled_study_on_the_i76_profile(shared_data):
    # The notes' set-up: 140 ft bridge (3 Hz, 2000 slinch), 200 slinch truck (3.2 Hz, 20 %),
    # 720 in/s, I-76 span 3 as the span's profile. The notes found the vehicle-only force
    # conservative (-0.4743 vs -0.4708 in). Here (vehicle entering at the first sample) it is
    # conservative too: measured -0.5135 vs -0.4448 in, +15.5 % on the DAF; the coupled-force
    # row reproduces the full model to 1e-4 (measured 1.6e-3 %).
    from vbictl.profiles.io import read_profile_csv
    from vbictl.units import inch

    road = read_profile_csv(shared_data / "i76" / "I76-span3.csv")
    res = decoupled_response(vb.examples.notes_bridge_140ft(), vb.examples.notes_test_truck(),
                             road, speed=720 * inch, until=road.end)
    table = res.comparison(static="beam")
    assert table.loc["contact force: vehicle only", "error (%)"] > 5
    assert abs(table.loc["contact force: vehicle with bridge", "error (%)"]) < 1e-2
    assert table.loc["vehicle-bridge model", "max displacement (m)"] / inch == pytest.approx(
        -0.4448, abs=5e-4)


# -- superposition: what is exactly linear -------------------------------------------------------
# The bridge is linear and time-invariant in its modal coordinates, and a vehicle on a rigid
# road does not feel the bridge, so (1) vehicles on a rigid road never interact, and (2) the
# bridge's response to their contact forces superposes. In the coupled model a vehicle's force
# depends on the bridge motion, so two sprung masses do NOT superpose once the second meets the
# bridge the first set vibrating; moving forces (no dynamics) do. RK4 is linear in the state, so
# on one shared grid these identities hold to rounding: the tests use a lattice (dt = dx / v,
# every breakpoint a lattice station) that makes the grids of all runs coincide.

DX = 0.05
D = 40.0          # B rides 40 m behind A: never on the 30 m span together
BS = 10.0


def _pair_runs(method):
    road = lattice_profile(-D, BS + L + D, DX, seed=5)
    a, b = truck(), truck(mass=1.5e4, f=2.5, zeta=0.15)
    kw = {"speed": V, "bridge_start": BS, "dt": DX / V, "until": BS + L + D}
    group = VehicleGroup([a, b], [0.0, D])
    return [method(bridge(n_modes=2), veh, road, **kw)
            for veh in (group, a, VehicleGroup([b], [D]))]


def test_rigid_road_vehicles_superpose_exactly():
    both, a, b = _pair_runs(decoupled_response)
    assert np.allclose(both.time, a.time, rtol=0, atol=1e-12)  # one grid (to rounding)
    assert np.allclose(both.time, b.time, rtol=0, atol=1e-12)
    # (1) on a rigid road the vehicles do not interact: forces equal to rounding
    assert np.allclose(both.contact_force[:, 0], a.contact_force, rtol=1e-12, atol=0)
    assert np.allclose(both.contact_force[:, 1], b.contact_force, rtol=1e-12, atol=0)
    # (2) the bridge response to both is the sum of the responses to each
    peak = np.max(np.abs(both.displacement))
    assert np.max(np.abs(both.displacement - a.displacement - b.displacement)) < 1e-12 * peak


def test_coupled_sprung_masses_superpose_only_until_the_second_enters():
    both, a, b = _pair_runs(vb.crossing_response)
    w = both.displacement - a.displacement - b.displacement
    peak = np.max(np.abs(both.displacement))
    before = both.position < BS + D  # B's axle not yet on the span
    assert np.max(np.abs(w[before])) < 1e-12 * peak
    # afterwards B meets A's residual vibration and changes it (B's mass and damper ride the
    # bridge): the interaction term, measured 7.8e-2 of the peak, is what superposition
    # leaves out (measured 2e-15 before B enters)
    assert np.max(np.abs(w[~before])) > 1e-2 * peak


def test_moving_forces_superpose_in_the_coupled_model_even_together_on_the_span():
    # 10 m apart, both on the span for most of the crossing; the engine against itself (1e-12)
    # and against the sum of two Fryba closed forms (measured 2e-8 of the peak with 100 steps
    # per period of mode 3; 1 cm steps put every breakpoint on the grid of all three runs).
    p, q, d = 1e5, 6e4, 10.0
    b = vb.SimplySupportedBeam(L, EI, MBAR, n_modes=3)
    kw = {"speed": V, "dt": 0.01 / V, "until": L + d}
    both = vb.crossing_response(b, VehicleGroup([vb.MovingForce(p), vb.MovingForce(q)], [0, d]),
                                **kw)
    one = vb.crossing_response(b, vb.MovingForce(p), **kw)
    two = vb.crossing_response(b, VehicleGroup([vb.MovingForce(q)], [d]), **kw)
    peak = np.max(np.abs(both.displacement))
    assert np.max(np.abs(both.displacement - one.displacement - two.displacement)) < 1e-12 * peak
    t = both.time
    t2 = np.clip(t - d / V, 0, None)
    exact = (fryba_midspan(t, L=L, EI=EI, mbar=MBAR, P=p, v=V, n_modes=3)
             + np.where(t >= d / V, fryba_midspan(t2, L=L, EI=EI, mbar=MBAR, P=q, v=V,
                                                  n_modes=3), 0.0))
    assert np.max(np.abs(both.displacement - exact)) < 1e-7 * peak


# -- event sequences -----------------------------------------------------------------------------


def test_event_sequence_equals_one_long_simulation():
    # The notes' "second vehicle enters as the first exits": event 2 starts from event 1's
    # final bridge state. In one long simulation B rides L + BS behind A on a flat approach (in
    # equilibrium, as event 2 assumes), so B reaches station 0 as A's axle leaves the span. On
    # the shared lattice the two agree to rounding (measured 4e-15 of the peak; tolerance 1e-10).
    d = BS + L
    road = lattice_profile(-d, BS + L + d, DX, seed=7, flat_until=DX)
    a, b = truck(), truck(mass=1.5e4, f=2.5, zeta=0.15)
    br = bridge(n_modes=2, damping_ratio=0.01)
    seq = event_sequence(br, [a, b], road, V, bridge_start=BS, dt=DX / V)
    long = vb.crossing_response(br, VehicleGroup([a, b], [0.0, d]), road, V, bridge_start=BS,
                                dt=DX / V)
    first, second = seq.crossings
    k = first.time.size - 1  # the hand-over node in the long run
    assert long.position[k] == pytest.approx(d)
    peak = np.max(np.abs(long.displacement))
    assert np.max(np.abs(long.displacement[:k + 1] - first.displacement)) < 1e-10 * peak
    assert np.max(np.abs(long.displacement[k:] - second.displacement)) < 1e-10 * peak
    assert np.allclose(long.contact_force[k:, 1], second.contact_force, rtol=1e-10)
    assert seq.start_times[1] == pytest.approx(first.time[-1])
    assert np.allclose(seq.time[first.time.size:], long.time[k:])
    summary = seq.summary()
    assert summary["initial deflection (m)"].iloc[1] == pytest.approx(first.displacement[-1])
    assert summary["DAF"].tolist() == pytest.approx(seq.daf().tolist())


def test_event_sequence_gap_is_exact_free_vibration():
    # A gap of tau seconds (exact modal free vibration) equals B riding v tau further behind in
    # a long run, where RK4 integrates the free vibration: measured 5e-8 of the peak (RK4 at
    # 125 steps per period of the 4 Hz bridge), tolerance 1e-7.
    tau = 0.4  # 10 m at 25 m/s, a lattice multiple
    d = BS + L + V * tau
    a, b = truck(), truck(mass=1.5e4)
    br = bridge(damping_ratio=0.02)
    seq = event_sequence(br, [a, b], None, [V, V], gaps=tau, bridge_start=BS, dt=DX / V)
    long = vb.crossing_response(br, VehicleGroup([a, b], [0.0, d]), None, V, bridge_start=BS,
                                dt=DX / V)
    k = np.searchsorted(long.position, d - 1e-9)
    peak = np.max(np.abs(long.displacement))
    assert np.max(np.abs(long.displacement[k:] - seq.crossings[1].displacement)) < 1e-7 * peak
    assert seq.start_times[1] == pytest.approx(seq.crossings[0].time[-1] + tau)


# -- platoons and traffic ------------------------------------------------------------------------


def test_platoon_response_is_a_group_crossing():
    trucks = [truck(), truck(mass=1e4), truck()]
    resp = platoon_response(bridge(), trucks, [12.0, 20.0], speed=V)
    direct = vb.crossing_response(bridge(), VehicleGroup(trucks, [0, 12, 32]), speed=V)
    assert np.array_equal(resp.displacement, direct.displacement)
    assert resp.contact_force.shape == (resp.time.size, 3)
    assert resp.vehicle_acceleration.shape == (resp.time.size, 3)
    assert resp.position[-1] == pytest.approx(L + 32)  # until the last vehicle exits
    # static reference: all three axle loads on the span at once
    assert resp.static_displacement() > vb.crossing_response(bridge(), trucks[0],
                                                             speed=V).static_displacement()


def test_vehicle_group_model():
    a, q = truck(), vb.QuarterCar(250.0, 37.5, 15825.0, 1500.0, 163250.0)
    g = VehicleGroup([a, q, vb.MovingForce(1e4)], [0.0, 5.0, 9.0])
    lm = g.linear_model()
    assert lm.state_names == ("v0.z", "v0.z_dot", "v1.zs", "v1.zs_dot", "v1.zu", "v1.zu_dot")
    assert lm.Ca.shape == (3, 6) and lm.Cf.shape == (3, 6)
    assert np.allclose(np.sort(g.frequencies), np.sort(np.r_[a.frequencies, q.frequencies]))
    assert g.weight == pytest.approx(a.weight + q.weight + 1e4)
    assert g.equilibrium_state([1.0, 2.0, 3.0], [0.1, 0.2, 0.3]).tolist() == [1, 0.1, 2, 0.2,
                                                                              2, 0.2]
    assert g.output_labels[-3:] == ["acceleration[0]", "acceleration[1]", "acceleration[2]"]
    # the python-control path (interconnect) accepts the group too
    assert vb.interconnect(bridge(), g, V).noutputs == 1 + 3 + 3


def test_random_traffic_is_seeded_and_poisson():
    table = pd.DataFrame({"vehicle": [truck(2e3), truck(3e4)], "probability": [0.7, 0.3]})
    t1 = random_traffic(table, speed=V, arrival_rate=0.5, count=400, seed=11)
    t2 = random_traffic(table, speed=V, arrival_rate=0.5, count=400, seed=11)
    assert np.array_equal(t1.arrival_times, t2.arrival_times)
    assert np.array_equal(t1.table_index, t2.table_index)
    # exponential headways, mean 1/rate = 2 s: the standard error of 399 draws is 0.1 s, so 4 sigma
    assert np.mean(np.diff(t1.arrival_times)) == pytest.approx(2.0, abs=0.4)
    assert np.mean(t1.table_index == 0) == pytest.approx(0.7, abs=0.1)
    assert np.allclose(t1.group.offsets, V * t1.arrival_times)
    t3 = random_traffic([truck()], speed=V, arrival_rate=1.0, duration=30.0, min_headway=1.5,
                        seed=3)
    assert np.all(np.diff(t3.arrival_times) >= 1.5) and t3.arrival_times[-1] <= 30.0
    t4 = random_traffic([truck()], speed=V, headways=[1.0, 2.0])
    assert t4.arrival_times.tolist() == [0.0, 1.0, 3.0]
    # count, duration and min_headway shape drawn arrivals: with headways they were ignored
    # (count=10 gave 3 vehicles)
    for extra in ({"count": 10}, {"duration": 0.5}, {"min_headway": 5.0}):
        with pytest.raises(ValueError, match=f"{next(iter(extra))} go with arrival_rate, not "
                           "with headways"):
            random_traffic([truck()], speed=V, headways=[1.0, 2.0], **extra)
    # and it runs: a small stream over the bridge
    small = random_traffic([truck(), vb.MovingForce(5e4)], speed=V, headways=[0.8, 0.5], seed=1)
    resp = vb.crossing_response(bridge(), small.group, speed=V)
    assert resp.contact_force.shape[1] == 3


# -- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize("call, exc, match", [
    (lambda: VehicleGroup(truck(), [0.0]), TypeError, "vehicles must be a sequence"),
    (lambda: VehicleGroup([], []), ValueError, "at least one Vehicle"),
    (lambda: VehicleGroup([truck(), 3], [0, 1]), TypeError, r"vehicles\[1\] must be a vbictl"),
    (lambda: VehicleGroup([truck()], [0, 1]), ValueError, r"one value per vehicle \(1\)"),
    (lambda: VehicleGroup([truck(), truck()], [0, -1]), ValueError, r"offsets\[1\] must be >= 0"),
    (lambda: platoon_response(bridge(), [truck(), truck()], [0.0], speed=V), ValueError,
     r"spacings\[0\] must be > 0"),
    (lambda: platoon_response(bridge(), [truck()] * 3, [5.0], speed=V), ValueError,
     "len\\(vehicles\\) - 1 = 2"),
    (lambda: event_sequence(bridge(), truck(), None, V), TypeError, "non-empty sequence"),
    (lambda: event_sequence(bridge(), [truck()] * 2, None, [V]), ValueError,
     r"speeds must be one value or one per event \(2\)"),
    (lambda: event_sequence(bridge(), [truck()] * 2, None, V, gaps=-1.0), ValueError,
     "gaps must be >= 0"),
    (lambda: event_sequence(bridge(), [truck()] * 2, None, V, initial_state=[0.0]), ValueError,
     "2 n_modes = 2"),
    (lambda: decoupled_response(bridge(), truck(), None, -1.0), ValueError, "speed must be > 0"),
    (lambda: decoupled_response("bridge", truck(), None, V), TypeError, "bridge must be"),
    (lambda: moving_load_response(bridge(), [0.0, 1.0], [1.0, 2.0, 3.0], V), ValueError,
     r"forces must have shape \(2,\) or \(2, 1\)"),
    (lambda: moving_load_response(bridge(), [0.0, 0.0], [1.0, 1.0], V), ValueError,
     "strictly increasing"),
    (lambda: moving_load_response(bridge(), [0.0, 1.0], [1.0, 1.0], V, substeps=0), ValueError,
     "substeps must be an integer >= 1"),
    # a [0, 2] s grid read the load's response as 3e-19 m (it sampled it off the span);
    # 1 / (8 x 4 Hz), a crossing's coarsest dt
    (lambda: moving_load_response(bridge(), [0.0, 2.0], [1e5, 1e5], V), ValueError,
     r"time steps up to 2 s are too coarse for the bridge's highest frequency 4 Hz: they "
     r"must be <= 0\.03125 s \(8 a period\)"),
    (lambda: random_traffic([truck()], speed=V), ValueError, "exactly one of arrival_rate"),
    (lambda: random_traffic([truck()], speed=V, arrival_rate=1.0), ValueError,
     "exactly one of count and duration"),
    (lambda: random_traffic([truck()], speed=V, arrival_rate=-1.0, count=3), ValueError,
     "arrival_rate must be > 0"),
    (lambda: random_traffic([truck()], speed=V, headways=[1.0, 0.0]), ValueError,
     "headways must all be > 0"),
    (lambda: random_traffic([truck()] * 2, speed=V, headways=[1.0], probabilities=[1.0]),
     ValueError, "probabilities must be 2 values"),
    (lambda: random_traffic(pd.DataFrame({"v": [truck()]}), speed=V, headways=[1.0]),
     ValueError, "'vehicle' column"),
])
def test_bad_input(call, exc, match):
    with pytest.raises(exc, match=match):
        call()


# -- the guide -----------------------------------------------------------------------------------


def test_guide_code_runs():
    """The python blocks of docs/guide/bridges-and-events.md run, in order, in one namespace."""
    page = Path(__file__).resolve().parents[1] / "docs" / "guide" / "bridges-and-events.md"
    blocks = re.findall(r"^```python\n(.*?)^```", page.read_text(encoding="utf-8"),
                        flags=re.DOTALL | re.MULTILINE)
    assert len(blocks) >= 6
    namespace: dict = {"__name__": "guide_bridges_and_events"}
    for i, code in enumerate(blocks):
        exec(compile(code, f"bridges-and-events.md[block {i}]", "exec"), namespace)  # noqa: S102
    assert namespace["fit"].factors["stiffness_factor"] == pytest.approx(1.12, abs=1e-3)


def test_plots():
    # The notes' two figures (contact forces; deflection under each) and a sequence plot.
    import matplotlib.pyplot as plt

    res = decoupled_response(bridge(), truck(), None, speed=V)
    cplt = res.plot()
    assert isinstance(cplt, ct.ControlPlot)
    assert [len(a.lines) for a in cplt.axes[:, 0]] == [2, 3]
    seq = event_sequence(bridge(), [truck(), truck()], None, V)
    assert len(seq.plot().axes[0, 0].lines) == 2
    plt.close("all")


# -- a two-axle truck ----------------------------------------------------------------------------


def test_two_axle_truck_equals_two_sprung_masses_when_inertia_is_m_a_b():
    # With I = m a b (a, b: centre of mass to the axles) a rigid body is dynamically two point
    # masses m b / L and m a / L over the axles (Gillespie, Fundamentals of Vehicle Dynamics,
    # ch. 5), so the truck and a group of two sprung masses cross identically (rounding, 1e-9).
    from vbictl.vehicles import TwoAxleTruck

    m, wb, a = 3e4, 6.0, 2.0
    kf, cf, kr, cr = 1.2e6, 2e4, 2.0e6, 3e4
    tk = TwoAxleTruck(m, m * a * (wb - a), wb, a, kf, cf, kr, cr)
    pair = VehicleGroup([vb.SprungMass(m * (wb - a) / wb, kf, cf),
                         vb.SprungMass(m * a / wb, kr, cr)], [0.0, wb])
    assert tk.linear_model().static_load == pytest.approx(pair.linear_model().static_load)
    assert np.allclose(np.sort(tk.frequencies), np.sort(pair.frequencies), rtol=1e-12)
    road = lattice_profile(-10.0, 60.0, 0.1, seed=9)
    kw = {"speed": V, "bridge_start": 5.0, "dt": 0.1 / V}
    r1 = vb.crossing_response(bridge(n_modes=2), tk, road, **kw)
    r2 = vb.crossing_response(bridge(n_modes=2), pair, road, **kw)
    peak = np.max(np.abs(r2.displacement))
    assert np.max(np.abs(r1.displacement - r2.displacement)) < 1e-9 * peak
    assert np.allclose(r1.contact_force, r2.contact_force, rtol=1e-9)
    # and the equilibrium on a grade: both springs at their static deflection
    y = tk.equilibrium_state([0.3, 0.1], [0.02, 0.0])
    lm = tk.linear_model()
    f = lm.Cf @ y + lm.Dfz @ [0.3, 0.1] + lm.Dfzd @ [0.02, 0.0]
    assert np.allclose(f, 0.0, atol=1e-9)


def test_two_axle_truck_bad_input():
    from vbictl.vehicles import TwoAxleTruck

    with pytest.raises(ValueError, match=r"cg_from_front must be in \[0.0, 6.0\]"):
        TwoAxleTruck(3e4, 1e5, 6.0, 7.0, 1e6, 1e4, 1e6, 1e4)
    with pytest.raises(ValueError, match="pitch_inertia must be > 0"):
        TwoAxleTruck(3e4, 0.0, 6.0, 2.0, 1e6, 1e4, 1e6, 1e4)


def test_event_sequence_until_profile_end():
    # A profile that stops short of the far support: each event runs to the profile's end.
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    truck = vb.SprungMass.from_frequency(4e3, 3.0, 0.2)
    profile = vb.Profile(np.zeros(200), dx=0.1)  # 0 to 19.9 m
    seq = vb.event_sequence(bridge, [truck, truck], profile, 15.0, until="profile_end")
    for crossing in seq.crossings:
        assert crossing.position[-1] == pytest.approx(19.9)
    with pytest.raises(ValueError, match="covers stations"):
        vb.event_sequence(bridge, [truck], profile, 15.0)


# -- mixed speeds ------------------------------------------------------------------------------


def test_moving_forces_at_different_speeds_superpose_like_fryba():
    # Two constant forces entering together at 30 and 18 m/s: the deflection is the sum of
    # two Fryba solutions (linear bridge, forces independent of it), 1e-6 of the peak.
    b = vb.SimplySupportedBeam.from_frequency(30.0, 3.0, mass=9e4, damping_ratio=0.02,
                                              n_modes=3)
    group = VehicleGroup([vb.MovingForce(1e5), vb.MovingForce(6e4)], [0.0, 0.0],
                         speed_ratios=[1.0, 0.6])
    v = 30.0
    resp = vb.crossing_response(b, group, speed=v, dt=1 / (200 * b.frequencies[-1]))
    assert resp.position[-1] == pytest.approx(30.0 / 0.6)  # until the slower one leaves
    exact = sum(fryba_midspan(resp.time, L=30.0, EI=b.EI, mbar=b.mass_per_length, P=P,
                              v=speed, n_modes=3, zeta=0.02)
                for P, speed in ((1e5, 30.0), (6e4, 18.0)))
    assert np.max(np.abs(resp.displacement - exact)) <= 1e-6 * np.max(np.abs(exact))


@pytest.mark.parametrize("dx", [2.0, pytest.param(0.25, marks=pytest.mark.slow)])
def test_mixed_speed_group_fast_equals_python_control(dx):
    # Sprung masses at 20 and 26 m/s, the faster one starting 15 m behind, over a rough
    # road: the engine (default step) and interconnect() agree to 1e-5 of the peak, the
    # default step's accuracy (tests/test_simulate.py). The python-control path costs
    # ~0.1 s per node; a sample every 2 m (12 s) checks the same physics as every 0.25 m
    # (75 s, slow), whose kinks under two axles at two speeds put a node every ~0.1 m.
    b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4, damping_ratio=0.02)
    group = VehicleGroup([truck(8e3), truck(5e3)], [0.0, 15.0], speed_ratios=[1.0, 1.3])
    rng = np.random.default_rng(5)
    n = int(round(75.0 / dx)) + 1  # -20 to 55 m, the crossing's reach
    road = vb.Profile(np.cumsum(rng.normal(0, 1e-3 * np.sqrt(dx / 0.25), n)), dx=dx,
                      start=-20.0)
    fast = vb.crossing_response(b, group, road, 20.0, bridge_start=5.0)
    ref = vb.crossing_response(b, group, road, 20.0, bridge_start=5.0, method="reference")
    peak = np.max(np.abs(ref.displacement))
    assert np.max(np.abs(fast.displacement - ref.displacement)) <= 1e-5 * peak
    assert fast.contact_force.shape[1] == 2
    with pytest.raises(ValueError, match="speed_ratios"):
        VehicleGroup([truck(), truck()], [0.0, 1.0], speed_ratios=[1.0, 0.0])


def test_random_traffic_with_speeds_per_row():
    table = pd.DataFrame({"vehicle": [truck(2e3), truck(3e4)], "speed": [30.0, 22.0]})
    traffic = random_traffic(table, speed=25.0, headways=[1.0, 1.5, 2.0], seed=2)
    v = np.array([30.0, 22.0])[traffic.table_index]
    assert np.allclose(traffic.group.speed_ratios, v / 25.0)
    assert np.allclose(traffic.group.offsets, v * traffic.arrival_times)
    resp = vb.crossing_response(bridge(), traffic.group, speed=25.0)
    assert resp.contact_force.shape[1] == 4
