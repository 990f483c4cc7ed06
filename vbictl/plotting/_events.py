"""Figures of the decoupled method, of event sequences and of moving loads on the bridge
alone (study notes, "Simplification of contact force": the contact forces of the two
models, and the bridge response to each).

Units are given by name (``"s"``, ``"ms"``; ``"m"``, ``"mm"``, ``"in"``; ``"N"``, ``"kN"``,
``"lbf"``, ``"kip"``) and the axis labels say them, as in :func:`~vbictl.plotting.crossing_plot`.
"""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np

from .. import _validation as check
from ..units import parse_quantity
from ._common import UnitAxis, axes_array, speed_unit_for

__all__ = ["decoupled_plot", "moving_load_plot", "sequence_plot"]



def _one_axes(a, fig, lines, drawn, title) -> ct.ControlPlot:
    """The ControlPlot of a figure of one axes: a grid where the axes are new, the legend,
    ``lines`` as ``lines[0, 0]``, and the figure's title."""
    if not drawn:
        a.grid(True, alpha=0.3)
    legend = a.legend()
    out = np.empty((1, 1), dtype=object)
    out[0, 0] = lines
    cplt = ct.ControlPlot(out, np.array([[a]], dtype=object), fig, legend=legend)
    cplt.set_plot_title(title, frame="figure")
    return cplt

def _time_axis(time_unit, time_label):
    return UnitAxis("time", time_unit, time_label, param="time_unit", label_param="time_label",
                    word="time", dimension="time", si="s")


def _deflection_axis(deflection_unit, deflection_label):
    return UnitAxis("deflection", deflection_unit, deflection_label, param="deflection_unit",
                    label_param="deflection_label", word="deflection", dimension="length",
                    si="m")


def _tagged(label, text):
    """A line's legend text, prefixed by the call's ``label``."""
    return text if label is None else f"{label}: {text}"


def _new_or_given(ax, rows, figsize, sharex=True):
    """(figure, flat array of ``rows`` Axes, the Axes given): new axes, or ``ax`` checked."""
    if ax is None:
        fig, axes = plt.subplots(rows, 1, sharex=sharex, squeeze=False, figsize=figsize,
                                 layout="constrained")
        return fig, axes[:, 0], []
    axes = axes_array(ax, rows)
    return axes[0].figure, axes, list(axes)


def _set(a, what, text):
    if text is not None:
        (a.set_xlabel if what == "x" else a.set_ylabel)(text)


def _point_column(w, point: int):
    w = np.asarray(w)
    return w[:, point] if w.ndim == 2 else w


def _check_point(point, n_out) -> int:
    if isinstance(point, bool) or not isinstance(point, (int, np.integer)):
        raise TypeError(f"point must be an int (an output point's index), got {point!r}")
    if not -n_out <= point < n_out:
        raise ValueError(f"point must be in [0, {n_out}) (the output points), got {point}")
    return int(point)


