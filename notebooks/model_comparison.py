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
# # Model comparison: double sprung mass, beam, one span and two spans
#
# The study notes ("IRI and ISO 8608", last part) ask which simple model can stand in for
# a 3D FE model when predicting profile-induced amplification: a **double sprung mass**
# (the bridge as one oscillator under the vehicle) or a **sprung mass on a simply
# supported beam**. Their summary: the double sprung mass cannot predict the
# amplification; the beam model can for single-span bridges, "but tend[s] to
# underestimate amplification for a 2-span structure". Their parameter block:
#
# | | |
# |---|---|
# | bridge frequency `fnb` | 2.08 Hz |
# | vehicle frequency `fnv` | 2.8 Hz |
# | bridge mass `mb` | 2320 slinch (per 140 ft span) |
# | approach length | 100 ft |
# | span `blength` | 140 ft |
# | vehicle mass `mt` | 200 slinch |
# | vehicle damping ratio | 0.2 |
#
# Without the notes' 3D FE models, the reference here is a finite-element beam with
# enough modes (`vb.ContinuousBeam`, Hermite elements): one span for the single-span
# bridge, two equal continuous spans for the two-span one, both with the first frequency
# 2.08 Hz (the first mode of two equal spans is antisymmetric, each span moving like a
# simply supported beam, so the same $EI$ and $\bar m$ give the same frequency). Speed: the
# notes' 720 in/s. DAF: max midspan deflection over the exact static deflection of the
# same structure under the vehicle weight (`static="beam"`; for two spans the static is
# that of the continuous beam, max over load positions).

# %%
import os
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl.units import ft, inch, kip, lbf, slinch

QUICK = os.environ.get("VBICTL_QUICK") == "1"
FNB, FNV, MB, MT, ZETA_V = 2.08, 2.8, 2320 * slinch, 200 * slinch, 0.2
APPROACH, L, SPEED = vb.examples.NOTES_APPROACH, 140 * ft, vb.examples.NOTES_SPEED
N_MODES = 4 if QUICK else 8
ELEMENTS = 12 if QUICK else 24
WAVINESS = [2.0, 3.0] if QUICK else [1.5, 2.0, 2.5, 3.0, 3.5]
REALISATIONS = 2 if QUICK else 4
IRI_TARGET = 100.0   # in/mi, counted from the bridge entry

truck = vb.SprungMass.from_frequency(MT, FNV, ZETA_V)
ss = vb.SimplySupportedBeam.from_frequency(L, FNB, mass=MB)
EI, MBAR = ss.EI, ss.mass_per_length
k1 = ss.modal_stiffness[0]      # first-mode stiffness seen at midspan, pi^4 EI / (2 L^3)
models = {
    "double sprung mass": vb.LumpedBridge(ss.modal_mass[0], k1, L),
    "SS beam, 1 mode": ss,
    "1-span FE beam (reference)": vb.ContinuousBeam([L], EI, MBAR, n_modes=N_MODES,
                                                     elements_per_span=ELEMENTS),
    "2-span FE beam, 1 mode": vb.ContinuousBeam([L, L], EI, MBAR, n_modes=1,
                                                 elements_per_span=ELEMENTS),
    "2-span FE beam (reference)": vb.ContinuousBeam([L, L], EI, MBAR, n_modes=2 * N_MODES,
                                                     elements_per_span=ELEMENTS),
}
print(f"EI = {EI / (lbf * inch**2):.5g} lb in^2, mass {MBAR * L / slinch:.0f} slinch per span; "
      f"truck {truck.weight / kip:.1f} kip, {truck.frequencies[0]:.2f} Hz")
for name, b in models.items():
    print(f"{name:>28}: f = {np.round(b.frequencies[:4], 3).tolist()} Hz")
# the notes' parameter block ("IRI and ISO 8608", before "Next: look at the simple models"):
# every model's first frequency is fnb = 2.08 Hz (two equal spans too, the text below), the
# truck's fnv = 2.8 Hz; the double sprung mass carries the first mode's modal mass, 1160 slinch
assert all(abs(b.frequencies[0] / FNB - 1) < 1e-3 for b in models.values())
assert abs(truck.frequencies[0] / FNV - 1) < 1e-9
assert round(models["double sprung mass"].modal_mass[0] / slinch) == 1160

# %% [markdown]
# The double sprung mass is `vb.LumpedBridge`: the first mode's modal mass
# ($\bar m L / 2$ = 1160 slinch) on the first mode's midspan stiffness, so that it has
# 2.08 Hz and the beam's first-mode static deflection; its shape function is 1 while the
# vehicle is on the span, so the full axle load arrives at once on entry.
#
# ## Profiles
#
# ISO 8608 profiles from `vb.profile_library`: each waviness $w$ and realisation gets its
# own random phases (seed 11), and is scaled to IRI 100 in/mi counted from the bridge
# entry, 100 ft after the start.

