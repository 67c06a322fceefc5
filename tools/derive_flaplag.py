#!/usr/bin/env python3
"""Derive the flap-lag equations of motion of one main-rotor blade and emit C.

Model: paper (shared/spec/paper.txt) Sections 3.3-3.4, articulated
Pitch-Lag-Flap (P-L-F) hinge sequence, rigid blade with uniform mass outboard
of the flap hinge (Eqs. 7-37, 43-46).

Usage
-----
    python tools/derive_flaplag.py          # rewrite csrc/flaplag_gen.[ch]
    python tools/derive_flaplag.py --check  # exit 1 (and print a diff) if stale

What is derived
---------------
Position of a blade element dm, r_dm outboard of the flap hinge, relative to
the hub centre H, in the hub-body frame F_HB (= body axes, zero shaft tilt),
paper Eq. 9:

    HP = T_HB6 ( T_54 ( T_32 ( T_1bl (0, r, 0) + (0, e_F, 0) ) + (0, e_L, 0) ) + (0, e_P, 0) )

    T_1bl = Rx(-beta), T_32 = Rz(zeta), T_54 = Ry(theta),
    T_HB6 = [[sin psi, -cos psi, 0], [Gamma cos psi, Gamma sin psi, 0], [0, 0, 1]]

with Rx, Ry, Rz the right-handed active rotation matrices.  This convention
reproduces the paper's printed Eqs. 20-22 exactly (tests/test_flaplag_derivation.py).
HP is linear in r: HP = P0 + r P1.  For Gamma = -1 (clockwise rotor) T_HB6 is
a reflection; HP and every vector below are nevertheless ordinary vectors
in the proper frame F_HB, so cross products in F_HB are correct.

Inertial velocity (Eq. 18): V = (u,v,w) + d/dt(HP)|_HB + (p,q,r) x ((x_H,y_H,z_H) + HP),
with d(psi)/dt = Omega, d(beta)/dt = beta_dot, d(zeta)/dt = zeta_dot and
d(theta)/dt = 0 (paper, after Eq. 24).

Inertial acceleration projected on F_HB: a = dV/dt|_HB + (p,q,r) x V, where
dV/dt|_HB contains beta_ddot, zeta_ddot, the body accelerations
(udot, vdot, wdot, pdot, qdot, rdot) and Omegadot.  a = a0 + r a1 exactly.

Lagrange's left-hand side (Eq. 25, kinetic energy Eq. 27) equals, for a
holonomic generalised coordinate q_i in {beta, zeta},

    LHS_i = d/dt dK/d(q_i dot) - dK/dq_i = integral a . dP/dq_i dm

(P: inertial position of dm; dP/dq_i = dHP/dq_i = d0 + r d1).  With the mass
moments M_bl = int dm, C0 = int r dm, I_beta = int r^2 dm (Eq. 37):

    LHS_i = M_bl a0.d0 + C0 (a0.d1 + a1.d0) + I_beta a1.d1
          = a0 . W0_i + a1 . W1_i,   W0_i = M_bl d0 + C0 d1,  W1_i = C0 d0 + I_beta d1.

This structured form is what the C code evaluates.  The test suite derives
the fully expanded Lagrange form independently and checks that they agree.

Arrangement (paper Eqs. 35-36):

    LHS_beta = A11 beta_ddot + A12 zeta_ddot + B12 zeta_dot + F1
    LHS_zeta = A21 beta_ddot + A22 zeta_ddot + B21 beta_dot + F2

A is exactly diag(I_beta, I_beta cos^2 beta + 2 e_F C0 cos beta + e_F^2 M_bl)
(checked here symbolically; at beta = 0 it is the paper's A).  B12 (B21) is
the coefficient of the part of LHS_beta (LHS_zeta) that is linear in zeta_dot
(beta_dot) and free of the other rate; F1, F2 hold everything else: the
quadratic rate terms (zeta_dot^2 in F1, beta_dot zeta_dot and beta_dot^2 in
F2), centrifugal and Coriolis terms, body-motion terms, and G . acc, where
acc = (udot, vdot, wdot, pdot, qdot, rdot, Omegadot) are the accelerations
supplied in the input.  G1[k] = dLHS_beta/dacc_k, G2[k] = dLHS_zeta/dacc_k
(LHS is linear in acc) are returned as well, so a caller can either use
supplied (e.g. lagged) accelerations, or pass acc = 0 and assemble an
implicitly coupled linear system with G.  The gyroscopic terms are
skew-symmetric, so the beta_dot-linear part of LHS_beta and the
zeta_dot-linear part of LHS_zeta vanish identically (checked here, dropped).

Blade pitch theta is an input treated as constant: theta_dot = 0 (paper) and
theta is NOT differentiated with respect to beta or zeta, even where the
caller's theta contains pitch-flap / pitch-lag coupling (Eq. 23,
K_theta_beta beta + K_theta_zeta zeta): the coupling is a kinematic input to
the geometry, not a generalised-coordinate dependence of the kinetic energy.

Blade inertial load: L = (int a dm, int HP x a dm about the hub centre H), both
in F_HB, exact since HP and a are linear in r:

    Fin = M_bl a0 + C0 a1
    Min = M_bl P0 x a0 + C0 (P0 x a1 + P1 x a0) + I_beta P1 x a1

emitted by hs_blade_inertial_terms as an affine function of every acceleration,
L = L0 + sum_k acc_k Lacc[k] + beta_ddot Lb + zeta_ddot Lz (L0: the rate terms).
These coefficients are the blade's columns of the whole vehicle's mass matrix
(body, rotor azimuth and blades solved together, csrc/main_rotor.c): the
Newton-Euler rows take L (d'Alembert: the blade applies -L to the hub), and the
rotor-azimuth row is sum_k int a . dP/dpsi dm = -Gamma z . Min (dP/dpsi =
-Gamma z_HB x HP), whose acceleration coefficients equal the Omegadot column of
the blade rows (G1[6], G2[6]) by the symmetry of the mass matrix.

Output is deterministic: fixed symbol order, SymPy CSE, no timestamps.
"""
from __future__ import annotations

import argparse
import difflib
import sys
from pathlib import Path

import sympy as sp
from sympy.printing.c import C99CodePrinter

