"""Vectorised simulation of N environments of one task (the engine of every env class).

The Gymnasium classes (:mod:`helisim.envs.single`, :mod:`helisim.envs.vector`)
only translate this engine's arrays into the Gymnasium API; the single env is
the engine with N = 1, so the vector env of one equals it step for step.

Conventions (see the README's RL section for the full tables):

* control period ``T = n_sub * dt`` with ``n_sub = 11`` RK4 steps of the
  model's default ``dt`` (1/24 rev, 1.852 ms): T = 20.37 ms, 49.1 Hz;
* actions ``a`` in [-1, 1]^4 (clipped) map linearly onto the Table 1
  actuator ranges: ``u = lo + (a + 1) / 2 (hi - lo)`` for
  (theta_0, theta_1c, theta_1s, theta_TR) in [-13, 13], [-6, 6], [-6, 6],
  [-20, 20] deg;
* observations float32, 21 entries, :data:`OBS_NAMES` with the scalings of
  :func:`observe`;
* gusts: one Dryden generator per environment, advanced once per control
  step at the vehicle's air-relative speed and held over the sub-steps.
"""
from __future__ import annotations

import abc

import math

import numpy as np

import helisim as hs
from helisim.state import StateIndex as S
from helisim.turbulence import step_earth_many


DEG = math.pi / 180.0

#: RK4 sub-steps of the model's default step per control step.
N_SUB = 11

#: Observation entries and their scaling (value = quantity / scale).
OBS_NAMES = (
    "sin_phi", "cos_phi", "sin_theta", "cos_theta", "sin_dpsi", "cos_dpsi",  # attitude; dpsi = psi - psi_ref
    "p/2", "q/2", "r/2",                        # body rates / (2 rad/s)
    "u/10", "v/10", "w/10",                     # body velocities / (10 m/s)
    "h/20",                                     # skid height above ground / (20 m)
    "(Omega/Omega_nom-1)/0.2",                  # rotor speed ratio
    "act_theta_0", "act_theta_1c", "act_theta_1s", "act_theta_TR",  # actuator positions, action scale
    "x18", "x19", "x20",                        # task entries (see the task classes)
)
NOBS = len(OBS_NAMES)


