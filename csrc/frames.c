/* frames.c - frame transformations of the paper (Eqs. 4-5). */
#include "helisim.h"
#include "frames.h"
#include "lane_math.h"

#include <math.h>

/* Eq. 5 from the sines and cosines of the Euler angles */
static void T_ob_sc(double cf, double sf, double ct, double st, double cp, double sp, double T[9])
{
    /* columns are the body axes expressed in F_o */
    T[0] = ct * cp; T[1] = st * sf * cp - sp * cf; T[2] = cp * st * cf + sf * sp;
    T[3] = sp * ct; T[4] = st * sf * sp + cp * cf; T[5] = st * cf * sp - sf * cp;
    T[6] = -st;     T[7] = ct * sf;                T[8] = ct * cf;
}

/* the sines and cosines of the Euler angles, sc = (sin phi, cos phi, sin
 * theta, cos theta, sin psi, cos psi): the lanes' (lane_math.h), so that the
 * batch's vector kernels, which take them for a block of vehicles at once
 * (hs_sincos_lanes), give the same bits */
static void euler_sc(double phi, double theta, double psi, double sc[6])
{
    hs_lm_sincos(phi, &sc[0], &sc[1]);
    hs_lm_sincos(theta, &sc[2], &sc[3]);
    hs_lm_sincos(psi, &sc[4], &sc[5]);
}

void hs_T_ob(double phi, double theta, double psi, double T[9])
{
    if (T == NULL) return;
    double sc[6];
    euler_sc(phi, theta, psi, sc);
    T_ob_sc(sc[1], sc[0], sc[3], sc[2], sc[5], sc[4], T);
}

/* Below this |cos(theta)| the Euler rates of Eq. 4 are not representable
 * (|theta| within about 2e-7 deg of 90 deg). */
#define HS_GIMBAL_COS_MIN 1e-9

void hs_attitude(double phi, double theta, double psi, hs_attitude_t *a)
{
    double sc[6];
    euler_sc(phi, theta, psi, sc);
    hs_attitude_sc(sc, a);
}

void hs_attitude_sc(const double sc[6], hs_attitude_t *a)
{
    const double sf = sc[0], cf = sc[1], st = sc[2], ct = sc[3];
    T_ob_sc(cf, sf, ct, st, sc[5], sc[4], a->T);
    a->euler_ok = !(fabs(ct) < HS_GIMBAL_COS_MIN);
    if (!a->euler_ok) {
        for (int i = 0; i < 9; ++i) a->E[i] = 0.0;
        return;
    }
    const double tt = st / ct;
    double *E = a->E;
    E[0] = 1.0; E[1] = sf * tt;  E[2] = cf * tt;
    E[3] = 0.0; E[4] = cf;       E[5] = -sf;
    E[6] = 0.0; E[7] = sf / ct;  E[8] = cf / ct;
}
