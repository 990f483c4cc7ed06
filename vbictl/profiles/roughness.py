"""Roughness indices from the golden-car quarter car: IRI (ASTM E1926), MRI and HRI.

The International Roughness Index (Sayers, Gillespie and Paterson 1986, World
Bank Technical Paper 46; Sayers 1995, TRR 1501; ASTM E1926) is the mean
absolute suspension travel per unit distance of the golden car
(:data:`vbictl.vehicles.GOLDEN_CAR`) driven at 80 km/h over the profile:

1. the profile is smoothed by a 250 mm moving average (a base of
   ``k = max(1, round(0.25/dx))`` samples): the slope input of interval ``i``
   is ``(z[i+k] - z[i]) / (k dx)``, the mean slope of the ``k`` intervals
   ahead;
2. the car's states, measured as slopes (``x1 = zs'/V``, ``x2 = zs''/V``,
   ``x3 = zu'/V``, ``x4 = zu''/V``), obey the golden car's own equations with
   the profile slope as input; with the slope constant over each interval
   (zero-order hold, the exact counterpart of linear elevation between samples)
   the discrete recursion ``x[i+1] = ST x[i] + PR u[i]`` with
   ``ST = expm(A dx/V)`` and ``PR = integral_0^{dx/V} expm(A s) ds B`` is exact;
3. IRI is the mean of ``|x3 - x1|`` over the steps counted (m/m; x1000 for
   m/km, /``vbictl.units.in_per_mi`` for in/mi).

The recursion runs on the decoupled modes of ``ST``: with numba installed, as
a compiled kernel that filters stretches of a track side by side in SIMD
lanes (:mod:`vbictl.profiles._iri_numba`); otherwise as linear filters
(:func:`scipy.signal.lfilter`, one complex first-order filter per pair of
modes, with the initial state mapped to its initial condition), so no Python
loop runs over the samples either way.

The import circle with :mod:`vbictl.profiles._iri_numba` is deliberate: numba is
optional, so this module imports the kernels only inside the call that chose them, and
the kernels take the golden car's modes from here rather than keep a second copy.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from itertools import pairwise

import numpy as np

from .. import _validation as check
from .. import units
from .._backend import resolve_backend
from ..vehicles import GOLDEN_CAR, GoldenCar
from .profile import Profile, _row_block

__all__ = [
    "IRI_INIT_OPTIONS",
    "IRIResult",
    "continuous_iri",
    "hri",
    "iri",
    "iri_gradient",
    "iri_state_transition",
    "mri",
]

#: Moving-average base of the IRI definition (m).
MOVING_AVERAGE_BASE = 0.25
#: Length over which the "e1926" and "getpi" initialisations take the slope (m).
INIT_LENGTH = 11.0

#: The named initialisations of the car's states (the doc of :func:`iri` explains them).
IRI_INIT_OPTIONS = ("e1926", "getpi", "0.5s")

_UNITS = {"m/km": 1.0 / units.m_per_km, "in/mi": 1.0 / units.in_per_mi}


def iri_state_transition(dx: float, speed: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The golden car's exact discrete recursion for a sample spacing ``dx`` (m).

    Parameters
    ----------
    dx : float
        Spacing of the slope input (m), > 0.
    speed : float, optional
        Simulation speed (m/s); default the IRI's 80 km/h.

    Returns
    -------
    ST : ndarray, shape (4, 4)
        ``expm(A dx/V)``.
    PR : ndarray, shape (4,)
        ``integral_0^{dx/V} expm(A s) ds B``: the response to a slope held
        constant over the step (zero-order hold).

    Examples
    --------
    World Bank Technical Paper 46 tabulates ``ST[0, 0] = 0.9966071`` and
    ``PR[3] = 35.79262`` for dx = 0.25 m:

    >>> ST, PR = iri_state_transition(0.25)
    >>> round(float(ST[0, 0]), 7), round(float(PR[3]), 5)
    (0.9966071, 35.79262)
    """
    dx = check.positive("dx", dx)
    speed = GOLDEN_CAR["speed"] if speed is None else check.positive("speed", speed)
    st, pr = _discretise(dx, speed)
    return st.copy(), pr.copy()


@lru_cache(maxsize=64)
def _discretise(dx: float, speed: float) -> tuple[np.ndarray, np.ndarray]:
    from scipy.linalg import expm

    lm = GoldenCar().linear_model()
    # The slope-state model has the elevation model's matrices: differentiate the
    # linear time-invariant equations once with respect to distance. That needs
    # the contact input to enter through the position only (no tyre damping).
    assert not np.any(lm.Bzd), "the golden car has no tyre damping"
    a, b = lm.A, lm.Bz[:, 0]
    # Van Loan: expm([[A, B], [0, 0]] t) holds expm(A t) and the held-input integral.
    m = np.zeros((5, 5))
    m[:4, :4], m[:4, 4] = a, b
    e = expm(m * (dx / speed))
    return e[:4, :4], e[:4, 4]


