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

#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <string.h>
#include <time.h>

#include "helisim.h"

/* ----------------------------------------------------------- module state */
typedef struct {
    PyObject *HelisimError;     /* base class */
    PyObject *ParameterError;   /* ValueError subclass: a bad model parameter */
    PyObject *SimulationError;  /* RuntimeError subclass: the state diverged / singular */
    PyObject *EnvelopeError;    /* SimulationError subclass: the state left the envelope */
    PyObject *CrashError;       /* EnvelopeError subclass: touchdown above crash_speed */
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

/* A bool (Python's or NumPy's): never silently a number. */
static int is_bool(PyObject *obj)
{
    return PyBool_Check(obj) || PyArray_IsScalar(obj, Bool);
}

/* A finite real number (int, float, NumPy real scalar; not bool, str, complex).
 * Returns 1 when obj is NULL or None (absent: *out untouched), 0 on success,
 * -1 with a TypeError/ValueError naming arg. */
static int get_finite_double(PyObject *obj, const char *arg, double *out)
{
    if (obj == NULL || obj == Py_None) return 1; /* absent */
    if (is_bool(obj) || PyComplex_Check(obj) || PyUnicode_Check(obj) || PyBytes_Check(obj)
        || PyArray_IsScalar(obj, ComplexFloating)) {
        PyErr_Format(PyExc_TypeError, "argument '%s' must be a real number, got %s",
                     arg, Py_TYPE(obj)->tp_name);
        return -1;
    }
    double v = PyFloat_AsDouble(obj);
    if (v == -1.0 && PyErr_Occurred()) {
        if (PyErr_ExceptionMatches(PyExc_OverflowError)) {
            PyErr_Clear();
            PyErr_Format(PyExc_ValueError, "argument '%s' must be finite, got %R", arg, obj);
            return -1;
        }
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

/* A required finite real number: absent (None) is a TypeError naming arg. */
static int get_real(PyObject *obj, const char *arg, double *out)
{
    int r = get_finite_double(obj, arg, out);
    if (r == 1) {
        PyErr_Format(PyExc_TypeError, "argument '%s' must be a real number, got None", arg);
        return -1;
    }
    return r;
}

/* An int (Python or NumPy integer; not bool, not float) in lo..hi.  Returns 1
 * when obj is NULL or None (absent), 0 on success, -1 with an error naming arg. */
static int get_int_in(PyObject *obj, const char *arg, long long lo, long long hi, long long *out)
{
    if (obj == NULL || obj == Py_None) return 1;
    if (is_bool(obj) || !PyIndex_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "argument '%s' must be an int, got %s", arg, Py_TYPE(obj)->tp_name);
        return -1;
    }
    PyObject *i = PyNumber_Index(obj);
    if (i == NULL) return -1;
    int overflow = 0;
    long long v = PyLong_AsLongLongAndOverflow(i, &overflow);
    Py_DECREF(i);
    if (v == -1 && PyErr_Occurred()) return -1;
    if (overflow != 0 || v < lo || v > hi) {
        PyErr_Format(PyExc_ValueError, "argument '%s' must be an int in %lld..%lld, got %R",
                     arg, lo, hi, obj);
        return -1;
    }
    *out = v;
    return 0;
}

/* An int argument into a C int. */
static int get_int(PyObject *obj, const char *arg, long long lo, long long hi, int *out)
{
    long long v;
    int r = get_int_in(obj, arg, lo, hi, &v);
    if (r == 0) *out = (int)v;
    return r;
}

/* True or False (Python's or NumPy's bool); anything else is a TypeError:
 * "False" or 0.0 would otherwise be silently truthy or falsy. */
static int get_bool(PyObject *obj, const char *arg, int *out)
{
    if (obj == NULL || obj == Py_None) return 1;
    if (!is_bool(obj)) {
        PyErr_Format(PyExc_TypeError, "argument '%s' must be True or False, got %R (%s)",
                     arg, obj, Py_TYPE(obj)->tp_name);
        return -1;
    }
    int v = PyObject_IsTrue(obj);
    if (v < 0) return -1;
    *out = v;
    return 0;
}

/* Wall-clock seconds (C11 timespec_get), to size the chunks of long steps. */
static double wall_seconds(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC) return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Interrupt callback of the long C calls (hs_interrupt_fn), ctx a double
 * holding the time of the last check: at most every 20 ms (so that taking
 * the GIL back costs other threads little) it runs the Python signal
 * handlers with the GIL; a handler that raised (KeyboardInterrupt on Ctrl-C)
 * stops the call with HS_EINTERRUPTED and leaves its exception set. */
static int py_interrupt(void *ctx)
{
    double *last = ctx;
    const double now = wall_seconds();
    if (now - *last < 0.020 && now >= *last) return 0;
    *last = now;
    PyGILState_STATE g = PyGILState_Ensure();
    int r = PyErr_CheckSignals();
    PyGILState_Release(g);
    return r < 0;
}

/* Build an hs_input_t from the Python arguments (u required, others optional). */
static const char *const CONTROL_NAMES[HS_NU] = {"theta_0", "theta_1c", "theta_1s", "theta_TR"};
static const char *const XYZ[3] = {"x", "y", "z"};

static int get_input(PyObject *u, PyObject *wind, PyObject *force, PyObject *moment,
                     PyObject *failed, hs_input_t *in)
{
    memset(in, 0, sizeof *in);
    if (get_bool(failed, "engine_failed", &in->engine_failed) < 0) return -1;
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
            int overflow = 0;
            long v = PyLong_AsLongAndOverflow(value, &overflow);
            if (v == -1 && PyErr_Occurred()) return -1;
            if (overflow != 0 || v < -1000000 || v > 1000000) {
                PyErr_Format(PyExc_ValueError, "parameter '%s' is out of range -1000000..1000000 (got %R)",
                             name, value);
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
                const int too_big = PyErr_ExceptionMatches(PyExc_OverflowError);
                PyErr_Clear();
                PyErr_Format(too_big ? PyExc_ValueError : PyExc_TypeError,
                             too_big ? "parameter '%s' must be finite, got %R"
                                     : "parameter '%s' must be a real number, got %R", name, value);
                return -1;
            }
            memcpy(dst, &v, sizeof v);
        }
    }
    return 0;
}

