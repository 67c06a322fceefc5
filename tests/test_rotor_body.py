"""Exchange of angular momentum and inertia between the rotor and the body (issue 9,
items 1-2; issue 16, item 0: precone).

The model solves the body accelerations, the rotor acceleration and every blade's
flap and lag accelerations together (csrc/main_rotor.c): Newton-Euler of the whole
vehicle (the body without its blades + the blades at their actual positions), the
blades' Lagrange equations and the Lagrange equation of the rotor azimuth, all with
the inertial acceleration of every blade element.  These tests check the invariants
that follow (momentum, angular momentum, energy), the limits of the engine modes and
the split of the Table-1 inertia, each against quantities the test computes itself.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import helisim as hs
from helisim import StateIndex as S

DEG = math.pi / 180
#: rotor without aerodynamics, nothing else aerodynamic: a mechanical system
VACUUM = {"rotor_aero": False, "tail_rotor": False, "fuselage": False, "empennage": False}


def T_ob(phi, theta, psi):
    """Body -> NED rotation (3-2-1 Euler angles), written out here."""
    cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    return np.array([[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
                     [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
                     [-st, sf * ct, cf * ct]])


def inertial_invariants(h, x, u=np.zeros(4), **kw):
    """Linear momentum and angular momentum about the earth-fixed origin (NED), and
    the mechanical energy (kinetic + hinge springs), from the loads' body-axis values."""
    L = h.loads(x, u, **kw)
    T = T_ob(x[S.phi], x[S.theta], x[S.psi])
    p = T @ L["momentum_b"]
    r_O = x[S.x_N:S.x_Z + 1]
    H = T @ L["angmom_b"] + np.cross(r_O, p)
    return p, H, L["kinetic_energy"] + L["spring_energy"]


# --------------------------------------------------------- angular momentum, yaw
def yaw_run(engine, n=108, moment=1.0, duration=0.2):
    h = hs.Helicopter(hs.Params.trex(g=0.0), components=VACUUM, engine=engine)
    x0 = h.initial_state()
    x1 = h.step(x0, np.zeros(4), duration / n, n, moment=[0, 0, moment])
    return h, x0, x1


def test_yaw_moment_engine_off_rotor_free():
    """Engine off, rotor aerodynamics off, g = 0, a 1 N m yaw moment on the body for
    0.2 s.  The rotor is free about its shaft, so (a) the total angular momentum about
    the shaft changes by exactly the impulse 0.2 N m s; (b) the rotor's inertial spin
    is unchanged: the speed relative to the body changes by Gamma times the body's
    yaw-rate change; (c) the body yaws with the rotor's polar inertia (blades N_b I_b
    and hub I_hub) taken out, r_dot = M / (I_zz - N_b I_b - I_hub).
    Before issue 9: Omega stayed at 141.3700 and r_dot = M / I_zz = 3.18 rad/s^2.
    Tolerances: (a), (b) RK4 error over 108 steps ~1e-7; (c) the hub offset x_H = 0.01 m and the lateral-roll
    coupling through z_H move the effective inertia by ~0.4 %, 1 % allowed."""
    h, x0, x1 = yaw_run("off")
    p = h.params
    _, H0, _ = inertial_invariants(h, x0)
    _, H1, _ = inertial_invariants(h, x1)
    assert H1[2] - H0[2] == pytest.approx(0.2, abs=1e-6)
    assert x1[S.Omega] - x0[S.Omega] == pytest.approx(p.Gamma * (x1[S.r] - x0[S.r]), rel=1e-6)
    assert abs(x1[S.Omega] - x0[S.Omega]) > 1.0
    rdot = h.derivative(x0, np.zeros(4), moment=[0, 0, 1.0])[S.r]
    J = p.N_b * h.derived["I_b"] + p.I_hub
    assert rdot == pytest.approx(1.0 / (p.I_zz - J), rel=1e-2)
    assert rdot > 2.0 / p.I_zz


