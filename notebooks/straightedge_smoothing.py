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
# # Straightedge criteria: does grinding to a smoothness spec reduce the amplification?
#
# Many states specify local smoothness as a straightedge criterion -- a largest
# deviation (1/8 in or 1/4 in) under a straightedge of given length (10 ft or 16 ft) --
# because the IRI averages over long sections and misses local defects. The study notes
# ("Profile Smoothing -- Straightedge Criteria") take a real bridge profile, "smooth" it
# to meet such criteria and compare the bridge response:
#
# | criterion | notes' amplification |
# |---|---|
# | 1/8 in over 10 ft | 1.92 |
# | 1/16 in over 10 ft | 1.6 |
# | 1/8 in, longer straightedge | 1.4 |
# | 20 ft straightedge | 1.27 |
#
# Here the profile is the measured **I-76 span 3** (the notes' "real profile"), the bridge
# the notes' 140 ft span (2000 slinch, 3 Hz, one mode, undamped) and the vehicle the
# notes' test truck (200 slinch, 3.2 Hz, 20 % damping) at 720 in/s. The notes do not say
# how long the "longer" straightedge was; we take 16 ft, the other common spec length.
# The 20 ft case keeps the 1/8 in tolerance.
#
# **Smoothing = grinding, as a machine can cut it.** `vb.grind` only ever removes material
# (the ground surface is never above the original) until the rolling-straightedge deviation
# (ASTM E1274 style: end wheels $L_s$ apart, centre-wheel reading) is within the tolerance
# everywhere, and leaves a surface a diamond grinder can cut: `vb.DEFAULT_MACHINE` (12 ft
# bogie wheelbase, 1/4 in per pass) cannot cut a notch or trench narrower than its head
# paths, and the ground surface is kept no rougher than the road (largest slope and IRI
# not higher). `method="optimal"` removes the *least* such material (a sparse linear
# program, HiGHS), `method="iterative"` is a ProVAL-like heuristic that cuts with the
# machine's head paths; `method="unconstrained"`, the pointwise least material that a
# grinder could not cut, is shown once for comparison. The material removed is reported.
#
# Amplification as in the notes' tables: maximum midspan deflection over the crossing
# divided by the static midspan deflection of the elastic beam under the truck's weight,
# $WL^3/48EI$ (`static="beam"`).

# %%
import os
import time
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl.units import ft, inch, lbf

QUICK = os.environ.get("VBICTL_QUICK") == "1"
T0 = time.perf_counter()

bridge = vb.examples.notes_bridge_140ft()
truck = vb.examples.notes_test_truck()
SPEED = vb.examples.NOTES_SPEED
L = bridge.length

# %% [markdown]
# ## The profile
#
# The reference data are public files that vbictl does not ship:
# `vb.datasets.load_profile` reads the I-76 record from `$VBICTL_DATA`, a `shared/data`
# checkout or the user cache, or downloads it from its pinned source (checked against its
# SHA-256). Only when it can be had from none of these (offline, no copy) the notebook
# falls back to a seeded, generated ISO 8608 profile of the same length, spacing and IRI
# as the I-76 span, and says so -- the numbers are then *not* comparable with the notes.

# %%
I76_IRI = 218.8   # in/mi, the IRI of I76-span3.csv (for the fallback)
try:
    profile = vb.datasets.load_profile("i76/I76-span3.csv", label="I-76 span 3")  # inches
    REAL = True
    print(f"read {profile.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    gen = vb.iso8608_profile(1679.1 * inch, 25e-3, road_class="C", waviness=2.0, seed=76,
                             name="generated stand-in for I-76 span 3")
    profile = vb.scale_to_iri(gen, I76_IRI, unit="in/mi")
    REAL = False
    print(f"NOTE: {exc}\nUsing a seeded generated ISO 8608 profile scaled to IRI "
          f"{I76_IRI} in/mi instead -- results are NOT the notes' profile")
print(f"{profile.name}: {len(profile)} samples at {profile.dx / inch:.4f} in, "
      f"{profile.start / inch:g} to {profile.end / inch:.1f} in; "
      f"IRI {vb.iri(profile, unit='in/mi').value:.1f} in/mi; "
      f"elevation range {np.ptp(profile.elevation) / inch:.3f} in")

