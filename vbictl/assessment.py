"""The main job: assess a measured road profile on and before a bridge.

(The module is named after its result, :class:`Assessment`, so that ``vbictl.assess``
is always the function.)

:func:`assess` answers the study notes' closing recommendation -- *if a profile of
the bridge and its approach can be measured, analyse it with a vehicle-bridge model
to find the likely dynamic amplification* -- in one call. It computes, for each
wheel track:

* roughness: IRI overall, per fixed segment and on the approach and the span,
  continuous (short-base) IRI and where it peaks;
* straightedge compliance (by default 1/8 in over 10 ft and 1/4 in over 16 ft,
  rolling straightedge) with the station ranges out of tolerance;
* the ISO 8608 fit (``Gd(n0)``, waviness, class), the elevation PSD and the
  bridge-critical band ``lambda = v / f_1`` over the speed range, with the PSD at
  the notes' "characterization parameter 1" (``n = f_1 / 50 mph``);
* DAF and IM of every vehicle at every speed, the worst case, and whether IM
  exceeds AASHTO LRFD's 33 % dynamic load allowance (Table 3.6.2.1-1);
* remedies, each a grind a machine can cut (:class:`~vbictl.GrindingMachine`) and
  no rougher than the road: the least material that meets each straightedge
  specification, the least material that brings every vehicle's DAF under the
  target (:func:`~vbictl.grind_for_bridge`), and that grind also meeting every
  specification; each crossed again by every vehicle at every speed and ranked by
  what the owner asks -- does the worst DAF go under the target, does the surface
  meet the specifications, how much material, how deep. A band-stop of the
  critical wavelengths is reported beside them as a diagnostic of which
  wavelengths matter (it both cuts and fills, so it is not a remedy).

Everything the ``vbictl assess`` command prints or writes is a number held by
the returned :class:`Assessment`; the command and the report only present it.
This module never imports matplotlib.

Conventions
-----------
The vehicle starts at the first station of each track (front axle there, in
static equilibrium) and the first support is ``bridge_start`` (the approach
length) after it; ``bridge_start=0`` starts the vehicle at the bridge entry,
for profiles of the span only. The crossing ends when the last axle leaves the
span. A profile that ends before that is an error -- except when it ends less
than one sample interval short of it (a span profile whose last sample falls
just before the far support): then the crossing ends at the last station and
the shortfall is recorded in :attr:`Assessment.warnings`. Nothing is padded.
"""

from __future__ import annotations

import csv
import math
import warnings
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from . import _validation as check
from ._crossing import check_start
from ._format import DisplayUnits, span_text, spec_label
from ._validation import ParameterError, literal
from .bridges import STATIC_CONVENTIONS, Bridge
from .metrics import AASHTO_IM, DAF_SENSES, static_reference
from .profiles import (
    Profile,
    bandstop,
    check_straightedge,
    continuous_iri,
    fit_iso8608,
    grind,
    iri,
    profile_psd,
)
from .profiles.grinding import DEFAULT_MACHINE, GrindingInfeasible, GrindingMachine
from .remedies import grind_for_bridge, named_vehicles
from .simulate import LiftOffWarning, batch_crossings
from .units import DIMENSIONS, ft, inch, kmh, mile, mph, parse_quantity, slinch
from .units import g as _g
from .vehicles import GoldenCar, SprungMass, Vehicle

if TYPE_CHECKING:
    import os
    from collections.abc import Sequence

    from numpy.typing import ArrayLike

    from .bridges import StaticConvention
    from .metrics import DafSense

__all__ = [
    "AASHTO_IM",
    "DEFAULT_STRAIGHTEDGES",
    "NOTES_CHARACTERIZATION_SPEED",
    "Assessment",
    "Remedy",
    "TrackAssessment",
    "assess",
    "builtin_vehicles",
    "read_vehicles_csv",
]

#: The common straightedge specifications: (length, tolerance) in m.
DEFAULT_STRAIGHTEDGES = ((10 * ft, inch / 8), (16 * ft, inch / 4))
#: The notes' characterization speed: the PSD is read at ``n = f_1 / (50 mph)``.
NOTES_CHARACTERIZATION_SPEED = 50 * mph
#: The notes widen a stopband by +-20 % of its edge frequency.
STOPBAND_MARGIN = 0.2


def builtin_vehicles() -> dict[str, Vehicle]:
    """The study notes' vehicles, by the name ``vbictl assess --vehicle`` takes.

    * ``test-truck``: 200 slinch, 3.2 Hz (80852 lb/in), 20 % damping -- the
      notes' realistic parameter set;
    * ``golden-car``: the IRI reference quarter car (:class:`~vbictl.GoldenCar`)
      with a 200 slinch sprung mass (the notes compare it with the test truck
      but do not state its mass; 200 slinch makes the two equally heavy bodies);
    * ``truck-2.8hz``: 200 slinch, 2.8 Hz, 20 % -- the model-comparison study;
    * ``truck-10.5hz``: 200 slinch, 879292 lb/in, 2652.23 lbf s/in -- the 40 ft
      span study, as its script states it (``kt = 879292``; the FE runs' own vehicle 1,
      :func:`vbictl.examples.notes_fe_vehicle`, has 879 290 in the source's tables);
    * ``benchmark-truck``: 100 kip, 10 kip/ft, 100 % damping -- the benchmarking.

    Examples
    --------
    >>> v = builtin_vehicles()
    >>> sorted(v)
    ['benchmark-truck', 'golden-car', 'test-truck', 'truck-10.5hz', 'truck-2.8hz']
    >>> round(float(v["test-truck"].frequencies[0]), 2)
    3.2
    """
    from . import examples
    from .units import kip, lbf

    return {
        "test-truck": examples.notes_test_truck(),
        "golden-car": GoldenCar(200 * slinch),
        "truck-2.8hz": SprungMass.from_frequency(200 * slinch, 2.8, 0.2),
        "truck-10.5hz": SprungMass(200 * slinch, 879292 * lbf / inch, 2652.23 * lbf / inch),
        "benchmark-truck": SprungMass.from_damping_ratio(100 * kip / _g, 10 * kip / ft, 1.0),
    }


# --------------------------------------------------------------------------- vehicle tables
#: The columns with units: their kind of quantity (a key of :data:`vbictl.units.DIMENSIONS`)
#: and the SI unit a number without one is in.
_COLUMN_DIMENSIONS = {"mass": ("mass", "kg"), "frequency": ("frequency", "Hz"),
                      "stiffness": ("stiffness", "N/m"), "damping": ("damping", "Ns/m")}
#: The columns that take no unit, and what they hold instead.
_NO_UNIT = {"name": "a label", "type": "a label",
            "damping_ratio": "a fraction of critical damping"}
_VEHICLE_COLUMNS = {*_COLUMN_DIMENSIONS, *_NO_UNIT}


def _header_field(text: str) -> tuple[str, str]:
    """``"mass [slinch]"`` -> ``("mass", "slinch")``; no brackets -> SI."""
    text = text.strip()
    if "[" in text and text.endswith("]"):
        name, unit = text[:-1].split("[", 1)
        return name.strip().lower(), unit.strip()
    return text.lower(), ""


def _header_units(path, line: int, header: list[str], fields: list[tuple[str, str]]) -> None:
    """Refuse a repeated column and a header unit of the wrong kind, naming the column."""
    names = [f for f, _ in fields]
    for j, (name, unit) in enumerate(fields):
        where = f"{path}, line {line}, column {j + 1} ({header[j].strip()!r})"
        if name in names[:j]:
            raise ValueError(f"{where}: column {name!r} is also column "
                             f"{names.index(name) + 1}; give each column once")
        if not unit:
            continue
        if name in _NO_UNIT:
            raise ValueError(f"{where}: {name} takes no unit: {_NO_UNIT[name]}; got [{unit}]")
        kind = _COLUMN_DIMENSIONS[name][0]
        try:
            # the command line's check of a unit option (vbictl straightedge --station-unit)
            parse_quantity("1" + unit, dimension=kind)
        except ValueError:
            raise ValueError(f"{where}: [{unit}] is not a unit of {kind}; {kind} units: "
                             f"{', '.join(DIMENSIONS[kind])}") from None


