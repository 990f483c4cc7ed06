"""ModalBridge: bridges from finite-element modes.

Ring 1 of DESIGN.md 4 for the new bridge: a ModalBridge made of another bridge's own modes
is that bridge (to the interpolation error, or to rounding where the interpolation is
exact); its tables round-trip; several paths share the modes. The OpenSees cross-checks
(line beams, and a grillage integrated by OpenSees itself) skip when OpenSeesPy cannot be
imported.
"""

from __future__ import annotations

import copy
import dataclasses
import pickle

import control as ct
import numpy as np
import pytest

import vbictl as vb
from vbictl import ModalBridge


def _from(bridge, stations, *, slopes=True, points=None, **kw):
    """A ModalBridge of ``bridge``'s own modes sampled at ``stations``."""
    pts = bridge.output_points if points is None else np.asarray(points)
    kw.setdefault("damping_ratio", 0.0 if "rayleigh" in kw else bridge.damping_ratio)
    return ModalBridge(bridge.frequencies, stations, bridge.mode_shapes(stations),
                       slopes=bridge.mode_slopes(stations) if slopes else None,
                       modal_mass=bridge.modal_mass,
                       response_points={f"x={p:g}": bridge.mode_shapes(p) for p in pts},
                       response_stations={f"x={p:g}": float(p) for p in pts}, **kw)


def _profile(seed=1, n=401, dx=0.25, sigma=1e-3, start=0.0):
    rng = np.random.default_rng(seed)
    return vb.Profile(np.cumsum(rng.normal(0, sigma, n)), dx, start=start)


TRUCK = vb.SprungMass.from_frequency(2e4, 3.0, 0.1)


# --------------------------------------------------------------------------- ring 1
def test_simply_supported_beam_from_its_own_modes():
    # Hermite cubics through sampled sine modes err by (j pi h / L)^4 / 384 of the peak
    # (Hall & Meyer 1976 for the cubic Hermite error bound h^4 max|f''''| / 384): with 201
    # stations on 30 m and modes 1-2, ~2.6e-11 -- the crossings agree to 1e-9 of their peaks.
    beam = vb.SimplySupportedBeam(30.0, 2e10, 8e3, damping_ratio=0.02, n_modes=2)
    s = np.linspace(0.0, 30.0, 201)
    modal = _from(beam, s)
    kw = {"speed": 20.0, "bridge_start": 10.0, "dt": 2e-3}
    a = vb.crossing_response(beam, TRUCK, _profile(), **kw)
    b = vb.crossing_response(modal, TRUCK, _profile(), **kw)
    assert np.array_equal(a.time, b.time)
    assert np.max(np.abs(b.displacement - a.displacement)) < 1e-9 * a.max_displacement
    assert np.max(np.abs(b.contact_force - a.contact_force)) < 1e-9 * a.max_contact_force
    assert b.daf() == pytest.approx(a.daf(), rel=1e-9)
    # the modal static reference of a named point with its station is the beam's own
    assert b.static_displacement() == pytest.approx(a.static_displacement(), rel=1e-9)
    # and without slopes (the cubic spline's): 4th order too, here 1e-7 of the peak
    c = vb.crossing_response(_from(beam, s, slopes=False), TRUCK, _profile(), **kw)
    assert np.max(np.abs(c.displacement - a.displacement)) < 1e-7 * a.max_displacement


def test_continuous_beam_from_its_nodes_is_exact():
    # ContinuousBeam's shapes are the Hermite interpolation of its nodal values and
    # rotations; sampled at its nodes a ModalBridge interpolates them exactly, so the
    # crossings agree to rounding (measured ~1e-15; tolerance 1e-12 of the peak).
    cb = vb.ContinuousBeam([12.0, 15.0], 3e9, 5e3, n_modes=3, elements_per_span=12,
                           rayleigh=(0.02, 3.0, 20.0))
    modal = _from(cb, cb._x, rayleigh=(0.02, 3.0, 20.0))
    assert np.allclose(modal.damping_ratio, cb.damping_ratio, rtol=1e-14)
    # the same mass-normalised shapes (each normalises its peak: cb between nodes, modal at
    # its stations, so the scalings differ)
    s = np.linspace(-1, cb.length + 1, 777)
    unit = np.sqrt(cb.modal_mass / modal.modal_mass)
    assert np.allclose(modal.mode_shapes(s) * unit, cb.mode_shapes(s), rtol=0, atol=1e-13)
    assert np.allclose(modal.mode_slopes(s) * unit, cb.mode_slopes(s), rtol=0, atol=1e-12)
    group = vb.VehicleGroup([TRUCK, vb.SprungMass.from_frequency(1e4, 2.5, 0.15)], [0.0, 6.0])
    kw = {"speed": 18.0, "bridge_start": 8.0}
    a = vb.crossing_response(cb, group, _profile(2, 241, 0.25, start=-7.0), **kw)
    b = vb.crossing_response(modal, group, _profile(2, 241, 0.25, start=-7.0), **kw)
    assert np.array_equal(a.time, b.time)
    peak = np.max(np.abs(a.displacement))
    assert np.max(np.abs(b.displacement - a.displacement)) < 1e-12 * peak
    assert np.allclose(b.daf(point="all"), a.daf(point="all"), rtol=1e-12)
    # the FE static reference: ContinuousBeam's exact solution at the nodes, spline between
    static = {f"x={p:g}": cb.influence(cb._x, p, "beam")[None] for p in cb.output_points}
    exact = _from(cb, cb._x, static_influence=static)
    road = _profile(2, 241, 0.25, start=-7.0)
    d_beam = vb.crossing_response(exact, group, road, **kw).daf("beam", point="all")
    assert np.allclose(d_beam, a.daf("beam", point="all"), rtol=1e-6)


def _deck():
    """Two paths of a made-up deck sharing two modes; path 1 sees the second mode reversed
    (a torsional mode seen off the axis)."""
    beam = vb.SimplySupportedBeam(12.0, 1e9, 4e3, n_modes=2)
    s = np.linspace(0.0, 12.0, 25)
    phi = beam.mode_shapes(s)
    return ModalBridge(beam.frequencies, s, np.stack([phi, phi * [1.0, -0.6]]),
                       modal_mass=beam.modal_mass, damping_ratio=0.02,
                       paths=["lane 1", "lane 2"],
                       response_points={"g1": [1.0, 0.3], "g2": [0.9, -0.4]})


def test_python_control_reference_path_on_a_modal_bridge():
    # python-control's input_output_response on vbictl.interconnect (DOP853, rtol 1e-10)
    # against the RK4 engine at its default step; tolerances as test_bridges.py's (1e-5 of
    # the peak deflection, 1e-6 of the contact force).
    lane2 = _deck().on_path("lane 2")
    fast = vb.crossing_response(lane2, TRUCK, speed=30.0, bridge_start=1.0)
    ref = vb.crossing_response(lane2, TRUCK, speed=30.0, bridge_start=1.0, method="reference")
    peak = np.max(np.abs(ref.displacement))
    assert np.max(np.abs(fast.displacement - ref.displacement)) < 1e-5 * peak
    assert np.max(np.abs(fast.contact_force - ref.contact_force)) < 1e-6 * ref.max_contact_force
    assert fast.output_points.tolist() == ref.output_points.tolist() == ["g1", "g2"]


