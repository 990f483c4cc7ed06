"""The public reference profiles, fetched on demand and checked against pinned hashes.

The study notes' measured and artificial profiles (an ERD profiler run, I-76 bridge
spans, ISO 8608 validation profiles, Šroubek et al.'s measured road) live in public
repositories without a licence to redistribute them (only ``michalsorel/iri`` has one),
so vbictl ships no copies: it ships their *registry* -- per file, the repository, the
commit, the path in the repository and the SHA-256 (``_datasets_registry.tsv``, a copy of
``shared/data/SOURCES.tsv``) -- and gets each file on first use.

Where a file is looked for, in this order (a copy is used only if its SHA-256 matches the
registry; a copy that does not is reported with a :class:`DatasetWarning` and skipped):

1. ``$VBICTL_DATA/<name>`` -- a folder laid out like ``shared/data``;
2. ``shared/data/<name>`` beside the source checkout (``../shared/data`` from the
   repository root), then in the working directory and each folder above it;
3. the user cache, ``$VBICTL_CACHE`` or :func:`pooch.os_cache` ``("vbictl")``;
4. a download (pooch) from ``https://raw.githubusercontent.com/<repository>/<commit>/<path>``
   into the cache. The file is written under a temporary name and moved into place only
   once its hash matches, so a failed or interrupted download leaves nothing behind.
   ``$VBICTL_DATA_URL`` replaces ``https://raw.githubusercontent.com`` (a mirror).

Names are the paths under ``shared/data``, e.g. ``"i76/I76-span3.csv"``; :func:`names`
lists them. :func:`load_profile` reads a file into a :class:`~vbictl.Profile` in SI with
each file's units (the CSVs in inches, Šroubek's profiles in metres, the ERD file in the
feet its header states).

This module is the data layer: it imports nothing above the profiles.

Examples
--------
>>> from vbictl import datasets
>>> len(datasets.names()), datasets.names("i76/*")[0]
(28, 'i76/I76-span2.csv')
>>> datasets.url("sroubek/profile_1.txt")  # doctest: +ELLIPSIS
'https://raw.githubusercontent.com/michalsorel/iri/dcd1e58.../profile_1.txt'
"""

from __future__ import annotations

import csv
import difflib
import fnmatch
import hashlib
import os
import warnings
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from urllib.parse import quote

__all__ = ["fetch", "load_profile", "names", "url", "DatasetUnavailable", "DatasetHashError",
           "DatasetWarning", "BASE_URL"]

#: Host serving the pinned files as ``<BASE_URL>/<repository>/<commit>/<path>``;
#: ``$VBICTL_DATA_URL`` overrides it (a mirror, or a test server).
BASE_URL = "https://raw.githubusercontent.com"

# Seconds without a byte from the server before a download counts as failed: the files
# are at most 0.5 MB, so a stalled connection is not worth waiting minutes for.
_TIMEOUT = 30


class DatasetUnavailable(OSError):
    """A reference file could be had from no source (no verified local copy, no download)."""


class DatasetHashError(ValueError):
    """A downloaded reference file does not match its pinned SHA-256 (it was refused)."""


class DatasetWarning(UserWarning):
    """A local copy of a reference file was skipped because its SHA-256 does not match."""


@dataclass(frozen=True)
class _Source:
    """One registry row: where a file comes from and what its bytes hash to."""

    name: str
    repository: str
    commit: str
    path: str
    size: int
    sha256: str


#: How each folder's files are read (shared/data/README.md): reader, units, delimiter.
_FORMATS = {
    "erd": {"reader": "erd"},
    "i76": {"reader": "csv", "units": ("in", "in"), "delimiter": ","},
    "iso8608-validation": {"reader": "csv", "units": ("in", "in"), "delimiter": ","},
    "iso-iri": {"reader": "csv", "units": ("in", "in"), "delimiter": ","},
    "sroubek": {"reader": "csv", "units": ("m", "m"), "delimiter": None},
}


@cache
def _registry() -> dict[str, _Source]:
    text = resources.files("vbictl").joinpath("_datasets_registry.tsv").read_text("utf-8")
    rows = csv.DictReader(text.splitlines(), delimiter="\t")
    return {r["file"]: _Source(r["file"], r["repository"], r["commit"], r["path_in_repository"],
                               int(r["bytes"]), r["sha256"].lower()) for r in rows}


def _source(name: str) -> _Source:
    registry = _registry()
    key = str(name).replace("\\", "/").strip("/")
    if key not in registry:
        close = difflib.get_close_matches(key, list(registry), n=3)
        hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
        raise ValueError(f"name: {name!r} is not a vbictl reference file{hint} "
                         f"(vbictl.datasets.names() lists the {len(registry)} files)")
    return registry[key]


