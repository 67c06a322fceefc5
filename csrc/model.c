/*
 * model.c - the immutable model and the full state derivative: the sum of
 * the components' forces and moments about the CG in body axes (paper
 * Eq. 6) driving the rigid body, plus the rotor, inflow, engine and actuator
 * states.  Order of evaluation: actuators -> main rotor, phase 1 (loads
 * that do not depend on accelerations, required power) -> tail rotor,
 * fuselage, tails, ground contact -> engine (drive torque from the main and
 * tail rotors' power) -> main rotor, phase 2 (body, rotor-speed and flap-lag
 * accelerations of the whole vehicle in one linear solve).
 */
#include "helisim.h"
#include "model.h"
#include "params.h"
#include "main_rotor.h"
#include "airfoil.h"
#include "actuators.h"
#include "powerplant.h"
#include "rigid_body.h"
#include "frames.h"
#include "tail_rotor.h"
#include "fuselage.h"
#include "envelope.h"
#include "lanes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

void hs_options_default(hs_options_t *opt)
{
    if (opt == NULL) return;
    opt->airfoil = NULL;
    opt->fuselage = NULL;
    opt->components = HS_COMP_DEFAULT;
    opt->inflow = HS_INFLOW_DYNAMIC;
    opt->engine = HS_ENGINE_GOVERNED;
    hs_envelope_default(&opt->envelope);
}

static int set_msg(char *msg, size_t n, const char *text)
{
    if (msg != NULL && n > 0) snprintf(msg, n, "%s", text);
    return HS_EPARAM;
}

/* Copy the airfoil arrays into one block owned by the model. */
static int copy_airfoil(hs_model_t *m, const hs_airfoil_t *src)
{
    const size_t na = (size_t)src->n_alpha, nr = (size_t)src->n_re;
    /* (the blade-element lanes index cl and cd from cl with 32-bit offsets:
     * hs_model_create checks the size) */
    const size_t nidl = nr > 1 ? nr - 1 : 1;
    m->af_data = malloc((2 * nr + 3 * nr * na + nidl) * sizeof(double));
    if (m->af_data == NULL) return HS_ENOMEM;
    double *re = m->af_data, *cl = re + nr, *cd = cl + nr * na, *cm = cd + nr * na;
    double *log_re = cm + nr * na;   /* one log per airfoil lookup */
    double *idl = log_re + nr;
    for (size_t r = 0; r < nr; ++r) log_re[r] = log(src->re[r]);
    idl[0] = 0.0;
    for (size_t r = 0; r + 1 < nr; ++r) idl[r] = 1.0 / (log_re[r + 1] - log_re[r]);
    m->af_inv_dlog_re = idl;
    memcpy(re, src->re, nr * sizeof(double));
    memcpy(cl, src->cl, nr * na * sizeof(double));
    memcpy(cd, src->cd, nr * na * sizeof(double));
    memcpy(cm, src->cm, nr * na * sizeof(double));
    m->af = *src;
    m->af.re = re;
    m->af.cl = cl;
    m->af.cd = cd;
    m->af.cm = cm;
    m->af.log_re = log_re;
    /* the blade-element lanes' cells (model.h) */
    const size_t rows = nr > 1 ? nr - 1 : 1, nc = na - 1, jn = nr > 1 ? 1 : 0;
    const size_t bytes = (2 * rows * nc * 4 * sizeof(double) + 63) / 64 * 64;
    m->af_cells = aligned_alloc(64, bytes);
    if (m->af_cells == NULL) return HS_ENOMEM;
    for (size_t t = 0; t < 2; ++t) {
        const double *c = t == 0 ? cl : cd;
        for (size_t j = 0; j < rows; ++j)
            for (size_t i = 0; i < nc; ++i) {
                double *cell = m->af_cells + 4 * ((t * rows + j) * nc + i);
                cell[0] = c[j * na + i];
                cell[1] = c[j * na + i + 1];
                cell[2] = c[(j + jn) * na + i];
                cell[3] = c[(j + jn) * na + i + 1];
            }
    }
    return HS_OK;
}

/* Copy the fuselage table arrays into one block owned by the model. */
static int copy_fuselage(hs_model_t *m, const hs_fuselage_table_t *src)
{
    const size_t n = (size_t)src->n_alpha * (size_t)src->n_beta;
    m->fus_data = malloc(6 * n * sizeof(double));
    if (m->fus_data == NULL) return HS_ENOMEM;
    m->fus = *src;
    for (int i = 0; i < 6; ++i) {
        memcpy(m->fus_data + (size_t)i * n, src->c[i], n * sizeof(double));
        m->fus.c[i] = m->fus_data + (size_t)i * n;
    }
    return HS_OK;
}

