"""vbictl.datasets: the registry, the local look-ups, and real downloads from a loopback server.

The download tests run pooch for real against an HTTP server on 127.0.0.1 that answers
the registry's URL paths (``/<repository>/<commit>/<path>``, the raw.githubusercontent
layout), with ``$VBICTL_DATA_URL`` pointing at it. The mechanism tests use a small
synthetic registry, so they need neither the reference data nor the internet; the tests
of the real files take the ``shared_data`` fixture and skip only when the data can be
had from nowhere.
"""

from __future__ import annotations

import hashlib
import http.server
import subprocess
import sys
import threading
from importlib import resources
from pathlib import Path
from urllib.parse import urlsplit

import numpy as np
import pytest

import vbictl
from vbictl import datasets
from vbictl.units import ft, inch

CONTENT = b"".join(b"%d,%.6f\n" % (i, 0.01 * np.sin(i / 7.0)) for i in range(4000))
NAME = "i76/I76-span9.csv"


class _Handler(http.server.BaseHTTPRequestHandler):
    """Answers the routes of its server: bytes, or ("truncate", bytes) for a connection
    closed halfway through the body (the headers promise every byte)."""

    def do_GET(self):  # noqa: N802 (http.server's naming)
        self.server.hits.append(self.path)
        route = self.server.routes.get(self.path)
        if route is None:
            self.send_error(404)
            return
        truncate = isinstance(route, tuple)
        body = route[1] if truncate else route
        self.send_response(200)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body[:len(body) // 2] if truncate else body)
        if truncate:
            self.wfile.flush()
            self.close_connection = True

    def log_message(self, *args):  # keep the test output clean
        pass


@pytest.fixture
def server(monkeypatch):
    """A loopback HTTP server; ``$VBICTL_DATA_URL`` points at it for the test."""
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Handler)
    httpd.routes, httpd.hits = {}, []
    thread = threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": 0.05},
                              daemon=True)
    thread.start()
    base = f"http://127.0.0.1:{httpd.server_address[1]}"
    monkeypatch.setenv("VBICTL_DATA_URL", base)
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")  # never through a proxy
    monkeypatch.setenv("no_proxy", "127.0.0.1")
    yield httpd
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty user cache, and no local copies anywhere (only what a test puts there)."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("VBICTL_CACHE", str(folder))
    monkeypatch.delenv("VBICTL_DATA", raising=False)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(datasets, "_checkout_root", lambda: tmp_path / "no-checkout")
    return folder


@pytest.fixture
def synthetic(monkeypatch):
    """A registry of one synthetic file, :data:`NAME` with :data:`CONTENT`."""
    src = datasets._Source(NAME, "owner/repo", "0123456789abcdef0123456789abcdef01234567",
                           "Code/profile/@folder/I76-span9.csv", len(CONTENT),
                           hashlib.sha256(CONTENT).hexdigest())
    monkeypatch.setattr(datasets, "_registry", lambda: {NAME: src})
    return src


def _route(name: str) -> str:
    return urlsplit(datasets.url(name)).path


def _files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.is_file()) if folder.exists() else []


# --------------------------------------------------------------------------- the download path
def test_download_into_the_cache_with_the_pinned_hash(server, cache, synthetic):
    server.routes[_route(NAME)] = CONTENT
    assert _route(NAME) == "/owner/repo/0123456789abcdef0123456789abcdef01234567/" \
                           "Code/profile/@folder/I76-span9.csv"
    path = datasets.fetch(NAME)
    assert path == cache / "i76" / "I76-span9.csv"
    assert hashlib.sha256(path.read_bytes()).hexdigest() == synthetic.sha256
    assert _files(cache) == [path]
    datasets.fetch(NAME)  # from the cache: no second request
    assert len(server.hits) == 1
    p = datasets.load_profile(NAME)  # the i76 folder's units: inches, no header
    assert p.dx == pytest.approx(inch) and p.metadata["dataset"] == NAME
    assert p.metadata["url"] == datasets.url(NAME)