def test_yaw_moment_governed_keeps_relative_speed():
    """The governed engine keeps the relative rotor speed exactly (it supplies the
    torque), the total angular momentum still changes by the impulse only (the engine
    torque is internal), and over 0.2 s the lag dampers make the blades follow the
    body: r(0.2) = M t / I_zz within 2 % (the blades lag through the first ~20 ms,
    in which the body alone accelerates faster)."""
    h, x0, x1 = yaw_run("governed")
    p = h.params
    assert x1[S.Omega] == p.Omega_nom
    _, H0, _ = inertial_invariants(h, x0)
    _, H1, _ = inertial_invariants(h, x1)
    assert H1[2] - H0[2] == pytest.approx(0.2, abs=1e-6)
    assert x1[S.r] == pytest.approx(0.2 / p.I_zz, rel=2e-2)
    L = h.loads(x1, np.zeros(4), moment=[0, 0, 1.0])
    assert abs(L["torque_shaft"]) > 0.1   # the governor works against the blades' spin-up


def test_angular_momentum_constant_without_torque():
    """Engine and rotor aerodynamics off, g = 0, no external load, body and blades
    moving, lag dampers on (internal): momentum and angular momentum (about a fixed
    point) are constant to integration error.  RK4 over 10 revolutions: 3e-6 of |H|
    at 24 steps/rev (1e-5 allowed), converging at fourth order (ratio ~19 for half
    the step; 8 .. 40 accepted)."""
    h = hs.Helicopter(hs.Params.trex(g=0.0), components=VACUUM, engine="off")
    x = h.initial_state(u=2.0, v=-1.0, p=0.4, q=-0.3, r=0.5)
    for k in range(2):
        x[S.BLADE0 + 4 * k:S.BLADE0 + 4 * k + 4] = [0.03 * (k + 1), -0.02, 1.0, -0.5]
    p0, H0, _ = inertial_invariants(h, x)
    err = []
    for spr in (24, 48):
        dt = 2 * math.pi / (spr * h.params.Omega_nom)
        x1 = h.step(x, np.zeros(4), dt, 10 * spr)
        p1, H1, _ = inertial_invariants(h, x1)
        err.append((np.linalg.norm(H1 - H0) / np.linalg.norm(H0), np.linalg.norm(p1 - p0) / np.linalg.norm(p0)))
    assert err[0][0] < 1e-5 and err[0][1] < 1e-5
    assert 8.0 < err[0][0] / err[1][0] < 40.0


# ----------------------------------------------------- free vehicle in vacuum
def vacuum_params(n_b):
    """Table 1 with n_b blades: the body inertia (without blades) kept, the blades'
    share added for the extra blades, so that the body is the same for every count."""
    base = hs.Params.trex()
    h2 = hs.Helicopter(base)
    share = h2.derived["inertia"] - h2.derived["inertia_body"]   # 2 blades
    extra = share * (n_b - 2) / 2
    return hs.Params.trex(g=0.0, K_D_zeta=0.0, K_D_beta=0.0, N_b=n_b,
                          I_xx=base.I_xx + extra[0, 0], I_yy=base.I_yy + extra[1, 1],
                          I_zz=base.I_zz + extra[2, 2], I_xz=base.I_xz - extra[0, 2],
                          mass=base.mass + (n_b - 2) * base.M_bl)


def vacuum_errors(n_b, steps_per_rev, revs=100):
    h = hs.Helicopter(vacuum_params(n_b), components=VACUUM, engine="off")
    x = h.initial_state(u=1.0, p=0.5, q=-0.3, r=0.4)
    for k in range(n_b):
        x[S.BLADE0 + 4 * k:S.BLADE0 + 4 * k + 4] = [0.02 * math.cos(k), 0.01 * math.sin(k), 0.5, -0.3]
    _, H0, E0 = inertial_invariants(h, x)
    dt = 2 * math.pi / (steps_per_rev * h.params.Omega_nom)
    x1 = h.step(x, np.zeros(4), dt, steps_per_rev * revs)
    _, H1, E1 = inertial_invariants(h, x1)
    return abs(E1 - E0) / E0, np.linalg.norm(H1 - H0) / np.linalg.norm(H0), x1


