"""helisim.scenarios: input shapes, Fig. 12 sweeps, engine failure, VAF between model variants."""
from __future__ import annotations

import numpy as np
import pytest

import helisim as hs
from helisim import scenarios as sc


def test_input_shapes():
    assert sc.step(0.9, 1.0) == 0.0 and sc.step(1.0, 1.0) == 1.0
    assert [sc.doublet(t, 1.0, 0.5) for t in (0.9, 1.0, 1.49, 1.5, 1.99, 2.0)] == [0, 1, 1, -1, -1, 0]
    # linear chirp: phase pi f1 tau^2 / T, so the instantaneous frequency f1 tau / T reaches f1 at T
    T, f1 = 3.0, 2.0
    assert sc.sine_sweep(0.1, 0.25, T) == 0.0 and sc.sine_sweep(3.3, 0.25, T) == 0.0
    tau = 1.7
    assert sc.sine_sweep(0.25 + tau, 0.25, T, f1) == pytest.approx(np.sin(np.pi * f1 * tau ** 2 / T), abs=1e-15)


def test_sweep_response_starts_at_trim_and_moves(heli):
    hist = sc.sweep_response(heli, "forward_10", t_end=1.0)
    tr = heli.trim(V_N=10.0, altitude=50.0)
    np.testing.assert_allclose(hist.x[0], tr.state)
    amp = np.abs(hist.u - tr.controls).max(axis=0)
    np.testing.assert_allclose(amp, sc.SWEEP_AMPLITUDE, rtol=0.05)   # peaks sampled at dt: within 5 %
    assert np.ptp(hist["p"]) > 0.0


def test_variant_vaf_of_the_model_itself_is_100(heli):
    v = sc.variant_vaf(heli, {"same": hs.Helicopter()}, "hover", t_end=1.0)
    assert all(x == 100.0 for n, x in v["same"].items() if n != "Omega")
    assert np.isnan(v["same"]["Omega"])   # governed engine: Omega constant, VAF undefined


def test_lag_locked_raises_the_lag_stiffness(heli):
    p = sc.lag_locked(heli.params, 2.0)
    Ib, Om = heli.derived["I_beta"], heli.params.Omega_nom
    assert p.K_S_zeta == pytest.approx(4.0 * Ib * Om ** 2) and p.K_D_zeta == heli.params.K_D_zeta
    h = hs.Helicopter(p)
    assert h.trim().converged and h.trim(V_N=6.0, V_Z=-6.0, engine="off").converged


def test_engine_failure_rotor_decay(heli):
    tr, held = sc.engine_failure(heli, t_fail=0.2, t_end=1.5)
    _, lowered = sc.engine_failure(heli, t_fail=0.2, t_end=1.5, collective_delay=0.2)
    before = held.t <= 0.2
    np.testing.assert_allclose(held["Omega"][before], heli.params.Omega_nom, rtol=1e-6)
    assert np.all(np.diff(held["Omega"][held.t > 0.4]) < 0)      # decaying after the failure
    assert lowered["Omega"][-1] > held["Omega"][-1] + 5.0        # lowering the collective saves it
