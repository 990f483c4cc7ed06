"""Parameter studies: labelled sweeps and Monte Carlo over crossings, to ``xarray``.

A study is a :class:`Scenario` (how to build a bridge, a vehicle, a profile and
a speed from named parameters) and a grid of parameter values. :func:`sweep`
runs every cell of the grid -- in chunks, each chunk one vectorised
:func:`~vbictl.batch_crossings` call -- and returns an ``xarray.Dataset`` with
one dimension per swept parameter and one variable per metric. It can run on a
dask cluster (``client=``) and resume after an interruption (``checkpoint=``).
:func:`monte_carlo` draws random phases and profile positions for the notes'
phase-angle and profile-position studies and :func:`summarize` reports the
spread, not only the mean. :func:`daf_vs_speed` maps one bridge's DAF over a range of
speeds with the profile's :func:`dominant_wavelengths` and their resonance speeds
(:class:`DafSpeedMap`).

Parameters a :class:`Scenario` understands (SI units):

===================== ====================================================
``span``              bridge span (m)
``bridge_frequency``  first bending frequency (Hz)
``bridge_mass``       total bridge mass (kg)
``bridge_damping``    modal damping ratio
``n_modes``           modes kept
``vehicle_mass``      sprung mass (kg)
``vehicle_frequency`` (Hz)
``vehicle_damping``   damping ratio
``speed``             (m/s)
``approach``          approach length before the bridge (m)
``iri``               profile IRI (``iri_unit``, in/mi by default)
``waviness``          ISO 8608 waviness ``w``
``realisation``       index of the random-phase draw
``offset``            shift of the profile under the vehicle (m), of a
                      generated or a fixed profile alike
``start``             how the vehicle starts: ``"slope"``, ``"rest"`` or
                      ``"equilibrium"`` (see :func:`~vbictl.start_state`)
===================== ====================================================

A scenario with a fixed ``profile`` (a measured road) crosses it as given:
the parameters that make generated roads (:data:`GENERATED_ROAD_PARAMETERS`)
cannot apply to it and are refused, not ignored; ``offset`` moves it.
"""

from __future__ import annotations

import contextlib
import functools
import gc
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from types import SimpleNamespace
from typing import TYPE_CHECKING, Literal

import numpy as np
import pandas as pd
import xarray as xr

from . import _validation as check
from ._backend import resolve_backend
from .bridges import STATIC_CONVENTIONS, SimplySupportedBeam
from .metrics import AASHTO_IM, DAF_SENSES
from .profiles import Profile
from .profiles.profile import _stacked
from .profiles.spectral import _psd_of_rows, _welch_at_bins
from .profiles.spectral import _segments as _welch_segments
from .simulate import START_CONVENTIONS, batch_crossings
from .units import ft, inch, slinch
from .vehicles import SprungMass

if TYPE_CHECKING:
    import os
    from collections.abc import Sequence

    from numpy.typing import ArrayLike

    from .bridges import Bridge, StaticConvention
    from .metrics import DafSense
    from .vehicles import Vehicle

__all__ = ["AASHTO_IM", "DEFAULT_CHUNK", "GENERATED_ROAD_PARAMETERS", "METRICS",
           "ROAD_PARAMETERS", "SHARED_ROAD_CHUNK", "DafSpeedMap", "Scenario", "daf_vs_speed",
           "dominant_wavelengths", "monte_carlo", "summarize", "sweep"]

#: The cell parameters a cell's road depends on (:meth:`Scenario._key` and the offset's
#: shift); a cell that sets none of them crosses the scenario's own road.
ROAD_PARAMETERS = frozenset({"iri", "iri_unit", "waviness", "realisation", "seed",
                             "profile_dx", "approach", "span", "max_offset", "offset"})

#: The cell parameters that make a generated road (all of :data:`ROAD_PARAMETERS` but the
#: crossing's geometry and the offset): a fixed profile is crossed as given, so a scenario
#: with one refuses them rather than ignore them.
GENERATED_ROAD_PARAMETERS = ROAD_PARAMETERS - {"approach", "span", "offset"}

#: The scenario parameters whose values are words, not numbers (checked by their own rules).
TEXT_PARAMETERS = frozenset({"iri_unit", "start"})

#: Generated profiles a :class:`Scenario` keeps for reuse (the most recently used).
PROFILE_CACHE = 64

#: Cells per vectorised batch by default: per crossing, batches of 512 ran 1.3x faster
#: than batches of 4096 (whose working set outgrows the CPU's caches) and 1.08x
#: faster than batches of 256 (fixed costs per batch), on a 16,384-cell sweep. A Monte
#: Carlo's roads, one per member, still run fastest in batches of 512 (1,663 against
#: 1,166 crossings/s in batches of 2,048).
DEFAULT_CHUNK = 512

#: Cells per batch by default, in process, when every cell crosses the scenario's own road
#: (sets none of :data:`ROAD_PARAMETERS`): the road's tables are one for the batch, so a
#: larger batch only spreads the fixed costs (grid, tables, references, PSDs) over more
#: cells -- an 8,192-cell sweep ran 11,101 crossings/s in batches of 2,048, 10,534 in
#: 4,096, 10,195 in 1,024 and 9,039 in 512. On dask too (a 32,768-cell sweep on 2
#: workers, 2026-12-25: 1.38 s in batches of 2,048, 1.79 s in 512), within at least about
#: four tasks a worker.
SHARED_ROAD_CHUNK = 2048

#: The metrics of a sweep: name -> (units, description).
METRICS = {
    "max_displacement": ("m", "largest deflection magnitude at the output point"),
    "daf": ("1", "dynamic amplification factor: peak deflection (in the study's sense, "
                 "default downward) / static"),
    "im": ("1", "dynamic load allowance IM = DAF - 1"),
    "max_contact_force": ("N", "largest tyre contact force"),
    "min_contact_force": ("N", "smallest tyre contact force (< 0: lift-off)"),
    "max_vehicle_acceleration": ("m/s^2", "largest vehicle body acceleration magnitude"),
    "lift_off": ("1", "whether the wheel would leave the road"),
    "profile_iri": ("m/km", "IRI of the profile the vehicle crossed, approach and bridge"),
    "critical_power": ("m^3", "elevation PSD of that profile at the bridge-critical spatial "
                              "frequency n = f_b / v at the crossing's speed (the notes' "
                              "parameter 1 as their parametric study takes it; NaN where "
                              "the road is too short to resolve n)"),
}


