# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Bring your own bridge: a grillage's modes against the line model
#
# The study notes compared their single-line state-space model with 3D finite-element
# (LUSAS) models of real bridges, in plots: the line predicts single spans well and
# underestimates two-span bridges. Measured against those LUSAS runs, a correctly
# integrated line model is off by about 7 % in amplification on average (6.8 % on one
# span, 7.2 % on two), with 10-20 % in single cases -- this project's measurement, from
# its issue tracker (issue 14), not a figure of the notes. A line cannot share load across
# the deck, has no torsional modes and does not know where across the width the vehicle
# runs. `vb.ModalBridge` takes
# the modes of any FE model, sampled along each vehicle path, and runs them on vbictl's
# engine. Here the FE models are **OpenSees grillages** of the notes' three test bridges,
# built by `vb.examples` (`pip install "vbictl[fe]"` for OpenSeesPy): first the 100 ft
# bridge (Maryland structure 80053010: five AASHTO Type IV girders, 9.5 in deck, 4 ft x
# 2 ft barriers, diaphragms at midspan and the span ends; one and two spans,
# `notes_grillage_100ft`), then the 40 ft (`notes_grillage_40ft`) and the 140 ft
# (`notes_grillage_140ft`), for which the source gives fewer facts.
#
# **What is assumed** for the 100 ft bridge. The source gives f1 = 3.99 Hz and, per path,
# the midspan stiffness K_mid of the nearest girder under twin loads 6 ft apart; not the
# girder spacing, the concrete or the diaphragms. The grillage takes 8.5 ft spacing, 3 ft
# overhangs, 6 and 4 ksi concrete (57 sqrt(f'c) ksi), 8 x 45 in diaphragms, and then
# calibrates three factors (all moduli, the barriers' composite share, the transverse
# members' bending -- slab strips with their diaphragms -- and the torsional stiffness) to
# f1 and the single span's three K_mid (residuals <= 0.34 %). The
# two spans use the same deck, not fitted again; their K_mid come out within 2.3 % at the
# geometrically nearest girders (the source's two-span "nearest girder" list is one girder
# off for paths 1 and 2 -- see `vb.examples.NOTES_100FT`).
#
# **What is compared.** The notes' validation cases for each bridge: the profiles of
# `iso8608-validation/`, 720 in/s, the bridge 320 ft into the profile; on the 100 ft
# bridge vehicles 2 (4.5 Hz) and 4 (2.8 Hz, 20 % damping) on paths 1-3. Amplification is
# the FE's: the peak *downward* deflection of the girder nearest the path at midspan (span
# 1's for two spans), over that girder's peak in a quasi-static crossing of the same model
# (the same modes' static influence, `static="model"`; the grillage's own static solve,
# `static="beam"`, is listed too). The line model is the notes' `bridge2beam` on the
# path's K_mid and f1 (`vb.examples.notes_fe_line`, the "mode" calibration, one mode a
# span). Both undamped, as the notes' runs. There are no LUSAS results in the shared data,
# so this is a line model against a grillage, not against the notes' FE.
#
# Quick mode (`VBICTL_QUICK=1`, what the test suite runs) builds a coarser 100 ft
# grillage (20 elements a span) and runs one profile on the single span, and reads the
# 40 ft and 140 ft tables from their CSVs; the full study (all 15 profiles, both span
# counts, 40 elements a span) is what `benchmarks/fe_validation.py --bridge 40|100|140`
# runs to write `benchmarks/fe_modal_bridge_<span>ft.csv`.

# %%
import os
import time
import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl import examples
from vbictl.units import ft

QUICK = os.environ.get("VBICTL_QUICK") == "1"
T0 = time.perf_counter()
warnings.simplefilter("ignore", vb.LiftOffWarning)   # lift-off is counted and reported below

ELEMENTS = 20 if QUICK else 40      # longitudinal elements per span
# modes kept: 100 ft to 93 Hz on one span, 140 ft to 48 Hz; the 40 ft's vehicle 1, its
# spring stiffer than the deck under it, needs 120 (to 455 Hz; see its section)
N_MODES = {40: 120, 100: 30, 140: 30}
SPANS = (1,) if QUICK else (1, 2)
PROFILES = vb.datasets.names("iso8608-validation/*")
if QUICK:
    PROFILES = PROFILES[:1]
