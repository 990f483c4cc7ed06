"""The study notes' parameter sets, as ready-made models (US customary in, SI inside).

These are the bridges, vehicles and speeds the notes' studies use; the demo, the
notebooks and the tests build on them so the numbers live in one place. The notes'
measured and artificial profiles are reference files, read with :mod:`vbictl.datasets`
(e.g. ``datasets.load_profile("i76/I76-span3.csv")``, the notes' "real profile, I76
span 3").

Examples
--------
>>> from vbictl import examples
>>> round(float(examples.notes_bridge_140ft().frequencies[0]), 3)
3.0
>>> round(float(examples.notes_test_truck().frequencies[0]), 2)
3.2
"""

from __future__ import annotations

import numpy as np

from .bridges import ContinuousBeam, SimplySupportedBeam
from .units import ft, inch, kip, ksi, lbf, slinch
from .vehicles import SprungMass

__all__ = ["notes_bridge_140ft", "notes_bridge_200ft", "notes_bridge_40ft",
           "notes_test_truck", "notes_benchmark_truck", "notes_fe_vehicle",
           "notes_grillage_40ft", "notes_grillage_100ft", "notes_grillage_140ft",
           "notes_fe_line", "notes_line_100ft", "NOTES_40FT", "NOTES_100FT", "NOTES_140FT",
           "NOTES_SPEED", "NOTES_APPROACH", "NOTES_BRIDGE_START"]

#: The notes' test speed, 720 in/s (41 mph); the faster runs use 1080 in/s.
NOTES_SPEED = 720 * inch
#: Length of approach profile before the bridge in the notes' IRI studies (100 ft).
NOTES_APPROACH = 100 * ft
#: Where the bridge starts on the notes' validation profiles (320 ft).
NOTES_BRIDGE_START = 320 * ft


def notes_bridge_140ft(n_modes: int = 1, damping_ratio: float = 0.0) -> SimplySupportedBeam:
    """The 140 ft span: EI = 34.5908e12 lb in^2, 2000 slinch in all -> f1 = 3.000 Hz.

    Parameters
    ----------
    n_modes : int
        Sine modes kept.
    damping_ratio : float
        Modal damping ratio (the notes: none).

    Examples
    --------
    >>> notes_bridge_140ft(n_modes=3).frequencies.round(2).tolist()
    [3.0, 12.0, 27.0]
    """
    L = 140 * ft
    return SimplySupportedBeam(L, 34.5908e12 * lbf * inch**2, 2000 * slinch / L,
                               damping_ratio=damping_ratio, n_modes=n_modes)


def notes_bridge_200ft(n_modes: int = 1, damping_ratio: float = 0.0) -> SimplySupportedBeam:
    """The benchmarking span: 200 ft, E x I = 576000 x 700 ft^4, 11 kip/ft of weight.

    The notes print the modulus as "576000 lb/ft2"; read literally (4000 psi)
    the span would vibrate at 0.04 Hz. 576000 *kip*/ft^2 is 4000 ksi, a concrete
    modulus, and gives 1.35 Hz, a normal first frequency for 200 ft -- so that
    is the reading used here.

    Parameters
    ----------
    n_modes : int
        Sine modes kept.
    damping_ratio : float
        Modal damping ratio.

    Examples
    --------
    >>> round(float(notes_bridge_200ft().frequencies[0]), 3)
    1.348
    """
    L = 200 * ft
    EI = 576000 * kip / ft**2 * 700 * ft**4
    mass_per_length = 11 * kip / ft / 9.80665
    return SimplySupportedBeam(L, EI, mass_per_length, damping_ratio=damping_ratio,
                               n_modes=n_modes)


