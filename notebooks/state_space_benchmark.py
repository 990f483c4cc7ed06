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
# # Development of the state-space model: benchmarking
#
# The study notes' first study ("Development of state space model / Benchmarking")
# reduces a simply supported bridge to its first sine mode, puts a damped sprung mass on
# it and compares the result with finite-element (FE) models holding 1 and 4 modes. This
# notebook repeats that comparison with vbictl, for the notes' two parameter sets:
#
# * the **200 ft set**: a 30 ft harmonic profile of $\pm 0.02$ ft, 55 mph, a 100 kip
#   vehicle on a 10 kip/ft spring with "100 %" (critical) damping, a 200 ft beam of
#   $E I$ = 576000 × 700 and 11 kip/ft;
# * the **140 ft set** of the later comparison ("Another comparison between state-space
#   model and FE SLG model"): 3 Hz, 2000 slinch, the 200 slinch / 3.2 Hz / 20 % truck at
#   720 in/s on the validation profile `ISO_C10-300e-06_w-2_1` with the bridge starting at
#   320 ft.
#
# Three bridge models are compared: the notes' **1-mode** beam
# ($\varphi_1 = \sin \pi s / L$), the same beam with **many sine modes**, and a
# **finite-element beam** (`vb.ContinuousBeam` with one span: Hermite elements,
# consistent mass, its lowest FE modes). Then: the fast engine against the python-control
# reference solver, and the two simplifications of the notes' own integration --
# forward Euler at $\Delta t = \Delta x / v$ and the missing convective term
# $v\,\varphi'(s)\,q$ in the contact-point rate
# $\dot z_c = v r' + \varphi \dot q + v \varphi' q$.

# %%
import os
import time
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import vbictl as vb
from vbictl.units import ft, inch, kip, lbf, mph

QUICK = os.environ.get("VBICTL_QUICK") == "1"
DX = 0.98425 * inch * (3 if QUICK else 1)   # profile spacing: the I-76 / notes' 25 mm
FE_ELEMENTS = 16 if QUICK else 40
MANY_MODES = 8 if QUICK else 20

# %% [markdown]
# ## The 200 ft set, and a unit slip in the notes
#
# Taken literally, "E × I: 576000 lb/ft² × 700 ft⁴" is $E$ = 4000 *psf* -- a thousand
# times softer than concrete: the bridge would have a first frequency of 0.04 Hz and
# deflect by feet. With 576000 **kip**/ft² (= 4000 ksi, normal concrete) it has 1.35 Hz,
# a realistic value for a 200 ft span; `vb.examples.notes_bridge_200ft()` uses that
# reading, and so do we. The vehicle is `vb.examples.notes_benchmark_truck()`: 100 kip,
# 10 kip/ft, damping ratio 1.0 (the notes' "100 %", i.e. critical damping,
# $c = 2\sqrt{km}$), which makes it a 0.285 Hz, heavily damped body.

# %%
bridge200 = vb.examples.notes_bridge_200ft()
L200, EI200, MBAR200 = bridge200.length, bridge200.EI, bridge200.mass_per_length  # 11 kip/ft
literal = vb.SimplySupportedBeam(L200, 576000 * lbf / ft**2 * 700 * ft**4, MBAR200)
truck200 = vb.examples.notes_benchmark_truck()
print(f"576000 lb/ft^2 (literal): f1 = {literal.frequencies[0]:.4f} Hz, static deflection "
      f"under the truck {literal.static_deflection(truck200.weight, static='beam') / ft:.1f} ft")
print(f"576000 kip/ft^2 (vb.examples): f1 = {bridge200.frequencies[0]:.3f} Hz "
      f"(EI = {EI200 / (lbf * ft**2):.4g} lb ft^2)")
print(f"benchmark truck: {truck200.weight / kip:.0f} kip, f = {truck200.frequencies[0]:.3f} Hz, "
      f"zeta = {truck200.damping_ratio:.2f}")

