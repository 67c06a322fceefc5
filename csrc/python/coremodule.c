/*
 * coremodule.c - helisim._core: the CPython + NumPy binding of the C core.
 *
 * Binding only: no physics here.  Every argument is checked (shape, dtype
 * that casts safely to float64, finiteness) and reported with its name; C
 * status codes become Python exceptions; the GIL is released around the C
 * calls.  Multi-phase module initialisation (PEP 489), no global state: the
 * exception types live in the module state.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "helisim.h"

/* ----------------------------------------------------------- module state */
typedef struct {
    PyObject *HelisimError;     /* base class */
    PyObject *ParameterError;   /* ValueError subclass: a bad model parameter */
    PyObject *SimulationError;  /* RuntimeError subclass: the state diverged / singular */
    PyTypeObject *ModelType;
    PyTypeObject *DrydenType;
} core_state;

static core_state *get_state(PyObject *module)
{
    return (core_state *)PyModule_GetState(module);
}

/* ------------------------------------------------------------ state names */
static const char *const FIXED_NAMES[HS_X_BLADE0] = {
    "x_N", "x_E", "x_Z", "u", "v", "w", "phi", "theta", "psi", "p", "q", "r",
    "lambda_0", "lambda_s", "lambda_c", "Omega", "psi_rotor", "P_shaft",
    "act_theta_0", "act_theta_1c", "act_theta_1s", "act_theta_TR",
};
static const char *const BLADE_NAMES[HS_BL_NSTATE] = {"beta", "zeta", "beta_dot", "zeta_dot"};

static PyObject *state_names(int nb)
{
    PyObject *t = PyTuple_New(HS_NX(nb));
    if (t == NULL) return NULL;
    for (int i = 0; i < HS_X_BLADE0; ++i) {
        PyObject *s = PyUnicode_FromString(FIXED_NAMES[i]);
        if (s == NULL) { Py_DECREF(t); return NULL; }
        PyTuple_SET_ITEM(t, i, s);
    }
    for (int k = 0; k < nb; ++k)
        for (int j = 0; j < HS_BL_NSTATE; ++j) {
            PyObject *s = PyUnicode_FromFormat("%s_%d", BLADE_NAMES[j], k);
            if (s == NULL) { Py_DECREF(t); return NULL; }
            PyTuple_SET_ITEM(t, HS_X_BLADE0 + HS_BL_NSTATE * k + j, s);
        }
    return t;
}

/* ------------------------------------------------------- argument helpers */

/* Name of state entry i, written into buf (only needed for error messages). */
static const char *state_entry_name(npy_intp i, char buf[24])
{
    if (i < HS_X_BLADE0) return FIXED_NAMES[i];
    int k = (int)(i - HS_X_BLADE0) / HS_BL_NSTATE, j = (int)(i - HS_X_BLADE0) % HS_BL_NSTATE;
    snprintf(buf, 24, "%s_%d", BLADE_NAMES[j], k);
    return buf;
}

/* Marker for get_vector: the entries are state entries (names built on error only). */
static const char *const STATE_ENTRIES[1] = {"<state>"};

/* Convert obj to a contiguous float64 vector of length n, copied into out.
 * Casting must be safe (ints, bools, floats; not complex, strings, objects).
 * names (may be NULL) name the entries for the non-finite message. */
static int get_vector(PyObject *obj, const char *arg, npy_intp n, double *out,
                      const char *const *names)
{
    PyArray_Descr *descr = PyArray_DescrFromType(NPY_DOUBLE);
    PyArrayObject *a = (PyArrayObject *)PyArray_FromAny(
        obj, descr, 0, 0, NPY_ARRAY_IN_ARRAY, NULL);
    if (a == NULL) {
        if (PyErr_ExceptionMatches(PyExc_TypeError) || PyErr_ExceptionMatches(PyExc_ValueError)) {
            PyObject *type, *value, *tb;
            PyErr_Fetch(&type, &value, &tb);
            PyErr_Format(PyExc_TypeError,
                         "argument '%s' must be convertible to float64 without loss (%S)",
                         arg, value ? value : Py_None);
            Py_XDECREF(type); Py_XDECREF(value); Py_XDECREF(tb);
        }
        return -1;
    }
    if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != n) {
        PyObject *shape = PyTuple_New(PyArray_NDIM(a));
        if (shape != NULL)
            for (int i = 0; i < PyArray_NDIM(a); ++i)
                PyTuple_SET_ITEM(shape, i, PyLong_FromSsize_t(PyArray_DIM(a, i)));
        PyErr_Format(PyExc_ValueError, "argument '%s' must have shape (%zd,), got %S",
                     arg, (Py_ssize_t)n, shape ? shape : Py_None);
        Py_XDECREF(shape);
        Py_DECREF(a);
        return -1;
    }
    const double *d = (const double *)PyArray_DATA(a);
    for (npy_intp i = 0; i < n; ++i) {
        if (!isfinite(d[i])) {
            char val[32], nbuf[24];
            snprintf(val, sizeof val, "%g", d[i]);
            if (names != NULL)
                PyErr_Format(PyExc_ValueError, "argument '%s' must be finite: entry %zd ('%s') is %s",
                             arg, (Py_ssize_t)i,
                             names == STATE_ENTRIES ? state_entry_name(i, nbuf) : names[i], val);
            else
                PyErr_Format(PyExc_ValueError, "argument '%s' must be finite: entry %zd is %s",
                             arg, (Py_ssize_t)i, val);
            Py_DECREF(a);
            return -1;
        }
        out[i] = d[i];
    }
    Py_DECREF(a);
    return 0;
}

static int get_finite_double(PyObject *obj, const char *arg, double *out)
{
    if (obj == NULL || obj == Py_None) return 1; /* absent */
    if (PyComplex_Check(obj) || PyUnicode_Check(obj) || PyBytes_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "argument '%s' must be a real number, got %s",
                     arg, Py_TYPE(obj)->tp_name);
        return -1;
    }
    double v = PyFloat_AsDouble(obj);
    if (v == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "argument '%s' must be a real number, got %s",
                     arg, Py_TYPE(obj)->tp_name);
        return -1;
    }
    if (!isfinite(v)) {
        PyErr_Format(PyExc_ValueError, "argument '%s' must be finite, got %R", arg, obj);
        return -1;
    }
    *out = v;
    return 0;
}

/* Build an hs_input_t from the Python arguments (u required, others optional). */
static const char *const CONTROL_NAMES[HS_NU] = {"theta_0", "theta_1c", "theta_1s", "theta_TR"};
static const char *const XYZ[3] = {"x", "y", "z"};

static int get_input(PyObject *u, PyObject *wind, PyObject *force, PyObject *moment,
                     PyObject *failed, hs_input_t *in)
{
    memset(in, 0, sizeof *in);
    if (failed != NULL && failed != Py_None) {
        int f = PyObject_IsTrue(failed);
        if (f < 0) return -1;
        in->engine_failed = f;
    }
    if (get_vector(u, "u", HS_NU, in->controls, CONTROL_NAMES) < 0) return -1;
    if (wind != NULL && wind != Py_None && get_vector(wind, "wind", 3, in->wind_E, XYZ) < 0) return -1;
    if (force != NULL && force != Py_None && get_vector(force, "force", 3, in->force_b, XYZ) < 0) return -1;
    if (moment != NULL && moment != Py_None && get_vector(moment, "moment", 3, in->moment_b, XYZ) < 0) return -1;
    return 0;
}

/* --------------------------------------------------------- parameter I/O */

/* Fill p: T-REX defaults overridden by the entries of dict (may be NULL). */
static int params_from_dict(PyObject *dict, hs_params_t *p)
{
    hs_params_trex(p);
    if (dict == NULL || dict == Py_None) return 0;
    if (!PyDict_Check(dict)) {
        PyErr_Format(PyExc_TypeError, "params must be a dict, got %s", Py_TYPE(dict)->tp_name);
        return -1;
    }
    PyObject *key, *value;
    Py_ssize_t pos = 0;
    while (PyDict_Next(dict, &pos, &key, &value)) {
        if (!PyUnicode_Check(key)) {
            PyErr_Format(PyExc_TypeError, "parameter names must be str, got %R", key);
            return -1;
        }
        const char *name = PyUnicode_AsUTF8(key);
        if (name == NULL) return -1;
        const hs_param_info_t *info = NULL;
        for (int i = 0; i < hs_param_count(); ++i)
            if (strcmp(hs_param_info(i)->name, name) == 0) { info = hs_param_info(i); break; }
        if (info == NULL) {
            PyErr_Format(PyExc_ValueError, "unknown parameter '%s'", name);
            return -1;
        }
        char *dst = (char *)p + info->offset;
        if (info->kind == HS_PARAM_INT) {
            if (PyBool_Check(value) || !PyLong_Check(value)) {
                PyErr_Format(PyExc_TypeError, "parameter '%s' must be an int, got %R", name, value);
                return -1;
            }
            long v = PyLong_AsLong(value);
            if (v == -1 && PyErr_Occurred()) return -1;
            if (v < -1000000 || v > 1000000) {
                PyErr_Format(PyExc_ValueError, "parameter '%s' is out of range (got %ld)", name, v);
                return -1;
            }
            int iv = (int)v;
            memcpy(dst, &iv, sizeof iv);
        } else {
            if (PyBool_Check(value) || PyComplex_Check(value) || PyUnicode_Check(value)) {
                PyErr_Format(PyExc_TypeError, "parameter '%s' must be a real number, got %R", name, value);
                return -1;
            }
            double v = PyFloat_AsDouble(value);
            if (v == -1.0 && PyErr_Occurred()) {
                PyErr_Clear();
                PyErr_Format(PyExc_TypeError, "parameter '%s' must be a real number, got %R", name, value);
                return -1;
            }
            memcpy(dst, &v, sizeof v);
        }
    }
    return 0;
}