/* Tails and skids from the parameters. */
static void build_components(hs_model_t *m)
{
    const hs_params_t *p = &m->p;
    /* plate normals turned by the incidences: the tailplane's (down) nose-up by i_HT,
     * the fin's (starboard) so that forward flight gives alpha = -i_VT (force to +y) */
    const hs_tail_surface_t ht = {p->S_HT, p->x_HT, p->y_HT, p->z_HT,
                                  {sin(p->i_HT), 0.0, cos(p->i_HT)},
                                  p->cd0_tail, p->cd90_tail, p->cl_alpha_HT};
    const hs_tail_surface_t vt = {p->S_VT, p->x_VT, p->y_VT, p->z_VT,
                                  {-sin(p->i_VT), cos(p->i_VT), 0.0},
                                  p->cd0_tail, p->cd90_tail, p->cl_alpha_VT};
    m->ht = ht;
    m->vt = vt;
    hs_ground_params_t *g = &m->ground;
    memset(g, 0, sizeof *g);
    g->n = 4;
    const double xs[4] = {p->skid_x_front, p->skid_x_front, p->skid_x_rear, p->skid_x_rear};
    const double ys[4] = {p->skid_y, -p->skid_y, p->skid_y, -p->skid_y};
    for (int i = 0; i < 4; ++i) {
        g->r_b[i][0] = xs[i];
        g->r_b[i][1] = ys[i];
        g->r_b[i][2] = p->skid_z;
    }
    g->k = p->k_skid;
    g->c = p->c_skid;
    g->mu = p->mu_skid;
    g->v_slip = p->v_slip_skid;
    g->crash_speed = p->crash_speed;
}

int hs_model_create(const hs_params_t *p, const hs_options_t *opt, hs_model_t **out,
                    char *msg, size_t msglen)
{
    if (msg != NULL && msglen > 0) msg[0] = '\0';
    if (out == NULL) return HS_EINVAL;
    *out = NULL;
    int st = hs_params_validate(p, msg, msglen);
    if (st != HS_OK) return st;
    hs_options_t o;
    if (opt != NULL) o = *opt;
    else hs_options_default(&o);
    if (o.inflow != HS_INFLOW_UNIFORM && o.inflow != HS_INFLOW_DYNAMIC)
        return set_msg(msg, msglen, "option 'inflow' must be one of enum hs_inflow_model");
    if (o.engine != HS_ENGINE_GOVERNED && o.engine != HS_ENGINE_LIMITED && o.engine != HS_ENGINE_OFF)
        return set_msg(msg, msglen, "option 'engine' must be one of enum hs_engine_mode");
    if (o.components & ~(unsigned)HS_COMP_ALL)
        return set_msg(msg, msglen, "option 'components' has unknown bits (see enum hs_component)");
    if (hs_envelope_validate(&o.envelope, msg, msglen) != HS_OK) return HS_EPARAM;
    const hs_airfoil_t *af = o.airfoil != NULL ? o.airfoil : hs_airfoil_naca0015();
    if (hs_airfoil_check(af) != HS_OK)
        return set_msg(msg, msglen, "option 'airfoil': the table is inconsistent (see hs_airfoil_check)");
    if (2 * (size_t)af->n_re * (size_t)af->n_alpha >= (size_t)INT32_MAX)
        return set_msg(msg, msglen, "option 'airfoil': n_re * n_alpha must be below 2^30");
    const hs_fuselage_table_t *ft = o.fuselage != NULL ? o.fuselage : hs_fuselage_bo105();
    if (hs_fuselage_check(ft) != 0)
        return set_msg(msg, msglen, "option 'fuselage': the table is inconsistent (see hs_fuselage_check)");
    hs_model_t *m = calloc(1, sizeof *m);
    if (m == NULL) return HS_ENOMEM;
    m->p = *p;
    st = hs_derive(&m->p, &m->d);
    if (st == HS_OK) st = copy_airfoil(m, af);
    if (st == HS_OK) st = copy_fuselage(m, ft);
    if (st != HS_OK) {
        hs_model_free(m);
        return st;
    }
    m->opt = o;
    m->opt.airfoil = &m->af;
    m->opt.fuselage = &m->fus;
    hs_main_rotor_init(m);
    build_components(m);
    *out = m;
    return HS_OK;
}

void hs_model_free(hs_model_t *m)
{
    if (m == NULL) return;
    free(m->af_data);
    free(m->af_cells);
    free(m->fus_data);
    free(m);
}

const hs_params_t *hs_model_params(const hs_model_t *m) { return m ? &m->p : NULL; }
const hs_derived_t *hs_model_derived(const hs_model_t *m) { return m ? &m->d : NULL; }
int hs_model_nx(const hs_model_t *m) { return m ? m->d.nx : 0; }
const hs_envelope_t *hs_model_envelope(const hs_model_t *m) { return m ? &m->opt.envelope : NULL; }

/* Every double of the loads finite (the ints are counts and flags); keep in
 * step with hs_loads_t. */
static int loads_finite(const hs_loads_t *L)
{
    const double *vec3s[] = {L->F_MR, L->M_MR, L->F_MR_aero, L->M_MR_aero_hub, L->F_MR_inertial,
                             L->M_MR_inertial_hub, L->lambda, L->F_total, L->M_total, L->F_TR,
                             L->M_TR, L->F_fus, L->M_fus, L->F_HT, L->M_HT, L->F_VT, L->M_VT,
                             L->F_ground, L->M_ground, L->momentum_b, L->angmom_b};
    for (size_t i = 0; i < sizeof vec3s / sizeof vec3s[0]; ++i)
        if (!hs_all_finite(vec3s[i], 3)) return 0;
    const double s[] = {L->thrust, L->torque, L->power, L->C_T, L->mu, L->mu_z, L->beta_0,
                        L->beta_1c, L->beta_1s, L->k_ground, L->P_shaft, L->Omega_dot,
                        L->thrust_TR, L->power_TR, L->sink_rate, L->kinetic_energy,
                        L->spring_energy, L->torque_shaft};
    if (!hs_all_finite(s, (int)(sizeof s / sizeof s[0])) || !hs_all_finite(L->accel_b, 6)
        || !hs_all_finite(L->controls, HS_NU))
        return 0;
    for (int k = 0; k < L->n_b; ++k) {
        const hs_blade_loads_t *b = &L->blade[k];
        const double v[] = {b->psi, b->theta, b->Q_beta_aero, b->Q_zeta_aero, b->Q_beta_grav,
                            b->Q_zeta_grav, b->beta_ddot, b->zeta_ddot};
        if (!hs_all_finite(v, (int)(sizeof v / sizeof v[0])) || !hs_all_finite(b->F_aero, 3)
            || !hs_all_finite(b->M_aero_hub, 3))
            return 0;
    }
    return 1;
}