def test_paths_views_batches_and_output_points():
    deck = _deck()
    lane2 = deck.on_path("lane 2")
    assert lane2.path == 1 and lane2.path_name == "lane 2" and deck.on_path(0) is deck
    assert np.allclose(lane2.mode_shapes(3.0), deck.mode_shapes(3.0) * [1.0, -0.6])
    # the batch on each path: its members are the single crossings (same grid: same speed)
    other = vb.SprungMass.from_frequency(1e4, 2.0, 0.2)
    for bridge in (deck, lane2):
        res = vb.batch_crossings(bridge, [TRUCK, other], speeds=25.0, bridge_start=2.0,
                                 output_points=["g2"])
        one = vb.crossing_response(bridge, other, speed=25.0, bridge_start=2.0,
                                   output_points=["g2"])
        assert res["daf"][1] == pytest.approx(one.daf(), rel=1e-12)
        assert res["min_deflection"][1] == pytest.approx(one.displacement.min(), rel=1e-12)
    with pytest.raises(ValueError, match="differs in type, length or mode shapes"):
        vb.batch_crossings([deck, lane2], TRUCK, speeds=[20.0, 20.0])
    # a response point and a path station in the same call are refused
    with pytest.raises(TypeError, match="not a mix"):
        vb.crossing_response(deck, TRUCK, speed=20.0, output_points=["g1", 3.0])
    with pytest.raises(ValueError, match="'girder 9' is not a response point"):
        vb.crossing_response(deck, TRUCK, speed=20.0, output_points=["girder 9"])
    # stations of the path still work as output points
    mid = vb.crossing_response(deck, TRUCK, speed=20.0, output_points=[6.0])
    assert mid.output_points.tolist() == [6.0]
    assert mid.daf() > 1.0


def two_lane_deck():
    """A 20 m deck of two modes, the same half sine along both lanes: bending at 4 Hz (the
    lanes in phase) and torsion at 6 Hz (in opposition); a girder under each lane."""
    L = 20.0
    s = np.linspace(0.0, L, 41)
    sine, dsine = np.sin(np.pi * s / L), np.pi / L * np.cos(np.pi * s / L)
    lanes = np.stack([np.stack([sine, sine], -1), np.stack([sine, -sine], -1)])
    slopes = np.stack([np.stack([dsine, dsine], -1), np.stack([dsine, -dsine], -1)])
    return ModalBridge([4.0, 6.0], s, lanes, slopes=slopes, modal_mass=[5e5, 3e5],
                       damping_ratio=0.02, paths=["lane 1", "lane 2"],
                       response_points={"g1 mid": [1.0, 1.0], "g2 mid": [1.0, -1.0]})


def test_vehicles_on_two_lanes_at_once_superpose():
    # Moving forces do not interact: two on two lanes at once (on_paths) are the sum of
    # each alone on its lane, to rounding (measured 1e-15 of the peak; 1e-12 allowed).
    deck = two_lane_deck()
    F1, F2 = vb.MovingForce(1e5), vb.MovingForce(6e4)
    both = deck.on_paths(["lane 1", "lane 2"])
    assert both.axle_paths == (0, 1) and both.on_path("lane 2").axle_paths is None
    kw = dict(bridge_start=2.0, dt=2e-3)
    r = vb.crossing_response(both, vb.VehicleGroup([F1, F2], offsets=[0.0, 3.0]), None,
                             20.0, **kw)
    a = vb.crossing_response(deck.on_path("lane 1"), vb.VehicleGroup([F1], offsets=[0.0]),
                             None, 20.0, duration=r.time[-1], **kw)
    b = vb.crossing_response(deck.on_path("lane 2"), vb.VehicleGroup([F2], offsets=[3.0]),
                             None, 20.0, duration=r.time[-1], **kw)
    assert r.time.size == a.time.size == b.time.size
    peak = np.max(np.abs(r.displacement))
    assert np.max(np.abs(r.displacement - a.displacement - b.displacement)) <= 1e-12 * peak
    # the force on lane 2 deflects the girder under it more than the far one (torsion)
    assert np.max(np.abs(b.displacement[:, 1])) > 1.5 * np.max(np.abs(b.displacement[:, 0]))


def test_two_lanes_batch_equals_single_crossings_and_refusals():
    deck = two_lane_deck()
    both = deck.on_paths(["lane 1", "lane 2"])
    trucks = vb.VehicleGroup([vb.SprungMass.from_frequency(8e3, 3.0, 0.1),
                              vb.SprungMass.from_frequency(5e3, 2.0, 0.1)], offsets=[0.0, 2.0])
    speeds = [15.0, 20.0]
    # one time step per speed on the shared grid: the batch's position step is h = v dt
    res = [vb.batch_crossings(both, trucks, None, [v], bridge_start=1.0, dt=1e-3)
           for v in speeds]
    for k, v in enumerate(speeds):
        one = vb.crossing_response(both, trucks, None, v, bridge_start=1.0, dt=1e-3)
        np.testing.assert_allclose(res[k]["max_displacement"][0],
                                   np.max(np.abs(one.displacement), axis=0), rtol=1e-9)
    # a station says no path, the FE static influence is per path, columns are per axle
    with pytest.raises(ValueError, match="named response points"):
        vb.crossing_response(both, trucks, None, 20.0, output_points=[10.0])
    with pytest.raises(ValueError, match="static='beam' of a bridge with one path per axle"):
        both.influence([5.0, 5.0], "g1 mid", static="beam")
    with pytest.raises(ValueError, match=r"one column per axle, shape \(\.\.\., 2\)"):
        both.mode_shapes(np.linspace(0.0, 20.0, 5))
    with pytest.raises(ValueError, match="path must be"):
        deck.on_paths(["lane 1", "lane 3"])
    with pytest.raises(ValueError, match="axle_paths must be a sequence"):
        deck.on_paths("lane 1")


@pytest.mark.slow
def test_two_lanes_against_the_python_control_reference():
    # Two sprung masses 2 m apart on two lanes, coupled through the deck: the fast engine
    # at its default step against the python-control path (16 s: hence slow); measured
    # 1.9e-6 of the peak, 1e-5 allowed as for one path (test_python_control_reference_...).
    both = two_lane_deck().on_paths(["lane 1", "lane 2"])
    trucks = vb.VehicleGroup([vb.SprungMass.from_frequency(8e3, 3.0, 0.1),
                              vb.SprungMass.from_frequency(5e3, 2.0, 0.1)], offsets=[0.0, 2.0])
    fast = vb.crossing_response(both, trucks, None, 20.0, bridge_start=1.0)
    ref = vb.crossing_response(both, trucks, None, 20.0, bridge_start=1.0, method="reference")
    peak = np.max(np.abs(ref.displacement))
    assert np.max(np.abs(fast.displacement - ref.displacement)) <= 1e-5 * peak
    # the contact force jumps where the first truck leaves the span (the slope term):
    # there the engine gives the right limit and the reference may give the left one
    err = np.minimum(np.abs(fast.contact_force - ref.contact_force),
                     np.abs(fast.contact_force_left - ref.contact_force))
    assert np.max(err) < 1e-6 * ref.max_contact_force