V200 = 55 * mph
x = np.arange(0.0, L200 + 2 * ft, DX)
harmonic = vb.Profile(0.02 * ft * np.sin(2 * np.pi * x / (30 * ft)), dx=DX, name="30 ft harmonic")
print(f"forcing frequency of 30 ft at 55 mph: {vb.forcing_frequency(V200, 30 * ft):.2f} Hz")
# the text above (and below): literally 0.04 Hz, deflecting by feet; read in kip/ft^2 1.35 Hz;
# the critically damped 0.285 Hz vehicle; 30 ft at 55 mph forces at 2.7 Hz
assert round(literal.frequencies[0], 2) == 0.04
assert literal.static_deflection(truck200.weight, static="beam") > 1 * ft
assert round(bridge200.frequencies[0], 2) == 1.35
assert round(truck200.frequencies[0], 3) == 0.285 and truck200.damping_ratio == 1.0
assert round(vb.forcing_frequency(V200, 30 * ft), 1) == 2.7


# %% [markdown]
# The models: 1 sine mode, `MANY_MODES` sine modes, and the one-span FE beam with
# 1 mode, 4 modes (the notes' "FE with 4 modes") and `MANY_MODES` modes. The crossing
# starts with the vehicle at the bridge entry in static equilibrium on the profile and
# ends when it leaves; deflection is at midspan, the DAF uses the notes' static
# reference $W L^3 / 48 EI$ (`static="beam"`).

# %%
def models(length, EI, mbar, n_many=MANY_MODES, elements=FE_ELEMENTS):
    return {
        "SS 1 mode": vb.SimplySupportedBeam(length, EI, mbar, n_modes=1),
        f"SS {n_many} modes": vb.SimplySupportedBeam(length, EI, mbar, n_modes=n_many),
        "FE 1 mode": vb.ContinuousBeam([length], EI, mbar, n_modes=1, elements_per_span=elements),
        "FE 4 modes": vb.ContinuousBeam([length], EI, mbar, n_modes=4, elements_per_span=elements),
        f"FE {n_many} modes": vb.ContinuousBeam([length], EI, mbar, n_modes=n_many,
                                                elements_per_span=elements),
    }


def start_for(bridge_start):
    """The notebooks' start: at rest when the truck enters the span from the first sample
    (the notes' start), the library default after an approach."""
    return "rest" if bridge_start == 0 else "slope"


def cross(bridge, vehicle, profile, speed, **kw):
    # At least 8 steps per profile sample: the contact force and acceleration jump at each
    # sample (the profile rate is piecewise constant) and peak just before a node.
    dx = profile.dx if profile is not None else 1.0
    dt = min(dx / speed / 8, 0.16 * vb.time_step_limit(bridge, vehicle, speed))
    kw.setdefault("start", start_for(kw.get("bridge_start", 0.0)))
    return vb.crossing_response(bridge, vehicle, profile, speed, dt=dt, **kw)


def on_span(r):
    """The samples with the vehicle's front axle on the span: what the bridge models decide
    (on the approach every model gives the same rigid-road response)."""
    s = r.position - r.bridge_start
    return (s >= 0) & (s <= r.bridge.length)


def summary(responses, window=None):
    rows = {}
    for name, r in responses.items():
        on = on_span(r)
        rows[name] = {
            "max down deflection (in)": r.displacement.min() / inch,
            "DAF (beam)": r.daf(static="beam", window=window),
            "max contact force on the span (kip)": np.max(r.contact_force[on]) / kip,
            "max |vehicle accel| on the span (in/s^2)":
                np.max(np.abs(r.vehicle_acceleration[on])) / inch,
        }
    return pd.DataFrame(rows).T


bridges200 = models(L200, EI200, MBAR200)
runs200 = {name: cross(b, truck200, harmonic, V200) for name, b in bridges200.items()}
table200 = summary(runs200)
print(table200.round(4).to_string())

# %%
fig, ax = plt.subplots(figsize=(8, 4))
for name, r in runs200.items():
    ax.plot(r.position / ft, r.displacement / inch, label=name)
