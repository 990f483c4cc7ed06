"""Figures of the frequency-domain results (:mod:`vbictl.frequency`).

Every function returns a :class:`control.ControlPlot`, like python-control's own
``*_plot`` functions. :func:`spatial_response_plot` (``SpatialFrequencyResponse.plot``) is
python-control's own plot of the response with the wavelength on a top axis;
:func:`spatial_bode_plot` is :func:`control.bode_plot` with the frequency axis relabelled
as wavelength or spatial frequency.
"""

from __future__ import annotations

import control as ct
import matplotlib.pyplot as plt
import numpy as np

from .. import _validation as check
from ..units import parse_quantity
from ._common import axes_array

__all__ = [
    "daf_vs_speed_plot",
    "frequencies_along_span_plot",
    "response_psd_plot",
    "spatial_bode_plot",
    "spatial_response_plot",
]

#: What FrequencyResponseData.plot draws for each plot_type, and "nyquist" besides.
_PLOT_TYPES = {"bode": ct.bode_plot, "nichols": ct.nichols_plot,
               "svplot": ct.singular_values_plot, "nyquist": ct.nyquist_plot}


def spatial_bode_plot(data, *fmt, speed: float | None = None, spatial_frequencies=None,
                      inputs=None, outputs=None, xaxis: str = "wavelength",
                      wavelength_unit: str = "m", secondary_axis: bool = True,
                      mark_frequencies=None, title: str | None = None,
                      **kwargs) -> ct.ControlPlot:
    """Bode plot against wavelength or spatial frequency, forcing frequency on top.

    Parameters
    ----------
    data : SpatialFrequencyResponse, StateSpace or list of them
        Responses from :func:`vbictl.spatial_frequency_response` (or
        :func:`vbictl.vehicle_force_response`), drawn as they are. Systems are evaluated at
        ``speed`` first -- by the frequency layer (:func:`vbictl.frequency.spatial_responses`),
        not here: this module computes nothing.
    *fmt
        Matplotlib format strings, passed to :func:`control.bode_plot`.
    speed : float, optional
        (m/s) for systems given in ``data``.
    spatial_frequencies, inputs, outputs
        For systems in ``data``, as in :func:`vbictl.spatial_frequency_response`.
    xaxis : {"wavelength", "spatial_frequency"}
        Horizontal axis: wavelength (in ``wavelength_unit``) or spatial frequency (cycles/m).
    wavelength_unit : str, optional
        Display unit of the wavelength axis (``"m"``, ``"ft"``...).
    secondary_axis : bool, optional
        Add the forcing frequency ``v / lambda`` (Hz) as a top axis (needs one speed).
    mark_frequencies : float or sequence, optional
        Frequencies (Hz), e.g. the bridge's, marked at their critical wavelength ``v / f``.
    title : str, optional
        Figure title.
    **kwargs
        Passed to :func:`control.bode_plot` (``dB``, ``deg``, ``plot_phase``...).

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import vbictl as vb
    >>> from vbictl.plotting import spatial_bode_plot
    >>> car = vb.SprungMass.from_frequency(2e4, 3.0, 0.2)
    >>> cplt = spatial_bode_plot(vb.vehicle_force_response(car, 20.0), mark_frequencies=3.0)
    >>> cplt.axes.shape
    (2, 1)
    """
    check.choice("xaxis", xaxis, ("wavelength", "spatial_frequency"))
    from ..frequency import spatial_responses

    responses = spatial_responses(data, speed=speed, spatial_frequencies=spatial_frequencies,
                                  inputs=inputs, outputs=outputs)
    unit = parse_quantity(f"1{wavelength_unit}", name="wavelength_unit")
    proxies = []
    for r in responses:
        if xaxis == "wavelength":
            x, order = r.wavelengths / unit, slice(None, None, -1)
        else:
            x, order = r.spatial_frequencies, slice(None)
        # bode_plot with Hz=True draws omega / (2 pi): give it omega = 2 pi x.
        proxies.append(ct.FrequencyResponseData(
            r.frdata[..., order], 2 * np.pi * x[order], inputs=r.input_labels,
            outputs=r.output_labels, name=r.name))
    kwargs.setdefault("display_margins", False)
    cplt = ct.bode_plot(proxies if len(proxies) > 1 else proxies[0], *fmt, Hz=True, **kwargs)
    axes = np.atleast_2d(cplt.axes)
    xlabel = (f"wavelength ({wavelength_unit})" if xaxis == "wavelength"
              else "spatial frequency (cycles/m)")
    for ax in axes[-1]:
        ax.set_xlabel(xlabel)
    speeds = {r.speed for r in responses}
    v = speeds.pop() if len(speeds) == 1 else None

    def to_hz(x):
        with np.errstate(divide="ignore", invalid="ignore"):
            return v / (np.asarray(x) * unit) if xaxis == "wavelength" else v * np.asarray(x)

    def from_hz(f):
        with np.errstate(divide="ignore", invalid="ignore"):
            return v / (np.asarray(f) * unit) if xaxis == "wavelength" else np.asarray(f) / v

    if secondary_axis and v is not None:
        _top_axis(axes[0], (to_hz, from_hz), "forcing frequency",
                  f"forcing frequency at {v:.3g} m/s (Hz)")
    if mark_frequencies is not None and v is not None:
        _mark_frequencies(axes, mark_frequencies, from_hz)
    cplt.set_plot_title(title if title is not None else
                        f"Response against {xlabel.split(' (')[0]}"
                        + (f" at {v:.3g} m/s" if v is not None else ""))
    return cplt


