"""Bridge-aware grinding: the least material that brings a bridge's DAF under a target.

For a linear vehicle on a linear bridge every signal of a crossing -- the
deflection at each output point at every time, the tyre contact force -- is an
affine function of the road profile (DESIGN.md 2). Grinding lowers the profile
by a depth ``d >= 0``, so for every listed vehicle and speed

* the DAF stays at or under the target: ``|w_p(t; z - d)| <= target * static_p``
  at every node of the crossing (inside the DAF window) and output point ``p``;
* the wheel stays on the road: ``N(t; z - d) >= 0`` at every node (both limits);
* the machine can cut the ground surface and it is no rougher than the original
  (:class:`~vbictl.profiles.grinding.GrindingMachine`,
  :func:`~vbictl.profiles.grinding.never_rougher_constraints`), and optionally it
  meets a straightedge specification

are linear constraints on ``d``, and the least removed volume is a linear
program. Its response rows come from :class:`vbictl._linear_crossing.CrossingOperator`
-- the engine's RK4 step written as matrices, exact to rounding, with the rows
of any set of nodes from one adjoint sweep -- so no crossing is simulated per
profile station. HiGHS solves the program with constraint generation: only the
nodes where a response peaks near the limit are written out at first, and the
nodes each solution still violates are added until none is left. The ground
profile is then crossed again with :func:`vbictl.crossing_response` for every
vehicle and speed, and that is the DAF reported (the LP's own model agrees with
it to rounding; :attr:`BridgeGrindResult.lp_difference` says by how much).

When no grinding within the depth limit meets the target, a first program
minimises the worst DAF instead (with the same constraints), and the result says
so: ``feasible=False`` and :attr:`BridgeGrindResult.best_achievable`.

This module is in the studies layer: it uses the simulation and the profiles,
and :mod:`vbictl.assessment` uses it.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np
from scipy import sparse

from . import _validation as check
from ._linear_crossing import CrossingOperator
from .bridges import STATIC_CONVENTIONS, Bridge
from .metrics import AASHTO_DAF, AASHTO_IM, DAF_SENSES, static_reference
from .profiles import Profile, iri
from .profiles.grinding import (
    DEFAULT_MACHINE,
    GrindingInfeasible,
    GrindingMachine,
    _chain,
    _ground_length,
    _trapezoid,
    least_material_depth,
    never_rougher_constraints,
    straightedge_constraints,
)
from .simulate import LiftOffWarning, crossing_response
from .units import mph
from .vehicles import Vehicle

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike

    from .bridges import StaticConvention
    from .metrics import DafSense

__all__ = ["AASHTO_DAF", "AASHTO_IM", "BridgeGrindResult", "grind_for_bridge", "named_vehicles"]

# Rows are written a hair inside the limits so that the solution passes its checks with
# round-off; a solution is accepted when no node exceeds a limit by more than _SLACK of it.
_MARGIN = 1e-6
_SLACK = 1e-7


def named_vehicles(vehicles) -> dict[str, Vehicle]:
    """Vehicles as a dict name -> Vehicle, with names made up where none were given.

    Parameters
    ----------
    vehicles : Vehicle, list of Vehicle or dict
        A list's vehicles are named ``"vehicle 1"``, ``"vehicle 2"``...

    Returns
    -------
    dict

    Examples
    --------
    >>> import vbictl as vb
    >>> list(named_vehicles([vb.MovingForce(1e5), vb.MovingForce(2e5)]))
    ['vehicle 1', 'vehicle 2']
    """
    if isinstance(vehicles, Vehicle):
        vehicles = [vehicles]
    if isinstance(vehicles, dict):
        items = list(vehicles.items())
    elif isinstance(vehicles, (list, tuple)):
        items = [(f"vehicle {i + 1}", v) for i, v in enumerate(vehicles)]
    else:
        raise TypeError("vehicles must be a Vehicle, a list of them or a dict name -> Vehicle; "
                        f"got {type(vehicles).__name__}")
    if not items:
        raise ValueError("vehicles: give at least one vehicle")
    for name, v in items:
        if not isinstance(v, Vehicle):
            raise TypeError(f"vehicles[{name!r}] must be a vbictl Vehicle, got "
                            f"{type(v).__name__}")
    return dict(items)


@dataclass
class BridgeGrindResult:
    """Result of :func:`grind_for_bridge`.

    Attributes
    ----------
    profile : Profile
        The ground profile (never above the original).
    original : Profile
    depth : numpy.ndarray
        Removal depth (m) at each station.
    volume : float
        Material removed per unit width (m^3/m = m^2).
    max_depth, ground_length : float
        Deepest cut and length of road lowered (m).
    target : float
        The DAF every vehicle and speed was to stay under (at most the original's
        worst).
    feasible : bool
        Whether the target was met within the depth limit (else the grind is the
        least material that reaches :attr:`best_achievable`).
    best_achievable : float or None
        With ``feasible=False``: the lowest worst DAF the machine can reach
        (the LP's figure).
    cases : pandas.DataFrame
        One row per vehicle and speed: ``vehicle``, ``speed`` (m/s),
        ``speed_mph``, ``daf_original``, ``daf`` (re-simulated on the ground
        profile with :func:`vbictl.crossing_response`), ``daf_lp`` (the LP's
        model), ``min_contact_force`` (N), ``lift_off``.
    machine : GrindingMachine
    static : str
    window : None, str or tuple
    sense : str
        The DAF conventions of the call (see :meth:`vbictl.CrossingResponse.daf`).
    specs : list of (float, float)
        ``(length, tolerance)`` of the rolling-straightedge specifications also met.
    iri_original, iri : float
        IRI (m/km) of the profile before and after.
    bridge_start, bridge_length : float
        Where the span lies on the profile (m), for the figure.
    lp : dict
        ``variables``, ``rows``, ``nonzeros`` of the last LP, ``rounds`` of
        constraint generation, ``seconds`` (all of the call), ``phases`` (2 when
        the target was infeasible).
    """

    profile: Profile
    original: Profile
    depth: np.ndarray
    volume: float
    max_depth: float
    ground_length: float
    target: float
    feasible: bool
    best_achievable: float | None
    cases: object
    machine: GrindingMachine
    static: StaticConvention
    window: object
    specs: list
    iri_original: float
    iri: float
    bridge_start: float = 0.0
    bridge_length: float = 0.0
    lp: dict = field(default_factory=dict)
    sense: DafSense = "down"

    @property
    def worst_daf(self) -> float:
        """The largest re-simulated DAF over vehicles and speeds."""
        return float(self.cases["daf"].max())

    @property
    def lp_difference(self) -> float:
        """Largest ``|daf_lp - daf|``: the LP's model against the re-simulation."""
        return float(np.max(np.abs(self.cases["daf_lp"] - self.cases["daf"])))

    @property
    def passes(self) -> int:
        """Passes of the machine the deepest cut needs."""
        return self.machine.passes(self.max_depth)

    def summary(self) -> str:
        """A short text report (SI units)."""
        head = ("meets" if self.feasible else
                f"cannot meet (best achievable {self.best_achievable:.3f})")
        return (f"bridge-aware grinding: {head} the DAF target {self.target:.3f}; worst DAF "
                f"{self.cases['daf_original'].max():.3f} -> {self.worst_daf:.3f} "
                f"(re-simulated; LP model within {self.lp_difference:.1e}); volume "
                f"{self.volume:.6g} m^3 per m width, max depth {self.max_depth:.6g} m "
                f"({self.passes} pass(es)), ground length {self.ground_length:.6g} m; IRI "
                f"{self.iri_original:.3f} -> {self.iri:.3f} m/km; LP {self.lp['variables']} "
                f"variables, {self.lp['rows']} rows, {self.lp['rounds']} rounds, "
                f"{self.lp['seconds']:.1f} s")

    def plot(self, **kwargs):
        """Ground surface over the original, the depth, and the DAF per case
        (:func:`vbictl.plotting.bridge_grind_plot`)."""
        from . import plotting

        return plotting.bridge_grind_plot(self, **kwargs)


@dataclass
class _Case:
    """One vehicle and speed: its operator, static references and the nodes it checks."""

    vehicle: str
    speed: float
    op: CrossingOperator
    statics: np.ndarray     # (n_out,)
    nodes: np.ndarray       # window nodes
    load: np.ndarray        # (na,) static axle loads
    base: dict              # the response on the original profile
    sense: DafSense = "down"     # of the DAF (see CrossingResponse.daf)
    written: set = field(default_factory=set)

    def ratios(self, out) -> np.ndarray:
        """``w / static`` at the window nodes, ``(nodes, n_out)``."""
        return out["deflection"][self.nodes] / self.statics

    def sensed(self, out) -> np.ndarray:
        """The ratios in the DAF's sense: ``-w / s`` (down), ``w / s`` (up) or ``|w| / s``."""
        r = self.ratios(out)
        return -r if self.sense == "down" else r if self.sense == "up" else np.abs(r)

    def daf(self, out) -> float:
        return float(np.max(self.sensed(out)))

    def select(self, out, threshold, low):
        """Requests for the nodes not yet written where a limit binds: peaks of ``|w|/s``
        at or above ``threshold`` and dips of the contact force at or below ``low`` of
        the axle's static load (``low=None``: no lift-off rows)."""
        found = []
        ratio = self.sensed(out)
        for p in range(ratio.shape[1]):
            found += [("d", int(k), p) for k in self.nodes[_peaks(ratio[:, p], threshold)]]
        if low is not None:
            for key, name in (("c", "contact_force"), ("l", "contact_force_left")):
                force = out[name] / self.load
                for a in range(force.shape[1]):
                    found += [(key, int(k), a) for k in _peaks(-force[:, a], -low)
                              if key == "c" or k > 0]
        new = [r for r in found if r not in self.written]
        self.written.update(new)
        return new

    def rows(self, requests, tau, bound_column):
        """``(A, b)`` blocks, ``A [d; tau] <= b``, for the requests: ``|w(z - d)| / s <= tau``
        (``tau`` an unknown when ``bound_column``) and ``N(z - d) >= 0``."""
        dfl = [(k, p) for kind, k, p in requests if kind == "d"]
        con = [(k, a) for kind, k, a in requests if kind == "c"]
        lft = [(k, a) for kind, k, a in requests if kind == "l"]
        R = self.op.rows(deflection=dfl, contact=con, contact_left=lft)
        blocks = []
        nd = len(dfl)
        if nd:
            pts = np.array([p for _, p in dfl])
            s = self.statics[pts]
            w0 = self.base["deflection"][[k for k, _ in dfl], pts] / s
            Rw = R[:nd] / s[:, None]
            # w(z - d) / s = w0 - Rw d: at most tau upward (rows -Rw) and downward (rows Rw),
            # in the DAF's sense
            sides = {"up": (-1,), "down": (1,), "abs": (-1, 1)}[self.sense]
            A = np.vstack([side * Rw for side in sides])
            if bound_column:
                A = np.hstack([A, -np.ones((A.shape[0], 1))])
                b = np.concatenate([side * w0 for side in sides])
            else:
                limit = tau * (1 - _MARGIN)
                b = np.concatenate([limit + side * w0 for side in sides])
            blocks.append((sparse.csr_matrix(A), b))
        for name, reqs, part in (("contact_force", con, R[nd:nd + len(con)]),
                                 ("contact_force_left", lft, R[nd + len(con):])):
            if reqs:
                ax = np.array([a for _, a in reqs])
                N0 = self.base[name][[k for k, _ in reqs], ax] / self.load[ax]
                # N(z - d) / W = N0 - R d / W >= margin
                blocks.append((sparse.csr_matrix(part / self.load[ax][:, None]), N0 - _MARGIN))
        return blocks


def _specs(spec) -> list:
    """``spec`` (None, one (length, tolerance) or a list of them) as a checked list."""
    if spec is None:
        return []
    items = [spec] if len(spec) == 2 and np.isscalar(spec[0]) else list(spec)
    out = []
    for k, item in enumerate(items):
        try:
            L, tol = item
        except (TypeError, ValueError):
            raise TypeError(f"spec[{k}] must be a (length, tolerance) pair in m, got "
                            f"{item!r}") from None
        out.append((check.positive(f"spec[{k}] length", L),
                    check.positive(f"spec[{k}] tolerance", tol)))
    return out


def _peaks(values, threshold):
    """Indices of the local maxima of ``values`` at or above ``threshold`` (ends included):
    one node per peak, where a limit binds first."""
    top = np.ones(values.shape, dtype=bool)
    top[1:] &= values[1:] >= values[:-1]
    top[:-1] &= values[:-1] >= values[1:]
    return np.flatnonzero(top & (values >= threshold))


class _BridgeRows:
    """The ``refine`` of the bridge program: rows for the nodes a depth still violates.

    ``tau`` given: the DAF limit (the first call writes every peak above 95 % of it,
    later calls the peaks above it). ``tau=None``: the worst DAF is an unknown to
    minimise; each call writes the peaks within 2 % (first call) or at the top of the
    worst case, and the program is solved once the node of the worst DAF is written.
    """

    def __init__(self, cases, z, tau, lift_off, bar):
        self.cases, self.z, self.tau, self.lift_off, self.bar = cases, z, tau, lift_off, bar
        self.first = True
        for c in cases:
            c.written = set()

    def __call__(self, depth):
        outs = [c.op.response(self.z - depth) for c in self.cases]
        if self.tau is None:
            worst = max(c.daf(o) for c, o in zip(self.cases, outs))
            threshold = worst * (0.98 if self.first else 1 - 1e-9)
        else:
            threshold = self.tau * (0.95 if self.first else 1 + _SLACK)
        low = None if not self.lift_off else (0.05 if self.first else -_SLACK)
        blocks = []
        for c, o in zip(self.cases, outs):
            new = c.select(o, threshold, low)
            if new:
                blocks += c.rows(new, self.tau, self.tau is None)
        self.first = False
        self.bar.update()
        return blocks


def grind_for_bridge(profile: Profile, bridge: Bridge,
                     vehicles: Vehicle | Sequence[Vehicle] | dict[str, Vehicle],
                     speeds: ArrayLike, *, bridge_start: float, target: float | None = None,
                     reduction: float | None = None, static: StaticConvention = "model",
                     window: None | str | tuple[float, float] = None,
                     machine: GrindingMachine | None = None,
                     spec: tuple[float, float] | Sequence[tuple[float, float]] | None = None,
                     max_depth: float | None = None, lift_off: bool = True,
                     until: Literal["exit", "profile_end"] | float = "exit",
                     dt: float | None = None,
                     start: Literal["slope", "rest", "equilibrium"] | ArrayLike = "slope",
                     sense: DafSense = "down", show_progress: bool | None = False
                     ) -> BridgeGrindResult:
    """The least grinding that keeps every vehicle's DAF at or under a target.

    See the module docstring for the linear program. Every listed vehicle
    crosses at every listed speed, as in :func:`vbictl.crossing_response`: the
    front axle starts at station 0 as ``start`` says (default in equilibrium
    riding the profile's slope there), and the span begins at station
    ``bridge_start``. The samples the start state depends on (the interval
    under each axle at the start: see :meth:`CrossingOperator.start_samples
    <vbictl._linear_crossing.CrossingOperator.start_samples>`) are not ground: a
    cut there would only change the start.

    Parameters
    ----------
    profile : Profile
        The road the vehicles drive, covering every axle from the start to the
        end of the crossing (stations in m, as in :func:`~vbictl.crossing_response`).
    bridge : Bridge
    vehicles : Vehicle, list of Vehicle or dict
        A dict names them in :attr:`BridgeGrindResult.cases`.
    speeds : array_like
        (m/s), > 0.
    bridge_start : float
        Station of the first support, from the profile's first station (m).
    target : float, optional
        The DAF to stay under, > 1 (default :data:`AASHTO_DAF`, 1.33). A target above
        the original's worst DAF is lowered to it: the grinding never raises the worst
        DAF (it may still be needed, to keep the wheels on the road).
    reduction : float, optional
        Instead of ``target``: cut the worst DAF of the original profile by this
        fraction (0 to 1), e.g. 0.2 for a 20 % lower worst DAF.
    static : {"model", "beam"}
        DAF reference (see :meth:`vbictl.CrossingResponse.daf`).
    window : None, "notes" or (s_start, s_end)
        Part of the crossing the DAF is taken over.
    machine : GrindingMachine, optional
        Default :data:`~vbictl.profiles.grinding.DEFAULT_MACHINE`.
    spec : (length, tolerance) or list of them, optional
        Also meet these rolling-straightedge specifications (m), e.g.
        ``(10 * ft, inch / 8)``.
    max_depth : float, optional
        Largest depth of cut (m); default the machine's.
    lift_off : bool
        Keep every tyre's contact force >= 0 at every node (default True).
    until, dt, start
        As in :func:`vbictl.crossing_response` (``until`` "exit" or a station).
    sense : {"down", "up", "abs"}
        Which peak the DAF limit bounds (see :meth:`vbictl.CrossingResponse.daf`);
        default the downward one.
    show_progress : bool or None
        Progress bar (tqdm) over the constraint-generation rounds.

    Returns
    -------
    BridgeGrindResult

    Examples
    --------
    Undulations of the critical wavelength (20 ft: the notes' 3 Hz bridge at 720 in/s)
    on the span raise the test truck's DAF to 1.70; 1.33 is reached by grinding 22 ft
    of road at most 0.21 in deep, about a third of the material of planing the bumps:

    >>> import numpy as np
    >>> import vbictl as vb
    >>> from vbictl.units import ft, inch
    >>> x = np.arange(0, 180 * ft, 2 * inch)
    >>> road = vb.Profile(0.1 * inch * np.sin(2 * np.pi * x / (20 * ft)) * (x > 20 * ft),
    ...                   dx=2 * inch)
    >>> res = vb.grind_for_bridge(road, vb.examples.notes_bridge_140ft(),
    ...                           vb.examples.notes_test_truck(), [720 * inch],
    ...                           bridge_start=20 * ft)
    >>> round(float(res.cases.daf_original[0]), 2), round(res.worst_daf, 2), res.feasible
    (1.7, 1.33, True)
    >>> round(res.ground_length / ft), round(res.max_depth / inch, 2), res.lp_difference < 1e-9
    (22, 0.21, True)
    """
    from tqdm.auto import tqdm

    t_start = time.perf_counter()
    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a vbictl Profile, got {type(profile).__name__}")
    if not isinstance(bridge, Bridge):
        raise TypeError(f"bridge must be a vbictl Bridge, got {type(bridge).__name__}")
    fleet = named_vehicles(vehicles)
    v = np.atleast_1d(check.finite_array("speeds", speeds)).astype(float).ravel()
    if v.size == 0 or np.any(v <= 0):
        raise ValueError(f"speeds must be > 0 m/s (at least one), got {v.tolist()}")
    bridge_start = check.real("bridge_start", bridge_start)
    check.choice("static", static, STATIC_CONVENTIONS)
    check.choice("sense", sense, DAF_SENSES)
    if machine is None:
        machine = DEFAULT_MACHINE
    elif not isinstance(machine, GrindingMachine):
        raise TypeError(f"machine must be a GrindingMachine, got {type(machine).__name__}")
    max_depth = machine.max_depth if max_depth is None else check.positive("max_depth",
                                                                             max_depth)
    if target is not None and reduction is not None:
        raise ValueError("give target or reduction, not both")
    if target is not None:
        target = check.positive("target", target)
        if target <= 1.0:
            raise ValueError(f"target must be a DAF > 1, got {target!r}")
    if reduction is not None:
        reduction = check.in_range("reduction", reduction, 0.0, 1.0)
    road = profile
    z = road.elevation
    cases = []
    for vname, veh in fleet.items():
        for s in v:
            op = CrossingOperator(bridge, veh, road, s, bridge_start=bridge_start,
                                  until=until, dt=dt, start=start)
            statics = np.array([static_reference(bridge, veh, static, p)
                                for p in op.output_points])
            cases.append(_Case(vname, float(s), op, statics, op.window_nodes(window),
                               veh.linear_model().static_load, op.response(), sense))
    original = np.array([c.daf(c.base) for c in cases])
    if reduction is not None:
        target = float((1.0 - reduction) * original.max())
        if target <= 1.0:
            raise ValueError(f"reduction={reduction:g} asks for a worst DAF of {target:.4g}, "
                             "not above 1 (the static response)")
    elif target is None:
        target = AASHTO_DAF
    # Grinding must not make the bridge worse: under a target above the road's own worst
    # DAF (ground to keep the wheels on the road, say), the worst DAF stays what it was
    # (to the rows' margin, so that not grinding stays feasible).
    target = min(float(target), float(original.max()) * (1 + 2 * _MARGIN))
    # the ride and machine constraints, and the optional specification
    parts = [machine.lp_constraints(road), never_rougher_constraints(road)]
    specs = _specs(spec)
    for L, tol in specs:
        parts.append(straightedge_constraints(road, L, tol))
    fixed = [c for rows, _ in parts for c in rows]
    # The start state depends on the samples of the first interval under each axle (its
    # elevation; with start="slope" its slope, the body's start velocity), so a cut there
    # would be an artefact of the start, not a remedy. Those samples stay as they are.
    held = np.unique(np.concatenate([c.op.start_samples() for c in cases]))
    fixed.append((sparse.csr_matrix((np.ones(held.size), (np.arange(held.size), held)),
                                    shape=(held.size, z.size)), np.zeros(held.size)))
    refines = [r for _, r in parts]
    bar = tqdm(desc="grind for bridge", disable=(not show_progress) if show_progress
               is not None else None, leave=False)

    def solve(tau, **options):
        rows = _BridgeRows(cases, z, tau, lift_off, bar)
        return least_material_depth(road, fixed + rows(np.zeros(z.size)), max_depth=max_depth,
                                    refine=_chain(rows, *refines), **options)

    best = None
    try:
        try:
            depth, rounds, size = solve(target)
        except GrindingInfeasible:
            # The target cannot be met: the least worst DAF the machine can reach (a program
            # with that bound as an unknown), then the least material that reaches it.
            try:
                _, _, size = solve(None, extra_cost=[1.0], volume_weight=1e-9)
            except GrindingInfeasible:
                limit = "" if max_depth is None else f" within max_depth = {max_depth:g} m"
                held = getattr(parts[0][1], "held", 0)  # stations the rounds held (grinding.py)
                raise GrindingInfeasible(
                    (f"found no grinding{limit} after holding {held} station(s) to the head's "
                     "sag (a choice of the machine's rounds: a cut may still exist) that meets "
                     "the constraints whatever the DAF: " if held else
                     f"no grinding{limit} meets the constraints whatever the DAF: ")
                    + ("keeping every wheel on the road (lift_off=True), " if lift_off else "")
                    + ("the specifications, " if specs else "")
                    + "the machine's and the never-rougher constraints together are "
                    "infeasible") from None
            best = float(size["extra"][0])
            depth, rounds, size = solve(best * (1 + 1e-4))
    finally:
        bar.close()
    import pandas as pd

    ground = Profile(profile.elevation - depth, profile.dx, profile.start, name=profile.name,
                     metadata={**profile.metadata, "ground": {"method": "bridge",
                                                              "target": target}})
    ground0 = ground
    records = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LiftOffWarning)  # reported in the cases table
        for c, daf0 in zip(cases, original, strict=True):
            resp = crossing_response(bridge, fleet[c.vehicle], ground0, c.speed,
                                     bridge_start=bridge_start, until=until, dt=dt,
                                     start=start)
            daf = resp.daf(static, window=window, point="max", sense=sense)
            records.append({"vehicle": c.vehicle, "speed": c.speed, "speed_mph": c.speed / mph,
                            "daf_original": daf0, "daf": float(daf),
                            "daf_lp": c.daf(c.op.response(ground0.elevation)),
                            "min_contact_force": resp.min_contact_force,
                            "lift_off": bool(resp.lift_off)})
    weights = _trapezoid(depth.size, profile.dx)
    size = {k: val for k, val in size.items() if k != "extra"}
    return BridgeGrindResult(
        profile=ground, original=profile, depth=depth, volume=float(weights @ depth),
        max_depth=float(depth.max()), ground_length=_ground_length(depth, profile.dx),
        target=float(target), feasible=best is None, best_achievable=best,
        cases=pd.DataFrame(records), machine=machine, static=static, window=window,
        sense=sense, specs=specs,
        iri_original=float(iri(profile).value), iri=float(iri(ground).value),
        bridge_start=bridge_start, bridge_length=float(bridge.length),
        lp={**size, "rounds": rounds, "seconds": time.perf_counter() - t_start,
            "phases": 1 if best is None else 2})
