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
# # A parameter set representative of actual conditions
#
# The study notes compare their one-mode state-space (SS) model with an FE model "for a
# parameter set that is more representative of actual conditions": a measured bridge
# profile, "broken into lengths equal to the bridge length", under
#
# * a **140 ft** simply supported bridge, 2000 slinch, 3 Hz, $EI$ = 34.5908e12 lb in²
#   (`vb.examples.notes_bridge_140ft()`), no damping;
# * the **test truck**, 200 slinch, 3.2 Hz (80852 lb/in), 20 % damping
#   (`vb.examples.notes_test_truck()`), at **720 in/s** (41 mph).
#
# Their table (maxima over the crossing, in, in/s², lb):
#
# | | SS max | FE max | % error |
# |---|---|---|---|
# | bridge displacement | −0.4708 | −0.4527 | −4.0 % |
# | vehicle acceleration | −310.5 | −241.8 | −28.4 % |
# | contact force | 129753 | 124297 | −4.4 % |
#
# The profile is the I-76 span 3 record (`vb.datasets` name `i76/I76-span3.csv`, inches at
# 25 mm; the notes' later sections call it "a real profile (measured from I76, span 3)"
# and reuse the −0.4708 in). It is one bridge length long, so the truck enters the span
# with the profile's first sample and the bridge starts at station 0. Here the SS model
# is vbictl's 1-mode beam and the FE model a one-span `vb.ContinuousBeam` (Hermite
# elements, consistent mass) with many modes.

# %%
import os
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl.units import ft, inch, lbf

QUICK = os.environ.get("VBICTL_QUICK") == "1"
FE_MODES = 6 if QUICK else 12
FE_ELEMENTS = 16 if QUICK else 40
SPEED = vb.examples.NOTES_SPEED
L = 140 * ft
DT = 0.98425 * inch / SPEED / 8

# The data: a local copy ($VBICTL_DATA, shared/data) or the cache, else a pinned download.
try:
    measured = vb.datasets.load_profile("i76/I76-span3.csv")
    REAL = True
    print(f"profile: {measured.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    measured = vb.iso8608_profile(L - 1 * inch, 0.025, road_class="B", seed=76,
                                  name="generated ISO B")
    REAL = False
    print(f"NOTE: {exc}\nUsing a seeded generated ISO 8608 class B profile (seed 76) of one "
          "span length instead of I-76 span 3 -- the numbers below are NOT comparable with "
          "the notes' table")
print(f"{measured.name}: {len(measured)} samples at {measured.dx / inch:.5f} in, "
      f"{measured.length / ft:.2f} ft, IRI {vb.iri(measured, unit='in/mi').value:.0f} in/mi")

# %% [markdown]
# The record ends 0.9 in before the far support (1679.1 in of a 1680 in span). A flat
# run-out of 1 ft at the last elevation lets the truck leave the span; the maxima all
# occur well before it.

# %%
profile = measured.extend(after=1 * ft)

fig, ax = plt.subplots(figsize=(8, 2.5))
ax.plot(profile.distance / ft, profile.elevation / inch)
ax.set(xlabel="station (ft)", ylabel="elevation (in)", title=profile.name)
plt.show()

# %% [markdown]
# ## SS (1 mode) and FE beam crossings
#
# The time step is set to 1/8 of a profile sample's travel time. With the default step
# (`dt=None`) the 1-mode crossing has nodes only at the profile samples, and the contact
# force and vehicle acceleration -- which jump at every sample, where the profile rate
# does -- are recorded only on the right of each jump: their peaks, reached just before a
# sample, are missed (by about 5 % for the acceleration here).

# %%
ss = vb.examples.notes_bridge_140ft()
fe = vb.ContinuousBeam([L], ss.EI, ss.mass_per_length, n_modes=FE_MODES,
                       elements_per_span=FE_ELEMENTS)
truck = vb.examples.notes_test_truck()
print(f"SS f1 = {ss.frequencies[0]:.4f} Hz; FE f = {np.round(fe.frequencies[:4], 3).tolist()} Hz")
print(f"truck: W = {truck.weight / lbf:.0f} lb, k = {truck.stiffness / (lbf / inch):.0f} lb/in, "
      f"f = {truck.frequencies[0]:.2f} Hz")

with warnings.catch_warnings():
    warnings.simplefilter("error", vb.LiftOffWarning)   # the notes' set stays on the road
    runs = {"SS": vb.crossing_response(ss, truck, profile, SPEED, dt=DT),
            "FE": vb.crossing_response(fe, truck, profile, SPEED, dt=DT)}


def extremes(r):
    return pd.Series({"bridge displacement (in)": r.displacement.min() / inch,
                      "vehicle acceleration (in/s^2)": r.vehicle_acceleration.min() / inch,
                      "contact force (lb)": r.max_contact_force / lbf})


notes = pd.DataFrame({"notes SS": [-0.4708, -310.5, 129753], "notes FE": [-0.4527, -241.8, 124297]},
                     index=extremes(runs["SS"]).index)
table = pd.concat([pd.DataFrame({f"vbictl {k}": extremes(r) for k, r in runs.items()}), notes],
                  axis=1)
table["vbictl % error"] = 100 * (table["vbictl FE"] - table["vbictl SS"]) / table["vbictl FE"]
table["notes % error"] = 100 * (table["notes FE"] - table["notes SS"]) / table["notes FE"]
print(table.round(4).to_string())

