"""The Profile type: construction, the immutable transformations, uniform-station checks."""

from __future__ import annotations

import numpy as np
import pytest

import vbictl as vb
from vbictl import Profile


@pytest.fixture
def prof():
    return Profile(np.array([0.0, 1.0, 4.0, 9.0, 16.0, 25.0]), dx=0.5, start=2.0, name="L",
                   metadata={"k": 1})


def test_core_geometry_unchanged(prof):
    # the crossing engine relies on these exactly as defined by the core issue
    assert prof.length == 2.5 and prof.end == 4.5
    np.testing.assert_allclose(prof.distance, 2.0 + 0.5 * np.arange(6))
    np.testing.assert_allclose(prof.slopes, np.diff(prof.elevation) / 0.5)
    assert float(prof.elevation_at(2.25)) == 0.5
    assert float(prof.slope_at(2.1)) == 2.0
    with pytest.raises(ValueError, match="outside the profile"):
        prof.elevation_at(5.0)
    # NaN fails every range comparison, so it had passed as a station (a nan elevation)
    with pytest.raises(ValueError, match=r"x must be finite; value .*nan.* at index 1"):
        prof.elevation_at([2.5, np.nan])
    with pytest.raises(ValueError, match="x must be finite"):
        prof.slope_at(np.nan)


def test_slice(prof):
    q = prof.slice(2.5, 3.5)
    assert q.start == 2.5 and q.elevation.tolist() == [1.0, 4.0, 9.0]
    assert q.name == "L" and q.metadata == {"k": 1}
    # a start between samples begins at the next sample, never before it
    assert prof.slice(2.6, None).start == 3.0
    assert prof.slice().elevation.tolist() == prof.elevation.tolist()
    for bad in [(1.0, 3.0), (3.0, 9.0), (3.0, 3.0), (2.6, 2.9)]:
        with pytest.raises(ValueError):
            prof.slice(*bad)


def test_transformations_return_new_profiles(prof):
    before = prof.elevation.copy()
    assert prof.scale(2.0).elevation.tolist() == (2 * before).tolist()
    assert prof.shift(-2.0).start == 0.0
    assert prof.detrend("constant").elevation.mean() == pytest.approx(0.0, abs=1e-12)
    line = Profile(3.0 + 0.01 * np.arange(10), dx=0.1)
    np.testing.assert_allclose(line.detrend().elevation, 0.0, atol=1e-12)
    np.testing.assert_array_equal(prof.elevation, before)  # untouched
    for q in (prof.scale(2.0), prof.shift(1.0), prof.detrend(), prof.resample(0.25)):
        assert q.name == "L" and q.metadata["k"] == 1
        assert q.elevation is not prof.elevation
    with pytest.raises(ValueError, match="kind"):
        prof.detrend("quadratic")
    with pytest.raises(TypeError, match="factor"):
        prof.scale("2")


def test_resample(prof):
    r = prof.resample(0.25)
    assert r.dx == 0.25 and r.start == prof.start and r.end == prof.end
    np.testing.assert_allclose(r.elevation[::2], prof.elevation)
    np.testing.assert_allclose(r.elevation[1::2], 0.5 * (prof.elevation[:-1] + prof.elevation[1:]))
    # a cubic spline through a quadratic is exact (not-a-knot)
    c = prof.resample(0.25, method="cubic")
    np.testing.assert_allclose(c.elevation, (4 * (c.distance - 2.0)) ** 2 / 4, atol=1e-12)
    assert r.metadata["resampled"]["source_dx"] == 0.5
    assert r.metadata["resampled"]["dropped"] == 0.0
    # 2.5 m at 0.75 m: stations 2.0 ... 4.25, the last 0.25 m left out, and said so
    coarse = prof.resample(0.75)
    assert coarse.end == pytest.approx(4.25) and len(coarse) == 4
    assert coarse.metadata["resampled"]["dropped"] == pytest.approx(0.25, abs=1e-12)
    with pytest.raises(ValueError, match="method"):
        prof.resample(0.25, method="nearest")
    with pytest.raises(ValueError, match="dx"):
        prof.resample(-1.0)


def test_concatenate(prof):
    other = Profile([7.0, 8.0], dx=0.5, start=100.0)
    c = prof.concatenate(other, other)
    assert len(c) == 10 and c.start == prof.start and c.end == prof.start + 9 * 0.5
    assert c.elevation[-4:].tolist() == [7.0, 8.0, 7.0, 8.0]
    with pytest.raises(ValueError, match="dx"):
        prof.concatenate(Profile([0.0, 1.0], dx=0.25))
    with pytest.raises(TypeError):
        prof.concatenate([1.0, 2.0])


