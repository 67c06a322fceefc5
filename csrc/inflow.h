/*
 * inflow.h - main-rotor inflow sub-models (paper Section 3.5, Eqs. 62-65).
 *
 * Internal header of the C core (not part of the public ABI in
 * include/helisim.h).  Every function here is pure: no allocation, no
 * global or static mutable state, safe to call from any thread.
 *
 * Contents
 *  1. Johnson (NASA TP-2005-213477, 2005) empirical induced velocity through
 *     hover, climb, descent, the vortex-ring state (VRS) and windmill brake.
 *  2. Pitt-Peters dynamic inflow (Pitt & Peters, Vertica 5(1), 1981;
 *     Peters & HaQuang, JAHS 33(4), 1988) as written in paper Eqs. 62-64:
 *     wake skew, L1 and M matrices, V_T and V_M, an effective V_T that embeds
 *     the Johnson model, the right-hand side in non-dimensional time and the
 *     wind-axes <-> hub-axes rotation of the first-harmonic inflow.
 *  3. Ground effect (Cheeseman & Bennett, ARC R&M 3021, 1955).
 *
 * Sign conventions (all non-dimensional by Omega R unless said otherwise)
 *  - Inflow lambda is positive DOWN through the disk (the usual helicopter
 *    convention): lambda(r, psi) = lambda_0 + r (lambda_s sin psi +
 *    lambda_c cos psi), r = r_dm / R_rot, paper Eq. 65.
 *  - mu >= 0 is the in-plane advance ratio (|mu| is used if negative).
 *  - mu_z is the free-stream component through the disk, positive when the
 *    air crosses the disk from above, i.e. positive in CLIMB (the rotor
 *    moves up relative to the air).  Total inflow lambda = mu_z + lambda_0.
 *    Johnson's Vz (climb positive) is mu_z / lambda_h.
 *  - Azimuth psi = 0 over the tail (TPP hub axes) or on the downwind side
 *    (TPP wind axes), increasing in the direction of rotation.
 *  - C_T > 0 is upward thrust.  C_L and C_M are the paper's aerodynamic roll
 *    and pitch moment coefficients in TPP wind axes; the forcing of Eq. 62 is
 *    (C_T, -C_L, -C_M), i.e. -C_L and -C_M are the first-harmonic moments of
 *    the loading:  -C_L = sum r sin(psi_w) dC_T,  -C_M = sum r cos(psi_w) dC_T
 *    (psi_w the wind-axes azimuth, r = r_dm / R_rot).  So more lift on the
 *    downwind (rear) side means C_M < 0 (nose-down for wind from the nose)
 *    and produces lambda_c > 0 (more inflow there).  For Gamma = +1 and wind
 *    from the nose, -C_L > 0 is more lift on the right (psi_w = 90 deg), a
 *    roll-left moment, so C_L is then the usual roll-right-positive moment;
 *    for Gamma = -1 psi_w = 90 deg is on the left and the physical meaning
 *    of C_L mirrors.  The rotor code must build C_L, C_M from these sums.
 */
#ifndef HS_INFLOW_H
#define HS_INFLOW_H

#include "helisim.h"

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Floor on V_T (and so on the V_M floor) [-, units of Omega R].  It keeps
 * 1/V_T finite when there is neither thrust nor speed.  1e-3 is 1/27 of the
 * T-REX hover lambda_h (about 0.027) and corresponds to C_T = 2e-6 in hover;
 * with zero thrust and zero speed the uniform inflow then still decays, with
 * a time constant of at most M11 / (2e-3) = 424 / Omega (3 s at 141 rad/s). */
#define HS_INFLOW_V_MIN 1.0e-3
/* Two of Johnson's VRS parameters [J05] (inflow.c), for the lane version of
 * hs_inflow_lambda_emp (inflow_lanes.inc): in-plane speed VxM above which,
 * and climb speed VzD above which, there is no VRS increment. */
#define HS_J05_VXM 0.95
#define HS_J05_VZD (-0.2)

