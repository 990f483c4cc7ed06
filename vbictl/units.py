"""SI values of US customary (and a few metric) units.

vbictl computes in SI (m, kg, N, s). Multiply a US customary number by a unit to
get SI, divide an SI result by a unit to read it back::

    >>> from vbictl.units import ft, inch, slinch, lbf, mph
    >>> round(140 * ft, 4)
    42.672
    >>> round(2000 * slinch / 1000, 3)        # tonnes
    350.254
    >>> round(720 * inch / mph, 2)            # 720 in/s in mph
    40.91

IRI is a slope (m/km = mm/m = 1e-3); ``1 m/km = 63.36 in/mi`` exactly.

    >>> float(iri_to_in_per_mi(1.0))
    63.36
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "m", "mm", "km", "inch", "ft", "mile", "kg", "slinch", "slug", "N", "kN", "lbf", "kip",
    "s", "mph", "kmh", "g", "Pa", "psi", "ksi", "m_per_km", "in_per_mi",
    "iri_to_in_per_mi", "iri_to_m_per_km", "parse_quantity", "DIMENSIONS",
]

m = 1.0  #: metre (m)
mm = 1e-3  #: millimetre (m)
km = 1e3  #: kilometre (m)
inch = 0.0254  #: inch (m), exact: the international inch
ft = 0.3048  #: foot (m), exact (12 in)
mile = 1609.344  #: statute mile (m), exact (5280 ft)
s = 1.0  #: second (s)
kg = 1.0  #: kilogram (kg)
N = 1.0  #: newton (N)
kN = 1e3  #: kilonewton (N)
# Standard gravity (CGPM 1901), also the g of the lbf definition.
g = 9.80665  #: standard gravity (m/s^2)
lbf = 0.45359237 * g  #: pound-force (N): avoirdupois pound (exact) times standard gravity
kip = 1000 * lbf  #: kip, 1000 lbf (N)
slug = lbf / ft  #: slug (kg): the mass accelerated 1 ft/s^2 by 1 lbf
slinch = lbf / inch  #: slinch, lbf s^2/in (kg): the mass unit of in-lbf-s work
mph = mile / 3600  #: mile per hour (m/s)
kmh = km / 3600  #: kilometre per hour (m/s)
Pa = 1.0  #: pascal (Pa)
psi = lbf / inch**2  #: pound-force per square inch (Pa)
ksi = 1000 * psi  #: 1000 psi (Pa)

#: IRI (a slope) of 1 m/km: 1e-3.
m_per_km = 1e-3
#: IRI (a slope) of 1 in/mi: 1/63360.
in_per_mi = inch / mile

def iri_to_in_per_mi(value):
    """Convert IRI from m/km to in/mi (factor 63.36, exact).

    Parameters
    ----------
    value : float or array_like
        IRI in m/km.

    Examples
    --------
    >>> float(iri_to_in_per_mi(2.5))
    158.4
    """
    return np.multiply(value, m_per_km / in_per_mi)


def iri_to_m_per_km(value):
    """Convert IRI from in/mi to m/km (factor 1/63.36, exact).

    Parameters
    ----------
    value : float or array_like
        IRI in in/mi.

    Examples
    --------
    >>> float(iri_to_m_per_km(158.4))
    2.5
    """
    return np.multiply(value, in_per_mi / m_per_km)


_UNIT_NAMES = {
    "m": m, "mm": mm, "km": km, "in": inch, "inch": inch, "ft": ft, "mi": mile, "mile": mile,
    "kg": kg, "slinch": slinch, "slug": slug, "N": N, "kN": kN, "lbf": lbf, "lb": lbf,
    "kip": kip, "s": s, "ms": 1e-3, "Hz": 1.0, "mph": mph, "kmh": kmh, "km/h": kmh, "m/s": 1.0,
    "in/s": inch, "ft/s": ft, "lbf/in": lbf / inch, "lb/in": lbf / inch, "kip/in": kip / inch,
    "kip/ft": kip / ft, "N/m": 1.0, "kN/m": 1e3, "m/km": m_per_km, "in/mi": in_per_mi,
    "Pa": Pa, "psi": psi, "ksi": ksi, "kg/m": 1.0, "slinch/in": slinch / inch,
    "slinch/ft": slinch / ft, "slug/ft": slug / ft,
    # flexural rigidity, written N*m^2 or Nm2 (the "*" and "^" are optional)
    "Nm2": 1.0, "kNm2": 1e3, "lbfin2": lbf * inch**2, "lbin2": lbf * inch**2,
    "kipin2": kip * inch**2, "kipft2": kip * ft**2,
    # damping coefficient, written N*s/m or lbf*s/in (the notes' 2652.23 lbf s/in)
    "Ns/m": 1.0, "kNs/m": 1e3, "lbfs/in": lbf * s / inch, "lbs/in": lbf * s / inch,
    "kips/in": kip * s / inch,
    # acceleration, written m/s^2 or in/s2; g is standard gravity
    "m/s2": 1.0, "in/s2": inch, "ft/s2": ft, "g": g, "": 1.0,
}

#: The units of each kind of quantity (keys of the unit table, without ``*`` and ``^``):
#: :func:`parse_quantity` refuses a unit of another kind when given ``dimension=``.
DIMENSIONS = {
    "length": ("m", "mm", "km", "in", "inch", "ft", "mi", "mile"),
    "speed": ("m/s", "mph", "kmh", "km/h", "in/s", "ft/s"),
    "mass": ("kg", "slinch", "slug"),
    "mass per length": ("kg/m", "slinch/in", "slinch/ft", "slug/ft"),
    "force": ("N", "kN", "lbf", "lb", "kip"),
    "stiffness": ("N/m", "kN/m", "lbf/in", "lb/in", "kip/in", "kip/ft"),
    "damping": ("Ns/m", "kNs/m", "lbfs/in", "lbs/in", "kips/in"),
    "flexural rigidity": ("Nm2", "kNm2", "lbfin2", "lbin2", "kipin2", "kipft2"),
    "frequency": ("Hz",),
    "time": ("s", "ms"),
    "acceleration": ("m/s2", "in/s2", "ft/s2", "g"),
}

#: The unit an error message suggests for each kind of quantity (US customary first).
_SUGGESTED = {"length": "ft", "speed": "mph", "mass": "slinch", "mass per length": "kg/m",
              "force": "lbf", "stiffness": "lbf/in", "damping": "lbf*s/in",
              "flexural rigidity": "lbf*in^2",
              "frequency": "Hz", "time": "s", "acceleration": "in/s^2"}


def parse_quantity(text: str, *, name: str = "value", default_unit: str = "",
                   dimension: str | None = None, require_unit: bool = False) -> float:
    """Parse ``"140ft"``, ``"0.125in"``, ``"3Hz"`` or ``"2000 slinch"`` into SI.

    Parameters
    ----------
    text : str
        A number followed by an optional unit from the table of known units
        (``*`` and ``^`` in a unit are optional: ``lbf*in^2`` is ``lbfin2``).
    name : str
        The parameter name used in error messages.
    default_unit : str
        Unit assumed when ``text`` has none.
    dimension : str, optional
        A key of :data:`DIMENSIONS` (``"length"``, ``"speed"``...): a unit of
        another kind is an error.
    require_unit : bool
        A number without a unit is an error (0 excepted: zero is zero in every
        unit) -- the command line's rule.

    Examples
    --------
    >>> round(parse_quantity("10ft"), 4)
    3.048
    >>> parse_quantity("3 Hz")
    3.0
    >>> round(parse_quantity("34.5908e12 lbf*in^2", dimension="flexural rigidity") / 1e9, 3)
    99.27
    >>> parse_quantity("100", name="--approach", dimension="length", require_unit=True)
    Traceback (most recent call last):
    ...
    ValueError: --approach: '100' has no unit; give a length with its unit, e.g. --approach 100ft
    """
    import re

    number = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
    match = re.fullmatch(rf"\s*({number})\s*([A-Za-z][A-Za-z0-9/*^]*)?\s*", str(text))
    if not match:
        raise ValueError(f"{name}: cannot read {text!r} as a number with a unit (e.g. '140ft')")
    value = float(match.group(1))
    given = (match.group(2) or "").replace("*", "").replace("^", "")
    if not given and require_unit:
        if value == 0:
            return 0.0
        kind = dimension or "quantity"
        unit = _SUGGESTED.get(dimension, "ft")
        raise ValueError(f"{name}: {text.strip()!r} has no unit; give a {kind} with its unit, "
                         f"e.g. {name} {match.group(1)}{unit}")
    unit = given or default_unit.replace("*", "").replace("^", "")  # as the text's own unit
    if unit not in _UNIT_NAMES:
        known = ", ".join(sorted(u for u in (DIMENSIONS.get(dimension) or _UNIT_NAMES) if u))
        raise ValueError(f"{name}: unknown unit {unit!r} in {text!r}; known units: {known}")
    if dimension is not None and unit not in DIMENSIONS[dimension]:
        article = "an" if dimension[0] in "aeiou" else "a"
        raise ValueError(f"{name}: {text.strip()!r} is not {article} {dimension}; {dimension} "
                         f"units: {', '.join(DIMENSIONS[dimension])}")
    si = value * _UNIT_NAMES[unit]
    if not np.isfinite(si):  # '1e999ft' is inf: refused here, in the user's words
        raise ValueError(f"{name}: {str(text).strip()!r} is beyond the float range")
    return si
