/* powerplant.h - internal: rotor speed and engine (paper Section 3.7, Eqs. 70-73). */
#ifndef HS_POWERPLANT_H
#define HS_POWERPLANT_H

#include "helisim.h"

typedef struct hs_powerplant_out {
    int governed;        /* 1: the rotor speed relative to the body is held (Omega_dot = 0),
                            the engine supplies whatever torque that takes */
    double torque;       /* otherwise: the drive torque on the main rotor, engine minus the
                            tail rotor's load (when tail_rotor_drive) [N m] */
    double P_shaft_dot;  /* derivative of the shaft-power state [W/s] */
    double P_shaft;      /* shaft power delivered to the rotor now [W] */
    int mode;            /* enum hs_engine_mode in effect (HS_ENGINE_OFF after a failure) */
} hs_powerplant_out_t;

/* Engine state and drive torque for the main rotor's aerodynamic power P_req [W]
 * (Eq. 72) and the tail rotor's power P_TR [W].  The rotor acceleration itself is
 * an unknown of the coupled body-blade-rotor solve (main_rotor.c). */
void hs_powerplant(const hs_params_t *p, const hs_derived_t *d, int mode, int engine_failed,
                   const double *x, double P_req, double P_TR, hs_powerplant_out_t *out);

#endif
