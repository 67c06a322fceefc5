/* blade_kinematics_lanes.inc - the kinematics of many blades at once (paper
 * Eqs. 9, 18, 20-22; DESIGN.md Section 4), in the blade lanes (lanes.h),
 * included by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 *
 * Per lane (one blade), from the flap-lag input rows (hinge offsets, Gamma,
 * hub position, rates, body motion and rotor speed in F_HB), the sines and
 * cosines of the blade's azimuth, pitch, flap and lag angles, and the wind in
 * F_HB:
 *  - T_bl = T6 Ry(theta) Rz(zeta) Rx(-beta), T6 the azimuth frame (F_HB to
 *    the rotating frame, Gamma the sense of rotation), and the derivatives of
 *    the blade's position P = P0 + r P1 with respect to psi, beta and zeta;
 *  - P0 (the inboard point: lag, flap and pitch hinge offsets e_F, e_L, e_P),
 *    P1 (the span axis), their rates relative to the body (Pd0, Pd1: Omega
 *    d/dpsi, beta_dot d/dbeta, zeta_dot d/dzeta), the inertial velocity
 *    V = V_b + dP/dt + omega x (r_H + P) (Eq. 18) as V0 + r V1;
 *  - the air velocity in the blade's own frame without the induced flow,
 *    T_bl^T (V0 - wind) + r T_bl^T V1 (x and z components; the spanwise flow
 *    is ignored, Section 3.1), the blade-element lanes' U0 and U1.
 * One loop over the lanes, its body the same expressions for every lane and
 * every kernel (no FMA contraction: the same bits), vectorised across the
 * lanes; the caller's row stride a constant in the two instantiations the
 * model uses (the batch's blocks and one vehicle), where the compiler
 * vectorises the loop. */
#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)
/* GCC 12's basic-block vectoriser fuses the rotations' a c - b s, a s + b c
 * pairs into fused multiply-add-subtract instructions where the instruction
 * set has them (AVX-512, AVX2 with FMA) although ISO C mode forbids the
 * contraction (seen at -O2, where the loop is not vectorised across the
 * lanes: the AVX-512 kernel then differed from the others in the last bit):
 * it is switched off for these functions */
#if defined(__GNUC__) && !defined(__clang__)
#define HS_BK_NOSLP __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define HS_BK_NOSLP
#endif
#if defined(__GNUC__) || defined(__clang__)
#define HS_BK_INLINE static inline __attribute__((always_inline)) HS_BK_NOSLP HS_KATTR
#else
#define HS_BK_INLINE static inline HS_KATTR
#endif

/* C = A Ry(c, s), A Rz, A dRz/dzeta, A Rx(-beta) (row-major 3 x 3) */
HS_BK_INLINE void HS_KFN(bk_mul_Ry)(const double A[9], double c, double s, double C[9])
{
    for (int i = 0; i < 3; ++i) {
        const double a0 = A[3 * i], a1 = A[3 * i + 1], a2 = A[3 * i + 2];
        C[3 * i] = a0 * c - a2 * s;
        C[3 * i + 1] = a1;
        C[3 * i + 2] = a0 * s + a2 * c;
    }
}

HS_BK_INLINE void HS_KFN(bk_mul_Rz)(const double A[9], double c, double s, double C[9])
{
    for (int i = 0; i < 3; ++i) {
        const double a0 = A[3 * i], a1 = A[3 * i + 1], a2 = A[3 * i + 2];
        C[3 * i] = a0 * c + a1 * s;
        C[3 * i + 1] = a1 * c - a0 * s;
        C[3 * i + 2] = a2;
    }
}

HS_BK_INLINE void HS_KFN(bk_mul_dRz)(const double A[9], double c, double s, double C[9])
{
    for (int i = 0; i < 3; ++i) {
        const double a0 = A[3 * i], a1 = A[3 * i + 1];
        C[3 * i] = a1 * c - a0 * s;
        C[3 * i + 1] = -(a0 * c) - a1 * s;
        C[3 * i + 2] = 0.0;
    }
}

HS_BK_INLINE void HS_KFN(bk_mul_Rxm)(const double A[9], double c, double s, double C[9])
{
    for (int i = 0; i < 3; ++i) {
        const double a0 = A[3 * i], a1 = A[3 * i + 1], a2 = A[3 * i + 2];
        C[3 * i] = a0;
        C[3 * i + 1] = a1 * c - a2 * s;
        C[3 * i + 2] = a1 * s + a2 * c;
    }
}

HS_BK_INLINE void HS_KFN(bk_mv)(const double T[9], const double x[3], double y[3])
{
    y[0] = T[0] * x[0] + T[1] * x[1] + T[2] * x[2];
    y[1] = T[3] * x[0] + T[4] * x[1] + T[5] * x[2];
    y[2] = T[6] * x[0] + T[7] * x[1] + T[8] * x[2];
}