static PyObject *params_to_dict(const hs_params_t *p)
{
    PyObject *d = PyDict_New();
    if (d == NULL) return NULL;
    for (int i = 0; i < hs_param_count(); ++i) {
        const hs_param_info_t *info = hs_param_info(i);
        const char *src = (const char *)p + info->offset;
        PyObject *v;
        if (info->kind == HS_PARAM_INT) {
            int iv;
            memcpy(&iv, src, sizeof iv);
            v = PyLong_FromLong(iv);
        } else {
            double dv;
            memcpy(&dv, src, sizeof dv);
            v = PyFloat_FromDouble(dv);
        }
        if (v == NULL || PyDict_SetItemString(d, info->name, v) < 0) {
            Py_XDECREF(v);
            Py_DECREF(d);
            return NULL;
        }
        Py_DECREF(v);
    }
    return d;
}

static PyObject *raise_status(PyObject *module, int st, const char *what)
{
    core_state *s = get_state(module);
    PyObject *exc = s->SimulationError;
    if (st == HS_EINVAL || st == HS_EPARAM) exc = PyExc_ValueError;
    PyErr_Format(exc, "%s failed: %s (status %d)", what, hs_strerror(st), st);
    return NULL;
}

/* ------------------------------------------------------------ Model type */
typedef struct {
    PyObject_HEAD
    hs_model_t *model;
    PyObject *module;  /* owning module, for the exception types */
    int nx;
} ModelObject;

/* airfoil = (n_alpha, alpha0, dalpha, re, cl, cd, cm) with float64 arrays
 * re (n_re,), cl/cd/cm (n_re, n_alpha); the model copies them. */
static int parse_airfoil(PyObject *obj, hs_airfoil_t *af, PyObject *keep[4])
{
    int n_alpha;
    double alpha0, dalpha;
    PyObject *re_o, *cl_o, *cd_o, *cm_o;
    if (!PyArg_ParseTuple(obj, "iddOOOO;airfoil must be (n_alpha, alpha0, dalpha, re, cl, cd, cm)",
                          &n_alpha, &alpha0, &dalpha, &re_o, &cl_o, &cd_o, &cm_o))
        return -1;
    PyObject *src[4] = {re_o, cl_o, cd_o, cm_o};
    const char *names[4] = {"re", "cl", "cd", "cm"};
    for (int i = 0; i < 4; ++i) {
        keep[i] = PyArray_FromAny(src[i], PyArray_DescrFromType(NPY_DOUBLE), 1, 2,
                                  NPY_ARRAY_IN_ARRAY, NULL);
        if (keep[i] == NULL) return -1;
    }
    npy_intp n_re = PyArray_SIZE((PyArrayObject *)keep[0]);
    for (int i = 1; i < 4; ++i)
        if (PyArray_SIZE((PyArrayObject *)keep[i]) != n_re * n_alpha || n_alpha < 2) {
            PyErr_Format(PyExc_ValueError, "airfoil '%s' must hold n_re * n_alpha = %zd values",
                         names[i], (Py_ssize_t)(n_re * n_alpha));
            return -1;
        }
    af->n_alpha = n_alpha;
    af->alpha0 = alpha0;
    af->dalpha = dalpha;
    af->n_re = (int)n_re;
    af->re = (const double *)PyArray_DATA((PyArrayObject *)keep[0]);
    af->cl = (const double *)PyArray_DATA((PyArrayObject *)keep[1]);
    af->cd = (const double *)PyArray_DATA((PyArrayObject *)keep[2]);
    af->cm = (const double *)PyArray_DATA((PyArrayObject *)keep[3]);
    af->log_re = NULL;   /* the model computes its own */
    if (hs_airfoil_check(af) != HS_OK) {
        PyErr_SetString(PyExc_ValueError, "airfoil table is inconsistent (uniform grid over [-pi, pi], "
                        "ascending positive Re, finite values, cd >= 0, equal values at +-pi)");
        return -1;
    }
    return 0;
}

/* fuselage = (n_alpha, alpha0, dalpha, n_beta, beta0, dbeta, c) with c a float64
 * array of 6 * n_beta * n_alpha values (coefficient-major); the model copies it. */
static int parse_fuselage(PyObject *obj, hs_fuselage_table_t *ft, PyObject **keep)
{
    int na, nb;
    double a0, da, b0, db;
    PyObject *co;
    if (!PyArg_ParseTuple(obj, "iddiddO;fuselage must be (n_alpha, alpha0, dalpha, n_beta, beta0, dbeta, c)",
                          &na, &a0, &da, &nb, &b0, &db, &co))
        return -1;
    *keep = PyArray_FromAny(co, PyArray_DescrFromType(NPY_DOUBLE), 1, 3, NPY_ARRAY_IN_ARRAY, NULL);
    if (*keep == NULL) return -1;
    if (na < 2 || nb < 2 || PyArray_SIZE((PyArrayObject *)*keep) != 6 * (npy_intp)na * nb) {
        PyErr_Format(PyExc_ValueError, "fuselage 'c' must hold 6 * n_beta * n_alpha values");
        return -1;
    }
    ft->n_alpha = na;
    ft->n_beta = nb;
    ft->alpha0 = a0;
    ft->dalpha = da;
    ft->beta0 = b0;
    ft->dbeta = db;
    const double *d = (const double *)PyArray_DATA((PyArrayObject *)*keep);
    for (int i = 0; i < 6; ++i) ft->c[i] = d + (size_t)i * (size_t)na * (size_t)nb;
    return 0;
}

static int Model_init(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"params", "components", "airfoil", "inflow", "engine", "fuselage", NULL};
    PyObject *dict = NULL, *comp_o = NULL, *af_o = NULL, *fus_o = NULL;
    int inflow = HS_INFLOW_DYNAMIC, engine = HS_ENGINE_GOVERNED;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "|O$OOiiO:Model", kwlist, &dict, &comp_o, &af_o,
                                     &inflow, &engine, &fus_o))
        return -1;
    hs_params_t p;
    if (params_from_dict(dict, &p) < 0) return -1;
    hs_options_t opt;
    hs_options_default(&opt);
    if (comp_o != NULL && comp_o != Py_None) {
        long c = PyLong_AsLong(comp_o);
        if (c == -1 && PyErr_Occurred()) return -1;
        if (c < 0 || c > (long)HS_COMP_ALL) {
            PyErr_Format(PyExc_ValueError, "components must be a bit mask in 0..%ld", (long)HS_COMP_ALL);
            return -1;
        }
        opt.components = (unsigned)c;
    }
    opt.inflow = inflow;
    opt.engine = engine;
    hs_airfoil_t af;
    PyObject *keep[4] = {NULL, NULL, NULL, NULL};
    if (af_o != NULL && af_o != Py_None) {
        if (parse_airfoil(af_o, &af, keep) < 0) {
            for (int i = 0; i < 4; ++i) Py_XDECREF(keep[i]);
            return -1;
        }
        opt.airfoil = &af;
    }
    hs_fuselage_table_t ft;
    PyObject *fkeep = NULL;
    if (fus_o != NULL && fus_o != Py_None) {
        if (parse_fuselage(fus_o, &ft, &fkeep) < 0) {
            for (int i = 0; i < 4; ++i) Py_XDECREF(keep[i]);
            Py_XDECREF(fkeep);
            return -1;
        }
        opt.fuselage = &ft;
    }
    char msg[512];
    hs_model_t *m = NULL;
    int st = hs_model_create(&p, &opt, &m, msg, sizeof msg);
    for (int i = 0; i < 4; ++i) Py_XDECREF(keep[i]);
    Py_XDECREF(fkeep);
    if (st != HS_OK) {
        PyObject *mod = PyType_GetModule(Py_TYPE(self));
        core_state *s = mod ? get_state(mod) : NULL;
        if (st == HS_EPARAM && s != NULL)
            PyErr_SetString(s->ParameterError, msg);
        else
            PyErr_Format(PyExc_RuntimeError, "model creation failed: %s", hs_strerror(st));
        return -1;
    }
    hs_model_free(self->model);
    self->model = m;
    self->nx = hs_model_nx(m);
    PyObject *mod = PyType_GetModule(Py_TYPE(self));
    Py_XINCREF(mod);
    Py_XSETREF(self->module, mod);
    return 0;
}

static void Model_dealloc(ModelObject *self)
{
    PyTypeObject *tp = Py_TYPE(self);
    hs_model_free(self->model);
    Py_XDECREF(self->module);
    tp->tp_free((PyObject *)self);
    Py_DECREF(tp);
}

static int check_model(ModelObject *self)
{
    if (self->model == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Model is not initialised");
        return -1;
    }
    return 0;
}

static PyObject *new_vector(npy_intp n)
{
    return PyArray_SimpleNew(1, &n, NPY_DOUBLE);
}

static PyObject *Model_derivative(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"x", "u", "t", "wind", "force", "moment", "engine_failed", NULL};
    PyObject *xo, *uo, *to = NULL, *wind = NULL, *force = NULL, *moment = NULL, *failed = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OO|$OOOOO:derivative", kwlist,
                                     &xo, &uo, &to, &wind, &force, &moment, &failed))
        return NULL;
    if (check_model(self) < 0) return NULL;
    double x[HS_NX_MAX], t = 0.0;
    hs_input_t in;
    if (get_vector(xo, "x", self->nx, x, STATE_ENTRIES) < 0) return NULL;
    if (get_input(uo, wind, force, moment, failed, &in) < 0) return NULL;
    if (get_finite_double(to, "t", &t) < 0) return NULL;
    PyObject *out = new_vector(self->nx);
    if (out == NULL) return NULL;
    double *xd = (double *)PyArray_DATA((PyArrayObject *)out);
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_derivative(self->model, t, x, &in, xd);
    Py_END_ALLOW_THREADS
    if (st != HS_OK) {
        Py_DECREF(out);
        return raise_status(self->module, st, "derivative");
    }
    return out;
}