# %%
length = APPROACH + 2 * L + 5.0
library = vb.profile_library([IRI_TARGET], WAVINESS, REALISATIONS, length=length, dx=0.05,
                             seed=11, over=(APPROACH, None))
profiles = list(library.values())
keys = [f"w={w:g} #{r}" for (_, w, r) in library]
print(f"{len(profiles)} profiles of {length / ft:.0f} ft, IRI {IRI_TARGET:g} in/mi")

# %% [markdown]
# ## Crossings
#
# One batch per model (`vb.batch_crossings`, one member per profile). The single-span
# models end when the truck leaves their one span; the two-span ones when it leaves the
# second.

# %%
daf = {}
with warnings.catch_warnings():
    warnings.simplefilter("ignore", vb.LiftOffWarning)   # counted below
    for name, b in models.items():
        res = vb.batch_crossings(b, truck, profiles, np.full(len(profiles), SPEED),
                                 bridge_start=APPROACH, static="beam")
        d = np.atleast_2d(np.asarray(res["daf"]).T).T
        daf[name] = d[:, 0]
        if d.shape[1] > 1:
            daf[name.replace("2-span", "2-span span 2,")] = d[:, 1]
        if res["lift_off"].any():
            print(f"{name}: wheel lift-off on {int(res['lift_off'].sum())} profiles")
table = pd.DataFrame(daf, index=keys)
print(table.round(3).to_string())

# %%
summary = pd.DataFrame({"mean DAF": table.mean(), "max DAF": table.max()})
one_ref, two_ref = "1-span FE beam (reference)", "2-span FE beam (reference)"
summary["mean / reference"] = [
    table[c].mean() / (table[two_ref] if c.startswith("2-span") or c == "SS beam on 2 spans"
                       else table[one_ref]).mean() for c in table]
print(summary.round(3).to_string())
worse_span = np.maximum(table[two_ref], table["2-span span 2, FE beam (reference)"])
under = table["SS beam, 1 mode"] / worse_span
print(f"\nsimply supported beam model against the two-span bridge (worse span): predicts "
      f"{100 * (under.mean() - 1):+.1f} % on average, {100 * (under.min() - 1):+.1f} % at worst")
print(f"double sprung mass against the single-span reference: "
      f"{100 * (table['double sprung mass'].mean() / table[one_ref].mean() - 1):+.1f} % on average")

# %%
fig, ax = plt.subplots(figsize=(8, 3.5))
cols = ["double sprung mass", "SS beam, 1 mode", one_ref, two_ref,
        "2-span span 2, FE beam (reference)", "2-span FE beam, 1 mode"]
x = np.arange(len(keys))
for c in cols:
    ax.plot(x, table[c], "o-" if "reference" in c else "s--", label=c, ms=4)
ax.set_xticks(x, keys, rotation=45, fontsize=8)
ax.set(ylabel="DAF (exact static)",
       title=f"ISO 8608 profiles at IRI {IRI_TARGET:g} in/mi, 720 in/s")
ax.legend(fontsize=7, ncol=2)
plt.show()

# %% [markdown]
# ## Why the single-line model under-predicts on two spans
#
# A load at midspan of span 1 of the continuous bridge deflects it less than on a simply
# supported span (continuity over the pier: $23/1536$ instead of $1/48$ of
# $W L^3 / EI$, 72 %), but the dynamic part is carried by the antisymmetric mode, which
# has the simply supported frequency and shape in each span. So the dynamic increment is
# about the same while the static deflection it is divided by is smaller: the DAF is
# larger. A simply supported (single-line, one span) model, calibrated on frequency and
# mass, misses that. A two-span model truncated to its first, antisymmetric mode errs the
# other way: that mode spreads the load over both spans (twice the modal mass and
# stiffness of one span), so it carries only about 70 % of the static deflection; the
# rest is in the symmetric mode (here 3.25 Hz, close to the truck's 2.8 Hz), and without
# it the deflections -- and the DAF against the exact static -- are far too small:

# %%
two = models[two_ref]
at = L / 2
exact = float(two.influence(at, at, static="beam"))
modal = two.mode_shapes(at) ** 2 / two.modal_stiffness
flex_ss = float(ss.influence(at, at, static="beam"))
print(f"static midspan flexibility (span 1): simply supported {flex_ss / (inch / kip):.5f} in/kip, "
      f"continuous {exact / (inch / kip):.5f} in/kip (ratio {exact / flex_ss:.3f}; 23/32 = 0.719)")