/* Ground-effect cap: the Cheeseman-Bennett formula is evaluated at
 * max(z/R, HS_INFLOW_GE_ZR_CAP).  The formula diverges at z/R = 0.25 (hover:
 * zero induced velocity, infinite thrust ratio); at 0.3 it gives a hover
 * thrust ratio of 3.3 and at 0.4 of 1.64, far above measurements (about
 * 1.3-1.5 at z/R = 0.3-0.5), while at 0.5 it gives 1.33 (induced velocity
 * factor 0.75).  Cheeseman & Bennett compared it with data only for
 * z/R >= 0.5, so the cap sits there. */
#define HS_INFLOW_GE_ZR_CAP 0.5

/* Pitt-Peters apparent-mass matrix M (paper Eq. 63; Pitt & Peters 1981). */
#define HS_INFLOW_M11 (8.0 / (3.0 * 3.14159265358979323846))
#define HS_INFLOW_M22 (16.0 / (45.0 * 3.14159265358979323846))
#define HS_INFLOW_M33 HS_INFLOW_M22

/* Which total velocity V_T enters L2 (paper Eq. 64); see hs_inflow_pp_rhs. */
enum hs_inflow_vt_model {
    HS_INFLOW_VT_PETERS = 0,     /* V_T = sqrt(mu^2 + lambda^2), lambda from the state */
    HS_INFLOW_VT_JOHNSON = 1,    /* V_T = V_T,eff (Johnson embedded), paper form */
    HS_INFLOW_VT_JOHNSON_MF = 2  /* V_T,eff with the uniform row scaled by V_M / V_T,eff */
};

/* ---------------------------------------------------------------- Johnson
 * Induced velocity v / v_h of a rotor at in-plane speed Vx = V_x / v_h
 * (|Vx| used) and climb speed Vz = V_z / v_h (positive up), Johnson
 * NASA TP-2005-213477 baseline + VRS model, kappa = f = 1.  Returns a value
 * > 0 for finite input (0 only in the limit of infinite speed); NaN for NaN.
 * Continuous in (Vx, Vz); see inflow.c for the three documented choices that
 * make it so. */
double hs_inflow_johnson(double Vx, double Vz);

/* The baseline model alone (momentum theory + the cubic bridge between A'
 * and B', TP-2005-213477), without the VRS increment. */
double hs_inflow_johnson_baseline(double Vx, double Vz);

/* ------------------------------------------------------------ Pitt-Peters */
/* Wake skew parameter X = tan(chi/2) = sqrt((1 - sin a)/(1 + sin a)) in
 * [0, 1], chi the wake skew angle from the disk normal, a = pi/2 - chi the
 * paper's wake angle.  Uses |lambda| (reverse flow: the wake leaves upward,
 * mirror image), and max(V, HS_INFLOW_V_MIN) in the denominator so that X
 * is continuous and 0 at mu = lambda = 0. */
double hs_inflow_wake_skew(double mu, double lambda);

/* The paper's wake angle alpha in [0, pi/2] (pi/2 = axial flow), consistent
 * with hs_inflow_wake_skew: sin alpha = (1 - X^2)/(1 + X^2). */
double hs_inflow_wake_angle(double mu, double lambda);

/* L1 of paper Eq. 63 (row-major 3x3, state order lambda_0, lambda_s,
 * lambda_c; forcing order C_T, -C_L, -C_M) for wake skew X. */
void hs_inflow_L1(double X, double L[9]);

/* Diagonal of M (paper Eq. 63). */
void hs_inflow_M(double M[3]);

/* Total velocity V_T = max(sqrt(mu^2 + lambda^2), HS_INFLOW_V_MIN). */
double hs_inflow_vt(double mu, double lambda);

/* Mass-flow parameter V_M = (mu^2 + lambda (lambda + lambda_0)) / V_T with
 * V_T := max(V_T, HS_INFLOW_V_MIN), floored at V_T (its momentum-theory
 * lower bound for lambda, lambda_0 of one sign) so that the harmonic modes
 * stay damped where the formula goes to zero or negative (VRS transients,
 * the VRS / windmill-brake transition). */
double hs_inflow_vm(double mu, double lambda, double lambda_0, double V_T);

/* Annulus-momentum constant of the harmonic mass flux, 32 / (15 pi) (see
 * hs_inflow_vm_harmonic in inflow.c). */
#define HS_INFLOW_K_CYC (32.0 / (15.0 * 3.14159265358979323846))