@pytest.mark.parametrize("n_b", [2, 3, 4])
def test_free_vehicle_in_vacuum_conserves_energy_and_angular_momentum(n_b):
    """No gravity, aerodynamics, dampers or engine: the vehicle is a conservative
    mechanical system with no external load.  Over 100 revolutions at 48 steps/rev
    the energy drifts by less than 5e-5 and the angular momentum by less than 1e-3
    relative (measured: 2e-8 / 3e-7 with two blades, 1e-5 / 4e-4 with three and four),
    and the drift converges at RK4's fourth order: halving the step divides it by
    16, 8 .. 40 accepted (measured 16 .. 33: with three and four blades the motion is
    chaotic, see below, so the error is not yet in its asymptotic range).
    With the dampers off the three- and four-bladed rotors on the free body are
    mechanically unstable: an independent Floquet analysis gives +7.7 and +8.6 1/s
    at about 1.46/rev, dominated by the flap rates (with the default lag damper the
    three-bladed one keeps +1.5 1/s).  Energy flows from the rotor's spin into body
    motion while the invariants hold, so the integration is right; whether this is
    the physical coupled rotor-body instability of a free, undamped vehicle (an
    air-resonance-like mechanism) has not been checked against an analytic
    Coleman-type model, which is why only the invariants are asserted here.  The two-bladed vehicle keeps its body rate (0.6
    rad/s after 100 revolutions from 0.7); before issue 9 (constant vehicle inertia)
    it grew from 0.7 to 10.5 rad/s over 60 revolutions, and four blades diverged."""
    eE1, eH1, x1 = vacuum_errors(n_b, 48)
    eE2, eH2, _ = vacuum_errors(n_b, 96)
    assert eE1 < 5e-5 and eH1 < 1e-3
    assert 8.0 < eE1 / eE2 < 40.0
    assert 8.0 < eH1 / eH2 < 40.0
    if n_b == 2:
        assert np.linalg.norm(x1[S.p:S.r + 1]) < 1.0   # no spurious growth of the body rate


# --------------------------------------------------------------- inertia split
def blade_share_from_kinematics(h):
    """The blades' first moment and inertia about O at zero flap, lag and pitch,
    averaged over the rotor azimuth, from the model's own blade positions (a
    uniform blade: int dm, r dm, r^2 dm = M_bl, C0, I_beta along P = P0 + r P1)."""
    p, d = h.params, h.derived
    rH = np.array([p.x_H, p.y_H, p.z_H])
    J = np.zeros((3, 3))
    S1 = np.zeros(3)
    n_az = 8
    for j in range(n_az):
        x = h.initial_state()
        x[S.psi_rotor] = 2 * math.pi * j / n_az
        for k in range(p.N_b):
            kin = h._model.blade_kinematics(x, np.zeros(4), k)
            r0, r1 = rH + kin["P0"], np.asarray(kin["P1"])
            rr = (p.M_bl * np.outer(r0, r0) + d["C0"] * (np.outer(r0, r1) + np.outer(r1, r0))
                  + d["I_beta"] * np.outer(r1, r1))
            J += (np.trace(rr) * np.eye(3) - rr) / n_az
            S1 += (p.M_bl * r0 + d["C0"] * r1) / n_az
    return S1, J


@pytest.mark.parametrize("n_b,beta_P", [(2, 0.0), (3, 0.0), (2, 3 * DEG)])
def test_inertia_split(n_b, beta_P):
    """Table 1 gives the whole vehicle; the body without blades is what remains after
    the blades' share at zero flap and lag: body + blades = vehicle (inertia about O,
    mass, first moment zero about O), the share computed here from the blade
    positions.  Exact arithmetic on both sides: 1e-12."""
    kw = dict(N_b=n_b, beta_P=beta_P)
    if n_b == 3:
        kw.update(I_xx=0.30, I_yy=0.60, I_zz=0.45)
    h = hs.Helicopter(hs.Params.trex(**kw))
    p, d = h.params, h.derived
    S1, J = blade_share_from_kinematics(h)
    np.testing.assert_allclose(d["inertia_body"] + J, d["inertia"], rtol=0, atol=1e-12)
    assert d["mass_body"] == pytest.approx(p.mass - n_b * p.M_bl, rel=1e-14)
    np.testing.assert_allclose(d["mass_body"] * np.asarray(d["c_body"]) + S1, 0.0, atol=1e-12)
    # the blades' polar share is the rotor's inertia N_b I_b (plus N_b M_bl x_H^2)
    if beta_P == 0.0:
        assert J[2, 2] == pytest.approx(n_b * (d["I_b"] + p.M_bl * p.x_H**2), rel=1e-12)


