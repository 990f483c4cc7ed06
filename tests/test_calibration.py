"""Calibration of equivalent-beam factors (the notes' stiffness factors): recover known factors from
synthetic references made with the same model."""

import numpy as np
import pytest

import vbictl as vb
from vbictl.calibration import CalibrationWarning, calibrate, scale_bridge
from vbictl.units import inch

SPEED = 720 * inch  # the notes' 720 in/s


@pytest.fixture(scope="module")
def setup():
    # The notes' 40 ft span (587723 lb/in, 9.94 Hz, "mode" calibration) and test truck on a
    # rough 40 m profile; the bridge starts 5 m in.
    beam = vb.examples.notes_bridge_40ft()
    truck = vb.examples.notes_test_truck()
    road = vb.Profile(np.cumsum(np.random.default_rng(4).normal(0, 3e-4, 801)), 0.05)
    return beam, truck, road


@pytest.mark.parametrize("factor", [1.12, 4.07])
def test_recovers_a_stiffness_factor_from_a_time_history(setup, factor):
    # The notes' factors. Tolerance 1e-3 (issue); measured relative error ~1e-15: with
    # hold="frequency" the frequency, hence the default time step and grid, match the
    # reference's exactly.
    beam, truck, road = setup
    ref = vb.crossing_response(scale_bridge(beam, factor), truck, road, SPEED, bridge_start=5.0)
    fit = calibrate(beam, truck, road, SPEED, ref, bridge_start=5.0)
    assert fit.factors["stiffness_factor"] == pytest.approx(factor, abs=1e-3)
    assert fit.misfit < 1e-6
    assert fit.bridge.EI == pytest.approx(factor * beam.EI, rel=1e-3)
    assert fit.bridge.frequencies[0] == pytest.approx(beam.frequencies[0], rel=1e-12)
    assert len(fit.scan) == 9 and fit.success


def test_recovers_from_the_notes_midspan_window_and_from_an_amplification(setup):
    # Near midspan only (front axle within +-3 % of the span around midspan) as in the notes,
    # then a target DAF (beam reference, the notes' window). A DAF alone is not monotone in the
    # factor, so the bounds bracket one branch; measured errors below 1e-9.
    beam, truck, road = setup
    L = beam.length
    ref = vb.crossing_response(scale_bridge(beam, 1.04), truck, road, SPEED, bridge_start=5.0)
    near = calibrate(beam, truck, road, SPEED, ref, bridge_start=5.0,
                     window=(0.47 * L, 0.53 * L), bounds={"stiffness_factor": (0.5, 2.0)})
    assert near.factors["stiffness_factor"] == pytest.approx(1.04, abs=1e-3)
    target = ref.daf("beam", "notes")
    # with hold="frequency" the factor scales peak and static deflection alike: the DAF moves
    # only through the vehicle-to-bridge mass ratio, and the fit says it is poorly identified
    with pytest.warns(CalibrationWarning, match="stiffness_factor is poorly identified"):
        amp = calibrate(beam, truck, road, SPEED, target, static="beam", window="notes",
                        bridge_start=5.0, bounds={"stiffness_factor": (0.9, 1.2)})
    assert amp.factors["stiffness_factor"] == pytest.approx(1.04, abs=1e-3)
    assert amp.response.daf("beam", "notes") == pytest.approx(target, rel=1e-9)
    assert amp.sensitivity["stiffness_factor"] < 0.01


def test_recovers_stiffness_and_mass_together(setup):
    # hold="mass": stiffness and mass are independent; the reference (1.3, 0.8) has a higher
    # frequency, so its grid differs from the search's and the misfit interpolates: measured
    # errors 3e-6 and 1.6e-5, tolerance 1e-3.
    beam, truck, road = setup
    ref = vb.crossing_response(scale_bridge(beam, 1.3, 0.8, hold="mass"), truck, road, SPEED,
                               bridge_start=5.0)
    fit = calibrate(beam, truck, road, SPEED, (ref.time, ref.displacement),
                    ("stiffness_factor", "mass_factor"), hold="mass", bridge_start=5.0,
                    scan_points=5, bounds={"stiffness_factor": (0.5, 2), "mass_factor": (0.5, 2)})
    assert fit.factors["stiffness_factor"] == pytest.approx(1.3, abs=1e-3)
    assert fit.factors["mass_factor"] == pytest.approx(0.8, abs=1e-3)
    assert len(fit.scan) == 25


