"""Grinding a machine can cut (vbictl.profiles.grinding): the machine's constraints, the
least-material LP, the heuristic and the unconstrained lower bound, on synthetic and real
profiles."""

from __future__ import annotations

import re

import numpy as np
import pytest
from _reference import head_paths_miss

import vbictl as vb
from vbictl.profiles import Profile
from vbictl.units import ft, inch

SPECS = [(10 * ft, inch / 8), (16 * ft, inch / 4)]


def _rough(length=20.0, dx=2 * inch, seed=1):
    return vb.iso8608_profile(length, dx, gd0=2048e-6, seed=seed)


def _never_rougher(original, ground):
    """Largest slope and IRI of ``ground`` are not above the original's (to rounding)."""
    steep = np.abs(np.diff(original.elevation)).max()
    assert np.abs(np.diff(ground.elevation)).max() <= steep * (1 + 1e-9) + 1e-15
    # the LP cuts the IRI to 1e-6 inside the original's; 1e-9 leaves room for rounding only
    assert vb.iri(ground).value <= vb.iri(original).value * (1 + 1e-9)


def _machine_cut(original, ground, machine=vb.DEFAULT_MACHINE):
    assert np.all(ground.elevation <= original.elevation)
    assert machine.excess_sag(original, ground) <= 1e-9  # m; rounding of the LP's rows
    assert head_paths_miss(original, ground, machine) == []


def test_machine_defaults_and_closed_forms():
    # Maryland SHA 509.03.01(c): wheelbase >= 12 ft; a head plunged one pass depth (1/4 in)
    # within one wheelbase sags d over the chord W, so kappa = 8 d / W^2 and the sag over a
    # half-chord a is kappa a^2 / 2 (a parabola's sagitta).
    m = vb.GrindingMachine()
    assert m.wheelbase == pytest.approx(12 * ft) and m.depth_per_pass == pytest.approx(inch / 4)
    assert m.max_depth is None
    assert m.sag_curvature == pytest.approx(8 * (inch / 4) / (12 * ft) ** 2, rel=1e-15)
    assert m.sag_allowance(6 * ft) == pytest.approx(inch / 4, rel=1e-14)
    assert m.sag_allowance(3 * ft) == pytest.approx(inch / 16, rel=1e-14)
    assert [m.passes(d * inch) for d in (0.0, 0.25, 0.2500000001, 0.26, 0.6)] == [0, 1, 1, 2, 3]
    assert m.max_lag(1 * inch, 10_000) == 72 and m.max_lag(1 * inch, 21) == 10
    with pytest.raises(ValueError, match="wheelbase"):
        vb.GrindingMachine(wheelbase=0.0)
    with pytest.raises(ValueError, match="depth_per_pass"):
        vb.GrindingMachine(depth_per_pass=-1.0)
    with pytest.raises(TypeError, match="machine"):
        vb.grind(_rough(), 10 * ft, inch / 8, machine="PGS")


def test_constraints_are_necessary_for_every_machine_cut():
    # Any min(z, h1, h2, ...) with head paths of upward curvature <= kappa meets every row of
    # GrindingMachine.constraints (module docstring); a one-sample notch does not.
    m = vb.DEFAULT_MACHINE
    p = vb.iso8608_profile(40.0, 1 * inch, road_class="C", seed=3)
    x, z = p.distance, p.elevation
    rng = np.random.default_rng(7)
    g = z.copy()
    for _ in range(12):
        c = rng.uniform(0, 40.0)
        k = rng.uniform(0, 1) * m.sag_curvature
        h = z[int(c / p.dx)] - rng.uniform(0, 0.01) + rng.uniform(-0.02, 0.02) * (x - c) \
            + 0.5 * k * (x - c) ** 2
        g = np.minimum(g, h)
    A, b = m.constraints(p)
    assert np.max(A @ (z - g) - b) <= 1e-15
    assert m.excess_sag(p, g) <= 1e-15
    notched = g.copy()
    notched[500] -= 1e-3
    assert np.max(A @ (z - notched) - b) > 5e-4
    assert m.excess_sag(p, notched) == pytest.approx(np.max(A @ (z - notched) - b), rel=1e-12)


