/* airfoil.c - 360-degree airfoil section tables: consistency check and
 * evaluation (see airfoil.h for the table layout and the interpolation rules).
 *
 * helisim/airfoil.py (AirfoilTable.evaluate) implements the same arithmetic in
 * NumPy, operation for operation; keep the two in step.
 */
#include "airfoil.h"

#include <math.h>
#include <stdint.h>
#include <stddef.h>

/* pi and 2 pi to double precision (M_PI is not part of C11). */
#define HS_AF_PI 3.14159265358979323846
#define HS_AF_TWO_PI 6.28318530717958647693

/* Tolerances of hs_airfoil_check: grid ends within 1e-9 rad of -pi and +pi
 * (far below any meaningful angle step, far above the rounding of
 * alpha0 + (n-1) dalpha); end values equal within 1e-12 relative. */
#define HS_AF_GRID_TOL 1e-9
#define HS_AF_END_TOL 1e-12

int hs_airfoil_check(const hs_airfoil_t *af)
{
    if (af == NULL || af->re == NULL || af->cl == NULL || af->cd == NULL || af->cm == NULL)
        return 1;
    if (af->n_alpha < 2 || af->n_re < 1)
        return 1;
    /* the three tables of n_re * n_alpha doubles (and the model's copy of
     * them with re) must be addressable without overflow */
    if ((size_t)af->n_re > SIZE_MAX / sizeof(double) / 4 / (size_t)af->n_alpha)
        return 1;
    if (!isfinite(af->alpha0) || !isfinite(af->dalpha) || !(af->dalpha > 0.0))
        return 1;
    if (!(fabs(af->alpha0 + HS_AF_PI) <= HS_AF_GRID_TOL))
        return 1;
    {
        const double last = af->alpha0 + (double)(af->n_alpha - 1) * af->dalpha;
        if (!(fabs(last - HS_AF_PI) <= HS_AF_GRID_TOL))
            return 1;
    }
    for (int r = 0; r < af->n_re; ++r) {
        if (!isfinite(af->re[r]) || !(af->re[r] > 0.0))
            return 1;
        if (r > 0 && !(af->re[r] > af->re[r - 1]))
            return 1;
        if (af->log_re != NULL && !(af->log_re[r] == log(af->re[r])))
            return 1;
    }
    const size_t n_alpha = (size_t)af->n_alpha;
    const double *tabs[3] = {af->cl, af->cd, af->cm};
    for (size_t r = 0; r < (size_t)af->n_re; ++r) {
        for (int t = 0; t < 3; ++t) {
            const double *row = tabs[t] + r * n_alpha;
            for (size_t k = 0; k < n_alpha; ++k) {
                if (!isfinite(row[k]))
                    return 1;
                if (t == 1 && row[k] < 0.0)
                    return 1;
            }
            const double a = row[0], b = row[n_alpha - 1];
            if (!(fabs(a - b) <= HS_AF_END_TOL * (1.0 + fabs(a))))
                return 1;
        }
    }
    return 0;
}

/* alpha wrapped into [-pi, pi).  fmod is exact, and the single correction
 * step is exact too (Sterbenz), so no rounding can leave the interval. */
static double wrap_pi(double alpha)
{
    if (alpha >= -HS_AF_PI && alpha < HS_AF_PI)
        return alpha; /* already there (atan2's range): what fmod would return */
    double a = fmod(alpha, HS_AF_TWO_PI); /* in (-2 pi, 2 pi) */
    if (a >= HS_AF_PI)
        a -= HS_AF_TWO_PI;
    else if (a < -HS_AF_PI)
        a += HS_AF_TWO_PI;
    return a;
}

/* Linear interpolation along one row at index i, fraction f. */
static double row_interp(const double *row, int i, double f)
{
    return (1.0 - f) * row[i] + f * row[i + 1];
}

void hs_airfoil_eval(const hs_airfoil_t *af, double alpha, double re,
                     double *cl, double *cd, double *cm)
{
    if (af == NULL || !isfinite(alpha) || isnan(re)) {
        if (cl) *cl = NAN;
        if (cd) *cd = NAN;
        if (cm) *cm = NAN;
        return;
    }

    /* alpha: O(1) index on the uniform grid, guarded at both ends. */
    const double a = wrap_pi(alpha);
    const double tmax = (double)(af->n_alpha - 1);
    double t = (a - af->alpha0) / af->dalpha;
    if (!(t > 0.0))
        t = 0.0;
    if (t > tmax)
        t = tmax;
    int i = (int)t; /* t >= 0: truncation = floor */
    if (i > af->n_alpha - 2)
        i = af->n_alpha - 2;
    const double f = t - (double)i;

    /* Re: bracketing rows j, j+1 and weight w in [0, 1], linear in log(Re);
     * Re is clamped to the table range. */
    const int n_re = af->n_re;
    int j = 0;
    double w = 0.0;
    if (n_re > 1) {
        if (re <= af->re[0]) {
            j = 0;
            w = 0.0;
        } else if (re >= af->re[n_re - 1]) {
            j = n_re - 2;
            w = 1.0;
        } else {
            while (j < n_re - 2 && af->re[j + 1] < re)
                ++j;
            /* one log per lookup with the table's log(re) (else three, same result) */
            const double l0 = af->log_re != NULL ? af->log_re[j] : log(af->re[j]);
            const double l1 = af->log_re != NULL ? af->log_re[j + 1] : log(af->re[j + 1]);
            w = (log(re) - l0) / (l1 - l0);
        }
    }

    const size_t n_alpha = (size_t)af->n_alpha;
    const size_t o0 = (size_t)j * n_alpha;
    const size_t o1 = (n_re > 1) ? o0 + n_alpha : o0;
    if (cl) *cl = (1.0 - w) * row_interp(af->cl + o0, i, f) + w * row_interp(af->cl + o1, i, f);
    if (cd) *cd = (1.0 - w) * row_interp(af->cd + o0, i, f) + w * row_interp(af->cd + o1, i, f);
    if (cm) *cm = (1.0 - w) * row_interp(af->cm + o0, i, f) + w * row_interp(af->cm + o1, i, f);
}