# -- the filter ------------------------------------------------------------------------
@dataclass(frozen=True)
class _Modes:
    """The recursion ``x[i+1] = ST x[i] + PR u[i]`` in modal coordinates ``q = V^-1 x``.

    Each mode is ``q[i+1] = lam q[i] + beta u[i]``; the output ``x3 - x1`` is
    ``sum_m c_m q_m``. For the compiled kernel, ``coef`` and ``to_w`` hold the
    two complex modes as ``w = 2 c q`` (so the output is ``Re w1 + Re w2``):
    ``coef = [Re lam, Im lam, Re g, Im g]`` per mode with ``g = 2 c beta``, and
    ``to_w`` maps ``x`` to ``[Re w1, Im w1, Re w2, Im w2]`` (both None if the
    modes were not two complex pairs; the numpy filter then runs).
    """

    lam: np.ndarray
    inv: np.ndarray
    beta: np.ndarray
    c: np.ndarray
    coef: np.ndarray | None
    to_w: np.ndarray | None


@lru_cache(maxsize=64)
def _modes(dx: float) -> _Modes:
    # From the continuous model, not from eig(ST): ST is near the identity at
    # small dx, where its eigenvalues lose digits that the slowly decaying
    # recursion then amplifies; exp(p h) and the held-input integral
    # (exp(p h) - 1)/p of the continuous poles p keep full precision.
    lm = GoldenCar().linear_model()
    h = dx / GOLDEN_CAR["speed"]
    p, vec = np.linalg.eig(lm.A)
    inv = np.linalg.inv(vec)
    lam = np.exp(p * h)
    beta = (inv @ lm.Bz[:, 0]) * np.expm1(p * h) / p
    c = vec[2] - vec[0]  # the output x3 - x1 in modal coordinates
    upper = [m for m in range(lam.size) if lam[m].imag > 1e-12 * np.abs(lam).max()]
    coef = to_w = None
    if len(upper) == 2:  # two complex pairs: the golden car at any spacing
        coef = np.array([v for m in upper for v in (lam[m].real, lam[m].imag,
                                                     (2 * c[m] * beta[m]).real,
                                                     (2 * c[m] * beta[m]).imag)])
        rows = [2 * c[m] * inv[m] for m in upper]
        to_w = np.array([part for r in rows for part in (r.real, r.imag)])
    return _Modes(lam, inv, beta, c, coef, to_w)


def _suspension_slopes(u: np.ndarray, x0: np.ndarray, modes: _Modes):
    """``|x3 - x1|`` after each step of ``x[i+1] = ST x[i] + PR u[i]``, for rows of ``u``
    (:func:`_signed_suspension_slopes`, rectified)."""
    y = _signed_suspension_slopes(u, x0, modes)
    return np.abs(y, out=y)


def _signed_suspension_slopes(u: np.ndarray, x0: np.ndarray, modes: _Modes):
    """``x3 - x1`` after each step of ``x[i+1] = ST x[i] + PR u[i]``, for rows of ``u``.

    ``u`` has shape (tracks, steps), ``x0`` (tracks, 4). Each mode of
    :class:`_Modes` is the first-order filter ``q[i+1] = lam q[i] + beta u[i]``,
    run by :func:`scipy.signal.lfilter` with the initial condition ``lam q0``;
    a complex pair contributes ``2 Re(c q)`` (one complex filter, not the
    equivalent real second-order one, whose direct form loses about three
    digits when the poles crowd ``z = 1`` at fine spacings).
    """
    from scipy.signal import lfilter

    lam, beta, c = modes.lam, modes.beta, modes.c
    q0 = x0 @ modes.inv.T
    y = np.zeros(u.shape)
    scale = np.abs(lam).max()
    for m in range(lam.size):  # a loop over the four modes, not over samples
        lm = lam[m]
        if lm.imag < -1e-12 * scale:
            continue  # the conjugate of a mode already filtered
        real = abs(lm.imag) <= 1e-12 * scale
        weight = 1.0 if real else 2.0
        g = weight * c[m] * beta[m]
        w0 = weight * c[m] * q0[:, m]
        if real:
            g, lm, w0 = g.real, lm.real, w0.real
        out, _ = lfilter([g], [1.0, -lm], u, axis=-1, zi=(lm * w0)[:, None])
        y += out.real
    return y


