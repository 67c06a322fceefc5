"""Main rotor (paper Section 3, Eqs. 7-69) against invariants, analytic limits and physics.

What is checked, through the Python API (the C core does the work):

1. blade-element kinematics = the SymPy kinematics of tools/derive_flaplag.py
   (which tests/test_flaplag_derivation.py shows equal the printed Eqs. 20-22),
   and the generalized gravity forces = the printed Eqs. 48-49;
2. the rotating-frame Jacobi integral of the flap-lag motion in vacuum is
   conserved, and with dampers it decays by exactly the damper work;
3. small-perturbation flap and lag frequencies (and the flap-lag coupling
   through the blade pitch) and the lag damping ratio = linear theory;
4. a CCW rotor in mirrored flight gives the mirrored loads and derivative;
5. hover thrust and torque = blade-element momentum theory;
6. signs: thrust vs collective, power absorbed in hover, windmilling in
   steep descent, the hub-moment response to cyclic (phase < 90 deg);
7. the 2/rev thrust of the 2-bladed rotor in forward flight;
8. the coupled body and blade accelerations satisfy Newton-Euler with the
   reported loads and the blades' Lagrange equations with the body
   accelerations (consistency of loads() and derivative()).

Unless said otherwise the quasi-steady uniform inflow is used (the paper's
Section 3.1 assumption and what the BEMT comparison needs) and the vehicle is
high above the ground.
"""
from __future__ import annotations

import importlib.util
import inspect
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import helisim as hs
from helisim import StateIndex as S
from helisim.airfoil import AirfoilTable

ROOT = Path(__file__).resolve().parent.parent
ALT = 100.0   # [m]: far out of ground effect
BODY_ACC = [S.u, S.v, S.w, S.p, S.q, S.r]