static PyObject *Model_step(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"x", "u", "dt", "n", "t", "wind", "force", "moment", "engine_failed", NULL};
    PyObject *xo, *uo, *dto = NULL, *to = NULL, *wind = NULL, *force = NULL, *moment = NULL;
    PyObject *failed = NULL;
    Py_ssize_t n = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OO|On$OOOOO:step", kwlist,
                                     &xo, &uo, &dto, &n, &to, &wind, &force, &moment, &failed))
        return NULL;
    if (check_model(self) < 0) return NULL;
    if (n < 0 || n > 1000000000) {
        PyErr_Format(PyExc_ValueError, "argument 'n' must be in 0..1e9, got %zd", n);
        return NULL;
    }
    double x[HS_NX_MAX], t = 0.0, dt = hs_model_derived(self->model)->dt_default;
    hs_input_t in;
    if (get_vector(xo, "x", self->nx, x, STATE_ENTRIES) < 0) return NULL;
    if (get_input(uo, wind, force, moment, failed, &in) < 0) return NULL;
    if (get_finite_double(to, "t", &t) < 0) return NULL;
    int r = get_finite_double(dto, "dt", &dt);
    if (r < 0) return NULL;
    if (r == 0 && !(dt > 0.0)) {
        PyErr_Format(PyExc_ValueError, "argument 'dt' must be > 0 s, got %R", dto);
        return NULL;
    }
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_step(self->model, &t, x, &in, dt, (int)n);
    Py_END_ALLOW_THREADS
    if (st != HS_OK) {
        core_state *s = get_state(self->module);
        char when[32];
        snprintf(when, sizeof when, "%.6g", t);
        PyErr_Format(s->SimulationError, "step failed at t = %s s: %s (status %d)",
                     when, hs_strerror(st), st);
        return NULL;
    }
    PyObject *out = new_vector(self->nx);
    if (out == NULL) return NULL;
    memcpy(PyArray_DATA((PyArrayObject *)out), x, (size_t)self->nx * sizeof(double));
    return out;
}

static PyObject *vec3(const double v[3])
{
    npy_intp n = 3;
    PyObject *a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    if (a != NULL) memcpy(PyArray_DATA((PyArrayObject *)a), v, 3 * sizeof(double));
    return a;
}

static PyObject *Model_loads(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"x", "u", "t", "wind", "force", "moment", "engine_failed", NULL};
    PyObject *xo, *uo, *to = NULL, *wind = NULL, *force = NULL, *moment = NULL, *failed = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OO|$OOOOO:loads", kwlist,
                                     &xo, &uo, &to, &wind, &force, &moment, &failed))
        return NULL;
    if (check_model(self) < 0) return NULL;
    double x[HS_NX_MAX], t = 0.0;
    hs_input_t in;
    if (get_vector(xo, "x", self->nx, x, STATE_ENTRIES) < 0) return NULL;
    if (get_input(uo, wind, force, moment, failed, &in) < 0) return NULL;
    if (get_finite_double(to, "t", &t) < 0) return NULL;
    hs_loads_t L;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_loads(self->model, t, x, &in, &L);
    Py_END_ALLOW_THREADS
    if (st != HS_OK) return raise_status(self->module, st, "loads");
    PyObject *blades = PyList_New(L.n_b);
    if (blades == NULL) return NULL;
    for (int k = 0; k < L.n_b; ++k) {
        const hs_blade_loads_t *b = &L.blade[k];
        PyObject *d = Py_BuildValue("{s:d,s:d,s:N,s:N,s:d,s:d,s:d,s:d,s:d,s:d}",
            "psi", b->psi, "theta", b->theta, "F_aero", vec3(b->F_aero),
            "M_aero_hub", vec3(b->M_aero_hub), "Q_beta_aero", b->Q_beta_aero,
            "Q_zeta_aero", b->Q_zeta_aero, "Q_beta_grav", b->Q_beta_grav,
            "Q_zeta_grav", b->Q_zeta_grav, "beta_ddot", b->beta_ddot, "zeta_ddot", b->zeta_ddot);
        if (d == NULL) { Py_DECREF(blades); return NULL; }
        PyList_SET_ITEM(blades, k, d);
    }
    npy_intp six = 6;
    PyObject *comps = Py_BuildValue(
        "{s:N,s:N,s:d,s:d,s:O,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:i,s:d,s:O}",
        "F_TR", vec3(L.F_TR), "M_TR", vec3(L.M_TR), "thrust_TR", L.thrust_TR, "power_TR", L.power_TR,
        "converged_TR", L.converged_TR ? Py_True : Py_False,
        "F_fus", vec3(L.F_fus), "M_fus", vec3(L.M_fus), "F_HT", vec3(L.F_HT), "M_HT", vec3(L.M_HT),
        "F_VT", vec3(L.F_VT), "M_VT", vec3(L.M_VT), "F_ground", vec3(L.F_ground),
        "M_ground", vec3(L.M_ground), "ground_contacts", L.ground_contacts, "sink_rate", L.sink_rate,
        "crash", L.crash ? Py_True : Py_False);
    if (comps == NULL) { Py_DECREF(blades); return NULL; }
    PyObject *acc = PyArray_SimpleNew(1, &six, NPY_DOUBLE);
    if (acc == NULL) { Py_DECREF(blades); Py_DECREF(comps); return NULL; }
    memcpy(PyArray_DATA((PyArrayObject *)acc), L.accel_b, sizeof L.accel_b);
    PyObject *res = Py_BuildValue(
        "{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:d,s:d,s:d,s:d,s:N,s:d,s:d,s:d,s:d,s:d,s:N,s:i,s:d,s:N,"
        "s:d,s:d,s:i,s:N,s:N}",
        "F_MR", vec3(L.F_MR), "M_MR", vec3(L.M_MR), "F_MR_aero", vec3(L.F_MR_aero),
        "M_MR_aero_hub", vec3(L.M_MR_aero_hub), "F_MR_inertial", vec3(L.F_MR_inertial),
        "M_MR_inertial_hub", vec3(L.M_MR_inertial_hub), "F_total", vec3(L.F_total),
        "M_total", vec3(L.M_total), "thrust", L.thrust, "torque", L.torque, "power", L.power,
        "C_T", L.C_T, "lambda", vec3(L.lambda), "mu", L.mu, "mu_z", L.mu_z,
        "beta_0", L.beta_0, "beta_1c", L.beta_1c, "beta_1s", L.beta_1s, "accel_b", acc,
        "inflow_iterations", L.inflow_iterations, "k_ground", L.k_ground, "blades", blades,
        "P_shaft", L.P_shaft, "Omega_dot", L.Omega_dot, "engine_mode", L.engine_mode,
        "controls", Py_BuildValue("(dddd)", L.controls[0], L.controls[1], L.controls[2], L.controls[3]),
        "saturated", Py_BuildValue("(iiii)", L.saturated[0], L.saturated[1], L.saturated[2], L.saturated[3]));
    if (res == NULL) { Py_DECREF(comps); return NULL; }
    if (PyDict_Update(res, comps) < 0) { Py_DECREF(res); res = NULL; }
    Py_DECREF(comps);
    if (res != NULL) {   /* whole-vehicle invariants (rotor-body coupling) */
        PyObject *inv = Py_BuildValue("{s:N,s:N,s:d,s:d,s:d}", "momentum_b", vec3(L.momentum_b),
                                      "angmom_b", vec3(L.angmom_b), "kinetic_energy", L.kinetic_energy,
                                      "spring_energy", L.spring_energy, "torque_shaft", L.torque_shaft);
        if (inv == NULL || PyDict_Update(res, inv) < 0) { Py_DECREF(res); res = NULL; }
        Py_XDECREF(inv);
    }
    return res;
}

static PyObject *Model_blade_kinematics(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"x", "u", "k", NULL};
    PyObject *xo, *uo;
    int k = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OOi:blade_kinematics", kwlist, &xo, &uo, &k))
        return NULL;
    if (check_model(self) < 0) return NULL;
    double x[HS_NX_MAX];
    hs_input_t in;
    if (get_vector(xo, "x", self->nx, x, STATE_ENTRIES) < 0) return NULL;
    if (get_input(uo, NULL, NULL, NULL, NULL, &in) < 0) return NULL;
    int nb = hs_model_params(self->model)->N_b;
    if (k < 0 || k >= nb) {
        PyErr_Format(PyExc_ValueError, "argument 'k' must be a blade index in 0..%d, got %d", nb - 1, k);
        return NULL;
    }
    hs_blade_kin_t K;
    int st = hs_blade_kinematics(self->model, x, &in, k, &K);
    if (st != HS_OK) return raise_status(self->module, st, "blade_kinematics");
    npy_intp dims[2] = {3, 3};
    PyObject *T = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (T == NULL) return NULL;
    memcpy(PyArray_DATA((PyArrayObject *)T), K.T_bl, sizeof K.T_bl);
    return Py_BuildValue("{s:d,s:d,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N}",
        "psi", K.psi, "theta", K.theta, "T_bl", T, "P0", vec3(K.P0), "P1", vec3(K.P1),
        "Pd0", vec3(K.Pd0), "Pd1", vec3(K.Pd1), "V0", vec3(K.V0), "V1", vec3(K.V1),
        "dbeta1", vec3(K.dbeta1), "dzeta0", vec3(K.dzeta0), "dzeta1", vec3(K.dzeta1));
}

static PyObject *vec_n(const double *v, npy_intp n)
{
    PyObject *a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    if (a != NULL) memcpy(PyArray_DATA((PyArrayObject *)a), v, (size_t)n * sizeof(double));
    return a;
}

