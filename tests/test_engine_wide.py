"""The numba kernels for wide layouts (many modes, several vehicles): the generic kernel's
shortcuts, and the lanes kernel.

The kernel takes a step's first RK4 stage from the left limits it evaluated at the end
of the step before wherever the two stages' tables are equal (away from breakpoints),
and skips the coupling of axles off the span. Both run on the generic kernel, and on the
lanes kernel that summaries of many modes take; each compiles once for every layout, so
these tests add no compile a layout.
"""

from __future__ import annotations

import numpy as np
import pytest

import vbictl as vb
from vbictl import _engine

try:
    from vbictl import _engine_numba
except ImportError:  # numba not installed
    _engine_numba = None

pytestmark = pytest.mark.skipif(_engine_numba is None, reason="numba not installed")


def assert_same(a, b, rtol):
    for key in a:
        scale = max(np.max(np.abs(a[key])), 1e-300)
        assert np.max(np.abs(a[key] - b[key])) <= rtol * scale, key


def fleet_problem(B=5, n=4, n_vehicles=3, steps=600, seed=0, one_bridge=False):
    """A B-member problem whose tables are continuous at every node but its breakpoints:
    n modes of a 20 m span, sprung masses 6 m apart entering and leaving it, a profile
    with a step under the vehicles on the span; the stage tables are taken at the nodes
    exactly, and one-sided (1e-9 of a step off) only at the breakpoints. The members'
    bridges differ in mass and stiffness, or with ``one_bridge`` are one."""
    rng = np.random.default_rng(seed)
    L, start, jump = 20.0, 4.0, 13.0
    offsets = 6.0 * np.arange(n_vehicles)
    x_end = start + L + offsets[-1] + 2.0
    breaks = np.concatenate([start + offsets, start + L + offsets, jump + offsets])
    x = np.unique(np.concatenate([np.linspace(0.0, x_end, steps + 1), breaks]))
    h = np.diff(x)
    kink = np.isin(x, breaks)
    xs = np.stack([x[:-1] + 1e-9 * h * kink[:-1], x[:-1] + 0.5 * h, x[1:] - 1e-9 * h * kink[1:]])
    axle = xs[..., None] - offsets  # (3, S, na)
    bridge = vb.SimplySupportedBeam.from_frequency(L, 3.0, mass=2e4, n_modes=n)
    phi, dphi = bridge.mode_shapes(axle - start), bridge.mode_slopes(axle - start)
    r = (0.01 * (axle > jump) + 1e-3 * np.sin(0.7 * axle))[:, :, None, :]  # (3, S, 1, na)
    gr = (0.7e-3 * np.cos(0.7 * axle))[:, :, None, :]
    na, nv = n_vehicles, 2 * n_vehicles
    vehicle = np.zeros((B, nv + na, nv + 2 * na))
    accel = np.zeros((B, na, nv + 2 * na))
    W = np.empty((B, na))
    for b in range(B):
        for i in range(na):
            lm = vb.SprungMass.from_frequency(rng.uniform(5e3, 2e4), rng.uniform(1.5, 4.0),
                                              0.1).linear_model()
            blk, acc = _engine.vehicle_block(lm)
            cols = [2 * i, 2 * i + 1, nv + i, nv + na + i]
            vehicle[b][np.ix_([2 * i, 2 * i + 1, nv + i], cols)] = blk
            accel[b][np.ix_([i], cols)] = acc
            W[b, i] = lm.static_load[0]
    scale = np.ones((B, 1)) if one_bridge else rng.uniform(0.8, 1.25, (B, 1))
    return _engine.EngineProblem(
        h=h, phi=phi, dphi=dphi, r=r, g=gr, phi_out=bridge.mode_shapes(np.array([L / 2])),
        M=bridge.modal_mass * scale, C=bridge.modal_damping * scale,
        K=bridge.modal_stiffness * scale, speed=rng.uniform(15.0, 25.0, B), vehicle=vehicle,
        accel=accel, W=W, y0=np.zeros((B, 2 * n + nv)))


