"""DAF and IM definitions: static references, DAF windows and senses, ``AASHTO_IM``.

One place for what a dynamic amplification factor *means* (DESIGN.md 2): the static
reference it divides by (``"model"``: the same model loaded quasi-statically, so a crawl
gives 1; ``"beam"``: the elastic beam, ``W L^3 / 48 EI`` for one load at midspan), the
window its peak is taken over, the sense of that peak, and the code value it is compared
with. :class:`~vbictl.CrossingResponse`, :func:`~vbictl.batch_crossings`, the studies,
the remedies and :func:`~vbictl.assess` all measure with these.

In the analysis layer, below simulation: it knows the models and the axles' layout,
and runs nothing.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal, get_args

import numpy as np

from . import _validation as check
from ._crossing import axle_layout
from .bridges import STATIC_CONVENTIONS, StaticConvention

if TYPE_CHECKING:
    from .bridges import Bridge
    from .vehicles import Vehicle

__all__ = ["AASHTO_DAF", "AASHTO_IM", "DAF_SENSES", "DAF_WINDOWS", "static_reference"]

#: AASHTO LRFD dynamic load allowance for all components but deck joints and fatigue
#: (Table 3.6.2.1-1): 33 %.
AASHTO_IM = 0.33
#: ``1 + AASHTO_IM``: the default DAF target of the remedies and the assessment.
AASHTO_DAF = 1.0 + AASHTO_IM


#: Named DAF windows: the front axle's span coordinate from and to these fractions of the
#: span. The study notes' text takes the peak "from on-bridge to 5 % after midspan"
#: (0.55 L); their stored results used about 0.9 L and their later scripts 0.5 L (as found
#: by re-running them); "notes" keeps its first meaning, the text's.
DAF_WINDOWS = {"span": (0.0, 1.0), "notes-0.55L": (0.0, 0.55), "notes-0.9L": (0.0, 0.9),
               "notes-0.5L": (0.0, 0.5), "notes": (0.0, 0.55)}


#: The senses of a DAF's peak (see :meth:`vbictl.CrossingResponse.daf`).
DafSense = Literal["down", "up", "abs"]
DAF_SENSES: tuple[str, ...] = get_args(DafSense)


def _check_point(point, n, named=True):
    """``point``: an output point index (no negative wrap-around) or, if ``named``, "all" or
    "max"."""
    if named and isinstance(point, str) and point in ("all", "max"):
        return point
    if (isinstance(point, bool) or not isinstance(point, (int, np.integer))
            or not 0 <= point < n):
        raise ValueError(f"point must be an output point index, 0 to {n - 1}"
                         + (", 'all' or 'max'" if named else "") + f"; got {point!r}")
    return int(point)


def _sensed_peak(w_max, w_min, sense):
    """The peak deflection in ``sense`` from the signed extremes (arrays broadcast)."""
    if sense == "down":
        return -np.asarray(w_min)
    if sense == "up":
        return np.asarray(w_max)
    return np.maximum(w_max, -np.asarray(w_min))


def _static_numbers(static, n_out) -> np.ndarray:
    """A static reference given as numbers: one for all output points or one each (m, > 0)."""
    if isinstance(static, bool) or not isinstance(static, (int, float, np.integer, np.floating,
                                                           list, tuple, np.ndarray)):
        raise TypeError("static must be 'model', 'beam', a static deflection (m; one, or one "
                        "per output point) or a quasi-static CrossingResponse; got "
                        f"{type(static).__name__}")
    value = np.atleast_1d(check.finite_array("static", static)).ravel()
    if value.size not in (1, n_out):
        raise ValueError(f"static must be one number or {n_out} (one per output point), got "
                         f"{value.size}")
    if np.any(value <= 0):
        raise ValueError(f"static deflections must be > 0 (magnitudes, m), got {value.tolist()}")
    return np.broadcast_to(value, (n_out,))


def _window_mask(s, window, length) -> np.ndarray:
    if window is None:
        return np.ones(np.shape(s), dtype=bool)
    if isinstance(window, str):
        if window not in DAF_WINDOWS:
            raise ValueError(f"window must be None, (s_start, s_end) in m or one of "
                             f"{', '.join(map(repr, DAF_WINDOWS))}; got {window!r}")
        lo, hi = DAF_WINDOWS[window]
        window = (lo * length, hi * length)
    lo, hi = (check.real("window[0]", window[0]), check.real("window[1]", window[1]))
    if hi < lo:
        raise ValueError(f"window must be (start, end) with start <= end, got {window!r}")
    return (s >= lo - 1e-9) & (s <= hi + 1e-9)


def _nonzero_static(value, at, bridge):
    """A static reference that can divide: an output point on a support has none (every
    mode shape vanishes there, to rounding: sin(pi) is 1e-16, not 0)."""
    value = np.asarray(value, dtype=float)
    at = np.atleast_1d(np.asarray(at))
    still = np.max(np.abs(np.atleast_2d(bridge.output_shapes(at))), axis=-1) <= 1e-9
    bad = np.atleast_2d(value <= 0).any(axis=0) | still  # per output point (the last axis)
    if bad.any():
        where = at[int(np.argmax(bad))]
        where = f"{where:g} m" if at.dtype.kind in "iuf" else repr(str(where))
        raise ValueError(f"output point {where} has no static deflection (a support?): a "
                         "DAF there is undefined; choose output_points inside a span")
    return value


def static_reference(bridge: Bridge, vehicle: Vehicle, static: StaticConvention,
                     at: float) -> float:
    """Largest static deflection magnitude (m) at span station ``at`` as the vehicle's
    axle loads move across, by the ``"model"`` or ``"beam"`` convention.

    Parameters
    ----------
    bridge : Bridge
    vehicle : Vehicle
    static : {"model", "beam"}
        See :meth:`vbictl.CrossingResponse.static_displacement`.
    at : float
        Span station (m).

    Examples
    --------
    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam(10.0, 1e8, 1e3)
    >>> round(static_reference(b, vb.MovingForce(1e4), "beam", 5.0) * 1e3, 4)  # P L^3/48 EI
    2.0833
    """
    check.choice("static", static, STATIC_CONVENTIONS)
    s = _static_positions(bridge.length, axle_layout(vehicle), bridge.output_station(at))
    w = np.sum(vehicle.linear_model().static_load * bridge.influence(s, at, static=static),
               axis=1)
    return float(np.max(np.abs(w)))


def _static_positions(length, axles, at) -> np.ndarray:
    """Axle span stations ``(P, na)`` over which the static maximum is sought: the
    reference point every L/4000 until the last axle leaves (finer for long vehicle
    groups), plus each axle exactly at station ``at``, where a single load's influence
    line peaks (``None``: an output point with no station, the grid alone)."""
    off, rho = axles
    reach = float(np.max((length + off) / rho))
    count = max(4001, int(np.ceil(4000 * reach / length)) + 1)
    x = np.linspace(0, reach, count)
    if at is not None:
        x = np.concatenate([x, (at + off) / rho])
    return rho * x[:, None] - off


def _static_references(bridges, vehicles, loads, K, static, pts) -> np.ndarray:
    """``(B, n_out)`` static references of a batch sharing its geometry.

    With ``"model"`` the influence is ``sum_j phi_j(s) phi_j(at) / K_j`` and the
    shapes are shared: for each distinct row of modal stiffnesses (one, when the
    batch shares its bridge) a unit load on each axle has one influence line, and a
    member's static deflection is its axle loads times those lines -- ``n_axles``
    products a position, not ``n_axles x n_modes``. ``"beam"`` asks each bridge for
    its own elastic solution.
    """
    if static == "beam":
        return np.array([[static_reference(b, v, static, p) for p in pts]
                         for b, v in zip(bridges, vehicles)])
    ref_b, axles = bridges[0], axle_layout(vehicles[0])
    stiffness, which = np.unique(K, axis=0, return_inverse=True)
    which = which.reshape(-1)
    groups = [np.flatnonzero(which == u) for u in range(stiffness.shape[0])]
    out = np.empty((len(bridges), len(pts)))
    for k, at in enumerate(pts):
        s = _static_positions(ref_b.length, axles, ref_b.output_station(at))
        shapes = ref_b.mode_shapes(s) * ref_b.output_shapes(at)  # (P, na, n)
        lines = shapes @ (1.0 / stiffness).T  # (P, na, U): a unit load on each axle
        for u, members in enumerate(groups):
            line = lines[:, :, u]
            if line.shape[1] == 1:  # one axle: the peak of its one line, scaled
                out[members, k] = np.abs(loads[members, 0]) * np.max(np.abs(line))
                continue
            # w[b, p] = sum_a loads[b, a] line[p, a]: blocks of members small enough for
            # the (members, positions) block to stay in cache
            step = max(1, 2 ** 18 // line.shape[0])
            for b0 in range(0, members.size, step):
                rows = members[b0:b0 + step]
                out[rows, k] = np.max(np.abs(loads[rows] @ line.T), axis=1)
    return out
