"""Crossing simulation: a vehicle crossing a bridge over a road profile.

:func:`crossing_response` returns a :class:`CrossingResponse`, a
``control.TimeResponseData`` with the VBI quantities and metrics on top;
:func:`batch_crossings` runs many parameter sets at once and keeps summaries.

Two methods run the same physics (DESIGN.md 2-3):

``"fast"``
    the batched fixed-step RK4 engine (:mod:`vbictl._engine`) on a grid with a
    node at every breakpoint (profile samples under each axle, span entry and
    exit), so every step sees smooth inputs;
``"reference"``
    ``control.input_output_response`` on :func:`vbictl.interconnect` with
    DOP853 at tight tolerance.

Conventions: the front axle starts at road station ``x = 0`` and moves at
constant ``speed``; the span occupies ``[bridge_start, bridge_start + L]``;
deflection is upward positive; the contact force is compressive positive.
"""

from __future__ import annotations

import contextvars
import inspect
import warnings
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Literal

import control as ct
import numpy as np

from . import _engine
from . import _validation as check
from ._crossing import (
    START_CONVENTIONS,
    StartContact,
    as_profile,
    axle_layout,
    check_coverage,
    check_models,
    check_shared_geometry,
    check_start,
    geometry,
    left_limits,
    member_tables,
    profile_tables,
    road_samples,
    signal_labels,
    start_tables,
    start_vector,
    travel_end,
)
from .metrics import (
    DAF_SENSES,
    STATIC_CONVENTIONS,
    _check_point,
    _nonzero_static,
    _sensed_peak,
    _static_numbers,
    _static_references,
    _window_mask,
    static_reference,
)

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .bridges import Bridge, StaticConvention
    from .profiles import Profile
    from .vehicles import Vehicle

    # annotations only (never evaluated at run time): how a crossing starts (see
    # start_state), where it ends, and a road profile -- none (smooth), a Profile or
    # (distance, elevation) samples
    Start = Literal["slope", "rest", "equilibrium"] | ArrayLike
    Until = Literal["exit", "profile_end"] | float
    RoadProfile = None | Profile | tuple[ArrayLike, ArrayLike]

__all__ = ["crossing_response", "batch_crossings", "CrossingResponse", "BatchResult",
           "LiftOffWarning", "StartOnSpanWarning", "time_step_limit", "default_time_step",
           "static_reference", "notes_euler_response", "start_state", "START_CONVENTIONS"]

#: Steps per period of the highest coupled frequency: the default resolution
#: and the coarsest accepted (RK4 phase error per step ~ (w dt)^5 / 120).
STEPS_PER_PERIOD_DEFAULT = 50
STEPS_PER_PERIOD_MIN = 8
#: Above this many coupled states the highest frequency is the bridge's own (no eigen-solve).
MAX_EIGEN_STATES = 1000
#: Members whose coupled matrices the given-dt bound forms at once (:func:`_highest_frequencies`).
BOUND_BLOCK = 256
#: The most memory (bytes) the per-member profile tables of one engine run may take; a
#: batch of members with their own profiles runs in groups that fit.
TABLE_BYTES = 256 << 20


class LiftOffWarning(UserWarning):
    """The tyre contact force went negative: the wheel would leave the road.

    The linear model keeps the wheel on the road, so results after lift-off
    are not physical. Each call warns once: a call that runs many crossings
    (:func:`batch_crossings`, :func:`vbictl.event_sequence`,
    :func:`vbictl.decoupled_response`, :func:`vbictl.calibrate`) sums them up
    in one warning.
    """


class StartOnSpanWarning(UserWarning):
    """The vehicle starts on the span (``bridge_start < 0``) with the bridge at rest.

    With ``start="slope"`` or ``"rest"`` the bridge starts undeflected, so it takes the
    axle loads all at once at ``t = 0``: a step load, which about doubles a crawl's DAF.
    ``start="equilibrium"`` starts the bridge from the vehicle's static deflection.
    """


def _warn_start_on_span(contact: StartContact, bridge, bridge_start, start, stacklevel):
    """A :class:`StartOnSpanWarning` where an axle starts on the span with the bridge at
    rest (a named start other than ``"equilibrium"``, no bridge state given)."""
    if not (isinstance(start, str) and start != "equilibrium"):
        return
    s = -contact.axles[0] - bridge_start  # each axle's span coordinate at the start
    on = s[(s > 0) & (s < bridge.length)]
    if on.size:
        warnings.warn(
            f"the vehicle starts on the span (an axle at s = {on.max():.4g} m of "
            f"{bridge.length:.4g} m; bridge_start = {bridge_start:g} m) with start={start!r}: "
            "the bridge starts undeflected and takes the axle loads at once, a step load; "
            "start='equilibrium' starts it from the static deflection",
            StartOnSpanWarning, stacklevel=stacklevel + 1)


class _LiftOffLog:
    """The lift-offs of the crossings one public call runs, for its one summary warning.

    ``with _LiftOffLog() as log:`` around the crossings, then ``log.warn(...)``: inside,
    each crossing (and each member of a batch) notes itself here instead of warning.
    """

    _current = contextvars.ContextVar("vbictl_lift_off_log", default=None)

    def __init__(self):
        self.first_stations: list = []  # per crossing: first lift-off station, or None

    @classmethod
    def active(cls):
        return cls._current.get()

    def __enter__(self):
        self._token = self._current.set(self)
        return self

    def __exit__(self, *exc):
        self._current.reset(self._token)
        return False

    def note(self, first_stations) -> None:
        self.first_stations.extend(first_stations)

    def warn(self, what: str) -> None:
        """One :class:`LiftOffWarning` for the call, at its caller's line."""
        hit = [k for k, x in enumerate(self.first_stations) if x is not None]
        if not hit:
            return
        shown = ", ".join(map(str, hit[:10])) + (", ..." if len(hit) > 10 else "")
        first = self.first_stations[hit[0]]
        where = "" if first is None or not np.isfinite(first) else \
            f", the first at station {first:.4g} m"
        warnings.warn(
            f"wheel lift-off in {len(hit)} of {len(self.first_stations)} {what} ({shown}"
            f"{where}); the linear model keeps the wheel on the road, so the response after "
            "that is not physical", LiftOffWarning, stacklevel=3)


# --------------------------------------------------------------------------- time step
def _highest_frequency(bridge, vehicle, speed) -> float:
    """Highest natural frequency (Hz) of the coupled system, off the span and frozen at midspan."""
    block, _ = _engine.vehicle_block(vehicle.linear_model())
    return float(_highest_frequencies(bridge, axle_layout(vehicle), bridge.modal_mass[None],
                                      bridge.modal_damping[None], bridge.modal_stiffness[None],
                                      block[None], np.array([speed]))[0])


