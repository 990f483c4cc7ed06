"""Frequency-domain tools on the separate models: kinematics tables, spatial-frequency
responses against closed forms, the IRI response curve, and PSD propagation checked
against a long simulated crossing."""

from __future__ import annotations

import types

import control as ct
import numpy as np
import pytest
import scipy.signal

import vbictl as vb
from vbictl import frequency as fr
from vbictl.units import ft, inch, kmh, lbf, slinch

NOTES_WAVELENGTHS_FT = [50, 30, 20, 10, 5]

# The study notes' "Targeting spatial frequencies" tables, exactly as printed.
NOTES_FORCING = {  # wavelength (ft): (720 in/s, 1080 in/s) in Hz
    50: ("1.2", "1.8"), 30: ("2", "3"), 20: ("3", "4.5"), 10: ("6", "9"), 5: ("12", "18"),
}
NOTES_STOPBAND = {  # wavelength (ft): the two printed columns, cycles/in
    50: ("0.0013", "0.0020"), 30: ("0.0022", "0.0033"), 20: ("0.0033", "0.0050"),
    10: ("0.0067", "0.010"), 5: ("0.0133", "0.020"),
}


def _decimals(text: str) -> int:
    return len(text.split(".")[1]) if "." in text else 0


def _truck():
    return vb.SprungMass.from_damping_ratio(200 * slinch, 80852 * lbf / inch, 0.2)


# ------------------------------------------------------------------------ 1. kinematics
def test_forcing_frequency_notes_examples_and_inverses():
    assert fr.forcing_frequency(720 * inch, 50 * ft) == pytest.approx(1.2, rel=1e-12)
    assert fr.forcing_frequency(1080 * inch, 20 * ft) == pytest.approx(4.5, rel=1e-12)
    lam = np.array([[1.0], [2.0], [4.0]])
    v = np.array([10.0, 20.0])
    f = fr.forcing_frequency(v, lam)
    assert f.shape == (3, 2)
    np.testing.assert_allclose(fr.critical_wavelength(f, v), np.broadcast_to(lam, (3, 2)))
    np.testing.assert_allclose(fr.critical_speed(f, lam), np.broadcast_to(v, (3, 2)))
    # The notes' "Parameter 1": 3 Hz at 50 mph is 24.4 ft (7.45 m).
    lam_c = fr.critical_wavelength(3.0, 50 * vb.units.mph)
    assert (round(lam_c, 2), round(lam_c / ft, 1)) == (7.45, 24.4)


def test_forcing_table_reproduces_every_printed_digit():
    t = fr.forcing_table([w * ft for w in NOTES_WAVELENGTHS_FT], [720 * inch, 1080 * inch],
                         wavelength_unit="ft", speed_unit="in/s")
    assert t.index.name == "wavelength (ft)"
    assert list(t.columns) == ["f (Hz) at 720 in/s", "f (Hz) at 1080 in/s"]
    for lam_ft, printed in NOTES_FORCING.items():
        for col, text in zip(t.columns, printed):
            value = t.loc[float(lam_ft), col]
            assert f"{round(value, _decimals(text)):.{_decimals(text)}f}" == text


def test_stopband_table_prints_band_edges_not_centre():
    t = fr.stopband_table([w * ft for w in NOTES_WAVELENGTHS_FT], [720 * inch, 1080 * inch],
                          rel_width=0.2, wavelength_unit="ft", speed_unit="in/s",
                          spatial_frequency_unit="cycles/in")
    lo, hi, centre = "n_low (cycles/in)", "n_high (cycles/in)", "n_centre (cycles/in)"
    for lam_ft, (p_lo, p_hi) in NOTES_STOPBAND.items():
        row = t.loc[float(lam_ft)]
        for col, text in ((lo, p_lo), (hi, p_hi)):
            assert f"{round(row[col], _decimals(text)):.{_decimals(text)}f}" == text
        # The printed numbers are not the centre 1/lambda (50 ft: 0.00167/in).
        assert f"{round(row[centre], _decimals(p_lo)):.{_decimals(p_lo)}f}" != p_lo
    # Temporal edges: +-20 % of v / lambda at each speed.
    assert t.loc[20.0, "f_low (Hz) at 1080 in/s"] == pytest.approx(3.6)
    assert t.loc[20.0, "f_high (Hz) at 1080 in/s"] == pytest.approx(5.4)


