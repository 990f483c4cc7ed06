"""The vehicle's start: one keyword, ``start=``, with one meaning in every
crossing function -- ``"slope"``, ``"rest"``, ``"equilibrium"`` or a state -- and the study
notes' decoupled table reproduced with the start they used (at rest at the span entry)."""

import warnings

import control as ct
import numpy as np
import pytest

import vbictl as vb
from vbictl._linear_crossing import CrossingOperator
from vbictl.events import moving_load_response
from vbictl.units import inch

SPEED = 20.0
SLOPE = 2e-3  # the road's grade over its first intervals


@pytest.fixture(scope="module")
def case():
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    truck = vb.SprungMass.from_frequency(6e3, 3.0, 0.2)
    x = np.arange(0.0, 40.0, 0.25)
    # a steady grade, then a bump on the span: the start decides the first transient
    road = vb.Profile(SLOPE * x + 4e-3 * np.exp(-((x - 18.0) / 1.5) ** 2), dx=0.25)
    return bridge, truck, road


def test_the_conventions(case):
    bridge, truck, road = case
    W = truck.weight
    r0 = road.elevation[0]
    slope = vb.start_state(bridge, truck, road, SPEED)
    assert slope.tolist() == pytest.approx([0.0, 0.0, r0, SPEED * SLOPE], abs=1e-15)
    rest = vb.start_state(bridge, truck, road, SPEED, start="rest")
    assert rest.tolist() == [0.0, 0.0, r0, 0.0]
    # off the span the coupled static equilibrium is the vehicle at rest on an unloaded bridge
    assert vb.start_state(bridge, truck, road, SPEED, start="equilibrium",
                          bridge_start=2.0).tolist() == rest.tolist()
    # on the span (the vehicle 5 m in) the bridge is deflected by the model's static solution
    eq = vb.start_state(bridge, truck, road, SPEED, start="equilibrium", bridge_start=-5.0)
    w_static = bridge.static_deflection(W, load_at=5.0, at=5.0)
    phi = float(bridge.mode_shapes(5.0)[0])
    assert eq[0] * phi == pytest.approx(-w_static, rel=1e-12)
    assert eq[1] == 0.0 and eq[3] == 0.0 and eq[2] == pytest.approx(eq[0] * phi, rel=1e-12)
    # a crawl from static equilibrium on the span has no start transient: the deflection
    # follows the static influence line as the load creeps; from "rest" the bridge swings
    def crawl(start):
        r = vb.crossing_response(bridge, truck, None, 0.01, bridge_start=-5.0, start=start,
                                 duration=1.0, output_points=[5.0])
        return np.max(np.abs(r.displacement + W * bridge.influence(5.0 + r.position, 5.0)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the equilibrium start is what the warning advises
        assert crawl("equilibrium") <= 1e-4 * w_static  # measured 6.7e-5: the creep itself
    # from rest the undeflected bridge takes the load at once, a step load: said so
    with pytest.warns(vb.StartOnSpanWarning, match=r"starts on the span \(an axle at s = 5 m "
                      r"of .*bridge_start = -5 m\) with start='rest'"):
        assert crawl("rest") >= 0.5 * w_static


def test_the_slope_start_reads_the_interval_ahead_on_a_shifted_road(case):
    # r'(0+): a road shifted back by whole samples puts station 0 on a sample, and
    # (0 - start) / dx rounded to just below it (1559.9999999999998 for 39.624 m at 1 in):
    # the start took the slope of the interval behind the vehicle, which the first step no
    # longer reads -- a Monte Carlo over offsets read 11 % off a body acceleration
    bridge, truck, _ = case
    x = np.arange(0.0, 100.0, inch)
    road = vb.Profile(1e-3 * np.sin(2 * np.pi * x / 3.1) + 2e-4 * np.sin(2 * np.pi * x / 0.7),
                      dx=inch)
    checked = 0
    for m in (1, 37, 1560, 2001):
        offset = m * inch
        shifted = road.shift(-offset)
        checked += bool(np.floor((0.0 - shifted.start) / inch) != m)  # rounds below
        ahead = road.slope_at(offset + 0.5 * inch)  # the interval [offset, offset + dx]
        got = vb.start_state(bridge, truck, shifted, SPEED)
        assert got[3] == pytest.approx(SPEED * ahead, rel=1e-9)
        batch = vb.batch_crossings(bridge, truck, [shifted, road.shift(-(m + 1) * inch)],
                                   [SPEED, SPEED], bridge_start=20.0)
        one = vb.crossing_response(bridge, truck, shifted, SPEED, bridge_start=20.0)
        # the batch starts each member as its single crossing does (measured <= 1.3e-15)
        assert batch["max_contact_force"][0] == pytest.approx(one.max_contact_force, rel=1e-12)
    assert checked >= 1  # the case is there: some station 0 rounds below its sample


def test_a_span_behind_the_start_is_refused(case):
    bridge, truck, _ = case
    # the span [-L - 1, -1] m lies behind station 0, where the vehicle starts: it was a
    # reshape error of numpy's
    with pytest.raises(ValueError, match="lies behind the vehicle, which starts at station 0: "
                       "there is nothing to cross"):
        vb.crossing_response(bridge, truck, None, SPEED, bridge_start=-bridge.length - 1.0)
    with pytest.raises(ValueError, match="nothing to cross"):
        vb.batch_crossings(bridge, truck, None, SPEED, bridge_start=-bridge.length - 1.0)


def test_states_given_as_arrays(case):
    bridge, truck, road = case
    bridge_state = [1e-3, -2e-3]
    got = vb.start_state(bridge, truck, road, SPEED, start=[0.01, 0.02],
                         initial_state=bridge_state)
    assert got.tolist() == [1e-3, -2e-3, 0.01, 0.02]
    full = [1e-3, 0.0, 0.0, 0.1]
    assert vb.start_state(bridge, truck, road, SPEED, start=full).tolist() == full
    assert vb.start_state(bridge, truck, road, SPEED, initial_state=full).tolist() == full
    # a bridge state replaces the convention's bridge part; the vehicle part stays
    on = vb.start_state(bridge, truck, road, SPEED, start="rest", initial_state=bridge_state,
                        bridge_start=-5.0)
    zc = road.elevation[0] + float(bridge.mode_shapes(5.0)[0]) * 1e-3
    assert on[2:].tolist() == pytest.approx([zc, 0.0])


@pytest.mark.parametrize("kwargs, match", [
    ({"start": "moving"}, "start must be one of 'slope', 'rest', 'equilibrium'"),
    ({"start": None}, "start must be one of"),
    ({"start": [1.0, 2.0, 3.0]}, "the vehicle's 2 states or the full 4-value state; got 3"),
    ({"start": [[1.0, 2.0]]}, "start must be a 1-D array"),
    ({"start": "rest", "initial_state": [0, 0, 0, 0]}, "fixes the vehicle's start too"),
    ({"start": [0.0] * 4, "initial_state": [0.0, 0.0]}, "the vehicle's 2 states; got 4"),
    ({"initial_state": [0.0] * 3}, "initial_state must have 4 values"),
])
def test_bad_starts(case, kwargs, match):
    bridge, truck, road = case
    with pytest.raises((ValueError, TypeError), match=match):
        vb.crossing_response(bridge, truck, road, SPEED, **kwargs)


@pytest.mark.parametrize("start", ["slope", "rest", "equilibrium", [1e-3, 0.05]])
def test_every_crossing_function_starts_the_same(case, start):
    """crossing_response (both methods), batch_crossings, notes_euler_response, the
    decoupled method, event sequences, platoons, studies and the linear operator."""
    bridge, truck, road = case
    y0 = vb.start_state(bridge, truck, road, SPEED, start=start, bridge_start=1.0)
    one = vb.crossing_response(bridge, truck, road, SPEED, bridge_start=1.0, start=start)
    assert one.x[:, 0].tolist() == y0.tolist()
    # the reference path (python-control, DOP853 at 1e-10: 10 s a crossing here) over the
    # whole crossing for a given state, over the first 6 m (the start transient, the
    # vehicle's first 1.5 periods) for the named starts ("rest" runs whole in the next test)
    until = 6.0 if isinstance(start, str) else "exit"
    ref = vb.crossing_response(bridge, truck, road, SPEED, bridge_start=1.0, start=start,
                               method="reference", until=until)
    assert ref.x[:, 0].tolist() == y0.tolist()
    # RK4 at the default step against DOP853: the start transient is integrated alike
    k = ref.time.size
    assert k > 20 and np.allclose(ref.time, one.time[:k], rtol=0, atol=1e-12)
    assert np.max(np.abs(ref.displacement - one.displacement[:k])) <= (
        1e-5 * one.max_displacement)
    batch = vb.batch_crossings([bridge] * 2, truck, road, np.array([SPEED, SPEED]),
                               bridge_start=1.0, start=start)
    assert batch["final_state"][0] == pytest.approx(one.final_state, rel=1e-10, abs=1e-15)
    assert batch["daf"][1] == pytest.approx(one.daf(), rel=1e-10)
    euler = vb.notes_euler_response(bridge, truck, road, SPEED, bridge_start=1.0, start=start)
    z = y0[2] if isinstance(start, str) else start[0]
    assert euler["vehicle_acceleration"][0] == pytest.approx(
        -(truck.stiffness * (z - road.elevation[0])
          + truck.damping * (y0[3] - SPEED * SLOPE)) / truck.mass)
    dec = vb.decoupled_response(bridge, truck, road, SPEED, bridge_start=1.0, start=start)
    assert dec.coupled.x[:, 0].tolist() == y0.tolist()
    assert dec.vehicle_only.x[2:, 0].tolist() == y0[2:].tolist()
    seq = vb.event_sequence(bridge, [truck, truck], road, SPEED, bridge_start=1.0, start=start)
    assert seq.crossings[0].x[:, 0].tolist() == y0.tolist()
    assert seq.crossings[1].x[2:, 0].tolist() == y0[2:].tolist()  # its own vehicle start
    platoon = vb.platoon_response(bridge, [truck], [], road, SPEED, bridge_start=1.0,
                                  start=start)
    assert platoon.x[:, 0].tolist() == y0.tolist()
    op = CrossingOperator(bridge, truck, road, SPEED, bridge_start=1.0, start=start)
    assert np.max(np.abs(op.response()["deflection"][:, 0] - one.displacement)) <= (
        1e-12 * one.max_displacement)


def test_studies_take_the_start(case):
    bridge, truck, road = case
    scenario = vb.Scenario(span=20.0, bridge_frequency=4.0, bridge_mass=5e4, vehicle_mass=6e3,
                           vehicle_frequency=3.0, speed=SPEED, approach=1.0, profile=road)
    ds = vb.sweep({"start": ["slope", "rest"]}, scenario)
    for s in ("slope", "rest"):
        one = vb.crossing_response(bridge, truck, road, SPEED, bridge_start=1.0, start=s)
        assert float(ds["daf"].sel(start=s)) == pytest.approx(one.daf(), rel=1e-10)
    assert float(ds["daf"].sel(start="slope")) != float(ds["daf"].sel(start="rest"))
    with pytest.raises(ValueError, match="start must be one of"):
        vb.Scenario(start="parked").build()


def test_decoupled_takes_a_full_initial_state(case):
    # It raised "2 n_modes = 2 values, got 4": a full state is the coupled
    # start, and its vehicle part the vehicle-alone start.
    bridge, truck, road = case
    r0 = road.elevation[0]
    full = vb.decoupled_response(bridge, truck, road, SPEED, initial_state=[0, 0, r0, 0])
    rest = vb.decoupled_response(bridge, truck, road, SPEED, start="rest")
    assert full.comparison().equals(rest.comparison())
    # a given bridge state is every bridge-alone run's start too
    moving = vb.decoupled_response(bridge, truck, road, SPEED, initial_state=[1e-3, 0.0])
    assert moving.decoupled.modal_states[0].tolist() == [1e-3, 0.0]
    assert moving.coupled_force.modal_states[0].tolist() == [1e-3, 0.0]


def test_grinding_fixes_only_the_samples_the_start_depends_on(case):
    bridge, truck, road = case
    samples = {s: CrossingOperator(bridge, truck, road, SPEED, bridge_start=1.0,
                                   start=s).start_samples().tolist()
               for s in ("slope", "rest")}
    # station 0 is sample 0: the slope start reads samples 0 and 1, the rest start sample 0
    assert samples == {"slope": [0, 1], "rest": [0]}
    given = CrossingOperator(bridge, truck, road, SPEED, bridge_start=1.0, start=[0.0, 0.0])
    assert given.start_samples().size == 0


def test_the_reference_path_is_python_control_from_start_state(case):
    # interconnect + control.input_output_response from X0 = start_state(...) is the
    # crossing: what crossing_response(method="reference") runs, done by hand
    bridge, truck, road = case
    # the case's road sampled every 1 m, not 0.25 m: the solvers step through every kink of
    # the linearly interpolated slope, and four times fewer halve this test (22 s -> 12 s)
    road = vb.Profile(road.elevation[::4], dx=4 * road.dx)
    resp = vb.crossing_response(bridge, truck, road, SPEED, start="rest", method="reference")
    sys = vb.interconnect(bridge, truck, SPEED)
    t = resp.time
    # the slope jumps at the samples: an input point just before each node as well
    t_in = np.sort(np.concatenate([t, t[1:] - 1e-9]))
    x = np.minimum(SPEED * t_in + 1e-10 * np.isin(t_in, t), road.end - 1e-9)
    u = np.vstack([road.elevation_at(x), SPEED * road.slope_at(x)])
    pc = ct.input_output_response(sys, t_in, u, t_eval=t, solve_ivp_method="DOP853",
                                  X0=vb.start_state(bridge, truck, road, SPEED, start="rest"),
                                  solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-14,
                                                    "max_step": road.dx / SPEED})
    w = pc.outputs[sys.output_labels.index("deflection")]
    assert np.max(np.abs(w - resp.displacement)) <= 1e-7 * resp.max_displacement


# --------------------------------------------------------------------------- the notes' table
NOTES_TABLE_IN = {"vehicle only": -0.4743, "vehicle with bridge": -0.4622,
                  "vehicle-bridge model": -0.4708}


def test_the_notes_decoupled_table_at_rest(shared_data):
    """At rest at the span entry all three rows come within 0.4 % of the notes:
    the vehicle-only force integrated exactly, the coupled model with the notes' forward
    Euler, and the bridge alone under that coupled force. vbictl's default start (riding
    the first slope) puts the vehicle-only row 8 % off."""
    profile = vb.datasets.load_profile("i76/I76-span3.csv")
    bridge, truck = vb.examples.notes_bridge_140ft(), vb.examples.notes_test_truck()
    v = vb.examples.NOTES_SPEED
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        dec = vb.decoupled_response(bridge, truck, profile, v, until=profile.end, start="rest")
        slope = vb.decoupled_response(bridge, truck, profile, v, until=profile.end)
    euler = vb.notes_euler_response(bridge, truck, profile, v, start="rest")
    alone = moving_load_response(bridge, euler["time"].to_numpy(),
                                 euler["contact_force"].to_numpy(), v)
    got = {"vehicle only": dec.decoupled.displacement.min() / inch,
           "vehicle with bridge": alone.displacement.min() / inch,
           "vehicle-bridge model": euler["deflection"].min() / inch}
    for row, notes in NOTES_TABLE_IN.items():
        assert got[row] == pytest.approx(notes, rel=4e-3), row
    assert slope.decoupled.displacement.min() / inch < 1.08 * NOTES_TABLE_IN["vehicle only"]


def test_grind_for_bridge_and_assess_take_the_start():
    # the LP's operator and the re-simulation of the ground road start alike: the LP's DAF
    # is the re-simulated one to rounding, whatever the start
    from vbictl.units import ft, inch

    x = np.arange(0, 180 * ft, 2 * inch)
    road = vb.Profile(0.1 * inch * np.sin(2 * np.pi * x / (20 * ft)) * (x > 20 * ft),
                      dx=2 * inch)
    bridge, truck = vb.examples.notes_bridge_140ft(), vb.examples.notes_test_truck()
    res = vb.grind_for_bridge(road, bridge, truck, [720 * inch], bridge_start=20 * ft,
                              start="rest")
    assert res.feasible and res.lp_difference < 1e-9
    a = vb.assess(road, bridge, truck, [720 * inch], bridge_start=20 * ft, start="rest",
                  remedies=False)
    one = vb.crossing_response(bridge, truck, road, 720 * inch, bridge_start=20 * ft,
                               start="rest")
    assert a.crossings["daf"][0] == pytest.approx(one.daf(), rel=1e-9)
    assert a.settings["start"] == "rest"


class _Tilted(vb.SprungMass):
    """A model with its own equilibrium: the batch must call it, not the parent's shortcut."""

    def equilibrium_state(self, zc, zc_dot):
        return super().equilibrium_state(zc, zc_dot) + np.array([1e-3, 0.0])


@pytest.mark.parametrize("start", ["slope", "rest", "equilibrium"])
def test_a_batch_makes_its_members_starts_together_with_each_ones_bits(case, start):
    # batch_crossings forms the named starts of members that differ only by their roads in
    # one call (StartContact.named_states); each row must be the member's own start_state
    from vbictl import _crossing

    bridge, _, road = case
    rng = np.random.default_rng(3)
    # from 10 m before station 0: the rear axles of the truck and the group start there
    roads = [vb.Profile(np.concatenate([np.zeros(40), road.elevation])
                        + rng.normal(0, 1e-3, len(road) + 40), dx=road.dx, start=-10.0)
             for _ in range(4)]
    vehicles = [vb.SprungMass.from_frequency(6e3, 3.0, 0.2), vb.QuarterCar(500, 50, 2e4, 1e3, 2e5),
                vb.GoldenCar(), vb.TwoAxleTruck(2e4, 8e4, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4),
                vb.VehicleGroup([vb.SprungMass.from_frequency(6e3, 3.0, 0.2),
                                 vb.QuarterCar(500, 50, 2e4, 1e3, 2e5)], [0.0, 4.0]),
                _Tilted.from_frequency(6e3, 3.0, 0.2)]
    bridge_start = 6.0 if start == "equilibrium" else 0.0  # on the span: a deflection
    for vehicle in vehicles:
        contact = _crossing.StartContact.of(bridge, vehicle, bridge_start)
        r0, g0 = _crossing.start_tables(roads, contact.axles)
        lm = vehicle.linear_model()
        speeds = SPEED * np.array([1.0, 1.5, 0.7, 1.0])  # a sweep's: one a road
        for speed in (SPEED, speeds[:, None]):
            together = contact.named_states(vehicle, lm.A.shape[0], r0[0], g0[0], speed,
                                            start, bridge.modal_stiffness, lm.static_load)
            for road_k, v, row in zip(roads, np.broadcast_to(speed, (4, 1))[:, 0], together,
                                      strict=True):
                alone = vb.start_state(bridge, vehicle, road_k, v, start=start,
                                       bridge_start=bridge_start)
                np.testing.assert_array_equal(row, alone)
    tilted = vb.start_state(bridge, vehicles[-1], roads[0], SPEED, start=start)
    assert tilted[bridge.n_modes * 2] == pytest.approx(
        vb.start_state(bridge, vehicles[0], roads[0], SPEED, start=start)[2 * bridge.n_modes]
        + 1e-3, abs=1e-12)
