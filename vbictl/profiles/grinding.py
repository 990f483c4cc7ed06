"""Diamond grinding a machine can cut: least-material grinding to a straightedge criterion.

A diamond grinder is a heavy self-propelled frame riding on bogies (front and
rear wheel sets a *wheelbase* apart) with a cutting head between them, set a
depth below the frame. Every surface it leaves is the original road with the
parts above the head's path removed: after several passes,
``ground = min(z, h1, h2, ...)`` with ``z`` the original elevation and ``h`` the
head paths. A path bends upward (sags) only as far as the head can be plunged
while the frame rides the road -- its curvature is at most
``kappa = 8 depth_per_pass / wheelbase^2`` (a head plunged one pass depth and
lifted again within one wheelbase) -- so the cut surface can have ridges (where a
cut meets the uncut road, or two passes meet) but no narrow trench or notch.

:class:`GrindingMachine` holds that geometry. A station ``i`` that is cut lies on
a head path, which stays at or above the ground on either side. Within half a
wheelbase of it such a path exists exactly when every chord of the ground from
``a`` samples behind to ``b`` ahead passes at most a head parabola's sag above it:
``(b g[i-a] + a g[i+b]) / (a + b) - g[i] <= kappa a b dx^2 / 2`` for all
``1 <= a, b <= wheelbase / (2 dx)`` (the parabola of curvature ``kappa`` through
the point is the highest path there; :meth:`GrindingMachine.excess_sag` measures
the worst chord). An uncut station needs no path. That "either uncut or on a path"
is not a linear condition, so :meth:`GrindingMachine.lp_constraints` solves it by
rounds of linear programs: first the rows every machine-cut surface meets whatever
it cuts -- each chord's sag at most the larger of the original road's own and the
head's (at an uncut station the ground's sag is at most the road's, at a cut one
at most the path's) -- and then, for each station the optimum cuts that no path
reaches (the bottom of a dip deeper than the head reaches, shaved a little: on I-76
span 3 a third of the cut stations of the relaxation's optimum, up to 0.03 in below
any path), the head's own sag there, which its neighbours' cuts then follow along a
path. Every round is linear, and the last one's optimum is a surface the machine can
cut (``excess_sag`` zero): the least material among those that hold the stations the
rounds held -- the least material over every cuttable surface is a disjunctive
program (each station either uncut or on a path), which no linear one solves.
A pointwise optimum without any of this cuts comb-like notches a sample wide that
no head leaves (``method="unconstrained"`` keeps that idealisation, named as such).

Defaults (:data:`DEFAULT_MACHINE`) follow state highway specifications for
diamond grinding equipment: Maryland SHA Standard Specifications, Section 509
("Diamond Grinding"), asks a machine of at least 35,000 lb with a wheelbase of
at least 12 ft (509.03.01(a), (c)) and caps the overall grinding depth at 1/2 in
where it removes joint faulting (509.03.02(b)); state provisions for PCC
pavement grinding (e.g. South Dakota's) likewise ask an "effective wheel base"
of at least 12 ft, measured between the front wheel assembly's and the depth
control wheels' pivots. The depth per pass defaults to 1/4 in, the upper end of
the 1/8 to 1/4 in a grinding pass typically removes; the total depth is not
limited unless asked (the passes a cut needs are reported).

:func:`grind` offers three methods: ``"optimal"`` (the least material that meets
the criterion with the machine's constraints, HiGHS), ``"iterative"`` (a
ProVAL-like heuristic that cuts with the machine's own head paths) and
``"unconstrained"`` (the least material if a grinder could lower each sample on
its own -- an idealised lower bound, not a cuttable surface).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import sparse

from .. import _validation as check
from ..units import ft, inch
from .profile import Profile
from .roughness import iri_gradient
from .straightedge import (
    KINDS,
    StraightedgeCheck,
    _fraction,
    _operator,
    _resting,
    _samples,
    check_straightedge,
)

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from numpy.typing import ArrayLike

__all__ = ["DEFAULT_MACHINE", "GRIND_METHODS", "GrindResult", "GrindingInfeasible",
           "GrindingMachine", "grind",
           "least_material_depth", "never_rougher_constraints", "straightedge_constraints"]

class GrindingInfeasible(ValueError):
    """No depth of cut within the limits meets the constraints (the linear program is
    infeasible)."""


#: Rows a round of :meth:`GrindingMachine.lp_constraints` adds per cut station for the
#: relaxation's asymmetric chords: its worst ones.
RELAXED_ROWS = 12

#: The grinding methods of :func:`grind`.
GRIND_METHODS = ("optimal", "iterative", "unconstrained")
# The iterative heuristic cuts each point out of tolerance to this fraction of the tolerance
# (a grinder takes a little more than the excess), which ends the passes quickly.
_AIM = 0.9
# ... and bends its head paths so that they sag at most this fraction of the tolerance
# under the straightedge.
_PATH_SAG = 0.8


@dataclass(frozen=True)
class GrindingMachine:
    """The geometry of a diamond-grinding machine that decides what it can cut.

    Parameters
    ----------
    wheelbase : float
        Distance between the front and rear bogies' pivots (m), > 0; default
        12 ft, the least that Maryland SHA 509.03.01(c) allows. The ground
        surface cannot sag over chords up to this length beyond what the head
        can be plunged (module docstring); longer sags are the road's own
        grade, which the machine follows.
    depth_per_pass : float
        Largest depth the head takes in one pass (m), > 0; default 1/4 in.
        With the wheelbase it sets the tightest sag of a head path,
        ``kappa = 8 depth_per_pass / wheelbase^2``, and the number of passes
        a cut needs.
    max_depth : float or None
        Largest total depth of cut (m), > 0, over all passes; default ``None``,
        no limit (the passes are counted). Maryland SHA 509.03.02(b) caps the
        "maximum overall grinding depth" at 1/2 in where it grinds out joint
        faulting; a bridge deck's cover may cap it lower.

    Examples
    --------
    >>> from vbictl.units import ft, inch
    >>> m = GrindingMachine()
    >>> round(m.wheelbase / ft, 6), round(m.depth_per_pass / inch, 6), m.max_depth
    (12.0, 0.25, None)
    >>> round(1 / m.sag_curvature)            # tightest sag radius of a head path (m)
    263
    >>> round(m.sag_allowance(6 * ft) / inch, 6)   # over the whole wheelbase: one pass
    0.25
    >>> m.passes(0.3 * inch)
    2
    """

    wheelbase: float = 12 * ft
    depth_per_pass: float = inch / 4
    max_depth: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "wheelbase", check.positive("wheelbase", self.wheelbase))
        object.__setattr__(self, "depth_per_pass",
                           check.positive("depth_per_pass", self.depth_per_pass))
        if self.max_depth is not None:
            object.__setattr__(self, "max_depth", check.positive("max_depth", self.max_depth))

    @property
    def sag_curvature(self) -> float:
        """Tightest upward curvature of a head path (1/m): ``8 depth_per_pass / wheelbase^2``."""
        return 8.0 * self.depth_per_pass / self.wheelbase ** 2

    def sag_allowance(self, half_chord: ArrayLike):
        """Largest sag (m) of a head path below a chord of half-length ``half_chord`` (m)."""
        sag = 0.5 * self.sag_curvature * np.asarray(half_chord, dtype=float) ** 2
        return float(sag) if sag.ndim == 0 else sag

    def passes(self, depth: float) -> int:
        """Passes needed to cut ``depth`` (m): ``ceil(depth / depth_per_pass)``."""
        return int(math.ceil(float(depth) / self.depth_per_pass - 1e-9))

    def max_lag(self, dx: float, n: int) -> int:
        """The longest half-chord (in samples) the constraints check: half the wheelbase,
        and at most half the profile."""
        return max(0, min(int(np.floor(0.5 * self.wheelbase / dx + 1e-9)), (n - 1) // 2))

    def _sag_excess(self, z, g, dx, k):
        """Each interior station's sag of ``g`` at half-chord ``k`` beyond the relaxation's
        allowance (the larger of the road's own sag and the head's)."""
        sag_z = 0.5 * (z[:-2 * k] + z[2 * k:]) - z[k:-k]
        sag_g = 0.5 * (g[:-2 * k] + g[2 * k:]) - g[k:-k]
        return sag_g - np.maximum(sag_z, self.sag_allowance(k * dx))

    def _rows(self, z, dx, k, stations=None):
        """``A d <= b`` rows at half-chord ``k`` for interior stations (default all)."""
        n = z.size
        i = np.arange(k, n - k) if stations is None else np.asarray(stations, dtype=int)
        rows = np.arange(i.size)
        # -S_k d <= max(0, s_k - S_k z), S_k x = (x[i-k] + x[i+k]) / 2 - x[i]
        A = sparse.csr_matrix(
            (np.concatenate([np.full(i.size, -0.5), np.full(i.size, -0.5), np.ones(i.size)]),
             (np.tile(rows, 3), np.concatenate([i - k, i + k, i]))), shape=(i.size, n))
        sag_z = 0.5 * (z[i - k] + z[i + k]) - z[i]
        return A, np.maximum(0.0, self.sag_allowance(k * dx) - sag_z)

    def constraints(self, profile: Profile, lags: Sequence[int] | None = None):
        """The symmetric chords' rows of the relaxation every machine-cut surface meets:
        ``A d <= b``, each chord's sag at most the larger of the road's own and the head's
        (module docstring; :meth:`lp_constraints` adds the rest).

        Parameters
        ----------
        profile : Profile
            The road before grinding.
        lags : sequence of int, optional
            Half-chords (in samples) to write out; default every one from 1 to
            :meth:`max_lag`, the whole family.

        Returns
        -------
        (scipy.sparse.csr_matrix, numpy.ndarray)
            ``A`` with one row per station and half-chord, and ``b`` (m).
        """
        z, dx = profile.elevation, profile.dx
        top = self.max_lag(dx, z.size)
        lags = range(1, top + 1) if lags is None else [int(k) for k in lags if 1 <= k <= top]
        parts = [self._rows(z, dx, k) for k in lags]
        if not parts:
            return sparse.csr_matrix((0, z.size)), np.zeros(0)
        return (sparse.vstack([A for A, _ in parts], format="csr"),
                np.concatenate([b for _, b in parts]))

    def path_reach(self, dx: float, n: int) -> int:
        """The most samples a head path through a cut station must stay at or above the
        ground on either side: half the wheelbase, within the profile."""
        return max(0, min(int(np.floor(0.5 * self.wheelbase / dx + 1e-9)), n - 1))

    def _off_path(self, g, dx, stations):
        """Which of ``stations`` no head path within :meth:`path_reach` passes through
        without dipping under ``g``, and for each the chord ``(a, b)`` that shows it.

        A path through station ``i`` with slope ``s`` is at most the parabola
        ``g[i] + s x + kappa x^2 / 2``; it clears ``g[i+t]`` ahead when ``s >= r_t / (t dx)``
        and ``g[i-t]`` behind when ``s <= -r_(-t) / (t dx)``, with ``r`` the samples less
        the parabola's rise. A slope exists unless the largest bound ahead exceeds the
        least behind, and then the chord between those two samples sags more than the
        head's parabola allows: ``O(reach)`` a station, not one per chord."""
        n = g.size
        reach = self.path_reach(dx, n)
        i = np.asarray(stations, dtype=int)
        if reach < 1 or i.size == 0:
            return np.zeros(i.size, dtype=bool), np.ones(i.size, int), np.ones(i.size, int)
        t = np.arange(1, reach + 1)[:, None]
        rise = 0.5 * self.sag_curvature * (t * dx) ** 2
        gp = np.concatenate([np.full(reach, np.nan), g, np.full(reach, np.nan)])
        with np.errstate(invalid="ignore"):
            ahead = (gp[i + reach + t] - g[i] - rise) / (t * dx)  # NaN past the end
            behind = -(gp[i + reach - t] - g[i] - rise) / (t * dx)
        ahead, behind = np.nan_to_num(ahead, nan=-np.inf), np.nan_to_num(behind, nan=np.inf)
        b, a = np.argmax(ahead, axis=0), np.argmin(behind, axis=0)
        cols = np.arange(i.size)
        return ahead[b, cols] > behind[a, cols], a + 1, b + 1

    def _worst_chords(self, z, g, dx, stations, tolerance=0.0, relaxed=False):
        """For each of ``stations`` and left half-chord ``a`` up to :meth:`path_reach`, the
        right half-chord ``b`` whose chord's sag of ``g`` most exceeds the allowed:
        ``(i, a, b, excess)`` of those beyond ``tolerance`` (m). The allowed sag is the
        head parabola's, ``kappa a b dx^2 / 2`` (a cut station on a path), or with
        ``relaxed`` the larger of that and the road ``z``'s own sag over the chord (what
        every machine cut meets, cut or not). ``reach^2`` chords a station: for the
        stations :meth:`_off_path` finds."""
        reach = self.path_reach(dx, z.size)
        i = np.asarray(stations, dtype=int)
        if reach < 1 or i.size == 0:
            return (np.zeros(0, int),) * 3 + (np.zeros(0),)
        pad = np.full(reach, np.nan)  # chords past either end of the profile: none
        gp, zp = np.concatenate([pad, g, pad]), np.concatenate([pad, z, pad])
        right = np.arange(1, reach + 1)[:, None]
        g_right, z_right = gp[i + reach + right], zp[i + reach + right]
        cols = np.arange(i.size)
        found = []
        with np.errstate(invalid="ignore"):
            for a in range(1, reach + 1):
                w_left = right / (a + right)
                allowed = 0.5 * self.sag_curvature * a * right * dx * dx
                if relaxed:
                    allowed = np.maximum(
                        allowed, w_left * zp[i + reach - a] + (1.0 - w_left) * z_right - z[i])
                sag_g = w_left * gp[i + reach - a] + (1.0 - w_left) * g_right - g[i]
                e = np.nan_to_num(sag_g - allowed, nan=-np.inf)
                j = np.argmax(e, axis=0)
                worst = e[j, cols]
                bad = worst > tolerance
                found.append((i[bad], np.full(bad.sum(), a), j[bad] + 1, worst[bad]))
        return tuple(np.concatenate(parts) for parts in zip(*found))

    def _chord_rows(self, z, dx, i, a, b, relaxed=False):
        """``A d <= b`` rows of the chords ``(a, b)`` about stations ``i`` (arrays) held to
        the head's sag: ``d[i] - (b d[i-a] + a d[i+b]) / (a + b) <= head - sag of z``."""
        i, a, b = (np.asarray(v, dtype=int) for v in (i, a, b))
        rows = np.arange(i.size)
        w_left = b / (a + b)
        A = sparse.csr_matrix(
            (np.concatenate([-w_left, w_left - 1.0, np.ones(i.size)]),
             (np.tile(rows, 3), np.concatenate([i - a, i + b, i]))), shape=(i.size, z.size))
        sag_z = w_left * z[i - a] + (1.0 - w_left) * z[i + b] - z[i]
        head = 0.5 * self.sag_curvature * a * b * dx * dx
        return A, np.maximum(0.0, head - sag_z) if relaxed else head - sag_z

    def excess_sag(self, original: Profile, ground: Profile | ArrayLike,
                   tolerance: float = 1e-9) -> float:
        """How far (m) the ground at a cut station lies below every head path that could
        have cut it: the largest sag of a chord of ``ground`` about a station cut by more
        than ``tolerance`` (m) beyond the head parabola's (module docstring).

        Zero (to rounding) for every surface the machine can cut; the unconstrained
        least-material grind's notches, and cuts at the bottom of a dip deeper than the
        head reaches, show up here.

        Parameters
        ----------
        original : Profile
        ground : Profile or array_like
            The ground surface on the same stations.
        tolerance : float
            Depth (m) below which a station counts as uncut.
        """
        g = ground.elevation if isinstance(ground, Profile) else np.asarray(ground, float)
        z, dx = original.elevation, original.dx
        cut = np.flatnonzero(z - g > tolerance)
        off = cut[self._off_path(g, dx, cut)[0]]
        return float(max([0.0, *self._worst_chords(z, g, dx, off)[3]]))

    def lp_constraints(self, profile: Profile, tolerance: float = 1e-9):
        """``(constraints, refine)`` for :func:`least_material_depth`: the relaxed rows of
        symmetric half-chords 1, 2 and 4 at once, and then, by constraint generation
        (module docstring), every other station and half-chord up to :meth:`max_lag` a
        solution violates by more than ``tolerance`` (m); then each station cut that no
        head path reaches is held to the head's own sag over the chord that shows it,
        until none is -- a surface the machine can cut, with a fraction of the rows."""
        z, dx = profile.elevation, profile.dx
        n, reach = z.size, self.path_reach(dx, z.size)
        if reach < 1:
            return [], lambda depth: []
        # a few short symmetric half-chords at once (the notches a sample or two wide); the
        # rest as violated (measured: 4x faster than writing a ladder up to half the
        # wheelbase)
        top = self.max_lag(dx, n)
        ladder = np.array([k for k in (1, 2, 4) if k <= top])
        rest = np.setdiff1d(np.arange(1, top + 1), ladder)

        def refine(depth):
            g = z - depth
            new = []
            for k in rest:  # the relaxation's other symmetric chords
                bad = np.flatnonzero(self._sag_excess(z, g, dx, int(k)) > tolerance) + k
                if bad.size:
                    new.append(self._rows(z, dx, int(k), bad))
            if new:
                return new
            # then the relaxation's asymmetric chords, about cut stations only (at an uncut
            # one the ground sags no more than the road over any chord): a closer
            # relaxation leaves fewer stations to hold below (the bridge-aware example's
            # grind 0.92 -> 0.62 ft^3/ft, in 2-5x the time: its programs' dual simplex
            # takes ~1 ms an iteration at 50,000 rows). Each station's RELAXED_ROWS worst
            # chords a round (measured on that example: 1 a round, 42 rounds; 4, 31; 12, 24;
            # all, one per left half-chord, 25 rounds of larger programs; 10-12 s each)
            cut = np.flatnonzero(depth > tolerance)
            off = cut[self._off_path(g, dx, cut)[0]]
            i, a, b, e = self._worst_chords(z, g, dx, off, tolerance, relaxed=True)
            if i.size:
                order = np.lexsort((-e, i))  # by station, worst first
                at = i[order]
                first = np.r_[0, np.flatnonzero(at[1:] != at[:-1]) + 1]
                rank = np.arange(at.size) - np.repeat(first, np.diff(np.r_[first, at.size]))
                pick = order[rank < RELAXED_ROWS]
                return [self._chord_rows(z, dx, i[pick], a[pick], b[pick], relaxed=True)]
            # the relaxation holds: cut stations that no head path reaches (the bottom of a
            # dip deeper than the head reaches, shaved a little) are held to the head's own
            # sag over the chord that shows it, which their neighbours' cuts then follow
            # along a path. (Leaving them uncut instead made the straightedge's program
            # infeasible on I-76 span 3.)
            i, a, b, _ = self._worst_chords(z, g, dx, off, tolerance)
            refine.held += np.unique(i).size
            return [self._chord_rows(z, dx, i, a, b)] if i.size else []

        # how many stations the rounds held (their rows are not valid for every machine cut:
        # a program they make infeasible does not show that no cut exists)
        refine.held = 0
        return [self.constraints(profile, ladder)], refine


