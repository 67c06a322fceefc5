"""Command line: ``helisim simulate`` (also ``python -m helisim``)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from ._core import HelisimError
from .helicopter import Helicopter
from .params import Params
from .simulate import TimeHistory, simulate

DEG = np.pi / 180.0


def _finish(fig, ax, title: str, path: str) -> None:
    """Grid, legends, time axis on the bottom row, title; save and close."""
    import matplotlib.pyplot as plt

    for a in ax.ravel():
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize=8)
    for a in ax[-1]:
        a.set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_rotor_stand(hist: TimeHistory, heli: Helicopter, path: str, title: str):
    """Flap and lag of every blade, thrust and power, hub moments, tip-path plane."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    nb = heli.params.N_b
    fig, ax = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    for k in range(nb):
        ax[0, 0].plot(hist.t, hist[f"beta_{k}"] / DEG, label=f"blade {k}")
        ax[0, 1].plot(hist.t, hist[f"zeta_{k}"] / DEG, label=f"blade {k}")
    ax[0, 0].set_ylabel("flap beta [deg]")
    ax[0, 1].set_ylabel("lag zeta [deg]")
    L = hist.loads
    ax[1, 0].plot(hist.t, L["thrust"], label="thrust [N]")
    ax[1, 0].axhline(heli.params.mass * heli.params.g, color="k", lw=0.8, ls="--", label="weight")
    ax[1, 0].set_ylabel("thrust [N]")
    ax[1, 1].plot(hist.t, L["power"], color="C3", label="power [W]")
    ax[1, 1].set_ylabel("main-rotor power [W]")
    ax[2, 0].plot(hist.t, L["M_MR"][:, 0], label="roll M_x")
    ax[2, 0].plot(hist.t, L["M_MR"][:, 1], label="pitch M_y")
    ax[2, 0].set_ylabel("rotor moment about CG [N m]")
    ax[2, 1].plot(hist.t, L["beta_0"] / DEG, label="coning beta_0")
    ax[2, 1].plot(hist.t, L["beta_1c"] / DEG, label="beta_1c")
    ax[2, 1].plot(hist.t, L["beta_1s"] / DEG, label="beta_1s")
    ax[2, 1].set_ylabel("tip-path plane [deg]")
    _finish(fig, ax, title, path)


def sine_sweep(t: float, t0: float, T: float, f1: float = 2.0) -> float:
    """Linear frequency sweep from 0 to f1 [Hz] over [t0, t0 + T] (0 outside)."""
    if t < t0 or t > t0 + T:
        return 0.0
    tau = t - t0
    return float(np.sin(np.pi * f1 * tau * tau / T))