static int evaluate(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
                    double *xdot, hs_loads_t *loads);

/* The whole derivative (and, when loads != NULL, the diagnostics).  The
 * inputs are checked here; a non-finite value computed from them is a
 * divergence (HS_EDIVERGED), never an input error. */
int hs_model_evaluate(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
                    double *xdot, hs_loads_t *loads)
{
    if (m == NULL || x == NULL || in == NULL || xdot == NULL) return HS_EINVAL;
    if (!isfinite(t) || !hs_all_finite(x, m->d.nx) || !hs_input_finite(in)) return HS_ENONFINITE;
    if (x[HS_OMEGA] < 0.0) return HS_EDOMAIN;   /* a rotor turning backwards: not modelled */
    int st = evaluate(m, t, x, in, xdot, loads);
    if (st == HS_ENONFINITE) st = HS_EDIVERGED;
    if (st == HS_OK && loads != NULL && !loads_finite(loads)) st = HS_EDIVERGED;
    return st;
}

/* One evaluation's intermediate results, from eval_begin to eval_finish. */
typedef struct eval_work {
    double pos[HS_NU];     /* actuator positions: the blade pitches the rotors see */
    int sat[HS_NU];
    hs_rotor_work_t w;     /* the main rotor's phase 1 */
} eval_work_t;

/* evaluate() in parts around the main rotor's blade aerodynamics, which the
 * vector path evaluates for many vehicles at once (hs_derivative_block).
 * eval_begin: the actuators; *done = 1 when the derivative is already
 * complete (the rigid body alone).  Then hs_main_rotor_begin (the main rotor
 * up to its blades' aerodynamics), the blades, and eval_finish. */
static int eval_begin(const hs_model_t *m, const double *x, const hs_input_t *in, double *xdot,
                      const hs_loads_t *loads, eval_work_t *e, int *done)
{
    const int nx = m->d.nx;
    const unsigned comp = m->opt.components;
    double *pos = e->pos;
    *done = 0;

    memset(xdot, 0, (size_t)nx * sizeof *xdot);

    /* actuators: the blade pitches the rotors see */
    hs_actuators(&m->p, (comp & HS_COMP_ACTUATORS) != 0, x, in->controls, pos,
                 xdot + HS_ACT_THETA_0, e->sat);

    const unsigned loaded = HS_COMP_ROTOR_DYNAMICS | HS_COMP_ROTOR_AERO | HS_COMP_ROTOR_LOADS
                          | HS_COMP_TAIL_ROTOR | HS_COMP_FUSELAGE | HS_COMP_EMPENNAGE
                          | HS_COMP_GROUND_CONTACT;
    if ((comp & loaded) == 0 && loads == NULL) {
        /* no component with loads: the rigid body alone under the external loads */
        *done = 1;
        xdot[HS_PSI_ROTOR] = x[HS_OMEGA];
        hs_attitude_t att;
        hs_attitude(x[HS_PHI], x[HS_THETA], x[HS_PSI], &att);
        int st = hs_rigid_body_derivative(&m->p, &m->d, x, &att, in->force_b, in->moment_b, xdot);
        if (st == HS_OK && !(comp & HS_COMP_RIGID_BODY))
            for (int j = HS_U; j <= HS_R; ++j) xdot[j] = 0.0;
        if (st == HS_OK && !hs_all_finite(xdot, nx)) st = HS_EDIVERGED;
        return st;
    }

    return HS_OK;   /* the caller goes on with hs_main_rotor_begin */
}

/* The vehicle's velocity relative to the air in body axes (Eqs. 51, 81),
 * with T_ob from the main rotor's phase 1. */
static void air_velocity(const eval_work_t *e, const double *x, const hs_input_t *in,
                         double V_air[3])
{
    double wind_b[3];
    hs_mat3T_vec(e->w.att.T, in->wind_E, wind_b);
    for (int i = 0; i < 3; ++i) V_air[i] = x[HS_U + i] - wind_b[i];
}

/* The rest of evaluate(), once e->w.aero[] holds the blades' aerodynamics
 * and hs_main_rotor_end has summed them.
 * defer != NULL (loads NULL): stop before the coupled solve, which the caller
 * makes (see hs_main_rotor_apply).  tr_pre != NULL: the tail rotor's loads
 * and status, computed by the caller (the vector path), else computed here;
 * fus_pre != NULL: the fuselage's F_b and M_b, the same way, component i at
 * fus_pre[i fus_stride]; air_pre != NULL: V_air (air_velocity's), component
 * i at air_pre[i fus_stride].  (Read where they lie, not copied: a copy read
 * back at once waits for its stores.) */