/* A struct described by a field table (hs_param_info_t) as a dict; int fields
 * as ints, or as bools when int_as_bool. */
static PyObject *fields_to_dict(const void *base, int n, const hs_param_info_t *(*info_of)(int),
                                int int_as_bool)
{
    PyObject *d = PyDict_New();
    if (d == NULL) return NULL;
    for (int i = 0; i < n; ++i) {
        const hs_param_info_t *info = info_of(i);
        const char *src = (const char *)base + info->offset;
        PyObject *v;
        if (info->kind == HS_PARAM_INT) {
            int iv;
            memcpy(&iv, src, sizeof iv);
            v = int_as_bool ? PyBool_FromLong(iv) : PyLong_FromLong(iv);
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

static PyObject *params_to_dict(const hs_params_t *p)
{
    return fields_to_dict(p, hs_param_count(), hs_param_info, 0);
}

/* ------------------------------------------------------------- envelope */

/* Fill e: the defaults overridden by the entries of dict (may be NULL). */
static int envelope_from_dict(PyObject *dict, hs_envelope_t *e)
{
    if (dict == NULL || dict == Py_None) return 0;
    if (!PyDict_Check(dict)) {
        PyErr_Format(PyExc_TypeError, "envelope must be a dict, got %s", Py_TYPE(dict)->tp_name);
        return -1;
    }
    PyObject *key, *value;
    Py_ssize_t pos = 0;
    while (PyDict_Next(dict, &pos, &key, &value)) {
        const char *name = PyUnicode_Check(key) ? PyUnicode_AsUTF8(key) : NULL;
        if (name == NULL) {
            PyErr_Clear();
            PyErr_Format(PyExc_TypeError, "envelope names must be str, got %R", key);
            return -1;
        }
        const hs_param_info_t *info = NULL;
        for (int i = 0; i < hs_envelope_field_count(); ++i)
            if (strcmp(hs_envelope_field_info(i)->name, name) == 0) { info = hs_envelope_field_info(i); break; }
        if (info == NULL) {
            PyErr_Format(PyExc_ValueError, "unknown envelope limit %R", key);
            return -1;
        }
        char *dst = (char *)e + info->offset;
        if (info->kind == HS_PARAM_INT) {
            if (!PyBool_Check(value) && !PyLong_Check(value)) {
                PyErr_Format(PyExc_TypeError, "envelope '%s' must be a bool, got %R", name, value);
                return -1;
            }
            int iv = PyObject_IsTrue(value);
            if (iv < 0) return -1;
            if (!PyBool_Check(value)) {
                long lv = PyLong_AsLong(value);
                if (lv == -1 && PyErr_Occurred()) PyErr_Clear();
                if (lv != 0 && lv != 1) {
                    PyErr_Format(PyExc_ValueError, "envelope '%s' must be 0 or 1, got %R", name, value);
                    return -1;
                }
            }
            memcpy(dst, &iv, sizeof iv);
        } else {
            if (PyBool_Check(value) || PyComplex_Check(value) || PyUnicode_Check(value)
                || PyBytes_Check(value)) {
                PyErr_Format(PyExc_TypeError, "envelope '%s' must be a real number [%s], got %R",
                             name, info->unit, value);
                return -1;
            }
            double v = PyFloat_AsDouble(value);
            if (v == -1.0 && PyErr_Occurred()) {
                PyErr_Clear();
                PyErr_Format(PyExc_TypeError, "envelope '%s' must be a real number [%s], got %R",
                             name, info->unit, value);
                return -1;
            }
            memcpy(dst, &v, sizeof v);
        }
    }
    return 0;
}

static PyObject *envelope_to_dict(const hs_envelope_t *e)
{
    return fields_to_dict(e, hs_envelope_field_count(), hs_envelope_field_info, 1);
}

static const char *const STAGE_TEXT[5] = {
    "the state given", "in the RK4 stage state of k2", "in the RK4 stage state of k3",
    "in the RK4 stage state of k4", "at the end of the step"};

/* Raise EnvelopeError / CrashError / SimulationError for violation v found in the step
 * from (t, x) (the last good state, kept in the exception as .x and .t). */
static PyObject *raise_violation(PyObject *module, const hs_model_t *m, const hs_violation_t *v,
                                 double t, const double *x, int nx)
{
    core_state *s = get_state(module);
    const hs_envelope_t *e = hs_model_envelope(m);
    const double Onom = hs_model_params(m)->Omega_nom;
    char nbuf[24], text[400], lim[120];
    const char *name, *unit = "";
    int stage = v->stage < 0 || v->stage > 4 ? 4 : v->stage;
    PyObject *exc = s->EnvelopeError;
    lim[0] = '\0';
    if (v->which == HS_ENV_MU) {
        name = "advance ratio mu";
        snprintf(lim, sizeof lim, "mu_max = %.6g", e->mu_max);
    } else if (v->which == HS_ENV_SINK_RATE) {
        name = "touchdown sink rate";
        unit = " m/s";
        snprintf(lim, sizeof lim, "params.crash_speed = %.6g m/s", v->limit);
        exc = s->CrashError;
    } else if (v->which == HS_X_Z) {
        name = "CG height above the ground";
        unit = " m";
        snprintf(lim, sizeof lim, "h_min = %.6g m", e->h_min);
    } else if (v->which >= 0 && v->which < nx) {
        name = state_entry_name(v->which, nbuf);
        if (v->which == HS_OMEGA) {
            unit = " rad/s";
            int low = v->value < v->limit;
            snprintf(lim, sizeof lim, "%s = %.6g (%.6g rad/s = %.6g Omega_nom)",
                     low ? "Omega_min" : "Omega_max", low ? e->Omega_min : e->Omega_max,
                     v->limit, v->limit / Onom);
        } else if (v->which == HS_THETA) {
            unit = " rad";
            snprintf(lim, sizeof lim, "%stheta_max = %.6g rad (%.4g deg)", v->limit < 0 ? "-" : "",
                     v->limit, v->limit * 57.29577951308232);
        } else {
            int blade = v->which >= HS_X_BLADE0;
            int zeta = blade && (v->which - HS_X_BLADE0) % HS_BL_NSTATE == HS_BL_ZETA;
            unit = " rad";
            if (blade)
                snprintf(lim, sizeof lim, "%s%s = %.6g rad (%.4g deg)", v->limit < 0 ? "-" : "",
                         zeta ? "zeta_max" : "beta_max", v->limit, v->limit * 57.29577951308232);
        }
    } else {
        name = "state";
    }
    char where[64];
    if (stage == 0) snprintf(where, sizeof where, "at t = %.6g s, before any step", t);
    else snprintf(where, sizeof where, "in the step from t = %.6g s", t);
    if (v->status == HS_ENONFINITE || v->status == HS_EDIVERGED) {
        exc = s->SimulationError;
        snprintf(text, sizeof text, "step failed %s: state entry '%s' became %g (%s)",
                 where, name, v->value, STAGE_TEXT[stage]);
    } else if (v->status == HS_ECRASHED) {
        snprintf(text, sizeof text, "crashed %s: %s = %.6g%s exceeds %s (%s)",
                 where, name, v->value, unit, lim, STAGE_TEXT[stage]);
    } else {
        snprintf(text, sizeof text, "state left the model's envelope %s: "
                 "%s = %.6g%s %s the limit %s (%s); see Helicopter(envelope=...)",
                 where, name, v->value, unit, v->value < v->limit ? "is below" : "exceeds", lim,
                 STAGE_TEXT[stage]);
    }
    npy_intp n = nx;
    PyObject *xa = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    if (xa == NULL) return NULL;
    memcpy(PyArray_DATA((PyArrayObject *)xa), x, (size_t)nx * sizeof(double));
    PyObject *inst = PyObject_CallFunction(exc, "s", text);
    if (inst == NULL) { Py_DECREF(xa); return NULL; }
    int bad = PyObject_SetAttrString(inst, "x", xa) < 0;
    Py_DECREF(xa);
    PyObject *o = PyFloat_FromDouble(t);
    bad = bad || o == NULL || PyObject_SetAttrString(inst, "t", o) < 0;
    Py_XDECREF(o);
    o = PyUnicode_FromString(name);
    bad = bad || o == NULL || PyObject_SetAttrString(inst, "state", o) < 0;
    Py_XDECREF(o);
    o = PyFloat_FromDouble(v->value);
    bad = bad || o == NULL || PyObject_SetAttrString(inst, "value", o) < 0;
    Py_XDECREF(o);
    o = PyFloat_FromDouble(v->limit);
    bad = bad || o == NULL || PyObject_SetAttrString(inst, "limit", o) < 0;
    Py_XDECREF(o);
    o = PyLong_FromLong(v->status);
    bad = bad || o == NULL || PyObject_SetAttrString(inst, "status", o) < 0;
    Py_XDECREF(o);
    o = PyLong_FromLong(stage);
    bad = bad || o == NULL || PyObject_SetAttrString(inst, "stage", o) < 0;
    Py_XDECREF(o);
    if (bad) { Py_DECREF(inst); return NULL; }
    PyErr_SetObject(exc, inst);
    Py_DECREF(inst);
    return NULL;
}

/* What went wrong with state x (nx entries, may be NULL) for status st, for
 * the message: the state entry and its value. */
static void describe_state(int st, const hs_model_t *m, const double *x, int nx, char *buf, size_t len)
{
    buf[0] = '\0';
    if (x == NULL || m == NULL || nx <= HS_X_BLADE0) return;
    const double Om = x[HS_OMEGA], th = x[HS_THETA];
    const double Om_nom = hs_model_params(m)->Omega_nom;
    if (st == HS_EDOMAIN) {
        if (Om < 0.0)
            snprintf(buf, len, ": rotor speed 'Omega' = %.6g rad/s is below 0 (a rotor turning "
                     "backwards is not modelled)", Om);
        else if (fabs(cos(th)) < 1e-9)
            snprintf(buf, len, ": pitch angle 'theta' = %.6g rad is at the Euler-angle singularity "
                     "|theta| = 90 deg", th);
        else if (Om < 0.05 * Om_nom)   /* the last good state of a step: a stage went past zero */
            snprintf(buf, len, ": the rotor speed 'Omega' = %.6g rad/s falls through 0 within the next "
                     "step (the rotor stops; a rotor turning backwards is not modelled)", Om);
        else if (fabs(th) > 1.4)
            snprintf(buf, len, ": the pitch angle 'theta' = %.6g rad reaches the Euler-angle "
                     "singularity |theta| = 90 deg within the next step", th);
        else
            snprintf(buf, len, ": the tail-rotor pitch-flap coupling reverses the thrust slope at "
                     "'Omega' = %.6g rad/s", Om);
    } else if (st == HS_EDIVERGED) {
        int imax = 0;
        for (int i = 1; i < nx; ++i)
            if (fabs(x[i]) > fabs(x[imax])) imax = i;
        char nbuf[24];
        snprintf(buf, len, "; largest state entry: '%s' = %.6g; rotor speed 'Omega' = %.6g rad/s",
                 state_entry_name(imax, nbuf), x[imax], Om);
    }
}

/* Raise the Python exception of C status st (see the status table in the
 * README): what names the call; x (may be NULL) is the state it ran at. */
static PyObject *raise_status_at(PyObject *module, int st, const char *what, const hs_model_t *m,
                                 const double *x, int nx)
{
    core_state *s = get_state(module);
    PyObject *exc;
    switch (st) {
    case HS_EINTERRUPTED:
        /* the signal handler's exception (KeyboardInterrupt for Ctrl-C) is set */
        if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
        return NULL;
    case HS_EINVAL: case HS_ENONFINITE: exc = PyExc_ValueError; break;
    case HS_EPARAM: exc = s->ParameterError; break;
    case HS_ENOMEM: return PyErr_NoMemory();
    case HS_ELAPACK: exc = s->HelisimError; break;
    default: exc = s->SimulationError; break;   /* the state: diverged, domain, envelope, ... */
    }
    char detail[200];
    describe_state(st, m, x, nx, detail, sizeof detail);
    PyErr_Format(exc, "%s: %s (status %d)%s", what, hs_strerror(st), st, detail);
    return NULL;
}

static PyObject *raise_status(PyObject *module, int st, const char *what)
{
    return raise_status_at(module, st, what, NULL, NULL, 0);
}

/* ------------------------------------------------------------ Model type */
typedef struct {
    PyObject_HEAD
    hs_model_t *model;  /* set once by __init__, freed only by dealloc */
    PyObject *module;  /* owning module, for the exception types */
    int nx;
    unsigned components;  /* enum hs_component bits of the model */
} ModelObject;

/* airfoil = (n_alpha, alpha0, dalpha, re, cl, cd, cm) with float64 arrays
 * re (n_re,), cl/cd/cm (n_re, n_alpha); the model copies them. */
static int parse_airfoil(PyObject *obj, hs_airfoil_t *af, PyObject *keep[4])
{
    int n_alpha;
    double alpha0, dalpha;
    PyObject *na_o, *a0_o, *da_o, *re_o, *cl_o, *cd_o, *cm_o;
    if (!PyTuple_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "argument 'airfoil' must be a tuple (n_alpha, alpha0, dalpha, "
                     "re, cl, cd, cm), got %s", Py_TYPE(obj)->tp_name);
        return -1;
    }
    if (!PyArg_ParseTuple(obj, "OOOOOOO;airfoil must be (n_alpha, alpha0, dalpha, re, cl, cd, cm)",
                          &na_o, &a0_o, &da_o, &re_o, &cl_o, &cd_o, &cm_o))
        return -1;
    if (get_int(na_o, "airfoil n_alpha", 2, INT_MAX, &n_alpha) != 0
        || get_real(a0_o, "airfoil alpha0", &alpha0) < 0 || get_real(da_o, "airfoil dalpha", &dalpha) < 0) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "argument 'airfoil n_alpha' must be an int");
        return -1;
    }
    PyObject *src[4] = {re_o, cl_o, cd_o, cm_o};
    const char *names[4] = {"re", "cl", "cd", "cm"};
    for (int i = 0; i < 4; ++i) {
        keep[i] = PyArray_FromAny(src[i], PyArray_DescrFromType(NPY_DOUBLE), 1, 2,
                                  NPY_ARRAY_IN_ARRAY, NULL);
        if (keep[i] == NULL) return -1;
    }
    npy_intp n_re = PyArray_SIZE((PyArrayObject *)keep[0]);
    if (n_re < 1 || n_re > INT_MAX || n_re > NPY_MAX_INTP / n_alpha) {
        PyErr_Format(PyExc_ValueError, "airfoil 're' must hold 1..%d values and n_re * n_alpha must "
                     "be addressable, got n_re = %zd, n_alpha = %d", INT_MAX, (Py_ssize_t)n_re, n_alpha);
        return -1;
    }
    for (int i = 1; i < 4; ++i)
        if (PyArray_SIZE((PyArrayObject *)keep[i]) != n_re * n_alpha) {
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
    PyObject *o[6], *co;
    if (!PyTuple_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "argument 'fuselage' must be a tuple (n_alpha, alpha0, dalpha, "
                     "n_beta, beta0, dbeta, c), got %s", Py_TYPE(obj)->tp_name);
        return -1;
    }
    if (!PyArg_ParseTuple(obj, "OOOOOOO;fuselage must be (n_alpha, alpha0, dalpha, n_beta, beta0, dbeta, c)",
                          &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &co))
        return -1;
    if (get_int(o[0], "fuselage n_alpha", 2, INT_MAX, &na) != 0 || get_real(o[1], "fuselage alpha0", &a0) < 0
        || get_real(o[2], "fuselage dalpha", &da) < 0 || get_int(o[3], "fuselage n_beta", 2, INT_MAX, &nb) != 0
        || get_real(o[4], "fuselage beta0", &b0) < 0 || get_real(o[5], "fuselage dbeta", &db) < 0) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "fuselage n_alpha and n_beta must be ints");
        return -1;
    }
    /* 6 * n_alpha * n_beta without wrapping: beyond NPY_MAX_INTP no array can match */
    if ((npy_intp)nb > NPY_MAX_INTP / 6 / (npy_intp)na) {
        PyErr_Format(PyExc_ValueError, "fuselage table too large: 6 * n_beta * n_alpha overflows "
                     "(n_alpha = %d, n_beta = %d)", na, nb);
        return -1;
    }
    *keep = PyArray_FromAny(co, PyArray_DescrFromType(NPY_DOUBLE), 1, 3, NPY_ARRAY_IN_ARRAY, NULL);
    if (*keep == NULL) return -1;
    if (PyArray_SIZE((PyArrayObject *)*keep) != 6 * (npy_intp)na * (npy_intp)nb) {
        PyErr_Format(PyExc_ValueError, "fuselage 'c' must hold 6 * n_beta * n_alpha = %zd values, got %zd",
                     (Py_ssize_t)(6 * (npy_intp)na * (npy_intp)nb),
                     (Py_ssize_t)PyArray_SIZE((PyArrayObject *)*keep));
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
    static char *kwlist[] = {"params", "components", "airfoil", "inflow", "engine", "fuselage",
                             "envelope", NULL};
    PyObject *dict = NULL, *comp_o = NULL, *af_o = NULL, *fus_o = NULL, *inflow_o = NULL, *engine_o = NULL;
    PyObject *env_o = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "|O$OOOOOO:Model", kwlist, &dict, &comp_o, &af_o,
                                     &inflow_o, &engine_o, &fus_o, &env_o))
        return -1;
    if (self->model != NULL) {
        /* Another thread may be inside step/trim on this model with the GIL
         * released: replacing (freeing) the C model under it would be a use
         * after free.  A Model is immutable: build a new one instead. */
        PyErr_SetString(PyExc_TypeError, "Model is already initialised and immutable: "
                        "__init__ cannot be called again (create a new Model)");
        return -1;
    }
    hs_params_t p;
    if (params_from_dict(dict, &p) < 0) return -1;
    hs_options_t opt;
    hs_options_default(&opt);
    int comp = (int)opt.components;
    if (get_int(comp_o, "components", 0, HS_COMP_ALL, &comp) < 0) return -1;
    opt.components = (unsigned)comp;
    if (get_int(inflow_o, "inflow", INT_MIN, INT_MAX, &opt.inflow) < 0) return -1;
    if (get_int(engine_o, "engine", INT_MIN, INT_MAX, &opt.engine) < 0) return -1;
    if (envelope_from_dict(env_o, &opt.envelope) < 0) return -1;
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
    self->model = m;
    self->nx = hs_model_nx(m);
    self->components = opt.components;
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
        return raise_status_at(self->module, st, "derivative failed", self->model, x, self->nx);
    }
    return out;
}

