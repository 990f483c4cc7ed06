"""The fixed-step crossing engine: classical 4th-order Runge-Kutta, batched over parameter sets.

Private: :mod:`vbictl.simulate` builds the tables and wraps the results.

The equations (DESIGN.md 2), for each member ``b`` of the batch, with state
``y = [q, q_dot, x_v]`` (bridge modal displacements and velocities, vehicle
states) and, at each axle ``i``, the shape values ``Phi[i, j] = phi_j(s_i)``::

    zc     = r + Phi q                                  contact elevation
    zc_dot = v (r' + Phi' q) + Phi q_dot                its rate (with the convective v phi' q)
    f      = Cf x_v + Dfz zc + Dfzd zc_dot              dynamic road force (upward)
    M q'' + C q' + K q = Phi^T (f - W)                  W: static axle loads
    x_v'   = Av x_v + Bz zc + Bzd zc_dot

The independent variable is the front-axle position ``x``, shared by the whole
batch (so the tables of shape values and of the profile are shared too); each
member steps in time with ``dt_b = h / v_b``. The caller puts grid nodes on
every breakpoint -- profile samples under each axle, span entry and exit -- so
that within a step every input is smooth and RK4 keeps its 4th order.

Stage tables have a leading axis of 3: the start of the step (right limit),
its middle and its end (left limit).

Two backends run this arithmetic (``run(..., backend=)``): the numpy loop
below, vectorised over the batch (one Python-level RK4 step per grid step),
and the numba kernels of :mod:`vbictl._engine_numba` (optional dependency),
which agree with it to rounding; ``docs/performance.md`` has the design and
the measurements.

The import circle with :mod:`vbictl._engine_numba` (and its background compiler
:mod:`vbictl._jit`) is deliberate: numba is optional, so :func:`run` imports the kernels
only when they are chosen, and the kernels take the problem type, the vehicle block and
the record layout from here rather than keep second copies.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._backend import resolve_backend
from ._crossing import contact_kinematics


@dataclass
class EngineProblem:
    """Everything the engine needs, as arrays (``B`` members, ``S`` steps)."""

    h: np.ndarray          # (S,) position steps (m)
    phi: np.ndarray        # (3, S, na, n) mode shapes at the axles
    dphi: np.ndarray       # (3, S, na, n) their slopes d phi / ds
    r: np.ndarray | None   # (3, S, Bp, na) profile elevation at the axles, Bp in {1, B}
    g: np.ndarray | None   # (3, S, Bp, na) profile slope at the axles (None: from road)
    phi_out: np.ndarray    # (n_out, n) shapes at the output points
    M: np.ndarray          # (B, n)
    C: np.ndarray          # (B, n)
    K: np.ndarray          # (B, n)
    speed: np.ndarray      # (B,)
    vehicle: np.ndarray    # (B, nv + na, nv + 2 na): [x_v'; f] = vehicle @ [x_v; zc; zc_dot]
    accel: np.ndarray      # (B, n_acc, nv + 2 na): body accelerations
    W: np.ndarray          # (B, na) static axle loads (N)
    y0: np.ndarray         # (B, 2 n + nv)
    #: each member's road as samples (:class:`vbictl._crossing.RoadSamples`), which the
    #: generated kernels interpolate themselves; ``r`` and ``g`` are then made from it
    #: when another kernel asks (:meth:`tables`)
    road: object = None

    def tables(self) -> tuple[np.ndarray, np.ndarray]:
        """``(r, g)``, made from :attr:`road` on the first call that needs them."""
        if self.r is None:
            self.r, self.g = self.road.tables()
        return self.r, self.g


def _stage(P: EngineProblem, y, stage: int, k: int):
    """Derivative dy/dt at one stage point, plus the signals worth recording."""
    n = P.M.shape[1]
    na = P.W.shape[1]
    q, qd, xv = y[:, :n], y[:, n:2 * n], y[:, 2 * n:]
    phi, dphi = P.phi[stage, k], P.dphi[stage, k]
    r, g = P.tables()
    zc, zcd = contact_kinematics(r[stage, k], g[stage, k], phi, dphi, q, qd,
                                 P.speed[:, None])
    u = np.concatenate([xv, zc, zcd], axis=1)
    vf = np.einsum("bij,bj->bi", P.vehicle, u)
    dxv, f = vf[:, :-na], vf[:, -na:]
    modal_force = (f - P.W) @ phi
    qdd = (modal_force - P.C * qd - P.K * q) / P.M
    return np.concatenate([qd, qdd, dxv], axis=1), u, f


def run(P: EngineProblem, *, record: str = "full", window=None, backend: str = "auto"):
    """Integrate the batch across the grid.

    Parameters
    ----------
    P : EngineProblem
    record : {"full", "summary"}
        ``"full"`` keeps every node's state and signals (arrays with a leading
        node axis of length ``S + 1``); ``"summary"`` keeps running extremes only:
        of the signals at the nodes as right limits (``contact_max``...), and of
        the contact force and acceleration as left limits at nodes 1 to S
        (``contact_left_max``, ``contact_left_min``, ``accel_left_abs_max``).
    window : ndarray of bool, shape (S + 1,), optional
        Nodes counted by the windowed deflection extremes (summary mode).
    backend : {"auto", "numpy", "numba"}
        ``"numba"``: the compiled kernel of :mod:`vbictl._engine_numba` for the
        layout, compiled now if it is not yet (an ``ImportError`` if numba is not
        installed); ``"numpy"``: the vectorised pure-numpy loop below; ``"auto"``:
        a compiled kernel if numba is importable and one is ready, or worth
        compiling for this call, else numpy (:func:`vbictl._engine_numba.run_auto`).
        All run the same arithmetic and agree to rounding (~1e-14 of the peaks).
    """
    if record not in ("full", "summary"):
        raise ValueError(f"record must be 'full' or 'summary', got {record!r}")
    full = record == "full"
    if resolve_backend(backend) == "numba":
        from . import _engine_numba

        n, na = P.M.shape[1], P.W.shape[1]
        if backend == "auto":
            out = _engine_numba.run_auto(P, full, window)
        elif not full and _engine_numba.written_out(n, P.y0.shape[1] - 2 * n, na):
            out = _engine_numba.run_special(P, window)
        elif not full and _engine_numba.lanes_fit(n, na):
            out = _engine_numba.run_lanes(P, window)
        else:
            out = _engine_numba.run_kernel(P, full, window)
        if out is not None:
            if full:
                out["accel"] = np.einsum("bij,kbj->kbi", P.accel, out["u"])
            return out
    return _run_numpy(P, record, window)


#: The running extremes a summary run keeps per member: name, what its rows are (the
#: output points, the axles or the acceleration rows) and the value it starts from, in
#: the order the numba kernels take them.
SUMMARY_EXTREMES = (
    ("w_max", "point", -np.inf), ("w_min", "point", np.inf),
    ("w_max_window", "point", -np.inf), ("w_min_window", "point", np.inf),
    ("contact_max", "axle", -np.inf), ("contact_min", "axle", np.inf),
    ("accel_abs_max", "accel", 0.0),
    ("contact_left_max", "axle", -np.inf), ("contact_left_min", "axle", np.inf),
    ("accel_left_abs_max", "accel", 0.0),
)


def summary_extremes(P: EngineProblem, members: int, rows_first: bool = False) -> dict:
    """Fresh :data:`SUMMARY_EXTREMES` arrays, ``(members, rows)`` or ``(rows, members)``."""
    rows = {"point": P.phi_out.shape[0], "axle": P.W.shape[1], "accel": P.accel.shape[1]}
    return {name: np.full((rows[kind], members) if rows_first else (members, rows[kind]), start)
            for name, kind, start in SUMMARY_EXTREMES}


def _run_numpy(P: EngineProblem, record: str, window):
    """The pure-numpy engine: one vectorised RK4 step over the batch per grid step."""
    S = P.h.size
    B = P.M.shape[0]
    y = P.y0.astype(float).copy()
    dt = P.h[:, None, None] / P.speed[None, :, None]  # (S, B, 1)
    full = record == "full"
    if full:
        ys = np.empty((S + 1,) + y.shape)
        us = np.empty((S + 1, B, P.vehicle.shape[2]))
        fs = np.empty((S + 1, B, P.W.shape[1]))
    else:
        summary = summary_extremes(P, B)

    def note_left(u, f):
        # Left limits at the step's end node: the profile slope (so the damper
        # force) jumps at samples, and the nodes sit on the samples.
        contact = P.W - f
        np.maximum(summary["contact_left_max"], contact, out=summary["contact_left_max"])
        np.minimum(summary["contact_left_min"], contact, out=summary["contact_left_min"])
        acc = np.abs(np.einsum("bij,bj->bi", P.accel, u))
        np.maximum(summary["accel_left_abs_max"], acc, out=summary["accel_left_abs_max"])

    def note(k, y, u, f):
        if full:
            ys[k], us[k], fs[k] = y, u, f
            return
        w = y[:, :P.M.shape[1]] @ P.phi_out.T
        np.maximum(summary["w_max"], w, out=summary["w_max"])
        np.minimum(summary["w_min"], w, out=summary["w_min"])
        if window is None or window[k]:
            # signed: the DAF's sense (down, up or either) is chosen from them
            np.maximum(summary["w_max_window"], w, out=summary["w_max_window"])
            np.minimum(summary["w_min_window"], w, out=summary["w_min_window"])
        contact = P.W - f
        np.maximum(summary["contact_max"], contact, out=summary["contact_max"])
        np.minimum(summary["contact_min"], contact, out=summary["contact_min"])
        acc = np.abs(np.einsum("bij,bj->bi", P.accel, u))
        np.maximum(summary["accel_abs_max"], acc, out=summary["accel_abs_max"])

    for k in range(S):
        h = dt[k]
        k1, u, f = _stage(P, y, 0, k)
        note(k, y, u, f)
        k2 = _stage(P, y + 0.5 * h * k1, 1, k)[0]
        k3 = _stage(P, y + 0.5 * h * k2, 1, k)[0]
        k4 = _stage(P, y + h * k3, 2, k)[0]
        y = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not full:
            note_left(*_stage(P, y, 2, k)[1:])
    _, u, f = _stage(P, y, 2, S - 1)
    note(S, y, u, f)
    if full:
        acc = np.einsum("bij,kbj->kbi", P.accel, us)
        return {"y": ys, "u": us, "f": fs, "accel": acc}
    summary["final_state"] = y
    return summary


def vehicle_block(lm) -> tuple[np.ndarray, np.ndarray]:
    """``(vehicle, accel)`` engine matrices of a :class:`~vbictl.vehicles.LinearVehicleModel`."""
    # concatenate, not np.block: this runs once per member of a batch, and np.block's
    # checks cost ten times the copy for these small matrices
    vehicle = np.concatenate([np.concatenate([lm.A, lm.Bz, lm.Bzd], axis=1),
                              np.concatenate([lm.Cf, lm.Dfz, lm.Dfzd], axis=1)], axis=0)
    accel = np.concatenate([lm.Ca, lm.Daz, lm.Dazd], axis=1)
    return vehicle, accel


def system_matrix(M, C, K, vehicle, speed, phi, dphi) -> np.ndarray:
    """The coupled state matrix ``A`` at one frozen position, for one member or a batch.

    ``phi``, ``dphi`` are ``(na, n)`` shape values at the axles; ``vehicle`` is
    the ``(nv + na, nv + 2 na)`` block of :func:`vehicle_block`. ``dy/dt = A y``
    for a flat road and no gravity -- the homogeneous part of :func:`_stage`.
    ``M``, ``C``, ``K`` (``(..., n)``), ``vehicle``, ``speed`` and ``phi``, ``dphi``
    (``(..., na, n)``, e.g. every stage point of a grid) may carry leading batch
    dimensions that broadcast; ``A`` then has them too.
    """
    na, n = phi.shape[-2:]
    nv = vehicle.shape[-2] - na
    nx = 2 * n + nv
    batch = np.broadcast_shapes(np.shape(M)[:-1], vehicle.shape[:-2], np.shape(speed),
                                phi.shape[:-2])
    speed = np.asarray(speed, dtype=float)[..., None, None]
    T = np.zeros(batch + (nv + 2 * na, nx))  # y -> [x_v; zc; zc_dot]
    T[..., :nv, 2 * n:] = np.eye(nv)
    T[..., nv:nv + na, :n] = phi
    T[..., nv + na:, :n] = speed * dphi
    T[..., nv + na:, n:2 * n] = phi
    VT = vehicle @ T
    M, C, K = (np.asarray(a, dtype=float)[..., :, None] for a in (M, C, K))
    eye = np.eye(n)
    A = np.zeros(batch + (nx, nx))
    A[..., :n, n:2 * n] = eye
    A[..., n:2 * n, :] = (np.swapaxes(phi, -1, -2) @ VT[..., nv:, :]) / M
    A[..., n:2 * n, :n] -= eye * (K / M)
    A[..., n:2 * n, n:2 * n] -= eye * (C / M)
    A[..., 2 * n:, :] = VT[..., :nv, :]
    return A
