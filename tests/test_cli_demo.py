"""The README's main-job command, `vbictl demo`."""

import re

import pytest

import vbictl as vb
from vbictl import examples
from vbictl.cli import main
from vbictl.units import inch


def test_demo_prints_summary_and_writes_figure(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--seed", "7"]) == 0
    out = capsys.readouterr().out
    assert (tmp_path / "crossing.png").stat().st_size > 10_000
    # the printed DAF is the library's, for the same seeded profile
    bridge, truck = examples.notes_bridge_140ft(), examples.notes_test_truck()
    profile = vb.iso8608_profile(examples.NOTES_APPROACH + bridge.length + 1.0, 1 * inch,
                                 road_class="B", seed=7)
    resp = vb.crossing_response(bridge, truck, profile, examples.NOTES_SPEED,
                                bridge_start=examples.NOTES_APPROACH)
    printed = re.search(r"DAF \(model static\)\s+([\d.]+)\s+([\d.]+)", out)
    assert float(printed.group(1)) == pytest.approx(resp.daf("model"), abs=5e-4)
    # the smooth-road column: one mode, 20 % damped truck at alpha = 0.07, near 1
    assert 0.99 < float(printed.group(2)) < 1.05


def test_demo_bad_input_exits_2(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--road-class", "Q"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("vbictl demo: error:") and "road_class" in err
    assert main(["demo", "--out", str(tmp_path), "--speed", "fast"]) == 2
    assert "--speed" in capsys.readouterr().err
    # the unit rule: a bare speed is refused, naming the option and showing a unit
    assert main(["demo", "--out", str(tmp_path), "--speed", "720"]) == 2
    assert "--speed: '720' has no unit; give a speed with its unit, e.g. --speed 720mph" \
        in capsys.readouterr().err
    # once: a negative seed named no option; an empty --out wrote into the working folder
    assert main(["demo", "--out", str(tmp_path), "--seed", "-1"]) == 2
    assert "--seed must be a non-negative integer" in capsys.readouterr().err
    assert main(["demo", "--out", ""]) == 2
    assert "--out must name" in capsys.readouterr().err