def _highest_frequencies(bridge, axles, M, C, K, blocks, speeds, dt=None, *,
                         bound=False) -> np.ndarray:
    """:func:`_highest_frequency` of every member of a batch sharing ``bridge``'s geometry.

    With a given ``dt``, what matters is only whether it is fine enough: an upper bound of
    each frequency (:func:`_spectral_radius_bound`) that accepts it stands in for the
    eigen-solves, which took 1.1 ms a member of a 30-mode deck (70 % of such a batch's
    time outside the engine). Where the bound does not accept it, every member is solved
    exactly, so the refusal names the true frequency. ``bound=True``: the bound itself,
    for every member (:func:`_default_step`).
    """
    fmax = np.max(np.sqrt(K / M), axis=1) / (2 * np.pi)
    nx = 2 * M.shape[1] + blocks.shape[-2] - axles[0].size
    if nx > MAX_EIGEN_STATES:
        # an eigen-solve of this size takes minutes (and (2n)^2 memory): the highest modes of
        # so many are the bridge's own, far above the vehicle's, so fmax stands (the grid it
        # implies is then refused by the size check, naming n_modes)
        return fmax
    if nx == 0:
        return fmax
    off, rho = axles
    shapes = [(bridge.mode_shapes(s), rho[:, None] * bridge.mode_slopes(s))
              for s in (rho * s_front - off for s_front in (-1.0, bridge.length / 2))]
    # Off the span (every shape value zero: the first position) the coupled matrix is
    # block-diagonal -- each mode's [[0, 1], [-K/M, -C/M]] and the vehicle on a rigid road
    # -- so its moduli are exact and cheap (_uncoupled_radius); only the others are formed.
    coupled = [(phi, dphi) for phi, dphi in shapes if np.any(phi) or np.any(dphi)]
    nv = nx - 2 * M.shape[1]
    radius = (_uncoupled_radius(M, C, K, blocks[:, :nv, :nv]) if len(coupled) < len(shapes)
              else np.zeros(M.shape[0]))

    def systems(members):
        return [_engine.system_matrix(M[members], C[members], K[members], blocks[members],
                                      speeds[members], phi, dphi) for phi, dphi in coupled]

    if dt is not None or bound:
        # the bound's matrices in blocks of members that stay in the cache: the whole
        # batch's at once (30 MB a position for 1,000 members of a 30-mode deck) ran 2x slower
        upper = radius.copy()
        for b0 in range(0, M.shape[0] if coupled else 0, BOUND_BLOCK):
            members = slice(b0, b0 + BOUND_BLOCK)
            upper[members] = np.max([upper[members]]
                                    + [_spectral_radius_bound(A) for A in systems(members)],
                                    axis=0)
        upper = np.maximum(fmax, upper / (2 * np.pi))
        if bound or check.positive("dt", dt) <= 1.0 / (STEPS_PER_PERIOD_MIN
                                                       * float(upper.max())):
            return upper
    fmax = np.maximum(fmax, radius / (2 * np.pi))
    for A in systems(slice(None)):
        fmax = np.maximum(fmax, np.max(np.abs(np.linalg.eigvals(A)), axis=-1) / (2 * np.pi))
    return fmax


def _default_step(bridge, axles, M, C, K, blocks, speeds) -> float:
    """The batch's position step for ``dt=None``: the smallest ``speed / (50 f)`` over the
    members, ``f`` each one's :func:`_highest_frequencies` -- eigen-solving only the
    members that can hold the minimum.

    Each member's frequency bound (an upper bound, widened by 1e-9 against the rounding
    of the eigen-solves) gives a lower bound of its step; a member whose lower bound is
    above a step already solved exactly cannot be the smallest. How many are solved
    depends on how close the bound is: 4-22 % above the frequency for 300 random beams
    of 6 modes under sprung masses (2-3 solved), up to 1.8x for one mode (a sweep chunk
    still solves 61-226 of 512). The bound costs a tenth of the solve at 64 x 64 states
    (112 against 1,210 us), a third at 4 x 4. The same step, to the bit, as solving
    every member (``tests/test_simulate.py``).
    """
    def steps(members):
        exact = _highest_frequencies(bridge, axles, M[members], C[members], K[members],
                                     blocks[members], speeds[members])
        return speeds[members] * _dt_from_frequency(exact, None)

    upper = _highest_frequencies(bridge, axles, M, C, K, blocks, speeds, bound=True)
    lower = speeds * _dt_from_frequency(upper * (1 + 1e-9), None)
    best = float(steps([int(np.argmin(lower))])[0])
    maybe = np.flatnonzero(lower < best)
    return min(best, float(np.min(steps(maybe)))) if maybe.size else best


def _distinct_members(b_index, v_index, speeds) -> np.ndarray:
    """The first member of each distinct (bridge, vehicle, speed) of a batch, in order:
    the members :func:`_default_step` and :func:`_highest_frequencies` need (a 512-member
    chunk of a Monte Carlo on one bridge, vehicle and speed spent 5 ms bounding 512 equal
    systems)."""
    keys = np.column_stack([b_index, v_index, speeds.view(np.int64)])
    _, first = np.unique(keys, axis=0, return_index=True)
    return np.sort(first)


def _uncoupled_radius(M, C, K, vehicle_A) -> np.ndarray:
    """Largest eigenvalue modulus of each member's bridge modes and vehicle, uncoupled.

    A mode's ``lam^2 + (C/M) lam + K/M = 0`` has moduli ``sqrt(K/M)`` when underdamped, else
    ``C/2M + sqrt((C/2M)^2 - K/M)``; the vehicle's (on a rigid road: its ``A``) are solved.
    """
    c, k = C / (2 * M), K / M
    disc = c * c - k
    modes = np.where(disc < 0, np.sqrt(k), c + np.sqrt(np.maximum(disc, 0.0)))
    radius = np.max(modes, axis=1, initial=0.0)
    if vehicle_A.shape[-1]:
        # each distinct vehicle once (a sweep's 2,048 members hold 16: 1.6 of its 5 ms)
        rows, inverse = np.unique(vehicle_A.reshape(len(vehicle_A), -1), axis=0,
                                  return_inverse=True)
        moduli = np.max(np.abs(np.linalg.eigvals(rows.reshape((-1,) + vehicle_A.shape[1:]))),
                        axis=-1)
        radius = np.maximum(radius, moduli[inverse.reshape(-1)])
    return radius


def _spectral_radius_bound(A, sweeps: int = 2) -> np.ndarray:
    """An upper bound of the eigenvalue moduli of each matrix of ``A`` (``(..., nx, nx)``).

    Every eigenvalue of ``A`` is one of ``D^-1 A D`` for any invertible diagonal ``D``, so
    its modulus is at most that matrix's largest absolute row sum (Gershgorin). ``D``
    balances each state's row against its column (Osborne's iteration, state by state,
    vectorised over the matrices): a mode's ``[[0, 1], [-w^2, -2 zeta w]]`` block becomes
    ``[[0, w], [-w, -2 zeta w]]``, whose row sums are ``w (1 + 2 zeta)``, so the bound is
    close to the highest frequency -- and whatever ``D`` the sweeps reach, it is a bound.
    """
    nx = A.shape[-1]
    off = np.abs(A).reshape(-1, nx, nx)
    diag = np.diagonal(off, axis1=-2, axis2=-1).copy()
    idx = np.arange(nx)
    off[:, idx, idx] = 0.0
    columns = np.ascontiguousarray(np.swapaxes(off, 1, 2))  # read column i contiguously
    d = np.ones(off.shape[:-1])
    for _ in range(sweeps):
        for i in range(nx):
            row = np.einsum("bj,bj->b", off[:, i, :], d) / d[:, i]
            col = np.einsum("bj,bj->b", columns[:, i, :], 1.0 / d) * d[:, i]
            both = (row > 0) & (col > 0)
            d[both, i] *= np.sqrt(row[both] / col[both])
    bound = diag + np.einsum("bij,bj->bi", off, d) / d
    return np.max(bound, axis=-1).reshape(A.shape[:-2])


def time_step_limit(bridge: Bridge, vehicle: Vehicle, speed: float) -> float:
    """The coarsest time step (s) accepted for ``dt``: 1/8 of the shortest coupled period.

    Parameters
    ----------
    bridge : Bridge
    vehicle : Vehicle
    speed : float
        Vehicle speed (m/s), > 0.

    Examples
    --------
    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=1e5)
    >>> round(time_step_limit(b, vb.MovingForce(1e4), 20.0), 5)   # 1 / (8 * 4 Hz)
    0.03125
    """
    return 1.0 / (STEPS_PER_PERIOD_MIN * _highest_frequency(bridge, vehicle, speed))


def default_time_step(bridge: Bridge, vehicle: Vehicle, speed: float) -> float:
    """The time step (s) used when ``dt=None``: 1/50 of the shortest coupled period.

    Parameters
    ----------
    bridge : Bridge
    vehicle : Vehicle
    speed : float
        (m/s); the convective coupling depends on it.

    Examples
    --------
    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=1e5)
    >>> round(default_time_step(b, vb.MovingForce(1e4), 20.0), 5)   # 1 / (50 * 4 Hz)
    0.005
    """
    return 1.0 / (STEPS_PER_PERIOD_DEFAULT * _highest_frequency(bridge, vehicle, speed))


def _resolve_dt(bridge, vehicle, speed, dt) -> float:
    return _dt_from_frequency(_highest_frequency(bridge, vehicle, speed), dt)


