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
# # IRI and ISO 8608: profile library, phase angle, profile position, parameter table
#
# The study notes ("Profile Characterization -- IRI and ISO 8608") build artificial
# road profiles whose *frequency content* is set by the ISO 8608 displacement PSD
#
# $$G_d(n) = G_d(n_0)\,(n/n_0)^{-w}, \qquad n_0 = 0.1\ \text{cycles/m},$$
#
# and whose *roughness* is then set by scaling them to a target IRI (the golden car is
# linear, so IRI is proportional to amplitude). The waviness $w$ decides how the
# variance is shared between long and short wavelengths; the IRI decides how much
# variance there is. The random phases of the harmonics decide *where along the road*
# each feature sits.
#
# This notebook reproduces the four parts of that study with vbictl:
#
# 1. a **profile library** over IRI (50--400 in/mi), waviness (1.5--4.0) and random
#    realisations, with its PSDs (the notes' waviness plot);
# 2. the **phase-angle study**: many random-phase profiles at one IRI and $w$ and the
#    resulting spread of the dynamic amplification, the maximum and minimum cases, and
#    the same at constant PSD instead of constant IRI;
# 3. the **profile-position study**: one profile shifted under the bridge;
# 4. the notes' **parameter table** (IRI, $w$, bridge frequency 1--6 Hz, bridge mass
#    1500--2500 slinch, vehicle mass 10--300 slinch) as one labelled `vb.sweep`.
#
# Throughout, the **spread over realisations is reported, not averaged away**: the
# notes' conclusion is that the phases matter so much that a profile's effect on a
# bridge cannot be predicted from its frequency content alone.
#
# Amplification follows the notes' tables: maximum midspan deflection over the whole
# crossing divided by the static midspan deflection of the elastic beam under the truck's
# weight, $WL^3/48EI$ (`static="beam"`).
#
# Set `VBICTL_QUICK=1` for a small, fast version (what the test suite runs).

# %%
import os
import time
import warnings

import matplotlib.pyplot as plt
import numpy as np

import vbictl as vb
from vbictl.units import ft, inch, iri_to_in_per_mi, slinch

QUICK = os.environ.get("VBICTL_QUICK") == "1"
T0 = time.perf_counter()
# the notes' parameter table ("IRI and ISO 8608"): lower bound, upper bound, step
NOTES_TABLE = {"iri": (50, 400, None), "waviness": (1.5, 4.0, 0.5),
               "bridge_frequency": (1, 6, 1), "bridge_mass": (1500, 2500, 500),
               "vehicle_mass": (10, 300, 50)}

SPEED = vb.examples.NOTES_SPEED          # 720 in/s (41 mph)
APPROACH = vb.examples.NOTES_APPROACH    # 100 ft of approach before the span
bridge = vb.examples.notes_bridge_140ft()   # 140 ft, 2000 slinch, 3.0 Hz, one mode
truck = vb.examples.notes_test_truck()      # 200 slinch, 3.2 Hz, 20 % damping
L = bridge.length
print(f"bridge: {L / ft:.0f} ft, f1 = {bridge.frequencies[0]:.3f} Hz, "
      f"mass {bridge.mass / slinch:.0f} slinch; truck {truck.mass / slinch:.0f} slinch, "
      f"speed {SPEED / inch:.0f} in/s; approach {APPROACH / ft:.0f} ft")
print("quick mode" if QUICK else "full study")

# %% [markdown]
# ## 1. The profile library
#
# `vb.profile_library` draws one ISO 8608 profile per (waviness, realisation) and scales
# it to every target IRI, so profiles with the same $(w, r)$ share their phases and
# differ only in amplitude. The profiles are as long as the road the truck crosses
# (100 ft approach + 140 ft span + 2 m), so the IRI is the IRI *of the bridge and its
# approach* -- the quantity the notes propose to use.

