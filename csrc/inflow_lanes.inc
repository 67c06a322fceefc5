/* inflow_lanes.inc - hs_inflow_vt_eff for many arguments at once (the main
 * rotors' V_T,eff and, through it, the tail rotors' lambda_emp), the
 * body included by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 *
 * In the regime where Johnson's model is momentum theory's normal-state
 * root (hover, climb, forward flight: Vz >= 0, Vx >= VxM or Vz >= VzD, away
 * from the far field and from Vx = 0) every lane runs the arithmetic of
 * hs_inflow_vt_eff, hs_inflow_johnson, jb_baseline and mt_root (inflow.c)
 * operation for operation, the Newton iterations of all lanes together
 * (their divisions overlap instead of waiting on one another), so the
 * result is that function's, bit for bit.  Any other lane (vortex-ring
 * state, windmill branch, Vx = 0, far field, zero thrust) is evaluated by
 * hs_inflow_vt_eff itself.  Keep the two in step: tests/c/test_lanes.c
 * compares them bit for bit. */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

/* One step of mt_root's safeguarded Newton iteration on every lane still
 * iterating (act != 0), from the iterates x, lo, hi, sp, pol, act (in) to
 * the other set (out): a lane that exits leaves its result in x and stops.
 * The sets are distinct arrays, so every store is unconditional (GCC turns
 * a store a[l] = c ? y : a[l] into a masked store, which AMD's cores run
 * slowly).  The flags act and pol as doubles 0 or 1, the test for lanes
 * left in a loop of its own: otherwise GCC does not vectorise the loop.
 * Returns whether a lane is still iterating. */
static inline HS_KATTR int HS_KFN(vt_newton_pass)(
    const int n, const double *restrict Vx, const double *restrict Vz,
    const double *restrict xi, const double *restrict loi, const double *restrict hii,
    const double *restrict spi, const double *restrict poli, const double *restrict ai,
    double *restrict xo, double *restrict loo, double *restrict hio, double *restrict spo,
    double *restrict polo, double *restrict ao)
{
    for (int l = 0; l < n; ++l) {
        const double vx = Vx[l], vz = Vz[l], xl = xi[l];
        const double u = vz + xl;
        const double f = xl * xl * (vx * vx + u * u) - 1.0;
        const int a0 = ai[l] != 0.0;
        const int exit0 = f == 0.0;                       /* return x */
        const double lol = f < 0.0 ? xl : loi[l];
        const double hil = f < 0.0 ? hii[l] : xl;
        const double df = 2.0 * xl * (vx * vx + 2.0 * xl * xl + 3.0 * vz * xl + vz * vz);
        const double q = f / (df > 0.0 ? df : 1.0);
        const double xq = xl - q;
        /* mt_root's xn = df > 0 ? x - f/df : NAN enters only through
         * `newton`, and a NAN is never inside the bracket; nor is 1e300
         * (hi <= max(1, 1 - Vz) < 1e5 on these lanes), which stands in
         * for it here: GCC vectorises the loop with neither a NAN nor
         * an infinity in this select */
        const double xd = (df > 0.0) ? xq : 1e300;
        const int newton = (xd > lol) & (xd < hil);
        const int exit1 = poli[l] != 0.0;                  /* return newton ? xn : x */
        const double r1 = newton ? xq : xl;
        const double mid = 0.5 * (lol + hil);
        const double xn = newton ? xq : mid;
        const double step = fabs(xn - xl);
        const int exit2 = (step <= 1.0e-15 * xn) | (hil - lol <= 1.0e-15 * hil);
        /* mt_root's quadratic-convergence exit */
        const double d2f = 2.0 * (vx * vx + 6.0 * xl * xl + 6.0 * vz * xl + vz * vz);
        const int exit3 = newton & (spi[l] < 1e300) & (step <= 1.0e-2 * spi[l])
                          & (fabs(d2f) * step * step <= 2.2e-16 * df * xn);
        const int polish = newton & (step <= 1.0e-6 * xn) & (step <= 1.0e-2 * spi[l]);
        /* the first exit that applies, as in mt_root's loop (exits 2 and 3
         * both return xn) */
        double res = (exit2 | exit3) ? xn : 1.0;
        res = exit1 ? r1 : res;
        res = exit0 ? xl : res;
        const int done = exit0 | exit1 | exit2 | exit3;
        const int fin = a0 & done, cont = a0 & !done;
        /* selects into locals, then stores (a select stored directly becomes
         * a store in each arm, then masked stores) */
        const double xr = fin ? res : xl, xs = cont ? xn : xr;
        const double los = cont ? lol : loi[l], his = cont ? hil : hii[l];
        const double pn = polish ? 1.0 : 0.0, pols = cont ? pn : poli[l];
        const double sn = newton ? step : HUGE_VAL, sps = cont ? sn : spi[l];
        const double as = cont ? 1.0 : 0.0;
        xo[l] = xs;
        loo[l] = los;
        hio[l] = his;
        polo[l] = pols;
        spo[l] = sps;
        ao[l] = as;
    }
    int left = 0;
    for (int l = 0; l < n; ++l) left |= ao[l] != 0.0;
    return left;
}