def _dt_from_frequency(fmax, dt) -> float:
    limit = 1.0 / (STEPS_PER_PERIOD_MIN * fmax)
    if dt is None:
        return 1.0 / (STEPS_PER_PERIOD_DEFAULT * fmax)
    dt = check.positive("dt", dt)
    if dt > limit * (1 + 1e-12):
        raise ValueError(
            f"dt = {dt:.6g} s is too coarse for the highest coupled frequency "
            f"{fmax:.4g} Hz: dt must be <= {limit:.6g} s ({STEPS_PER_PERIOD_MIN} steps per "
            f"period); leave dt=None for {STEPS_PER_PERIOD_DEFAULT} steps per period")
    return dt


def start_state(bridge: Bridge, vehicle: Vehicle, profile: RoadProfile = None,
                speed: float | None = None, *, bridge_start: float = 0.0,
                start: Start = "slope", initial_state: ArrayLike | None = None) -> np.ndarray:
    """The full state a crossing starts from: bridge modal states, then vehicle states.

    This is the state :func:`crossing_response` (both methods), :func:`batch_crossings`,
    :func:`notes_euler_response` and everything built on them start from; pass it as
    ``X0`` to ``control.input_output_response`` on :func:`vbictl.interconnect` to run the
    same crossing with python-control directly.

    Parameters
    ----------
    bridge : Bridge
    vehicle : Vehicle
    profile : None, Profile or (distance, elevation)
        The road; the front axle starts at station 0.
    speed : float
        (m/s), > 0.
    bridge_start : float
        Station of the span's first support (m).
    start : {"slope", "rest", "equilibrium"} or array_like
        How the vehicle starts, with its contact points at ``zc = r + sum_j phi_j q_j``
        (the road plus the bridge deflection under each axle):

        ``"slope"`` (default)
            in static equilibrium *riding* its contact points: ``z = zc``,
            ``z' = zc' = v r'(0+) + ...`` -- no spring or damper force beyond the static
            one, as if it had been travelling on the first interval's grade;
        ``"rest"``
            in static equilibrium with the body still: ``z = zc``, ``z' = 0`` (what a
            level, smooth approach at the first elevation delivers; the study notes'
            start: their decoupled table is reproduced with it);
        ``"equilibrium"``
            the whole coupled system at rest in static equilibrium at the start position:
            the bridge statically deflected by the axle loads on the span,
            ``q_j = -sum_i phi_j(s_i) W_i / K_j`` (none off the span), the vehicle at rest
            on it (``z = zc``, ``z' = 0``) -- a static analysis before the run, as FE
            codes start;
        an array
            the vehicle's own states (``vehicle.n_states`` values, from static
            equilibrium, as :attr:`CrossingResponse.vehicle_states`), or the full state
            (``2 n_modes + n_states`` values).

        The vehicle's part of a convention is the same whatever the bridge does; a
        bridge state from ``initial_state`` replaces the convention's (at rest, or for
        ``"equilibrium"`` static) bridge part.
    initial_state : array_like, optional
        The bridge's modal state (``2 n_modes`` values, e.g. a previous crossing's
        ``final_bridge_state``), or the full state -- which fixes the vehicle too, so
        ``start`` must then stay ``"slope"``.

    Returns
    -------
    numpy.ndarray
        ``2 n_modes + vehicle.n_states`` values.

    Examples
    --------
    A truck at the span entry of a road rising 1 mm per m, at 20 m/s:

    >>> import numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=1e5)
    >>> truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.2)
    >>> road = vb.Profile(np.arange(40) * 1e-3, dx=1.0)
    >>> start_state(b, truck, road, 20.0).round(6).tolist()             # q, q', z, z'
    [0.0, 0.0, 0.0, 0.02]
    >>> start_state(b, truck, road, 20.0, start="rest").round(6).tolist()
    [0.0, 0.0, 0.0, 0.0]
    >>> q = start_state(b, truck, road, 20.0, bridge_start=-10.0, start="equilibrium")[0]
    >>> round(float(q / -b.static_deflection(truck.weight)), 9)  # statically deflected
    1.0
    """
    check_models(bridge, vehicle)
    speed = check.positive("speed", speed)
    bridge_start = check.real("bridge_start", bridge_start)
    return start_vector(bridge, vehicle, as_profile(profile), speed, bridge_start,
                        initial_state, check_start(start))