@dataclass(frozen=True)
class Scenario:
    """How to build one crossing from named parameters (the defaults are the notes' set).

    Every field is a parameter a sweep can vary; the ones not swept keep these
    values. The bridge is a :class:`~vbictl.SimplySupportedBeam` from its
    frequency and mass, the vehicle a :class:`~vbictl.SprungMass` from its
    frequency and damping ratio. The profile is ``profile`` if given, else an
    ISO 8608 profile of the given ``waviness`` and ``realisation`` (seeded by
    ``(seed, realisation, waviness)``, so it does not depend on how the study is
    chunked) scaled to ``iri``; a smooth road if ``iri`` is None. ``offset``
    shifts the profile under the vehicle, a generated or a fixed one alike: the
    vehicle starts at the profile's station ``offset``.

    Parameters
    ----------
    span : float
        Bridge span (m); default 140 ft.
    bridge_frequency : float
        First bending frequency (Hz); default 3.
    bridge_mass : float
        Total bridge mass (kg); default 2000 slinch.
    bridge_damping : float
        Modal damping ratio; default 0.
    n_modes : int
        Modes kept; default 1.
    vehicle_mass : float
        Sprung mass (kg); default 200 slinch.
    vehicle_frequency : float
        (Hz); default 3.2.
    vehicle_damping : float
        Damping ratio; default 0.2.
    speed : float
        (m/s); default 720 in/s.
    approach : float
        Approach length before the span (m); default 100 ft.
    iri : float or None
        Profile IRI in ``iri_unit``; None for a smooth road, and with ``profile``
        (a fixed profile is not scaled).
    iri_unit : {"in/mi", "m/km"}
        Unit of ``iri``.
    waviness : float
        ISO 8608 waviness of generated profiles; default 2.
    realisation : int
        Index of the random-phase draw.
    offset : float
        Shift of the profile under the vehicle (m), >= 0: the crossed road's station
        ``s`` is the profile's ``s + offset`` (``profile.shift(-offset)``; for a
        whole number of samples up to ``max_offset``, the profile's samples from
        ``offset`` on, on its own stations, so that every offset is one sample grid).
        A shifted fixed profile must still cover the crossing, its station 0 to the
        span's end.
    max_offset : float
        Generated profiles are long enough for shifts up to this (sweeps set it
        from their offsets); the length enters the random draw, so keep it equal
        to compare studies.
    profile : Profile, optional
        A fixed road instead of generated ones, crossed as given: the parameters
        of generated roads (:data:`GENERATED_ROAD_PARAMETERS`) cannot be set in
        a cell or swept with it.
    profile_dx : float
        Spacing of generated profiles (m); default 1 in.
    seed : int
        Seed of generated profiles.
    start : {"slope", "rest", "equilibrium"}
        How the vehicle starts at station 0 (see :func:`~vbictl.start_state`);
        default ``"slope"``, as :func:`~vbictl.crossing_response`.

    Examples
    --------
    >>> s = Scenario(iri=100.0)
    >>> bridge, vehicle, profile, speed, start = s.build(bridge_frequency=4.0)
    >>> round(float(bridge.frequencies[0]), 6), round(start / 0.3048, 3)
    (4.0, 100.0)
    """

    span: float = 140 * ft
    bridge_frequency: float = 3.0
    bridge_mass: float = 2000 * slinch
    bridge_damping: float = 0.0
    n_modes: int = 1
    vehicle_mass: float = 200 * slinch
    vehicle_frequency: float = 3.2
    vehicle_damping: float = 0.2
    speed: float = 720 * inch
    approach: float = 100 * ft
    iri: float | None = None
    iri_unit: str = "in/mi"
    waviness: float = 2.0
    realisation: int = 0
    offset: float = 0.0
    max_offset: float = 0.0
    profile: Profile | None = None
    profile_dx: float = 1 * inch
    seed: int = 0
    start: str = "slope"
    _cache: dict = field(default_factory=dict, init=False, compare=False, repr=False)
    #: Per key of :attr:`_cache`, the ``(span, iri)`` its profile's generation found for the
    #: stretch crossed (``_generate``'s ``crossed``), so that a cached road reports the value
    #: it did when made: the IRI of the scaled road recomputed differed by rounding (2e-15),
    #: so a cell's ``profile_iri`` had depended on whether its chunk made the road or found
    #: it, hence on the chunking and on which dask worker ran what.
    _crossed_cache: dict = field(default_factory=dict, init=False, compare=False, repr=False)

    @classmethod
    def parameters(cls) -> list[str]:
        """Names that :meth:`build` and :func:`sweep` accept."""
        return [f.name for f in fields(cls) if not f.name.startswith("_")
                and f.name not in ("profile",)]

    def build(self, **params):
        """``(bridge, vehicle, profile, speed, bridge_start)`` for these parameter values."""
        return self._build_many([params])[0]

    def _build_many(self, cells, crossed: dict | None = None) -> list:
        """:meth:`build` of each parameter dict, the generated profiles made together.

        ``crossed``, a dict, receives ``id(profile): (profile, (lo, hi), iri)`` for the
        profiles generated here: the IRI (m/km) of the stretch crossed, stations ``lo``
        (0) to ``hi`` (the span's end), from the scaling's own run of the IRI filter."""
        names = set().union(*cells)
        unknown = names - set(self.parameters())
        if unknown:
            raise ValueError(f"unknown scenario parameter(s) {sorted(unknown)}; "
                             f"known: {', '.join(self.parameters())}")
        self._check_fixed(names)
        # each cell's values as attributes (what a replaced scenario would hold: the class
        # checks nothing on construction), without building a frozen dataclass per cell
        # (a tenth of a sweep's time outside the engine)
        base = {f.name: getattr(self, f.name) for f in fields(self) if f.init}
        ps = [SimpleNamespace(**{**base, **params}) if params else self for params in cells]
        # the scenario's own values once, a cell's where it sets them
        for values in [base, *(params for params in cells if params)]:
            # counts and indices: 1.7 modes is an error, and so is a seed numpy refuses
            for key, least in (("n_modes", 1), ("realisation", 0), ("seed", 0)):
                if key in values:
                    value = values[key]
                    if (value if type(value) is int else _whole(key, value)) < least:
                        raise ValueError(f"{key} must be a whole number >= {least}, got "
                                         f"{value!r}")
            # named here: the generator's own checks name its arguments (target, dx)
            if values.get("iri") is not None:
                check.positive("iri", values["iri"])
            if "profile_dx" in values:
                check.positive("profile_dx", values["profile_dx"])
            if "start" in values:
                check.choice("start", values["start"], START_CONVENTIONS)
        members = []
        bridges: dict = {}  # this call's models by their raw values: a sweep repeats each
        vehicles: dict = {}
        for p in ps:
            b = (p.span, p.bridge_frequency, p.bridge_mass, p.bridge_damping, p.n_modes)
            if b not in bridges:
                bridges[b] = _bridge(float(b[0]), float(b[1]), float(b[2]), float(b[3]),
                                     int(b[4]))
            v = (p.vehicle_mass, p.vehicle_frequency, p.vehicle_damping)
            if v not in vehicles:
                vehicles[v] = _vehicle(float(v[0]), float(v[1]), float(v[2]))
            members.append([bridges[b], vehicles[v], None, float(p.speed), float(p.approach)])
        # a cell that sets none of what the road depends on has the scenario's own road
        own = self._key(self)
        keys = [own if params.keys().isdisjoint(ROAD_PARAMETERS) else self._key(p)
                for p, params in zip(ps, cells)]
        for member, profile in zip(members, self._profiles(ps, keys, crossed)):
            member[2] = profile
        return [tuple(m) for m in members]

    def _check_fixed(self, names) -> None:
        """Refuse what cannot apply to the scenario's fixed profile, if it has one: an
        ``iri`` of its own, and the parameters of generated roads among ``names`` (a
        cell's or a grid's), which would change nothing."""
        if self.profile is None:
            return
        if self.iri is not None:
            raise ValueError(f"the scenario has a fixed profile and iri={self.iri!r}: a fixed "
                             "profile is crossed as given, not scaled to an IRI; give iri=None, "
                             "or no profile to generate roads")
        given = sorted(GENERATED_ROAD_PARAMETERS.intersection(names))
        if given:
            raise ValueError(f"{', '.join(given)} cannot apply to the scenario's fixed profile "
                             "(it is crossed as given; these parameters make generated roads): "
                             "vary offset to move it under the vehicle, or give the scenario "
                             "an iri and no profile to generate roads")

    def _profiles(self, ps, keys, crossed=None) -> list:
        """The profiles of some parameter sets (replaced scenarios) with their :meth:`_key`,
        those not cached generated together (:meth:`_generate`)."""
        # each distinct key once (cells of a sweep share a realisation: the first found it
        # in the cache and took it out, and every other cell generated it again)
        last_use = {key: i for i, key in enumerate(keys) if key is not None}
        bases = {key: self._cache.pop(key, None) for key in last_use}
        found = {key: self._crossed_cache.pop(key, None) for key in last_use}
        crossed = {} if crossed is None else crossed  # what the cache keeps, asked or not
        for key, known in found.items():  # a cached road's crossed IRI, as when it was made
            if bases[key] is not None and known is not None:
                crossed[id(bases[key])] = (bases[key], *known)
        missing = {key: ps[i] for key, i in last_use.items() if bases[key] is None}
        bases.update(self._generate(list(missing.values()), list(missing), crossed))
        # most recently used last; a Monte Carlo draws a new realisation per sample, so the
        # cache is bounded (it held every profile: 24 KB a sample, 3 GB at 10^5), and holds
        # its profiles' own samples, not the blocks of the chunks they were made in
        for key in sorted(last_use, key=last_use.get)[-PROFILE_CACHE:]:
            self._cache[key] = bases[key]._detached()
            known = crossed.get(id(bases[key]))
            if known is not None:
                self._crossed_cache[key] = known[1:]
        while len(self._cache) > PROFILE_CACHE:
            oldest = next(iter(self._cache))
            del self._cache[oldest]
            self._crossed_cache.pop(oldest, None)
        roads = []
        for p, key in zip(ps, keys):
            road = p.profile if key is None else bases[key]  # None: a smooth road
            if road is not None and p.offset:
                # a fixed profile moves as a generated one does; only a generated one is
                # made long enough for the shift (max_offset), a fixed one must be
                offset = check.nonnegative("offset", p.offset)
                if key is None:
                    _check_offset("offset", offset, road, p.approach, p.span)
                road = _offset_road(road, offset, p.max_offset)
            roads.append(road)
        return roads

    def _key(self, p):
        """Everything a generated profile depends on (its length changes its spectrum lines,
        so the length is part of it); None when the profile is not generated. It reads
        only :data:`ROAD_PARAMETERS`."""
        if p.profile is not None or p.iri is None:
            return None
        return (float(p.iri), p.iri_unit, float(p.waviness), int(p.realisation),
                int(p.seed), float(p.profile_dx), self._length(p))

    @staticmethod
    def _length(p) -> float:
        return float(p.approach + p.span + max(p.max_offset, p.offset) + 2.0)

    def _generate(self, ps, keys, crossed=None) -> dict:
        """``{key: profile}`` for parameter sets whose profiles are not cached: the
        realisations of one grid and spectrum in one batched synthesis, each from its own
        seed sequence ``(seed, realisation, waviness)`` -- the profile
        :func:`~vbictl.iso8608_profile` gives for it alone."""
        from .profiles.iso8608 import _iso8608_profiles, _scaled_to_iri_many
        from .profiles.roughness import _unit_factor

        groups: dict = {}
        for p, key in zip(ps, keys):
            groups.setdefault((self._length(p), float(p.profile_dx), float(p.waviness)),
                              []).append((p, key))
        out = {}
        for (length, dx, waviness), members in groups.items():
            rows = [(int(p.seed), int(p.realisation), round(1000 * waviness))
                    for p, _ in members]
            # one uint32 array of the seeds' words where each value is one word (the
            # synthesis then draws the generators' numbers without making them: ~13 us a
            # sample), else the generators (_seed_words)
            seeds = (np.array(rows, dtype=np.uint32)
                     if all(_is_word(v) for row in rows for v in row)
                     else [np.random.default_rng(_seed_words(*row)) for row in rows])
            names = [f"ISO 8608 w={p.waviness:g} #{p.realisation}" for p, _ in members]
            # the generators are this call's own: only the phases that carry power are drawn
            raws = _iso8608_profiles(length, dx, seeds, names, gd0=1e-4, waviness=waviness,
                                     draw_all=False)
            units: dict = {}
            for (p, key), raw in zip(members, raws):
                units.setdefault(p.iri_unit, []).append((p, key, raw))
            for unit, items in units.items():
                # the stretch crossed, as _run_chunk reads it, counted in the scaling's
                # run (both start at station 0, where a generated profile starts); on one
                # sample grid it depends on the approach and span alone
                stretch: dict = {}
                for p, _, raw in items:
                    which = (float(p.approach), float(p.span))
                    if which not in stretch:
                        stretch[which] = _crossed_stretch(raw, *which)
                spans = [stretch[float(p.approach), float(p.span)] for p, _, _ in items]
                ends = [hi for _, hi in spans]
                to = sorted(set(ends))
                # the raw realisations are this call's own: scaled over their samples
                scaled, partial = _scaled_to_iri_many([raw for _, _, raw in items],
                                                      [p.iri for p, _, _ in items], unit, to=to,
                                                      overwrite=True)
                out.update(zip([key for _, key, _ in items], scaled))
                if crossed is not None:
                    m_km = _unit_factor("m/km") / _unit_factor(unit)
                    for q, row, span, (p, _, _) in zip(scaled, partial, spans, items,
                                                       strict=True):
                        if not p.offset:  # a shifted road is another object, crossed elsewhere
                            crossed[id(q)] = (q, span, float(row[to.index(span[1])] * m_km))
        return out


