# Type stub of the C extension helisim._core (csrc/python/coremodule.c).
# tests/test_typing.py checks that every public name of the module is here and
# the reverse; update both together.
from typing import Any, Final

import numpy as np
from numpy.typing import ArrayLike, NDArray

_F64 = NDArray[np.float64]

class HelisimError(Exception): ...
class ParameterError(HelisimError, ValueError): ...
class SimulationError(HelisimError, RuntimeError): ...

class EnvelopeError(SimulationError):
    state: str
    value: float
    limit: float
    status: int
    stage: int
    x: _F64
    t: float

class CrashError(EnvelopeError): ...

class Model:
    """Immutable C model (hs_model_t); params is a dict overriding the T-REX values."""

    def __init__(
        self,
        params: dict[str, float | int] | None = None,
        *,
        components: int | None = None,
        airfoil: tuple[Any, ...] | None = None,
        inflow: int = ...,
        engine: int = ...,
        fuselage: tuple[Any, ...] | None = None,
        envelope: dict[str, float | bool] | None = None,
    ) -> None: ...
    @property
    def envelope(self) -> dict[str, float | bool]: ...
    @property
    def nx(self) -> int: ...
    @property
    def params(self) -> dict[str, float | int]: ...
    @property
    def derived(self) -> dict[str, float]: ...
    @property
    def state_names(self) -> tuple[str, ...]: ...
    def derivative(
        self,
        x: ArrayLike,
        u: ArrayLike,
        *,
        t: float = 0.0,
        wind: ArrayLike | None = None,
        force: ArrayLike | None = None,
        moment: ArrayLike | None = None,
        engine_failed: object = False,
    ) -> _F64: ...
    def step(
        self,
        x: ArrayLike,
        u: ArrayLike,
        dt: float | None = None,
        n: int = 1,
        *,
        t: float = 0.0,
        wind: ArrayLike | None = None,
        force: ArrayLike | None = None,
        moment: ArrayLike | None = None,
        engine_failed: object = False,
    ) -> _F64: ...
    def loads(
        self,
        x: ArrayLike,
        u: ArrayLike,
        *,
        t: float = 0.0,
        wind: ArrayLike | None = None,
        force: ArrayLike | None = None,
        moment: ArrayLike | None = None,
        engine_failed: object = False,
    ) -> dict[str, Any]: ...
    def blade_kinematics(self, x: ArrayLike, u: ArrayLike, k: int) -> dict[str, Any]: ...
    def trim(
        self,
        V_ned: ArrayLike,
        *,
        pqr: ArrayLike | None = None,
        psi: float = 0.0,
        altitude: float = 30.0,
        wind: ArrayLike | None = None,
        autorotation: bool = False,
        guess: ArrayLike | None = None,
        x_guess: ArrayLike | None = None,
        settle_revs: int = 8,
        max_iter: int = 40,
        tol: float = 1e-4,
    ) -> dict[str, Any]: ...
    def periodic_average(
        self,
        x: ArrayLike,
        u: ArrayLike,
        settle_revs: int = 6,
        hold_omega: bool = True,
        *,
        wind: ArrayLike | None = None,
        engine_failed: object = False,
    ) -> dict[str, Any]: ...

class Dryden:
    """Per-vehicle Dryden turbulence generator (MIL-F-8785C)."""

    def __init__(self, seed: int = 0) -> None: ...
    @property
    def params(self) -> tuple[_F64, _F64]: ...
    def set_low_altitude(self, altitude: float, W20: float, /) -> None: ...
    def set_params(self, sigma: ArrayLike, L: ArrayLike, /) -> None: ...
    def step(self, airspeed: float, dt: float, /) -> _F64: ...

class Batch:
    """n vehicles on one Model, stepped in C by a thread pool (csrc/batch.c)."""

    def __init__(self, model: Model, n: int, threads: int = 0) -> None: ...
    @property
    def n(self) -> int: ...
    @property
    def nx(self) -> int: ...
    @property
    def threads(self) -> int: ...
    @property
    def kernel(self) -> str: ...
    @kernel.setter
    def kernel(self, name: str) -> None: ...
    @property
    def state(self) -> _F64: ...
    @property
    def time(self) -> _F64: ...
    @property
    def status(self) -> NDArray[np.int32]: ...
    @property
    def which(self) -> NDArray[np.int32]: ...
    def step(
        self,
        controls: ArrayLike,
        n: int = 1,
        *,
        dt: float | None = None,
        wind: ArrayLike | None = None,
        force: ArrayLike | None = None,
        moment: ArrayLike | None = None,
        engine_failed: ArrayLike | None = None,
        active: ArrayLike | None = None,
    ) -> int: ...
    def periodic_average(
        self,
        controls: ArrayLike,
        settle_revs: int,
        hold_omega: bool = True,
        *,
        wind: ArrayLike | None = None,
        engine_failed: ArrayLike | None = None,
    ) -> tuple[_F64, _F64, NDArray[np.int32]]: ...
    def reset(self, index: Any, states: ArrayLike | None = None, t: ArrayLike | float | None = None) -> None: ...

def param_table() -> tuple[tuple[str, str, str, str, str], ...]: ...
def trex_params() -> dict[str, float | int]: ...
def validate_params(values: dict[str, Any], /) -> None: ...
def T_ob(phi: float, theta: float, psi: float, /) -> _F64: ...
def linsolve(A: ArrayLike, b: ArrayLike, /) -> _F64: ...
def strerror(status: int, /) -> str: ...
def envelope_table() -> tuple[tuple[str, str, str, float | bool], ...]: ...
def eig(A: ArrayLike, /) -> tuple[_F64, _F64, _F64]: ...
def available_kernels() -> list[str]: ...

FIXED_STATE_NAMES: Final[tuple[str, ...]]
BLADE_STATE_NAMES: Final[tuple[str, ...]]
CONTROL_NAMES: Final[tuple[str, ...]]
#: Vehicles the vector kernels evaluate together (C HS_BATCH_BLOCK), and the
#: batch size from which ``kernel="auto"`` picks them (HS_BATCH_VECTOR_MIN).
BATCH_BLOCK: Final[int]
BATCH_VECTOR_MIN: Final[int]
COMP_ROTOR_DYNAMICS: Final[int]
COMP_ROTOR_AERO: Final[int]
COMP_ROTOR_LOADS: Final[int]
COMP_RIGID_BODY: Final[int]
COMP_GROUND_EFFECT: Final[int]
COMP_ACTUATORS: Final[int]
COMP_TAIL_ROTOR: Final[int]
COMP_FUSELAGE: Final[int]
COMP_EMPENNAGE: Final[int]
COMP_GROUND_CONTACT: Final[int]
COMP_ALL: Final[int]
COMP_DEFAULT: Final[int]
INFLOW_DYNAMIC: Final[int]
INFLOW_UNIFORM: Final[int]
ENGINE_GOVERNED: Final[int]
ENGINE_LIMITED: Final[int]
ENGINE_OFF: Final[int]
X_BLADE0: Final[int]
BLADE_NSTATE: Final[int]
MAX_BLADES: Final[int]
NU: Final[int]
C_VERSION: Final[str]
HS_OK: Final[int]
HS_EINVAL: Final[int]
HS_EPARAM: Final[int]
HS_ENONFINITE: Final[int]
HS_ESINGULAR: Final[int]
HS_ENOCONV: Final[int]
HS_ENOMEM: Final[int]
HS_ELAPACK: Final[int]
HS_EINTERRUPTED: Final[int]
HS_EDIVERGED: Final[int]
HS_EDOMAIN: Final[int]
