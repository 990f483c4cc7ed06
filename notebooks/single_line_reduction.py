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
# # Methods of reducing a bridge to a single line
#
# A real bridge is three-dimensional: a load near midspan is shared by several girders,
# a load near a support much less. A single-line girder cannot represent that, but for
# estimating dynamic amplification an adequate reduction may exist. The study notes
# propose two measurable parameters:
#
# * the **midspan point stiffness** $k$ along the path of travel (load over deflection,
#   both at midspan), which gives an equivalent $EI$;
# * the **first bending frequency** $f$, which with that $EI$ gives the equivalent mass.
#
# This is the notes' `bridge2beam`, offered by vbictl under two named calibrations:
#
# * `"beam"`: the Euler-Bernoulli beam's static midspan stiffness is $k$:
#   $EI = kL^3/48$;
# * `"mode"`: the first *modal* stiffness seen at midspan is $k$: $EI = 2kL^3/\pi^4$
#   (what the notes' scripts used).
#
# Either way $\bar m = EI\,(\pi/(2L^2 f))^2$ recovers $f$ exactly, and the two $EI$ differ
# by $96/\pi^4 = 0.9855$. The notes then multiply $k$ by a **stiffness factor** and look for
# the factor that best matches a 3D finite-element model of a 40 ft single span: 4.07 for
# the whole displacement history, 1.04 near midspan ($\pm 3\,\%$ of the span), 1.12 for the
# displacement amplification -- and plan a comparison of factors 1 and 1.2 with the
# amplification taken "from on-bridge to 5 % after midspan".
#
# **There is no 3D FE model here.** The notes' FE results are not part of the shared
# data, so the factors 4.07, 1.04 and 1.12 cannot be re-derived. What this notebook does
# instead, and says so: it runs the notes' factors through the line model, then shows
# `vb.calibrate` (a bounded least-squares fit of the stiffness factor to a reference
# history or amplification) recovering (a) a *known* factor from a synthetic reference and
# (b) the factor that makes the one-mode line match a *richer* model, a many-mode
# finite-element beam (`ContinuousBeam`) -- whose answer is expected near 1 (or
# $96/\pi^4$), since it differs from the line model only by its higher modes.

# %%
import os
import time
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl.units import ft, inch, lbf, slinch

QUICK = os.environ.get("VBICTL_QUICK") == "1"
T0 = time.perf_counter()
warnings.simplefilter("ignore", vb.LiftOffWarning)   # lift-off is counted and reported below

L = 40 * ft
K_MID = 587723 * lbf / inch        # measured midspan stiffness
F_BRIDGE = 9.94                    # Hz
SPEED = vb.examples.NOTES_SPEED    # 720 in/s
BRIDGE_START = vb.examples.NOTES_BRIDGE_START   # 320 ft into the validation profile
# The notes' vehicle for this span: kt = 879292 lb/in, mt = 200 slinch, ct = 2652.23
# (labelled "damping ratio" in the script, but a coefficient in lb s/in: zeta = 0.10).
truck = vb.SprungMass(200 * slinch, 879292 * lbf / inch, 2652.23 * lbf / inch)
zeta = truck.damping / (2 * np.sqrt(truck.stiffness * truck.mass))
print(f"truck: {truck.mass / slinch:.0f} slinch, {truck.frequencies[0]:.2f} Hz, "
      f"damping ratio {zeta:.3f}")

# %% [markdown]
# ## The two calibrations and the $96/\pi^4$ factor

# %%
rows = {}
for cal in ("beam", "mode"):
    b = vb.examples.notes_bridge_40ft(calibration=cal)
    rows[cal] = {"EI (lb in^2)": b.EI / (lbf * inch**2), "mass (slinch)": b.mass / slinch,
                 "f1 (Hz)": b.frequencies[0],
                 "beam midspan stiffness (lb/in)": 1 / b.static_deflection(1.0, static="beam")
                 / (lbf / inch),
                 "1-mode midspan stiffness (lb/in)": 1 / b.static_deflection(1.0, static="model")
                 / (lbf / inch)}
