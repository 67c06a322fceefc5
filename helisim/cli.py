"""Command line (also ``python -m helisim``).

``helisim simulate`` (the paper's sine sweeps or the rotor stand), ``helisim trim``,
``helisim sweep``, ``helisim linearize``, ``helisim validate bo105`` and
``helisim --version``.  ``--model trex|bo105`` picks a built-in vehicle (or
``--params FILE``); ``--output FILE.csv|.json`` writes the results.  Bad
arguments, a missing file or a failed trim print one line ``helisim: error: ...``
and exit with status 2.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from ._core import HelisimError
from .helicopter import Helicopter
from .params import Params
from .scenarios import sine_sweep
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


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``helisim: error: ...``, exit status 2)."""

    def error(self, message):
        print(f"helisim: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(2)


def _vehicle(args):
    """The Helicopter of --model / --params."""
    if getattr(args, "params", None):
        path = Path(args.params)
        if not path.is_file():
            raise ValueError(f"parameter file not found: {path}")
        return Helicopter(Params.from_file(path))
    if args.model == "bo105":
        from . import bo105

        return bo105.helicopter()
    return Helicopter()


def _write_rows(path: str, rows: list[dict], meta: dict | None = None) -> None:
    """Rows of {column: value} as CSV (header from the first row) or JSON (with meta)."""
    p = Path(path)
    if p.suffix == ".json":
        p.write_text(json.dumps({**(meta or {}), "rows": rows}, indent=2) + "\n")
    elif p.suffix == ".csv":
        import csv

        with open(p, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    else:
        raise ValueError(f"--output must end in .csv or .json, got {p.name!r}")
    print(f"  written to {p}")


def _trim_row(tr) -> dict:
    c = tr.controls / DEG
    return {"V_N": tr.V_N, "V_E": tr.V_E, "V_Z": tr.V_Z, "theta_0_deg": c[0], "theta_1c_deg": c[1],
            "theta_1s_deg": c[2], "theta_TR_deg": c[3], "phi_deg": tr.phi / DEG, "theta_deg": tr.theta / DEG,
            "Omega": tr.Omega, "power_W": tr.power, "power_TR_W": tr.power_TR,
            "residual": tr.residual_norm, "iterations": tr.iterations}


def cmd_trim(args) -> int:
    heli = _vehicle(args)
    tr = heli.trim(V_N=args.V_N, V_E=args.V_E, V_Z=args.V_Z, altitude=args.altitude, engine=args.engine)
    print(f"helisim: {args.model if not args.params else args.params} {tr.summary()}")
    if args.output:
        _write_rows(args.output, [_trim_row(tr)], {"model": repr(heli)})
    return 0


def cmd_sweep(args) -> int:
    from .trim import trim_sweep

    heli = _vehicle(args)
    if not args.step > 0:
        raise ValueError(f"--step must be > 0, got {args.step}")
    values = np.arange(args.start, args.stop + 0.5 * args.step, args.step)
    sw = trim_sweep(heli, args.axis, values, progress=args.progress, altitude=args.altitude,
                    engine=args.engine)
    rows = [_trim_row(r) for r in sw.results]
    print(f"helisim: trim sweep along {args.axis}, {len(rows)} points")
    print(f"  {args.axis:>7} {'theta_0':>8} {'theta_1c':>8} {'theta_1s':>8} {'theta_TR':>8} "
          f"{'phi':>7} {'theta':>7} {'P [W]':>10}")
    for r in rows:
        print(f"  {r[args.axis]:7.2f} {r['theta_0_deg']:8.3f} {r['theta_1c_deg']:8.3f} {r['theta_1s_deg']:8.3f} "
              f"{r['theta_TR_deg']:8.3f} {r['phi_deg']:7.3f} {r['theta_deg']:7.3f} {r['power_W']:10.1f}")
    if args.plot:
        sw.plot(args.plot)
        print(f"  plot written to {args.plot}")
    if args.output:
        _write_rows(args.output, rows, {"model": repr(heli), "axis": args.axis})
    return 0


def cmd_linearize(args) -> int:
    heli = _vehicle(args)
    tr = heli.trim(V_N=args.V_N, V_Z=args.V_Z, altitude=args.altitude)
    lin = heli.linearize(tr, floquet_model=False).reduced
    print(f"helisim: rigid-body linear model at {tr.summary()}")
    print("  modes (eigenvalue, natural frequency, damping, time to double/half):")
    for m in lin.modes:
        print(f"  {m}")
    if args.output:
        rows = [{"real": m.eigenvalue.real, "imag": m.eigenvalue.imag, "frequency_rad_s": m.frequency,
                 "damping": m.damping, "time_to_double_s": m.time_to_double,
                 "time_to_half_s": m.time_to_half, "dominant": " ".join(m.dominant)} for m in lin.modes]
        meta = {"model": repr(heli), "states": list(lin.states), "inputs": list(lin.inputs),
                "A": lin.A.tolist(), "B": lin.B.tolist()}
        _write_rows(args.output, rows, meta)
    return 0


def cmd_validate(args) -> int:
    from . import bo105

    sw = bo105.trim_sweep(progress=args.progress)
    cmp = bo105.trim_comparison(sw)
    print("helisim: Bo-105 level-flight trims vs Padfield's flight tests (deviation = model - flight test)")
    print(cmp.table(bo105.AIMS))
    if args.plot:
        bo105.plot_trim_comparison(cmp, sw, args.plot)
        print(f"  figure written to {args.plot}")
    if args.output:
        rows = [{"channel": n, "unit": c.unit, "points": int(c.x.size), "max_abs": c.max_abs, "rms": c.rms,
                 "max_pct": c.max_pct, "rms_pct": c.rms_pct} for n, c in cmp.channels.items()]
        _write_rows(args.output, rows, {"comparison": cmp.to_dict()})
    return 0


def _common(p, model=True):
    if model:
        p.add_argument("--model", choices=("trex", "bo105"), default="trex", help="built-in vehicle (default trex)")
        p.add_argument("--params", type=str, default=None, help="parameter file (.json or .toml) instead")
    p.add_argument("--altitude", type=float, default=30.0, help="altitude [m] (default 30)")
    p.add_argument("--output", type=str, default=None, help="write the results to FILE.csv or FILE.json")


def main(argv: list[str] | None = None) -> int:
    from . import __version__

    ap = _Parser(prog="helisim", description="helisim flight-dynamics simulator")
    ap.add_argument("--version", action="version", version=f"helisim {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)
    t = sub.add_parser("trim", help="trim one flight condition")
    _common(t)
    t.add_argument("--V-N", dest="V_N", type=float, default=0.0, help="north speed [m/s]")
    t.add_argument("--V-E", dest="V_E", type=float, default=0.0, help="east speed [m/s]")
    t.add_argument("--V-Z", dest="V_Z", type=float, default=0.0, help="climb rate [m/s], up positive")
    t.add_argument("--engine", choices=("on", "off"), default="on", help="off: steady autorotation")
    w = sub.add_parser("sweep", help="trim along one velocity axis (paper Figs. 6-11)")
    _common(w)
    w.add_argument("--axis", choices=("V_N", "V_E", "V_Z"), default="V_N")
    w.add_argument("--start", type=float, default=0.0, help="first value [m/s]")
    w.add_argument("--stop", type=float, default=10.0, help="last value [m/s]")
    w.add_argument("--step", type=float, default=2.0, help="step [m/s]")
    w.add_argument("--engine", choices=("on", "off"), default="on")
    w.add_argument("--plot", type=str, default=None, help="figure file")
    w.add_argument("--progress", action="store_true")
    li = sub.add_parser("linearize", help="rigid-body linear model and modes at a trim")
    _common(li)
    li.add_argument("--V-N", dest="V_N", type=float, default=0.0)
    li.add_argument("--V-Z", dest="V_Z", type=float, default=0.0)
    v = sub.add_parser("validate", help="compare a built-in model with flight test")
    v.add_argument("vehicle", choices=("bo105",), help="vehicle with reference data")
    v.add_argument("--plot", type=str, default="bo105_trim_validation.png", help="figure ('' for none)")
    v.add_argument("--output", type=str, default=None, help="FILE.csv or FILE.json")
    v.add_argument("--progress", action="store_true")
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
    out = getattr(args, "output", None)
    if out and Path(out).suffix not in (".csv", ".json"):
        ap.error(f"argument --output: must end in .csv or .json, got {Path(out).name!r}")
    try:
        if args.command == "simulate":
            if args.t_end is None:
                args.t_end = 3.25 if args.scenario == "sine-sweep" else 1.5
            if args.params and not Path(args.params).is_file():
                raise ValueError(f"parameter file not found: {args.params}")
            return cmd_simulate(args)
        return {"trim": cmd_trim, "sweep": cmd_sweep, "linearize": cmd_linearize,
                "validate": cmd_validate}[args.command](args)
    except (ValueError, TypeError, OSError, HelisimError) as e:
        msg = " ".join(str(e).split())   # one line
        print(f"helisim: error: {msg}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
