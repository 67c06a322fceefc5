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
same seeds for every policy: do-nothing, the scripted controller and the
trained PPO policies (``examples/results/ppo*/``, from
``examples/train_autorotation.py``) on Autorotation-v0, the LQR controller
on Hover-v0.  ``--policy NAME`` evaluates only some (each writes
benchmarks/results/envs_NAME.json, so they can run in parallel processes);
every run ends with the summary of all present: a table,
benchmarks/results/bench_envs.json and the touchdown sink-rate and
horizontal-speed distributions side by side,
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


def ppo_policy(run_dir: Path, env_id: str):
    """The deterministic policy of a run of examples/train_autorotation.py (model.zip, vecnormalize.pkl)."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    torch.set_num_threads(1)   # the batch's threads use the cores

    from helisim.envs.baselines import ScriptedAutorotation
    from helisim.envs.sb3 import SB3VecEnv

    meta = json.loads((run_dir / "train.json").read_text())
    model = PPO.load(run_dir / "model.zip", device="cpu")
    vn = VecNormalize.load(str(run_dir / "vecnormalize.pkl"), SB3VecEnv(env_id, 1))
    vn.training = False
    scripted = ScriptedAutorotation() if meta.get("residual") else None

    def policy(obs, venv):
        a, _ = model.predict(vn.normalize_obs(obs), deterministic=True)
        return a if scripted is None else np.clip(scripted(obs, venv) + a, -1.0, 1.0)

    return policy, meta


POLICIES = ("autorotation_scripted", "autorotation_ppo_residual",
            "autorotation_do_nothing", "hover_lqr")


def run_policy(name: str, episodes: int) -> dict:
    from helisim.envs import baselines

    runs = HERE.parent / "examples" / "results"
    meta = {}
    if name == "autorotation_do_nothing":
        env_id, pol = "helisim/Autorotation-v0", baselines.do_nothing
    elif name == "autorotation_scripted":
        env_id, pol = "helisim/Autorotation-v0", baselines.ScriptedAutorotation()
    elif name == "hover_lqr":
        env_id, pol = "helisim/Hover-v0", baselines.LQRHover()
    elif name == "autorotation_ppo_residual":
        env_id = "helisim/Autorotation-v0"
        pol, meta = ppo_policy(runs / "ppo_residual_autorotation", env_id)
    else:
        raise SystemExit(f"unknown policy {name!r}; known: {', '.join(POLICIES)}")
    t0 = time.perf_counter()
    r = baselines.evaluate(env_id, pol, episodes, num_envs=min(100, episodes))
    row = {"env_id": env_id, "episodes": episodes, "success_rate": r["success_rate"],
           "reasons": r["reasons"], "wall_s": time.perf_counter() - t0, "training": meta}
    for k in ("touchdown_sink_rate", "touchdown_horizontal_speed", "position_error_max"):
        if k in r:
            row[k] = r[k].tolist()
    row["success"] = r["success"].tolist()
    return row


def summary(quick: bool) -> dict:
    tag = "_quick" if quick else ""
    res = {}
    for name in POLICIES:
        f = HERE / "results" / f"envs_{name}{tag}.json"
        if f.exists():
            res[name] = json.loads(f.read_text())
    print(f"\n{'policy':28s} {'episodes':>8s} {'success':>8s}  ends")
    for name, b in res.items():
        tr = b.get("training") or {}
        extra = f"  (trained {tr['env_steps']} env steps in {tr['wall_s'] / 60:.1f} min)" if tr else ""
        print(f"{name:28s} {b['episodes']:8d} {b['success_rate']:8.3f}  {b['reasons']}{extra}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    bins = np.linspace(0, 12, 49)
    for name in POLICIES:
        if name in res and "touchdown_sink_rate" in res[name]:
            b = res[name]
            lab = (f"{name.replace('autorotation_', '')}: {b['episodes']} episodes, "
                   f"success {b['success_rate']:.3f}")
            td = np.array(b["touchdown_sink_rate"]) > 0   # episodes that touched down
            ax[0].hist(np.array(b["touchdown_sink_rate"])[td], bins=bins, histtype="step", lw=1.5,
                       density=True, label=lab)
            ax[1].hist(np.array(b["touchdown_horizontal_speed"])[td], bins=bins, histtype="step",
                       lw=1.5, density=True, label=lab)
    ax[0].axvline(2.0, color="r", ls="--", label="crash limit")
    ax[1].axvline(4.0, color="r", ls="--", label="crash limit")
    ax[0].set_xlabel("touchdown sink rate [m/s]")
    ax[1].set_xlabel("touchdown horizontal speed [m/s]")
    for a in ax:
        a.set_ylabel("density over the episodes that touched down")
        a.grid(True, alpha=0.3)
    ax[0].legend(fontsize=7)
    fig.suptitle("Autorotation-v0, seeded episodes 0..n-1 for every policy")
    fig.tight_layout()
    out_png = HERE / "results" / f"autorotation_touchdown{tag}.png"
    fig.savefig(out_png, dpi=110)
    print(f"wrote {out_png}")
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N = 64, 50 episodes")
    ap.add_argument("--num-envs", type=int, default=None)
    ap.add_argument("--episodes", type=int, default=None)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--policy", action="append", choices=POLICIES,
                    help="evaluate only these (repeatable; runs can go in parallel processes)")
    ap.add_argument("--skip-baselines", action="store_true")
    ap.add_argument("--skip-throughput", action="store_true")
    args = ap.parse_args(argv)
    n = args.num_envs or (64 if args.quick else 1024)
    episodes = args.episodes or (50 if args.quick else 1000)
    tag = "_quick" if args.quick else ""
    (HERE / "results").mkdir(exist_ok=True)
    res: dict = {"benchmark": "bench_envs", "quick": args.quick,
                 "machine": {"platform": platform.platform(), "python": platform.python_version(),
                             "cpus": __import__("os").cpu_count()}}
    out = HERE / "results" / f"bench_envs{tag}.json"
    if out.exists():
        res.update({k: v for k, v in json.loads(out.read_text()).items() if k == "throughput"})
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
        for name in (args.policy or POLICIES):
            row = run_policy(name, episodes)
            (HERE / "results" / f"envs_{name}{tag}.json").write_text(json.dumps(row, indent=1))
            print(f"{name}: success {row['success_rate']:.3f} {row['reasons']}")
    res["baselines"] = {k: {kk: vv for kk, vv in v.items() if not isinstance(vv, list)}
                        for k, v in summary(args.quick).items()}
    out.write_text(json.dumps(res, indent=1))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
