/* status.c - explanations of the hs_status codes. */
#include "helisim.h"

const char *hs_strerror(int status)
{
    switch (status) {
    case HS_OK: return "success";
    case HS_EINVAL: return "invalid argument";
    case HS_EPARAM: return "invalid model parameter";
    case HS_ENONFINITE: return "non-finite value (NaN or Inf) in an input, state or result";
    case HS_ESINGULAR: return "singular configuration (Euler-angle singularity at |theta| = 90 deg, or singular matrix)";
    case HS_ENOCONV: return "iteration did not converge";
    case HS_ENOMEM: return "out of memory";
    case HS_ELAPACK: return "LAPACKE reported an illegal argument";
    case HS_EENVELOPE: return "state outside the model's envelope";
    case HS_ECRASHED: return "crashed on the ground (touchdown sink rate above params.crash_speed)";
    default: return "unknown status code";
    }
}
