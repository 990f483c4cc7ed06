"""What the profile-reading sub-commands share: the file options and the reader."""

from __future__ import annotations

from pathlib import Path

from ..profiles.io import read_erd, read_profile_csv
from ..units import parse_quantity


def add_profile_file_arguments(parser, *, out_note: str = "") -> None:
    """The options saying how to read a profile file (``.erd`` or CSV).

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
    out_note : str
        Appended to the unit options' help (e.g. "; also used for --out").
    """
    parser.add_argument("--distance-unit", metavar="UNIT",
                        help="distance unit of a CSV (default in) or override of the ERD "
                             f"XUNITS{out_note}")
    parser.add_argument("--elevation-unit", metavar="UNIT",
                        help="elevation unit of a CSV (default in) or override of the ERD "
                             f"UNITSNAM{out_note}")
    parser.add_argument("--delimiter", default="auto",
                        help="CSV field separator: 'auto' (comma if the first line has one, "
                             "else whitespace), ',' or 'space'")
    parser.add_argument("--resample", metavar="DX",
                        help="resample a CSV with non-uniform stations to this spacing, "
                             "e.g. 1in (never done implicitly)")


def read_profile_file(path, args) -> list:
    """The tracks of a profile file: every ERD channel, or the one CSV profile.

    Files ending in ``.erd`` are UMTRI ERD; anything else is a two-column CSV
    (distance, elevation) in ``--distance-unit``/``--elevation-unit`` (default in).
    """
    path = Path(path)
    resample = getattr(args, "resample", None)
    if path.suffix.lower() == ".erd":
        if resample:
            raise ValueError("--resample applies to CSV files only")
        return read_erd(path, elevation_unit=args.elevation_unit,
                        distance_unit=args.distance_unit)
    dx = parse_quantity(resample, name="--resample", default_unit="m") if resample else None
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
                        help="grinding machine's bogie wheelbase (default 12ft, the least "
                             "Maryland SHA 509 allows)")
    parser.add_argument("--pass-depth", default="0.25in", metavar="D",
                        help="largest depth the machine cuts in one pass (default 0.25in)")
    parser.add_argument("--max-depth", metavar="D",
                        help="largest total depth of cut, e.g. 0.5in (default no limit)")


def machine_from_args(args):
    """The :class:`vbictl.GrindingMachine` of :func:`add_machine_arguments`' options."""
    from ..profiles.grinding import GrindingMachine

    return GrindingMachine(
        wheelbase=parse_quantity(args.wheelbase, name="--wheelbase", default_unit="ft"),
        depth_per_pass=parse_quantity(args.pass_depth, name="--pass-depth", default_unit="in"),
        max_depth=(parse_quantity(args.max_depth, name="--max-depth", default_unit="in")
                   if args.max_depth else None))