#: The default machine (:class:`GrindingMachine` with its documented defaults).
DEFAULT_MACHINE = GrindingMachine()


@dataclass
class GrindResult:
    """Result of :func:`grind`.

    Attributes
    ----------
    profile : Profile
        The ground profile (never above the original).
    depth : numpy.ndarray
        Removal depth (m) at each station, >= 0.
    volume : float
        Material removed per unit width (m^3/m = m^2): trapezoidal integral of ``depth``.
    ground_length : float
        Road length (m) of the stations that were lowered.
    max_depth : float
        Largest removal depth (m).
    original : Profile
        The profile before grinding.
    method, kind : str
        Grinding method and straightedge definition.
    length, tolerance : float
        The criterion.
    iterations : int
        LP rounds (constraint generation) or heuristic passes.
    machine : GrindingMachine or None
        The machine whose constraints the ground surface meets (``None`` for
        ``method="unconstrained"``).
    """

    profile: Profile
    depth: np.ndarray
    volume: float
    ground_length: float
    max_depth: float
    original: Profile
    method: str
    kind: str
    length: float
    tolerance: float
    iterations: int
    machine: GrindingMachine | None = None

    @property
    def passes(self) -> int | None:
        """Passes of the machine the deepest cut needs (``None`` without a machine)."""
        return None if self.machine is None else self.machine.passes(self.max_depth)

    def check(self) -> StraightedgeCheck:
        """The straightedge check of the ground profile."""
        return check_straightedge(self.profile, self.length, self.tolerance, self.kind)

    def summary(self) -> str:
        """A short text report (SI units)."""
        machine = ("no machine constraints" if self.machine is None else
                   f"{self.machine.wheelbase:g} m wheelbase, {self.passes} pass(es)")
        return (f"grinding ({self.method}, {self.kind} straightedge {self.length:g} m, tolerance "
                f"{self.tolerance:g} m; {machine}): volume {self.volume:.6g} m^3 per m width, "
                f"ground length {self.ground_length:.6g} m, max depth {self.max_depth:.6g} m")

    def plot(self, **kwargs):
        """Profile before and after, and the removal depth."""
        from .. import plotting

        return plotting.grind_plot(self, **kwargs)


