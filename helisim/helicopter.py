"""The :class:`Helicopter` facade over the C model."""
from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from . import linear as _linear
from . import trim as _trim
from .params import Params
from .state import StateIndex


class Helicopter:
    """A helicopter model: immutable parameters and the C core's equations of motion.

    Parameters
    ----------
    params : Params, optional
        Model parameters; the built-in Align T-REX (paper Table 1) when omitted.
    components : dict, optional
        Switch components on or off for studies and tests, e.g.
        ``{"rotor_aero": False}`` (a rotor in vacuum) or ``{"actuators": True}``
        (servo lag and the Table 1 rate limits; off by default, when the
        commands are only clipped to the position limits); see
        :attr:`COMPONENTS`.
    airfoil : helisim.airfoil.AirfoilTable, optional
        Main-rotor section table; the built-in NACA 0015 by default.
    fuselage : helisim.fuselage.FuselageTable, optional
        Fuselage coefficient tables; the built-in scaled Bo-105 by default
        (their reference area and length are ``params.S_ref_fus, L_ref_fus``).
    engine : {"governed", "limited", "off"}
        "governed": rotor speed held exactly, required power reported;
        "limited": proportional governor with the shaft power limited to
        ``params.P_max``, so the rotor droops when the demand exceeds it;
        "off": autorotation.  ``engine_failed=True`` in the calls (or
        ``simulate(..., engine_failure_time=...)``) switches any mode to the
        shaft-power decay of Eq. 71.
    inflow : {"dynamic", "uniform"}
        "dynamic": the three Pitt-Peters states (hub axes) are integrated;
        "uniform": quasi-steady uniform inflow solved in every call from the
        blade-element thrust (the inflow states are then held).

    Notes
    -----
    The state is a float64 vector of length :attr:`nx` laid out as
    :data:`helisim.STATE_NAMES` (see :mod:`helisim.state`); the controls are
    ``u = (theta_0, theta_1c, theta_1s, theta_TR)`` in rad.  The model is
    the paper's: rigid body (Eqs. 1-5), per-blade flap-lag dynamics of the
    P-L-F rotor with blade-element loads on the NACA 0015 table (Eqs. 7-69),
    Pitt-Peters inflow with Johnson's vortex-ring-state model and ground
    effect (Eqs. 62-65), rotor speed and engine (Eqs. 70-73), Bailey tail
    rotor (Eqs. 74-80), fuselage tables (Eqs. 81-83), flat-plate tails,
    actuators, wind and optional skid contact.
    """

    #: Component names accepted by ``components=`` (on by default unless marked OFF).
    COMPONENTS = {
        "rotor_dynamics": _core.COMP_ROTOR_DYNAMICS,  # integrate blade flap-lag (else frozen)
        "rotor_aero": _core.COMP_ROTOR_AERO,          # aerodynamic loads on the blades
        "rotor_loads": _core.COMP_ROTOR_LOADS,        # main-rotor loads act on the body
        "rigid_body": _core.COMP_RIGID_BODY,          # body free (else held: constant velocity,
                                                      # attitude and rates, e.g. a rotor test stand)
        "ground_effect": _core.COMP_GROUND_EFFECT,    # main-rotor ground effect
        "actuators": _core.COMP_ACTUATORS,            # servo lag and rate limits; OFF by default
                                                      # (ideal: commands clipped to the limits)
        "tail_rotor": _core.COMP_TAIL_ROTOR,          # Bailey tail rotor
        "fuselage": _core.COMP_FUSELAGE,              # fuselage tables (scaled Bo-105)
        "empennage": _core.COMP_EMPENNAGE,            # flat-plate tails (areas 0 by default)
        "ground_contact": _core.COMP_GROUND_CONTACT,  # skids on the ground z = 0; OFF by default
    }

    #: Components that together make the vehicle a rigid body alone, e.g.
    #: ``Helicopter(components=Helicopter.RIGID_BODY_ONLY)`` for disturbance studies.
    RIGID_BODY_ONLY = {"rotor_dynamics": False, "rotor_aero": False, "rotor_loads": False,
                       "tail_rotor": False, "fuselage": False, "empennage": False}

    #: Engine models accepted by ``engine=`` (paper Section 3.7).
    ENGINE_MODES = {"governed": _core.ENGINE_GOVERNED, "limited": _core.ENGINE_LIMITED,
                    "off": _core.ENGINE_OFF}

    #: Inflow models accepted by ``inflow=``.
    INFLOW_MODELS = {"dynamic": _core.INFLOW_DYNAMIC, "uniform": _core.INFLOW_UNIFORM}

    def __init__(self, params: Params | None = None, *, components: dict[str, bool] | None = None,
                 airfoil=None, fuselage=None, inflow: str = "dynamic",
                 engine: str = "governed") -> None:
        if params is None:
            params = Params.trex()
        if not isinstance(params, Params):
            raise TypeError(f"params must be a helisim.Params, got {type(params).__name__}")
        mask = _core.COMP_DEFAULT
        for name, on in (components or {}).items():
            if name not in self.COMPONENTS:
                raise ValueError(f"unknown component {name!r}; known: {', '.join(self.COMPONENTS)}")
            if not isinstance(on, bool):
                raise TypeError(f"components[{name!r}] must be True or False, got {on!r}")
            if on:
                mask |= self.COMPONENTS[name]
            else:
                mask &= ~self.COMPONENTS[name]
        af_args = None
        if airfoil is not None:
            from .airfoil import AirfoilTable

            if not isinstance(airfoil, AirfoilTable):
                raise TypeError(f"airfoil must be a helisim.airfoil.AirfoilTable, got {type(airfoil).__name__}")
            g = airfoil.grid()
            af_args = (g.n_alpha, g.alpha0, g.dalpha, g.re, g.cl, g.cd, g.cm)
        fus_args = None
        if fuselage is not None:
            from .fuselage import FuselageTable

            if not isinstance(fuselage, FuselageTable):
                raise TypeError(f"fuselage must be a helisim.fuselage.FuselageTable, got {type(fuselage).__name__}")
            g = fuselage.grid()
            fus_args = (g.n_alpha, g.alpha0, g.dalpha, g.n_beta, g.beta0, g.dbeta, np.ascontiguousarray(g.c))
        if inflow not in self.INFLOW_MODELS:
            raise ValueError(f"inflow must be one of {', '.join(map(repr, self.INFLOW_MODELS))}, got {inflow!r}")
        if engine not in self.ENGINE_MODES:
            raise ValueError(f"engine must be one of {', '.join(map(repr, self.ENGINE_MODES))}, got {engine!r}")
        self._engine = engine
        self._params = params
        self._inflow = inflow
        self._components = {n: bool(mask & b) for n, b in self.COMPONENTS.items()}
        self._model = _core.Model(params.to_dict(), components=mask, airfoil=af_args, fuselage=fus_args,
                                  inflow=self.INFLOW_MODELS[inflow], engine=self.ENGINE_MODES[engine])
        self._derived = self._model.derived

    # ------------------------------------------------------------ properties
    @property
    def params(self) -> Params:
        """The model parameters (immutable)."""
        return self._params

    @property
    def derived(self) -> dict[str, Any]:
        """Derived constants computed once by the C core: Delta_e, R_bl [m], C0 [kg m],
        I_beta, I_b [kg m^2], gear_ratio, sigma, sigma_TR [-], speed_of_sound [m/s],
        inertia, inertia_inv (3x3), dt_default [s], nx; the body without its blades
        (Table 1 minus the blades' share at zero flap and lag): mass_body [kg],
        c_body (its CG wrt the vehicle CG) [m], inertia_body (3x3, about the vehicle
        CG) [kg m^2]."""
        return dict(self._derived)

    @property
    def nx(self) -> int:
        """Length of the state vector."""
        return self._model.nx

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the state entries of this model."""
        return self._model.state_names

    @property
    def dt_default(self) -> float:
        """Default RK4 step: 1/24 of a rotor revolution at the nominal speed [s]."""
        return self._derived["dt_default"]

    @property
    def inflow(self) -> str:
        """The main-rotor inflow model: "dynamic" (Pitt-Peters) or "uniform" (quasi-steady)."""
        return self._inflow

    @property
    def engine(self) -> str:
        """Engine model: "governed", "limited" (governor up to P_max) or "off"."""
        return self._engine

    @property
    def components(self) -> dict[str, bool]:
        """Which components are switched on."""
        return dict(self._components)

    # ------------------------------------------------------------- dynamics
    def initial_state(self, *, altitude: float = 0.0, x_N: float = 0.0, x_E: float = 0.0,
                      u: float = 0.0, v: float = 0.0, w: float = 0.0,
                      phi: float = 0.0, theta: float = 0.0, psi: float = 0.0,
                      p: float = 0.0, q: float = 0.0, r: float = 0.0,
                      Omega: float | None = None, lambda_0: float | None = None,
                      controls=None, P_shaft: float = 0.0) -> np.ndarray:
        """A state vector with the given rigid-body values, rotor at speed, all else zero.

        Parameters
        ----------
        altitude : float
            Height of the CG above the ground [m] (positive UP; the state holds
            ``x_Z = -altitude``).
        x_N, x_E : float
            North and east position [m].
        u, v, w : float
            Body-axis velocity [m/s].
        phi, theta, psi : float
            Roll, pitch, yaw [rad]; ``|theta|`` must be below 90 deg.
        p, q, r : float
            Body rates [rad/s].
        Omega : float, optional
            Rotor speed [rad/s]; the nominal speed when omitted.
        lambda_0 : float, optional
            Uniform inflow state [-]; when omitted, the momentum-theory hover
            value for the vehicle's weight, sqrt(m g / (2 rho A)) / (Omega R)
            (a good start for hover; the dynamic inflow settles within a few
            rotor revolutions from any value).
        controls : array_like (4,), optional
            Initial actuator positions [rad] (clipped to the limits); zero
            when omitted.  Start a run with the actuators at the first
            command to avoid a rate-limited ramp at t = 0.
        P_shaft : float
            Initial shaft-power state [W].
        """
        vals = dict(altitude=altitude, x_N=x_N, x_E=x_E, u=u, v=v, w=w, phi=phi, theta=theta,
                    psi=psi, p=p, q=q, r=r)
        if Omega is not None:
            vals["Omega"] = Omega
        for k, val in vals.items():
            if isinstance(val, (bool, complex, str)) or not np.isfinite(val):
                raise ValueError(f"argument '{k}' must be a finite real number, got {val!r}")
        if abs(theta) >= np.pi / 2:
            raise ValueError(f"argument 'theta' must satisfy |theta| < pi/2 (Euler singularity), got {theta!r}")
        if Omega is not None and Omega < 0:
            raise ValueError(f"argument 'Omega' must be >= 0 rad/s, got {Omega!r}")
        x = np.zeros(self.nx)
        S = StateIndex
        x[S.x_N], x[S.x_E], x[S.x_Z] = x_N, x_E, -altitude
        x[S.u], x[S.v], x[S.w] = u, v, w
        x[S.phi], x[S.theta], x[S.psi] = phi, theta, psi
        x[S.p], x[S.q], x[S.r] = p, q, r
        x[S.Omega] = self.params.Omega_nom if Omega is None else Omega
        if lambda_0 is None:
            P = self.params
            A = np.pi * P.R_rot**2
            OR = x[S.Omega] * P.R_rot
            lambda_0 = np.sqrt(P.mass * P.g / (2 * P.rho * A)) / OR if OR > 0 else 0.0
        elif isinstance(lambda_0, (bool, complex, str)) or not np.isfinite(lambda_0):
            raise ValueError(f"argument 'lambda_0' must be a finite real number, got {lambda_0!r}")
        x[S.lambda_0] = lambda_0
        if controls is not None:
            c = np.asarray(controls, dtype=float)
            if c.shape != (4,) or not np.all(np.isfinite(c)):
                raise ValueError(f"argument 'controls' must be 4 finite angles [rad], got {controls!r}")
            P = self.params
            lo = [P.theta_0_min, P.theta_1c_min, P.theta_1s_min, P.theta_TR_min]
            hi = [P.theta_0_max, P.theta_1c_max, P.theta_1s_max, P.theta_TR_max]
            x[S.act_theta_0:S.act_theta_TR + 1] = np.clip(c, lo, hi)
        if isinstance(P_shaft, (bool, complex, str)) or not np.isfinite(P_shaft):
            raise ValueError(f"argument 'P_shaft' must be a finite power [W], got {P_shaft!r}")
        x[S.P_shaft] = P_shaft
        return x

    def derivative(self, x, u, *, t: float = 0.0, wind=None, force=None, moment=None,
                   engine_failed: bool = False) -> np.ndarray:
        """State derivative dx/dt.

        Parameters
        ----------
        x : array_like, shape (nx,)
            State vector.
        u : array_like, shape (4,)
            Controls ``(theta_0, theta_1c, theta_1s, theta_TR)`` [rad].
        t : float
            Time [s].
        wind : array_like, shape (3,), optional
            Wind velocity in F_E (north, east, down) [m/s].
        force, moment : array_like, shape (3,), optional
            External force [N] and moment about the CG [N m] in body axes,
            added to the components' loads (disturbances, tests).
        engine_failed : bool
            The engine has failed: the shaft power decays (Eq. 71).

        Raises
        ------
        ValueError, TypeError
            Wrong shape, a dtype that does not cast safely to float64, or NaN/Inf,
            naming the argument (and the state entry).
        helisim.SimulationError
            Euler-angle singularity (|theta| = 90 deg) or a non-finite result.
        """
        return self._model.derivative(x, u, t=t, wind=wind, force=force, moment=moment,
                                      engine_failed=engine_failed)

    def step(self, x, u, dt: float | None = None, n: int = 1, *, t: float = 0.0,
             wind=None, force=None, moment=None, engine_failed: bool = False) -> np.ndarray:
        """Advance the state by ``n`` fixed RK4 steps of ``dt`` seconds; returns the new state.

        ``dt`` defaults to :attr:`dt_default` (1/24 rotor revolution, the paper's
        setting).  Inputs are held constant over the ``n`` steps.  The input ``x``
        is not modified.  Raises like :meth:`derivative`; on divergence
        :class:`helisim.SimulationError` says at which time.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"argument 'n' must be an int, got {type(n).__name__}")
        return self._model.step(x, u, dt, int(n), t=t, wind=wind, force=force, moment=moment,
                                engine_failed=engine_failed)

    def loads(self, x, u, *, t: float = 0.0, wind=None, force=None, moment=None,
              engine_failed: bool = False) -> dict[str, Any]:
        """Forces, moments and rotor diagnostics at one state (same computation as :meth:`derivative`).

        Returns a dict with, in body axes (N, N m, moments about the CG unless
        named ``_hub``): ``F_MR``, ``M_MR`` (main rotor on the body),
        ``F_MR_aero``, ``M_MR_aero_hub`` (aerodynamic part, Eq. 66),
        ``F_MR_inertial``, ``M_MR_inertial_hub`` (reaction of the blades' motion
        relative to the body, -int (P'' + 2 omega x P') dm),
        ``F_total``, ``M_total`` (everything but gravity); ``thrust`` [N, up],
        ``torque`` [N m, opposing rotation, Eq. 72], ``power`` [W], ``C_T``,
        ``lambda`` (inflow used), ``mu``, ``mu_z`` (climb positive),
        ``k_ground`` (ground-effect factor on the induced velocity), the
        tip-path-plane ``beta_0``, ``beta_1c``, ``beta_1s`` [rad], ``accel_b``
        (udot..rdot), ``inflow_iterations`` and ``blades``: per blade ``psi``,
        ``theta``, ``F_aero``, ``M_aero_hub``, generalized forces and
        ``beta_ddot``, ``zeta_ddot``.  Whole vehicle (body + blades at their
        actual positions): ``momentum_b`` [kg m/s], ``angmom_b`` (about the
        reference point O, the Table-1 CG) [kg m^2/s], ``kinetic_energy``,
        ``spring_energy`` (hinge springs) [J]; ``torque_shaft`` [N m]: the drive
        torque on the main rotor (engine less the driven tail rotor's load, or what
        the governor supplies).
        """
        return self._model.loads(x, u, t=t, wind=wind, force=force, moment=moment,
                                 engine_failed=engine_failed)

    def trim(self, V_N: float = 0.0, V_E: float = 0.0, V_Z: float = 0.0, **kwargs):
        """Trim at the inertial velocity (V_N, V_E, V_Z) [m/s], **V_Z positive UP**
        (paper's convention); see :func:`helisim.trim.trim` for the options
        (``engine="off"`` for steady autorotation) and the result."""
        return _trim.trim(self, V_N, V_E, V_Z, **kwargs)

    def linearize(self, trim_result, **kwargs):
        """Linear models about a trim point (Floquet analysis of the periodic system and
        the revolution-averaged rigid-body model); see :func:`helisim.linear.linearize`."""
        return _linear.linearize(self, trim_result, **kwargs)

    def floquet(self, x0, u, **kwargs):
        """Floquet analysis along the periodic orbit through ``x0``; see
        :func:`helisim.linear.floquet`."""
        return _linear.floquet(self, x0, u, **kwargs)

    def __repr__(self) -> str:
        p = self.params
        return (f"Helicopter(mass={p.mass} kg, N_b={p.N_b}, R_rot={p.R_rot} m, "
                f"Omega_nom={p.Omega_nom} rad/s, nx={self.nx})")
