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
# elements, consistent mass) with many modes. The truck starts at rest at the span entry
# (`start="rest"`, the notes' start and every notebook's on the span).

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
START = "rest"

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
if REAL:   # the text above: 1679.1 in of the 1680 in span, 0.9 in short
    assert round(measured.end / inch, 1) == 1679.1 and round((L - measured.end) / inch, 1) == 0.9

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
# sample, are missed (by about 4 % for the acceleration here, printed below).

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
    runs = {"SS": vb.crossing_response(ss, truck, profile, SPEED, dt=DT, start=START),
            "FE": vb.crossing_response(fe, truck, profile, SPEED, dt=DT, start=START)}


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
# the maxima all occur well before the run-out (the text above): more than 10 ft before the
# record's end
for r in runs.values():
    for series, pick in ((r.displacement, np.argmin), (r.vehicle_acceleration, np.argmin),
                         (r.contact_force, np.argmax)):
        assert r.position[pick(series)] < measured.end - 10 * ft

# With the default step the 1-mode crossing has nodes only at the profile samples (the text
# above): its acceleration peak, reached just before a sample, is missed by about 4 %
coarse = vb.crossing_response(ss, truck, profile, SPEED, start=START)
missed = 100 * (1 - coarse.vehicle_acceleration.min() / runs["SS"].vehicle_acceleration.min())
print(f"default step: peak vehicle acceleration {coarse.vehicle_acceleration.min() / inch:.1f} "
      f"in/s^2, {missed:.1f} % below the 1/8-sample step's")
if REAL:
    assert round(missed) == 4, missed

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


EULER_SUBSTEPS = 5 if QUICK else 20
euler = pd.DataFrame({
    "vbictl SS (RK4, v phi' q)": extremes(runs["SS"]),
    "Euler dt=dx/v, no v phi' q": euler_crossing(ss, truck, profile, SPEED, start=START),
    f"Euler dt=dx/v/{EULER_SUBSTEPS}, no v phi' q": euler_crossing(
        ss, truck, profile, SPEED, start=START, substeps=EULER_SUBSTEPS),
    "notes SS": notes["notes SS"]})
print(euler.round(4).to_string())
d = euler.loc["bridge displacement (in)"]
print("forward Euler at dt = dx/v raises the peak deflection by "
      f"{100 * (d.iloc[1] / d.iloc[0] - 1):.1f} %"
      f" ({d.iloc[0]:.4f} -> {d.iloc[1]:.4f} in; notes {d.iloc[3]:.4f} in)")
# the text above: dt = dx/v is 1.37 ms; forward Euler inflates the undamped bridge's
# response, less so at a fraction of the step
assert round(measured.dx / SPEED * 1e3, 2) == 1.37
assert d.iloc[1] < d.iloc[2] < d.iloc[0] + 1e-4 * inch, d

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
averaged = vb.crossing_response(ss, truck, smooth, SPEED, dt=DT, start=START)
sens = pd.DataFrame({"raw profile": extremes(runs["SS"]),
                     "250 mm moving average": extremes(averaged)})
print(sens.round(4).to_string())
# the text above: on the measured profile the moving average leaves the bridge response
# unchanged (under 0.1 %; a generated stand-in has more short-wave content)
if REAL:
    assert abs(sens.iloc[0, 1] / sens.iloc[0, 0] - 1) < 1e-3, sens

# %% [markdown]
# ## All five measured spans
#
# The notes break the I-76 record into bridge-length spans; the data hold five of them
# (spans 2 to 6, each 139.9 ft at 25 mm). Each is crossed like span 3 above (the same
# run-out, start and step) by the SS and FE models.

