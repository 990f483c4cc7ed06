"""Every vbictl benchmark in one run, printed as one table.

Each row times vbictl and a baseline in this same process and prints the ratio and the
accuracy; the target set for it is beside it. Times are the best of a few repeats (the
machine is usually shared, so the best is the least disturbed run); the batch rows also
give CPU time, which another process's load affects less.

Rows
----
startup   ``import vbictl`` and ``vbictl --help`` in fresh interpreters against ``import
          control`` (``benchmarks/bench_startup.py``).
coldstart CPU seconds of the first ``crossing_response`` (the notes' crossing) and the
          first ``batch_crossings`` (64 speeds) in a fresh process with an empty numba
          cache (a new installation, a new layout), against compiling the kernel before
          the call (``backend="numba"``, what every first call cost before); then the
          same first calls in a new process once the background compiler has filled the
          cache. Import time is not counted.
crossing  one crossing (the notes' 140 ft bridge and test truck over an ISO 8608 class B
          profile sampled every inch -- every foot with ``--quick`` -- 100 ft approach;
          python-control takes minutes on the inch profile): ``crossing_response`` against
          python-control's ``input_output_response`` on :func:`vbictl.interconnect`
          (``method="reference"``, DOP853 at rtol 1e-8); both are checked against a
          tight reference (DOP853 at rtol 1e-11 restarted at every profile sample).
batch     10,000 parameter sets (bridge frequency and mass, vehicle mass and frequency
          drawn at random), 1 mode + sprung mass, ~5,000 steps per crossing, summary
          only: crossings per second of the engine on one core against a per-crossing
          numpy loop and against the numpy backend batched; peaks against the tight
          reference for a few members.
scaling   1, 2, 5, 10 modes x 1, 2, 4 vehicles (1024 members x 2000 steps, smooth road):
          engine time per member-step, and that
          time divided by states x vehicles relative to the smallest case.
wide      30 modes x 1 vehicle and 10 modes x 8 vehicles (modes capped at 100 Hz; 512
          members x 5,000 steps, ``--quick`` 256 x 2,000, smooth road, summary):
          crossings per second of 5,000 steps on one core, against the numpy engine
          on 16 of the members (ratio and agreement) and against the flops a
          member-step needs (counted from the layout: the coupling terms of the axles
          on the span, the vehicle matrices' non-zeros, the modal equations and the RK4
          sums) at one core's peak (two 4-wide FMA units, 16 flops a cycle, at the
          clock /proc/cpuinfo reports): the fraction of peak reached.
iri       ``vbictl.iri`` samples per second (the whole call) against ``numpy.copy`` of the
          same array, on a 10-mile track (2 MB: a copy runs from the CPU's cache) and a
          100-mile one (``--quick``: 10 miles only), with the difference from the numpy
          backend.
studies   ``monte_carlo`` of the notes' truck and 140 ft bridge over ISO 8608 profiles of a
          given IRI, a new realisation per sample (2,048 samples; ``--quick`` 512), CPU
          time per crossing end to end against the engine alone on the same batches;
          the same over offsets of one road (the notes' "profile position" study, no
          synthesis); and a sweep on one road.
memory    peak resident memory of a 10^6-crossing summary-only run in chunks of 10^4
          (a child process, so earlier rows do not count).
dask      ``vbictl.sweep`` of 32,768 cells on a 2-worker dask ``LocalCluster`` against 1
          worker, and against the same sweep in process (the three alternated).
modal     a ModalBridge of 30 modes (1 to 100 Hz) on 2 paths, a deck's: half the members
          on each path (one batch per path, as vehicles on one path share its shapes),
          ~5,000 steps per crossing, summary only: crossings per second on one core, end
          to end and in the engine (the CPU time outside it per crossing); a member
          against its single crossing.
remedies  machine-cuttable grinding (warm-started HiGHS against linprog restarts) and the
          bridge-aware grind of the ``vbictl assess --example`` stretch, with its LP size
          (``benchmarks/bench_remedies.py``).

Run: ``python benchmarks/run_all.py`` (about 9 minutes on 2 shared cores, 4 of them the
python-control crossing and 2 the cold starts, which compile in fresh caches; plus ~3
minutes the first time, when numba compiles and caches the kernels) or ``--quick`` (4-5
minutes: a coarser crossing profile, fewer members and repeats, 10^5 crossings for
memory). ``--only batch,iri`` runs some rows.
"""

from __future__ import annotations

import argparse
import inspect
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

import control as ct
import numpy as np

import vbictl as vb
from vbictl import _engine, examples
from vbictl.units import inch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from _reference import solve_crossing_models as beam_reference
from bench_remedies import bench_remedies  # noqa: F401  (the "remedies" row)
from bench_startup import bench_startup  # noqa: F401  (the "startup" row)

# (the tests' independent solver: DOP853 restarted at every breakpoint)

