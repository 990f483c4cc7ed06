"""Crossing simulation, verified in three rings (DESIGN.md 4): closed forms, a tight
reference solver, and agreement between the fast engine and python-control."""

import warnings

import control as ct
import numpy as np
import pytest
from _reference import fryba_midspan, random_walk_profile, solve_crossing, solve_crossing_models

import vbictl as vb
from vbictl.units import ft, g, inch, kmh, lbf, slinch

try:
    import numba  # noqa: F401
except ImportError:  # pragma: no cover - depends on the environment
    HAVE_NUMBA = False
else:
    HAVE_NUMBA = True
needs_numba = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

# The notes' 140 ft bridge and test truck (study notes, "more representative" set).
L140 = 140 * ft
EI140 = 34.5908e12 * lbf * inch**2
M140 = 2000 * slinch / L140


def notes_bridge(**kw):
    return vb.SimplySupportedBeam(L140, EI140, M140, **kw)


def notes_truck():
    return vb.SprungMass.from_frequency(200 * slinch, 3.2, 0.2)



rough_profile = random_walk_profile

# -- ring 1: closed forms ----------------------------------------------------------------------


@pytest.mark.parametrize("n_modes", [1, 5])
@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_fryba_moving_force(n_modes, zeta):
    # Fryba (1972) moving constant force, modal series in closed form (tests/_reference.py);
    # tolerance 1e-6 of the peak (the engine's accuracy target), with time past the exit to
    # cover free vibration.
    # dt: 200 steps per period of the highest mode (the default 50 gives ~1e-5).
    bridge = notes_bridge(damping_ratio=zeta, n_modes=n_modes)
    P, v = 1e5, 30.0
    dt = 1 / (200 * bridge.frequencies[-1])
    resp = vb.crossing_response(bridge, vb.MovingForce(P), speed=v, duration=1.5 * L140 / v,
                                dt=dt)
    exact = fryba_midspan(resp.time, L=L140, EI=EI140, mbar=M140, P=P, v=v,
                          n_modes=n_modes, zeta=zeta)
    peak = np.max(np.abs(exact))
    assert np.max(np.abs(resp.displacement - exact)) <= 1e-6 * peak
    assert resp.contact_force == pytest.approx(P)  # the force never changes


def test_crawl_daf_model_is_one_and_beam_is_96_over_pi4():
    # Speed parameter alpha = v / (2 f L) = 0.002: quasi-static. Fryba: the dynamic increment
    # is O(alpha), so |DAF - 1| < 0.5 %. The "beam" reference is W L^3 / 48 EI, the one-mode
    # model's 2 W L^3 / (pi^4 EI): their ratio is 96 / pi^4 exactly (DESIGN.md 2).
    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4, damping_ratio=0.05)
    v = 2 * 4.0 * 25.0 * 0.002
    resp = vb.crossing_response(bridge, vb.MovingForce(1e5), speed=v)
    assert resp.daf("model") == pytest.approx(1.0, abs=5e-3)
    assert resp.daf("beam") / resp.daf("model") == pytest.approx(96 / np.pi**4, rel=1e-12)
    assert resp.static_displacement("beam") == pytest.approx(1e5 * 25.0**3 / (48 * bridge.EI))
    assert resp.static_displacement("model") == pytest.approx(
        2 * 1e5 * 25.0**3 / (np.pi**4 * bridge.EI), rel=1e-12)


def test_sprung_mass_steady_state_on_sinusoid_matches_transfer_function():
    # Rigid road (the bridge is never reached): contact-force amplitude in steady state is
    # |H(jw)| A with H = H_zc + jw H_zc_dot from the vehicle's own StateSpace. The profile is
    # sampled at lambda/400, whose chordal error is < 1e-5 relative; tolerance 1e-4.
    truck = notes_truck()
    lam, A, v = 20 * ft, 0.01, 720 * inch
    dx = lam / 400
    x = np.arange(0, 60 * lam + dx / 2, dx)
    profile = vb.Profile(A * np.sin(2 * np.pi * x / lam), dx)
    bridge = notes_bridge()
    resp = vb.crossing_response(bridge, truck, profile, v, bridge_start=1e4,
                                until=float(x[-1]))
    steady = resp.position > 30 * lam  # 20 % damping: the transient has decayed by e^-40
    dyn = resp.contact_force[steady] - truck.weight
    w = 2 * np.pi * v / lam
    # the truck is driven by the road's vertical velocity: per metre of elevation, j w times
    expected = abs(1j * w * truck(1j * w)[0, 0]) * A
    # The sampled profile's slope is a staircase, so the damper force jumps at every sample
    # by c v (slope change); node values are right limits, off the smooth sinusoid's force by
    # at most c v A (2 pi / lambda)^2 dx / 2. That bound, plus 1e-5, is the tolerance.
    staircase = truck.damping * v * A * (2 * np.pi / lam) ** 2 * dx / 2
    assert abs(0.5 * (dyn.max() - dyn.min()) - expected) <= staircase + 1e-5 * expected


def test_yang_lin_yau_small_mass_limit():
    # Yang, Lin & Yau (2004): for a vehicle much lighter than the bridge, the contact point
    # follows the moving-load deflection under it,
    #   u(t) = q_st/(1-S^2) [sin^2(pi v t/L) - S sin(w_b t) sin(pi v t/L)],  S = pi v/(L w_b),
    # i.e. components at 0, v/L and f_b +- v/(2L); the vehicle adds its own f_v. Check the
    # contact point against this closed form (1e-4 of its peak; the mass ratio is 1e-6).
    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=1e5)
    m = 0.1
    veh = vb.SprungMass.from_frequency(m, 7.0, 0.0)
    v = 15.0
    resp = vb.crossing_response(bridge, veh, speed=v)
    t = resp.time
    wb = 2 * np.pi * 4.0
    S = np.pi * v / (25.0 * wb)
    q_st = -m * g / bridge.modal_stiffness[0]
    u = q_st / (1 - S**2) * (np.sin(np.pi * v * t / 25.0) ** 2
                             - S * np.sin(wb * t) * np.sin(np.pi * v * t / 25.0))
    zc = bridge.mode_shapes(resp.position)[:, 0] * resp.modal_states[:, 0]
    assert np.max(np.abs(zc - u)) <= 1e-4 * np.max(np.abs(u))
    # Spectral content of the vehicle acceleration: a least-squares fit on exactly these
    # frequencies (and f_v) explains it to 1e-4 of its peak.
    freqs = [v / 25.0, 4.0 - v / 50.0, 4.0 + v / 50.0, 7.0]
    basis = [np.ones_like(t)]
    for f in freqs:
        basis += [np.cos(2 * np.pi * f * t), np.sin(2 * np.pi * f * t)]
    basis = np.array(basis).T
    acc = resp.vehicle_acceleration
    coef, *_ = np.linalg.lstsq(basis, acc, rcond=None)
    assert np.max(np.abs(basis @ coef - acc)) <= 1e-4 * np.max(np.abs(acc))