def notes_bridge_40ft(calibration: str = "mode", stiffness_factor: float = 1.0,
                      n_modes: int = 1) -> SimplySupportedBeam:
    """The 40 ft span from its measured midspan stiffness 587723 lb/in and 9.94 Hz
    (the notes' ``bridge2beam``; their scripts used the "mode" calibration).

    Parameters
    ----------
    calibration : {"mode", "beam"}
        See :meth:`~vbictl.SimplySupportedBeam.from_midspan_stiffness`.
    stiffness_factor : float
        Multiplies the measured stiffness (the notes tried 1.04, 1.12, 4.07).
    n_modes : int
        Sine modes kept.

    Examples
    --------
    >>> round(float(notes_bridge_40ft(stiffness_factor=1.12).frequencies[0]), 2)
    9.94
    """
    return SimplySupportedBeam.from_midspan_stiffness(
        40 * ft, 9.94, 587723 * lbf / inch, calibration=calibration,
        stiffness_factor=stiffness_factor, n_modes=n_modes)


def notes_test_truck() -> SprungMass:
    """The test truck: 200 slinch, 3.2 Hz (80852 lb/in), 20 % damping.

    Examples
    --------
    >>> from vbictl.units import lbf, inch
    >>> round(notes_test_truck().stiffness / (lbf / inch))
    80852
    """
    return SprungMass.from_frequency(200 * slinch, 3.2, 0.2)


def notes_benchmark_truck() -> SprungMass:
    """The benchmarking vehicle: 100 kip, 10 kip/ft, 100 % damping ratio (as the notes say).

    Examples
    --------
    >>> from vbictl.units import kip
    >>> round(notes_benchmark_truck().weight / kip, 6)
    100.0
    """
    m = 100 * kip / 9.80665
    k = 10 * kip / ft
    return SprungMass.from_damping_ratio(m, k, 1.0)


# --------------------------------------------------------------------------- 3D FE test cases
#: The notes' 100 ft FE test bridge (``../shared/reference/fe-models.md``): Maryland
#: structure 80053010, 5 AASHTO Type IV girders, 9.5 in deck, 4 ft x 2 ft barriers,
#: diaphragms at midspan and span ends, one or two 100 ft spans. ``paths``: the vehicle
#: paths' distance from the exterior girder (m); ``k_mid``: the midspan stiffness (N/m) of
#: the girder nearest each path under twin loads 6 ft apart, keyed by the number of spans;
#: ``nearest``: those girders (1-based), as the source lists them. The two-span list is
#: one girder further in for paths 1 and 2 than the geometry allows (a path 4 ft from
#: girder 1 cannot be nearest girder 2); the grillage calibrated to the single span
#: matches the two-span K_mid at the geometrically nearest girders 1, 2, 3 to +2.3 %,
#: +2.0 %, +1.8 % and at the listed 2, 3, 3 only to +24 %, +13 %, +1.8 %, so the
#: amplifications use the geometrically nearest girders for both. ``vehicles``: the
#: notes' FE vehicles run on it (:func:`notes_fe_vehicle`); ``path_starts``: where each
#: path enters the bridge on the validation profiles (m).
NOTES_100FT = {
    "span": 100 * ft, "f1": 3.99, "paths": (4 * ft, 10.5 * ft, 16.5 * ft),
    "wheel_spacing": 6 * ft,
    "k_mid": {1: tuple(k * lbf / inch for k in (497527, 639676, 667262)),
              2: tuple(k * lbf / inch for k in (668815, 822043, 837570))},
    "nearest": {1: (1, 2, 3), 2: (2, 3, 3)},
    "vehicles": (2, 4), "path_starts": (NOTES_BRIDGE_START,) * 3,
}