def _ground_length(depth, dx, threshold=1e-12) -> float:
    """Length (m) of road lowered: the intervals between samples with either end cut by more
    than ``threshold`` (m) -- where the surface, linear between samples, is lower (a run of
    ``m`` cut samples inside the profile lowers ``m + 1`` intervals)."""
    cut = np.asarray(depth) > threshold
    return float(dx * np.count_nonzero(cut[:-1] | cut[1:]))


def _trapezoid(n, dx):
    weights = np.full(n, dx)
    weights[[0, -1]] *= 0.5
    return weights


def least_material_depth(profile: Profile, constraints: Sequence[tuple[ArrayLike, ArrayLike]],
                         *, max_depth: float | None = None, refine: Callable | None = None,
                         scale: float = 1e-3, max_rounds: int = 1000,
                         extra_cost: ArrayLike = (), volume_weight: float = 1.0):
    """The least material to remove from ``profile`` so that linear constraints hold.

    Minimises the removed volume ``sum w_i d_i`` (trapezoidal weights) over depths
    ``0 <= d_i <= max_depth`` subject to ``A d <= b`` for every ``(A, b)`` in
    ``constraints``, by HiGHS (``highspy``). With ``refine``, constraint
    generation: ``refine(d)`` returns the constraints ``d`` still violates (an
    empty list when none), which are added and the problem solved again from the
    last basis (a warm start of the dual simplex) -- the optimum of the whole
    family when only part of it is written out.

    The building block of :func:`grind` and of :func:`vbictl.grind_for_bridge`.

    Parameters
    ----------
    profile : Profile
        The road before grinding (stations and spacing).
    constraints : list of (A, b)
        ``A`` (sparse or dense, one column per sample) and ``b``; e.g.
        :meth:`GrindingMachine.constraints`.
    max_depth : float, optional
        Largest depth (m), > 0.
    refine : callable, optional
        ``refine(depth) -> list of (A, b)``.
    scale : float
        Depth unit of the LP (m): rows are normalised and depths solved in this
        unit so that HiGHS's 1e-7 feasibility tolerance is relative to it.
    max_rounds : int
        Constraint-generation rounds before giving up.
    extra_cost : array_like, optional
        Costs of extra free unknowns ``t`` after the depths: the LP then minimises
        ``volume_weight * volume / dx + extra_cost @ t`` subject to
        ``A [d; t] <= b`` (blocks with ``len(profile)`` columns leave ``t`` out) --
        e.g. a bound on a response to be minimised.
    volume_weight : float
        Weight of the volume in the objective (with ``extra_cost``).

    Returns
    -------
    (numpy.ndarray, int, dict)
        The depth (m), the number of rounds, and ``{"rows": ..., "nonzeros": ...,
        "variables": ..., "extra": t}`` of the last LP solved.

    Raises
    ------
    GrindingInfeasible
        (a ``ValueError``) When no depth within ``max_depth`` meets the constraints.

    Examples
    --------
    Lower a 1 mm bump to 0.2 mm: 0.8 mm removed at one sample.

    >>> import numpy as np
    >>> from scipy import sparse
    >>> z = np.zeros(11); z[5] = 1e-3
    >>> p = Profile(z, dx=0.1)
    >>> A = sparse.csr_matrix(([-1.0], ([0], [5])), shape=(1, 11))   # -d5 <= 0.2 mm - z5
    >>> d, rounds, size = least_material_depth(p, [(A, np.array([0.2e-3 - 1e-3]))])
    >>> round(float(d[5]) * 1e3, 6), float(d.sum() - d[5])
    (0.8, 0.0)
    """
    import highspy

    n = len(profile)
    extra_cost = np.asarray(extra_cost, dtype=float)
    n_x = extra_cost.size
    inf = highspy.kHighsInf
    lp = highspy.Highs()
    lp.setOptionValue("output_flag", False)
    upper = inf if max_depth is None else max_depth / scale
    lp.addVars(n + n_x, np.concatenate([np.zeros(n), np.full(n_x, -inf)]),
               np.concatenate([np.full(n, upper), np.full(n_x, inf)]))
    cost = np.concatenate([volume_weight * _trapezoid(n, profile.dx) / profile.dx, extra_cost])
    lp.changeColsCost(n + n_x, np.arange(n + n_x, dtype=np.int32), cost)
    column_scale = sparse.diags(np.concatenate([np.full(n, scale), np.ones(n_x)]))
    size = {"variables": n + n_x, "rows": 0, "nonzeros": 0}

    def add(A, b):
        A = sparse.csr_matrix(A, dtype=float)
        if A.shape[1] < n + n_x:
            A = sparse.hstack([A, sparse.csr_matrix((A.shape[0], n + n_x - A.shape[1]))],
                              format="csr")
        A, b = _normalised(A @ column_scale, b)
        lp.addRows(A.shape[0], np.full(A.shape[0], -inf), b, A.nnz,
                   A.indptr[:-1].astype(np.int32), A.indices.astype(np.int32), A.data)
        size["rows"] += A.shape[0]
        size["nonzeros"] += int(A.nnz)

    for A, b in constraints:
        if A.shape[0]:
            add(A, b)
    status = highspy.HighsModelStatus
    for rounds in range(1, max_rounds + 1):
        # After new rows the dual simplex restarts from the last basis (a warm start).
        lp.run()
        st = lp.getModelStatus()
        if st != status.kOptimal and st not in (status.kInfeasible,
                                                status.kUnboundedOrInfeasible):
            lp.setOptionValue("solver", "ipm")  # another method when one hits round-off
            lp.run()
            lp.setOptionValue("solver", "choose")
            st = lp.getModelStatus()
        if st in (status.kInfeasible, status.kUnboundedOrInfeasible):
            limit = "" if max_depth is None else f" within max_depth = {max_depth:g} m"
            raise GrindingInfeasible(f"no grinding{limit} meets the constraints (the linear "
                                     "program is infeasible)")
        if st != status.kOptimal:
            raise RuntimeError(f"linear program failed: {lp.modelStatusToString(st)}")
        x = np.asarray(lp.getSolution().col_value)
        depth = np.maximum(x[:n], 0.0) * scale  # HiGHS may return -1e-12 for a zero depth
        new = [] if refine is None else [c for c in refine(depth) if c[0].shape[0]]
        if not new:
            return depth, rounds, {**size, "extra": x[n:].copy()}
        for A, b in new:
            add(A, b)
    raise RuntimeError(f"constraint generation did not converge in {max_rounds} rounds")


