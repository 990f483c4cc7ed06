"""Every LTI model is a python-control system: against hand-built textbook systems, and
through python-control's own functions (in the style of python-control's statesp_test.py).

Each model is checked against ``control.ss(A, B, C, D)`` written out here from the
equations of motion (not from vbictl's code): poles, DC gain, the frequency response and
the signal names. The textbook realisations are sometimes other coordinates than vbictl's
(Hrovat's quarter car), so the comparison is of what a realisation does not change.
"""

import copy
import pickle
import warnings

import control as ct
import matplotlib
import numpy as np
import pytest

import vbictl as vb
from vbictl.units import g

matplotlib.use("Agg")

PAIR = ("zc", "zc_dot")
OMEGA = 2 * np.pi * np.array([0.3, 1.0, 2.7, 8.0, 25.0])  # rad/s


def _same_system(model, reference, *, rtol=1e-10):
    """Same poles, DC gain and frequency response (all inputs and outputs)."""
    np.testing.assert_allclose(np.sort_complex(ct.poles(model)),
                               np.sort_complex(ct.poles(reference)), rtol=rtol)
    np.testing.assert_allclose(ct.dcgain(model), ct.dcgain(reference), rtol=rtol,
                               atol=rtol * np.max(np.abs(ct.dcgain(reference)), initial=1.0))
    H, H0 = (np.asarray(s(1j * OMEGA, squeeze=False)) for s in (model, reference))
    np.testing.assert_allclose(H, H0, rtol=rtol, atol=rtol * np.max(np.abs(H0)))


def _elevation_response(sys, na):
    """Response per unit elevation, (outputs, axles, omega): of a rate-form system j w H,
    of a pair-form system H_zc + j w H_zc_dot."""
    H = np.asarray(sys(1j * OMEGA, squeeze=False))
    s = 1j * OMEGA
    return s * H if sys.ninputs == na else H[:, :na] + s * H[:, na:]


# --------------------------------------------------------------------------- bridges
def test_simply_supported_beam_is_the_textbook_modal_system():
    L, EI, mbar, zeta, n = 25.0, 2.9e10, 9e3, [0.02, 0.03, 0.05], 3
    beam = vb.SimplySupportedBeam(L, EI, mbar, damping_ratio=zeta, n_modes=n)
    j = np.arange(1, n + 1)
    M = mbar * L / 2                                       # Clough & Penzien, eq. 18-30
    w = (j * np.pi / L) ** 2 * np.sqrt(EI / mbar)
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.diag(w**2), -np.diag(2 * np.array(zeta) * w)]])
    B = np.vstack([np.zeros((n, n)), np.eye(n) / M])
    C = np.vstack([np.eye(2 * n), np.r_[np.sin(j * np.pi / 2), np.zeros(n)]])  # w(L/2)
    _same_system(beam, ct.ss(A, B, C, 0))
    assert beam.input_labels == ["Q[0]", "Q[1]", "Q[2]"]
    assert beam.output_labels == ["q[0]", "q[1]", "q[2]", "q_dot[0]", "q_dot[1]",
                                  "q_dot[2]", "deflection"]
    assert beam.state_labels == ["eta[0]", "eta[1]", "eta[2]", "eta_dot[0]", "eta_dot[1]",
                                 "eta_dot[2]"]
    # poles -zeta w +- j w sqrt(1 - zeta^2), DC gain 1 / K_j = 2 L^3 / (EI (j pi)^4)
    zeta = np.array(zeta)
    expected = np.r_[-zeta * w + 1j * w * np.sqrt(1 - zeta**2),
                     -zeta * w - 1j * w * np.sqrt(1 - zeta**2)]
    np.testing.assert_allclose(np.sort_complex(ct.poles(beam)), np.sort_complex(expected),
                               rtol=1e-12)
    np.testing.assert_allclose(np.diag(ct.dcgain(beam)[:n]), 2 * L**3 / (EI * (j * np.pi) ** 4),
                               rtol=1e-12)


