"""The figure layer (:mod:`vbictl.plotting`): what is drawn equals the result's arrays in the
units asked, the labels say those units, ``ax=`` takes an earlier figure's ``cplt.axes``,
``lines`` is shaped like python-control's, and every figure takes ``title=``.

The models are small and the crossings short: the whole file runs in a few seconds.
"""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.lines import Line2D

import vbictl as vb
from vbictl import plotting
from vbictl.units import ft, inch, kip, kN, lbf, mm, mph

V = 20.0  # m/s = 44.74 mph


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def bridge():
    return vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)


@pytest.fixture(scope="module")
def car():
    return vb.SprungMass.from_frequency(5e3, 3.0, 0.1)


@pytest.fixture(scope="module")
def crossing(bridge, car):
    return vb.crossing_response(bridge, car, speed=V, bridge_start=5.0)


@pytest.fixture(scope="module")
def decoupled(bridge, car):
    return vb.decoupled_response(bridge, car, speed=V)


@pytest.fixture(scope="module")
def sequence(bridge, car):
    return vb.event_sequence(bridge, [car, car], speeds=V)


@pytest.fixture(scope="module")
def moving_load(bridge):
    t = np.linspace(0.0, 20.0 / V, 161)
    return vb.moving_load_response(bridge, t, np.full(t.size, 1e5), speed=V,
                                   output_points=[5.0, 10.0])


@pytest.fixture(scope="module")
def profile():
    return vb.Profile(0.002 * np.sin(np.arange(2000) / 20.0), dx=0.05, name="sine")


@pytest.fixture(scope="module")
def calibration():
    beam = vb.SimplySupportedBeam.from_frequency(12.0, 9.94, mass=2.5e4)
    truck = vb.SprungMass.from_frequency(3.5e3, 3.2, 0.2)
    ref = vb.crossing_response(vb.scale_bridge(beam, 1.12), truck, speed=18.0)
    fit = vb.calibrate(beam, truck, None, 18.0, ref, bounds={"stiffness_factor": (0.5, 2)},
                       scan_points=5)
    return fit, ref


def _xy(line):
    return line.get_xdata(), line.get_ydata()


# ------------------------------------------------------------------------------- D1: ax=
def _figures(bridge, car, crossing, decoupled, sequence, moving_load, profile, calibration):
    """name -> (draw(ax=None, **kw), number of axes)."""
    se_profile = vb.Profile(np.r_[np.zeros(150), 0.01, np.zeros(149)], dx=0.05)
    psd2 = vb.response_psd(car, lambda n: 1e-6 * (n / 0.1) ** -2, V,
                           outputs=["road_force", "acceleration"])
    daf = vb.daf_vs_speed(bridge, vb.MovingForce(1e5), None, [10.0, 20.0], wavelengths=[4.0])
    freqs = vb.frequencies_along_span(bridge, car, speed=V)
    fit, ref = calibration
    return {
        "profile_plot": (lambda **k: profile.plot(**k), 1),
        "iri_plot": (lambda **k: vb.iri(profile, segment_length=50.0).plot(**k), 1),
        "spectrum_plot": (lambda **k: vb.profile_psd(profile).plot(**k), 1),
        "straightedge_plot": (lambda **k: vb.check_straightedge(se_profile, 3.0,
                                                                0.003).plot(**k), 1),
        "grind_plot": (lambda **k: vb.grind(se_profile, 3.0, 0.003).plot(**k), 2),
        "daf_vs_speed_plot": (lambda **k: daf.plot(**k), 1),
        "response_psd_plot": (lambda **k: psd2.plot(**k), 2),
        "frequencies_along_span_plot": (
            lambda **k: plotting.frequencies_along_span_plot(freqs, **k), 2),
        "crossing_plot": (lambda **k: crossing.plot(**k), 3),
        "decoupled_plot": (lambda **k: decoupled.plot(**k), 2),
        "sequence_plot": (lambda **k: sequence.plot(**k), 1),
        "moving_load_plot": (lambda **k: moving_load.plot(**k), 1),
        "calibration_plot": (lambda **k: fit.plot(ref, **k), 2),
    }


