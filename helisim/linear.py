"""Linear models about a trim point (paper Section 7.2: "local LTI models").

Two models, both by central differences of the C core's nonlinear equations:

* ``full``: A = df/dx, B = df/du of the complete state at the trim state (the
  rotor at the azimuth where the trim's periodic orbit starts).  A helicopter's
  rotor makes this model periodic in azimuth; the full A is the snapshot.
* ``reduced``: the rigid-body model with the rotor and inflow averaged over a
  revolution (quasi-static rotor): the states u, v, w, p, q, r, phi, theta,
  psi (and Omega in autorotation), the derivatives the revolution averages of
  the free vehicle with the rotor and inflow states settled on their periodic
  orbit for each perturbed body state (``hs_periodic_average``).

Eigenvalues and eigenvectors come from LAPACKE (dgeev).  Step sizes: the
central difference error is h^2 f'''/6 + eps f / h; with the model's
smoothness (angles and speeds of order one) h = 1e-5 in the full model
balances truncation and rounding (eps ~ 1e-16 relative); the reduced model's
averaging carries a settling error of order 1e-9 of the perturbation, so a
larger h = 1e-3 keeps it below the truncation error.
"""
from __future__ import annotations

import html
from dataclasses import dataclass

import numpy as np

from . import _core
from ._display import Table, html_table
from .state import StateIndex as S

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
class Linearization:
    """The linear models about one trim point: ``full`` and ``reduced`` (either may be None)."""

    full: LinearModel | None
    reduced: LinearModel | None
    trim: object

    def __repr__(self) -> str:
        return f"Linearization(full={self.full!r}, reduced={self.reduced!r}, trim={self.trim!r})"

    def _repr_html_(self) -> str:
        parts = [f"<p>{html.escape(repr(self.trim))}</p>"]
        for label, lm in (("reduced", self.reduced), ("full", self.full)):
            if lm is not None:
                ms = lm.modes
                parts.append(html_table(_MODE_HEADER, [_mode_row(m) for m in ms],
                                        f"{label} model: {len(lm.states)} states"))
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


def linearize(heli, trim_result, *, full: bool = True, reduced: bool = True,
              settle_revs: int = 4) -> Linearization:
    """Linearize ``heli`` about ``trim_result`` (a :class:`helisim.trim.TrimResult`).

    Returns a :class:`Linearization` with ``full`` (complete state) and
    ``reduced`` (rigid body with the rotor and inflow revolution-averaged)
    :class:`LinearModel` objects; ``.modes`` lists eigenvalues, frequencies,
    damping ratios and times to double.
    """
    from .trim import TrimResult

    if not isinstance(trim_result, TrimResult):
        raise TypeError("trim_result must be a helisim.trim.TrimResult")
    x0 = np.array(trim_result.state, dtype=float)
    u0 = np.array(trim_result.controls, dtype=float)
    failed = trim_result.engine == "off"
    if failed:
        x0[S.P_shaft] = 0.0
    lin_full = lin_red = None
    if full:
        f = lambda x: heli.derivative(x, u0, engine_failed=failed)  # noqa: E731
        h = 1e-5 * np.maximum(1.0, np.abs(x0))
        A = _central(f, x0, h)
        B = _central(lambda u: heli.derivative(x0, u, engine_failed=failed), u0, np.full(4, 1e-5))
        lin_full = LinearModel(A, B, heli.state_names, CONTROL_NAMES)
    if reduced:
        idx = [S.u, S.v, S.w, S.p, S.q, S.r, S.phi, S.theta, S.psi]
        names = list(REDUCED_STATES)
        if failed:
            idx.append(S.Omega)
            names.append("Omega")
        idx = np.array(idx)  # type: ignore[assignment]
        # Euler-angle rates come from the kinematics (Eq. 4), averaged with the rest

        def avg(z, u):
            x = x0.copy()
            x[idx] = z
            a = heli._model.periodic_average(x, u, settle_revs, not failed, engine_failed=failed)
            return a["xdot"][idx]

        z0 = x0[idx]
        A = _central(lambda z: avg(z, u0), z0, np.full(len(idx), 1e-3))
        B = _central(lambda u: avg(z0, u), u0, np.full(4, 1e-3))
        lin_red = LinearModel(A, B, tuple(names), CONTROL_NAMES)
    return Linearization(lin_full, lin_red, trim_result)