def test_free_vibration_after_exit_keeps_its_amplitude():
    # Undamped bridge, vehicle gone: the modal amplitude sqrt(q^2 + (q'/w)^2) is constant.
    # RK4's amplitude error per step is (w dt)^6 / 144; at 100 steps per period over ~10
    # periods that is < 1e-7, so 1e-6 is the test's tolerance.
    bridge = notes_bridge()
    truck = notes_truck()
    v = 720 * inch
    T = L140 / v
    resp = vb.crossing_response(bridge, truck, speed=v, duration=T + 3.0, dt=1 / 300)
    after = resp.position > L140 + 1e-9
    q, qd = resp.modal_states[after, 0], resp.modal_states[after, 1]
    amp = np.hypot(q, qd / bridge.circular_frequencies[0])
    assert np.ptp(amp) <= 1e-6 * amp.mean()


# -- ring 2: reference solvers and python-control ----------------------------------------------


@pytest.fixture(scope="module")
def coupled_case():
    # A short bridge over a rough road, heavy vehicle: strong coupling.
    L, v = 25.0, 20.0
    bridge = vb.SimplySupportedBeam.from_frequency(L, 4.0, mass=5e4, n_modes=1)
    veh = vb.SprungMass.from_frequency(8e3, 3.0, 0.1)
    profile = rough_profile(60.0, 0.5, 2e-3, seed=1, start=-5.0)
    t_end = (10.0 + L) / v
    return bridge, veh, profile, v, 10.0, t_end



_ref = solve_crossing_models

def test_fast_reference_and_solve_ivp_agree(coupled_case):
    # fast (RK4) vs an independent DOP853 solve (rtol 1e-11, restarted at each breakpoint).
    # With the default step (50 per period) the fast engine is within 1e-5 of the peak;
    # with 4x finer steps, RK4's h^4 makes that 1e-5 / 256 < 1e-7.
    bridge, veh, profile, v, start, _ = coupled_case
    fast = vb.crossing_response(bridge, veh, profile, v, bridge_start=start)
    ref = _ref(bridge, veh, profile, v, start, fast.time)
    peak = np.max(np.abs(ref["w_mid"]))
    assert np.max(np.abs(fast.displacement - ref["w_mid"])) <= 1e-5 * peak
    assert np.max(np.abs(fast.contact_force - ref["contact"])) <= 1e-5 * veh.weight
    assert np.max(np.abs(fast.vehicle_acceleration - ref["accel"])) <= 1e-5 * g
    dt_fine = vb.time_step_limit(bridge, veh, v) * 8 / 200
    fine = vb.crossing_response(bridge, veh, profile, v, bridge_start=start, dt=dt_fine)
    ref_fine = _ref(bridge, veh, profile, v, start, fine.time)
    assert np.max(np.abs(fine.displacement - ref_fine["w_mid"])) <= 1e-7 * peak
    assert np.max(np.abs(fine.contact_force - ref_fine["contact"])) <= 1e-7 * veh.weight


@pytest.mark.slow  # python-control's simulator at 1e-10 takes ~20 s here; .ci/run runs it
def test_python_control_reference_and_solve_ivp_agree(coupled_case):
    # python-control's input_output_response on interconnect() vs the independent DOP853
    # solve: within 1e-7 of the peak (the default run checks python-control's path on
    # other cases: tests/test_start.py, test_bridges.py, test_modal.py)
    bridge, veh, profile, v, start, _ = coupled_case
    pc = vb.crossing_response(bridge, veh, profile, v, bridge_start=start, method="reference")
    ref = _ref(bridge, veh, profile, v, start, pc.time)
    peak = np.max(np.abs(ref["w_mid"]))
    assert np.max(np.abs(pc.displacement - ref["w_mid"])) <= 1e-7 * peak
    interior = slice(1, -1)  # node values are one-sided limits; both agree inside
    assert np.max(np.abs(pc.contact_force - ref["contact"])[interior]) <= 1e-7 * veh.weight


def test_fast_engine_is_fourth_order(coupled_case):
    # Halving the step divides the error by ~2^4. Coarse profile spacing (2 m) so that the
    # step, not the profile breakpoints, sets the grid.
    bridge, veh, _, v, start, _ = coupled_case
    profile = rough_profile(60.0, 2.0, 4e-3, seed=2, start=-6.0)
    errors, steps = [], []
    for dt in (0.02, 0.01, 0.005):
        r = vb.crossing_response(bridge, veh, profile, v, bridge_start=start, dt=dt)
        ref = _ref(bridge, veh, profile, v, start, r.time)
        errors.append(np.max(np.abs(r.displacement - ref["w_mid"])))
        steps.append(np.max(np.diff(r.time)))
    orders = np.log(np.array(errors[:-1]) / errors[1:]) / np.log(np.array(steps[:-1]) / steps[1:])
    assert np.all((orders > 3.5) & (orders < 4.6)), orders


