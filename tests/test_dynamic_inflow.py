"""Dynamic inflow of the main rotor in the full model (paper Section 3.5, Eqs. 62-65).

The inflow sub-model functions are tested on their own in test_inflow.py; here
the rotor drives them: blades flapping and lagging on a test stand (body held,
components={"rigid_body": False}), the Pitt-Peters states integrated with the
rest of the state and forced by the instantaneous blade loads.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import helisim as hs
from helisim import StateIndex as S

DEG = math.pi / 180
M11 = 8 / (3 * math.pi)   # Pitt-Peters apparent mass, uniform mode (Eq. 63)


@pytest.fixture(scope="module")
def stand():
    return hs.Helicopter(components={"rigid_body": False})


def settle(h, x, u, revs=30):
    """Time-march the rotor and inflow states (body held) and return the state."""
    return h.step(x, u, n=24 * revs)


def rev_mean(h, x, u, key):
    """Mean of a load over one revolution from x."""
    vals = []
    for _ in range(24):
        vals.append(h.loads(x, u)[key])
        x = h.step(x, u)
    return np.mean(vals, axis=0)


def test_hover_inflow_is_momentum_theory(stand):
    """Steady hover: lambda_0 = sqrt(C_T / 2) for the rotor's own C_T (out of ground effect)."""
    u = np.array([4.5 * DEG, 0, 0, 0])
    x = settle(stand, stand.initial_state(altitude=200.0), u)
    C_T = rev_mean(stand, x, u, "C_T")
    lam = rev_mean(stand, x, u, "lambda")
    # the 2/rev ripple of the 2-bladed rotor's thrust drives a small ripple of
    # lambda_0; averaged over a revolution both are steady to ~1e-4 relative.
    # 200 m: ground effect factor 1 - (R/4z)^2 = 1 - 1.3e-6.
    assert lam[0] == pytest.approx(math.sqrt(C_T / 2), rel=2e-3)
    assert abs(lam[1]) < 1e-6 and abs(lam[2]) < 1e-6   # axisymmetric hover


@pytest.mark.parametrize("V_z", [2.0, 5.0, -10.0, -14.0])
def test_axial_flight_outside_vrs_follows_momentum_theory(stand, V_z):
    """Climb (V_z > 0) and fast descent past the windmill-brake boundary: the steady
    induced inflow satisfies momentum theory, lambda_i = C_T / (2 |mu_z + lambda_i|),
    for the rotor's own C_T (Johnson's model equals momentum theory there)."""
    u = np.array([6 * DEG, 0, 0, 0]) if V_z > 0 else np.array([-2 * DEG, 0, 0, 0])
    x0 = stand.initial_state(altitude=200.0, w=-V_z)   # body z is down: climb has w < 0
    x = settle(stand, x0, u, revs=40)
    C_T = rev_mean(stand, x, u, "C_T")
    lam = rev_mean(stand, x, u, "lambda")[0]
    mu_z = rev_mean(stand, x, u, "mu_z")
    assert mu_z == pytest.approx(V_z / (141.37 * 0.9), rel=1e-9)
    lam_h = math.sqrt(abs(C_T) / 2)
    Vz = mu_z / lam_h
    if V_z > 0:
        expected = lam_h * (-Vz / 2 + math.sqrt(Vz**2 / 4 + 1))
    else:
        # windmill brake: the induced flow opposes the descent, v = -Vz/2 - sqrt(Vz^2/4 - 1)
        assert Vz < -2.0
        expected = lam_h * (-Vz / 2 - math.sqrt(Vz**2 / 4 - 1))
    expected *= math.copysign(1.0, C_T)
    # same 2/rev-ripple argument as in hover; the descent cases settle more slowly
    assert lam == pytest.approx(expected, rel=5e-3)


def test_vrs_inflow_follows_johnson(stand):
    """Inside the vortex-ring state momentum theory has no solution; the steady inflow
    follows Johnson's empirical model, whose published anchor (NASA TP-2005-213477, as
    restated in shared/reference/MODEL_NOTES.md) is (V_z + v) / v_h = 1.25 at
    V_z / v_h = -1.5 in axial flow, i.e. v / v_h = 2.75."""
    u = np.array([6.0 * DEG, 0, 0, 0])
    # find the descent rate giving V_z / v_h = -1.5 for this collective by a few
    # fixed-point updates of the descent rate (v_h depends on the thrust)
    Vd = 4.0
    for _ in range(4):
        x = settle(stand, stand.initial_state(altitude=200.0, w=Vd), u, revs=40)
        C_T = rev_mean(stand, x, u, "C_T")
        v_h = math.sqrt(C_T / 2) * 141.37 * 0.9
        Vd = 1.5 * v_h
    x = settle(stand, stand.initial_state(altitude=200.0, w=Vd), u, revs=60)
    C_T = rev_mean(stand, x, u, "C_T")
    lam = rev_mean(stand, x, u, "lambda")[0]
    lam_h = math.sqrt(C_T / 2)
    Vz = -Vd / (141.37 * 0.9) / lam_h
    assert Vz == pytest.approx(-1.5, abs=0.05)
    # Johnson's curve peaks here, so its slope is ~0: the 0.05 miss in Vz costs
    # little; 5 % covers it and the 2/rev ripple
    assert lam / lam_h == pytest.approx(2.75, rel=0.05)


