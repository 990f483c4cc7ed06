"""Bridge models in modal form.

A bridge is described by what the coupling needs and nothing more (DESIGN.md 2):
its length, the mode shapes ``phi_j(s)`` and their slopes ``phi_j'(s)`` along
the path ``0 <= s <= L`` (zero off the span), modal masses ``M_j``, stiffnesses
``K_j`` and damping ratios. Deflection is ``w(s, t) = sum_j phi_j(s) q_j(t)``,
upward positive, and each mode obeys ``M_j q_j'' + C_j q_j' + K_j q_j = Q_j``: every
bridge is that modal system as a ``control.StateSpace`` (:class:`Bridge`).
"""

from __future__ import annotations

import functools
import warnings
from typing import TYPE_CHECKING, Literal, get_args

import control as ct
import numpy as np
import scipy.linalg

from . import _validation as check
from ._lti import LTIModel, indexed

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike

#: The static references a DAF can divide by: ``"model"``, the same modes loaded
#: quasi-statically; ``"beam"``, the bridge's own elastic solution (see
#: :meth:`vbictl.CrossingResponse.static_displacement`).
StaticConvention = Literal["model", "beam"]
STATIC_CONVENTIONS: tuple[str, ...] = get_args(StaticConvention)

__all__ = ["Bridge", "ContinuousBeam", "LumpedBridge", "SimplySupportedBeam",
           "beam_from_midspan_stiffness"]


def _one_or_each(name: str, value, count: int, item: str) -> np.ndarray:
    """``value`` as ``count`` floats: one number for all, or one per ``item``."""
    # finite_array names the parameter for a string, a boolean or None (np.asarray would
    # read "3" as 3.0 and None as nan)
    arr = np.atleast_1d(check.finite_array(name, value)).ravel()
    if arr.size == 1:
        return np.full(count, arr[0])
    if arr.size != count:
        raise ValueError(f"{name} must be a number or one value per {item} ({count}), "
                         f"got {arr.size} values")
    return arr


def _damping_ratios(damping_ratio, n_modes: int) -> np.ndarray:
    zeta = _one_or_each("damping_ratio", damping_ratio, n_modes, "mode")
    for j, z in enumerate(zeta):
        check.in_range(f"damping_ratio[{j}]", z, 0.0, 1.0)
    return zeta


def _rayleigh_damping(rayleigh, damping_ratio, omega):
    """``(coefficients, spec, damping_ratio)`` of a bridge given ``rayleigh=(zeta, f_a, f_b)``
    or not (``(None, None, damping_ratio)``).

    Rayleigh damping ``C = a0 M + a1 K`` with ratio ``zeta`` at ``f_a`` and ``f_b``:
    ``a0 = 2 zeta w_a w_b / (w_a + w_b)``, ``a1 = 2 zeta / (w_a + w_b)`` (Chopra,
    *Dynamics of Structures*, sec. 11.4). It is classical, so each mode keeps its own ratio
    ``zeta_j = a0 / (2 w_j) + a1 w_j / 2`` at the modal circular frequencies ``omega``.
    ``spec`` is the tuple as given, for ``replace()``.
    """
    if rayleigh is None:
        return None, None, damping_ratio
    if np.any(np.asarray(damping_ratio, float) != 0):
        raise ValueError("give damping_ratio or rayleigh=(zeta, f_a, f_b), not both")
    if not isinstance(rayleigh, (tuple, list)) or len(rayleigh) != 3:
        raise ValueError(f"rayleigh must be (zeta, f_a, f_b); got {rayleigh!r}")
    zeta = check.in_range("rayleigh[0] (zeta)", rayleigh[0], 0.0, 1.0)
    wa = 2 * np.pi * check.positive("rayleigh[1] (f_a, Hz)", rayleigh[1])
    wb = 2 * np.pi * check.positive("rayleigh[2] (f_b, Hz)", rayleigh[2])
    a0, a1 = 2 * zeta * wa * wb / (wa + wb), 2 * zeta / (wa + wb)
    return (a0, a1), tuple(float(r) for r in rayleigh), a0 / (2 * omega) + a1 * omega / 2


