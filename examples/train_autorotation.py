"""Train PPO (Stable-Baselines3) on helisim/Autorotation-v0 through the native vector env.

    python examples/train_autorotation.py --residual --threads 1   # the README table's policy
    python examples/train_autorotation.py                # PPO from scratch (does not land: README)

The vector env (one batch call per step for all sub-environments) is handed
to SB3 through :class:`helisim.envs.sb3.SB3VecEnv`, with VecMonitor (episode
returns) and VecNormalize (observation and reward scaling).  Training stops
at ``--timesteps`` env steps or ``--minutes`` of wall time, whichever comes
first.

Model selection on held-out seeds: every ``--val-every`` updates the
deterministic policy flies ``--val-episodes`` episodes seeded 100000,
100001, ... (disjoint from the test seeds 0..999); the policy kept is the
one with the highest validation success (the last one on ties); the policy
before the first update is a candidate too (for ``--residual`` that is the
scripted controller plus a near-zero correction).  The validation flights
count in the wall time.  Then the kept policy flies the same
``--eval-episodes`` seeded episodes (episode k seeded with k) as the
scripted baseline (``benchmarks/bench_envs.py``).

Writes to ``--out``: ``model.zip`` and ``vecnormalize.pkl`` (the kept
policy), ``learning_curve.csv`` and ``.png`` (mean episode return and
success share of the training episodes per update, and the validation
success, against env steps), ``result.json`` (wall time, env steps,
success rate, touchdown sink rates and horizontal speeds), ``train.json``
(the training's figures, written before the evaluation).

Needs the ``rl`` extra: ``pip install torch==2.13.0`` first (a CPU build),
then ``pip install ".[rl]"``.
"""
from __future__ import annotations

import argparse
import copy
import json
import time
from pathlib import Path

import numpy as np

