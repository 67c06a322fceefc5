"""Tests of the Bailey-type tail rotor, csrc/tail_rotor.c (paper Section 4, Eqs. 74-80).

csrc/tail_rotor.c is compiled with params.c (for hs_params_trex and the
parameter introspection table), linalg.c and status.c into a shared library
with the project's strict flags (tests/cbuild.py), together with a small
vectorising harness written here, and called through ctypes.  The parameter
struct is never mirrored: it is filled by hs_params_trex() in a buffer of
sizeof(hs_params_t) bytes (reported by the harness) and single fields are
changed at the offsets that hs_param_info() publishes.

Notation (tail_rotor.h): c = a sigma / 2, t1 = B^2/2 + mu^2/4, t2 = B^3/3 +
B mu^2/2 (paper Eq. 75), A = rho pi Omega_TR^2 R^4 (T = C_T A), lambda_TR =
lambda_dw - mu_z (Eq. 77).

Tolerances:
  * closed forms evaluated with a handful of operations, compared with the
    C result: 1e-12 relative (O(1) quantities, ~1e-16 rounding per step;
    the inflow solve stops at |F(lambda) - lambda| <= 1e-10 but in hover it
    starts at the exact root, so it adds nothing there).
  * quantities that depend on the converged inflow away from hover: bounded
    from the solver's stopping rule, as derived where used.
"""
from __future__ import annotations

import ctypes
import math
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

TESTS = Path(__file__).resolve().parent
if str(TESTS) not in sys.path:
    sys.path.insert(0, str(TESTS))

from cbuild import CSRC, build  # noqa: E402

DEG = math.pi / 180.0
HS_OK, HS_EINVAL, HS_EPARAM, HS_ENONFINITE, HS_ENOCONV = 0, 1, 2, 3, 5
TOL = 1.0e-10          # HS_TR_TOL
MAX_ITER = 50          # HS_TR_MAX_ITER

HARNESS = r"""
#include <stddef.h>
#include <stdlib.h>
#include "inflow.h"
#include "tail_rotor.h"
size_t t_params_size(void) { return sizeof(hs_params_t); }
/* one row of NOUT doubles per case */
#define NOUT 18
void t_batch(const hs_params_t *p, long n, const double *Om, const double *V,
             const double *w, const double *th, int max_iter, double tol, double *o)
{
    for (long i = 0; i < n; ++i) {
        hs_tail_rotor_out_t r;
        int st = (max_iter > 0)
            ? hs_tail_rotor_ex(p, Om[i], V + 3 * i, w + 3 * i, th[i], max_iter, tol, &r)
            : hs_tail_rotor(p, Om[i], V + 3 * i, w + 3 * i, th[i], &r);
        double *q = o + NOUT * i;
        for (int k = 0; k < 3; ++k) { q[k] = r.F_b[k]; q[3 + k] = r.M_b[k]; }
        q[6] = r.thrust; q[7] = r.torque; q[8] = r.power; q[9] = r.lambda_dw;
        q[10] = r.lambda_TR; q[11] = r.mu_xy; q[12] = r.mu_z; q[13] = r.Omega_TR;
        q[14] = r.theta_eff; q[15] = r.iterations; q[16] = r.converged; q[17] = st;
    }
}
/* the same cases through the lanes' steps (tail_rotor.h), HS_TR_LANES cases
 * a call: begin, the starts of all of them (HS_TR_START_LANES at a time),
 * each lane's solve, end; no_start: the starts left out, each solve ended as
 * it is (HS_EINVAL) */
void t_batch_steps(const hs_params_t *p, long n, const double *Om, const double *V,
                   const double *w, const double *th, int no_start, double *o)
{
    static hs_tr_lanes_t T;
    const int p_checked = hs_tail_rotor_params_check(p) == HS_OK;   /* as the batch does */
    for (long i0 = 0; i0 < n; i0 += HS_TR_LANES) {
        const int nl = (int)(n - i0 < HS_TR_LANES ? n - i0 : HS_TR_LANES);
        double Vr[3 * HS_TR_LANES], wr[3 * HS_TR_LANES];   /* component rows, as the batch's */
        hs_tail_rotor_out_t r[HS_TR_LANES];
        for (int l = 0; l < nl; ++l)
            for (int k = 0; k < 3; ++k) {
                Vr[k * HS_TR_LANES + l] = V[3 * (i0 + l) + k];
                wr[k * HS_TR_LANES + l] = w[3 * (i0 + l) + k];
            }
        hs_tail_rotor_lanes_begin(p, p_checked, nl, Om + i0, Vr, wr, HS_TR_LANES, th + i0,
                                  HS_TR_MAX_ITER, HS_TR_TOL, &T, r);
        if (!no_start) hs_tail_rotor_lanes_starts(&T);
        for (int l = 0; l < nl; ++l)
            while (T.pending[l])
                hs_tail_rotor_lanes_advance(&T, l, hs_inflow_lambda_emp(T.mu_xy[l], -T.mu_z[l], T.C_req[l]));
        hs_tail_rotor_lanes_end(&T, r);
        for (int l = 0; l < nl; ++l) {
            double *q = o + NOUT * (i0 + l);
            for (int k = 0; k < 3; ++k) { q[k] = r[l].F_b[k]; q[3 + k] = r[l].M_b[k]; }
            q[6] = r[l].thrust; q[7] = r[l].torque; q[8] = r[l].power; q[9] = r[l].lambda_dw;
            q[10] = r[l].lambda_TR; q[11] = r[l].mu_xy; q[12] = r[l].mu_z; q[13] = r[l].Omega_TR;
            q[14] = r[l].theta_eff; q[15] = r[l].iterations; q[16] = r[l].converged;
            q[17] = T.status[l];
        }
    }
}
"""
NOUT = 18
COLS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz", "thrust", "torque", "power", "lambda_dw",
        "lambda_TR", "mu_xy", "mu_z", "Omega_TR", "theta_eff", "iterations", "converged",
        "status")