FIGURES = ["profile_plot", "iri_plot", "spectrum_plot", "straightedge_plot", "grind_plot",
           "daf_vs_speed_plot", "response_psd_plot", "frequencies_along_span_plot",
           "crossing_plot", "decoupled_plot", "sequence_plot", "moving_load_plot",
           "calibration_plot"]


@pytest.fixture(scope="module")
def figures(bridge, car, crossing, decoupled, sequence, moving_load, profile, calibration):
    return _figures(bridge, car, crossing, decoupled, sequence, moving_load, profile,
                    calibration)


@pytest.mark.parametrize("name", FIGURES)
def test_ax_takes_an_earlier_figures_axes_a_list_or_one_axes(figures, name):
    draw, count = figures[name]
    first = draw()
    assert isinstance(first, ct.ControlPlot) and first.axes.shape == (count, 1)
    before = [len(a.lines) for a in first.axes.ravel()]
    again = draw(ax=first.axes)                        # the (count, 1) array itself
    assert again.figure is first.figure
    after = [len(a.lines) for a in first.axes.ravel()]
    assert all(b > a for a, b in zip(before, after)), (before, after)
    draw(ax=list(first.axes.ravel()))                  # a list
    if count == 1:
        draw(ax=first.axes[0, 0])                      # one Axes
    # every lines item is a list of Line2D, one per axes (python-control's shape)
    assert again.lines.shape == again.axes.shape
    for item in again.lines.ravel():
        assert isinstance(item, list) and all(isinstance(ln, Line2D) for ln in item)


@pytest.mark.parametrize("name", FIGURES)
def test_a_wrong_number_of_axes_is_a_value_error_naming_ax(figures, name):
    draw, count = figures[name]
    _, axes = plt.subplots(count + 1, 1, squeeze=False)
    with pytest.raises(ValueError, match=rf"^ax must hold {count} matplotlib Axes.*got "
                                         rf"{count + 1}"):
        draw(ax=axes)


def test_response_psd_plot_refuses_fewer_axes_than_outputs(car):
    # was IndexError: index 1 is out of bounds
    res = vb.response_psd(car, lambda n: 1e-6 * (n / 0.1) ** -2, V,
                          outputs=["road_force", "acceleration"])
    _, a = plt.subplots()
    with pytest.raises(ValueError, match="ax must hold 2 matplotlib Axes.*got 1"):
        res.plot(ax=a)
    with pytest.raises(TypeError, match="ax must hold matplotlib Axes, got str"):
        res.plot(ax=["a", "b"])


# ------------------------------------------------------------------ D2: units by name
def test_crossing_plot_in_us_units_by_name(crossing):
    cplt = crossing.plot(x_unit="ft", deflection_unit="in", force_unit="lbf",
                         acceleration_unit="in/s^2")
    axes = cplt.axes[:, 0]
    expected = [crossing.displacement / inch, crossing.contact_force / lbf,
                crossing.vehicle_acceleration / inch]
    for a, y in zip(axes, expected):
        x_drawn, y_drawn = _xy(a.lines[0])
        np.testing.assert_allclose(x_drawn, crossing.position / ft)
        np.testing.assert_allclose(y_drawn, y)
    assert [a.get_ylabel() for a in axes] == [
        "deflection (in)", "contact force (lbf)", "vehicle acceleration (in/s²)"]
    assert axes[2].get_xlabel() == "front-axle station (ft)"
    # the span, shaded in ft
    span = axes[0].patches[0].get_x(), axes[0].patches[0].get_width()
    np.testing.assert_allclose(span, (5.0 / ft, crossing.bridge.length / ft))
    # the title's speed in mph under a ft axis (20 m/s = 44.7 mph), m/s under m
    assert cplt.figure.get_suptitle().endswith(", 44.7 mph (span shaded)")
    assert crossing.plot().figure.get_suptitle().endswith(", 20 m/s (span shaded)")
    assert crossing.plot(x_unit="km").figure.get_suptitle().endswith(", 72 km/h (span shaded)")
    assert "72 km/h" in crossing.plot(speed_unit="km/h").figure.get_suptitle()