SPEED = examples.NOTES_SPEED
FACTS = {40: examples.NOTES_40FT, 100: examples.NOTES_100FT, 140: examples.NOTES_140FT}
GRILLAGES = {40: examples.notes_grillage_40ft, 100: examples.notes_grillage_100ft,
             140: examples.notes_grillage_140ft}
# which bridges' cases to run (the others' are read from their committed tables); the
# benchmark script sets it, quick mode runs the 100 ft one only
RUN = {int(b) for b in os.environ.get("VBICTL_FE_BRIDGES", "100" if QUICK else
                                      "40,100,140").split(",")}
BENCHMARKS = Path(vb.__file__).resolve().parents[1] / "benchmarks"
BUILT = {}   # the grillages built in this run, by bridge and span count

# %% [markdown]
# ## The 100 ft bridge: the grillage and its modes
#
# `notes_grillage_100ft` builds the deck in OpenSeesPy, runs `ops.eigen` and reads the
# mode shapes along the three paths -- each an axle of two wheel lines 6 ft apart -- and at
# every girder's midspan (`vb.ModalBridge.from_opensees`; the modal masses are checked
# against the model's stiffness, the static influence lines come from one static solve per
# girder).

# %%
def build(bridge):
    """The bridge's grillages by span count, their modes printed."""
    grillages = {n: GRILLAGES[bridge](n_spans=n, n_modes=N_MODES[bridge],
                                      elements_per_span=ELEMENTS) for n in SPANS}
    for n, b in grillages.items():
        print(f"{bridge} ft, {n} span(s): {b.n_modes} modes, {b.frequencies[0]:.3f} to "
              f"{b.frequencies[-1]:.1f} Hz; paths {b.paths}; {len(b.stations)} stations")
    modes = pd.DataFrame({f"{n} span(s) (Hz)": b.frequencies[:8]
                          for n, b in grillages.items()},
                         index=pd.RangeIndex(1, 9, name="mode"))
    print(modes.round(3).to_string())
    BUILT[bridge] = grillages
    return grillages


grillages = build(100)

# %%
b1 = grillages[1]
fig, axes = plt.subplots(1, 3, figsize=(11, 3), sharey=True)
for j, ax in enumerate(axes):
    for p in b1.paths:
        ax.plot(b1.stations / ft, b1.on_path(p).mode_shapes(b1.stations)[:, j], label=p)
    ax.set_title(f"mode {j + 1}, {b1.frequencies[j]:.2f} Hz")
    ax.set_xlabel("station (ft)")
axes[0].set_ylabel("shape (peak 1 over the paths)")
axes[0].legend(fontsize=8)
plt.tight_layout()
plt.show()

# the text below: the largest |shape| of modes 1-3 along each path
seen = pd.DataFrame({p: np.max(np.abs(b1.on_path(p).mode_shapes(b1.stations)[:, :3]), axis=0)
                     for p in b1.paths}, index=["mode 1", "mode 2", "mode 3"]).T
print(seen.round(3).to_string())
# the axis label: ModalBridge scales each mode to peak |phi| 1 over all paths' stations (not
# to unit modal mass: M_j is in b1.modal_mass)
assert np.allclose(seen.max(axis=0), 1.0, rtol=0, atol=1e-12), seen.max(axis=0)
f1, f2, f3 = b1.frequencies[:3]
# f1 = 3.99 Hz (the source's, fitted); mode 2 0.75 Hz above it (0.743 on quick mode's
# 20-element mesh), mode 3 at 10 Hz
assert round(f1, 2) == FACTS[100]["f1"] and round(f3) == 10
assert round(f2 - f1, 2) == 0.75 if not QUICK else abs(f2 - f1 - 0.75) < 0.01, f2 - f1
m1, m2, m3 = (seen[c] for c in seen)
# mode 1 nearly alike on the three paths (within 5 %); mode 2 on path 1 as strong as mode 1
# (within 10 %), on path 2 at half that (0.4-0.6), on path 3 hardly (under a tenth); mode 3
# seen most on path 3
assert m1.max() / m1.min() < 1.05 and abs(m2["path 1"] / m1["path 1"] - 1) < 0.1
assert 0.4 < m2["path 2"] / m2["path 1"] < 0.6 and m2["path 3"] < 0.1 * m2["path 1"]
assert m3.idxmax() == "path 3"