static PyObject *Model_step(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"x", "u", "dt", "n", "t", "wind", "force", "moment", "engine_failed", NULL};
    PyObject *xo, *uo, *dto = NULL, *no = NULL, *to = NULL, *wind = NULL, *force = NULL, *moment = NULL;
    PyObject *failed = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OO|OO$OOOOO:step", kwlist,
                                     &xo, &uo, &dto, &no, &to, &wind, &force, &moment, &failed))
        return NULL;
    if (check_model(self) < 0) return NULL;
    long long n = 1;
    if (get_int_in(no, "n", 0, (long long)1 << 53, &n) < 0) return NULL;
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
    /* chunks of steps with the GIL released, the Python signal handlers run
     * between them: Ctrl-C stops a long call within one chunk.  The chunk
     * adapts to last 10-40 ms (from 16 steps, doubling or halving), so the GIL
     * is taken back rarely and the latency stays far below 0.2 s for any
     * model; the result does not depend on the chunking. */
    int st = HS_OK;
    long long chunk = 16;
    for (long long done = 0; done < n && st == HS_OK;) {
        const int k = (int)(n - done < chunk ? n - done : chunk);
        const double t0 = wall_seconds();
        Py_BEGIN_ALLOW_THREADS
        st = hs_step(self->model, &t, x, &in, dt, k);
        Py_END_ALLOW_THREADS
        const double el = wall_seconds() - t0;
        done += k;
        if (st == HS_OK && done < n && PyErr_CheckSignals() < 0) return NULL;
        if (el < 0.010 && chunk < (1 << 20)) chunk *= 2;
        else if (el > 0.040 && chunk > 1) chunk /= 2;
    }
    if (st == HS_EENVELOPE || st == HS_ECRASHED || st == HS_EDIVERGED) {
        /* x, t: the last good step; find what left the envelope (deterministic) */
        hs_violation_t v;
        double xn[HS_NX_MAX];
        if (hs_envelope_check(self->model, x, &in, &v) == HS_OK)
            hs_rk4_step(self->model, t, x, &in, dt, xn, &v);
        if (v.status == st) return raise_violation(self->module, self->model, &v, t, x, self->nx);
    }
    if (st != HS_OK) {
        char what[48];
        snprintf(what, sizeof what, "step failed at t = %.6g s", t);
        return raise_status_at(self->module, st, what, self->model, x, self->nx);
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
    if (st != HS_OK) return raise_status_at(self->module, st, "loads failed", self->model, x, self->nx);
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
    PyObject *xo, *uo, *ko;
    int k = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OOO:blade_kinematics", kwlist, &xo, &uo, &ko))
        return NULL;
    if (check_model(self) < 0) return NULL;
    if (get_int(ko, "k", INT_MIN, INT_MAX, &k) != 0) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "argument 'k' must be an int, got None");
        return NULL;
    }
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
    if (st != HS_OK) return raise_status_at(self->module, st, "blade_kinematics failed", self->model, x, self->nx);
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
    PyObject *vo, *pqo = NULL, *wo = NULL, *go = NULL, *xgo = NULL, *psio = NULL, *alto = NULL;
    PyObject *autoo = NULL, *revso = NULL, *maxito = NULL, *tolo = NULL;
    double psi = 0.0, alt = 30.0, tol = 1e-4;
    int autorot = 0, revs = 8, maxit = 40;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "O|$OOOOOOOOOO:trim", kwlist, &vo, &pqo, &psio, &alto,
                                     &wo, &autoo, &go, &xgo, &revso, &maxito, &tolo))
        return NULL;
    if (check_model(self) < 0) return NULL;
    if (get_finite_double(psio, "psi", &psi) < 0 || get_finite_double(alto, "altitude", &alt) < 0
        || get_finite_double(tolo, "tol", &tol) < 0 || get_bool(autoo, "autorotation", &autorot) < 0
        || get_int(revso, "settle_revs", 1, INT_MAX, &revs) < 0
        || get_int(maxito, "max_iter", 1, INT_MAX, &maxit) < 0)
        return NULL;
    if (!(tol > 0.0)) {
        PyErr_Format(PyExc_ValueError, "argument 'tol' must be a finite number > 0, got %R", tolo);
        return NULL;
    }
    if (!(self->components & HS_COMP_RIGID_BODY)) {
        PyErr_SetString(PyExc_ValueError, "trim needs a model with the rigid body free");
        return NULL;
    }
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
    if (alt < 0.0) {
        char text[200];
        snprintf(text, sizeof text, "argument 'altitude' is the CG height above the ground and "
                 "must be >= 0 m (got %g): the CG cannot trim below the ground", alt);
        PyErr_SetString(PyExc_ValueError, text);
        return NULL;
    }
    spec.psi = psi;
    spec.altitude = alt;
    spec.autorotation = autorot;
    spec.settle_revs = revs;
    spec.max_iter = maxit;
    spec.tol = tol;
    double last_check = wall_seconds();
    spec.interrupt = py_interrupt;
    spec.interrupt_ctx = &last_check;
    hs_trim_result_t r;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = hs_trim(self->model, &spec, &r);
    Py_END_ALLOW_THREADS
    if (st != HS_OK && st != HS_ENOCONV) {
        char what[160];
        snprintf(what, sizeof what, "trim failed at V_ned = (%.6g, %.6g, %.6g) m/s", spec.V_ned[0],
                 spec.V_ned[1], spec.V_ned[2]);
        return raise_status(self->module, st, what);
    }
    return Py_BuildValue("{s:O,s:N,s:d,s:d,s:d,s:N,s:N,s:d,s:i,s:d,s:d,s:d,s:d,s:N,s:d,s:d,s:d,s:i,s:i}",
        "converged", st == HS_OK ? Py_True : Py_False,
        "controls", vec_n(r.controls, 4), "phi", r.phi, "theta", r.theta, "Omega", r.Omega,
        "x", vec_n(r.x, self->nx), "residual", vec_n(r.residual, r.n_unknowns),
        "residual_norm", r.residual_norm, "iterations", r.iterations,
        "power", r.power, "thrust", r.thrust, "torque", r.torque, "power_TR", r.power_TR,
        "lambda", vec3(r.lambda), "beta_0", r.beta_0, "beta_1c", r.beta_1c, "beta_1s", r.beta_1s,
        "at_limit", r.at_limit, "power_limited", r.power_limited);
}

