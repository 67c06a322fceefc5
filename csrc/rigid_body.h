/* rigid_body.h - internal: twelve-state rigid-body equations (rigid_body.c). */
#ifndef HS_RIGID_BODY_H
#define HS_RIGID_BODY_H

#include "helisim.h"
#include "frames.h"

/* Derivative of the 12 rigid-body states x[0..11] (paper Eqs. 1-5) for the
 * total non-gravitational force F_b [N] and moment M_b [N m] about the CG in
 * body axes; att: hs_attitude of x's Euler angles.  Returns HS_OK or
 * HS_ESINGULAR (|theta| = 90 deg). */
int hs_rigid_body_derivative(const hs_params_t *p, const hs_derived_t *d,
                             const double *x, const hs_attitude_t *att, const double F_b[3],
                             const double M_b[3], double *xdot);

#endif
