"""Straightedge deviations, pass/fail checks and grinding to a straightedge criterion.

Three straightedge definitions are in use (``L`` the straightedge length; the
deviation is positive where the profile lies **below** the straightedge -- a
dip -- and negative where it stands above the straightedge's line -- a bump):

``"rolling"``
    A rolling straightedge (ProVAL's simulation, e.g. ASTM E1274's 10 ft
    device): two end wheels ``L`` apart ride the profile and the deviation is
    read by a centre wheel at mid-chord:
    ``d(x) = (z(x - L/2) + z(x + L/2)) / 2 - z(x)``. Undefined (NaN) within
    ``L/2`` of either end of the profile, where the end wheels would leave it.
``"sliding"``
    A chord whose two ends rest on the profile is slid along it and every point
    under it is checked: ``d(x)`` is the largest deviation of the point ``x``
    below (or above) any chord that spans it. Every station lies under some
    chord, so ``d`` is defined everywhere.
``"resting"``
    A straightedge laid on the road rests on the high points: on the two points
    of the profile's upper hull within its length that straddle its midpoint
    (its centre of gravity). The gaps between those two supports are its
    deviations; the overhangs beyond them are measured by the placements that
    span them, and an edge balanced on a single high point at its midpoint has
    no gap. ``d(x)`` is the largest such gap at ``x`` over all placements
    (always >= 0). Defined everywhere. An edge is placed from a sample on; when
    ``L`` is not a whole number of samples its far end lies between two, on the
    profile there (as the sliding chord's end), and can be one of the points it
    rests on.

Stations between samples are interpolated linearly (the profile's first-order
hold). For a sinusoid of amplitude ``A`` and wavelength ``lambda`` every
definition gives a largest deviation ``A (1 - cos(pi L / lambda))``: the rolling
one for any ``lambda``, the sliding and resting ones for ``L <= lambda``.

Grinding to such a criterion, as a machine can cut it, is
:func:`vbictl.profiles.grinding.grind`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse

from .. import _validation as check
from .profile import Profile

__all__ = [
    "KINDS",
    "StraightedgeCheck",
    "check_straightedge",
    "straightedge_deviation",
]

#: The straightedge definitions (module docstring).
KINDS = ("rolling", "sliding", "resting")
_EPS = 1e-9


def _samples(profile: Profile, length) -> tuple[float, int, float]:
    """``L / dx`` as ``(r, m, f)`` with ``r = m + f``, ``0 <= f < 1``."""
    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a vbictl Profile, got {type(profile).__name__}")
    length = check.positive("length", length)
    r = length / profile.dx
    m = int(np.floor(r + _EPS))
    f = _fraction(r, m)
    if m < 2:
        raise ValueError(f"length must be at least 2 dx = {2 * profile.dx:g} m, got {length:g}")
    if m + (f > 0) > len(profile) - 1:
        raise ValueError(f"length {length:g} m is longer than the profile ({profile.length:g} m)")
    return r, m, f


def _fraction(r: float, m: int) -> float:
    """The fraction ``f`` of ``r = m + f`` samples; 0 when ``r`` is whole to rounding."""
    return r - m if r - m > _EPS else 0.0


def _linear_rows(rows, cols, vals, n_rows, n_cols):
    return sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(n_rows, n_cols))


def _rolling_operator(n: int, r: float):
    """Sparse ``D`` with ``D @ z`` = rolling deviation at the valid centre samples."""
    h = r / 2
    mh = int(np.floor(h + _EPS))
    fh = h - mh if h - mh > _EPS else 0.0
    reach = mh + (fh > 0)
    centre = np.arange(reach, n - reach)
    k = np.arange(centre.size)
    rows, cols, vals = [k], [centre], [-np.ones(centre.size)]
    for side in (-1, 1):
        rows += [k, k]
        cols += [centre + side * mh, centre + side * (mh + 1) if fh else centre]
        vals += [np.full(k.size, 0.5 * (1 - fh)), np.full(k.size, 0.5 * fh)]
    op = _linear_rows(rows, cols, vals, centre.size, n)
    return centre, op, _linear_rows(rows[1:], cols[1:], [np.ones(k.size)] * 4, k.size, n)


def _far_end(i, m: int, f: float, n: int):
    """The profile ``r = m + f`` samples past each sample ``i`` (a straightedge's far end).

    Returns the two samples and their weights of the first-order hold there,
    ``e_i = (1 - f) z[i + m] + f z[i + m + 1]``; with ``f = 0`` the second sample
    (weight 0) is kept inside the profile's ``n`` samples.
    """
    return (i + m, np.minimum(i + m + 1, n - 1)), (1 - f, f)


def _sliding_operator(n: int, r: float, m: int, f: float):
    """Sparse ``S`` with ``S @ z`` = gap of sample ``i + s`` under the chord from ``i``
    (rows ordered by offset ``s`` then chord start ``i``), and the point of each row."""
    starts = np.arange(n - m - (f > 0))
    offsets = np.arange(1, m + (f > 0))
    i = np.repeat(starts[None, :], offsets.size, axis=0).ravel()
    s = np.repeat(offsets, starts.size)
    t = s / r  # position along the chord
    k = np.arange(i.size)
    # chord(s) = z_i + (e_i - z_i) t with e_i the profile at the chord's far end
    (e1, e2), (w1, w2) = _far_end(i, m, f, n)
    rows = [k, k, k, k]
    cols = [i, e1, e2, i + s]
    vals = [1 - t, t * w1, t * w2, -np.ones(k.size)]
    op = _linear_rows(rows, cols, vals, k.size, n)
    return i + s, op, _linear_rows(rows[:3], cols[:3], [np.ones(k.size)] * 3, k.size, n)


def _scatter_extremes(points, values, n):
    high = np.full(n, -np.inf)
    low = np.full(n, np.inf)
    np.maximum.at(high, points, values)
    np.minimum.at(low, points, values)
    return high, low


def _signed(high, low):
    return np.where(high >= -low, high, low)


def _resting(z: np.ndarray, r: float, m: int, starts=None):
    """Largest gap under the resting straightedges, one placed from each sample on.

    The edge from sample ``i`` (its window) spans the samples ``i .. i + m`` and,
    when ``r = L / dx`` is not whole, reaches its far end :func:`_far_end` between
    ``i + m`` and ``i + m + 1``. For the windows starting at ``starts`` (default
    all), returns each window's largest gap and where it is, the two samples its
    edge rests on (for a far end, the sample beyond it: the one holding it up, the
    sample before it then lying under the edge), and -- for all windows only -- the
    per-sample largest gap (else ``None``).
    """
    n = z.size
    f = _fraction(r, m)
    c = r / 2  # midpoint, in samples from the window start
    # the points an edge can rest on, in samples from its start: its samples, then its
    # far end when that lies between two (column m + 1 of a window, see below)
    pos = np.append(np.arange(m + 1, dtype=float), [r] if f else [])
    left = np.arange(0, int(np.floor(c + _EPS)) + 1)
    right = np.arange(int(np.ceil(c - _EPS)), pos.size)
    p, q = pos[left][:, None], pos[right][None, :]
    same = q - p < _EPS
    span = np.where(same, 1.0, q - p)
    wl = np.where(same, 1.0, (q - c) / span)
    wr = np.where(same, 0.0, (c - p) / span)
    windows = np.lib.stride_tricks.sliding_window_view(z, m + 1 + (f > 0))
    every = starts is None
    starts = np.arange(windows.shape[0]) if every else np.asarray(starts, dtype=int)
    centre = round(c) if abs(c - round(c)) < _EPS else None
    out = np.zeros(n) if every else None
    worst = np.zeros(starts.size)
    worst_at = np.zeros(starts.size, dtype=int)
    support = np.zeros((starts.size, 2), dtype=int)
    chunk = max(1, 4_000_000 // (left.size * right.size))
    offsets = np.arange(m + 1, dtype=float)
    for a in range(0, starts.size, chunk):
        at = starts[a:a + chunk]
        w = windows[a:a + chunk] if every else windows[at]
        if f:
            # the far end on the profile's first-order hold replaces the window's last sample
            (e1, e2), (w1, w2) = _far_end(at, m, f, n)
            w = np.concatenate([w[:, :m + 1], (w1 * z[e1] + w2 * z[e2])[:, None]], axis=1)
        rows = np.arange(at.size)
        hull = w[:, left, None] * wl + w[:, None, right] * wr  # chord value at the midpoint
        best = hull.reshape(at.size, -1).argmax(axis=1)
        ip, iq = np.unravel_index(best, hull.shape[1:])
        pp, qq = pos[left[ip]], pos[right[iq]]
        zp, zq = w[rows, left[ip]], w[rows, right[iq]]
        slope = np.where(qq > pp, (zq - zp) / np.where(qq > pp, qq - pp, 1.0), 0.0)
        gaps = zp[:, None] + slope[:, None] * (offsets[None, :] - pp[:, None]) - w[:, :m + 1]
        # only the span between the two supports counts; overhangs are other placements' spans
        between = (offsets[None, :] >= pp[:, None]) & (offsets[None, :] <= qq[:, None])
        if centre is not None:
            # the edge balancing on the midpoint sample touches only there: no gap
            zc = w[:, centre]
            on_vertex = hull.reshape(at.size, -1).max(axis=1) <= zc + 1e-12 * (1 + abs(zc))
            between &= ~on_vertex[:, None]
        gaps = np.where(between, np.maximum(gaps, 0.0), 0.0)
        if every:
            for s in range(m + 1):
                seg = slice(a + s, a + s + at.size)
                np.maximum(out[seg], gaps[:, s], out=out[seg])
        worst[a:a + at.size] = gaps.max(axis=1)
        worst_at[a:a + at.size] = at + gaps.argmax(axis=1)
        support[a:a + at.size] = np.stack([at + left[ip], at + right[iq]], axis=1)
    return out, worst, worst_at, support


def straightedge_deviation(profile: Profile, length: float, kind: str = "rolling") -> np.ndarray:
    """Straightedge deviation (m) at each station of the profile.

    Parameters
    ----------
    profile : Profile
        Elevation in m.
    length : float
        Straightedge length (m), at least ``2 dx`` and at most the profile length.
    kind : {"rolling", "sliding", "resting"}
        The definition (module docstring). Positive: profile below the edge.

    Returns
    -------
    numpy.ndarray
        Aligned with ``profile.distance``; NaN for ``"rolling"`` within ``L/2``
        of the ends.

    Examples
    --------
    A sinusoid of amplitude 10 mm and wavelength 8 m under a 3 m straightedge:
    ``A (1 - cos(pi L / lambda))`` = 6.17 mm for each definition.

    >>> import numpy as np
    >>> x = np.arange(0, 40.0, 0.05)
    >>> p = Profile(0.01 * np.cos(2 * np.pi * x / 8.0), dx=0.05)
    >>> [round(float(np.nanmax(np.abs(straightedge_deviation(p, 3.0, k)))) * 1e3, 2)
    ...  for k in KINDS]
    [6.17, 6.17, 6.17]
    """
    check.choice("kind", kind, KINDS)
    r, m, f = _samples(profile, length)
    z, n = profile.elevation, len(profile)
    if kind == "rolling":
        centre, op, _ = _rolling_operator(n, r)
        out = np.full(n, np.nan)
        out[centre] = op @ z
        return out
    if kind == "sliding":
        points, op, _ = _sliding_operator(n, r, m, f)
        high, low = _scatter_extremes(points, op @ z, n)
        # the chord ends touch the profile (gap 0) at every station
        return _signed(np.maximum(high, 0.0), np.minimum(low, 0.0))
    return _resting(z, r, m)[0]


def _violations(distance, deviation, tolerance):
    import pandas as pd

    bad = np.abs(np.nan_to_num(deviation)) > tolerance
    edges = np.diff(np.concatenate([[0], bad.astype(int), [0]]))
    first, last = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    rows = []
    for a, b in zip(first, last, strict=True):
        seg = deviation[a:b + 1]
        k = a + int(np.argmax(np.abs(seg)))
        rows.append((distance[a], distance[b], distance[k], deviation[k]))
    return pd.DataFrame(rows, columns=["start", "end", "station", "max_deviation"])


@dataclass
class StraightedgeCheck:
    """Result of :func:`check_straightedge`.

    Attributes
    ----------
    passed : bool
        True when ``|deviation| <= tolerance`` at every station where it is defined.
    deviation : numpy.ndarray
        :func:`straightedge_deviation` (m), aligned with ``profile.distance``.
    violations : pandas.DataFrame
        One row per contiguous run of stations out of tolerance: ``start``,
        ``end`` (m, first and last station of the run), ``station`` and
        ``max_deviation`` (m, signed) of its worst point.
    profile, length, tolerance, kind
        The inputs.
    """

    passed: bool
    deviation: np.ndarray
    violations: object
    profile: Profile
    length: float
    tolerance: float
    kind: str

    @property
    def max_deviation(self) -> float:
        """Largest ``|deviation|`` (m)."""
        return float(np.nanmax(np.abs(self.deviation)))

    def summary(self) -> str:
        """A short text report."""
        verdict = "PASS" if self.passed else f"FAIL ({len(self.violations)} violation(s))"
        return (f"{self.kind} straightedge {self.length:g} m, tolerance {self.tolerance:g} m: "
                f"{verdict}; max |deviation| {self.max_deviation:.6g} m")

    def plot(self, **kwargs):
        """Deviation along the road with the tolerance band and violations."""
        from .. import plotting

        return plotting.straightedge_plot(self, **kwargs)


def check_straightedge(profile: Profile, length: float, tolerance: float,
                       kind: str = "rolling") -> StraightedgeCheck:
    """Pass/fail of a straightedge criterion and where it fails (e.g. 1/8 in over 10 ft).

    Parameters
    ----------
    profile : Profile
        Elevation in m.
    length : float
        Straightedge length (m).
    tolerance : float
        Largest allowed ``|deviation|`` (m), > 0.
    kind : {"rolling", "sliding", "resting"}
        Definition (module docstring).

    Returns
    -------
    StraightedgeCheck

    Examples
    --------
    >>> import numpy as np
    >>> from vbictl.units import ft, inch
    >>> z = np.zeros(400)
    >>> z[200] = 0.25 * inch                     # a 1/4 in bump
    >>> res = check_straightedge(Profile(z, dx=1 * inch), 10 * ft, inch / 8)
    >>> res.passed, len(res.violations)
    (False, 1)
    >>> round(float(res.violations.max_deviation[0] / inch), 3)
    -0.25
    """
    tolerance = check.positive("tolerance", tolerance)
    deviation = straightedge_deviation(profile, length, kind)
    table = _violations(profile.distance, deviation, tolerance)
    return StraightedgeCheck(passed=table.empty, deviation=deviation, violations=table,
                             profile=profile, length=float(length), tolerance=tolerance,
                             kind=kind)


def _operator(profile, kind, r, m, f):
    """``(D, own, supports)``: deviation rows, the point each row measures, its chord ends."""
    n = len(profile)
    if kind == "rolling":
        own, op, supports = _rolling_operator(n, r)
    else:
        own, op, supports = _sliding_operator(n, r, m, f)
    return op, own, supports
