"""ContinuousBeam: Hermite finite-element modes checked against closed forms."""

import numpy as np
import pytest

import vbictl as vb
from vbictl.bridges import ContinuousBeam

L, EI, MBAR = 30.0, 2e10, 8e3


def test_one_span_equals_simply_supported_beam():
    # Exact: f_j = (j pi / L)^2 sqrt(EI / mbar) / 2 pi, phi_j = sin(j pi s / L), M_j = mbar L / 2.
    # Hermite cubic FE error is O(h^4): with 32 elements per span, measured relative errors
    # 6.5e-8, 1.0e-6, 5.2e-6 for modes 1-3 (frequency), so tolerances 1e-7 j^4.
    ss = vb.SimplySupportedBeam(L, EI, MBAR, n_modes=3)
    cb = ContinuousBeam([L], EI, MBAR, n_modes=3)
    j = np.arange(1, 4)
    assert np.all(np.abs(cb.frequencies / ss.frequencies - 1) < 1e-7 * j**4)
    assert np.all(np.abs(cb.modal_mass / ss.modal_mass - 1) < 1e-6 * j**4)  # measured <= 2.1e-5
    s = np.linspace(-1.0, L + 1.0, 301)
    # shapes: measured max error 1.9e-5 (mode 3, 32 elements); slopes relative to j pi / L
    assert np.max(np.abs(cb.mode_shapes(s) - ss.mode_shapes(s))) < 5e-5
    assert np.max(np.abs(cb.mode_slopes(s) - ss.mode_slopes(s)) / (j * np.pi / L)) < 5e-4
    # zero off the span
    assert cb.mode_shapes(np.array([-0.1, L + 0.1])).tolist() == [[0.0] * 3] * 2
    # "beam" influence: Roark's simply supported point-load formula, to the rounding of the
    # FE solve (10 eps cond(K), about 1e-9 here)
    a, x = np.meshgrid(np.linspace(0, L, 13), np.linspace(0, L, 11))
    assert np.allclose(cb.influence(a, x, "beam"), ss.influence(a, x, "beam"),
                       rtol=_rounding(cb)[0], atol=1e-20)


def test_one_span_crossing_equals_simply_supported_beam():
    # Same engine, same grid (dt given): the results differ only by the FE shapes (~1e-5),
    # so 1e-4 of the peak for the deflection and 1e-6 relative for the contact force.
    ss = vb.SimplySupportedBeam(L, EI, MBAR, damping_ratio=0.02, n_modes=2)
    cb = ContinuousBeam([L], EI, MBAR, damping_ratio=0.02, n_modes=2)
    truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.1)
    rng = np.random.default_rng(1)
    profile = vb.Profile(np.cumsum(rng.normal(0, 1e-3, 301)), 0.25)
    kw = {"speed": 20.0, "bridge_start": 10.0, "dt": 1e-3}
    a = vb.crossing_response(ss, truck, profile, **kw)
    b = vb.crossing_response(cb, truck, profile, **kw)
    assert np.array_equal(a.time, b.time)
    peak = np.max(np.abs(a.displacement))
    assert np.max(np.abs(a.displacement - b.displacement)) < 1e-4 * peak
    assert np.allclose(a.contact_force, b.contact_force, rtol=1e-6)
    assert b.daf("beam") == pytest.approx(a.daf("beam"), rel=1e-4)


def test_two_span_crossing_fast_engine_equals_python_control_reference():
    # The FE shapes through vbictl.interconnect and control.input_output_response (DOP853,
    # rtol 1e-10) against the RK4 engine at its default step: measured 1.6e-6 of the peak for
    # the deflection and 3.7e-8 for the contact force; tolerances 1e-5 and 1e-6.
    cb = ContinuousBeam([8.0, 10.0], 1e9, 4e3, n_modes=2, elements_per_span=8,
                        damping_ratio=0.02)
    truck = vb.SprungMass.from_frequency(5e3, 3.0, 0.1)
    fast = vb.crossing_response(cb, truck, speed=30.0, bridge_start=1.0)
    ref = vb.crossing_response(cb, truck, speed=30.0, bridge_start=1.0, method="reference")
    peak = np.max(np.abs(ref.displacement))
    assert np.max(np.abs(fast.displacement - ref.displacement)) < 1e-5 * peak
    assert np.max(np.abs(fast.contact_force - ref.contact_force)) < 1e-6 * ref.max_contact_force