ROWS = ("startup", "coldstart", "crossing", "batch", "scaling", "modal", "wide", "iri",
        "studies", "memory", "dask", "remedies")


# --------------------------------------------------------------------------- helpers
def row(name, baseline, vbictl, ratio, accuracy, target, met):
    """One line of the table (``met``: True, False or None for no target)."""
    return {"name": name, "baseline": baseline, "vbictl": vbictl, "ratio": ratio,
            "accuracy": accuracy, "target": target, "met": met}


def timed(fn, repeat=3):
    """Best wall time and best CPU time of ``repeat`` calls, and the last result."""
    wall = cpu = np.inf
    out = None
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu, out


def alternated(*fns, rounds=5):
    """Best CPU time of each of ``fns`` run in turn ``rounds`` times: they share the
    machine's moments (on a shared host one core's speed drifted 1.7x within minutes, and
    a study's first run after many objects were made also pays Python's full garbage
    collection, ~0.2 s once)."""
    times = [[] for _ in fns]
    for _ in range(rounds):
        for fn, t in zip(fns, times):
            t.append(timed(fn, repeat=1)[1])
    return tuple(min(t) for t in times)


def capture_problem(fn):
    """Run ``fn`` and return the EngineProblem (and run keywords) it handed the engine."""
    seen = {}
    original = _engine.run

    def spy(problem, **kwargs):
        seen["problem"], seen["kwargs"] = problem, kwargs
        return original(problem, **kwargs)

    _engine.run = spy
    try:
        result = fn()
    finally:
        _engine.run = original
    return seen["problem"], seen["kwargs"], result


def members(problem, idx):
    """The sub-problem of the members ``idx``."""
    fields = {f: getattr(problem, f) for f in problem.__dataclass_fields__}
    for f in ("M", "C", "K", "speed", "vehicle", "accel", "W", "y0"):
        fields[f] = fields[f][idx]
    if problem.r.shape[2] > 1:
        fields["r"], fields["g"] = problem.r[:, :, idx], problem.g[:, :, idx]
    return _engine.EngineProblem(**fields)


def machine() -> str:
    try:
        import numba
        nb = numba.__version__
    except ImportError:
        nb = "not installed"
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (f"machine: {cpu}, {os.cpu_count()} cores (load {load:.1f}); python "
            f"{platform.python_version()}, numpy {np.__version__}, numba {nb}, "
            f"control {ct.__version__}, vbictl engine backend "
            f"{_engine.resolve_backend('auto')}")


# --------------------------------------------------------------------------- rows
def bench_crossing(quick):
    bridge, truck = examples.notes_bridge_140ft(), examples.notes_test_truck()
    v, start = examples.NOTES_SPEED, examples.NOTES_APPROACH
    # --quick: samples every foot, so the python-control run takes seconds, not minutes
    dx = 12 * inch if quick else 1 * inch
    profile = vb.iso8608_profile(start + bridge.length + 1.0, dx, road_class="B", seed=1)

    def fast(dt=None):
        return vb.crossing_response(bridge, truck, profile, v, bridge_start=start, dt=dt)

    dt_fine = vb.time_step_limit(bridge, truck, v) * 8 / 200
    fast()  # compile/caches warm
    t_fast, _, res_fast = timed(fast, repeat=5 if quick else 10)
    t_fine, _, res_fine = timed(lambda: fast(dt_fine), repeat=5 if quick else 10)
    t_ref, _, res_ref = timed(lambda: vb.crossing_response(
        bridge, truck, profile, v, bridge_start=start, method="reference",
        solve_ivp_kwargs={"rtol": 1e-8, "atol": 1e-12}), repeat=1)
    rows = []
    # the tight reference on each grid (the python-control run shares the default grid)
    w0 = time.perf_counter()
    tight = {g: beam_reference(bridge, truck, profile, v, start, r.time)["w_mid"]
             for g, r in (("default", res_fast), ("fine", res_fine))}
    t_tight = time.perf_counter() - w0
    peak = np.max(np.abs(tight["default"]))
    err_ref = np.max(np.abs(res_ref.displacement - tight["default"])) / peak
    for name, t, res, grid in (("default dt (50/period)", t_fast, res_fast, "default"),
                               ("dt for 200/period", t_fine, res_fine, "fine")):
        err = np.max(np.abs(res.displacement - tight[grid])) / peak
        rows.append(row(
            name=f"crossing: {res.time.size - 1} steps, {name}",
            baseline=f"input_output_response {t_ref:.3f} s", vbictl=f"{t * 1e3:.2f} ms",
            ratio=t_ref / t, accuracy=f"w err {err:.1e} (ref {err_ref:.1e})",
            target=">= 1000x at equal or better accuracy",
            met=t_ref / t >= 1000 and err <= err_ref))
    print(f"  crossing: tight reference (DOP853 rtol 1e-11, restarted at each of "
          f"{len(profile)} samples) took {t_tight / 2:.1f} s per grid", file=sys.stderr)
    return rows


