"""Baseline policies and seeded evaluation through the native vector env.

A policy here is a callable ``policy(obs, venv) -> actions``: ``obs`` (N, 21)
float32 from the vector env, ``venv`` the vector env (a policy may read the
documented observation only; the scripted and LQR controllers use nothing
else), actions (N, 4) in [-1, 1].

* :func:`do_nothing`: all actions zero (mid-range commands); it must crash.
* :class:`ScriptedAutorotation`: entry with collective down, rotor-speed
  hold with collective, glide-speed hold with longitudinal cyclic, wings
  level with lateral cyclic, flare and cushion at heights.
* :class:`LQRHover`: LQR state feedback from the revolution-averaged
  linearization of the hover trim (:func:`helisim.linearize`), position
  error integrated in the heading frame.
* :func:`evaluate`: success rate and touchdown statistics over seeded
  episodes (episode k seeded with ``seed0 + k``).
"""
from __future__ import annotations

from typing import Any

import math

import numpy as np

from ._sim import DEG


def do_nothing(obs, venv):
    """All four actions zero: every command at the middle of its Table 1 range."""
    return np.zeros((obs.shape[0], 4))


def evaluate(env_id: str, policy, episodes: int = 1000, *, num_envs: int = 100, seed0: int = 0,
             progress: bool = True, **env_kwargs) -> dict:
    """Run ``episodes`` seeded episodes (episode k: ``reset(seed=seed0 + k)``) through the vector env.

    Episodes run in chunks of ``num_envs`` sub-environments; each chunk runs
    until all its episodes ended.  Returns a dict of per-episode arrays
    (``success``, ``reason``, ``return``, ``length``, the ``touchdown_*``
    values where the task has them) and ``success_rate``.
    """
    import gymnasium

    venv = gymnasium.make_vec(env_id, min(num_envs, episodes), vectorization_mode="vector_entry_point",
                              **env_kwargs)
    out: dict = {}
    rows = []
    chunks = range(0, episodes, venv.num_envs)
    if progress:
        from tqdm.auto import tqdm

        chunks = tqdm(chunks, desc=f"evaluate {env_id}", unit="chunk")
    for c in chunks:
        n = min(venv.num_envs, episodes - c)
        obs, _ = venv.reset(seed=c + seed0)
        if hasattr(policy, "reset"):
            policy.reset(venv)
        live = np.ones(venv.num_envs, dtype=bool)
        live[n:] = False
        ret = np.zeros(venv.num_envs)
        length = np.zeros(venv.num_envs, dtype=int)
        ends: list = [None] * venv.num_envs
        while live.any():
            act = np.asarray(policy(obs, venv), dtype=float)
            obs, r, term, trunc, info = venv.step(act)
            ret[live] += r[live]
            length[live] += 1
            done = (term | trunc) & live
            for i in np.flatnonzero(done):
                ends[i] = {k: info[k][i] for k in info if not k.startswith("_") and info["_" + k][i]}
            live &= ~done
        for j in range(n):
            rows.append(dict(ends[j], **{"return": ret[j], "length": length[j]}))
    venv.close()
    keys = rows[0].keys()
    for k in keys:
        vals = [row.get(k) for row in rows]
        out[k] = np.array(vals, dtype=object if k == "reason" else float)
    out["success"] = out["success"].astype(bool)
    out["success_rate"] = float(np.mean(out["success"]))
    reasons, counts = np.unique(out["reason"].astype(str), return_counts=True)
    out["reasons"] = dict(zip(reasons.tolist(), counts.tolist()))
    return out