static int eval_finish(const hs_model_t *m, const double *x, const hs_input_t *in, double *xdot,
                       hs_loads_t *loads, eval_work_t *e, hs_rotor_system_t *defer,
                       const hs_tail_rotor_out_t *tr_pre, int tr_pre_status,
                       const double *fus_pre, const double *air_pre, size_t fus_stride)
{
    const int nx = m->d.nx;
    const unsigned comp = m->opt.components;
    const double *pos = e->pos;
    const int *sat = e->sat;
    hs_rotor_work_t *w = &e->w;
    int st;

    xdot[HS_PSI_ROTOR] = x[HS_OMEGA];   /* azimuth of blade 0 */

    /* Eq. 6: loads of the components other than the main rotor, body axes,
     * moments about the CG; the velocity relative to the air (Eqs. 51, 81) */
    double F[3], M[3];
    for (int i = 0; i < 3; ++i) {
        F[i] = in->force_b[i];
        M[i] = in->moment_b[i];
    }
    double V_air[3];
    if (air_pre != NULL)
        for (int i = 0; i < 3; ++i) V_air[i] = air_pre[i * fus_stride];
    else
        air_velocity(e, x, in, V_air);
    const double omega[3] = {x[HS_P], x[HS_Q], x[HS_R]};
    static const hs_tail_rotor_out_t tr_none;   /* no tail rotor: no loads */
    const hs_tail_rotor_out_t *trp = &tr_none;
    hs_tail_rotor_out_t tr_own;
    if (comp & HS_COMP_TAIL_ROTOR) {
        if (tr_pre != NULL) {
            trp = tr_pre;
            st = tr_pre_status;
        } else {
            st = hs_tail_rotor(&m->p, x[HS_OMEGA], V_air, omega, pos[HS_THETA_TR], &tr_own);
            trp = &tr_own;
        }
        if (st != HS_OK && st != HS_ENOCONV) return st;   /* ENOCONV: finite last iterate */
    }
    const hs_tail_rotor_out_t *const tr = trp;
    double Ff[3] = {0, 0, 0}, Mf[3] = {0, 0, 0};
    const double *Fp = Ff, *Mp = Mf;
    size_t fs = 1;
    if (comp & HS_COMP_FUSELAGE) {
        if (fus_pre != NULL) {
            Fp = fus_pre;
            Mp = fus_pre + 3 * fus_stride;
            fs = fus_stride;
        } else {
            const double r_fus[3] = {m->p.x_fus, m->p.y_fus, m->p.z_fus};
            hs_fuselage_loads(&m->fus, m->p.rho, m->p.S_ref_fus, m->p.L_ref_fus, r_fus, V_air,
                              omega, Ff, Mf);
        }
    }
    double Fh[3] = {0, 0, 0}, Mh[3] = {0, 0, 0}, Fv[3] = {0, 0, 0}, Mv[3] = {0, 0, 0};
    if (comp & HS_COMP_EMPENNAGE) {   /* a surface of area 0 (none: the T-REX's) has no loads */
        if (m->ht.S != 0.0) hs_tail_surface_loads(&m->ht, m->p.rho, V_air, omega, Fh, Mh);
        if (m->vt.S != 0.0) hs_tail_surface_loads(&m->vt, m->p.rho, V_air, omega, Fv, Mv);
    }
    /* no ground contact: no loads (a constant, not a zeroed local: a
     * memset's stores are not forwarded to the loads right after them) */
    static const hs_ground_out_t gr_none;
    const hs_ground_out_t *grp = &gr_none;
    hs_ground_out_t gr_own;
    if (comp & HS_COMP_GROUND_CONTACT) {
        st = hs_ground_contact(&m->ground, x, 0.0, &gr_own);
        if (st != HS_OK) return st;
        grp = &gr_own;
    }
    const hs_ground_out_t *const gr = grp;
    for (int i = 0; i < 3; ++i) {
        F[i] += tr->F_b[i] + Fp[i * fs] + Fh[i] + Fv[i] + gr->F_b[i];
        M[i] += tr->M_b[i] + Mp[i * fs] + Mh[i] + Mv[i] + gr->M_b[i];
    }

    /* engine (Eqs. 71-73): drive torque on the rotor, or a held rotor speed */
    hs_powerplant_out_t pp;
    hs_powerplant(&m->p, &m->d, m->opt.engine, in->engine_failed, x, w->P_req, tr->power, &pp);
    xdot[HS_P_SHAFT] = pp.P_shaft_dot;

    /* main rotor, phase 2: body, rotor-speed and blade accelerations in one solve */
    st = hs_main_rotor_eval(m, x, w, !pp.governed, pp.torque, F, M, xdot, loads, defer);
    if (st != HS_OK || defer != NULL) return st;

    if (loads != NULL) {
        loads->P_shaft = pp.P_shaft;
        loads->Omega_dot = xdot[HS_OMEGA];
        loads->engine_mode = pp.mode;
        for (int i = 0; i < 3; ++i) {
            loads->F_TR[i] = tr->F_b[i];
            loads->M_TR[i] = tr->M_b[i];
            loads->F_fus[i] = Fp[i * fs];
            loads->M_fus[i] = Mp[i * fs];
            loads->F_HT[i] = Fh[i];
            loads->M_HT[i] = Mh[i];
            loads->F_VT[i] = Fv[i];
            loads->M_VT[i] = Mv[i];
            loads->F_ground[i] = gr->F_b[i];
            loads->M_ground[i] = gr->M_b[i];
        }
        loads->thrust_TR = tr->thrust;
        loads->power_TR = tr->power;
        loads->converged_TR = (comp & HS_COMP_TAIL_ROTOR) ? tr->converged : 1;
        loads->ground_contacts = gr->n_contact;
        loads->sink_rate = gr->max_sink_rate;
        loads->crash = gr->crash;
        for (int i = 0; i < HS_NU; ++i) {
            loads->controls[i] = pos[i];
            loads->saturated[i] = sat[i];
        }
    }
    if (!hs_all_finite(xdot, nx)) return HS_EDIVERGED;
    return HS_OK;
}

