"""The command line's one unit rule: stated in ``vbictl --help``, in every sub-command's
description and in every option's help, and applied to every quantity option."""

from __future__ import annotations

import argparse

import pytest

from vbictl import cli
from vbictl.cli._common import UNIT_RULE

#: Options that take a physical quantity (they must say "with a unit").
QUANTITIES = {"speed", "segment", "continuous", "start", "over", "resample", "length",
              "tolerance", "wheelbase", "pass_depth", "max_depth", "span", "EI", "mass",
              "mass_per_length", "frequency", "midspan_stiffness", "speeds", "approach",
              "segment_length", "ciri_base", "dt"}
#: Options that take a count or a ratio (they must say "plain").
PLAIN = {"seed", "stiffness_factor", "damping", "modes", "target"}
#: Options that take a unit's name, a file, a choice or a flag: neither.
OTHER = {"help", "out", "road_class", "file", "profile", "continuous_out", "unit", "init",
         "no_moving_average", "distance_unit", "elevation_unit", "delimiter", "kind", "grind",
         "station_unit", "example", "track", "calibration", "vehicle", "vehicles", "static",
         "window", "sense", "no_remedies", "no_bridge_grinding", "units", "initial"}


def _subparsers():
    parser = cli.build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return parser, action.choices


def test_the_rule_is_in_the_top_level_help_and_every_description():
    parser, subs = _subparsers()
    assert UNIT_RULE in parser.description
    assert " ".join(UNIT_RULE.split()) in " ".join(parser.format_help().split())
    for name, sub in subs.items():
        assert UNIT_RULE in sub.description, name


@pytest.mark.parametrize("command", ["demo", "iri", "straightedge", "assess"])
def test_every_option_says_which_side_of_the_rule_it_is(command):
    _, subs = _subparsers()
    for action in subs[command]._actions:
        dest = action.dest
        assert dest in QUANTITIES | PLAIN | OTHER, f"{command} {dest}: classify it in this test"
        if dest in QUANTITIES:
            assert "with a unit" in action.help, f"{command} --{dest}: {action.help}"
        elif dest in PLAIN:
            assert "plain" in action.help, f"{command} --{dest}: {action.help}"


def test_defaults_follow_the_rule(tmp_path):
    """Every default of a quantity option carries its unit (or is absent)."""
    _, subs = _subparsers()
    for command, sub in subs.items():
        for action in sub._actions:
            if action.dest in QUANTITIES and action.default is not None:
                assert any(c.isalpha() for c in str(action.default)), (command, action.dest)


def test_zero_is_zero_in_any_unit(capsys):
    from vbictl.cli._common import quantity

    assert quantity("0", "--approach", "length") == 0.0
    assert quantity("0ft", "--approach", "length") == 0.0
    with pytest.raises(ValueError, match="--approach: '0.0001' has no unit"):
        quantity("0.0001", "--approach", "length")


def test_a_reader_that_leaves_is_not_bad_input(monkeypatch, capsys):
    # `vbictl straightedge f.csv | head -1` once printed "error: [Errno 32] Broken pipe" and
    # exited 2, the status the help keeps for bad input; now quietly 141 (128 + SIGPIPE),
    # stdout pointed at devnull (faked here: the test's own stdout must stay)
    import os

    from vbictl.cli import straightedge

    def leaves(args):
        raise BrokenPipeError(32, "Broken pipe")

    redirected = []
    monkeypatch.setattr(straightedge, "run", leaves)
    monkeypatch.setattr(os, "dup2", lambda fd, fd2: redirected.append(fd2))
    monkeypatch.setattr(os, "open", lambda *a: -1)
    assert cli.main(["straightedge", "x.csv"]) == 141
    assert capsys.readouterr().err == ""
