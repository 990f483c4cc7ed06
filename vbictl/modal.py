"""Bridges from finite-element modes: :class:`ModalBridge` and its modal tables.

A real deck shares a wheel load between its girders, twists, and vibrates in torsional
("butterfly") modes that no line model has. A finite-element model of it -- OpenSees, a
grillage, a commercial program -- knows all of that, and the crossing only needs what
DESIGN.md 2 asks of any bridge: the modes' frequencies, modal masses and damping, the
shapes ``phi_j(s)`` along the path the wheels follow and their slopes (the convective
term), and the shapes at the points whose deflection is wanted. :class:`ModalBridge` is
that data as a vbictl bridge -- a ``control.StateSpace`` like the others -- so the fast
engine, ``method="reference"``, the batch and the frequency tools run on it unchanged.

Conventions (also on the concepts page)
---------------------------------------
* SI: stations in m, frequencies in Hz, modal masses in kg for the shapes' scaling.
* Shapes come in any scaling with their modal masses ``M_j = phi_j^T M phi_j``, or
  mass-normalised (``modal_mass=None``: ``M_j = 1``). ModalBridge rescales each mode to
  vbictl's convention -- the peak of ``|phi_j|`` over every path's stations is 1, and
  the first clearly nonzero station value (path 0 first) is positive -- and scales
  ``M_j`` and ``K_j = M_j omega_j^2`` with it (:attr:`ModalBridge.mode_scale`), which
  leaves every deflection and force unchanged.
* Deflection positive upward; the static influences (``static_influence``) are downward
  deflections per unit downward load (m/N), positive.
* Several paths (lanes, wheel lines) share the modes: the bridge is always *viewed* on
  one of them (``path=``; :meth:`ModalBridge.on_path` for another), and a crossing loads
  the modes through that path's shapes -- the engine takes one set of shapes per axle.

Between stations the shapes are cubic Hermite interpolants of the station values and
slopes (the shape of a Hermite beam element between its nodes, exact for an FE model of
beam elements along the path); without slopes, the slopes of the not-a-knot cubic spline
through the values are used (the C2 interpolant: a mode shape has continuous bending
moment, so curvature, along a deck even over interior supports; 4th-order accurate in the
station spacing for smooth shapes).

:meth:`ModalBridge.from_table` and :meth:`ModalBridge.to_table` read and write a plain
modal table (CSV or NPZ), the exchange format for any FE program;
:meth:`ModalBridge.from_opensees` reads a live OpenSeesPy model (``vbictl[fe]``).
"""

from __future__ import annotations

import csv
import math
import types
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
import scipy.interpolate

from . import _validation as check
from .bridges import STATIC_CONVENTIONS, Bridge, _damping_ratios, _hermite_field, _rayleigh_damping

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence

    from numpy.typing import ArrayLike

    from .bridges import StaticConvention

__all__ = ["ModalBridge"]

#: Format tag written into every modal table.
TABLE_FORMAT = "vbictl modal table 1"


def _names(name: str, value, count: int | None = None) -> tuple[str, ...]:
    """A tuple of distinct, non-empty strings."""
    if isinstance(value, str):
        raise TypeError(f"{name} must be a sequence of strings, not one string {value!r}")
    out = tuple(value)
    for i, v in enumerate(out):
        if not isinstance(v, str) or not v.strip():
            raise TypeError(f"{name}[{i}] must be a non-empty string, got {v!r}")
    if len(set(out)) != len(out):
        raise ValueError(f"{name} must be distinct, got {list(out)}")
    if count is not None and len(out) != count:
        raise ValueError(f"{name} must name each of the {count} path(s), got {len(out)} names")
    return out


def _spline_slopes(stations, values) -> np.ndarray:
    """Slopes at the stations of the not-a-knot cubic spline through ``values``
    (``(n_stations, ...)``): the C2 interpolant, so that Hermite interpolation with them
    reproduces the spline exactly."""
    if stations.size < 3:  # a line through two points: its slope
        return np.broadcast_to(np.diff(values, axis=0) / np.diff(stations)[:, None],
                               values.shape).copy()
    spline = scipy.interpolate.CubicSpline(stations, values, axis=0, bc_type="not-a-knot")
    return spline(stations, 1)


