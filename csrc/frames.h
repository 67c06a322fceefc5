/* frames.h - internal: frame transformations and small vector helpers shared
 * by the components (frames.c).  Row-major 3x3 matrices. */
#ifndef HS_FRAMES_H
#define HS_FRAMES_H

/* y = T x */
static inline void hs_mat3_vec(const double T[9], const double x[3], double y[3])
{
    y[0] = T[0] * x[0] + T[1] * x[1] + T[2] * x[2];
    y[1] = T[3] * x[0] + T[4] * x[1] + T[5] * x[2];
    y[2] = T[6] * x[0] + T[7] * x[1] + T[8] * x[2];
}

/* y = T^T x */
static inline void hs_mat3T_vec(const double T[9], const double x[3], double y[3])
{
    y[0] = T[0] * x[0] + T[3] * x[1] + T[6] * x[2];
    y[1] = T[1] * x[0] + T[4] * x[1] + T[7] * x[2];
    y[2] = T[2] * x[0] + T[5] * x[1] + T[8] * x[2];
}

/* c = a x b */
static inline void hs_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* The attitude's matrices from one sin and cos of each Euler angle (computed
 * once per derivative): T_ob (Eq. 5, the same bits as hs_T_ob) and the
 * Euler-angle rate matrix of Eq. 4, (phi, theta, psi)_dot = E (p, q, r), valid
 * when euler_ok (0 when cos(theta) is too small: gimbal lock; E is then zero). */
typedef struct hs_attitude {
    double T[9], E[9];
    int euler_ok;
} hs_attitude_t;

void hs_attitude(double phi, double theta, double psi, hs_attitude_t *a);
/* The same from sc = (sin phi, cos phi, sin theta, cos theta, sin psi,
 * cos psi), as hs_attitude takes them (lane_math.h's hs_lm_sincos: hs_T_ob
 * and hs_attitude use them, and the batch's hs_sincos_lanes gives their bits). */
void hs_attitude_sc(const double sc[6], hs_attitude_t *a);

#endif