#: The notes' 40 ft FE test bridge (fe-models.md): Maryland structure 70042010, 7 rolled
#: wide-flange girders, channel diaphragms, 8.5 in deck, 32 in x 19 in barriers, simply
#: supported spans skewed 15 deg (16 deg in the model), one span or two; f1 9.95 Hz
#: (``f1_2_spans`` 9.98 Hz). Path 1 is over girder 2, path 2 16 ft across from girder 1,
#: nearest girder 3; on the validation profiles they start at 3864 in and 3894.84 in
#: (the bridge at 3840 in), 24 in and 54.84 in after girder 1's bearing: 2/7 of their
#: distance across it at tan(15.95 deg), the model's skew, if path 1 -- girder 2 -- is
#: 7 ft across. That is the girder spacing taken (``paths`` holds it), and the twin loads
#: of K_mid are taken 6 ft apart as the other bridges'.
NOTES_40FT = {
    "span": 40 * ft, "f1": 9.95, "f1_2_spans": 9.98, "paths": (7 * ft, 16 * ft),
    "wheel_spacing": 6 * ft,
    "k_mid": {1: tuple(k * lbf / inch for k in (587723, 524293)),
              2: tuple(k * lbf / inch for k in (721006, 661235))},
    "nearest": {1: (2, 3), 2: (2, 3)},
    "vehicles": (1, 4), "path_starts": (3864 * inch, 3894.84 * inch), "skew_deg": 16.0,
}

#: The notes' 140 ft FE test bridge (fe-models.md): on I-76, a multi-girder highway
#: bridge on steel plate girders, cross-frames tuned to its torsional modes, one span or
#: two; f1 2.08 Hz; one path, over girder 2 (``paths``: at the girder spacing assumed in
#: :func:`notes_grillage_140ft`), twin loads 6 ft apart taken as the other bridges'.
NOTES_140FT = {
    "span": 140 * ft, "f1": 2.08, "paths": (9 * ft,), "wheel_spacing": 6 * ft,
    "k_mid": {1: (222278 * lbf / inch,), 2: (246992 * lbf / inch,)},
    "nearest": {1: (2,), 2: (2,)},
    "vehicles": (3, 4), "path_starts": (NOTES_BRIDGE_START,),
}

#: The notes' FE vehicles (fe-models.md): 200 slinch sprung masses, (k lb/in, c lb s/in).
#: Vehicle 1 is the source's 879 290 lb/in; the notes' 40 ft script writes kt = 879292,
#: which the built-in "truck-10.5hz" keeps (2e-6 apart: both as their sources give them).
_FE_VEHICLES = {1: (879290, 2652.23), 2: (161500, 1136.67), 3: (49846, 631.48),
                4: (61902.2, 1407.43)}

def _plate_girder(web: tuple[float, float], top: tuple[float, float],
                  bottom: tuple[float, float]) -> dict:
    """A welded I girder's GirderDeck inputs from its plates, ``(width, thickness)`` in
    inches, the web's width its depth: area, second moment, centroid above the soffit,
    depth and torsion constant (thin rectangles, sum of b t^3 / 3)."""
    (bw, tw), (bt, tt), (bb, tb) = web, top, bottom
    parts = [(bb * tb, tb / 2, bb * tb**3 / 12), (bw * tw, tb + bw / 2, tw * bw**3 / 12),
             (bt * tt, tb + bw + tt / 2, bt * tt**3 / 12)]
    A = sum(a for a, _, _ in parts)
    c = sum(a * y for a, y, _ in parts) / A
    return {"girder_area": A * inch**2,
            "girder_inertia": sum(i + a * (y - c) ** 2 for a, y, i in parts) * inch**4,
            "girder_centroid": c * inch, "girder_depth": (tb + bw + tt) * inch,
            "girder_torsion": sum(b * t**3 / 3 for b, t in (web, top, bottom)) * inch**4}


#: Steel: E 29 000 ksi, Poisson's ratio 0.3, 490 lb/ft^3.
_STEEL = {"E_girder": 29000 * ksi, "girder_poisson": 0.3, "girder_density": 7849.0}