class ParamInfo(ctypes.Structure):
    """hs_param_info_t of the public header (the introspection record, not hs_params_t)."""
    _fields_ = [("name", ctypes.c_char_p), ("unit", ctypes.c_char_p),
                ("group", ctypes.c_char_p), ("doc", ctypes.c_char_p),
                ("kind", ctypes.c_int), ("offset", ctypes.c_size_t)]


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    d = tmp_path_factory.mktemp("tail_rotor")
    h = d / "harness.c"
    h.write_text(HARNESS)
    so = build(d / "libtr.so",
               [CSRC / "tail_rotor.c", CSRC / "inflow.c", CSRC / "params.c", CSRC / "linalg.c",
                CSRC / "status.c", h],
               shared=True)
    L = ctypes.CDLL(str(so))
    L.t_params_size.restype = ctypes.c_size_t
    L.hs_param_count.restype = ctypes.c_int
    L.hs_param_info.restype = ctypes.POINTER(ParamInfo)
    L.hs_param_info.argtypes = [ctypes.c_int]
    L.hs_params_trex.argtypes = [ctypes.c_void_p]
    dp = ctypes.POINTER(ctypes.c_double)
    L.t_batch.argtypes = [ctypes.c_void_p, ctypes.c_long, dp, dp, dp, dp, ctypes.c_int,
                          ctypes.c_double, dp]
    L.t_batch.restype = None
    L.t_batch_steps.argtypes = [ctypes.c_void_p, ctypes.c_long, dp, dp, dp, dp, ctypes.c_int, dp]
    L.t_batch_steps.restype = None
    L.hs_tail_rotor.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_void_p,
                                ctypes.c_void_p, ctypes.c_double, ctypes.c_void_p]
    L.hs_tail_rotor.restype = ctypes.c_int
    L.hs_inflow_lambda_emp.restype = ctypes.c_double
    L.hs_inflow_lambda_emp.argtypes = [ctypes.c_double] * 3
    L.hs_inflow_johnson.restype = ctypes.c_double
    L.hs_inflow_johnson.argtypes = [ctypes.c_double] * 2
    return L


class Params:
    """hs_params_t as an opaque buffer: T-REX defaults, fields set by name via hs_param_info."""

    def __init__(self, lib, **kw):
        self.lib = lib
        self.buf = ctypes.create_string_buffer(lib.t_params_size())
        assert lib.hs_params_trex(self.buf) == HS_OK
        self.info = {}
        for i in range(lib.hs_param_count()):
            rec = lib.hs_param_info(i).contents
            self.info[rec.name.decode()] = (rec.kind, rec.offset)
        for k, v in kw.items():
            self[k] = v

    def __getitem__(self, name):
        kind, off = self.info[name]
        return struct.unpack_from("i" if kind == 1 else "d", self.buf, off)[0]

    def __setitem__(self, name, value):
        kind, off = self.info[name]
        if kind == 1:
            struct.pack_into("i", self.buf, off, int(value))
        else:
            struct.pack_into("d", self.buf, off, float(value))


def run(lib, P, V, w=None, theta=0.1, Om=None, max_iter=0, tol=TOL):
    """Vectorised hs_tail_rotor; returns a dict of column arrays (shape (n,))."""
    V = np.atleast_2d(np.asarray(V, float))
    n = V.shape[0]
    w = np.zeros((n, 3)) if w is None else np.broadcast_to(np.asarray(w, float), (n, 3)).copy()
    th = np.broadcast_to(np.asarray(theta, float), (n,)).copy()
    Om = np.broadcast_to(np.asarray(P["Omega_nom"] if Om is None else Om, float), (n,)).copy()
    V = np.ascontiguousarray(V)
    out = np.zeros((n, NOUT))
    dp = ctypes.POINTER(ctypes.c_double)
    lib.t_batch(P.buf, n, Om.ctypes.data_as(dp), V.ctypes.data_as(dp), w.ctypes.data_as(dp),
                th.ctypes.data_as(dp), max_iter, tol, out.ctypes.data_as(dp))
    return {k: out[:, i] for i, k in enumerate(COLS)}