HS_BK_INLINE void HS_KFN(bk_cross)(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* lanes [0, n) of rows, row r of lane j at rows[r ld + j] */
HS_BK_INLINE void HS_KFN(bk_body)(double *const rows, const size_t ld, const int n)
{
#define BR(r) rows[(size_t)(r) * ld + (size_t)j]
    for (int j = 0; j < n; ++j) {
        const double eP = BR(0), eL = BR(1), eF = BR(2), G = BR(6);
        const double rHp[3] = {BR(7), BR(8), BR(9)};
        const double bd = BR(14), zd = BR(15), Om = BR(22);
        const double Vb[3] = {BR(16), BR(17), BR(18)}, om[3] = {BR(19), BR(20), BR(21)};
        const double sp = BR(30), cp = BR(31), st = BR(32), ct = BR(33);
        const double sb = BR(34), cb = BR(35), sz = BR(36), cz = BR(37);
        const double T6[9] = {sp, -cp, 0.0, G * cp, G * sp, 0.0, 0.0, 0.0, 1.0};
        const double dT6[9] = {cp, sp, 0.0, -G * sp, G * cp, 0.0, 0.0, 0.0, 0.0};
        const double Ry[9] = {ct, 0.0, st, 0.0, 1.0, 0.0, -st, 0.0, ct};
        const double Rz[9] = {cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0};
        /* T6 Ry, T6 Ry Rz, their psi derivatives, the zeta derivative, T_bl */
        double T6y[9], T6yz[9], dT6y[9], dT6yz[9], T6ydz[9], T[9];
        HS_KFN(bk_mul_Ry)(T6, ct, st, T6y);
        HS_KFN(bk_mul_Rz)(T6y, cz, sz, T6yz);
        HS_KFN(bk_mul_Ry)(dT6, ct, st, dT6y);
        HS_KFN(bk_mul_Rz)(dT6y, cz, sz, dT6yz);
        HS_KFN(bk_mul_dRz)(T6y, cz, sz, T6ydz);
        HS_KFN(bk_mul_Rxm)(T6yz, cb, sb, T);
        const double eb[3] = {0.0, cb, -sb};     /* Rx(-beta) (0, 1, 0) */
        const double deb[3] = {0.0, -sb, -cb};   /* d/dbeta */
        const double yF[3] = {0.0, eF, 0.0};
        /* the inboard point (r = 0) in frame 6 before T6: Ry (Rz (0,eF,0) + (0,eL,0)) + (0,eP,0) */
        double tmp[3], in6[3];
        HS_KFN(bk_mv)(Rz, yF, tmp);
        tmp[1] += eL;
        HS_KFN(bk_mv)(Ry, tmp, in6);
        in6[1] += eP;
        double P0[3], P1[3], db1[3], dz0[3], dz1[3], dpsi0[3], dpsi1[3];
        HS_KFN(bk_mv)(T6, in6, P0);
        HS_KFN(bk_mv)(T6yz, eb, P1);
        HS_KFN(bk_mv)(T6yz, deb, db1);
        HS_KFN(bk_mv)(T6ydz, yF, dz0);
        HS_KFN(bk_mv)(T6ydz, eb, dz1);
        HS_KFN(bk_mv)(dT6, in6, dpsi0);
        HS_KFN(bk_mv)(dT6yz, eb, dpsi1);
        double Pd0[3], Pd1[3], V0[3], V1[3], wxr[3];
        const double rH[3] = {rHp[0] + P0[0], rHp[1] + P0[1], rHp[2] + P0[2]};
        for (int i = 0; i < 3; ++i) {
            Pd0[i] = Om * dpsi0[i] + zd * dz0[i];
            Pd1[i] = Om * dpsi1[i] + bd * db1[i] + zd * dz1[i];
        }
        /* Eq. 18: V = V_b + dP/dt|_HB + omega x (GH + HP) */
        HS_KFN(bk_cross)(om, rH, wxr);
        for (int i = 0; i < 3; ++i) V0[i] = Vb[i] + Pd0[i] + wxr[i];
        HS_KFN(bk_cross)(om, P1, wxr);
        for (int i = 0; i < 3; ++i) V1[i] = Pd1[i] + wxr[i];
        /* the air velocity in the blade frame: T^T (V0 - wind), T^T V1 (x, z) */
        const double V0w[3] = {V0[0] - BR(HS_BL_WIND), V0[1] - BR(HS_BL_WIND + 1),
                               V0[2] - BR(HS_BL_WIND + 2)};
        BR(HS_BL_AIR) = T[0] * V0w[0] + T[3] * V0w[1] + T[6] * V0w[2];
        BR(HS_BL_AIR + 1) = T[2] * V0w[0] + T[5] * V0w[1] + T[8] * V0w[2];
        BR(HS_BL_AIR + 2) = T[0] * V1[0] + T[3] * V1[1] + T[6] * V1[2];
        BR(HS_BL_AIR + 3) = T[2] * V1[0] + T[5] * V1[1] + T[8] * V1[2];
        for (int i = 0; i < 9; ++i) BR(HS_BL_KIN + i) = T[i];
        for (int i = 0; i < 3; ++i) {
            BR(HS_BL_KIN + 9 + i) = P0[i];
            BR(HS_BL_KIN + 12 + i) = P1[i];
            BR(HS_BL_KIN + 15 + i) = Pd0[i];
            BR(HS_BL_KIN + 18 + i) = Pd1[i];
            BR(HS_BL_KIN + 21 + i) = V0[i];
            BR(HS_BL_KIN + 24 + i) = V1[i];
            BR(HS_BL_KIN + 27 + i) = db1[i];
            BR(HS_BL_KIN + 30 + i) = dz0[i];
            BR(HS_BL_KIN + 33 + i) = dz1[i];
        }
    }
#undef BR
}

/* the two row strides the model uses, as constants */
static HS_BK_NOSLP HS_KATTR void HS_KFN(bk_lanes_block)(double *rows, int n)
{
    HS_KFN(bk_body)(rows, HS_FL_LANES_CAP, n);
}

static HS_BK_NOSLP HS_KATTR void HS_KFN(bk_lanes_one)(double *rows, int n)
{
    HS_KFN(bk_body)(rows, HS_FL_LANES_ONE, n);
}

static HS_BK_NOSLP HS_KATTR void HS_KFN(bk_lanes_any)(double *rows, size_t ld, int n)
{
    HS_KFN(bk_body)(rows, ld, n);
}

#undef HS_BK_INLINE
#undef HS_BK_NOSLP
#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