# _rough() is rough enough that the heuristic lowers every station (3-4x the optimum's
# material, measured), which grind reports as a RuntimeWarning; these tests are not about it
@pytest.mark.filterwarnings("ignore:the iterative heuristic lowered every station")
@pytest.mark.parametrize("kind", ["rolling", "sliding"])
def test_grind_methods_meet_the_criterion_and_are_ordered(kind):
    # Every method meets the criterion and never raises the surface; the machine-cuttable
    # optimum removes at most what the heuristic does and at least the unconstrained bound,
    # and only the two machine methods leave a surface the machine can cut.
    p = _rough()
    length, tol = 10 * ft, inch / 8
    assert not vb.check_straightedge(p, length, tol, kind).passed
    res = {m: vb.grind(p, length, tol, method=m, kind=kind) for m in vb.GRIND_METHODS}
    for method, g in res.items():
        assert g.check().passed, method
        assert np.all(g.profile.elevation <= p.elevation)
        assert np.all(g.depth >= 0)
        np.testing.assert_allclose(g.depth, p.elevation - g.profile.elevation)
        assert g.volume == pytest.approx(np.trapezoid(g.depth, dx=p.dx))
        assert g.max_depth == pytest.approx(g.depth.max())
        assert 0 < g.ground_length <= (len(p) + 1e-9) * p.dx
        assert "volume" in g.summary()
    assert (res["unconstrained"].volume <= res["optimal"].volume * (1 + 1e-9)
            <= res["iterative"].volume * (1 + 1e-9))
    for method in ("optimal", "iterative"):
        _machine_cut(p, res[method].profile)
        assert res[method].machine is vb.DEFAULT_MACHINE and res[method].passes >= 1
    _never_rougher(p, res["optimal"].profile)
    assert res["unconstrained"].machine is None and res["unconstrained"].passes is None
    # the unconstrained LP cuts what no head can: its notches show as excess sag
    assert vb.DEFAULT_MACHINE.excess_sag(p, res["unconstrained"].profile) > 1e-3


def test_narrow_bump_is_cut_flat_to_the_tolerance():
    # Known answer: a 1/4 in bump three samples wide on a flat road reads -1/4 in under a
    # rolling 10 ft edge (its chord rests on the flat road), so it must come down to the
    # tolerance; cutting its top flat there is enough (the end-wheel readings are then
    # tol / 2) and every other cut removes more. The LP aims 1e-6 inside the tolerance.
    n = 1200
    z = np.zeros(n)
    z[600:603] = [0.5, 1.0, 0.5]
    z *= 0.25 * inch
    p = Profile(z, dx=1 * inch)
    tol = inch / 8
    expected = np.maximum(0.0, z - tol * (1 - 1e-6))
    for method in ("optimal", "unconstrained"):
        g = vb.grind(p, 10 * ft, tol, method=method)
        np.testing.assert_allclose(g.depth, expected, atol=1e-9 * tol)
    # the heuristic cuts the same bump, machine-cut and not less
    it = vb.grind(p, 10 * ft, tol, method="iterative")
    assert it.check().passed and it.volume >= float(np.trapezoid(expected, dx=p.dx))
    _machine_cut(p, it.profile)


def test_passing_profile_is_unchanged():
    p = Profile(np.linspace(0.0, 0.1, 200), dx=0.05)
    for method in vb.GRIND_METHODS:
        g = vb.grind(p, 10 * ft, inch / 8, method=method)
        assert g.volume == 0.0 and g.ground_length == 0.0
        np.testing.assert_array_equal(g.profile.elevation, p.elevation)


def test_max_depth():
    p = _rough()
    g = vb.grind(p, 10 * ft, inch / 8)
    capped = vb.grind(p, 10 * ft, inch / 8, max_depth=1.01 * g.max_depth)
    assert capped.max_depth <= 1.01 * g.max_depth * (1 + 1e-9)
    machine = vb.GrindingMachine(max_depth=1.01 * g.max_depth)
    assert vb.grind(p, 10 * ft, inch / 8, machine=machine).volume == pytest.approx(
        capped.volume, rel=1e-6)
    with pytest.raises(vb.GrindingInfeasible, match="max_depth"):
        vb.grind(p, 10 * ft, inch / 8, max_depth=0.1 * g.max_depth)
    with pytest.raises(ValueError, match="max_depth"):
        vb.grind(p, 10 * ft, inch / 8, method="iterative", max_depth=0.1 * g.max_depth)