def _cell(cells: dict, key: str, default=None) -> float:
    """A table cell in SI: its own unit, else the column's, else SI; of the column's kind."""
    text, unit, column = cells.get(key, ("", "", None))
    name = key if column is None else f"{key} (column {column})"
    if text == "":
        if default is None:
            raise ValueError(f"{name} is missing")
        return default
    if key in _NO_UNIT:
        try:
            value = parse_quantity(text, name=name)
            # parse_quantity reads a number with or without a unit; float() only without
            float(text)
        except ValueError:
            raise ValueError(f"{name}: {text!r} is not a plain number; {key} takes no unit: "
                             f"{_NO_UNIT[key]}") from None
        return value
    kind, si = _COLUMN_DIMENSIONS[key]
    return parse_quantity(text, name=name, default_unit=unit or si, dimension=kind)


def read_vehicles_csv(path) -> dict[str, Vehicle]:
    """Read a table of vehicles (one per row) for :func:`assess`.

    Columns (header row required, any order):

    ``name``
        Label of the vehicle (unique).
    ``type`` (optional)
        ``sprung-mass`` (default) or ``golden-car`` (the IRI quarter car scaled
        to ``mass`` as its sprung mass; its other cells must be empty).
    ``mass``
        Sprung mass.
    ``frequency`` or ``stiffness``
        Natural frequency or suspension stiffness.
    ``damping_ratio`` or ``damping`` (optional, default 0)
        Damping ratio (fraction of critical) or damping coefficient.

    Units: SI unless stated, either in the header in brackets (``mass [slinch]``,
    ``frequency [Hz]``, ``stiffness [lbf/in]``) or in a cell (``200slinch``);
    a unit in a cell wins. Any unit of :func:`vbictl.units.parse_quantity` of
    the column's kind (:data:`vbictl.units.DIMENSIONS`: mass, frequency,
    stiffness, damping: ``damping [lbf*s/in]``). ``damping_ratio`` takes no
    unit, nor do ``name`` and ``type``. Each column appears once.

    Parameters
    ----------
    path : str or path-like
        The CSV file.

    Returns
    -------
    dict
        Name -> :class:`~vbictl.Vehicle`, in file order.

    Raises
    ------
    ValueError
        Naming the file, line and column of a bad cell or header field, and the
        kind of quantity a column takes.

    Examples
    --------
    >>> import tempfile, os
    >>> text = "name,mass [slinch],frequency [Hz],damping_ratio\\ntruck,200,3.2,0.2\\n"
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = os.path.join(d, "v.csv")
    ...     _ = open(path, "w").write(text)
    ...     v = read_vehicles_csv(path)
    >>> round(float(v["truck"].frequencies[0]), 2), round(float(v["truck"].damping_ratio), 2)
    (3.2, 0.2)
    """
    path = Path(path)
    with open(path, newline="", encoding="utf-8") as fh:
        rows = [(k + 1, r) for k, r in enumerate(csv.reader(fh))
                if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"{path}: no header row (expected name, mass, frequency, ...)")
    line0, header = rows[0]
    fields = [_header_field(h) for h in header]
    names = [f for f, _ in fields]
    unknown = sorted(set(names) - _VEHICLE_COLUMNS)
    if unknown:
        raise ValueError(f"{path}, line {line0}: unknown column(s) {unknown}; known: "
                         f"{sorted(_VEHICLE_COLUMNS)}")
    if "name" not in names or "mass" not in names:
        raise ValueError(f"{path}, line {line0}: columns 'name' and 'mass' are required")
    _header_units(path, line0, header, fields)
    out: dict[str, Vehicle] = {}
    for line, row in rows[1:]:
        if len(row) != len(fields):
            raise ValueError(f"{path}, line {line}: {len(row)} fields, the header has "
                             f"{len(fields)}")
        cells = {f: (c.strip(), u, j + 1) for j, ((f, u), c) in enumerate(zip(fields, row))}
        name = cells["name"][0]
        if not name or name in out:
            raise ValueError(f"{path}, line {line}: name {name!r} is empty or repeated")
        kind = cells.get("type", ("", ""))[0].lower() or "sprung-mass"
        try:
            if kind == "golden-car":
                # the quarter car's own parameters are fixed: a value given is not used
                unused = [f for f in ("frequency", "stiffness", "damping_ratio", "damping")
                          if cells.get(f, ("",))[0]]
                if unused:
                    raise ValueError(f"a golden-car row takes only mass, got {', '.join(unused)}")
                out[name] = GoldenCar(_cell(cells, "mass"))
                continue
            if kind != "sprung-mass":
                raise ValueError(f"type must be sprung-mass or golden-car, got {kind!r}")
            has_f, has_k = cells.get("frequency", ("",))[0], cells.get("stiffness", ("",))[0]
            if bool(has_f) == bool(has_k):
                raise ValueError("give exactly one of frequency and stiffness")
            has_c = cells.get("damping", ("",))[0]
            if has_c and cells.get("damping_ratio", ("",))[0]:
                raise ValueError("give damping_ratio or damping, not both")
            mass = _cell(cells, "mass")
            k = (mass * (2 * np.pi * _cell(cells, "frequency")) ** 2 if has_f
                 else _cell(cells, "stiffness"))
            c = (_cell(cells, "damping") if has_c
                 else 2 * _cell(cells, "damping_ratio", 0.0) * np.sqrt(k * mass))
            out[name] = SprungMass(mass, k, c)
        except ValueError as exc:
            raise ValueError(f"{path}, line {line}: {exc}") from None
    if not out:
        raise ValueError(f"{path}: no vehicle rows after the header")
    return out


# --------------------------------------------------------------------------- results
@dataclass
class Remedy:
    """One remedy applied to a track's crossing stretch.

    Attributes
    ----------
    name : str
        E.g. ``"grind 1/8 in / 10 ft"``, ``"bridge-aware grind"`` or
        ``"band-stop 12.2-42.8 ft (diagnostic)"``.
    kind : str
        ``"grind"`` (least material that meets a straightedge specification),
        ``"bridge"`` (least material that keeps every DAF under the target,
        :func:`~vbictl.grind_for_bridge`), ``"bridge+spec"`` (that and every
        specification) or ``"bandstop"`` (the diagnostic).
    profile : Profile
        The treated stretch.
    volume : float
        Material removed per unit width (m^3/m = m^2). For the band-stop, which
        both lowers and raises the surface, what a grinder would have to remove to
        reach the filtered shape (the filtered surface lowered by its largest rise).
    max_depth : float
        Deepest cut (m).
    details : dict
        Kind-specific numbers (ground length, machine passes, the LP's size, the
        band-stop's cut and fill...).
    iri : float
        IRI of the treated stretch (m/km).
    straightedge_passed : dict
        ``"L/tol"`` label -> whether the treated stretch meets each specification.
    recommendable : bool
        Whether it is a surface a grinding machine can cut (False for the band-stop).
    passes : int or None
        Machine passes the deepest cut needs.
    """

    name: str
    kind: str
    profile: Profile
    volume: float
    max_depth: float
    details: dict
    iri: float
    straightedge_passed: dict
    recommendable: bool = True
    passes: int | None = None


