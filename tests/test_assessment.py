"""``vbictl assess`` end to end: report files, summary.json against direct library calls,
bad input, and the report in headless Chromium.

The speed grids are small (two or three speeds, one or two vehicles) to keep the
module well under a minute.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import vbictl as vb
from vbictl import examples
from vbictl.assessment import builtin_vehicles, read_vehicles_csv
from vbictl.cli import main
from vbictl.units import ft, inch, lbf, mile, mph, slinch

CHROMIUM = Path("/usr/bin/chromium")
REPORT_FILES = ["report.html", "summary.json", "crossings.csv", "remedy_crossings.csv",
                "remedies.csv", "profile.png", "psd.png", "daf_speed.png", "remedies.png",
                "ground.png"]
SPEEDS = np.array([45.0, 55.0]) * mph


def _run(argv, capsys):
    rc = main(argv)
    out = capsys.readouterr()
    return rc, out.out, out.err


def _rel(a, b, rtol=1e-9):
    return np.isclose(a, b, rtol=rtol, atol=0.0)


def _quiet_batch(*args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        return vb.batch_crossings(*args, **kwargs)


def _check_roughness(track, p, bridge_start, bridge_length):
    """Roughness numbers of a summary.json track against direct calls on the profile."""
    r = vb.iri(p, segment_length=0.1 * mile)
    assert _rel(track["iri_m_per_km"], r.value)
    assert [s["iri"] for s in track["iri_segments"]] == pytest.approx(r.segments["iri"].tolist(),
                                                                      rel=1e-12)
    on_span = vb.iri(p, over=(p.start + bridge_start,
                              min(p.start + bridge_start + bridge_length, p.end))).value
    assert _rel(track["iri_sections_m_per_km"]["bridge"], on_span)
    ci = vb.continuous_iri(p, 25 * ft)
    k = int(ci["iri"].idxmax())
    assert _rel(track["continuous_iri"]["max_m_per_km"], ci["iri"][k])
    assert _rel(track["continuous_iri"]["station"], ci["station"][k])
    for se, (L, tol) in zip(track["straightedge"], [(10 * ft, inch / 8), (16 * ft, inch / 4)]):
        c = vb.check_straightedge(p, L, tol)
        assert se["passed"] == c.passed
        assert _rel(se["max_deviation"], c.max_deviation)
        assert [v["station"] for v in se["violations"]] == pytest.approx(
            c.violations["station"].tolist(), rel=1e-12)
    fit = vb.fit_iso8608(p)
    iso = track["iso8608"]
    assert _rel(iso["gd0"], fit.gd0) and _rel(iso["waviness"], fit.waviness)
    assert iso["road_class"] == fit.road_class
    assert _rel(track["critical"]["psd_at_notes_speed"],
                vb.power_at(p, bridge_frequency=3.0, speed=50 * mph), rtol=1e-6)
    lam = vb.critical_wavelength(3.0, SPEEDS)
    assert track["critical"]["wavelength_min"] == pytest.approx(lam.min(), rel=1e-6)
    assert track["critical"]["wavelength_max"] == pytest.approx(lam.max(), rel=1e-6)


def _check_crossings(summary, bridge, vehicle, road, bridge_start, until="exit"):
    """DAF rows against batch_crossings (both static references) and crossing_response."""
    rows = [r for r in summary["crossings"]]
    speeds = np.array([r["speed"] for r in rows])
    model = _quiet_batch(bridge, vehicle, road, speeds, bridge_start=bridge_start, until=until)
    beam = _quiet_batch(bridge, vehicle, road, speeds, bridge_start=bridge_start, until=until,
                        static="beam")
    assert [r["daf_model"] for r in rows] == pytest.approx(model["daf"], rel=1e-9)
    assert [r["daf_beam"] for r in rows] == pytest.approx(beam["daf"], rel=1e-9)
    assert [r["im"] for r in rows] == pytest.approx(model["daf"] - 1, rel=1e-9)
    assert [r["max_displacement"] for r in rows] == pytest.approx(model["max_displacement"],
                                                                  rel=1e-9)
    assert [r["lift_off"] for r in rows] == model["lift_off"].tolist()
    worst = max(rows, key=lambda r: r["daf"])
    assert summary["worst"]["daf"] == worst["daf"]
    assert summary["exceeds_aashto"] == (worst["daf"] - 1 > 0.33)
    # an independent single crossing (its own time grid): the same DAF to the step error
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        one = vb.crossing_response(bridge, vehicle, road, worst["speed"],
                                   bridge_start=bridge_start, until=until)
    assert one.daf("model") == pytest.approx(worst["daf_model"], rel=2e-3)
    assert one.max_contact_force == pytest.approx(worst["max_contact_force"], rel=2e-3)


def _check_files(out: Path) -> dict:
    for name in REPORT_FILES:
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == 5
    assert "src=\"http" not in html and "<script" not in html  # self-contained, no JS
    assert html.count('id="remedy-table"') == 1  # the remedy table once
    # US in, US out: every CSV column names its unit
    header = (out / "crossings.csv").read_text().splitlines()[0].split(",")
    assert "speed [mph]" in header and "max_displacement [in]" in header
    assert "max_contact_force [lbf]" in header and "daf [-]" in header
    header = (out / "remedies.csv").read_text().splitlines()[0].split(",")
    assert "volume [ft^3/ft]" in header and "max_depth [in]" in header
    assert "iri [in/mi]" in header
    return json.loads((out / "summary.json").read_text())


def _check_remedies(summary, track, target=1.33):
    """The remedies an owner can trust: machine-cut grinds, ranked, the recommendation."""
    table = [r for r in summary["remedies"] if r["track"] == track["name"]]
    kinds = [r["kind"] for r in table]
    assert kinds[0] == "none" and "bridge" in kinds and "bridge+spec" in kinds
    assert kinds.count("grind") == 2 and kinds[-1] == "bandstop"
    ranked = [r for r in table if r["rank"] is not None and r["rank"] > 0]
    assert [r["rank"] for r in ranked] == list(range(1, len(ranked) + 1))
    keys = [(not r["meets_target"], not r["meets_specs"], r["volume"]) for r in ranked]
    assert keys == sorted(keys)
    band = table[-1]
    assert band["rank"] is None and not band["recommendable"]
    crossings = [r for r in summary["remedy_crossings"] if r["track"] == track["name"]]
    for r in table:
        if r["kind"] in ("bridge", "bridge+spec") and "best achievable" not in r["remedy"]:
            # re-simulated on the ground stretch by assess's own batch: under the target
            # (HiGHS's feasibility 1e-7; the batch's grid differs from the LP's by rounding
            # of the steps: 1e-6) and no wheel lift-off
            rows = [c for c in crossings if c["remedy"] == r["remedy"]]
            assert max(c["daf"] for c in rows) <= target * (1 + 1e-6)
            assert not any(c["lift_off"] for c in rows)
            assert r["meets_target"]
    spec_grind = next(r for r in table if r["kind"] == "bridge+spec")
    if "best achievable" not in spec_grind["remedy"]:
        assert spec_grind["meets_specs"]
        assert ranked[0]["remedy"] == spec_grind["remedy"]  # the recommendation
        assert any(spec_grind["remedy"] in line and "recommended" in line
                   for line in summary["conclusion"])
    # one warning line for every lift-off
    assert sum("lift-off" in m for m in summary["warnings"]) <= 1


def test_example_end_to_end(tmp_path, capsys):
    out = tmp_path / "report"
    rc, stdout, _ = _run(["assess", "--example", "--vehicle", "test-truck",
                          "--speeds", "45mph:55mph:10mph", "--out", str(out)], capsys)
    assert rc == 0
    assert "DAF" in stdout and "report:" in stdout
    # a 300 ft profile in 0.1 mi segments: one partial segment, said as such
    segments = "1 partial segment of 299.2 ft (shorter than the 528 ft segment length)"
    assert segments in stdout and "segment(s)" not in stdout
    assert segments in (out / "report.html").read_text(encoding="utf-8")
    summary = _check_files(out)
    road = vb.iso8608_profile(300 * ft, 1 * inch, road_class="B", seed=2024)
    track = summary["tracks"][0]
    assert len(summary["crossings"]) == 2
    _check_roughness(track, road, 100 * ft, 140 * ft)
    bridge, truck = examples.notes_bridge_140ft(), examples.notes_test_truck()
    _check_crossings(summary, bridge, truck, road, 100 * ft)
    # remedies: the machine-cuttable grinding and the band-stop of the stretch driven
    stretch = road.slice(0.0, 240 * ft)
    g = vb.grind(stretch, 10 * ft, inch / 8, method="optimal")
    rem = {r["name"]: r for r in track["remedies"]}
    # the remedies' IRIs are the stretch's, which the summary names (the track's is the
    # whole profile's: 293 against 299 in/mi in the text report, unlabelled before)
    assert track["remedy_stretch"] == pytest.approx([stretch.start, stretch.end], abs=1e-12)
    assert _rel(rem["grind 1/8 in / 10 ft"]["iri_m_per_km"], vb.iri(g.profile).value,
                rtol=1e-12)
    assert rem["grind 1/8 in / 10 ft"]["passes"] == vb.DEFAULT_MACHINE.passes(g.max_depth)
    assert _rel(rem["grind 1/8 in / 10 ft"]["volume"], g.volume, rtol=1e-9)
    assert _rel(rem["grind 1/8 in / 10 ft"]["max_depth"], g.max_depth, rtol=1e-9)
    f1 = float(bridge.frequencies[0])  # 3 Hz to 1e-8
    lo, hi = (f1 / SPEEDS.max()) * 0.8, (f1 / SPEEDS.min()) * 1.2
    band = next(r for r in track["remedies"] if r["kind"] == "bandstop")
    assert band["band"] == pytest.approx([lo, hi], rel=1e-12)
    f = vb.bandstop(stretch, 2 / (lo + hi), rel_width=(hi - lo) / (hi + lo))
    cut = stretch.elevation - f.elevation
    w = np.full(cut.size, stretch.dx)
    w[[0, -1]] /= 2
    assert _rel(band["cut_volume"], w @ np.maximum(cut, 0), rtol=1e-9)
    filtered = _quiet_batch(bridge, truck, f, SPEEDS, bridge_start=100 * ft)
    table = {r["remedy"]: r for r in summary["remedies"]}
    assert _rel(table[band["name"]]["worst_daf"], filtered["daf"].max())
    # every lift-off is in the warnings, never hidden
    lifted = [r for r in summary["crossings"] + summary["remedy_crossings"] if r["lift_off"]]
    assert bool(lifted) == any("lift-off" in m for m in summary["warnings"])
    _check_remedies(summary, track)
    # the bridge-aware grind is grind_for_bridge on the stretch
    b = vb.grind_for_bridge(stretch, bridge, {"test-truck": truck}, SPEEDS,
                            bridge_start=100 * ft)
    assert _rel(rem["bridge-aware grind"]["volume"], b.volume, rtol=1e-6)


def test_i76_span3_profile_of_the_span_only(shared_data, tmp_path, capsys):
    csv = shared_data / "i76" / "I76-span3.csv"
    base = ["assess", str(csv), "--span", "140ft", "--frequency", "3Hz", "--mass", "2000slinch",
            "--speeds", "45mph,55mph", "--vehicle", "test-truck", "--vehicle", "golden-car"]
    # the issue's command as written: the file covers the span only, so the notes' 100 ft
    # approach is not on it -- a one-line error that says what to do
    rc, _, err = _run(base + ["--out", str(tmp_path / "no")], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1
    assert "needs 240.00 ft: --approach 100 ft + span 140 ft; give a shorter --approach" in err
    assert "0 starts the vehicle at the bridge entry" in err
    out = tmp_path / "i76"
    rc, _, _ = _run(base + ["--approach", "0", "--out", str(out)], capsys)
    assert rc == 0
    summary = _check_files(out)
    road = vb.read_profile_csv(csv)
    track = summary["tracks"][0]
    _check_roughness(track, road, 0.0, 140 * ft)
    # the profile stops 0.9 in short of the far support: the crossing ends at its last
    # station, and the summary says so
    assert track["crossing_end"] == pytest.approx(road.end)
    assert any("before the last axle leaves the span" in m for m in summary["warnings"])
    bridge = vb.SimplySupportedBeam.from_frequency(140 * ft, 3.0, mass=2000 * slinch)
    rows = summary["crossings"]
    for name, vehicle in [("test-truck", examples.notes_test_truck()),
                          ("golden-car", vb.GoldenCar(200 * slinch))]:
        part = dict(summary, crossings=[r for r in rows if r["vehicle"] == name])
        part["worst"] = max(part["crossings"], key=lambda r: r["daf"])
        part["exceeds_aashto"] = part["worst"]["daf"] - 1 > 0.33
        _check_crossings(part, bridge, vehicle, road, 0.0, until=road.end)
    _check_remedies(summary, track)


@pytest.mark.parametrize("argv, words", [
    ([], "PROFILE"),
    (["--example", "--span", "140ft", "--EI", "3e10Nm2"], "exactly one of"),
    (["--example", "--span", "140ft", "--EI", "3e10Nm2", "--frequency", "3Hz", "--mass", "1e5kg"],
     "exactly one of"),
    (["--example", "--vehicle", "bus"], "unknown vehicle"),
    (["--example", "--speeds", "70mph:30mph:5mph"], "--speeds"),
    (["--example", "--speeds", "fast"], "--speeds"),
    (["--example", "--approach=-5ft"], "--approach"),
    (["--example", "--span", "140ft,abc", "--frequency", "3Hz", "--mass", "1e5kg"], "--span"),
    (["no-such-file.csv", "--span", "140ft", "--frequency", "3Hz", "--mass", "1e5kg"],
     "no-such-file"),
    # the unit rule: a bare number is an error naming the option, with an example
    (["--example", "--approach", "100"],
     "--approach: '100' has no unit; give a length with its unit, e.g. --approach 100ft"),
    (["--example", "--speeds", "30:70:5"], "--speeds: '30' has no unit"),
    (["--example", "--span", "140", "--frequency", "3Hz", "--mass", "2000slinch"],
     "--span: '140' has no unit"),
    (["--example", "--span", "140ft", "--frequency", "3", "--mass", "2000slinch"],
     "--frequency: '3' has no unit; give a frequency with its unit, e.g. --frequency 3Hz"),
    (["--example", "--span", "140ft", "--EI", "34.5908e12", "--mass", "2000slinch"],
     "--EI: '34.5908e12' has no unit; give a flexural rigidity"),
    (["--example", "--dt", "0.001"], "--dt: '0.001' has no unit; give a time"),
    (["--example", "--segment-length", "528"], "--segment-length: '528' has no unit"),
    (["--example", "--wheelbase", "12"], "--wheelbase: '12' has no unit"),
    (["--example", "--approach", "3Hz"], "--approach: '3Hz' is not a length"),
    (["--example", "--speeds", "30ft:70ft:5ft"], "--speeds: '30ft' is not a speed"),
    (["--example", "--track", "left"], "ERD"),
    (["--example", "--target", "0.9"], "--target"),
    # these were once tracebacks (MemoryError) or argparse's words
    (["--example", "--speeds", "30mph:70mph:1e-9mph"], "at most 10000"),
    (["--example", "--segment-length", "1e-9ft"], "at least the profile's spacing"),
    (["--example", "--span", "140ft", "--frequency", "3Hz", "--mass", "2000slinch",
      "--modes", "100000", "--no-remedies"], "100000 mode(s)"),
    (["--example", "--span", "140ft", "--frequency", "-3Hz", "--mass", "1e5kg"],
     "--frequency must be > 0"),
    (["--example", "--target", "fast"], "--target"),
    (["--example", "--wheelbase=-3ft"], "wheelbase"),
    # the options' names, not the models' parameters (damping_ratio[0], n_modes)
    (["--example", "--damping", "1.5"], "--damping must be a damping ratio in [0, 1), got 1.5"),
    # named as the options, in the user's words (speeds must be > 0 m/s ... [20.1168, -2.2352])
    (["--example", "--speeds", "45mph,-5mph"], "--speeds must be > 0, got '-5mph'"),
    (["--example", "--speeds", "-5mph:50mph:5mph"], "--speeds must be > 0, got '-5mph'"),
    (["--example", "--span", "140ft", "--frequency", "3Hz", "--mass", "2000slinch",
      "--modes", "0"], "--modes must be >= 1, got 0"),
])
def test_bad_input_exits_2_with_one_line(argv, words, tmp_path, capsys):
    rc, _, err = _run(["assess", *argv, "--out", str(tmp_path)], capsys)
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vbictl assess: error:")
    assert words in lines[0]


def test_empty_out_is_refused(capsys):
    # --out '' once wrote the report into the working folder
    rc, _, err = _run(["assess", "--example", "--out", ""], capsys)
    assert rc == 2 and "--out must name" in err


def test_a_profile_too_short_for_the_approach_names_the_option(tmp_path, capsys):
    short = tmp_path / "short.csv"
    vb.write_profile_csv(short, vb.iso8608_profile(150 * ft, 1 * inch, road_class="B", seed=3))
    rc, _, err = _run(["assess", str(short), "--span", "140ft", "--frequency", "3Hz", "--mass",
                       "2000slinch", "--speeds", "50mph", "--no-remedies", "--out",
                       str(tmp_path / "out")], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1
    assert "needs 240.00 ft: --approach 100 ft + span 140 ft; give a shorter --approach (0" in err
    assert "bridge_start" not in err  # the library's keyword, not an option
    with pytest.raises(ValueError, match=r"approach \(bridge_start\) 100 ft"):
        vb.assess(vb.read_profile_csv(short), examples.notes_bridge_140ft(),
                  {"t": examples.notes_test_truck()}, [50 * mph], bridge_start=100 * ft,
                  remedies=False)


def test_more_than_one_span(tmp_path, capsys):
    argv = ["assess", "--example", "--span", "60ft,80ft", "--frequency", "3Hz",
            "--mass", "2000slinch", "--speeds", "50mph", "--vehicle", "test-truck",
            "--no-remedies", "--out", str(tmp_path)]
    if not hasattr(vb.bridges, "ContinuousBeam"):
        rc, _, err = _run(argv, capsys)
        assert rc == 2 and "ContinuousBeam" in err
        return
    rc, _, _ = _run(argv, capsys)
    assert rc == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["bridge"]["type"] == "ContinuousBeam"
    # the first eigenvalue of the 2 x 32-element FE model, rescaled to 3 Hz, carries about
    # eps lambda_max / lambda_1 = 1.4e-8 of rounding (tests/test_bridges.py::_rounding)
    assert summary["bridge"]["frequencies"][0] == pytest.approx(3.0, rel=1.4e-7)
    # the DAF of the governing span: the row names the midspan it was read at
    point = summary["crossings"][0]["output_point"]
    assert min(abs(point - 30 * ft), abs(point - 100 * ft)) < 1e-9


def test_vehicle_table(tmp_path, capsys):
    table = tmp_path / "fleet.csv"
    table.write_text("name,mass [slinch],frequency [Hz],damping_ratio,type\n"
                     "truck,200,3.2,0.2,\n"
                     "light,30000kg,2.5Hz,0.1,\n"
                     "car,200,,,golden-car\n")
    fleet = read_vehicles_csv(table)
    assert list(fleet) == ["truck", "light", "car"]
    assert fleet["truck"].frequencies[0] == pytest.approx(3.2)
    assert fleet["light"].mass == pytest.approx(30000.0)
    assert fleet["light"].damping_ratio == pytest.approx(0.1)
    assert isinstance(fleet["car"], vb.GoldenCar)
    bad = tmp_path / "bad.csv"
    bad.write_text("name,mass [slinch],frequency [Hz]\ntruck,200,3.2\nvan,heavy,3\n")
    rc, _, err = _run(["assess", "--example", "--vehicles", str(bad), "--out", str(tmp_path)],
                      capsys)
    assert rc == 2 and "bad.csv, line 3" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("text, where, message", [
    # lbf is a force: 77200 lbf was read as 343,403 kg (newtons taken for kilograms)
    ("name,mass [lbf],frequency [Hz]\ntruck,77200,3.2\n", "line 1, column 2 ('mass [lbf]')",
     "[lbf] is not a unit of mass; mass units: kg, slinch, slug"),
    ("name,mass [slinch],frequency [kg]\ntruck,200,3.2\n",
     "line 1, column 3 ('frequency [kg]')", "[kg] is not a unit of frequency; frequency units: Hz"),
    ("name,mass [slinch],stiffness [lbf]\ntruck,200,80852\n",
     "line 1, column 3 ('stiffness [lbf]')",
     "[lbf] is not a unit of stiffness; stiffness units: N/m, kN/m, lbf/in, lb/in, kip/in, "
     "kip/ft"),
    ("name,mass [slinch],frequency [Hz],damping_ratio [Hz]\ntruck,200,3.2,0.2\n",
     "line 1, column 4 ('damping_ratio [Hz]')",
     "damping_ratio takes no unit: a fraction of critical damping; got [Hz]"),
    # lbf/in has lbf s/in's SI factor, but it is a stiffness
    ("name,mass [slinch],stiffness [lbf/in],damping [lbf/in]\ntruck,200,80852,100\n",
     "line 1, column 4 ('damping [lbf/in]')",
     "[lbf/in] is not a unit of damping; damping units: Ns/m, kNs/m, lbfs/in, lbs/in, kips/in"),
    # two mass columns: the last one won
    ("name,mass [slinch],mass [kg],frequency [Hz]\ntruck,200,3,3.2\n",
     "line 1, column 3 ('mass [kg]')", "column 'mass' is also column 2; give each column once"),
    # a length in a mass cell was read as 60.96 kg
    ("name,mass,frequency,damping_ratio\ntruck,200ft,3.2Hz,0.2\n", "line 2",
     "mass (column 2): '200ft' is not a mass; mass units: kg, slinch, slug"),
    ("name,mass,frequency,damping_ratio\ntruck,200slinch,3.2Hz,0.2Hz\n", "line 2",
     "damping_ratio (column 4): '0.2Hz' is not a plain number; damping_ratio takes no unit"),
    # the quarter car's frequency is its own: a value given here was not used
    ("name,type,mass [slinch],frequency [Hz]\ngc,golden-car,200,9.9\n", "line 2",
     "a golden-car row takes only mass, got frequency"),
])
def test_vehicle_table_refuses_units_of_the_wrong_kind(tmp_path, text, where, message):
    table = tmp_path / "v.csv"
    table.write_text(text)
    with pytest.raises(ValueError) as exc:
        read_vehicles_csv(table)
    assert str(exc.value).startswith(f"{table}, {where}: {message}")


def test_vehicle_table_si_without_units(tmp_path):
    # A number without a unit is SI in every column. Both rows are the notes' test truck:
    # 200 slinch = 200 lbf s^2/in = 35025.367 kg, 80852 lbf/in = 14159355 N/m (3.2 Hz) and
    # c = 2 zeta sqrt(k m) = 2 * 0.2 * sqrt(14159355 * 35025.367) = 281691 N s/m, the SI
    # values printed to 8 digits (rel 1e-7).
    table = tmp_path / "si.csv"
    table.write_text("name,mass,stiffness,damping\n"
                     "si,35025.367,14159355,281691\n"
                     "us,200slinch,80852lbf/in,281691\n")
    fleet = read_vehicles_csv(table)
    assert list(fleet) == ["si", "us"]
    for truck in fleet.values():
        assert truck.mass == pytest.approx(200 * slinch, rel=1e-7)
        assert truck.stiffness == pytest.approx(80852 * lbf / inch, rel=1e-7)
        assert truck.damping == 281691.0
        assert truck.frequencies[0] == pytest.approx(3.2, rel=1e-5)
        assert truck.damping_ratio == pytest.approx(0.2, rel=1e-6)


def test_vehicle_table_damping_in_us_units(tmp_path):
    # The notes' 10.5 Hz truck: 200 slinch, 879292 lb/in, 2652.23 lbf s/in (builtin
    # 'truck-10.5hz'); 1 lbf s/in = 4.4482216 N / 0.0254 m s = 175.1268 N s/m
    table = tmp_path / "us.csv"
    table.write_text("name,mass [slinch],stiffness [lbf/in],damping [lbf*s/in]\n"
                     "t,200,879292,2652.23\nsi,200,879292,464476.6N*s/m\n")
    fleet = read_vehicles_csv(table)
    assert fleet["t"].damping == pytest.approx(2652.23 * lbf / inch, rel=1e-15)
    assert fleet["si"].damping == pytest.approx(2652.23 * lbf / inch, rel=1e-6)
    assert fleet["t"].damping == pytest.approx(
        builtin_vehicles()["truck-10.5hz"].damping, rel=1e-6)


def test_report_folder_holds_one_run(tmp_path, monkeypatch):
    # A one-track report written into a folder of a two-track one once left the stale
    # profile_2.png / psd_2.png beside it; a new report removes vbictl's files it does not
    # write (and leaves the user's own), and writes nothing when it fails part-way.
    road = vb.iso8608_profile(260 * ft, 1 * inch, road_class="A", seed=5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        two = vb.assess([road, road.scale(2.0)], examples.notes_bridge_140ft(),
                        examples.notes_test_truck(), [50 * mph], remedies=False)
        one = vb.assess(road, examples.notes_bridge_140ft(), examples.notes_test_truck(),
                        [50 * mph], remedies=False)
    two.write_report(tmp_path)
    (tmp_path / "notes.txt").write_text("mine")
    assert (tmp_path / "profile_2.png").exists()
    one.write_report(tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted(["crossings.csv", "daf_speed.png", "notes.txt", "profile.png",
                            "psd.png", "remedies.csv", "remedy_crossings.csv", "report.html",
                            "summary.json"])
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    from vbictl.plotting import _assess

    def broken(*args):  # the HTML fails after every figure has been drawn
        raise RuntimeError("disk full, say")

    monkeypatch.setattr(_assess, "_html", broken)
    with pytest.raises(RuntimeError):
        two.write_report(tmp_path)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_initial_state_option(tmp_path, capsys):
    # --initial is batch_crossings' start: on a profile of the span alone (--approach 0)
    # the notes' start at rest and the default riding the first slope give other DAFs
    road = vb.iso8608_profile(150 * ft, 1 * inch, road_class="C", seed=4)
    road = vb.Profile(road.elevation + 0.02 * road.distance / road.end, road.dx)  # a grade
    csv = tmp_path / "span.csv"
    vb.write_profile_csv(csv, road)
    # the bridge the options build (notes_bridge_140ft is its EI and mass, to 1e-8)
    bridge = vb.SimplySupportedBeam.from_frequency(140 * ft, 3.0, mass=2000 * slinch)
    truck = examples.notes_test_truck()
    dafs = {}
    for initial in ("slope", "rest"):
        out = tmp_path / initial
        rc, _, _ = _run(["assess", str(csv), "--span", "140ft", "--frequency", "3Hz", "--mass",
                         "2000slinch", "--approach", "0", "--speeds", "50mph", "--vehicle",
                         "test-truck", "--initial", initial, "--no-remedies", "--out",
                         str(out)], capsys)
        assert rc == 0
        summary = json.loads((out / "summary.json").read_text())
        assert summary["settings"]["start"] == initial
        dafs[initial] = summary["crossings"][0]["daf"]
        # the report crosses the stretch it cuts from the file, to the last axle's exit
        stretch = vb.read_profile_csv(csv).slice(0.0, 140 * ft)
        direct = _quiet_batch(bridge, truck, stretch, [50 * mph], bridge_start=0.0,
                              start=initial)
        assert dafs[initial] == pytest.approx(direct["daf"][0], rel=1e-9)
    assert abs(dafs["rest"] - dafs["slope"]) > 1e-3  # measured 1.958 and 2.107
    with pytest.raises(SystemExit) as exc:  # argparse's choices: its usage line and exit 2
        main(["assess", str(csv), "--initial", "parked"])
    assert exc.value.code == 2 and "--initial" in capsys.readouterr().err


def test_si_report_speaks_si_throughout(tmp_path, capsys):
    # --units SI once gave an SI report whose conclusion (and the printed summary) read mph,
    # in/mi, ft^3 per ft and in: now every sentence is in the units asked, the US default
    # unchanged
    from vbictl.units import kmh

    # 3 in spacing: the specification grinds' programs a ninth of 1 in's (22 s there)
    road = vb.iso8608_profile(260 * ft, 3 * inch, road_class="C", seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        a = vb.assess(road, examples.notes_bridge_140ft(), {"truck": examples.notes_test_truck()},
                      [50 * mph, 60 * mph], bridge_grinding=False)
    w, t = a.worst, a.tracks[0]
    si, us = a.conclusion("SI"), a.conclusion()
    assert f"at {w['speed'] / kmh:.0f} km/h on" in si[0] and f"at {w['speed_mph']:.0f} mph" in us[0]
    assert f"IRI {t.iri.value:.2f} m/km over the profile" in si[1]
    assert f"IRI {t.iri.value * 63.36:.0f} in/mi over the profile" in us[1]
    rec = a.recommendation()
    material = [line for line in si if "of lane width" in line]
    assert material and f"removing {rec['volume']:.3g} m^3 per m of lane width (deepest cut " \
        f"{rec['max_depth'] * 1e3:.2f} mm" in material[0]
    assert not any(" mph" in line or "in/mi" in line or "ft^3" in line for line in si)
    text = a.summary("SI")
    assert "speed km/h" in text and "max defl mm" in text and "max force kN" in text
    assert "m^3/m" in text and "bridge    42.672 m, f1" in text
    assert a.summary() == a.summary("US") and "speed mph" in a.summary()
    d = a.to_dict(units="SI")
    assert d["conclusion"] == si and d["conclusion_units"] == "SI"
    paths = a.write_report(tmp_path / "si", units="SI")
    page = (paths["report.html"]).read_text()
    assert "Units: SI" in page and "km/h on" in page and "42.672 m" in page
    assert json.loads(paths["summary.json"].read_text())["conclusion"] == si
    # the command line prints its summary in the report's units
    csv = tmp_path / "road.csv"
    vb.write_profile_csv(csv, road)
    rc, out, _ = _run(["assess", str(csv), "--span", "140ft", "--frequency", "3Hz", "--mass",
                       "2000slinch", "--speeds", "50mph", "--vehicle", "test-truck",
                       "--no-remedies", "--units", "SI", "--out", str(tmp_path / "cli")], capsys)
    assert rc == 0 and "speed km/h" in out and "80.5 km/h" not in out.split("speeds")[0]
    assert "speeds    80.5 to 80.5 km/h" in out


def test_assessment_api_without_remedies():
    road = vb.iso8608_profile(260 * ft, 1 * inch, road_class="A", seed=5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        a = vb.assess([road, road.scale(2.0)], examples.notes_bridge_140ft(),
                      {"truck": examples.notes_test_truck()}, [50 * mph], remedies=False)
    assert isinstance(a, vb.Assessment)
    # two tracks of the same name are told apart; the worst case is over both
    assert a.crossings["track"].nunique() == 2 and len(a.tracks) == 2
    assert a.worst["daf"] == a.crossings["daf"].max()
    assert a.tracks[1].iri.value == pytest.approx(2 * a.tracks[0].iri.value, rel=1e-9)
    json.dumps(a.to_dict(), allow_nan=False)
    assert a.remedy_crossings.empty


def test_vehicle_start_inside_a_longer_profile():
    road = vb.iso8608_profile(400 * ft, 1 * inch, road_class="B", seed=9)
    bridge, truck = examples.notes_bridge_140ft(), examples.notes_test_truck()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        a = vb.assess(road, bridge, truck, [50 * mph], bridge_start=50 * ft,
                      vehicle_start=120 * ft, remedies=False)
    t = a.tracks[0]
    assert t.vehicle_start == pytest.approx(120 * ft)
    assert t.bridge_station == pytest.approx(170 * ft)
    # the same crossing as on the profile cut at the vehicle start and renumbered from 0
    driven = road.slice(120 * ft, road.end)
    driven = vb.Profile(driven.elevation, driven.dx)
    direct = _quiet_batch(bridge, truck, driven, [50 * mph], bridge_start=50 * ft)
    assert a.crossings["daf"][0] == pytest.approx(direct["daf"][0], rel=1e-12)
    # roughness stays that of the whole track; the span's IRI is counted over the span
    assert t.iri.value == pytest.approx(vb.iri(road).value, rel=1e-12)
    assert t.sections["bridge"] == pytest.approx(
        vb.iri(road, over=(170 * ft, 310 * ft)).value, rel=1e-12)
    with pytest.raises(ValueError, match="vehicle_start"):
        vb.assess(road, bridge, truck, [50 * mph], vehicle_start=-1.0, remedies=False)


@pytest.mark.skipif(not CHROMIUM.exists(), reason="headless Chromium (/usr/bin/chromium) is "
                    "not installed; apt-get install chromium (.ci/run does) to run the report test")
def test_report_renders_in_headless_chromium(tmp_path, capsys):
    # The rendered page, as a reader's browser shows it: every embedded figure decoded,
    # the remedy table and the ground-surface figure there, no console error.
    sync_api = pytest.importorskip("playwright.sync_api",
                                   reason="playwright is not installed (pip install -e '.[test]')")
    out = tmp_path / "report"
    rc, _, _ = _run(["assess", "--example", "--vehicle", "test-truck", "--speeds", "50mph",
                     "--no-bridge-grinding", "--out", str(out)], capsys)
    assert rc == 0
    messages = []
    with sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(
            executable_path=str(CHROMIUM),
            args=["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run"])
        try:
            page = browser.new_page(viewport={"width": 1000, "height": 1200})
            page.on("console", lambda m: messages.append(f"{m.type}: {m.text}"))
            page.on("pageerror", lambda e: messages.append(f"pageerror: {e}"))
            page.goto((out / "report.html").as_uri(), wait_until="load")
            images = page.evaluate("Array.from(document.images).map(i => "
                                   "[i.alt, i.complete, i.naturalWidth, i.naturalHeight])")
            rows = page.locator("#remedy-table tr").all_inner_texts()
            ground = page.locator("#ground-figure").bounding_box()
            page.screenshot(path=str(tmp_path / "report.png"), full_page=True)
        finally:
            browser.close()
    assert not [m for m in messages if m.split(":")[0] in ("error", "warning", "pageerror")]
    assert len(images) == 5 and all(ok and w > 100 and h > 100 for _, ok, w, h in images)
    assert {alt for alt, *_ in images} >= {"remedies compared", "ground surfaces, example"}
    # the header, the profile as measured, two grinds and the band-stop diagnostic
    assert len(rows) == 5 and "grind 1/8 in / 10 ft" in rows[2] + rows[3]
    assert "band-stop" in rows[-1]
    assert ground is not None and ground["height"] > 300