ax.set(xlabel="vehicle position (ft)", ylabel="midspan deflection (in)",
       title="200 ft set: 30 ft harmonic, 55 mph")
ax.legend()
plt.show()

# %% [markdown]
# As in the notes, the 1-mode model matches the FE model with 1 mode (the FE mode *is*
# the sine, to the mesh accuracy) and stays close when the FE model keeps 4 or more
# modes: the vehicle is slow compared with the bridge (the 30 ft wavelength forces at
# 2.7 Hz, far from 1.35 Hz, and the critically damped 0.285 Hz body hardly transmits
# it), so the response is nearly the first-mode static shape. The difference that
# remains is the one the notes name: a point load does not deflect the beam in the shape
# $\sin \pi s / L$, so the higher modes add a little static deflection under the load.

# %%
ratio = table200["max down deflection (in)"] / table200.loc["SS 1 mode", "max down deflection (in)"]
print("deflection relative to SS 1 mode:", ratio.round(4).to_dict())


def check_models(ratio, within):
    """The text's claims on a table's deflections relative to SS 1 mode: FE 1 mode equal to
    the mesh accuracy (0.1 %), every model with more modes deflecting more (the point load's
    higher modes), by less than ``within`` (a fraction)."""
    assert abs(ratio["FE 1 mode"] - 1) < 1e-3, ratio
    more = ratio.drop(["SS 1 mode", "FE 1 mode"])
    assert np.all(more > 1) and np.all(more - 1 < within), ratio


# "Agreement with the notes" below: the 200 ft set within about 1 % (to the digit written)
check_models(ratio, 0.015)

# %% [markdown]
# ## The 140 ft set on the validation profile
#
# The notes' "140ft_span SLG, mode 1 only, 0 % bridge damping" comparison, on the
# artificial ISO 8608 profile `ISO_C10-300e-06_w-2_1.csv` (inch CSV) with the bridge from
# 320 ft. `vb.datasets.load_profile` reads it from `$VBICTL_DATA`, a `shared/data`
# checkout or the user cache, or downloads it from its pinned source; only offline,
# without a copy, a seeded ISO 8608 class C profile ($w = 2$) of the same length stands in.

# %%
START = vb.examples.NOTES_BRIDGE_START
L140 = 140 * ft
try:
    road = vb.datasets.load_profile("iso8608-validation/ISO_C10-300e-06_w-2_1.csv")
    print(f"validation profile: {road.metadata['source']} ({road.length / ft:.0f} ft)")
except vb.datasets.DatasetUnavailable as exc:
    road = vb.iso8608_profile(START + L140 + 10.0, 0.025, road_class="C", seed=2026,
                              name="generated ISO C")
    print(f"NOTE: {exc}\nUsing a seeded generated ISO 8608 class C profile instead, so the "
          "numbers below are not those of the notes' validation profile")
if QUICK:
    road = road.resample(3 * inch)

truck = vb.examples.notes_test_truck()
base140 = vb.examples.notes_bridge_140ft()
bridges140 = models(L140, base140.EI, base140.mass_per_length)
with warnings.catch_warnings():
    # On this class C road the 200 slinch truck's contact force goes negative briefly (mostly
    # on the approach): the linear model -- the notes' and ours -- keeps the wheel on the road.
    warnings.simplefilter("ignore", vb.LiftOffWarning)
    runs140 = {name: cross(b, truck, road, vb.examples.NOTES_SPEED, bridge_start=START)
               for name, b in bridges140.items()}
r = runs140["SS 1 mode"]
print(f"lift-off (negative contact force) at {r.lift_off_indices.size} of {r.time.size} steps, "
      f"first at {r.position[r.lift_off_indices[0]] / ft:.0f} ft" if r.lift_off else "no lift-off")
