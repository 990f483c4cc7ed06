"""Calibration of equivalent-beam factors against a reference response.

The study notes reduce a bridge to a single line girder from its midspan
stiffness and first frequency, then search for the stiffness factor that makes
the line model agree with a 3D finite-element model: 4.07 over the whole time
history of the 40 ft span, 1.04 near midspan (+-3 % of the span), 1.12 for the
displacement amplification ("Methods of reducing bridge down to single line").
:func:`calibrate` does that search: it scales a bridge by factors, runs the
crossing and fits the factors (bounded, ``scipy.optimize``) to a reference time
history or to a reference amplification.

Scaling is uniform along the bridge, so the mode shapes never change: a
stiffness factor ``s`` multiplies ``EI`` (every modal stiffness) and a mass
factor ``m`` multiplies the mass (every modal mass); damping ratios are kept.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np
import pandas as pd
import scipy.optimize

from . import _validation as check
from .bridges import STATIC_CONVENTIONS, Bridge, ContinuousBeam, LumpedBridge, SimplySupportedBeam
from .metrics import _window_mask, static_reference
from .simulate import CrossingResponse, _LiftOffLog, crossing_response, default_time_step

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike

    from .bridges import StaticConvention
    from .metrics import DafSense
    from .profiles import Profile
    from .simulate import CrossingResponse
    from .vehicles import Vehicle

__all__ = ["CASE_KEYS", "PARAMETERS", "CalibrationResult", "CalibrationWarning", "calibrate",
           "scale_bridge"]

#: Factors :func:`calibrate` can fit.
PARAMETERS = ("stiffness_factor", "mass_factor")


def scale_bridge(bridge: Bridge, stiffness_factor: float = 1.0, mass_factor: float = 1.0,
                 hold: str = "frequency") -> Bridge:
    """A copy of ``bridge`` with its stiffness and mass scaled uniformly.

    Parameters
    ----------
    bridge : SimplySupportedBeam, ContinuousBeam or LumpedBridge
    stiffness_factor : float
        Multiplies ``EI`` (the stiffness of a lumped bridge), > 0.
    mass_factor : float
        Multiplies the mass, > 0.
    hold : {"frequency", "mass"}
        ``"frequency"``: the stiffness factor keeps the frequencies (the mass
        scales with it), as the notes' ``bridge2beam`` does with a factored
        midspan stiffness and the measured frequency; then ``mass_factor``
        scales the mass on top (frequencies ``/ sqrt(mass_factor)``).
        ``"mass"``: the stiffness factor leaves the mass alone (frequencies
        ``* sqrt(stiffness_factor / mass_factor)``).

    Examples
    --------
    >>> b = SimplySupportedBeam.from_frequency(20.0, 4.0, mass=1e5)
    >>> s = scale_bridge(b, stiffness_factor=1.12)
    >>> round(s.EI / b.EI, 6), round(float(s.frequencies[0]), 6)
    (1.12, 4.0)
    >>> round(float(scale_bridge(b, 4.0, hold="mass").frequencies[0]), 6)
    8.0
    """
    s = check.positive("stiffness_factor", stiffness_factor)
    m = check.positive("mass_factor", mass_factor)
    check.choice("hold", hold, ("frequency", "mass"))
    m = m * s if hold == "frequency" else m
    if isinstance(bridge, ContinuousBeam):
        return ContinuousBeam(bridge.span_lengths, bridge.EI * s, bridge.mass_per_length * m,
                              supports=bridge.supports, damping_ratio=bridge.damping_ratio,
                              n_modes=bridge.n_modes, elements_per_span=bridge.elements_per_span)
    if isinstance(bridge, SimplySupportedBeam):
        return SimplySupportedBeam(bridge.length, bridge.EI * s, bridge.mass_per_length * m,
                                   damping_ratio=bridge.damping_ratio, n_modes=bridge.n_modes)
    if isinstance(bridge, LumpedBridge):
        return LumpedBridge(bridge.mass * m, bridge.stiffness * s, bridge.length,
                            damping_ratio=float(bridge.damping_ratio[0]))
    raise TypeError("bridge must be a SimplySupportedBeam, ContinuousBeam or LumpedBridge, got "
                    f"{type(bridge).__name__}")


class CalibrationWarning(UserWarning):
    """A calibration whose factors the references do not determine.

    :func:`calibrate` issues it when a fitted factor ends on a bound of its
    search range (the best fit may lie outside it, or the model cannot match
    the reference at all) or when the fitted quantity hardly moves with a
    factor (a small error in the reference is then a large error in the
    factor). The result's ``warnings`` lists the same messages.
    """


@dataclass
class CalibrationResult:
    """What :func:`calibrate` found.

    Attributes
    ----------
    factors : dict
        The fitted factors by name (``"stiffness_factor"``, ``"mass_factor"``).
    bridge : Bridge
        The fitted bridge (:func:`scale_bridge` of the start bridge).
    misfit : float
        The training misfit: over the training references, the root mean square
        of each reference's misfit -- for a time history the RMS of
        ``(w - w_ref) / max |w_ref|`` over the compared times, for an
        amplification ``|DAF - DAF_ref| / DAF_ref``.
    response : CrossingResponse
        The crossing of the fitted bridge for the first training reference.
    scan : pandas.DataFrame
        The coarse scan that chose the starting point (factors and misfit).
    success : bool
        The refinement's convergence flag (``scipy.optimize.least_squares``).
    n_evaluations : int
        Crossings run in all.
    cases : pandas.DataFrame
        One row per reference: ``set`` (``"train"`` or ``"test"``), ``kind``
        (``"history"`` or ``"daf"``), ``misfit`` at the fitted factors, and for
        amplifications the ``target`` and fitted ``daf``.
    test_misfit : float or None
        The same measure as ``misfit`` over the held-out references (None
        without a test set): how well the factors generalise.
    sensitivity : dict
        Per factor, the RMS relative change of the fitted quantity per relative
        change of the factor at the fit (``d r / d log f``; for a DAF target
        the DAF's elasticity): 0.1 means a 1 % error in the reference is a 10 %
        error in the factor.
    on_bound : dict
        Per factor, ``"lower"``, ``"upper"`` or None.
    responses : list of CrossingResponse
        The fitted bridge's crossing for every reference, in the order of
        ``cases``.
    warnings : list of str
        The :class:`CalibrationWarning` messages of this fit.
    references : list
        Every reference in the order of ``cases``: ``(time, displacement)`` arrays of a
        history (at output point ``point``), None for an amplification target; what
        :meth:`plot` draws the fit against.
    """

    factors: dict
    bridge: Bridge
    misfit: float
    response: CrossingResponse
    scan: pd.DataFrame = field(repr=False)
    success: bool = True
    n_evaluations: int = 0
    cases: pd.DataFrame = field(default=None, repr=False)
    test_misfit: float | None = None
    sensitivity: dict = field(default_factory=dict)
    on_bound: dict = field(default_factory=dict)
    responses: list = field(default_factory=list, repr=False)
    warnings: list = field(default_factory=list)
    references: list = field(default_factory=list, repr=False)

    def plot(self, reference: CrossingResponse | tuple | list | None = None, **kwargs):
        """The fitted crossing against the reference, and the scan of the misfit (see
        :func:`vbictl.plotting.calibration_plot`).

        Parameters
        ----------
        reference : CrossingResponse, (time, displacement) or list of them, optional
            Histories to draw the fit against; default the references :func:`calibrate`
            fitted (:attr:`references`).
        **kwargs
            Keywords of :func:`vbictl.plotting.calibration_plot` (``point``, ``scan``,
            units by name, ``ax``, ``label``, ``title``, line properties).

        Returns
        -------
        control.ControlPlot

        Examples
        --------
        >>> import vbictl as vb
        >>> beam = vb.SimplySupportedBeam.from_frequency(12.0, 9.94, mass=2.5e4)
        >>> truck = vb.SprungMass.from_frequency(3.5e3, 3.2, 0.2)
        >>> ref = vb.crossing_response(scale_bridge(beam, 1.12), truck, speed=18.0)
        >>> fit = calibrate(beam, truck, None, 18.0, ref, scan_points=5,
        ...                 bounds={"stiffness_factor": (0.5, 2)})
        >>> fit.plot(title="1.12 recovered").axes.shape
        (2, 1)
        """
        from .plotting import calibration_plot

        return calibration_plot(self, reference, **kwargs)


def _reference_history(reference, point):
    if isinstance(reference, CrossingResponse):
        w = np.asarray(reference.displacement)
        return reference.time, (w[:, point] if w.ndim == 2 else w)
    if isinstance(reference, tuple) and len(reference) == 2:
        t = check.finite_array("reference time", reference[0], ndim=1, min_size=2)
        w = check.finite_array("reference displacement", reference[1], ndim=1)
        if w.size != t.size:
            raise ValueError(f"reference: time and displacement differ in length ({t.size} and "
                             f"{w.size})")
        if np.any(np.diff(t) <= 0):
            raise ValueError("reference time must be strictly increasing")
        return t, w
    raise TypeError("reference must be a CrossingResponse, a (time, displacement) pair of arrays "
                    f"or a number (the target DAF); got {type(reference).__name__}")


#: The keys a reference case of :func:`calibrate` may set.
CASE_KEYS = ("vehicle", "profile", "speed", "bridge_start", "reference")


@dataclass
class _Case:
    """One reference of a calibration: its crossing inputs and what to match."""

    vehicle: object
    profile: object
    speed: float
    bridge_start: float
    target_daf: float | None = None
    t_ref: np.ndarray | None = None
    w_ref: np.ndarray | None = None
    scale_ref: float = 1.0
    static: object = None  # the DAF's fixed static reference (m), or the convention's name


def _case(spec, defaults, point, label) -> _Case:
    if not isinstance(spec, dict):
        raise TypeError(f"{label} must be a dict with keys among {CASE_KEYS}, got "
                        f"{type(spec).__name__}")
    unknown = set(spec) - set(CASE_KEYS)
    if unknown:
        raise ValueError(f"{label}: unknown key(s) {sorted(unknown)}; accepted: "
                         f"{', '.join(CASE_KEYS)}")
    given = {**defaults, **spec}
    if given["reference"] is None:
        raise ValueError(f"{label} needs a 'reference' (a time history or a target DAF)")
    if given["vehicle"] is None or given["speed"] is None:
        raise ValueError(f"{label} needs a vehicle and a speed (its own or the call's)")
    case = _Case(given["vehicle"], given["profile"], check.positive(f"{label} speed",
                                                                    given["speed"]),
                 check.real(f"{label} bridge_start", given["bridge_start"]))
    reference = given["reference"]
    if isinstance(reference, (int, float, np.floating, np.integer)) and not isinstance(
            reference, bool):
        case.target_daf = check.positive(f"{label} reference (target DAF)", reference)
    else:
        case.t_ref, case.w_ref = _reference_history(reference, point)
        case.scale_ref = float(np.max(np.abs(case.w_ref)))
        if case.scale_ref == 0:
            raise ValueError(f"{label}: reference displacement is zero everywhere: nothing "
                             "to fit")
    return case


def _split(cases, test, seed):
    """(train, test) lists of case indices: ``test`` a fraction of the cases held out."""
    n = len(cases)
    if test is None:
        return list(range(n)), []
    frac = check.in_range("test", test, 0.0, 1.0)
    k = round(frac * n)
    if not 1 <= k <= n - 1:
        raise ValueError(f"test = {test!r} of {n} references holds out {k}: it must leave at "
                         "least one reference to fit and one to test")
    order = check.generator("seed", seed).permutation(n)
    return sorted(order[k:].tolist()), sorted(order[:k].tolist())


def calibrate(bridge: Bridge, vehicle: Vehicle | None = None, profile: Profile | None = None,
              speed: float | None = None,
              reference: CrossingResponse | tuple[ArrayLike, ArrayLike] | float | None = None,
              parameters: Sequence[str] = ("stiffness_factor",), *,
              cases: Sequence[dict] | None = None, test: float | Sequence[dict] | None = None,
              seed: int | None = None, bounds: dict[str, tuple[float, float]] | None = None,
              hold: str = "frequency", static: StaticConvention = "model",
              fixed_static: bool = False, window: None | str | tuple[float, float] = None,
              point: int = 0, sense: DafSense = "down",
              bridge_start: float = 0.0, until: Literal["exit", "profile_end"] | float = "exit",
              dt: float | None = None, scan_points: int = 9, xtol: float = 1e-8,
              min_sensitivity: float = 0.2) -> CalibrationResult:
    """Fit equivalent-beam factors so the crossings match references.

    One reference (``vehicle, profile, speed, reference``), or several fitted
    jointly (``cases=``: several profiles, vehicles or speeds at once), with a
    share held out to test how the factors generalise (``test=``).

    Parameters
    ----------
    bridge : SimplySupportedBeam, ContinuousBeam or LumpedBridge
        The starting equivalent beam (factors 1), e.g. from
        :meth:`~vbictl.SimplySupportedBeam.from_midspan_stiffness`.
    vehicle, profile, speed
        As in :func:`~vbictl.crossing_response`; with ``cases``, the defaults
        of the cases that do not set their own.
    reference : CrossingResponse, (time, displacement) or float
        A deflection time history to match at output point ``point`` (s, m;
        e.g. a 3D FE model's midspan history on the same time origin: front axle
        at station 0 at ``t = 0``), or a target amplification (DAF, with
        ``static`` and ``window``). Leave it None with ``cases``.
    parameters : sequence of str
        Which of ``"stiffness_factor"``, ``"mass_factor"`` to fit (the others stay 1).
    cases : sequence of dict, optional
        References fitted jointly, each a dict with keys among :data:`CASE_KEYS`
        (``"vehicle"``, ``"profile"``, ``"speed"``, ``"bridge_start"``,
        ``"reference"``; missing keys take the call's values). Each reference
        weighs the same in the fit, whatever its number of samples.
    test : float or sequence of dict, optional
        References held out of the fit and scored at the fitted factors: a
        fraction in (0, 1) of ``cases`` (drawn with ``seed``), or references
        of their own (dicts as in ``cases``). The result's ``test_misfit``
        and ``cases`` report them.
    seed : int, optional
        Seeds the choice of a fractional ``test`` set.
    bounds : dict, optional
        ``{name: (low, high)}`` for each fitted factor, ``0 < low < high``;
        default ``(0.1, 10)``.
    hold : {"frequency", "mass"}
        What the stiffness factor keeps (see :func:`scale_bridge`).
    static, window, point, sense
        The DAF convention, window, output point and sense (see
        :meth:`CrossingResponse.daf`); ``window`` also restricts a time-history
        fit to times when the front axle's span coordinate lies in it (the
        notes' "near midspan, +-3 % of the span" is
        ``window=(0.47 * L, 0.53 * L)``).
    fixed_static : bool
        For DAF targets: False (default) divides each candidate's peak by that
        candidate's own static deflection, so numerator and denominator both
        move with the stiffness and the DAF barely does; True divides by the
        *start* bridge's static deflection (by ``static``) for every candidate,
        which fits the peak deflection the target DAF implies for the start
        beam -- the notes' use of a factor to match a measured amplification.
    bridge_start, until
        As in :func:`~vbictl.crossing_response` (``bridge_start`` the default of
        the cases).
    dt : float, optional
        Time step (s) for every crossing of the search; default 50 steps per
        period of the stiffest, lightest bridge within the bounds (over every
        reference's vehicle and speed), so that the grid -- and the misfit's
        smoothness -- does not change with the factors.
    scan_points : int, optional
        Points per factor of the log-spaced coarse scan (>= 2) that picks the
        start of the bounded least-squares refinement.
    xtol : float, optional
        Relative tolerance of the refinement on the factors' logarithms
        (scaled to the bounds).
    min_sensitivity : float, optional
        Warn (:class:`CalibrationWarning`) when a factor's ``sensitivity`` at
        the fit is below this, >= 0; default 0.2: a 1 % change of the factor
        moving the fitted quantity by less than 0.2 %.

    Returns
    -------
    CalibrationResult

    Warns
    -----
    CalibrationWarning
        A fitted factor on a bound of its range, a factor the references
        hardly determine (``sensitivity < min_sensitivity``), or a reference time
        history reaching outside the simulated crossing (its samples there are not
        compared).

    Notes
    -----
    The refinement is ``scipy.optimize.least_squares`` (trust-region
    reflective, bounded) on the logarithms of the factors, scaled to the bounds. A single target DAF
    can be met by several stiffness factors (the DAF is not monotone in the
    bridge frequency); the scan's best point decides which one is returned,
    so look at ``result.scan``. With ``hold="frequency"`` a stiffness factor
    scales the peak and the static deflection alike, so a DAF target with its
    own static reference identifies it poorly (the warning says so); fit a
    time history, several references, or use ``fixed_static=True``.

    Examples
    --------
    Recover a known stiffness factor from a synthetic reference:

    >>> import numpy as np, vbictl as vb
    >>> beam = vb.SimplySupportedBeam.from_frequency(12.0, 9.94, mass=2.5e4)
    >>> truck = vb.SprungMass.from_frequency(3.5e3, 3.2, 0.2)
    >>> truth = scale_bridge(beam, 1.12)
    >>> ref = vb.crossing_response(truth, truck, speed=18.0)
    >>> fit = calibrate(beam, truck, None, 18.0, ref, bounds={"stiffness_factor": (0.5, 2)})
    >>> round(fit.factors["stiffness_factor"], 4)
    1.12

    Jointly over two speeds, a third held out to test the fit:

    >>> refs = [{"speed": v, "reference": vb.crossing_response(truth, truck, speed=v)}
    ...         for v in (15.0, 18.0, 21.0)]
    >>> fit = calibrate(beam, truck, cases=refs[:2], test=refs[2:],
    ...                 bounds={"stiffness_factor": (0.5, 2)})
    >>> fit.cases["set"].tolist(), bool(fit.test_misfit < 1e-6)
    (['train', 'train', 'test'], True)
    """
    if not isinstance(bridge, Bridge):
        raise TypeError(f"bridge must be a vbictl Bridge, got {type(bridge).__name__}")
    check.choice("hold", hold, ("frequency", "mass"))
    if isinstance(parameters, str):
        parameters = (parameters,)
    names = tuple(parameters)
    if not names or len(set(names)) != len(names):
        raise ValueError(f"parameters must name distinct factors among {PARAMETERS}, got {names}")
    for name in names:
        check.choice("parameters", name, PARAMETERS)
    bounds = {} if bounds is None else dict(bounds)
    for key in bounds:
        if key not in names:
            raise ValueError(f"bounds: {key!r} is not a fitted parameter ({', '.join(names)})")
    lo, hi = [], []
    for name in names:
        b = bounds.get(name, (0.1, 10.0))
        if not isinstance(b, (tuple, list)) or len(b) != 2:
            raise ValueError(f"bounds[{name!r}] must be (low, high), got {b!r}")
        low, high = check.positive(f"bounds[{name!r}][0]", b[0]), check.positive(
            f"bounds[{name!r}][1]", b[1])
        if not low < high:
            raise ValueError(f"bounds[{name!r}] must have low < high, got {b!r}")
        lo.append(low)
        hi.append(high)
    n_scan = check.positive_int("scan_points", scan_points)
    if n_scan < 2:
        raise ValueError(f"scan_points must be an integer >= 2, got {scan_points}")
    min_sensitivity = check.nonnegative("min_sensitivity", min_sensitivity)
    if not isinstance(fixed_static, (bool, np.bool_)):
        raise TypeError(f"fixed_static must be True or False, got {fixed_static!r}")

    defaults = {"vehicle": vehicle, "profile": profile, "speed": speed,
                "bridge_start": bridge_start, "reference": reference}
    if cases is None:
        if speed is None:
            raise ValueError("speed is required (or give cases=)")
        specs = [{}]
    else:
        if reference is not None:
            raise ValueError("give either reference or cases, not both")
        specs = list(cases)
        if not specs:
            raise ValueError("cases must hold at least one reference")
    if test is not None and not isinstance(test, (int, float, np.floating)):
        extra = list(test)
        if not extra:
            raise ValueError("test must hold at least one reference (or be a fraction)")
        all_cases = [_case(c, defaults, point, f"cases[{i}]") for i, c in enumerate(specs)]
        all_cases += [_case(c, defaults, point, f"test[{i}]") for i, c in enumerate(extra)]
        train, held = list(range(len(specs))), list(range(len(specs), len(all_cases)))
    else:
        if test is not None and isinstance(test, bool):
            raise TypeError(f"test must be a fraction or a sequence of references, got {test!r}")
        all_cases = [_case(c, defaults, point, "reference" if cases is None else f"cases[{i}]")
                     for i, c in enumerate(specs)]
        train, held = _split(all_cases, test, seed)
    if not isinstance(static, str):
        static_value = check.positive("static", static)
        for c in all_cases:
            c.static = static_value
    elif fixed_static:
        check.choice("static", static, STATIC_CONVENTIONS)
        at = float(np.atleast_1d(bridge.output_points)[point])
        for c in all_cases:
            c.static = static_reference(bridge, c.vehicle, static, at)
    else:
        check.choice("static", static, STATIC_CONVENTIONS)
        for c in all_cases:
            c.static = static

    # The optimiser works on z = 1 + log(f / low) / log(high / low), in [1, 2] for every
    # factor: scale-free like log f, but never near 0, where least_squares' relative
    # finite-difference steps and initial trust region (|z0|) would collapse.
    log_lo, log_span = np.log(lo), np.log(hi) - np.log(lo)

    def factors_of(u):
        return dict(zip(names, np.exp(log_lo + (np.asarray(u) - 1.0) * log_span)))

    def build(u):
        return scale_bridge(bridge, hold=hold, **factors_of(u))

    if dt is None:
        # The stiffest, lightest corner has the highest frequencies.
        corner = {"stiffness_factor": hi[names.index("stiffness_factor")]
                  if "stiffness_factor" in names else 1.0,
                  "mass_factor": lo[names.index("mass_factor")] if "mass_factor" in names
                  else 1.0}
        stiff = scale_bridge(bridge, hold=hold, **corner)
        dt = min(default_time_step(b, c.vehicle, c.speed) for b in (bridge, stiff)
                 for c in all_cases)
    dt = check.positive("dt", dt)
    count = [0]
    cache = {}

    def run(u, k):
        key = (k, tuple(np.round(u, 14)))
        if key not in cache:
            count[0] += 1
            c = all_cases[k]
            cache[key] = crossing_response(build(u), c.vehicle, c.profile, c.speed,
                                           bridge_start=c.bridge_start, until=until, dt=dt)
        return cache[key]

    def case_residuals(u, k, size=False):
        """The residuals of reference ``k``; with ``size``, also the size they are relative
        to (1 for a DAF, the RMS of the compared reference over its maximum)."""
        resp, c = run(u, k), all_cases[k]
        if c.target_daf is not None:
            r = np.array([(resp.daf(c.static, window, point, sense=sense) - c.target_daf)
                          / c.target_daf])
            return (r, 1.0) if size else r
        w = np.asarray(resp.displacement)
        w = w[:, point] if w.ndim == 2 else w
        keep = (c.t_ref >= resp.time[0] - 1e-12) & (c.t_ref <= resp.time[-1] + 1e-12)
        if window is not None:
            keep &= _window_mask(c.speed * c.t_ref - c.bridge_start, window, bridge.length)
        if not keep.any():
            raise ValueError("the reference times do not overlap the crossing (or the window)")
        r = (np.interp(c.t_ref[keep], resp.time, w) - c.w_ref[keep]) / c.scale_ref
        return (r, float(np.sqrt(np.mean(c.w_ref[keep] ** 2))) / c.scale_ref) if size else r

    def residuals(u, ks=None):
        # each reference weighs the same: its residuals scaled to a unit total weight
        ks = train if ks is None else ks
        return np.concatenate([r / np.sqrt(r.size) for r in
                               (case_residuals(u, k) for k in ks)]) / np.sqrt(len(ks))

    def misfit(u, ks=None):
        return float(np.sqrt(np.sum(residuals(u, ks) ** 2)))

    axes = [np.linspace(1.0, 2.0, n_scan)] * len(names)
    grid = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    with _LiftOffLog() as log:
        costs = np.array([misfit(u) for u in grid])
        scan = pd.DataFrame([factors_of(u) for u in grid], columns=list(names))
        scan["misfit"] = costs
        u0 = grid[int(np.argmin(costs))]
        sol = scipy.optimize.least_squares(residuals, u0, bounds=(1.0, 2.0), method="trf",
                                           xtol=xtol, ftol=1e-12, gtol=1e-12)
        u = sol.x if misfit(sol.x) <= costs.min() else u0
        fitted = factors_of(u)
        # sensitivity: a 1 % step of each log-factor, towards the inside of its range; per
        # reference the RMS change relative to the RMS of the matched quantity, then the RMS
        # over the training references
        sensitivity, on_bound = {}, {}
        step = np.log(1.01) / log_span
        for j, name in enumerate(names):
            on_bound[name] = ("lower" if u[j] - 1.0 < 1e-3 else
                              "upper" if 2.0 - u[j] < 1e-3 else None)
            du = np.zeros(len(names))
            du[j] = step[j] if u[j] + step[j] <= 2.0 else -step[j]
            rel = []
            for k in train:
                r0, size = case_residuals(u, k, size=True)
                change = case_residuals(u + du, k) - r0
                rel.append(np.sqrt(np.mean(change**2)) / size)
            sensitivity[name] = float(np.sqrt(np.mean(np.square(rel))) / np.log(1.01))
        rows = []
        for k, c in enumerate(all_cases):
            resp = run(u, k)
            row = {"set": "train" if k in train else "test",
                   "kind": "daf" if c.target_daf is not None else "history",
                   "misfit": misfit(u, [k])}
            if c.target_daf is not None:
                row.update(target=c.target_daf,
                           daf=resp.daf(c.static, window, point, sense=sense))
            rows.append(row)
    log.warn("crossings of the search")
    messages = []
    for j, name in enumerate(names):
        if on_bound[name]:
            edge = lo[j] if on_bound[name] == "lower" else hi[j]
            messages.append(
                f"{name} = {fitted[name]:.4g} sits on its {on_bound[name]} bound {edge:g}: the "
                f"best fit may lie outside ({lo[j]:g}, {hi[j]:g}), or the model cannot match "
                f"the references (misfit {misfit(u):.3g}); widen the bounds or check the model")
        if sensitivity[name] < min_sensitivity:
            messages.append(
                f"{name} is poorly identified: a 1 % change of it moves the fitted quantity "
                f"by {sensitivity[name]:.3g} % (sensitivity {sensitivity[name]:.3g} < "
                f"min_sensitivity {min_sensitivity:g}), so a 1 % error in the references is a "
                f"{1 / max(sensitivity[name], 1e-300):.3g} % error in the factor; fit more "
                "references (profiles, vehicles, speeds) or a time history"
                + (", or fixed_static=True" if all_cases[train[0]].target_daf is not None
                   and isinstance(static, str) and not fixed_static else ""))
    for k, c in enumerate(all_cases):
        if c.target_daf is not None:
            continue
        t = run(u, k).time
        outside = int(np.sum((c.t_ref < t[0] - 1e-12) | (c.t_ref > t[-1] + 1e-12)))
        if outside:  # compared only over the crossing: the rest was left out, silently
            messages.append(
                f"reference {k}: {outside} of {c.t_ref.size} samples "
                f"({100 * outside / c.t_ref.size:.3g} %) lie outside the simulated crossing "
                f"(t = {t[0]:.4g} to {t[-1]:.4g} s) and were not compared; run the crossing "
                "further with until= (a station in m, or 'profile_end'), or trim the reference")
    for text in messages:
        warnings.warn(text, CalibrationWarning, stacklevel=2)
    order = train + held
    return CalibrationResult(
        factors={k: float(v) for k, v in fitted.items()}, bridge=build(u), misfit=misfit(u),
        response=run(u, train[0]), scan=scan, success=bool(sol.success),
        n_evaluations=count[0], cases=pd.DataFrame([rows[k] for k in order], index=order),
        test_misfit=misfit(u, held) if held else None, sensitivity=sensitivity,
        on_bound=on_bound, responses=[run(u, k) for k in order], warnings=messages,
        references=[None if all_cases[k].target_daf is not None
                    else (all_cases[k].t_ref, all_cases[k].w_ref) for k in order])