def _normalised(A, b):
    """``A x <= b`` with each row divided by its largest coefficient."""
    A = sparse.csr_matrix(A, dtype=float)
    peak = np.asarray(abs(A).max(axis=1).todense()).ravel()
    peak[peak == 0] = 1.0
    inv = sparse.diags(1.0 / peak)
    return (inv @ A).tocsr(), np.asarray(b, dtype=float) / peak


# --------------------------------------------------------------------------- straightedge rows
def _straightedge_rows(profile, op, limit, active):
    """``|D (z - d)| <= limit`` for the rows ``active`` of the deviation operator ``D``."""
    sub = op[active]
    dz = sub @ profile.elevation
    return sparse.vstack([-sub, sub], format="csr"), np.concatenate([limit - dz, limit + dz])


def _worst_rows(dev, limit, n, exclude=None):
    """Rows of the deviation out of ``limit``, at most the ``4 n`` worst."""
    rows = np.flatnonzero(np.abs(dev) > limit)
    if exclude is not None:
        rows = np.setdiff1d(rows, exclude)
    if rows.size > 4 * n:
        rows = rows[np.argpartition(-np.abs(dev[rows]), 4 * n)[:4 * n]]
    return np.sort(rows)


def straightedge_constraints(profile: Profile, length: float, tolerance: float,
                             kind: str = "rolling"):
    """``(constraints, refine)`` for :func:`least_material_depth`: the criterion
    ``|deviation| <= tolerance`` of a rolling or sliding straightedge.

    Rolling: one row per centre station, all at once. Sliding (one row per chord
    and point under it): the at most ``4 len(profile)`` worst out of tolerance first,
    then, by ``refine``, those each solution still violates.
    """
    check.choice("kind", kind, ("rolling", "sliding"))
    tolerance = check.positive("tolerance", tolerance)
    r, m, f = _samples(profile, length)
    op = _operator(profile, kind, r, m, f)[0]
    n = len(profile)
    # aim 1e-6 inside the tolerance so the result passes its check with round-off
    limit = tolerance * (1 - 1e-6)
    dz = op @ profile.elevation
    state = {"active": (np.arange(op.shape[0]) if op.shape[0] <= 4 * n
                        else _worst_rows(dz, limit, n))}

    def refine(depth):
        dev = dz - op @ depth
        new = _worst_rows(dev, tolerance * (1 - 1e-7), n, exclude=state["active"])
        if new.size == 0:
            return []
        state["active"] = np.union1d(state["active"], new)
        return [_straightedge_rows(profile, op, limit, new)]

    return [_straightedge_rows(profile, op, limit, state["active"])], refine