@pytest.mark.parametrize("n_modes", [1, 3, pytest.param(10, marks=pytest.mark.slow)])
def test_classical_coupled_benchmark(n_modes):
    # The classical sprung-mass benchmark (Yang & Yau 1997; Biggs): L = 25 m, E = 2.87e9 Pa,
    # I = 2.9 m^4, mbar = 2303 kg/m, 5750 kg on 1595 kN/m, 100 km/h, smooth road.
    # Peaks against the tight reference solve: 1e-6 relative (at 200 steps per period of the
    # highest coupled frequency; the default 50 gives ~1e-5).
    bridge = vb.SimplySupportedBeam(25.0, 2.87e9 * 2.9, 2303.0, n_modes=n_modes)
    veh = vb.SprungMass(5750.0, 1595e3, 0.0)
    v = 100 * kmh
    resp = vb.crossing_response(bridge, veh, speed=v, dt=vb.time_step_limit(bridge, veh, v) / 25)
    ref = solve_crossing(L=25.0, EI=2.87e9 * 2.9, mbar=2303.0, n_modes=n_modes, zeta_b=0.0,
                         m=5750.0, k=1595e3, c=0.0, v=v, bridge_start=0.0,
                         t_end=resp.time[-1], t_eval=resp.time)
    assert resp.max_displacement == pytest.approx(np.max(np.abs(ref["w_mid"])), rel=1e-6)
    assert resp.max_vehicle_acceleration == pytest.approx(np.max(np.abs(ref["accel"])),
                                                          rel=1e-5)


def test_interconnect_is_a_named_python_control_system():
    bridge = notes_bridge(n_modes=2)
    sys = vb.interconnect(bridge, notes_truck(), speed=720 * inch, bridge_start=3.0)
    assert isinstance(sys, ct.InterconnectedSystem)
    assert sys.input_labels == ["r", "r_dot"]
    assert sys.output_labels == ["deflection", "contact_force", "vehicle_acceleration"]
    assert sys.nstates == 6
    assert not set(sys.output_labels) & set(sys.state_labels)


# -- behaviour ---------------------------------------------------------------------------------


def test_response_is_time_response_data_with_pandas_and_plot():
    resp = vb.crossing_response(notes_bridge(), notes_truck(), speed=720 * inch)
    assert isinstance(resp, ct.TimeResponseData)
    df = resp.to_pandas()
    for col in ("time", "deflection", "contact_force", "vehicle_acceleration", "r", "r_dot",
                "eta[0]", "z"):
        assert col in df.columns
    assert resp.position[0] == 0 and resp.position[-1] == pytest.approx(L140)
    assert resp.final_state.shape == (4,)
    cplt = resp.plot()
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (3, 1)
    assert [len(lines) for lines in cplt.lines[:, 0]] == [1, 1, 1]
    again = resp.plot(ax=cplt.axes, label="again")        # overlays, python-control style
    assert again.figure is cplt.figure and len(cplt.axes[0, 0].lines) == 2
    import matplotlib.pyplot as plt

    plt.close("all")


def test_multi_event_continues_from_final_state():
    # The next event starts from the bridge's final state: a moving force that leaves,
    # then a second "event" whose vehicle never reaches the bridge, equals one longer run.
    bridge = notes_bridge(damping_ratio=0.01)
    P, v = 1e5, 20.0
    dt = 1 / 200
    whole = vb.crossing_response(bridge, vb.MovingForce(P), speed=v, duration=L140 / v + 1.0,
                                 dt=dt)
    first = vb.crossing_response(bridge, vb.MovingForce(P), speed=v, dt=dt)
    second = vb.crossing_response(bridge, vb.MovingForce(P), speed=v, bridge_start=1e6,
                                  initial_state=first.final_bridge_state, duration=1.0, dt=dt)
    # Off the span the grids of `whole` and `second` have equal steps, so they agree to
    # rounding; both follow Fryba's free vibration to RK4 accuracy (dt: 67 steps per period).
    tail = whole.displacement[-second.time.size:]
    assert np.max(np.abs(second.displacement - tail)) <= 1e-12 * np.max(np.abs(tail))
    exact = fryba_midspan(first.time[-1] + second.time, L=L140, EI=EI140, mbar=M140, P=P,
                          v=v, n_modes=1, zeta=0.01)
    assert np.max(np.abs(second.displacement - exact)) <= 1e-5 * np.max(np.abs(first.displacement))


def test_daf_window_notes_convention():
    resp = vb.crossing_response(notes_bridge(), notes_truck(), speed=720 * inch)
    whole = resp.daf()
    notes = resp.daf(window="notes")
    assert notes <= whole
    s = resp.position
    mask = (s >= 0) & (s <= 0.55 * L140)
    assert notes == pytest.approx(np.max(np.abs(resp.displacement[mask]))
                                  / resp.static_displacement())
    with pytest.raises(ValueError, match="window"):
        resp.daf(window=(10.0, 5.0))


def test_batch_equals_single_runs():
    # Different bridges, vehicles and speeds in one batch: each member equals its own run.
    L = 30.0
    bridges = [vb.SimplySupportedBeam.from_frequency(L, f, mass=m, damping_ratio=0.02)
               for f, m in [(2.5, 8e4), (3.5, 1.2e5), (5.0, 6e4)]]
    vehicles = [vb.SprungMass.from_frequency(m, f, 0.15) for m, f in [(1e4, 2.0), (2e4, 3.0),
                                                                      (5e3, 4.0)]]
    speeds = np.array([15.0, 25.0, 32.0])
    profile = rough_profile(L + 20, 0.25, 1e-3, seed=3, start=-1.0)
    dt = 1 / 400
    res = vb.batch_crossings(bridges, vehicles, profile, speeds, bridge_start=5.0, dt=dt)
    for i in range(3):
        one = vb.crossing_response(bridges[i], vehicles[i], profile, speeds[i], bridge_start=5.0,
                                   dt=dt * speeds.min() / speeds[i])
        assert res["max_displacement"][i] == pytest.approx(one.max_displacement, rel=1e-9)
        assert res["max_contact_force"][i] == pytest.approx(one.max_contact_force, rel=1e-9)
        assert res["daf"][i] == pytest.approx(one.daf(), rel=1e-9)
        assert res["max_vehicle_acceleration"][i] == pytest.approx(one.max_vehicle_acceleration,
                                                                   rel=1e-9)
        assert np.allclose(res["final_state"][i], one.final_state, rtol=1e-9, atol=1e-15)


@pytest.mark.parametrize("vehicle_kind, n_modes", [("sprung", 1), ("sprung", 30),
                                                   ("truck", 3), ("truck", 30)])
