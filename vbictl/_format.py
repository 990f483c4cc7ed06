"""Text the assessment and its report both write: specification labels, span lengths,
the display units.

Private, in the units layer: plain formatting of SI values in US customary or SI display
units, shared by :mod:`vbictl.assessment` (the summary and conclusion text) and
:mod:`vbictl.plotting` (the HTML report, figures and CSV files) so that neither takes it
from the other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .units import ft, in_per_mi, inch, kmh, lbf, m_per_km, mph

__all__ = ["DisplayUnits", "span_text", "spec_label"]


@dataclass(frozen=True)
class DisplayUnits:
    """Display units: ``(name, size in SI)`` per quantity; a value shows as ``si / size``.

    ``DisplayUnits.of("US")``: ft, in, mph, lbf, in/mi, ft³/ft, cycles/ft, in²·ft;
    ``DisplayUnits.of("SI")``: m, mm, km/h, kN, m/km, m³/m, cycles/m, m³.
    """

    system: str
    length: tuple
    elevation: tuple
    speed: tuple
    force: tuple
    iri: tuple
    volume: tuple
    spatial: tuple
    psd: tuple

    @classmethod
    def of(cls, system: str) -> DisplayUnits:
        if system == "US":
            return cls("US", ("ft", ft), ("in", inch), ("mph", mph), ("lbf", lbf),
                       ("in/mi", in_per_mi / m_per_km), ("ft³/ft", ft ** 2), ("cycles/ft", 1 / ft),
                       ("in²·ft", inch ** 2 * ft))
        if system == "SI":
            return cls("SI", ("m", 1.0), ("mm", 1e-3), ("km/h", kmh), ("kN", 1e3),
                       ("m/km", 1.0), ("m³/m", 1.0), ("cycles/m", 1.0), ("m³", 1.0))
        raise ValueError(f"units must be 'US' or 'SI', got {system!r}")

    def ascii(self, quantity: str) -> str:
        """The unit name for a CSV header or a terminal (plain ASCII)."""
        return (getattr(self, quantity)[0].replace("³", "^3").replace("²", "^2")
                .replace("·", " "))

    def show(self, quantity: str, value: float, fmt: str = ".3g") -> str:
        """``value`` (SI) in this system's unit of ``quantity``, with the unit (ASCII)."""
        name, size = getattr(self, quantity)
        return f"{value / size:{fmt}} {self.ascii(quantity)}"


def spec_label(length: float, tolerance: float) -> str:
    """``(10 ft, 1/8 in)`` -> ``"1/8 in / 10 ft"`` (US spec names read that way)."""
    tol_in = tolerance / inch
    for den in (2, 4, 8, 16, 32, 64):
        num = tol_in * den
        if abs(num - round(num)) < 1e-9 and round(num) > 0:
            frac = f"{round(num)}/{den}" if den > 1 and round(num) % den else f"{tol_in:g}"
            break
    else:
        frac = f"{tol_in:.4g}"
    return f"{frac} in / {length / ft:g} ft"


def span_text(b, units: str = "US") -> str:
    """``"140 ft"`` or ``"140 ft (60 + 80 ft)"`` (``units="SI"``: ``"42.672 m"``)."""
    name, size = DisplayUnits.of(units).length
    spans = np.atleast_1d(getattr(b, "span_lengths", [b.length]))
    text = f"{b.length / size:g} {name}"
    if spans.size == 1:
        return text
    return text + f" ({' + '.join(f'{x / size:g}' for x in spans)} {name})"
