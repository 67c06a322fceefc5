"""Time-domain simulation: :func:`simulate` and the :class:`TimeHistory` it returns."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .helicopter import Helicopter

from typing import Any, Union

#: A constant vector, a callable f(t [s], x) -> vector, or None.
Signal = Union[Callable[[float, np.ndarray], Any], np.ndarray, list, tuple, None]


def _signal(value, name: str, size: int):
    """Turn a constant or a callable f(t, x) into a callable returning a checked vector."""
    if value is None:
        return lambda t, x: None
    if callable(value):
        def f(t, x):
            out = np.asarray(value(t, x), dtype=float)
            if out.shape != (size,):
                raise ValueError(f"{name}(t, x) must return shape ({size},), got {out.shape}")
            return out
        return f
    const = np.asarray(value, dtype=float)
    if const.shape != (size,):
        raise ValueError(f"argument '{name}' must have shape ({size},) or be a callable f(t, x)")
    return lambda t, x: const


#: Loads recorded by ``simulate(..., record_loads=True)``: scalars and 3-vectors.
LOAD_KEYS = ("thrust", "torque", "power", "C_T", "mu", "mu_z", "beta_0", "beta_1c", "beta_1s",
             "F_MR", "M_MR", "F_MR_aero", "M_MR_aero_hub", "lambda", "k_ground",
             "power_TR", "torque_shaft", "kinetic_energy", "spring_energy")


@dataclass(frozen=True)
class TimeHistory:
    """Recorded simulation: times ``t`` [s] (n,), states ``x`` (n, nx), controls ``u`` (n, 4).

    ``hist["theta"]`` returns one state's time history by name.  ``loads`` maps
    the names of :data:`LOAD_KEYS` to arrays (n,) or (n, 3) when the run
    recorded them (see :meth:`helisim.Helicopter.loads` for their meaning).
    ``ground`` (with the ``ground_contact`` component on) maps
    :data:`GROUND_KEYS` to arrays (n,): skid ends in contact, the largest sink
    rate of a skid end in contact [m/s] and the crash flag (touchdown faster
    than ``params.crash_speed``).  ``stop_reason`` says why a run ended early
    (``simulate(..., stop_on=...)``), None when it ran to ``t_end``.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    state_names: tuple[str, ...]
    loads: dict | None = None
    ground: dict | None = None
    stop_reason: str | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.x[:, self.state_names.index(name)]
        except ValueError:
            raise KeyError(f"no state named {name!r}; known: {', '.join(self.state_names)}") from None

    @property
    def altitude(self) -> np.ndarray:
        """Height above the ground [m] (= -x_Z)."""
        return -self["x_Z"]

    @property
    def sink_rate(self) -> np.ndarray:
        """Sink rate of the CG [m/s], positive down (the F_o z velocity, from the state)."""
        from . import _core
        from .state import StateIndex as S

        return np.array([(_core.T_ob(xk[S.phi], xk[S.theta], xk[S.psi]) @ xk[S.u:S.w + 1])[2]
                         for xk in self.x])

    @property
    def crashed(self) -> bool:
        """True when a recorded step flagged a crash (needs the ground_contact component)."""
        return bool(self.ground is not None and np.any(self.ground["crash"]))

    def to_dataframe(self):
        """The history as a pandas DataFrame indexed by time ``t`` [s]: one column per state,
        control, recorded load (3-vectors as ``name_x``, ``name_y``, ``name_z``) and ground
        quantity, plus ``sink_rate``.  Needs pandas (``pip install helisim[dataframe]``)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("TimeHistory.to_dataframe needs pandas: pip install 'helisim[dataframe]'") from None
        from .state import CONTROL_NAMES

        cols = {n: self.x[:, i] for i, n in enumerate(self.state_names)}
        cols.update({n: self.u[:, i] for i, n in enumerate(CONTROL_NAMES)})
        for k, v in (self.loads or {}).items():
            if v.ndim == 2:
                for j, ax in enumerate("xyz"):
                    cols[f"{k}_{ax}"] = v[:, j]
            else:
                cols[k] = v
        for k, v in (self.ground or {}).items():
            cols[k] = v
        cols["sink_rate"] = self.sink_rate
        return pd.DataFrame(cols, index=pd.Index(self.t, name="t"))

    def plot(self, path: str | Path | None = None, *, title: str = "helisim simulation"):
        """Plot attitude, rates, body velocities and position against time.

        Returns the matplotlib Figure; saves it to ``path`` when given (PNG, PDF, SVG).
        """
        import matplotlib

        if path is not None:
            matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
        deg = 180.0 / np.pi
        panels = [
            (axes[0, 0], ("phi", "theta", "psi"), deg, "attitude [deg]"),
            (axes[0, 1], ("p", "q", "r"), deg, "body rates [deg/s]"),
            (axes[1, 0], ("u", "v", "w"), 1.0, "body velocity [m/s]"),
        ]
        for ax, names, scale, label in panels:
            for n in names:
                ax.plot(self.t, self[n] * scale, label=n)
            ax.set_ylabel(label)
            ax.legend(loc="best", fontsize=8)
            ax.grid(True, alpha=0.3)
        ax = axes[1, 1]
        ax.plot(self.t, self["x_N"], label="x_N")
        ax.plot(self.t, self["x_E"], label="x_E")
        ax.plot(self.t, self.altitude, label="altitude")
        ax.set_ylabel("position [m]")
        ax.legend(loc="best", fontsize=8)
        ax.grid(True, alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("time [s]")
        fig.suptitle(title)
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=110)
        return fig


#: Ground quantities recorded with the ground_contact component on.
GROUND_KEYS = ("ground_contacts", "contact_sink_rate", "crash")

#: Named stop conditions of ``simulate(stop_on=...)``.
STOP_CONDITIONS = ("ground_contact", "crash")


def simulate(heli: Helicopter, x0, t_end: float, *, u: Signal = None, dt: float | None = None,
             force: Signal = None, moment: Signal = None, wind: Signal = None,
             record_every: int = 1, record_loads: bool = False,
             engine_failure_time: float | None = None, turbulence=None,
             stop_on=None, progress: bool = False) -> TimeHistory:
    """Integrate from ``x0`` for ``t_end`` seconds with fixed RK4 steps.

    Parameters
    ----------
    heli : Helicopter
    x0 : array_like (nx,)
        Initial state.
    t_end : float
        Duration [s], > 0.
    u : array_like (4,) or callable f(t, x) -> (4,), optional
        Controls [rad]; zero when omitted.  Callables are sampled once per step
        (zero-order hold over the step).
    dt : float, optional
        Step [s]; default 1/24 rotor revolution.
    force, moment : array_like (3,) or callable, optional
        External body-axis force [N] and moment [N m] (disturbances).
    wind : array_like (3,) or callable, optional
        Wind in F_E [m/s].
    record_every : int
        Keep every k-th step.
    record_loads : bool
        Also record the rotor loads and diagnostics (:data:`LOAD_KEYS`) at
        the recorded steps.
    engine_failure_time : float, optional
        Time [s] at which the engine fails (from then on the shaft power
        decays, Eq. 71); never when omitted.
    turbulence : helisim.turbulence.Dryden, optional
        Gust generator; its gusts are added to ``wind`` (held over each step).
    stop_on : {"ground_contact", "crash"} or callable f(t, x) -> bool, optional
        End the run after the first step at which a skid end touches the ground
        (or a touchdown is a crash; both need the ``ground_contact`` component)
        or the callable returns True; that step is recorded and
        ``TimeHistory.stop_reason`` names the condition.
    progress : bool
        Show a tqdm progress bar.
    """
    if not isinstance(heli, Helicopter):
        raise TypeError("heli must be a helisim.Helicopter")
    if not np.isfinite(t_end) or t_end <= 0:
        raise ValueError(f"argument 't_end' must be a finite duration > 0 s, got {t_end!r}")
    t_fail = np.inf if engine_failure_time is None else float(engine_failure_time)
    if np.isnan(t_fail):
        raise ValueError("argument 'engine_failure_time' must be a time [s] or None")
    if not isinstance(record_every, int) or record_every < 1:
        raise ValueError(f"argument 'record_every' must be an int >= 1, got {record_every!r}")
    dt = heli.dt_default if dt is None else float(dt)
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f"argument 'dt' must be > 0 s, got {dt!r}")
    n = int(np.ceil(t_end / dt - 1e-9))
    ground_on = heli.components["ground_contact"]
    if stop_on is not None and not callable(stop_on):
        if stop_on not in STOP_CONDITIONS:
            raise ValueError(f"argument 'stop_on' must be one of {', '.join(map(repr, STOP_CONDITIONS))} "
                             f"or a callable f(t, x) -> bool, got {stop_on!r}")
        if not ground_on:
            raise ValueError(f"stop_on={stop_on!r} needs the skids: Helicopter(components="
                             "{'ground_contact': True})")
    uf = _signal(np.zeros(4) if u is None else u, "u", 4)
    ff, mf = _signal(force, "force", 3), _signal(moment, "moment", 3)
    wmean = _signal(np.zeros(3) if wind is None else wind, "wind", 3)
    if turbulence is not None:
        from . import _core
        from .state import StateIndex as S
        from .turbulence import Dryden

        if not isinstance(turbulence, Dryden):
            raise TypeError("turbulence must be a helisim.turbulence.Dryden")
        gust = {"t": None, "g": np.zeros(3)}

        def wf(t, x):
            if gust["t"] != t:   # one draw per step, reused within it
                T = _core.T_ob(x[S.phi], x[S.theta], x[S.psi])
                v_rel = T @ x[S.u:S.w + 1] - wmean(t, x)
                gust["g"] = turbulence.step_earth(v_rel, dt)
                gust["t"] = t
            return wmean(t, x) + gust["g"]
    else:
        wf = wmean

    x = np.array(x0, dtype=float)
    ts, xs, us = [0.0], [x.copy()], [uf(0.0, x)]
    ls, gs = [], []

    def record_loads_at(t, x, uk):
        if record_loads or ground_on:
            L = heli.loads(x, uk, t=t, force=ff(t, x), moment=mf(t, x), wind=wf(t, x),
                           engine_failed=t >= t_fail)
            if record_loads:
                ls.append({k: L[k] for k in LOAD_KEYS})
            if ground_on:
                gs.append((L["ground_contacts"], L["sink_rate"], L["crash"]))

    def ground_now(t, x, uk):
        L = heli.loads(x, uk, t=t, force=ff(t, x), moment=mf(t, x), wind=wf(t, x),
                       engine_failed=t >= t_fail)
        return L["ground_contacts"], L["sink_rate"], L["crash"]

    record_loads_at(0.0, x, us[0])
    steps = range(n)
    if progress:
        from tqdm.auto import tqdm

        steps = tqdm(steps, desc="simulate", unit="step")
    t = 0.0
    reason = None
    for k in steps:
        uk = uf(t, x)
        x = heli.step(x, uk, dt, 1, t=t, force=ff(t, x), moment=mf(t, x), wind=wf(t, x),
                      engine_failed=t >= t_fail)
        t = (k + 1) * dt
        if stop_on is not None:
            if callable(stop_on):
                if stop_on(t, x):
                    reason = getattr(stop_on, "__name__", "callable")
            else:
                g = ground_now(t, x, uk)
                if (stop_on == "ground_contact" and g[0] > 0) or (stop_on == "crash" and g[2]):
                    reason = stop_on
        if (k + 1) % record_every == 0 or k == n - 1 or reason is not None:
            ts.append(t)
            xs.append(x.copy())
            us.append(uk)
            record_loads_at(t, x, uk)
        if reason is not None:
            break
    loads = None
    if record_loads:
        loads = {k: np.array([row[k] for row in ls]) for k in LOAD_KEYS}
    ground = None
    if ground_on:
        ground = {"ground_contacts": np.array([g[0] for g in gs], dtype=int),
                  "contact_sink_rate": np.array([g[1] for g in gs], dtype=float),
                  "crash": np.array([g[2] for g in gs], dtype=bool)}
    return TimeHistory(np.array(ts), np.array(xs), np.array(us), heli.state_names, loads, ground, reason)
