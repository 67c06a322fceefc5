/*
 * trim.c - periodic averaging and Newton trim (paper Section 7.1).
 *
 * A trim is a flight condition whose revolution-averaged accelerations vanish
 * (paper: the inertial linear accelerations dV_N/dt, dV_E/dt, dV_Z/dt and the
 * angular accelerations dp/dt, dq/dt, dr/dt; in autorotation also dOmega/dt).
 * With body rates (a steady turn) the body-axis accelerations du/dt, dv/dt,
 * dw/dt vanish instead: the inertial acceleration is then the centripetal
 * omega x V, not zero.
 * The unknowns are the four controls and the roll and pitch angles, plus the
 * rotor speed in autorotation; the inertial velocity, the body rates, the
 * heading and the altitude are given.
 *
 * The periodic states (blade flap and lag, inflow) are handled as the paper
 * does, by time-marching: the body is held at the candidate condition (its
 * velocities, attitude, rates and the rotor speed are frozen) while the rotor
 * and inflow states are integrated with RK4 at the model's default step for
 * a number of revolutions; the accelerations of the free vehicle are then
 * averaged over one more revolution (24 steps: the rectangle rule is exact
 * for the periodic response up to the 23rd harmonic).
 *
 * Newton iteration on the averaged residual: forward-difference Jacobian
 * (each column re-settles the rotor from the base point's periodic state;
 * the columns run concurrently on a batch's thread pool, hs_batch_map),
 * kept from point to point by Broyden's rank-one update while each step at
 * least halves the residual (forward differences again at the point where a
 * step does less, or where the updated Jacobian's step fails), LAPACKE solve, a step limited to a few degrees, backtracking when the
 * residual grows, Levenberg-Marquardt steps when the backtracked Newton
 * direction still fails, controls clipped to the actuator limits.
 */
#include "helisim.h"
#include "model.h"
#include "frames.h"
#include "integrate.h"
#include "lanes.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* Derivative with the body held: rigid-body states frozen; and the rotor
 * speed and shaft power frozen when hold_omega. */
static int held_derivative(const hs_model_t *m, const double *x, const hs_input_t *in,
                           int hold_omega, double *xdot)
{
    int st = hs_derivative(m, 0.0, x, in, xdot);
    if (st != HS_OK) return st;
    for (int i = HS_X_N; i <= HS_R; ++i) xdot[i] = 0.0;
    if (hold_omega) {
        xdot[HS_OMEGA] = 0.0;
        xdot[HS_P_SHAFT] = 0.0;
    }
    return HS_OK;
}

/* n RK4 steps with the body held; x is finite on entry (checked by the
 * caller), so any non-finite value on the way is a divergence. */