class ModalBridge(Bridge):
    """A bridge from modes sampled along the vehicle paths: any finite-element model's.

    Parameters
    ----------
    frequencies : array_like
        Undamped modal frequencies (Hz), each > 0, one per mode.
    stations : array_like
        Span stations of the samples (m), strictly increasing from 0, shared by every
        path; the span is ``[0, stations[-1]]`` (put the first station on the first
        support, and a crossing's ``bridge_start`` there).
    shapes : array_like
        Mode shapes at the stations, ``(n_paths, n_stations, n_modes)``, or
        ``(n_stations, n_modes)`` for one path; upward positive.
    slopes : array_like, optional
        ``d phi_j / ds`` at the stations (1/m times the shapes' unit), the shape of
        ``shapes``. Default: the slopes of the cubic spline through the shapes.
    modal_mass : array_like, optional
        ``M_j = phi_j^T M phi_j`` (kg) in the scaling of ``shapes``, each > 0. Default:
        the shapes are mass-normalised, ``M_j = 1``.
    damping_ratio : float or array_like, optional
        Modal damping ratio(s) in ``[0, 1)``: one for all modes or one per mode.
    rayleigh : (zeta, f_a, f_b), optional
        Rayleigh damping with ratio ``zeta`` at ``f_a`` and ``f_b`` (Hz), as in
        :class:`~vbictl.ContinuousBeam`; give it or ``damping_ratio``, not both. From an
        FE model's own coefficients ``C = a0 M + a1 K`` pass
        ``damping_ratio = a0 / (2 w_j) + a1 w_j / 2`` instead.
    response_points : mapping of str to array_like, optional
        Named points whose deflection the crossings output (``"girder 2 midspan"``):
        the mode shapes there, one value per mode, in the scaling of ``shapes``. They
        are the default :attr:`output_points`.
    response_stations : mapping of str to float, optional
        The span station (m) of some response points: where a single axle's static
        influence on the point peaks, so the static reference puts each axle there too.
        Without it the static maximum is sought every L/4000 (relative error ~1e-7).
    static_influence : mapping of str to array_like, optional
        For some response points, the FE model's *static* downward deflection there per
        unit downward load at each station of each path, ``(n_paths, n_stations)`` (m/N):
        the elastic solution with every mode, ``static="beam"`` of the DAF.
    paths : sequence of str, optional
        Names of the paths; default ``"path 0"``, ``"path 1"``...
    path : int or str, optional
        The path this bridge is viewed on (index or name); default the first.
    axle_paths : sequence of int or str, optional
        One path per axle of the crossing vehicle instead (vehicles in several lanes at
        once; see :meth:`on_paths`); ``path`` is then the first axle's.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Attributes
    ----------
    stations, shapes, slopes : numpy.ndarray
        As given, after the rescaling (``shapes`` and ``slopes`` are
        ``(n_paths, n_stations, n_modes)``).
    mode_scale : numpy.ndarray
        The factor each mode's given shapes were multiplied by (vbictl's convention: peak
        ``|phi_j|`` over the paths' stations 1, sign as above); ``M_j`` was multiplied by its
        square.
    response_points : mapping
        Name to rescaled shape values (read-only).

    Notes
    -----
    A ``ModalBridge`` is a :class:`~vbictl.Bridge`: inputs ``Q[j]``, outputs ``q[j]``,
    ``q_dot[j]`` and ``deflection`` at the output points (the response points, else
    midspan of the path). ``output_points`` of the crossing functions take response point
    names, or path stations (m). ``static="model"`` of the DAF is the modal model's own
    static deflection (a crawl gives 1); ``static="beam"`` the FE ``static_influence``.

    Examples
    --------
    A simply supported beam's two modes sampled every half metre: the crossing is the
    beam's, to the interpolation error ``(j pi h / L)^4 / 384`` of the Hermite cubics.

    >>> import numpy as np, vbictl as vb
    >>> beam = vb.SimplySupportedBeam(20.0, 2e9, 4e3, n_modes=2)
    >>> s = np.linspace(0.0, 20.0, 41)
    >>> modal = ModalBridge(beam.frequencies, s, beam.mode_shapes(s),
    ...                     slopes=beam.mode_slopes(s), modal_mass=beam.modal_mass,
    ...                     response_points={"midspan": beam.mode_shapes(10.0)})
    >>> modal.output_points.tolist()
    ['midspan']
    >>> truck = vb.SprungMass.from_frequency(2e4, 3.0, 0.1)
    >>> a = vb.crossing_response(beam, truck, speed=20.0, bridge_start=5.0)
    >>> b = vb.crossing_response(modal, truck, speed=20.0, bridge_start=5.0)
    >>> float(np.max(np.abs(b.displacement - a.displacement)) / a.max_displacement) < 1e-6
    True
    """

    def __init__(self, frequencies: ArrayLike, stations: ArrayLike, shapes: ArrayLike,
                 slopes: ArrayLike | None = None, modal_mass: ArrayLike | None = None,
                 damping_ratio: float | ArrayLike = 0.0,
                 rayleigh: tuple[float, float, float] | None = None,
                 response_points: Mapping[str, ArrayLike] | None = None,
                 response_stations: Mapping[str, float] | None = None,
                 static_influence: Mapping[str, ArrayLike] | None = None,
                 paths: Sequence[str] | None = None, path: int | str = 0, *,
                 axle_paths: Sequence[int | str] | None = None, name: str | None = None):
        f = check.finite_array("frequencies", frequencies, ndim=1, min_size=1)
        for j, fj in enumerate(f):
            check.positive(f"frequencies[{j}] (Hz)", fj)
        n = f.size
        st = check.finite_array("stations", stations, ndim=1, min_size=2)
        if st[0] != 0.0:
            raise ValueError(f"stations must start at 0 (the span's first support), got "
                             f"{st[0]!r} m")
        if np.any(np.diff(st) <= 0):
            k = int(np.argmax(np.diff(st) <= 0))
            raise ValueError(f"stations must be strictly increasing; stations[{k + 1}] = "
                             f"{st[k + 1]!r} follows {st[k]!r}")
        phi = self._path_array("shapes", shapes, st.size, n)
        n_paths = phi.shape[0]
        dphi = (None if slopes is None
                else self._path_array("slopes", slopes, st.size, n, n_paths))
        mass = (np.ones(n) if modal_mass is None
                else check.finite_array("modal_mass", modal_mass, ndim=1))
        if mass.size != n:
            raise ValueError(f"modal_mass must have one value per mode ({n}), got {mass.size}")
        for j, m in enumerate(mass):
            check.positive(f"modal_mass[{j}] (kg)", m)
        names = _names("paths", [f"path {k}" for k in range(n_paths)] if paths is None
                       else paths, n_paths)
        responses = {} if response_points is None else dict(response_points)
        r_names = _names("response_points", list(responses))
        r_shapes = np.zeros((len(r_names), n))
        for i, key in enumerate(r_names):
            row = check.finite_array(f"response_points[{key!r}]", responses[key]).ravel()
            if row.size != n:
                raise ValueError(f"response_points[{key!r}] must have one value per mode "
                                 f"({n}), got {row.size}")
            r_shapes[i] = row

        # vbictl's normalisation: the peak over the paths' stations is 1, and the first
        # clearly nonzero value (paths in order, stations from the left) is positive
        flat = phi.reshape(-1, n)
        peak = np.max(np.abs(flat), axis=0)
        first = np.argmax(np.abs(flat) > 1e-6 * peak, axis=0)
        sign = np.where(peak > 0, np.sign(flat[first, np.arange(n)]), 1.0)
        scale = sign / np.where(peak > 0, peak, 1.0)
        phi = phi * scale
        if dphi is None:
            dphi = np.stack([_spline_slopes(st, p) for p in phi])
        else:
            dphi = dphi * scale
        self.stations = st
        self.length = float(st[-1])
        self.shapes, self.slopes = phi, dphi
        self.mode_scale = scale
        self.modal_mass = mass * scale**2
        self.modal_stiffness = self.modal_mass * (2 * np.pi * f) ** 2
        self.paths = names
        self.path = self._path_index(path)
        if axle_paths is None:
            self.axle_paths = None
        else:
            if isinstance(axle_paths, (str, int, np.integer)) or not len(axle_paths):
                raise ValueError("axle_paths must be a sequence of one path (index or name) "
                                 f"per axle, at least one; got {axle_paths!r}")
            self.axle_paths = tuple(self._path_index(q) for q in axle_paths)
            self.path = self.axle_paths[0]
        self._h = np.diff(st)
        self._response_names = r_names
        self._response_index = {key: i for i, key in enumerate(r_names)}
        self._response_shapes = r_shapes * scale
        self._response_shapes.flags.writeable = False
        self.response_points = types.MappingProxyType(
            {key: self._response_shapes[i] for i, key in enumerate(r_names)})
        stations_of = {} if response_stations is None else dict(response_stations)
        for key, value in stations_of.items():
            self._known_point("response_stations", key)
            check.in_range(f"response_stations[{key!r}] (m)", value, 0.0, self.length,
                           closed_high=True)
        self.response_stations = types.MappingProxyType(
            {key: float(v) for key, v in stations_of.items()})
        statics = {} if static_influence is None else dict(static_influence)
        static_values, static_slopes = {}, {}
        for key, value in statics.items():
            self._known_point("static_influence", key)
            arr = check.finite_array(f"static_influence[{key!r}]", value)
            arr = arr[None] if arr.ndim == 1 and n_paths == 1 else arr
            if arr.shape != (n_paths, st.size):
                raise ValueError(f"static_influence[{key!r}] must have shape (n_paths, "
                                 f"n_stations) = {(n_paths, st.size)}, got {arr.shape}")
            arr = arr.copy()
            arr.flags.writeable = False
            static_values[key] = arr
            # the influence line along each path, interpolated like the shapes
            static_slopes[key] = _spline_slopes(st, arr.T).T
        self.static_influence = types.MappingProxyType(static_values)
        self._static_slopes = types.MappingProxyType(static_slopes)
        self.rayleigh, self._rayleigh_spec, damping_ratio = _rayleigh_damping(
            rayleigh, damping_ratio, self.circular_frequencies)
        self.damping_ratio = _damping_ratios(damping_ratio, n)
        self._finish(name)

    # -- construction helpers ---------------------------------------------------------------
    @staticmethod
    def _path_array(name, value, n_stations, n_modes, n_paths=None) -> np.ndarray:
        arr = check.finite_array(name, value)
        if arr.ndim == 2:
            arr = arr[None]
        want = "(n_paths, n_stations, n_modes) or (n_stations, n_modes)"
        if arr.ndim != 3 or arr.shape[1:] != (n_stations, n_modes):
            raise ValueError(f"{name} must have shape {want} with {n_stations} stations and "
                             f"{n_modes} modes, got {np.shape(value)}")
        if n_paths is not None and arr.shape[0] != n_paths:
            raise ValueError(f"{name} must have one set per path ({n_paths}), got "
                             f"{arr.shape[0]}")
        return arr

    def _path_index(self, path) -> int:
        if isinstance(path, str):
            if path not in self.paths:
                raise ValueError(f"path must be one of {list(self.paths)} (or an index), "
                                 f"got {path!r}")
            return self.paths.index(path)
        if (isinstance(path, bool) or not isinstance(path, (int, np.integer))
                or not 0 <= path < len(self.paths)):
            raise ValueError(f"path must be a path index, 0 to {len(self.paths) - 1}, or a "
                             f"name in {list(self.paths)}; got {path!r}")
        return int(path)

    def _known_point(self, name, key) -> int:
        if key not in self._response_index:
            raise ValueError(f"{name}: {key!r} is not a response point; the response points "
                             f"are {list(self._response_names)}")
        return self._response_index[key]

    def _arguments(self) -> dict:
        args = super()._arguments()
        # mapping proxies do not pickle: plain dicts of the (rescaled) values
        args.update(response_points=dict(self.response_points),
                    response_stations=dict(self.response_stations),
                    static_influence=dict(self.static_influence), paths=list(self.paths))
        return args   # Bridge's gives rayleigh= instead of the ratios it made

    # -- paths ------------------------------------------------------------------------------
    @property
    def n_paths(self) -> int:
        """Number of paths sharing the modes."""
        return len(self.paths)

    @property
    def path_name(self) -> str:
        """Name of the path this bridge is viewed on."""
        return self.paths[self.path]

    def on_path(self, path: int | str) -> ModalBridge:
        """The same bridge viewed on another path: its shapes load the modes.

        Parameters
        ----------
        path : int or str
            Path index or name.

        Returns
        -------
        ModalBridge
            Same modes, response points and damping; ``mode_shapes`` along ``path``.

        Examples
        --------
        >>> import numpy as np
        >>> s = np.array([0.0, 5.0, 10.0])
        >>> two = ModalBridge([3.0], s, [[[0], [1.0], [0]], [[0], [0.5], [0]]],
        ...                   paths=["lane 1", "lane 2"])
        >>> float(two.on_path("lane 2").mode_shapes(5.0)[0])
        0.5
        """
        index = self._path_index(path)
        if index == self.path and self.axle_paths is None:
            return self
        return self.replace(path=index, axle_paths=None)

    def on_paths(self, axle_paths: Sequence[int | str]) -> ModalBridge:
        """The same bridge with each axle of the crossing vehicle on its own path.

        For vehicles side by side or in several lanes: a
        :class:`~vbictl.VehicleGroup`'s axles, in its order (each member's axles in
        turn), each load the modes through the shapes of its path. The crossing reads
        every axle's road from the one profile given, and its deflections at named
        response points (a path station would not say which path).

        Parameters
        ----------
        axle_paths : sequence of int or str
            One path (index or name) per axle of the vehicle that will cross.

        Returns
        -------
        ModalBridge
            Same modes; ``mode_shapes(s)`` takes span stations with one column per axle,
            ``(..., n_axles)``, each on its axle's path.

        Examples
        --------
        Two trucks of two axles each, side by side in lanes 1 and 2:

        >>> import numpy as np
        >>> s = np.array([0.0, 5.0, 10.0])
        >>> deck = ModalBridge([3.0], s, [[[0], [1.0], [0]], [[0], [0.5], [0]]],
        ...                    paths=["lane 1", "lane 2"], response_points={"mid": [1.0]})
        >>> both = deck.on_paths(["lane 1", "lane 1", "lane 2", "lane 2"])
        >>> both.mode_shapes([5.0, 5.0, 5.0, 5.0])[:, 0].tolist()
        [1.0, 1.0, 0.5, 0.5]
        """
        return self.replace(axle_paths=axle_paths)

    # -- the Bridge interface ---------------------------------------------------------------
    def mode_shapes(self, s: ArrayLike) -> np.ndarray:
        return self._field(s, deriv=False)

    def mode_slopes(self, s: ArrayLike) -> np.ndarray:
        return self._field(s, deriv=True)

    def _field(self, s, deriv):
        """The shapes (or slopes) at span stations ``s``: of the path, or with one path per
        axle (:meth:`on_paths`), column ``i`` of ``s`` on axle ``i``'s path."""
        if self.axle_paths is None:
            return _hermite_field(self.stations, self._h, self.length, s,
                                  self.shapes[self.path], self.slopes[self.path], deriv=deriv)
        s = np.asarray(s, dtype=float)
        na = len(self.axle_paths)
        if s.ndim == 0 or s.shape[-1] != na:
            raise ValueError(
                f"this bridge has one path per axle ({na} axles on "
                f"{[self.paths[q] for q in self.axle_paths]}): its mode shapes take span "
                f"stations with one column per axle, shape (..., {na}); got shape {s.shape}")
        out = np.empty(s.shape + (self.n_modes,))
        for q in sorted(set(self.axle_paths)):
            cols = [i for i, p in enumerate(self.axle_paths) if p == q]
            out[..., cols, :] = _hermite_field(self.stations, self._h, self.length,
                                               s[..., cols], self.shapes[q], self.slopes[q],
                                               deriv=deriv)
        return out

    @property
    def output_points(self) -> np.ndarray:
        """The response point names; midspan of the path (m) if there are none."""
        if self._response_names:
            return np.array(self._response_names)
        return np.array([self.length / 2])

    @staticmethod
    def _is_named(points) -> bool:
        if isinstance(points, str):
            return True
        # a list mixing names and numbers would become an array of strings
        items = (list(np.ravel(np.asarray(points, dtype=object)))
                 if isinstance(points, (list, tuple, np.ndarray)) else [points])
        kinds = {isinstance(p, (str, np.str_)) for p in items}
        if kinds == {True, False}:
            raise TypeError("output_points must be all response point names or all stations "
                            f"(m), not a mix: {list(items)}")
        return kinds == {True}

    def check_output_points(self, points: ArrayLike | None = None) -> np.ndarray:
        """Output points checked: response point names, or span stations (m) of this path.

        Parameters
        ----------
        points : str, array_like of str or array_like of float, optional
            Default :attr:`output_points`.

        Returns
        -------
        numpy.ndarray
            Of names (strings) or stations.

        Examples
        --------
        >>> import numpy as np
        >>> b = ModalBridge([3.0], [0.0, 5.0, 10.0], [[0.0], [1.0], [0.0]],
        ...                 response_points={"girder 1 midspan": [0.8]})
        >>> b.check_output_points("girder 1 midspan").tolist(), b.check_output_points([2.5])
        (['girder 1 midspan'], array([2.5]))
        """
        if points is None:
            points = self.output_points
        if not self._is_named(points):
            self._no_stations_on_several_paths(points)
            return super().check_output_points(points)
        names = np.atleast_1d(np.asarray(points, dtype=str))
        if names.ndim != 1 or names.size == 0:
            raise ValueError(f"output_points must be a 1-D list of response point names, got "
                             f"{np.asarray(points).tolist()!r}")
        for key in names:
            self._known_point("output_points", str(key))
        return names

    def output_shapes(self, points: ArrayLike) -> np.ndarray:
        """Mode-shape values at output points (names or stations): ``shape + (n_modes,)``.

        Parameters
        ----------
        points : str, array_like of str or array_like of float
            Response point names or span stations (m) of this path.

        Returns
        -------
        numpy.ndarray

        Examples
        --------
        >>> b = ModalBridge([3.0], [0.0, 5.0, 10.0], [[0.0], [1.0], [0.0]],
        ...                 response_points={"girder 1 midspan": [0.8]})
        >>> b.output_shapes(["girder 1 midspan"]).tolist()
        [[0.8]]
        """
        if not self._is_named(points):
            self._no_stations_on_several_paths(points)
            return super().output_shapes(points)
        names = np.asarray(points, dtype=str)
        idx = np.array([self._known_point("output_points", str(k)) for k in names.ravel()],
                       dtype=int)
        return self._response_shapes[idx].reshape(names.shape + (self.n_modes,))

    def _no_stations_on_several_paths(self, points) -> None:
        if self.axle_paths is not None:
            raise ValueError(
                "output_points: a bridge with one path per axle (on_paths) reads deflections "
                "at named response points -- a span station does not say on which path; "
                f"got {np.asarray(points).tolist()!r}, response points: "
                f"{list(self._response_names) or 'none (give the bridge response_points)'}")

    def output_station(self, point: float | int | str) -> float | None:
        """Station of an output point: itself, or a response point's ``response_stations``
        entry (``None`` without one).

        Parameters
        ----------
        point : str or float

        Returns
        -------
        float or None

        Examples
        --------
        >>> b = ModalBridge([3.0], [0.0, 5.0, 10.0], [[0.0], [1.0], [0.0]],
        ...                 response_points={"g1": [0.8]}, response_stations={"g1": 5.0})
        >>> b.output_station("g1"), b.output_station(2.0)
        (5.0, 2.0)
        """
        if self._is_named(point):
            key = str(np.asarray(point, dtype=str))
            self._known_point("output_points", key)
            return self.response_stations.get(key)
        return float(point)

    def influence(self, load_at: ArrayLike, at: ArrayLike,
                  static: StaticConvention = "model") -> np.ndarray:
        """Static downward deflection at output point(s) ``at`` per unit downward load at
        station(s) ``load_at`` of this path (m/N).

        Parameters
        ----------
        load_at : array_like
            Span stations of the load (m).
        at : str, float or array_like
            Output points: response point names or stations; broadcast against
            ``load_at``.
        static : {"model", "beam"}
            ``"model"``: ``sum_j phi_j(load_at) phi_j(at) / K_j``, the modal model's own
            static response; ``"beam"``: the FE ``static_influence`` (response points
            that have one).

        Returns
        -------
        numpy.ndarray

        Examples
        --------
        One mode of 10 000 kg at 3 Hz, and an FE static flexibility of 3e-6 m/N at midspan:

        >>> deck = ModalBridge([3.0], [0, 5.0, 10.0], [[0], [1.0], [0]], modal_mass=[1e4],
        ...                    response_points={"mid": [1.0]},
        ...                    static_influence={"mid": [[0.0, 3e-6, 0.0]]})
        >>> model = deck.influence(5.0, "mid") * float(deck.modal_stiffness[0])
        >>> round(float(model), 12), float(deck.influence(5.0, "mid", "beam"))
        (1.0, 3e-06)
        """
        check.choice("static", static, STATIC_CONVENTIONS)
        if static == "model":
            return super().influence(load_at, at, static)
        if self.axle_paths is not None:
            raise ValueError("static='beam' of a bridge with one path per axle (on_paths) is "
                             "not available: the FE static_influence is per path; use "
                             "static='model', or each path alone (on_path)")
        load_at = np.asarray(load_at, dtype=float)
        if not self._is_named(at):
            raise ValueError("static='beam' of a ModalBridge is the FE static influence of its "
                             "response points (static_influence); a path station has only "
                             "static='model'")
        a, names = np.broadcast_arrays(load_at, np.asarray(at, dtype=str))
        out = np.empty(a.shape)
        for key in np.unique(names):
            if key not in self.static_influence:
                raise ValueError(f"static='beam': response point {str(key)!r} has no "
                                 "static_influence; those with one: "
                                 f"{list(self.static_influence)} (or use static='model')")
            sel = names == key
            out[sel] = _hermite_field(self.stations, self._h, self.length, a[sel],
                                      self.static_influence[key][self.path][:, None],
                                      self._static_slopes[key][self.path][:, None],
                                      deriv=False)[:, 0]
        return out

    def __repr__(self) -> str:
        return (f"ModalBridge(n_modes={self.n_modes}, length={self.length:.6g}, "
                f"paths={list(self.paths)}, "
                + (f"path={self.path_name!r}, " if self.axle_paths is None else
                   f"axle_paths={[self.paths[q] for q in self.axle_paths]}, ")
                + f"response_points={list(self._response_names)})")

    # -- modal tables -----------------------------------------------------------------------
    def to_table(self, file: str | os.PathLike) -> Path:
        """Write the modal table: ``.csv`` (text) or ``.npz`` (numpy), the same content.

        The CSV has one row per record and the columns ``kind, path, point, station_m``,
        ``static_m_per_N`` and ``mode_1`` ... ``mode_n``; ``kind`` is ``frequency_hz``,
        ``modal_mass_kg``, ``damping_ratio`` (values per mode), ``shape`` and ``slope``
        (a path's station), ``response`` (a point; its station if known) or ``static``
        (the FE static influence of a point at a path's station, in ``static_m_per_N``).
        Lines starting with ``#`` are comments. The values are the rescaled ones.

        Parameters
        ----------
        file : str or os.PathLike
            File name ending in ``.csv`` or ``.npz``.

        Returns
        -------
        pathlib.Path

        Examples
        --------
        >>> import tempfile, pathlib
        >>> b = ModalBridge([3.0, 9.0], [0.0, 5.0, 10.0], [[0, 0], [1.0, 0.2], [0, 0]],
        ...                 modal_mass=[2e4, 3e4], response_points={"mid": [1.0, 0.2]})
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     again = ModalBridge.from_table(b.to_table(pathlib.Path(tmp) / "modes.csv"))
        >>> bool(np.allclose(again.modal_mass, b.modal_mass)), again.output_points.tolist()
        (True, ['mid'])
        """
        file = Path(file)
        suffix = file.suffix.lower()
        if suffix not in (".csv", ".npz"):
            raise ValueError(f"file must end in .csv or .npz, got {str(file)!r}")
        if suffix == ".npz":
            np.savez(file, **self._table_arrays())
        else:
            _write_csv(file, self)
        return file

    def _table_arrays(self) -> dict:
        keys = list(self.static_influence)
        return {
            "format": np.array(TABLE_FORMAT),
            "frequencies_hz": self.frequencies, "modal_mass_kg": self.modal_mass,
            "damping_ratio": self.damping_ratio, "stations_m": self.stations,
            "paths": np.array(self.paths, dtype=str), "shapes": self.shapes,
            "slopes": self.slopes,
            "response_names": np.array(self._response_names, dtype=str).reshape(-1),
            "response_shapes": self._response_shapes,
            "response_stations_m": np.array([self.response_stations.get(k, np.nan)
                                             for k in self._response_names]),
            "static_names": np.array(keys, dtype=str).reshape(-1),
            "static_influence_m_per_N": (np.stack([self.static_influence[k] for k in keys])
                                         if keys else np.zeros((0,) + self.shapes.shape[:2]))}

    @classmethod
    def from_table(cls, file: str | os.PathLike, *, path: int | str = 0, name: str | None = None
                   ) -> ModalBridge:
        """Read a modal table (CSV or NPZ) written by :meth:`to_table` or by hand.

        A minimal CSV has the columns ``kind``, ``station_m`` and ``mode_1`` ...
        ``mode_n``, one ``frequency_hz`` row and one ``shape`` row per station (one
        path); ``path``, ``point`` and ``static_m_per_N`` are optional columns, and
        without ``modal_mass_kg`` the shapes are taken as mass-normalised. Shape rows of
        every path must have the same stations, in increasing order from 0, and a path's
        slope rows its shape rows' stations. Nothing is dropped: the mode columns are
        ``mode_1`` ... ``mode_n`` in order, other columns are refused, and a value past
        the header's columns or in a column its row's kind does not use (``to_table``
        leaves those empty) is an error naming the file and line.

        Parameters
        ----------
        file : str or os.PathLike
            A ``.csv`` or ``.npz`` file.
        path : int or str, optional
            The path to view the bridge on (as in :class:`ModalBridge`).
        name : str, optional
            The system's name.

        Returns
        -------
        ModalBridge

        Examples
        --------
        >>> import tempfile, pathlib
        >>> text = '''kind,station_m,mode_1
        ... frequency_hz,,4.0
        ... shape,0.0,0.0
        ... shape,10.0,0.01
        ... shape,20.0,0.0
        ... '''
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     f = pathlib.Path(tmp) / "modes.csv"
        ...     _ = f.write_text(text)
        ...     b = ModalBridge.from_table(f)
        >>> b.length, b.modal_mass.round(6).tolist()      # mass-normalised shapes, rescaled
        (20.0, [10000.0])
        """
        file = Path(file)
        suffix = file.suffix.lower()
        if suffix not in (".csv", ".npz"):
            raise ValueError(f"file must end in .csv or .npz, got {str(file)!r}")
        if not file.is_file():
            raise FileNotFoundError(f"modal table {str(file)!r} does not exist")
        args = _read_npz(file) if suffix == ".npz" else _read_csv(file)
        try:
            return cls(**args, path=path, name=name)
        except (TypeError, ValueError) as exc:
            raise type(exc)(f"{file}: {exc}") from None

    # -- OpenSeesPy ---------------------------------------------------------------------------
    @classmethod
    def from_opensees(cls, path_nodes: Sequence[int] | Mapping[str, Sequence[int]],
                      response_nodes: Mapping[str, int | tuple[int, ...]] | None = None,
                      n_modes: int = 10, *,
                      vertical: Literal["x", "y", "z", "-x", "-y", "-z"] | None = None,
                      length_unit: float = 1.0, force_unit: float = 1.0,
                      damping_ratio: float | ArrayLike = 0.0,
                      rayleigh: tuple[float, float, float] | None = None, static: bool = True,
                      use_rotations: bool = True, solver: str = "-genBandArpack",
                      path: int | str = 0, name: str | None = None) -> ModalBridge:
        """The modes of the OpenSeesPy model in memory, along node paths (``vbictl[fe]``).

        Runs ``ops.eigen`` for the lowest ``n_modes`` modes and reads
        ``ops.nodeEigenvector`` at the path and response nodes. The modal masses are
        *checked*, not assumed: ``M_j = phi_j^T K phi_j / lambda_j`` (``K phi = lambda
        M phi``), with ``K phi_j`` the nodal resisting forces of the model displaced
        into the mode (``ops.reactions``), so eigenvectors of any normalisation give
        the right masses (OpenSees' own are mass-normalised, ``M_j = 1``); and they are
        compared with ``phi_j^T M phi_j`` from the model's mass matrix
        (``ops.modalProperties``, for every mode a rigid direction excites): more than
        1e-6 apart is a ValueError naming the mode.

        Parameters
        ----------
        path_nodes : sequence or mapping
            One path: node tags in order along it (from the first support). Several: a
            mapping of path names to such sequences. A station may be a tuple of nodes
            (the wheels of an axle): the axle follows their mean deflection and its
            load splits equally among them. Every path must have the same stations.
        response_nodes : mapping of str to int (or tuple), optional
            Named response points (their mean deflection, for a tuple).
        n_modes : int, optional
            Modes kept, the lowest ones (default 10).
        vertical : {"x", "y", "z", "-x", "-y", "-z"}, optional
            The model axis pointing up; default ``"y"`` in 2-D models and ``"z"`` in
            3-D (ospgrillage decks: ``"y"``).
        length_unit, force_unit : float, optional
            SI value of the model's length and force units (``vbictl.units.inch``,
            ``vbictl.units.kip``...); default metres and newtons. Time is in seconds.
        damping_ratio, rayleigh
            As in :class:`ModalBridge` (OpenSees' damping cannot be read back).
        static : bool, optional
            Also solve the model statically for each response point's influence line
            along every path (``static="beam"``; by Maxwell-Betti reciprocity, one solve
            per response point). Needs a model without load patterns.
        use_rotations : bool, optional
            Slopes from the nodal rotations (exact for beam elements along the path);
            ``False``, or nodes without rotations: the spline through the deflections.
        solver : str, optional
            ``ops.eigen`` solver flag.
        path : int or str, optional
            The path to view the bridge on.
        name : str, optional
            The system's name.

        Returns
        -------
        ModalBridge
            With ``response_stations`` projected onto the first path.

        Notes
        -----
        It replaces the model's analysis objects (``ops.wipeAnalysis`` when done) and
        leaves the domain at rest (``ops.reset``). Restrain the in-plane degrees of
        freedom of a grillage (and a line beam's axial one, if its axial modes fall
        among the ``n_modes``): a mode with no vertical motion on the paths or at the
        response points -- below 1e-6 of its eigenvector's largest translation, an
        in-plane, axial or lateral mode that no vertical load excites -- is a
        ValueError naming it and its frequency, not a mode kept.

        Examples
        --------
        >>> import pytest
        >>> ops = pytest.importorskip("openseespy.opensees")
        >>> ops.wipe(); ops.model("basic", "-ndm", 2, "-ndf", 3)
        >>> for i in range(11):
        ...     ops.node(i, 2.0 * i, 0.0)
        >>> ops.fix(0, 1, 1, 0); ops.fix(10, 0, 1, 0)
        >>> ops.geomTransf("Linear", 1)
        >>> for i in range(10):    # A (m2), E (Pa), I (m4); 5000 kg/m
        ...     ops.element("elasticBeamColumn", i, i, i + 1, 1.0, 3e10, 0.5, 1, "-mass", 5e3)
        >>> b = ModalBridge.from_opensees(list(range(11)), {"midspan": 5}, n_modes=2)
        >>> round(float(b.frequencies[0]), 2)      # exact: pi/(2 L^2) sqrt(EI/m) = 6.80 Hz
        6.8
        """
        from ._opensees import read_modes

        args = read_modes(path_nodes, response_nodes, n_modes, vertical=vertical,
                          length_unit=length_unit, force_unit=force_unit, static=static,
                          use_rotations=use_rotations, solver=solver)
        return cls(**args, damping_ratio=damping_ratio, rayleigh=rayleigh, path=path,
                   name=name)


