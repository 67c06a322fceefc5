/* fuselage.h - fuselage aerodynamic loads from coefficient tables (paper
 * Section 5, Eqs. 81-83); implemented in fuselage.c, built-in Bo-105 table in
 * the generated fuselage_table.c.
 *
 * Six coefficient tables c[k](alpha_f, beta_f), in the order HS_FUS_CX ..
 * HS_FUS_MZ: body-axis forces cx, cy, cz and roll, pitch, yaw moments mx, my,
 * mz about the fuselage aerodynamic centre.  The tables are built by
 * helisim/fuselage.py (FuselageTable.grid()) from the package's data file
 * helisim/data/fuselage_bo105.csv (format "helisim-fuselage 1", documented in
 * helisim/fuselage.py).
 *
 * Angles (body axes x fwd, y right, z down; (u, v, w) = velocity of the
 * aerodynamic centre relative to the air):
 *     alpha_f = atan2(w, u)                       in [-pi, pi]
 *     beta_f  = asin(v/|V|) = atan2(v, sqrt(u^2 + w^2))   in [-pi/2, pi/2]
 *
 * Grid: alpha_i = alpha0 + i * dalpha, i = 0 .. n_alpha-1, uniform over
 * [-pi, pi] with both ends present (equal values at the two ends);
 * beta_j = beta0 + j * dbeta, j = 0 .. n_beta-1, uniform over [-pi/2, pi/2]
 * (the rows j = 0 and j = n_beta-1 do not depend on alpha: the flow direction
 * at the poles beta = +-pi/2 does not).  Element (j, i) of c[k] is at index
 * j * n_alpha + i.
 *
 * Interpolation (hs_fuselage_coeffs): any finite (alpha, beta) is read as the
 * flow direction (cos b cos a, sin b, cos b sin a): beta is wrapped into
 * [-pi, pi), a beta beyond +-pi/2 becomes +-pi - beta with alpha + pi, alpha is
 * wrapped into [-pi, pi); then bilinear on the grid (O(1) index).  NaN or
 * infinite angles give NaN coefficients.
 *
 * Loads (hs_fuselage_loads): V = V_air_b + omega_b x r_fus (Eq. 81),
 * q = rho |V|^2 / 2, F = q S_ref (cx, cy, cz) (Eq. 82),
 * M = q S_ref L_ref (mx, my, mz) + r_fus x F (Eq. 83 plus the transfer to the
 * CG); zero loads at zero local airspeed.  The angles by the lane kernels'
 * atan2 (lane_math.h), the arithmetic in hs_fuselage_lane below, branch-free,
 * which the batch's vector kernels run for many vehicles at once
 * (hs_fuselage_lanes, fuselage_lanes.inc): the same bits.
 *
 * Tables are read-only; nothing here allocates or touches global state, so a
 * table may be shared by any number of threads.
 */
#ifndef HS_FUSELAGE_H
#define HS_FUSELAGE_H

#include "helisim.h"
#include "lane_math.h"

#include <stddef.h>

enum {
    HS_FUS_CX = 0, /* force, body x [-] */
    HS_FUS_CY = 1, /* force, body y [-] */
    HS_FUS_CZ = 2, /* force, body z [-] */
    HS_FUS_MX = 3, /* rolling moment [-] */
    HS_FUS_MY = 4, /* pitching moment [-] */
    HS_FUS_MZ = 5, /* yawing moment [-] */
    HS_FUS_NCOEF = 6
};

/* hs_fuselage_table_t and hs_fuselage_bo105() are declared in helisim.h. */

/* 0 if the table is consistent (non-NULL arrays, n >= 2, grids covering
 * [-pi, pi] x [-pi/2, pi/2], finite values, equal values at alpha = +-pi,
 * alpha-independent pole rows), 1 otherwise. */
int hs_fuselage_check(const hs_fuselage_table_t *t);

/* The six coefficients at (alpha, beta) [rad], order HS_FUS_CX .. HS_FUS_MZ. */
void hs_fuselage_coeffs(const hs_fuselage_table_t *t, double alpha, double beta, double c[6]);

