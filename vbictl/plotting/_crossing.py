"""Figures of crossing responses."""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np

from ..units import parse_quantity
from ._common import UnitAxis, axes_array, speed_unit_for


def crossing_plot(response, *, x_unit: str | float = "m", x_label: str | None = None,
                  deflection_unit: str | float = "m", deflection_label: str | None = None,
                  force_unit: str | float = "N", force_label: str | None = None,
                  acceleration_unit: str | float = "m/s^2",
                  acceleration_label: str | None = None, speed_unit: str | None = None,
                  ax=None, label=None, title: str | None = None,
                  **line_kwargs) -> ct.ControlPlot:
    """Bridge deflection, tyre contact force and vehicle acceleration against position.

    Parameters
    ----------
    response : CrossingResponse
    x_unit, deflection_unit, force_unit, acceleration_unit : str or float
        Display units by name, read with :func:`vbictl.units.parse_quantity`: stations
        and deflections in a length (``"m"``, ``"mm"``, ``"ft"``, ``"in"``), forces in
        ``"N"``, ``"kN"``, ``"lbf"``, ``"kip"``, accelerations in a length per second
        squared (``"m/s^2"``, ``"in/s^2"``, ``"ft/s^2"``) or ``"g"``; the axis labels
        say them. A number is the unit's SI value (``vbictl.units.ft``): it needs its
        label below (else ``ValueError``: the label would still say the SI unit),
        unless it is 1 (SI) or the axes it is drawn into (``ax``) already show it.
    x_label, deflection_label, force_label, acceleration_label : str, optional
        Axis labels; default the quantity and its unit, e.g. ``"deflection (in)"``.
    speed_unit : str, optional
        Unit of the speed in the default title: by default the one that goes with
        ``x_unit``, ``"mph"`` for ft, in and mi, ``"km/h"`` for km, ``"m/s"`` otherwise.
    ax : Axes, sequence or array of 3 Axes, optional
        Draw into existing axes, e.g. a previous plot's ``cplt.axes`` (to overlay
        crossings). Their units must be the ones asked here (``ValueError`` if not);
        their labels are kept unless labels are given.
    label : str, optional
        Legend label for these lines.
    title : str, optional
        Figure title (default: the crossing and its speed).
    **line_kwargs
        Passed to ``Axes.plot`` (e.g. ``linestyle="--"``).

    Returns
    -------
    control.ControlPlot
        ``axes`` and ``lines`` of shape ``(3, 1)``: deflection, contact force,
        acceleration.

    Raises
    ------
    TypeError
        For a keyword of ``control.time_response_plot`` (``plot_inputs``,
        ``overlay_signals``...): that is another figure, every signal against time,
        drawn by ``response.plot(...)`` or ``control.time_response_plot(response, ...)``.
    ValueError
        For an unknown unit, a bare factor without its label, or ``ax`` in other units
        or of another count.

    Examples
    --------
    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    >>> resp = vb.crossing_response(b, vb.SprungMass.from_frequency(5e3, 3.0, 0.1), speed=20.0)
    >>> cplt = crossing_plot(resp, x_unit="ft", deflection_unit="in", force_unit="kip")
    >>> cplt.axes.shape, cplt.axes[0, 0].get_ylabel(), cplt.axes[2, 0].get_xlabel()
    ((3, 1), 'deflection (in)', 'front-axle station (ft)')
    >>> cplt.figure.get_suptitle()
    'Crossing of SimplySupportedBeam by SprungMass, 44.7 mph (span shaded)'
    >>> again = crossing_plot(resp, x_unit="ft", deflection_unit="in", force_unit="kip",
    ...                       ax=cplt.axes, linestyle="--")    # overlaid
    >>> len(again.lines[0, 0]), len(cplt.axes[0, 0].lines)
    (1, 2)
    """
    from ..simulate import CrossingResponse  # which keywords are python-control's plot's

    theirs = sorted(line_kwargs.keys() & CrossingResponse._TIME_RESPONSE_PLOT_KEYWORDS)
    if theirs:
        # else matplotlib refuses them as line properties, not saying why
        raise TypeError(
            f"crossing_plot() got control.time_response_plot keyword(s) {theirs}; for "
            f"python-control's plot of every signal against time call "
            f"response.plot({theirs[0]}=...) or "
            f"control.time_response_plot(response, {theirs[0]}=...)")
    units = [
        UnitAxis("station", x_unit, x_label, param="x_unit", label_param="x_label",
                 word="front-axle station", dimension="length", si="m"),
        UnitAxis("deflection", deflection_unit, deflection_label, param="deflection_unit",
                 label_param="deflection_label", word="deflection", dimension="length",
                 si="m"),
        UnitAxis("force", force_unit, force_label, param="force_unit",
                 label_param="force_label", word="contact force", dimension="force", si="N"),
        UnitAxis("acceleration", acceleration_unit, acceleration_label,
                 param="acceleration_unit", label_param="acceleration_label",
                 word="vehicle acceleration", dimension="acceleration", si="m/s²")]
    if speed_unit is None:
        speed_unit = speed_unit_for(x_unit)
    su = parse_quantity("1" + speed_unit, name="speed_unit", dimension="speed")
    if ax is None:
        fig, axes = plt.subplots(3, 1, sharex=True, squeeze=False, figsize=(8, 7),
                                 layout="constrained")
        axes = axes[:, 0]
    else:
        axes = axes_array(ax, 3)
        fig = axes[0].figure
    drawn = [] if ax is None else list(axes)
    xlabel = units[0].check(drawn)
    ylabels = [u.check(drawn[k:k + 1]) for k, u in enumerate(units[1:])]
    x = response.position / units[0].factor
    ys = [np.atleast_2d(response.displacement.T).T, np.atleast_2d(response.contact_force.T).T,
          np.atleast_2d(response.vehicle_acceleration.T).T]
    lines = np.empty((3, 1), dtype=object)
    for k, (a, y, u, ylabel) in enumerate(zip(axes, ys, units[1:], ylabels)):
        lines[k, 0] = a.plot(x, y / u.factor, label=label if k == 0 else None, **line_kwargs)
        if ylabel is not None:
            a.set_ylabel(ylabel)
        u.remember([a])
    units[0].remember(axes)
    if xlabel is not None:
        axes[2].set_xlabel(xlabel)
    start = response.bridge_start / units[0].factor
    end = (response.bridge_start + response.bridge.length) / units[0].factor
    if ax is None:
        for a in axes:
            a.axvspan(start, end, color="0.92", zorder=0)
            a.grid(True, alpha=0.3)
    legend = axes[0].legend() if label is not None else None
    cplt = ct.ControlPlot(lines, axes.reshape(3, 1), fig, legend=legend)
    # frame="figure": the axes-centred title re-lays out a constrained figure
    cplt.set_plot_title(title if title is not None else
                        f"{response.title}, {response.speed / su:.3g} {speed_unit} "
                        "(span shaded)", frame="figure")
    return cplt
