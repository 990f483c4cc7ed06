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
# say what mass their golden car had. The crossings run at the notes' 720 in/s (and at
# 50 mph for comparison), the vehicle entering with the profile's first sample at rest
# (`start="rest"`, the gallery's convention for a record that begins at the span); DAF = max
# midspan deflection over the notes' static $W L^3 / 48 EI$ (`static="beam"`, $W$ the
# vehicle's total weight). The summary at the end is written from this run's numbers.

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
START = "rest"
# notes, "Profile Characterization: IRI": DAF (original, equal-IRI filtered), and the
# band-pass profile's "max amplification" at IRI 71 in/mi
NOTES_EQUAL_IRI = {"golden car (200 slinch sprung)": (1.295, 1.071), "test truck": (2.067, 1.168)}
NOTES_BANDPASS = 1.168

# The data: a local copy ($VBICTL_DATA, shared/data) or the cache, else a pinned download.
try:
    measured = vb.datasets.load_profile("i76/I76-span3.csv")
    REAL = True
    print(f"profile: {measured.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    measured = vb.iso8608_profile(L - 1 * inch, 0.025, road_class="B", seed=76,
                                  name="generated ISO B")
    REAL = False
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
# notes, "Profile Characterization Parameter 1": 24.4 ft or 7.45 meters
assert round(lam_c / ft, 1) == 24.4 and round(lam_c, 2) == 7.45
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
iri_stopped, iri_equal = (vb.iri(p, unit="in/mi").value for p in (stopped, equal))
print(f"IRI: original {iri0:.1f} in/mi, band-stopped {iri_stopped:.1f} "
      f"({100 * (1 - iri_stopped / iri0):.1f} % lower), rescaled {iri_equal:.1f} "
      f"(factor {equal.metadata['iri_scale']:.3f})")
assert abs(iri_equal - iri0) < 0.05   # two profiles with the same IRI, as the notes'

bridge = vb.examples.notes_bridge_140ft()
vehicles = {"golden car (200 slinch sprung)": vb.GoldenCar(200 * slinch),
            "test truck": vb.examples.notes_test_truck()}
speeds = {"720 in/s": SPEED, "50 mph": 50 * mph}


def daf(vehicle, road, speed):
    with warnings.catch_warnings():
        warnings.simplefilter("error", vb.LiftOffWarning)   # these cases stay on the road
        r = vb.crossing_response(bridge, vehicle, road, speed, start=START)
    return r, r.daf(static="beam")


rows, runs = {}, {}
for vname, veh in vehicles.items():
    for sname, v in speeds.items():
        (r0, d0), (r1, d1) = daf(veh, profile, v), daf(veh, equal, v)
        rows[vname, sname] = {"DAF original": d0, "DAF equal-IRI filtered": d1, "ratio": d0 / d1}
        runs[vname, sname] = (r0, r1)
equal_iri = pd.DataFrame(rows).T
equal_iri["notes (original, filtered)"] = [
    ", ".join(f"{d:.3f}" for d in NOTES_EQUAL_IRI[v]) if s == "720 in/s" else ""
    for v, s in equal_iri.index]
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
# small part of the IRI (removing it lowers the IRI by about a sixth here, printed above),
# but it is the part that resonates the bridge.

# %%
if REAL:   # "about a sixth" (the text above): the band-stopped IRI against the original
    assert abs((1 - iri_stopped / iri0) - 1 / 6) < 0.03, iri_stopped / iri0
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
iri_passed = vb.iri(passed, unit="in/mi").value
passed_edge = passed.metadata["filter"]["edge_length"]
print(f"band-pass profile: IRI {iri_passed:.1f} in/mi, RMS {np.std(passed.elevation) / inch:.4f} "
      f"in, filter end effects reach {passed_edge / ft:.0f} ft from each end")
worst = {}
for vname, veh in vehicles.items():
    r, d = daf(veh, passed, SPEED)
    worst[vname] = {"DAF": d, "DAF (notes' window)": r.daf(static="beam", window="notes"),
                    "DAF (model static)": r.daf(static="model")}
worst = pd.DataFrame(worst).T
print(worst.round(3).to_string())
print(f"notes: max amplification {NOTES_BANDPASS}")

# %% [markdown]
# ## Agreement with the notes
#
# The summary below is written from this run's numbers (the tables above); the asserts in
# the same cell stop the notebook if a statement no longer holds.

# %%
from IPython.display import Markdown, display  # noqa: E402

GC, TT = vehicles
golden = vehicles[GC]


def pct(a, b):
    """``a`` relative to ``b``, %."""
    return 100 * (a / b - 1)


def pair(vname, sname):
    return equal_iri.loc[(vname, sname), ["DAF original", "DAF equal-IRI filtered"]].to_numpy()


def worst_dev(vname, sname):
    """Largest deviation (%) of the (original, filtered) pair from the notes'."""
    return max(abs(pct(a, b)) for a, b in zip(pair(vname, sname), NOTES_EQUAL_IRI[vname]))


tt720, tt50, gc720 = pair(TT, "720 in/s"), pair(TT, "50 mph"), pair(GC, "720 in/s")
notes_tt, notes_gc = NOTES_EQUAL_IRI[TT], NOTES_EQUAL_IRI[GC]
ratio_notes = {v: n[0] / n[1] for v, n in NOTES_EQUAL_IRI.items()}
bp_tt, bp_gc = worst.loc[TT], worst.loc[GC]
TOL_TRUCK = 3.0   # %, the tolerance this summary claims for the test truck's pair