def coldstart_child(what, backend):
    """One first call in this fresh process: print its CPU seconds (import excluded)."""
    bridge, truck = examples.notes_bridge_140ft(), examples.notes_test_truck()
    v, start = examples.NOTES_SPEED, examples.NOTES_APPROACH
    profile = vb.iso8608_profile(start + bridge.length + 1.0, 12 * inch, road_class="B",
                                 seed=1)
    c0 = time.process_time()
    if what == "crossing":
        vb.crossing_response(bridge, truck, profile, v, bridge_start=start, backend=backend)
    else:
        vb.batch_crossings(bridge, truck, profile, v * np.linspace(0.5, 1.5, 64),
                           bridge_start=start, backend=backend)
    print(f"{time.process_time() - c0:.3f}")


def bench_coldstart(quick):
    import tempfile

    def first_call(what, backend, cache, **env):
        env = {**os.environ, "NUMBA_CACHE_DIR": cache, "VBICTL_CACHE_DIR": cache, **env}
        cmd = [sys.executable, __file__, "--coldstart-child", what, backend]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True, env=env)
        return float(out.stdout.split()[-1])

    rows = []
    with tempfile.TemporaryDirectory() as root:
        for what in ("crossing", "batch"):
            cold_dir, before_dir = (tempfile.mkdtemp(dir=root) for _ in range(2))
            cold = first_call(what, "auto", cold_dir)
            before = first_call(what, "numba", before_dir, VBICTL_BACKGROUND_COMPILE="0")
            # the background compiler of the cold run: wait until it has left the cache
            deadline = time.monotonic() + 300
            while list(Path(cold_dir).glob("*.lock")) and time.monotonic() < deadline:
                time.sleep(1.0)
            warm = first_call(what, "auto", cold_dir)
            log = Path(cold_dir) / "background-compiles.log"
            compiled = log.read_text().splitlines() if log.exists() else []
            call = "crossing_response" if what == "crossing" else "batch_crossings (64)"
            rows.append(row(
                name=f"coldstart: first {call}",
                baseline=f"compile first {before:.2f} s CPU", vbictl=f"cold {cold:.2f} s CPU",
                ratio=before / cold, accuracy=f"warm cache {warm:.2f} s CPU; "
                                              f"{len(compiled)} kernel(s) compiled behind",
                target="<= 2 s CPU, cold", met=cold <= 2.0))
    return rows


def batch_problem(B, seed=0, steps=5000):
    """Capture the engine problem of a B-member batch (and the models, for references)."""
    rng = np.random.default_rng(seed)
    L, start, v = 30.0, 10.0, 20.0
    bridges = [vb.SimplySupportedBeam.from_frequency(L, f, mass=m, damping_ratio=0.02)
               for f, m in zip(rng.uniform(2.0, 6.0, B), rng.uniform(5e4, 2e5, B))]
    vehicles = [vb.SprungMass.from_frequency(m, f, 0.1)
                for m, f in zip(rng.uniform(5e3, 3e4, B), rng.uniform(1.5, 4.0, B))]
    profile = vb.iso8608_profile(L + start + 1.0, 0.5, road_class="A", seed=seed)
    dt = (L + start) / v / steps
    w0, c0 = time.perf_counter(), time.process_time()
    problem, kwargs, result = capture_problem(lambda: vb.batch_crossings(
        bridges, vehicles, profile, v, bridge_start=start, dt=dt))
    setup = (time.perf_counter() - w0, time.process_time() - c0)
    return problem, kwargs, result, (bridges, vehicles, profile, v, start, dt), setup


