/*
 * batch.c - N vehicles on one immutable model, stepped together by a pool of
 * worker threads (see "batched stepping" in helisim.h).
 *
 * Between the binding and the integrator: knows nothing of Python.  With the
 * scalar kernel each vehicle is advanced by hs_step(), so a batch reproduces
 * single-vehicle stepping bit for bit; with a vector kernel (the default
 * from HS_LANE_VEHICLES vehicles up) groups of HS_LANE_VEHICLES running
 * vehicles go through hs_step_block(), the same RK4 with the blade elements,
 * blade-angle sines and cosines, tail-rotor inflows and coupled solves of the
 * group evaluated together (lanes.h), bit for bit what hs_step() gives.
 * A group is made of the running vehicles in index order within a thread's
 * block, and a vehicle's result does not depend on its group (the lanes are
 * independent), so neither the partition nor the frozen neighbours can
 * change any result.  The pool is created once
 * per batch; a call hands every thread one contiguous block of vehicles
 * (block k = vehicles [k n / T, (k+1) n / T)), the calling thread doing block
 * 0, and waits for all blocks.  Vehicles never share data, so the partition
 * cannot change any result.  Nothing is allocated after hs_batch_create().
 */
#define _POSIX_C_SOURCE 200809L

#include "helisim.h"
#include "integrate.h"
#include "lanes.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* One call's arguments, shared read-only by the workers: a step of the
 * vehicles, or fn(ctx, i) for i in [0, count) (hs_batch_map). */
typedef struct batch_job {
    const double *controls, *wind_E, *force_b, *moment_b;
    const int *engine_failed;
    const int *active;   /* NULL: all */
    double dt;
    int nsteps;
    void (*fn)(void *ctx, int i);
    /* or a thread's whole block of items [lo, hi) at once (block k, whose
     * scratch b->work[k] it may use) */
    void (*block_fn)(void *ctx, struct hs_batch *b, int lo, int hi, int k);
    void *ctx;
    int count;       /* items of this call (n for a step) */
} batch_job_t;

typedef struct worker_arg {
    struct hs_batch *b;
    int k;        /* block index, 1..threads-1 */
} worker_arg_t;

struct hs_batch {
    const hs_model_t *m;
    int n, nx, threads;
    int kernel;      /* resolved enum hs_kernel */
    hs_block_work_t **work;   /* (threads) the vector path's scratch, one per block */
    double *x;       /* (n, nx) */
    double *t;       /* (n) */
    int *status;     /* (n) */
    int *which;      /* (n) */
    /* pool */
    pthread_t *tid;  /* threads - 1 workers */
    worker_arg_t *args;  /* one per worker */
    pthread_mutex_t mu;
    pthread_cond_t go, done;
    unsigned long generation;  /* bumped by each call */
    int pending;               /* workers still busy with this generation */
    int quit;
    batch_job_t job;
    int started;               /* workers successfully started */
    pid_t pid;                 /* the process that started them */
};

/* Index of the state entry that explains a failure, or -1 (HS_ENV_NONE): for
 * an envelope status (or a non-finite result) the quantity that the failing
 * step's violation v names (a state index or a negative enum
 * hs_envelope_which code); otherwise the first non-finite entry of the last
 * good state x. */
static int batch_which_state(const hs_model_t *m, const double *x, const hs_violation_t *v,
                             int status)
{
    if ((status == HS_EENVELOPE || status == HS_ECRASHED || status == HS_ENONFINITE)
        && v->status == status)
        return v->which;
    const int nx = hs_model_nx(m);
    for (int i = 0; i < nx; ++i)
        if (!isfinite(x[i])) return i;
    return HS_ENV_NONE;
}

/* The violation of the step from the last good state (x, t) that hs_step
 * stopped at: hs_step does not report it, so that step is made again. */
static void batch_scalar_violation(const hs_model_t *m, const double *x, double t,
                                   const hs_input_t *in, double dt, hs_violation_t *v)
{
    double xn[HS_NX_MAX];
    const double h = dt > 0.0 ? dt : hs_model_derived(m)->dt_default;
    v->status = HS_OK;
    if (hs_envelope_check(m, x, in, v) == HS_OK) hs_rk4_step(m, t, x, in, h, xn, v);
}

