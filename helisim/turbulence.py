"""Dryden turbulence (MIL-F-8785C low-altitude model), one generator per vehicle.

The generator lives in the C core (``hs_dryden_*``): exact discretisation of
the shaping filters for any step, per-vehicle seeded xoshiro256** random
numbers, deterministic for a seed.  :func:`helisim.simulate` takes one with
``turbulence=`` and adds its gusts to the mean wind.
"""
from __future__ import annotations


import numpy as np

from . import _core
from ._args import real, vector


class Dryden:
    """Dryden gust generator.

    Parameters
    ----------
    seed : int
        Seed of this vehicle's random stream (same seed, same gusts).
    altitude : float
        Height above the ground [m] for the low-altitude intensities and
        length scales (MIL-F-8785C; clamped to 10..1000 ft).
    W20 : float
        Mean wind speed at 20 ft [m/s] setting the intensity
        (sigma_w = 0.1 W20); 7.7 m/s (15 kn) is "light", 15.4 m/s "moderate".
    sigma, L : array_like (3,), optional
        Intensities [m/s] and length scales [m] of (u, v, w) given directly,
        instead of ``altitude`` and ``W20``.
    """

    def __init__(self, seed: int, *, altitude: float = 30.0, W20: float = 7.7,
                 sigma=None, L=None) -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
            raise ValueError(f"seed must be an int in 0..2**64-1, got {seed!r}")
        if (sigma is None) != (L is None):
            raise ValueError("give both 'sigma' and 'L', or neither")
        self._g = _core.Dryden(int(seed))
        if sigma is not None:
            self._g.set_params(sigma, L)
        else:
            self._g.set_low_altitude(real("altitude", altitude), real("W20", W20))

    @property
    def sigma(self) -> np.ndarray:
        """Intensities of (u, v, w) [m/s]."""
        return self._g.params[0]

    @property
    def L(self) -> np.ndarray:
        """Length scales of (u, v, w) [m]."""
        return self._g.params[1]

    def step(self, airspeed: float, dt: float) -> np.ndarray:
        """Advance by ``dt`` [s] at ``airspeed`` [m/s]; gust (u_g, v_g, w_g) [m/s] in
        turbulence axes (u along the horizontal relative wind, w down)."""
        return self._g.step(real("airspeed", airspeed), real("dt", dt))

    def step_earth(self, v_rel_E, dt: float) -> np.ndarray:
        """Advance and return the gust in F_E (north, east, down) [m/s] for a vehicle
        moving at ``v_rel_E`` (3,) relative to the mean air, F_E axes."""
        v = vector("v_rel_E", v_rel_E, 3)
        return step_earth_many([self], v[None, :], dt)[0]


def step_earth_many(generators, v_rel_E, dt: float) -> np.ndarray:
    """Advance several generators by ``dt`` [s] at once; the gusts in F_E [m/s], (n, 3).

    ``generators`` is a sequence of n :class:`Dryden`, ``v_rel_E`` (n, 3) the
    vehicles' velocities relative to the mean air in F_E [m/s].  Row i equals
    ``generators[i].step_earth(v_rel_E[i], dt)`` exactly (that method is this
    function for one row): the vector environments' gust update, the airspeed
    and the heading of the relative wind computed for all rows at once.
    """
    V = np.asarray(v_rel_E, dtype=float)
    n = len(generators)
    if V.shape != (n, 3):
        raise ValueError(f"v_rel_E must have shape ({n}, 3) (one row per generator), got {V.shape}")
    if not np.all(np.isfinite(V)):
        raise ValueError("v_rel_E must be finite")
    dt = real("dt", dt)
    speed = np.sqrt(np.einsum("ij,ij->i", V, V))
    g = np.empty((n, 3))
    for i, gen in enumerate(generators):
        g[i] = gen._g.step(float(speed[i]), dt)
    chi = np.where(np.hypot(V[:, 0], V[:, 1]) > 0, np.arctan2(V[:, 1], V[:, 0]), 0.0)
    c, s = np.cos(chi), np.sin(chi)
    return np.stack([c * g[:, 0] - s * g[:, 1], s * g[:, 0] + c * g[:, 1], g[:, 2]], axis=1)