table140 = summary(runs140, window="notes")
print(table140.round(4).to_string())
whole = {name: r.max_contact_force / kip for name, r in runs140.items()}
print("max contact force over the whole crossing (kip), approach included:",
      {k: round(v, 2) for k, v in whole.items()})
# on the span the columns tell the bridge models apart; over the whole crossing the peak
# is on the approach and the same for all of them
spread = table140["max contact force on the span (kip)"].agg(np.ptp)
print(f"spread of the on-span contact-force peak over the models: {spread:.3f} kip, of the "
      f"whole-crossing peak: {np.ptp(list(whole.values())):.3f} kip")
# "Agreement with the notes" below: the 140 ft set within a few (under 3) per cent
check_models(table140["max down deflection (in)"]
             / table140.loc["SS 1 mode", "max down deflection (in)"], 0.03)
# the text below: over the whole crossing the contact force peaks on the approach, the same
# for every model; on the span the models' peaks differ by under a tenth of the force's
# dynamic part (the profile under the wheel decides it); the lift-off is on the approach
on_span_peak = table140["max contact force on the span (kip)"]
assert np.ptp(list(whole.values())) < 1e-6 and min(whole.values()) > on_span_peak.max()
assert spread < 0.1 * (on_span_peak.min() - truck.weight / kip), spread
lift_on_span = int(np.sum(r.position[r.lift_off_indices] >= START))
if r.lift_off:   # mostly on the approach (the summary below)
    assert lift_on_span < 0.5 * r.lift_off_indices.size, lift_on_span

# %%
fig, ax = plt.subplots(figsize=(8, 4))
for name, r in runs140.items():
    ax.plot((r.position - START) / ft, r.displacement / inch, label=name)
ax.set(xlabel="vehicle position on the span (ft)", ylabel="midspan deflection (in)",
       title="140 ft set, 720 in/s, validation profile")
ax.legend()
plt.show()

# %% [markdown]
# Here the truck is tuned near the bridge (3.2 vs 3 Hz) and the response is dynamic, but
# it is still carried by mode 1: the 140 ft models agree with each other within a few per
# cent in deflection. The contact force and the vehicle acceleration are taken with the
# truck on the span: over the whole crossing they peak on the approach, where every model
# is the same rigid road. On the span too they depend on the profile under the wheel more
# than on the bridge model.
#
# ## Fast engine against the python-control reference
#
# `crossing_response(..., method="reference")` runs `control.input_output_response` on
# the `vb.interconnect` system (DOP853). It is slow (python-control evaluates the
# interconnection block by block), so it runs on the smooth road in quick mode and on the
# 30 ft harmonic profile at 6 in spacing in the full run.

# %%
bridge1 = bridges140["SS 1 mode"]
if QUICK:
    ref_road, tol = None, {"rtol": 1e-8, "atol": 1e-12}
else:
    xr = np.arange(0.0, L140 + 2 * ft, 6 * inch)
    ref_road = vb.Profile(0.02 * ft * np.sin(2 * np.pi * xr / (30 * ft)), dx=6 * inch)
    tol = {"rtol": 1e-8, "atol": 1e-12}
t0 = time.perf_counter()
fast = vb.crossing_response(bridge1, truck, ref_road, vb.examples.NOTES_SPEED, start="rest")
t_fast = time.perf_counter() - t0
t0 = time.perf_counter()
ref = vb.crossing_response(bridge1, truck, ref_road, vb.examples.NOTES_SPEED, method="reference",
                           start="rest", solve_ivp_kwargs=tol)
t_ref = time.perf_counter() - t0
err = np.max(np.abs(fast.displacement - ref.displacement)) / fast.max_displacement
err_f = np.max(np.abs(fast.contact_force - ref.contact_force)) / truck.weight
print(f"road: {'smooth' if ref_road is None else '30 ft harmonic'}; max deflection fast "
      f"{fast.max_displacement / inch:.6f} in, reference {ref.max_displacement / inch:.6f} in")
print(f"largest difference: deflection {err:.2e} of the peak, contact force {err_f:.2e} of W; "
      f"time fast {t_fast:.2f} s, reference {t_ref:.1f} s")