static PyObject *Model_trim(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"V_ned", "pqr", "psi", "altitude", "wind", "autorotation", "guess",
                             "x_guess", "settle_revs", "max_iter", "tol", NULL};
    PyObject *vo, *pqo = NULL, *wo = NULL, *go = NULL, *xgo = NULL;
    double psi = 0.0, alt = 30.0, tol = 1e-4;
    int autorot = 0, revs = 8, maxit = 40;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "O|$OddOpOOiid:trim", kwlist, &vo, &pqo, &psi, &alt,
                                     &wo, &autorot, &go, &xgo, &revs, &maxit, &tol))
        return NULL;
    if (check_model(self) < 0) return NULL;
    hs_trim_spec_t spec;
    hs_trim_spec_default(&spec);
    if (get_vector(vo, "V_ned", 3, spec.V_ned, XYZ) < 0) return NULL;
    if (pqo != NULL && pqo != Py_None && get_vector(pqo, "pqr", 3, spec.pqr, XYZ) < 0) return NULL;
    if (wo != NULL && wo != Py_None && get_vector(wo, "wind", 3, spec.wind_E, XYZ) < 0) return NULL;
    if (go != NULL && go != Py_None) {
        if (get_vector(go, "guess", 7, spec.guess, NULL) < 0) return NULL;
        spec.use_guess = 1;
    }
    if (xgo != NULL && xgo != Py_None) {
        if (get_vector(xgo, "x_guess", self->nx, spec.x_guess, STATE_ENTRIES) < 0) return NULL;
        spec.use_x_guess = 1;
    }
    if (!isfinite(psi) || !isfinite(alt)) {
        PyErr_SetString(PyExc_ValueError, "arguments 'psi' and 'altitude' must be finite");
        return NULL;
    }
    if (revs < 1 || maxit < 1 || !(tol > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "settle_revs and max_iter must be >= 1 and tol > 0");
        return NULL;
    }
    spec.psi = psi;
    spec.altitude = alt;
    spec.autorotation = autorot;
    spec.settle_revs = revs;
    spec.max_iter = maxit;
    spec.tol = tol;
    hs_trim_result_t r;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_trim(self->model, &spec, &r);
    Py_END_ALLOW_THREADS
    if (st != HS_OK && st != HS_ENOCONV) return raise_status(self->module, st, "trim");
    return Py_BuildValue("{s:O,s:N,s:d,s:d,s:d,s:N,s:N,s:d,s:i,s:d,s:d,s:d,s:d,s:N,s:d,s:d,s:d,s:i}",
        "converged", st == HS_OK ? Py_True : Py_False,
        "controls", vec_n(r.controls, 4), "phi", r.phi, "theta", r.theta, "Omega", r.Omega,
        "x", vec_n(r.x, self->nx), "residual", vec_n(r.residual, r.n_unknowns),
        "residual_norm", r.residual_norm, "iterations", r.iterations,
        "power", r.power, "thrust", r.thrust, "torque", r.torque, "power_TR", r.power_TR,
        "lambda", vec3(r.lambda), "beta_0", r.beta_0, "beta_1c", r.beta_1c, "beta_1s", r.beta_1s,
        "at_limit", r.at_limit);
}

static PyObject *Model_periodic_average(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"x", "u", "settle_revs", "hold_omega", "wind", "engine_failed", NULL};
    PyObject *xo, *uo, *wo = NULL, *failed = NULL;
    int revs = 6, hold = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OO|ip$OO:periodic_average", kwlist, &xo, &uo,
                                     &revs, &hold, &wo, &failed))
        return NULL;
    if (check_model(self) < 0) return NULL;
    double x[HS_NX_MAX];
    hs_input_t in;
    if (get_vector(xo, "x", self->nx, x, STATE_ENTRIES) < 0) return NULL;
    if (get_input(uo, wo, NULL, NULL, failed, &in) < 0) return NULL;
    if (revs < 0) {
        PyErr_SetString(PyExc_ValueError, "argument 'settle_revs' must be >= 0");
        return NULL;
    }
    hs_average_t *a = PyMem_Malloc(sizeof *a);
    if (a == NULL) return PyErr_NoMemory();
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_periodic_average(self->model, x, &in, revs, hold, a);
    Py_END_ALLOW_THREADS
    if (st != HS_OK) {
        PyMem_Free(a);
        if (st == HS_EINVAL) {
            PyErr_SetString(PyExc_ValueError, "periodic_average needs a model with the rigid body "
                            "free and a state with Omega > 0");
            return NULL;
        }
        return raise_status(self->module, st, "periodic_average");
    }
    PyObject *res = Py_BuildValue("{s:N,s:N,s:d,s:d,s:d,s:d,s:N,s:N,s:N,s:d,s:d,s:d}",
        "x_start", vec_n(a->x_start, self->nx), "xdot", vec_n(a->xdot, self->nx),
        "power", a->power, "thrust", a->thrust, "torque", a->torque, "power_TR", a->power_TR,
        "F_MR", vec3(a->F_MR), "M_MR", vec3(a->M_MR), "lambda", vec3(a->lambda),
        "beta_0", a->beta_0, "beta_1c", a->beta_1c, "beta_1s", a->beta_1s);
    PyMem_Free(a);
    return res;
}

static PyObject *Model_get_nx(ModelObject *self, void *closure)
{
    (void)closure;
    if (check_model(self) < 0) return NULL;
    return PyLong_FromLong(self->nx);
}

static PyObject *Model_get_params(ModelObject *self, void *closure)
{
    (void)closure;
    if (check_model(self) < 0) return NULL;
    return params_to_dict(hs_model_params(self->model));
}

static PyObject *Model_get_state_names(ModelObject *self, void *closure)
{
    (void)closure;
    if (check_model(self) < 0) return NULL;
    return state_names(hs_model_params(self->model)->N_b);
}

static PyObject *Model_get_derived(ModelObject *self, void *closure)
{
    (void)closure;
    if (check_model(self) < 0) return NULL;
    const hs_derived_t *d = hs_model_derived(self->model);
    npy_intp dims[2] = {3, 3};
    PyObject *Imat = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    PyObject *Iinv = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (Imat == NULL || Iinv == NULL) { Py_XDECREF(Imat); Py_XDECREF(Iinv); return NULL; }
    memcpy(PyArray_DATA((PyArrayObject *)Imat), d->inertia, sizeof d->inertia);
    memcpy(PyArray_DATA((PyArrayObject *)Iinv), d->inertia_inv, sizeof d->inertia_inv);
    PyObject *res = Py_BuildValue(
        "{s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:i,s:N,s:N}",
        "Delta_e", d->Delta_e, "R_bl", d->R_bl, "C0", d->C0, "I_beta", d->I_beta,
        "I_b", d->I_b, "gear_ratio", d->gear_ratio, "sigma", d->sigma,
        "sigma_TR", d->sigma_TR, "speed_of_sound", d->speed_of_sound,
        "dt_default", d->dt_default, "nx", d->nx, "inertia", Imat, "inertia_inv", Iinv);
    if (res != NULL) {   /* the body without the blades (rotor-body coupling) */
        PyObject *IB = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
        if (IB == NULL) { Py_DECREF(res); return NULL; }
        memcpy(PyArray_DATA((PyArrayObject *)IB), d->inertia_body, sizeof d->inertia_body);
        PyObject *body = Py_BuildValue("{s:d,s:N,s:N,s:d}", "mass_body", d->mass_body,
                                       "c_body", vec3(d->c_body), "inertia_body", IB,
                                       "lambda_hub_lag", d->lambda_hub_lag);
        if (body == NULL || PyDict_Update(res, body) < 0) { Py_DECREF(res); res = NULL; }
        Py_XDECREF(body);
    }
    return res;
}

static PyMethodDef Model_methods[] = {
    {"derivative", (PyCFunction)(void (*)(void))Model_derivative, METH_VARARGS | METH_KEYWORDS,
     "derivative(x, u, *, t=0.0, wind=None, force=None, moment=None) -> ndarray (nx,)"},
    {"step", (PyCFunction)(void (*)(void))Model_step, METH_VARARGS | METH_KEYWORDS,
     "step(x, u, dt=None, n=1, *, t=0.0, wind=None, force=None, moment=None) -> ndarray (nx,)"},
    {"blade_kinematics", (PyCFunction)(void (*)(void))Model_blade_kinematics, METH_VARARGS | METH_KEYWORDS,
     "blade_kinematics(x, u, k) -> dict: position, velocity (value at the flap hinge and slope in r), frames"},
    {"trim", (PyCFunction)(void (*)(void))Model_trim, METH_VARARGS | METH_KEYWORDS,
     "trim(V_ned, *, pqr, psi, altitude, wind, autorotation, guess, x_guess, settle_revs, max_iter, tol) -> dict"},
    {"periodic_average", (PyCFunction)(void (*)(void))Model_periodic_average, METH_VARARGS | METH_KEYWORDS,
     "periodic_average(x, u, settle_revs=6, hold_omega=True, *, wind, engine_failed) -> dict"},
    {"loads", (PyCFunction)(void (*)(void))Model_loads, METH_VARARGS | METH_KEYWORDS,
     "loads(x, u, *, t=0.0, wind=None, force=None, moment=None) -> dict of loads and rotor diagnostics"},
    {NULL, NULL, 0, NULL}
};

static PyGetSetDef Model_getset[] = {
    {"nx", (getter)Model_get_nx, NULL, "state dimension", NULL},
    {"params", (getter)Model_get_params, NULL, "parameters as a dict (copy)", NULL},
    {"derived", (getter)Model_get_derived, NULL, "derived constants as a dict (copy)", NULL},
    {"state_names", (getter)Model_get_state_names, NULL, "names of the state entries", NULL},
    {NULL, NULL, NULL, NULL, NULL}
};