/* Vehicle i's inputs of the current job. */
static void batch_input(const batch_job_t *j, int i, hs_input_t *in)
{
    memset(in, 0, sizeof *in);
    for (int c = 0; c < HS_NU; ++c) in->controls[c] = j->controls[(size_t)i * HS_NU + c];
    for (int c = 0; c < 3; ++c) {
        if (j->wind_E) in->wind_E[c] = j->wind_E[(size_t)i * 3 + c];
        if (j->force_b) in->force_b[c] = j->force_b[(size_t)i * 3 + c];
        if (j->moment_b) in->moment_b[c] = j->moment_b[(size_t)i * 3 + c];
    }
    in->engine_failed = j->engine_failed ? (j->engine_failed[i] != 0) : 0;
}

/* Step vehicles [lo, hi) of b with the current job (block k: its scratch). */
static void batch_run_block(hs_batch_t *b, int lo, int hi, int k)
{
    const batch_job_t *j = &b->job;
    const int nx = b->nx;
    if (b->kernel == HS_KERNEL_SCALAR) {
        for (int i = lo; i < hi; ++i) {
            if (b->status[i] != HS_OK) continue;   /* frozen until reset */
            if (j->active != NULL && j->active[i] == 0) continue;
            hs_input_t in;
            batch_input(j, i, &in);
            double *x = b->x + (size_t)i * (size_t)nx;
            const int st = hs_step(b->m, &b->t[i], x, &in, j->dt, j->nsteps);
            if (st != HS_OK) {
                hs_violation_t v;
                b->status[i] = st;
                batch_scalar_violation(b->m, x, b->t[i], &in, j->dt, &v);
                b->which[i] = batch_which_state(b->m, x, &v, st);
            }
        }
        return;
    }
    const double dt = j->dt > 0.0 ? j->dt : hs_model_derived(b->m)->dt_default;
    int i = lo;
    while (i < hi) {
        hs_input_t in[HS_LANE_VEHICLES];
        const hs_input_t *inp[HS_LANE_VEHICLES];
        double *xp[HS_LANE_VEHICLES], *tp[HS_LANE_VEHICLES];
        int id[HS_LANE_VEHICLES], st[HS_LANE_VEHICLES], nv = 0;
        hs_violation_t viol[HS_LANE_VEHICLES];
        for (; i < hi && nv < HS_LANE_VEHICLES; ++i) {
            if (b->status[i] != HS_OK) continue;
            if (j->active != NULL && j->active[i] == 0) continue;
            batch_input(j, i, &in[nv]);
            inp[nv] = &in[nv];
            xp[nv] = b->x + (size_t)i * (size_t)nx;
            tp[nv] = &b->t[i];
            id[nv++] = i;
        }
        if (nv == 0) break;
        hs_step_block(b->m, b->kernel, b->work[k], nv, xp, tp, inp, dt, j->nsteps, st, viol);
        for (int v = 0; v < nv; ++v)
            if (st[v] != HS_OK) {
                b->status[id[v]] = st[v];
                b->which[id[v]] = batch_which_state(b->m, xp[v], &viol[v], st[v]);
            }
    }
}

/* Block k of the current call: items [k count / T, (k+1) count / T). */
static void run_block(hs_batch_t *b, int k)
{
    const int lo = (int)((long long)k * b->job.count / b->threads);
    const int hi = (int)((long long)(k + 1) * b->job.count / b->threads);
    if (b->job.fn != NULL) {
        for (int i = lo; i < hi; ++i) b->job.fn(b->job.ctx, i);
    } else if (b->job.block_fn != NULL) {
        b->job.block_fn(b->job.ctx, b, lo, hi, k);
    } else {
        batch_run_block(b, lo, hi, k);
    }
}

/* Run the current job on every thread (block 0 on the caller's) and wait.
 * In a process forked from the creator the workers do not exist: there the
 * caller runs every block itself (same blocks, same results). */