# %% [markdown]
# ### The approach
#
# The I-76 file covers only the span: 0 to 1679.1 in, 0.9 in short of the 1680 in
# (140 ft) span. We do **not** invent road that was not measured:
#
# * **main case** -- the truck starts at the span entry (`bridge_start = 0`, the first
#   sample) with its body at rest in static equilibrium, $z = r(0)$, $\dot z = 0$
#   (`start="rest"`, the notes' start and every notebook's on the span) -- exactly what
#   a level, smooth approach at the first sample's elevation would deliver -- and the
#   crossing ends when the axle reaches the
#   last measured sample (`until=profile.end`, 0.9 in before the far support; the maximum
#   is reached long before);
# * **sensitivity** -- vbictl's default start: equilibrium *riding the profile's first
#   slope*, $\dot z = v\,r'(0)$, as if the truck had been travelling on that grade.
#   For the measured profile the two differ a little; for a ground profile whose first
#   interval is a grinding cut the default would give the truck a large, spurious initial
#   vertical velocity, which is why it is not the main case.
#
# The approach of a real bridge is not smooth, so neither case is "the" answer; both are
# printed.

# %%
def cross(p, start="rest"):
    """The truck over profile ``p`` from the span entry; ``start`` "rest" or "slope"."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)   # reported in the tables
        return vb.crossing_response(bridge, truck, p, SPEED, bridge_start=0.0, until=p.end,
                                    start=start)


original = cross(profile)
original_slope = cross(profile, start="slope")
print(f"original profile: max deflection {original.max_displacement / inch:.4f} in, "
      f"amplification {original.daf(static='beam'):.3f} "
      f"(notes' window, entry to 0.55 L: {original.daf(static='beam', window='notes'):.3f}); "
      f"starting in equilibrium on the first slope: {original_slope.daf(static='beam'):.3f}")
print(f"static beam deflection WL^3/48EI = {original.static_displacement('beam') / inch:.4f} in")
if REAL:   # the approach (above): on the measured profile the two starts differ "a little"
    assert abs(original.daf("beam") - original_slope.daf("beam")) < 0.05

# %% [markdown]
# ## Straightedge check of the original
#
# The rolling straightedge deviation (positive: a dip under the edge; negative: a bump)
# for the 10 ft, 1/8 in criterion.

# %%
chk = vb.check_straightedge(profile, 10 * ft, inch / 8)
print(chk.summary())
table = chk.violations.copy()
for col in ("start", "end", "station"):
    table[col] = table[col] / ft
table["max_deviation"] = table["max_deviation"] / inch
table.columns = ["start (ft)", "end (ft)", "station (ft)", "max deviation (in)"]
table.round(3).head(20)

# %% [markdown]
# ## Grinding to each criterion
#
# For each criterion both grinding methods; each ground profile is checked (it must pass)
# and crossed by the truck. Material removed is per unit width of the wheel path,
# $\int r\,dx$ (in$^2$ = in$^3$ per inch of width), with the largest depth and the length
# of road touched.

# %%
CRITERIA = [("1/8 in / 10 ft", 10 * ft, inch / 8, 1.92),
            ("1/16 in / 10 ft", 10 * ft, inch / 16, 1.6),
            ("1/8 in / 16 ft", 16 * ft, inch / 8, 1.4),
            ("1/8 in / 20 ft", 20 * ft, inch / 8, 1.27)]
METHODS = ("optimal", "iterative")

rows, ground, responses = [], {}, {}
rows.append({"criterion": "original", "method": "-", "amplification": original.daf("beam"),
             "notes": np.nan, "max defl. (in)": original.max_displacement / inch,
             "removed (in^2)": 0.0, "max depth (in)": 0.0, "ground length (ft)": 0.0,
             "min contact (kip)": original.contact_force.min() / (1000 * lbf),
             "lift-off": original.lift_off})
for label, length, tol, notes in CRITERIA:
    for method in METHODS:
        t = time.perf_counter()
        g = vb.grind(profile, length, tol, method=method)
        t_grind = time.perf_counter() - t
        assert g.check().passed and np.all(g.profile.elevation <= profile.elevation + 1e-15)
        r = cross(g.profile)
        ground[label, method], responses[label, method] = g, r
        rows.append({"criterion": label, "method": method, "amplification": r.daf("beam"),
                     "notes": notes, "max defl. (in)": r.max_displacement / inch,
                     "removed (in^2)": g.volume / inch**2, "max depth (in)": g.max_depth / inch,
                     "ground length (ft)": g.ground_length / ft,
                     "min contact (kip)": r.contact_force.min() / (1000 * lbf),
                     "lift-off": r.lift_off})
        print(f"{label:16s} {method:9s}: amplification {r.daf('beam'):.3f} (notes {notes}), "
              f"removed {g.volume / inch**2:7.2f} in^2, max depth {g.max_depth / inch:.3f} in, "
              f"{g.iterations} rounds, {t_grind:.2f} s")
results = pd.DataFrame(rows)
results.round(3)

# %% [markdown]
# ### What the machine changes
#
# The same criterion ground without the machine's constraints: the least material if each
# 1 in sample could be lowered on its own. It meets the specification with less material,
# but with notches a sample wide (the machine's "excess sag" measures them: zero for any
# surface the machine can leave), and its slope steps reach the truck's damper as force
# steps.

# %%
free = vb.grind(profile, 10 * ft, inch / 8, method="unconstrained")
machine_cut = ground["1/8 in / 10 ft", "optimal"]
cut_stats = {}
for label, g in (("unconstrained", free), ("machine-cut", machine_cut)):
    r = cross(g.profile)
    cut_stats[label] = {"daf": r.daf("beam"), "min_contact": r.contact_force.min(),
                        "sag": vb.DEFAULT_MACHINE.excess_sag(profile, g.profile)}
    print(f"{label:14s}: removed {g.volume / inch**2:6.2f} in^2, steepest slope "
          f"{np.max(np.abs(np.diff(g.profile.elevation))) / profile.dx:.3f} (road "
          f"{np.max(np.abs(np.diff(profile.elevation))) / profile.dx:.3f}), IRI "
          f"{vb.iri(g.profile, unit='in/mi').value:.0f} in/mi (road "
          f"{vb.iri(profile, unit='in/mi').value:.0f}), excess sag "
          f"{vb.DEFAULT_MACHINE.excess_sag(profile, g.profile) / inch:.3f} in, amplification "
          f"{r.daf('beam'):.3f}, min contact {r.contact_force.min() / (1000 * lbf):.1f} kip"
          f"{' (lift-off)' if r.lift_off else ''}")
# the text above: the unconstrained grind meets the spec with less material but leaves
# notches (excess sag > 0, none on the machine-cut surface), whose slope steps reach the
# damper as force steps (a lower least contact force)
assert free.check().passed and free.volume < machine_cut.volume
assert cut_stats["machine-cut"]["sag"] < 1e-9 * inch < cut_stats["unconstrained"]["sag"]
if REAL:
    assert cut_stats["unconstrained"]["min_contact"] < cut_stats["machine-cut"]["min_contact"]
worst = int(np.argmax(free.depth))
window = slice(max(0, worst - 60), worst + 60)
fig, ax = plt.subplots(figsize=(9, 3))
xw = profile.distance[window] / ft
ax.plot(xw, profile.elevation[window] / inch, color="0.5", lw=1, label="original")
ax.plot(xw, free.profile.elevation[window] / inch, "C3", lw=0.9, label="unconstrained")
ax.plot(xw, machine_cut.profile.elevation[window] / inch, "C0", lw=1.2, label="machine-cut")
ax.set_xlabel("station (ft)")
ax.set_ylabel("elevation (in)")
ax.set_title("1/8 in / 10 ft around the deepest unconstrained cut")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ### Profiles and removal depths (optimal grinding)

# %%
fig, axes = plt.subplots(len(CRITERIA), 1, figsize=(9, 2.1 * len(CRITERIA)), sharex=True)
x = profile.distance / ft
for ax, (label, *_rest) in zip(axes, CRITERIA):
    g = ground[label, "optimal"]
    ax.plot(x, profile.elevation / inch, color="0.6", lw=0.8, label="original")
    ax.plot(x, g.profile.elevation / inch, "C0", lw=0.9, label=f"ground, {label}")
    ax.fill_between(x, g.profile.elevation / inch, profile.elevation / inch, color="C3",
                    alpha=0.6, lw=0, label="removed")
    ax.set_ylabel("elev. (in)")
    ax.legend(fontsize=7, loc="upper right", ncol=3)
axes[-1].set_xlabel("station on the span (ft)")
fig.suptitle(f"{profile.name}: least-material grinding to each criterion")
plt.show()

# %% [markdown]
# ### Bridge response

# %%
fig, ax = plt.subplots(figsize=(9, 4))
ax.plot(original.position / ft, original.displacement / inch, color="0.4", lw=1.2,
        label=f"original ({original.daf('beam'):.2f})")
for k, (label, *_rest) in enumerate(CRITERIA):
    r = responses[label, "optimal"]
    ax.plot(r.position / ft, r.displacement / inch, f"C{k}", lw=0.9,
            label=f"{label} ({r.daf('beam'):.2f})")
ax.axhline(-original.static_displacement("beam") / inch, color="k", ls=":", lw=0.8,
           label="static, $WL^3/48EI$")
ax.set_xlabel("truck position on the span (ft)")
ax.set_ylabel("midspan deflection (in)")
ax.set_title("test truck at 720 in/s, optimal grinding (amplification in brackets)")
ax.legend(fontsize=8)
plt.show()

# %%
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.8))
labels = [c[0] for c in CRITERIA]
xi = np.arange(len(labels))
for k, method in enumerate(METHODS):
    sub = results[results.method == method]
    ax1.bar(xi + (k - 0.5) * 0.35, sub.amplification, 0.35, label=method)
    ax2.bar(xi + (k - 0.5) * 0.35, sub["removed (in^2)"], 0.35, label=method)
ax1.scatter(xi, [c[3] for c in CRITERIA], color="k", marker="_", s=400, zorder=3,
            label="notes")
ax1.axhline(original.daf("beam"), color="0.4", ls="--", lw=0.8, label="original")
ax1.set_ylim(0, 1.1 * original.daf("beam"))
ax1.set_ylabel("amplification (beam static)")
ax2.set_ylabel("material removed (in$^3$ per in width)")
for ax in (ax1, ax2):
    ax.set_xticks(xi, labels, rotation=15, fontsize=8)
    ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ### Why the two methods differ
#
# The least-material grind cuts exactly enough to bring every straightedge reading to the
# tolerance and no more, so it leaves the long undulations that fit under the edge. The
# heuristic over-cuts (to 0.9 of the tolerance, pass after pass) and so removes more of
# the long-wavelength content too -- typically more material *and* a lower
# amplification. A specification only guarantees the criterion, so the optimal grind
# is the one that shows what the criterion itself achieves. Even the least-material
# grind is not unique: the linear program can have many optima of equal volume (in
# development, two LP formulations returned 1/8 in / 20 ft grinds of identical volume
# with amplifications 1.32 and 1.24), so differences of a few hundredths between
# criteria are within the freedom the criterion leaves.
#
# The tighter and longer criteria remove the 20 ft wavelength features that excite the
# 3 Hz bridge at 720 in/s ($v/f_b$ = 20 ft). A sinusoid of amplitude $A$ and wavelength
# $\lambda$ reads $A\,(1 - \cos(\pi L_s/\lambda))$ on a rolling straightedge of length
# $L_s$, so a criterion of tolerance $t$ allows amplitudes up to
# $t / (1 - \cos(\pi L_s/\lambda))$: at 20--24 ft wavelength a 10 ft edge lets through
# two to two and a half times the amplitude a 20 ft edge does, and at longer wavelengths
# the short edge is nearly blind (while a 20 ft edge cannot see a 10 ft wavelength at
# all -- each criterion has its blind spots).

# %%
print("largest amplitude (in) of a sinusoid that passes 1/8 in on a rolling straightedge")
print("wavelength   " + "   ".join(f"{ls:2d} ft edge" for ls in (10, 16, 20)))
passes = {}
for lam in (10, 20, 24, 40, 60):
    gains = [1 - np.cos(np.pi * ls / lam) for ls in (10, 16, 20)]
    passes[lam] = dict(zip((10, 16, 20), gains))
    print(f"{lam:6d} ft   " + "   ".join(f"{0.125 / g:10.3f}" if g > 1e-9 else f"{'any':>10s}"
                                         for g in gains))
# the text above: v/f_b = 20 ft; at 20-24 ft a 10 ft edge lets through two to two and a half
# times the amplitude a 20 ft edge does; a 20 ft edge cannot see a 10 ft wavelength
assert round(vb.critical_wavelength(bridge.frequencies[0], SPEED) / ft, 6) == 20
assert [round(passes[lam][20] / passes[lam][10], 1) for lam in (20, 24)] == [2.0, 2.5]
assert passes[10][20] < 1e-9

# %% [markdown]
# ### Cut edges, tyre contact and lift-off
#
# The sprung-mass truck has its damper on the contact point's vertical rate, so a step in
# slope is a step in contact force, $c\,v\,\Delta r'$. The unconstrained grind's notches are
# such steps (its crossing above shows it); the machine-cut grinds have none -- their
# steepest slope is below the road's (printed below). A real tyre envelops short features;
# the 250 mm moving average that the IRI applies for that reason is used here as a
# sensitivity: on machine-cut surfaces it changes nothing that matters.

# %%
def envelope(p, base=0.25):
    """The profile under a ``base`` m moving average (the IRI's tyre-enveloping filter)."""
    k = max(1, round(base / p.dx))
    z = np.pad(p.elevation, (k // 2, k - 1 - k // 2), mode="edge")
    return vb.Profile(np.convolve(z, np.ones(k) / k, mode="valid"), dx=p.dx, start=p.start,
                      name=f"{p.name} (250 mm average)")


steepest = np.max(np.abs(np.diff(profile.elevation))) / profile.dx
print(f"steepest slope between samples: original {steepest:.3f}")
env_change, cut_slopes = [], []
for (label, method), g in ground.items():
    slope = np.max(np.abs(np.diff(g.profile.elevation))) / profile.dx
    r = cross(envelope(g.profile))
    env_change.append(abs(r.daf("beam") - responses[label, method].daf("beam")))
    cut_slopes.append(slope)
    print(f"{label:16s} {method:9s}: steepest {slope:.3f}; with 250 mm averaging "
          f"amplification {r.daf('beam'):.3f} (raw {responses[label, method].daf('beam'):.3f}), "
          f"min contact {r.contact_force.min() / (1000 * lbf):6.1f} kip"
          f"{' (lift-off)' if r.lift_off else ''}")
# the text above: the machine-cut grinds' steepest slope is below the road's, and the 250 mm
# average changes nothing that matters (at most 0.01 in amplification)
# (the machine's rule is "never steeper than the road": on a generated stand-in, whose
# steepest interval the grinds may keep, the two are equal)
assert max(cut_slopes) <= steepest
if REAL:
    assert max(cut_slopes) < steepest and max(env_change) < 0.01, (cut_slopes, env_change)

# %% [markdown]
# ### Sensitivity: the start condition, and the sliding straightedge
#
# The optimal grinds crossed again with vbictl's default start (equilibrium on the first
# slope of the *ground* profile). In the full run, the 1/8 in / 10 ft criterion is also
# ground for a *sliding* straightedge (every point under every chord checked), which is
# stricter than the rolling one.

# %%
for label, *_rest in CRITERIA:
    g = ground[label, "optimal"]
    r = cross(g.profile, start="slope")
    print(f"{label:16s} optimal, start on the first slope: amplification {r.daf('beam'):.3f} "
          f"(start at rest: {responses[label, 'optimal'].daf('beam'):.3f}; first slope of the "
          f"ground profile {g.profile.slopes[0]:+.4f})")
if not QUICK:
    g = vb.grind(profile, 10 * ft, inch / 8, method="optimal", kind="sliding")
    r = cross(g.profile)
    print(f"sliding 1/8 in / 10 ft, optimal: amplification {r.daf('beam'):.3f}, removed "
          f"{g.volume / inch**2:.2f} in^2, max depth {g.max_depth / inch:.3f} in")
    # the text above: the sliding straightedge is stricter -- more material than rolling
    assert g.volume > machine_cut.volume

# %% [markdown]
# ## Grinding for the bridge instead of for a specification
#
# A straightedge specification limits deviations under an edge, whatever their wavelength;
# the bridge cares about the wavelengths near $v/f_b$. `vb.grind_for_bridge` asks the
# question directly: the least machine-cut grinding (no rougher than the road, no wheel
# lift-off) that brings the truck's amplification under a target, a linear program on the
# crossing's exact response to the profile, re-simulated with `crossing_response`. Its
# vehicle starts as `crossing_response` does by default (in equilibrium riding the first
# slope), so the specification grinds are compared here with that start too. Targets: the
# amplification the best specification grind above reaches, and AASHTO's 1.33.

# %%
best_spec = min(CRITERIA, key=lambda c: cross(ground[c[0], "optimal"].profile,
                                              "slope").daf("beam"))
spec_daf = cross(ground[best_spec[0], "optimal"].profile, "slope").daf("beam")
spec_volume = ground[best_spec[0], "optimal"].volume
print(f"original, start on the first slope: amplification {original_slope.daf('beam'):.3f}")
print(f"best specification grind ({best_spec[0]}): amplification {spec_daf:.3f}, removed "
      f"{spec_volume / inch**2:.1f} in^2")
bridge_grinds = {}
for target in (spec_daf, 1.33):
    t = time.perf_counter()
    res = vb.grind_for_bridge(profile, bridge, truck, [SPEED], bridge_start=0.0,
                              until=profile.end, target=target, static="beam")
    bridge_grinds[target] = res
    print(f"bridge-aware grind to {target:.3f}: amplification {res.worst_daf:.3f} "
          f"(re-simulated; LP within {res.lp_difference:.0e}), removed "
          f"{res.volume / inch**2:.1f} in^2 = {res.volume / spec_volume:.0%} of the "
          f"specification grind, max depth {res.max_depth / inch:.3f} in, ground length "
          f"{res.ground_length / ft:.1f} ft, {res.lp['rounds']} LP rounds, "
          f"{time.perf_counter() - t:.1f} s")
res = bridge_grinds[spec_daf]
cplt = res.plot(title="I-76 span 3: the least grinding that reaches amplification "
                f"{spec_daf:.2f}")
plt.show()

# %%
from IPython.display import Markdown, display  # noqa: E402

aware, aashto = bridge_grinds[spec_daf], bridge_grinds[1.33]
spec_length = ground[best_spec[0], "optimal"].ground_length
for target, res in bridge_grinds.items():
    assert res.worst_daf <= target + 1e-3, (target, res.worst_daf)   # the target is reached
if REAL:
    # the text below: a fraction (under half) of the specification grind's material, over a
    # shorter length; the AASHTO target with less still
    assert aware.volume < 0.5 * spec_volume and aware.ground_length < spec_length
    assert aashto.volume < aware.volume
display(Markdown(
    f"The bridge-aware grind reaches the best specification's amplification ({spec_daf:.3f}) "
    f"with {aware.volume / spec_volume:.0%} of its material ({aware.volume / inch**2:.1f} "
    f"against {spec_volume / inch**2:.1f} in$^2$), concentrated where the response is made "
    f"(the figure's cut panel: {aware.ground_length / ft:.1f} ft of road touched against "
    f"{spec_length / ft:.1f} ft), and the AASHTO target 1.33 with less still "
    f"({aashto.volume / inch**2:.1f} in$^2$, {aashto.volume / spec_volume:.0%}): the notes' "
    "observation that the bridge-critical wavelengths are what matter, turned into a cut a "
    "contractor can make."))

# %% [markdown]
# ## Agreement with the notes
#
# The summary below is written from this run's numbers (the tables above); the asserts in
# the same cell stop the notebook if a statement no longer holds.

# %%
NOTES_ORIGINAL = 2.13   # notes, "Contact force without bridge response": I-76 span 3, SS model
labels = [c[0] for c in CRITERIA]
notes_daf = np.array([c[3] for c in CRITERIA])   # notes, "Straightedge Criteria"
opt = np.array([responses[c, "optimal"].daf("beam") for c in labels])
itr = np.array([responses[c, "iterative"].daf("beam") for c in labels])
vol_opt = np.array([ground[c, "optimal"].volume for c in labels])
vol_itr = np.array([ground[c, "iterative"].volume for c in labels])
below = notes_daf - opt                  # how far below the notes' values
method_gap = opt - itr                   # the heuristic's lower amplification
steps = -np.diff(opt[1:])                # one of the three stricter criteria to the next
machine_gap = abs(cut_stats["unconstrained"]["daf"] - cut_stats["machine-cut"]["daf"])
daf0 = original.daf("beam")
left = (opt[0] - 1) / (daf0 - 1)         # the 1/8 in / 10 ft grind's share of the original's

if REAL:
    # notes, "Straightedge Criteria": 1.92 > 1.6 > 1.4 > 1.27 -- ours in the same order,
    # each below the notes' (measured 0.041-0.127 below; not pinned closer: least-material
    # grinding is not unique, and which optimum a solver release returns moves these)
    assert np.all(np.diff(opt) < 0), opt
    assert np.all((below > 0) & (below < 0.2)), below
    # longer edges (16, 20 ft) beat the tighter tolerance on the 10 ft edge
    assert max(opt[2:]) < opt[1]
    # notes: "The smoothed profile performs better, but still results in an amplification of
    # 1.92" -- the 1/8 in / 10 ft grind leaves most of the original's dynamic part
    assert left > 0.5, left
    # the heuristic removes more material and lowers the amplification more, at most by
    # more than a step between the three stricter criteria; the machine constraint changes
    # it too -- each by at least the smallest gap to the notes' values (so that gap is not
    # over-read)
    assert np.all(vol_itr > vol_opt) and np.all(method_gap > 0)
    assert method_gap.max() > steps.max() and machine_gap >= below.min()
    # the original: about 2.0, below the notes' 2.13
    assert round(daf0, 1) == 2.0 and daf0 < NOTES_ORIGINAL

fmt = ", ".join
display(Markdown(f"""
{"I-76 span 3" if REAL else "**Generated stand-in profile -- not comparable with the notes; "
 "the statements below are checked only on I-76 span 3.**"} ({"quick" if QUICK else "full"}
run).

* **Agrees.** With least-material, machine-cut grinding the amplifications follow the
  notes' order -- {fmt(f"{a:.3f}" for a in opt)} against the notes'
  {fmt(f"{a:g}" for a in notes_daf)} -- and each is below the notes' value by
  {below.min():.2f} to {below.max():.2f}: longer edges ({opt[2]:.3f}, {opt[3]:.3f}) beat a
  tighter tolerance on a short edge ({opt[1]:.3f}), because they see the 20 ft wavelengths
  that excite the bridge. The notes' conclusion stands: a 1/8 in / 10 ft spec leaves most of
  the amplification ({left:.0%} of the original's dynamic part, {daf0:.3f} to
  {opt[0]:.3f}); stricter or longer straightedges remove more of it.
* **Differs.** The notes do not say how their profiles were "smoothed" (nor the length
  of the "longer" straightedge, taken here as 16 ft). Grinding by a heuristic instead of by
  least material lowers the amplification by a further {method_gap.min():.2f} to
  {method_gap.max():.2f}, with {(vol_itr / vol_opt).min():.1f} to
  {(vol_itr / vol_opt).max():.1f} times the material (the heuristic's wider cuts remove more
  of the long waves) -- at most more than the step from one of the three stricter criteria
  to the next ({steps.min():.2f} to {steps.max():.2f}) -- and grinding sample by sample instead of
  to what a machine can cut changes it again (1/8 in / 10 ft:
  {cut_stats["unconstrained"]["daf"]:.3f} against {cut_stats["machine-cut"]["daf"]:.3f}),
  so a close match to the notes' numbers should not be over-read. Our original-profile
  amplification ({daf0:.3f}) is below the notes' {NOTES_ORIGINAL} for the same profile: the
  notes integrate with forward Euler and omit the convective term $v\\varphi'q$, and their
  start condition on the span is not stated (ours: at rest at the span entry; the start in
  equilibrium on the first slope, {original_slope.daf("beam"):.3f}, is printed too). Where
  the contact force of the linear model goes negative (wheel lift-off) it is flagged in
  the table, not hidden. Without the shared data the notebook runs on a generated stand-in
  and none of these comparisons applies.
"""))

# %%
print(results[["criterion", "method", "amplification", "notes", "removed (in^2)",
               "lift-off"]].round(3).to_string(index=False))
for target, res in bridge_grinds.items():
    print(f"bridge-aware grind to {target:.3f} (start on the first slope): amplification "
          f"{res.worst_daf:.3f}, removed {res.volume / inch**2:.1f} in^2")
print(f"notebook ran in {time.perf_counter() - T0:.1f} s ({'quick' if QUICK else 'full'} mode; "
      f"{'I-76 data' if REAL else 'generated fallback profile'})")
