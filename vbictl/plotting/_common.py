"""What the figure functions share: the ``ax=`` argument, display units given by name, and
the speed unit that goes with a distance unit.

Units are given by name (``"ft"``, ``"in"``, ``"lbf"``, ``"kip"``, ``"mm"``, ``"kN"``...),
read with :func:`vbictl.units.parse_quantity`, and the axis label says the name. A bare
factor (``vbictl.units.ft``) is still taken with its own label; without one it would be
drawn under an SI label, so it is refused unless the axes it is drawn into already show
that unit.
"""

from __future__ import annotations

import numbers
import weakref

import numpy as np
from matplotlib.axes import Axes

from .. import units
from ..units import DIMENSIONS, parse_quantity

__all__ = ["axes_array", "speed_unit_for", "unit_factor", "UnitAxis"]


def axes_array(ax, count: int, name: str = "ax") -> np.ndarray:
    """``ax`` as a flat object array of ``count`` Axes.

    ``ax`` is one Axes, a list of them or a previous plot's ``cplt.axes`` (an array of any
    shape), as python-control's ``*_plot(ax=...)`` take it.
    """
    axes = np.asarray(ax, dtype=object).ravel()
    if axes.size != count:
        raise ValueError(f"{name} must hold {count} matplotlib Axes (one Axes, a list, or a "
                         f"previous plot's cplt.axes), got {axes.size}")
    for a in axes:
        if not isinstance(a, Axes):
            raise TypeError(f"{name} must hold matplotlib Axes, got {type(a).__name__}")
    return axes


def unit_factor(name: str, what: str, dimension: str | None = None) -> float:
    """The SI value of one ``name`` (e.g. ``"ft"`` -> 0.3048); ``what`` names the argument."""
    if not isinstance(name, str):
        raise TypeError(f"{what} must be a unit name such as 'ft', got "
                        f"{type(name).__name__} {name!r}")
    return parse_quantity("1" + name, name=what, dimension=dimension)


def _display(name: str, dimension: str | None) -> str:
    """The unit as an axis label shows it (``"in/s^2"`` -> ``"in/s²"``)."""
    name = name.strip()
    if dimension == "acceleration" and name != "g":
        return name.replace("*", "").replace("^", "").rstrip("2") + "²"
    return name


#: Length units of the US customary system: their speeds are shown in mph.
_US_LENGTHS = ("in", "inch", "ft", "mi", "mile")


def speed_unit_for(length) -> str:
    """The speed unit that goes with a length unit (a name or a factor): ``"mph"`` for
    ft, in and mi, ``"km/h"`` for km, ``"m/s"`` otherwise."""
    if isinstance(length, str):
        name = length.strip()
        return "mph" if name in _US_LENGTHS else "km/h" if name == "km" else "m/s"
    factor = float(length)
    if any(np.isclose(factor, unit_factor(n, "unit"), rtol=1e-12, atol=0)
           for n in _US_LENGTHS):
        return "mph"
    return "km/h" if np.isclose(factor, units.km, rtol=1e-12, atol=0) else "m/s"


def _names_of(factor: float, dimension: str) -> list[str]:
    """Unit names of ``dimension`` worth ``factor`` (to suggest one in a message)."""
    return [n for n in DIMENSIONS.get(dimension, ())
            if np.isclose(unit_factor(n, "unit", dimension), factor, rtol=1e-9, atol=0)]


#: The units each Axes was drawn in by a vbictl figure: {quantity: (factor, shown as)}.
_DRAWN: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


class UnitAxis:
    """One quantity of a figure: its unit (a name, or a factor with a label) and its label.

    Parameters
    ----------
    key : str
        The quantity (``"station"``, ``"deflection"``...); axes drawn by vbictl remember
        the unit of each, so that an overlay in another unit is refused.
    value : str or float
        The unit's name (``"ft"``), or its SI value (``vbictl.units.ft``).
    label : str or None
        The axis label; default ``"<word> (<unit name>)"``.
    param, label_param : str
        The arguments' names, for messages.
    word : str
        The quantity in the default label (``"deflection"``).
    dimension : str
        A key of :data:`vbictl.units.DIMENSIONS`, or ``"acceleration"``.
    si : str
        The SI unit's name.
    """

    def __init__(self, key, value, label, *, param, label_param, word, dimension, si):
        self.key, self.param, self.word, self.dimension = key, param, word, dimension
        if label is not None and not isinstance(label, str):
            raise TypeError(f"{label_param} must be a str, got {type(label).__name__}")
        self.label = label
        if isinstance(value, str):
            self.factor = unit_factor(value, param, dimension)
            self.name = _display(value, dimension)
        else:
            if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.number)):
                raise TypeError(f"{param} must be a unit name such as "
                                f"'{_suggest(dimension)}', got {type(value).__name__} "
                                f"{value!r}")
            self.factor = float(value)
            if not (np.isfinite(self.factor) and self.factor > 0):
                raise ValueError(f"{param} must be a unit name such as "
                                 f"'{_suggest(dimension)}' (or a factor > 0), got {value!r}")
            # a factor of 1 is the SI unit; any other has no name of its own here
            self.name = si if self.factor == 1.0 else None
        self._value, self._label_param, self._si = value, label_param, si

    @property
    def shown(self) -> str:
        """How messages and legends name this unit: its name, or that of a unit worth the
        factor given."""
        if self.name is not None:
            return self.name
        names = _names_of(self.factor, self.dimension)
        return names[0] if names else f"units of {self.factor:g} {self._si}"

    def check(self, axes) -> str | None:
        """The axis label for these axes (None: keep theirs), refusing a unit mismatch.

        ``axes`` are the Axes this quantity is drawn on (empty for a new figure).
        """
        for a in axes:
            if not a.has_data():  # a new or cleared axes shows no unit (any more)
                _DRAWN.pop(a, None)
        axes = [a for a in axes if a.has_data()]
        for a in axes:
            drawn = _DRAWN.get(a, {}).get(self.key)
            if drawn is not None and not np.isclose(drawn[0], self.factor, rtol=1e-9, atol=0):
                raise ValueError(
                    f"{self.param}: ax shows {self.word} in {drawn[1]}, and {self.param}="
                    f"{self._value!r} would draw it in {self.shown} on the same axes; give "
                    f"{self.param}={drawn[1]!r} to overlay, or draw into new axes")
        known = bool(axes) and all(self.key in _DRAWN.get(a, {}) for a in axes)
        if self.label is not None:
            return self.label
        if self.name is None:
            if known:  # drawn into axes already labelled in this unit: keep their label
                return None
            names = _names_of(self.factor, self.dimension)
            hint = (f"{self.param}={names[0]!r}" if names else
                    f"a unit name such as {self.param}='{_suggest(self.dimension)}'")
            raise ValueError(
                f"{self.param}={self._value!r} is a bare factor: without {self._label_param} "
                f"the axis would still say {self._si}; give the unit's name, {hint} (it "
                f"labels the axis), or the factor with its {self._label_param}")
        if known:
            return None
        return f"{self.word} ({self.name})"

    def remember(self, axes) -> None:
        """Record that ``axes`` show this quantity in this unit."""
        for a in axes:
            _DRAWN.setdefault(a, {})[self.key] = (self.factor, self.shown)


def _suggest(dimension: str) -> str:
    return units._SUGGESTED.get(dimension, "ft")  # the unit every message suggests