class Bridge(LTIModel):
    """Base class: a bridge's modal model, and the modal properties every bridge shares.

    A bridge **is** a ``control.StateSpace``: each mode obeys
    ``M_j q_j'' + C_j q_j' + K_j q_j = Q_j``, so ``control.bode_plot(bridge)``,
    ``control.poles(bridge)`` and ``control.interconnect([bridge, ...])`` work on it
    directly.

    * inputs ``Q[j]``: modal forces (N);
    * outputs ``q[j]``, ``q_dot[j]``: modal displacements (m) and velocities (m/s), then
      ``deflection`` (``deflection[i]`` for several) at the :attr:`output_points`,
      ``w = sum_j phi_j(x) q_j`` (m, upward);
    * states ``eta[j]``, ``eta_dot[j]``: the modal displacements and velocities again,
      named apart so that ``to_pandas()`` keeps both.

    The physical parameters are read-only attributes and the only source of the
    matrices; a changed bridge is a new one (:meth:`replace`). Subclasses set
    ``length``, ``modal_mass``, ``modal_stiffness``, ``damping_ratio`` (arrays over
    modes), implement :meth:`mode_shapes`, :meth:`mode_slopes` and the static
    ``"beam"`` influence, and end their ``__init__`` with ``self._finish(name)``.

    Examples
    --------
    >>> import control as ct
    >>> b = SimplySupportedBeam(10.0, 1e8, 1e3, n_modes=2)
    >>> isinstance(b, ct.StateSpace), b.input_labels, b.output_labels
    (True, ['Q[0]', 'Q[1]'], ['q[0]', 'q[1]', 'q_dot[0]', 'q_dot[1]', 'deflection'])
    >>> bool(np.allclose(abs(ct.poles(b).imag), np.repeat(b.circular_frequencies, 2)))
    True
    """

    length: float
    modal_mass: np.ndarray
    modal_stiffness: np.ndarray
    damping_ratio: np.ndarray

    @property
    def n_modes(self) -> int:
        """Number of modes kept."""
        return self.modal_mass.size

    @property
    def circular_frequencies(self) -> np.ndarray:
        """Undamped modal circular frequencies ``omega_j`` (rad/s)."""
        return np.sqrt(self.modal_stiffness / self.modal_mass)

    @property
    def frequencies(self) -> np.ndarray:
        """Undamped modal frequencies (Hz)."""
        return self.circular_frequencies / (2 * np.pi)

    @property
    def modal_damping(self) -> np.ndarray:
        """Modal damping coefficients ``C_j = 2 zeta_j omega_j M_j`` (N s/m)."""
        return 2 * self.damping_ratio * self.circular_frequencies * self.modal_mass

    @property
    def output_points(self) -> np.ndarray:
        """Default output stations along the span (m): midspan."""
        return np.array([self.length / 2])

    def mode_shapes(self, s: ArrayLike) -> np.ndarray:  # pragma: no cover - abstract
        """Mode shapes ``phi_j`` at span coordinate(s) ``s``: shape ``np.shape(s) + (n_modes,)``,
        zero off the span."""
        raise NotImplementedError

    def mode_slopes(self, s: ArrayLike) -> np.ndarray:  # pragma: no cover - abstract
        """Mode-shape slopes ``d phi_j / ds`` at ``s``, zero off the span."""
        raise NotImplementedError

    # -- output points ----------------------------------------------------------------------
    # Where a crossing reports deflection. For a line bridge an output point is a span
    # station and its shape values are mode_shapes there; a bridge whose outputs lie off
    # the loaded path (ModalBridge's named response points) overrides these three, and
    # every consumer (engine tables, python-control systems, static references) goes
    # through them.
    def check_output_points(self, points: ArrayLike | None = None) -> np.ndarray:
        """``points`` (default :attr:`output_points`) checked: a 1-D array of span stations
        (m) on the span.

        Parameters
        ----------
        points : array_like, optional
            Span stations (m), each in ``[0, length]``.

        Returns
        -------
        numpy.ndarray

        Examples
        --------
        >>> SimplySupportedBeam(10.0, 1e8, 1e3).check_output_points([2.5, 5.0]).tolist()
        [2.5, 5.0]
        """
        if points is None:
            return np.atleast_1d(np.asarray(self.output_points, dtype=float))
        pts = check.finite_array("output_points", np.atleast_1d(points), ndim=1, min_size=1)
        if np.any(pts < 0) or np.any(pts > self.length):
            raise ValueError(f"output_points must lie on the span, 0 to {self.length:g} m; "
                             f"got {pts.tolist()}")
        return pts

    def output_shapes(self, points: ArrayLike) -> np.ndarray:
        """Mode-shape values at output points: shape ``np.shape(points) + (n_modes,)``.

        The deflection there is ``w = output_shapes(points) @ q``. For a line bridge
        these are :meth:`mode_shapes` at the stations.

        Parameters
        ----------
        points : array_like
            Output points, as :meth:`check_output_points` accepts them.

        Returns
        -------
        numpy.ndarray

        Examples
        --------
        >>> SimplySupportedBeam(10.0, 1e8, 1e3).output_shapes([5.0]).tolist()
        [[1.0]]
        """
        return self.mode_shapes(np.asarray(points, dtype=float))

    def output_station(self, point: float | int | str) -> float | None:
        """The span station of an output point, where a single load's influence on it
        peaks (the static reference puts each axle there); ``None`` if it has none.

        Parameters
        ----------
        point : float
            An output point.

        Returns
        -------
        float or None

        Examples
        --------
        >>> SimplySupportedBeam(10.0, 1e8, 1e3).output_station(5.0)
        5.0
        """
        return float(point)

    def _system(self):
        n = self.n_modes
        M, C, K = self.modal_mass, self.modal_damping, self.modal_stiffness
        A = np.block([[np.zeros((n, n)), np.eye(n)], [np.diag(-K / M), np.diag(-C / M)]])
        B = np.vstack([np.zeros((n, n)), np.diag(1 / M)])
        pts = self.check_output_points()
        # w(x) = sum_j phi_j(x) q_j at the output points (DESIGN.md 2)
        Cw = np.hstack([self.output_shapes(pts), np.zeros((pts.size, n))])
        idx = range(n)
        return A, B, np.vstack([np.eye(2 * n), Cw]), np.zeros((2 * n + pts.size, n)), {
            "inputs": [f"Q[{j}]" for j in idx],
            "outputs": ([f"q[{j}]" for j in idx] + [f"q_dot[{j}]" for j in idx]
                        + indexed("deflection", pts.size)),
            "states": [f"eta[{j}]" for j in idx] + [f"eta_dot[{j}]" for j in idx]}

    def influence(self, load_at: ArrayLike, at: ArrayLike,
                  static: StaticConvention = "model") -> np.ndarray:
        """Static downward deflection at ``at`` per unit downward load at ``load_at`` (m/N).

        ``static="model"`` uses the modal model itself (``sum_j phi_j phi_j / K_j``),
        so a crawling crossing of the model reproduces it; ``"beam"`` uses the
        exact elastic solution of the underlying structure where one exists.
        ``load_at`` are span stations; ``at`` output points (stations of a line
        bridge). Broadcasts ``load_at`` against ``at``.
        """
        check.choice("static", static, STATIC_CONVENTIONS)
        if static == "beam":
            return self._beam_influence(np.asarray(load_at, float), np.asarray(at, float))
        phi_load = self.mode_shapes(load_at)
        phi_at = self.output_shapes(at)
        return np.sum(phi_load * phi_at / self.modal_stiffness, axis=-1)

    def _beam_influence(self, load_at, at):  # pragma: no cover - abstract
        raise NotImplementedError

    def _arguments(self) -> dict:
        args = super()._arguments()
        if getattr(self, "rayleigh", None) is not None:
            # the ratios came from the Rayleigh coefficients: give those, not both
            args.update(damping_ratio=0.0, rayleigh=self._rayleigh_spec)
        return args

    def static_deflection(self, load: float | ArrayLike, load_at: ArrayLike | None = None,
                          at: ArrayLike | None = None, static: StaticConvention = "model"):
        """Static downward deflection (m) at ``at`` under a downward point ``load`` (N) at
        ``load_at``.

        Both stations default to midspan.

        Examples
        --------
        >>> b = SimplySupportedBeam(10.0, EI=1e8, mass_per_length=1e3)
        >>> round(b.static_deflection(1e4, static="beam") * 1e3, 4)   # P L^3 / 48 EI, mm
        2.0833
        """
        mid = self.length / 2
        load_at = mid if load_at is None else load_at
        at = mid if at is None else at
        w = load * self.influence(load_at, at, static=static)
        return float(w) if np.ndim(w) == 0 else w

    def statespace(self, name: str = "bridge") -> ct.StateSpace:
        """Deprecated: the bridge is a ``control.StateSpace`` itself.

        Returns a copy named ``name`` (python-control's ``copy(name=...)``).
        """
        warnings.warn("Bridge.statespace() is deprecated: a bridge is a control.StateSpace "
                      "itself (use it directly, or bridge.copy(name=...))",
                      DeprecationWarning, stacklevel=2)
        return self.copy(name=name)