def _seed_words(*values: int):
    """The entropy of ``default_rng(list(values))`` as numpy's uint32 words, where each
    value is one word (the same generator; the list's conversion was a third of making
    it, 4 of 15 us a Monte Carlo sample), else the list itself."""
    if all(_is_word(v) for v in values):
        return np.array(values, dtype=np.uint32)
    return list(values)


def _is_word(value: int) -> bool:
    """Whether numpy takes ``value`` as one uint32 word of a seed's entropy, itself."""
    return 0 <= value < 2**32


def _offset_road(road: Profile, offset: float, max_offset: float) -> Profile:
    """The road the vehicle crosses at ``offset``: ``road.shift(-offset)``, its station
    ``s`` the road's ``s + offset``.

    Where ``offset`` is a whole number of samples, at most ``max_offset`` (a Monte Carlo
    over offsets draws them so), the road's own samples from ``offset`` on, on the road's
    own stations, the whole samples of ``max_offset`` short of its end: every
    offset of one road then is one sample grid, and a chunk's crossings read their
    samples together -- one set of breakpoints, tables and filter runs, not one a
    sample (a shifted grid each was 1.1 ms a sample, 14 times the engine). The samples
    that move before the road's first station are not read: the crossing needs none
    behind the road's start (the unshifted road has none there), nor beyond ``max_offset``
    of its end (the shift by ``max_offset`` covers the crossing). Else the shifted road,
    its samples shared, not copied."""
    m, last = offset / road.dx, math.floor(max_offset / road.dx + 1e-9)
    if abs(m - round(m)) < 1e-9 and round(m) <= last < len(road) - 1:
        a, n = round(m), len(road) - last
        return Profile._trusted(road.elevation[a:a + n], road.dx, road.start, road.name,
                                dict(road.metadata))
    return Profile._trusted(road.elevation, road.dx, road.start + -offset, road.name,
                            dict(road.metadata))


def _check_offset(name, offset, profile, approach, span) -> None:
    """Refuse an offset that moves a fixed profile off the crossing: shifted back by it,
    the profile must still cover the vehicle's start (station 0) to the span's end, as the
    engine checks it (to 1e-9 m), so that the error names the offset, not the shift."""
    lo, hi = profile.start, profile.end - (approach + span)
    if not lo - 1e-9 <= offset <= hi + 1e-9:
        allowed = (f"on it {name} must be in [{max(lo, 0.0):g}, {hi:g}] m"
                   if hi >= max(lo, 0.0) else "no offset makes it cover the crossing")
        raise ValueError(f"{name}={offset:g} m moves the fixed profile (stations "
                         f"{profile.start:g} to {profile.end:g} m) off the crossing (stations "
                         f"0 to {approach + span:g} m): {allowed}")


def _whole(name, value) -> int:
    """An integer-valued parameter (a count or an index), refused rather than truncated."""
    v = check.real(name, value)
    if v != int(v):
        raise ValueError(f"{name} must be a whole number, got {value!r}")
    return int(v)


# Models are immutable, so the cells of a sweep that share a bridge or a vehicle share one
# object: building them was a third of a sweep's time, and a grid repeats each many times.
@functools.lru_cache(maxsize=4096)
def _bridge(span, frequency, mass, damping, n_modes):
    return SimplySupportedBeam.from_frequency(span, frequency, mass=mass, damping_ratio=damping,
                                              n_modes=n_modes)


@functools.lru_cache(maxsize=4096)
def _vehicle(mass, frequency, damping):
    return SprungMass.from_frequency(mass, frequency, damping)


