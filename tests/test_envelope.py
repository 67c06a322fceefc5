"""The model's envelope as a contract: the state envelope checked in the step, its
statuses and exceptions, its settings, and the parameter rules that reject what
cannot fly (csrc/envelope.c, csrc/integrate.c, csrc/params.c)."""
from __future__ import annotations

import math
import re
import subprocess

import numpy as np
import pytest

import helisim as hs
from helisim.batch import available_kernels
from cbuild import ROOT, build, compiler, core_sources

S = hs.StateIndex
INF = float("inf")
OFF = dict(Omega_min=-INF, Omega_max=INF, beta_max=INF, zeta_max=INF, mu_max=INF,
           theta_max=INF, h_min=-INF, crash=False)


# ------------------------------------------------------------------ settings
def test_default_envelope_is_documented(heli):
    env = heli.envelope
    assert env == {k: v[2] for k, v in hs.Helicopter.ENVELOPE.items()}
    assert env == dict(Omega_min=0.2, Omega_max=1.5, beta_max=math.radians(30), zeta_max=math.radians(30),
                       mu_max=0.5, theta_max=math.radians(85), h_min=0.0, crash=True)
    doc = hs.Helicopter.__doc__
    for name in env:  # every limit in the docstring's table, with its unit
        assert re.search(rf"^\s+{name}\s+\S+\s+", doc, re.M), name


def test_envelope_is_settable_and_checked():
    h = hs.Helicopter(envelope={"mu_max": 0.3, "crash": False})
    assert h.envelope["mu_max"] == 0.3 and h.envelope["crash"] is False
    assert h.envelope["Omega_max"] == 1.5  # the others keep their defaults
    with pytest.raises(hs.ParameterError, match="envelope 'mu_max' must be > 0"):
        hs.Helicopter(envelope={"mu_max": float("nan")})
    with pytest.raises(hs.ParameterError, match=r"envelope 'Omega_min' \(1.2\) must be below 'Omega_max' \(1.1\)"):
        hs.Helicopter(envelope={"Omega_min": 1.2, "Omega_max": 1.1})
    with pytest.raises(hs.ParameterError, match="envelope 'theta_max' must be > 0"):
        hs.Helicopter(envelope={"theta_max": 0.0})
    with pytest.raises(hs.ParameterError, match="envelope 'h_min' must be below"):
        hs.Helicopter(envelope={"h_min": INF})
    with pytest.raises(ValueError, match="unknown envelope limit 'mu'"):
        hs.Helicopter(envelope={"mu": 0.3})
    with pytest.raises(TypeError, match="envelope 'beta_max' must be a real number"):
        hs.Helicopter(envelope={"beta_max": "0.5"})
    with pytest.raises(TypeError, match="envelope 'crash' must be a bool"):
        hs.Helicopter(envelope={"crash": 0.5})
    with pytest.raises(ValueError, match="envelope 'crash' must be 0 or 1"):
        hs.Helicopter(envelope={"crash": 2})
    with pytest.raises(TypeError, match="envelope must be a dict"):
        hs.Helicopter(envelope=[("mu_max", 0.3)])


# ------------------------------------------------------- violations in a step
@pytest.mark.parametrize("setup, state, value, limit", [
    (dict(Omega=400.0), "Omega", 400.0, 1.5 * 141.37),
    (dict(Omega=10.0), "Omega", 10.0, 0.2 * 141.37),   # engine off from 10 rad/s: below the envelope
    (dict(theta=math.radians(86)), "theta", math.radians(86), math.radians(85)),
    (dict(theta=-math.radians(86)), "theta", -math.radians(86), -math.radians(85)),
    (dict(u=80.0), "advance ratio mu", 80.0 / (141.37 * 0.9), 0.5),
])
def test_a_state_outside_the_envelope_is_refused_with_its_name_value_and_limit(heli, setup, state, value,
                                                                                   limit):
    x = heli.initial_state(altitude=30.0, **setup)
    with pytest.raises(hs.EnvelopeError) as ei:
        heli.step(x, [0.1, 0, 0, 0], t=2.5)
    e = ei.value
    assert isinstance(e, hs.SimulationError)
    assert e.state == state and e.stage == 0
    # mu from u alone: the hub offset x_H, z_H adds nothing without body rates
    assert e.value == pytest.approx(value, rel=1e-12) and e.limit == pytest.approx(limit, rel=1e-12)
    assert np.array_equal(e.x, x) and e.t == 2.5
    msg = str(e)
    assert state in msg and f"{value:.6g}" in msg and f"{limit:.6g}" in msg and "t = 2.5 s" in msg