def decoupled_plot(result, *, point: int = 0, time_unit: str | float = "s",
                   time_label: str | None = None, deflection_unit: str | float = "m",
                   deflection_label: str | None = None, force_unit: str | float = "N",
                   force_label: str | None = None, ax=None, label: str | None = None,
                   title: str | None = None, **line_kwargs) -> ct.ControlPlot:
    """The notes' two figures: contact force with and without the bridge, and the bridge's
    deflection under each beside the coupled model.

    Parameters
    ----------
    result : DecoupledResponse
        From :func:`vbictl.decoupled_response`.
    point : int
        Output point of the deflection panel.
    time_unit, deflection_unit, force_unit : str or float
        Display units by name (``"s"``, ``"ms"``; ``"m"``, ``"mm"``, ``"in"``; ``"N"``,
        ``"kN"``, ``"lbf"``, ``"kip"``); the labels say them. A number is the unit's SI
        value and needs its label (see :func:`~vbictl.plotting.crossing_plot`).
    time_label, deflection_label, force_label : str, optional
        Axis labels; default the quantity and its unit.
    ax : Axes, sequence or array of 2 Axes, optional
        Draw into existing axes (e.g. a previous plot's ``cplt.axes``), which must show
        the same units.
    label : str, optional
        Prefix of the legend entries (``"<label>: vehicle only"``...), to tell overlaid
        results apart.
    title : str, optional
        Figure title.
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot` of every line (over the figure's own
        styles).

    Returns
    -------
    control.ControlPlot
        ``axes`` and ``lines`` of shape ``(2, 1)``: contact forces, deflections.

    Examples
    --------
    The bridge under the vehicle-only force, the coupled force and the coupled model:

    >>> import vbictl as vb
    >>> res = vb.decoupled_response(vb.SimplySupportedBeam.from_frequency(30.0, 3.0, mass=9e4),
    ...                             vb.SprungMass.from_frequency(6e3, 3.0, 0.1), speed=20.0)
    >>> cplt = decoupled_plot(res, deflection_unit="mm", force_unit="kN")
    >>> [len(lines) for lines in cplt.lines[:, 0]], cplt.axes[1, 0].get_ylabel()
    ([2, 3], 'deflection (mm)')
    """
    tu, du = _time_axis(time_unit, time_label), _deflection_axis(deflection_unit,
                                                                 deflection_label)
    fu = UnitAxis("force", force_unit, force_label, param="force_unit",
                  label_param="force_label", word="contact force", dimension="force", si="N")
    point = _check_point(point, np.size(result.coupled.output_points))
    fig, ax, drawn = _new_or_given(ax, 2, (8, 6))
    labels = tu.check(drawn), fu.check(drawn[:1]), du.check(drawn[1:])
    t = result.time / tu.factor

    def total(f):  # several axles: their sum is the load on the bridge
        f = np.asarray(f)
        return f.sum(axis=1) if f.ndim == 2 else f

    def draw(a, y, text, **style):
        return a.plot(t, y, label=_tagged(label, text), **{**style, **line_kwargs})

    lines = np.empty((2, 1), dtype=object)
    lines[0, 0] = (
        draw(ax[0], total(result.vehicle_only.contact_force) / fu.factor, "vehicle only")
        + draw(ax[0], total(result.coupled.contact_force) / fu.factor, "vehicle with bridge",
               linestyle="--"))
    lines[1, 0] = (
        draw(ax[1], _point_column(result.decoupled.displacement, point) / du.factor,
             "contact force: vehicle only")
        + draw(ax[1], _point_column(result.coupled_force.displacement, point) / du.factor,
               "contact force: vehicle with bridge", linestyle="--")
        + draw(ax[1], _point_column(result.coupled.displacement, point) / du.factor,
               "vehicle-bridge model", linestyle=":", color="k"))
    _set(ax[1], "x", labels[0])
    _set(ax[0], "y", labels[1])
    _set(ax[1], "y", labels[2])
    tu.remember(ax)
    fu.remember(ax[:1])
    du.remember(ax[1:])
    legend = np.array([[ax[0].legend()], [ax[1].legend()]], dtype=object)
    if not drawn:
        for a in ax:
            a.grid(True, alpha=0.3)
    cplt = ct.ControlPlot(lines, np.asarray(ax, dtype=object).reshape(2, 1), fig, legend=legend)
    cplt.set_plot_title(title if title is not None else
                        "Decoupled method: contact force, then the bridge alone",
                        frame="figure")
    return cplt