def _top_axis(axes_row, functions, prefix: str, label: str) -> None:
    """A secondary x axis on top of each axes, unless one labelled ``prefix...`` is there."""
    for ax in axes_row:
        # python-control's plots overlay on the current figure when its axes match; keep the
        # first top axis rather than stacking another.
        if any(c.get_xlabel().startswith(prefix) for c in ax.child_axes):
            continue
        ax.secondary_xaxis("top", functions=functions).set_xlabel(label)


def _mark_frequencies(axes, frequencies, position) -> None:
    """Dotted lines at ``position(f)`` for frequencies ``f`` (Hz), labelled on the first axes.

    The labels step down one line each, in the order of their positions, so that marks
    close together (a 3 Hz bridge and a 3.2 Hz truck) do not print over each other.
    """
    freqs = np.atleast_1d(np.asarray(frequencies, dtype=float))
    for row, f in enumerate(sorted(freqs, key=position)):
        for ax in axes.ravel():
            ax.axvline(position(f), color="0.4", ls=":", lw=1)
        axes[0, 0].annotate(f"{f:g} Hz", (position(f), 1.0), xycoords=("data", "axes fraction"),
                            xytext=(3, -12 - 10 * row), textcoords="offset points", fontsize=8)


def spatial_response_plot(response, plot_type: str | None = None, *args,
                          xaxis: str = "frequency", wavelength_unit: str = "m",
                          mark_frequencies=None, **kwargs) -> ct.ControlPlot:
    """python-control's plot of a spatial-frequency response, with its wavelength on top.

    What ``SpatialFrequencyResponse.plot`` draws: ``FrequencyResponseData.plot`` (Bode,
    Nichols or singular values, and Nyquist besides) with every keyword of the
    python-control function it calls; on a frequency axis (Bode, singular values) the
    wavelength ``lambda = v / f`` is added as a top axis.

    Parameters
    ----------
    response : SpatialFrequencyResponse
        From :func:`vbictl.spatial_frequency_response` and friends.
    plot_type : {"bode", "nichols", "svplot", "nyquist"}, optional
        As for ``FrequencyResponseData.plot`` (default the response's ``plot_type``,
        ``"bode"``); ``"nyquist"`` calls :func:`control.nyquist_plot`.
    *args
        Passed to the python-control function (format strings).
    xaxis : {"frequency", "wavelength", "spatial_frequency"}, optional
        ``"frequency"`` (default): python-control's frequency axis (rad/s, or Hz with
        ``Hz=True``). The others draw :func:`spatial_bode_plot` (Bode only) against
        wavelength or spatial frequency, with the forcing frequency on top.
    wavelength_unit : str, optional
        Display unit of the wavelength axis (``"m"``, ``"ft"``...).
    mark_frequencies : float or sequence, optional
        Frequencies (Hz), e.g. the bridge's, marked with dotted lines.
    **kwargs
        Passed to the python-control function (``dB``, ``deg``, ``Hz``, ``omega_limits``,
        ``plot_phase``...), or to :func:`spatial_bode_plot`.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import matplotlib.pyplot as plt, vbictl as vb
    >>> h = vb.vehicle_force_response(vb.SprungMass.from_frequency(2e4, 3.0, 0.2), 20.0)
    >>> plt.close("all")      # python-control's plots overlay on a matching current figure
    >>> cplt = h.plot(Hz=True, dB=True, mark_frequencies=3.0)   # control.bode_plot's keywords
    >>> cplt.axes.shape, cplt.axes[0, 0].child_axes[0].get_xlabel()
    ((2, 1), 'wavelength at 20 m/s (m)')
    >>> h.plot("nichols").axes.shape
    (1, 1)
    """
    check.choice("xaxis", xaxis, ("frequency", "wavelength", "spatial_frequency"))
    plot_type = response.plot_type if plot_type is None else plot_type
    if xaxis != "frequency":
        if plot_type != "bode":
            raise ValueError(f"xaxis={xaxis!r} draws a Bode plot; plot_type={plot_type!r} "
                             "needs xaxis='frequency'")
        return spatial_bode_plot(response, *args, xaxis=xaxis, wavelength_unit=wavelength_unit,
                                 mark_frequencies=mark_frequencies, **kwargs)
    check.choice("plot_type", plot_type, tuple(_PLOT_TYPES))
    if plot_type == "bode":
        kwargs.setdefault("display_margins", False)
    cplt = _PLOT_TYPES[plot_type](response, *args, **kwargs)
    if plot_type not in ("bode", "svplot"):
        return cplt  # Nichols and Nyquist have no frequency axis to put a wavelength over
    unit = parse_quantity(f"1{wavelength_unit}", name="wavelength_unit")
    hz = kwargs.get("Hz", ct.config.defaults["freqplot.Hz"])
    # lambda = v / f, f = x (Hz) or x / (2 pi) (rad/s): x -> c / x is its own inverse
    c = response.speed / unit * (1.0 if hz else 2 * np.pi)

    def flip(x):
        with np.errstate(divide="ignore", invalid="ignore"):
            return c / np.asarray(x, dtype=float)

    axes = np.atleast_2d(cplt.axes)
    _top_axis(axes[0], (flip, flip), "wavelength",
              f"wavelength at {response.speed:.3g} m/s ({wavelength_unit})")
    if mark_frequencies is not None:
        _mark_frequencies(axes, mark_frequencies, lambda f: f if hz else 2 * np.pi * f)
    return cplt


