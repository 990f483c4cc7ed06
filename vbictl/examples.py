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
           "notes_grillage_100ft", "notes_line_100ft", "NOTES_100FT", "NOTES_SPEED",
           "NOTES_APPROACH", "NOTES_BRIDGE_START"]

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
#: amplifications use the geometrically nearest girders for both.
NOTES_100FT = {
    "span": 100 * ft, "f1": 3.99, "paths": (4 * ft, 10.5 * ft, 16.5 * ft),
    "wheel_spacing": 6 * ft,
    "k_mid": {1: tuple(k * lbf / inch for k in (497527, 639676, 667262)),
              2: tuple(k * lbf / inch for k in (668815, 822043, 837570))},
    "nearest": {1: (1, 2, 3), 2: (2, 3, 3)},
}

#: The notes' FE vehicles (fe-models.md): 200 slinch sprung masses, (k lb/in, c lb s/in).
_FE_VEHICLES = {1: (879290, 2652.23), 2: (161500, 1136.67), 3: (49846, 631.48),
                4: (61902.2, 1407.43)}

#: What the source does not give, assumed for the 100 ft grillage (see
#: notes_grillage_100ft), and the three factors calibrated to its f1 and the 1-span
#: K_mid of the three paths (least squares on their logarithms; residuals 0.08 %, 0.11 %,
#: -0.34 %, 0.20 %; tests/test_modal.py checks them, and re-derives them in a slow
#: test).
_DECK_100FT = {
    "girder_spacing": 8.5 * ft, "overhang": 3 * ft, "girder_centroid": 24.73 * inch,
    "girder_torsion": 27600 * inch**4, "diaphragm": (8 * inch, 45 * inch),
    "E_girder": 57 * np.sqrt(6000) * ksi, "E_deck": 57 * np.sqrt(4000) * ksi,
    "calibrated": {"stiffness_factor": 1.48024, "barrier_factor": 0.631708,
                   "transverse_factor": 2.381142},
}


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


def _deck_100ft(n_spans: int, elements_per_span: int = 40, calibrated: bool = True):
    """The 100 ft deck as a :class:`vbictl._grillage.GirderDeck` (OpenSees not needed)."""
    from ._grillage import GirderDeck

    if n_spans not in (1, 2):
        raise ValueError(f"n_spans must be 1 or 2, got {n_spans!r}")
    a = _DECK_100FT
    S, w = a["girder_spacing"], NOTES_100FT["wheel_spacing"]
    wheels = sorted({round(p + sgn * w / 2, 9) for p in NOTES_100FT["paths"] for sgn in (-1, 1)})
    factors = a["calibrated"] if calibrated else {"stiffness_factor": 1.0,
                                                   "barrier_factor": 1.0,
                                                   "transverse_factor": 1.0}
    e = factors["stiffness_factor"]
    return GirderDeck(
        span_lengths=(NOTES_100FT["span"],) * n_spans, girder_lines=tuple(S * np.arange(5)),
        edges=(-a["overhang"], 4 * S + a["overhang"]), girder_area=789 * inch**2,
        girder_inertia=260741 * inch**4, girder_centroid=a["girder_centroid"],
        girder_depth=54 * inch, girder_torsion=a["girder_torsion"],
        slab_thickness=9.5 * inch, barrier_width=2 * ft, barrier_height=4 * ft,
        diaphragm_width=a["diaphragm"][0], diaphragm_depth=a["diaphragm"][1],
        E_girder=e * a["E_girder"], E_deck=e * a["E_deck"], extra_lines=tuple(wheels),
        elements_per_span=elements_per_span, barrier_factor=factors["barrier_factor"],
        transverse_factor=factors["transverse_factor"], name=f"100 ft, {n_spans} span(s)")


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
    stiffness x 2.381 (fitted to 0.35 %). Two spans use the same deck, not fitted again:
    their K_mid at the girders nearest the paths come out +2.3 %, +2.0 %, +1.8 % high.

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
    from . import _grillage
    from .modal import ModalBridge

    deck = _deck_100ft(n_spans, elements_per_span)
    grid = _grillage.build(deck)
    w = NOTES_100FT["wheel_spacing"]
    paths = {f"path {i + 1}": grid.path(p - w / 2, p + w / 2)
             for i, p in enumerate(NOTES_100FT["paths"])}
    ends = np.concatenate([[0.0], np.cumsum(deck.span_lengths)])
    points = {}
    for m in range(n_spans):
        k = grid.station((ends[m] + ends[m + 1]) / 2)
        for g, y in enumerate(deck.girder_lines):
            label = f"girder {g + 1} midspan" if n_spans == 1 else \
                f"girder {g + 1} span {m + 1} midspan"
            points[label] = int(grid.node[grid.line(y), k])
    return ModalBridge.from_opensees(paths, points, n_modes, damping_ratio=damping_ratio)


def notes_line_100ft(path: int = 1, n_spans: int = 1, calibration: str = "mode",
                     n_modes: int | None = None, stiffness_factor: float = 1.0
                     ) -> ContinuousBeam:
    """The line model of the 100 ft bridge for one path, calibrated the notes' way.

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
    if path not in (1, 2, 3):
        raise ValueError(f"path must be 1, 2 or 3, got {path!r}")
    if n_spans not in (1, 2):
        raise ValueError(f"n_spans must be 1 or 2, got {n_spans!r}")
    return ContinuousBeam.from_midspan_stiffness(
        [NOTES_100FT["span"]] * n_spans, NOTES_100FT["f1"],
        NOTES_100FT["k_mid"][n_spans][path - 1], calibration=calibration,
        stiffness_factor=stiffness_factor, span=0, n_modes=n_modes)
