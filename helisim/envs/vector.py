"""Native vector environments: all sub-environments in one batch call per step.

:class:`AutorotationVectorEnv` and :class:`HoverVectorEnv` are
:class:`gymnasium.vector.VectorEnv` subclasses over the vectorised engine
(:mod:`helisim.envs._sim`), made by
``gymnasium.make_vec(id, num_envs, vectorization_mode="vector_entry_point")``.

* ``metadata["autoreset_mode"]`` is ``AutoresetMode.NEXT_STEP`` (default): the
  step after a sub-environment's end resets it and returns its first
  observation with reward 0 and no end flags.  ``autoreset_mode=SAME_STEP``
  resets it in the same step and puts the last observation in
  ``info["final_obs"]`` and its info in ``info["final_info"]`` (what the SB3
  adapter uses).
* ``info`` is a dict of arrays, each with a ``"_key"`` boolean mask of the
  sub-environments it is set for; the end-of-episode keys (``reason``,
  ``success``, ``touchdown_*`` ...) are set where an episode ended.
* Returned arrays are copies, never views of the batch's memory.
* ``reset(seed=s)`` seeds sub-environment i with ``s + i`` (a list seeds
  each), so a vector env of one equals the single env with the same seed.
"""
from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from gymnasium.utils import seeding

from ._sim import AutorotationSim, HoverSim, Sim
from .single import STEP_KEYS, clip_obs, spaces_for


class HelisimVectorEnv(VectorEnv):
    """Base of the native vector environments."""

    sim_class: type = Sim

    def __init__(self, num_envs: int = 1, *, render_mode: str | None = None,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
                 threads: int | None = None, params=None, **sim_kwargs) -> None:
        mode = AutoresetMode(autoreset_mode) if isinstance(autoreset_mode, str) else autoreset_mode
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode must be NEXT_STEP or SAME_STEP, got {autoreset_mode!r}")
        if render_mode is not None and render_mode != "rgb_array":
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.sim = self.sim_class(num_envs, threads=threads, params=params, **sim_kwargs)
        self.num_envs = self.sim.n
        self.single_observation_space, self.single_action_space = spaces_for(self.sim)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = render_mode
        self.dt = self.sim.dt_ctrl
        self.metadata = {"autoreset_mode": mode, "render_modes": ["rgb_array"],
                         "render_fps": int(round(1.0 / self.dt))}
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._all = np.ones(self.num_envs, dtype=bool)
        self._renderers = None
        if render_mode == "rgb_array":
            from .render import Renderer

            self._renderers = [Renderer() for _ in range(self.num_envs)]

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, (int, np.integer)) \
                else list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed must be an int or a list of {self.num_envs} seeds")
            for i, s in enumerate(seeds):
                if s is not None:
                    self.sim.rngs[i], _ = seeding.np_random(int(s))
        self.sim.set_initial(options)
        self.sim.reset_envs(self._all)
        self._autoreset[:] = False
        if self._renderers is not None:
            for i, r in enumerate(self._renderers):
                r.clear_track()
                r.record(self.sim.x[i])
        return clip_obs(self.sim.observe()), {}

    @staticmethod
    def _pack(info: dict, ended: np.ndarray, active: np.ndarray) -> dict:
        out = {}
        for k, v in info.items():
            mask = active.copy() if k in STEP_KEYS else (ended & active)
            vals = np.array(v, copy=True)
            if vals.dtype == object:
                vals[~mask] = None
            else:
                vals[~mask] = 0
            out[k], out["_" + k] = vals, mask
        return out

    def step(self, actions):
        actions = np.asarray(actions, dtype=float)
        if actions.shape != (self.num_envs, 4):
            raise ValueError(f"actions must have shape ({self.num_envs}, 4), got {actions.shape}")
        mode = self.metadata["autoreset_mode"]
        if mode == AutoresetMode.NEXT_STEP:
            rs = self._autoreset.copy()
            self.sim.reset_envs(rs)
            active = ~rs
        else:
            rs = np.zeros(self.num_envs, dtype=bool)
            active = self._all
        r, term, trunc, (info, ended) = self.sim.step(actions, active)
        term, trunc = term & active, trunc & active
        obs = clip_obs(self.sim.observe())
        infos = self._pack(info, ended, active)
        done = term | trunc
        if self._renderers is not None:
            for i, rd in enumerate(self._renderers):
                if rs[i]:
                    rd.clear_track()
                rd.record(self.sim.x[i])
        if mode == AutoresetMode.NEXT_STEP:
            self._autoreset = done
        elif done.any():
            final_obs = np.empty(self.num_envs, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = obs[i].copy()
            infos["final_obs"], infos["_final_obs"] = final_obs, done.copy()
            infos["final_info"] = {k: v.copy() for k, v in infos.items() if not k.startswith("final")}
            infos["_final_info"] = done.copy()
            self.sim.reset_envs(done)
            obs = clip_obs(self.sim.observe())
        return obs, r.astype(np.float64), term, trunc, infos

    def render(self):
        """A tuple of one (H, W, 3) uint8 frame per sub-environment (use with small N)."""
        if self.render_mode != "rgb_array" or self._renderers is None:
            return None
        return tuple(rd.draw(self.sim, i) for i, rd in enumerate(self._renderers))

    def close_extras(self, **kwargs):
        self._renderers = None


class AutorotationVectorEnv(HelisimVectorEnv):
    """Native vector env of helisim/Autorotation-v0 (see :class:`helisim.envs.AutorotationEnv`)."""

    sim_class = AutorotationSim


class HoverVectorEnv(HelisimVectorEnv):
    """Native vector env of helisim/Hover-v0 (see :class:`helisim.envs.HoverEnv`)."""

    sim_class = HoverSim