# _rough() is rough enough that the heuristic lowers every station (3-4x the optimum's
# material, measured), which grind reports as a RuntimeWarning; these tests are not about it
@pytest.mark.filterwarnings("ignore:the iterative heuristic lowered every station")
def test_resting_and_bad_input():
    p = _rough(length=12.0)
    g = vb.grind(p, 10 * ft, inch / 8, method="iterative", kind="resting")
    assert g.check().passed and np.all(g.depth >= 0)
    _machine_cut(p, g.profile)
    for method in ("optimal", "unconstrained"):
        with pytest.raises(ValueError, match="iterative"):
            vb.grind(p, 10 * ft, inch / 8, method=method, kind="resting")
    with pytest.raises(ValueError, match="method"):
        vb.grind(p, 3.0, 0.003, method="greedy")


def test_iri_gradient_is_the_iri_slope():
    # The cut that keeps the IRI from rising uses the gradient: it must be the IRI's own
    # derivative (central differences, step 1 um, agree to 1e-6 of the largest entry).
    p = vb.iso8608_profile(60.0, 0.05, road_class="B", seed=11)
    value, grad = vb.iri_gradient(p)
    assert value * 1e3 == pytest.approx(vb.iri(p).value, rel=1e-12)
    for i in (0, 3, 219, 220, 500, 1199):
        e = np.zeros(len(p))
        e[i] = 1e-6
        up = vb.iri(Profile(p.elevation + e, dx=p.dx)).value / 1e3
        down = vb.iri(Profile(p.elevation - e, dx=p.dx)).value / 1e3
        assert (up - down) / 2e-6 == pytest.approx(grad[i], abs=1e-6 * np.abs(grad).max())
    # convexity: the linearisation bounds the IRI from below for a large change
    step = 0.01 * np.random.default_rng(0).standard_normal(len(p))
    assert vb.iri(Profile(p.elevation + step, dx=p.dx)).value / 1e3 >= value + grad @ step


def test_plot():
    import matplotlib.pyplot as plt

    cplt = vb.grind(_rough(length=10.0), 10 * ft, inch / 8).plot(elevation_unit="in")
    assert cplt.axes.shape == (2, 1)
    plt.close(cplt.figure)


@pytest.mark.parametrize("length", [100.0, pytest.param(1000.0, marks=pytest.mark.slow)])
def test_long_profile(length):
    # 2001 and 20001 samples (56 s): the machine rows by constraint generation, warm-started.
    p = vb.iso8608_profile(length, 0.05, road_class="C", seed=42)
    g = vb.grind(p, 10 * ft, inch / 8)
    assert g.check().passed
    _machine_cut(p, g.profile)
    assert g.volume <= vb.grind(p, 10 * ft, inch / 8, method="iterative").volume


def _real(request, name):
    if name == "example":
        return vb.iso8608_profile(300 * ft, 1 * inch, road_class="B", seed=2024)
    data = request.getfixturevalue("shared_data")
    if name == "i76":
        return vb.read_profile_csv(data / "i76" / "I76-span3.csv")
    return vb.read_erd(data / "erd" / "basic.erd")[0]


@pytest.mark.parametrize("name", ["example", "i76", pytest.param("erd", marks=pytest.mark.slow)])
@pytest.mark.parametrize("spec", SPECS, ids=["1/8in-10ft", "1/4in-16ft"])
def test_real_profiles_ground_to_each_spec(name, spec, request):
    # On the example, I-76 span 3 and basic.erd, for 1/8 in / 10 ft and
    # 1/4 in / 16 ft, the optimal grind meets the spec, is a machine cut, never rougher
    # (IRI and largest slope not higher); the heuristic is a machine cut that meets it too.
    p = _real(request, name)
    length, tol = spec
    g = vb.grind(p, length, tol)
    assert g.check().passed
    _machine_cut(p, g.profile)
    _never_rougher(p, g.profile)
    it = vb.grind(p, length, tol, method="iterative")
    assert it.check().passed
    _machine_cut(p, it.profile)
    assert g.volume <= it.volume
    # measured on the example before the machine existed: the unconstrained grind's
    # largest slope 0.27 against the road's 0.031 (a cut no grinder makes); never again
    assert np.abs(np.diff(g.profile.elevation)).max() <= np.abs(np.diff(p.elevation)).max()


