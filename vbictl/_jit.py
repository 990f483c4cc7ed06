"""Compiled kernels when they are ready: the on-disk cache, a compiler in the background.

Private, and imported only where numba is installed. numba compiles a kernel the first
time it is called, which for vbictl's crossing kernels takes 5 to 40 s of CPU -- far
longer than the numpy engine takes for a single crossing (0.3 s) -- and keeps the
machine code in its on-disk cache, from which a later process loads it in a fraction of
a second. ``backend="auto"`` therefore asks this module before it calls a kernel:

* :func:`ready` -- is the kernel compiled for these arguments in this process, or in
  numba's on-disk cache (then it is loaded)? Neither answer compiles anything.
* :func:`compile_in_background` -- compile it in a child process of its own, which
  fills the on-disk cache and exits; the caller runs this call another way (the numpy
  engine, or a kernel already compiled) and a later call finds the kernel ready. A
  child, not a thread: numba's compiler holds the GIL for most of its work (the
  numpy engine ran 2x slower beside a compiling thread on two cores) and a process
  that exits while a thread is inside LLVM crashes (a segmentation fault at exit).
  The child runs at low priority, one at a time per process, and a lock file in
  :func:`vbictl._numba_codegen.cache_dir` keeps two processes from compiling the same
  kernel. ``VBICTL_BACKGROUND_COMPILE=0`` turns it off (the kernels then compile in
  the foreground when a call is long enough to pay for it).
* :func:`warmup` -- compile the kernels of the common layouts now, once per
  installation (``vbictl warmup``).

A kernel is described to the child by a *spec*, a JSON-able dict naming the module
that builds it (``"module"``) and whatever that module's ``compile_spec(spec)`` needs.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

from ._numba_codegen import cache_dir

__all__ = ["warmup"]

#: A lock older than this (s) belongs to a compiler that died: it is ignored.
STALE_LOCK = 900.0
#: The log of background compilations (one JSON line each), in the cache folder.
LOG_NAME = "background-compiles.log"

_CHILDREN: dict[str, subprocess.Popen] = {}


def signature(dispatcher, args) -> tuple:
    """The numba argument types of a call of ``dispatcher`` with ``args``."""
    return tuple(dispatcher.typeof_pyval(a) for a in args)


def ready(dispatcher, sig) -> bool:
    """Whether ``dispatcher`` can run ``sig`` without compiling: compiled in this process,
    or in numba's on-disk cache (then loaded now, a fraction of a second)."""
    if sig in dispatcher.overloads:
        return True
    try:
        # numba's own cache lookup (numba.core.caching.Cache), without its fallback to
        # compiling: the index of this function's cache holds the signature's key
        cache = dispatcher._cache
        key = cache._index_key(sig, dispatcher.targetctx.codegen())
        if key not in cache._cache_file._load_index():
            return False
    except Exception:  # a numba without these internals: say "not ready", never fail
        return False
    dispatcher.compile(sig)  # loads the cached machine code
    return sig in dispatcher.overloads


def ready_or_background(dispatcher, args, spec: dict) -> bool:
    """Whether ``dispatcher`` can run ``args`` without compiling (:func:`ready`); if not,
    a background compiler of ``spec`` is started (:func:`compile_in_background`) so that a
    later call finds it. For the small kernels whose callers have a numpy way meanwhile."""
    if ready(dispatcher, signature(dispatcher, args)):
        return True
    compile_in_background(spec)
    return False


def _allowed() -> bool:
    if os.environ.get("VBICTL_BACKGROUND_COMPILE", "1").strip().lower() in ("0", "no", "false"):
        return False
    # a frozen or embedded interpreter cannot be started as "python -m"
    return bool(sys.executable) and not getattr(sys, "frozen", False)


def _name(spec: dict) -> str:
    import hashlib

    return hashlib.sha1(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:16]


def _lock(spec: dict):
    return cache_dir() / f"compiling-{_name(spec)}.lock"


def compiling(spec: dict) -> bool:
    """Whether a background compiler (of any process) is building ``spec`` now."""
    lock = _lock(spec)
    child = _CHILDREN.get(_name(spec))
    if child is not None:
        if child.poll() is None:
            return True
        del _CHILDREN[_name(spec)]  # finished (and reaped)
        lock.unlink(missing_ok=True)  # it unlocks itself, unless it died
        return False
    try:
        pid = int(lock.read_text() or 0)
        age = time.time() - lock.stat().st_mtime
    except (OSError, ValueError):
        return False
    if pid and os.name == "posix":
        try:
            os.kill(pid, 0)  # signal 0: only asks whether the process exists
        except ProcessLookupError:
            return False
        except OSError:
            pass
    return age < STALE_LOCK