def t_ob(phi, theta, psi):
    """Body -> F_o rotation matrices (paper Eq. 5) for arrays of Euler angles: (n, 3, 3)."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    T = np.empty(np.shape(phi) + (3, 3))
    T[..., 0, 0] = ct * cp
    T[..., 0, 1] = sf * st * cp - cf * sp
    T[..., 0, 2] = cf * st * cp + sf * sp
    T[..., 1, 0] = ct * sp
    T[..., 1, 1] = sf * st * sp + cf * cp
    T[..., 1, 2] = cf * st * sp - sf * cp
    T[..., 2, 0] = -st
    T[..., 2, 1] = sf * ct
    T[..., 2, 2] = cf * ct
    return T


_TRIM_CACHE: dict = {}


def cached_trim(heli: hs.Helicopter, V_N: float):
    """Engine-on trim at V_N [m/s] (level, heading north, 30 m), cached per model setup."""
    key = (tuple(sorted(heli.params.to_dict().items())), tuple(sorted(heli.components.items())),
           heli.engine, heli.inflow, float(V_N))
    if key not in _TRIM_CACHE:
        _TRIM_CACHE[key] = heli.trim(V_N=float(V_N), altitude=30.0)
    return _TRIM_CACHE[key]


class Sim(abc.ABC):
    """N environments of one task on one batch.  Subclasses define the task.

    Arrays are per environment; ``reset_envs(mask)`` starts new episodes,
    ``step(actions)`` advances all running ones by one control step.
    """

    #: episode time limit [s] (truncation)
    t_max = 20.0
    components: dict = {"actuators": True}
    engine = "governed"
    #: overrides of the model's envelope (helisim.Helicopter's ``envelope``)
    envelope: dict = {}

    def __init__(self, n: int, *, threads: int | None = None, params: hs.Params | None = None) -> None:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"argument 'num_envs' must be an int >= 1, got {n!r}")
        self.n = int(n)
        self.heli = hs.Helicopter(params, components=dict(self.components), engine=self.engine,
                                  envelope=dict(self.envelope))
        P = self.heli.params
        self.P = P
        self.lo = np.array([P.theta_0_min, P.theta_1c_min, P.theta_1s_min, P.theta_TR_min])
        self.hi = np.array([P.theta_0_max, P.theta_1c_max, P.theta_1s_max, P.theta_TR_max])
        self.dt_ctrl = N_SUB * self.heli.dt_default
        self.batch = hs.Batch(self.heli, self.n, threads=threads)
        self.rngs = [np.random.default_rng() for _ in range(self.n)]
        self.t = np.zeros(self.n)
        self.wind_mean = np.zeros((self.n, 3))
        self.gust = np.zeros((self.n, 3))
        self.dryden: list = [None] * self.n
        self.psi_ref = np.zeros(self.n)
        self.pos_ref = np.zeros((self.n, 3))
        self.controls = np.zeros((self.n, 4))
        # skid end points wrt the CG, body axes (4, 3)
        self.skids = np.array([[x, y, P.skid_z] for x in (P.skid_x_front, P.skid_x_rear)
                               for y in (P.skid_y, -P.skid_y)])

    # ------------------------------------------------------------ helpers
    def action_to_controls(self, a: np.ndarray) -> np.ndarray:
        """Actions in [-1, 1] (clipped) -> actuator commands [rad], Table 1 ranges."""
        a = np.clip(a, -1.0, 1.0)
        return self.lo + (a + 1.0) * 0.5 * (self.hi - self.lo)

    def controls_to_action(self, u: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`action_to_controls` (not clipped)."""
        return 2.0 * (np.asarray(u) - self.lo) / (self.hi - self.lo) - 1.0

    def seed(self, i: int, seed) -> None:
        self.rngs[i] = np.random.default_rng(seed)

    @property
    def x(self) -> np.ndarray:
        return self.batch.state

    def skid_kinematics(self, x):
        """Heights above ground [m] (n, 4) and downward velocities [m/s] (n, 4) of the skid ends."""
        T = t_ob(x[:, S.phi], x[:, S.theta], x[:, S.psi])
        z = x[:, S.x_Z, None] + np.einsum("nj,kj->nk", T[:, 2, :], self.skids)
        V = x[:, S.u:S.w + 1]
        om = x[:, S.p:S.r + 1]
        vp = V[:, None, :] + np.cross(om[:, None, :], self.skids[None, :, :])
        vz = np.einsum("nj,nkj->nk", T[:, 2, :], vp)
        return -z, vz

    def earth_velocity(self, x) -> np.ndarray:
        """Inertial velocity in F_o (north, east, down) [m/s], (n, 3)."""
        T = t_ob(x[:, S.phi], x[:, S.theta], x[:, S.psi])
        return np.einsum("nij,nj->ni", T, x[:, S.u:S.w + 1])

    # ------------------------------------------------------------ episodes
    #: initial conditions a reset may set instead of drawing them (reset options)
    INITIAL_KEYS: tuple = ()

    def set_initial(self, options: dict | None) -> None:
        """Initial conditions for the next resets, from ``reset(options=...)``: each
        key of :attr:`INITIAL_KEYS` a scalar or one value per environment ((n,),
        "wind" (n, 3)); the others are drawn as usual.  ``None`` clears them."""
        self.forced: dict = {}
        if not options:
            return
        if not isinstance(options, dict):
            raise TypeError(f"reset options must be a dict, got {type(options).__name__}")
        unknown = set(options) - set(self.INITIAL_KEYS)
        if unknown:
            raise ValueError(f"unknown reset option(s) {sorted(unknown)}; known: {list(self.INITIAL_KEYS)}")
        for k, v in options.items():
            shape = (self.n, 3) if k == "wind" else (self.n,)
            a = np.asarray(v, dtype=float)
            try:
                a = np.broadcast_to(a, shape).copy()
            except ValueError:
                raise ValueError(f"reset option {k!r} must be a scalar or have shape {shape}, "
                                 f"got {a.shape}") from None
            if not np.all(np.isfinite(a)):
                raise ValueError(f"reset option {k!r} must be finite")
            self.forced[k] = a

    def _initial(self, key: str, i: int, draw):
        f = getattr(self, "forced", {})
        return f[key][i] if key in f else draw()

    @abc.abstractmethod
    def initial_state(self, i: int, rng: np.random.Generator) -> np.ndarray:
        """The task's own part (each task subclass defines it)."""

    def reset_envs(self, mask: np.ndarray) -> None:
        """Start new episodes in the environments of ``mask`` (bool (n,)), drawing from their RNGs."""
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return
        states = np.stack([self.initial_state(int(i), self.rngs[i]) for i in idx])
        self.batch.reset(mask, states)
        self.t[idx] = 0.0
        self.gust[idx] = 0.0
        self.controls[idx] = states[:, S.act_theta_0:S.act_theta_TR + 1]
        self.on_reset(idx)

    def on_reset(self, idx) -> None:
        pass

    def draw_weather(self, i: int, rng, height: float, wind_max: float, W20_max: float) -> None:
        """Mean wind (horizontal, uniform speed and direction) and a seeded Dryden generator."""
        ws, wd = rng.uniform(0.0, wind_max), rng.uniform(-math.pi, math.pi)
        self.wind_mean[i] = (ws * math.cos(wd), ws * math.sin(wd), 0.0)
        W20 = rng.uniform(0.0, W20_max)
        self.dryden[i] = hs.Dryden(int(rng.integers(2**63)), altitude=max(height, 3.05), W20=W20)

    def update_gusts(self, x, active) -> None:
        idx = np.flatnonzero(active)
        if idx.size == 0:
            return
        Ve = self.earth_velocity(x)[idx]
        self.gust[idx] = step_earth_many([self.dryden[i] for i in idx], Ve - self.wind_mean[idx],
                                         self.dt_ctrl)

    # ------------------------------------------------------------ stepping
    def advance(self, controls, active) -> None:
        """One control step of the batch (sub-stepped where the task needs it)."""
        self.batch.step(controls, n=N_SUB, wind=self.wind_mean + self.gust,
                        engine_failed=self.engine_failed_mask())

    def engine_failed_mask(self):
        return None

    def step(self, actions: np.ndarray, active: np.ndarray):
        """Advance the environments of ``active`` by one control step.

        Returns (reward (n,), terminated (n,), truncated (n,), ended info dict
        of arrays); rows not active are left untouched (zero reward)."""
        u = self.action_to_controls(np.asarray(actions, dtype=float))
        self.controls[active] = u[active]
        x = self.x
        self.update_gusts(x, active)
        # a vehicle not active (just reset by the vector env's autoreset) is
        # stepped too (the batch steps all) but then put back where it was
        idle = ~active
        keep = x[idle].copy() if idle.any() else None
        self.advance(self.controls, active)
        if keep is not None:
            self.batch.reset(idle, keep)
        self.t[active] += self.dt_ctrl
        return self.evaluate(active)

    @abc.abstractmethod
    def evaluate(self, active):
        """The task's own part (each task subclass defines it)."""

    # ------------------------------------------------------------ observation
    def observe(self) -> np.ndarray:
        """Observations (n, 21) float64 (not clipped; the env clips to the space)."""
        x = self.x
        o = np.empty((self.n, NOBS))
        o[:, 0], o[:, 1] = np.sin(x[:, S.phi]), np.cos(x[:, S.phi])
        o[:, 2], o[:, 3] = np.sin(x[:, S.theta]), np.cos(x[:, S.theta])
        dpsi = x[:, S.psi] - self.psi_ref
        o[:, 4], o[:, 5] = np.sin(dpsi), np.cos(dpsi)
        o[:, 6:9] = x[:, S.p:S.r + 1] / 2.0
        o[:, 9:12] = x[:, S.u:S.w + 1] / 10.0
        o[:, 12] = (-x[:, S.x_Z] - self.P.skid_z) / 20.0
        o[:, 13] = (x[:, S.Omega] / self.P.Omega_nom - 1.0) / 0.2
        o[:, 14:18] = self.controls_to_action(x[:, S.act_theta_0:S.act_theta_TR + 1])
        o[:, 18:21] = self.task_obs(x)
        return o

    @abc.abstractmethod
    def task_obs(self, x) -> np.ndarray:
        """The task's own part (each task subclass defines it)."""

    #: observation bounds (scaled units): sin/cos and actuators in [-1, 1], the rest +-10
    @staticmethod
    def obs_bounds():
        hi = np.full(NOBS, 10.0, dtype=np.float32)
        hi[0:6] = 1.0
        hi[14:18] = 1.0
        return -hi, hi


