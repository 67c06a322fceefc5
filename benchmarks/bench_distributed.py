"""Cases per second of helisim.distributed on one machine: a local Ray against
the same study run directly in one process, and how the chunk size sets it.

The study: N collective steps from a trimmed hover (helisim.studies.
collective_step_chunk), 1 s of flight each (576 RK4 steps at 1/24 rev), two
engine power limits.  "direct" runs the whole study as one chunk in this
process (the chunk function's batches, no Ray); "serial" the same chunks one
after the other in this process (the per-chunk cost without Ray); "ray" two
Ray actors (this machine's cores) with the model and trims built once per
worker (init_fn=worker_cache).  Ray's start-up (a few seconds) is excluded:
it is paid once per session.

    python benchmarks/bench_distributed.py [--cases 512] [--repeats 3]

Prints a table and writes benchmarks/results/bench_distributed.json.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
import ray

from helisim import distributed as hd
from helisim.studies import collective_step_chunk, worker_cache


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=512)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=1.0)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    study = pd.DataFrame({"dtheta_0": rng.uniform(-1.0, 2.0, args.cases),
                          "P_max": rng.choice([700.0, 1600.0], args.cases)})
    const = {"duration": args.duration}
    cwd = os.getcwd()
    os.chdir(tempfile.mkdtemp())          # Ray workers must not see a source tree on sys.path
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    os.chdir(cwd)
    rows = []

    def bench(label, chunk, **kw):
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            r = hd.run_study(study, collective_step_chunk, const, chunk_size=chunk,
                             init_fn=worker_cache, progress=False, **kw)
            times.append(time.perf_counter() - t0)
            assert r.ok, r.failures
        rows.append({"mode": label, "chunk_size": chunk, "min_s": min(times),
                     "median_s": statistics.median(times),
                     "cases_per_s_best": args.cases / min(times),
                     "cases_per_s_median": args.cases / statistics.median(times)})
        print(f"{label:8s} chunk {chunk:5d}: {min(times):7.2f} s min, {statistics.median(times):7.2f} s "
              f"median, {args.cases / statistics.median(times):8.1f} cases/s (median)", flush=True)

    # warm up the per-worker caches' code paths once (imports, first trim)
    hd.run_study(study.iloc[:4], collective_step_chunk, const, chunk_size=4, backend="serial",
                 progress=False)
    const_direct = {**const, "threads": None}      # one Batch on every core
    t = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        assert hd.run_study(study, collective_step_chunk, const_direct, chunk_size=args.cases,
                            init_fn=worker_cache, backend="serial", progress=False).ok
        t.append(time.perf_counter() - t0)
    rows.append({"mode": "direct", "chunk_size": args.cases, "min_s": min(t),
                 "median_s": statistics.median(t), "cases_per_s_best": args.cases / min(t),
                 "cases_per_s_median": args.cases / statistics.median(t)})
    print(f"direct (one Batch, all cores): {min(t):.2f} s min, {statistics.median(t):.2f} s median")
    for chunk in (16, 64, 256):
        if chunk < args.cases:
            bench("serial", chunk, backend="serial")
    for chunk in (16, 64, 256):
        if chunk < args.cases:
            bench("ray", chunk, num_workers=2)
    ray.shutdown()
    base = next(r for r in rows if r["mode"] == "direct")["median_s"]
    print(f"\n{'mode':8s} {'chunk':>6s} {'cases/s':>9s} {'vs direct':>9s}")
    for r in rows:
        print(f"{r['mode']:8s} {r['chunk_size']:6d} {r['cases_per_s_median']:9.1f} "
              f"{base / r['median_s']:9.2f}x")
    out = Path(__file__).resolve().parent / "results" / "bench_distributed.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps({"machine": platform.processor() or platform.machine(),
                               "cpus": os.cpu_count(), "cases": args.cases,
                               "duration_s": args.duration, "repeats": args.repeats,
                               "rows": rows}, indent=2))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
