"""Units, vehicle and bridge models: parameters, derived quantities, StateSpace views."""

import pickle

import control as ct
import numpy as np
import pytest

import vbictl as vb
from vbictl.units import ft, g, inch, kip, lbf, mile, mph, slinch, slug

# -- units -------------------------------------------------------------------------------------


def test_units_exact_definitions():
    # NIST SP 811: 1 in = 0.0254 m, 1 lbf = 0.45359237 kg * 9.80665 m/s^2 (exact).
    assert inch == 0.0254 and ft == 0.3048 and mile == 1609.344
    assert lbf == pytest.approx(4.4482216152605, rel=1e-15)
    assert kip == 1000 * lbf
    assert slug == pytest.approx(14.593902937, rel=1e-9)
    assert slinch == pytest.approx(175.126835, rel=1e-8)  # 12 slug
    assert mph == pytest.approx(0.44704, rel=1e-15)
    assert g == 9.80665
    # 1 m/km = 63.36 in/mi exactly (63360 in per mile / 1000).
    assert vb.units.iri_to_in_per_mi(1.0) == pytest.approx(63.36, rel=1e-15)
    assert vb.units.iri_to_m_per_km(63.36) == pytest.approx(1.0, rel=1e-15)


@pytest.mark.parametrize("text,value", [("140ft", 140 * 0.3048), ("0.125in", 0.125 * 0.0254),
                                        ("3 Hz", 3.0), ("2000slinch", 2000 * slinch),
                                        ("1e3", 1000.0), ("30mph", 30 * mph)])
def test_parse_quantity(text, value):
    assert vb.units.parse_quantity(text) == pytest.approx(value, rel=1e-15)


@pytest.mark.parametrize("text", ["ft140", "12 furlong", "", "1..2ft"])
def test_parse_quantity_rejects(text):
    with pytest.raises(ValueError, match="length"):
        vb.units.parse_quantity(text, name="length")


def test_parse_quantity_refuses_values_beyond_the_float_range():
    # '1e999ft' was inf, reported later as the model's "wheelbase must be finite"
    for text in ("1e999ft", "1e308mi"):
        with pytest.raises(ValueError, match=f"--wheelbase: '{text}' is beyond the float range"):
            vb.units.parse_quantity(text, name="--wheelbase")


# -- the study notes' parameter sets -----------------------------------------------------------


def test_notes_140ft_bridge_frequency():
    # Notes, "more representative" set: 140 ft, EI = 34.5908e12 lb in^2, 2000 slinch -> 3 Hz.
    L = 140 * ft
    bridge = vb.SimplySupportedBeam(L, 34.5908e12 * lbf * inch**2, 2000 * slinch / L)
    assert bridge.frequencies[0] == pytest.approx(3.000, abs=5e-4)
    assert bridge.mass == pytest.approx(2000 * slinch, rel=1e-12)


def test_notes_test_truck_frequency():
    # Notes: 200 slinch, 80852 lb/in -> 3.2 Hz, 20 % damping.
    truck = vb.SprungMass.from_damping_ratio(200 * slinch, 80852 * lbf / inch, 0.2)
    assert truck.frequencies[0] == pytest.approx(3.2, abs=5e-5)
    assert truck.damping_ratio == pytest.approx(0.2, rel=1e-14)
    same = vb.SprungMass.from_frequency(200 * slinch, 3.2, 0.2)
    assert same.stiffness / (lbf / inch) == pytest.approx(80852, rel=1e-4)


@pytest.mark.parametrize("calibration,model_over_beam", [("beam", 96 / np.pi**4),
                                                          ("mode", 1.0)])