#: Each deck's :class:`vbictl._grillage.GirderDeck` inputs besides the spans and the grid:
#: the source's facts and what it does not give, assumed (see the notes_grillage_*
#: functions), and the three factors calibrated to f1 and the 1-span K_mid (least squares
#: on their logarithms; tests/test_fe_bridges.py and tests/test_modal.py check them, and
#: re-derive them in slow tests). Residuals (f1 first): 100 ft 0.08 %, 0.11 %, -0.34 %,
#: 0.20 %; 40 ft and 140 ft < 1e-4 % (as many factors as facts).
_DECK_100FT = {
    "n_girders": 5, "girder_spacing": 8.5 * ft, "overhang": 3 * ft,
    "girder_area": 789 * inch**2, "girder_inertia": 260741 * inch**4,
    "girder_centroid": 24.73 * inch, "girder_depth": 54 * inch,
    "girder_torsion": 27600 * inch**4, "slab_thickness": 9.5 * inch,
    "barrier_width": 2 * ft, "barrier_height": 4 * ft,
    "diaphragm_width": 8 * inch, "diaphragm_depth": 45 * inch,
    "E_girder": 57 * np.sqrt(6000) * ksi, "E_deck": 57 * np.sqrt(4000) * ksi,
    "calibrated": {"stiffness_factor": 1.48024, "barrier_factor": 0.631708,
                   "transverse_factor": 2.381142},
}
_DECK_40FT = {
    "n_girders": 7, "girder_spacing": 7 * ft, "overhang": 3 * ft,
    # W30x108 (AISC Manual, 15th ed., Table 1-1): A, Ix, d, J
    "girder_area": 31.7 * inch**2, "girder_inertia": 4470 * inch**4,
    "girder_centroid": 29.8 / 2 * inch, "girder_depth": 29.8 * inch,
    "girder_torsion": 4.99 * inch**4, "slab_thickness": 8.5 * inch,
    "barrier_width": 19 * inch, "barrier_height": 32 * inch,
    # C15x33.9 channels (Table 1-5): A, Ix, J
    "diaphragm_section": (10.0 * inch**2, 315 * inch**4, 1.01 * inch**4),
    **_STEEL, "E_deck": 57 * np.sqrt(4000) * ksi,
    "calibrated": {"stiffness_factor": 0.954047, "barrier_factor": 0.392237,
                   "transverse_factor": 2.398591},
}
_DECK_140FT = {
    "n_girders": 7, "girder_spacing": 9 * ft, "overhang": 3 * ft,
    **_plate_girder(web=(72, 0.5625), top=(18, 1.25), bottom=(20, 2.0)),
    "slab_thickness": 8.5 * inch,
    "barrier_width": 19 * inch, "barrier_height": 32 * inch,
    # X cross-frames of L5x5x1/2 angles (A 4.79 in^2) every 17.5 ft, as equivalent beams:
    # the chords 60 in apart, I = 2 A (h / 2)^2; the four angles' mass; the angles' torsion
    "diaphragm_section": (4.4 * 4.79 * inch**2, 2 * 4.79 * 30**2 * inch**4, 1.6 * inch**4),
    "diaphragm_bays": 8,
    **_STEEL, "E_deck": 57 * np.sqrt(4000) * ksi,
    # one path, two facts: the barriers' share and the transverse factor held at the
    # means of the 100 ft's and 40 ft's fits (0.63, 0.39; 2.38, 2.40), the moduli and
    # the masses fitted
    "calibrated": {"stiffness_factor": 0.965224, "barrier_factor": 0.51,
                   "transverse_factor": 2.39, "mass_factor": 1.345264},
}
#: facts and deck inputs by span (ft)
_FE_BRIDGES = {40: (NOTES_40FT, _DECK_40FT), 100: (NOTES_100FT, _DECK_100FT),
               140: (NOTES_140FT, _DECK_140FT)}


def notes_fe_vehicle(number: int) -> SprungMass:
    """Vehicle 1, 2, 3 or 4 of the notes' 3D FE validation: 200 slinch on a damped spring.

    Parameters
    ----------
    number : {1, 2, 3, 4}
        1: 10.5 Hz (the 40 ft bridge), 2: 4.5 Hz (100 ft), 3: 2.5 Hz (140 ft), 4: 2.8 Hz
        at 20 % damping (all bridges).

    Examples
    --------
    >>> [round(float(notes_fe_vehicle(k).frequencies[0]), 2) for k in (1, 2, 3, 4)]
    [10.5, 4.5, 2.5, 2.8]
    """
    if number not in _FE_VEHICLES:
        raise ValueError(f"number must be 1, 2, 3 or 4, got {number!r}")
    k, c = _FE_VEHICLES[number]
    return SprungMass(200 * slinch, k * lbf / inch, c * lbf / inch)


