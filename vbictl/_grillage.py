"""A slab-on-girder grillage in OpenSeesPy: the study notes' test bridges as decks.

Private, in the models layer (OpenSeesPy is the optional ``vbictl[fe]``); used by
:func:`vbictl.examples.notes_grillage_100ft`, the tests and the notebook
``notebooks/fe_modal_bridge.py``. It builds the kind of model a bridge engineer would
(Hambly, *Bridge Deck Behaviour*, 2nd ed., 1991, ch. 5; O'Brien & Keogh, *Bridge Deck
Analysis*, 1999, ch. 6):

* the deck in the horizontal plane (x along the span, y across, z up); only the
  out-of-plane degrees of freedom (``uz``, ``rx``, ``ry``) are free, the in-plane ones are
  restrained at every node, so no in-plane mode competes with the vertical ones;
* longitudinal members on the girder lines -- each girder (precast concrete or steel)
  composite with the slab over its tributary width, transformed to the girder's modulus
  with the modular ratio, the edge girders with the
  barriers' share (:attr:`GirderDeck.barrier_factor`) -- and on further lines
  (the wheel lines the vehicle paths follow, the barrier centroids), which carry their
  strip of slab: its own plate bending ``b t^3 / 12`` and torsion ``b t^3 / 6``
  (Hambly, eq. 5.6 for slab torsion); the slab's composite flange action is the girders';
* transverse members at every longitudinal station: slab strips (bending ``b t^3 / 12``,
  torsion ``b t^3 / 6``), plus the diaphragms (concrete rectangles or steel sections) at
  the supports and at equal bays within each span (default: midspan);
* mass on the longitudinal members (consistent), from the concrete's density over each
  line's tributary width, the girders and the barriers; the transverse members are
  massless (their slab is the longitudinal members' already) except for the diaphragms;
* bearings under the girders at every support (``uz`` restrained: simply supported
  spans, continuous over the piers). The grid is orthogonal: a skewed deck is modelled
  as a right one of the same span (its girders' span), the bearings not staggered.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ._opensees import opensees


@dataclass(frozen=True)
class GirderDeck:
    """The geometry and materials of a slab-on-girder deck (SI: m, Pa, kg/m^3).

    ``girder_lines`` are the girders' transverse positions; ``extra_lines`` further
    longitudinal grid lines (wheel lines); ``edges`` the deck's two edges. The girder is
    given by its area, second moment and centroid height above its soffit; the slab sits
    on its top (no haunch). Barriers (``barrier_width`` x ``barrier_height``) stand on
    both edges. ``density`` is the concrete's (slab, barriers, concrete diaphragms);
    ``girder_density`` and ``girder_poisson`` the girders' where they differ (steel).
    A diaphragm is a concrete rectangle ``diaphragm_width`` x ``diaphragm_depth`` (the
    default 0 x 0: no diaphragms) or, given ``diaphragm_section`` = ``(area, second
    moment, torsion constant)``, a section of the girders' material; ``diaphragm_bays`` is
    how many bays the diaphragms divide each span into (2: at the supports and midspan; 1:
    at the supports only). ``transverse_factor`` multiplies the stiffness of every
    transverse member -- the slab strips' bending, *and the diaphragms' bending*, which
    the members at the diaphragm stations carry together with their strip, ``tau (I_slab +
    I_d)`` -- and every torsional constant, longitudinal and transverse (the grillage's
    load-sharing stiffness; the examples' decks were calibrated so, their diaphragms
    bending ``tau`` times their sections' stiffness); ``barrier_factor`` the barriers'
    composite contribution to the edge girders (0: none); ``mass_factor`` every mass (a
    deck whose thickness, haunches or surfacing are not known).
    """

    span_lengths: tuple[float, ...]
    girder_lines: tuple[float, ...]
    edges: tuple[float, float]
    girder_area: float
    girder_inertia: float
    girder_centroid: float
    girder_depth: float
    girder_torsion: float
    slab_thickness: float
    barrier_width: float
    barrier_height: float
    E_girder: float
    E_deck: float
    diaphragm_width: float = 0.0
    diaphragm_depth: float = 0.0
    density: float = 2402.77  # 150 lb/ft^3, normal-weight reinforced concrete
    poisson: float = 0.2
    extra_lines: tuple[float, ...] = ()
    elements_per_span: int = 40
    transverse_factor: float = 1.0
    barrier_factor: float = 1.0
    diaphragm_bays: int = 2
    mass_factor: float = 1.0
    girder_density: float | None = None
    girder_poisson: float | None = None
    diaphragm_section: tuple[float, float, float] | None = None
    name: str = field(default="deck", compare=False)

    def factored(self, stiffness_factor: float = 1.0, barrier_factor: float = 1.0,
                 transverse_factor: float = 1.0, mass_factor: float = 1.0) -> GirderDeck:
        """The deck with the calibration's factors (:data:`FACTORS`): every modulus times
        ``stiffness_factor``, the others as the fields of those names -- what
        :func:`calibrate` tries, and what a stored calibration rebuilds."""
        return replace(self, E_girder=self.E_girder * stiffness_factor,
                       E_deck=self.E_deck * stiffness_factor, barrier_factor=barrier_factor,
                       transverse_factor=transverse_factor, mass_factor=mass_factor)

    # -- derived ------------------------------------------------------------------------------
    @property
    def lines(self) -> np.ndarray:
        """All longitudinal grid lines, sorted: the girders, the extra lines and the
        barriers' centroids."""
        lo, hi = self.edges
        barriers = (lo + self.barrier_width / 2, hi - self.barrier_width / 2)
        ys = np.array(sorted({*map(float, self.girder_lines), *map(float, self.extra_lines),
                              *barriers}))
        return ys

    def tributary(self) -> np.ndarray:
        """Width of deck each line carries: half-way to its neighbours, the edges outside."""
        ys = self.lines
        mid = np.concatenate([[self.edges[0]], (ys[1:] + ys[:-1]) / 2, [self.edges[1]]])
        return np.diff(mid)

    def composite(self, width: float, barrier: bool) -> tuple[float, float]:
        """``(area, inertia)`` of a girder with ``width`` of slab (and an edge barrier),
        transformed to the girder's concrete."""
        n = self.E_deck / self.E_girder
        t, d = self.slab_thickness, self.girder_depth
        parts = [(self.girder_area, self.girder_centroid, self.girder_inertia),
                 (n * width * t, d + t / 2, n * width * t**3 / 12)]
        if barrier and self.barrier_factor > 0:
            a = n * self.barrier_factor * self.barrier_width * self.barrier_height
            parts.append((a, d + t + self.barrier_height / 2, a * self.barrier_height**2 / 12))
        A = sum(p[0] for p in parts)
        y = sum(p[0] * p[1] for p in parts) / A
        return A, sum(p[2] + p[0] * (p[1] - y) ** 2 for p in parts)

    def stations(self) -> np.ndarray:
        """Longitudinal node stations (m), supports exactly on nodes."""
        ne = self.elements_per_span
        x = [0.0]
        for a in self.span_lengths:
            x += list(x[-1] + a * np.arange(1, ne + 1) / ne)
        x = np.array(x)
        x[np.arange(len(self.span_lengths) + 1) * ne] = np.concatenate(
            [[0.0], np.cumsum(self.span_lengths)])
        return x

    @property
    def girder_mass(self) -> float:
        """A girder's own mass per length (kg/m)."""
        rho = self.density if self.girder_density is None else self.girder_density
        return rho * self.girder_area

    @property
    def girder_torsion_factor(self) -> float:
        """The girder's shear modulus over the one every member is given,
        ``E_girder / (2 (1 + poisson))``."""
        nu = self.poisson if self.girder_poisson is None else self.girder_poisson
        return (1 + self.poisson) / (1 + nu)

    def diaphragm(self) -> tuple[float, float, float]:
        """``(second moment, torsion constant, mass per length)`` a diaphragm adds to a
        transverse member, the first two transformed to the girders' modulus."""
        if self.diaphragm_section is not None:
            area, inertia, torsion = self.diaphragm_section
            rho = self.density if self.girder_density is None else self.girder_density
            return inertia, self.girder_torsion_factor * torsion, rho * area
        # a rectangular concrete diaphragm between the girders (Roark, Table 10.7 case 4 for
        # its torsion constant, b d^3 (1/3 - 0.21 b/d (1 - b^4/(12 d^4))))
        n = self.E_deck / self.E_girder
        b, d = self.diaphragm_width, self.diaphragm_depth
        if b < 0 or d < 0:
            raise ValueError(f"diaphragm_width and diaphragm_depth must be >= 0 (0: no "
                             f"diaphragms), got {b!r} and {d!r} m")
        if b == 0 or d == 0:  # the defaults: no diaphragms, the slab strips alone
            return 0.0, 0.0, 0.0
        return (n * b * d**3 / 12,
                n * b**3 * d * (1 / 3 - 0.21 * b / d * (1 - b**4 / (12 * d**4))),
                self.density * b * d)

    def diaphragm_stations(self) -> np.ndarray:
        """Where the diaphragms are (m along the deck): the supports and the bays' ends."""
        ends = np.concatenate([[0.0], np.cumsum(self.span_lengths)])
        inner = [a + (b - a) * np.arange(1, self.diaphragm_bays) / self.diaphragm_bays
                 for a, b in zip(ends[:-1], ends[1:])]
        return np.concatenate([ends, *inner])

    @property
    def mass_per_length(self) -> float:
        """Total mass per length of the deck (kg/m), without diaphragms."""
        lo, hi = self.edges
        area = (hi - lo) * self.slab_thickness + 2 * self.barrier_width * self.barrier_height
        return self.mass_factor * (self.density * area
                                   + len(self.girder_lines) * self.girder_mass)


@dataclass
class Grillage:
    """The built model's node tags: ``node[i, k]`` on line ``i`` at station ``k``."""

    deck: GirderDeck
    x: np.ndarray
    y: np.ndarray
    node: np.ndarray

    def line(self, y: float) -> int:
        """Index of the grid line at transverse position ``y``."""
        i = int(np.argmin(np.abs(self.y - y)))
        if abs(self.y[i] - y) > 1e-6:
            raise ValueError(f"no grid line at y = {y:g} m; the lines are {self.y.round(4)}")
        return i

    def station(self, x: float) -> int:
        k = int(np.argmin(np.abs(self.x - x)))
        if abs(self.x[k] - x) > 1e-6:
            raise ValueError(f"no station at x = {x:g} m")
        return k

    def path(self, *ys) -> list:
        """A path along the lines at ``ys`` (one line, or the wheels of an axle): per
        station one node or a tuple of nodes, for :meth:`ModalBridge.from_opensees`."""
        idx = [self.line(y) for y in ys]
        nodes = self.node[idx].T
        return [int(n[0]) if len(idx) == 1 else tuple(int(v) for v in n) for n in nodes]


def build(deck: GirderDeck) -> Grillage:
    """Build the deck in OpenSeesPy (``ops.wipe`` first) and return its node tags."""
    ops = opensees()
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    x, y = deck.stations(), deck.lines
    node = np.arange(1, x.size * y.size + 1).reshape(y.size, x.size)
    supports = set((np.arange(len(deck.span_lengths) + 1) * deck.elements_per_span).tolist())
    girders = {int(np.argmin(np.abs(y - g))) for g in deck.girder_lines}
    for i, yi in enumerate(y):
        for k, xk in enumerate(x):
            tag = int(node[i, k])
            ops.node(tag, float(xk), float(yi), 0.0)
            # in-plane restrained everywhere; bearings (uz) under the girders at supports
            ops.fix(tag, 1, 1, int(i in girders and k in supports), 0, 0, 1)
    ops.geomTransf("Linear", 1, 0.0, 0.0, 1.0)
    ops.geomTransf("Linear", 2, 0.0, 0.0, 1.0)
    E, G = deck.E_girder, deck.E_girder / (2 * (1 + deck.poisson))
    n = deck.E_deck / deck.E_girder
    t = deck.slab_thickness
    tau = deck.transverse_factor
    trib = deck.tributary()
    ele = 0
    edge_girders = {min(girders), max(girders)}
    for i in range(y.size):
        area = trib[i] * t
        if i in girders:
            A, Ib = deck.composite(trib[i], barrier=i in edge_girders)
            J = deck.girder_torsion_factor * deck.girder_torsion + n * trib[i] * t**3 / 6
        else:
            A, Ib = n * trib[i] * t, n * trib[i] * t**3 / 12
            J = n * trib[i] * t**3 / 6
        if i in (0, y.size - 1):
            area += deck.barrier_width * deck.barrier_height
        mass = deck.density * area + (deck.girder_mass if i in girders else 0.0)
        mass *= deck.mass_factor
        for k in range(x.size - 1):
            ele += 1
            ops.element("elasticBeamColumn", ele, int(node[i, k]), int(node[i, k + 1]), A, E, G,
                        tau * J, Ib, Ib, 1, "-mass", mass, "-cMass")
    dx = np.diff(x)
    strip = np.concatenate([[dx[0] / 2], (dx[1:] + dx[:-1]) / 2, [dx[-1] / 2]])
    diaphragm_at = {int(np.argmin(np.abs(x - s))) for s in deck.diaphragm_stations()}
    I_d, J_d, m_d = deck.diaphragm()
    m_d *= deck.mass_factor
    g_lo, g_hi = min(girders), max(girders)
    for k in range(x.size):
        Ib = n * strip[k] * t**3 / 12
        J = n * strip[k] * t**3 / 6
        mass = 0.0
        for i in range(y.size - 1):
            Ibk, Jk, mk = Ib, J, mass
            if k in diaphragm_at and g_lo <= i < g_hi:
                # tau scales the diaphragm with its strip (GirderDeck's docstring): the
                # examples' decks were calibrated with it so, and their factors hold only so
                Ibk, Jk, mk = Ib + I_d, J + J_d, m_d
            ele += 1
            ops.element("elasticBeamColumn", ele, int(node[i, k]), int(node[i + 1, k]),
                        n * strip[k] * t, E, G, tau * Jk, tau * Ibk, tau * Ibk, 2, "-mass", mk)
    return Grillage(deck, x, y, node)


def static_deflections(grid: Grillage, loads: dict, at: list) -> np.ndarray:
    """Vertical deflections (m, upward) at nodes ``at`` under nodal vertical ``loads``
    (node tag -> N, upward positive), by one static OpenSees solve."""
    ops = opensees()
    ops.timeSeries("Constant", 1)
    ops.pattern("Plain", 1, 1)
    for tag, p in loads.items():
        ops.load(int(tag), 0.0, 0.0, float(p), 0.0, 0.0, 0.0)
    ops.wipeAnalysis()
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system("BandSPD")
    ops.algorithm("Linear")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise RuntimeError("the grillage's static solve failed")
    w = np.array([ops.nodeDisp(int(tag), 3) for tag in at])
    ops.remove("loadPattern", 1)
    ops.remove("timeSeries", 1)
    ops.wipeAnalysis()
    ops.reset()
    return w


def midspan_stiffness(grid: Grillage, wheels, girder: int, span: int = 0) -> float:
    """Point stiffness (N/m) of girder ``girder`` (0-based) at the midspan of ``span``
    under a unit load split over wheel lines ``wheels`` there: the notes' K_mid."""
    ends = np.concatenate([[0.0], np.cumsum(grid.deck.span_lengths)])
    k = grid.station((ends[span] + ends[span + 1]) / 2)
    loads = {int(grid.node[grid.line(yw), k]): -1.0 / len(wheels) for yw in wheels}
    g = grid.line(sorted(grid.deck.girder_lines)[girder])
    return -1.0 / float(static_deflections(grid, loads, [grid.node[g, k]])[0])


def first_frequency(grid: Grillage) -> float:
    """The lowest natural frequency (Hz) of the built model."""
    ops = opensees()
    ops.wipeAnalysis()
    lam = ops.eigen(1)
    ops.wipeAnalysis()
    return float(np.sqrt(lam[0]) / (2 * np.pi))


#: The calibration's factors: start, lower and upper bound.
FACTORS = {"stiffness_factor": (1.3, 0.3, 3.0), "barrier_factor": (0.3, 1e-3, 2.0),
           "transverse_factor": (3.0, 0.1, 100.0), "mass_factor": (1.0, 0.3, 3.0)}


def calibrate(deck: GirderDeck, frequency: float, stiffness: list,
              fit: tuple[str, ...] = ("stiffness_factor", "barrier_factor",
                                      "transverse_factor"),
              held: dict | None = None) -> tuple[dict, np.ndarray]:
    """Fit factors of ``deck`` to its first frequency and midspan stiffnesses.

    ``stiffness``: ``(wheel lines, girder index, K_mid (N/m))`` triples. The factors
    (:data:`FACTORS`) -- all moduli (``stiffness_factor``), the barriers' composite share,
    the transverse members' (slab strips' and diaphragms') bending and every torsional
    constant (``transverse_factor``, as in :class:`GirderDeck`) and all masses -- named
    in ``fit`` minimise the squared logarithmic misfits (``scipy.optimize.least_squares``,
    bounded); the others are held at ``held``'s values, or 1. Returns all the factors and
    the residuals (relative misfits, frequency first).
    """
    import scipy.optimize

    held = dict(held or {})

    def factors(p):
        values = {name: float(held.get(name, 1.0)) for name in FACTORS}
        values.update({name: float(v) for name, v in zip(fit, np.exp(p))})
        return values

    def residuals(p):
        grid = build(deck.factored(**factors(p)))
        out = [np.log(first_frequency(grid) / frequency)]
        out += [np.log(midspan_stiffness(grid, w, g) / k) for w, g, k in stiffness]
        return out

    start, lower, upper = np.log([FACTORS[name] for name in fit]).T
    sol = scipy.optimize.least_squares(residuals, start, diff_step=1e-3,
                                       bounds=(lower, upper))
    return factors(sol.x), np.expm1(sol.fun)