# --------------------------------------------------------------------------- CSV tables
_PER_MODE = ("frequency_hz", "modal_mass_kg", "damping_ratio")
_KINDS = _PER_MODE + ("shape", "slope", "response", "static")
#: The columns besides mode_1 ... mode_n, and those each kind of row reads.
_COLUMNS = ("kind", "path", "point", "station_m", "static_m_per_N")
_MODES = "mode_1 ... mode_n"
_USES = {**dict.fromkeys(_PER_MODE, ("kind", _MODES)),
         "shape": ("kind", "path", "station_m", _MODES),
         "slope": ("kind", "path", "station_m", _MODES),
         "response": ("kind", "point", "station_m", _MODES),
         "static": ("kind", "path", "point", "station_m", "static_m_per_N")}


def _fmt(x) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else repr(float(x))


def _write_csv(path: Path, b: ModalBridge) -> None:
    n = b.n_modes
    modes = [f"mode_{j + 1}" for j in range(n)]
    with path.open("w", newline="", encoding="utf-8") as fh:
        fh.write(f"# {TABLE_FORMAT}: SI (m, kg, Hz); shapes upward positive, each mode's "
                 "peak over the paths 1; static rows: downward deflection at the point per "
                 "unit downward load at the path station (m/N)\n")
        w = csv.writer(fh)
        w.writerow(["kind", "path", "point", "station_m", "static_m_per_N"] + modes)
        for kind, values in zip(_PER_MODE, (b.frequencies, b.modal_mass, b.damping_ratio)):
            w.writerow([kind, "", "", "", ""] + [repr(float(v)) for v in values])
        for kind, arr in (("shape", b.shapes), ("slope", b.slopes)):
            for p, pname in enumerate(b.paths):
                for s, row in zip(b.stations, arr[p]):
                    w.writerow([kind, pname, "", repr(float(s)), ""]
                               + [repr(float(v)) for v in row])
        for key, row in b.response_points.items():
            w.writerow(["response", "", key, _fmt(b.response_stations.get(key)), ""]
                       + [repr(float(v)) for v in row])
        for key, arr in b.static_influence.items():
            for p, pname in enumerate(b.paths):
                for s, v in zip(b.stations, arr[p]):
                    w.writerow(["static", pname, key, repr(float(s)), repr(float(v))]
                               + [""] * n)