def test_resting_measure_updates_every_window_a_cut_reaches():
    # The iterative resting grind recomputes only the windows a lowered sample lies in.
    # With L/dx not whole an edge's far end lies between its last sample and the next, so
    # a cut at sample j also moves the edge placed m + 1 samples before it; that window had
    # kept its old gap. After each cut the incremental state equals a full recomputation.
    from vbictl.profiles.grinding import _resting_measure
    from vbictl.profiles.straightedge import _resting, _samples

    rng = np.random.default_rng(3)
    p = vb.Profile(np.cumsum(rng.normal(0.0, 1e-3, 400)), dx=0.25)
    r, m, f = _samples(p, 10 * ft)  # 12.19 samples
    assert f > 0
    g = p.elevation.copy()
    measure = _resting_measure(r, m, 1e-9)
    measure(g)
    for j in (200, 57, 313):
        g[j] -= 5e-3
        _, _, at, _ = measure(g)
        _, worst, _, support = _resting(g, r, m)
        dips = np.flatnonzero(worst > 1e-9)
        np.testing.assert_array_equal(at.tocsr().indices.reshape(-1, 2), support[dips])


def test_ground_length_is_the_road_lowered():
    # The surface is linear between samples, so a run of m cut samples inside the profile
    # lowers m + 1 intervals, and a profile cut end to end its whole length -- not a sample
    # count times dx (an 80 ft profile ground everywhere had read 80.1 ft).
    from vbictl.profiles.grinding import _ground_length

    dx = 1 * inch
    assert _ground_length(np.full(961, 1e-3), dx) == pytest.approx(80 * ft, rel=1e-12)
    one = np.zeros(961)
    one[480] = 1e-3
    assert _ground_length(one, dx) == pytest.approx(2 * dx, rel=1e-12)
    one[:3] = 1e-3  # a run from the first sample has no interval before it: 3 more
    assert _ground_length(one, dx) == pytest.approx(5 * dx, rel=1e-12)
    assert _ground_length(np.zeros(961), dx) == 0.0


def test_a_heuristic_that_lowers_the_whole_road_says_so():
    # An audit's case: on an 80 ft class C road, 1/4 in / 25 ft sliding, the heuristic's cuts
    # cascaded to 14.4 ft^3/ft, every station at least 0.77 in down (the LP: 1.06) -- the
    # criterion met by lowering the road, which is no remedy; reported, not hidden.
    p = vb.iso8608_profile(80 * ft, 1 * inch, road_class="C", seed=5)
    with pytest.warns(RuntimeWarning, match="lowered every station"):
        g = vb.grind(p, 25 * ft, inch / 4, method="iterative", kind="sliding")
    assert g.check().passed and g.depth.min() > 0.5 * inch


def test_what_max_depth_does_to_each_method_is_said():
    # A review's two cases (30 ft class C roads, 1/8 in / 10 ft rolling). The heuristic holds
    # max_depth by clamping the surface, which left 289 of 346 cut stations below every head
    # path: it warns. The optimum at 0.85 of its free depth is infeasible once its rounds
    # held stations to the head's sag, although a stricter machine's cut (a cut of this one)
    # exists there: the error says only what the program found, not that no cut exists.
    p = vb.iso8608_profile(30 * ft, 1 * inch, road_class="C", seed=4)
    with pytest.warns(RuntimeWarning, match="clamped at max_depth"):
        vb.grind(p, 10 * ft, inch / 8, method="iterative", max_depth=9.1308e-3)
    # Which stations the rounds hold follows the solver's optima, which are not unique (a
    # HiGHS release may pick others), so either outcome is checked, not which one occurs
    # (highspy 1.x here: infeasible after holding stations).
    q = vb.iso8608_profile(30 * ft, 1 * inch, road_class="C", seed=6)
    depth = 0.85 * vb.grind(q, 10 * ft, inch / 8).max_depth
    try:
        res = vb.grind(q, 10 * ft, inch / 8, max_depth=depth)
    except vb.GrindingInfeasible as error:
        assert re.search(r"after holding \d+ station\(s\).*a cut may still exist",
                         str(error)), error
    else:
        assert res.check().passed and res.max_depth <= depth * (1 + 1e-12)
        _machine_cut(q, res.profile)
    strict = vb.GrindingMachine(wheelbase=13 * ft, depth_per_pass=0.99 * inch / 4)
    try:  # a stricter machine's cut is a cut of the default machine
        witness = vb.grind(q, 10 * ft, inch / 8, max_depth=depth, machine=strict)
    except vb.GrindingInfeasible:
        pass
    else:
        assert witness.check().passed and witness.max_depth <= depth * (1 + 1e-12)
        _machine_cut(q, witness.profile)