static PyObject *Model_periodic_average(ModelObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"x", "u", "settle_revs", "hold_omega", "wind", "engine_failed", NULL};
    PyObject *xo, *uo, *wo = NULL, *failed = NULL, *revso = NULL, *holdo = NULL;
    int revs = 6, hold = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OO|OO$OO:periodic_average", kwlist, &xo, &uo,
                                     &revso, &holdo, &wo, &failed))
        return NULL;
    if (check_model(self) < 0) return NULL;
    if (get_int(revso, "settle_revs", 0, INT_MAX, &revs) < 0 || get_bool(holdo, "hold_omega", &hold) < 0)
        return NULL;
    double x[HS_NX_MAX];
    hs_input_t in;
    if (get_vector(xo, "x", self->nx, x, STATE_ENTRIES) < 0) return NULL;
    if (get_input(uo, wo, NULL, NULL, failed, &in) < 0) return NULL;
    if (!(self->components & HS_COMP_RIGID_BODY)) {
        PyErr_SetString(PyExc_ValueError, "periodic_average needs a model with the rigid body free");
        return NULL;
    }
    if (!(x[HS_OMEGA] > 0.0)) {
        char val[32];
        snprintf(val, sizeof val, "%.6g", x[HS_OMEGA]);
        PyErr_Format(PyExc_ValueError, "argument 'x': entry %d ('Omega') must be > 0 rad/s for a "
                     "revolution average, got %s", HS_OMEGA, val);
        return NULL;
    }
    hs_average_t *a = PyMem_Malloc(sizeof *a);
    if (a == NULL) return PyErr_NoMemory();
    int st;
    double last_check = wall_seconds();
    Py_BEGIN_ALLOW_THREADS
    st = hs_periodic_average(self->model, x, &in, revs, hold, py_interrupt, &last_check, a);
    Py_END_ALLOW_THREADS
    if (st != HS_OK) {
        PyMem_Free(a);
        return raise_status_at(self->module, st, "periodic_average failed", self->model, x, self->nx);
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

static PyObject *Model_get_envelope(ModelObject *self, void *closure)
{
    (void)closure;
    if (check_model(self) < 0) return NULL;
    return envelope_to_dict(hs_model_envelope(self->model));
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
    {"envelope", (getter)Model_get_envelope, NULL, "the state envelope checked in step, as a dict (copy)", NULL},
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
    PyObject *so;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "O:Dryden", kwlist, &so)) return -1;
    if (self->ready) {
        /* one generator per vehicle, created once: re-seeding in place would
         * change a stream other code holds; create a new Dryden instead */
        PyErr_SetString(PyExc_TypeError, "Dryden is already initialised: __init__ cannot be called "
                        "again (create a new Dryden)");
        return -1;
    }
    if (is_bool(so) || !PyLong_Check(so)) {
        PyErr_Format(PyExc_TypeError, "argument 'seed' must be an int, got %s", Py_TYPE(so)->tp_name);
        return -1;
    }
    unsigned long long seed = PyLong_AsUnsignedLongLong(so);
    if (seed == (unsigned long long)-1 && PyErr_Occurred()) {
        PyErr_Clear();
        PyErr_Format(PyExc_ValueError, "argument 'seed' must be an int in 0..2**64-1, got %R", so);
        return -1;
    }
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
    PyObject *ho, *wo;
    double h, W20;
    if (!PyArg_ParseTuple(args, "OO:set_low_altitude", &ho, &wo)) return NULL;
    if (dryden_ready(self) < 0) return NULL;
    if (get_real(ho, "altitude", &h) < 0 || get_real(wo, "W20", &W20) < 0) return NULL;
    if (W20 < 0.0) {
        PyErr_Format(PyExc_ValueError, "argument 'W20' must be >= 0 m/s, got %R", wo);
        return NULL;
    }
    int st = hs_dryden_set(&self->d, h, W20);
    if (st != HS_OK) {
        PyErr_Format(PyExc_ValueError, "set_low_altitude: %s (status %d)", hs_strerror(st), st);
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
    PyObject *vo, *dto;
    double V, dt;
    if (!PyArg_ParseTuple(args, "OO:step", &vo, &dto)) return NULL;
    if (dryden_ready(self) < 0) return NULL;
    if (get_real(vo, "airspeed", &V) < 0 || get_real(dto, "dt", &dt) < 0) return NULL;
    if (!(dt > 0.0)) {
        PyErr_Format(PyExc_ValueError, "argument 'dt' must be > 0 s, got %R", dto);
        return NULL;
    }
    double g[3];
    int st = hs_dryden_step(&self->d, V, dt, g);
    if (st != HS_OK) {
        PyErr_Format(get_state(PyType_GetModule(Py_TYPE(self)))->SimulationError,
                     "Dryden step failed: %s (status %d)", hs_strerror(st), st);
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
    int st = HS_OK, nfail = 0;
    self->busy = 1;
    /* chunks of steps with the GIL released, the Python signal handlers run
     * between them (as in Model.step): Ctrl-C stops a long call within one
     * chunk, the states keeping the steps done.  The chunk adapts to last
     * 10-40 ms (from one step, doubling or halving); every vehicle's steps
     * are the same whatever the chunking. */
    long long chunk = 1;
    long long done_steps = 0;
    do {
        const int k = (int)(nsteps - done_steps < chunk ? nsteps - done_steps : chunk);
        const double t0 = wall_seconds();
        Py_BEGIN_ALLOW_THREADS
        st = hs_batch_step(self->batch, (const double *)PyArray_DATA(u),
                           w ? (const double *)PyArray_DATA(w) : NULL,
                           f ? (const double *)PyArray_DATA(f) : NULL,
                           m ? (const double *)PyArray_DATA(m) : NULL,
                           e ? (const int *)PyArray_DATA(e) : NULL,
                           a ? (const int *)PyArray_DATA(a) : NULL, dt, k, &nfail);
        Py_END_ALLOW_THREADS
        const double el = wall_seconds() - t0;
        done_steps += k;
        if (st == HS_OK && done_steps < nsteps && PyErr_CheckSignals() < 0) {
            self->busy = 0;
            goto done;
        }
        if (el < 0.010 && chunk < (1 << 20)) chunk *= 2;
        else if (el > 0.040 && chunk > 1) chunk /= 2;
    } while (st == HS_OK && done_steps < nsteps);
    self->busy = 0;
    if (st != HS_OK) {
        raise_status(self->module, st, "batch step failed");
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

/* kernel: the name of the resolved kernel; set by name ("auto", "scalar",
 * "baseline"/"portable", "avx2", "avx512"), refused (ValueError naming the
 * choices) when unknown or not available on this CPU. */
static PyObject *Batch_get_kernel(BatchObject *self, void *c)
{
    (void)c;
    if (self->batch == NULL) Py_RETURN_NONE;
    return PyUnicode_FromString(hs_kernel_name(hs_batch_kernel(self->batch)));
}

static int kernel_from_name(const char *name)
{
    const int all[] = {HS_KERNEL_AUTO, HS_KERNEL_SCALAR, HS_KERNEL_GENERIC, HS_KERNEL_AVX2,
                       HS_KERNEL_AVX512};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i)
        if (strcmp(name, hs_kernel_name(all[i])) == 0) return all[i];
    /* the generic kernel under its other name */
    if (strcmp(name, "baseline") == 0 || strcmp(name, "portable") == 0) return HS_KERNEL_GENERIC;
    return -2;
}

static int Batch_set_kernel(BatchObject *self, PyObject *value, void *c)
{
    (void)c;
    if (value == NULL) {
        PyErr_SetString(PyExc_AttributeError, "cannot delete attribute 'kernel'");
        return -1;
    }
    if (self->batch == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Batch is not initialised");
        return -1;
    }
    if (!PyUnicode_Check(value)) {
        PyErr_Format(PyExc_TypeError, "argument 'kernel' must be a str, got %s", Py_TYPE(value)->tp_name);
        return -1;
    }
    const char *name = PyUnicode_AsUTF8(value);
    if (name == NULL) return -1;
    const int k = kernel_from_name(name);
    if (k == -2) {
        PyErr_Format(PyExc_ValueError,
                     "argument 'kernel' must be one of 'auto', 'scalar', 'baseline' (or 'portable'), "
                     "'avx2', 'avx512', got '%s'", name);
        return -1;
    }
    if (self->busy) {
        PyErr_SetString(PyExc_RuntimeError, "Batch.kernel cannot change while step() runs");
        return -1;
    }
    if (hs_batch_set_kernel(self->batch, k) != HS_OK) {
        PyErr_Format(PyExc_ValueError, "argument 'kernel': '%s' is not available on this CPU or build "
                     "(helisim.batch.available_kernels() lists those that are)", name);
        return -1;
    }
    return 0;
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
    {"kernel", (getter)Batch_get_kernel, (setter)Batch_set_kernel,
     "kernel of step: 'scalar', 'baseline'/'portable', 'avx2' or 'avx512' (set: also 'auto')", NULL},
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
    PyObject *o[3];
    double phi, theta, psi;
    if (!PyArg_ParseTuple(args, "OOO:T_ob", &o[0], &o[1], &o[2])) return NULL;
    if (get_real(o[0], "phi", &phi) < 0 || get_real(o[1], "theta", &theta) < 0
        || get_real(o[2], "psi", &psi) < 0)
        return NULL;
    npy_intp dims[2] = {3, 3};
    PyObject *out = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (out == NULL) return NULL;
    hs_T_ob(phi, theta, psi, (double *)PyArray_DATA((PyArrayObject *)out));
    return out;
}

static PyObject *core_linsolve(PyObject *module, PyObject *args)
{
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
            PyErr_SetString(PyExc_ValueError, "linsolve: matrix 'A' is singular (exactly, or to "
                            "working precision for 'b': the solution is not finite)");
            return NULL;
        }
        if (st == HS_ENONFINITE) {
            PyErr_SetString(PyExc_ValueError, "linsolve: arguments 'A' and 'b' must be finite");
            return NULL;
        }
        return raise_status(module, st, "linsolve failed");
    }
    return (PyObject *)b;
}