def test_normalisation_convention_and_invariance():
    # Shapes come in any scaling with their modal masses: scaling a mode by c and its mass
    # by c^2 is the same bridge. vbictl rescales to peak 1 (first clear value positive).
    beam = vb.SimplySupportedBeam(20.0, 2e9, 4e3, n_modes=2)
    s = np.linspace(0.0, 20.0, 41)
    base = _from(beam, s)
    c = np.array([-3.0, 0.02])
    other = ModalBridge(beam.frequencies, s, beam.mode_shapes(s) * c,
                        slopes=beam.mode_slopes(s) * c, modal_mass=beam.modal_mass * c**2,
                        response_points={"x=10": beam.mode_shapes(10.0) * c})
    assert np.allclose(other.modal_mass, base.modal_mass, rtol=1e-12)
    assert np.allclose(other.shapes, base.shapes, rtol=0, atol=1e-15)
    assert np.allclose(other.mode_scale * c, 1.0)
    # mass-normalised (modal_mass=None): M_j = 1 for the given shapes
    unit = beam.mode_shapes(s) / np.sqrt(beam.modal_mass)
    mn = ModalBridge(beam.frequencies, s, unit)
    assert np.allclose(mn.modal_mass, beam.modal_mass, rtol=1e-12)
    assert np.max(np.abs(mn.shapes)) == 1.0 and mn.shapes[0, 1, 0] > 0
    r1 = vb.crossing_response(base, TRUCK, speed=20.0)
    r2 = vb.crossing_response(other, TRUCK, speed=20.0)
    assert np.allclose(r1.displacement, r2.displacement, rtol=1e-12, atol=0)


def test_statespace_copy_pickle_replace():
    s = np.linspace(0.0, 10.0, 11)
    b = ModalBridge([3.0, 8.0], s, np.stack([np.sin(np.pi * s / 10), np.sin(2 * np.pi * s / 10)],
                                            axis=1), modal_mass=[1e4, 1e4],
                    response_points={"mid": [1.0, 0.0], "quarter": [0.7, 1.0]}, name="deck")
    assert isinstance(b, ct.StateSpace)
    assert b.output_labels[-2:] == ["deflection[0]", "deflection[1]"]
    assert np.allclose(np.sort(np.abs(ct.poles(b).imag))[::2], 2 * np.pi * np.array([3.0, 8.0]))
    for other in (copy.deepcopy(b), pickle.loads(pickle.dumps(b)), b.replace()):
        assert isinstance(other, ModalBridge)
        assert np.array_equal(other.shapes, b.shapes)
        assert other.response_points.keys() == b.response_points.keys()
        assert np.allclose(other.frequencies, b.frequencies, rtol=1e-14)
    with pytest.raises(AttributeError, match="read-only"):
        b.shapes = b.shapes
    with pytest.raises(TypeError):
        b.response_points["mid"] = [0.0, 0.0]


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_tables_round_trip(tmp_path, suffix):
    beam = vb.SimplySupportedBeam(20.0, 2e9, 4e3, n_modes=3, damping_ratio=[0.01, 0.02, 0.03])
    s = np.linspace(0.0, 20.0, 21)
    phi = beam.mode_shapes(s)
    deck = ModalBridge(beam.frequencies, s, np.stack([phi, 0.8 * phi]),
                       modal_mass=beam.modal_mass, damping_ratio=beam.damping_ratio,
                       paths=["lane 1", "lane 2"], path="lane 2",
                       response_points={"g1": [1.0, 0.1, -0.3], "g2": [0.5, 0.0, 0.2]},
                       response_stations={"g1": 10.0},
                       static_influence={"g2": np.stack([1e-7 * phi[:, 0], 2e-7 * phi[:, 0]])})
    again = ModalBridge.from_table(deck.to_table(tmp_path / f"deck{suffix}"), path="lane 2")
    for key in ("stations", "shapes", "slopes", "modal_mass", "damping_ratio", "frequencies"):
        assert np.array_equal(getattr(again, key), getattr(deck, key)), key
    assert again.paths == deck.paths and again.path == 1
    assert dict(again.response_stations) == {"g1": 10.0}
    assert np.array_equal(again.static_influence["g2"], deck.static_influence["g2"])
    assert again.influence(7.3, "g2", "beam") == deck.influence(7.3, "g2", "beam")
    r1 = vb.crossing_response(deck, TRUCK, speed=20.0)
    r2 = vb.crossing_response(again, TRUCK, speed=20.0)
    assert np.array_equal(r1.displacement, r2.displacement)


def test_a_minimal_hand_written_table(tmp_path):
    # any FE program's export: kind, station and mode columns; mass-normalised shapes
    f = tmp_path / "fe-export.csv"
    f.write_text("# exported by hand\nkind,station_m,mode_1,mode_2\nfrequency_hz,,4,9\n"
                 + "".join(f"shape,{x},{np.sin(np.pi * x / 20) / 100},"
                           f"{np.sin(2 * np.pi * x / 20) / 100}\n" for x in range(0, 21, 2))
                 + "response,,mid,0.01,0\n".replace(",,mid,", ",,"))
    with pytest.raises(ValueError, match=r"line 15: a response row needs its point's name"):
        ModalBridge.from_table(f)
    f.write_text(f.read_text().replace("response,,0.01,0\n", ""))
    b = ModalBridge.from_table(f)
    assert b.n_modes == 2 and b.length == 20.0 and b.paths == ("path 0",)
    # mode 1 peaks at a station (x = 10): (1/100)^-2; mode 2 at x = 5 between stations
    assert b.modal_mass[0] == pytest.approx(1e4)
    assert b.modal_mass[1] == pytest.approx(1e4 / np.sin(0.4 * np.pi) ** 2)


_TABLE = ("kind,path,point,station_m,static_m_per_N,mode_1\nfrequency_hz,,,,,3.0\n"
          "modal_mass_kg,,,,,1e4\nshape,,,0.0,,0.0\nshape,,,10.0,,1.0\nshape,,,20.0,,0.0\n")
_SLOPED = ("kind,station_m,mode_1\nfrequency_hz,,3\nshape,0,0\nshape,10,1\nshape,20,0\n"
           "slope,0,0.157\nslope,10,0\nslope,20,-0.157\n")


