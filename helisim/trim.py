"""Trim (paper Section 7.1): :func:`trim`, :class:`TrimResult`, sweeps.

Velocities follow the paper: ``V_Z`` is positive UP (climb), the opposite of
the NED state (x_Z, w are positive down).  The C core (``hs_trim``) does the
work: time-marching of the rotor and inflow states with the body held,
revolution-averaged accelerations, Newton iteration with LAPACKE.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from . import _core
from ._args import real
from ._core import HelisimError
from ._display import Table, html_table
from ._display import progress as _progress

DEG = np.pi / 180.0


class TrimError(HelisimError, RuntimeError):
    """The trim did not converge; ``.result`` holds the best point and its residuals."""

    def __init__(self, message: str, result: "TrimResult") -> None:
        super().__init__(message)
        self.result = result


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition.

    Attributes
    ----------
    V_N, V_E, V_Z : float
        Inertial velocity [m/s]; ``V_Z`` positive UP (paper's convention).
    controls : ndarray (4,)
        theta_0, theta_1c, theta_1s, theta_TR [rad].
    phi, theta : float
        Roll and pitch [rad].
    Omega : float
        Rotor speed [rad/s] (nominal with the engine on).
    engine : str
        "on" or "off" (steady autorotation).
    state : ndarray (nx,)
        The state to start a simulation from: the rotor, inflow and actuator
        states on their periodic orbit with the body held at the trim (as the
        paper's trim does).  The free body's own N_b/rev vibration (the
        two-bladed rotor's 2/rev hub moments, ~0.02 rad/s in roll) is not in
        it, so a free flight from it starts that vibration from zero rates.
    power, power_TR : float
        Revolution-averaged main- and tail-rotor power [W].
    thrust, torque : float
        Revolution-averaged main-rotor thrust [N] and torque [N m].
    inflow : ndarray (3,)
        Averaged lambda_0, lambda_s, lambda_c.
    tpp : ndarray (3,)
        Averaged beta_0, beta_1c, beta_1s [rad].
    residual : ndarray (6,) or (7,)
        Averaged dV_N/dt, dV_E/dt, dV_Z/dt [m/s^2] (NED), dp/dt, dq/dt, dr/dt
        [rad/s^2], and dOmega/dt [rad/s^2] in autorotation.
    residual_norm : float
        Largest absolute residual.
    iterations : int
        Newton iterations.
    converged : bool
    at_limit : tuple of str
        Unknowns sitting at their bounds (actuator limits).
    power_limited : int
        Engine on with a ``"limited"`` engine: +1 when the load (main rotor,
        and the geared tail rotor) exceeds ``params.P_max``, -1 when it is
        negative (the rotors drive the shaft, which the engine cannot
        absorb); the engine then cannot hold the nominal rotor speed and the
        point is no equilibrium (``converged`` False). Else 0.
    """

    V_N: float
    V_E: float
    V_Z: float
    controls: np.ndarray
    phi: float
    theta: float
    Omega: float
    engine: str
    state: np.ndarray
    power: float
    power_TR: float
    thrust: float
    torque: float
    inflow: np.ndarray
    tpp: np.ndarray
    residual: np.ndarray
    residual_norm: float
    iterations: int
    converged: bool
    at_limit: tuple = ()
    power_limited: int = 0
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def theta_0(self) -> float:
        return float(self.controls[0])

    @property
    def theta_1c(self) -> float:
        return float(self.controls[1])

    @property
    def theta_1s(self) -> float:
        return float(self.controls[2])

    @property
    def theta_TR(self) -> float:
        return float(self.controls[3])

    def _rows(self) -> list[tuple[str, str, str]]:
        c = self.controls / DEG
        rows = [("V_N, V_E, V_Z (up)", f"{self.V_N:g}, {self.V_E:g}, {self.V_Z:g}", "m/s"),
                ("engine", self.engine, ""),
                ("theta_0, theta_1c, theta_1s, theta_TR", ", ".join(f"{v:.3f}" for v in c), "deg"),
                ("phi, theta", f"{self.phi / DEG:.3f}, {self.theta / DEG:.3f}", "deg"),
                ("Omega", f"{self.Omega:.2f}", "rad/s"),
                ("P_MR, P_TR", f"{self.power:.1f}, {self.power_TR:.1f}", "W"),
                ("thrust, torque", f"{self.thrust:.2f}, {self.torque:.3f}", "N, N m"),
                ("residual (max), iterations", f"{self.residual_norm:.2e}, {self.iterations}", ""),
                ("converged", str(self.converged), "")]
        if self.at_limit:
            rows.append(("at the limit", ", ".join(self.at_limit), ""))
        if self.power_limited:
            rows.append(("engine power", "above P_max" if self.power_limited > 0
                         else "negative (the rotors drive the shaft)", ""))
        return rows

    def __repr__(self) -> str:
        c = self.controls / DEG
        return (f"TrimResult(V=({self.V_N:g}, {self.V_E:g}, {self.V_Z:g}) m/s, engine {self.engine}, "
                f"controls=[{', '.join(f'{v:.3f}' for v in c)}] deg, phi={self.phi / DEG:.3f} deg, "
                f"theta={self.theta / DEG:.3f} deg, P_MR={self.power:.1f} W, "
                f"{'converged' if self.converged else 'NOT converged'} in {self.iterations} it)")

    def _repr_html_(self) -> str:
        return html_table(("quantity", "value", "unit"), self._rows(), "trimmed flight condition")

    def summary(self) -> Table:
        """One line with the trim's controls, attitude, rotor speed and power (a ``str``;
        a notebook shows it as a table)."""
        c = self.controls / DEG
        return Table(f"trim V=({self.V_N:g}, {self.V_E:g}, {self.V_Z:g}) m/s engine {self.engine}: "
                f"theta_0 {c[0]:.3f}, theta_1c {c[1]:.3f}, theta_1s {c[2]:.3f}, theta_TR {c[3]:.3f} deg; "
                f"phi {self.phi / DEG:.3f}, theta {self.theta / DEG:.3f} deg; Omega {self.Omega:.2f} rad/s; "
                f"P_MR {self.power:.1f} W; residual {self.residual_norm:.2e} in {self.iterations} it",
                     ("quantity", "value", "unit"), self._rows(), "trimmed flight condition")