def bench_batch(quick):
    B = 2000 if quick else 10000
    batch_problem(16)  # load the kernel from numba's disk cache: not part of the set-up
    problem, kwargs, result, models, _ = batch_problem(B)
    bridges, vehicles, profile, v, start, dt = models
    _, c_total, _ = timed(lambda: vb.batch_crossings(bridges, vehicles, profile, v,
                                                     bridge_start=start, dt=dt), repeat=2)
    S = problem.h.size
    record = {"record": "summary", "window": kwargs.get("window")}
    backend = _engine.resolve_backend("auto")
    t_eng, c_eng, _ = timed(lambda: _engine.run(problem, backend=backend, **record),
                            repeat=2 if quick else 3)
    # numpy backend batched, on a slice (it is slower), scaled per crossing
    nb = 500 if quick else 2000
    _, c_np, _ = timed(lambda: _engine.run(members(problem, slice(0, nb)), backend="numpy",
                                              **record), repeat=1)
    # per-crossing numpy loop: the numpy engine on one member at a time
    n1 = 3
    _, c_one, _ = timed(lambda: [_engine.run(members(problem, slice(i, i + 1)),
                                                 backend="numpy", **record)
                                     for i in range(n1)], repeat=1)
    rate = B / c_eng
    rate_np, rate_one = nb / c_np, n1 / c_one
    # accuracy: peaks of a few members against the tight reference at the batch's nodes
    # (one speed and one dt: the grid of a single crossing with that dt). Node values
    # are one-sided limits where the profile slope jumps, defined alike in both.
    errs = []
    for i in range(2 if quick else 5):
        t_eval = vb.crossing_response(bridges[i], vehicles[i], profile, v, bridge_start=start,
                                      dt=dt).time
        ref = beam_reference(bridges[i], vehicles[i], profile, v, start, t_eval)
        errs.append(abs(result["max_displacement"][i] / np.max(np.abs(ref["w_mid"])) - 1))
        # the batch's extremes count both sides of every node (left limits too)
        ref_contact = np.maximum(ref["contact"], ref["contact_left"])
        errs.append(abs(result["max_contact_force"][i] / np.max(ref_contact) - 1))
    acc = f"peaks {max(errs):.1e} rel."
    name = f"batch: {B} x {S} steps, 1 mode + sprung mass"
    return [
        row(name=name + f" ({backend}, engine)", baseline=f"numpy loop {rate_one:.0f}/s",
             vbictl=f"{rate:.0f}/s (wall {B / t_eng:.0f}/s)", ratio=rate / rate_one,
             accuracy=acc, target=">= 10,000 crossings/s, 1e-4",
             met=rate >= 1e4 and max(errs) <= 1e-4),
        row(name="  same vs numpy backend batched", baseline=f"numpy batched {rate_np:.0f}/s",
             vbictl=f"{rate:.0f}/s", ratio=rate / rate_np, accuracy="", target="", met=None),
        row(name="  batch_crossings end to end (set-up incl.)",
             baseline=f"numpy loop {rate_one:.0f}/s", vbictl=f"{B / c_total:.0f}/s",
             ratio=B / c_total / rate_one, accuracy=f"set-up {c_total - c_eng:.1f} s CPU",
             target="", met=None),
    ]


def modal_deck(n_modes=30, n_stations=81, L=30.48):
    """A ModalBridge like a grillage's: n_modes modes from 4 to ~100 Hz on 2 paths, the
    second seeing every other mode reversed and weaker (torsion seen off the axis)."""
    s = np.linspace(0.0, L, n_stations)
    j = np.arange(1, n_modes + 1)
    k = (j + 1) // 2  # bending and torsional modes in pairs of the same half-waves
    shapes = np.sin(np.pi * np.outer(s, k) / L)
    across = np.where(j % 2, 1.0, -0.6)
    f = 4.0 * k**2 * np.where(j % 2, 1.0, 1.2) ** 0.5
    f = np.minimum(f, 100.0 * j / n_modes + 4.0)  # a deck's dense spectrum, not a beam's
    return vb.ModalBridge(np.sort(f), s, np.stack([shapes, shapes * across]),
                          modal_mass=np.full(n_modes, 1.2e5), damping_ratio=0.02,
                          paths=["path 1", "path 2"],
                          response_points={"girder 1": np.ones(n_modes) * 0.9,
                                           "girder 2": across * 0.8})


def bench_modal(quick):
    B = 500 if quick else 2000
    deck = modal_deck()
    rng = np.random.default_rng(3)
    vehicles = [vb.SprungMass.from_frequency(m, f, 0.1)
                for m, f in zip(rng.uniform(5e3, 3e4, B), rng.uniform(1.5, 4.0, B))]
    start, v, steps = 10.0, 20.0, 5000
    profile = vb.iso8608_profile(deck.length + start + 1.0, 0.5, road_class="A", seed=3)
    dt = (deck.length + start) / v / steps
    halves = [(deck.on_path(p), vehicles[k::2]) for k, p in enumerate(deck.paths)]

    def run():
        return [vb.batch_crossings(b, vs, profile, v, bridge_start=start, dt=dt)
                for b, vs in halves]

    vb.batch_crossings(halves[0][0], vehicles[:4], profile, v, bridge_start=start, dt=dt)
    _, c_total, results = timed(run, repeat=1 if quick else 2)
    problem, kwargs, _ = capture_problem(lambda: vb.batch_crossings(
        halves[1][0], halves[1][1], profile, v, bridge_start=start, dt=dt))
    backend = _engine.resolve_backend("auto")
    _, c_eng, _ = timed(lambda: _engine.run(problem, backend=backend, record="summary",
                                            window=kwargs.get("window")), repeat=2)
    one = vb.crossing_response(halves[1][0], halves[1][1][0], profile, v, bridge_start=start,
                               dt=dt)
    peaks = np.max(np.abs(one.displacement), axis=0)  # per output point
    err = np.max(np.abs(np.atleast_1d(results[1]["max_displacement"][0]) / peaks - 1))
    rate = B / c_total
    rate_eng = len(halves[1][1]) / c_eng
    setup = (1.0 / rate - 1.0 / rate_eng) * 1e3  # CPU ms per crossing outside the engine
    return [row(name=f"modal: {B} x {problem.h.size} steps, 30 modes, 2 paths ({backend})",
                baseline=f"outside the engine {setup:.2f} ms/crossing",
                vbictl=f"{rate:.0f}/s (engine {rate_eng:.0f}/s)",
                ratio=float("nan"), accuracy=f"member vs single {err:.0e}",
                target=">= 1,000 crossings/s/core", met=rate >= 1000)]