def _load_generator():
    spec = importlib.util.spec_from_file_location("derive_flaplag_mr", ROOT / "tools" / "derive_flaplag.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


gen = _load_generator()

_CTOR = inspect.signature(hs.Helicopter).parameters
INFLOWS = list(getattr(hs.Helicopter, "INFLOW_MODELS", {"uniform": None}))
#: The components these tests are about; every other one (ground effect, actuators,
#: tail rotor, fuselage, ...) is switched off, so that the main rotor and the rigid
#: body are all there is (ideal actuators: the blade pitch is the control u).
MAIN_ROTOR = ("rotor_dynamics", "rotor_aero", "rotor_loads", "rigid_body")


def make(inflow="uniform", comps=None, **params):
    """A T-REX with parameter overrides, main-rotor components and inflow model."""
    components = {n: False for n in hs.Helicopter.COMPONENTS if n not in MAIN_ROTOR}
    components.update(comps or {})
    kw = {}
    if "inflow" in _CTOR:
        kw["inflow"] = inflow
    if "engine" in _CTOR:
        kw["engine"] = "governed"     # constant rotor speed
    return hs.Helicopter(hs.Params.trex(**params), components=components, **kw)


VACUUM = {"rotor_aero": False, "rigid_body": False}   # aero off, body held (test stand)
STAND = {"rigid_body": False}                         # body held, aero on


def blade(x, k):
    o = S.BLADE0 + 4 * k
    return x[o:o + 4]


def run(h, x, u, n, dt=None):
    """n RK4 steps; all states (n + 1, nx)."""
    out = [x]
    for _ in range(n):
        x = h.step(x, u, dt)
        out.append(x)
    return np.array(out)


def sym_values(h, x, k, theta, acc=None):
    """Numeric values of the generator's input symbols for blade k."""
    p, d = h.params, h.derived
    o = S.BLADE0 + 4 * k
    vals = dict(e_P=p.e_P, e_L=p.e_L, e_F=p.e_F, M_bl=p.M_bl, C0=d["C0"], I_beta=d["I_beta"],
                Gamma=float(p.Gamma), x_H=p.x_H, y_H=p.y_H, z_H=p.z_H,
                psi=x[S.psi_rotor] + 2 * math.pi * k / p.N_b, theta=theta,
                beta=x[o], zeta=x[o + 1], beta_dot=x[o + 2], zeta_dot=x[o + 3],
                u=x[S.u], v=x[S.v], w=x[S.w], p=x[S.p], q=x[S.q], r=x[S.r], Omega=x[S.Omega])
    for i, name in enumerate(gen.ACCEL):
        vals[name] = 0.0 if acc is None else acc[i]
    return [vals[n] for n in gen.IN_FIELDS]


def pitch_eq23(h, x, u, k):
    """Blade pitch of paper Eq. 23 (no twist term at the flap hinge) at blade k's azimuth."""
    p = h.params
    o = S.BLADE0 + 4 * k
    a = x[S.psi_rotor] + 2 * math.pi * k / p.N_b + p.psi_PA
    return (u[0] + u[1] * math.cos(a) + u[2] * math.sin(a)
            - p.K_theta_beta * x[o] - p.K_theta_zeta * x[o + 1])


# =================================================================== 1. kinematics
@pytest.fixture(scope="module")
def sym_kin():
    kin = gen.kinematics()
    args = [gen.S[n] for n in gen.IN_FIELDS] + [gen.R_DM]
    return {"HP": sp.lambdify(args, kin["HP"], "numpy"), "V": sp.lambdify(args, kin["V"], "numpy"),
            "dB": sp.lambdify(args, kin["dP_dbeta"], "numpy"),
            "dZ": sp.lambdify(args, kin["dP_dzeta"], "numpy")}


def random_state(h, rng):
    x = h.initial_state(altitude=ALT, u=rng.uniform(-10, 10), v=rng.uniform(-5, 5),
                        w=rng.uniform(-5, 5), phi=rng.uniform(-0.5, 0.5), theta=rng.uniform(-0.5, 0.5),
                        psi=rng.uniform(-3, 3), p=rng.uniform(-2, 2), q=rng.uniform(-2, 2),
                        r=rng.uniform(-2, 2), Omega=rng.uniform(100, 160))
    x[S.psi_rotor] = rng.uniform(-math.pi, math.pi)
    for k in range(h.params.N_b):
        o = S.BLADE0 + 4 * k
        x[o:o + 2] = rng.uniform(-0.3, 0.3, 2)
        x[o + 2:o + 4] = rng.uniform(-5, 5, 2)
    u = np.array([rng.uniform(-0.1, 0.2), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.0])
    return x, u


@pytest.mark.parametrize("Gamma", [-1, 1])
def test_blade_kinematics_match_sympy_eqs_20_22(sym_kin, Gamma):
    """P0 + r P1 and V0 + r V1 of the C kinematics = SymPy Eqs. 9 and 18 (= printed 20-22).

    Random states with every body velocity and rate, flap, lag, their rates,
    collective and both cyclics nonzero, a swashplate phase, pitch-flap and
    pitch-lag coupling and a lateral hub offset; three stations along the
    blade.  The two sides are the same expressions evaluated in a different
    order: differences are rounding, ~1e-16 of the scales |P| ~ 1 m and
    |V| ~ Omega R ~ 130 m/s; 1e-12 of the scale leaves four orders of margin
    while a wrong sign or missing term (>= 1e-3 of the scale here) fails.
    The virtual displacements dP/dbeta = r dbeta1 and dP/dzeta = dzeta0 + r
    dzeta1 (Eqs. 43-46), which carry every generalized force, are checked too.
    """
    h = make(Gamma=Gamma, psi_PA=0.3, K_theta_beta=0.2, K_theta_zeta=-0.1, y_H=0.02)
    rng = np.random.default_rng(11 + Gamma)
    for _ in range(4):
        x, u = random_state(h, rng)
        scale_V = x[S.Omega] * h.params.R_rot
        for k in range(h.params.N_b):
            K = h._model.blade_kinematics(x, u, k)
            th = pitch_eq23(h, x, u, k)
            assert K["theta"] == pytest.approx(th, abs=1e-15)
            assert math.isclose(K["psi"], x[S.psi_rotor] + math.pi * k, abs_tol=1e-15)
            base = sym_values(h, x, k, th)
            for r in (0.0, 0.37, h.derived["R_bl"]):
                HP = np.asarray(sym_kin["HP"](*base, r), float).ravel()
                V = np.asarray(sym_kin["V"](*base, r), float).ravel()
                dB = np.asarray(sym_kin["dB"](*base, r), float).ravel()
                dZ = np.asarray(sym_kin["dZ"](*base, r), float).ravel()
                np.testing.assert_allclose(K["P0"] + r * K["P1"], HP, rtol=0, atol=1e-12)
                np.testing.assert_allclose(K["V0"] + r * K["V1"], V, rtol=0, atol=1e-12 * scale_V)
                np.testing.assert_allclose(r * K["dbeta1"], dB, rtol=0, atol=1e-12)
                np.testing.assert_allclose(K["dzeta0"] + r * K["dzeta1"], dZ, rtol=0, atol=1e-12)


@pytest.mark.parametrize("Gamma", [-1, 1])
def test_gravity_generalized_forces_match_eqs_48_49(Gamma):
    """The generalized gravity forces = the paper's printed Eqs. 48-50 (exact forms).

    Scale g (C0 + e_F M_bl) ~ 1.2 N m; the two are different arrangements of
    the same products, so 1e-12 N m is rounding with margin.
    """
    h = make(Gamma=Gamma, comps={"rotor_aero": False})
    p, d = h.params, h.derived
    rng = np.random.default_rng(5)
    G = float(Gamma)
    for _ in range(5):
        x, u = random_state(h, rng)
        L = h.loads(x, u)
        A1 = -math.sin(x[S.theta])
        A2 = math.cos(x[S.theta]) * math.sin(x[S.phi])
        A3 = math.cos(x[S.theta]) * math.cos(x[S.phi])
        for k, b in enumerate(L["blades"]):
            be, ze = blade(x, k)[:2]
            sps, cps = math.sin(b["psi"]), math.cos(b["psi"])
            st, ct = math.sin(b["theta"]), math.cos(b["theta"])
            sb, cb, sz, cz = math.sin(be), math.cos(be), math.sin(ze), math.cos(ze)
            Qz = p.g * (p.e_F * p.M_bl + d["C0"] * cb) * (
                A1 * cps * sz - A1 * sps * ct * cz - A2 * G * cps * ct * cz - A2 * G * sps * sz
                + A3 * cz * st)
            Qb = p.g * d["C0"] * (
                A1 * cps * cz * sb + A1 * sps * ct * sz * sb - A1 * sps * cb * st
                + A2 * G * cps * ct * sz * sb - A2 * G * cps * cb * st - A2 * G * sps * cz * sb
                - A3 * ct * cb - A3 * sz * st * sb)
            assert b["Q_beta_grav"] == pytest.approx(Qb, abs=1e-12)
            assert b["Q_zeta_grav"] == pytest.approx(Qz, abs=1e-12)


# ============================================================= 2. Jacobi integral
def jacobi(h, x, u, part="J"):
    """Rotating-frame Jacobi integral of all blades (hub fixed, Omega constant).

    With the hub at rest and psi = Omega t the blade Lagrangian is
    L = T2 + T1 + T0 - V: T2 = 1/2 int |P'|^2 dm (P' the velocity from the flap
    and lag rates alone), T1 the gyroscopic (Coriolis) part, linear in the
    rates, T0 = 1/2 Omega^2 int |dP/dpsi|^2 dm, V the hinge springs.  L has no
    explicit time dependence, so h = T2 - T0 + V is conserved (T1 does no
    work).  P = P0 + r P1 is linear in r, so the integrals are exact with the
    mass moments M_bl, C0 = int r dm, I_beta = int r^2 dm.
    """
    p, d = h.params, h.derived
    M, C0, I = p.M_bl, d["C0"], d["I_beta"]

    def quad(a0, a1):
        return M * a0 @ a0 + 2 * C0 * a0 @ a1 + I * a1 @ a1

    J = T2 = 0.0
    for k in range(p.N_b):
        K = h._model.blade_kinematics(x, u, k)
        be, ze, bd, zd = blade(x, k)
        a0 = zd * K["dzeta0"]                       # P' = a0 + r a1
        a1 = bd * K["dbeta1"] + zd * K["dzeta1"]
        w0, w1 = K["Pd0"] - a0, K["Pd1"] - a1       # Omega dP/dpsi
        T2 += 0.5 * quad(a0, a1)
        J += 0.5 * quad(a0, a1) - 0.5 * quad(w0, w1) + 0.5 * p.K_S_beta * be**2 + 0.5 * p.K_S_zeta * ze**2
    return T2 if part == "T2" else J


def perturbed(h):
    x = h.initial_state(altitude=ALT)
    x[S.BLADE0:S.BLADE0 + 8] = [0.05, -0.03, 2.0, -1.5, -0.04, 0.02, -1.0, 3.0]
    return x


@pytest.mark.parametrize("Gamma", [-1, 1])
def test_jacobi_integral_conserved_in_vacuum(Gamma):
    """No aero, no gravity, no dampers, body held, constant Omega: J is conserved.

    Collective 7 deg (so flap and lag are coupled through the pitched hinges),
    a lag spring (so its energy term is exercised), a large nonlinear
    perturbation of both blades, 20 revolutions.  The drift measured is the
    RK4 amplitude error, ~N (h omega)^6 / 72 in energy (h omega = 0.3 for the
    flap mode at 24 steps/rev): 4.4e-3 of the perturbation energy at 24
    steps/rev and 1.4e-4 at 48.  Asserted: < 5e-4 at 48 steps/rev, and halving
    the step shrinks the drift by > 16 (i.e. it is integration error that
    vanishes as h -> 0, not a model term; a non-conservative term in the
    equations would give a drift independent of h).  The perturbation energy
    really moves between kinetic and potential forms (the relative kinetic
    energy T2 swings by more than half of it), so the
    conservation is not vacuous.
    """
    h = make(comps=VACUUM, Gamma=Gamma, g=0.0, K_D_beta=0.0, K_D_zeta=0.0, K_S_zeta=20.0)
    u = np.array([0.12, 0.0, 0.0, 0.0])
    J_eq = jacobi(h, h.initial_state(altitude=ALT), u)   # blades at rest at beta = zeta = 0
    x0 = perturbed(h)
    E0 = jacobi(h, x0, u) - J_eq
    assert E0 > 1.0
    drift = {}
    for spr in (24, 48):
        dt = h.dt_default * 24 / spr
        xs = run(h, x0, u, 20 * spr, dt)
        Js = np.array([jacobi(h, x, u) for x in xs])
        drift[spr] = np.max(np.abs(Js - Js[0])) / E0
        T2 = np.array([jacobi(h, x, u, "T2") for x in xs])
        assert np.ptp(T2) > 0.5 * E0
    assert drift[48] < 5e-4, drift
    assert drift[24] / drift[48] > 16.0, drift


def test_jacobi_integral_decays_by_damper_work():
    """With hinge dampers, dJ/dt = -K_Dbeta beta_dot^2 - K_Dzeta zeta_dot^2 (Eq. 60).

    5 revolutions at 96 steps/rev; J loses 73 % of the perturbation energy and
    the damper work matches it to 2.4e-7 of it (measured).
    The damper work is integrated by Simpson's rule on the step samples
    (error ~ h^4, ~1e-7 here) and J itself carries the RK4 error (~1e-5 at 96
    steps/rev, see the test above): 1e-4 of the perturbation energy is the
    tolerance.  A damper acting with the wrong coefficient or on the wrong rate
    changes the energy budget by O(1).
    """
    h = make(comps=VACUUM, g=0.0, K_D_beta=0.3, K_D_zeta=5.0, K_S_zeta=20.0)
    p = h.params
    u = np.array([0.12, 0.0, 0.0, 0.0])
    J_eq = jacobi(h, h.initial_state(altitude=ALT), u)
    x0 = perturbed(h)
    E0 = jacobi(h, x0, u) - J_eq
    spr, nrev = 96, 5
    dt = h.dt_default * 24 / spr
    xs = run(h, x0, u, nrev * spr, dt)
    Js = np.array([jacobi(h, x, u) for x in xs])
    P = -(p.K_D_beta * (xs[:, S.BLADE0 + 2] ** 2 + xs[:, S.BLADE0 + 6] ** 2)
          + p.K_D_zeta * (xs[:, S.BLADE0 + 3] ** 2 + xs[:, S.BLADE0 + 7] ** 2))
    n = len(P) - 1
    assert n % 2 == 0
    W = dt / 3 * (P[0] + P[-1] + 4 * P[1:-1:2].sum() + 2 * P[2:-1:2].sum())
    dJ = Js[-1] - Js[0]
    assert dJ < -0.5 * E0
    assert abs(dJ - W) < 1e-4 * E0, (dJ / E0, W / E0)


# ============================================================ 3. flap-lag frequencies
def linear_flap_lag(h, theta):
    """Mass and stiffness matrices of (beta, zeta) about beta = zeta = 0 in vacuum.

    Derived from the centrifugal potential -1/2 Omega^2 int (x^2 + y^2) dm with
    the P-L-F geometry of Eq. 9 (at beta = zeta = 0, rho = e_F + r):
      beta:  horizontal radius^2 = (e + r cos b)^2 + r^2 sin^2(th) sin^2(b),
             e = e_P + e_L + e_F  ->  K_bb = K_Sb + Omega^2 (I_beta cos^2 th + e C0)
      zeta:  radius^2 = (E + rho cos z)^2 + cos^2(th) rho^2 sin^2(z), E = e_P + e_L
             ->  K_zz = K_Sz + Omega^2 (E (e_F M_bl + C0) + sin^2(th) A22)
      cross: x = -cos(th) rho sin z - sin(th) r sin b
             ->  K_bz = -Omega^2 sin(th) cos(th) (e_F C0 + I_beta)
    A = diag(I_beta, A22), A22 = I_beta + 2 e_F C0 + e_F^2 M_bl (Eq. 36).  The
    Coriolis (gyroscopic) coupling vanishes at this equilibrium: dP/dbeta x
    dP/dzeta is radial, normal to the rotor axis.  At th = 0 the matrices are
    diagonal and give the brief's omega_beta, omega_zeta.
    """
    p, d = h.params, h.derived
    Om, I, C0, M = p.Omega_nom, d["I_beta"], d["C0"], p.M_bl
    e, E = p.e_P + p.e_L + p.e_F, p.e_P + p.e_L
    A22 = I + 2 * p.e_F * C0 + p.e_F**2 * M
    s, c = math.sin(theta), math.cos(theta)
    Kbb = p.K_S_beta + Om**2 * (I * c**2 + e * C0)
    Kzz = p.K_S_zeta + Om**2 * (E * (p.e_F * M + C0) + s**2 * A22)
    Kbz = -Om**2 * s * c * (p.e_F * C0 + I)
    return np.diag([I, A22]), np.array([[Kbb, Kbz], [Kbz, Kzz]])


def zero_crossings(t, y):
    s = np.signbit(y)
    i = np.nonzero(s[:-1] != s[1:])[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


@pytest.mark.parametrize("Gamma", [-1, 1])
@pytest.mark.parametrize("theta0,K_S_zeta", [(0.0, 0.0), (0.15, 30.0)])
def test_flap_and_lag_frequencies_in_vacuum(Gamma, theta0, K_S_zeta):
    """Free response in each linear mode: frequency and mode shape = linear theory.

    Paper T-REX (K_Sbeta = 162.69): omega_beta = 162.44 rad/s (1.149/rev),
    omega_zeta = 57.71 rad/s (0.408/rev) at theta = 0; at theta = 0.15 rad the
    pitched hinges couple flap and lag (K_bz = -185 N m against K_zz = 270 N m).
    Each mode is started from its predicted shape at 1e-3 rad and tracked 15
    revolutions at 48 steps/rev.  Frequency from zero crossings (linear
    interpolation; the curvature vanishes there, error O(h^3)).  Error budget:
    RK4 phase error (h omega)^4 / 120 < 5e-6, nonlinearity O(amplitude^2) =
    1e-6: measured |error| < 4e-6; tolerance 1e-4 (a missing e C0 or sin^2
    term moves the frequency by > 1e-3).  The other coordinate must stay on
    the mode shape to 1e-2 of the amplitude: the nonlinear (Coriolis
    beta beta_dot) forcing is O(amplitude) = 1e-3 relative, while a wrong or
    missing K_bz gives a beating of order 0.3 at theta = 0.15.
    """
    h = make(comps=VACUUM, Gamma=Gamma, g=0.0, K_D_zeta=0.0, K_S_zeta=K_S_zeta)
    A, K = linear_flap_lag(h, theta0)
    w2, V = np.linalg.eig(np.linalg.solve(A, K))
    u = np.array([theta0, 0.0, 0.0, 0.0])
    spr, nrev = 48, 15
    dt = h.dt_default * 24 / spr
    t = np.arange(nrev * spr + 1) * dt
    for mode in range(2):
        v = V[:, mode] / np.max(np.abs(V[:, mode])) * 1e-3
        x0 = h.initial_state(altitude=ALT)
        x0[S.BLADE0], x0[S.BLADE0 + 1] = v
        xs = run(h, x0, u, nrev * spr, dt)
        b, z = xs[:, S.BLADE0], xs[:, S.BLADE0 + 1]
        main, other = (b, z) if abs(v[0]) >= abs(v[1]) else (z, b)
        vm, vo = (v[0], v[1]) if abs(v[0]) >= abs(v[1]) else (v[1], v[0])
        tc = zero_crossings(t, main)
        assert len(tc) >= 8
        w_meas = math.pi * (len(tc) - 1) / (tc[-1] - tc[0])
        w_th = math.sqrt(w2[mode].real)
        assert w_meas == pytest.approx(w_th, rel=1e-4), (mode, w_meas, w_th)
        assert np.max(np.abs(other - vo / vm * main)) < 1e-2 * 1e-3
        # the second blade was not excited and stays at rest (blades independent on a held
        # body): only rounding reaches it (measured 1e-14 rad, rad/s)
        assert np.max(np.abs(xs[:, S.BLADE0 + 4:S.BLADE0 + 8])) < 1e-10
    if theta0 == 0.0:
        # the brief's closed forms
        p, d = h.params, h.derived
        Om = p.Omega_nom
        e = p.e_P + p.e_L + p.e_F
        wb = math.sqrt((p.K_S_beta + Om**2 * (d["I_beta"] + e * d["C0"])) / d["I_beta"])
        A22 = d["I_beta"] + 2 * p.e_F * d["C0"] + p.e_F**2 * p.M_bl
        wz = math.sqrt((p.K_S_zeta + Om**2 * (p.e_P + p.e_L) * (p.e_F * p.M_bl + d["C0"])) / A22)
        assert sorted(np.sqrt(w2.real)) == pytest.approx([wz, wb], rel=1e-12)


def test_lag_damping_ratio():
    """K_Dzeta = 5 (paper): zeta_d = K_D / (2 A22 omega_zeta) = 0.680, heavily damped lag.

    The free lag response from zeta(0) = 1e-3 rad must follow the damped
    linear oscillator exp(-zeta_d w t)(z0 cos w_d t + zeta_d w z0 / w_d sin w_d t)
    for 4 revolutions (48 steps/rev): measured deviation 2e-8 of z0 (RK4 and
    O(z0^2) nonlinearity); tolerance 1e-5 of z0.  Also the log decrement
    between successive extrema (|zeta| falls ~18x per half cycle) gives back
    zeta_d to 1e-3 (extrema located where zeta_dot changes sign, linear
    interpolation of a flat function: error O(h^2 omega^2 delta) ~ 1e-4).
    """
    h = make(comps=VACUUM, g=0.0)
    p = h.params
    A, K = linear_flap_lag(h, 0.0)
    A22 = A[1, 1]
    wz = math.sqrt(K[1, 1] / A22)
    zd = p.K_D_zeta / (2 * A22 * wz)
    assert zd == pytest.approx(0.6805, abs=1e-4)
    wd = wz * math.sqrt(1 - zd**2)
    spr, nrev = 48, 4
    dt = h.dt_default * 24 / spr
    x0 = h.initial_state(altitude=ALT)
    z0 = 1e-3
    x0[S.BLADE0 + 1] = z0
    xs = run(h, x0, np.zeros(4), nrev * spr, dt)
    t = np.arange(len(xs)) * dt
    z, zdot = xs[:, S.BLADE0 + 1], xs[:, S.BLADE0 + 3]
    za = np.exp(-zd * wz * t) * (z0 * np.cos(wd * t) + zd * wz * z0 / wd * np.sin(wd * t))
    assert np.max(np.abs(z - za)) < 1e-5 * z0
    i = np.nonzero(np.signbit(zdot[1:-1]) != np.signbit(zdot[2:]))[0] + 1
    f = zdot[i] / (zdot[i] - zdot[i + 1])
    ext = z[i] + f * (z[i + 1] - z[i])
    assert len(ext) >= 2
    delta = math.log(abs(ext[0] / ext[1]))      # per half cycle: pi zeta / sqrt(1 - zeta^2)
    assert delta / math.hypot(math.pi, delta) == pytest.approx(zd, abs=1e-3)


# ================================================================= 4. mirror symmetry
MIRROR_STATE = ("x_E", "v", "phi", "psi", "p", "r")


@pytest.mark.parametrize("inflow", INFLOWS)
@pytest.mark.parametrize("comps", [{}, STAND], ids=["free", "held"])
def test_mirror_symmetry_ccw_vs_cw(inflow, comps):
    """A CCW rotor in the mirror-image flight of a CW one gives the mirror-image loads.

    Mirror = reflection y -> -y of the body x-z plane.  Polar vectors flip
    their y component (x_E, v, F_y, wind v_w, y_H), axial vectors their x and
    z components (p, r, M_x, M_z), the Euler angles phi and psi change sign;
    inertia products I_xy, I_yz change sign.  The rotor: M T_HB6(psi, Gamma)
    = T_HB6(psi, -Gamma) with M = diag(1, -1, 1), so the blade at azimuth psi
    of the mirrored rotor is the mirror image of the blade at the SAME psi:
    psi_rotor, the blade states and -- since the swashplate (Eq. 23) is phased
    in that azimuth -- all controls theta_0, theta_1c, theta_1s, psi_PA are
    unchanged (the physical lateral meaning of theta_1c flips with Gamma by
    itself), and so are the inflow harmonics lambda_s, lambda_c (Eq. 65 in
    blade azimuth).  Then the derivative maps with the same signs as the state
    and the loads as above.  Every product changes at most its sign, so the
    two sides agree to rounding: 1e-12 of the largest entry.  As a check that
    the test can fail, the naive mapping theta_1c -> -theta_1c does not give a
    mirror image.
    """
    base = dict(y_H=0.015, I_xy=0.004, I_yz=-0.006, psi_PA=0.2, K_theta_beta=0.1)
    mirr = dict(base, y_H=-base["y_H"], I_xy=-base["I_xy"], I_yz=-base["I_yz"])
    hA = make(inflow, comps, Gamma=-1, **base)
    hB = make(inflow, comps, Gamma=1, **mirr)
    sgn = np.ones(hA.nx)
    for n in MIRROR_STATE:
        sgn[S[n]] = -1.0
    fm, mm = np.array([1.0, -1.0, 1.0]), np.array([-1.0, 1.0, -1.0])
    rng = np.random.default_rng(7)
    for _ in range(3):
        xA = hA.initial_state(altitude=ALT, x_N=1.0, x_E=2.0, u=8.0, v=-2.0, w=1.0, phi=0.1,
                              theta=-0.05, psi=0.7, p=0.5, q=-0.3, r=0.8)
        xA[S.psi_rotor] = rng.uniform(0, 2 * math.pi)
        xA[S.lambda_0:S.lambda_c + 1] = [0.03, 0.004, -0.006]
        for k in range(2):
            o = S.BLADE0 + 4 * k
            xA[o:o + 2] = rng.uniform(-0.05, 0.05, 2)
            xA[o + 2:o + 4] = rng.uniform(-2, 2, 2)
        xB = xA * sgn
        u = np.array([0.1, 0.03, -0.02, 0.05])
        wA = np.array([1.0, 2.0, 0.5])
        wB = wA * fm
        dA, dB = hA.derivative(xA, u, wind=wA), hB.derivative(xB, u, wind=wB)
        np.testing.assert_allclose(dB, dA * sgn, rtol=0, atol=1e-12 * np.max(np.abs(dA)))
        LA, LB = hA.loads(xA, u, wind=wA), hB.loads(xB, u, wind=wB)
        for key in ("F_MR", "F_MR_aero", "F_MR_inertial", "F_total"):
            np.testing.assert_allclose(LB[key], LA[key] * fm, rtol=0, atol=1e-12 * np.max(np.abs(LA[key])))
        for key in ("M_MR", "M_MR_aero_hub", "M_MR_inertial_hub", "M_total"):
            np.testing.assert_allclose(LB[key], LA[key] * mm, rtol=0, atol=1e-12 * np.max(np.abs(LA[key])))
        for key in ("thrust", "torque", "C_T", "beta_0", "beta_1c", "beta_1s"):
            assert LB[key] == pytest.approx(LA[key], rel=1e-12, abs=1e-15)
        # the time evolution stays mirrored (two revolutions)
        np.testing.assert_allclose(hB.step(xB, u, n=48, wind=wB), hA.step(xA, u, n=48, wind=wA) * sgn,
                                   rtol=1e-9, atol=1e-9)
        # the naive lateral-cyclic flip is not the mirror image
        uN = u * [1, -1, 1, 1]
        FN = hB.loads(xB, uN, wind=wB)["F_MR_aero"]
        assert np.max(np.abs(FN - LA["F_MR_aero"] * fm)) > 1e-3 * np.max(np.abs(LA["F_MR_aero"]))


# ======================================================================= 5. BEMT
def settled(h, x, u, nrev=8):
    """Time-march nrev revolutions, then sample one revolution (24 steps): loads list."""
    x = h.step(x, u, n=24 * nrev)
    out = []
    for _ in range(24):
        out.append(h.loads(x, u))
        x = h.step(x, u)
    return out, x


def bemt_hover(h, theta, af):
    """Blade-element momentum theory, uniform inflow, linear lift, hover.

    y from the shaft: lift from y1 = Delta_e + r_c to y2 = Delta_e + B R_bl
    (tip loss), drag to Delta_e + R_bl, as in Eqs. 56-59.  Small inflow angle
    phi = lambda R / y:
      T = N_b int 1/2 rho (Omega y)^2 c a (theta - phi) dy,  C_T = 2 lambda^2
    (a quadratic in lambda), and
      Q = N_b int 1/2 rho (Omega y)^2 c (c_l phi + c_d) y dy,
    c_d from the table at the section's angle of attack and Reynolds number.
    The lift slope a is fitted to the table at |alpha| <= 4 deg at the
    Reynolds number of 0.75 R_bl (the table is linear there: 0.11 / deg).
    """
    p, d = h.params, h.derived
    Om, R, c, rho, Nb = p.Omega_nom, p.R_rot, p.c_bl, p.rho, p.N_b
    De, Rbl = d["Delta_e"], d["R_bl"]
    Re75 = rho * Om * (De + 0.75 * Rbl) * c / p.mu_air
    al = np.radians(np.linspace(-4, 4, 9))
    a = np.polyfit(al, af.evaluate(al, np.full_like(al, Re75))[0], 1)[0]
    y1, y2 = De + p.r_c, De + p.B_tip * Rbl
    k = Nb * rho * c * a * Om**2 / 2
    At = k * (y2**3 - y1**3) / 3 * theta
    Bt = k * R * (y2**2 - y1**2) / 2
    Cm = 2 * rho * math.pi * R**4 * Om**2          # T = C_T rho pi R^2 (Omega R)^2 = 2 lambda^2 ...
    lam = (-Bt + math.sqrt(Bt**2 + 4 * Cm * At)) / (2 * Cm)
    T = At - Bt * lam
    Qi = k * (theta * lam * R * (y2**3 - y1**3) / 3 - lam**2 * R**2 * (y2**2 - y1**2) / 2)
    yd = np.linspace(y1, De + Rbl, 2001)
    phi = lam * R / yd
    cd = af.evaluate(theta - phi, rho * Om * yd * c / p.mu_air)[1]
    f = 0.5 * rho * (Om * yd) ** 2 * c * cd * yd
    Q0 = Nb * np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(yd))
    return T, Qi + Q0, lam, a


@pytest.mark.parametrize("theta_deg", [2.0, 4.0, 6.0])
def test_hover_thrust_and_torque_vs_bemt(theta_deg):
    """Settled hover on the test stand vs BEMT at the same collective.

    Measured (T-REX): thrust 24.8/68.0/118.1 N at 2/4/6 deg, model/BEMT - 1 =
    -0.0006, +0.0004, +0.0010; torque 2.64/3.94/6.15 N m, +0.0009, +0.0015,
    +0.0021; inflow within 0.05 %.  (At 8 and 10 deg the table's lift leaves
    the straight line near the tip: thrust +0.13 % and -1.5 % -- not asserted.)
    What the BEMT neglects, each a few 1e-4 to 1e-3 of the thrust: coning
    (cos beta_0, beta_0 <= 0.025), lag sweep
    (zeta ~ 0.008), the drag component of thrust (c_d phi / c_l ~ 1e-3), the
    exact vs small inflow angle (phi^2 at the inboard stations), the 5-point
    quadrature of a non-polynomial integrand.  Tolerance 1 % on thrust and
    inflow, 2 % on torque (its profile part depends on c_d(alpha, Re) at the
    5 Gauss stations); dropping the tip loss (+9 % thrust), the root offset
    Delta_e (~ -30 %) or a blade would fail.
    """
    h = make(comps=STAND)
    th = math.radians(theta_deg)
    u = np.array([th, 0.0, 0.0, 0.0])
    loads, x = settled(h, h.initial_state(altitude=ALT), u, nrev=16)
    T = np.mean([L["thrust"] for L in loads])
    Q = np.mean([L["torque"] for L in loads])
    lam = loads[-1]["lambda"][0]
    # settled: the start transient decays ~2.5x per revolution; after 16 revolutions the
    # thrust is steady to ~1e-7 and the blades at rest in the rotating frame
    assert np.ptp([L["thrust"] for L in loads]) < 1e-5 * T
    assert np.max(np.abs(blade(x, 0)[2:])) < 1e-5
    Tb, Qb, lamb, a = bemt_hover(h, th, AirfoilTable.naca0015())
    assert a == pytest.approx(0.11 * 180 / math.pi, rel=1e-3)
    assert T == pytest.approx(Tb, rel=1e-2)
    assert lam == pytest.approx(lamb, rel=1e-2)
    assert Q == pytest.approx(Qb, rel=2e-2)


# ========================================================================= 6. signs
def test_thrust_monotone_in_collective_and_torque_positive():
    """Collective 0..10 deg (hover, test stand): thrust rises strictly, torque > 0 (power absorbed).

    At theta_0 = 0 the symmetric NACA 0015 gives ~zero thrust (|T| < 1 N);
    each 1 deg adds 8 N (0 -> 1 deg, the inflow grows with the thrust) to 27 N;
    asserted > 5 N per degree.
    """
    h = make(comps=STAND)
    T, Q = [], []
    for deg in range(0, 11):
        u = np.array([math.radians(deg), 0.0, 0.0, 0.0])
        loads, _ = settled(h, h.initial_state(altitude=ALT), u, nrev=10)
        T.append(np.mean([L["thrust"] for L in loads]))
        Q.append(np.mean([L["torque"] for L in loads]))
        # momentum theory: the power absorbed is at least the ideal induced power
        P = np.mean([L["power"] for L in loads])
        P_ideal = max(T[-1], 0.0) ** 1.5 / math.sqrt(2 * h.params.rho * math.pi * h.params.R_rot ** 2)
        assert P > P_ideal, (deg, P, P_ideal)
    assert abs(T[0]) < 1.0
    assert np.all(np.diff(T) > 5.0), T
    assert np.all(np.array(Q) > 0.0), Q


@pytest.mark.parametrize("theta_deg", [0.0, -2.0])
def test_steep_descent_windmills(theta_deg):
    """Axial descent at 10 m/s (w > 0, ~2.6 v_h: windmill-brake state): the air drives the rotor.

    The inflow comes up through the disk, tilting the lift forward: aerodynamic
    torque < 0 (measured -3.3 / -3.6 N m at 0 / -2 deg against +4.5 N m to
    hover).  Asserted < -1 N m, far from the 0 crossing (at 8 m/s and 0 deg it
    is only -0.2 N m).  Climb-positive mu_z < 0 is reported.
    """
    h = make(comps=STAND)
    u = np.array([math.radians(theta_deg), 0.0, 0.0, 0.0])
    loads, _ = settled(h, h.initial_state(altitude=ALT, w=10.0), u)
    Q = np.mean([L["torque"] for L in loads])
    assert Q < -1.0
    assert loads[0]["mu_z"] == pytest.approx(-10.0 / (h.params.Omega_nom * h.params.R_rot), rel=1e-3)


def flap_hub_linear_phase(h, theta0):
    """Hover flap response phase lag to 1/rev cyclic from linear theory.

    I beta'' + D beta' + K_bb beta = F theta_cyc, with (uniform inflow, linear lift)
    D = 1/2 rho c a Omega int r^2 y dr, F = 1/2 rho c a Omega^2 int r y^2 dr,
    y = Delta_e + r, r from r_c to B R_bl; at the forcing frequency Omega:
    tan(phase) = Omega D / (K_bb - I Omega^2), amplitude F / |K_bb - I Omega^2 + i Omega D|.
    """
    p, d = h.params, h.derived
    A, K = linear_flap_lag(h, theta0)
    r = np.linspace(p.r_c, p.B_tip * d["R_bl"], 2001)
    y = d["Delta_e"] + r
    a = 0.11 * 180 / math.pi
    q = 0.5 * p.rho * p.c_bl * a
    trap = lambda f: np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r))  # noqa: E731
    Om = p.Omega_nom
    D = q * Om * trap(r**2 * y)
    F = q * Om**2 * trap(r * y**2)
    den = complex(K[0, 0] - A[0, 0] * Om**2, Om * D)
    return math.degrees(math.atan2(den.imag, den.real)), F / abs(den)


