/*
 * powerplant.c - rotor speed and engine, paper Section 3.7.
 *
 * The paper's Eq. 70, N_b I_b Omega dOmega/dt = P_shaft - P_req, is the rotor's
 * angular-momentum balance about a shaft that does not turn.  Here Omega is the
 * rotor speed relative to the body, and the balance is written for the rotor's
 * inertial angular momentum (main_rotor.c: the Lagrange equation of the rotor
 * azimuth, solved together with the body and blade accelerations), so that the
 * body's rotation about the shaft and the lag motion of the blades enter it.  This
 * file supplies the drive torque of that equation, or says that the speed is held:
 *  - HS_ENGINE_GOVERNED: an ideal governor holds Omega exactly (dOmega/dt = 0)
 *    whatever the torque it takes; the shaft-power state follows the power the
 *    engine delivers (main rotor, plus the tail rotor when tail_rotor_drive) with
 *    the engine time constant tau_engine, so that a failure starts the decay from
 *    the power being delivered;
 *  - HS_ENGINE_LIMITED: a proportional governor commands
 *    P_cmd = P_req + N_b I_b Omega k_gov (Omega_nom - Omega), limited to
 *    [0, P_max]; the shaft power follows P_cmd with tau_engine, and the rotor is
 *    free under the torque P_shaft / Omega, so it droops when the demand exceeds
 *    P_max;
 *  - HS_ENGINE_OFF (also any mode once input->engine_failed is set): the shaft
 *    power decays, dP_shaft/dt = -P_shaft / tau_p (Eq. 71), and the rotor is free;
 *    with P_shaft = 0 this is Eq. 73.
 * Tail rotor (departure from the paper, params.tail_rotor_drive = 1 by default):
 * the tail rotor is geared to the main rotor, so when the main rotor is free its
 * power P_TR loads it (torque P_TR / Omega) and, power-limited, the governor
 * commands it too.  tail_rotor_drive = 0 keeps the paper's Eq. 72 (main-rotor
 * power only).
 * Below HS_OMEGA_MIN the rotor is taken as unpowered: the torque divides by Omega.
 */
#include "powerplant.h"

#include <math.h>

#define HS_OMEGA_MIN 1e-3   /* rad/s */

void hs_powerplant(const hs_params_t *p, const hs_derived_t *d, int mode, int engine_failed,
                   const double *x, double P_req, double P_TR, hs_powerplant_out_t *out)
{
    const double Omega = x[HS_OMEGA], P_state = x[HS_P_SHAFT];
    const double J = p->N_b * d->I_b + p->I_hub;   /* rotor inertia about the shaft */
    const double P_load = P_req + (p->tail_rotor_drive ? P_TR : 0.0);
    if (engine_failed) mode = HS_ENGINE_OFF;
    out->mode = mode;
    out->governed = 0;
    out->torque = 0.0;
    switch (mode) {
    case HS_ENGINE_GOVERNED:
        out->governed = 1;
        out->P_shaft = P_load;     /* the engine drives the main and (geared) tail rotor */
        out->P_shaft_dot = (P_load - P_state) / p->tau_engine;
        return;
    case HS_ENGINE_LIMITED: {
        double P_cmd = P_load + J * Omega * p->k_gov * (p->Omega_nom - Omega);
        if (P_cmd < 0.0) P_cmd = 0.0;
        if (P_cmd > p->P_max) P_cmd = p->P_max;
        out->P_shaft = P_state;
        out->P_shaft_dot = (P_cmd - P_state) / p->tau_engine;
        break;
    }
    default: /* HS_ENGINE_OFF */
        out->P_shaft = P_state;
        out->P_shaft_dot = -P_state / p->tau_p;
        break;
    }
    const double P_drive = out->P_shaft - (p->tail_rotor_drive ? P_TR : 0.0);
    out->torque = fabs(Omega) > HS_OMEGA_MIN ? P_drive / Omega : 0.0;
}