# --------------------------------------------------------------------------- results
class CrossingResponse(ct.TimeResponseData):
    """The response of a crossing: a ``control.TimeResponseData`` with VBI metrics.

    Outputs are ``deflection`` (one per output point, upward positive, m),
    ``contact_force`` (one per axle, compressive positive, N) and
    ``vehicle_acceleration`` (m/s^2); inputs are the profile elevation ``r`` and
    its rate ``r_dot`` at each axle; states are the bridge modal states followed
    by the vehicle states.

    Made by :func:`crossing_response`, not by hand.

    Parameters
    ----------
    time, outputs, states, inputs : ndarray
        As in ``control.TimeResponseData``.
    labels : dict
        ``"outputs"``, ``"states"`` and ``"inputs"``: the signal names.
    position, bridge, vehicle, speed, bridge_start, output_points, method
        See Attributes.
    check_lift_off : bool
        Warn about lift-off now; the simulators pass False and check once the
        left-limit signals are attached.

    Attributes
    ----------
    position : ndarray
        Front-axle road station at each time (m).
    bridge, vehicle, speed, bridge_start, output_points
        The crossing's set-up.
    method : str
        ``"fast"`` or ``"reference"``.
    """

    def __init__(self, time: np.ndarray, outputs: np.ndarray, states: np.ndarray,
                 inputs: np.ndarray, *, labels: dict, position: np.ndarray, bridge: Bridge,
                 vehicle: Vehicle, speed: float, bridge_start: float,
                 output_points: ArrayLike, method: str, check_lift_off: bool = True):
        super().__init__(time, outputs, states, inputs, output_labels=labels["outputs"],
                         state_labels=labels["states"], input_labels=labels["inputs"],
                         title=f"Crossing of {type(bridge).__name__} by {type(vehicle).__name__}",
                         sysname="vbi", plot_inputs=False)
        self.position = np.asarray(position)
        self.bridge, self.vehicle = bridge, vehicle
        self.speed, self.bridge_start = float(speed), float(bridge_start)
        self.output_points = np.asarray(output_points)
        self.method = method
        n_out, na = self.output_points.size, vehicle.n_axles
        self._slices = {"deflection": slice(0, n_out), "contact": slice(n_out, n_out + na),
                        "accel": slice(n_out + na, None)}
        self._left = None
        if check_lift_off:
            self._warn_lift_off()

    def _set_left_limits(self, contact_left, accel_left):
        """Attach the left-limit signals at the nodes (see :attr:`contact_force_left`)."""
        first_c = self.y[self._slices["contact"]][:, :1].T
        first_a = self.y[self._slices["accel"]][:, :1].T
        self._left = {"contact": np.vstack([first_c, contact_left]).T,
                      "accel": np.vstack([first_a, accel_left]).T}
        self._warn_lift_off()

    def _both(self, key) -> np.ndarray:
        """Right-limit outputs, and the left limits beside them when known: (k, 2T)."""
        rows = self.y[self._slices[key]]
        return rows if self._left is None else np.hstack([rows, self._left[key]])

    def _warn_lift_off(self):
        log = _LiftOffLog.active()
        if log is not None:  # a call running many crossings warns once, at its end
            log.note([self.position[self.lift_off_indices[0]]] if self.lift_off else [None])
            return
        if self.lift_off:
            first = self.position[self.lift_off_indices[0]]
            warnings.warn(
                f"wheel lift-off: the contact force is negative at {self.lift_off_indices.size} "
                f"of {self.time.size} time points, first at station {first:.4g} m; the linear "
                "model keeps the wheel on the road, so the response after that is not physical",
                LiftOffWarning, stacklevel=4)

    def _rows(self, key):
        rows = self.y[self._slices[key]]
        return rows[0] if rows.shape[0] == 1 else rows.T

    @property
    def displacement(self) -> np.ndarray:
        """Bridge deflection at the output points (m, upward): ``(T,)`` or ``(T, n_out)``."""
        return self._rows("deflection")

    @property
    def contact_force(self) -> np.ndarray:
        """Tyre contact force (N, compressive positive): ``(T,)`` or ``(T, n_axles)``."""
        return self._rows("contact")

    @property
    def vehicle_acceleration(self) -> np.ndarray:
        """Vehicle body acceleration (m/s^2)."""
        return self._rows("accel")

    @property
    def modal_states(self) -> np.ndarray:
        """Bridge modal displacements and velocities, ``(T, 2 n_modes)``."""
        return self.x[: 2 * self.bridge.n_modes].T

    @property
    def vehicle_states(self) -> np.ndarray:
        """Vehicle states (from static equilibrium), ``(T, n_vehicle_states)``."""
        return self.x[2 * self.bridge.n_modes:].T

    @property
    def final_state(self) -> np.ndarray:
        """The full state at the last time: pass it (or its bridge part) as ``initial_state``."""
        return self.x[:, -1].copy()

    @property
    def final_bridge_state(self) -> np.ndarray:
        """Bridge modal displacements and velocities at the last time."""
        return self.final_state[: 2 * self.bridge.n_modes]

    @property
    def max_displacement(self) -> float:
        """Largest deflection magnitude over time and output points (m)."""
        return float(np.max(np.abs(self.y[self._slices["deflection"]])))

    @property
    def contact_force_left(self) -> np.ndarray:
        """Contact force approached from the left at each time (N), like :attr:`contact_force`.

        The road's slope is constant between profile samples and jumps at them, so
        the damper force jumps there; :attr:`contact_force` holds the values just
        after each node, this the values just before. The extremes
        (:attr:`max_contact_force`, lift-off) count both.
        """
        c = self.y[self._slices["contact"]] if self._left is None else self._left["contact"]
        return c[0] if c.shape[0] == 1 else c.T

    @property
    def vehicle_acceleration_left(self) -> np.ndarray:
        """Vehicle acceleration approached from the left (see :attr:`contact_force_left`)."""
        a = self.y[self._slices["accel"]] if self._left is None else self._left["accel"]
        return a[0] if a.shape[0] == 1 else a.T

    @property
    def max_contact_force(self) -> float:
        """Largest contact force (N), either side of every node."""
        return float(np.max(self._both("contact")))

    @property
    def min_contact_force(self) -> float:
        """Smallest contact force (N), either side of every node; < 0 is lift-off."""
        return float(np.min(self._both("contact")))

    @property
    def max_vehicle_acceleration(self) -> float:
        """Largest vehicle acceleration magnitude (m/s^2), either side of every node."""
        return float(np.max(np.abs(self._both("accel"))))

    @property
    def lift_off_indices(self) -> np.ndarray:
        """Time indices where a contact force is negative (on either side of the node)."""
        c = self._both("contact") < 0
        T = self.time.size
        hit = np.any(c[:, :T], axis=0)
        if c.shape[1] > T:
            hit |= np.any(c[:, T:], axis=0)
        return np.flatnonzero(hit)

    @property
    def lift_off(self) -> bool:
        """Whether any contact force went negative (see :class:`LiftOffWarning`)."""
        return bool(self.lift_off_indices.size)

    def static_displacement(self, static: StaticConvention = "model", point: int = 0) -> float:
        """Largest static deflection (m, magnitude) at output point ``point`` under the
        vehicle's axle loads over all positions on the span.

        ``static="model"``: the model's own static response, so a crawl gives
        DAF 1; ``"beam"``: the elastic beam (``W L^3 / 48 EI`` for one axle at
        midspan of a simply supported beam).
        """
        return static_reference(self.bridge, self.vehicle, static,
                                self.output_points[self._point(point)])

    def _point(self, point) -> int:
        """``point`` checked: an index of the output points (no negative wrap-around)."""
        return _check_point(point, self.output_points.size, named=False)

    def daf(self, static: StaticConvention | float | ArrayLike | CrossingResponse = "model",
            window: None | str | tuple[float, float] = None,
            point: int | Literal["all", "max"] = 0, *,
            sense: Literal["down", "up", "abs"] = "down"):
        """Dynamic amplification factor: the peak deflection in ``sense`` over ``static``.

        Parameters
        ----------
        static : {"model", "beam"}, float, array_like or CrossingResponse
            The static reference (a magnitude, m): ``"model"`` or ``"beam"`` (see
            :meth:`static_displacement`); a number (one for every output point, or
            one per point), e.g. an FE model's static deflection; or a quasi-static
            crossing of the same bridge and vehicle -- the FE definition -- whose
            largest deflection magnitude at the same output station is the reference
            (with the ``"model"`` convention a crawl gives the ``"model"`` value).
        window : None, str or (s_start, s_end)
            Restrict the peak to times when the front axle's span coordinate
            ``s = position - bridge_start`` lies in ``[s_start, s_end]`` (m), or a
            named window of :data:`~vbictl.metrics.DAF_WINDOWS`: ``"span"`` (the front axle on the
            span), ``"notes-0.55L"`` (the notes' text: entry to 5 % past midspan),
            ``"notes-0.9L"`` (what their stored results used), ``"notes-0.5L"``
            (their later scripts); ``"notes"`` is ``"notes-0.55L"``.
        point : int, "all" or "max"
            Which output point; ``"all"`` gives an array, one DAF per output point
            (e.g. every span of a :class:`~vbictl.ContinuousBeam`), ``"max"`` the
            largest of them.
        sense : {"down", "up", "abs"}
            Which peak: the largest downward deflection ``max(-w)`` (default: gravity
            loads the bridge downward), the largest upward one ``max(w)`` (an unloaded
            span lifting), or the largest magnitude ``max |w|``. The reference is the
            same magnitude in every sense. A point that never moves that way in the
            window gives a DAF <= 0.

        Returns
        -------
        float or numpy.ndarray

        Examples
        --------
        Two spans: while the truck is on the first, the second span lifts (by 0.47 of
        its static deflection here); a crawl is the FE-style static reference.

        >>> import vbictl as vb
        >>> b = vb.ContinuousBeam([20.0, 20.0], 2e9, 5e3)
        >>> truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.1)
        >>> r = vb.crossing_response(b, truck, speed=20.0)
        >>> [round(r.daf(point=1, sense=s), 3) for s in ("down", "up", "abs")]
        [1.124, 0.471, 1.124]
        >>> crawl = vb.crossing_response(b, truck, speed=0.5)
        >>> round(r.daf(point="max"), 4), round(r.daf(point="max", static=crawl), 4)
        (1.134, 1.1339)
        """
        check.choice("sense", sense, DAF_SENSES)
        if isinstance(_check_point(point, self.output_points.size), str):
            each = np.array([self.daf(static, window, k, sense=sense)
                             for k in range(self.output_points.size)])
            return each if point == "all" else float(each.max())
        k = self._point(point)
        w = self.y[self._slices["deflection"]][k]
        mask = _window_mask(self.position - self.bridge_start, window, self.bridge.length)
        if not mask.any():
            raise ValueError(f"window {window!r} contains no time point of this crossing")
        peak = _sensed_peak(np.max(w[mask]), np.min(w[mask]), sense)
        return float(peak / self._static_reference(static, k))

    def _static_reference(self, static, k) -> float:
        """The DAF's reference magnitude (m) at output point ``k`` (see :meth:`daf`)."""
        at = self.output_points[k]
        if isinstance(static, CrossingResponse):
            return _nonzero_static(self._quasi_static_peak(static, at), at, self.bridge)
        if isinstance(static, str):
            return _nonzero_static(self.static_displacement(static, k), at, self.bridge)
        return float(_static_numbers(static, self.output_points.size)[k])

    def _quasi_static_peak(self, other, at) -> float:
        """Largest deflection magnitude of the quasi-static crossing ``other`` at station ``at``,
        refusing a crossing of another bridge or vehicle (its peak would be no reference)."""
        b, v = self.bridge, self.vehicle
        same_bridge = (type(other.bridge) is type(b) and other.bridge.n_modes == b.n_modes
                       and np.allclose(other.bridge.modal_stiffness, b.modal_stiffness,
                                       rtol=1e-9, atol=0)
                       and np.allclose(other.bridge.output_shapes(self.output_points),
                                       b.output_shapes(self.output_points), rtol=1e-9, atol=1e-12))
        same_load = (other.vehicle.n_axles == v.n_axles
                     and np.allclose(other.vehicle.linear_model().static_load,
                                     v.linear_model().static_load, rtol=1e-9, atol=0)
                     and np.allclose(other.vehicle.axle_offsets, v.axle_offsets, atol=1e-9))
        if not (same_bridge and same_load):
            raise ValueError("static: the quasi-static crossing must be of the same bridge "
                             "(modal stiffnesses and shapes) and the same axle loads and "
                             "spacing as this one")
        points = other.output_points
        named = isinstance(at, str)  # a bridge's response point, else a station
        if named or points.dtype.kind in "US":
            hit = np.flatnonzero(points == at) if named == (points.dtype.kind in "US") else []
        else:
            hit = np.flatnonzero(np.isclose(points, at, rtol=0, atol=1e-9))
        if not len(hit):
            where = repr(str(at)) if named else f"{at:g} m"
            raise ValueError(f"static: the quasi-static crossing has no output point at "
                             f"{where} (it has {points.tolist()})")
        return float(np.max(np.abs(other.y[other._slices["deflection"]][hit[0]])))

    #: Keywords of control.time_response_plot that the crossing plot does not take (both
    #: take ``ax``, ``label`` and ``title``): given one, :meth:`plot` is python-control's.
    #: Its named parameters are read off the installed version; the "Other Parameters" it
    #: takes out of its ``**kwargs`` are python-control 0.10's, listed by hand.
    _TIME_RESPONSE_PLOT_KEYWORDS = frozenset(
        (set(inspect.signature(ct.time_response_plot).parameters)
         - {"data", "fmt", "kwargs", "ax", "label", "title"})
        | {"input_props", "legend_loc", "legend_map", "output_props", "rcParams", "sharex",
           "sharey", "show_legend", "time_label", "trace_props"})

    def plot(self, *fmt, **kwargs):
        """Deflection, contact force and acceleration against position; python-control's
        plot of every signal against time when given one of its keywords.

        Without a keyword of ``control.time_response_plot``, the crossing plot: see
        :func:`vbictl.plotting.crossing_plot` for the keywords (units, labels, ``ax``,
        ``label``, ``title``, matplotlib line properties). With one (``plot_inputs``,
        ``overlay_signals``, ``transpose``, ``sharey``...) it is
        ``TimeResponseData.plot``: ``control.time_response_plot(self, *fmt, **kwargs)``,
        where ``ax``, ``label`` and ``title`` are python-control's. Keywords of both
        figures together are a TypeError.

        Parameters
        ----------
        *fmt : str
            A matplotlib format string, for python-control's plot only (the crossing
            plot takes line properties as keywords, e.g. ``linestyle="--"``).
        **kwargs
            Keywords of one of the two plots.

        Returns
        -------
        control.ControlPlot

        Examples
        --------
        >>> import vbictl as vb
        >>> b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
        >>> resp = vb.crossing_response(b, vb.SprungMass.from_frequency(5e3, 3.0, 0.1),
        ...                             speed=20.0)
        >>> resp.plot(linestyle="--").axes.shape          # the crossing plot
        (3, 1)
        >>> resp.plot(plot_inputs=True).axes.shape        # python-control's: 3 outputs, 2 inputs
        (5, 1)
        """
        from .plotting import crossing_plot

        theirs = sorted(kwargs.keys() & self._TIME_RESPONSE_PLOT_KEYWORDS)
        if not theirs:
            if fmt:
                raise TypeError(
                    f"plot() got the format string {fmt[0]!r}, which only python-control's "
                    f"figure takes (with one of its keywords, e.g. plot_inputs=True); give "
                    f"the crossing plot line properties as keywords, e.g. linestyle='--'")
            return crossing_plot(self, **kwargs)
        # the crossing plot's own keywords (all keyword-only), less those both plots take
        ours = sorted(kwargs.keys() & (crossing_plot.__kwdefaults__.keys()
                                       - {"ax", "label", "title"}))
        if ours:
            raise TypeError(
                f"plot() got keywords of two figures: {ours} of the crossing plot "
                f"(vbictl.plotting.crossing_plot) and {theirs} of python-control's "
                f"(control.time_response_plot); give one figure's")
        return ct.time_response_plot(self, *fmt, **kwargs)