def consts(P, Om=None):
    """c = a sigma / 2, B, A = rho pi Omega_TR^2 R^4, Omega_TR, sigma from the parameters."""
    Om = P["Omega_nom"] if Om is None else Om
    OmTR = Om * P["Omega_TR_nom"] / P["Omega_nom"]
    R = P["R_TR"]
    sigma = P["N_b_TR"] * P["c_TR"] / (math.pi * R)
    A = P["rho"] * math.pi * OmTR ** 2 * R ** 4
    return dict(c=0.5 * P["cl_alpha_TR"] * sigma, B=P["B_TR"], A=A, Om=OmTR, R=R, sigma=sigma)


# ================================================================== hover
@pytest.mark.parametrize("over", [{}, {"B_TR": 1.0}, {"N_b_TR": 3, "c_TR": 0.025},
                                  {"cl_alpha_TR": 6.28, "CD_TR": 0.012}])
@pytest.mark.parametrize("theta_deg", [2.0, 8.0, 15.0, 20.0])
def test_hover_matches_momentum_theory(lib, over, theta_deg):
    P = Params(lib, **over)
    k = consts(P)
    th = theta_deg * DEG
    r = run(lib, P, [0.0, 0.0, 0.0], theta=th)
    assert r["status"][0] == HS_OK and r["converged"][0] == 1
    c, B = k["c"], k["B"]
    t1, t2 = B * B / 2, B ** 3 / 3
    # C_T = c (theta t2 - lambda t1) and C_T = 2 lambda^2 (lambda = C_T / (2 lambda)):
    # 2 lam^2 + c t1 lam - c theta t2 = 0
    lam = (-c * t1 + math.sqrt((c * t1) ** 2 + 8 * c * th * t2)) / 4
    CT = 2 * lam * lam
    assert r["lambda_dw"][0] == pytest.approx(lam, rel=1e-12)
    assert r["lambda_TR"][0] == pytest.approx(lam, rel=1e-12)      # no axial flow
    assert r["lambda_dw"][0] == pytest.approx(math.sqrt(CT / 2), rel=1e-12)
    T = CT * k["A"]
    assert r["thrust"][0] == pytest.approx(T, rel=1e-12)
    # power: ideal induced power T^1.5 / sqrt(2 rho pi R^2) + profile sigma CD/8 rho pi Omega^3 R^5
    R = k["R"]
    P_ind = T ** 1.5 / math.sqrt(2 * P["rho"] * math.pi * R * R)
    P_0 = k["sigma"] * P["CD_TR"] / 8 * P["rho"] * math.pi * k["Om"] ** 3 * R ** 5
    assert r["power"][0] == pytest.approx(P_ind + P_0, rel=1e-12)
    assert r["torque"][0] * k["Om"] == pytest.approx(r["power"][0], rel=1e-15)


def test_hover_thrust_size_is_plausible(lib):
    """The anti-torque thrust of the T-REX (about 3 N: main-rotor torque ~3 N m over the
    1.015 m arm) needs a few degrees of pitch: checks units and scale, not a formula."""
    P = Params(lib)
    r = run(lib, P, np.zeros((2, 3)), theta=np.array([5.0, 10.0]) * DEG)
    assert 1.0 < r["thrust"][0] < 10.0 and r["thrust"][1] > r["thrust"][0]


# ===================================================== paper form vs Bailey
def test_paper_t1_t2_form_agrees_with_bailey_ct(lib):
    """MODEL_NOTES' Bailey C_T (zero twist) vs the paper's t1/t2 form (Eq. 75).

    In axial flow (mu_xy = 0) the two are the same function of (theta, lambda):
    the converged C_T (from momentum, Eq. 79) must equal
    (a sigma/2)(theta B^3/3 - lambda B^2/2) for every pitch and axial speed.
    With in-plane flow they differ by exactly (a sigma/2) lambda mu^2/4 -- the
    paper prints t1 = B^2/2 + mu^2/4 while the blade-element integral of Bailey's
    model (MODEL_NOTES) has B^2/2 -- and the implementation follows the paper.
    Tolerance: the two C_T differ by (2V + c t1) |F(lam) - lam| <= ~1.5 x 3e-10
    at the stopping rule (2V + c t1 < 1.5 here); 1e-9 absolute (C_T ~ 1e-2)."""
    P = Params(lib)
    k = consts(P)
    c, B, tip = k["c"], k["B"], k["Om"] * k["R"]
    th = np.repeat(np.linspace(-20, 20, 21) * DEG, 21)
    muz = np.tile(np.linspace(-0.5, 0.5, 21), 21)
    # hub velocity along y that gives mu_z (Gamma = -1: mu_z = +V_y / tip)
    G = P["Gamma"]
    V = np.zeros((th.size, 3))
    V[:, 1] = -G * muz * tip
    r = run(lib, P, V, theta=th)
    assert np.all(r["converged"] == 1)
    np.testing.assert_allclose(r["mu_z"], muz, rtol=0, atol=1e-15)
    lamTR = r["lambda_TR"]
    CT = r["thrust"] / k["A"]
    CT_bailey = c * (th * B ** 3 / 3 - lamTR * B * B / 2)
    np.testing.assert_allclose(CT, CT_bailey, rtol=0, atol=1e-9)

    # in-plane flow: the paper's form holds, Bailey's differs by c lambda mu^2 / 4
    mu = 0.3
    V2 = V.copy()
    V2[:, 0] = mu * tip
    r2 = run(lib, P, V2, theta=th)
    assert np.all(r2["converged"] == 1)
    lam2 = r2["lambda_TR"]
    CT2 = r2["thrust"] / k["A"]
    t1, t2 = B * B / 2 + mu * mu / 4, B ** 3 / 3 + B * mu * mu / 2
    np.testing.assert_allclose(CT2, c * (th * t2 - lam2 * t1), rtol=0, atol=1e-9)
    CT2_bailey = c * (th * t2 - lam2 * B * B / 2)
    np.testing.assert_allclose(CT2_bailey - CT2, c * lam2 * mu * mu / 4, rtol=0, atol=1e-9)