@dataclass
class TrackAssessment:
    """Everything :func:`assess` computes for one wheel track.

    Attributes
    ----------
    name : str
    profile : Profile
        The whole track as given (its own stations).
    stretch : Profile
        The stations the vehicle drives, renumbered from 0 at the vehicle start
        (what the crossings and remedies use).
    iri : IRIResult
        Over the whole track, with ``segments`` of ``segment_length``.
    sections : dict
        ``"approach"`` and ``"bridge"`` -> IRI (m/km) counted over that part
        (simulation started at the track's start), or ``None`` when the part
        holds no complete counted interval.
    continuous_iri : pandas.DataFrame
        :func:`~vbictl.continuous_iri` of the track.
    straightedge : list of StraightedgeCheck
    iso_fit : ISO8608Fit or None
    iso_fit_error : str or None
        Why the fit could not be made (too short a profile), when it could not.
    spectrum : ProfileSpectrum
        Welch elevation PSD of the whole track.
    critical : dict
        The bridge-critical band (module docstring).
    remedies : list of Remedy
    crossing_end : float
        Front-axle station (m, from the vehicle start) where the crossings end.
    offset : float
        Approach length (m): the first support is this far after the vehicle start.
    vehicle_start : float
        Station of the track (its own numbering, m) where the vehicle starts.
    """

    name: str
    profile: Profile
    stretch: Profile
    iri: object
    sections: dict
    continuous_iri: object
    straightedge: list
    iso_fit: object
    iso_fit_error: str | None
    spectrum: object
    critical: dict
    remedies: list
    crossing_end: float
    offset: float = 0.0
    vehicle_start: float = 0.0

    @property
    def bridge_station(self) -> float:
        """Station of the track (its own numbering, m) of the first support."""
        return self.vehicle_start + self.offset