def test_four_blades_table1_inertia_rejected():
    """N_b = 4 with the Table 1 inertia: the four blades alone (N_b I_b = 0.348 kg m^2)
    exceed I_zz = 0.3141: the body would have a negative inertia.  Before issue 9 this
    ran and diverged within the first revolution (+795 1/s)."""
    with pytest.raises(hs.ParameterError, match=r"'I_zz'.*positive definite"):
        hs.Params.trex(N_b=4)
    with pytest.raises(hs.ParameterError, match="'mass'"):
        hs.Params.trex(mass=0.5)


def test_four_blades_consistent_inertia_runs_and_trims():
    """N_b = 4 with the body of the two-bladed T-REX and two more blades: it hovers
    in trim (thrust = weight, as for two blades) and flies 2 s from the trim without
    diverging (the attitude drifts at most as the unstable hover modes allow)."""
    p4 = vacuum_params(4)
    p4 = hs.Params.trex(**{**p4.to_dict(), "g": 9.812, "K_D_zeta": 5.0})
    h = hs.Helicopter(p4)
    t = h.trim()
    assert t.converged
    W = p4.mass * p4.g
    L = h.loads(t.state, t.controls)
    assert L["thrust"] == pytest.approx(W, rel=0.03)
    x = h.step(t.state, t.controls, n=24 * 45)
    assert np.all(np.isfinite(x))
    assert np.linalg.norm(x[S.p:S.r + 1]) < 1.0


# ----------------------------------------------------------------- power loss
def test_power_loss_releases_the_body_torque():
    """Hover trim, then an instant power loss (P_shaft = 0): the shaft no longer
    carries the rotor torque, so the body yaws under the external yaw moments alone
    (tail rotor, fuselage, the moment of the rotor's aerodynamic force about the CG)
    with the rotor's polar inertia (N_b I_b + I_hub) taken out; only the tail rotor's
    drive torque (P_TR / Omega ~ 0.05 N m, 1 % of the hover torque) still passes
    through the gearbox.  Measured 35.3 rad/s^2 against 33.6 from the formula: 8 %
    allowed for the drive torque (1 %), the roll-yaw coupling through I_xz and the
    blades' in-plane loads at the hub offset.  Before issue 9 the rotor acceleration
    was fed to the blades instead of solved with them, and the body kept the full
    hover torque through the lag hinges: r_dot = 0.25 rad/s^2 at the instant, the
    torque fading over ~0.01-0.05 s."""
    h = hs.Helicopter()
    t = h.trim()
    x = t.state.copy()
    x[S.P_shaft] = 0.0
    L = h.loads(x, t.controls, engine_failed=True)
    xd = h.derivative(x, t.controls, engine_failed=True)
    p = h.params
    rH = np.array([p.x_H, p.y_H, p.z_H])
    M_ext = L["M_TR"][2] + L["M_fus"][2] + np.cross(rH, L["F_MR_aero"])[2]
    J = p.N_b * h.derived["I_b"] + p.I_hub
    assert abs(M_ext) > 3.0
    assert xd[S.r] == pytest.approx(M_ext / (p.I_zz - J), rel=8e-2)


