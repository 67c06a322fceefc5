/* lane_math.h - the lane kernels' own atan2, log, sin and cos: branch-free (selects
 * between values computed unconditionally), so that a loop over lanes that
 * calls them vectorises, and the same operations on every instruction set
 * (always inlined, also into lanes.c's target() variants: a function of the
 * build's baseline target inlines into a wider one), so that every kernel,
 * and the single-vehicle code that calls them one value at a time, gets the
 * same bits.  The blade elements (blade_element_lanes.inc) and the fuselage
 * (fuselage.h, hs_fuselage_lane) use atan2 and log; the blade angles
 * (trig_lanes.inc) and the attitude (frames.c) sin and cos.
 * tests/c/test_lanes.c measures them against libm (hs_be_atan2, hs_be_log,
 * hs_sincos_lanes).
 */
#ifndef HS_LANE_MATH_H
#define HS_LANE_MATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "lane_math_poly.h"   /* the polynomials of atan and log (generated) */

#if defined(__GNUC__) || defined(__clang__)
#define HS_LM_INLINE static inline __attribute__((always_inline))
#else
#define HS_LM_INLINE static inline
#endif

/* log(x) for x > 0 normal (or +inf: about 709.8, which the Re clamp takes as
 * above the table): x = 2^e m with m in [sqrt(1/2), sqrt(2)),
 * log m = 2 atanh(s) = 2 s + 2 s w Q(w), s = (m - 1)/(m + 1), |s| <= 0.1716,
 * w = s^2, Q a polynomial of degree 6 (lane_math_poly.h: a Chebyshev fit,
 * its error below 5e-18 of the result). */
HS_LM_INLINE double hs_lm_log(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    const int32_t hi = (int32_t)(uint32_t)(u >> 32);
    const uint64_t mbits = (u & UINT64_C(0x000FFFFFFFFFFFFF)) | UINT64_C(0x3FF0000000000000);
    double mm;
    memcpy(&mm, &mbits, sizeof mm);
    int32_t e = ((hi >> 20) & 0x7FF) - 1023;
    const int big = mm > 1.4142135623730951;   /* sqrt(2) */
    mm *= big ? 0.5 : 1.0;
    e = big ? e + 1 : e;
    const double s = (mm - 1.0) / (mm + 1.0), s2 = s * s;
    /* by Estrin's scheme (a short dependency chain: the lanes' loop is latency
     * bound for one vehicle) */
    const double p = hs_lm_log_poly(s2);
    const double de = (double)e;
    /* ln 2 in two parts: de * LN2_HI is exact for |e| < 2^11 */
    const double LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
    return de * LN2_HI + (de * LN2_LO + (2.0 * s + 2.0 * s * (s2 * p)));
}

/* atan2(y, x), all four quadrants, signed zeros as C's atan2 (x = y = 0
 * gives +-0 or +-pi; the caller masks that lane).  t, the ratio of the
 * smaller to the larger magnitude, is in [0, 1]; beyond tan(pi/8),
 * atan t = pi/4 + atan((t - 1)/(t + 1)), formed as one division of the
 * magnitudes' difference by their sum, leaves |a| <= tan(pi/8), where
 * atan a = a - a a^2 P(a^2), P a polynomial of degree 10 (lane_math_poly.h:
 * a Chebyshev fit, its error below 6e-18 of the result), summed by Estrin's
 * scheme.  One division and no square root. */
HS_LM_INLINE double hs_lm_atan2(double y, double x)
{
    const double ax = fabs(x), ay = fabs(y);
    const int swap = ay > ax;
    const double num = swap ? ax : ay, den = swap ? ay : ax;   /* 0 <= num <= den */
    const int big = num > 0.41421356237309503 * den;             /* tan(pi/8) */
    const double nn = big ? num - den : num, dd = big ? num + den : den;
    const double a = nn / (dd > 0.0 ? dd : 1.0);   /* dd = 0: nn = 0 */
    const double a2 = a * a;
    const double p = hs_lm_atan_poly(a2);
    double r = a - a * (a2 * p);
    /* pi/4 in two parts, the small one added first */
    const double PIO4_HI = 7.85398163397448278999e-01, PIO4_LO = 3.06161699786838301793e-17;
    const double r_big = PIO4_HI + (r + PIO4_LO);
    r = big ? r_big : r;
    const double PIO2 = 1.57079632679489661923, PI_ = 3.14159265358979323846;
    const double r_swapped = PIO2 - r;
    r = swap ? r_swapped : r;
    const double r_left = PI_ - r;
    r = copysign(1.0, x) < 0.0 ? r_left : r;   /* signbit(x), in a vectorisable form */
    return copysign(r, y);
}