@dataclass
class Assessment:
    """The result of :func:`assess`: every number of the ``vbictl assess`` report.

    Attributes
    ----------
    bridge : Bridge
    vehicles : dict
        Name -> Vehicle.
    speeds : numpy.ndarray
        (m/s).
    bridge_start : float
        Approach length (m) from each track's first station to the first support.
    static : str
        DAF reference of the headline ``daf`` and ``im`` columns.
    window : None, str or tuple
        DAF window (see :meth:`vbictl.CrossingResponse.daf`).
    tracks : list of TrackAssessment
    crossings : pandas.DataFrame
        One row per track x vehicle x speed on the profile as measured:
        ``track``, ``vehicle``, ``speed`` (m/s), ``speed_mph``, ``output_point`` (span
        station of the governing deflection, m: midspan, or the governing midspan of a
        multi-span bridge), ``daf_model``,
        ``daf_beam``, ``daf`` (the ``static`` one), ``im`` (``daf - 1``),
        ``im_exceeds_aashto``, ``max_displacement`` (m), ``max_contact_force``,
        ``min_contact_force`` (N), ``max_vehicle_acceleration`` (m/s^2), ``lift_off``.
    remedy_crossings : pandas.DataFrame
        The same columns plus ``remedy``, for each remedied stretch.
    warnings : list of str
        Physical and data warnings (lift-off, profile shortfall...).
    settings : dict
        The options used.
    """

    bridge: Bridge
    vehicles: dict
    speeds: np.ndarray
    bridge_start: float
    static: StaticConvention
    window: object
    tracks: list
    crossings: object
    remedy_crossings: object
    warnings: list = field(default_factory=list)
    settings: dict = field(default_factory=dict)

    # -- headline numbers ----------------------------------------------------------
    @property
    def worst(self) -> dict:
        """The crossing with the largest DAF (a row of :attr:`crossings` as a dict)."""
        row = self.crossings.loc[self.crossings["daf"].idxmax()]
        return {k: _plain(v) for k, v in row.items()}

    @property
    def exceeds_aashto(self) -> bool:
        """Whether the worst IM exceeds AASHTO's 33 %."""
        return bool(self.worst["im"] > AASHTO_IM)

    @property
    def target(self) -> float:
        """The DAF the remedies aim under (default 1 + AASHTO's 33 %)."""
        return float(self.settings.get("target", 1.0 + AASHTO_IM))

    def remedy_table(self):
        """One row per track x remedy, ranked: what the owner asks of each.

        Columns: ``track``, ``rank`` (1 = recommended; the profile as measured has
        rank 0, the band-stop diagnostic none), ``remedy``, ``kind``, ``worst_daf``
        and ``worst_im`` (over vehicles and speeds, re-simulated on the treated
        stretch), ``meets_target``, ``meets_specs`` (every straightedge
        specification), ``meets <spec>`` per specification, ``volume`` (m^3/m),
        ``max_depth`` (m), ``passes``, ``iri`` (m/km: of the stretch the vehicle
        crosses, where the remedies apply -- not the whole profile's, the track's
        :attr:`~TrackAssessment.iri`) and ``recommendable``.
        Within a track, recommendable remedies are ranked by: the worst DAF under
        the target first, then every specification met, then the least
        material, then the shallowest cut.
        """
        import pandas as pd

        rows = []
        tol = 1e-6  # the re-simulated DAF is the LP's to rounding; HiGHS works to 1e-7
        for t in self.tracks:
            base = self.crossings[self.crossings["track"] == t.name]
            passed = _passes(t.stretch, self)
            rows.append({"track": t.name, "rank": 0, "remedy": "as measured", "kind": "none",
                         "worst_daf": base["daf"].max(), "worst_im": base["daf"].max() - 1.0,
                         "meets_target": bool(base["daf"].max() <= self.target * (1 + tol)),
                         "meets_specs": all(passed.values()),
                         **{f"meets {k}": v for k, v in passed.items()},
                         "volume": 0.0, "max_depth": 0.0, "passes": 0,
                         "iri": float(iri(t.stretch).value), "recommendable": False})
            ranked = []
            for r in t.remedies:
                sub = self.remedy_crossings[(self.remedy_crossings["track"] == t.name)
                                            & (self.remedy_crossings["remedy"] == r.name)]
                worst = sub["daf"].max()
                ranked.append({"track": t.name, "rank": None, "remedy": r.name, "kind": r.kind,
                               "worst_daf": worst, "worst_im": worst - 1.0,
                               "meets_target": bool(worst <= self.target * (1 + tol)),
                               "meets_specs": all(r.straightedge_passed.values()),
                               **{f"meets {k}": v for k, v in r.straightedge_passed.items()},
                               "volume": r.volume, "max_depth": r.max_depth,
                               "passes": r.passes, "iri": r.iri,
                               "recommendable": r.recommendable})
            order = sorted((row for row in ranked if row["recommendable"]),
                           key=lambda row: (not row["meets_target"], not row["meets_specs"],
                                            row["volume"], row["max_depth"]))
            for k, row in enumerate(order, 1):
                row["rank"] = k
            rows += order + [row for row in ranked if not row["recommendable"]]
        table = pd.DataFrame(rows)
        table["rank"] = table["rank"].astype("Int64")
        table["passes"] = table["passes"].astype("Int64")
        return table

    def recommendation(self, track: int | str | None = None) -> dict:
        """The recommended remedy of a track (default the first): a remedy-table row as a
        dict with ``"verdict"``: ``"none needed"`` (the profile as measured meets the
        target), ``"meets target"`` or ``"closest"`` (no remedy meets it)."""
        table = self.remedy_table()
        name = self.tracks[0].name if track is None else track
        sub = table[table["track"] == name]
        if sub.empty:
            raise ValueError(f"track {track!r} is none of {[t.name for t in self.tracks]}")
        measured = sub.iloc[0]
        candidates = sub[sub["rank"].notna() & (sub["rank"] > 0)]
        if measured["meets_target"] or candidates.empty:
            row = measured.to_dict()
            row["verdict"] = "none needed" if measured["meets_target"] else "no remedy"
            return {k: _plain(v) for k, v in row.items()}
        best = candidates.sort_values("rank").iloc[0].to_dict()
        best["verdict"] = "meets target" if best["meets_target"] else "closest"
        if not best["meets_target"]:  # closest: the lowest worst DAF, whatever the material
            best = candidates.loc[candidates["worst_daf"].idxmin()].to_dict()
            best["verdict"] = "closest"
        return {k: _plain(v) for k, v in best.items()}

    def conclusion(self, units: str = "US") -> list[str]:
        """A short plain-language conclusion, one sentence per item, in ``units`` ("US": mph,
        in/mi, ft³ per ft, in; "SI": km/h, m/km, m³ per m, mm)."""
        u = DisplayUnits.of(units)
        w = self.worst
        lines = [
            f"Worst case: DAF {w['daf']:.2f} (IM {100 * w['im']:.0f} %) for {w['vehicle']} at "
            f"{u.show('speed', w['speed'], '.0f')} on {w['track']}, which "
            + ("EXCEEDS" if self.exceeds_aashto else "is within")
            + f" AASHTO's {100 * AASHTO_IM:.0f} % dynamic load allowance."]
        for t in self.tracks:
            on_bridge = t.sections.get("bridge")
            iri = (".0f" if u.system == "US" else ".2f")  # in/mi are 63 times m/km
            text = f"{t.name}: IRI {u.show('iri', t.iri.value, iri)} over the profile"
            if on_bridge is not None:
                text += f", {u.show('iri', on_bridge, iri)} on the span"
            failed = [spec_label(c.length, c.tolerance) for c in t.straightedge if not c.passed]
            text += ("; it fails the " + " and ".join(failed) + " straightedge specification"
                     + ("s" if len(failed) > 1 else "") if failed
                     else "; it meets every straightedge specification checked") + "."
            lines.append(text)
        table = self.remedy_table()
        for t in self.tracks:
            if not t.remedies:
                continue
            lines += self._recommendation_lines(t, table[table["track"] == t.name], u)
        n_lift = int(self.crossings["lift_off"].sum())
        if n_lift:
            lines.append(
                f"Wheel lift-off in {n_lift} of {len(self.crossings)} crossings of the profile as "
                "measured: the linear model keeps the wheel on the road, so those DAFs are not "
                "physical (the road is rough enough to bounce the vehicle off it).")
        lines.append(
            "As the study notes recommend, the amplification comes from simulating the measured "
            "profile with a vehicle-bridge model: profiles of equal IRI or equal spectral power "
            "can amplify very differently, because where the features lie matters.")
        return lines

    def _recommendation_lines(self, t, sub, u) -> list[str]:
        rec = self.recommendation(t.name)
        base = sub.iloc[0]["worst_daf"]
        out = []
        volume = u.volume[0].split("/")  # "ft³/ft": ft^3 per ft of lane width
        per_width = f"{u.ascii('volume').split('/')[0]} per {volume[1]}"

        def material(row):
            passes = "" if row["passes"] is None else f", {row['passes']} pass(es)"
            return (f"removing {row['volume'] / u.volume[1]:.3g} {per_width} of lane width "
                    f"(deepest cut {u.show('elevation', row['max_depth'], '.2f')}{passes})")

        def specs(row):
            missed = [k[len("meets "):] for k in sub.columns
                      if k.startswith("meets ") and not row.get(k, True)]
            return ("and meets every straightedge specification" if not missed else
                    "but does not meet the " + " and ".join(missed) + " specification")

        if rec["verdict"] == "none needed":
            out.append(f"{t.name}: no grinding is needed for the bridge: the worst DAF "
                       f"{base:.2f} is within the target {self.target:.2f}.")
        elif rec["verdict"] == "meets target":
            out.append(f"{t.name}: recommended remedy: {rec['remedy']}; it lowers the worst DAF "
                       f"from {base:.2f} to {rec['worst_daf']:.2f} (target {self.target:.2f}) "
                       f"{specs(rec)}, {material(rec)}.")
            cheaper = sub[sub["recommendable"] & sub["meets_target"]
                          & (sub["volume"] < rec["volume"] * (1 - 1e-9))]
            if not cheaper.empty:
                c = cheaper.sort_values("volume").iloc[0]
                out.append(f"{t.name}: {c['remedy']} meets the target with less material "
                           f"({c['volume'] / u.volume[1]:.3g} {per_width}) but leaves the "
                           "surface out "
                           "of specification.")
        else:
            out.append(f"{t.name}: no remedy brings the worst DAF under the target "
                       f"{self.target:.2f}; the closest is {rec['remedy']}, which lowers it "
                       f"from {base:.2f} to {rec['worst_daf']:.2f}, {material(rec)}.")
        band = sub[sub["kind"] == "bandstop"]
        if not band.empty:
            b = band.iloc[0]
            out.append(f"{t.name}: removing only the bridge-critical wavelengths ({b['remedy']}) "
                       f"would leave a worst DAF of {b['worst_daf']:.2f}: those wavelengths are "
                       "what amplify the bridge (a filter that also fills, so not a grind).")
        return out

    # -- export --------------------------------------------------------------------
    def to_dict(self, units: str = "US") -> dict:
        """Every number of the report as plain (JSON-serialisable) Python values, SI units.

        Keys name their unit where it is not SI-obvious (``_m_per_km``, ``_mph``). The
        ``conclusion`` sentences are in ``units`` ("US" or "SI", as the report's), which
        ``conclusion_units`` records.
        """
        d = {
            "units": "SI (m, kg, N, s, Hz; PSD m^3; volumes m^3 per m width) unless a key says",
            "settings": self.settings,
            "bridge": _bridge_dict(self.bridge),
            "vehicles": {name: _vehicle_dict(v) for name, v in self.vehicles.items()},
            "speeds": self.speeds.tolist(),
            "speeds_mph": (self.speeds / mph).tolist(),
            "bridge_start": self.bridge_start,
            "static": self.static,
            "window": self.window,
            "tracks": [_track_dict(t) for t in self.tracks],
            "worst": self.worst,
            "aashto_im": AASHTO_IM,
            "exceeds_aashto": self.exceeds_aashto,
            "remedies": _records(self.remedy_table()),
            "crossings": _records(self.crossings),
            "remedy_crossings": _records(self.remedy_crossings),
            "warnings": list(self.warnings),
            "conclusion": self.conclusion(units),
            "conclusion_units": units,
        }
        return _plain(d)

    def summary(self, units: str = "US") -> str:
        """The printed summary, in ``units``: "US" (ft, in, mph, lbf, in/mi; default) or
        "SI" (m, mm, km/h, kN, m/km), as the report's ``units``."""
        u = DisplayUnits.of(units)
        (L, lu), (E, eu), (V, vu), (F, fu) = u.length, u.elevation, u.speed, u.force
        iri_unit, iri_size = u.iri
        vol = u.ascii("volume")
        b = self.bridge
        out = [(f"bridge    {span_text(b, units)}, f1 = {b.frequencies[0]:.3f} Hz, "
               f"{b.n_modes} mode(s); approach {self.bridge_start / lu:g} {L}"),
               f"vehicles  {', '.join(self.vehicles)}",
               (f"speeds    {self.speeds.min() / vu:.1f} to {self.speeds.max() / vu:.1f} {V} "
               f"({self.speeds.size} speeds); DAF static reference '{self.static}'")]
        for t in self.tracks:
            out += ["", (f"track {t.name}: {t.profile.length / lu:.1f} {L}, dx = "
                    f"{t.profile.dx / eu:.4g} {E}")]
            parts = "".join(f", {k} {v / iri_size:.{1 if u.system == 'US' else 2}f}"
                            for k, v in t.sections.items() if v is not None)
            out.append(f"  IRI {t.iri.value / iri_size:.{1 if u.system == 'US' else 2}f} "
                       f"{iri_unit} overall{parts}; {t.iri.describe_segments(lu, L)}")
            ci = t.continuous_iri
            k = int(ci["iri"].idxmax())
            out.append(f"  continuous IRI ({self.settings['continuous_iri_base'] / lu:g} {L}) "
                       f"max {u.show('iri', ci['iri'][k], '.0f' if u.system == 'US' else '.2f')}"
                       f" at {ci['station'][k] / lu:.1f} {L}")
            for c in t.straightedge:
                verdict = "pass" if c.passed else f"FAIL, {len(c.violations)} violation(s)"
                out.append(f"  straightedge {spec_label(c.length, c.tolerance)}: {verdict}, "
                           f"max |deviation| {c.max_deviation / eu:.3f} {E}")
            if t.iso_fit is not None:
                out.append(f"  ISO 8608: Gd(n0) = {t.iso_fit.gd0 * 1e6:.3g}e-6 m^3, w = "
                           f"{t.iso_fit.waviness:.2f}, "
                           + (f"class {t.iso_fit.road_class}" if t.iso_fit.iso_like else
                              "not an ISO 8608-like spectrum (no class)"))
            else:
                out.append(f"  ISO 8608 fit: not available ({t.iso_fit_error})")
            cr = t.critical
            p50 = cr["psd_at_notes_speed"]
            out.append(f"  critical wavelengths {cr['wavelength_min'] / lu:.1f} to "
                       f"{cr['wavelength_max'] / lu:.1f} {L}; PSD at n = f1/50 mph: "
                       + (f"{p50 * 1e6:.3g}e-6 m^3" if p50 is not None else "n/a"))
        speed_col, defl_col, force_col = f"speed {V}", f"max defl {E}", f"max force {F}"
        out += ["", (f"{'vehicle':<16}{speed_col:>10}{'DAF':>7}{'IM %':>7}{defl_col:>13}"
                    f"{force_col:>15}{'lift-off':>10}")]
        for _, r in self.crossings.iterrows():
            prefix = r["vehicle"] if len(self.tracks) == 1 else f"{r['track']}:{r['vehicle']}"
            out.append(f"{prefix:<16}{r['speed'] / vu:>10.1f}{r['daf']:>7.3f}"
                       f"{100 * r['im']:>7.1f}{r['max_displacement'] / eu:>13.4f}"
                       f"{r['max_contact_force'] / fu:>15.{0 if u.system == 'US' else 1}f}"
                       f"{'yes' if r['lift_off'] else 'no':>10}")
        if any(t.remedies for t in self.tracks):
            table = self.remedy_table()
            cut_col = f"max cut {E}"
            out += ["", (f"{'rank':<5}{'remedy':<40}{'worst DAF':>10}{'specs':>6}{vol:>9}"
                         f"{cut_col:>11}{'passes':>7}{'stretch IRI':>12}")]
            for _, r in table.iterrows():
                label = r["remedy"] if len(self.tracks) == 1 else f"{r['track']}: {r['remedy']}"
                rank = "-" if _isna(r["rank"]) else str(int(r["rank"]))
                passes = "" if _isna(r["passes"]) else str(int(r["passes"]))
                out.append(f"{rank:<5}{label:<40}{r['worst_daf']:>10.3f}"
                           f"{'yes' if r['meets_specs'] else 'no':>6}"
                           f"{r['volume'] / u.volume[1]:>9.3g}{r['max_depth'] / eu:>11.3f}"
                           f"{passes:>7}"
                           f"{r['iri'] / iri_size:>12.{0 if u.system == 'US' else 2}f}")
            out.append(f"(rank: DAF under {self.target:.2f} first, then every specification met, "
                       "then the least material; - = a diagnostic, not a remedy)")
            stretches = "; ".join(
                ("" if len(self.tracks) == 1 else f"{t.name} ")
                + f"{t.stretch.start / lu:.0f} to {t.stretch.end / lu:.0f} {L}"
                for t in self.tracks)
            out.append(f"(stretch IRI: {iri_unit} over the stretch the vehicle crosses, "
                       f"{stretches}, where the remedies apply; the track's IRI above is its "
                       "whole profile's)")
        out += [""] + [f"warning: {w}" for w in self.warnings]
        out += [f"- {line}" for line in self.conclusion(units)]
        return "\n".join(out).replace("\n\n\n", "\n\n")

    def write_report(self, out: str | os.PathLike, **kwargs):
        """Write the report folder (see :func:`vbictl.plotting.write_assessment_report`)."""
        from .plotting import write_assessment_report

        return write_assessment_report(self, out, **kwargs)