def test_continuous_beam_calibration_at_the_second_span(setup):
    # An equivalent two-span beam fitted to the second span's midspan history (point=1).
    _, truck, _ = setup
    beam = vb.ContinuousBeam.from_midspan_stiffness([12.0, 15.0], 6.0, 1e8, n_modes=2,
                                                    elements_per_span=8)
    ref = vb.crossing_response(scale_bridge(beam, 1.5), truck, None, SPEED)
    fit = calibrate(beam, truck, None, SPEED, ref, point=1,
                    bounds={"stiffness_factor": (0.5, 3.0)})
    assert fit.factors["stiffness_factor"] == pytest.approx(1.5, abs=1e-3)
    assert isinstance(fit.bridge, vb.ContinuousBeam)


def test_scale_bridge_keeps_shapes_and_damping():
    ss = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=1e5, damping_ratio=0.02,
                                               n_modes=2)
    cb = vb.ContinuousBeam([10.0, 10.0], 1e9, 2e3, n_modes=2, damping_ratio=[0.01, 0.03])
    lb = vb.LumpedBridge(1e5, 4e7, 20.0, damping_ratio=0.05)
    for b in (ss, cb, lb):
        s = scale_bridge(b, 2.0, hold="mass")
        assert np.allclose(s.frequencies, np.sqrt(2.0) * b.frequencies, rtol=1e-12)
        assert np.allclose(s.damping_ratio, b.damping_ratio)
        assert np.allclose(scale_bridge(b, 2.0).frequencies, b.frequencies, rtol=1e-12)
        assert np.allclose(scale_bridge(b, 1.0, 4.0).frequencies, b.frequencies / 2, rtol=1e-12)
        x = np.linspace(0, b.length, 9)
        assert np.allclose(s.mode_shapes(x), b.mode_shapes(x), atol=1e-12)
    with pytest.raises(TypeError, match="bridge must be a SimplySupportedBeam, ContinuousBeam"):
        scale_bridge(object(), 2.0)


@pytest.mark.parametrize("kwargs, exc, match", [
    ({"parameters": ("damping",)}, ValueError, "parameters must be one of 'stiffness_factor'"),
    ({"parameters": ()}, ValueError, "parameters must name distinct factors"),
    ({"bounds": {"mass_factor": (0.5, 2)}}, ValueError, "'mass_factor' is not a fitted"),
    ({"bounds": {"stiffness_factor": (2.0, 1.0)}}, ValueError, "must have low < high"),
    ({"bounds": {"stiffness_factor": (0.0, 1.0)}}, ValueError, r"\[0\] must be > 0"),
    ({"bounds": {"stiffness_factor": 2.0}}, ValueError, r"must be \(low, high\)"),
    ({"hold": "both"}, ValueError, "hold must be one of 'frequency', 'mass'"),
    ({"scan_points": 1}, ValueError, "scan_points must be an integer >= 2"),
    ({"reference": "daf"}, TypeError, "reference must be a CrossingResponse"),
    ({"reference": -1.0}, ValueError, r"reference \(target DAF\) must be > 0"),
    ({"reference": ([0.0, 1.0], [0.0, 0.0])}, ValueError, "zero everywhere"),
    ({"reference": ([0.0, 1.0, 0.5], [1.0, 2.0, 3.0])}, ValueError, "strictly increasing"),
    ({"reference": ([5.0, 6.0], [1.0, 2.0])}, ValueError, "do not overlap"),
    ({"cases": [{"reference": 1.1}]}, ValueError, "either reference or cases"),
    ({"reference": None, "cases": []}, ValueError, "at least one reference"),
    ({"reference": None, "cases": [{"ref": 1.1}]}, ValueError, r"cases\[0\]: unknown key"),
    ({"reference": None, "cases": [1.1]}, TypeError, r"cases\[0\] must be a dict"),
    ({"reference": None, "cases": [{"speed": 20.0}]}, ValueError, "needs a 'reference'"),
    ({"reference": None, "cases": [{"reference": 1.1}] * 2, "test": 0.2}, ValueError,
     "holds out 0"),
    ({"test": 0.5}, ValueError, "at least one reference to fit and one to test"),
    ({"test": []}, ValueError, "test must hold at least one reference"),
    ({"min_sensitivity": -1.0}, ValueError, "min_sensitivity must be >= 0"),
    ({"fixed_static": "yes"}, TypeError, "fixed_static must be True or False"),
])
def test_bad_input(kwargs, exc, match):
    beam = vb.SimplySupportedBeam.from_frequency(12.0, 9.94, mass=2.5e4)
    args = {"reference": 1.1} | kwargs
    with pytest.raises(exc, match=match):
        calibrate(beam, vb.MovingForce(1e4), None, 20.0, **args)


