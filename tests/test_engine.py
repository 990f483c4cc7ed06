"""The crossing engine: accuracy against the reference solver, and equivalence
across backends (numpy, numba generic and generated kernels), batch sizes, chunking and
record modes.

Backend equivalence is 1e-12 of the peaks: the backends run the same RK4 arithmetic and
differ only in the order of floating-point sums (and fused multiply-adds), i.e. by a few
ulps per step, which a stable crossing does not amplify. Tests that need numba skip
with a reason when it is absent; the numpy fallback is always tested explicitly.
"""

import itertools

import numpy as np
import pytest
from _reference import fryba_midspan, random_walk_profile, solve_crossing_models

import vbictl as vb
from vbictl import _backend, _engine
from vbictl.units import g

try:
    import numba  # noqa: F401
except ImportError:  # pragma: no cover - depends on the environment
    HAVE_NUMBA = False
else:
    HAVE_NUMBA = True

needs_numba = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed "
                                 "(pip install vbictl[fast]); the numpy backend is tested")
BACKENDS = ["numpy", pytest.param("numba", marks=needs_numba)]
SUMMARY_KEYS = ("w_max", "w_min", "w_max_window", "w_min_window", "contact_max", "contact_min",
                "accel_abs_max", "contact_left_max", "contact_left_min", "accel_left_abs_max",
                "final_state")


def synthetic_problem(B, n, na, S=400, per_member_profile=False, seed=0, n_out=2):
    """An engine problem written from the equations: B members, n simply supported modes,
    na independent sprung masses 6 m apart, a rough road; parameters drawn per member;
    deflection read at midspan (and, with ``n_out=2``, at the quarter point)."""
    rng = np.random.default_rng(seed)
    L, bridge_start = 20.0, 4.0
    offsets = 6.0 * np.arange(na)
    x_end = bridge_start + L + offsets[-1] + 2.0
    x = np.linspace(0.0, x_end, S + 1)
    h = np.diff(x)
    xs = np.stack([x[:-1], x[:-1] + 0.5 * h, x[1:]])
    s = xs[..., None] - offsets - bridge_start  # (3, S, na)
    j = np.arange(1, n + 1)
    on = ((s >= 0) & (s <= L))[..., None]
    phi = np.where(on, np.sin(j * np.pi * s[..., None] / L), 0.0)
    dphi = np.where(on, j * np.pi / L * np.cos(j * np.pi * s[..., None] / L), 0.0)
    Bp = B if per_member_profile else 1
    r = 1e-3 * np.sin(xs[..., None, None] * rng.uniform(0.5, 2.0, (Bp, na)))
    gr = 1e-3 * rng.uniform(0.5, 2.0, (Bp, na)) * np.cos(xs[..., None, None]
                                                        * rng.uniform(0.5, 2.0, (Bp, na)))
    M = rng.uniform(4e4, 8e4, (B, 1)) * np.ones(n)
    K = M * (2 * np.pi * rng.uniform(2.0, 6.0, (B, 1)) * j**2) ** 2
    C = 2 * 0.02 * np.sqrt(K * M)
    m = rng.uniform(5e3, 2e4, (B, na))
    k = m * (2 * np.pi * rng.uniform(1.5, 4.0, (B, na))) ** 2
    c = 2 * 0.1 * np.sqrt(k * m)
    nv = 2 * na
    vehicle = np.zeros((B, nv + na, nv + 2 * na))
    accel = np.zeros((B, na, nv + 2 * na))
    for i in range(na):
        z, zd, zc, zcd = 2 * i, 2 * i + 1, nv + i, nv + na + i
        f_row = np.zeros((B, nv + 2 * na))
        f_row[:, z], f_row[:, zd] = k[:, i], c[:, i]
        f_row[:, zc], f_row[:, zcd] = -k[:, i], -c[:, i]
        vehicle[:, z, zd] = 1.0
        vehicle[:, zd] = -f_row / m[:, i, None]
        vehicle[:, nv + i] = f_row
        accel[:, i] = -f_row / m[:, i, None]
    y0 = np.zeros((B, 2 * n + nv))
    y0[:, :n] = rng.normal(0, 1e-4, (B, n))
    return _engine.EngineProblem(
        h=h, phi=phi, dphi=dphi, r=r, g=gr,
        phi_out=np.sin(j * np.pi * np.array([[0.5], [0.25]]))[:n_out],
        M=M, C=C, K=K, speed=rng.uniform(10.0, 30.0, B), vehicle=vehicle, accel=accel,
        W=m * g, y0=y0)