# %% [markdown]
# Mode 1 is the deck's bending, seen nearly alike on the three paths. Mode 2, 0.75 Hz
# above it, is torsional ("butterfly"): path 1, near the edge, sees it as strongly as
# mode 1, path 2 at half that, path 3 (over the centre girder) hardly at all. Mode 3
# (10 Hz) is the first with transverse curvature -- the centre girder up, the edges
# down -- and path 3 sees it most. A line model has neither.
#
# ## The 100 ft bridge's validation cases


# %%
def amplification(bridge, vehicle, profile, point, start):
    """The FE's amplification at ``point``: peak downward deflection over the peak of a
    quasi-static crossing of the same model (the same modes'; and the FE's static solve
    where the model has one); and the share of time points with lift-off."""
    r = vb.crossing_response(bridge, vehicle, profile, SPEED, bridge_start=start,
                             output_points=[point])
    down = -np.min(r.displacement if r.displacement.ndim == 1 else r.displacement[:, 0])
    fe = (down / r.static_displacement("beam", 0)
          if isinstance(bridge, vb.ModalBridge) else np.nan)
    return down / r.static_displacement("model", 0), fe, r.lift_off_indices.size / r.time.size


def validation_cases(bridge, grillages):
    """Every profile, span count, path and vehicle of ``bridge``: the grillage's and the
    line model's amplification at the girder nearest the path, each path entering the
    bridge at its own start (the 40 ft's skewed ones)."""
    facts = FACTS[bridge]
    vehicles = {v: examples.notes_fe_vehicle(v) for v in facts["vehicles"]}
    rows = []
    for name in PROFILES:
        profile = vb.datasets.load_profile(name)
        for n, grillage in grillages.items():
            # the girder nearest each path, geometrically (NOTES_100FT's note)
            for path, girder in enumerate(facts["nearest"][1], start=1):
                start = facts["path_starts"][path - 1]
                line = examples.notes_fe_line(bridge, path=path, n_spans=n)
                point = (f"girder {girder} midspan" if n == 1 else
                         f"girder {girder} span 1 midspan")
                for v, vehicle in vehicles.items():
                    g_model, g_fe, lift = amplification(grillage.on_path(f"path {path}"),
                                                        vehicle, profile, point, start)
                    l_model, _, _ = amplification(line, vehicle, profile,
                                                  line.length / n / 2, start)
                    rows.append({"spans": n, "path": path, "girder": girder, "vehicle": v,
                                 "profile": Path(name).stem, "grillage": g_model,
                                 "grillage_fe_static": g_fe, "line": l_model,
                                 "line_vs_grillage_pct": 100 * (l_model / g_model - 1),
                                 "lift_off_pct": 100 * lift})
    return pd.DataFrame(rows)


def summarise(cases):
    """Mean and largest line-vs-grillage differences by span count, and by path and
    vehicle; and the line against the grillage, case by case."""
    print(cases.groupby("spans").agg(
        cases=("grillage", "size"), grillage_mean=("grillage", "mean"),
        line_mean=("line", "mean"),
        mean_abs_diff_pct=("line_vs_grillage_pct", lambda d: np.mean(np.abs(d))),
        max_abs_diff_pct=("line_vs_grillage_pct", lambda d: np.max(np.abs(d)))
    ).round(2).to_string())
    by_path = cases.pivot_table(index=["spans", "path"], columns="vehicle",
                                values="line_vs_grillage_pct",
                                aggfunc=lambda d: np.mean(np.abs(d)))
    print("mean |line / grillage - 1| (%) by path and vehicle:")
    print(by_path.round(2).to_string())
    fig, ax = plt.subplots(figsize=(5, 5))
    vehicles = sorted(cases["vehicle"].unique())
    for (n, v), grp in cases.groupby(["spans", "vehicle"]):
        ax.plot(grp["grillage"], grp["line"], "o^"[n - 1], color=f"C{vehicles.index(v)}",
                alpha=0.7, label=f"{n} span(s), vehicle {v}")
    top = 1.05 * max(cases["grillage"].max(), cases["line"].max())
    ax.plot([1, top], [1, top], "k-", lw=0.8)
    ax.set_xlabel("grillage amplification (nearest girder)")
    ax.set_ylabel("line-model amplification")
    ax.legend(fontsize=8)
    plt.show()