def _history_cases(beam, factor, speeds_and_roads, truck):
    truth = scale_bridge(beam, factor)
    return [{"speed": v, "profile": road, "reference": vb.crossing_response(
        truth, truck, road, v, bridge_start=5.0)} for v, road in speeds_and_roads]


def test_joint_fit_with_a_test_set(setup):
    # Two profiles and two speeds fitted at once, a third held out: the known factor 1.3 is
    # recovered to 1e-3 (as the single fits) and the held-out reference is met as well
    # (synthetic, same model: measured misfits ~1e-9, asserted < 1e-6).
    beam, truck, road = setup
    other = vb.Profile(np.cumsum(np.random.default_rng(9).normal(0, 3e-4, 801)), 0.05)
    cases = _history_cases(beam, 1.3, [(SPEED, road), (0.8 * SPEED, other),
                                       (1.1 * SPEED, other)], truck)
    fit = calibrate(beam, truck, cases=cases[:2], test=cases[2:], bridge_start=5.0,
                    bounds={"stiffness_factor": (0.5, 2.0)})
    assert fit.factors["stiffness_factor"] == pytest.approx(1.3, abs=1e-3)
    assert fit.misfit < 1e-6 and fit.test_misfit < 1e-6
    assert fit.cases["set"].tolist() == ["train", "train", "test"]
    assert fit.cases["kind"].tolist() == ["history"] * 3
    assert len(fit.responses) == 3 and fit.responses[2].speed == pytest.approx(1.1 * SPEED)
    assert fit.warnings == [] and fit.on_bound == {"stiffness_factor": None}
    # a fraction of the cases held out, drawn with the seed: reproducible
    a = calibrate(beam, truck, cases=cases, test=1 / 3, seed=4, bridge_start=5.0,
                  bounds={"stiffness_factor": (0.5, 2.0)})
    b = calibrate(beam, truck, cases=cases, test=1 / 3, seed=4, bridge_start=5.0,
                  bounds={"stiffness_factor": (0.5, 2.0)})
    assert (a.cases["set"] == "test").sum() == 1
    assert a.cases.index.tolist() == b.cases.index.tolist()
    assert a.factors == b.factors


def test_joint_fit_weighs_each_reference_equally(setup):
    # The joint misfit is the RMS of the references' misfits, whatever their lengths.
    beam, truck, road = setup
    cases = _history_cases(beam, 1.2, [(SPEED, road), (0.5 * SPEED, road)], truck)
    fit = calibrate(beam, truck, cases=cases, bridge_start=5.0, scan_points=3,
                    bounds={"stiffness_factor": (0.5, 2.0)})
    per_case = fit.cases["misfit"].to_numpy()
    assert fit.misfit == pytest.approx(np.sqrt(np.mean(per_case**2)), rel=1e-12)


