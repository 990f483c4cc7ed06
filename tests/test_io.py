"""ERD and CSV readers/writers: real files, round trips, and fuzzed input.

Readers may only fail with a ValueError that names the file and the line (or
the file alone when the problem is global); never another exception, never a
partial read.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vbictl import Profile, read_erd, read_profile_csv, write_erd, write_profile_csv
from vbictl.units import ft, inch

ERD_TEXT = """ERDFILEV2.00
      2,      4,     -1,      1,      5,      0.25,     -1,
TITLE   Test run
SHORTNAMLElev.  RElev.  
UNITSNAMmm      in      
XUNITS  m
MYKEY   something unknown 12
END     
0.0 0.0
1.0 0.5
-2.0 1.5
3.0 -1.0
"""


@pytest.fixture
def erd_file(tmp_path):
    path = tmp_path / "t.erd"
    path.write_text(ERD_TEXT)
    return path


# -- ERD -----------------------------------------------------------------------------
def test_read_erd_small(erd_file):
    left, right = read_erd(erd_file)
    assert (left.name, right.name) == ("LElev.", "RElev.")
    assert left.dx == 0.25 and len(left) == 4 and left.start == 0.0
    np.testing.assert_allclose(left.elevation, [0.0, 1e-3, -2e-3, 3e-3])
    np.testing.assert_allclose(right.elevation, np.array([0.0, 0.5, 1.5, -1.0]) * inch)
    assert left.metadata["header"]["MYKEY"] == "something unknown 12"
    assert left.metadata["units"] == {"elevation": "mm", "distance": "m"}
    assert right.metadata["erd_format"] == [-1, 1, 5, -1]


def test_read_basic_erd(shared_data):
    # the ProVAL-era file described in ../shared/data/README.md: 2 channels, ft, dx in ft
    left, right = read_erd(shared_data / "erd" / "basic.erd")
    assert (left.name, right.name) == ("LElev.", "RElev.")
    assert len(left) == len(right) == 25544
    assert left.dx == pytest.approx(0.2069167 * ft, rel=1e-12)
    assert left.elevation[0] == pytest.approx(-0.000037 * ft)
    assert right.elevation[-1] != 0.0
    h = left.metadata["header"]
    assert (h["IRILWP"], h["IRIRWP"], h["TITLE"]) == ("183", "163", "Track Run E1")


def test_erd_round_trip_keeps_unknown_keys(erd_file, tmp_path):
    profiles = read_erd(erd_file)
    out = tmp_path / "again.erd"
    write_erd(out, profiles, elevation_unit="mm", distance_unit="ft")
    again = read_erd(out)
    for a, b in zip(profiles, again):
        assert a.name == b.name
        np.testing.assert_allclose(b.elevation, a.elevation, rtol=1e-9, atol=1e-15)
        assert b.dx == pytest.approx(a.dx, rel=1e-9)
    assert again[0].metadata["header"]["MYKEY"] == "something unknown 12"
    assert again[0].metadata["header"]["TITLE"] == "Test run"
    keys = [k for k, _ in again[0].metadata["erd_header"]]
    assert keys == ["TITLE", "SHORTNAM", "UNITSNAM", "XUNITS", "MYKEY"]
    assert again[0].metadata["units"]["distance"] == "ft"


def test_write_erd_checks(tmp_path):
    a, b = Profile([0.0, 1.0], dx=0.1), Profile([0.0, 1.0, 2.0], dx=0.1)
    with pytest.raises(ValueError, match="channel 1"):
        write_erd(tmp_path / "x.erd", [a, b])
    with pytest.raises(TypeError):
        write_erd(tmp_path / "x.erd", [np.zeros(3)])
    with pytest.raises(ValueError, match="unknown length unit"):
        write_erd(tmp_path / "x.erd", a, elevation_unit="furlong")


@pytest.mark.parametrize("mutate, line", [
    (lambda t: t.replace("ERDFILEV2.00", "HELLO"), 1),
    (lambda t: t.replace("      2,      4,", "      2,   four,"), 2),
    (lambda t: t.replace("0.25,", "-0.25,"), 2),
    (lambda t: t.replace("UNITSNAMmm      in", "UNITSNAMmm      parsec"), 5),
    (lambda t: t.replace("-2.0 1.5", "-2.0 x1.5"), 11),
    (lambda t: t.replace("-2.0 1.5", "-2.0"), 11),
    (lambda t: t.replace("-2.0 1.5", "-2.0 nan"), 11),
    (lambda t: t + "4.0 4.0\n", 13),
    (lambda t: t.replace("3.0 -1.0\n", ""), 11),
    (lambda t: t.replace("END     \n", ""), None),
    # corrupt counts must fail fast, not allocate or loop over them
    (lambda t: t.replace("      2,      4,", "      2, 999999999999,"), 12),
    (lambda t: t.replace("      2,      4,", " 999999999999,      4,"), 2),
])
def test_read_erd_errors_name_file_and_line(tmp_path, mutate, line):
    path = tmp_path / "bad.erd"
    path.write_text(mutate(ERD_TEXT))
    with pytest.raises(ValueError) as exc:
        read_erd(path)
    msg = str(exc.value)
    assert str(path) in msg
    if line is not None:
        assert f"line {line}:" in msg



@pytest.mark.parametrize("row, message", [
    ("-2.0,,1.5", "field 2 is empty: '-2.0,,1.5'"),
    (",-2.0,1.5", "field 1 is empty: ',-2.0,1.5'"),
    ("-2.0, ,1.5", "field 2 is empty: '-2.0, ,1.5'"),
    ("-2.0,1.5,,", "field 3 is empty: '-2.0,1.5,,'"),
])
def test_read_erd_empty_comma_field_is_an_error(tmp_path, row, message):
    # "-2.0,,1.5" in the 2-channel file was read as left -2.0, right 1.5: the empty field (a
    # value left out) vanished. Line 11 is the third data row of ERD_TEXT.
    path = tmp_path / "gap.erd"
    path.write_text(ERD_TEXT.replace("-2.0 1.5", row))
    with pytest.raises(ValueError, match=re.escape(f"{path}, line 11: {message}")):
        read_erd(path)


@pytest.mark.parametrize("row", ["-2.0,1.5", "-2.0, 1.5", " -2.0 ,1.5 ,"])
def test_read_erd_comma_rows(tmp_path, row):
    # commas separate ERD values as white space does, and one ending a row closes its last
    # field: the values of ERD_TEXT's third row, -2.0 mm and 1.5 in
    path = tmp_path / "commas.erd"
    path.write_text(ERD_TEXT.replace("-2.0 1.5", row))
    left, right = read_erd(path)
    assert left.elevation[2] == -2e-3 and right.elevation[2] == 1.5 * inch

def test_read_erd_missing_units_needs_override(tmp_path):
    path = tmp_path / "nounits.erd"
    path.write_text(ERD_TEXT.replace("UNITSNAMmm      in      \n", ""))
    with pytest.raises(ValueError, match="elevation_unit"):
        read_erd(path)
    left, _ = read_erd(path, elevation_unit="mm")
    assert left.elevation[1] == pytest.approx(1e-3)


# -- CSV -----------------------------------------------------------------------------
def test_read_shared_csvs(shared_data):
    p = read_profile_csv(shared_data / "i76" / "I76-span3.csv")
    # README: 25 mm (0.98425 in) spacing, 0 to 1679.1 in (stations printed to 5 digits)
    assert p.dx == pytest.approx(0.025, rel=1e-3) and p.end == pytest.approx(1679.1 * inch)
    q = read_profile_csv(shared_data / "iso-iri" / "ISO_IRI100-w2_1.csv")
    assert len(q) == 3600 and q.dx == pytest.approx(inch)
    s = read_profile_csv(shared_data / "sroubek" / "profile_1.txt", "m", "m", delimiter=None)
    assert s.dx == pytest.approx(0.25) and s.start == 478.0
    with pytest.raises(ValueError, match=r"profile_2.txt, line 2: stations are not uniform"):
        read_profile_csv(shared_data / "sroubek" / "profile_2.txt", "m", "m", delimiter=None)
    r = read_profile_csv(shared_data / "sroubek" / "profile_2.txt", "m", "m", delimiter=None,
                         resample=0.25)
    assert r.dx == 0.25 and r.start == 478.0 and r.end == pytest.approx(1022.0)


def test_csv_header_and_round_trip(tmp_path):
    p = Profile(np.sin(np.arange(50) / 7.0) * 0.01, dx=0.0254, start=0.254, name="x")
    path = tmp_path / "p.csv"
    write_profile_csv(path, p, header=True)
    assert path.read_text().startswith("distance_in,elevation_in\n")
    q = read_profile_csv(path)
    assert q.start == pytest.approx(p.start) and q.dx == pytest.approx(p.dx, rel=1e-9)
    np.testing.assert_allclose(q.elevation, p.elevation, rtol=1e-9, atol=1e-15)
    write_profile_csv(path, p, distance_unit="m", elevation_unit="mm")
    q = read_profile_csv(path, "m", "mm", header=False)
    np.testing.assert_allclose(q.elevation, p.elevation, rtol=1e-9, atol=1e-15)


@pytest.mark.parametrize("text, line", [
    ("0,0\n1,x\n2,0\n", 2),
    ("0,0\n1,0,3\n2,0\n", 2),
    ("0,0\n1,0\n2,0\n3,0\n5,0\n", 5),
    ("0,0\n1,inf\n2,0\n", 2),
])
def test_csv_errors_name_file_and_line(tmp_path, text, line):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=re.escape(f"{path}, line {line}:")):
        read_profile_csv(path)



@pytest.mark.parametrize("text, message", [
    ("0,0\n1,\n2,0\n", "line 2: field 2 is empty: '1,'"),
    ("0,0\n,1\n2,0\n", "line 2: field 1 is empty: ',1'"),
])
def test_csv_empty_field_names_it(tmp_path, text, message):
    # the ERD reader's wording for a value left out (was "expected 2 numbers, found 1: '1'",
    # quoting a row that is not in the file)
    path = tmp_path / "gap.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=re.escape(f"{path}, {message}")):
        read_profile_csv(path)

def test_csv_too_short(tmp_path):
    path = tmp_path / "short.csv"
    path.write_text("distance,elevation\n0,0\n")
    with pytest.raises(ValueError, match="at least 2 data rows"):
        read_profile_csv(path)


# -- fuzzing -------------------------------------------------------------------------
def _assert_documented(path, call):
    try:
        return call(path)
    except ValueError as exc:
        assert str(path) in str(exc), f"error does not name the file: {exc}"
        return None


_FUZZ = settings(max_examples=150, deadline=None,
                 suppress_health_check=[HealthCheck.function_scoped_fixture])


@_FUZZ
@given(st.data())
def test_fuzz_erd(tmp_path, data):
    lines = ERD_TEXT.splitlines()
    k = data.draw(st.integers(0, len(lines) - 1))
    op = data.draw(st.sampled_from(["replace", "delete", "insert", "truncate"]))
    junk = data.draw(st.text(alphabet=st.characters(codec="utf-8", exclude_categories=["Cs"]),
                             max_size=20))
    if op == "replace":
        lines[k] = junk
    elif op == "delete":
        del lines[k]
    elif op == "insert":
        lines.insert(k, junk)
    else:
        lines = lines[:k]
    path = tmp_path / "fuzz.erd"
    path.write_bytes(("\n".join(lines) + "\n").encode("utf-8"))
    result = _assert_documented(path, read_erd)
    if result is not None:
        # accepted: every channel has all NSAMP samples, nothing partial
        assert all(len(p) == 4 and np.all(np.isfinite(p.elevation)) for p in result)


@_FUZZ
@given(st.binary(max_size=200))
def test_fuzz_erd_bytes(tmp_path, blob):
    path = tmp_path / "blob.erd"
    path.write_bytes(ERD_TEXT.encode()[:60] + blob)
    _assert_documented(path, read_erd)


@_FUZZ
@given(st.lists(st.tuples(st.floats(allow_nan=True, allow_infinity=True), st.floats()),
                min_size=0, max_size=8), st.text(alphabet=",; \t0123456789.e-x", max_size=10))
def test_fuzz_csv(tmp_path, rows, extra):
    text = "".join(f"{a!r},{b!r}\n" for a, b in rows) + extra
    path = tmp_path / "fuzz.csv"
    path.write_text(text)
    result = _assert_documented(path, read_profile_csv)
    if result is not None:
        data_rows = [ln for ln in text.splitlines() if ln.strip()]
        assert len(result) == len(data_rows) or len(result) == len(data_rows) - 1


@_FUZZ
@given(st.integers(1, 3), st.integers(2, 30), st.floats(1e-3, 10.0),
       st.sampled_from(["m", "mm", "in", "ft"]), st.data())
def test_round_trip_property(tmp_path, nchan, n, dx, unit, data):
    values = data.draw(st.lists(st.floats(-1e3, 1e3), min_size=n * nchan, max_size=n * nchan))
    table = np.array(values).reshape(nchan, n)
    profiles = [Profile(z, dx, name=f"ch{i}") for i, z in enumerate(table)]
    erd, csv = tmp_path / "r.erd", tmp_path / "r.csv"
    write_erd(erd, profiles, elevation_unit=unit, distance_unit=unit, digits=17)
    for a, b in zip(profiles, read_erd(erd)):
        np.testing.assert_allclose(b.elevation, a.elevation, rtol=1e-14, atol=1e-300)
        assert b.dx == pytest.approx(a.dx, rel=1e-14) and b.name == a.name
    write_profile_csv(csv, profiles[0], distance_unit=unit, elevation_unit=unit, digits=17)
    back = read_profile_csv(csv, unit, unit)
    np.testing.assert_allclose(back.elevation, profiles[0].elevation, rtol=1e-14, atol=1e-300)
