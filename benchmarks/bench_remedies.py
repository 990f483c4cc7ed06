"""Remedies: machine-cuttable grinding and the bridge-aware grind, timed with their LP sizes.

Rows (each against a baseline run in this process):

grind       ``grind(method="optimal")`` of the ``vbictl assess --example`` stretch (2,881
            stations at 1 in) to 1/8 in / 10 ft: HiGHS through ``highspy``, warm-started
            between constraint-generation rounds, against the same rounds through
            ``scipy.optimize.linprog`` (HiGHS restarted from scratch each round); the
            surface's largest slope against the unconstrained grind's.
bridge      ``grind_for_bridge`` on the same stretch, the notes' 140 ft bridge, the test
            truck and the golden car at 30, 40, 50, 60 and 70 mph (10 crossings, DAF
            target 1.33, no lift-off): its time, LP size and rounds against assembling
            the response matrix by unit bumps (one crossing per station and case, as the
            fast batch engine runs them, summary only -- a lower bound, since the LP needs
            every node's response -- extrapolated from 64 bumps per case).

Run: ``python benchmarks/bench_remedies.py`` (about a minute) or as the ``remedies`` row
of ``benchmarks/run_all.py``.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

import vbictl as vb
from vbictl import examples
from vbictl.profiles import grinding
from vbictl.units import ft, inch, mph, slinch


def _row(name, baseline, vbictl, ratio, accuracy, target, met):
    return {"name": name, "baseline": baseline, "vbictl": vbictl, "ratio": ratio,
            "accuracy": accuracy, "target": target, "met": met}


def _stretch():
    road = vb.iso8608_profile(300 * ft, 1 * inch, road_class="B", seed=2024, name="example")
    return road.slice(0.0, 240 * ft)


def _linprog_rounds(profile, constraints, refine, scale):
    """The same least-material program by scipy's linprog, restarted each round."""
    from scipy import sparse
    from scipy.optimize import linprog

    n = len(profile)
    cost = grinding._trapezoid(n, profile.dx) / profile.dx
    blocks = [grinding._normalised(sparse.csr_matrix(A) * scale, b) for A, b in constraints]
    for rounds in range(1, 1000):
        a_ub = sparse.vstack([a for a, _ in blocks], format="csr")
        b_ub = np.concatenate([b for _, b in blocks])
        res = linprog(cost, A_ub=a_ub, b_ub=b_ub, bounds=(0, None), method="highs")
        depth = np.maximum(res.x, 0.0) * scale
        new = refine(depth)
        if not new:
            return depth, rounds
        blocks += [grinding._normalised(sparse.csr_matrix(A) * scale, b) for A, b in new]
    raise RuntimeError("no convergence")


def bench_grind(stretch):
    tol = inch / 8
    t0 = time.perf_counter()
    g = vb.grind(stretch, 10 * ft, tol)
    fast = time.perf_counter() - t0
    rows, refine = grinding.straightedge_constraints(stretch, 10 * ft, tol)
    extra = [vb.DEFAULT_MACHINE.lp_constraints(stretch),
             grinding.never_rougher_constraints(stretch)]
    rows += [c for part, _ in extra for c in part]
    refine = grinding._chain(refine, *(r for _, r in extra))
    t0 = time.perf_counter()
    depth, rounds = _linprog_rounds(stretch, rows, refine, tol)
    slow = time.perf_counter() - t0
    free = vb.grind(stretch, 10 * ft, tol, method="unconstrained")
    steep = {k: np.abs(np.diff(p.elevation)).max() / stretch.dx
             for k, p in (("road", stretch), ("machine", g.profile), ("free", free.profile))}
    return [_row("grind 1/8 in / 10 ft, machine-cuttable (2,881 st.)",
                 f"linprog, cold rounds {slow:.2f} s", f"highspy warm {fast:.2f} s",
                 slow / fast,
                 f"volumes agree to {abs(g.volume / np.trapezoid(depth, dx=stretch.dx) - 1):.0e}",
                 "faster than cold restarts", fast < slow),
            _row("  largest slope of the ground surface", f"unconstrained {steep['free']:.3f}",
                 f"machine {steep['machine']:.3f}", np.nan,
                 f"road {steep['road']:.3f}; IRI {vb.iri(stretch).value:.2f} -> "
                 f"{vb.iri(g.profile).value:.2f} m/km", "not above the road's",
                 steep["machine"] <= steep["road"] * (1 + 1e-9))]


def bench_bridge(stretch, quick=False):
    bridge = examples.notes_bridge_140ft()
    fleet = {"test-truck": examples.notes_test_truck(), "golden-car": vb.GoldenCar(200 * slinch)}
    speeds = np.array([30.0, 40.0, 50.0, 60.0, 70.0]) * mph
    t0 = time.perf_counter()
    res = vb.grind_for_bridge(stretch, bridge, fleet, speeds, bridge_start=100 * ft)
    seconds = time.perf_counter() - t0
    # the unit-bump baseline: a batch of bumps per case on the fast engine
    bumps = 16 if quick else 64
    stations = np.linspace(1, len(stretch) - 2, bumps).astype(int)
    profiles = []
    for i in stations:
        z = stretch.elevation.copy()
        z[i] += 1e-3
        profiles.append(vb.Profile(z, stretch.dx))
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        for veh in fleet.values():
            for v in speeds:
                vb.batch_crossings(bridge, veh, profiles, np.full(bumps, v),
                                   bridge_start=100 * ft)
    per_bump = (time.perf_counter() - t0) / (bumps * len(fleet) * speeds.size)
    baseline = per_bump * len(stretch) * len(fleet) * speeds.size
    lp = res.lp
    return [_row("bridge-aware grind, example, 2 veh. x 5 speeds",
                 f"unit bumps >= {baseline:.0f} s (extrap.)", f"{seconds:.1f} s",
                 baseline / seconds,
                 f"LP vs re-simulation {res.lp_difference:.0e}", "well under a minute",
                 seconds < 60),
            _row(f"  LP {lp['variables']} variables, {lp['rows']} rows, {lp['nonzeros']} nnz",
                 f"worst DAF {res.cases['daf_original'].max():.3f}",
                 f"{res.worst_daf:.3f} in {lp['rounds']} rounds", np.nan,
                 f"{res.volume / ft ** 2:.3g} ft3/ft, max cut {res.max_depth / inch:.2f} in",
                 "DAF <= 1.33, no lift-off",
                 bool(res.worst_daf <= 1.33 * (1 + 1e-6) and not res.cases["lift_off"].any()))]


def bench_remedies(quick=False):
    """Rows of ``benchmarks/run_all.py`` (module docstring)."""
    stretch = _stretch()
    return bench_grind(stretch) + bench_bridge(stretch, quick)


def main():
    rows = bench_remedies()
    for r in rows:
        ratio = "" if np.isnan(r["ratio"]) else f"{r['ratio']:.3g}x"
        print(f"{r['name']:<52} | {r['baseline']:<34} | {r['vbictl']:<28} | {ratio:>8} | "
              f"{r['accuracy']:<40} | {r['target']} | {'yes' if r['met'] else 'no'}")


if __name__ == "__main__":
    main()