def never_rougher_constraints(profile: Profile):
    """``(constraints, refine)`` for :func:`least_material_depth`: the ground surface no
    rougher than ``profile`` -- its largest slope between samples not above the
    original's (linear rows) and its IRI not above the original's (cuts of the
    convex IRI, :func:`vbictl.profiles.roughness.iri_gradient`, added while a
    solution still raises it; a profile shorter than the IRI's 11 m start has no
    IRI, and only the slope is kept)."""
    z, dx = profile.elevation, profile.dx
    n = z.size
    steep = float(np.max(np.abs(np.diff(z))))
    rows = np.arange(n - 1)
    D = sparse.csr_matrix((np.concatenate([-np.ones(n - 1), np.ones(n - 1)]),
                           (np.tile(rows, 2), np.concatenate([rows, rows + 1]))), shape=(n - 1, n))
    dz = D @ z
    # |D (z - d)| <= steep
    slope_rows = (sparse.vstack([-D, D], format="csr"),
                  np.concatenate([steep - dz, steep + dz]))
    try:
        limit = iri_gradient(profile)[0]
    except ValueError:  # shorter than the IRI's 11 m initialisation: no IRI to keep
        return [slope_rows], lambda depth: []

    def refine(depth):
        value, grad = iri_gradient(Profile(z - depth, dx))
        if value <= limit * (1 + 1e-9):
            return []
        # iri(z - d) >= value - grad @ (d - depth) (convexity): keep that bound at the limit
        return [(-grad[None, :], np.array([limit * (1 - 1e-6) - value - grad @ depth]))]

    return [slope_rows], refine