def group_problem(B, n_modes, n_vehicles, steps=2000, seed=0, f_max=None):
    """A B-member problem: n_modes simply supported modes, n_vehicles sprung masses 8 m
    apart (block-diagonal vehicle model), smooth road, one speed. ``f_max``: modal
    frequencies capped there (a deck's dense spectrum, as :func:`modal_deck`; a beam's
    30th mode, 2,700 Hz, would make 5,000 steps unstable)."""
    rng = np.random.default_rng(seed)
    L, v = 40.0, 20.0
    offsets = 8.0 * np.arange(n_vehicles)
    x = np.linspace(0.0, L + offsets[-1], steps + 1)
    h = np.diff(x)
    xs = np.stack([x[:-1] + 1e-9 * h, x[:-1] + 0.5 * h, x[1:] - 1e-9 * h])
    bridge = vb.SimplySupportedBeam.from_frequency(L, 3.0, mass=2e5, n_modes=n_modes)
    s = xs[..., None] - offsets
    phi, dphi = bridge.mode_shapes(s), bridge.mode_slopes(s)
    na, nv = n_vehicles, 2 * n_vehicles
    models = [vb.SprungMass.from_frequency(m, f, 0.1).linear_model()
              for m, f in zip(rng.uniform(5e3, 3e4, B * na), rng.uniform(1.5, 4.0, B * na))]
    blocks = [_engine.vehicle_block(lm) for lm in models]
    W = np.array([lm.static_load[0] for lm in models]).reshape(B, na)
    vehicle = np.zeros((B, nv + na, nv + 2 * na))
    accel = np.zeros((B, na, nv + 2 * na))
    for b in range(B):
        for i in range(na):
            blk, acc = blocks[b * na + i]
            cols = [2 * i, 2 * i + 1, nv + i, nv + na + i]
            rows = [2 * i, 2 * i + 1, nv + i]
            vehicle[b][np.ix_(rows, cols)] = blk
            accel[b][np.ix_([i], cols)] = acc
    scale = rng.uniform(0.8, 1.25, (B, 1))
    zeros = np.zeros((3, steps, 1, na))
    K = bridge.modal_stiffness
    if f_max is not None:
        K = np.minimum(K, bridge.modal_mass * (2 * np.pi * f_max) ** 2)
    return _engine.EngineProblem(
        h=h, phi=phi, dphi=dphi, r=zeros, g=zeros, phi_out=bridge.mode_shapes(np.array([L / 2])),
        M=bridge.modal_mass * scale, C=bridge.modal_damping * scale, K=K * scale,
        speed=np.full(B, v), vehicle=vehicle, accel=accel, W=W, y0=np.zeros((B, 2 * n_modes + nv)))


def bench_scaling(quick):
    modes = (1, 10) if quick else (1, 2, 5, 10)
    fleet = (1, 2) if quick else (1, 2, 4)
    B, steps = 1024, 2000  # ~0.1 s per timing at 1 mode: long enough to time
    backend = _engine.resolve_backend("auto")
    base = None
    lines = [(f"scaling ({backend}, {B} members x {steps} steps, summary): "
              "ns per member-step; in brackets ns / (states x vehicles) relative to 1 mode, "
              "1 vehicle")]
    header = "  modes " + "".join(f"{f'{k} veh.':>22}" for k in fleet)
    lines.append(header)
    worst = 0.0
    for n in modes:
        cells = []
        for k in fleet:
            P = group_problem(B, n, k, steps)
            _engine.run(P, record="summary", backend=backend)  # compile (cached on disk)
            _, cpu, _ = timed(lambda P=P: _engine.run(P, record="summary", backend=backend),
                              repeat=3 if quick else 5)
            ns = cpu / (B * steps) * 1e9
            per = ns / ((2 * n + 2 * k) * k)
            base = per if base is None else base
            worst = max(worst, per / base)
            cells.append(f"{ns:10.1f} ({per / base:5.2f})")
        lines.append(f"  {n:>5} " + "".join(f"{c:>22}" for c in cells))
    summary = row(name=f"scaling: {max(modes)} modes x {max(fleet)} vehicles",
                  baseline="1 mode, 1 vehicle", vbictl="see below", ratio=float("nan"),
                  accuracy=f"max cost/(states x veh.) {worst:.2f}x of base",
                  target="no worse than linear (15 % noise)", met=worst <= 1.15)
    return [summary], lines


