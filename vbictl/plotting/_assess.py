"""Figures and the report folder of an :class:`vbictl.Assessment` (``vbictl assess``).

Everything drawn or tabulated here is a number the assessment holds; this
module only presents it, in one unit system throughout -- US customary (ft, in,
mph, lbf, in/mi, the PSD in in²·ft) or SI (m, mm, km/h, kN, m/km, m³) --
figures, tables and CSV columns alike (each CSV column names its unit).
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from .._format import DisplayUnits as _Units
from .._format import span_text, spec_label
from ..metrics import AASHTO_IM
from ..units import slinch
from ._profiles import ground_panels

__all__ = ["assessment_figures", "write_assessment_report"]

# --------------------------------------------------------------------------- figures
def _profile_figure(a, t, u):
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 5.4))
    p = t.profile
    (L, lu), (E, eu), (Ri, iu) = u.length, u.elevation, u.iri
    x = p.distance / lu
    ax1.plot(x, p.elevation / eu, lw=0.8, color="C0", label="elevation")
    b0 = t.bridge_station
    for ax in (ax1, ax2):
        ax.axvspan(b0 / lu, (b0 + a.bridge.length) / lu, color="0.9", zorder=0)
    ax1.text((b0 + a.bridge.length / 2) / lu, 1.0, "bridge", transform=ax1.get_xaxis_transform(),
             ha="center", va="top", fontsize=9, color="0.4")
    for k, c in enumerate(t.straightedge):
        if len(c.violations):
            st = c.violations["station"].to_numpy()
            ax1.plot(st / lu, p.elevation_at(st) / eu, "v^"[k % 2], ms=4, ls="none",
                     color=f"C{k + 1}", label=f"out of {c.length / lu:g} {L} spec "
                     f"({len(c.violations)})")
    ax1.set_ylabel(f"elevation ({E})")
    ax1.legend(fontsize=8, loc="best")
    ci = t.continuous_iri
    ax2.plot(ci["station"] / lu, ci["iri"] / iu, lw=0.9, color="C0",
             label=f"continuous IRI, {a.settings['continuous_iri_base'] / lu:.3g} {L} base")
    k = int(ci["iri"].idxmax())
    ax2.plot(ci["station"][k] / lu, ci["iri"][k] / iu, "o", color="C3",
             label=f"max {ci['iri'][k] / iu:.3g} {Ri}")
    ax2.axhline(t.iri.value / iu, color="0.4", ls="--", lw=0.8,
                label=f"overall {t.iri.value / iu:.3g} {Ri}")
    ax2.set_xlabel(f"station ({L})")
    ax2.set_ylabel(f"IRI ({Ri})")
    ax2.legend(fontsize=8, loc="best")
    fig.suptitle(f"{t.name}: profile and roughness")
    fig.tight_layout()
    return fig


def _psd_figure(a, t, u):
    fig, ax = plt.subplots(figsize=(7, 4.6))
    s = t.spectrum
    (N, nu), (G, gu), (L, lu) = u.spatial, u.psd, u.length
    keep = (s.n > 0) & (s.psd > 0)
    ax.loglog(s.n[keep] / nu, s.psd[keep] / gu, lw=0.9, label="Welch PSD")
    if t.iso_fit is not None:
        nf = np.geomspace(*t.iso_fit.band, 50)
        verdict = (f"class {t.iso_fit.road_class}" if t.iso_fit.iso_like else
                   "not ISO 8608-like")
        ax.loglog(nf / nu, t.iso_fit.psd(nf) / gu, "k--", label=f"ISO 8608 fit: Gd(n0) = "
                  f"{t.iso_fit.gd0 * 1e6:.3g}e-6 m³, w = {t.iso_fit.waviness:.2f}, {verdict}")
    cr = t.critical
    (V, vu) = u.speed
    ax.axvspan(cr["n_min"] / nu, cr["n_max"] / nu, color="C3", alpha=0.15,
               label=f"critical band λ = v/f1, {cr['speed_min'] / vu:.0f}-"
               f"{cr['speed_max'] / vu:.0f} {V} ({cr['wavelength_min'] / lu:.1f}-"
               f"{cr['wavelength_max'] / lu:.1f} {L})")
    if cr["psd_at_notes_speed"] is not None:
        ax.plot(cr["n_at_notes_speed"] / nu, cr["psd_at_notes_speed"] / gu, "o", color="C3",
                label=f"PSD at f1/50 mph: {cr['psd_at_notes_speed'] / gu:.3g} {G}")
    # generated profiles are band-limited; show six decades below the peak, not the roll-off
    top = s.psd[keep].max() / gu
    ax.set_ylim(max(s.psd[keep].min() / gu, 1e-6 * top) / 2, 3 * top)
    ax.set_xlabel(f"spatial frequency n ({N})")
    ax.set_ylabel(f"elevation PSD ({G})")
    sec = ax.secondary_xaxis("top", functions=(lambda n: 1 / np.maximum(n, 1e-12) / (nu * lu),
                                               lambda lam: 1 / np.maximum(lam, 1e-12)
                                               / (nu * lu)))
    sec.set_xlabel(f"wavelength ({L})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7.5, loc="lower left")
    fig.suptitle(f"{t.name}: spectrum and bridge-critical wavelengths", fontsize=10)
    fig.tight_layout()
    return fig


def _daf_figure(a, u):
    fig, ax = plt.subplots(figsize=(7, 4.4))
    c = a.crossings
    (V, vu) = u.speed
    multi = len(a.tracks) > 1
    for k, ((track, veh), sub) in enumerate(c.groupby(["track", "vehicle"], sort=False)):
        ax.plot(sub["speed"] / vu, sub["daf"], "o-", color=f"C{k}",
                label=f"{track}: {veh}" if multi else veh)
        lifted = sub[sub["lift_off"]]
        ax.plot(lifted["speed"] / vu, lifted["daf"], "x", color="k", ms=8,
                label="wheel lift-off" if k == 0 and len(lifted) else None)
    ax.axhline(a.target, color="C3", ls="--", lw=1, label=f"target DAF {a.target:.2f}")
    w = a.worst
    ax.annotate(f"worst {w['daf']:.2f}", (w["speed"] / vu, w["daf"]), textcoords="offset points",
                xytext=(6, 6), fontsize=8)
    ax.set_xlabel(f"speed ({V})")
    ax.set_ylabel(f"DAF (static: {a.static})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Dynamic amplification against speed (profile as measured)", fontsize=10)
    fig.tight_layout()
    return fig


def _remedy_figure(a, u):
    table = a.remedy_table()
    (Q, qu) = u.volume
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.5, 0.9 + 0.45 * len(table)))
    labels = [(r if len(a.tracks) == 1 else f"{t}: {r}")
              + ("" if rank is None or str(rank) == "<NA>" else f"  [{rank}]")
              for t, r, rank in zip(table["track"], table["remedy"], table["rank"])]
    y = np.arange(len(table))
    colours = ["0.6" if kind == "none" else ("C0" if rec else "0.8")
               for kind, rec in zip(table["kind"], table["recommendable"])]
    ax1.barh(y, table["worst_daf"], color=colours,
             hatch=[None if rec or kind == "none" else "//" for kind, rec in
                    zip(table["kind"], table["recommendable"])])
    ax1.axvline(a.target, color="C3", ls="--", lw=1, label=f"target {a.target:.2f}")
    ax1.set_yticks(y, labels, fontsize=8)
    ax1.invert_yaxis()
    ax1.set_xlabel("worst DAF over vehicles and speeds")
    ax1.legend(fontsize=8)
    ax2.barh(y, table["volume"] / qu, color=["C1" if rec else "0.8"
                                             for rec in table["recommendable"]])
    ax2.set_yticks(y, [""] * len(y))
    ax2.invert_yaxis()
    ax2.set_xlabel(f"material removed ({Q})")
    fig.suptitle("Remedies compared ([rank]; hatched: a diagnostic, not a remedy)", fontsize=10)
    fig.tight_layout()
    return fig


def _ground_figure(a, t, u):
    """Each remedy's ground surface over the original, and its depth of cut."""
    (L, lu), (E, eu) = u.length, u.elevation
    rems = t.remedies
    fig, axes = plt.subplots(2 * len(rems), 1, sharex=True,
                             figsize=(8.5, 1.2 + 2.5 * len(rems)),
                             gridspec_kw={"height_ratios": [1.6, 1.0] * len(rems)})
    # the stretch is numbered from the vehicle start: show the track's own stations
    shift = t.vehicle_start
    b0, b1 = t.bridge_station, t.bridge_station + a.bridge.length
    for k, r in enumerate(rems):
        top, bottom = axes[2 * k], axes[2 * k + 1]
        original = _shift(t.stretch, shift)
        ground = _shift(r.profile, shift)
        depth = original.elevation - ground.elevation
        ground_panels([top, bottom], original, ground, depth, L, E,
                      label=r.name if r.recommendable else f"{r.name}: filtered shape")
        for ax in (top, bottom):
            ax.axvspan(b0 / lu, b1 / lu, color="0.93", zorder=0)
        top.set_title(f"{r.name}: {r.volume / u.volume[1]:.3g} {u.volume[0]}, max cut "
                      f"{r.max_depth / eu:.3g} {E}" + ("" if r.passes is None else
                                                      f" ({r.passes} pass(es))"), fontsize=9)
        if k < len(rems) - 1:
            bottom.set_xlabel("")
    fig.suptitle(f"{t.name}: ground surfaces of the remedies (span shaded)", fontsize=10)
    fig.tight_layout()
    return fig