# ---------------------------------------------------------- tail-rotor drive
def test_autorotation_drives_the_tail_rotor():
    """Steady autorotation at (6, -6) m/s: with tail_rotor_drive (the default) the
    main rotor extracts from the air the power the tail rotor absorbs (steady rotor
    speed: P_MR + P_TR = 0 within the trim residual), and turns slower than with the
    paper's choice (tail_rotor_drive = 0, P_MR = 0)."""
    h1 = hs.Helicopter()
    h0 = hs.Helicopter(hs.Params.trex(tail_rotor_drive=0))
    a1 = h1.trim(V_N=6.0, V_Z=-6.0, engine="off")
    a0 = h0.trim(V_N=6.0, V_Z=-6.0, engine="off")
    # revolution averages (the trim's); the residual tolerance leaves < 0.01 W
    assert a1.power_TR > 2.0
    assert a1.power + a1.power_TR == pytest.approx(0.0, abs=0.05)
    assert abs(a0.power) < 0.05
    assert a1.Omega < a0.Omega
    with pytest.raises(hs.ParameterError, match="'tail_rotor_drive'.*0 or 1"):
        hs.Params.trex(tail_rotor_drive=2)


# -------------------------------------------------------------------- precone
def static_coning(p, Omega):
    """Geometric flap angle of a spring-restrained blade in vacuum: the hinge spring
    on the deflection from the precone balances the centrifugal moment about the flap
    hinge, K (b - beta_P) + Omega^2 sin b (Delta_e C0 + I_beta cos b) = 0 (uniform
    blade, zero lag and pitch), solved by bisection."""
    De = p.e_P + p.e_L + p.e_F
    Rb = p.R_rot - De
    C0, Ib = p.M_bl * p.y_G_bl, p.M_bl * Rb**2 / 3

    def f(b):
        return p.K_S_beta * (b - p.beta_P) + Omega**2 * math.sin(b) * (De * C0 + Ib * math.cos(b))

    lo, hi = -0.5, 0.5
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("beta_P", [0.0, 2 * DEG, 5 * DEG])
def test_precone_static_coning(beta_P):
    """Body held, no gravity or aerodynamics, governed rotor: a blade at the predicted
    static coning stays there (flap acceleration zero to rounding, ~1e-10 of the
    spring's acceleration K beta_P / I_beta), and the coning is the precone reduced by
    the centrifugal stiffening, beta_P K / (K + Omega^2 (Delta_e C0 + I_beta)) to
    small-angle accuracy (~beta^2: 2e-3 allowed)."""
    p = hs.Params.trex(g=0.0, beta_P=beta_P, K_S_beta=2000.0)
    h = hs.Helicopter(p, components={**VACUUM, "rigid_body": False})
    b = static_coning(p, p.Omega_nom)
    x = h.initial_state()
    for k in range(p.N_b):
        x[S.BLADE0 + 4 * k] = b - beta_P          # the state is the deflection
    xd = h.derivative(x, np.zeros(4))
    scale = p.K_S_beta * max(beta_P, DEG) / h.derived["I_beta"]
    for k in range(p.N_b):
        assert abs(xd[S.BLADE0 + 4 * k + 2]) < 1e-9 * scale
        assert abs(xd[S.BLADE0 + 4 * k + 3]) < 1e-9 * scale
    if beta_P > 0:
        De = p.e_P + p.e_L + p.e_F
        Kc = p.Omega_nom**2 * (De * p.M_bl * p.y_G_bl + h.derived["I_beta"])
        assert b == pytest.approx(beta_P * p.K_S_beta / (p.K_S_beta + Kc), rel=2e-3)
        L = h.loads(x, np.zeros(4))
        assert L["beta_0"] == pytest.approx(b, rel=1e-9)   # the TPP sees the geometric angle


# ------------------------------------------------- the free rotor's hub-lag mode
def _four_blade_heli(**kw):
    p4 = vacuum_params(4)
    return hs.Helicopter(hs.Params.trex(**{**p4.to_dict(), "g": 9.812, "K_D_zeta": 5.0}), **kw)