def test_vrs_raises_collective_and_power_needed(stand):
    """At fixed collective, descending into the VRS (V_z/v_h ~ -1.5) costs thrust
    relative to hover, the reason the paper's trim needs more collective and power
    from V_z = -3 to -4 m/s."""
    u = np.array([6.0 * DEG, 0, 0, 0])
    T_hover = rev_mean(stand, settle(stand, stand.initial_state(altitude=200.0), u), u, "thrust")
    T_vrs = rev_mean(stand, settle(stand, stand.initial_state(altitude=200.0, w=4.0), u, revs=60), u,
                     "thrust")
    assert T_vrs < T_hover


def test_forward_flight_longitudinal_inflow(stand):
    """Forward flight: the inflow is larger over the rear of the disk (lambda_c > 0 with
    psi = 0 over the tail), grows with advance ratio at low speed, and lambda_0 falls
    (translational lift: more thrust at fixed collective)."""
    u = np.array([5 * DEG, 0, 0, 0])
    res = []
    for V in (0.0, 4.0, 8.0, 12.0):
        x = settle(stand, stand.initial_state(altitude=200.0, u=V), u)
        lam = rev_mean(stand, x, u, "lambda")
        res.append((V, lam[0], lam[2], rev_mean(stand, x, u, "thrust")))
    V, l0, lc, T = map(np.array, zip(*res))
    assert abs(lc[0]) < 1e-6 and np.all(lc[1:] > 0)
    assert np.all(np.diff(l0) < 0)
    assert np.all(np.diff(T) > 0)
    assert lc[1] / l0[1] < lc[2] / l0[2]   # skew grows with speed


def test_sideward_flight_rotates_the_inflow(stand):
    """Wind from the side: the first-harmonic inflow turns with the wind azimuth.  For
    the CW rotor (Gamma = -1), the blade at psi = 90 deg is on the port side; flying to
    starboard (v > 0) puts the rear of the wake... the downwind side on port: lambda_s > 0
    there (sin psi = 1 at psi = 90 deg) and lambda_c ~ 0 by symmetry up to the
    flap-lag cross coupling."""
    u = np.array([5 * DEG, 0, 0, 0])
    x = settle(stand, stand.initial_state(altitude=200.0, v=8.0), u)
    lam = rev_mean(stand, x, u, "lambda")
    assert lam[1] > 0
    assert abs(lam[2]) < 0.3 * lam[1]


def test_ground_effect_raises_thrust(stand):
    """Hub at 0.6 R above the ground vs out of ground effect: thrust at fixed collective
    rises, and the factor reported is Cheeseman & Bennett's 1 - (R/4z)^2 in hover."""
    p = stand.params
    u = np.array([4.5 * DEG, 0, 0, 0])
    z_hub = 0.6 * p.R_rot
    alt = z_hub + p.z_H   # CG altitude: the hub sits -z_H above the CG
    T_oge = rev_mean(stand, settle(stand, stand.initial_state(altitude=200.0), u), u, "thrust")
    x = settle(stand, stand.initial_state(altitude=alt), u)
    L = stand.loads(x, u)
    assert L["k_ground"] == pytest.approx(1 - (1 / (4 * 0.6)) ** 2, rel=1e-9)
    T_ige = rev_mean(stand, x, u, "thrust")
    assert T_ige > 1.05 * T_oge
    off = hs.Helicopter(components={"rigid_body": False, "ground_effect": False})
    T_off = rev_mean(off, settle(off, off.initial_state(altitude=alt), u), u, "thrust")
    assert T_off == pytest.approx(T_oge, rel=2e-3)


def test_inflow_time_constant_after_collective_step(stand):
    """After a collective step the uniform inflow settles with the apparent-mass time
    constant of the linearised Eq. 62: M11 dlambda/dtau = C_T(lambda) - 2 lambda V_M, so
    tau = M11 / (Omega (4 lambda_0 - dC_T/dlambda_0)) in hover (Peters' V_M in hover is
    2 lambda_0; the blade-element thrust falls as the inflow rises)."""
    u1 = np.array([4.5 * DEG, 0, 0, 0])
    u2 = np.array([6.0 * DEG, 0, 0, 0])
    x = settle(stand, stand.initial_state(altitude=200.0), u2)
    lam_end = rev_mean(stand, x, u2, "lambda")[0]
    # dC_T/dlambda_0 at the new operating point, blades as settled, by central differences
    d = 1e-4
    xp, xm = x.copy(), x.copy()
    xp[S.lambda_0] += d
    xm[S.lambda_0] -= d
    dCT = (rev_mean(stand, xp, u2, "C_T") - rev_mean(stand, xm, u2, "C_T")) / (2 * d)
    Omega = stand.params.Omega_nom
    tau = M11 / (Omega * (4 * lam_end - dCT))
    # simulate the step from the settled 4.5 deg state
    x = settle(stand, stand.initial_state(altitude=200.0), u1)
    lam_start = x[S.lambda_0]
    hist = hs.simulate(stand, x, 6 * tau, u=u2)
    lam = hist["lambda_0"]
    frac = (lam - lam_start) / (lam_end - lam_start)
    t63 = np.interp(1 - math.exp(-1), frac[:np.argmax(frac > 0.9)], hist.t[:np.argmax(frac > 0.9)])
    # the blades take about a tenth of tau to flap to the new collective and the
    # 2/rev ripple blurs the crossing: 25 % on the time constant
    assert t63 == pytest.approx(tau, rel=0.25), (t63, tau)