def test_flap_and_lag_limits_name_the_blade(heli):
    for j, name in ((0, "beta"), (1, "zeta")):
        x = heli.initial_state(altitude=30.0)
        x[hs._core.X_BLADE0 + 4 * 1 + j] = -0.6   # blade 1
        with pytest.raises(hs.EnvelopeError, match=rf"{name}_1 = -0.6 rad is below the limit "
                                                   rf"-{name}_max = -0.523599 rad \(-30 deg\)"):
            heli.step(x, [0.1, 0, 0, 0])


def test_the_advance_ratio_is_relative_to_the_air(heli):
    """A hover in an 80 m/s wind is outside the envelope; the same ground speed with the
    air moving along is inside."""
    x = heli.initial_state(altitude=30.0)
    with pytest.raises(hs.EnvelopeError, match="advance ratio mu = 0.628"):
        heli.step(x, [0.1, 0, 0, 0], wind=[80.0, 0, 0])
    x = heli.initial_state(altitude=30.0, u=80.0)
    heli.step(x, [0.1, 0, 0, 0], wind=[80.0, 0, 0])


def test_switched_off_limits_let_the_step_run():
    h = hs.Helicopter(envelope=OFF)
    x = h.initial_state(altitude=30.0, u=80.0)
    x[hs._core.X_BLADE0] = 0.6
    assert np.all(np.isfinite(h.step(x, [0.1, 0, 0, 0])))


def _overspeed_run():
    """Engine off with a shaft-power state of 40 kW (decaying over tau_p = 0.2 s): the rotor
    spins up from the hover trim through 1.5 Omega_nom within about 40 steps."""
    h = hs.Helicopter(engine="off")
    tr = hs.Helicopter().trim(0.0, 0.0, 0.0)   # the powered hover trim, then no engine
    x0 = tr.state.copy()
    x0[S.P_shaft] = 4e4
    return h, tr.controls, x0


def test_an_overspeeding_rotor_is_caught_at_the_step_where_it_leaves():
    h, u, x0 = _overspeed_run()
    dt = h.dt_default
    off = hs.Helicopter(engine="off", envelope={"Omega_max": INF})
    traj = [x0]
    for _ in range(200):
        traj.append(off.step(traj[-1], u, t=(len(traj) - 1) * dt))
    limit = 1.5 * h.params.Omega_nom
    with pytest.raises(hs.EnvelopeError) as ei:
        h.step(x0, u, n=200)
    e = ei.value
    k = round(e.t / dt)
    assert e.state == "Omega" and e.limit == pytest.approx(limit, rel=1e-15) and e.value > limit
    assert 5 < k < 200
    assert np.array_equal(e.x, traj[k])               # the last good step, bit for bit
    assert all(x[S.Omega] <= limit for x in traj[:k + 1])
    assert traj[k + 1][S.Omega] > limit               # the refused step does leave the envelope
    if e.stage == 4:
        assert e.value == traj[k + 1][S.Omega]
    # without the envelope the rotor goes on spinning up (to 2.1 Omega_nom at step 200)
    assert traj[-1][S.Omega] > 1.3 * limit


def test_simulate_stops_with_the_envelope_error():
    h, u, x0 = _overspeed_run()
    with pytest.raises(hs.EnvelopeError, match="Omega = .* exceeds the limit Omega_max = 1.5"):
        hs.simulate(h, x0, 1.0, u=u)


# ------------------------------------------------------------- ground, crash
GROUND_RB = {**hs.Helicopter.RIGID_BODY_ONLY, "ground_contact": True}


