"""Figures of the decoupled method and of event sequences (study notes, "Simplification of
contact force": the contact forces of the two models, and the bridge response to each)."""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np

from ._crossing import _axes_column


def decoupled_plot(result, *, point: int = 0, time_unit: float = 1.0,
                   time_label: str = "time (s)", deflection_unit: float = 1.0,
                   deflection_label: str = "deflection (m)", force_unit: float = 1.0,
                   force_label: str = "contact force (N)", ax=None):
    """The notes' two figures: contact force with and without the bridge, and the bridge's
    deflection under each beside the coupled model.

    Parameters
    ----------
    result : DecoupledResponse
        From :func:`vbictl.decoupled_response`.
    point : int
        Output point of the deflection panel.
    time_unit, deflection_unit, force_unit : float
        Divide the SI values by these for display.
    time_label, deflection_label, force_label : str
        Axis labels.
    ax : sequence or array of 2 Axes, optional
        Draw into existing axes (e.g. a previous plot's ``cplt.axes``).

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
    >>> [len(lines) for lines in decoupled_plot(res).lines[:, 0]]
    [2, 3]
    """
    if ax is None:
        fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6), layout="constrained")
    else:
        ax = _axes_column(ax, 2)
        fig = ax[0].figure
    t = result.time / time_unit

    def column(w):
        w = np.asarray(w)
        return w[:, point] if w.ndim == 2 else w

    def total(f):  # several axles: their sum is the load on the bridge
        f = np.asarray(f)
        return f.sum(axis=1) if f.ndim == 2 else f

    lines = np.empty((2, 1), dtype=object)
    lines[0, 0] = (
        ax[0].plot(t, total(result.vehicle_only.contact_force) / force_unit,
                   label="vehicle only")
        + ax[0].plot(t, total(result.coupled.contact_force) / force_unit, "--",
                     label="vehicle with bridge"))
    ax[0].set_ylabel(force_label)
    lines[1, 0] = (
        ax[1].plot(t, column(result.decoupled.displacement) / deflection_unit,
                   label="contact force: vehicle only")
        + ax[1].plot(t, column(result.coupled_force.displacement) / deflection_unit, "--",
                     label="contact force: vehicle with bridge")
        + ax[1].plot(t, column(result.coupled.displacement) / deflection_unit, ":", color="k",
                     label="vehicle-bridge model"))
    ax[1].set_ylabel(deflection_label)
    ax[1].set_xlabel(time_label)
    legend = np.array([[ax[0].legend()], [ax[1].legend()]], dtype=object)
    for a in ax:
        a.grid(True, alpha=0.3)
    cplt = ct.ControlPlot(lines, np.asarray(ax, dtype=object).reshape(2, 1), fig, legend=legend)
    cplt.set_plot_title("Decoupled method: contact force, then the bridge alone",
                        frame="figure")
    return cplt


def sequence_plot(sequence, *, point: int = 0, time_unit: float = 1.0,
                  time_label: str = "time (s)", deflection_unit: float = 1.0,
                  deflection_label: str = "deflection (m)", ax=None):
    """Deflection through an event sequence on one clock, one colour per event.

    Parameters
    ----------
    sequence : SequenceResponse
        From :func:`vbictl.event_sequence`.
    point : int
        Output point.
    time_unit, deflection_unit : float
        Divide the SI values by these for display.
    time_label, deflection_label : str
        Axis labels.
    ax : Axes, optional
        Draw into an existing axes.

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
    >>> cplt = sequence_plot(seq)
    >>> len(cplt.lines[0, 0])
    2
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 3.5), layout="constrained")
    else:
        ax = _axes_column(ax, 1)[0]
        fig = ax.figure
    lines = []
    for k, (c, t0) in enumerate(zip(sequence.crossings, sequence.start_times)):
        w = np.asarray(c.displacement)
        w = w[:, point] if w.ndim == 2 else w
        lines += ax.plot((c.time + t0) / time_unit, w / deflection_unit, label=f"event {k}")
    ax.set_xlabel(time_label)
    ax.set_ylabel(deflection_label)
    ax.grid(True, alpha=0.3)
    legend = ax.legend()
    out = np.empty((1, 1), dtype=object)
    out[0, 0] = lines
    cplt = ct.ControlPlot(out, np.array([[ax]], dtype=object), fig, legend=legend)
    cplt.set_plot_title("Event sequence: each crossing from the bridge state the previous left",
                        frame="figure")
    return cplt