@pytest.mark.parametrize("bridges_kind", ["own", "three"])
def test_batch_static_references_equal_the_single_ones(vehicle_kind, n_modes, bridges_kind):
    # batch_crossings takes every member's static reference at once: one influence line
    # per axle for each distinct bridge (every member its own, or three shared by 150),
    # scaled for one axle, else BLAS products in blocks of members (150 members cross a
    # block boundary). Each must equal static_reference of that member alone.
    from vbictl.simulate import _static_references, static_reference

    rng = np.random.default_rng(4)
    B, L = 150, 25.0
    n_bridges = B if bridges_kind == "own" else 3
    distinct = [vb.SimplySupportedBeam.from_frequency(L, f, mass=m, n_modes=n_modes)
                for f, m in zip(rng.uniform(2, 6, n_bridges), rng.uniform(5e4, 2e5, n_bridges))]
    bridges = [distinct[i % n_bridges] for i in range(B)]
    if vehicle_kind == "sprung":
        vehicles = [vb.SprungMass.from_frequency(m, 3.0, 0.1) for m in rng.uniform(5e3, 3e4, B)]
    else:
        vehicles = [vb.TwoAxleTruck(m, 8 * m, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4)
                    for m in rng.uniform(1e4, 3e4, B)]
    pts = np.array([0.3 * L, 0.5 * L])
    loads = np.stack([v.linear_model().static_load for v in vehicles])
    K = np.stack([b.modal_stiffness for b in bridges])
    got = _static_references(bridges, vehicles, loads, K, "model", pts)
    want = np.array([[static_reference(b, v, "model", p) for p in pts]
                     for b, v in zip(bridges, vehicles, strict=True)])
    np.testing.assert_allclose(got, want, rtol=1e-13)


def test_batch_with_a_profile_per_member():
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    veh = vb.SprungMass.from_frequency(5e3, 3.0, 0.1)
    profiles = [rough_profile(30.0, 0.3, 1e-3, seed=s) for s in (4, 5)]
    res = vb.batch_crossings(bridge, veh, profiles, 20.0, dt=1 / 300)
    for i, p in enumerate(profiles):
        one = vb.crossing_response(bridge, veh, p, 20.0, dt=1 / 300)
        # both profiles have samples at the same stations: the grids are the same
        assert res["max_displacement"][i] == pytest.approx(one.max_displacement, rel=1e-10)


def test_batch_of_a_two_axle_truck_with_a_profile_per_member():
    # per-member road tables of a vehicle with several axles (they once broadcast the axles'
    # speed ratios against the members and failed for any batch but one of n_axles members)
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4, n_modes=2)
    truck = vb.TwoAxleTruck(1e4, 8e4, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4)
    profiles = [vb.iso8608_profile(40.0, 0.05, road_class="B", seed=s, start=-6.0)
                for s in range(3)]
    res = vb.batch_crossings(bridge, truck, profiles, 20.0, bridge_start=8.0, dt=1 / 400)
    for i, p in enumerate(profiles):
        one = vb.crossing_response(bridge, truck, p, 20.0, bridge_start=8.0, dt=1 / 400)
        assert res["max_displacement"][i] == pytest.approx(one.max_displacement, rel=1e-10)
        # per axle in the batch; the single crossing's is the largest of them
        assert np.max(res["max_contact_force"][i]) == pytest.approx(one.max_contact_force,
                                                                    rel=1e-10)


def test_lift_off_is_reported():
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    veh = vb.SprungMass.from_frequency(2e3, 3.0, 0.05)
    x = np.arange(0, 30.01, 0.05)
    bump = 0.15 * np.exp(-(((x - 10.0) / 0.4) ** 2))  # a 15 cm bump at 30 m/s
    with pytest.warns(vb.LiftOffWarning, match="lift-off"):
        resp = vb.crossing_response(bridge, veh, vb.Profile(bump, 0.05), 30.0)
    assert resp.lift_off and resp.contact_force.min() < 0
    with pytest.warns(vb.LiftOffWarning):
        res = vb.batch_crossings(bridge, veh, vb.Profile(bump, 0.05), [30.0, 1.0])
    assert res["lift_off"].tolist() == [True, False]


def test_no_warning_on_a_normal_crossing():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vb.crossing_response(notes_bridge(), notes_truck(), speed=720 * inch)