class SimplySupportedBeam(Bridge):
    """A simply supported Euler-Bernoulli beam in its first ``n_modes`` sine modes.

    ``phi_j(s) = sin(j pi s / L)``, ``M_j = mbar L / 2``,
    ``K_j = EI (j pi)^4 / (2 L^3)``, ``omega_j = (j pi / L)^2 sqrt(EI / mbar)``.

    Parameters
    ----------
    length : float
        Span (m), > 0.
    EI : float
        Flexural rigidity (N m^2), > 0.
    mass_per_length : float
        (kg/m), > 0.
    damping_ratio : float or sequence, optional
        Modal damping ratio(s) in ``[0, 1)``: one for all modes or one per mode.
    n_modes : int, optional
        Number of modes, >= 1.
    rayleigh : (zeta, f_a, f_b), optional
        Rayleigh damping ``C = a0 M + a1 K`` with damping ratio ``zeta`` at the
        frequencies ``f_a`` and ``f_b`` (Hz), as FE programs take it (Chopra,
        *Dynamics of Structures*, sec. 11.4); each mode then has
        ``zeta_j = a0 / (2 w_j) + a1 w_j / 2``. Give it or ``damping_ratio``, not both.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Examples
    --------
    The notes' 140 ft bridge: EI = 34.5908e12 lb in^2 and 2000 slinch.

    >>> from vbictl.units import ft, lbf, inch, slinch
    >>> L = 140 * ft
    >>> b = SimplySupportedBeam(L, 34.5908e12 * lbf * inch**2, 2000 * slinch / L)
    >>> round(float(b.frequencies[0]), 3)
    3.0

    Per-mode ratios, or 2 % Rayleigh damping at the first and third frequencies:

    >>> SimplySupportedBeam(L, b.EI, b.mass_per_length, [0.02, 0.03], n_modes=2).damping_ratio
    array([0.02, 0.03])
    >>> r = SimplySupportedBeam(L, b.EI, b.mass_per_length, n_modes=3, rayleigh=(0.02, 3, 27))
    >>> r.damping_ratio.round(4).tolist()
    [0.02, 0.0125, 0.02]
    """

    def __init__(self, length: float, EI: float, mass_per_length: float,
                 damping_ratio: float | Sequence[float] = 0.0, n_modes: int = 1, *,
                 rayleigh: tuple[float, float, float] | None = None, name: str | None = None):
        self.length = check.positive("length", length)
        self.EI = check.positive("EI", EI)
        self.mass_per_length = check.positive("mass_per_length", mass_per_length)
        n = check.positive_int("n_modes", n_modes)
        j = np.arange(1, n + 1)
        L = self.length
        self.modal_mass = np.full(n, self.mass_per_length * L / 2)
        self.modal_stiffness = self.EI * (j * np.pi) ** 4 / (2 * L**3)
        self.rayleigh, self._rayleigh_spec, damping_ratio = _rayleigh_damping(
            rayleigh, damping_ratio, self.circular_frequencies)
        self.damping_ratio = _damping_ratios(damping_ratio, n)
        self._finish(name)

    @property
    def mass(self) -> float:
        """Total mass (kg)."""
        return self.mass_per_length * self.length

    def __repr__(self) -> str:
        return (f"SimplySupportedBeam(length={self.length:.6g}, EI={self.EI:.6g}, "
                f"mass_per_length={self.mass_per_length:.6g}, "
                f"damping_ratio={self.damping_ratio.tolist()}, n_modes={self.n_modes})")

    @classmethod
    def from_frequency(cls, length: float, frequency: float, mass: float | None = None,
                       mass_per_length: float | None = None,
                       damping_ratio: float | Sequence[float] = 0.0, n_modes: int = 1, **system
                       ) -> SimplySupportedBeam:
        """A beam with first frequency ``frequency`` (Hz) and a total or distributed mass.

        ``EI = mbar (2 pi f L^2 / pi^2)^2``. Give exactly one of ``mass`` (kg)
        and ``mass_per_length`` (kg/m); ``system`` takes the constructor's
        ``rayleigh=`` and ``name=``.

        Examples
        --------
        >>> b = SimplySupportedBeam.from_frequency(20.0, 4.0, mass=1e5)
        >>> float(b.frequencies[0])
        4.0
        """
        length = check.positive("length", length)
        frequency = check.positive("frequency", frequency)
        if (mass is None) == (mass_per_length is None):
            raise ValueError("give exactly one of mass (kg) and mass_per_length (kg/m)")
        mbar = (check.positive("mass", mass) / length if mass is not None
                else check.positive("mass_per_length", mass_per_length))
        EI = mbar * (2 * np.pi * frequency * length**2 / np.pi**2) ** 2
        return cls(length, EI, mbar, damping_ratio=damping_ratio, n_modes=n_modes, **system)

    @classmethod
    def from_midspan_stiffness(cls, length: float, frequency: float, stiffness: float,
                               calibration: Literal["beam", "mode"] = "beam",
                               stiffness_factor: float = 1.0,
                               damping_ratio: float | Sequence[float] = 0.0, n_modes: int = 1,
                               **system) -> SimplySupportedBeam:
        """The equivalent beam of a measured bridge: midspan point stiffness and first frequency.

        This is the study notes' ``bridge2beam``. With ``k' = stiffness_factor * stiffness``:

        * ``calibration="beam"``: the beam's static midspan stiffness is ``k'``,
          ``EI = k' L^3 / 48``;
        * ``calibration="mode"``: the first *modal* stiffness seen at midspan is
          ``k'``, ``EI = 2 k' L^3 / pi^4`` (what the notes' scripts used).

        Either way the mass follows from the frequency,
        ``mbar = EI (pi / (2 L^2 f))^2``, so ``f`` is recovered exactly; the two
        EIs differ by the factor ``96 / pi^4``.

        Parameters
        ----------
        length : float
            Span (m).
        frequency : float
            First bending frequency (Hz).
        stiffness : float
            Midspan point stiffness, load over deflection (N/m).
        calibration : {"beam", "mode"}
        stiffness_factor : float, optional
            Multiplies ``stiffness`` (the notes' 1.04, 1.12, 4.07...).
        damping_ratio, n_modes, **system
            As in the constructor (``system``: ``rayleigh=``, ``name=``).

        Examples
        --------
        >>> b = SimplySupportedBeam.from_midspan_stiffness(12.0, 9.94, 1e8, "mode")
        >>> round(float(b.frequencies[0]), 6), round(1e8 * b.static_deflection(1.0), 6)
        (9.94, 1.0)
        """
        EI, mbar = beam_from_midspan_stiffness(length, frequency, stiffness, calibration,
                                               stiffness_factor)
        return cls(length, EI, mbar, damping_ratio=damping_ratio, n_modes=n_modes, **system)

    def mode_shapes(self, s: ArrayLike) -> np.ndarray:
        s = np.asarray(s, dtype=float)[..., None]
        j = np.arange(1, self.n_modes + 1)
        on = (s >= 0) & (s <= self.length)
        return np.where(on, np.sin(j * np.pi * s / self.length), 0.0)

    def mode_slopes(self, s: ArrayLike) -> np.ndarray:
        s = np.asarray(s, dtype=float)[..., None]
        j = np.arange(1, self.n_modes + 1)
        on = (s >= 0) & (s <= self.length)
        k = j * np.pi / self.length
        return np.where(on, k * np.cos(k * s), 0.0)

    def _beam_influence(self, load_at, at):
        # Exact Euler-Bernoulli deflection of a simply supported beam under a
        # unit point load (Roark, Table 8.1 case 1e): for x <= a,
        # w = b x (L^2 - b^2 - x^2) / (6 L EI), b = L - a; symmetric otherwise.
        L = self.length
        a, x = np.broadcast_arrays(load_at, at)
        lo, hi = np.minimum(a, x), np.maximum(a, x)
        b = L - hi
        w = b * lo * (L**2 - b**2 - lo**2) / (6 * L * self.EI)
        on = (a >= 0) & (a <= L) & (x >= 0) & (x <= L)
        return np.where(on, w, 0.0)


