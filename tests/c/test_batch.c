/*
 * test_batch.c - the C batch API (hs_batch_*) from C alone: with the scalar
 * kernel a batch equals N hs_step calls bit for bit with 1, 2 and 4 threads;
 * every vector kernel this CPU runs is within 1e-11 of them and gives the same
 * bits as the others, whatever the thread count; on the scalar and the
 * widest vector kernel, failing vehicles (NaN state, NaN control,
 * over-speeding rotor) are frozen and flagged while their neighbours are
 * unchanged; reset; the kernel choice; the error paths; and, when the
 * allocation counter tests/c/alloc_count.c is preloaded, no allocation inside
 * hs_batch_step (nor in hs_step).
 * Built and run by tests/test_batch.py; prints one line per failed check,
 * "allocations in steps: K" (or "alloc counter: absent") and a closing
 * "N passed, N failed" line; exits non-zero on any failure.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "helisim.h"

/* The counter of tests/c/alloc_count.c, when preloaded (weak: NULL otherwise). */
extern void hs_test_alloc_arm(int on) __attribute__((weak));
extern long hs_test_alloc_count(void) __attribute__((weak));

#include "check.h"

#define NV 9
#define NSTEP 10

/* Vehicle i: hover at 30 m, every vehicle a little different. */
static void vehicle_state(const hs_model_t *m, int i, double *x)
{
    const hs_params_t *p = hs_model_params(m);
    memset(x, 0, (size_t)hs_model_nx(m) * sizeof *x);
    x[HS_X_Z] = -30.0;
    x[HS_U] = 0.5 * i - 2.0;
    x[HS_V] = 0.1 * (i % 3);
    x[HS_PHI] = 0.01 * i;
    x[HS_Q] = -0.02 * (i % 4);
    x[HS_OMEGA] = p->Omega_nom * (1.0 + 0.005 * (i % 5));
    x[HS_LAMBDA_0] = 0.05;
}

static void vehicle_inputs(int i, double *u, double *wind, double *force, double *moment, int *ef)
{
    u[0] = 0.07 + 0.003 * i;
    u[1] = 0.01 * ((i % 3) - 1);
    u[2] = -0.01 * ((i % 2));
    u[3] = 0.05;
    wind[0] = 1.0 * (i % 4);
    wind[1] = -0.5 * (i % 3);
    wind[2] = 0.2;
    force[0] = 0.3 * i;
    force[1] = 0.0;
    force[2] = -1.0;
    moment[0] = 0.01 * i;
    moment[1] = -0.02;
    moment[2] = 0.0;
    *ef = (i % 4) == 3;
}

typedef struct inputs {
    double u[NV * HS_NU], wind[NV * 3], force[NV * 3], moment[NV * 3];
    int ef[NV];
} inputs_t;

static void fill(const hs_model_t *m, double *x, inputs_t *in)
{
    const int nx = hs_model_nx(m);
    for (int i = 0; i < NV; ++i) {
        vehicle_state(m, i, x + i * nx);
        vehicle_inputs(i, in->u + i * HS_NU, in->wind + 3 * i, in->force + 3 * i, in->moment + 3 * i,
                       &in->ef[i]);
    }
}

/* The reference: vehicle by vehicle with hs_step. */
static void reference(const hs_model_t *m, const double *x0, const inputs_t *in, double *x, double *t)
{
    const int nx = hs_model_nx(m);
    memcpy(x, x0, (size_t)NV * (size_t)nx * sizeof *x);
    for (int i = 0; i < NV; ++i) {
        hs_input_t hin;
        memset(&hin, 0, sizeof hin);
        memcpy(hin.controls, in->u + i * HS_NU, sizeof hin.controls);
        memcpy(hin.wind_E, in->wind + 3 * i, sizeof hin.wind_E);
        memcpy(hin.force_b, in->force + 3 * i, sizeof hin.force_b);
        memcpy(hin.moment_b, in->moment + 3 * i, sizeof hin.moment_b);
        hin.engine_failed = in->ef[i];
        t[i] = 0.0;
        int st = hs_step(m, &t[i], x + i * nx, &hin, 0.0, NSTEP);
        CHECK(st == HS_OK, "reference hs_step succeeds");
    }
}