def iri_gradient(profile: Profile) -> tuple[float, np.ndarray]:
    """The IRI of a whole profile and its gradient with respect to the elevations.

    The IRI (ASTM E1926, as :func:`iri` with its defaults: initialisation
    ``"e1926"``, the 250 mm moving average, every interval counted) is the mean
    of ``|x3 - x1|`` of a linear filter of the elevations, so it is convex in
    them; where no step's ``x3 - x1`` is zero it is differentiable and
    ``iri(z + e) >= iri(z) + gradient @ e`` for every change ``e`` -- the cut that
    keeps a least-material grind from raising the IRI
    (:func:`vbictl.profiles.grinding.grind`). The gradient is the adjoint
    (backward) filter of the steps' signs, as cheap as one IRI.

    Parameters
    ----------
    profile : Profile

    Returns
    -------
    (float, numpy.ndarray)
        The IRI (m/m, i.e. m/km / 1000) and its gradient (1/m per metre of
        elevation at each sample).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.arange(0.0, 100.0, 0.05)
    >>> p = Profile(0.002 * np.sin(2 * np.pi * x / 10), dx=0.05)
    >>> value, grad = iri_gradient(p)
    >>> bool(abs(value * 1e3 - iri(p).value) < 1e-9)
    True
    >>> e = np.zeros(x.size); e[700] = 1e-6
    >>> change = iri(Profile(p.elevation + e, dx=0.05)).value / 1e3 - value
    >>> bool(abs(change - grad[700] * 1e-6) < 1e-6 * abs(change))
    True
    """
    from scipy.signal import lfilter

    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a Profile, got {type(profile).__name__}")
    z, dx = profile.elevation, profile.dx
    base = max(1, round(MOVING_AVERAGE_BASE / dx))
    steps = z.size - base
    if steps < 1:
        raise ValueError(f"the profile ({profile.length:g} m) is shorter than the "
                         f"moving-average base ({base * dx:g} m)")
    x0 = _init_state([z], dx, "e1926")
    modes = _modes(dx)
    u = (z[base:] - z[:-base]) / (base * dx)
    y = _signed_suspension_slopes(u[None], x0, modes)[0]
    value = float(np.mean(np.abs(y)))
    sign = np.sign(y) / steps
    # d(mean |y|)/du_j = sum_m Re(g_m sum_{i >= j} sign_i lam_m^(i-j)): each mode's filter run
    # backwards over the signs; the start state enters as lam^(i+1) w0
    du = np.zeros(steps)
    ds = 0.0
    scale = np.abs(modes.lam).max()
    for m in range(modes.lam.size):
        lm = modes.lam[m]
        if lm.imag < -1e-12 * scale:
            continue
        weight = 1.0 if abs(lm.imag) <= 1e-12 * scale else 2.0
        back = lfilter([1.0], [1.0, -lm], sign[::-1].astype(complex))[::-1]
        du += (weight * modes.c[m] * modes.beta[m] * back).real
        # w0 = weight c_m q0_m, q0 = inv x0, x0 = [s, 0, s, 0]
        ds += (weight * modes.c[m] * (modes.inv[m, 0] + modes.inv[m, 2]) * lm * back[0]).real
    grad = np.zeros(z.size)
    np.add.at(grad, np.arange(base, z.size), du / (base * dx))
    np.add.at(grad, np.arange(steps), -du / (base * dx))
    k = round(INIT_LENGTH / dx)
    grad[k] += ds / INIT_LENGTH
    grad[0] -= ds / INIT_LENGTH
    return value, grad


@dataclass
class _Run:
    """One simulation of the car over the tracks ``z``, evaluated on demand.

    :meth:`sums` gives the sums of ``|x3 - x1|`` over ranges of steps (all an
    index needs) and :meth:`slopes` every step's value; the numba backend
    computes the sums without storing the steps.
    """

    z: list  # one elevation array per track
    x0: np.ndarray
    dx: float
    base: int
    backend: str

    @property
    def steps(self) -> int:
        return self.z[0].size - self.base

    def _compiled(self):
        """The numba kernel module, or None for the numpy filter."""
        if self.backend != "numba" or _modes(self.dx).coef is None:
            return None
        from . import _iri_numba

        return _iri_numba

    def slopes(self) -> np.ndarray:
        """``|x3 - x1|`` after each step, shape (tracks, steps)."""
        kernel = self._compiled()
        if kernel is not None:
            return np.vstack([kernel.slopes(zt, xt, self.base, self.dx)
                              for zt, xt in zip(self.z, self.x0, strict=True)])
        z = np.vstack(self.z)
        u = (z[:, self.base:] - z[:, :-self.base]) / (self.base * self.dx)
        return _suspension_slopes(u, self.x0, _modes(self.dx))

    def sums(self, cuts, peeks=()) -> np.ndarray:
        """Sums over the steps ``[cuts[p], cuts[p + 1])``, shape (tracks, len(cuts) - 1),
        then over ``[cuts[0], peeks[k])`` for each of ``peeks`` (in the first piece): the
        sums of an index and of its first stretches from one run."""
        kernel = self._compiled()
        if kernel is not None:
            return kernel.sums_many(self.z, self.x0, self.base, self.dx, cuts, peeks)
        cuts = np.asarray(cuts, dtype=np.int64)
        slopes = self.slopes()
        return np.concatenate([np.add.reduceat(slopes[:, :cuts[-1]], cuts[:-1], axis=1)]
                              + [slopes[:, cuts[0]:p].sum(axis=1, keepdims=True)
                                 for p in peeks], axis=1)


