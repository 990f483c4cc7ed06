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
# # Targeting spatial frequencies
#
# The study notes ("Profile Smoothing / Targeting spatial frequencies") ask which
# wavelengths of a real bridge profile drive the bridge: they remove one band of
# wavelengths at a time -- 50, 30, 20, 10 and 5 ft, each with a band-stop of $\pm 20\,\%$
# -- and compare the dynamic amplification. A feature of wavelength $\lambda$ forces the
# vehicle and bridge at $f = v / \lambda$, so at 720 in/s the 20 ft features force at
# 3 Hz, the natural frequency of the notes' 140 ft bridge.
#
# Models: the 140 ft, 2000 slinch, 3 Hz bridge (`vb.examples.notes_bridge_140ft()`) and
# the 200 slinch, 3.2 Hz, 20 % test truck (`vb.examples.notes_test_truck()`), at 720 and
# 1080 in/s; then a stiffer 4.5 Hz bridge of the same mass at 1080 in/s. Profile: the
# measured I-76 span 3 record (`vb.datasets` name `i76/I76-span3.csv`), one span long, the
# truck entering with its first sample (as in the realistic-parameter-set notebook).

# %%
import os
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl.units import ft, inch, mph, slinch

QUICK = os.environ.get("VBICTL_QUICK") == "1"
L = 140 * ft
SPEEDS = np.array([720, 1080]) * inch
WAVELENGTHS = np.array([50, 30, 20, 10, 5]) * ft


# %% [markdown]
# ## The notes' two tables
#
# Forcing frequency of each wavelength at the two speeds, and the stop bands. The notes'
# second table prints the band **edges** $0.8/\lambda$ and $1.2/\lambda$ in cycles/in
# (its column headings repeat the speeds of the first table, but a band in spatial
# frequency does not depend on the speed).

# %%
forcing = vb.forcing_table(WAVELENGTHS, SPEEDS, wavelength_unit="ft", speed_unit="in/s")
print(forcing.round(3).to_string())

# %%
bands = vb.stopband_table(WAVELENGTHS, SPEEDS, wavelength_unit="ft", speed_unit="in/s",
                          spatial_frequency_unit="cycles/in")
print(bands.round(4).to_string())

# %% [markdown]
# ## The profile and its band-stopped versions
#
# `vb.bandstop(profile, wavelength)` is a zero-phase Butterworth band-stop (order 4,
# applied forward and backward) of $n_c (1 \pm 0.2)$, $n_c = 1/\lambda$, with odd
# reflection at the ends. On a 140 ft record the longest bands have long filter
# transients (printed below), so the 50 and 30 ft removals depend on the end extension
# more than the others do.

# %%
try:  # a local copy ($VBICTL_DATA, shared/data) or the cache, else a pinned download
    measured = vb.datasets.load_profile("i76/I76-span3.csv")
    print(f"profile: {measured.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    measured = vb.iso8608_profile(L - 1 * inch, 0.025, road_class="B", seed=76,
                                  name="generated ISO B")
    print(f"NOTE: {exc}\nUsing a seeded generated ISO 8608 class B profile (seed 76) instead "
          "of I-76 span 3 -- the DAFs below are not the measured profile's")
# A flat 1 ft run-out: the record ends 0.9 in short of the far support.
profile = measured.extend(after=1 * ft)

filtered = {"original": profile}
for lam in WAVELENGTHS:
    filtered[f"{lam / ft:.0f} ft removed"] = vb.bandstop(profile, lam, rel_width=0.2)
for name, p in list(filtered.items())[1:]:
    info = p.metadata["filter"]
    print(f"{name:>14}: removed RMS {np.std(profile.elevation - p.elevation) / inch:.4f} in, "
          f"end effects reach {info['edge_length'] / ft:.0f} ft from each end")

fig, ax = plt.subplots(figsize=(8, 3))
for name in ("original", "20 ft removed", "30 ft removed"):
    ax.plot(filtered[name].distance / ft, filtered[name].elevation / inch, label=name, lw=0.9)
ax.set(xlabel="station (ft)", ylabel="elevation (in)")
ax.legend()
plt.show()

# %% [markdown]
# ## DAF with each band removed
#
# One batch per bridge and speed (`vb.batch_crossings`, one member per profile). The DAF
# is the largest downward midspan deflection $\max(-w(L/2))$ over the crossing divided by
# the notes' static reference $W L^3 / 48 EI$ (`static="beam"`); the notes' window (entry
# to 5 % past midspan) is shown beside it. The truck starts at rest at the span entry
# (`start="rest"`, the notes' start and every notebook's on the span).

# %%
truck = vb.examples.notes_test_truck()
bridge3 = vb.examples.notes_bridge_140ft()
bridge45 = vb.SimplySupportedBeam.from_frequency(L, 4.5, mass=2000 * slinch)
cases = {"3 Hz bridge, 720 in/s": (bridge3, SPEEDS[0]),
         "3 Hz bridge, 1080 in/s": (bridge3, SPEEDS[1]),
         "4.5 Hz bridge, 1080 in/s": (bridge45, SPEEDS[1])}
profiles = list(filtered.values())
daf, daf_window, lift = {}, {}, {}
for case, (bridge, v) in cases.items():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)   # reported in the table instead
        res = vb.batch_crossings(bridge, truck, profiles, np.full(len(profiles), v),
                                 static="beam", start="rest")
        resw = vb.batch_crossings(bridge, truck, profiles, np.full(len(profiles), v),
                                  static="beam", window="notes", start="rest")
    daf[case], daf_window[case], lift[case] = res["daf"], resw["daf"], res["lift_off"]