# --------------------------------------------------------------------------- single crossing
def crossing_response(bridge: Bridge, vehicle: Vehicle, profile: RoadProfile = None,
                      speed: float | None = None, *, bridge_start: float = 0.0,
                      duration: float | None = None, until: Until = "exit",
                      dt: float | None = None, start: Start = "slope",
                      initial_state: ArrayLike | None = None,
                      output_points: ArrayLike | None = None,
                      method: Literal["fast", "reference"] = "fast",
                      solve_ivp_kwargs: dict | None = None,
                      backend: Literal["auto", "numpy", "numba"] = "auto",
                      show_progress: bool | None = None) -> CrossingResponse:
    """Simulate one vehicle crossing a bridge over a road profile.

    Parameters
    ----------
    bridge : Bridge
        E.g. :class:`~vbictl.SimplySupportedBeam`.
    vehicle : Vehicle
        E.g. :class:`~vbictl.SprungMass`.
    profile : None, Profile or (distance, elevation)
        The road elevation (m) along the path; ``None`` is a smooth road. It must
        cover every axle from the start (front axle at station 0) to the end.
    speed : float
        Constant vehicle speed (m/s), > 0.
    bridge_start : float
        Station of the span's first support (m); the approach is ``[0, bridge_start]``.
    duration : float, optional
        Simulated time (s); overrides ``until``.
    until : "exit", "profile_end" or float
        End of the crossing: when the last axle leaves the span, at the end of
        the profile, or when the front axle reaches a station (m).
    dt : float, optional
        Largest time step (s). ``None`` takes 50 steps per period of the highest
        coupled frequency; a step coarser than 8 per period is an error. The
        grid also has a node at every profile sample under each axle and at
        span entry and exit, so steps can be shorter than ``dt``.
    start : {"slope", "rest", "equilibrium"} or array_like
        How the vehicle starts (see :func:`start_state`): ``"slope"`` (default) in
        static equilibrium riding its contact point (``z = zc``, ``z' = zc'``: no
        spring or damper force beyond the static one), ``"rest"`` with the body still
        (``z = zc``, ``z' = 0``; the study notes' start), ``"equilibrium"`` the coupled
        system in static equilibrium, or the vehicle's (or the full) state. On a
        profile whose first interval is unusually steep ``"slope"`` carries that slope
        into the body velocity; give an approach long enough for the start transient
        to decay (about ``1 / (zeta omega)`` of travel) or another start.
    initial_state : array_like, optional
        The bridge's modal state (displacements, then velocities; e.g. the previous
        crossing's ``final_bridge_state``), default at rest; or the full state (bridge,
        then vehicle states), which fixes the vehicle too (``start`` stays default).
    output_points : array_like, optional
        Span stations (m) where the deflection is output; default midspan.
    method : {"fast", "reference"}
        The batched RK4 engine or ``control.input_output_response`` on
        :func:`vbictl.interconnect` (DOP853, rtol 1e-10, atol 1e-14, ``max_step``
        the largest grid step).
    solve_ivp_kwargs : dict, optional
        With ``method="reference"``: overrides of those ``scipy.integrate.solve_ivp``
        options (python-control's keyword).
    backend : {"auto", "numpy", "numba"}
        With ``method="fast"``: the engine's implementation -- the numba kernel
        (``pip install vbictl[fast]``), the pure-numpy loop, or numba when it
        is importable. They agree to rounding (see ``docs/performance.md``).
    show_progress : bool or None
        With ``method="reference"``, which can take minutes: a progress bar (tqdm) of the
        simulated time; ``None`` shows it only on a terminal.

    Returns
    -------
    CrossingResponse

    Examples
    --------
    Fryba's moving force on the notes' 140 ft bridge, one mode:

    >>> import vbictl as vb
    >>> from vbictl.units import ft, inch, lbf, slinch
    >>> L = 140 * ft
    >>> bridge = vb.SimplySupportedBeam(L, 34.5908e12 * lbf * inch**2, 2000 * slinch / L)
    >>> resp = vb.crossing_response(bridge, vb.MovingForce(1e5), speed=720 * inch)
    >>> round(resp.daf(), 3)
    1.071
    """
    check_models(bridge, vehicle)
    speed = check.positive("speed", speed)
    bridge_start = check.real("bridge_start", bridge_start)
    check.choice("method", method, ("fast", "reference"))
    profile = as_profile(profile)
    x_end = travel_end(bridge, vehicle, speed, bridge_start, duration, until, profile)
    check_coverage(profile, axle_layout(vehicle), x_end)
    dt = _resolve_dt(bridge, vehicle, speed, dt)
    x, xs, axles, phi, dphi, pts = geometry(bridge, vehicle, profile, bridge_start, x_end,
                                              speed * dt, output_points)
    y0 = start_vector(bridge, vehicle, profile, speed, bridge_start, initial_state,
                      check_start(start))
    if initial_state is None:
        _warn_start_on_span(StartContact.of(bridge, vehicle, bridge_start), bridge,
                            bridge_start, start, stacklevel=2)
    labels = signal_labels(bridge, vehicle, pts)
    r_nodes, g_nodes = profile_tables(profile, np.concatenate([xs[0], xs[2][-1:]]), axles)
    inputs = np.concatenate([r_nodes, speed * g_nodes], axis=1).T
    phi_out = bridge.output_shapes(pts)
    lm = vehicle.linear_model()
    block, accel = _engine.vehicle_block(lm)
    r, g = profile_tables(profile, xs, axles)
    if method == "reference":
        resp = _reference(bridge, vehicle, profile, speed, bridge_start, x, y0, pts,
                          labels, inputs, solve_ivp_kwargs, show_progress)
        resp._set_left_limits(*left_limits(lm, block, accel, speed, resp.x.T, phi[2], dphi[2],
                                           r[2], g[2]))
        return resp
    problem = _engine.EngineProblem(
        h=np.diff(x), phi=phi, dphi=dphi, r=r[:, :, None], g=g[:, :, None], phi_out=phi_out,
        M=bridge.modal_mass[None], C=bridge.modal_damping[None],
        K=bridge.modal_stiffness[None], speed=np.array([speed]), vehicle=block[None],
        accel=accel[None], W=lm.static_load[None], y0=y0[None])
    out = _engine.run(problem, record="full", backend=backend)
    y = out["y"][:, 0]
    w = y[:, :bridge.n_modes] @ phi_out.T
    contact = lm.static_load - out["f"][:, 0]
    outputs = np.concatenate([w, contact, out["accel"][:, 0]], axis=1).T
    resp = CrossingResponse(x / speed, outputs, y.T, inputs, labels=labels, position=x,
                            bridge=bridge, vehicle=vehicle, speed=speed,
                            bridge_start=bridge_start, output_points=pts, method="fast",
                            check_lift_off=False)
    resp._set_left_limits(*left_limits(lm, block, accel, speed, y, phi[2], dphi[2], r[2], g[2]))
    return resp