def names(pattern: str = "*") -> list[str]:
    """The reference files' names (paths under ``shared/data``), sorted.

    Parameters
    ----------
    pattern : str
        A shell-style pattern the names must match, e.g. ``"iso-iri/*"``.

    Returns
    -------
    list of str

    Examples
    --------
    >>> names("iso-iri/*")[:2]
    ['iso-iri/ISO_IRI100-w2_1.csv', 'iso-iri/ISO_IRI150-w1.5_1.csv']
    """
    return sorted(n for n in _registry() if fnmatch.fnmatchcase(n, pattern))


def url(name: str) -> str:
    """The pinned download address of a reference file.

    ``<base>/<repository>/<commit>/<path in the repository>``, with ``<base>`` from
    ``$VBICTL_DATA_URL`` or :data:`BASE_URL`.

    Parameters
    ----------
    name : str
        A name from :func:`names`.

    Returns
    -------
    str

    Examples
    --------
    >>> url("erd/basic.erd")  # doctest: +ELLIPSIS
    'https://raw.githubusercontent.com/freevryheid/iri/32f01ac.../basic.erd'
    """
    src = _source(name)
    base = (os.environ.get("VBICTL_DATA_URL") or BASE_URL).rstrip("/")
    return f"{base}/{src.repository}/{src.commit}/{quote(src.path, safe='/@')}"


def _checkout_root() -> Path:
    """``../shared/data`` from the repository root of a source checkout (this file is
    ``<root>/vbictl/datasets.py``)."""
    return Path(__file__).resolve().parents[2] / "shared" / "data"


def _local_roots() -> list[Path]:
    """Folders laid out like ``shared/data``, in lookup order, without repeats."""
    roots = [Path(os.environ["VBICTL_DATA"]).expanduser()] if os.environ.get("VBICTL_DATA") \
        else []
    roots.append(_checkout_root())
    cwd = Path.cwd()
    roots += [p / "shared" / "data" for p in (cwd, *cwd.parents)]
    return list(dict.fromkeys(roots))


_HASHES: dict[tuple, str] = {}


def _sha256(path: Path) -> str:
    # the suite asks for the same files many times: hash each version of a file once
    st = path.stat()
    key = (str(path), st.st_size, st.st_mtime_ns)
    if key not in _HASHES:
        _HASHES[key] = hashlib.sha256(path.read_bytes()).hexdigest()
    return _HASHES[key]


def _cache_dir() -> Path:
    if os.environ.get("VBICTL_CACHE"):
        return Path(os.environ["VBICTL_CACHE"]).expanduser()
    import pooch  # a 0.1 s import: only when a file is not found locally

    return Path(pooch.os_cache("vbictl"))


def fetch(name: str) -> Path:
    """The path of a verified copy of a reference file, downloading it if needed.

    Looks in ``$VBICTL_DATA``, in a ``shared/data`` checkout (beside the repository, then
    in the working directory and above) and in the user cache (``$VBICTL_CACHE``, default
    ``pooch.os_cache("vbictl")``), then downloads from the pinned URL (:func:`url`) into
    the cache. Every copy must match the registry's SHA-256.

    Parameters
    ----------
    name : str
        A name from :func:`names`, e.g. ``"i76/I76-span3.csv"``.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ValueError
        ``name`` is not in the registry.
    DatasetUnavailable
        No verified local copy and the download failed (offline, unreachable, HTTP
        error, interrupted); the message names the file, the URL and ``VBICTL_DATA``.
    DatasetHashError
        The downloaded bytes do not match the pinned hash; nothing is cached.

    Warns
    -----
    DatasetWarning
        A local copy whose hash does not match (it is skipped).

    Examples
    --------
    >>> path = fetch("i76/I76-span3.csv")  # doctest: +SKIP
    >>> path.name  # doctest: +SKIP
    'I76-span3.csv'

    (Lines marked to skip need the data or the network; ``tests/test_datasets.py`` runs
    them, against a local HTTP server.) A name not in the registry is refused:

    >>> fetch("i76/I76-span1.csv")
    Traceback (most recent call last):
    ...
    ValueError: name: 'i76/I76-span1.csv' is not a vbictl reference file; did you mean ...
    """
    src = _source(name)
    rejected = []
    for root in _local_roots():
        path = root / src.name
        if not path.is_file():
            continue
        digest = _sha256(path)
        if digest == src.sha256:
            return path
        rejected.append(path)
        warnings.warn(f"{path}: SHA-256 {digest} does not match the pinned {src.sha256} of "
                      f"{src.name} ({src.repository} at {src.commit[:7]}); this copy is "
                      f"ignored", DatasetWarning, stacklevel=2)
    return _download(src, rejected)


