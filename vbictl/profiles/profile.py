"""The :class:`Profile` type: a road elevation sampled at uniform spacing.

Every transformation returns a new :class:`Profile` (the original is never
modified) and keeps the name and metadata; resampling happens only when asked
for (:meth:`Profile.resample`, ``Profile.from_samples(..., resample=dx)``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import _validation as check

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["Profile"]

#: Stations may deviate from a uniform grid by this fraction of the spacing and
#: still count as uniform: files print stations rounded. The shared I-76 and
#: ISO 8608 validation CSVs print 5 significant digits (``1678.1`` for
#: 1678.13 in), up to 8 % of their 0.984 in spacing off the grid.
STATION_TOLERANCE = 0.1


def _relative_close(a: float, b: float, rtol: float = 1e-9) -> bool:
    return abs(a - b) <= rtol * max(abs(a), abs(b))


def first_nonuniform(distance: np.ndarray, tolerance: float = STATION_TOLERANCE):
    """Check that stations are uniform, allowing for rounding in printed files.

    Two tests, the first failure reported: each spacing within
    ``2 * tolerance`` of the median spacing (relative), then each station
    within ``tolerance * dx`` of the grid ``distance[0] + i * dx`` through the
    first and last station. Returns ``None`` when both pass, otherwise
    ``(index, spacing, dx)``: the first offending index, the spacing
    ``distance[index] - distance[index - 1]`` there and the reference spacing.

    Examples
    --------
    >>> first_nonuniform(np.array([0.0, 1.0, 2.0, 3.0])) is None
    True
    >>> first_nonuniform(np.array([0.0, 1.0, 2.0, 3.5, 4.0]))
    (3, 1.5, 1.0)
    """
    n = distance.size
    steps = np.diff(distance)
    typical = float(np.median(steps))
    bad = np.flatnonzero((steps <= 0) | (np.abs(steps - typical) > 2 * tolerance * abs(typical)))
    if bad.size:
        i = int(bad[0]) + 1
        return i, float(steps[i - 1]), typical
    dx = float((distance[-1] - distance[0]) / (n - 1))
    off = np.flatnonzero(np.abs(distance - (distance[0] + dx * np.arange(n)))[1:] > tolerance * dx)
    if off.size:
        i = int(off[0]) + 1
        return i, float(steps[i - 1]), dx
    return None


def _grid_size(length: float, dx: float, name: str) -> int:
    """Samples of a grid of spacing ``dx`` over ``length``; refuses absurd sizes."""
    n = length / dx
    if n > MAX_SAMPLES:
        raise ValueError(f"{name}={dx:g} m would make {n:.3g} samples over {length:g} m; "
                         f"at most {MAX_SAMPLES:.0e} are allowed")
    return int(np.floor(n * (1 + 1e-12))) + 1


#: Resampling onto more samples than this is taken for a unit mistake.
MAX_SAMPLES = 1e9


def _row_block(profiles) -> tuple[np.ndarray, int] | None:
    """``(block, a)`` when the profiles' samples are rows ``a, a + 1, ...`` of one block
    (:attr:`Profile._rows`), in order; else None."""
    rows = profiles[0]._rows if profiles else None
    if rows is None:
        return None
    block, a, _ = rows
    for i, p in enumerate(profiles):
        r = p._rows
        # the row must still be the profile's samples (an elevation assigned since, or a
        # copy of the object with other samples, no longer reads from the block)
        if r is None or r[0] is not block or r[1] != a + i or p.elevation is not r[2]:
            return None
    return block, a


def _stacked(profiles, i0: int = 0, i1: int | None = None, axis: int = 0) -> np.ndarray:
    """Samples ``i0:i1`` of each profile, a row each (``axis=1``: a column each): a view of
    their block where they are consecutive rows of one (a Monte Carlo chunk's
    realisations: the copy of 12 MB a chunk was ~4 us a sample, twice), else a new
    array."""
    found = _row_block(profiles)
    if found is not None:
        block, a = found
        view = block[a:a + len(profiles), i0:i1]
        return view.T if axis == 1 else view
    return np.stack([p.elevation[i0:i1] for p in profiles], axis=axis)


class Profile:
    """Road elevation sampled at a uniform spacing.

    Between samples the elevation is linear (first-order hold), so the slope is
    constant on each interval -- the assumption of the IRI algorithm and of the
    crossing engine.

    Parameters
    ----------
    elevation : array_like
        Elevations (m), upward positive, at least 2 samples, all finite. The profile
        keeps its own read-only copy (``profile.elevation`` cannot be edited in place;
        make a new profile instead).
    dx : float
        Sample spacing (m), > 0.
    start : float, optional
        Road coordinate of the first sample (m).
    name : str, optional
        A label (e.g. the ERD channel's short name).
    metadata : dict, optional
        Anything else worth keeping (file headers, units read).

    Examples
    --------
    >>> import numpy as np
    >>> p = Profile(np.array([0.0, 0.01, 0.0]), dx=0.5)
    >>> p.length, p.end
    (1.0, 1.0)
    >>> float(p.elevation_at(0.25)), float(p.slope_at(0.75))
    (0.005, -0.02)
    """

    def __init__(self, elevation: ArrayLike, dx: float, start: float = 0.0, name: str | None = None,
                 metadata: dict | None = None):
        # The profile owns its samples: a copy, read-only, so that a caller's later edit
        # (a NaN written into the array it passed) cannot reach a metric unannounced.
        self.elevation = np.array(check.finite_array("elevation", elevation, ndim=1,
                                                     min_size=2), dtype=float, copy=True)
        self.elevation.setflags(write=False)
        self.dx = check.positive("dx", dx)
        self.start = check.real("start", start)
        self.name = name
        if metadata is not None and not isinstance(metadata, dict):
            raise TypeError(f"metadata must be a dict, got {type(metadata).__name__}")
        self.metadata = dict(metadata or {})

    #: ``(block, i, row)`` where the samples are ``row``, row ``i`` of the 2-D array
    #: ``block`` (the realisations of one batched synthesis), else None: consumers of many
    #: profiles then read their samples as one view of the block (:func:`_stacked`) rather
    #: than copy them row by row, while ``elevation`` is still ``row``. Only the code that
    #: made a block writes to it, before it gives the rows away (or, with
    #: ``_scaled_to_iri_many(overwrite=True)``, over raw rows it drops); it stays writeable,
    #: as the arrays the compiled kernels were compiled for (numba types a read-only array
    #: as another), while each profile's row is read-only. Not pickled (a row would carry
    #: its whole block).
    _rows: tuple | None = None

    @classmethod
    def _trusted(cls, elevation: np.ndarray, dx: float, start: float, name: str | None,
                 metadata: dict, rows: tuple | None = None) -> Profile:
        """A profile of samples vbictl made itself and gives away: a new 1-D float array of
        finite values, at least two, and a checked ``dx`` and ``start`` -- kept as they are,
        not checked and copied again (a Monte Carlo makes three profiles a sample, and
        their checks were a tenth of its time outside the engine). ``rows``: ``(block, i)``
        when ``elevation`` is ``block[i]`` (:attr:`_rows`)."""
        profile = cls.__new__(cls)
        elevation.setflags(write=False)
        profile.elevation, profile.dx, profile.start = elevation, dx, start
        profile.name, profile.metadata = name, metadata
        if rows is not None:
            profile._rows = (*rows, elevation)
        return profile

    def _detached(self) -> Profile:
        """This profile, or a copy with samples of its own where they are a row of a block
        of several (a cache of a few profiles then holds a few rows, not the chunks'
        blocks; a row that is its whole block holds nothing more)."""
        if self._rows is None or len(self._rows[0]) == 1:
            return self
        return Profile._trusted(self.elevation.copy(), self.dx, self.start, self.name,
                                dict(self.metadata))

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state.pop("_rows", None)  # the samples alone travel (pickle copies a view's data)
        return state

    def _replace(self, elevation=None, dx=None, start=None, **metadata) -> Profile:
        """A new profile with some fields changed; name and metadata carried over."""
        meta = dict(self.metadata)
        meta.update(metadata)
        return Profile(self.elevation.copy() if elevation is None else elevation,
                       self.dx if dx is None else dx,
                       self.start if start is None else start, name=self.name, metadata=meta)

    # -- construction ------------------------------------------------------------
    @classmethod
    def from_samples(cls, distance: ArrayLike, elevation: ArrayLike, *,
                     resample: float | None = None, name: str | None = None,
                     metadata: dict | None = None, tolerance: float = STATION_TOLERANCE) -> Profile:
        """A profile from stations and elevations, refusing non-uniform stations.

        Parameters
        ----------
        distance : array_like
            Stations (m), increasing, at least 2.
        elevation : array_like
            Elevations (m), same length as ``distance``.
        resample : float, optional
            Spacing (m) to interpolate onto (linear) when the stations are not
            uniform. Without it, non-uniform stations raise :class:`ValueError`.
        name : str, optional
            Label of the profile.
        metadata : dict, optional
            Kept in :attr:`metadata`.
        tolerance : float, optional
            Stations may be off the uniform grid through the first and last
            station by this fraction of the spacing (rounded printed stations);
            default 0.1.

        Examples
        --------
        >>> p = Profile.from_samples([0.0, 0.25, 0.5], [0.0, 0.001, 0.0])
        >>> p.dx, len(p)
        (0.25, 3)
        >>> x, z = [0.0, 0.25, 0.5, 0.9, 1.0], [0.0, 0.001, 0.0, 0.0, 0.0]
        >>> Profile.from_samples(x, z)
        Traceback (most recent call last):
        ...
        ValueError: distance: stations are not uniform: at index 3 the spacing is 0.4 m, ...
        >>> len(Profile.from_samples(x, z, resample=0.1))
        11
        """
        x = check.finite_array("distance", distance, ndim=1, min_size=2)
        z = check.finite_array("elevation", elevation, ndim=1, min_size=2)
        if x.size != z.size:
            raise ValueError(f"distance and elevation must have the same length, got "
                             f"{x.size} and {z.size}")
        tolerance = check.in_range("tolerance", tolerance, 0.0, 0.5)
        meta = dict(metadata or {})
        if resample is not None:
            dx = check.positive("resample", resample)
            steps = np.diff(x)
            if np.any(steps <= 0):
                i = int(np.flatnonzero(steps <= 0)[0]) + 1
                raise ValueError(f"distance must increase; at index {i} the spacing is "
                                 f"{steps[i - 1]:g} m")
            n = _grid_size(x[-1] - x[0], dx, "resample")
            if n < 2:
                raise ValueError(f"resample={dx:g} m leaves fewer than 2 samples over "
                                 f"{x[-1] - x[0]:g} m")
            grid = x[0] + dx * np.arange(n)
            meta["resampled"] = {"method": "linear", "dx": dx, "source_samples": int(x.size)}
            return cls(np.interp(grid, x, z), dx, start=x[0], name=name, metadata=meta)
        bad = first_nonuniform(x, tolerance)
        if bad is not None and bad[1] <= 0:  # the stations go back or repeat
            i = bad[0]
            raise ValueError(f"distance must increase: {x[i - 1]:g} then {x[i]:g} m at index "
                             f"{i}")
        if bad is not None:
            i, spacing, dx = bad
            raise ValueError(f"distance: stations are not uniform: at index {i} the spacing is "
                             f"{spacing:.6g} m, the typical spacing {dx:.6g} m; pass resample=dx "
                             f"to interpolate")
        dx = (x[-1] - x[0]) / (x.size - 1)
        return cls(z, dx, start=x[0], name=name, metadata=meta)

    # -- geometry --------------------------------------------------------------
    def __len__(self) -> int:
        return self.elevation.size

    @property
    def distance(self) -> np.ndarray:
        """Station of each sample (m)."""
        return self.start + self.dx * np.arange(self.elevation.size)

    @property
    def length(self) -> float:
        """Distance from the first to the last sample (m)."""
        return self.dx * (self.elevation.size - 1)

    @property
    def end(self) -> float:
        """Station of the last sample (m)."""
        return self.start + self.length

    @property
    def slopes(self) -> np.ndarray:
        """Slope of each of the ``len(self) - 1`` intervals."""
        return np.diff(self.elevation) / self.dx

    def __repr__(self) -> str:
        label = f" {self.name!r}" if self.name else ""
        return (f"<Profile{label}: {len(self)} samples, dx={self.dx:g} m, "
                f"{self.start:g} to {self.end:g} m>")

    # -- evaluation ------------------------------------------------------------
    def _interval(self, x, what: str) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(x, dtype=float)
        tol = 1e-9 * max(1.0, abs(self.end), abs(self.start))
        if np.any(x < self.start - tol) or np.any(x > self.end + tol):
            raise ValueError(
                f"{what}: station(s) from {x.min():g} to {x.max():g} m lie outside the profile "
                f"{self.name or ''} ({self.start:g} to {self.end:g} m)".replace("  ", " "))
        u = (x - self.start) / self.dx
        k = np.clip(np.floor(u).astype(int), 0, self.elevation.size - 2)
        return k, u - k

    def elevation_at(self, x: ArrayLike):
        """Elevation (m) at station(s) ``x``, linear between samples."""
        k, frac = self._interval(check.finite_array("x", x), "elevation_at")
        e = self.elevation
        return e[k] + frac * (e[k + 1] - e[k])

    def slope_at(self, x: ArrayLike):
        """Slope at station(s) ``x``: that of the interval starting at or before ``x``."""
        k, _ = self._interval(check.finite_array("x", x), "slope_at")
        return self.slopes[k]

    # -- transformations (each returns a new Profile) -------------------------------
    def _index_range(self, start, stop) -> tuple[int, int]:
        tol = 1e-9 * self.dx
        start = self.start if start is None else check.real("start", start)
        stop = self.end if stop is None else check.real("stop", stop)
        if start < self.start - tol or stop > self.end + tol or stop <= start:
            raise ValueError(f"slice: start and stop must satisfy {self.start:g} <= start < stop "
                             f"<= {self.end:g} m, got start={start:g}, stop={stop:g}")
        i0 = int(np.ceil((start - self.start) / self.dx - 1e-9))
        i1 = int(np.floor((stop - self.start) / self.dx + 1e-9))
        if i1 - i0 < 1:
            raise ValueError(f"slice: [{start:g}, {stop:g}] m holds fewer than 2 samples "
                             f"(dx={self.dx:g} m)")
        return i0, i1

    def slice(self, start: float | None = None, stop: float | None = None) -> Profile:
        """The samples with stations in ``[start, stop]`` (m), as a new profile.

        Both ends must lie within the profile; the result starts at the first
        sample at or after ``start``.

        Examples
        --------
        >>> p = Profile([0.0, 1.0, 2.0, 3.0, 4.0], dx=0.5)
        >>> q = p.slice(0.5, 1.5)
        >>> q.start, q.elevation.tolist()
        (0.5, [1.0, 2.0, 3.0])
        """
        i0, i1 = self._index_range(start, stop)
        return Profile._trusted(self.elevation[i0:i1 + 1].copy(), self.dx,
                                self.start + i0 * self.dx, self.name, dict(self.metadata))

    def resample(self, dx: float, method: str = "linear") -> Profile:
        """Interpolate onto a new spacing ``dx`` (m), from :attr:`start` to at most :attr:`end`.

        ``method`` is ``"linear"`` (the profile's own first-order hold) or
        ``"cubic"`` (a not-a-knot cubic spline). Resampling is never implicit.

        The new samples are the profile's values at the new stations, without an
        anti-alias filter: to a coarser ``dx``, wavelengths shorter than ``2 dx`` fold
        into longer ones (a 0.3 m wave sampled every 0.25 m reads as a 1.5 m one), so
        remove them first (:func:`vbictl.bandstop`) where they matter. The last station
        is the last multiple of ``dx`` from :attr:`start` within :attr:`end`;
        ``metadata["resampled"]["dropped"]`` is the length left beyond it (m).

        Examples
        --------
        >>> Profile([0.0, 1.0, 0.0], dx=1.0).resample(0.5).elevation.tolist()
        [0.0, 0.5, 1.0, 0.5, 0.0]
        """
        dx = check.positive("dx", dx)
        check.choice("method", method, ("linear", "cubic"))
        n = _grid_size(self.length, dx, "dx")
        if n < 2:
            raise ValueError(f"dx={dx:g} m leaves fewer than 2 samples over {self.length:g} m")
        grid = self.start + dx * np.arange(n)
        if method == "linear":
            z = self.elevation_at(grid)
        else:
            from scipy.interpolate import CubicSpline

            z = CubicSpline(self.distance, self.elevation)(grid)
        return self._replace(np.asarray(z, dtype=float), dx=dx,
                             resampled={"method": method, "dx": dx, "source_dx": self.dx,
                                        "dropped": max(self.end - float(grid[-1]), 0.0)})

    def scale(self, factor: float) -> Profile:
        """Elevations multiplied by ``factor``.

        Examples
        --------
        >>> Profile([0.0, 1.0], dx=1.0).scale(2.0).elevation.tolist()
        [0.0, 2.0]
        """
        return self._replace(self.elevation * check.real("factor", factor))

    def shift(self, offset: float) -> Profile:
        """Stations moved by ``offset`` (m): the same road, renumbered.

        Examples
        --------
        >>> Profile([0.0, 1.0], dx=1.0).shift(10.0).start
        10.0
        """
        return self._replace(start=self.start + check.real("offset", offset))

    def concatenate(self, *others: Profile) -> Profile:
        """This profile followed by ``others``: each continues one ``dx`` after the previous end.

        All profiles must share the spacing ``dx``; their own stations are
        renumbered, their elevations kept as they are.

        Examples
        --------
        >>> a, b = Profile([0.0, 1.0], dx=0.5), Profile([2.0, 3.0], dx=0.5, start=7.0)
        >>> c = a.concatenate(b)
        >>> c.elevation.tolist(), c.end
        ([0.0, 1.0, 2.0, 3.0], 1.5)
        """
        for k, other in enumerate(others):
            if not isinstance(other, Profile):
                raise TypeError(f"concatenate: argument {k} must be a Profile, "
                                f"got {type(other).__name__}")
            if not _relative_close(other.dx, self.dx):
                raise ValueError(f"concatenate: profile {k} has dx={other.dx:g} m, this one "
                                 f"dx={self.dx:g} m; resample one of them first")
        return self._replace(np.concatenate([self.elevation] + [o.elevation for o in others]))

    def extend(self, before: float = 0.0, after: float = 0.0) -> Profile:
        """Flat road added before the first and after the last sample (explicit, never implicit).

        Measured span records often stop short of a support or have no approach;
        this adds whole samples at the end elevations, enough to cover ``before``
        and ``after`` metres (rounded up to a sample), and records it in
        ``metadata["extended"]``.

        Parameters
        ----------
        before, after : float
            Lengths (m) to add, >= 0.

        Examples
        --------
        >>> p = Profile([0.0, 1.0, 2.0], dx=0.5).extend(before=0.5, after=0.9)
        >>> p.elevation.tolist(), p.start, p.end
        ([0.0, 0.0, 1.0, 2.0, 2.0, 2.0], -0.5, 2.0)
        """
        n0 = int(np.ceil(check.nonnegative("before", before) / self.dx - 1e-9))
        n1 = int(np.ceil(check.nonnegative("after", after) / self.dx - 1e-9))
        z = np.concatenate([np.full(n0, self.elevation[0]), self.elevation,
                            np.full(n1, self.elevation[-1])])
        return self._replace(z, start=self.start - n0 * self.dx,
                             extended={"before": n0 * self.dx, "after": n1 * self.dx})

    def detrend(self, kind: str = "linear") -> Profile:
        """Remove the least-squares line (``"linear"``) or the mean (``"constant"``).

        Examples
        --------
        >>> p = Profile([1.0, 2.0, 3.0], dx=1.0).detrend()
        >>> bool(abs(p.elevation).max() < 1e-12)
        True
        """
        from scipy.signal import detrend

        check.choice("kind", kind, ("linear", "constant"))
        return self._replace(detrend(self.elevation, type=kind))

    def plot(self, **kwargs):
        """Elevation against distance (see :func:`vbictl.plotting.profile_plot`)."""
        from ..plotting import profile_plot

        return profile_plot(self, **kwargs)

    def to_pandas(self):
        """A :class:`pandas.DataFrame` with columns ``distance`` and ``elevation`` (m).

        Examples
        --------
        >>> Profile([0.0, 1.0], dx=0.5, name="L").to_pandas()
           distance  elevation
        0       0.0        0.0
        1       0.5        1.0
        """
        import pandas as pd

        df = pd.DataFrame({"distance": self.distance, "elevation": self.elevation})
        df.attrs["name"] = self.name
        df.attrs["metadata"] = dict(self.metadata)
        return df
