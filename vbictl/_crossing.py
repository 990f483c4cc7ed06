"""The crossing builder: everything a crossing needs before the engine runs, as arrays.

Private, in the simulation layer, below :mod:`vbictl.simulate` (the public face) and
:mod:`vbictl._engine` (arrays in, arrays out), above the models and profiles. It owns

- the checks every simulator shares (:func:`check_models`, :func:`as_profile`,
  :func:`check_start`, :func:`check_coverage`, :func:`check_size`);
- the grid: the axles' layout, the breakpoints (profile samples under each axle, span
  entry and exit), the front-axle stations of every RK4 stage (:func:`geometry`);
- the profile tables under the axles (:func:`profile_tables`, :func:`member_tables`);
- the start state (:class:`StartContact`, :func:`start_vector`) and the left limits at
  the nodes (:func:`left_limits`);
- **the** contact kinematics (:func:`contact_kinematics`), DESIGN.md 2, used by the
  numpy engine's stage, the start state, the left limits and :func:`vbictl.interconnect`.
  The numba kernels write the same sums out as loops (:mod:`vbictl._engine_numba`
  says where); ``tests/test_crossing.py`` checks them against this function.

Names without a leading underscore are this module's interface to the rest of the
package (``__all__``); it imports nothing from the layers above it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from . import _validation as check
from ._lti import indexed
from .bridges import Bridge, LumpedBridge, SimplySupportedBeam
from .profiles import Profile
from .profiles.profile import _row_block, _stacked
from .vehicles import Vehicle

__all__ = ["START_CONVENTIONS", "StartContact", "as_profile", "axle_layout", "breakpoints",
           "check_coverage", "check_models", "check_shared_geometry", "check_size",
           "check_start", "contact_kinematics", "geometry", "left_limits", "member_tables",
           "memory_limit", "position_grid", "profile_tables", "signal_labels",
           "stage_positions", "start_tables", "start_vector", "travel_end"]


# --------------------------------------------------------------------------- kinematics
def _project(phi, q):
    """``sum_j phi[..., a, j] q[..., j]``: shapes shared by every row of ``q`` (``(na, n)``:
    the engine's batch, one state) or one set per row (``(..., na, n)``: the nodes of a
    recorded crossing). Each layout keeps the contraction it always had, so every number
    stays what it was (a matrix product and ``einsum`` round differently)."""
    if phi.ndim == 2:
        return q @ phi.T
    return np.einsum("...an,...n->...a", phi, q)


def contact_kinematics(r, g, phi, dphi, q, qd, speed):
    """Elevation and rate of the contact points, ``(zc, zc_dot)`` (DESIGN.md 2)::

        zc     = r + Phi q
        zc_dot = v (r' + Phi' q) + Phi q_dot

    the road plus the bridge's deflection under each axle, and its time rate with the
    convective ``v phi' q`` term.

    Parameters
    ----------
    r, g : ndarray (..., na)
        Profile elevation under each axle (m) and its rate per unit travel of the
        reference point (``ratio r'(station)``).
    phi, dphi : ndarray (na, n) or (..., na, n)
        Mode shapes at the axles and their slopes per unit travel (times each axle's
        speed ratio): one set for every row of ``q``, or one per row.
    q, qd : ndarray (..., n)
        Modal displacements and velocities.
    speed : float or ndarray broadcasting against ``g``
        Speed of the reference point (m/s): turns the rates per unit travel into time
        rates. ``1`` when ``g`` and ``dphi`` are time rates already (the python-control
        kinematics block receives ``r_dot = v r'``).
    """
    zc = r + _project(phi, q)
    zcd = speed * (g + _project(dphi, q)) + _project(phi, qd)
    return zc, zcd


def as_profile(profile) -> Profile | None:
    if profile is None or isinstance(profile, Profile):
        return profile
    if isinstance(profile, tuple) and len(profile) == 2:
        return Profile.from_samples(profile[0], profile[1])
    raise TypeError("profile must be None (a smooth road), a vbictl.Profile or a "
                    f"(distance, elevation) pair of arrays; got {type(profile).__name__}")


def check_models(bridge, vehicle):
    if not isinstance(bridge, Bridge):
        raise TypeError(f"bridge must be a vbictl Bridge, got {type(bridge).__name__}")
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a vbictl Vehicle, got {type(vehicle).__name__}")


def position_grid(x_end, h_max, breakpoints) -> np.ndarray:
    """Front-axle stations from 0 to ``x_end``: every breakpoint, intervals split to <= h_max."""
    pts = np.asarray(breakpoints, dtype=float)
    pts = np.unique(np.concatenate([[0.0, x_end], pts[(pts > 0) & (pts < x_end)]]))
    # Merge breakpoints closer than a tiny fraction of a step (rounding of
    # station arithmetic), which would otherwise make zero-length steps.
    keep = np.concatenate([[True], np.diff(pts) > 1e-9 * h_max])
    pts = pts[keep]
    pts[-1] = x_end
    gaps = np.diff(pts)
    counts = np.maximum(1, np.ceil(gaps / h_max - 1e-9).astype(int))
    # every gap split into `count` equal steps, without a Python loop over the gaps
    first = np.repeat(np.cumsum(counts) - counts, counts)
    frac = (np.arange(counts.sum()) - first) / np.repeat(counts, counts)
    return np.concatenate([np.repeat(pts[:-1], counts) + np.repeat(gaps, counts) * frac,
                           [x_end]])


def axle_layout(vehicle) -> tuple[np.ndarray, np.ndarray]:
    """``(offsets, speed_ratios)`` of the axles: axle ``i`` is at road station
    ``ratio_i x - offset_i`` when the reference point has travelled ``x = v t``."""
    return (np.asarray(vehicle.axle_offsets, dtype=float),
            np.asarray(vehicle.axle_speed_ratios, dtype=float))


def breakpoints(bridge, profiles, axles, bridge_start, x_end):
    """Stations where an input of the step has a kink: span entry and exit of each axle, and
    every sample of each profile (a Profile, None, or a list of them) under each axle."""
    off, rho = axles
    pts = [(bridge_start + off) / rho, (bridge_start + bridge.length + off) / rho]
    if not isinstance(profiles, list):
        profiles = [profiles]
    # profiles on one sample grid (a Monte Carlo's realisations) have the same samples'
    # stations: once per grid (per profile, the sort of their union was 5 % of a study)
    grids = {(p.start, p.dx, len(p)): p for p in profiles if p is not None}
    for profile in grids.values():
        for o, r in zip(off, rho):
            # Profile samples under this axle: its station r x - o on a sample.
            k0 = max(0, int(np.floor((0.0 - o - profile.start) / profile.dx)))
            k1 = min(len(profile) - 1,
                     int(np.ceil((r * x_end - o - profile.start) / profile.dx)))
            pts.append((profile.start + profile.dx * np.arange(k0, k1 + 1) + o) / r)
    return np.concatenate([np.atleast_1d(p) for p in pts])


def stage_positions(x, breaks) -> np.ndarray:
    """(3, S) front-axle stations of the RK4 stages: start, middle, end.

    At a node on a breakpoint (``breaks``; the first and last node always) the stages
    read one-sided limits, ``1e-9 h`` inside the step; elsewhere the node itself, so a
    step's end tables equal the next step's start tables and the compiled kernels reuse
    the left limits they computed there as the next first stage.
    """
    h = np.diff(x)
    kink = np.isin(x, breaks)
    kink[[0, -1]] = True
    delta = 1e-9 * h
    return np.stack([x[:-1] + np.where(kink[:-1], delta, 0.0), x[:-1] + 0.5 * h,
                     x[1:] - np.where(kink[1:], delta, 0.0)])


def check_coverage(profile, axles, x_end):
    off, rho = axles
    lo, hi = float(np.min(-off)), float(np.max(rho * x_end - off))
    if profile is not None and (lo < profile.start - 1e-9 or hi > profile.end + 1e-9):
        raise ValueError(
            f"profile {profile.name or ''} covers stations {profile.start:g} to {profile.end:g} m "
            f"but the crossing needs {lo:g} to {hi:g} m (the vehicle starts at 0; "
            f"lengthen the profile or shorten the crossing)".replace("  ", " "))


def profile_tables(profile, xs, axles):
    """Elevation under each axle and its rate per unit reference travel,
    ``ratio r'(station)`` (the time rate is ``v`` times this)."""
    off, rho = axles
    axle = rho * xs[..., None] - off  # (..., na)
    if profile is None:
        z = np.zeros(axle.shape)
        return z, z
    return profile.elevation_at(axle), rho * profile.slope_at(axle)


def _stage_intervals(profile, xs, axles):
    """``(k, frac, k0, k1)``: the sample interval of each axle at each stage point
    (``xs.shape + (na,)``, counted from sample ``k0``) and its fraction of the way along
    it, and ``k0:k1``, the samples the points read (the start's one point: two, not the
    road): the same for every profile on ``profile``'s sample grid."""
    off, rho = axles
    k, frac = profile._interval(rho * xs[..., None] - off, "elevation_at")
    k0, k1 = int(k.min()), int(k.max()) + 2
    return k - k0, frac, k0, k1


def member_tables(profiles, xs, axles, backend="numpy"):
    """``(r, g)``, ``xs.shape + (members, na)``: :func:`profile_tables` of each member's
    own profile. Profiles on one sample grid (start, spacing, length: a Monte Carlo's
    realisations) share the interval lookup, done once for the group, and are
    interpolated together -- the same arithmetic on each sample, so the same values. The
    arrays are views of members-last storage, the layout the compiled kernels read.

    ``backend`` (a crossing's, resolved or ``"auto"``): with numba, a group is filled by
    the compiled loop of :mod:`vbictl._tables_numba` (same bits, ~3x faster; ``"auto"``
    takes it once it is compiled). numpy fills the tables in blocks of stage points
    whose ``(points, members)`` work arrays stay in the cache: whole-table temporaries
    (five of 140 MB for 512 members at 5,760 steps) made this 70 % of a Monte Carlo
    chunk's time outside the engine.
    """
    off, rho = axles
    # np.zeros, not zeros_like: the pages come zeroed from the system when first written
    # (zeros_like writes its zeros: 10 % of a Monte Carlo sample's table time)
    shape = xs.shape + (off.size, len(profiles))
    r, g = np.zeros(shape), np.zeros(shape)
    groups: dict = {}
    for i, p in enumerate(profiles):
        if p is not None:  # a smooth road: zeros
            groups.setdefault((p.start, p.dx, len(p)), []).append(i)
    # each point's axle's, a C array of its own: the compiled fills' one signature (a
    # broadcast view is read-only, 'A' layout: a second compilation at the first call)
    ratio = np.array(np.broadcast_to(rho, xs.shape + rho.shape).reshape(-1), dtype=float)
    r_rows, g_rows = r.reshape(-1, r.shape[-1]), g.reshape(-1, g.shape[-1])
    block = max(1, 2 ** 15 // max(1, len(profiles)))
    fill = _compiled_fill(backend) if groups else None
    shifted = _compiled_fill(backend, shifted=True) if len(groups) > 1 else None
    if shifted is not None:
        groups = _fill_shifted(profiles, groups, xs, axles, ratio, shifted, r_rows, g_rows)
    for idx in groups.values():
        first = profiles[idx[0]]
        k, frac, k0, k1 = _stage_intervals(first, xs, axles)
        k, frac = k.reshape(-1), frac.reshape(-1)
        # the group's samples (one copy of their block's columns where they are rows of
        # one: a Monte Carlo chunk's start points were a stack of 512 slices)
        members = [profiles[i] for i in idx]
        if fill is not None:
            fill(np.ascontiguousarray(_stacked(members, k0, k1)), k, frac, ratio,
                 float(first.dx), np.asarray(idx, dtype=np.int64), r_rows, g_rows)
            continue
        e = np.ascontiguousarray(_stacked(members, k0, k1, axis=1))  # (samples, members)
        rise = np.diff(e, axis=0)  # e[k + 1] - e[k], as Profile.elevation_at forms it
        where = idx if len(idx) < len(profiles) else slice(None)
        for p0 in range(0, k.size, block):
            sl = slice(p0, p0 + block)
            kb = k[sl]
            step = rise[kb]
            level = e[kb]
            level += frac[sl, None] * step
            r_rows[sl, where] = level
            step /= first.dx
            step *= ratio[sl, None]
            g_rows[sl, where] = step
    return np.swapaxes(r, -1, -2), np.swapaxes(g, -1, -2)


@dataclass
class RoadSamples:
    """Each member's own road as its samples, for the generated kernels to interpolate at
    the stage points themselves (:func:`road_samples`): the tables of
    :func:`member_tables` are 48 bytes a node and axle a member (140 kB at 2,880 steps
    and 3 axles), written once and read once a crossing -- a Monte Carlo sample's fill was
    35 us and its crossing 20 us slower than on a shared road. The samples are 16 bytes a
    sample (the slopes formed where they are read). :meth:`tables` makes the tables for
    the kernels that read them."""

    # a member's row each: a kernel lane reads its own member's samples in order (members
    # last, the rows' transposition cost more than the tables' fill)
    elevation: np.ndarray  # (B, samples): the members' elevations
    dx: float              # their spacing: a slope is (e[k + 1] - e[k]) / dx, as slope_at
    k: np.ndarray          # (3, S, na) int64: each stage point's sample interval
    frac: np.ndarray       # (3, S, na): its fraction of the way along it
    ratio: np.ndarray      # (na,): each axle's speed ratio
    profiles: list         # what the tables are made from (member_tables)
    xs: np.ndarray
    axles: tuple
    backend: str

    def tables(self):
        """``(r, g)``, :func:`member_tables` of the members' profiles."""
        return member_tables(self.profiles, self.xs, self.axles, backend=self.backend)


def road_samples(profiles, xs, axles, backend="numpy") -> RoadSamples | None:
    """:class:`RoadSamples` of members whose profiles share one sample grid (a Monte
    Carlo's realisations), or None (a smooth road among them, or several grids): their
    tables then. The intervals and fractions are :func:`member_tables`' own, and the
    slopes its ``rise / dx``, so ``r = e[k] + frac (e[k + 1] - e[k])`` and
    ``g = (e[k + 1] - e[k]) / dx ratio`` are the tables' values (to rounding where a kernel
    fuses the product and the sum)."""
    if any(p is None for p in profiles) or len({(p.start, p.dx, len(p)) for p in profiles}) > 1:
        return None
    k, frac, k0, k1 = _stage_intervals(profiles[0], xs, axles)
    found = _row_block(profiles)
    if found is not None:  # rows of one synthesis: their block as it is, read from k0 on
        block, a = found
        e, k = block[a:a + len(profiles)], k + k0
    else:
        e = np.stack([p.elevation[k0:k1] for p in profiles])
    return RoadSamples(e, float(profiles[0].dx), np.ascontiguousarray(k, dtype=np.int64),
                       np.ascontiguousarray(frac, dtype=float),
                       np.ascontiguousarray(axles[1], dtype=float), list(profiles), xs, axles,
                       backend)


def _compiled_fill(backend, shifted: bool = False):
    """:func:`vbictl._tables_numba.fill` (``shifted``: ``fill_shifted``) when ``backend``
    runs numba and, for ``"auto"``, it is compiled (else it starts compiling in the
    background); None: fill with numpy."""
    from ._backend import numba_available

    if backend == "numpy" or not numba_available():
        return None
    from . import _jit, _tables_numba

    kernel, args = ((_tables_numba.fill_shifted, _tables_numba.dummy_shifted_args()) if shifted
                    else (_tables_numba.fill, _tables_numba.dummy_args()))
    if backend == "auto" and not _jit.ready_or_background(kernel, args, _tables_numba.SPEC):
        return None
    return kernel


def _fill_shifted(profiles, groups, xs, axles, ratio, kernel, r_rows, g_rows) -> dict:
    """Fill the tables of the members whose grids differ only in their start and whose
    profiles share their samples (one road shifted, :meth:`vbictl.studies.Scenario`'s
    offsets), each family of grids in one pass of ``kernel``
    (:func:`vbictl._tables_numba.fill_shifted`); returns the groups left to fill."""
    families: dict = {}
    for key, idx in groups.items():
        p = profiles[idx[0]]
        families.setdefault((id(p.elevation), p.dx, len(p)), []).append(key)
    off, rho = axles
    x = None
    for keys in families.values():
        if len(keys) < 2:
            continue
        if x is None:  # the stage points' stations, as _stage_intervals looks them up
            x = np.ascontiguousarray((rho * xs[..., None] - off).reshape(-1), dtype=float)
            lo, hi = float(x.min()), float(x.max())
        members = [i for key in keys for i in groups[key]]
        for key in keys:  # each grid's coverage, with Profile._interval's words if short
            p = profiles[groups[key][0]]
            tol = 1e-9 * max(1.0, abs(p.end), abs(p.start))
            if lo < p.start - tol or hi > p.end + tol:
                p._interval(np.array([lo, hi]), "elevation_at")  # raises, naming the road
        first = profiles[members[0]]
        kernel(np.ascontiguousarray(first.elevation), x,
               np.array([profiles[i].start for i in members]), float(first.dx), ratio,
               np.asarray(members, dtype=np.int64), r_rows, g_rows)
        for key in keys:
            del groups[key]
    return groups


def memory_limit() -> int:
    """Bytes a single simulation may ask for: half the machine's memory (8 GiB if unknown)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2)
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 8 << 30


def check_size(bridge, vehicle, x_end, h_max, n_breakpoints, members=1, profiles=1,
                full=True):
    """Refuse, before allocating, a grid whose tables cannot fit (naming what to change).

    ``profiles``: how many members carry their own profile tables; ``full``: every node's
    states and signals are recorded (a single crossing), not only running extremes.
    """
    nodes = float(np.ceil(x_end / h_max)) + n_breakpoints
    n, na = bridge.n_modes, vehicle.n_axles
    nv = vehicle.n_states
    # shape tables (3 stages x 2), profile tables, the recorded states and signals
    per_node = 8 * (6 * na * n + 6 * na * profiles
                    + (3 * members * (2 * n + nv + 3 * na + 2) if full else 0))
    need = nodes * per_node
    limit = memory_limit()
    if need > limit:
        raise ValueError(
            f"this simulation needs about {need / 2**30:.3g} GiB ({nodes:.3g} grid nodes: a "
            f"position step of {h_max:.3g} m over {x_end:.4g} m of travel, {n} mode(s) x "
            f"{na} axle(s), {members} member(s)); the limit is {limit / 2**30:.3g} GiB (half "
            "this machine's memory). Raise dt or speed, shorten until/duration, keep fewer "
            "n_modes or run fewer members at a time")


def geometry(bridge, vehicle, profiles, bridge_start, x_end, h_max, output_points,
              members=1, full=True):
    axles = axle_layout(vehicle)
    off, rho = axles
    # profiles on the same stations share their breakpoints: count each station once
    points = np.unique(breakpoints(bridge, profiles, axles, bridge_start, x_end))
    n_profiles = len(profiles) if isinstance(profiles, list) else 1
    check_size(bridge, vehicle, x_end, h_max, points.size, members, n_profiles, full)
    x = position_grid(x_end, h_max, points)
    xs = stage_positions(x, points)
    s = rho * xs[..., None] - off - bridge_start  # (3, S, na)
    # d(phi)/d(reference travel): the engine multiplies by v for the convective term
    phi, dphi = bridge.mode_shapes(s), rho[:, None] * bridge.mode_slopes(s)
    return x, xs, axles, phi, dphi, bridge.check_output_points(output_points)


def travel_end(bridge, vehicle, speed, bridge_start, duration, until, profile):
    if duration is not None:
        return check.positive("duration", duration) * speed
    if isinstance(until, str):
        check.choice("until", until, ("exit", "profile_end"))
        off, rho = axle_layout(vehicle)
        if until == "exit":
            end = float(np.max((bridge_start + bridge.length + off) / rho))
            if end <= 0:
                raise ValueError(
                    f"the span, stations {bridge_start:g} to {bridge_start + bridge.length:g} "
                    "m, lies behind the vehicle, which starts at station 0: there is nothing "
                    f"to cross (bridge_start must be > {-bridge.length:g} m)")
            return end
        if profile is None:
            raise ValueError("until='profile_end' needs a profile")
        return float(np.min((profile.end + off) / rho))
    return check.positive("until", until)


#: The named starts of a crossing (see :func:`start_state`).
START_CONVENTIONS = ("slope", "rest", "equilibrium")


def check_start(start, *, batch: bool = False):
    """``start`` as a convention name or a float array (1-D; 2-D, one row per member, in a
    batch); what each size means is checked where the state sizes are known."""
    if isinstance(start, str):
        if start not in START_CONVENTIONS:
            raise ValueError(f"start must be one of {', '.join(map(repr, START_CONVENTIONS))} "
                             f"or an array of states; got {start!r}")
        return start
    if start is None:
        raise TypeError("start must be one of 'slope', 'rest', 'equilibrium' or an array of "
                        "states, got None")
    arr = check.finite_array("start", start)
    if arr.ndim not in ((1, 2) if batch else (1,)):
        rows = " (or 2-D, one row per member)" if batch else ""
        raise ValueError(f"start must be a 1-D array of states{rows}, got shape {arr.shape}")
    return arr


#: How far past the start the start's road rate is read, in sample spacings: the slope
#: ahead of each axle, ``r'(0+)``, as the first step's first stage reads it, whatever the
#: rounding of the station. A road shifted by whole samples puts station 0 on a sample,
#: and ``(0 - start) / dx`` can round to just below it: the slope of the interval behind
#: the vehicle was read (a Monte Carlo over offsets: 11 % off a sample's largest body
#: acceleration with the default "slope" start).
START_SLOPE_REACH = 1e-9


def _start_reach(profiles) -> np.ndarray:
    """The front-axle travel at which the start's rates are read (:data:`START_SLOPE_REACH`
    of the finest spacing)."""
    dx = [p.dx for p in profiles if p is not None]
    return np.array([START_SLOPE_REACH * (min(dx) if dx else 1.0)])


def start_tables(profiles, axles, backend="numpy"):
    """``(r, g)``, ``(1, members, na)``: :func:`member_tables` at the start, each axle's
    elevation at front-axle travel 0 and its rate ahead of it (:data:`START_SLOPE_REACH`)."""
    r, _ = member_tables(profiles, np.array([0.0]), axles, backend=backend)
    _, g = member_tables(profiles, _start_reach(profiles), axles, backend=backend)
    return r, g


def start_vector(bridge, vehicle, profile, speed, bridge_start, initial_state,
                   start="slope"):
    contact = StartContact.of(bridge, vehicle, bridge_start)
    r, _ = profile_tables(profile, np.array([0.0]), contact.axles)
    _, g = profile_tables(profile, _start_reach([profile]), contact.axles)
    lm = vehicle.linear_model()
    return contact.state(vehicle, lm.A.shape[0], r[0], g[0], speed, initial_state, start,
                         bridge.modal_stiffness, lm.static_load)


@dataclass(frozen=True)
class StartContact:
    """The axles' mode shapes at the start (front axle at ``x0``), shared by a batch."""

    axles: tuple
    n: int
    phi: np.ndarray   # (na, n)
    dphi: np.ndarray  # (na, n), times each axle's speed ratio

    @classmethod
    def of(cls, bridge, vehicle, bridge_start, x0=0.0):
        axles = axle_layout(vehicle)
        s = axles[1] * x0 - axles[0] - bridge_start
        return cls(axles, bridge.n_modes, bridge.mode_shapes(s),
                   axles[1][:, None] * bridge.mode_slopes(s))

    def state(self, vehicle, nv, r0, g0, speed, initial_state, start, K, W):
        """The full initial state (see :func:`start_state`): road ``r0`` and slope ``g0``
        under the axles, modal stiffnesses ``K``, static axle loads ``W``; ``start`` already
        through :func:`check_start`."""
        n = self.n
        full = 2 * n + nv
        bridge_state = None
        if initial_state is not None:
            init = check.finite_array("initial_state", initial_state, ndim=1)
            if init.size == full:
                if not (isinstance(start, str) and start == "slope"):
                    raise ValueError(
                        "initial_state is a full state (bridge and vehicle), which fixes the "
                        "vehicle's start too: leave start at 'slope' or give initial_state "
                        f"the bridge part only ({2 * n} values)")
                return init.copy()
            if init.size != 2 * n:
                raise ValueError(
                    f"initial_state must have {full} values (bridge and vehicle states) or "
                    f"{2 * n} (bridge only; the vehicle then starts as start= says); got "
                    f"{init.size}")
            bridge_state = init
        if not isinstance(start, str):
            if start.size == full and bridge_state is None:
                return start.astype(float).copy()
            if start.size != nv:
                raise ValueError(
                    f"start must be 'slope', 'rest', 'equilibrium', the vehicle's {nv} states"
                    + ("" if bridge_state is not None else f" or the full {full}-value state")
                    + f"; got {start.size} values")
            return np.concatenate([np.zeros(2 * n) if bridge_state is None else bridge_state,
                                   start])
        return self.named_states(vehicle, nv, np.asarray(r0)[None], np.asarray(g0)[None], speed,
                                 start, K, W, bridge_state)[0]

    def named_states(self, vehicle, nv, r0, g0, speed, start, K, W, bridge_state=None):
        """:meth:`state` of a named ``start`` (a string) on several roads at once: ``r0``,
        ``g0`` ``(P, na)``, one row per road, ``speed`` a float or ``(P, 1)``, one per
        road; ``(P, 2 n + nv)``, each row the bits of :meth:`state` on that road at that
        speed (the same operations row by row)."""
        n = self.n
        if bridge_state is not None:
            q, qd = bridge_state[:n], bridge_state[n:]
        elif start == "equilibrium":
            # K q = Phi^T (f - W) with no dynamic force f: the model's static deflection
            q, qd = -(self.phi.T @ np.asarray(W, float)) / K, np.zeros(n)
        else:
            q = qd = np.zeros(n)
        zc, zcd = contact_kinematics(r0, g0, self.phi, self.dphi, q, qd, speed)
        if start != "slope":
            zcd = np.zeros(np.shape(zc))
        y = np.empty((zc.shape[0], 2 * n + nv))
        y[:, :n], y[:, n:2 * n] = q, qd
        y[:, 2 * n:] = vehicle._equilibrium_states(zc, zcd)
        return y


def left_limits(lm, block, accel, speed, y, phi_end, dphi_end, r_end, g_end):
    """Contact force and acceleration at each node approached from the left.

    The profile slope (and ``phi'`` at span entry and exit) jumps at the nodes,
    so the damper force jumps by ``c v`` times the slope change; the recorded
    outputs are the right limits. These are the values at the end of the step
    before each node (row 0, which has no step before it, repeats the right limit).
    """
    n = phi_end.shape[-1]
    q, qd, xv = y[1:, :n], y[1:, n:2 * n], y[1:, 2 * n:]
    zc, zcd = contact_kinematics(r_end, g_end, phi_end, dphi_end, q, qd, speed)
    u = np.concatenate([xv, zc, zcd], axis=1)
    na = lm.static_load.size
    f = u @ block[-na:].T
    return lm.static_load - f, u @ accel.T


def signal_labels(bridge, vehicle, pts):
    na = vehicle.n_axles
    n_acc = vehicle.linear_model().Ca.shape[0]
    n = bridge.n_modes
    return {
        "outputs": (indexed("deflection", len(pts)) + indexed("contact_force", na)
                    + indexed("vehicle_acceleration", n_acc)),
        "states": ([f"eta[{j}]" for j in range(n)] + [f"eta_dot[{j}]" for j in range(n)]
                   + list(vehicle.linear_model().state_names)),
        "inputs": indexed("r", na) + indexed("r_dot", na),
    }


def check_shared_geometry(bridges, vehicles, n_states):
    ref_b, ref_v = bridges[0], vehicles[0]
    # a column per axle: a ModalBridge with one path per axle (on_paths) takes no other
    probe = np.repeat(np.linspace(0, ref_b.length, 7)[:, None], ref_v.n_axles, axis=1)
    ref_shape = ref_b.mode_shapes(probe)
    # Sine and lumped shapes follow from the length and mode count alone.
    by_length = isinstance(ref_b, (SimplySupportedBeam, LumpedBridge))
    seen = {id(ref_b)}
    for i, b in enumerate(bridges[1:], 1):
        if id(b) in seen:  # checked at its first member
            continue
        seen.add(id(b))
        if (type(b) is not type(ref_b) or b.n_modes != ref_b.n_modes
                or abs(b.length - ref_b.length) > 1e-9 * ref_b.length
                or (not by_length and not np.allclose(b.mode_shapes(probe), ref_shape))):
            raise ValueError(f"bridges[{i}] differs in type, length or mode shapes from "
                             "bridges[0]; a batch shares its geometry (run separate batches)")
    # one vectorised comparison of the axle layouts of the distinct vehicles (a study's
    # members share vehicle objects), each named by the first member that has it
    first: dict = {}
    for i, (v, n) in enumerate(zip(vehicles, n_states, strict=True)):
        first.setdefault(id(v), (i, v, n))
    members, distinct, sizes = zip(*first.values())
    ref_type, ref_n, ref_na = type(ref_v), n_states[0], ref_v.n_axles
    same = [type(v) is ref_type and n == ref_n and v.n_axles == ref_na
            for v, n in zip(distinct, sizes)]
    if all(same):
        offsets = np.array([v.axle_offsets for v in distinct], dtype=float)
        ratios = np.array([v.axle_speed_ratios for v in distinct], dtype=float)
        same = (np.all(offsets == offsets[0], axis=1) & np.all(ratios == ratios[0], axis=1))
    if not np.all(same):
        i = members[int(np.argmin(same))]
        raise ValueError(f"vehicles[{i}] differs in type or axle layout from vehicles[0]; "
                         "a batch shares its geometry (run separate batches)")