assert err < 1e-6   # "Agreement with the notes" below: to about 1e-6 of the peak deflection
# The contact-force difference on the sampled profile is the one-sided value at the nodes,
# where the profile rate jumps; the deflection (a state) has no such jump.

# %% [markdown]
# ## The notes' integration: forward Euler, no convective term
#
# The notes stepped the state-space model with forward Euler at one step per profile
# sample, $\Delta t = \Delta x / v$, and wrote the contact-point rate as
# $\dot z_c = \dot r + \varphi \dot q$, without $v \varphi' q$. vbictl does neither (its
# engine is RK4 with nodes on every profile sample and keeps the convective term), but it
# keeps that scheme **for comparison only** as `vb.notes_euler_response`: any vbictl
# bridge's modal data and a `SprungMass`, states from static equilibrium, the profile rate
# piecewise constant. Forward Euler adds energy to
# an undamped oscillator (amplification $\sqrt{1 + (\omega \Delta t)^2}$ per step), so it
# is only usable for the 1-mode model; higher modes blow up at this step.

# %%
def euler_crossing(bridge, vehicle, profile, speed, **kw):
    """The notes' forward Euler (``vb.notes_euler_response``), summarised like the table."""
    kw.setdefault("start", start_for(kw.get("bridge_start", 0.0)))
    h = vb.notes_euler_response(bridge, vehicle, profile, speed, **kw)
    return pd.Series({"max down deflection (in)": h["deflection"].min() / inch,
                      "max contact force (kip)": h["contact_force"].max() / kip,
                      "max |vehicle accel| (in/s^2)": np.max(np.abs(h["vehicle_acceleration"]))
                      / inch})


def integration_table(bridge, vehicle, profile, speed, bridge_start=0.0):
    r = cross(bridge, vehicle, profile, speed, bridge_start=bridge_start)
    on = r.position <= bridge_start + bridge.length
    rows = {"vbictl RK4 (with v phi' q)": pd.Series({
        "max down deflection (in)": r.displacement[on].min() / inch,
        "max contact force (kip)": r.contact_force[on].max() / kip,
        "max |vehicle accel| (in/s^2)": np.max(np.abs(r.vehicle_acceleration[on])) / inch})}
    for conv in (True, False):
        label = "with" if conv else "without"
        rows[f"Euler dt=dx/v, {label} v phi' q"] = euler_crossing(
            bridge, vehicle, profile, speed, bridge_start=bridge_start, convective=conv)
    for conv in (True, False):
        label = "with" if conv else "without"
        rows[f"Euler dt=dx/v/{SUBSTEPS}, {label} v phi' q"] = euler_crossing(
            bridge, vehicle, profile, speed, bridge_start=bridge_start, convective=conv,
            substeps=SUBSTEPS)
    return pd.DataFrame(rows).T


SUBSTEPS = 10 if QUICK else 50


print("200 ft set (1 mode):")
euler200 = integration_table(bridges200["SS 1 mode"], truck200, harmonic, V200)
print(euler200.round(4).to_string())
print("\n140 ft set (1 mode), validation profile, bridge from 320 ft:")
with warnings.catch_warnings():
    warnings.simplefilter("ignore", vb.LiftOffWarning)
    euler140 = integration_table(bridge1, truck, road, vb.examples.NOTES_SPEED, START)
print(euler140.round(4).to_string())

# %%
euler_pct = {}
for name, tab in (("200 ft", euler200), ("140 ft", euler140)):
    d = tab["max down deflection (in)"]
    rk = d.iloc[0]
    euler_pct[name] = (100 * (d.iloc[1] / rk - 1), 100 * (d.iloc[3] / rk - 1),
                       100 * (d.iloc[4] / d.iloc[3] - 1))
    print(f"{name}: forward Euler at dt=dx/v changes the peak deflection by "
          f"{euler_pct[name][0]:+.2f} %; at dt/{SUBSTEPS} by {euler_pct[name][1]:+.2f} %; "
          f"dropping v phi' q (at dt/{SUBSTEPS}) by {euler_pct[name][2]:+.2f} %")