def _shift(p, offset):
    """``p`` with stations moved by ``offset`` (m)."""
    from ..profiles import Profile

    return Profile(p.elevation, p.dx, p.start + offset, name=p.name)


def assessment_figures(assessment, *, units: str = "US") -> dict:
    """The report's figures, by file name.

    Parameters
    ----------
    assessment : vbictl.Assessment
    units : {"US", "SI"}
        Units of the axes.

    Returns
    -------
    dict
        File name (``profile.png``, ``psd.png``, ``daf_speed.png``, and with
        remedies ``remedies.png`` and ``ground.png``; per track with a suffix when
        there are several) -> :class:`matplotlib.figure.Figure`.

    Examples
    --------
    >>> import vbictl as vb
    >>> from vbictl.units import ft, inch, mph
    >>> road = vb.iso8608_profile(260 * ft, 1 * inch, road_class="A", seed=1)
    >>> a = vb.assess(road, vb.examples.notes_bridge_140ft(), vb.examples.notes_test_truck(),
    ...               [50 * mph], remedies=False)
    >>> sorted(assessment_figures(a))
    ['daf_speed.png', 'profile.png', 'psd.png']
    """
    u = _Units.of(units)
    figs = {}
    for i, t in enumerate(assessment.tracks):
        suffix = "" if len(assessment.tracks) == 1 else f"_{i + 1}"
        figs[f"profile{suffix}.png"] = _profile_figure(assessment, t, u)
        figs[f"psd{suffix}.png"] = _psd_figure(assessment, t, u)
        if t.remedies:
            figs[f"ground{suffix}.png"] = _ground_figure(assessment, t, u)
    figs["daf_speed.png"] = _daf_figure(assessment, u)
    if any(t.remedies for t in assessment.tracks):
        figs["remedies.png"] = _remedy_figure(assessment, u)
    return figs