static int rows_equal(const double *a, const double *b, int nx, int i)
{
    return memcmp(a + i * nx, b + i * nx, (size_t)nx * sizeof *a) == 0;
}

/* Largest |a - b| / (1 + |b|) over n entries. */
static double max_rel_diff(const double *a, const double *b, int n)
{
    double e = 0.0;
    for (int k = 0; k < n; ++k) {
        const double d = fabs(a[k] - b[k]) / (1.0 + fabs(b[k]));
        e = d > e ? d : e;
    }
    return e;
}

/* hs_batch_map item: out[i] = i * i (each item written by exactly one thread). */
static void square(void *ctx, int i)
{
    double *out = ctx;
    out[i] += (double)i * (double)i;
}

int main(void)
{
    hs_params_t p;
    hs_params_trex(&p);
    hs_model_t *m = NULL;
    char msg[256];
    CHECK(hs_model_create(&p, NULL, &m, msg, sizeof msg) == HS_OK, "model");
    if (m == NULL) return 1;
    const int nx = hs_model_nx(m);
    double x0[NV * HS_NX_MAX], xref[NV * HS_NX_MAX], tref[NV];
    inputs_t in;
    fill(m, x0, &in);
    reference(m, x0, &in, xref, tref);
    long allocs = -1;

    /* the kernels: scalar, then the vector ones this CPU runs */
    int kernels[4], nk = 0;
    const int all_kernels[4] = {HS_KERNEL_SCALAR, HS_KERNEL_GENERIC, HS_KERNEL_AVX2, HS_KERNEL_AVX512};
    for (int k = 0; k < 4; ++k)
        if (hs_kernel_available(all_kernels[k])) kernels[nk++] = all_kernels[k];
    CHECK(nk >= 2 && kernels[1] == HS_KERNEL_GENERIC, "scalar and generic kernels always there");
    CHECK(hs_kernel_resolve(HS_KERNEL_AUTO) == kernels[nk - 1], "auto: the widest");
    CHECK(hs_kernel_resolve(99) == -2 && !hs_kernel_available(99) && hs_kernel_name(99) == NULL,
          "unknown kernel");
    CHECK(strcmp(hs_kernel_name(HS_KERNEL_SCALAR), "scalar") == 0, "kernel names");
    double xvec[NV * HS_NX_MAX];   /* the vector kernels' result (all give the same bits) */
    int have_xvec = 0;

    /* scalar kernel: a batch equals NV hs_step calls, bit for bit, whatever the thread
     * count; vector kernels: within 1e-11 of them (the kernel's own atan2 and log; see
     * tests/test_batch.py), bit for bit the same for every kernel and thread count */
    const int thread_counts[3] = {1, 2, 4};
    for (int kk = 0; kk < nk; ++kk)
    for (int c = 0; c < 3; ++c) {
        const int kernel = kernels[kk];
        hs_batch_t *b = NULL;
        CHECK(hs_batch_create(m, NV, thread_counts[c], &b) == HS_OK && b != NULL, "create");
        if (b == NULL) continue;
        CHECK(hs_batch_kernel(b) == (NV >= HS_BATCH_VECTOR_MIN ? kernels[nk - 1] : HS_KERNEL_SCALAR),
              "a new batch: auto (the widest kernel from HS_BATCH_VECTOR_MIN vehicles up)");
        CHECK(hs_batch_set_kernel(b, kernel) == HS_OK && hs_batch_kernel(b) == kernel, "set kernel");
        CHECK(hs_batch_n(b) == NV && hs_batch_nx(b) == nx, "sizes");
        CHECK(hs_batch_threads(b) == thread_counts[c], "thread count kept");
        memcpy(hs_batch_state(b), x0, (size_t)NV * (size_t)nx * sizeof(double));
        int nf = -1;
        if (hs_test_alloc_arm != NULL && hs_test_alloc_count != NULL) {
            /* one warm-up call (first-use initialisation inside libraries), then count */
            CHECK(hs_batch_step(b, in.u, in.wind, in.force, in.moment, in.ef, NULL, 0.0, 0, &nf) == HS_OK,
                  "zero steps");
            const long before = hs_test_alloc_count();
            hs_test_alloc_arm(1);
            int st = hs_batch_step(b, in.u, in.wind, in.force, in.moment, in.ef, NULL, 0.0, NSTEP, &nf);
            hs_test_alloc_arm(0);
            const long k = hs_test_alloc_count() - before;
            allocs = k > allocs ? k : allocs;
            CHECK(st == HS_OK, "step");
        } else {
            CHECK(hs_batch_step(b, in.u, in.wind, in.force, in.moment, in.ef, NULL, 0.0, NSTEP, &nf) == HS_OK,
                  "step");
        }
        CHECK(nf == 0, "nobody failed");
        const size_t bytes = (size_t)NV * (size_t)nx * sizeof(double);
        if (kernel == HS_KERNEL_SCALAR) {
            CHECK(memcmp(hs_batch_state(b), xref, bytes) == 0, "scalar batch == hs_step bit for bit");
        } else {
            CHECK(max_rel_diff(hs_batch_state(b), xref, NV * nx) < 1e-11, "vector batch ~ hs_step");
            if (!have_xvec) memcpy(xvec, hs_batch_state(b), bytes);
            have_xvec = 1;
            CHECK(memcmp(hs_batch_state(b), xvec, bytes) == 0,
                  "vector kernels and thread counts: the same bits");
        }
        CHECK(memcmp(hs_batch_time(b), tref, sizeof tref) == 0, "times == hs_step times");
        int ok = 1;
        for (int i = 0; i < NV; ++i) ok &= hs_batch_status(b)[i] == HS_OK && hs_batch_which(b)[i] == -1;
        CHECK(ok, "all statuses OK");
        hs_batch_free(b);
    }

    /* the mechanics on the scalar and the widest vector kernel, against the same
     * kernel's clean result */
    const int two_paths[2] = {HS_KERNEL_SCALAR, kernels[nk - 1]};
    for (int path = 0; path < 2; ++path) {
    const int kernel = two_paths[path];
    const double *kref = kernel == HS_KERNEL_SCALAR ? xref : xvec;
    /* active mask: the inactive vehicles are left exactly as they are */
    {
        hs_batch_t *b = NULL;
        CHECK(hs_batch_create(m, NV, 2, &b) == HS_OK, "create");
        CHECK(hs_batch_set_kernel(b, kernel) == HS_OK, "set kernel");
        memcpy(hs_batch_state(b), x0, (size_t)NV * (size_t)nx * sizeof(double));
        int active[NV];
        for (int i = 0; i < NV; ++i) active[i] = i % 3 != 1;
        int nf = -1;
        CHECK(hs_batch_step(b, in.u, in.wind, in.force, in.moment, in.ef, active, 0.0, NSTEP, &nf) == HS_OK
              && nf == 0, "step with an active mask");
        int ok = 1;
        for (int i = 0; i < NV; ++i) {
            const double *ref = active[i] ? kref : x0;
            ok &= rows_equal(hs_batch_state(b), ref, nx, i);
            ok &= hs_batch_time(b)[i] == (active[i] ? tref[i] : 0.0);
        }
        CHECK(ok, "active vehicles stepped, inactive ones untouched");
        hs_batch_free(b);
    }

    /* failing vehicles are frozen and flagged; their neighbours are unchanged */
    {
        hs_batch_t *b = NULL;
        CHECK(hs_batch_create(m, NV, 2, &b) == HS_OK, "create");
        CHECK(hs_batch_set_kernel(b, kernel) == HS_OK, "set kernel");
        CHECK(hs_batch_set_kernel(b, 99) == HS_EINVAL && hs_batch_kernel(b) == kernel,
              "unknown kernel refused, the kernel kept");
        double *x = hs_batch_state(b);
        memcpy(x, x0, (size_t)NV * (size_t)nx * sizeof(double));
        x[4 * nx + HS_OMEGA] = NAN;             /* NaN state */
        in.u[2 * HS_NU + 1] = NAN;              /* NaN control */
        x[7 * nx + HS_OMEGA] = 3.4e9;           /* over-speeding rotor */
        double bad4[HS_NX_MAX], bad2[HS_NX_MAX];
        memcpy(bad4, x + 4 * nx, (size_t)nx * sizeof(double));
        memcpy(bad2, x + 2 * nx, (size_t)nx * sizeof(double));
        int nf = -1;
        CHECK(hs_batch_step(b, in.u, in.wind, in.force, in.moment, in.ef, NULL, 0.0, NSTEP, &nf) == HS_OK,
              "step with failing vehicles");
        CHECK(nf == 3, "three vehicles stopped");
        const int *st = hs_batch_status(b);
        CHECK(st[4] == HS_ENONFINITE && hs_batch_which(b)[4] == HS_OMEGA, "NaN state: non-finite, Omega named");
        CHECK(memcmp(x + 4 * nx, bad4, (size_t)nx * sizeof(double)) == 0 && hs_batch_time(b)[4] == 0.0,
              "NaN-state vehicle frozen where it was");
        CHECK(st[2] == HS_ENONFINITE, "NaN control: non-finite");
        CHECK(memcmp(x + 2 * nx, bad2, (size_t)nx * sizeof(double)) == 0, "NaN-control vehicle frozen");
        CHECK(st[7] != HS_OK, "over-speeding rotor stopped");
        int fin = 1;
        for (int k = 0; k < nx; ++k) fin &= isfinite(x[7 * nx + k]) != 0;
        CHECK(fin, "over-speeding vehicle frozen at a finite last good step");
        int same = 1;
        for (int i = 0; i < NV; ++i)
            if (i != 2 && i != 4 && i != 7) same &= rows_equal(x, kref, nx, i) && st[i] == HS_OK;
        CHECK(same, "neighbours bit for bit unchanged");
        /* skipped on the next call, until reset */
        double t4 = hs_batch_time(b)[4];
        CHECK(hs_batch_step(b, in.u, NULL, NULL, NULL, NULL, NULL, 0.0, 1, &nf) == HS_OK && nf == 3, "next call");
        CHECK(hs_batch_time(b)[4] == t4 && memcmp(x + 4 * nx, bad4, (size_t)nx * sizeof(double)) == 0,
              "a frozen vehicle is skipped");
        CHECK(hs_batch_reset(b, 4, x0 + 4 * nx, 0.5) == HS_OK, "reset");
        CHECK(st[4] == HS_OK && hs_batch_which(b)[4] == -1 && hs_batch_time(b)[4] == 0.5, "reset clears");
        CHECK(hs_batch_step(b, in.u, NULL, NULL, NULL, NULL, NULL, 0.0, 1, &nf) == HS_OK && nf == 2, "runs again");
        CHECK(hs_batch_time(b)[4] > 0.5, "the reset vehicle advanced");
        /* error paths */
        CHECK(hs_batch_reset(b, -1, NULL, 0.0) == HS_EINVAL, "reset: negative index");
        CHECK(hs_batch_reset(b, NV, NULL, 0.0) == HS_EINVAL, "reset: index past the end");
        CHECK(hs_batch_reset(b, 0, NULL, NAN) == HS_EINVAL, "reset: NaN time");
        double xn[HS_NX_MAX];
        memcpy(xn, x0, (size_t)nx * sizeof(double));
        xn[HS_U] = INFINITY;
        double keep = x[HS_U];
        CHECK(hs_batch_reset(b, 0, xn, 0.0) == HS_EINVAL && x[HS_U] == keep, "reset: Inf state refused");
        CHECK(hs_batch_step(b, NULL, NULL, NULL, NULL, NULL, NULL, 0.0, 1, NULL) == HS_EINVAL, "step: NULL controls");
        CHECK(hs_batch_step(b, in.u, NULL, NULL, NULL, NULL, NULL, 0.0, -1, NULL) == HS_EINVAL, "step: nsteps < 0");
        CHECK(hs_batch_step(b, in.u, NULL, NULL, NULL, NULL, NULL, NAN, 1, NULL) == HS_ENONFINITE, "step: NaN dt");
        CHECK(hs_batch_step(NULL, in.u, NULL, NULL, NULL, NULL, NULL, 0.0, 1, NULL) == HS_EINVAL, "step: NULL batch");
        hs_batch_free(b);
        vehicle_inputs(2, in.u + 2 * HS_NU, in.wind + 6, in.force + 6, in.moment + 6, &in.ef[2]);
    }
    }
    CHECK(hs_batch_set_kernel(NULL, HS_KERNEL_SCALAR) == HS_EINVAL, "set kernel: NULL batch");
    /* hs_batch_map: every item exactly once, whatever the count and thread count */
    for (int c = 0; c < 3; ++c) {
        hs_batch_t *pool = NULL;
        CHECK(hs_batch_create(m, 4, thread_counts[c], &pool) == HS_OK, "create pool");
        double out[37];
        memset(out, 0, sizeof out);
        CHECK(hs_batch_map(pool, 37, square, out) == HS_OK, "map 37 items");
        int ok = 1;
        for (int i = 0; i < 37; ++i) ok &= out[i] == (double)i * (double)i;
        CHECK(ok, "each item once");
        CHECK(hs_batch_map(pool, 0, square, out) == HS_OK, "map no item");
        CHECK(hs_batch_map(pool, -1, square, out) == HS_EINVAL, "map: count < 0");
        CHECK(hs_batch_map(pool, 3, NULL, out) == HS_EINVAL, "map: NULL fn");
        /* batched periodic averages == hs_periodic_average one by one, bit for bit */
        double *xs = hs_batch_state(pool);
        for (int i = 0; i < 4; ++i) vehicle_state(m, i, xs + i * nx);
        hs_average_t avg[4], ref;
        int st4[4];
        CHECK(hs_batch_periodic_average(pool, in.u, in.wind, NULL, 2, 1, avg, st4) == HS_OK, "averages");
        int same = 1;
        for (int i = 0; i < 4; ++i) {
            double x[HS_NX_MAX];
            vehicle_state(m, i, x);
            hs_input_t hin;
            memset(&hin, 0, sizeof hin);
            memcpy(hin.controls, in.u + i * HS_NU, sizeof hin.controls);
            memcpy(hin.wind_E, in.wind + 3 * i, sizeof hin.wind_E);
            same &= hs_periodic_average(m, x, &hin, 2, 1, NULL, NULL, &ref) == HS_OK && st4[i] == HS_OK;
            same &= memcmp(ref.xdot, avg[i].xdot, (size_t)nx * sizeof(double)) == 0;
            same &= memcmp(x, xs + i * nx, (size_t)nx * sizeof(double)) == 0;
        }
        CHECK(same, "batched periodic averages == one by one");
        hs_batch_free(pool);
    }
    hs_batch_t *b = (hs_batch_t *)&passed;
    CHECK(hs_batch_create(m, 0, 1, &b) == HS_EINVAL && b == NULL, "create: n = 0");
    CHECK(hs_batch_create(NULL, 4, 1, &b) == HS_EINVAL, "create: NULL model");
    CHECK(hs_batch_create(m, 4, 1, NULL) == HS_EINVAL, "create: NULL out");
    CHECK(hs_batch_create(m, 3, 0, &b) == HS_OK && hs_batch_threads(b) >= 1 && hs_batch_threads(b) <= 3,
          "default thread count, capped at n");
    hs_batch_free(b);
    hs_batch_free(NULL);
    CHECK(hs_batch_state(NULL) == NULL && hs_batch_n(NULL) == 0, "NULL accessors");

    /* single-vehicle stepping allocates nothing either */
    if (hs_test_alloc_arm != NULL && hs_test_alloc_count != NULL) {
        double x[HS_NX_MAX], t = 0.0;
        memcpy(x, x0, (size_t)nx * sizeof(double));
        hs_input_t hin;
        memset(&hin, 0, sizeof hin);
        hin.controls[0] = 0.08;
        const long before = hs_test_alloc_count();
        hs_test_alloc_arm(1);
        int st = hs_step(m, &t, x, &hin, 0.0, 24);
        hs_test_alloc_arm(0);
        const long k = hs_test_alloc_count() - before;
        allocs = k > allocs ? k : allocs;
        CHECK(st == HS_OK, "hs_step");
        printf("allocations in steps: %ld\n", allocs);
    } else {
        printf("alloc counter: absent\n");
    }
    hs_model_free(m);
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