def _init_state(z, dx: float, init: str) -> np.ndarray:
    """Initial states ``[s, 0, s, 0]`` (tracks, 4) from the tracks' elevations ``z``."""
    n = z[0].size
    if init == "e1926":
        # ASTM E1926: x1 = x3 = (Y_a - Y_1) / 11, a = 11/dx + 1 (1-based index)
        k, length = round(INIT_LENGTH / dx), INIT_LENGTH
    elif init == "getpi":
        # Sayers' program: the same 11 m, divided by the distance actually
        # spanned by the two samples, at least one interval
        k = max(1, round(INIT_LENGTH / dx))
        length = k * dx
    else:  # "0.5s": the slope over 0.5 s of travel at 80 km/h (11.1 m)
        k = max(1, round(0.5 * GOLDEN_CAR["speed"] / dx))
        length = k * dx
    if k < 1:  # only e1926 rounds 11 m to no interval at all
        raise ValueError(f"init={init!r} takes the slope between the samples nearest 0 and "
                         f"{length:g} m, which needs dx <= {2 * length:g} m; got dx = {dx:g} m "
                         f"(the IRI wants samples at most 0.3 m apart: ASTM E1926)")
    if k > n - 1:
        need = max(length, dx)
        raise ValueError(f"init={init!r} needs {need:g} m of profile after the start, "
                         f"the profile has {(n - 1) * dx:g} m")
    s = ((z[:, k] - z[:, 0]) / length if isinstance(z, np.ndarray)  # rows of one block
         else np.array([(zt[k] - zt[0]) / length for zt in z]))
    zeros = np.zeros_like(s)
    return np.column_stack([s, zeros, s, zeros])


@dataclass
class IRIResult:
    """An IRI (or MRI/HRI) report.

    Attributes
    ----------
    value : float
        The index over the counted range, in :attr:`unit`.
    segments : pandas.DataFrame
        One row per segment: ``start``, ``end`` (stations of the first and
        last counted interval, m), ``iri`` (in :attr:`unit`), ``length`` (m,
        counted) and ``partial`` (True for a last segment the profile ends
        inside). Without ``segment_length`` a single row covers the range.
        MRI reports add ``left`` and ``right``.
    unit : str
        ``"m/km"`` or ``"in/mi"``.
    start : float
        Station where the simulation was initialised (m).
    end : float
        Station where the counted range ends (m).
    counted_from : float
        Station where the counted range begins (m): ``start``, or ``over[0]``.
    init : str
        The initialisation used.
    base : int
        Samples in the moving average (1: none).
    name : str or None
        The profile's name (``"MRI"`` for an MRI report).
    tracks : dict
        For MRI: the IRI of each track.
    segment_rows : list of dict
        The segments' rows, and ``segment_columns`` their columns: the data of
        :attr:`segments`, which is built from them when first read.
    segment_columns : tuple of str
        See ``segment_rows``.
    segment_length : float or None
        The nominal segment length (m) asked for; None: one row for the range.

    Examples
    --------
    >>> import numpy as np
    >>> r = iri(Profile(0.001 * np.sin(np.arange(6000) / 40.0), dx=0.05), segment_length=100.0)
    >>> r.unit, len(r.segments), bool(r.segments["partial"].iloc[-1])
    ('m/km', 3, True)
    >>> float(r) == r.value
    True
    """

    value: float
    unit: str
    start: float
    end: float
    init: str
    base: int
    name: str | None = None
    tracks: dict = field(default_factory=dict)
    counted_from: float | None = None
    # a DataFrame costs more than filtering a 10-mile profile: built when first read
    segment_rows: list = field(default_factory=list, repr=False)
    segment_columns: tuple = field(default=(), repr=False)
    segment_length: float | None = None

    @cached_property
    def segments(self):
        """The segments as a :class:`pandas.DataFrame` (see the class's attributes)."""
        import pandas as pd

        return pd.DataFrame(self.segment_rows, columns=list(self.segment_columns))

    def describe_segments(self, unit: float = 1.0, unit_name: str = "m") -> str:
        """The segments in words: ``"2 segments of 528 ft and 1 partial segment of 73.1 ft"``.

        A partial segment (the profile ends inside it) is given by its counted length:
        the moving average's look-ahead leaves the last ``(k - 1) dx`` uncounted, so a
        300 ft profile sampled at 1 in, in 0.1 mi segments, reads "1 partial segment of
        299.2 ft (shorter than the 528 ft segment length)".

        Parameters
        ----------
        unit : float
            SI value of the unit lengths are written in, e.g. ``vbictl.units.ft``.
        unit_name : str
            Its name, e.g. ``"ft"``.

        Returns
        -------
        str

        Examples
        --------
        >>> import numpy as np
        >>> r = iri(Profile(np.zeros(5001), dx=0.05), segment_length=100.0)
        >>> r.describe_segments()
        '2 segments of 100 m and 1 partial segment of 49.8 m'
        >>> iri(Profile(np.zeros(401), dx=0.05), segment_length=100.0).describe_segments()
        '1 partial segment of 19.8 m (shorter than the 100 m segment length)'
        """
        rows = self.segment_rows
        if self.segment_length is None:
            return f"1 segment of {sum(r['length'] for r in rows) / unit:.4g} {unit_name} " \
                   "(the counted range)"
        nominal = f"{self.segment_length / unit:.4g} {unit_name}"
        full = sum(not r["partial"] for r in rows)
        parts = [f"{full} segment{'s' if full != 1 else ''} of {nominal}"] if full else []
        for r in rows:
            if r["partial"]:
                parts.append(f"1 partial segment of {r['length'] / unit:.4g} {unit_name}")
        text = " and ".join(parts)
        return text if full else f"{text} (shorter than the {nominal} segment length)"

    def __float__(self) -> float:
        return float(self.value)

    def plot(self, **kwargs):
        """The IRI per segment along the road (see :func:`vbictl.plotting.iri_plot`)."""
        from ..plotting import iri_plot

        return iri_plot(self, **kwargs)


