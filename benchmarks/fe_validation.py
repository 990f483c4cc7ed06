"""The notes' validation cases for their FE test bridges on OpenSees grillages and on the
line model.

Runs ``notebooks/fe_modal_bridge.py`` in its full mode for the bridges asked (both span
counts, the 15 ``iso8608-validation`` profiles, each bridge's vehicles and paths, a
40-element-a-span grillage with 30 modes) and writes each one's per-case amplifications
to ``benchmarks/fe_modal_bridge_<span>ft.csv`` (the notebook's quick mode reads those
tables). Needs OpenSeesPy (``pip install -e ".[fe]"``) and the validation profiles (a
checkout of ``../shared/data`` or a download, see ``vbictl.datasets``).

Run: ``python benchmarks/fe_validation.py --bridge 100`` (180 cases, about 5 minutes on
one core), ``--bridge 40`` (120 cases), ``--bridge 140`` (60 cases); several
``--bridge`` options run several, none runs all three.
"""

from __future__ import annotations

import argparse
import os
import runpy
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bridge", type=int, action="append", choices=(40, 100, 140),
                        help="span (ft) of a bridge to run (repeatable; default all)")
    bridges = parser.parse_args(argv).bridge or (40, 100, 140)
    os.environ.pop("VBICTL_QUICK", None)
    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ["VBICTL_FE_BRIDGES"] = ",".join(map(str, bridges))
    os.environ["VBICTL_FE_CSV_DIR"] = str(ROOT / "benchmarks")
    runpy.run_path(str(ROOT / "notebooks" / "fe_modal_bridge.py"), run_name="__main__")


if __name__ == "__main__":
    main()