def committed(bridge):
    """The full study's table of ``bridge`` as committed, or None outside a checkout."""
    path = BENCHMARKS / f"fe_modal_bridge_{bridge}ft.csv"
    return pd.read_csv(path) if path.is_file() else None


def study(bridge):
    """The bridge's case table: run (in full mode, or quick for 100 ft) or read."""
    if bridge in RUN:
        cases = validation_cases(bridge, grillages if bridge == 100 else build(bridge))
    else:
        cases = committed(bridge)
        if cases is None:
            print(f"the {bridge} ft table is not in this installation (a source checkout "
                  "has it)")
            return None
        print(f"fe_modal_bridge_{bridge}ft.csv (the full study, committed): "
              f"{len(cases)} cases")
    print(cases.round(3).to_string(index=False))
    summarise(cases)
    return cases


cases = {100: study(100)}

# %% [markdown]
# The profiles are rough (ISO class C and worse at the bridge), so amplifications well
# above 2 occur, and the sprung mass lifts off for part of many runs (`lift_off_pct`):
# like the notes' model and a linear FE model, both keep the wheel on the road, and the
# comparison is between linear models on the same input.
#
# In the full study (180 cases, the table at the end) the line model differs from the grillage
# by 6.3 % on average on the single span and 8.4 % on two spans (mean absolute; up to
# 22 % and 37 % in single cases) -- close to the 6.8 % and 7.2 % measured between the same
# line model and the notes' LUSAS runs (above). On average the line is within 5 % of
# the grillage (3.2 % and 4.9 % high on one span for vehicles 2 and 4); the spread is the
# point: which girder, which path, which mode the vehicle excites. The largest mean
# differences on one span are path 1 with vehicle 4 and path 3 with vehicle 2 (9 % each);
# on two spans path 3 with vehicle 2 (15 %), the path over the centre girder that mode 3
# moves most. The FE static solve and the 30 modes' own
# static influence give amplifications within 1.6 % of each other (the modes' truncation).
#
# How converged the grillage's numbers are (measured on two profiles, ISO_C10-300e-06_w-2_1
# and real_1, the three paths and both vehicles): 60 modes instead of 30 move the
# amplifications by at most 0.5 % on one span and 1.1 % on two; 80 elements a span instead
# of 40 by 0.24 % and 0.11 %; the quick mode's 20 elements by 0.5 % and 0.26 %. That is a
# tenth of the line model's differences.
#
# ## The 40 ft bridge
#
# Maryland structure 70042010: seven rolled wide-flange girders, channel diaphragms,
# 8.5 in deck, 32 x 19 in barriers, skewed 15 deg (16 in the FE model); f1 9.95 Hz (9.98
# on two spans); path 1 over girder 2, path 2 16 ft across from girder 1, nearest girder
# 3; K_mid for both paths and span counts. **What is assumed**
# (`vb.examples.notes_grillage_40ft`): the girder spacing, 7 ft, from the paths' skewed
# starts (3864 in and 3894.84 in, the bridge at 3840 in: 24 in and 54.84 in after girder
# 1's bearing, 2/7 of their distance across it, tan 15.95 deg, if path 1 is 7 ft
# across); 3 ft overhangs; W30x108 girders, C15x33.9 diaphragms at the supports and
# midspan, steel at 29 000 ksi, 4 ksi deck concrete. The skew is not modelled (a right
# grid of 40 ft girders); each path enters the bridge at its own skewed start instead,
# the grillage's and the line model's alike. The three factors fit f1 and the single
# span's two K_mid exactly (moduli x 0.954, barriers' share 0.392, transverse x 2.399);
# the two spans, continuous, come out at 9.953 Hz (-0.27 %) and K_mid +4.8 % and +2.4 %.
# Vehicles 1 (10.5 Hz, 10 % damping) and 4 (2.8 Hz, 20 %).

# %%
cases[40] = study(40)