def _check_tracks(profiles) -> tuple[list | np.ndarray, float, float]:
    """The tracks' elevations (a list of arrays, or the rows of their block where they are
    consecutive rows of one, :func:`~vbictl.profiles.profile._row_block`: no copy), spacing
    and start."""
    first = profiles[0]
    for k, p in enumerate(profiles):
        if not isinstance(p, Profile):
            raise TypeError(f"profile {k} must be a Profile, got {type(p).__name__}")
        if (len(p) != len(first) or abs(p.dx - first.dx) > 1e-9 * first.dx
                or abs(p.start - first.start) > 1e-9 * first.dx):
            raise ValueError(f"tracks must share stations: profile {k} has {len(p)} samples, "
                             f"dx={p.dx:g} m, start={p.start:g} m; profile 0 {len(first)}, "
                             f"dx={first.dx:g} m, start={first.start:g} m")
    found = _row_block(profiles)
    if found is not None:
        block, a = found
        return block[a:a + len(profiles)], first.dx, first.start
    return [p.elevation for p in profiles], first.dx, first.start


def _unit_factor(unit: str) -> float:
    check.choice("unit", unit, tuple(_UNITS))
    return _UNITS[unit]


def _simulate(profiles, *, start, init, moving_average, backend):
    """Common part of every index: the car's run over the tracks and the steps' stations."""
    backend = resolve_backend(backend)
    z, dx, p0 = _check_tracks(profiles)
    check.choice("init", init, IRI_INIT_OPTIONS)
    if not isinstance(moving_average, (bool, np.bool_)):
        raise TypeError(f"moving_average must be True or False, got {moving_average!r}")
    n = z[0].size
    tol = 1e-9 * dx
    if start is None:
        i0 = 0
    else:
        start = check.real("start", start)
        last = p0 + (n - 2) * dx
        if not p0 - tol <= start <= last + tol:
            raise ValueError(f"start must be in [{p0:g}, {last:g}] m (the profile's stations), "
                             f"got {start:g}")
        i0 = int(np.ceil((start - p0) / dx - 1e-9))  # the first sample at or after start
    z = z[:, i0:] if isinstance(z, np.ndarray) else [zt[i0:] for zt in z]
    base = max(1, round(MOVING_AVERAGE_BASE / dx)) if moving_average else 1
    steps = z[0].size - base
    if steps < 1:
        raise ValueError(f"the profile after the start ({(z[0].size - 1) * dx:g} m) is shorter "
                         f"than the moving-average base ({base * dx:g} m)")
    run = _Run(z, _init_state(z, dx, init), dx, base, backend)
    # step i covers the interval [x0 + i dx, x0 + (i + 1) dx], x0 the first station
    return run, _Steps(p0 + i0 * dx, dx, steps), base, p0 + (n - 1) * dx


@dataclass(frozen=True)
class _Steps:
    """Stations of the simulation steps: step ``i`` covers ``[x0 + i dx, x0 + (i + 1) dx]``."""

    x0: float
    dx: float
    n: int

    def at(self, i):
        return self.x0 + np.asarray(i) * self.dx

    @property
    def end(self) -> float:
        return self.x0 + self.n * self.dx


