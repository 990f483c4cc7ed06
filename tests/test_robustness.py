"""Nothing silently wrong: families of bad input, each refused with an error that
names the parameter or the file and line, never cast, truncated or wrapped."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vbictl as vb
from vbictl import _validation as check
from vbictl.studies import Scenario

# Values a "positive real" parameter must refuse, and the exception each gets.
BAD_POSITIVE = [(0.0, ValueError), (-1.0, ValueError), (float("nan"), ValueError),
                (float("inf"), ValueError), (10 ** 400, ValueError), (None, TypeError),
                ("3", TypeError), ("abc", TypeError), (True, TypeError), (1 + 2j, TypeError),
                (np.array([1.0, 2.0]), TypeError)]


@pytest.mark.parametrize("value, exc", BAD_POSITIVE, ids=[repr(v)[:12] for v, _ in BAD_POSITIVE])
def test_positive_reals_are_checked_and_named(value, exc):
    with pytest.raises(exc, match="dx"):
        vb.Profile(np.zeros(10), dx=value)
    with pytest.raises(exc, match="length"):
        vb.iso8608_profile(value, 0.05, road_class="A")


@given(st.one_of(st.complex_numbers(allow_nan=False, min_magnitude=1e-3).filter(
    lambda c: c.imag != 0), st.text(min_size=1, max_size=5), st.booleans()))
@settings(max_examples=40, deadline=None)
def test_arrays_of_anything_but_real_numbers_are_refused(bad):
    with pytest.raises(TypeError, match="elevation must be an array of real numbers"):
        vb.Profile([bad, bad, bad], 0.1)


def test_scalars_that_overflow_or_are_missing():
    with pytest.raises(ValueError, match="x must be finite, got an integer of 401 digits"):
        check.real("x", 10 ** 400)
    with pytest.raises(TypeError, match="x must be an array of real numbers, got None"):
        check.finite_array("x", None)
    # an array of Python ints with one beyond the float range: numpy's OverflowError before
    with pytest.raises(ValueError, match="elevation must be finite; a value is beyond the "
                                         "float range"):
        vb.Profile([0, 10 ** 400, 0], 0.1)
    with pytest.raises(TypeError, match="metadata must be a dict"):
        vb.Profile(np.zeros(5), 0.1, metadata=[1, 2])


def test_seeds_are_checked_in_one_place():
    # numpy took True for 1 and said "expected non-negative integer" for -1, naming nothing;
    # every seeded function goes through check.generator
    for bad, exc in ((True, TypeError), (1.5, TypeError), ("1", TypeError), (-1, ValueError)):
        with pytest.raises(exc, match=r"^seed must be None, an int >= 0, a "
                           r"numpy\.random\.SeedSequence or a numpy\.random\.Generator"):
            check.generator("seed", bad)
    g = np.random.default_rng(1)
    assert check.generator("seed", g) is g
    assert check.generator("seed", 7).random() == np.random.default_rng(7).random()
    with pytest.raises(ValueError, match="^seed must be None, an int >= 0"):
        vb.random_traffic([vb.MovingForce(1e4)], speed=20.0, arrival_rate=1.0, count=3, seed=-1)


def test_counts_are_not_truncated():
    with pytest.raises(ValueError, match="n_modes must be a whole number"):
        Scenario(n_modes=1.7).build()
    with pytest.raises(ValueError, match="realisation must be a whole number"):
        vb.sweep({"realisation": [0, 1.5]}, Scenario(span=20.0, approach=8.0, iri=100.0))
    with pytest.raises(ValueError, match="offset_range must be"):
        vb.monte_carlo(4, Scenario(span=20.0, approach=8.0, iri=100.0), vary=("offset",),
                       offset_range=(3.0, 1.0))


def test_ranges_and_empty_sequences():
    p = vb.iso8608_profile(100.0, 0.05, road_class="B", seed=1)
    with pytest.raises(TypeError, match="over must be a pair"):
        vb.iri(p, over=(10.0, 50.0, 90.0))
    b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=4e4)
    with pytest.raises(ValueError, match="speeds must hold at least one"):
        vb.batch_crossings(b, vb.MovingForce(1e5), speeds=[])
    with pytest.raises(ValueError, match="waviness must be > 0"):
        vb.iso8608_profile(50.0, 0.05, road_class="A", waviness=-2.0)


def test_an_iso_fit_of_what_is_no_road_says_so():
    # white noise (w near 0) and a near-constant road fit a line too; their "class" means
    # nothing. A generated ISO road is ISO-like.
    rng = np.random.default_rng(3)
    noise = vb.Profile(1e-3 * rng.standard_normal(20001), dx=0.05)
    flat = vb.Profile(1e-12 * rng.standard_normal(20001), dx=0.05)
    road = vb.iso8608_profile(1000.0, 0.05, road_class="C", seed=3)
    assert not vb.fit_iso8608(noise).iso_like
    assert not vb.fit_iso8608(flat).iso_like
    assert vb.fit_iso8608(road).iso_like


# --------------------------------------------------------------------------- files
def test_profile_files(tmp_path):
    good = tmp_path / "good.csv"
    good.write_bytes("\ufeff0,0.1\n1,0.2\n2,0.1\n".encode())  # a byte-order mark, as Excel
    assert vb.read_profile_csv(good, "ft", "in").elevation.size == 3
    grouped = tmp_path / "grouped.csv"
    grouped.write_text("0,0.1\n1,2_000\n2,0.1\n")  # float() would read 2000
    with pytest.raises(ValueError, match=r"grouped.csv, line 2: cannot read '2_000'"):
        vb.read_profile_csv(grouped)
    back = tmp_path / "back.csv"
    back.write_text("0,0.1\n2,0.2\n1,0.1\n3,0.0\n")
    with pytest.raises(ValueError, match=r"back.csv, line 3: stations must increase: 2 then 1"):
        vb.read_profile_csv(back)
    with pytest.raises(ValueError, match="distance must increase: 2 then 1 m"):
        vb.Profile.from_samples([0.0, 2.0, 1.0, 3.0], [0.0, 0.0, 0.0, 0.0])
    erd = tmp_path / "bom.erd"
    vb.write_erd(erd, [vb.Profile(np.linspace(0, 0.01, 50), 0.25, name="L")])
    erd.write_bytes(b"\xef\xbb\xbf" + erd.read_bytes())
    assert len(vb.read_erd(erd)[0]) == 50


@pytest.mark.parametrize("build, words", [
    (lambda: vb.SimplySupportedBeam(20.0, 1e9, 1e3, damping_ratio="abc"),
     "damping_ratio must be an array of real numbers, got strings"),
    (lambda: vb.SimplySupportedBeam(20.0, 1e9, 1e3, damping_ratio=None),
     "damping_ratio must be an array of real numbers, got None"),
    (lambda: vb.ContinuousBeam([20.0], EI="3", mass_per_length=1e3), "EI must be an array"),
    (lambda: vb.ContinuousBeam([20.0], EI=True, mass_per_length=1e3), "got booleans"),
    (lambda: vb.SimplySupportedBeam.from_midspan_stiffness(
        20.0, 3.0, 1e7, calibration=np.array(["beam"])), "calibration must be one of"),
])
def test_model_parameters_are_named_when_wrong(build, words):
    # Once: "could not convert string to float" without the name, None read as nan,
    # EI="3" and EI=True accepted, an array calibration tripping numpy's truth value.
    with pytest.raises(TypeError, match=words):
        build()
