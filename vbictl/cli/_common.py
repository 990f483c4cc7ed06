"""What the sub-commands share: the unit rule, the file options and the reader."""

from __future__ import annotations

from pathlib import Path

from ..units import parse_quantity

# The parser is built without python-control, scipy or the profile toolkit (``vbictl --help``
# stays fast): the library is imported where a sub-command runs. The option choices that
# come from the library are spelled out here; tests/test_cli_common.py checks they agree.
#: :data:`vbictl.profiles.straightedge.KINDS`
STRAIGHTEDGE_KINDS = ("rolling", "sliding", "resting")
#: :data:`vbictl.profiles.grinding.GRIND_METHODS`
GRIND_METHODS = ("optimal", "iterative", "unconstrained")
#: :data:`vbictl.profiles.roughness.IRI_INIT_OPTIONS`
IRI_INIT_OPTIONS = ("e1926", "getpi", "0.5s")
#: The names of :func:`vbictl.assessment.builtin_vehicles`
BUILTIN_VEHICLES = ("test-truck", "golden-car", "truck-2.8hz", "truck-10.5hz", "benchmark-truck")
#: The keys of :data:`vbictl.metrics.DAF_WINDOWS`
DAF_WINDOWS = ("span", "notes-0.55L", "notes-0.9L", "notes-0.5L", "notes")
#: :data:`vbictl.metrics.DAF_SENSES`
DAF_SENSES = ("down", "up", "abs")

#: The one rule for numbers on the command line, in ``vbictl --help`` and each
#: sub-command's description; every option's help says which side of it the option is.
UNIT_RULE = ("Units: every length, speed, mass, force, stiffness, frequency and time option "
             "takes a number with its unit, e.g. 140ft, 0.125in, 45mph, 3Hz, 2000slinch, "
             "587723lbf/in, 1ms; a bare number is an error (except 0, which is 0 in any "
             "unit). Counts and ratios (--modes, --damping, --stiffness-factor, --target, "
             "--seed) are plain numbers.")

#: How the command line names the library parameters that errors advise on
#: (:class:`vbictl._validation.ParameterError`): errors speak in options.
OPTION_NAMES = {"resample": "--resample DX (e.g. --resample 0.25m)",
                "elevation_unit": "--elevation-unit UNIT", "distance_unit": "--distance-unit UNIT",
                "approach": "--approach", "segment_length": "the segment length option"}


def quantity(text, option: str, dimension: str, *, positive: bool = False):
    """An option's value in SI by :data:`UNIT_RULE` (None when the option was not given).

    Parameters
    ----------
    text : str or None
        The option's text, e.g. ``"100ft"``.
    option : str
        The option, for errors, e.g. ``"--approach"``.
    dimension : str
        A key of :data:`vbictl.units.DIMENSIONS`, e.g. ``"length"``.
    positive : bool
        The value must be > 0.

    Examples
    --------
    >>> round(quantity("100ft", "--approach", "length"), 4), quantity("0", "--approach", "length")
    (30.48, 0.0)
    >>> quantity("100", "--approach", "length")
    Traceback (most recent call last):
    ...
    ValueError: --approach: '100' has no unit; give a length with its unit, e.g. --approach 100ft
    """
    if text is None:
        return None
    value = parse_quantity(text, name=option, dimension=dimension, require_unit=True)
    if positive and not value > 0:
        raise ValueError(f"{option} must be > 0, got {text!r}")
    return value


def add_profile_file_arguments(parser, *, out_note: str = "") -> None:
    """The options saying how to read a profile file (``.erd`` or CSV).

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
    out_note : str
        Appended to the unit options' help (e.g. "; also used for --out").
    """
    parser.add_argument("--distance-unit", metavar="UNIT",
                        help="distance unit of a CSV's first column, a unit name such as in, "
                             f"ft or m (default in), or override of the ERD XUNITS{out_note}")
    parser.add_argument("--elevation-unit", metavar="UNIT",
                        help="elevation unit of a CSV's second column, a unit name such as in "
                             f"or mm (default in), or override of the ERD UNITSNAM{out_note}")
    parser.add_argument("--delimiter", default="auto",
                        help="CSV field separator: 'auto' (comma if the first line has one, "
                             "else whitespace), ',' or 'space'")
    parser.add_argument("--resample", metavar="DX",
                        help="resample a CSV with non-uniform stations to this spacing, with a "
                             "unit, e.g. 1in or 0.25m (never done implicitly)")


def read_profile_file(path, args) -> list:
    """The tracks of a profile file: every ERD channel, or the one CSV profile.

    Files ending in ``.erd`` are UMTRI ERD; anything else is a two-column CSV
    (distance, elevation) in ``--distance-unit``/``--elevation-unit`` (default in).
    """
    from ..profiles.io import read_erd, read_profile_csv

    path = Path(path)
    resample = getattr(args, "resample", None)
    if path.suffix.lower() == ".erd":
        if resample:
            raise ValueError("--resample applies to CSV files only")
        return read_erd(path, elevation_unit=args.elevation_unit,
                        distance_unit=args.distance_unit)
    dx = quantity(resample, "--resample", "length", positive=True) if resample else None
    choice = getattr(args, "delimiter", "auto")
    delimiter = {"space": None}.get(choice, choice)
    if choice == "auto":
        with open(path, encoding="utf-8", errors="replace") as fh:
            first = next((ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")), "")
        delimiter = "," if "," in first else None
    return [read_profile_csv(path, args.distance_unit or "in", args.elevation_unit or "in",
                             resample=dx, delimiter=delimiter)]


def add_machine_arguments(parser) -> None:
    """The grinding machine's options (:class:`vbictl.GrindingMachine`)."""
    parser.add_argument("--wheelbase", default="12ft", metavar="L",
                        help="grinding machine's bogie wheelbase, with a unit (default 12ft, "
                             "the least Maryland SHA 509 allows)")
    parser.add_argument("--pass-depth", default="0.25in", metavar="D",
                        help="largest depth the machine cuts in one pass, with a unit (default "
                             "0.25in)")
    parser.add_argument("--max-depth", metavar="D",
                        help="largest total depth of cut, with a unit, e.g. 0.5in (default no "
                             "limit)")


def machine_from_args(args):
    """The :class:`vbictl.GrindingMachine` of :func:`add_machine_arguments`' options."""
    from ..profiles.grinding import GrindingMachine

    # named as the options (the machine names its parameters, in m)
    return GrindingMachine(
        wheelbase=quantity(args.wheelbase, "--wheelbase", "length", positive=True),
        depth_per_pass=quantity(args.pass_depth, "--pass-depth", "length", positive=True),
        max_depth=quantity(args.max_depth, "--max-depth", "length", positive=True))


def out_folder(text: str) -> str:
    """An ``--out`` value that names something (an empty one would write into the current
    folder)."""
    if not str(text).strip():
        raise ValueError(f"--out must name a folder or file, got {text!r}")
    return text
