"""Linear models about a trim point (paper Section 7.2: "local LTI models").

A helicopter with individual blades is a *periodic* system: its equations
depend on the rotor azimuth.  Two models, both from the C core's nonlinear
equations:

* ``floquet`` (:class:`FloquetModel`): the monodromy matrix
  Phi = dx(T)/dx(0) of the complete periodic system over one rotor revolution
  T = 2 pi / Omega, by central differences of the RK4 flow map (each perturbed
  column is one revolution of the model's own integrator, 24 steps by
  default, the simulation's step; all columns in one batched call,
  :class:`helisim.Batch`).  Its eigenvalues, the characteristic
  multipliers rho, give the characteristic exponents eta = ln(rho) / T
  (Floquet theory: the periodic system is stable iff every |rho| < 1), mapped
  to frequency, damping and time to double.  ln is defined up to
  i 2 pi k / T = i k Omega: the branch is chosen from the azimuth-averaged
  Jacobian (see :func:`floquet`).
* ``reduced``: the rigid-body model with the rotor and inflow averaged over a
  revolution (quasi-static rotor): the states u, v, w, p, q, r, phi, theta,
  psi (and Omega in autorotation), the derivatives the revolution averages of
  the free vehicle with the rotor and inflow states settled on their periodic
  orbit for each perturbed body state (``hs_periodic_average``).

The one-azimuth snapshot A = df/dx at the trim state, which this module used
to return as ``full``, is gone: a periodic system's snapshot Jacobian has no
stability meaning (its time to double, 0.74 s at hover, contradicted both the
averaged model's 1.12 s and the Floquet exponents).

Eigenvalues and eigenvectors come from LAPACKE (dgeev).  Step sizes: central
differences err by h^2 f'''/6 + eps f / h; the flow map over one revolution
is as smooth as the model (angles and speeds of order one), so
h = 1e-6 max(1, |x|) balances truncation and rounding (the airfoil table is
piecewise linear on a 1-degree grid: a station whose angle of attack crosses
a breakpoint within +-h adds an O(h) error to that column, far below the
exponents' scale).  The reduced model's averaging carries a settling error of
order 1e-9 of the perturbation, so a larger h = 1e-3 keeps it below the
truncation error.
"""
from __future__ import annotations

import html
from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import SimulationError
from ._display import Table, html_table
from .batch import Batch
from .state import StateIndex as S
from .trim import TrimResult, _check_heli

REDUCED_STATES = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi")
CONTROL_NAMES = ("theta_0", "theta_1c", "theta_1s", "theta_TR")


@dataclass(frozen=True)
class Mode:
    """One eigenvalue: s [1/s], natural frequency [rad/s], damping ratio, and the time
    to double (unstable) or to half (stable) amplitude [s]."""

    eigenvalue: complex
    frequency: float
    damping: float
    time_to_double: float | None
    time_to_half: float | None
    dominant: tuple

    def __str__(self) -> str:
        s = self.eigenvalue
        t = (f"T2 = {self.time_to_double:.3f} s" if self.time_to_double is not None else
             f"T1/2 = {self.time_to_half:.3f} s" if self.time_to_half is not None else "neutral")
        return (f"{s.real:+9.4f} {s.imag:+9.4f}j  wn {self.frequency:8.4f} rad/s  "
                f"zeta {self.damping:+.3f}  {t}  [{', '.join(self.dominant)}]")


_MODE_HEADER = ("eigenvalue [1/s]", "frequency [rad/s]", "damping", "time to double / half [s]",
                "dominant states")


def _mode_row(m: Mode) -> tuple[str, ...]:
    s = m.eigenvalue
    t = (f"T2 = {m.time_to_double:.3f}" if m.time_to_double is not None else
         f"T1/2 = {m.time_to_half:.3f}" if m.time_to_half is not None else "neutral")
    return (f"{s.real:+.4f} {s.imag:+.4f}j", f"{m.frequency:.4f}", f"{m.damping:+.3f}", t,
            ", ".join(m.dominant))