def test_no_nan_anywhere_on_a_dense_grid():
    """Derivative finite for hover, climb, descent, VRS, windmill brake, reverse flow,
    zero and negative collective, zero rotor speed."""
    h = hs.Helicopter()
    rng = np.random.default_rng(7)
    for Vx in (-20.0, -5.0, 0.0, 0.3, 5.0, 20.0):
        for Vz in (-20.0, -8.0, -4.0, -2.0, 0.0, 2.0, 10.0):
            for th0 in (-13.0, 0.0, 4.0, 13.0):
                for Om in (0.0, 20.0, 141.37):
                    x = h.initial_state(altitude=50.0, u=Vx, w=-Vz, Omega=Om,
                                        lambda_0=float(rng.uniform(-0.1, 0.1)))
                    x[S.lambda_s], x[S.lambda_c] = rng.uniform(-0.05, 0.05, 2)
                    xd = h.derivative(x, [th0 * DEG, 0.02, -0.03, 0.0])
                    assert np.all(np.isfinite(xd)), (Vx, Vz, th0, Om)


def test_uniform_and_dynamic_inflow_agree_in_steady_hover():
    """The quasi-steady option solves the same steady inflow the dynamic model settles to."""
    u = np.array([5 * DEG, 0, 0, 0])
    res = {}
    for inflow in ("dynamic", "uniform"):
        h = hs.Helicopter(components={"rigid_body": False, "ground_effect": False}, inflow=inflow)
        x = settle(h, h.initial_state(altitude=30.0), u)
        res[inflow] = rev_mean(h, x, u, "thrust")
    # both equal Johnson's hover value; the dynamic states carry a 2/rev ripple
    assert res["dynamic"] == pytest.approx(res["uniform"], rel=1e-3)
    with pytest.raises(ValueError, match="inflow must be one of"):
        hs.Helicopter(inflow="vortex")


# ------------------------------------------- low-thrust cyclic control power (issue 9, item 6)
def flapping_per_degree(h, theta_0, revs=40):
    """Rotor stand, hover: thrust [N] and the tip-path-plane tilt [deg] per degree of
    lateral cyclic (settled, revolution-averaged)."""
    out = []
    for c in (0.0, 1.0 * DEG):
        u = np.array([theta_0, c, 0.0, 0.0])
        x = settle(h, h.initial_state(altitude=100.0, controls=u), u, revs)
        out.append((rev_mean(h, x, u, "thrust"), rev_mean(h, x, u, "beta_1c"),
                    rev_mean(h, x, u, "beta_1s")))
    (T0, c0, s0), (_, c1, s1) = out
    return T0, math.hypot(c1 - c0, s1 - s0) / DEG


def test_cyclic_control_power_at_low_thrust(stand):
    """Flapping per degree of cyclic with Pitt-Peters inflow, as a fraction of the
    flapping with uniform inflow (no cyclic inflow), against thrust.  With the bare
    1e-3 floor on V_M the cyclic inflow gain 2 / V_M ate the cyclic at low thrust:
    7.4 % at zero thrust, 40 % at 3 %, 56 % at 11 % of the weight (measured before
    the remedy).  With the annulus-momentum mass flux of the harmonic rows
    (inflow.c, hs_inflow_vm_harmonic) the fraction is 37 %, 46 %, 58 %, and it
    rises monotonically to the hover value (82 %, unchanged: the correction is
    0.4 % of V_M there).  Asserted: > 0.3 at zero thrust (the remedy acts; the
    steady annulus-momentum balance at zero thrust predicts ~1/3, see
    test_inflow.py::test_zero_thrust_cyclic_inflow_is_annulus_momentum), monotonic
    in thrust, and between 0.75 and 0.9 at hover thrust (classical Pitt-Peters
    hover, V_M = 2 lambda_0)."""
    uni = hs.Helicopter(components={"rigid_body": False}, inflow="uniform")
    W = stand.params.mass * stand.params.g
    ratios, thrusts = [], []
    for th0 in (0.0, 0.5, 1.0, 2.0, 4.2):
        T, fd = flapping_per_degree(stand, th0 * DEG)
        _, fu = flapping_per_degree(uni, th0 * DEG)
        thrusts.append(T / W)
        ratios.append(fd / fu)
    assert abs(thrusts[0]) < 1e-6 and 0.9 < thrusts[-1] < 1.1
    assert ratios[0] > 0.3, ratios
    assert np.all(np.diff(ratios) > 0), ratios
    assert 0.75 < ratios[-1] < 0.9, ratios
