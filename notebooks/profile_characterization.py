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
# # Profile characterization: power at the critical wavelength, and IRI
#
# The study notes ("Profile Characterization") look for a few numbers describing a
# profile that predict the bridge's dynamic amplification:
#
# 1. **Characterization parameter 1**: the power (elevation PSD) of the profile at the
#    spatial frequency that forces the bridge at its natural frequency at 50 mph,
#    $n = f_b / v$ -- for $f_b$ = 3 Hz the wavelength $v / f_b$ = 24.4 ft (7.45 m).
# 2. **IRI**: two profiles with the *same* IRI but different content -- the measured one,
#    and the same with the 3 Hz-at-50 mph band removed and then rescaled to the original
#    IRI -- give very different amplification (notes: 1.295 vs 1.071 with a golden car,
#    2.067 vs 1.168 with the test truck).
# 3. **Worst case at a good IRI**: only the band that forces 3 Hz at 720 in/s kept
#    (band-pass) and scaled to IRI 71 in/mi (notes: max amplification 1.168).
#
# Bridge: the notes' 140 ft, 3 Hz, 2000 slinch beam; vehicles: the test truck (200 slinch,
# 3.2 Hz, 20 %) and a golden car (`vb.GoldenCar`, the IRI quarter car) scaled to a
# **sprung mass of 200 slinch** (77.2 kip of body weight plus the golden car's unsprung
# ratio 0.15, i.e. 30 slinch) so that it loads the bridge like the truck; the notes do not
# say what mass their golden car had. The crossings run at the notes' 720 in/s, the
# truck entering with the profile's first sample; DAF = max midspan deflection over the
# notes' static $W L^3 / 48 EI$ (`static="beam"`, $W$ the vehicle's total weight).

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
SPEED = vb.examples.NOTES_SPEED
F_BRIDGE = 3.0

# The data: a local copy ($VBICTL_DATA, shared/data) or the cache, else a pinned download.
try:
    measured = vb.datasets.load_profile("i76/I76-span3.csv")
    print(f"profile: {measured.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    measured = vb.iso8608_profile(L - 1 * inch, 0.025, road_class="B", seed=76,
                                  name="generated ISO B")
    print(f"NOTE: {exc}\nUsing a seeded generated ISO 8608 class B profile (seed 76) instead "
          "of I-76 span 3 -- the numbers below are not the measured ones")
# A flat 1 ft run-out: the record ends 0.9 in short of the far support.
profile = measured.extend(after=1 * ft)

# %% [markdown]
# ## Parameter 1: power at $n = f_b / (50\ \mathrm{mph})$

# %%
lam_c = vb.critical_wavelength(F_BRIDGE, 50 * mph)
print(f"critical wavelength for {F_BRIDGE:g} Hz at 50 mph: {lam_c:.2f} m = {lam_c / ft:.1f} ft "
      f"(n = {1 / lam_c:.4f} cycles/m)")
G_measured = vb.power_at(profile, bridge_frequency=F_BRIDGE)
print(f"{profile.name}: Gd(n) = {G_measured:.3e} m^3 at n = {1 / lam_c:.4f} cycles/m")

iso = {c: vb.iso8608_profile(2000.0 if not QUICK else 500.0, 0.05, road_class=c, seed=8)
       for c in "ABC"}
for c, p in iso.items():
    gd = vb.power_at(p, bridge_frequency=F_BRIDGE)
    mean = vb.iso8608_psd(1 / lam_c, vb.iso8608_gd0(c))
    print(f"ISO 8608 class {c} (generated): Gd(n) = {gd:.3e} m^3 (class mean {mean:.3e})")

spec = vb.profile_psd(profile)
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.loglog(spec.n, spec.psd, label=profile.name)
ax.axvline(1 / lam_c, color="C3", ls="--", label=f"n = 3 Hz / 50 mph ({lam_c / ft:.1f} ft)")
ax.set(xlabel="spatial frequency n (cycles/m)", ylabel="elevation PSD (m³)")
ax.legend()
plt.show()

# %% [markdown]
# The parameter is easy to compute, but a single number at one spatial frequency cannot
# see where along the road the features sit nor the neighbouring content the bridge also
# responds to (the notes' later "phase angle" study); the IRI comparison below shows how
# weakly a roughness index constrains the amplification.
#
# ## Two profiles with equal IRI
#
# The band $n_c(1 \pm 0.2)$, $n_c$ = 3 Hz / 50 mph, is removed with `vb.bandstop`; the
# result is scaled back to the original IRI with `vb.scale_to_iri` (the golden car is
# linear, so the IRI scales with the amplitude).

# %%
iri0 = vb.iri(profile, unit="in/mi").value
stopped = vb.bandstop(profile, frequency=F_BRIDGE, speed=50 * mph, rel_width=0.2)
equal = vb.scale_to_iri(stopped, iri0, unit="in/mi")
print(f"IRI: original {iri0:.1f} in/mi, band-stopped {vb.iri(stopped, unit='in/mi').value:.1f}, "
      f"rescaled {vb.iri(equal, unit='in/mi').value:.1f} "
      f"(factor {equal.metadata['iri_scale']:.3f})")

