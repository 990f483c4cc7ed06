"""The ``vbictl`` command: each sub-command lives in its own module and only wires.

A sub-command module defines ``register(subparsers)``, which adds its parser
and sets ``func`` to a function ``(args) -> int``. Bad input raises
:class:`ValueError`, :class:`TypeError` or :class:`OSError`; :func:`main`
turns those into a one-line message and exit code 2, naming options, not library keywords.
Every sub-command follows one unit rule (:data:`vbictl.cli._common.UNIT_RULE`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys

from .._validation import ParameterError
from ._common import OPTION_NAMES, UNIT_RULE

# Sub-command modules, in the order they appear in ``vbictl --help``.
_COMMANDS = ["demo", "iri", "straightedge", "assess", "warmup"]


#: A value that starts with a minus and a digit is a (negative) value, not an option:
#: ``--frequency -3Hz`` then reaches the option's own check ("must be > 0") instead of
#: argparse's "expected one argument" (its default takes only bare numbers for values).
_NEGATIVE = re.compile(r"^-\.?\d")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="vbictl",
        description=f"Vehicle-bridge interaction and road-profile analysis. {UNIT_RULE}")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in _COMMANDS:
        importlib.import_module(f"vbictl.cli.{name}").register(sub)
    for p in [parser, *sub.choices.values()]:
        p._negative_number_matcher = _NEGATIVE
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:
        # the reader left (`vbictl straightedge f.csv | head`): not bad input, and nothing
        # more to say; stdout pointed at devnull so that the interpreter's final flush
        # does not raise again (Python docs, "Note on SIGPIPE")
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError, AttributeError):  # a stdout that is no file (a notebook)
            pass
        return 141  # 128 + SIGPIPE, what a shell reports for a reader that left
    except (ValueError, TypeError, OSError) as exc:
        if isinstance(exc, ParameterError):  # advice in options, not library keywords
            exc = exc.reworded(**OPTION_NAMES)
        print(f"vbictl {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