def test_continuous_beam_two_equal_spans():
    # Antisymmetric mode: each span a simply supported beam, omega = (pi/L)^2 sqrt(EI/m),
    # phi = sin on both spans (+1 at the first midspan, -1 at the second), M = m L.
    # Symmetric mode: each span a propped cantilever, beta L = 3.9266 (Blevins, table 8-1).
    L, EI, mbar = 20.0, 1e10, 5e3
    beam = vb.ContinuousBeam([L, L], EI, mbar, damping_ratio=0.0)
    w = np.array([np.pi, 3.926602312]) ** 2 / L**2 * np.sqrt(EI / mbar)
    np.testing.assert_allclose(np.sort(np.abs(ct.poles(beam).imag))[::2], w, rtol=1e-6)
    assert beam.output_labels[-2:] == ["deflection[0]", "deflection[1]"]
    K0 = w[0] ** 2 * mbar * L
    gain = ct.dcgain(beam)
    assert gain[0, 0] == pytest.approx(1 / K0, rel=1e-6)
    # deflection at the two midspans per unit Q[0]: phi_0 = +1, -1 there
    assert gain[-2:, 0] == pytest.approx([1 / K0, -1 / K0], rel=1e-6)


def test_lumped_bridge_is_one_oscillator():
    m, k, c = 1e5, 4e7, 2 * 0.02 * np.sqrt(4e7 * 1e5)
    bridge = vb.LumpedBridge(m, k, 30.0, damping_ratio=0.02)
    reference = ct.ss([[0, 1], [-k / m, -c / m]], [[0], [1 / m]], [[1, 0], [0, 1], [1, 0]], 0)
    _same_system(bridge, reference)
    assert bridge.output_labels == ["q[0]", "q_dot[0]", "deflection"]
    assert ct.dcgain(bridge)[2, 0] == pytest.approx(1 / k)


# --------------------------------------------------------------------------- vehicles
def test_sprung_mass_both_input_forms():
    # m z'' = -k (z - zc) - c (z' - zc'); road force f = k (z - zc) + c (z' - zc').
    m, k, c = 1000.0, 4e5, 2e3
    pair = ct.ss([[0, 1], [-k / m, -c / m]], [[0, 0], [k / m, c / m]],
                 [[k, c], [-k / m, -c / m]], [[-k, -c], [k / m, c / m]])
    # relative state (z - zc, z'), driven by zc' alone
    rate = ct.ss([[0, 1], [-k / m, -c / m]], [[-1], [c / m]], [[k, c], [-k / m, -c / m]],
                 [[-c], [c / m]])
    _same_system(vb.SprungMass(m, k, c, inputs=PAIR), pair)
    truck = vb.SprungMass(m, k, c)
    _same_system(truck, rate)
    assert truck.input_labels == ["zc_dot"]
    assert truck.output_labels == ["road_force", "acceleration"]
    assert truck.state_labels == ["z_rel", "z_dot"]
    assert vb.SprungMass(m, k, c, inputs=PAIR).state_labels == ["z", "z_dot"]
    # f / zc = -m s^2 (c s + k) / (m s^2 + c s + k) (the body's inertia)
    s = 1j * OMEGA
    expected = -m * s**2 * (c * s + k) / (m * s**2 + c * s + k)
    np.testing.assert_allclose(_elevation_response(truck, 1)[0, 0], expected, rtol=1e-12)
    # on a constant grade (zc' constant) the dynamic force dies away
    assert ct.dcgain(truck) == pytest.approx(np.zeros((2, 1)), abs=1e-9)


def _hrovat_quarter_car(ms, mu, ks, cs, kt, ct_):
    """Hrovat (1997), Automatica 33(10): x = (zu - zr, zu', zs - zu, zs'), input zr'."""
    A = np.array([[0, 1, 0, 0],
                  [-kt / mu, -(cs + ct_) / mu, ks / mu, cs / mu],
                  [0, -1, 0, 1],
                  [0, cs / ms, -ks / ms, -cs / ms]])
    B = np.array([[-1], [ct_ / mu], [0], [0]])
    # road force: the tyre force kt (zu - zr) + ct (zu' - zr'); body acceleration zs''
    C = np.array([[kt, ct_, 0, 0], A[3]])
    D = np.array([[-ct_], [0]])
    return ct.ss(A, B, C, D)