static int evaluate(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
                    double *xdot, hs_loads_t *loads)
{
    (void)t;   /* the model is autonomous: time enters through the inputs */
    eval_work_t e;
    _Alignas(64) double rows[HS_BL_NROWS * HS_FL_LANES_ONE];   /* the blade lanes */
    int done;
    int st = eval_begin(m, x, in, xdot, loads, &e, &done);
    if (st != HS_OK || done) return st;
    /* main rotor, phase 1 (loads that do not depend on accelerations): up to the blades */
    st = hs_main_rotor_begin(m, x, in, e.pos, rows, &e.w);
    if (st != HS_OK) return st;
    hs_main_rotor_blades(m, &e.w);
    hs_main_rotor_end(m, &e.w);
    hs_rotor_work_t *wp = &e.w;
    hs_main_rotor_dyn_inflow(m, m->be_kernel, 1, &x, &wp);
    return eval_finish(m, x, in, xdot, loads, &e, NULL, NULL, HS_OK, NULL, NULL, 0);
}

/* The block's scratch: kept in one struct so that it can live in a
 * caller-provided (per-thread) buffer rather than on the stack. */
struct hs_block_work {
    eval_work_t e[HS_LANE_VEHICLES];
    hs_fl_lanes_t F;                          /* the blades' flap-lag terms, in rows */
    _Alignas(64) double rows[HS_BL_NROWS * HS_FL_LANES_CAP];   /* the blade lanes (lanes.h) */
    double q[4][HS_FL_LANES_CAP];             /* the blades' generalized loads (hs_cb_lanes_t) */
    double qg[2][HS_FL_LANES_CAP];            /* their gravity shares (unused: for the loads) */
    hs_lu_lanes_t S;
    hs_tr_lanes_t trl;                        /* the tail rotors' inflow solves, lane v vehicle v */
    hs_tail_rotor_out_t tro[HS_LANE_VEHICLES];
    double air[6 * HS_LANE_VEHICLES];         /* V_air_b, omega_b of vehicle v at [i HS_LANE_VEHICLES + v] */
    double fus_out[6 * HS_LANE_VEHICLES];     /* the fuselages' F_b, M_b, the same way */
    double att_in[3 * HS_LANE_VEHICLES];      /* phi, theta, psi of the j-th vehicle going on at 3 j */
    double att_s[3 * HS_LANE_VEHICLES], att_c[3 * HS_LANE_VEHICLES];   /* their sines, cosines */
    double cbi[HS_CBI_N * HS_LANE_VEHICLES];   /* the bodies' shares' inputs, lane j the j-th going on */
    /* rows' model rows (hs_main_rotor_model_rows) are filled, for every lane,
     * with the values model_key (model_rows_ok set) */
    int model_rows_ok;
    double model_key[HS_MR_MODEL_ROWS_KEY];
};

/* The tail rotors of vehicles [0, nv) whose status is HS_OK and that are not
 * done (their air velocity and body rates in bw->air, which the caller
 * fills), as hs_tail_rotor computes them (bit for bit): their solves in the
 * lanes of hs_tail_rotor_lanes_begin (lane v vehicle v; the others as
 * stopped rotors, unused), each lane's inflow solve one step at a time, the
 * induced-inflow evaluations (hs_lambda_emp_lanes) of all of them together.
 * tr_status[v] receives hs_tail_rotor's status. */
