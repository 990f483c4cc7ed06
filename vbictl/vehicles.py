"""Vehicle models: physical parameters, derived quantities and python-control systems.

Every vehicle is a linear ``control.StateSpace`` driven, at each axle ``i``, by the
motion of its contact point: by default its vertical velocity ``zc_dot[i]``, or with
``inputs=("zc", "zc_dot")`` by the elevation ``zc[i]`` and its rate together (the form
the coupling and the engine use; see :class:`Vehicle`). States are measured from static
equilibrium (gravity balanced by the static spring deflection), so the systems are
linear without offsets:

* ``road_force[i]`` is the *dynamic* upward force of axle ``i`` on the road,
  the deviation from static; the full upward force is
  ``road_force - static_load``.
* The tyre (compressive) contact force is ``static_load - road_force``; it
  becomes negative -- wheel lift-off -- when the dynamic force exceeds the
  weight (DESIGN.md section 2).

The list of models is small on purpose: a vehicle only needs its linear
matrices (:meth:`Vehicle.linear_model`); the coupling layer and the crossing
engine work with any of them.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import control as ct
import numpy as np
import scipy.linalg

from . import _validation as check
from ._lti import LTIModel, indexed
from .units import g as _g

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike

__all__ = [
    "GOLDEN_CAR",
    "GoldenCar",
    "LinearVehicleModel",
    "MovingForce",
    "QuarterCar",
    "SprungMass",
    "TwoAxleTruck",
    "Vehicle",
    "VehicleGroup",
]

#: The IRI reference quarter car per unit sprung mass (Sayers 1995; ASTM E1926):
#: tyre stiffness ``k1 = kt/ms`` (1/s^2), suspension stiffness ``k2 = ks/ms``
#: (1/s^2), suspension damping ``c = cs/ms`` (1/s), mass ratio ``mu = mu/ms``,
#: and the simulation speed 80 km/h.
GOLDEN_CAR = {"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15, "speed": 80 / 3.6}


@dataclass(frozen=True)
class LinearVehicleModel:
    """The matrices of a vehicle, the single source for its simulation and systems.

    With state ``x`` and inputs ``zc`` (contact elevations, one per axle) and
    ``zc_dot`` (their rates)::

        dx/dt      = A x + Bz zc + Bzd zc_dot
        road_force = Cf x + Dfz zc + Dfzd zc_dot          (dynamic, upward on road)
        accel      = Ca x + Daz zc + Dazd zc_dot          (body acceleration)

    All arrays are float; shapes use ``nx`` states and ``na`` axles.
    """

    A: np.ndarray      # (nx, nx)
    Bz: np.ndarray     # (nx, na)
    Bzd: np.ndarray    # (nx, na)
    Cf: np.ndarray     # (na, nx)
    Dfz: np.ndarray    # (na, na)
    Dfzd: np.ndarray   # (na, na)
    Ca: np.ndarray     # (n_acc, nx), one row per body (1 for a single vehicle)
    Daz: np.ndarray    # (n_acc, na)
    Dazd: np.ndarray   # (n_acc, na)
    static_load: np.ndarray  # (na,) weight carried by each axle (N)
    state_names: tuple[str, ...]


#: The two input forms of a vehicle system (``inputs=``), before axle indexing.
RATE_INPUTS = ("zc_dot",)
PAIR_INPUTS = ("zc", "zc_dot")


def _input_form(inputs) -> tuple[str, ...]:
    form = (inputs,) if isinstance(inputs, str) else tuple(inputs)
    if form not in (RATE_INPUTS, PAIR_INPUTS):
        raise ValueError("inputs must be 'zc_dot' (the contact point's vertical velocity, one "
                         "physical input per axle) or ('zc', 'zc_dot') (elevation and rate, "
                         f"the form vbictl.interconnect uses); got {inputs!r}")
    return form


class Vehicle(LTIModel):
    """Base class of vehicles: a linear model plus axle geometry.

    A vehicle **is** a ``control.StateSpace`` driven at each axle ``i`` by its contact
    point, with outputs

    * ``road_force`` (``road_force[i]`` per axle): the dynamic upward force on the road
      (N), from static;
    * ``acceleration`` (``acceleration[k]`` per body of a :class:`VehicleGroup`): the
      body's vertical acceleration (m/s^2).

    Its inputs take one of two forms, chosen with ``inputs=`` when it is made:

    ``inputs="zc_dot"`` (the default)
        The contact point's vertical velocity ``zc_dot`` (m/s), one input per axle: any
        signal on it is a physical road (a step is a change of grade, an impulse of area
        ``h`` a step of height ``h``; ``H_elevation = j omega H``). The elevation is
        carried inside: the displacement states are measured from the static position on
        the current road, ``z_rel = z - z_static(zc)`` (named ``<state>_rel``), as in the
        textbook quarter car driven by road velocity, so no input derivative appears and
        every output is proper. (Driven by the elevation alone, the road force of a
        damper on the contact point, ``c zc'``, would be improper.)
    ``inputs=("zc", "zc_dot")``
        The elevation ``zc`` (m) and its rate ``zc_dot`` together (``zc[i]``, ...,
        ``zc_dot[i]``, ...), states from static equilibrium: the matrices of
        :meth:`linear_model`, and the form :func:`vbictl.interconnect` and the
        crossing engine use (the bridge supplies both signals, the rate with its
        convective term). The two must describe one motion: ``zc_dot = d zc / dt``.

    Both forms have the same poles and the same response to a road;
    :func:`vbictl.spatial_frequency_response` folds either into the response per unit
    elevation. Parameters are read-only attributes and the only source of the
    matrices; a changed vehicle is a new one (:meth:`replace`).

    Subclasses implement :meth:`linear_model` and :meth:`equilibrium_state` and end
    their ``__init__`` with ``self._finish(inputs, name)``.

    Examples
    --------
    >>> import control as ct
    >>> truck = SprungMass(1000.0, 4e5, 2e3)
    >>> isinstance(truck, ct.StateSpace), truck.input_labels, truck.output_labels
    (True, ['zc_dot'], ['road_force', 'acceleration'])
    >>> truck.replace(inputs=("zc", "zc_dot")).input_labels
    ['zc', 'zc_dot']
    """

    #: Distance of each axle behind the vehicle's reference (front) point (m).
    axle_offsets: np.ndarray = np.zeros(1)

    _ARGUMENT_ATTRIBUTES = {**LTIModel._ARGUMENT_ATTRIBUTES, "inputs": "input_form"}

    def _finish(self, inputs, name) -> None:
        self.input_form = _input_form(inputs)
        super()._finish(name)

    @property
    def n_axles(self) -> int:
        """Number of contact points."""
        return len(self.axle_offsets)

    @property
    def axle_speed_ratios(self) -> np.ndarray:
        """Speed of each axle over the crossing speed: all 1 for one vehicle; a
        :class:`VehicleGroup` with ``speed_ratios`` moves its members at their own speeds."""
        return np.ones(self.n_axles)

    @property
    def n_states(self) -> int:
        """Number of states of the linear model."""
        return self.linear_model().A.shape[0]

    @property
    def weight(self) -> float:
        """Total static load on the road (N)."""
        return float(np.sum(self.linear_model().static_load))

    def linear_model(self) -> LinearVehicleModel:  # pragma: no cover - abstract
        raise NotImplementedError

    def equilibrium_state(self, zc: ArrayLike,
                          zc_dot: ArrayLike) -> np.ndarray:  # pragma: no cover - abstract
        """State in static equilibrium riding a contact point at ``zc`` moving at ``zc_dot``."""
        raise NotImplementedError

    def _equilibrium_states(self, zc: np.ndarray, zc_dot: np.ndarray) -> np.ndarray:
        """:meth:`equilibrium_state` of each row of ``zc``, ``zc_dot`` ``(P, axles)``, as
        ``(P, states)``: a batch's start states on its members' roads. Models whose state
        is the contact's own values override it with the same values, without a call a
        row (a Monte Carlo's 2,048 calls were ~10 us a sample)."""
        return np.stack([self.equilibrium_state(a, b) for a, b in zip(zc, zc_dot, strict=True)])

    @property
    def frequencies(self) -> np.ndarray:
        """Undamped natural frequencies (Hz) of the vehicle on a rigid road, ascending."""
        A = self.linear_model().A
        if A.size == 0:
            return np.zeros(0)
        # Undamped: drop damping by taking the stiffness part of the second-order form.
        lam = np.linalg.eigvals(self._undamped_A())
        w = np.sort(np.abs(lam.imag[lam.imag > 0]))
        return w / (2 * np.pi)

    def _undamped_A(self) -> np.ndarray:
        return self.linear_model().A

    def _road_translation(self, lm: LinearVehicleModel) -> np.ndarray:
        """``E`` (states x axles): the static state on a road raised by 1 m under each axle.

        Raising the road moves the vehicle rigidly with no dynamic force:
        ``A E + Bz = 0`` and ``C E + Dz = 0``. So ``x_rel = x - E zc`` obeys
        ``x_rel' = A x_rel + (Bzd - E) zc_dot`` with outputs ``C x_rel + Dzd zc_dot``:
        the rate form, exactly.
        """
        na = self.n_axles
        unit = np.eye(na)
        E = np.column_stack([self.equilibrium_state(unit[i], np.zeros(na)) for i in range(na)])
        C, Dz = np.vstack([lm.Cf, lm.Ca]), np.vstack([lm.Dfz, lm.Daz])
        residual = max(np.max(np.abs(lm.A @ E + lm.Bz), initial=0.0),
                       np.max(np.abs(C @ E + Dz), initial=0.0))
        scale = max(np.max(np.abs(lm.A), initial=0.0), np.max(np.abs(C), initial=0.0), 1.0)
        if residual > 1e-9 * scale * max(1.0, np.max(np.abs(E), initial=0.0)):
            raise ValueError(f"{type(self).__name__} cannot be driven by inputs='zc_dot': a "
                             "road raised by a constant must move it rigidly without dynamic "
                             "force (A E + Bz = 0, C E + Dz = 0); use inputs=('zc', 'zc_dot')")
        return E

    def _system(self):
        lm = self.linear_model()
        na = self.n_axles
        C = np.vstack([lm.Cf, lm.Ca])
        outputs = indexed("road_force", na) + indexed("acceleration", lm.Ca.shape[0])
        if self.input_form == PAIR_INPUTS:
            B = np.hstack([lm.Bz, lm.Bzd])
            D = np.vstack([np.hstack([lm.Dfz, lm.Dfzd]), np.hstack([lm.Daz, lm.Dazd])])
            return lm.A, B, C, D, {"inputs": indexed("zc", na) + indexed("zc_dot", na),
                                   "outputs": outputs, "states": list(lm.state_names)}
        E = self._road_translation(lm)
        states = [f"{s}_rel" if np.any(E[i]) else s for i, s in enumerate(lm.state_names)]
        return lm.A, lm.Bzd - E, C, np.vstack([lm.Dfzd, lm.Dazd]), {
            "inputs": indexed("zc_dot", na), "outputs": outputs, "states": states}

    def statespace(self, name: str = "vehicle") -> ct.StateSpace:
        """Deprecated: the vehicle is a ``control.StateSpace`` itself.

        Returns the vehicle in the form this method always gave, inputs
        ``("zc", "zc_dot")``, named ``name``: ``vehicle.replace(inputs=("zc", "zc_dot"),
        name=name)``.
        """
        warnings.warn("Vehicle.statespace() is deprecated: a vehicle is a control.StateSpace "
                      "itself (use it directly, or .replace(inputs=('zc', 'zc_dot')) for the "
                      "elevation-and-rate form this returned)", DeprecationWarning, stacklevel=2)
        return self.replace(inputs=PAIR_INPUTS, name=name)


class SprungMass(Vehicle):
    """A mass on a spring and a dashpot: the 1-DOF vehicle of the study notes.

    Parameters
    ----------
    mass : float
        Sprung mass (kg), > 0.
    stiffness : float
        Suspension stiffness (N/m), > 0.
    damping : float
        Suspension damping coefficient (N s/m), >= 0.
    inputs : {"zc_dot", ("zc", "zc_dot")}, optional
        The input form of the system (see :class:`Vehicle`): the contact point's
        vertical velocity (default), or its elevation and rate together.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Notes
    -----
    With ``z`` the mass displacement from static equilibrium and ``zc`` the
    contact point, the suspension force is ``f = k (z - zc) + c (z' - zc')``,
    ``m z'' = -f`` and the dynamic force on the road is ``f`` (DESIGN.md 2).

    Examples
    --------
    The notes' test truck: 200 slinch, 80852 lb/in, 20 % damping.

    >>> from vbictl.units import slinch, lbf, inch
    >>> truck = SprungMass.from_damping_ratio(200 * slinch, 80852 * lbf / inch, 0.2)
    >>> round(float(truck.frequencies[0]), 2)
    3.2
    """

    def __init__(self, mass: float, stiffness: float, damping: float, *,
                 inputs: Literal["zc_dot"] | tuple[str, str] = "zc_dot", name: str | None = None):
        self.mass = check.positive("mass", mass)
        self.stiffness = check.positive("stiffness", stiffness)
        self.damping = check.nonnegative("damping", damping)
        self.axle_offsets = np.zeros(1)
        self._finish(inputs, name)

    @classmethod
    def from_frequency(cls, mass: float, frequency: float, damping_ratio: float = 0.0, **system
                       ) -> SprungMass:
        """A sprung mass with natural frequency ``frequency`` (Hz) and a damping ratio.

        ``system`` takes the constructor's ``inputs=`` and ``name=``.
        """
        mass = check.positive("mass", mass)
        frequency = check.positive("frequency", frequency)
        zeta = check.nonnegative("damping_ratio", damping_ratio)
        k = mass * (2 * np.pi * frequency) ** 2
        return cls(mass, k, 2 * zeta * np.sqrt(k * mass), **system)

    @classmethod
    def from_damping_ratio(cls, mass: float, stiffness: float, damping_ratio: float = 0.0, **system
                           ) -> SprungMass:
        """A sprung mass given its stiffness (N/m) and damping ratio (``c = 2 zeta sqrt(k m)``).

        ``system`` takes the constructor's ``inputs=`` and ``name=``.
        """
        mass = check.positive("mass", mass)
        stiffness = check.positive("stiffness", stiffness)
        zeta = check.nonnegative("damping_ratio", damping_ratio)
        return cls(mass, stiffness, 2 * zeta * np.sqrt(stiffness * mass), **system)

    @property
    def damping_ratio(self) -> float:
        """``c / (2 sqrt(k m))``."""
        return self.damping / (2 * np.sqrt(self.stiffness * self.mass))

    def __repr__(self) -> str:
        return (f"SprungMass(mass={self.mass:.6g}, stiffness={self.stiffness:.6g}, "
                f"damping={self.damping:.6g})")

    def linear_model(self) -> LinearVehicleModel:
        m, k, c = self.mass, self.stiffness, self.damping
        return LinearVehicleModel(
            A=np.array([[0.0, 1.0], [-k / m, -c / m]]),
            Bz=np.array([[0.0], [k / m]]), Bzd=np.array([[0.0], [c / m]]),
            Cf=np.array([[k, c]]), Dfz=np.array([[-k]]), Dfzd=np.array([[-c]]),
            Ca=np.array([[-k / m, -c / m]]), Daz=np.array([[k / m]]), Dazd=np.array([[c / m]]),
            static_load=np.array([m * _g]), state_names=("z", "z_dot"))

    def _undamped_A(self) -> np.ndarray:
        return np.array([[0.0, 1.0], [-self.stiffness / self.mass, 0.0]])

    def equilibrium_state(self, zc: ArrayLike, zc_dot: ArrayLike) -> np.ndarray:
        return np.array([np.ravel(zc)[0], np.ravel(zc_dot)[0]], dtype=float)

    def _equilibrium_states(self, zc: np.ndarray, zc_dot: np.ndarray) -> np.ndarray:
        if type(self).equilibrium_state is not SprungMass.equilibrium_state:  # a subclass's
            return super()._equilibrium_states(zc, zc_dot)
        return np.concatenate([zc[:, :1], zc_dot[:, :1]], axis=1)


class MovingForce(Vehicle):
    """A constant downward force moving across the bridge (Fryba's problem).

    It has no degrees of freedom: the profile has no effect on it and its
    contact force is always ``force``.

    Parameters
    ----------
    force : float
        Magnitude of the downward force (N), > 0.
    inputs : {"zc_dot", ("zc", "zc_dot")}, optional
        The input form of the system (see :class:`Vehicle`): the contact point's
        vertical velocity (default), or its elevation and rate together.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Examples
    --------
    >>> MovingForce(1e5).weight
    100000.0
    """

    def __init__(self, force: float, *, inputs: Literal["zc_dot"] | tuple[str, str] = "zc_dot",
                 name: str | None = None):
        self.force = check.positive("force", force)
        self.axle_offsets = np.zeros(1)
        self._finish(inputs, name)

    def __repr__(self) -> str:
        return f"MovingForce(force={self.force:.6g})"

    def linear_model(self) -> LinearVehicleModel:
        z = np.zeros
        return LinearVehicleModel(
            A=z((0, 0)), Bz=z((0, 1)), Bzd=z((0, 1)), Cf=z((1, 0)), Dfz=z((1, 1)),
            Dfzd=z((1, 1)), Ca=z((1, 0)), Daz=z((1, 1)), Dazd=z((1, 1)),
            static_load=np.array([self.force]), state_names=())

    def equilibrium_state(self, zc: ArrayLike, zc_dot: ArrayLike) -> np.ndarray:
        return np.zeros(0)

    def _equilibrium_states(self, zc: np.ndarray, zc_dot: np.ndarray) -> np.ndarray:
        return np.zeros((zc.shape[0], 0))


class QuarterCar(Vehicle):
    """A two-mass quarter car: sprung body on a suspension, unsprung axle on a tyre.

    Parameters
    ----------
    sprung_mass, unsprung_mass : float
        Masses (kg), > 0.
    suspension_stiffness : float
        (N/m), > 0.
    suspension_damping : float
        (N s/m), >= 0.
    tire_stiffness : float
        (N/m), > 0.
    tire_damping : float, optional
        (N s/m), >= 0; zero in the golden car.
    inputs : {"zc_dot", ("zc", "zc_dot")}, optional
        The input form of the system (see :class:`Vehicle`): the contact point's
        vertical velocity (default), or its elevation and rate together.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Notes
    -----
    States ``zs, zs_dot, zu, zu_dot`` from static equilibrium. The tyre force
    ``ft = kt (zu - zc) + ct (zu' - zc')`` is the dynamic road force; the static
    load is ``(ms + mu) g``.

    Examples
    --------
    >>> car = QuarterCar(250.0, 37.5, 15825.0, 1500.0, 163250.0)
    >>> car.frequencies.round(2).tolist()
    [1.21, 11.0]
    """

    def __init__(self, sprung_mass: float, unsprung_mass: float, suspension_stiffness: float,
                 suspension_damping: float, tire_stiffness: float, tire_damping: float = 0.0, *,
                 inputs: Literal["zc_dot"] | tuple[str, str] = "zc_dot", name: str | None = None):
        self.sprung_mass = check.positive("sprung_mass", sprung_mass)
        self.unsprung_mass = check.positive("unsprung_mass", unsprung_mass)
        self.suspension_stiffness = check.positive("suspension_stiffness", suspension_stiffness)
        self.suspension_damping = check.nonnegative("suspension_damping", suspension_damping)
        self.tire_stiffness = check.positive("tire_stiffness", tire_stiffness)
        self.tire_damping = check.nonnegative("tire_damping", tire_damping)
        self.axle_offsets = np.zeros(1)
        self._finish(inputs, name)

    def __repr__(self) -> str:
        return (f"{type(self).__name__}(sprung_mass={self.sprung_mass:.6g}, "
                f"unsprung_mass={self.unsprung_mass:.6g}, "
                f"suspension_stiffness={self.suspension_stiffness:.6g}, "
                f"suspension_damping={self.suspension_damping:.6g}, "
                f"tire_stiffness={self.tire_stiffness:.6g}, tire_damping={self.tire_damping:.6g})")

    def _matrices(self, cs, ct_):
        ms, mu = self.sprung_mass, self.unsprung_mass
        ks, kt = self.suspension_stiffness, self.tire_stiffness
        A = np.array([
            [0.0, 1.0, 0.0, 0.0],
            [-ks / ms, -cs / ms, ks / ms, cs / ms],
            [0.0, 0.0, 0.0, 1.0],
            [ks / mu, cs / mu, -(ks + kt) / mu, -(cs + ct_) / mu],
        ])
        return A

    def linear_model(self) -> LinearVehicleModel:
        ms, mu = self.sprung_mass, self.unsprung_mass
        cs, kt, ctd = self.suspension_damping, self.tire_stiffness, self.tire_damping
        A = self._matrices(cs, ctd)
        return LinearVehicleModel(
            A=A, Bz=np.array([[0.0], [0.0], [0.0], [kt / mu]]),
            Bzd=np.array([[0.0], [0.0], [0.0], [ctd / mu]]),
            Cf=np.array([[0.0, 0.0, kt, ctd]]), Dfz=np.array([[-kt]]), Dfzd=np.array([[-ctd]]),
            Ca=A[1:2].copy(), Daz=np.zeros((1, 1)), Dazd=np.zeros((1, 1)),
            static_load=np.array([(ms + mu) * _g]),
            state_names=("zs", "zs_dot", "zu", "zu_dot"))

    def _undamped_A(self) -> np.ndarray:
        return self._matrices(0.0, 0.0)

    def equilibrium_state(self, zc: ArrayLike, zc_dot: ArrayLike) -> np.ndarray:
        zc, zcd = float(np.ravel(zc)[0]), float(np.ravel(zc_dot)[0])
        return np.array([zc, zcd, zc, zcd])

    def _equilibrium_states(self, zc: np.ndarray, zc_dot: np.ndarray) -> np.ndarray:
        if type(self).equilibrium_state is not QuarterCar.equilibrium_state:  # a subclass's
            return super()._equilibrium_states(zc, zc_dot)
        zc, zcd = zc[:, :1], zc_dot[:, :1]
        return np.concatenate([zc, zcd, zc, zcd], axis=1)


class GoldenCar(QuarterCar):
    """The IRI reference quarter car ("golden car"), scaled to a sprung mass.

    Per unit sprung mass: ``kt/ms = 653``, ``ks/ms = 63.3`` (1/s^2),
    ``cs/ms = 6`` (1/s), ``mu/ms = 0.15`` (:data:`GOLDEN_CAR`; Sayers 1995,
    ASTM E1926). The IRI does not depend on ``sprung_mass``; the bridge
    response does, so give the mass of the vehicle it stands for.

    Parameters
    ----------
    sprung_mass : float, optional
        (kg), > 0. Default 1 kg (the per-unit car of the IRI definition).
    inputs : {"zc_dot", ("zc", "zc_dot")}, optional
        The input form of the system (see :class:`Vehicle`): the contact point's
        vertical velocity (default), or its elevation and rate together.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Examples
    --------
    >>> GoldenCar().frequencies.round(3).tolist()
    [1.208, 11.005]
    """

    def __init__(self, sprung_mass: float = 1.0, *,
                 inputs: Literal["zc_dot"] | tuple[str, str] = "zc_dot", name: str | None = None):
        ms = check.positive("sprung_mass", sprung_mass)
        p = GOLDEN_CAR
        super().__init__(ms, p["mu"] * ms, p["k2"] * ms, p["c"] * ms, p["k1"] * ms,
                         inputs=inputs, name=name)

    def __repr__(self) -> str:
        return f"GoldenCar(sprung_mass={self.sprung_mass:.6g})"


class TwoAxleTruck(Vehicle):
    """A rigid body on two suspended axles: bounce and pitch (the classic half-car, rigid tyres).

    Parameters
    ----------
    mass : float
        Body mass (kg), > 0.
    pitch_inertia : float
        Mass moment of inertia about the lateral axis through the centre of mass (kg m^2), > 0.
    wheelbase : float
        Axle spacing (m), > 0; the rear axle is ``wheelbase`` behind the front one.
    cg_from_front : float
        Distance of the centre of mass behind the front axle (m), in ``[0, wheelbase]``.
    front_stiffness, rear_stiffness : float
        Suspension stiffness of each axle (N/m), > 0.
    front_damping, rear_damping : float
        Suspension damping of each axle (N s/m), >= 0.
    inputs : {"zc_dot", ("zc", "zc_dot")}, optional
        The input form of the system (see :class:`Vehicle`): the contact point's
        vertical velocity (default), or its elevation and rate together.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Notes
    -----
    States ``z, theta, z_dot, theta_dot`` from static equilibrium: ``z`` the
    centre of mass (up), ``theta`` the pitch (nose up). Above axle ``i`` at
    offset ``a_i`` (0 and ``wheelbase``) the body moves ``z + (cg - a_i) theta``;
    the suspension force is ``f_i = k_i (z_i - zc_i) + c_i (z_i' - zc_i')``, with
    ``m z'' = -sum f_i`` and ``I theta'' = -sum (cg - a_i) f_i``. The static
    axle loads follow the lever rule: ``m g (L - cg) / L`` front, ``m g cg / L``
    rear. The acceleration output is that of the centre of mass.

    With ``pitch_inertia = m cg (L - cg)`` the body is dynamically two point
    masses over the axles, and the truck equals a :class:`VehicleGroup` of two
    :class:`SprungMass` (the tests use this).

    Examples
    --------
    >>> truck = TwoAxleTruck(2e4, 8e4, 5.0, 2.5, 4e5, 1e4, 4e5, 1e4)
    >>> truck.axle_offsets.tolist(), truck.linear_model().static_load.round().tolist()
    ([0.0, 5.0], [98066.0, 98066.0])
    >>> truck.frequencies.round(3).tolist()    # bounce sqrt(2k/m), pitch sqrt(k L^2 / 2I)
    [1.007, 1.258]
    """

    def __init__(self, mass: float, pitch_inertia: float, wheelbase: float, cg_from_front: float,
                 front_stiffness: float, front_damping: float, rear_stiffness: float,
                 rear_damping: float, *, inputs: Literal["zc_dot"] | tuple[str, str] = "zc_dot",
                 name: str | None = None):
        self.mass = check.positive("mass", mass)
        self.pitch_inertia = check.positive("pitch_inertia", pitch_inertia)
        self.wheelbase = check.positive("wheelbase", wheelbase)
        self.cg_from_front = check.in_range("cg_from_front", cg_from_front, 0.0, self.wheelbase,
                                            closed_high=True)
        self.stiffness = np.array([check.positive("front_stiffness", front_stiffness),
                                   check.positive("rear_stiffness", rear_stiffness)])
        self.damping = np.array([check.nonnegative("front_damping", front_damping),
                                 check.nonnegative("rear_damping", rear_damping)])
        self.axle_offsets = np.array([0.0, self.wheelbase])
        self._finish(inputs, name)

    # the constructor's per-axle arguments, from the (front, rear) arrays
    front_stiffness = property(lambda self: float(self.stiffness[0]),
                               doc="Front suspension stiffness (N/m).")
    rear_stiffness = property(lambda self: float(self.stiffness[1]),
                              doc="Rear suspension stiffness (N/m).")
    front_damping = property(lambda self: float(self.damping[0]),
                             doc="Front suspension damping (N s/m).")
    rear_damping = property(lambda self: float(self.damping[1]),
                            doc="Rear suspension damping (N s/m).")

    def __repr__(self) -> str:
        return (f"TwoAxleTruck(mass={self.mass:.6g}, pitch_inertia={self.pitch_inertia:.6g}, "
                f"wheelbase={self.wheelbase:.6g}, cg_from_front={self.cg_from_front:.6g}, "
                f"stiffness={self.stiffness.tolist()}, damping={self.damping.tolist()})")

    def _lever(self) -> np.ndarray:
        """(2, 2): body displacement above each axle per unit (z, theta)."""
        return np.column_stack([np.ones(2), self.cg_from_front - self.axle_offsets])

    def _matrices(self, damping):
        T = self._lever()
        Minv = np.diag([1 / self.mass, 1 / self.pitch_inertia])
        K, C = np.diag(self.stiffness), np.diag(damping)
        # Suspension forces f = K (T y - zc) + C (T y' - zc'); generalised forces -T^T f.
        A = np.block([[np.zeros((2, 2)), np.eye(2)],
                      [-Minv @ T.T @ K @ T, -Minv @ T.T @ C @ T]])
        Bz = np.vstack([np.zeros((2, 2)), Minv @ T.T @ K])
        Bzd = np.vstack([np.zeros((2, 2)), Minv @ T.T @ C])
        return A, Bz, Bzd, K @ T, C @ T, K, C

    def linear_model(self) -> LinearVehicleModel:
        A, Bz, Bzd, KT, CT, K, C = self._matrices(self.damping)
        L, cg = self.wheelbase, self.cg_from_front
        W = self.mass * _g * np.array([(L - cg) / L, cg / L])
        return LinearVehicleModel(
            A=A, Bz=Bz, Bzd=Bzd, Cf=np.hstack([KT, CT]), Dfz=-K, Dfzd=-C,
            Ca=A[2:3].copy(), Daz=Bz[2:3].copy(), Dazd=Bzd[2:3].copy(), static_load=W,
            state_names=("z", "theta", "z_dot", "theta_dot"))

    def _undamped_A(self) -> np.ndarray:
        return self._matrices(np.zeros(2))[0]

    def equilibrium_state(self, zc: ArrayLike, zc_dot: ArrayLike) -> np.ndarray:
        # The body position that leaves both springs at their static deflection.
        T = self._lever()
        y = np.linalg.solve(T, np.ravel(np.asarray(zc, float))[:2])
        yd = np.linalg.solve(T, np.ravel(np.asarray(zc_dot, float))[:2])
        return np.concatenate([y, yd])


def _vehicle_list(name: str, vehicles) -> list[Vehicle]:
    """``vehicles`` as a non-empty list of :class:`Vehicle`; errors name ``name``."""
    if isinstance(vehicles, Vehicle) or not hasattr(vehicles, "__len__"):
        raise TypeError(f"{name} must be a sequence of vbictl Vehicles, got "
                        f"{type(vehicles).__name__}")
    vehicles = list(vehicles)
    if not vehicles:
        raise ValueError(f"{name} must hold at least one Vehicle")
    for k, v in enumerate(vehicles):
        if not isinstance(v, Vehicle):
            raise TypeError(f"{name}[{k}] must be a vbictl Vehicle, got {type(v).__name__}")
    return vehicles


class VehicleGroup(Vehicle):
    """Several vehicles travelling together as one multi-axle vehicle.

    The group is what the engine needs to carry several vehicles on the bridge
    at once (platoons, traffic): its linear model is block-diagonal -- each
    vehicle keeps its own states, axles and acceleration row, and the vehicles
    interact only through the bridge -- and its axles are every vehicle's axles
    shifted by the vehicle's offset. All members move at the group's single
    speed, so spacings stay constant -- unless ``speed_ratios`` gives each member
    its own speed (mixed traffic: gaps open and close, vehicles may overtake).

    Parameters
    ----------
    vehicles : sequence of Vehicle
        The members, at least one (any vehicle, groups included).
    offsets : sequence of float
        Distance (m) of each member's reference (front) point behind the
        group's front, >= 0, one per vehicle; e.g. ``[0, 30]`` puts the second
        vehicle 30 m behind the first. With ``speed_ratios``: where each member is
        at ``t = 0``.
    speed_ratios : sequence of float, optional
        Each member's speed over the crossing speed (> 0; default all 1). Member
        ``k``'s front is at road station ``speed_ratios[k] v t - offsets[k]``.
    inputs : {"zc_dot", ("zc", "zc_dot")}, optional
        The input form of the system (see :class:`Vehicle`): the contact point's
        vertical velocity (default), or its elevation and rate together.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Notes
    -----
    States are named ``v<k>.<name>`` (``v0.z``, ``v1.z_dot``...); the model's
    acceleration rows are the members' in order (row ``k`` for member ``k``
    when each has one), so :class:`~vbictl.CrossingResponse` reports
    ``vehicle_acceleration[k]`` and ``contact_force[i]`` for each axle.
    A multi-axle truck with independent axles is a group of sprung masses at
    the axle spacings.

    Examples
    --------
    >>> group = VehicleGroup([SprungMass(1e4, 4e6, 2e4), MovingForce(5e4)], offsets=[0.0, 20.0])
    >>> group.axle_offsets.tolist(), group.linear_model().state_names
    ([0.0, 20.0], ('v0.z', 'v0.z_dot'))
    >>> round(group.weight)
    148066
    """

    def __init__(self, vehicles: Sequence[Vehicle], offsets: Sequence[float],
                 speed_ratios: Sequence[float] | None = None, *,
                 inputs: Literal["zc_dot"] | tuple[str, str] = "zc_dot", name: str | None = None):
        vehicles = _vehicle_list("vehicles", vehicles)

        def per_vehicle(name, values, each):
            arr = check.finite_array(name, values, ndim=1)
            if arr.size != len(vehicles):
                raise ValueError(f"{name} must have one value per vehicle ({len(vehicles)}), "
                                 f"got {arr.size}")
            for k, value in enumerate(arr):
                each(f"{name}[{k}]", value)
            return arr

        offsets = per_vehicle("offsets", offsets, check.nonnegative)
        ratios = (np.ones(len(vehicles)) if speed_ratios is None
                  else per_vehicle("speed_ratios", speed_ratios, check.positive))
        self.vehicles = tuple(vehicles)
        self.offsets = offsets
        self.speed_ratios = ratios
        self.axle_offsets = np.concatenate(
            [off + np.asarray(v.axle_offsets, float) for v, off in zip(vehicles, offsets)])
        self._axle_ratios = np.concatenate(
            [r * np.asarray(v.axle_speed_ratios, float) for v, r in zip(vehicles, ratios)])
        self._model = self._combine([v.linear_model() for v in vehicles])
        self._finish(inputs, name)

    def __repr__(self) -> str:
        extra = ("" if np.all(self.speed_ratios == 1)
                 else f", speed_ratios={self.speed_ratios.tolist()}")
        return f"VehicleGroup({list(self.vehicles)!r}, offsets={self.offsets.tolist()}{extra})"

    @property
    def axle_speed_ratios(self) -> np.ndarray:
        return self._axle_ratios

    @staticmethod
    def _combine(models) -> LinearVehicleModel:
        def diag(name):
            return scipy.linalg.block_diag(*[getattr(m, name) for m in models])

        names = tuple(f"v{k}.{s}" for k, m in enumerate(models) for s in m.state_names)
        return LinearVehicleModel(
            A=diag("A"), Bz=diag("Bz"), Bzd=diag("Bzd"), Cf=diag("Cf"), Dfz=diag("Dfz"),
            Dfzd=diag("Dfzd"), Ca=diag("Ca"), Daz=diag("Daz"), Dazd=diag("Dazd"),
            static_load=np.concatenate([m.static_load for m in models]), state_names=names)

    def linear_model(self) -> LinearVehicleModel:
        return self._model

    def _undamped_A(self) -> np.ndarray:
        return scipy.linalg.block_diag(*[v._undamped_A() for v in self.vehicles])

    def axle_slice(self, k: int) -> slice:
        """Axle indices (into ``axle_offsets``, ``contact_force[i]``) of member ``k``."""
        start = sum(v.n_axles for v in self.vehicles[:k])
        return slice(start, start + self.vehicles[k].n_axles)

    def state_slice(self, k: int) -> slice:
        """Indices of member ``k``'s states in the group's state vector."""
        start = sum(v.n_states for v in self.vehicles[:k])
        return slice(start, start + self.vehicles[k].n_states)

    def equilibrium_state(self, zc: ArrayLike, zc_dot: ArrayLike) -> np.ndarray:
        zc = np.ravel(np.asarray(zc, float))
        zcd = np.ravel(np.asarray(zc_dot, float))
        if zc.size != self.n_axles or zcd.size != self.n_axles:
            raise ValueError(f"zc and zc_dot need one value per axle ({self.n_axles}), got "
                             f"{zc.size} and {zcd.size}")
        parts = [v.equilibrium_state(zc[self.axle_slice(k)], zcd[self.axle_slice(k)])
                 for k, v in enumerate(self.vehicles)]
        return np.concatenate(parts) if parts else np.zeros(0)