/* The slot tables store function pointers in void * (the CPython API's
 * design), a conversion ISO C does not define: silence -Wpedantic here only. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
static PyType_Slot Model_slots[] = {
    {Py_tp_doc, "Model(params=None): immutable C model; params is a dict overriding the T-REX values."},
    {Py_tp_new, PyType_GenericNew},
    {Py_tp_init, (void *)Model_init},
    {Py_tp_dealloc, (void *)Model_dealloc},
    {Py_tp_methods, Model_methods},
    {Py_tp_getset, Model_getset},
    {0, NULL}
};
#pragma GCC diagnostic pop

static PyType_Spec Model_spec = {
    "helisim._core.Model", sizeof(ModelObject), 0,
    Py_TPFLAGS_DEFAULT | Py_TPFLAGS_IMMUTABLETYPE, Model_slots
};

/* ----------------------------------------------------------- Dryden type */
typedef struct {
    PyObject_HEAD
    hs_dryden_t d;
    int ready;
} DrydenObject;

static int Dryden_init(DrydenObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"seed", NULL};
    unsigned long long seed = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "K:Dryden", kwlist, &seed)) return -1;
    if (hs_dryden_init(&self->d, (uint64_t)seed) != HS_OK) {
        PyErr_SetString(PyExc_RuntimeError, "hs_dryden_init failed");
        return -1;
    }
    self->ready = 1;
    return 0;
}

static int dryden_ready(DrydenObject *self)
{
    if (!self->ready) {
        PyErr_SetString(PyExc_RuntimeError, "Dryden is not initialised");
        return -1;
    }
    return 0;
}

static PyObject *Dryden_set_low_altitude(DrydenObject *self, PyObject *args)
{
    double h, W20;
    if (!PyArg_ParseTuple(args, "dd:set_low_altitude", &h, &W20)) return NULL;
    if (dryden_ready(self) < 0) return NULL;
    if (!isfinite(h) || !isfinite(W20) || W20 < 0.0) {
        PyErr_Format(PyExc_ValueError, "arguments 'altitude' and 'W20' must be finite, W20 >= 0 m/s");
        return NULL;
    }
    int st = hs_dryden_set(&self->d, h, W20);
    if (st != HS_OK) {
        PyErr_Format(PyExc_ValueError, "set_low_altitude: %s", hs_strerror(st));
        return NULL;
    }
    Py_RETURN_NONE;
}

static PyObject *Dryden_set_params(DrydenObject *self, PyObject *args)
{
    PyObject *so, *Lo;
    if (!PyArg_ParseTuple(args, "OO:set_params", &so, &Lo)) return NULL;
    if (dryden_ready(self) < 0) return NULL;
    double sg[3], L[3];
    if (get_vector(so, "sigma", 3, sg, XYZ) < 0 || get_vector(Lo, "L", 3, L, XYZ) < 0) return NULL;
    for (int i = 0; i < 3; ++i)
        if (sg[i] < 0.0 || !(L[i] > 0.0)) {
            PyErr_SetString(PyExc_ValueError, "argument 'sigma' must be >= 0 m/s and 'L' > 0 m");
            return NULL;
        }
    int st = hs_dryden_set_params(&self->d, sg, L);
    if (st != HS_OK) {
        PyErr_Format(PyExc_ValueError, "set_params: %s", hs_strerror(st));
        return NULL;
    }
    Py_RETURN_NONE;
}

static PyObject *Dryden_step(DrydenObject *self, PyObject *args)
{
    double V, dt;
    if (!PyArg_ParseTuple(args, "dd:step", &V, &dt)) return NULL;
    if (dryden_ready(self) < 0) return NULL;
    if (!isfinite(V) || !(dt > 0.0) || !isfinite(dt)) {
        PyErr_SetString(PyExc_ValueError, "argument 'airspeed' must be finite and 'dt' finite > 0 s");
        return NULL;
    }
    double g[3];
    int st = hs_dryden_step(&self->d, V, dt, g);
    if (st != HS_OK) {
        PyErr_Format(PyExc_ValueError, "step: %s", hs_strerror(st));
        return NULL;
    }
    return vec3(g);
}

static PyObject *Dryden_get_params(DrydenObject *self, void *closure)
{
    (void)closure;
    if (dryden_ready(self) < 0) return NULL;
    double sg[3], L[3];
    hs_dryden_get_params(&self->d, sg, L);
    return Py_BuildValue("(NN)", vec3(sg), vec3(L));
}

static void Dryden_dealloc(DrydenObject *self)
{
    PyTypeObject *tp = Py_TYPE(self);
    tp->tp_free((PyObject *)self);
    Py_DECREF(tp);
}

static PyMethodDef Dryden_methods[] = {
    {"set_low_altitude", (PyCFunction)Dryden_set_low_altitude, METH_VARARGS,
     "set_low_altitude(altitude [m], W20 [m/s]): MIL-F-8785C low-altitude intensities and scales"},
    {"set_params", (PyCFunction)Dryden_set_params, METH_VARARGS,
     "set_params(sigma (3,) [m/s], L (3,) [m]): intensities and scales of u, v, w"},
    {"step", (PyCFunction)Dryden_step, METH_VARARGS,
     "step(airspeed [m/s], dt [s]) -> gust (u_g, v_g, w_g) [m/s] in turbulence axes"},
    {NULL, NULL, 0, NULL}
};

static PyGetSetDef Dryden_getset[] = {
    {"params", (getter)Dryden_get_params, NULL, "(sigma, L) arrays", NULL},
    {NULL, NULL, NULL, NULL, NULL}
};

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
static PyType_Slot Dryden_slots[] = {
    {Py_tp_doc, "Dryden(seed): per-vehicle Dryden turbulence generator (MIL-F-8785C)."},
    {Py_tp_new, PyType_GenericNew},
    {Py_tp_init, (void *)Dryden_init},
    {Py_tp_dealloc, (void *)Dryden_dealloc},
    {Py_tp_methods, Dryden_methods},
    {Py_tp_getset, Dryden_getset},
    {0, NULL}
};
#pragma GCC diagnostic pop

static PyType_Spec Dryden_spec = {
    "helisim._core.Dryden", sizeof(DrydenObject), 0,
    Py_TPFLAGS_DEFAULT | Py_TPFLAGS_IMMUTABLETYPE, Dryden_slots
};

/* ------------------------------------------------------------ Batch type
 * N vehicles on one Model (csrc/batch.c).  The state, time, status and
 * "which" arrays are NumPy views of the batch's C memory that keep the Batch
 * object alive.  A Batch is initialised once (a second __init__ is refused,
 * so the memory behind existing views is never freed early); a busy flag,
 * set while the GIL is released, refuses a concurrent step or reset. */
typedef struct {
    PyObject_HEAD
    hs_batch_t *batch;
    PyObject *model_obj;        /* the ModelObject, kept alive */
    const hs_model_t *model;    /* its hs_model_t when the batch was made */
    PyObject *module;
    int n, nx;
    int busy;
} BatchObject;

static int Batch_init(BatchObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"model", "n", "threads", NULL};
    PyObject *mo;
    Py_ssize_t n, threads = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "On|n:Batch", kwlist, &mo, &n, &threads))
        return -1;
    if (self->batch != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Batch is already initialised (create a new Batch instead)");
        return -1;
    }
    PyObject *mod = PyType_GetModule(Py_TYPE(self));
    if (mod == NULL) return -1;
    core_state *s = get_state(mod);
    if (!PyObject_TypeCheck(mo, s->ModelType)) {
        PyErr_Format(PyExc_TypeError, "argument 'model' must be a helisim._core.Model, got %s",
                     Py_TYPE(mo)->tp_name);
        return -1;
    }
    ModelObject *model = (ModelObject *)mo;
    if (check_model(model) < 0) return -1;
    if (n < 1 || n > 100000000) {
        PyErr_Format(PyExc_ValueError, "argument 'n' must be in 1..1e8 vehicles, got %zd", n);
        return -1;
    }
    if (threads < 0 || threads > 1024) {
        PyErr_Format(PyExc_ValueError, "argument 'threads' must be in 0..1024 (0: one per CPU), got %zd",
                     threads);
        return -1;
    }
    hs_batch_t *b = NULL;
    int st = hs_batch_create(model->model, (int)n, (int)threads, &b);
    if (st != HS_OK) {
        if (st == HS_ENOMEM) PyErr_Format(PyExc_MemoryError, "cannot allocate a batch of %zd vehicles", n);
        else PyErr_Format(PyExc_ValueError, "hs_batch_create: %s", hs_strerror(st));
        return -1;
    }
    self->batch = b;
    Py_INCREF(mo);
    self->model_obj = mo;
    self->model = model->model;
    Py_INCREF(mod);
    self->module = mod;
    self->n = (int)n;
    self->nx = hs_batch_nx(b);
    return 0;
}

static void Batch_dealloc(BatchObject *self)
{
    PyTypeObject *tp = Py_TYPE(self);
    hs_batch_free(self->batch);
    Py_XDECREF(self->model_obj);
    Py_XDECREF(self->module);
    tp->tp_free((PyObject *)self);
    Py_DECREF(tp);
}

static int batch_ready(BatchObject *self)
{
    if (self->batch == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Batch is not initialised");
        return -1;
    }
    if (((ModelObject *)self->model_obj)->model != self->model) {
        PyErr_SetString(PyExc_RuntimeError, "the Model under this Batch was re-initialised; create a new Batch");
        return -1;
    }
    if (self->busy) {
        PyErr_SetString(PyExc_RuntimeError, "Batch is busy: another thread is stepping or resetting it");
        return -1;
    }
    return 0;
}

static PyObject *shape_tuple(PyArrayObject *a)
{
    PyObject *shape = PyTuple_New(PyArray_NDIM(a));
    if (shape != NULL)
        for (int i = 0; i < PyArray_NDIM(a); ++i)
            PyTuple_SET_ITEM(shape, i, PyLong_FromSsize_t(PyArray_DIM(a, i)));
    return shape;
}

/* obj -> a new C-contiguous array of type `type` and shape (rows,) when
 * cols == 0, else (rows, cols); safe casts only (non-contiguous input is
 * copied); float64 entries must be finite (the message names the row and the
 * column).  NULL with an exception naming `arg` otherwise. */
