/* coupled_blades_lanes.inc - the blades' shares of the coupled linear system
 * A z = b of main_rotor.c, for many vehicles at once (lanes.h,
 * hs_cb_lanes_t), included by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 *
 * Blade k of every vehicle contributes, from its generated flap-lag terms
 * (flaplag_gen.h; Eqs. 25-35 and the blade's inertial load):
 * - to the Newton-Euler rows of the vehicle about O (rows 0-5) and to the
 *   rotor-azimuth row (6), the columns of its inertial load, one for each
 *   unknown acceleration (u, v, w, p, q, r dot, Omega dot, then its own
 *   flap and lag): the force, its moment about O (r_H x F + M) and -Gamma
 *   times its moment about the shaft; the load at zero accelerations, L0,
 *   to the right-hand side with the opposite sign;
 * - its own two rows, the Lagrange equations of its flap and lag (Eq. 35):
 *   A [bdd, zdd] + G acc = Q - B rates - F (frozen blades: bdd = zdd = 0).
 * The body's own entries are added afterwards (hs_main_rotor_eval), in the
 * same order on both paths: the single vehicle runs this same code with one
 * lane (main_rotor.c).
 *
 * Each entry is its own loop across the vehicles (one output stream, inputs
 * read-only), so the compiler vectorises every loop; the blades are taken in
 * order 0, 1, ... as the accumulations of one vehicle require.  cb_one is the
 * same code for one vehicle, its loops gone (na a constant). */
#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)
#if defined(__GNUC__) || defined(__clang__)
#define HS_CB_INLINE static inline __attribute__((always_inline)) HS_KATTR
#else
#define HS_CB_INLINE static inline HS_KATTR
#endif

/* Every entry of A and z (lanes j < na) is written, none read before it is:
 * the first write of an accumulated entry (blade 0's, in rows 0-6) stores
 * 0.0 + v (0.0 - v), the bits that adding v to a zeroed entry gives (the
 * sign of a zero included), so the callers zero nothing; the entries no
 * blade loads (the other blades' columns in a blade's rows; a frozen blade's
 * rows but their diagonal) are set to zero. */
#define HS_CB_ACC(first, a, EXPR)                                              \
    do {                                                                       \
        if (first)                                                             \
            for (int j = 0; j < na; ++j) (a)[j] = 0.0 + (EXPR);                \
        else                                                                   \
            for (int j = 0; j < na; ++j) (a)[j] += (EXPR);                     \
    } while (0)
#define HS_CB_SUB(first, b, EXPR)                                              \
    do {                                                                       \
        if (first)                                                             \
            for (int j = 0; j < na; ++j) (b)[j] = 0.0 - (EXPR);                \
        else                                                                   \
            for (int j = 0; j < na; ++j) (b)[j] -= (EXPR);                     \
    } while (0)

/* the kernel for na lanes, rows ld apart, blade k's rows from fl + k kfl,
 * inertia + k kin, q + k kq, entries sA apart (constants in cb_one: no loops
 * and no index arithmetic left) */
