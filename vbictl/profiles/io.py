"""Profile files: UMTRI ERD text files and two-column CSV files.

Readers convert to SI (m) and never drop, clip or resample data silently: a
malformed file raises :class:`ValueError` naming the file and the line.

ERD (Sayers and Karamihas, "ERD file format for storage and analysis of road
profiles", UMTRI; the format of RoadRuf and ProVAL) is a text header followed
by a table of numbers:

* line 1 ``ERDFILEV2.00``;
* line 2, seven comma-separated numbers, e.g. ``2, 25544, -1, 1, 5, 0.2069167, -1,``.
  vbictl interprets three of them: field 1 the number of channels ``NCHAN``,
  field 2 the number of samples per channel ``NSAMP``, field 6 the sample
  spacing ``DX`` (in ``XUNITS``). Fields 3, 4, 5 and 7 are storage codes of the
  format (text or binary data and the data layout); the public UMTRI summary
  of the specification describes the line only as "the way that the numerical
  data are stored", so vbictl keeps them verbatim (``metadata["erd_format"]``),
  writes them back unchanged, and reads only text data sections (a binary
  ``.bin`` companion file is not supported: its absence shows up as a
  malformed data line);
* keyword lines: an 8-character keyword, then its value, up to ``END``.
  ``SHORTNAM`` and ``UNITSNAM`` hold one 8-character field per channel,
  ``XUNITS`` the unit of ``DX``; every other keyword (``TITLE``, ``IRILWP``,
  ...) is kept in the metadata and written back by :func:`write_erd`;
* ``NSAMP`` rows of ``NCHAN`` numbers.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from .. import units
from .._validation import ParameterError, literal
from .profile import STATION_TOLERANCE, Profile, first_nonuniform

if TYPE_CHECKING:
    import os
    from collections.abc import Sequence

__all__ = ["read_erd", "read_profile_csv", "write_erd", "write_profile_csv"]

#: Length units accepted in files and in the ``*_unit`` parameters (SI metres).
LENGTH_UNITS = {
    "m": units.m, "meter": units.m, "meters": units.m, "metre": units.m, "metres": units.m,
    "cm": 1e-2, "mm": units.mm, "um": 1e-6, "micron": 1e-6, "microns": 1e-6, "km": units.km,
    "in": units.inch, "inch": units.inch, "inches": units.inch, "ft": units.ft, "feet": units.ft,
    "foot": units.ft, "mi": units.mile, "mile": units.mile, "mil": 1e-3 * units.inch,
    "mils": 1e-3 * units.inch,
}


#: More channels than this in an ERD header is taken for corruption, not data.
MAX_CHANNELS = 10_000


def length_unit(name: str, *, what: str = "unit") -> float:
    """SI value (m) of a length unit name such as ``"ft"`` or ``"mm"`` (case-insensitive).

    Examples
    --------
    >>> length_unit("ft"), length_unit("MM")
    (0.3048, 0.001)
    """
    key = str(name).strip().lower().rstrip(".")
    if key not in LENGTH_UNITS:
        known = ", ".join(sorted(LENGTH_UNITS))
        raise ValueError(f"{what}: unknown length unit {name!r}; known units: {known}")
    return LENGTH_UNITS[key]


class _FileError(ParameterError):
    """A :class:`ValueError` whose message starts with the file and line.

    With ``names``, ``message`` is a :class:`ParameterError` template whose advice names
    parameters (the command line re-words them as its options).
    """

    def __init__(self, path, line, message, **names):
        where = f"{path}, line {line}" if line else f"{path}"
        super().__init__(literal(where) + ": " + (message if names else literal(message)),
                         **names)


def _read_lines(path) -> list[str]:
    try:
        # utf-8-sig: a byte-order mark (spreadsheets write one) is not part of the data
        with open(path, encoding="utf-8-sig", errors="strict", newline=None) as fh:
            return fh.read().splitlines()
    except UnicodeDecodeError as exc:
        raise _FileError(path, None, f"not a text file ({exc.reason} at byte {exc.start})") \
            from None


def _erd_fields(text: str) -> list[str]:
    """The fields of an ERD data row: numbers separated by white space or commas.

    Two commas with nothing between them leave a value out: an empty field (``""``),
    for :func:`_numbers` to refuse, not a separator to skip. One comma ending the row
    only closes its last field (as on line 2).
    """
    pieces = text.split(",")
    if len(pieces) > 1 and not pieces[-1].strip():
        pieces.pop()
    return [f for piece in pieces for f in (piece.split() or [""])]


def _numbers(fields: list[str], text: str, path, line: int,
             count: int | None = None) -> np.ndarray:
    """The numbers of a data row's ``fields`` (``text``: the row, for the messages)."""
    empty = next((k for k, f in enumerate(fields) if not f), None)
    if empty is not None:
        raise _FileError(path, line, f"field {empty + 1} is empty: {text.strip()[:60]!r}")
    if count is not None and len(fields) != count:
        raise _FileError(path, line, f"expected {count} numbers, found {len(fields)}: "
                                     f"{text.strip()[:60]!r}")
    bad = next((f for f in fields if not _is_number(f)), None)
    if bad is not None:
        raise _FileError(path, line, f"cannot read {bad!r} as a number")
    values = np.array([float(f) for f in fields])
    if not np.all(np.isfinite(values)):
        raise _FileError(path, line, f"non-finite value in {text.strip()[:60]!r}")
    return values


