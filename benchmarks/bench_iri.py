"""IRI throughput: vbictl's IRI beside a numpy copy, its numpy backend and a per-sample loop.

Prints samples per second of, in one run on the same profiles (random-walk
tracks at the shared basic.erd's spacing, 0.2069 ft),

* ``numpy copy`` -- ``elevation.copy()`` of the same array, the memory-bound floor;
* ``vbictl.iri`` -- the whole call (checks, initial state, filter, report) with
  the compiled backend (numba) and with ``backend="numpy"``
  (:func:`scipy.signal.lfilter`), and ``vbictl.mri`` on two tracks;
* ``python loop`` -- the ASTM E1926 recursion one sample at a time
  (``x = ST @ x + PR * u``) on a half-mile stretch (it is slow), scaled per sample;

for a 10-mile and a 100-mile profile (the first fits the CPU's cache, where a copy
is fastest), with the ratios and the largest relative difference between backends.

Run: python benchmarks/bench_iri.py
"""

from __future__ import annotations

import platform
import time

import numpy as np

import vbictl as vb
from vbictl import _backend
from vbictl.profiles.roughness import iri_state_transition
from vbictl.units import ft, mile


def timed(fn, repeat=7):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def loop_iri(z, dx):
    """E1926 one sample at a time (e1926 initialisation, 250 mm moving average)."""
    st, pr = iri_state_transition(dx)
    k = max(1, round(0.25 / dx))
    a = round(11.0 / dx)
    s = (z[a] - z[0]) / 11.0
    x = np.array([s, 0.0, s, 0.0])
    total = 0.0
    n = len(z) - k
    for i in range(n):
        x = st @ x + pr * ((z[i + k] - z[i]) / (k * dx))
        total += abs(x[2] - x[0])
    return total / n * 1000


def rates(miles, dx, rng):
    n = int(miles * mile / dx)
    left = vb.Profile(np.cumsum(rng.normal(0.0, 2e-4, n)), dx)
    right = vb.Profile(np.cumsum(rng.normal(0.0, 2e-4, n)), dx)
    fast = _backend.resolve_backend("auto")
    vb.iri(left.slice(None, left.start + 2 * mile))  # compile / load the kernel
    t_copy, _ = timed(lambda: left.elevation.copy(), repeat=30)
    t_fast, a = timed(lambda: vb.iri(left, backend=fast))
    t_numpy, b = timed(lambda: vb.iri(left, backend="numpy"), repeat=3)
    t_mri, _ = timed(lambda: vb.mri(left, right, backend=fast))
    diff = abs(a.value - b.value) / b.value
    return n, {"numpy copy": n / t_copy, f"vbictl.iri ({fast})": n / t_fast,
               "vbictl.iri (numpy)": n / t_numpy, f"vbictl.mri ({fast}, 2 tracks)": 2 * n / t_mri
               }, diff, a.value


def main():
    dx = 0.2069167 * ft
    rng = np.random.default_rng(0)
    short = vb.Profile(np.cumsum(rng.normal(0.0, 2e-4, int(0.5 * mile / dx))), dx)
    t_loop, loop_value = timed(lambda: loop_iri(short.elevation, dx), repeat=1)
    loop_rate = len(short) / t_loop
    loop_diff = abs(loop_value - vb.iri(short).value) / loop_value
    print(f"machine: {platform.processor() or platform.machine()}, numpy {np.__version__}; "
          f"python loop: {loop_rate:.3e} samples/s, vs vbictl {loop_diff:.1e} relative")
    for miles in (10, 100):
        n, rate, diff, value = rates(miles, dx, rng)
        print(f"\n{miles} mi: {n} samples per track at dx = {dx:.5f} m; IRI {value:.4f} m/km, "
              f"backends differ by {diff:.1e}")
        print(f"{'':<34}{'samples/s':>12}{'vs copy':>10}{'vs loop':>10}")
        for name, r in rate.items():
            print(f"{name:<34}{r:>12.3e}{r / rate['numpy copy']:>10.2f}{r / loop_rate:>10.0f}")


if __name__ == "__main__":
    main()