def test_notes_40ft_bridge2beam(calibration, model_over_beam):
    # Notes: 40 ft, f = 9.94 Hz, k_mid = 587723 lb/in (bridge2beam). Both calibrations
    # recover f exactly (DESIGN.md 2); the midspan static deflection under P is P/k for the
    # calibrated convention and P/k * 96/pi^4 (model under "beam") otherwise.
    L, k, P = 40 * ft, 587723 * lbf / inch, 1e5
    b = vb.SimplySupportedBeam.from_midspan_stiffness(L, 9.94, k, calibration=calibration)
    assert b.frequencies[0] == pytest.approx(9.94, rel=1e-13)
    model = b.static_deflection(P, static="model")
    beam = b.static_deflection(P, static="beam")
    assert model == pytest.approx(P / k * model_over_beam, rel=1e-12)
    assert model / beam == pytest.approx(96 / np.pi**4, rel=1e-12)


def test_stiffness_factor_scales_stiffness_only():
    L, k = 40 * ft, 1e8
    b1 = vb.SimplySupportedBeam.from_midspan_stiffness(L, 9.94, k)
    b4 = vb.SimplySupportedBeam.from_midspan_stiffness(L, 9.94, k, stiffness_factor=4.07)
    assert b4.EI == pytest.approx(4.07 * b1.EI, rel=1e-14)
    assert b4.frequencies[0] == pytest.approx(9.94, rel=1e-13)


# -- bridges -----------------------------------------------------------------------------------


def test_simply_supported_modal_properties():
    L, EI, m = 25.0, 2.87e9 * 2.9, 2303.0
    b = vb.SimplySupportedBeam(L, EI, m, damping_ratio=0.02, n_modes=4)
    j = np.arange(1, 5)
    # omega_j = (j pi / L)^2 sqrt(EI / m) (Clough & Penzien, eq. 18-30)
    assert np.allclose(b.circular_frequencies, (j * np.pi / L) ** 2 * np.sqrt(EI / m),
                       rtol=1e-14)
    assert np.allclose(b.modal_mass, m * L / 2)
    assert np.allclose(b.modal_damping, 2 * 0.02 * b.circular_frequencies * m * L / 2)
    assert np.allclose(b.mode_shapes(L / 2), [1, 0, -1, 0], atol=1e-15)
    assert np.allclose(b.mode_shapes(np.array([-1.0, L + 1])), 0)
    # slope is the derivative of the shape (central difference)
    s, e = 7.3, 1e-6
    assert np.allclose(b.mode_slopes(s), (b.mode_shapes(s + e) - b.mode_shapes(s - e)) / (2 * e),
                       rtol=1e-8)


def test_beam_influence_is_exact_elastic_solution():
    # Roark: deflection at x of a simply supported beam, unit load at a; Maxwell reciprocity.
    b = vb.SimplySupportedBeam(10.0, 1e8, 1e3)
    assert b.static_deflection(1.0, 5.0, 5.0, "beam") == pytest.approx(1000 / (48 * 1e8))
    assert b.influence(2.0, 7.0, "beam") == pytest.approx(b.influence(7.0, 2.0, "beam"))
    # many modes of the model converge to the beam solution (1/j^4 series)
    many = vb.SimplySupportedBeam(10.0, 1e8, 1e3, n_modes=60)
    assert many.influence(3.0, 5.0) == pytest.approx(b.influence(3.0, 5.0, "beam"), rel=1e-6)


def test_bridge_statespace_named_and_consistent():
    b = vb.SimplySupportedBeam.from_frequency(20.0, 3.0, mass=1e5, damping_ratio=0.05, n_modes=3)
    sys = b
    assert isinstance(sys, ct.StateSpace)
    assert sys.input_labels == ["Q[0]", "Q[1]", "Q[2]"]
    assert sys.output_labels == ["q[0]", "q[1]", "q[2]", "q_dot[0]", "q_dot[1]", "q_dot[2]",
                                 "deflection"]
    assert not set(sys.output_labels) & set(sys.state_labels)
    # the poles are the modes: -zeta w +- j w sqrt(1 - zeta^2)
    w = b.circular_frequencies
    expected = np.concatenate([-0.05 * w + 1j * w * np.sqrt(1 - 0.05**2),
                               -0.05 * w - 1j * w * np.sqrt(1 - 0.05**2)])
    assert np.allclose(np.sort_complex(sys.poles()), np.sort_complex(expected), rtol=1e-10)
    # DC gain of the first mode: 1 / K
    assert ct.dcgain(sys)[0, 0] == pytest.approx(1 / b.modal_stiffness[0], rel=1e-12)


