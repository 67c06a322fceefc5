/*
 * inflow.c - main-rotor inflow sub-models (paper Section 3.5, Eqs. 62-65).
 *
 * Sources (formulas restated in shared/reference/MODEL_NOTES.md):
 *  [J05]  W. Johnson, "Model for Vortex Ring State Influence on Rotorcraft
 *         Flight Dynamics", NASA/TP-2005-213477, Dec. 2005 (baseline model,
 *         Table 4 parameters; VRS model).
 *  [PP81] D. M. Pitt, D. A. Peters, "Theoretical Prediction of Dynamic-Inflow
 *         Derivatives", Vertica 5(1), 1981, 21-34.
 *  [PH88] D. A. Peters, N. HaQuang, "Dynamic Inflow for Practical
 *         Applications", JAHS 33(4), 1988, 64-68 (L matrix, V_T, V_M).
 *  [CB55] I. C. Cheeseman, W. E. Bennett, "The Effect of the Ground on a
 *         Helicopter Rotor in Forward Flight", ARC R&M 3021, 1955.
 *  Paper: Eqs. 62-65 (the model being reproduced).
 *
 * Pure functions: no allocation, no mutable static or global state.
 */
#include "inflow.h"

#include <math.h>
#include <stddef.h>

#define HS_PI 3.14159265358979323846

/* ================================================================ Johnson
 * Normalisation [J05]: v_h hover induced velocity, Vx = in-plane speed / v_h,
 * Vz = climb speed / v_h (positive up), v = induced velocity / v_h.
 * Momentum theory: v = 1 / sqrt(Vx^2 + (Vz + v)^2), i.e. h(v) = 1 with
 *   h(v) = v^2 (Vx^2 + (Vz + v)^2).
 */

/* Baseline parameters, [J05] Table 4. */
static const double J_VZA = -1.5;
static const double J_VZB = -2.1;
static const double J_VXC = 0.75;
/* VRS parameters [J05]. */
static const double J_VZD = HS_J05_VZD;
static const double J_VZN = -0.45;
static const double J_QN = 0.85;    /* (Vz + v) at N */
static const double J_VZX = -1.5;
static const double J_QX = 1.25;    /* (Vz + v) at X */
static const double J_VZE = -2.0;
static const double J_VXM = HS_J05_VXM;
/* Start (as a fraction of VxC) of the blend of the A'-B' bridge into momentum
 * theory; see jb_baseline.  Momentum theory has a single root for every Vz
 * once Vx > 0.62 (checked numerically), so it is unambiguous on the blend. */
static const double J_BLEND0 = 0.9;

/* |(a, b)| (inflow.h: hypot's value, cheaper where it can be) */
static inline double norm2(double a, double b)
{
    int ok = 1;
    return hs_inflow_norm2_e(1, a, b, &ok);
}

static double mt_h(double v, double Vx, double Vz)
{
    double u = Vz + v;
    return v * v * (Vx * Vx + u * u);
}

/*
 * A positive root of h(v) = 1: the largest (largest != 0: the "normal
 * working state" branch that continues the climb solution) or the smallest
 * (the windmill-brake branch in fast descent).  Where the root is unique both
 * give it.
 *
 * h'(v) = 2 v q(v), q(v) = 2 v^2 + 3 Vz v + Vz^2 + Vx^2, so for v > 0 h has
 * stationary points only when Vz < 0 and Vz^2 > 8 Vx^2, at
 * v1,2 = (-3 Vz -+ sqrt(Vz^2 - 8 Vx^2)) / 4 (local max at v1, min at v2).
 * h increases on [0, v1] and [v2, inf), so each root lies on a known monotone
 * bracket; it is found in closed form in axial flow and otherwise by Newton
 * steps safeguarded by bisection (never leaves the bracket, never NaN).
 */