# ============================================================ dense grid
def _grid_cases(P):
    k = consts(P)
    tip = k["Om"] * k["R"]
    mus = np.linspace(0.0, 0.5, 26)
    ths = np.linspace(-20, 20, 41) * DEG
    Vs, T = [], []
    for axis in range(3):
        for sgn in (1.0, -1.0):
            for m in mus:
                v = np.zeros(3)
                v[axis] = sgn * m * tip
                for t in ths:
                    Vs.append(v)
                    T.append(t)
    # oblique: every combination of (mu_x, mu_y, mu_z), axial both ways
    g = np.linspace(-0.5, 0.5, 11)
    for mx in g:
        for my in np.linspace(-0.5, 0.5, 21):
            for mz in g:
                for t in np.linspace(-20, 20, 9) * DEG:
                    Vs.append(np.array([mx, my, mz]) * tip)
                    T.append(t)
    return np.array(Vs), np.array(T)


@pytest.mark.parametrize("gamma", [-1, 1])
def test_dense_grid_converges_and_is_finite(lib, gamma):
    """mu in 0..0.5 along x, y (axial, both senses: reverse flow included), z and
    obliquely; pitch -20..20 deg.  Every case converges (no NaN ever), within
    the iteration limit; the thrust satisfies the blade-element equation (paper
    form) exactly, and the induced inflow is Johnson's law lambda_i(C_T)
    (hs_inflow_lambda_emp, climb velocity -mu_z) to the solver's tolerance:
    the last iterate C has |C - C_BE| <= tol c t1 max(1, mu_tot) ~ 1e-11, so
    lambda_dw = lambda_i(C) differs from lambda_i(C_out) by lambda_i' x 1e-11,
    lambda_i' = dlambda/dC_T <= 1 / (4 lambda_h) (hover, the steepest case)
    ~ 1e3 for the smallest thrusts on the grid: 1e-8 absolute."""
    P = Params(lib, Gamma=gamma)
    k = consts(P)
    V, th = _grid_cases(P)
    r = run(lib, P, V, theta=th)
    for key in COLS:
        assert np.all(np.isfinite(r[key])), key
    bad = np.nonzero((r["converged"] != 1) | (r["status"] != HS_OK))[0]
    assert bad.size == 0, f"{bad.size} cases not converged, e.g. V={V[bad[0]]}, th={th[bad[0]]}"
    assert r["iterations"].max() <= MAX_ITER
    mu2 = r["mu_xy"] ** 2
    B, c = k["B"], k["c"]
    t1, t2 = B * B / 2 + mu2 / 4, B ** 3 / 3 + B * mu2 / 2
    lam, lamTR = r["lambda_dw"], r["lambda_TR"]
    C_be = c * (th * t2 - lamTR * t1)
    CT = r["thrust"] / k["A"]
    np.testing.assert_allclose(CT, C_be, rtol=1e-13, atol=1e-16)
    lam_j = np.array([lib.hs_inflow_lambda_emp(m, -mz, C)
                      for m, mz, C in zip(r["mu_xy"], r["mu_z"], CT)])
    assert np.max(np.abs(lam - lam_j)) <= 1e-8
    # reverse axial flow actually occurs on the grid (windmill states)
    assert np.any(lamTR < -0.05)
    # the solver is efficient: outside the vortex-ring state the momentum-theory
    # start is Johnson's root to the tolerance (one evaluation; measured: 95.8 % of
    # the grid, mean 1.22, at most 13)
    assert np.median(r["iterations"]) == 1 and np.mean(r["iterations"]) < 1.5


