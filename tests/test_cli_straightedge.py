"""``vbictl straightedge``: report, exit codes, grinding output."""

from __future__ import annotations

import numpy as np
import pytest

import vbictl as vb
from vbictl.cli import main
from vbictl.profiles.io import read_erd, read_profile_csv, write_erd, write_profile_csv
from vbictl.units import ft, inch


@pytest.fixture
def bumpy_csv(tmp_path):
    z = np.zeros(int(40 * ft / inch) + 1)
    z[200:203] = 0.25 * inch  # a 1/4 in bump at 200 in = 16.67 ft
    path = tmp_path / "bumpy.csv"
    write_profile_csv(path, vb.Profile(z, dx=inch))
    return path


def test_report_and_fail_exit_code(bumpy_csv, capsys):
    assert main(["straightedge", str(bumpy_csv)]) == 1
    out = capsys.readouterr().out
    assert "rolling straightedge 10 ft, tolerance 0.125 in" in out
    assert "FAIL, 1 range(s) out" in out
    assert "16.67 to      16.83 ft: -0.2500 in" in out


def test_pass_exit_code(tmp_path, capsys):
    path = tmp_path / "flat.csv"
    write_profile_csv(path, vb.Profile(np.linspace(0, 1.0, 500) * inch, dx=inch))
    assert main(["straightedge", str(path), "--tolerance", "0.0625in"]) == 0
    assert "PASS" in capsys.readouterr().out


@pytest.mark.parametrize("method", ["optimal", "iterative"])
def test_grind_writes_passing_profile(bumpy_csv, tmp_path, capsys, method):
    out = tmp_path / "ground.csv"
    code = main(["straightedge", str(bumpy_csv), "--grind", method, "--out", str(out)])
    assert code == 0
    text = capsys.readouterr().out
    assert f"grinding ({method})" in text and "ground profile written" in text
    ground = read_profile_csv(out)
    original = read_profile_csv(bumpy_csv)
    assert vb.check_straightedge(ground, 10 * ft, inch / 8).passed
    assert np.all(ground.elevation <= original.elevation + 1e-12)


def test_erd_tracks_round_trip(tmp_path, capsys):
    rng = np.random.default_rng(2)
    tracks = [vb.Profile(np.cumsum(rng.normal(0, 2e-4, 600)), dx=inch, name=n) for n in "LR"]
    src, dst = tmp_path / "run.erd", tmp_path / "ground.erd"
    write_erd(src, tracks, elevation_unit="in", distance_unit="in")
    assert main(["straightedge", str(src), "--grind", "optimal", "--out", str(dst)]) == 0
    out = capsys.readouterr().out
    assert out.count("grinding (optimal)") == 2
    ground = read_erd(dst)
    assert [p.name for p in ground] == ["L", "R"]
    assert all(vb.check_straightedge(p, 10 * ft, inch / 8).passed for p in ground)
    # several tracks cannot go to one CSV
    assert main(["straightedge", str(src), "--grind", "optimal", "--out",
                 str(tmp_path / "x.csv")]) == 2


@pytest.mark.parametrize("argv, message", [
    (["--length", "10parsec"], "--length: unknown unit"),
    (["--tolerance=-1in"], "tolerance must be > 0"),
    (["--out", "x.csv"], "--out needs --grind"),
    (["--length", "1000ft"], "longer than the profile"),
    # the unit rule: bare lengths are refused, naming the option, with an example
    (["--length", "10"], "--length: '10' has no unit; give a length with its unit, e.g. "
                         "--length 10ft"),
    (["--tolerance", "0.125"], "--tolerance: '0.125' has no unit"),
    (["--grind", "optimal", "--pass-depth", "0.25"], "--pass-depth: '0.25' has no unit"),
    (["--station-unit", "Hz"], "--station-unit: '1Hz' is not a length"),
    (["--grind", "optimal", "--max-depth=-1in"], "--max-depth must be > 0, got '-1in'"),
])
def test_bad_input_exit_2(bumpy_csv, capsys, argv, message):
    assert main(["straightedge", str(bumpy_csv), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_grind_kind_refused_before_the_report(bumpy_csv, capsys):
    # the linear programmes cannot take a resting edge: said before any report (the
    # report had been printed, then the grinding refused)
    assert main(["straightedge", str(bumpy_csv), "--kind", "resting", "--grind",
                 "optimal"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "supports kind='rolling' or 'sliding'" in err


def test_missing_file_exit_2(tmp_path, capsys):
    assert main(["straightedge", str(tmp_path / "nope.csv")]) == 2
    assert "nope.csv" in capsys.readouterr().err


def test_i76_span(shared_data, capsys):
    # The notes' "real profile, I76 span 3" fails 1/8 in over 10 ft; grinding fixes it.
    path = shared_data / "i76" / "I76-span3.csv"
    assert main(["straightedge", str(path)]) == 1
    assert main(["straightedge", str(path), "--grind", "optimal"]) == 0
    assert "max depth" in capsys.readouterr().out