# %%
static = runs["SS"].static_displacement("beam")
for k, r in runs.items():
    print(f"{k}: DAF = {r.daf(static='beam'):.3f} (static W L^3/48EI = {static / inch:.4f} in; "
          f"the notes: 0.4708/{static / inch:.4f} = {0.4708 / (static / inch):.2f}), "
          f"in the notes' window {r.daf(static='beam', window='notes'):.3f}")

# %%
fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
for k, r in runs.items():
    s = r.position / ft
    axes[0].plot(s, r.displacement / inch, label=k)
    axes[1].plot(s, r.vehicle_acceleration / inch, label=k, lw=0.8)
    axes[2].plot(s, r.contact_force / lbf, label=k, lw=0.8)
axes[0].set_ylabel("midspan deflection (in)")
axes[1].set_ylabel("vehicle accel. (in/s²)")
axes[2].set(ylabel="contact force (lb)", xlabel="truck position (ft)")
axes[0].legend()
plt.show()

# %% [markdown]
# ## Where the differences come from
#
# **Integration.** The notes stepped their SS model with forward Euler, one step per
# profile sample ($\Delta t = \Delta x / v$ = 1.37 ms), and without the convective term
# $v \varphi' q$ in the contact-point rate. Forward Euler adds energy to the undamped
# bridge mode at every step, which inflates the bridge response. The cell below is a
# comparison scheme, `vb.notes_euler_response` (kept only to reproduce the notes): the
# same 1-mode equations stepped that way.

# %%
def euler_crossing(bridge, vehicle, profile, speed, **kw):
    """The notes' forward Euler (``vb.notes_euler_response``), summarised like the table."""
    h = vb.notes_euler_response(bridge, vehicle, profile, speed, **kw)
    return pd.Series({"bridge displacement (in)": h["deflection"].min() / inch,
                      "vehicle acceleration (in/s^2)": h["vehicle_acceleration"].min() / inch,
                      "contact force (lb)": h["contact_force"].max() / lbf})


euler = pd.DataFrame({
    "vbictl SS (RK4, v phi' q)": extremes(runs["SS"]),
    "Euler dt=dx/v, no v phi' q": euler_crossing(ss, truck, profile, SPEED),
    "Euler dt=dx/v/20, no v phi' q": euler_crossing(ss, truck, profile, SPEED,
                                                    substeps=5 if QUICK else 20),
    "notes SS": notes["notes SS"]})
print(euler.round(4).to_string())
d = euler.loc["bridge displacement (in)"]
print("forward Euler at dt = dx/v raises the peak deflection by "
      f"{100 * (d.iloc[1] / d.iloc[0] - 1):.1f} %"
      f" ({d.iloc[0]:.4f} -> {d.iloc[1]:.4f} in; notes {d.iloc[3]:.4f} in)")

# %% [markdown]
# **Vehicle acceleration.** The body acceleration is $-f/m$ with
# $f = k(z - z_c) + c(\dot z - \dot z_c)$: the damper passes the profile *rate* straight
# into it, and the measured profile's rate jumps at every 25 mm sample. Its peak therefore
# depends on how a program forms the profile rate -- sample by sample (as here and,
# apparently, in the notes' SS model) or smoothed by the time step or the input
# interpolation of an FE program. A 250 mm moving average of the profile (the IRI
# smoothing) shows the size of this effect while leaving the bridge response unchanged:

# %%
width = max(1, round(0.25 / profile.dx))
smooth = vb.Profile(np.convolve(profile.elevation, np.ones(width) / width, mode="same"),
                    dx=profile.dx, name="250 mm moving average")
averaged = vb.crossing_response(ss, truck, smooth, SPEED, dt=DT)
sens = pd.DataFrame({"raw profile": extremes(runs["SS"]),
                     "250 mm moving average": extremes(averaged)})
print(sens.round(4).to_string())

# %% [markdown]
# ## Agreement with the notes
#
# Full run (I-76 span 3), vbictl SS / FE: bridge displacement −0.4448 / −0.4497 in
# (notes −0.4708 / −0.4527), vehicle acceleration −295.9 / −287.7 in/s²
# (−310.5 / −241.8), contact force 125781 / 125746 lb (129753 / 124297).
#
# * **Agrees**: bridge displacement and contact force of the 1-mode SS model are within
#   about 1 % of the FE beam, and vbictl's FE values are within 1.2 % of the notes' FE
#   (−0.4497 vs −0.4527 in, 125746 vs 124297 lb): the notes' conclusion that the SS
#   model is "sufficient for approximating the contact force and bridge response" holds.
#   The DAF (beam reference $WL^3/48EI$ = 0.2205 in) is 2.02, against the notes' 2.13.
# * **Differs, SS displacement (−0.4448 vs −0.4708 in)**: the notes' SS integration.
#   Forward Euler at $\Delta t = \Delta x/v$ without $v\varphi' q$ gives −0.4649 in,
#   most of the 6 % gap (the rest is in inputs we cannot see, e.g. how the profile rate
#   and the initial state were formed). With an accurate integrator the SS model is
#   *below* FE by about 1 % (the point load's higher-mode deflection), not 4 % above it.
# * **Differs, vehicle acceleration**: SS and FE agree with each other in vbictl (−296
#   vs −288 in/s²) because the vehicle is the same; the notes' 28 % gap is about the
#   profile-rate input, not the bridge model: a 250 mm moving average of the profile
#   alone moves the peak from −296 to −204 in/s², close to the notes' FE value, while the
#   bridge displacement moves by 0.3 %. The acceleration is the least robust of the three.
