"""Sweep throughput in process (one core) and on a 2-worker dask LocalCluster (dask is opt-in).

A 1-mode simply supported bridge + sprung mass sweep over bridge frequency, vehicle mass
and speed on the notes' scenario with a smooth road. Prints crossings per second for both
and the scaling ratio, in one run. The cluster listens on loopback only.

Run: python benchmarks/bench_sweep.py [--cells N]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import vbictl as vb


def grid_for(cells: int) -> dict:
    side = max(2, round(cells ** (1 / 3)))
    return {"bridge_frequency": np.linspace(1.5, 6.0, side),
            "vehicle_mass": np.linspace(2e3, 4e4, side),
            "speed": np.linspace(12.0, 30.0, side)}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cells", type=int, default=4096)
    args = parser.parse_args()
    grid = grid_for(args.cells)
    n = int(np.prod([len(v) for v in grid.values()]))
    scenario = vb.Scenario()
    warm = {k: v[:2] for k, v in grid.items()}  # compiles/loads any JIT kernels first
    vb.sweep(warm, scenario, show_progress=False)
    t0 = time.perf_counter()
    local = vb.sweep(grid, scenario, chunk_size=512, show_progress=False)
    t_local = time.perf_counter() - t0
    print(f"cores on this machine: {os.cpu_count()}; cells: {n}")
    print(f"in process (1 core): {n / t_local:10.0f} crossings/s ({t_local:.2f} s)")
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("dask.distributed not installed: pip install 'vbictl[dask]'")
        return
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        for _ in range(2):  # both workers import vbictl and load its kernels
            vb.sweep(warm, scenario, chunk_size=2, client=client, show_progress=False)
        t0 = time.perf_counter()
        # default chunking with a client: about four vectorised tasks per worker
        remote = vb.sweep(grid, scenario, client=client, show_progress=False)
        t_dask = time.perf_counter() - t0
    same = bool((remote["daf"] == local["daf"]).all())
    print(f"dask, 2 workers:     {n / t_dask:10.0f} crossings/s ({t_dask:.2f} s)")
    print(f"scaling (2 workers / 1 core): {t_local / t_dask:.2f}x; identical results: {same}")


if __name__ == "__main__":
    main()