def test_crossing_plot_metric_names_and_g(crossing):
    cplt = crossing.plot(deflection_unit="mm", force_unit="kN", acceleration_unit="g")
    a = cplt.axes[:, 0]
    np.testing.assert_allclose(a[0].lines[0].get_ydata(), crossing.displacement / mm)
    np.testing.assert_allclose(a[1].lines[0].get_ydata(), crossing.contact_force / kN)
    np.testing.assert_allclose(a[2].lines[0].get_ydata(),
                               crossing.vehicle_acceleration / vb.units.g)
    assert [x.get_ylabel() for x in a] == ["deflection (mm)", "contact force (kN)",
                                           "vehicle acceleration (g)"]


def test_a_bare_unit_factor_needs_its_label(crossing):
    # was: the data in ft under "front-axle station (m)", in under "deflection (m)"
    with pytest.raises(ValueError, match=r"x_unit=0\.3048 is a bare factor: without x_label "
                                         r"the axis would still say m; give the unit's "
                                         r"name, x_unit='ft'"):
        crossing.plot(x_unit=ft)
    with pytest.raises(ValueError, match="deflection_unit=.*give the unit's name, "
                                         "deflection_unit='in'"):
        crossing.plot(deflection_unit=inch)
    with pytest.raises(ValueError, match="force_unit=.*force_unit='kip'"):
        crossing.plot(force_unit=kip)
    # a factor with its own label is the caller's word (the CLI demo's style); 1 is SI
    cplt = crossing.plot(x_unit=ft, x_label="station (ft)", deflection_unit=1.0)
    assert cplt.axes[2, 0].get_xlabel() == "station (ft)"
    assert cplt.axes[0, 0].get_ylabel() == "deflection (m)"
    np.testing.assert_allclose(cplt.axes[0, 0].lines[0].get_xdata(), crossing.position / ft)


def test_bad_units_name_the_argument(crossing):
    with pytest.raises(ValueError, match="x_unit: unknown unit 'furlong'"):
        crossing.plot(x_unit="furlong")
    with pytest.raises(ValueError, match="deflection_unit: '1lbf' is not a length"):
        crossing.plot(deflection_unit="lbf")
    # vbictl.units' own acceleration units, as every other quantity's
    with pytest.raises(ValueError, match=r"acceleration_unit: '1in/s' is not an acceleration; "
                                         r"acceleration units: m/s2, in/s2, ft/s2, g"):
        crossing.plot(acceleration_unit="in/s")
    with pytest.raises(TypeError, match="force_unit must be a unit name"):
        crossing.plot(force_unit=[1.0])


def test_overlay_keeps_the_units_of_the_axes(crossing):
    first = crossing.plot(x_unit="ft", deflection_unit="in", label="a")
    # the guide's overlay: the factor of the unit the axes show, no label: allowed
    crossing.plot(ax=first.axes, x_unit=ft, deflection_unit="in", label="b")
    assert first.axes[2, 0].get_xlabel() == "front-axle station (ft)"
    assert first.axes[0, 0].get_ylabel() == "deflection (in)"
    np.testing.assert_allclose(first.axes[0, 0].lines[1].get_xdata(), crossing.position / ft)
    # another unit on the same axes would mix units: refused, before anything is drawn
    with pytest.raises(ValueError, match="x_unit: ax shows front-axle station in ft, and "
                                         "x_unit='m' would draw it in m"):
        crossing.plot(ax=first.axes, deflection_unit="in")
    with pytest.raises(ValueError, match="deflection_unit: ax shows deflection in in"):
        crossing.plot(ax=first.axes, x_unit="ft", deflection_unit="mm")
    assert len(first.axes[0, 0].lines) == 2
    # cleared axes show no unit any more: any unit goes, and labels itself
    for a in first.axes.ravel():
        a.cla()
    crossing.plot(ax=first.axes)
    assert first.axes[2, 0].get_xlabel() == "front-axle station (m)"
    crossing.plot(ax=first.axes, label="again")
    with pytest.raises(ValueError, match="x_unit: ax shows front-axle station in m"):
        crossing.plot(ax=first.axes, x_unit="ft")