static void run_job(hs_batch_t *b)
{
    if (b->threads > 1 && getpid() != b->pid) {
        for (int k = 0; k < b->threads; ++k) run_block(b, k);
        return;
    }
    if (b->threads > 1) {
        pthread_mutex_lock(&b->mu);
        b->pending = b->threads - 1;
        ++b->generation;
        pthread_cond_broadcast(&b->go);
        pthread_mutex_unlock(&b->mu);
    }
    run_block(b, 0);
    if (b->threads > 1) {
        pthread_mutex_lock(&b->mu);
        while (b->pending > 0) pthread_cond_wait(&b->done, &b->mu);
        pthread_mutex_unlock(&b->mu);
    }
}

static void *batch_worker(void *arg)
{
    hs_batch_t *b = ((worker_arg_t *)arg)->b;
    const int k = ((worker_arg_t *)arg)->k;
    unsigned long seen = 0;
    pthread_mutex_lock(&b->mu);
    for (;;) {
        while (!b->quit && b->generation == seen) pthread_cond_wait(&b->go, &b->mu);
        if (b->quit) break;
        seen = b->generation;
        pthread_mutex_unlock(&b->mu);
        run_block(b, k);
        pthread_mutex_lock(&b->mu);
        if (--b->pending == 0) pthread_cond_signal(&b->done);
    }
    pthread_mutex_unlock(&b->mu);
    return NULL;
}

static void batch_stop_workers(hs_batch_t *b)
{
    if (getpid() != b->pid) return;   /* a forked copy: its workers are the parent's */
    pthread_mutex_lock(&b->mu);
    b->quit = 1;
    pthread_cond_broadcast(&b->go);
    pthread_mutex_unlock(&b->mu);
    for (int k = 0; k < b->started; ++k) pthread_join(b->tid[k], NULL);
    b->started = 0;
}

/* AUTO for a batch: the widest vector kernel from HS_BATCH_VECTOR_MIN
 * vehicles (a quarter block) up; below that a block would run mostly empty
 * lanes, slower than the scalar kernel (bench_batch.py: N = 1 at 0.45-0.5x;
 * N = 4 avx512 1.1x, baseline 0.97x; N = 8 avx512 1.9x, avx2 1.6x,
 * baseline 1.1x). */
static int batch_auto_kernel(int n)
{
    return n >= HS_BATCH_VECTOR_MIN ? hs_kernel_resolve(HS_KERNEL_AUTO) : HS_KERNEL_SCALAR;
}

/* Free what hs_batch_create allocated for b (not the pool's arguments), and b. */
static void batch_free_memory(hs_batch_t *b)
{
    if (b->work != NULL)
        for (int k = 0; k < b->threads; ++k) free(b->work[k]);
    free(b->work);
    free(b->tid);
    free(b->x);
    free(b->t);
    free(b->status);
    free(b->which);
    free(b);
}