# -- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize("kwargs,match", [
    (dict(speed=0.0), "speed"), (dict(speed=-3.0), "speed"), (dict(speed=np.nan), "speed"),
    (dict(speed=10.0, bridge_start=np.inf), "bridge_start"),
    (dict(speed=10.0, dt=0.5), r"dt .* too coarse .* must be <="),
    (dict(speed=10.0, method="euler"), "method"),
    (dict(speed=10.0, until="never"), "until"),
    (dict(speed=10.0, output_points=[-1.0]), "output_points"),
    (dict(speed=10.0, initial_state=[1.0, 2.0, 3.0]), "initial_state"),
])
def test_bad_crossing_arguments(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        vb.crossing_response(notes_bridge(), notes_truck(), None, **kwargs)


def test_profile_must_cover_the_crossing():
    short = vb.Profile(np.zeros(11), 1.0)
    with pytest.raises(ValueError, match="covers stations 0 to 10 m but the crossing needs"):
        vb.crossing_response(notes_bridge(), notes_truck(), short, 20.0)


def test_non_uniform_profile_samples_are_refused():
    x = np.array([0.0, 1.0, 2.0, 3.5, 4.0])
    with pytest.raises(ValueError, match="uniform|spacing"):
        vb.crossing_response(notes_bridge(), notes_truck(), (x, np.zeros(5)), 20.0)


def test_wrong_model_types():
    with pytest.raises(TypeError, match="bridge"):
        vb.crossing_response("bridge", notes_truck(), speed=1.0)
    with pytest.raises(TypeError, match="vehicle"):
        vb.crossing_response(notes_bridge(), 3.0, speed=1.0)
    with pytest.raises(TypeError, match="profile"):
        vb.crossing_response(notes_bridge(), notes_truck(), [0, 1], speed=1.0)


def test_daf_per_output_point_and_default_time_step():
    bridge = notes_bridge(n_modes=3)
    pts = [0.25 * L140, 0.5 * L140]
    resp = vb.crossing_response(bridge, notes_truck(), speed=720 * inch, output_points=pts)
    both = resp.daf(point="all")
    assert both.shape == (2,)
    assert both.tolist() == [resp.daf(point=0), resp.daf(point=1)]
    with pytest.raises(ValueError, match="point"):
        resp.daf(point="every")
    # the default step is 50 per period of the highest coupled frequency; the limit is 8
    assert vb.default_time_step(bridge, notes_truck(), 20.0) == pytest.approx(
        vb.time_step_limit(bridge, notes_truck(), 20.0) * 8 / 50, rel=1e-12)


def test_extremes_count_both_sides_of_each_profile_sample(coupled_case):
    # The damper force jumps by c v (slope change) at every profile sample; the maxima must
    # not depend on whether a node sits just before or just after a jump. Against the
    # reference's left and right limits (1e-6), and the same with a 4x finer step (1e-6).
    bridge, veh, profile, v, start, _ = coupled_case
    resp = vb.crossing_response(bridge, veh, profile, v, bridge_start=start)
    ref = _ref(bridge, veh, profile, v, start, resp.time)
    assert np.max(np.abs(resp.contact_force_left - ref["contact_left"])) <= 1e-5 * veh.weight
    both = np.concatenate([ref["contact"], ref["contact_left"]])
    assert resp.max_contact_force == pytest.approx(both.max(), rel=1e-6)
    assert resp.min_contact_force == pytest.approx(both.min(), rel=1e-6)
    assert resp.max_contact_force > np.max(resp.contact_force)  # the left side mattered here
    fine = vb.crossing_response(bridge, veh, profile, v, bridge_start=start,
                                dt=vb.default_time_step(bridge, veh, v) / 4)
    assert fine.max_contact_force == pytest.approx(resp.max_contact_force, rel=1e-6)
    assert fine.max_vehicle_acceleration == pytest.approx(resp.max_vehicle_acceleration,
                                                          rel=1e-6)


def test_batch_refuses_members_of_another_geometry():
    # a batch shares its geometry; the member that differs is named
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    masses = [vb.SprungMass.from_frequency(1e4, 3.0, 0.1) for _ in range(4)]
    with pytest.raises(ValueError, match=r"vehicles\[2\] differs in type or axle layout"):
        vb.batch_crossings(bridge, masses[:2] + [vb.MovingForce(1e5)] + masses[3:], speeds=20.0)

    def pair(gap, ratios=None):
        return vb.VehicleGroup(masses[:2], offsets=[0.0, gap], speed_ratios=ratios)

    with pytest.raises(ValueError, match=r"vehicles\[3\] differs"):
        vb.batch_crossings(bridge, [pair(10.0)] * 3 + [pair(12.0)], speeds=20.0)
    with pytest.raises(ValueError, match=r"vehicles\[1\] differs"):
        vb.batch_crossings(bridge, [pair(10.0), pair(10.0, [1.0, 0.9])], speeds=20.0)
    with pytest.raises(ValueError, match=r"bridges\[1\] differs in type, length"):
        vb.batch_crossings([bridge, vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=5e4)],
                           masses[0], speeds=20.0)
    # the same layout in distinct objects is one geometry
    res = vb.batch_crossings(bridge, [pair(10.0), pair(10.0)], speeds=20.0)
    assert res["daf"][0] == pytest.approx(res["daf"][1], rel=1e-12)


def test_daf_never_silently_nan_or_zero():
    # Once: output_points=[0.0] gave daf() = nan with only a RuntimeWarning, a window
    # outside the crossing gave batch DAF 0, point=5 a bare IndexError, point=-1 wrapped.
    b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=4e4)
    truck = vb.SprungMass.from_frequency(1e4, 3.0, 0.1)
    at_support = vb.crossing_response(b, truck, speed=20.0, output_points=[0.0, 10.0])
    with pytest.raises(ValueError, match="output point 0 m has no static deflection"):
        at_support.daf()
    assert at_support.daf(point=1) > 0.9
    with pytest.raises(ValueError, match="point must be an output point index, 0 to 1"):
        at_support.daf(point=5)
    with pytest.raises(ValueError, match="point must be"):
        at_support.daf(point=-1)
    with pytest.raises(ValueError, match="window"):
        vb.batch_crossings(b, truck, speeds=[20.0], window=(500.0, 600.0))
    with pytest.raises(ValueError, match="no static deflection"):
        vb.batch_crossings(b, truck, speeds=[20.0], output_points=[20.0])


@pytest.mark.parametrize("kwargs, words", [
    ({"speed": 1e-6}, "position step"), ({"speed": 20.0, "dt": 1e-9}, "position step"),
    ({"speed": 20.0, "until": 1e7}, "of travel"), ({"speed": 20.0, "n_modes": 200}, "200 mode")])
def test_oversized_simulations_are_refused_before_allocating(kwargs, words):
    # Once: speed=1e-6 asked for 79 GiB, dt=1e-9 18.6 GiB, n_modes=200 67 GiB,
    # until=1e7 ran into a MemoryError: refused at once with the estimate and what to change.
    b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=4e4,
                                              n_modes=kwargs.pop("n_modes", 1))
    truck = vb.SprungMass.from_frequency(1e4, 3.0, 0.1)
    with pytest.raises(ValueError, match="GiB") as err:
        vb.crossing_response(b, truck, **kwargs)
    assert words in str(err.value) and "limit" in str(err.value)
    with pytest.raises(ValueError, match="samples"):
        vb.iso8608_profile(1e9, 0.01, road_class="A")


def test_reference_method_shows_its_progress(capsys):
    # The python-control path once ran for minutes with no sign of life.
    b = vb.SimplySupportedBeam.from_frequency(10.0, 4.0, mass=2e4)
    truck = vb.SprungMass.from_frequency(1e4, 3.0, 0.1)
    ref = vb.crossing_response(b, truck, speed=20.0, method="reference", show_progress=True)
    err = capsys.readouterr().err
    assert "reference (python-control)" in err and "s simulated" in err
    fast = vb.crossing_response(b, truck, speed=20.0)
    assert np.max(np.abs(ref.displacement - fast.displacement)) <= 1e-5 * np.max(
        np.abs(ref.displacement))