# --------------------------------------------------------------------------- tables (CSV)
def _crossing_table(df, u):
    """A crossings table in display units, each column named with its unit."""
    (V, vu), (E, eu), (F, fu) = u.speed, u.elevation, u.force
    out = df.drop(columns=[c for c in ("speed_mph",) if c in df.columns]).copy()
    conv = {"speed": (f"speed [{V}]", vu), "output_point": (f"output_point [{u.length[0]}]",
                                                               u.length[1]),
            "max_displacement": (f"max_displacement [{E}]", eu),
            "max_contact_force": (f"max_contact_force [{F}]", fu),
            "min_contact_force": (f"min_contact_force [{F}]", fu),
            "max_vehicle_acceleration": ("max_vehicle_acceleration [m/s^2]", 1.0)}
    for col, (name, size) in conv.items():
        if col in out.columns:
            out[col] = out[col] / size
            out = out.rename(columns={col: name})
    return out.rename(columns={c: f"{c} [-]" for c in ("daf_model", "daf_beam", "daf", "im")
                               if c in out.columns})


def _remedy_csv(table, u):
    out = table.copy()
    for col, q in (("volume", "volume"), ("max_depth", "elevation"), ("iri", "iri")):
        out[col] = out[col] / getattr(u, q)[1]
        out = out.rename(columns={col: f"{col} [{u.ascii(q)}]"})
    return out.rename(columns={"worst_daf": "worst_daf [-]", "worst_im": "worst_im [-]"})


