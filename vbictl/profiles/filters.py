"""Zero-phase band filters of road profiles in spatial frequency.

A profile feature of wavelength ``lambda`` forces a vehicle at speed ``v`` at
``f = v / lambda``, i.e. spatial frequency ``n = 1 / lambda = f / v``. The study
notes remove (band-stop) or keep (band-pass) the band ``n_c (1 +- rel_width)``
around such a centre, with ``rel_width = 0.2`` ("+-20 % of the specified
frequency"). Their printed filter table, e.g. "50 ft: 0.0013 /in, 0.0020 /in",
lists exactly these band **edges** in cycles/in: ``0.8 / 600 in = 0.00133`` and
``1.2 / 600 in = 0.0020`` (the centre ``1/600 in = 0.00167`` is not printed);
the same holds for 30, 20, 10 and 5 ft (see :func:`band_edges`). The column
headings "720 in/sec" and "1080 in/sec" there label the speeds of the
preceding table, not the values: the edges depend on the wavelength only.

The filters are Butterworth designs (second-order sections) applied forward
and backward with :func:`scipy.signal.sosfiltfilt`: no phase shift, squared
magnitude, twice the attenuation in dB.

Edge handling
-------------
Before filtering, each end is extended by an odd (point-symmetric) reflection,
``2 z[0] - z[k]``, which continues both the elevation and the slope, so the
filter sees no step at the ends. The extension length (``padlen="auto"``) is
the number of samples over which the slowest filter pole decays to 1e-6, but at
most ``len(profile) - 1``. The output keeps every input station: nothing is cut
off. But no extension makes the ends filtered as the middle is: the reflection
is symmetric about the end sample, so a band-stop keeps each end's elevation as
it is (a stop-band sinusoid comes out at its full value at the last sample and
decays into the profile from there; a band-pass takes it to 0), and other
padding (``"even"``, ``"constant"``, None) leaves transients of its own.
``metadata["filter"]["edge_length"]`` is how far from each end that effect
reaches: the slowest pole's decay to 1e-6, in metres (a 1 % residue reaches
about a quarter of it); ``padlen`` is the extension actually used (0 with
``padtype=None``).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from scipy import signal

from .. import _validation as check
from .profile import Profile

__all__ = ["band_edges", "bandpass", "bandstop"]


def band_edges(wavelength: float | None = None, *, frequency: float | None = None,
               speed: float | None = None, rel_width: float = 0.2) -> tuple[float, float]:
    """Band ``(n_c (1 - rel_width), n_c (1 + rel_width))`` in cycles/m.

    The centre is ``n_c = 1 / wavelength`` or ``n_c = frequency / speed``.

    Parameters
    ----------
    wavelength : float, optional
        Centre wavelength (m), > 0.
    frequency : float, optional
        Forcing frequency (Hz), > 0, with ``speed``.
    speed : float, optional
        Vehicle speed (m/s), > 0.
    rel_width : float
        Half-width relative to the centre, in (0, 1).

    Examples
    --------
    The study notes' stopband table (cycles/in, 50 ft and 20 ft):

    >>> from vbictl.units import ft, inch
    >>> [round(e * inch, 5) for e in band_edges(50 * ft)]
    [0.00133, 0.002]
    >>> [round(e * inch, 5) for e in band_edges(frequency=3.0, speed=720 * inch)]
    [0.00333, 0.005]
    """
    rel_width = check.in_range("rel_width", rel_width, 0.0, 1.0)
    if rel_width == 0:
        raise ValueError("rel_width must be in (0, 1), got 0.0")
    if wavelength is not None:
        if frequency is not None or speed is not None:
            raise ValueError("give either wavelength, or frequency and speed, not both")
        centre = 1.0 / check.positive("wavelength", wavelength)
    elif frequency is not None and speed is not None:
        centre = check.positive("frequency", frequency) / check.positive("speed", speed)
    else:
        raise ValueError("give wavelength (m), or frequency (Hz) and speed (m/s)")
    return centre * (1 - rel_width), centre * (1 + rel_width)


def _filter(profile, btype, wavelength, rel_width, frequency, speed, order, padtype, padlen):
    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a vbictl Profile, got {type(profile).__name__}")
    order = check.positive_int("order", order)
    lo, hi = band_edges(wavelength, frequency=frequency, speed=speed, rel_width=rel_width)
    nyquist = 0.5 / profile.dx
    if hi >= nyquist:
        raise ValueError(f"band upper edge {hi:g} cycles/m must be below the Nyquist frequency "
                         f"{nyquist:g} cycles/m of dx = {profile.dx:g} m")
    check.choice("padtype", padtype, ("odd", "even", "constant", None))
    sos = signal.butter(order, [lo, hi], btype=btype, fs=1.0 / profile.dx, output="sos")
    radius = float(np.max(np.abs(signal.sos2zpk(sos)[1])))
    decay = int(np.ceil(np.log(1e-6) / np.log(radius))) if radius < 1 else len(profile)
    n = len(profile)
    if padlen == "auto":
        used = min(decay, n - 1)
    else:
        used = check.positive_int("padlen", padlen) if padlen else 0
        if used >= n:
            raise ValueError(f"padlen must be < len(profile) = {n}, got {used}")
    z = signal.sosfiltfilt(sos, profile.elevation, padtype=padtype,
                           padlen=used if padtype else None)
    # the end effects reach the slowest pole's decay into the profile whatever the padding
    # (it had said 0 m with full padding, where a band-stop keeps each end's value)
    info = {"type": btype, "band": (lo, hi), "order": order, "padtype": padtype,
            "padlen": used if padtype else 0, "edge_length": min(decay, n) * profile.dx}
    return Profile(z, dx=profile.dx, start=profile.start, name=profile.name,
                   metadata={**profile.metadata, "filter": info})


# The parameters both filters share (numpydoc text filled into their docstrings).
_PARAMETERS = """\
    Parameters
    ----------
    profile : Profile
        Elevation in m.
    wavelength : float, optional
        Centre wavelength (m): ``n_c = 1 / wavelength``.
    rel_width : float
        Relative half-width of the band, in (0, 1) (notes: 0.2).
    frequency, speed : float, optional
        Instead of ``wavelength``: forcing frequency (Hz) at a speed (m/s),
        ``n_c = frequency / speed``.
    order : int
        Butterworth order of each pass (the response is applied twice).
    padtype : {"odd", "even", "constant", None}
        End extension (module docstring, "Edge handling").
    padlen : "auto" or int
        Extension length in samples.

    Returns
    -------
    Profile
        Same stations; ``metadata["filter"]`` describes the filter.
