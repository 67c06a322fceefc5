"""The complete vehicle (paper Sections 3.7, 4, 5, 6; Table 1): rotor speed and engine,
actuators, tail rotor, fuselage, tails, wind, turbulence, ground contact, summed (Eq. 6).

The components are tested alone in their own files (test_tail_rotor, test_fuselage,
test_empennage, test_turbulence, test_ground); here they act inside the model.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import helisim as hs
from helisim import StateIndex as S

DEG = math.pi / 180
STAND = {"rigid_body": False}


def hover_state(h, **kw):
    x = h.initial_state(altitude=50.0, **kw)
    return h.step(x, [4.5 * DEG, 0, 0, 0], n=24 * 20)   # blades and inflow settled


# ------------------------------------------------------------ rotor speed, engine
def test_governed_engine_holds_rotor_speed_exactly():
    h = hs.Helicopter(components=STAND)
    x = hover_state(h)
    x1 = h.step(x, [6 * DEG, 0, 0, 0], n=240)
    assert x1[S.Omega] == h.params.Omega_nom
    L = h.loads(x1, [6 * DEG, 0, 0, 0])
    # the engine drives the main rotor and the geared tail rotor (tail_rotor_drive)
    P_eng = L["power"] + L["power_TR"]
    assert L["Omega_dot"] == 0.0 and L["P_shaft"] == pytest.approx(P_eng, rel=1e-12)
    # the shaft-power state tracks the requirement with tau_engine (0.05 s): after
    # 240 steps (0.44 s, ~9 time constants) within 1e-3 of the 2/rev-rippling power
    assert x1[S.P_shaft] == pytest.approx(P_eng, rel=2e-2)


def test_engine_off_initial_deceleration():
    """Engine off, P_shaft = 0: the rotor's angular momentum about the shaft changes at
    the aerodynamic torque plus the tail rotor's load (Eq. 73 written for the angular
    momentum; the paper's form J Omega_dot = -P_req / Omega applies to the rotor as a
    whole).  Changed with issue 9: Omega is now the speed of the hub, and on a
    lag-hinged rotor the hub alone (I_hub) takes the step in torque at the instant of
    the loss, so Omega_dot is first far faster than -P_req / (J Omega) (the blades
    follow through the lag hinges within a few ms).  dH/dt is the directional
    derivative of the loads' angular momentum along the derivative, by central
    differences (truncation ~eps^2, rounding ~1e-16 H / eps ~ 1e-8 N m)."""
    gov = hs.Helicopter(components=STAND)
    x = hover_state(gov)
    x[S.P_shaft] = 0.0   # instantaneous power loss
    off = hs.Helicopter(components=STAND, engine="off")
    u = [4.5 * DEG, 0, 0, 0]
    L = off.loads(x, u)
    xd = off.derivative(x, u)
    eps = 1e-7
    dH = (off.loads(x + eps * xd, u)["angmom_b"] - off.loads(x - eps * xd, u)["angmom_b"]) / (2 * eps)
    G = off.params.Gamma
    # rotation vector of the rotor -Gamma Omega z: -Gamma H_z is the spin momentum
    expected = -L["torque"] - L["power_TR"] / x[S.Omega]
    assert L["power"] > 300.0 and L["power_TR"] > 3.0
    assert -G * dH[2] == pytest.approx(expected, rel=1e-6)
    assert L["torque_shaft"] == pytest.approx(-L["power_TR"] / x[S.Omega], rel=1e-12)
    # the hub takes the torque step: far beyond the whole rotor's -P / (J Omega)
    J = off.params.N_b * off.derived["I_b"] + off.params.I_hub
    assert xd[S.Omega] < 5 * (-L["power"] / (J * x[S.Omega]))


def test_engine_failure_energy_balance():
    """After a failure the rotor's kinetic energy changes by the work of the shaft
    power minus the aerodynamic powers of the main and (driven) tail rotors (Eq. 70
    integrated).  Changed with issue 9: the kinetic energy is the loads' (blades at
    their actual motion plus the hub), and the tail rotor's power is drawn from the
    main rotor (tail_rotor_drive).  Trapezoidal integration of the recorded powers
    over 0.5 s at 24 steps/rev and the lag damper's dissipation (the lag rates stay
    ~1e-2 rad/s: K_D zeta_dot^2 ~ 1e-3 W) leave ~2e-4 relative; 2e-3 allowed."""
    h = hs.Helicopter(components=STAND)
    x = hover_state(h)
    x[S.P_shaft] = h.loads(x, [4.5 * DEG, 0, 0, 0])["power"]
    hist = hs.simulate(h, x, 0.5, u=[4.5 * DEG, 0, 0, 0], engine_failure_time=0.0, record_loads=True)
    KE = hist.loads["kinetic_energy"]
    P_shaft = hist["P_shaft"]
    # exponential decay with tau_p (Eq. 71)
    assert P_shaft[-1] == pytest.approx(P_shaft[0] * math.exp(-hist.t[-1] / h.params.tau_p), rel=1e-6)
    P_net = P_shaft - hist.loads["power"] - hist.loads["power_TR"]
    work = np.trapezoid(P_net, hist.t)
    assert KE[-1] - KE[0] == pytest.approx(work, rel=2e-3)
    # the rotor slows: ~180 J of its ~1900 J within 0.5 s -> about 5 % of the speed
    assert hist["Omega"][-1] < 0.97 * hist["Omega"][0]


def test_power_limited_governor_droops():
    """Demand above P_max: the rotor speed droops; below it, the governor holds it."""
    p = hs.Params.trex(P_max=400.0)
    h = hs.Helicopter(p, components=STAND, engine="limited")
    x = hover_state(hs.Helicopter(components=STAND))
    x[S.P_shaft] = 400.0
    hist = hs.simulate(h, x, 1.0, u=[4.5 * DEG, 0, 0, 0], record_loads=True)
    assert np.all(hist["P_shaft"] <= 400.0 + 1e-9)
    assert hist["Omega"][-1] < 0.95 * p.Omega_nom
    roomy = hs.Helicopter(components=STAND, engine="limited")
    x[S.P_shaft] = 650.0
    hist = hs.simulate(roomy, x, 1.0, u=[4.5 * DEG, 0, 0, 0])
    # proportional governor, gain 5/s, engine lag 0.05 s: the speed settles within 1 %
    assert abs(hist["Omega"][-1] / p.Omega_nom - 1) < 1e-2


def test_tail_rotor_slows_with_the_main_rotor():
    h = hs.Helicopter(components=STAND)
    x = hover_state(h)
    u = [4.5 * DEG, 0, 0, 8 * DEG]
    T1 = h.loads(x, u)["thrust_TR"]
    x2 = x.copy()
    x2[S.Omega] *= 0.5
    T2 = h.loads(x2, u)["thrust_TR"]
    # geared tail rotor in hover: T ~ Omega^2 at fixed pitch (momentum theory, Eq. 79)
    assert T2 == pytest.approx(T1 / 4, rel=0.02)


# ------------------------------------------------------------------- actuators
def test_actuator_step_is_a_ramp_at_the_rate_limit():
    h = hs.Helicopter(components={**STAND, "actuators": True})
    x = hover_state(hs.Helicopter(components=STAND), controls=[4.5 * DEG, 0, 0, 0])
    x[S.act_theta_0] = 0.0
    cmd = [10 * DEG, 0, 0, 0]
    hist = hs.simulate(h, x, 0.1, u=cmd)
    pos = hist["act_theta_0"]
    rate = h.params.theta_0_rate_max
    # rate-limited while the servo error exceeds rate / bandwidth (0.9 deg/60*...)
    ramp = hist.t < (10 * DEG - rate / h.params.actuator_bandwidth) / rate
    np.testing.assert_allclose(pos[ramp], rate * hist.t[ramp], rtol=1e-9, atol=1e-12)
    assert h.loads(hist.x[1], cmd)["saturated"][0] == 2
    # a command beyond the position limit is clipped, and the clipping is reported
    L = h.loads(x, [20 * DEG, 0, 0, 0])
    assert L["saturated"][0] == 2
    ideal = hs.Helicopter(components=STAND)
    L = ideal.loads(x, [20 * DEG, 0, 0, 0])
    assert L["controls"][0] == pytest.approx(13 * DEG) and L["saturated"][0] == 1


# ------------------------------------------------------------------ the sum (Eq. 6)
def test_loads_sum_to_the_total_and_components_switch_off():
    h = hs.Helicopter(hs.Params.trex(S_HT=0.01, S_VT=0.012))
    x = h.initial_state(altitude=50.0, u=12.0, v=-2.0, w=1.0, p=0.1, q=-0.2, r=0.3)
    u = [5 * DEG, 1 * DEG, -1 * DEG, 6 * DEG]
    L = h.loads(x, u, force=[1.0, 2.0, 3.0], moment=[0.1, 0.2, 0.3])
    parts = ["MR", "TR", "fus", "HT", "VT", "ground"]
    F = sum(L[f"F_{k}"] for k in parts) + [1.0, 2.0, 3.0]
    M = sum(L[f"M_{k}"] for k in parts) + [0.1, 0.2, 0.3]
    np.testing.assert_allclose(L["F_total"], F, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(L["M_total"], M, rtol=1e-12, atol=1e-12)
    for k in ("F_TR", "F_fus", "F_HT", "F_VT"):
        assert np.linalg.norm(L[k]) > 0.01, k
    off = hs.Helicopter(hs.Params.trex(S_HT=0.01, S_VT=0.012),
                        components={"tail_rotor": False, "fuselage": False, "empennage": False})
    Lo = off.loads(x, u)
    for k in ("F_TR", "F_fus", "F_HT", "F_VT", "M_TR", "M_fus"):
        assert np.all(Lo[k] == 0.0), k


def test_tail_rotor_balances_the_main_rotor_torque():
    """CW main rotor (Gamma = -1): its torque yaws the body one way, positive tail-rotor
    pitch thrusts to port (Eq. 78) and yaws it the other way."""
    h = hs.Helicopter()
    x = hover_state(hs.Helicopter(components=STAND))
    L = h.loads(x, [4.5 * DEG, 0, 0, 8 * DEG])
    assert L["F_TR"][1] < 0                       # to port
    assert L["M_TR"][2] * L["M_MR"][2] < 0        # opposing yaw moments
    # there is a pitch that balances it: the yaw moments cancel near 10-15 deg
    def yaw(th):
        Lt = h.loads(x, [4.5 * DEG, 0, 0, th * DEG])
        return Lt["M_TR"][2] + Lt["M_MR"][2]
    assert yaw(0.0) * yaw(20.0) < 0


def test_fuselage_drag_in_the_model():
    """Fuselage at zero incidence: F_x = q S_ref Cx(0, 0), Cx(0, 0) = -0.136 (Padfield's
    X_f(0) = -580.6 N at 30.48 m/s with the HEROES normalisation; test_fuselage.py)."""
    h = hs.Helicopter(components={**STAND, "rotor_loads": False, "tail_rotor": False})
    V = 10.0
    L = h.loads(h.initial_state(altitude=50.0, u=V), [0, 0, 0, 0])
    p = h.params
    q = 0.5 * p.rho * V**2 * p.S_ref_fus
    from helisim.fuselage import FuselageTable
    cx0 = FuselageTable.bo105().evaluate(0.0, 0.0)[0]
    assert cx0 == pytest.approx(-0.136, abs=1e-3)
    # the aerodynamic centre is z_fus = 0.017 m below the CG: no rates, no extra velocity
    assert L["F_fus"][0] == pytest.approx(q * cx0, rel=1e-9)


def test_constant_wind_is_relative_motion():
    """A vehicle at rest in a wind W sees the same loads as one moving at -W in still air
    (Eqs. 51, 81): every derivative but the position rates agrees."""
    h = hs.Helicopter(hs.Params.trex(S_HT=0.01, S_VT=0.012))
    W = np.array([6.0, -3.0, 1.0])
    u = [5 * DEG, 0.5 * DEG, -0.5 * DEG, 7 * DEG]
    x_wind = h.initial_state(altitude=50.0, psi=0.0)
    x_move = h.initial_state(altitude=50.0, u=-W[0], v=-W[1], w=-W[2], psi=0.0)
    d1 = h.derivative(x_wind, u, wind=W)
    d2 = h.derivative(x_move, u)
    keep = np.ones(h.nx, bool)
    keep[[S.x_N, S.x_E, S.x_Z]] = False
    np.testing.assert_allclose(d1[keep], d2[keep], rtol=1e-10, atol=1e-10)


# ---------------------------------------------------------------- turbulence
def test_dryden_through_python_is_seeded_and_has_the_intensity():
    a = hs.Dryden(11, altitude=10.0, W20=7.7)
    b = hs.Dryden(11, altitude=10.0, W20=7.7)
    c = hs.Dryden(12, altitude=10.0, W20=7.7)
    ga = np.array([a.step(20.0, 0.05) for _ in range(20000)])
    gb = np.array([b.step(20.0, 0.05) for _ in range(20000)])
    gc = np.array([c.step(20.0, 0.05) for _ in range(20000)])
    np.testing.assert_array_equal(ga, gb)
    assert abs(np.corrcoef(ga[:, 2], gc[:, 2])[0, 1]) < 0.1
    # w: sigma_w = 0.1 W20 = 0.77 m/s, L_w = h = 10 m; 20000 steps of 1 m cover ~2000
    # correlation lengths: standard error of the variance ~ sqrt(2/1000) ~ 4.5 %; 15 %
    assert np.std(ga[:, 2]) == pytest.approx(0.77, rel=0.15)
    with pytest.raises(ValueError, match="seed"):
        hs.Dryden(-1)


def test_simulate_with_turbulence_is_reproducible():
    h = hs.Helicopter(components=STAND)
    x = hover_state(h)
    runs = [hs.simulate(h, x, 0.1, u=[4.5 * DEG, 0, 0, 0], turbulence=hs.Dryden(5), record_loads=True)
            for _ in range(2)]
    np.testing.assert_array_equal(runs[0].loads["thrust"], runs[1].loads["thrust"])
    calm = hs.simulate(h, x, 0.1, u=[4.5 * DEG, 0, 0, 0], record_loads=True)
    assert np.max(np.abs(runs[0].loads["thrust"] - calm.loads["thrust"])) > 0.1


# -------------------------------------------------------------- ground contact
def test_dropped_vehicle_settles_on_its_skids_without_energy_gain():
    """Rigid vehicle with skids dropped from 0.3 m: comes to rest on the skids at the
    static deflection m g / (4 k); its mechanical energy never rises."""
    comps = {**hs.Helicopter.RIGID_BODY_ONLY, "ground_contact": True}
    h = hs.Helicopter(components=comps)
    p = h.params
    alt0 = p.skid_z + 0.3
    x = h.initial_state(altitude=alt0)
    hist = hs.simulate(h, x, 3.0, record_every=5)
    I = h.derived["inertia"]
    w = hist.x[:, [S.p, S.q, S.r]]
    V = hist.x[:, [S.u, S.v, S.w]]
    # skid springs: 1/2 k d^2 per penetrating skid end (ground plane z = 0, down positive)
    ends = np.array([[xs, ys, p.skid_z] for xs in (p.skid_x_front, p.skid_x_rear)
                     for ys in (p.skid_y, -p.skid_y)])
    E_spring = np.zeros(len(hist.t))
    for n, xn in enumerate(hist.x):
        z = xn[S.x_Z] + (hs._core.T_ob(xn[S.phi], xn[S.theta], xn[S.psi]) @ ends.T)[2]
        E_spring[n] = 0.5 * p.k_skid * np.sum(np.maximum(z, 0.0) ** 2)
    E = (0.5 * p.mass * np.sum(V**2, axis=1) + 0.5 * np.einsum("ni,ij,nj->n", w, I, w)
         + p.mass * p.g * hist.altitude + E_spring)
    # dampers and the unilateral clamp only remove energy; RK4's error on the
    # ~20 ms contact oscillation at dt = 1.85 ms is below 1e-5 of the energy
    assert np.all(np.diff(E) < 1e-5 * E[0])
    assert E[-1] < 0.5 * E[0]
    assert np.all(np.abs(hist.x[-1, [S.u, S.v, S.w, S.p, S.q, S.r]]) < 1e-3)
    defl = p.mass * p.g / (4 * p.k_skid)
    assert hist.altitude[-1] == pytest.approx(p.skid_z - defl, abs=1e-4)
    L = h.loads(hist.x[-1], [0, 0, 0, 0])
    assert L["ground_contacts"] == 4 and not L["crash"]


def test_hard_landing_is_a_crash():
    comps = {**hs.Helicopter.RIGID_BODY_ONLY, "ground_contact": True}
    h = hs.Helicopter(components=comps)
    x = h.initial_state(altitude=h.params.skid_z - 0.001, w=3.0)
    assert h.loads(x, [0, 0, 0, 0])["crash"]
    x = h.initial_state(altitude=h.params.skid_z - 0.001, w=0.3)
    assert not h.loads(x, [0, 0, 0, 0])["crash"]


def test_user_tables_replace_the_built_in_ones():
    """A user fuselage table (here the built-in one with doubled coefficients) and a
    user airfoil table (the NACA 0015 with doubled drag) act in the model."""
    from helisim.airfoil import AirfoilTable
    from helisim.fuselage import FuselageTable

    fus = FuselageTable.bo105()
    double = FuselageTable("double", fus.alpha_deg, fus.beta_deg, 2.0 * fus.coeffs)
    x = hs.Helicopter().initial_state(altitude=50.0, u=12.0, v=3.0, w=1.0)
    u = [5 * DEG, 0, 0, 6 * DEG]
    F1 = hs.Helicopter().loads(x, u)["F_fus"]
    F2 = hs.Helicopter(fuselage=double).loads(x, u)["F_fus"]
    np.testing.assert_allclose(F2, 2.0 * F1, rtol=1e-12)
    af = AirfoilTable.naca0015()
    draggy = AirfoilTable("draggy", af.re, af.alpha * 180 / math.pi, af.cl, 2.0 * af.cd, af.cm)
    stand = dict(components=STAND)
    P1 = hs.Helicopter(**stand).loads(x, u)["power"]
    P2 = hs.Helicopter(airfoil=draggy, **stand).loads(x, u)["power"]
    assert P2 > P1 * 1.2   # profile power is about half the total at this point
    with pytest.raises(TypeError, match="FuselageTable"):
        hs.Helicopter(fuselage="bo105")
