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
# truck entering with its first sample at rest (`start="rest"`, the gallery's convention, as
# in the realistic-parameter-set notebook), in the single crossings and the speed sweep alike.
# The summary at the end is written from this run's numbers.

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
# the notes' first table ("Targeting spatial frequencies"): Hz at 720 and 1080 in/s
NOTES_FORCING = [[1.2, 1.8], [2, 3], [3, 4.5], [6, 9], [12, 18]]
assert np.allclose(forcing[["f (Hz) at 720 in/s", "f (Hz) at 1080 in/s"]], NOTES_FORCING)

# %%
bands = vb.stopband_table(WAVELENGTHS, SPEEDS, wavelength_unit="ft", speed_unit="in/s",
                          spatial_frequency_unit="cycles/in")
print(bands.round(4).to_string())
# the notes' second table ("Targeting spatial frequencies"): band edges in cycles/in, as printed
NOTES_EDGES = [[0.0013, 0.0020], [0.0022, 0.0033], [0.0033, 0.0050], [0.0067, 0.010],
               [0.0133, 0.020]]
assert np.allclose(bands[["n_low (cycles/in)", "n_high (cycles/in)"]].round(4), NOTES_EDGES)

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
    REAL = True
    print(f"profile: {measured.metadata['source']}")
except vb.datasets.DatasetUnavailable as exc:
    measured = vb.iso8608_profile(L - 1 * inch, 0.025, road_class="B", seed=76,
                                  name="generated ISO B")
    REAL = False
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
# (`start="rest"`, the gallery's start on a record that begins at the span; how much the
# start matters here is shown further down).

# %%
truck = vb.examples.notes_test_truck()
bridge3 = vb.examples.notes_bridge_140ft()
bridge45 = vb.SimplySupportedBeam.from_frequency(L, 4.5, mass=2000 * slinch)
cases = {"3 Hz bridge, 720 in/s": (bridge3, SPEEDS[0]),
         "3 Hz bridge, 1080 in/s": (bridge3, SPEEDS[1]),
         "4.5 Hz bridge, 1080 in/s": (bridge45, SPEEDS[1])}
START = "rest"


def run_cases(profiles, start=START):
    """DAF over the whole crossing and in the notes' window, and wheel lift-off, per case."""
    daf, daf_window, lift = {}, {}, {}
    for case, (bridge, v) in cases.items():
        speeds = np.full(len(profiles), v)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", vb.LiftOffWarning)   # reported in the table instead
            res = vb.batch_crossings(bridge, truck, list(profiles.values()), speeds,
                                     static="beam", start=start)
            resw = vb.batch_crossings(bridge, truck, list(profiles.values()), speeds,
                                      static="beam", window="notes", start=start)
        daf[case], daf_window[case], lift[case] = res["daf"], resw["daf"], res["lift_off"]
    return (pd.DataFrame(daf, index=list(profiles)),
            pd.DataFrame(daf_window, index=list(profiles)), lift)


table, table_w, lift = run_cases(filtered)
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
# ## What the one-span record leaves open: the start and the run-out
#
# The record begins at the span entry: there is no approach on which the truck's start
# transient could die out before the span, so the start state acts on the bridge. vbictl's
# default `start="slope"` sets the truck in equilibrium riding the record's first slope
# (body velocity $v\,r'(0)$), `"rest"` (used above) with the body still; the three cases
# again with `"slope"`, for comparison only. The band-stops' end effects reach over the
# whole span (printed above), so they also depend on the flat run-out added after the
# record: the same crossings (at rest) with a 2 ft instead of a 1 ft run-out.

# %%
table_s, table_sw, _ = run_cases(filtered, start="slope")
print("DAF (whole crossing), start='slope':")
print(table_s.round(3).to_string())
print("\nDAF (notes' window), start='slope':")
print(table_sw.round(3).to_string())
print("\nfirst slope r'(0), and the body velocity v r'(0) start='slope' gives at 1080 in/s:")
for name, p in filtered.items():
    print(f"{name:>14}: r'(0) = {p.slopes[0]:+.4f}, "
          f"v r'(0) = {SPEEDS[1] * p.slopes[0] / inch:+.2f} in/s")