@pytest.mark.parametrize("Gamma", [-1, 1])
def test_cyclic_hub_moment_phase(Gamma):
    """Cyclic pitch gives a hub moment lagging the pitch input by less than 90 deg.

    Convention (Eq. 23): theta = theta_0 + theta_1c cos psi + theta_1s sin psi,
    psi = 0 over the tail, increasing with rotation; a blade at psi is at
    (-cos psi, Gamma sin psi) in body axes, psi = 90 deg on the advancing side.
    theta_1s > 0 puts the pitch maximum on the advancing side.  A flap response
    lagging by phi has its maximum at psi = 90 deg + phi; the disk high point
    there, d = (-cos psi_m, Gamma sin psi_m), and the hub spring and offset
    moment turn the body towards it: M ~ d x (-z) = (-Gamma cos phi, sin phi)
    for theta_1s.  phi = 90 deg (articulated, no offset) would be a pure
    nose-up pitching moment; the stiff hub (K_Sbeta = 162.69, nu_beta =
    1.15/rev, forcing below resonance) gives phi < 90.  For theta_1c > 0 the
    maximum flap is at psi = phi: M ~ (-Gamma sin phi, -cos phi).

    Measured (rev-averaged M_MR after 10 revolutions, minus the zero-cyclic
    value, 2 deg cyclic, theta_0 = 0.08): phase 54.5 deg (M_MR about the CG;
    53.2 deg about the hub; 53.9 deg for the tip-path plane), both cyclics and
    both rotation directions; linear theory (flap_hub_linear_phase) 54.0 deg,
    flap amplitude 0.951 theta_cyc (measured 0.962).
    Asserted: 0 < phase < 90, the dominant component's sign (nose-up M_y > 0 for
    theta_1s > 0; roll towards the retreating side, M_x = -Gamma |M_x|, for
    theta_1c > 0), and the TPP phase within 5 deg of linear theory (neglected:
    flap-lag coupling through the pitched hinges, ~2 % in amplitude).
    """
    h = make(comps=STAND, Gamma=Gamma)
    th0, cyc = 0.08, math.radians(2.0)

    def revavg(u):
        loads, _ = settled(h, h.initial_state(altitude=ALT), u, nrev=10)
        return np.mean([L["M_MR"] for L in loads], axis=0), loads[-1]

    M0, _ = revavg(np.array([th0, 0.0, 0.0, 0.0]))
    phase_th, amp_th = flap_hub_linear_phase(h, th0)
    G = float(Gamma)
    phases = {}
    for name, u, e0, e90 in (
            ("1s", np.array([th0, 0.0, cyc, 0.0]), np.array([-G, 0.0]), np.array([0.0, 1.0])),
            ("1c", np.array([th0, cyc, 0.0, 0.0]), np.array([0.0, -1.0]), np.array([-G, 0.0]))):
        M, L = revavg(u)
        dM = (M - M0)[:2]
        phase = math.degrees(math.atan2(dM @ e90, dM @ e0))
        phases[name] = phase
        assert 0.0 < phase < 90.0, (name, phase, dM)
        assert np.linalg.norm(dM) > 5.0              # ~16 N m for 2 deg
        if name == "1s":
            assert dM[1] > 0.0 and dM[1] > abs(dM[0])     # nose-up pitch dominates (phase > 45)
            # TPP: flap maximum at psi = atan2(beta_1s, beta_1c) = 90 deg + lag
            lag = math.degrees(math.atan2(L["beta_1s"], L["beta_1c"])) - 90.0
        else:
            assert -G * dM[0] > 0.0 and abs(dM[0]) > abs(dM[1])
            lag = math.degrees(math.atan2(L["beta_1s"], L["beta_1c"]))
        assert lag == pytest.approx(phase_th, abs=5.0)
        assert math.hypot(L["beta_1c"], L["beta_1s"]) / cyc == pytest.approx(amp_th, rel=0.05)
    # hover is axisymmetric: both cyclics respond with the same phase
    assert phases["1s"] == pytest.approx(phases["1c"], abs=0.1)