def _chain(*refines):
    """One ``refine`` for :func:`least_material_depth` that asks each of ``refines``."""
    return lambda depth: [c for r in refines for c in r(depth)]


# --------------------------------------------------------------------------- the heuristic
def _head_cuts(g, centres, targets, machine, dx, kappa):
    """Lower ``g`` under machine head paths, one through each ``(centre, target)``.

    Each path runs parallel to the chord of the machine's bogies (the road's local
    grade over one wheelbase) and bends upward with curvature ``kappa`` (at most the
    head's tightest sag), ``h(x) = target + slope (x - xc) + kappa (x - xc)^2 / 2``;
    the cut is ``g <- min(g, h)``, so the surface stays a machine-cut one.
    """
    n = g.size
    if centres.size == 0:
        return g
    half = max(1, int(round(0.5 * machine.wheelbase / dx)))
    lo = np.clip(centres - half, 0, n - 1)
    hi = np.clip(centres + half, 0, n - 1)
    slope = (g[hi] - g[lo]) / np.maximum(hi - lo, 1) / dx
    out = g.copy()
    margin = max(1, machine.max_lag(dx, n))
    reach = half + margin
    todo = np.arange(centres.size)
    while todo.size:
        offs = np.arange(-reach, reach + 1)
        idx = centres[todo, None] + offs[None, :]
        inside = (idx >= 0) & (idx < n)
        xo = offs[None, :] * dx
        h = targets[todo, None] + slope[todo, None] * xo + 0.5 * kappa * xo ** 2
        cuts = inside & (h < g[np.clip(idx, 0, n - 1)])
        np.minimum.at(out, idx[cuts], h[cuts])
        # A path that still cuts within half a wheelbase of its window's edge is followed
        # further: the sag at a cut station looks that far to either side, and a path
        # left off there would be a head lifted out at once (a wall, not a machine cut).
        near = np.zeros(todo.size, dtype=bool)
        for side in (slice(0, margin), slice(-margin, None)):
            j = idx[:, side]
            near |= np.any(cuts[:, side], axis=1) & np.any((j > 0) & (j < n - 1), axis=1)
        todo = todo[near]
        reach *= 2
        if reach > 4 * n:
            break
    return out