def beam_from_midspan_stiffness(length, frequency, stiffness, calibration="beam",
                                stiffness_factor=1.0) -> tuple[float, float]:
    """``(EI, mass_per_length)`` of the equivalent simply supported beam (see
    :meth:`SimplySupportedBeam.from_midspan_stiffness`)."""
    L = check.positive("length", length)
    f = check.positive("frequency", frequency)
    k = check.positive("stiffness", stiffness) * check.positive("stiffness_factor",
                                                                stiffness_factor)
    check.choice("calibration", calibration, ("beam", "mode"))
    EI = k * L**3 / 48 if calibration == "beam" else 2 * k * L**3 / np.pi**4
    return EI, EI * (np.pi / (2 * L**2 * f)) ** 2


class LumpedBridge(Bridge):
    """The bridge as one oscillator under the vehicle: the notes' "double sprung mass".

    The shape function is 1 while the vehicle is on the span ``0 <= s <= L``
    and 0 elsewhere, so the vehicle's full force acts on the mass from entry to
    exit and the contact point rides the mass.

    Parameters
    ----------
    mass : float
        Participating mass (kg), > 0.
    stiffness : float
        (N/m), > 0.
    length : float
        Length over which the vehicle loads it (m), > 0.
    damping_ratio : float, optional
        In ``[0, 1)``.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Notes
    -----
    Its ``deflection`` output is the mass's displacement, ``q[0]``.

    Examples
    --------
    >>> b = LumpedBridge(mass=1e5, stiffness=4e7, length=30.0)
    >>> round(float(b.frequencies[0]), 4)
    3.1831
    """

    def __init__(self, mass: float, stiffness: float, length: float, damping_ratio: float = 0.0, *,
                 name: str | None = None):
        self.mass = check.positive("mass", mass)
        self.stiffness = check.positive("stiffness", stiffness)
        self.length = check.positive("length", length)
        self.modal_mass = np.array([self.mass])
        self.modal_stiffness = np.array([self.stiffness])
        self.damping_ratio = _damping_ratios(damping_ratio, 1)
        self._finish(name)

    def __repr__(self) -> str:
        return (f"LumpedBridge(mass={self.mass:.6g}, stiffness={self.stiffness:.6g}, "
                f"length={self.length:.6g}, damping_ratio={float(self.damping_ratio[0])})")

    def mode_shapes(self, s: ArrayLike) -> np.ndarray:
        s = np.asarray(s, dtype=float)[..., None]
        return np.where((s >= 0) & (s <= self.length), 1.0, 0.0)

    def mode_slopes(self, s: ArrayLike) -> np.ndarray:
        return np.zeros(np.shape(s) + (1,))

    def _beam_influence(self, load_at, at):
        # A lumped oscillator has no beam beneath it: its static response is P/k.
        return self.influence(load_at, at, static="model")