/* Fuselage force F_b [N] and moment M_b [N m] about the CG, body axes.
 * rho [kg/m^3]; S_ref [m^2], L_ref [m]: the table's reference area and length;
 * r_fus: aerodynamic centre with respect to the CG [m]; V_air_b: CG velocity
 * relative to the air [m/s]; omega_b: body rates [rad/s]; all body axes. */
void hs_fuselage_loads(const hs_fuselage_table_t *t, double rho, double S_ref, double L_ref,
                       const double r_fus[3], const double V_air_b[3], const double omega_b[3],
                       double F_b[3], double M_b[3]);

/* pi, 2 pi, pi/2 to double precision (M_PI is not part of C11); the three
 * doubles are exact multiples of each other (powers of two). */
#define HS_FUS_PI 3.14159265358979323846
#define HS_FUS_TWO_PI 6.28318530717958647693
#define HS_FUS_HALF_PI 1.57079632679489661923

/* O(1) cell index i in [0, n-2] and fraction f on a uniform grid; x is clamped
 * to the grid (guards the ends against rounding of x0 and dx; NaN goes to the
 * first cell).  Selects, no branch: the lane loops vectorise it. */
HS_LM_INLINE int hs_fuselage_cell(double x, double x0, double dx, int n, double *f)
{
    const double tmax = (double)(n - 1);
    double t = (x - x0) / dx;
    t = t > 0.0 ? t : 0.0;
    t = t > tmax ? tmax : t;
    int i = (int)t; /* t >= 0: truncation = floor */
    i = i > n - 2 ? n - 2 : i;
    *f = t - (double)i;
    return i;
}

/* A table's arrays and grid as plain values (hs_fuselage_grid): passed by
 * value into the inlined lane code, they stay in registers across a loop
 * over lanes (loads of the table's pointer array inside the loop keep the
 * compiler from vectorising it). */
typedef struct hs_fuselage_grid {
    const double *cx, *cy, *cz, *mx, *my, *mz;
    double alpha0, dalpha, beta0, dbeta;
    int n_alpha, n_beta;
} hs_fuselage_grid_t;

static inline hs_fuselage_grid_t hs_fuselage_grid(const hs_fuselage_table_t *t)
{
    const hs_fuselage_grid_t g = {t->c[HS_FUS_CX], t->c[HS_FUS_CY], t->c[HS_FUS_CZ],
                                  t->c[HS_FUS_MX], t->c[HS_FUS_MY], t->c[HS_FUS_MZ],
                                  t->alpha0, t->dalpha, t->beta0, t->dbeta,
                                  t->n_alpha, t->n_beta};
    return g;
}

/* The six coefficients c[k os], k = HS_FUS_CX .. HS_FUS_MZ, bilinear at the
 * table angles (a, b) in [-pi, pi) x [-pi/2, pi/2]. */
HS_LM_INLINE void hs_fuselage_bilinear(const hs_fuselage_grid_t t, double a, double b, double *c,
                                       size_t os)
{
    double f, g;
    const int i = hs_fuselage_cell(a, t.alpha0, t.dalpha, t.n_alpha, &f);
    const int j = hs_fuselage_cell(b, t.beta0, t.dbeta, t.n_beta, &g);
    const size_t na = (size_t)t.n_alpha;
    const size_t o0 = (size_t)j * na + (size_t)i;
    const size_t o1 = o0 + na;
#define HS_FUS_BILINEAR(k, tab)                                                                   \
    do {                                                                                          \
        const double v0 = (1.0 - f) * (tab)[o0] + f * (tab)[o0 + 1];                              \
        const double v1 = (1.0 - f) * (tab)[o1] + f * (tab)[o1 + 1];                              \
        c[(size_t)(k) * os] = (1.0 - g) * v0 + g * v1;                                            \
    } while (0)
    HS_FUS_BILINEAR(HS_FUS_CX, t.cx);
    HS_FUS_BILINEAR(HS_FUS_CY, t.cy);
    HS_FUS_BILINEAR(HS_FUS_CZ, t.cz);
    HS_FUS_BILINEAR(HS_FUS_MX, t.mx);
    HS_FUS_BILINEAR(HS_FUS_MY, t.my);
    HS_FUS_BILINEAR(HS_FUS_MZ, t.mz);
#undef HS_FUS_BILINEAR
}