static PyObject *core_eig(PyObject *module, PyObject *arg)
{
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
        return raise_status(module, st, "eig failed");
    }
    return Py_BuildValue("(NNN)", wr, wi, vr);
}

static PyObject *core_envelope_table(PyObject *module, PyObject *noargs)
{
    (void)module; (void)noargs;
    hs_options_t o;
    hs_options_default(&o);
    int n = hs_envelope_field_count();
    PyObject *t = PyTuple_New(n);
    if (t == NULL) return NULL;
    for (int i = 0; i < n; ++i) {
        const hs_param_info_t *p = hs_envelope_field_info(i);
        PyObject *dv;
        if (p->kind == HS_PARAM_INT) {
            int iv;
            memcpy(&iv, (const char *)&o.envelope + p->offset, sizeof iv);
            dv = PyBool_FromLong(iv);
        } else {
            double v;
            memcpy(&v, (const char *)&o.envelope + p->offset, sizeof v);
            dv = PyFloat_FromDouble(v);
        }
        PyObject *e = Py_BuildValue("(sssN)", p->name, p->unit, p->doc, dv);
        if (e == NULL) { Py_DECREF(t); return NULL; }
        PyTuple_SET_ITEM(t, i, e);
    }
    return t;
}

static PyObject *core_strerror(PyObject *module, PyObject *arg)
{
    (void)module;
    long st = PyLong_AsLong(arg);
    if (st == -1 && PyErr_Occurred()) return NULL;
    return PyUnicode_FromString(hs_strerror((int)st));
}