profile2 = measured.extend(after=2 * ft)
filtered2 = {"original": profile2}
for lam in WAVELENGTHS:
    filtered2[f"{lam / ft:.0f} ft removed"] = vb.bandstop(profile2, lam, rel_width=0.2)
table_2, table_2w, _ = run_cases(filtered2)
runout = max(float((table_2 - table).abs().max().max()),
             float((table_2w - table_w).abs().max().max()))
print(f"\n2 ft instead of 1 ft run-out (at rest): the DAFs change by up to {runout:.3f}")

# %% [markdown]
# ## Over a range of speeds
#
# The notes' summary recommends removing the features that match the bridge frequency
# "at a range of vehicle speeds". The DAF of the 3 Hz bridge against speed for the
# original profile and for the 20 ft and 30 ft removals (`vb.daf_vs_speed`, the truck
# again starting at rest). The dotted lines mark the speeds at which the 20 ft and 30 ft
# wavelengths force at 3 Hz (41 mph and 61 mph: the notes' 720 and 1080 in/s).

# %%
speeds = np.linspace(30, 70, 9 if QUICK else 41) * mph
sweeps = {}
fig, ax = plt.subplots(figsize=(8, 3.5))
for name in ("original", "20 ft removed", "30 ft removed"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        sweep = vb.daf_vs_speed(bridge3, truck, filtered[name], speeds, static="beam",
                                start=START)
    sweeps[name] = sweep
    ax.plot(speeds / mph, sweep.daf, "o-", ms=3, label=name)
    print(f"{name:>14}: max DAF {sweep.daf.max():.3f} at {sweep.peak_speed / mph:.0f} mph")
v_crit = {name: vb.critical_speed(3.0, lam)
          for name, lam in (("20 ft removed", 20 * ft), ("30 ft removed", 30 * ft))}
best_speed, min_gain = {}, {}
for name, vc in v_crit.items():
    ax.axvline(vc / mph, color="gray", ls=":")
    gain = sweeps["original"].daf - sweeps[name].daf
    best_speed[name], min_gain[name] = speeds[np.argmax(gain)], gain.min()
    print(f"{name:>14}: lowers the DAF most at {best_speed[name] / mph:.0f} mph (3 Hz at "
          f"{vc / mph:.0f} mph), and by at least {min_gain[name]:.3f} at every speed")
ax.set(xlabel="speed (mph)", ylabel="DAF (beam static)", title="3 Hz bridge, test truck")
ax.legend()
plt.show()

# %% [markdown]
# ## Agreement with the notes
#
# The summary below is written from this run's numbers (the tables and cells above); the
# asserts in the same cell stop the notebook if a statement no longer holds.

# %%
from IPython.display import Markdown, display  # noqa: E402

C720, C1080, C45 = cases
R20, R30 = "20 ft removed", "30 ft removed"
OTHERS = ["50 ft removed", "10 ft removed", "5 ft removed"]


def lowest(t, case):
    """The removal with the lowest DAF."""
    return t[case].iloc[1:].idxmin()


def short(name):
    return name.replace(" removed", "")


def both(t, tw, case, name):
    """DAF over the whole crossing (in the notes' window)."""
    return f"{t[case][name]:.3f} ({tw[case][name]:.3f})"


# the two bands nearest the bridge frequency against the other three, both windows
gain_main = min(float((t.loc["original"] - t.loc[[R20, R30]]).min().min())
                for t in (table, table_w))
change_other = max(float((t.loc[OTHERS] - t.loc["original"]).abs().max().max())
                   for t in (table, table_w))
d20, d30 = (abs(table_s[C1080][r] - table[C1080][r]) for r in (R20, R30))
gap = table[C1080][R30] - table[C1080][R20]
vr0 = {name: SPEEDS[1] * filtered[name].slopes[0] / inch for name in ("original", R20, R30)}
edge = max(p.metadata["filter"]["edge_length"] for p in list(filtered.values())[1:])
lifted = {c: [short(n) for n, f in zip(filtered, lift[c]) if f] for c in cases}

if REAL:
    # the record has no approach: it begins at the first support (station 0), one span long
    assert profile.start >= 0 and measured.end < L
    # notes, "Targeting spatial frequencies": at 720 in/s the DAF is lowest with the 20 ft
    # features removed -- here with either start and in either window
    for t in (table, table_w, table_s, table_sw):
        assert lowest(t, C720) == R20, t[C720]
    # notes: on the 4.5 Hz bridge at 1080 in/s the 20 ft features contribute most -- here at
    # rest, in either window
    assert lowest(table, C45) == R20 and lowest(table_w, C45) == R20
    # notes: 3 Hz bridge at 1080 in/s, lowest with the 3 Hz (30 ft) features removed -- not
    # reproduced at rest: 20 ft lowest, 30 ft second, in either window ...
    for t in (table, table_w):
        assert list(t[C1080].iloc[1:].nsmallest(2).index) == [R20, R30], t[C1080]
    # ... but with the slope start 30 ft is lowest, in either window: the ranking depends on
    # the start, through the 20 ft removal (the 30 ft removal's DAF barely moves)
    assert lowest(table_s, C1080) == R30 and lowest(table_sw, C1080) == R30
    assert d20 > 0.1 and d30 < 0.02, (d20, d30)
    # with the slope start the 4.5 Hz bridge's whole-crossing ranking flips to 30 ft instead;
    # in the notes' window it stays 20 ft (slope start + notes' window: all three as the notes)
    assert lowest(table_s, C45) == R30 and lowest(table_sw, C45) == R20
    # notes' "Summary": much of the response comes from the features that force the bridge
    # at its frequency -- the 20 and 30 ft removals lower the DAF far more than the others
    # change it
    assert gain_main > 2 * change_other, (gain_main, change_other)
    # the run-out (filter end extension) does not change any ranking above
    for a, b in ((table, table_2), (table_w, table_2w)):
        assert all(lowest(a, c) == lowest(b, c) for c in cases)
    # notes' "Summary" (remove the matching features "at a range of vehicle speeds"): both
    # removals lower the DAF at every swept speed, so also its peak
    assert min_gain[R20] > 0 and min_gain[R30] > 0, min_gain
    # the 20 ft removal helps most within 5 mph (the quick grid's step) of its 3 Hz speed;
    # the 30 ft removal near the original's peak, more than 10 mph from its 3 Hz speed
    assert abs(best_speed[R20] - v_crit[R20]) <= 5 * mph
    assert abs(best_speed[R30] - sweeps["original"].peak_speed) <= 5 * mph
    assert abs(best_speed[R30] - v_crit[R30]) > 10 * mph

rows = "\n".join(
    f"| {c} | {both(table, table_w, c, 'original')} | {both(table, table_w, c, R30)} | "
    f"{both(table, table_w, c, R20)} | {short(lowest(table, c))} ({short(lowest(table_w, c))}) | "
    f"{both(table_s, table_sw, c, R30)} | {both(table_s, table_sw, c, R20)} | "
    f"{short(lowest(table_s, c))} ({short(lowest(table_sw, c))}) |" for c in cases)
if any(lifted.values()):
    lift_text = ("* **Wheel lift-off** (start at rest): " + "; ".join(
        f"{c} with {', '.join(n)}" for c, n in lifted.items() if n) + ". The linear model, like "
        "the notes' state-space model, keeps the wheel on the road, so those DAFs are not "
        "physical after it.")
else:
    lift_text = "* **Wheel lift-off**: none in these crossings."
s_orig, s20, s30 = (sweeps[n] for n in ("original", R20, R30))
summary = rf"""
{"I-76 span 3" if REAL else "**Generated stand-in profile -- not comparable with the notes; "
 "the statements below are checked only on I-76 span 3.**"} ({"quick" if QUICK else "full"}
run). DAF over the whole crossing (in brackets: in the notes' window, entry to 0.55 L); the
truck starts at rest at the span entry, except in the columns marked "slope":

| case | original | 30 ft removed | 20 ft removed | lowest | slope: 30 ft | 20 ft | lowest |
|---|---|---|---|---|---|---|---|
{rows}

* **Agrees**: the forcing-frequency and stop-band tables are the notes' to their printed
  digits. At 720 in/s removing the 20 ft features (3 Hz, the bridge frequency) lowers the DAF
  most, {table[C720]['original']:.3f} to {table[C720][R20]:.3f}, with either start and in
  either window, as in the notes. On the 4.5 Hz bridge at 1080 in/s removing the 20 ft
  features (4.5 Hz) lowers it most, {table[C45]['original']:.3f} to {table[C45][R20]:.3f}
  ({table_w[C45]['original']:.3f} to {table_w[C45][R20]:.3f} in the notes' window), the notes'
  finding. In every case the 20 and 30 ft removals, the bands nearest the bridge frequency,
  lower the DAF by at least {gain_main:.3f}, while removing 50, 10 or 5 ft changes it by at
  most {change_other:.3f}: much of the response comes from the features that force the
  bridge near its frequency, the notes' summary.
* **Differs, 3 Hz bridge at 1080 in/s**: the notes find the DAF lowest with the 30 ft
  features (3 Hz) removed; here, at rest, the 20 ft removal (4.5 Hz) is lowest,
  {table[C1080][R20]:.3f} against {table[C1080][R30]:.3f} for 30 ft
  ({table_w[C1080][R20]:.3f} against {table_w[C1080][R30]:.3f} in the notes' window; original
  {table[C1080]['original']:.3f}). This ranking depends on the start. The one-span record has
  no approach, so the truck's start state acts on the span: with vbictl's default
  `start="slope"` the 30 ft removal is lowest, {table_s[C1080][R30]:.3f} against
  {table_s[C1080][R20]:.3f} for 20 ft (original {table_s[C1080]['original']:.3f}), the notes'
  ranking. The 30 ft removal's DAF moves by only {d30:.3f} with the start, the 20 ft
  removal's by {d20:.3f} ({100 * d20 / table[C1080][R20]:.0f} %); the slope start gives the
  truck body a start velocity $v\,r'(0)$ of {vr0[R20]:.1f} in/s on the 20 ft-removed record
  ({vr0['original']:.1f} in/s on the original, {vr0[R30]:.1f} in/s with 30 ft removed), the
  rest start none. With the slope start, in turn, the 4.5 Hz bridge's whole-crossing
  ranking flips to the 30 ft removal ({table_s[C45][R30]:.3f} against
  {table_s[C45][R20]:.3f}), so neither start reproduces all three of the notes' rankings over
  the whole crossing; the slope start in the notes' window does. The notes state neither the
  start nor the DAF window of this study, nor which record they used beyond "a profile
  measured on a real bridge", so at 1080 in/s the one-span record does not settle which band
  matters most: at rest the two are {gap:.3f} apart.
* **The run-out**: the band-stops' end effects reach {edge / ft:.0f} ft from each end, over the
  whole {L / ft:.0f} ft span; a 2 ft instead of 1 ft flat run-out changes the DAFs by up to
  {runout:.3f} and leaves every ranking above as it is.
{lift_text}
* **Range of speeds** (3 Hz bridge, {speeds[0] / mph:.0f}-{speeds[-1] / mph:.0f} mph,
  {len(speeds)} speeds, at rest): the original peaks at DAF {s_orig.daf.max():.3f}
  ({s_orig.peak_speed / mph:.0f} mph), with 20 ft removed at {s20.daf.max():.3f}
  ({s20.peak_speed / mph:.0f} mph), with 30 ft removed at {s30.daf.max():.3f}
  ({s30.peak_speed / mph:.0f} mph). Both removals lower the DAF at every speed (by at least
  {min_gain[R20]:.3f} and {min_gain[R30]:.3f}), in line with the notes' advice to remove the
  features that match the bridge frequency over a range of speeds. The 20 ft removal helps
  most at {best_speed[R20] / mph:.0f} mph, near the speed at which 20 ft forces 3 Hz
  ({v_crit[R20] / mph:.0f} mph); the 30 ft removal helps most at
  {best_speed[R30] / mph:.0f} mph, near the original's peak, not near its own 3 Hz speed
  ({v_crit[R30] / mph:.0f} mph), where the 20 ft removal gives the lower DAF (the 1080 in/s
  case above).
"""
display(Markdown(summary))
