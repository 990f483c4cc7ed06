"""Argument checks shared by every layer: one wording for every error.

Each check names the parameter and the accepted range, so a user reading the
message knows what to change.
"""

from __future__ import annotations

import numbers

import numpy as np


def _as_float(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
            return _as_float(name, value.item())
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    try:
        value = float(value)
    except OverflowError:  # an int beyond any float, 10**400
        raise ValueError(f"{name} must be finite, got an integer of {len(str(value))} "
                         "digits") from None
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def real(name: str, value) -> float:
    """A finite real number."""
    return _as_float(name, value)


def positive(name: str, value) -> float:
    """A finite number > 0."""
    value = _as_float(name, value)
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return value


def nonnegative(name: str, value) -> float:
    """A finite number >= 0."""
    value = _as_float(name, value)
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return value


def in_range(name: str, value, low: float, high: float, *, closed_high: bool = False) -> float:
    """A finite number in ``[low, high)`` (or ``[low, high]``)."""
    value = _as_float(name, value)
    ok = low <= value <= high if closed_high else low <= value < high
    if not ok:
        bracket = "]" if closed_high else ")"
        raise ValueError(f"{name} must be in [{low}, {high}{bracket}, got {value!r}")
    return value


def positive_int(name: str, value) -> int:
    """An integer >= 1."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be an integer >= 1, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def finite_array(name: str, value, *, ndim: int | None = None, min_size: int = 0) -> np.ndarray:
    """A float array with only finite values (and the given number of dimensions).

    Complex values, strings (even numeric ones) and booleans are refused, not cast.
    """
    if value is None:
        raise TypeError(f"{name} must be an array of real numbers, got None")
    raw = np.asarray(value)
    if raw.dtype.kind not in "iuf":
        kinds = {"c": "complex numbers", "U": "strings", "S": "strings", "b": "booleans",
                 "O": "objects"}
        if raw.dtype.kind != "O" or any(
                isinstance(v, (str, bytes, bool, complex, np.bool_)) for v in raw.ravel()):
            raise TypeError(f"{name} must be an array of real numbers, got "
                            f"{kinds.get(raw.dtype.kind, raw.dtype)}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be an array of real numbers: {exc}") from None
    except OverflowError:  # a Python int beyond the float range (10**400)
        raise ValueError(f"{name} must be finite; a value is beyond the float range "
                         f"(about 1.8e308)") from None
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if arr.size < min_size:
        raise ValueError(f"{name} needs at least {min_size} values, got {arr.size}")
    bad = ~np.isfinite(arr)
    if bad.any():
        first = int(np.flatnonzero(bad.ravel())[0])
        raise ValueError(f"{name} must be finite; value {arr.ravel()[first]!r} at index {first}")
    return arr


def positive_array(name: str, value) -> np.ndarray:
    """``value`` as a float array of finite numbers, every one > 0."""
    if np.asarray(value).dtype.kind not in "iuf":
        raise TypeError(f"{name} must be an array of real numbers, got {value!r}")
    arr = finite_array(name, value)
    if np.any(arr <= 0):
        bad = arr[arr <= 0].ravel()[0]
        raise ValueError(f"{name} must be > 0 everywhere, got {bad!r}")
    return arr


def choice(name: str, value, options) -> str:
    """One of a fixed set of strings (an array is refused: ``"beam" in`` it is elementwise)."""
    if not isinstance(value, str) and all(isinstance(o, str) for o in options):
        raise TypeError(f"{name} must be one of {', '.join(map(repr, options))}; got "
                        f"{type(value).__name__} {value!r}")
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {value!r}")
    return value


class ParameterError(ValueError):
    """A :class:`ValueError` whose advice names parameters that callers name otherwise.

    The library says ``pass resample=dx``; the command line must say ``--resample DX``.
    ``text`` is the message with a ``{key}`` field where each parameter is named (literal
    braces doubled, see :func:`literal`), ``names`` the library's wording of each;
    :meth:`reworded` is the same error in other words, so the message is written once.

    Examples
    --------
    >>> err = ParameterError("not uniform; pass {resample}", resample="resample=dx")
    >>> str(err), str(err.reworded(resample="--resample DX"))
    ('not uniform; pass resample=dx', 'not uniform; pass --resample DX')
    """

    def __init__(self, text: str, **names: str):
        self.text, self.names = text, names
        super().__init__(text.format(**names))

    def reworded(self, **names: str) -> ParameterError:
        """The same error with some parameters named otherwise (unknown keys are ignored)."""
        known = {k: v for k, v in names.items() if k in self.names}
        return ParameterError(self.text, **{**self.names, **known})


def literal(text) -> str:
    """``text`` safe inside a :class:`ParameterError` template (braces doubled)."""
    return str(text).replace("{", "{{").replace("}", "}}")


def generator(name: str, seed) -> np.random.Generator:
    """``seed`` as a numpy Generator: None, an int >= 0, a ``SeedSequence`` or a Generator
    (taken as it is). numpy's own refusals name no parameter ("expected non-negative
    integer") and take ``True`` for 1."""
    if isinstance(seed, np.random.Generator):
        return seed
    text = (f"{name} must be None, an int >= 0, a numpy.random.SeedSequence or a "
            f"numpy.random.Generator, got {seed!r}")
    if isinstance(seed, numbers.Integral) and not isinstance(seed, (bool, np.bool_)):
        if seed < 0:
            raise ValueError(text)
    elif not (seed is None or isinstance(seed, np.random.SeedSequence)):
        raise TypeError(text)
    return np.random.default_rng(seed)