int hs_batch_create(const hs_model_t *m, int n, int threads, hs_batch_t **out)
{
    if (out == NULL) return HS_EINVAL;
    *out = NULL;
    if (m == NULL || n < 1) return HS_EINVAL;
    if (threads <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        threads = nc > 0 ? (int)(nc < 1024 ? nc : 1024) : 1;
    }
    if (threads > n) threads = n;
    hs_batch_t *b = calloc(1, sizeof *b);
    if (b == NULL) return HS_ENOMEM;
    b->m = m;
    b->n = n;
    b->nx = hs_model_nx(m);
    b->threads = threads;
    b->kernel = batch_auto_kernel(n);
    b->x = calloc((size_t)n * (size_t)b->nx, sizeof *b->x);
    b->t = calloc((size_t)n, sizeof *b->t);
    b->status = calloc((size_t)n, sizeof *b->status);
    b->which = malloc((size_t)n * sizeof *b->which);
    b->work = calloc((size_t)threads, sizeof *b->work);
    int work_ok = b->work != NULL;
    for (int k = 0; work_ok && k < threads; ++k) {
        work_ok = (b->work[k] = aligned_alloc(64, hs_block_work_size())) != NULL;
        if (work_ok) hs_block_work_init(b->work[k]);
    }
    worker_arg_t *args = threads > 1 ? malloc((size_t)(threads - 1) * sizeof *args) : NULL;
    b->tid = threads > 1 ? malloc((size_t)(threads - 1) * sizeof *b->tid) : NULL;
    if (b->x == NULL || b->t == NULL || b->status == NULL || b->which == NULL || !work_ok
        || (threads > 1 && (args == NULL || b->tid == NULL))) {
        free(args);
        batch_free_memory(b);
        return HS_ENOMEM;
    }
    for (int i = 0; i < n; ++i) b->which[i] = -1;
    b->pid = getpid();
    b->args = args;
    if (pthread_mutex_init(&b->mu, NULL) != 0) goto fail_mu;
    if (pthread_cond_init(&b->go, NULL) != 0) goto fail_go;
    if (pthread_cond_init(&b->done, NULL) != 0) goto fail_done;
    for (int k = 1; k < threads; ++k) {
        args[k - 1].b = b;
        args[k - 1].k = k;
        if (pthread_create(&b->tid[k - 1], NULL, batch_worker, &args[k - 1]) != 0) {
            batch_stop_workers(b);
            pthread_cond_destroy(&b->done);
            goto fail_done;
        }
        b->started = k;
    }
    *out = b;
    return HS_OK;
fail_done:
    pthread_cond_destroy(&b->go);
fail_go:
    pthread_mutex_destroy(&b->mu);
fail_mu:
    free(args);
    batch_free_memory(b);
    return HS_ENOMEM;
}

void hs_batch_free(hs_batch_t *b)
{
    if (b == NULL) return;
    batch_stop_workers(b);
    pthread_cond_destroy(&b->done);
    pthread_cond_destroy(&b->go);
    pthread_mutex_destroy(&b->mu);
    free(b->args);
    batch_free_memory(b);
}

int hs_batch_n(const hs_batch_t *b) { return b ? b->n : 0; }
int hs_batch_nx(const hs_batch_t *b) { return b ? b->nx : 0; }
int hs_batch_threads(const hs_batch_t *b) { return b ? b->threads : 0; }
double *hs_batch_state(hs_batch_t *b) { return b ? b->x : NULL; }
double *hs_batch_time(hs_batch_t *b) { return b ? b->t : NULL; }
const int *hs_batch_status(const hs_batch_t *b) { return b ? b->status : NULL; }
const int *hs_batch_which(const hs_batch_t *b) { return b ? b->which : NULL; }

int hs_batch_set_kernel(hs_batch_t *b, int kernel)
{
    if (b == NULL) return HS_EINVAL;
    const int k = kernel == HS_KERNEL_AUTO ? batch_auto_kernel(b->n) : hs_kernel_resolve(kernel);
    if (k < 0) return HS_EINVAL;
    b->kernel = k;
    return HS_OK;
}

int hs_batch_kernel(const hs_batch_t *b) { return b ? b->kernel : HS_KERNEL_SCALAR; }

int hs_batch_step(hs_batch_t *b, const double *controls, const double *wind_E,
                  const double *force_b, const double *moment_b, const int *engine_failed,
                  const int *active, double dt, int nsteps, int *n_failed)
{
    if (b == NULL || controls == NULL || nsteps < 0) return HS_EINVAL;
    if (!isfinite(dt)) return HS_ENONFINITE;
    b->job.controls = controls;
    b->job.wind_E = wind_E;
    b->job.force_b = force_b;
    b->job.moment_b = moment_b;
    b->job.engine_failed = engine_failed;
    b->job.active = active;
    b->job.dt = dt;
    b->job.nsteps = nsteps;
    b->job.fn = NULL;
    b->job.ctx = NULL;
    b->job.count = b->n;
    run_job(b);
    if (n_failed != NULL) {
        int nf = 0;
        for (int i = 0; i < b->n; ++i) nf += b->status[i] != HS_OK;
        *n_failed = nf;
    }
    return HS_OK;
}