def test_lumped_bridge():
    b = vb.LumpedBridge(mass=1e5, stiffness=4e7, length=30.0, damping_ratio=0.02)
    assert b.frequencies[0] == pytest.approx(np.sqrt(400) / (2 * np.pi))
    assert b.mode_shapes(15.0)[0] == 1.0 and b.mode_shapes(31.0)[0] == 0.0
    assert b.static_deflection(1e4) == pytest.approx(1e4 / 4e7)
    assert b.static_deflection(1e4, static="beam") == b.static_deflection(1e4)


# -- vehicles ----------------------------------------------------------------------------------


def test_sprung_mass_statespace_transfer_function():
    m, k, c = 1000.0, 4e5, 2e3
    sys = vb.SprungMass(m, k, c, inputs=("zc", "zc_dot"))
    assert sys.input_labels == ["zc", "zc_dot"] and sys.state_labels == ["z", "z_dot"]
    # Road force from the contact elevation: f = k(z - zc) + c(z' - zc') with
    # z/zc = (cs + k)/(ms^2 + cs + k)  =>  f/zc = -m s^2 (cs + k)/(m s^2 + c s + k).
    s = 1j * 2 * np.pi * 2.5
    H = sys(s)
    from_elevation = H[0, 0] + s * H[0, 1]
    expected = -m * s**2 * (c * s + k) / (m * s**2 + c * s + k)
    assert from_elevation == pytest.approx(expected, rel=1e-12)
    # acceleration = -f / m
    assert H[1, 0] + s * H[1, 1] == pytest.approx(-expected / m, rel=1e-12)


def test_golden_car_parameters_and_frequencies():
    car = vb.GoldenCar(sprung_mass=250.0)
    p = vb.vehicles.GOLDEN_CAR
    assert car.tire_stiffness / car.sprung_mass == p["k1"] == 653.0
    assert car.suspension_stiffness / car.sprung_mass == p["k2"] == 63.3
    assert car.suspension_damping / car.sprung_mass == p["c"] == 6.0
    assert car.unsprung_mass / car.sprung_mass == p["mu"] == 0.15
    # undamped frequencies from the 2-DOF eigenproblem, computed independently
    M = np.diag([1.0, 0.15])
    K = np.array([[63.3, -63.3], [-63.3, 63.3 + 653.0]])
    w = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    assert np.allclose(car.frequencies, w / (2 * np.pi), rtol=1e-12)
    assert car.weight == pytest.approx(1.15 * 250.0 * g)


def test_moving_force_has_no_states():
    v = vb.MovingForce(1e5)
    sys = v
    assert sys.nstates == 0 and v.weight == 1e5
    assert np.all(sys.D == 0)


@pytest.mark.parametrize("factory,kwargs,param", [
    (vb.SprungMass, dict(mass=0.0, stiffness=1.0, damping=0.0), "mass"),
    (vb.SprungMass, dict(mass=1.0, stiffness=-1.0, damping=0.0), "stiffness"),
    (vb.SprungMass, dict(mass=1.0, stiffness=1.0, damping=-1e-3), "damping"),
    (vb.SprungMass, dict(mass=np.nan, stiffness=1.0, damping=0.0), "mass"),
    (vb.MovingForce, dict(force=np.inf), "force"),
    (vb.SimplySupportedBeam, dict(length=-1.0, EI=1.0, mass_per_length=1.0), "length"),
    (vb.SimplySupportedBeam, dict(length=1.0, EI=0.0, mass_per_length=1.0), "EI"),
    (vb.SimplySupportedBeam, dict(length=1.0, EI=1.0, mass_per_length=1.0, damping_ratio=-0.1),
     "damping_ratio"),
    (vb.SimplySupportedBeam, dict(length=1.0, EI=1.0, mass_per_length=1.0, n_modes=0),
     "n_modes"),
    (vb.LumpedBridge, dict(mass=1.0, stiffness=1.0, length=0.0), "length"),
    (vb.QuarterCar, dict(sprung_mass=1, unsprung_mass=1, suspension_stiffness=1,
                         suspension_damping=1, tire_stiffness=0), "tire_stiffness"),
])
def test_bad_parameters_name_themselves(factory, kwargs, param):
    with pytest.raises((ValueError, TypeError), match=param):
        factory(**kwargs)