def test_from_samples_uniform_and_rounded():
    x = 0.98425 * np.arange(200)
    # stations printed to 5 significant digits (as in the shared I-76 CSVs) are uniform
    rounded = np.array([float(f"{v:.5g}") for v in x])
    p = Profile.from_samples(rounded, np.zeros(200), name="r")
    assert p.dx == pytest.approx(0.98425, rel=1e-4) and p.name == "r"


def test_from_samples_refuses_non_uniform():
    x = np.array([0.0, 0.25, 0.5, 0.75, 1.2, 1.5])
    with pytest.raises(ValueError, match=r"index 4 the spacing is 0.45 m"):
        Profile.from_samples(x, np.zeros(6))
    with pytest.raises(ValueError, match="index 2"):
        Profile.from_samples([0.0, 1.0, 1.0, 3.0], np.zeros(4))
    with pytest.raises(ValueError, match="same length"):
        Profile.from_samples([0.0, 1.0, 2.0], [0.0, 1.0])
    with pytest.raises(ValueError, match="finite"):
        Profile.from_samples([0.0, np.nan], [0.0, 0.0])
    r = Profile.from_samples(x, x**2, resample=0.1)
    assert r.dx == 0.1 and len(r) == 16 and r.start == 0.0
    np.testing.assert_allclose(r.elevation, np.interp(r.distance, x, x**2))
    with pytest.raises(ValueError, match="increase"):
        Profile.from_samples([0.0, 1.0, 0.5], np.zeros(3), resample=0.1)


def test_to_pandas(prof):
    df = prof.to_pandas()
    assert list(df.columns) == ["distance", "elevation"] and len(df) == 6
    assert df.attrs["name"] == "L"


def test_extend_adds_flat_road_and_says_so():
    # Whole samples at the end elevations, enough for the requested lengths (rounded up).
    p = Profile([0.0, 1.0, 3.0], dx=0.25, start=2.0)
    q = p.extend(before=0.3, after=0.5)
    assert q.start == pytest.approx(1.5) and q.end == pytest.approx(3.0)
    assert q.elevation.tolist() == [0.0, 0.0, 0.0, 1.0, 3.0, 3.0, 3.0]
    assert q.metadata["extended"] == {"before": 0.5, "after": 0.5}
    assert p.extend().elevation.tolist() == p.elevation.tolist()
    with pytest.raises(ValueError, match="after"):
        p.extend(after=-1.0)


def test_profile_owns_its_samples():
    # Once: a Profile kept a view of the caller's array, so a NaN written into it later
    # reached iri() and daf() unannounced. It keeps a read-only copy.
    z = np.zeros(2000)
    p = Profile(z, 0.05)
    z[500] = np.nan
    assert np.isfinite(p.elevation).all() and np.isfinite(vb.iri(p).value)
    with pytest.raises(ValueError, match="read-only"):
        p.elevation[500] = np.nan


@pytest.mark.parametrize("bad, words", [(np.array([1 + 1j, 2.0]), "complex"),
                                        (["1", "2"], "strings"), ([True, False], "booleans")])
def test_profile_refuses_values_that_are_not_real_numbers(bad, words):
    # Complex elevations and numeric strings were once cast silently.
    with pytest.raises(TypeError, match=f"elevation must be an array of real numbers, got {words}"):
        Profile(bad, 0.1)


def test_plot_is_a_control_plot_in_the_units_asked():
    import control as ct
    import matplotlib.pyplot as plt

    from vbictl.units import ft, inch

    p = Profile(0.01 * np.sin(np.arange(200) / 10.0), dx=0.1, start=1.0, name="L")
    cplt = p.plot(distance_unit="ft", elevation_unit="in")
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (1, 1)
    (line,) = cplt.lines[0, 0]
    np.testing.assert_allclose(line.get_xdata(), p.distance / ft)
    np.testing.assert_allclose(line.get_ydata(), p.elevation / inch)
    assert cplt.axes[0, 0].get_xlabel() == "distance (ft)"
    # overlay a second profile on the same axes
    again = p.scale(2.0).plot(ax=cplt.axes[0, 0], label="doubled")
    assert again.figure is cplt.figure and len(cplt.axes[0, 0].lines) == 2
    with pytest.raises(ValueError, match="distance_unit"):
        p.plot(distance_unit="furlong")
    plt.close("all")