def sequence_plot(sequence, *, point: int = 0, time_unit: str | float = "s",
                  time_label: str | None = None, deflection_unit: str | float = "m",
                  deflection_label: str | None = None, ax=None, label: str | None = None,
                  title: str | None = None, **line_kwargs) -> ct.ControlPlot:
    """Deflection through an event sequence on one clock, one colour per event.

    Parameters
    ----------
    sequence : SequenceResponse
        From :func:`vbictl.event_sequence`.
    point : int
        Output point.
    time_unit, deflection_unit : str or float
        Display units by name (``"s"``, ``"ms"``; ``"m"``, ``"mm"``, ``"in"``); the labels
        say them. A number is the unit's SI value and needs its label (see
        :func:`~vbictl.plotting.crossing_plot`).
    time_label, deflection_label : str, optional
        Axis labels; default the quantity and its unit.
    ax : Axes, or a sequence or array of 1 Axes, optional
        Draw into existing axes (e.g. a previous plot's ``cplt.axes``), which must show
        the same units.
    label : str, optional
        Prefix of the legend entries (``"<label>: event 0"``...).
    title : str, optional
        Figure title.
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot` of every event's line.

    Returns
    -------
    control.ControlPlot
        One axes (``axes`` of shape ``(1, 1)``), one line per event.

    Examples
    --------
    Two trucks back to back on a 25 m span:

    >>> from vbictl import SimplySupportedBeam, SprungMass, event_sequence
    >>> truck = SprungMass.from_frequency(5e3, 3.0, 0.1)
    >>> seq = event_sequence(SimplySupportedBeam.from_frequency(25.0, 3.5, mass=6e4),
    ...                      [truck, truck], speeds=20.0)
    >>> cplt = sequence_plot(seq, deflection_unit="in", title="two trucks")
    >>> len(cplt.lines[0, 0]), cplt.axes[0, 0].get_ylabel()
    (2, 'deflection (in)')
    """
    tu, du = _time_axis(time_unit, time_label), _deflection_axis(deflection_unit,
                                                                 deflection_label)
    point = _check_point(point, np.size(sequence.crossings[0].output_points))
    fig, axes, drawn = _new_or_given(ax, 1, (8, 3.5))
    a = axes[0]
    xlabel, ylabel = tu.check(drawn), du.check(drawn)
    lines = []
    for k, (c, t0) in enumerate(zip(sequence.crossings, sequence.start_times)):
        lines += a.plot((c.time + t0) / tu.factor,
                        _point_column(c.displacement, point) / du.factor,
                        label=_tagged(label, f"event {k}"), **line_kwargs)
    _set(a, "x", xlabel)
    _set(a, "y", ylabel)
    tu.remember(axes)
    du.remember(axes)
    cplt = _one_axes(a, fig, lines, drawn, title if title is not None else
                     "Event sequence: each crossing from the bridge state the previous left")
    return cplt