# ============================================================== 7. N_b/rev vibration
def test_two_per_rev_thrust_in_forward_flight():
    """2-bladed rotor, body held at u = 10 m/s (mu = 0.08): thrust has a 2/rev harmonic.

    FFT of the thrust over one settled revolution (20 revolutions settling,
    48 samples/rev).  Measured: mean 127 N, 2/rev amplitude 1.73 N (1.4 %),
    4/rev 7e-3 N, odd harmonics ~1e-4 N (the blades are identical, so the
    rotor loads repeat every half revolution; what remains is the last
    transient).  Asserted: 2/rev > 0.5 % of the mean, odd harmonics < 1 % of
    the 2/rev one; in hover (axisymmetric) every harmonic < 1e-6 of the mean.
    """
    spr = 48
    for uu, has_vib in ((10.0, True), (0.0, False)):
        h = make(comps=STAND)
        u = np.array([0.08, 0.0, 0.0, 0.0])
        x = h.step(h.initial_state(altitude=ALT, u=uu), u, n=24 * 20)
        dt = h.dt_default * 24 / spr
        T = []
        for _ in range(spr):
            T.append(h.loads(x, u)["thrust"])
            x = h.step(x, u, dt)
        c = np.fft.rfft(T) / spr
        amp = 2 * np.abs(c)
        mean = c[0].real
        if has_vib:
            assert amp[2] > 5e-3 * mean, amp[:6]
            assert max(amp[1], amp[3], amp[5]) < 1e-2 * amp[2], amp[:6]
        else:
            assert np.max(amp[1:spr // 2]) < 1e-6 * mean, amp[:6]


# ======================================================= 8. coupled body-blade dynamics
@pytest.fixture(scope="module")
def lagrange_lhs():
    st = gen.structured()
    args = [gen.S[n] for n in gen.IN_FIELDS] + [gen.BETA_DDOT, gen.ZETA_DDOT]
    return sp.lambdify(args, [st["LHS_beta"], st["LHS_zeta"]], "numpy")


@pytest.mark.parametrize("inflow", INFLOWS)
@pytest.mark.parametrize("Gamma", [-1, 1])
def test_body_and_blade_accelerations_consistent(lagrange_lhs, inflow, Gamma):
    """Free body, everything on: derivative() and loads() describe one consistent motion.

    (a) Newton-Euler of the whole vehicle (body + blades at their actual
        positions; changed with issue 9 from the Table-1 rigid body, Eqs. 2-3):
        the rates of the loads' linear and angular momentum along the derivative
        (central differences, ~1e-9 relative) balance the external loads,
        p' + omega x p = F_ext and H_O' + omega x H_O + V x p = M_ext, with
        F_ext = F_total - F_MR_inertial + m g and M_ext the same moments plus the
        weight's moment S x g, S the first moment of body and blades about O
        (from the blade positions); loads' accel_b equals the accelerations.
        The balance is exact for a blade pitch constant in time: the kinematics
        take theta_dot = 0 (paper, after Eq. 24), so (a) is checked with the
        collective alone (with cyclic the pitch rate of a flapped blade, ~5 rad/s,
        moves its mass by an amount the model leaves out).
    (b) M_MR = M_aero_hub + M_inertial_hub + r_H x F_MR, F_MR = aero + inertial.
    (c) each blade's flap and lag accelerations satisfy its Lagrange equations
        (SymPy structured form, Eqs. 25-35, body accelerations included) with
        the generalized forces the loads report (aero, gravity) plus the
        hinge springs and dampers (Eqs. 60-61) -- i.e. the body and the blades
        were solved together, each seeing the other's accelerations.
    Large rates, attitude, cyclic, blade motion, lateral hub offset and an
    inertia product make every coupling term count.  All are the same
    arithmetic up to rounding: scales are the loads (~100 N, ~10 N m) and the
    blade moments (~100 N m); 1e-9 of them is rounding with margin, while the
    coupling terms are ~1e-1 of them.
    """
    h = make(inflow, {}, Gamma=Gamma, y_H=0.01, I_xy=0.003)
    p, d = h.params, h.derived
    rng = np.random.default_rng(21)
    for _ in range(3):
        x = h.initial_state(altitude=ALT, u=6.0, v=-2.0, w=1.5, phi=0.2, theta=-0.1, psi=0.3,
                            p=rng.uniform(-1, 1), q=rng.uniform(-1, 1), r=rng.uniform(-1, 1))
        x[S.psi_rotor] = rng.uniform(0, 2 * math.pi)
        for k in range(2):
            o = S.BLADE0 + 4 * k
            x[o:o + 2] = rng.uniform(-0.03, 0.03, 2)
            x[o + 2:o + 4] = rng.uniform(-4, 4, 2)
        u = np.array([0.09, 0.02, -0.03, 0.0])
        xd = h.derivative(x, u)
        L = h.loads(x, u)
        V, w = x[S.u:S.w + 1], x[S.p:S.r + 1]
        ph, th = x[S.phi], x[S.theta]
        g = p.g * np.array([-math.sin(th), math.cos(th) * math.sin(ph), math.cos(th) * math.cos(ph)])
        acc = xd[BODY_ACC]
        # (a)
        np.testing.assert_allclose(L["accel_b"], acc, rtol=0, atol=1e-12 * np.max(np.abs(acc)))
        rH = np.array([p.x_H, p.y_H, p.z_H])
        eps = 1e-6
        ua = np.array([u[0], 0.0, 0.0, 0.0])
        xd, L = h.derivative(x, ua), h.loads(x, ua)
        Lp, Lm = h.loads(x + eps * xd, ua), h.loads(x - eps * xd, ua)
        pdot = (Lp["momentum_b"] - Lm["momentum_b"]) / (2 * eps)
        Hdot = (Lp["angmom_b"] - Lm["angmom_b"]) / (2 * eps)
        Sm = d["mass_body"] * np.asarray(d["c_body"])
        for k in range(p.N_b):
            kin = h._model.blade_kinematics(x, ua, k)
            Sm = Sm + p.M_bl * (rH + kin["P0"]) + d["C0"] * np.asarray(kin["P1"])
        F_ext = L["F_total"] - L["F_MR_inertial"] + p.mass * g
        M_ext = (L["M_total"] - L["M_MR_inertial_hub"] - np.cross(rH, L["F_MR_inertial"])
                 + np.cross(Sm, g))
        pm, Hm = L["momentum_b"], L["angmom_b"]
        np.testing.assert_allclose(pdot + np.cross(w, pm), F_ext, rtol=0, atol=1e-6 * 100)
        np.testing.assert_allclose(Hdot + np.cross(w, Hm) + np.cross(V, pm), M_ext, rtol=0, atol=1e-6 * 10)
        xd, L = h.derivative(x, u), h.loads(x, u)
        # (b)
        np.testing.assert_allclose(L["F_MR"], L["F_MR_aero"] + L["F_MR_inertial"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(L["M_MR"], L["M_MR_aero_hub"] + L["M_MR_inertial_hub"]
                                   + np.cross(rH, L["F_MR"]), rtol=0, atol=1e-9)
        # (c)
        accs = list(acc) + [xd[S.Omega]]
        for k, b in enumerate(L["blades"]):
            o = S.BLADE0 + 4 * k
            be, ze, bd, zd = x[o:o + 4]
            assert b["beta_ddot"] == xd[o + 2] and b["zeta_ddot"] == xd[o + 3]
            lhs = np.array(lagrange_lhs(*sym_values(h, x, k, b["theta"], accs), xd[o + 2], xd[o + 3]), float)
            Q = np.array([b["Q_beta_aero"] + b["Q_beta_grav"] - p.K_D_beta * bd - p.K_S_beta * be,
                          b["Q_zeta_aero"] + b["Q_zeta_grav"] - p.K_D_zeta * zd - p.K_S_zeta * ze])
            np.testing.assert_allclose(lhs, Q, rtol=0, atol=1e-9 * 100)
