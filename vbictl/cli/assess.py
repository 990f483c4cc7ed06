"""``vbictl assess PROFILE``: the main job -- a profile's effect on a bridge, and its remedies.

Only wiring: reading the profile and vehicles, building the bridge, calling
:func:`vbictl.assess` and writing its report (:func:`vbictl.plotting.write_assessment_report`).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..units import ft, inch
from ._common import (
    BUILTIN_VEHICLES,
    DAF_SENSES,
    DAF_WINDOWS,
    UNIT_RULE,
    add_machine_arguments,
    add_profile_file_arguments,
    machine_from_args,
    out_folder,
    quantity,
    read_profile_file,
)

#: The --example profile: seeded ISO 8608 class B (Gd(n0) = 64e-6 m^3, w = 2), 300 ft at 1 in.
EXAMPLE = {"length": 300 * ft, "dx": 1 * inch, "road_class": "B", "seed": 2024}
DEFAULT_VEHICLES = ("test-truck", "golden-car")


def register(subparsers) -> None:
    """Add the ``assess`` sub-command to an :mod:`argparse` sub-parser collection.

    Examples
    --------
    >>> import argparse
    >>> parser = argparse.ArgumentParser(prog="vbictl")
    >>> register(parser.add_subparsers())
    >>> args = parser.parse_args(["assess", "--example"])
    >>> args.example, args.speeds, args.approach, args.out
    (True, '30mph:70mph:5mph', '100ft', 'vbictl-assess')
    """
    names = ", ".join(BUILTIN_VEHICLES)
    p = subparsers.add_parser(
        "assess", help="dynamic amplification of a bridge from a measured profile, and remedies",
        description="Assess a road profile on and before a bridge: IRI, straightedge compliance, "
                    "ISO 8608 fit and PSD with the bridge-critical wavelengths, DAF and IM per "
                    "vehicle and speed against AASHTO's 33 %, and remedies ranked for the owner "
                    "(the least machine-cuttable grinding to each straightedge spec, the least "
                    "grinding that brings every DAF under --target, and a band-stop of the "
                    "critical wavelengths as a diagnostic). The vehicle "
                    "starts at the profile's first station (or --start); the bridge starts "
                    "--approach after it. Prints a summary and writes a report folder "
                    "(report.html, summary.json, crossings.csv, figures). Exit status 2 on bad "
                    "input. " + UNIT_RULE)
    p.add_argument("profile", nargs="?", metavar="PROFILE",
                   help="profile file: .erd (UMTRI ERD) or CSV (distance, elevation)")
    p.add_argument("--example", action="store_true",
                   help="use a built-in seeded ISO 8608 class B profile (300 ft at 1 in, seed "
                        "2024) and, unless bridge options are given, the notes' 140 ft bridge")
    add_profile_file_arguments(p)
    p.add_argument("--track", metavar="NAME|INDEX",
                   help="ERD channel to assess (short name or 1-based index; default all)")
    b = p.add_argument_group("bridge (one of: --EI with --mass or --mass-per-length; "
                             "--frequency with --mass or --mass-per-length; --frequency with "
                             "--midspan-stiffness)")
    b.add_argument("--span", metavar="L[,L...]",
                   help="span length(s), each with a unit, e.g. 140ft or 140ft,140ft "
                        "(continuous)")
    b.add_argument("--EI", metavar="EI",
                   help="flexural rigidity, with a unit, e.g. '34.5908e12 lbf*in^2' (quote "
                        "it for the shell) or 9.927e10Nm2")
    b.add_argument("--mass", metavar="M", help="total bridge mass, with a unit, e.g. 2000slinch")
    b.add_argument("--mass-per-length", metavar="MBAR",
                   help="mass per length, with a unit, e.g. 8200kg/m or 1.19slinch/in")
    b.add_argument("--frequency", metavar="F",
                   help="first bending frequency, with a unit, e.g. 3Hz")
    b.add_argument("--midspan-stiffness", metavar="K",
                   help="measured midspan point stiffness, with a unit, e.g. 587723lbf/in")
    b.add_argument("--calibration", choices=("beam", "mode"), default="beam",
                   help="equivalent-beam calibration with --midspan-stiffness (default beam)")
    b.add_argument("--stiffness-factor", type=float, default=1.0,
                   help="multiplies --midspan-stiffness, a plain number (the notes' 1.04, "
                        "1.12, 4.07...)")
    b.add_argument("--damping", type=float, default=0.0,
                   help="modal damping ratio, a plain number (default 0)")
    b.add_argument("--modes", type=int,
                   help="number of modes, a plain integer (default 1 per span)")
    v = p.add_argument_group("vehicles and speeds")
    v.add_argument("--vehicle", action="append", metavar="NAME",
                   help=f"built-in vehicle, repeatable: {names} (default test-truck and "
                        "golden-car)")
    v.add_argument("--vehicles", metavar="FILE.csv",
                   help="vehicle table: name, mass, frequency or stiffness, damping_ratio or "
                        "damping, optional type; units in the header, e.g. 'mass [slinch]'")
    v.add_argument("--speeds", default="30mph:70mph:5mph",
                   help="START:STOP:STEP (inclusive) or a comma list, each with a unit, e.g. "
                        "40mph,55mph (default 30mph:70mph:5mph)")
    v.add_argument("--approach", default="100ft", metavar="LENGTH",
                   help="approach length from the vehicle start to the bridge, with a unit "
                        "(default the notes' 100ft; 0 for a profile of the span only)")
    v.add_argument("--start", metavar="STATION",
                   help="profile station where the vehicle starts, with a unit, for a bridge "
                        "inside a longer profile, e.g. 2000ft (default the first station)")
    v.add_argument("--initial", choices=("slope", "rest", "equilibrium"), default="slope",
                   help="how the vehicle starts: in equilibrium riding the first slope "
                        "(default), at rest on the first elevation (the study notes' start), or "
                        "with the bridge statically deflected under it; it matters where the "
                        "profile has little or no approach (--approach 0)")
    a = p.add_argument_group("analysis")
    a.add_argument("--static", choices=("model", "beam"), default="model",
                   help="DAF static reference of the headline DAF and IM (both are reported)")
    a.add_argument("--window", choices=("full", *DAF_WINDOWS), default="full",
                   help="DAF over the whole crossing, the front axle on the span, or the "
                        "notes' windows from entry to 0.55 L (their text; 'notes'), 0.9 L "
                        "(their stored results) or 0.5 L (their later scripts)")
    a.add_argument("--sense", choices=DAF_SENSES, default="down",
                   help="DAF peak: the largest downward deflection (default), upward, or "
                        "either")
    a.add_argument("--segment-length", default="0.1mi",
                   help="IRI segment length, with a unit (default 0.1mi)")
    a.add_argument("--ciri-base", default="25ft",
                   help="continuous IRI base length, with a unit (default 25ft)")
    a.add_argument("--dt", metavar="DT",
                   help="largest time step, with a unit, e.g. 1ms (default automatic)")
    r = p.add_argument_group("remedies (grinding a machine can cut)")
    r.add_argument("--no-remedies", action="store_true", help="skip the remedies")
    r.add_argument("--no-bridge-grinding", action="store_true",
                   help="skip the bridge-aware grinds (the least grinding that brings every "
                        "DAF under --target), the slowest remedies")
    r.add_argument("--target", default="1.33", metavar="DAF",
                   help="the DAF the remedies aim under, a plain number (default 1.33 = 1 + "
                        "AASHTO's 33 %%)")
    add_machine_arguments(r)
    p.add_argument("--units", choices=("US", "SI"), default="US",
                   help="units of the printed summary, the report, figures and CSV files "
                        "(default US: ft, in, mph, lbf, in/mi; SI: m, mm, km/h, kN, m/km)")
    p.add_argument("--out", default="vbictl-assess", metavar="DIR",
                   help="report folder (default %(default)s)")
    p.set_defaults(func=run)


#: The most speeds ``--speeds`` may ask for.
MAX_SPEEDS = 10_000


def parse_speeds(text: str) -> np.ndarray:
    """``"30mph:70mph:5mph"`` (inclusive) or ``"40mph,55mph"`` -> speeds in m/s.

    Each speed carries its unit (the command line's rule).

    Examples
    --------
    >>> from vbictl.units import mph
    >>> (parse_speeds("30mph:70mph:20mph") / mph).round(6).tolist()
    [30.0, 50.0, 70.0]
    >>> (parse_speeds("720in/s") / mph).round(2).tolist()
    [40.91]
    >>> parse_speeds("30:70:20")
    Traceback (most recent call last):
    ...
    ValueError: --speeds: '30' has no unit; give a speed with its unit, e.g. --speeds 30mph
    """
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"--speeds: expected START:STOP:STEP, got {text!r}")
        lo, hi, step = (quantity(t, "--speeds", "speed", positive=True) for t in parts)
        if step <= 0 or hi < lo:
            raise ValueError(f"--speeds: need STOP >= START and STEP > 0, got {text!r}")
        count = np.floor((hi - lo) / step + 1e-9) + 1
        if count > MAX_SPEEDS:  # a unit slip (1e-9mph) would ask for 4e10 crossings
            raise ValueError(f"--speeds: {text!r} makes {count:.3g} speeds; at most "
                             f"{MAX_SPEEDS} are allowed (a larger STEP?)")
        return lo + step * np.arange(int(count))
    return np.array([quantity(t, "--speeds", "speed", positive=True) for t in text.split(",")
                     if t.strip()])


def _profiles(args) -> list:
    from ..profiles import iso8608_profile

    if args.track is not None and (args.example or not str(args.profile).lower().endswith(".erd")):
        raise ValueError("--track applies to ERD files only")
    if args.example:
        if args.profile:
            raise ValueError("give PROFILE or --example, not both")
        return [iso8608_profile(EXAMPLE["length"], EXAMPLE["dx"], road_class="B",
                                seed=EXAMPLE["seed"],
                                name="example")]
    if not args.profile:
        raise ValueError("give a PROFILE file (.erd or CSV) or --example")
    tracks = read_profile_file(args.profile, args)
    if args.track is None:
        return tracks
    names = [t.name for t in tracks]
    if args.track in names:
        return [tracks[names.index(args.track)]]
    if args.track.isdigit() and 1 <= int(args.track) <= len(tracks):
        return [tracks[int(args.track) - 1]]
    raise ValueError(f"--track: {args.track!r} is none of the channels {names} "
                     f"nor an index 1 to {len(tracks)}")


def _bridge(args):
    from .. import bridges, examples
    from ..bridges import SimplySupportedBeam

    # the options named here: the models name their own parameters (damping_ratio[0])
    if not 0.0 <= args.damping < 1.0:
        raise ValueError(f"--damping must be a damping ratio in [0, 1), got {args.damping:g}")
    if args.modes is not None and args.modes < 1:
        raise ValueError(f"--modes must be >= 1, got {args.modes}")
    given = [args.span, args.EI, args.mass, args.mass_per_length, args.frequency,
             args.midspan_stiffness, args.modes]
    if args.example and all(g is None for g in given):
        return examples.notes_bridge_140ft(damping_ratio=args.damping)
    if args.span is None:
        raise ValueError("--span is required (e.g. --span 140ft)")
    spans = [quantity(s, "--span", "length", positive=True) for s in args.span.split(",")]
    EI = quantity(args.EI, "--EI", "flexural rigidity", positive=True)
    f = quantity(args.frequency, "--frequency", "frequency", positive=True)
    mass = quantity(args.mass, "--mass", "mass", positive=True)
    mbar = quantity(args.mass_per_length, "--mass-per-length", "mass per length", positive=True)
    k = quantity(args.midspan_stiffness, "--midspan-stiffness", "stiffness", positive=True)
    if mass is not None and mbar is not None:
        raise ValueError("give --mass or --mass-per-length, not both")
    total = sum(spans)
    if mass is not None:
        mbar = mass / total
    routes = [EI is not None and mbar is not None, f is not None and mbar is not None and k is None,
              f is not None and k is not None and mbar is None]
    if sum(routes) != 1 or (EI is not None and f is not None):
        raise ValueError("the bridge needs exactly one of: --EI with --mass or "
                         "--mass-per-length; --frequency with --mass or --mass-per-length; "
                         "--frequency with --midspan-stiffness")
    modes = {} if args.modes is None else {"n_modes": args.modes}
    if len(spans) == 1:
        L = spans[0]
        if routes[0]:
            return SimplySupportedBeam(L, EI, mbar, damping_ratio=args.damping, **modes)
        if routes[1]:
            return SimplySupportedBeam.from_frequency(L, f, mass_per_length=mbar,
                                                      damping_ratio=args.damping, **modes)
        return SimplySupportedBeam.from_midspan_stiffness(
            L, f, k, calibration=args.calibration, stiffness_factor=args.stiffness_factor,
            damping_ratio=args.damping, **modes)
    continuous = getattr(bridges, "ContinuousBeam", None)
    if continuous is None:
        raise ValueError(f"--span: {len(spans)} spans need vbictl.ContinuousBeam, which this "
                         "version does not have; give one span")
    if routes[2]:  # the stiffness measured at the midspan of the longest span
        return continuous.from_midspan_stiffness(
            spans, f, k, calibration=args.calibration, stiffness_factor=args.stiffness_factor,
            damping_ratio=args.damping, **modes)
    if routes[0]:
        return continuous(spans, EI=EI, mass_per_length=mbar, damping_ratio=args.damping,
                          **modes)
    # The frequencies scale with sqrt(EI) at a fixed mass: build once, rescale EI to f.
    trial = continuous(spans, EI=1.0, mass_per_length=mbar, damping_ratio=args.damping, **modes)
    return continuous(spans, EI=(f / float(trial.frequencies[0])) ** 2, mass_per_length=mbar,
                      damping_ratio=args.damping, **modes)


def _vehicles(args) -> dict:
    from ..assessment import builtin_vehicles, read_vehicles_csv

    fleet = {}
    if args.vehicles:
        fleet.update(read_vehicles_csv(args.vehicles))
    known = builtin_vehicles()
    names = args.vehicle or ([] if args.vehicles else list(DEFAULT_VEHICLES))
    for name in names:
        if name not in known:
            raise ValueError(f"--vehicle: unknown vehicle {name!r}; built-in: "
                             f"{', '.join(known)} (or give --vehicles FILE.csv)")
        if name in fleet:
            raise ValueError(f"--vehicle: {name!r} given twice")
        fleet[name] = known[name]
    return fleet


def _target(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"--target must be a DAF (a number > 1, e.g. 1.33), got "
                         f"{text!r}") from None
    if not value > 1.0 or value == float("inf"):
        raise ValueError(f"--target must be a DAF > 1 (e.g. 1.33), got {text!r}")
    return value


def run(args) -> int:
    from ..assessment import assess
    from ..simulate import LiftOffWarning

    out_folder(args.out)
    profiles = _profiles(args)
    bridge = _bridge(args)
    fleet = _vehicles(args)
    speeds = parse_speeds(args.speeds)
    approach = quantity(args.approach, "--approach", "length")
    if approach < 0:
        raise ValueError(f"--approach must be >= 0 (0: the vehicle starts at the bridge entry), "
                         f"got {args.approach!r}")
    with warnings.catch_warnings():
        # lift-off is reported in the summary and the report, not as a Python warning
        warnings.simplefilter("ignore", LiftOffWarning)
        result = assess(profiles, bridge, fleet, speeds, bridge_start=approach,
                        static=args.static, window=None if args.window == "full" else args.window,
                        sense=args.sense,
                        segment_length=quantity(args.segment_length, "--segment-length",
                                                "length", positive=True),
                        continuous_iri_base=quantity(args.ciri_base, "--ciri-base", "length",
                                                     positive=True),
                        remedies=not args.no_remedies,
                        bridge_grinding=not args.no_bridge_grinding,
                        target=_target(args.target), machine=machine_from_args(args),
                        dt=quantity(args.dt, "--dt", "time", positive=True),
                        vehicle_start=quantity(args.start, "--start", "length"),
                        start=args.initial,
                        show_progress=None)
    print(result.summary(args.units))
    paths = result.write_report(Path(args.out), units=args.units)
    print(f"\nreport: {paths['report.html']}")
    return 0