def _reference(bridge, vehicle, profile, speed, bridge_start, x, y0, pts, labels, inputs,
               solve_ivp_kwargs, show_progress=None):
    from tqdm.auto import tqdm

    from .coupling import interconnect

    sys = interconnect(bridge, vehicle, speed, bridge_start=bridge_start, output_points=pts)
    t_nodes = x / speed
    axles = axle_layout(vehicle)
    # The profile rate is piecewise constant: give the interpolating input
    # function a second point just before each node so the jump is (almost)
    # instantaneous instead of a ramp over a whole step.
    eps = 1e-9 * np.min(np.diff(t_nodes))
    t_in = np.sort(np.concatenate([t_nodes, t_nodes[1:] - eps]))
    x_in = t_in * speed
    # Evaluate one-sided: points just before a node take the previous interval.
    x_eval = np.where(np.isin(t_in, t_nodes), x_in + 1e-10 * np.min(np.diff(x)), x_in)
    r, g = profile_tables(profile, x_eval, axles)
    u = np.concatenate([r, speed * g], axis=1).T
    options = {"rtol": 1e-10, "atol": 1e-14, "max_step": float(np.max(np.diff(t_nodes)))}
    options.update(solve_ivp_kwargs or {})
    # python-control's integration can run for minutes: show how far it has come, by the time
    # its right-hand side is asked for (the solver only moves forward through accepted steps)
    total = float(t_nodes[-1])
    bar = tqdm(total=total, desc="reference (python-control)", unit="s", leave=False,
               bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s simulated [{elapsed}<{remaining}]",
               disable=None if show_progress is None else not show_progress)
    rhs, seen = sys._rhs, [0.0]

    def tracked(t, x, u):
        if t > seen[0] + 1e-3 * total:
            bar.update(t - seen[0])
            seen[0] = t
        return rhs(t, x, u)

    sys._rhs = tracked
    try:
        resp = ct.input_output_response(sys, t_in, u, X0=y0, t_eval=t_nodes,
                                        solve_ivp_method="DOP853", solve_ivp_kwargs=options)
    finally:
        bar.close()
    if not resp.success:  # pragma: no cover - solver failure is reported, not hidden
        raise RuntimeError(f"reference solver failed: {resp.message}")
    order = [sys.output_labels.index(lab) for lab in labels["outputs"]]
    return CrossingResponse(t_nodes, resp.outputs[order], resp.states, inputs, labels=labels,
                            position=x, bridge=bridge, vehicle=vehicle, speed=speed,
                            bridge_start=bridge_start, output_points=pts, method="reference",
                            check_lift_off=False)


# --------------------------------------------------------------------------- batches
class BatchResult(dict):
    """Summary metrics of a batch of crossings: a dict of arrays, one value per member.

    Keys: ``max_displacement`` (m, magnitude), ``min_deflection``,
    ``max_deflection`` (m, signed), ``daf`` (with ``static``, ``window``,
    ``sense`` and ``point`` of the call), ``max_contact_force``, ``min_contact_force`` (N),
    ``max_vehicle_acceleration`` (m/s^2), ``lift_off`` (bool), ``final_state``.
    Arrays over output points or axles keep that axis last when it is longer than 1.
    """


def _broadcast_members(name, value, size):
    if isinstance(value, (list, tuple)):
        if size is not None and len(value) != size:
            raise ValueError(f"{name}: {len(value)} values given, but the batch has {size} members")
        return list(value)
    return None