for j, (f, share) in enumerate(zip(two.frequencies, modal / exact)):
    if share > 1e-3:
        print(f"  mode {j + 1} ({f:.2f} Hz): {100 * share:.1f} % of the static deflection")
# the text above: continuity gives 23/1536 instead of 1/48 (72 %); the antisymmetric mode 1
# carries about 70 % of the static deflection, the symmetric mode 2 (3.25 Hz) most of the rest
assert abs(exact / flex_ss - 23 / 32) < 1e-3 and round(exact / flex_ss, 2) == 0.72
share = modal / exact
assert abs(share[0] - 0.7) < 0.05 and round(two.frequencies[1], 2) == 3.25
assert share[1] > 0.5 * (1 - share[0])

# %%
p = profiles[0]
fig, ax = plt.subplots(figsize=(8, 3.5))
for name in ("SS beam, 1 mode", two_ref, "2-span FE beam, 1 mode"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        r = vb.crossing_response(models[name], truck, p, SPEED, bridge_start=APPROACH)
    ax.plot((r.position - APPROACH) / ft, -r.y[0] / r.static_displacement("beam"), label=name)
ax.set(xlabel="truck position from the first support (ft)",
       ylabel="span-1 midspan deflection / static", title=keys[0])
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ## Agreement with the notes
#
# The run's numbers are summarised in the last cell.
#
# * **Agrees**: the double sprung mass does not predict the amplification (it loads the
#   whole bridge at once on entry, a suddenly applied load, DAF near 2); the beam model
#   matches the single-span reference; on two spans the simple beam under-predicts.
# * **Differs / not reproduced**: the notes' references are 3D FE models, ours are FE
#   beams (no lateral load distribution, no deck or girder detail), so the sizes of the
#   errors are not the notes'; the notes' plots give no numbers to compare. The reason for
#   the two-span under-prediction -- the continuous bridge's smaller static deflection and
#   its symmetric mode -- is shown here, not stated in the notes.

# %%
from IPython.display import Markdown, display  # noqa: E402

m = summary["mean DAF"]
cut = "2-span FE beam, 1 mode"
cut_worse = np.maximum(table[cut], table["2-span span 2, FE beam, 1 mode"]).mean()
dsm_ratio = m["double sprung mass"] / m[one_ref]
beam_err = m["SS beam, 1 mode"] / m[one_ref] - 1

# notes, "IRI and ISO 8608 / Summary": "the inability of a double sprung mass to predict
# dynamic amplification" -- a suddenly applied load, DAF near 2 (within 0.2), over 25 % above
# the reference on average
assert abs(m["double sprung mass"] - 2) < 0.2 and dsm_ratio > 1.25, m
# ... "A more complex model (beam model) can accurately predict amplification for
# single-span bridges": within 2 % of the one-span reference on average
assert abs(beam_err) < 0.02, beam_err
# ... "but tend to underestimate amplification for a 2-span structure": below the two-span
# bridge's worse span on average, by more than twice its single-span error; the text above:
# the continuous bridge's DAF is larger than the single span's
assert 1 - under.mean() > 2 * abs(beam_err), under.mean()
assert worse_span.mean() > m[one_ref]
# the text above: the two-span model cut to its antisymmetric mode gives far too small
# deflections -- a DAF below 1 on its worse span
assert cut_worse < 1, cut_worse
display(Markdown(
    f"This run ({len(profiles)} profiles: w = {WAVINESS[0]:g} to {WAVINESS[-1]:g}, "
    f"{REALISATIONS} phase sets each, IRI {IRI_TARGET:g} in/mi, {SPEED / inch:.0f} in/s; "
    f"DAF the largest downward deflection over the exact static): mean DAF double sprung "
    f"mass {m['double sprung mass']:.3f} ({100 * (dsm_ratio - 1):+.0f} % against the 1-span "
    f"reference), SS beam {m['SS beam, 1 mode']:.3f} ({100 * beam_err:+.1f} %), 1-span FE "
    f"reference {m[one_ref]:.3f}; two-span reference {m[two_ref]:.3f} (span 1) and "
    f"{m['2-span span 2, FE beam (reference)']:.3f} (span 2, max "
    f"{summary.loc['2-span span 2, FE beam (reference)', 'max DAF']:.3f}); the SS beam "
    f"predicts {100 * (1 - under.mean()):.1f} % less than the two-span bridge's worse span "
    f"on average, {100 * (1 - under.min()):.1f} % less at worst; the two-span model cut to "
    f"its antisymmetric mode gives {cut_worse:.3f} on its worse span "
    f"({100 * (1 - cut_worse / worse_span.mean()):.0f} % below the reference's worse span)."))
