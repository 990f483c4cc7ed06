"""Figures of bridge-aware grinding (:func:`vbictl.grind_for_bridge`)."""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np

from ._profiles import _unit, ground_panels

__all__ = ["bridge_grind_plot"]


def bridge_grind_plot(result, *, distance_unit: str = "ft", elevation_unit: str = "in",
                      speed_unit: str = "mph", bridge_start: float | None = None,
                      bridge_length: float | None = None, title: str | None = None
                      ) -> ct.ControlPlot:
    """Ground surface over the original, the depth of cut, and each vehicle's DAF.

    Parameters
    ----------
    result : BridgeGrindResult
    distance_unit, elevation_unit, speed_unit : str
        Axis units.
    bridge_start, bridge_length : float, optional
        Shade the span (m, stations of the profile); default the result's own.
    title : str, optional
        Default: the target, volume and deepest cut.

    Returns
    -------
    control.ControlPlot
        Three axes: elevation, cut, DAF against speed (original dashed, ground solid,
        the target dotted).

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> from vbictl.units import ft, inch
    >>> x = np.arange(0, 180 * ft, 2 * inch)
    >>> road = vb.Profile(0.1 * inch * np.sin(2 * np.pi * x / (20 * ft)) * (x > 20 * ft),
    ...                   dx=2 * inch)
    >>> res = vb.grind_for_bridge(road, vb.examples.notes_bridge_140ft(),
    ...                           vb.examples.notes_test_truck(), [720 * inch],
    ...                           bridge_start=20 * ft)
    >>> bridge_grind_plot(res).axes.shape
    (3, 1)
    """
    su = _unit(speed_unit, "speed_unit")
    du = _unit(distance_unit, "distance_unit")
    eu = _unit(elevation_unit, "elevation_unit")
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.6),
                             gridspec_kw={"height_ratios": [2.2, 1.2, 1.8]})
    axes[0].sharex(axes[1])
    top, bottom, legend = ground_panels(axes, result.original, result.profile, result.depth,
                                        distance_unit, elevation_unit,
                                        label=f"ground (DAF <= {result.target:.2f})")
    bridge_start = result.bridge_start if bridge_start is None else bridge_start
    bridge_length = result.bridge_length if bridge_length is None else bridge_length
    if bridge_length > 0:
        for a in axes[:2]:
            a.axvspan(bridge_start / du, (bridge_start + bridge_length) / du, color="0.92",
                      zorder=0)
    daf = []
    for k, (name, sub) in enumerate(result.cases.groupby("vehicle", sort=False)):
        v = sub["speed"].to_numpy() / su
        daf += axes[2].plot(v, sub["daf_original"], "o--", color=f"C{k}", lw=0.9, ms=4,
                            label=f"{name}, original")
        daf += axes[2].plot(v, sub["daf"], "s-", color=f"C{k}", lw=1.2, ms=4,
                            label=f"{name}, ground")
    axes[2].axhline(result.target, color="C3", ls=":", lw=1.2, label=f"target {result.target:.2f}")
    axes[2].set_xlabel(f"speed ({speed_unit})")
    axes[2].set_ylabel(f"DAF (static: {result.static})")
    axes[2].grid(True, alpha=0.3)
    axes[2].legend(fontsize=7, ncol=2)
    verdict = "meets" if result.feasible else f"best achievable {result.best_achievable:.3f}"
    fig.suptitle(title if title is not None else
                 f"bridge-aware grinding ({verdict}): worst DAF "
                 f"{result.cases['daf_original'].max():.2f} -> {result.worst_daf:.2f}, max cut "
                 f"{result.max_depth / eu:.3g} {elevation_unit} ({result.passes} pass(es))",
                 fontsize=10)
    fig.tight_layout()
    lines = np.empty((3, 1), dtype=object)
    lines[0, 0], lines[1, 0], lines[2, 0] = top, bottom, daf
    return ct.ControlPlot(lines, np.array(axes).reshape(3, 1), fig, legend=legend)
