"""Ray RLlib trains PPO on the native vector env for a few iterations on a local Ray
(examples/rllib_autorotation.py, the same code a cluster run uses)."""
from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest

pytest.importorskip("ray.rllib", reason="RLlib is not installed (pip install 'ray[rllib]')")
pytest.importorskip("torch", reason="RLlib's PPO needs torch (pip install torch==2.13.0)")

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "rllib_autorotation.py"


def test_rllib_ppo_trains_on_the_native_vector_env(tmp_path):
    spec = importlib.util.spec_from_file_location("rllib_autorotation", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rows = mod.train(iterations=2, runners=1, envs=8, batch=1000, minibatch=250, epochs=1,
                     out=tmp_path / "ckpt", verbose=False)
    assert len(rows) == 2
    # the env runner sampled the requested batches from the helisim vector env
    assert rows[0]["env_steps"] >= 1000 and rows[1]["env_steps"] >= 2000
    # episodes ended within the two iterations (250 control steps, 5 s of flight, per
    # sub-env: an untrained policy crashes within a few seconds) and gave a finite return
    assert rows[1]["return_mean"] is not None and math.isfinite(rows[1]["return_mean"])
    assert any((tmp_path / "ckpt").iterdir())