def _iterative(z, dx, max_depth, measure, machine, kappa=None):
    """Cut bumps and the supports of dips with machine head paths until nothing is out.

    ``measure(g)`` returns ``(points, targets, supports, support_targets)`` for the
    surface ``g``: each bump's point and the elevation it is cut to, and each dip's
    straightedge supports (a COO matrix, one row per dip) with the elevation they are
    cut to. Every pass only lowers the surface, so the passes converge; with a
    machine each cut is a head path of curvature ``kappa`` (:func:`_head_cuts`),
    without one a single sample.
    """
    g = z.copy()
    floor = None if max_depth is None else z - max_depth
    for passes in range(1, 100_001):
        points, targets, supports, support_targets = measure(g)
        if points.size == 0 and support_targets.size == 0:
            return z - g, passes
        centres = np.concatenate([points, supports.col]).astype(int)
        aims = np.concatenate([targets, support_targets[supports.row]])
        if machine is None:
            new = g.copy()
            np.minimum.at(new, centres, aims)
        else:
            new = _head_cuts(g, centres, aims, machine, dx, kappa)
        if floor is not None:
            new = np.maximum(new, floor)
        if np.array_equal(new, g):
            raise ValueError(f"the iterative method cannot meet the criterion within "
                             f"max_depth = {max_depth:g} m; try method='optimal'")
        g = new
    raise RuntimeError("iterative grinding did not converge")


def _linear_measure(op, own, supports, limit):
    def measure(g):
        dev = op @ g  # chord - point
        bumps = np.flatnonzero(dev < -limit)
        dips = np.flatnonzero(dev > limit)
        aim = _AIM * limit
        # a bump is cut to aim above its chord; a dip's supports to aim above its floor
        return (own[bumps], g[own[bumps]] + dev[bumps] + aim, supports[dips].tocoo(),
                g[own[dips]] + aim)
    return measure


def _resting_measure(r, m, limit):
    state = {}

    def measure(g):
        # Only windows touching samples lowered since the last pass can change.
        if not state:
            _, worst, worst_at, support = _resting(g, r, m)
            state.update(g=g.copy(), worst=worst, worst_at=worst_at, support=support)
        else:
            changed = np.flatnonzero(g != state["g"])
            if changed.size:
                # windows [i, i + m] with i in [j - m, j] for a changed sample j, and
                # i = j - m - 1 too where L/dx is not whole: that edge's far end lies
                # between samples j - 1 and j (_resting)
                reach = m + (_fraction(r, m) > 0)
                n_win = state["worst"].size
                marks = np.zeros(n_win + 1, dtype=int)
                np.add.at(marks, np.maximum(changed - reach, 0), 1)
                np.add.at(marks, np.minimum(changed + 1, n_win), -1)
                starts = np.flatnonzero(np.cumsum(marks)[:n_win] > 0)
                _, w_, at_, sup_ = _resting(g, r, m, starts)
                state["worst"][starts], state["worst_at"][starts] = w_, at_
                state["support"][starts] = sup_
                state["g"] = g.copy()
        worst, worst_at, support = state["worst"], state["worst_at"], state["support"]
        dips = np.flatnonzero(worst > limit)
        k = np.repeat(np.arange(dips.size), 2)
        at = sparse.coo_matrix((np.ones(k.size), (k, support[dips].ravel())),
                               shape=(dips.size, g.size))
        empty = np.zeros(0, dtype=int)
        return empty, np.zeros(0), at, g[worst_at[dips]] + _AIM * limit
    return measure


# --------------------------------------------------------------------------- grind
def check_method_kind(method: str, kind: str) -> None:
    """Refuse a straightedge ``kind`` that the grinding ``method`` cannot meet: the linear
    programmes take the rolling or sliding edge only (a resting edge's supports move with
    the cut, so its deviation is not linear in the surface)."""
    if method != "iterative" and kind == "resting":
        raise ValueError(f"method={method!r} supports kind='rolling' or 'sliding' (the "
                         "resting straightedge is not linear in the surface); use "
                         "method='iterative'")