def modes(A: np.ndarray, names) -> list[Mode]:
    """Eigenvalues of A (LAPACKE dgeev) as a mode table, sorted by real part (most
    unstable first); complex pairs listed once (positive imaginary part)."""
    wr, wi, vr = _core.eig(np.asarray(A, dtype=float))
    out = []
    n = len(wr)
    j = 0
    while j < n:
        s = complex(wr[j], wi[j])
        if wi[j] != 0.0 and j + 1 < n:
            vec = vr[:, j] + 1j * vr[:, j + 1]
            step = 2
        else:
            vec = vr[:, j].astype(complex)
            step = 1
        mag = abs(s)
        zeta = -s.real / mag if mag > 0 else 0.0
        t2 = np.log(2) / s.real if s.real > 1e-12 else None
        th = np.log(2) / -s.real if s.real < -1e-12 else None
        w = np.abs(vec)
        order = np.argsort(w)[::-1]
        dom = tuple(names[i] for i in order[:3] if w[i] > 0.2 * w[order[0]])
        out.append(Mode(complex(s.real, abs(s.imag)), mag, zeta, t2, th, dom))
        j += step
    out.sort(key=lambda m: -m.eigenvalue.real)
    return out


@dataclass(frozen=True)
class LinearModel:
    """x_dot = A x + B u about a trim point (deviations; SI units, rad)."""

    A: np.ndarray
    B: np.ndarray
    states: tuple
    inputs: tuple

    @property
    def modes(self) -> list[Mode]:
        return modes(self.A, self.states)

    def time_to_double(self) -> list[float]:
        """Times to double amplitude [s] of the unstable modes."""
        return [m.time_to_double for m in self.modes if m.time_to_double is not None]

    def mode_table(self) -> Table:
        """The modes, one per line (a ``str``; a notebook shows it as an HTML table)."""
        ms = self.modes
        return Table("\n".join(str(m) for m in ms), _MODE_HEADER, [_mode_row(m) for m in ms],
                     f"modes of the {len(self.states)}-state model")

    def __repr__(self) -> str:
        t2 = self.time_to_double()
        fastest = f", fastest time to double {min(t2):.3f} s" if t2 else ""
        return (f"LinearModel({len(self.states)} states, {len(self.inputs)} inputs, "
                f"{len(t2)} unstable modes{fastest})")

    def _repr_html_(self) -> str:
        return self.mode_table()._repr_html_()

    def to_statespace(self):
        """This model as a python-control ``StateSpace`` (needs ``pip install control``).

        x_dot = A x + B u, y = x (C = identity, D = 0), in deviations from the trim
        point, SI units and radians.  The signals are named: states and outputs
        by :attr:`states` (e.g. ``"u"``, ``"q"``, ``"beta_0"``), inputs by
        :attr:`inputs` (``"theta_0"``, ``"theta_1c"``, ``"theta_1s"``,
        ``"theta_TR"``), so ``sys[["q"], ["theta_1s"]]``-style indexing and
        ``control.interconnect`` can use names.
        """
        try:
            import control
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_statespace() needs python-control (pip install control)") from e
        n, m = self.B.shape
        return control.ss(self.A, self.B, np.eye(n), np.zeros((n, m)), states=list(self.states),
                          inputs=list(self.inputs), outputs=list(self.states))



@dataclass(frozen=True)
class FloquetMode:
    """One characteristic multiplier rho of the monodromy matrix and its exponent.

    ``exponent`` eta = ln(rho) / T + i k Omega [1/s] (branch k from the
    azimuth-averaged Jacobian); ``frequency`` |eta| [rad/s] (natural frequency),
    ``frequency_per_rev`` |eta| / Omega, ``damping`` -Re(eta) / |eta|, time to
    double ln 2 / Re(eta) (unstable) or to half (stable) [s], and the states
    that dominate its eigenvector at the orbit's start (blade and body rates
    scaled by 1/Omega, the rotor speed by R_rot (a tip-speed change), the shaft
    power by the trim's; the rotor azimuth names only the phase mode)."""

    multiplier: complex
    exponent: complex
    frequency: float
    frequency_per_rev: float
    damping: float
    time_to_double: float | None
    time_to_half: float | None
    dominant: tuple

    def __str__(self) -> str:
        s = self.exponent
        t = (f"T2 = {self.time_to_double:.3f} s" if self.time_to_double is not None else
             f"T1/2 = {self.time_to_half:.4f} s" if self.time_to_half is not None else "neutral")
        return (f"|rho| {abs(self.multiplier):.5f}  eta {s.real:+9.4f} {s.imag:+9.3f}j  "
                f"wn {self.frequency:8.3f} rad/s ({self.frequency_per_rev:.3f}/rev)  "
                f"zeta {self.damping:+.3f}  {t}  [{', '.join(self.dominant)}]")