def _is_number(text: str) -> bool:
    # Python's float() reads "2_000" as 2000 (a literal's digit grouping): not in a data file
    if "_" in text:
        return False
    try:
        float(text)
    except ValueError:
        return False
    return True


def _fields8(value: str, n: int) -> list[str]:
    return [value[8 * i:8 * (i + 1)].strip() for i in range(n)]


# -- ERD -----------------------------------------------------------------------------
def read_erd(path: str | os.PathLike, *, elevation_unit: str | None = None,
             distance_unit: str | None = None) -> list[Profile]:
    """Read every channel of a UMTRI ERD text file.

    Parameters
    ----------
    path : str or path-like
        The ``.erd`` file.
    elevation_unit, distance_unit : str, optional
        Units of the values and of ``DX`` when the header has no ``UNITSNAM``
        or ``XUNITS`` (or to override them), e.g. ``"ft"``, ``"in"``, ``"mm"``.

    Returns
    -------
    list of Profile
        One per channel, in SI; ``.name`` from ``SHORTNAM``; ``.metadata``
        holds ``"header"`` (keyword -> stripped value, all keywords),
        ``"erd_header"`` (the keyword lines as ``(keyword, raw value)`` pairs,
        for :func:`write_erd`), ``"erd_format"`` (line 2's storage codes),
        ``"units"`` (as read), ``"channel"`` and ``"source"``.

    Raises
    ------
    ValueError
        Malformed file, naming the file and the line.

    Examples
    --------
    >>> import tempfile, os
    >>> text = ("ERDFILEV2.00\\n 1, 3, -1, 1, 5, 0.25, -1,\\nSHORTNAMLElev.  \\n"
    ...         "UNITSNAMmm      \\nXUNITS  m\\nIRILWP   100\\nEND     \\n0.0\\n1.0\\n0.0\\n")
    >>> path = os.path.join(tempfile.mkdtemp(), "tiny.erd")
    >>> _ = open(path, "w").write(text)
    >>> [p] = read_erd(path)
    >>> p.name, p.dx, p.elevation.tolist(), p.metadata["header"]["IRILWP"]
    ('LElev.', 0.25, [0.0, 0.001, 0.0], '100')
    """
    lines = _read_lines(path)
    if not lines or not lines[0].strip().upper().startswith("ERDFILEV2"):
        first = lines[0].strip()[:40] if lines else ""
        raise _FileError(path, 1, f"not an ERD file: expected 'ERDFILEV2.00', got {first!r}")
    if len(lines) < 3:
        raise _FileError(path, len(lines), "file ends inside the ERD header")
    fields = [f.strip() for f in lines[1].split(",")]
    while fields and fields[-1] == "":
        fields.pop()
    if len(fields) != 7:
        raise _FileError(path, 2, f"expected 7 comma-separated numbers (NCHAN, NSAMP, 3 format "
                                  f"codes, DX, format code), found {len(fields)}")
    try:
        nchan, nsamp = int(fields[0]), int(fields[1])
        codes = [int(fields[i]) for i in (2, 3, 4, 6)]
        dx_file = float(fields[5])
    except ValueError:
        raise _FileError(path, 2, f"cannot read the format line {lines[1].strip()!r}") from None
    if not 1 <= nchan <= MAX_CHANNELS or nsamp < 2:
        raise _FileError(path, 2, f"NCHAN must be in [1, {MAX_CHANNELS}] and NSAMP >= 2, "
                                  f"got {nchan}, {nsamp}")
    if not np.isfinite(dx_file) or dx_file <= 0:
        raise _FileError(path, 2, f"DX must be a finite number > 0, got {fields[5]!r}")

    pairs: list[tuple[str, str]] = []
    line_of: dict[str, int] = {}
    end_line = None
    for k in range(2, len(lines)):
        raw = lines[k]
        if not raw.strip():
            continue
        key = raw[:8].strip()
        if key.upper() == "END":
            end_line = k
            break
        pairs.append((key, raw[8:]))
        line_of.setdefault(key, k + 1)
    if end_line is None:
        raise _FileError(path, len(lines), "no END line closes the ERD header")
    header: dict[str, str] = {}
    for key, value in pairs:
        # a repeated keyword (several TITLE lines) keeps every value, one per line
        header[key] = value.strip() if key not in header else header[key] + "\n" + value.strip()

    names = _fields8(dict(pairs).get("SHORTNAM", ""), nchan)
    unit_fields = _fields8(dict(pairs).get("UNITSNAM", ""), nchan)
    if elevation_unit is not None:
        zscale = [length_unit(elevation_unit, what="elevation_unit")] * nchan
        unit_fields = [str(elevation_unit)] * nchan
    else:
        zscale = []
        for i, u in enumerate(unit_fields):
            if not u:
                raise _FileError(path, line_of.get("UNITSNAM"),
                                 f"no unit for channel {i + 1} (UNITSNAM); pass "
                                 "{elevation_unit}", elevation_unit="elevation_unit=")
            try:
                zscale.append(length_unit(u, what=f"UNITSNAM channel {i + 1}"))
            except ValueError as exc:
                raise _FileError(path, line_of["UNITSNAM"], str(exc)) from None
    xunit = distance_unit if distance_unit is not None else header.get("XUNITS", "")
    if not xunit:
        raise _FileError(path, None, "no XUNITS in the header for DX; pass {distance_unit}",
                         distance_unit="distance_unit=")
    try:
        dx = dx_file * length_unit(xunit, what="XUNITS")
    except ValueError as exc:
        raise _FileError(path, line_of.get("XUNITS"), str(exc)) from None

    # count the rows before allocating: a corrupt NSAMP must not allocate terabytes
    rows = [k for k in range(end_line + 1, len(lines)) if lines[k].strip()]
    if len(rows) > nsamp:
        raise _FileError(path, rows[nsamp] + 1, f"more data rows than NSAMP={nsamp}")
    if len(rows) < nsamp:
        raise _FileError(path, len(lines), f"expected NSAMP={nsamp} data rows, found "
                                           f"{len(rows)}")
    data = np.empty((nsamp, nchan))
    for row, k in enumerate(rows):
        data[row] = _numbers(_erd_fields(lines[k]), lines[k], path, k + 1, nchan)

    profiles = []
    for i in range(nchan):
        meta = {"source": os.fspath(path), "format": "erd", "channel": i, "header": dict(header),
                "erd_header": list(pairs), "erd_format": codes,
                "units": {"elevation": unit_fields[i], "distance": str(xunit)}}
        profiles.append(Profile(data[:, i] * zscale[i], dx, start=0.0,
                                name=names[i] or f"channel {i + 1}", metadata=meta))
    return profiles


