"""Ctrl-C latency of the longest C calls: step(n=1e8), trim(settle_revs=1e6),
periodic_average(settle_revs=1e7), Batch.step(n=1e8) of 64 vehicles (T-REX).

Usage:  python benchmarks/bench_interrupt.py [--repeat 5] [--out benchmarks/results/bench_interrupt.json]

Each call runs in a child interpreter; SIGINT is sent once the call is inside
C (it would run for hours); the latency is the time from the signal to the
KeyboardInterrupt in the child (time.monotonic: CLOCK_MONOTONIC, one clock for
both processes on Linux).  Prints min and median over the repeats [ms] and
writes JSON with the machine description.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

CHILD = """
import sys, time
import numpy as np
import helisim as hs
heli = hs.Helicopter()
x = heli.initial_state(altitude=30.0)
u = [0.06, 0.0, 0.0, 0.1]
calls = {
    "step(n=10**8)": lambda: heli.step(x, u, n=10**8),
    "trim(settle_revs=10**6)": lambda: heli._model.trim([0.0, 0.0, 0.0], settle_revs=10**6),
    "periodic_average(settle_revs=10**7)": lambda: heli._model.periodic_average(x, u, 10**7),
    "Batch(64).step(n=10**8)": lambda: batch.step(np.tile(u, (64, 1)), n=10**8),
}
batch = hs.Batch(heli, 64)
batch.state[:] = x
print("ready", flush=True)
try:
    calls[sys.argv[1]]()
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), flush=True)
    sys.exit(0)
sys.exit(3)
"""

KINDS = ("step(n=10**8)", "trim(settle_revs=10**6)", "periodic_average(settle_revs=10**7)",
         "Batch(64).step(n=10**8)")


def latency(kind: str, wait: float) -> float:
    p = subprocess.Popen([sys.executable, "-c", CHILD, kind], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, cwd=str(HERE))
    try:
        if p.stdout.readline().strip() != "ready":
            raise RuntimeError(p.stderr.read())
        time.sleep(wait)
        t_sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    if p.returncode != 0 or not out.startswith("interrupted"):
        raise RuntimeError(f"{kind}: child exited {p.returncode}: {out}{err}")
    return float(out.split()[1]) - t_sent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--wait", type=float, default=1.0, help="seconds inside the call before SIGINT")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "bench_interrupt.json")
    args = ap.parse_args()
    res = {}
    print(f"{'call (T-REX)':<40} {'min [ms]':>10} {'median [ms]':>12}")
    for kind in KINDS:
        lat = [latency(kind, args.wait) for _ in range(args.repeat)]
        res[kind] = {"min_ms": 1e3 * min(lat), "median_ms": 1e3 * statistics.median(lat),
                     "all_ms": [1e3 * v for v in lat]}
        print(f"{kind:<40} {res[kind]['min_ms']:>10.2f} {res[kind]['median_ms']:>12.2f}")
    result = {
        "benchmark": "bench_interrupt", "repeat": args.repeat, "wait_s": args.wait,
        "machine": {"platform": platform.platform(), "processor": platform.processor(),
                    "python": platform.python_version(), "cpus": os.cpu_count(),
                    "loadavg": os.getloadavg()},
        "latency": res,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
