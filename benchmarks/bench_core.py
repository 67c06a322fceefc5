"""Cost of one derivative and one RK4 step for one vehicle, from C and from Python,
with the share of the components (rotor aerodynamics with the quasi-steady
inflow solve, the generated flap-lag code, the rigid body).

Usage:  python benchmarks/bench_core.py [--quick] [--out benchmarks/results/bench_core.json]

Prints a table (ns per call) and writes JSON with the machine description.  The
C figures come from benchmarks/bench_core.c, built here with the project's flags
(-O2) against the same sources as the package; the Python figures time the
public facade (argument checking and array allocation included).  Times are the
best of 5 repetitions (C) and the min and median of repeats (the C program runs
``--runs`` times).  Where valgrind is installed, the instructions of one
derivative and of one RK4 step of the full model are counted too (callgrind,
the difference of two run lengths): a figure that a loaded machine does not
disturb.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import timeit
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "tests"))  # the shared C build helper


def _instructions(exe: Path, mode: str, n1: int, n2: int) -> float:
    """Instructions of one call counted by callgrind: (I(n2) - I(n1)) / (n2 - n1)."""
    counts = []
    # OpenBLAS's idle worker threads spin at start-up and their instructions would be
    # counted too (millions, varying run to run): one thread, as the derivative uses none
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    for n in (n1, n2):
        proc = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                               str(exe), str(n), mode], capture_output=True, text=True, check=True,
                              env=env)
        m = re.search(r"refs:\s+([\d,]+)", proc.stderr)
        counts.append(int(m.group(1).replace(",", "")))
    return (counts[1] - counts[0]) / (n2 - n1)


def bench_c(quick: bool, runs: int) -> dict:
    from cbuild import build, core_sources

    with tempfile.TemporaryDirectory() as tmp:
        # -O3, the package's level (meson's release build type): GCC vectorises the
        # lane loops (blade elements, sines and cosines) only there
        exe = build(Path(tmp) / "bench_core", core_sources() + [HERE / "bench_core.c"],
                    extra_cflags=["-O3"])
        args = ["500"] if quick else ["40000"]
        outs = [json.loads(subprocess.run([str(exe), *args], capture_output=True, text=True,
                                          check=True).stdout) for _ in range(runs)]
        res = {k: min(o[k] for o in outs) for k in outs[0]}   # best of the runs
        res["derivative_ns_median_of_runs"] = statistics.median(o["derivative_ns"] for o in outs)
        res["step_ns_median_of_runs"] = statistics.median(o["step_ns"] for o in outs)
        res["step_hover_ns_median_of_runs"] = statistics.median(o["step_hover_ns"] for o in outs)
        res["runs"] = runs
        if shutil.which("valgrind"):
            n1, n2 = (20, 120) if quick else (200, 1200)
            res["instructions_per_derivative"] = _instructions(exe, "count-derivative", n1, n2)
            res["instructions_per_step"] = _instructions(exe, "count-step", n1 // 4, n2 // 4)
            res["instructions_per_step_hover"] = _instructions(exe, "count-step-hover", n1 // 4,
                                                               n2 // 4)
            # the batch's vector path, 64 vehicles: per vehicle-step (valgrind runs no
            # AVX-512, so the kernel is the widest below it that it emulates: avx2)
            res["instructions_per_vehicle_step_vector"] = _instructions(
                exe, "count-batch", n1 // 40, n2 // 40) / 64.0
    return res


def bench_python(quick: bool) -> dict:
    import helisim as hs

    h = hs.Helicopter()
    x = h.initial_state(altitude=30.0, p=0.1, q=-0.05, r=0.02)
    u = np.array([0.075, 0.0, 0.0, 0.0])
    f = np.array([0.0, 0.0, -h.params.mass * h.params.g])
    n = 200 if quick else 20000
    res = {}
    for name, stmt in [
        ("derivative", lambda: h.derivative(x, u, force=f)),
        ("step", lambda: h.step(x, u, force=f)),
    ]:
        best = min(timeit.repeat(stmt, number=n, repeat=5)) / n
        res[f"{name}_ns"] = best * 1e9
    nb = 24 * (10 if quick else 200)
    t = min(timeit.repeat(lambda: h.step(x, u, n=nb, force=f), number=1, repeat=3))
    res["step_in_batch_of_n_ns"] = t / nb * 1e9
    return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="few iterations (smoke run)")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "bench_core.json")
    ap.add_argument("--runs", type=int, default=3, help="runs of the C program (min and median)")
    args = ap.parse_args()
    c = bench_c(args.quick, args.runs)
    py = bench_python(args.quick)
    full = c["derivative_ns"]
    rows = [
        ("hs_derivative, full model, dynamic inflow (C)", full),
        ("  same with quasi-steady uniform inflow (C)", c["derivative_uniform_inflow_ns"]),
        ("  share: main-rotor aerodynamics + inflow", full - c["derivative_no_rotor_aero_ns"]),
        ("  share: blade flap-lag dynamics + coupling", full - c["derivative_no_blade_dynamics_ns"]),
        ("  share: tail rotor", full - c["derivative_no_tail_rotor_ns"]),
        ("  share: fuselage", full - c["derivative_no_fuselage_ns"]),
        ("  extra: actuators + ground contact on", c["derivative_with_actuators_ground_ns"] - full),
        ("  rigid body only (C)", c["derivative_rigid_body_only_ns"]),
        ("  generated flap-lag code, per blade (C)", c["flaplag_generated_per_blade_ns"]),
        ("  dynamic-inflow update alone (C)", c["inflow_update_ns"]),
        ("  same, median of the runs (C)", c["derivative_ns_median_of_runs"]),
        ("hs_step, 1 RK4 step, full model, hover trim (C)", c["step_hover_ns"]),
        ("  same, median of the runs (C)", c["step_hover_ns_median_of_runs"]),
        ("hs_step, 1 RK4 step, full model, from rest (C)", c["step_ns"]),
        ("  same, median of the runs (C)", c["step_ns_median_of_runs"]),
        ("Helicopter.derivative (Python)", py["derivative_ns"]),
        ("Helicopter.step n=1 (Python)", py["step_ns"]),
        ("Helicopter.step n=4800, per step (Python)", py["step_in_batch_of_n_ns"]),
    ]
    print(f"{'operation (one vehicle, T-REX)':<50} {'ns/call':>10}")
    for name, v in rows:
        print(f"{name:<50} {v:>10.1f}")
    print(f"generated flap-lag code share of the full derivative: {100 * c['flaplag_generated_share']:.1f} %")
    if "instructions_per_derivative" in c:
        print(f"instructions (callgrind): {c['instructions_per_derivative']:.0f} per derivative, "
              f"{c['instructions_per_step_hover']:.0f} per RK4 step from the hover trim, "
              f"{c['instructions_per_step']:.0f} per RK4 step from rest, "
              f"{c['instructions_per_vehicle_step_vector']:.0f} per vehicle-step of a batch "
              "of 64 at the hover trim on the vector path (avx2 under valgrind)")
    result = {
        "benchmark": "bench_core",
        "quick": args.quick,
        "machine": {"platform": platform.platform(), "processor": platform.processor(),
                    "python": platform.python_version(), "cpus": os.cpu_count()},
        "c": c,
        "python": py,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