def write_erd(path: str | os.PathLike, profiles: Profile | Sequence[Profile], *,
              elevation_unit: str = "m", distance_unit: str = "m", title: str | None = None,
              digits: int = 10) -> None:
    """Write profiles as the channels of a UMTRI ERD text file.

    Parameters
    ----------
    path : str or path-like
        Output file.
    profiles : Profile or sequence of Profile
        Channels; all with the same ``dx`` and number of samples. Their
        stations start at 0 in the file (ERD stores no start station).
    elevation_unit, distance_unit : str
        Units written to ``UNITSNAM`` and ``XUNITS`` (values are converted).
    title : str, optional
        ``TITLE``; default the first profile's stored title or its name.
    digits : int
        Significant digits of the values.

    Notes
    -----
    Header keywords read by :func:`read_erd` (stored in the first profile's
    ``metadata["erd_header"]``) are written back in their order, including
    unknown ones; ``SHORTNAM``, ``UNITSNAM`` and ``XUNITS`` are replaced by the
    current names and units, and line 2's storage codes are kept. ``SHORTNAM``
    fields are 8 characters wide: longer profile names are cut to 8.

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "out.erd")
    >>> write_erd(path, [Profile([0.0, 0.001], dx=0.25, name="L")], elevation_unit="mm")
    >>> read_erd(path)[0].elevation.tolist()
    [0.0, 0.001]
    """
    if isinstance(profiles, Profile):
        profiles = [profiles]
    profiles = list(profiles)
    if not profiles or not all(isinstance(p, Profile) for p in profiles):
        raise TypeError("profiles must be a Profile or a non-empty sequence of Profiles")
    first = profiles[0]
    for k, p in enumerate(profiles[1:], 1):
        if len(p) != len(first) or abs(p.dx - first.dx) > 1e-9 * first.dx:
            raise ValueError(f"profiles: channel {k} has {len(p)} samples at dx={p.dx:g} m, "
                             f"channel 0 {len(first)} at dx={first.dx:g} m; all must match")
    zs = length_unit(elevation_unit, what="elevation_unit")
    xs = length_unit(distance_unit, what="distance_unit")
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 17:
        raise ValueError(f"digits must be an integer in [1, 17], got {digits!r}")
    names = []
    for p in profiles:
        name = str(p.name or "")
        names.append(name[:8])  # SHORTNAM fields are 8 characters wide by definition
    own = {"SHORTNAM": "".join(f"{n:<8s}" for n in names),
           "UNITSNAM": "".join(f"{elevation_unit:<8s}" for _ in profiles),
           "XUNITS": str(distance_unit)}
    stored = list(first.metadata.get("erd_header", []))
    if title is not None:
        own["TITLE"] = str(title)
    elif not any(k == "TITLE" for k, _ in stored):
        own["TITLE"] = str(first.name or "vbictl profile")
    out_pairs, done = [], set()
    for key, value in stored:
        if key in own:
            if key not in done:
                out_pairs.append((key, own[key]))
                done.add(key)
        else:
            out_pairs.append((key, value))
    for key in ("TITLE", "SHORTNAM", "UNITSNAM", "XUNITS"):
        if key in own and key not in done:
            out_pairs.insert(len(done), (key, own[key]))
            done.add(key)
    codes = list(first.metadata.get("erd_format", [-1, 1, 5, -1]))
    lines = ["ERDFILEV2.00",
             (f"{len(profiles):7d},{len(first):7d},{codes[0]:7d},{codes[1]:7d},{codes[2]:7d},"
             f"{first.dx / xs:15.{digits}g},{codes[3]:7d},")]
    for key, value in out_pairs:
        if len(key) > 8:
            raise ValueError(f"ERD header keyword {key!r} is longer than 8 characters")
        lines.append(f"{key:<8s}{value}")
    lines.append("END     ")
    table = np.column_stack([p.elevation / zs for p in profiles])
    fmt = f"%.{digits}g"
    body = "\n".join(" ".join(fmt % v for v in row) for row in table)
    Path(path).write_text("\n".join(lines) + "\n" + body + "\n", encoding="utf-8")


