"""Tests of the symbolic flap-lag derivation (tools/derive_flaplag.py) and its C output.

Two derivations that must agree:
  * the generator's structured form  LHS_q = int a . dP/dq dm  (what the C code evaluates),
  * the fully expanded Lagrange form  d/dt dK/dqdot - dK/dq  with K = 1/2 int V.V dm,
    derived here independently with sympy dynamicsymbols.
"""
from __future__ import annotations

import ctypes
import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from sympy.physics.vector import dynamicsymbols

ROOT = Path(__file__).resolve().parent.parent
TOOL = ROOT / "tools" / "derive_flaplag.py"
if str(ROOT / "tests") not in sys.path:
    sys.path.insert(0, str(ROOT / "tests"))


def _load_generator():
    spec = importlib.util.spec_from_file_location("derive_flaplag", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


gen = _load_generator()
S = gen.S
BDD, ZDD = gen.BETA_DDOT, gen.ZETA_DDOT
ACCEL = ["udot", "vdot", "wdot", "pdot", "qdot", "rdot", "Omegadot"]
# Field order of hs_flaplag_in_t, written out here independently of the generator.
IN_FIELDS = ["e_P", "e_L", "e_F", "M_bl", "C0", "I_beta", "Gamma",
             "x_H", "y_H", "z_H",
             "psi", "theta", "beta", "zeta", "beta_dot", "zeta_dot",
             "u", "v", "w", "p", "q", "r", "Omega"] + ACCEL
ARGS = [S[n] for n in IN_FIELDS]

# Rounding budget.  The quantities compared below are algebraically identical
# expressions evaluated in double precision in different orders (expanded vs
# structured vs CSE'd C); measured differences are ~1e-15 of the quantity's
# natural scale (below).  Absolute tolerance RTOL * scale with RTOL = 1e-10
# leaves five orders of margin for rounding, while any wrong term (a sign, a
# factor 2, a missing Gamma or hinge offset: >= 1e-4 of the scale with these
# inputs) fails.  Natural scales, from the inputs of the point d:
#   moments (LHS, F1, F2):      Omega^2 I_beta           [N m]
#   gyroscopic (B12, B21):      Omega I_beta             [kg m^2 / s]
#   mass matrix (A):            I_beta                   [kg m^2]
#   G for udot, vdot, wdot:     C0 + e M_bl              [kg m]
#   G for pdot, qdot, rdot, Omegadot: I_beta + (e + |H|) C0 [kg m^2]
#   hub force: Omega^2 (C0 + e M_bl) [N]; hub moment: Omega^2 (I_beta + e C0) [N m]
RTOL = 1e-10


def scales(d):
    e = d["e_P"] + d["e_L"] + d["e_F"]
    h = abs(d["x_H"]) + abs(d["y_H"]) + abs(d["z_H"])
    Om2 = d["Omega"] ** 2
    s = {"moment": Om2 * d["I_beta"], "B": d["Omega"] * d["I_beta"], "A": d["I_beta"],
         "G_lin": d["C0"] + e * d["M_bl"], "G_ang": d["I_beta"] + (e + h) * d["C0"],
         "force": Om2 * (d["C0"] + e * d["M_bl"]), "hub_moment": Om2 * (d["I_beta"] + e * d["C0"])}
    return s


def scale_for(name, d):
    s = scales(d)
    if name.startswith(("LHS", "F1", "F2", "skew")):
        return s["moment"]
    if name.startswith("B"):
        return s["B"]
    if name.startswith("A"):
        return s["A"]
    if name.startswith("G"):                 # G1_k, G2_k
        return s["G_lin"] if int(name[-1]) < 3 else s["G_ang"]
    raise KeyError(name)


def _close(a, b, scale, rtol=RTOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return bool(np.all(np.abs(a - b) <= rtol * scale)), float(np.max(np.abs(a - b)) / scale)


def random_points(n, seed):
    """Random inputs: all body rates, accelerations and Omegadot nonzero, both Gamma."""
    rng = np.random.default_rng(seed)
    pts = []
    for i in range(n):
        M = rng.uniform(0.05, 0.3)
        R = rng.uniform(0.4, 0.8)
        d = {
            "e_P": rng.uniform(0.005, 0.03), "e_L": rng.uniform(0.01, 0.05),
            "e_F": rng.uniform(0.005, 0.05), "M_bl": M,
            "C0": M * R * rng.uniform(0.3, 0.6),        # general mass moments,
            "I_beta": M * R**2 * rng.uniform(0.2, 0.4),  # not only the uniform ones
            "Gamma": 1.0 if i % 2 == 0 else -1.0,
            "x_H": rng.uniform(-0.1, 0.1), "y_H": rng.uniform(-0.05, 0.05),
            "z_H": rng.uniform(-0.3, -0.1),
            "psi": rng.uniform(-math.pi, math.pi), "theta": rng.uniform(-0.4, 0.4),
            "beta": rng.uniform(-0.3, 0.3), "zeta": rng.uniform(-0.3, 0.3),
            "beta_dot": rng.uniform(-5, 5), "zeta_dot": rng.uniform(-5, 5),
            "u": rng.uniform(-10, 10), "v": rng.uniform(-5, 5), "w": rng.uniform(-5, 5),
            "p": rng.uniform(-2, 2), "q": rng.uniform(-2, 2), "r": rng.uniform(-2, 2),
            "Omega": rng.uniform(100, 200),
        }
        for k in ACCEL:
            d[k] = rng.uniform(-20, 20)
        d["Omegadot"] = rng.uniform(-50, 50)
        d["beta_ddot"] = rng.uniform(-500, 500)
        d["zeta_ddot"] = rng.uniform(-500, 500)
        d["R"] = R
        pts.append(d)
    return pts


def _vals(d):
    return [d[n] for n in IN_FIELDS]


@pytest.fixture(scope="module")
def structured():
    return gen.structured()


# --------------------------------------------------------------------- expanded
def _rx(a):
    return sp.Matrix([[1, 0, 0], [0, sp.cos(a), -sp.sin(a)], [0, sp.sin(a), sp.cos(a)]])


def _ry(a):
    return sp.Matrix([[sp.cos(a), 0, sp.sin(a)], [0, 1, 0], [-sp.sin(a), 0, sp.cos(a)]])


def _rz(a):
    return sp.Matrix([[sp.cos(a), -sp.sin(a), 0], [sp.sin(a), sp.cos(a), 0], [0, 0, 1]])


@pytest.fixture(scope="module")
def expanded():
    """Independent derivation: K = 1/2 int V.V dm, Lagrange with dynamicsymbols.

    Returns sympy expressions in plain symbols (those of ARGS, beta_ddot,
    zeta_ddot, r_dm): LHS_beta, LHS_zeta, and the element's velocity V(r),
    acceleration a(r) = dV/dt + omega x V and position HP(r) (for the load test).
    """
    t = dynamicsymbols._t
    psi, beta, zeta, u, v, w, p, q, rr, Om = dynamicsymbols("psi beta zeta u v w p q rr Om")
    th = S["theta"]
    G, eP, eL, eF = S["Gamma"], S["e_P"], S["e_L"], S["e_F"]
    rdm = sp.Symbol("rdm")
    T6 = sp.Matrix([[sp.sin(psi), -sp.cos(psi), 0],
                    [G * sp.cos(psi), G * sp.sin(psi), 0], [0, 0, 1]])
    HP = T6 * (_ry(th) * (_rz(zeta) * (_rx(-beta) * sp.Matrix([0, rdm, 0])
                                       + sp.Matrix([0, eF, 0])) + sp.Matrix([0, eL, 0]))
               + sp.Matrix([0, eP, 0]))
    om = sp.Matrix([p, q, rr])
    H = sp.Matrix([S["x_H"], S["y_H"], S["z_H"]])
    V = sp.Matrix([u, v, w]) + HP.diff(t).subs(psi.diff(t), Om) + om.cross(H + HP)
    # K = 1/2 int V.V dm: V is linear in r, so V.V is a quadratic polynomial in
    # r; integrate it term by term with int dm = M_bl, int r dm = C0,
    # int r^2 dm = I_beta (exact for any mass distribution with these moments).
    assert V.diff(rdm, 2).applyfunc(sp.expand) == sp.zeros(3, 1)
    f = V.dot(V)
    f0 = f.subs(rdm, 0)
    f1 = f.diff(rdm).subs(rdm, 0)
    f2 = f.diff(rdm, 2).subs(rdm, 0) / 2
    K = sp.Rational(1, 2) * (S["M_bl"] * f0 + S["C0"] * f1 + S["I_beta"] * f2)

    bd, zd = beta.diff(t), zeta.diff(t)
    sub2 = {beta.diff(t, 2): BDD, zeta.diff(t, 2): ZDD,
            u.diff(t): S["udot"], v.diff(t): S["vdot"], w.diff(t): S["wdot"],
            p.diff(t): S["pdot"], q.diff(t): S["qdot"], rr.diff(t): S["rdot"],
            Om.diff(t): S["Omegadot"], psi.diff(t): Om}
    sub1 = {bd: S["beta_dot"], zd: S["zeta_dot"]}
    sub0 = {psi: S["psi"], beta: S["beta"], zeta: S["zeta"], u: S["u"], v: S["v"],
            w: S["w"], p: S["p"], q: S["q"], rr: S["r"], Om: S["Omega"]}

    def plain(e):
        return e.subs(sub2).subs(sub2).subs(sub1).subs(sub0)

    out = {}
    for name, qq, qd in (("beta", beta, bd), ("zeta", zeta, zd)):
        lhs = K.diff(qd).diff(t) - K.diff(qq)
        out["LHS_" + name] = plain(lhs)
    # acceleration of the element, for the load test: a = dV/dt + omega x V
    a = V.diff(t) + om.cross(V)
    out["a"] = a.applyfunc(plain).subs(rdm, gen.R_DM)
    out["HP"] = HP.applyfunc(plain).subs(rdm, gen.R_DM)
    out["V"] = V.applyfunc(plain).subs(rdm, gen.R_DM)
    return out


# ------------------------------------------------------------------------ tests
def test_generated_code_is_current():
    """1. csrc/flaplag_gen.[ch] equal a fresh generation."""
    proc = subprocess.run([sys.executable, str(TOOL), "--check"], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for path in (ROOT / "csrc" / "flaplag_gen.c", ROOT / "csrc" / "flaplag_gen.h"):
        head = path.read_text().splitlines()[:2]
        assert ("Generated by tools/derive_flaplag.py -- do not edit. "
                "Regenerate with: python tools/derive_flaplag.py") in head[0]
        assert f"SymPy {sp.__version__}" in head[1]


def _paper_velocity(theta_dot):
    """Paper Eqs. 20-22 as printed (the lost over-dots restored: the
    'beta_bl r_dm [...]' terms of Eqs. 20-21 are beta_dot terms)."""
    r = gen.R_DM
    sps, cps = sp.sin(S["psi"]), sp.cos(S["psi"])
    sth, cth = sp.sin(S["theta"]), sp.cos(S["theta"])
    sb, cb = sp.sin(S["beta"]), sp.cos(S["beta"])
    sz, cz = sp.sin(S["zeta"]), sp.cos(S["zeta"])
    G, Om, bd, zd = S["Gamma"], S["Omega"], S["beta_dot"], S["zeta_dot"]
    eL, eP, eF = S["e_L"], S["e_P"], S["e_F"]
    pp, qq, rr = S["p"], S["q"], S["r"]
    xH, yH, zH = S["x_H"], S["y_H"], S["z_H"]
    s = eF + r * cb
    A = eL + eP + cz * s
    B = cth * sz * s + r * sb * sth
    u = (S["u"] + Om * (sps * A - cps * B)
         + zd * s * (cps * sz - sps * cth * cz)
         + bd * r * (cps * cz * sb + sps * (cth * sz * sb - cb * sth))
         + theta_dot * sps * (sth * sz * s - r * sb * cth)
         + qq * (zH - r * cth * sb + s * sz * sth)
         - rr * (yH - G * cps * B + G * sps * A))
    v = (S["v"] + Om * G * ((eL + eP) * cps + r * sps * sb * sth + s * (cps * cz + sps * cth * sz))
         - zd * G * s * (cps * cz * cth + sps * sz)
         + bd * r * G * (cps * cth * sz * sb - cps * cb * sth - sps * cz * sb)
         + theta_dot * G * cps * (sth * sz * s - r * sb * cth)
         - pp * (zH - (r * cth * sb - s * sz * sth))
         + rr * (xH - (cps * A + sps * B)))
    w = (S["w"] + zd * cz * sth * s - bd * r * (cb * cth + sb * sz * sth)
         + theta_dot * (r * sth * sb + s * sz * cth)
         + pp * (yH - G * cps * B + G * sps * A)
         - qq * (xH - cps * A - sps * B))
    return sp.Matrix([u, v, w])


def test_kinematics_reproduce_paper_eqs_20_22(structured):
    """2. The generator's kinematics give paper Eqs. 20-22 (and 44-46) exactly."""
    # theta_dot = 0, as used by the generator
    V = structured["kin"]["V"]
    diff = (V - _paper_velocity(0)).applyfunc(sp.expand)
    assert diff == sp.zeros(3, 1), diff
    # with theta_dot kept: the paper's theta_dot terms follow from the same
    # rotation convention (theta made a function of time)
    t = sp.Symbol("t")
    th = sp.Function("th")(t)
    HP = gen.hub_position(theta=th)
    thd = sp.Symbol("theta_dot")
    extra = HP.diff(t).subs(th.diff(t), thd).subs(th, S["theta"])
    Vfull = V + extra
    diff = (Vfull - _paper_velocity(thd)).applyfunc(sp.expand)
    assert diff == sp.zeros(3, 1), diff
    # virtual displacements, Eqs. 43-46: dP/dbeta = r dP_beta, dP/dzeta = dP_zeta + r cos(beta) dP_zeta/e_F
    sps, cps = sp.sin(S["psi"]), sp.cos(S["psi"])
    sth, cth = sp.sin(S["theta"]), sp.cos(S["theta"])
    sb, cb = sp.sin(S["beta"]), sp.cos(S["beta"])
    sz, cz = sp.sin(S["zeta"]), sp.cos(S["zeta"])
    G, eF = S["Gamma"], S["e_F"]
    dPb = sp.Matrix([cps * cz * sb + sps * (cth * sz * sb - cb * sth),
                     G * cps * (cth * sz * sb - cb * sth) - G * sps * cz * sb,
                     -cth * cb - sz * sth * sb])
    dPz = eF * sp.Matrix([cps * sz - sps * cth * cz, -G * (cps * cth * cz + sps * sz), cz * sth])
    assert (structured["dB"][0]).applyfunc(sp.expand) == sp.zeros(3, 1)
    assert (structured["dB"][1] - dPb).applyfunc(sp.expand) == sp.zeros(3, 1)
    assert (structured["dZ"][0] - dPz).applyfunc(sp.expand) == sp.zeros(3, 1)
    assert (structured["dZ"][1] - cb * dPz / eF).applyfunc(sp.expand) == sp.zeros(3, 1)


def test_kinematics_velocity_matches_independent(structured, expanded):
    """The test's own velocity (dynamicsymbols) equals the generator's."""
    diff = (structured["kin"]["V"] - expanded["V"]).applyfunc(sp.expand)
    assert diff == sp.zeros(3, 1)


def _lhs_structured_funcs(structured):
    args = [BDD, ZDD] + ARGS
    return (sp.lambdify(args, structured["LHS_beta"], "math"),
            sp.lambdify(args, structured["LHS_zeta"], "math"))


def test_structured_equals_expanded_lagrange(structured, expanded):
    """3. int a . dP/dq dm == d/dt dK/dqdot - dK/dq at random points (both Gamma)."""
    args = [BDD, ZDD] + ARGS
    fs_b, fs_z = _lhs_structured_funcs(structured)
    fe_b = sp.lambdify(args, expanded["LHS_beta"], "math")
    fe_z = sp.lambdify(args, expanded["LHS_zeta"], "math")
    # coefficients from the expanded form, by exact symbolic differentiation
    Lb, Lz = expanded["LHS_beta"], expanded["LHS_zeta"]
    zero_rates = {S["beta_dot"]: 0, S["zeta_dot"]: 0, BDD: 0, ZDD: 0}
    ex = {
        "B12": Lb.diff(S["zeta_dot"]).subs(zero_rates),
        "B21": Lz.diff(S["beta_dot"]).subs(zero_rates),
        "skew_b": Lb.diff(S["beta_dot"]).subs(zero_rates),   # must vanish
        "skew_z": Lz.diff(S["zeta_dot"]).subs(zero_rates),   # must vanish
        "A11": Lb.diff(BDD), "A12": Lb.diff(ZDD), "A21": Lz.diff(BDD), "A22": Lz.diff(ZDD),
    }
    for i, k in enumerate(ACCEL):
        ex[f"G1_{i}"] = Lb.diff(S[k])
        ex[f"G2_{i}"] = Lz.diff(S[k])
    st = {k: structured[k] for k in ("B12", "B21", "A11", "A12", "A21", "A22", "F1", "F2")}
    for i in range(7):
        st[f"G1_{i}"] = structured["G1"][i]
        st[f"G2_{i}"] = structured["G2"][i]
    fex = {k: sp.lambdify(args, e, "math") for k, e in ex.items()}
    fst = {k: sp.lambdify(args, e, "math") for k, e in st.items()}
    for d in random_points(12, seed=1):
        x = [d["beta_ddot"], d["zeta_ddot"]] + _vals(d)
        sm = scale_for("LHS", d)
        for fs, fe in ((fs_b, fe_b), (fs_z, fe_z)):
            a, b = fs(*x), fe(*x)
            ok, err = _close(a, b, sm)
            assert ok, (d["Gamma"], a, b, err)
        for k in ex:
            want = fex[k](*x)
            got = fst[k](*x) if k in fst else 0.0     # skew_b, skew_z: identically zero
            ok, err = _close(got, want, scale_for(k, d))
            assert ok, (k, d["Gamma"], got, want, err)
        # the arrangement of Eq. 35: LHS = A qdd + B (other rate) + F
        bdd, zdd, bd, zd = d["beta_ddot"], d["zeta_ddot"], d["beta_dot"], d["zeta_dot"]
        lb = fst["A11"](*x) * bdd + fst["A12"](*x) * zdd + fst["B12"](*x) * zd + fst["F1"](*x)
        lz = fst["A21"](*x) * bdd + fst["A22"](*x) * zdd + fst["B21"](*x) * bd + fst["F2"](*x)
        assert _close(lb, fe_b(*x), sm)[0] and _close(lz, fe_z(*x), sm)[0]


def test_mass_matrix(structured, expanded):
    """4. A = diag(I_beta, I_beta cos^2 beta + 2 e_F C0 cos beta + e_F^2 M_bl); paper A at beta = 0."""
    cb = sp.cos(S["beta"])
    A22 = S["I_beta"] * cb**2 + 2 * S["e_F"] * S["C0"] * cb + S["e_F"]**2 * S["M_bl"]
    want = {"A11": S["I_beta"], "A12": 0, "A21": 0, "A22": A22}
    g2 = {S["Gamma"]**2: 1}
    for k, e in want.items():
        d = sp.trigsimp(sp.expand(structured[k] - e).subs(g2))
        assert sp.simplify(d) == 0, (k, d)
        # and the independently derived expanded Lagrange form (random points)
        fe = sp.lambdify([BDD, ZDD] + ARGS, expanded["LHS_" + ("beta" if k[1] == "1" else "zeta")]
                         .diff(BDD if k[2] == "1" else ZDD), "math")
        fw = sp.lambdify(ARGS, e, "math")
        for pt in random_points(4, seed=7):
            x = _vals(pt)
            assert abs(fe(0.0, 0.0, *x) - fw(*x)) <= 1e-12 * max(abs(fw(*x)), pt["I_beta"])
    # paper Eq. 36 at beta = 0
    paper_A22 = S["e_F"]**2 * S["M_bl"] + 2 * S["e_F"] * S["C0"] + S["I_beta"]
    assert sp.simplify(A22.subs(S["beta"], 0) - paper_A22) == 0
    assert sp.simplify(want["A11"] - S["I_beta"]) == 0


# ------------------------------------------------------------------------- C side
class FlaplagIn(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in IN_FIELDS]


class FlaplagOut(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("A11", "A12", "A21", "A22", "B12", "B21", "F1", "F2")] + \
               [("G1", ctypes.c_double * 7), ("G2", ctypes.c_double * 7)]


class BladeInertia(ctypes.Structure):
    _fields_ = [("L0", ctypes.c_double * 6), ("Lacc", (ctypes.c_double * 6) * 7),
                ("Lb", ctypes.c_double * 6), ("Lz", ctypes.c_double * 6)]


@pytest.fixture(scope="module")
def clib(tmp_path_factory):
    pytest.importorskip("scipy_openblas32", reason="tests/cbuild.py links scipy-openblas32")
    from cbuild import CSRC, build, compiler
    if compiler() is None:
        pytest.skip("no C compiler")
    assert IN_FIELDS == gen.IN_FIELDS
    out = tmp_path_factory.mktemp("flaplag") / "libflaplag.so"
    build(out, [CSRC / "flaplag_gen.c"], shared=True)
    lib = ctypes.CDLL(str(out))
    lib.hs_flaplag_terms.argtypes = [ctypes.POINTER(FlaplagIn), ctypes.POINTER(FlaplagOut)]
    lib.hs_flaplag_terms.restype = None
    lib.hs_blade_inertial_terms.argtypes = [ctypes.POINTER(FlaplagIn), ctypes.POINTER(BladeInertia)]
    lib.hs_blade_inertial_terms.restype = None
    return lib


def c_terms(lib, d):
    cin = FlaplagIn(**{n: d[n] for n in IN_FIELDS})
    cout = FlaplagOut()
    lib.hs_flaplag_terms(ctypes.byref(cin), ctypes.byref(cout))
    res = {n: getattr(cout, n) for n in ("A11", "A12", "A21", "A22", "B12", "B21", "F1", "F2")}
    res["G1"] = list(cout.G1)
    res["G2"] = list(cout.G2)
    return res


def c_load(lib, d, bdd, zdd):
    """Fin, Min from the affine form L0 + sum acc_k Lacc[k] + bdd Lb + zdd Lz."""
    cin = FlaplagIn(**{n: d[n] for n in IN_FIELDS})
    out = BladeInertia()
    lib.hs_blade_inertial_terms(ctypes.byref(cin), ctypes.byref(out))
    L = np.array(out.L0) + bdd * np.array(out.Lb) + zdd * np.array(out.Lz)
    for kk, name in enumerate(gen.ACCEL):
        L += d[name] * np.array(out.Lacc[kk])
    return L[:3], L[3:]


def test_c_matches_sympy(clib, structured, expanded):
    """5. The compiled C equals SymPy lambdify (generator's structured form and the
    test's expanded Lagrange form) at random points, relative 1e-10."""
    names = ["A11", "A12", "A21", "A22", "B12", "B21", "F1", "F2"]
    f = {n: sp.lambdify(ARGS, structured[n], "math") for n in names}
    fG1 = sp.lambdify(ARGS, structured["G1"], "math")
    fG2 = sp.lambdify(ARGS, structured["G2"], "math")
    args = [BDD, ZDD] + ARGS
    fe_b = sp.lambdify(args, expanded["LHS_beta"], "math")
    fe_z = sp.lambdify(args, expanded["LHS_zeta"], "math")
    fF = sp.lambdify(args, list(structured["F_HB"]), "math")
    fM = sp.lambdify(args, list(structured["M_HB"]), "math")
    for d in random_points(20, seed=3):
        x = _vals(d)
        c = c_terms(clib, d)
        ref = {n: f[n](*x) for n in names}
        ref["G1"], ref["G2"] = fG1(*x), fG2(*x)
        for n in names:
            ok, err = _close(c[n], ref[n], scale_for(n, d))
            assert ok, (n, d["Gamma"], c[n], ref[n], err)
        for n in ("G1", "G2"):
            for kk in range(7):
                ok, err = _close(c[n][kk], ref[n][kk], scale_for(f"{n}_{kk}", d))
                assert ok, (n, kk, d["Gamma"], c[n][kk], ref[n][kk], err)
        bdd, zdd = d["beta_ddot"], d["zeta_ddot"]
        lb = c["A11"] * bdd + c["A12"] * zdd + c["B12"] * d["zeta_dot"] + c["F1"]
        lz = c["A21"] * bdd + c["A22"] * zdd + c["B21"] * d["beta_dot"] + c["F2"]
        xe = [bdd, zdd] + x
        sm = scale_for("LHS", d)
        assert _close(lb, fe_b(*xe), sm)[0] and _close(lz, fe_z(*xe), sm)[0]
        F, M = c_load(clib, d, bdd, zdd)
        Fr, Mr = np.ravel(fF(*xe)), np.ravel(fM(*xe))
        assert _close(F, Fr, scales(d)["force"])[0], (F, Fr)
        assert _close(M, Mr, scales(d)["hub_moment"])[0], (M, Mr)


def test_inertial_load_direct_integration(clib, structured, expanded):
    """Fin = int a dm, Min = int HP x a dm: C and the structured form against a
    direct SymPy integration over r of the test's own a(r) (uniform blade of
    length R: dm = M/R dr, so C0 = M R/2, I_beta = M R^2/3)."""
    r = gen.R_DM
    a, HP = expanded["a"], expanded["HP"]
    # linearity in r (so that the structured form needs only M, C0, I_beta)
    assert all(sp.diff(sp.expand(c), r, 2) == 0 for c in structured["kin"]["HP"])
    for d in random_points(6, seed=11):
        R = d["R"]
        d = dict(d, C0=d["M_bl"] * R / 2, I_beta=d["M_bl"] * R**2 / 3)
        num = {s: d[n] for n, s in zip(IN_FIELDS, ARGS)}
        num[BDD], num[ZDD] = d["beta_ddot"], d["zeta_ddot"]
        an = a.subs(num)
        hn = HP.subs(num)
        dm = d["M_bl"] / R
        F_direct = np.array([float(sp.integrate(sp.expand(c) * dm, (r, 0, R))) for c in an])
        M_direct = np.array([float(sp.integrate(sp.expand(c) * dm, (r, 0, R)))
                             for c in hn.cross(an)])
        F, M = c_load(clib, d, d["beta_ddot"], d["zeta_ddot"])
        assert _close(F, F_direct, scales(d)["force"])[0], (F, F_direct)
        assert _close(M, M_direct, scales(d)["hub_moment"])[0], (M, M_direct)


def test_centrifugal_stiffness(structured, clib):
    """6. Hub fixed, body at rest, constant Omega, rates zero, beta = zeta = 0.

    Analytic values (centrifugal potential U = -1/2 Omega^2 int rho^2 dm, rho the
    distance of dm from the shaft; flap hinge at e = e_P + e_L + e_F, lag hinge at
    E = e_P + e_L from the shaft, P-L-F: the flap and lag axes are pitched by theta):
      flap: rho^2 = (e + r cos b)^2 + (r sin b sin th)^2
            -> d LHS_beta / d beta = Omega^2 (I_beta cos^2 th + e C0)
      lag:  rho^2 = (E + s cos z)^2 + (s sin z cos th)^2,  s = e_F + r
            -> d LHS_zeta / d zeta = Omega^2 (E (e_F M_bl + C0) + sin^2 th (e_F^2 M_bl + 2 e_F C0 + I_beta))
    At theta = 0: Omega^2 (I_beta + e C0) and Omega^2 E (e_F M_bl + C0).
    """
    Om, th = S["Omega"], S["theta"]
    e = S["e_P"] + S["e_L"] + S["e_F"]
    E = S["e_P"] + S["e_L"]
    M, C0, I, eF = S["M_bl"], S["C0"], S["I_beta"], S["e_F"]
    rest = {S[n]: 0 for n in ["u", "v", "w", "p", "q", "r", "beta_dot", "zeta_dot"] + ACCEL}
    at0 = {S["beta"]: 0, S["zeta"]: 0}
    F1 = structured["F1"].subs(rest)
    F2 = structured["F2"].subs(rest)
    kb_want = Om**2 * (I * sp.cos(th)**2 + e * C0)
    kz_want = Om**2 * (E * (eF * M + C0) + sp.sin(th)**2 * (eF**2 * M + 2 * eF * C0 + I))
    for gam in (1, -1):                      # CCW and CW rotor
        f1 = F1.subs(S["Gamma"], gam)
        f2 = F2.subs(S["Gamma"], gam)
        assert sp.simplify(f1.subs(at0)) == 0
        assert sp.simplify(f2.subs(at0)) == 0
        kb = sp.simplify(f1.diff(S["beta"]).subs(at0))
        kz = sp.simplify(f2.diff(S["zeta"]).subs(at0))
        assert sp.simplify(kb - kb_want) == 0, (gam, kb)
        assert sp.simplify(kz - kz_want) == 0, (gam, kz)
    assert sp.simplify(kb_want.subs(th, 0) - Om**2 * (I + e * C0)) == 0
    assert sp.simplify(kz_want.subs(th, 0) - Om**2 * E * (eF * M + C0)) == 0
    # the shipped C code: central differences in beta, zeta (step 1e-4: truncation
    # error ~ h^2 * d^3F/dq^3 / 6 ~ 1e-9 of the stiffness; rounding ~ 1e-16 |F| / h)
    fkb = sp.lambdify(ARGS, kb_want, "math")
    fkz = sp.lambdify(ARGS, kz_want, "math")
    h = 1e-4
    for d in random_points(6, seed=5):
        d = dict(d, **{n: 0.0 for n in ["u", "v", "w", "p", "q", "r", "beta_dot", "zeta_dot"] + ACCEL},
                 beta=0.0, zeta=0.0)
        c0 = c_terms(clib, d)
        assert abs(c0["F1"]) <= 1e-12 * fkb(*_vals(d)) and abs(c0["F2"]) <= 1e-12 * fkz(*_vals(d))
        for q, key, fk in (("beta", "F1", fkb), ("zeta", "F2", fkz)):
            fp = c_terms(clib, dict(d, **{q: h}))[key]
            fm = c_terms(clib, dict(d, **{q: -h}))[key]
            k_num = (fp - fm) / (2 * h)
            assert abs(k_num - fk(*_vals(d))) <= 1e-6 * abs(fk(*_vals(d))), (q, k_num, fk(*_vals(d)))