def member_step_flops(P) -> float:
    """Floating-point operations one member-step of a summary run needs: four evaluations
    of the derivative (the RK4 stages), the left limits at the end node (the contact
    kinematics and the road forces: the rest of that derivative is not needed), the RK4
    sums and two records."""
    n, na = P.M.shape[1], P.W.shape[1]
    nx = P.y0.shape[1]
    terms = float(np.mean(np.sum((P.phi != 0) | (P.dphi != 0), axis=(2, 3))))  # on the span
    nnz_v = int(np.sum(np.any(P.vehicle != 0, axis=0)))
    nnz_a = int(np.sum(np.any(P.accel != 0, axis=0)))
    # zc, zc_dot: 6 a term; modal force 3 a term; vehicle 2 a non-zero; M q'' + C q' + K q 5
    nnz_f = int(np.sum(np.any(P.vehicle[:, -na:] != 0, axis=0)))  # road-force rows
    deriv = 6 * terms + 3 * terms + 2 * nnz_v + 5 * n
    left = 6 * terms + 2 * nnz_f
    records = 2 * (2 * n * P.phi_out.shape[0] + 2 * nnz_a + 4 * na)
    return 4 * deriv + left + 12 * nx + records


def core_peak() -> float:
    """One core's double-precision peak (flops/s): 16 a cycle at the reported clock."""
    mhz = 2500.0
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("cpu MHz"):
                mhz = float(line.split(":", 1)[1])
                break
    except (OSError, ValueError):
        pass
    return 16 * mhz * 1e6


def bench_wide(quick):
    B, steps = (256, 2000) if quick else (512, 5000)
    backend = _engine.resolve_backend("auto")
    rows = []
    for n, k in ((30, 1), (10, 8)):
        # modes capped at 100 Hz, as a deck's: a beam's 30th mode would make 5,000 steps
        # unstable, and the run would time arithmetic on infinities
        P = group_problem(B, n, k, steps, f_max=100.0)
        _engine.run(P, record="summary", backend=backend)  # compile or load
        _, cpu, out = timed(lambda P=P: _engine.run(P, record="summary", backend=backend),
                            repeat=2 if quick else 3)
        nb = 16  # the numpy engine on a slice, scaled per member-step
        _, c_np, ref = timed(lambda P=P: _engine.run(members(P, slice(0, nb)), backend="numpy",
                                                     record="summary"), repeat=1)
        err = max(float(np.max(np.abs(out[key][:nb] - ref[key])) / np.max(np.abs(ref[key])))
                  for key in ("w_max", "contact_max", "final_state"))
        per = cpu / (B * steps)
        rate = 1.0 / (per * 5000)  # crossings of 5,000 steps per second
        limit = member_step_flops(P) / core_peak()
        rows.append(row(name=f"wide: {n} modes x {k} vehicle{'s' * (k > 1)}, 5,000 steps",
                        baseline=f"numpy {c_np / (nb * steps) * 1e9:.0f} ns/member-step",
                        vbictl=f"{per * 1e9:.0f} ns, {rate:.0f}/s",
                        ratio=c_np / nb / (cpu / B),
                        accuracy=f"peak {limit * 1e9:.0f} ns ({limit / per:.0%}); "
                                 f"vs numpy {err:.0e}",
                        target=">= 1,000 crossings/s/core", met=rate >= 1000))
    return rows


def bench_iri(quick):
    """IRI of 10- and 100-mile random-walk tracks at the shared ERD spacing, whole calls."""
    from vbictl.units import ft, mile

    dx = 0.2069167 * ft
    rng = np.random.default_rng(0)
    rows = []
    for miles in (10,) if quick else (10, 100):
        n = int(miles * mile / dx)
        profile = vb.Profile(np.cumsum(rng.normal(0.0, 2e-4, n)), dx)
        vb.iri(profile)  # compile or load the kernel
        t_copy, _, _ = timed(lambda: profile.elevation.copy(), repeat=30)
        t_iri, _, res = timed(lambda: vb.iri(profile), repeat=5 if quick else 9)
        ref = vb.iri(profile, backend="numpy")
        ratio = t_copy / t_iri
        rows.append(row(name=f"iri: {miles} mi, {n:,} samples, 1 track",
                        baseline=f"copy {n / t_copy:.2e}/s", vbictl=f"{n / t_iri:.2e}/s",
                        ratio=ratio,
                        accuracy=f"IRI {res.value:.4f} m/km, vs numpy backend "
                                 f"{abs(res.value - ref.value) / ref.value:.0e}",
                        target="within 2x of numpy copy", met=ratio >= 0.5))
    return rows


