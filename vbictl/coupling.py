"""The time-varying coupling of a bridge and a vehicle as a python-control system.

:func:`interconnect` joins the bridge and the vehicle -- both ``control.StateSpace``
systems themselves, the vehicle in its ``inputs=("zc", "zc_dot")`` form -- through two
static, time-varying ``control.nlsys`` blocks (DESIGN.md 3):

``kinematics``
    ``(r, r_dot, q, q_dot) -> (zc, zc_dot)``: the contact point rides the
    profile plus the bridge deflection under the axle,
    ``zc = r + sum_j phi_j(s) q_j`` and
    ``zc_dot = r_dot + sum_j (v phi_j'(s) q_j + phi_j(s) q_dot_j)``;
``load``
    ``road_force -> (Q, contact_force)``: the axle force, weight included,
    distributed to the modes, ``Q_j = phi_j(s) (f - W)``, and the tyre force
    ``W - f``.

The vehicle takes the elevation and its rate as two inputs here because the bridge
supplies both without differentiating anything (``q_dot`` is a bridge state), and its
states are then the engine's, measured from static equilibrium.

Kinematics and load are separate blocks on purpose: one block carrying both
would close a static loop through the vehicle's feed-through, which python-control
0.10 refuses ("algebraic loop"). ``s = ratio v t - offset - bridge_start``: the vehicle's
front axle is at station 0 at ``t = 0``; ``ratio`` (``vehicle.axle_speed_ratios``) is 1
except for groups of vehicles at different speeds.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import control as ct
import numpy as np

from . import _validation as check
from ._crossing import check_models, contact_kinematics
from ._lti import indexed as _indexed
from .vehicles import PAIR_INPUTS

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .bridges import Bridge
    from .vehicles import Vehicle

__all__ = ["interconnect"]


def interconnect(bridge: Bridge, vehicle: Vehicle, speed: float, bridge_start: float = 0.0,
                 output_points: ArrayLike | None = None,
                 name: str = "vbi") -> ct.InterconnectedSystem:
    """The coupled vehicle-bridge system, time-varying, as a python-control system.

    Parameters
    ----------
    bridge : Bridge
    vehicle : Vehicle
        Any vehicle, in either input form: the coupled system uses its
        ``inputs=("zc", "zc_dot")`` form (:class:`~vbictl.Vehicle`), whose states are
        measured from static equilibrium.
    speed : float
        Vehicle speed (m/s), > 0; the front axle is at station 0 at ``t = 0``.
    bridge_start : float
        Station of the span's first support (m).
    output_points : array_like, optional
        Span stations of the ``deflection`` outputs (m); default midspan.
    name : str
        System name.

    Returns
    -------
    control.InterconnectedSystem
        Inputs ``r``, ``r_dot`` (profile elevation at each axle and its time
        rate, ``v r'(x)``); outputs ``deflection`` (upward, m),
        ``contact_force`` (N, compressive positive), ``vehicle_acceleration``
        (m/s^2); states: the bridge's then the vehicle's.

    Examples
    --------
    >>> import control as ct, numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> sys = vb.interconnect(b, vb.SprungMass.from_frequency(5e3, 3.0, 0.1), speed=20.0)
    >>> sys.input_labels, sys.output_labels
    (['r', 'r_dot'], ['deflection', 'contact_force', 'vehicle_acceleration'])
    >>> t = np.linspace(0, 25.0 / 20.0, 200)
    >>> resp = ct.input_output_response(sys, t, 0.0)
    >>> bool(resp.outputs[0].min() < 0)      # the bridge deflects downward
    True
    """
    check_models(bridge, vehicle)
    speed = check.positive("speed", speed)
    bridge_start = check.real("bridge_start", bridge_start)
    pts = bridge.check_output_points(output_points)
    n, na = bridge.n_modes, vehicle.n_axles
    offsets = np.asarray(vehicle.axle_offsets, float)
    ratios = np.asarray(vehicle.axle_speed_ratios, float)  # axle speed / speed
    weights = vehicle.linear_model().static_load
    q_names = [f"q[{j}]" for j in range(n)]
    qd_names = [f"q_dot[{j}]" for j in range(n)]
    zc, zcd = _indexed("zc", na), _indexed("zc_dot", na)
    r, rd = _indexed("r", na), _indexed("r_dot", na)
    forces = _indexed("road_force", na)

    def span_coordinate(t):
        return ratios * speed * t - offsets - bridge_start

    def kinematics(t, x, u, params):
        s = span_coordinate(t)
        phi, dphi = bridge.mode_shapes(s), (ratios * speed)[:, None] * bridge.mode_slopes(s)
        q, qd = u[2 * na:2 * na + n], u[2 * na + n:]
        # r_dot and dphi are time rates already: speed 1
        return np.concatenate(contact_kinematics(u[:na], u[na:2 * na], phi, dphi, q, qd, 1.0))

    def load(t, x, u, params):
        phi = bridge.mode_shapes(span_coordinate(t))
        return np.concatenate([phi.T @ (u - weights), weights - u])

    blocks = [
        # copies under fixed names: the interconnected system's state names follow them
        bridge.copy(name="bridge"),
        vehicle.replace(inputs=PAIR_INPUTS, name="vehicle"),
        ct.nlsys(None, kinematics, inputs=r + rd + q_names + qd_names, outputs=zc + zcd,
                 name="kinematics"),
        ct.nlsys(None, load, inputs=forces,
                 outputs=[f"Q[{j}]" for j in range(n)] + _indexed("contact_force", na),
                 name="load"),
        ct.ss(np.zeros((0, 0)), np.zeros((0, n)), np.zeros((len(pts), 0)),
              bridge.output_shapes(pts), inputs=q_names, outputs=_indexed("deflection", len(pts)),
              name="deflection"),
    ]
    n_acc = vehicle.linear_model().Ca.shape[0]
    acc = _indexed("acceleration", n_acc)
    outlist = ([f"deflection.{o}" for o in _indexed("deflection", len(pts))]
               + [f"load.{c}" for c in _indexed("contact_force", na)]
               + [f"vehicle.{a}" for a in acc])
    # The bridge's own deflection outputs are at its default stations; the deflection
    # block serves any output_points, so those stay unconnected on purpose.
    unused = [f"bridge.{o}" for o in blocks[0].output_labels if o.startswith("deflection")]
    return ct.interconnect(
        blocks, inplist=r + rd, inputs=r + rd, outlist=outlist, ignore_outputs=unused,
        outputs=(_indexed("deflection", len(pts)) + _indexed("contact_force", na)
                 + _indexed("vehicle_acceleration", n_acc)), name=name)