def test_a_hard_touchdown_is_a_crash_and_a_soft_one_is_not():
    h = hs.Helicopter(components=GROUND_RB)
    crash_speed = h.params.crash_speed
    # skids 0.25 m below the CG: 5 cm above the ground, sinking at 3 m/s
    x = h.initial_state(altitude=0.30, w=3.0)
    with pytest.raises(hs.CrashError) as ei:
        h.step(x, [0, 0, 0, 0], n=100)
    e = ei.value
    assert isinstance(e, hs.EnvelopeError)
    assert e.state == "touchdown sink rate" and e.limit == crash_speed
    assert crash_speed < e.value <= 3.0 + 9.812 * 0.05   # no faster than the free fall gives
    assert -e.x[S.x_Z] > 0.25 - 0.01 and "params.crash_speed = 2 m/s" in str(e)
    # at 1 m/s it lands and settles on the skids (the static deflection is 3.8 mm)
    x = h.initial_state(altitude=0.30, w=1.0)
    xe = h.step(x, [0, 0, 0, 0], n=600)
    assert abs(xe[S.w]) < 1e-3 and 0.25 - 0.01 < -xe[S.x_Z] < 0.25
    # crash check off: the hard touchdown bounces on
    soft = hs.Helicopter(components=GROUND_RB, envelope={"crash": False})
    assert np.all(np.isfinite(soft.step(h.initial_state(altitude=0.30, w=3.0), [0, 0, 0, 0], n=100)))


def test_the_cg_below_the_ground_is_outside_the_envelope():
    h = hs.Helicopter(components=GROUND_RB)
    with pytest.raises(hs.EnvelopeError, match=r"CG height above the ground = -0.1 m is below the limit "
                                               r"h_min = 0 m"):
        h.step(h.initial_state(altitude=-0.1), [0, 0, 0, 0])
    # without ground contact the ground plane is not checked
    free = hs.Helicopter(components=hs.Helicopter.RIGID_BODY_ONLY)
    free.step(free.initial_state(altitude=-0.1), [0, 0, 0, 0])


def test_trim_below_the_ground_is_refused(heli):
    with pytest.raises(ValueError, match="argument 'altitude' .* must be >= 0 m .got -10"):
        heli.trim(0.0, 0.0, 0.0, altitude=-10.0)


# ------------------------------------------------------------ parameter rules
R_BL = 0.9 - 0.1   # T-REX blade radius from the flap hinge [m]


@pytest.mark.parametrize("y_G, rule", [(R_BL / math.sqrt(3) * 1.001, r"R_bl / sqrt\(3\)"),
                                       (0.8, r"R_bl / sqrt\(3\)"),
                                       (R_BL / 3 * 0.999, "R_bl / 3")])
def test_a_blade_cg_that_no_mass_distribution_has_is_rejected(y_G, rule):
    with pytest.raises(hs.ParameterError, match=rf"'y_G_bl' .*{rule}"):
        hs.Params.trex(y_G_bl=y_G)


def test_blade_cg_bounds_are_sharp():
    # a point mass at R/sqrt(3) and the two-point mass (0, R) reach the bounds
    hs.Params.trex(y_G_bl=R_BL / math.sqrt(3) * 0.999)
    hs.Params.trex(y_G_bl=R_BL / 3 * 1.001)


def test_a_rotor_too_slow_to_lift_the_weight_is_rejected():
    p = hs.Params.trex()
    sigma = p.N_b * p.c_bl / (math.pi * p.R_rot)
    # T_max = rho sigma pi R^2 (Omega R)^2 * 2 / 6 = m g at the threshold
    om = math.sqrt(3.0 * p.mass * p.g / (p.rho * sigma * math.pi * p.R_rot**4))
    hs.Params.trex(Omega_nom=om * 1.001)
    for bad in (om * 0.999, 1e-3, 1e-300):
        with pytest.raises(hs.ParameterError, match=r"'Omega_nom' .* too low to fly: .* below the weight"):
            hs.Params.trex(Omega_nom=bad)


def test_a_supersonic_tip_is_rejected():
    a = math.sqrt(1.4 * 287.05 * 288.15)
    with pytest.raises(hs.ParameterError, match="'Omega_nom' gives a supersonic blade tip"):
        hs.Params.trex(Omega_nom=a / 0.9 * 1.001)


# ------------------------------------------------------------------ C level
pytestmark_c = pytest.mark.skipif(compiler() is None, reason="no C compiler on this machine (set $CC)")