static double mt_root(double Vx, double Vz, int largest)
{
    Vx = fabs(Vx);
    if (Vx == 0.0) {
        /* Axial flow: v (Vz + v) = 1 (normal) or = -1 (windmill, Vz <= -2). */
        double hz = 0.5 * Vz;
        if (largest || Vz > -2.0) {
            /* v = -Vz/2 + sqrt(Vz^2/4 + 1), written without cancellation. */
            double rt = hypot(hz, 1.0);
            return (Vz >= 0.0) ? 1.0 / (hz + rt) : -hz + rt;
        }
        /* v = -Vz/2 - sqrt(Vz^2/4 - 1) = 1 / (-Vz/2 + sqrt(Vz^2/4 - 1)). */
        {
            double a = -hz;                          /* a >= 1 */
            double ia = 1.0 / a;
            double rt = a * sqrt((1.0 - ia) * (1.0 + ia));   /* no overflow */
            return 1.0 / (a + rt);
        }
    }

    /* S = |(Vx, Vz)| > 1e4 (and > 1e50), tested without forming S: the
     * squares are formed only where they cannot overflow */
    const double ax = Vx, az = fabs(Vz);
    const int S_gt_1e4 = ax > 1.0e4 || az > 1.0e4 || ax * ax + az * az > 1.0e8;
    int small_root = !largest || Vz >= 0.0 || 8.0 * Vx * Vx >= Vz * Vz;
    if (S_gt_1e4 && small_root) {
        /* The root sought is ~1/S: fixed-point iteration of v = 1/hypot(Vx,
         * Vz + v), contraction factor ~1/S^2 <= 1e-8, three steps give full
         * double precision. */
        double v = 1.0 / hypot(Vx, Vz);
        for (int i = 0; i < 3; ++i)
            v = 1.0 / hypot(Vx, Vz + v);
        return v;
    }
    if (ax > 1.0e50 || az > 1.0e50 || ax * ax + az * az > 1.0e100) {
        /* Largest root with three roots and astronomically large speed:
         * v (Vz + v) ~ 1, v ~ -Vz (never used by the Johnson model). */
        return -Vz;
    }

    double lo = 0.0;
    double hi = fmax(1.0, 1.0 - Vz);     /* h(hi) >= 1: v >= 1 and Vz + v >= 1 */
    double disc = Vz * Vz - 8.0 * Vx * Vx;
    if (Vz < 0.0 && disc > 0.0) {
        double sq = sqrt(disc);
        double v1 = 0.25 * (-3.0 * Vz - sq);
        double v2 = 0.25 * (-3.0 * Vz + sq);
        if (largest) {
            if (mt_h(v2, Vx, Vz) <= 1.0)
                lo = v2;
            else
                hi = v1;
        } else {
            if (mt_h(v1, Vx, Vz) >= 1.0)
                hi = v1;
            else
                lo = v2;
        }
    }
    /* h(1/Vx) >= 1 as well: a tighter upper end when inside the bracket. */
    {
        double w = 1.0 / Vx;
        if (w > lo && w < hi)
            hi = w;
    }

    /* Quadratic convergence is seen when a Newton step is below 1e-6 relative
     * and below 1e-2 of the step before: the error left is then of order the
     * step squared (1e-12), and one more Newton step takes it to rounding; that
     * step ends the loop.  (Iterating on only bisects the rounding noise of h,
     * 10-20 wasted steps a root.)  Near the fold of h (a double root) Newton
     * converges linearly, the ratio test fails and the loop runs to the
     * 1e-15 criteria as before. */
    /* Start of the largest root: the axial-flow root of v (Vz + v) = 1 (exact at
     * Vx = 0, within O(Vx^2) of the root for small Vx, above it since
     * h(v_ax) = 1 + v_ax^2 Vx^2) where it lies in the bracket, else hi: 42 %
     * fewer Newton steps than starting at hi over Vx in 1e-4..10, Vz in -4.8..3.2
     * (none fewer near hover, where hi = 1 is as close). */
    double x = 0.5 * (lo + hi);
    if (largest) {
        const double hz = 0.5 * Vz, rt = sqrt(1.0 + hz * hz);   /* |Vz| <= 1e50 here */
        const double v_ax = (Vz >= 0.0) ? 1.0 / (hz + rt) : -hz + rt;
        x = (v_ax > lo && v_ax < hi) ? v_ax : hi;
    }
    int polish = 0;
    double step_prev = HUGE_VAL;
    for (int it = 0; it < 200; ++it) {
        double u = Vz + x;
        double f = x * x * (Vx * Vx + u * u) - 1.0;
        if (f == 0.0)
            return x;
        if (f < 0.0)
            lo = x;
        else
            hi = x;
        double df = 2.0 * x * (Vx * Vx + 2.0 * x * x + 3.0 * Vz * x + Vz * Vz);
        double xn = (df > 0.0) ? x - f / df : NAN;
        int newton = xn > lo && xn < hi;
        if (polish)
            return newton ? xn : x;
        if (!newton)
            xn = 0.5 * (lo + hi);
        if (fabs(xn - x) <= 1.0e-15 * xn || hi - lo <= 1.0e-15 * hi)
            return xn;
        double step = fabs(xn - x);
        /* Quadratic convergence, seen in two Newton steps (the second below 1e-2
         * of the first): the error left after xn is about |h''| step^2 / (2 h'),
         * and below half an ulp of xn (1.1e-16) xn is the root to rounding: it is
         * returned without the polishing step (one Newton step fewer near hover) */
        if (newton && step_prev < 1e300 && step <= 1.0e-2 * step_prev) {
            const double d2f = 2.0 * (Vx * Vx + 6.0 * x * x + 6.0 * Vz * x + Vz * Vz);
            if (fabs(d2f) * step * step <= 2.2e-16 * df * xn)
                return xn;
        }
        polish = newton && step <= 1.0e-6 * xn && step <= 1.0e-2 * step_prev;
        step_prev = newton ? step : HUGE_VAL;
        x = xn;
    }
    return x;
}