/* sin x and cos x for |x| <= HS_LM_SINCOS_LIM, within 2 ulp of libm; returns
 * 1 there, else 0 (x non-finite or beyond: the values of x = 0).
 * x = k pi/2 + r, |r| <= pi/4, k the nearest integer to x 2/pi; pi/2 in three
 * parts (Cody and Waite), the first two of 33 significant bits so that k P1
 * and k P2 are exact for |k| < 2^20, i.e. |x| < 1.6e6; then the Taylor
 * series of sin r to r^17 and of cos r to r^18 (the first omitted terms are
 * below 1e-19 relative on |r| <= pi/4), chosen and signed by the quadrant
 * k mod 4.  The parts of pi/2 were computed with mpmath at 300 bits
 * (P1 + P2 + P3 = pi/2 to 1e-37).  Within 2 ulp of libm (measured over 4 million
 * angles; tests/c/test_lanes.c checks 3). */
#define HS_LM_SINCOS_LIM 1.6e6
HS_LM_INLINE int hs_lm_sincos_poly(double x, double *s, double *c)
{
    const double TWO_OVER_PI = 0x1.45f306dc9c883p-1;
    const double P1 = 0x1.921fb54400000p+0, P2 = 0x1.0b4611a600000p-34;
    const double P3 = 0x1.3198a2e037073p-69;
    const double ROUND = 0x1.8p52;   /* (y + ROUND) - ROUND: y rounded to an integer */
    const int in_range = fabs(x) <= HS_LM_SINCOS_LIM;   /* false for NaN */
    const double xr = in_range ? x : 0.0;
    const double kr = xr * TWO_OVER_PI + ROUND, kd = kr - ROUND;
    const double r = ((xr - kd * P1) - kd * P2) - kd * P3;
    const double z = r * r;
    double ps = 1.0 / 355687428096000.0;       /* 1/17! */
    ps = ps * z - 1.0 / 1307674368000.0;       /* 1/15! */
    ps = ps * z + 1.0 / 6227020800.0;          /* 1/13! */
    ps = ps * z - 1.0 / 39916800.0;            /* 1/11! */
    ps = ps * z + 1.0 / 362880.0;              /* 1/9! */
    ps = ps * z - 1.0 / 5040.0;                /* 1/7! */
    ps = ps * z + 1.0 / 120.0;                 /* 1/5! */
    ps = ps * z - 1.0 / 6.0;                   /* 1/3! */
    double sr = r + r * (z * ps);
    sr = (z == 0.0) ? r : sr;   /* sin(-0) = -0 (and sin r = r where r^2 underflows) */
    double pc = -1.0 / 6402373705728000.0;     /* 1/18! */
    pc = pc * z + 1.0 / 20922789888000.0;      /* 1/16! */
    pc = pc * z - 1.0 / 87178291200.0;         /* 1/14! */
    pc = pc * z + 1.0 / 479001600.0;           /* 1/12! */
    pc = pc * z - 1.0 / 3628800.0;             /* 1/10! */
    pc = pc * z + 1.0 / 40320.0;               /* 1/8! */
    pc = pc * z - 1.0 / 720.0;                 /* 1/6! */
    pc = pc * z + 1.0 / 24.0;                  /* 1/4! */
    const double cr = (1.0 - 0.5 * z) + (z * z) * pc;
    /* the quadrant: k mod 4 from the low bits of kr's significand (1.5 2^52 + k,
     * |k| < 2^21: its last bits are k's two's complement), not from a
     * conversion of kd to an integer, which AVX2 has no vector instruction for */
    uint64_t kbits;
    memcpy(&kbits, &kr, sizeof kbits);
    const int64_t q = (int64_t)(kbits & 3u);
    const double sv = (q & 1) ? cr : sr, cv = (q & 1) ? sr : cr;
    *s = (q & 2) ? -sv : sv;
    *c = ((q + 1) & 2) ? -cv : cv;
    return in_range;
}

/* sin x and cos x of one angle: hs_lm_sincos_poly (the lanes' bits, so the
 * one-vehicle code and the batch's lanes agree), libm's beyond its range. */
static inline void hs_lm_sincos(double x, double *s, double *c)
{
    if (!hs_lm_sincos_poly(x, s, c)) {
        *s = sin(x);
        *c = cos(x);
    }
}

#endif