def _fe_bridge(bridge: int, n_spans: int) -> tuple[dict, dict]:
    if bridge not in _FE_BRIDGES:
        raise ValueError(f"bridge must be 40, 100 or 140 (ft), got {bridge!r}")
    if n_spans not in (1, 2):
        raise ValueError(f"n_spans must be 1 or 2, got {n_spans!r}")
    return _FE_BRIDGES[bridge]


def _notes_deck(bridge: int, n_spans: int, elements_per_span: int = 40,
                calibrated: bool = True):
    """The ``bridge`` ft deck as a :class:`vbictl._grillage.GirderDeck` (OpenSees not
    needed): girder 1 at y = 0, the wheel lines of every path as extra grid lines."""
    from ._grillage import GirderDeck

    facts, inputs = _fe_bridge(bridge, n_spans)
    a = dict(inputs)
    n, S, overhang = a.pop("n_girders"), a.pop("girder_spacing"), a.pop("overhang")
    factors = a.pop("calibrated")
    w = facts["wheel_spacing"]
    wheels = sorted({round(p + sgn * w / 2, 9) for p in facts["paths"] for sgn in (-1, 1)})
    deck = GirderDeck(
        span_lengths=(facts["span"],) * n_spans, girder_lines=tuple(S * np.arange(n)),
        edges=(-overhang, (n - 1) * S + overhang), extra_lines=tuple(wheels),
        elements_per_span=elements_per_span, name=f"{bridge} ft, {n_spans} span(s)", **a)
    return deck.factored(**factors) if calibrated else deck


def _deck_100ft(n_spans: int, elements_per_span: int = 40, calibrated: bool = True):
    """The 100 ft deck as a :class:`vbictl._grillage.GirderDeck` (OpenSees not needed)."""
    return _notes_deck(100, n_spans, elements_per_span, calibrated)


def _notes_grillage(bridge: int, n_spans: int, n_modes: int, elements_per_span: int,
                    damping_ratio: float):
    """The ``bridge`` ft deck built in OpenSees, read as a ModalBridge with its paths
    (axles of two wheel lines) and every girder's midspan as response points."""
    from . import _grillage
    from .modal import ModalBridge

    facts = _fe_bridge(bridge, n_spans)[0]
    deck = _notes_deck(bridge, n_spans, elements_per_span)
    grid = _grillage.build(deck)
    w = facts["wheel_spacing"]
    paths = {f"path {i + 1}": grid.path(p - w / 2, p + w / 2)
             for i, p in enumerate(facts["paths"])}
    ends = np.concatenate([[0.0], np.cumsum(deck.span_lengths)])
    points = {}
    for m in range(n_spans):
        k = grid.station((ends[m] + ends[m + 1]) / 2)
        for g, y in enumerate(deck.girder_lines):
            label = f"girder {g + 1} midspan" if n_spans == 1 else \
                f"girder {g + 1} span {m + 1} midspan"
            points[label] = int(grid.node[grid.line(y), k])
    return ModalBridge.from_opensees(paths, points, n_modes, damping_ratio=damping_ratio)