def response_psd_plot(result, *, outputs=None, ax=None, label: str | None = None,
                      show_rms: bool = True, title: str | None = None,
                      **line_kwargs) -> ct.ControlPlot:
    """Output PSDs of a :class:`vbictl.frequency.ResponsePSD` against frequency (log-log).

    Parameters
    ----------
    result : ResponsePSD
    outputs : str or list of str, optional
        Which outputs (default all), one panel each.
    ax : Axes, or a list or array of Axes, optional
        Draw into existing axes, one per output drawn (e.g. a previous plot's
        ``cplt.axes``).
    label : str, optional
        Legend label (default: the RMS).
    show_rms : bool, optional
        Put the RMS in the legend.
    title : str, optional
        Figure title (default: the speed).
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.loglog`.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import vbictl as vb
    >>> from vbictl.plotting import response_psd_plot
    >>> car = vb.SprungMass.from_frequency(2e4, 3.0, 0.2)
    >>> res = vb.response_psd(car, lambda n: 1e-6 * (n / 0.1) ** -2, 20.0,
    ...                       outputs="road_force")
    >>> response_psd_plot(res).axes.shape
    (1, 1)
    """
    names = result.output_labels if outputs is None else (
        [outputs] if isinstance(outputs, str) else list(outputs))
    for name in names:
        if name not in result.output_labels:
            raise ValueError(f"outputs: {name!r} is not one of {result.output_labels}")
    if ax is None:
        fig, axs = plt.subplots(len(names), 1, sharex=True, squeeze=False,
                                figsize=(7, 2.8 * len(names)), layout="constrained")
    else:
        axs = axes_array(ax, len(names)).reshape(-1, 1)
        fig = axs[0, 0].figure
    lines = np.empty(axs.shape, dtype=object)
    for row, name in enumerate(names):
        i = result.output_labels.index(name)
        a = axs[row, 0]
        text = label if label is not None else (
            f"RMS {result.rms[name]:.4g}" if show_rms else None)
        lines[row, 0] = a.loglog(result.frequencies, result.psd[i], label=text, **line_kwargs)
        a.set_ylabel(f"{name} PSD (per Hz)")
        a.grid(True, which="both", alpha=0.3)
        if text is not None:
            a.legend()
    axs[-1, 0].set_xlabel("frequency (Hz)")
    fig.suptitle(title if title is not None else f"Response PSD at {result.speed:.3g} m/s")
    return ct.ControlPlot(lines, axs, fig)


#: The length unit of the wavelengths marked on a speed axis in each speed unit.
_WAVELENGTH_UNITS = {"mph": "ft", "ft/s": "ft", "in/s": "in", "kmh": "m", "km/h": "m",
                     "m/s": "m"}