if REAL:
    # notes, "Correlation between IRI and dynamic amplification": the same IRI, very
    # different amplification -- the filtered profile's DAF lower, for both vehicles at both
    # speeds ...
    assert (equal_iri["DAF equal-IRI filtered"] < equal_iri["DAF original"]).all(), equal_iri
    # ... "even more pronounced with a heavier vehicle" (the test truck), at 720 in/s
    assert equal_iri.loc[(TT, "720 in/s"), "ratio"] > equal_iri.loc[(GC, "720 in/s"), "ratio"]
    # notes (same section): test truck 2.067 vs 1.168 -- ours within TOL_TRUCK at 720 in/s,
    # and closer to them than at 50 mph (the notes give no speed for this study)
    assert worst_dev(TT, "720 in/s") < TOL_TRUCK, tt720
    assert worst_dev(TT, "720 in/s") < worst_dev(TT, "50 mph"), (tt720, tt50)
    # notes (same section): golden car 1.295 vs 1.071 -- our contrast is smaller
    assert equal_iri.loc[(GC, "720 in/s"), "ratio"] < ratio_notes[GC], gc720
    # notes, "Profile with good IRI causing large dynamic amplification": max amplification
    # 1.168 at IRI 71 -- the test truck exceeds it by more than 10 % (in the notes' window
    # too), the golden car stays below it (every DAF reference)
    assert bp_tt["DAF"] > 1.1 * NOTES_BANDPASS and bp_tt["DAF (notes' window)"] > NOTES_BANDPASS
    assert (bp_gc < NOTES_BANDPASS).all(), bp_gc

summary = rf"""
{"I-76 span 3" if REAL else "**Generated stand-in profile -- not comparable with the notes; "
 "the statements below are checked only on I-76 span 3.**"} ({"quick" if QUICK else "full"}
run): IRI {iri0:.1f} in/mi, band-stopped {iri_stopped:.1f}, rescale factor
{equal.metadata['iri_scale']:.3f}; DAF over the notes' static $WL^3/48EI$, the vehicle
starting at rest at the span entry.

| 720 in/s | vbictl: original | equal-IRI filtered | notes: original | filtered |
|---|---|---|---|---|
| golden car | {gc720[0]:.3f} | {gc720[1]:.3f} | {notes_gc[0]:.3f} | {notes_gc[1]:.3f} |
| test truck | {tt720[0]:.3f} | {tt720[1]:.3f} | {notes_tt[0]:.3f} | {notes_tt[1]:.3f} |
| band-pass, IRI 71: test truck | {bp_tt["DAF"]:.3f} | | {NOTES_BANDPASS:.3f} | |
| band-pass, IRI 71: golden car | {bp_gc["DAF"]:.3f} | | | |

* **Agrees**: 3 Hz at 50 mph is {lam_c / ft:.1f} ft / {lam_c:.2f} m, as in the notes. Two
  profiles with the same IRI give different amplification -- the filtered one lower, with
  both vehicles at both speeds -- and the difference is much larger with the heavier,
  bridge-tuned test truck (original / filtered {equal_iri.loc[(TT, "720 in/s"), "ratio"]:.2f}
  against {equal_iri.loc[(GC, "720 in/s"), "ratio"]:.2f} for the golden car; notes
  {ratio_notes[TT]:.2f} and {ratio_notes[GC]:.2f}). With the truck our pair, {tt720[0]:.3f} vs
  {tt720[1]:.3f}, is within {TOL_TRUCK:.0f} % of the notes' ({pct(tt720[0], notes_tt[0]):+.1f} %
  and {pct(tt720[1], notes_tt[1]):+.1f} %). The notes do not state the speed of this study; at
  50 mph the truck's pair is {tt50[0]:.3f} vs {tt50[1]:.3f} ({pct(tt50[0], notes_tt[0]):+.1f} %
  and {pct(tt50[1], notes_tt[1]):+.1f} %), so 720 in/s, the speed of the notes' other studies,
  fits the pair better (largest deviation {worst_dev(TT, "720 in/s"):.1f} % against
  {worst_dev(TT, "50 mph"):.1f} %).
* **Differs, golden car**: our contrast ({gc720[0]:.3f} vs {gc720[1]:.3f}, ratio
  {equal_iri.loc[(GC, "720 in/s"), "ratio"]:.2f}) is smaller than the notes'
  ({notes_gc[0]:.3f} vs {notes_gc[1]:.3f}, ratio {ratio_notes[GC]:.2f}); the golden car's mass
  in the notes is unknown (we use {golden.sprung_mass / slinch:.0f} slinch sprung,
  {(golden.sprung_mass + golden.unsprung_mass) / slinch:.0f} slinch total) and its DAF
  depends on it.
* **Differs, band-pass worst case**: at IRI {iri_passed:.0f} in/mi the test truck's DAF is
  {bp_tt["DAF"]:.3f} ({bp_tt["DAF (notes' window)"]:.3f} in the notes' window,
  {bp_tt["DAF (model static)"]:.3f} over the model's static deflection),
  {pct(bp_tt["DAF"], NOTES_BANDPASS):.0f} % above the notes' {NOTES_BANDPASS:.3f}; the golden
  car gives {bp_gc["DAF"]:.3f}, below it. The notes' claim that an IRI under 72 in/mi bounds
  the amplification near 1.17 does not hold for the test truck here. The one-span record
  holds only {L / (20 * ft):.0f} cycles of the 20 ft wavelength, and the band-pass filter's
  end effects reach {passed_edge / ft:.0f} ft from each end, so the amplitude at IRI 71 -- and
  with it the DAF -- is set by a short, filtered record. The notes' {NOTES_BANDPASS:.3f} is
  also exactly their test truck's equal-IRI filtered value, which may be a copy slip in the
  notes.
"""
display(Markdown(summary))
