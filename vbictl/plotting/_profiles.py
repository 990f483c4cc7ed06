"""Figures of profile results: the profile, its IRI, spectra (with ISO 8608 classes),
straightedge checks, grinding.

Every function returns a :class:`control.ControlPlot`, like python-control's own
``*_plot`` functions. Units of the axes are given by name (``"m"``, ``"ft"``,
``"mm"``, ``"in"``), read with :func:`vbictl.units.parse_quantity`.
"""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np

from ..units import parse_quantity
from ._common import axes_array

__all__ = ["grind_plot", "ground_panels", "iri_plot", "profile_plot", "spectrum_plot",
           "straightedge_plot"]


def _unit(name: str, what: str) -> float:
    return parse_quantity("1" + name, name=what)


def _panel(lines) -> np.ndarray:
    """``lines`` as the (1, 1) array of one list that ``ControlPlot.lines`` holds."""
    out = np.empty((1, 1), dtype=object)
    out[0, 0] = list(lines)
    return out


def _axes(ax, rows=1):
    """(figure, flat array of ``rows`` Axes): new ones, or ``ax`` -- one Axes, a list or a
    previous plot's ``cplt.axes`` -- checked to hold ``rows``."""
    if ax is not None:
        axes = axes_array(ax, rows)
        return axes[0].figure, axes
    fig, axes = plt.subplots(rows, 1, sharex=True, squeeze=False,
                             figsize=(7, 3 + 1.6 * rows))
    return fig, axes[:, 0]


def profile_plot(profile, *, distance_unit: str = "m", elevation_unit: str = "mm", ax=None,
                 label: str | None = None, title: str | None = None,
                 **line_kwargs) -> ct.ControlPlot:
    """Elevation against distance, linear between the samples (as vbictl reads a profile).

    Parameters
    ----------
    profile : Profile
    distance_unit, elevation_unit : str
        Axis units (``"ft"``, ``"in"``...).
    ax : matplotlib.axes.Axes, or a list or array of 1, optional
        Axes to draw in (to overlay profiles), e.g. a previous plot's ``cplt.axes``.
    label : str, optional
        Legend label (default the profile's name).
    title : str, optional
        Figure title (default the profile's name, length and spacing).
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot`.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> p = vb.Profile(0.002 * np.sin(np.arange(400) / 20.0), dx=0.05, name="sine")
    >>> cplt = p.plot(distance_unit="ft", elevation_unit="in")
    >>> cplt.axes.shape, cplt.axes[0, 0].get_ylabel()
    ((1, 1), 'elevation (in)')
    """
    du = _unit(distance_unit, "distance_unit")
    eu = _unit(elevation_unit, "elevation_unit")
    fig, axes = _axes(ax)
    a = axes[0]
    text = label if label is not None else profile.name
    lines = a.plot(profile.distance / du, profile.elevation / eu, lw=0.8, label=text,
                   **line_kwargs)
    a.set_xlabel(f"distance ({distance_unit})")
    a.set_ylabel(f"elevation ({elevation_unit})")
    a.grid(True, alpha=0.3)
    legend = a.legend(loc="upper right", fontsize=8) if text is not None else None
    fig.suptitle(title if title is not None else
                 f"{profile.name or 'profile'}: {profile.length / du:g} {distance_unit}, "
                 f"dx = {profile.dx / du:.3g} {distance_unit}")
    return ct.ControlPlot(_panel(lines), np.array([[a]]), fig, legend=legend)