def test_decoupled_plot_in_units_by_name(decoupled):
    cplt = decoupled.plot(time_unit="ms", deflection_unit="in", force_unit="kip")
    top, bottom = cplt.axes[:, 0]
    t = decoupled.time / 1e-3
    forces = [decoupled.vehicle_only.contact_force, decoupled.coupled.contact_force]
    for line, f in zip(top.lines, forces):
        np.testing.assert_allclose(line.get_xdata(), t)
        np.testing.assert_allclose(line.get_ydata(), f / kip)
    members = [decoupled.decoupled, decoupled.coupled_force, decoupled.coupled]
    for line, r in zip(bottom.lines, members):
        np.testing.assert_allclose(line.get_ydata(), r.displacement / inch)
    assert top.get_ylabel() == "contact force (kip)"
    assert bottom.get_ylabel() == "deflection (in)"
    assert bottom.get_xlabel() == "time (ms)"
    with pytest.raises(ValueError, match="deflection_unit=0.0254 is a bare factor.*"
                                         "deflection_unit='in'"):
        decoupled.plot(deflection_unit=inch)
    with pytest.raises(ValueError, match="force_unit=.*force_unit='lbf'"):
        decoupled.plot(force_unit=lbf)
    ok = decoupled.plot(force_unit=lbf, force_label="N (lbf)")
    assert ok.axes[0, 0].get_ylabel() == "N (lbf)"


def test_sequence_plot_in_units_by_name(sequence):
    cplt = sequence.plot(time_unit="ms", deflection_unit="mm")
    a = cplt.axes[0, 0]
    for line, c, t0 in zip(a.lines, sequence.crossings, sequence.start_times):
        np.testing.assert_allclose(line.get_xdata(), (c.time + t0) / 1e-3)
        np.testing.assert_allclose(line.get_ydata(), c.displacement / mm)
    assert (a.get_xlabel(), a.get_ylabel()) == ("time (ms)", "deflection (mm)")
    with pytest.raises(ValueError, match="deflection_unit=0.001 is a bare factor.*"
                                         "deflection_unit='mm'"):
        sequence.plot(deflection_unit=mm)


def test_daf_vs_speed_wavelengths_follow_the_speed_unit(bridge):
    res = vb.daf_vs_speed(bridge, vb.MovingForce(1e5), None, [10.0, 20.0], wavelengths=[4.0])
    v = float(res.resonance_speeds[0][0])          # 4 Hz x 4 m = 16 m/s
    us = res.plot(speed_unit="mph")
    a = us.axes[0, 0]
    np.testing.assert_allclose(a.lines[0].get_xdata(), res.speeds / mph)
    np.testing.assert_allclose(a.lines[1].get_xdata()[0], v / mph)
    assert a.texts[0].get_text() == f"4 Hz × {4.0 / ft:.3g} ft"     # was "... 4 m" under mph
    assert res.plot().axes[0, 0].texts[0].get_text() == "4 Hz × 4 m"
    assert res.plot(speed_unit="mph", wavelength_unit="m").axes[0, 0].texts[0].get_text() \
        == "4 Hz × 4 m"
    with pytest.raises(ValueError, match="speed_unit: '1ft' is not a speed"):
        res.plot(speed_unit="ft")


# ----------------------------------------------------------- D5: one-station violations
def test_straightedge_shades_a_one_station_violation():
    z = np.zeros(600)
    z[300] = 0.5 * inch                          # a 1/2 in bump, 1 in sampling
    chk = vb.check_straightedge(vb.Profile(z, dx=1 * inch), 10 * ft, 0.125 * inch)
    runs = chk.violations
    assert len(runs) == 3 and (runs["start"] == runs["end"]).all()
    cplt = chk.plot(distance_unit="ft", deviation_unit="in")
    spans = cplt.axes[0, 0].patches
    assert len(spans) == len(runs)
    for span, row in zip(spans, runs.itertuples()):
        # was width 0: shaded over the station +- dx/2
        np.testing.assert_allclose(span.get_x(), (row.start - 0.5 * inch) / ft)
        np.testing.assert_allclose(span.get_width(), 1 * inch / ft)
    # the drawn deviation and tolerance equal the check's, in the units asked
    dev, upper, lower = cplt.lines[0, 0]
    np.testing.assert_allclose(dev.get_ydata(), chk.deviation / inch)
    np.testing.assert_allclose(dev.get_xdata(), chk.profile.distance / ft)
    assert upper.get_ydata().tolist() == [0.125, 0.125]
    assert lower.get_ydata().tolist() == [-0.125, -0.125]