# --------------------------------------------------------------------------- continuous beam
def _per_span(name, value, n_spans: int) -> np.ndarray:
    arr = _one_or_each(name, value, n_spans, "span")
    for i, a in enumerate(arr):
        check.positive(f"{name}[{i}]", a)
    return arr


def _end_conditions(supports) -> tuple[str, str]:
    options = ("pinned", "fixed")
    if isinstance(supports, str):
        supports = (supports, supports)
    if not isinstance(supports, (tuple, list)) or len(supports) != 2:
        raise ValueError("supports must be 'pinned', 'fixed' or a (left, right) pair of them; "
                         f"got {supports!r}")
    for side, value in zip(("supports[0] (left end)", "supports[1] (right end)"), supports):
        check.choice(side, value, options)
    return supports[0], supports[1]


def _hermite(xi, h, deriv: bool):
    """Cubic Hermite shape functions ``N1..N4`` (or their ``d/ds``) at ``xi`` in [0, 1].

    Deflection ``w = N1 w_a + N2 theta_a + N3 w_b + N4 theta_b`` on an element of
    length ``h`` (Przemieniecki 1968, ch. 5; Cook et al., *Concepts and Applications
    of FEA*, 4th ed., sec. 2.4).
    """
    if deriv:
        return ((6 * xi**2 - 6 * xi) / h, 1 - 4 * xi + 3 * xi**2,
                (6 * xi - 6 * xi**2) / h, 3 * xi**2 - 2 * xi)
    return (1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2))


def _locate(nodes, h, length, s):
    """``(s, e, xi, on)``: the element ``e`` of each station ``s`` among the ``nodes``
    (element lengths ``h``), its local coordinate ``xi`` in [0, 1] and whether ``s`` lies
    on the span ``[0, length]``."""
    s = np.asarray(s, dtype=float)
    e = np.clip(np.searchsorted(nodes, s, side="right") - 1, 0, h.size - 1)
    xi = (s - nodes[e]) / h[e]
    on = (s >= 0) & (s <= length)
    return s, e, xi, on


def _hermite_field(nodes, h, length, s, w, th, deriv: bool) -> np.ndarray:
    """Piecewise-cubic Hermite interpolation of nodal values ``w`` and slopes ``th``
    (``(n_nodes, n_modes)``) at stations ``s`` (any shape), or its ``d/ds``; zero off
    the span. The shape of a Hermite beam element between its nodes, and the C1
    interpolant of :class:`~vbictl.modal.ModalBridge`."""
    s, e, xi, on = _locate(nodes, h, length, s)
    N1, N2, N3, N4 = (a[..., None] for a in _hermite(xi, h[e], deriv))
    val = N1 * w[e] + N2 * th[e] + N3 * w[e + 1] + N4 * th[e + 1]
    return np.where(on[..., None], val, 0.0)