HS_CB_INLINE void HS_KFN(cb_body)(
    const hs_cb_lanes_t *c, const int na, const int nb, const size_t ld, const size_t kfl,
    const size_t kin, const size_t kq, const size_t sA)
{
    const int n = 7 + 2 * nb;
    const double G = c->G, r0 = c->rH[0], r1 = c->rH[1], r2 = c->rH[2];
    double *const A = c->A, *const z = c->z;
    for (int k = 0; k < nb; ++k) {
        const int first = k == 0;   /* the first load of rows 0-6's accelerations' columns */
        const int cb = 7 + 2 * k, cz = cb + 1;
        const int idx[9] = {0, 1, 2, 3, 4, 5, 6, cb, cz};
        const double *const in = c->inertia + (size_t)k * kin;
        const double *const fl = c->fl + (size_t)k * kfl;
        /* the columns of its load: Lacc[0..6], Lb, Lz at inertia rows 6 + 6 c
         * (its own columns, 7 and 8, no other blade loads) */
        for (int col = 0; col < 9; ++col) {
            const int f = first || col >= 7;
            const double *restrict Lc = in + (size_t)(6 + 6 * col) * ld;   /* component i at Lc + i ld */
            double *restrict a;
            for (int i = 0; i < 3; ++i) {   /* the force */
                const double *restrict Li = Lc + (size_t)i * ld;
                a = A + (size_t)(i * n + idx[col]) * sA;
                HS_CB_ACC(f, a, Li[j]);
            }
            /* its moment about O: (r_H x F)_i + M_i (hs_cross's products, frames.h) */
            a = A + (size_t)(3 * n + idx[col]) * sA;
            HS_CB_ACC(f, a, (r1 * Lc[2 * ld + j] - r2 * Lc[ld + j]) + Lc[3 * ld + j]);
            a = A + (size_t)(4 * n + idx[col]) * sA;
            HS_CB_ACC(f, a, (r2 * Lc[j] - r0 * Lc[2 * ld + j]) + Lc[4 * ld + j]);
            a = A + (size_t)(5 * n + idx[col]) * sA;
            HS_CB_ACC(f, a, (r0 * Lc[ld + j] - r1 * Lc[j]) + Lc[5 * ld + j]);
            a = A + (size_t)(6 * n + idx[col]) * sA;   /* the rotor azimuth */
            HS_CB_ACC(f, a, -G * Lc[5 * ld + j]);
        }
        /* L0 (inertia rows 0-5) to the right-hand side */
        {
            const double *restrict L0 = in;
            double *restrict b;
            for (int i = 0; i < 3; ++i) {
                const double *restrict Li = L0 + (size_t)i * ld;
                b = z + (size_t)i * sA;
                HS_CB_SUB(first, b, Li[j]);
            }
            b = z + 3 * sA;
            HS_CB_SUB(first, b, (r1 * L0[2 * ld + j] - r2 * L0[ld + j]) + L0[3 * ld + j]);
            b = z + 4 * sA;
            HS_CB_SUB(first, b, (r2 * L0[j] - r0 * L0[2 * ld + j]) + L0[4 * ld + j]);
            b = z + 5 * sA;
            HS_CB_SUB(first, b, (r0 * L0[ld + j] - r1 * L0[j]) + L0[5 * ld + j]);
            b = z + 6 * sA;
            HS_CB_ACC(first, b, G * L0[5 * ld + j]);
        }
        /* the blade's own rows: A [bdd, zdd] + G acc = Q - B rates - F (Eq. 35) */
        double *restrict ab = A + (size_t)(cb * n) * sA, *restrict az = A + (size_t)(cz * n) * sA;
        if (c->dyn) {
            for (int col = 0; col < 7; ++col) {   /* G1, G2 at fl rows 8 + col, 15 + col */
                double *restrict a1 = ab + (size_t)idx[col] * sA, *restrict a2 = az + (size_t)idx[col] * sA;
                const double *restrict g1 = fl + (size_t)(8 + col) * ld;
                const double *restrict g2 = fl + (size_t)(15 + col) * ld;
                for (int j = 0; j < na; ++j) a1[j] = g1[j];
                for (int j = 0; j < na; ++j) a2[j] = g2[j];
            }
            /* A11, A12, A21, A22 at fl rows 0-3 */
            double *restrict a = ab + (size_t)cb * sA;
            for (int j = 0; j < na; ++j) a[j] = fl[j];
            a = ab + (size_t)cz * sA;
            for (int j = 0; j < na; ++j) a[j] = fl[ld + j];
            a = az + (size_t)cb * sA;
            for (int j = 0; j < na; ++j) a[j] = fl[2 * ld + j];
            a = az + (size_t)cz * sA;
            for (int j = 0; j < na; ++j) a[j] = fl[3 * ld + j];
            /* the other blades' columns: zero */
            for (int e = 7; e < n; ++e) {
                if (e == cb || e == cz) continue;
                double *restrict a1 = ab + (size_t)e * sA, *restrict a2 = az + (size_t)e * sA;
                for (int j = 0; j < na; ++j) a1[j] = 0.0;
                for (int j = 0; j < na; ++j) a2[j] = 0.0;
            }
            /* Q - B rates - F: q rows Qb, Qz, beta_dot, zeta_dot; fl B12, B21, F1, F2 at 4-7 */
            const double *restrict q = c->q + (size_t)k * kq;
            double *restrict b = z + (size_t)cb * sA;
            for (int j = 0; j < na; ++j)
                b[j] = q[j] - fl[4 * ld + j] * q[3 * ld + j] - fl[6 * ld + j];
            b = z + (size_t)cz * sA;
            for (int j = 0; j < na; ++j)
                b[j] = q[ld + j] - fl[5 * ld + j] * q[2 * ld + j] - fl[7 * ld + j];
        } else {   /* blades frozen at their flap and lag angles: bdd = zdd = 0 */
            for (int e = 0; e < n; ++e) {
                double *restrict a1 = ab + (size_t)e * sA, *restrict a2 = az + (size_t)e * sA;
                const double d1 = e == cb ? 1.0 : 0.0, d2 = e == cz ? 1.0 : 0.0;
                for (int j = 0; j < na; ++j) a1[j] = d1;
                for (int j = 0; j < na; ++j) a2[j] = d2;
            }
            double *restrict b1 = z + (size_t)cb * sA, *restrict b2 = z + (size_t)cz * sA;
            for (int j = 0; j < na; ++j) b1[j] = 0.0;
            for (int j = 0; j < na; ++j) b2[j] = 0.0;
        }
    }
}
#undef HS_CB_ACC
#undef HS_CB_SUB

/* a full block (every lane a vehicle, the batch's strides) with its lane
 * count and strides compile-time constants, and for two blades its size too:
 * its loops of two vectors then run without loop control or index
 * arithmetic (the same expressions) */
static HS_KATTR void HS_KFN(cb_lanes)(const hs_cb_lanes_t *c)
{
    const size_t na = (size_t)c->na, L = HS_LANE_VEHICLES;
    if (na == L && c->ld == HS_FL_LANES_CAP && c->sA == L && c->nb == 2)
        HS_KFN(cb_body)(c, HS_LANE_VEHICLES, 2, HS_FL_LANES_CAP, L, L, L, L);
    else if (na == L && c->ld == HS_FL_LANES_CAP && c->sA == L)
        HS_KFN(cb_body)(c, HS_LANE_VEHICLES, c->nb, HS_FL_LANES_CAP, L, L, L, L);
    else
        HS_KFN(cb_body)(c, c->na, c->nb, c->ld, na, na, na, c->sA);
}

/* one vehicle (the single-vehicle derivative), the same expressions: rows
 * of HS_MAX_BLADES lanes, one a blade */
static HS_KATTR void HS_KFN(cb_one)(const hs_cb_lanes_t *c)
{
    HS_KFN(cb_body)(c, 1, c->nb, HS_MAX_BLADES, 1, 1, 1, 1);
}

#undef HS_CB_INLINE
#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
