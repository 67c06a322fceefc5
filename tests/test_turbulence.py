"""Dryden turbulence generator (csrc/turbulence.c) against the MIL-F-8785C model.

Built straight from csrc/ with tests/cbuild.py (strict flags) plus a small
harness that runs many steps in C, and called through ctypes; the generator
object is an opaque buffer of hs_dryden_sizeof() bytes.

Statistical tolerances.  The generator's samples at spacing dt form a
stationary Gaussian sequence with autocorrelation rho(k dt) of the Dryden
forms (exactly, by construction of the discretisation).  For N samples of
such a sequence the large-sample standard errors (Bartlett; Brockwell &
Davis, "Time Series: Theory and Methods", 2nd ed., Sec. 7.1-7.2) are
  mean:             var = (sigma^2 / N) sum_k rho(k)
  variance:         var = (2 sigma^4 / N) sum_k rho(k)^2
  autocorrelation:  var(r_h) = (1/N) sum_{k>=1} (rho(k+h) + rho(k-h) - 2 rho(h) rho(k))^2
  cross-corr. of two independent sequences: var = (1/N) sum_k rho1(k) rho2(k)
(sums over all integer k unless said), evaluated below from the model
correlation itself.  In continuous time, sum_k rho(k)^2 dt is theta for the
first-order form and (5/8) theta for the second-order form (theta = L / V),
so the relative standard error of the variance is sqrt(2 theta / T) and
sqrt(1.25 theta / T): T is chosen so that these are about 0.5 %.  Every check
allows 4 standard errors (two-sided probability 6e-5 each, so about 1e-3 for
the ~20 checks of a run: with the fixed seeds the outcome is deterministic,
and a correct generator passes with margin); a wrong scale length, a wrong
correlation form or a dt-dependent variance is off by tens of standard errors.
"""
from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
import mpmath

from cbuild import CSRC, build

FT = 0.3048
HS_OK, HS_EINVAL, HS_ENONFINITE = 0, 1, 3
NSIG = 4.0  # standard errors allowed in every statistical check (see the module docstring)

HARNESS = r"""
#include "helisim.h"
#include "turbulence.h"

/* n steps at constant airspeed and step; out[3 i .. 3 i + 2] = gust after step i */
int t_run(hs_dryden_t *d, double V, double dt, long n, double *out)
{
    for (long i = 0; i < n; ++i) {
        int rc = hs_dryden_step(d, V, dt, out + 3 * i);
        if (rc != HS_OK) return rc;
    }
    return HS_OK;
}

/* n steps with airspeed V[i] at step i */
int t_run_v(hs_dryden_t *d, const double *V, double dt, long n, double *out)
{
    for (long i = 0; i < n; ++i) {
        int rc = hs_dryden_step(d, V[i], dt, out + 3 * i);
        if (rc != HS_OK) return rc;
    }
    return HS_OK;
}

/* the gust right after init, for many seeds */
void t_init_gusts(uint64_t seed0, long n, double W20, double *out)
{
    hs_dryden_t d;
    for (long i = 0; i < n; ++i) {
        hs_dryden_init(&d, seed0 + (uint64_t)i);
        hs_dryden_set(&d, 10.0, W20);
        hs_dryden_gust(&d, out + 3 * i);
    }
}
"""