def test_from_frequency_needs_one_mass():
    with pytest.raises(ValueError, match="exactly one"):
        vb.SimplySupportedBeam.from_frequency(10.0, 3.0)
    with pytest.raises(ValueError, match="calibration"):
        vb.SimplySupportedBeam.from_midspan_stiffness(10.0, 3.0, 1e7, calibration="fe")


def test_simply_supported_damping_as_fe_users_enter_it():
    # Per-mode ratios and Rayleigh damping, as ContinuousBeam takes them:
    # one span of ContinuousBeam and the sine beam give the same ratios (to the FE
    # frequencies' accuracy), Rayleigh is exactly zeta at f_a and f_b (Chopra 11.4).
    L, EI, mbar = 30.0, 2e10, 8e3
    each = vb.SimplySupportedBeam(L, EI, mbar, damping_ratio=[0.01, 0.02, 0.05], n_modes=3)
    assert each.damping_ratio.tolist() == [0.01, 0.02, 0.05]
    poles = sorted(ct.poles(each), key=abs)
    assert np.allclose([-p.real / abs(p) for p in poles], np.repeat(each.damping_ratio, 2),
                       rtol=1e-9)
    f = vb.SimplySupportedBeam(L, EI, mbar, n_modes=3).frequencies
    ray = vb.SimplySupportedBeam(L, EI, mbar, n_modes=3, rayleigh=(0.03, f[0], f[2]))
    assert ray.damping_ratio[[0, 2]] == pytest.approx([0.03, 0.03], rel=1e-12)
    a0, a1 = ray.rayleigh
    w = ray.circular_frequencies
    assert np.allclose(ray.modal_damping, a0 * ray.modal_mass + a1 * ray.modal_stiffness,
                       rtol=1e-12)
    fe = vb.ContinuousBeam([L], EI, mbar, n_modes=3, rayleigh=(0.03, f[0], f[2]))
    assert np.allclose(fe.damping_ratio, ray.damping_ratio, rtol=1e-5)
    assert np.allclose(ray.damping_ratio, a0 / (2 * w) + a1 * w / 2, rtol=1e-12)
    # the spec survives replace, pickling and the frequency constructors
    assert ray.replace(n_modes=4).rayleigh == pytest.approx(ray.rayleigh)
    assert pickle.loads(pickle.dumps(ray)).damping_ratio.tolist() == ray.damping_ratio.tolist()
    byf = vb.SimplySupportedBeam.from_frequency(L, 3.0, mass=2e5, n_modes=2,
                                                rayleigh=(0.02, 3.0, 12.0))
    assert byf.damping_ratio == pytest.approx([0.02, 0.02], rel=1e-12)
    with pytest.raises(ValueError, match="not both"):
        vb.SimplySupportedBeam(L, EI, mbar, damping_ratio=0.01, rayleigh=(0.02, 1.0, 2.0))
    with pytest.raises(ValueError, match=r"rayleigh\[2\] \(f_b, Hz\) must be > 0"):
        vb.SimplySupportedBeam(L, EI, mbar, rayleigh=(0.02, 1.0, 0.0))
    with pytest.raises(ValueError, match=r"damping_ratio must be a number or one value per mode"):
        vb.SimplySupportedBeam(L, EI, mbar, damping_ratio=[0.01, 0.02], n_modes=3)
