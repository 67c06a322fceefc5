"""Cost of the state-envelope checks (csrc/envelope.c) against the RK4 step they guard.

Usage:  python benchmarks/bench_envelope.py [--quick] [--out benchmarks/results/bench_envelope.json]

hs_step checks the state it starts from and every step's result on every limit
(hs_envelope_check) and the three RK4 stage states on their state limits; the
table gives the best of the repeats in ns per call (C, -O2) and the share of
the step the full check takes.
"""
from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "tests"))  # the shared C build helper


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="few iterations (a smoke run)")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "bench_envelope.json")
    args = ap.parse_args()
    from cbuild import build, core_sources

    with tempfile.TemporaryDirectory() as tmp:
        exe = build(Path(tmp) / "bench_envelope", core_sources() + [HERE / "bench_envelope.c"])
        n, reps = ("300", "2") if args.quick else ("20000", "7")
        res = json.loads(subprocess.run([str(exe), n, reps], capture_output=True, text=True,
                                        check=True).stdout)
    res["check_share_of_step"] = res["envelope_check_ns"] / res["step_ns"]
    res["machine"] = {"platform": platform.platform(), "processor": platform.processor(),
                      "python": platform.python_version()}
    print(f"{'call':<34} {'ns (best)':>10}")
    for key, label in (("envelope_check_ns", "hs_envelope_check, still air"),
                       ("envelope_check_wind_ns", "hs_envelope_check, in wind"),
                       ("rk4_step_ns", "hs_rk4_step (checked RK4 step)"),
                       ("step_ns", "hs_step, 1 step (+ start check)")):
        print(f"{label:<34} {res[key]:>10.1f}")
    print(f"full check / step: {100 * res['check_share_of_step']:.2f} %")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=1) + "\n")


if __name__ == "__main__":
    main()