# -- CSV -----------------------------------------------------------------------------
def read_profile_csv(path: str | os.PathLike, distance_unit: str = "in", elevation_unit: str = "in",
                     *, header: bool | Literal["auto"] = "auto", delimiter: str = ",",
                     resample: float | None = None, name: str | None = None,
                     tolerance: float = STATION_TOLERANCE) -> Profile:
    """Read a two-column (distance, elevation) text file into a :class:`Profile`.

    Parameters
    ----------
    path : str or path-like
        The file. Blank lines and lines starting with ``#`` are skipped.
    distance_unit, elevation_unit : str
        Units of the two columns (default inches, as in the shared CSVs).
    header : bool or "auto"
        Whether the first line holds column names; ``"auto"`` (default) takes
        it as a header only when none of its fields is a number.
    delimiter : str
        Field separator (default ``","``); ``None`` splits on whitespace.
    resample : float, optional
        Spacing (m) to interpolate onto when the stations are not uniform;
        without it non-uniform stations raise :class:`ValueError`.
    name : str, optional
        Profile name (default the file's stem).
    tolerance : float
        Stations may deviate from the uniform grid by this fraction of ``dx``
        (printed rounding), see :meth:`Profile.from_samples`.

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "p.csv")
    >>> _ = open(path, "w").write("0,0\\n1,0.5\\n2,0\\n")
    >>> p = read_profile_csv(path)
    >>> round(p.dx, 4), round(float(p.elevation[1]), 5)
    (0.0254, 0.0127)
    """
    du = length_unit(distance_unit, what="distance_unit")
    eu = length_unit(elevation_unit, what="elevation_unit")
    if header not in (True, False, "auto"):
        raise ValueError(f"header must be True, False or 'auto', got {header!r}")
    lines = _read_lines(path)
    rows, line_no = [], []
    first_seen = False
    for k, text in enumerate(lines, 1):
        stripped = text.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = [f.strip() for f in (stripped.split(delimiter) if delimiter else stripped.split())]
        if not first_seen:
            first_seen = True
            if header is True or (header == "auto" and not any(map(_is_number, fields))):
                continue
        if len(fields) != 2:
            raise _FileError(path, k, f"expected 2 fields (distance, elevation), found "
                                      f"{len(fields)}: {stripped[:60]!r}")
        rows.append(_numbers(fields, stripped, path, k, 2))
        line_no.append(k)
    if len(rows) < 2:
        raise _FileError(path, None, f"needs at least 2 data rows, found {len(rows)}")
    table = np.array(rows)
    x, z = table[:, 0] * du, table[:, 1] * eu
    meta = {"source": os.fspath(path), "format": "csv",
            "units": {"distance": distance_unit, "elevation": elevation_unit}}
    label = name if name is not None else Path(path).stem
    if resample is None:
        bad = first_nonuniform(x, tolerance)
        if bad is not None:
            i, spacing, dx = bad
            if spacing <= 0:  # not a spacing at all: the stations go back or repeat
                found = (f"stations must increase: {x[i - 1] / du:.6g} then {x[i] / du:.6g} "
                         f"{distance_unit} (data row {i})")
                raise _FileError(path, line_no[i], found)
            found = (f"stations are not uniform: spacing {spacing / du:.6g} {distance_unit} "
                     f"here, typical spacing {dx / du:.6g} {distance_unit} (data row {i})")
            raise _FileError(path, line_no[i], literal(found) + "; pass {resample} to "
                             "interpolate", resample="resample=dx")
    return Profile.from_samples(x, z, resample=resample, name=label, metadata=meta,
                                tolerance=tolerance)