def batch_crossings(bridges: Bridge | Sequence[Bridge], vehicles: Vehicle | Sequence[Vehicle],
                    profiles: RoadProfile | Sequence[Profile] = None,
                    speeds: float | ArrayLike | None = None, *, bridge_start: float = 0.0,
                    until: Until = "exit", dt: float | None = None,
                    output_points: ArrayLike | None = None,
                    static: Literal["model", "beam"] = "model",
                    window: None | str | tuple[float, float] = None,
                    sense: Literal["down", "up", "abs"] = "down",
                    point: int | Literal["all", "max"] = "all", start: Start = "slope",
                    initial_states: ArrayLike | None = None,
                    backend: Literal["auto", "numpy", "numba"] = "auto") -> BatchResult:
    """Run many crossings as one vectorised batch and keep their summary metrics.

    Members share the geometry -- bridge type, length and mode shapes,
    ``bridge_start``, axle layout, output points -- and differ in everything
    else: bridge and vehicle parameters, speeds and profiles. Each argument is
    either one value for all members or a list (array, for ``speeds``) with one
    value per member.

    Parameters
    ----------
    bridges : Bridge or list of Bridge
    vehicles : Vehicle or list of Vehicle (same type and axle layout)
    profiles : None, Profile or list of Profile
    speeds : float or array_like (m/s)
    bridge_start, until, output_points
        As in :func:`crossing_response` (``until`` "exit" or a station).
    dt : float, optional
        Largest time step (s) for every member; the shared position step is
        the smallest ``speed * dt`` over the batch.
    static, window, sense
        DAF reference, window and sense, as in :meth:`CrossingResponse.daf`
        (``static``: ``"model"``, ``"beam"`` or numbers).
    point : "all", "max" or int
        The DAF's output point: every one (an axis of length ``n_out`` when it
        is longer than 1), the largest, or one by index.
    start : {"slope", "rest", "equilibrium"} or array_like
        How every vehicle starts, as in :func:`crossing_response`; an array is one
        state for all members or ``(B, ...)``, one row each.
    initial_states : array_like, optional
        ``(B, n_states)`` (full states) or ``(B, 2 n_modes)`` (bridge states), as
        ``initial_state`` of :func:`crossing_response`.
    backend : {"auto", "numpy", "numba"}
        The engine's implementation, as in :func:`crossing_response`.

    Returns
    -------
    BatchResult

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> res = vb.batch_crossings(b, vb.MovingForce(1e5), speeds=np.array([10.0, 20.0, 30.0]))
    >>> res["daf"].round(3)
    array([1.05 , 1.1  , 1.174])
    """
    sizes = {len(v) for v in (bridges, vehicles, profiles) if isinstance(v, (list, tuple))}
    if speeds is None:
        raise ValueError("speeds is required (m/s)")
    speeds = np.atleast_1d(check.finite_array("speeds", speeds))
    if speeds.size == 0:
        raise ValueError("speeds must hold at least one speed (m/s)")
    if speeds.ndim != 1:
        raise ValueError(f"speeds must be a number or a 1-D array, got shape {speeds.shape}")
    if speeds.size > 1:
        sizes.add(speeds.size)
    if len(sizes) > 1:
        raise ValueError(f"batch arguments disagree on the number of members: {sorted(sizes)}")
    B = sizes.pop() if sizes else 1
    if np.any(speeds <= 0):
        raise ValueError(f"speeds must be > 0, got {speeds.min():g}")
    speeds = np.broadcast_to(speeds, (B,)).astype(float)
    bridge_list = bridges if isinstance(bridges, (list, tuple)) else [bridges] * B
    vehicle_list = vehicles if isinstance(vehicles, (list, tuple)) else [vehicles] * B
    profile_list = (profiles if isinstance(profiles, (list, tuple)) else [profiles] * B)
    profile_list = [as_profile(p) for p in profile_list]
    # A study's members share model objects (one bridge or vehicle per distinct value):
    # each model's checks, matrices and blocks are made once and indexed per member --
    # per member they were a third of a sweep's time outside the engine.
    for b, v in {(id(b), id(v)): (b, v) for b, v in zip(bridge_list, vehicle_list)}.values():
        check_models(b, v)
    ref_b, ref_v = bridge_list[0], vehicle_list[0]
    b_index, b_distinct = _distinct(bridge_list)
    v_index, v_distinct = _distinct(vehicle_list)
    lm_distinct = [v.linear_model() for v in v_distinct]
    lms = [lm_distinct[i] for i in v_index]
    check_shared_geometry(bridge_list, vehicle_list, [lm.A.shape[0] for lm in lms])
    bridge_start = check.real("bridge_start", bridge_start)
    if isinstance(until, str) and until != "exit":
        raise ValueError("batch_crossings: until must be 'exit' or a station (m)")
    x_end = travel_end(ref_b, ref_v, 1.0, bridge_start, None, until, None)
    blocks = [_engine.vehicle_block(lm) for lm in lm_distinct]
    M = np.stack([b.modal_mass for b in b_distinct])[b_index]
    C = np.stack([b.modal_damping for b in b_distinct])[b_index]
    K = np.stack([b.modal_stiffness for b in b_distinct])[b_index]
    V = np.stack([blk[0] for blk in blocks])[v_index]
    # The shared position step serves the member that needs the finest one: its
    # default step, or the user's dt, checked against the highest frequency of all.
    # It depends on each member's bridge, vehicle and speed only, and is the extreme over
    # them: a Monte Carlo's members (one bridge, vehicle and speed) are one member here
    once = [a[_distinct_members(b_index, v_index, speeds)] for a in (M, C, K, V, speeds)]
    if dt is None:
        h_max = _default_step(ref_b, axle_layout(ref_v), *once)
    else:
        freqs = _highest_frequencies(ref_b, axle_layout(ref_v), *once, dt)
        h_max = float(speeds.min() * _dt_from_frequency(float(freqs.max()), dt))
    shared_profile = all(p is profile_list[0] for p in profile_list)
    distinct = list({id(p): p for p in profile_list}.values())
    # coverage is a matter of the stations: once per distinct first and last one
    for p in {(p.start, p.end) if p is not None else None: p for p in distinct}.values():
        check_coverage(p, axle_layout(ref_v), x_end)
    x, xs, axles, phi, dphi, pts = geometry(ref_b, ref_v, distinct, bridge_start, x_end,
                                              h_max, output_points, members=B, full=False)
    check.choice("sense", sense, DAF_SENSES)
    _check_point(point, pts.size)
    # the start is shared geometry: the shapes once, the road once per distinct profile
    contact = StartContact.of(ref_b, ref_v, bridge_start)
    if initial_states is None:
        _warn_start_on_span(contact, ref_b, bridge_start, start, stacklevel=2)
    r0, g0 = start_tables(distinct, contact.axles)  # (1, members, na)
    road0 = {id(p): i for i, p in enumerate(distinct)}
    if initial_states is None:
        rows = [None] * B
    else:
        rows = check.finite_array("initial_states", initial_states, ndim=2)
        if rows.shape[0] != B:
            raise ValueError(f"initial_states needs {B} rows, got {rows.shape[0]}")
    how = check_start(start, batch=True)
    if isinstance(how, str) or how.ndim == 1:
        how = [how] * B
    elif how.shape[0] != B:
        raise ValueError(f"start needs {B} rows (one per member), got {how.shape[0]}")
    W = np.stack([lm.static_load for lm in lm_distinct])[v_index]
    # A named start is one state per distinct vehicle, road, speed (and bridge, for
    # "equilibrium"): a sweep's grid repeats each many times, so each is made once; and
    # the roads and speeds of one vehicle (and bridge) in one call (a Monte Carlo's
    # members differ by their roads alone, a sweep's by speeds: a call a member was ~10 us)
    named: dict = {}  # (vehicle, start, bridge) -> {(road, speed): members}
    states: list = [None] * B
    for i, (b, v, p, s_, row, h) in enumerate(zip(bridge_list, vehicle_list, profile_list,
                                                  speeds, rows, how, strict=True)):
        if row is None and isinstance(h, str):
            key = (id(v), h, id(b) if h == "equilibrium" else None)
            named.setdefault(key, {}).setdefault((road0[id(p)], float(s_)), []).append(i)
        else:
            k = road0[id(p)]
            states[i] = contact.state(v, lms[i].A.shape[0], r0[0, k], g0[0, k], s_, row, h,
                                      b.modal_stiffness, lms[i].static_load)
    for group in named.values():
        i = next(iter(group.values()))[0]
        roads = [k for k, _ in group]
        ys = contact.named_states(vehicle_list[i], lms[i].A.shape[0], r0[0, roads],
                                  g0[0, roads], np.array([s_ for _, s_ in group])[:, None],
                                  how[i], bridge_list[i].modal_stiffness, lms[i].static_load)
        for y, members_ in zip(ys, group.values()):
            for j in members_:
                states[j] = y
    y0 = np.stack(states)
    accel = np.stack([blk[1] for blk in blocks])[v_index]
    mask = _window_mask(x - bridge_start, window, ref_b.length)
    if not mask.any():  # as CrossingResponse.daf: a DAF over no time point is undefined
        raise ValueError(f"window {window!r} contains no time point of these crossings")
    # Members with their own profiles carry their own roads: tables (r and g at three
    # stages: 48 bytes per node and axle, 240 KB a member at 5,000 nodes) or, on one
    # sample grid, their samples, from which a kernel reading tables makes them: they run
    # in groups whose tables stay within TABLE_BYTES, so memory does not grow with the batch.
    if shared_profile:
        shared = profile_tables(profile_list[0], xs, axles)
        step = B
    else:
        step = max(1, int(TABLE_BYTES // (48 * xs.shape[1] * axles[0].size)))
    if isinstance(static, str):
        check.choice("static", static, STATIC_CONVENTIONS)
        statics = _nonzero_static(_static_references(bridge_list, vehicle_list, W, K,
                                                     static, pts), pts, ref_b)
    else:
        statics = _static_numbers(static, pts.size)[None]
    outs = []
    for b0 in range(0, B, step):
        sl = slice(b0, b0 + step)
        road = None
        if shared_profile:
            r, g = shared[0][:, :, None], shared[1][:, :, None]
        else:  # the samples where the kernel reads them itself, else the tables
            road = road_samples(profile_list[sl], xs, axles, backend=backend)
            r, g = (None, None) if road is not None else member_tables(
                profile_list[sl], xs, axles, backend=backend)
        problem = _engine.EngineProblem(
            h=np.diff(x), phi=phi, dphi=dphi, r=r, g=g, phi_out=ref_b.output_shapes(pts),
            M=M[sl], C=C[sl], K=K[sl], speed=speeds[sl], vehicle=V[sl], accel=accel[sl],
            W=W[sl], y0=y0[sl], road=road)
        outs.append(_engine.run(problem, record="summary", window=mask, backend=backend))
    out = outs[0] if len(outs) == 1 else {k: np.concatenate([o[k] for o in outs], axis=0)
                                          for k in outs[0]}

    def squeeze(a):
        return a[:, 0] if a.ndim == 2 and a.shape[1] == 1 else a

    daf = _sensed_peak(out["w_max_window"], out["w_min_window"], sense) / statics
    result = BatchResult(
        max_displacement=squeeze(np.maximum(out["w_max"], -out["w_min"])),
        max_deflection=squeeze(out["w_max"]), min_deflection=squeeze(out["w_min"]),
        daf=squeeze(daf) if point == "all" else daf.max(axis=1) if point == "max"
        else daf[:, point],
        # Extremes over both sides of every node: the damper force jumps at profile samples.
        max_contact_force=squeeze(np.maximum(out["contact_max"], out["contact_left_max"])),
        min_contact_force=squeeze(np.minimum(out["contact_min"], out["contact_left_min"])),
        max_vehicle_acceleration=squeeze(np.maximum(out["accel_abs_max"],
                                                    out["accel_left_abs_max"])),
        lift_off=np.any(np.minimum(out["contact_min"], out["contact_left_min"]) < 0, axis=1),
        final_state=out["final_state"])
    log = _LiftOffLog.active()
    if log is not None:
        log.note([np.nan if hit else None for hit in result["lift_off"]])
    elif result["lift_off"].any():
        warnings.warn(f"wheel lift-off in {int(result['lift_off'].sum())} of {B} crossings "
                      "(see the 'lift_off' entry)", LiftOffWarning, stacklevel=2)
    return result


def _distinct(models) -> tuple[np.ndarray, list]:
    """``(index, distinct)``: the distinct objects of ``models`` (by identity, in order of
    first appearance) and each member's index into them."""
    first: dict = {}
    index = np.array([first.setdefault(id(m), len(first)) for m in models], dtype=np.intp)
    return index, list({id(m): m for m in models}.values())


# --------------------------------------------------------------------------- the notes' scheme
def notes_euler_response(bridge: Bridge, vehicle: Vehicle, profile: RoadProfile,
                         speed: float, *, bridge_start: float = 0.0, x_end: float | None = None,
                         convective: bool = False, substeps: int = 1, start: Start = "slope",
                         initial_state: ArrayLike | None = None):
    """The study notes' own integration scheme, to reproduce their numbers -- not for new work.

    Forward Euler with one step per profile sample (``dt = dx / v / substeps``)
    and, unless ``convective=True``, without the ``v phi' q`` term of the contact
    rate -- the two differences the notes' scripts have from
    :func:`crossing_response`. Forward Euler multiplies an undamped mode's amplitude
    by ``sqrt(1 + (omega dt)^2)`` every step, so it inflates the bridge response
    and is usable only for low modes.

    Parameters
    ----------
    bridge : Bridge
        Any modal bridge (the notes: one sine mode).
    vehicle : SprungMass
        The notes' 1-DOF vehicle.
    profile : Profile
        The road; the vehicle starts at its first station.
    speed : float
        (m/s).
    bridge_start : float
        Station of the first support (m).
    x_end : float, optional
        Last station (m); default the span's end.
    convective : bool
        Include ``v phi' q`` (the notes did not).
    substeps : int
        Steps per profile sample (the notes: 1).
    start, initial_state
        How the crossing starts, as in :func:`crossing_response` (at the profile's
        first station; without ``convective`` the ``"slope"`` start leaves out the
        ``v phi' q`` term too). The notes' tables are reproduced with ``"rest"``.

    Returns
    -------
    pandas.DataFrame
        ``position``, ``time``, ``deflection`` (midspan, upward), ``contact_force``,
        ``vehicle_acceleration`` at every step.

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    >>> truck = vb.SprungMass.from_frequency(4e3, 3.0, 0.2)
    >>> road = vb.Profile(np.zeros(401), dx=0.05)
    >>> euler = notes_euler_response(b, truck, road, 20.0)
    >>> rk4 = crossing_response(b, truck, None, 20.0)
    >>> bool(abs(euler["deflection"].min()) > rk4.max_displacement)  # Euler adds energy
    True
    """
    import pandas as pd

    from .vehicles import SprungMass

    check_models(bridge, vehicle)
    if not isinstance(vehicle, SprungMass):
        raise TypeError("notes_euler_response reproduces the notes' 1-DOF vehicle: give a "
                        f"SprungMass, got {type(vehicle).__name__}")
    profile = as_profile(profile)
    speed = check.positive("speed", speed)
    substeps = check.positive_int("substeps", substeps)
    x_end = bridge_start + bridge.length if x_end is None else check.real("x_end", x_end)
    dt = profile.dx / speed / substeps
    x = profile.start + speed * dt * np.arange(int(np.floor((x_end - profile.start)
                                                            / (speed * dt))) + 1)
    check_coverage(profile, (np.zeros(1), np.ones(1)), float(x[-1]))
    M, C, K = bridge.modal_mass, bridge.modal_damping, bridge.modal_stiffness
    m, k, c = vehicle.mass, vehicle.stiffness, vehicle.damping
    W = vehicle.weight
    phi, dphi = bridge.mode_shapes(x - bridge_start), bridge.mode_slopes(x - bridge_start)
    r = profile.elevation_at(x)
    rd = speed * profile.slope_at(np.minimum(x, profile.end - 1e-9 * profile.dx))
    phi_mid = bridge.mode_shapes(bridge.length / 2)
    contact = StartContact.of(bridge, vehicle, bridge_start, x0=float(x[0]))
    if not convective:
        contact = replace(contact, dphi=np.zeros_like(contact.dphi))
    n = M.size
    y0 = contact.state(vehicle, 2, r[:1], rd[:1] / speed, speed, initial_state,
                       check_start(start), K, np.array([W]))
    q, qd, (z, zd) = y0[:n], y0[n:2 * n], y0[2 * n:]
    w, force, acc = (np.empty(x.size) for _ in range(3))
    for i in range(x.size):  # deliberately the notes' explicit loop
        zc = r[i] + phi[i] @ q
        zcd = rd[i] + phi[i] @ qd + (speed * dphi[i] @ q if convective else 0.0)
        f = k * (z - zc) + c * (zd - zcd)
        w[i], force[i], acc[i] = phi_mid @ q, W - f, -f / m
        qdd = (phi[i] * (f - W) - C * qd - K * q) / M
        q, qd, z, zd = q + dt * qd, qd + dt * qdd, z + dt * zd, zd + dt * acc[i]
    return pd.DataFrame({"position": x, "time": (x - x[0]) / speed, "deflection": w,
                         "contact_force": force, "vehicle_acceleration": acc})