# ---------------------------------------------------------------- Autorotation
class AutorotationSim(Sim):
    """Engine failure at a randomised point of trimmed flight; land on the skids.

    Episode start (drawn from the environment's RNG): CG height
    ``height_range`` [m], airspeed ``speed_range`` [m/s] (the engine-on
    trim at the nearest of 4, 6, ... 12 m/s with u shifted to the drawn
    speed), heading uniform, mean wind uniform in speed 0..``wind_max`` and
    direction, Dryden turbulence of W20 uniform in 0..``W20_max`` [m/s].  The
    engine fails at t = 0 (shaft power decays, Eq. 71).  Actuator dynamics
    (rate limits) and skid ground contact are on.
    """

    t_max = 30.0
    components = {"actuators": True, "ground_contact": True}
    engine = "governed"
    # the task grades the touchdown itself (crash_sink, crash_speed, ... below): the C
    # core's crash check would stop the vehicle at contact before it is recorded
    envelope = {"crash": False}

    speed_grid: tuple[float, ...] = (4.0, 6.0, 8.0, 10.0, 12.0)
    height_range = (25.0, 50.0)
    speed_range = (4.0, 12.0)
    wind_max = 3.0
    W20_max = 5.0

    # limits (documented in the README)
    omega_min, omega_max = 0.70, 1.20      # rotor speed ratio in the air
    att_max_air = 60.0 * DEG               # |phi|, |theta| in the air (loss of control)
    sink_crash = 2.0                       # touchdown sink rate [m/s] (csrc/ground.c crash_speed)
    vh_crash = 4.0                         # horizontal ground speed at touchdown [m/s]
    phi_crash, theta_crash = 15.0 * DEG, 20.0 * DEG   # attitude at touchdown
    tip_over = 30.0 * DEG                  # |phi| or |theta| on the ground
    settle_speed = 0.25                    # CG speed to count as settled [m/s]
    settle_rate = 0.3                      # body rate to count as settled [rad/s]
    settle_time_max = 3.0                  # on the ground without settling -> "not_settled"

    REASONS = ("", "landed", "crash_sink", "crash_speed", "crash_attitude", "crash_tipover",
               "rotor_low", "rotor_high", "attitude", "envelope", "not_settled", "timeout")

    INITIAL_KEYS = ("height", "speed", "heading", "wind", "W20")

    def __init__(self, n: int, *, speed_grid=None, **kw) -> None:
        super().__init__(n, **kw)
        if speed_grid is not None:
            grid = tuple(float(v) for v in np.atleast_1d(speed_grid))
            if not grid or not all(np.isfinite(grid)) or min(grid) < 0:
                raise ValueError(f"speed_grid must be finite speeds >= 0 m/s, got {speed_grid!r}")
            self.speed_grid = grid
        self.trims = [cached_trim(self.heli, v) for v in self.speed_grid]
        n = self.n
        self._failed = np.ones(n, dtype=bool)   # the engine fails at t = 0
        self.touched = np.zeros(n, bool)
        self.t_touch = np.zeros(n)
        self.vz_prev = np.zeros((n, 4))
        self.td = {k: np.zeros(n) for k in ("sink_rate", "horizontal_speed", "phi", "theta",
                                            "Omega_ratio")}

    def engine_failed_mask(self):
        return self._failed

    def initial_state(self, i, rng):
        h = self._initial("height", i, lambda: rng.uniform(*self.height_range))
        V = self._initial("speed", i, lambda: rng.uniform(*self.speed_range))
        psi = self._initial("heading", i, lambda: rng.uniform(-math.pi, math.pi))
        tr = self.trims[int(np.argmin(np.abs(np.array(self.speed_grid) - V)))]
        x = tr.state.copy()
        x[S.u] += V - tr.V_N
        x[S.x_N] = x[S.x_E] = 0.0
        x[S.x_Z] = -h
        x[S.psi] = psi
        self.draw_weather(i, rng, h, self.wind_max, self.W20_max)
        f = getattr(self, "forced", {})
        if "wind" in f:
            self.wind_mean[i] = f["wind"][i]
        if "W20" in f:
            self.dryden[i] = hs.Dryden(int(rng.integers(2**63)), altitude=max(h, 3.05),
                                       W20=float(f["W20"][i]))
        T = t_ob(x[S.phi], x[S.theta], x[S.psi])
        x[S.u:S.w + 1] += T.T @ self.wind_mean[i]   # same air-relative motion as the trim
        self.psi_ref[i] = psi
        return x

    def on_reset(self, idx):
        self.touched[idx] = False
        self.t_touch[idx] = 0.0
        for v in self.td.values():
            v[idx] = 0.0
        _, vz = self.skid_kinematics(self.x[idx])
        self.vz_prev[idx] = vz

    def advance(self, controls, active):
        wind = self.wind_mean + self.gust
        ef = self.engine_failed_mask()
        h, vz = self.skid_kinematics(self.x)
        reach = h.min(axis=1) - np.maximum(vz.max(axis=1), 0.0) * 1.5 * self.dt_ctrl - 0.05
        near = active & ~self.touched & (reach < 0.0)
        if not near.any():
            self.batch.step(controls, n=N_SUB, wind=wind, engine_failed=ef)
            return
        # sub-step one RK4 step at a time to catch the first contact and take
        # the skid sink rate of the last step before it (the spring-damper
        # brakes the skid within a step after contact)
        for _ in range(N_SUB):
            self.vz_prev[near] = vz[near]
            self.batch.step(controls, n=1, wind=wind, engine_failed=ef)
            h, vz = self.skid_kinematics(self.x)
            new = near & ~self.touched & (h.min(axis=1) <= 0.0)
            if new.any():
                self.touchdown(new, h)

    def touchdown(self, new, h):
        x = self.x
        for i in np.flatnonzero(new):
            pts = h[i] <= 0.0
            self.td["sink_rate"][i] = self.vz_prev[i][pts].max()
        Ve = self.earth_velocity(x[new])
        self.td["horizontal_speed"][new] = np.hypot(Ve[:, 0], Ve[:, 1])
        self.td["phi"][new] = x[new, S.phi]
        self.td["theta"][new] = x[new, S.theta]
        self.td["Omega_ratio"][new] = x[new, S.Omega] / self.P.Omega_nom
        self.touched[new] = True
        self.t_touch[new] = self.t[new] + self.dt_ctrl   # within this control step

    def task_obs(self, x):
        Ve = self.earth_velocity(x)
        return np.stack([self.t / 10.0, Ve[:, 2] / 10.0, np.hypot(Ve[:, 0], Ve[:, 1]) / 10.0], axis=1)

    def evaluate(self, active):
        x = self.x
        P = self.P
        n = self.n
        reason = np.zeros(n, dtype=np.int64)
        R = {r: k for k, r in enumerate(self.REASONS)}
        om = x[:, S.Omega] / P.Omega_nom
        phi, th = x[:, S.phi], x[:, S.theta]

        def put(cond, name):
            sel = active & (reason == 0) & cond
            reason[sel] = R[name]

        put(self.batch.status != 0, "envelope")
        air = ~self.touched
        # touchdown checks, at the first contact (touched this step)
        first = self.touched & (np.abs(self.t_touch - self.t) < 0.5 * self.dt_ctrl)
        put(first & (self.td["sink_rate"] > self.sink_crash), "crash_sink")
        put(first & (self.td["horizontal_speed"] > self.vh_crash), "crash_speed")
        put(first & ((np.abs(self.td["phi"]) > self.phi_crash)
                     | (np.abs(self.td["theta"]) > self.theta_crash)), "crash_attitude")
        put(air & (om < self.omega_min), "rotor_low")
        put(air & (om > self.omega_max), "rotor_high")
        put(air & ((np.abs(phi) > self.att_max_air) | (np.abs(th) > self.att_max_air)), "attitude")
        ground = self.touched
        put(ground & ((np.abs(phi) > self.tip_over) | (np.abs(th) > self.tip_over)), "crash_tipover")
        h, _ = self.skid_kinematics(x)
        speed = np.linalg.norm(x[:, S.u:S.w + 1], axis=1)
        rates = np.linalg.norm(x[:, S.p:S.r + 1], axis=1)
        settled = ground & (h.max(axis=1) <= 0.0) & (speed < self.settle_speed) & (rates < self.settle_rate)
        put(settled, "landed")
        put(ground & (self.t - self.t_touch > self.settle_time_max), "not_settled")
        put(self.t >= self.t_max - 1e-9, "timeout")

        # reward, term by term (README): per second of flight
        dt = self.dt_ctrl
        r = -dt * (((om - 1.0) / 0.1) ** 2 + 0.5 * (phi**2 + th**2) / 0.25**2
                   + 0.1 * np.sum(x[:, S.p:S.r + 1] ** 2, axis=1))
        r[first & active] += -2.0 * self.td["sink_rate"][first & active] \
            - 1.0 * self.td["horizontal_speed"][first & active]
        success = reason == R["landed"]
        fail = (reason != 0) & ~success & (reason != R["timeout"])
        r[success] += 10.0
        r[fail] -= 10.0
        r[~active] = 0.0
        truncated = reason == R["timeout"]
        terminated = (reason != 0) & ~truncated
        info = self.end_info(reason, success)
        return r, terminated, truncated, info

    def end_info(self, reason, success):
        x = self.x
        return {
            "reason": np.array([self.REASONS[k] for k in reason], dtype=object),
            "success": success,
            "touchdown": self.touched.copy(),
            "touchdown_sink_rate": self.td["sink_rate"].copy(),
            "touchdown_horizontal_speed": self.td["horizontal_speed"].copy(),
            "touchdown_phi": self.td["phi"].copy(),
            "touchdown_theta": self.td["theta"].copy(),
            "touchdown_Omega_ratio": self.td["Omega_ratio"].copy(),
            "Omega_ratio": x[:, S.Omega] / self.P.Omega_nom,
            "height": -x[:, S.x_Z] - self.P.skid_z,
            "time": self.t.copy(),
        }, reason != 0