cal_table = pd.DataFrame(rows).T
print(cal_table.round(1).to_string())
ratio = rows["mode"]["EI (lb in^2)"] / rows["beam"]["EI (lb in^2)"]
print(f"EI(mode) / EI(beam) = {ratio:.5f};  96/pi^4 = {96 / np.pi**4:.5f}")

# %% [markdown]
# `"beam"` reproduces the measured 587 723 lb/in as the *beam's* static stiffness, and its
# one-mode model is 1.5 % stiffer than that; `"mode"` makes the one-mode model's static
# stiffness equal to the measurement. Both have exactly 9.94 Hz.
#
# ## The profile
#
# The notes ran this span on the artificial ISO 8608 validation profile
# `ISO_C10-300e-06_w-2_1.csv` with the bridge starting at 320 ft.
# `vb.datasets.load_profile` reads it from a local copy or the cache, or downloads it
# from its pinned source; only when it can be had from none of these (offline) a seeded
# profile with the same ISO parameters ($G_d(n_0) = 300\times10^{-6}$ m³, $w = 2$)
# stands in.

# %%
try:
    profile = vb.datasets.load_profile("iso8608-validation/ISO_C10-300e-06_w-2_1.csv")
    REAL = True
    print(f"read {profile.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    REAL = False
    profile = vb.iso8608_profile(656 * ft, 1 * inch, gd0=300e-6, waviness=2.0, seed=8608,
                                 name="generated stand-in (Gd 300e-6, w 2)")
    print(f"NOTE: {exc}\nUsing a seeded generated ISO 8608 profile instead -- NOT the "
          "notes' profile")
print(f"{profile.name}: {profile.end / ft:.0f} ft at {profile.dx / inch:.3f} in, "
      f"IRI {vb.iri(profile, unit='in/mi').value:.0f} in/mi; bridge from "
      f"{BRIDGE_START / ft:.0f} to {(BRIDGE_START + L) / ft:.0f} ft")

# %% [markdown]
# This road is rough (IRI near 600 in/mi, ISO class C at $w = 2$): the 200 slinch,
# 10.5 Hz truck would leave the road on parts of it. The linear model -- like the notes'
# model, and a linear FE model -- keeps the wheel on the road; the comparisons below are
# between linear models on the same input, and the lift-off is reported, not hidden.
#
# ## The notes' stiffness factors
#
# Each factor multiplies $k$; the mass follows from the measured frequency, so every
# model has 9.94 Hz. Amplification is taken in the notes' window, from the front axle's
# entry to 5 % of the span past midspan (`window="notes"`), against both static
# references: the beam's $WL^3/48EI$ and the one-mode model's own static deflection.

# %%
FACTORS = [1.0, 1.04, 1.12, 1.2, 4.07]
responses, rows = {}, []
for cal in ("mode", "beam"):
    for sf in FACTORS:
        b = vb.examples.notes_bridge_40ft(calibration=cal, stiffness_factor=sf)
        r = vb.crossing_response(b, truck, profile, SPEED, bridge_start=BRIDGE_START)
        responses[cal, sf] = r
        near = (0.47 * L, 0.53 * L)
        rows.append({"calibration": cal, "factor": sf,
                     "EI (1e9 lb in^2)": b.EI / (lbf * inch**2) / 1e9,
                     "max defl. (in)": r.max_displacement / inch,
                     "max defl. near midspan (in)":
                         r.daf("beam", window=near) * r.static_displacement("beam") / inch,
                     "DAF beam, notes window": r.daf("beam", window="notes"),
                     "DAF model, notes window": r.daf("model", window="notes"),
                     "lift-off (% of time)": 100 * r.lift_off_indices.size / r.time.size})
factor_table = pd.DataFrame(rows)
print(factor_table.round(3).to_string(index=False))

# %%
fig, ax = plt.subplots(figsize=(9, 4))
for k, sf in enumerate(FACTORS):
    r = responses["mode", sf]
    s = (r.position - BRIDGE_START) / L
    on = (s > -0.05) & (s < 1.6)
    ax.plot(s[on], r.displacement[on] / inch, f"C{k}", lw=1, label=f"factor {sf:g}")
ax.axvspan(0, 0.55, color="0.92", zorder=0, label="notes' window")
ax.set_xlabel("front axle position / span")
ax.set_ylabel("midspan deflection (in)")
ax.set_title('40 ft span, "mode" calibration: stiffness factors')
ax.legend(fontsize=8, ncol=2)
plt.show()

# %% [markdown]
# ### Where the span starts
#
# The notes' script for this case sets two starts: `vb_ssmodel.bridge_start = 320*12`
# (3840 in, the line model's, used above) and `start = 3864` -- where the 3D FE model's
# paths meet the skewed span (`../shared/reference/fe-models.md`: 3864 in and 3894.84 in;
# `vb.examples.NOTES_40FT["path_starts"]`). A line model compared with that FE model
# crosses a stretch of road 24 in earlier than the FE vehicle does. How much that alone
# moves the line model's results:

# %%
FE_START = vb.examples.NOTES_40FT["path_starts"][0]   # 3864 in
shift_rows = []
for sf in (1.0, 1.12, 4.07):
    b = vb.examples.notes_bridge_40ft(calibration="mode", stiffness_factor=sf)
    r = vb.crossing_response(b, truck, profile, SPEED, bridge_start=FE_START)
    here = responses["mode", sf]
    shift_rows.append({"factor": sf, "max defl. at 3840 in (in)": here.max_displacement / inch,
                       "max defl. at 3864 in (in)": r.max_displacement / inch,
                       "DAF beam at 3840 in": here.daf("beam", window="notes"),
                       "DAF beam at 3864 in": r.daf("beam", window="notes")})
shift_table = pd.DataFrame(shift_rows)
print(shift_table.round(3).to_string(index=False))
change = (shift_table["max defl. at 3864 in (in)"] / shift_table["max defl. at 3840 in (in)"]
          - 1.0)
by_factor = shift_table["max defl. at 3840 in (in)"].iloc[1] / shift_table[
    "max defl. at 3840 in (in)"].iloc[0] - 1.0
print(f"moving the span 24 in changes the largest deflection by {100 * change.iloc[0]:+.0f} % "
      f"at factor 1 and {100 * change.iloc[-1]:+.0f} % at factor 4.07; factor 1.12 instead "
      f"of 1 changes it by {100 * by_factor:+.0f} %")
# the text below: the shift moves the deflection more than the notes' amplification factor
assert abs(change.iloc[0]) > abs(by_factor)

# %% [markdown]
# On this rough road a 24 in shift of the span changes the line model's deflection more
# than the step from factor 1 to the notes' 1.12 does. A factor fitted to an FE history is
# then only as good as the alignment of the two models' roads: part of the notes' 4.07
# for the whole history may be this offset rather than the bridge's stiffness. To compare
# with an FE run, give the line model the FE path's own start.

# %% [markdown]
# ## `calibrate`: recovering a known factor
#
# A synthetic reference: the "mode"-calibrated line model with factor 1.12 (the notes'
# amplification factor) -- standing in for the FE history the notes had. Starting from
# factor 1, `vb.calibrate` fits the factor to (i) the whole deflection history, (ii) the
# history near midspan ($\pm 3\,\%$ of the span), (iii) the amplification alone and (iv)
# the amplification with its denominator fixed at the start beam's static deflection
# (`fixed_static=True`). A fit the reference does not determine says so: its warnings
# (`vb.CalibrationWarning`, kept in `fit.warnings`) are printed under it.

# %%
base = vb.examples.notes_bridge_40ft(calibration="mode")
TRUE_FACTOR = 1.12
reference = vb.crossing_response(vb.scale_bridge(base, TRUE_FACTOR), truck, profile, SPEED,
                                 bridge_start=BRIDGE_START)
opts = {"bridge_start": BRIDGE_START, "bounds": {"stiffness_factor": (0.5, 5.0)},
        "scan_points": 9}
target = reference.daf("model", window="notes")
# the reference's peak over the start beam's static deflection
start_static = vb.crossing_response(base, truck, profile, SPEED,
                                    bridge_start=BRIDGE_START).static_displacement("model")
fixed_target = reference.daf(static=start_static)
with warnings.catch_warnings():
    warnings.simplefilter("ignore", vb.CalibrationWarning)   # printed from fit.warnings
    fits = {"whole history": vb.calibrate(base, truck, profile, SPEED, reference, **opts),
            "near midspan (+-3 %)": vb.calibrate(base, truck, profile, SPEED, reference,
                                                 window=(0.47 * L, 0.53 * L), **opts),
            "amplification (notes window)": vb.calibrate(
                base, truck, profile, SPEED, target, static="model", window="notes", **opts),
            "amplification, fixed static": vb.calibrate(
                base, truck, profile, SPEED, fixed_target, static="model", fixed_static=True,
                **opts)}
for name, fit in fits.items():
    print(f"synthetic reference, factor {TRUE_FACTOR}: fit to {name:30s} -> "
          f"{fit.factors['stiffness_factor']:.4f} (misfit {fit.misfit:.2e}, sensitivity "
          f"{fit.sensitivity['stiffness_factor']:.3f}, {fit.n_evaluations} crossings)")
    for text in fit.warnings:
        print(f"    warning: {text}")

# %% [markdown]
# The amplification alone is a single number, and the DAF is not monotone in the
# stiffness factor, so several factors can meet it. The $\pm 3\,\%$ window is nearly as
# ill-posed: it holds only a few dozen time points (2.4 ft of travel), over which the
# deflection is almost one number, so the misfit has several deep minima (below). The
# coarse log scan (`scan_points`) picks the branch; with too few scan points the fit can
# land on a wrong one (with 5 points this window returned 2.57 instead of 1.12), so look
# at `fit.scan` -- and read the notes' 1.04 "near midspan" with the same caution. With the
# stiffness factor holding the frequency, a DAF over the candidate's *own* static
# deflection moves with the factor only as far as the dynamics change (the peak and the
# static deflection scale together); fixing the denominator makes the amplification a
# measure of the peak deflection, which the stiffness determines more directly -- compare
# the two sensitivities above (on the 140 ft bridge the first is 0.09, and `calibrate`
# warns).

# %%
for name in ("near midspan (+-3 %)", "amplification (notes window)"):
    scan = fits[name].scan.sort_values("misfit")
    print(f"{name}: best scan points")
    print(scan.head(4).round(4).to_string(index=False))

# %% [markdown]
# ## `calibrate` against a richer model
#
# The richer reference is a finite-element beam (`ContinuousBeam`, Hermite elements,
# exact static stiffness at midspan = the measured $k$, i.e. the `"beam"` calibration)
# with several bending modes; the one-mode line models of both calibrations are fitted
# to its midspan history. This is what the notes' FE comparison does, without the third
# dimension: the fitted factor measures only what the higher modes contribute.

# %%
n_modes = 3 if QUICK else 6
rich = vb.ContinuousBeam.from_midspan_stiffness([L], F_BRIDGE, K_MID, calibration="beam",
                                                n_modes=n_modes)
rich_ref = vb.crossing_response(rich, truck, profile, SPEED, bridge_start=BRIDGE_START)
print(f"{n_modes}-mode FE beam: frequencies {np.round(rich.frequencies, 2).tolist()} Hz; "
      f"max deflection {rich_ref.max_displacement / inch:.4f} in, DAF (beam, notes window) "
      f"{rich_ref.daf('beam', window='notes'):.3f}")
rich_fits = {}
for cal in ("beam", "mode"):
    line = vb.examples.notes_bridge_40ft(calibration=cal)
    for name, kw in (("whole history", {}), ("near midspan (+-3 %)",
                                             {"window": (0.47 * L, 0.53 * L)})):
        fit = vb.calibrate(line, truck, profile, SPEED, rich_ref, **opts, **kw)
        rich_fits[cal, name] = fit
        print(f'"{cal}" line vs {n_modes}-mode beam, {name:22s}: factor '
              f"{fit.factors['stiffness_factor']:.4f} (misfit {fit.misfit:.3f})")
print(f"for comparison, 96/pi^4 = {96 / np.pi**4:.4f}")

# %%
fig, ax = plt.subplots(figsize=(9, 4))
s_ref = (rich_ref.position - BRIDGE_START) / L
on = (s_ref > -0.05) & (s_ref < 1.6)
ax.plot(s_ref[on], rich_ref.displacement[on] / inch, "k", lw=1.6,
        label=f"{n_modes}-mode FE beam (reference)")
for k, cal in enumerate(("beam", "mode")):
    line = vb.examples.notes_bridge_40ft(calibration=cal)
    r1 = vb.crossing_response(line, truck, profile, SPEED, bridge_start=BRIDGE_START)
    fit = rich_fits[cal, "whole history"]
    s1 = (r1.position - BRIDGE_START) / L
    m1 = (s1 > -0.05) & (s1 < 1.6)
    ax.plot(s1[m1], r1.displacement[m1] / inch, f"C{k}", ls=":", lw=1,
            label=f'"{cal}" line, factor 1')
    sf = (fit.response.position - BRIDGE_START) / L
    mf = (sf > -0.05) & (sf < 1.6)
    ax.plot(sf[mf], fit.response.displacement[mf] / inch, f"C{k}", lw=1,
            label=f'"{cal}" line, fitted factor {fit.factors["stiffness_factor"]:.3f}')
ax.set_xlabel("front axle position / span")
ax.set_ylabel("midspan deflection (in)")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ## Agreement with the notes
#
# * **Agrees.** The reduction itself: both calibrations recover 9.94 Hz exactly, differ
#   by $96/\pi^4$ in $EI$, and the notes' scripts' `"mode"` calibration makes the one-mode
#   model's static midspan stiffness equal to the measured 587 723 lb/in. Stiffening the
#   line (factors 1 to 1.2, and 4.07) lowers the maximum deflection as expected, and the
#   amplification in the notes' window is tabulated for every factor. `calibrate`
#   recovers a known factor (1.12) from a synthetic history to many digits, from the whole
#   history and from the $\pm 3\,\%$ window alike.
# * **Differs / not reproducible here.** The notes' factors 4.07, 1.04 and 1.12 come from
#   a 3D FE model that is not in the shared data; against a many-mode *beam* the
#   whole-history factor is within a few per cent of 1 (of $96/\pi^4$ for the "beam"
#   line; printed above), because a beam does not share load laterally -- the 3D effect
#   the notes' large factor 4.07 absorbs. Fits to the $\pm 3\,\%$ window are ill-posed
#   (several factors fit equally), here as presumably in the notes. The notes integrate
#   with forward Euler and omit the convective term $v\varphi'q$; vbictl uses RK4 and
#   keeps it. On this rough validation road (IRI ~590 in/mi) the tyre-less sprung mass,
#   whose damper acts on the contact-point rate $v\,r'$, has wheel lift-off for about a
#   third of the crossing (the table's last column) and amplifications near 5: the linear
#   model -- ours as the notes' -- keeps the wheel on the road, so these are comparisons
#   between linear models, not predictions for a real truck.

# %%
print(factor_table[["calibration", "factor", "max defl. (in)", "DAF beam, notes window",
                    "DAF model, notes window"]].round(3).to_string(index=False))
print(f"notebook ran in {time.perf_counter() - T0:.1f} s ({'quick' if QUICK else 'full'} mode; "
      f"{'validation profile' if REAL else 'generated fallback profile'})")