static PyArrayObject *get_rows(PyObject *obj, const char *arg, int type, npy_intp rows, npy_intp cols,
                               const char *const *colnames)
{
    PyArrayObject *a = (PyArrayObject *)PyArray_FromAny(obj, PyArray_DescrFromType(type), 0, 0,
                                                        NPY_ARRAY_IN_ARRAY, NULL);
    if (a == NULL) {
        if (PyErr_ExceptionMatches(PyExc_TypeError) || PyErr_ExceptionMatches(PyExc_ValueError)) {
            PyObject *et, *ev, *tb;
            PyErr_Fetch(&et, &ev, &tb);
            PyErr_Format(PyExc_TypeError, "argument '%s' must be convertible to %s without loss (%S)",
                         arg, type == NPY_DOUBLE ? "float64" : "int32 (bool or int)", ev ? ev : Py_None);
            Py_XDECREF(et); Py_XDECREF(ev); Py_XDECREF(tb);
        }
        return NULL;
    }
    const int ndim = cols == 0 ? 1 : 2;
    if (PyArray_NDIM(a) != ndim || PyArray_DIM(a, 0) != rows || (ndim == 2 && PyArray_DIM(a, 1) != cols)) {
        PyObject *shape = shape_tuple(a);
        if (ndim == 1)
            PyErr_Format(PyExc_ValueError, "argument '%s' must have shape (%zd,), got %S",
                         arg, (Py_ssize_t)rows, shape ? shape : Py_None);
        else
            PyErr_Format(PyExc_ValueError, "argument '%s' must have shape (%zd, %zd), got %S",
                         arg, (Py_ssize_t)rows, (Py_ssize_t)cols, shape ? shape : Py_None);
        Py_XDECREF(shape);
        Py_DECREF(a);
        return NULL;
    }
    if (type == NPY_DOUBLE) {
        const double *d = (const double *)PyArray_DATA(a);
        const npy_intp nc = cols == 0 ? 1 : cols;
        for (npy_intp i = 0; i < rows * nc; ++i)
            if (!isfinite(d[i])) {
                char val[32], nbuf[24];
                snprintf(val, sizeof val, "%g", d[i]);
                const npy_intp r = i / nc, c = i % nc;
                const char *cn = colnames == STATE_ENTRIES ? state_entry_name(c, nbuf)
                               : colnames != NULL ? colnames[c] : "";
                PyErr_Format(PyExc_ValueError, "argument '%s' must be finite: entry [%zd, %zd] ('%s') is %s",
                             arg, (Py_ssize_t)r, (Py_ssize_t)c, cn, val);
                Py_DECREF(a);
                return NULL;
            }
    }
    return a;
}

static PyObject *Batch_step(BatchObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"controls", "n", "dt", "wind", "force", "moment", "engine_failed", "active",
                             NULL};
    PyObject *uo, *dto = NULL, *wo = NULL, *fo = NULL, *mo = NULL, *eo = NULL, *ao = NULL;
    Py_ssize_t nsteps = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "O|n$OOOOOO:step", kwlist,
                                     &uo, &nsteps, &dto, &wo, &fo, &mo, &eo, &ao))
        return NULL;
    if (batch_ready(self) < 0) return NULL;
    if (nsteps < 0 || nsteps > 1000000000) {
        PyErr_Format(PyExc_ValueError, "argument 'n' must be in 0..1e9, got %zd", nsteps);
        return NULL;
    }
    double dt = 0.0;
    int r = get_finite_double(dto, "dt", &dt);
    if (r < 0) return NULL;
    if (r == 0 && !(dt > 0.0)) {
        PyErr_Format(PyExc_ValueError, "argument 'dt' must be > 0 s, got %R", dto);
        return NULL;
    }
    const npy_intp n = self->n;
    PyArrayObject *u = NULL, *w = NULL, *f = NULL, *m = NULL, *e = NULL, *a = NULL;
    PyObject *result = NULL;
    u = get_rows(uo, "controls", NPY_DOUBLE, n, HS_NU, CONTROL_NAMES);
    if (u == NULL) goto done;
    if (wo != NULL && wo != Py_None && (w = get_rows(wo, "wind", NPY_DOUBLE, n, 3, XYZ)) == NULL) goto done;
    if (fo != NULL && fo != Py_None && (f = get_rows(fo, "force", NPY_DOUBLE, n, 3, XYZ)) == NULL) goto done;
    if (mo != NULL && mo != Py_None && (m = get_rows(mo, "moment", NPY_DOUBLE, n, 3, XYZ)) == NULL) goto done;
    if (eo != NULL && eo != Py_None && (e = get_rows(eo, "engine_failed", NPY_INT, n, 0, NULL)) == NULL)
        goto done;
    if (ao != NULL && ao != Py_None && (a = get_rows(ao, "active", NPY_INT, n, 0, NULL)) == NULL)
        goto done;
    int st, nfail = 0;
    self->busy = 1;
    Py_BEGIN_ALLOW_THREADS
    st = hs_batch_step(self->batch, (const double *)PyArray_DATA(u),
                       w ? (const double *)PyArray_DATA(w) : NULL,
                       f ? (const double *)PyArray_DATA(f) : NULL,
                       m ? (const double *)PyArray_DATA(m) : NULL,
                       e ? (const int *)PyArray_DATA(e) : NULL,
                       a ? (const int *)PyArray_DATA(a) : NULL, dt, (int)nsteps, &nfail);
    Py_END_ALLOW_THREADS
    self->busy = 0;
    if (st != HS_OK) {
        raise_status(self->module, st, "batch step");
        goto done;
    }
    result = PyLong_FromLong(nfail);
done:
    Py_XDECREF(u); Py_XDECREF(w); Py_XDECREF(f); Py_XDECREF(m); Py_XDECREF(e); Py_XDECREF(a);
    return result;
}

/* reset(index, states=None, t=None): restart the vehicles index (k,) from
 * states (k, nx) (None: keep their states) at times t (k,) (None: 0). */
static PyObject *Batch_reset(BatchObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"index", "states", "t", NULL};
    PyObject *io, *xo = Py_None, *to = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "O|OO:reset", kwlist, &io, &xo, &to)) return NULL;
    if (batch_ready(self) < 0) return NULL;
    PyArrayObject *idx = (PyArrayObject *)PyArray_FromAny(io, PyArray_DescrFromType(NPY_INTP), 1, 1,
                                                          NPY_ARRAY_IN_ARRAY, NULL);
    if (idx == NULL) {
        PyErr_Clear();
        PyErr_SetString(PyExc_TypeError, "argument 'index' must be a 1-d array of vehicle indices (int)");
        return NULL;
    }
    const npy_intp k = PyArray_DIM(idx, 0);
    const npy_intp *ip = (const npy_intp *)PyArray_DATA(idx);
    PyArrayObject *x = NULL, *t = NULL;
    PyObject *result = NULL;
    for (npy_intp j = 0; j < k; ++j)
        if (ip[j] < 0 || ip[j] >= self->n) {
            PyErr_Format(PyExc_IndexError, "argument 'index': vehicle %zd is out of range 0..%d",
                         (Py_ssize_t)ip[j], self->n - 1);
            goto done;
        }
    if (xo != Py_None && (x = get_rows(xo, "states", NPY_DOUBLE, k, self->nx, STATE_ENTRIES)) == NULL)
        goto done;
    if (to != Py_None && (t = get_rows(to, "t", NPY_DOUBLE, k, 0, NULL)) == NULL) goto done;
    for (npy_intp j = 0; j < k; ++j) {
        const double *xj = x ? (const double *)PyArray_DATA(x) + j * self->nx : NULL;
        const double tj = t ? ((const double *)PyArray_DATA(t))[j] : 0.0;
        if (hs_batch_reset(self->batch, (int)ip[j], xj, tj) != HS_OK) {
            PyErr_SetString(PyExc_ValueError, "reset: invalid state or time");
            goto done;
        }
    }
    Py_INCREF(Py_None);
    result = Py_None;
done:
    Py_DECREF(idx); Py_XDECREF(x); Py_XDECREF(t);
    return result;
}

/* periodic_average(controls, settle_revs, hold_omega=True, *, wind=None,
 * engine_failed=None) -> (xdot (n, nx), power (n,), status (n,)): the
 * revolution averages of every vehicle (hs_batch_periodic_average), its state
 * advanced to the end of the averaged revolution. */
static PyObject *Batch_periodic_average(BatchObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"controls", "settle_revs", "hold_omega", "wind", "engine_failed", NULL};
    PyObject *uo, *wo = NULL, *eo = NULL;
    int revs, hold = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "Oi|p$OO:periodic_average", kwlist, &uo, &revs, &hold,
                                     &wo, &eo))
        return NULL;
    if (batch_ready(self) < 0) return NULL;
    if (revs < 0) {
        PyErr_SetString(PyExc_ValueError, "argument 'settle_revs' must be >= 0");
        return NULL;
    }
    const npy_intp n = self->n;
    PyArrayObject *u = NULL, *w = NULL, *e = NULL;
    PyObject *xd = NULL, *pw = NULL, *so = NULL, *result = NULL;
    hs_average_t *avg = NULL;
    u = get_rows(uo, "controls", NPY_DOUBLE, n, HS_NU, CONTROL_NAMES);
    if (u == NULL) goto done;
    if (wo != NULL && wo != Py_None && (w = get_rows(wo, "wind", NPY_DOUBLE, n, 3, XYZ)) == NULL) goto done;
    if (eo != NULL && eo != Py_None && (e = get_rows(eo, "engine_failed", NPY_INT, n, 0, NULL)) == NULL)
        goto done;
    npy_intp dims[2] = {n, self->nx};
    xd = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    pw = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    so = PyArray_SimpleNew(1, dims, NPY_INT);
    avg = PyMem_Malloc((size_t)n * sizeof *avg);
    if (xd == NULL || pw == NULL || so == NULL || avg == NULL) {
        if (avg == NULL) PyErr_NoMemory();
        goto done;
    }
    int st;
    self->busy = 1;
    Py_BEGIN_ALLOW_THREADS
    st = hs_batch_periodic_average(self->batch, (const double *)PyArray_DATA(u),
                                   w ? (const double *)PyArray_DATA(w) : NULL,
                                   e ? (const int *)PyArray_DATA(e) : NULL, revs, hold, avg,
                                   (int *)PyArray_DATA((PyArrayObject *)so));
    Py_END_ALLOW_THREADS
    self->busy = 0;
    if (st != HS_OK) {
        raise_status(self->module, st, "batch periodic_average");
        goto done;
    }
    for (npy_intp i = 0; i < n; ++i) {
        memcpy((double *)PyArray_DATA((PyArrayObject *)xd) + i * self->nx, avg[i].xdot,
               (size_t)self->nx * sizeof(double));
        ((double *)PyArray_DATA((PyArrayObject *)pw))[i] = avg[i].power;
    }
    result = Py_BuildValue("(OOO)", xd, pw, so);