def _isna(value) -> bool:
    """Whether a table cell is missing (pandas' NA, NaN or None)."""
    import pandas as pd

    return bool(pd.isna(value))


def _passes(profile, a: Assessment) -> dict:
    return {spec_label(L, tol): bool(check_straightedge(profile, L, tol).passed)
            for L, tol in a.settings["straightedges_si"]}


# --------------------------------------------------------------------------- JSON helpers
def _plain(obj):
    """Numpy scalars and arrays, tuples and NaN to JSON-friendly Python values."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return None if math.isnan(v) else v
    return obj


def _records(df) -> list[dict]:
    return [{k: _plain(v) for k, v in row.items()} for row in df.to_dict(orient="records")]


def _bridge_dict(b: Bridge) -> dict:
    d = {"type": type(b).__name__, "length": b.length, "frequencies": b.frequencies,
         "n_modes": b.n_modes, "damping_ratio": b.damping_ratio,
         "modal_mass": b.modal_mass, "modal_stiffness": b.modal_stiffness}
    for attr in ("EI", "mass_per_length", "span_lengths"):
        if hasattr(b, attr):
            d[attr] = getattr(b, attr)
    return d


def _vehicle_dict(v: Vehicle) -> dict:
    d = {"type": type(v).__name__, "weight": v.weight, "frequencies": v.frequencies}
    for attr in ("mass", "stiffness", "damping", "damping_ratio", "sprung_mass", "unsprung_mass",
                 "suspension_stiffness", "suspension_damping", "tire_stiffness"):
        if hasattr(v, attr):
            d[attr] = getattr(v, attr)
    return d


def _track_dict(t: TrackAssessment) -> dict:
    ci = t.continuous_iri
    k = int(ci["iri"].idxmax())
    fit = t.iso_fit
    return {
        "name": t.name,
        "start": t.profile.start, "end": t.profile.end, "dx": t.profile.dx,
        "vehicle_start_station": t.vehicle_start,
        "bridge_station": t.bridge_station,
        "crossing_end": t.crossing_end,
        # the remedies' iri_m_per_km are over this stretch, the track's over its profile
        "remedy_stretch": [t.stretch.start, t.stretch.end],
        "iri_m_per_km": t.iri.value,
        "iri_counted_range": [t.iri.start, t.iri.end],
        "iri_segments": _records(t.iri.segments),
        "iri_sections_m_per_km": t.sections,
        "continuous_iri": {"max_m_per_km": float(ci["iri"][k]), "station": float(ci["station"][k]),
                           "start": float(ci["start"][k]), "end": float(ci["end"][k])},
        "straightedge": [{"spec": spec_label(c.length, c.tolerance), "length": c.length,
                          "tolerance": c.tolerance, "kind": c.kind, "passed": c.passed,
                          "max_deviation": c.max_deviation,
                          "violations": _records(c.violations)} for c in t.straightedge],
        "iso8608": (None if fit is None else
                    {"gd0": fit.gd0, "waviness": fit.waviness,
                     "road_class": fit.road_class if fit.iso_like else None,
                     "iso_like": fit.iso_like, "band": list(fit.band)}),
        "iso8608_error": t.iso_fit_error,
        "psd_segment_length": t.spectrum.metadata["segment_length"],
        "critical": t.critical,
        "remedies": [{"name": r.name, "kind": r.kind, "volume": r.volume,
                      "max_depth": r.max_depth, "passes": r.passes,
                      "recommendable": r.recommendable, "iri_m_per_km": r.iri,
                      "straightedge_passed": r.straightedge_passed, **r.details}
                     for r in t.remedies],
    }


# --------------------------------------------------------------------------- computing
def _as_tracks(profiles) -> list[Profile]:
    if isinstance(profiles, Profile):
        return [profiles]
    if isinstance(profiles, (list, tuple)) and profiles and all(
            isinstance(p, Profile) for p in profiles):
        return list(profiles)
    raise TypeError("profile must be a vbictl Profile or a non-empty list of them (tracks); "
                    f"got {type(profiles).__name__}")


def _crossing_end(track: Profile, bridge: Bridge, vehicle_offsets, bridge_start: float,
                  warn: list) -> tuple[float, object]:
    """Front-axle station (from the vehicle start) where the crossings end, and ``until``."""
    exit_station = bridge_start + bridge.length + float(np.max(vehicle_offsets))
    need = exit_station - float(np.min(vehicle_offsets))
    have = track.length
    if have >= need - 1e-9 * track.dx:
        return exit_station, "exit"
    if have >= need - track.dx:
        end = have + float(np.min(vehicle_offsets))
        warn.append(f"{track.name}: the profile ends {(need - have) / inch:.2f} in "
                    f"({need - have:.4g} m, less than one sample interval) before the last axle "
                    f"leaves the span; the crossings end at its last station, "
                    f"{(end - bridge_start) / bridge.length:.2%} of the way across the span")
        return end, end
    found = (f"profile {track.name!r} has {have / ft:.2f} ft ({have:.4g} m) from the vehicle "
             f"start but the crossing needs {need / ft:.2f} ft: ")
    raise ParameterError(
        literal(found) + f"{{approach}} {bridge_start / ft:g} ft + span {bridge.length / ft:g} "
        "ft; give a shorter {approach} (0 starts the vehicle at the bridge entry, for a "
        "profile of the span only) or a longer profile", approach="approach (bridge_start)")


def _stretch(q: Profile, x_end: float) -> Profile:
    """Samples of ``q`` (starting at 0) up to the first station at or after ``x_end``."""
    k = min(len(q) - 1, math.ceil((x_end - q.start) / q.dx - 1e-9))
    return q if k == len(q) - 1 else q.slice(q.start, q.start + k * q.dx)


def _sections(p: Profile, x0: float, offset: float, length: float) -> dict:
    out = {}
    for key, (a, b) in {"approach": (x0, x0 + offset),
                        "bridge": (x0 + offset, min(x0 + offset + length, p.end))}.items():
        try:
            out[key] = float(iri(p, over=(a, b)).value) if b > a else None
        except ValueError:  # no complete counted interval in the part
            out[key] = None
    return out


def _critical(p_spectrum, bridge: Bridge, speeds: np.ndarray, margin: float) -> dict:
    f1 = float(bridge.frequencies[0])
    vmin, vmax = float(speeds.min()), float(speeds.max())
    n_lo, n_hi = f1 / vmax, f1 / vmin
    n50 = f1 / NOTES_CHARACTERIZATION_SPEED
    try:
        p50 = float(p_spectrum.at(n50))
    except ValueError:
        p50 = None
    n, psd = p_spectrum.n, p_spectrum.psd
    inband = (n >= n_lo) & (n <= n_hi)
    dn = n[1] - n[0]
    band_var = float(np.sum(psd[inband]) * dn)
    return {"bridge_frequency": f1, "speed_min": vmin, "speed_max": vmax,
            "wavelength_min": vmin / f1, "wavelength_max": vmax / f1,
            "n_min": n_lo, "n_max": n_hi,
            "notes_speed": NOTES_CHARACTERIZATION_SPEED, "n_at_notes_speed": n50,
            "wavelength_at_notes_speed": 1.0 / n50, "psd_at_notes_speed": p50,
            "band_rms": math.sqrt(band_var), "band_bins": int(inband.sum()),
            "stopband": [n_lo * (1 - margin), n_hi * (1 + margin)], "stopband_margin": margin}


def _remedies(stretch: Profile, straightedges, critical: dict, *, bridge, fleet, speeds,
              bridge_start, until, static, window, dt, machine, target, bridge_grinding,
              notes, start="slope", sense="down") -> list[Remedy]:
    """The remedies of one track's crossing stretch (module docstring)."""
    out = []

    def passes(prof):
        return {spec_label(L, tol): bool(check_straightedge(prof, L, tol).passed)
                for L, tol in straightedges}

    def remedy(name, kind, ground, volume, max_depth, details, recommendable=True):
        return Remedy(name=name, kind=kind, profile=ground, volume=volume, max_depth=max_depth,
                      details=details, iri=float(iri(ground).value),
                      straightedge_passed=passes(ground), recommendable=recommendable,
                      passes=machine.passes(max_depth) if recommendable else None)

    for L, tol in straightedges:
        try:
            g = grind(stretch, L, tol, method="optimal", machine=machine)
        except GrindingInfeasible as exc:
            notes.append(f"{stretch.name}: grinding to {spec_label(L, tol)}: {exc}")
            continue
        out.append(remedy(f"grind {spec_label(L, tol)}", "grind", g.profile, g.volume,
                          g.max_depth, {"ground_length": g.ground_length,
                                        "method": "optimal (machine-cuttable)", "length": L,
                                        "tolerance": tol}))
    if bridge_grinding:
        for spec in [None] + ([list(straightedges)] if straightedges else []):
            label = "bridge-aware grind" + ("" if spec is None else " + specs")
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", LiftOffWarning)
                    b = grind_for_bridge(stretch, bridge, fleet, speeds, bridge_start=bridge_start,
                                         target=target, static=static, window=window,
                                         machine=machine, spec=spec, until=until, dt=dt,
                                         start=start, sense=sense)
            except GrindingInfeasible as exc:
                notes.append(f"{stretch.name}: {label}: {exc}")
                continue
            if not b.feasible:
                label += f" (best achievable DAF {b.best_achievable:.3f})"
            out.append(remedy(label, "bridge" if spec is None else "bridge+spec", b.profile,
                              b.volume, b.max_depth,
                              {"ground_length": b.ground_length, "target": b.target,
                               "feasible": b.feasible, "best_achievable": b.best_achievable,
                               "lp": dict(b.lp), "lp_difference": b.lp_difference,
                               "specs": [spec_label(*s_) for s_ in spec or []]}))
    lo, hi = critical["stopband"]
    centre = 0.5 * (lo + hi)
    rel = (hi - lo) / (hi + lo)
    f = bandstop(stretch, 1.0 / centre, rel_width=rel)
    diff = stretch.elevation - f.elevation  # > 0 where the filter lowers the surface
    w = np.full(diff.size, stretch.dx)
    w[[0, -1]] *= 0.5
    rise = float(max(0.0, -diff.min()))
    depth = diff + rise
    out.append(remedy(
        f"band-stop {1 / hi / ft:.1f}-{1 / lo / ft:.1f} ft (diagnostic)", "bandstop", f,
        float(w @ depth), float(depth.max()),
        {"band": [lo, hi], "wavelengths": [1 / hi, 1 / lo],
         "cut_volume": float(w @ np.maximum(diff, 0.0)),
         "fill_volume": float(w @ np.maximum(-diff, 0.0)),
         "grind_only_offset": rise, "edge_length": f.metadata["filter"]["edge_length"]},
        recommendable=False))
    return out