def test_two_equal_spans_frequency_ratios():
    # Mode 1: antisymmetric, each span a simply supported beam. Mode 2: symmetric, each span a
    # propped cantilever, beta L = 3.926602 (tan bL = tanh bL), ratio (3.926602 / pi)^2 =
    # 1.562189; the 1.5622 to its 4 decimals. Mode 3: the simply supported mode 2, 4x.
    cb = ContinuousBeam([L, L], EI, MBAR, n_modes=3)
    ratio = cb.frequencies / cb.frequencies[0]
    assert ratio[1] == pytest.approx((3.926602 / np.pi) ** 2, rel=2e-6)  # measured 1.562191
    assert round(ratio[1], 4) == 1.5622
    assert ratio[2] == pytest.approx(4.0, rel=2e-6)  # measured 4.0000039
    assert cb.frequencies[0] == pytest.approx(vb.SimplySupportedBeam(L, EI, MBAR).frequencies[0],
                                              rel=1e-7)
    # mode 1 antisymmetric, mode 2 symmetric about the middle support
    s = np.linspace(0, L, 50)
    phi_l, phi_r = cb.mode_shapes(s), cb.mode_shapes(2 * L - s)
    assert np.allclose(phi_l[:, 0], -phi_r[:, 0], atol=1e-12)
    assert np.allclose(phi_l[:, 1], phi_r[:, 1], atol=1e-12)
    assert cb.output_points.tolist() == [L / 2, 1.5 * L]


def test_frequencies_converge_at_fourth_order():
    # Hermite cubic elements with consistent mass: eigenvalue error O(h^4) (Strang & Fix 1973,
    # ch. 6), i.e. the error falls 16x per halving. Measured on two spans, first three modes:
    # observed orders 3.98-4.00 between 8, 16 and 32 elements per span.
    exact1 = vb.SimplySupportedBeam(L, EI, MBAR).frequencies[0]
    exact2 = (3.926602 / np.pi) ** 2 * exact1
    errs = []
    for ne in (4, 8, 16, 32):
        cb = ContinuousBeam([L, L], EI, MBAR, n_modes=2, elements_per_span=ne)
        errs.append(np.abs(cb.frequencies / np.array([exact1, exact2]) - 1))
    errs = np.array(errs)
    order = np.log2(errs[:-1] / errs[1:])
    assert np.all(order[:, 0] > 3.8) and np.all(order[:2, 1] > 3.8)
    assert np.all(errs[:, 0] > 0)  # FE frequencies are upper bounds (Rayleigh-Ritz)


def test_the_documented_mesh_accuracy():
    # The elements_per_span docstring had claimed 16 elements per span give the first
    # frequencies "to about 1e-7" (an audit, item 7). On 1, 2 and 3 equal spans the
    # first mode is the simply supported span's (beta L = pi); measured relative errors
    # 1.031e-6 with 16 elements and 6.41e-8 with the default 32, the same for each span
    # count, so the docstring now says "about 1e-6" and "6e-8".
    exact = vb.SimplySupportedBeam(L, EI, MBAR).frequencies[0]
    for spans in ([L], [L, L], [L, L, L]):
        for ne, lo, hi in ((16, 0.9e-6, 1.2e-6), (32, 5.5e-8, 7.5e-8)):
            f1 = ContinuousBeam(spans, EI, MBAR, elements_per_span=ne).frequencies[0]
            assert lo < f1 / exact - 1 < hi, (spans, ne, f1 / exact - 1)
    doc = " ".join(ContinuousBeam.__doc__.split())
    assert "within about 1e-6 with 16 elements per span and 6e-8 with the default 32" in doc

def test_two_span_static_midspan_deflection():
    # Two equal spans, load P at midspan of span 1: deflection there 23 P L^3 / (1536 EI)
    # (AISC Manual, beam diagrams, case 30). The "beam" influence is exact to the rounding of
    # the FE solve (10 eps cond(K), about 1e-9).
    cb = ContinuousBeam([L, L], EI, MBAR)
    solve = _rounding(cb)[0]
    P = 1e5
    assert cb.static_deflection(P, L / 2, L / 2, static="beam") == pytest.approx(
        23 * P * L**3 / (1536 * EI), rel=solve)
    # Load off a node (element length 30/32): Maxwell reciprocity, and the exact fixed-fixed
    # correction inside the loaded element keeps the influence line smooth.
    a = np.array([3.3, 7.77, 41.0])
    assert np.allclose(cb.influence(a, 20.1, "beam"), cb.influence(20.1, a, "beam"), rtol=solve)
    # and the model influence with many modes approaches the exact one (modal truncation)
    many = ContinuousBeam([L, L], EI, MBAR, n_modes=12)
    assert many.influence(L / 2, L / 2) == pytest.approx(cb.influence(L / 2, L / 2, "beam"),
                                                         rel=2e-3)