@pytest.mark.parametrize("tire_damping", [0.0, 300.0])
def test_quarter_car_is_hrovats_textbook_model(tire_damping):
    p = (250.0, 37.5, 15825.0, 1500.0, 163250.0, tire_damping)
    car = vb.QuarterCar(*p)
    _same_system(car, _hrovat_quarter_car(*p), rtol=1e-9)
    assert car.input_labels == ["zc_dot"]
    assert car.state_labels == ["zs_rel", "zs_dot", "zu_rel", "zu_dot"]
    pair = vb.QuarterCar(*p, inputs=PAIR)
    np.testing.assert_allclose(_elevation_response(pair, 1), _elevation_response(car, 1),
                               rtol=1e-9)
    assert car.weight == pytest.approx((250.0 + 37.5) * g)


def test_golden_car_is_the_iri_reference():
    k1, k2, c, mu = 653.0, 63.3, 6.0, 0.15   # Sayers (1995), per unit sprung mass
    car = vb.GoldenCar()
    _same_system(car, _hrovat_quarter_car(1.0, mu, k2, c, k1, 0.0), rtol=1e-9)
    # no tyre damping: the road force needs no feed-through from the road's rate
    assert car.D[0, 0] == 0.0


def test_two_axle_truck_is_the_bounce_pitch_half_car():
    m, Iy, L, a = 2e4, 8e4, 5.0, 2.0          # a: front axle to centre of mass
    kf, cf, kr, cr = 4e5, 1e4, 5e5, 1.2e4
    truck = vb.TwoAxleTruck(m, Iy, L, a, kf, cf, kr, cr)
    # Gillespie, Fundamentals of Vehicle Dynamics, ch. 5: the body over the front axle
    # moves z + a theta, over the rear z - b theta (b = L - a), with the suspension forces
    # f_i = k_i (z_i - zc_i) + c_i (z_i' - zc_i').
    b = L - a
    T = np.array([[1.0, a], [1.0, -b]])
    Minv = np.diag([1 / m, 1 / Iy])
    K, Cd = np.diag([kf, kr]), np.diag([cf, cr])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ T.T @ K @ T, -Minv @ T.T @ Cd @ T]])
    B = np.block([[np.zeros((2, 4))], [Minv @ T.T @ K, Minv @ T.T @ Cd]])
    C = np.vstack([np.hstack([K @ T, Cd @ T]), A[2]])
    D = np.vstack([np.hstack([-K, -Cd]), B[2]])
    pair = vb.TwoAxleTruck(m, Iy, L, a, kf, cf, kr, cr, inputs=PAIR)
    _same_system(pair, ct.ss(A, B, C, D), rtol=1e-9)
    assert pair.input_labels == ["zc[0]", "zc[1]", "zc_dot[0]", "zc_dot[1]"]
    assert truck.input_labels == ["zc_dot[0]", "zc_dot[1]"]
    assert truck.output_labels == ["road_force[0]", "road_force[1]", "acceleration"]
    np.testing.assert_allclose(_elevation_response(truck, 2), _elevation_response(pair, 2),
                               rtol=1e-9)
    # static axle loads by the lever rule
    assert truck.linear_model().static_load == pytest.approx(m * g * np.array([b, a]) / L)


def test_vehicle_group_is_its_members_side_by_side():
    a, b = vb.SprungMass(1e4, 4e6, 2e4), vb.QuarterCar(250.0, 37.5, 15825.0, 1500.0, 163250.0)
    group = vb.VehicleGroup([a, b], offsets=[0.0, 12.0])
    both = ct.append(a, b)   # outputs (a.force, a.acc, b.force, b.acc)
    reference = ct.ss(both.A, both.B, both.C[[0, 2, 1, 3]], both.D[[0, 2, 1, 3]])
    _same_system(group, reference, rtol=1e-9)
    assert group.input_labels == ["zc_dot[0]", "zc_dot[1]"]
    assert group.output_labels == ["road_force[0]", "road_force[1]", "acceleration[0]",
                                   "acceleration[1]"]
    assert group.state_labels[:2] == ["v0.z_rel", "v0.z_dot"]