/* Mass-flow parameter of the first-harmonic rows of Eq. 62:
 * sqrt(V_M^2 + (HS_INFLOW_K_CYC hypot(lambda_s, lambda_c))^2): Pitt-Peters'
 * V_M plus the mass flux that the moment loading induces itself (annulus
 * momentum theory), so that the cyclic inflow gain stays finite and physical
 * at low thrust.  Rotation-invariant (wind or hub axes alike). */
double hs_inflow_vm_harmonic(double V_M, double lambda_s, double lambda_c);

/* Effective total velocity embedding the Johnson model:
 *   V_T,eff = lambda_h^2 / lambda_emp = lambda_h / J(mu / lambda_h, s mu_z / lambda_h),
 * lambda_h = sqrt(|C_T| / 2), s = sign(C_T) (negative thrust is the mirror
 * image: induced flow upward), floored at HS_INFLOW_V_MIN.  Outside the VRS
 * it equals sqrt(mu^2 + (mu_z + lambda_emp)^2), so it tends to the free-stream
 * speed as C_T -> 0; it is continuous in (mu, mu_z, C_T), C_T = 0 included. */
double hs_inflow_vt_eff(double mu, double mu_z, double C_T);

/* Empirical uniform inflow C_T / (2 V_T,eff) (= sign(C_T) lambda_h J, the
 * steady lambda_0 of the Johnson modes out of ground effect). */
double hs_inflow_lambda_emp(double mu, double mu_z, double C_T);

/* Pitt-Peters right-hand side d(lambda_0, lambda_s, lambda_c)/dtau in TPP wind
 * axes, tau = Omega t (paper Eq. 62: d/dt = Omega d/dtau):
 *   M dlambda/dtau = (C_T, -C_L, -C_M) - L2^-1 L1^-1 lambda,
 *   L2^-1 = diag(G_eff V_T, V_M,h, V_M,h),  G_eff = 1 / k_ge,
 * V_M,h = hs_inflow_vm_harmonic(V_M, lambda_s, lambda_c) (low-thrust remedy),
 * lambda = mu_z + lambda_0 in X and V_M.  k_ge (0 < k_ge, 1 out of ground
 * effect) is the factor on the induced velocity of hs_inflow_ground_effect.
 * vt_model selects V_T:
 *   HS_INFLOW_VT_PETERS:  V_T(lambda_0) = sqrt(mu^2 + lambda^2); steady state
 *     = momentum theory; hover time constant M11 / (4 lambda_0).
 *   HS_INFLOW_VT_JOHNSON: V_T,eff (independent of the state); steady state =
 *     k_ge x Johnson; hover time constant M11 / (2 lambda_h).
 *   HS_INFLOW_VT_JOHNSON_MF: as JOHNSON but the uniform row reads
 *     M11 dlambda_0/dtau = V_M (k_ge C_T / V_T,eff - (L1^-1 lambda)_0):
 *     same steady state; in hover and axial climb the same linearisation as
 *     PETERS (hover time constant M11 / (4 lambda_0)), in forward flight
 *     within a few per cent of it (the uniform-row damping differs by
 *     lambda_0 lambda / V_T (2 - b/D), ~5 % at mu = 0.1).
 * Returns HS_OK, HS_EINVAL (NULL pointer, unknown vt_model, k_ge <= 0) or
 * HS_ENONFINITE (non-finite input or result); on error dlam_dtau is zeroed
 * when not NULL. */
int hs_inflow_pp_rhs(const double lambda[3], double mu, double mu_z,
                     double C_T, double C_L, double C_M, double k_ge,
                     int vt_model, double dlam_dtau[3]);

/* Rotate first-harmonic coefficients (any sin/cos pair: inflow or loading)
 * between TPP wind axes and TPP hub axes.  (mu_x, mu_y): in-plane velocity of
 * the hub relative to the air in hub axes (x forward, y right), Gamma: +1 CCW,
 * -1 CW seen from above (any value >= 0 counts as +1).  The downwind
 * direction sits at hub azimuth psi_0 = atan2(-Gamma mu_y, mu_x), and
 *   s_hub = s_w cos psi_0 + c_w sin psi_0,  c_hub = c_w cos psi_0 - s_w sin psi_0.
 * mu_x = mu_y = 0 gives the identity.  The rotor must use the same (mu_x,
 * mu_y) for the forcing (hub -> wind) and the inflow (wind -> hub). */