def grind(profile: Profile, length: float, tolerance: float, method: str = "optimal",
          kind: str = "rolling", max_depth: float | None = None,
          machine: GrindingMachine | None = None) -> GrindResult:
    """Lower the surface, as a grinding machine can, until a straightedge criterion holds.

    Material is only ever removed (the result is never above the original).

    ``"optimal"`` solves the linear program: minimise the removed volume
    ``sum w_i d_i`` (trapezoidal weights) over depths ``0 <= d_i <= max_depth``
    subject to ``|D (z - d)| <= tolerance`` for every straightedge position (``D``
    the sparse deviation operator of ``kind``: rolling, one row per centre
    station; sliding, one row per chord and point under it) and to the machine's
    constraints (:meth:`GrindingMachine.constraints`: no sag the machine cannot
    leave), by HiGHS (:func:`least_material_depth`, with constraint generation for
    the sliding criterion's many rows).

    ``"iterative"`` is a ProVAL-like heuristic run with the machine's own head
    paths: each pass cuts every point that stands more than the tolerance above
    its straightedge line down to 0.9 of the tolerance above it, and for each dip
    deeper than the tolerance cuts the straightedge's supports down to 0.9 of the
    tolerance above the dip's bottom -- each cut a head path along the local grade
    with the head's tightest sag -- until nothing is out of tolerance. Each pass
    only lowers the surface, so the passes converge; the result is feasible and
    machine-cut, but not minimal.

    ``"unconstrained"`` is the least-material program without the machine: each
    sample lowered on its own. It is a lower bound of the material, not a surface
    a grinder can leave (it cuts notches one sample wide).

    Parameters
    ----------
    profile : Profile
        Elevation in m.
    length : float
        Straightedge length (m).
    tolerance : float
        Allowed ``|deviation|`` (m), > 0.
    method : {"optimal", "iterative", "unconstrained"}
        See above.
    kind : {"rolling", "sliding", "resting"}
        Straightedge definition; the linear programs support ``"rolling"`` and
        ``"sliding"`` (the resting edge moves with the surface, so that
        criterion is not linear in it).
    max_depth : float, optional
        Largest removal depth (m), > 0; default the machine's ``max_depth``.
        :class:`GrindingInfeasible` (a ``ValueError``) when the criterion cannot
        be met within it.
    machine : GrindingMachine, optional
        Default :data:`DEFAULT_MACHINE`; ``"unconstrained"`` takes only its
        ``max_depth``.

    Returns
    -------
    GrindResult

    Warns
    -----
    RuntimeWarning
        When ``"iterative"`` lowered every station: its cuts cascaded (on very rough
        roads, under a sliding edge), and the result, though it meets the criterion, is
        several times the least material.

    Examples
    --------
    A 6 m undulation of 4 mm, ground to 1/8 in over 10 ft:

    >>> import numpy as np
    >>> from vbictl.units import ft, inch
    >>> x = np.arange(0, 30.0, 0.0254)
    >>> p = Profile(0.004 * np.sin(2 * np.pi * x / 6.0), dx=0.0254)
    >>> g = grind(p, 10 * ft, inch / 8)
    >>> g.check().passed, bool(np.all(g.profile.elevation <= p.elevation))
    (True, True)
    >>> DEFAULT_MACHINE.excess_sag(p, g.profile) < 1e-9       # a surface the machine leaves
    True
    >>> lower = grind(p, 10 * ft, inch / 8, method="unconstrained")
    >>> bool(lower.volume <= g.volume <= grind(p, 10 * ft, inch / 8, method="iterative").volume)
    True
    """
    check.choice("method", method, GRIND_METHODS)
    check.choice("kind", kind, KINDS)
    tolerance = check.positive("tolerance", tolerance)
    if machine is None:
        machine = DEFAULT_MACHINE
    elif not isinstance(machine, GrindingMachine):
        raise TypeError(f"machine must be a GrindingMachine, got {type(machine).__name__}")
    if max_depth is not None:
        max_depth = check.positive("max_depth", max_depth)
    else:
        max_depth = machine.max_depth
    if method == "unconstrained":
        machine = None
    r, m, f = _samples(profile, length)
    # aim a hair inside the tolerance so that the result passes the check with round-off
    limit = tolerance * (1 - 1e-6)
    if method != "iterative":
        check_method_kind(method, kind)
        rows, refine = straightedge_constraints(profile, length, tolerance, kind)
        held = None
        if machine is not None:
            extra = [machine.lp_constraints(profile), never_rougher_constraints(profile)]
            rows += [c for part, _ in extra for c in part]
            held = extra[0][1]
            refine = _chain(refine, *(r for _, r in extra))
        try:
            depth, rounds, _ = least_material_depth(profile, rows, max_depth=max_depth,
                                                    refine=refine, scale=tolerance)
        except GrindingInfeasible:
            limit = "" if max_depth is None else f" within max_depth = {max_depth:g} m"
            if getattr(held, "held", 0):
                # the held stations' rows exclude some machine cuts (module docstring)
                raise GrindingInfeasible(
                    f"found no grinding{limit} that meets the criterion with the machine's "
                    f"constraints after holding {held.held} station(s) to the head's sag "
                    "(a choice of this program's rounds: a cut may still exist); a larger "
                    "max_depth or method='iterative' may find one") from None
            raise GrindingInfeasible(f"no grinding{limit} meets the criterion"
                                     + ("" if machine is None else " with the machine's "
                                        "constraints")) from None
    else:
        # The heuristic's paths sag at most _PATH_SAG of the tolerance under the
        # straightedge: the machine's tightest sag may exceed the tolerance itself, and a
        # trough cut that tightly reads as a new dip (the passes then never end).
        kappa = None if machine is None else min(
            machine.sag_curvature, 2 * _PATH_SAG * tolerance / (0.5 * length) ** 2)
        measure = (_resting_measure(r, m, limit) if kind == "resting"
                   else _linear_measure(*_operator(profile, kind, r, m, f), limit))
        depth, rounds = _iterative(profile.elevation, profile.dx, max_depth, measure, machine,
                                   kappa)
        if max_depth is not None and machine is not None:
            # the heuristic holds max_depth by clamping the surface, which can leave cut
            # stations below every head path (an audit: 289 of 346 on a 30 ft class C road)
            missed = machine.excess_sag(profile, profile.elevation - depth)
            if missed > 1e-9:
                import warnings

                warnings.warn(f"the iterative heuristic's cuts were clamped at max_depth = "
                              f"{max_depth:g} m, which leaves stations up to {missed:.3g} m "
                              "below every head path (not a machine cut); method='optimal' "
                              "keeps max_depth with the machine's paths", RuntimeWarning,
                              stacklevel=2)
        if depth.min() > 1e-12:
            # its cuts cascaded (each leaves new edges under a sliding edge): reported, as a
            # result that meets the criterion by lowering the whole road is no remedy (an
            # audit's 80 ft class C road, 1/4 in / 25 ft sliding: 13.6x the least material,
            # every station at least 0.77 in down)
            import warnings

            warnings.warn(f"the iterative heuristic lowered every station of profile "
                          f"{profile.name or ''} (by {depth.min():.3g} m at least, "
                          f"{float(_trapezoid(depth.size, profile.dx) @ depth):.3g} m^3 per m "
                          "width): its cuts cascaded; method='optimal' removes the least "
                          "material", RuntimeWarning, stacklevel=2)
    ground = profile.elevation - depth
    out = Profile(ground, dx=profile.dx, start=profile.start, name=profile.name,
                  metadata={**profile.metadata, "ground": {"method": method, "kind": kind,
                                                           "length": float(length),
                                                           "tolerance": tolerance}})
    weights = _trapezoid(depth.size, profile.dx)
    return GrindResult(profile=out, depth=depth, volume=float(weights @ depth),
                       ground_length=_ground_length(depth, profile.dx),
                       max_depth=float(depth.max()), original=profile, method=method, kind=kind,
                       length=float(length), tolerance=tolerance, iterations=rounds,
                       machine=machine)