def daf_vs_speed_plot(result, *, ax=None, speed_unit: str = "m/s", label: str | None = None,
                      mark_resonances: bool = True, wavelength_unit: str | None = None,
                      title: str | None = None, **line_kwargs) -> ct.ControlPlot:
    """DAF against speed, the resonance speeds ``v = f_j lambda_k`` marked.

    Parameters
    ----------
    result : DafSpeedMap
        From :func:`vbictl.daf_vs_speed`.
    ax : Axes, or a list or array of 1 Axes, optional
        Draw into existing axes (e.g. a previous plot's ``cplt.axes``).
    speed_unit : str, optional
        Display unit of the speed axis (``"m/s"``, ``"mph"``, ``"in/s"``...).
    label : str, optional
        Legend label of the curve.
    mark_resonances : bool, optional
        Draw the resonance speeds that fall inside the swept range.
    wavelength_unit : str, optional
        Unit of the wavelengths in the resonance labels; default that of the speed
        unit's system: ``"ft"`` for ``"mph"`` and ``"ft/s"``, ``"in"`` for ``"in/s"``,
        ``"m"`` for ``"m/s"`` and ``"km/h"``.
    title : str, optional
        Title (default: what the dashed lines are).
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot`.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import vbictl as vb
    >>> from vbictl.plotting import daf_vs_speed_plot
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> res = vb.daf_vs_speed(b, vb.MovingForce(1e5), None, [10.0, 20.0], wavelengths=[4.0])
    >>> daf_vs_speed_plot(res).axes.shape
    (1, 1)
    >>> cplt = daf_vs_speed_plot(res, speed_unit="mph")     # 4 Hz x 4 m = 16 m/s = 35.8 mph
    >>> cplt.axes[0, 0].texts[0].get_text()
    '4 Hz × 13.1 ft'
    """
    unit = parse_quantity(f"1{speed_unit}", name="speed_unit", dimension="speed")
    if wavelength_unit is None:
        wavelength_unit = _WAVELENGTH_UNITS.get(speed_unit.strip(), "m")
    lam_unit = parse_quantity(f"1{wavelength_unit}", name="wavelength_unit",
                              dimension="length")
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
    else:
        ax = axes_array(ax, 1)[0]
    fig = ax.figure
    lines = ax.plot(result.speeds / unit, result.daf, marker=".", label=label, **line_kwargs)
    if mark_resonances:
        lo, hi = result.speeds.min(), result.speeds.max()
        for j, f in enumerate(result.bridge_frequencies):
            for lam, v in zip(result.dominant_wavelengths, result.resonance_speeds[j]):
                if lo <= v <= hi:
                    ax.axvline(v / unit, color="C3", ls="--", lw=1)
                    ax.annotate(f"{f:.3g} Hz × {lam / lam_unit:.3g} {wavelength_unit}",
                                (v / unit, 1.0),
                                xycoords=("data", "axes fraction"), xytext=(3, -12),
                                textcoords="offset points", fontsize=8, color="C3")
    ax.set_xlabel(f"speed ({speed_unit})")
    ax.set_ylabel(f"DAF (static: {result.static})")
    ax.grid(True, alpha=0.3)
    if label is not None:
        ax.legend()
    ax.set_title(title if title is not None else
                 "DAF against speed (dashed: v = f_bridge × dominant wavelength)")
    out = np.empty((1, 1), dtype=object)
    out[0, 0] = list(lines)
    return ct.ControlPlot(out, np.array([[ax]], dtype=object), fig)


def frequencies_along_span_plot(table, *, ax=None, title: str | None = None,
                                **line_kwargs) -> ct.ControlPlot:
    """Coupled natural frequencies and damping ratios against vehicle position.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`vbictl.frequencies_along_span`.
    ax : list or array of 2 Axes, optional
        Draw into existing axes (e.g. a previous plot's ``cplt.axes``).
    title : str, optional
        Title (default: what the figure shows).
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot`.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import vbictl as vb
    >>> from vbictl.plotting import frequencies_along_span_plot
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> df = vb.frequencies_along_span(b, vb.SprungMass.from_frequency(2e4, 5.0, 0.1),
    ...                                speed=20.0)
    >>> frequencies_along_span_plot(df).axes.shape
    (2, 1)
    """
    if ax is None:
        fig, axs = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
    else:
        axs = axes_array(ax, 2)
        fig = axs[0].figure
    x = table.index.to_numpy()
    lines = np.empty((2, 1), dtype=object)
    freq_cols = [c for c in table.columns if c.startswith("frequency[")]
    zeta_cols = [c for c in table.columns if c.startswith("damping_ratio[")]
    lines[0, 0] = [axs[0].plot(x, table[c], label=c.split(" ")[0], **line_kwargs)[0]
                   for c in freq_cols]
    lines[1, 0] = [axs[1].plot(x, table[c], **line_kwargs)[0] for c in zeta_cols]
    axs[0].set_ylabel("natural frequency (Hz)")
    axs[1].set_ylabel("damping ratio")
    axs[1].set_xlabel(table.index.name or "position (m)")
    axs[0].legend(fontsize=8)
    for a in axs:
        a.grid(True, alpha=0.3)
    axs[0].set_title(title if title is not None else
                     "Coupled modes with the vehicle frozen along the span")
    return ct.ControlPlot(lines, np.asarray(axs).reshape(2, 1), fig)