@pytest.mark.parametrize("text, match", [
    ("kind,mode_1\n", "missing column 'station_m'"),
    ("kind,station_m\n", "no mode_1"),
    ("kind,station_m,mode_1\nshape,0,0\nshape,1,1\n", "no frequency_hz row"),
    ("kind,station_m,mode_1\nfrequency_hz,,2\nshape,0,0\nshape,1,x\n",
     "line 4: mode_1 must be a number, got 'x'"),
    ("kind,station_m,mode_1\nfrequency_hz,,2\nshape,0,0\nshape,0,1\n",
     "line 4: shape rows of path 'path 0' must have increasing stations"),
    ("kind,station_m,mode_1\nfrequency_hz,,2\nmode,0,0\n", "line 3: kind must be one of"),
    ("kind,path,station_m,mode_1\nfrequency_hz,,,2\nshape,a,0,0\nshape,a,1,1\nshape,b,0,0\n"
     "shape,b,2,1\n", "line 5: shape rows of path 'b' have other stations"),
    ("kind,station_m,mode_1\nfrequency_hz,,-2\nshape,0,0\nshape,1,1\n", "frequencies"),
    # both modes had read the last 'mode_1' column (frequencies [9, 9] for 4 and 9 Hz)
    ("kind,station_m,mode_1,mode_1\nfrequency_hz,,4,9\nshape,0,0,0\nshape,1,1,2\n",
     r"line 1: column 'mode_1' appears twice \(columns 3 and 4\)"),
    # static rows of a path with no shape rows had been dropped
    ("kind,path,point,station_m,static_m_per_N,mode_1\nfrequency_hz,,,,,4\n"
     "shape,a,,0,,0\nshape,a,,1,,1\nresponse,,mid,1,,1\nstatic,a,mid,0,0,\n"
     "static,a,mid,1,1e-6,\nstatic,b,mid,0,0,\nstatic,b,mid,1,1e-6,\n",
     r"line 8: static rows of 'mid' on path 'b', which has no shape rows; the paths are "
     r"\['a'\]"),
    # Before an audit (helper 31, its items 2 and 6) each of these loaded, a
    # value silently lost, or failed without its line or blaming the wrong rows.
    # a 9 Hz mode past the header's one mode column: had loaded as 1 mode (f = [3.0])
    (_TABLE.replace("frequency_hz,,,,,3.0", "frequency_hz,,,,,3.0,9.0"),
     r"line 2: 1 value\(s\) past the header's 6 columns \(9.0\); the mode columns are "
     r"\['mode_1'\]"),
    # an extra 0.37 on a shape row: had been ignored
    (_TABLE.replace("shape,,,10.0,,1.0", "shape,,,10.0,,1.0,0.37"),
     r"line 5: 1 value\(s\) past the header's 6 columns \(0.37\)"),
    # mode_1, mode_3: had loaded as two modes, the second called mode_2 in every message
    ("kind,station_m,mode_1,mode_3\nfrequency_hz,,3,9\nshape,0,0,0\nshape,1,1,1\n",
     r"line 1: the mode columns must be mode_1 \.\.\. mode_2 in that order, got "
     r"\['mode_1', 'mode_3'\]"),
    # a column nothing reads: had been ignored
    ("kind,station_m,y_m,mode_1\nfrequency_hz,,,3\nshape,0,1.2,0\nshape,1,1.2,1\n",
     r"line 1: unknown column\(s\) \['y_m'\]; a modal table has the columns kind, path, "
     r"point, station_m, static_m_per_N, mode_1 \.\.\. mode_n"),
    # a static value on a shape row: had been ignored
    (_TABLE.replace("shape,,,10.0,,1.0", "shape,,,10.0,2e-6,1.0"),
     r"line 5: a shape row has static_m_per_N '2e-6', which it does not use"),
    # the station-0 row missing: "stations must start at 0 ..., got np.float64(10.0) m", no line
    (_TABLE.replace("shape,,,0.0,,0.0\n", ""),
     r"line 4: the first shape row of path 'path 0' is at station 10.0 m; stations must "
     r"start at 0"),
    # an interior shape row missing: "slope rows of path 'path 0' have other stations than
    # path 'path 0'" -- the path compared with itself, and the slope rows blamed
    (_SLOPED.replace("shape,10,1\n", ""),
     r"line 5: slope rows of path 'path 0' have other stations than its shape rows: its "
     r"shape rows have none at station 10.0 m \(the slope row at line 6\)"),
    (_SLOPED.replace("slope,10,0\n", ""),
     r"line 6: slope rows of path 'path 0' have other stations than its shape rows: no "
     r"slope row at station 10.0 m \(its shape row at line 4\)"),
    # a static row of an unknown point: had been reported as a station mismatch
    (_TABLE + "static,,girder 9,0.0,0.0,\n",
     r"line 7: static rows of point 'girder 9', which has no response row; the response "
     r"points are none"),
    (_TABLE + "response,,mid,10.0,,1.0\nstatic,,girder 9,0.0,0.0,\n",
     r"line 8: static rows of point 'girder 9', which has no response row; the response "
     r"points are \['mid'\]"),
    # another path's stations: which ones, with their lines (had said only "other stations")
    ("kind,path,station_m,mode_1\nfrequency_hz,,,2\nshape,a,0,0\nshape,a,1,1\nshape,b,0,0\n"
     "shape,b,2,1\n", r"line 5: shape rows of path 'b' have other stations than path 'a''s "
     r"shape rows: path 'a''s shape rows have none at station 2.0 m \(the shape row at line "
     r"6\); no shape row at station 1.0 m \(path 'a''s shape row at line 4\)"),
])
def test_table_errors_name_the_file_and_line(tmp_path, text, match):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ValueError, match=match) as err:
        ModalBridge.from_table(f)
    assert "bad.csv" in str(err.value)


def test_table_empty_cells_past_the_header_are_fine(tmp_path):
    # a spreadsheet's trailing commas (header included) drop no value: accepted (they had
    # made the header's empty names a "column '' appears twice" error)
    f = tmp_path / "commas.csv"
    f.write_text(_TABLE.replace("\n", ",,\n"))
    assert ModalBridge.from_table(f).stations.tolist() == [0.0, 10.0, 20.0]


@pytest.mark.parametrize("kw, exc, match", [
    ({"stations": [1.0, 2.0]}, ValueError, "stations must start at 0"),
    ({"stations": [0.0, 2.0, 2.0]}, ValueError, "strictly increasing"),
    ({"shapes": np.zeros((2, 2))}, ValueError, "shapes must have shape"),
    ({"frequencies": [3.0, 0.0]}, ValueError, r"frequencies\[1\] \(Hz\) must be > 0"),
    ({"modal_mass": [1.0]}, ValueError, "one value per mode"),
    ({"response_points": {"a": [1.0]}}, ValueError, "one value per mode"),
    ({"response_stations": {"b": 1.0}}, ValueError, "'b' is not a response point"),
    ({"static_influence": {"a": np.zeros((2, 3))}, "response_points": {"a": [1, 0]}},
     ValueError, "static_influence"),
    ({"path": 2}, ValueError, "path must be a path index, 0 to 0"),
    ({"path": "lane"}, ValueError, "path must be one of"),
    ({"paths": ["a", "b"]}, ValueError, "paths must name each of the 1"),
    ({"rayleigh": (0.02, 1.0)}, ValueError, r"rayleigh must be \(zeta, f_a, f_b\)"),
])
def test_bad_arguments_say_what_is_accepted(kw, exc, match):
    args = {"frequencies": [3.0, 7.0], "stations": [0.0, 1.0, 2.0],
            "shapes": np.array([[0, 0], [1.0, 0.5], [0, 0]])}
    args.update(kw)
    with pytest.raises(exc, match=match):
        ModalBridge(**args)


def test_static_beam_reference_needs_an_fe_influence():
    b = ModalBridge([3.0], [0.0, 5.0, 10.0], [[0.0], [1.0], [0.0]], modal_mass=[2e4],
                    response_points={"m": [1]})
    r = vb.crossing_response(b, TRUCK, speed=20.0)
    assert r.daf("model") > 0
    with pytest.raises(ValueError, match="has no static_influence"):
        r.daf("beam")
    with pytest.raises(ValueError, match="a path station has only static='model'"):
        b.influence(5.0, 5.0, "beam")


# --------------------------------------------------------------------------- OpenSees
def _opensees():
    """OpenSeesPy, or a skip saying why and how to get it."""
    try:
        import openseespy.opensees as ops
    except Exception as exc:  # ImportError, or the OSError of a missing BLAS/LAPACK
        pytest.skip(f"OpenSeesPy cannot be imported ({exc}): pip install 'vbictl[fe]' (on "
                    "Debian also apt-get install libblas3 liblapack3)")
    return ops


