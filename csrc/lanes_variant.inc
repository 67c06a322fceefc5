/* lanes_variant.inc - every lane kernel of lanes.c for one instruction set,
 * included by lanes.c once per variant with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names */
#include "blade_element_lanes.inc"
/* the generated flap-lag kernels and their lane loop (flaplag_gen.inc) */
#define HS_FL_LANES 1
#define HS_FL_FN(f) HS_FLCAT(f, HS_KSUF)
#define HS_FL_ATTR HS_KATTR
#include "flaplag_gen.inc"
#undef HS_FL_FN
#undef HS_FL_ATTR
#undef HS_FL_LANES
#include "dense_solve_lanes.inc"
#include "inflow_lanes.inc"
#include "trig_lanes.inc"
#include "coupled_blades_lanes.inc"
#include "coupled_body_lanes.inc"
#include "blade_kinematics_lanes.inc"
#include "fuselage_lanes.inc"
#include "rotor_loads_lanes.inc"
#include "state_lanes.inc"
