"""Rigid-body equations of motion (paper Eqs. 1-5) against invariants and analytic solutions.

Only the rigid body and the external-load hook act in these tests: the rotor
components are switched off (conftest.RIGID_BODY_ONLY), and gravity too
where a test needs a free body (Params(g=0)).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import helisim as hs
from conftest import RIGID_BODY_ONLY
from helisim import StateIndex as S

U0 = np.zeros(4)


def skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def T_ob(x):
    return hs._core.T_ob(x[S.phi], x[S.theta], x[S.psi])


def run(h, x, n, dt=None, **kw):
    """Integrate n steps, returning all intermediate states."""
    out = [x]
    for _ in range(n):
        x = h.step(x, U0, dt, **kw)
        out.append(x)
    return np.array(out)


def energy_momentum(h, x):
    I = h.derived["inertia"]
    w = x[[S.p, S.q, S.r]]
    return 0.5 * w @ I @ w, T_ob(x) @ (I @ w)


@pytest.fixture(scope="module")
def free():
    # the tumbling body passes 86 deg of pitch: beyond the flight envelope's attitude
    # limit (85 deg, csrc/envelope.c), which a torque-free rigid-body study switches off
    return hs.Helicopter(hs.Params.trex(g=0.0), components=RIGID_BODY_ONLY,
                         envelope={"theta_max": float("inf")})


def test_torque_free_body_conserves_energy_and_angular_momentum(free):
    """Tumbling T-REX (full inertia incl. the product E), 10 s at the paper's step.

    RK4's global error scales as C T (|omega| dt)^4 |omega|: with |omega| ~ 3.7 rad/s and
    dt = 1.85 ms, (|omega| dt)^4 ~ 2e-9, so over 10 s (|omega| T ~ 37) the relative drift
    should be ~1e-7; 1e-6 allows the constant C.  The step-halving check below makes the
    test fail for any integrator that is not fourth order (the ratio would be ~2 or ~4).
    """
    x0 = free.initial_state(p=2.0, q=-1.5, r=2.5, phi=0.3, theta=-0.2, psi=1.0)
    E0, H0 = energy_momentum(free, x0)
    dt = free.dt_default
    n = int(round(10.0 / dt))
    x = free.step(x0, U0, n=n)
    E, H = energy_momentum(free, x)
    err_E = abs(E - E0) / E0
    err_H = np.linalg.norm(H - H0) / np.linalg.norm(H0)
    assert err_E < 1e-6 and err_H < 1e-6, (err_E, err_H)
    # the motion is not trivial: the body rates changed substantially
    assert np.linalg.norm(x[[S.p, S.q, S.r]] - x0[[S.p, S.q, S.r]]) > 1.0

    # fourth-order convergence: halving dt divides the error by ~16
    xh = free.step(x0, U0, dt=dt / 2, n=2 * n)
    xq = free.step(x0, U0, dt=dt / 4, n=4 * n)
    w = [S.p, S.q, S.r]
    e1 = np.linalg.norm(x[w] - xq[w])
    e2 = np.linalg.norm(xh[w] - xq[w])
    ratio = (e1 - e2) / max(e2 - np.linalg.norm(xq[w] - xq[w]), 1e-300)
    # e1 - e2 ~ (1 - 1/16) err(dt), e2 ~ (1/16 - 1/256) err(dt) -> ratio ~ 16
    assert 10 < ratio < 25, ratio


def test_tumbling_body_without_forces_keeps_its_inertial_velocity(free):
    """Newton's first law seen from rotating body axes: with no force (g = 0) the
    inertial velocity T_ob V_b stays constant and the CG moves in a straight line,
    however the body tumbles, which only holds when every omega x V term of Eq. 2
    has its sign.  The tumbling (2-2.5 rad/s about all axes) turns the body
    velocity (u, v, w) through large angles in 2 s.  Tolerance: RK4's error at the
    paper's step, (|omega| dt)^4 ~ 2e-9 per radian turned (as in the torque-free
    test above), ~1e-7 after 2 s; 1e-6 relative allows the constant."""
    x0 = free.initial_state(u=3.0, v=-2.0, w=1.5, p=2.0, q=-1.5, r=2.5, phi=0.3, theta=-0.2, psi=1.0)
    V0 = T_ob(x0) @ x0[[S.u, S.v, S.w]]
    t = 2.0
    n = int(round(t / free.dt_default))
    x = free.step(x0, U0, n=n)
    t = n * free.dt_default
    np.testing.assert_allclose(T_ob(x) @ x[[S.u, S.v, S.w]], V0, rtol=0, atol=1e-6 * np.linalg.norm(V0))
    pos = x[[S.x_N, S.x_E, S.x_Z]] - x0[[S.x_N, S.x_E, S.x_Z]]
    np.testing.assert_allclose(pos, V0 * t, rtol=0, atol=1e-6 * np.linalg.norm(V0) * t)
    # the body velocity itself turned a lot
    assert np.linalg.norm(x[[S.u, S.v, S.w]] - x0[[S.u, S.v, S.w]]) > 1.0


def test_free_fall_is_exact():
    """RK4 integrates the quadratic free-fall trajectory exactly (to rounding)."""
    h = hs.Helicopter(components=RIGID_BODY_ONLY)
    g = h.params.g
    x0 = h.initial_state(altitude=30.0, u=3.0, theta=0.2, phi=-0.1, psi=0.7)
    V0 = T_ob(x0) @ x0[[S.u, S.v, S.w]]
    t = 1.5
    n = 800
    x = h.step(x0, U0, dt=t / n, n=n)
    V = T_ob(x) @ x[[S.u, S.v, S.w]]
    np.testing.assert_allclose(V, V0 + [0, 0, g * t], atol=1e-10)
    pos = x[[S.x_N, S.x_E, S.x_Z]]
    np.testing.assert_allclose(pos, [0, 0, -30] + V0 * t + [0, 0, 0.5 * g * t**2], atol=1e-10)
    # attitude unchanged (no moments, no rates)
    np.testing.assert_array_equal(x[[S.phi, S.theta, S.psi]], x0[[S.phi, S.theta, S.psi]])


def test_constant_body_force():
    """A constant body force F on a non-rotating body: v = F t / m, s = F t^2 / (2 m)."""
    h = hs.Helicopter(hs.Params.trex(g=0.0), components=RIGID_BODY_ONLY)
    m = h.params.mass
    F = np.array([12.0, -4.0, 7.5])
    x0 = h.initial_state(psi=0.5)
    t, n = 2.0, 400
    x = h.step(x0, U0, dt=t / n, n=n, force=F)
    np.testing.assert_allclose(x[[S.u, S.v, S.w]], F * t / m, rtol=1e-12)
    np.testing.assert_allclose(x[[S.x_N, S.x_E, S.x_Z]], T_ob(x0) @ F * t**2 / (2 * m), rtol=1e-12)


def test_hover_force_balance_and_gravity_direction():
    h = hs.Helicopter(components=RIGID_BODY_ONLY)
    p = h.params
    x = h.initial_state(phi=0.3, theta=0.2)
    xd = h.derivative(x, U0)
    # gravity in body axes (Eq. 2): g (-sin theta, cos theta sin phi, cos theta cos phi)
    g = p.g * np.array([-math.sin(0.2), math.cos(0.2) * math.sin(0.3), math.cos(0.2) * math.cos(0.3)])
    np.testing.assert_allclose(xd[[S.u, S.v, S.w]], g, rtol=1e-14)
    # a force equal and opposite to the weight, rotated into body axes, cancels it
    W_b = T_ob(x).T @ [0, 0, -p.mass * p.g]
    xd = h.derivative(x, U0, force=W_b)
    np.testing.assert_allclose(xd[[S.u, S.v, S.w]], 0, atol=1e-14)


def test_moment_gives_angular_acceleration():
    h = hs.Helicopter(components=RIGID_BODY_ONLY)
    M = np.array([0.5, -0.2, 0.1])
    xd = h.derivative(h.initial_state(), U0, moment=M)
    np.testing.assert_allclose(h.derived["inertia"] @ xd[[S.p, S.q, S.r]], M, rtol=1e-13)
    # the product of inertia E couples roll and yaw (Etkin sign convention)
    xd = h.derivative(h.initial_state(), U0, moment=[1.0, 0, 0])
    assert xd[S.r] > 0 and xd[S.q] == 0


def test_euler_kinematics_match_rotation_matrix():
    """Constant body rates (held by the moment omega x I omega): Euler angles integrated
    with Eq. 4 must give the attitude R0 exp(t [omega]x) (Rodrigues, exact).  RK4
    error ~ (|omega| dt)^4 |omega| t ~ 1e-9 here; 1e-8 leaves margin."""
    h = hs.Helicopter(hs.Params.trex(g=0.0), components=RIGID_BODY_ONLY)
    w = np.array([0.4, -0.3, 0.6])
    I = h.derived["inertia"]
    M = np.cross(w, I @ w)
    x0 = h.initial_state(p=w[0], q=w[1], r=w[2], phi=0.2, theta=0.1, psi=-0.4)
    R0 = T_ob(x0)
    th = np.linalg.norm(w)
    K = skew(w / th)
    for t in (0.5, 1.0, 2.0):
        n = int(round(t / h.dt_default))
        x = h.step(x0, U0, dt=t / n, n=n, moment=M)
        np.testing.assert_allclose(x[[S.p, S.q, S.r]], w, atol=1e-12)
        a = th * t
        expm = np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K
        np.testing.assert_allclose(T_ob(x), R0 @ expm, atol=1e-8)


@pytest.mark.parametrize("angles", [(0, 0, 0), (0.3, -1.2, 2.5), (-2.9, 1.4, -0.7), (1.0, 0.0, 3.1)])
def test_T_ob_is_a_rotation(angles):
    T = hs._core.T_ob(*angles)
    np.testing.assert_allclose(T @ T.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(T) == pytest.approx(1.0, abs=1e-14)
    # 3-2-1 sequence: T_ob = Rz(psi) Ry(theta) Rx(phi)
    phi, theta, psi = angles
    Rz = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0], [0, 0, 1]])
    Ry = np.array([[math.cos(theta), 0, math.sin(theta)], [0, 1, 0], [-math.sin(theta), 0, math.cos(theta)]])
    Rx = np.array([[1, 0, 0], [0, math.cos(phi), -math.sin(phi)], [0, math.sin(phi), math.cos(phi)]])
    np.testing.assert_allclose(T, Rz @ Ry @ Rx, atol=1e-15)


def test_rotor_azimuth_integrates_rotor_speed(heli):
    x0 = heli.initial_state()
    x = heli.step(x0, U0, n=24)  # full model: the rotor speed is governed
    assert x[S.psi_rotor] == pytest.approx(2 * math.pi, rel=1e-12)
    assert x[S.Omega] == x0[S.Omega]


def test_gimbal_lock_is_an_error(heli):
    x = heli.initial_state()
    x[S.theta] = math.pi / 2
    with pytest.raises(hs.SimulationError, match="Euler-angle singularity"):
        heli.derivative(x, U0)
    with pytest.raises(ValueError, match="theta"):
        heli.initial_state(theta=math.pi / 2)
