"""Frequency tools on the coupled system: the frozen-position system
against uncoupled models and an independent 2-DOF eigenproblem, and the figures of the
speed maps of the DAF (whose numbers are tested with the studies)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

import vbictl as vb
from vbictl import frequency as fr
from vbictl.units import ft, inch, lbf, slinch


def _notes_models(bridge_damping=0.0, n_modes=1):
    # The notes' 140 ft, 3 Hz, 2000 slinch bridge and 200 slinch, 3.2 Hz, 20 % truck.
    L = 140 * ft
    bridge = vb.SimplySupportedBeam(L, 34.5908e12 * lbf * inch**2, 2000 * slinch / L,
                                    damping_ratio=bridge_damping, n_modes=n_modes)
    truck = vb.SprungMass.from_damping_ratio(200 * slinch, 80852 * lbf / inch, 0.2)
    return bridge, truck


def _sorted_poles(p):
    # By imaginary part first: complex pairs are distinct there, while the real parts of
    # two computations may differ in the last digits and swap a real-first order.
    return p[np.lexsort((p.real, np.round(p.imag, 6)))]


@pytest.mark.parametrize("convective", [True, False])
@pytest.mark.parametrize("end", ["entry", "exit"])
def test_frozen_at_span_ends_is_uncoupled(end, convective):
    bridge, truck = _notes_models(bridge_damping=0.02, n_modes=2)
    s = 0.0 if end == "entry" else bridge.length
    sys = fr.frozen_system(bridge, truck, s, speed=720 * inch, bridge_start=30.0,
                           convective=convective)
    uncoupled = np.concatenate([bridge.poles(), truck.poles()])
    np.testing.assert_allclose(_sorted_poles(sys.poles()), _sorted_poles(uncoupled),
                               rtol=1e-7)


def _two_dof_poles(bridge, vehicle):
    """Sprung mass on the first beam mode at midspan (phi = 1, phi' = 0), written out:
    M q'' + Cb q' + Kb q = f,  m z'' = -f,  f = k (z - q) + c (z' - q')."""
    M, Kb, Cb = bridge.modal_mass[0], bridge.modal_stiffness[0], bridge.modal_damping[0]
    m, k, c = vehicle.mass, vehicle.stiffness, vehicle.damping
    mass = np.diag([M, m])
    stiff = np.array([[Kb + k, -k], [-k, k]])
    damp = np.array([[Cb + c, -c], [-c, c]])
    # Quadratic eigenproblem as a 4x4 generalised one: [[0, I], [-K, -C]] x = s [[I, 0], [0, M]] x
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-stiff, -damp]])
    B = np.block([[np.eye(2), np.zeros((2, 2))], [np.zeros((2, 2)), mass]])
    return scipy.linalg.eigvals(A, B)


@pytest.mark.parametrize("convective", [True, False])
def test_frozen_at_midspan_matches_two_dof_eigenvalues(convective):
    bridge, truck = _notes_models(bridge_damping=0.02)
    sys = fr.frozen_system(bridge, truck, bridge.length / 2, speed=720 * inch,
                           convective=convective)
    expected = _two_dof_poles(bridge, truck)
    np.testing.assert_allclose(_sorted_poles(sys.poles()), _sorted_poles(expected), rtol=1e-7)
    # Names are the interconnected system's.
    assert sys.input_labels == ["r", "r_dot"]
    assert sys.output_labels == ["deflection", "contact_force", "vehicle_acceleration"]
    assert sys.state_labels == ["bridge_eta[0]", "bridge_eta_dot[0]", "vehicle_z",
                                "vehicle_z_dot"]


def test_convective_term_is_exactly_v_phi_prime():
    bridge, truck = _notes_models()
    v, s = 720 * inch, 0.25 * bridge.length
    moving = fr.frozen_system(bridge, truck, s, speed=v)
    parked = fr.frozen_system(bridge, truck, s, convective=False)
    # zc_dot gains v phi'(s) q: through the damper into the vehicle's acceleration (c/m)
    # and, through the road force f, into the bridge's modal force phi(s) (-c) v phi'(s) q.
    m, c, M = truck.mass, truck.damping, bridge.modal_mass[0]
    phi, dphi = bridge.mode_shapes(s)[0], bridge.mode_slopes(s)[0]
    dA = np.zeros((4, 4))
    dA[3, 0] = c / m * v * dphi
    dA[1, 0] = -phi * c * v * dphi / M
    np.testing.assert_allclose(moving.A - parked.A, dA, atol=1e-8 * np.abs(moving.A).max())
    assert not np.allclose(moving.poles(), parked.poles())
    # Parked does not depend on the speed used to build it.
    other = fr.frozen_system(bridge, truck, s, speed=3 * v, convective=False)
    np.testing.assert_allclose(other.A, parked.A, rtol=1e-9, atol=1e-9)


def test_frequencies_along_span_table():
    bridge, truck = _notes_models(bridge_damping=0.02)
    pos = np.array([0.0, bridge.length / 2, bridge.length])
    df = fr.frequencies_along_span(bridge, truck, pos, speed=720 * inch)
    assert df.index.name == "position (m)"
    assert list(df.columns) == ["frequency[0] (Hz)", "damping_ratio[0]",
                                "frequency[1] (Hz)", "damping_ratio[1]"]
    ends = sorted([bridge.frequencies[0], truck.frequencies[0]])
    np.testing.assert_allclose(df.iloc[0, [0, 2]], ends, rtol=1e-7)
    np.testing.assert_allclose(df.iloc[2, [0, 2]], ends, rtol=1e-7)
    two = _two_dof_poles(bridge, truck)
    two = two[two.imag > 0]
    np.testing.assert_allclose(df.iloc[1, [0, 2]], np.sort(np.abs(two)) / (2 * np.pi), rtol=1e-7)
    np.testing.assert_allclose(df.loc[0.0, "damping_ratio[0]"], 0.02, rtol=1e-6)