void hs_inflow_wind_to_hub(double mu_x, double mu_y, int Gamma,
                           double s_w, double c_w, double *s_hub, double *c_hub);
void hs_inflow_hub_to_wind(double mu_x, double mu_y, int Gamma,
                           double s_hub, double c_hub, double *s_w, double *c_w);

/* ----------------------------------------------------------- ground effect
 * Cheeseman & Bennett (1955) factor on the induced velocity,
 *   k = 1 - (R / 4z)^2 / (1 + (V / v_i)^2),
 * evaluated at max(z/R, HS_INFLOW_GE_ZR_CAP) (so z <= 0, on or under the
 * ground, returns the capped value; continuous everywhere), k -> 1 as
 * z/R -> infinity (exactly 1 for +infinity) or V/v_i -> infinity.
 * z_over_R: rotor height above ground / R; V_over_vi: forward speed over
 * induced velocity (|.| used).  Pass k to hs_inflow_pp_rhs as k_ge: the
 * paper's G_eff of Eq. 64 is 1 / k (it divides the induced velocity, i.e.
 * multiplies V_T: L2_11 = 1 / (G_eff V_T) = k / V_T). */
double hs_inflow_ground_effect(double z_over_R, double V_over_vi);

/* ------------------------------------------------ dynamic inflow of a rotor
 * Rates of the three inflow states stored in HUB axes (lambda_0, lambda_s,
 * lambda_c with the hub azimuth: zero over the tail, increasing with the
 * rotation): they are turned into TPP wind axes, advanced with the Pitt-Peters
 * equation (paper Eq. 62, V_T model HS_INFLOW_VT_JOHNSON_MF: Johnson's
 * vortex-ring-state inflow in the steady state, Peters' dynamics elsewhere)
 * and turned back; storing hub-axes states keeps them continuous when the
 * wind direction swings (at hover the rotation is undefined but L1 is then
 * invariant under it).  The rotation of the wind axes themselves (d psi_0/dt)
 * is neglected.  (mu_x, mu_y): in-plane hub velocity relative to the air over
 * Omega R (hub axes); mu_z: climb positive; C_T and the first-harmonic loading
 * moments Cs_hub = sum (r/R) sin(psi) dC_T, Cc_hub = sum (r/R) cos(psi) dC_T in hub
 * azimuth (instantaneous, from the blades); k_ge: hs_inflow_ground_effect;
 * V_T = hs_inflow_vt_eff(sqrt(mu_x^2 + mu_y^2), mu_z, C_T), the caller's (which
 * evaluates many rotors' together: hs_vt_eff_lanes, hs_main_rotor_dyn_inflow). */
int hs_inflow_dynamic_rates(const double lam_hub[3], double mu_x, double mu_y, double mu_z,
                            double C_T, double Cs_hub, double Cc_hub, int Gamma, double k_ge,
                            double Omega, double V_T, double dlam_hub_dt[3]);

/* Pitt-Peters' L1 factor a = (15 pi / 64) X (Eq. 63, hs_inflow_L1) */
#define HS_INFLOW_L1_A (15.0 * 3.14159265358979323846 / 64.0)

/* ------------------------------------ the Pitt-Peters arithmetic, inline
 * The functions above (hs_inflow_wake_skew, hs_inflow_vt, hs_inflow_vm,
 * hs_inflow_vm_harmonic, hs_inflow_pp_rhs, hs_inflow_dynamic_rates) are these,
 * with exact = 1; the vector path's lanes (inflow_lanes.inc,
 * hs_dyn_inflow_lanes) run them with exact = 0: branch-free (selects between
 * values computed unconditionally), no call, so that a loop over lanes
 * vectorises, and the same operations, so the same bits, wherever *ok stays 1
 * (where it drops to 0 the lane is redone with exact = 1). */
#if defined(__GNUC__) || defined(__clang__)
#define HS_INFLOW_INLINE static inline __attribute__((always_inline))
#else
#define HS_INFLOW_INLINE static inline
#endif

/* |(a, b)|: sqrt(a^2 + b^2) where neither square can overflow or underflow
 * (within an ulp of hypot, and several times cheaper); elsewhere hypot
 * (exact) or *ok = 0 (two zeros: sqrt's 0, hypot's value, in both). */
