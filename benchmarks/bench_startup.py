"""Start-up: ``import vbictl`` and ``vbictl --help`` against ``python -c "import control"``.

Each command runs in a fresh interpreter (wall time, best of 5, after one untimed run that
warms the operating system's file cache); the ratio is to ``import control``, the least a
python-control toolbox could cost if it loaded its dependencies at import. The
targets (``vbictl --help`` once took 5 s): ``vbictl --help`` under 1 s, and
``import vbictl`` not loading the studies layer (xarray) or plotting (matplotlib) until
they are used.

Run: ``python benchmarks/bench_startup.py`` (about 30 s), or the ``startup`` row of
``benchmarks/run_all.py``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time


def _best(cmd, repeat=5) -> float:
    subprocess.run(cmd, capture_output=True, check=True)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        best = min(best, time.perf_counter() - t0)
    return best


def bench_startup(quick=False):
    """Rows of ``benchmarks/run_all.py`` (module docstring)."""
    repeat = 3 if quick else 5
    py = sys.executable
    control = _best([py, "-c", "import control"], repeat)
    bare = _best([py, "-c", "pass"], repeat)
    rows = []
    cli = shutil.which("vbictl")
    cases = [("import vbictl", [py, "-c", "import vbictl"], None),
             ("import vbictl; first model (loads control)",
              [py, "-c", "import vbictl as vb; vb.SimplySupportedBeam"], None)]
    if cli is not None:
        cases.append(("vbictl --help", [cli, "--help"], 1.0))
    for name, cmd, limit in cases:
        t = _best(cmd, repeat)
        rows.append({"name": name, "baseline": f"import control {control:.2f} s",
                     "vbictl": f"{t:.2f} s (bare python {bare:.2f} s)", "ratio": control / t,
                     "accuracy": "", "target": "< 1 s" if limit else "",
                     "met": None if limit is None else t < limit})
    return rows


def main():
    for r in bench_startup():
        print(f"{r['name']:<45} | {r['baseline']:<24} | {r['vbictl']:<30} | "
              f"{r['ratio']:.3g}x | {r['target']} {'' if r['met'] is None else r['met']}")


if __name__ == "__main__":
    main()