def test_modes_are_mass_orthogonal():
    # int mbar phi_i phi_j ds = delta_ij M_j, by 4-point Gauss-Legendre per element (exact for
    # the degree-6 products of cubics), independent of the assembled FE matrices: 1e-10.
    cb = ContinuousBeam([20.0, 35.0, 25.0], [EI, 2 * EI, EI], [MBAR, 1.5 * MBAR, MBAR],
                        n_modes=5, elements_per_span=8)
    gx, gw = np.polynomial.legendre.leggauss(4)
    x = cb._x
    s = (x[:-1, None] + x[1:, None]) / 2 + np.diff(x)[:, None] / 2 * gx
    w = np.diff(x)[:, None] / 2 * gw
    mbar = np.repeat(cb.mass_per_length, 8)[:, None]
    phi = cb.mode_shapes(s)
    gram = np.einsum("eg,egi,egj->ij", mbar * w, phi, phi)
    assert np.allclose(gram, np.diag(cb.modal_mass), rtol=0, atol=1e-10 * cb.modal_mass.max())
    assert np.allclose(np.max(np.abs(cb.mode_shapes(np.linspace(0, cb.length, 4001))), axis=0), 1.0,
                       atol=1e-6)  # max |phi| = 1 (exact per element; grid sampling 1e-6)


def test_end_supports_and_damping():
    # Fixed-fixed single span: beta L = 4.730041, f1 = (4.730041 / pi)^2 f1_ss (Blevins 1979,
    # table 8-1); propped cantilever: (3.926602 / pi)^2. FE accuracy 1e-6.
    f_ss = vb.SimplySupportedBeam(L, EI, MBAR).frequencies[0]
    ff = ContinuousBeam([L], EI, MBAR, supports="fixed")
    pf = ContinuousBeam([L], EI, MBAR, supports=("pinned", "fixed"))
    assert ff.frequencies[0] / f_ss == pytest.approx((4.730041 / np.pi) ** 2, rel=1e-6)
    assert pf.frequencies[0] / f_ss == pytest.approx((3.926602 / np.pi) ** 2, rel=1e-6)
    assert ff.static_deflection(1.0, static="beam") == pytest.approx(L**3 / (192 * EI),
                                                                    rel=_rounding(ff)[0])
    # Rayleigh damping: exactly zeta at f_a and f_b (Chopra 11.4), less in between.
    cb = ContinuousBeam([L, L], EI, MBAR, n_modes=3)
    f = cb.frequencies
    rd = ContinuousBeam([L, L], EI, MBAR, n_modes=3, rayleigh=(0.03, f[0], f[2]))
    assert rd.damping_ratio[[0, 2]] == pytest.approx([0.03, 0.03], rel=1e-12)
    assert rd.damping_ratio[1] < 0.03
    assert ContinuousBeam([L], EI, MBAR, damping_ratio=0.05).damping_ratio.tolist() == [0.05]


def _rounding(beam):
    """The relative rounding a solve and an eigen-solve of this FE model can carry: eps
    times cond(K) (a linear solve) and times lambda_max / lambda_1 (the first eigenvalue of
    K x = lambda M x, symmetric-definite), with a factor 10 of headroom. Computed from the
    problem, not from one machine's BLAS: 1e-9 passed on one CPU and failed (3.3e-9) on
    another."""
    import scipy.linalg

    eps = np.finfo(float).eps
    lam = scipy.linalg.eigh(beam._K, beam._M, eigvals_only=True)
    return 10 * eps * np.linalg.cond(beam._K), 10 * eps * lam.max() / lam.min()


def test_from_midspan_stiffness():
    # One span reproduces the simply supported calibration (FE accuracy, 1e-6); two spans:
    # the calibrated point stiffness and the first frequency are recovered to the rounding
    # of the FE solve and eigen-solve (about 2e-9 and 1.4e-7 here).
    for cal in ("beam", "mode"):
        a = ContinuousBeam.from_midspan_stiffness([12.0], 9.94, 1e8, cal, 1.12)
        b = vb.SimplySupportedBeam.from_midspan_stiffness(12.0, 9.94, 1e8, cal, 1.12)
        assert a.EI[0] == pytest.approx(b.EI, rel=1e-6)
        assert a.mass_per_length[0] == pytest.approx(b.mass_per_length, rel=1e-6)
    two = ContinuousBeam.from_midspan_stiffness([30.0, 40.0], 3.0, 5e7, "beam", n_modes=2)
    solve, eigen = _rounding(two)
    x = two.output_points[1]  # default: the longest span
    assert 1 / two.influence(x, x, "beam") == pytest.approx(5e7, rel=solve)
    assert two.frequencies[0] == pytest.approx(3.0, rel=eigen)
    mode = ContinuousBeam.from_midspan_stiffness([30.0, 40.0], 3.0, 5e7, "mode", span=0)
    x = mode.output_points[0]
    assert mode.modal_stiffness[0] / mode.mode_shapes(x)[0] ** 2 == pytest.approx(
        5e7, rel=_rounding(mode)[1])