# %%
IRIS = [50, 100, 200, 400] if QUICK else [50, 100, 150, 200, 250, 300, 400]
WAVINESSES = [1.5, 2.5, 4.0] if QUICK else [1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
N_REAL = 2 if QUICK else 6
LENGTH = APPROACH + L + 2.0
DX = 1 * inch
library = vb.profile_library(IRIS, WAVINESSES, N_REAL, length=LENGTH, dx=DX, seed=2026)
print(f"{len(library)} profiles: {len(IRIS)} IRIs x {len(WAVINESSES)} wavinesses x "
      f"{N_REAL} realisations, {LENGTH / ft:.1f} ft at {DX / inch:g} in")
check = library[IRIS[1], WAVINESSES[0], 0]
print(f"check: IRI of {check.name!r} = {vb.iri(check, unit='in/mi').value:.2f} in/mi")
assert abs(vb.iri(check, unit="in/mi").value - IRIS[1]) < 0.01
# the library spans the notes' IRI and waviness bounds (the table in section 4)
assert (min(IRIS), max(IRIS)) == NOTES_TABLE["iri"][:2]
assert (min(WAVINESSES), max(WAVINESSES)) == NOTES_TABLE["waviness"][:2]

# %% [markdown]
# ### The waviness plot
#
# PSDs of the library at one IRI (200 in/mi), one curve per waviness (the Welch PSD of
# each realisation, then the mean over realisations, smoothed in 1/3-octave bands). At
# equal IRI, a larger $w$ puts much more power into the long wavelengths and less into
# the short ones; all curves cross near the wavelengths the golden car is most sensitive
# to (about 2--20 m), which is exactly why they have the same IRI. The dashed line marks
# the bridge-critical wavelength $v/f_b$ = 20 ft at 720 in/s.

# %%
iri_plot = 200
fig, ax = plt.subplots(figsize=(7.5, 4.5))
rows, plotted, curves = [], [], []
for w in WAVINESSES:
    spectra = [vb.profile_psd(library[iri_plot, w, r], segment_length=LENGTH / 2)
               for r in range(N_REAL)]
    mean = vb.profiles.ProfileSpectrum(n=spectra[0].n, psd=np.mean([s.psd for s in spectra], 0))
    sm = mean.smooth(1 / 3)
    # only the generated band: beyond ISO 8608's 2.83 cycles/m the profiles hold no power,
    # and the estimate there is leakage, orders of magnitude down (to 1e-21 ft^3/cycle)
    keep = (sm.n > 0) & (sm.n <= vb.ISO8608_BAND[1])
    ax.loglog(sm.n[keep] * ft, sm.psd[keep] / ft**3, label=f"w = {w:g}")
    plotted.append(sm.psd[keep] / ft**3)
    curves.append((sm.n[keep], sm.psd[keep]))
    fit = vb.fit_iso8608(library[iri_plot, w, 0], segment_length=LENGTH / 2)
    rows.append((w, library[iri_plot, w, 0].metadata["iri_scale"], fit.gd0 * 1e6,
                 fit.waviness, fit.road_class))
low = min(float(p.min()) for p in plotted)
ax.set_ylim(bottom=low / 2)
# the axis spans the profiles' power, not the leakage beyond their band
assert ax.get_ylim()[0] > 1e-12 * max(float(p.max()) for p in plotted)
lam_c = vb.critical_wavelength(bridge.frequencies[0], SPEED)
ax.axvline(ft / lam_c, color="k", ls="--", lw=0.8)
ax.text(ft / lam_c, ax.get_ylim()[0] * 3, f" v/f_b = {lam_c / ft:.0f} ft", fontsize=8)
# the generator's band ends at 2.83 cycles/m (ISO 8608), 0.86 cycles/ft
ax.set_xlim(right=0.9)
ax.set_xlabel("spatial frequency (cycles/ft)")
ax.set_ylabel("elevation PSD (ft$^3$/cycle)")
ax.set_title(f"ISO 8608 profiles scaled to IRI = {iri_plot} in/mi")
ax.legend()
plt.show()
print(" w    fitted Gd(n0) (1e-6 m^3)  fitted w   class")
for w, _, gd, wfit, cls in rows:
    print(f"{w:4.1f}   {gd:12.1f}            {wfit:5.2f}     {cls}")
# the text above: at equal IRI a larger w has more power at the longest wavelengths plotted
# and less at the shortest; the curves cross at about 2-20 m (to the metre)
psd = np.array([c[1] for c in curves])
assert np.all(np.diff(psd[:, 0]) > 0) and np.all(np.diff(psd[:, -1]) < 0)
crossings = [1 / curves[0][0][k] for a in range(len(psd)) for b in range(a + 1, len(psd))
             for k in np.flatnonzero(np.diff(np.sign(psd[a] - psd[b])))]
print(f"the curves cross at wavelengths {min(crossings):.1f} to {max(crossings):.1f} m")
assert 2 <= round(min(crossings)) and round(max(crossings)) <= 20, crossings

# %% [markdown]
# ### Amplification over the library
#
# Every profile of the library crossed by the test truck, in one vectorised batch. Each
# dot is one realisation: at a given IRI and $w$ the realisations spread apart, the more the
# rougher the road; in the full run (6 realisations) the spread at the highest IRI is of the
# order of the whole trend from the lowest IRI to the highest (printed below). Crossings in
# which the linear model would need a negative tyre force (wheel lift-off: the heavy truck
# on a very rough road, IRI 300 in/mi or more) are drawn hollow -- the model keeps the wheel
# on the road, so those values are not physical.

# %%
keys = list(library)
with warnings.catch_warnings():
    warnings.simplefilter("ignore", vb.LiftOffWarning)   # reported per crossing below
    res = vb.batch_crossings(bridge, truck, [library[k] for k in keys], SPEED,
                             bridge_start=APPROACH, static="beam")
daf_lib = dict(zip(keys, res["daf"]))
lift_lib = dict(zip(keys, res["lift_off"]))
fig, axes = plt.subplots(1, len(WAVINESSES), figsize=(2.6 * len(WAVINESSES), 3.6),
                         sharey=True)
for ax, w in zip(axes, WAVINESSES):
    for r in range(N_REAL):
        x = np.array(IRIS, float) * (1 + 0.02 * (r - N_REAL / 2))   # jitter for visibility
        y = [daf_lib[i, w, r] for i in IRIS]
        filled = [not lift_lib[i, w, r] for i in IRIS]
        ax.scatter(x, y, s=14, facecolors=["C0" if f else "none" for f in filled],
                   edgecolors="C0")
    ax.set_title(f"w = {w:g}")
    ax.set_xlabel("IRI (in/mi)")
axes[0].set_ylabel("amplification (beam static)")
fig.suptitle("test truck at 720 in/s over the library (hollow: lift-off)")
plt.show()
print(f"amplification over the library: {res['daf'].min():.3f} to {res['daf'].max():.3f}; "
      f"lift-off in {int(res['lift_off'].sum())} of {len(keys)} crossings")
for w in WAVINESSES:
    spread = [np.ptp([daf_lib[i, w, r] for r in range(N_REAL)]) for i in IRIS]
    trend = np.mean([daf_lib[IRIS[-1], w, r] - daf_lib[IRIS[0], w, r] for r in range(N_REAL)])
    print(f"  w = {w:g}: spread between realisations (max - min) at each IRI: "
          + ", ".join(f"{s:.3f}" for s in spread)
          + f"; trend of the mean from {IRIS[0]} to {IRIS[-1]} in/mi {trend:.3f}")
    # the text above: the spread grows with the IRI; in the full run it reaches, at the
    # highest IRI, the order of the trend (between half and twice it)
    assert np.all(np.diff(spread) > 0), spread
    if not QUICK:
        assert 0.5 < spread[-1] / trend < 2, (spread[-1], trend)
# lift-off only on very rough roads (the text above)
assert all(i >= 300 for (i, _w, _r), lifted in lift_lib.items() if lifted)

# %% [markdown]
# ## 2. Phase angle
#
# Fix IRI and waviness and draw many profiles that differ only in their random phases
# (`vb.monte_carlo(..., vary=("phase",))`: each sample is a new realisation, scaled to the
# IRI). The notes do not state the IRI and $w$ of this figure; we use 150 in/mi and
# $w = 2$ (a typical road) on the notes' 140 ft bridge with the test truck.

# %%
N_PHASE = 12 if QUICK else 200
IRI_PHASE, W_PHASE = 150.0, 2.0
scenario = vb.Scenario(iri=IRI_PHASE, waviness=W_PHASE, seed=11)
mc = vb.monte_carlo(N_PHASE, scenario, vary=("phase",), seed=5, static="beam")
summary = vb.summarize(mc)
print(f"{N_PHASE} random-phase profiles at IRI {IRI_PHASE:g} in/mi, w = {W_PHASE:g}:")
print(summary.loc[["daf", "im"], ["mean", "std", "min", "p5", "p50", "p95", "max"]].round(3))
print(f"P(IM > 33 %) = {summary.loc['im', 'P(IM > 33%)']:.2f}; "
      f"lift-off in {int(mc.lift_off.sum())} of {N_PHASE}")

# %%
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.hist(mc.daf, bins=8 if QUICK else 30, color="C0", alpha=0.8)
for p, ls in ((5, ":"), (50, "--"), (95, ":")):
    ax.axvline(summary.loc["daf", f"p{p}"], color="k", ls=ls, lw=0.8)
ax.set_xlabel("amplification (beam static)")
ax.set_ylabel("profiles")
ax.set_title(f"same IRI ({IRI_PHASE:g} in/mi) and waviness ({W_PHASE:g}), random phases")
plt.show()

# %% [markdown]
# ### The maximum and minimum cases
#
# The two extreme realisations are rebuilt from the scenario (`Scenario.build`) and
# crossed again with the full time history: same IRI, same spectrum, very different
# bridge response -- because in one the features near 20 ft wavelength happen to line up
# in phase while the truck is on the span.

# %%
i_max, i_min = int(np.argmax(mc.daf.values)), int(np.argmin(mc.daf.values))
fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
extremes = {}
for i, label, c in ((i_max, "max", "C3"), (i_min, "min", "C2")):
    real = int(mc.realisation[i])
    b_, v_, prof, spd, start = scenario.build(realisation=real)
    resp = vb.crossing_response(b_, v_, prof, spd, bridge_start=start)
    extremes[label] = resp.daf(static="beam")
    ax1.plot(prof.distance / ft, prof.elevation / inch, c, lw=0.8,
             label=f"{label}: realisation {real}")
    ax2.plot(resp.position / ft, resp.displacement / inch, c,
             label=f"{label}: amplification {extremes[label]:.3f}")
smooth = vb.crossing_response(bridge, truck, None, SPEED, bridge_start=APPROACH)
ax2.plot(smooth.position / ft, smooth.displacement / inch, "k:", lw=1, label="smooth road")
for ax in (ax1, ax2):
    ax.axvspan(APPROACH / ft, (APPROACH + L) / ft, color="0.92", zorder=0)
ax1.set_ylabel("elevation (in)")
ax1.legend(fontsize=8)
ax2.set_ylabel("midspan deflection (in)")
ax2.set_xlabel("front axle station (ft); grey: the span")
ax2.legend(fontsize=8)
plt.show()
print(f"max case {extremes['max']:.3f}, min case {extremes['min']:.3f}, "
      f"smooth road {smooth.daf(static='beam'):.3f}")
assert np.isclose(extremes["max"], float(mc.daf.max()), rtol=1e-9)

# %% [markdown]
# ### Constant PSD instead of constant IRI
#
# Scaling every realisation to the same IRI changes its PSD level a little (each draw's
# IRI differs). The notes repeat the study "with constant profile displacement PSD":
# every profile has the same $G_d(n_0)$ and $w$ and only the phases change, so the IRI
# now varies too. `Scenario` always scales to the IRI, so these profiles are drawn with
# `vb.iso8608_profile` at the $G_d(n_0)$ whose mean IRI is the target, and crossed with
# `vb.batch_crossings`.

# %%
raw = [vb.iso8608_profile(LENGTH, DX, gd0=1e-4, waviness=W_PHASE, seed=1000 + k)
       for k in range(N_PHASE)]
raw_iri = np.array([vb.iri(p, unit="in/mi").value for p in raw])
gd0_const = 1e-4 * (IRI_PHASE / raw_iri.mean()) ** 2   # IRI scales with sqrt(Gd)
const = [p.scale(np.sqrt(gd0_const / 1e-4)) for p in raw]
const_iri = raw_iri * np.sqrt(gd0_const / 1e-4)
with warnings.catch_warnings():
    warnings.simplefilter("ignore", vb.LiftOffWarning)
    res_c = vb.batch_crossings(bridge, truck, const, SPEED, bridge_start=APPROACH,
                               static="beam")
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
ax1.hist([mc.daf, res_c["daf"]], bins=8 if QUICK else 25,
         label=["constant IRI", "constant PSD"])
ax1.set_xlabel("amplification (beam static)")
ax1.legend()
ax2.scatter(const_iri, res_c["daf"], s=10)
ax2.set_xlabel("IRI of the profile (in/mi)")
ax2.set_ylabel("amplification")
ax2.set_title(f"constant PSD: Gd(n0) = {gd0_const * 1e6:.1f}e-6 m$^3$, w = {W_PHASE:g}")
plt.show()
corr = np.corrcoef(const_iri, res_c["daf"])[0, 1]
print(f"constant PSD: amplification {res_c['daf'].min():.3f} to {res_c['daf'].max():.3f} "
      f"(mean {res_c['daf'].mean():.3f}, std {res_c['daf'].std(ddof=1):.3f}); "
      f"IRI {const_iri.min():.0f} to {const_iri.max():.0f} in/mi; "
      f"correlation of amplification with IRI {corr:.2f}")

# %% [markdown]
# ## 3. Profile position
#
# The notes then keep one profile and shift it under the bridge ("starting position
# varied, i.e. profile shifted on bridge"), with the parameter set they list just before
# it: bridge 2.08 Hz, 2320 slinch, 140 ft; truck 200 slinch, 2.8 Hz, 20 % damping; a
# 100 ft approach. A sweep over the `offset` parameter moves the same realisation by
# whole samples; a Monte Carlo over random offsets gives the spread.

# %%
pos_scenario = vb.Scenario(bridge_frequency=2.08, bridge_mass=2320 * slinch,
                           vehicle_frequency=2.8, vehicle_damping=0.2,
                           iri=IRI_PHASE, waviness=W_PHASE, realisation=3, seed=11)
# the notes' parameter block (fnb, fnv, mb, blength, mt, dt, approach_length)
b_pos, v_pos, _, speed_pos, start_pos = pos_scenario.build()
assert round(b_pos.frequencies[0], 6) == 2.08 and round(b_pos.mass / slinch, 6) == 2320
assert round(b_pos.length / ft, 6) == 140 and round(start_pos / ft, 6) == 100
assert round(v_pos.mass / slinch, 6) == 200 and round(v_pos.frequencies[0], 6) == 2.8
assert round(v_pos.damping_ratio, 6) == 0.2 and speed_pos == SPEED
offsets = np.arange(0.0, 100.01, 10.0 if QUICK else 1.0) * ft
pos = vb.sweep({"offset": offsets}, pos_scenario, static="beam")
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.plot(offsets / ft, pos.daf, "o-" if QUICK else "-", ms=3)
ax.set_xlabel("profile shift (ft)")
ax.set_ylabel("amplification (beam static)")
ax.set_title("one ISO 8608 profile (IRI 150 in/mi, w = 2) shifted under the 2.08 Hz bridge")
plt.show()
print(f"profile shifted 0 to 100 ft: amplification {float(pos.daf.min()):.3f} to "
      f"{float(pos.daf.max()):.3f}; IRI of the crossed road "
      f"{float(iri_to_in_per_mi(pos.profile_iri.min())):.0f} to "
      f"{float(iri_to_in_per_mi(pos.profile_iri.max())):.0f} in/mi")

# %%
mc_pos = vb.monte_carlo(N_PHASE, pos_scenario, vary=("offset",), offset_range=(0, 100 * ft),
                        seed=8, static="beam")
print("random shifts in [0, 100 ft] of the same profile:")
print(vb.summarize(mc_pos).loc[["daf", "im"], ["mean", "std", "min", "p5", "p95", "max"]]
      .round(3))

# %% [markdown]
# ## 4. The parameter table as a sweep
#
# | | lower | upper | step | units |
# |---|---|---|---|---|
# | profile IRI | 50 | 400 | varies | in/mi |
# | profile waviness $w$ | 1.5 | 4.0 | 0.5 | |
# | bridge natural frequency | 1 | 6 | 1 | Hz |
# | bridge mass | 1500 | 2500 | 500 | slinch |
# | vehicle mass | 10 | 300 | 50 | slinch |
#
# The vehicle frequency (3.2 Hz), damping (20 %), speed (720 in/s), span (140 ft) and
# approach (100 ft) keep the notes' values. Each cell is crossed with several random
# realisations -- a dimension of the result, so the spread stays visible. The full
# grid (7 IRIs x 6 wavinesses x 6 frequencies x 3 bridge masses x 7 vehicle masses x
# 3 realisations = 15 876 crossings) runs in vectorised chunks; quick mode runs a small
# corner of it.

# %%
if QUICK:
    grid = {"iri": [100.0, 300.0], "waviness": [2.0, 3.0], "bridge_frequency": [2.0, 3.0],
            "bridge_mass": [2000 * slinch], "vehicle_mass": [60 * slinch, 200 * slinch],
            "realisation": [0, 1]}
else:
    grid = {"iri": [50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 400.0],
            "waviness": [1.5, 2.0, 2.5, 3.0, 3.5, 4.0],
            "bridge_frequency": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            "bridge_mass": np.array([1500, 2000, 2500]) * slinch,
            "vehicle_mass": np.array([10, 60, 110, 160, 210, 260, 300]) * slinch,
            "realisation": [0, 1, 2]}
# the grid against the notes' table: within its bounds; in the full run the bounds and steps
# (the vehicle masses in steps of 50 from 10, ending at the bound 300), 15 876 crossings
for name, (lo, hi, step) in NOTES_TABLE.items():
    values = np.round(np.asarray(grid[name]) / (slinch if "mass" in name else 1), 9)
    assert lo <= values.min() and values.max() <= hi, name
    if not QUICK:
        assert np.isclose(values.min(), lo) and np.isclose(values.max(), hi), name
        if step is not None:
            assert np.allclose(np.diff(values)[:-1 if name == "vehicle_mass" else None], step)
t = time.perf_counter()
ds = vb.sweep(grid, vb.Scenario(seed=11), static="beam")
if not QUICK:
    assert ds.daf.size == 15876
elapsed = time.perf_counter() - t
# US units on display: masses in slinch
ds = ds.assign_coords(bridge_mass=("bridge_mass", ds.bridge_mass.values / slinch,
                                   {"units": "slinch"}),
                      vehicle_mass=("vehicle_mass", ds.vehicle_mass.values / slinch,
                                    {"units": "slinch"}))
ds.iri.attrs["units"] = "in/mi"
ds.bridge_frequency.attrs["units"] = "Hz"
print(f"{ds.daf.size} crossings in {elapsed:.1f} s; dims {dict(ds.sizes)}")
print(f"amplification {float(ds.daf.min()):.3f} to {float(ds.daf.max()):.3f}; "
      f"lift-off in {int(ds.lift_off.sum())} cells")
print(ds.daf)

# %% [markdown]
# ### Amplification against bridge frequency and IRI
#
# The worst and best realisation in each cell (`max`/`min` over the `realisation`
# dimension), for the middle bridge mass and the notes' 200 slinch truck (or the
# nearest vehicle mass in the grid). The notes give no result of this sweep; what it shows
# is summarised below the figure.

# %%
mid = ds.sel(bridge_mass=2000.0, vehicle_mass=200.0 if QUICK else 210.0, method="nearest")
fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
for ax, iri_val in zip(axes, [float(ds.iri[0]), float(ds.iri[-1])]):
    cell = mid.sel(iri=iri_val)
    for k, w in enumerate(cell.waviness.values):
        c = f"C{k}"
        cell.daf.sel(waviness=w).max("realisation").plot(ax=ax, color=c, label=f"w = {w:g}")
        cell.daf.sel(waviness=w).min("realisation").plot(ax=ax, color=c, ls="--")
    ax.set_title(f"IRI {iri_val:g} in/mi (solid: worst, dashed: best realisation)",
                 fontsize=9)
    ax.set_ylabel("amplification (beam static)")
axes[0].legend(fontsize=8)
plt.show()

# %%
from IPython.display import Markdown, display  # noqa: E402

others = [d for d in mid.daf.dims if d != "bridge_frequency"]
by_f = mid.daf.mean(others).to_series()        # over IRI, waviness and realisations
spread_mid = mid.daf.max("realisation") - mid.daf.min("realisation")
spread_lo, spread_hi = (float(spread_mid.sel(iri=i).max()) for i in (ds.iri[0], ds.iri[-1]))
# the amplification rises with the bridge frequency up to 3 Hz, the truck's resonance ...
assert np.all(np.diff(by_f.loc[:3.0]) > 0), by_f
if not QUICK:
    # ... but the 3 Hz bridge is not the worst: every stiffer bridge gives a higher mean
    assert np.all(by_f.loc[4.0:] > by_f.loc[3.0]), by_f
# the spread between realisations grows with the IRI: its median over the grid's cells
grid_spread = ds.daf.max("realisation") - ds.daf.min("realisation")
spread_by_iri = grid_spread.median([d for d in grid_spread.dims if d != "iri"]).values
assert np.all(np.diff(spread_by_iri) > 0), spread_by_iri
display(Markdown(
    f"Mean amplification over the IRIs, wavinesses and realisations ({float(mid.bridge_mass):g} "
    f"slinch bridge, {float(mid.vehicle_mass):g} slinch truck), by bridge frequency: "
    + ", ".join(f"{f:g} Hz {v:.3f}" for f, v in by_f.items())
    + ". It rises up to 3 Hz, where the bridge is in resonance with the truck (3.2 Hz) and "
    "forced by the 20 ft wavelengths at 720 in/s"
    + ("" if QUICK else f"; the 3 Hz bridge is nevertheless not the worst: every stiffer one "
       f"gives a higher mean (highest at {float(by_f.idxmax()):g} Hz)")
    + ". The spread between the realisations grows with the IRI: its median over the grid's "
    "cells is " + ", ".join(f"{v:.3f}" for v in spread_by_iri) + " at IRI "
    + ", ".join(f"{float(i):g}" for i in ds.iri) + f" in/mi (for these masses at most "
    f"{spread_lo:.3f} at {float(ds.iri[0]):g} in/mi, up to {spread_hi:.3f} at "
    f"{float(ds.iri[-1]):g} in/mi)."))

# %% [markdown]
# ### Amplification over IRI and vehicle mass (worst realisation)

# %%
worst = ds.daf.max("realisation").sel(bridge_mass=2000.0, method="nearest")
worst.sel(bridge_frequency=3.0).plot(x="iri", y="vehicle_mass", col="waviness",
                                     col_wrap=3 if not QUICK else None, cmap="viridis",
                                     figsize=(11, 6) if not QUICK else (8, 3))
plt.show()
spread = (ds.daf.max("realisation") - ds.daf.min("realisation"))
print(f"spread between realisations (max - min amplification per cell): "
      f"median {float(spread.median()):.3f}, largest {float(spread.max()):.3f}")
physical = ds.daf.where(~ds.lift_off)   # lift-off cells are not physical: left out here
at = np.unravel_index(int(np.nanargmax(physical.values)), ds.daf.shape)
print(f"worst cell without lift-off (amplification {float(physical.max()):.3f}):",
      ", ".join(f"{d} = {float(ds[d][i]):g}" for d, i in zip(ds.daf.dims, at)))

# %% [markdown]
# ## Agreement with the notes
#
# * **Agrees.** The phase angle has a large effect on the bridge response (the numbers
#   below, from the cells above): at fixed IRI and waviness (and at fixed PSD) the
#   amplification varies over a range wider than the mean dynamic increment itself, and
#   shifting one profile along the bridge does the same. As in the notes, the waviness plot
#   shows $w$ moving the power between long and short wavelengths at equal IRI. The
#   conclusion stands: *analyse the individual measured profile with a vehicle-bridge
#   model* rather than predicting amplification from IRI and $w$; hence the spread is
#   reported (min, percentiles, max, P(IM > 33 %)), not averaged away.
# * **Differs.** The numbers are not the notes' (they give plots, no values): our
#   profiles are new random draws (seeded), scaled to the IRI of the 240 ft the truck
#   actually crosses; the notes' generator had a known spectral taper (see the data
#   README for `iso-iri/`). The notes integrated with forward Euler and omitted the
#   convective term $v\varphi'q$ in the contact-point rate; vbictl uses RK4 on a grid
#   with a node at every profile sample and keeps the term. The IRI and $w$ of the
#   notes' phase-angle figures are not given, so 150 in/mi and $w = 2$ are our choice.
#   Cells with wheel lift-off are counted and flagged, not silently kept.

# %%
studies = {"random phases, constant IRI": mc.daf.values, "random phases, constant PSD":
           np.asarray(res_c["daf"]), "one profile shifted 0-100 ft": pos.daf.values.ravel(),
           "one profile, random shifts": mc_pos.daf.values}
p_exceed = float(summary.loc["im", "P(IM > 33%)"])
# notes, "Phase Angle": "the phase angle of the profile can have a large effect on bridge
# response", and the profile shifted on the bridge gives "large variation" -- in each study
# the range of the amplification exceeds its mean dynamic increment (DAF - 1); at one IRI and
# w the phases alone decide whether the IM exceeds AASHTO's 33 %
for name, d in studies.items():
    assert np.ptp(d) > np.mean(d) - 1, (name, np.ptp(d), np.mean(d))
assert 0 < p_exceed < 1, p_exceed
display(Markdown("\n".join(
    f"* {name}: amplification {d.min():.3f} to {d.max():.3f} (range {np.ptp(d):.3f}; mean "
    f"dynamic increment {np.mean(d) - 1:.3f})" for name, d in studies.items())
    + f"\n\nAt IRI {IRI_PHASE:g} in/mi and w = {W_PHASE:g}, {p_exceed:.0%} of the random-phase "
    "profiles exceed AASHTO's 33 % (IM), the others do not."))
print(f"notebook ran in {time.perf_counter() - T0:.1f} s "
      f"({'quick' if QUICK else 'full'} mode)")
