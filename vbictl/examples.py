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

from .bridges import SimplySupportedBeam
from .units import ft, inch, kip, lbf, slinch
from .vehicles import SprungMass

__all__ = ["notes_bridge_140ft", "notes_bridge_200ft", "notes_bridge_40ft",
           "notes_test_truck", "notes_benchmark_truck", "NOTES_SPEED", "NOTES_APPROACH",
           "NOTES_BRIDGE_START"]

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
