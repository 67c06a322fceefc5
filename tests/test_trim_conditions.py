"""Trims in wind, in turns and in ground effect; trimmed cyclic; linearization
of an autorotation trim: each against a physical law the trim does not
impose by construction."""
from __future__ import annotations

import math

import numpy as np
import pytest

import helisim as hs

DEG = math.pi / 180


@pytest.fixture(scope="module")
def heli():
    return hs.Helicopter()


def test_trim_in_a_headwind_equals_trim_at_the_same_airspeed(heli):
    """Galilean invariance: only the motion relative to the air matters.
    Hovering in a 6 m/s wind from the north (air moving south, wind_E =
    (-6, 0, 0)) must need the same controls, attitude and power as flying
    north at 6 m/s in still air.  Tolerance: the trim tolerance (1e-4 on the
    averaged accelerations) moves controls by ~1e-4 deg; 1e-3 deg and 1e-4
    relative on power leave margin."""
    still = heli.trim(V_N=6.0)
    windy = heli.trim(wind=[-6.0, 0.0, 0.0])
    np.testing.assert_allclose(np.degrees(windy.controls), np.degrees(still.controls), atol=1e-3)
    np.testing.assert_allclose(np.degrees([windy.phi, windy.theta]),
                               np.degrees([still.phi, still.theta]), atol=1e-3)
    assert windy.power == pytest.approx(still.power, rel=1e-4)


def test_steady_turn_bank_angle_follows_the_turn_rate(heli):
    """A coordinated level turn at speed V and turn rate Omega_t needs the
    lift tilted by ``tan(phi) = V Omega_t / g`` (centripetal acceleration
    V Omega_t).  The fuselage side force and the tail-rotor thrust shift the
    balance a little (the hover trim already banks 3 deg against the tail
    rotor), so the bank *change* from straight flight is compared, within
    1 deg of 10.6 deg."""
    V, rate = 10.0, 0.2                      # m/s, rad/s (a 31 s, 50 m radius turn)
    g = heli.params.g
    straight = heli.trim(V_N=V)
    # body rates of a level turn at yaw rate `rate`: (p, q, r) = rate (-sin th, sin ph cos th, cos ph cos th)
    phi, theta = math.atan(V * rate / g) + straight.phi, straight.theta
    for _ in range(3):                       # the rates depend on the attitude: fixed point
        pqr = rate * np.array([-math.sin(theta), math.sin(phi) * math.cos(theta),
                               math.cos(phi) * math.cos(theta)])
        turn = heli.trim(V_N=V, p=pqr[0], q=pqr[1], r=pqr[2], guess=straight)
        phi, theta = turn.phi, turn.theta
    expected = math.degrees(math.atan(V * rate / g))
    assert math.degrees(turn.phi - straight.phi) == pytest.approx(expected, abs=1.0)
    # turning needs more power (more thrust: load factor 1/cos(phi))
    assert turn.power > straight.power


def test_hover_in_ground_effect_needs_less_power(heli):
    """Cheeseman-Bennett: at height z the induced velocity is reduced by
    ``1 - (R / 4 z)^2``, so hovering at z = R needs less induced power than
    out of ground effect; the power saving is at least half the induced
    power's reduction ``P_i (R/4z)^2`` (the profile power is unchanged, and
    the rotor hub sits above the CG, which lowers the factor)."""
    R = heli.params.R_rot
    oge = heli.trim(altitude=30.0)
    ige = heli.trim(altitude=R)
    assert ige.power < oge.power
    P_ideal = oge.thrust ** 1.5 / math.sqrt(2 * heli.params.rho * math.pi * R ** 2)
    assert oge.power - ige.power > 0.5 * P_ideal * (R / (4 * R)) ** 2 * 0.5
    # and less collective for the same thrust
    assert ige.theta_0 < oge.theta_0


def test_trimmed_longitudinal_cyclic_tilts_the_disc_forward_with_speed(heli):
    """In forward flight the rotor's thrust must tilt forward to balance the
    drag, so the longitudinal flapping (disc tilt forward) grows with speed,
    and the longitudinal cyclic moves with it monotonically (paper Fig. 7).
    Checked from hover to 14 m/s."""
    sweep = hs.trim_sweep(heli, "V_N", np.arange(0.0, 15.0, 2.0), progress=False)
    th1s = sweep["theta_1s"]
    d = np.diff(th1s)
    assert np.all(d * d[-1] > 0), np.degrees(th1s)      # monotonic, one sign
    # the pitch attitude noses down as speed grows (drag balance), beyond 6 m/s
    theta = sweep["theta"]
    assert np.all(np.diff(theta[3:]) < 0), np.degrees(theta)


def test_autorotation_trim_linearizes_and_its_rotor_speed_is_stable(heli):
    """An autorotating rotor is speed-stable: a rotor running fast has less
    inflow angle and less driving torque, so it slows down.  The linear model
    of the steady autorotation at (6, -6) m/s must be finite and its rotor-
    speed derivative dOmega_dot/dOmega negative."""
    tr = heli.trim(V_N=6.0, V_Z=-6.0, engine="off")
    lin = heli.linearize(tr)
    red = lin.reduced
    names = list(red.states)
    assert np.all(np.isfinite(red.A)) and np.all(np.isfinite(red.B))
    assert "Omega" in names
    i = names.index("Omega")
    assert red.A[i, i] < 0


def test_trim_with_a_power_limited_engine_is_a_steady_state_of_that_model():
    """A trim must be a steady state of the model it was trimmed for.  With the
    power-limited engine (engine="limited") the engine's reaction torque on the
    body is the shaft power state over Omega: the trim must balance the yaw
    moment with the power the rotors draw, the same point as the governed
    engine's (the governor term vanishes at Omega_nom).  Flown for 20
    revolutions from the trim, the body rates stay as small as the governed
    trim's own drift (about 0.013 rad/s here: the trim tolerance and the free
    response of the slow modes); 0.05 rad/s is four times that.  (A trim that
    held the power state at its start value left the tail rotor 7 deg off and
    the vehicle yawing at 2.9 rad/s after these 20 revolutions.)"""
    from helisim.state import StateIndex as S

    gov = hs.Helicopter(engine="governed").trim(V_N=5.0)
    h = hs.Helicopter(engine="limited")
    lim = h.trim(V_N=5.0)
    # same steady point: controls within the trim tolerance's reach (1e-3 deg, as above)
    np.testing.assert_allclose(np.degrees(lim.controls), np.degrees(gov.controls), atol=1e-3)
    x = h.step(lim.state, lim.controls, n=24 * 20)
    assert np.all(np.abs(x[[S.p, S.q, S.r]]) < 0.05), x[[S.p, S.q, S.r]]
    # the rotor speed holds to the governor's droop from the trim residual: < 0.1 % of Omega_nom
    assert abs(x[S.Omega] - lim.state[S.Omega]) < 1e-3 * h.params.Omega_nom
