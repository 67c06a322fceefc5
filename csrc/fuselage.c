/* fuselage.c - fuselage loads from coefficient tables (paper Section 5,
 * Eqs. 81-83): table check, bilinear coefficient lookup, forces and moments.
 * See fuselage.h for the angles, the table layout and the interpolation rules.
 *
 * helisim/fuselage.py (FuselageTable.evaluate, FuselageTable.loads) implements
 * the same arithmetic in NumPy, operation for operation; keep the two in step.
 */
#include "fuselage.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* pi, 2 pi, pi/2 to double precision (M_PI is not part of C11); the three
 * doubles are exact multiples of each other (powers of two). */
#define HS_FUS_PI 3.14159265358979323846
#define HS_FUS_TWO_PI 6.28318530717958647693
#define HS_FUS_HALF_PI 1.57079632679489661923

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

/* O(1) cell index i in [0, n-2] and fraction f on a uniform grid; x is clamped
 * to the grid (guards the ends against rounding of x0 and dx). */
static int cell(double x, double x0, double dx, int n, double *f)
{
    const double tmax = (double)(n - 1);
    double t = (x - x0) / dx;
    if (!(t > 0.0))
        t = 0.0;
    if (t > tmax)
        t = tmax;
    int i = (int)t; /* t >= 0: truncation = floor */
    if (i > n - 2)
        i = n - 2;
    *f = t - (double)i;
    return i;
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

    double f, g;
    const int i = cell(a, t->alpha0, t->dalpha, t->n_alpha, &f);
    const int j = cell(b, t->beta0, t->dbeta, t->n_beta, &g);
    const size_t na = (size_t)t->n_alpha;
    const size_t o0 = (size_t)j * na + (size_t)i;
    const size_t o1 = o0 + na;
    for (int k = 0; k < HS_FUS_NCOEF; ++k) {
        const double *tab = t->c[k];
        const double v0 = (1.0 - f) * tab[o0] + f * tab[o0 + 1];
        const double v1 = (1.0 - f) * tab[o1] + f * tab[o1 + 1];
        c[k] = (1.0 - g) * v0 + g * v1;
    }
}

void hs_fuselage_loads(const hs_fuselage_table_t *t, double rho, double S_ref, double L_ref,
                       const double r_fus[3], const double V_air_b[3], const double omega_b[3],
                       double F_b[3], double M_b[3])
{
    const double *r = r_fus, *w = omega_b;
    /* Eq. 81: velocity of the aerodynamic centre relative to the air. */
    const double va[3] = {
        V_air_b[0] + (w[1] * r[2] - w[2] * r[1]),
        V_air_b[1] + (w[2] * r[0] - w[0] * r[2]),
        V_air_b[2] + (w[0] * r[1] - w[1] * r[0]),
    };
    const double uw2 = va[0] * va[0] + va[2] * va[2];
    const double v2 = uw2 + va[1] * va[1];
    if (v2 == 0.0) { /* no airspeed (or below the square's underflow): no loads */
        for (int k = 0; k < 3; ++k) {
            F_b[k] = 0.0;
            M_b[k] = 0.0;
        }
        return;
    }
    const double alpha = atan2(va[2], va[0]);
    const double beta = atan2(va[1], sqrt(uw2)); /* = asin(v/|V|) */
    double c[6];
    hs_fuselage_coeffs(t, alpha, beta, c);

    /* Eqs. 82-83 (moments about the aerodynamic centre), then about the CG. */
    const double qs = 0.5 * rho * S_ref * v2;
    const double qsl = qs * L_ref;
    double F[3], Ma[3];
    for (int k = 0; k < 3; ++k) {
        F[k] = qs * c[k];
        Ma[k] = qsl * c[3 + k];
    }
    M_b[0] = Ma[0] + (r[1] * F[2] - r[2] * F[1]);
    M_b[1] = Ma[1] + (r[2] * F[0] - r[0] * F[2]);
    M_b[2] = Ma[2] + (r[0] * F[1] - r[1] * F[0]);
    F_b[0] = F[0];
    F_b[1] = F[1];
    F_b[2] = F[2];
}
