/* blade_element_lanes.inc - the body of the blade-element lane kernel,
 * included by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 * Every loop runs over the lanes, with no branch in its body: selects
 * between values computed unconditionally (a conditional division or
 * subtraction could trap, and GCC then keeps the branch), so that the
 * compiler vectorises it for the variant's instruction set.
 * This is the model's blade-element code (lanes.h), for one vehicle's blades
 * and for a block of vehicles'.  At each Gauss station (r, and xr = r/R from
 * the rotor axis) of the lift and the drag quadratures, per lane:
 *  - Eq. 65: the induced velocity v_i = Omega R (lambda_0 + xr lambda_1),
 *    along +z_HB (down);
 *  - Eq. 51: the air velocity in the blade frame, U0 + r U1 - v_i Uz (x and
 *    z; the spanwise flow is ignored, Section 3.1), turned into the section
 *    frame by the twist (Eq. 24) about the span axis;
 *  - the angle of attack by atan2 (all four quadrants), the Reynolds number
 *    rho V c / mu, the coefficient from the 360-degree table with
 *    hs_airfoil_eval's interpolation (airfoil.c: linear in alpha, linear in
 *    log Re between the bracketing rows, clamped at the table's ends), its
 *    four table values from one cell of hs_model_t.af_cells (be_cells);
 *  - Eqs. 52-55: lift q c c_l normal to the relative velocity (cos a, 0,
 *    sin a), drag q c c_d along it, one expression for every quadrant and
 *    either rotation direction, back in the blade frame;
 * Two layouts of the same expressions: one lane a station of a blade, the
 * blade's inputs replicated over its stations (hs_be_lanes_eval, one
 * vehicle's few blades, whose stations fill the vectors), or one lane a
 * blade, the blades' stations one after another (hs_be_blades_eval, the
 * batch's blocks, whose blades fill the vectors: no replicated input, each
 * station's constants the same across a vector); the station sums of each
 * blade in the same order in both, so the same bits.  Reciprocals where a division by the same
 * number repeats (1/dalpha, rho c / mu, 1/(log Re_{j+1} - log Re_j)); the
 * direction (cos a, sin a) = (vx, vz)/V enters the forces as q c c (vx, vz)/V
 * = (rho/2) c c V (vx, vz), with no division (the divider is the blade
 * elements' busiest unit: with atan2's and log's, a square root and two
 * divisions an element remain). */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

/* The lanes in chunks of BE_CHUNK (a multiple of 8): the per-station
 * scratch stays in L1 and on the stack */
#ifndef HS_BE_CHUNK
#define HS_BE_CHUNK 64
#endif

#if defined(__GNUC__) || defined(__clang__)
#define HS_BL_INLINE static inline __attribute__((always_inline)) HS_KATTR
#else
#define HS_BL_INLINE static inline HS_KATTR
#endif

/* The four values of cell ci[l] (hs_model_t.af_cells) of lanes l < n (a
 * multiple of 8) into c0..c3[l]: on AVX-512 and AVX2 one 32-byte load a lane
 * and a transpose of 8 (4) lanes' loads (the compiler's emulated gathers
 * take a load, an index extraction and an insertion a value), else lane by
 * lane.  Loads only: the same values on every variant. */