@pytest.mark.parametrize("kwargs, exc, match", [
    ({"span_lengths": [30.0, -1.0]}, ValueError, r"span_lengths\[1\] must be > 0"),
    ({"span_lengths": []}, ValueError, "span_lengths needs at least 1"),
    ({"EI": [1e9, 1e9, 1e9]}, ValueError, r"EI must be a number or one value per span \(2\)"),
    ({"mass_per_length": 0.0}, ValueError, r"mass_per_length\[0\] must be > 0"),
    ({"supports": "clamped"}, ValueError, "must be one of 'pinned', 'fixed'"),
    ({"elements_per_span": 1}, ValueError, "elements_per_span must be an integer >= 2"),
    ({"elements_per_span": 2.5}, TypeError, "elements_per_span must be an integer"),
    ({"n_modes": 1000}, ValueError, "n_modes must be <= "),
    ({"damping_ratio": 1.5}, ValueError, r"damping_ratio\[0\] must be in \[0.0, 1.0\)"),
    ({"rayleigh": (0.02, 1.0)}, ValueError, r"rayleigh must be \(zeta, f_a, f_b\)"),
    ({"rayleigh": (0.02, 1.0, 2.0), "damping_ratio": 0.01}, ValueError, "not both"),
])
def test_bad_input(kwargs, exc, match):
    args = {"span_lengths": [30.0, 30.0], "EI": EI, "mass_per_length": MBAR} | kwargs
    with pytest.raises(exc, match=match):
        ContinuousBeam(**args)


def test_bad_calibration_span():
    with pytest.raises(ValueError, match=r"span must be an integer in \[0, 1\]"):
        ContinuousBeam.from_midspan_stiffness([30.0, 30.0], 3.0, 5e7, span=2)


def test_beam_influence_inside_the_loaded_element_and_reciprocity():
    # The point right of the load in the same element took the fixed-fixed solution
    # mirrored wrongly (24 % off inside a 4-element span); now both sides match the exact
    # simply supported solution, and load and point can swap (Maxwell-Betti), which the
    # static reference uses to solve once per point instead of once per load position.
    L, EI = 10.0, 1e8
    cb = ContinuousBeam([L], EI, 1e3, elements_per_span=4)
    ss = vb.SimplySupportedBeam(L, EI, 1e3)
    rng = np.random.default_rng(5)
    a = rng.uniform(0, 2.5, 200)   # load and point both in the first element
    x = rng.uniform(0, 2.5, 200)
    exact = ss.influence(a, x, static="beam")
    assert np.allclose(cb.influence(a, x, static="beam"), exact, rtol=_rounding(cb)[0],
                       atol=0)
    two = ContinuousBeam([12.0, 9.0], [1e9, 2e9], 3e3)
    A, X = rng.uniform(-1, 22, (40, 3)), rng.uniform(-1, 22, (40, 3))
    tol = _rounding(two)[0]
    assert np.allclose(two.influence(A, X, static="beam"), two.influence(X, A, static="beam"),
                       rtol=tol, atol=tol * np.abs(two.influence(A, X, static="beam")).max())
    s = np.linspace(0, two.length, 301)
    line = two.influence(s, 6.0, static="beam")   # one solve, by reciprocity
    each = np.array([two.influence(si, 6.0, static="beam") for si in s])
    assert np.allclose(line, each, rtol=tol, atol=tol * np.abs(each).max())


def test_beams_of_one_geometry_share_one_analysis():
    # Modes do not depend on the scale of EI and mass: the second beam
    # of a geometry reuses the first's FE analysis, scaled, and equals a fresh one.
    from vbictl.bridges import _unit_fe

    _unit_fe.cache_clear()
    a = ContinuousBeam([30.0, 40.0], [2e10, 3e10], [8e3, 9e3], n_modes=3)
    b = ContinuousBeam([30.0, 40.0], [4e10, 6e10], [2e3, 2.25e3], n_modes=3)
    info = _unit_fe.cache_info()
    assert (info.misses, info.hits) == (1, 1)
    assert np.allclose(b.frequencies, a.frequencies * np.sqrt(2.0 * 4.0), rtol=1e-12)
    assert np.allclose(b.mode_shapes(np.linspace(0, 70, 50)),
                       a.mode_shapes(np.linspace(0, 70, 50)), rtol=0, atol=1e-13)
    assert b.static_deflection(1e5, 20.0, 20.0, static="beam") == pytest.approx(
        a.static_deflection(1e5, 20.0, 20.0, static="beam") / 2, rel=1e-12)
    # and the unit model cannot be changed through a beam
    with pytest.raises(ValueError, match="read-only"):
        b._K[0, 0] = 0.0
    fresh = ContinuousBeam([30.0, 40.0], [4e10, 6e10], [2e3, 2.25e3], n_modes=3)
    assert np.array_equal(fresh.modal_stiffness, b.modal_stiffness)