_Static_assert(HS_LANE_VEHICLES <= HS_TR_LANES, "a block's tail rotors fit the solves' lanes");
static void block_tail_rotors(const hs_model_t *m, int kernel, hs_block_work_t *bw, int nv,
                              const double *const *x, const int *status, const int *done,
                              int *tr_status)
{
    hs_tr_lanes_t *T = &bw->trl;
    const size_t L = HS_LANE_VEHICLES;
    const int p_checked = hs_tail_rotor_params_check(&m->p) == HS_OK;   /* once for all */
    double Om[HS_LANE_VEHICLES], th[HS_LANE_VEHICLES];
    for (int v = 0; v < nv; ++v) {
        Om[v] = th[v] = 0.0;   /* a vehicle that does not go on: a stopped rotor */
        if (status[v] == HS_OK && !done[v]) {
            Om[v] = x[v][HS_OMEGA];
            th[v] = bw->e[v].pos[HS_THETA_TR];
        }
    }
    hs_tail_rotor_lanes_begin(&m->p, p_checked, nv, Om, bw->air, bw->air + 3 * L, L, th,
                              HS_TR_MAX_ITER, HS_TR_TOL, T, bw->tro);
    hs_tail_rotor_lanes_starts(T);
    for (;;) {
        double mu[HS_LANE_VEHICLES], mu_z[HS_LANE_VEHICLES], C[HS_LANE_VEHICLES];
        double lam[HS_LANE_VEHICLES];
        int who[HS_LANE_VEHICLES], nq = 0;
        for (int v = 0; v < nv; ++v) {
            if (!T->pending[v]) continue;
            mu[nq] = T->mu_xy[v];
            mu_z[nq] = -T->mu_z[v];
            C[nq] = T->C_req[v];
            who[nq++] = v;
        }
        if (nq == 0) break;
        hs_lambda_emp_lanes(kernel, nq, mu, mu_z, C, lam);
        for (int j = 0; j < nq; ++j) hs_tail_rotor_lanes_advance(T, who[j], lam[j]);
    }
    hs_tail_rotor_lanes_end(T, bw->tro);
    for (int v = 0; v < nv; ++v)
        if (status[v] == HS_OK && !done[v]) tr_status[v] = T->status[v];
}

size_t hs_block_work_size(void)
{
    return (sizeof(hs_block_work_t) + 63) / 64 * 64;   /* for aligned_alloc(64, .) */
}

void hs_block_work_init(hs_block_work_t *bw)
{
    bw->model_rows_ok = 0;
}

