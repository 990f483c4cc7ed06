"""Figures of crossing responses."""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np


def _axes_column(ax, rows: int, name: str = "ax") -> np.ndarray:
    """``ax`` (a sequence, or a ControlPlot's ``axes``) as a flat array of ``rows`` Axes."""
    axes = np.asarray(ax, dtype=object).ravel()
    if axes.size != rows:
        raise ValueError(f"{name} must hold {rows} matplotlib Axes (e.g. a previous plot's "
                         f"cplt.axes), got {axes.size}")
    return axes


def crossing_plot(response, *, x_unit: float = 1.0, x_label: str = "front-axle station (m)",
                  deflection_unit: float = 1.0, deflection_label: str = "deflection (m)",
                  force_unit: float = 1.0, force_label: str = "contact force (N)",
                  acceleration_unit: float = 1.0,
                  acceleration_label: str = "vehicle acceleration (m/s²)", ax=None, label=None,
                  title: str | None = None, **line_kwargs) -> ct.ControlPlot:
    """Bridge deflection, tyre contact force and vehicle acceleration against position.

    Parameters
    ----------
    response : CrossingResponse
    x_unit, deflection_unit, force_unit, acceleration_unit : float
        Divide the SI values by these (e.g. ``vbictl.units.ft``) for display.
    x_label, deflection_label, force_label, acceleration_label : str
        Axis labels (say the units chosen above).
    ax : sequence or array of 3 Axes, optional
        Draw into existing axes, e.g. a previous plot's ``cplt.axes`` (to overlay
        crossings).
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

    Examples
    --------
    >>> import vbictl as vb
    >>> from vbictl.units import ft, inch
    >>> b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    >>> resp = vb.crossing_response(b, vb.SprungMass.from_frequency(5e3, 3.0, 0.1), speed=20.0)
    >>> cplt = crossing_plot(resp, x_unit=ft, x_label="station (ft)", deflection_unit=inch,
    ...                      deflection_label="deflection (in)")
    >>> cplt.axes.shape
    (3, 1)
    >>> again = crossing_plot(resp, ax=cplt.axes, linestyle="--")    # overlaid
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
    if ax is None:
        fig, axes = plt.subplots(3, 1, sharex=True, squeeze=False, figsize=(8, 7),
                                 layout="constrained")
        axes = axes[:, 0]
    else:
        axes = _axes_column(ax, 3)
        fig = axes[0].figure
    x = response.position / x_unit
    rows = [(np.atleast_2d(response.displacement.T).T / deflection_unit, deflection_label),
            (np.atleast_2d(response.contact_force.T).T / force_unit, force_label),
            (np.atleast_2d(response.vehicle_acceleration.T).T / acceleration_unit,
             acceleration_label)]
    lines = np.empty((3, 1), dtype=object)
    for k, (a, (y, ylabel)) in enumerate(zip(axes, rows)):
        lines[k, 0] = a.plot(x, y, label=label if k == 0 else None, **line_kwargs)
        a.set_ylabel(ylabel)
    axes[2].set_xlabel(x_label)
    start = response.bridge_start / x_unit
    end = (response.bridge_start + response.bridge.length) / x_unit
    if ax is None:
        for a in axes:
            a.axvspan(start, end, color="0.92", zorder=0)
            a.grid(True, alpha=0.3)
    legend = axes[0].legend() if label is not None else None
    cplt = ct.ControlPlot(lines, axes.reshape(3, 1), fig, legend=legend)
    # frame="figure": the axes-centred title re-lays out a constrained figure
    cplt.set_plot_title(title if title is not None else
                        f"{response.title}, {response.speed:.3g} m/s (span shaded)",
                        frame="figure")
    return cplt
