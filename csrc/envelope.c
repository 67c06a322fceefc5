/*
 * envelope.c - the region of states in which the model is valid (its
 * envelope), checked by the integrator after every RK4 step and at the RK4
 * stage states, so that a run that leaves it stops with a status naming the
 * state instead of going on until something overflows.
 *
 * Default limits (judgments; each can be switched off with +-INFINITY):
 *  - rotor speed 0.2 .. 1.5 Omega_nom.  The fixed step is 1/24 revolution
 *    at Omega_nom; at 1.5 Omega_nom it is 1/16 revolution, the coarsest at
 *    which the flap-lag dynamics (natural frequency about Omega) stay well
 *    resolved by RK4.  Below 0.2 Omega_nom the blades carry less than 4 %
 *    of their nominal centrifugal stiffening, the hub spring alone holds
 *    them, and the Reynolds number leaves the airfoil table's range: the
 *    rotor model no longer represents a flying rotor (an unrecoverable
 *    spin-down).  The T-REX's trimmed autorotation sits near 0.9 Omega_nom.
 *  - flap and lag |beta|, |zeta| <= 30 deg: the T-REX trims with less than
 *    3 deg of flap and 1 deg of lag up to mu = 0.23 (30 m/s); 30 deg needs a
 *    hub moment about 10 times the largest the rotor thrust gives, beyond
 *    the hub's mechanical stops, and puts the blade far from the disk plane
 *    of the inflow model (Eq. 62).
 *  - advance ratio mu <= 0.5: twice the T-REX's top speed (mu = 0.23 at
 *    30 m/s); the Pitt-Peters inflow (Eqs. 62-65) and the paper's
 *    comparisons are for mu below about 0.3, and beyond 0.5 reversed flow
 *    covers a large part of the retreating blade.
 *  - pitch attitude |theta| <= 85 deg: the Euler-angle kinematics (Eq. 4)
 *    amplify the body rates by 1 / cos(theta) = 11.5 at 85 deg and are
 *    singular at 90 deg.
 *  - CG height above the ground >= 0 m (ground contact on): with the CG at
 *    the ground plane the skids (0.25 m below the CG) have sunk 0.25 m into
 *    the ground, 65 times the static deflection: the contact model is void.
 *  - crash: a touching skid end sinking faster than params.crash_speed
 *    (ground contact on) is a crash (HS_ECRASHED).
 */
#include "helisim.h"
#include "envelope.h"
#include "model.h"
#include "frames.h"
#include "ground.h"
#include "lanes.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

void hs_envelope_default(hs_envelope_t *e)
{
    e->Omega_min = 0.2;
    e->Omega_max = 1.5;
    e->beta_max = 30.0 * DEG;
    e->zeta_max = 30.0 * DEG;
    e->mu_max = 0.5;
    e->theta_max = 85.0 * DEG;
    e->h_min = 0.0;
    e->crash = 1;
}

#define F(field, unit, doc, kind) {#field, unit, "envelope", doc, kind, offsetof(hs_envelope_t, field)}
static const hs_param_info_t FIELDS[] = {
    F(Omega_min, "-", "lowest rotor speed as a fraction of Omega_nom (default 0.2; -inf: off)",
      HS_PARAM_DOUBLE),
    F(Omega_max, "-", "highest rotor speed as a fraction of Omega_nom (default 1.5; inf: off)",
      HS_PARAM_DOUBLE),
    F(beta_max, "rad", "largest |flap angle| of any blade (default 30 deg; inf: off)", HS_PARAM_DOUBLE),
    F(zeta_max, "rad", "largest |lag angle| of any blade (default 30 deg; inf: off)", HS_PARAM_DOUBLE),
    F(mu_max, "-", "largest advance ratio (default 0.5; inf: off)", HS_PARAM_DOUBLE),
    F(theta_max, "rad", "largest |pitch attitude| (default 85 deg; inf: off)", HS_PARAM_DOUBLE),
    F(h_min, "m", "lowest CG height above the ground, ground contact on (default 0; -inf: off)",
      HS_PARAM_DOUBLE),
    F(crash, "-", "1: a touchdown faster than params.crash_speed is a crash (default 1; 0: off)",
      HS_PARAM_INT),
};
#undef F
#define NFIELDS ((int)(sizeof FIELDS / sizeof FIELDS[0]))

int hs_envelope_field_count(void) { return NFIELDS; }

const hs_param_info_t *hs_envelope_field_info(int i)
{
    if (i < 0 || i >= NFIELDS) return NULL;
    return &FIELDS[i];
}

int hs_envelope_validate(const hs_envelope_t *e, char *msg, size_t n)
{
    if (msg != NULL && n > 0) msg[0] = '\0';
    if (e == NULL) return HS_EINVAL;
    const char *bad = NULL, *rule = NULL;
    double v = 0.0;
    const struct { const char *name; double v; } pos[] = {
        {"beta_max", e->beta_max}, {"zeta_max", e->zeta_max},
        {"mu_max", e->mu_max}, {"theta_max", e->theta_max},
    };
    if (isnan(e->Omega_min) || isnan(e->Omega_max)) {
        bad = isnan(e->Omega_min) ? "Omega_min" : "Omega_max";
        v = NAN;
        rule = "must not be NaN";
    } else if (!(e->Omega_min < e->Omega_max)) {
        if (msg != NULL && n > 0)
            snprintf(msg, n, "envelope 'Omega_min' (%g) must be below 'Omega_max' (%g)", e->Omega_min,
                     e->Omega_max);
        return HS_EPARAM;
    }
    for (size_t k = 0; bad == NULL && k < sizeof pos / sizeof pos[0]; ++k)
        if (!(pos[k].v > 0.0)) {
            bad = pos[k].name;
            v = pos[k].v;
            rule = "must be > 0 (inf: off)";
        }
    if (bad == NULL && !(e->h_min < INFINITY)) {
        bad = "h_min";
        v = e->h_min;
        rule = "must be below +inf (-inf: off)";
    }
    if (bad == NULL && e->crash != 0 && e->crash != 1) {
        bad = "crash";
        v = e->crash;
        rule = "must be 0 or 1";
    }
    if (bad == NULL) return HS_OK;
    if (msg != NULL && n > 0) snprintf(msg, n, "envelope '%s' %s (got %g)", bad, rule, v);
    return HS_EPARAM;
}