def _count_range(steps: _Steps, over, profile_end) -> tuple[int, int, float, float]:
    """Steps counted ``[lo, hi)`` and the station range ``(origin, stop)`` they report."""
    if over is None:
        return 0, steps.n, steps.x0, steps.end
    if not isinstance(over, (tuple, list, np.ndarray)) or len(over) != 2:
        raise TypeError(f"over must be a pair of stations (x0, x1) in m, got {over!r}")
    try:
        # None at either end means "from the start" / "to the end of the profile"
        a = steps.x0 if over[0] is None else check.real("over[0]", over[0])
        b = profile_end if over[1] is None else check.real("over[1]", over[1])
    except (TypeError, IndexError, KeyError):
        raise TypeError(f"over must be a pair of stations (x0, x1) in m, got {over!r}") from None
    dx, tol = steps.dx, 1e-9 * steps.dx
    if not (steps.x0 - tol <= a < b <= profile_end + tol):
        raise ValueError(f"over=(x0, x1) needs start ({steps.x0:g} m) <= x0 < x1 <= profile end "
                         f"({profile_end:g} m), got ({a:g}, {b:g})")
    # intervals entirely inside [a, b]: x_i >= a and x_i + dx <= b
    lo = max(0, int(np.ceil((a - steps.x0 - tol) / dx)))
    hi = min(steps.n, int(np.floor((b - steps.x0 + tol) / dx)))
    if hi <= lo:
        raise ValueError(f"over=({a:g}, {b:g}) m contains no complete counted interval "
                         f"(counted intervals run from {steps.x0:g} to {steps.end:g} m)")
    return lo, hi, a, min(b, steps.end)


def _segments(run: _Run, steps: _Steps, lo, hi, origin, limit, segment_length):
    """Per-segment means of the run's steps ``[lo, hi)``; returns rows of dicts.

    A step belongs to the segment holding its midpoint; the state is never reset. A
    segment is partial when the data (the profile, or ``over``) end at ``limit``
    before its nominal end -- not merely because the moving average's look-ahead
    leaves the last ``(k - 1) dx`` uncounted.
    """
    dx = steps.dx
    if segment_length is None:
        cuts = [lo, hi]
        seg_len = None
    else:
        seg_len = check.positive("segment_length", segment_length)
        if seg_len < dx * (1 - 1e-9):  # a segment shorter than one interval counts nothing
            raise check.ParameterError(
                f"{{segment_length}} must be at least the profile's spacing, {dx:g} m "
                f"(a segment shorter than one interval holds no IRI); got {seg_len:g} m",
                segment_length="segment_length")
        n_seg = int(np.ceil((steps.at(hi - 1) + 0.5 * dx - origin) / seg_len + 1e-9))
        edges = origin + seg_len * np.arange(1, n_seg)
        # first step whose midpoint x_i + dx/2 reaches each edge
        inner = np.ceil((edges - 0.5 * dx - steps.x0) / dx - 1e-9).astype(int)
        cuts = [lo] + [int(c) for c in np.clip(inner, lo, hi)] + [hi]
    pieces = [(k, a, b) for k, (a, b) in enumerate(pairwise(cuts)) if b > a]
    sums = run.sums([a for _, a, _ in pieces] + [hi])
    rows = []
    for (k, a, b), total in zip(pieces, sums.T, strict=True):
        nominal_end = np.inf if seg_len is None else origin + (k + 1) * seg_len
        rows.append({"start": float(steps.at(a)), "end": float(steps.at(b)),
                     "values": total / (b - a), "sum": total, "length": float((b - a) * dx),
                     "partial": bool(seg_len is not None and nominal_end > limit + 0.5 * dx)})
    return rows