static HS_KATTR void HS_KFN(vt_eff_lanes)(int n, const double *mu, const double *mu_z,
                                          const double *C, double *vtout)
{
    /* flags combined with & and |, values chosen with selects: the loops have
     * no branch and vectorise */
    _Alignas(64) double Vx[HS_LANE_VEHICLES], Vz[HS_LANE_VEHICLES], lh[HS_LANE_VEHICLES];
    _Alignas(64) double x[HS_LANE_VEHICLES], lo[HS_LANE_VEHICLES], hi[HS_LANE_VEHICLES];
    _Alignas(64) double sp[HS_LANE_VEHICLES], v[HS_LANE_VEHICLES];
    _Alignas(64) double act[HS_LANE_VEHICLES], pol[HS_LANE_VEHICLES];
    _Alignas(64) double x2[HS_LANE_VEHICLES], lo2[HS_LANE_VEHICLES], hi2[HS_LANE_VEHICLES];
    _Alignas(64) double sp2[HS_LANE_VEHICLES], act2[HS_LANE_VEHICLES], pol2[HS_LANE_VEHICLES];
    _Alignas(64) int64_t fast[HS_LANE_VEHICLES];
    const double VXM = HS_J05_VXM, VZD = HS_J05_VZD;
    if (n > HS_LANE_VEHICLES) n = HS_LANE_VEHICLES;   /* the caller's batches are that size */
    int64_t any = 0;
    for (int l = 0; l < n; ++l) {
        /* hs_inflow_vt_eff's arguments */
        const double m = fabs(mu[l]);
        const double lhl = sqrt(0.5 * fabs(C[l]));
        const double mz = (C[l] < 0.0) ? -mu_z[l] : mu_z[l];
        const double L = 1.0e4 * lhl, az = fabs(mz);
        const int64_t far = (m > L) | (az > L) | (m * m + az * az > L * L);
        const double ilh = lhl > 0.0 ? lhl : 1.0;
        const double vx = m / ilh, vz = mz / ilh;   /* hs_inflow_johnson(m / lh, mz / lh) */
        /* mt_root's own exits: Vx = 0 (closed form), |(Vx, Vz)| > 1e4 on the
         * small-root side, > 1e50 */
        const double avz = fabs(vz);
        const int64_t S4 = (vx > 1.0e4) | (avz > 1.0e4) | (vx * vx + avz * avz > 1.0e8);
        const int64_t small = (vz >= 0.0) | (8.0 * vx * vx >= vz * vz);
        const int64_t S50 = (vx > 1.0e50) | (avz > 1.0e50) | (vx * vx + avz * avz > 1.0e100);
        const int64_t normal = (vz >= 0.0) | (vx >= VXM) | (vz >= VZD);   /* no bridge, no VRS */
        const int64_t f = (lhl > 0.0) & (far == 0) & (vx != 0.0) & ((S4 & small) == 0)
                          & (S50 == 0) & normal & (m == m) & (mz == mz);
        fast[l] = f;
        any |= f;
        Vx[l] = vx;
        Vz[l] = vz;
        lh[l] = lhl;
        v[l] = 1.0;   /* a lane that is not fast: replaced below, but defined (memcheck) */
    }
    if (any) {
        /* mt_root(Vx, Vz, largest = 1): the bracket and the start */
        for (int l = 0; l < n; ++l) {
            const double vx = Vx[l], vz = Vz[l];
            double lol = 0.0;
            /* fmax(1.0, 1.0 - vz) as a select (a call to fmax kept the loop
             * scalar): the same value, 1.0 for a NaN */
            double hil = (1.0 - vz) > 1.0 ? 1.0 - vz : 1.0;
            const double disc = vz * vz - 8.0 * vx * vx;
            const int64_t three = (vz < 0.0) & (disc > 0.0);
            const double sq = sqrt(three ? disc : 0.0);
            const double v1 = 0.25 * (-3.0 * vz - sq);
            const double v2 = 0.25 * (-3.0 * vz + sq);
            const double u2 = vz + v2;
            const int64_t low_ok = v2 * v2 * (vx * vx + u2 * u2) <= 1.0;   /* mt_h(v2) <= 1 */
            lol = (three & low_ok) ? v2 : lol;
            hil = (three & (low_ok == 0)) ? v1 : hil;
            const double w = 1.0 / (vx > 0.0 ? vx : 1.0);
            hil = ((w > lol) & (w < hil)) ? w : hil;
            const double hz = 0.5 * vz, rt = sqrt(1.0 + hz * hz);
            const double v_ax = (vz >= 0.0) ? 1.0 / (hz + rt) : -hz + rt;
            x[l] = ((v_ax > lol) & (v_ax < hil)) ? v_ax : hil;
            lo[l] = lol;
            hi[l] = hil;
            sp[l] = HUGE_VAL;
            pol[l] = 0.0;
            act[l] = fast[l] ? 1.0 : 0.0;
        }
        /* the safeguarded Newton iterations, every lane to its own exit, two
         * passes a trip, from one set of the iterates' arrays to the other
         * (vt_newton_pass): a lane's result is left in x */
        double *xa = x, *loa = lo, *hia = hi, *spa = sp, *pola = pol, *acta = act;
        double *xb = x2, *lob = lo2, *hib = hi2, *spb = sp2, *polb = pol2, *actb = act2;
        int left = 1;
        for (int it = 0; it < 200 && left; it += 2) {
            left = HS_KFN(vt_newton_pass)(n, Vx, Vz, xa, loa, hia, spa, pola, acta, xb, lob, hib,
                                          spb, polb, actb);
            if (!left) {
                xa = xb;
                break;
            }
            left = HS_KFN(vt_newton_pass)(n, Vx, Vz, xb, lob, hib, spb, polb, actb, xa, loa, hia,
                                          spa, pola, acta);
        }
        /* a finished lane's result, or (still iterating after 200 steps)
         * mt_root's x */
        for (int l = 0; l < n; ++l) v[l] = xa[l];
    }
    for (int l = 0; l < n; ++l)   /* hs_inflow_vt_eff: lh / J floored */
        vtout[l] = lh[l] / v[l] > HS_INFLOW_V_MIN ? lh[l] / v[l] : HS_INFLOW_V_MIN;   /* fmax */
    for (int l = 0; l < n; ++l)
        if (!fast[l]) vtout[l] = hs_inflow_vt_eff(mu[l], mu_z[l], C[l]);
}

/* hs_dyn_inflow_lanes (lanes.h): hs_inflow_dynamic_rates_e (inflow.h) lane by
 * lane, its branch-free form (exact = 0) */
static HS_KATTR void HS_KFN(dyn_inflow_lanes)(int n, double g, const double *restrict in,
                                              double *restrict out, int *restrict ok)
{
    const size_t L = HS_LANE_VEHICLES;
#define IN(r) in[(size_t)(r) * L + (size_t)l]
    for (int l = 0; l < n; ++l) {
        double r[3];
        int okl = 1;
        (void)hs_inflow_dynamic_rates_e(0, IN(HS_DYN_L0), IN(HS_DYN_LS), IN(HS_DYN_LC),
                                        IN(HS_DYN_MUX), IN(HS_DYN_MUY), IN(HS_DYN_MUZ),
                                        IN(HS_DYN_CT), IN(HS_DYN_CS), IN(HS_DYN_CC), g,
                                        IN(HS_DYN_KGE), IN(HS_DYN_OMEGA), IN(HS_DYN_VT), r, &okl);
        ok[l] = okl;
        out[l] = r[0];
        out[L + l] = r[1];
        out[2 * L + l] = r[2];
    }
#undef IN
}

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