def _check_heli(heli) -> None:
    """A helisim.Helicopter (duck-typed on its C model, so that this module does not
    import helicopter.py, which imports it: one-way layering)."""
    if not isinstance(getattr(heli, "_model", None), _core.Model):
        raise TypeError("heli must be a helisim.Helicopter")


def _power_limited_message(heli, out: TrimResult) -> str:
    """Why a power-limited engine cannot hold the trim ``out`` (power_limited != 0)."""
    load = out.power + (out.power_TR if heli.params.tail_rotor_drive else 0.0)
    where = f"trim at V = ({out.V_N}, {out.V_E}, {out.V_Z}) m/s (V_Z up), engine on: "
    if out.power_limited > 0:
        return (where + f"the rotors draw {load:.1f} W, above params.P_max = "
                f"{heli.params.P_max:g} W: the power-limited engine (engine='limited') cannot "
                "hold the nominal rotor speed here, the rotor droops; raise P_max, or trim with "
                "engine='off' (autorotation)")
    return (where + f"the rotors drive the shaft with {-load:.1f} W, which the power-limited "
            "engine (engine='limited') cannot absorb: the rotor speeds up; trim with "
            "engine='off' (autorotation), or build the model with engine='governed'")


_UNKNOWNS = ("theta_0", "theta_1c", "theta_1s", "theta_TR", "phi", "theta", "Omega")


