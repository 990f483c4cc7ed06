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
# # Simplification of contact force, and multiple events
#
# Can the bridge response be had without solving the coupled vehicle-bridge problem?
# The study notes ("Simplification of contact force") try the obvious shortcut:
#
# 1. run the vehicle alone over the *rigid* profile and record its tyre contact force;
# 2. apply that force, moving at the vehicle's speed, to the bridge alone.
#
# The bridge's own motion then never feeds back into the vehicle. The notes compare the
# bridge response to (a) the vehicle-only contact force, (b) the contact force of the
# coupled model applied the same way, and (c) the coupled vehicle-bridge model itself, on
# the measured I-76 span 3 profile with the 140 ft bridge (2000 slinch, 3 Hz, one mode,
# undamped) and the test truck (200 slinch, 3.2 Hz, 20 % damping) at 720 in/s:
#
# | | max disp. (in) | max amplification | % error |
# |---|---|---|---|
# | contact force: vehicle only | -0.4743 | 2.15 | -0.75 % |
# | contact force: vehicle w/ bridge | -0.4622 | 2.10 | 1.82 % |
# | vehicle-bridge model | -0.4708 | 2.13 | -- |
#
# Then the **multiple-event** study: the bridge's final state after the first crossing is
# the initial state of a second one -- "a second vehicle enters the bridge just as the
# first exits" -- and the notes conclude that the decoupled shortcut may approximate the
# maximum of a single event conservatively, but must not be used for multiple events.
#
# vbictl: `vb.decoupled_response` runs the three models on one time grid;
# `crossing_response(..., initial_state=first.final_bridge_state)` and
# `vb.event_sequence` chain events. Amplification as in the notes' tables: maximum
# midspan deflection over the crossing divided by $WL^3/48EI$ (`static="beam"`).
#
# **Start.** As in every notebook here, a truck that enters the span from the first
# profile sample starts *at rest* there (`start="rest"`: body at $z = r(0)$, $\dot z = 0$,
# bridge at rest) -- the start the notes used, which reproduces their table below. The
# library's default (`"slope"`, riding the first slope, $\dot z = v\,r'(0)$) is shown
# beside it.

# %%
import os
import time
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl.units import ft, inch, kip

QUICK = os.environ.get("VBICTL_QUICK") == "1"
T0 = time.perf_counter()
START = "rest"   # the notebooks' start on the span: the notes' (see above)

bridge = vb.examples.notes_bridge_140ft()
truck = vb.examples.notes_test_truck()
SPEED = vb.examples.NOTES_SPEED
L = bridge.length
NOTES = {"contact force: vehicle only": (-0.4743, 2.15),
         "contact force: vehicle with bridge": (-0.4622, 2.10),
         "vehicle-bridge model": (-0.4708, 2.13)}

# %% [markdown]
# ## The profile and the approach
#
# `vb.datasets.load_profile` reads the measured record: from `$VBICTL_DATA`, a
# `shared/data` checkout or the user cache, else downloaded from its pinned source and
# checked against its SHA-256. Only when it can be had from none of these (offline, no
# copy) a seeded, generated ISO 8608 profile of the same length and IRI stands in (and
# the comparison with the notes does not apply). The I-76 file covers only the span, 0 to
# 1679.1 in (0.9 in short of the 140 ft span): the truck starts at the span entry at rest
# (`START`), and each crossing ends at the last measured
# sample (`until=profile.end`, 1.25 ms before the axle would reach the far support). No
# road is invented.