# %%
SPANS = (2, 3, 4, 5, 6)
rows = {}
for k in SPANS:
    try:
        span = vb.datasets.load_profile(f"i76/I76-span{k}.csv")
    except vb.datasets.DatasetUnavailable:
        continue
    road = span.extend(after=1 * ft)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vb.LiftOffWarning)
        r_ss = vb.crossing_response(ss, truck, road, SPEED, dt=DT, start=START)
        r_fe = vb.crossing_response(fe, truck, road, SPEED, dt=DT, start=START)
    rows[f"span {k}"] = {"IRI (in/mi)": vb.iri(span, unit="in/mi").value,
                         "DAF SS": r_ss.daf(static="beam"), "DAF FE": r_fe.daf(static="beam"),
                         "DAF SS, notes' window": r_ss.daf(static="beam", window="notes"),
                         "lift-off": r_ss.lift_off or r_fe.lift_off}
spans = pd.DataFrame(rows).T.infer_objects()
if REAL:   # the text above: five spans, 2 to 6, each 139.9 ft at 25 mm
    assert list(spans.index) == [f"span {k}" for k in SPANS]
    assert all(round(vb.datasets.load_profile(f"i76/I76-span{k}.csv").length / ft, 1) == 139.9
               and round(vb.datasets.load_profile(f"i76/I76-span{k}.csv").dx, 4) == 0.025
               for k in SPANS)
if len(spans):
    print(spans.round(3).to_string())
    fig, ax = plt.subplots(figsize=(6, 3))
    xs = np.arange(len(spans))
    ax.bar(xs - 0.2, spans["DAF SS"].astype(float), 0.4, label="SS (1 mode)")
    ax.bar(xs + 0.2, spans["DAF FE"].astype(float), 0.4, label="FE beam")
    ax.set_xticks(xs, [f"{i}\nIRI {v:.0f}" for i, v in zip(spans.index, spans["IRI (in/mi)"])])
    ax.set(ylabel="DAF (beam static)", title="I-76 spans, 140 ft bridge, 720 in/s")
    ax.legend(fontsize=8)
    plt.show()
else:
    print("NOTE: the I-76 spans are unavailable; no per-span table")

# %% [markdown]
# ## Agreement with the notes
#
# The summary below is written from this run's numbers (the table and cells above); the
# asserts in the same cell stop the notebook if a statement no longer holds.

# %%
from IPython.display import Markdown, display  # noqa: E402


def pct(a, b):
    """``a`` relative to ``b``, %."""
    return 100 * (a / b - 1)


disp, acc, force = (table.loc[k] for k in table.index)
daf_ss = runs["SS"].daf(static="beam")
euler_d = euler.loc["bridge displacement (in)"].iloc[1]
acc_avg = sens.loc["vehicle acceleration (in/s^2)", "250 mm moving average"]
ss_vs_fe = pct(disp["vbictl SS"], disp["vbictl FE"])
force_ss_fe = pct(force["vbictl SS"], force["vbictl FE"])
fe_disp, fe_force = (pct(x["vbictl FE"], x["notes FE"]) for x in (disp, force))
notes_disp_err, notes_force_err = (pct(x["notes SS"], x["notes FE"]) for x in (disp, force))
euler_gap, rk4_gap = pct(euler_d, disp["notes SS"]), pct(disp["vbictl SS"], disp["notes SS"])
acc_ss_fe, acc_notes = pct(acc["vbictl SS"], acc["vbictl FE"]), pct(acc["notes SS"],
                                                                     acc["notes FE"])
moved = {k: abs(pct(sens.loc[k, "250 mm moving average"], sens.loc[k, "raw profile"]))
         for k in sens.index}

