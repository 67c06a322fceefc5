"""Stable-Baselines3 adapter: :class:`SB3VecEnv` over a native helisim vector env.

SB3 does not take a Gymnasium ``VectorEnv``; it wants its own ``VecEnv``
with same-step autoreset.  :class:`SB3VecEnv` runs the native vector env in
``AutoresetMode.SAME_STEP`` (still one batch call per step) and translates:
when a sub-environment's episode ends, the returned observation is already
the next episode's first one, ``infos[i]["terminal_observation"]`` holds the
last one and ``infos[i]["TimeLimit.truncated"]`` is True for a time-out
(truncated and not terminated); the end-of-episode info (``reason``,
``success``, ``touchdown_*`` ...) is copied into ``infos[i]`` too.
Needs the ``rl`` extra (stable-baselines3).
"""
from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv


class SB3VecEnv(VecEnv):
    """SB3 ``VecEnv`` over ``gymnasium.make_vec(env_id, num_envs, vectorization_mode="vector_entry_point")``.

    Parameters
    ----------
    env_id : str
        "helisim/Autorotation-v0" or "helisim/Hover-v0".
    num_envs : int
        Number of sub-environments (all stepped in one batch call).
    **kwargs
        Passed to the vector env (``threads``, ``params``, ``render_mode``).
    """

    def __init__(self, env_id: str = "helisim/Autorotation-v0", num_envs: int = 8, **kwargs) -> None:
        kwargs["autoreset_mode"] = AutoresetMode.SAME_STEP
        self.venv = gymnasium.make_vec(env_id, num_envs, vectorization_mode="vector_entry_point",
                                       **kwargs)
        self.render_mode = self.venv.render_mode
        super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self._actions: np.ndarray | None = None

    def reset(self):
        seeds = self._seeds if any(s is not None for s in self._seeds) else None
        if seeds is not None:
            # an unseeded sub-env keeps its stream: draw it a seed from that stream
            seeds = [s if s is not None else int(self.venv.sim.rngs[i].integers(2**31))
                     for i, s in enumerate(seeds)]
        obs, _ = self.venv.reset(seed=seeds)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions, dtype=float).reshape(self.num_envs, -1)

    def step_wait(self):
        obs, rew, term, trunc, info = self.venv.step(self._actions)
        dones = term | trunc
        infos = [{} for _ in range(self.num_envs)]
        if dones.any():
            final = info["final_info"]
            for i in np.flatnonzero(dones):
                d = infos[i]
                d["terminal_observation"] = info["final_obs"][i]
                d["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
                for k, v in final.items():
                    if not k.startswith("_") and final["_" + k][i]:
                        d[k] = v[i].item() if isinstance(v[i], np.generic) else v[i]
        return obs, rew.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name, indices=None):
        return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        f = getattr(self.venv, method_name)
        return [f(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]

    def get_images(self):
        frames = self.venv.render()
        return list(frames) if frames is not None else [None] * self.num_envs
