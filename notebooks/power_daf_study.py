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
# # Power at the bridge-critical spatial frequency against the DAF
#
# The study notes' "limited parametric study" (their "power of profile at spatial frequency
# n = fnb/vel": "Profile Characterization Parameter 1" taken at each crossing's own speed
# instead of at 50 mph) asks whether one number of a profile's frequency content
# predicts the bridge's dynamic amplification: the power of the profile at the spatial
# frequency whose forcing frequency equals the bridge's,
#
# $$n_b = f_b / v \qquad (\lambda_b = v / f_b),$$
#
# over profiles of many IRIs and wavinesses $w$, and names the waviness with the highest
# response (their summary: "the frequency content may be assumed to be that corresponding
# to ISO 8608 waviness (w) equal to (highest response)" -- the value is missing there).
#
# Here: a Monte Carlo over random-phase realisations (seeds) x IRI x waviness with
# `vb.monte_carlo`, whose metric `critical_power` is that power -- the Welch PSD of the
# road the truck crosses (approach and span) at $n_b$ -- next to the DAF of the same
# crossing. The set is the notes': the 140 ft, 3 Hz, 2000 slinch bridge, the 200 slinch,
# 3.2 Hz test truck at 720 in/s, 100 ft of approach (`vb.Scenario()`'s defaults), DAF
# against the beam's static deflection $WL^3/48EI$ (`static="beam"`), the largest
# downward deflection over the crossing.
#
# Set `VBICTL_QUICK=1` for a small, fast version (what the test suite runs).

# %%
import os
import time
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import xarray as xr
from IPython.display import Markdown, display

import vbictl as vb
from vbictl.units import ft, inch

QUICK = os.environ.get("VBICTL_QUICK") == "1"
T0 = time.perf_counter()