def notes_grillage_100ft(n_spans: int = 1, n_modes: int = 30, elements_per_span: int = 40,
                         damping_ratio: float = 0.0):
    """The notes' 100 ft FE test bridge as an OpenSees grillage's :class:`~vbictl.ModalBridge`.

    Needs OpenSeesPy (``pip install vbictl[fe]``). Five girder lines, the slab on wheel
    lines and barrier lines between them, transverse slab strips every
    ``span / elements_per_span`` and diaphragms at the supports and midspans
    (``vbictl._grillage``). Its paths are the notes' three, ``"path 1"``, ``"path 2"``,
    ``"path 3"`` at 4, 10.5 and 16.5 ft from the exterior girder, each an axle of two wheels
    6 ft apart (the twin loads of the notes' K_mid): the vehicle follows their mean
    deflection and its force splits equally. Response points ``"girder k midspan"``
    (``"girder k span m midspan"`` for two spans), with the FE static influence.

    What the source (``../shared/reference/fe-models.md``) does not give is assumed: girder
    spacing 8.5 ft (path 1 then nearest girder 1, path 3 nearest girder 3) and 3 ft
    overhangs (a 40 ft deck, 36 ft between the barriers); the published Type IV centroid
    24.73 in above the soffit; no haunch; girder torsion constant 27 600 in^4 (thin
    rectangles of the bulb section); 8 x 45 in concrete diaphragms; 150 lb/ft^3 concrete
    everywhere; girder and deck moduli 57 sqrt(f'c) ksi for 6 and 4 ksi (ACI 318). Three
    factors are then calibrated to f1 = 3.99 Hz and the single span's three K_mid: all
    moduli x 1.480, the barriers' composite share 0.632, the transverse and torsional
    stiffness x 2.381 (fitted to 0.35 %; the factor scales the diaphragms' bending with the
    slab strips', so the 8 x 45 in diaphragms bend as 2.381 times that section). Two spans
    use the same deck, not fitted again: their K_mid at the girders nearest the paths come
    out +2.3 %, +2.0 %, +1.8 % high.

    Parameters
    ----------
    n_spans : {1, 2}
    n_modes : int
        Modes kept (the lowest; default 30).
    elements_per_span : int
        Longitudinal elements per span (default 40, 2.5 ft).
    damping_ratio : float
        Modal damping ratio (the FE's is not recorded; default 0, as the notes' runs).

    Returns
    -------
    ModalBridge

    Examples
    --------
    >>> import pytest
    >>> _ = pytest.importorskip("openseespy.opensees")
    >>> b = notes_grillage_100ft(n_modes=4, elements_per_span=20)
    >>> b.paths, round(float(b.frequencies[0]), 2)
    (('path 1', 'path 2', 'path 3'), 3.99)
    """
    return _notes_grillage(100, n_spans, n_modes, elements_per_span, damping_ratio)