/* dv/dVz on a momentum-theory root (implicit differentiation of h = 1). */
static double mt_dv(double Vx, double Vz, double v)
{
    double u = Vz + v;
    double den = Vx * Vx + u * u + v * u;
    return (den != 0.0 && isfinite(den)) ? -v * u / den : 0.0;
}

static double smoothstep01(double t)
{
    if (t <= 0.0)
        return 0.0;
    if (t >= 1.0)
        return 1.0;
    return t * t * (3.0 - 2.0 * t);
}

/*
 * z p(z), p quadratic, with value y0 and slope m0 at z0 and value y1 at z1
 * (z0, z1 != 0): the [J05] form v = b Vz + c Vz^2 + d Vz^3 fitted to three
 * conditions, written through p(z) = v/z so that no linear system is solved.
 *   p(z0) = y0/z0, p'(z0) = (m0 - p(z0))/z0, p(z1) = y1/z1.
 */
static void cubic3(double z, double z0, double y0, double m0, double z1, double y1,
                   double *y, double *dy)
{
    double p0 = y0 / z0;
    double p1 = (m0 - p0) / z0;
    double dz = z1 - z0;
    double k = (y1 / z1 - p0 - p1 * dz) / (dz * dz);
    double t = z - z0;
    double p = p0 + t * (p1 + k * t);
    double dp = p1 + 2.0 * k * t;
    *y = z * p;
    if (dy)
        *dy = p + z * dp;
}

