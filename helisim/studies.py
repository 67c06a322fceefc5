"""Chunk functions for Monte-Carlo studies (:func:`helisim.distributed.run_study`).

Each takes the study's shared ``constants`` (a dict) and a chunk of rows (a
pandas DataFrame) and returns one outcome row per case, stepping all of the
chunk's vehicles together in one :class:`helisim.Batch`.  They are plain
module-level functions so that Ray can ship them to its workers, and they
are deterministic: a chunk gives the same outcomes wherever it runs.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .batch import Batch
from .helicopter import Helicopter
from .params import Params
from .state import StateIndex as S

__all__ = ["collective_step_chunk", "engine_failure_chunk", "model_from_constants", "worker_cache"]


def model_from_constants(constants: dict, **kw) -> Helicopter:
    """The study's helicopter: ``constants["params"]`` (a dict of parameter
    overrides of the T-REX, default none), components and engine options."""
    params = constants.get("params", {})
    if not isinstance(params, dict):
        raise TypeError(f"constants['params'] must be a dict of overrides, got {type(params).__name__}")
    return Helicopter(Params.trex(**params), components=constants.get("components"), **kw)


def worker_cache(constants: dict) -> dict:
    """Per-worker state for the chunk functions (``init_fn`` of
    :func:`helisim.distributed.run_study`): models and trims built on first
    use and reused by every later chunk on the same worker."""
    return {}


def _trimmed(cache: dict, constants: dict, P_max: float):
    key = ("limited", float(P_max))
    if key not in cache:
        c = dict(constants)
        c["params"] = {**constants.get("params", {}), "P_max": float(P_max)}
        heli = model_from_constants(c, engine="limited")
        cache[key] = (heli, heli.trim())
    return cache[key]


def collective_step_chunk(constants: dict, rows, cache: dict | None = None):
    """Collective steps from a trimmed hover: climb rate and rotor droop.

    Rows: ``dtheta_0`` [deg] collective step, ``P_max`` [W] engine power
    limit (the "limited" engine: the rotor droops when the demand exceeds
    it).  Constants: ``duration`` [s] (default 1.0), ``params``, ``threads``
    (of each chunk's Batch; default 1, one Ray worker per core).
    Outcomes: ``climb_rate`` [m/s] at the end (up positive), ``Omega_min``
    [rad/s] over the run, ``status`` (the batch status name).  ``cache``:
    see :func:`worker_cache` (the model and trim per engine limit are built
    once per worker instead of once per chunk).
    """
    import pandas as pd

    for col in ("dtheta_0", "P_max"):
        if col not in rows:
            raise KeyError(f"the study needs a column {col!r}")
    dth = np.radians(rows["dtheta_0"].to_numpy(float))
    P_max = rows["P_max"].to_numpy(float)
    if not np.all(np.isfinite(dth)) or not np.all(np.isfinite(P_max)) or np.any(P_max <= 0):
        bad = rows.index[~(np.isfinite(dth) & np.isfinite(P_max) & (P_max > 0))].tolist()
        raise ValueError(f"rows {bad}: dtheta_0 must be finite and P_max finite and > 0 W")
    duration = float(constants.get("duration", 1.0))
    n = len(rows)
    out: dict[str, Any] = {"climb_rate": np.zeros(n), "Omega_min": np.zeros(n), "status": [""] * n}
    # one batch per distinct engine limit (the limit is a model parameter)
    for P in np.unique(P_max):
        idx = np.flatnonzero(P_max == P)
        heli, tr = _trimmed({} if cache is None else cache, constants, P)
        b = Batch.from_trim(heli, tr, len(idx), threads=constants.get("threads", 1))
        b.state[:, S.P_shaft] = tr.power
        u = np.tile(tr.controls, (len(idx), 1))
        u[:, 0] += dth[idx]
        steps = max(1, int(round(duration / heli.dt_default)))
        om_min = b["Omega"].copy()
        for _ in range(steps // 12):
            b.step(u, n=12)
            om_min = np.minimum(om_min, b["Omega"])
        x = b.state
        # climb rate: minus the down component of the earth-axis velocity
        from ._core import T_ob

        climb = np.array([-(T_ob(*xi[[S.phi, S.theta, S.psi]]) @ xi[[S.u, S.v, S.w]])[2] for xi in x])
        out["climb_rate"][idx] = climb
        out["Omega_min"][idx] = om_min
        for j, k in enumerate(idx):
            out["status"][k] = "ok" if b.status[j] == 0 else f"status {int(b.status[j])}"
    return pd.DataFrame(out)


def engine_failure_chunk(constants: dict, rows, cache: dict | None = None):
    """Engine failure from trimmed level flight, flown down by the scripted
    autorotation controller: the touchdown outcome of each case.

    Rows: ``height`` [m] (CG height above the ground at the failure),
    ``speed`` [m/s] (forward speed of the trimmed flight; trims are made at
    each distinct speed of the chunk), optional ``heading`` [rad] (default
    0), ``wind_N``, ``wind_E`` [m/s] (default 0), ``W20`` [m/s] (Dryden
    turbulence, default 0) and ``seed`` (default: the row's position).
    Constants: ``params`` (T-REX overrides), ``controller`` (keyword
    arguments of :class:`helisim.envs.baselines.ScriptedAutorotation`),
    ``threads`` (default 1).

    Runs the chunk as one ``helisim/Autorotation-v0`` vector environment
    (one helisim.Batch; actuator rate limits and skid contact on, the engine
    fails at t = 0).  Outcomes: ``success`` (the environment's landing gate),
    ``reason`` (how the episode ended), ``sink_rate`` and
    ``horizontal_speed`` at touchdown [m/s], ``Omega_min`` [rad/s] (lowest
    rotor speed), ``time`` [s] (episode length).
    """
    import pandas as pd

    from .envs.baselines import ScriptedAutorotation
    from .envs.vector import AutorotationVectorEnv

    for col in ("height", "speed"):
        if col not in rows:
            raise KeyError(f"the study needs a column {col!r}")
    n = len(rows)
    h = rows["height"].to_numpy(float)
    V = rows["speed"].to_numpy(float)
    bad = ~(np.isfinite(h) & np.isfinite(V) & (h > 0) & (V >= 0))
    if bad.any():
        raise ValueError(f"rows {rows.index[bad].tolist()}: height must be > 0 m and speed >= 0 m/s")
    get = lambda c, d: rows[c].to_numpy(float) if c in rows else np.full(n, d)  # noqa: E731
    wind = np.column_stack([get("wind_N", 0.0), get("wind_E", 0.0), np.zeros(n)])
    seeds = [int(s) for s in (rows["seed"] if "seed" in rows else range(n))]
    grid = tuple(sorted(set(V.tolist())))
    params = constants.get("params") or {}
    key = ("autorotation", grid, tuple(sorted(params.items())), n)
    cache = {} if cache is None else cache
    if key not in cache:
        venv = AutorotationVectorEnv(n, threads=constants.get("threads", 1),
                                     params=Params.trex(**params) if params else None,
                                     speed_grid=grid)
        ctrl_key = ("controller", tuple(sorted((constants.get("controller") or {}).items())))
        if ctrl_key not in cache:
            cache[ctrl_key] = ScriptedAutorotation(**(constants.get("controller") or {}))
        cache[key] = (venv, cache[ctrl_key])
    venv, policy = cache[key]
    obs, _ = venv.reset(seed=seeds, options={"height": h, "speed": V, "heading": get("heading", 0.0),
                                              "wind": wind, "W20": get("W20", 0.0)})
    policy.reset(venv)
    live = np.ones(n, dtype=bool)
    out = {"success": np.zeros(n, bool), "reason": [""] * n, "sink_rate": np.full(n, np.nan),
           "horizontal_speed": np.full(n, np.nan), "Omega_min": venv.sim.batch["Omega"].copy(),
           "time": np.zeros(n)}
    steps = 0
    while live.any():
        obs, _, term, trunc, info = venv.step(policy(obs, venv))
        steps += 1
        out["Omega_min"][live] = np.minimum(out["Omega_min"][live], venv.sim.batch["Omega"][live])
        done = (term | trunc) & live
        for i in np.flatnonzero(done):
            out["success"][i] = bool(info["success"][i])
            out["reason"][i] = str(info["reason"][i])
            for k, col in (("touchdown_sink_rate", "sink_rate"),
                           ("touchdown_horizontal_speed", "horizontal_speed")):
                if k in info and info["_" + k][i]:
                    out[col][i] = float(info[k][i])
            out["time"][i] = steps * venv.dt
        live &= ~done
    return pd.DataFrame(out)
