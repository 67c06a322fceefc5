"""The paper's dynamic test scenarios (Section 7.2) and comparisons of model variants.

- :func:`sine_sweep`, :func:`doublet`, :func:`step`: input shapes [-] (unit amplitude).
- :data:`FIG12_CASES`: the three initial conditions of the paper's Fig. 12
  (hover, V_N = 10 m/s, steady autorotation at (V_N, V_Z) = (6, -6) m/s).
- :func:`sweep_response`: trim, then 0-2 Hz simultaneous sine sweeps on the four
  controls, open loop (the paper's validation input).
- :func:`engine_failure`: trim, then the engine fails (shaft power decays, Eq. 71).
- :func:`variant_vaf`: VAF of model variants (e.g. uniform vs dynamic inflow, lag
  dynamics on/off) against a reference model on the same scenario, per state.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .helicopter import Helicopter
from .simulate import TimeHistory, simulate

DEG = np.pi / 180.0

#: Fig. 12's initial conditions: V_N, V_Z [m/s] (V_Z up) and the engine.
FIG12_CASES = {
    "hover": {"V_N": 0.0, "V_Z": 0.0, "engine": "on"},
    "forward_10": {"V_N": 10.0, "V_Z": 0.0, "engine": "on"},
    "autorotation": {"V_N": 6.0, "V_Z": -6.0, "engine": "off"},
}

#: Sweep amplitudes [rad] on theta_0, theta_1c, theta_1s, theta_TR (main-rotor 0.5 deg, tail 1 deg).
SWEEP_AMPLITUDE = np.array([0.5, 0.5, 0.5, 1.0]) * DEG

#: States compared by default (rigid body and rotor speed).
COMPARED = ("u", "v", "w", "p", "q", "r", "phi", "theta", "Omega")


def sine_sweep(t: float, t0: float, T: float, f1: float = 2.0) -> float:
    """Linear frequency sweep from 0 to f1 [Hz] over [t0, t0 + T] (0 outside), unit amplitude."""
    if t < t0 or t > t0 + T:
        return 0.0
    tau = t - t0
    return float(np.sin(np.pi * f1 * tau * tau / T))


def doublet(t: float, t0: float, width: float) -> float:
    """+1 on [t0, t0 + width), -1 on [t0 + width, t0 + 2 width), else 0."""
    if t0 <= t < t0 + width:
        return 1.0
    if t0 + width <= t < t0 + 2 * width:
        return -1.0
    return 0.0


def step(t: float, t0: float) -> float:
    """0 before t0, 1 from t0 on."""
    return 1.0 if t >= t0 else 0.0


def _trim(heli: Helicopter, case, altitude):
    c: dict[str, Any] = FIG12_CASES[case] if isinstance(case, str) else dict(case)
    return heli.trim(V_N=c["V_N"], V_Z=c["V_Z"], engine=c["engine"], altitude=altitude), c


def sweep_response(heli: Helicopter, case="hover", *, t_end: float = 3.25, t0: float = 0.25,
                   amplitude=SWEEP_AMPLITUDE, altitude: float = 50.0) -> TimeHistory:
    """Trim at ``case`` (a :data:`FIG12_CASES` name or a dict V_N, V_Z, engine), then
    simultaneous 0-2 Hz sine sweeps of ``amplitude`` [rad] on the four controls over
    [t0, t_end] [s], open loop; the engine stays off in the autorotation case."""
    tr, c = _trim(heli, case, altitude)
    amp = np.asarray(amplitude, dtype=float)

    def u(t, x):
        return tr.controls + amp * sine_sweep(t, t0, t_end - t0)

    return simulate(heli, tr.state, t_end, u=u,
                    engine_failure_time=0.0 if c["engine"] == "off" else None)


def engine_failure(heli: Helicopter, *, V_N: float = 0.0, t_fail: float = 0.5, t_end: float = 3.0,
                   collective_delay: float | None = None, collective=None, altitude: float = 50.0):
    """Trim in level flight at ``V_N`` [m/s], then the engine fails at ``t_fail`` [s].

    With ``collective_delay`` [s] the collective moves to ``collective`` [rad] (default:
    the steady-autorotation collective at (V_N, -6) m/s) that long after the failure, the
    pilot's reaction; otherwise the controls stay at trim.  Returns (trim, history)."""
    tr = heli.trim(V_N=V_N, altitude=altitude)
    target = tr.controls.copy()
    if collective_delay is not None:
        if collective is None:
            collective = heli.trim(V_N=max(V_N, 6.0), V_Z=-6.0, engine="off").theta_0
        target[0] = collective

    def u(t, x):
        if collective_delay is not None and t >= t_fail + collective_delay:
            return target
        return tr.controls

    return tr, simulate(heli, tr.state, t_end, u=u, engine_failure_time=t_fail)


def variant_vaf(reference: Helicopter, variants: dict, case="hover", *, names=COMPARED,
                **kwargs) -> dict:
    """VAF [%] per state of each variant's sweep response against the reference model's.

    ``variants``: {label: Helicopter}.  Each model is trimmed at ``case`` itself (its own
    trim), then flown through the same sweeps (:func:`sweep_response`, ``kwargs``).  The
    VAF is computed on the deviations from trim.  Returns {label: {state: VAF}}."""
    from .validation import vaf

    ref = sweep_response(reference, case, **kwargs)
    out: dict[str, dict[str, float]] = {}
    for label, heli in variants.items():
        h = sweep_response(heli, case, **kwargs)
        n = min(len(ref.t), len(h.t))
        out[label] = {}
        for s in names:
            a, b = ref[s][:n] - ref[s][0], h[s][:n] - h[s][0]
            out[label][s] = vaf(a, b) if np.var(a) > 0 else float("nan")
    return out


def lag_locked(params, frequency: float = 2.0):
    """``params`` with the lag motion stiffened (a lag spring for about ``frequency``/rev;
    the lag damper kept): the "lag dynamics off" variant, a stiff-in-plane blade instead
    of the soft lag hinge.  2/rev: with the lag-body (yaw) coupling of the T-REX, stiffer
    springs (3/rev and more) make the fixed-step trim and RK4 at 24 steps/rev fail, and
    so does a larger damper when the rotor turns freely (its fast rotor-hub mode, about
    -K_D_zeta N_b / I_hub, must stay inside RK4's stability limit)."""
    from .helicopter import Helicopter as _H

    d = _H(params).derived
    return params.replace(K_S_zeta=frequency ** 2 * d["I_beta"] * params.Omega_nom ** 2)
