/* envelope.h - internal: the model's state envelope (envelope.c). */
#ifndef HS_ENVELOPE_H
#define HS_ENVELOPE_H

#include "helisim.h"

/* The default limits (documented in envelope.c). */
void hs_envelope_default(hs_envelope_t *e);

/* The limits on state entries only (finite entries, Omega, theta, beta, zeta,
 * CG height): the cheap check of the RK4 stage states.  Same returns as
 * hs_envelope_check; v may be NULL. */
int hs_envelope_check_states(const hs_model_t *m, const double *x, hs_violation_t *v);

#endif