# %% [markdown]
# In the full study (120 cases) the line model differs from the grillage by 6.6 % on
# average on the single span and 8.5 % on two spans (mean absolute; up to 27 % and 40 %
# in single cases), as on the 100 ft bridge. The stiff vehicle 1 (10.5 Hz, its spring
# stiffer than the deck under it) is where they part most: 7.7 % on one span, and on
# two spans 13 %, the line 12 % low on average; vehicle 4 differs by 5.5 % and 3.6 %.
# Vehicle 1 lifts off for a fifth of the time on these profiles (`lift_off_pct`), which
# both linear models ignore alike. The FE static solve and the modes' static influence
# agree to 0.2 %. Convergence (two profiles, ISO_C10-300e-06_w-2_1 and real_1, both
# paths and vehicles): vehicle 1's contact makes the amplifications converge slowly in
# the modes -- 30 modes are off by up to 4 % on one span and 9 % on two against 120, so
# this bridge keeps 120 (to 455 Hz), within 0.7 % and 1.6 % of 200; 80 elements a span
# instead of 40 move them by at most 0.18 % and 0.07 %, 20 elements by 0.29 % and 0.24 %
# (measured with 30 modes).
#
# ## The 140 ft bridge
#
# On I-76, steel plate girders, cross-frames tuned to the torsional modes; f1 2.08 Hz;
# one path, over girder 2; K_mid for one and two spans. **What is assumed**
# (`vb.examples.notes_grillage_140ft`), nearly all of it: seven plate girders (web
# 72 x 9/16 in, flanges 18 x 1 1/4 and 20 x 2 in) at 9 ft, 3 ft overhangs, an 8.5 in deck,
# the 40 ft bridge's barriers, X cross-frames every 17.5 ft as equivalent beams. One path
# gives two facts for the three factors, and this deck cannot share girder 2's load as
# stiffly as K_mid says unless it is heavier (fitting the transverse factor instead
# needs about x 56): the barriers' share and the transverse factor are held at the other two
# decks' means (0.51, 2.39) and the moduli (x 0.965) and masses (x 1.345) are fitted.
# Two spans, continuous, are not fitted: f1 2.080 Hz, K_mid +23 % (the source's
# two-span K_mid is only 11 % above its single span's; continuity gives 37 % here).
# The stiff cross-frames turn this wide, long deck nearly as a whole: a load over
# girder 2 deflects the edge girder 1 more (the amplification is still girder 2's, the
# FE's definition). Vehicles 3 (2.5 Hz, 10 %) and 4.

# %%
cases[140] = study(140)

# %% [markdown]
# In the full study (60 cases) the line model differs from the grillage by 1.3 % on
# average on the single span (mean absolute; at most 2.9 %) and by 8.2 % on two spans
# (at most 38 %). On one span the line is 1.0 % high for both vehicles: on a long span
# with one path and vehicles near f1, the line's one mode is most of what the vehicle
# sees. On two spans it is low, by 8.5 % for vehicle 3 and 4.7 % for vehicle 4 on
# average -- but there the line is calibrated to the source's two-span K_mid, which is
# 19 % softer than this grillage's (not fitted to two spans), so the comparison mixes
# the line's form with that misfit. The FE static solve and the 30 modes' static
# influence give amplifications within 0.8 % (one span) and 1.3 % (two) of each other.
# Convergence (two profiles, ISO_C10-300e-06_w-2_1 and real_1, both vehicles): 60 modes
# instead of 30 move the amplifications by at most 0.53 % and 0.26 %, 80 elements a span
# instead of 40 by 0.04 % and 0.06 %, 20 elements by 0.80 % and 0.33 %.
#
# ## The three bridges side by side
#
# Mean absolute line-vs-grillage difference in amplification (and the largest), from the
# full study's tables (this run's in full mode, the committed ones in quick mode):

# %%
from IPython.display import Markdown, display  # noqa: E402


def full_table(bridge):
    """The full study's table of ``bridge``: this run's, except for quick mode's one-profile
    100 ft run (then the committed one); None outside a checkout."""
    return committed(bridge) if QUICK and bridge in RUN else cases[bridge]


def abs_mean(d):
    return np.mean(np.abs(d))


def abs_max(d):
    return np.max(np.abs(d))


