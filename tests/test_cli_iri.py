"""``vbictl iri``: the report, its numbers, and one-line errors with exit code 2."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from vbictl import (
    Profile,
    cli,
    continuous_iri,
    iri,
    mri,
    read_erd,
    read_profile_csv,
    write_erd,
    write_profile_csv,
)
from vbictl.units import ft, mile


@pytest.fixture(autouse=True)
def only_profiles(monkeypatch):
    # test this sub-command alone, whatever else is registered
    monkeypatch.setattr(cli, "_COMMANDS", ["iri"])


@pytest.fixture
def two_tracks(tmp_path):
    rng = np.random.default_rng(5)
    left = Profile(np.cumsum(rng.normal(0, 2e-4, 12000)), dx=0.05, name="LEFT")
    right = Profile(np.cumsum(rng.normal(0, 3e-4, 12000)), dx=0.05, name="RIGHT")
    path = tmp_path / "run.erd"
    write_erd(path, [left, right], elevation_unit="mm")
    return path


def _rows(text):
    return [line.split() for line in text.splitlines()]


def test_report_matches_library(two_tracks, capsys):
    assert cli.main(["iri", str(two_tracks), "--unit", "in/mi", "--segment", "0.1mi"]) == 0
    out = capsys.readouterr().out
    left, right = read_erd(two_tracks)
    expected = mri(left, right, unit="in/mi", segment_length=0.1 * mile)
    rows = {r[0]: r for r in _rows(out) if r and (r[0].isdigit() or r[0] == "all")}
    assert [float(v) for v in rows["all"][3:]] == pytest.approx(
        [expected.tracks["left"], expected.tracks["right"], expected.value], abs=0.006)
    assert float(rows["1"][5]) == pytest.approx(expected.segments["iri"].iloc[0], abs=0.006)
    assert float(rows["2"][1]) == pytest.approx(expected.segments["start"].iloc[1] / ft, abs=0.006)
    assert "LEFT" in out and "RIGHT" in out and "MRI" in out
    assert "*" in rows[str(len(expected.segments))][2]  # the partial last segment is marked
    assert f"* partial: the profile ends inside the last segment " \
           f"({expected.describe_segments(ft, 'ft')})" in out
    assert "segments of 528 ft and 1 partial segment of " in out


def test_continuous_and_csv(tmp_path, capsys):
    p = Profile(0.003 * np.sin(np.arange(0, 300, 0.0254) / 1.3), dx=0.0254)
    path = tmp_path / "track.csv"
    write_profile_csv(path, p)
    out_csv = tmp_path / "cont.csv"
    assert cli.main(["iri", str(path), "--continuous", "25ft", "--continuous-out",
                     str(out_csv), "--start", "10m"]) == 0
    out = capsys.readouterr().out
    overall = iri(p, start=10.0).value
    row = next(r for r in _rows(out) if r and r[0] == "all")
    assert float(row[3]) == pytest.approx(overall, abs=0.006)
    assert "Continuous IRI over 7.62 m" in out
    table = pd.read_csv(out_csv)
    assert list(table.columns) == ["station [m]", "track [m/km]"]
    first = iri(p, start=10.0).start  # the first sample at or after 10 m
    assert table["station [m]"].iloc[0] == pytest.approx(first + 0.5 * 300 * 0.0254)
    read = read_profile_csv(path)  # the profile as the command reads it back
    ref = continuous_iri(read, 25 * ft, start=10.0)
    np.testing.assert_allclose(table["track [m/km]"], ref["iri"], rtol=1e-12)
    # in US units as the printed report: stations in ft, IRI in in/mi, each named
    assert cli.main(["iri", str(path), "--continuous", "25ft", "--continuous-out",
                     str(out_csv), "--start", "10m", "--unit", "in/mi"]) == 0
    out = capsys.readouterr().out
    table = pd.read_csv(out_csv)
    assert list(table.columns) == ["station [ft]", "track [in/mi]"]
    np.testing.assert_allclose(table["station [ft]"], ref["station"] / ft, rtol=1e-12)
    peak = int(table["track [in/mi]"].to_numpy().argmax())
    assert f"{table['station [ft]'][peak]:.2f}" in out  # the report's "at (ft)"
    np.testing.assert_allclose(table["track [in/mi]"],
                               continuous_iri(read, 25 * ft, start=10.0, unit="in/mi")["iri"],
                               rtol=1e-12)


def test_whitespace_csv_and_units(tmp_path, capsys):
    path = tmp_path / "m.txt"
    x = np.arange(0, 120, 0.1)
    path.write_text("".join(f"{a:.4f} {b:.6f}\n" for a, b in zip(x, 0.002 * np.sin(x))))
    assert cli.main(["iri", str(path), "--distance-unit", "m", "--elevation-unit", "m"]) == 0
    row = next(r for r in _rows(capsys.readouterr().out) if r and r[0] == "all")
    assert float(row[3]) == pytest.approx(iri(Profile(0.002 * np.sin(x), dx=0.1)).value,
                                          abs=0.006)


def test_over_reproduces_iso_iri_file(shared_data, capsys):
    # the iso-iri convention: simulation from 0, counted after the first 100 ft
    path = shared_data / "iso-iri" / "ISO_IRI100-w2_1.csv"
    assert cli.main(["iri", str(path), "--over", "100ft:", "--unit", "in/mi"]) == 0
    row = next(r for r in _rows(capsys.readouterr().out) if r and r[0] == "all")
    assert float(row[1]) == pytest.approx(100.0) and float(row[3]) == pytest.approx(100, rel=0.01)


def test_irregular_stations_speak_in_options(tmp_path, capsys):
    # `vbictl iri profile_2.txt`: the advice is the option, not the library's resample=dx
    path = tmp_path / "irregular.txt"
    x = np.sort(np.concatenate([np.arange(0, 100, 0.25), [10.1, 50.3]]))
    path.write_text("".join(f"{a:.4f} {0.001 * np.sin(a):.6f}\n" for a in x))
    argv = ["iri", str(path), "--distance-unit", "m", "--elevation-unit", "m"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "stations are not uniform" in err and "pass --resample DX (e.g. --resample 0.25m)" in err
    assert "resample=" not in err and "\n" not in err
    assert cli.main(argv + ["--resample", "0.25"]) == 2  # the rule: the spacing needs a unit
    assert "--resample: '0.25' has no unit" in capsys.readouterr().err
    assert cli.main(argv + ["--resample", "0.25m"]) == 0


def test_sroubek_profile_2(shared_data, capsys):
    path = shared_data / "sroubek" / "profile_2.txt"
    assert cli.main(["iri", str(path), "--distance-unit", "m", "--elevation-unit", "m"]) == 2
    assert "pass --resample DX" in capsys.readouterr().err
    assert cli.main(["iri", str(path), "--distance-unit", "m", "--elevation-unit", "m",
                     "--resample", "0.25m"]) == 0


def test_erd_without_units_names_the_options(tmp_path, capsys):
    path = tmp_path / "nounits.erd"
    path.write_text("ERDFILEV2.00\n 1, 3, -1, 1, 5, 0.25, -1,\nSHORTNAML\nEND\n0\n1\n0\n")
    assert cli.main(["iri", str(path)]) == 2
    err = capsys.readouterr().err
    assert "pass --elevation-unit UNIT" in err and "elevation_unit=" not in err


@pytest.mark.parametrize("argv, fragment", [
    (["iri", "{erd}", "--over", "100ft"], "--over must be X0:X1"),
    (["iri", "{missing}"], "No such file"),
    (["iri", "{erd}", "--segment", "2parsec"], "--segment: unknown unit"),
    (["iri", "{erd}", "--segment=-1ft"], "--segment must be > 0"),
    (["iri", "{erd}", "--segment", "160"],
     "--segment: '160' has no unit; give a length with its unit, e.g. --segment 160ft"),
    (["iri", "{erd}", "--start", "10"], "--start: '10' has no unit"),
    (["iri", "{erd}", "--over", "100:"], "--over: '100' has no unit"),
    (["iri", "{erd}", "--continuous", "25"], "--continuous: '25' has no unit"),
    (["iri", "{erd}", "--segment", "0.1mph"], "--segment: '0.1mph' is not a length"),
    (["iri", "{erd}", "--start", "99mi"], "start must be in"),
    (["iri", "{erd}", "--continuous-out", "x.csv"], "needs --continuous"),
    # checked before the report: it was printed in full, then the option refused
    (["iri", "{erd}", "--continuous", "0ft"], "--continuous must be > 0"),
    (["iri", "{erd}", "--continuous", "25ft", "--continuous-out", "{missing}/x.csv"],
     "does not exist"),
    (["iri", "{bad}"], "line 2"),
    (["iri", "{erd}", "--segment", "1e-6in"], "at least the profile's spacing"),
])
def test_errors_are_one_line_exit_2(two_tracks, tmp_path, capsys, argv, fragment):
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n1,zero\n2,0\n")
    subs = {"{missing}": str(tmp_path / "nope.erd"), "{erd}": str(two_tracks), "{bad}": str(bad)}
    assert cli.main([subs.get(a, a).replace("{missing}", subs["{missing}"]) for a in argv]) == 2
    out, err = capsys.readouterr()
    err = err.strip()
    assert err.startswith("vbictl iri: error:") and "\n" not in err and fragment in err
    assert out == ""  # no half report before the error
