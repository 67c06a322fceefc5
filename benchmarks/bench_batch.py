"""Throughput of batched stepping: vehicle-steps per second of the full T-REX model.

Usage:  python benchmarks/bench_batch.py [--quick] [--repeat R] [--out benchmarks/results/bench_batch.json]

Rows: helisim.Batch (C, RK4 at the default 1/24-revolution step, every
component of the default model on, a hover trim state) for N = 1, 4, 8, 16,
256, 1024, 4096 vehicles with 1 and 2 threads, each with the widest vector
kernel the CPU runs and with the scalar kernel (the other vector kernels at
N = 8, where ``kernel="auto"`` starts to pick them, and N = 1024); the
ratios vector/scalar and 2 threads/1 thread, from the same
run; a Python loop over single
Helicopter.step calls; the Python-side cost of one Batch.step call; and
JSBSim's AH-1S helicopter flown from its shipped script
(``ah1s_flight_test.xml``), in the same run, when the ``jsbsim`` wheel is
installed (``pip install .[bench]``; the row is skipped with the reason
otherwise).  Each as steps/s and simulated seconds per wall second, the
best (from the fastest repeat) and the median of the repeats.  The machine
this runs on may be shared: compare rows of one run, not runs.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def timed(f, repeat):
    """Wall times of `repeat` calls of f (after one warm-up call)."""
    f()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return out


def row(name, work_steps, dt_sim, times, **extra):
    """A result row: work_steps vehicle-steps of dt_sim seconds each took `times` [s]."""
    best, med = min(times), statistics.median(times)
    return {"name": name, "vehicle_steps": work_steps, "dt_s": dt_sim,
            "steps_per_s_best": work_steps / best, "steps_per_s_median": work_steps / med,
            "sim_s_per_wall_s_best": work_steps * dt_sim / best,
            "sim_s_per_wall_s_median": work_steps * dt_sim / med,
            "seconds_min": best, "seconds_median": med, "repeats": len(times), **extra}


def bench_jsbsim(repeat, nsteps):
    try:
        import jsbsim
    except ImportError as e:
        return None, f"jsbsim not installed ({e}); pip install .[bench]"
    root = jsbsim.get_default_root_dir()
    script = os.path.join(root, "scripts", "ah1s_flight_test.xml")
    if not os.path.exists(script):
        return None, f"the jsbsim wheel has no {script}"
    fdm = jsbsim.FGFDMExec(root)
    fdm.set_debug_level(0)
    if not fdm.load_script(script):
        return None, "jsbsim could not load ah1s_flight_test.xml"
    fdm.run_ic()
    for _ in range(2000):   # past the script's start-up events (rotor governor engaged)
        fdm.run()
    dt = fdm.get_delta_t()

    def go():
        for _ in range(nsteps):
            fdm.run()

    times = timed(go, repeat)
    return row(f"JSBSim {jsbsim.__version__} ah1s (script, 1 vehicle)", nsteps, dt, times,
               threads=1, n=1), None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer vehicles, repeats and steps (smoke test)")
    ap.add_argument("--repeat", type=int, default=None, help="repeats per row (default 7, quick 2)")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "bench_batch.json")
    args = ap.parse_args()
    import helisim as hs
    from helisim.batch import available_kernels

    repeat = args.repeat or (2 if args.quick else 7)
    heli = hs.Helicopter()
    tr = heli.trim()
    dt = heli.dt_default
    sizes = (1, 16, 256) if args.quick else (1, 4, 8, 16, 256, 1024, 4096)
    work = 1024 if args.quick else 8192    # vehicle-steps per timed call
    kernels = available_kernels()
    widest = kernels[-1]
    rows = []
    best = {}   # (n, threads, kernel) -> steps/s best
    for n in sizes:
        for threads in (1, 2):
            extra = [k for k in kernels[1:-1] if n in (8, 1024)]   # the narrower vector kernels
            for kernel in (widest, "scalar", *extra):
                b = hs.Batch.from_trim(heli, tr, n, threads=threads, kernel=kernel)
                U = np.tile(tr.controls, (n, 1))
                k = max(1, work // n)

                def go(b=b, U=U, k=k):
                    b.step(U, k)

                times = timed(go, repeat)
                assert np.all(b.status == 0), b.explain()
                r = row(f"Batch N={n}, {threads} thread(s), {kernel}", n * k, dt, times, n=n,
                        threads=threads, kernel=kernel, steps_per_call=k)
                rows.append(r)
                best[n, threads, kernel] = r["steps_per_s_best"]

    # Python loop over single-vehicle steps
    nloop = 16
    X = np.tile(tr.state, (nloop, 1))
    kloop = max(1, (work // 8) // nloop)

    def py_loop():
        for _ in range(kloop):
            for i in range(nloop):
                X[i] = heli.step(X[i], tr.controls)

    rows.append(row(f"Python loop over Helicopter.step ({nloop} vehicles)", nloop * kloop, dt,
                    timed(py_loop, repeat), n=nloop, threads=1))

    # Python's share of a batch step: a call with n=0 does every check and no stepping
    overhead = {}
    for n in (256, 1024):
        b = hs.Batch.from_trim(heli, tr, n, threads=1)
        U = np.tile(tr.controls, (n, 1))
        t0 = timed(lambda: b.step(U, 0), repeat * 20)
        t1 = timed(lambda: b.step(U, 1), repeat)
        overhead[n] = {"call_s_min": min(t0), "step_s_min": min(t1), "share": min(t0) / min(t1)}

    js, reason = bench_jsbsim(repeat, 1000 if args.quick else 4000)
    if js is not None:
        rows.append(js)

    b1 = hs.Batch(heli, 1)
    print(f"helisim {hs.__version__}, T-REX full model, RK4 dt = {dt * 1e3:.4f} ms (1/24 rev), "
          f"{os.cpu_count()} CPUs; best and median of {repeat} repeats (a shared machine: noisy)")
    print(f"{'case':<48} {'steps/s best':>13} {'median':>11} {'sim s/wall s':>13} {'median':>9}")
    for r in rows:
        print(f"{r['name']:<48} {r['steps_per_s_best']:>13,.0f} {r['steps_per_s_median']:>11,.0f} "
              f"{r['sim_s_per_wall_s_best']:>13,.1f} {r['sim_s_per_wall_s_median']:>9,.1f}")
    if reason:
        print(f"JSBSim row skipped: {reason}")
    ratios = []
    for n in sizes:
        for threads in (1, 2):
            ratios.append({"n": n, "threads": threads, "vector_over_scalar":
                           best[n, threads, widest] / best[n, threads, "scalar"]})
        ratios[-1]["two_threads_over_one"] = best[n, 2, widest] / best[n, 1, widest]
    print(f"vector kernel: {widest} (available: {', '.join(kernels)})")
    for r in ratios:
        scal = f", 2 threads / 1: {r['two_threads_over_one']:.2f}x" if "two_threads_over_one" in r else ""
        print(f"N={r['n']}, {r['threads']} thread(s): {widest} / scalar {r['vector_over_scalar']:.2f}x{scal}")
    for n, o in overhead.items():
        print(f"Python-side cost of Batch.step at N={n}: {o['call_s_min'] * 1e6:.1f} us a call, "
              f"{100 * o['share']:.2f} % of a 1-step call")
    print(f"memory per vehicle: {b1.bytes_per_vehicle} bytes (state {8 * b1.nx}, time, status, which)")
    result = {
        "benchmark": "bench_batch", "quick": args.quick, "repeat": repeat,
        "machine": {"platform": platform.platform(), "processor": platform.processor(),
                    "python": platform.python_version(), "cpus": os.cpu_count(),
                    "load_average": os.getloadavg() if hasattr(os, "getloadavg") else None},
        "kernel": widest, "kernels_available": kernels, "ratios_best": ratios,
        "dt_s": dt, "rows": rows, "jsbsim_skipped": reason,
        "python_overhead": {str(k): v for k, v in overhead.items()},
        "bytes_per_vehicle": b1.bytes_per_vehicle,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
