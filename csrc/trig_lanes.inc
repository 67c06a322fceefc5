/* trig_lanes.inc - sine and cosine of many angles at once, the body included
 * by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 *
 * x = k pi/2 + r, |r| <= pi/4, k the nearest integer to x 2/pi; pi/2 in three
 * parts (Cody and Waite), the first two of 33 significant bits so that k P1
 * and k P2 are exact for |k| < 2^20, i.e. |x| < 1.6e6 (the lanes' range;
 * outside it, and for non-finite x, libm's sin and cos); then the Taylor
 * series of sin r to r^17 and of cos r to r^18 (the first omitted terms are
 * below 1e-19 relative on |r| <= pi/4), chosen and signed by the quadrant
 * k mod 4.  The parts of pi/2 were computed with mpmath at 300 bits
 * (P1 + P2 + P3 = pi/2 to 1e-37).  Within 2 ulp of libm (measured over 4 million
 * angles; tests/c/test_lanes.c checks 3).
 * Every loop is branch-free, for the compiler to vectorise. */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

static HS_KATTR void HS_KFN(sincos_lanes)(int n, const double *x, double *s, double *c)
{
    const double TWO_OVER_PI = 0x1.45f306dc9c883p-1;
    const double P1 = 0x1.921fb54400000p+0, P2 = 0x1.0b4611a600000p-34;
    const double P3 = 0x1.3198a2e037073p-69;
    const double ROUND = 0x1.8p52;   /* (y + ROUND) - ROUND: y rounded to an integer */
    const double LIM = 1.6e6;
    int any_out = 0;
    for (int l = 0; l < n; ++l) {
        const double xl = x[l];
        const int in_range = fabs(xl) <= LIM;   /* false for NaN */
        const double xr = in_range ? xl : 0.0;
        const double kd = (xr * TWO_OVER_PI + ROUND) - ROUND;
        const double r = ((xr - kd * P1) - kd * P2) - kd * P3;
        const double z = r * r;
        double ps = 1.0 / 355687428096000.0;           /* 1/17! */
        ps = ps * z - 1.0 / 1307674368000.0;           /* 1/15! */
        ps = ps * z + 1.0 / 6227020800.0;              /* 1/13! */
        ps = ps * z - 1.0 / 39916800.0;                /* 1/11! */
        ps = ps * z + 1.0 / 362880.0;                  /* 1/9! */
        ps = ps * z - 1.0 / 5040.0;                    /* 1/7! */
        ps = ps * z + 1.0 / 120.0;                     /* 1/5! */
        ps = ps * z - 1.0 / 6.0;                       /* 1/3! */
        double sr = r + r * (z * ps);
        sr = (z == 0.0) ? r : sr;   /* sin(-0) = -0 (and sin r = r where r^2 underflows) */
        double pc = -1.0 / 6402373705728000.0;         /* 1/18! */
        pc = pc * z + 1.0 / 20922789888000.0;          /* 1/16! */
        pc = pc * z - 1.0 / 87178291200.0;             /* 1/14! */
        pc = pc * z + 1.0 / 479001600.0;               /* 1/12! */
        pc = pc * z - 1.0 / 3628800.0;                 /* 1/10! */
        pc = pc * z + 1.0 / 40320.0;                   /* 1/8! */
        pc = pc * z - 1.0 / 720.0;                     /* 1/6! */
        pc = pc * z + 1.0 / 24.0;                      /* 1/4! */
        const double cr = (1.0 - 0.5 * z) + (z * z) * pc;
        /* the quadrant: k mod 4 from kd's low bits (|kd| < 2^21, exact in int64) */
        const int64_t q = (int64_t)kd & 3;
        const double sv = (q & 1) ? cr : sr, cv = (q & 1) ? sr : cr;
        s[l] = (q & 2) ? -sv : sv;
        c[l] = ((q + 1) & 2) ? -cv : cv;
        any_out |= !in_range;
    }
    if (any_out)
        for (int l = 0; l < n; ++l)
            if (!(fabs(x[l]) <= LIM)) {
                s[l] = sin(x[l]);
                c[l] = cos(x[l]);
            }
}

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