def test_steps_with_the_starts_together_equal_the_single_call_bit_for_bit(lib):
    """The batch's path (tail_rotor.h): hs_tail_rotor_lanes_begin for 32 cases a
    call, the momentum-theory starts of all of them in one
    hs_tail_rotor_lanes_starts call (16 lanes at a time, their Newton steps
    together, each lane stopping where the one-case loop stops), then each
    lane's solve: the same bits as hs_tail_rotor case by case (one lane), on the
    grid's first 4000 cases (hover, reverse and oblique flow, the vortex-ring
    state), with yaw rates and a stopped rotor mixed in.  A solve whose start
    was never given ends in HS_EINVAL, not in a silent result."""
    P = Params(lib)
    V, th = _grid_cases(P)
    V, th = np.ascontiguousarray(V[:4000]), np.ascontiguousarray(th[:4000])
    n = V.shape[0]
    rng = np.random.default_rng(7)
    w = np.ascontiguousarray(rng.uniform(-3.0, 3.0, (n, 3)))
    Om = np.full(n, P["Omega_nom"])
    Om[::97] = 0.0   # stopped rotor: no solve (final after begin)
    one = run(lib, P, V, w=w, theta=th, Om=Om)
    dp = ctypes.POINTER(ctypes.c_double)
    for no_start in (0, 1):
        out = np.zeros((n, NOUT))
        lib.t_batch_steps(P.buf, n, Om.ctypes.data_as(dp), V.ctypes.data_as(dp),
                          w.ctypes.data_as(dp), th.ctypes.data_as(dp), no_start,
                          out.ctypes.data_as(dp))
        if no_start == 0:
            for i, k in enumerate(COLS):
                assert one[k].tobytes() == out[:, i].tobytes(), k
        else:
            solved = (Om > 0.0) & (out[:, COLS.index("status")] != HS_OK)
            assert np.all(out[Om > 0.0, COLS.index("status")] == HS_EINVAL)
            assert solved.sum() == (Om > 0.0).sum()
            assert np.all(out[Om == 0.0, COLS.index("status")] == HS_OK)


def test_momentum_theory_in_the_normal_working_state(lib):
    """Where Johnson's model is momentum theory (hub moving with its thrust, and
    in-plane flow above Vx = 0.95 v_h), the thrust satisfies the paper's
    Eq. 79, C_T = 2 lambda_dw sqrt(mu_xy^2 + lambda_TR^2), to the solver's
    tolerance (1e-9 on C_T ~ 1e-2, as the grid test)."""
    P = Params(lib)
    k = consts(P)
    tip = k["Om"] * k["R"]
    muz = np.repeat(np.linspace(-0.15, 0.0, 26), 9)
    th = np.tile(np.linspace(2, 20, 9) * DEG, 26)
    V = np.zeros((th.size, 3))
    V[:, 1] = -P["Gamma"] * muz * tip
    V[:, 0] = 0.05 * tip
    r = run(lib, P, V, theta=th)
    assert np.all(r["converged"] == 1)
    pos = r["thrust"] > 0        # negative thrust in fast "climb" is the mirror: a descent
    assert pos.sum() > 100
    C_mom = 2 * r["lambda_dw"] * np.sqrt(r["mu_xy"] ** 2 + r["lambda_TR"] ** 2)
    np.testing.assert_allclose(r["thrust"][pos] / k["A"], C_mom[pos], rtol=0, atol=1e-9)


def test_reverse_axial_flow_windmill(lib):
    """Hub moving fast against the thrust direction (mu_z = 0.3 >> lambda_h ~ 0.05):
    the flow through the disk reverses (lambda_TR < 0) and the induced power is
    negative (the free stream drives the rotor)."""
    P = Params(lib)
    k = consts(P)
    tip = k["Om"] * k["R"]
    V = [0.0, -P["Gamma"] * 0.3 * tip, 0.0]
    r = run(lib, P, V, theta=5 * DEG)
    assert r["converged"][0] == 1 and r["mu_z"][0] == pytest.approx(0.3, rel=1e-14)
    assert r["lambda_TR"][0] < 0 and r["thrust"][0] > 0
    P0 = k["sigma"] * P["CD_TR"] / 8 * k["A"] * k["R"] * k["Om"]
    assert r["power"][0] < P0            # induced part negative


# ===================================================== signs, CW rotor
@pytest.mark.parametrize("gamma", [-1, 1])
def test_thrust_and_yaw_sign(lib, gamma):
    """F = (0, Gamma T, 0) (Eq. 78).  The main rotor spins about -Gamma z_b
    (main_rotor.c), so its aerodynamic torque gives the body a yaw moment of sign
    Gamma; theta_TR > 0 must give a tail-rotor yaw moment of the opposite sign
    (x_TR < 0).  For the CW T-REX (Gamma = -1) the thrust points to port."""
    P = Params(lib, Gamma=gamma)
    r = run(lib, P, np.zeros((2, 3)), theta=np.array([8.0, -8.0]) * DEG)
    assert np.all(r["converged"] == 1)
    assert r["thrust"][0] > 0 and r["thrust"][1] < 0
    assert np.sign(r["Fy"][0]) == gamma
    assert r["Fx"][0] == 0 and r["Fz"][0] == 0
    N_MR_sign = gamma
    assert np.sign(r["Mz"][0]) == -N_MR_sign
    assert np.sign(r["Mz"][1]) == N_MR_sign
    if gamma == -1:
        assert r["Fy"][0] < 0                 # port, as the paper states (Section 7.1)


