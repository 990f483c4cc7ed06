"""Figures of calibrations (:func:`vbictl.calibrate`): the fitted crossing against the
reference history, the fitted amplifications against their targets, and the coarse scan of
the misfit that chose the starting point."""

from __future__ import annotations

import control as ct
import numpy as np

from ..units import parse_quantity
from ._common import speed_unit_for
from ._events import _check_point, _deflection_axis, _new_or_given, _point_column, _time_axis

__all__ = ["calibration_plot"]


def _reference_histories(reference, n_history: int, point: int) -> list:
    """``reference`` as one ``(time, deflection)`` pair or None per history case."""
    from ..simulate import CrossingResponse

    if reference is None:
        return [None] * n_history
    given = list(reference) if isinstance(reference, list) else [reference]
    if len(given) != n_history:
        raise ValueError(f"reference: {len(given)} reference histor"
                         f"{'y' if len(given) == 1 else 'ies'} given for the result's "
                         f"{n_history} time-history case(s); give a list with one per case "
                         "(None to leave one out), in the order of result.cases")
    out = []
    for k, ref in enumerate(given):
        name = "reference" if len(given) == 1 else f"reference[{k}]"
        if ref is None:
            out.append(None)
        elif isinstance(ref, CrossingResponse):
            out.append((ref.time, _point_column(ref.displacement, point)))
        elif isinstance(ref, tuple) and len(ref) == 2:
            t, w = (np.asarray(ref[0], dtype=float), np.asarray(ref[1], dtype=float))
            if t.ndim != 1 or t.shape != w.shape:
                raise ValueError(f"{name}: time and displacement must be 1-D arrays of one "
                                 f"length, got shapes {t.shape} and {w.shape}")
            out.append((t, w))
        else:
            raise TypeError(f"{name} must be a CrossingResponse or a (time, displacement) "
                            f"pair of arrays, as given to calibrate; got {type(ref).__name__}")
    return out