HS_BL_INLINE void HS_KFN(be_cells)(const int n, const double *restrict cells,
                                   const int32_t *restrict ci, double *restrict c0,
                                   double *restrict c1, double *restrict c2, double *restrict c3)
{
#if HS_KISA == 3
    const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
    const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    for (int l = 0; l < n; l += 8) {
        __m256d r[8];
        for (int k = 0; k < 8; ++k) r[k] = _mm256_load_pd(cells + 4 * (size_t)ci[l + k]);
        /* t0 = (r0, r4), t1 = (r1, r5), t2 = (r2, r6), t3 = (r3, r7) */
        const __m512d t0 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[0]), r[4], 1);
        const __m512d t1 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[1]), r[5], 1);
        const __m512d t2 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[2]), r[6], 1);
        const __m512d t3 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[3]), r[7], 1);
        /* u0 = (r0[0] r1[0] r0[2] r1[2] | r4[0] r5[0] r4[2] r5[2]), u1 the same
         * of elements 1 and 3, u2 and u3 of r2, r3, r6, r7 */
        const __m512d u0 = _mm512_unpacklo_pd(t0, t1), u1 = _mm512_unpackhi_pd(t0, t1);
        const __m512d u2 = _mm512_unpacklo_pd(t2, t3), u3 = _mm512_unpackhi_pd(t2, t3);
        _mm512_store_pd(c0 + l, _mm512_permutex2var_pd(u0, lo, u2));
        _mm512_store_pd(c1 + l, _mm512_permutex2var_pd(u1, lo, u3));
        _mm512_store_pd(c2 + l, _mm512_permutex2var_pd(u0, hi, u2));
        _mm512_store_pd(c3 + l, _mm512_permutex2var_pd(u1, hi, u3));
    }
#elif HS_KISA == 2
    for (int l = 0; l < n; l += 4) {
        const __m256d r0 = _mm256_load_pd(cells + 4 * (size_t)ci[l]);
        const __m256d r1 = _mm256_load_pd(cells + 4 * (size_t)ci[l + 1]);
        const __m256d r2 = _mm256_load_pd(cells + 4 * (size_t)ci[l + 2]);
        const __m256d r3 = _mm256_load_pd(cells + 4 * (size_t)ci[l + 3]);
        /* t0 = (r0[0] r1[0] r0[2] r1[2]), t1 of elements 1 and 3; t2, t3 of r2, r3 */
        const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
        const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
        _mm256_store_pd(c0 + l, _mm256_permute2f128_pd(t0, t2, 0x20));
        _mm256_store_pd(c1 + l, _mm256_permute2f128_pd(t1, t3, 0x20));
        _mm256_store_pd(c2 + l, _mm256_permute2f128_pd(t0, t2, 0x31));
        _mm256_store_pd(c3 + l, _mm256_permute2f128_pd(t1, t3, 0x31));
    }
#else
    for (int l = 0; l < n; ++l) {
        const double *restrict q = cells + 4 * (size_t)ci[l];
        c0[l] = q[0];
        c1[l] = q[1];
        c2[l] = q[2];
        c3[l] = q[3];
    }
#endif
}

/* The stations' forces fx, fz of n lanes (a multiple of 8, at most
 * HS_BE_CHUNK), the inputs lane by lane (hs_be_lanes_t's, from U0x to lam1);
 * the station constants (hs_model_t.be_*) lane by lane with cs = 1, or one
 * station's for every lane with cs = 0 (rs[0], ...: the station-major layout
 * of hs_be_blades_eval, where a vector holds one station of 8 blades). */