class Lib:
    def __init__(self, path):
        c = ctypes.CDLL(str(path))
        d, i, u64, sz = ctypes.c_double, ctypes.c_int, ctypes.c_uint64, ctypes.c_size_t
        vp, dp = ctypes.c_void_p, ctypes.POINTER(ctypes.c_double)
        u64p = ctypes.POINTER(ctypes.c_uint64)
        c.hs_dryden_sizeof.restype = sz
        c.hs_dryden_sizeof.argtypes = []
        c.hs_dryden_init.argtypes = [vp, u64]
        c.hs_dryden_set.argtypes = [vp, d, d]
        c.hs_dryden_set_params.argtypes = [vp, dp, dp]
        c.hs_dryden_get_params.argtypes = [vp, dp, dp]
        c.hs_dryden_get_params.restype = None
        c.hs_dryden_step.argtypes = [vp, d, d, dp]
        c.hs_dryden_gust.argtypes = [vp, dp]
        c.hs_dryden_gust.restype = None
        c.hs_dryden_to_earth.argtypes = [dp, d, dp]
        c.hs_dryden_to_earth.restype = None
        c.hs_rng_seed.argtypes = [u64p, u64]
        c.hs_rng_seed.restype = None
        c.hs_rng_next.argtypes = [u64p]
        c.hs_rng_next.restype = u64
        c.hs_rng_uniform.argtypes = [u64p]
        c.hs_rng_uniform.restype = d
        c.t_run.argtypes = [vp, d, d, ctypes.c_long, dp]
        c.t_run_v.argtypes = [vp, dp, d, ctypes.c_long, dp]
        c.t_init_gusts.argtypes = [u64, ctypes.c_long, d, dp]
        c.t_init_gusts.restype = None
        for f in (c.hs_dryden_init, c.hs_dryden_set, c.hs_dryden_set_params,
                  c.hs_dryden_step, c.t_run, c.t_run_v):
            f.restype = i
        self.c = c
        self.size = c.hs_dryden_sizeof()

    def new(self, seed):
        """A generator in an 8-byte aligned opaque buffer."""
        buf = (ctypes.c_double * ((self.size + 7) // 8))()
        assert self.c.hs_dryden_init(buf, seed) == HS_OK
        return buf

    def copy(self, buf):
        new = (ctypes.c_double * len(buf))()
        ctypes.memmove(new, buf, self.size)
        return new

    def raw(self, buf):
        return bytes(memoryview(buf).cast("B")[: self.size])

    def set_params(self, buf, sigma, L):
        s = (ctypes.c_double * 3)(*sigma)
        l = (ctypes.c_double * 3)(*L)
        return self.c.hs_dryden_set_params(buf, s, l)

    def params(self, buf):
        s, l = (ctypes.c_double * 3)(), (ctypes.c_double * 3)()
        self.c.hs_dryden_get_params(buf, s, l)
        return np.array(s), np.array(l)

    def run(self, buf, V, dt, n):
        out = np.empty((n, 3))
        rc = self.c.t_run(buf, V, dt, n, out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        assert rc == HS_OK
        return out

    def step(self, buf, V, dt):
        g = (ctypes.c_double * 3)(7.0, 7.0, 7.0)
        rc = self.c.hs_dryden_step(buf, V, dt, g)
        return rc, np.array(g)


@pytest.fixture(scope="module")
def lib(tmp_path_factory) -> Lib:
    d = tmp_path_factory.mktemp("turbulence")
    harness = d / "turbulence_harness.c"
    harness.write_text(HARNESS)
    path = build(d / "libhs_turbulence.so", [CSRC / "turbulence.c", harness], shared=True)
    return Lib(path)


# ------------------------------------------------------------- references
def low_altitude_ref(h_m, W20):
    """MIL-F-8785C low-altitude intensities and scales (h in ft inside), SI out."""
    h = min(max(h_m, 10 * FT), 1000 * FT) / FT
    den = 0.177 + 0.000823 * h
    sw = 0.1 * W20
    su = sw / den ** 0.4
    Lu = h / den ** 1.2
    return np.array([su, su, sw]), np.array([Lu, Lu, h]) * FT


def rho_u(x):
    """Dryden longitudinal correlation, x = V tau / L."""
    return np.exp(-np.abs(x))


def rho_vw(x):
    """Dryden lateral/vertical correlation, x = V tau / L."""
    x = np.abs(x)
    return (1.0 - 0.5 * x) * np.exp(-x)


def model_rho(comp, k, a):
    """rho at integer lags k for component comp (0 = u) with a = V dt / L."""
    return rho_u(k * a) if comp == 0 else rho_vw(k * a)


def lags_sum(rho_fn, kmax):
    k = np.arange(-kmax, kmax + 1)
    return k, rho_fn(k)


def se_mean(sigma, rho_fn, n, kmax):
    _, r = lags_sum(rho_fn, kmax)
    return sigma * math.sqrt(r.sum() / n)


def se_var(sigma, rho_fn, n, kmax):
    _, r = lags_sum(rho_fn, kmax)
    return sigma ** 2 * math.sqrt(2.0 * (r ** 2).sum() / n)


def se_acf(rho_fn, h, n, kmax):
    k = np.arange(1, kmax + 1)
    w = (rho_fn(k + h) + rho_fn(k - h) - 2.0 * rho_fn(h) * rho_fn(k)) ** 2
    return math.sqrt(w.sum() / n)


def acf(x, lags):
    """Sample autocorrelation (FFT; mean removed, biased normalisation)."""
    x = x - x.mean()
    n = len(x)
    m = 1 << int(math.ceil(math.log2(2 * n)))
    f = np.fft.rfft(x, m)
    c = np.fft.irfft(f * np.conj(f), m)[: max(lags) + 1] / n
    return c[list(lags)] / c[0]


# ------------------------------------------------------------------- RNG
M64 = (1 << 64) - 1


def splitmix64_state(seed):
    x, s = seed, []
    for _ in range(4):
        x = (x + 0x9E3779B97F4A7C15) & M64
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
        s.append(z ^ (z >> 31))
    return s


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & M64


def xoshiro_next(s):
    result = (rotl((s[1] * 5) & M64, 7) * 9) & M64
    t = (s[1] << 17) & M64
    s[2] ^= s[0]
    s[3] ^= s[1]
    s[1] ^= s[2]
    s[0] ^= s[3]
    s[2] ^= t
    s[3] = rotl(s[3], 45)
    return result


def test_rng_matches_published_algorithms(lib):
    """splitmix64 seeding and xoshiro256** outputs equal an independent Python port, bit for bit.

    The anchor 0xE220A8397B1DCDAF is the well-known first splitmix64 output for seed 0, so the
    port itself is checked too.  Integer arithmetic only: the same stream on every platform.
    """
    assert splitmix64_state(0)[0] == 0xE220A8397B1DCDAF
    for seed in (0, 1, 12345, 2 ** 64 - 1):
        st = (ctypes.c_uint64 * 4)()
        lib.c.hs_rng_seed(st, seed)
        ref = splitmix64_state(seed)
        assert list(st) == ref
        got = [lib.c.hs_rng_next(st) for _ in range(50)]
        want = [xoshiro_next(ref) for _ in range(50)]
        assert got == want
    # uniforms are the top 53 bits times 2^-53
    st = (ctypes.c_uint64 * 4)()
    lib.c.hs_rng_seed(st, 7)
    ref = splitmix64_state(7)
    for _ in range(20):
        assert lib.c.hs_rng_uniform(st) == (xoshiro_next(ref) >> 11) * 2.0 ** -53


# ------------------------------------------------------- formulas, setters
@pytest.mark.parametrize("h", [0.0, 2.0, 10 * FT, 10.0, 30.0, 100.0, 1000 * FT, 2000.0])
def test_low_altitude_intensities_and_scales(lib, h):
    """hs_dryden_set reproduces the MIL-F-8785C low-altitude formulas (clamped to 10-1000 ft).

    Tolerance 1e-13 relative: a few roundings of pow and the ft conversion.
    """
    d = lib.new(1)
    assert lib.c.hs_dryden_set(d, h, 7.7) == HS_OK
    s, L = lib.params(d)
    s_ref, L_ref = low_altitude_ref(h, 7.7)
    np.testing.assert_allclose(s, s_ref, rtol=1e-13)
    np.testing.assert_allclose(L, L_ref, rtol=1e-13)


def test_low_altitude_anchor_values(lib):
    """Independent anchors: at 1000 ft the denominator is 1, so L_u = L_v = L_w = 1000 ft and
    sigma_u = sigma_w; at 20 ft (W20's height) L_w = 20 ft and sigma_u/sigma_w = 1/0.193460^0.4."""
    d = lib.new(1)
    lib.c.hs_dryden_set(d, 1000 * FT, 10.0)
    s, L = lib.params(d)
    np.testing.assert_allclose(L, [304.8, 304.8, 304.8], rtol=1e-13)
    np.testing.assert_allclose(s, [1.0, 1.0, 1.0], rtol=1e-13)
    lib.c.hs_dryden_set(d, 20 * FT, 10.0)
    s, L = lib.params(d)
    assert L[2] == pytest.approx(20 * FT, rel=1e-13)
    assert s[0] / s[2] == pytest.approx(0.19346 ** -0.4, rel=1e-13)
    assert L[0] == pytest.approx(20 * FT / 0.19346 ** 1.2, rel=1e-13)


def test_setters_reject_bad_arguments_and_keep_state(lib):
    d = lib.new(3)
    lib.set_params(d, [1.0, 2.0, 3.0], [10.0, 20.0, 30.0])
    before = lib.raw(d)
    assert lib.c.hs_dryden_set(d, 10.0, -1.0) == HS_EINVAL
    assert lib.c.hs_dryden_set(d, math.nan, 5.0) == HS_ENONFINITE
    assert lib.c.hs_dryden_set(d, 10.0, math.inf) == HS_ENONFINITE
    assert lib.set_params(d, [1.0, -1.0, 1.0], [1.0, 1.0, 1.0]) == HS_EINVAL
    assert lib.set_params(d, [1.0, 1.0, 1.0], [1.0, 0.0, 1.0]) == HS_EINVAL
    assert lib.set_params(d, [1.0, 1.0, math.nan], [1.0, 1.0, 1.0]) == HS_ENONFINITE
    assert lib.raw(d) == before
    assert lib.c.hs_dryden_init(None, 1) == HS_EINVAL


def test_init_is_zero_intensity(lib):
    """After init the intensity is zero: the gusts are exactly zero until a setter is called."""
    d = lib.new(5)
    g = lib.run(d, 10.0, 0.01, 100)
    assert np.all(g == 0.0)


# ------------------------------------------------ discretisation internals
def moment_mp(n, k):
    """I_n(k) = int_0^k u^n e^{-2u} du = n!/2^(n+1) (1 - e^{-2k} sum_{j<=n} (2k)^j / j!), at 50
    digits (the bracket's cancellation, ~k^(n+1), is harmless at that precision)."""
    with mpmath.workdps(50):
        k = mpmath.mpf(k)
        s = sum((2 * k) ** j / mpmath.factorial(j) for j in range(n + 1))
        return float(mpmath.factorial(n) / 2 ** (n + 1) * (1 - mpmath.exp(-2 * k) * s))


def test_step_covariance_exact(lib, tmp_path):
    """The one-step noise covariance of the second-order filter is exact on both sides of the
    series/closed-form switch (k = 0.25): the moments I_n(k) = int_0^k u^n e^{-2u} du against
    a 50-digit mpmath evaluation, and Q = 2 [[I2, I1], [I1, I0]] against the stationary identity
    Q = P - Phi P Phi^T (two derivations agree).  The static C function is reached by a harness
    that #includes turbulence.c.

    Tolerances: 1e-12 relative for the moments (the reference is exact to ~1e-25 after its
    cancellation of at most 1e-21 at k = 1e-7; the series is summed to
    1e-18 and the closed forms lose at most 1e-14 at k >= 0.25); 1e-9 for P - Phi P Phi^T, whose
    own cancellation costs eps / k^3 relative on q11 (<= 2e-7 at k = 1e-3, so it is only used
    above k = 1e-2 where that is 2e-10).
    """
    src = tmp_path / "cov.c"
    src.write_text('#include "turbulence.c"\n'
                   'void t_moments(double k, double *I) { exp_moments(k, I); }\n')
    so = build(tmp_path / "libcov.so", [src], shared=True)
    c = ctypes.CDLL(str(so))
    c.t_moments.argtypes = [ctypes.c_double, ctypes.POINTER(ctypes.c_double)]
    c.t_moments.restype = None
    for k in np.concatenate([np.logspace(-7, 1.6, 40), [0.25 - 1e-12, 0.25, 0.25 + 1e-12]]):
        I = (ctypes.c_double * 3)()
        c.t_moments(k, I)
        np.testing.assert_allclose(list(I), [moment_mp(n, k) for n in range(3)], rtol=1e-12,
                                   err_msg=f"k={k}")
        if k > 1e-2:  # cancellation makes P - Phi P Phi^T itself inaccurate below
            e = math.exp(-k)
            Phi = e * np.array([[1.0, k], [0.0, 1.0]])
            P = np.array([[0.5, 0.5], [0.5, 1.0]])
            Q = P - Phi @ P @ Phi.T
            np.testing.assert_allclose(2 * np.array([[I[2], I[1]], [I[1], I[0]]]), Q,
                                       rtol=1e-9, atol=1e-15)


# ------------------------------------------------------------- statistics
def check_stats(g, sigma, L, V, dt, lag_factors=(0.25, 0.5, 1.0, 2.0, 3.0)):
    """Mean, variance and autocorrelation of every component against the Dryden model."""
    n = len(g)
    report = {}
    for comp in range(3):
        a = V * dt / L[comp]
        rho = (lambda k, a=a, comp=comp: model_rho(comp, k, a))
        kmax = int(40 / a) + 10          # rho < e^-40 beyond
        x = g[:, comp]
        sm = se_mean(sigma[comp], rho, n, kmax)
        assert abs(x.mean()) < NSIG * sm, (comp, x.mean(), sm)
        var = x.var()
        sv = se_var(sigma[comp], rho, n, kmax)
        assert abs(var - sigma[comp] ** 2) < NSIG * sv, (comp, var, sigma[comp] ** 2, sv)
        lags = sorted({max(1, int(round(f / a))) for f in lag_factors})
        r = acf(x, lags)
        for h, rh in zip(lags, r):
            want = float(rho(h))
            se = se_acf(rho, h, n, kmax)
            assert abs(rh - want) < NSIG * se, (comp, h, rh, want, se)
        report[comp] = (var / sigma[comp] ** 2, sv / sigma[comp] ** 2, list(zip(lags, r)))
    return report


def test_variance_mean_and_autocorrelation_low_altitude(lib):
    """10 m altitude, W20 = 7.7 m/s (15 kt, light), V = 20 m/s, dt = 0.1 s, 2e6 steps.

    L_u = L_v = 67.4 m, L_w = 10 m: theta = L/V = 3.37 s and 0.5 s; T = 2e5 s gives about
    6e4 (u) and 4e5 (w) correlation times, relative standard errors of the variance of 0.58 %
    (u), 0.46 % (v), 0.18 % (w).  The autocorrelation is checked at lags of 1/4 to 3 scale
    lengths, where the v, w form (1 - x/2) e^-x crosses zero (x = 2) and goes negative
    (x = 3: -0.025), unlike the exponential (0.05): the correlation form is distinguished, and
    the lags pin L to well under 1 %.
    """
    d = lib.new(20240611)
    assert lib.c.hs_dryden_set(d, 10.0, 7.7) == HS_OK
    sigma, L = lib.params(d)
    V, dt, n = 20.0, 0.1, 2_000_000
    g = lib.run(d, V, dt, n)
    check_stats(g, sigma, L, V, dt)
    # the x = 2 zero crossing and x = 3 negative lobe of the lateral/vertical forms
    a = V * dt / L[2]
    r = acf(g[:, 2], [int(round(3 / a))])
    assert r[0] < 0.0


def test_variance_independent_of_dt(lib):
    """Same process sampled at dt = 0.02 s and dt = 1 s (a = V dt / L up to 2: a filter
    discretised by Euler or Tustin would be off by tens of percent there).  Each run has the
    specified variance and correlation at its own lags, and the two variances agree within
    4 combined standard errors.  General setter: sigma = (1.5, 1.0, 0.7) m/s, L = (30, 20, 10)
    m, V = 10 m/s (theta = 3, 2, 1 s)."""
    sigma, L, V = np.array([1.5, 1.0, 0.7]), np.array([30.0, 20.0, 10.0]), 10.0
    out = {}
    for dt, n, seed in ((0.02, 2_000_000, 11), (1.0, 400_000, 12)):
        d = lib.new(seed)
        assert lib.set_params(d, sigma, L) == HS_OK
        g = lib.run(d, V, dt, n)
        out[dt] = (g.var(axis=0), [se_var(sigma[c], lambda k, c=c: model_rho(c, k, V * dt / L[c]),
                                          n, int(40 * L[c] / (V * dt)) + 10) for c in range(3)])
        check_stats(g, sigma, L, V, dt, lag_factors=(0.5, 1.0, 2.0, 3.0))
    (v1, s1), (v2, s2) = out[0.02], out[1.0]
    for c in range(3):
        assert abs(v1[c] - v2[c]) < NSIG * math.hypot(s1[c], s2[c]), (c, v1[c], v2[c])


def test_stationary_when_airspeed_changes(lib):
    """The normalised states have a stationary covariance independent of V, so switching the
    airspeed every step between 2 and 40 m/s keeps the variance (no transient, no drift).
    Tolerance: 4 standard errors of the variance computed with the SLOWER correlation (V = 2
    m/s), which overestimates the error and so is conservative."""
    sigma, L = np.array([1.0, 1.0, 1.0]), np.array([5.0, 5.0, 2.0])
    d = lib.new(99)
    lib.set_params(d, sigma, L)
    n, dt = 1_000_000, 0.05
    Vs = np.where(np.arange(n) % 2 == 0, 2.0, 40.0)
    g = np.empty((n, 3))
    rc = lib.c.t_run_v(d, Vs.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), dt, n,
                       g.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
    assert rc == HS_OK
    for c in range(3):
        sv = se_var(1.0, lambda k, c=c: model_rho(c, k, 2.0 * dt / L[c]), n,
                    int(40 * L[c] / (2.0 * dt)) + 10)
        assert abs(g[:, c].var() - 1.0) < NSIG * sv


def test_initial_state_is_stationary(lib):
    """The first gust after init (20000 seeds) already has the stationary variance (no start-up
    transient).  Independent samples: relative standard error sqrt(2/N) = 1 %, 4 % allowed."""
    n = 20000
    out = np.empty((n, 3))
    lib.c.t_init_gusts(1000, n, 7.7, out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
    sigma, _ = low_altitude_ref(10.0, 7.7)
    np.testing.assert_allclose(out.var(axis=0), sigma ** 2, rtol=NSIG * math.sqrt(2 / n))
    assert np.all(np.abs(out.mean(axis=0)) < NSIG * sigma / math.sqrt(n))


# ----------------------------------------------------------- seeds, determinism
def test_same_seed_identical_different_seeds_uncorrelated(lib):
    """Same seed: bit-identical output.  Different seeds: different sequences whose
    cross-correlation at lag 0 is zero within 4 standard errors (sqrt(sum rho1 rho2 / N) for
    independent sequences); the three components of one vehicle are uncorrelated too."""
    sigma, L, V, dt, n = np.array([1.0, 1.0, 1.0]), np.array([20.0, 20.0, 10.0]), 10.0, 0.1, 500_000
    runs = []
    for seed in (42, 42, 43):
        d = lib.new(seed)
        lib.set_params(d, sigma, L)
        runs.append(lib.run(d, V, dt, n))
    assert np.array_equal(runs[0], runs[1])
    assert not np.any(runs[0][1:] == runs[2][1:])
    rhos = [lambda k, c=c: model_rho(c, k, V * dt / L[c]) for c in range(3)]
    kmax = int(40 * 20.0 / (V * dt)) + 10
    k = np.arange(-kmax, kmax + 1)

    def se_cross(c1, c2):
        return math.sqrt((rhos[c1](k) * rhos[c2](k)).sum() / n)

    for c in range(3):
        r = np.corrcoef(runs[0][:, c], runs[2][:, c])[0, 1]
        assert abs(r) < NSIG * se_cross(c, c), (c, r)
    for c1, c2 in ((0, 1), (0, 2), (1, 2)):
        r = np.corrcoef(runs[0][:, c1], runs[0][:, c2])[0, 1]
        assert abs(r) < NSIG * se_cross(c1, c2), (c1, c2, r)


# -------------------------------------------------------------- edge cases
def test_zero_and_tiny_airspeed_use_the_floor(lib):
    """V = 0, tiny and negative airspeeds are finite; |V| below v_min = 1 m/s steps exactly as
    V = 1 m/s, and -V as +V (bit-identical from the same state)."""
    base = lib.new(8)
    lib.set_params(base, [1.0, 1.0, 1.0], [10.0, 10.0, 5.0])
    ref = lib.run(lib.copy(base), 1.0, 0.01, 1000)
    for V in (0.0, 1e-300, 0.5, -0.5):
        g = lib.run(lib.copy(base), V, 0.01, 1000)
        assert np.array_equal(g, ref), V
    assert np.array_equal(lib.run(lib.copy(base), -7.0, 0.01, 1000),
                          lib.run(lib.copy(base), 7.0, 0.01, 1000))


def test_huge_dt_gives_independent_stationary_samples(lib):
    """dt = 1e6 s, 1e300 s and +Inf: finite, and successive samples are independent draws with
    the stationary variance (20000 samples: 4 sqrt(2/N) = 4 % on the variance, 4/sqrt(N) = 0.028
    on the lag-1 correlation).  The state stays finite."""
    for dt in (1e6, 1e300, math.inf):
        d = lib.new(5)
        lib.set_params(d, [2.0, 1.0, 0.5], [10.0, 10.0, 5.0])
        g = lib.run(d, 10.0, dt, 20000)
        assert np.all(np.isfinite(g))
        np.testing.assert_allclose(g.var(axis=0), [4.0, 1.0, 0.25], rtol=NSIG * math.sqrt(2 / 20000))
        for c in range(3):
            assert abs(acf(g[:, c], [1])[0]) < NSIG / math.sqrt(20000)


def test_dt_zero_and_bad_arguments(lib):
    """dt = 0 returns the current gust without advancing; dt < 0, NaN dt, non-finite airspeed
    are rejected with the state unchanged and the output not written."""
    d = lib.new(77)
    lib.set_params(d, [1.0, 1.0, 1.0], [10.0, 10.0, 5.0])
    rc, g1 = lib.step(d, 5.0, 0.1)
    before = lib.raw(d)
    rc, g0 = lib.step(d, 5.0, 0.0)
    assert rc == HS_OK and np.array_equal(g0, g1) and lib.raw(d) == before
    for V, dt, want in ((5.0, -0.1, HS_EINVAL), (5.0, math.nan, HS_ENONFINITE),
                        (math.nan, 0.1, HS_ENONFINITE), (math.inf, 0.1, HS_ENONFINITE)):
        rc, g = lib.step(d, V, dt)
        assert rc == want
        assert np.all(g == 7.0)          # not written
        assert lib.raw(d) == before
    assert lib.c.hs_dryden_step(None, 1.0, 0.1, (ctypes.c_double * 3)()) == HS_EINVAL


def test_to_earth_rotation(lib):
    """Turbulence axes -> F_E: chi = 0 is the identity, chi = 90 deg (track east) maps u_g to
    east and v_g (to the right of the track) to south; w_g is unchanged (down)."""
    g = (ctypes.c_double * 3)(1.0, 2.0, 3.0)
    out = (ctypes.c_double * 3)()
    lib.c.hs_dryden_to_earth(g, 0.0, out)
    np.testing.assert_allclose(list(out), [1.0, 2.0, 3.0], atol=1e-15)
    lib.c.hs_dryden_to_earth(g, math.pi / 2, out)
    np.testing.assert_allclose(list(out), [-2.0, 1.0, 3.0], atol=1e-15)


def test_step_earth_many_equals_each_generator_stepped_alone():
    """The vector environments' gust update advances n generators at once: each
    row must be what that generator's own step_earth gives (bit for bit: the
    single-generator method is the same function for one row), including a
    vehicle at rest relative to the air (heading of the relative wind 0)."""
    import helisim as hs
    from helisim.turbulence import step_earth_many

    rng = np.random.default_rng(3)
    V = rng.normal(0.0, 8.0, size=(6, 3))
    V[2] = 0.0
    V[4, :2] = 0.0
    many = [hs.Dryden(100 + i, altitude=20.0, W20=6.0) for i in range(6)]
    alone = [hs.Dryden(100 + i, altitude=20.0, W20=6.0) for i in range(6)]
    for _ in range(5):
        g = step_earth_many(many, V, 0.02)
        assert g.shape == (6, 3)
        for i in range(6):
            np.testing.assert_array_equal(g[i], alone[i].step_earth(V[i], 0.02))
    with pytest.raises(ValueError, match="v_rel_E must have shape"):
        step_earth_many(many, V[:5], 0.02)
    with pytest.raises(ValueError, match="v_rel_E must be finite"):
        step_earth_many(many[:1], [[np.nan, 0.0, 0.0]], 0.02)
    with pytest.raises(ValueError, match="dt"):
        step_earth_many(many[:1], [[1.0, 0.0, 0.0]], float("nan"))