def test_moving_force_is_a_zero_static_gain():
    force = vb.MovingForce(1e5)
    assert force.nstates == 0 and ct.poles(force).size == 0
    assert force.input_labels == ["zc_dot"]
    np.testing.assert_array_equal(force.D, np.zeros((2, 1)))
    # python-control 0.10.2 needs a time vector for a static system (a scalar T fails)
    assert np.all(ct.step_response(force, np.linspace(0, 1, 5)).outputs == 0)


# --------------------------------------------------------------------------- python-control
MODELS = {
    "SimplySupportedBeam": lambda: vb.SimplySupportedBeam(25.0, 2.9e10, 9e3, 0.02, n_modes=2),
    "ContinuousBeam": lambda: vb.ContinuousBeam([20.0, 25.0], 1e10, 5e3, damping_ratio=0.02),
    "LumpedBridge": lambda: vb.LumpedBridge(1e5, 4e7, 30.0, 0.02),
    "SprungMass": lambda: vb.SprungMass.from_frequency(2e4, 3.0, 0.1),
    "QuarterCar": lambda: vb.QuarterCar(250.0, 37.5, 15825.0, 1500.0, 163250.0),
    "TwoAxleTruck": lambda: vb.TwoAxleTruck(2e4, 8e4, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4),
    "GoldenCar": lambda: vb.GoldenCar(1500.0),
    "VehicleGroup": lambda: vb.VehicleGroup([vb.SprungMass(1e4, 4e6, 2e4), vb.GoldenCar()],
                                            [0.0, 10.0]),
    "SprungMass-pair": lambda: vb.SprungMass(1e4, 4e6, 2e4, inputs=PAIR),
}


@pytest.fixture(params=list(MODELS), ids=list(MODELS))
def model(request):
    return MODELS[request.param]()


def test_python_control_functions_work_on_the_model(model):
    import matplotlib.pyplot as plt

    assert isinstance(model, ct.StateSpace) and isinstance(model, ct.InputOutputSystem)
    assert model.shape == (model.noutputs, model.ninputs)
    cplt = ct.bode_plot(model)
    assert isinstance(cplt, ct.ControlPlot)
    assert cplt.axes.shape == (2 * model.noutputs, model.ninputs)
    plt.close("all")
    poles = ct.poles(model)
    assert poles.size == model.nstates and np.all(poles.real < 0)
    wn, zeta, _ = ct.damp(model, doprint=False)
    assert np.all(wn > 0) and np.all((zeta > 0) & (zeta < 1))
    # zeros of one channel (python-control needs slycot for a non-square system's)
    assert np.all(np.isfinite(ct.zeros(model[0, 0])))
    T = np.linspace(0.0, 2.0, 201)
    step = ct.step_response(model, T)
    assert step.outputs.shape == (model.noutputs, model.ninputs, T.size)
    U = np.vstack([np.sin(2 * np.pi * T)] * model.ninputs)
    forced = ct.forced_response(model, T, U)
    assert forced.outputs.shape == (model.noutputs, T.size)
    assert forced.output_labels == model.output_labels


def test_python_control_arithmetic_gives_plain_systems(model):
    lag = ct.ss([[-5.0]], [[5.0]], [[1.0]], [[0.0]]) * np.ones((model.ninputs, 1))
    series = ct.series(lag, model)
    closed = ct.feedback(model, np.zeros((model.ninputs, model.noutputs)))
    for derived in (series, closed, -model, 2.0 * model, model[0, 0], ct.c2d(model, 0.01),
                    ct.ss(model)):
        assert type(derived) is ct.StateSpace   # noqa: E721 -- exactly, not a vbictl model
    np.testing.assert_allclose(np.sort_complex(closed.poles()),
                               np.sort_complex(model.poles()), rtol=1e-12)
    H, H_lag = (np.asarray(s(1j * 3.0, squeeze=False)) for s in (series, lag))
    np.testing.assert_allclose(H, np.asarray(model(1j * 3.0, squeeze=False)) @ H_lag,
                               rtol=1e-12)
    # named subsystem of the model, as for any python-control system
    sub = model[model.output_labels[0], model.input_labels[0]]
    assert sub.output_labels == model.output_labels[:1]


