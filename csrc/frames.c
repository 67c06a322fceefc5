/* frames.c - frame transformations of the paper (Eqs. 4-5). */
#include "helisim.h"
#include "frames.h"

#include <math.h>

void hs_T_ob(double phi, double theta, double psi, double T[9])
{
    if (T == NULL) return;
    const double cf = cos(phi), sf = sin(phi);
    const double ct = cos(theta), st = sin(theta);
    const double cp = cos(psi), sp = sin(psi);
    /* Eq. 5: columns are the body axes expressed in F_o */
    T[0] = ct * cp; T[1] = st * sf * cp - sp * cf; T[2] = cp * st * cf + sf * sp;
    T[3] = sp * ct; T[4] = st * sf * sp + cp * cf; T[5] = st * cf * sp - sf * cp;
    T[6] = -st;     T[7] = ct * sf;                T[8] = ct * cf;
}

/* Below this |cos(theta)| the Euler rates of Eq. 4 are not representable
 * (|theta| within about 2e-7 deg of 90 deg). */
#define HS_GIMBAL_COS_MIN 1e-9

int hs_euler_rate_matrix(double phi, double theta, double E[9])
{
    const double ct = cos(theta);
    if (fabs(ct) < HS_GIMBAL_COS_MIN) return 1;
    const double cf = cos(phi), sf = sin(phi), tt = sin(theta) / ct;
    E[0] = 1.0; E[1] = sf * tt;  E[2] = cf * tt;
    E[3] = 0.0; E[4] = cf;       E[5] = -sf;
    E[6] = 0.0; E[7] = sf / ct;  E[8] = cf / ct;
    return 0;
}
