"""A model's python-control part, built on first read, read from several threads at once.

The race is forced, not hoped for: the build (``_system``) is held open until the second
thread has either read the model (no lock: it read the class defaults) or is waiting on
the build lock (it will read the built system), so the test fails every time without the
lock and passes every time with it.
"""

import threading

import numpy as np
import pytest

import vbictl as vb
from vbictl import _lti


class _ObservedLock:
    """The build lock, telling ``contended`` when a thread has to wait for it."""

    def __init__(self, contended: threading.Event):
        self._lock = threading.RLock()
        self._contended = contended

    def __enter__(self):
        if not self._lock.acquire(blocking=False):
            self._contended.set()
            self._lock.acquire()
        return self

    def __exit__(self, *exc):
        self._lock.release()


def _during_the_build(monkeypatch, model, action):
    """``action(model)`` in a second thread while a first thread is inside the build;
    returns what it returned or raised."""
    go_on = threading.Event()     # the second thread read, or waits for the lock
    building = threading.Event()
    monkeypatch.setattr(_lti, "_BUILD_LOCK", _ObservedLock(go_on), raising=False)
    system = type(model)._system

    def slow_system(self):
        building.set()
        assert go_on.wait(timeout=30), "the second thread neither read nor waited"
        return system(self)

    monkeypatch.setattr(type(model), "_system", slow_system)
    seen = {}

    def second():
        try:
            seen["value"] = action(model)
        except Exception as exc:  # noqa: BLE001 -- handed to the test
            seen["error"] = exc
        go_on.set()

    first = threading.Thread(target=lambda: model.A)
    first.start()
    assert building.wait(timeout=30)
    other = threading.Thread(target=second)
    other.start()
    first.join(timeout=30)
    other.join(timeout=30)
    assert not first.is_alive() and not other.is_alive()
    return seen


def test_a_second_thread_waits_for_the_build_and_reads_the_system(monkeypatch):
    beam = vb.SimplySupportedBeam(20.0, 1e9, 5e3, n_modes=8)      # fresh: not built yet
    seen = _during_the_build(monkeypatch, beam, lambda m: (m.A, m.ninputs))
    assert "error" not in seen, seen.get("error")
    A, ninputs = seen["value"]
    # 8 modes: states eta[j], eta_dot[j] (16), one modal force Q[j] per mode (8 inputs);
    # without the lock the second thread read StateSpace's class defaults, A == [] and 0
    assert isinstance(A, np.ndarray) and A.shape == (16, 16) and not A.flags.writeable
    assert ninputs == 8 and beam.input_labels == [f"Q[{j}]" for j in range(8)]
    # mode 1 of a simply supported beam: omega_1^2 = (pi/L)^4 EI/mbar (Clough & Penzien)
    assert -A[8, 0] == pytest.approx((np.pi / 20.0) ** 4 * 1e9 / 5e3, rel=1e-12)


def test_a_second_thread_cannot_set_a_parameter_during_the_build(monkeypatch):
    truck = vb.SprungMass(1000.0, 4e5, 2e3)
    seen = _during_the_build(monkeypatch, truck, lambda m: setattr(m, "mass", 1.0))
    # the build lets its own thread set what is locked; another thread stays refused
    assert isinstance(seen.get("error"), AttributeError)
    assert "read-only" in str(seen["error"]) and truck.mass == 1000.0


def test_a_renaming_in_another_thread_survives_the_build(monkeypatch):
    truck = vb.SprungMass(1000.0, 4e5, 2e3)
    _during_the_build(monkeypatch, truck, lambda m: m.update_names(inputs=["w"]))
    # set during the build it waits for it, so the build does not overwrite it
    assert truck.input_labels == ["w"] and truck.output_labels == ["road_force", "acceleration"]