@pytest.mark.parametrize("call, match", [
    (lambda: fr.forcing_frequency(-1.0, 2.0), "speed must be > 0"),
    (lambda: fr.critical_wavelength(3.0, [10.0, np.nan]), "speed must be finite"),
    (lambda: fr.critical_speed("3", 2.0), "frequency must be an array of real"),
    (lambda: fr.forcing_table([1.0], [1.0], wavelength_unit="parsec"), "unknown unit"),
    (lambda: fr.stopband_table([1.0], [1.0], rel_width=1.5), r"rel_width must be in \[0"),
    (lambda: fr.stopband_table([1.0], [1.0], spatial_frequency_unit="Hz"),
     "spatial_frequency_unit must look like"),
])
def test_kinematics_bad_input(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call()


# ------------------------------------------------------------ 2. spatial-frequency response
def _golden_closed_form(s):
    """Golden car per unit sprung mass (Sayers 1995): deflection and body per unit elevation."""
    k1, k2, c, mu = 653.0, 63.3, 6.0, 0.15
    den = (mu * s**2 + c * s + k2 + k1) * (s**2 + c * s + k2) - (c * s + k2) ** 2
    zu = k1 * (s**2 + c * s + k2) / den
    zs = k1 * (c * s + k2) / den
    return zu - zs, zs


def test_spatial_frequency_response_golden_car_closed_form():
    sys = vb.GoldenCar()  # driven by zc_dot: the response per elevation is j w times it
    v = 80 * kmh
    n = np.geomspace(0.02, 5.0, 300)
    resp = fr.spatial_frequency_response(sys, n, speed=v, outputs="acceleration")
    assert isinstance(resp, ct.FrequencyResponseData)
    assert resp.input_labels == ["zc"] and resp.output_labels == ["acceleration"]
    np.testing.assert_allclose(resp.omega, 2 * np.pi * v * n)
    np.testing.assert_allclose(resp.wavelengths, 1 / n)
    s = 1j * resp.omega
    _, zs = _golden_closed_form(s)
    np.testing.assert_allclose(resp.frdata[0, 0], s**2 * zs, rtol=1e-9)
    # wavelengths= gives the same response, returned in ascending n.
    again = fr.spatial_frequency_response(sys, wavelengths=1 / n[::-1], speed=v,
                                          outputs="acceleration")
    np.testing.assert_allclose(again.frdata, resp.frdata)


def test_rate_input_is_folded_into_elevation():
    truck = _truck()
    sys = truck.replace(inputs=("zc", "zc_dot"))
    v, n = 20.0, np.array([0.05, 0.1, 0.3])
    w = 2 * np.pi * v * n
    raw = np.asarray(sys(1j * w, squeeze=False))
    folded = fr.spatial_frequency_response(sys, n, speed=v)
    assert folded.input_labels == ["zc"]
    np.testing.assert_allclose(folded.frdata[:, 0], raw[:, 0] + 1j * w * raw[:, 1])
    only_rate = fr.spatial_frequency_response(sys, n, speed=v, inputs=["zc_dot"])
    np.testing.assert_allclose(only_rate.frdata[:, 0], raw[:, 1])
    # The default form, driven by zc_dot alone, gives the same response per elevation.
    for inputs in (None, "zc"):
        alone = fr.spatial_frequency_response(truck, n, speed=v, inputs=inputs)
        assert alone.input_labels == ["zc"]
        np.testing.assert_allclose(alone.frdata, folded.frdata, rtol=1e-12)
    # Named explicitly, its rate input stays a rate: per m/s of zc_dot, 1 / (j w) of that.
    rate = fr.spatial_frequency_response(truck, n, speed=v, inputs="zc_dot")
    assert rate.input_labels == ["zc_dot"]
    np.testing.assert_allclose(1j * w * rate.frdata[:, 0], folded.frdata[:, 0], rtol=1e-12)
    # Contact force of the sprung mass: m s^2 (k + c s) / (m s^2 + c s + k) per metre.
    m, k, c = truck.mass, truck.stiffness, truck.damping
    s = 1j * w
    h = fr.vehicle_force_response(truck, v, n)
    np.testing.assert_allclose(h.frdata[0, 0], m * s**2 * (k + c * s) / (m * s**2 + c * s + k))


def test_spatial_frequency_response_bad_input():
    sys = _truck()
    with pytest.raises(ValueError, match="speed must be > 0"):
        fr.spatial_frequency_response(sys, speed=0.0)
    with pytest.raises(ValueError, match="not one of the system's inputs"):
        fr.spatial_frequency_response(sys, speed=10.0, inputs="r")
    with pytest.raises(ValueError, match="spatial_frequencies must be > 0"):
        fr.spatial_frequency_response(sys, [0.0, 1.0], speed=10.0)
    with pytest.raises(TypeError, match="control.StateSpace"):
        fr.spatial_frequency_response(np.eye(2), speed=10.0)
    with pytest.raises(ValueError, match="continuous-time"):
        fr.spatial_frequency_response(ct.c2d(sys, 0.01), speed=10.0)


def _two_axle_system():
    """Two independent sprung masses as one two-axle system (inputs zc[i], zc_dot[i])."""
    a = vb.SprungMass.from_frequency(1000.0, 2.0, 0.2, inputs=("zc", "zc_dot"))
    b = vb.SprungMass.from_frequency(1000.0, 2.0, 0.2, inputs=("zc", "zc_dot"))
    both = ct.append(a, b)
    return ct.ss(both.A, both.B[:, [0, 2, 1, 3]], both.C[[0, 2]], both.D[[0, 2]][:, [0, 2, 1, 3]],
                 inputs=["zc[0]", "zc[1]", "zc_dot[0]", "zc_dot[1]"],
                 outputs=["road_force[0]", "road_force[1]"])


def test_axle_offsets_apply_the_wheelbase_delay():
    sys = _two_axle_system()
    d, v = 4.0, 20.0
    n = np.array([0.05, 1 / (2 * d), 0.3])
    per_axle = fr.spatial_frequency_response(sys, n, speed=v)
    assert per_axle.input_labels == ["zc[0]", "zc[1]"]
    road = fr.spatial_frequency_response(sys, n, speed=v, axle_offsets=[0.0, d])
    assert road.input_labels == ["r"]
    delay = np.exp(-2j * np.pi * n * d)
    np.testing.assert_allclose(road.frdata[1, 0], per_axle.frdata[1, 1] * delay)
    np.testing.assert_allclose(road.frdata[0, 0], per_axle.frdata[0, 0])
    # The two equal forces cancel at the half-wave n = 1/(2 d).
    total = road.frdata[0, 0] + road.frdata[1, 0]
    assert abs(total[1]) < 1e-12 * abs(road.frdata[0, 0, 1])
    # Each axle of the PSD carries the full road: the same RMS as a single axle.
    res = fr.response_psd(sys, _iso_c, v, axle_offsets=[0.0, d])
    assert res.rms["road_force[0]"] == pytest.approx(res.rms["road_force[1]"], rel=1e-12)
    with pytest.raises(ValueError, match="axle_offsets needs one distance"):
        fr.spatial_frequency_response(sys, n, speed=v, axle_offsets=[0.0])
    with pytest.raises(ValueError, match="give axle_offsets"):
        fr.response_psd(sys, _iso_c, v)


# ------------------------------------------------------------------------ 3. IRI gain
def test_iri_gain_matches_closed_form_and_published_peaks():
    lam = np.geomspace(0.5, 100.0, 20000)
    gain = fr.iri_gain(lam)
    dfl, _ = _golden_closed_form(1j * 2 * np.pi * (80 * kmh) / lam)
    np.testing.assert_allclose(gain, np.abs(dfl), rtol=1e-9)
    peaks = scipy.signal.argrelmax(gain)[0]
    assert len(peaks) == 2
    (l1, g1), (l2, g2) = sorted((lam[i], gain[i]) for i in peaks)
    # Sayers' curve: about 1.68 near 2.3 m and 1.54 near 15.4 m. Measured: 1.676 at
    # 2.29 m and 1.538 at 15.8 m -- the body peak is broad, hence 3 % on its place.
    assert g1 == pytest.approx(1.68, abs=0.01) and l1 == pytest.approx(2.3, rel=0.03)
    assert g2 == pytest.approx(1.54, abs=0.01) and l2 == pytest.approx(15.4, rel=0.03)
    # The 250 mm moving average multiplies by sinc(0.25 / lambda).
    assert fr.iri_gain(2.29, moving_average=0.25) == pytest.approx(
        fr.iri_gain(2.29) * np.sinc(0.25 / 2.29))
    assert np.shape(fr.iri_gain(np.ones((2, 3)))) == (2, 3)


def test_bridge_receptance_two_modes_closed_form():
    b = vb.SimplySupportedBeam(30.0, 2e10, 8e3, damping_ratio=[0.02, 0.03], n_modes=2)
    w = np.linspace(1.0, 150.0, 200)
    a, x = 7.0, 15.0
    h = fr.bridge_receptance(b, a, w, at=x)
    assert h.input_labels == ["force"] and h.output_labels == ["deflection"]
    M, C, K = b.modal_mass, b.modal_damping, b.modal_stiffness
    phi_a, phi_x = b.mode_shapes(a), b.mode_shapes(x)
    expected = sum(phi_a[j] * phi_x[j] / (K[j] - w**2 * M[j] + 1j * w * C[j]) for j in range(2))
    np.testing.assert_allclose(h.frdata[0, 0], expected, rtol=1e-10)
    with pytest.raises(ValueError, match="position must be in"):
        fr.bridge_receptance(b, 40.0)


# ------------------------------------------------------------------- 4. PSD propagation
ISO_C_GD0 = 256e-6  # ISO 8608 class C, mean Gd(n0 = 0.1 cycles/m), m^3


def _iso_c(n):
    return ISO_C_GD0 * (n / 0.1) ** -2.0


def _random_phase_profile(gd, band, period, dx, seed):
    """Elevation and slope of a periodic random-phase sum of cosines (ISO 8608 Annex-style):
    amplitudes ``sqrt(2 Gd(n_k) dn)`` at ``n_k = k / period`` inside the band."""
    rng = np.random.default_rng(seed)
    N = round(period / dx)
    k = np.arange(N // 2 + 1)
    n = k / period
    inside = (n >= band[0]) & (n <= band[1])
    amp = np.where(inside, np.sqrt(2 * gd(np.where(inside, n, 1.0)) / period), 0.0)
    phase = np.exp(1j * rng.uniform(0, 2 * np.pi, k.size))
    spec = amp * phase * N / 2
    r = np.fft.irfft(spec, N)
    slope = np.fft.irfft(2j * np.pi * n * spec, N)
    return r, slope


ISO_BAND = (0.011, 2.83)  # ISO 8608's class band (cycles/m), in prediction and generation


def _own_profile(v):
    """One period (1000 m) of a periodic random-phase profile, led by its last 100 m."""
    dx = 0.01
    r, slope = _random_phase_profile(_iso_c, ISO_BAND, 1000.0, dx, seed=8608)
    lead = r.size // 10
    return dx, np.concatenate([r[-lead:], r]), v * np.concatenate([slope[-lead:], slope]), lead


def _iso8608_module_profile(v):
    """The profile toolkit's generator (random phases, exact band power per harmonic)."""
    iso = pytest.importorskip("vbictl.profiles.iso8608", reason="ISO 8608 generator absent")
    p = iso.iso8608_profile(1100.0, 0.01, road_class="C", seed=2, band=ISO_BAND)
    assert p.metadata["band"] == ISO_BAND
    # First-order-hold elevation has a piecewise-constant slope (DESIGN.md 2).
    rate = v * np.append(p.slopes, p.slopes[-1])
    return p.dx, p.elevation, rate, round(100.0 / p.dx)


@pytest.mark.parametrize("generate", [_own_profile, _iso8608_module_profile],
                         ids=["own-random-phase", "iso8608_profile"])
def test_psd_prediction_matches_simulated_crossing_within_5_percent(generate):
    truck = _truck()
    v = 720 * inch
    dx, r, r_dot, lead = generate(v)
    # The first 100 m (5.5 s) is the start transient (time constant 1/(zeta w) = 0.25 s).
    sys = truck.replace(inputs=("zc", "zc_dot"))
    t = np.arange(r.size) * dx / v
    _, y, _ = scipy.signal.lsim((sys.A, sys.B, sys.C, sys.D), np.column_stack([r, r_dot]), t)
    sim_rms = np.sqrt(np.mean(y[lead:, 0] ** 2))
    predicted = fr.rms_contact_force(truck, _iso_c, v, spatial_frequencies=ISO_BAND)
    ratio = predicted / sim_rms
    # Measured: 1.0000 (own, exactly periodic) and 0.9994 (iso8608_profile, seed 2).
    assert ratio == pytest.approx(1.0, abs=0.05), f"PSD/simulation RMS ratio {ratio:.4f}"
    # The result object: PSD per Hz integrates to the RMS.
    res = fr.response_psd(fr._contact_force_system(truck), _iso_c, v, outputs="contact_force")
    assert res.rms["contact_force"] == pytest.approx(predicted, rel=1e-12)
    np.testing.assert_allclose(res.frequencies, v * res.spatial_frequencies)
    np.testing.assert_allclose(res.input_psd, _iso_c(res.spatial_frequencies) / v)
    assert np.sqrt(np.trapezoid(res.psd[0], res.frequencies)) == pytest.approx(predicted)


def test_measured_psd_forms_agree_with_function():
    truck = _truck()
    sys = fr._contact_force_system(truck)
    n = np.geomspace(0.011, 2.83, 3000)
    welch_like = types.SimpleNamespace(n=np.concatenate([[0.0], n]),
                                       psd=np.concatenate([[0.0], _iso_c(n)]))
    a = fr.response_psd(sys, _iso_c, 20.0, outputs="contact_force").rms.iloc[0]
    b = fr.response_psd(sys, welch_like, 20.0, outputs="contact_force").rms.iloc[0]
    c = fr.response_psd(sys, (n, _iso_c(n)), 20.0, outputs="contact_force").rms.iloc[0]
    assert b == pytest.approx(a, rel=1e-3) and c == pytest.approx(a, rel=1e-3)
    with pytest.raises(ValueError, match="within the measured PSD's band"):
        fr.response_psd(sys, (n, _iso_c(n)), 20.0, spatial_frequencies=(0.001, 1.0))
    with pytest.raises(ValueError, match="one elevation input"):
        fr.response_psd(sys, _iso_c, 20.0, inputs=["zc", "zc_dot"])
    with pytest.raises(TypeError, match="profile_psd must be"):
        fr.response_psd(sys, 3.0, 20.0)
    # a slope spectrum (m) had been taken as Gd(n) (m^3): a class C road's RMS contact force
    # read 1.71 x the weight against 0.385 x from its elevation spectrum
    road = vb.iso8608_profile(400.0, 0.05, road_class="C", seed=3)
    slope = vb.profile_psd(road, quantity="slope")
    with pytest.raises(ValueError, match="profile_psd must be an elevation spectrum Gd\\(n\\) "
                       r"\(m\^3\), got a slope spectrum"):
        fr.response_psd(sys, slope, 20.0)
    fr.response_psd(sys, vb.profile_psd(road), 20.0)  # the elevation one is taken


def test_class_letter_uses_iso8608_module():
    pytest.importorskip("vbictl.profiles.iso8608", reason="ISO 8608 module not landed yet")
    from vbictl.profiles.iso8608 import iso8608_gd0

    assert iso8608_gd0("C", which="mean") == pytest.approx(ISO_C_GD0)
    truck = _truck()
    by_letter = fr.rms_contact_force(truck, "C", 20.0)
    by_function = fr.rms_contact_force(truck, _iso_c, 20.0)
    assert by_letter == pytest.approx(by_function, rel=1e-9)


# ------------------------------------------------------------------------------ figures
def test_spatial_bode_plot_axes_are_wavelength_and_forcing_frequency():
    import matplotlib.pyplot as plt

    from vbictl.plotting import response_psd_plot, spatial_bode_plot

    plt.close("all")  # control.bode_plot overlays on a matching current figure
    truck = _truck()
    v = 720 * inch
    h = fr.vehicle_force_response(truck, v)
    cplt = spatial_bode_plot(h, mark_frequencies=3.0, wavelength_unit="ft")
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (2, 1)
    x = cplt.lines[0, 0][0].get_xdata()
    np.testing.assert_allclose(np.sort(x), np.sort(h.wavelengths / ft))
    top = cplt.axes[0, 0].child_axes
    assert len(top) == 1 and "forcing frequency" in top[0].get_xlabel()
    assert cplt.axes[1, 0].get_xlabel() == "wavelength (ft)"
    # The 3 Hz mark sits at lambda = v / 3 Hz.
    marks = [ln.get_xdata()[0] for ln in cplt.axes[0, 0].get_lines()[1:]]
    assert marks == [pytest.approx(v / 3.0 / ft)]

    # Overlaying keeps one forcing-frequency axis.
    spatial_bode_plot(fr.vehicle_force_response(truck, 2 * v))
    assert len(cplt.axes[0, 0].child_axes) == 1
    plt.close("all")
    # By spatial frequency, through the result's own .plot().
    c2 = h.plot(xaxis="spatial_frequency")
    np.testing.assert_allclose(c2.lines[0, 0][0].get_xdata(), h.spatial_frequencies)
    res = fr.response_psd(truck, _iso_c, v)
    c3 = response_psd_plot(res, outputs="road_force")
    np.testing.assert_allclose(c3.lines[0, 0][0].get_ydata(), res.psd[0])
    with pytest.raises(ValueError, match="speed .* is required"):
        spatial_bode_plot(truck)
    plt.close("all")


def test_marks_close_together_keep_their_labels_apart():
    # The explorer's 3 Hz bridge and 3.2 Hz truck: their labels printed over each other.
    import matplotlib.pyplot as plt

    from vbictl.plotting import spatial_bode_plot

    plt.close("all")
    h = fr.vehicle_force_response(_truck(), 720 * inch)
    cplt = spatial_bode_plot(h, mark_frequencies=[3.0, 3.2], wavelength_unit="ft")
    cplt.figure.canvas.draw()
    renderer = cplt.figure.canvas.get_renderer()
    labels = [t for t in cplt.axes[0, 0].texts if t.get_text().endswith("Hz")]
    assert sorted(t.get_text() for t in labels) == ["3 Hz", "3.2 Hz"]
    a, b = (t.get_window_extent(renderer) for t in labels)
    assert not a.overlaps(b)


@pytest.mark.parametrize("hz", [False, True])
def test_result_plot_is_python_controls_with_the_wavelength_on_top(hz):
    import matplotlib.pyplot as plt

    plt.close("all")
    v = 20.0
    h = fr.vehicle_force_response(_truck(), v)
    # every FrequencyResponseData.plot / bode_plot keyword goes through
    cplt = h.plot(Hz=hz, dB=True, deg=False, omega_limits=(1.0, 100.0), mark_frequencies=3.0)
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (2, 1)
    top = cplt.axes[0, 0].child_axes
    assert len(top) == 1 and top[0].get_xlabel() == "wavelength at 20 m/s (m)"
    # the top axis maps the bottom one through lambda = v / f
    x = 2.0 if hz else 2 * np.pi * 2.0       # 2 Hz
    forward, inverse = top[0]._functions
    assert forward(x) == pytest.approx(v / 2.0) and inverse(v / 2.0) == pytest.approx(x)
    marks = [ln.get_xdata()[0] for ln in cplt.axes[1, 0].get_lines()[1:]]
    assert marks == [pytest.approx(3.0 if hz else 2 * np.pi * 3.0)]
    plt.close("all")
    assert h.plot(plot_phase=False).axes.shape == (1, 1)
    plt.close("all")
    assert isinstance(h.plot("nichols"), ct.ControlPlot)
    plt.close("all")
    with pytest.warns(UserWarning, match="imaginary"):  # python-control's, for an FRD
        sv = h.plot("svplot", Hz=hz)
    assert sv.axes[0, 0].child_axes[0].get_xlabel().startswith("wavelength")
    plt.close("all")
    with pytest.warns(UserWarning, match="encirclements"):  # python-control's, for an FRD
        assert h.plot(plot_type="nyquist").axes.shape == (1, 1)
    with pytest.raises(ValueError, match="plot_type must be one of"):
        h.plot("polar")
    with pytest.raises(ValueError, match="needs xaxis='frequency'"):
        h.plot("nichols", xaxis="wavelength")
    plt.close("all")

def test_every_public_parameter_is_documented():
    import inspect

    import vbictl.plotting._frequency as figs

    funcs = [getattr(fr, n) for n in fr.__all__ if inspect.isfunction(getattr(fr, n))]
    funcs += [getattr(figs, n) for n in figs.__all__]
    for func in funcs:
        doc = inspect.getdoc(func)
        assert ">>>" in doc, f"{func.__name__} has no example"
        section = doc.split("Parameters\n----------")[1].split("Returns\n-------")[0]
        # numpydoc entries start unindented: "name : type" or "a, b : type" or "a, b".
        documented = {part.strip() for line in section.splitlines()
                      if line and not line[0].isspace()
                      for part in line.split(" : ")[0].split(",")}
        for name, p in inspect.signature(func).parameters.items():
            shown = f"*{name}" if p.kind is p.VAR_POSITIONAL else (
                f"**{name}" if p.kind is p.VAR_KEYWORD else name)
            assert shown in documented, f"{func.__name__}: parameter {name!r} undocumented"