static PyObject *core_available_kernels(PyObject *module, PyObject *noargs)
{
    (void)module;
    (void)noargs;
    const int all[] = {HS_KERNEL_SCALAR, HS_KERNEL_GENERIC, HS_KERNEL_AVX2, HS_KERNEL_AVX512};
    PyObject *t = PyList_New(0);
    if (t == NULL) return NULL;
    for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i) {
        if (!hs_kernel_available(all[i])) continue;
        PyObject *name = PyUnicode_FromString(hs_kernel_name(all[i]));
        if (name == NULL || PyList_Append(t, name) < 0) {
            Py_XDECREF(name);
            Py_DECREF(t);
            return NULL;
        }
        Py_DECREF(name);
    }
    return t;
}

static PyMethodDef core_methods[] = {
    {"available_kernels", core_available_kernels, METH_NOARGS,
     "available_kernels() -> list of the batch kernels this build can run on this CPU"},
    {"param_table", core_param_table, METH_NOARGS,
     "param_table() -> tuple of (name, unit, group, doc, kind) for every parameter"},
    {"trex_params", core_trex_params, METH_NOARGS, "trex_params() -> dict of the built-in T-REX values"},
    {"validate_params", core_validate_params, METH_O,
     "validate_params(dict) -> None; raises ParameterError naming the parameter and the rule"},
    {"T_ob", core_T_ob, METH_VARARGS, "T_ob(phi, theta, psi) -> (3, 3) body-to-F_o rotation (Eq. 5)"},
    {"linsolve", core_linsolve, METH_VARARGS, "linsolve(A, b) -> x solving A x = b with LAPACKE dgesv"},
    {"strerror", core_strerror, METH_O, "strerror(status) -> explanation of a C status code"},
    {"envelope_table", core_envelope_table, METH_NOARGS,
     "envelope_table() -> tuple of (name, unit, doc, default) for every envelope limit"},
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
    s->EnvelopeError = PyErr_NewExceptionWithDoc(
        "helisim._core.EnvelopeError",
        "The state left the model's envelope (a SimulationError).  Attributes: state (name), "
        "value, limit (same unit), status (C status code), stage (0: the state given, 1-3: an "
        "RK4 stage state, 4: the step's result), and x, t: the last good state and its time.",
        s->SimulationError, NULL);
    if (s->EnvelopeError == NULL) return -1;
    s->CrashError = PyErr_NewExceptionWithDoc(
        "helisim._core.CrashError",
        "Touchdown faster than params.crash_speed with ground contact on (an EnvelopeError).",
        s->EnvelopeError, NULL);
    if (s->CrashError == NULL) return -1;
    if (PyModule_AddObjectRef(m, "EnvelopeError", s->EnvelopeError) < 0) return -1;
    if (PyModule_AddObjectRef(m, "CrashError", s->CrashError) < 0) return -1;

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
    if (add_int(m, "BATCH_BLOCK", HS_BATCH_BLOCK) < 0
        || add_int(m, "BATCH_VECTOR_MIN", HS_BATCH_VECTOR_MIN) < 0) return -1;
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
    /* C status codes (enum hs_status), for the error table and tests */
    if (add_int(m, "HS_OK", HS_OK) < 0 || add_int(m, "HS_EINVAL", HS_EINVAL) < 0
        || add_int(m, "HS_EPARAM", HS_EPARAM) < 0 || add_int(m, "HS_ENONFINITE", HS_ENONFINITE) < 0
        || add_int(m, "HS_ESINGULAR", HS_ESINGULAR) < 0 || add_int(m, "HS_ENOCONV", HS_ENOCONV) < 0
        || add_int(m, "HS_ENOMEM", HS_ENOMEM) < 0 || add_int(m, "HS_ELAPACK", HS_ELAPACK) < 0
        || add_int(m, "HS_EINTERRUPTED", HS_EINTERRUPTED) < 0
        || add_int(m, "HS_EDIVERGED", HS_EDIVERGED) < 0 || add_int(m, "HS_EDOMAIN", HS_EDOMAIN) < 0)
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
    Py_VISIT(s->EnvelopeError);
    Py_VISIT(s->CrashError);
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
    Py_CLEAR(s->EnvelopeError);
    Py_CLEAR(s->CrashError);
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
