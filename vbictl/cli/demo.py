"""``vbictl demo``: the notes' truck crossing the notes' 140 ft bridge over a generated profile."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..units import inch, lbf, mph
from ._common import UNIT_RULE, out_folder, quantity


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "demo", help="a crossing of the notes' 140 ft bridge by the notes' test truck",
        description="The study notes' 140 ft bridge (3 Hz, 2000 slinch) crossed by the test "
                    "truck (200 slinch, 3.2 Hz, 20 % damping) at 720 in/s over a seeded ISO 8608 "
                    "profile with a 100 ft approach: prints a summary and writes a figure. "
                    + UNIT_RULE)
    p.add_argument("--out", default="vbictl-demo",
                   help="folder for the figure (default %(default)s)")
    p.add_argument("--road-class", default="B", help="ISO 8608 class A-H (default %(default)s)")
    p.add_argument("--speed", default="720in/s",
                   help="vehicle speed, with a unit, e.g. 45mph (default %(default)s)")
    p.add_argument("--seed", type=int, default=2024,
                   help="random seed of the profile, a plain integer (default %(default)s)")
    p.set_defaults(func=run)


def run(args) -> int:
    from .. import examples
    from ..profiles import iso8608_profile
    from ..simulate import crossing_response

    out_folder(args.out)
    if args.seed < 0:  # numpy's own words would not name the option
        raise ValueError(f"--seed must be a non-negative integer, got {args.seed}")
    speed = quantity(args.speed, "--speed", "speed", positive=True)
    bridge = examples.notes_bridge_140ft()
    truck = examples.notes_test_truck()
    approach = examples.NOTES_APPROACH
    length = approach + bridge.length + 1.0
    profile = iso8608_profile(length, 1 * inch, road_class=args.road_class, seed=args.seed,
                              name=f"ISO 8608 class {args.road_class}, seed {args.seed}")
    rough = crossing_response(bridge, truck, profile, speed, bridge_start=approach)
    smooth = crossing_response(bridge, truck, None, speed, bridge_start=approach)
    rows = [
        ("bridge", f"140 ft, f1 = {bridge.frequencies[0]:.3f} Hz, 2000 slinch"),
        ("vehicle", f"200 slinch, f = {truck.frequencies[0]:.2f} Hz, 20 % damping"),
        ("speed", f"{speed / inch:.0f} in/s ({speed / mph:.1f} mph)"),
        ("profile", profile.name),
    ]
    width = max(len(k) for k, _ in rows)
    for key, value in rows:
        print(f"{key:<{width}}  {value}")
    print()
    header = f"{'':<28}{'rough profile':>15}{'smooth road':>15}"
    print(header)
    print("-" * len(header))
    metrics = [
        ("max deflection (in)", lambda r: r.max_displacement / inch, "{:15.4f}"),
        ("DAF (model static)", lambda r: r.daf("model"), "{:15.3f}"),
        ("DAF (beam WL^3/48EI)", lambda r: r.daf("beam"), "{:15.3f}"),
        ("DAF, notes' window", lambda r: r.daf("beam", window="notes"), "{:15.3f}"),
        ("max contact force (lbf)", lambda r: r.max_contact_force / lbf, "{:15.0f}"),
        ("max vehicle accel (in/s^2)", lambda r: r.max_vehicle_acceleration / inch, "{:15.1f}"),
        ("wheel lift-off", lambda r: "yes" if r.lift_off else "no", "{:>15}"),
    ]
    for label, get, fmt in metrics:
        print(f"{label:<28}" + fmt.format(get(rough)) + fmt.format(get(smooth)))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from ..plotting import crossing_plot

    us_units = dict(x_unit="ft", deflection_unit="in", force_unit="lbf",
                    acceleration_unit="in/s^2")
    cplt = crossing_plot(rough, label="rough profile", **us_units)
    crossing_plot(smooth, ax=cplt.axes, label="smooth road", linestyle="--", **us_units)
    path = out / "crossing.png"
    cplt.figure.savefig(path, dpi=120)
    print(f"\nfigure: {path}")
    return 0 if np.isfinite(rough.max_displacement) else 1