/* Cubic Hermite through (x0, y0, slope m0) and (x1, y1, slope m1). */
static double hermite(double x, double x0, double y0, double m0,
                      double x1, double y1, double m1)
{
    double dx = x1 - x0;
    double t = (x - x0) / dx;
    double t2 = t * t, t3 = t2 * t;
    return (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * dx * m0
         + (-2.0 * t3 + 3.0 * t2) * y1 + (t3 - t2) * dx * m1;
}

/*
 * Baseline model [J05]: momentum theory where Vz >= 0 or Vx >= VxC;
 * otherwise the normal-state root for Vz >= VzA', the windmill root for
 * Vz <= VzB', and between them v = b Vz + c Vz^2 + d Vz^3 matching momentum
 * theory's v and dv/dVz at A' and v at B', with
 *   VzA' = VzA + 0.2 (Vx/VxC)^2,  VzB' = VzB + 0.2 (Vx/VxC)^2
 *   (+ 0.7 (VzA' - VzB') (2 Vx/VxC - 1)^3 when Vx/VxC > 0.5).
 * Choice 1 (continuity in Vx; not in [J05]): the bridge does not reproduce
 * momentum theory, so as published v jumps by up to 0.0035 at Vx = VxC
 * (checked numerically).  For 0.9 VxC <= Vx < VxC the bridge is blended into
 * momentum theory with a smoothstep weight (unique root there), which keeps
 * the values at A' and B' and so continuity in Vz.
 * Returns v and dv/dVz (dv may be NULL: not computed).
 */
static void jb_baseline(double Vx, double Vz, double *v, double *dv)
{
    if (Vz >= 0.0 || Vx >= J_VXC) {
        *v = mt_root(Vx, Vz, 1);
        if (dv) *dv = mt_dv(Vx, Vz, *v);
        return;
    }
    double r = Vx / J_VXC;
    double A = J_VZA + 0.2 * r * r;
    double B = J_VZB + 0.2 * r * r;
    if (r > 0.5) {
        double c = 2.0 * r - 1.0;
        B += 0.7 * (A - B) * c * c * c;
    }
    if (Vz >= A) {
        *v = mt_root(Vx, Vz, 1);
        if (dv) *dv = mt_dv(Vx, Vz, *v);
        return;
    }
    if (Vz <= B) {
        *v = mt_root(Vx, Vz, 0);
        if (dv) *dv = mt_dv(Vx, Vz, *v);
        return;
    }
    double vA = mt_root(Vx, A, 1);
    double sA = mt_dv(Vx, A, vA);
    double vB = mt_root(Vx, B, 0);
    double vc, dvc;
    cubic3(Vz, A, vA, sA, B, vB, &vc, &dvc);
    double w = smoothstep01((r - J_BLEND0) / (1.0 - J_BLEND0));
    if (w > 0.0) {
        double vm = mt_root(Vx, Vz, 1);
        double dvm = mt_dv(Vx, Vz, vm);
        vc += w * (vm - vc);
        dvc += w * (dvm - dvc);
    }
    *v = vc;
    if (dv) *dv = dvc;
}

double hs_inflow_johnson_baseline(double Vx, double Vz)
{
    double v;
    if (isnan(Vx) || isnan(Vz))
        return NAN;
    jb_baseline(fabs(Vx), Vz, &v, NULL);
    return v;
}

/*
 * VRS model [J05]: for Vz < 0 and Vx < VxM, v = v_base + Delta(Vz + v) on
 * VzE' < Vz < VzD', with s = Vx / VxM and the shifted points
 *   VzN' = (VzN + VzX)/2 + (VzN - VzX)/2 (1 - s^2)^0.2
 *   VzX' = (VzN + VzX)/2 - (VzN - VzX)/2 (1 - s^2)^1.5
 *   VzE' = VzE + (VzX' - VzX),  VzD' = VzD.
 * Delta is piecewise cubic: value and slope 0 at D'; at N' and X' value
 * [(Vz+v)_P - (VzP' + v_base(VzP'))] g and slope -(1 + dv_base/dVz) (zero heave
 * damping, d(Vz + v)/dVz = 0); value 0 at E'.
 *
 * Speed factor g = (1 - s^6)^0.5.  MODEL_NOTES reports two transcriptions,
 * (1 - s^6)^0.5 and (1 - s)^0.5.  The public implementation that has both
 * (iff-gsc/LADAC, inducedVelocityVortexRingState.m) quotes the report's
 * formula in its comments verbatim, with the PDF text-extraction artefacts
 * "(1-(V x /V xM ) 6 ) 0.5", while its code line drops the exponent; we read
 * the comment as the report's text and the code as a slip.  Both forms give
 * g(0) = 1 and g(1) = 0, which the tests check.
 *
 * Choice 2 (continuity in Vx; not in [J05]): the published slope conditions
 * at N' and X' are not scaled by g, so Delta does not vanish as Vx -> VxM
 * (v jumps by about 0.1 there).  Here the slopes are scaled by g as well: the
 * whole N'/X' increment fades with g.  In axial flight (g = 1) the published
 * model is reproduced exactly; g >= 0.99 for s <= 0.56, so the heave damping
 * at N', X' stays below 0.01 (1 + dv_base/dVz) up to Vx = 0.53.
 * Choice 3 (the report's points at the shifted abscissae): the value at N'
 * and X' subtracts VzP' + v_base(VzP') at the shifted point P' (identical to
 * [J05] in axial flight).
 * On X'-E' (three conditions) the report's three-condition cubic form
 * b Vz + c Vz^2 + d Vz^3 is used, as for the baseline bridge.
 * kappa = f = 1 ([J05] defaults).
 */
double hs_inflow_johnson(double Vx, double Vz)
{
    if (isnan(Vx) || isnan(Vz))
        return NAN;
    Vx = fabs(Vx);
    double vb;
    jb_baseline(Vx, Vz, &vb, NULL);   /* its slope is not needed */
    if (!(Vz < 0.0 && Vx < J_VXM))
        return vb;

    double Dp = J_VZD;
    if (!(Vz < Dp))
        return vb;   /* above D' = VzD: no VRS increment (tested before the powers) */
    double s = Vx / J_VXM;
    double om = 1.0 - s * s;
    double mid = 0.5 * (J_VZN + J_VZX);
    double half = 0.5 * (J_VZN - J_VZX);
    double Np = mid + half * pow(om, 0.2);
    double Xp = mid - half * om * sqrt(om);   /* om^1.5 */
    double Ep = J_VZE + (Xp - J_VZX);
    if (!(Vz > Ep))
        return vb;

    double s3 = s * s * s;
    double g = sqrt(1.0 - s3 * s3);
    double vN, dN, vX, dX;
    jb_baseline(Vx, Np, &vN, &dN);
    jb_baseline(Vx, Xp, &vX, &dX);
    double DN = (J_QN - (Np + vN)) * g;
    double sN = -(1.0 + dN) * g;
    double DX = (J_QX - (Xp + vX)) * g;
    double sX = -(1.0 + dX) * g;

    double delta;
    if (Vz >= Np)
        delta = hermite(Vz, Dp, 0.0, 0.0, Np, DN, sN);
    else if (Vz >= Xp)
        delta = hermite(Vz, Xp, DX, sX, Np, DN, sN);
    else
        cubic3(Vz, Xp, DX, sX, Ep, 0.0, &delta, NULL);
    return vb + delta;
}

/* ============================================================ Pitt-Peters */

/* X = tan(chi/2), chi = atan(mu / |lambda|) the wake skew from the disk
 * normal [PH88]; tan(chi/2) = sin chi / (1 + cos chi) = mu / (V + |lambda|),
 * which equals the paper's sqrt((1 - sin a)/(1 + sin a)) with sin a = |lambda|/V.
 * Reverse flow (lambda < 0) uses |lambda|: the wake then convects upward and
 * the geometry is the mirror image; it also keeps X <= 1, where L1 stays
 * invertible (with signed lambda X > 1 and L1 becomes singular at X = 1.48). */
double hs_inflow_wake_skew(double mu, double lambda)
{
    int ok = 1;
    return hs_inflow_wake_skew_e(1, mu, lambda, &ok);
}

double hs_inflow_wake_angle(double mu, double lambda)
{
    double X = hs_inflow_wake_skew(mu, lambda);
    /* sin a = (1 - X^2)/(1 + X^2), cos a = 2X/(1 + X^2). */
    return atan2(1.0 - X * X, 2.0 * X);
}

/* Paper Eq. 63, with 4/(1 + sin a) = 2 (1 + X^2) and 4 sin a/(1 + sin a) =
 * 2 (1 - X^2).  The off-diagonal signs (-, +) go with the forcing
 * (C_T, -C_L, -C_M); for the forcing (C_T, C_L, C_M) the same matrix with
 * columns 2, 3 negated, [[1/2, 0, a], [0, -2(1+X^2), 0], [a, 0, -2(1-X^2)]],
 * is symmetric.  (The symmetric form with all-positive diagonal that is
 * sometimes quoted has det = 2 (1 + X^2)(1 - 1.542 X^2) and is singular at
 * X = 0.805, i.e. in ordinary forward flight: it cannot be the right one.)
 * Steady, C_L = C_M = 0: lambda_0 = L11 C_T / V_T,
 * lambda_c = L31 C_T / V_T, so lambda_c / lambda_0 = 2 a = (15 pi / 32) X > 0:
 * inflow larger on the downwind side, the classical result. */
void hs_inflow_L1(double X, double L[9])
{
    double a = HS_INFLOW_L1_A * X;
    L[0] = 0.5;  L[1] = 0.0;                 L[2] = -a;
    L[3] = 0.0;  L[4] = 2.0 * (1.0 + X * X); L[5] = 0.0;
    L[6] = a;    L[7] = 0.0;                 L[8] = 2.0 * (1.0 - X * X);
}

void hs_inflow_M(double M[3])
{
    M[0] = HS_INFLOW_M11;
    M[1] = HS_INFLOW_M22;
    M[2] = HS_INFLOW_M33;
}

double hs_inflow_vt(double mu, double lambda)
{
    return hs_inflow_floor_e(norm2(mu, lambda));
}

/* [PH88]: V_M = (mu^2 + lambda (lambda + lambda_m)) / V_T, lambda_m = lambda_0. */
double hs_inflow_vm(double mu, double lambda, double lambda_0, double V_T)
{
    return hs_inflow_vm_e(mu, lambda, lambda_0, V_T);
}

/*
 * Mass-flow parameter of the first-harmonic rows at low thrust.
 *
 * The defect: Pitt-Peters' V_M = (mu^2 + lambda (lambda + lambda_0)) / V_T
 * [PH88] vanishes with the thrust in hover, so the cyclic inflow gain 2 / V_M
 * of the harmonic rows diverges (bounded only by HS_INFLOW_V_MIN): at zero
 * thrust one degree of cyclic gave 7 % of the flapping it gives with uniform
 * inflow, 56 % at 11 % of the hover thrust (measured on the rotor stand).
 * Physically a rotor that carries a first-harmonic (moment) loading moves air
 * even at zero net thrust: the mass flux through each element of the disk is
 * that element's own induced velocity.
 *
 * Remedy: annulus (differential) momentum theory, the classical theory from
 * which the Pitt-Peters hover L matrix is itself derived [PP81]; see also
 * W. Johnson, "Helicopter Theory", Princeton 1980 (Dover 1994), Sect. 2.6 and
 * 10.6.  Each disk element carries dC_T = 2 lambda |lambda| dA / A.  With the
 * linear inflow lambda = r lambda_1 cos(psi - psi_1) alone (zero mean flow,
 * hover) its first moment is
 *   int r cos(psi - psi_1) dC_T = (2/pi) lambda_1 |lambda_1| int_0^1 r^4 dr
 *                                  int_0^2pi |cos|^3 dpsi
 *                                = (16 / (15 pi)) lambda_1 |lambda_1|,
 * while the steady harmonic row of Eq. 62 in hover (L33 = 2) gives
 * V_M lambda_1 / 2: the two agree when V_M = K |lambda_1|,
 * K = 32 / (15 pi) = 0.679.  The harmonic rows use
 *   V_M,h = sqrt(V_M^2 + (K |lambda_1|)^2),  |lambda_1| = hypot(lambda_s, lambda_c),
 * which is Pitt-Peters' V_M when the cyclic inflow is small against the mean
 * flow (at hover thrust and 1 deg of cyclic the correction is 0.4 %), and the
 * annulus-momentum value at zero thrust and speed (a smooth join of the two
 * exact limits; the join itself is our choice).  The uniform row is unchanged.
 * This is a derivation from a published theory; no source printing this
 * exact correction was found (see docs/inflow_notes.md).
 */
double hs_inflow_vm_harmonic(double V_M, double lambda_s, double lambda_c)
{
    int ok = 1;
    return hs_inflow_vm_harmonic_e(1, V_M, lambda_s, lambda_c, &ok);
}

/* Johnson embedding (MODEL_NOTES, "Use in Pitt-Peters", an inference): the
 * steady uniform row of Eq. 62 in hover-like form, lambda_0 = C_T / (2 V_T),
 * returns lambda_emp when V_T = lambda_h^2 / lambda_emp, lambda_h^2 = C_T / 2. */
double hs_inflow_vt_eff(double mu, double mu_z, double C_T)
{
    double m = fabs(mu);
    double lh = sqrt(0.5 * fabs(C_T));
    double mz = (C_T < 0.0) ? -mu_z : mu_z;   /* mirror image for C_T < 0 */
    double vt;
    if (isnan(m) || isnan(mz) || isnan(lh))
        return NAN;
    /* S = |(m, mz)| > 1e4 lambda_h, tested without forming S (the squares
     * only where each side is below L; for L beyond 1e154 an overflowing
     * L^2 sends the call to Johnson's model, right there too) */
    const double L = 1.0e4 * lh, az = fabs(mz);
    if (lh == 0.0) {
        vt = hypot(m, mz);               /* no induced flow: free stream */
    } else if (m > L || az > L || m * m + az * az > L * L) {
        /* Far outside Johnson's special regions (which need |Vx|, |Vz| < 2.2):
         * momentum theory, lambda_emp ~ lambda_h^2 / V (one fixed-point step,
         * relative error < (lambda_h / S)^4); V_T,eff = V_T at lambda_emp. */
        const double S = hypot(m, mz);
        double le = lh * lh / hypot(m, mz + lh * lh / S);
        vt = hypot(m, mz + le);
    } else {
        double J = hs_inflow_johnson(m / lh, mz / lh);
        vt = lh / J;
    }
    return fmax(vt, HS_INFLOW_V_MIN);
}

double hs_inflow_lambda_emp(double mu, double mu_z, double C_T)
{
    return C_T / (2.0 * hs_inflow_vt_eff(mu, mu_z, C_T));
}

/* hs_inflow_pp_rhs with V_T,eff given (vt_given: the Johnson models' VT =
 * hs_inflow_vt_eff(|mu|, mu_z, C_T), computed by the caller) or not */
static int pp_rhs(const double lambda[3], double mu, double mu_z, double C_T, double C_L,
                  double C_M, double k_ge, int vt_model, int vt_given, double vt,
                  double dlam_dtau[3])
{
    if (dlam_dtau == NULL)
        return HS_EINVAL;
    dlam_dtau[0] = dlam_dtau[1] = dlam_dtau[2] = 0.0;
    if (lambda == NULL)
        return HS_EINVAL;
    if (vt_model != HS_INFLOW_VT_PETERS && vt_model != HS_INFLOW_VT_JOHNSON
        && vt_model != HS_INFLOW_VT_JOHNSON_MF)
        return HS_EINVAL;
    if (!(isfinite(lambda[0]) && isfinite(lambda[1]) && isfinite(lambda[2])
          && isfinite(mu) && isfinite(mu_z) && isfinite(C_T) && isfinite(C_L)
          && isfinite(C_M) && isfinite(k_ge)))
        return HS_ENONFINITE;
    if (!(k_ge > 0.0))
        return HS_EINVAL;

    /* VT: Johnson's V_T,eff for the Johnson models (unused for Peters') */
    const double VT = vt_model == HS_INFLOW_VT_PETERS ? 0.0
                      : vt_given ? vt : hs_inflow_vt_eff(fabs(mu), mu_z, C_T);
    double d[3];
    int ok = 1;
    hs_inflow_pp_e(1, lambda[0], lambda[1], lambda[2], mu, mu_z, C_T, C_L, C_M, k_ge, vt_model, VT,
                   d, &ok);
    const double r0 = d[0], r1 = d[1], r2 = d[2];
    if (!(isfinite(r0) && isfinite(r1) && isfinite(r2)))
        return HS_ENONFINITE;
    dlam_dtau[0] = r0;
    dlam_dtau[1] = r1;
    dlam_dtau[2] = r2;
    return HS_OK;
}

int hs_inflow_pp_rhs(const double lambda[3], double mu, double mu_z,
                     double C_T, double C_L, double C_M, double k_ge,
                     int vt_model, double dlam_dtau[3])
{
    return pp_rhs(lambda, mu, mu_z, C_T, C_L, C_M, k_ge, vt_model, 0, 0.0, dlam_dtau);
}

/*
 * Azimuth geometry (DESIGN.md Section 4 / T_(HB)6): the blade at azimuth psi
 * points along (-cos psi, Gamma sin psi) in hub axes (x forward, y right):
 * psi = 0 over the tail, psi = 90 deg on the right for CCW (Gamma = +1), on
 * the left for CW.  Wind-axes azimuth psi_w = 0 is the downwind direction
 * -(mu_x, mu_y)/mu; solving -cos psi_0 = -mu_x/mu, Gamma sin psi_0 = -mu_y/mu
 * gives psi_0 = atan2(-Gamma mu_y, mu_x), and psi = psi_w + psi_0.  Then
 * s_w sin psi_w + c_w cos psi_w = s_w sin(psi - psi_0) + c_w cos(psi - psi_0)
 *   = (s_w cos psi_0 + c_w sin psi_0) sin psi + (c_w cos psi_0 - s_w sin psi_0) cos psi.
 */
static void psi0_cs(double mu_x, double mu_y, int Gamma, double *c, double *s)
{
    double g = (Gamma >= 0) ? 1.0 : -1.0;
    double m = norm2(mu_x, mu_y);
    if (!(m > 0.0) || !isfinite(m)) {
        *c = 1.0;
        *s = 0.0;
        if (isfinite(m))
            return;
        /* infinite components: use the angle directly */
        double p = atan2(-g * mu_y, mu_x);
        *c = cos(p);
        *s = sin(p);
        return;
    }
    *c = mu_x / m;
    *s = -g * mu_y / m;
}

void hs_inflow_wind_to_hub(double mu_x, double mu_y, int Gamma,
                           double s_w, double c_w, double *s_hub, double *c_hub)
{
    double c, s;
    psi0_cs(mu_x, mu_y, Gamma, &c, &s);
    double sh = s_w * c + c_w * s;
    double ch = c_w * c - s_w * s;
    if (s_hub)
        *s_hub = sh;
    if (c_hub)
        *c_hub = ch;
}

void hs_inflow_hub_to_wind(double mu_x, double mu_y, int Gamma,
                           double s_hub, double c_hub, double *s_w, double *c_w)
{
    double c, s;
    psi0_cs(mu_x, mu_y, Gamma, &c, &s);
    /* inverse rotation (psi_0 -> -psi_0) */
    double sw = s_hub * c - c_hub * s;
    double cw = c_hub * c + s_hub * s;
    if (s_w)
        *s_w = sw;
    if (c_w)
        *c_w = cw;
}

/* ========================================================== ground effect */
/* [CB55]: T_IGE / T_OGE = 1 / (1 - (R/4z)^2 / (1 + (V/v_i)^2)) at constant
 * power, read as a factor k on the induced velocity (MODEL_NOTES).  Capped at
 * z/R = HS_INFLOW_GE_ZR_CAP (see inflow.h). */
double hs_inflow_ground_effect(double z_over_R, double V_over_vi)
{
    if (isnan(z_over_R) || isnan(V_over_vi))
        return NAN;
    double zr = (z_over_R > HS_INFLOW_GE_ZR_CAP) ? z_over_R : HS_INFLOW_GE_ZR_CAP;
    if (isinf(zr))
        return 1.0;
    double q = 0.25 / zr;
    q *= q;
    double r = fabs(V_over_vi);
    if (isinf(r))
        return 1.0;
    return 1.0 - q / (1.0 + r * r);
}

/* ============================================ dynamic inflow of the rotor */
int hs_inflow_dynamic_rates(const double lam_hub[3], double mu_x, double mu_y, double mu_z,
                            double C_T, double Cs_hub, double Cc_hub, int Gamma, double k_ge,
                            double Omega, double V_T, double dlam_hub_dt[3])
{
    if (lam_hub == NULL || dlam_hub_dt == NULL) return HS_EINVAL;
    double r[3];
    int ok = 1;
    const int st = hs_inflow_dynamic_rates_e(1, lam_hub[0], lam_hub[1], lam_hub[2], mu_x, mu_y,
                                             mu_z, C_T, Cs_hub, Cc_hub, Gamma >= 0 ? 1.0 : -1.0,
                                             k_ge, Omega, V_T, r, &ok);
    if (st != HS_OK) return st;
    for (int i = 0; i < 3; ++i) dlam_hub_dt[i] = r[i];
    return HS_OK;
}