HS_INFLOW_INLINE double hs_inflow_norm2_e(int exact, double a, double b, int *ok)
{
    const double x = fabs(a), y = fabs(b), big = x > y ? x : y;
    const int in = (big < 1.0e150) & (big > 1.0e-150);
    const double r = sqrt(x * x + y * y);
    if (exact) return in ? r : hypot(a, b);
    *ok &= in | (big == 0.0);
    return r;
}

/* max(v, HS_INFLOW_V_MIN) as fmax gives it (NaN: the floor) */
HS_INFLOW_INLINE double hs_inflow_floor_e(double v)
{
    return v > HS_INFLOW_V_MIN ? v : HS_INFLOW_V_MIN;
}

/* hs_inflow_wake_skew: X = tan(chi / 2) = |mu| / (|lambda| + max(V, V_min)) */
HS_INFLOW_INLINE double hs_inflow_wake_skew_e(int exact, double mu, double lambda, int *ok)
{
    const double m = fabs(mu), l = fabs(lambda);
    const double V = hs_inflow_norm2_e(exact, m, l, ok);
    return m / (l + hs_inflow_floor_e(V));
}

/* hs_inflow_vm: V_M = (mu^2 + lambda (lambda + lambda_0)) / V_T, floored at V_T */
HS_INFLOW_INLINE double hs_inflow_vm_e(double mu, double lambda, double lambda_0, double V_T)
{
    const double vt = hs_inflow_floor_e(V_T);
    const double vm = (mu * mu + lambda * (lambda + lambda_0)) / vt;
    return vm > vt ? vm : vt;   /* fmax: vm NaN gives vt */
}

/* hs_inflow_vm_harmonic: sqrt(V_M^2 + (K_cyc |(lambda_s, lambda_c)|)^2) */
HS_INFLOW_INLINE double hs_inflow_vm_harmonic_e(int exact, double V_M, double ls, double lc,
                                               int *ok)
{
    return hs_inflow_norm2_e(exact, V_M, HS_INFLOW_K_CYC * hs_inflow_norm2_e(exact, ls, lc, ok),
                             ok);
}

/* hs_inflow_pp_rhs's rates d = M^-1 (forcing - V L1^-1 lambda) in TPP wind
 * axes (Eq. 62), for finite arguments and k_ge > 0 (checked by the
 * callers); vt_model HS_INFLOW_VT_*, VT_in its V_T,eff for the Johnson
 * models (unused for Peters'). */
HS_INFLOW_INLINE void hs_inflow_pp_e(int exact, double l0, double ls, double lc, double mu,
                                     double mu_z, double C_T, double C_L, double C_M,
                                     double k_ge, int vt_model, double VT_in, double d[3],
                                     int *ok)
{
    const double m = fabs(mu);
    const double lam = mu_z + l0;   /* total inflow through the disk */
    const double X = hs_inflow_wake_skew_e(exact, m, lam, ok);
    /* y = L1^-1 lambda.  L1 decouples lambda_s; its (0, 2) block
     * [[1/2, -a], [a, b]] has determinant D = b/2 + a^2 >= 0.542 for
     * 0 <= X <= 1, so the inverse is always defined. */
    const double a = HS_INFLOW_L1_A * X;
    const double b = 2.0 * (1.0 - X * X);
    const double d2 = 2.0 * (1.0 + X * X);
    const double D = 0.5 * b + a * a;
    const double y0 = (b * l0 + a * lc) / D;
    const double ys = ls / d2;
    const double yc = (-a * l0 + 0.5 * lc) / D;
    /* V_T: Peters' |(mu, lambda)| (hs_inflow_vt), or the Johnson models' */
    const double VT_p = hs_inflow_floor_e(hs_inflow_norm2_e(exact, m, lam, ok));
    const double VT = vt_model == HS_INFLOW_VT_PETERS ? VT_p : VT_in;
    const double VM = hs_inflow_vm_e(m, lam, l0, VT);
    /* G_eff = 1 / k_ge (Eq. 64); with Johnson's mass flow the row scaled by
     * V_M / (G_eff V_T) */
    const double f0_mf = VM * (k_ge * C_T / VT - y0), f0_t = C_T - (VT / k_ge) * y0;
    const double f0 = vt_model == HS_INFLOW_VT_JOHNSON_MF ? f0_mf : f0_t;
    /* harmonic rows: mass flux with the moment-induced part (low-thrust remedy) */
    const double VMh = hs_inflow_vm_harmonic_e(exact, VM, ls, lc, ok);
    const double fs = -C_L - VMh * ys;
    const double fc = -C_M - VMh * yc;
    d[0] = f0 / HS_INFLOW_M11;
    d[1] = fs / HS_INFLOW_M22;
    d[2] = fc / HS_INFLOW_M33;
}