# --------------------------------------------------------------------------- HTML
_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:980px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.88em}
td,th{border:1px solid #ccc;padding:.25em .55em;text-align:right}
th{background:#f3f3f3}td.l,th.l{text-align:left}
.bad{color:#b00;font-weight:600}.ok{color:#070}
img{max-width:100%;height:auto;display:block;margin:.6em 0}
.conclusion{background:#f7f7ef;border-left:4px solid #bb8;padding:.6em 1em}
.warn{background:#fff3f0;border-left:4px solid #d66;padding:.4em 1em}
"""


def _table(header, rows, left=1, ident=None) -> str:
    head = "".join(f'<th class="{"l" if i < left else ""}">{html.escape(h)}</th>'
                   for i, h in enumerate(header))
    body = "".join("<tr>" + "".join(
        f'<td class="{"l" if i < left else ""}">{c}</td>' for i, c in enumerate(r)) + "</tr>"
        for r in rows)
    attr = "" if ident is None else f' id="{ident}"'
    return f"<table{attr}><tr>{head}</tr>{body}</table>"


def _img(png: bytes, alt: str, ident: str | None = None) -> str:
    attr = "" if ident is None else f' id="{ident}"'
    return (f'<img{attr} alt="{html.escape(alt)}" src="data:image/png;base64,'
            f'{base64.b64encode(png).decode()}">')


def _verdict(ok: bool, yes="pass", no="FAIL") -> str:
    return f'<span class="ok">{yes}</span>' if ok else f'<span class="bad">{no}</span>'


def _vehicles_html(a, u) -> str:
    (F, fu) = u.force
    M, mu = ("slinch", slinch) if u.system == "US" else ("kg", 1.0)
    rows = []
    for name, v in a.vehicles.items():
        lm = v.linear_model()
        mass = getattr(v, "mass", getattr(v, "sprung_mass", None))
        damping = getattr(v, "damping_ratio", None)
        rows.append([html.escape(name), html.escape(type(v).__name__),
                     f"{v.weight / fu:,.0f}",
                     "" if mass is None else f"{mass / mu:,.4g}",
                     ", ".join(f"{f:.3g}" for f in v.frequencies),
                     "" if damping is None else f"{100 * float(damping):.3g}",
                     str(lm.static_load.size)])
    return ("<h2>Vehicles</h2>" + _table(["vehicle", "model", f"weight ({F})",
                                          f"(sprung) mass ({M})", "frequencies (Hz)",
                                          "damping ratio (%)", "axles"], rows, 2))


def _track_html(a, t, pngs, suffix, u) -> str:
    e = html.escape
    (L, lu), (E, eu), (Ri, iu) = u.length, u.elevation, u.iri
    out = [f"<h2>Profile: {e(t.name)}</h2>",
           (f"<p>{t.profile.length / lu:.1f} {L} from station {t.profile.start / lu:.1f} {L}, "
            f"spacing {t.profile.dx / eu:.4g} {E}. The vehicle starts at station "
            f"{t.vehicle_start / lu:.1f} {L}; the bridge spans {t.bridge_station / lu:.1f} to "
            f"{(t.bridge_station + a.bridge.length) / lu:.1f} {L}.</p>"),
           _img(pngs[f"profile{suffix}.png"], "profile and continuous IRI"),
           "<h3>Roughness (IRI, ASTM E1926)</h3>"]
    sec = t.sections
    rows = [["whole profile", f"{t.iri.value / iu:.3g}"]]
    rows += [[k, f"{v / iu:.3g}"] for k, v in sec.items() if v is not None]
    out.append(_table(["range", f"IRI ({Ri})"], rows))
    seg = t.iri.segments
    out.append(f"<p>Per segment, from the first station: "
               f"{e(t.iri.describe_segments(lu, L))}.</p>")
    out.append(_table([f"from ({L})", f"to ({L})", f"IRI ({Ri})", "partial"],
                      [[f"{r.start / lu:.1f}", f"{r.end / lu:.1f}", f"{r.iri / iu:.3g}",
                        "yes" if r.partial else "no"] for r in seg.itertuples()], left=0))
    ci = t.continuous_iri
    k = int(ci["iri"].idxmax())
    out.append(f"<p>Continuous IRI ({a.settings['continuous_iri_base'] / lu:.3g} {L} base): "
               f"maximum <b>{ci['iri'][k] / iu:.3g} {Ri}</b> centred at station "
               f"{ci['station'][k] / lu:.1f} {L} ({ci['start'][k] / lu:.1f} to "
               f"{ci['end'][k] / lu:.1f} {L}).</p>")
    out.append("<h3>Straightedge compliance (rolling straightedge)</h3>")
    rows = []
    for c in t.straightedge:
        rows.append([spec_label(c.length, c.tolerance), _verdict(c.passed),
                     f"{c.max_deviation / eu:.3g}", str(len(c.violations))])
    out.append(_table(["specification", "result", f"max |deviation| ({E})", "violations"], rows))
    for c in t.straightedge:
        if len(c.violations):
            v = c.violations
            out.append(f"<details><summary>{spec_label(c.length, c.tolerance)}: "
                       f"{len(v)} violation(s), where</summary>"
                       + _table([f"from ({L})", f"to ({L})", f"worst at ({L})",
                                 f"deviation ({E})"],
                                [[f"{r.start / lu:.1f}", f"{r.end / lu:.1f}",
                                  f"{r.station / lu:.1f}", f"{r.max_deviation / eu:+.3g}"]
                                 for r in v.itertuples()], left=0) + "</details>")
    out.append("<p>Deviation &gt; 0: the profile lies below the straightedge (a dip); "
               "&lt; 0: above it (a bump).</p>")
    out.append("<h3>Spectrum and the bridge-critical wavelengths</h3>")
    fit = t.iso_fit
    (N, nu), (G, gu), (V, vu) = u.spatial, u.psd, u.speed
    if fit is not None:
        out.append(f"<p>ISO 8608 fit over {fit.band[0] / nu:.3g} to {fit.band[1] / nu:.3g} {N}: "
                   f"G<sub>d</sub>(n<sub>0</sub>) = <b>{fit.gd0 * 1e6:.3g}×10⁻⁶ m³</b> (the "
                   f"standard's unit), waviness w = <b>{fit.waviness:.2f}</b>, "
                   + (f"class <b>{fit.road_class}</b>.</p>" if fit.iso_like else
                      "<b>not an ISO 8608-like spectrum</b>: no class is given.</p>"))
    else:
        out.append(f"<p>ISO 8608 fit not available: {e(t.iso_fit_error or '')}</p>")
    cr = t.critical
    p50 = cr["psd_at_notes_speed"]
    out.append(
        f"<p>A profile feature of wavelength λ forces the bridge at f = v/λ; it resonates with "
        f"the first mode (f<sub>1</sub> = {cr['bridge_frequency']:.3f} Hz) for λ = v/f<sub>1</sub>"
        f" = <b>{cr['wavelength_min'] / lu:.1f} to {cr['wavelength_max'] / lu:.1f} {L}</b> over "
        f"{cr['speed_min'] / vu:.0f}-{cr['speed_max'] / vu:.0f} {V} (spatial frequency "
        f"{cr['n_min'] / nu:.4g} to {cr['n_max'] / nu:.4g} {N}); rms elevation in that band "
        f"{cr['band_rms'] / eu:.3g} {E}. The notes' characterization parameter, the PSD at "
        f"n = f<sub>1</sub>/50 mph = {cr['n_at_notes_speed'] / nu:.4g} {N} (λ = "
        f"{cr['wavelength_at_notes_speed'] / lu:.1f} {L}), is "
        + (f"<b>{p50 / gu:.3g} {G}</b>" if p50 is not None else
           "not available (outside the spectrum's resolved range)")
        + f". Welch segment {t.spectrum.metadata['segment_length'] / lu:.1f} {L}.</p>")
    out.append(_img(pngs[f"psd{suffix}.png"], "PSD with the critical band"))
    return "\n".join(out)


def _remedies_html(a, pngs, u) -> str:
    e = html.escape
    (Q, qu), (E, eu), (Ri, iu) = u.volume, u.elevation, u.iri
    m = a.settings.get("machine", {})
    machine = (f"a grinding machine with a {m['wheelbase'] / u.length[1]:.3g} {u.length[0]} "
               f"wheelbase cutting at most {m['depth_per_pass'] / eu:.3g} {E} per pass"
               + ("" if m.get("max_depth") is None else
                  f" and {m['max_depth'] / eu:.3g} {E} in all") if m else "a grinding machine")
    parts = [
        "<h2>Remedies</h2>",
        f"<p>Each remedy is a surface {e(machine)} can cut (no trench or notch narrower than "
        "its head path allows) and no rougher than the road (largest slope and IRI not "
        "higher), applied to the stretch the vehicle drives; every vehicle and speed is "
        "simulated again on it. <b>grind</b>: the least material that meets a straightedge "
        "specification. <b>bridge-aware grind</b>: the least material that keeps every "
        f"vehicle's DAF at or under {a.target:.2f} with no wheel lift-off (a linear program "
        "on the crossings' exact response to the profile). The band-stop of the critical "
        f"wavelengths (±{100 * a.settings['stopband_margin']:g} %, the notes' stopband) both "
        "cuts and fills: it shows which wavelengths matter and is not a remedy. Ranked by: "
        "the worst DAF under the target, then every specification met, then the least "
        "material, then the shallowest cut.</p>"]
    table = a.remedy_table()
    meets = [k for k in table.columns if k.startswith("meets ")]
    rows = []
    for _, r in table.iterrows():
        rank = "" if str(r["rank"]) == "<NA>" else str(r["rank"])
        label = r["remedy"] if len(a.tracks) == 1 else f"{r['track']}: {r['remedy']}"
        passes = "" if str(r["passes"]) == "<NA>" else str(r["passes"])
        rows.append([rank, e(label), f"{r['worst_daf']:.3f}",
                     _verdict(bool(r["meets_target"]), "yes", "no"),
                     f"{r['volume'] / qu:.3g}", f"{r['max_depth'] / eu:.3g}", passes,
                     f"{r['iri'] / iu:.3g}"] + ["yes" if r[k] else "no" for k in meets])
    # the IRI of the stretch the remedies treat, not the track's whole profile's
    parts.append(_table(["rank", "remedy", "worst DAF", f"DAF ≤ {a.target:.2f}",
                         f"removed ({Q})", f"max cut ({E})", "passes",
                         f"stretch IRI ({Ri})"] + meets, rows, left=2, ident="remedy-table"))
    parts.append(_img(pngs["remedies.png"], "remedies compared"))
    for i, t in enumerate(a.tracks):
        suffix = "" if len(a.tracks) == 1 else f"_{i + 1}"
        if f"ground{suffix}.png" in pngs:
            parts.append(_img(pngs[f"ground{suffix}.png"], f"ground surfaces, {t.name}",
                              ident=f"ground-figure{suffix}"))
    return "\n".join(parts)


def _html(a, pngs, u) -> str:
    e = html.escape
    b = a.bridge
    w = a.worst
    (V, vu), (E, eu), (F, fu) = u.speed, u.elevation, u.force
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        "<title>vbictl assess report</title>", f"<style>{_CSS}</style></head><body>",
        "<h1>Bridge dynamic amplification from a road profile</h1>",
        (f"<p>vbictl assess: bridge {e(type(b).__name__)}, {span_text(b, u.system)}, "
         f"f<sub>1</sub> = {b.frequencies[0]:.3f} Hz, {b.n_modes} mode(s), damping "
         f"{100 * float(b.damping_ratio[0]):g} %; approach {a.bridge_start / u.length[1]:.4g} "
         f"{u.length[0]}; vehicles {e(', '.join(a.vehicles))}; speeds "
         f"{a.speeds.min() / vu:.0f} to {a.speeds.max() / vu:.0f} {V} ({a.speeds.size}). "
         f"Units: {u.system}.</p>"),
        "<h2>Conclusion</h2><div class='conclusion'><ul>"
        + "".join(f"<li>{e(line)}</li>" for line in a.conclusion(u.system)) + "</ul></div>",
    ]
    if a.warnings:
        parts.append("<div class='warn'><b>Warnings</b><ul>"
                     + "".join(f"<li>{e(m)}</li>" for m in a.warnings) + "</ul></div>")
    parts.append(_vehicles_html(a, u))
    for i, t in enumerate(a.tracks):
        parts.append(_track_html(a, t, pngs, "" if len(a.tracks) == 1 else f"_{i + 1}", u))
    parts.append("<h2>Dynamic amplification per vehicle and speed</h2>")
    parts.append(
        f"<p>DAF = largest midspan deflection / static deflection under the vehicle's weight "
        f"(static reference '{e(a.static)}'; 'model' = the same model loaded quasi-statically, "
        f"so a crawl gives 1; 'beam' = W L³/48 EI, the notes' convention); IM = DAF − 1, "
        f"compared with AASHTO LRFD's {100 * AASHTO_IM:.0f} %. Window: "
        f"{'the whole crossing' if a.window is None else e(str(a.window))}.</p>")
    parts.append(_img(pngs["daf_speed.png"], "DAF against speed"))
    c = a.crossings
    pivot = c.pivot_table(index="speed", columns=["track", "vehicle"], values="daf", sort=False)
    header = [f"speed ({V})"] + [v if len(a.tracks) == 1 else f"{t}: {v}"
                                 for t, v in pivot.columns]
    rows = [[f"{s / vu:.1f}"] + [f"{d:.3f}" + (" *" if d > a.target else "") for d in r]
            for s, r in zip(pivot.index, pivot.to_numpy())]
    parts.append(f"<p>Speed map of the DAF (* above {a.target:.2f}):</p>"
                 + _table(header, rows, left=0))
    rows = [[e(r.vehicle) if len(a.tracks) == 1 else e(f"{r.track}: {r.vehicle}"),
             f"{r.speed / vu:.1f}", f"{r.daf_model:.3f}", f"{r.daf_beam:.3f}",
             f"{100 * r.im:.1f}", _verdict(not r.im_exceeds_aashto, "no", "yes"),
             f"{r.max_displacement / eu:.4g}", f"{r.max_contact_force / fu:,.0f}",
             f"{r.min_contact_force / fu:,.0f}",
             _verdict(not r.lift_off, "no", "yes")] for r in c.itertuples()]
    parts.append(_table(["vehicle", f"speed ({V})", "DAF model", "DAF beam", "IM (%)",
                         "IM > 33 %", f"max deflection ({E})", f"max contact force ({F})",
                         f"min contact force ({F})", "lift-off"], rows))
    parts.append(f"<p><b>Worst case:</b> DAF {w['daf']:.3f} (IM {100 * w['im']:.1f} %), "
                 f"{e(w['vehicle'])} at {w['speed'] / vu:.1f} {V} on {e(w['track'])}: "
                 + _verdict(not a.exceeds_aashto, f"within AASHTO's {100 * AASHTO_IM:.0f} %",
                            f"exceeds AASHTO's {100 * AASHTO_IM:.0f} %") + ".</p>")
    if any(t.remedies for t in a.tracks):
        parts.append(_remedies_html(a, pngs, u))
    parts.append(f"<h2>Files</h2><p>summary.json (every number, SI units), crossings.csv, "
                 f"remedy_crossings.csv, remedies.csv ({u.system} units, named in each column) "
                 "and the figures as PNG.</p>")
    parts.append("</body></html>")
    return "\n".join(parts)


def write_assessment_report(assessment, out, *, dpi: int = 110, units: str = "US") -> dict:
    """Write the ``vbictl assess`` report folder.

    Files: ``report.html`` (self-contained, figures embedded as base64 PNG),
    ``summary.json`` (:meth:`Assessment.to_dict`, SI units), ``crossings.csv``,
    ``remedy_crossings.csv``, ``remedies.csv`` (in ``units``, each column naming
    its unit, e.g. ``speed [mph]``) and the figures of :func:`assessment_figures`
    as PNG.

    Parameters
    ----------
    assessment : vbictl.Assessment
    out : str or path-like
        Folder (created if missing; files in it are overwritten).
    dpi : int
        Resolution of the figures.
    units : {"US", "SI"}
        Units of the report, its figures and the CSV files.

    Returns
    -------
    dict
        File name -> path written.

    Examples
    --------
    >>> import tempfile, vbictl as vb
    >>> from vbictl.units import ft, inch, mph
    >>> road = vb.iso8608_profile(260 * ft, 1 * inch, road_class="A", seed=1)
    >>> a = vb.assess(road, vb.examples.notes_bridge_140ft(), vb.examples.notes_test_truck(),
    ...               [50 * mph], remedies=False)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     paths = write_assessment_report(a, d)
    ...     sorted(p.name for p in paths.values())[:3]
    ['crossings.csv', 'daf_speed.png', 'profile.png']
    """
    import io

    u = _Units.of(units)
    out = Path(out)
    # Everything is made in memory first: a failure leaves the folder as it was.
    pngs = {}
    for name, fig in assessment_figures(assessment, units=units).items():
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        plt.close(fig)
        pngs[name] = buf.getvalue()
    files = {name: png for name, png in pngs.items()}
    files.update({
        "summary.json": json.dumps(assessment.to_dict(units=units), indent=1, allow_nan=False),
        "crossings.csv": _crossing_table(assessment.crossings, u).to_csv(index=False),
        "remedy_crossings.csv": _crossing_table(assessment.remedy_crossings, u).to_csv(
            index=False),
        "remedies.csv": _remedy_csv(assessment.remedy_table(), u).to_csv(index=False),
        "report.html": _html(assessment, pngs, u),
    })
    return _replace_report(out, files)


#: The files a report folder may hold; a new report removes the ones it does not write, so
#: that a folder always holds one run (a one-track report after a two-track one, say).
_REPORT_PATTERNS = ("report.html", "summary.json", "crossings.csv", "remedy_crossings.csv",
                    "remedies.csv", "profile*.png", "psd*.png", "ground*.png", "daf_speed.png",
                    "remedies.png")


def _replace_report(out: Path, files: dict) -> dict:
    """Write ``files`` (name -> text or bytes) into ``out`` as one run: each file under a
    temporary name, then renamed into place, and vbictl's files of an earlier run removed."""
    import os
    import tempfile

    out.mkdir(parents=True, exist_ok=True)
    staged = {}
    try:
        for name, content in files.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=out)
            with os.fdopen(fd, "wb") as fh:
                fh.write(content if isinstance(content, bytes) else content.encode("utf-8"))
            staged[name] = Path(tmp)
    except BaseException:
        for tmp in staged.values():
            tmp.unlink(missing_ok=True)
        raise
    for pattern in _REPORT_PATTERNS:
        for old in out.glob(pattern):
            if old.name not in files:
                old.unlink()
    paths = {}
    for name, tmp in staged.items():
        os.replace(tmp, out / name)
        paths[name] = out / name
    return paths
