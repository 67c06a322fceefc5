/* rotor_loads_lanes.inc - the main rotor's loads from its blades' lanes
 * (lanes.h, hs_rl_lanes_t), for many vehicles at once, included by lanes.c
 * once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 *
 * After the blades' aerodynamics (rows HS_BL_AERO: hs_blade_aero_t's fields),
 * per blade (lane k na + j: blade k of vehicle j):
 * - the generalized gravity forces int g . dP/dq dm (Eqs. 47-50 in exact
 *   form): Q_beta,g = C0 g . dbeta1, Q_zeta,g = M g . dzeta0 + C0 g . dzeta1
 *   (g: the vehicle's gravity acceleration in F_HB);
 * - the generalized loads of the coupled system's blade rows (Eq. 35):
 *   Q_beta = Q_beta,aero + Q_beta,g - K_D_beta beta_dot - K_S_beta (beta - beta_P),
 *   Q_zeta = Q_zeta,aero + Q_zeta,g - K_D_zeta zeta_dot - K_S_zeta zeta,
 *   then beta_dot and zeta_dot (hs_cb_lanes_t's q rows);
 * and per vehicle the sums over its blades, in blade order from zero: the
 * aerodynamic force and moment about the hub (F_HB) and the first-harmonic
 * thrust moments of the inflow forcing.  Every loop runs over the lanes, so
 * the compiler vectorises it; the single vehicle runs this code with one
 * lane a blade (main_rotor.c, hs_main_rotor_end), so the same bits. */
#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

#if defined(__GNUC__) || defined(__clang__)
#define HS_RL_INLINE static inline __attribute__((always_inline)) HS_KATTR
#else
#define HS_RL_INLINE static inline HS_KATTR
#endif

HS_RL_INLINE void HS_KFN(rl_body)(const hs_rl_lanes_t *c, const int na, const int nb,
                                  const size_t ld, const size_t lq, const size_t lv)
{
    const double M = c->M_bl, C0 = c->C0, KDb = c->K_D_beta, KSb = c->K_S_beta;
    const double bP = c->beta_P, KDz = c->K_D_zeta, KSz = c->K_S_zeta;
    const double *restrict g0 = c->g, *restrict g1 = c->g + lv, *restrict g2 = c->g + 2 * lv;
#define ROW(r) (c->rows + (size_t)(r) * ld + o)
    for (int k = 0; k < nb; ++k) {
        const size_t o = (size_t)k * (size_t)na;   /* blade k's lanes */
        const double *restrict db = ROW(HS_BL_KIN + 27), *restrict dz0 = ROW(HS_BL_KIN + 30);
        const double *restrict dz1 = ROW(HS_BL_KIN + 33);
        const double *restrict beta = ROW(12), *restrict zeta = ROW(13);
        const double *restrict bd = ROW(14), *restrict zd = ROW(15);
        const double *restrict Qba = ROW(HS_BL_AERO + 6), *restrict Qza = ROW(HS_BL_AERO + 7);
        double *restrict q0 = c->q + o, *restrict q1 = c->q + lq + o;
        double *restrict q2 = c->q + 2 * lq + o, *restrict q3 = c->q + 3 * lq + o;
        double *restrict gb = c->qg + o, *restrict gz = c->qg + lq + o;
        for (int j = 0; j < na; ++j) {
            /* the dot products g . d in the order g0 d0 + g1 d1 + g2 d2 */
            const double gdb = g0[j] * db[j] + g1[j] * db[ld + j] + g2[j] * db[2 * ld + j];
            const double gz0 = g0[j] * dz0[j] + g1[j] * dz0[ld + j] + g2[j] * dz0[2 * ld + j];
            const double gz1 = g0[j] * dz1[j] + g1[j] * dz1[ld + j] + g2[j] * dz1[2 * ld + j];
            const double Qgb = C0 * gdb, Qgz = M * gz0 + C0 * gz1;
            gb[j] = Qgb;
            gz[j] = Qgz;
            q0[j] = Qba[j] + Qgb - KDb * bd[j] - KSb * (beta[j] - bP);
            q1[j] = Qza[j] + Qgz - KDz * zd[j] - KSz * zeta[j];
            q2[j] = bd[j];
            q3[j] = zd[j];
        }
    }
    /* the sums over each vehicle's blades: F (3), M_hub (3), T_s, T_c */
    for (int r = 0; r < 8; ++r) {
        double *restrict s = c->sums + (size_t)r * lv;
        for (int j = 0; j < na; ++j) s[j] = 0.0;
        for (int k = 0; k < nb; ++k) {
            const size_t o = (size_t)k * (size_t)na;
            const double *restrict a = ROW(HS_BL_AERO + (r < 6 ? r : r + 2));   /* T_s, T_c: 8, 9 */
            for (int j = 0; j < na; ++j) s[j] += a[j];
        }
    }
#undef ROW
}

/* a full block of two-bladed rotors with the batch's strides: every count and
 * stride a constant (loops without control or index arithmetic; the same
 * expressions) */
static HS_KATTR void HS_KFN(rl_lanes)(const hs_rl_lanes_t *c)
{
    const size_t L = HS_LANE_VEHICLES;
    if (c->na == HS_LANE_VEHICLES && c->nb == 2 && c->ld == HS_FL_LANES_CAP
        && c->ldq == HS_FL_LANES_CAP && c->ldv == L)
        HS_KFN(rl_body)(c, HS_LANE_VEHICLES, 2, HS_FL_LANES_CAP, HS_FL_LANES_CAP, L);
    else
        HS_KFN(rl_body)(c, c->na, c->nb, c->ld, c->ldq, c->ldv);
}
#undef HS_RL_INLINE

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
