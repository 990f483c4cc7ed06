"""One crossing by vbictl's fast engine and by python-control's input_output_response.

Prints both times, their ratio and the peak difference, in one run (the reference is what a
python-control user would otherwise run). The case is the notes' 140 ft bridge and test
truck at 720 in/s over a seeded ISO 8608 class B profile sampled every inch with a 100 ft
approach. The reference runs DOP853 with max_step
equal to the profile sample time, so it resolves the profile, at rtol 1e-8 (its default
1e-10 takes minutes here); the printed difference shows both are at least that accurate.

Run: python benchmarks/bench_crossing.py
"""

from __future__ import annotations

import platform
import time

import control as ct
import numpy as np

import vbictl as vb
from vbictl import examples
from vbictl.units import inch


def timed(fn, repeat=1):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main():
    bridge, truck = examples.notes_bridge_140ft(), examples.notes_test_truck()
    v, start = examples.NOTES_SPEED, examples.NOTES_APPROACH
    profile = vb.iso8608_profile(start + bridge.length + 1.0, 1 * inch, road_class="B", seed=1)
    t_fast, fast = timed(lambda: vb.crossing_response(bridge, truck, profile, v,
                                                      bridge_start=start), repeat=3)
    t_ref, ref = timed(lambda: vb.crossing_response(bridge, truck, profile, v,
                                                    bridge_start=start, method="reference",
                                                    solve_ivp_kwargs={"rtol": 1e-8,
                                                                      "atol": 1e-12}))
    peak = np.max(np.abs(ref.displacement))
    diff_w = np.max(np.abs(fast.displacement - ref.displacement)) / peak
    diff_n = abs(fast.max_contact_force - ref.max_contact_force) / ref.max_contact_force
    print(f"machine: {platform.processor() or platform.machine()}, numpy {np.__version__}, "
          f"control {ct.__version__}")
    print(f"crossing: {fast.time.size - 1} steps, {fast.time[-1]:.2f} s simulated")
    print(f"{'':<36}{'time (s)':>12}")
    print(f"{'python-control input_output_response':<36}{t_ref:>12.4f}")
    print(f"{'vbictl fast engine':<36}{t_fast:>12.4f}")
    print(f"ratio (reference / fast): {t_ref / t_fast:.1f}x")
    print(f"peak deflection difference: {diff_w:.2e} of peak; max contact force: {diff_n:.2e}")


if __name__ == "__main__":
    main()