def _lift_off_line(lifted, total) -> str:
    """One line for every lift-off: ``lifted`` holds (profile or remedy, vehicle, mph)."""
    groups: dict = {}
    for label, vehicle, speed in lifted:
        groups.setdefault(label, {}).setdefault(vehicle, []).append(speed)
    parts = []
    for label, by_vehicle in groups.items():
        # both unit systems: the warnings are one text for the US and the SI report
        parts.append(f"{label}: " + ", ".join(
            f"{veh} at {', '.join(f'{s:.0f}' for s in speeds)} mph "
            f"({', '.join(f'{s * mph / kmh:.0f}' for s in speeds)} km/h)"
            for veh, speeds in by_vehicle.items()))
    return (f"wheel lift-off in {len(lifted)} of {total} crossings ({'; '.join(parts)}); the "
            "linear model keeps the wheel on the road, so results after lift-off are not "
            "physical")


def _rows(batch, track, vehicle_name, speeds, statics, static, points, remedy=None):
    """Crossing rows of one batch slice (one profile, all speeds).

    Several output points (a multi-span bridge: each midspan) give one DAF each; the row
    keeps the governing point, the one of the largest DAF by ``static``.
    """
    s_model, s_beam = (np.atleast_1d(x) for x in statics)
    chosen = s_model if static == "model" else s_beam
    # batch["daf"] = windowed max / chosen static, so the other convention is a rescale
    wmax = np.asarray(batch["daf"]).reshape(len(speeds), -1) * chosen
    disp = np.asarray(batch["max_displacement"]).reshape(len(speeds), -1)
    rows = []
    for i, v in enumerate(speeds):
        j = int(np.argmax(wmax[i] / chosen))
        daf = float(wmax[i, j] / chosen[j])
        row = {"track": track, "vehicle": vehicle_name, "speed": float(v),
               "speed_mph": float(v / mph), "output_point": float(points[j]),
               "daf_model": float(wmax[i, j] / s_model[j]),
               "daf_beam": float(wmax[i, j] / s_beam[j]), "daf": daf, "im": daf - 1.0,
               "im_exceeds_aashto": bool(daf - 1.0 > AASHTO_IM),
               "max_displacement": float(disp[i].max()),
               "max_contact_force": float(batch["max_contact_force"][i]),
               "min_contact_force": float(batch["min_contact_force"][i]),
               "max_vehicle_acceleration": float(batch["max_vehicle_acceleration"][i]),
               "lift_off": bool(batch["lift_off"][i])}
        if remedy is not None:
            row = {"remedy": remedy, **row}
        rows.append(row)
    return rows