rows = []
for bridge in (40, 100, 140):
    t = full_table(bridge)
    if t is None:
        continue
    diff = t.groupby("spans")["line_vs_grillage_pct"]
    mean_d, max_d = diff.agg(abs_mean), diff.agg(abs_max)
    what = (f"vehicles {', '.join(map(str, FACTS[bridge]['vehicles']))}; "
            f"{len(FACTS[bridge]['paths'])} path{'s' * (len(FACTS[bridge]['paths']) > 1)}")
    rows.append(f"| {bridge} ft ({what}) | {len(t)} | "
                + " | ".join(f"{mean_d[n]:.1f} % ({max_d[n]:.2g} %)" for n in (1, 2)) + " |")
display(Markdown("| bridge | cases | 1 span | 2 spans |\n|---|---|---|---|\n" + "\n".join(rows)))

# %% [markdown]
# Between the same line model and the notes' LUSAS runs: 6.8 % and 7.2 % (measured by this
# project, above; the notes show that comparison as plots).
# The grillages are calibrated to the same single-span facts as the line, so their
# differences are the line's form -- one path's stiffness, one mode a span -- except on
# two spans, where neither is fitted (the line takes the source's two-span K_mid, the
# grillage the single span's deck: +2 % on 100 ft, +2 to +5 % on 40 ft, +23 % on 140 ft).
#
# ## The full study's tables
#
# `benchmarks/fe_validation.py --bridge 40|100|140` runs this notebook without quick mode
# and writes each bridge's case table to `benchmarks/fe_modal_bridge_<span>ft.csv`; in
# quick mode the committed tables are read and shown.

# %%
out = os.environ.get("VBICTL_FE_CSV_DIR")
for bridge, table in cases.items():
    if not QUICK and out and bridge in RUN:
        path = Path(out) / f"fe_modal_bridge_{bridge}ft.csv"
        table.to_csv(path, index=False, float_format="%.6g")
        print(f"wrote {path}")
    full = committed(bridge)
    if full is None:
        print(f"the {bridge} ft table is not in this installation (a source checkout has it)")
        continue
    print(f"fe_modal_bridge_{bridge}ft.csv: {len(full)} cases")
    print(full.groupby("spans").agg(
        grillage_mean=("grillage", "mean"), line_mean=("line", "mean"),
        mean_abs_diff_pct=("line_vs_grillage_pct", lambda d: np.mean(np.abs(d))),
        max_abs_diff_pct=("line_vs_grillage_pct", lambda d: np.max(np.abs(d)))
    ).round(2).to_string())

# %% [markdown]
# ## The text's numbers, checked
#
# Each number the text above gives from the full study's tables, to the digits written (this
# run's tables in full mode -- after they are written, so a changed result still reaches
# the CSVs -- and the committed ones in quick mode).

# %%
def figures(t):
    """What the text quotes from a case table, in %."""
    by = t.groupby(["spans", "vehicle"])["line_vs_grillage_pct"]
    fe_static = 100 * (t["grillage_fe_static"] / t["grillage"] - 1)
    return {"mean": t.groupby("spans")["line_vs_grillage_pct"].agg(abs_mean),
            "max": t.groupby("spans")["line_vs_grillage_pct"].agg(abs_max),
            "signed": by.mean(), "abs": by.agg(abs_mean),
            "path": t.groupby(["spans", "path", "vehicle"])["line_vs_grillage_pct"].agg(abs_mean),
            "fe_static": fe_static.abs().groupby(t["spans"]).max(),
            "lift": t.groupby("vehicle")["lift_off_pct"].mean(), "n": len(t)}


def rounds(values, digits):
    return [round(float(v), digits) for v in values]


tables = {b: full_table(b) for b in (40, 100, 140)}
if tables[100] is not None:
    f = figures(tables[100])
    # "In the full study (180 cases) ... 6.3 % on average on the single span and 8.4 % on two
    # spans (... up to 22 % and 37 %)"
    assert f["n"] == 180 and rounds(f["mean"], 1) == [6.3, 8.4] and rounds(f["max"], 0) == [22, 37]
    # "On average the line is within 5 % of the grillage (3.2 % and 4.9 % high on one span for
    # vehicles 2 and 4)"
    assert np.all(f["signed"].abs() < 5) and rounds(f["signed"][1], 1) == [3.2, 4.9]
    # "largest mean differences on one span are path 1 with vehicle 4 and path 3 with vehicle
    # 2 (9 % each); on two spans path 3 with vehicle 2 (15 %)"
    one, two = f["path"][1], f["path"][2]
    assert set(one.nlargest(2).index) == {(1, 4), (3, 2)} and rounds(one.nlargest(2), 0) == [9, 9]
    assert two.idxmax() == (3, 2) and round(two.max()) == 15
    # "The FE static solve and the 30 modes' own static influence give amplifications within
    # 1.6 % of each other"
    assert f["fe_static"].max() < 1.6, f["fe_static"]