def iri(profile: Profile, *, segment_length: float | None = None, start: float | None = None,
        over: tuple[float, float] | None = None, init: str = "e1926", moving_average: bool = True,
        unit: str = "m/km", backend: str = "auto") -> IRIResult:
    """International Roughness Index of a profile (ASTM E1926).

    Parameters
    ----------
    profile : Profile
        One wheel track, elevations in m.
    segment_length : float, optional
        Report fixed-length segments (m), e.g. ``0.1 * vbictl.units.mile``.
        The car's state is carried from one segment into the next (as in
        ProVAL); each counted interval belongs to the segment holding its
        midpoint; a last segment the profile ends inside is reported with
        ``partial=True``.
    start : float, optional
        Station (m) where the simulation is initialised and the first segment
        begins: the first sample at or after it. Default the profile's start.
    over : (float, float), optional
        Count only the intervals within ``[x0, x1]`` (m), the simulation still
        starting at ``start`` -- e.g. ``(100 * ft, None)`` to skip a lead-in
        (``None``: the profile's end, or at ``x0`` the simulation start).
        Segments then begin at ``x0``.
    init : {"e1926", "getpi", "0.5s"}
        The car's initial state, ``x1 = x3 = s``, ``x2 = x4 = 0`` with ``s``:

        * ``"e1926"`` (default) -- ASTM E1926: ``(Y_a - Y_1)/11`` with the
          elevations ``Y_1`` at the start and ``Y_a`` at ``a = 11/dx + 1``
          (the sample nearest 11 m ahead), divided by the nominal 11 m;
        * ``"getpi"`` -- Sayers' program: the same two samples, divided by the
          distance they actually span (``round(11/dx) dx``, at least one
          sample), i.e. the exact average slope between them;
        * ``"0.5s"`` -- the average slope over 0.5 s of travel at 80 km/h
          (``round(11.11/dx)`` samples).

        The three differ only by the transient they leave over the first
        ~20 m; the slope is taken on the raw (unsmoothed) elevations.
    moving_average : bool
        Apply the 250 mm moving average (``max(1, round(0.25/dx))``
        samples); ``False`` for profiles already filtered.
    unit : {"m/km", "in/mi"}
        Unit of the results (1 m/km = 63.36 in/mi).
    backend : {"auto", "numpy", "numba"}
        ``"numba"``: the compiled filter (``pip install vbictl[fast]``), about
        50x faster on long profiles; ``"numpy"``: :func:`scipy.signal.lfilter`;
        ``"auto"``: numba when importable. They agree to rounding (1e-12).

    Returns
    -------
    IRIResult
        ``.value`` over the counted range (from ``start``, or ``over``, to
        the end), ``.segments``, ``.unit``.

    Notes
    -----
    The moving average looks ``k - 1`` intervals ahead, so the last
    ``(k - 1) dx`` of the profile are not counted; ``.end`` says where the
    counted range ends. Each counted interval has the same length, so the
    length-weighted mean of the segment values equals ``.value``.

    Examples
    --------
    A straight road, however steep, has no roughness; a sinusoid of 2 mm
    amplitude and 10 m wavelength has about 1.0 m/km:

    >>> import numpy as np
    >>> x = np.arange(0.0, 300.0, 0.05)
    >>> float(iri(Profile(0.03 * x, dx=0.05)).value) < 1e-9
    True
    >>> r = iri(Profile(0.002 * np.sin(2 * np.pi * x / 10), dx=0.05), over=(50, 250))
    >>> round(r.value, 2), r.unit
    (1.01, 'm/km')
    """
    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a Profile, got {type(profile).__name__}")
    factor = _unit_factor(unit)
    run, steps, base, end = _simulate([profile], start=start, init=init,
                                      moving_average=moving_average, backend=backend)
    lo, hi, origin, stop = _count_range(steps, over, end)
    limit = end if over is None or over[1] is None else min(float(over[1]), end)
    rows = _segments(run, steps, lo, hi, origin, limit, segment_length)
    total = sum(r.pop("sum")[0] for r in rows)
    for r in rows:
        r["iri"] = float(r.pop("values")[0] * factor)
    return IRIResult(value=float(total / (hi - lo) * factor), unit=unit,
                     start=float(steps.x0), end=float(stop), init=init, base=base,
                     name=profile.name, counted_from=float(origin), segment_rows=rows,
                     segment_columns=("start", "end", "iri", "length", "partial"),
                     segment_length=segment_length)


def _iri_values(profiles, *, start=None, over=None, unit: str = "m/km", to=None):
    """:func:`iri` ``.value`` (default options) of each of many tracks on one set of
    stations, in one call: each track is filtered as it is alone, so the values are
    those of :func:`iri`, without its per-call set-up and result.

    ``to``: stations; then also ``(tracks, len(to))``, the IRIs counted from the same
    start to each of them (:func:`iri` with ``over=(over[0], to[k])``, to rounding), from
    the same run: a study's road scaled over its whole length and its stretch crossed.
    """
    factor = _unit_factor(unit)
    run, steps, _, end = _simulate(profiles, start=start, init="e1926", moving_average=True,
                                   backend="auto")
    lo, hi, _, _ = _count_range(steps, over, end)
    if to is None:
        return run.sums([lo, hi])[:, 0] / (hi - lo) * factor
    first = None if over is None else over[0]
    ends = [_count_range(steps, (first, e), end)[1] for e in to]
    if any(h > hi for h in ends):
        raise ValueError(f"to={list(to)} must end within over={over!r}")
    sums = run.sums([lo, hi], ends)
    return sums[:, 0] / (hi - lo) * factor, sums[:, 1:] / (np.array(ends) - lo) * factor