bridge = vb.examples.notes_bridge_140ft()
vehicles = {"golden car (200 slinch sprung)": vb.GoldenCar(200 * slinch),
            "test truck": vb.examples.notes_test_truck()}
speeds = {"720 in/s": SPEED, "50 mph": 50 * mph}


def daf(vehicle, road, speed):
    with warnings.catch_warnings():
        warnings.simplefilter("error", vb.LiftOffWarning)   # these cases stay on the road
        r = vb.crossing_response(bridge, vehicle, road, speed)
    return r, r.daf(static="beam")


rows, runs = {}, {}
for vname, veh in vehicles.items():
    for sname, v in speeds.items():
        (r0, d0), (r1, d1) = daf(veh, profile, v), daf(veh, equal, v)
        rows[vname, sname] = {"DAF original": d0, "DAF equal-IRI filtered": d1, "ratio": d0 / d1}
        runs[vname, sname] = (r0, r1)
equal_iri = pd.DataFrame(rows).T
equal_iri["notes (original, filtered)"] = ["1.295, 1.071", "", "2.067, 1.168", ""]
print(equal_iri.round(3).to_string())

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 3.5), sharey=True)
for ax, vname in zip(axes, vehicles):
    r0, r1 = runs[vname, "720 in/s"]
    for r, label in ((r0, "original"), (r1, "band-stopped, same IRI")):
        ax.plot(r.position / ft, -r.displacement / r.static_displacement("beam"), label=label)
    ax.set(title=f"{vname}, 720 in/s", xlabel="vehicle position (ft)")
axes[0].set_ylabel("deflection / static (down +)")
axes[0].legend()
plt.show()

# %% [markdown]
# Why the IRI cannot tell them apart: the golden car weighs wavelengths from about 1 to
# 30 m (its body and wheel-hop humps, `vb.iri_gain`), so a ±20 % band around 24 ft is a
# small part of the IRI (removing it lowers the IRI by about a sixth here), but it is
# the part that resonates the bridge.

# %%
lam = np.geomspace(0.5, 60, 400)
fig, ax = plt.subplots(figsize=(7, 3))
ax.semilogx(lam / ft, vb.iri_gain(lam, moving_average=0.25))
lo, hi = vb.band_edges(frequency=F_BRIDGE, speed=50 * mph)
ax.axvspan(1 / hi / ft, 1 / lo / ft, color="C3", alpha=0.3, label="removed band")
ax.set(xlabel="wavelength (ft)", ylabel="IRI gain (slope/slope)")
ax.legend()
plt.show()

# %% [markdown]
# ## Band-pass worst case at IRI 71 in/mi
#
# Only the content that forces 3 Hz at 720 in/s ($\lambda$ = 20 ft, ±20 %) is kept, and
# the result scaled to IRI 71 in/mi -- a "good" road by IRI.

# %%
passed = vb.scale_to_iri(vb.bandpass(profile, frequency=F_BRIDGE, speed=SPEED, rel_width=0.2),
                         71.0, unit="in/mi")
print(f"band-pass profile: IRI {vb.iri(passed, unit='in/mi').value:.1f} in/mi, "
      f"RMS {np.std(passed.elevation) / inch:.4f} in")
worst = {}
for vname, veh in vehicles.items():
    r, d = daf(veh, passed, SPEED)
    worst[vname] = {"DAF": d, "DAF (notes' window)": r.daf(static="beam", window="notes"),
                    "DAF (model static)": r.daf(static="model")}
worst = pd.DataFrame(worst).T
print(worst.round(3).to_string())
print("notes: max amplification 1.168")

# %% [markdown]
# ## Agreement with the notes
#
# Full run (I-76 span 3, IRI 218 in/mi; rescale factor 1.19), at 720 in/s: golden car
# 1.236 vs 1.123, test truck 2.017 vs 1.150 (notes 1.295 vs 1.071 and 2.067 vs 1.168);
# band-pass at IRI 71 in/mi: test truck 1.458, golden car 1.082 (notes 1.168).
#
# * **Agrees**: 24.4 ft / 7.45 m for 3 Hz at 50 mph; two profiles with the same IRI give
#   very different amplification, and the difference is larger with the heavier,
#   bridge-tuned test truck -- with the truck our pair (2.017 vs 1.150) is within 3 % of
#   the notes'. The notes' speed is not stated; at 50 mph the truck's pair is 1.971 vs
#   1.262, so 720 in/s is the likely one.
# * **Differs, golden car**: our contrast (1.236 vs 1.123) is smaller than the notes'
#   (1.295 vs 1.071); the golden car's mass in the notes is unknown (we use 200 slinch
#   sprung, 230 slinch total) and its DAF depends on it.
# * **Differs, band-pass worst case**: with the test truck our DAF at IRI 71 is 1.458,
#   well above the notes' 1.168, and the golden car gives 1.082. A one-span record has
#   only seven 20 ft cycles, and the IRI of the band-passed record depends on how the
#   filter treats its ends, so the amplitude at IRI 71 -- and with it the DAF -- is not
#   tied down; the notes' claim that IRI < 72 in/mi bounds the amplification near 1.17
#   does not hold for the test truck here.