def _read_csv(file: Path) -> dict:
    def fail(line, msg):
        raise ValueError(f"{file}, line {line}: {msg}")

    with file.open(newline="", encoding="utf-8-sig") as fh:
        rows = [(i + 1, r) for i, r in enumerate(csv.reader(fh))
                if r and not r[0].lstrip().startswith("#") and any(c.strip() for c in r)]
    if not rows:
        raise ValueError(f"{file}: no header row (expected columns kind, station_m, mode_1...)")
    head_line, header = rows[0]
    header = [h.strip() for h in header]
    while header and not header[-1]:  # a spreadsheet's trailing commas
        header.pop()
    if "" in header:
        fail(head_line, f"column {header.index('') + 1} has no name; the header is {header}")
    col = {}
    for i, h in enumerate(header):
        if h in col:  # the dict kept the last: two modes read one column, silently
            fail(head_line, f"column {h!r} appears twice (columns {col[h] + 1} and {i + 1})")
        col[h] = i
    for need in ("kind", "station_m"):
        if need not in col:
            fail(head_line, f"missing column {need!r}; the header is {header}")
    modes_named = [h for h in header if h.startswith("mode_")]
    if not modes_named:
        fail(head_line, "no mode_1, mode_2... columns")
    # mode_j is column j of every per-mode row: a gap or another order would shift the
    # modes against each other (frequency of one, shape of another) without a trace
    want = [f"mode_{j + 1}" for j in range(len(modes_named))]
    if modes_named != want:
        fail(head_line, f"the mode columns must be mode_1 ... mode_{len(want)} in that order, "
             f"got {modes_named}")
    unknown = [h for h in header if h not in _COLUMNS and h not in want]
    if unknown:  # its values would be read by nothing
        fail(head_line, f"unknown column(s) {unknown}; a modal table has the columns "
             f"{', '.join(_COLUMNS)}, mode_1 ... mode_n")
    mode_cols = [col[h] for h in want]

    def number(line, text, what):
        try:
            v = float(text)
        except ValueError:
            fail(line, f"{what} must be a number, got {text!r}")
        if not math.isfinite(v):
            fail(line, f"{what} must be finite, got {text!r}")
        return v

    def cell(row, name):
        i = col.get(name)
        return row[i].strip() if i is not None and i < len(row) else ""

    per_mode, shapes, slopes, resp, resp_st, static = {}, {}, {}, {}, {}, {}
    path_order: list[str] = []
    for line, row in rows[1:]:
        kind = cell(row, "kind")
        if kind not in _KINDS:
            fail(line, f"kind must be one of {', '.join(_KINDS)}; got {kind!r}")
        # never drop a value silently: nothing past the header's columns, and nothing in a
        # column this kind of row does not use
        extra = [c.strip() for c in row[len(header):] if c.strip()]
        if extra:
            fail(line, f"{len(extra)} value(s) past the header's {len(header)} columns "
                 f"({', '.join(extra)}); the mode columns are {want}")
        uses = _USES[kind]
        unused = [(h, row[i].strip()) for h, i in col.items()
                  if h not in uses and not (h in want and _MODES in uses)
                  and i < len(row) and row[i].strip()]
        if unused:
            h, text = unused[0]
            fail(line, f"a {kind} row has {h} {text!r}, which it does not use (its columns: "
                 f"{', '.join(_USES[kind])}); leave that cell empty")
        station = cell(row, "station_m")
        if kind == "static":
            key, pname = cell(row, "point"), cell(row, "path") or "path 0"
            if not key:
                fail(line, "a static row needs its point's name (column 'point')")
            value = number(line, cell(row, "static_m_per_N"), "static_m_per_N")
            static.setdefault(key, {}).setdefault(pname, []).append(
                (number(line, station, "station_m"), value, line))
            continue
        texts = [row[i].strip() if i < len(row) else "" for i in mode_cols]
        values = [number(line, t, f"mode_{j + 1}") for j, t in enumerate(texts)]
        if kind in _PER_MODE:
            if kind in per_mode:
                fail(line, f"a second {kind} row")
            if kind != "damping_ratio":  # checked here for the line; damping by the bridge
                bad = [j for j, v in enumerate(values) if not v > 0]
                if bad:
                    what = "frequencies (Hz)" if kind == "frequency_hz" else "modal masses (kg)"
                    fail(line, f"{kind}: {what} must be > 0; mode_{bad[0] + 1} is "
                         f"{texts[bad[0]]!r}")
            per_mode[kind] = values
        elif kind in ("shape", "slope"):
            pname = cell(row, "path") or "path 0"
            if pname not in path_order:
                path_order.append(pname)
            (shapes if kind == "shape" else slopes).setdefault(pname, []).append(
                (number(line, station, "station_m"), values, line))
        else:
            key = cell(row, "point")
            if not key:
                fail(line, "a response row needs its point's name (column 'point')")
            if key in resp:
                fail(line, f"a second response row for {key!r}")
            resp[key] = values
            if station:
                resp_st[key] = number(line, station, "station_m")
    if "frequency_hz" not in per_mode:
        raise ValueError(f"{file}: no frequency_hz row")
    if not shapes:
        raise ValueError(f"{file}: no shape rows")

    def grid(table, pname, what):
        entries = table[pname]
        st = np.array([e[0] for e in entries])
        bad = np.flatnonzero(np.diff(st) <= 0)
        if bad.size:
            fail(entries[bad[0] + 1][2], f"{what} rows of path {pname!r} must have "
                 "increasing stations")
        return st, np.array([e[1] for e in entries]), entries

    def same_stations(entries, ref, what, ref_where, rule):
        """Fail unless ``entries`` (rows ``(station, values, line)``, of ``what``, e.g.
        "slope rows of path 'a'") have the stations of the shape rows ``ref``
        (``ref_where``: "its", "path 'a''s"), saying which rows are missing where."""
        st = np.array([e[0] for e in entries])
        rs = np.array([e[0] for e in ref])
        atol = 1e-9 * max(abs(rs[-1]), abs(st[-1]), 1.0)
        kind = what.split()[0]
        parts = [f"{ref_where} shape rows have none at station {e[0]!r} m (the {kind} row at "
                 f"line {e[2]})" for e in entries if np.min(np.abs(rs - e[0])) > atol]
        parts += [f"no {kind} row at station {e[0]!r} m ({ref_where} shape row at line {e[2]})"
                  for e in ref if np.min(np.abs(st - e[0])) > atol]
        if parts:
            more = f"; and {len(parts) - 3} more" if len(parts) > 3 else ""
            fail(entries[0][2], f"{what} have other stations than {ref_where} shape rows: "
                 + "; ".join(parts[:3]) + more + f"; {rule}")

    stations = None
    shape_arr, slope_arr = [], []
    for pname in path_order:
        for table, what in ((shapes, "shape"), (slopes, "slope")):
            if table is slopes and not slopes:
                continue
            if pname not in table:
                other = "shape" if what == "slope" else "slope"
                raise ValueError(f"{file}: path {pname!r} has {other} rows but no {what} rows")
        st, vals, entries = grid(shapes, pname, "shape")
        if stations is None:
            first = entries
            stations = st
            if st[0] != 0.0:  # the bridge's own check, here with the line
                fail(entries[0][2], f"the first shape row of path {pname!r} is at station "
                     f"{float(st[0])!r} m; stations must start at 0 (the span's first "
                     "support)")
        else:  # every path on the first one's stations
            same_stations(entries, first, f"shape rows of path {pname!r}",
                          f"path {path_order[0]!r}'s", "every path must share the stations")
        shape_arr.append(vals)
        if slopes:  # a path's slopes at its own shape rows' stations
            _, s_vals, s_entries = grid(slopes, pname, "slope")
            same_stations(s_entries, entries, f"slope rows of path {pname!r}", "its",
                          "a path's slope rows must have its shape rows' stations")
            slope_arr.append(s_vals)
    static_arr = {}
    for key, by_path in static.items():
        if key not in resp:  # before its stations: the name is what is wrong
            entries = next(iter(by_path.values()))
            fail(entries[0][2], f"static rows of point {key!r}, which has no response row; "
                 f"the response points are {list(resp) or 'none'} (a static row is the "
                 "FE static deflection at a response point)")
        unknown = [p for p in by_path if p not in path_order]
        if unknown:  # a path with static rows only: they were dropped
            entries = by_path[unknown[0]]
            fail(entries[0][2], f"static rows of {key!r} on path {unknown[0]!r}, which has no "
                 f"shape rows; the paths are {path_order}")
        rows_ = []
        for pname in path_order:
            if pname not in by_path:
                raise ValueError(f"{file}: static rows of {key!r} miss path {pname!r}")
            st, vals, entries = grid(by_path, pname, "static")
            same_stations(entries, first, f"static rows of {key!r} on path {pname!r}",
                          f"path {path_order[0]!r}'s",
                          "static rows must have the shape rows' stations")
            rows_.append(vals)
        static_arr[key] = np.array(rows_)
    return {"frequencies": per_mode["frequency_hz"], "stations": stations,
            "shapes": np.array(shape_arr), "slopes": np.array(slope_arr) if slopes else None,
            "modal_mass": per_mode.get("modal_mass_kg"),
            "damping_ratio": per_mode.get("damping_ratio", 0.0),
            "response_points": resp or None, "response_stations": resp_st or None,
            "static_influence": static_arr or None, "paths": path_order}


def _read_npz(file: Path) -> dict:
    with np.load(file, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    fmt = str(data.get("format", ""))
    if fmt != TABLE_FORMAT:
        raise ValueError(f"{file}: not a vbictl modal table (format {fmt!r}, expected "
                         f"{TABLE_FORMAT!r})")
    names = [str(k) for k in data["response_names"]]
    st = data["response_stations_m"]
    return {"frequencies": data["frequencies_hz"], "stations": data["stations_m"],
            "shapes": data["shapes"], "slopes": data["slopes"],
            "modal_mass": data["modal_mass_kg"], "damping_ratio": data["damping_ratio"],
            "response_points": dict(zip(names, data["response_shapes"])) or None,
            "response_stations": {k: float(v) for k, v in zip(names, st) if np.isfinite(v)}
            or None,
            "static_influence": dict(zip([str(k) for k in data["static_names"]],
                                         data["static_influence_m_per_N"])) or None,
            "paths": [str(p) for p in data["paths"]]}