def test_models_copy_pickle_and_interconnect(model):
    dup = model.copy(name="dup")                   # python-control's copy: deepcopy
    assert type(dup) is type(model) and dup.name == "dup" and model.name != "dup"
    np.testing.assert_array_equal(dup.A, model.A)
    back = pickle.loads(pickle.dumps(model))        # dask ships models this way
    assert type(back) is type(model) and back.name == model.name
    np.testing.assert_allclose(back(1j), model(1j))
    assert repr(copy.copy(model)) == repr(model)
    sys = ct.interconnect([model], inplist=model.input_labels, outlist=model.output_labels)
    assert isinstance(sys, ct.InterconnectedSystem) and sys.nstates == model.nstates


def test_every_copy_keeps_what_a_user_changed(model):
    """copy.copy and pickle carry python-control's names over, as deepcopy and copy() do."""
    inputs = [f"in{i}" for i in range(model.ninputs)]
    outputs = [f"out{i}" for i in range(model.noutputs)]
    states = [f"x{i}" for i in range(model.nstates)]
    model.update_names(name="renamed", inputs=inputs, outputs=outputs, states=states)
    model.note = "as measured"                      # a user's own attribute, kept by deepcopy
    once = pickle.loads(pickle.dumps(model))
    for dup in (copy.copy(model), copy.deepcopy(model), once, pickle.loads(pickle.dumps(once))):
        assert type(dup) is type(model) and dup is not model
        assert (dup.name, dup.input_labels, dup.output_labels, dup.state_labels, dup.note) == (
            "renamed", inputs, outputs, states, "as measured")
        # still the same immutable model (the constructor made it)
        np.testing.assert_array_equal(dup.A, model.A)
        assert not dup.A.flags.writeable
        with pytest.raises(AttributeError, match="read-only"):
            dup.A = model.A


def test_an_unchanged_model_pickles_as_its_arguments():
    truck = vb.SprungMass(1000.0, 4e5, 2e3, name="truck")
    unbuilt = pickle.dumps(truck)
    assert truck.poles().size == 2                  # built now
    # the constructor arguments (with the name) alone, built or not: no python-control state
    assert pickle.dumps(truck) == unbuilt and b"input_index" not in unbuilt
    truck.update_names(inputs=["w"])
    renamed = pickle.dumps(truck)
    assert b"input_index" in renamed and b"state_index" not in renamed  # only what changed
    assert copy.copy(truck).input_labels == ["w"]


def test_a_model_is_one_object_to_numpy(model):
    # StateSpace indexes signals (sys[out, in]); with a len() too numpy would take a model
    # for a sequence, so no model has one (a group's members are group.vehicles)
    assert np.array([model, model], dtype=object).shape == (2,)
    assert np.array([model], dtype=object).shape == (1,)


def test_models_are_immutable(model):
    name = next(p for p in ("length", "mass", "sprung_mass", "vehicles") if p in vars(model))
    with pytest.raises(AttributeError, match="read-only"):
        setattr(model, name, getattr(model, name))
    for matrix in ("A", "B", "C", "D"):
        with pytest.raises(AttributeError, match="read-only"):
            setattr(model, matrix, getattr(model, matrix))
        with pytest.raises(ValueError, match="read-only"):
            getattr(model, matrix)[...] = 0.0
    model.name = "renamed"                          # the name is python-control's to change
    assert model.name == "renamed"


def test_replace_makes_a_changed_model():
    truck = vb.SprungMass(1e4, 4e6, 2e4, name="truck")
    softer = truck.replace(stiffness=2e6)
    assert (softer.stiffness, softer.mass, softer.name) == (2e6, 1e4, "truck")
    assert truck.stiffness == 4e6
    assert softer.poles()[0].imag == pytest.approx(np.sqrt(2e6 / 1e4 - 1), rel=1e-12)
    beam = vb.ContinuousBeam([20.0, 20.0], 1e10, 5e3, rayleigh=(0.02, 1.0, 8.0))
    assert beam.replace(n_modes=3).rayleigh == pytest.approx(beam.rayleigh)
    truck2 = vb.TwoAxleTruck(2e4, 8e4, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4).replace(rear_damping=0.0)
    assert truck2.damping.tolist() == [1e4, 0.0]
    with pytest.raises(TypeError, match="unknown parameter.*'stifness'"):
        truck.replace(stifness=1.0)
    with pytest.raises(ValueError, match="inputs must be 'zc_dot'"):
        truck.replace(inputs="zc")


