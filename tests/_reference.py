"""Independent references for the crossing tests, written from the equations, not the engine.

* :func:`fryba_midspan` -- Fryba's moving constant force on a simply supported
  beam, mode by mode in closed form (Fryba 1972, ch. 1; with modal damping).
* :func:`solve_crossing` -- the coupled simply supported beam + sprung mass
  equations of DESIGN.md 2 integrated by ``scipy.integrate.solve_ivp`` (DOP853,
  rtol 1e-10), restarted at every breakpoint (profile sample, span entry, exit)
  so the piecewise-linear profile is integrated exactly.
* :func:`head_paths_miss` -- the cut stations of a ground surface that no grinding head
  path reaches, from the definition.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665


def _sdof_sine(t, omega, zeta, a, Omega):
    """q(t), q'(t) of q'' + 2 zeta w q' + w^2 q = a sin(Omega t), q(0) = q'(0) = 0."""
    D = (omega**2 - Omega**2) ** 2 + (2 * zeta * omega * Omega) ** 2
    P = a * (omega**2 - Omega**2) / D       # particular: P sin + Q cos
    Q = -a * 2 * zeta * omega * Omega / D
    wd = omega * np.sqrt(1 - zeta**2)
    A = -Q
    B = (zeta * omega * A - P * Omega) / wd
    e = np.exp(-zeta * omega * t)
    q = (P * np.sin(Omega * t) + Q * np.cos(Omega * t)
         + e * (A * np.cos(wd * t) + B * np.sin(wd * t)))
    qd = (P * Omega * np.cos(Omega * t) - Q * Omega * np.sin(Omega * t)
          + e * ((-zeta * omega * A + wd * B) * np.cos(wd * t)
                 + (-zeta * omega * B - wd * A) * np.sin(wd * t)))
    return q, qd


def _sdof_free(t, omega, zeta, q0, qd0):
    wd = omega * np.sqrt(1 - zeta**2)
    e = np.exp(-zeta * omega * t)
    return e * (q0 * np.cos(wd * t) + (qd0 + zeta * omega * q0) / wd * np.sin(wd * t))


def fryba_midspan(t, *, L, EI, mbar, P, v, n_modes, zeta=0.0, x=None):
    """Deflection (upward) at ``x`` (default midspan) under a downward force P entering at t = 0."""
    x = L / 2 if x is None else x
    t = np.asarray(t, float)
    w = np.zeros_like(t)
    T = L / v
    for j in range(1, n_modes + 1):
        M = mbar * L / 2
        omega = (j * np.pi / L) ** 2 * np.sqrt(EI / mbar)
        Omega = j * np.pi * v / L
        a = -P / M  # modal force -P sin(j pi v t / L)
        on = t <= T
        q = np.empty_like(t)
        q[on] = _sdof_sine(t[on], omega, zeta, a, Omega)[0]
        qT, qdT = _sdof_sine(T, omega, zeta, a, Omega)
        q[~on] = _sdof_free(t[~on] - T, omega, zeta, qT, qdT)
        w += q * np.sin(j * np.pi * x / L)
    return w