# --------------------------------------------------------------------------- sweeps
def _fingerprint(value):
    """A JSON-able identity of a scenario field: a profile by its samples, not its repr
    (two measured profiles of one name and length once shared a checkpoint)."""
    if isinstance(value, Profile):
        z = np.ascontiguousarray(value.elevation, dtype=float)
        return {"profile": hashlib.sha256(z.tobytes()).hexdigest(), "dx": repr(value.dx),
                "start": repr(value.start), "n": int(z.size)}
    if isinstance(value, float):
        return repr(value)  # every digit: 0.1 + 0.2 is not 0.3
    return value


def _definition_hash(scenario, cells, options) -> str:
    """What a checkpoint's results depend on: every scenario field by content, the cells,
    the options, the engine backend and the vbictl version."""
    from . import __version__

    identity = {f.name: _fingerprint(getattr(scenario, f.name)) for f in fields(scenario)
                if not f.name.startswith("_")}
    text = json.dumps({"scenario": identity, "cells": cells, "options": options,
                       "metrics": list(METRICS),
                       "backend": resolve_backend("auto"), "vbictl": __version__},
                      sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


@contextlib.contextmanager
def _collector_paused():
    """Python's cyclic garbage collector paused for a chunk (restored as it was after).

    A chunk's thousands of small objects (profiles, tables, cells) live until it ends and
    die by reference counting; while they live, the collector's passes promoted them to its
    oldest generation, whose count set off full collections -- each a pass over every
    object of the process (~180 ms at 2.4e5 objects), 9 % of a 20,000-sample Monte Carlo.
    Paused, they are never promoted; garbage in cycles, if a chunk makes any, waits for the
    next collection after it (so memory stays bounded by a chunk). The collector is the
    process's: chunks on threads of one dask worker leave it on once the chunk that paused
    it ends."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _run_chunk(scenario, cells, options) -> dict:
    """Metrics of some cells (parameter dicts): one vectorised batch per shared geometry."""
    with _collector_paused():
        return _chunk_metrics(scenario, cells, options)


def _chunk_metrics(scenario, cells, options) -> dict:
    """:func:`_run_chunk`'s metrics, computed."""
    import warnings

    from .profiles.roughness import _iri_values
    from .simulate import LiftOffWarning

    crossed_iri: dict = {}  # the generated roads' crossed IRIs, from their scaling's run
    members = scenario._build_many(cells, crossed_iri)
    starts = [params.get("start", scenario.start) for params in cells]
    n = len(members)
    out = {k: np.empty(n) for k in METRICS if k != "lift_off"}
    out["lift_off"] = np.zeros(n, dtype=bool)
    # the cells' shared geometry, worked out once per distinct bridge, approach and start
    geometry: dict = {}
    groups: dict = {}
    for i, (bridge, _, _, _, approach) in enumerate(members):
        which = (id(bridge), approach, starts[i])
        key = geometry.get(which)
        if key is None:
            key = geometry[which] = (type(bridge), round(bridge.length, 9), bridge.n_modes,
                                     round(approach, 9), starts[i])
        groups.setdefault(key, []).append(i)
    for idx in groups.values():
        with warnings.catch_warnings():
            # lift-off is a metric of the study, reported per cell, not a warning per chunk
            warnings.simplefilter("ignore", LiftOffWarning)
            # the backend named, not "auto": every chunk then runs the kernel of its layout
            # (compiled before the first if need be), so a study's results do not depend
            # on what the cache held when each chunk ran (kernels agree to rounding only)
            res = batch_crossings([members[i][0] for i in idx], [members[i][1] for i in idx],
                                  [members[i][2] for i in idx],
                                  np.array([members[i][3] for i in idx]),
                                  bridge_start=members[idx[0]][4], dt=options["dt"],
                                  static=options["static"], window=options["window"],
                                  sense=options["sense"], start=starts[idx[0]],
                                  backend=resolve_backend("auto"))
        for k in ("max_displacement", "daf", "max_contact_force", "min_contact_force",
                  "max_vehicle_acceleration", "lift_off"):
            out[k][idx] = res[k]
    out["im"] = out["daf"] - 1.0
    out["profile_iri"][:] = 0.0  # a smooth road
    out["critical_power"][:] = 0.0
    # the road the vehicle crosses: from its start (station 0) to the span's end (from the
    # first sample at or after station 0, where the IRI run starts); the profiles of one
    # sample grid and range are filtered in one call
    ranges: dict = {}
    crossed: dict = {}  # per distinct sample grid, span and start (not per road)
    for i, (bridge, _, profile, _, start) in enumerate(members):
        if profile is not None:
            which = (profile.start, profile.dx, len(profile), bridge.length, start)
            key = crossed.get(which)
            if key is None:
                key = crossed[which] = (*which[:3],
                                        *_crossed_stretch(profile, start, bridge.length))
            ranges.setdefault(key, {}).setdefault(id(profile), (profile, []))[1].append(i)
    for lo, hi, distinct in _stretch_batches(ranges):
        roads = [p for p, _, _, _ in distinct]
        known = [crossed_iri.get(id(q), (None, None, np.nan)) for _, _, q, _ in distinct]
        values = np.array([v if q is orig and span == own else np.nan
                           for (_, _, orig, own), (q, span, v) in zip(distinct, known)])
        todo = np.flatnonzero(np.isnan(values))
        if todo.size:
            values[todo] = _iri_values([roads[i] for i in todo], start=lo, over=(lo, hi))
        rows = [i for _, idx, _, _ in distinct for i in idx]  # each cell's road: its row
        which = np.repeat(np.arange(len(distinct)), [len(idx) for _, idx, _, _ in distinct])
        for (_, idx, _, _), value in zip(distinct, values):
            out["profile_iri"][idx] = value
        f1 = {id(b): b for b, *_ in members}  # per bridge, not per cell
        f1 = {key: b.frequencies[0] for key, b in f1.items()}
        out["critical_power"][rows] = _critical_power(
            roads, lo, hi, which,
            np.array([f1[id(members[i][0])] / members[i][3] for i in rows]))
    return out


def _stretch_batches(ranges):
    """``(lo, hi, [(profile, cells, road, (lo, hi) of the road)])`` per batch of crossed
    stretches filtered together, from ``ranges`` (``{(start, dx, samples, lo, hi):
    {id(road): (road, cells)}}``: the roads of one sample grid and stretch).

    A grid's roads are one batch, as they are. Stretches of one spacing and length on
    several grids -- roads shifted by whole samples (a Monte Carlo over offsets: each
    sample its own start, so its own grid) -- are one batch too, each road as a view of
    its samples from the stretch's first on, started at 0: the same samples, so the same
    IRI and PSD, in one call, not one a road (1.1 ms a sample, 14 times the engine). The
    views run on to the shortest road's end, far past the stretch (a generated road
    covers ``max_offset`` more), as the filters' look-ahead needs no more."""
    families: dict = {}
    for (_, dx, _, lo, hi), distinct in ranges.items():
        first = next(iter(distinct.values()))[0]
        i0, i1 = first._index_range(lo, hi)
        families.setdefault((dx, i1 - i0), []).append(((lo, hi), distinct, i0))
    for (dx, steps), family in families.items():
        if len(family) == 1:
            (lo, hi), distinct, _ = family[0]
            yield lo, hi, [(p, idx, p, (lo, hi)) for p, idx in distinct.values()]
            continue
        tail = min(len(p) - i0 for _, distinct, i0 in family for p, _ in distinct.values())
        views = [(Profile._trusted(p.elevation[i0:i0 + tail], dx, 0.0, p.name, {}), idx, p,
                  span) for span, distinct, i0 in family for p, idx in distinct.values()]
        yield 0.0, steps * dx, views


#: Most frequency bins :func:`_critical_power` computes one by one (a matrix product per
#: bin pair, ~4 N flops a segment each) before the whole Welch spectrum (an FFT of a
#: segment, ~2.5 N log2 N) is cheaper.
CRITICAL_BINS = 8


def _critical_power(profiles, lo, hi, rows, n):
    """``_power_at(_crossed_psds(profiles, lo, hi), rows, n)``: the crossed roads' Welch
    PSD at ``n[i]`` (cycles/m) of road ``rows[i]``, from the two bins about each ``n``
    alone where the queries need few (a Monte Carlo: one bridge and speed, two bins), the
    same to rounding (:func:`vbictl.profiles.spectral._welch_at_bins`)."""
    roads = _crossed_roads(profiles, lo, hi)
    if roads is None:
        return np.full(n.shape, np.nan)
    dx = profiles[0].dx
    nperseg, noverlap = _welch_segments(roads.shape[1], dx)
    nk = np.fft.rfftfreq(nperseg, dx)[1:]  # the positive bins, 1 on
    inside, ln, q, j = _bracket(nk, n)
    bins = np.unique(np.concatenate([j, j + 1])) + 1
    if bins.size <= CRITICAL_BINS:
        pk = _welch_at_bins(roads, dx, bins, nperseg, noverlap)
        at = np.searchsorted(bins, j + 1)  # bin j + 1 (positive bin j) in pk's columns
        r = np.asarray(rows)[inside]
        below, above = pk[r, at], pk[r, at + 1]
        if np.all(below > 0) and np.all(above > 0):  # else zeros: _power_at's own rule
            power = np.full(n.shape, np.nan)
            power[inside] = _loglog(ln, j, q, below, above)
            return power
    return _power_at(_psd_of_rows(roads, dx)[:2], rows, n)


def _bracket(nk, n):
    """``(inside, ln, q, j)``: which queries ``n`` lie within the frequencies ``nk``, the
    logarithms of ``nk`` and of those queries, and the interval ``[nk[j], nk[j + 1]]`` of
    each, as :meth:`~vbictl.ProfileSpectrum.at` looks them up."""
    inside = (nk[0] <= n) & (n <= nk[-1]) if nk.size >= 2 else np.zeros(n.shape, bool)
    ln, q = np.log(nk), np.log(n[inside])
    return inside, ln, q, np.clip(np.searchsorted(ln, q, side="right") - 1, 0, nk.size - 2)


def _loglog(ln, j, q, below, above):
    """The value at ``log n = q`` on the line in log-log from ``(ln[j], below)`` to
    ``(ln[j + 1], above)``, as :meth:`~vbictl.ProfileSpectrum.at` interpolates."""
    a, b = np.log(below), np.log(above)
    return np.exp(a + (b - a) / (ln[j + 1] - ln[j]) * (q - ln[j]))


def _crossed_stretch(profile, bridge_start, length) -> tuple[float, float]:
    """``(lo, hi)``: the stations of the road a crossing reports on (its IRI, its PSD): from
    the vehicle's start, station 0 (the first sample at or after it, where an IRI run
    starts), to the span's end."""
    lo = profile.start + max(0, math.ceil(-profile.start / profile.dx - 1e-9)) * profile.dx
    return lo, min(profile.end, bridge_start + length)


def _crossed_roads(profiles, lo, hi):
    """The samples from ``lo`` to ``hi`` of profiles of one sample grid, a row each, or
    None if they are too short for a PSD (32 samples). The profiles share their stations
    (the caller groups them so): one slice's indices serve all (a Profile each cost 15 us
    a sample)."""
    i0, i1 = profiles[0]._index_range(lo, hi)
    if i1 + 1 - i0 < 32:
        return None
    roads = _stacked(profiles, i0, i1 + 1).view()
    roads.flags.writeable = False  # a view of the roads' block, where they are its rows
    return roads


def _crossed_psds(profiles, lo, hi):
    """``(n, psd)``: the Welch PSDs (default segments: a quarter of the road) of the roads
    from ``lo`` to ``hi`` of profiles of one sample grid, one row each, in one call; None
    if the roads are too short for one."""
    roads = _crossed_roads(profiles, lo, hi)
    return None if roads is None else _psd_of_rows(roads, profiles[0].dx)[:2]


def _power_at(psds, rows, n: np.ndarray) -> np.ndarray:
    """The PSD of row ``rows[i]`` of ``psds`` (:func:`_crossed_psds`) at ``n[i]`` (cycles/m),
    NaN outside that row's resolved band: as :meth:`~vbictl.ProfileSpectrum.at` (linear
    in log-log between values), the logarithms taken of the two values each query reads
    (per spectrum, its checks and logarithms were most of a Monte Carlo sample's time in
    this metric)."""
    power = np.full(n.shape, np.nan)
    if psds is None:
        return power
    freq, psd = psds
    positive = freq > 0
    nk, pk = freq[positive], psd[:, positive]
    if not np.all(pk > 0):  # a row with zeros keeps only its positive values: one by one
        for i, (row, q) in enumerate(zip(pk[rows], n)):
            keep = row > 0
            if np.count_nonzero(keep) >= 2 and nk[keep][0] <= q <= nk[keep][-1]:
                power[i] = np.exp(np.interp(np.log(q), np.log(nk[keep]), np.log(row[keep])))
        return power
    inside, ln, q, j = _bracket(nk, n)
    rows = np.asarray(rows)[inside]
    power[inside] = _loglog(ln, j, q, pk[rows, j], pk[rows, j + 1])
    return power


def _run_cells(scenario, cells, options, *, chunk_size, client, checkpoint, show_progress,
               desc) -> dict:
    """Run parameter dicts in chunks (in process or on dask, resumable) -> flat metric arrays."""
    if chunk_size is None and checkpoint is not None:
        # resuming: the chunks the checkpoint was started with (its defaults may have been
        # others), if it is this sweep's; any other is refused below as before
        chunk_size = _Checkpoint.chunk_size_of(Path(checkpoint),
                                               _definition_hash(scenario, cells, options))
    if chunk_size is None:
        # on a dask cluster as in process (an earlier engine, whose fixed costs a batch were
        # other, had run a 32,768-cell sweep on 2 workers faster in chunks of 512)
        shared = all(params.keys().isdisjoint(ROAD_PARAMETERS) for params in cells)
        chunk_size = SHARED_ROAD_CHUNK if shared else DEFAULT_CHUNK
        if client is not None:  # at least about four tasks per worker, to balance the load
            workers = max(1, len(client.scheduler_info()["workers"]))
            chunk_size = min(chunk_size, max(16, math.ceil(len(cells) / (4 * workers))))
    chunk_size = check.positive_int("chunk_size", chunk_size)
    chunks = [cells[i:i + chunk_size] for i in range(0, len(cells), chunk_size)]
    results: dict[int, dict] = {}
    store = None
    if checkpoint is not None:
        store = _Checkpoint(Path(checkpoint), _definition_hash(scenario, cells, options),
                            len(chunks), chunk_size)
        results.update(store.load())
    todo = [i for i in range(len(chunks)) if i not in results]
    from tqdm.auto import tqdm

    bar = tqdm(total=len(chunks), initial=len(chunks) - len(todo), desc=desc, unit="chunk",
               disable=None if show_progress is None else not show_progress)

    def finished(i, result):
        results[i] = result
        if store is not None:
            store.save(i, result)
        bar.update()

    try:
        if client is None:
            for i in todo:
                finished(i, _run_chunk(scenario, chunks[i], options))
        else:
            from distributed import as_completed

            futures = {client.submit(_run_chunk, scenario, chunks[i], options, pure=False): i
                       for i in todo}
            for fut in as_completed(futures):
                finished(futures[fut], fut.result())
    finally:
        bar.close()
    return {k: np.concatenate([results[i][k] for i in range(len(chunks))]) for k in METRICS}


def _dataset(flat, dims, shape, coords, scenario, options) -> xr.Dataset:
    data = {k: (dims, flat[k].reshape(shape), {"units": units, "long_name": desc})
            for k, (units, desc) in METRICS.items()}
    data["daf"][2].update(static=options["static"], window=str(options["window"]),
                          sense=options["sense"])
    ds = xr.Dataset(data, coords=coords)
    from . import __version__

    ds.attrs.update({"scenario": repr(scenario), "static": options["static"],
                     "window": str(options["window"]), "sense": options["sense"],
                     "dt": str(options["dt"]),
                     "vbictl_version": __version__})
    return ds


def _check_scenario(scenario, names):
    scenario = Scenario() if scenario is None else scenario
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario must be a vbictl.studies.Scenario, got "
                        f"{type(scenario).__name__}")
    unknown = set(names) - set(Scenario.parameters())
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)}; known: "
                         f"{', '.join(Scenario.parameters())}")
    scenario._check_fixed(names)  # before any chunk runs
    return scenario