static int violation(hs_violation_t *v, int status, int which, double value, double limit)
{
    if (v != NULL) {
        v->status = status;
        v->which = which;
        v->value = value;
        v->limit = limit;
        v->stage = 0;
    }
    return status;
}

int hs_envelope_check_states(const hs_model_t *m, const double *x, hs_violation_t *v)
{
    const hs_envelope_t *e = &m->opt.envelope;
    const unsigned comp = m->opt.components;
    const int nx = m->d.nx;
    if (!hs_finite_lanes(m->be_kernel, x, nx))   /* the first non-finite entry named */
        for (int i = 0; i < nx; ++i)
            if (!isfinite(x[i])) return violation(v, HS_ENONFINITE, i, x[i], 0.0);
    if (comp & HS_COMP_ROTOR_AERO) {
        const double Om = x[HS_OMEGA], Onom = m->p.Omega_nom;
        if (Om < e->Omega_min * Onom) return violation(v, HS_EENVELOPE, HS_OMEGA, Om, e->Omega_min * Onom);
        if (Om > e->Omega_max * Onom) return violation(v, HS_EENVELOPE, HS_OMEGA, Om, e->Omega_max * Onom);
    }
    if (fabs(x[HS_THETA]) > e->theta_max)
        return violation(v, HS_EENVELOPE, HS_THETA, x[HS_THETA], copysign(e->theta_max, x[HS_THETA]));
    if (comp & HS_COMP_ROTOR_DYNAMICS) {
        for (int k = 0; k < m->p.N_b; ++k) {
            const int ib = HS_X_BLADE0 + HS_BL_NSTATE * k;
            const double b = x[ib + HS_BL_BETA], z = x[ib + HS_BL_ZETA];
            if (fabs(b) > e->beta_max)
                return violation(v, HS_EENVELOPE, ib + HS_BL_BETA, b, copysign(e->beta_max, b));
            if (fabs(z) > e->zeta_max)
                return violation(v, HS_EENVELOPE, ib + HS_BL_ZETA, z, copysign(e->zeta_max, z));
        }
    }
    if ((comp & HS_COMP_GROUND_CONTACT) && -x[HS_X_Z] < e->h_min)
        return violation(v, HS_EENVELOPE, HS_X_Z, -x[HS_X_Z], e->h_min);
    return violation(v, HS_OK, HS_ENV_NONE, 0.0, 0.0);
}

int hs_envelope_check(const hs_model_t *m, const double *x, const hs_input_t *in,
                      hs_violation_t *v)
{
    if (m == NULL || x == NULL) return violation(v, HS_EINVAL, HS_ENV_NONE, 0.0, 0.0);
    int st = hs_envelope_check_states(m, x, v);
    if (st != HS_OK) return st;
    const hs_envelope_t *e = &m->opt.envelope;
    const unsigned comp = m->opt.components;
    const hs_params_t *p = &m->p;
    const double ORv = fabs(x[HS_OMEGA]) * p->R_rot;
    if ((comp & HS_COMP_ROTOR_AERO) && e->mu_max < INFINITY && ORv > 0.0) {
        /* hub velocity relative to the air in body axes, as the rotor sees it
         * (main_rotor.c): V + omega x r_H - T_ob^T wind */
        double T[9], wb[3] = {0.0, 0.0, 0.0}, wxr[3];
        if (in != NULL && (in->wind_E[0] != 0.0 || in->wind_E[1] != 0.0 || in->wind_E[2] != 0.0)) {
            if (!isfinite(in->wind_E[0]) || !isfinite(in->wind_E[1]) || !isfinite(in->wind_E[2]))
                return violation(v, HS_ENONFINITE, HS_ENV_MU, NAN, e->mu_max);
            hs_T_ob(x[HS_PHI], x[HS_THETA], x[HS_PSI], T);
            hs_mat3T_vec(T, in->wind_E, wb);
        }
        const double omega[3] = {x[HS_P], x[HS_Q], x[HS_R]}, rH[3] = {p->x_H, p->y_H, p->z_H};
        hs_cross(omega, rH, wxr);
        const double vx = x[HS_U] + wxr[0] - wb[0], vy = x[HS_V] + wxr[1] - wb[1];
        const double mu = sqrt(vx * vx + vy * vy) / ORv;
        if (mu > e->mu_max) return violation(v, HS_EENVELOPE, HS_ENV_MU, mu, e->mu_max);
    }
    if ((comp & HS_COMP_GROUND_CONTACT) && e->crash) {
        hs_ground_out_t g;
        st = hs_ground_contact(&m->ground, x, 0.0, &g);
        if (st != HS_OK) return violation(v, st, HS_ENV_SINK_RATE, NAN, p->crash_speed);
        if (g.crash) return violation(v, HS_ECRASHED, HS_ENV_SINK_RATE, g.max_sink_rate, p->crash_speed);
    }
    return HS_OK;
}