@pytest.mark.parametrize("backend", ["numpy", pytest.param("numba", marks=needs_numba)])
def test_batch_of_own_profiles_runs_in_groups_with_the_same_results(monkeypatch, backend):
    # Once: a profile per member cost ~150 KB a member at once (3.5 GB at 20,000); the
    # members now run in groups whose tables fit TABLE_BYTES, with identical results. Each
    # backend is named: "auto" may run a later call on a kernel compiled in the meantime,
    # equal to rounding only.
    b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=4e4)
    truck = vb.SprungMass.from_frequency(1e4, 3.0, 0.1)
    roads = [vb.iso8608_profile(30.0, 0.1, road_class="B", seed=k) for k in range(7)]
    whole = vb.batch_crossings(b, truck, roads, np.full(7, 20.0), bridge_start=5.0,
                               backend=backend)
    monkeypatch.setattr(vb.simulate, "TABLE_BYTES", 1)  # one member per group
    grouped = vb.batch_crossings(b, truck, roads, np.full(7, 20.0), bridge_start=5.0,
                                 backend=backend)
    for key in ("daf", "max_contact_force", "min_contact_force", "final_state"):
        np.testing.assert_array_equal(grouped[key], whole[key])


def test_a_kernel_reads_each_members_road_samples_as_the_tables(monkeypatch):
    # profiles on one sample grid reach the generated kernel as their samples (it
    # interpolates at the stage points itself, outside its fast-math, so the values are
    # the tables'): the results of the kernel reading tables and of the numpy engine to
    # rounding (two compiled kernels order their sums as they will: 2e-16 seen); profiles
    # on several grids, or a kernel that reads tables (numpy, the generic kernels), get
    # the tables
    pytest.importorskip("numba")
    from vbictl import _crossing, _engine_numba

    b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=4e4)  # as the groups test
    truck = vb.SprungMass.from_frequency(1e4, 3.0, 0.1)
    roads = [vb.iso8608_profile(30.0, 0.1, road_class="B", seed=k) for k in range(6)]
    layouts = []
    original = _engine_numba._layout

    def spy(P, lanes=None):
        key = original(P, lanes)
        layouts.append(key[5])
        return key

    monkeypatch.setattr(_engine_numba, "_layout", spy)

    def run(backend, roads=roads):
        return vb.batch_crossings(b, truck, roads, np.full(len(roads), 20.0), bridge_start=5.0,
                                  backend=backend)

    samples = run("numba")
    assert layouts == [_engine_numba.ROAD_SAMPLES]
    monkeypatch.setattr(vb.simulate, "road_samples", lambda *args, **kwargs: None)
    tables = run("numba")
    assert layouts[-1] == 1
    numpy = run("numpy")
    for key in ("daf", "max_contact_force", "min_contact_force", "final_state"):
        np.testing.assert_allclose(samples[key], tables[key], rtol=1e-13, atol=1e-16)
        np.testing.assert_allclose(samples[key], numpy[key], rtol=1e-12, atol=1e-15)
    monkeypatch.undo()
    shifted = roads[:3] + [r.shift(-0.05) for r in roads[3:]]  # two grids: tables
    assert _crossing.road_samples(shifted, np.zeros((3, 2)), (np.zeros(1), np.ones(1))) is None
    np.testing.assert_allclose(run("numba", shifted)["daf"], run("numpy", shifted)["daf"],
                               rtol=1e-12)


def test_lift_off_warns_once_per_call():
    # One summary per call, however many crossings it runs: a sequence of 30 bouncing
    # events, a batch, the decoupled method's two runs, a calibration's search.
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    veh = vb.SprungMass.from_frequency(2e3, 3.0, 0.05)
    x = np.arange(0, 30.01, 0.05)
    road = vb.Profile(0.15 * np.exp(-(((x - 10.0) / 0.4) ** 2)), 0.05)
    calls = {
        "events": lambda: vb.event_sequence(bridge, [veh] * 30, road, 30.0),
        "crossings": lambda: vb.batch_crossings(bridge, veh, road, np.full(30, 30.0)),
        "runs": lambda: vb.decoupled_response(bridge, veh, road, 30.0),
        "search": lambda: vb.calibrate(bridge, veh, road, 30.0, 2.0, scan_points=3),
    }
    for what, call in calls.items():
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            call()
        lift = [w for w in caught if issubclass(w.category, vb.LiftOffWarning)]
        assert len(lift) == 1, what
        assert "lift-off in" in str(lift[0].message) and what in str(lift[0].message)
        assert lift[0].filename == __file__  # pointing at the caller's line
    with pytest.warns(vb.LiftOffWarning, match=r"in 30 of 30 events \(0, 1, 2, .*, \.\.\."):
        vb.event_sequence(bridge, [veh] * 30, road, 30.0)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_member_tables_of_shared_grids_equal_each_members_own(backend):
    # profiles on one sample grid are interpolated together: the same values as one by one,
    # bit for bit, with each axle's own speed ratio (an array per axle, as axle_layout
    # gives, once broadcast against the members) and across the fill's blocks (24,000
    # stage points of 6 members: five blocks); numba's compiled loop rounds as numpy does
    from vbictl._crossing import member_tables, profile_tables

    if backend == "numba":
        pytest.importorskip("numba")

    roads = [vb.iso8608_profile(30.0, 0.1, road_class="B", seed=k) for k in range(3)]
    roads += [None, roads[1].shift(0.3), vb.iso8608_profile(31.0, 0.2, road_class="C", seed=9)]
    xs = np.sort(np.random.default_rng(0).uniform(5.0, 25.0, (3, 4000)), axis=1)
    axles = (np.array([0.0, 4.0]), np.array([1.0, 0.98]))
    r, g = member_tables(roads, xs, axles, backend=backend)
    for i, road in enumerate(roads):
        own_r, own_g = profile_tables(road, xs, axles)
        np.testing.assert_array_equal(r[:, :, i], own_r)
        np.testing.assert_array_equal(g[:, :, i], own_g)
    # rows of one synthesis' block (a Monte Carlo chunk's roads), read from the block
    from vbictl.profiles import iso8608

    rows = iso8608._iso8608_profiles(30.0, 0.1, np.array([[1, k, 2000] for k in range(4)],
                                                         dtype=np.uint32), [None] * 4, gd0=1e-4)
    assert rows[0]._rows is not None
    r, g = member_tables(rows, xs, axles, backend=backend)
    for i, road in enumerate(rows):
        own_r, own_g = profile_tables(road._detached(), xs, axles)
        np.testing.assert_array_equal(r[:, :, i], own_r)
        np.testing.assert_array_equal(g[:, :, i], own_g)
    # one road shifted (a Monte Carlo over offsets: a start each, the samples shared) is
    # filled in one pass (fill_shifted with numba), each member's own lookup on its start
    base = vb.iso8608_profile(60.0, 0.1, road_class="B", seed=4)
    shifted = [vb.Profile._trusted(base.elevation, base.dx, base.start + -m * base.dx, None, {})
               for m in (0, 3, 3, 17, 250)]
    r, g = member_tables([*shifted, roads[0]], xs, axles, backend=backend)
    for i, road in enumerate([*shifted, roads[0]]):
        own_r, own_g = profile_tables(road, xs, axles)
        np.testing.assert_array_equal(r[:, :, i], own_r)
        np.testing.assert_array_equal(g[:, :, i], own_g)
    # a start that leaves a stage point off its road: Profile's own words
    late = vb.Profile._trusted(base.elevation, base.dx, 20.0, "late", {})
    with pytest.raises(ValueError, match="elevation_at: station.* outside the profile late"):
        member_tables([shifted[1], late], xs, axles, backend=backend)


