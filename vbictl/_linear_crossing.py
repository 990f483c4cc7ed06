"""A crossing as an affine map of the profile's samples: the engine's RK4 step as matrices.

Private, in the simulation layer. For a linear vehicle on a linear bridge every
signal of a crossing -- the deflection at an output point, the contact force at
each node -- is an affine function of the profile's elevation samples ``z``:
``y(z) = y(0) + R z``. :class:`CrossingOperator` holds that map for one bridge,
vehicle and speed on one profile's station grid, so that an optimiser can ask
for rows of ``R`` (:meth:`CrossingOperator.rows`) and for the response to any
elevations on the same stations (:meth:`CrossingOperator.response`) without
simulating a unit bump per station.

It runs the arithmetic of :mod:`vbictl._engine` exactly, in another form: on the
same grid (a node at every profile sample under each axle, span entry and exit)
each classical RK4 step of the linear system ``dy/dt = F(x) y + G(x) [r; g] + c``
is the affine map ``y+ = A y + sum_s H_s w_s + e``, with ``w_s`` the profile
elevation and slope at the axles at the step's three stage points -- themselves
linear in two neighbouring samples (first-order hold). Rows come from the
adjoint (backward) sweep ``lambda <- A^T lambda``, all requested rows at once,
at the cost of one sweep whatever the number of stations. ``tests/test_remedies.py``
checks the forward map against :func:`vbictl.crossing_response` to rounding and
the rows against finite unit bumps.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

from . import _engine
from ._crossing import (
    axle_layout,
    check_coverage,
    check_models,
    check_start,
    geometry,
    start_vector,
    travel_end,
)
from .metrics import _window_mask
from .simulate import _resolve_dt

__all__ = ["CrossingOperator"]


def _interpolation(profile, stations):
    """``(j, alpha)``: station ``p`` lies ``alpha`` of the way from sample ``j`` to ``j + 1``
    (the interval :meth:`Profile.elevation_at` and :meth:`Profile.slope_at` choose)."""
    u = (np.asarray(stations, dtype=float) - profile.start) / profile.dx
    j = np.clip(np.floor(u).astype(int), 0, len(profile) - 2)
    return j, u - j


class CrossingOperator:
    """The crossing of ``vehicle`` over ``bridge`` at ``speed``, affine in the profile samples.

    Parameters
    ----------
    bridge, vehicle, profile, speed, bridge_start, until, dt, output_points, start
        As in :func:`vbictl.crossing_response`; ``profile`` fixes the stations
        (its elevations are only the default of :meth:`response`). Every start
        (:func:`vbictl.start_state`) is affine in the samples too.

    Attributes
    ----------
    x : numpy.ndarray
        Front-axle station of each node (m), ``S + 1`` of them.
    n_samples : int
        Number of profile samples (columns of the rows).
    """

    def __init__(self, bridge, vehicle, profile, speed, *, bridge_start=0.0, until="exit",
                 dt=None, output_points=None, start="slope"):
        check_models(bridge, vehicle)
        self.bridge, self.vehicle, self.profile = bridge, vehicle, profile
        self.speed = float(speed)
        self.bridge_start = float(bridge_start)
        x_end = travel_end(bridge, vehicle, self.speed, self.bridge_start, None, until, profile)
        check_coverage(profile, axle_layout(vehicle), x_end)
        dt = _resolve_dt(bridge, vehicle, self.speed, dt)
        x, xs, axles, phi, dphi, pts = geometry(bridge, vehicle, profile, self.bridge_start,
                                                  x_end, self.speed * dt, output_points)
        self.x, self.output_points = x, pts
        self.n_samples = len(profile)
        n = bridge.n_modes
        lm = vehicle.linear_model()
        block, _ = _engine.vehicle_block(lm)
        nv, na = lm.A.shape[0], lm.static_load.size
        self._n, self._nv, self._na = n, nv, na
        self._W = lm.static_load
        self._phi_out = bridge.output_shapes(pts)
        v = self.speed
        M, C, K = bridge.modal_mass, bridge.modal_damping, bridge.modal_stiffness
        # F at every stage point (3, S, nx, nx): the homogeneous part, as the engine's
        # system_matrix; G (3, S, nx, 2 na): the derivative's response to [r; g] at the axles
        F = _engine.system_matrix(M, C, K, block, v, phi, dphi)
        nx = 2 * n + nv
        Vz, Vzd = block[:, nv:nv + na], block[:, nv + na:]
        G = np.zeros(F.shape[:2] + (nx, 2 * na))
        G[..., 2 * n:, :na] = Vz[:nv]
        G[..., 2 * n:, na:] = v * Vzd[:nv]
        # modal accelerations: phi^T (f - W) / M, f = Vz r + v Vzd g at a flat bridge state
        G[..., n:2 * n, :na] = np.einsum("skan,ab->sknb", phi, Vz[nv:]) / M[:, None]
        G[..., n:2 * n, na:] = v * np.einsum("skan,ab->sknb", phi, Vzd[nv:]) / M[:, None]
        c = np.zeros(F.shape[:2] + (nx,))
        c[..., n:2 * n] = -np.einsum("skan,a->skn", phi, self._W) / M
        self._A, self._H, self._e = _rk4_maps(F, G, c, np.diff(x) / v)
        # the stage points' samples and weights: w = [r; g] = sum over (j, j + 1)
        off, rho = axles
        stations = rho * xs[..., None] - off  # (3, S, na)
        self._j, alpha = _interpolation(profile, stations)
        scale = rho / profile.dx
        # weights of samples j and j + 1 in r (first-order hold) and g (rho times the slope)
        self._wr = np.stack([1.0 - alpha, alpha], axis=-1)          # (3, S, na, 2)
        self._wg = np.stack([-np.broadcast_to(scale, alpha.shape),
                             np.broadcast_to(scale, alpha.shape)], axis=-1)
        # the same as one sparse map: rows (step, stage, [r; g] channel) -> samples
        S_ = x.size - 1
        row = ((np.arange(S_)[:, None, None] * 3 + np.arange(3)[None, :, None]) * 2 * na
               + np.arange(2 * na)[None, None, :])                  # (S, 3, 2 na)
        cols = np.concatenate([self._j, self._j], axis=-1).transpose(1, 0, 2)  # (S, 3, 2 na)
        wts = np.concatenate([self._wr, self._wg], axis=2).transpose(1, 0, 2, 3)
        self._L = sparse.csr_matrix(
            (wts.ravel(), (np.repeat(row.ravel(), 2),
                           (cols[..., None] + np.array([0, 1])).ravel())),
            shape=(S_ * 3 * 2 * na, self.n_samples))
        # outputs at the nodes: the contact force f = Vf [x_v; zc; zc_dot]
        self._Vf = block[nv:]
        self._phi_end, self._dphi_end = phi[2], dphi[2]
        self._phi_start, self._dphi_start = phi[0], dphi[0]
        # the start state is linear in the samples under the axles at x = 0 (columns on demand)
        self._y0_cols = None
        self._scan = self._from_start = None
        how = check_start(start)
        self._y0_of = lambda z: start_vector(bridge, vehicle, _with(profile, z), v,
                                             self.bridge_start, None, how)

    # -- stage inputs ------------------------------------------------------------
    def _stage_inputs(self, z):
        """``(3, S, 2 na)``: ``[r; g]`` at every stage point for elevations ``z``."""
        S = self._A.shape[0]
        return (self._L @ z).reshape(S, 3, -1).transpose(1, 0, 2)

    def _start_columns(self):
        """``(nx, k)`` start-state columns and their sample indices: the samples of the
        interval under each axle at the start that the start state depends on (its
        elevation, and with ``start="slope"`` its slope; none for a given state)."""
        if self._y0_cols is None:
            off, rho = axle_layout(self.vehicle)
            j, _ = _interpolation(self.profile, -off)
            samples = np.unique(np.concatenate([j, j + 1]))
            zero = self._y0_of(np.zeros(self.n_samples))
            cols = []
            for s in samples:
                e = np.zeros(self.n_samples)
                e[s] = 1.0
                cols.append(self._y0_of(e) - zero)
            cols = np.array(cols).reshape(samples.size, -1).T
            used = np.any(cols != 0, axis=0)
            self._y0_cols = (cols[:, used], samples[used])
        return self._y0_cols

    def start_samples(self) -> np.ndarray:
        """Indices of the samples the start state depends on (see :meth:`_start_columns`)."""
        return self._start_columns()[1]

    # -- forward -------------------------------------------------------------------
    def response(self, z=None) -> dict:
        """The crossing's signals for elevations ``z`` (default the profile's own).

        Returns
        -------
        dict
            ``deflection`` ``(S + 1, n_out)`` (m, upward); ``contact_force`` and
            ``contact_force_left`` ``(S + 1, na)`` (N, compressive), the right and
            left limits at each node (row 0's left limit repeats its right limit).
        """
        z = self.profile.elevation if z is None else np.asarray(z, dtype=float)
        w = self._stage_inputs(z)                                   # (3, S, 2na)
        u = np.einsum("skab,skb->ka", self._H, w) + self._e         # (S, nx)
        y = self._states(self._y0_of(z), u)
        n = self._n
        right = np.concatenate([w[0], w[2][-1:]])
        phi_r = np.concatenate([self._phi_start, self._phi_end[-1:]])
        dphi_r = np.concatenate([self._dphi_start, self._dphi_end[-1:]])
        contact = self._W - self._force(y, right, phi_r, dphi_r)
        left = self._W - self._force(y[1:], w[2], self._phi_end, self._dphi_end)
        return {"deflection": y[:, :n] @ self._phi_out.T, "contact_force": contact,
                "contact_force_left": np.concatenate([contact[:1], left])}

    def _states(self, y0, u):
        """``y[k]`` of ``y[k+1] = A[k] y[k] + u[k]`` for every node: a prefix scan of the
        affine steps (Hillis-Steele: log2(S) batched products instead of S small ones)."""
        S, nx = u.shape
        if self._scan is None:
            # the products of 1, 2, 4 ... consecutive steps, shared by every response
            levels, P, off = [], self._A.copy(), 1
            while off < S:
                levels.append(P)
                nxt = P.copy()
                nxt[off:] = P[off:] @ P[:-off]
                P, off = nxt, 2 * off
            self._scan = levels
        b = u.copy()
        off = 1
        for P in self._scan:
            # b[k] <- P[k] b[k - off] + b[k]: step k now carries everything from k - 2 off + 1
            b[off:] += np.einsum("kij,kj->ki", P[off:], b[:-off])
            off *= 2
        # b[k] is now the state after step k from a zero start; add the start's own evolution
        y = np.empty((S + 1, nx))
        y[0] = y0
        y[1:] = b + np.einsum("kij,j->ki", self._prefix(), y0)
        return y

    def _prefix(self):
        """``A[k] ... A[0]`` for every step (the start state's map to each node)."""
        if self._from_start is None:
            S = self._A.shape[0]
            P, off = self._A.copy(), 1
            while off < S:
                nxt = P.copy()
                nxt[off:] = P[off:] @ P[:-off]
                P, off = nxt, 2 * off
            self._from_start = P
        return self._from_start

    def _force(self, y, w, phi, dphi):
        n, na = self._n, self._na
        q, qd, xv = y[:, :n], y[:, n:2 * n], y[:, 2 * n:]
        zc = w[:, :na] + np.einsum("san,sn->sa", phi, q)
        zcd = self.speed * (w[:, na:] + np.einsum("san,sn->sa", dphi, q)) + np.einsum(
            "san,sn->sa", phi, qd)
        return np.concatenate([xv, zc, zcd], axis=1) @ self._Vf.T

    # -- adjoint rows ----------------------------------------------------------------
    def rows(self, deflection=(), contact=(), contact_left=()) -> np.ndarray:
        """Rows of ``R``: the derivative of each requested signal with respect to ``z``.

        Parameters
        ----------
        deflection : sequence of (node, point)
        contact, contact_left : sequence of (node, axle)
            Right and left limits of the contact force (``contact_left`` needs node >= 1).

        Returns
        -------
        numpy.ndarray
            ``(len(deflection) + len(contact) + len(contact_left), n_samples)``, in that
            order; the signal's change per metre of elevation at each sample.
        """
        n, nv, na = self._n, self._nv, self._na
        nx = 2 * n + nv
        S = self._A.shape[0]
        reqs = ([(int(k), "d", int(p)) for k, p in deflection]
                + [(int(k), "c", int(a)) for k, a in contact]
                + [(int(k), "l", int(a)) for k, a in contact_left])
        m = len(reqs)
        out = np.zeros((m, self.n_samples))
        if m == 0:
            return out
        lam = np.zeros((m, nx))
        # seeds: the state part enters at the node, the direct part (the contact force's
        # dependence on the road at the stage) is scattered at once
        start = {}
        for i, (k, kind, idx) in enumerate(reqs):
            if kind == "d":
                c = np.zeros(nx)
                c[:n] = self._phi_out[idx]
                start.setdefault(k, []).append((i, c))
                continue
            if kind == "l" and k < 1:
                raise ValueError("contact_left needs node >= 1")
            stage, step = (2, k - 1) if kind == "l" else ((0, k) if k < S else (2, S - 1))
            phi = (self._phi_end if stage == 2 else self._phi_start)[step]
            dphi = (self._dphi_end if stage == 2 else self._dphi_start)[step]
            T = np.zeros((nv + 2 * na, nx))
            T[:nv, 2 * n:] = np.eye(nv)
            T[nv:nv + na, :n] = phi
            T[nv + na:, :n] = self.speed * dphi
            T[nv + na:, n:2 * n] = phi
            row = -self._Vf[idx]                       # N = W - f
            start.setdefault(k, []).append((i, row @ T))
            direct = np.concatenate([row[nv:nv + na], self.speed * row[nv + na:]])
            self._scatter(out[i:i + 1], direct[None], stage, step)
        A = self._A
        # per step, the three stages' input maps side by side: (S, nx, 3 * 2 na)
        H = self._H.transpose(1, 2, 0, 3).reshape(S, nx, -1)
        coef = np.empty((S, m, H.shape[2]))
        for k in range(S, 0, -1):
            for i, c in start.get(k, ()):
                lam[i] += c
            step = k - 1
            coef[step] = lam @ H[step]
            lam = lam @ A[step]
        # every step's coefficients of [r; g] at the stages, mapped to the samples at once
        out += (self._L.T @ coef.transpose(0, 2, 1).reshape(-1, m)).T
        for i, c in start.get(0, ()):
            lam[i] += c
        cols, samples = self._start_columns()
        out[:, samples] += lam @ cols
        return out

    def _scatter(self, out, coef, s, step):
        """Add ``coef`` (rows x 2 na, per unit ``[r; g]`` at stage ``s`` of ``step``) to the
        sample columns it depends on."""
        na = self._na
        j = self._j[s, step]
        wr, wg = self._wr[s, step], self._wg[s, step]
        lo = coef[:, :na] * wr[:, 0] + coef[:, na:] * wg[:, 0]
        hi = coef[:, :na] * wr[:, 1] + coef[:, na:] * wg[:, 1]
        if na == 1:
            out[:, j[0]] += lo[:, 0]
            out[:, j[0] + 1] += hi[:, 0]
        else:
            np.add.at(out, (slice(None), j), lo)
            np.add.at(out, (slice(None), j + 1), hi)

    def window_nodes(self, window=None) -> np.ndarray:
        """Indices of the nodes inside a DAF window (see :meth:`CrossingResponse.daf`)."""
        return np.flatnonzero(_window_mask(self.x - self.bridge_start, window,
                                           self.bridge.length))


def _with(profile, z):
    """``profile`` with elevations ``z`` (no checks: the operator's own samples)."""
    out = object.__new__(type(profile))
    out.__dict__.update(profile.__dict__)
    out.elevation = z
    return out


def _rk4_maps(F, G, c, ht):
    """Classical RK4 of ``dy/dt = F_s y + G_s w_s + c_s`` (stages s = start, middle, end) as
    ``y+ = A y + sum_s H_s w_s + e`` for every step at once."""
    S, nx = F.shape[1], F.shape[-1]
    h = ht[:, None, None]
    eye = np.broadcast_to(np.eye(nx), (S, nx, nx))
    F0, F1, F2 = F
    # k_i = P_i y + Q_i [b0; b1; b2] with b_s = G_s w_s + c_s
    Z = np.zeros((S, nx, nx))
    P1, Q1 = F0, np.concatenate([eye, Z, Z], axis=2)
    P2 = F1 + 0.5 * h * F1 @ P1
    Q2 = 0.5 * h * F1 @ Q1 + np.concatenate([Z, eye, Z], axis=2)
    P3 = F1 + 0.5 * h * F1 @ P2
    Q3 = 0.5 * h * F1 @ Q2 + np.concatenate([Z, eye, Z], axis=2)
    P4 = F2 + h * F2 @ P3
    Q4 = h * F2 @ Q3 + np.concatenate([Z, Z, eye], axis=2)
    A = eye + (h / 6.0) * (P1 + 2.0 * P2 + 2.0 * P3 + P4)
    E = (h / 6.0) * (Q1 + 2.0 * Q2 + 2.0 * Q3 + Q4)               # (S, nx, 3 nx)
    Es = [E[:, :, s * nx:(s + 1) * nx] for s in range(3)]
    H = np.stack([Es[s] @ G[s] for s in range(3)])                 # (3, S, nx, 2 na)
    e = sum(Es[s] @ c[s][..., None] for s in range(3))[..., 0]     # (S, nx)
    return A, H, e