def iri_plot(result, *, distance_unit: str = "m", ax=None, title: str | None = None,
             **line_kwargs) -> ct.ControlPlot:
    """The IRI of each segment along the road, and the index over the counted range.

    Parameters
    ----------
    result : IRIResult
        From :func:`vbictl.iri` (or :func:`vbictl.mri`, whose tracks are drawn too).
    distance_unit : str
        Unit of the stations (``"ft"``, ``"mi"``...); the IRI stays in ``result.unit``.
    ax : matplotlib.axes.Axes, or a list or array of 1, optional
        Axes to draw in, e.g. a previous plot's ``cplt.axes``.
    title : str, optional
        Figure title (default the index and its value).
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.step` of the segments.

    Returns
    -------
    control.ControlPlot
        The segments' steps, the tracks' (MRI) and the overall value's line.

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> p = vb.Profile(0.001 * np.sin(np.arange(6000) / 40.0), dx=0.05)
    >>> cplt = vb.iri(p, segment_length=100.0).plot()
    >>> len(cplt.lines[0, 0])         # three segments (one line), the overall IRI
    2
    """
    du = _unit(distance_unit, "distance_unit")
    fig, axes = _axes(ax)
    a = axes[0]
    seg = result.segments
    edges = np.append(seg["start"].to_numpy(), seg["end"].to_numpy()[-1]) / du

    def steps(column):  # one level per segment, from its start to its end
        values = seg[column].to_numpy()
        return edges, np.append(values, values[-1])

    lines = a.step(*steps("iri"), where="post", label="segments", **line_kwargs)
    for track in ("left", "right"):
        if track in seg.columns:
            lines += a.step(*steps(track), where="post", lw=0.8, ls="--", label=track)
    start = (result.counted_from if result.counted_from is not None else result.start) / du
    lines += a.plot([start, result.end / du], [result.value] * 2, "k:", lw=1,
                    label=f"over the range: {result.value:.3g} {result.unit}")
    a.set_xlabel(f"distance ({distance_unit})")
    a.set_ylabel(f"{result.name if result.name in ('MRI', 'HRI') else 'IRI'} ({result.unit})")
    a.set_ylim(bottom=0)
    legend = a.legend(loc="lower right", fontsize=8)
    a.grid(True, alpha=0.3)
    fig.suptitle(title if title is not None else
                 f"{result.name or 'profile'}: {result.value:.3g} {result.unit}")
    return ct.ControlPlot(_panel(lines), np.array([[a]]), fig, legend=legend)


def spectrum_plot(spectrum, *, fit=None, classes: bool = True, ax=None,
                  title: str | None = None) -> ct.ControlPlot:
    """Log-log PSD of a profile with the ISO 8608 class limits (w = 2) behind it.

    Parameters
    ----------
    spectrum : ProfileSpectrum
        From :func:`vbictl.profile_psd` (or band-averaged).
    fit : ISO8608Fit, optional
        Draw the fitted line over its band.
    classes : bool
        Draw the class limits ``Gd(n0) (n/n0)^-2`` and class letters (elevation only).
    ax : matplotlib.axes.Axes, or a list or array of 1, optional
        Axes to draw in, e.g. a previous plot's ``cplt.axes``.
    title : str, optional
        Figure title (default the profile's name).

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import vbictl as vb
    >>> p = vb.iso8608_profile(1000.0, 0.1, road_class="C", seed=1)
    >>> cplt = vb.fit_iso8608(p).plot()
    >>> len(cplt.lines[0, 0])        # the PSD and the fitted line
    2
    """
    from ..profiles.iso8608 import ISO8608_N0, iso8608_classes

    fig, axes = _axes(ax)
    a = axes[0]
    keep = spectrum.n > 0
    n = spectrum.n[keep]
    lines = list(a.loglog(n, spectrum.psd[keep], label=spectrum.name or "PSD"))
    if classes and spectrum.quantity == "elevation" and n.size:
        limits = iso8608_classes()
        for label, row in limits.iterrows():
            if np.isfinite(row["upper"]):
                a.loglog(n, row["upper"] * (n / ISO8608_N0) ** -2.0, color="0.75", lw=0.8,
                         zorder=0)
            a.text(ISO8608_N0, row["mean"], label, color="0.45", ha="center", va="center",
                   fontsize=8)
    if fit is not None:
        nf = np.geomspace(*fit.band, 50)
        lines += a.loglog(nf, fit.psd(nf), "k--",
                          label=f"fit Gd(n0)={fit.gd0:.3g} m$^3$, w={fit.waviness:.2f}")
    a.set_xlabel("spatial frequency n (cycles/m)")
    a.set_ylabel(f"{spectrum.quantity} PSD ({spectrum.unit})")
    lo, hi = spectrum.psd[keep][spectrum.psd[keep] > 0].min(), spectrum.psd[keep].max()
    a.set_ylim(lo / 3, hi * 3)
    legend = a.legend(loc="lower left", fontsize=8)
    a.grid(True, which="both", alpha=0.3)
    fig.suptitle(title if title is not None else (spectrum.name or "profile spectrum"))
    return ct.ControlPlot(_panel(lines), np.array([[a]]), fig, legend=legend)


