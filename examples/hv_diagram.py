"""The T-REX's height-velocity ("dead man's curve") diagram, computed with
helisim.distributed on Ray.

An engine failure at every (height, forward speed) point of a grid, flown
down by the scripted autorotation controller
(helisim.envs.baselines.ScriptedAutorotation) in the Autorotation-v0
environment without wind or turbulence; each case lands or crashes by the
environment's touchdown gate.  The diagram is the set of points from which
the landing succeeds.

    python examples/hv_diagram.py                  # 2050 cases, local Ray (all cores)
    python examples/hv_diagram.py --address auto   # on a running Ray cluster
    python examples/hv_diagram.py --heights 10 --speeds 6   # a quick look

Writes examples/results/hv_diagram.csv (one row per case: inputs and
outcomes) and hv_diagram.png, and prints the wall time.  The chunks are
checkpointed in examples/results/hv_chunks/, so an interrupted run resumes.
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def grid(n_h: int, n_v: int):
    import pandas as pd

    heights = np.round(np.geomspace(0.5, 60.0, n_h), 3)
    speeds = np.round(np.linspace(0.0, 20.0, n_v), 3)
    H, V = np.meshgrid(heights, speeds, indexing="ij")
    return pd.DataFrame({"height": H.ravel(), "speed": V.ravel(),
                         "seed": np.arange(H.size)}).rename_axis("case")


def plot(table, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = np.unique(table.height)
    v = np.unique(table.speed)
    ok = table.pivot(index="height", columns="speed", values="success").reindex(index=h, columns=v)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.pcolormesh(v, h, ok.to_numpy(float), cmap="RdYlGn", vmin=0, vmax=1, shading="nearest")
    ax.set_yscale("log")
    ax.set_xlabel("forward speed at the engine failure [m/s]")
    ax.set_ylabel("height of the CG at the failure [m]")
    ax.set_title("T-REX height-velocity diagram (scripted autorotation)\n"
                 "green: lands within the touchdown gate; red: crash")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--heights", type=int, default=50)
    ap.add_argument("--speeds", type=int, default=41)
    ap.add_argument("--chunk-size", type=int, default=128)
    ap.add_argument("--address", default=None, help="Ray cluster address (default: start a local Ray)")
    ap.add_argument("--out", type=Path, default=HERE / "results")
    args = ap.parse_args()
    import ray

    from helisim import distributed as hd
    from helisim.studies import engine_failure_chunk, worker_cache

    study = grid(args.heights, args.speeds)
    cwd = os.getcwd()
    os.chdir(tempfile.mkdtemp())        # Ray workers must not import a source tree's helisim
    ray.init(address=args.address, include_dashboard=False, log_to_driver=False)
    os.chdir(cwd)
    t0 = time.perf_counter()
    res = hd.run_study(study, engine_failure_chunk, {}, chunk_size=args.chunk_size,
                       init_fn=worker_cache, checkpoint=args.out / "hv_chunks")
    wall = time.perf_counter() - t0
    ray.shutdown()
    for f in res.failures:
        print(f)
    args.out.mkdir(parents=True, exist_ok=True)
    res.table.to_csv(args.out / "hv_diagram.csv")
    plot(res.table, args.out / "hv_diagram.png")
    print(f"{len(res.table)} cases in {wall:.0f} s ({len(res.table) / wall:.1f} cases/s; "
          f"{res.chunks_resumed} chunks resumed); success rate {res.table.success.mean():.2f}")
    print(res.table.groupby("reason").size().to_string())


if __name__ == "__main__":
    main()