HS_BL_INLINE void HS_KFN(be_chunk)(const hs_model_t *m, const int n, const int cs,
                                   const double *restrict rs, const double *restrict xrs,
                                   const double *restrict cts, const double *restrict sts,
                                   const double *restrict lifts, const int32_t *restrict offs,
                                   const double *restrict U0x, const double *restrict U0z,
                                   const double *restrict U1x, const double *restrict U1z,
                                   const double *restrict Uzx, const double *restrict Uzz,
                                   const double *restrict ORv, const double *restrict lam0,
                                   const double *restrict lam1, double *restrict fx,
                                   double *restrict fz)
{
    const hs_params_t *p = &m->p;
    const hs_airfoil_t *af = &m->af;
    const int n_alpha = af->n_alpha, n_re = af->n_re;
    const int32_t ncell = n_alpha - 1;   /* the cells of a table's row */
    const double tmax = (double)(n_alpha - 1), alpha0 = af->alpha0, dalpha = af->dalpha;
    const double *restrict re_tab = af->re, *restrict lre_tab = af->log_re;
    const double *restrict idl_tab = m->af_inv_dlog_re;
    const double re_lo = re_tab[0], re_hi = re_tab[n_re - 1];
    const int32_t jn = n_re > 1 ? 1 : 0;   /* a second Re row */
    /* the first of the Re rows 1..n_re-2 the row search counts (none: above
     * every Re, NaN and infinity included) */
    const double r1 = n_re > 2 ? re_tab[1] : HUGE_VAL;
    const double idalpha = 1.0 / dalpha, re_per_V = p->rho * p->c_bl / p->mu_air;
    const double half_rho_c = 0.5 * p->rho * p->c_bl;
    const double PI_ = 3.14159265358979323846, TWO_PI = 6.28318530717958647693;
    /* the coefficient tables' cells (hs_model_t.af_cells), a lane's table's
     * first at index be_off */
    const double *restrict cells = m->af_cells;
    if (n % 8 != 0 || n > HS_BE_CHUNK) __builtin_unreachable();   /* whole vectors */
    _Alignas(64) double V2s[HS_BE_CHUNK], Vs[HS_BE_CHUNK], vxs[HS_BE_CHUNK], vzs[HS_BE_CHUNK];
    _Alignas(64) double fs[HS_BE_CHUNK], res[HS_BE_CHUNK], lres[HS_BE_CHUNK];
    _Alignas(64) double l0s[HS_BE_CHUNK], idls[HS_BE_CHUNK];
    _Alignas(64) double jr[HS_BE_CHUNK];
    _Alignas(64) int32_t ia[HS_BE_CHUNK], ci[HS_BE_CHUNK];
    _Alignas(64) double c00[HS_BE_CHUNK], c01[HS_BE_CHUNK], c10[HS_BE_CHUNK], c11[HS_BE_CHUNK];
    /* Eqs. 65 and 51, twist; angle of attack, Reynolds number, the alpha index */
    for (int l = 0; l < n; ++l) {
        const double r = rs[l * cs], c_t = cts[l * cs], s_t = sts[l * cs];
        const double vi = ORv[l] * (lam0[l] + xrs[l * cs] * lam1[l]);
        const double Vx = U0x[l] + r * U1x[l] - vi * Uzx[l];
        const double Vz = U0z[l] + r * U1z[l] - vi * Uzz[l];
        const double vx = c_t * Vx - s_t * Vz, vz = s_t * Vx + c_t * Vz;
        const double V2 = vx * vx + vz * vz;
        const double V = sqrt(V2 > 0.0 ? V2 : 1.0);
        vxs[l] = vx;
        vzs[l] = vz;
        Vs[l] = V;
        V2s[l] = V2;
        double alpha = hs_lm_atan2(vz, vx);
        const double alpha_wrapped = alpha - TWO_PI;
        alpha = alpha >= PI_ ? alpha_wrapped : alpha;   /* wrap_pi of atan2's range */
        double t = (alpha - alpha0) * idalpha;
        t = t > 0.0 ? t : 0.0;   /* NaN too */
        t = t > tmax ? tmax : t;
        int32_t ii = (int32_t)t;
        ii = ii > n_alpha - 2 ? n_alpha - 2 : ii;
        ia[l] = ii;
        fs[l] = t - (double)ii;
        const double re = V * re_per_V;
        res[l] = re;
        lres[l] = hs_lm_log(re > 0.0 ? re : 1.0);
        jr[l] = r1 < re ? 1.0 : 0.0;   /* the Re rows' count, below: its first row */
    }
    /* the Re row j = #{k in 1..n_re-2 : re[k] < Re} (rows ascending: the
     * last row below Re), counted as a double (adds of the compare's width;
     * an int32 j took a repacked mask a row), then its log(Re) and
     * 1/(log Re_{j+1} - log Re_j) loaded.  A count, not a select of k, log
     * Re_k, 1/dlog Re_k a row: GCC turns `a[l] = c ? x : a[l]` into a masked
     * store, which AMD's cores (Zen 2, Zen 3) run slowly */
    for (int k = 2; k < n_re - 1; ++k) {
        const double rk = re_tab[k];
        for (int l = 0; l < n; ++l) jr[l] = jr[l] + (rk < res[l] ? 1.0 : 0.0);
    }
    /* the cells: of the alpha interval ia, the Re rows jr and jr + 1 */
    for (int l = 0; l < n; ++l) {
        const int32_t j = (int32_t)jr[l];
        l0s[l] = lre_tab[j];
        idls[l] = idl_tab[j];
        ci[l] = offs[l * cs] + j * ncell + ia[l];
    }
    HS_KFN(be_cells)(n, cells, ci, c00, c01, c10, c11);
    /* the coefficient (linear in alpha, in log Re), Eqs. 52-55 */
    for (int l = 0; l < n; ++l) {
        double wre = (lres[l] - l0s[l]) * idls[l];   /* one Re row: idls = 0 */
        wre = res[l] <= re_lo ? 0.0 : wre;
        wre = res[l] >= re_hi ? 1.0 : wre;
        wre = jn ? wre : 0.0;
        const double f = fs[l];
        const double c = (1.0 - wre) * ((1.0 - f) * c00[l] + f * c01[l])
                       + wre * ((1.0 - f) * c10[l] + f * c11[l]);
        const double V2 = V2s[l];
        /* q c c V: times (cos a, sin a) V = (vx, vz), the section's q c c (cos a, sin a) */
        const double qcV = half_rho_c * Vs[l] * c;
        const double vx = vxs[l], vz = vzs[l];
        /* lift normal to the relative velocity (cos a, 0, sin a), drag along it */
        const int lift = lifts[l * cs] != 0.0;
        const double qsa = qcV * vz, qca = -qcV * vx, mqsa = -qcV * vz;
        const double fs_x = lift ? qsa : qca;
        const double fs_z = lift ? qca : mqsa;
        const int ok = V2 > 0.0;
        const double c_t = cts[l * cs], s_t = sts[l * cs];
        const double g0 = c_t * fs_x + s_t * fs_z, g1 = -s_t * fs_x + c_t * fs_z;
        fx[l] = ok ? g0 : 0.0;
        fz[l] = ok ? g1 : 0.0;
    }
}