/* |v| <= DBL_MAX: isfinite(v), in a vectorisable form */
HS_INFLOW_INLINE int hs_inflow_finite_e(double v)
{
    return fabs(v) <= 1.7976931348623157e308;
}

/* hs_inflow_dynamic_rates (its documentation above) with g = +1 or -1 for
 * Gamma >= 0 or < 0: its status (HS_OK, else HS_ENONFINITE for a non-finite
 * argument or result, HS_EINVAL for k_ge <= 0) and, with HS_OK, the rates in
 * out[]; with exact = 0, *ok = 0 also where a norm left sqrt's range. */
HS_INFLOW_INLINE int hs_inflow_dynamic_rates_e(int exact, double l0h, double lsh, double lch,
                                               double mu_x, double mu_y, double mu_z,
                                               double C_T, double Cs_hub, double Cc_hub,
                                               double g, double k_ge, double Omega,
                                               double V_T, double out[3], int *ok)
{
    /* the azimuth psi_0 of the wind axes, cos and sin (hs_inflow_hub_to_wind;
     * (1, 0) at hover and for a non-finite advance ratio, whose rates are
     * non-finite anyway) */
    const double mh = hs_inflow_norm2_e(exact, mu_x, mu_y, ok);
    const int mpos = (mh > 0.0) & hs_inflow_finite_e(mh);
    const double mhs = mpos ? mh : 1.0;
    const double cx = mu_x / mhs, sx = -g * mu_y / mhs;
    const double c0 = mpos ? cx : 1.0, s0 = mpos ? sx : 0.0;
    /* states and loading harmonics into TPP wind axes; the forcing
     * (C_T, -C_L, -C_M) with -C_L = Cs_w, -C_M = Cc_w (see above) */
    const double l0 = l0h, ls = lsh * c0 - lch * s0, lc = lch * c0 + lsh * s0;
    const double Cs_w = Cs_hub * c0 - Cc_hub * s0, Cc_w = Cc_hub * c0 + Cs_hub * s0;
    const double C_L = -Cs_w, C_M = -Cc_w;
    const double mu = sqrt(mu_x * mu_x + mu_y * mu_y);
    const int fin = hs_inflow_finite_e(l0) & hs_inflow_finite_e(ls) & hs_inflow_finite_e(lc)
                    & hs_inflow_finite_e(mu) & hs_inflow_finite_e(mu_z)
                    & hs_inflow_finite_e(C_T) & hs_inflow_finite_e(C_L)
                    & hs_inflow_finite_e(C_M) & hs_inflow_finite_e(k_ge);
    double d[3];
    hs_inflow_pp_e(exact, l0, ls, lc, mu, mu_z, C_T, C_L, C_M, k_ge, HS_INFLOW_VT_JOHNSON_MF, V_T,
                   d, ok);
    const int fin_d = hs_inflow_finite_e(d[0]) & hs_inflow_finite_e(d[1])
                      & hs_inflow_finite_e(d[2]);
    /* back to hub axes; d/dt = Omega d/dtau (paper Eq. 62) */
    const double ds = d[1] * c0 + d[2] * s0, dc = d[2] * c0 - d[1] * s0;
    out[0] = Omega * d[0];
    out[1] = Omega * ds;
    out[2] = Omega * dc;
    const int kpos = k_ge > 0.0;
    *ok &= fin & kpos & fin_d;
    return !fin ? HS_ENONFINITE : !kpos ? HS_EINVAL : !fin_d ? HS_ENONFINITE : HS_OK;
}

#ifdef __cplusplus
}
#endif
#endif /* HS_INFLOW_H */