done:
    PyMem_Free(avg);
    Py_XDECREF(u); Py_XDECREF(w); Py_XDECREF(e);
    Py_XDECREF(xd); Py_XDECREF(pw); Py_XDECREF(so);
    return result;
}

/* A view of batch memory (1-d (n,) or 2-d (n, nx)) that keeps self alive. */
static PyObject *batch_view(BatchObject *self, void *data, int type, int ndim, int writable)
{
    if (self->batch == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Batch is not initialised");
        return NULL;
    }
    npy_intp dims[2] = {self->n, self->nx};
    PyObject *a = PyArray_New(&PyArray_Type, ndim, dims, type, NULL, data, 0,
                              NPY_ARRAY_CARRAY, NULL);
    if (a == NULL) return NULL;
    if (!writable) PyArray_CLEARFLAGS((PyArrayObject *)a, NPY_ARRAY_WRITEABLE);
    Py_INCREF(self);
    if (PyArray_SetBaseObject((PyArrayObject *)a, (PyObject *)self) < 0) {
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

static PyObject *Batch_get_state(BatchObject *self, void *c)
{
    (void)c;
    return batch_view(self, self->batch ? hs_batch_state(self->batch) : NULL, NPY_DOUBLE, 2, 1);
}
static PyObject *Batch_get_time(BatchObject *self, void *c)
{
    (void)c;
    return batch_view(self, self->batch ? hs_batch_time(self->batch) : NULL, NPY_DOUBLE, 1, 1);
}
static PyObject *Batch_get_status(BatchObject *self, void *c)
{
    (void)c;
    return batch_view(self, self->batch ? (void *)hs_batch_status(self->batch) : NULL, NPY_INT, 1, 0);
}
static PyObject *Batch_get_which(BatchObject *self, void *c)
{
    (void)c;
    return batch_view(self, self->batch ? (void *)hs_batch_which(self->batch) : NULL, NPY_INT, 1, 0);
}
static PyObject *Batch_get_n(BatchObject *self, void *c) { (void)c; return PyLong_FromLong(self->n); }
static PyObject *Batch_get_nx(BatchObject *self, void *c) { (void)c; return PyLong_FromLong(self->nx); }
static PyObject *Batch_get_threads(BatchObject *self, void *c)
{
    (void)c;
    return PyLong_FromLong(hs_batch_threads(self->batch));
}

static PyMethodDef Batch_methods[] = {
    {"step", (PyCFunction)(void (*)(void))Batch_step, METH_VARARGS | METH_KEYWORDS,
     "step(controls, n=1, *, dt=None, wind=None, force=None, moment=None, engine_failed=None, active=None) -> "
     "number of stopped vehicles"},
    {"reset", (PyCFunction)(void (*)(void))Batch_reset, METH_VARARGS | METH_KEYWORDS,
     "reset(index, states=None, t=None): restart the vehicles index with status OK"},
    {"periodic_average", (PyCFunction)(void (*)(void))Batch_periodic_average, METH_VARARGS | METH_KEYWORDS,
     "periodic_average(controls, settle_revs, hold_omega=True, *, wind=None, engine_failed=None) -> "
     "(xdot (n, nx), power (n,), status (n,)): revolution averages of every vehicle, concurrently"},
    {NULL, NULL, 0, NULL}
};

static PyGetSetDef Batch_getset[] = {
    {"state", (getter)Batch_get_state, NULL, "(n, nx) float64 view of the states (writable)", NULL},
    {"time", (getter)Batch_get_time, NULL, "(n,) float64 view of the times [s] (writable)", NULL},
    {"status", (getter)Batch_get_status, NULL, "(n,) int32 read-only view of the statuses (hs_status)", NULL},
    {"which", (getter)Batch_get_which, NULL, "(n,) int32 read-only view: state index named by a failure, -1", NULL},
    {"n", (getter)Batch_get_n, NULL, "number of vehicles", NULL},
    {"nx", (getter)Batch_get_nx, NULL, "state length of one vehicle", NULL},
    {"threads", (getter)Batch_get_threads, NULL, "threads used by step (the caller's included)", NULL},
    {NULL, NULL, NULL, NULL, NULL}
};

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
static PyType_Slot Batch_slots[] = {
    {Py_tp_doc, "Batch(model, n, threads=0): n vehicles on one Model, stepped in C by a thread pool."},
    {Py_tp_new, PyType_GenericNew},
    {Py_tp_init, (void *)Batch_init},
    {Py_tp_dealloc, (void *)Batch_dealloc},
    {Py_tp_methods, Batch_methods},
    {Py_tp_getset, Batch_getset},
    {0, NULL}
};
#pragma GCC diagnostic pop

static PyType_Spec Batch_spec = {
    "helisim._core.Batch", sizeof(BatchObject), 0,
    Py_TPFLAGS_DEFAULT | Py_TPFLAGS_IMMUTABLETYPE, Batch_slots
};

/* ------------------------------------------------------ module functions */
static PyObject *core_param_table(PyObject *module, PyObject *noargs)
{
    (void)module; (void)noargs;
    int n = hs_param_count();
    PyObject *t = PyTuple_New(n);
    if (t == NULL) return NULL;
    for (int i = 0; i < n; ++i) {
        const hs_param_info_t *p = hs_param_info(i);
        PyObject *e = Py_BuildValue("(sssss)", p->name, p->unit, p->group, p->doc,
                                    p->kind == HS_PARAM_INT ? "int" : "float");
        if (e == NULL) { Py_DECREF(t); return NULL; }
        PyTuple_SET_ITEM(t, i, e);
    }
    return t;
}

static PyObject *core_trex_params(PyObject *module, PyObject *noargs)
{
    (void)module; (void)noargs;
    hs_params_t p;
    hs_params_trex(&p);
    return params_to_dict(&p);
}

static PyObject *core_validate_params(PyObject *module, PyObject *dict)
{
    hs_params_t p;
    if (params_from_dict(dict, &p) < 0) return NULL;
    char msg[512];
    if (hs_params_validate(&p, msg, sizeof msg) != HS_OK) {
        PyErr_SetString(get_state(module)->ParameterError, msg);
        return NULL;
    }
    Py_RETURN_NONE;
}

static PyObject *core_T_ob(PyObject *module, PyObject *args)
{
    (void)module;
    double phi, theta, psi;
    if (!PyArg_ParseTuple(args, "ddd:T_ob", &phi, &theta, &psi)) return NULL;
    npy_intp dims[2] = {3, 3};
    PyObject *out = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (out == NULL) return NULL;
    hs_T_ob(phi, theta, psi, (double *)PyArray_DATA((PyArrayObject *)out));
    return out;
}

static PyObject *core_linsolve(PyObject *module, PyObject *args)
{
    (void)module;
    PyObject *Ao, *bo;
    if (!PyArg_ParseTuple(args, "OO:linsolve", &Ao, &bo)) return NULL;
    PyArrayObject *A = (PyArrayObject *)PyArray_FromAny(
        Ao, PyArray_DescrFromType(NPY_DOUBLE), 2, 2, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ENSURECOPY, NULL);
    if (A == NULL) return NULL;
    PyArrayObject *b = (PyArrayObject *)PyArray_FromAny(
        bo, PyArray_DescrFromType(NPY_DOUBLE), 1, 1, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ENSURECOPY, NULL);
    if (b == NULL) { Py_DECREF(A); return NULL; }
    npy_intp n = PyArray_DIM(A, 0);
    if (PyArray_DIM(A, 1) != n || PyArray_DIM(b, 0) != n || n < 1 || n > 64) {
        PyErr_SetString(PyExc_ValueError, "linsolve needs A of shape (n, n) and b of shape (n,), 1 <= n <= 64");
        Py_DECREF(A); Py_DECREF(b);
        return NULL;
    }
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_linalg_solve((int)n, 1, (double *)PyArray_DATA(A), (double *)PyArray_DATA(b));
    Py_END_ALLOW_THREADS
    Py_DECREF(A);
    if (st != HS_OK) {
        Py_DECREF(b);
        if (st == HS_ESINGULAR) {
            PyErr_SetString(PyExc_ValueError, "linsolve: matrix 'A' is singular");
            return NULL;
        }
        return raise_status(module, st, "linsolve");
    }
    return (PyObject *)b;
}

static PyObject *core_eig(PyObject *module, PyObject *arg)
{
    (void)module;
    PyArrayObject *A = (PyArrayObject *)PyArray_FromAny(
        arg, PyArray_DescrFromType(NPY_DOUBLE), 2, 2, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ENSURECOPY, NULL);
    if (A == NULL) return NULL;
    npy_intp n = PyArray_DIM(A, 0);
    if (PyArray_DIM(A, 1) != n || n < 1 || n > 64) {
        Py_DECREF(A);
        PyErr_SetString(PyExc_ValueError, "eig needs a square matrix 'A', 1 <= n <= 64");
        return NULL;
    }
    const double *d = (const double *)PyArray_DATA(A);
    for (npy_intp i = 0; i < n * n; ++i)
        if (!isfinite(d[i])) {
            Py_DECREF(A);
            PyErr_SetString(PyExc_ValueError, "matrix 'A' must be finite");
            return NULL;
        }
    npy_intp dims[2] = {n, n};
    PyObject *wr = PyArray_SimpleNew(1, &n, NPY_DOUBLE), *wi = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    PyObject *vr = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (wr == NULL || wi == NULL || vr == NULL) {
        Py_DECREF(A); Py_XDECREF(wr); Py_XDECREF(wi); Py_XDECREF(vr);
        return NULL;
    }
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_linalg_eig((int)n, (double *)PyArray_DATA(A), (double *)PyArray_DATA((PyArrayObject *)wr),
                       (double *)PyArray_DATA((PyArrayObject *)wi), (double *)PyArray_DATA((PyArrayObject *)vr));
    Py_END_ALLOW_THREADS
    Py_DECREF(A);
    if (st != HS_OK) {
        Py_DECREF(wr); Py_DECREF(wi); Py_DECREF(vr);
        PyErr_Format(PyExc_ValueError, "eig: %s", hs_strerror(st));
        return NULL;
    }
    return Py_BuildValue("(NNN)", wr, wi, vr);
}

static PyObject *core_strerror(PyObject *module, PyObject *arg)
{
    (void)module;
    long st = PyLong_AsLong(arg);
    if (st == -1 && PyErr_Occurred()) return NULL;
    return PyUnicode_FromString(hs_strerror((int)st));
}

static PyMethodDef core_methods[] = {
    {"param_table", core_param_table, METH_NOARGS,
     "param_table() -> tuple of (name, unit, group, doc, kind) for every parameter"},
    {"trex_params", core_trex_params, METH_NOARGS, "trex_params() -> dict of the built-in T-REX values"},
    {"validate_params", core_validate_params, METH_O,
     "validate_params(dict) -> None; raises ParameterError naming the parameter and the rule"},
    {"T_ob", core_T_ob, METH_VARARGS, "T_ob(phi, theta, psi) -> (3, 3) body-to-F_o rotation (Eq. 5)"},
    {"linsolve", core_linsolve, METH_VARARGS, "linsolve(A, b) -> x solving A x = b with LAPACKE dgesv"},
    {"strerror", core_strerror, METH_O, "strerror(status) -> explanation of a C status code"},
    {"eig", core_eig, METH_O, "eig(A) -> (wr, wi, vr): eigenvalues and right eigenvectors (LAPACKE dgeev)"},
    {NULL, NULL, 0, NULL}
};

/* ---------------------------------------------------------- module setup */
/* PyModule_Add (3.13) for older Pythons: steals the reference to v */
static int add_steal(PyObject *m, const char *name, PyObject *v)
{
    if (v == NULL) return -1;
    int r = PyModule_AddObjectRef(m, name, v);
    Py_DECREF(v);
    return r;
}

static int add_int(PyObject *m, const char *name, long v)
{
    return PyModule_AddIntConstant(m, name, v);
}

static int core_exec(PyObject *m)
{
    if (PyArray_ImportNumPyAPI() < 0) return -1;
    core_state *s = get_state(m);
    s->HelisimError = PyErr_NewExceptionWithDoc(
        "helisim._core.HelisimError", "Base class of helisim errors.", NULL, NULL);
    if (s->HelisimError == NULL) return -1;
    PyObject *bases = PyTuple_Pack(2, s->HelisimError, PyExc_ValueError);
    if (bases == NULL) return -1;
    s->ParameterError = PyErr_NewExceptionWithDoc(
        "helisim._core.ParameterError", "A model parameter breaks its rule (a ValueError).", bases, NULL);
    Py_DECREF(bases);
    if (s->ParameterError == NULL) return -1;
    bases = PyTuple_Pack(2, s->HelisimError, PyExc_RuntimeError);
    if (bases == NULL) return -1;
    s->SimulationError = PyErr_NewExceptionWithDoc(
        "helisim._core.SimulationError",
        "The simulation cannot continue: non-finite state or singular configuration (a RuntimeError).",
        bases, NULL);
    Py_DECREF(bases);
    if (s->SimulationError == NULL) return -1;
    if (PyModule_AddObjectRef(m, "HelisimError", s->HelisimError) < 0) return -1;
    if (PyModule_AddObjectRef(m, "ParameterError", s->ParameterError) < 0) return -1;
    if (PyModule_AddObjectRef(m, "SimulationError", s->SimulationError) < 0) return -1;

    s->ModelType = (PyTypeObject *)PyType_FromModuleAndSpec(m, &Model_spec, NULL);
    if (s->ModelType == NULL) return -1;
    if (PyModule_AddType(m, s->ModelType) < 0) return -1;
    s->DrydenType = (PyTypeObject *)PyType_FromModuleAndSpec(m, &Dryden_spec, NULL);
    if (s->DrydenType == NULL) return -1;
    if (PyModule_AddType(m, s->DrydenType) < 0) return -1;
    PyObject *batch_type = PyType_FromModuleAndSpec(m, &Batch_spec, NULL);
    if (batch_type == NULL) return -1;
    int batch_added = PyModule_AddType(m, (PyTypeObject *)batch_type);
    Py_DECREF(batch_type);
    if (batch_added < 0) return -1;

    PyObject *names = state_names(2);
    if (names == NULL) return -1;
    PyObject *fixed = PyTuple_GetSlice(names, 0, HS_X_BLADE0);
    Py_DECREF(names);
    if (add_steal(m, "FIXED_STATE_NAMES", fixed) < 0) return -1;
    PyObject *bl = Py_BuildValue("(ssss)", BLADE_NAMES[0], BLADE_NAMES[1], BLADE_NAMES[2], BLADE_NAMES[3]);
    if (add_steal(m, "BLADE_STATE_NAMES", bl) < 0) return -1;
    PyObject *cn = Py_BuildValue("(ssss)", CONTROL_NAMES[0], CONTROL_NAMES[1], CONTROL_NAMES[2], CONTROL_NAMES[3]);
    if (add_steal(m, "CONTROL_NAMES", cn) < 0) return -1;
    if (add_int(m, "COMP_ROTOR_DYNAMICS", HS_COMP_ROTOR_DYNAMICS) < 0
        || add_int(m, "COMP_ROTOR_AERO", HS_COMP_ROTOR_AERO) < 0
        || add_int(m, "COMP_ROTOR_LOADS", HS_COMP_ROTOR_LOADS) < 0
        || add_int(m, "COMP_RIGID_BODY", HS_COMP_RIGID_BODY) < 0
        || add_int(m, "COMP_GROUND_EFFECT", HS_COMP_GROUND_EFFECT) < 0
        || add_int(m, "INFLOW_DYNAMIC", HS_INFLOW_DYNAMIC) < 0
        || add_int(m, "INFLOW_UNIFORM", HS_INFLOW_UNIFORM) < 0
        || add_int(m, "COMP_ACTUATORS", HS_COMP_ACTUATORS) < 0
        || add_int(m, "COMP_TAIL_ROTOR", HS_COMP_TAIL_ROTOR) < 0
        || add_int(m, "COMP_FUSELAGE", HS_COMP_FUSELAGE) < 0
        || add_int(m, "COMP_EMPENNAGE", HS_COMP_EMPENNAGE) < 0
        || add_int(m, "COMP_GROUND_CONTACT", HS_COMP_GROUND_CONTACT) < 0
        || add_int(m, "ENGINE_GOVERNED", HS_ENGINE_GOVERNED) < 0
        || add_int(m, "ENGINE_LIMITED", HS_ENGINE_LIMITED) < 0
        || add_int(m, "ENGINE_OFF", HS_ENGINE_OFF) < 0
        || add_int(m, "COMP_ALL", HS_COMP_ALL) < 0
        || add_int(m, "COMP_DEFAULT", HS_COMP_DEFAULT) < 0)
        return -1;
    if (add_int(m, "X_BLADE0", HS_X_BLADE0) < 0 || add_int(m, "BLADE_NSTATE", HS_BL_NSTATE) < 0
        || add_int(m, "MAX_BLADES", HS_MAX_BLADES) < 0 || add_int(m, "NU", HS_NU) < 0)
        return -1;
    PyObject *ver = PyUnicode_FromFormat("%d.%d.%d", HS_VERSION_MAJOR, HS_VERSION_MINOR, HS_VERSION_PATCH);
    if (add_steal(m, "C_VERSION", ver) < 0) return -1;
    return 0;
}

static int core_traverse(PyObject *m, visitproc visit, void *arg)
{
    core_state *s = get_state(m);
    Py_VISIT(s->HelisimError);
    Py_VISIT(s->ParameterError);
    Py_VISIT(s->SimulationError);
    Py_VISIT(s->ModelType);
    Py_VISIT(s->DrydenType);
    return 0;
}

static int core_clear(PyObject *m)
{
    core_state *s = get_state(m);
    Py_CLEAR(s->HelisimError);
    Py_CLEAR(s->ParameterError);
    Py_CLEAR(s->SimulationError);
    Py_CLEAR(s->ModelType);
    Py_CLEAR(s->DrydenType);
    return 0;
}

static void core_free(void *m) { core_clear((PyObject *)m); }

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
static PyModuleDef_Slot core_slots[] = {
    {Py_mod_exec, (void *)core_exec},
    {0, NULL}
};
#pragma GCC diagnostic pop

static struct PyModuleDef core_module = {
    PyModuleDef_HEAD_INIT, "helisim._core",
    "CPython/NumPy binding of the helisim C core (see csrc/include/helisim.h).",
    sizeof(core_state), core_methods, core_slots, core_traverse, core_clear, core_free
};

PyMODINIT_FUNC PyInit__core(void)
{
    return PyModuleDef_Init(&core_module);
}