@dataclass(frozen=True)
class FloquetModel:
    """Monodromy matrix of the periodic system over one revolution.

    Attributes
    ----------
    monodromy : ndarray (n, n)
        dx(T)/dx(0) over the states ``states`` (deviations; SI units, rad).
    states : tuple of str
        The states kept (see :func:`floquet`: position, heading and held states
        are left out; their multipliers are exactly 1).
    period : float
        T = 2 pi / Omega [s].
    Omega : float
        Rotor speed [rad/s].
    modes : list of FloquetMode
        Sorted by the real part of the exponent, most unstable first; complex
        pairs listed once (positive imaginary part).
    """

    monodromy: np.ndarray
    states: tuple
    period: float
    Omega: float
    modes: list

    def time_to_double(self) -> list[float]:
        """Times to double amplitude [s] of the unstable modes (``|rho| > 1``)."""
        return [m.time_to_double for m in self.modes if m.time_to_double is not None]

    def unstable(self) -> list[FloquetMode]:
        """The modes with ``|rho| > 1``."""
        return [m for m in self.modes if m.time_to_double is not None]

    def mode_table(self) -> str:
        return "\n".join(str(m) for m in self.modes)

    def __repr__(self) -> str:
        t2 = self.time_to_double()
        fastest = f", fastest time to double {min(t2):.3f} s" if t2 else ""
        return (f"FloquetModel({len(self.states)} states, period {self.period:.4f} s, "
                f"{len(t2)} unstable modes{fastest})")

    def _repr_html_(self) -> str:
        rows = [(f"{abs(m.multiplier):.5f}", f"{m.exponent.real:+.4f} {m.exponent.imag:+.3f}j",
                 f"{m.frequency:.3f}", f"{m.frequency_per_rev:.3f}", f"{m.damping:+.3f}",
                 f"T2 = {m.time_to_double:.3f}" if m.time_to_double is not None else
                 f"T1/2 = {m.time_to_half:.4f}" if m.time_to_half is not None else "neutral",
                 ", ".join(m.dominant)) for m in self.modes]
        return html_table(("|rho|", "exponent [1/s]", "frequency [rad/s]", "per rev", "damping",
                           "time to double / half [s]", "dominant states"), rows,
                          f"Floquet modes of the {len(self.states)}-state periodic system")


@dataclass(frozen=True)
class Linearization:
    """``floquet``: :class:`FloquetModel` of the complete periodic system;
    ``reduced``: the revolution-averaged rigid-body :class:`LinearModel`."""

    floquet: FloquetModel | None
    reduced: LinearModel | None
    trim: object

    def __repr__(self) -> str:
        return (f"Linearization(floquet={self.floquet!r}, reduced={self.reduced!r}, "
                f"trim={self.trim!r})")

    def _repr_html_(self) -> str:
        parts = [f"<p>{html.escape(repr(self.trim))}</p>"]
        if self.reduced is not None:
            parts.append(self.reduced._repr_html_())
        if self.floquet is not None:
            parts.append(self.floquet._repr_html_())
        return "".join(parts)


def _central(f, x0, h):
    f0 = f(x0)
    J = np.empty((f0.size, x0.size))
    for j in range(x0.size):
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h[j]
        xm[j] -= h[j]
        J[:, j] = (f(xp) - f(xm)) / (2 * h[j])
    return J


def _eigpairs(wr, wi, vr):
    """Complex eigenvalues and eigenvectors (columns) from dgeev's real storage."""
    n = len(wr)
    vals, vecs = [], []
    j = 0
    while j < n:
        if wi[j] != 0.0 and j + 1 < n:
            v = vr[:, j] + 1j * vr[:, j + 1]
            vals += [complex(wr[j], wi[j]), complex(wr[j + 1], wi[j + 1])]
            vecs += [v, np.conj(v)]
            j += 2
        else:
            vals.append(complex(wr[j], 0.0))
            vecs.append(vr[:, j].astype(complex))
            j += 1
    return np.array(vals), np.array(vecs).T