# ------------------------------------------------------------------ D6: lines' shape
def test_spectrum_lines_are_one_list_per_axes():
    p = vb.iso8608_profile(300.0, 0.05, road_class="C", seed=3)
    psd = vb.profile_psd(p)
    cplt = psd.plot()
    assert cplt.lines.shape == (1, 1)
    (line,) = cplt.lines[0, 0]
    keep = psd.n > 0
    np.testing.assert_allclose(line.get_xdata(), psd.n[keep])
    np.testing.assert_allclose(line.get_ydata(), psd.psd[keep])
    fit = vb.fit_iso8608(p).plot()
    assert fit.lines.shape == (1, 1) and len(fit.lines[0, 0]) == 2


# ------------------------------------------------------------------ D7: title, label
def test_every_figure_takes_title(figures):
    for name, (draw, _) in figures.items():
        cplt = draw(title="my title")
        shown = [cplt.figure.get_suptitle()] + [a.get_title() for a in cplt.axes.ravel()]
        assert "my title" in shown, name


def test_spatial_plots_take_title(car):
    h = vb.vehicle_force_response(car, V)
    assert h.plot(title="T").figure.get_suptitle() == "T"
    assert plotting.spatial_bode_plot(h, title="U").figure.get_suptitle() == "U"


def test_events_plots_take_label_and_line_keywords(decoupled, sequence):
    cplt = decoupled.plot(label="smooth", linewidth=3.0)
    top = cplt.axes[0, 0]
    assert [ln.get_label() for ln in top.lines] == ["smooth: vehicle only",
                                                    "smooth: vehicle with bridge"]
    assert all(ln.get_linewidth() == 3.0 for ln in cplt.axes[1, 0].lines)
    # the figure's own styles stay unless overridden
    assert [ln.get_linestyle() for ln in cplt.axes[1, 0].lines] == ["-", "--", ":"]
    s = sequence.plot(label="pair", color="k")
    assert [ln.get_label() for ln in s.axes[0, 0].lines] == ["pair: event 0", "pair: event 1"]
    assert all(ln.get_color() == "k" for ln in s.axes[0, 0].lines)


def test_daf_response_psd_and_modes_plots_take_title(bridge, car):
    res = vb.daf_vs_speed(bridge, vb.MovingForce(1e5), None, [10.0, 20.0], wavelengths=[4.0])
    assert res.plot(title="T").axes[0, 0].get_title() == "T"       # was a Line2D error
    psd = vb.response_psd(car, lambda n: 1e-6 * (n / 0.1) ** -2, V)
    assert psd.plot(title="T").figure.get_suptitle() == "T"
    df = vb.frequencies_along_span(bridge, car, speed=V)
    assert plotting.frequencies_along_span_plot(df, title="T").axes[0, 0].get_title() == "T"


# ------------------------------------------------------------------ D8: new figures
def test_moving_load_plot_against_time_and_station(moving_load):
    r = moving_load
    cplt = r.plot(distance_unit="ft", deflection_unit="in")
    a = cplt.axes[0, 0]
    assert isinstance(cplt, ct.ControlPlot) and cplt.lines.shape == (1, 1)
    assert len(cplt.lines[0, 0]) == 2              # one line per output point
    for k, line in enumerate(cplt.lines[0, 0]):
        np.testing.assert_allclose(line.get_xdata(), r.time)
        np.testing.assert_allclose(line.get_ydata(), r.displacement[:, k] / inch)
        assert line.get_label() == f"s = {r.output_points[k] / ft:.4g} ft"
    assert (a.get_xlabel(), a.get_ylabel()) == ("time (s)", "deflection (in)")
    assert a.child_axes[0].get_xlabel() == "front-axle station (ft)"
    assert cplt.figure.get_suptitle() == "Moving loads on the bridge alone, 44.7 mph"
    by_station = r.plot(xaxis="station", points=1, deflection_unit="mm", label="100 kN")
    (line,) = by_station.lines[0, 0]
    np.testing.assert_allclose(line.get_xdata(), r.position)
    np.testing.assert_allclose(line.get_ydata(), r.displacement[:, 1] / mm)
    assert line.get_label() == "100 kN"
    assert by_station.axes[0, 0].get_xlabel() == "front-axle station (m)"
    assert by_station.figure.get_suptitle().endswith("20 m/s")
    with pytest.raises(ValueError, match="xaxis must be one of"):
        r.plot(xaxis="space")
    with pytest.raises(ValueError, match="point must be in"):
        r.plot(points=2)
    with pytest.raises(ValueError, match="distance_unit=0.3048 is a bare factor"):
        r.plot(distance_unit=ft)