def _line_beam(ops, spans, EI, mbar, ne, consistent, length_unit=1.0, force_unit=1.0):
    """A 2-D elasticBeamColumn beam (I = 1, axial motion restrained: no axial modes) in the
    given model units; returns its node tags and the span midspans' nodes."""
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    x = np.concatenate([[0.0], *[sum(spans[:k]) + a * np.arange(1, ne + 1) / ne
                                 for k, a in enumerate(spans)]])
    supports = {1 + k * ne for k in range(len(spans) + 1)}
    for i, xi in enumerate(x):
        ops.node(i + 1, xi / length_unit, 0.0)
        ops.fix(i + 1, 1, int(i + 1 in supports), 0)
    ops.geomTransf("Linear", 1)
    E = EI / (force_unit * length_unit**2)  # with I = 1 in model units
    m = mbar * length_unit**2 / force_unit  # mass unit force s^2 / length, per length
    for i in range(x.size - 1):
        ops.element("elasticBeamColumn", i + 1, i + 1, i + 2, 1.0, E, 1.0, 1, "-mass", m,
                    *(["-cMass"] if consistent else []))
    return (list(range(1, x.size + 1)),
            {f"span {k + 1} midspan": 1 + k * ne + ne // 2 for k in range(len(spans))})


@pytest.mark.parametrize("spans", [[30.0], [30.0, 30.0]], ids=["1 span", "2 spans"])
def test_opensees_line_beam_against_continuous_beam(spans):
    # elasticBeamColumn with consistent mass is ContinuousBeam's Hermite element: on the same
    # mesh they are one FE model (frequencies to the eigensolver's 1e-9). Against the
    # converged 64-element ContinuousBeam, 16 elements per span err by the FE
    # discretisation, measured (modes 1-4, 1 and 2 spans): frequencies <= 1.1e-6 j^4
    # relative for both masses (lumped: massless rotations), crossings <= 1.0e-5 of the
    # peak; tolerances 2e-6 j^4 and 2e-5, and halving the elements cuts both >= 10x
    # (4th order: 16x).
    ops = _opensees()
    EI, mbar = 2e10, 8e3
    same = vb.ContinuousBeam(spans, EI, mbar, n_modes=4, elements_per_span=16)
    fine = vb.ContinuousBeam(spans, EI, mbar, n_modes=4, elements_per_span=64)
    j4 = np.arange(1, 5) ** 4
    kw = {"speed": 20.0, "bridge_start": 5.0, "dt": 5e-4}
    ref = vb.crossing_response(fine, TRUCK, **kw)
    peak = np.max(np.abs(ref.displacement))
    for consistent in (True, False):
        errs = []
        for ne in (16, 32):
            b = ModalBridge.from_opensees(*_line_beam(ops, spans, EI, mbar, ne, consistent),
                                          n_modes=4)
            # OpenSees' eigenvectors are mass-normalised; the check M = phi^T K phi / lambda
            assert np.allclose(b.modal_mass / b.mode_scale**2, 1.0, rtol=1e-9)
            f_err = np.abs(b.frequencies / fine.frequencies - 1)
            r = vb.crossing_response(b, TRUCK, **kw)
            w_err = np.max(np.abs(r.displacement - ref.displacement)) / peak
            errs.append((f_err, w_err))
            if ne == 16:
                assert np.all(f_err < 2e-6 * j4) and w_err < 2e-5
                if consistent:
                    assert np.allclose(b.frequencies, same.frequencies, rtol=1e-9)
        assert np.all(errs[0][0] > 10 * errs[1][0]) and errs[0][1] > 10 * errs[1][1]
    assert ops.getNodeTags()  # the user's model is still there


def test_opensees_units_solvers_and_errors():
    # The same beam in kip-inch units, and solved by LAPACK instead of ARPACK: one bridge.
    ops = _opensees()
    from vbictl.units import inch, kip

    si = ModalBridge.from_opensees(*_line_beam(ops, [20.0], 2e10, 8e3, 16, True), n_modes=3)
    us = ModalBridge.from_opensees(*_line_beam(ops, [20.0], 2e10, 8e3, 16, True, inch, kip),
                                   n_modes=3, length_unit=inch, force_unit=kip)
    lap = ModalBridge.from_opensees(*_line_beam(ops, [20.0], 2e10, 8e3, 16, True), n_modes=3,
                                    solver="-fullGenLapack")
    for other in (us, lap):
        assert np.allclose(other.frequencies, si.frequencies, rtol=1e-9)
        assert np.allclose(other.modal_mass, si.modal_mass, rtol=1e-8)
        assert np.allclose(other.shapes, si.shapes, rtol=0, atol=1e-9)
        assert np.allclose(other.slopes, si.slopes, rtol=0, atol=1e-9 / 20)
        assert np.allclose(other.static_influence["span 1 midspan"],
                           si.static_influence["span 1 midspan"], rtol=1e-8)
    # the static influence by reciprocity is the beam's exact one at the nodes
    cb = vb.ContinuousBeam([20.0], 2e10, 8e3, n_modes=3, elements_per_span=16)
    assert np.allclose(si.static_influence["span 1 midspan"][0], cb.influence(si.stations, 10.0,
                                                                              "beam"), rtol=1e-8)
    nodes, mids = _line_beam(ops, [20.0], 2e10, 8e3, 16, True)
    with pytest.raises(ValueError, match="node 999 is not in the OpenSees model"):
        ModalBridge.from_opensees(nodes + [999], mids)
    with pytest.raises(ValueError, match="vertical='z' is not an axis of this 2-D model"):
        ModalBridge.from_opensees(nodes, mids, vertical="z")
    ops.timeSeries("Constant", 1)
    ops.pattern("Plain", 1, 1)
    with pytest.raises(ValueError, match="remove the model's load patterns"):
        ModalBridge.from_opensees(nodes, mids)
    assert ModalBridge.from_opensees(nodes, mids, n_modes=2, static=False).static_influence == {}


# --------------------------------------------------------------------------- grillage
def _coarse_grillage(ops):
    """The notes' 100 ft deck (vbictl.examples) as a coarse grillage, 8 elements a span."""
    from vbictl import _grillage, examples

    deck = examples._deck_100ft(1, elements_per_span=8)
    return deck, _grillage.build(deck)


def _elements_built(monkeypatch, ops, deck):
    """``_grillage.build(deck)``, and the arguments of every ``ops.element`` it made."""
    from vbictl import _grillage

    calls, real = [], ops.element
    monkeypatch.setattr(ops, "element", lambda *a: (calls.append(a), real(*a))[1])
    grid = _grillage.build(deck)
    monkeypatch.setattr(ops, "element", real)
    return grid, calls


def test_transverse_factor_scales_the_diaphragms_as_documented(monkeypatch):
    # The audit (an audit, item 3) found tau also scaling the diaphragms' bending,
    # which GirderDeck's docstring then denied. The examples' decks were calibrated with it
    # (f1 and K_mid tested above), so the docstring now says it: on the 100 ft deck at the
    # calibrated tau = 2.381142 the midspan diaphragm member (girder 1's line to the next)
    # gets Iy = tau (I_slab + I_d) = 5.263e-2 m^4, not tau I_slab + I_d = 2.412e-2.
    ops = _opensees()
    from vbictl import _grillage, examples

    base = examples._notes_deck(100, 1, 20, calibrated=False)
    I_d, J_d, _ = base.diaphragm()
    assert "*and the diaphragms' bending*" in _grillage.GirderDeck.__doc__
    for tau in (1.0, 2.381142):
        deck = base.factored(transverse_factor=tau)
        grid, calls = _elements_built(monkeypatch, ops, deck)
        k = grid.station(deck.span_lengths[0] / 2)
        i = grid.line(deck.girder_lines[0])
        n1, n2 = int(grid.node[i, k]), int(grid.node[i + 1, k])
        A, E, G, J, Iy, Iz = next(c for c in calls if c[2:4] == (n1, n2))[4:10]
        strip = np.diff(grid.x)[0]
        n = deck.E_deck / deck.E_girder
        I_slab = n * strip * deck.slab_thickness**3 / 12
        J_slab = 2 * I_slab  # b t^3 / 6
        assert Iy == Iz == pytest.approx(tau * (I_slab + I_d), rel=1e-12)
        assert J == pytest.approx(tau * (J_slab + J_d), rel=1e-12)
    assert Iy == pytest.approx(5.263010e-2, rel=1e-6)


def test_a_deck_without_diaphragms_builds(monkeypatch):
    # GirderDeck's defaults, diaphragm_width = diaphragm_depth = 0 (no diaphragms), had
    # raised ZeroDivisionError in diaphragm() (its torsion constant divides by d), so
    # build() failed (an audit, item 5). Now no diaphragm adds nothing: every
    # transverse member is its slab strip, massless, the same model as a zero section.
    ops = _opensees()
    from vbictl import _grillage

    deck = _grillage.GirderDeck(
        span_lengths=(30.0,), girder_lines=(0.0, 2.5), edges=(-1.0, 3.5), girder_area=0.5,
        girder_inertia=0.2, girder_centroid=0.6, girder_depth=1.2, girder_torsion=0.01,
        slab_thickness=0.2, barrier_width=0.5, barrier_height=1.0, E_girder=3e10,
        E_deck=3e10, elements_per_span=10)
    assert deck.diaphragm() == (0.0, 0.0, 0.0)
    grid, calls = _elements_built(monkeypatch, ops, deck)
    f1 = _grillage.first_frequency(grid)
    transverse = [c for c in calls if c[10] == 2]  # geomTransf 2: the transverse members
    assert len(transverse) == grid.x.size * (grid.y.size - 1)
    assert all(c[-1] == 0.0 for c in transverse)  # "-mass" 0: no diaphragm mass anywhere
    same = _grillage.first_frequency(_grillage.build(
        dataclasses.replace(deck, diaphragm_section=(0.0, 0.0, 0.0))))
    assert f1 == pytest.approx(same, rel=1e-12)
    with pytest.raises(ValueError, match="diaphragm_width and diaphragm_depth must be >= 0"):
        dataclasses.replace(deck, diaphragm_width=-0.2, diaphragm_depth=1.0).diaphragm()


def _moving_force_by_newmark(ops, grid, line, force, speed, dt, at):
    """OpenSees' own transient analysis of a downward ``force`` crossing grid line
    ``line`` at ``speed`` from its first node: Newmark's average acceleration (gamma 1/2,
    beta 1/4), undamped, from rest. The moving load enters as the beam elements'
    consistent nodal loads (cubic Hermite: forces and moments at the two nodes of the
    element it is on) through one Path time series per node and DOF, sampled at the
    steps. Returns the times and the upward deflections of nodes ``at``."""
    x = grid.x
    t = np.arange(0.0, x[-1] / speed + dt / 2, dt)
    s = speed * t
    e = np.clip(np.searchsorted(x, s, side="right") - 1, 0, x.size - 2)
    h = x[e + 1] - x[e]
    xi = (s - x[e]) / h
    # w = N1 w_a + N2 w'_a + N3 w_b + N4 w'_b; a downward P loads uz by -P N and, since
    # w' = -ry for a line along x with z up, ry by +P N2, +P N4
    shape = [1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3,
             h * (xi**3 - xi**2)]
    fz, my = np.zeros((x.size, t.size)), np.zeros((x.size, t.size))
    cols = np.arange(t.size)
    for node_of_e, n_w, n_th in ((e, shape[0], shape[1]), (e + 1, shape[2], shape[3])):
        np.add.at(fz, (node_of_e, cols), n_w)
        np.add.at(my, (node_of_e, cols), n_th)
    times = np.concatenate([t, [t[-1] + 1.0]])
    tag = 1000
    for k, node in enumerate(grid.node[line]):
        for series, dof, sign in ((fz, 2, -1.0), (my, 4, 1.0)):
            tag += 1
            ops.timeSeries("Path", tag, "-time", *times, "-values", *series[k], 0.0)
            ops.pattern("Plain", tag, tag)
            load = [0.0] * 6
            load[dof] = sign * force
            ops.load(int(node), *load)
    ops.wipeAnalysis()
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system("BandSPD")
    ops.algorithm("Linear")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    w = [np.zeros(len(at))]
    for _ in range(t.size - 1):
        assert ops.analyze(1, dt) == 0
        w.append([ops.nodeDisp(int(n), 3) for n in at])
    ops.wipe()
    return t, np.array(w)


def test_moving_force_on_a_grillage_against_opensees_newmark():
    # The same FE model integrated twice: by OpenSees (all its modes, Newmark, dt 2 ms)
    # and by vbictl on its lowest modes. What the modal crossing drops is the dropped
    # modes' quasi-static share, so its error is about the static truncation error at the
    # point, e = 1 - (modal static)/(FE static) under the force at midspan (measured on
    # this 8-element model: 0.68 % with 20 modes, 0.15 % with 80), plus Newmark's period
    # error ((omega dt)^2 / 12 = 2e-4 at f1) and the time grids' interpolation (together
    # measured <= 0.15 % of the peak). Tolerance e + 0.3 % of the peak, under the aim of 2 %.
    ops = _opensees()
    from vbictl.units import ft

    force, speed = 1e5, 720 * 0.0254
    deck, grid = _coarse_grillage(ops)
    line = grid.line(1 * ft)  # the wheel line 1 ft from girder 1, towards girder 2
    k = grid.station(deck.span_lengths[0] / 2)
    names = ("girder 1", "girder 3", "girder 5")
    at = [int(grid.node[grid.line(deck.girder_lines[g]), k]) for g in (0, 2, 4)]
    bridges = {}
    for n_modes in (20, 80):
        _coarse_grillage(ops)
        bridges[n_modes] = ModalBridge.from_opensees(
            [int(n) for n in grid.node[line]], dict(zip(names, at)), n_modes=n_modes)
    _coarse_grillage(ops)
    t, w = _moving_force_by_newmark(ops, grid, line, force, speed, 2e-3, at)
    peak = np.max(np.abs(w[:, 0]))
    errors = {}
    for n_modes, b in bridges.items():
        r = vb.crossing_response(b, vb.MovingForce(force), speed=speed, bridge_start=0.0,
                                 output_points=list(names))
        mid = b.length / 2
        trunc = 1 - b.influence(np.array([mid]), "girder 1")[0] / np.interp(
            mid, b.stations, b.static_influence["girder 1"][0])
        err = max(np.max(np.abs(np.interp(t, r.time, r.displacement[:, j]) - w[:, j]))
                  for j in range(3)) / peak
        errors[n_modes] = err
        assert 0 < trunc < 0.01 and err < trunc + 3e-3 and err < 0.02, (n_modes, trunc, err)
    assert errors[80] < errors[20]


def test_a_vehicle_on_one_path_loads_the_nearest_girder_most():
    # Vehicle 2 of the notes on path 1 (4 ft from girder 1) at 3 m/s, a quasi-static
    # crossing (speed parameter v / (2 f1 L) = 0.012): each girder's peak is the vehicle's
    # weight times the peak of its static influence line along the path, so the girders'
    # peaks stand in the ratio of the influence surface's. Against the same modes'
    # influence (vbictl, static='model') the ratios agree to the dynamics, measured
    # <= 8e-4; tolerance 2e-3. Against the grillage's own static solve (static='beam')
    # they also carry the 30 modes' truncation, measured <= 4.5e-3; tolerance 1e-2.
    _opensees()
    from vbictl import examples

    b = examples.notes_grillage_100ft(n_modes=30, elements_per_span=8)
    names = [f"girder {g} midspan" for g in range(1, 6)]
    r = vb.crossing_response(b.on_path("path 1"), examples.notes_fe_vehicle(2), speed=3.0,
                             bridge_start=0.0, output_points=names)
    peaks = -np.min(r.displacement, axis=0)
    assert np.all(np.diff(peaks) < 0) and peaks[0] > 10 * peaks[-1]
    model = np.array([np.max(b.influence(b.stations, n)) for n in names])
    beam = np.array([np.max(b.static_influence[n][0]) for n in names])
    assert np.allclose(peaks / peaks[0], model / model[0], rtol=0, atol=2e-3)
    assert np.allclose(peaks / peaks[0], beam / beam[0], rtol=0, atol=1e-2)


@pytest.mark.parametrize("bridge, path, most", [(40, 1, (2, 3, 1)), (40, 2, (3, 4, 2)),
                                                (140, 1, (1, 2, 3))])
def test_a_vehicle_on_a_path_of_the_40_and_140ft_grillages_loads_its_girders(
        bridge, path, most):
    # As for the 100 ft deck above: a quasi-static crossing (3 m/s) of vehicle 4 on each
    # path of the coarse grillages (8 elements a span); every girder's peak stands to the
    # largest as the modes' static influence along the path (measured <= 2.3e-3, at the
    # far edge girder, which the load lifts statically and the dynamics dip; tolerance
    # 3e-3), and the
    # girders deflecting most are, in order, ``most``: on the 40 ft deck the one under or
    # nearest the path, then its neighbours; on the 140 ft deck, whose cross-frames turn
    # the long, wide section nearly as a whole (Courbon's rigid-section distribution
    # gives the edge girder 2.5/7 of a load over girder 2, girder 2 2/7), the edge
    # girder 1 more than girder 2 under the path.
    _opensees()
    from vbictl import examples

    b = examples._notes_grillage(bridge, 1, 20, 8, 0.0)
    n = examples._FE_BRIDGES[bridge][1]["n_girders"]
    names = [f"girder {g} midspan" for g in range(1, n + 1)]
    on = b.on_path(f"path {path}")
    r = vb.crossing_response(on, examples.notes_fe_vehicle(4), speed=3.0, bridge_start=0.0,
                             output_points=names)
    peaks = -np.min(r.displacement, axis=0)
    assert tuple(np.argsort(-peaks)[:3] + 1) == most
    model = np.array([np.max(on.influence(b.stations, name)) for name in names])
    top = most[0] - 1
    assert np.allclose(peaks / peaks[top], model / model[top], rtol=0, atol=3e-3)


@pytest.mark.parametrize("bridge", [40, 100, 140])
def test_the_paths_nearest_girders_are_the_notes(bridge):
    # fe-models.md names the girder nearest each path (the 100 ft's single-span list;
    # its two-span list is one girder off, see examples.NOTES_100FT): the assumed girder
    # spacing puts each path nearest that girder, the 40 ft's and 140 ft's path 1 over
    # girder 2.
    from vbictl import examples

    facts = examples.NOTES_100FT if bridge == 100 else examples._FE_BRIDGES[bridge][0]
    girders = np.array(examples._notes_deck(bridge, 1, 4).girder_lines)
    nearest = [int(np.argmin(np.abs(girders - p))) + 1 for p in facts["paths"]]
    assert tuple(nearest) == facts["nearest"][1]
    if bridge != 100:
        assert facts["paths"][0] == pytest.approx(girders[1], abs=1e-9)
        assert facts["nearest"][2] == facts["nearest"][1]


def _k_mid(grid, bridge, girders):
    """The deck's K_mid (N/m) for the notes' paths of ``bridge``: twin loads 6 ft apart at
    the first span's midspan, deflection of ``girders`` (1-based)."""
    from vbictl import _grillage, examples

    facts = examples._FE_BRIDGES[bridge][0]
    w = facts["wheel_spacing"]
    return np.array([_grillage.midspan_stiffness(grid, (p - w / 2, p + w / 2), g - 1)
                     for p, g in zip(facts["paths"], girders)])


@pytest.mark.parametrize("bridge, two_spans", [
    (100, {"f1": 0.08, "k_mid": (2.28, 1.98, 1.77)}), (40, {"f1": -0.28, "k_mid": (4.72, 2.31)}),
    (140, {"f1": -0.03, "k_mid": (23.75,)})])
def test_the_fe_grillages_match_the_notes_frequency_and_stiffnesses(bridge, two_spans):
    # fe-models.md: f1 and K_mid per path, 1 span and 2 spans. Each deck's factors were
    # fitted (examples._DECK_*FT) to f1 and the single span's K_mid on 40 elements a
    # span (residuals <= 0.34 %); on 20 elements they move by <= 0.24 % (measured):
    # tolerance 0.5 %. The two spans were not fitted: ``two_spans`` holds their misfits
    # (%, measured on 20 elements, at the geometrically nearest girders; on 40 elements
    # within 0.5 points of these), which the docstrings of examples.notes_grillage_*
    # state; tolerance 0.5 points. The 140 ft's +24 %: its source's two-span K_mid is
    # only 11 % above the single span's, where two continuous spans of this deck give
    # 37 % (the 100 ft's source: 26 to 34 %).
    _opensees()
    from vbictl import _grillage, examples

    facts = examples._FE_BRIDGES[bridge][0]
    girders = facts["nearest"][1]
    grid = _grillage.build(examples._notes_deck(bridge, 1, elements_per_span=20))
    assert _grillage.first_frequency(grid) == pytest.approx(facts["f1"], rel=5e-3)
    assert np.allclose(_k_mid(grid, bridge, girders), facts["k_mid"][1], rtol=5e-3)
    grid = _grillage.build(examples._notes_deck(bridge, 2, elements_per_span=20))
    f1 = facts.get("f1_2_spans", facts["f1"])
    misfit = 100 * (_grillage.first_frequency(grid) / f1 - 1)
    assert misfit == pytest.approx(two_spans["f1"], abs=0.5)
    misfit = 100 * (_k_mid(grid, bridge, girders) / np.array(facts["k_mid"][2]) - 1)
    assert np.allclose(misfit, two_spans["k_mid"], rtol=0, atol=0.5)


@pytest.mark.slow
@pytest.mark.parametrize("bridge, fit", [
    (100, {}), (40, {}),
    (140, {"fit": ("stiffness_factor", "mass_factor"),
           "held": {"barrier_factor": 0.51, "transverse_factor": 2.39}})])
def test_the_fe_grillage_calibrations_rederived(bridge, fit):
    # examples._DECK_*FT's factors from the uncalibrated deck by _grillage.calibrate
    # (least squares from its default start; the 140 ft's one path gives two facts, so
    # it fits the moduli and the masses, the others held as its deck says); the optimum
    # is flat to ~1e-3 in the factors (diff_step 1e-3): tolerance 1 %.
    _opensees()
    from vbictl import _grillage, examples

    facts, inputs = examples._FE_BRIDGES[bridge]
    w = facts["wheel_spacing"]
    targets = [((p - w / 2, p + w / 2), g - 1, k)
               for p, g, k in zip(facts["paths"], facts["nearest"][1], facts["k_mid"][1])]
    factors, residuals = _grillage.calibrate(
        examples._notes_deck(bridge, 1, calibrated=False), facts["f1"], targets, **fit)
    for key, value in inputs["calibrated"].items():
        assert factors[key] == pytest.approx(value, rel=1e-2), key
    assert np.max(np.abs(residuals)) < 4e-3


def test_the_guide_page_runs(tmp_path, monkeypatch):
    # docs/guide/bring-your-own-bridge.md: its python blocks run in order in one namespace,
    # and the numbers its comments state hold (the ospgrillage block needs ospgrillage,
    # which writes its material library, mat_lib.json, into the working directory).
    import re
    import warnings
    from pathlib import Path

    page = Path(__file__).resolve().parents[1] / "docs" / "guide" / "bring-your-own-bridge.md"
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"^```python\n(.*?)^```", page.read_text(encoding="utf-8"),
                        flags=re.S | re.M)
    assert len(blocks) == 5
    _opensees()
    ns: dict = {"__name__": "guide"}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        for code in blocks:
            if "import ospgrillage" in code:
                pytest.importorskip("ospgrillage")
            exec(compile(code, str(page), "exec"), ns)
            if "to_table" in code:
                d = ns["r"].daf(point="all")
                assert d[0] > 1 and ns["r"].output_points.tolist()[0] == "girder 1 midspan"
                peaks = -ns["r"].displacement.min(axis=0)
                assert peaks[0] > peaks[1]  # lane 1 loads girder 1 more than girder 4
            if "on_paths" in code:  # a second truck in lane 2 loads girder 4 more
                peaks = -ns["r"].displacement.min(axis=0)
                peaks2 = -ns["r2"].displacement.min(axis=0)
                assert peaks2[1] > 1.5 * peaks[1]
            if "notes_grillage_100ft" in code:
                peaks = -ns["r"].displacement.min(axis=0)
                assert peaks[0] > peaks[1] > peaks[2]
            if "import ospgrillage" in code:
                # bending and torsion; hand estimate pi / (2 L^2) sqrt(EI / m) with the
                # slab's mass shared by the 6 lines, 6.9 Hz
                assert ns["deck"].frequencies[:2] == pytest.approx([6.91, 9.81], abs=0.01)


def test_opensees_refuses_a_mode_without_vertical_motion():
    # The from_opensees docstring beam (20 m, A 1 m^2, E 3e10 Pa, I 0.5 m^4, 5000 kg/m)
    # with its axial motion free: mode 3 is the axial one, (1/4L) sqrt(E/rho) = 30.62 Hz
    # (30.587 on 10 elements). It had been kept as a vertical mode (an audit, item 4:
    # frequencies [6.802, 27.204, 30.587], its round-off shape 6.1e-18 rescaled by
    # mode_scale 1.6e17, M_3 / (m L / 2) = 5.4e29) in place of the third bending mode,
    # 9 pi / (2 L^2) sqrt(EI/m) = 61.216 Hz.
    ops = _opensees()

    def beam(axial_fixed):
        ops.wipe()
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        for i in range(11):
            ops.node(i, 2.0 * i, 0.0)
            ops.fix(i, int(axial_fixed or i == 0), int(i in (0, 10)), 0)
        ops.geomTransf("Linear", 1)
        for i in range(10):
            ops.element("elasticBeamColumn", i, i, i + 1, 1.0, 3e10, 0.5, 1, "-mass", 5e3)
        return list(range(11)), {"midspan": 5}

    with pytest.raises(ValueError, match=r"mode 3 \(30\.58\d* Hz\) has no vertical motion on "
                       r"the paths or at the response points: .* Restrain the degrees of "
                       r"freedom it moves"):
        ModalBridge.from_opensees(*beam(axial_fixed=False), n_modes=3)
    # restrained, as the message says: the third bending mode, to the lumped-mass 10-element
    # mesh's error (measured -6.9e-6, -1.2e-4, -6.7e-4 for modes 1-3)
    b = ModalBridge.from_opensees(*beam(axial_fixed=True), n_modes=3)
    exact = np.arange(1, 4) ** 2 * np.pi / (2 * 20.0**2) * np.sqrt(3e10 * 0.5 / 5e3)
    assert np.allclose(b.frequencies, exact, rtol=1e-3)
    assert np.all(np.abs(b.mode_scale) < 300)  # 223.6 = 1 / sqrt(2 / (m L)) for mode 1


def test_opensees_modal_masses_are_checked_against_the_mass_matrix(monkeypatch):
    # M_j from K (phi^T K phi / lambda) and from OpenSees' mass matrix (modalProperties'
    # participating mass over the factor squared) agree to rounding on a consistent model
    # (measured 1e-15); a model whose mass matrix says otherwise is refused, naming the
    # mode. And a model without mass cannot be solved: the error says what to give it.
    ops = _opensees()
    from vbictl import _opensees as reader

    nodes, mids = _line_beam(ops, [20.0], 2e10, 8e3, 12, True)
    ops.eigen("-fullGenLapack", 3)  # not mass-normalised
    from_m = reader._mass_matrix_masses(ops, 3)
    assert np.all(np.isfinite(from_m)) and not np.allclose(from_m, 1.0, rtol=1e-6)
    b = ModalBridge.from_opensees(nodes, mids, n_modes=3, solver="-fullGenLapack")
    assert np.allclose(b.modal_mass / b.mode_scale**2, from_m, rtol=1e-9)
    real = ops.modalProperties

    def doubled(*args):
        props = real(*args)
        for key in [k for k in props if k.startswith("partiFactor")]:
            props[key] = [g / np.sqrt(2.0) for g in props[key]]  # M_j = mass / factor^2
        return props

    monkeypatch.setattr(ops, "modalProperties", doubled)
    with pytest.raises(ValueError, match=r"mode 1: phi\^T K phi / lambda = 1 but phi\^T M phi"
                                         r" = 2 from the model's masses"):
        ModalBridge.from_opensees(nodes, mids, n_modes=3)
    monkeypatch.undo()
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for i in range(5):
        ops.node(i + 1, float(i), 0.0)
        ops.fix(i + 1, 1, int(i in (0, 4)), 0)
    ops.geomTransf("Linear", 1)
    for i in range(4):
        ops.element("elasticBeamColumn", i + 1, i + 1, i + 2, 1.0, 2e10, 1.0, 1)
    with pytest.raises(RuntimeError, match="give the model mass at its free degrees"):
        ModalBridge.from_opensees([1, 2, 3, 4, 5], n_modes=2)


def test_crawl_crossing_daf_on_named_response_points():
    # The FE definition of the DAF (static = a crawl crossing's peak) on a ModalBridge's own
    # outputs, named response points: it once compared the bridges with mode_shapes of the
    # names (ValueError). Named "mid" and station 10 m are one point, so one DAF; the crawl's
    # peak is within 1e-4 of the modal static deflection at 0.5 m/s (found 1.07787/1.07791).
    ss = vb.SimplySupportedBeam(20.0, 2e9, 4e3, n_modes=2)
    s = np.linspace(0, 20, 41)
    mb = vb.ModalBridge(ss.frequencies, s, ss.mode_shapes(s), modal_mass=ss.modal_mass,
                        response_points={"mid": ss.mode_shapes(10.0)})
    truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.1)
    named = [vb.crossing_response(mb, truck, speed=v, bridge_start=5.0) for v in (15.0, 0.5)]
    at = [vb.crossing_response(mb, truck, speed=v, bridge_start=5.0, output_points=[10.0])
          for v in (15.0, 0.5)]
    daf = named[0].daf(static=named[1])
    assert daf == pytest.approx(at[0].daf(static=at[1]), rel=1e-12)
    assert daf == pytest.approx(named[0].daf("model"), rel=1e-4)
    with pytest.raises(ValueError, match="no output point at 10 m"):
        at[0].daf(static=named[1])