def _monodromy(heli, x0, u, keep, hz, dt, n_step, engine_failed):
    """Central-difference monodromy columns: the 2 m perturbed states x0 +- hz_j e_j
    are independent, so they are integrated over one revolution together, in one
    :class:`helisim.Batch` call (C threads; bit for bit the same as m single
    :meth:`Helicopter.step` calls)."""
    m = keep.size
    X = np.repeat(x0[None, :], 2 * m, axis=0)
    X[np.arange(m), keep] += hz
    X[m + np.arange(m), keep] -= hz
    b = Batch(heli, 2 * m)
    b.state[:] = X
    st = b.step(u, n_step, dt=dt, engine_failed=bool(engine_failed))
    if np.any(st != 0):
        raise SimulationError("Floquet analysis: a perturbed revolution failed: "
                              + "; ".join(b.explain()))
    Y = np.array(b.state[:, keep])
    return (Y[:m] - Y[m:]).T / (2 * hz)


#: States the equations do not depend on (out of ground effect): left out of
#: the monodromy matrix (unit columns, multipliers 1).
NOT_DYNAMIC = ("x_N", "x_E", "x_Z", "psi")


def floquet(heli, x0, u, *, engine_failed: bool = False, steps_per_rev: int = 24,
            h: float = 1e-6) -> FloquetModel:
    """Floquet analysis of ``heli`` along the periodic orbit through ``x0``.

    Parameters
    ----------
    heli : Helicopter
    x0 : array_like (nx,)
        A state on the periodic orbit, e.g. ``TrimResult.state`` (or any state
        of a model whose body is held, for rotor-stand studies).
    u : array_like (4,)
        Controls [rad], held.
    engine_failed : bool
        Shaft-power decay (autorotation: with ``P_shaft = 0`` in x0).
    steps_per_rev : int
        RK4 steps per revolution (24: the simulation's default step).
    h : float
        Relative central-difference step, h max(1, ``|x_j|``).

    The period is T = 2 pi / Omega(x0).  Left out of the monodromy matrix:
    position and heading (:data:`NOT_DYNAMIC`), and, repeatedly, every state
    whose row is a unit vector (a state nothing else moves: actuators when
    off, the rotor speed and azimuth with the governed engine, the body when
    held) or whose column has no off-diagonal entry (a state no other one
    depends on: the shaft power with the governed engine).  Both leave the
    other multipliers unchanged (block-triangular structure).  Cost: 2 n revolutions of RK4 and 2 n steps_per_rev
    derivatives for n ~ 25 states (a fraction of a second).

    Branch of ln: eta = ln(rho) / T is defined up to i k Omega.  Each Floquet
    eigenvector is paired with the eigenvector of the azimuth-averaged
    Jacobian A_avg (mean of df/dx at steps_per_rev azimuths on the orbit) that
    it overlaps most, and k is chosen so that Im(eta) is nearest that
    eigenvalue's imaginary part (the constant-coefficient approximation; a
    real positive multiplier keeps k = 0).  The multipliers, and so the
    stability, damping rates and times to double, do not depend on k.

    Phase mode: when the rotor azimuth is a state (free-wheeling rotor,
    autorotation) the system is autonomous and the orbit's own direction
    f(x0) is an eigenvector with multiplier 1 (a shift along the orbit; 1 only
    to the trim's periodicity, measured within 1e-3).  The real positive
    multiplier nearest 1 whose eigenvector is aligned with f(x0) (|cos| > 0.9)
    is reported as neutral, its ``dominant`` starting with "phase".

    Returns
    -------
    FloquetModel
    """
    _check_heli(heli)
    x0 = np.array(x0, dtype=float)
    u = np.array(u, dtype=float)
    if x0.shape != (heli.nx,) or not np.all(np.isfinite(x0)):
        raise ValueError(f"argument 'x0' must be a finite state of shape ({heli.nx},)")
    if u.shape != (4,) or not np.all(np.isfinite(u)):
        raise ValueError("argument 'u' must be 4 finite control angles [rad]")
    if isinstance(steps_per_rev, bool) or not isinstance(steps_per_rev, (int, np.integer)) \
            or steps_per_rev < 4:
        raise ValueError(f"argument 'steps_per_rev' must be an int >= 4, got {steps_per_rev!r}")
    if isinstance(h, bool) or not isinstance(h, (int, float)) or not 0.0 < h < 1e-2:
        raise ValueError(f"argument 'h' must be a number in (0, 1e-2), got {h!r}")
    Om = float(x0[S.Omega])
    if not Om > 0:
        raise ValueError(f"argument 'x0': the rotor must turn, Omega = {Om!r} rad/s")
    n_step = int(steps_per_rev)
    T = 2 * np.pi / Om
    dt = T / n_step
    names = heli.state_names
    keep = np.array([j for j in range(heli.nx) if names[j] not in NOT_DYNAMIC])

    hz_all = h * np.maximum(1.0, np.abs(x0))
    Phi = _monodromy(heli, x0, u, keep, hz_all[keep], dt, n_step, engine_failed)
    # Drop held states (unit rows) and states nothing depends on (columns along
    # their own axis), repeatedly.  1e-8: the rounding of the central differences
    # (|x| h / h ~ 1e-16 / 1e-6 relative, times |x| ~ 141 for Omega) is ~1e-11.
    sel = list(range(keep.size))
    while True:
        sub = Phi[np.ix_(sel, sel)]
        off = sub - np.diag(np.diag(sub))
        eye = np.eye(len(sel))
        drop = {i for i in range(len(sel))
                if np.all(np.abs(sub[i] - eye[i]) <= 1e-8) or np.all(np.abs(off[:, i]) <= 1e-8)}
        if not drop:
            break
        sel = [j for i, j in enumerate(sel) if i not in drop]
    idx = keep[sel]
    Phi = Phi[np.ix_(sel, sel)]
    st_names = tuple(names[j] for j in idx)

    # azimuth-averaged Jacobian along the orbit (for the branch of ln only)
    x = x0.copy()
    A_avg = np.zeros((idx.size, idx.size))
    for _ in range(n_step):
        def f(z, xb=x):
            xx = xb.copy()
            xx[idx] = z
            return heli.derivative(xx, u, engine_failed=engine_failed)[idx]
        A_avg += _central(f, x[idx], 10 * hz_all[idx]) / n_step
        x = heli.step(x, u, dt, 1, engine_failed=engine_failed)
    rho, vec = _eigpairs(*_core.eig(np.ascontiguousarray(Phi)))
    s_avg, v_avg = _eigpairs(*_core.eig(np.ascontiguousarray(A_avg)))
    n_avg = np.linalg.norm(v_avg, axis=0)

    # weights for naming modes: blade and body rates per rev (1/Omega), the rotor
    # speed as a tip-speed change (R_rot: m/s, like u, v, w), the shaft power
    # relative to the trim's; the rotor azimuth only follows the rotor speed
    # (d psi_rotor = d Omega / eta), so it names no mode but the phase mode
    R = heli.params.R_rot
    scale = np.array([1.0 / Om if ("_dot_" in n or n in ("p", "q", "r")) else
                      R if n == "Omega" else 0.0 if n == "psi_rotor" else
                      1.0 / max(abs(x0[S.P_shaft]), 1.0) if n == "P_shaft" else 1.0
                      for n in st_names])
    # The free-wheeling rotor (azimuth a state) makes the system autonomous: the
    # orbit's own direction f(x0) is then a trivial eigenvector with multiplier 1
    # (a shift of phase along the orbit), 1 only to the trim's periodicity.
    phase = -1
    if "psi_rotor" in st_names:
        f0 = heli.derivative(x0, u, engine_failed=engine_failed)[idx]
        cand = [(abs(r - 1.0), j) for j, r in enumerate(rho)
                if abs(r.imag) < 1e-9 and r.real > 0
                and abs(np.conj(vec[:, j]) @ f0) > 0.9 * np.linalg.norm(vec[:, j]) * np.linalg.norm(f0)]
        if cand:
            phase = min(cand)[1]
    out = []
    for j, (r, v) in enumerate(zip(rho, vec.T)):
        if r.imag < 0:
            continue
        eta = complex(np.log(r) / T) if r != 0 else complex(-np.inf, 0.0)
        if np.isfinite(eta.real) and not (r.imag == 0.0 and r.real > 0):
            ov = np.abs(np.conj(v_avg).T @ v) / (n_avg * np.linalg.norm(v))
            ov[s_avg.imag < 0] = -1.0          # pair with the upper half-plane
            sa = s_avg[int(np.argmax(ov))]
            k = np.round((sa.imag - eta.imag) / Om)
            eta = complex(eta.real, eta.imag + k * Om)
        mag = abs(eta)
        zeta = -eta.real / mag if mag > 0 else 0.0
        t2 = float(np.log(2) / eta.real) if eta.real > 1e-9 and j != phase else None
        th = float(np.log(2) / -eta.real) if eta.real < -1e-9 and j != phase else None
        w = np.abs(v) * scale
        order = np.argsort(w)[::-1]
        dom = tuple(st_names[i] for i in order[:3] if w[i] > 0.2 * w[order[0]])
        if j == phase:
            dom = ("phase",) + dom
        out.append(FloquetMode(complex(r), eta, mag, mag / Om, zeta, t2, th, dom))
    out.sort(key=lambda m: -m.exponent.real)
    return FloquetModel(Phi, st_names, T, Om, out)