def sweep(grid: dict, scenario: Scenario | None = None, *, static: StaticConvention = "model",
          window: None | str | tuple[float, float] = None, sense: DafSense = "down",
          dt: float | None = None, chunk_size: int | None = None, client: object | None = None,
          checkpoint: str | os.PathLike | None = None, show_progress: bool | None = None
          ) -> xr.Dataset:
    """Crossings over every combination of the grid's parameter values, as a Dataset.

    Parameters
    ----------
    grid : dict
        ``{parameter: values}``; parameter names are :meth:`Scenario.parameters`
        (e.g. ``bridge_frequency``, ``vehicle_mass``, ``speed``, ``iri``,
        ``waviness``, ``realisation``, ``offset``). Each becomes a dimension.
        Values are real numbers (``iri`` may also be None, a smooth road), those of
        ``iri_unit`` and ``start`` strings. With a fixed ``scenario.profile`` the
        parameters of generated roads (:data:`GENERATED_ROAD_PARAMETERS`) are
        refused; ``offset`` shifts it.
    scenario : Scenario, optional
        The values of everything not swept (default: the notes' set).
    static, window, sense
        DAF reference, window and sense (see :meth:`~vbictl.CrossingResponse.daf`).
    dt : float, optional
        Largest time step (s), as in :func:`~vbictl.crossing_response`.
    chunk_size : int, optional
        Cells per vectorised batch (default :data:`SHARED_ROAD_CHUNK` when no cell sets a
        road parameter, :data:`ROAD_PARAMETERS`, else :data:`DEFAULT_CHUNK`; on dask as
        many or fewer, so that each worker gets about four tasks; resuming a
        ``checkpoint``, the chunks it was started with).
    client : dask.distributed.Client, optional
        Run the chunks on this cluster (nothing is started implicitly).
    checkpoint : path, optional
        A folder: finished chunks are written there as they complete and a rerun
        of the same sweep computes only the missing ones.
    show_progress : bool, optional
        A ``tqdm`` bar; default: only on a terminal.

    Returns
    -------
    xarray.Dataset
        Variables :data:`METRICS` over the grid's dimensions, with units and the
        DAF convention in ``attrs``.

    Examples
    --------
    >>> ds = sweep({"bridge_frequency": [2.0, 3.0], "speed": [15.0, 20.0]})
    >>> ds["daf"].dims, ds["daf"].shape
    (('bridge_frequency', 'speed'), (2, 2))
    >>> bool((ds["daf"] > 0.9).all())
    True
    """
    scenario = _check_scenario(scenario, grid)
    check.choice("static", static, STATIC_CONVENTIONS)
    check.choice("sense", sense, DAF_SENSES)
    names = list(grid)
    values = [np.atleast_1d(np.asarray(grid[n])) for n in names]
    for n, v in zip(names, values):
        if v.ndim != 1 or v.size == 0:
            raise ValueError(f"grid[{n!r}] must be a non-empty 1-D sequence of values")
        if n not in TEXT_PARAMETERS:  # numbers: "fast" or True is no speed
            check.finite_array(f"grid[{n!r}]", [x for x in v.tolist()
                                               if not (n == "iri" and x is None)])
    if "offset" in grid:
        scenario = replace(scenario, max_offset=max(scenario.max_offset, float(np.max(
            values[names.index("offset")]))))
    # Python numbers, as .item() gives them, converted once per axis value, not per cell
    cells = [dict(zip(names, combo)) for combo in itertools.product(*(v.tolist()
                                                                         for v in values))]
    options = {"static": static, "window": window, "sense": sense, "dt": dt}
    flat = _run_cells(scenario, cells, options, chunk_size=chunk_size, client=client,
                      checkpoint=checkpoint, show_progress=show_progress, desc="sweep")
    return _dataset(flat, names, tuple(v.size for v in values), dict(zip(names, values)),
                    scenario, options)


