"""Gymnasium environments on the helisim batch (needs the ``rl`` extra: gymnasium).

Registered when :mod:`helisim` is imported (if gymnasium is installed):

* ``"helisim/Hover-v0"``: hold position and heading from a trimmed hover;
* ``"helisim/Autorotation-v0"``: engine failure at a randomised flight
  point; enter autorotation, keep the rotor speed, glide, flare, land.

``gymnasium.make(id)`` gives the single env, ``gymnasium.make_vec(id, n,
vectorization_mode="vector_entry_point")`` the native vector env stepping all
sub-environments in one batch call.  :mod:`helisim.envs.sb3` adapts the
vector env to Stable-Baselines3; :mod:`helisim.envs.baselines` holds the
scripted autorotation and LQR hover controllers.  This package uses only
the public helisim API (``helisim.Batch``, ``Helicopter``), never ``_core``.
"""
from __future__ import annotations

import gymnasium

from .single import AutorotationEnv, HoverEnv
from .vector import AutorotationVectorEnv, HoverVectorEnv

ENV_IDS = ("helisim/Hover-v0", "helisim/Autorotation-v0")


def register() -> None:
    """Register the environments with Gymnasium (idempotent)."""
    specs = {
        "helisim/Hover-v0": ("helisim.envs.single:HoverEnv", "helisim.envs.vector:HoverVectorEnv"),
        "helisim/Autorotation-v0": ("helisim.envs.single:AutorotationEnv",
                                    "helisim.envs.vector:AutorotationVectorEnv"),
    }
    for env_id, (entry, vec_entry) in specs.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry, vector_entry_point=vec_entry,
                               disable_env_checker=False)


register()

__all__ = ["AutorotationEnv", "AutorotationVectorEnv", "ENV_IDS", "HoverEnv", "HoverVectorEnv",
           "register"]