def _download(src: _Source, rejected: list[Path]) -> Path:
    import pooch
    import requests

    address = url(src.name)
    cache_dir = _cache_dir()
    target = cache_dir / src.name
    try:
        # pooch returns a cached copy whose hash matches, else downloads to a temporary
        # file in the cache folder and moves it into place only once the hash matches
        path = pooch.retrieve(address, known_hash=f"sha256:{src.sha256}", fname=target.name,
                              path=target.parent,
                              downloader=pooch.HTTPDownloader(timeout=_TIMEOUT))
    except requests.exceptions.RequestException as exc:
        skipped = (f" (local copies with the wrong SHA-256 were ignored: "
                   f"{', '.join(map(str, rejected))})" if rejected else "")
        raise DatasetUnavailable(
            f"{src.name}: no verified local copy{skipped} and the download from {address} "
            f"failed ({type(exc).__name__}: {exc}). Set VBICTL_DATA to a folder laid out like "
            f"shared/data that holds {src.name}, or connect to the internet (downloads are "
            f"cached in {cache_dir}, or $VBICTL_CACHE)") from exc
    except ValueError as exc:  # pooch's hash check; the temporary file is already gone
        raise DatasetHashError(
            f"{src.name}: the file downloaded from {address} does not match its pinned "
            f"SHA-256 {src.sha256}, so it was refused and nothing was cached ({exc})") from exc
    return Path(path)


def load_profile(name: str, *, track=None, resample: float | None = None,
                 label: str | None = None):
    """Read a reference file into a :class:`~vbictl.Profile` in SI (fetching it if needed).

    Each file is read with its own units: the I-76, ISO 8608 validation and ISO-IRI CSVs
    are distance and elevation in inches without a header; Šroubek's ``profile_*.txt``
    are whitespace-separated metres; ``erd/basic.erd`` states feet in its header.

    Parameters
    ----------
    name : str
        A name from :func:`names`, e.g. ``"i76/I76-span3.csv"``.
    track : int or str, optional
        For a multi-track file (``erd/basic.erd``: left and right wheel paths) the track
        to return: its 0-based index or its ``SHORTNAM`` (``"LElev."``, ``"RElev."``);
        required there. For all tracks, ``vbictl.read_erd(fetch(name))``.
    resample : float, optional
        Spacing (m) to interpolate onto. Required for ``sroubek/profile_2.txt``, whose
        stations are irregular (the same road as ``profile_1.txt`` resampled); never done
        implicitly, so the other files keep their own samples.
    label : str, optional
        The profile's ``name`` (default the file's stem, or the ERD channel name).

    Returns
    -------
    Profile
        With ``metadata["dataset"]`` (the name) and ``metadata["url"]``.

    Raises
    ------
    ValueError
        Unknown name or track, ``track`` missing for a multi-track file, irregular
        stations without ``resample``.
    DatasetUnavailable, DatasetHashError
        As for :func:`fetch`.

    Examples
    --------
    >>> from vbictl.units import inch
    >>> p = load_profile("i76/I76-span3.csv", label="I-76 span 3")  # doctest: +SKIP
    >>> p.name, len(p), round(p.length / inch, 1)  # doctest: +SKIP
    ('I-76 span 3', 1707, 1679.1)
    >>> left = load_profile("erd/basic.erd", track="LElev.")  # doctest: +SKIP
    >>> road = load_profile("sroubek/profile_2.txt", resample=0.25)  # doctest: +SKIP
    """
    from .profiles.io import read_erd, read_profile_csv
    from .profiles.profile import Profile

    src = _source(name)
    fmt = _FORMATS[src.name.split("/", 1)[0]]
    path = fetch(src.name)
    if fmt["reader"] == "erd":
        if resample is not None:
            raise ValueError(f"resample: {src.name} is an ERD file at a uniform spacing; "
                             f"resample the Profile instead (Profile.resample)")
        tracks = read_erd(path)
        profile = _pick_track(tracks, track, src.name)
    else:
        if track is not None:
            raise ValueError(f"track: {src.name} holds one track; leave track out")
        profile = read_profile_csv(path, *fmt["units"], header=False,
                                   delimiter=fmt["delimiter"], resample=resample)
    meta = dict(profile.metadata, dataset=src.name, url=url(src.name))
    return Profile(profile.elevation, profile.dx, start=profile.start,
                   name=profile.name if label is None else label, metadata=meta)


def _pick_track(tracks: list, track, name: str):
    labels = [t.name for t in tracks]
    if track is None:
        if len(tracks) == 1:
            return tracks[0]
        raise ValueError(f"track: {name} holds {len(tracks)} tracks {labels}; pass track=0 to "
                         f"{len(tracks) - 1} or a name (vbictl.read_erd(fetch(name)) reads all)")
    if isinstance(track, str):
        if track not in labels:
            raise ValueError(f"track: {track!r} is none of {name}'s tracks {labels}")
        return tracks[labels.index(track)]
    if isinstance(track, bool) or not isinstance(track, int) or not 0 <= track < len(tracks):
        raise ValueError(f"track: {name} has tracks 0 to {len(tracks) - 1} ({labels}), "
                         f"got {track!r}")
    return tracks[track]