/* hs_be_lanes_eval: one lane a station of a blade, the inputs replicated
 * over a blade's stations (one vehicle's blades) */
static HS_KATTR void HS_KFN(be_lanes)(const hs_model_t *m, hs_be_lanes_t *L)
{
    for (int c0 = 0; c0 < L->n; c0 += HS_BE_CHUNK) {
        const int n = L->n - c0 < HS_BE_CHUNK ? L->n - c0 : HS_BE_CHUNK;
        /* the forces into locals, then L's arrays: stores the compiler can
         * prove do not touch the tables the chunk reads (else it versions
         * the loop for aliasing) */
        _Alignas(64) double fx[HS_BE_CHUNK], fz[HS_BE_CHUNK];
        HS_KFN(be_chunk)(m, n, 1, m->be_r + c0, m->be_xr + c0, m->be_ct + c0, m->be_st + c0,
                         m->be_lift + c0, m->be_off + c0, L->U0x + c0, L->U0z + c0,
                         L->U1x + c0, L->U1z + c0, L->Uzx + c0, L->Uzz + c0, L->ORv + c0,
                         L->lam0 + c0, L->lam1 + c0, fx, fz);
        memcpy(L->fx + c0, fx, (size_t)n * sizeof *fx);
        memcpy(L->fz + c0, fz, (size_t)n * sizeof *fz);
    }
}

/* The blades' loads from their stations' forces (lanes.h, hs_be_loads_eval):
 * lane j of the blade lanes (row r at rows[r ld + lane0 + j lstep], j < n),
 * its stations at fx, fz + HS_BE_STATIONS j.  Its three station sums in the
 * blade frame (x, z; y is zero), B0 = sum w f, B1 = sum w r f,
 * Bx = sum w (r/R) f, turned into F_HB by T_bl: the force, its moment about
 * the hub (P = P0 + r P1), the generalized forces Q_beta = S1 . dbeta1 and
 * Q_zeta = S0 . dzeta0 + S1 . dzeta1 (Eqs. 56-59), and the first-harmonic
 * thrust moments sum (r/R) sin/cos(psi) dT, dT = -f_z (F_HB), of the inflow
 * forcing.  The sums are taken station by station in order, as one blade's
 * code would. */