VAL_SEED0 = 100_000   # validation seeds: VAL_SEED0, VAL_SEED0 + 1, ... (test seeds are 0..999)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--timesteps", type=int, default=5_000_000, help="env steps at most")
    ap.add_argument("--minutes", type=float, default=45.0, help="wall-time budget of the training")
    ap.add_argument("--n-envs", type=int, default=128)
    ap.add_argument("--n-steps", type=int, default=128, help="rollout length per sub-env per update")
    ap.add_argument("--threads", type=int, default=None, help="batch threads (default: all cores)")
    ap.add_argument("--val-episodes", type=int, default=200, help="held-out episodes per validation")
    ap.add_argument("--val-every", type=int, default=8, help="updates between validations")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--eval-episodes", type=int, default=1000)
    ap.add_argument("--out", type=Path, default=None,
                    help="output folder (default examples/results/ppo_residual_autorotation with "
                         "--residual, else examples/results/ppo_autorotation)")
    ap.add_argument("--residual", action="store_true",
                    help="learn a correction added to the scripted controller's actions "
                         "(residual policy) instead of the actions themselves")
    args = ap.parse_args(argv)
    if args.out is None:
        args.out = Path("examples/results") / ("ppo_residual_autorotation" if args.residual
                                               else "ppo_autorotation")

    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import VecEnvWrapper, VecMonitor, VecNormalize

    import helisim  # noqa: F401  (registers the environments)
    from helisim.envs.baselines import ScriptedAutorotation, evaluate
    from helisim.envs.sb3 import SB3VecEnv

    torch.set_num_threads(1)
    args.out.mkdir(parents=True, exist_ok=True)
    env_id = "helisim/Autorotation-v0"
    scripted = ScriptedAutorotation()

    class Residual(VecEnvWrapper):
        """Actions = scripted controller's (from the raw observation) + the agent's, clipped."""

        def reset(self):
            self.obs = self.venv.reset()
            return self.obs

        def step_async(self, actions):
            base = scripted(self.obs, self.venv.venv)
            self.venv.step_async(np.clip(base + actions, -1.0, 1.0))

        def step_wait(self):
            self.obs, rew, dones, infos = self.venv.step_wait()
            return self.obs, rew, dones, infos

    base_env = SB3VecEnv(env_id, args.n_envs, threads=args.threads)
    if args.residual:
        base_env = Residual(base_env)
    venv = VecNormalize(VecMonitor(base_env), norm_obs=True, norm_reward=True, clip_obs=10.0, gamma=0.99)
    venv.seed(args.seed)

    model = PPO("MlpPolicy", venv, n_steps=args.n_steps, batch_size=2048, n_epochs=5,
                learning_rate=1e-4 if args.residual else 3e-4, gamma=0.99, gae_lambda=0.95,
                clip_range=0.2, ent_coef=0.0, target_kl=0.03,
                policy_kwargs=dict(net_arch=[64, 64], log_std_init=-2.5 if args.residual else -1.0),
                seed=args.seed, device="cpu", verbose=0)

    def make_policy(net, obs_rms):
        """The deterministic policy of ``net`` with the observation scaling ``obs_rms`` frozen."""
        def policy(obs, _venv):
            o = np.clip((obs - obs_rms.mean) / np.sqrt(obs_rms.var + venv.epsilon), -10.0, 10.0)
            a, _ = net.predict(o.astype(np.float32), deterministic=True)
            if args.residual:
                return np.clip(scripted(obs, _venv) + a, -1.0, 1.0)
            return a
        return policy

    def validate() -> float:
        r = evaluate(env_id, make_policy(model, copy.deepcopy(venv.obs_rms)), args.val_episodes,
                     num_envs=min(100, args.val_episodes), seed0=VAL_SEED0, progress=False,
                     threads=args.threads)
        return float(r["success_rate"])

    class Curve(BaseCallback):
        def __init__(self):
            super().__init__()
            self.t0 = time.perf_counter()
            self.rows = []
            self.ep_ret, self.ep_succ = [], []
            self.updates = 0
            self.best = (-1.0, -1)
            self.val_rows = []

        def keep_if_best(self, val: float) -> None:
            self.val_rows.append((self.num_timesteps, time.perf_counter() - self.t0, val))
            if val >= self.best[0]:
                self.best = (val, self.updates)
                model.save(args.out / "model.zip")
                venv.save(str(args.out / "vecnormalize.pkl"))

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:
                    self.ep_ret.append(info["episode"]["r"])
                    self.ep_succ.append(bool(info.get("success", False)))
            return time.perf_counter() - self.t0 < args.minutes * 60.0

        def _on_rollout_end(self) -> None:
            if self.updates == 0:
                self.keep_if_best(validate())   # the policy that collected the first rollout
            self.updates += 1
            if self.updates % args.val_every == 0:
                self.keep_if_best(validate())
            if self.ep_ret:
                val = self.val_rows[-1][2] if self.val_rows else float("nan")
                self.rows.append((self.num_timesteps, time.perf_counter() - self.t0,
                                  float(np.mean(self.ep_ret)), float(np.mean(self.ep_succ)),
                                  len(self.ep_ret), val))
                print(f"steps {self.num_timesteps:9d}  wall {self.rows[-1][1]:7.1f} s  "
                      f"return {self.rows[-1][2]:8.2f}  success {self.rows[-1][3]:.3f} "
                      f"({len(self.ep_ret)} episodes)  last validation {val:.3f} "
                      f"(best {self.best[0]:.3f} at update {self.best[1]})", flush=True)
            self.ep_ret, self.ep_succ = [], []

    cb = Curve()
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.timesteps, callback=cb)
    cb.keep_if_best(validate())                  # the final policy
    wall = time.perf_counter() - t0
    steps = int(model.num_timesteps)
    rows = np.array(cb.rows) if cb.rows else np.zeros((0, 6))
    np.savetxt(args.out / "learning_curve.csv", rows, delimiter=",",
               header="env_steps,wall_s,mean_episode_return,success_share,episodes,last_validation_success",
               comments="")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    if len(rows):
        ax[0].plot(rows[:, 0], rows[:, 2])
        ax[1].plot(rows[:, 0], rows[:, 3], label="training episodes (stochastic policy)")
    if cb.val_rows:
        v = np.array(cb.val_rows)
        ax[1].plot(v[:, 0], v[:, 2], "o-", ms=3,
                   label=f"validation, {args.val_episodes} held-out seeds (deterministic)")
        ax[1].legend(fontsize=7)
    ax[0].set_ylabel("mean episode return")
    ax[1].set_ylabel("success share of episodes")
    for a in ax:
        a.set_xlabel("env steps")
        a.grid(True, alpha=0.3)
    kind = "residual PPO" if args.residual else "PPO"
    fig.suptitle(f"{kind} on {env_id}: {steps} env steps in {wall / 60:.1f} min ({args.n_envs} envs)")
    fig.tight_layout()
    fig.savefig(args.out / "learning_curve.png", dpi=110)

    meta = {"env_id": env_id, "n_envs": args.n_envs, "env_steps": steps, "wall_s": wall,
            "updates": cb.updates, "residual": bool(args.residual), "seed": args.seed,
            "kept_update": cb.best[1], "kept_validation_success": cb.best[0],
            "validation": [list(r) for r in cb.val_rows], "val_seed0": VAL_SEED0,
            "val_episodes": args.val_episodes}
    (args.out / "train.json").write_text(json.dumps(meta, indent=1))

    kept = PPO.load(args.out / "model.zip", device="cpu")
    kept_norm = VecNormalize.load(str(args.out / "vecnormalize.pkl"), SB3VecEnv(env_id, 1))
    res = evaluate(env_id, make_policy(kept, kept_norm.obs_rms), args.eval_episodes, num_envs=100,
                   threads=args.threads)
    out = {
        "env_id": env_id, "n_envs": args.n_envs,
        "algorithm": "PPO (stable-baselines3)" + (", residual on the scripted controller" if args.residual else ""),
        "env_steps": steps, "wall_s": wall, "updates": cb.updates, "kept_update": cb.best[1],
        "eval_episodes": args.eval_episodes, "success_rate": res["success_rate"],
        "reasons": res["reasons"],
        "touchdown_sink_rate": [float(v) for v in res["touchdown_sink_rate"]],
        "touchdown_horizontal_speed": [float(v) for v in res["touchdown_horizontal_speed"]],
        "success": [bool(v) for v in res["success"]],
    }
    (args.out / "result.json").write_text(json.dumps(out, indent=1))
    print(f"trained: {steps} env steps in {wall:.0f} s ({cb.updates} updates, kept update "
          f"{cb.best[1]}, validation {cb.best[0]:.3f}); success on {args.eval_episodes} seeded "
          f"episodes {res['success_rate']:.3f}; ends {res['reasons']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