def calibration_plot(result, reference=None, *, point: int = 0, scan: bool = True,
                     time_unit: str | float = "s", time_label: str | None = None,
                     deflection_unit: str | float = "m", deflection_label: str | None = None,
                     speed_unit: str | None = None, ax=None, label: str | None = None,
                     title: str | None = None, **line_kwargs) -> ct.ControlPlot:
    """The calibrated crossing against its reference, and the scan of the misfit.

    One panel for each kind of reference the calibration fitted, then the scan:

    * time histories: the fitted bridge's deflection at ``point`` against time for each
      case (``result.responses``), over the reference history when it is given;
    * target amplifications: the target DAF and the fitted bridge's DAF of each case
      against its speed;
    * the coarse scan (``result.scan``): the training misfit against the first factor (one
      line per value of the second when two were fitted), the fit starred.

    Parameters
    ----------
    result : CalibrationResult
        From :func:`vbictl.calibrate`.
    reference : CrossingResponse, (time, displacement) or list of them, optional
        Histories to draw the fit against instead of the references the calibration
        fitted (``result.references``, the default): a list holds one (or None) per
        time-history case, in the order of ``result.cases``.
    point : int
        The output point the calibration fitted (``calibrate``'s ``point``).
    scan : bool
        Add the panel of the coarse scan.
    time_unit, deflection_unit : str or float
        Display units by name (``"s"``, ``"ms"``; ``"m"``, ``"mm"``, ``"in"``); the labels
        say them. A number is the unit's SI value and needs its label (see
        :func:`~vbictl.plotting.crossing_plot`).
    time_label, deflection_label : str, optional
        Axis labels; default the quantity and its unit.
    speed_unit : str, optional
        Unit of the speeds of the amplification panel; default the one that goes with
        ``deflection_unit`` (``"mph"`` for in and ft, ``"m/s"`` for m and mm).
    ax : Axes, or a list or array of Axes, optional
        Draw into existing axes, one per panel (e.g. a previous plot's ``cplt.axes``).
    label : str, optional
        Prefix of the fitted lines' legend entries.
    title : str, optional
        Figure title (default: the fitted factors and the misfit).
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot` of the fitted histories.

    Returns
    -------
    control.ControlPlot
        ``axes`` and ``lines`` of shape ``(panels, 1)``.

    Examples
    --------
    Recover a known stiffness factor from a synthetic reference, then look at the fit:

    >>> import vbictl as vb
    >>> beam = vb.SimplySupportedBeam.from_frequency(12.0, 9.94, mass=2.5e4)
    >>> truck = vb.SprungMass.from_frequency(3.5e3, 3.2, 0.2)
    >>> ref = vb.crossing_response(vb.scale_bridge(beam, 1.12), truck, speed=18.0)
    >>> fit = vb.calibrate(beam, truck, None, 18.0, ref, bounds={"stiffness_factor": (0.5, 2)},
    ...                    scan_points=5)
    >>> cplt = fit.plot(ref, deflection_unit="mm")
    >>> cplt.axes.shape, [len(lines) for lines in cplt.lines[:, 0]]   # fit, reference; scan
    ((2, 1), [2, 2])
    >>> cplt.axes[1, 0].get_xlabel()
    'stiffness_factor'
    """
    tu = _time_axis(time_unit, time_label)
    du = _deflection_axis(deflection_unit, deflection_label)
    responses = list(result.responses) or [result.response]
    cases = result.cases
    kinds = (["history"] * len(responses) if cases is None else cases["kind"].tolist())
    sets = ([None] * len(responses) if cases is None else cases["set"].tolist())
    point = _check_point(point, np.size(responses[0].output_points))
    history = [k for k, kind in enumerate(kinds) if kind == "history"]
    daf = [k for k, kind in enumerate(kinds) if kind == "daf"]
    if reference is None and getattr(result, "references", None):
        # the histories calibrate fitted, kept in the result, one per history case
        refs = [result.references[k] for k in history]
    else:
        refs = _reference_histories(reference, len(history), point)
    if speed_unit is None:
        speed_unit = speed_unit_for(du.shown)
    su = parse_quantity("1" + speed_unit, name="speed_unit", dimension="speed")
    show_scan = bool(scan) and result.scan is not None and len(result.scan) > 0
    panels = (["history"] if history else []) + (["daf"] if daf else []) + (
        ["scan"] if show_scan else [])
    fig, axes, drawn = _new_or_given(ax, len(panels), (8, 3.2 * len(panels)),
                                     sharex=False)
    lines = np.empty((len(panels), 1), dtype=object)
    several = len(responses) > 1
    for row, (panel, a) in enumerate(zip(panels, axes)):
        mine = drawn[row:row + 1]
        if panel == "history":
            xlabel, ylabel = tu.check(mine), du.check(mine)
            out = []
            for j, (k, ref) in enumerate(zip(history, refs)):
                r = responses[k]
                case = f" (case {k}, {sets[k]})" if several else ""
                text = f"fitted{case}" if label is None else f"{label}: fitted{case}"
                out += a.plot(r.time / tu.factor, _point_column(r.displacement, point)
                              / du.factor, label=text, **{"color": f"C{j}", **line_kwargs})
                if ref is not None:
                    out += a.plot(ref[0] / tu.factor, ref[1] / du.factor, color="k",
                                  linestyle="--", lw=1, label=f"reference{case}")
            if xlabel is not None:
                a.set_xlabel(xlabel)
            if ylabel is not None:
                a.set_ylabel(ylabel)
            tu.remember([a])
            du.remember([a])
        elif panel == "daf":
            v = np.array([responses[k].speed for k in daf]) / su
            target = cases["target"].to_numpy()[daf]
            fitted = cases["daf"].to_numpy()[daf]
            out = a.plot(v, target, "o", mfc="none", color="k", label="target")
            out += a.plot(v, fitted, "x", color="C0",
                          label="fitted" if label is None else f"{label}: fitted")
            a.set_xlabel(f"speed ({speed_unit})")
            a.set_ylabel("DAF")
        else:
            table = result.scan
            names = [c for c in table.columns if c != "misfit"]
            first = names[0]
            groups = ([(None, table)] if len(names) == 1 else
                      list(table.groupby(names[1], sort=True)))
            out = []
            for value, sub in groups:
                sub = sub.sort_values(first)
                out += a.semilogx(sub[first], sub["misfit"], ".-",
                                  label="scan" if value is None else
                                  f"scan, {names[1]} = {value:.3g}")
            out += a.semilogx([result.factors[first]], [result.misfit], "*", ms=12, color="C3",
                              label=f"fit: {first} = {result.factors[first]:.4g}")
            a.set_xlabel(first)
            a.set_ylabel("training misfit")
        lines[row, 0] = out
        a.legend(fontsize=8)
        if not drawn:
            a.grid(True, which="both", alpha=0.3)
    cplt = ct.ControlPlot(lines, axes.reshape(-1, 1), fig)
    factors = ", ".join(f"{k} = {v:.4g}" for k, v in result.factors.items())
    cplt.set_plot_title(title if title is not None else
                        f"Calibration: {factors} (misfit {result.misfit:.3g})", frame="figure")
    return cplt