table = pd.DataFrame(daf, index=list(filtered))
table_w = pd.DataFrame(daf_window, index=list(filtered))
print("DAF (whole crossing):")
print(table.round(3).to_string())
print("\nDAF (notes' window, entry to 0.55 L):")
print(table_w.round(3).to_string())
print("\nwheel lift-off:", {c: [n for n, f in zip(filtered, lift[c]) if f] for c in cases})

# %%
fig, axes = plt.subplots(1, 3, figsize=(11, 3.5), sharey=True)
ticks = {}
for ax, (case, (_bridge, v)) in zip(axes, cases.items()):
    names = list(filtered)[1:]
    ax.bar(range(len(names)), table[case].iloc[1:], label="whole crossing")
    ax.plot(range(len(names)), table_w[case].iloc[1:], "ko", label="notes' window")
    ax.axhline(table[case].iloc[0], color="C3", ls="--", label="original")
    f = vb.forcing_frequency(v, WAVELENGTHS)   # this panel's speed
    ticks[case] = [f"{lam / ft:.0f} ft\n{fi:.1f} Hz" for lam, fi in zip(WAVELENGTHS, f)]
    ax.set_xticks(range(len(names)), ticks[case])
    ax.set_title(case, fontsize=10)
# each panel's frequencies are its own speed's: 20 ft at 720 in/s is 720 / 240 = 3.0 Hz
assert ticks["3 Hz bridge, 720 in/s"][2] == "20 ft\n3.0 Hz"
assert ticks["3 Hz bridge, 1080 in/s"][2] == "20 ft\n4.5 Hz"
axes[0].set_ylabel("DAF (beam static)")
axes[0].legend(fontsize=8)
fig.suptitle("removed wavelength and its forcing frequency")
plt.show()

# %% [markdown]
# ## Which wavelength matters most
#
# The removal that lowers the DAF most, against the wavelength whose forcing frequency
# equals the bridge frequency, $\lambda_c = v / f_b$ (`vb.critical_wavelength`).

# %%
for case, (bridge, v) in cases.items():
    lam_c = vb.critical_wavelength(bridge.frequencies[0], v)
    best = table[case].iloc[1:].idxmin()
    best_w = table_w[case].iloc[1:].idxmin()
    print(f"{case}: critical wavelength v/f_b = {lam_c / ft:.1f} ft; largest reduction "
          f"(whole crossing) {best} ({table[case].iloc[0]:.3f} -> {table[case][best]:.3f}); "
          f"(notes' window) {best_w} ({table_w[case].iloc[0]:.3f} -> {table_w[case][best_w]:.3f})")

# %% [markdown]
# ## Over a range of speeds
#
# The notes' summary recommends removing the features that match the bridge frequency
# "at a range of vehicle speeds". The DAF of the 3 Hz bridge against speed for the
# original profile and for the 20 ft and 30 ft removals (`vb.daf_vs_speed`): each removal
# helps most near the speed at which its wavelength forces at 3 Hz (41 mph for 20 ft,
# 61 mph for 30 ft).

# %%
speeds = np.linspace(30, 70, 9 if QUICK else 41) * mph
fig, ax = plt.subplots(figsize=(8, 3.5))
for name in ("original", "20 ft removed", "30 ft removed"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        sweep = vb.daf_vs_speed(bridge3, truck, filtered[name], speeds, static="beam")
    ax.plot(speeds / mph, sweep.daf, "o-", ms=3, label=name)
    print(f"{name:>14}: max DAF {sweep.daf.max():.3f} at {sweep.peak_speed / mph:.0f} mph")
for lam in (20 * ft, 30 * ft):
    ax.axvline(vb.critical_speed(3.0, lam) / mph, color="gray", ls=":")
ax.set(xlabel="speed (mph)", ylabel="DAF (beam static)", title="3 Hz bridge, test truck")
ax.legend()
plt.show()

# %% [markdown]
# ## Agreement with the notes
#
# Full-run DAFs (whole crossing; I-76 span 3): 3 Hz bridge at 720 in/s original 2.017,
# lowest with 20 ft removed (1.476); at 1080 in/s original 1.652, lowest with 30 ft
# removed (1.365); 4.5 Hz bridge at 1080 in/s original 2.226, 30 ft removed 1.665 and
# 20 ft removed 1.681 -- in the notes' window 20 ft removed is lowest (1.883 -> 1.548).
# Over 30-70 mph the original profile peaks at DAF 2.105 (45 mph); with 20 ft removed
# the peak is 1.626, with 30 ft removed 1.687.
#
# * **Agrees**: the forcing-frequency and stop-band tables are reproduced exactly; at
#   720 in/s removing the 20 ft features (3 Hz) lowers the amplification most, at
#   1080 in/s the 30 ft features (again 3 Hz): the wavelength whose forcing frequency
#   matches the bridge frequency matters most, the notes' conclusion.
# * **Differs, the 4.5 Hz bridge**: the notes find that 20 ft (4.5 Hz) contributes most;
#   we find that in the notes' window (entry to 5 % past midspan), but over the whole
#   crossing removing 30 ft (3 Hz) helps as much (1.665 vs 1.681): the 3.2 Hz truck,
#   tuned near 3 Hz, also feeds the 3 Hz forcing into the bridge late in the crossing.
#   The notes do not state the DAF window of this study, and their record (EB_right)
#   need not be the span-3 file. On a one-span record the long-wavelength band-stops
#   (50, 30, 20 ft) are also shaped by the filter's end extension (a 1 ft longer run-out
#   changes those DAFs by up to 0.03); the 3 Hz bridge at 1080 in/s sees brief wheel
#   lift-off, which the linear model (like the notes') does not represent.