static int held_rk4(const hs_model_t *m, double *x, const hs_input_t *in, int hold_omega,
                    double dt, int n)
{
    const int nx = m->d.nx;
    double k1[HS_NX_MAX], k2[HS_NX_MAX], k3[HS_NX_MAX], k4[HS_NX_MAX], xt[HS_NX_MAX];
    for (int s = 0; s < n; ++s) {
        int st = held_derivative(m, x, in, hold_omega, k1);
        if (st == HS_OK) {
            for (int i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * dt * k1[i];
            st = held_derivative(m, xt, in, hold_omega, k2);
        }
        if (st == HS_OK) {
            for (int i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * dt * k2[i];
            st = held_derivative(m, xt, in, hold_omega, k3);
        }
        if (st == HS_OK) {
            for (int i = 0; i < nx; ++i) xt[i] = x[i] + dt * k3[i];
            st = held_derivative(m, xt, in, hold_omega, k4);
        }
        if (st == HS_ENONFINITE) return HS_EDIVERGED;
        if (st != HS_OK) return st;
        for (int i = 0; i < nx; ++i) {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            if (!isfinite(x[i])) return HS_EDIVERGED;
        }
    }
    return HS_OK;
}

static int finite_n(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* One of the 24 samples of the averaged revolution added to avg. */
static void average_add(hs_average_t *avg, int nx, const double *xd, const hs_loads_t *L)
{
    for (int i = 0; i < nx; ++i) avg->xdot[i] += xd[i] / 24.0;
    avg->power += L->power / 24.0;
    avg->thrust += L->thrust / 24.0;
    avg->torque += L->torque / 24.0;
    avg->power_TR += L->power_TR / 24.0;
    for (int i = 0; i < 3; ++i) {
        avg->F_MR[i] += L->F_MR[i] / 24.0;
        avg->M_MR[i] += L->M_MR[i] / 24.0;
        avg->lambda[i] += L->lambda[i] / 24.0;
    }
    avg->beta_0 += L->beta_0 / 24.0;
    avg->beta_1c += L->beta_1c / 24.0;
    avg->beta_1s += L->beta_1s / 24.0;
}

static int average_finite(const hs_average_t *avg, int nx)
{
    return finite_n(avg->xdot, nx) && isfinite(avg->power) && isfinite(avg->thrust)
        && isfinite(avg->torque) && isfinite(avg->power_TR) && finite_n(avg->F_MR, 3)
        && finite_n(avg->M_MR, 3) && finite_n(avg->lambda, 3) && isfinite(avg->beta_0)
        && isfinite(avg->beta_1c) && isfinite(avg->beta_1s);
}

/* hs_periodic_average with a 64-bit revolution count (trim settles for
 * 3 settle_revs revolutions, which overflows an int near INT_MAX / 3). */
static int periodic_average(const hs_model_t *m, double *x, const hs_input_t *in, int64_t settle_revs,
                            int hold_omega, hs_interrupt_fn interrupt, void *ctx, hs_average_t *avg)
{
    if (m == NULL || x == NULL || in == NULL || avg == NULL || settle_revs < 0) return HS_EINVAL;
    if (!(m->opt.components & HS_COMP_RIGID_BODY)) return HS_EINVAL;
    const int nx = m->d.nx;
    if (!finite_n(x, nx) || !finite_n(in->controls, HS_NU) || !finite_n(in->wind_E, 3)
        || !finite_n(in->force_b, 3) || !finite_n(in->moment_b, 3))
        return HS_ENONFINITE;
    const double Om = x[HS_OMEGA];
    if (!(Om > 0.0)) return HS_EINVAL;
    /* one revolution at the current rotor speed in 24 steps, revolution by
     * revolution so that the caller can interrupt between them */
    const double dt = 2.0 * PI / (24.0 * Om);
    int st;
    for (int64_t rev = 0; rev < settle_revs; ++rev) {
        if (interrupt != NULL && interrupt(ctx)) return HS_EINTERRUPTED;
        if ((st = held_rk4(m, x, in, hold_omega, dt, 24)) != HS_OK) return st;
    }
    if (interrupt != NULL && interrupt(ctx)) return HS_EINTERRUPTED;
    memset(avg, 0, sizeof *avg);
    memcpy(avg->x_start, x, (size_t)nx * sizeof(double));
    double xd[HS_NX_MAX];
    hs_loads_t L;
    for (int s = 0; s < 24; ++s) {
        st = hs_model_evaluate(m, 0.0, x, in, xd, &L);
        if (st == HS_ENONFINITE) st = HS_EDIVERGED;
        if (st != HS_OK) return st;
        average_add(avg, nx, xd, &L);
        st = held_rk4(m, x, in, hold_omega, dt, 1);
        if (st != HS_OK) return st;
    }
    if (!average_finite(avg, nx)) return HS_EDIVERGED;
    return HS_OK;
}

int hs_periodic_average(const hs_model_t *m, double *x, const hs_input_t *in, int settle_revs,
                        int hold_omega, hs_interrupt_fn interrupt, void *ctx, hs_average_t *avg)
{
    return periodic_average(m, x, in, settle_revs, hold_omega, interrupt, ctx, avg);
}

/* held_rk4 for the vehicles v with status[v] == HS_OK of a block, in lock
 * step, each with its own step dt[v]; the derivatives by hs_derivative_block
 * with the body rows (and the rotor speed and shaft power when hold_omega)
 * zeroed.  Statuses as held_rk4 returns them; a vehicle that fails keeps x as
 * held_rk4 leaves it. */
static void held_rk4_block(const hs_model_t *m, int kernel, hs_block_work_t *work, int nv,
                           double *const *x, const hs_input_t *const *in, int hold_omega,
                           const double *dt, int n, int *status)
{
    const int nx = m->d.nx;
    double k[4][HS_LANE_VEHICLES][HS_NX_MAX], xt[HS_LANE_VEHICLES][HS_NX_MAX];
    const double *xs[HS_LANE_VEHICLES];
    const hs_input_t *ins[HS_LANE_VEHICLES];
    double *ks[HS_LANE_VEHICLES];
    int id[HS_LANE_VEHICLES], ds[HS_LANE_VEHICLES];
    static const double c_stage[3] = {0.5, 0.5, 1.0};   /* x + c dt k for stages 2..4 */
    for (int s = 0; s < n; ++s) {
        for (int stage = 0; stage < 4; ++stage) {
            int nb = 0;
            for (int v = 0; v < nv; ++v) {
                if (status[v] != HS_OK) continue;
                if (stage == 0) {
                    xs[nb] = x[v];
                } else {
                    const double h = c_stage[stage - 1] * dt[v], *kp = k[stage - 1][v];
                    for (int i = 0; i < nx; ++i) xt[v][i] = x[v][i] + h * kp[i];
                    xs[nb] = xt[v];
                }
                ins[nb] = in[v];
                ks[nb] = k[stage][v];
                id[nb++] = v;
            }
            if (nb == 0) return;
            hs_derivative_block(m, kernel, work, nb, xs, ins, ks, 0, ds);
            for (int b = 0; b < nb; ++b) {
                const int v = id[b];
                if (ds[b] != HS_OK) {
                    status[v] = ds[b] == HS_ENONFINITE ? HS_EDIVERGED : ds[b];
                    continue;
                }
                for (int i = HS_X_N; i <= HS_R; ++i) ks[b][i] = 0.0;   /* the body held */
                if (hold_omega) {
                    ks[b][HS_OMEGA] = 0.0;
                    ks[b][HS_P_SHAFT] = 0.0;
                }
            }
        }
        for (int v = 0; v < nv; ++v) {
            if (status[v] != HS_OK) continue;
            for (int i = 0; i < nx; ++i) {
                x[v][i] += dt[v] / 6.0 * (k[0][v][i] + 2.0 * k[1][v][i] + 2.0 * k[2][v][i] + k[3][v][i]);
                if (!isfinite(x[v][i])) {
                    status[v] = HS_EDIVERGED;
                    break;
                }
            }
        }
    }
}

void hs_periodic_average_block(const hs_model_t *m, int kernel, hs_block_work_t *work, int nv,
                               double *const *x, const hs_input_t *const *in, int settle_revs,
                               int hold_omega, hs_average_t *const *avg, int *status)
{
    const int nx = m->d.nx;
    double dt[HS_LANE_VEHICLES];
    for (int v = 0; v < nv; ++v) {   /* the checks of periodic_average */
        const hs_input_t *iv = in[v];
        dt[v] = 0.0;
        if (settle_revs < 0 || !(m->opt.components & HS_COMP_RIGID_BODY)) status[v] = HS_EINVAL;
        else if (!finite_n(x[v], nx) || !finite_n(iv->controls, HS_NU) || !finite_n(iv->wind_E, 3)
                 || !finite_n(iv->force_b, 3) || !finite_n(iv->moment_b, 3))
            status[v] = HS_ENONFINITE;
        else if (!(x[v][HS_OMEGA] > 0.0)) status[v] = HS_EINVAL;
        else {
            status[v] = HS_OK;
            dt[v] = 2.0 * PI / (24.0 * x[v][HS_OMEGA]);
        }
    }
    for (int rev = 0; rev < settle_revs; ++rev)
        held_rk4_block(m, kernel, work, nv, x, in, hold_omega, dt, 24, status);
    for (int v = 0; v < nv; ++v)
        if (status[v] == HS_OK) {
            memset(avg[v], 0, sizeof *avg[v]);
            memcpy(avg[v]->x_start, x[v], (size_t)nx * sizeof(double));
        }
    for (int s = 0; s < 24; ++s) {
        for (int v = 0; v < nv; ++v) {
            if (status[v] != HS_OK) continue;
            double xd[HS_NX_MAX];
            hs_loads_t L;
            int st = hs_model_evaluate(m, 0.0, x[v], in[v], xd, &L);
            if (st != HS_OK) {
                status[v] = st == HS_ENONFINITE ? HS_EDIVERGED : st;
                continue;
            }
            average_add(avg[v], nx, xd, &L);
        }
        held_rk4_block(m, kernel, work, nv, x, in, hold_omega, dt, 1, status);
    }
    for (int v = 0; v < nv; ++v)
        if (status[v] == HS_OK && !average_finite(avg[v], nx)) status[v] = HS_EDIVERGED;
}

/* ------------------------------------------------------------------- trim */
typedef struct trim_ctx {
    const hs_model_t *m;
    const hs_trim_spec_t *spec;
    int n;                    /* unknowns: 6, or 7 in autorotation */
    double lo[7], hi[7];      /* bounds of the unknowns */
} trim_ctx_t;

/* The state and input of unknowns z, with the periodic states of x_warm. */
static void build(const trim_ctx_t *c, const double *z, const double *x_warm, double *x,
                  hs_input_t *in)
{
    const hs_model_t *m = c->m;
    const hs_trim_spec_t *s = c->spec;
    memcpy(x, x_warm, (size_t)m->d.nx * sizeof(double));
    memset(in, 0, sizeof *in);
    for (int i = 0; i < 4; ++i) in->controls[i] = z[i];
    for (int i = 0; i < 3; ++i) in->wind_E[i] = s->wind_E[i];
    in->engine_failed = s->autorotation ? 1 : 0;
    const double phi = z[4], theta = z[5], psi = s->psi;
    double T[9], vb[3];
    hs_T_ob(phi, theta, psi, T);
    hs_mat3T_vec(T, s->V_ned, vb);
    x[HS_X_N] = 0.0;
    x[HS_X_E] = 0.0;
    x[HS_X_Z] = -s->altitude;
    x[HS_U] = vb[0];
    x[HS_V] = vb[1];
    x[HS_W] = vb[2];
    x[HS_PHI] = phi;
    x[HS_THETA] = theta;
    x[HS_PSI] = psi;
    x[HS_P] = s->pqr[0];
    x[HS_Q] = s->pqr[1];
    x[HS_R] = s->pqr[2];
    x[HS_OMEGA] = c->n == 7 ? z[6] : m->p.Omega_nom;
    if (s->autorotation) x[HS_P_SHAFT] = 0.0;
    for (int i = 0; i < 4; ++i) x[HS_ACT_THETA_0 + i] = z[i];   /* servos at rest */
}

/* Averaged residual at z; x_warm is updated to the settled periodic state. */
static int residual(const trim_ctx_t *c, const double *z, double *x_warm, int64_t revs, double *r,
                    hs_average_t *avg, int poll)
{
    const hs_model_t *m = c->m;
    double x[HS_NX_MAX];
    hs_input_t in;
    build(c, z, x_warm, x, &in);
    /* the interrupt is polled on the caller's thread only (poll = 0 on the pool's workers) */
    int st = periodic_average(m, x, &in, revs, 1, poll ? c->spec->interrupt : NULL,
                              c->spec->interrupt_ctx, avg);
    if (st != HS_OK) return st;
    memcpy(x_warm, avg->x_start, (size_t)m->d.nx * sizeof(double));
    /* Steady flight, straight or turning: the body-axis velocity is constant,
     * dV_b/dt = 0 (expressed in F_o for scaling).  In straight flight this is
     * the paper's dV_N/dt = dV_E/dt = dV_Z/dt = 0; in a turn at body rates
     * omega the inertial acceleration is the centripetal omega x V_b, which
     * the trim must not cancel. */
    double T[9], a[3], ao[3];
    hs_T_ob(z[4], z[5], c->spec->psi, T);
    for (int i = 0; i < 3; ++i) a[i] = avg->xdot[HS_U + i];
    hs_mat3_vec(T, a, ao);
    for (int i = 0; i < 3; ++i) {
        r[i] = ao[i];
        r[3 + i] = avg->xdot[HS_P + i];
    }
    if (c->n == 7) {
        /* rotor acceleration with no shaft power (Eq. 73), the driven tail rotor's
         * power included when params.tail_rotor_drive */
        const double J = m->p.N_b * m->d.I_b + m->p.I_hub;
        const double P = avg->power + (m->p.tail_rotor_drive ? avg->power_TR : 0.0);
        r[6] = -P / (J * avg->x_start[HS_OMEGA]);
    }
    return HS_OK;
}

/* One forward-difference column of the trim Jacobian; the columns are
 * independent, so hs_trim computes them concurrently on a batch's threads. */
typedef struct jac_job {
    const trim_ctx_t *c;
    const double *z, *xw, *r, *h;
    int64_t revs;
    double *J;
    int st[7];
} jac_job_t;

static void jac_column(void *ctx, int j)
{
    jac_job_t *jj = ctx;
    const trim_ctx_t *c = jj->c;
    double zj[7], rj[7], xj[HS_NX_MAX];
    memcpy(zj, jj->z, sizeof zj);
    memcpy(xj, jj->xw, sizeof xj);
    zj[j] += jj->h[j];
    hs_average_t aj;
    jj->st[j] = residual(c, zj, xj, jj->revs, rj, &aj, 0);
    if (jj->st[j] != HS_OK) return;
    /* the base point re-settled for as long, so that the settling error cancels */
    for (int i = 0; i < c->n; ++i) jj->J[c->n * i + j] = (rj[i] - jj->r[i]) / jj->h[j];
}

static double norm_inf(const double *r, int n)
{
    double v = 0.0;
    for (int i = 0; i < n; ++i) v = fmax(v, fabs(r[i]));
    return v;
}

void hs_trim_spec_default(hs_trim_spec_t *s)
{
    if (s == NULL) return;
    memset(s, 0, sizeof *s);
    s->altitude = 30.0;
    s->settle_revs = 8;
    s->max_iter = 40;
    s->tol = 1e-4;
}

int hs_trim(const hs_model_t *m, const hs_trim_spec_t *spec, hs_trim_result_t *res)
{
    if (m == NULL || spec == NULL || res == NULL) return HS_EINVAL;
    if (!(m->opt.components & HS_COMP_RIGID_BODY)) return HS_EINVAL;
    for (int i = 0; i < 3; ++i)
        if (!isfinite(spec->V_ned[i]) || !isfinite(spec->pqr[i]) || !isfinite(spec->wind_E[i]))
            return HS_ENONFINITE;
    if (!isfinite(spec->psi) || !isfinite(spec->altitude)) return HS_ENONFINITE;
    if (!(spec->tol > 0.0) || !isfinite(spec->tol) || spec->settle_revs < 1 || spec->max_iter < 1)
        return HS_EINVAL;
    if (spec->altitude < 0.0) return HS_EINVAL;   /* the CG below the ground */
    const hs_params_t *p = &m->p;
    trim_ctx_t c;
    c.m = m;
    /* Engine on, the trimmed state is steady at Omega_nom, where a power-limited
     * engine delivers exactly the load (its governor term vanishes), as the
     * governed one does: the trim evaluates such a model governed, so that the
     * engine's reaction torque on the body balances the rotor's (a limited
     * engine's power state would otherwise sit at its starting value and
     * unbalance the yaw moment) */
    hs_model_t m_gov;
    if (!spec->autorotation && m->opt.engine == HS_ENGINE_LIMITED) {
        m_gov = *m;
        m_gov.opt.engine = HS_ENGINE_GOVERNED;
        c.m = &m_gov;
    }
    c.spec = spec;
    c.n = spec->autorotation ? 7 : 6;
    const double lo[7] = {p->theta_0_min, p->theta_1c_min, p->theta_1s_min, p->theta_TR_min,
                          -80.0 * DEG, -80.0 * DEG, 0.3 * p->Omega_nom};
    const double hi[7] = {p->theta_0_max, p->theta_1c_max, p->theta_1s_max, p->theta_TR_max,
                          80.0 * DEG, 80.0 * DEG, 2.0 * p->Omega_nom};
    memcpy(c.lo, lo, sizeof lo);
    memcpy(c.hi, hi, sizeof hi);

    /* initial guess: given, or hover momentum theory for the collective */
    double z[7];
    if (spec->use_guess) {
        if (!finite_n(spec->guess, 7)) return HS_ENONFINITE;
        for (int i = 0; i < 7; ++i) z[i] = spec->guess[i];
        if (!(z[6] > 0.0)) z[6] = p->Omega_nom;
    } else {
        const double A = PI * p->R_rot * p->R_rot, OR = p->Omega_nom * p->R_rot;
        const double CT = p->mass * p->g / (p->rho * A * OR * OR);
        const double a = 5.7;   /* NACA 0015 lift slope near zero alpha [1/rad] */
        const double sigma = m->d.sigma;
        z[0] = spec->autorotation ? 0.0 : 6.0 * CT / (sigma * a) + 1.5 * sqrt(CT / 2.0);
        z[1] = z[2] = 0.0;
        z[3] = spec->autorotation ? 0.0 : 8.0 * DEG;
        z[4] = z[5] = 0.0;
        z[6] = p->Omega_nom;
    }
    for (int i = 0; i < c.n; ++i) z[i] = fmin(fmax(z[i], c.lo[i]), c.hi[i]);

    double xw[HS_NX_MAX];
    const int nx = m->d.nx;
    if (spec->use_x_guess) {
        memcpy(xw, spec->x_guess, (size_t)nx * sizeof(double));
    } else {
        memset(xw, 0, sizeof xw);
        const double A = PI * p->R_rot * p->R_rot, OR = p->Omega_nom * p->R_rot;
        xw[HS_LAMBDA_0] = sqrt(p->mass * p->g / (2.0 * p->rho * A)) / OR;
    }
    for (int i = 0; i < nx; ++i)
        if (!isfinite(xw[i])) return HS_ENONFINITE;

    memset(res, 0, sizeof *res);
    res->n_unknowns = c.n;
    double r[7], rn;
    hs_average_t avg;
    /* first evaluation settles from scratch: more revolutions */
    const int64_t revs = spec->settle_revs;
    int st = residual(&c, z, xw, spec->use_x_guess ? revs : 3 * revs, r, &avg, 1);
    if (st != HS_OK) return st;
    rn = norm_inf(r, c.n);
    int it = 0, ok = 0;
    const int64_t fd_revs = revs > 3 ? revs / 2 : 2;
    hs_batch_t *pool = NULL;   /* threads for the Jacobian columns */
    if ((st = hs_batch_create(m, c.n, 0, &pool)) != HS_OK) return st;
    double J[49], Jt[49];
    int fresh = 0;     /* J: 0 none, 1 forward differences at z, 2 Broyden-updated */
    for (; it < spec->max_iter; ++it) {
        if (rn < spec->tol) {
            ok = 1;
            break;
        }
        if (fresh == 0) {
            /* Jacobian by forward differences, the columns on the pool's threads */
            const double h[7] = {1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-2};
            jac_job_t jj = {&c, z, xw, r, h, fd_revs, J, {0}};
            hs_batch_map(pool, c.n, jac_column, &jj);
            /* the columns ran on worker threads, unpolled: poll once they are done */
            if (spec->interrupt != NULL && spec->interrupt(spec->interrupt_ctx)) {
                hs_batch_free(pool);
                return HS_EINTERRUPTED;
            }
            for (int j = 0; j < c.n; ++j)
                if (jj.st[j] != HS_OK) {
                    hs_batch_free(pool);
                    return jj.st[j];
                }
            fresh = 1;
        }
        memcpy(Jt, J, sizeof J);
        double dz[7];
        for (int i = 0; i < c.n; ++i) dz[i] = -r[i];
        st = hs_linalg_solve(c.n, 1, Jt, dz);
        if (st != HS_OK) break;   /* singular Jacobian: report the best point */
        /* limit the step: 3 deg on controls and attitude, 10 rad/s on the rotor speed */
        double scale = 1.0;
        for (int i = 0; i < c.n; ++i) {
            const double lim = i < 6 ? 3.0 * DEG : 10.0;
            if (fabs(dz[i]) * scale > lim) scale = lim / fabs(dz[i]);
        }
        /* backtracking line search on the residual */
        double zn[7], rnew[7], xn[HS_NX_MAX], rnn = INFINITY;
        hs_average_t an;
        for (int ls = 0; ls < 6; ++ls) {
            for (int i = 0; i < c.n; ++i) zn[i] = fmin(fmax(z[i] + scale * dz[i], c.lo[i]), c.hi[i]);
            memcpy(xn, xw, sizeof xn);
            st = residual(&c, zn, xn, revs, rnew, &an, 1);
            if (st == HS_EINTERRUPTED) {
                hs_batch_free(pool);
                return st;
            }
            if (st == HS_OK) {
                rnn = norm_inf(rnew, c.n);
                if (rnn < rn) break;
            }
            scale *= 0.5;
        }
        if (!(rnn < rn) && fresh == 2) {
            fresh = 0;     /* the updated Jacobian failed: differences at this point */
            continue;
        }
        if (!(rnn < rn)) {
            /* Newton direction failed: Levenberg-Marquardt steps, (J'J + mu I) dz = -J'r,
             * with mu growing from 1e-3 to 10 times the mean diagonal of J'J */
            double JtJ[49], g[7], tr = 0.0;
            for (int i = 0; i < c.n; ++i) {
                g[i] = 0.0;
                for (int k = 0; k < c.n; ++k) g[i] += J[c.n * k + i] * r[k];
                for (int j = 0; j < c.n; ++j) {
                    double s = 0.0;
                    for (int k = 0; k < c.n; ++k) s += J[c.n * k + i] * J[c.n * k + j];
                    JtJ[c.n * i + j] = s;
                }
                tr += JtJ[c.n * i + i];
            }
            for (double mu = 1e-3; mu <= 10.0 && !(rnn < rn); mu *= 10.0) {
                double Am[49], d[7];
                memcpy(Am, JtJ, sizeof Am);
                for (int i = 0; i < c.n; ++i) {
                    Am[c.n * i + i] += mu * tr / c.n;
                    d[i] = -g[i];
                }
                if (hs_linalg_solve(c.n, 1, Am, d) != HS_OK) continue;
                double sc = 1.0;
                for (int i = 0; i < c.n; ++i) {
                    const double lim = i < 6 ? 3.0 * DEG : 10.0;
                    if (fabs(d[i]) * sc > lim) sc = lim / fabs(d[i]);
                }
                for (int i = 0; i < c.n; ++i) zn[i] = fmin(fmax(z[i] + sc * d[i], c.lo[i]), c.hi[i]);
                memcpy(xn, xw, sizeof xn);
                st = residual(&c, zn, xn, revs, rnew, &an, 1);
                if (st == HS_EINTERRUPTED) {
                    hs_batch_free(pool);
                    return st;
                }
                if (st == HS_OK) rnn = norm_inf(rnew, c.n);
            }
        }
        if (!(rnn < rn)) break;   /* no decrease: stuck (bounds or noise) */
        /* Broyden's update of J with the step taken, s = zn - z, y = r(zn) - r(z):
         * J += (y - J s) s' / (s's).  A step that cut the residual by less than
         * half asks for forward differences at the next point. */
        {
            double sv[7], ss = 0.0;
            for (int i = 0; i < c.n; ++i) {
                sv[i] = zn[i] - z[i];
                ss += sv[i] * sv[i];
            }
            if (ss > 0.0 && rnn <= 0.5 * rn) {
                for (int i = 0; i < c.n; ++i) {
                    double e = rnew[i] - r[i];
                    for (int j = 0; j < c.n; ++j) e -= J[c.n * i + j] * sv[j];
                    for (int j = 0; j < c.n; ++j) J[c.n * i + j] += e * sv[j] / ss;
                }
                fresh = 2;
            } else {
                fresh = 0;
            }
        }
        memcpy(z, zn, sizeof z);
        memcpy(xw, xn, sizeof xw);
        memcpy(r, rnew, sizeof r);
        avg = an;
        rn = rnn;
    }
    hs_batch_free(pool);
    /* result: the best point */
    for (int i = 0; i < 4; ++i) res->controls[i] = z[i];
    res->phi = z[4];
    res->theta = z[5];
    res->Omega = c.n == 7 ? z[6] : p->Omega_nom;
    memcpy(res->x, avg.x_start, (size_t)nx * sizeof(double));
    /* the shaft delivers the trimmed power (engine on: the main rotor's, and the
     * tail rotor's when it is geared to the main rotor), so that a simulation from
     * the trim with a power-limited governor or an engine failure starts right */
    res->x[HS_P_SHAFT] = spec->autorotation ? 0.0
                       : avg.power + (p->tail_rotor_drive ? avg.power_TR : 0.0);
    /* a power-limited engine holds Omega_nom only while the load is within
     * [0, P_max] (its command is clipped there): beyond, the point found with
     * the governed engine is no equilibrium of the model (the rotor droops, or
     * speeds up when the rotors drive the shaft) */
    res->power_limited = 0;
    if (!spec->autorotation && m->opt.engine == HS_ENGINE_LIMITED) {
        const double P_load = res->x[HS_P_SHAFT];
        res->power_limited = P_load > p->P_max ? 1 : (P_load < 0.0 ? -1 : 0);
        if (res->power_limited != 0) ok = 0;
    }
    for (int i = 0; i < c.n; ++i) res->residual[i] = r[i];
    res->residual_norm = rn;
    res->iterations = it;
    res->power = avg.power;
    res->thrust = avg.thrust;
    res->torque = avg.torque;
    res->power_TR = avg.power_TR;
    for (int i = 0; i < 3; ++i) res->lambda[i] = avg.lambda[i];
    res->beta_0 = avg.beta_0;
    res->beta_1c = avg.beta_1c;
    res->beta_1s = avg.beta_1s;
    res->at_limit = 0;
    for (int i = 0; i < c.n; ++i)
        if (z[i] <= c.lo[i] || z[i] >= c.hi[i]) res->at_limit |= 1 << i;
    return ok ? HS_OK : HS_ENOCONV;
}