def straightedge_plot(result, *, ax=None, distance_unit: str = "m",
                      deviation_unit: str = "mm", title: str | None = None) -> ct.ControlPlot:
    """Straightedge deviation along the road, the tolerance band and the violations.

    Each violation is shaded from its first to its last station, widened by half the
    sample spacing each side (the stretch those stations stand for), so that a violation
    of one station shows too.

    Parameters
    ----------
    result : StraightedgeCheck
        From :func:`vbictl.check_straightedge`.
    ax : matplotlib.axes.Axes, or a list or array of 1, optional
        Axes to draw in, e.g. a previous plot's ``cplt.axes``.
    distance_unit, deviation_unit : str
        Axis units (e.g. ``"ft"``, ``"in"``).
    title : str, optional
        Figure title.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> z = np.zeros(300); z[150] = 0.01
    >>> res = vb.check_straightedge(vb.Profile(z, dx=0.05), 3.0, 0.003)
    >>> cplt = res.plot()
    >>> len(cplt.lines[0, 0])        # the deviation and the two tolerance lines
    3
    """
    du = _unit(distance_unit, "distance_unit")
    eu = _unit(deviation_unit, "deviation_unit")
    fig, axes = _axes(ax)
    a = axes[0]
    x = result.profile.distance / du
    lines = list(a.plot(x, result.deviation / eu, lw=1, label=f"{result.kind} deviation"))
    for sign in (1, -1):
        lines += a.plot(x[[0, -1]], [sign * result.tolerance / eu] * 2, "r--", lw=0.8,
                        label="tolerance" if sign > 0 else None)
    half = result.profile.dx / 2  # each station stands for dx: a one-station run shows
    for row in result.violations.itertuples():
        a.axvspan((row.start - half) / du, (row.end + half) / du, color="r", alpha=0.2, lw=0)
    a.set_xlabel(f"distance ({distance_unit})")
    a.set_ylabel(f"deviation ({deviation_unit}), + = below the edge")
    legend = a.legend(loc="upper right", fontsize=8)
    a.grid(True, alpha=0.3)
    verdict = "pass" if result.passed else f"{len(result.violations)} violation(s)"
    fig.suptitle(title if title is not None else
                 f"{result.profile.name or 'profile'}: {result.length / du:g} {distance_unit} "
                 f"straightedge, {verdict}")
    return ct.ControlPlot(_panel(lines), np.array([[a]]), fig, legend=legend)


def grind_plot(result, *, ax=None, distance_unit: str = "m", elevation_unit: str = "mm",
               title: str | None = None) -> ct.ControlPlot:
    """Profile before and after grinding (top) and the removal depth (bottom).

    Parameters
    ----------
    result : GrindResult
        From :func:`vbictl.grind`.
    ax : list or array of two matplotlib.axes.Axes, optional
        Axes to draw in, e.g. a previous plot's ``cplt.axes``.
    distance_unit, elevation_unit : str
        Axis units.
    title : str, optional
        Figure title (default the summary numbers).

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> z = np.zeros(300); z[150] = 0.01
    >>> g = vb.grind(vb.Profile(z, dx=0.05), 3.0, 0.003, method="optimal")
    >>> cplt = g.plot()
    >>> cplt.axes.shape
    (2, 1)
    """
    eu = _unit(elevation_unit, "elevation_unit")
    fig, axes = _axes(ax, rows=2)
    top, bottom, legend = ground_panels(axes, result.original, result.profile, result.depth,
                                        distance_unit, elevation_unit)
    fig.suptitle(title if title is not None else
                 f"grinding ({result.method}, {result.kind}): {result.volume * 1e4:.4g} cm$^2$ "
                 f"per unit width, max depth {result.max_depth / eu:.3g} {elevation_unit}")
    lines = np.empty((2, 1), dtype=object)
    lines[0, 0], lines[1, 0] = top, bottom
    return ct.ControlPlot(lines, np.array(axes).reshape(2, 1), fig, legend=legend)


def ground_panels(axes, original, ground, depth, distance_unit="m", elevation_unit="mm",
                  label="ground"):
    """Draw a ground surface over the original (``axes[0]``) and the depth (``axes[1]``).

    The building block of every grinding figure; returns ``(top lines, bottom lines,
    legend)``.
    """
    du = _unit(distance_unit, "distance_unit")
    eu = _unit(elevation_unit, "elevation_unit")
    x = original.distance / du
    top = list(axes[0].plot(x, original.elevation / eu, lw=0.8, color="0.55", label="original"))
    top += axes[0].plot(x, ground.elevation / eu, lw=0.9, color="C0", label=label)
    bottom = list(axes[1].plot(x, -depth / eu, color="C3", lw=0.9))
    axes[1].fill_between(x, -depth / eu, 0, color="C3", alpha=0.3)
    axes[0].set_ylabel(f"elevation ({elevation_unit})")
    axes[1].set_ylabel(f"cut ({elevation_unit})")
    axes[1].set_xlabel(f"distance ({distance_unit})")
    legend = axes[0].legend(loc="upper right", fontsize=8, ncol=2)
    for a in axes[:2]:
        a.grid(True, alpha=0.3)
    return top, bottom, legend