def test_spectral_radius_bound_is_a_bound_and_close_for_crossings():
    # Any diagonal similarity keeps the eigenvalues, so the balanced Gershgorin row sum is
    # never below the largest modulus -- random matrices of wildly scaled rows, zero rows
    # and columns included; on coupled crossing matrices it is within 10 % of it (the
    # given-dt check then needs no eigen-solve; measured 4-9 % on a 30-mode deck).
    from vbictl import _engine
    from vbictl._crossing import axle_layout
    from vbictl.simulate import _spectral_radius_bound

    rng = np.random.default_rng(11)
    A = rng.normal(size=(500, 9, 9)) * np.exp(rng.normal(scale=4.0, size=(500, 9, 1)))
    A[::7, 3, :] = 0.0
    A[::5, :, 2] = 0.0
    radius = np.max(np.abs(np.linalg.eigvals(A)), axis=-1)
    assert np.all(_spectral_radius_bound(A) >= radius * (1 - 1e-12))
    bridge = vb.SimplySupportedBeam.from_frequency(30.0, 3.0, mass=5e4, damping_ratio=0.02,
                                                   n_modes=10)
    truck = vb.examples.notes_test_truck()  # two axles, four states
    block, _ = _engine.vehicle_block(truck.linear_model())
    off, rho = axle_layout(truck)
    s = rho * 12.0 - off
    A = _engine.system_matrix(bridge.modal_mass, bridge.modal_damping, bridge.modal_stiffness,
                              block, 25.0, bridge.mode_shapes(s),
                              rho[:, None] * bridge.mode_slopes(s))
    radius = np.max(np.abs(np.linalg.eigvals(A)))
    assert radius <= _spectral_radius_bound(A) <= 1.1 * radius


def test_off_the_span_the_coupled_moduli_are_the_uncoupled_ones():
    # Off the span the coupled matrix is block-diagonal: its largest modulus, in closed form
    # for the modes (underdamped, overdamped, a rigid-body mode) and solved for the vehicle,
    # equals an eigen-solve of the whole matrix; and the highest frequencies of a batch
    # (dt=None: exact) equal eigen-solves of both positions' full matrices.
    from vbictl import _engine
    from vbictl._crossing import axle_layout
    from vbictl.simulate import _highest_frequencies, _uncoupled_radius

    M = np.array([[2.0, 1.0, 3.0, 1.0]])
    K = np.array([[50.0, 4.0, 0.0, 900.0]])
    C = np.array([[0.4, 5.0, 0.3, 1.0]])  # mode 2 overdamped, mode 3 rigid
    truck = vb.examples.notes_test_truck()
    block, _ = _engine.vehicle_block(truck.linear_model())
    nv = block.shape[0] - 1
    A = _engine.system_matrix(M, C, K, block[None], np.array([20.0]), np.zeros((1, 4)),
                              np.zeros((1, 4)))
    want = np.max(np.abs(np.linalg.eigvals(A)), axis=-1)
    np.testing.assert_allclose(_uncoupled_radius(M, C, K, block[None, :nv, :nv]), want,
                               rtol=1e-12)
    # members sharing vehicles (each distinct one solved once): each member's own radius
    # (a soft one-mode bridge, so that the vehicles' frequencies decide it)
    pair = [_engine.vehicle_block(vb.SprungMass.from_frequency(2e4, f, 0.2).linear_model())[0]
            for f in (3.2, 6.0)]
    vehicles = np.stack([pair[0], pair[1], pair[0], pair[1], pair[0]])[:, :2, :2]
    soft = [np.ones((5, 1)), np.full((5, 1), 0.1), np.full((5, 1), 4.0)]  # M, C, K
    many = _uncoupled_radius(*soft, vehicles)
    for i in range(5):
        alone = np.max(np.abs(np.linalg.eigvals(vehicles[i])))
        assert many[i] == max(alone, 2.0)
    np.testing.assert_allclose(many[:2], [2 * np.pi * 3.2, 2 * np.pi * 6.0], rtol=1e-12)
    bridge = vb.SimplySupportedBeam.from_frequency(30.0, 3.0, mass=5e4, damping_ratio=0.02,
                                                   n_modes=6)
    trucks = [vb.TwoAxleTruck(m, 8 * m, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4) for m in (1e4, 2.5e4)]
    blocks = np.stack([_engine.vehicle_block(t.linear_model())[0] for t in trucks])
    off, rho = axle_layout(trucks[0])
    Ms, Cs, Ks = (np.stack([a, a]) for a in (bridge.modal_mass, bridge.modal_damping,
                                             bridge.modal_stiffness))
    speeds = np.array([20.0, 25.0])
    got = _highest_frequencies(bridge, (off, rho), Ms, Cs, Ks, blocks, speeds)
    exact = np.max(np.sqrt(Ks / Ms), axis=1)
    for s_front in (-1.0, bridge.length / 2):
        s = rho * s_front - off
        A = _engine.system_matrix(Ms, Cs, Ks, blocks, speeds, bridge.mode_shapes(s),
                                  rho[:, None] * bridge.mode_slopes(s))
        exact = np.maximum(exact, np.max(np.abs(np.linalg.eigvals(A)), axis=-1))
    np.testing.assert_allclose(got, exact / (2 * np.pi), rtol=1e-12)