def test_a_factor_on_its_bound_warns(setup):
    # The reference needs factor 3, the range stops at 2: the fit ends on the bound, and
    # says so (before, success=True and no word).
    beam, truck, road = setup
    ref = vb.crossing_response(scale_bridge(beam, 3.0), truck, road, SPEED, bridge_start=5.0)
    with pytest.warns(CalibrationWarning, match=r"stiffness_factor = 2 sits on its upper bound"):
        fit = calibrate(beam, truck, road, SPEED, ref, bridge_start=5.0,
                        bounds={"stiffness_factor": (0.5, 2.0)})
    assert fit.on_bound == {"stiffness_factor": "upper"}
    assert fit.factors["stiffness_factor"] == pytest.approx(2.0, rel=1e-6)
    assert len(fit.warnings) == 1


def test_a_reference_beyond_the_crossing_warns(setup):
    # An FE history that runs on after the exit (free vibration) is compared over the
    # crossing only: the rest had been left out without a word. Here the tail is wrong on
    # purpose (0.05 m): the fit is still exact over the crossing, and says what it left out.
    beam, truck, road = setup
    ref = vb.crossing_response(scale_bridge(beam, 1.12), truck, road, SPEED, bridge_start=5.0)
    T = ref.time[-1]
    t = np.linspace(0.0, 4 * T, 2001)  # 3/4 of the samples after the exit
    w = np.where(t <= T, np.interp(t, ref.time, np.asarray(ref.displacement)), 0.05)
    with pytest.warns(CalibrationWarning, match=r"reference 0: 1500 of 2001 samples \(75 %\) "
                      r"lie outside the simulated crossing .* until="):
        fit = calibrate(beam, truck, road, SPEED, (t, w), bridge_start=5.0)
    assert fit.factors["stiffness_factor"] == pytest.approx(1.12, abs=1e-3)


@pytest.mark.filterwarnings("ignore::vbictl.simulate.LiftOffWarning")  # on the class C road
def test_the_140ft_amplification_case(shared_data):
    # The notes' 140 ft FE bridge as a line model ("mode" calibration of K_mid = 222278 lb/in,
    # f1 = 2.08 Hz, fe-models.md) with vehicle 3 on the validation profile from 320 ft, fitted
    # to DAF 1.761 within (0.5, 2): the DAF spans only 1.48-1.71 over the range (hold=
    # "frequency" moves peak and static deflection together), so the fit ends on the upper
    # bound, 2.9 % off, and both warnings say why. With the denominator fixed at the start
    # beam's static deflection the target is met inside the range.
    from vbictl.units import ft, lbf, slinch

    road = vb.datasets.load_profile("iso8608-validation/ISO_C10-300e-06_w-2_1.csv")
    beam = vb.SimplySupportedBeam.from_midspan_stiffness(140 * ft, 2.08, 222278 * lbf / inch,
                                                         "mode")
    truck = vb.SprungMass(200 * slinch, 49846 * lbf / inch, 631.48 * lbf / inch)
    opts = {"static": "beam", "bridge_start": 320 * ft, "bounds": {"stiffness_factor": (0.5, 2)}}
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(beam, truck, road, SPEED, 1.761, **opts)
    text = " ".join(str(w.message) for w in caught)
    assert "sits on its upper bound 2" in text and "poorly identified" in text
    assert "fixed_static=True" in text
    assert fit.factors["stiffness_factor"] == pytest.approx(2.0, rel=1e-6)
    assert fit.misfit == pytest.approx(0.029, abs=0.003)   # |1.710 - 1.761| / 1.761
    assert fit.sensitivity["stiffness_factor"] < 0.2       # measured 0.092
    fixed = calibrate(beam, truck, road, SPEED, 1.761, fixed_static=True, **opts)
    assert fixed.warnings == [] and fixed.misfit < 1e-6
    assert 0.5 < fixed.factors["stiffness_factor"] < 2.0
    assert fixed.sensitivity["stiffness_factor"] > 0.5     # measured 0.88: peak ~ 1 / factor
    assert fixed.factors["stiffness_factor"] == pytest.approx(0.8905, abs=1e-3)  # measured