class _Checkpoint:
    """Finished chunks of a sweep, one ``.npz`` file each, tied to the sweep's definition."""

    def __init__(self, folder: Path, digest: str, n_chunks: int, chunk_size: int):
        self.folder, self.digest = folder, digest
        folder.mkdir(parents=True, exist_ok=True)
        manifest = folder / "manifest.json"
        # the chunk size too: 13 cells make 3 chunks of 5 or of 6, with other cells in each
        info = {"definition": digest, "chunks": n_chunks, "chunk_size": chunk_size}
        if manifest.exists():
            try:
                old = json.loads(manifest.read_text())
            except ValueError as exc:
                raise ValueError(f"checkpoint manifest {manifest} is not readable JSON "
                                 f"({exc}); delete the folder to start again") from None
            if old != info:
                raise ValueError(f"checkpoint {folder} belongs to a different sweep "
                                 f"({old}); use another folder or delete it")
        else:
            manifest.write_text(json.dumps(info))

    @staticmethod
    def chunk_size_of(folder: Path, digest: str) -> int | None:
        """The chunk size of the checkpoint in ``folder`` if it holds the sweep ``digest``."""
        try:
            info = json.loads((folder / "manifest.json").read_text())
            return int(info["chunk_size"]) if info.get("definition") == digest else None
        except (OSError, ValueError, KeyError, TypeError):
            return None  # no checkpoint yet, or one the constructor will name

    def load(self) -> dict[int, dict]:
        done = {}
        for path in sorted(self.folder.glob("chunk-*.npz")):
            try:
                with np.load(path, allow_pickle=False) as f:
                    data = {k: f[k] for k in f.files}
            except Exception as exc:  # a truncated or foreign file: say which, and what to do
                raise ValueError(f"checkpoint chunk {path} cannot be read ({exc}); delete it "
                                 "to recompute that chunk") from None
            # each chunk names the sweep it belongs to: a chunk of another sweep (written
            # before its manifest was replaced) is refused, not reused
            if str(data.pop("_definition", "")) != self.digest:
                raise ValueError(f"checkpoint chunk {path} belongs to a different sweep; "
                                 "use another folder or delete it")
            done[int(path.stem.split("-")[1])] = data
        return done

    def save(self, i: int, result: dict) -> None:
        import os
        import tempfile

        # a temporary name of this process's own, then an atomic rename: two writers never
        # share a half-written file, and no reader sees one
        fd, tmp = tempfile.mkstemp(prefix=f".chunk-{i:06d}.", suffix=".npz", dir=self.folder)
        try:
            with os.fdopen(fd, "wb") as fh:
                np.savez(fh, _definition=np.array(self.digest), **result)
            os.replace(tmp, self.folder / f"chunk-{i:06d}.npz")
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise


