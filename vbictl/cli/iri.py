"""``vbictl iri FILE``: a ProVAL-style ride-quality report of a profile file.

Only wiring: reading (:mod:`vbictl.profiles.io`), computing
(:mod:`vbictl.profiles.roughness`) and printing.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ..units import ft
from ._common import (
    IRI_INIT_OPTIONS,
    UNIT_RULE,
    add_profile_file_arguments,
    quantity,
    read_profile_file,
)


def register(subparsers) -> None:
    """Add the ``iri`` sub-command to an :mod:`argparse` sub-parser collection.

    Examples
    --------
    >>> import argparse
    >>> parser = argparse.ArgumentParser(prog="vbictl")
    >>> register(parser.add_subparsers())
    >>> args = parser.parse_args(["iri", "run.erd", "--segment", "0.1mi", "--unit", "in/mi"])
    >>> args.segment, args.unit, args.init
    ('0.1mi', 'in/mi', 'e1926')
    """
    p = subparsers.add_parser(
        "iri", help="IRI report (per track, MRI, segments) of an ERD or CSV profile file",
        description="IRI (ASTM E1926) of every track of FILE: overall, per fixed-length segment "
                    "and as continuous IRI. Files ending in .erd are read as UMTRI ERD, others "
                    "as two-column CSV (distance, elevation). " + UNIT_RULE)
    p.add_argument("file", help="profile file (.erd or CSV)")
    p.add_argument("--segment", metavar="LENGTH",
                   help="report segments of this length, with a unit, e.g. 0.1mi")
    p.add_argument("--continuous", metavar="LENGTH",
                   help="continuous IRI over this base length, with a unit, e.g. 25ft")
    p.add_argument("--continuous-out", metavar="CSV",
                   help="write the continuous IRI of every track to this CSV file")
    p.add_argument("--unit", choices=["m/km", "in/mi"], default="m/km", help="IRI unit")
    p.add_argument("--start", metavar="STATION",
                   help="station where the simulation starts, with a unit, e.g. 100ft "
                        "(default: the first sample)")
    p.add_argument("--over", metavar="X0:X1",
                   help="count only stations X0 to X1, each with a unit (X1 may be left out: "
                        "the end), the simulation still starting at --start, e.g. 100ft:")
    p.add_argument("--init", choices=IRI_INIT_OPTIONS, default="e1926",
                   help="initialisation of the quarter car (default e1926)")
    p.add_argument("--no-moving-average", action="store_true",
                   help="skip the 250 mm moving average (pre-filtered profiles)")
    add_profile_file_arguments(p)
    p.set_defaults(func=run)


def _table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]

    def line(cells):
        return "  ".join(c.rjust(w) for c, w in zip(cells, widths))

    return "\n".join([line(header), line(["-" * w for w in widths])] + [line(r) for r in rows])


def run(args: argparse.Namespace) -> int:
    """Print the report for parsed arguments; returns the exit code (0).

    Examples
    --------
    >>> import argparse, os, tempfile
    >>> import numpy as np
    >>> from vbictl import Profile, write_profile_csv
    >>> path = os.path.join(tempfile.mkdtemp(), "flat.csv")
    >>> write_profile_csv(path, Profile(np.zeros(2000), dx=0.0254))
    >>> parser = argparse.ArgumentParser(prog="vbictl")
    >>> register(parser.add_subparsers())
    >>> run(parser.parse_args(["iri", path]))  # doctest: +ELLIPSIS
    File: ...
      all       0.00    50.55  0.00
    0
    """
    from ..profiles.roughness import continuous_iri, iri, mri

    tracks = read_profile_file(args.file, args)
    options = {"init": args.init, "moving_average": not args.no_moving_average,
               "unit": args.unit}
    if args.start is not None:
        options["start"] = quantity(args.start, "--start", "length")
    if args.over is not None:
        lo, sep, hi = args.over.partition(":")
        if not sep:
            raise ValueError(f"--over must be X0:X1 or X0: (e.g. 100ft:), got {args.over!r}")
        options["over"] = (quantity(lo, "--over", "length"),
                           quantity(hi, "--over", "length") if hi.strip() else tracks[0].end)
    segment = quantity(args.segment, "--segment", "length", positive=True)
    # the continuous options checked before any report is printed
    base_length = (quantity(args.continuous, "--continuous", "length", positive=True)
                   if args.continuous else None)
    if args.continuous_out and not args.continuous:
        raise ValueError("--continuous-out needs --continuous LENGTH")
    if args.continuous_out and not Path(args.continuous_out).resolve().parent.is_dir():
        raise ValueError(f"--continuous-out: the folder of {args.continuous_out!r} does not "
                         "exist")
    # stations in feet for a US customary report, metres otherwise
    sunit, sscale = ("ft", ft) if args.unit == "in/mi" else ("m", 1.0)
    names = [t.name or f"track {i + 1}" for i, t in enumerate(tracks)]
    results = [iri(t, segment_length=segment, **options) for t in tracks]
    both = mri(*tracks, segment_length=segment, **options) if len(tracks) == 2 else None

    first = tracks[0]
    base = results[0].base
    print(f"File:   {args.file}")
    print(f"Tracks: {', '.join(names)}; {len(first)} samples at dx = {first.dx:.6g} m "
          f"({first.dx / ft:.6g} ft)")
    smoothing = (f"250 mm moving average ({base} sample{'s' if base > 1 else ''})"
                 if options["moving_average"] else "no moving average")
    print(f"IRI:    ASTM E1926 golden car at 80 km/h, init {args.init}, {smoothing}")
    print()
    header = ["segment", f"start ({sunit})", f"end ({sunit})"] + names + (["MRI"] if both else [])
    rows = []

    def row(label, start, end, values, mark=""):
        return [label, f"{start / sscale:.2f}", f"{end / sscale:.2f}{mark}"] \
            + [f"{v:.2f}" for v in values]

    if segment is not None:
        for k in range(len(results[0].segments)):
            seg = results[0].segments.iloc[k]
            values = [r.segments.iloc[k].iri for r in results]
            values += [both.segments.iloc[k].iri] if both else []
            rows.append(row(str(k + 1), seg.start, seg.end, values, "*" if seg.partial else ""))
    values = [r.value for r in results] + ([both.value] if both else [])
    rows.append(row("all", results[0].counted_from, results[0].end, values))
    print(f"IRI ({args.unit})")
    print(_table(header, rows))
    if segment is not None and results[0].segments["partial"].any():
        print(f"* partial: the profile ends inside the last segment "
              f"({results[0].describe_segments(sscale, sunit)})")

    if args.continuous:
        cont = {k: v for k, v in options.items() if k != "over"}
        frames = [continuous_iri(t, base_length, **cont) for t in tracks]
        print()
        print(f"Continuous IRI over {base_length / sscale:.4g} {sunit} ({args.unit})")
        crow = []
        for name, df in zip(names, frames):
            peak = int(np.argmax(df["iri"].to_numpy()))
            crow.append([name, f"{df['iri'].max():.2f}", f"{df['station'].iloc[peak] / sscale:.2f}",
                         f"{df['iri'].mean():.2f}"])
        print(_table(["track", "max", f"at ({sunit})", "mean"], crow))
        if args.continuous_out:
            # the printed report's units, named in each header as assess's CSV files do
            # (the stations had been written in m under a report in ft)
            out = frames[0][["station"]].rename(columns={"station": f"station [{sunit}]"})
            out /= sscale
            for name, df in zip(names, frames):
                out[f"{name} [{args.unit}]"] = df["iri"].to_numpy()
            out.to_csv(args.continuous_out, index=False)
            print(f"written: {args.continuous_out}")
    return 0
