/*
 * rigid_body.c - the twelve-state rigid-body equations of motion, paper
 * Section 2, Eqs. 1-5: flat, non-rotating earth, constant mass and inertia
 * (including the product E = I_xz), Euler angles in the 3-2-1 sequence.
 * With the main rotor's loads on, the model uses only its kinematic rates
 * (Eqs. 1, 4): the accelerations come from the whole-vehicle solve in
 * main_rotor.c (body without blades + blades at their actual positions).  The
 * Table-1 rigid body's accelerations here serve a vehicle without rotor loads.
 */
#include "rigid_body.h"
#include "frames.h"

#include <math.h>

int hs_rigid_body_derivative(const hs_params_t *p, const hs_derived_t *d,
                             const double *x, const hs_attitude_t *att, const double F_b[3],
                             const double M_b[3], double *xdot)
{
    const double u = x[HS_U], v = x[HS_V], w = x[HS_W];
    const double om[3] = {x[HS_P], x[HS_Q], x[HS_R]};

    if (!att->euler_ok) return HS_EDOMAIN;   /* |theta| = 90 deg */
    const double *E = att->E, *T = att->T;

    /* Eq. 1: position rates are the body velocity rotated into F_o */
    const double vb[3] = {u, v, w};
    double vo[3];
    hs_mat3_vec(T, vb, vo);
    xdot[HS_X_N] = vo[0];
    xdot[HS_X_E] = vo[1];
    xdot[HS_X_Z] = vo[2];

    /* Eq. 2: -omega x V + gravity in body axes (third row of T_ob) + F/m */
    const double g = p->g, inv_m = 1.0 / p->mass;
    xdot[HS_U] = -(om[1] * w - om[2] * v) + g * T[6] + F_b[0] * inv_m;
    xdot[HS_V] = -(om[2] * u - om[0] * w) + g * T[7] + F_b[1] * inv_m;
    xdot[HS_W] = -(om[0] * v - om[1] * u) + g * T[8] + F_b[2] * inv_m;

    /* Eq. 4: Euler-angle kinematics */
    double eul[3];
    hs_mat3_vec(E, om, eul);
    xdot[HS_PHI] = eul[0];
    xdot[HS_THETA] = eul[1];
    xdot[HS_PSI] = eul[2];

    /* Eq. 3: I^-1 (M - omega x I omega) */
    double h[3], wxh[3], rhs[3], omd[3];
    hs_mat3_vec(d->inertia, om, h);
    hs_cross(om, h, wxh);
    rhs[0] = M_b[0] - wxh[0];
    rhs[1] = M_b[1] - wxh[1];
    rhs[2] = M_b[2] - wxh[2];
    hs_mat3_vec(d->inertia_inv, rhs, omd);
    xdot[HS_P] = omd[0];
    xdot[HS_Q] = omd[1];
    xdot[HS_R] = omd[2];
    return HS_OK;
}