HS_BL_INLINE void HS_KFN(be_loads_body)(const hs_model_t *m, double *const rows, const size_t ld,
                                       const size_t lane0, const size_t lstep, const int n,
                                       const double *const fx, const double *const fz,
                                       const int ss, const int sj)
{
    double wt[HS_BE_STATIONS], wr[HS_BE_STATIONS], wx[HS_BE_STATIONS];
    for (int s = 0; s < HS_BE_STATIONS; ++s) {
        wt[s] = m->be_w[s];
        wr[s] = wt[s] * m->be_r[s];
        wx[s] = wt[s] * m->be_xr[s];
    }
#define BR(r) rows[(size_t)(r) * ld + lane0 + (size_t)j * lstep]
    for (int j = 0; j < n; ++j) {
        double B0x = 0.0, B0z = 0.0, B1x = 0.0, B1z = 0.0, Bxx = 0.0, Bxz = 0.0;
        for (int s = 0; s < HS_BE_STATIONS; ++s) {
            const double fxs = fx[ss * s + sj * j], fzs = fz[ss * s + sj * j];
            B0x += wt[s] * fxs;
            B0z += wt[s] * fzs;
            B1x += wr[s] * fxs;
            B1z += wr[s] * fzs;
            Bxx += wx[s] * fxs;
            Bxz += wx[s] * fzs;
        }
        double T[9];
        for (int i = 0; i < 9; ++i) T[i] = BR(HS_BL_KIN + i);
        const double P0[3] = {BR(HS_BL_KIN + 9), BR(HS_BL_KIN + 10), BR(HS_BL_KIN + 11)};
        const double P1[3] = {BR(HS_BL_KIN + 12), BR(HS_BL_KIN + 13), BR(HS_BL_KIN + 14)};
        const double db1[3] = {BR(HS_BL_KIN + 27), BR(HS_BL_KIN + 28), BR(HS_BL_KIN + 29)};
        const double dz0[3] = {BR(HS_BL_KIN + 30), BR(HS_BL_KIN + 31), BR(HS_BL_KIN + 32)};
        const double dz1[3] = {BR(HS_BL_KIN + 33), BR(HS_BL_KIN + 34), BR(HS_BL_KIN + 35)};
        /* S0 = T B0, S1 = T B1 (B's y component zero: hs_mat3_vec's products) */
        double S0[3], S1[3];
        for (int i = 0; i < 3; ++i) {
            S0[i] = T[3 * i] * B0x + T[3 * i + 1] * 0.0 + T[3 * i + 2] * B0z;
            S1[i] = T[3 * i] * B1x + T[3 * i + 1] * 0.0 + T[3 * i + 2] * B1z;
        }
        const double m0[3] = {P0[1] * S0[2] - P0[2] * S0[1], P0[2] * S0[0] - P0[0] * S0[2],
                              P0[0] * S0[1] - P0[1] * S0[0]};
        const double m1[3] = {P1[1] * S1[2] - P1[2] * S1[1], P1[2] * S1[0] - P1[0] * S1[2],
                              P1[0] * S1[1] - P1[1] * S1[0]};
        for (int i = 0; i < 3; ++i) {
            BR(HS_BL_AERO + i) = S0[i];
            BR(HS_BL_AERO + 3 + i) = m0[i] + m1[i];
        }
        BR(HS_BL_AERO + 6) = S1[0] * db1[0] + S1[1] * db1[1] + S1[2] * db1[2];
        BR(HS_BL_AERO + 7) = (S0[0] * dz0[0] + S0[1] * dz0[1] + S0[2] * dz0[2])
                           + (S1[0] * dz1[0] + S1[1] * dz1[1] + S1[2] * dz1[2]);
        const double Tx = -(T[6] * Bxx + T[8] * Bxz);
        BR(HS_BL_AERO + 8) = Tx * BR(30);   /* sin psi */
        BR(HS_BL_AERO + 9) = Tx * BR(31);   /* cos psi */
    }
#undef BR
}