void hs_derivative_block(const hs_model_t *m, int kernel, hs_block_work_t *bwp, int nv,
                         const double *const *x, const hs_input_t *const *in, double *const *xdot,
                         int finite, int *status)
{
#define bw (*bwp)
    eval_work_t *e = bw.e;
    hs_lu_lanes_t *S = &bw.S;
    int done[HS_LANE_VEHICLES] = {0}, slot[HS_LANE_VEHICLES];
    const int aero_on = hs_main_rotor_aero_on(m), nb = m->p.N_b;
    for (int v = 0; v < nv; ++v) {
        /* the checks of hs_model_evaluate */
        int st = HS_OK;
        done[v] = 1;
        if (!finite && (!hs_all_finite(x[v], m->d.nx) || !hs_input_finite(in[v]))) st = HS_ENONFINITE;
        else if (x[v][HS_OMEGA] < 0.0) st = HS_EDOMAIN;
        else if ((st = eval_begin(m, x[v], in[v], xdot[v], NULL, &e[v], &done[v])) == HS_ENONFINITE)
            st = HS_EDIVERGED;   /* computed, not an input: as hs_model_evaluate */
        status[v] = st;
    }
    /* the main rotor's phase 1: the rotor's environment of each vehicle that
     * goes on, the blade lanes of the block (blade k of the j-th of them in
     * lane k na + j), each vehicle's inflow, the blades' aerodynamics */
    int na = 0;
    for (int v = 0; v < nv; ++v) {
        slot[v] = (status[v] == HS_OK && !done[v]) ? na++ : -1;
        if (slot[v] < 0) continue;
        for (int i = 0; i < 3; ++i) bw.att_in[3 * slot[v] + i] = x[v][HS_PHI + i];
    }
    /* the Euler angles' sines and cosines of all of them together */
    hs_sincos_lanes(kernel, 3 * na, bw.att_in, bw.att_s, bw.att_c);
    for (int v = 0; v < nv; ++v) {
        if (slot[v] < 0) continue;
        const int j = 3 * slot[v];
        const double sc[6] = {bw.att_s[j], bw.att_c[j], bw.att_s[j + 1], bw.att_c[j + 1],
                              bw.att_s[j + 2], bw.att_c[j + 2]};
        hs_main_rotor_env(m, x[v], in[v], e[v].pos, sc, &e[v].w);
    }
    if (na == 0) return;
    int first_on = 0;   /* a vehicle that goes on: its r_H (C_shaft r_H, every vehicle's) */
    while (slot[first_on] < 0) ++first_on;
    {   /* the rows every blade of the model shares: kept from the last call
         * while the model's values are the same (for every lane: any na) */
        double key[HS_MR_MODEL_ROWS_KEY];
        hs_main_rotor_model_rows_key(m, key);
        if (!bw.model_rows_ok || memcmp(key, bw.model_key, sizeof key) != 0) {
            hs_main_rotor_model_rows(m, bw.rows, HS_FL_LANES_CAP, HS_FL_LANES_CAP);
            memcpy(bw.model_key, key, sizeof key);
            bw.model_rows_ok = 1;
        }
    }
    {
        const double *xs[HS_LANE_VEHICLES];
        hs_rotor_work_t *ws[HS_LANE_VEHICLES];
        for (int v = 0; v < nv; ++v) {
            if (slot[v] < 0) continue;
            hs_rotor_work_t *w = &e[v].w;
            w->rows = bw.rows;
            w->ld = HS_FL_LANES_CAP;
            w->lane0 = slot[v];
            w->lstep = na;
            xs[slot[v]] = x[v];
            ws[slot[v]] = w;
        }
        hs_main_rotor_lanes(m, kernel, na, xs, ws, na * nb);
    }
    for (int v = 0; v < nv; ++v) {
        if (slot[v] < 0) continue;
        int st = hs_main_rotor_inflow(m, x[v], &e[v].w);
        if (st == HS_ENONFINITE) st = HS_EDIVERGED;
        status[v] = st;   /* a vehicle that fails keeps its lanes, unused */
        /* no rotor aerodynamics: zero loads in the blade lanes (also of a
         * vehicle that fails: the rotor loads' lanes read every lane) */
        if (!aero_on) hs_main_rotor_blades(m, &e[v].w);
        if (st != HS_OK)   /* its inflow rows: no induced velocity, finite loads */
            for (int k = 0; k < nb; ++k)
                for (int i = 0; i < 3; ++i) bw.rows[(HS_BL_INFLOW + i) * HS_FL_LANES_CAP + k * na + slot[v]] = 0.0;
    }
    /* the blades' aerodynamics, all of the block's together (hs_main_rotor_inflow
     * has filled their inflow rows) */
    if (aero_on) hs_be_blades_eval(m, kernel, bw.rows, HS_FL_LANES_CAP, na * nb);
    /* the blades' flap-lag terms (generated code), all of the block's
     * together, on their lanes */
    hs_fl_lanes_t *F = &bw.F;
    hs_fl_lanes_bind(F, bw.rows, HS_FL_LANES_CAP);
    F->n = na * nb;
    hs_fl_lanes_eval(kernel, F);
    /* the rotor's loads from the blades' aerodynamics, the blades'
     * generalized loads, all of the block's together */
    {
        hs_rotor_work_t *ws[HS_LANE_VEHICLES];
        for (int v = 0; v < nv; ++v)
            if (slot[v] >= 0) ws[slot[v]] = &e[v].w;
        hs_main_rotor_loads(m, kernel, na, ws, bw.q[0], bw.qg[0], HS_FL_LANES_CAP);
    }
    for (int v = 0; v < nv; ++v)
        if (slot[v] >= 0 && status[v] != HS_OK)   /* lanes unused: finite loads */
            for (int k = 0; k < nb; ++k)
                for (int r = 0; r < 4; ++r) bw.q[r][k * na + slot[v]] = 0.0;
    {   /* the dynamic inflow of every vehicle that goes on, together */
        hs_rotor_work_t *ws[HS_LANE_VEHICLES];
        const double *xw[HS_LANE_VEHICLES];
        int nw = 0;
        for (int v = 0; v < nv; ++v)
            if (slot[v] >= 0 && status[v] == HS_OK) {
                xw[nw] = x[v];
                ws[nw++] = &e[v].w;
            }
        hs_main_rotor_dyn_inflow(m, kernel, nw, xw, ws);
    }
    /* the blades' shares of the coupled systems, straight into the solver's
     * lanes (lane j is the j-th vehicle's; they write every entry of lanes
     * j < na: a partial block's lanes beyond, which the solver's vectors
     * carry along, unused, zeroed here) */
    const int nz = 7 + 2 * nb;
    if (na < HS_LANE_VEHICLES) {
        memset(S->A, 0, (size_t)(nz * nz) * HS_LANE_VEHICLES * sizeof *S->A);
        memset(S->b, 0, (size_t)nz * HS_LANE_VEHICLES * sizeof *S->b);
    }
    {
        const double *rH = e[first_on].w.env.r_H;   /* C_shaft r_H: the model's, every vehicle's */
        const hs_cb_lanes_t cl = {na, nb, (m->opt.components & HS_COMP_ROTOR_DYNAMICS) != 0,
                                  (double)m->p.Gamma, {rH[0], rH[1], rH[2]}, F->fl,
                                  F->inertia, bw.q[0], F->ld, S->A, S->b,
                                  HS_LANE_VEHICLES};
        hs_cb_lanes_eval(kernel, 0, &cl);
    }
    const int tr_on = (m->opt.components & HS_COMP_TAIL_ROTOR) != 0;
    int tr_status[HS_LANE_VEHICLES];
    const int fus_on = (m->opt.components & HS_COMP_FUSELAGE) != 0;
    /* each vehicle's velocity relative to the air and body rates, once, for
     * the tail rotors and the fuselages (vehicle v in lane v; the lanes of
     * vehicles that do not go on see still air: finite, unused) */
    const size_t L = HS_LANE_VEHICLES;
    if (tr_on || fus_on)
        for (int v = 0; v < nv; ++v) {
            double V_air[3] = {0.0, 0.0, 0.0}, om[3] = {0.0, 0.0, 0.0};
            if (slot[v] >= 0 && status[v] == HS_OK) {
                air_velocity(&e[v], x[v], in[v], V_air);
                for (int i = 0; i < 3; ++i) om[i] = x[v][HS_P + i];
            }
            for (int i = 0; i < 3; ++i) {
                bw.air[(size_t)i * L + (size_t)v] = V_air[i];
                bw.air[(size_t)(3 + i) * L + (size_t)v] = om[i];
            }
        }
    if (tr_on) block_tail_rotors(m, kernel, bwp, nv, x, status, done, tr_status);
    /* the fuselages, all of the block's together */
    if (fus_on) {
        const double r_fus[3] = {m->p.x_fus, m->p.y_fus, m->p.z_fus};
        hs_fuselage_lanes(kernel, &m->fus, 0.5 * m->p.rho * m->p.S_ref_fus, m->p.L_ref_fus, r_fus,
                          nv, bw.air, bw.air + 3 * L, L, bw.fus_out);
    }
    /* the rest of each system: each vehicle's loads and the inputs of its
     * body's share (lane l of bw.cbi; zeros for a vehicle that stops: finite,
     * unused) */
    for (int v = 0; v < nv; ++v) {
        if (slot[v] < 0) continue;
        const int l = slot[v];
        if (status[v] == HS_OK) {
            hs_rotor_system_t sy = {0, 0, S->A + l, S->b + l, HS_LANE_VEHICLES, bw.cbi + l,
                                    HS_LANE_VEHICLES};
            int st = eval_finish(m, x[v], in[v], xdot[v], NULL, &e[v], &sy,
                                 tr_on ? &bw.tro[v] : NULL, tr_on ? tr_status[v] : HS_OK,
                                 fus_on ? bw.fus_out + v : NULL,
                                 (tr_on || fus_on) ? bw.air + v : NULL, HS_LANE_VEHICLES);
            if (st == HS_ENONFINITE) st = HS_EDIVERGED;
            status[v] = st;
        }
        if (status[v] != HS_OK)
            for (int r = 0; r < HS_CBI_N; ++r) bw.cbi[(size_t)r * HS_LANE_VEHICLES + (size_t)l] = 0.0;
    }
    {   /* the bodies' shares, all of them together (after the blades') */
        hs_cbody_lanes_t cy;
        hs_main_rotor_cbody(m, e[first_on].w.env.r_H, &cy);
        cy.na = na;
        cy.in = bw.cbi;
        cy.ldi = HS_LANE_VEHICLES;
        cy.kin = bw.rows + (size_t)(HS_BL_KIN + 9) * HS_FL_LANES_CAP;   /* P0, then P1 */
        cy.ld = HS_FL_LANES_CAP;
        cy.kst = (size_t)na;
        cy.A = S->A;
        cy.z = S->b;
        cy.sA = HS_LANE_VEHICLES;
        hs_cbody_lanes_eval(kernel, 0, &cy);
    }
    for (int v = 0; v < nv; ++v) {
        if (slot[v] < 0) continue;
        const int l = slot[v];
        if (status[v] != HS_OK) {   /* lane l: the identity, regular and finite, result unused */
            for (int i = 0; i < nz * nz; ++i)
                S->A[(size_t)i * HS_LANE_VEHICLES + l] = (i % (nz + 1) == 0) ? 1.0 : 0.0;
            for (int i = 0; i < nz; ++i) S->b[(size_t)i * HS_LANE_VEHICLES + l] = 0.0;
        }
    }
    S->n = nz;   /* one model: the same size and border for every vehicle */
    S->n0 = 7;
    S->nl = na;
    hs_lu_lanes_solve(kernel, S);
    for (int v = 0; v < nv; ++v) {
        if (slot[v] < 0 || status[v] != HS_OK) continue;
        const int l = slot[v];
        if (S->status[l] != HS_OK) {
            status[v] = S->status[l];
            continue;
        }
        hs_main_rotor_apply(m, &e[v].w, S->b + l, HS_LANE_VEHICLES, xdot[v]);
    }
    /* the derivatives checked in a loop of their own: read back right after
     * they are stored, their (vector) loads would wait for the stores */
    for (int v = 0; v < nv; ++v)
        if (slot[v] >= 0 && status[v] == HS_OK && !hs_finite_lanes(kernel, xdot[v], m->d.nx))
            status[v] = HS_EDIVERGED;
#undef bw
}