def test_a_given_dt_is_checked_against_the_exact_highest_frequency():
    # The bound only accepts: a dt just above the exact limit is refused naming the exact
    # frequency, one just below it is run, as when every member was eigen-solved.
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4, n_modes=3)
    vehicles = [vb.SprungMass.from_frequency(m, 3.0, 0.1) for m in (4e3, 8e3)]
    limit = min(vb.time_step_limit(bridge, v, 20.0) for v in vehicles)
    fmax = 1.0 / (8 * limit)
    with pytest.raises(ValueError, match=f"highest coupled frequency {fmax:.4g} Hz"):
        vb.batch_crossings(bridge, vehicles, None, 20.0, dt=1.01 * limit)
    res = vb.batch_crossings(bridge, vehicles, None, 20.0, dt=0.99 * limit, backend="numpy")
    assert np.all(np.isfinite(res["max_displacement"]))


def test_batch_members_sharing_models_equal_each_alone():
    # a batch makes each distinct model's matrices and each distinct named start once and
    # indexes them per member: members that share a vehicle, road and speed on different
    # bridges (the equilibrium start depends on the bridge) equal their own batches of one
    # (the vehicle starts on the span, where the equilibrium deflects each bridge its own
    # way; one speed and dt: the same grid; kernels of other batch sizes agree to rounding)
    stiff = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=4e4, damping_ratio=0.02)
    soft = vb.SimplySupportedBeam.from_frequency(20.0, 2.5, mass=6e4, damping_ratio=0.02)
    car = vb.SprungMass.from_frequency(9e3, 3.0, 0.1)
    road = vb.iso8608_profile(40.0, 0.1, road_class="A", seed=4)
    bridges = [stiff, soft, stiff, soft]
    for start in ("equilibrium", "slope"):
        with warnings.catch_warnings():  # "slope" on the span: a StartOnSpanWarning, known
            warnings.simplefilter("ignore", vb.StartOnSpanWarning)
            together = vb.batch_crossings(bridges, car, road, 15.0, bridge_start=-5.0,
                                          dt=2e-3, start=start)
            alone_each = [vb.batch_crossings(b, car, road, 15.0, bridge_start=-5.0, dt=2e-3,
                                             start=start) for b in bridges]
        for i, alone in enumerate(alone_each):
            np.testing.assert_allclose(together["final_state"][i], alone["final_state"][0],
                                       rtol=1e-12, atol=1e-15)
            assert together["daf"][i] == pytest.approx(alone["daf"][0], rel=1e-12)


def test_a_batch_bounds_each_distinct_bridge_vehicle_and_speed_once(monkeypatch):
    # a Monte Carlo's members share bridge, vehicle and speed: the default step is worked
    # out for one of them, and the batch's step is a single crossing's (the same DAF)
    from vbictl import simulate

    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=1e5, n_modes=2)
    truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.1)
    roads = [vb.iso8608_profile(40.0, 0.05, road_class="B", seed=k) for k in range(5)]
    seen = []
    original = simulate._default_step

    def spy(bridge, axles, M, *rest):
        seen.append(M.shape[0])
        return original(bridge, axles, M, *rest)

    monkeypatch.setattr(simulate, "_default_step", spy)
    res = vb.batch_crossings(bridge, truck, roads, 20.0, bridge_start=10.0)
    one = vb.crossing_response(bridge, truck, roads[3], 20.0, bridge_start=10.0)
    assert res["daf"][3] == pytest.approx(one.daf(), rel=1e-12)  # the same grid
    speeds = np.array([15.0, 20.0, 15.0, 25.0, 20.0])
    vb.batch_crossings(bridge, truck, roads, speeds, bridge_start=10.0)
    assert seen == [1, 3]


@pytest.mark.parametrize("n_modes", [1, 6])
def test_default_step_solves_few_members_and_equals_solving_all(monkeypatch, n_modes):
    # dt=None: the batch's step is the smallest speed / (50 f) of its members; members
    # whose frequency bound puts their step above one solved exactly are not solved. The
    # step is the one of solving every member, to the bit (sprung masses and trucks,
    # light to heavy, on stiff to soft bridges, slow to fast)
    from vbictl import _engine
    from vbictl.simulate import _default_step, _dt_from_frequency, _highest_frequencies

    rng = np.random.default_rng(3)
    B = 300
    bridges = [vb.SimplySupportedBeam.from_frequency(25.0, f, mass=m, damping_ratio=0.02,
                                                     n_modes=n_modes)
               for f, m in zip(rng.uniform(1.5, 8.0, B), rng.uniform(2e4, 2e5, B))]
    M = np.stack([b.modal_mass for b in bridges])
    C = np.stack([b.modal_damping for b in bridges])
    K = np.stack([b.modal_stiffness for b in bridges])
    speeds = rng.uniform(8.0, 35.0, B)
    for vehicles in ([vb.SprungMass.from_frequency(m, f, 0.1) for m, f in
                      zip(rng.uniform(2e3, 6e4, B), rng.uniform(1.0, 12.0, B))],
                     [vb.examples.notes_test_truck()] * B):
        V = np.stack([_engine.vehicle_block(v.linear_model())[0] for v in vehicles])
        axles = vb._crossing.axle_layout(vehicles[0])
        want = float(np.min(speeds * _dt_from_frequency(
            _highest_frequencies(bridges[0], axles, M, C, K, V, speeds), None)))
        solved = []
        eigvals = np.linalg.eigvals

        def counting(A):
            solved.append(A.shape[0])
            return eigvals(A)

        monkeypatch.setattr(np.linalg, "eigvals", counting)
        got = _default_step(bridges[0], axles, M, C, K, V, speeds)
        monkeypatch.setattr(np.linalg, "eigvals", eigvals)
        assert got == want
        # eigen-solves (two a member: off the span and at midspan) of a few members, not
        # all 300 (measured: 1 and then 2-3 of the sprung masses, 1 and then 49 of the
        # trucks, whose own highest frequency the bound overstates most)
        assert sum(n for n in solved if n != B) < 2 * B // 4, solved