ROOT = Path(__file__).resolve().parent.parent
OUT_C = ROOT / "csrc" / "flaplag_gen.c"
OUT_H = ROOT / "csrc" / "flaplag_gen.h"
OUT_INC = ROOT / "csrc" / "flaplag_gen.inc"
# outputs, in the order of their C structs
FL_FIELDS = (["A11", "A12", "A21", "A22", "B12", "B21", "F1", "F2"]
             + [f"G1[{k}]" for k in range(7)] + [f"G2[{k}]" for k in range(7)])
INERTIA_FIELDS = ([f"L0[{i}]" for i in range(6)]
                  + [f"Lacc[{k}][{i}]" for k in range(7) for i in range(6)]
                  + [f"Lb[{i}]" for i in range(6)] + [f"Lz[{i}]" for i in range(6)])
# blades evaluated together: HS_LANE_VEHICLES x HS_MAX_BLADES (lanes.h) = 256, padded by one
# cache line so that a lane's entries of consecutive rows spread over the L1 cache's sets (a
# row stride of a power of two puts all 120 rows into a few of its 64 sets; measured 7 % more
# batch throughput with 16 vehicles a block)
FL_LANES_CAP = 264
FL_LANES_ONE = 8     # one vehicle's blades, a whole AVX-512 vector: HS_MAX_BLADES (helisim.h)

# ------------------------------------------------------------------ symbols
# Order of the C struct hs_flaplag_in (and of the symbols everywhere).
GEOMETRY = ["e_P", "e_L", "e_F", "M_bl", "C0", "I_beta", "Gamma"]
HUB = ["x_H", "y_H", "z_H"]
BLADE = ["psi", "theta", "beta", "zeta", "beta_dot", "zeta_dot"]
BODY = ["u", "v", "w", "p", "q", "r", "Omega"]
ACCEL = ["udot", "vdot", "wdot", "pdot", "qdot", "rdot", "Omegadot"]
IN_FIELDS = GEOMETRY + HUB + BLADE + BODY + ACCEL

S = {name: sp.Symbol(name, real=True) for name in IN_FIELDS}
R_DM = sp.Symbol("r_dm", real=True)          # span coordinate from the flap hinge
BETA_DDOT = sp.Symbol("beta_ddot", real=True)
ZETA_DDOT = sp.Symbol("zeta_ddot", real=True)

# time derivatives of the quantities that vary (theta, geometry, hub fixed)
_DDT = [
    ("psi", S["Omega"]), ("beta", S["beta_dot"]), ("zeta", S["zeta_dot"]),
    ("beta_dot", BETA_DDOT), ("zeta_dot", ZETA_DDOT),
    ("u", S["udot"]), ("v", S["vdot"]), ("w", S["wdot"]),
    ("p", S["pdot"]), ("q", S["qdot"]), ("r", S["rdot"]), ("Omega", S["Omegadot"]),
]

# sin/cos of the four angles become plain symbols in the C code
ANGLES = ["psi", "theta", "beta", "zeta"]
TRIG = {}
for _a in ANGLES:
    TRIG[sp.sin(S[_a])] = sp.Symbol("s_" + _a, real=True)
    TRIG[sp.cos(S[_a])] = sp.Symbol("c_" + _a, real=True)


