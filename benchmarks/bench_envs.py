"""Environment benchmarks: vector-env throughput against the batch, and the baselines' success rates.

    python benchmarks/bench_envs.py                 # throughput at N = 1024 and 1000-episode baselines
    python benchmarks/bench_envs.py --quick         # N = 64, 50 episodes
    python benchmarks/bench_envs.py --skip-baselines

Throughput: the batch alone (``batch.step(controls, n=11)`` for N vehicles:
vehicle-steps/s = N 11 / time) against the native vector env
(``venv.step`` of N sub-environments: env-steps/s = N / time, each one
control step of 11 sub-steps); the ratio env-steps/s / (vehicle-steps/s /
11) is the share of the batch's speed the env keeps (target >= 0.8).
Min and median of ``--repeats`` timings.

Baselines: episode k of each policy is seeded with k (``evaluate``), the
same seeds for every policy: do-nothing and the scripted controller on
Autorotation-v0, the LQR controller on Hover-v0, and the trained PPO policy
when ``examples/results/ppo_autorotation/result.json`` exists (read, not
rerun).  Prints a table, writes benchmarks/results/bench_envs.json and the
touchdown sink-rate distributions (scripted vs PPO) as
benchmarks/results/autorotation_touchdown.png.
"""
from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def throughput(n: int, repeats: int, steps: int) -> dict:
    import gymnasium

    import helisim  # noqa: F401
    from helisim.envs._sim import N_SUB

    venv = gymnasium.make_vec("helisim/Autorotation-v0", n, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    sim = venv.unwrapped.sim
    batch = sim.batch
    u = np.tile(sim.trims[0].controls, (n, 1))
    wind = np.zeros((n, 3))
    ef = np.ones(n, dtype=np.int32)
    tb, te = [], []
    act = np.tile(sim.controls_to_action(sim.trims[0].controls), (n, 1))
    for _ in range(repeats):
        venv.reset(seed=0)
        x0 = batch.state.copy()
        t0 = time.perf_counter()
        for _ in range(steps):
            batch.step(u, n=N_SUB, wind=wind, engine_failed=ef)
        tb.append((time.perf_counter() - t0) / steps)
        batch.reset(np.ones(n, bool), x0)
        venv.reset(seed=0)
        t0 = time.perf_counter()
        for _ in range(steps):
            venv.step(act)
        te.append((time.perf_counter() - t0) / steps)
    b_min, e_min = min(tb), min(te)
    out = {
        "num_envs": n, "sub_steps": N_SUB, "steps_per_repeat": steps, "repeats": repeats,
        "batch_kind": type(batch).__name__,
        "batch_vehicle_steps_per_s_best": n * N_SUB / b_min,
        "batch_vehicle_steps_per_s_median": n * N_SUB / statistics.median(tb),
        "env_steps_per_s_best": n / e_min,
        "env_steps_per_s_median": n / statistics.median(te),
    }
    out["env_share_of_batch_best"] = out["env_steps_per_s_best"] / (out["batch_vehicle_steps_per_s_best"] / N_SUB)
    out["env_share_of_batch_median"] = (out["env_steps_per_s_median"]
                                        / (out["batch_vehicle_steps_per_s_median"] / N_SUB))
    venv.close()
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--num-envs", type=int, default=None)
    ap.add_argument("--episodes", type=int, default=None)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--skip-baselines", action="store_true")
    ap.add_argument("--skip-throughput", action="store_true")
    args = ap.parse_args(argv)
    n = args.num_envs or (64 if args.quick else 1024)
    episodes = args.episodes or (50 if args.quick else 1000)

    from helisim.envs import baselines

    res: dict = {"benchmark": "bench_envs", "quick": args.quick,
                 "machine": {"platform": platform.platform(), "python": platform.python_version(),
                             "cpus": __import__("os").cpu_count()}}
    if not args.skip_throughput:
        tp = throughput(n, args.repeats, 3 if n >= 512 else 20)
        res["throughput"] = tp
        print(f"throughput at N = {n} ({tp['batch_kind']}), 11 sub-steps per env step:")
        print(f"  batch     {tp['batch_vehicle_steps_per_s_best']:10.0f} vehicle-steps/s best, "
              f"{tp['batch_vehicle_steps_per_s_median']:10.0f} median")
        print(f"  vector env{tp['env_steps_per_s_best']:10.0f} env-steps/s best, "
              f"{tp['env_steps_per_s_median']:10.0f} median  "
              f"(share of batch/11: {tp['env_share_of_batch_best']:.2f} best, "
              f"{tp['env_share_of_batch_median']:.2f} median)")
    if not args.skip_baselines:
        runs = {
            "autorotation_do_nothing": ("helisim/Autorotation-v0", baselines.do_nothing),
            "autorotation_scripted": ("helisim/Autorotation-v0", baselines.ScriptedAutorotation()),
            "hover_lqr": ("helisim/Hover-v0", baselines.LQRHover()),
        }
        res["baselines"] = {}
        print(f"\n{'policy':28s} {'episodes':>8s} {'success':>8s}  ends")
        for name, (env_id, pol) in runs.items():
            t0 = time.perf_counter()
            r = baselines.evaluate(env_id, pol, episodes, num_envs=min(100, episodes))
            row = {"env_id": env_id, "episodes": episodes, "success_rate": r["success_rate"],
                   "reasons": r["reasons"], "wall_s": time.perf_counter() - t0}
            if "touchdown_sink_rate" in r:
                row["touchdown_sink_rate"] = r["touchdown_sink_rate"].tolist()
                row["touchdown_horizontal_speed"] = r["touchdown_horizontal_speed"].tolist()
                row["success"] = r["success"].tolist()
            res["baselines"][name] = row
            print(f"{name:28s} {episodes:8d} {r['success_rate']:8.3f}  {r['reasons']}")
        ppo = HERE.parent / "examples" / "results" / "ppo_autorotation" / "result.json"
        if ppo.exists():
            p = json.loads(ppo.read_text())
            res["baselines"]["autorotation_ppo"] = {k: p[k] for k in (
                "env_steps", "wall_s", "eval_episodes", "success_rate", "reasons", "touchdown_sink_rate")}
            print(f"{'autorotation_ppo (trained)':28s} {p['eval_episodes']:8d} {p['success_rate']:8.3f}  "
                  f"{p['reasons']}  ({p['env_steps']} env steps, {p['wall_s'] / 60:.1f} min)")
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4))
        bins = np.linspace(0, 12, 49)
        for name, label in (("autorotation_scripted", "scripted"), ("autorotation_ppo", "PPO"),
                            ("autorotation_do_nothing", "do nothing")):
            if name in res["baselines"]:
                b = res["baselines"][name]
                ax.hist(b["touchdown_sink_rate"], bins=bins, alpha=0.5,
                        label=f"{label} (success {b['success_rate']:.2f})")
        ax.axvline(2.0, color="r", ls="--", label="crash limit 2.0 m/s")
        ax.set_xlabel("touchdown sink rate [m/s]")
        ax.set_ylabel(f"episodes of {episodes}")
        ax.legend()
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        out_png = HERE / "results" / "autorotation_touchdown.png"
        out_png.parent.mkdir(exist_ok=True)
        fig.savefig(out_png, dpi=110)
        print(f"wrote {out_png}")
    out = HERE / "results" / ("bench_envs_quick.json" if args.quick else "bench_envs.json")
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(res, indent=1))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