def test_hub_lag_mode_estimate_matches_the_jacobian_and_sets_the_step():
    """With the rotor free, the lag dampers couple the blades' collective lag to
    the hub in a fast, heavily damped mode.  The closed-form estimate
    (``derived['lambda_hub_lag']``, params.c: damping over the Schur complement
    of the hub/collective-lag mass matrix) must match the most negative real
    eigenvalue of the numerical Jacobian of the full derivative at hover with
    the engine failed, within 25 % (the estimate ignores the lag spring, the
    centrifugal stiffness and the aerodynamic lag damping).  The default step
    keeps RK4 stable on it (|lambda| dt <= 2 < 2.78): 1/24 rev for the two-bladed
    T-REX (|lambda| dt = 1.93), 1/48 rev for four blades."""
    for h, k in ((hs.Helicopter(), 24), (_four_blade_heli(), 48)):
        d = h.derived
        lam = d["lambda_hub_lag"]
        assert d["dt_default"] == pytest.approx(2 * math.pi / (k * h.params.Omega_nom), rel=1e-12)
        assert abs(lam) * d["dt_default"] <= 2.0
        tr = h.trim()
        x0, u = tr.state, tr.controls
        n = h.nx
        J = np.zeros((n, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = 1e-6 * max(1.0, abs(x0[j]))
            J[:, j] = (h.derivative(x0 + e, u, engine_failed=True)
                       - h.derivative(x0 - e, u, engine_failed=True)) / (2 * e[j])
        ev = np.linalg.eigvals(J)
        fast = ev[np.abs(ev.imag) < 1e-6 * np.abs(ev.real) + 1e-9].real.min()
        assert fast == pytest.approx(lam, rel=0.25), (fast, lam)


def test_four_blades_free_rotor_flies_at_the_default_step():
    """Engine failure from hover with four blades: at 1/24 rev the hub-lag mode
    (|lambda| dt = 3.45 > 2.78) made RK4 diverge within half a revolution; at the
    model's default step (1/48 rev) it flies 20 revolutions and the rotor slows
    down (no power, the collective held)."""
    h = _four_blade_heli()
    tr = h.trim()
    x = h.step(tr.state, tr.controls, n=48 * 20, engine_failed=True)
    assert np.all(np.isfinite(x))
    assert 0.5 * tr.Omega < x[S.Omega] < tr.Omega
    lim = _four_blade_heli(engine="limited")
    x = lim.step(tr.state, tr.controls, n=48 * 5)
    assert np.all(np.isfinite(x))


# ------------------------------------------------------ engine power and the trim
def test_governed_engine_delivers_the_tail_rotor_power_too():
    """The governed engine drives both rotors (the tail rotor is geared to the
    main rotor): at the hover trim the shaft-power state equals main- plus
    tail-rotor power and is in equilibrium, for the governed engine and for the
    power-limited governor (at Omega_nom it commands exactly the load).
    Tolerance: the trim's revolution average against one instant (2/rev ripple
    of the two-bladed rotor's power, ~1 %)."""
    h = hs.Helicopter()
    tr = h.trim()
    P_eng = tr.power + tr.power_TR
    assert tr.state[S.P_shaft] == pytest.approx(P_eng, rel=1e-12)
    assert tr.power_TR > 0.03 * tr.power        # ~29 W: not negligible
    for engine in ("governed", "limited"):
        he = hs.Helicopter(engine=engine)
        rates = []
        x = tr.state.copy()
        for _ in range(24):                      # average over one revolution
            rates.append(he.derivative(x, tr.controls)[S.P_shaft])
            x = he.step(x, tr.controls)
        tau = h.params.tau_engine
        assert abs(np.mean(rates)) * tau < 0.02 * P_eng, (engine, np.mean(rates))


def test_trim_engine_follows_the_model():
    """A model built with engine="off" trims in autorotation by default (before,
    it trimmed with the rotor speed held, a non-equilibrium of that model)."""
    h = hs.Helicopter(engine="off")
    tr = h.trim(V_N=6.0, V_Z=-6.0)
    assert tr.engine == "off" and tr.Omega != h.params.Omega_nom
    assert hs.Helicopter().trim().engine == "on"