def test_caller_arrays_are_copied_not_frozen():
    spans = np.array([20.0, 25.0])
    beam = vb.ContinuousBeam(spans, 1e10, 5e3)
    spans[0] = 1.0
    assert spans.flags.writeable and beam.span_lengths.tolist() == [20.0, 25.0]


# --------------------------------------------------------------------------- the input forms
@pytest.mark.parametrize("make", [
    lambda **kw: vb.SprungMass(1e4, 4e6, 2e4, **kw),
    lambda **kw: vb.QuarterCar(250.0, 37.5, 15825.0, 1500.0, 163250.0, 200.0, **kw),
    lambda **kw: vb.TwoAxleTruck(2e4, 8e4, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4, **kw),
], ids=["SprungMass", "QuarterCar", "TwoAxleTruck"])
def test_rate_input_drives_the_vehicle_like_elevation_and_rate(make):
    """A road given as its rate alone moves the vehicle as the consistent pair (zc, zc_dot)."""
    rate, pair = make(), make(inputs=PAIR)
    T = np.linspace(0.0, 3.0, 3001)
    # a 5 cm, 1 s bump (1 - cos) under each axle, the rear one 0.25 s later
    delays = np.arange(rate.ninputs) * 0.25
    tau = np.clip(T[None] - delays[:, None], 0.0, 1.0)
    zc = 0.025 * (1 - np.cos(2 * np.pi * tau))
    zcd = np.where((tau > 0) & (tau < 1), 0.025 * 2 * np.pi * np.sin(2 * np.pi * tau), 0.0)
    a = ct.forced_response(rate, T, zcd)
    b = ct.forced_response(pair, T, np.vstack([zc, zcd]))
    np.testing.assert_allclose(a.outputs, b.outputs, rtol=0,
                               atol=2e-3 * np.max(np.abs(b.outputs)))
    # A step on the rate form is a physical road: a grade change (the ramp zc = t).
    ramp = ct.forced_response(pair, T, np.vstack([np.vstack([T] * rate.ninputs),
                                                 np.ones((rate.ninputs, T.size))]))
    step = ct.step_response(rate, T)
    np.testing.assert_allclose(np.sum(step.outputs, axis=1), ramp.outputs, rtol=0,
                               atol=1e-6 * np.max(np.abs(ramp.outputs)))


def test_interconnect_uses_the_pair_form_whatever_the_vehicle():
    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    truck = vb.SprungMass.from_frequency(5e3, 3.0, 0.1)
    a = vb.interconnect(bridge, truck, speed=20.0)
    b = vb.interconnect(bridge, truck.replace(inputs=PAIR), speed=20.0)
    assert a.state_labels == b.state_labels == ["bridge_eta[0]", "bridge_eta_dot[0]",
                                                "vehicle_z", "vehicle_z_dot"]
    t = np.linspace(0.0, 1.25, 101)
    np.testing.assert_allclose(ct.input_output_response(a, t, 0.0).outputs,
                               ct.input_output_response(b, t, 0.0).outputs, rtol=1e-12)


def test_a_vehicle_parked_on_a_lumped_bridge_by_ct_interconnect():
    """python-control's interconnect of the two models is the frozen coupled system."""
    bridge = vb.LumpedBridge(1e5, 4e7, 30.0, damping_ratio=0.02, name="bridge")
    truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.1, inputs=PAIR, name="truck")
    # the contact point rides the bridge; the truck's dynamic road force loads it (Q = +f)
    parked = ct.interconnect(
        [bridge, truck], connections=[["truck.zc", "bridge.q[0]"],
                                      ["truck.zc_dot", "bridge.q_dot[0]"],
                                      ["bridge.Q[0]", "truck.road_force"]],
        inplist=["bridge.Q[0]"], inputs=["force"],   # plus an external force on the mass
        outlist=["bridge.deflection"], outputs=["deflection"], check_unused=False)
    assert isinstance(parked, ct.StateSpace)   # python-control keeps an LTI interconnection LTI
    frozen = vb.frozen_system(bridge, truck, 15.0, speed=20.0)
    np.testing.assert_allclose(np.sort_complex(parked.poles()), np.sort_complex(frozen.poles()),
                               rtol=1e-10)