def test_first_stage_reused_from_left_limits_matches_numpy(monkeypatch):
    P = fleet_problem()
    reuse = _engine_numba._continuous(P)
    kinks = np.flatnonzero(~reuse[1:]) + 1  # nodes where the tables jump
    # every breakpoint (3 vehicles: entry, exit, the step) breaks the reuse, nothing else
    assert kinks.size == 9 and reuse[1:].mean() > 0.9
    window = np.zeros(P.h.size + 1, bool)
    window[P.h.size // 4: 3 * P.h.size // 4] = True
    expected = _engine.run(P, record="summary", window=window, backend="numpy")
    got = _engine_numba.run_kernel(P, False, window)
    # the numba = numpy tolerance of tests/test_engine.py: the engines sum in other orders
    # (fast-math FMA and reassociation), so they agree to rounding, not to the bit
    assert_same(expected, got, rtol=1e-12)
    # reusing is taking the same arithmetic's result once instead of twice: bit for bit
    # what the kernel gives evaluating every first stage afresh
    monkeypatch.setattr(_engine_numba, "_continuous",
                        lambda P: np.zeros(P.h.size, dtype=np.bool_))
    fresh = _engine_numba.run_kernel(P, False, window)
    assert_same(fresh, got, rtol=0.0)


@pytest.mark.parametrize("one_bridge", [False, True])
def test_off_span_axles_and_full_records_match_numpy(one_bridge):
    # most steps have one or two of the three vehicles off the span; a full record goes
    # through the same kernel without the left limits; one bridge for all the members
    # reads the modal parameters as scalars
    P = fleet_problem(B=3, n=5, seed=1, one_bridge=one_bridge)
    on = _engine_numba._on_span(P)
    assert 0.2 < on.mean() < 0.8
    for record in ("summary", "full"):
        expected = _engine.run(P, record=record, backend="numpy")
        got = _engine_numba.run_kernel(P, record == "full", None)
        if record == "full":
            got["accel"] = np.einsum("bij,kbj->kbi", P.accel, got["u"])
        assert_same(expected, got, rtol=1e-12)


@pytest.mark.parametrize("B, per_member", [(13, False), (5, True)])
def test_lanes_kernel_matches_numpy_and_reuses_left_limits_bit_for_bit(monkeypatch, B,
                                                                        per_member):
    # the lanes kernel (batches of many modes): members padded to a multiple of its lanes,
    # a profile shared or one per member, axles entering and leaving, a window
    P = fleet_problem(B=B, n=6, n_vehicles=2, steps=300, seed=2)
    if per_member:
        rng = np.random.default_rng(4)
        P.r = P.r + 1e-3 * rng.standard_normal((1, 1, B, 1))
        P.g = P.g + 1e-4 * rng.standard_normal((1, 1, B, 1))
    window = np.zeros(P.h.size + 1, bool)
    window[P.h.size // 3:] = True
    expected = _engine.run(P, record="summary", window=window, backend="numpy")
    got = _engine_numba.run_lanes(P, window)
    assert_same(expected, got, rtol=1e-12)
    assert_same(_engine_numba.run_kernel(P, False, window), got, rtol=1e-12)
    monkeypatch.setattr(_engine_numba, "_continuous",
                        lambda P: np.zeros(P.h.size, dtype=np.bool_))
    assert_same(_engine_numba.run_lanes(P, window), got, rtol=0.0)


def test_lanes_kernel_in_chunks_of_steps_and_blocks_of_groups_is_bit_for_bit(monkeypatch):
    # the lanes kernel runs blocks of groups through the crossing chunk by chunk: chunks
    # of an odd number of steps (the state rows swap at every step, the road forces at
    # the steps that reuse the left limits) and blocks of two groups and one give what
    # one chunk and one block give
    P = fleet_problem(B=37, n=6, n_vehicles=2, seed=3)
    window = np.zeros(P.h.size + 1, bool)
    window[P.h.size // 2:] = True
    monkeypatch.setattr(_engine_numba, "_lanes_chunk", lambda S, step_bytes: S)
    whole = _engine_numba.run_lanes(P, window)
    args, _ = _engine_numba._generic_call(P, False, window, _engine_numba.LANES_WIDE)
    rows = args[19].size // 5  # the five groups' workspaces, all in one block
    monkeypatch.setattr(_engine_numba, "_lanes_chunk", lambda S, step_bytes: 7)
    monkeypatch.setattr(_engine_numba, "LANES_BLOCK_BYTES", 8 * 2 * rows + 7)
    args, _ = _engine_numba._generic_call(P, False, window, _engine_numba.LANES_WIDE)
    assert args[21] == 7 and args[19].size == 2 * rows
    assert args[19].ctypes.data % 64 == 0  # the workspace's rows are cache lines
    assert_same(whole, _engine_numba.run_lanes(P, window), rtol=0.0)
    # a profile per member is no table the groups share: it makes the chunks no shorter
    monkeypatch.undo()
    shared = _engine_numba._generic_call(P, False, window, _engine_numba.LANES_WIDE)[0][21]
    P.r = np.repeat(P.r, P.M.shape[0], axis=2)
    P.g = np.repeat(P.g, P.M.shape[0], axis=2)
    assert _engine_numba._generic_call(P, False, window, _engine_numba.LANES_WIDE)[0][21] >= shared


def test_wide_summaries_of_many_modes_choose_the_lanes_kernel():
    P = fleet_problem(B=20, n=8, n_vehicles=2, steps=50)
    best = _engine_numba._candidates(P, False, None)
    assert [c.spec["kernel"] for c in best] == ["lanes", "generic"]
    assert_same(best[0].run(), _engine_numba.run_kernel(P, False, None), rtol=1e-12)
    # backend="numba" decides by the layout alone (a sweep's chunks run one kernel)
    small = fleet_problem(B=3, n=8, n_vehicles=2, steps=50)
    assert_same(_engine.run(small, record="summary", backend="numba"),
                _engine_numba.run_lanes(small, None), rtol=0.0)
    # full records, many mode-axle terms with few modes an axle, or a batch of less than
    # two groups: generic
    for other, full in ((P, True), (fleet_problem(B=20, n=16, n_vehicles=8, steps=50), False),
                        (fleet_problem(B=9, n=8, n_vehicles=2, steps=50), False)):
        assert [c.spec["kernel"] for c in _engine_numba._candidates(other, full, None)] == \
            ["generic"]