int hs_batch_reset(hs_batch_t *b, int i, const double *x, double t)
{
    if (b == NULL || i < 0 || i >= b->n || !isfinite(t)) return HS_EINVAL;
    if (x != NULL) {
        for (int k = 0; k < b->nx; ++k)
            if (!isfinite(x[k])) return HS_EINVAL;
        memcpy(b->x + (size_t)i * (size_t)b->nx, x, (size_t)b->nx * sizeof *x);
    }
    b->t[i] = t;
    b->status[i] = HS_OK;
    b->which[i] = -1;
    return HS_OK;
}

int hs_batch_map(hs_batch_t *b, int count, void (*fn)(void *ctx, int i), void *ctx)
{
    if (b == NULL || fn == NULL || count < 0) return HS_EINVAL;
    b->job.fn = fn;
    b->job.ctx = ctx;
    b->job.count = count;
    run_job(b);
    b->job.fn = NULL;
    return HS_OK;
}

typedef struct average_job {
    hs_batch_t *b;
    const double *controls, *wind_E;
    const int *engine_failed;
    int settle_revs, hold_omega;
    hs_average_t *avg;
    int *status;
} average_job_t;

/* Vehicle i's input of an average job. */
static void average_input(const average_job_t *j, int i, hs_input_t *in)
{
    memset(in, 0, sizeof *in);
    for (int c = 0; c < HS_NU; ++c) in->controls[c] = j->controls[(size_t)i * HS_NU + c];
    if (j->wind_E)
        for (int c = 0; c < 3; ++c) in->wind_E[c] = j->wind_E[(size_t)i * 3 + c];
    in->engine_failed = j->engine_failed ? (j->engine_failed[i] != 0) : 0;
}

static void average_one(void *ctx, int i)
{
    average_job_t *j = ctx;
    hs_batch_t *b = j->b;
    if (b->status[i] != HS_OK) {
        j->status[i] = b->status[i];
        return;
    }
    hs_input_t in;
    average_input(j, i, &in);
    j->status[i] = hs_periodic_average(b->m, b->x + (size_t)i * (size_t)b->nx, &in, j->settle_revs,
                                       j->hold_omega, NULL, NULL, &j->avg[i]);
}

/* The vector path: the running vehicles of [lo, hi) in groups of
 * HS_LANE_VEHICLES through hs_periodic_average_block. */
static void average_block(void *ctx, hs_batch_t *b, int lo, int hi, int k)
{
    average_job_t *j = ctx;
    int i = lo;
    while (i < hi) {
        hs_input_t in[HS_LANE_VEHICLES];
        const hs_input_t *inp[HS_LANE_VEHICLES];
        double *xp[HS_LANE_VEHICLES];
        hs_average_t *ap[HS_LANE_VEHICLES];
        int id[HS_LANE_VEHICLES], st[HS_LANE_VEHICLES], nv = 0;
        for (; i < hi && nv < HS_LANE_VEHICLES; ++i) {
            if (b->status[i] != HS_OK) {
                j->status[i] = b->status[i];
                continue;
            }
            average_input(j, i, &in[nv]);
            inp[nv] = &in[nv];
            xp[nv] = b->x + (size_t)i * (size_t)b->nx;
            ap[nv] = &j->avg[i];
            id[nv++] = i;
        }
        if (nv == 0) break;
        hs_periodic_average_block(b->m, b->kernel, b->work[k], nv, xp, inp, j->settle_revs,
                                  j->hold_omega, ap, st);
        for (int v = 0; v < nv; ++v) j->status[id[v]] = st[v];
    }
}

int hs_batch_periodic_average(hs_batch_t *b, const double *controls, const double *wind_E,
                              const int *engine_failed, int settle_revs, int hold_omega,
                              hs_average_t *avg, int *status)
{
    if (b == NULL || controls == NULL || avg == NULL || status == NULL || settle_revs < 0)
        return HS_EINVAL;
    average_job_t j = {b, controls, wind_E, engine_failed, settle_revs, hold_omega, avg, status};
    if (b->kernel == HS_KERNEL_SCALAR) return hs_batch_map(b, b->n, average_one, &j);
    b->job.fn = NULL;
    b->job.block_fn = average_block;
    b->job.ctx = &j;
    b->job.count = b->n;
    run_job(b);
    b->job.block_fn = NULL;
    return HS_OK;
}
