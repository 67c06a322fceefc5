/* fuselage.c - fuselage loads from coefficient tables (paper Section 5,
 * Eqs. 81-83): table check, bilinear coefficient lookup, forces and moments.
 * See fuselage.h for the angles, the table layout and the interpolation rules.
 *
 * helisim/fuselage.py (FuselageTable.evaluate, FuselageTable.loads) implements
 * the same arithmetic in NumPy, operation for operation, but for the angles of
 * the loads (NumPy's arctan2 there, the lanes' atan2 here); keep the two in
 * step.  The loads' arithmetic is fuselage.h's hs_fuselage_lane, which the
 * batch's vector kernels run for a block of vehicles (fuselage_lanes.inc).
 */
#include "fuselage.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* Tolerances of hs_fuselage_check: grid ends within 1e-9 rad of the range ends
 * (far below any meaningful angle step, far above the rounding of
 * x0 + (n-1) dx); values that must be equal agree within 1e-12 relative. */
#define HS_FUS_GRID_TOL 1e-9
#define HS_FUS_EQ_TOL 1e-12

static int near_equal(double a, double b)
{
    return fabs(a - b) <= HS_FUS_EQ_TOL * (1.0 + fabs(a));
}

static int axis_ok(int n, double x0, double dx, double lo, double hi)
{
    if (n < 2 || !isfinite(x0) || !isfinite(dx) || !(dx > 0.0))
        return 0;
    if (!(fabs(x0 - lo) <= HS_FUS_GRID_TOL))
        return 0;
    return fabs(x0 + (double)(n - 1) * dx - hi) <= HS_FUS_GRID_TOL;
}

int hs_fuselage_check(const hs_fuselage_table_t *t)
{
    if (t == NULL)
        return 1;
    if (!axis_ok(t->n_alpha, t->alpha0, t->dalpha, -HS_FUS_PI, HS_FUS_PI))
        return 1;
    if (!axis_ok(t->n_beta, t->beta0, t->dbeta, -HS_FUS_HALF_PI, HS_FUS_HALF_PI))
        return 1;
    const size_t na = (size_t)t->n_alpha, nb = (size_t)t->n_beta;
    /* the model copies HS_FUS_NCOEF tables of na * nb doubles into one block */
    if (nb > SIZE_MAX / sizeof(double) / HS_FUS_NCOEF / na)
        return 1;
    for (int k = 0; k < HS_FUS_NCOEF; ++k) {
        const double *c = t->c[k];
        if (c == NULL)
            return 1;
        for (size_t m = 0; m < na * nb; ++m)
            if (!isfinite(c[m]))
                return 1;
        for (size_t j = 0; j < nb; ++j)
            if (!near_equal(c[j * na], c[j * na + na - 1]))
                return 1;
        for (size_t i = 1; i < na; ++i)
            if (!near_equal(c[0], c[i]) || !near_equal(c[(nb - 1) * na], c[(nb - 1) * na + i]))
                return 1;
    }
    return 0;
}

/* x wrapped into [-pi, pi).  fmod is exact, and the single correction step is
 * exact too (Sterbenz), so no rounding can leave the interval. */
static double wrap_pi(double x)
{
    double a = fmod(x, HS_FUS_TWO_PI); /* in (-2 pi, 2 pi) */
    if (a >= HS_FUS_PI)
        a -= HS_FUS_TWO_PI;
    else if (a < -HS_FUS_PI)
        a += HS_FUS_TWO_PI;
    return a;
}

void hs_fuselage_coeffs(const hs_fuselage_table_t *t, double alpha, double beta, double c[6])
{
    if (!isfinite(alpha) || !isfinite(beta)) {
        for (int k = 0; k < HS_FUS_NCOEF; ++k)
            c[k] = NAN;
        return;
    }
    /* The flow direction (cos b cos a, sin b, cos b sin a) onto the table
     * ranges: beta beyond +-pi/2 is the same direction as +-pi - beta with
     * alpha + pi (both subtractions are exact, Sterbenz). */
    double b = wrap_pi(beta);
    double a = alpha;
    if (b > HS_FUS_HALF_PI) {
        b = HS_FUS_PI - b;
        a += HS_FUS_PI;
    } else if (b < -HS_FUS_HALF_PI) {
        b = -HS_FUS_PI - b;
        a += HS_FUS_PI;
    }
    a = wrap_pi(a);
    hs_fuselage_bilinear(hs_fuselage_grid(t), a, b, c, 1);
}

void hs_fuselage_loads(const hs_fuselage_table_t *t, double rho, double S_ref, double L_ref,
                       const double r_fus[3], const double V_air_b[3], const double omega_b[3],
                       double F_b[3], double M_b[3])
{
    const double kq = 0.5 * rho * S_ref;
    double out[6];
    hs_fuselage_lane(hs_fuselage_grid(t), kq, L_ref, r_fus, V_air_b[0], V_air_b[1], V_air_b[2], omega_b[0],
                     omega_b[1], omega_b[2], out, 1);
    for (int k = 0; k < 3; ++k) {
        F_b[k] = out[k];
        M_b[k] = out[3 + k];
    }
}