# ------------------------------------------------------------------ LQR design
def _c2d(A: np.ndarray, B: np.ndarray, T: float):
    """Zero-order-hold discretisation: exp([[A, B], [0, 0]] T) by scaling and squaring of a Taylor series."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A * T, B * T
    s = max(0, int(np.ceil(np.log2(max(float(np.linalg.norm(M, 1)), 1e-12)))) + 4)
    Ms = M / 2.0**s
    E, term = np.eye(n + m), np.eye(n + m)
    for k in range(1, 16):      # ||Ms|| < 1/16: 16 terms, truncation < 1e-30
        term = term @ Ms / k
        E = E + term
    for _ in range(s):
        E = E @ E
    return E[:n, :n], E[:n, n:]


def dlqr(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, *, tol: float = 1e-10,
         max_iter: int = 200000) -> np.ndarray:
    """Discrete LQR gain K (u = -K x) by Riccati iteration to a fixed point.

    Raises RuntimeError when the iteration does not converge (an unstabilisable pair)."""
    P = Q.copy()
    for _ in range(max_iter):
        BtP = B.T @ P
        K = np.linalg.solve(R + BtP @ B, BtP @ A)
        Pn = Q + A.T @ P @ (A - B @ K)
        Pn = 0.5 * (Pn + Pn.T)
        if np.max(np.abs(Pn - P)) <= tol * max(1.0, np.max(np.abs(Pn))):
            return K
        P = Pn
    raise RuntimeError("discrete Riccati iteration did not converge")


def decode(obs: np.ndarray) -> dict:
    """Physical quantities from the observation (inverse of the documented scalings)."""
    o = np.asarray(obs, dtype=float)
    return {
        "phi": np.arctan2(o[:, 0], o[:, 1]), "theta": np.arctan2(o[:, 2], o[:, 3]),
        "dpsi": np.arctan2(o[:, 4], o[:, 5]),
        "pqr": o[:, 6:9] * 2.0, "uvw": o[:, 9:12] * 10.0, "h": o[:, 12] * 20.0,
        "Omega_ratio": 1.0 + 0.2 * o[:, 13], "act": o[:, 14:18], "x": o[:, 18:21],
    }


# ------------------------------------------------------------------ autorotation
class ScriptedAutorotation:
    """Scripted autorotation: collective on rotor speed, LQR cyclic and pedal on a flight-path schedule.

    * Entry and glide: collective ``theta_0 = theta_0_glide + k_Omega (Omega/Omega_nom - Omega_ref)``
      (the rotor-speed hold drops the collective as soon as the rotor slows);
      cyclic and tail rotor by LQR state feedback (the revolution-averaged
      linearization of the steady autorotation at ``V_glide``, ZOH
      discretised at the control period) on the body velocities, rates and
      attitude, tracking forward speed ``V_glide``, zero side speed and yaw
      rate, the trim attitude.
    * Flare below ``h_flare`` [m] (skid height): forward-speed reference 0 and
      pitch reference ``theta_flare``: the rotor speeds up and the sink rate
      falls.
    * Cushion below ``h_cushion``: level pitch reference and collective up
      in proportion to the sink rate above ``sink_target``.
    """

    def __init__(self, V_glide: float = 10.0, h_flare: float = 6.0, h_cushion: float = 2.0,
                 theta_flare: float = 25.0 * DEG, Omega_ref: float = 1.0, k_Omega: float = 0.3,
                 k_cushion: float = 0.03, sink_target: float = 0.5, flare_fade: float = 4.0) -> None:
        self.V_glide, self.h_flare, self.h_cushion = V_glide, h_flare, h_cushion
        self.theta_flare, self.Omega_ref, self.k_Omega = theta_flare, Omega_ref, k_Omega
        self.k_cushion, self.sink_target = k_cushion, sink_target
        self.flare_fade = flare_fade   # flare pitch fades below this forward speed [m/s] (0: never)
        self.du_max = 2.0                                    # forward-speed error used [m/s]
        self.theta_0_glide_range = (-5.0 * DEG, 10.0 * DEG)  # rotor-speed hold authority
        self._design: dict[str, Any] | None = None

    def design(self, sim) -> None:
        """Trim the steady autorotation at V_glide, linearize, and compute the LQR gain."""
        heli = sim.heli
        tr = heli.trim(V_N=self.V_glide, V_Z=-6.0, engine="off")
        lin = heli.linearize(tr, floquet_model=False).reduced
        keep = [lin.states.index(s) for s in ("u", "v", "w", "p", "q", "r", "phi", "theta")]
        A = lin.A[np.ix_(keep, keep)]
        B = lin.B[keep][:, [1, 2, 3]]
        Ad, Bd = _c2d(A, B, sim.dt_ctrl)
        Q = np.diag(1.0 / np.array([2.0, 1.0, 4.0, 0.5, 0.5, 0.3, 0.1, 0.1]) ** 2)
        R = np.diag(1.0 / np.array([2.0 * DEG, 2.0 * DEG, 5.0 * DEG]) ** 2)
        self._design = dict(K=dlqr(Ad, Bd, Q, R), trim=tr, lo=sim.lo, hi=sim.hi, sim=sim)

    def reset(self, venv) -> None:
        if self._design is None:
            self.design(venv.sim)

    def __call__(self, obs, venv):
        if self._design is None:
            self.design(venv.sim)
        d = self._design
        sim = d["sim"]
        tr = d["trim"]
        o = decode(obs)
        n = obs.shape[0]
        h = o["h"]
        sink = obs[:, 19] * 10.0
        flare = h < self.h_flare
        cushion = h < self.h_cushion
        u_ref = np.where(flare, 0.0, self.V_glide)
        th_fl = self.theta_flare * (np.clip(o["uvw"][:, 0] / self.flare_fade, 0.0, 1.0)
                                    if self.flare_fade > 0 else 1.0)
        th_ref = np.where(cushion, 0.0, np.where(flare, th_fl, tr.theta))
        xs = np.column_stack([np.clip(o["uvw"][:, 0] - u_ref, -self.du_max, self.du_max), o["uvw"][:, 1], o["uvw"][:, 2] - tr.state[5],
                              o["pqr"], o["phi"] - tr.phi, o["theta"] - th_ref])
        cyc = tr.controls[[1, 2, 3]] - xs @ d["K"].T
        th0 = tr.controls[0] + self.k_Omega * (o["Omega_ratio"] - self.Omega_ref)
        th0 = np.clip(th0, *self.theta_0_glide_range)
        th0 = th0 + np.where(cushion, self.k_cushion * np.maximum(sink - self.sink_target, 0.0) / 0.1, 0.0)
        u = np.column_stack([th0, cyc])
        return sim.controls_to_action(u).clip(-1.0, 1.0).reshape(n, 4)


# ------------------------------------------------------------------ hover
class LQRHover:
    """LQR position and heading hold about the hover trim.

    The revolution-averaged linear model of the hover trim (states u, v, w,
    p, q, r, phi, theta, psi; :func:`helisim.linearize`) is extended with the
    position relative to the target in the target-heading frame (its rate is
    the body velocity rotated by the trim attitude), discretised (ZOH) at
    the control period, and an LQR gain computed with Bryson weights: 1 m
    position, 1 m/s velocity, 0.5 rad/s rates, 0.2 rad attitude, 0.1 rad
    heading; 2 deg main-rotor and 5 deg tail-rotor commands.  The control is
    ``u = u_trim - K dx``, dx from the observation.
    """

    def __init__(self) -> None:
        self._design: dict[str, Any] | None = None

    def design(self, sim) -> None:
        from ._sim import t_ob

        tr = sim.trim
        lin = sim.heli.linearize(tr, floquet_model=False).reduced
        A9, B9 = lin.A, lin.B
        A = np.zeros((12, 12))
        B = np.zeros((12, 4))
        A[:9, :9], B[:9] = A9, B9
        A[9:12, 0:3] = t_ob(tr.phi, tr.theta, 0.0)
        Ad, Bd = _c2d(A, B, sim.dt_ctrl)
        Q = np.diag(1.0 / np.array([1.0, 1.0, 1.0, 0.5, 0.5, 0.5, 0.2, 0.2, 0.1, 1.0, 1.0, 1.0]) ** 2)
        R = np.diag(1.0 / np.array([2.0 * DEG, 2.0 * DEG, 2.0 * DEG, 5.0 * DEG]) ** 2)
        self._design = dict(K=dlqr(Ad, Bd, Q, R), trim=tr, sim=sim)

    def reset(self, venv) -> None:
        if self._design is None:
            self.design(venv.sim)

    def __call__(self, obs, venv):
        if self._design is None:
            self.design(venv.sim)
        d = self._design
        tr = d["trim"]
        o = decode(obs)
        e = o["x"] * 5.0      # target minus position: forward, right, up [m]
        dx = np.column_stack([o["uvw"] - tr.state[3:6], o["pqr"], o["phi"] - tr.phi,
                              o["theta"] - tr.theta, o["dpsi"], -e[:, 0], -e[:, 1], e[:, 2]])
        u = tr.controls - dx @ d["K"].T
        return d["sim"].controls_to_action(u).clip(-1.0, 1.0)