def test_a_corrupt_cached_copy_is_downloaded_again(server, cache, synthetic):
    server.routes[_route(NAME)] = CONTENT
    (cache / "i76").mkdir(parents=True)
    (cache / NAME).write_bytes(b"0,0\n1,1\n")
    assert datasets.fetch(NAME).read_bytes() == CONTENT
    assert len(server.hits) == 1


def test_a_hash_mismatch_on_download_is_refused(server, cache, synthetic):
    server.routes[_route(NAME)] = CONTENT.replace(b"1,", b"2,", 1)
    with pytest.raises(datasets.DatasetHashError) as info:
        datasets.fetch(NAME)
    message = str(info.value)
    assert NAME in message and datasets.url(NAME) in message and "refused" in message
    assert _files(cache) == []


def test_an_interrupted_download_leaves_no_partial_file(server, cache, synthetic):
    server.routes[_route(NAME)] = ("truncate", CONTENT)
    with pytest.raises(datasets.DatasetUnavailable, match="ChunkedEncodingError") as info:
        datasets.fetch(NAME)
    assert NAME in str(info.value) and datasets.url(NAME) in str(info.value)
    assert _files(cache) == []


def test_offline_error_names_the_file_the_url_and_the_variable(cache, synthetic, monkeypatch):
    # a port nothing listens on: connection refused, as offline
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    monkeypatch.setenv("VBICTL_DATA_URL", f"http://127.0.0.1:{port}")
    with pytest.raises(datasets.DatasetUnavailable) as info:
        datasets.fetch(NAME)
    message = str(info.value)
    assert NAME in message
    assert f"http://127.0.0.1:{port}/owner/repo/" in message
    assert "VBICTL_DATA" in message
    assert _files(cache) == []


def test_http_error_is_unavailable(server, cache, synthetic):
    with pytest.raises(datasets.DatasetUnavailable, match="404"):
        datasets.fetch(NAME)


# --------------------------------------------------------------------------- local copies
def test_vbictl_data_comes_first(server, cache, synthetic, tmp_path, monkeypatch):
    folder = tmp_path / "mine"
    (folder / "i76").mkdir(parents=True)
    (folder / NAME).write_bytes(CONTENT)
    monkeypatch.setenv("VBICTL_DATA", str(folder))
    assert datasets.fetch(NAME) == folder / NAME
    assert server.hits == [] and _files(cache) == []


def test_a_shared_data_folder_above_the_working_directory(server, cache, synthetic, tmp_path,
                                                           monkeypatch):
    root = tmp_path / "project" / "shared" / "data"
    (root / "i76").mkdir(parents=True)
    (root / NAME).write_bytes(CONTENT)
    deep = tmp_path / "project" / "clone" / "notebooks"
    deep.mkdir(parents=True)
    monkeypatch.chdir(deep)
    assert datasets.fetch(NAME) == root / NAME
    assert server.hits == []


def test_the_checkout_beside_the_repository(server, cache, synthetic, tmp_path, monkeypatch):
    checkout = tmp_path / "checkout"
    (checkout / "i76").mkdir(parents=True)
    (checkout / NAME).write_bytes(CONTENT)
    monkeypatch.setattr(datasets, "_checkout_root", lambda: checkout)
    assert datasets.fetch(NAME) == checkout / NAME
    # and the real default: <repository root>/../shared/data
    monkeypatch.undo()
    assert datasets._checkout_root() == Path(vbictl.__file__).resolve().parents[2] / "shared" \
        / "data"


def test_a_local_copy_with_the_wrong_hash_is_skipped_and_said(server, cache, synthetic,
                                                              tmp_path, monkeypatch):
    bad = tmp_path / "bad"
    (bad / "i76").mkdir(parents=True)
    (bad / NAME).write_bytes(CONTENT + b"9999,0\n")
    monkeypatch.setenv("VBICTL_DATA", str(bad))
    server.routes[_route(NAME)] = CONTENT
    with pytest.warns(datasets.DatasetWarning, match="does not match"):
        path = datasets.fetch(NAME)
    assert path == cache / NAME  # downloaded instead
    server.routes.clear()
    (cache / NAME).unlink()
    with pytest.warns(datasets.DatasetWarning), pytest.raises(datasets.DatasetUnavailable) as info:
        datasets.fetch(NAME)
    assert str(bad / NAME) in str(info.value)