def trim(heli, V_N: float = 0.0, V_E: float = 0.0, V_Z: float = 0.0, *, p: float = 0.0,
         q: float = 0.0, r: float = 0.0, psi: float = 0.0, altitude: float = 30.0,
         engine: str | None = None, wind=None, guess: TrimResult | None = None, tol: float = 1e-4,
         max_iter: int = 40, settle_revs: int = 8) -> TrimResult:
    """Trim ``heli`` at the inertial velocity (V_N, V_E, V_Z) [m/s], V_Z positive UP.

    Parameters
    ----------
    p, q, r : float
        Body rates [rad/s] (zero, or those of a steady turn).
    psi : float
        Heading [rad].
    altitude : float
        CG height above the ground [m], >= 0 (the ground plane z = 0 is the
        one of the ground effect and the skid contact).
    engine : {"on", "off"}, optional
        "off": steady autorotation, the rotor speed is solved with dOmega/dt = 0.
        Default: "off" for a model built with ``engine="off"``, else "on" (the
        rotor at its nominal speed, the engine supplying the power the main and
        tail rotors draw; a ``"limited"`` engine trims at the same point as a
        governed one, its governor term being zero at the nominal speed, and the
        result's shaft-power state is that power, as long as it lies within
        [0, ``params.P_max``]: else TrimError).
    wind : array_like (3,), optional
        Constant wind in F_E [m/s].
    guess : TrimResult, optional
        Start from a neighbouring trim (continuation): its controls, attitude,
        rotor speed and periodic rotor states.
    tol : float
        On the largest revolution-averaged acceleration [m/s^2, rad/s^2].
    max_iter, settle_revs : int
        Newton iterations; revolutions of time-marching of the rotor states.

    Raises
    ------
    TrimError
        When the residual stays above ``tol`` (e.g. a condition beyond the
        actuator range), or when a ``"limited"`` engine cannot deliver the
        load at the nominal rotor speed (above ``params.P_max``, or negative:
        ``err.result.power_limited``); ``err.result`` is the best point found.
    ValueError
        A non-finite argument, or ``altitude < 0`` (the CG below the ground).
    """
    _check_heli(heli)
    if engine is None:
        engine = "off" if heli.engine == "off" else "on"
    if engine not in ("on", "off"):
        raise ValueError(f"engine must be 'on' or 'off', got {engine!r}")
    if not heli.components["rigid_body"]:
        raise ValueError("trim needs the rigid body free (components rigid_body=True)")
    vals = dict(V_N=V_N, V_E=V_E, V_Z=V_Z, p=p, q=q, r=r, psi=psi, altitude=altitude, tol=tol)
    for k, v in vals.items():
        real(k, v)
    kw = {}
    if guess is not None:
        if not isinstance(guess, TrimResult):
            raise TypeError("guess must be a TrimResult")
        kw["guess"] = np.r_[guess.controls, guess.phi, guess.theta, guess.Omega]
        kw["x_guess"] = guess.state
    res = heli._model.trim([V_N, V_E, -V_Z], pqr=[p, q, r], psi=psi, altitude=altitude,
                           wind=wind, autorotation=(engine == "off"), tol=tol, max_iter=max_iter,
                           settle_revs=settle_revs, **kw)
    n = 7 if engine == "off" else 6
    out = TrimResult(
        V_N=float(V_N), V_E=float(V_E), V_Z=float(V_Z), controls=res["controls"], phi=res["phi"],
        theta=res["theta"], Omega=res["Omega"], engine=engine, state=res["x"], power=res["power"],
        power_TR=res["power_TR"], thrust=res["thrust"], torque=res["torque"], inflow=res["lambda"],
        tpp=np.array([res["beta_0"], res["beta_1c"], res["beta_1s"]]), residual=res["residual"],
        residual_norm=res["residual_norm"], iterations=res["iterations"],
        converged=res["converged"],
        at_limit=tuple(_UNKNOWNS[i] for i in range(n) if res["at_limit"] >> i & 1),
        power_limited=int(res["power_limited"]))
    if out.power_limited:
        raise TrimError(_power_limited_message(heli, out), out)
    if not out.converged:
        lim = f"; at the limit: {', '.join(out.at_limit)}" if out.at_limit else ""
        raise TrimError(f"trim did not converge at V = ({V_N}, {V_E}, {V_Z}) m/s (V_Z up), engine "
                        f"{engine}: residual {out.residual_norm:.3e} > tol {tol:g} after "
                        f"{out.iterations} iterations{lim}", out)
    return out


@dataclass(frozen=True)
class TrimSweep:
    """Trims along one velocity axis, as arrays ready to plot (paper Figs. 6-11)."""

    axis: str
    values: np.ndarray
    results: tuple

    def __getitem__(self, name: str) -> np.ndarray:
        """Array of one quantity over the sweep: theta_0 ... theta_TR, phi, theta,
        Omega, power, power_TR, thrust, torque, residual_norm."""
        return np.array([getattr(r, name) for r in self.results])

    def __repr__(self) -> str:
        return (f"TrimSweep({self.axis} = {self.values[0]:g} .. {self.values[-1]:g} m/s, "
                f"{len(self.results)} points)")

    def _repr_html_(self) -> str:
        rows = [(f"{r.V_N:g}, {r.V_E:g}, {r.V_Z:g}", *(f"{v / DEG:.3f}" for v in r.controls),
                 f"{r.phi / DEG:.3f}", f"{r.theta / DEG:.3f}", f"{r.power:.1f}") for r in self.results]
        return html_table(("V_N, V_E, V_Z [m/s]", "theta_0 [deg]", "theta_1c [deg]", "theta_1s [deg]",
                           "theta_TR [deg]", "phi [deg]", "theta [deg]", "P_MR [W]"), rows,
                          f"trim sweep along {self.axis}")

    def plot(self, path=None, title: str | None = None):
        """Controls, attitude and power against the swept velocity (degrees, W).

        Returns the matplotlib Figure, closed in pyplot (a notebook cell ending
        with this call shows it once; ``plt.show()`` does not show it); saves it to
        ``path`` when given."""
        import matplotlib

        if path is not None:
            matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
        v = self.values
        for n in ("theta_0", "theta_TR"):
            ax[0, 0].plot(v, self[n] / DEG, "o-", label=n)
        for n in ("theta_1c", "theta_1s"):
            ax[0, 1].plot(v, self[n] / DEG, "o-", label=n)
        for n in ("phi", "theta"):
            ax[1, 0].plot(v, self[n] / DEG, "o-", label=n)
        ax[1, 1].plot(v, self["power"], "o-", label="P_MR")
        ax[0, 0].set_ylabel("collectives [deg]")
        ax[0, 1].set_ylabel("cyclics [deg]")
        ax[1, 0].set_ylabel("attitude [deg]")
        ax[1, 1].set_ylabel("main-rotor power [W]")
        for a in ax.ravel():
            a.grid(True, alpha=0.3)
            a.legend(fontsize=8)
        for a in ax[1]:
            a.set_xlabel(f"{self.axis} [m/s]" + (" (up positive)" if self.axis == "V_Z" else ""))
        fig.suptitle(title or f"trim sweep along {self.axis}")
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=110)
        plt.close(fig)
        return fig