static HS_KATTR void HS_KFN(be_loads_block)(const hs_model_t *m, double *rows, int n,
                                            const double *fx, const double *fz)
{
    HS_KFN(be_loads_body)(m, rows, HS_FL_LANES_CAP, 0, 1, n, fx, fz, 1, HS_BE_STATIONS);
}

static HS_KATTR void HS_KFN(be_loads_one)(const hs_model_t *m, double *rows, int n,
                                          const double *fx, const double *fz)
{
    HS_KFN(be_loads_body)(m, rows, HS_FL_LANES_ONE, 0, 1, n, fx, fz, 1, HS_BE_STATIONS);
}

static HS_KATTR void HS_KFN(be_loads_any)(const hs_model_t *m, double *rows, size_t ld,
                                          size_t lane0, size_t lstep, int n, const double *fx,
                                          const double *fz)
{
    HS_KFN(be_loads_body)(m, rows, ld, lane0, lstep, n, fx, fz, 1, HS_BE_STATIONS);
}

/* hs_be_blades_eval: one lane a blade, station by station (the stations'
 * constants the same across a vector), the inputs read from the blade
 * lanes' rows, the forces of a chunk of blades station-major */
HS_BL_INLINE void HS_KFN(be_blades_body)(const hs_model_t *m, double *rows, const size_t ld,
                                         const int n)
{
    const int n8 = (n + 7) / 8 * 8;
    const int in_rows[9] = {HS_BL_AIR, HS_BL_AIR + 1, HS_BL_AIR + 2, HS_BL_AIR + 3,
                            HS_BL_KIN + 6, HS_BL_KIN + 8,   /* Uz = T_bl^T z_HB */
                            HS_BL_INFLOW, HS_BL_INFLOW + 1, HS_BL_INFLOW + 2};
    for (int i = 0; i < 9; ++i)   /* the padding: no air velocity, no force */
        for (int l = n; l < n8; ++l) rows[(size_t)in_rows[i] * ld + (size_t)l] = 0.0;
    for (int c0 = 0; c0 < n8; c0 += HS_BE_CHUNK) {
        const int nc = n8 - c0 < HS_BE_CHUNK ? n8 - c0 : HS_BE_CHUNK;
        _Alignas(64) double fx[HS_BE_STATIONS * HS_BE_CHUNK], fz[HS_BE_STATIONS * HS_BE_CHUNK];
        const double *in[9];
        for (int i = 0; i < 9; ++i) in[i] = rows + (size_t)in_rows[i] * ld + (size_t)c0;
        for (int s = 0; s < HS_BE_STATIONS; ++s)
            HS_KFN(be_chunk)(m, nc, 0, m->be_r + s, m->be_xr + s, m->be_ct + s, m->be_st + s,
                             m->be_lift + s, m->be_off + s, in[0], in[1], in[2], in[3], in[4],
                             in[5], in[6], in[7], in[8], fx + s * HS_BE_CHUNK,
                             fz + s * HS_BE_CHUNK);
        const int nr = n - c0 < nc ? n - c0 : nc;
        HS_KFN(be_loads_body)(m, rows, ld, (size_t)c0, 1, nr, fx, fz, HS_BE_CHUNK, 1);
    }
}

/* a block's rows (ld = HS_FL_LANES_CAP, a constant: the loads' loop over the
 * blades then vectorises, its row reads and writes a known distance apart),
 * and any */
static HS_KATTR void HS_KFN(be_blades_block)(const hs_model_t *m, double *rows, int n)
{
    if (n == 2 * HS_LANE_VEHICLES)   /* a full block of two-bladed rotors: a constant count */
        HS_KFN(be_blades_body)(m, rows, HS_FL_LANES_CAP, 2 * HS_LANE_VEHICLES);
    else
        HS_KFN(be_blades_body)(m, rows, HS_FL_LANES_CAP, n);
}

static HS_KATTR void HS_KFN(be_blades_any)(const hs_model_t *m, double *rows, size_t ld, int n)
{
    HS_KFN(be_blades_body)(m, rows, ld, n);
}
#undef HS_BL_INLINE

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
