"""Text the assessment and its report both write: specification labels, span lengths.

Private, in the units layer: plain formatting of SI values in the US customary units
the owners' specifications use, shared by :mod:`vbictl.assessment` (the summary text)
and :mod:`vbictl.plotting` (the HTML report) so that neither takes it from the other.
"""

from __future__ import annotations

import numpy as np

from .units import ft, inch

__all__ = ["span_text", "spec_label"]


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


def span_text(b) -> str:
    """``"140 ft"`` or ``"140 ft (60 + 80 ft)"``."""
    spans = np.atleast_1d(getattr(b, "span_lengths", [b.length]))
    text = f"{b.length / ft:g} ft"
    return text if spans.size == 1 else text + f" ({' + '.join(f'{x / ft:g}' for x in spans)} ft)"