def solve_crossing(*, L, EI, mbar, n_modes, zeta_b, m, k, c, v, bridge_start, t_end,
                   t_eval, profile_x=None, profile_z=None):
    """Tight reference of a sprung mass crossing a simply supported beam.

    Returns a dict with ``t``, ``w_mid`` (upward), ``contact`` (N, compressive),
    ``accel`` (m/s^2), ``y`` (states [q, qd, z, zd]).
    """
    j = np.arange(1, n_modes + 1)
    M = mbar * L / 2
    K = EI * (j * np.pi) ** 4 / (2 * L**3)
    omega = np.sqrt(K / M)
    C = 2 * zeta_b * omega * M
    n = n_modes

    if profile_x is None:
        profile_x = np.array([-1e3, 1e6])
        profile_z = np.zeros(2)

    def road(x):
        kk = np.clip(np.searchsorted(profile_x, x, side="right") - 1, 0, len(profile_x) - 2)
        slope = (profile_z[kk + 1] - profile_z[kk]) / (profile_x[kk + 1] - profile_x[kk])
        return profile_z[kk] + slope * (x - profile_x[kk]), slope

    def signals(t, y, mid):
        x = v * t
        r, slope = road(mid * v)  # the segment's slope: breakpoints split segments
        r = r + slope * (x - mid * v)
        phi, dphi = shapes_mid(x, mid)
        q, qd, z, zd = y[:n], y[n:2 * n], y[2 * n], y[2 * n + 1]
        zc = r + phi @ q
        zcd = v * slope + v * dphi @ q + phi @ qd
        f = k * (z - zc) + c * (zd - zcd)
        return q, qd, zd, f, phi

    def shapes_mid(x, mid):
        # which side of the span the segment is on is decided by its midpoint
        s_mid = mid * v - bridge_start
        if 0 <= s_mid <= L:
            s = x - bridge_start
            return np.sin(j * np.pi * s / L), j * np.pi / L * np.cos(j * np.pi * s / L)
        return np.zeros(n), np.zeros(n)

    def rhs(t, y, mid):
        q, qd, zd, f, phi = signals(t, y, mid)
        qdd = (phi * (f - m * G) - C * qd - K * q) / M
        return np.concatenate([qd, qdd, [zd, -f / m]])

    breaks = [0.0, t_end, bridge_start / v, (bridge_start + L) / v]
    breaks += list(profile_x / v)
    breaks = np.unique([b for b in breaks if 0 <= b <= t_end])
    r0, s0 = road(0.0)
    y = np.concatenate([np.zeros(2 * n), [r0, v * s0]])  # equilibrium on the approach
    t_eval = np.asarray(t_eval)
    Y = np.empty((t_eval.size, y.size))
    for a, b in zip(breaks[:-1], breaks[1:]):
        mid = 0.5 * (a + b)
        sel = (t_eval >= a) & (t_eval <= b)
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-11, atol=1e-14,
                        args=(mid,), dense_output=True)
        assert sol.success, sol.message
        if sel.any():
            Y[sel] = sol.sol(t_eval[sel]).T
        y = sol.y[:, -1]
    w_mid = Y[:, :n] @ np.sin(j * np.pi / 2)
    contact, accel = np.empty(t_eval.size), np.empty(t_eval.size)
    contact_left, accel_left = np.empty(t_eval.size), np.empty(t_eval.size)
    for i, (t, yy) in enumerate(zip(t_eval, Y)):
        # right limits: with the segment starting at t (the last point: the last segment)
        kseg = min(np.searchsorted(breaks, t, side="right"), breaks.size - 1)
        f = signals(t, yy, 0.5 * (breaks[kseg - 1] + breaks[kseg]))[3]
        contact[i], accel[i] = m * G - f, -f / m
        # left limits: with the segment ending at t (the first point: the first segment)
        kseg = max(np.searchsorted(breaks, t, side="left"), 1)
        f = signals(t, yy, 0.5 * (breaks[kseg - 1] + breaks[kseg]))[3]
        contact_left[i], accel_left[i] = m * G - f, -f / m
    return {"t": t_eval, "w_mid": w_mid, "contact": contact, "accel": accel,
            "contact_left": contact_left, "accel_left": accel_left, "y": Y}


def solve_crossing_models(bridge, vehicle, profile, speed, bridge_start, t_eval):
    """:func:`solve_crossing` for a ``SimplySupportedBeam``, a ``SprungMass`` and a Profile."""
    return solve_crossing(L=bridge.length, EI=bridge.EI, mbar=bridge.mass_per_length,
                          n_modes=bridge.n_modes, zeta_b=bridge.damping_ratio[0],
                          m=vehicle.mass, k=vehicle.stiffness, c=vehicle.damping, v=speed,
                          bridge_start=bridge_start, t_end=t_eval[-1], t_eval=t_eval,
                          profile_x=profile.distance, profile_z=profile.elevation)


def random_walk_profile(length, dx, rms, seed, start=0.0):
    """A seeded random-walk road with no net grade (a rough test profile)."""
    import vbictl as vb

    rng = np.random.default_rng(seed)
    z = np.cumsum(rng.normal(0, rms, int(round(length / dx)) + 1))
    z -= np.linspace(z[0], z[-1], z.size)
    return vb.Profile(z, dx, start=start)


def head_paths_miss(original, ground, machine, tol=1e-9):
    """The cut stations of ``ground`` that no head path of ``machine`` reaches, checked
    from the definition (:mod:`vbictl.profiles.grinding`), not the library's rows: a cut
    station lies on a path when some slope s has g[j] <= g[i] + s x + kappa x^2 / 2 for
    every sample j within half a wheelbase (x = x_j - x_i): the highest path of curvature
    kappa through the point, to ``tol`` (m) of height (an audit found a third of the
    relaxation's cut stations on I-76 span 3 below every such path)."""
    z, g, dx = original.elevation, np.asarray(getattr(ground, "elevation", ground)), original.dx
    kappa, half = machine.sag_curvature, int(np.floor(0.5 * machine.wheelbase / dx + 1e-9))
    missed = []
    for i in np.flatnonzero(z - g > tol):
        j = np.arange(max(0, i - half), min(g.size, i + half + 1))
        x = (j - i) * dx
        r = g[j] - g[i] - 0.5 * kappa * x**2  # must be <= s x
        ahead, behind = x > 0, x < 0
        if (r[ahead] / x[ahead]).max(initial=-np.inf) <= (r[behind] / x[behind]).min(
                initial=np.inf):
            continue  # a slope clears every sample
        # else how far the ground stands above the best path, min over s of max(r - s x):
        # by LP duality the largest over pairs (ahead p, behind q) of the height where their
        # lines meet, (-x_q r_p + x_p r_q) / (x_p - x_q); missed beyond ``tol`` (m)
        xp, xq, rp, rq = x[ahead][:, None], x[behind][None, :], r[ahead][:, None], \
            r[behind][None, :]
        if ((-xq * rp + xp * rq) / (xp - xq)).max() > tol:
            missed.append(i)
    return missed