def assert_same(a, b, rtol=1e-12):
    for key in a:
        scale = max(np.max(np.abs(a[key])), 1e-300)
        assert np.max(np.abs(a[key] - b[key])) <= rtol * scale, key


# -- accuracy against the reference solver -----------------------------------------------------


@pytest.fixture(scope="module")
def coupled_case():
    L, v = 25.0, 20.0
    bridge = vb.SimplySupportedBeam.from_frequency(L, 4.0, mass=5e4, damping_ratio=0.02)
    veh = vb.SprungMass.from_frequency(8e3, 3.0, 0.1)
    profile = random_walk_profile(60.0, 0.5, 2e-3, seed=1, start=-5.0)
    return bridge, veh, profile, v, 10.0


@pytest.mark.parametrize("backend", BACKENDS)
def test_each_backend_matches_the_reference_solver(coupled_case, backend):
    # Default step (50 per period of the highest coupled frequency): RK4 is within 1e-5 of
    # the peak (tests/test_simulate.py pins the same bound for the default backend).
    bridge, veh, profile, v, start = coupled_case
    resp = vb.crossing_response(bridge, veh, profile, v, bridge_start=start, backend=backend)
    ref = solve_crossing_models(bridge, veh, profile, v, start, resp.time)
    peak = np.max(np.abs(ref["w_mid"]))
    assert np.max(np.abs(resp.displacement - ref["w_mid"])) <= 1e-5 * peak
    assert np.max(np.abs(resp.contact_force - ref["contact"])) <= 1e-5 * veh.weight
    assert np.max(np.abs(resp.vehicle_acceleration - ref["accel"])) <= 1e-5 * g


@pytest.mark.parametrize("backend", BACKENDS)
def test_batch_peaks_match_the_reference_solver(coupled_case, backend):
    # The accuracy target for batches: peaks within 1e-4 of the reference; with
    # 50 steps per period they are within 1e-5. One dt for all members at one speed puts
    # the batch on the grid of a single crossing with that dt, where the reference is
    # evaluated.
    _, _, profile, v, start = coupled_case
    bridges = [vb.SimplySupportedBeam.from_frequency(25.0, f, mass=5e4, damping_ratio=0.02)
               for f in (3.0, 4.0, 5.5)]
    vehicles = [vb.SprungMass.from_frequency(m, 3.0, 0.1) for m in (4e3, 8e3, 1.2e4)]
    dt = min(vb.time_step_limit(b, veh_i, v) for b, veh_i in zip(bridges, vehicles)) * 8 / 50
    res = vb.batch_crossings(bridges, vehicles, profile, v, bridge_start=start, dt=dt,
                             backend=backend)
    for i, (b, veh_i) in enumerate(zip(bridges, vehicles)):
        nodes = vb.crossing_response(b, veh_i, profile, v, bridge_start=start, dt=dt,
                                     backend="numpy").time
        ref = solve_crossing_models(b, veh_i, profile, v, start, nodes)
        assert res["max_displacement"][i] == pytest.approx(np.max(np.abs(ref["w_mid"])),
                                                           rel=1e-5)
        # extremes over both sides of each node (the damper force jumps at profile samples)
        contact = np.concatenate([ref["contact"], ref["contact_left"]])
        accel = np.concatenate([ref["accel"], ref["accel_left"]])
        assert res["max_contact_force"][i] == pytest.approx(np.max(contact), rel=1e-5)
        assert res["max_vehicle_acceleration"][i] == pytest.approx(np.max(np.abs(accel)),
                                                                   rel=1e-4)


