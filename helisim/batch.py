"""Many vehicles stepped together in C: :class:`Batch`.

A :class:`Batch` holds ``n`` vehicles that share one :class:`~helisim.Helicopter`
model.  Their states live in C memory as one contiguous ``(n, nx)`` float64
block that :attr:`Batch.state` exposes without copying; :meth:`Batch.step`
advances every running vehicle by fixed RK4 steps in a pool of C threads with
the GIL released.  Each vehicle is stepped by the same C function as
:meth:`Helicopter.step`, so a batch gives bit for bit what ``n`` single steps
give, whatever the thread count.

A vehicle whose step fails (a non-finite state or derivative, a singular
attitude, later: leaving the model's envelope) is frozen at its last good RK4
step and flagged in :attr:`Batch.status`; the others go on, and the frozen one
is skipped until :meth:`Batch.reset`.
"""
from __future__ import annotations

import numpy as np

from . import _core

#: Names of the per-vehicle status codes (C ``enum hs_status``).
STATUS_NAMES = {
    0: "ok",
    1: "invalid argument",
    2: "invalid parameter",
    3: "non-finite",
    4: "singular",
    5: "no convergence",
    6: "out of memory",
    7: "LAPACKE error",
    8: "left the envelope",
    9: "crashed",
}

#: Names of the negative :attr:`Batch.which` codes for quantities derived from the state
#: (C ``enum hs_envelope_which``): the advance ratio and the touchdown sink rate.
WHICH_NAMES = {-2: "advance ratio mu", -3: "touchdown sink rate"}


def available_kernels() -> list[str]:
    """The :class:`Batch` kernels this build runs on this CPU, narrowest first
    (``"scalar"`` and ``"baseline"``/``"portable"`` always)."""
    return list(_core.available_kernels())


def status_name(code: int) -> str:
    """Short name of a status code, with the C core's explanation for unnamed codes."""
    code = int(code)
    return STATUS_NAMES.get(code) or _core.strerror(code)


def periodic_averages(heli, states, controls, settle_revs: int, *, hold_omega: bool = True,
                      engine_failed: bool = False) -> np.ndarray:
    """Revolution-averaged derivatives of many independent conditions at once.

    For each row ``i``: the body of ``states[i]`` is held while the rotor,
    inflow and actuator states settle for ``settle_revs`` revolutions under
    ``controls[i]``, then the free vehicle's derivative is averaged over one
    more revolution (the C ``hs_periodic_average``, as in trim).  The rows run
    concurrently on a :class:`Batch`'s threads (for finite-difference
    Jacobians).  Returns the ``(k, nx)`` averaged derivatives; raises
    :class:`helisim.SimulationError` naming the first row that failed.
    """
    X = np.asarray(states, dtype=float)
    if X.ndim != 2:
        raise ValueError(f"argument 'states' must have shape (k, nx), got {X.shape}")
    b = Batch(heli, X.shape[0])
    b.state[:] = X
    xdot, _, st = b._b.periodic_average(controls, int(settle_revs), bool(hold_omega),
                                        engine_failed=np.full(b.n, bool(engine_failed)))
    bad = np.flatnonzero(st != 0)
    if bad.size:
        i = int(bad[0])
        raise _core.SimulationError(f"periodic average of row {i} failed: {_core.strerror(int(st[i]))} "
                                    f"(status {int(st[i])})")
    return xdot