@pytest.mark.parametrize("gamma", [-1, 1])
def test_yaw_moment_opposes_main_rotor_torque_of_the_model(lib, gamma):
    """The same check against the main rotor as implemented: hs_loads' aerodynamic
    hub moment M_MR_aero_hub z (hover, collective 0.1 rad) and the tail-rotor yaw
    moment at theta_TR = 8 deg have opposite signs."""
    import helisim as hs

    h = hs.Helicopter(hs.Params.trex(Gamma=gamma))
    x = np.zeros(h.nx)
    x[h.state_names.index("Omega")] = 141.37          # Omega_nom of Table 1
    L = h.loads(x, np.array([0.1, 0.0, 0.0, 0.0]))
    Nz = float(np.asarray(L["M_MR_aero_hub"])[2])
    assert np.sign(Nz) == gamma
    P = Params(lib, Gamma=gamma)
    r = run(lib, P, [0.0, 0.0, 0.0], theta=8 * DEG)
    assert np.sign(r["Mz"][0]) == -np.sign(Nz)


# ======================================================= geared speed
def test_geared_speed(lib):
    """Omega_TR = Omega_MR Omega_TR_nom / Omega_nom.  In hover C_T does not depend
    on the speed, so halving Omega_MR divides the thrust by exactly 4 and the
    power by 8 (1e-12: same inflow to rounding, the start is the exact root)."""
    P = Params(lib)
    Om = P["Omega_nom"]
    r = run(lib, P, np.zeros((2, 3)), theta=10 * DEG, Om=np.array([Om, Om / 2]))
    np.testing.assert_allclose(r["Omega_TR"], np.array([1, 0.5]) * P["Omega_TR_nom"],
                               rtol=1e-15)
    assert r["thrust"][1] / r["thrust"][0] == pytest.approx(0.25, rel=1e-12)
    assert r["power"][1] / r["power"][0] == pytest.approx(0.125, rel=1e-12)
    # a slower rotor in the same free stream sees larger advance ratios
    tip = P["Omega_TR_nom"] * P["R_TR"]
    r2 = run(lib, P, [[10.0, 0, 0]] * 2, theta=10 * DEG, Om=np.array([Om, Om / 2]))
    assert r2["mu_xy"][1] == pytest.approx(2 * r2["mu_xy"][0], rel=1e-14)
    assert r2["mu_xy"][0] == pytest.approx(10.0 / tip, rel=1e-14)


# ================================================= moments and kinematics
def test_moment_is_r_cross_F_plus_torque(lib):
    """M = r_TR x F + (0, Q, 0) (Eq. 80, y_TR included: F is along y so it drops out),
    power = Q Omega_TR; exact up to rounding (1e-13 of the largest term)."""
    P = Params(lib)
    rng = np.random.default_rng(1)
    V = rng.uniform(-25, 25, (200, 3))
    w = rng.uniform(-3, 3, (200, 3))
    th = rng.uniform(-20, 20, 200) * DEG
    r = run(lib, P, V, w=w, theta=th)
    assert np.all(r["converged"] == 1)
    rTR = np.array([P["x_TR"], P["y_TR"], P["z_TR"]])
    F = np.stack([r["Fx"], r["Fy"], r["Fz"]], axis=1)
    M = np.stack([r["Mx"], r["My"], r["Mz"]], axis=1)
    M_ref = np.cross(rTR, F)
    M_ref[:, 1] += r["torque"]
    scale = np.abs(M_ref).max(axis=1, keepdims=True) + np.abs(r["torque"])[:, None]
    assert np.all(np.abs(M - M_ref) <= 1e-13 * scale)
    np.testing.assert_array_equal(F[:, 0], 0.0)
    np.testing.assert_array_equal(F[:, 2], 0.0)
    np.testing.assert_allclose(F[:, 1], P["Gamma"] * r["thrust"], rtol=0, atol=0)
    np.testing.assert_allclose(r["power"], r["torque"] * r["Omega_TR"], rtol=1e-15)


def test_torque_formula(lib):
    """Q = [lambda_TR c (theta B^3/3 - lambda_TR B^2/2) + sigma CD/8 (1 + 4.6 mu^2)] A R
    (MODEL_NOTES' Bailey induced torque with zero twist; Eq. 80 profile term);
    the inputs to it are the C outputs, so only rounding separates them (1e-12)."""
    P = Params(lib)
    k = consts(P)
    tip = k["Om"] * k["R"]
    V = np.array([[0.2, 0.0, 0.0], [0.1, -0.05, 0.1], [0.0, 0.1, 0.0], [0.35, 0.2, -0.1]]) * tip
    th = np.array([6.0, 12.0, -4.0, 18.0]) * DEG
    r = run(lib, P, V, theta=th)
    lamTR, mu2, B = r["lambda_TR"], r["mu_xy"] ** 2, k["B"]
    CQ = lamTR * k["c"] * (th * B ** 3 / 3 - lamTR * B * B / 2) \
        + k["sigma"] * P["CD_TR"] / 8 * (1 + 4.6 * mu2)
    np.testing.assert_allclose(r["torque"], CQ * k["A"] * k["R"], rtol=1e-12)