class _UnitFE:
    """The finite-element model of a continuous beam whose first span has unit EI and mass
    (the others in the given ratios); read-only, shared by every beam of that geometry."""

    def __init__(self, spans, ei_ratio, m_ratio, supports, ne):
        spans = np.asarray(spans, float)
        h = np.repeat(spans / ne, ne)
        x = np.concatenate([[0.0], np.cumsum(h)])
        x[-1] = spans.sum()
        # Node coordinates at supports exactly (no rounding drift): span ends.
        support_nodes = np.arange(spans.size + 1) * ne
        x[support_nodes] = np.concatenate([[0.0], np.cumsum(spans)])
        self.x, self.h = x, np.diff(x)
        self.ei_el = np.repeat(np.asarray(ei_ratio, float), ne)
        self.m_el = np.repeat(np.asarray(m_ratio, float), ne)
        n_nodes = x.size
        K = np.zeros((2 * n_nodes, 2 * n_nodes))
        M = np.zeros_like(K)
        for e, (he, EIe, me) in enumerate(zip(self.h, self.ei_el, self.m_el)):
            # Przemieniecki (1968) eq. 5.17 (stiffness) and eq. 11.26 (consistent mass).
            ke = EIe / he**3 * np.array([[12, 6 * he, -12, 6 * he],
                                         [6 * he, 4 * he**2, -6 * he, 2 * he**2],
                                         [-12, -6 * he, 12, -6 * he],
                                         [6 * he, 2 * he**2, -6 * he, 4 * he**2]])
            me_ = me * he / 420 * np.array([[156, 22 * he, 54, -13 * he],
                                            [22 * he, 4 * he**2, 13 * he, -3 * he**2],
                                            [54, 13 * he, 156, -22 * he],
                                            [-13 * he, -3 * he**2, -22 * he, 4 * he**2]])
            dofs = slice(2 * e, 2 * e + 4)
            K[dofs, dofs] += ke
            M[dofs, dofs] += me_
        fixed = [2 * k for k in support_nodes]  # no deflection at any support
        if supports[0] == "fixed":
            fixed.append(1)
        if supports[1] == "fixed":
            fixed.append(2 * support_nodes[-1] + 1)
        self.free = np.setdiff1d(np.arange(2 * n_nodes), fixed)
        self.K = K[np.ix_(self.free, self.free)]
        self.M = M[np.ix_(self.free, self.free)]
        self.chol = scipy.linalg.cho_factor(self.K)
        self._modes = {}
        for a in (self.x, self.h, self.ei_el, self.m_el, self.free, self.K, self.M, self.chol[0]):
            a.flags.writeable = False

    def full(self, v_free) -> np.ndarray:
        """Free-DOF vectors (ndof_free, k) -> nodal (w, theta) arrays of shape (n_nodes, k)."""
        full = np.zeros((2 * self.x.size, v_free.shape[1]))
        full[self.free] = v_free
        return full[0::2], full[1::2]

    def modes(self, n):
        """The first ``n`` modes, ``max |phi| = 1``: nodal deflections and rotations, modal
        masses and stiffnesses (of the unit model)."""
        if n not in self._modes:
            lam, v = scipy.linalg.eigh(self.K, self.M, subset_by_index=[0, n - 1])
            w, th = self.full(v)
            peak = self._peak(w, th)
            # Sign: the first clearly nonzero nodal deflection from the left is positive.
            first = np.argmax(np.abs(w) > 1e-6 * peak, axis=0)
            sign = np.sign(w[first, np.arange(n)])
            scale = sign / peak
            # eigh normalises v^T M v = 1, so the scaled mode has M_j = 1 / peak^2.
            out = (w * scale, th * scale, 1.0 / peak**2, lam / peak**2)
            for a in out:
                a.flags.writeable = False
            self._modes[n] = out
        return self._modes[n]

    def _peak(self, w, th) -> np.ndarray:
        """max_s |w(s)| of piecewise-cubic Hermite fields (exact per element), per column."""
        h = self.h[:, None]
        wa, wb, ta, tb = w[:-1], w[1:], th[:-1] * h, th[1:] * h
        # w(xi) = c0 + c1 xi + c2 xi^2 + c3 xi^3 on each element.
        c1, c2, c3 = ta, 3 * (wb - wa) - 2 * ta - tb, 2 * (wa - wb) + ta + tb
        disc = np.maximum(c2**2 - 3 * c1 * c3, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            roots = [(-c2 + np.sqrt(disc)) / (3 * c3), (-c2 - np.sqrt(disc)) / (3 * c3),
                     -c1 / (2 * c2)]
        best = np.max(np.abs(w), axis=0)
        for xi in roots:
            xi = np.clip(np.nan_to_num(xi, nan=0.0, posinf=0.0, neginf=0.0), 0.0, 1.0)
            val = wa + c1 * xi + c2 * xi**2 + c3 * xi**3
            best = np.maximum(best, np.max(np.abs(val), axis=0))
        return best



@functools.lru_cache(maxsize=64)
def _unit_fe(spans, ei_ratio, m_ratio, supports, ne) -> _UnitFE:
    return _UnitFE(spans, ei_ratio, m_ratio, supports, ne)


class ContinuousBeam(Bridge):
    """A multi-span continuous Euler-Bernoulli beam, modes from a finite-element eigen-analysis.

    Each span is cut into ``elements_per_span`` equal two-node Hermite beam
    elements (deflection and rotation per node, cubic deflection, consistent
    mass: Przemieniecki 1968, eqs. 5.17 and 11.26). The generalised eigenproblem
    ``K v = omega^2 M v`` (``scipy.linalg.eigh``) gives the modes; ``phi_j(s)``
    and ``phi_j'(s)`` are the element's Hermite interpolation of the nodal
    values, so they are exactly the FE deflected shapes (C1-continuous), and the
    coupling and engine use them like any other bridge.

    Normalisation: each mode is scaled so that ``max_s |phi_j(s)| = 1`` (the
    maximum of the piecewise cubic, found exactly per element) and its first
    value away from the left end is positive -- the convention of
    :class:`SimplySupportedBeam`, whose ``sin(j pi s / L)`` a one-span
    ``ContinuousBeam`` reproduces. Then ``M_j = phi_j^T M phi_j`` and
    ``K_j = omega_j^2 M_j`` (one span: ``M_j -> mbar L / 2``).

    Parameters
    ----------
    span_lengths : sequence of float
        Span lengths (m), each > 0, left to right; the path runs ``0 <= s <= sum``.
    EI : float or sequence of float
        Flexural rigidity (N m^2), > 0: one value, or one per span.
    mass_per_length : float or sequence of float
        (kg/m), > 0: one value, or one per span.
    supports : {"pinned", "fixed"} or (left, right) pair of them, optional
        Conditions at the two *end* supports; default ``"pinned"`` (both ends
        simply supported). Interior supports are always pinned: no deflection,
        the beam continuous over them.
    damping_ratio : float or sequence of float, optional
        Modal damping ratio(s) in ``[0, 1)``: one for all modes or one per mode.
    n_modes : int, optional
        Modes kept, >= 1; default one per span (a two-span bridge then has its
        antisymmetric *and* its symmetric first mode).
    elements_per_span : int, optional
        FE mesh density, >= 2 (default 32). Frequencies converge at order 4 in
        the element length: the first frequency is within about 1e-6 with 16
        elements per span and 6e-8 with the default 32 (measured on 1 to 3 equal
        spans, see the tests), and mode ``j`` of a span errs about ``j^4`` times
        more; use more for many modes per span.
    rayleigh : (zeta, f_a, f_b), optional
        Rayleigh damping ``C = a0 M + a1 K`` with damping ratio ``zeta`` at the
        frequencies ``f_a`` and ``f_b`` (Hz): ``a0 = 2 zeta w_a w_b / (w_a + w_b)``,
        ``a1 = 2 zeta / (w_a + w_b)`` (Chopra, *Dynamics of Structures*, sec. 11.4).
        Rayleigh damping is classical, so each mode keeps its own ratio
        ``zeta_j = a0 / (2 w_j) + a1 w_j / 2``. Give it or ``damping_ratio``, not both.
    name : str, optional
        The system's name (python-control's; default a generic ``sys[k]``).

    Notes
    -----
    ``influence(..., static="beam")`` is the exact Euler-Bernoulli static
    solution: the FE stiffness solve is exact at the nodes for a point load
    anywhere (with consistent nodal loads), and inside the loaded element the
    fixed-fixed element solution is added (Roark, Table 8.1 case 1d).

    Examples
    --------
    Two equal spans: mode 1 is antisymmetric (each span as a simply supported
    beam), mode 2 symmetric (each span as a propped cantilever).

    >>> b = ContinuousBeam([30.0, 30.0], EI=2e10, mass_per_length=8e3)
    >>> (b.frequencies / b.frequencies[0]).round(4).tolist()
    [1.0, 1.5622]
    >>> b.output_points.tolist()
    [15.0, 45.0]
    """

    def __init__(self, span_lengths: Sequence[float], EI: float | Sequence[float],
                 mass_per_length: float | Sequence[float],
                 supports: Literal["pinned", "fixed"] | tuple[str, str] = "pinned",
                 damping_ratio: float | Sequence[float] = 0.0, n_modes: int | None = None,
                 elements_per_span: int = 32, rayleigh: tuple[float, float, float] | None = None, *,
                 name: str | None = None):
        spans = check.finite_array("span_lengths", span_lengths, min_size=1)
        if spans.ndim != 1:
            raise ValueError(f"span_lengths must be 1-dimensional, got shape {spans.shape}")
        for i, a in enumerate(spans):
            check.positive(f"span_lengths[{i}]", a)
        self.span_lengths = spans
        self.length = float(spans.sum())
        n_spans = spans.size
        self.EI = _per_span("EI", EI, n_spans)
        self.mass_per_length = _per_span("mass_per_length", mass_per_length, n_spans)
        self.supports = _end_conditions(supports)
        self.elements_per_span = check.positive_int("elements_per_span", elements_per_span)
        if self.elements_per_span < 2:
            raise ValueError(f"elements_per_span must be an integer >= 2, got {elements_per_span}")
        n = n_spans if n_modes is None else check.positive_int("n_modes", n_modes)
        self._assemble()
        n_free = self._free.size
        if n > n_free:
            raise ValueError(f"n_modes must be <= {n_free} (the free degrees of freedom of "
                             f"{self.elements_per_span} elements per span), got {n}")
        self._modes(n)
        self.rayleigh, self._rayleigh_spec, damping_ratio = _rayleigh_damping(
            rayleigh, damping_ratio, self.circular_frequencies)
        self.damping_ratio = _damping_ratios(damping_ratio, n)
        self._finish(name)

    @classmethod
    def from_midspan_stiffness(cls, span_lengths: Sequence[float], frequency: float,
                               stiffness: float, calibration: Literal["beam", "mode"] = "beam",
                               stiffness_factor: float = 1.0, span: int | None = None,
                               supports: Literal["pinned", "fixed"] | tuple[str, str] = "pinned",
                               damping_ratio: float | Sequence[float] = 0.0,
                               n_modes: int | None = None, elements_per_span: int = 32,
                               rayleigh: tuple[float, float, float] | None = None
                               ) -> ContinuousBeam:
        """The equivalent uniform continuous beam of a measured multi-span bridge.

        The multi-span form of the notes' ``bridge2beam`` (DESIGN.md 2): a
        uniform ``EI`` and ``mbar`` over all spans, from the point stiffness
        ``k`` measured at the midspan of one span (load over deflection, load
        and deflection both there) and the first bending frequency ``f``. With
        ``k' = stiffness_factor * stiffness``:

        * ``calibration="beam"``: the beam's exact static stiffness at that
          midspan is ``k'`` (one span: ``EI = k' L^3 / 48``);
        * ``calibration="mode"``: the first *modal* stiffness seen there,
          ``K_1 / phi_1(x)^2``, is ``k'`` (one span: ``EI = 2 k' L^3 / pi^4``).

        Then ``mbar`` makes the first FE frequency exactly ``f``. Both follow
        from one unit-property analysis, since for a uniform beam stiffness
        scales with ``EI`` and ``omega^2`` with ``EI / mbar``. One span gives
        :meth:`SimplySupportedBeam.from_midspan_stiffness` to the FE accuracy.

        Parameters
        ----------
        span_lengths : sequence of float
            Span lengths (m).
        frequency : float
            First bending frequency (Hz), > 0.
        stiffness : float
            Midspan point stiffness (N/m), > 0.
        calibration : {"beam", "mode"}
        stiffness_factor : float, optional
            Multiplies ``stiffness`` (the notes' 1.04, 1.12, 4.07...), > 0.
        span : int, optional
            The span (0-based) whose midspan ``stiffness`` was measured at;
            default the longest (the first of equals).
        supports, damping_ratio, n_modes, elements_per_span, rayleigh
            As in :class:`ContinuousBeam`.

        Examples
        --------
        >>> b = ContinuousBeam.from_midspan_stiffness([40.0, 40.0], 3.0, 5e7)
        >>> round(float(b.frequencies[0]), 6), round(5e7 * b.static_deflection(1.0, 20.0, 20.0), 6)
        (3.0, 1.0)
        """
        f = check.positive("frequency", frequency)
        k = check.positive("stiffness", stiffness) * check.positive("stiffness_factor",
                                                                    stiffness_factor)
        check.choice("calibration", calibration, ("beam", "mode"))
        unit = cls(span_lengths, 1.0, 1.0, supports=supports, n_modes=1,
                   elements_per_span=elements_per_span)
        if span is None:
            span = int(np.argmax(unit.span_lengths))
        elif (isinstance(span, bool) or not isinstance(span, (int, np.integer))
              or not 0 <= span < unit.n_spans):
            raise ValueError(f"span must be an integer in [0, {unit.n_spans - 1}], got {span!r}")
        x = unit.output_points[span]
        k_unit = 1.0 / float(unit.influence(x, x, static=calibration.replace("mode", "model")))
        EI = k / k_unit
        mbar = EI * (unit.circular_frequencies[0] / (2 * np.pi * f)) ** 2
        return cls(span_lengths, EI, mbar, supports=supports, damping_ratio=damping_ratio,
                   n_modes=n_modes, elements_per_span=elements_per_span, rayleigh=rayleigh)

    # -- finite elements -----------------------------------------------------------------
    def _assemble(self):
        """The FE matrices: those of the model with unit EI and mass on the first span
        (:func:`_unit_fe`, cached), scaled -- the modes of a uniform-ratio beam do not
        depend on the scale, so a study over EI and mass solves each geometry once."""
        EI0, m0 = float(self.EI[0]), float(self.mass_per_length[0])
        fe = _unit_fe(tuple(self.span_lengths), tuple(self.EI / EI0),
                      tuple(self.mass_per_length / m0), self.supports, self.elements_per_span)
        self._fe, self._EI0, self._m0 = fe, EI0, m0
        self._x, self._h, self._free = fe.x, fe.h, fe.free
        self._EI_el, self._m_el = EI0 * fe.ei_el, m0 * fe.m_el
        self._K, self._M = EI0 * fe.K, m0 * fe.M
        c, lower = fe.chol
        self._K_factor = (c * np.sqrt(EI0), lower)  # chol(a K) = sqrt(a) chol(K)

    def _full(self, v_free) -> np.ndarray:
        """Free-DOF vectors (ndof_free, k) -> nodal (w, theta) arrays of shape (n_nodes, k)."""
        return self._fe.full(v_free)

    def _modes(self, n):
        w, th, mm, mk = self._fe.modes(n)
        self._w, self._theta = w, th
        # the unit model's modal mass and stiffness, scaled: M = m0 M_unit, K = EI0 K_unit
        self.modal_mass = self._m0 * mm
        self.modal_stiffness = self._EI0 * mk

    def _locate(self, s):
        return _locate(self._x, self._h, self.length, s)

    def _interpolate(self, s, w, th, deriv):
        return _hermite_field(self._x, self._h, self.length, s, w, th, deriv)

    # -- the Bridge interface --------------------------------------------------------------
    @property
    def output_points(self) -> np.ndarray:
        """Every span's midspan (m from the left end)."""
        starts = np.concatenate([[0.0], np.cumsum(self.span_lengths)[:-1]])
        return starts + self.span_lengths / 2

    @property
    def n_spans(self) -> int:
        """Number of spans."""
        return self.span_lengths.size

    @property
    def mass(self) -> float:
        """Total mass (kg)."""
        return float(np.sum(self.mass_per_length * self.span_lengths))

    def mode_shapes(self, s: ArrayLike) -> np.ndarray:
        return self._interpolate(s, self._w, self._theta, deriv=False)

    def mode_slopes(self, s: ArrayLike) -> np.ndarray:
        return self._interpolate(s, self._w, self._theta, deriv=True)

    def _beam_influence(self, load_at, at):
        a, x = np.broadcast_arrays(np.asarray(load_at, float), np.asarray(at, float))
        # Maxwell-Betti: the deflection at x under a load at a is the one at a under a load
        # at x (K is symmetric, and so is the element's fixed-fixed solution), so solve for
        # the fewer distinct positions: an influence line at one point is one solve, not
        # one per load position (a static reference sweeps thousands of them).
        if np.unique(x).size < np.unique(a).size:
            a, x = x, a
        return self._beam_influence_solve(a, x)

    def _beam_influence_solve(self, a, x):
        shape = a.shape
        a, x = a.ravel(), x.ravel()
        _, ea, xia, on_a = self._locate(a)
        _, ex, xix, on_x = self._locate(x)
        # Consistent nodal loads of a unit downward point load, then the static solve: one
        # right-hand side per distinct load position
        loads, first, cols = np.unique(a, return_index=True, return_inverse=True)
        F = np.zeros((2 * self._x.size, loads.size))
        for k, N in enumerate(_hermite(xia[first], self._h[ea[first]], deriv=False)):
            F[2 * ea[first] + k, np.arange(loads.size)] = N
        u = scipy.linalg.cho_solve(self._K_factor, F[self._free])
        w, th = self._full(u)
        N1, N2, N3, N4 = _hermite(xix, self._h[ex], deriv=False)
        val = (N1 * w[ex, cols] + N2 * th[ex, cols] + N3 * w[ex + 1, cols]
               + N4 * th[ex + 1, cols])
        # Inside the loaded element, add the fixed-fixed solution of that element
        # (Roark, Table 8.1 case 1d): for x <= a, y = b^2 x^2 (3 a l - 3 a x - b x) / (6 EI l^3).
        same = ea == ex
        le = self._h[ea]
        pa, px = xia * le, xix * le
        lo, hi = np.minimum(pa, px), np.maximum(pa, px)
        # the point right of the load: mirror the element, load at le - pa, point at le - px
        flip = px > pa
        aa = np.where(flip, le - lo, hi)
        xx = np.where(flip, le - hi, lo)
        bb = le - aa
        local = (bb**2 * xx**2 * (3 * aa * le - 3 * aa * xx - bb * xx)
                 / (6 * self._EI_el[ea] * le**3))
        val = val + np.where(same, local, 0.0)
        return np.where(on_a & on_x, val, 0.0).reshape(shape)

    def __repr__(self) -> str:
        return (f"ContinuousBeam(span_lengths={self.span_lengths.tolist()}, "
                f"EI={self.EI.tolist()}, mass_per_length={self.mass_per_length.tolist()}, "
                f"supports={self.supports!r}, n_modes={self.n_modes}, "
                f"elements_per_span={self.elements_per_span})")