def bench_studies(quick):
    from vbictl import studies

    n = 512 if quick else 2048
    scenario = studies.Scenario(iri=120.0)
    studies.monte_carlo(8, scenario, seed=0)  # load the kernels
    problems = []
    original = _engine.run

    def spy(problem, **kwargs):
        problems.append((problem, kwargs))
        return original(problem, **kwargs)

    _engine.run = spy
    try:
        studies.monte_carlo(n, scenario, seed=1)  # the engine's problems, to rerun alone
    finally:
        _engine.run = original
    # the floor of the per-seed contract (each sample is iso8608_profile of its own seed
    # sequence): the engine plus the synthesis of the realisations -- their seeds' draws
    # as the study makes them, phases and FFTs -- timed in turn with the study and the engine
    from vbictl.profiles.iso8608 import _iso8608_profiles

    def synthesis():
        words = np.array([studies._seed_words(1, k, 2000) for k in range(n)])
        return _iso8608_profiles(scenario._length(scenario), scenario.profile_dx, words,
                                 [None] * n, gd0=1e-4, waviness=scenario.waviness)

    c_mc, c_eng, c_syn = alternated(lambda: studies.monte_carlo(n, scenario, seed=1),
                                    lambda: [original(p, **kw) for p, kw in problems],
                                    synthesis)
    steps = problems[0][0].h.size
    rows = [row(name=f"studies: monte_carlo {n} x {steps} steps, a profile each",
                baseline=f"engine alone {n / c_eng:.0f}/s", vbictl=f"{n / c_mc:.0f}/s",
                ratio=c_eng / c_mc,
                accuracy=f"end to end, CPU; engine + synthesis {n / (c_eng + c_syn):.0f}/s "
                         f"({(c_eng + c_syn) / c_mc:.2f}x)",
                target="within 1.3x of the engine", met=c_mc <= 1.3 * c_eng)]
    def against_engine(what, count, call):
        """A row: ``call`` end to end against the engine alone on its own problems."""
        problems.clear()
        _engine.run = spy
        try:
            call()  # the engine's problems, to rerun alone
        finally:
            _engine.run = original
        c_all, c_eng = alternated(call, lambda: [original(p, **kw) for p, kw in problems])
        return row(name=f"studies: {what.format(steps=problems[0][0].h.size)}",
                   baseline=f"engine alone {count / c_eng:.0f}/s", vbictl=f"{count / c_all:.0f}/s",
                   ratio=c_eng / c_all, accuracy=f"end to end, CPU ({c_all / c_eng:.2f}x)",
                   target="within 1.3x of the engine", met=c_all <= 1.3 * c_eng)

    # the notes' "profile position" study: one road, each sample shifted by a random whole
    # number of samples (vary="offset"): no synthesis, so the engine is the floor
    offsets = studies.Scenario(iri=120.0, max_offset=60.0)
    by_offset = {"vary": ("offset",), "offset_range": (0.0, 60.0)}
    studies.monte_carlo(8, offsets, seed=0, **by_offset)
    rows.append(against_engine(f"monte_carlo {n} x {{steps}} steps over offsets, one road", n,
                               lambda: studies.monte_carlo(n, offsets, seed=1, **by_offset)))
    # a sweep: bridge frequency x vehicle mass x speed on one realisation of the road
    side = 8 if quick else 16
    grid = {"bridge_frequency": np.linspace(2.0, 6.0, side),
            "vehicle_mass": np.linspace(5e3, 4e4, side), "speed": np.linspace(12.0, 30.0, 8)}
    cells = side * side * 8
    studies.sweep({k: v[:2] for k, v in grid.items()}, scenario, show_progress=False)
    rows.append(against_engine(f"sweep of {cells} cells x {{steps}} steps, one road", cells,
                               lambda: studies.sweep(grid, scenario, show_progress=False)))
    return rows