def test_body_rates_enter_as_hub_velocity(lib):
    """Loads at (V, omega) equal those at (V + omega x r_TR, 0), bit for bit up to
    the order of additions (1e-14); yaw rate damps (dN/dr < 0) for both rotation
    directions."""
    P = Params(lib)
    rTR = np.array([P["x_TR"], P["y_TR"], P["z_TR"]])
    rng = np.random.default_rng(7)
    V = rng.uniform(-15, 15, (50, 3))
    w = rng.uniform(-4, 4, (50, 3))
    th = rng.uniform(-15, 15, 50) * DEG
    a = run(lib, P, V, w=w, theta=th)
    b = run(lib, P, V + np.cross(w, rTR), theta=th)
    for key in ("thrust", "torque", "Fy", "lambda_dw"):
        np.testing.assert_allclose(a[key], b[key], rtol=1e-12, atol=1e-14)
    for gamma in (-1, 1):
        Pg = Params(lib, Gamma=gamma)
        rr = np.array([-0.5, 0.0, 0.5])
        res = run(lib, Pg, np.zeros((3, 3)), w=np.c_[0 * rr, 0 * rr, rr],
                  theta=8 * DEG)
        assert res["Mz"][0] > res["Mz"][1] > res["Mz"][2]


def test_pitch_bias_and_pitch_flap_coupling(lib):
    """theta_bias adds to the pitch (Eq. 74).  With delta3 and dbeta0/dT the
    converged thrust satisfies the blade-element equation at the effective pitch
    theta~ = theta + bias - T dbeta0/dT tan(delta3), and the coupling (positive
    delta3) reduces the thrust.  Tolerances as in the dense-grid test (1e-9 on C_T)."""
    base = Params(lib)
    k = consts(base)
    tip = k["Om"] * k["R"]
    V = np.array([[0.0, 0.0, 0.0], [0.2 * tip, 0.0, 0.0], [0.1 * tip, 0.05 * tip, 0.0]])
    ref = run(lib, base, V, theta=7 * DEG)
    biased = run(lib, Params(lib, theta_bias_TR=2 * DEG), V, theta=5 * DEG)
    np.testing.assert_allclose(biased["thrust"], ref["thrust"], rtol=1e-12)
    kc = 0.01 * math.tan(30 * DEG)
    cp = Params(lib, delta3_TR=30 * DEG, dbeta0_dT_TR=0.01)
    r = run(lib, cp, V, theta=7 * DEG)
    assert np.all(r["converged"] == 1)
    np.testing.assert_allclose(r["theta_eff"], 7 * DEG - kc * r["thrust"], rtol=1e-14)
    assert np.all(r["thrust"] < ref["thrust"]) and np.all(r["thrust"] > 0)
    mu2, B = r["mu_xy"] ** 2, k["B"]
    t1, t2 = B * B / 2 + mu2 / 4, B ** 3 / 3 + B * mu2 / 2
    CT = r["thrust"] / k["A"]
    np.testing.assert_allclose(CT, k["c"] * (r["theta_eff"] * t2 - r["lambda_TR"] * t1),
                               rtol=0, atol=1e-9)


def test_blockage_constants_are_unused(lib):
    """b_t1 and v_bl (Table 1) are documented as unused (paper Section 4.1,
    assumption 2: fin blockage neglected).  This fails if they start to act."""
    V = np.array([[0.0, 0, 0], [5.0, 0, 0], [25.0, 3.0, -2.0]])
    a = run(lib, Params(lib), V, theta=8 * DEG)
    b = run(lib, Params(lib, b_t1=0.5, v_bl=3.0), V, theta=8 * DEG)
    for key in COLS:
        np.testing.assert_array_equal(a[key], b[key])


# ========================================================= edge cases
def test_nonconvergence_is_flagged_and_finite(lib):
    """With an iteration limit of 1 in the tail rotor's vortex-ring state (the hub
    moving against its thrust at 0.03 tip speeds, where Johnson's inflow departs
    from the momentum-theory start of the solve) the tolerance cannot be met:
    HS_ENOCONV, converged = 0, and finite loads computed from the last iterate
    (consistent with it: the blade-element thrust at lambda_dw, to rounding)."""
    P = Params(lib)
    k = consts(P)
    tip = k["Om"] * k["R"]
    V = [[0.0, 0.03 * tip, 0.0]]
    r = run(lib, P, V, theta=10 * DEG, max_iter=1)
    assert r["status"][0] == HS_ENOCONV and r["converged"][0] == 0
    assert r["iterations"][0] == 1
    for key in COLS:
        assert np.isfinite(r[key][0])
    mu2, B = r["mu_xy"][0] ** 2, k["B"]
    t1, t2 = B * B / 2 + mu2 / 4, B ** 3 / 3 + B * mu2 / 2
    CT = k["c"] * (10 * DEG * t2 - r["lambda_TR"][0] * t1)
    assert r["thrust"][0] == pytest.approx(CT * k["A"], rel=1e-13)
    full = run(lib, P, V, theta=10 * DEG)
    assert full["converged"][0] == 1 and full["iterations"][0] > 1


