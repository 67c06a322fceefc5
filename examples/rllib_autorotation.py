"""Train PPO on the engine-failure autorotation task with Ray RLlib, on the
native vector environment (one helisim.Batch per env runner).

RLlib makes each EnvRunner's environment with
``gymnasium.make_vec("helisim:helisim/Autorotation-v0", num_envs,
vectorization_mode="vector_entry_point")``: the ``helisim:`` prefix makes
every Ray worker import helisim (which registers the environments), and
``vector_entry_point`` gives helisim's own VectorEnv, which steps all of a
runner's sub-environments in one C batch call.

    python examples/rllib_autorotation.py                       # local Ray, this machine's cores
    python examples/rllib_autorotation.py --address auto        # a running Ray cluster
    python examples/rllib_autorotation.py --iterations 2 --runners 1 --envs 8   # a smoke test

Runs unchanged on one machine (``ray.init()`` starts a local Ray) and on a
cluster (``--address``, then ``--runners`` EnvRunner actors spread over its
nodes).  Prints one line per training iteration (env steps, mean episode
return) and writes the final checkpoint to --out.  Needs the ``rl`` and
``distributed`` extras plus RLlib: ``pip install "ray[rllib]" torch==2.13.0``.
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path


def build(runners: int, envs: int, batch: int, minibatch: int, epochs: int):
    from ray.rllib.algorithms.ppo import PPOConfig

    config = (PPOConfig()
              .environment("helisim:helisim/Autorotation-v0")
              .env_runners(num_env_runners=runners, num_envs_per_env_runner=envs,
                           gym_env_vectorize_mode="vector_entry_point")
              .training(train_batch_size_per_learner=batch, minibatch_size=minibatch,
                        num_epochs=epochs, lr=3e-4, gamma=0.99))
    return config.build_algo()


def train(iterations: int = 20, runners: int = 1, envs: int = 64, batch: int = 4000,
          minibatch: int = 500, epochs: int = 5, address: str | None = None, out: Path | None = None,
          verbose: bool = True) -> list[dict]:
    """Run ``iterations`` PPO iterations; returns one dict per iteration
    (``env_steps``, ``return_mean``, ``time``)."""
    import ray

    started = False
    if not ray.is_initialized():
        cwd = os.getcwd()
        os.chdir(tempfile.mkdtemp())   # workers must not import a source tree's helisim
        try:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        finally:
            os.chdir(cwd)
        started = True
    t0 = time.perf_counter()
    algo = build(runners, envs, batch, minibatch, epochs)
    rows = []
    try:
        for i in range(iterations):
            r = algo.train()
            er = r.get("env_runners", {})
            rows.append({"iteration": i + 1, "env_steps": er.get("num_env_steps_sampled_lifetime"),
                         "return_mean": er.get("episode_return_mean"),
                         "time": time.perf_counter() - t0})
            if verbose:
                print(f"iteration {i + 1:3d}: {rows[-1]['env_steps']} env steps, mean return "
                      f"{rows[-1]['return_mean']}, {rows[-1]['time']:.0f} s", flush=True)
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            algo.save_to_path(str(out.resolve()))
    finally:
        algo.stop()
        if started:
            ray.shutdown()
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--iterations", type=int, default=20)
    ap.add_argument("--runners", type=int, default=1, help="EnvRunner actors")
    ap.add_argument("--envs", type=int, default=64, help="sub-environments per runner (one Batch)")
    ap.add_argument("--batch", type=int, default=4000, help="env steps per training iteration")
    ap.add_argument("--address", default=None, help="Ray cluster address (default: a local Ray)")
    ap.add_argument("--out", type=Path, default=None, help="checkpoint folder")
    args = ap.parse_args()
    train(args.iterations, args.runners, args.envs, args.batch, min(500, args.batch), 5,
          args.address, args.out)


if __name__ == "__main__":
    main()
