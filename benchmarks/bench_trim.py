"""Cost of a hover trim, a 40-point trim sweep and one linearization (T-REX).

Usage:  python benchmarks/bench_trim.py [--quick] [--out benchmarks/results/bench_trim.json]

Prints a table (seconds) and writes JSON with the machine description.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def best_of(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions and a 10-point sweep")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "bench_trim.json")
    args = ap.parse_args()
    import helisim as hs

    h = hs.Helicopter()
    rep = 1 if args.quick else 5
    t_hover, hover = best_of(lambda: h.trim(), rep)
    t_auto, _ = best_of(lambda: h.trim(V_N=6.0, V_Z=-6.0, engine="off"), rep)
    npts = 10 if args.quick else 40
    v = np.linspace(0.0, 20.0, npts)
    t_sweep, _ = best_of(lambda: hs.trim_sweep(h, "V_N", v, progress=False), 1 if args.quick else 3)
    t_lin_red, lin = best_of(lambda: h.linearize(hover, floquet_model=False), rep)
    t_lin_full, _ = best_of(lambda: h.linearize(hover, reduced=False), rep)   # Floquet
    rows = [
        ("hover trim", t_hover),
        ("autorotation trim (6, -6) m/s", t_auto),
        (f"{npts}-point sweep V_N 0..20 m/s (continuation)", t_sweep),
        ("linearization, averaged rigid-body model", t_lin_red),
        ("Floquet monodromy, full periodic system", t_lin_full),
    ]
    print(f"{'operation (T-REX)':<48} {'seconds':>10}")
    for name, t in rows:
        print(f"{name:<48} {t:>10.4f}")
    print("hover time to double [s]:", ", ".join(f"{t:.3f}" for t in lin.reduced.time_to_double()))
    result = {
        "benchmark": "bench_trim", "quick": args.quick,
        "machine": {"platform": platform.platform(), "processor": platform.processor(),
                    "python": platform.python_version(), "cpus": os.cpu_count()},
        "seconds": {name: t for name, t in rows},
        "hover_time_to_double_s": lin.reduced.time_to_double(),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
