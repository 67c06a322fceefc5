/* fuselage_lanes.inc - the fuselage loads of many vehicles (lanes.h,
 * hs_fuselage_lanes), included by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 * One lane a vehicle: fuselage.h's hs_fuselage_lane (Eqs. 81-83: the local
 * velocity, the angles by the lanes' atan2, the bilinear table, the loads
 * about the CG), the expressions of hs_fuselage_loads, branch-free, so that
 * the compiler vectorises the loop (the table reads become gathers). */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

static HS_KATTR void HS_KFN(fus_lanes)(const hs_fuselage_table_t *t, double kq, double L_ref,
                                       const double r[3], int n, const double *restrict V,
                                       const double *restrict w, size_t ld,
                                       double *restrict out)
{
    const hs_fuselage_grid_t tt = hs_fuselage_grid(t);
    const double rr[3] = {r[0], r[1], r[2]};
    /* the loads, local until the end of a chunk: stores the compiler can
     * prove do not touch the tables it gathers from (else it keeps the loop
     * scalar) */
    enum { CH = 32 };
    _Alignas(64) double o[6 * CH];
    for (int c0 = 0; c0 < n; c0 += CH) {
        const int nc = n - c0 < CH ? n - c0 : CH;
        const double *Vc = V + c0, *wc = w + c0;
        for (int l = 0; l < nc; ++l)
            hs_fuselage_lane(tt, kq, L_ref, rr, Vc[l], Vc[ld + l], Vc[2 * ld + l], wc[l],
                             wc[ld + l], wc[2 * ld + l], o + l, CH);
        for (int k = 0; k < 6; ++k)
            memcpy(out + (size_t)k * ld + (size_t)c0, o + k * CH, (size_t)nc * sizeof *o);
    }
}

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
