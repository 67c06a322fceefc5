/* trig_lanes.inc - sine and cosine of many angles at once, the body included
 * by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 * One lane an angle: lane_math.h's hs_lm_sincos_poly (its range |x| <= 1.6e6;
 * outside it, and for non-finite x, libm's sin and cos), the same bits as
 * the one-angle hs_lm_sincos.  The loop is branch-free, for the compiler to
 * vectorise. */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

static HS_KATTR void HS_KFN(sincos_lanes)(int n, const double *x, double *s, double *c)
{
    int any_out = 0;
    for (int l = 0; l < n; ++l) {
        double sl, cl;
        any_out |= !hs_lm_sincos_poly(x[l], &sl, &cl);
        s[l] = sl;
        c[l] = cl;
    }
    if (any_out)
        for (int l = 0; l < n; ++l)
            if (!(fabs(x[l]) <= HS_LM_SINCOS_LIM)) {
                s[l] = sin(x[l]);
                c[l] = cos(x[l]);
            }
}

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