def notes_grillage_40ft(n_spans: int = 1, n_modes: int = 30, elements_per_span: int = 40,
                        damping_ratio: float = 0.0):
    """The notes' 40 ft FE test bridge as an OpenSees grillage's :class:`~vbictl.ModalBridge`.

    Needs OpenSeesPy (``pip install vbictl[fe]``). Built as
    :func:`notes_grillage_100ft` is: seven girder lines, wheel and barrier lines, slab
    strips every ``span / elements_per_span``, diaphragms at the supports and midspans.
    Its paths are the notes' two, ``"path 1"`` over girder 2 and ``"path 2"`` 16 ft from
    girder 1 (nearest girder 3), each an axle of two wheels 6 ft apart; response points
    ``"girder k midspan"`` (``"girder k span m midspan"`` for two spans).

    What the source (``../shared/reference/fe-models.md``) does not give is assumed:
    girder spacing 7 ft (from the skewed path starts, see :data:`NOTES_40FT`) and 3 ft
    overhangs (a 48 ft deck); W30x108 girders (AISC; the source says rolled wide-flange),
    no haunch; C15x33.9 channel diaphragms at the supports and midspans; steel E
    29 000 ksi, 490 lb/ft^3; 4 ksi deck concrete (57 sqrt(f'c) ksi), 150 lb/ft^3. The skew
    (15 deg, 16 in the FE model) is not modelled: the grid is right, each girder spanning
    40 ft; the validation cases enter each path at its own skewed start instead
    (``NOTES_40FT["path_starts"]``). Three factors are calibrated to f1 = 9.95 Hz and the
    single span's two K_mid (exactly: three facts): all moduli x 0.954, the barriers'
    composite share 0.392, the transverse and torsional stiffness x 2.399 (the channel
    diaphragms' bending included, as :class:`vbictl._grillage.GirderDeck` scales it). Two spans
    (continuous, as the source's two-span K_mid, 23 and 26 % above the single span's,
    imply) use the same deck, not fitted again: f1 9.953 Hz, 0.27 % below the source's
    9.98 Hz, and K_mid +4.8 % and +2.4 % at girders 2 and 3.

    Parameters
    ----------
    n_spans : {1, 2}
    n_modes : int
        Modes kept (the lowest; default 30, to 110 Hz on one span; the FE runs used
        10). Vehicle 1's spring (1.5e8 N/m) is stiffer than the deck under it, and its
        crossings converge slowly in the modes: the validation notebook keeps 120 (to
        455 Hz), within 0.7 % (one span) and 1.6 % (two) of 200 in amplification.
    elements_per_span : int
        Longitudinal elements per span (default 40, 1 ft).
    damping_ratio : float
        Modal damping ratio (the FE's is not recorded; default 0, as the notes' runs).

    Returns
    -------
    ModalBridge

    Examples
    --------
    >>> import pytest
    >>> _ = pytest.importorskip("openseespy.opensees")
    >>> b = notes_grillage_40ft(n_modes=4, elements_per_span=20)
    >>> b.paths, round(float(b.frequencies[0]), 2)
    (('path 1', 'path 2'), 9.95)
    """
    return _notes_grillage(40, n_spans, n_modes, elements_per_span, damping_ratio)


def notes_grillage_140ft(n_spans: int = 1, n_modes: int = 30, elements_per_span: int = 40,
                         damping_ratio: float = 0.0):
    """The notes' 140 ft FE test bridge as an OpenSees grillage's :class:`~vbictl.ModalBridge`.

    Needs OpenSeesPy (``pip install vbictl[fe]``). Built as
    :func:`notes_grillage_100ft` is, on seven steel plate girders with cross-frames every
    17.5 ft. One path, ``"path 1"``, over girder 2, an axle of two wheels 6 ft apart;
    response points ``"girder k midspan"`` (``"girder k span m midspan"`` for two spans).

    The source (``../shared/reference/fe-models.md``) gives only the plate girders, f1 =
    2.08 Hz and girder 2's K_mid; everything else is assumed: seven girders at 9 ft, 3 ft
    overhangs (a 60 ft deck); welded plate girders, web 72 x 9/16 in, flanges 18 x 1 1/4 in
    (top) and 20 x 2 in (bottom), no haunch; an 8.5 in deck of 4 ksi concrete and 32 x 19
    in barriers (the 40 ft bridge's); X cross-frames of L5x5x1/2 angles as equivalent
    beams (chords 60 in apart) at the supports and every 17.5 ft; steel and concrete as
    for the 40 ft bridge. One path gives two facts for the three factors of the other
    decks, and the transverse sharing this K_mid needs is out of reach of that deck's
    mass (the factor would be about x 56): so the barriers' share and the transverse factor are
    held at the means of the 100 ft's and 40 ft's fits (0.51, 2.39), and all moduli and
    all masses are fitted (exactly): x 0.965 and x 1.345 -- a deck 35 % heavier than its
    slab, barriers and steel (58 lb/ft^2 more: haunches, forms, surfacing the source does
    not give). Two spans (continuous) use the same deck, not fitted again: f1 2.080 Hz,
    K_mid +23 %: the source's two-span K_mid is only 11 % above its single span's, where
    continuity gives 37 % on this deck (and 26 to 34 % on the source's 100 ft bridge).

    Parameters
    ----------
    n_spans : {1, 2}
    n_modes : int
        Modes kept (the lowest; default 30, to 48 Hz on one span).
    elements_per_span : int
        Longitudinal elements per span (default 40, 3.5 ft).
    damping_ratio : float
        Modal damping ratio (the FE's is not recorded; default 0, as the notes' runs).

    Returns
    -------
    ModalBridge

    Examples
    --------
    >>> import pytest
    >>> _ = pytest.importorskip("openseespy.opensees")
    >>> b = notes_grillage_140ft(n_modes=4, elements_per_span=16)
    >>> b.paths, round(float(b.frequencies[0]), 2)
    (('path 1',), 2.08)
    """
    return _notes_grillage(140, n_spans, n_modes, elements_per_span, damping_ratio)


