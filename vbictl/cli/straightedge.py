"""``vbictl straightedge FILE``: straightedge check (and grinding) of a profile file.

Only wiring: reading and writing (:mod:`vbictl.profiles.io`), computing
(:mod:`vbictl.profiles.straightedge`, :mod:`vbictl.profiles.grinding`) and printing.
"""

from __future__ import annotations

from pathlib import Path

from ..units import inch, parse_quantity
from ._common import (
    GRIND_METHODS,
    STRAIGHTEDGE_KINDS,
    UNIT_RULE,
    add_machine_arguments,
    add_profile_file_arguments,
    machine_from_args,
    out_folder,
    quantity,
    read_profile_file,
)


def register(subparsers) -> None:
    """Add the ``straightedge`` sub-command to an :mod:`argparse` sub-parser collection.

    Examples
    --------
    >>> import argparse
    >>> parser = argparse.ArgumentParser(prog="vbictl")
    >>> register(parser.add_subparsers())
    >>> args = parser.parse_args(["straightedge", "run.erd", "--length", "16ft"])
    >>> args.length, args.tolerance, args.kind, args.grind
    ('16ft', '0.125in', 'rolling', None)
    """
    p = subparsers.add_parser(
        "straightedge", help="straightedge check (e.g. 1/8 in over 10 ft) and grinding",
        description="Straightedge deviations of every track of FILE against a tolerance, with "
                    "the station ranges out of tolerance; optionally the grinding that meets "
                    "the criterion. Files ending in .erd are read as UMTRI ERD, others as "
                    "two-column CSV (distance, elevation). Exit status: 0 when every track "
                    "passes (or with --grind), 1 when one fails, 2 on bad input. " + UNIT_RULE)
    p.add_argument("file", help="profile file (.erd or CSV)")
    p.add_argument("--length", default="10ft",
                   help="straightedge length, with a unit (default 10ft)")
    p.add_argument("--tolerance", default="0.125in",
                   help="allowed deviation, with a unit (default 0.125in)")
    p.add_argument("--kind", choices=STRAIGHTEDGE_KINDS, default="rolling",
                   help="straightedge definition (default rolling)")
    p.add_argument("--grind", choices=GRIND_METHODS,
                   help="simulate grinding with this method: optimal (the least material a "
                        "grinding machine can cut), iterative (a heuristic with the machine's "
                        "cuts) or unconstrained (each sample on its own: a lower bound, not a "
                        "cuttable surface)")
    add_machine_arguments(p)
    p.add_argument("--out", metavar="FILE",
                   help="write the ground profile(s) here (.erd, or CSV for one track)")
    add_profile_file_arguments(p, out_note="; also used for --out")
    p.add_argument("--station-unit", default="ft", metavar="UNIT",
                   help="unit of the stations printed, a length unit name such as ft or m "
                        "(default ft)")
    p.set_defaults(func=run)


def _write(path: Path, profiles: list, args) -> None:
    from ..profiles.io import write_erd, write_profile_csv

    units = {"distance_unit": args.distance_unit or "in",
             "elevation_unit": args.elevation_unit or "in"}
    if path.suffix.lower() == ".erd":
        write_erd(path, profiles, **units)
    elif len(profiles) == 1:
        write_profile_csv(path, profiles[0], **units)
    else:
        raise ValueError(f"--out {path}: a CSV holds one track, the input has {len(profiles)}; "
                         f"write .erd")


def run(args) -> int:
    """Print the report; returns 0 when every track passes (or was ground), 1 otherwise."""
    from ..profiles.grinding import check_method_kind, grind
    from ..profiles.straightedge import check_straightedge

    if args.out is not None:
        out_folder(args.out)
    length = quantity(args.length, "--length", "length", positive=True)
    tolerance = quantity(args.tolerance, "--tolerance", "length", positive=True)
    station = parse_quantity("1" + args.station_unit, name="--station-unit", dimension="length")
    machine = machine_from_args(args)
    if args.out and not args.grind:
        raise ValueError("--out needs --grind (it writes the ground profile)")
    if args.max_depth and not args.grind:
        raise ValueError("--max-depth needs --grind")
    if args.grind:  # before any report is printed
        check_method_kind(args.grind, args.kind)
    profiles = read_profile_file(args.file, args)
    print(f"{args.file}: {args.kind} straightedge {length / station:g} {args.station_unit}, "
          f"tolerance {tolerance / inch:g} in")
    failed, ground = 0, []
    for k, profile in enumerate(profiles):
        name = profile.name or f"track {k + 1}"
        res = check_straightedge(profile, length, tolerance, args.kind)
        verdict = "PASS" if res.passed else f"FAIL, {len(res.violations)} range(s) out"
        print(f"{name}: {verdict}; max |deviation| {res.max_deviation / inch:.4f} in")
        for row in res.violations.itertuples():
            print(f"  {row.start / station:10.2f} to {row.end / station:10.2f} "
                  f"{args.station_unit}: {row.max_deviation / inch:+.4f} in at "
                  f"{row.station / station:.2f}")
        if args.grind:
            g = grind(profile, length, tolerance, method=args.grind, kind=args.kind,
                      machine=machine)
            passes = "" if g.passes is None else f" ({g.passes} pass(es))"
            print(f"  grinding ({args.grind}): {g.volume / inch**2:.4g} in^2 per unit width "
                  f"({g.volume:.4g} m^3/m), ground length {g.ground_length / station:.2f} "
                  f"{args.station_unit}, max depth {g.max_depth / inch:.4f} in{passes}")
            ground.append(g.profile)
        failed += not res.passed
    if args.out:
        _write(Path(args.out), ground, args)
        print(f"ground profile written to {args.out}")
    return 0 if (args.grind or failed == 0) else 1