def test_frequencies_along_span_columns_follow_one_mode():
    # A nearly critically damped car (3 Hz, zeta 0.97) on a 4 Hz bridge: off the span
    # (s = 0, L) the two are uncoupled, so the poles are each model's own; near midspan
    # the coupling makes the car's pair overdamped. Ranked per position, the bridge's
    # pair had moved into column 0 there and column 1 was NaN; followed by continuity,
    # column 1 is the bridge throughout and column 0 the car, NaN where overdamped.
    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4, damping_ratio=0.02)
    car = vb.SprungMass.from_frequency(2e4, 3.0, 0.97)
    pos = np.linspace(0.0, 25.0, 11)
    df = fr.frequencies_along_span(bridge, car, pos, convective=False)
    assert list(df.columns) == ["frequency[0] (Hz)", "damping_ratio[0]",
                                "frequency[1] (Hz)", "damping_ratio[1]"]
    for s in (0.0, 25.0):
        np.testing.assert_allclose(df.loc[s].to_numpy(), [3.0, 0.97, 4.0, 0.02], rtol=1e-9)
    assert df["frequency[1] (Hz)"].notna().all()
    assert df["frequency[0] (Hz)"].isna().tolist() == [False, False] + [True] * 7 + [False] * 2
    # midspan: the bridge's pair is the one oscillatory pole pair of the frozen system
    mid = vb.frozen_system(bridge, car, 12.5, convective=False).poles()
    mid = mid[mid.imag > 0]
    assert mid.size == 1
    np.testing.assert_allclose(df.loc[12.5, "frequency[1] (Hz)"], abs(mid[0]) / (2 * np.pi),
                               rtol=1e-12)


def test_frequencies_along_span_critically_damped_vehicle_is_not_a_pair():
    # The notes' benchmark truck has zeta = 1.0: a double real pole, which eig splits by
    # rounding into a pair just off the real axis. It was reported as a 0.29 Hz "pair"
    # at s = L, pushing the bridge into column 1 there; it is real, so the table has the
    # bridge alone, at its own first frequency wherever the truck is off the span.
    bridge, truck = vb.examples.notes_bridge_200ft(), vb.examples.notes_benchmark_truck()
    assert truck.damping_ratio == 1.0
    df = fr.frequencies_along_span(bridge, truck, np.linspace(0.0, bridge.length, 9),
                                   convective=False)
    assert list(df.columns) == ["frequency[0] (Hz)", "damping_ratio[0]"]
    np.testing.assert_allclose(df["frequency[0] (Hz)"].iloc[[0, -1]], bridge.frequencies[0],
                               rtol=1e-9)


def test_frozen_system_bad_input():
    bridge, truck = _notes_models()
    with pytest.raises(ValueError, match="speed .* is required"):
        fr.frozen_system(bridge, truck, 1.0)
    with pytest.raises(ValueError, match="speed must be > 0"):
        fr.frozen_system(bridge, truck, 1.0, speed=-2.0)
    with pytest.raises(TypeError, match="position must be a real number"):
        fr.frozen_system(bridge, truck, "mid", speed=2.0)
    with pytest.raises(TypeError, match="convective must be True or False"):
        fr.frozen_system(bridge, truck, 1.0, speed=2.0, convective="yes")


def test_vbi_figures():
    import matplotlib.pyplot as plt

    from vbictl.plotting import frequencies_along_span_plot

    bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    res = vb.daf_vs_speed(bridge, vb.MovingForce(1e5), None, [10.0, 15.0, 20.0],
                          wavelengths=[3.0, 10.0])
    cplt = res.plot(speed_unit="km/h")
    np.testing.assert_allclose(cplt.lines[0, 0][0].get_xdata(), res.speeds / vb.units.kmh)
    # 4 Hz x 3 m = 12 m/s is inside the sweep and marked; 4 Hz x 10 m = 40 m/s is not.
    marked = [ln.get_xdata()[0] for ln in cplt.axes[0, 0].get_lines()[1:]]
    assert marked == [pytest.approx(12.0 / vb.units.kmh)]
    df = fr.frequencies_along_span(bridge, vb.SprungMass.from_frequency(2e4, 5.0, 0.1),
                                   speed=20.0)
    c2 = frequencies_along_span_plot(df)
    assert c2.axes.shape == (2, 1) and len(c2.lines[0, 0]) == 2
    plt.close("all")


def test_bode_psd_explorer_notebook_runs_headless(tmp_path):
    jupytext = pytest.importorskip("jupytext")
    nbclient = pytest.importorskip("nbclient")
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "notebooks" / "bode_psd_explorer.py"
    nb = jupytext.read(path)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                   for o in c.get("outputs", []) if o.get("output_type") == "stream")
    assert "critical wavelength v/f_b = 6.11 m (20.0 ft)" in text
    assert "deflection response peaks at 7.31 m" in text
