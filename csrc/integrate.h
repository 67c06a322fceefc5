/* integrate.h - internal: RK4 of a block of vehicles in lock step, the vector
 * path of the batch (integrate.c). */
#ifndef HS_INTEGRATE_H
#define HS_INTEGRATE_H

#include "helisim.h"
#include "model.h"

/* hs_step for nv <= HS_LANE_VEHICLES vehicles at once: vehicle v's state
 * x[v] and time t[v] advance by nsteps RK4 steps of dt (> 0) under input
 * in[v], with the checks of hs_step and hs_rk4_step, and its derivatives
 * evaluated by hs_derivative_block with `kernel` and `work`.  status[v] receives what
 * hs_step would return; a vehicle that fails stops at its last good step
 * (x[v], t[v] as hs_step leaves them) and viol[v] (viol may be NULL) says
 * what failed, as hs_rk4_step's v does.  The vehicles do not interact: each
 * one's result is the same whatever the others are. */
void hs_step_block(const hs_model_t *m, int kernel, hs_block_work_t *work, int nv,
                   double *const *x, double *const *t,
                   const hs_input_t *const *in, double dt, int nsteps, int *status,
                   hs_violation_t *viol);

/* hs_periodic_average for nv <= HS_LANE_VEHICLES vehicles at once (trim.c):
 * the held-body RK4 of the settling and averaged revolutions in lock step,
 * each vehicle with its own step (24 a revolution at its rotor speed), the
 * derivatives by hs_derivative_block; the averaged samples' loads vehicle by
 * vehicle.  x[v] is advanced, avg[v] filled, status[v] as
 * hs_periodic_average returns it (no interrupt). */
void hs_periodic_average_block(const hs_model_t *m, int kernel, hs_block_work_t *work, int nv,
                               double *const *x, const hs_input_t *const *in, int settle_revs,
                               int hold_omega, hs_average_t *const *avg, int *status);

#endif