IRIS = [100.0, 300.0] if QUICK else [50.0, 100.0, 200.0, 300.0, 400.0]      # in/mi
WAVINESSES = [1.5, 2.5, 3.5] if QUICK else [1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
N_SAMPLES = 6 if QUICK else 40          # random-phase realisations per (IRI, w)
SEED = 2027

base = vb.Scenario()
bridge, truck, _, speed, approach = base.build()
n_b = bridge.frequencies[0] / speed
print(f"bridge {bridge.length / ft:.0f} ft, f_b = {bridge.frequencies[0]:.2f} Hz; "
      f"speed {speed / inch:.0f} in/s; n_b = f_b / v = {n_b:.4f} cycles/m "
      f"(wavelength {1 / n_b / ft:.1f} ft)")
print(f"{len(IRIS)} IRIs x {len(WAVINESSES)} wavinesses x {N_SAMPLES} realisations = "
      f"{len(IRIS) * len(WAVINESSES) * N_SAMPLES} crossings"
      + (" (quick mode)" if QUICK else ""))

# %% [markdown]
# ## The Monte Carlo
#
# One `vb.monte_carlo` per (IRI, $w$): each sample a new random-phase ISO 8608 profile
# scaled to that IRI. The seed of each cell is derived from `SEED` and the cell, so the
# study is reproducible and a cell does not depend on the others.

# %%
cells = []
with warnings.catch_warnings():
    warnings.simplefilter("ignore", vb.LiftOffWarning)   # lift_off is a metric
    for i, iri in enumerate(IRIS):
        row = []
        for j, w in enumerate(WAVINESSES):
            scenario = vb.Scenario(iri=iri, waviness=w)
            row.append(vb.monte_carlo(N_SAMPLES, scenario, seed=SEED + 100 * i + j,
                                      static="beam"))
        cells.append(xr.concat(row, dim=pd.Index(WAVINESSES, name="waviness")))
ds = xr.concat(cells, dim=pd.Index(IRIS, name="iri"))
table = ds[["daf", "critical_power", "profile_iri", "lift_off"]].to_dataframe().reset_index()
print(table.groupby(["iri", "waviness"])[["daf", "critical_power"]]
      .agg(["mean", "min", "max"]).to_string(float_format=lambda v: f"{v:.3g}"))

# %% [markdown]
# ## DAF against the power at $n_b$

# %%
power = table["critical_power"].to_numpy()
daf = table["daf"].to_numpy()
ok = np.isfinite(power) & (power > 0)


def rank(a):
    return np.argsort(np.argsort(a)).astype(float)


def pearson(a, b):
    return float(np.corrcoef(a, b)[0, 1])


r_log = pearson(np.log10(power[ok]), daf[ok])                  # DAF vs log power
rho = pearson(rank(power[ok]), rank(daf[ok]))                 # Spearman's rank correlation
rho_iri = pearson(rank(table["profile_iri"].to_numpy()[ok]), rank(daf[ok]))

fig, ax = plt.subplots(figsize=(7.5, 4.5))
for w, c in zip(WAVINESSES, plt.cm.viridis(np.linspace(0, 0.9, len(WAVINESSES)))):
    sel = (table["waviness"] == w).to_numpy() & ok
    ax.semilogx(power[sel] / ft**3, daf[sel], "o", ms=3.5, color=c, alpha=0.75,
                label=f"w = {w:g}")
ax.set(xlabel=f"elevation PSD at n_b = f_b/v = {n_b * ft:.3f} cycles/ft (ft$^3$/cycle)",
       ylabel="DAF (beam static)",
       title=f"{len(IRIS)} IRIs, {N_SAMPLES} realisations each: Spearman rho = {rho:.2f}")
ax.legend(fontsize=8)
plt.show()
print(f"correlation of DAF with log10(power at n_b): Pearson r = {r_log:.3f}; "
      f"Spearman rho = {rho:.3f} (with the crossed road's IRI: rho = {rho_iri:.3f}); "
      f"{ok.sum()} of {ok.size} samples with a resolved power")

# %% [markdown]
# ## Which waviness gives the highest response
#
# At equal IRI, the mean (and the 95th percentile) of the DAF over the realisations, per
# waviness; the worst $w$ is the one with the largest mean DAF averaged over the IRIs.

# %%
by_w = table.groupby(["iri", "waviness"])["daf"]
mean = by_w.mean().unstack("waviness")
p95 = by_w.quantile(0.95).unstack("waviness")
print("mean DAF (rows IRI in/mi, columns w):")
print(mean.round(3).to_string())
print("\n95th percentile DAF:")
print(p95.round(3).to_string())
mean_w = mean.mean(axis=0)                                 # over the IRIs
se_w = np.sqrt((by_w.sem().unstack("waviness") ** 2).sum(axis=0)) / len(mean)
worst_w = float(mean_w.idxmax())
# the wavinesses whose mean is within twice the standard error of the difference of the worst
near_w = [float(w) for w in WAVINESSES
          if mean_w[worst_w] - mean_w[w] <= 2 * np.hypot(se_w[worst_w], se_w[w])]
worst_each = {float(i): float(mean.loc[i].idxmax()) for i in mean.index}
power_by_w = table.groupby("waviness")["critical_power"].median()
power_cells = table.groupby(["iri", "waviness"])["critical_power"].median().unstack("waviness")

fig, ax = plt.subplots(figsize=(6, 3.5))
for iri in IRIS:
    ax.plot(WAVINESSES, mean.loc[iri], "o-", label=f"IRI {iri:g} in/mi")
ax.set(xlabel="waviness w", ylabel="mean DAF over realisations")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ## What the study says

# %%
strength = ("strong" if abs(rho) >= 0.7 else "moderate" if abs(rho) >= 0.4 else "weak")
spread = table.groupby(["iri", "waviness"])["daf"].agg(lambda d: d.max() - d.min())
# the power at n_b against the IRI, log-log over every crossing: 2 if it grows as its square
iri_exponent = float(np.polyfit(np.log(table["iri"][ok]), np.log(power[ok]), 1)[0])
# within a cell (one IRI and w: only the phases differ) the power ranks the DAFs far less well
rho_cell = float(np.mean([pearson(rank(g["critical_power"]), rank(g["daf"]))
                          for _, g in table.groupby(["iri", "waviness"])]))
range_cell = spread.groupby("iri").median()                   # phases, at one IRI
range_w = mean.max(axis=1) - mean.min(axis=1)                 # waviness, at one IRI
lowest_w = min(WAVINESSES)

# the notes' "limited parametric study": DAF against the power at n = fnb/vel -- here strongly
# correlated, and better than with the IRI
assert rho >= 0.7 and rho > rho_iri, (rho, rho_iri)
# the power grows with the IRI as its square (exponent within 0.1 of 2); at every IRI it is
# lowest at the lowest waviness
assert abs(iri_exponent - 2) < 0.1, iri_exponent
assert all(power_cells.idxmin(axis=1) == lowest_w), power_cells
# the notes' caveat ("perhaps no longer relevant due to the impact of phase"): at every IRI
# the phases move the DAF more than the waviness does, and within a cell the power at n_b
# ranks the DAFs less than half as well as over all crossings
assert all(range_cell > range_w), (range_cell, range_w)
assert rho_cell < 0.5 * rho, rho_cell
# the notes' blank, "waviness (w) equal to (highest response)": at every IRI the lowest w gives
# the lowest mean DAF; the worst w is at the long-wave end, w = 3.5 in the full run, with
# w = 3 within the sampling error
assert all(mean.idxmin(axis=1) == lowest_w) and worst_w >= 2.5, mean
if not QUICK:
    assert worst_w == 3.5 and near_w == [3.0, 3.5], (worst_w, near_w)

near_text = ", ".join(f"{w:g}" for w in near_w)
display(Markdown(f"""
* **Correlation.** Over {ok.sum()} crossings the DAF and the power at $n_b$ are
  {strength}ly correlated: Spearman $\\rho$ = {rho:.2f}, Pearson $r$ = {r_log:.2f} against
  $\\log_{{10}}$ of the power (with the crossed road's IRI, $\\rho$ = {rho_iri:.2f}): the power
  at $n_b$ ranks the DAFs better than the IRI does. The power at $n_b$ grows with the IRI as
  its square (log-log slope {iri_exponent:.2f}) and, at equal IRI, is lowest at
  w = {lowest_w:g} at every IRI (median power over all IRIs: {", ".join(
      f"{v:.2e} m³ at w = {w:g}" for w, v in power_by_w.items())}): scaling to one IRI
  gives the longer-wave profiles more amplitude at the {1 / n_b / ft:.0f} ft the bridge
  responds to.
* **Phase.** At one IRI and $w$ the DAF still spans up to {spread.max():.2f} between
  realisations (the largest range over the cells); at every IRI the median range within a
  cell ({", ".join(f"{v:.2f}" for v in range_cell)}) is larger than the range of the mean
  DAF over the wavinesses ({", ".join(f"{v:.2f}" for v in range_w)}). The IRI and $w$ of a
  cell cannot predict that spread, and the realised power at $n_b$ ranks the DAFs within a
  cell only weakly (Spearman $\\rho$ {rho_cell:.2f} on average, against {rho:.2f} over all
  crossings) -- the notes' own caveat ("perhaps no longer relevant due to the impact of
  phase").
* **Worst waviness.** Averaged over the IRIs the highest mean DAF is at
  **w = {worst_w:g}** ({mean_w[worst_w]:.3f}; per IRI: {", ".join(
      f"{i:g} in/mi: {w:g}" for i, w in worst_each.items())}); within twice the standard error
  of the difference of it: w = {near_text}. At every IRI the lowest waviness, w = {lowest_w:g},
  gives the lowest mean DAF. This fills the notes' blank "waviness (w) equal to (highest
  response)" for this bridge and truck with the long-wave end of the range, w = {near_text},
  rather than one value{" (quick mode: few realisations)" if QUICK else ""}.
"""))
print(f"notebook ran in {time.perf_counter() - T0:.1f} s ({'quick' if QUICK else 'full'} mode)")
