"""The batch the environments step: :class:`helisim.Batch` when the package has it.

Until the C batch (``helisim.Batch``) is available this module provides
:class:`LoopBatch`, the same interface implemented with one
:meth:`helisim.Helicopter.step` call per vehicle (identical numbers: the C
batch advances each vehicle with ``hs_step`` itself).  The environments only
use the interface below, so they run unchanged on either.
"""
from __future__ import annotations

import numpy as np

import helisim as hs

#: Status code of a vehicle whose step failed (hs_status ``HS_ENONFINITE``-like);
#: only :class:`LoopBatch` uses it (the C batch reports the C status).
STATUS_FAILED = 1


class LoopBatch:
    """N vehicles stepped with :meth:`helisim.Helicopter.step`, the interface of ``helisim.Batch``.

    ``state`` (N, nx) float64 writable, ``time`` (N,) [s], ``status`` (N,) int
    (0: running; a failed vehicle is frozen until :meth:`reset`).
    """

    def __init__(self, heli: hs.Helicopter, n: int) -> None:
        self.heli = heli
        self.n = int(n)
        self.state = np.zeros((self.n, heli.nx))
        self.time = np.zeros(self.n)
        self.status = np.zeros(self.n, dtype=np.int32)

    def step(self, controls, n: int = 1, wind=None, engine_failed=None) -> None:
        """Advance every running vehicle by ``n`` RK4 steps of the default step."""
        dt = self.heli.dt_default
        for i in np.flatnonzero(self.status == 0):
            try:
                self.state[i] = self.heli.step(
                    self.state[i], controls[i], n=n, t=float(self.time[i]),
                    wind=None if wind is None else wind[i],
                    engine_failed=False if engine_failed is None else bool(engine_failed[i]))
                self.time[i] += n * dt
            except hs.SimulationError:
                self.status[i] = STATUS_FAILED

    def reset(self, mask, states) -> None:
        """Restart the vehicles of the boolean ``mask`` from ``states`` (k, nx), time 0."""
        idx = np.flatnonzero(mask)
        self.state[idx] = states
        self.time[idx] = 0.0
        self.status[idx] = 0


def make_batch(heli: hs.Helicopter, n: int, threads: int | None = None):
    """A batch of ``n`` vehicles of ``heli``: ``helisim.Batch`` if present, else :class:`LoopBatch`."""
    if hasattr(hs, "Batch"):
        return hs.Batch(heli, n, threads=threads)
    return LoopBatch(heli, n)