@pytest.mark.parametrize("backend", BACKENDS)
def test_moving_force_is_frybas_closed_form(backend):
    bridge = vb.SimplySupportedBeam.from_frequency(30.0, 3.0, mass=1e5, damping_ratio=0.01,
                                                   n_modes=3)
    P, v = 1e5, 25.0
    resp = vb.crossing_response(bridge, vb.MovingForce(P), speed=v, duration=2.0,
                                dt=1 / (200 * bridge.frequencies[-1]), backend=backend)
    exact = fryba_midspan(resp.time, L=30.0, EI=bridge.EI, mbar=bridge.mass_per_length, P=P,
                          v=v, n_modes=3, zeta=0.01)
    assert np.max(np.abs(resp.displacement - exact)) <= 1e-6 * np.max(np.abs(exact))


# -- equivalence across backends -----------------------------------------------------------------


# Each generated kernel a test compiles costs 3 to 30 s of CPU on a cold cache (a clean
# CI run), so the tests below share two written-out layouts: one mode, one axle, a shared
# road and one output point (the layout of a SimplySupportedBeam under a SprungMass, which
# the batch tests above compile too; four lanes), and three modes, two axles, a road per
# member and two output points (one lane).
@needs_numba
@pytest.mark.parametrize("record", ["full", "summary"])
@pytest.mark.parametrize("n,na,per_member,n_out", [(1, 1, False, 1), (3, 2, True, 2)])
def test_numba_equals_numpy(record, n, na, per_member, n_out):
    P = synthetic_problem(7, n, na, per_member_profile=per_member, seed=n + na, n_out=n_out)
    window = np.zeros(P.h.size + 1, bool)
    window[P.h.size // 3: 2 * P.h.size // 3] = True
    a = _engine.run(P, record=record, window=window, backend="numpy")
    b = _engine.run(P, record=record, window=window, backend="numba")
    assert set(a) == set(b)
    assert_same(a, b)


@needs_numba
def test_generic_numba_kernel_equals_numpy(monkeypatch):
    # Layouts too large for the written-out kernel run the generic loop kernel.
    from vbictl import _engine_numba

    P = synthetic_problem(5, 2, 2, per_member_profile=True, seed=3)
    monkeypatch.setattr(_engine_numba, "SPECIAL_MAX_TERMS", 0)
    assert_same(_engine.run(P, record="summary", backend="numpy"),
                _engine.run(P, record="summary", backend="numba"))


@needs_numba
def test_written_out_kernel_with_one_lane_equals_four():
    from vbictl import _engine_numba

    P = synthetic_problem(6, 1, 1, seed=4)
    assert_same(_engine_numba.run_special(P, None, lanes=1),
                _engine_numba.run_special(P, None, lanes=4))


@needs_numba
def test_crossing_response_backends_agree(coupled_case):
    bridge, veh, profile, v, start = coupled_case
    a = vb.crossing_response(bridge, veh, profile, v, bridge_start=start, backend="numpy")
    b = vb.crossing_response(bridge, veh, profile, v, bridge_start=start, backend="numba")
    for out_a, out_b in zip(a.y, b.y):  # each output against its own peak
        assert np.max(np.abs(out_a - out_b)) <= 1e-12 * np.max(np.abs(out_a))
    for state_a, state_b in zip(a.x, b.x):
        assert np.max(np.abs(state_a - state_b)) <= 1e-12 * np.max(np.abs(state_a))


# -- batch sizes, chunks, record modes -----------------------------------------------------------


def _member(P, idx):
    """The sub-problem of members ``idx`` (a slice or index array)."""
    fields = {f: getattr(P, f) for f in P.__dataclass_fields__}
    per_member = P.r.shape[2] > 1
    for f in ("M", "C", "K", "speed", "vehicle", "accel", "W", "y0"):
        fields[f] = fields[f][idx]
    if per_member:
        fields["r"], fields["g"] = P.r[:, :, idx], P.g[:, :, idx]
    return _engine.EngineProblem(**fields)


@pytest.mark.parametrize("backend", BACKENDS)
def test_batch_of_n_equals_n_single_runs_and_chunks(backend):
    # a road per member, so that chunks must slice the members' tables too
    P = synthetic_problem(9, 3, 2, per_member_profile=True, seed=5)
    whole = _engine.run(P, record="summary", backend=backend)
    for i in range(9):
        one = _engine.run(_member(P, slice(i, i + 1)), record="summary", backend=backend)
        assert_same({k: whole[k][i:i + 1] for k in whole}, one)
    # chunking invariance: any split of the batch gives the same members' results
    for cut in ([0, 4, 9], [0, 1, 2, 7, 9]):
        parts = [_engine.run(_member(P, slice(a, b)), record="summary", backend=backend)
                 for a, b in itertools.pairwise(cut)]
        joined = {k: np.concatenate([p[k] for p in parts]) for k in whole}
        assert_same(whole, joined)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("record", ["full", "summary"])
def test_the_engine_never_writes_into_its_problem(backend, record):
    # One member, one lane: the batch-last view of y0 is contiguous, and the kernels once
    # wrote the final state into it -- a second run of the problem started elsewhere.
    P = synthetic_problem(1, 3, 2, seed=9)
    before = {f: np.array(getattr(P, f), copy=True) for f in P.__dataclass_fields__}
    first = _engine.run(P, record=record, backend=backend)
    for f, value in before.items():
        assert np.array_equal(getattr(P, f), value), f
    assert_same(first, _engine.run(P, record=record, backend=backend), rtol=0.0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_summary_is_the_extremes_of_the_full_record(backend):
    P = synthetic_problem(5, 3, 2, per_member_profile=True, seed=6)
    S = P.h.size
    window = np.arange(S + 1) % 3 == 0
    full = _engine.run(P, record="full", backend=backend)
    summ = _engine.run(P, record="summary", window=window, backend=backend)
    n = P.M.shape[1]
    w = full["y"][..., :n] @ P.phi_out.T  # (S+1, B, n_out)
    contact = P.W - full["f"]
    expected = {"w_max": w.max(0), "w_min": w.min(0),
                "w_max_window": w[window].max(0), "w_min_window": w[window].min(0),
                "contact_max": contact.max(0), "contact_min": contact.min(0),
                "accel_abs_max": np.abs(full["accel"]).max(0), "final_state": full["y"][-1]}
    # left limits at nodes 1..S: the step's end tables at the node's state
    left = [_engine._stage(P, full["y"][k + 1], 2, k) for k in range(S)]
    contact_left = np.array([P.W - f for _, _, f in left])
    accel_left = np.array([np.einsum("bij,bj->bi", P.accel, u) for _, u, _ in left])
    expected.update(contact_left_max=contact_left.max(0), contact_left_min=contact_left.min(0),
                    accel_left_abs_max=np.abs(accel_left).max(0))
    assert set(summ) == set(SUMMARY_KEYS)
    assert_same(expected, summ)


def test_numpy_engine_is_deterministic_and_batch_size_one_works():
    P = synthetic_problem(1, 1, 1, seed=7)
    assert_same(_engine.run(P, record="summary", backend="numpy"),
                _engine.run(P, record="summary", backend="numpy"), rtol=0.0)


# -- backend selection -----------------------------------------------------------------------


def test_bad_backend_and_record_are_refused():
    P = synthetic_problem(1, 1, 1, S=10)
    with pytest.raises(ValueError, match="backend must be one of 'auto', 'numpy', 'numba'"):
        _engine.run(P, backend="cuda")
    with pytest.raises(ValueError, match="record must be"):
        _engine.run(P, record="some")


def test_public_functions_pass_backend_through():
    bridge = vb.SimplySupportedBeam.from_frequency(20.0, 4.0, mass=5e4)
    with pytest.raises(ValueError, match="backend"):
        vb.crossing_response(bridge, vb.MovingForce(1e4), speed=20.0, backend="gpu")
    with pytest.raises(ValueError, match="backend"):
        vb.batch_crossings(bridge, vb.MovingForce(1e4), speeds=[20.0, 25.0], backend="gpu")


def test_auto_falls_back_to_numpy_without_numba(monkeypatch):
    monkeypatch.setattr(_backend, "_NUMBA", False)
    assert _engine.resolve_backend("auto") == "numpy"
    with pytest.raises(ImportError, match=r"vbictl\[fast\]"):
        _engine.resolve_backend("numba")


@needs_numba
def test_auto_prefers_numba():
    assert _engine.resolve_backend("auto") == "numba"


@needs_numba
def test_kernel_cache_falls_back_to_memory(monkeypatch, tmp_path):
    # An unwritable cache directory compiles the kernel in memory instead of failing.
    from vbictl import _engine_numba

    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("VBICTL_CACHE_DIR", str(blocker / "sub"))
    monkeypatch.setattr(_engine_numba, "_SPECIAL", {})
    P = synthetic_problem(2, 1, 1, S=20, seed=8)
    assert_same(_engine_numba.run_special(P, None, lanes=1),
                _engine.run(P, record="summary", backend="numpy"))


# -- which compiled kernel runs (backend="auto") ---------------------------------------------


@pytest.fixture
def fresh_choice(monkeypatch):
    """run_auto with no cost remembered and background compilation off; returns the specs it
    asked to have compiled in the background."""
    from vbictl import _engine_numba, _jit

    monkeypatch.setattr(_engine_numba, "_LOST", {})
    asked = []
    monkeypatch.setattr(_jit, "compile_in_background", lambda spec: asked.append(spec))
    return asked


@needs_numba
def test_auto_runs_numpy_while_no_kernel_is_compiled(monkeypatch, fresh_choice):
    from vbictl import _jit

    monkeypatch.setattr(_jit, "ready", lambda dispatcher, sig: False)
    P = synthetic_problem(3, 1, 1, S=50, seed=9)
    out = _engine.run(P, record="summary", backend="auto")
    assert_same(out, _engine.run(P, record="summary", backend="numpy"), rtol=0.0)
    assert [spec["kernel"] for spec in fresh_choice] == ["special"]


@needs_numba
def test_auto_runs_the_generic_kernel_while_the_generated_one_is_not_ready(monkeypatch,
                                                                           fresh_choice):
    from vbictl import _engine_numba, _jit

    P = synthetic_problem(4, 2, 1, S=60, seed=10)
    expected = _engine_numba.run_kernel(P, False, None)
    monkeypatch.setattr(_jit, "ready", lambda dispatcher, sig: dispatcher is _engine_numba._kernel)
    out = _engine.run(P, record="summary", backend="auto")
    assert_same(out, expected, rtol=0.0)
    assert_same(out, _engine.run(P, record="summary", backend="numpy"))
    assert [spec["kernel"] for spec in fresh_choice] == ["special"]


@needs_numba
def test_auto_compiles_here_once_the_fallback_has_cost_as_much(monkeypatch, fresh_choice):
    # ski rental: with a compile estimated to cost nothing, the first call already pays for it
    from vbictl import _engine_numba, _jit

    monkeypatch.setattr(_jit, "ready", lambda dispatcher, sig: False)
    monkeypatch.setattr(_engine_numba, "_special_compile_cost", lambda key: 0.0)
    P = synthetic_problem(5, 1, 1, S=50, seed=11)
    out = _engine.run(P, record="summary", backend="auto")
    assert_same(out, _engine_numba.run_special(P, None), rtol=0.0)
    assert fresh_choice == [] and _engine_numba._LOST == {}


@needs_numba
def test_auto_uses_a_compiled_kernel_from_the_first_call(fresh_choice):
    from vbictl import _engine_numba

    P = synthetic_problem(4, 1, 1, S=50, seed=12)
    expected = _engine_numba.run_special(P, None)  # compiled (or loaded) now
    assert_same(_engine.run(P, record="summary", backend="auto"), expected, rtol=0.0)
    assert fresh_choice == []


@needs_numba
def test_background_compiler_builds_the_spec_once_and_unlocks(monkeypatch, tmp_path):
    import json
    import sys

    from vbictl import _jit

    (tmp_path / "slow_kernels.py").write_text(
        "import pathlib, time\n"
        "def compile_spec(spec):\n"
        "    time.sleep(1.0)\n"
        "    pathlib.Path(spec['out']).write_text('compiled')\n")
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))
    monkeypatch.setenv("VBICTL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("VBICTL_BACKGROUND_COMPILE", "1")
    monkeypatch.setattr(_jit, "_CHILDREN", {})
    spec = {"module": "slow_kernels", "out": str(tmp_path / "marker")}
    assert _jit.compile_in_background(spec)
    assert _jit.compile_in_background(spec)  # already at work: no second compiler
    assert len(_jit._CHILDREN) == 1 and _jit.compiling(spec)
    _jit.wait(spec, timeout=60.0)
    assert not _jit.compiling(spec)
    assert (tmp_path / "marker").read_text() == "compiled"
    assert not list((tmp_path / "cache").glob("*.lock"))
    log = [json.loads(line) for line in (tmp_path / "cache" / _jit.LOG_NAME).read_text()
           .splitlines()]
    assert [(r["spec"], r["ok"]) for r in log] == [(spec, True)]
    assert sys.modules.get("slow_kernels") is None  # built in the child, not here


@needs_numba
def test_background_compiler_can_be_turned_off(monkeypatch, tmp_path):
    from vbictl import _jit

    monkeypatch.setenv("VBICTL_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("VBICTL_BACKGROUND_COMPILE", "0")
    assert not _jit.compile_in_background({"module": "vbictl._engine_numba",
                                           "kernel": "generic"})
    assert not list(tmp_path.iterdir())


@needs_numba
def test_warmup_fills_the_cache_a_later_process_runs_from(tmp_path):
    # In fresh processes with an empty cache: warm up one batch layout, then a batch of it
    # finds its kernel compiled before the first call (loaded, not compiled, and not numpy).
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "VBICTL_CACHE_DIR": str(tmp_path),
           "VBICTL_BACKGROUND_COMPILE": "0"}
    warm = ("from vbictl import _crossing, _engine_numba as e, _jit\n"
            "assert _crossing._compiled_fill('auto') is None  # not compiled: numpy fills\n"
            "specs = [s for s in e.common_specs()\n"
            "         if s[0] == 'batch: 1 mode, SprungMass, shared profile']\n"
            "e.common_specs = lambda: specs\n"
            "rows = _jit.warmup(show_progress=False)\n"
            "tables = 'studies: road tables of a profile per member'\n"
            "phases = 'ISO 8608 profiles: harmonic coefficients'\n"
            "assert [r['kernel'] for r in rows] == [specs[0][0], tables, phases], rows\n")
    subprocess.run([sys.executable, "-c", warm], env=env, check=True)
    use = ("import numpy as np, vbictl as vb\n"
           "from vbictl import _engine_numba as e\n"
           "seen = []\n"
           "def spy(P, full, window):\n"
           "    best = e._candidates(P, full, window)[0]\n"
           "    seen.append((best.spec['kernel'], best.ready()))\n"
           "    return best.run()\n"
           "e.run_auto = spy\n"
           "bridge = vb.SimplySupportedBeam.from_frequency(25.0, 4.0, mass=5e4)\n"
           "truck = vb.SprungMass.from_frequency(8e3, 3.0, 0.1)\n"
           "vb.batch_crossings(bridge, truck, speeds=[15.0, 20.0])\n"
           "assert seen == [('special', True)], seen\n"
           # the studies' road tables: compiled too, so "auto" fills them compiled
           "from vbictl import _crossing, _jit, _tables_numba\n"
           "assert _jit.ready(_tables_numba.fill,\n"
           "                  _jit.signature(_tables_numba.fill, _tables_numba.dummy_args()))\n"
           "assert _crossing._compiled_fill('auto') is _tables_numba.fill\n"
           "assert _crossing._compiled_fill('auto', shifted=True) is _tables_numba.fill_shifted\n")
    subprocess.run([sys.executable, "-c", use], env=env, check=True)


@needs_numba
def test_generic_kernel_reads_only_the_columns_some_member_uses():
    from vbictl import _engine_numba

    a = np.zeros((3, 2, 4))
    a[0, 0, 1] = a[2, 0, 3] = a[1, 1, 0] = 1.0
    ptr, col = _engine_numba._nonzero_columns(a)
    assert ptr.tolist() == [0, 2, 3] and col.tolist() == [1, 3, 0]
