"""Physical cross-checks of terms that no other test sees.

Each test compares the model with an independent first-principles result
(not with a number the model produced), and each fails on a plausible
one-line bug that survived the rest of the suite in a mutation run
(``tools/mutate.py``; issue 16):

- the rotor acceleration ``Omega_dot`` dropped from the lag equation;
- the vertical tail given the horizontal tail's normal;
- the sign of the blade twist (Eq. 24) flipped;
- blade azimuths hard-coded for two blades;
- ``mu`` and ``mu_z`` swapped in the quasi-steady uniform-inflow solve.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

import helisim as hs

S = hs.StateIndex


def _blade_integrals(heli):
    P, d = heli.params, heli.derived
    return P, d, d["Delta_e"], d["R_bl"]


# --------------------------------------------------------- Omega_dot in the lag equation
@pytest.mark.parametrize("Gamma", [-1, 1])
def test_lag_acceleration_from_rotor_acceleration_matches_lagrangian(Gamma):
    """A rotor speeding up drags the blades back about the lag hinge.

    Body held, rotor in vacuum (no aerodynamics), blades at zero flap and
    lag, no lag rate: the lag equation reduces to
    ``A_zeta zeta_ddot = c Omega_dot`` with, for a uniform blade of mass
    M outboard of the flap hinge (r from the flap hinge, a = e_P + e_L + e_F
    the flap hinge's distance from the shaft),
    ``c = int (a + r)(e_F + r) dm = a e_F M + (a + e_F) C0 + I_beta`` (the
    tangential inertia force ``(a + r) Omega_dot dm`` times its lever arm
    about the lag hinge) and ``A_zeta = e_F^2 M + 2 e_F C0 + I_beta``
    (paper Eq. 36).  Two states that differ only in the shaft power give two
    rotor accelerations; the lag accelerations must differ by exactly
    ``c / A_zeta`` times their difference, and positive: a positive lag
    angle moves the blade against the rotation (checked from the
    kinematics).  Tolerance 1e-9 relative: both sides are exact algebra,
    round-off only.
    """
    heli = hs.Helicopter(hs.Params.trex(Gamma=Gamma),
                         components={"rigid_body": False, "rotor_aero": False}, engine="off")
    P, d, _, _ = _blade_integrals(heli)
    x = heli.initial_state(altitude=30.0)
    u = np.zeros(4)
    res = []
    for P_shaft in (0.0, 500.0):
        x[S.P_shaft] = P_shaft
        L = heli.loads(x, u)
        res.append((L["Omega_dot"], np.array([b["zeta_ddot"] for b in L["blades"]])))
    dOmega = res[1][0] - res[0][0]
    dzeta = res[1][1] - res[0][1]
    assert dOmega > 1.0, "the shaft power must accelerate the free rotor"
    a = P.e_P + P.e_L + P.e_F
    M, C0, Ib, eF = P.M_bl, d["C0"], d["I_beta"], P.e_F
    expected = (a * eF * M + (a + eF) * C0 + Ib) / (eF**2 * M + 2 * eF * C0 + Ib)
    np.testing.assert_allclose(dzeta / dOmega, expected, rtol=1e-9)
    # positive lag = against the rotation: dP/dzeta opposes the rotational velocity
    k = heli._model.blade_kinematics(x, u, 0)
    assert np.dot(k["dzeta1"], k["V1"]) < 0


# --------------------------------------------------------------- vertical tail in sideslip
def test_vertical_tail_side_force_in_sideslip_is_flat_plate_lift():
    """In pure sideslip the fin carries the side force and the tailplane none.

    Flat-plate theory at small incidence: normal force ``q S cl_alpha beta``
    on the fin (normal along y), opposing the sideslip; the horizontal tail
    (normal along z) sees zero incidence and carries no normal force.  Rotor
    and fuselage off so nothing else acts.  Tolerance 2 %: the model uses
    ``cl_alpha sin(a) cos(a)`` blended towards the flat-plate stall curve,
    which differs from ``cl_alpha a`` by 0.7 % at 0.1 rad.
    """
    p = hs.Params.trex(S_HT=0.010, S_VT=0.012)
    heli = hs.Helicopter(p, components={"rotor_aero": False, "rotor_loads": False,
                                        "tail_rotor": False, "fuselage": False})
    V, beta = 10.0, 0.1
    x = heli.initial_state(altitude=30.0, u=V * np.cos(beta), v=V * np.sin(beta))
    L = heli.loads(x, np.zeros(4))
    q = 0.5 * p.rho * V**2
    expected_Y = -q * p.S_VT * p.cl_alpha_VT * beta
    np.testing.assert_allclose(L["F_VT"][1], expected_Y, rtol=0.02)
    assert abs(L["F_VT"][2]) < 1e-9 * abs(expected_Y)
    # the tailplane: friction along the flow only, no side or normal force
    assert abs(L["F_HT"][2]) < 1e-9 * abs(expected_Y)
    # and in pure incidence the roles swap
    alpha = 0.1
    x = heli.initial_state(altitude=30.0, u=V * np.cos(alpha), w=V * np.sin(alpha))
    L = heli.loads(x, np.zeros(4))
    expected_Z = -q * p.S_HT * p.cl_alpha_HT * alpha
    np.testing.assert_allclose(L["F_HT"][2], expected_Z, rtol=0.02)
    assert abs(L["F_VT"][1]) < 1e-9 * abs(expected_Z)


# ---------------------------------------------------------------------------- blade twist
def _mean_hover_thrust(theta_0, theta_wash):
    heli = hs.Helicopter(hs.Params.trex(theta_wash=theta_wash),
                         components={"rigid_body": False}, inflow="uniform")
    x = heli.initial_state(altitude=30.0)
    u = np.array([theta_0, 0.0, 0.0, 0.0])
    x = heli.step(x, u, n=24 * 15)          # flapping settled (flap mode damped in ~3 revs)
    T = []
    for _ in range(24):
        T.append(heli.loads(x, u)["thrust"])
        x = heli.step(x, u)
    return float(np.mean(T))


def test_linear_twist_equals_a_collective_shift_weighted_by_dynamic_pressure():
    """Blade-element theory: at equal thrust (hence equal uniform inflow), a
    linear twist ``theta_wash r / R_bl`` acts as a collective shift
    ``theta_wash W`` with ``W = int (r/R_bl) (Delta_e + r)^2 dr / int
    (Delta_e + r)^2 dr`` over the lifting span ``[r_c, B R_bl]`` (the
    element's lift goes as its dynamic pressure, ``(Omega (Delta_e + r))^2``,
    times its pitch).  The model's twisted rotor and the untwisted rotor
    whose collective gives the same thrust must differ by that shift.
    Washout (negative twist) must need *more* collective.  Tolerance 2 % of
    the shift: the airfoil table is slightly non-linear between the two
    blades' incidences, and coning differs at second order.
    """
    heli = hs.Helicopter()
    P, _, De, Rb = _blade_integrals(heli)
    f = lambda r: (De + r) ** 2  # noqa: E731
    lo, hi = P.r_c, P.B_tip * Rb
    W = integrate.quad(lambda r: r / Rb * f(r), lo, hi)[0] / integrate.quad(f, lo, hi)[0]
    tw = np.radians(-8.0)
    th = np.radians(10.0)
    T_tw = _mean_hover_thrust(th, tw)
    # secant iteration for the untwisted collective with the same thrust
    a, b = th, th + W * tw + np.radians(0.3)
    Ta, Tb = _mean_hover_thrust(a, 0.0), _mean_hover_thrust(b, 0.0)
    for _ in range(4):
        c = b - (Tb - T_tw) * (b - a) / (Tb - Ta)
        a, Ta = b, Tb
        b, Tb = c, _mean_hover_thrust(c, 0.0)
    shift = b - th
    assert shift < 0, "washout must act as less collective"
    np.testing.assert_allclose(shift, W * tw, rtol=0.02)


# ------------------------------------------------------------- blade count and azimuths
def _rotor_history(N_b, u_fwd=8.0):
    p = hs.Params.trex(N_b=N_b, I_xx=0.6, I_yy=1.0, I_zz=0.9)
    heli = hs.Helicopter(p, components={"rigid_body": False})
    x = heli.initial_state(altitude=30.0, u=u_fwd)
    u = np.radians([6.0, 1.0, -1.0, 0.0])
    dt = 2 * np.pi / (24 * p.Omega_nom)      # 1/24 rev (governed rotor: stable at this step)
    x = heli.step(x, u, dt, n=24 * 20)      # periodic orbit reached
    F, beta = [], []
    for _ in range(24):                     # one revolution, 24 samples (divisible by 2, 3, 4)
        L = heli.loads(x, u)
        F.append(np.r_[L["F_MR"], L["M_MR"]])
        beta.append([x[S.BLADE0 + 4 * k] for k in range(N_b)])
        x = heli.step(x, u, dt)
    return np.array(F), np.array(beta)


@pytest.mark.parametrize("N_b", [3, 4])
def test_blades_are_evenly_spaced_hub_loads_repeat_every_blade_passage(N_b):
    """With N_b identical, evenly spaced blades on the periodic orbit in
    forward flight, the hub loads repeat every 1/N_b revolution (only
    N_b/rev harmonics pass to the hub), and blade k's flap history is blade
    0's delayed by k/N_b revolution.  Body held, so the orbit is exactly
    periodic.  Tolerance: 1e-3 of the load range (the orbit is settled to
    that level after 20 revolutions)."""
    F, beta = _rotor_history(N_b)
    shift = 24 // N_b
    scale = np.ptp(F, axis=0) + np.abs(F).mean(axis=0)
    err = np.abs(np.roll(F, -shift, axis=0) - F).max(axis=0)
    assert np.all(err < 1e-3 * scale), (err, scale)
    for k in range(1, N_b):
        np.testing.assert_allclose(np.roll(beta[:, 0], -k * shift), beta[:, k],
                                   atol=1e-3 * np.ptp(beta[:, 0]))
    # and the flapping is not trivially constant (forward flight, cyclic applied)
    assert np.ptp(beta[:, 0]) > np.radians(0.2)


# ------------------------------------------------------------------- uniform inflow
@pytest.mark.parametrize("u_b, w_b", [(0.0, -3.0), (10.0, 0.0), (8.0, -2.0)])
def test_uniform_inflow_satisfies_glauert_momentum_theory(u_b, w_b):
    """Quasi-steady uniform inflow in climb and forward flight satisfies
    Glauert's momentum equation ``lambda_i = C_T / (2 sqrt(mu^2 + (mu_z +
    lambda_i)^2))`` with ``mu = u / (Omega R)``, ``mu_z = -w / (Omega R)``
    (climb positive) computed here from the state, and C_T from the blade
    elements.  Out of ground effect (50 m), no vortex-ring state (climb or
    level).  Tolerance 1e-6 relative: the inflow iteration's convergence."""
    heli = hs.Helicopter(components={"rigid_body": False}, inflow="uniform")
    P = heli.params
    x = heli.initial_state(altitude=50.0, u=u_b, w=w_b)
    u = np.radians([8.0, 0.0, 0.0, 0.0])
    x = heli.step(x, u, n=24 * 10)
    L = heli.loads(x, u)
    OR = x[S.Omega] * P.R_rot
    mu, mu_z = u_b / OR, -w_b / OR
    np.testing.assert_allclose([L["mu"], L["mu_z"]], [mu, mu_z], atol=1e-12)
    assert L["k_ground"] == pytest.approx(1.0, abs=1e-6)
    lam = L["lambda"][0]
    np.testing.assert_allclose(lam, L["C_T"] / (2 * np.hypot(mu, mu_z + lam)), rtol=1e-6)