# ---------------------------------------------------------------- Hover
class HoverSim(Sim):
    """Hold position and heading from a trimmed hover under wind and Dryden turbulence.

    Episode start: the still-air hover trim at a CG height in
    ``height_range`` [m], heading uniform; mean wind (a disturbance: the trim
    is the still-air one) uniform in speed 0..``wind_max`` [m/s] and
    direction, Dryden W20 uniform in 0..``W20_max``.  Target: the initial
    position and heading.  Actuator dynamics on, governed rotor speed.
    """

    t_max = 10.0
    components = {"actuators": True}
    engine = "governed"
    height_range = (10.0, 30.0)
    wind_max = 3.0
    W20_max = 5.0
    pos_max = 10.0          # position error that ends the episode [m]
    att_max = 45.0 * DEG    # |phi|, |theta| that ends the episode
    h_min = 1.0             # skid height that ends the episode [m]
    success_pos = 3.0       # success: max position error over the episode [m]
    success_psi = 15.0 * DEG

    REASONS = ("", "drift", "attitude", "ground", "envelope", "timeout")

    def __init__(self, n: int, **kw) -> None:
        super().__init__(n, **kw)
        self.trim = cached_trim(self.heli, 0.0)
        self.err_max = np.zeros(self.n)
        self.psi_err_max = np.zeros(self.n)

    def initial_state(self, i, rng):
        h = rng.uniform(*self.height_range)
        psi = rng.uniform(-math.pi, math.pi)
        x = self.trim.state.copy()
        x[S.x_N] = x[S.x_E] = 0.0
        x[S.x_Z] = -h
        x[S.psi] = psi
        self.draw_weather(i, rng, h, self.wind_max, self.W20_max)
        self.psi_ref[i] = psi
        self.pos_ref[i] = (0.0, 0.0, -h)
        return x

    def on_reset(self, idx):
        self.err_max[idx] = 0.0
        self.psi_err_max[idx] = 0.0

    def pos_error_heading(self, x):
        """Target minus position in the target-heading frame: forward, right, up [m], (n, 3)."""
        d = self.pos_ref - x[:, S.x_N:S.x_Z + 1]
        c, s = np.cos(self.psi_ref), np.sin(self.psi_ref)
        return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], -d[:, 2]], axis=1)

    def task_obs(self, x):
        return self.pos_error_heading(x) / 5.0

    def evaluate(self, active):
        x = self.x
        n = self.n
        R = {r: k for k, r in enumerate(self.REASONS)}
        reason = np.zeros(n, dtype=np.int64)

        def put(cond, name):
            sel = active & (reason == 0) & cond
            reason[sel] = R[name]

        e = self.pos_error_heading(x)
        err = np.linalg.norm(e, axis=1)
        dpsi = np.angle(np.exp(1j * (x[:, S.psi] - self.psi_ref)))
        self.err_max[active] = np.maximum(self.err_max[active], err[active])
        self.psi_err_max[active] = np.maximum(self.psi_err_max[active], np.abs(dpsi[active]))
        put(self.batch.status != 0, "envelope")
        put(err > self.pos_max, "drift")
        put((np.abs(x[:, S.phi]) > self.att_max) | (np.abs(x[:, S.theta]) > self.att_max), "attitude")
        put(-x[:, S.x_Z] - self.P.skid_z < self.h_min, "ground")
        put(self.t >= self.t_max - 1e-9, "timeout")
        V = x[:, S.u:S.w + 1]
        w = x[:, S.p:S.r + 1]
        r = (1.0 - np.minimum(err**2 / 9.0, 1.0) - 0.3 * np.minimum(dpsi**2 / 0.09, 1.0)
             - 0.1 * np.minimum(np.sum(V**2, axis=1) / 4.0, 1.0)
             - 0.1 * np.minimum(np.sum(w**2, axis=1), 1.0))
        truncated = reason == R["timeout"]
        terminated = (reason != 0) & ~truncated
        r[terminated] -= 50.0
        r[~active] = 0.0
        success = truncated & (self.err_max <= self.success_pos) & (self.psi_err_max <= self.success_psi)
        info = {
            "reason": np.array([self.REASONS[k] for k in reason], dtype=object),
            "success": success,
            "position_error_max": self.err_max.copy(),
            "heading_error_max": self.psi_err_max.copy(),
            "Omega_ratio": x[:, S.Omega] / self.P.Omega_nom,
            "height": -x[:, S.x_Z] - self.P.skid_z,
            "time": self.t.copy(),
        }
        return r, terminated, truncated, (info, reason != 0)