def mri(left: Profile, right: Profile, *, segment_length: float | None = None,
        start: float | None = None, over: tuple[float, float] | None = None, init: str = "e1926",
        moving_average: bool = True, unit: str = "m/km", backend: str = "auto") -> IRIResult:
    """Mean Roughness Index: the mean of the two tracks' IRI (same options as :func:`iri`).

    Both tracks are filtered together and must share their stations.
    ``.tracks`` holds each track's IRI; the segments add ``left`` and
    ``right`` columns.

    Parameters
    ----------
    left, right : Profile
        The two wheel tracks, with the same stations.
    segment_length, start, over, init, moving_average, unit, backend
        As for :func:`iri`.

    Returns
    -------
    IRIResult
        ``.value`` the MRI; ``.tracks`` ``{"left": ..., "right": ...}``.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.arange(0.0, 200.0, 0.05)
    >>> a = Profile(0.002 * np.sin(2 * np.pi * x / 10), dx=0.05)
    >>> r = mri(a, a.scale(3.0), over=(50, 150))
    >>> bool(np.isclose(r.value, 2 * r.tracks["left"]))
    True
    """
    factor = _unit_factor(unit)
    run, steps, base, end = _simulate([left, right], start=start, init=init,
                                      moving_average=moving_average, backend=backend)
    lo, hi, origin, stop = _count_range(steps, over, end)
    limit = end if over is None or over[1] is None else min(float(over[1]), end)
    rows = _segments(run, steps, lo, hi, origin, limit, segment_length)
    total = sum(r.pop("sum") for r in rows)
    for r in rows:
        lv, rv = r.pop("values") * factor
        r.update(iri=float(0.5 * (lv + rv)), left=float(lv), right=float(rv))
    lv, rv = (float(v) for v in total / (hi - lo) * factor)
    return IRIResult(value=0.5 * (lv + rv), unit=unit, start=float(steps.x0),
                     end=float(stop), init=init, base=base, name="MRI",
                     tracks={"left": lv, "right": rv}, counted_from=float(origin),
                     segment_rows=rows, segment_columns=("start", "end", "iri", "left", "right",
                                                         "length", "partial"),
                     segment_length=segment_length)


def hri(left: Profile, right: Profile, **options) -> IRIResult:
    """Half-car Roughness Index: the IRI of the average of the two tracks.

    Parameters
    ----------
    left, right : Profile
        The two wheel tracks, with the same stations.
    **options
        ``segment_length``, ``start``, ``over``, ``init``, ``moving_average``,
        ``unit`` and ``backend``, as for :func:`iri`.

    Returns
    -------
    IRIResult
        The IRI of ``(left + right) / 2``.

    Examples
    --------
    Opposite tracks cancel (pure roll): the HRI is zero.

    >>> import numpy as np
    >>> a = Profile(0.002 * np.sin(np.arange(4000) / 30.0), dx=0.05)
    >>> float(hri(a, a.scale(-1.0)).value)
    0.0
    """
    _check_tracks([left, right])
    mean = Profile(0.5 * (left.elevation + right.elevation), left.dx, left.start, name="HRI",
                   metadata={"tracks": (left.name, right.name)})
    return iri(mean, **options)


def continuous_iri(profile: Profile, base_length: float, *, start: float | None = None,
                   init: str = "e1926", moving_average: bool = True, unit: str = "m/km",
                   backend: str = "auto"):
    """IRI over a window of ``base_length`` sliding along the profile (localized roughness).

    One simulation runs from ``start`` (state carried along, as for
    :func:`iri`); each window averages ``round(base_length/dx)`` consecutive
    intervals.

    Parameters
    ----------
    profile : Profile
        One track.
    base_length : float
        Window length (m), e.g. ``25 * vbictl.units.ft``.
    start, init, moving_average, unit, backend
        As for :func:`iri`.

    Returns
    -------
    pandas.DataFrame
        Columns ``station`` (window centre), ``start``, ``end`` (m) and ``iri``
        (in ``unit``, also in ``.attrs["unit"]``), one row per window position.

    Examples
    --------
    >>> import numpy as np
    >>> from vbictl.units import ft
    >>> x = np.arange(0.0, 100.0, 0.05)
    >>> df = continuous_iri(Profile(0.002 * np.sin(2 * np.pi * x / 10), dx=0.05), 25 * ft)
    >>> list(df.columns), len(df) == 2000 - 5 - 152 + 1
    (['station', 'start', 'end', 'iri'], True)
    """
    import pandas as pd

    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a Profile, got {type(profile).__name__}")
    factor = _unit_factor(unit)
    base_length = check.positive("base_length", base_length)
    run, steps, _, _ = _simulate([profile], start=start, init=init,
                                 moving_average=moving_average, backend=backend)
    dx = steps.dx
    m = round(base_length / dx)
    if m < 1 or m > steps.n:
        raise ValueError(f"base_length must be between {dx:g} m and the counted length "
                         f"{steps.n * dx:g} m, got {base_length:g}")
    cs = np.concatenate([[0.0], np.cumsum(run.slopes()[0])])
    values = (cs[m:] - cs[:-m]) / m * factor
    lo = steps.at(np.arange(steps.n - m + 1))
    df = pd.DataFrame({"station": lo + 0.5 * m * dx, "start": lo, "end": lo + m * dx,
                       "iri": values})
    df.attrs["unit"] = unit
    return df