# %%
try:
    profile = vb.datasets.load_profile("i76/I76-span3.csv", label="I-76 span 3")
    REAL = True
    print(f"read {profile.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    REAL = False
    # the file's 1,707 samples 25 mm apart (1679.1 in would round down to 1,706)
    profile = vb.scale_to_iri(vb.iso8608_profile(1706 * 25e-3, 25e-3, road_class="C",
                                                 seed=76, name="generated stand-in"),
                              218.8, unit="in/mi")
    print(f"NOTE: {exc}\nUsing a seeded generated ISO 8608 profile at IRI 218.8 in/mi "
          "instead -- NOT the notes' profile")
print(f"{profile.name}: {len(profile)} samples, 0 to {profile.end / inch:.1f} in, "
      f"IRI {vb.iri(profile, unit='in/mi').value:.1f} in/mi")

# %% [markdown]
# ## Contact force without bridge response
#
# `decoupled_response` returns the coupled crossing, the vehicle on the rigid road, and
# the bridge alone under each contact force (an exact first-order-hold modal solution of
# the moving load problem).

# %%
HAVE_EVENTS = hasattr(vb, "decoupled_response") and hasattr(vb, "event_sequence")
if not HAVE_EVENTS:
    print("NOTE: this vbictl has no vb.decoupled_response / vb.event_sequence; the decoupled "
          "table is skipped and the multiple-event study uses initial_state= only")

if HAVE_EVENTS:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        dec = vb.decoupled_response(bridge, truck, profile, SPEED, until=profile.end,
                                    start=START)
    table = dec.comparison(static="beam")
    table["max displacement (in)"] = table.pop("max displacement (m)") / inch
    table["max contact force (kip)"] = table.pop("max contact force (N)") / kip
    table["notes: max disp. (in)"] = [NOTES[k][0] for k in table.index]
    table["notes: amplification"] = [NOTES[k][1] for k in table.index]
    print(table.round(4).to_string())

# %% [markdown]
# ### The notes' table, row by row
#
# The notes' rows are not all one integrator: their vehicle-only force was integrated
# exactly enough (it needs no bridge), but their coupled model was stepped with forward
# Euler at one step per profile sample without the convective term
# (`vb.notes_euler_response`), and their second row is the bridge alone under *that*
# model's contact force (`vb.moving_load_response`). Rebuilt that way, with the notes'
# start, every row comes within 0.4 % of the notes; with vbictl's default start the
# vehicle-only row does not.

# %%
if HAVE_EVENTS:
    euler = vb.notes_euler_response(bridge, truck, profile, SPEED, start=START)
    alone = vb.moving_load_response(bridge, euler["time"].to_numpy(),
                                    euler["contact_force"].to_numpy(), SPEED)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        dec_slope = vb.decoupled_response(bridge, truck, profile, SPEED, until=profile.end,
                                          start="slope")
    static_in = dec.coupled.static_displacement("beam") / inch
    rebuilt = {"contact force: vehicle only": dec.decoupled.displacement.min() / inch,
               "contact force: vehicle with bridge": alone.displacement.min() / inch,
               "vehicle-bridge model": euler["deflection"].min() / inch}
    notes_table = pd.DataFrame({
        "rebuilt, at rest (in)": rebuilt,
        "notes (in)": {k: v[0] for k, v in NOTES.items()},
        "start on the slope (in)": {
            "contact force: vehicle only": dec_slope.decoupled.displacement.min() / inch}})
    notes_table["difference (%)"] = 100 * (notes_table["rebuilt, at rest (in)"]
                                           / notes_table["notes (in)"] - 1)
    notes_table["amplification"] = -notes_table["rebuilt, at rest (in)"] / static_in
    notes_table["notes: amplification"] = [NOTES[k][1] for k in notes_table.index]
    print(notes_table.round(4).to_string())
    if REAL:   # the notes' table, within 0.4 % (their printed values, four digits)
        assert notes_table["difference (%)"].abs().max() < 0.4, notes_table

# %%
if HAVE_EVENTS:
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    x = dec.position / ft
    ax1.plot(x, dec.coupled.contact_force / kip, "C0", lw=1, label="vehicle with bridge")
    ax1.plot(x, dec.vehicle_only.contact_force / kip, "C1", lw=1, label="vehicle only")
    ax1.axhline(truck.mass * vb.units.g / kip, color="k", ls=":", lw=0.8, label="weight")
    ax1.set_ylabel("contact force (kip)")
    ax1.legend(fontsize=8)
    ax1.set_title("contact force for the two state-space models")
    ax2.plot(x, dec.coupled.displacement / inch, "k", lw=1.4, label="vehicle-bridge model")
    ax2.plot(x, dec.coupled_force.displacement / inch, "C0--", lw=1,
             label="bridge under the coupled contact force")
    ax2.plot(x, dec.decoupled.displacement / inch, "C1", lw=1,
             label="bridge under the vehicle-only contact force")
    ax2.set_ylabel("midspan deflection (in)")
    ax2.set_xlabel("truck position on the span (ft)")
    ax2.legend(fontsize=8)
    ax2.set_title("bridge response to the different contact forces")
    plt.show()
    diff = np.abs(dec.decoupled.displacement - dec.coupled.displacement).max()
    print(f"largest difference decoupled vs coupled deflection over the time history: "
          f"{diff / inch:.4f} in ({diff / dec.coupled.max_displacement:.0%} of the maximum)")
    check_row = np.abs(dec.coupled_force.displacement - dec.coupled.displacement).max()
    print(f"bridge alone under the coupled force vs coupled model: {check_row / inch:.2e} in "
          "(the solver's accuracy)")

# %% [markdown]
# The vehicle-only force differs from the coupled one once the bridge moves: the span
# under the truck is a moving, ~0.4 in deep "profile" of its own at 3 Hz, near the truck's
# 3.2 Hz, and the coupled truck works partly as a tuned mass damper on it. Ignoring that
# feedback, the decoupled method *overestimates* the maximum here (conservative, as the
# notes conclude), and its time history drifts out of phase with the coupled one after
# midspan.
#
# ## Multiple events: a second truck enters as the first exits
#
# The first crossing's final bridge state (modal displacement and velocity) is the initial
# state of the second; the second truck starts at the span entry in static equilibrium.
# Compared: the second crossing from that state, the same crossing on a bridge at rest,
# and -- with the decoupled method -- the bridge alone from that state under the second
# truck's vehicle-only contact force.

# %%
with warnings.catch_warnings():
    warnings.simplefilter("ignore", vb.LiftOffWarning)
    first = vb.crossing_response(bridge, truck, profile, SPEED, until=profile.end,
                                 start=START)
    second = vb.crossing_response(bridge, truck, profile, SPEED, until=profile.end,
                                  start=START, initial_state=first.final_bridge_state)
q_end = first.final_bridge_state
print(f"bridge state when the first truck leaves: midspan deflection "
      f"{q_end[0] * bridge.mode_shapes(L / 2)[0] / inch:+.4f} in, velocity "
      f"{q_end[1] * bridge.mode_shapes(L / 2)[0] / inch:+.3f} in/s")
rows = {"first truck (bridge at rest)": first,
        "second truck, from the first's final state": second}
for name, r in rows.items():
    print(f"{name:44s}: max deflection {r.max_displacement / inch:.4f} in, "
          f"amplification {r.daf('beam'):.3f}")

if HAVE_EVENTS:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        dec2 = vb.decoupled_response(bridge, truck, profile, SPEED, until=profile.end,
                                     start=START, initial_state=first.final_bridge_state)
    t2 = dec2.comparison(static="beam")
    print("second event, decoupled vs coupled (both from the first event's final state):")
    print(t2[["DAF", "error (%)"]].round(3).to_string())

# %%
fig, ax = plt.subplots(figsize=(9, 4))
t1 = first.time
ax.plot(t1, first.displacement / inch, "k", lw=1.2, label="first truck")
ax.plot(t1[-1] + second.time, second.displacement / inch, "C3", lw=1.2,
        label="second truck, from the first's final state")
ax.plot(t1[-1] + first.time, first.displacement / inch, "0.6", ls="--", lw=1,
        label="second truck on a bridge at rest")
if HAVE_EVENTS:
    ax.plot(t1[-1] + dec2.time, dec2.decoupled.displacement / inch, "C1", lw=1,
            label="second truck, decoupled method")
ax.axvline(t1[-1], color="k", lw=0.6)
ax.set_xlabel("time (s)")
ax.set_ylabel("midspan deflection (in)")
ax.set_title("two trucks back to back on the 140 ft span")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ### The same with `event_sequence`
#
# `vb.event_sequence` chains full crossings (each until the last axle leaves the span)
# with optional free-vibration gaps between them. It has no `until=`, so it needs road up
# to the far support: here the profile is given an explicit 1 ft lead-out holding its
# last elevation (stated, not silent). A sweep over the gap between the two trucks shows
# how much the second truck's amplification depends on the phase of the free vibration
# it meets.

# %%
if HAVE_EVENTS:
    road = profile.extend(after=1 * ft)
    gaps = np.linspace(0.0, 1 / bridge.frequencies[0], 5 if QUICK else 25)
    second_daf = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        for gap in gaps:
            seq = vb.event_sequence(bridge, [truck, truck], road, SPEED, gaps=gap,
                                    start=START)
            second_daf.append(seq.daf(static="beam")[1])
        seq0 = vb.event_sequence(bridge, [truck, truck], road, SPEED, gaps=0.0,
                                 start=START)
    print(seq0.summary(static="beam").drop(columns="vehicle").round(4).to_string())
    print(f"event_sequence, no gap: second truck amplification {second_daf[0]:.3f} "
          f"(initial_state= route: {second.daf('beam'):.3f}; the 1 ft lead-out is the "
          "difference)")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(gaps * bridge.frequencies[0], second_daf, "o-", ms=3)
    ax.axhline(first.daf("beam"), color="0.5", ls="--", lw=0.8, label="bridge at rest")
    ax.set_xlabel("gap between the trucks (periods of the bridge, 1/f1)")
    ax.set_ylabel("second truck amplification")
    ax.legend(fontsize=8)
    plt.show()
    print(f"second truck amplification over one bridge period of gap: "
          f"{min(second_daf):.3f} to {max(second_daf):.3f}")

# %% [markdown]
# ## Agreement with the notes
#
# * **Agrees.** For the single event the decoupled method (vehicle-only contact force on
#   the bridge alone) gives a *conservative* maximum, and the time histories differ
#   visibly -- the notes' point that the bridge's effect on the contact force must be kept
#   when the true response is needed. For back-to-back trucks the bridge's initial state
#   changes the second truck's amplification (and with a gap, its phase decides by how
#   much), and the decoupled method misses the interaction -- here it *underestimates*
#   the second event -- so, as the notes conclude, it is not for multiple events.
# * **Agrees, row by row.** With the notes' start (at rest at the span entry) and their
#   integration of the coupled model, all three rows of their table come within 0.4 %
#   (the table above). The start decides the vehicle-only row: riding the first slope
#   instead gives the truck an initial bounce that the vehicle-only force carries onto
#   the bridge (the "start on the slope" column).
# * **Differs.** With vbictl's accurate integration (RK4 with the convective term
#   $v\varphi'q$) the coupled maximum is smaller than the notes' forward Euler one, so the
#   vehicle-only row's error against it is larger than the notes' 0.75 % (the first
#   table); and vbictl's "contact force: vehicle with bridge" row reproduces the coupled
#   model to solver accuracy by construction (the same force on the same bridge), whereas
#   the notes' differ by 1.8 % -- their integration error, which the rebuilt row
#   reproduces. The bridge damping is 0 as in the notes, so the first truck's free
#   vibration does not decay before the second arrives.

# %%
print(f"notebook ran in {time.perf_counter() - T0:.1f} s ({'quick' if QUICK else 'full'} mode; "
      f"{'I-76 data' if REAL else 'generated fallback profile'})")