def compile_in_background(spec: dict) -> bool:
    """Start a child process compiling ``spec`` into numba's on-disk cache.

    Returns whether one is compiling it now (started here or already running). At most
    one child per process runs at a time; nothing starts when background compilation is
    turned off or the cache folder is not writable.
    """
    if compiling(spec):
        return True
    if not _allowed() or any(c.poll() is None for c in _CHILDREN.values()):
        return False
    lock = _lock(spec)
    try:
        lock.parent.mkdir(parents=True, exist_ok=True)
        # O_EXCL: of two processes that want the same kernel, one starts the compiler
        fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except FileExistsError:  # a stale lock (compiling() said so): take it over
        try:
            lock.unlink()
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except OSError:
            return False
    except OSError:
        return False
    os.close(fd)
    try:
        child = subprocess.Popen(
            [sys.executable, "-m", "vbictl._jit", json.dumps(spec)],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            # its own session: a Ctrl-C of the user's program does not kill the compiler,
            # which finishes filling the cache for the next run
            start_new_session=os.name == "posix", env=os.environ.copy())
    except OSError:
        lock.unlink(missing_ok=True)
        return False
    _CHILDREN[_name(spec)] = child
    try:
        lock.write_text(str(child.pid))
    except OSError:
        pass
    return True


def wait(spec: dict, timeout: float) -> None:
    """Wait (at most ``timeout`` s) for a background compiler of ``spec`` to finish."""
    deadline = time.monotonic() + timeout
    while compiling(spec) and time.monotonic() < deadline:
        time.sleep(0.05)


def _child(spec: dict) -> int:
    """The background compiler: build ``spec`` (its module's ``compile_spec``), log, unlock."""
    import importlib

    try:
        os.nice(10)  # the user's own work comes first
    except (AttributeError, OSError):
        pass
    t0 = time.perf_counter()
    ok = False
    try:
        importlib.import_module(spec["module"]).compile_spec(spec)
        ok = True
    finally:
        record = {"spec": spec, "ok": ok, "cpu_s": round(time.process_time(), 3),
                  "wall_s": round(time.perf_counter() - t0, 3), "pid": os.getpid(),
                  "finished": time.strftime("%Y-%m-%dT%H:%M:%S")}
        try:
            with open(cache_dir() / LOG_NAME, "a") as log:
                log.write(json.dumps(record) + "\n")
        finally:
            _lock(spec).unlink(missing_ok=True)
    return 0


def warmup(*, show_progress: bool | None = None) -> list[dict]:
    """Compile the crossing engine's kernels for the common layouts, once per installation.

    numba keeps compiled kernels in its on-disk cache, so after this every process
    starts with them: the first :func:`~vbictl.crossing_response` and the first
    :func:`~vbictl.batch_crossings` of these layouts run compiled from the first call.
    Without it, ``backend="auto"`` runs first calls on the numpy engine and compiles in
    the background (see ``docs/performance.md``). Kernels already cached load in a
    fraction of a second, so a second warm-up is quick.

    Parameters
    ----------
    show_progress : bool, optional
        A ``tqdm`` bar over the kernels; default only on a terminal.

    Returns
    -------
    list of dict
        One row per kernel: ``kernel`` (what it serves), ``seconds`` (CPU time it took
        here: compiling, or loading from the cache).

    Examples
    --------
    From the command line, ``vbictl warmup``; from Python:

    >>> from vbictl._jit import warmup
    >>> rows = warmup()  # doctest: +SKIP
    >>> [r["kernel"] for r in rows][:2]  # doctest: +SKIP
    ['crossing_response (any layout)', 'batch: 1 mode, SprungMass, shared profile']
    """
    import importlib

    from tqdm.auto import tqdm

    from . import _engine_numba, _tables_numba
    from .profiles import _iso8608_numba

    specs = (_engine_numba.common_specs() + _tables_numba.common_specs()
             + _iso8608_numba.common_specs())
    rows = []
    for label, spec in tqdm(specs, desc="vbictl warmup", unit="kernel",
                            disable=None if show_progress is None else not show_progress):
        c0 = time.process_time()
        importlib.import_module(spec["module"]).compile_spec(spec)
        rows.append({"kernel": label, "seconds": time.process_time() - c0})
    return rows


if __name__ == "__main__":  # the background compiler: python -m vbictl._jit '<spec>'
    sys.exit(_child(json.loads(sys.argv[1])))
