"""Decoupled, multi-event and traffic methods (study notes, "Simplification of contact force").

* :func:`decoupled_response` -- the notes' simplification: the vehicle rides the
  rigid profile, its contact force is then applied to the bridge alone as a
  moving load; returned beside the coupled crossing, with the notes' table
  (vehicle-only force vs coupled force vs full model).
* :func:`moving_load_response` -- the bridge alone under moving loads of
  prescribed, time-varying magnitude (the solver behind the decoupled method).
* :func:`event_sequence` -- crossings one after another, each starting from the
  bridge state the previous one left ("a second vehicle enters the bridge just
  as the first exits").
* :func:`platoon_response` and :func:`random_traffic` -- several vehicles on
  the bridge at once, as one :class:`~vbictl.VehicleGroup`.

Everything runs on :func:`vbictl.crossing_response`; nothing here integrates the
coupled equations itself.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, NamedTuple

import numpy as np
import pandas as pd
import scipy.linalg

from . import _validation as check
from ._crossing import check_models
from .bridges import Bridge
from .metrics import _sensed_peak, _window_mask
from .simulate import (
    STEPS_PER_PERIOD_MIN,
    CrossingResponse,
    _LiftOffLog,
    crossing_response,
    default_time_step,
)
from .vehicles import Vehicle, VehicleGroup, _vehicle_list

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .bridges import StaticConvention
    from .metrics import DafSense
    from .profiles import Profile

    # annotations only: a road (none, a Profile or samples) and a window of the span
    RoadProfile = None | Profile | tuple[ArrayLike, ArrayLike]
    Window = None | str | tuple[float, float]

__all__ = [
    "DecoupledResponse",
    "MovingLoadResponse",
    "SequenceResponse",
    "Traffic",
    "decoupled_response",
    "event_sequence",
    "moving_load_response",
    "platoon_response",
    "random_traffic",
]


# --------------------------------------------------------------------------- bridge alone
@dataclass
class MovingLoadResponse:
    """The bridge alone under moving loads (see :func:`moving_load_response`).

    Attributes
    ----------
    time : ndarray (T,)
        Time (s).
    position : ndarray (T,)
        Front-axle road station (m).
    displacement : ndarray (T,) or (T, n_out)
        Deflection at the output points (m, upward positive).
    modal_states : ndarray (T, 2 n_modes)
        Modal displacements, then velocities.
    output_points : ndarray
        Span stations of ``displacement`` (m).
    """

    time: np.ndarray
    position: np.ndarray
    displacement: np.ndarray
    modal_states: np.ndarray
    output_points: np.ndarray

    @property
    def final_bridge_state(self) -> np.ndarray:
        """Modal displacements and velocities at the last time."""
        return self.modal_states[-1].copy()

    @property
    def max_displacement(self) -> float:
        """Largest deflection magnitude over time and output points (m)."""
        return float(np.max(np.abs(self.displacement)))

    def plot(self, **kwargs):
        """Deflection against time or station (see :func:`vbictl.plotting.moving_load_plot`).

        Parameters
        ----------
        **kwargs
            Keywords of :func:`vbictl.plotting.moving_load_plot` (``xaxis``, units by name,
            ``ax``, ``label``, ``title``, line properties).

        Returns
        -------
        control.ControlPlot

        Examples
        --------
        >>> import numpy as np, vbictl as vb
        >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
        >>> t = np.linspace(0.0, 25.0 / 20.0, 201)
        >>> r = vb.moving_load_response(b, t, np.full(t.size, 1e5), speed=20.0)
        >>> r.plot(deflection_unit="mm").axes[0, 0].get_ylabel()
        'deflection (mm)'
        """
        from .plotting import moving_load_plot

        return moving_load_plot(self, **kwargs)


def _modal_foh(bridge: Bridge, h: np.ndarray):
    """Exact one-step maps of every mode for a force linear over a step of length ``h``.

    For ``x = [q, q']``, ``x' = A x + b Q`` with ``Q`` linear over the step,
    ``x1 = F x0 + G0 Q0 + G1 (Q1 - Q0)``, from the exponential of the augmented
    matrix ``[[A h, b h, 0], [0, 0, 1], [0, 0, 0]]`` (the first-order-hold
    discretisation; Franklin, Powell & Workman, *Digital Control of Dynamic
    Systems*, 3rd ed., sec. 6.3.2). Returns arrays ``(len(h), n, 2, 2)`` and
    ``(len(h), n, 2)`` twice.
    """
    M, C, K = bridge.modal_mass, bridge.modal_damping, bridge.modal_stiffness
    n = M.size
    aug = np.zeros((h.size, n, 4, 4))
    hh = h[:, None]
    aug[:, :, 0, 1] = hh
    aug[:, :, 1, 0] = -K / M * hh
    aug[:, :, 1, 1] = -C / M * hh
    aug[:, :, 1, 2] = hh / M
    aug[:, :, 2, 3] = 1.0
    E = scipy.linalg.expm(aug)
    return E[..., :2, :2], E[..., :2, 2], E[..., :2, 3]


def moving_load_response(bridge: Bridge, time: ArrayLike, forces: ArrayLike, speed: float, *,
                         axle_offsets: ArrayLike = (0.0,), bridge_start: float = 0.0,
                         initial_state: ArrayLike | None = None,
                         output_points: ArrayLike | None = None, substeps: int = 4,
                         forces_left: ArrayLike | None = None) -> MovingLoadResponse:
    """The bridge alone under downward loads of given, time-varying magnitude moving at ``speed``.

    The loads ride with the vehicle's axles: axle ``i`` is at span coordinate
    ``s_i(t) = speed t - axle_offsets[i] - bridge_start`` and pushes down with
    ``forces[:, i]`` (N, e.g. a contact-force history); off the span it does
    nothing. Each mode obeys ``M q'' + C q' + K q = -sum_i phi(s_i(t)) N_i(t)``.

    Parameters
    ----------
    bridge : Bridge
    time : array_like (T,)
        Increasing times (s) where ``forces`` are given; the front axle is at
        station ``speed * time``.
    forces : array_like (T,) or (T, n_axles)
        Downward load magnitudes (N), compressive positive like
        :attr:`CrossingResponse.contact_force`.
    speed : float
        (m/s), > 0.
    axle_offsets : array_like, optional
        Distance of each axle behind the front one (m), e.g. ``vehicle.axle_offsets``.
    bridge_start : float, optional
        Station of the span's first support (m).
    initial_state : array_like, optional
        Modal displacements then velocities (``2 n_modes``); default at rest.
    output_points : array_like, optional
        Span stations of the output deflection (m); default ``bridge.output_points``.
    substeps : int, optional
        Each interval of ``time`` is split into this many equal sub-steps, >= 1.
    forces_left : array_like, optional
        The loads' left limits at each time, like ``forces``, for histories that
        jump at the given times (a damper riding a piecewise-linear profile
        does); on each interval the magnitude then runs from ``forces[k]`` to
        ``forces_left[k + 1]``. Default: ``forces`` (continuous).

    Returns
    -------
    MovingLoadResponse

    Raises
    ------
    ValueError
        For ``time`` steps coarser than 1/8 of the period of the bridge's highest
        mode (a crossing's coarsest ``dt``): the response is read at those times.

    Notes
    -----
    Accuracy: on each sub-step the modal force is taken linear between its
    exact values at the sub-step ends (the load magnitude itself is linearly
    interpolated in time between the given samples; the shape functions are
    evaluated exactly), and that linear force is integrated *exactly*
    (first-order hold). The only error is the interpolation of the force,
    second order in the sub-step: with the crossing engine's default 50 steps
    per period and ``substeps=4`` a constant moving force agrees with Fryba's
    closed form to about 2e-6 of the peak (see the tests).

    Examples
    --------
    Fryba's moving force: a constant 100 kN crossing a 25 m beam.

    >>> import numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> t = np.linspace(0.0, 25.0 / 20.0, 501)
    >>> r = moving_load_response(b, t, np.full(t.size, 1e5), speed=20.0)
    >>> round(r.max_displacement / b.static_deflection(1e5), 3)   # the model DAF at 20 m/s
    1.1
    """
    if not isinstance(bridge, Bridge):
        raise TypeError(f"bridge must be a vbictl Bridge, got {type(bridge).__name__}")
    t = check.finite_array("time", time, ndim=1, min_size=2)
    if np.any(np.diff(t) <= 0):
        raise ValueError("time must be strictly increasing")
    speed = check.positive("speed", speed)
    offsets = check.finite_array("axle_offsets", np.atleast_1d(axle_offsets), ndim=1, min_size=1)
    N = _load_table("forces", forces, t.size, offsets.size)
    N_left = N if forces_left is None else _load_table("forces_left", forces_left, t.size,
                                                       offsets.size)
    bridge_start = check.real("bridge_start", bridge_start)
    m = check.positive_int("substeps", substeps)
    # The response is read at the given times, and the force sampled there: a grid coarser
    # than a crossing's coarsest dt (8 steps a period of the highest mode) misses the peaks
    # (6 % low at 5 steps a period) or the whole load (a [0, 2] s grid read 3e-19 m)
    fmax = float(np.max(bridge.frequencies))
    gap = float(np.max(np.diff(t)))
    if gap * fmax * STEPS_PER_PERIOD_MIN > 1 + 1e-9:
        raise ValueError(
            f"time steps up to {gap:.6g} s are too coarse for the bridge's highest frequency "
            f"{fmax:.4g} Hz: they must be <= {1 / (STEPS_PER_PERIOD_MIN * fmax):.6g} s "
            f"({STEPS_PER_PERIOD_MIN} a period), as a crossing's dt; sample the forces more "
            "finely, or use fewer modes")
    n = bridge.n_modes
    y = np.zeros(2 * n) if initial_state is None else check.finite_array(
        "initial_state", initial_state, ndim=1)
    if y.size != 2 * n:
        raise ValueError(f"initial_state must have 2 n_modes = {2 * n} values, got {y.size}")
    pts = bridge.check_output_points(output_points)
    # Sub-nodes: m equal pieces per interval; the given nodes are every m-th.
    frac = np.arange(m + 1) / m
    tt = np.concatenate([(t[:-1, None] + np.diff(t)[:, None] * frac[:-1]).ravel(), t[-1:]])
    # Magnitudes at the sub-nodes: linear on each interval from its right-limit
    # start to its left-limit end; the last sub-node of interval k is node k + 1.
    Nt = (N[:-1, None] * (1 - frac[:, None]) + N_left[1:, None] * frac[:, None])  # (S, m+1, na)
    Q_end = -np.einsum("ti,tij->tj", N_left[1:], bridge.mode_shapes(
        speed * t[1:, None] - offsets - bridge_start))
    Nt = np.concatenate([Nt[:, :-1].reshape(-1, offsets.size), N[-1:]])
    s = speed * tt[:, None] - offsets - bridge_start
    Q = -np.einsum("ti,tij->tj", Nt, bridge.mode_shapes(s))  # (Tt, n) modal force, upward positive
    # Each step ends at its left limit: for the step into node k + 1 that differs
    # from the right limit Q[(k + 1) m] where the load jumps.
    Q_left = Q[1:].copy()
    Q_left[m - 1::m] = Q_end
    h = np.diff(tt)
    # One exponential per distinct step length (steps repeat: uniform sub-steps and grids).
    key = np.round(h / h.max(), 12)
    uniq, inverse = np.unique(key, return_inverse=True)
    F, G0, G1 = _modal_foh(bridge, uniq * h.max())
    q, qd = y[:n].copy(), y[n:].copy()
    out = np.empty((tt.size, 2 * n))
    out[0] = y
    for k in range(h.size):
        u = inverse[k]
        dQ = Q_left[k] - Q[k]
        q_new = F[u, :, 0, 0] * q + F[u, :, 0, 1] * qd + G0[u, :, 0] * Q[k] + G1[u, :, 0] * dQ
        qd = F[u, :, 1, 0] * q + F[u, :, 1, 1] * qd + G0[u, :, 1] * Q[k] + G1[u, :, 1] * dQ
        q = q_new
        out[k + 1, :n], out[k + 1, n:] = q, qd
    states = out[::m]
    w = states[:, :n] @ bridge.output_shapes(pts).T
    return MovingLoadResponse(time=t, position=speed * t, displacement=w[:, 0] if pts.size == 1
                              else w, modal_states=states, output_points=pts)


def _load_table(name, value, T, na) -> np.ndarray:
    N = check.finite_array(name, value)
    N = N[:, None] if N.ndim == 1 else N
    if N.shape != (T, na):
        raise ValueError(f"{name} must have shape ({T},) or ({T}, {na}) (time, axles), "
                         f"got {np.shape(value)}")
    return N


class _RigidRoad(Bridge):
    """A stand-in with the bridge's length and modes but zero mode shapes.

    The vehicle crossing it rides the rigid profile (the bridge neither moves
    the contact point nor feels the force), on exactly the grid the coupled
    crossing of the real bridge uses (same length, breakpoints and time step).
    """

    def __init__(self, bridge: Bridge):
        self.bridge = bridge
        self.length = bridge.length
        self.modal_mass = bridge.modal_mass
        self.modal_stiffness = bridge.modal_stiffness
        self.damping_ratio = bridge.damping_ratio
        self._output_points = bridge.output_points
        self._finish(None)

    @property
    def output_points(self) -> np.ndarray:
        return self._output_points

    def mode_shapes(self, s) -> np.ndarray:
        return np.zeros(np.shape(s) + (self.n_modes,))

    def mode_slopes(self, s) -> np.ndarray:
        return np.zeros(np.shape(s) + (self.n_modes,))

    # the output points are the real bridge's (stations or named response points)
    def check_output_points(self, points=None) -> np.ndarray:
        return self.bridge.check_output_points(points)

    def output_shapes(self, points) -> np.ndarray:
        return np.zeros(np.shape(points) + (self.n_modes,))

    def output_station(self, point):
        return self.bridge.output_station(point)


def _default_dt(bridge, vehicle, speed, dt):
    # The coupled crossing's own default (50 steps per period of the highest
    # coupled frequency), fixed so both runs share one grid.
    if dt is not None:
        return check.positive("dt", dt)
    return default_time_step(bridge, vehicle, speed)


# --------------------------------------------------------------------------- decoupled method
class DecoupledResponse:
    """The decoupled method beside the coupled crossing (see :func:`decoupled_response`).

    Attributes
    ----------
    coupled : CrossingResponse
        The full vehicle-bridge crossing.
    vehicle_only : CrossingResponse
        The vehicle on the rigid profile (its ``contact_force`` is the force
        applied to the bridge; its bridge is a rigid stand-in, so use the
        vehicle quantities only).
    decoupled : MovingLoadResponse
        The bridge alone under the vehicle-only contact force: the decoupled method.
    coupled_force : MovingLoadResponse
        The bridge alone under the *coupled* contact force (the notes' middle
        row): it reproduces ``coupled`` up to the solver's accuracy, so what
        separates ``decoupled`` from ``coupled`` is the contact force alone.
    time, position : ndarray
        The shared time grid (s) and front-axle stations (m).
    """

    def __init__(self, coupled: CrossingResponse, vehicle_only: CrossingResponse,
                 decoupled: MovingLoadResponse, coupled_force: MovingLoadResponse):
        self.coupled, self.vehicle_only = coupled, vehicle_only
        self.decoupled, self.coupled_force = decoupled, coupled_force
        self.time, self.position = coupled.time, coupled.position

    @property
    def displacement(self) -> np.ndarray:
        """Decoupled bridge deflection at the output points (m, upward positive)."""
        return self.decoupled.displacement

    @property
    def contact_force(self) -> np.ndarray:
        """The vehicle-only contact force (N, compressive positive)."""
        return self.vehicle_only.contact_force

    def _stats(self, w, static, window, point, sense):
        """``(w at the peak, DAF)``: the peak in ``sense`` inside the window."""
        w = np.asarray(w)
        w = w[:, point] if w.ndim == 2 else w
        c = self.coupled
        mask = _window_mask(c.position - c.bridge_start, window, c.bridge.length)
        if not mask.any():
            raise ValueError(f"window {window!r} contains no time point of this crossing")
        peak = _sensed_peak(w, w, sense)
        k = int(np.argmax(np.where(mask, peak, -np.inf)))
        return float(w[k]), float(peak[k] / c._static_reference(static, point))

    def plot(self, *args, **kwargs):
        """Contact forces and deflections (see :func:`vbictl.plotting.decoupled_plot`)."""
        from .plotting import decoupled_plot

        return decoupled_plot(self, *args, **kwargs)

    def comparison(self, static: StaticConvention | float = "model", window: Window = None,
                   point: int = 0, *, sense: DafSense = "down") -> pd.DataFrame:
        """The notes' table: bridge response to each contact force against the full model.

        Parameters
        ----------
        static : {"model", "beam"} or float
            DAF reference (as in :meth:`CrossingResponse.daf`).
        window : None, str or (s_start, s_end)
            Restrict the maxima to a window of the front axle's span coordinate.
        point : int
            Output point.
        sense : {"down", "up", "abs"}
            Which peak (as in :meth:`CrossingResponse.daf`).

        Returns
        -------
        pandas.DataFrame
            Rows ``"contact force: vehicle only"`` (the decoupled method),
            ``"contact force: vehicle with bridge"`` and ``"vehicle-bridge model"``;
            columns ``"max displacement (m)"`` (the signed deflection at the peak
            in ``sense``), ``"DAF"``, ``"error (%)"`` (of the DAF against the
            full model, positive = overestimate) and ``"max contact force (N)"``.
        """
        rows = {
            "contact force: vehicle only": (self.decoupled.displacement,
                                            self.vehicle_only.max_contact_force),
            "contact force: vehicle with bridge": (self.coupled_force.displacement,
                                                   self.coupled.max_contact_force),
            "vehicle-bridge model": (self.coupled.displacement, self.coupled.max_contact_force),
        }
        table = {name: self._stats(w, static, window, point, sense) + (fmax,)
                 for name, (w, fmax) in rows.items()}
        df = pd.DataFrame.from_dict(table, orient="index",
                                    columns=["max displacement (m)", "DAF",
                                             "max contact force (N)"])
        full = df.loc["vehicle-bridge model", "DAF"]
        df.insert(2, "error (%)", 100 * (df["DAF"] - full) / full)
        df.attrs.update(static=static, window=window, point=point, sense=sense)
        return df


def decoupled_response(bridge: Bridge, vehicle: Vehicle, profile: RoadProfile = None,
                       speed: float | None = None, *, bridge_start: float = 0.0,
                       duration: float | None = None,
                       until: Literal["exit", "profile_end"] | float = "exit",
                       dt: float | None = None,
                       start: Literal["slope", "rest", "equilibrium"] | ArrayLike = "slope",
                       initial_state: ArrayLike | None = None,
                       output_points: ArrayLike | None = None, substeps: int = 4
                       ) -> DecoupledResponse:
    """The decoupled method: the vehicle on the rigid road, its contact force on the bridge alone.

    Three runs on one time grid (study notes, "Contact force without bridge
    response"):

    1. the coupled crossing (:func:`~vbictl.crossing_response`);
    2. the vehicle alone on the rigid profile -- the same engine and grid, with
       the bridge's mode shapes set to zero so it neither carries nor feels the
       vehicle;
    3. that contact force applied to the bridge alone as a moving load of
       varying magnitude (:func:`moving_load_response`), and, for the notes'
       middle row, the coupled contact force likewise.

    Parameters
    ----------
    bridge, vehicle, profile, speed, bridge_start, duration, until, output_points
        As in :func:`~vbictl.crossing_response`.
    dt : float, optional
        Largest time step (s); default that of the coupled crossing (50 steps
        per period of the highest coupled frequency), used by every run.
    start, initial_state
        How the crossing starts, as in :func:`~vbictl.crossing_response`: the
        vehicle's start convention or state, and the bridge's (e.g. a previous
        crossing's ``final_bridge_state``) or the full state. The vehicle alone on
        the rigid road starts by the same convention (its contact point is the
        road's), or from the same vehicle state when one is given; both
        bridge-alone runs start from the coupled crossing's bridge state.
    substeps : int, optional
        Sub-steps per grid interval of the bridge-alone solve (see
        :func:`moving_load_response`).

    Returns
    -------
    DecoupledResponse

    Examples
    --------
    The notes' 140 ft bridge and truck on a rough profile:

    >>> import numpy as np, vbictl as vb
    >>> from vbictl.units import ft, inch, slinch
    >>> bridge = vb.SimplySupportedBeam.from_frequency(140 * ft, 3.0, mass=2000 * slinch)
    >>> truck = vb.SprungMass.from_frequency(200 * slinch, 3.2, 0.2)
    >>> rng = np.random.default_rng(3)
    >>> road = vb.Profile(np.cumsum(rng.normal(0, 5e-4, 1001)) * 0.1, 0.1)
    >>> res = decoupled_response(bridge, truck, road, speed=720 * inch)
    >>> table = res.comparison()
    >>> table.columns.tolist()
    ['max displacement (m)', 'DAF', 'error (%)', 'max contact force (N)']
    >>> bool(abs(table.loc["contact force: vehicle only", "error (%)"]) < 5)
    True
    """
    check_models(bridge, vehicle)
    if np.any(np.asarray(vehicle.axle_speed_ratios) != 1.0):
        raise ValueError("decoupled_response needs every axle at the crossing speed; a "
                         "VehicleGroup with speed_ratios is not supported here")
    speed = check.positive("speed", speed)
    dt = _default_dt(bridge, vehicle, speed, dt)
    n = bridge.n_modes
    kw = {"bridge_start": bridge_start, "duration": duration, "until": until, "dt": dt,
          "output_points": output_points}
    with _LiftOffLog() as log:
        coupled = crossing_response(bridge, vehicle, profile, speed, start=start,
                                    initial_state=initial_state, **kw)
        y0 = coupled.x[:, 0]
        # a vehicle state given (start= an array, or a full initial_state) is the vehicle's
        # on the rigid road too; a convention is applied to the rigid road's contact point
        given = not isinstance(start, str) or (initial_state is not None
                                              and np.size(initial_state) != 2 * n)
        alone = crossing_response(_RigidRoad(bridge), vehicle, profile, speed,
                                  start=y0[2 * n:] if given else start, **kw)
    log.warn("runs (0: coupled, 1: vehicle alone on the rigid road)")
    if not np.array_equal(coupled.time, alone.time):  # pragma: no cover - a grid invariant
        raise RuntimeError("internal: the coupled and rigid-road grids differ")
    load = {"axle_offsets": vehicle.axle_offsets, "bridge_start": coupled.bridge_start,
            "initial_state": y0[:2 * n], "output_points": coupled.output_points,
            "substeps": substeps}
    responses = []
    for run in (alone, coupled):
        forces = np.reshape(run.contact_force, (run.time.size, -1))
        left = np.reshape(run.contact_force_left, (run.time.size, -1))
        responses.append(moving_load_response(bridge, run.time, forces, speed,
                                              forces_left=left, **load))
    decoupled, coupled_force = responses
    return DecoupledResponse(coupled, alone, decoupled, coupled_force)


# --------------------------------------------------------------------------- event sequences
def _free_vibration(bridge: Bridge, state: np.ndarray, duration: float) -> np.ndarray:
    """The bridge state after ``duration`` s of free vibration (exact, mode by mode)."""
    if duration == 0:
        return state
    F = _modal_foh(bridge, np.array([duration]))[0][0]
    n = bridge.n_modes
    q, qd = state[:n], state[n:]
    return np.concatenate([F[:, 0, 0] * q + F[:, 0, 1] * qd, F[:, 1, 0] * q + F[:, 1, 1] * qd])


def _per_event(name, value, count):
    if isinstance(value, (list, tuple)):
        if len(value) != count:
            raise ValueError(f"{name} must be one value or one per event ({count}), "
                             f"got {len(value)}")
        return list(value)
    return [value] * count


class SequenceResponse:
    """Crossings one after another on one bridge (see :func:`event_sequence`).

    Attributes
    ----------
    crossings : list of CrossingResponse
        One per event, each from the bridge state the previous one left.
    start_times : ndarray
        Time (s) of each event's start on a common clock (crossing times plus gaps).
    gaps : ndarray
        Free-vibration time (s) between each event's end and the next start.
    """

    def __init__(self, crossings: list[CrossingResponse], start_times: np.ndarray,
                 gaps: np.ndarray):
        self.crossings = list(crossings)
        self.start_times = np.asarray(start_times, float)
        self.gaps = np.asarray(gaps, float)

    def __len__(self) -> int:
        return len(self.crossings)

    @property
    def time(self) -> np.ndarray:
        """All events' times on the common clock (s); the gaps hold no samples."""
        return np.concatenate([c.time + t0 for c, t0 in zip(self.crossings, self.start_times)])

    @property
    def displacement(self) -> np.ndarray:
        """All events' deflections at the output points, end to end (m)."""
        return np.concatenate([c.displacement for c in self.crossings])

    @property
    def final_bridge_state(self) -> np.ndarray:
        """The bridge state when the last event ends."""
        return self.crossings[-1].final_bridge_state

    def daf(self, static: StaticConvention | float = "model", window: Window = None,
            point: int | Literal["all", "max"] = 0, *, sense: DafSense = "down") -> np.ndarray:
        """Each event's DAF (see :meth:`CrossingResponse.daf`)."""
        return np.array([c.daf(static, window, point, sense=sense) for c in self.crossings])

    def plot(self, *args, **kwargs):
        """Deflection through the sequence (see :func:`vbictl.plotting.sequence_plot`)."""
        from .plotting import sequence_plot

        return sequence_plot(self, *args, **kwargs)

    def summary(self, static: StaticConvention | float = "model", window: Window = None,
                point: int = 0, *, sense: DafSense = "down") -> pd.DataFrame:
        """One row per event: vehicle, speed, start time, initial bridge deflection
        (at the output point), maximum deflection and DAF (``static``, ``window``,
        ``point`` and ``sense`` as in :meth:`CrossingResponse.daf`)."""
        rows = []
        for k, (c, t0) in enumerate(zip(self.crossings, self.start_times)):
            w = np.asarray(c.displacement)
            w = w[:, point] if w.ndim == 2 else w
            rows.append({"event": k, "vehicle": repr(c.vehicle), "speed (m/s)": c.speed,
                         "start time (s)": t0, "initial deflection (m)": float(w[0]),
                         "max displacement (m)": float(np.max(np.abs(w))),
                         "DAF": c.daf(static, window, point, sense=sense)})
        df = pd.DataFrame(rows).set_index("event")
        df.attrs.update(static=static, window=window, point=point, sense=sense)
        return df


def event_sequence(bridge: Bridge, vehicles: Sequence[Vehicle],
                   profile: RoadProfile | Sequence[RoadProfile] = None,
                   speeds: float | Sequence[float] | None = None, *,
                   gaps: float | Sequence[float] = 0.0, bridge_start: float = 0.0,
                   dt: float | None = None,
                   start: Literal["slope", "rest", "equilibrium"] | ArrayLike = "slope",
                   initial_state: ArrayLike | None = None, output_points: ArrayLike | None = None,
                   until: Literal["exit", "profile_end"] | float = "exit") -> SequenceResponse:
    """Vehicles crossing one after another, each from the bridge state the previous left.

    Event ``k`` is a full :func:`~vbictl.crossing_response` of ``vehicles[k]``
    (front axle from station 0, over ``bridge_start`` m of approach, until its
    last axle leaves the span) whose initial bridge state is the final state of
    event ``k - 1``, advanced by ``gaps[k - 1]`` s of exact free vibration. With
    ``bridge_start=0`` and no gap, vehicle ``k`` enters just as vehicle ``k - 1``
    exits (the notes' multiple-event study). Each vehicle starts as ``start`` says.

    Parameters
    ----------
    bridge : Bridge
    vehicles : sequence of Vehicle
        One per event, at least one.
    profile : None, Profile, (distance, elevation) or a list of them (one per event)
        The road each event crosses, from station 0 (the same one by default).
    speeds : float or sequence of float
        (m/s), one for all or one per event.
    gaps : float or sequence of float, optional
        Free-vibration time (s), >= 0, between one event's end and the next
        start: one value, or ``len(vehicles) - 1``.
    bridge_start, dt, output_points, until
        As in :func:`~vbictl.crossing_response`, for every event (``until``:
        ``"exit"``, ``"profile_end"`` or a station, m).
    start : {"slope", "rest", "equilibrium"} or array_like
        How every vehicle starts (see :func:`~vbictl.start_state`). After the first
        event the bridge state is the previous event's, so ``"equilibrium"`` then
        sets only the vehicle's part (at rest on its contact point).
    initial_state : array_like, optional
        Bridge state before the first event (``2 n_modes``); default at rest (or,
        with ``start="equilibrium"``, statically deflected).

    Returns
    -------
    SequenceResponse

    Examples
    --------
    Two trucks back to back: the second meets a vibrating bridge.

    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(40.0, 3.0, mass=2.4e5)
    >>> truck = vb.SprungMass.from_frequency(3e4, 3.2, 0.2)
    >>> seq = event_sequence(b, [truck, truck], speeds=25.0)
    >>> seq.summary()[["start time (s)", "DAF"]].round(3)
           start time (s)    DAF
    event
    0                 0.0  1.015
    1                 1.6  1.046
    """
    if isinstance(vehicles, Vehicle) or not isinstance(vehicles, Sequence) or not vehicles:
        raise TypeError("vehicles must be a non-empty sequence of vbictl Vehicles (one per "
                        f"event), got {type(vehicles).__name__}")
    count = len(vehicles)
    if speeds is None:
        raise ValueError("speeds is required (m/s): one value or one per event")
    speeds = _per_event("speeds", list(np.ravel(speeds)) if np.ndim(speeds) else speeds, count)
    profiles = profile if isinstance(profile, list) else [profile] * count
    profiles = _per_event("profile", profiles, count)
    if np.ndim(gaps) == 0:
        gap_list = [check.nonnegative("gaps", gaps)] * (count - 1)
    else:
        gap_list = list(np.asarray(gaps, float).ravel())
        if len(gap_list) != count - 1:
            raise ValueError(f"gaps must be one value or len(vehicles) - 1 = {count - 1} values, "
                             f"got {len(gap_list)}")
        gap_list = [check.nonnegative(f"gaps[{k}]", g) for k, g in enumerate(gap_list)]
    state = None if initial_state is None else check.finite_array(
        "initial_state", initial_state, ndim=1)
    if state is not None and state.size != 2 * bridge.n_modes:
        raise ValueError(f"initial_state must be the bridge state, 2 n_modes = "
                         f"{2 * bridge.n_modes} values, got {state.size}")
    crossings, starts, t0 = [], [], 0.0
    with _LiftOffLog() as log:
        for k, (veh, prof, v) in enumerate(zip(vehicles, profiles, speeds)):
            if k:
                t0 += crossings[-1].time[-1] + gap_list[k - 1]
                state = _free_vibration(bridge, crossings[-1].final_bridge_state,
                                        gap_list[k - 1])
            crossings.append(crossing_response(bridge, veh, prof, v, bridge_start=bridge_start,
                                               dt=dt, start=start, initial_state=state,
                                               output_points=output_points, until=until))
            starts.append(t0)
    log.warn("events")
    return SequenceResponse(crossings, starts, gap_list)


# --------------------------------------------------------------------------- traffic
def platoon_response(bridge: Bridge, vehicles: Sequence[Vehicle], spacings: float | Sequence[float],
                     profile: RoadProfile = None, speed: float | None = None, **crossing
                     ) -> CrossingResponse:
    """Several vehicles on the bridge at once, at fixed spacings and one speed.

    The vehicles form one :class:`~vbictl.VehicleGroup`: each keeps its own
    states and contact points and they interact only through the bridge. The
    leader starts at station 0, the others behind it (on the approach, so the
    profile must start at ``-sum(spacings)`` or earlier; ``until="exit"``
    waits for the last vehicle's last axle).

    Parameters
    ----------
    bridge : Bridge
    vehicles : sequence of Vehicle
        Leader first.
    spacings : float or sequence of float
        Front-to-front distance (m), > 0, between consecutive vehicles: one for
        all or ``len(vehicles) - 1`` values.
    profile, speed
        As in :func:`~vbictl.crossing_response`.
    **crossing
        Further keywords of :func:`~vbictl.crossing_response` (``bridge_start``,
        ``dt``, ``start``, ``initial_state``, ``output_points``, ``until``,
        ``method``...).

    Returns
    -------
    CrossingResponse
        With ``contact_force[i]`` per axle and ``vehicle_acceleration[k]`` per vehicle.

    Examples
    --------
    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(40.0, 3.0, mass=2.4e5)
    >>> truck = vb.SprungMass.from_frequency(3e4, 3.2, 0.2)
    >>> resp = platoon_response(b, [truck, truck, truck], spacings=15.0, speed=25.0)
    >>> resp.contact_force.shape[1], round(resp.daf(), 3)
    (3, 1.058)
    """
    vehicles = list(vehicles)
    if np.ndim(spacings) == 0:
        spacing = [spacings] * (len(vehicles) - 1)
    else:
        spacing = list(np.asarray(spacings, float).ravel())
        if len(spacing) != len(vehicles) - 1:
            raise ValueError(f"spacings must be one value or len(vehicles) - 1 = "
                             f"{len(vehicles) - 1} values, got {len(spacing)}")
    spacing = [check.positive(f"spacings[{k}]", s) for k, s in enumerate(spacing)]
    group = VehicleGroup(vehicles, np.concatenate([[0.0], np.cumsum(spacing)]))
    return crossing_response(bridge, group, profile, speed, **crossing)


class Traffic(NamedTuple):
    """A random traffic stream (see :func:`random_traffic`)."""

    group: VehicleGroup
    """The vehicles as one group, to pass to :func:`~vbictl.crossing_response`."""
    arrival_times: np.ndarray
    """Time (s) at which each vehicle's front reaches station 0; the first is 0."""
    table_index: np.ndarray
    """Which row of the vehicle table each member is."""


def random_traffic(vehicles: Sequence[Vehicle] | pd.DataFrame, *, speed: float,
                   arrival_rate: float | None = None, headways: ArrayLike | None = None,
                   count: int | None = None, duration: float | None = None,
                   min_headway: float = 0.0, probabilities: ArrayLike | None = None,
                   speeds: ArrayLike | None = None, seed: int | np.random.Generator | None = None
                   ) -> Traffic:
    """A random stream of vehicles from a table, as one group.

    Vehicles are drawn from the table (with ``probabilities``, uniform by
    default); arrivals are Poisson with ``arrival_rate`` (exponential
    headways, shifted by ``min_headway``), or the given ``headways``. Vehicle
    ``k`` reaches station 0 at ``t_k`` and keeps its own speed ``v_k`` (its
    table row's, from ``speeds`` or a ``"speed"`` column; ``speed`` by
    default): the group carries ``speed_ratios = v_k / speed`` and offsets
    ``v_k t_k``, so gaps open and close and faster vehicles overtake (the
    vehicles do not react to each other: no queueing). Simulate the group at
    ``speed``.

    Parameters
    ----------
    vehicles : sequence of Vehicle, or pandas.DataFrame
        The table: vehicles, or a frame with a ``"vehicle"`` column (and
        optionally a ``"probability"`` column).
    speed : float
        The crossing speed (m/s), > 0: of every vehicle without a row speed, and
        the one to pass to :func:`~vbictl.crossing_response`.
    arrival_rate : float, optional
        Mean arrivals per second, > 0 (with ``count`` or ``duration``).
    headways : array_like, optional
        Time gaps (s) between consecutive arrivals, instead of ``arrival_rate``.
    count : int, optional
        Number of vehicles (with ``arrival_rate``).
    duration : float, optional
        Keep the arrivals within this time (s) (with ``arrival_rate``).
    min_headway : float, optional
        Added to every drawn headway (s), >= 0: a minimum following distance.
    probabilities : array_like, optional
        Draw probability of each table row (normalised; >= 0).
    speeds : array_like, optional
        Speed of each table row (m/s), > 0; overrides a ``"speed"`` column.
    seed : int or numpy.random.Generator, optional
        Equal seeds give equal streams.

    Returns
    -------
    Traffic
        ``(group, arrival_times, table_index)``.

    Examples
    --------
    >>> import vbictl as vb
    >>> table = [vb.SprungMass.from_frequency(m, 3.0, 0.1) for m in (2e3, 3e4)]
    >>> traffic = random_traffic(table, speed=25.0, arrival_rate=0.5, count=4, seed=1,
    ...                          probabilities=[0.8, 0.2])
    >>> len(traffic.group.vehicles), traffic.arrival_times.round(2).tolist()
    (4, [0.0, 2.15, 2.76, 13.51])
    """
    if isinstance(vehicles, pd.DataFrame):
        if "vehicle" not in vehicles.columns:
            raise ValueError("a vehicle table (DataFrame) needs a 'vehicle' column")
        if probabilities is None and "probability" in vehicles.columns:
            probabilities = vehicles["probability"].to_numpy(float)
        if speeds is None and "speed" in vehicles.columns:
            speeds = vehicles["speed"].to_numpy(float)
        vehicles = list(vehicles["vehicle"])
    vehicles = _vehicle_list("vehicles", vehicles)
    speed = check.positive("speed", speed)
    rng = check.generator("seed", seed)
    if (arrival_rate is None) == (headways is None):
        raise ValueError("give exactly one of arrival_rate (1/s) and headways (s)")
    if headways is not None:
        given = [name for name, v in (("count", count), ("duration", duration),
                                      ("min_headway", min_headway)) if v not in (None, 0.0)]
        if given:  # they shape drawn arrivals: with headways they had been ignored
            raise ValueError(f"{', '.join(given)} go with arrival_rate, not with headways "
                             "(the headways give every arrival)")
        gaps = check.finite_array("headways", headways, ndim=1)
        if np.any(gaps <= 0):
            raise ValueError("headways must all be > 0 s")
        times = np.concatenate([[0.0], np.cumsum(gaps)])
    else:
        rate = check.positive("arrival_rate", arrival_rate)
        tmin = check.nonnegative("min_headway", min_headway)
        if (count is None) == (duration is None):
            raise ValueError("with arrival_rate give exactly one of count and duration (s)")
        if count is not None:
            n = check.positive_int("count", count)
            times = np.concatenate([[0.0], np.cumsum(tmin + rng.exponential(1 / rate, n - 1))])
        else:
            T = check.positive("duration", duration)
            draws, total = [0.0], 0.0
            while True:
                total += tmin + rng.exponential(1 / rate)
                if total > T:
                    break
                draws.append(total)
            times = np.array(draws)
    if probabilities is not None:
        p = check.finite_array("probabilities", probabilities, ndim=1)
        if p.size != len(vehicles) or np.any(p < 0) or p.sum() <= 0:
            raise ValueError(f"probabilities must be {len(vehicles)} values >= 0 (one per "
                             "table row) with a positive sum")
        p = p / p.sum()
    else:
        p = None
    if speeds is None:
        row_speed = np.full(len(vehicles), speed)
    else:
        row_speed = check.finite_array("speeds", speeds, ndim=1)
        if row_speed.size != len(vehicles) or np.any(row_speed <= 0):
            raise ValueError(f"speeds must be {len(vehicles)} values > 0 (m/s), one per "
                             "table row")
    index = rng.choice(len(vehicles), size=times.size, p=p)
    v = row_speed[index]
    group = VehicleGroup([vehicles[i] for i in index], v * times, speed_ratios=v / speed)
    return Traffic(group, times, index)