def moving_load_plot(response, *, xaxis: str = "time", points=None,
                     time_unit: str | float = "s", time_label: str | None = None,
                     distance_unit: str | float = "m", distance_label: str | None = None,
                     deflection_unit: str | float = "m", deflection_label: str | None = None,
                     secondary_axis: bool = True, speed_unit: str | None = None, ax=None,
                     label: str | None = None, title: str | None = None,
                     **line_kwargs) -> ct.ControlPlot:
    """Deflection of the bridge alone under moving loads, against time or station.

    Parameters
    ----------
    response : MovingLoadResponse
        From :func:`vbictl.moving_load_response` (or a decoupled result's ``decoupled``).
    xaxis : {"time", "station"}
        Horizontal axis: time, or the front axle's road station.
    points : int or sequence of int, optional
        Output points to draw (default all), one line each.
    time_unit, distance_unit, deflection_unit : str or float
        Display units by name (``"s"``, ``"ms"``; ``"m"``, ``"ft"``; ``"mm"``, ``"in"``);
        the labels say them. ``distance_unit`` is that of the stations (the axis, or the
        top axis) and of the output points in the legend. A number is the unit's SI value
        and needs its label (see :func:`~vbictl.plotting.crossing_plot`).
    time_label, distance_label, deflection_label : str, optional
        Axis labels; default the quantity and its unit.
    secondary_axis : bool
        Put the other of time and station on a top axis (the load moves at a constant
        speed, so either gives the other).
    speed_unit : str, optional
        Unit of the speed in the default title; default the one that goes with
        ``distance_unit`` (``"mph"`` for ft, in and mi, ``"km/h"`` for km, else ``"m/s"``).
    ax : Axes, or a sequence or array of 1 Axes, optional
        Draw into existing axes (e.g. a previous plot's ``cplt.axes``), which must show
        the same units.
    label : str, optional
        Legend label (with several points, the prefix of each point's entry).
    title : str, optional
        Figure title (default: the speed).
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot`.

    Returns
    -------
    control.ControlPlot
        One axes (``axes`` of shape ``(1, 1)``), one line per output point.

    Examples
    --------
    Fryba's moving force, 100 kN crossing a 25 m beam at 20 m/s:

    >>> import numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> t = np.linspace(0.0, 25.0 / 20.0, 201)
    >>> r = vb.moving_load_response(b, t, np.full(t.size, 1e5), speed=20.0)
    >>> cplt = r.plot(xaxis="station", distance_unit="ft", deflection_unit="in")
    >>> cplt.axes[0, 0].get_xlabel(), cplt.axes[0, 0].get_ylabel()
    ('front-axle station (ft)', 'deflection (in)')
    >>> cplt.figure.get_suptitle()
    'Moving loads on the bridge alone, 44.7 mph'
    """
    check.choice("xaxis", xaxis, ("time", "station"))
    tu = _time_axis(time_unit, time_label)
    xu = UnitAxis("station", distance_unit, distance_label, param="distance_unit",
                  label_param="distance_label", word="front-axle station", dimension="length",
                  si="m")
    du = _deflection_axis(deflection_unit, deflection_label)
    out_points = np.atleast_1d(response.output_points)
    chosen = (range(out_points.size) if points is None else
              [_check_point(p, out_points.size) for p in np.atleast_1d(points).tolist()])
    if speed_unit is None:
        speed_unit = speed_unit_for(distance_unit)
    su = parse_quantity("1" + speed_unit, name="speed_unit", dimension="speed")
    fig, axes, drawn = _new_or_given(ax, 1, (8, 3.5))
    a = axes[0]
    along, other = (xu, tu) if xaxis == "station" else (tu, xu)
    xlabel, ylabel = along.check(drawn), du.check(drawn)
    top = other.check([])  # the top axis is always new: its own label, or refused
    distance_name = xu.shown
    w = np.asarray(response.displacement)
    w = w[:, None] if w.ndim == 1 else w
    x = (response.position if xaxis == "station" else response.time) / along.factor
    lines = []
    for k in chosen:
        where = f"s = {out_points[k] / xu.factor:.4g} {distance_name}"
        text = (label if label is not None else where) if len(chosen) == 1 else \
            _tagged(label, where)
        lines += a.plot(x, w[:, k] / du.factor, label=text, **line_kwargs)
    _set(a, "x", xlabel)
    _set(a, "y", ylabel)
    along.remember(axes)
    du.remember(axes)
    t, s = response.time, response.position
    speed = (s[-1] - s[0]) / (t[-1] - t[0])  # the load's constant speed
    if secondary_axis and not drawn:
        if xaxis == "time":
            def forward(x):
                return (s[0] + speed * (np.asarray(x) * tu.factor - t[0])) / xu.factor

            def inverse(y):
                return (t[0] + (np.asarray(y) * xu.factor - s[0]) / speed) / tu.factor
        else:
            def forward(x):
                return (t[0] + (np.asarray(x) * xu.factor - s[0]) / speed) / tu.factor

            def inverse(y):
                return (s[0] + speed * (np.asarray(y) * tu.factor - t[0])) / xu.factor
        a.secondary_xaxis("top", functions=(forward, inverse)).set_xlabel(top)
    cplt = _one_axes(a, fig, lines, drawn, title if title is not None else
                     f"Moving loads on the bridge alone, {speed / su:.3g} {speed_unit}")
    return cplt