# --------------------------------------------------------------------------- Monte Carlo
def monte_carlo(n_samples: int, scenario: Scenario | None = None, *,
                vary: Sequence[Literal["phase", "offset"]] = ("phase",),
                offset_range: tuple[float, float] | None = None,
                seed: int | np.random.Generator | None = None,
                static: StaticConvention = "model", window: None | str | tuple[float, float] = None,
                sense: DafSense = "down", dt: float | None = None, chunk_size: int | None = None,
                client: object | None = None, checkpoint: str | os.PathLike | None = None,
                show_progress: bool | None = None) -> xr.Dataset:
    """Random phases and/or random profile positions for a given IRI and waviness.

    Parameters
    ----------
    n_samples : int
        Draws, >= 1.
    scenario : Scenario
        Must set ``iri`` (and ``waviness``) unless it carries a fixed ``profile``;
        a fixed profile has no phases to draw, so needs ``vary=("offset",)``.
    vary : tuple of {"phase", "offset"}
        At least one. ``"phase"``: each sample is a new random-phase realisation
        (the notes' "phase angle" study; generated roads only); ``"offset"``: each
        sample shifts the profile by a random distance in ``offset_range``, rounded
        to a whole number of profile samples (the notes' "profile position" study).
    offset_range : (float, float), optional
        ``(min, max)`` of the offsets (m), ``0 <= min <= max``; required with
        ``"offset"``, refused without it. A fixed profile shifted by ``max`` must
        still cover the crossing.
    seed : int or numpy.random.Generator, optional
        Of the draws, an int >= 0; equal seeds give equal studies.
    static, window, sense, dt, chunk_size, client, checkpoint, show_progress
        As in :func:`sweep`.

    Returns
    -------
    xarray.Dataset
        The metrics over dimension ``sample``, with the drawn ``realisation``
        and ``offset`` of each sample as coordinates. :func:`summarize` gives
        the spread.

    Examples
    --------
    >>> ds = monte_carlo(3, Scenario(iri=120.0, span=20.0, approach=10.0), seed=1)
    >>> ds.sizes["sample"], float(summarize(ds).loc["daf", "n"])
    (3, 3.0)
    """
    n = check.positive_int("n_samples", n_samples)
    scenario = _check_scenario(scenario, [])
    vary = tuple([vary] if isinstance(vary, str) else vary)
    for v in vary:
        check.choice("vary", v, ("phase", "offset"))
    if not vary:  # n copies of one crossing
        raise ValueError("vary needs at least one of 'phase', 'offset', got ()")
    if scenario.iri is None and scenario.profile is None:
        raise ValueError("monte_carlo needs a rough road: give the scenario an iri or a profile")
    if scenario.profile is not None and "phase" in vary:
        raise ValueError(f"monte_carlo with a fixed profile needs vary=('offset',), got "
                         f"vary={vary!r}: random phases make generated roads (give the "
                         "scenario an iri and no profile for those)")
    if offset_range is not None and "offset" not in vary:
        raise ValueError(f"offset_range={offset_range!r} applies to vary='offset' only, got "
                         f"vary={vary!r}")
    check.choice("static", static, STATIC_CONVENTIONS)
    check.choice("sense", sense, DAF_SENSES)
    rng = check.generator("seed", seed)
    realisations = (rng.integers(0, 2**31, n) if "phase" in vary
                    else np.full(n, scenario.realisation))
    if "offset" in vary:
        if offset_range is None:
            raise ValueError("vary='offset' needs offset_range=(min, max) in m")
        try:
            lo, hi = offset_range
        except (TypeError, ValueError):
            raise ValueError(f"offset_range must be a pair (min, max) in m, got "
                             f"{offset_range!r}") from None
        lo = check.nonnegative("offset_range[0]", lo)
        hi = check.nonnegative("offset_range[1]", hi)
        if hi < lo:
            raise ValueError(f"offset_range must be (min, max) with min <= max, got "
                             f"{tuple(offset_range)!r}")
        if scenario.profile is not None:  # before any chunk runs, whatever is drawn
            for end in (lo, hi):
                _check_offset("offset_range", end, scenario.profile, scenario.approach,
                              scenario.span)
        # Drawn on the profile's sample grid: every sample of the batch then shares one
        # integration grid, so a sample equals its own single crossing to rounding (1e-14:
        # a batch, or another chunk size, sums in another order).
        dx = scenario.profile.dx if scenario.profile is not None else scenario.profile_dx
        offsets = np.round(rng.uniform(lo, hi, n) / dx) * dx
    else:
        offsets = np.full(n, float(scenario.offset))
    scenario = replace(scenario, max_offset=max(scenario.max_offset, float(offsets.max())))
    # the realisation is a cell's own only where it is drawn (a fixed profile has none)
    cells = ([{"realisation": int(r), "offset": float(o)} for r, o in zip(realisations, offsets)]
             if "phase" in vary else [{"offset": float(o)} for o in offsets])
    options = {"static": static, "window": window, "sense": sense, "dt": dt}
    flat = _run_cells(scenario, cells, options, chunk_size=chunk_size, client=client,
                      checkpoint=checkpoint, show_progress=show_progress, desc="monte carlo")
    ds = _dataset(flat, ["sample"], (n,), {"sample": np.arange(n),
                                          "realisation": ("sample", realisations),
                                          "offset": ("sample", offsets)}, scenario, options)
    ds.attrs.update(vary=",".join(vary), seed=str(seed))
    return ds


def summarize(ds: xr.Dataset, dim: str = "sample", percentiles: Sequence[float] = (5, 50, 95)):
    """Mean, standard deviation, extremes, percentiles and P(IM > 33 %) of each metric.

    Parameters
    ----------
    ds : xarray.Dataset
        A study, e.g. from :func:`monte_carlo`.
    dim : str
        The dimension to summarise over; variables without it are left out.
    percentiles : sequence of float
        Percentiles to report (0-100).

    Returns
    -------
    pandas.DataFrame
        One row per metric; ``P(IM > 33%)`` on the ``im`` row (AASHTO's allowance).

    Examples
    --------
    >>> ds = xr.Dataset({"im": ("sample", np.array([0.1, 0.2, 0.4, 0.5]))})
    >>> table = summarize(ds)
    >>> float(table.loc["im", "mean"]), float(table.loc["im", "P(IM > 33%)"])
    (0.3, 0.5)
    """
    import pandas as pd

    rows = {}
    for name, var in ds.data_vars.items():
        if dim not in var.dims:
            continue
        x = np.asarray(var, dtype=float).ravel()
        row = {"n": float(x.size), "mean": x.mean(), "std": x.std(ddof=1) if x.size > 1 else 0.0,
               "min": x.min(), "max": x.max()}
        for p in percentiles:
            row[f"p{p:g}"] = np.percentile(x, p)
        if name == "im":
            row["P(IM > 33%)"] = float(np.mean(x > AASHTO_IM))
        rows[name] = row
    return pd.DataFrame(rows).T


# --------------------------------------------------------------------------- speed maps
class DafSpeedMap:
    """DAF of a bridge crossing against vehicle speed, with the profile's resonance speeds.

    Attributes
    ----------
    speeds : numpy.ndarray
        (m/s), as given.
    daf : numpy.ndarray
        DAF at each speed (with :attr:`static` and :attr:`window`).
    static : str
        ``"model"`` or ``"beam"`` (see :meth:`vbictl.CrossingResponse.daf`).
    window : None, str or tuple
        The DAF window.
    bridge_frequencies : numpy.ndarray
        Uncoupled bridge frequencies ``f_j`` (Hz).
    dominant_wavelengths : numpy.ndarray
        Wavelengths ``lambda_k`` (m) of the profile's dominant features.
    resonance_speeds : numpy.ndarray
        ``v = f_j lambda_k`` (m/s), shape ``(n_modes, n_wavelengths)``.
    batch : dict
        All summary metrics of the crossings (:class:`vbictl.BatchResult`).

    Examples
    --------
    >>> import vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> res = daf_vs_speed(b, vb.MovingForce(1e5), None, [10.0, 30.0], wavelengths=[5.0])
    >>> res.resonance_speeds.tolist(), res.to_pandas().round(3).tolist()
    ([[20.0]], [1.05, 1.174])
    """

    def __init__(self, speeds: np.ndarray, daf: np.ndarray, static: StaticConvention,
                 window: None | str | tuple[float, float], bridge_frequencies: np.ndarray,
                 dominant_wavelengths: np.ndarray, batch: dict):
        self.speeds = speeds
        self.daf = daf
        self.static = static
        self.window = window
        self.bridge_frequencies = bridge_frequencies
        self.dominant_wavelengths = dominant_wavelengths
        self.resonance_speeds = np.outer(bridge_frequencies, dominant_wavelengths)
        self.batch = batch

    @property
    def peak_speed(self) -> float:
        """Speed (m/s) of the largest DAF."""
        return float(self.speeds[int(np.argmax(self.daf))])

    def __repr__(self) -> str:
        return (f"<DafSpeedMap: {self.speeds.size} speeds {self.speeds.min():g}-"
                f"{self.speeds.max():g} m/s, max DAF {self.daf.max():.3f} at "
                f"{self.peak_speed:g} m/s>")

    def to_pandas(self) -> pd.Series:
        """The DAF as a Series indexed by ``"speed (m/s)"``."""
        return pd.Series(self.daf, index=pd.Index(self.speeds, name="speed (m/s)"), name="daf")

    def to_xarray(self):
        """The DAF as an :class:`xarray.DataArray` over ``speed``, metadata in ``attrs``."""
        return xr.DataArray(
            self.daf, coords={"speed": ("speed", self.speeds, {"units": "m/s"})},
            dims="speed", name="daf",
            attrs={"static": self.static, "window": str(self.window),
                   "bridge_frequencies_Hz": self.bridge_frequencies.tolist(),
                   "dominant_wavelengths_m": self.dominant_wavelengths.tolist()})

    def plot(self, **kwargs):
        """DAF against speed, resonance speeds marked; see
        :func:`vbictl.plotting.daf_vs_speed_plot`."""
        from .plotting import daf_vs_speed_plot

        return daf_vs_speed_plot(self, **kwargs)