def linearize(heli, trim_result, *, floquet_model: bool = True, reduced: bool = True,
              settle_revs: int = 4, steps_per_rev: int = 24) -> Linearization:
    """Linearize ``heli`` about ``trim_result`` (a :class:`helisim.trim.TrimResult`).

    Returns a :class:`Linearization` with ``floquet`` (:func:`floquet` of the
    complete periodic system along the trim's periodic orbit; skip it with
    ``floquet_model=False``) and ``reduced`` (rigid body with the rotor and
    inflow revolution-averaged, :class:`LinearModel`); both give frequencies,
    damping ratios and times to double.  In autorotation (``engine="off"``)
    the shaft power is zero and the rotor speed is a state of both.
    """
    _check_heli(heli)
    if not isinstance(trim_result, TrimResult):
        raise TypeError("trim_result must be a helisim.trim.TrimResult")
    x0 = np.array(trim_result.state, dtype=float)
    u0 = np.array(trim_result.controls, dtype=float)
    failed = trim_result.engine == "off"
    if failed:
        x0[S.P_shaft] = 0.0
    fl = lin_red = None
    if floquet_model:
        fl = floquet(heli, x0, u0, engine_failed=failed, steps_per_rev=steps_per_rev)
    if reduced:
        idx = [S.u, S.v, S.w, S.p, S.q, S.r, S.phi, S.theta, S.psi]
        names = list(REDUCED_STATES)
        if failed:
            idx.append(S.Omega)
            names.append("Omega")
        idx = np.array(idx)  # type: ignore[assignment]
        # Euler-angle rates come from the kinematics (Eq. 4), averaged with the rest

        # central differences of the revolution averages: the 2 (n_z + 4) perturbed
        # averages are independent, so one helisim.Batch evaluates them concurrently
        from .batch import periodic_averages

        nz, h = len(idx), 1e-3
        X, U = np.tile(x0, (2 * (nz + 4), 1)), np.tile(u0, (2 * (nz + 4), 1))
        for j in range(nz):
            X[2 * j, idx[j]] += h
            X[2 * j + 1, idx[j]] -= h
        for j in range(4):
            U[2 * nz + 2 * j, j] += h
            U[2 * nz + 2 * j + 1, j] -= h
        F = periodic_averages(heli, X, U, settle_revs, hold_omega=not failed, engine_failed=failed)[:, idx]
        A = (F[0:2 * nz:2] - F[1:2 * nz:2]).T / (2 * h)
        B = (F[2 * nz::2] - F[2 * nz + 1::2]).T / (2 * h)
        lin_red = LinearModel(A, B, tuple(names), CONTROL_NAMES)
    return Linearization(fl, lin_red, trim_result)