def test_unknown_name_suggests_close_ones():
    with pytest.raises(ValueError, match=r"did you mean 'i76/I76-span3.csv'"):
        datasets.fetch("i76/I76-span33.csv")


# --------------------------------------------------------------------------- the registry
def test_registry_is_package_data_and_pins_every_file():
    assert resources.files("vbictl").joinpath("_datasets_registry.tsv").is_file()
    pyproject = (Path(__file__).resolve().parents[1] / "pyproject.toml").read_text()
    assert '"_datasets_registry.tsv"' in pyproject and '"pooch>=1.7"' in pyproject
    reg = datasets._registry()
    assert len(reg) == 28 and set(datasets.names()) == set(reg)
    for src in reg.values():
        assert len(src.commit) == 40 and len(src.sha256) == 64
        assert datasets.url(src.name).startswith(
            f"https://raw.githubusercontent.com/{src.repository}/{src.commit}/")
        assert src.name.split("/")[0] in datasets._FORMATS


def test_registry_matches_the_shared_sources(shared_data):
    sources = shared_data / "SOURCES.tsv"
    if not sources.is_file():
        pytest.skip(f"{sources} is absent (the data came from the cache)")
    packaged = resources.files("vbictl").joinpath("_datasets_registry.tsv").read_text()
    assert packaged == sources.read_text(), "copy shared/data/SOURCES.tsv to the registry"


def test_import_does_not_import_pooch():
    code = "import sys, vbictl; vbictl.datasets.names(); print('pooch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


# --------------------------------------------------------------------------- the real files
def test_every_real_file_downloads_from_its_pinned_path(shared_data, server, cache):
    """The registry's URL layout: a server laid out like raw.githubusercontent serves the
    reference files, and every one arrives with its pinned hash."""
    for name in datasets.names():
        server.routes[_route(name)] = (shared_data / name).read_bytes()
    for name in datasets.names():
        path = datasets.fetch(name)
        assert path == cache / name
        assert hashlib.sha256(path.read_bytes()).hexdigest() == datasets._registry()[name].sha256
    assert len(server.hits) == 28


def test_load_profile_units(shared_data):
    span = datasets.load_profile("i76/I76-span3.csv", label="I-76 span 3")
    assert span.name == "I-76 span 3" and len(span) == 1707
    assert span.end == pytest.approx(1679.1 * inch) and span.dx == pytest.approx(25e-3, rel=1e-4)
    road = datasets.load_profile("sroubek/profile_1.txt")  # metres, whitespace
    assert road.dx == pytest.approx(0.25) and road.start == pytest.approx(478.0)
    assert road.end == pytest.approx(1022.0)
    left = datasets.load_profile("erd/basic.erd", track="LElev.")
    right = datasets.load_profile("erd/basic.erd", track=1)
    assert (left.name, right.name) == ("LElev.", "RElev.")
    assert left.dx == pytest.approx(0.2069167 * ft)
    assert left.length == pytest.approx(1 * 5280 * ft, rel=0.01)  # about a mile


def test_load_profile_refusals(shared_data):
    with pytest.raises(ValueError, match=r"2 tracks \['LElev.', 'RElev.'\]; pass track="):
        datasets.load_profile("erd/basic.erd")
    with pytest.raises(ValueError, match="track: 'middle' is none"):
        datasets.load_profile("erd/basic.erd", track="middle")
    with pytest.raises(ValueError, match="tracks 0 to 1"):
        datasets.load_profile("erd/basic.erd", track=2)
    with pytest.raises(ValueError, match="holds one track"):
        datasets.load_profile("i76/I76-span3.csv", track=0)
    with pytest.raises(ValueError, match="profile_2.txt, line 2: stations are not uniform.*"
                                         "resample="):
        datasets.load_profile("sroubek/profile_2.txt")
    regular = datasets.load_profile("sroubek/profile_2.txt", resample=0.25)
    assert regular.dx == pytest.approx(0.25) and len(regular) == 2177


def test_shared_data_fixture_is_a_verified_tree(shared_data):
    for name in datasets.names():
        assert (shared_data / name).is_file()