def dominant_wavelengths(profile: Profile, count: int = 3, *,
                         band: tuple[float, float] | None = None, min_ratio: float = 0.1
                         ) -> np.ndarray:
    """Wavelengths (m) of the largest peaks of a profile's elevation amplitude spectrum.

    The elevation is linearly detrended, Hann-windowed and zero-padded 8 times, and the
    ``count`` highest local maxima of the amplitude spectrum that reach ``min_ratio`` of
    the largest are returned, largest first, each refined between bins.

    Parameters
    ----------
    profile : vbictl.Profile
    count : int, optional
        How many, >= 1 (fewer if the spectrum has fewer peaks).
    band : (float, float), optional
        ``(lambda_min, lambda_max)`` (m) to search; default from ``4 dx`` to half the
        profile length.
    min_ratio : float, optional
        Smallest amplitude relative to the largest peak, in ``[0, 1)`` (default 0.1).

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> import numpy as np
    >>> from vbictl import Profile
    >>> x = np.arange(0, 200, 0.05)
    >>> p = Profile(0.004 * np.sin(2 * np.pi * x / 6.0) + 0.001 * np.sin(2 * np.pi * x / 2.5),
    ...             dx=0.05)
    >>> np.round(dominant_wavelengths(p, 2), 2)
    array([6. , 2.5])
    """
    import scipy.signal

    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a vbictl Profile, got {type(profile).__name__}")
    count = check.positive_int("count", count)
    min_ratio = check.in_range("min_ratio", min_ratio, 0.0, 1.0)
    lo, hi = (4 * profile.dx, profile.length / 2) if band is None else band
    lo, hi = check.positive("band[0]", lo), check.positive("band[1]", hi)
    if hi <= lo:
        raise ValueError(f"band must be (lambda_min, lambda_max) with lambda_min < lambda_max, "
                         f"got ({lo:g}, {hi:g})")
    z = scipy.signal.detrend(profile.elevation) * np.hanning(len(profile))
    nfft = 8 * len(profile)
    amp = np.abs(np.fft.rfft(z, nfft))
    n = np.fft.rfftfreq(nfft, profile.dx)
    peaks, _ = scipy.signal.find_peaks(amp)
    peaks = peaks[(n[peaks] >= 1 / hi) & (n[peaks] <= 1 / lo)]
    if peaks.size == 0:
        return np.zeros(0)
    # Window side lobes are local maxima too (Hann: -31 dB); a feature must reach
    # min_ratio of the largest peak to count as dominant.
    peaks = peaks[amp[peaks] >= min_ratio * amp[peaks].max()]
    best = peaks[np.argsort(amp[peaks])[::-1][:count]]
    # Gaussian (log-parabolic) interpolation between bins: exact for a Gaussian lobe,
    # close for Hann's main lobe.
    la, l0, lb = (np.log(np.maximum(amp[best + k], 1e-300)) for k in (-1, 0, 1))
    shift = 0.5 * (la - lb) / (la - 2 * l0 + lb)
    return 1.0 / (n[best] + shift * (n[1] - n[0]))


def daf_vs_speed(bridge: Bridge, vehicle: Vehicle, profile: Profile | None, speeds: ArrayLike, *,
                 bridge_start: float = 0.0, static: StaticConvention = "model",
                 window: None | str | tuple[float, float] = None, sense: DafSense = "down",
                 wavelengths: ArrayLike | None = None, n_dominant: int = 3, dt: float | None = None,
                 start: str = "slope") -> DafSpeedMap:
    """Dynamic amplification of one bridge over a range of speeds, batched.

    Runs :func:`vbictl.batch_crossings` (one vectorised batch, one member per speed) and
    finds the speeds at which the profile's dominant wavelengths force the bridge at
    resonance, ``v = f_j lambda`` (study notes, "Targeting spatial frequencies").

    Parameters
    ----------
    bridge : vbictl.Bridge
    vehicle : vbictl.Vehicle
    profile : vbictl.Profile or None
        Road elevation along the path, covering the approach and the span.
    speeds : array_like
        Speeds (m/s), > 0.
    bridge_start : float, optional
        Station of the first support (m).
    static : {"model", "beam"}, optional
        DAF reference (see :meth:`vbictl.CrossingResponse.daf`).
    window : None, str or (s_start, s_end), optional
        Span window of the maximum.
    sense : {"down", "up", "abs"}, optional
        Which peak (see :meth:`vbictl.CrossingResponse.daf`).
    wavelengths : array_like, optional
        Wavelengths (m) to mark instead of the profile's own dominant ones.
    n_dominant : int, optional
        How many dominant wavelengths to find (default 3). They are searched only
        where they can resonate in the swept range, ``lambda`` in
        ``[min(speeds) / f_max, max(speeds) / f_1]``, by :func:`dominant_wavelengths`.
    dt : float, optional
        Largest time step (s), as in :func:`vbictl.batch_crossings`.
    start : {"slope", "rest", "equilibrium"}, optional
        How the vehicle starts at every speed, as in :func:`vbictl.crossing_response`
        (default ``"slope"``; ``"rest"`` is the study notes' start). On a record with no
        approach before the span the DAFs depend on it.

    Returns
    -------
    DafSpeedMap

    Examples
    --------
    >>> import numpy as np, vbictl as vb
    >>> b = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=6e4)
    >>> x = np.arange(0.0, 60.0, 0.1)
    >>> road = vb.Profile(0.003 * np.sin(2 * np.pi * x / 5.0), dx=0.1)
    >>> res = daf_vs_speed(b, vb.SprungMass.from_frequency(5e3, 1.5, 0.1), road,
    ...                    [10.0, 15.0, 20.0, 25.0], bridge_start=20.0)
    >>> np.round(res.resonance_speeds, 1)
    array([[20.]])
    >>> res.peak_speed
    20.0
    """
    v = check.positive_array("speeds", np.atleast_1d(speeds)).ravel()
    n_dominant = check.positive_int("n_dominant", n_dominant)
    check.choice("static", static, STATIC_CONVENTIONS)
    f_b = np.asarray(bridge.frequencies, dtype=float)
    if wavelengths is not None:
        lam = check.positive_array("wavelengths", np.atleast_1d(wavelengths)).ravel()
    elif profile is None:
        lam = np.zeros(0)
    else:
        lo = max(v.min() / f_b.max(), 4 * profile.dx)
        hi = min(v.max() / f_b.min(), profile.length / 2)
        lam = (dominant_wavelengths(profile, n_dominant, band=(lo, hi)) if hi > lo
               else np.zeros(0))
    check.choice("start", start, START_CONVENTIONS)
    batch = batch_crossings(bridge, vehicle, profile, v, bridge_start=bridge_start, dt=dt,
                            static=static, window=window, sense=sense, start=start)
    daf = np.asarray(batch["daf"], dtype=float).reshape(v.size, -1)[:, 0]
    return DafSpeedMap(v, daf, static, window, f_b, lam, batch)
