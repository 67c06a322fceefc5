/* status.c - explanations of the hs_status codes. */
#include "helisim.h"

const char *hs_strerror(int status)
{
    switch (status) {
    case HS_OK: return "success";
    case HS_EINVAL: return "invalid argument (NULL, bad size or count, value out of range, uninitialised object)";
    case HS_EPARAM: return "invalid model parameter";
    case HS_ENONFINITE: return "non-finite value (NaN or Inf) passed in (argument, state or input)";
    case HS_ESINGULAR: return "singular linear system";
    case HS_ENOCONV: return "iteration did not converge";
    case HS_ENOMEM: return "out of memory";
    case HS_ELAPACK: return "LAPACKE reported an illegal argument (internal error)";
    case HS_EINTERRUPTED: return "interrupted by the caller";
    case HS_EDIVERGED: return "a computed value became NaN or Inf from finite inputs (the state diverged)";
    case HS_EDOMAIN: return "state outside the domain of the equations (rotor speed < 0, or |theta| = 90 deg)";
    case HS_EENVELOPE: return "state outside the model's envelope";
    case HS_ECRASHED: return "crashed on the ground (touchdown sink rate above params.crash_speed)";
    default: return "unknown status code";
    }
}