def rot_x(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def t_hb6(psi, gamma):
    return sp.Matrix([[sp.sin(psi), -sp.cos(psi), 0],
                      [gamma * sp.cos(psi), gamma * sp.sin(psi), 0],
                      [0, 0, 1]])


def cross(a, b):
    return sp.Matrix([a[1] * b[2] - a[2] * b[1],
                      a[2] * b[0] - a[0] * b[2],
                      a[0] * b[1] - a[1] * b[0]])


def ddt(expr):
    """Total time derivative by the chain rule (theta_dot = 0)."""
    return sum((sp.diff(expr, S[x]) * xd for x, xd in _DDT), sp.S.Zero)


def hub_position(r=R_DM, psi=None, theta=None, beta=None, zeta=None):
    """HP^HB of paper Eq. 9 (angles default to the input symbols)."""
    psi = S["psi"] if psi is None else psi
    theta = S["theta"] if theta is None else theta
    beta = S["beta"] if beta is None else beta
    zeta = S["zeta"] if zeta is None else zeta
    ey = lambda d: sp.Matrix([0, d, 0])  # noqa: E731
    return t_hb6(psi, S["Gamma"]) * (
        rot_y(theta) * (rot_z(zeta) * (rot_x(-beta) * ey(r) + ey(S["e_F"])) + ey(S["e_L"]))
        + ey(S["e_P"]))


def split_r(vec):
    """vec (linear in r_dm) -> (vec at r = 0, d vec / dr); asserts linearity."""
    v = vec.applyfunc(sp.expand)
    assert all(sp.diff(c, R_DM, 2) == 0 for c in v), "not linear in r_dm"
    return v.subs(R_DM, 0), v.diff(R_DM)


def kinematics():
    """Blade-element kinematics in F_HB (trig functions of the angles)."""
    HP = hub_position()
    omega = sp.Matrix([S["p"], S["q"], S["r"]])
    H = sp.Matrix([S["x_H"], S["y_H"], S["z_H"]])
    V = sp.Matrix([S["u"], S["v"], S["w"]]) + HP.applyfunc(ddt) + cross(omega, H + HP)
    a = V.applyfunc(ddt) + cross(omega, V)
    return {"HP": HP, "V": V, "a": a,
            "dP_dbeta": HP.diff(S["beta"]), "dP_dzeta": HP.diff(S["zeta"]),
            "dP_dpsi": HP.diff(S["psi"])}


# monomials of the acceleration in the rates and the second derivatives
BD, ZD = S["beta_dot"], S["zeta_dot"]
RATE_MONOMIALS = [("c", sp.S.One), ("b", BD), ("z", ZD),
                  ("bb", BD**2), ("bz", BD * ZD), ("zz", ZD**2)]


def _zero_rates(e):
    return e.subs({BD: 0, ZD: 0, BETA_DDOT: 0, ZETA_DDOT: 0,
                   **{S[k]: 0 for k in ACCEL}})


def acceleration_pieces(kin=None):
    """Split a = a0 + r a1 into pieces, each a pair of 3-vectors (X0, X1):

    a = sum_m m * a_m  (m in RATE_MONOMIALS)  + beta_ddot d_beta + zeta_ddot d_zeta
        + sum_k acc_k g_k
    Returns an ordered dict name -> (X0, X1) in trig-function form.
    """
    kin = kinematics() if kin is None else kin
    a = kin["a"].applyfunc(sp.expand)
    pieces = {}
    recon = sp.zeros(3, 1)
    for name, mono in RATE_MONOMIALS:
        if mono == 1:
            coef = a.applyfunc(_zero_rates)
        elif mono.is_Pow:                      # x**2
            x = mono.base
            coef = a.diff(x, 2).applyfunc(_zero_rates) / 2
        elif mono.is_Mul:                      # x*y
            x, y = mono.args
            coef = a.diff(x).diff(y).applyfunc(_zero_rates)
        else:
            coef = a.diff(mono).applyfunc(_zero_rates)
        pieces["a_" + name] = split_r(coef)
        recon += mono * coef
    dB = split_r(kin["dP_dbeta"])
    dZ = split_r(kin["dP_dzeta"])
    # the second-derivative pieces are exactly dP/dq (asserted)
    for sym, d in ((BETA_DDOT, dB), (ZETA_DDOT, dZ)):
        c0, c1 = split_r(a.diff(sym))
        assert sp.expand(c0 - d[0]) == sp.zeros(3, 1) and sp.expand(c1 - d[1]) == sp.zeros(3, 1)
        recon += sym * (d[0] + R_DM * d[1])
    for k in ACCEL:
        coef = a.diff(S[k])
        pieces["g_" + k] = split_r(coef)
        recon += S[k] * coef
    assert (a - recon).applyfunc(sp.expand) == sp.zeros(3, 1), "acceleration split incomplete"
    return pieces, dB, dZ


def _weights(d):
    """W0 = M d0 + C0 d1, W1 = C0 d0 + I d1 (integral of (d0 + r d1) (.) (1, r) dm)."""
    d0, d1 = d
    return (S["M_bl"] * d0 + S["C0"] * d1, S["C0"] * d0 + S["I_beta"] * d1)


def bilin(x, w):
    """int (x0 + r x1) . (d0 + r d1) dm = x0.W0 + x1.W1."""
    return x[0].dot(w[0]) + x[1].dot(w[1])


def to_sc(e):
    return e.xreplace(TRIG)


_SC_SYMS = list(TRIG.values())
_SC_IDEAL = [TRIG[sp.sin(S[a])]**2 + TRIG[sp.cos(S[a])]**2 - 1 for a in ANGLES] + [S["Gamma"]**2 - 1]


def is_zero_on_circle(e):
    """True if e (trig-function form) vanishes using s^2 + c^2 = 1 and Gamma^2 = 1."""
    e = sp.expand(to_sc(e))
    if e == 0:
        return True
    gens = _SC_SYMS + [S["Gamma"]]
    _, rem = sp.reduced(e, _SC_IDEAL, *gens)
    return sp.expand(rem) == 0


def structured():
    """The structured Lagrange terms (trig-function form), for generation and tests.

    Returns dict with pieces, d vectors, weights, and the scalars
    A11, A12, A21, A22, B12, B21, F1, F2 (F with the inputs' accelerations),
    G1, G2 (lists of 7), LHS_beta, LHS_zeta (with beta_ddot, zeta_ddot symbols),
    and the inertial load F_HB, M_HB (3-vectors, with beta_ddot, zeta_ddot).
    """
    kin = kinematics()
    pieces, dB, dZ = acceleration_pieces(kin)
    Wb, Wz = _weights(dB), _weights(dZ)
    acc = [S[k] for k in ACCEL]
    G1 = [bilin(pieces["g_" + k], Wb) for k in ACCEL]
    G2 = [bilin(pieces["g_" + k], Wz) for k in ACCEL]

    def vsum(names_coefs):
        x0 = sp.zeros(3, 1)
        x1 = sp.zeros(3, 1)
        for nm, cf in names_coefs:
            x0 += cf * pieces[nm][0]
            x1 += cf * pieces[nm][1]
        return x0, x1

    common = [("a_c", 1), ("a_bb", BD**2), ("a_bz", BD * ZD), ("a_zz", ZD**2)]
    F1 = bilin(vsum(common), Wb) + sum(g * x for g, x in zip(G1, acc))
    F2 = bilin(vsum(common), Wz) + sum(g * x for g, x in zip(G2, acc))
    B12 = bilin(pieces["a_z"], Wb)
    B21 = bilin(pieces["a_b"], Wz)
    A = {"A11": bilin(dB, Wb), "A12": bilin(dZ, Wb), "A21": bilin(dB, Wz), "A22": bilin(dZ, Wz)}
    res = {"pieces": pieces, "dB": dB, "dZ": dZ, "Wb": Wb, "Wz": Wz, "kin": kin,
           "G1": G1, "G2": G2, "F1": F1, "F2": F2, "B12": B12, "B21": B21,
           "skew_b": bilin(pieces["a_b"], Wb), "skew_z": bilin(pieces["a_z"], Wz), **A}
    res["LHS_beta"] = (A["A11"] * BETA_DDOT + A["A12"] * ZETA_DDOT + B12 * ZD
                       + res["skew_b"] * BD + F1)
    res["LHS_zeta"] = (A["A21"] * BETA_DDOT + A["A22"] * ZETA_DDOT + B21 * BD
                       + res["skew_z"] * ZD + F2)
    # inertial load
    allp = [("a_" + n, m) for n, m in RATE_MONOMIALS] + [("g_" + k, S[k]) for k in ACCEL]
    a0, a1 = vsum(allp)
    a0 += BETA_DDOT * dB[0] + ZETA_DDOT * dZ[0]
    a1 += BETA_DDOT * dB[1] + ZETA_DDOT * dZ[1]
    P0, P1 = split_r(kin["HP"])
    res["P0"], res["P1"] = P0, P1
    res["F_HB"] = S["M_bl"] * a0 + S["C0"] * a1
    res["M_HB"] = (S["M_bl"] * cross(P0, a0) + S["C0"] * (cross(P0, a1) + cross(P1, a0))
                   + S["I_beta"] * cross(P1, a1))
    return res


def closed_form_A():
    """The mass matrix in closed form (uniform blade)."""
    cb = sp.cos(S["beta"])
    return {"A11": S["I_beta"], "A12": sp.S.Zero, "A21": sp.S.Zero,
            "A22": S["I_beta"] * cb**2 + 2 * S["e_F"] * S["C0"] * cb + S["e_F"]**2 * S["M_bl"]}


# ------------------------------------------------------------------ C output
class _Printer(C99CodePrinter):
    """C99 printer that writes small integer powers as products."""

    def _print_Pow(self, expr):
        b, e = expr.base, expr.exp
        if e.is_Integer and 2 <= int(e) <= 3:
            base = self.parenthesize(b, 100)  # atom or parenthesised
            return "*".join([base] * int(e))
        if e.is_Integer and int(e) == -1:
            return "1.0/" + self.parenthesize(b, 100)
        return super()._print_Pow(expr)


_PR = _Printer()


def ccode(e):
    return _PR.doprint(e)


def count_ops(exprs):
    return int(sum(sp.count_ops(e) for e in exprs))


def _piece_layout(res):
    """Ordered list of (C lvalue, sc-expression) for the pieces struct."""
    items = []
    items += [(f"k->P0[{i}]", res["P0"][i]) for i in range(3)]
    items += [(f"k->P1[{i}]", res["P1"][i]) for i in range(3)]
    assert res["dB"][0] == sp.zeros(3, 1), "dP/dbeta must vanish at r = 0"
    items += [(f"k->dB1[{i}]", res["dB"][1][i]) for i in range(3)]
    items += [(f"k->dZ0[{i}]", res["dZ"][0][i]) for i in range(3)]
    items += [(f"k->dZ1[{i}]", res["dZ"][1][i]) for i in range(3)]
    for nm, _ in RATE_MONOMIALS:
        for j in (0, 1):
            items += [(f"k->a_{nm}{j}[{i}]", res["pieces"]["a_" + nm][j][i]) for i in range(3)]
    for kk, acc in enumerate(ACCEL):
        for j in (0, 1):
            items += [(f"k->g{j}[{kk}][{i}]", res["pieces"]["g_" + acc][j][i]) for i in range(3)]
    return [(lv, _collect(sp.expand(to_sc(e)))) for lv, e in items]


_W = [S["p"], S["q"], S["r"], S["Omega"]]
_COLLECT_OUTER = ([a * b for i, a in enumerate(_W) for b in _W[i:]] + _W
                  + [S["u"], S["v"], S["w"]])


def _collect(e):
    """Group a piece by the products of the rates (p, q, r, Omega), then by Gamma
    and e_F: readable (one geometric coefficient per rate product) and, after CSE,
    about half the operations of the expanded sum."""
    return sp.collect(sp.collect(e, _COLLECT_OUTER), [S["Gamma"], S["e_F"]])


def _placeholders(layout):
    """Map lvalue -> symbol (or the constant itself where the piece is constant)."""
    ph = {}
    for lv, e in layout:
        ph[lv] = e if e.is_number else sp.Symbol(lv, real=True)
    return ph


def _vec(ph, fmt):
    return sp.Matrix([ph[fmt.format(i=i)] for i in range(3)])


def generate():
    """Return (c_text, h_text, stats)."""
    res = structured()
    # --- checks that justify what the emitted code leaves out
    cf = closed_form_A()
    for key in ("A11", "A12", "A21", "A22"):
        assert is_zero_on_circle(res[key] - cf[key]), f"mass matrix {key} differs from closed form"
    assert is_zero_on_circle(res["skew_b"]), "beta_dot-linear part of LHS_beta is not zero"
    assert is_zero_on_circle(res["skew_z"]), "zeta_dot-linear part of LHS_zeta is not zero"

    layout = _piece_layout(res)
    ph = _placeholders(layout)
    var_layout = [(lv, e) for lv, e in layout if not e.is_number]
    const_layout = [(lv, e) for lv, e in layout if e.is_number]

    # --- stage 1: pieces, one CSE block
    repl, red = sp.cse([e for _, e in var_layout], symbols=sp.numbered_symbols("t"),
                       optimizations="basic", order="canonical")
    n_trig = 8
    ops_pieces = count_ops([e for _, e in repl]) + count_ops(red) + n_trig

    # --- stage 2 expressions in terms of the piece placeholders
    M, C0, I = S["M_bl"], S["C0"], S["I_beta"]
    V = lambda f: _vec(ph, f)  # noqa: E731
    dB1 = V("k->dB1[{i}]")
    dZ0, dZ1 = V("k->dZ0[{i}]"), V("k->dZ1[{i}]")
    Wsym = {nm: sp.Matrix([sp.Symbol(f"{nm}[{i}]", real=True) for i in range(3)])
            for nm in ("Wb0", "Wb1", "Wz0", "Wz1")}
    wdefs = [("Wb0", C0 * dB1), ("Wb1", I * dB1),
             ("Wz0", M * dZ0 + C0 * dZ1), ("Wz1", C0 * dZ0 + I * dZ1)]
    Wb = (Wsym["Wb0"], Wsym["Wb1"])
    Wz = (Wsym["Wz0"], Wsym["Wz1"])

    def piece(nm):
        return (V("k->a_" + nm + "0[{i}]"), V("k->a_" + nm + "1[{i}]"))

    def gpiece(kk):
        return (V("k->g0[" + str(kk) + "][{i}]"), V("k->g1[" + str(kk) + "][{i}]"))

    # common rate-dependent part of a (both equations), without the accelerations
    asym0 = sp.Matrix([sp.Symbol(f"ar0[{i}]", real=True) for i in range(3)])
    asym1 = sp.Matrix([sp.Symbol(f"ar1[{i}]", real=True) for i in range(3)])
    common = [("c", 1), ("bb", BD**2), ("bz", BD * ZD), ("zz", ZD**2)]
    ar_defs = []
    for j in (0, 1):
        ex = sum((cfm * piece(nm)[j] for nm, cfm in common), sp.zeros(3, 1))
        ar_defs.append((f"ar{j}", ex))
    G1s = [sp.Symbol(f"out->G1[{kk}]", real=True) for kk in range(7)]
    G2s = [sp.Symbol(f"out->G2[{kk}]", real=True) for kk in range(7)]
    accs = [S[k] for k in ACCEL]
    terms = []
    for kk in range(7):
        terms.append((f"out->G1[{kk}]", bilin(gpiece(kk), Wb)))
    for kk in range(7):
        terms.append((f"out->G2[{kk}]", bilin(gpiece(kk), Wz)))
    terms.append(("out->B12", bilin(piece("z"), Wb)))
    terms.append(("out->B21", bilin(piece("b"), Wz)))
    terms.append(("out->F1", bilin((asym0, asym1), Wb) + sum(g * x for g, x in zip(G1s, accs))))
    terms.append(("out->F2", bilin((asym0, asym1), Wz) + sum(g * x for g, x in zip(G2s, accs))))
    a_terms = [("out->A11", cf["A11"]), ("out->A12", sp.Float(0.0)),
               ("out->A21", sp.Float(0.0)), ("out->A22", to_sc(cf["A22"]))]
    ops_terms = (count_ops([e for _, e in wdefs]) + count_ops([e for _, e in ar_defs])
                 + count_ops([e for _, e in terms]) + count_ops([e for _, e in a_terms]))

    # inertial load stage 2: the load is affine in the accelerations, emitted as
    # L = L0 + sum_k acc_k Lacc[k] + beta_ddot Lb + zeta_ddot Lz
    ar0s = sp.Matrix([sp.Symbol(f"ar0[{i}]", real=True) for i in range(3)])
    ar1s = sp.Matrix([sp.Symbol(f"ar1[{i}]", real=True) for i in range(3)])
    load_a = []
    for j in (0, 1):
        ex = sum((cfm * piece(nm)[j] for nm, cfm in RATE_MONOMIALS), sp.zeros(3, 1))
        load_a.append((f"ar{j}", ex))
    P0, P1 = V("k->P0[{i}]"), V("k->P1[{i}]")

    def load6(x0, x1):
        """(int a dm, int HP x a dm) for a = x0 + r x1."""
        Fv = M * x0 + C0 * x1
        Mv = M * cross(P0, x0) + C0 * (cross(P0, x1) + cross(P1, x0)) + I * cross(P1, x1)
        return [sp.expand(e) for e in list(Fv) + list(Mv)]

    load_out = [(f"out->L0[{i}]", e) for i, e in enumerate(load6(ar0s, ar1s))]
    for kk in range(7):
        g0, g1 = gpiece(kk)
        load_out += [(f"out->Lacc[{kk}][{i}]", e) for i, e in enumerate(load6(g0, g1))]
    load_out += [(f"out->Lb[{i}]", e) for i, e in enumerate(load6(sp.zeros(3, 1), dB1))]
    load_out += [(f"out->Lz[{i}]", e) for i, e in enumerate(load6(dZ0, dZ1))]
    ops_load = count_ops([e for _, e in load_a]) + count_ops([e for _, e in load_out])

    stats = {"ops_pieces": ops_pieces, "ops_terms_assembly": ops_terms,
             "ops_load_assembly": ops_load,
             "ops_flaplag_terms": ops_pieces + ops_terms,
             "ops_blade_inertial_terms": ops_pieces + ops_load}

    # --- emit: the kernels (flaplag_gen.inc, static inline: included by
    # flaplag_gen.c for the single-blade entry points and by lanes.c once per
    # instruction set for many blades at once), then the entry points
    L = []
    w = L.append
    w(_banner("c").replace("@STATS@", "@STATS@ *\n"
      " * The kernels, included by flaplag_gen.c (one blade) and by lanes.c (many\n"
      " * blades at once, once per instruction set: HS_FL_FN names the variant's\n"
      " * functions, HS_FL_ATTR gives its target attribute, HS_FL_LANES asks for\n"
      " * the lane loop).  The same operations in every variant (no FMA contraction:\n"
      " * ISO C), so every variant gives the same bits.\n"))
    w("#ifndef HS_FL_FN\n#define HS_FL_FN(f) f\n#endif\n#ifndef HS_FL_ATTR\n#define HS_FL_ATTR\n#endif\n")
    w("#if defined(__GNUC__) || defined(__clang__)\n"
      "#define HS_FL_INLINE static inline __attribute__((always_inline)) HS_FL_ATTR\n"
      "#else\n#define HS_FL_INLINE static inline HS_FL_ATTR\n#endif\n\n")
    w("#ifndef HS_FL_PIECES_DEFINED\n#define HS_FL_PIECES_DEFINED\n")
    w("/* Structured kinematic pieces of one blade (see tools/derive_flaplag.py):\n"
      " *   HP     = P0 + r P1                      (position wrt hub centre, F_HB)\n"
      " *   dP/dbeta = r dB1,  dP/dzeta = dZ0 + r dZ1\n"
      " *   a      = sum_m m (a_m0 + r a_m1) + beta_ddot dP/dbeta + zeta_ddot dP/dzeta\n"
      " *            + sum_k acc_k (g0[k] + r g1[k]),\n"
      " *   m in {1 (c), beta_dot (b), zeta_dot (z), beta_dot^2 (bb), beta_dot zeta_dot (bz),\n"
      " *         zeta_dot^2 (zz)},  acc = (udot, vdot, wdot, pdot, qdot, rdot, Omegadot). */\n")
    w("typedef struct hs_fl_pieces {\n")
    w("    double P0[3], P1[3], dB1[3], dZ0[3], dZ1[3];\n")
    w("    double " + ", ".join(f"a_{nm}0[3], a_{nm}1[3]" for nm, _ in RATE_MONOMIALS) + ";\n")
    w("    double g0[7][3], g1[7][3];\n")
    w("} hs_fl_pieces_t;\n#endif\n\n")
    w("HS_FL_INLINE void HS_FL_FN(hs_fl_compute_pieces)(const hs_flaplag_in_t *in,\n"
      "                                               const hs_fl_trig_t *sc, hs_fl_pieces_t *k)\n{\n")
    w(_unpack([e for _, e in repl] + list(red)))
    for sym, e in repl:
        w(f"    const double {sym.name} = {ccode(e)};\n")
    for (lv, _), e in zip(var_layout, red):
        w(f"    {lv} = {ccode(e)};\n")
    w("    /* constant entries */\n")
    for lv, e in const_layout:
        w(f"    {lv} = {ccode(sp.Float(e) if e != 0 else sp.Float(0.0))};\n")
    w("}\n\n")

    def fmt_stage2(lines, indent="    "):
        out = []
        for lv, e in lines:
            out.append(f"{indent}{lv} = {ccode(e)};\n")
        return "".join(out)

    # flap-lag terms from the pieces
    w("HS_FL_INLINE void HS_FL_FN(hs_fl_terms)(const hs_flaplag_in_t *in, const hs_fl_trig_t *sc,\n"
      "                                      const hs_fl_pieces_t *k, hs_flaplag_out_t *out)\n{\n")
    w(_unpack([e for _, e in wdefs + ar_defs + a_terms + terms]))
    w("    double Wb0[3], Wb1[3], Wz0[3], Wz1[3], ar0[3], ar1[3];\n")
    w("    /* weights: int (d0 + r d1)(1, r) dm for d = dP/dbeta (Wb) and dP/dzeta (Wz) */\n")
    for nm, vec in wdefs:
        for i in range(3):
            w(f"    {nm}[{i}] = {ccode(vec[i])};\n")
    w("    /* rate part of a common to both equations (centrifugal, body motion, quadratic rates) */\n")
    for nm, vec in ar_defs:
        for i in range(3):
            w(f"    {nm}[{i}] = {ccode(vec[i])};\n")
    w("    /* mass matrix (closed form; equal to the structured integral, checked in the generator) */\n")
    w(fmt_stage2(a_terms))
    w("    /* coupling to body accelerations and Omegadot: G = d LHS / d acc */\n")
    w(fmt_stage2(terms[:14]))
    w("    /* gyroscopic coefficients (the beta_dot-linear part of LHS_beta and the\n"
      "       zeta_dot-linear part of LHS_zeta vanish identically: skew symmetry) */\n")
    w(fmt_stage2(terms[14:16]))
    w("    /* everything else, with the supplied accelerations */\n")
    w(fmt_stage2(terms[16:]))
    w("}\n\n")

    # inertial load from the pieces
    w("HS_FL_INLINE void HS_FL_FN(hs_fl_inertia)(const hs_flaplag_in_t *in, const hs_fl_trig_t *sc,\n"
      "                                        const hs_fl_pieces_t *k, hs_blade_inertia_t *out)\n{\n")
    unpack_load = _unpack([e for _, e in load_a + load_out])
    w(unpack_load)
    if "sc->" not in unpack_load:
        w("    (void)sc;   /* the load's assembly uses no angle directly */\n")
    w("    double ar0[3], ar1[3];\n")
    w("    /* rate part of the inertial acceleration a = ar0 + r ar1 (accelerations zero) */\n")
    for nm, vec in load_a:
        for i in range(3):
            w(f"    {nm}[{i}] = {ccode(vec[i])};\n")
    w("    /* (int a dm, int HP x a dm about the hub centre) of the rate part, then per unit\n"
      "       acceleration (udot, vdot, wdot, pdot, qdot, rdot, Omegadot, beta_ddot, zeta_ddot) */\n")
    w(fmt_stage2(load_out))
    w("}\n\n")
    # the lane loop (lanes.c)
    w("#ifdef HS_FL_LANES\n")
    w("/* hs_blade_dynamics_terms of lanes [0, L->n) of L (flaplag_gen.h), one lane a\n"
      " * blade, the loop vectorised across the lanes by the compiler. */\n")
    w("HS_FL_INLINE void HS_FL_FN(hs_fl_lanes_run)(\n"
      "    int n, const size_t ld, const double *restrict Lin, const double *restrict Lsc,\n"
      "    double *restrict Lfl, double *restrict Lbi)\n{\n")
    w("    for (int l = 0; l < n; ++l) {\n")
    w("        hs_flaplag_in_t in;\n        hs_fl_trig_t sc;\n        hs_fl_pieces_t k;\n"
      "        hs_flaplag_out_t fl;\n        hs_blade_inertia_t bi;\n")
    for i, nm in enumerate(IN_FIELDS):
        w(f"        in.{nm} = Lin[{i} * ld + l];\n")
    for i, nm in enumerate(f"{sc}_{a}" for a in ANGLES for sc in ("s", "c")):
        w(f"        sc.{nm} = Lsc[{i} * ld + l];\n")
    w("        HS_FL_FN(hs_fl_compute_pieces)(&in, &sc, &k);\n"
      "        HS_FL_FN(hs_fl_terms)(&in, &sc, &k, &fl);\n"
      "        HS_FL_FN(hs_fl_inertia)(&in, &sc, &k, &bi);\n")
    for i, nm in enumerate(FL_FIELDS):
        w(f"        Lfl[{i} * ld + l] = fl.{nm};\n")
    for i, nm in enumerate(INERTIA_FIELDS):
        w(f"        Lbi[{i} * ld + l] = bi.{nm};\n")
    w("    }\n}\n\n")
    w("/* The loop for the two row strides in use as constants (GCC vectorises it\n"
      " * only when the stride is one), any other at run time. */\n")
    w("static HS_FL_ATTR void HS_FL_FN(hs_fl_lanes)(hs_fl_lanes_t *L)\n{\n"
      "    if (L->ld == HS_FL_LANES_CAP)\n"
      "        HS_FL_FN(hs_fl_lanes_run)(L->n, HS_FL_LANES_CAP, L->in, L->sc, L->fl, L->inertia);\n"
      "    else if (L->ld == HS_FL_LANES_ONE)\n"
      "        HS_FL_FN(hs_fl_lanes_run)(L->n, HS_FL_LANES_ONE, L->in, L->sc, L->fl, L->inertia);\n"
      "    else\n"
      "        HS_FL_FN(hs_fl_lanes_run)(L->n, L->ld, L->in, L->sc, L->fl, L->inertia);\n}\n")
    w("#endif\n\n#undef HS_FL_INLINE\n")
    inc_text = "".join(L)

    # entry points: the pieces (the blade kinematics) computed once per call
    L = []
    w = L.append
    w(_banner("c"))
    w('#include "flaplag_gen.h"\n')
    w("#include <math.h>\n#include <stddef.h>\n\n")
    w('#include "flaplag_gen.inc"\n\n')
    w("void hs_flaplag_trig(const hs_flaplag_in_t *in, hs_fl_trig_t *sc)\n{\n")
    for a in ANGLES:
        w(f"    sc->s_{a} = sin(in->{a});\n    sc->c_{a} = cos(in->{a});\n")
    w("}\n\n")
    w("void hs_flaplag_terms(const hs_flaplag_in_t *in, hs_flaplag_out_t *out)\n{\n"
      "    hs_fl_trig_t sc;\n    hs_fl_pieces_t k;\n"
      "    hs_flaplag_trig(in, &sc);\n    hs_fl_compute_pieces(in, &sc, &k);\n"
      "    hs_fl_terms(in, &sc, &k, out);\n}\n\n")
    w("void hs_blade_inertial_terms(const hs_flaplag_in_t *in, hs_blade_inertia_t *out)\n{\n"
      "    hs_fl_trig_t sc;\n    hs_fl_pieces_t k;\n"
      "    hs_flaplag_trig(in, &sc);\n    hs_fl_compute_pieces(in, &sc, &k);\n"
      "    hs_fl_inertia(in, &sc, &k, out);\n}\n\n")
    w("void hs_blade_dynamics_terms(const hs_flaplag_in_t *in, const hs_fl_trig_t *sc,\n"
      "                             hs_flaplag_out_t *fl, hs_blade_inertia_t *inertia)\n{\n"
      "    hs_fl_pieces_t k;\n"
      "    hs_fl_compute_pieces(in, sc, &k);\n"
      "    if (fl != NULL) hs_fl_terms(in, sc, &k, fl);\n"
      "    hs_fl_inertia(in, sc, &k, inertia);\n}\n")
    c_text = "".join(L)
    h_text = _header(stats)
    c_text = c_text.replace("@STATS@", _stats_text(stats))
    inc_text = inc_text.replace("@STATS@", _stats_text(stats))
    return c_text, h_text, inc_text, stats


def _unpack(exprs):
    """C declarations for the inputs (and the trig values, from the caller's sc) that
    exprs use, in field order."""
    used = set()
    for e in exprs:
        used |= sp.sympify(e).free_symbols
    lines = [f"    const double {n} = in->{n};\n" for n in IN_FIELDS if S[n] in used]
    for a in ANGLES:
        for sym in (TRIG[sp.sin(S[a])], TRIG[sp.cos(S[a])]):
            if sym in used:
                lines.append(f"    const double {sym.name} = sc->{sym.name};\n")
    return "".join(lines)


def _stats_text(st):
    return (f" * Operation count (SymPy count_ops after CSE, incl. 8 sin/cos):\n"
            f" *   kinematic pieces            {st['ops_pieces']}\n"
            f" *   hs_flaplag_terms total      {st['ops_flaplag_terms']}\n"
            f" *   hs_blade_inertial_terms total {st['ops_blade_inertial_terms']}\n")


def _banner(kind):
    return ("/* Generated by tools/derive_flaplag.py -- do not edit. "
            "Regenerate with: python tools/derive_flaplag.py\n"
            f" * SymPy {sp.__version__}.\n"
            " *\n"
            " * Flap-lag equations of motion of one blade of the articulated\n"
            " * Pitch-Lag-Flap main rotor (paper Sections 3.3-3.4, Eqs. 9, 18, 25-37),\n"
            " * structured form LHS_q = int a . dP/dq dm; see the generator's docstring.\n"
            + ("@STATS@" if kind == "c" else "")
            + " */\n")


def _header(stats):
    fields = [
        ("double e_P, e_L, e_F, M_bl, C0, I_beta, Gamma;",
         "geometry and mass: hinge offsets [m], blade mass [kg], first and second mass\n"
         "       moments about the flap hinge [kg m], [kg m^2] (Eq. 37), Gamma = +1 CCW, -1 CW"),
        ("double x_H, y_H, z_H;", "hub centre wrt CG, body axes [m]"),
        ("double psi, theta, beta, zeta, beta_dot, zeta_dot;",
         "blade azimuth, pitch, flap, lag [rad]; flap and lag rates [rad/s].  theta is\n"
         "       held constant (theta_dot = 0) and not differentiated wrt beta, zeta, even\n"
         "       when it contains pitch-flap / pitch-lag coupling"),
        ("double u, v, w, p, q, r, Omega;",
         "body velocity [m/s], body rates [rad/s], rotor speed d(psi)/dt [rad/s]"),
        ("double udot, vdot, wdot, pdot, qdot, rdot, Omegadot;",
         "time derivatives of the above, used in F1, F2 (not in hs_blade_inertial_terms)"),
    ]
    t = []
    t.append(_banner("h"))
    t.append("#ifndef HS_FLAPLAG_GEN_H\n#define HS_FLAPLAG_GEN_H\n\n#include <stddef.h>\n\n")
    t.append("/* Operation count of the generated code (SymPy count_ops after CSE, incl. 8 sin/cos):\n"
             f" *   hs_flaplag_terms {stats['ops_flaplag_terms']}, "
             f"hs_blade_inertial_terms {stats['ops_blade_inertial_terms']}. */\n\n")
    t.append("#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n")
    t.append("/* Inputs for one blade.  All quantities in F_HB = body axes (x fwd, y right,\n"
             " * z down), zero shaft tilt. */\n")
    t.append("typedef struct hs_flaplag_in {\n")
    for decl, com in fields:
        t.append(f"    {decl}\n        /* {com} */\n")
    t.append("} hs_flaplag_in_t;\n\n")
    t.append("/* Lagrange left-hand sides (paper Eqs. 25, 35-36):\n"
             " *   LHS_beta = A11 beta_ddot + A12 zeta_ddot + B12 zeta_dot + F1\n"
             " *   LHS_zeta = A21 beta_ddot + A22 zeta_ddot + B21 beta_dot + F2\n"
             " * and the equations of motion are LHS_beta = Q_beta, LHS_zeta = Q_zeta.\n"
             " * F1, F2 include G1 . acc, G2 . acc with acc = (udot, vdot, wdot, pdot, qdot,\n"
             " * rdot, Omegadot) taken from the input; G1[k], G2[k] = d LHS / d acc_k. */\n")
    t.append("typedef struct hs_flaplag_out {\n"
             "    double A11, A12, A21, A22, B12, B21, F1, F2, G1[7], G2[7];\n"
             "} hs_flaplag_out_t;\n\n")
    t.append("/* Mass matrix, gyroscopic coefficients, remaining terms and acceleration\n"
             " * couplings of one blade.  No allocation, no global state. */\n")
    t.append("void hs_flaplag_terms(const hs_flaplag_in_t *in, hs_flaplag_out_t *out);\n\n")
    t.append("/* Inertial load of one blade, affine in the accelerations: with a the inertial\n"
             " * acceleration of the blade element (F_HB) and\n"
             " *   L = (int a dm, int HP x a dm about the hub centre H)   (6-vector, F_HB)\n"
             " *   L = L0 + sum_k acc_k Lacc[k] + beta_ddot Lb + zeta_ddot Lz,\n"
             " * acc = (udot, vdot, wdot, pdot, qdot, rdot, Omegadot); L0 holds the rate terms\n"
             " * (the input's accelerations are not used).  The inertial load the blade\n"
             " * applies to the hub is -L (d'Alembert).  The same coefficients are the\n"
             " * blade's share of the coupled mass matrix of body, blades and rotor speed. */\n")
    t.append("typedef struct hs_blade_inertia {\n"
             "    double L0[6], Lacc[7][6], Lb[6], Lz[6];\n"
             "} hs_blade_inertia_t;\n\n")
    t.append("void hs_blade_inertial_terms(const hs_flaplag_in_t *in, hs_blade_inertia_t *out);\n\n")
    t.append("/* sin and cos of the four angles of the input (psi, theta, beta, zeta). */\n")
    t.append("typedef struct hs_fl_trig {\n    double "
             + ", ".join(f"s_{a}, c_{a}" for a in ANGLES) + ";\n} hs_fl_trig_t;\n\n")
    t.append("void hs_flaplag_trig(const hs_flaplag_in_t *in, hs_fl_trig_t *sc);\n\n")
    t.append("/* Both of the above from one evaluation of the blade kinematics, with the\n"
             " * caller's sin and cos of the angles (sc: as hs_flaplag_trig computes them;\n"
             " * the same numbers give the same bits as the two calls).  fl may be NULL\n"
             " * (the inertial load only). */\n")
    t.append("void hs_blade_dynamics_terms(const hs_flaplag_in_t *in, const hs_fl_trig_t *sc,\n"
             "                             hs_flaplag_out_t *fl, hs_blade_inertia_t *inertia);\n\n")
    nrows = len(IN_FIELDS) + 2 * len(ANGLES) + len(FL_FIELDS) + len(INERTIA_FIELDS)
    t.append("/* Many blades at once (lanes.c): lane l's input fields at in[r ld + l]\n"
             " * (those of hs_flaplag_in_t, in order), its sines and cosines at\n"
             " * sc[r ld + l] (hs_fl_trig_t's), its outputs at fl[r ld + l]\n"
             " * (hs_flaplag_out_t's, G1 and G2 entry by entry) and inertia[r ld + l]\n"
             " * (hs_blade_inertia_t's, row by row); n <= ld lanes in use.  The rows\n"
             " * lie in one store of HS_FL_LANES_NROWS rows (hs_fl_lanes_bind). */\n")
    t.append("typedef struct hs_fl_lanes {\n"
             "    double *in, *sc, *fl, *inertia;\n"
             "    size_t ld;\n"
             "    int n;\n} hs_fl_lanes_t;\n\n")
    t.append(f"#define HS_FL_LANES_NROWS {nrows}\n")
    t.append("/* The row stride of the batch's blocks: HS_LANE_VEHICLES x HS_MAX_BLADES (lanes.h)\n"
             " * blades, padded by one cache line so that a lane's entries of consecutive\n"
             " * rows spread over the L1 cache's sets */\n")
    t.append(f"#define HS_FL_LANES_CAP {FL_LANES_CAP}\n")
    t.append("/* ... and that of one vehicle's blades (HS_MAX_BLADES, main_rotor.c) */\n")
    t.append(f"#define HS_FL_LANES_ONE {FL_LANES_ONE}\n\n")
    t.append("/* Point L's rows into store, HS_FL_LANES_NROWS rows of ld doubles; n = 0. */\n")
    t.append("static inline void hs_fl_lanes_bind(hs_fl_lanes_t *L, double *store, size_t ld)\n{\n"
             "    L->in = store;\n"
             f"    L->sc = store + {len(IN_FIELDS)} * ld;\n"
             f"    L->fl = store + {len(IN_FIELDS) + 2 * len(ANGLES)} * ld;\n"
             f"    L->inertia = store + {len(IN_FIELDS) + 2 * len(ANGLES) + len(FL_FIELDS)} * ld;\n"
             "    L->ld = ld;\n    L->n = 0;\n}\n\n")
    t.append("/* Lane l's inputs from one blade's structs, its outputs into them. */\n")
    t.append("static inline void hs_fl_lanes_put(hs_fl_lanes_t *L, int l, const hs_flaplag_in_t *in,\n"
             "                                   const hs_fl_trig_t *sc)\n{\n"
             "    const size_t ld = L->ld, j = (size_t)l;\n")
    for i, nm in enumerate(IN_FIELDS):
        t.append(f"    L->in[{i} * ld + j] = in->{nm};\n")
    for i, nm in enumerate(f"{c}_{a}" for a in ANGLES for c in ("s", "c")):
        t.append(f"    L->sc[{i} * ld + j] = sc->{nm};\n")
    t.append("}\n\n")
    t.append("static inline void hs_fl_lanes_get(const hs_fl_lanes_t *L, int l, hs_flaplag_out_t *fl,\n"
             "                                   hs_blade_inertia_t *inertia)\n{\n"
             "    const size_t ld = L->ld, j = (size_t)l;\n")
    for i, nm in enumerate(FL_FIELDS):
        t.append(f"    fl->{nm} = L->fl[{i} * ld + j];\n")
    for i, nm in enumerate(INERTIA_FIELDS):
        t.append(f"    inertia->{nm} = L->inertia[{i} * ld + j];\n")
    t.append("}\n\n")
    t.append("#ifdef __cplusplus\n}\n#endif\n\n#endif /* HS_FLAPLAG_GEN_H */\n")
    return "".join(t)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="exit 1 if csrc/flaplag_gen.{c,h,inc} differ from a fresh generation")
    args = ap.parse_args(argv)
    c_text, h_text, inc_text, stats = generate()
    outputs = ((OUT_C, c_text), (OUT_H, h_text), (OUT_INC, inc_text))
    if args.check:
        stale = False
        for path, text in outputs:
            old = path.read_text() if path.exists() else ""
            if old != text:
                stale = True
                sys.stdout.writelines(difflib.unified_diff(
                    old.splitlines(True), text.splitlines(True),
                    fromfile=f"{path.relative_to(ROOT)} (committed)",
                    tofile=f"{path.relative_to(ROOT)} (generated)"))
        if stale:
            print("generated flap-lag code is stale: run python tools/derive_flaplag.py",
                  file=sys.stderr)
            return 1
        print("csrc/flaplag_gen.{c,h,inc} are current")
        return 0
    for path, text in outputs:
        path.write_text(text)
    print(f"wrote csrc/flaplag_gen.{{c,h,inc}}; ops: {stats}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