def test_bridge_velocity_feedback_adds_modal_damping():
    """ct.feedback on a bridge: a damper c_a on mode 0 raises its damping ratio."""
    beam = vb.SimplySupportedBeam(25.0, 2.9e10, 9e3, damping_ratio=0.02, n_modes=2)
    c_a = 5e4
    K = np.zeros((beam.ninputs, beam.noutputs))
    K[0, beam.output_labels.index("q_dot[0]")] = c_a
    closed = ct.feedback(beam, K)
    zeta = 0.02 + c_a / (2 * beam.circular_frequencies[0] * beam.modal_mass[0])
    damped = beam.replace(damping_ratio=[zeta, 0.02])
    np.testing.assert_allclose(np.sort_complex(closed.poles()), np.sort_complex(damped.poles()),
                               rtol=1e-10)


def test_statespace_method_is_deprecated():
    truck = vb.SprungMass(1e4, 4e6, 2e4)
    with pytest.warns(DeprecationWarning, match="is a control.StateSpace"):
        old = truck.statespace()
    assert old.input_labels == ["zc", "zc_dot"] and old.name == "vehicle"
    with pytest.warns(DeprecationWarning, match="is a control.StateSpace"):
        assert vb.LumpedBridge(1e5, 4e7, 30.0).statespace().name == "bridge"


def test_crossing_response_plot_takes_python_controls_keywords_too():
    """resp.plot() is the crossing plot; with a time_response_plot keyword it is
    python-control's TimeResponseData.plot, as ct.time_response_plot(resp, ...) is."""
    import matplotlib.pyplot as plt

    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    resp = vb.crossing_response(bridge, vb.SprungMass.from_frequency(5e3, 3.0, 0.1), None, 20.0)
    # the crossing plot, a matplotlib line keyword passed on: 3 rows against position
    vbi = resp.plot(linestyle="--", color="k")
    line = vbi.lines[0, 0][0]
    assert vbi.axes.shape == (3, 1) and line.get_linestyle() == "--"
    np.testing.assert_array_equal(line.get_xdata(), resp.position)
    # python-control's: 3 outputs then 2 inputs (r, r_dot), one row each, against time
    pc = resp.plot(plot_inputs=True)
    direct = ct.time_response_plot(resp, plot_inputs=True)
    assert pc.axes.shape == direct.axes.shape == (5, 1)
    assert [a.get_ylabel() for a in pc.axes[:, 0]] == [a.get_ylabel() for a in direct.axes[:, 0]]
    np.testing.assert_array_equal(pc.lines[0, 0][0].get_xdata(), resp.time)
    np.testing.assert_array_equal(pc.lines[0, 0][0].get_ydata(), resp.outputs[0])
    assert resp.plot("r:", overlay_signals=True).axes.shape == (1, 1)  # all 3 outputs, one axes
    with pytest.raises(TypeError, match=r"\['x_unit'\] of the crossing plot .*"
                                        r"\['plot_inputs'\] of python-control's"):
        resp.plot(x_unit=0.3048, plot_inputs=True)
    with pytest.raises(TypeError, match="format string 'r:'.*linestyle="):
        resp.plot("r:")
    with pytest.raises(TypeError, match=r"\['overlay_signals'\].*"
                                        r"control\.time_response_plot\(response, overlay_"):
        vb.plotting.crossing_plot(resp, overlay_signals=True)
    plt.close("all")


def test_crossings_never_build_the_python_control_part():
    """The engine reads the physical parameters only: no StateSpace construction cost."""
    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    truck = vb.SprungMass.from_frequency(5e3, 3.0, 0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        vb.crossing_response(bridge, truck, speed=20.0)
        vb.batch_crossings(bridge, [truck, truck.replace(mass=6e3)], None, 20.0)
    assert not vars(bridge).get("_built") and not vars(truck).get("_built")
