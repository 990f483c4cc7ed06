"""Frequency-domain tools: wavelength <-> forcing frequency, spatial-frequency responses,
PSD propagation and frozen-position analysis of the coupled vehicle-bridge system.

The idea behind every function here is one line of kinematics: a vehicle moving at
speed ``v`` over a profile feature of wavelength ``lambda`` (spatial frequency
``n = 1/lambda``, cycles/m) is forced at the temporal frequency::

    f = v / lambda = v n          (Hz)

so a bridge of natural frequency ``f_b`` is excited hardest by the wavelength
``lambda = v / f_b`` (study notes, "Targeting spatial frequencies" and "Profile
Characterization Parameter 1"). The functions below put that idea into python-control
terms: responses against spatial frequency are :class:`control.FrequencyResponseData`
evaluated at ``omega = 2 pi v n``; a profile displacement PSD ``Gd(n)`` (m^3) becomes a
temporal PSD ``G(f) = Gd(f / v) / v`` (m^2/Hz) and propagates as ``|H|^2 G``.

Pure LTI analysis, in the analysis layer below simulation: nothing here runs a crossing
(a DAF-speed map does, so :func:`vbictl.daf_vs_speed` is a study, in
:mod:`vbictl.studies`). This module computes only; figures are in :mod:`vbictl.plotting`.

Public functions
----------------
Kinematics
    :func:`forcing_frequency`, :func:`critical_wavelength`, :func:`critical_speed`,
    :func:`forcing_table`, :func:`stopband_table`.
Spatial-frequency responses
    :func:`spatial_frequency_response` -> :class:`SpatialFrequencyResponse`;
    :func:`iri_gain`, :func:`vehicle_force_response`, :func:`bridge_receptance`.
PSD propagation
    :func:`response_psd` -> :class:`ResponsePSD`; :func:`rms_contact_force`.
Coupled system
    :func:`frozen_system`, :func:`frequencies_along_span`.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import TYPE_CHECKING, Literal

import control as ct
import numpy as np
import pandas as pd

from . import _validation as check
from ._lti import indexed
from .coupling import interconnect
from .profiles import ISO8608_BAND
from .profiles.iso8608 import iso8608_gd0, iso8608_psd
from .units import kmh, parse_quantity
from .vehicles import GoldenCar

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from numpy.typing import ArrayLike

    from .bridges import Bridge
    from .profiles import ISO8608Fit, ProfileSpectrum
    from .vehicles import Vehicle

    # a road's elevation PSD, every form the PSD tools take (annotations only)
    PSDLike = Callable | str | ProfileSpectrum | ISO8608Fit | tuple[ArrayLike, ArrayLike]

__all__ = [
    "ResponsePSD",
    "SpatialFrequencyResponse",
    "bridge_receptance",
    "critical_speed",
    "critical_wavelength",
    "forcing_frequency",
    "forcing_table",
    "frequencies_along_span",
    "frozen_system",
    "iri_gain",
    "response_psd",
    "rms_contact_force",
    "spatial_frequency_response",
    "stopband_table",
    "vehicle_force_response",
]

#: Default spatial-frequency grid of the response functions: wavelengths 100 m to 0.1 m,
#: which covers the ISO 8608 band and the IRI's sensitive range (about 1.3 m to 30 m).
_DEFAULT_N = (0.01, 10.0)


# ---------------------------------------------------------------------------------------
# 1. Kinematics: f = v / lambda
# ---------------------------------------------------------------------------------------
def _result(value: np.ndarray):
    # Scalars in, a Python float out; arrays keep their broadcast shape.
    return float(value) if np.ndim(value) == 0 else value


def forcing_frequency(speed: ArrayLike, wavelength: ArrayLike):
    """Temporal frequency (Hz) at which a wavelength forces a vehicle moving at a speed.

    ``f = v / lambda``; broadcasts ``speed`` against ``wavelength``.

    Parameters
    ----------
    speed : float or array_like
        Vehicle speed (m/s), > 0.
    wavelength : float or array_like
        Profile wavelength (m), > 0.

    Returns
    -------
    float or numpy.ndarray
        Forcing frequency (Hz).

    Examples
    --------
    The notes' first table: 50 ft at 720 in/s, 20 ft at 1080 in/s.

    >>> from vbictl.units import ft, inch
    >>> round(forcing_frequency(720 * inch, 50 * ft), 6)
    1.2
    >>> round(forcing_frequency(1080 * inch, 20 * ft), 6)
    4.5
    """
    v = check.positive_array("speed", speed)
    lam = check.positive_array("wavelength", wavelength)
    return _result(v / lam)


def critical_wavelength(frequency: ArrayLike, speed: ArrayLike):
    """Wavelength (m) whose forcing frequency at ``speed`` equals ``frequency``: ``v / f``.

    Parameters
    ----------
    frequency : float or array_like
        Natural frequency to be matched (Hz), > 0.
    speed : float or array_like
        Vehicle speed (m/s), > 0.

    Returns
    -------
    float or numpy.ndarray
        Wavelength (m).

    Examples
    --------
    The notes' "Profile Characterization Parameter 1": a 3 Hz bridge at 50 mph.

    >>> from vbictl.units import mph, ft
    >>> lam = critical_wavelength(3.0, 50 * mph)
    >>> round(lam, 2), round(lam / ft, 1)
    (7.45, 24.4)
    """
    f = check.positive_array("frequency", frequency)
    v = check.positive_array("speed", speed)
    return _result(v / f)


def critical_speed(frequency: ArrayLike, wavelength: ArrayLike):
    """Speed (m/s) at which ``wavelength`` forces at ``frequency``: ``v = f lambda``.

    Parameters
    ----------
    frequency : float or array_like
        Natural frequency (Hz), > 0.
    wavelength : float or array_like
        Profile wavelength (m), > 0.

    Returns
    -------
    float or numpy.ndarray
        Speed (m/s).

    Examples
    --------
    >>> from vbictl.units import ft, inch
    >>> round(critical_speed(4.5, 20 * ft) / inch, 6)     # in/s
    1080.0
    """
    f = check.positive_array("frequency", frequency)
    lam = check.positive_array("wavelength", wavelength)
    return _result(f * lam)


def _unit_factor(name: str, unit: str) -> float:
    if not isinstance(unit, str):
        raise TypeError(f"{name} must be a unit name such as 'ft' or 'in/s', got {unit!r}")
    return parse_quantity(f"1{unit}", name=name)


def _spatial_unit_factor(unit: str) -> tuple[float, str]:
    # "cycles/in", "1/in" and "/in" all mean cycles per inch; returns SI factor
    # (cycles/m per display unit) and the label.
    if not isinstance(unit, str):
        raise TypeError(f"spatial_frequency_unit must be a string like 'cycles/m', got {unit!r}")
    match = re.fullmatch(r"\s*(?:cycles|1)?\s*/\s*([A-Za-z]+)\s*", unit)
    if not match:
        raise ValueError("spatial_frequency_unit must look like 'cycles/m', 'cycles/in' or "
                         f"'1/ft', got {unit!r}")
    length = _unit_factor("spatial_frequency_unit", match.group(1))
    return 1.0 / length, f"cycles/{match.group(1)}"


def _display(value: float) -> float:
    # Undo the binary noise of unit round trips (50*ft/ft = 49.999...) for labels.
    return float(f"{value:.12g}")


def _speed_label(v_si: float, speed_unit: str) -> str:
    return f"{_display(v_si / _unit_factor('speed_unit', speed_unit)):g} {speed_unit}"


def forcing_table(wavelengths: ArrayLike, speeds: ArrayLike, *, wavelength_unit: str = "m",
                  speed_unit: str = "m/s") -> pd.DataFrame:
    """Forcing frequency of each wavelength at each speed, as a table.

    Parameters
    ----------
    wavelengths : array_like
        Profile wavelengths (m), > 0: the rows.
    speeds : array_like
        Vehicle speeds (m/s), > 0: the columns.
    wavelength_unit, speed_unit : str, optional
        Units in which the row and column labels are displayed (any unit of
        :mod:`vbictl.units`, e.g. ``"ft"``, ``"in/s"``, ``"mph"``); the values are Hz.

    Returns
    -------
    pandas.DataFrame
        Index ``"wavelength (<unit>)"``, one column ``"f (Hz) at <speed> <unit>"`` per speed.

    Examples
    --------
    The first table of the notes' "Targeting spatial frequencies":

    >>> from vbictl.units import ft, inch
    >>> t = forcing_table([50 * ft, 30 * ft, 20 * ft, 10 * ft, 5 * ft], [720 * inch, 1080 * inch],
    ...                   wavelength_unit="ft", speed_unit="in/s")
    >>> print(t.round(6).to_string())
                     f (Hz) at 720 in/s  f (Hz) at 1080 in/s
    wavelength (ft)
    50.0                            1.2                  1.8
    30.0                            2.0                  3.0
    20.0                            3.0                  4.5
    10.0                            6.0                  9.0
    5.0                            12.0                 18.0
    """
    lam = check.positive_array("wavelengths", np.atleast_1d(wavelengths)).ravel()
    v = check.positive_array("speeds", np.atleast_1d(speeds)).ravel()
    lam_u = _unit_factor("wavelength_unit", wavelength_unit)
    index = pd.Index([_display(x / lam_u) for x in lam], name=f"wavelength ({wavelength_unit})")
    data = {f"f (Hz) at {_speed_label(s, speed_unit)}": s / lam for s in v}
    return pd.DataFrame(data, index=index)


def stopband_table(wavelengths: ArrayLike, speeds: ArrayLike, rel_width: float = 0.2, *,
                   wavelength_unit: str = "m", speed_unit: str = "m/s",
                   spatial_frequency_unit: str = "cycles/m") -> pd.DataFrame:
    """Stop bands of ``+-rel_width`` around each wavelength's forcing frequency.

    A band ``[(1 - w) f, (1 + w) f]`` around ``f = v / lambda`` is, in spatial frequency,
    ``[(1 - w) / lambda, (1 + w) / lambda]`` at *every* speed -- the speed cancels. So the
    spatial band edges depend on the wavelength only, and the temporal edges on both.

    Parameters
    ----------
    wavelengths : array_like
        Profile wavelengths to remove (m), > 0: the rows.
    speeds : array_like
        Vehicle speeds (m/s), > 0, for the temporal band edges.
    rel_width : float, optional
        Half-width of the band relative to its centre, in ``(0, 1)``; the notes use 0.2.
    wavelength_unit, speed_unit : str, optional
        Display units of the row and column labels (see :func:`forcing_table`).
    spatial_frequency_unit : str, optional
        Display unit of the spatial band, ``"cycles/<length unit>"`` (the notes: ``"cycles/in"``).

    Returns
    -------
    pandas.DataFrame
        Index ``"wavelength (<unit>)"``; columns ``"n_low (<unit>)"``, ``"n_high (<unit>)"``,
        ``"n_centre (<unit>)"``, then ``"f_low (Hz) at <speed>"`` and
        ``"f_high (Hz) at <speed>"`` for each speed.

    Notes
    -----
    The notes' second table (wavelength | two unlabelled columns in "/in.") prints the
    **lower and upper band edges** ``0.8/lambda`` and ``1.2/lambda`` in cycles/in -- not
    the centre ``1/lambda`` (for 50 ft that would be 0.00167/in) and not one column per
    speed (both speeds give the same spatial band). Every printed number is the edge
    rounded to the digits printed (``0.0013 = 0.8/600``, ``0.0020 = 1.2/600``...).

    Examples
    --------
    >>> from vbictl.units import ft, inch
    >>> t = stopband_table([50 * ft, 30 * ft, 20 * ft, 10 * ft, 5 * ft], [720 * inch],
    ...                    wavelength_unit="ft", speed_unit="in/s",
    ...                    spatial_frequency_unit="cycles/in")
    >>> print(t.iloc[:, :2].round(4).to_string())
                     n_low (cycles/in)  n_high (cycles/in)
    wavelength (ft)
    50.0                        0.0013               0.002
    30.0                        0.0022               0.0033
    20.0                        0.0033               0.005
    10.0                        0.0067               0.01
    5.0                         0.0133               0.02
    >>> t.loc[20.0, ["f_low (Hz) at 720 in/s", "f_high (Hz) at 720 in/s"]].tolist()
    [2.4, 3.6]
    """
    lam = check.positive_array("wavelengths", np.atleast_1d(wavelengths)).ravel()
    v = check.positive_array("speeds", np.atleast_1d(speeds)).ravel()
    w = check.in_range("rel_width", rel_width, 0.0, 1.0)
    if w == 0:
        raise ValueError("rel_width must be in (0, 1), got 0.0")
    n_u, n_label = _spatial_unit_factor(spatial_frequency_unit)
    lam_u = _unit_factor("wavelength_unit", wavelength_unit)
    index = pd.Index([_display(x / lam_u) for x in lam], name=f"wavelength ({wavelength_unit})")
    n = 1.0 / lam
    data: dict[str, np.ndarray] = {
        f"n_low ({n_label})": (1 - w) * n / n_u,
        f"n_high ({n_label})": (1 + w) * n / n_u,
        f"n_centre ({n_label})": n / n_u,
    }
    for s in v:
        label = _speed_label(s, speed_unit)
        data[f"f_low (Hz) at {label}"] = np.round((1 - w) * s * n, 12)
        data[f"f_high (Hz) at {label}"] = np.round((1 + w) * s * n, 12)
    return pd.DataFrame(data, index=index)


# ---------------------------------------------------------------------------------------
# 2. Spatial-frequency responses
# ---------------------------------------------------------------------------------------
class SpatialFrequencyResponse(ct.FrequencyResponseData):
    """A :class:`control.FrequencyResponseData` evaluated along a road.

    ``omega = 2 pi v n`` (rad/s) for the spatial frequencies ``n`` (cycles/m, ascending)
    at speed ``v``. Everything python-control does with an FRD works; in addition:

    Parameters
    ----------
    response : array_like
        Complex response, ``(outputs, inputs, len(n))`` as for
        ``control.FrequencyResponseData``.
    spatial_frequencies : array_like
        ``n`` (cycles/m), ascending.
    speed : float
        ``v`` (m/s).
    **kwargs
        Passed to ``control.FrequencyResponseData`` (``inputs``, ``outputs``, ``name``...).

    Attributes
    ----------
    spatial_frequencies : numpy.ndarray
        ``n`` (cycles/m), ascending.
    wavelengths : numpy.ndarray
        ``1 / n`` (m).
    speed : float
        ``v`` (m/s).
    frequencies : numpy.ndarray
        ``v n`` (Hz).

    :meth:`plot` draws it as python-control does, with the wavelength on a top axis
    (:func:`vbictl.plotting.spatial_response_plot`).

    Examples
    --------
    >>> from vbictl import GoldenCar
    >>> h = spatial_frequency_response(GoldenCar(), [0.1, 0.5], speed=20.0)
    >>> h.wavelengths.tolist(), h.frequencies.tolist(), h.omega.round(2).tolist()
    ([10.0, 2.0], [2.0, 10.0], [12.57, 62.83])
    """

    def __init__(self, response: ct.FrequencyResponseData, spatial_frequencies: np.ndarray,
                 speed: float, **kwargs):
        n = np.asarray(spatial_frequencies, dtype=float)
        super().__init__(response, 2 * np.pi * speed * n, **kwargs)
        self.spatial_frequencies = n
        self.wavelengths = 1.0 / n
        self.speed = float(speed)

    @property
    def frequencies(self) -> np.ndarray:
        """Temporal frequencies ``v n`` (Hz)."""
        return self.speed * self.spatial_frequencies

    def plot(self, plot_type: Literal["bode", "nyquist"] | None = None, *args, **kwargs):
        """python-control's plot of the response -- every ``FrequencyResponseData.plot``
        keyword, ``plot_type="nyquist"`` too -- with the wavelength on a top axis
        (``xaxis="wavelength"`` puts it at the bottom); see
        :func:`vbictl.plotting.spatial_response_plot`."""
        from .plotting import spatial_response_plot

        return spatial_response_plot(self, plot_type, *args, **kwargs)


def _rate_partner(label: str) -> str:
    # "zc" -> "zc_dot", "zc[1]" -> "zc_dot[1]", "r" -> "r_dot".
    match = re.fullmatch(r"(.*?)(\[\d+\])?", label)
    return f"{match.group(1)}_dot{match.group(2) or ''}"


def _signal_index(sys, names, kind: str) -> list[int]:
    labels = sys.input_labels if kind == "inputs" else sys.output_labels
    if names is None:
        return list(range(len(labels)))
    if isinstance(names, (str, int, np.integer)):
        names = [names]
    out = []
    for item in names:
        if isinstance(item, (int, np.integer)) and not isinstance(item, bool):
            if not 0 <= item < len(labels):
                raise ValueError(f"{kind}: index {item} out of range 0..{len(labels) - 1}")
            out.append(int(item))
        elif isinstance(item, str):
            if item not in labels:
                raise ValueError(f"{kind}: {item!r} is not one of the system's {kind} {labels}")
            out.append(labels.index(item))
        else:
            raise TypeError(f"{kind} must be names or indices, got {item!r}")
    return out


def _elevation_of(label: str) -> str | None:
    # "zc_dot" -> "zc", "zc_dot[1]" -> "zc[1]"; None for a label that is not a rate.
    match = re.fullmatch(r"(.*?)_dot(\[\d+\])?", label)
    return None if match is None else f"{match.group(1)}{match.group(2) or ''}"


def _elevation_inputs(sys, inputs) -> list[tuple[str, int | None, int | None]]:
    """``(label, index, rate_index)`` per physical input; a rate partner is folded in.

    A rate whose elevation is not an input (a vehicle's default ``zc_dot``) is the
    elevation's derivative alone: ``index`` is None, and its elevation's name chooses it.
    """
    labels = list(sys.input_labels)
    lone = {_elevation_of(lab): k for k, lab in enumerate(labels)
            if _elevation_of(lab) is not None and _elevation_of(lab) not in labels}

    def physical(i, explicit):
        label = labels[i]
        partner = _rate_partner(label)
        if partner in labels:
            return [(label, i, labels.index(partner))]
        elevation = _elevation_of(label)
        if explicit or elevation is None:
            return [(label, i, None)]
        # With no explicit choice a rate is folded into its elevation, or stands for it.
        return [(elevation, None, i)] if elevation in lone else []

    if inputs is None:
        return [p for i in range(len(labels)) for p in physical(i, False)]
    names = [inputs] if isinstance(inputs, (str, int, np.integer)) else list(inputs)
    out = []
    for name in names:
        if isinstance(name, str) and name in lone:
            out.append((name, None, lone[name]))
        else:
            out += [p for i in _signal_index(sys, [name], "inputs") for p in physical(i, True)]
    return out


def _check_lti(sys) -> None:
    if not isinstance(sys, (ct.StateSpace, ct.TransferFunction)):
        raise TypeError("sys must be a control.StateSpace or control.TransferFunction, got "
                        f"{type(sys).__name__}")
    if sys.isdtime(strict=True):
        raise ValueError("sys must be a continuous-time system (dt = 0); got a discrete one")


def _spatial_grid(spatial_frequencies, wavelengths, default=_DEFAULT_N, num=500) -> np.ndarray:
    if spatial_frequencies is not None and wavelengths is not None:
        raise ValueError("give spatial_frequencies or wavelengths, not both")
    if wavelengths is not None:
        n = 1.0 / check.positive_array("wavelengths", np.atleast_1d(wavelengths)).ravel()
    elif spatial_frequencies is not None:
        n = check.positive_array("spatial_frequencies",
                            np.atleast_1d(spatial_frequencies)).ravel()
    else:
        n = np.geomspace(default[0], default[1], num)
    n = np.sort(n)
    if np.any(np.diff(n) == 0):
        raise ValueError("spatial_frequencies (or wavelengths) must not repeat a value")
    return n


def _physical_response(sys, omega, inputs, outputs):
    """Complex response (ny, nu, nf), input labels and output labels."""
    pairs = _elevation_inputs(sys, inputs)
    out_idx = _signal_index(sys, outputs, "outputs")
    H = np.asarray(sys(1j * omega, squeeze=False, warn_infinite=False), dtype=complex)
    H = H.reshape(sys.noutputs, sys.ninputs, omega.size)[out_idx]
    cols = []
    for _, i, j in pairs:
        h = H[:, i, :] if i is not None else 0.0
        if j is not None:
            # The rate input is d/dt of the elevation: jw times it (the H_r + jw H_rdot).
            h = h + 1j * omega * H[:, j, :]
        cols.append(h)
    resp = np.stack(cols, axis=1)
    return resp, [p[0] for p in pairs], [sys.output_labels[k] for k in out_idx]


def _combine_axles(resp, ins, n, axle_offsets):
    """Fold per-axle elevation inputs into one road input ``r``.

    Axle ``i``, ``d_i`` behind the front one, sees ``r(x - d_i)``: the same profile
    delayed by ``d_i / v``, a factor ``exp(-j 2 pi n d_i)`` at spatial frequency ``n``.
    """
    d = check.finite_array("axle_offsets", np.atleast_1d(axle_offsets), ndim=1)
    if d.size != len(ins):
        raise ValueError(f"axle_offsets needs one distance per elevation input {ins}, "
                         f"got {d.size}")
    delay = np.exp(-2j * np.pi * np.outer(d, n))  # (axles, n)
    return np.sum(resp * delay[None], axis=1, keepdims=True), ["r"]


def spatial_frequency_response(sys: ct.StateSpace | ct.TransferFunction,
                               spatial_frequencies: ArrayLike | None = None, *, speed: float,
                               inputs: str | int | Sequence[str | int] | None = None,
                               outputs: str | int | Sequence[str | int] | None = None,
                               wavelengths: ArrayLike | None = None,
                               axle_offsets: ArrayLike | None = None, name: str | None = None
                               ) -> SpatialFrequencyResponse:
    """Frequency response of a system driven by a road profile, against spatial frequency.

    The system is evaluated at ``omega = 2 pi v n``. An input ``x`` that has a rate partner
    ``x_dot`` among the system's inputs (``zc``/``zc_dot`` of a vehicle made with
    ``inputs=("zc", "zc_dot")``, ``r``/``r_dot`` of the coupled system, ``zc[i]``/
    ``zc_dot[i]`` per axle) is the *elevation* of one signal and its time derivative, so
    the physical response from the elevation is ``H_x + j omega H_x_dot``; the returned
    system has the single input ``x``. A rate ``x_dot`` without its elevation (a vehicle's
    default input ``zc_dot``) gives ``j omega H_x_dot``, also as input ``x``.

    Parameters
    ----------
    sys : control.StateSpace or control.TransferFunction
        Continuous-time system.
    spatial_frequencies : array_like, optional
        ``n`` (cycles/m), > 0, in any order; returned ascending. Default 500 points
        log-spaced from 0.01 to 10 cycles/m (wavelengths 100 m to 0.1 m).
    speed : float
        Vehicle speed (m/s), > 0.
    inputs : str, int or list, optional
        Inputs to keep (names or indices); a name with a ``_dot`` partner is folded with it,
        the name of a lone rate's elevation (``"zc"``) gives its response per elevation,
        and a rate named explicitly (``"zc_dot"``) stays a rate.
        Default: all inputs, each rate folded into (or standing for) its elevation.
    outputs : str, int or list, optional
        Outputs to keep. Default: all.
    wavelengths : array_like, optional
        Alternative to ``spatial_frequencies``: ``n = 1 / wavelengths`` (m).
    axle_offsets : array_like, optional
        Distances (m, >= 0 behind the first) of the axles whose elevation inputs are kept
        (one per input after folding, e.g. ``vehicle.axle_offsets``). They then ride one
        road: the inputs are summed with the delays ``exp(-j 2 pi n d_i)`` into a single
        input ``r`` -- the wheelbase filter.
    name : str, optional
        Name of the returned FRD (default: the system's name).

    Returns
    -------
    SpatialFrequencyResponse
        A :class:`control.FrequencyResponseData` with ``spatial_frequencies``,
        ``wavelengths`` and ``speed``.

    Examples
    --------
    A sprung mass at its natural frequency: with 5 % damping the transmissibility of
    elevation to body displacement is about ``sqrt(1 + (2 zeta)^2) / (2 zeta) = 10.05``.

    >>> import control as ct
    >>> from vbictl import SprungMass
    >>> truck = SprungMass.from_frequency(1000.0, 2.0, 0.05, inputs=("zc", "zc_dot"))
    >>> body = ct.ss(truck.A, truck.B, [[1.0, 0.0]], 0, inputs=truck.input_labels,
    ...              outputs=["z"])
    >>> resp = spatial_frequency_response(body, [2.0 / 20.0], speed=20.0)   # f = v n = 2 Hz
    >>> resp.input_labels, round(float(abs(resp.complex[0])), 2)
    (['zc'], 10.05)
    >>> float(resp.wavelengths[0]), float(resp.frequencies[0])
    (10.0, 2.0)
    """
    _check_lti(sys)
    v = check.positive("speed", speed)
    n = _spatial_grid(spatial_frequencies, wavelengths)
    omega = 2 * np.pi * v * n
    resp, ins, outs = _physical_response(sys, omega, inputs, outputs)
    if axle_offsets is not None:
        resp, ins = _combine_axles(resp, ins, n, axle_offsets)
    return SpatialFrequencyResponse(resp, n, v, inputs=ins, outputs=outs,
                                    name=name if name is not None else sys.name)


def _golden_car_deflection() -> ct.StateSpace:

    car = GoldenCar(name="golden_car")
    # Suspension deflection zu - zs (in the rate form's states zu_rel - zs_rel: the road
    # translation cancels); driven by the profile *slope* instead of elevation its
    # states become rates over V, so x3 - x1 of Sayers' slope-input model is
    # (zu' - zs') / V, and its gain per unit slope equals this deflection's gain per unit
    # elevation (the d/dx of both sides cancel).
    C = np.array([[-1.0, 0.0, 1.0, 0.0]])
    return ct.ss(car.A, car.B, C, np.zeros((1, car.ninputs)), inputs=car.input_labels,
                 outputs=["rectified_slope"], name="golden_car")


def spatial_responses(data: SpatialFrequencyResponse | ct.StateSpace | ct.TransferFunction
                      | Sequence, *, speed: float | None = None,
                      spatial_frequencies: ArrayLike | None = None,
                      inputs: str | int | Sequence[str | int] | None = None,
                      outputs: str | int | Sequence[str | int] | None = None
                      ) -> list[SpatialFrequencyResponse]:
    """The responses a figure of ``data`` draws: each result as it is, each system evaluated
    at ``speed`` by :func:`spatial_frequency_response`.

    This is the computing half of :func:`vbictl.plotting.spatial_bode_plot` given systems:
    the plotting module takes results and computes nothing, so it hands its input here.
    Part of the package's interface, not of ``vbictl``'s namespace.

    Parameters
    ----------
    data : SpatialFrequencyResponse, StateSpace, TransferFunction or list of them
    speed : float, optional
        Vehicle speed (m/s), > 0, at which systems are evaluated (required for them).
    spatial_frequencies, inputs, outputs
        For systems, as in :func:`spatial_frequency_response`.

    Returns
    -------
    list of SpatialFrequencyResponse

    Examples
    --------
    >>> import vbictl as vb
    >>> car = vb.SprungMass.from_frequency(2e4, 3.0, 0.2)
    >>> both = [car, vb.vehicle_force_response(car, 10.0)]
    >>> [r.speed for r in vb.frequency.spatial_responses(both, speed=20.0, outputs="road_force")]
    [20.0, 10.0]
    """
    items = data if isinstance(data, (list, tuple)) else [data]
    out = []
    for item in items:
        if isinstance(item, SpatialFrequencyResponse):
            out.append(item)
        elif isinstance(item, (ct.StateSpace, ct.TransferFunction)):
            if speed is None:
                raise ValueError("speed (m/s) is required to plot a system against wavelength")
            out.append(spatial_frequency_response(item, spatial_frequencies, speed=speed,
                                                  inputs=inputs, outputs=outputs))
        else:
            raise TypeError("data must be a SpatialFrequencyResponse (from "
                            "vbictl.spatial_frequency_response), a StateSpace/TransferFunction "
                            f"with speed=..., or a list of them; got {type(item).__name__}")
    return out


def iri_gain(wavelength: ArrayLike, *, moving_average: float = 0.0):
    """The golden car's IRI response curve: rectified-slope gain per unit profile slope.

    For a sinusoidal profile of wavelength ``lambda`` the IRI's rectified-slope signal
    ``x3 - x1`` (suspension deflection rate over the speed, in slope units; Sayers 1995)
    has amplitude ``iri_gain(lambda)`` times the amplitude of the profile slope, at the
    IRI speed of 80 km/h.

    Parameters
    ----------
    wavelength : float or array_like
        Profile wavelength (m), > 0.
    moving_average : float, optional
        Base length (m) of the moving-average prefilter to include, >= 0. The IRI
        algorithm smooths with 0.25 m (ASTM E1926), whose gain is ``sinc(b / lambda)``;
        default 0, the car alone (Sayers' published response curve).

    Returns
    -------
    float or numpy.ndarray
        Gain (dimensionless, slope per slope).

    Notes
    -----
    ``x3 - x1`` per unit slope equals the deflection ``zu - zs`` per unit elevation,
    ``|H(j 2 pi V / lambda)|`` of :class:`vbictl.GoldenCar` at ``V = 80 km/h``. The curve
    peaks at 1.676 near 2.29 m (wheel hop) and 1.538 near 15.8 m (body bounce), the two
    humps of Sayers' "IRI response" figure (1.68 near 2.3 m, 1.54 near 15.4 m; the body
    peak is broad, so its location is the softer number); the mean IRI of a sinusoid is
    ``(2 / pi) * slope amplitude * iri_gain``.

    Examples
    --------
    >>> round(iri_gain(2.29), 3), round(iri_gain(15.8), 3)
    (1.676, 1.538)
    >>> round(iri_gain(1000.0), 3)       # very long waves: the car follows the road
    0.0
    """
    lam = check.positive_array("wavelength", wavelength)
    b = check.nonnegative("moving_average", moving_average)
    sys = _golden_car_deflection()
    flat = np.atleast_1d(lam).ravel()
    omega = 2 * np.pi * (80 * kmh) / flat
    resp, _, _ = _physical_response(sys, omega, ["zc"], None)
    gain = np.abs(resp[0, 0]) * np.abs(np.sinc(b / flat))
    return _result(gain.reshape(np.shape(lam)))


def _contact_force_system(vehicle) -> ct.StateSpace:
    na = vehicle.n_axles
    # The (compressive) tyre contact force is static - road_force (DESIGN.md 2): its
    # dynamic part is -road_force.
    sign = np.ones((vehicle.noutputs, 1))
    sign[:na] = -1.0
    return ct.ss(vehicle.A, vehicle.B, sign * vehicle.C, sign * vehicle.D,
                 inputs=vehicle.input_labels,
                 outputs=indexed("contact_force", na) + vehicle.output_labels[na:],
                 name=vehicle.name)


def vehicle_force_response(vehicle: Vehicle, speed: float,
                           spatial_frequencies: ArrayLike | None = None, *,
                           wavelengths: ArrayLike | None = None) -> SpatialFrequencyResponse:
    """Rigid-road contact force per unit profile elevation, against spatial frequency.

    Parameters
    ----------
    vehicle : vbictl.Vehicle
        Any vehicle model.
    speed : float
        (m/s), > 0.
    spatial_frequencies, wavelengths : array_like, optional
        As in :func:`spatial_frequency_response`.

    Returns
    -------
    SpatialFrequencyResponse
        Input ``zc`` (or ``zc[i]`` per axle, elevation with its rate folded in),
        output ``contact_force`` (or ``contact_force[i]``): the dynamic part of the
        compressive tyre force, ``-road_force`` (N/m).

    Examples
    --------
    At long wavelengths the mass rides the road, so the force is its inertia
    ``m omega^2`` per metre of elevation:

    >>> import numpy as np
    >>> from vbictl import SprungMass
    >>> truck = SprungMass.from_frequency(1000.0, 3.0, 0.1)
    >>> h = vehicle_force_response(truck, 20.0, [1e-3])              # 0.02 Hz
    >>> round(float(abs(h.complex[0])) / (1000.0 * (2 * np.pi * 0.02) ** 2), 3)
    1.0
    """
    sys = _contact_force_system(vehicle)
    outs = [lab for lab in sys.output_labels if lab.startswith("contact_force")]
    return spatial_frequency_response(sys, spatial_frequencies, speed=speed, outputs=outs,
                                      wavelengths=wavelengths, name="contact_force")


def bridge_receptance(bridge: Bridge, position: float | None = None, omega: ArrayLike | None = None,
                      *, at: float | None = None) -> ct.FrequencyResponseData:
    """Deflection per unit point force, from the bridge's modal model.

    A point force ``P`` (upward, N) at span coordinate ``position`` gives modal forces
    ``Q_j = phi_j(position) P``; the deflection at ``at`` is ``sum_j phi_j(at) q_j``, so
    ``H(j omega) = sum_j phi_j(position) phi_j(at) / (K_j - omega^2 M_j + j omega C_j)``.

    Parameters
    ----------
    bridge : vbictl.Bridge
        Any bridge model.
    position : float, optional
        Span coordinate of the force (m), in ``[0, L]``; default midspan.
    omega : array_like, optional
        Frequencies (rad/s). Default: python-control's default range for the system.
    at : float, optional
        Span coordinate of the deflection (m), in ``[0, L]``; default midspan.

    Returns
    -------
    control.FrequencyResponseData
        Input ``force``, output ``deflection`` (m/N).

    Examples
    --------
    At zero frequency the receptance is the static flexibility ``2 L^3 / (pi^4 EI)`` of one
    mode at midspan.

    >>> import numpy as np
    >>> from vbictl import SimplySupportedBeam
    >>> b = SimplySupportedBeam(20.0, 1e9, 5e3)
    >>> h = bridge_receptance(b, omega=[1e-6])
    >>> bool(np.isclose(abs(h.complex), 2 * 20.0**3 / (np.pi**4 * 1e9)))
    True
    """
    L = bridge.length
    pos = L / 2 if position is None else check.in_range("position", position, 0.0, L,
                                                       closed_high=True)
    out = L / 2 if at is None else check.in_range("at", at, 0.0, L, closed_high=True)
    n = bridge.n_modes
    B = bridge.B @ bridge.mode_shapes(pos).reshape(n, 1)
    C = np.hstack([bridge.mode_shapes(out).reshape(1, n), np.zeros((1, n))])
    sys = ct.ss(bridge.A, B, C, 0, inputs=["force"], outputs=["deflection"],
                states=bridge.state_labels, name="receptance")
    if omega is None:
        return ct.frequency_response(sys)
    w = check.positive_array("omega", np.atleast_1d(omega)).ravel()
    return ct.frequency_response(sys, np.sort(w))


# ---------------------------------------------------------------------------------------
# 4. PSD propagation
# ---------------------------------------------------------------------------------------
class ResponsePSD:
    """Output PSDs and RMS values of a linear system driven by a random road profile.

    Attributes
    ----------
    spatial_frequencies : numpy.ndarray
        ``n`` (cycles/m), ascending.
    frequencies : numpy.ndarray
        ``f = v n`` (Hz).
    input_psd : numpy.ndarray
        Profile elevation PSD in time, ``G(f) = Gd(f / v) / v`` (m^2/Hz), one-sided.
    psd : numpy.ndarray
        Output PSDs, shape ``(n_outputs, n_frequencies)``, one-sided, per Hz
        (output unit squared per Hz).
    rms : pandas.Series
        RMS of each output over the band, ``sqrt(integral psd df)``, indexed by output.
    output_labels : list of str
    input_label : str
    speed : float
        (m/s).

    Examples
    --------
    >>> import control as ct
    >>> unit = ct.ss([], [], [], [[1.0]], inputs=["r"], outputs=["y"])
    >>> res = response_psd(unit, lambda n: 1e-4 * n**0, 10.0, spatial_frequencies=(0.1, 1.1))
    >>> round(float(res.rms["y"]) ** 2, 6), res.to_pandas().shape
    (0.0001, (4000, 3))
    """

    def __init__(self, spatial_frequencies: np.ndarray, speed: float, input_psd: np.ndarray,
                 psd: np.ndarray, output_labels: list[str], input_label: str):
        self.spatial_frequencies = spatial_frequencies
        self.speed = speed
        self.frequencies = speed * spatial_frequencies
        self.input_psd = input_psd
        self.psd = psd
        self.output_labels = list(output_labels)
        self.input_label = input_label
        ms = np.trapezoid(psd, self.frequencies, axis=-1)
        self.rms = pd.Series(np.sqrt(ms), index=self.output_labels, name="rms")

    def __repr__(self) -> str:
        rms = ", ".join(f"{k}={v:.4g}" for k, v in self.rms.items())
        return (f"<ResponsePSD at {self.speed:g} m/s, {self.frequencies[0]:.3g}-"
                f"{self.frequencies[-1]:.3g} Hz: rms {rms}>")

    def to_pandas(self) -> pd.DataFrame:
        """PSDs as a DataFrame indexed by frequency (Hz)."""
        data = {"spatial_frequency (cycles/m)": self.spatial_frequencies,
                f"{self.input_label} (m^2/Hz)": self.input_psd}
        data.update({f"{lab} (per Hz)": row for lab, row in zip(self.output_labels, self.psd)})
        return pd.DataFrame(data, index=pd.Index(self.frequencies, name="frequency (Hz)"))

    def plot(self, **kwargs):
        """Output PSDs against frequency; see :func:`vbictl.plotting.response_psd_plot`."""
        from .plotting import response_psd_plot

        return response_psd_plot(self, **kwargs)


def _profile_psd_function(profile_psd, waviness: float) -> tuple[Callable, tuple | None]:
    """``Gd(n)`` as a function and the band where it is defined (None: everywhere)."""
    if isinstance(profile_psd, str):

        gd0 = iso8608_gd0(profile_psd, which="mean")
        return (lambda n: iso8608_psd(n, gd0, waviness=waviness)), None
    if callable(profile_psd):
        return profile_psd, None
    if hasattr(profile_psd, "n") and hasattr(profile_psd, "psd"):
        quantity = getattr(profile_psd, "quantity", "elevation")
        if quantity != "elevation":  # a slope spectrum (m) taken as Gd(n) (m^3): 4x the force
            raise ValueError(f"profile_psd must be an elevation spectrum Gd(n) (m^3), got a "
                             f"{quantity} spectrum; use profile_psd(profile) with its default "
                             "quantity='elevation'")
        n_meas, g_meas = profile_psd.n, profile_psd.psd
    elif isinstance(profile_psd, (tuple, list)) and len(profile_psd) == 2:
        n_meas, g_meas = profile_psd
    else:
        raise TypeError("profile_psd must be a callable Gd(n), an ISO 8608 class letter "
                        "('A'..'H'), a Welch PSD result with .n and .psd, or an (n, psd) pair; "
                        f"got {type(profile_psd).__name__}")
    n_meas = check.finite_array("profile_psd n", n_meas, ndim=1, min_size=2)
    g_meas = check.finite_array("profile_psd psd", g_meas, ndim=1, min_size=2)
    if n_meas.shape != g_meas.shape:
        raise ValueError(f"profile_psd: n and psd differ in length ({n_meas.size} vs "
                         f"{g_meas.size})")
    keep = n_meas > 0  # the DC bin of a Welch estimate carries no wavelength
    n_meas, g_meas = n_meas[keep], g_meas[keep]
    if np.any(np.diff(n_meas) <= 0) or np.any(g_meas < 0):
        raise ValueError("profile_psd: n must increase and psd must be >= 0")
    # Log-log interpolation between the measured bins: PSDs are straight on log axes.
    log_n, log_g = np.log(n_meas), np.log(np.maximum(g_meas, np.finfo(float).tiny))

    def interp(n):
        return np.exp(np.interp(np.log(n), log_n, log_g))

    return interp, (float(n_meas[0]), float(n_meas[-1]))


def response_psd(sys: ct.StateSpace | ct.TransferFunction,
                 profile_psd: PSDLike, speed: float,
                 *, inputs: str | int | Sequence[str | int] | None = None,
                 outputs: str | int | Sequence[str | int] | None = None,
                 spatial_frequencies: ArrayLike | tuple[float, float] | None = None,
                 waviness: float = 2.0, axle_offsets: ArrayLike | None = None, num: int = 4000
                 ) -> ResponsePSD:
    """Propagate a road-profile PSD through a linear system at a speed.

    With the profile's one-sided displacement PSD ``Gd(n)`` (m^3, per cycles/m), the
    elevation seen in time has ``G(f) = Gd(f / v) / v`` (m^2/Hz) and each output has
    ``Gy(f) = |H(j 2 pi f)|^2 G(f)``, with ``H`` the response from elevation (a rate
    input folded in as in :func:`spatial_frequency_response`). The RMS is
    ``sqrt(integral Gy df)`` over the band (trapezoidal rule).

    Parameters
    ----------
    sys : control.StateSpace or control.TransferFunction
        With one elevation input (after folding ``x``/``x_dot`` pairs) or an ``inputs``
        choice naming one.
    profile_psd : callable, str, PSD result or (n, psd)
        ``Gd(n)`` (m^3): a function of ``n`` (cycles/m); an ISO 8608 class letter
        (``"A"``..``"H"``, mean ``Gd(n0)`` with ``waviness``); a Welch PSD result with
        ``.n`` and ``.psd`` or a pair of arrays (interpolated log-log, used only within
        its measured band).
    speed : float
        (m/s), > 0.
    inputs, outputs : optional
        As in :func:`spatial_frequency_response`.
    spatial_frequencies : array_like or (n_low, n_high), optional
        Integration grid (cycles/m); a pair is a band, log-spaced with ``num`` points.
        Default: the ISO 8608 band 0.011-2.83 cycles/m for a function or class, the
        measured band for measured data.
    waviness : float, optional
        ISO 8608 waviness ``w`` for a class letter (default 2).
    axle_offsets : array_like, optional
        For a system with one elevation input per axle: the axles' distances behind the
        first (m); all axles then ride the same profile with their delays (see
        :func:`spatial_frequency_response`), so no cross-spectra are needed.
    num : int, optional
        Points of the default grid (default 4000).

    Returns
    -------
    ResponsePSD

    Examples
    --------
    A white slope (``Gd = c / n^2``) through a unit gain: the RMS elevation over a band.

    >>> import control as ct
    >>> unit = ct.ss([], [], [], [[1.0]], inputs=["r"], outputs=["y"])
    >>> res = response_psd(unit, lambda n: 1e-6 / n**2, 10.0, spatial_frequencies=(0.1, 1.0))
    >>> round(float(res.rms["y"]) ** 2 / (1e-6 * (1 / 0.1 - 1 / 1.0)), 4)
    1.0
    """
    _check_lti(sys)
    v = check.positive("speed", speed)
    check.positive("waviness", waviness)
    num = check.positive_int("num", num)
    gd, band = _profile_psd_function(profile_psd, waviness)
    if spatial_frequencies is None:
        lo, hi = band if band is not None else ISO8608_BAND
        n = np.geomspace(lo, hi, num)
    elif np.ndim(spatial_frequencies) == 1 and len(spatial_frequencies) == 2:
        lo, hi = (check.positive("spatial_frequencies[0]", spatial_frequencies[0]),
                  check.positive("spatial_frequencies[1]", spatial_frequencies[1]))
        if hi <= lo:
            raise ValueError(f"spatial_frequencies band must have n_low < n_high, got {lo}, {hi}")
        n = np.geomspace(lo, hi, num)
    else:
        n = _spatial_grid(spatial_frequencies, None)
    if band is not None and (n[0] < band[0] * (1 - 1e-9) or n[-1] > band[1] * (1 + 1e-9)):
        raise ValueError(f"spatial_frequencies must lie within the measured PSD's band "
                         f"[{band[0]:.4g}, {band[1]:.4g}] cycles/m; got [{n[0]:.4g}, "
                         f"{n[-1]:.4g}]")
    resp, ins, outs = _physical_response(sys, 2 * np.pi * v * n, inputs, outputs)
    if axle_offsets is not None:
        resp, ins = _combine_axles(resp, ins, n, axle_offsets)
    if len(ins) != 1:
        raise ValueError(f"response_psd needs one elevation input; the system has {ins}. "
                         "Choose one with inputs=..., or give axle_offsets=... for axles "
                         "riding the same road")
    g_n = np.asarray(gd(n), dtype=float)
    if g_n.shape != n.shape or np.any(~np.isfinite(g_n)) or np.any(g_n < 0):
        raise ValueError("profile_psd must give finite values >= 0 of the same shape as n")
    g_f = g_n / v
    psd = np.abs(resp[:, 0, :]) ** 2 * g_f
    return ResponsePSD(n, v, g_f, psd, outs, ins[0])


def rms_contact_force(vehicle: Vehicle,
                      road_class: PSDLike,
                      speed: float, *, waviness: float = 2.0,
                      spatial_frequencies: ArrayLike | tuple[float, float] | None = None) -> float:
    """RMS of the dynamic contact force (N) of a vehicle on a random rigid road.

    Parameters
    ----------
    vehicle : vbictl.Vehicle
        Any vehicle; several axles ride the same profile, each delayed by its offset.
    road_class : str, callable, PSD result or (n, psd)
        ISO 8608 class letter or any ``profile_psd`` accepted by :func:`response_psd`.
    speed : float
        (m/s), > 0.
    waviness : float, optional
        ISO 8608 waviness for a class letter.
    spatial_frequencies : optional
        Integration grid or band (default the ISO 8608 band 0.011-2.83 cycles/m).

    Returns
    -------
    float or numpy.ndarray
        RMS dynamic contact force (N); one per axle for several axles.

    Examples
    --------
    Class C's mean ``Gd(0.1) = 256e-6 m^3`` (ISO 8608), written out as a function:

    >>> from vbictl import SprungMass
    >>> from vbictl.units import slinch, lbf, inch
    >>> truck = SprungMass.from_damping_ratio(200 * slinch, 80852 * lbf / inch, 0.2)
    >>> f = rms_contact_force(truck, lambda n: 256e-6 * (n / 0.1) ** -2.0, 720 * inch)
    >>> round(f / truck.weight, 3)            # fraction of the static load
    0.416
    """
    sys = _contact_force_system(vehicle)
    forces = [lab for lab in sys.output_labels if lab.startswith("contact_force")]
    res = response_psd(sys, road_class, speed, outputs=forces, waviness=waviness,
                       spatial_frequencies=spatial_frequencies,
                       axle_offsets=vehicle.axle_offsets if vehicle.n_axles > 1 else None)
    rms = res.rms.to_numpy()
    return float(rms[0]) if rms.size == 1 else rms


# ---------------------------------------------------------------------------------------
# 5. The coupled system with the vehicle held at one position
# ---------------------------------------------------------------------------------------
def _linearized_at(bridge, vehicle, position, speed, bridge_start, name):

    sys = interconnect(bridge, vehicle, speed, bridge_start=bridge_start)
    # interconnect puts the front axle at station v t, span coordinate v t - bridge_start.
    t = (bridge_start + position) / speed
    return ct.linearize(sys, np.zeros(sys.nstates), np.zeros(sys.ninputs), t=t,
                        copy_names=True, name=name)


def frozen_system(bridge: Bridge, vehicle: Vehicle, position: float, *, speed: float | None = None,
                  bridge_start: float = 0.0, convective: bool = True, name: str = "frozen"
                  ) -> ct.StateSpace:
    """The coupled vehicle-bridge system with the vehicle held at one span position.

    :func:`vbictl.interconnect` is time-varying only through the axle positions; holding
    them at ``position`` and linearising (:func:`control.linearize` at
    ``t = (bridge_start + position) / speed``) gives a linear time-invariant system
    whose poles are the coupled system's instantaneous modes.

    Parameters
    ----------
    bridge : vbictl.Bridge
    vehicle : vbictl.Vehicle
    position : float
        Span coordinate of the front axle (m); off the span ``[0, L]`` the two systems
        are uncoupled.
    speed : float, optional
        Vehicle speed (m/s), > 0; required when ``convective=True``.
    bridge_start : float, optional
        Station of the first support (m), as in :func:`vbictl.interconnect`.
    convective : bool, optional
        Keep the convective term ``v phi_j'(s) q_j`` of the contact-point rate
        ``zc_dot = r_dot + sum_j (v phi_j' q_j + phi_j q_dot_j)`` (default, see Notes).
    name : str, optional
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``r``, ``r_dot``; outputs ``deflection``, ``contact_force``,
        ``vehicle_acceleration``; the interconnected system's state names
        (``bridge_eta[j]``, ..., ``vehicle_z``, ...). Outputs are deviations from the
        static state (the weight is a constant offset the linearisation drops).

    Notes
    -----
    With ``convective=True`` (default) the system is the exact instantaneous
    linearisation of the moving system: the damper and tyre feel the bridge slope
    swept under the wheel, ``v phi'(s) q``. That term is not conservative, couples
    the vehicle to the bridge even where ``phi(s) = 0`` (one way: a support feeds the
    vehicle but takes no modal force), scales with ``v / L`` and vanishes where
    ``phi'(s) = 0`` (midspan for the first mode of a simple beam). With
    ``convective=False`` the vehicle is *parked*: it sees only the deflection and its
    time rate at a fixed point, the classical "frozen" eigenproblem, independent of
    speed. The coupled equations are affine in ``v`` at fixed ``s``, so the parked
    system is computed exactly from two linearisations (at ``v`` and ``2 v``:
    ``2 A(v) - A(2 v)``).

    Examples
    --------
    At midspan the 3 Hz vehicle and the 4 Hz bridge push each other apart:

    >>> import numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> car = vb.SprungMass.from_frequency(2e3, 3.0, 0.1)
    >>> sys = frozen_system(b, car, 12.5, speed=20.0)
    >>> sys.state_labels
    ['bridge_eta[0]', 'bridge_eta_dot[0]', 'vehicle_z', 'vehicle_z_dot']
    >>> np.round(np.sort(np.abs(sys.poles())) / (2 * np.pi), 2)
    array([2.9 , 2.9 , 4.14, 4.14])
    """
    position = check.real("position", position)
    bridge_start = check.real("bridge_start", bridge_start)
    if not isinstance(convective, (bool, np.bool_)):
        raise TypeError(f"convective must be True or False, got {convective!r}")
    if speed is None:
        if convective:
            raise ValueError("speed (m/s, > 0) is required when convective=True")
        speed = 1.0  # a parked vehicle's system does not depend on it
    speed = check.positive("speed", speed)
    lin = _linearized_at(bridge, vehicle, position, speed, bridge_start, name)
    if convective:
        return lin
    twice = _linearized_at(bridge, vehicle, position, 2 * speed, bridge_start, name)
    A, B, C, D = (2 * a - b for a, b in zip((lin.A, lin.B, lin.C, lin.D),
                                             (twice.A, twice.B, twice.C, twice.D)))
    return ct.ss(A, B, C, D, inputs=lin.input_labels, outputs=lin.output_labels,
                 states=lin.state_labels, name=name)


#: A pole whose imaginary part is within this fraction of its magnitude is real: a
#: critically damped pair (the notes' benchmark truck, zeta = 1) is a double root, which
#: ``eig`` splits by rounding into a pair ~1e-8 |p| off the real axis.
REAL_POLE_TOLERANCE = 1e-6


def _oscillatory(poles) -> np.ndarray:
    """The upper poles of the complex pairs (the rest overdamped or critically damped)."""
    return poles[poles.imag > REAL_POLE_TOLERANCE * np.abs(poles)]


def _tracked_pairs(rows) -> np.ndarray:
    """The oscillatory poles of each position, ``(positions, modes)``, a mode a column.

    Column ``k`` follows one pair by continuity: each position's poles are assigned to
    the columns' last values by least total distance (the Hungarian assignment of
    :func:`scipy.optimize.linear_sum_assignment`); poles left over, more than there are
    columns (a pair overdamped at the positions before), start columns of their own, and a
    column no pole is assigned to is NaN there (its pair overdamped). Ranking the pairs
    at each position instead renumbered them where one pair was overdamped: the bridge's
    frequency then moved from column 1 to column 0. The columns are in ascending frequency
    where they first appear.
    """
    from scipy.optimize import linear_sum_assignment

    columns: list[list] = []  # per column, (position, pole) of its values
    for i, poles in enumerate(rows):
        last = np.array([c[-1][1] for c in columns], dtype=complex)
        taken = set()
        if last.size and poles.size:
            r, c = linear_sum_assignment(np.abs(poles[:, None] - last[None, :]))
            for pi, ci in zip(r, c):
                columns[ci].append((i, poles[pi]))
                taken.add(pi)
        new = [p for k, p in enumerate(poles) if k not in taken]
        columns += [[(i, p)] for p in sorted(new, key=abs)]
    columns.sort(key=lambda c: (c[0][0], abs(c[0][1])))
    out = np.full((len(rows), len(columns)), np.nan, dtype=complex)
    for k, c in enumerate(columns):
        for i, p in c:
            out[i, k] = p
    return out


def frequencies_along_span(bridge: Bridge, vehicle: Vehicle, positions: ArrayLike | None = None, *,
                           speed: float | None = None, bridge_start: float = 0.0,
                           convective: bool = True) -> pd.DataFrame:
    """Coupled natural frequencies and damping ratios as the vehicle crosses.

    The poles of :func:`frozen_system` at each position, as python-control's
    :func:`control.damp` reports them: natural frequency ``|p| / (2 pi)`` and damping
    ratio ``-Re(p) / |p|`` of each complex pair. A column is one pair followed by
    continuity from position to position (the nearest poles), numbered in ascending
    frequency where it first appears, so that ``frequency[k]`` stays one mode across the
    span even where another pair is overdamped; a pole within
    :data:`REAL_POLE_TOLERANCE` of the real axis (a critically damped vehicle) is real.

    Parameters
    ----------
    bridge, vehicle
        The models.
    positions : array_like, optional
        Span coordinates of the front axle (m). Default 21 points over ``[0, L]``.
    speed, bridge_start, convective
        As in :func:`frozen_system`.

    Returns
    -------
    pandas.DataFrame
        Index ``"position (m)"``; columns ``"frequency[k] (Hz)"`` and
        ``"damping_ratio[k]"`` for ``k = 0, 1, ...`` (NaN where the column's pair is
        overdamped).

    Examples
    --------
    A heavy vehicle lowers the bridge's frequency most at midspan:

    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> truck = vb.SprungMass.from_frequency(2e4, 5.0, 0.1)
    >>> df = frequencies_along_span(b, truck, [0.0, 12.5, 25.0], speed=20.0)
    >>> df["frequency[0] (Hz)"].round(2).tolist()
    [4.0, 2.84, 4.0]
    """
    L = bridge.length
    pos = (np.linspace(0.0, L, 21) if positions is None
           else check.finite_array("positions", np.atleast_1d(positions), ndim=1, min_size=1))
    pairs = _tracked_pairs([_oscillatory(frozen_system(
        bridge, vehicle, float(s), speed=speed, bridge_start=bridge_start,
        convective=convective).poles()) for s in pos])
    wn = np.abs(pairs)  # NaN where a column's pair is overdamped
    data = {}
    for k in range(pairs.shape[1]):
        data[f"frequency[{k}] (Hz)"] = wn[:, k] / (2 * np.pi)
        data[f"damping_ratio[{k}]"] = 0.0 - pairs[:, k].real / wn[:, k]  # no -0.0 if undamped
    return pd.DataFrame(data, index=pd.Index(pos, name="position (m)"))