def notes_fe_line(bridge: int, path: int = 1, n_spans: int = 1, calibration: str = "mode",
                  n_modes: int | None = None, stiffness_factor: float = 1.0
                  ) -> ContinuousBeam:
    """The line model of one of the notes' FE test bridges for one path, calibrated the
    notes' way.

    ``bridge2beam`` on the path's K_mid and the bridge's f1
    (:meth:`~vbictl.ContinuousBeam.from_midspan_stiffness`, the notes' scripts' ``"mode"``
    calibration by default): ``NOTES_40FT``, ``NOTES_100FT`` or ``NOTES_140FT``'s
    ``k_mid`` and ``f1`` (for two spans of the 40 ft bridge its ``f1_2_spans``, 9.98 Hz).
    Two spans are two equal continuous spans, K_mid at the first.

    Parameters
    ----------
    bridge : {40, 100, 140}
        The span (ft).
    path : int
        1 to the bridge's number of paths (40 ft: 2, 100 ft: 3, 140 ft: 1).
    n_spans : {1, 2}
    calibration : {"mode", "beam"}
    n_modes : int, optional
        Default one per span.
    stiffness_factor : float
        Multiplies K_mid.

    Examples
    --------
    >>> from vbictl.units import lbf, inch
    >>> b = notes_fe_line(40, path=2)
    >>> round(float(b.frequencies[0]), 2), round(1 / b.static_deflection(1.0) / (lbf / inch))
    (9.95, 524293)
    >>> round(float(notes_fe_line(40, path=2, n_spans=2).frequencies[0]), 2)
    9.98
    """
    facts = _fe_bridge(bridge, n_spans)[0]
    n_paths = len(facts["paths"])
    if path not in range(1, n_paths + 1):
        raise ValueError(f"the {bridge} ft bridge's paths are 1 to {n_paths}, got {path!r}")
    f1 = facts.get("f1_2_spans", facts["f1"]) if n_spans == 2 else facts["f1"]
    return ContinuousBeam.from_midspan_stiffness(
        [facts["span"]] * n_spans, f1, facts["k_mid"][n_spans][path - 1],
        calibration=calibration, stiffness_factor=stiffness_factor, span=0, n_modes=n_modes)


def notes_line_100ft(path: int = 1, n_spans: int = 1, calibration: str = "mode",
                     n_modes: int | None = None, stiffness_factor: float = 1.0
                     ) -> ContinuousBeam:
    """The line model of the 100 ft bridge for one path, calibrated the notes' way:
    ``notes_fe_line(100, ...)``.

    ``bridge2beam`` on the path's K_mid and f1 = 3.99 Hz
    (:meth:`~vbictl.ContinuousBeam.from_midspan_stiffness`, the notes' scripts' ``"mode"``
    calibration by default); two spans are two equal continuous spans, K_mid at the first.

    Parameters
    ----------
    path : {1, 2, 3}
    n_spans : {1, 2}
    calibration : {"mode", "beam"}
    n_modes : int, optional
        Default one per span.
    stiffness_factor : float
        Multiplies K_mid.

    Examples
    --------
    >>> from vbictl.units import lbf, inch
    >>> b = notes_line_100ft(path=3)
    >>> round(float(b.frequencies[0]), 2), round(1 / b.static_deflection(1.0) / (lbf / inch))
    (3.99, 667262)
    """
    return notes_fe_line(100, path, n_spans, calibration, n_modes, stiffness_factor)