class Batch:
    """``n`` vehicles on one helicopter model, stepped in C by a thread pool.

    Parameters
    ----------
    heli : helisim.Helicopter
        The model (parameters, components, engine and inflow options) every
        vehicle uses.
    n : int
        Number of vehicles (>= 1).
    threads : int, optional
        Threads to step with, the caller's included; ``None``: one per CPU
        (at most ``n`` are used).  Results do not depend on it.
    kernel : str, optional
        How :meth:`step` evaluates the model (see :attr:`kernel`):
        ``"auto"`` (default) the widest vector kernel this CPU runs, for a
        batch of 8 vehicles or more (a quarter block of 32; fewer run
        ``"scalar"``, as a block of mostly empty lanes is slower),
        ``"avx512"``, ``"avx2"``, ``"baseline"`` (x86-64 SSE2; ``"portable"``
        on other CPUs) or ``"scalar"``.  :func:`available_kernels` lists them.

    Notes
    -----
    Kernels.  ``"scalar"`` steps each vehicle with the single-vehicle RK4, so
    that vehicle ``i`` matches :meth:`helisim.Helicopter.step` bit for bit.
    The vector kernels run the same RK4 and envelope checks on groups of 32
    vehicles in lock step, evaluating together in SIMD registers the main
    rotor's blade-element stations of all their blades, the sines and
    cosines of the blades' angles, the blades' flap-lag terms and their
    shares of the coupled linear systems (with the lane kernels that the
    single-vehicle derivative runs on its own blades), the Johnson inflow of
    the main rotors' dynamic inflow and of the tail rotors' inflow solves,
    those solves' starts and the coupled linear solves (lane
    versions of the single-vehicle code, its operations in its order): they
    give :meth:`helisim.Helicopter.step`'s results bit for bit too
    (``tests/test_batch.py``), with every instruction set.  On every kernel a vehicle's result is
    independent of the thread count, of its place in the batch and of its
    neighbours.

    Every state starts at zero: set them through :attr:`state` (a writable
    view), :meth:`reset` or :meth:`from_trim`.  Memory: ``nx`` doubles of
    state plus a time, a status and a failing-state index per vehicle
    (:attr:`bytes_per_vehicle`), plus a scratch of about 590 kB per thread for
    the vector kernels.  One :meth:`step` at a time per batch: a call
    from a second Python thread while one runs raises ``RuntimeError``.
    """

    #: Short names of the status codes (see :func:`status_name`, :meth:`explain`).
    status_names = STATUS_NAMES

    def __init__(self, heli, n: int, threads: int | None = None, kernel: str = "auto") -> None:
        from .helicopter import Helicopter

        if not isinstance(heli, Helicopter):
            raise TypeError(f"argument 'heli' must be a helisim.Helicopter, got {type(heli).__name__}")
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"argument 'n' must be an int, got {type(n).__name__}")
        if threads is not None and (isinstance(threads, bool) or not isinstance(threads, (int, np.integer))):
            raise TypeError(f"argument 'threads' must be an int or None, got {type(threads).__name__}")
        if threads is not None and not 1 <= threads <= 1024:
            raise ValueError(f"argument 'threads' must be in 1..1024 (or None: one per CPU), "
                             f"got {threads}")
        self._heli = heli
        self._b = _core.Batch(heli._model, int(n), 0 if threads is None else int(threads))
        self.kernel = kernel
        self._state = self._b.state
        self._names = heli.state_names
        self._index = {name: i for i, name in enumerate(self._names)}

    @classmethod
    def from_trim(cls, heli, trim_result, n: int, threads: int | None = None,
                  kernel: str = "auto") -> "Batch":
        """A batch of ``n`` vehicles, each at the periodic state of ``trim_result``
        (a :class:`helisim.TrimResult` of ``heli``); fly them with
        ``batch.step(np.tile(trim_result.controls, (n, 1)))``."""
        from .trim import TrimResult

        if not isinstance(trim_result, TrimResult):
            raise TypeError(f"argument 'trim_result' must be a helisim.TrimResult, got {type(trim_result).__name__}")
        b = cls(heli, n, threads, kernel)
        x = np.asarray(trim_result.state, dtype=float)
        if x.shape != (b.nx,):
            raise ValueError(f"argument 'trim_result': its state has shape {x.shape}, the model needs ({b.nx},)")
        b.state[:] = x
        return b

    # ------------------------------------------------------------ properties
    @property
    def heli(self):
        """The :class:`~helisim.Helicopter` every vehicle uses."""
        return self._heli

    @property
    def n(self) -> int:
        """Number of vehicles."""
        return self._b.n

    @property
    def nx(self) -> int:
        """State length of one vehicle."""
        return self._b.nx

    @property
    def threads(self) -> int:
        """Threads :meth:`step` uses (the caller's included)."""
        return self._b.threads

    @property
    def kernel(self) -> str:
        """The kernel :meth:`step` uses: ``"scalar"``, ``"baseline"`` (or
        ``"portable"``), ``"avx2"`` or ``"avx512"``.  Settable, also to
        ``"auto"``; a kernel this CPU cannot run raises ``ValueError``."""
        return self._b.kernel

    @kernel.setter
    def kernel(self, name: str) -> None:
        if not isinstance(name, str):
            raise TypeError(f"argument 'kernel' must be a str, got {type(name).__name__}")
        self._b.kernel = name

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the state columns."""
        return self._names

    @property
    def state(self) -> np.ndarray:
        """``(n, nx)`` float64 view of the C states (writable: edit rows to reset
        vehicles; a frozen vehicle needs :meth:`reset` to run again)."""
        return self._state

    @property
    def time(self) -> np.ndarray:
        """``(n,)`` float64 view of the vehicles' times [s] (writable)."""
        return self._b.time

    @property
    def status(self) -> np.ndarray:
        """``(n,)`` int32 read-only view of the statuses: 0 while a vehicle runs,
        else the C status code that stopped it (see :meth:`explain`)."""
        return self._b.status

    @property
    def which(self) -> np.ndarray:
        """``(n,)`` int32 read-only view: the state entry a failure names (-1: none;
        -2, -3: the advance ratio and the touchdown sink rate, :data:`WHICH_NAMES`)."""
        return self._b.which

    @property
    def running(self) -> np.ndarray:
        """``(n,)`` bool: vehicles still running (status 0)."""
        return self._b.status == 0

    @property
    def bytes_per_vehicle(self) -> int:
        """C memory per vehicle: the state, time, status and failing-state index [bytes]."""
        return 8 * self.nx + 8 + 4 + 4

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, name: str) -> np.ndarray:
        """``batch["Omega"]``: the ``(n,)`` view of one state column (writable)."""
        if not isinstance(name, str):
            raise TypeError(f"Batch channels are named by str (see state_names), got {type(name).__name__}")
        try:
            return self._state[:, self._index[name]]
        except KeyError:
            raise KeyError(f"unknown state channel {name!r}; known: {', '.join(self._names)}") from None

    # --------------------------------------------------------------- stepping
    def step(self, controls, n: int = 1, *, dt: float | None = None, wind=None,
             engine_failed=None, force=None, moment=None, active=None) -> np.ndarray:
        """Advance every running vehicle by ``n`` RK4 steps of ``dt`` [s].

        Parameters
        ----------
        controls : array_like (n_vehicles, 4)
            ``theta_0, theta_1c, theta_1s, theta_TR`` [rad] per vehicle, held
            over the ``n`` steps (a ``(4,)`` vector is broadcast to all).
        n : int
            RK4 steps (>= 0).
        dt : float, optional
            Step [s]; the model's 1/24 rotor revolution by default.
        wind : array_like (n_vehicles, 3), optional
            Wind in F_E (north, east, down) [m/s].
        engine_failed : array_like of bool (n_vehicles,), optional
            Vehicles whose engine has failed (Eq. 71 decay).
        force, moment : array_like (n_vehicles, 3), optional
            External force [N] and moment about the CG [N m] in body axes.
        active : array_like of bool (n_vehicles,), optional
            Step only these vehicles; the others keep their state, time and
            status (e.g. environments waiting for an autoreset).  All by default.

        Returns
        -------
        ndarray (n_vehicles,) int32
            :attr:`status` after the call (a view).

        Raises
        ------
        ValueError, TypeError
            A wrong shape, a dtype that does not cast safely, or NaN/Inf in an
            input, naming the argument and the entry.  Arrays that are not
            C-contiguous float64 are copied.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"argument 'n' must be an int, got {type(n).__name__}")
        c = controls
        if isinstance(c, (list, tuple, np.ndarray)) and np.ndim(c) == 1:
            c = np.broadcast_to(np.asarray(c), (self.n, np.shape(c)[0]))
        ef = engine_failed
        if ef is not None and np.ndim(ef) == 0:
            ef = np.full(self.n, bool(ef))
        self._b.step(c, int(n), dt=dt, wind=wind, force=force, moment=moment, engine_failed=ef,
                     active=active)
        return self._b.status

    def reset(self, mask, states=None, t=None) -> None:
        """Restart the vehicles selected by ``mask`` with status OK.

        Parameters
        ----------
        mask : array_like of bool (n,) or of int
            The vehicles to restart: a boolean mask or their indices.
        states : array_like (k, nx) or (nx,), optional
            Their new states (``k`` selected vehicles; one ``(nx,)`` state is
            used for all); ``None`` keeps the states (e.g. set through
            :attr:`state` before).
        t : float or array_like (k,), optional
            Their new times [s] (default 0).
        """
        m = np.asarray(mask)
        if m.dtype == bool:
            if m.shape != (self.n,):
                raise ValueError(f"argument 'mask' must have shape ({self.n},) when boolean, got {m.shape}")
            idx = np.flatnonzero(m)
        elif m.dtype.kind in "iu":
            idx = np.atleast_1d(m).astype(np.intp)
        else:
            raise TypeError(f"argument 'mask' must be a bool mask or integer indices, got dtype {m.dtype}")
        k = idx.size
        if states is not None:
            s = np.asarray(states)
            if s.ndim == 1:
                s = np.broadcast_to(s, (k, s.shape[0]))
            states = s
        if t is not None and np.ndim(t) == 0:
            t = np.full(k, t, dtype=float)
        self._b.reset(idx, states, t)

    def explain(self) -> list[str]:
        """One line per stopped vehicle: its index, time, status and the state it names."""
        out = []
        st, which, t = self.status, self.which, self.time
        for i in np.flatnonzero(st != 0):
            w = int(which[i])
            named = (f", state {self._names[w]!r}" if w >= 0
                     else f", {WHICH_NAMES[w]}" if w in WHICH_NAMES else "")
            out.append(f"vehicle {i}: stopped at t = {t[i]:.6g} s: {status_name(st[i])} "
                       f"(status {int(st[i])}: {_core.strerror(int(st[i]))}){named}")
        return out

    def __repr__(self) -> str:
        return (f"Batch(n={self.n}, nx={self.nx}, threads={self.threads}, kernel={self.kernel!r}, "
                f"running={int(np.count_nonzero(self.running))})")


__all__ = ["Batch", "STATUS_NAMES", "WHICH_NAMES", "available_kernels", "status_name"]