def write_profile_csv(path: str | os.PathLike, profile: Profile, *, distance_unit: str = "in",
                      elevation_unit: str = "in", header: bool = False, digits: int = 10) -> None:
    """Write ``distance, elevation`` rows (in the given units) for :func:`read_profile_csv`.

    Parameters
    ----------
    path : str or path-like
        Output file.
    profile : Profile
        The profile to write.
    distance_unit, elevation_unit : str
        Units of the two columns (default inches).
    header : bool
        Write a first line ``distance_<unit>,elevation_<unit>``.
    digits : int
        Significant digits of the values.

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "p.csv")
    >>> write_profile_csv(path, Profile([0.0, 0.0254], dx=0.0254))
    >>> open(path).read()
    '0,0\\n1,1\\n'
    """
    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a Profile, got {type(profile).__name__}")
    du = length_unit(distance_unit, what="distance_unit")
    eu = length_unit(elevation_unit, what="elevation_unit")
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 17:
        raise ValueError(f"digits must be an integer in [1, 17], got {digits!r}")
    fmt = f"%.{digits}g"
    out = [f"distance_{distance_unit},elevation_{elevation_unit}"] if header else []
    out += [f"{fmt % x},{fmt % z}" for x, z in zip(profile.distance / du, profile.elevation / eu)]
    Path(path).write_text("\n".join(out) + "\n", encoding="utf-8")