# "Agreement with the notes" below: forward Euler pumps energy into the bridge mode, more on
# the 140 ft set (the larger omega dt) and far less at dt/SUBSTEPS; dropping v phi' q matters
# much less, well under 1 % (here: under 0.5 %) on both sets
for e_dt, e_sub, e_conv in euler_pct.values():
    assert 0 < e_sub < e_dt / 5 and abs(e_conv) < min(0.5, e_dt), euler_pct
assert euler_pct["140 ft"][0] > euler_pct["200 ft"][0]
# ... "a few per cent on the 140 ft set over its 7.7 s run on 25 mm samples" (the full run's
# spacing; quick mode's 75 mm gives more)
r140 = runs140["SS 1 mode"]
assert round(r140.time[-1] - r140.time[0], 1) == 7.7
if not QUICK:
    assert 1 < euler_pct["140 ft"][0] < 5, euler_pct

# %% [markdown]
# ## Agreement with the notes
#
# * **Agrees**: the 1-mode state-space beam matches an FE beam with 1 mode, and stays
#   close to FE with 4 (and 20) modes, for both sets -- the notes' conclusion. The
#   residual difference is the point load's local, higher-mode deflection, as the notes
#   explain (full run: 200 ft set within about 1 %, 140 ft set within a few per cent).
# * **Differs, the 200 ft bridge**: the notes print $E$ as 576000 lb/ft², which gives a
#   0.04 Hz bridge; only 576000 kip/ft² gives a plausible 1.35 Hz one, used here (as in
#   `vb.examples`). The notes give the comparison only as plots, so there are no numbers
#   to match.
# * **Differs, integration**: forward Euler at $\Delta t = \Delta x / v$ pumps energy
#   into the undamped bridge mode (a few per cent on the 140 ft set over its 7.7 s
#   run on 25 mm samples, growing with $\omega\Delta t$); dropping $v\varphi' q$
#   matters much less (well under 1 % on both sets), but it is physically required: it is
#   the rate of the contact point riding over a sloping deflected beam. vbictl's fast
#   engine agrees with the python-control reference to about 1e-6 of the peak deflection.


# %%
from IPython.display import Markdown, display  # noqa: E402


def _row(table, name):
    return table.loc[name, "max down deflection (in)"], table.loc[name, "DAF (beam)"]


many = [k for k in table200.index if k.startswith("FE") and k != "FE 1 mode"][-1]
lines = []
for label, tab, eul in (("200 ft set", table200, euler200), ("140 ft set", table140, euler140)):
    d1, daf1 = _row(tab, "SS 1 mode")
    dm, _ = _row(tab, many)
    e = eul["max down deflection (in)"]
    lines.append(
        f"{label}: SS 1 mode {d1:.4f} in (DAF {daf1:.3f}), {many} {dm:.4f} in "
        f"({100 * (dm / d1 - 1):+.1f} %); forward Euler at $\\Delta t = \\Delta x/v$ "
        f"{100 * (e.iloc[1] / e.iloc[0] - 1):+.1f} % peak deflection, dropping "
        f"$v\\varphi' q$ (at $\\Delta t/{SUBSTEPS}$) {100 * (e.iloc[4] / e.iloc[3] - 1):+.2f} %.")
r = runs140["SS 1 mode"]
lift = r.lift_off
display(Markdown(
    f"This run ({'quick: 75 mm samples, where the Euler error is larger' if QUICK else 'full'}"
    "):\n\n" + "\n".join(f"* {t}" for t in lines)
    + (f"\n\nThe 140 ft set has brief wheel lift-off, mostly on the class C approach "
       f"({r.lift_off_indices.size} steps, {lift_on_span} of them on the span; the linear "
       "model, like the notes', keeps the wheel on the road)." if lift else "")))