@dataclass(frozen=True)
class _Run:
    """The checked inputs of one :func:`assess` call, shared by its tracks."""

    bridge: Bridge
    fleet: dict
    speeds: np.ndarray
    bridge_start: float
    vehicle_start: float | None
    static: StaticConvention
    window: object
    sense: DafSense
    segment_length: float
    continuous_iri_base: float
    straightedges: list
    stopband_margin: float
    remedies: bool
    bridge_grinding: bool
    target: float
    machine: GrindingMachine
    start: object
    dt: float | None


@contextmanager
def _progress(total: int, show: bool | None):
    """The assessment's progress bar (tqdm; ``show=None``: only on a terminal), closed
    however the assessment ends."""
    from tqdm.auto import tqdm

    bar = tqdm(total=total, desc="assess", disable=(not show) if show is not None else None,
               leave=False)
    try:
        yield bar
    finally:
        bar.close()


@contextmanager
def _lift_off_recorded():
    """Silence :class:`LiftOffWarning` inside (the assessment reports every lift-off in one
    line of its warnings instead) and pass every other warning on to the caller."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", LiftOffWarning)
        yield
    for wmsg in caught:
        if not issubclass(wmsg.category, LiftOffWarning):
            warnings.warn_explicit(wmsg.message, wmsg.category, wmsg.filename, wmsg.lineno)


def _assess_track(name: str, p: Profile, run: _Run, notes: list, bar, *,
                  name_lift_offs: bool) -> tuple[TrackAssessment, list, list, list]:
    """One wheel track: roughness, spectrum, remedies, then every vehicle's crossings of
    the track as measured and of each remedy.

    Returns the track's :class:`TrackAssessment`, its crossing rows as measured, its
    remedies' crossing rows and its lift-offs ``(where, vehicle, mph)`` (``where`` names
    the track too when ``name_lift_offs``). Data warnings go to ``notes``.
    """
    bridge, fleet, v, bridge_start = run.bridge, run.fleet, run.speeds, run.bridge_start
    points = np.asarray(bridge.output_points, dtype=float)
    all_off = np.concatenate([np.asarray(veh.axle_offsets, float) for veh in fleet.values()])
    bar.set_postfix_str(f"{name}: roughness")
    tol = 1e-9 * p.dx
    x0 = p.start if run.vehicle_start is None else check.real("vehicle_start",
                                                              run.vehicle_start)
    if not p.start - tol <= x0 < p.end - p.dx + tol:
        raise ValueError(f"vehicle_start must be a station of track {name!r}, from "
                         f"{p.start:g} to {p.end - p.dx:g} m, got {x0:g}")
    # the vehicle starts at the first sample at or after vehicle_start
    driven = p if x0 <= p.start + tol else p.slice(x0, p.end)
    x0 = driven.start
    q = Profile(driven.elevation, p.dx, 0.0, name=name, metadata=p.metadata)
    x_end, until = _crossing_end(q, bridge, all_off, bridge_start, notes)
    stretch = _stretch(q, x_end - float(np.min(all_off)))
    r = iri(p, segment_length=run.segment_length)
    sections = _sections(p, x0, bridge_start, bridge.length)
    ci = continuous_iri(p, run.continuous_iri_base)
    se = [check_straightedge(p, L, t) for L, t in run.straightedges]
    spectrum = profile_psd(p)
    try:
        fit, fit_err = fit_iso8608(p), None
    except ValueError as exc:
        fit, fit_err = None, str(exc)
    crit = _critical(spectrum, bridge, v, run.stopband_margin)
    bar.update()
    rems = []
    if run.remedies:
        bar.set_postfix_str(f"{name}: remedies")
        rems = _remedies(stretch, run.straightedges, crit, bridge=bridge, fleet=fleet,
                         speeds=v, bridge_start=bridge_start, until=until,
                         static=run.static, window=run.window, dt=run.dt,
                         machine=run.machine, target=run.target,
                         bridge_grinding=run.bridge_grinding, notes=notes,
                         start=run.start, sense=run.sense)
        bar.update()
    profiles = [stretch] + [rm.profile for rm in rems]
    labels = ["as measured"] + [rm.name for rm in rems]
    rows, rem_rows, lifted = [], [], []
    for vname, veh in fleet.items():
        bar.set_postfix_str(f"{name}: {vname}")
        members = [pr for pr in profiles for _ in v]
        with _lift_off_recorded():
            batch = batch_crossings(bridge, veh, members, np.tile(v, len(profiles)),
                                    bridge_start=bridge_start, until=until, dt=run.dt,
                                    static=run.static, window=run.window, sense=run.sense,
                                    start=run.start)
        # after the batch, whose size check refuses an impossible model (100,000
        # modes) at once: the static references would first take half a minute
        statics = tuple(np.array([static_reference(bridge, veh, kind, x) for x in points])
                        for kind in ("model", "beam"))
        for k, label in enumerate(labels):
            part = {key: np.asarray(val)[k * v.size:(k + 1) * v.size]
                    for key, val in batch.items() if key != "final_state"}
            got = _rows(part, name, vname, v, statics, run.static, points,
                        remedy=None if k == 0 else label)
            (rows if k == 0 else rem_rows).extend(got)
            where = f"{name}, {label}" if name_lift_offs else label
            lifted += [(where, vname, rw["speed_mph"]) for rw in got if rw["lift_off"]]
        bar.update()
    track = TrackAssessment(
        name=name, profile=p, stretch=stretch, iri=r, sections=sections,
        continuous_iri=ci, straightedge=se, iso_fit=fit, iso_fit_error=fit_err,
        spectrum=spectrum, critical=crit, remedies=rems, crossing_end=x_end,
        offset=bridge_start, vehicle_start=x0)
    return track, rows, rem_rows, lifted


def assess(profile: Profile | Sequence[Profile], bridge: Bridge,
           vehicles: Vehicle | Sequence[Vehicle] | dict[str, Vehicle], speeds: ArrayLike, *,
           bridge_start: float = 100 * ft, static: StaticConvention = "model",
           window: None | str | tuple[float, float] = None, sense: DafSense = "down",
           segment_length: float = 0.1 * mile, continuous_iri_base: float = 25 * ft,
           straightedges: Sequence[tuple[float, float]] = DEFAULT_STRAIGHTEDGES,
           stopband_margin: float = STOPBAND_MARGIN, remedies: bool = True,
           bridge_grinding: bool = True, target: float = 1.0 + AASHTO_IM,
           machine: GrindingMachine | None = None, vehicle_start: float | None = None,
           start: Literal["slope", "rest", "equilibrium"] | ArrayLike = "slope",
           dt: float | None = None, show_progress: bool | None = False) -> Assessment:
    """Assess a measured profile on and before a bridge (module docstring).

    Parameters
    ----------
    profile : Profile or list of Profile
        One wheel track, or several (e.g. the left and right tracks of an ERD
        file): each is assessed and the worst case is taken over all.
    bridge : Bridge
        E.g. :class:`~vbictl.SimplySupportedBeam`; ``bridge.frequencies[0]``
        defines the critical wavelengths.
    vehicles : Vehicle, list of Vehicle or dict
        The vehicles; a dict gives their names (e.g. :func:`builtin_vehicles`).
    speeds : array_like
        Vehicle speeds (m/s), > 0.
    bridge_start : float
        Approach length (m): distance from the vehicle start (each track's first
        station, or ``vehicle_start``) to the first support, >= 0. Default the
        notes' 100 ft.
    static : {"model", "beam"}
        DAF reference of the headline ``daf``/``im`` (both are reported).
    window : None, str or (s_start, s_end)
        Part of the crossing the DAF peak is taken over (default all of it; named
        windows: :data:`~vbictl.metrics.DAF_WINDOWS`).
    sense : {"down", "up", "abs"}
        Which peak the DAF is (see :meth:`~vbictl.CrossingResponse.daf`); default the
        downward one.
    segment_length : float
        IRI report segment (m), default 0.1 mile.
    continuous_iri_base : float
        Window of the continuous IRI (m), default 25 ft.
    straightedges : sequence of (length, tolerance)
        Straightedge specifications (m), rolling straightedge; default
        :data:`DEFAULT_STRAIGHTEDGES` (1/8 in / 10 ft and 1/4 in / 16 ft).
    stopband_margin : float
        The band-stop diagnostic removes spatial frequencies from
        ``f1 / v_max (1 - margin)`` to ``f1 / v_min (1 + margin)`` (notes: +-20 %).
    remedies : bool
        Compute the remedies (module docstring).
    bridge_grinding : bool
        With the remedies, also the bridge-aware grinds (:func:`~vbictl.grind_for_bridge`,
        alone and with every specification), the slowest part of an assessment.
    target : float
        The DAF the remedies aim under (> 1), default 1 + AASHTO's 33 %.
    machine : GrindingMachine, optional
        The grinder every remedy must be cut by; default
        :data:`~vbictl.profiles.grinding.DEFAULT_MACHINE`.
    vehicle_start : float, optional
        Station (m, in the tracks' own numbering) where the vehicle starts, for a
        bridge inside a longer profile; the vehicle starts at the first sample at
        or after it. Default each track's first station. Roughness, straightedge
        and spectrum are still those of the whole track.
    start : {"slope", "rest", "equilibrium"} or array_like
        How each vehicle starts there (see :func:`~vbictl.start_state`); default
        in equilibrium riding the first slope.
    dt : float, optional
        Largest time step (s) of the crossings (see :func:`~vbictl.batch_crossings`).
    show_progress : bool or None
        Progress bar (tqdm); ``None`` shows it only on a terminal.

    Returns
    -------
    Assessment

    Examples
    --------
    >>> import vbictl as vb
    >>> from vbictl.units import ft, inch, mph
    >>> road = vb.iso8608_profile(260 * ft, 1 * inch, road_class="A", seed=1)
    >>> a = vb.assess(road, vb.examples.notes_bridge_140ft(), vb.examples.notes_test_truck(),
    ...               [40 * mph, 60 * mph], remedies=False)
    >>> len(a.crossings), a.worst["vehicle"]
    (2, 'vehicle 1')
    >>> bool(a.worst["daf"] > 1.0), a.exceeds_aashto == (a.worst["im"] > 0.33)
    (True, True)
    """
    tracks = _as_tracks(profile)
    if not isinstance(bridge, Bridge):
        raise TypeError(f"bridge must be a vbictl Bridge, got {type(bridge).__name__}")
    fleet = named_vehicles(vehicles)
    v = np.atleast_1d(check.finite_array("speeds", speeds)).astype(float).ravel()
    if v.size == 0 or np.any(v <= 0):
        raise ValueError(f"speeds must be > 0 m/s (at least one), got {v.tolist()}")
    v = np.unique(v)
    bridge_start = check.nonnegative("bridge_start", bridge_start)
    check.choice("static", static, STATIC_CONVENTIONS)
    check_start(start)
    check.choice("sense", sense, DAF_SENSES)
    segment_length = check.positive("segment_length", segment_length)
    continuous_iri_base = check.positive("continuous_iri_base", continuous_iri_base)
    stopband_margin = check.in_range("stopband_margin", stopband_margin, 0.0, 1.0)
    straightedges = [(check.positive("straightedge length", L),
                      check.positive("straightedge tolerance", t)) for L, t in straightedges]
    target = check.positive("target", target)
    if target <= 1.0:
        raise ValueError(f"target must be a DAF > 1, got {target!r}")
    if machine is None:
        machine = DEFAULT_MACHINE
    elif not isinstance(machine, GrindingMachine):
        raise TypeError(f"machine must be a GrindingMachine, got {type(machine).__name__}")
    names = [p.name or f"track {i + 1}" for i, p in enumerate(tracks)]
    if len(set(names)) != len(names):
        names = [f"{n} ({i + 1})" for i, n in enumerate(names)]
    notes: list[str] = []
    settings = {"bridge_start": bridge_start, "vehicle_start": vehicle_start,
                "start": start if isinstance(start, str) else np.asarray(start).tolist(),
                "static": static, "window": window, "sense": sense,
                "segment_length": segment_length, "continuous_iri_base": continuous_iri_base,
                "straightedges": [spec_label(L, t) for L, t in straightedges],
                "straightedges_si": straightedges, "straightedge_kind": "rolling",
                "stopband_margin": stopband_margin, "remedies": bool(remedies), "dt": dt,
                "bridge_grinding": bool(remedies and bridge_grinding), "target": target,
                "grinding_method": "optimal (machine-cuttable, never rougher)",
                "machine": {"wheelbase": machine.wheelbase,
                            "depth_per_pass": machine.depth_per_pass,
                            "max_depth": machine.max_depth}}
    run = _Run(bridge=bridge, fleet=fleet, speeds=v, bridge_start=bridge_start,
               vehicle_start=vehicle_start, static=static, window=window, sense=sense,
               segment_length=segment_length, continuous_iri_base=continuous_iri_base,
               straightedges=straightedges, stopband_margin=stopband_margin,
               remedies=remedies, bridge_grinding=bridge_grinding, target=target,
               machine=machine, start=start, dt=dt)
    steps = len(tracks) * (len(fleet) + (1 if remedies else 0) + 1)
    results, rows, rem_rows, lifted = [], [], [], []
    with _progress(steps, show_progress) as bar:
        for name, p in zip(names, tracks):
            track, got, got_rem, got_lifted = _assess_track(
                name, p, run, notes, bar, name_lift_offs=len(tracks) > 1)
            results.append(track)
            rows += got
            rem_rows += got_rem
            lifted += got_lifted
    import pandas as pd

    if lifted:
        notes.append(_lift_off_line(lifted, len(rows) + len(rem_rows)))
        warnings.warn("wheel lift-off in some crossings; see Assessment.warnings",
                      LiftOffWarning, stacklevel=2)
    rem_columns = ["remedy"] + list(pd.DataFrame(rows).columns)
    return Assessment(bridge=bridge, vehicles=fleet, speeds=v, bridge_start=bridge_start,
                      static=static, window=window, tracks=results,
                      crossings=pd.DataFrame(rows),
                      remedy_crossings=pd.DataFrame(rem_rows, columns=rem_columns),
                      warnings=notes, settings=settings)