/* The loads of hs_fuselage_loads, one vehicle, without a branch, so that a
 * loop over vehicles vectorises (lanes.c, hs_fuselage_lanes; the
 * single-vehicle hs_fuselage_loads is this with os = 1, so both give the same
 * bits).  kq = 0.5 rho S_ref, formed by the caller as that product;
 * (Vx, Vy, Vz) = V_air_b, (wx, wy, wz) = omega_b; out[k os]: F_b (k = 0..2)
 * and M_b (k = 3..5).  The angles by the lanes' atan2 (lane_math.h, within 4
 * ulp of libm's): alpha in [-pi, pi], beta in [-pi/2, pi/2], which
 * hs_fuselage_coeffs' wrapping leaves as they are but for alpha = pi (-pi);
 * its fold of a beta beyond +-pi/2 is kept for exactness.  Zero local
 * airspeed: zero loads.  A NaN velocity gives NaN loads (through |V|^2). */
HS_LM_INLINE void hs_fuselage_lane(const hs_fuselage_grid_t t, double kq, double L_ref,
                                   const double r[3], double Vx, double Vy, double Vz,
                                   double wx, double wy, double wz, double *out, size_t os)
{
    /* Eq. 81: velocity of the aerodynamic centre relative to the air. */
    const double va0 = Vx + (wy * r[2] - wz * r[1]);
    const double va1 = Vy + (wz * r[0] - wx * r[2]);
    const double va2 = Vz + (wx * r[1] - wy * r[0]);
    const double uw2 = va0 * va0 + va2 * va2;
    const double v2 = uw2 + va1 * va1;
    const double alpha = hs_lm_atan2(va2, va0);
    const double beta = hs_lm_atan2(va1, sqrt(uw2)); /* = asin(v/|V|) */
    /* hs_fuselage_coeffs' mapping onto the table ranges, for these ranges */
    double b = beta, a = alpha;
    const int over = b > HS_FUS_HALF_PI, under = b < -HS_FUS_HALF_PI;
    const double b_over = HS_FUS_PI - b, b_under = -HS_FUS_PI - b, a_turned = a + HS_FUS_PI;
    b = over ? b_over : b;
    b = under ? b_under : b;
    a = (over || under) ? a_turned : a;
    const double a_wrapped = a - HS_FUS_TWO_PI;   /* a in [-pi, 2 pi]: wrap_pi */
    a = a >= HS_FUS_PI ? a_wrapped : a;
    double c[HS_FUS_NCOEF];
    hs_fuselage_bilinear(t, a, b, c, 1);

    /* Eqs. 82-83 (moments about the aerodynamic centre), then about the CG. */
    const double qs = kq * v2;
    const double qsl = qs * L_ref;
    const double F0 = qs * c[0], F1 = qs * c[1], F2 = qs * c[2];
    const double M0 = qsl * c[3] + (r[1] * F2 - r[2] * F1);
    const double M1 = qsl * c[4] + (r[2] * F0 - r[0] * F2);
    const double M2 = qsl * c[5] + (r[0] * F1 - r[1] * F0);
    /* no airspeed (or below the square's underflow): v2 = 0, so qs = 0 and
     * the loads are +-0 (the table is finite, f and g in [0, 1]); + 0.0
     * leaves every other value as it is and makes them +0 (a select here
     * would let the compiler sink the table reads under a mask: no gathers) */
    out[0] = F0 + 0.0;
    out[os] = F1 + 0.0;
    out[2 * os] = F2 + 0.0;
    out[3 * os] = M0 + 0.0;
    out[4 * os] = M1 + 0.0;
    out[5 * os] = M2 + 0.0;
}

#endif