def plot_flight(hist: TimeHistory, path: str, title: str):
    """Inputs, attitude, rates, velocities and rotor speed of a free flight."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    for i, n in enumerate(("theta_0", "theta_1c", "theta_1s", "theta_TR")):
        ax[0, 0].plot(hist.t, hist.u[:, i] / DEG, label=n)
    ax[0, 0].set_ylabel("controls [deg]")
    for n in ("phi", "theta", "psi"):
        ax[0, 1].plot(hist.t, hist[n] / DEG, label=n)
    ax[0, 1].set_ylabel("attitude [deg]")
    for n in ("p", "q", "r"):
        ax[1, 0].plot(hist.t, hist[n] / DEG, label=n)
    ax[1, 0].set_ylabel("body rates [deg/s]")
    for n in ("u", "v", "w"):
        ax[1, 1].plot(hist.t, hist[n], label=n)
    ax[1, 1].set_ylabel("body velocity [m/s]")
    ax[2, 0].plot(hist.t, hist["Omega"], label="Omega")
    ax[2, 0].set_ylabel("rotor speed [rad/s]")
    ax[2, 1].plot(hist.t, hist.altitude, label="altitude")
    ax[2, 1].set_ylabel("altitude [m]")
    _finish(fig, ax, title, path)


def cmd_flight(args, params) -> int:
    """The paper's dynamic test (Section 7.2): trim, then 3 s of simultaneous
    0-2 Hz sine sweeps on the four controls, open loop."""
    heli = Helicopter(params)
    engine = "off" if args.autorotation else "on"
    tr = heli.trim(V_N=args.V_N, V_Z=args.V_Z, altitude=args.altitude, engine=engine)
    lin = heli.linearize(tr, floquet_model=False).reduced
    amp = np.array([0.5, 0.5, 0.5, 1.0]) * args.amplitude * DEG
    t0 = 0.25

    def controls(t, x):
        return tr.controls + amp * sine_sweep(t, t0, args.t_end - t0)

    hist = simulate(heli, tr.state, args.t_end, u=controls, progress=args.progress,
                    engine_failure_time=0.0 if args.autorotation else None)
    summary = {
        "model": repr(heli),
        "trim": tr.summary(),
        "trim_power_W": tr.power,
        "time_to_double_s": lin.time_to_double(),
        "duration_s": float(hist.t[-1]),
        "steps": len(hist.t) - 1,
        "max_abs_attitude_deg": [float(np.max(np.abs(hist[n])) / DEG) for n in ("phi", "theta", "psi")],
        "max_abs_rates_deg_s": [float(np.max(np.abs(hist[n])) / DEG) for n in ("p", "q", "r")],
        "final_body_velocity_m_s": [float(hist[n][-1]) for n in ("u", "v", "w")],
        "final_rotor_speed_rad_s": float(hist["Omega"][-1]),
    }
    print(f"helisim: T-REX free flight from trim, 0-2 Hz sine sweeps on the four controls "
          f"(amplitudes {', '.join(f'{a / DEG:.2g}' for a in amp)} deg), open loop")
    _print_summary(summary)
    if args.plot:
        plot_flight(hist, args.plot, "T-REX: sine sweeps from trim (paper Section 7.2)")
        print(f"  plot written to {args.plot}")
    if args.json:
        Path(args.json).write_text(json.dumps(summary, indent=2) + "\n")
        print(f"  summary written to {args.json}")
    return 0


def _print_summary(summary: dict) -> None:
    for k, v in summary.items():
        if isinstance(v, float):
            v = f"{v:.4g}"
        elif isinstance(v, list):
            v = ", ".join(f"{e:.4g}" for e in v)
        print(f"  {k:<44} {v}")


def cmd_simulate(args) -> int:
    params = Params.from_file(args.params) if args.params else Params.trex()
    if args.scenario == "sine-sweep":
        return cmd_flight(args, params)
    # Rotor test stand: the body is held at hover (the tail rotor and trim
    # come with later versions), the rotor flaps and lags freely.
    heli = Helicopter(params, components={"rigid_body": False})
    x0 = heli.initial_state(altitude=args.altitude)
    t1, t2 = 0.5, 1.0
    th0, cyc = args.collective * DEG, args.cyclic * DEG

    def controls(t, x):
        return np.array([th0, cyc if t >= t2 else 0.0, cyc if t >= t1 else 0.0, 0.0])

    hist = simulate(heli, x0, args.t_end, u=controls, record_loads=True, progress=args.progress)
    rev = 2 * np.pi / params.Omega_nom
    L = hist.loads

    def rev_mean(key, t_end, col=None):
        sel = (hist.t > t_end - rev) & (hist.t <= t_end)
        v = L[key][sel]
        return float(np.mean(v if col is None else v[:, col]))

    summary = {
        "model": repr(heli),
        "duration_s": float(hist.t[-1]),
        "steps": len(hist.t) - 1,
        "collective_deg": args.collective,
        "thrust_N (hover, rev mean)": rev_mean("thrust", t1),
        "weight_N": params.mass * params.g,
        "power_W (hover, rev mean)": rev_mean("power", t1),
        "coning_deg": rev_mean("beta_0", t1) / DEG,
        "inflow_lambda_0": float(L["lambda"][-1, 0]),
        "after theta_1s step: beta_1c, beta_1s [deg]": [rev_mean("beta_1c", t2) / DEG,
                                                         rev_mean("beta_1s", t2) / DEG],
        "after theta_1s step: M_x, M_y [N m]": [rev_mean("M_MR", t2, 0), rev_mean("M_MR", t2, 1)],
        "after both steps: M_x, M_y [N m]": [rev_mean("M_MR", hist.t[-1], 0),
                                             rev_mean("M_MR", hist.t[-1], 1)],
    }
    print("helisim: T-REX main rotor on a test stand (body held at hover), "
          f"collective {args.collective} deg, cyclic steps of {args.cyclic} deg "
          f"(theta_1s at {t1} s, theta_1c at {t2} s)")
    _print_summary(summary)
    if args.plot:
        plot_rotor_stand(hist, heli, args.plot, "T-REX main rotor: collective and cyclic steps")
        print(f"  plot written to {args.plot}")
    if args.json:
        Path(args.json).write_text(json.dumps(summary, indent=2) + "\n")
        print(f"  summary written to {args.json}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="helisim", description="helisim flight-dynamics simulator")
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser("simulate", help="simulate the built-in T-REX and plot the response")
    s.add_argument("--scenario", choices=("sine-sweep", "rotor-stand"), default="sine-sweep",
                   help="sine-sweep: trim, then the paper's 0-2 Hz sweeps on all controls (default); "
                        "rotor-stand: body held, collective and cyclic steps")
    s.add_argument("--V-N", dest="V_N", type=float, default=0.0, help="trim north speed [m/s]")
    s.add_argument("--V-Z", dest="V_Z", type=float, default=0.0, help="trim climb rate [m/s], up positive")
    s.add_argument("--autorotation", action="store_true", help="trim and fly with the engine off")
    s.add_argument("--amplitude", type=float, default=1.0,
                   help="sweep amplitude scale: 0.5 deg on the main-rotor controls, 1 deg on the tail rotor")
    s.add_argument("--t-end", type=float, default=None,
                   help="duration [s] (default 3.25 for sine-sweep, 1.5 for rotor-stand)")
    s.add_argument("--altitude", type=float, default=30.0, help="altitude [m] (default 30)")
    s.add_argument("--collective", type=float, default=5.0, help="collective theta_0 [deg] (default 5)")
    s.add_argument("--cyclic", type=float, default=2.0, help="cyclic step size [deg] (default 2)")
    s.add_argument("--params", type=str, default=None, help="parameter file (.json or .toml)")
    s.add_argument("--plot", type=str, default="trex_simulation.png", help="plot file ('' for none)")
    s.add_argument("--json", type=str, default=None, help="write the summary as JSON here")
    s.add_argument("--progress", action="store_true", help="show a progress bar")
    args = ap.parse_args(argv)
    if args.t_end is None:
        args.t_end = 3.25 if args.scenario == "sine-sweep" else 1.5
    try:
        return cmd_simulate(args)
    except (ValueError, TypeError, HelisimError) as e:
        print(f"helisim: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