@pytestmark_c
def test_envelope_from_c(tmp_path):
    exe = build(tmp_path / "test_envelope", core_sources() + [ROOT / "tests" / "c" / "test_envelope.c"])
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    m = re.search(r"^(\d+) passed, (\d+) failed$", proc.stdout, re.M)
    assert m is not None and int(m.group(1)) >= 20 and int(m.group(2)) == 0, proc.stdout


#: A state random full-range actions reached in autorotation with the envelope off
#: (hs.Batch of 512 vehicles from the trim at V = (10, 0, -5) m/s, engine off, a fresh
#: uniform action per vehicle and step from numpy's default_rng(0): vehicle 277 at
#: step 1230), and the action of that step.  One RK4 step from it spun the rotor from
#: 70.7 rad/s to 4.1e111 rad/s.
RANDOM_ACTION_STATE = [
    18.691618777010934, 1.4629489985156545, -15.08002261479837, 32.20726085887625,
    -12.283360375837734, -17.987793511658822, -1.320274635443466, -0.8543231376274081,
    27.98533178316847, -562.1631059958819, -1938.3334726495468, 245.7748755960083,
    -0.007382607904588136, -0.040568484912648375, -0.0361010494781628, 70.74399981223826,
    582.9107311146665, 0.0, -0.010751391146050858, 0.012055735882536278,
    -0.005474478215652883, 0.0008515257502598082, -1.3333608125916354, 0.21675052895124108,
    567.8657378591635, 7275.039272505227, 1.1915236075380915, -1.959860326262633,
    -657.2576128545428, 1765444.9358938013]
RANDOM_ACTION_U = [-0.03396344888386105, -0.04699513285587821, 0.014656252533986905, -0.12954115882757544]


def test_the_state_random_actions_overspeed_from_is_far_outside_the_envelope():
    x, u = np.array(RANDOM_ACTION_STATE), np.array(RANDOM_ACTION_U)
    off = hs.Helicopter(engine="off", envelope=OFF)
    try:
        om = off.step(x, u)[S.Omega]
    except hs.SimulationError:
        om = math.inf
    assert not abs(om) < 1e6    # without the envelope: an absurd rotor speed (or overflow)
    h = hs.Helicopter(engine="off")
    with pytest.raises(hs.EnvelopeError) as ei:   # with it, the run had stopped long before
        h.step(x, u)
    assert ei.value.stage == 0 and ei.value.state == "beta_0" and ei.value.value < -1.0


@pytest.mark.parametrize("kernel", ["scalar", available_kernels()[-1]])
def test_a_batch_freezes_the_vehicles_that_leave_and_names_what_left(heli, kernel):
    x0 = heli.initial_state(altitude=30.0)
    b = hs.Batch(heli, 4, threads=2, kernel=kernel)
    b.state[:] = x0
    b.state[1, S.Omega] = 400.0     # over-speed
    b.state[2, S.u] = 80.0          # advance ratio 0.63
    U = np.tile([0.1, 0.0, 0.0, 0.0], (4, 1))
    b.step(U, n=3)
    assert list(b.status) == [0, 8, 8, 0]
    assert b.which[1] == S.Omega and b.which[2] == -2 and b.which[0] == b.which[3] == -1
    lines = b.explain()
    assert "left the envelope" in lines[0] and "'Omega'" in lines[0] and "advance ratio mu" in lines[1]
    ref = heli.step(x0, U[0], n=3)   # the others go on: bit for bit on the scalar kernel,
    if kernel == "scalar":          # within the vector kernels' tolerance (tests/test_batch.py)
        assert np.array_equal(b.state[0], ref)
    else:
        np.testing.assert_allclose(b.state[0], ref, rtol=1e-11, atol=1e-11)
    assert b.state[1, S.Omega] == 400.0                           # frozen at its last good state


@pytest.mark.parametrize("n_b", [4, 5, 6, 7, 8])
def test_the_trex_inertia_with_more_blades_is_refused_with_its_rule(n_b):
    """Issue 14 item 4: the T-REX inertia with 4-8 blades diverged within 0.1 s.  The rule
    (csrc/params.c, issue 9: the body without its blades must keep a positive inertia)
    refuses it; here only that it does, naming the parameters."""
    with pytest.raises(hs.ParameterError, match=r"'I_xx', 'I_yy', 'I_zz' \(with 'N_b', 'M_bl'\)"):
        hs.Params.trex(N_b=n_b)
