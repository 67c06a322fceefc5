"""helisim: nonlinear flight dynamics of a small-scale flybarless helicopter.

The physics is a C core (``csrc/``) reached through the CPython/NumPy binding
``helisim._core``; this package is the friendly facade:

>>> import helisim as hs
>>> heli = hs.Helicopter()                 # built-in Align T-REX (paper Table 1)
>>> x = heli.initial_state(altitude=30.0)  # state vector, see hs.STATE_NAMES
>>> x1 = heli.step(x, [0, 0, 0, 0], n=24)  # one rotor revolution of RK4 steps

Units are SI and angles radians.  Body axes are x forward, y right, z down;
positions and velocities in F_o are north-east-DOWN (x_Z = -altitude).
"""
from ._openblas import preload as _preload

_preload()

from . import _core  # noqa: E402,F401  (helisim._core: the C binding)
from ._core import HelisimError, ParameterError, SimulationError  # noqa: E402
from .params import Params  # noqa: E402
from .state import (  # noqa: E402
    CONTROL_NAMES,
    STATE_NAMES,
    StateIndex,
    state_names,
)
from .helicopter import Helicopter  # noqa: E402
from .simulate import TimeHistory, simulate  # noqa: E402
from .turbulence import Dryden  # noqa: E402
from .trim import TrimError, TrimResult, TrimSweep, trim, trim_sweep  # noqa: E402
from .linear import FloquetModel, LinearModel, Linearization, floquet, linearize  # noqa: E402
from . import validation  # noqa: E402
from . import bo105, data, scenarios  # noqa: E402  (Bo-105 preset, shipped data, paper scenarios)
from .batch import Batch  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "Batch",
    "CONTROL_NAMES",
    "Dryden",
    "FloquetModel",
    "floquet",
    "LinearModel",
    "Linearization",
    "TrimError",
    "TrimResult",
    "TrimSweep",
    "linearize",
    "trim",
    "trim_sweep",
    "validation",
    "bo105",
    "data",
    "scenarios",
    "HelisimError",
    "Helicopter",
    "ParameterError",
    "Params",
    "STATE_NAMES",
    "SimulationError",
    "StateIndex",
    "TimeHistory",
    "simulate",
    "state_names",
]