int hs_derivative(const hs_model_t *m, double t, const double *x,
                  const hs_input_t *in, double *xdot)
{
    return hs_model_evaluate(m, t, x, in, xdot, NULL);
}

int hs_loads(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
             hs_loads_t *out)
{
    if (out == NULL) return HS_EINVAL;
    double xdot[HS_NX_MAX];
    return hs_model_evaluate(m, t, x, in, xdot, out);
}

int hs_blade_kinematics(const hs_model_t *m, const double *x, const hs_input_t *in, int k,
                        hs_blade_kin_t *out)
{
    if (m == NULL || x == NULL || in == NULL || out == NULL) return HS_EINVAL;
    if (k < 0 || k >= m->p.N_b) return HS_EINVAL;
    if (!hs_all_finite(x, m->d.nx) || !hs_input_finite(in)) return HS_ENONFINITE;
    double pos[HS_NU], xd[HS_NU];
    int sat[HS_NU];
    hs_actuators(&m->p, (m->opt.components & HS_COMP_ACTUATORS) != 0, x, in->controls, pos, xd, sat);
    hs_main_rotor_kinematics(m, x, in, pos, k, out);
    const double *v[] = {out->T_bl, out->P0, out->P1, out->Pd0, out->Pd1, out->V0, out->V1,
                         out->dbeta1, out->dzeta0, out->dzeta1};
    if (!hs_all_finite(out->T_bl, 9)) return HS_EDIVERGED;
    for (size_t i = 1; i < sizeof v / sizeof v[0]; ++i)
        if (!hs_all_finite(v[i], 3)) return HS_EDIVERGED;
    const double s[] = {out->psi, out->theta, out->beta, out->zeta, out->beta_dot, out->zeta_dot};
    if (!hs_all_finite(s, 6)) return HS_EDIVERGED;
    return HS_OK;
}
