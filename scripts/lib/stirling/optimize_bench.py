"""scripts/bench's figures of the design optimiser (issue #24): steady-cycle evaluations per second
of OMEGA at 360 substeps through the Rust batch evaluator, in this process's evaluator (every
core, and one), through the Dask path on a local cluster of 2 single-threaded workers, and one
whole joint optimisation. Printed, never asserted (target: >= 50 000 a second in-process)."""

from __future__ import annotations

import time

import numpy as np

from .evaluator import DaskEvaluator, Evaluator, Spec

SPEC = Spec("omega", (), ("displacer.gap", "phase_shift", "regenerator.wire_diameter"),
            ("cycle.COP", "cycle.net_cooling_power"))


def _rows(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(100e-6, 200e-6, n), rng.uniform(1.3, 1.7, n), rng.uniform(20e-6, 40e-6, n)])


def _rate(evaluate, rows: np.ndarray, runs: int = 3) -> float:
    evaluate(rows[:100])  # warm: processes started, pages touched
    best = min(_timed(evaluate, rows) for _ in range(runs))
    return len(rows) / best


def _timed(evaluate, rows) -> float:
    t0 = time.perf_counter()
    evaluate(rows)
    return time.perf_counter() - t0


def run(out, points: int = 20000) -> None:
    import os

    rows = _rows(points)
    with Evaluator(SPEC) as f:
        out("optimize_evals_per_s_in_process", f"{_rate(f, rows):.0f} (OMEGA, 360 substeps, batches of {points} "
                                               f"to one local evaluator process, {os.cpu_count()} threads; "
                                               f"target >= 50000)")
        out("optimize_evals_per_s_in_process_batch_60", f"{_rate(f, rows[:60], runs=50):.0f} (one differential "
                                                        f"evolution generation of 4 variables)")
    with Evaluator(SPEC, threads=1) as f:
        rate = _rate(f, rows[:5000])
        out("optimize_us_per_evaluation_one_thread", f"{1e6 / rate:.1f}")
        one = min(_timed(f, rows[:1]) for _ in range(50))
        out("optimize_us_per_batch_of_one", f"{1e6 * one:.0f} (the pipe's round trip and one point)")
        cpu = f.cpu_seconds()
        f(rows)
        cpu = (f.cpu_seconds() - cpu) / len(rows)
        out("optimize_us_cpu_per_evaluation", f"{1e6 * cpu:.1f} (the evaluator's CPU time a point: on 2 idle cores "
                                             f"about {2 / cpu:.0f} a second; load average {os.getloadavg()[0]:.1f})")
    from dask.distributed import Client, LocalCluster

    t0 = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        start = time.perf_counter() - t0
        d = DaskEvaluator(client, SPEC)
        out("optimize_evals_per_s_dask_local", f"{_rate(d, rows):.0f} (a LocalCluster of 2 workers x 1 thread, "
                                               f"batches of {points}; cluster start {start:.1f} s)")
    from . import optimize

    import contextlib
    import io
    import tempfile

    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(io.StringIO()):
        t0 = time.perf_counter()
        r = optimize.main(["--vary", "displacer.gap[um]=50:250,phase_shift[deg]=60:120,"
                           "regenerator.wire_diameter[um]=15:80,piston.diameter_stroke_ratio=0.3:5",
                           "--objective", "max:cycle.COP", "--constraint", "cycle.net_cooling_power>=base",
                           "--out", tmp])
        wall = time.perf_counter() - t0
    out("optimize_joint_omega_s", f"{r['info']['search_s']:.2f} search, {wall:.2f} with the report "
                                  f"({r['info']['evaluations']} evaluations)")