def test_stopped_rotor_and_errors(lib):
    P = Params(lib)
    r = run(lib, P, [[10.0, 3.0, -1.0]], theta=10 * DEG, Om=0.0)
    assert r["status"][0] == HS_OK and r["converged"][0] == 1
    for key in ("Fx", "Fy", "Fz", "Mx", "My", "Mz", "thrust", "torque", "power"):
        assert r[key][0] == 0.0
    assert run(lib, P, [[0.0, 0, 0]], Om=-1.0)["status"][0] == HS_EINVAL
    assert run(lib, P, [[math.nan, 0, 0]])["status"][0] == HS_ENONFINITE
    assert run(lib, P, [[0.0, 0, 0]], theta=math.inf)["status"][0] == HS_ENONFINITE
    bad = run(lib, Params(lib, R_TR=0.0), [[0.0, 0, 0]])
    assert bad["status"][0] == HS_EPARAM and bad["thrust"][0] == 0.0
    assert run(lib, Params(lib, Gamma=0), [[0.0, 0, 0]])["status"][0] == HS_EPARAM
    v = (ctypes.c_double * 3)(0.0, 0.0, 0.0)
    assert lib.hs_tail_rotor(P.buf, 141.0, v, v, 0.1, None) == HS_EINVAL
    assert lib.hs_tail_rotor(None, 141.0, v, v, 0.1, None) == HS_EINVAL


def _zoom_is_continuous(f, xs):
    """Zoom test: the largest neighbour differences of a continuous function shrink
    by > 10x when their cell is refined 4e4-fold; a jump does not."""
    v = f(xs)
    d = np.abs(np.diff(v))
    for i in np.argsort(d)[-3:]:
        a, b = xs[i], xs[i + 1]
        for _ in range(2):
            sub = np.linspace(a, b, 201)
            ds = np.abs(np.diff(f(sub)))
            j = int(np.argmax(ds))
            a, b = sub[j], sub[j + 1]
        if not ds[j] <= 0.1 * d[i] + 1e-15:
            return False, a
    return True, None


@pytest.mark.parametrize("mu", [0.0, 0.02, 0.05, 0.1, 0.5])
def test_thrust_continuous_in_axial_flow(lib, mu):
    """Thrust is single-valued and continuous in axial flow, -40..+40 m/s (mu_z
    -0.47..0.47), for every pitch, with the hub moving against its thrust
    included (the tail rotor's vortex-ring state; with momentum theory the
    thrust jumped there by up to 23 N between roots, measured at mu = 0).

    Two checks.  (1) Dense grid, 0.01 m/s: each step changes the thrust by at
    most S dV, S = (1 + J'max) c t1 A / (Omega_TR R): the blade-element slope
    dC_T/dmu_z = c t1 (1 - dlambda_i/dmu_z) / (1 + c t1 dlambda_i/dC_T) with the
    feedback term >= 0 and |dlambda_i/dmu_z| <= J'max = max |dJ/dVz| of Johnson's
    curve in axial flow (its steepest part, the drop from X' to E'), read from
    hs_inflow_johnson on a 1e-4 grid.  (2) The zoom test above."""
    P = Params(lib)
    k = consts(P)
    tip = k["Om"] * k["R"]
    vz = np.linspace(-3.0, 1.0, 40001)
    J = np.array([lib.hs_inflow_johnson(0.0, z) for z in vz])
    Jp = np.max(np.abs(np.diff(J) / np.diff(vz)))
    B = k["B"]
    S = (1 + Jp) * k["c"] * (B * B / 2 + mu * mu / 4) * k["A"] / tip

    for th in (-20 * DEG, -5 * DEG, 5 * DEG, 10 * DEG, 20 * DEG):
        def f(Vax):
            Vax = np.atleast_1d(Vax)
            V = np.zeros((Vax.size, 3))
            V[:, 0] = mu * tip
            V[:, 1] = -P["Gamma"] * Vax        # mu_z = Vax / tip: against the thrust
            r = run(lib, P, V, theta=th)
            assert np.all(r["converged"] == 1)
            return r["thrust"]
        xs = np.linspace(-40.0, 40.0, 8001)
        d = np.abs(np.diff(f(xs)))
        assert d.max() <= S * 0.01, (th, d.max(), S * 0.01)
        ok, where = _zoom_is_continuous(f, xs)
        assert ok, (mu, th, where)


@pytest.mark.parametrize("mu", [0.0, 0.05, 0.2])
def test_thrust_monotonic_in_pitch(lib, mu):
    """dT/dtheta_TR > 0 everywhere: pitch -20..20 deg in 0.01 deg steps at axial
    speeds -40..40 m/s (with momentum theory the thrust fell from 3.8 to 0.6 N
    as the pitch rose from -2 to +1 deg at 9.5-11 m/s, a control reversal).
    The thrust is strictly increasing when the residual r(C) is (tail_rotor.h);
    each step must be positive."""
    P = Params(lib)
    k = consts(P)
    tip = k["Om"] * k["R"]
    th = np.linspace(-20, 20, 4001) * DEG
    for Vax in np.r_[np.arange(-40.0, 41.0, 2.5), 9.5, 10.0, 10.5, 11.0]:
        V = np.zeros((th.size, 3))
        V[:, 0] = mu * tip
        V[:, 1] = -P["Gamma"] * Vax
        r = run(lib, P, V, theta=th)
        assert np.all(r["converged"] == 1)
        assert np.all(np.diff(r["thrust"]) > 0), Vax