def memory_child(total, chunk, steps):
    """Run ``total`` summary-only crossings in chunks; print peak RSS (MiB)."""
    problem, kwargs, _, _, _ = batch_problem(chunk, steps=steps)
    rng = np.random.default_rng(1)
    keep = []
    backend = _engine.resolve_backend("auto")
    t0 = time.perf_counter()
    for _ in range(total // chunk):
        # new parameter sets for each chunk: scale the bridge and the vehicle
        s_b, s_v = rng.uniform(0.8, 1.25, (chunk, 1)), rng.uniform(0.8, 1.25, (chunk, 1, 1))
        P = members(problem, slice(None))
        P.M, P.C, P.K = problem.M * s_b, problem.C * s_b, problem.K * s_b * s_b
        P.vehicle = problem.vehicle * s_v
        out = _engine.run(P, record="summary", window=kwargs.get("window"), backend=backend)
        keep.append({k: v.astype(np.float32) if k != "final_state" else v
                     for k, v in out.items()})
    elapsed = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # Linux: kB
    print(f"{peak:.1f} {elapsed:.2f} {problem.h.size}")


def bench_memory(quick):
    total = 100_000 if quick else 1_000_000
    chunk, steps = 10_000, 500
    cmd = [sys.executable, __file__, "--memory-child", str(total), str(chunk), str(steps)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.split()
    peak, elapsed, S = float(out[-3]), float(out[-2]), int(out[-1])
    return [row(name=f"memory: {total:.0e} crossings in chunks of {chunk}, {S} steps each",
                 baseline="2 GB limit", vbictl=f"peak RSS {peak:.0f} MiB",
                 ratio=2048 / peak, accuracy=f"{total / elapsed:.0f} crossings/s",
                 target="< 2 GB", met=peak < 2048)]


def bench_dask(quick):
    sweep = getattr(vb, "sweep", None)
    name = "dask: sweep on 2 workers vs 1"
    if sweep is None or "client" not in inspect.signature(sweep).parameters:
        return [row(name=name, baseline="", vbictl="not available yet", ratio=float("nan"),
                     accuracy="", target=">= 1.7x", met=None)]
    from contextlib import ExitStack

    from dask.distributed import Client, LocalCluster

    # big enough that the scheduler's fixed costs (~0.1 s a sweep) do not decide the
    # ratio: about 3 s on one worker (32,768 crossings), 0.8 s with --quick
    n, speeds = (32, 4) if quick else (64, 8)
    grid = {"bridge_frequency": np.linspace(2.0, 6.0, n), "vehicle_mass": np.linspace(1e4, 4e4, n),
            "speed": np.linspace(15.0, 30.0, speeds)}
    cells = n * n * speeds
    times, results = {1: np.inf, 2: np.inf}, {}
    with ExitStack() as stack:
        clients = {}
        for workers in (1, 2):
            cluster = stack.enter_context(LocalCluster(n_workers=workers, threads_per_worker=1,
                                                       processes=True, dashboard_address=None))
            clients[workers] = stack.enter_context(Client(cluster))
            sweep({"speed": [20.0, 25.0]}, client=clients[workers])  # import, load kernels
        # alternate the three so that a burst of load on the shared machine hits all alike
        times[0] = np.inf
        for _ in range(2 if quick else 3):
            for workers, client in [(0, None), *clients.items()]:
                t, _, results[workers] = timed(lambda c=client: sweep(grid, client=c), repeat=1)
                times[workers] = min(times[workers], t)
    same = float(np.nanmax(np.abs(results[1]["daf"].values - results[2]["daf"].values)))
    ratio = times[1] / times[2]
    return [row(name=f"dask: sweep of {cells} cells, 2 workers vs 1",
                 baseline=f"1 worker {times[1]:.2f} s", vbictl=f"2 workers {times[2]:.2f} s",
                 ratio=ratio, accuracy=f"DAF diff {same:.0e}", target=">= 1.7x",
                 met=ratio >= 1.7),
            row(name="  same vs in-process (no dask)", baseline=f"in-process {times[0]:.2f} s",
                 vbictl=f"2 workers {times[2]:.2f} s", ratio=times[0] / times[2], accuracy="",
                 target="", met=None)]


# --------------------------------------------------------------------------- main
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer members and repeats")
    parser.add_argument("--only", default=",".join(ROWS), help="comma-separated rows")
    parser.add_argument("--memory-child", nargs=3, type=int, help=argparse.SUPPRESS)
    parser.add_argument("--coldstart-child", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.memory_child:
        memory_child(*args.memory_child)
        return
    if args.coldstart_child:
        coldstart_child(*args.coldstart_child)
        return
    only = args.only.split(",")
    unknown = set(only) - set(ROWS)
    if unknown:
        parser.error(f"unknown rows {sorted(unknown)}; choose from {', '.join(ROWS)}")
    print(machine())
    rows, notes = [], []
    t0 = time.perf_counter()
    for key in ROWS:
        if key not in only:
            continue
        out = globals()[f"bench_{key}"](args.quick)
        if isinstance(out, tuple):
            out, more = out
            notes += more
        rows += out
        print(f"  ... {key} done ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
    widths = (50, 34, 28, 9, 34, 38, 5)
    head = ("benchmark", "baseline", "vbictl", "ratio", "accuracy", "target", "met")
    print("| " + " | ".join(h.ljust(w) for h, w in zip(head, widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        ratio = "" if np.isnan(r["ratio"]) else f"{r['ratio']:.3g}x"
        met = {True: "yes", False: "no", None: ""}[r["met"]]
        cells = (r["name"], r["baseline"], r["vbictl"], ratio, r["accuracy"], r["target"], met)
        print("| " + " | ".join(str(c).ljust(w) for c, w in zip(cells, widths)) + " |")
    for line in notes:
        print(line)
    print(f"total {time.perf_counter() - t0:.0f} s; times are the best of repeats (shared "
          "machine); crossings/s use CPU time on one core")


if __name__ == "__main__":
    main()