if REAL:
    # notes, "Compare state-space model with FE model ...": SS vs FE -4.0 % (displacement)
    # and -4.4 % (contact force), "sufficient" -- ours within less than that
    assert abs(ss_vs_fe) < abs(notes_disp_err) and abs(force_ss_fe) < abs(notes_force_err)
    # the notes' FE maxima, -0.4527 in and 124297 lb: vbictl's FE within 0.2 % and 1.8 %
    # (to the digits this summary writes)
    assert round(abs(fe_disp), 1) <= 0.2 and round(abs(fe_force), 1) <= 1.8, (fe_disp, fe_force)
    # the notes' SS -0.4708 in (DAF 2.13): ours lower; the notes' forward Euler without
    # v phi' q closes over 90 % of the gap
    assert daf_ss < -disp["notes SS"] / (static / inch)
    assert abs(euler_gap) < 0.1 * abs(rk4_gap), (euler_gap, rk4_gap)
    # with an accurate integrator SS is below FE (the notes: 4 % above)
    assert ss_vs_fe < 0 < notes_disp_err
    # vehicle acceleration: SS and FE agree (under a fifth of the notes' 28 % gap); the 250 mm
    # average alone moves it by more than the notes' SS-FE gap, the bridge displacement by
    # under 0.1 %: the acceleration is the least robust of the three
    assert abs(acc_ss_fe) < abs(acc_notes) / 5
    assert abs(acc_avg - acc["vbictl SS"]) > abs(acc["notes SS"] - acc["notes FE"])
    assert moved["bridge displacement (in)"] < 0.1
    assert max(moved, key=moved.get) == "vehicle acceleration (in/s^2)"

summary = rf"""
{"I-76 span 3" if REAL else "**Generated stand-in profile -- not comparable with the notes.**"}
({"full" if not QUICK else "quick"} run), vbictl SS / FE: bridge displacement
{disp["vbictl SS"]:.4f} / {disp["vbictl FE"]:.4f} in (notes {disp["notes SS"]:.4f} /
{disp["notes FE"]:.4f}), vehicle acceleration {acc["vbictl SS"]:.1f} /
{acc["vbictl FE"]:.1f} in/s² ({acc["notes SS"]:.1f} / {acc["notes FE"]:.1f}), contact force
{force["vbictl SS"]:.0f} / {force["vbictl FE"]:.0f} lb ({force["notes SS"]:.0f} /
{force["notes FE"]:.0f}).

* **Bridge displacement and contact force**: the 1-mode SS model is within
  {abs(ss_vs_fe):.1f} % (displacement) and {abs(force_ss_fe):.1f} % (contact force) of the FE
  beam -- closer than the notes' {abs(notes_disp_err):.1f} % and {abs(notes_force_err):.1f} % --
  and vbictl's FE values are within {abs(fe_disp):.1f} % and {abs(fe_force):.1f} % of the
  notes' FE: the notes' conclusion that the SS model is "sufficient for approximating the
  contact force and bridge response" holds. The DAF (beam reference $WL^3/48EI$ =
  {static / inch:.4f} in) is {daf_ss:.2f}, against the notes'
  {-disp["notes SS"] / (static / inch):.2f}.
* **SS displacement, vbictl vs notes ({disp["vbictl SS"]:.4f} vs {disp["notes SS"]:.4f} in)**: the
  notes' SS integration. Forward Euler at $\Delta t = \Delta x/v$ without $v\varphi' q$ gives
  {euler_d:.4f} in, {abs(euler_gap):.1f} % from the notes' value (against {abs(rk4_gap):.1f} %
  with vbictl's integration). With an
  accurate integrator the SS model is {"below" if ss_vs_fe < 0 else "above"} FE by
  {abs(ss_vs_fe):.1f} % (the point load's higher-mode deflection), not
  {abs(pct(disp["notes SS"], disp["notes FE"])):.0f} % above it.
* **Vehicle acceleration**: SS and FE agree with each other in vbictl
  ({acc["vbictl SS"]:.0f} vs {acc["vbictl FE"]:.0f} in/s², {abs(acc_ss_fe):.1f} % apart)
  because the vehicle is the same; the
  notes' {abs(pct(acc["notes SS"], acc["notes FE"])):.0f} % gap is about the profile-rate input,
  not the bridge model: a 250 mm moving average of the profile alone moves the peak from
  {acc["vbictl SS"]:.0f} to {acc_avg:.0f} in/s² (the notes' FE: {acc["notes FE"]:.0f}), while the
  bridge displacement moves by {moved["bridge displacement (in)"]:.2f} % (the contact force by
  {moved["contact force (lb)"]:.1f} %). The acceleration is the least robust of the three.
"""
display(Markdown(summary))