def _predict(hist, axis: str, v: float):
    """Secant predictor: the trim unknowns (controls, attitude, rotor speed)
    extrapolated linearly from the last two converged points to ``v``, with the
    last point's periodic rotor state; the last point itself when there is one."""
    if not hist:
        return None
    v1, r1 = hist[-1]
    if len(hist) < 2:
        return r1
    v0, r0 = hist[-2]
    if v1 == v0:
        return r1
    s = (v - v1) / (v1 - v0)
    return replace(r1, controls=r1.controls + s * (r1.controls - r0.controls),
                   phi=r1.phi + s * (r1.phi - r0.phi), theta=r1.theta + s * (r1.theta - r0.theta),
                   Omega=r1.Omega + s * (r1.Omega - r0.Omega))


def trim_sweep(heli, axis: str, values, *, progress: bool = True, max_halvings: int = 4,
               **kwargs) -> TrimSweep:
    """Trim at each of ``values`` of one velocity (``axis`` = "V_N", "V_E" or "V_Z"),
    the others zero (or as given in ``kwargs``), by continuation.

    Each point starts from a secant predictor (the unknowns extrapolated linearly
    from the two previous converged points) and the previous point's periodic
    rotor state.  When a point does not converge, the step from the last
    converged point is halved (up to ``max_halvings`` times, the intermediate
    points solved and dropped) so that the predictor follows the branch through
    its steep parts: at the end of the vortex-ring state, where the net flow
    through the rotor crosses zero (V_Z = -6.25 .. -6.45 m/s for the T-REX),
    the collective falls by ~1.5 deg in 0.25 m/s and the averaged thrust is not
    monotonic in collective, so a Newton start at the previous point's
    collective stalls at a local minimum of the residual.  Shows a tqdm progress
    bar unless ``progress=False`` (in a notebook, or on a terminal; nothing when
    the output goes elsewhere).  Raises :class:`TrimError` at the first point
    that does not trim even so."""
    if axis not in ("V_N", "V_E", "V_Z"):
        raise ValueError(f"axis must be 'V_N', 'V_E' or 'V_Z', got {axis!r}")
    if isinstance(max_halvings, bool) or not isinstance(max_halvings, int) or max_halvings < 0:
        raise ValueError(f"max_halvings must be an int >= 0, got {max_halvings!r}")
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
        raise ValueError("values must be a non-empty 1-D array of finite velocities [m/s]")
    it = _progress(values, desc=f"trim sweep {axis}", unit="pt", enabled=progress)
    guess = kwargs.pop("guess", None)
    hist = [(getattr(guess, axis), guess)] if guess is not None else []

    def solve(v, depth):
        try:
            point: dict[str, Any] = {axis: float(v)}
            res = trim(heli, **point, guess=_predict(hist, axis, v), **kwargs)
        except TrimError:
            if depth >= max_halvings or not hist:
                raise
            mid = 0.5 * (hist[-1][0] + v)
            solve(mid, depth + 1)                  # appends the midpoint to hist
            return solve(v, depth + 1)
        hist.append((float(v), res))
        return res

    results = []
    for v in it:
        results.append(solve(float(v), 0))
        del hist[:-2]                              # the predictor needs two points
    return TrimSweep(axis, values, tuple(results))
