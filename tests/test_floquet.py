"""Floquet analysis of the periodic helicopter model (helisim.linear.floquet; issue 9 item 3).

A helicopter with individual blades is a periodic system; its stability is given
by the characteristic multipliers rho of the monodromy matrix over one rotor
revolution, eta = ln(rho) / T the characteristic exponents.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import helisim as hs
from helisim import StateIndex as S


@pytest.fixture(scope="module")
def heli():
    return hs.Helicopter()


@pytest.fixture(scope="module")
def hover(heli):
    return heli.trim()


@pytest.fixture(scope="module")
def lin(heli, hover):
    return heli.linearize(hover)


def test_hover_unstable_mode_time_to_double_vs_averaged_model(lin):
    """One unstable oscillatory pair at hover (the T-REX's low-frequency
    pitch-roll/speed mode).  Its Floquet time to double is reported beside the
    averaged rigid-body model's: 1.095 s against 1.098 s with the rotor-body
    exchange of issue 9 items 1-2 (1.116 against 1.122 s before it; the
    one-azimuth snapshot that the module used to report gave 0.74 s).  The averaged model neglects the
    rotor's own dynamics (time constants ~0.01-0.07 s against the mode's ~1 s
    period: a few per cent), so they must agree within 5 %; both in the paper's
    0.9-2.3 s (footnote 23)."""
    fl, red = lin.floquet, lin.reduced
    unstable = fl.unstable()
    assert len(unstable) == 1, fl.mode_table()
    m = unstable[0]
    assert m.exponent.imag > 0 and abs(m.multiplier) > 1
    t2_f = m.time_to_double
    t2_a = red.time_to_double()
    assert len(t2_a) == 1
    print(f"time to double: Floquet {t2_f:.3f} s, averaged {t2_a[0]:.3f} s")
    assert 0.9 <= t2_f <= 2.3 and 0.9 <= t2_a[0] <= 2.3
    assert t2_f == pytest.approx(t2_a[0], rel=0.05)
    # the frequency agrees as well (same mode): 0.826 vs 0.817 rad/s
    s_a = max(red.modes, key=lambda q: q.eigenvalue.real).eigenvalue
    assert m.exponent.imag == pytest.approx(abs(s_a.imag), rel=0.05)
    # named by body states
    assert set(m.dominant) <= {"u", "v", "w", "phi", "theta", "p", "q", "r"}
    # time to double is ln 2 / Re(eta) and Re(eta) = ln|rho| / T
    assert m.exponent.real == pytest.approx(math.log(abs(m.multiplier)) / fl.period, rel=1e-12)
    assert t2_f == pytest.approx(math.log(2) / m.exponent.real, rel=1e-12)


def test_all_other_hover_modes_are_stable_and_the_rotor_modes_are_fast(lin):
    """Every other multiplier lies inside the unit circle; the rotor/inflow modes
    (frequencies above 0.1/rev) decay within a revolution or so (|rho| < 0.7)."""
    fl = lin.floquet
    for m in fl.modes:
        if m.time_to_double is None:
            assert abs(m.multiplier) < 1.0
        if m.frequency_per_rev > 0.1:
            assert abs(m.multiplier) < 0.7, m


def _rk4_amplification(z):
    """RK4 stability function R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24."""
    return 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24


@pytest.mark.parametrize("Gamma", [-1, 1])
def test_rotor_modes_in_vacuum_match_the_analytic_flap_and_lag(Gamma):
    """Aerodynamics off, body held, no gravity: each blade is a linear
    constant-coefficient oscillator in the rotating frame (hinge-spring formulas,
    tests/test_main_rotor.py::linear_flap_lag at theta = 0):
      flap  I_beta beta'' + (K_Sbeta + Omega^2 (I_beta + e C0)) beta = 0
            -> omega_beta = 162.44 rad/s = 1.149/rev, undamped;
      lag   A22 zeta'' + K_Dzeta zeta' + Omega^2 (e_P + e_L)(e_F M_bl + C0) zeta = 0
            -> omega_zeta = 57.71 rad/s = 0.408/rev, damping ratio 0.680.
    The Floquet exponents must give these (frequency |eta| / Omega to 1e-4 per
    rev: branch chosen right), and the multipliers must be exactly those of the
    integrator: rho = R(s dt)^24 with R the RK4 stability function and s the
    analytic eigenvalue (to 1e-7: central differences of a linear map have only
    rounding error, ~1e-16 / 1e-6 x |x|; the blade's O(amplitude^2) nonlinearity
    at the 1e-6 perturbation adds ~1e-12)."""
    h = hs.Helicopter(hs.Params.trex(g=0.0, Gamma=Gamma),
                      components={"rotor_aero": False, "rigid_body": False})
    x0 = h.initial_state(altitude=100.0)
    fl = h.floquet(x0, np.zeros(4))
    p, d = h.params, h.derived
    Om = p.Omega_nom
    I, C0, M = d["I_beta"], d["C0"], p.M_bl
    e = p.e_P + p.e_L + p.e_F
    A22 = I + 2 * p.e_F * C0 + p.e_F**2 * M
    wb = math.sqrt((p.K_S_beta + Om**2 * (I + e * C0)) / I)
    wz = math.sqrt((p.K_S_zeta + Om**2 * (p.e_P + p.e_L) * (p.e_F * M + C0)) / A22)
    zz = p.K_D_zeta / (2 * A22 * wz)
    assert wb / Om == pytest.approx(1.149, abs=5e-4) and wz / Om == pytest.approx(0.408, abs=5e-4)
    s_flap = complex(0.0, wb)
    s_lag = complex(-zz * wz, wz * math.sqrt(1 - zz**2))
    dt = fl.period / 24
    flap = [m for m in fl.modes if "beta_0" in m.dominant or "beta_1" in m.dominant
            or "beta_dot_0" in m.dominant or "beta_dot_1" in m.dominant]
    lag = [m for m in fl.modes if m not in flap]
    assert len(flap) == 2 and len(lag) == 2          # one mode per blade each
    for m in flap:
        assert m.frequency_per_rev == pytest.approx(wb / Om, abs=1e-4)
        assert abs(m.multiplier - _rk4_amplification(s_flap * dt) ** 24) < 1e-7
    for m in lag:
        assert m.frequency_per_rev == pytest.approx(wz / Om, abs=1e-4)
        assert m.damping == pytest.approx(zz, abs=1e-4)
        assert abs(m.multiplier - _rk4_amplification(s_lag * dt) ** 24) < 1e-7


def test_monodromy_predicts_one_revolution_of_the_nonlinear_model(heli, hover):
    """Phi dx0 = x(T; x0 + dx0) - x(T; x0) for a small random dx0 (1e-6 of each
    state's scale): central differences are second-order accurate, so the
    residual is O(dx^2) ~ 1e-12 plus the kinks of the piecewise-linear airfoil
    table (a station crossing a 1-degree breakpoint changes slope: ~1e-4 of the
    prediction, as for the old snapshot Jacobian); 2e-3 bounds it."""
    fl = heli.floquet(hover.state, hover.controls)
    idx = [heli.state_names.index(n) for n in fl.states]
    rng = np.random.default_rng(5)
    dx = np.zeros(heli.nx)
    dx[idx] = 1e-6 * rng.normal(size=len(idx)) * np.maximum(1.0, np.abs(hover.state[idx]))
    dt = fl.period / 24
    x1 = heli.step(hover.state, hover.controls, dt, 24)
    x2 = heli.step(hover.state + dx, hover.controls, dt, 24)
    pred = fl.monodromy @ dx[idx]
    assert np.linalg.norm((x2 - x1)[idx] - pred) < 2e-3 * np.linalg.norm(pred)


def test_autorotation_floquet_keeps_the_rotor_speed(heli):
    """Engine off at (6, -6) m/s: the rotor speed and azimuth are states of the
    periodic system (free-wheeling rotor) and the period is 2 pi / Omega_trim;
    the system is autonomous, so one multiplier is the orbit's phase (neutral).
    Both models find one slow unstable oscillation (measured: Floquet
    +0.076 +- 0.347j, averaged +0.085 +- 0.368j 1/s, times to double 9.2 and
    8.1 s): the same mode, eigenvalues within 10 % of its magnitude (the
    averaged model's quasi-static rotor and its 1e-3 differencing step account
    for a few per cent; measured distance 6 % of |s|)."""
    tr = heli.trim(V_N=6.0, V_Z=-6.0, engine="off")
    lin = heli.linearize(tr)
    fl = lin.floquet
    assert "Omega" in fl.states and "psi_rotor" in fl.states
    assert fl.period == pytest.approx(2 * math.pi / tr.Omega, rel=1e-12)
    uf = fl.unstable()
    ua = [m for m in lin.reduced.modes if m.time_to_double is not None]
    assert len(uf) == 1 and len(ua) == 1, fl.mode_table()
    assert abs(uf[0].exponent - ua[0].eigenvalue) < 0.1 * abs(ua[0].eigenvalue)
    assert uf[0].time_to_double > 5.0
    # the free rotor's phase: one trivial multiplier near 1, reported as neutral
    # (1 only to the trim's periodicity: measured 1 + 4e-5; 5e-3 bounds it)
    ph = [m for m in fl.modes if m.dominant[0] == "phase"]
    assert len(ph) == 1 and abs(ph[0].multiplier - 1) < 5e-3
    assert ph[0].time_to_double is None and ph[0].time_to_half is None
    # the rotor-speed modes are stable: an autorotating rotor is speed-stable
    om = [m for m in fl.modes if m.dominant[0] == "Omega"]
    assert om and all(abs(m.multiplier) < 1 for m in om), fl.mode_table()


def test_floquet_argument_errors(heli, hover):
    with pytest.raises(ValueError, match="'x0'"):
        heli.floquet(hover.state[:-1], hover.controls)
    with pytest.raises(ValueError, match="'u'"):
        heli.floquet(hover.state, [0.0, np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="'steps_per_rev'"):
        heli.floquet(hover.state, hover.controls, steps_per_rev=2)
    x = hover.state.copy()
    x[S.Omega] = 0.0
    with pytest.raises(ValueError, match="rotor must turn"):
        heli.floquet(x, hover.controls)
    with pytest.raises(TypeError, match="heli must be"):
        hs.floquet(object(), hover.state, hover.controls)
    with pytest.raises(TypeError, match="TrimResult"):
        heli.linearize(hover.state)