if tables[40] is not None:
    f = figures(tables[40])
    # "(120 cases) ... 6.6 % ... 8.5 % ... (up to 27 % and 40 %)"
    assert f["n"] == 120 and rounds(f["mean"], 1) == [6.6, 8.5] and rounds(f["max"], 0) == [27, 40]
    # vehicle 1 parts most: 7.7 % on one span, 13 % on two, the line 12 % low; vehicle 4 5.5 %
    # and 3.6 %; vehicle 1 lifts off for a fifth of the time
    assert round(f["abs"][1, 1], 1) == 7.7 and round(f["abs"][2, 1]) == 13
    assert round(f["signed"][2, 1]) == -12
    assert rounds([f["abs"][1, 4], f["abs"][2, 4]], 1) == [5.5, 3.6]
    assert all(f["abs"][n, 1] > f["abs"][n, 4] for n in (1, 2))
    assert round(f["lift"][1] / 100, 1) == 0.2
    # "The FE static solve and the modes' static influence agree to 0.2 %"
    assert round(f["fe_static"].max(), 1) <= 0.2, f["fe_static"]
if tables[140] is not None:
    f = figures(tables[140])
    # "(60 cases) ... 1.3 % ... (at most 2.9 %) and by 8.2 % on two spans (at most 38 %)"
    assert f["n"] == 60 and rounds(f["mean"], 1) == [1.3, 8.2]
    assert round(f["max"][1], 1) == 2.9 and round(f["max"][2]) == 38
    # "On one span the line is 1.0 % high for both vehicles ... On two spans it is low, by
    # 8.5 % for vehicle 3 and 4.7 % for vehicle 4"
    assert rounds(f["signed"][1], 1) == [1.0, 1.0] and rounds(f["signed"][2], 1) == [-8.5, -4.7]
    # "within 0.8 % (one span) and 1.3 % (two)"
    assert all(a <= b for a, b in zip(rounds(f["fe_static"], 1), (0.8, 1.3))), f["fe_static"]
if QUICK and committed(100) is not None:
    # quick mode's one profile (ISO_C10-300e-06_w-2_1, one of the two the convergence text
    # measured) against the full study's 40 elements: "the quick mode's 20 elements by 0.5 %"
    # on one span; the line model does not depend on the grillage's mesh
    both = cases[100].merge(committed(100), on=["spans", "path", "vehicle", "profile"],
                            suffixes=("", " (committed)"))
    assert len(both) == len(cases[100])
    moved = 100 * (both["grillage"] / both["grillage (committed)"] - 1)
    assert round(moved.abs().max(), 1) <= 0.5, moved
    assert np.allclose(both["line"], both["line (committed)"], rtol=1e-4, atol=0)
if not QUICK:
    # the grillages not fitted to two spans: 40 ft at 9.953 Hz, -0.27 % from the source's
    # 9.98; 140 ft at 2.080 Hz; each single span at its source f1
    for bridge, f1 in ((40, 9.95), (100, 3.99), (140, 2.08)):
        if 1 in BUILT.get(bridge, {}):
            assert round(BUILT[bridge][1].frequencies[0], 2) == f1
    if 2 in BUILT.get(40, {}):
        f40 = BUILT[40][2].frequencies[0]
        assert round(f40, 3) == 9.953
        assert round(100 * (f40 / FACTS[40]["f1_2_spans"] - 1), 2) == -0.27
    if 2 in BUILT.get(140, {}):
        assert round(BUILT[140][2].frequencies[0], 3) == 2.080
print(f"notebook ran in {time.perf_counter() - T0:.1f} s ({'quick' if QUICK else 'full'} mode)")