def test_moving_load_plot_of_a_decoupled_result_overlays_the_sequence_axes(decoupled,
                                                                           sequence):
    s = sequence.plot(deflection_unit="in")
    decoupled.decoupled.plot(ax=s.axes, deflection_unit="in", secondary_axis=False,
                             label="bridge alone")
    assert len(s.axes[0, 0].lines) == 3
    with pytest.raises(ValueError, match="deflection_unit: ax shows deflection in in"):
        decoupled.decoupled.plot(ax=s.axes)


def test_calibration_plot_draws_the_fit_over_the_reference_and_the_scan(calibration):
    fit, ref = calibration
    cplt = fit.plot(ref, deflection_unit="mm", time_unit="ms")
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (2, 1)
    history, scan = cplt.axes[:, 0]
    fitted, reference = cplt.lines[0, 0]
    np.testing.assert_allclose(fitted.get_xdata(), fit.response.time / 1e-3)
    np.testing.assert_allclose(fitted.get_ydata(), fit.response.displacement / mm)
    np.testing.assert_allclose(reference.get_xdata(), ref.time / 1e-3)
    np.testing.assert_allclose(reference.get_ydata(), ref.displacement / mm)
    assert (history.get_xlabel(), history.get_ylabel()) == ("time (ms)", "deflection (mm)")
    curve, star = cplt.lines[1, 0]
    np.testing.assert_allclose(curve.get_xdata(), fit.scan["stiffness_factor"])
    np.testing.assert_allclose(curve.get_ydata(), fit.scan["misfit"])
    np.testing.assert_allclose(star.get_xydata(), [[fit.factors["stiffness_factor"],
                                                    fit.misfit]])
    assert scan.get_xscale() == "log" and scan.get_xlabel() == "stiffness_factor"
    assert "stiffness_factor = 1.12" in cplt.figure.get_suptitle()
    # a (time, displacement) pair, or no reference at all; no scan panel
    pair = fit.plot((ref.time, ref.displacement), scan=False)
    assert pair.axes.shape == (1, 1) and len(pair.lines[0, 0]) == 2
    # by default the reference calibrate fitted, which the result keeps
    kept = fit.plot().lines[0, 0]
    assert len(kept) == 2
    np.testing.assert_array_equal(kept[1].get_xydata(), np.c_[ref.time, ref.displacement])
    assert fit.references[0][1] is not None and len(fit.references) == len(fit.cases)
    with pytest.raises(ValueError, match="reference: 2 reference histories given for the "
                                         "result's 1 time-history case"):
        fit.plot([ref, ref])
    with pytest.raises(TypeError, match="reference must be a CrossingResponse"):
        fit.plot(1.05)


@pytest.mark.filterwarnings("ignore::vbictl.CalibrationWarning")
def test_calibration_plot_of_target_amplifications(bridge, car):
    fit = vb.calibrate(bridge, car, None, None, None, scan_points=3, cases=[
        {"speed": 15.0, "reference": 1.05}, {"speed": 20.0, "reference": 1.08}],
        bounds={"stiffness_factor": (0.5, 2.0)}, xtol=1e-4, min_sensitivity=0.0)
    cplt = fit.plot(deflection_unit="in")                   # speeds in mph
    daf, scan = cplt.axes[:, 0]
    target, fitted = cplt.lines[0, 0]
    np.testing.assert_allclose(target.get_xydata(), np.c_[[15.0 / mph, 20.0 / mph],
                                                          fit.cases["target"]])
    np.testing.assert_allclose(fitted.get_ydata(), fit.cases["daf"])
    assert (daf.get_xlabel(), daf.get_ylabel()) == ("speed (mph)", "DAF")


def test_new_figures_are_in_the_plotting_namespace():
    for name in ("moving_load_plot", "calibration_plot"):
        assert name in plotting.__all__ and callable(getattr(plotting, name))