"""


def bandstop(profile: Profile, wavelength: float | None = None, *, rel_width: float = 0.2,
             frequency: float | None = None, speed: float | None = None, order: int = 4,
             padtype: Literal["odd", "even", "constant"] | None = "odd",
             padlen: Literal["auto"] | int = "auto") -> Profile:
    """Remove the band ``n_c (1 +- rel_width)`` from a profile, zero-phase.

    {parameters}
    Examples
    --------
    >>> import numpy as np
    >>> from vbictl.units import ft
    >>> x = np.arange(0, 600.0, 0.05)
    >>> z = 0.003 * np.sin(2 * np.pi * x / (20 * ft)) + 0.003 * np.sin(2 * np.pi * x / 2.0)
    >>> out = bandstop(Profile(z, dx=0.05), 20 * ft)
    >>> mid = slice(4000, 8000)
    >>> bool(np.allclose(out.elevation[mid], 0.003 * np.sin(2 * np.pi * x[mid] / 2.0), atol=3e-6))
    True
    """
    return _filter(profile, "bandstop", wavelength, rel_width, frequency, speed, order,
                   padtype, padlen)


def bandpass(profile: Profile, wavelength: float | None = None, *, rel_width: float = 0.2,
             frequency: float | None = None, speed: float | None = None, order: int = 4,
             padtype: Literal["odd", "even", "constant"] | None = "odd",
             padlen: Literal["auto"] | int = "auto") -> Profile:
    """Keep only the band ``n_c (1 +- rel_width)`` of a profile, zero-phase.

    {parameters}
    Examples
    --------
    The notes' "profile content corresponding to 3 Hz at 720 in/s":

    >>> import numpy as np
    >>> from vbictl.units import inch
    >>> x = np.arange(0, 600.0, 0.05)
    >>> lam = 720 * inch / 3.0
    >>> z = 0.003 * np.sin(2 * np.pi * x / lam) + 0.003 * np.sin(2 * np.pi * x / 2.0)
    >>> out = bandpass(Profile(z, dx=0.05), frequency=3.0, speed=720 * inch)
    >>> mid = slice(4000, 8000)
    >>> bool(np.allclose(out.elevation[mid], 0.003 * np.sin(2 * np.pi * x[mid] / lam), atol=3e-6))
    True
    """
    return _filter(profile, "bandpass", wavelength, rel_width, frequency, speed, order,
                   padtype, padlen)


for _f in (bandstop, bandpass):
    _f.__doc__ = _f.__doc__.replace("    {parameters}", _PARAMETERS)
