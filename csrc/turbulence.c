/* turbulence.c - Dryden continuous random turbulence, MIL-F-8785C low-altitude
 * model, exact discretisation of the shaping filters (see turbulence.h). */
#include "helisim.h"
#include "turbulence.h"

#include <math.h>

#define HS_FT 0.3048               /* metres per foot (exact) */

/* Above this a dt (k = a dt) the transition is below exp(-50) = 2e-22: the
 * new sample is taken as independent of the old (transition 0, noise
 * covariance = stationary covariance), which also keeps k dt = Inf finite. */
#define HS_DRYDEN_K_MAX 50.0

/* Below this k the covariance integrals are summed as power series (closed
 * forms lose digits to cancellation there, e.g. q11 ~ (2/3) k^3). */
#define HS_DRYDEN_K_SERIES 0.25

/* ------------------------------------------------------------------ RNG */
static inline uint64_t rotl64(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

void hs_rng_seed(uint64_t s[4], uint64_t seed)
{
    if (s == NULL) return;
    /* splitmix64 (Steele, Lea & Flood 2014): Weyl sequence with golden-ratio
     * increment, then a bijective 64-bit mixer; four consecutive outputs are
     * distinct, so the xoshiro state is never all zero. */
    uint64_t x = seed;
    for (int i = 0; i < 4; ++i) {
        x += UINT64_C(0x9E3779B97F4A7C15);
        uint64_t z = x;
        z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
        s[i] = z ^ (z >> 31);
    }
}

uint64_t hs_rng_next(uint64_t s[4])
{
    if (s == NULL) return 0;
    /* xoshiro256** (Blackman & Vigna 2021): scrambler rotl(5 s1, 7) * 9 on the
     * xoshiro256 linear engine (shift 17, rotation 45). */
    const uint64_t result = rotl64(s[1] * 5u, 7) * 9u;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl64(s[3], 45);
    return result;
}

double hs_rng_uniform(uint64_t s[4])
{
    /* top 53 bits times 2^-53: every value k 2^-53, k = 0 .. 2^53 - 1 */
    return (double)(hs_rng_next(s) >> 11) * (1.0 / 9007199254740992.0);
}

int hs_rng_normal2(uint64_t s[4], double *z0, double *z1)
{
    /* the all-zero state is xoshiro's fixed point: it outputs 0 forever, u = v = -1
     * is always rejected and the loop below would never end */
    if (s == NULL || (s[0] | s[1] | s[2] | s[3]) == 0) {
        if (z0 != NULL) *z0 = NAN;
        if (z1 != NULL) *z1 = NAN;
        return HS_EINVAL;
    }
    /* Marsaglia's polar method: (u, v) uniform in the unit disk (accepted with
     * probability pi/4), then (u, v) sqrt(-2 ln r2 / r2) are two independent
     * N(0, 1).  r2 > 0 also excludes the (probability 2^-106) origin. */
    double u, v, r2;
    do {
        u = 2.0 * hs_rng_uniform(s) - 1.0;
        v = 2.0 * hs_rng_uniform(s) - 1.0;
        r2 = u * u + v * v;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double f = sqrt(-2.0 * log(r2) / r2);
    if (z0 != NULL) *z0 = u * f;
    if (z1 != NULL) *z1 = v * f;
    return HS_OK;
}

/* ------------------------------------------------------- exact transitions
 *
 * First order, normalised (stationary variance 1):
 *   ds = -a s dt + sqrt(2a) dW   =>   s(t+dt) = e s(t) + sqrt(1 - e^2) n,
 *   e = exp(-k), k = a dt, n ~ N(0, 1)  (Ornstein-Uhlenbeck exact update).
 *   R_s(tau) = exp(-a tau) = exp(-V tau / L_u): the Dryden u correlation.
 *
 * Second order, normalised: z = (z1, z2),
 *   dz = A z dt + B dW,  A = a [[-1, 1], [0, -1]],  B = (0, sqrt(2a)).
 *   Transition exp(A dt) = e [[1, k], [0, 1]].
 *   Stationary covariance P from A P + P A^T + B B^T = 0:
 *     (2,2): -2a p22 + 2a = 0 -> p22 = 1; (1,2): -2a p12 + a p22 = 0 ->
 *     p12 = 1/2; (1,1): 2a (p12 - p11) = 0 -> p11 = 1/2.
 *   Noise covariance of one step (exact):
 *     Q = int_0^dt exp(A s) B B^T exp(A s)^T ds
 *       = 2 int_0^k e^{-2u} [[u^2, u], [u, 1]] du = 2 [[I2, I1], [I1, I0]],
 *     I_n(k) = int_0^k u^n e^{-2u} du   (and Q = P - Phi P Phi^T, a check).
 *   Output y = c1 z1 + c2 z2.  For tau >= 0, R_y(tau) = C exp(A tau) P C^T
 *     = e^{-a tau} [c1^2/2 + c1 c2 + c2^2 + a tau (c1^2/2 + c1 c2)];
 *   the Dryden transverse form (1 - a tau / 2) e^{-a tau} needs
 *     c1^2/2 + c1 c2 + c2^2 = 1 and c1^2/2 + c1 c2 = -1/2, so c2^2 = 3/2 and
 *     c1 = -c2 +- sqrt(c2^2 - 1).  The transfer function from the white noise
 *     is sqrt(2a) (c2 s + a (c1 + c2)) / (s + a)^2; the Dryden (minimum-
 *     phase) filter has zero at s = -a / sqrt(3), so c1 + c2 = c2 / sqrt(3)
 *     = sqrt(1/2): c1 = sqrt(1/2) - sqrt(3/2).
 */
#define HS_DRYDEN_C2 1.224744871391589049  /* sqrt(3/2) */
#define HS_DRYDEN_C1 (-0.517638090205041524) /* sqrt(1/2) - sqrt(3/2) */

/* Power-series coefficients of I_n(k) = int_0^k u^n exp(-2u) du:
 *   I_n(k) = k^(n+1) sum_j C[n][j] k^j,   C[n][j] = (-2)^j / (j! (n + j + 1))
 * (expand exp(-2u) and integrate term by term), printed to 17 digits from
 * exact rationals.  For k < HS_DRYDEN_K_SERIES = 0.25 the j-th term is below
 * 0.5^j / j!, so the 16 terms reach 1e-18 relative. */
static const double HS_DRYDEN_SERIES[3][16] = {
    { 1, -1, 0.66666666666666663, -0.33333333333333331, 0.13333333333333333,
      -0.044444444444444446, 0.012698412698412698, -0.0031746031746031746,
      0.00070546737213403885, -0.00014109347442680775, 2.5653358986692322e-05,
      -4.2755598311153869e-06, 6.5777843555621328e-07, -9.3968347936601903e-08,
      1.2529113058213587e-08, -1.5661391322766984e-09 },
    { 0.5, -0.66666666666666663, 0.5, -0.26666666666666666, 0.1111111111111111,
      -0.038095238095238099, 0.011111111111111112, -0.0028218694885361554,
      0.00063492063492063492, -0.00012826679493346159, 2.3515579071134628e-05,
      -3.9466706133372799e-06, 6.1079426158791242e-07, -8.7703791407495109e-08,
      1.1746043492075238e-08, -1.4740133009663043e-09 },
    { 0.33333333333333331, -0.5, 0.40000000000000002, -0.22222222222222221,
      0.095238095238095233, -0.033333333333333333, 0.009876543209876543,
      -0.0025396825396825397, 0.0005772005772005772, -0.00011757789535567314,
      2.1706688373355041e-05, -3.6647655695274741e-06, 5.7007464414871821e-07,
      -8.222230444452666e-08, 1.1055099757247283e-08, -1.392123673134843e-09 },
};

/* I_n(k) = int_0^k u^n exp(-2u) du for n = 0, 1, 2 (0 <= k < K_MAX). */
static void exp_moments(double k, double I[3])
{
    if (k < HS_DRYDEN_K_SERIES) {
        double kn1 = k;                      /* k^(n+1) */
        for (int n = 0; n < 3; ++n) {
            double sum = HS_DRYDEN_SERIES[n][15];
            for (int j = 14; j >= 0; --j) sum = sum * k + HS_DRYDEN_SERIES[n][j];
            I[n] = kn1 * sum;
            kn1 *= k;
        }
    } else {
        /* closed forms (integration by parts); at k >= 0.25 the smallest,
         * I_2 ~ k^3 / 3 >= 0.005, loses at most 1e-14 relative to the
         * cancellation of the bracket */
        const double em = exp(-2.0 * k);
        I[0] = -0.5 * expm1(-2.0 * k);
        I[1] = 0.25 * (1.0 - em * (1.0 + 2.0 * k));
        I[2] = 0.25 * (1.0 - em * (1.0 + 2.0 * k + 2.0 * k * k));
    }
}

/* One exact step of the normalised second-order filter; n1, n2 ~ N(0, 1). */
static void step2(double z[2], double k, double n1, double n2)
{
    double e, l11, l12, l22;
    if (k >= HS_DRYDEN_K_MAX) {
        /* independent draw from P = [[1/2, 1/2], [1/2, 1]] */
        e = 0.0;
        l22 = 1.0; l12 = 0.5; l11 = 0.5;
    } else {
        double I[3];
        exp_moments(k, I);
        const double q11 = 2.0 * I[2], q12 = 2.0 * I[1], q22 = 2.0 * I[0];
        /* Cholesky with z2 (the larger, O(k), variance) as the pivot:
         * q11 - q12^2 / q22 ~ k^3 / 6 for small k, loses only ~2 bits */
        e = exp(-k);
        l22 = sqrt(q22);
        l12 = (l22 > 0.0) ? q12 / l22 : 0.0;
        const double r = q11 - l12 * l12;
        l11 = (r > 0.0) ? sqrt(r) : 0.0;
    }
    const double z1 = e * (z[0] + k * z[1]);
    const double z2 = e * z[1];
    z[0] = z1 + l12 * n2 + l11 * n1;
    z[1] = z2 + l22 * n2;
}

/* One exact step of the normalised first-order filter. */
static double step1(double s, double k, double n)
{
    if (k >= HS_DRYDEN_K_MAX) return n;
    return exp(-k) * s + sqrt(-expm1(-2.0 * k)) * n;
}

/* ------------------------------------------------------------ public API */
size_t hs_dryden_sizeof(void)
{
    return sizeof(hs_dryden_t);
}

static void low_altitude(double altitude_m, double W20, double sigma[3], double L[3])
{
    double h = altitude_m;
    if (!(h >= HS_DRYDEN_H_MIN_M)) h = HS_DRYDEN_H_MIN_M;   /* also h < 0 */
    if (h > HS_DRYDEN_H_MAX_M) h = HS_DRYDEN_H_MAX_M;
    const double h_ft = h / HS_FT;
    const double den = 0.177 + 0.000823 * h_ft;
    const double L_uv = h_ft / pow(den, 1.2) * HS_FT;
    const double sig_w = 0.1 * W20;
    const double sig_uv = sig_w / pow(den, 0.4);
    sigma[0] = sig_uv; sigma[1] = sig_uv; sigma[2] = sig_w;
    L[0] = L_uv; L[1] = L_uv; L[2] = h;
}

int hs_dryden_init(hs_dryden_t *d, uint64_t seed)
{
    if (d == NULL) return HS_EINVAL;
    hs_rng_seed(d->rng, seed);
    double n[6];
    hs_rng_normal2(d->rng, &n[0], &n[1]);
    hs_rng_normal2(d->rng, &n[2], &n[3]);
    hs_rng_normal2(d->rng, &n[4], &n[5]);
    /* stationary draws: s ~ N(0, 1); (z1, z2) ~ N(0, [[1/2, 1/2], [1/2, 1]])
     * via its Cholesky factor z2 = n_a, z1 = n_a / 2 + n_b / 2 */
    d->s[0] = n[0];
    d->s[1] = 0.5 * n[1] + 0.5 * n[2];
    d->s[2] = n[1];
    d->s[3] = 0.5 * n[3] + 0.5 * n[4];
    d->s[4] = n[3];
    low_altitude(10.0, 0.0, d->sigma, d->L);
    d->v_min = HS_DRYDEN_V_MIN;
    return HS_OK;
}

int hs_dryden_set(hs_dryden_t *d, double altitude_m, double W20_mps)
{
    if (d == NULL) return HS_EINVAL;
    if (!isfinite(altitude_m) || !isfinite(W20_mps)) return HS_ENONFINITE;
    if (W20_mps < 0.0) return HS_EINVAL;
    /* finite for every finite W20: sigma_uv = 0.1 W20 / den^0.4, den >= 0.177 */
    low_altitude(altitude_m, W20_mps, d->sigma, d->L);
    return HS_OK;
}

int hs_dryden_set_params(hs_dryden_t *d, const double sigma[3], const double L[3])
{
    if (d == NULL || sigma == NULL || L == NULL) return HS_EINVAL;
    for (int i = 0; i < 3; ++i)
        if (!isfinite(sigma[i]) || !isfinite(L[i])) return HS_ENONFINITE;
    for (int i = 0; i < 3; ++i)
        if (!(sigma[i] >= 0.0) || !(L[i] > 0.0)) return HS_EINVAL;
    for (int i = 0; i < 3; ++i) { d->sigma[i] = sigma[i]; d->L[i] = L[i]; }
    return HS_OK;
}

void hs_dryden_get_params(const hs_dryden_t *d, double sigma[3], double L[3])
{
    if (d == NULL) return;
    for (int i = 0; i < 3; ++i) {
        if (sigma != NULL) sigma[i] = d->sigma[i];
        if (L != NULL) L[i] = d->L[i];
    }
}

static void gust_of(const hs_dryden_t *d, const double s[5], double gust[3])
{
    gust[0] = d->sigma[0] * s[0];
    gust[1] = d->sigma[1] * (HS_DRYDEN_C1 * s[1] + HS_DRYDEN_C2 * s[2]);
    gust[2] = d->sigma[2] * (HS_DRYDEN_C1 * s[3] + HS_DRYDEN_C2 * s[4]);
}

void hs_dryden_gust(const hs_dryden_t *d, double gust[3])
{
    if (d == NULL || gust == NULL) return;
    gust_of(d, d->s, gust);
}

/* A generator hs_dryden_init set up (and the setters kept valid): a nonzero
 * RNG state, finite filter states, intensities finite >= 0, scales finite > 0.
 * A zeroed, never-initialised struct fails on the RNG state. */
static int dryden_valid(const hs_dryden_t *d)
{
    if ((d->rng[0] | d->rng[1] | d->rng[2] | d->rng[3]) == 0) return 0;
    for (int i = 0; i < 5; ++i)
        if (!isfinite(d->s[i])) return 0;
    for (int i = 0; i < 3; ++i)
        if (!(isfinite(d->sigma[i]) && d->sigma[i] >= 0.0 && isfinite(d->L[i]) && d->L[i] > 0.0))
            return 0;
    return !isnan(d->v_min);
}

int hs_dryden_step(hs_dryden_t *d, double airspeed_mps, double dt, double gust[3])
{
    if (d == NULL || gust == NULL) return HS_EINVAL;
    if (isnan(dt) || !isfinite(airspeed_mps)) return HS_ENONFINITE;
    if (dt < 0.0 || !dryden_valid(d)) return HS_EINVAL;
    double s[5];
    for (int i = 0; i < 5; ++i) s[i] = d->s[i];
    uint64_t rng[4];
    for (int i = 0; i < 4; ++i) rng[i] = d->rng[i];
    if (dt > 0.0) {
        double V = fabs(airspeed_mps);
        if (!(V >= d->v_min)) V = d->v_min;   /* airspeed floor */
        if (!(V > 0.0)) V = HS_DRYDEN_V_MIN;  /* v_min <= 0 or NaN set by hand */
        double k[3];
        for (int i = 0; i < 3; ++i) {
            const double ki = (V / d->L[i]) * dt;   /* +Inf for dt = +Inf */
            k[i] = (ki < HS_DRYDEN_K_MAX) ? ki : HS_DRYDEN_K_MAX;
        }
        double n[6];
        hs_rng_normal2(rng, &n[0], &n[1]);   /* rng is nonzero: always HS_OK */
        hs_rng_normal2(rng, &n[2], &n[3]);
        hs_rng_normal2(rng, &n[4], &n[5]);   /* n[5] unused: fixed draw count */
        s[0] = step1(s[0], k[0], n[0]);
        step2(&s[1], k[1], n[1], n[2]);
        step2(&s[3], k[2], n[3], n[4]);
    }
    double g[3];
    gust_of(d, s, g);
    if (!(isfinite(g[0]) && isfinite(g[1]) && isfinite(g[2]))) return HS_EDIVERGED;
    for (int i = 0; i < 5; ++i) d->s[i] = s[i];
    for (int i = 0; i < 4; ++i) d->rng[i] = rng[i];
    for (int i = 0; i < 3; ++i) gust[i] = g[i];
    return HS_OK;
}

void hs_dryden_to_earth(const double gust[3], double chi, double gust_E[3])
{
    if (gust == NULL || gust_E == NULL) return;
    const double c = cos(chi), s = sin(chi);
    const double u = gust[0], v = gust[1], w = gust[2];
    gust_E[0] = c * u - s * v;
    gust_E[1] = s * u + c * v;
    gust_E[2] = w;
}
