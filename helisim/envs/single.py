"""Single Gymnasium environments: :class:`AutorotationEnv`, :class:`HoverEnv`.

Each is the vectorised engine (:mod:`helisim.envs._sim`) with one vehicle,
so ``gymnasium.make_vec(id, 1, vectorization_mode="vector_entry_point")``
gives the same numbers step for step.  Spaces, scalings, rewards and ends of
episode are documented in the README's RL section and in the task classes
:class:`~helisim.envs._sim.AutorotationSim` and :class:`~helisim.envs._sim.HoverSim`.
"""
from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ._sim import N_SUB, AutorotationSim, HoverSim, Sim

#: info keys present at every step (the others only at the end of an episode)
STEP_KEYS = ("time", "height", "Omega_ratio")


def spaces_for(sim: Sim):
    lo, hi = Sim.obs_bounds()
    obs = spaces.Box(lo, hi, dtype=np.float32)
    act = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
    return obs, act


def clip_obs(o: np.ndarray) -> np.ndarray:
    """float32 observations clipped to the space (only an envelope exit's last one can need it)."""
    lo, hi = Sim.obs_bounds()
    return np.clip(o, lo, hi).astype(np.float32)


class HelisimEnv(gym.Env):
    """Base of the single environments (one vehicle of the vectorised engine)."""

    sim_class: type = Sim
    metadata = {"render_modes": ["rgb_array"], "render_fps": 49}

    def __init__(self, render_mode: str | None = None, params=None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.sim = self.sim_class(1, params=params)
        self.observation_space, self.action_space = spaces_for(self.sim)
        self.dt = self.sim.dt_ctrl
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / self.dt)))
        self._renderer = None
        if render_mode == "rgb_array":
            from .render import Renderer

            self._renderer = Renderer()   # records the ground track from the first reset
        self._one = np.ones(1, dtype=bool)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.sim.rngs[0] = self.np_random
        self.sim.reset_envs(self._one)
        if self._renderer is not None:
            self._renderer.clear_track()
            self._renderer.record(self.sim.x[0])
        return clip_obs(self.sim.observe()[0]), {}

    def step(self, action):
        a = np.asarray(action, dtype=float).reshape(1, 4)
        r, term, trunc, (info, ended) = self.sim.step(a, self._one)
        obs = clip_obs(self.sim.observe()[0])
        out = {k: (v[0].item() if isinstance(v[0], np.generic) else v[0]) for k, v in info.items()
               if ended[0] or k in STEP_KEYS}
        if self._renderer is not None:
            self._renderer.record(self.sim.x[0])
        return obs, float(r[0]), bool(term[0]), bool(trunc[0]), out

    def render(self):
        if self.render_mode != "rgb_array" or self._renderer is None:
            return None
        return self._renderer.draw(self.sim, 0)

    def close(self):
        self._renderer = None


class AutorotationEnv(HelisimEnv):
    """helisim/Autorotation-v0: engine failure at a randomised flight point; glide, flare, land.

    Observation (21 float32): the common 18 entries (see
    :data:`helisim.envs._sim.OBS_NAMES`) then time since the failure / 10 s,
    earth vertical speed (down positive) / 10 m/s, horizontal ground speed /
    10 m/s.  Action: the four actuator commands in [-1, 1].  Control period
    11 RK4 steps = 20.37 ms.  Ends: "landed" (success), "crash_sink",
    "crash_speed", "crash_attitude", "crash_tipover", "rotor_low",
    "rotor_high", "attitude", "envelope", "not_settled" (terminated) or
    "timeout" after 30 s (truncated); ``info["reason"]``.
    """

    sim_class = AutorotationSim


class HoverEnv(HelisimEnv):
    """helisim/Hover-v0: hold position and heading from a trimmed hover under wind and turbulence.

    Observation: the common 18 entries then the position error (target minus
    position) in the target-heading frame (forward, right, up) / 5 m.  Ends:
    "drift" (> 10 m), "attitude" (> 45 deg), "ground", "envelope"
    (terminated), "timeout" after 10 s (truncated); success: reached the
    time-out with the position error never above 3 m and the heading error
    never above 15 deg.
    """

    sim_class = HoverSim


__all__ = ["AutorotationEnv", "HoverEnv", "HelisimEnv", "N_SUB"]
