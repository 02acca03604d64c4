/* _ptsim.c - the CPython extension of the ptsim package: thin handles over the C library.
 *
 * Every figure comes from the library (libptsim_io, libptsim_core); this file only moves values
 * between C structs and Python objects. A result struct is turned into a dict by a field table
 * whose names are the struct's own member names (SI units in the names), so the table cannot
 * invent a quantity; the Python layer (ptsim/__init__.py) maps those to the CLI's --json keys,
 * and tests/python/test_ptsim.py compares every key with `ptsim ... --json` for the same run.
 *
 * Handles: Model (a vehicle document and its immutable pt_model), Drive (a pt_drive: one run
 * set-up, read-only during runs), Cycle (a pt_series), Fastsim (a pt_fastsim model), FastsimDb.
 * Runs release the GIL: pt_drive_run and pt_fastsim_run take const handles and keep their state
 * on the stack, so one Drive or Fastsim can run on several threads at once. A Model's own state
 * is never written after creation.
 *
 * Errors raise ptsim.Error (a ValueError) with the one-line message of the CLI
 * (pt_io_format_diag: "FILE:LINE:COL: field: what is wrong") and the attributes field, file,
 * line, column and status.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "pt/pt.h"
#include "pt/pt_component.h"
#include "pt/pt_consumption.h"
#include "pt/pt_fastsim.h"
#include "pt/pt_io.h"
#include "pt/pt_perf.h"
#include "pt/pt_sweep.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#include <time.h>

static PyObject *pt_error; /* ptsim.Error */

/* ---- errors --------------------------------------------------------------------------- */

/* Raises ptsim.Error from a diagnostic; returns NULL for the caller to return. */
static PyObject *raise_diag(const pt_diag *diag)
{
    char line[2048];
    pt_io_format_diag(diag, line, sizeof line);
    PyObject *exc = PyObject_CallFunction(pt_error, "s", line);
    if (!exc) return NULL;
    PyObject *v;
    v = PyUnicode_FromString(diag->field);
    if (v) PyObject_SetAttrString(exc, "field", v), Py_DECREF(v);
    v = PyUnicode_FromString(diag->file);
    if (v) PyObject_SetAttrString(exc, "file", v), Py_DECREF(v);
    v = PyLong_FromLong(diag->line);
    if (v) PyObject_SetAttrString(exc, "line", v), Py_DECREF(v);
    v = PyLong_FromLong(diag->column);
    if (v) PyObject_SetAttrString(exc, "column", v), Py_DECREF(v);
    v = PyUnicode_FromString(pt_status_name(diag->status));
    if (v) PyObject_SetAttrString(exc, "status", v), Py_DECREF(v);
    PyErr_SetObject(pt_error, exc);
    Py_DECREF(exc);
    return NULL;
}

/* ---- struct to dict ------------------------------------------------------------------- */

typedef enum field_kind { FK_DOUBLE, FK_INT, FK_LONG } field_kind;
typedef struct field {
    const char *name;
    size_t offset;
    field_kind kind;
} field;
#define FD(type, member) {#member, offsetof(type, member), FK_DOUBLE}
#define FI(type, member) {#member, offsetof(type, member), FK_INT}
#define FL(type, member) {#member, offsetof(type, member), FK_LONG}

static int put_fields(PyObject *dict, const void *base, const field *f, int n, const char *prefix)
{
    char key[128];
    for (int i = 0; i < n; i++) {
        const char *p = (const char *)base + f[i].offset;
        PyObject *v;
        if (f[i].kind == FK_DOUBLE) {
            double d;
            memcpy(&d, p, sizeof d);
            v = PyFloat_FromDouble(d);
        } else if (f[i].kind == FK_INT) {
            int k;
            memcpy(&k, p, sizeof k);
            v = PyLong_FromLong(k);
        } else {
            long k;
            memcpy(&k, p, sizeof k);
            v = PyLong_FromLong(k);
        }
        if (!v) return -1;
        snprintf(key, sizeof key, "%s%s", prefix, f[i].name);
        int rc = PyDict_SetItemString(dict, key, v);
        Py_DECREF(v);
        if (rc) return -1;
    }
    return 0;
}
#define NF(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const field summary_fields[] = {
    FD(pt_run_summary, duration_s), FD(pt_run_summary, distance_m), FD(pt_run_summary, target_distance_m),
    FD(pt_run_summary, fuel_kg), FD(pt_run_summary, fuel_m3), FD(pt_run_summary, co2_kg),
    FD(pt_run_summary, soc_start), FD(pt_run_summary, soc_end), FD(pt_run_summary, battery_out_j),
    FD(pt_run_summary, battery_terminal_j), FD(pt_run_summary, wall_j), FD(pt_run_summary, usable_battery_j),
    FD(pt_run_summary, range_m), FD(pt_run_summary, trace_miss_max_mps), FI(pt_run_summary, trace_miss_steps),
    FL(pt_run_summary, fuel_map_out_of_range), FL(pt_run_summary, motor_map_out_of_range),
    FI(pt_run_summary, above_full_load_steps), FI(pt_run_summary, shifts), FD(pt_run_summary, engine_on_s),
    FD(pt_run_summary, fuel_cutoff_s), FD(pt_run_summary, idle_s), FD(pt_run_summary, mean_engine_efficiency),
    FD(pt_run_summary, accessory_unserved_j), FD(pt_run_summary, shift_loss_j), FD(pt_run_summary, shift_unpaid_j),
    FD(pt_run_summary, converter_loss_j), FD(pt_run_summary, lockup_share), FI(pt_run_summary, engine_starts),
    FD(pt_run_summary, traction_s), FD(pt_run_summary, electric_drive_s), FD(pt_run_summary, regen_recovered_j),
    FD(pt_run_summary, power_circulation_j), FD(pt_run_summary, soc_corrected_fuel_kg),
    FD(pt_run_summary, ecms_equivalence),
};
static const field energy_fields[] = {
    FD(pt_energy_audit, fuel_j), FD(pt_energy_audit, battery_j), FD(pt_energy_audit, aero_j),
    FD(pt_energy_audit, rolling_j), FD(pt_energy_audit, grade_j), FD(pt_energy_audit, kinetic_j),
    FD(pt_energy_audit, braking_j), FD(pt_energy_audit, driveline_loss_j), FD(pt_energy_audit, engine_loss_j),
    FD(pt_energy_audit, motor_loss_j), FD(pt_energy_audit, battery_loss_j), FD(pt_energy_audit, accessory_j),
    FD(pt_energy_audit, regen_j), FD(pt_energy_audit, generator_loss_j), FD(pt_energy_audit, residual_j),
};
static const field tractive_fields[] = {
    FD(pt_tractive_energy, positive_j), FD(pt_tractive_energy, negative_j),
    FD(pt_tractive_energy, positive_j_per_m), FD(pt_tractive_energy, negative_j_per_m),
    FD(pt_tractive_energy, share_aero), FD(pt_tractive_energy, share_rolling), FD(pt_tractive_energy, share_grade),
    FD(pt_tractive_energy, share_kinetic), FD(pt_tractive_energy, braking_j),
};
static const field sample_fields[] = {
    FD(pt_run_sample, time_s), FD(pt_run_sample, speed_target_mps), FD(pt_run_sample, speed_mps),
    FD(pt_run_sample, accel_mps2), FI(pt_run_sample, gear), FD(pt_run_sample, overall_ratio),
    FD(pt_run_sample, engine_speed_radps), FD(pt_run_sample, engine_torque_nm), FD(pt_run_sample, engine_power_w),
    FD(pt_run_sample, fuel_rate_kgps), FD(pt_run_sample, motor_speed_radps), FD(pt_run_sample, motor_torque_nm),
    FD(pt_run_sample, motor_power_w), FD(pt_run_sample, battery_power_w), FD(pt_run_sample, soc),
    FD(pt_run_sample, brake_power_w), FD(pt_run_sample, pedal),
};
static const field fastsim_fields[] = {
    FI(pt_fastsim_result, steps), FD(pt_fastsim_result, duration_s), FD(pt_fastsim_result, distance_m),
    FD(pt_fastsim_result, distance_mi), FD(pt_fastsim_result, target_distance_m), FD(pt_fastsim_result, fuel_j),
    FD(pt_fastsim_result, mpgge), FD(pt_fastsim_result, soc_start), FD(pt_fastsim_result, soc_end),
    FD(pt_fastsim_result, ess_dischg_j), FD(pt_fastsim_result, battery_kwh_per_mi),
    FD(pt_fastsim_result, trace_miss_max_mps), FI(pt_fastsim_result, trace_miss_steps),
    FD(pt_fastsim_result, trace_miss_dist_frac), FI(pt_fastsim_result, trace_miss), FD(pt_fastsim_result, drag_j),
    FD(pt_fastsim_result, ascent_j), FD(pt_fastsim_result, rolling_j), FD(pt_fastsim_result, friction_brake_j),
    FD(pt_fastsim_result, trans_loss_j), FD(pt_fastsim_result, mc_loss_j), FD(pt_fastsim_result, ess_loss_j),
    FD(pt_fastsim_result, aux_j), FD(pt_fastsim_result, fc_loss_j), FD(pt_fastsim_result, ke_j),
    FD(pt_fastsim_result, wheel_inertia_j), FD(pt_fastsim_result, regen_j),
    FD(pt_fastsim_result, energy_audit_error), FI(pt_fastsim_result, charge_balance_runs),
    FD(pt_fastsim_result, soc_corrected_fuel_j), FD(pt_fastsim_result, soc_corrected_mpgge),
    FD(pt_fastsim_result, soc_min),
};
static const field perf_fields[] = {
    FD(pt_perf_result, t_0_100_kmh_s), FD(pt_perf_result, t_0_60_mph_s), FD(pt_perf_result, t_0_400_m_s),
    FD(pt_perf_result, t_0_1000_m_s), FD(pt_perf_result, t_80_120_kmh_s), FD(pt_perf_result, speed_at_400_m_mps),
    FD(pt_perf_result, t_end_s), FD(pt_perf_result, v_end_mps), FD(pt_perf_result, x_end_m),
    FI(pt_perf_result, n_shifts), FD(pt_perf_result, launch_lockup_time_s), FD(pt_perf_result, shift_interruption_s),
};
static const field perf_static_fields[] = {
    FI(pt_perf_static, n_gears), FD(pt_perf_static, v_max_mps), FI(pt_perf_static, v_max_gear),
    FD(pt_perf_static, gradeability_max), FD(pt_perf_static, startability),
};
static const field coastdown_fields[] = {
    FD(pt_coastdown_fit, a_n), FD(pt_coastdown_fit, b_n_per_mps), FD(pt_coastdown_fit, c_n_per_mps2),
    FD(pt_coastdown_fit, sd_a_n), FD(pt_coastdown_fit, sd_b_n_per_mps), FD(pt_coastdown_fit, sd_c_n_per_mps2),
    FD(pt_coastdown_fit, rms_residual_mps), FD(pt_coastdown_fit, f0), FD(pt_coastdown_fit, f2_s2_per_m2),
    FD(pt_coastdown_fit, cda_m2), FI(pt_coastdown_fit, iterations), FD(pt_coastdown_fit, rcond),
};

/* a 1-D float64 array copied from n doubles */
static PyObject *array_from(const double *v, int n)
{
    npy_intp dims[1] = {n};
    PyObject *a = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (a && n > 0) memcpy(PyArray_DATA((PyArrayObject *)a), v, (size_t)n * sizeof *v);
    return a;
}

/* a contiguous float64 view (new reference) of any array-like, or NULL with an exception */
static PyArrayObject *as_doubles(PyObject *o, const char *what)
{
    PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY(o, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (!a) {
        PyErr_Format(PyExc_TypeError, "%s: expected a 1-D sequence of numbers", what);
        return NULL;
    }
    return a;
}

/* ---- Cycle ---------------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD
    pt_series *series;
    PyObject *name;
} CycleObject;

static PyTypeObject CycleType;

static void cycle_dealloc(CycleObject *self)
{
    pt_series_destroy(self->series);
    Py_XDECREF(self->name);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *cycle_wrap(pt_series *s, PyObject *name)
{
    CycleObject *c = PyObject_New(CycleObject, &CycleType);
    if (!c) {
        pt_series_destroy(s);
        return NULL;
    }
    c->series = s;
    Py_INCREF(name);
    c->name = name;
    return (PyObject *)c;
}

static PyObject *cycle_load(PyObject *mod, PyObject *arg)
{
    (void)mod;
    const char *name = PyUnicode_AsUTF8(arg);
    if (!name) return NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_series *s = NULL;
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_io_cycle_load(name, &s, &diag);
    Py_END_ALLOW_THREADS
    if (st != PT_OK) return raise_diag(&diag);
    return cycle_wrap(s, arg);
}

static PyObject *cycle_from_arrays(PyObject *mod, PyObject *args)
{
    (void)mod;
    PyObject *t, *v, *g = Py_None, *name;
    if (!PyArg_ParseTuple(args, "OOOU", &t, &v, &g, &name)) return NULL;
    PyArrayObject *at = as_doubles(t, "time_s"), *av = at ? as_doubles(v, "speed_mps") : NULL, *ag = NULL;
    if (av && g != Py_None) ag = as_doubles(g, "grade");
    PyObject *res = NULL;
    if (av && (g == Py_None || ag)) {
        npy_intp n = PyArray_DIM(at, 0);
        if (PyArray_DIM(av, 0) != n || (ag && PyArray_DIM(ag, 0) != n)) {
            PyErr_SetString(PyExc_ValueError, "cycle: time_s, speed_mps and grade must have the same length");
        } else if (n > INT32_MAX) {
            PyErr_SetString(PyExc_ValueError, "cycle: too many samples");
        } else {
            pt_diag diag;
            pt_diag_clear(&diag);
            pt_series *s = NULL;
            if (pt_series_create((int)n, PyArray_DATA(at), PyArray_DATA(av), ag ? PyArray_DATA(ag) : NULL, &s, &diag) != PT_OK)
                raise_diag(&diag);
            else
                res = cycle_wrap(s, name);
        }
    }
    Py_XDECREF(at);
    Py_XDECREF(av);
    Py_XDECREF(ag);
    return res;
}

static PyObject *cycle_arrays(CycleObject *self, PyObject *unused)
{
    (void)unused;
    const pt_series *s = self->series;
    return Py_BuildValue("(NNNi)", array_from(s->time_s, s->n), array_from(s->speed_mps, s->n),
                         array_from(s->grade, s->n), s->has_grade);
}

static PyObject *cycle_stats(CycleObject *self, PyObject *unused)
{
    (void)unused;
    static const field f[] = {
        FD(pt_cycle_stats, duration_s), FD(pt_cycle_stats, distance_m), FD(pt_cycle_stats, mean_speed_mps),
        FD(pt_cycle_stats, mean_running_speed_mps), FD(pt_cycle_stats, max_speed_mps),
        FD(pt_cycle_stats, max_accel_mps2), FD(pt_cycle_stats, max_decel_mps2), FD(pt_cycle_stats, mean_accel_mps2),
        FD(pt_cycle_stats, mean_decel_mps2), FD(pt_cycle_stats, idle_fraction), FD(pt_cycle_stats, accel_fraction),
        FD(pt_cycle_stats, decel_fraction), FD(pt_cycle_stats, cruise_fraction), FI(pt_cycle_stats, stops),
        FD(pt_cycle_stats, positive_kinetic_energy_mps2), FD(pt_cycle_stats, rms_accel_mps2),
        FD(pt_cycle_stats, max_grade), FD(pt_cycle_stats, min_grade),
    };
    pt_cycle_stats cs;
    pt_cycle_stats_compute(self->series, &cs);
    PyObject *d = PyDict_New();
    if (d && put_fields(d, &cs, f, NF(f), "")) Py_CLEAR(d);
    return d;
}

static Py_ssize_t cycle_len(CycleObject *self) { return self->series->n; }

static PyObject *cycle_get_name(CycleObject *self, void *closure)
{
    (void)closure;
    Py_INCREF(self->name);
    return self->name;
}

static PyMethodDef cycle_methods[] = {
    {"arrays", (PyCFunction)cycle_arrays, METH_NOARGS, "(time_s, speed_mps, grade, has_grade): copies"},
    {"stats", (PyCFunction)cycle_stats, METH_NOARGS, "the cycle statistics (pt_cycle_stats), SI"},
    {NULL, NULL, 0, NULL},
};
static PyGetSetDef cycle_getset[] = {{"name", (getter)cycle_get_name, NULL, "the name or path given", NULL},
                                     {NULL, NULL, NULL, NULL, NULL}};
static PySequenceMethods cycle_seq = {.sq_length = (lenfunc)cycle_len};

static PyTypeObject CycleType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "ptsim._ptsim.Cycle",
    .tp_basicsize = sizeof(CycleObject),
    .tp_dealloc = (destructor)cycle_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "a driving cycle (pt_series): time, speed and grade, immutable",
    .tp_methods = cycle_methods,
    .tp_getset = cycle_getset,
    .tp_as_sequence = &cycle_seq,
};

static PyObject *cycle_names(PyObject *mod, PyObject *unused)
{
    (void)mod, (void)unused;
    int n = pt_io_builtin_cycle_count();
    PyObject *l = PyList_New(n);
    for (int i = 0; l && i < n; i++) {
        PyObject *s = PyUnicode_FromString(pt_io_builtin_cycle_name(i));
        if (!s) {
            Py_CLEAR(l);
            break;
        }
        PyList_SET_ITEM(l, i, s);
    }
    return l;
}

/* ---- Model ---------------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD
    pt_vehicle_doc *doc; /* owned, or the parent's (a derived model) */
    pt_model *model;
    PyObject *parent;    /* the Model whose doc a derived model reads, or NULL */
} ModelObject;

static PyTypeObject ModelType;

static void model_dealloc(ModelObject *self)
{
    pt_model_destroy(self->model);
    if (self->parent) Py_DECREF(self->parent);
    else pt_vehicle_doc_destroy(self->doc);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* the list of "key=value" strings as a C array (pointers into the list's str objects) */
static int overrides_of(PyObject *list, const char ***out, int *n)
{
    *out = NULL;
    *n = 0;
    if (list == Py_None) return 0;
    Py_ssize_t k = PyList_Size(list);
    if (k < 0) return -1;
    const char **v = PyMem_Calloc((size_t)k + 1, sizeof *v);
    if (!v) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < k; i++) {
        v[i] = PyUnicode_AsUTF8(PyList_GET_ITEM(list, i));
        if (!v[i]) {
            PyMem_Free(v);
            return -1;
        }
    }
    *out = v;
    *n = (int)k;
    return 0;
}

/* load(path, overrides, scope) or, with text given, parse(text, source, base_dir, overrides, scope) */
static PyObject *model_build(const char *path, const char *text, Py_ssize_t text_len, const char *base_dir,
                             PyObject *overrides, int scope)
{
    const char **ov;
    int nov;
    if (overrides_of(overrides, &ov, &nov)) return NULL;
    pt_vehicle_load_opts opts = {ov, nov, scope};
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_vehicle_doc *doc = NULL;
    pt_model *m = NULL;
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = text ? pt_io_vehicle_parse(text, (size_t)text_len, path, base_dir, &opts, &doc, &diag)
              : pt_io_vehicle_load(path, &opts, &doc, &diag);
    if (st == PT_OK) st = pt_vehicle_doc_model(doc, &m, &diag);
    Py_END_ALLOW_THREADS
    PyMem_Free(ov);
    if (st != PT_OK) {
        pt_vehicle_doc_destroy(doc);
        return raise_diag(&diag);
    }
    ModelObject *o = PyObject_New(ModelObject, &ModelType);
    if (!o) {
        pt_model_destroy(m);
        pt_vehicle_doc_destroy(doc);
        return NULL;
    }
    o->doc = doc;
    o->model = m;
    o->parent = NULL;
    return (PyObject *)o;
}

/* derive({path: value}) -> a Model of this one's def with numeric keys set (in the file's
 * units, pt_vehicle_def_set_number: the key table of the YAML reader and --set), built without
 * reading the file again; it shares this model's document (map arrays, key places) */
static PyObject *model_derive(ModelObject *self, PyObject *values)
{
    if (!PyDict_Check(values)) {
        PyErr_SetString(PyExc_TypeError, "derive: expected a dict of key path -> number");
        return NULL;
    }
    pt_vehicle_def def = *pt_model_def(self->model);
    pt_diag diag;
    pt_diag_clear(&diag);
    PyObject *k, *v;
    Py_ssize_t pos = 0;
    while (PyDict_Next(values, &pos, &k, &v)) {
        const char *path = PyUnicode_AsUTF8(k);
        double x = PyFloat_AsDouble(v);
        if (!path || (x == -1.0 && PyErr_Occurred())) return NULL;
        if (pt_vehicle_def_set_number(&def, path, x, &diag) != PT_OK) return raise_diag(&diag);
    }
    pt_model *m = NULL;
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_model_create(&def, &m, &diag);
    if (st != PT_OK) pt_vehicle_doc_locate(self->doc, &diag);
    Py_END_ALLOW_THREADS
    if (st != PT_OK) return raise_diag(&diag);
    ModelObject *o = PyObject_New(ModelObject, &ModelType);
    if (!o) {
        pt_model_destroy(m);
        return NULL;
    }
    o->doc = self->doc;
    o->model = m;
    o->parent = self->parent ? self->parent : (PyObject *)self;
    Py_INCREF(o->parent);
    return (PyObject *)o;
}

static PyObject *model_load(PyObject *mod, PyObject *args)
{
    (void)mod;
    const char *path;
    PyObject *ov = Py_None;
    int scope = PT_LOAD_VEHICLE;
    if (!PyArg_ParseTuple(args, "s|Oi", &path, &ov, &scope)) return NULL;
    return model_build(path, NULL, 0, NULL, ov, scope);
}

static PyObject *model_parse(PyObject *mod, PyObject *args)
{
    (void)mod;
    const char *text, *source, *base_dir;
    Py_ssize_t len;
    PyObject *ov = Py_None;
    int scope = PT_LOAD_VEHICLE;
    if (!PyArg_ParseTuple(args, "s#ss|Oi", &text, &len, &source, &base_dir, &ov, &scope)) return NULL;
    return model_build(source, text, len, base_dir, ov, scope);
}

static PyObject *model_info(ModelObject *self, PyObject *unused)
{
    (void)unused;
    const pt_vehicle_def *d = pt_model_def(self->model);
    pt_powertrain ptr = PT_POWERTRAIN_ENGINE;
    pt_model_powertrain(self->model, &ptr, NULL);
    static const char *const arch[] = {"conventional", "bev", "series", "parallel", "power_split"};
    int a = (int)d->hybrid.architecture;
    const pt_body_def *bd = &d->body;
    /* the rolling-resistance form of the file, named as `ptsim roadload --json` names it */
    const char *rolling = bd->rolling_form == PT_ROLLING_FORM_POWER_LAW ? "power_law"
                          : bd->rolling_form == PT_ROLLING_FORM_WONG    ? "wong"
                          : bd->rolling_model == PT_ROLLING_ROAD_LOAD   ? "road_load"
                          : bd->rolling_model == PT_ROLLING_POLYNOMIAL  ? "polynomial"
                                                                        : "constant";
    double ca, cb, cc;
    pt_model_road_load_coefficients(self->model, &ca, &cb, &cc);
    return Py_BuildValue("{s:s,s:i,s:s,s:d,s:s,s:d,s:d,s:d,s:i,s:i,s:i,s:d,s:d}", "name", d->name, "powertrain", (int)ptr,
                         "architecture", a >= 0 && a < 5 ? arch[a] : "conventional", "fuel_density_kg_per_m3",
                         pt_model_fuel_properties(self->model).density_kg_per_m3, "rolling_model", rolling, "a_n", ca,
                         "b_n_per_mps", cb, "c_n_per_mps2", cc, "gears", pt_model_gear_count(self->model), "has_engine",
                         pt_model_has_engine(self->model), "has_motor", pt_model_has_motor(self->model), "mass_kg",
                         d->body.mass_kg, "mass_factor_neutral", pt_model_mass_factor(self->model, -1));
}

/* road_forces(speeds_mps, grade) -> (rolling_n, aero_n, grade_n, total_n, power_w) arrays */
static PyObject *model_road_forces(ModelObject *self, PyObject *args)
{
    PyObject *sp;
    double grade;
    if (!PyArg_ParseTuple(args, "Od", &sp, &grade)) return NULL;
    PyArrayObject *a = as_doubles(sp, "speed_mps");
    if (!a) return NULL;
    npy_intp n = PyArray_DIM(a, 0);
    PyObject *out[5];
    for (int k = 0; k < 5; k++) out[k] = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    for (int k = 0; k < 5; k++)
        if (!out[k]) {
            for (int j = 0; j < 5; j++) Py_XDECREF(out[j]);
            Py_DECREF(a);
            return NULL;
        }
    const double *v = PyArray_DATA(a);
    double *o[5];
    for (int k = 0; k < 5; k++) o[k] = PyArray_DATA((PyArrayObject *)out[k]);
    for (npy_intp i = 0; i < n; i++) {
        pt_road_forces r;
        pt_road_forces_eval(self->model, v[i], grade, &r);
        o[0][i] = r.rolling_n, o[1][i] = r.aero_n, o[2][i] = r.grade_n, o[3][i] = r.total_n, o[4][i] = r.power_w;
    }
    Py_DECREF(a);
    return Py_BuildValue("(NNNNN)", out[0], out[1], out[2], out[3], out[4]);
}

/* full_load() -> (speed_radps, torque_nm) of the engine's full-load curve, or None */
static PyObject *model_full_load(ModelObject *self, PyObject *unused)
{
    (void)unused;
    const pt_table1d *t = pt_model_full_load(self->model);
    if (!t) Py_RETURN_NONE;
    return Py_BuildValue("(NN)", array_from(t->x, t->n), array_from(t->y, t->n));
}

/* fuel_map() -> (speed_radps, torque_nm, fuel_rate_kgps[speed, torque]) or None */
static PyObject *model_fuel_map(ModelObject *self, PyObject *unused)
{
    (void)unused;
    const pt_table2d *t = pt_model_fuel_map(self->model);
    if (!t) Py_RETURN_NONE;
    npy_intp dims[2] = {t->nx, t->ny};
    PyObject *z = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (!z) return NULL;
    memcpy(PyArray_DATA((PyArrayObject *)z), t->z, (size_t)t->nx * (size_t)t->ny * sizeof(double));
    return Py_BuildValue("(NNN)", array_from(t->x, t->nx), array_from(t->y, t->ny), z);
}

/* perf(mode, power_w, torque_nm, grade, shift_rule) -> dict of pt_perf_result and pt_perf_static */
static PyObject *model_perf(ModelObject *self, PyObject *args)
{
    int mode, shift_rule;
    double power_w, torque_nm, grade;
    if (!PyArg_ParseTuple(args, "idddi", &mode, &power_w, &torque_nm, &grade, &shift_rule)) return NULL;
    pt_perf_opts po = pt_perf_opts_default();
    po.mode = (pt_perf_mode)mode;
    po.power_w = power_w;
    po.torque_nm = torque_nm;
    po.grade = grade;
    po.shift = (pt_shift_rule)shift_rule;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_perf_result r;
    pt_perf_static st;
    pt_perf_sim *sim = NULL;
    pt_status s;
    int geared = 0;
    Py_BEGIN_ALLOW_THREADS
    s = pt_perf_sim_create(self->model, &po, 0, &sim, &diag);
    if (s == PT_OK) s = pt_perf_run(sim, &r, &diag);
    else pt_vehicle_doc_locate(self->doc, &diag);
    if (s == PT_OK) s = pt_perf_static_analysis(sim, &st, &diag);
    if (s == PT_OK) geared = pt_perf_gear_count(sim) > 0;
    pt_perf_sim_destroy(sim);
    Py_END_ALLOW_THREADS
    if (s != PT_OK) return raise_diag(&diag);
    PyObject *d = PyDict_New();
    if (!d || put_fields(d, &r, perf_fields, NF(perf_fields), "") ||
        put_fields(d, &st, perf_static_fields, NF(perf_static_fields), "")) {
        Py_XDECREF(d);
        return NULL;
    }
    int ok = !PyDict_SetItemString(d, "geared", geared ? Py_True : Py_False);
    PyObject *v;
    if (ok) ok = (v = array_from(r.shift_speeds_mps, r.n_shifts)) && !PyDict_SetItemString(d, "shift_speeds_mps", v), Py_XDECREF(v);
    if (ok) ok = (v = array_from(st.v_max_gear_mps, st.n_gears)) && !PyDict_SetItemString(d, "v_max_gear_mps", v), Py_XDECREF(v);
    if (ok) ok = (v = array_from(st.gradeability_gear, st.n_gears)) && !PyDict_SetItemString(d, "gradeability_gear", v), Py_XDECREF(v);
    if (!ok) Py_CLEAR(d);
    return d;
}

/* coastdown(v0_mps, v_end_mps, grade, sample_dt_s) -> (time_s, speed_mps, distance_m) */
static PyObject *model_coastdown(ModelObject *self, PyObject *args)
{
    pt_coastdown_opts o = pt_coastdown_opts_default();
    if (!PyArg_ParseTuple(args, "dddd", &o.v0_mps, &o.v_end_mps, &o.grade, &o.sample_dt_s)) return NULL;
    if (!(o.sample_dt_s > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "coastdown: sample_dt_s must be positive");
        return NULL;
    }
    int cap = 200000;
    double *buf = PyMem_RawMalloc(3 * (size_t)cap * sizeof *buf);
    if (!buf) return PyErr_NoMemory();
    int n = 0;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_coastdown_simulate(self->model, &o, cap, buf, buf + cap, buf + 2 * (size_t)cap, &n, &diag);
    Py_END_ALLOW_THREADS
    PyObject *res = st == PT_OK ? Py_BuildValue("(NNN)", array_from(buf, n), array_from(buf + cap, n),
                                                array_from(buf + 2 * (size_t)cap, n))
                                : raise_diag(&diag);
    PyMem_RawFree(buf);
    return res;
}

static PyObject *fastsim_wrap(pt_fastsim *m);

/* fastsim() -> the FASTSim model of the file's fastsim: section */
static PyObject *model_fastsim(ModelObject *self, PyObject *unused)
{
    (void)unused;
    const pt_vehicle_def *def = pt_model_def(self->model);
    pt_fastsim_body body;
    pt_fastsim_body_from_vehicle(def, &body);
    pt_fastsim *m = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_fastsim_create(&def->fastsim, &body, &m, &diag) != PT_OK) {
        pt_vehicle_doc_locate(self->doc, &diag);
        return raise_diag(&diag);
    }
    return fastsim_wrap(m);
}

static PyMethodDef model_methods[] = {
    {"derive", (PyCFunction)model_derive, METH_O, "derive({path: value}) -> Model with numeric keys set"},
    {"info", (PyCFunction)model_info, METH_NOARGS, "name, powertrain, road-load coefficients, ..."},
    {"road_forces", (PyCFunction)model_road_forces, METH_VARARGS, "road_forces(speeds_mps, grade)"},
    {"full_load", (PyCFunction)model_full_load, METH_NOARGS, "(speed_radps, torque_nm) or None"},
    {"fuel_map", (PyCFunction)model_fuel_map, METH_NOARGS, "(speed_radps, torque_nm, fuel_rate_kgps) or None"},
    {"perf", (PyCFunction)model_perf, METH_VARARGS, "perf(mode, power_w, torque_nm, grade, shift_rule)"},
    {"coastdown", (PyCFunction)model_coastdown, METH_VARARGS, "coastdown(v0_mps, v_end_mps, grade, sample_dt_s)"},
    {"fastsim", (PyCFunction)model_fastsim, METH_NOARGS, "the FASTSim model of the fastsim: section"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "ptsim._ptsim.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_dealloc = (destructor)model_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "a vehicle document and its immutable model",
    .tp_methods = model_methods,
};

/* ---- Drive ---------------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD
    PyObject *model; /* the ModelObject the drive reads */
    pt_drive *drive;
} DriveObject;

static PyTypeObject DriveType;

static void drive_dealloc(DriveObject *self)
{
    pt_drive_destroy(self->drive);
    Py_XDECREF(self->model);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Drive(model, method, fuel_model, shift, controller, ecms_s, torque_reserve, upshift_radps,
 *       downshift_radps, start_stop, fuel_cutoff, accessory_w, trace_tolerance_mps, willans_e) */
static PyObject *drive_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    (void)kw;
    ModelObject *m;
    pt_run_opts o = pt_run_opts_default();
    int method, fuel_model, shift, controller;
    double acc_w, tol;
    if (!PyArg_ParseTuple(args, "O!iiiiddddiiddd", &ModelType, &m, &method, &fuel_model, &shift, &controller,
                          &o.ecms_equivalence, &o.torque_reserve, &o.upshift_speed_radps, &o.downshift_speed_radps,
                          &o.start_stop, &o.fuel_cutoff, &acc_w, &tol, &o.willans.efficiency))
        return NULL;
    o.method = (pt_run_method)method;
    o.fuel_model = (pt_fuel_model)fuel_model;
    o.shift = (pt_shift_strategy)shift;
    o.controller = (pt_energy_control)controller;
    if (acc_w >= 0.0) o.accessory_power_w = acc_w;
    if (tol > 0.0) o.trace_tolerance_mps = tol;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_drive *d = NULL;
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_drive_create(m->model, &o, &d, &diag);
    if (st != PT_OK) pt_vehicle_doc_locate(m->doc, &diag);
    Py_END_ALLOW_THREADS
    if (st != PT_OK) return raise_diag(&diag);
    DriveObject *self = (DriveObject *)type->tp_alloc(type, 0);
    if (!self) {
        pt_drive_destroy(d);
        return NULL;
    }
    Py_INCREF(m);
    self->model = (PyObject *)m;
    self->drive = d;
    return (PyObject *)self;
}

static PyObject *steps_dict(const void *rows, size_t row_size, int n, const field *f, int nf);

typedef struct rec_buf {
    int n, cap;
    pt_run_sample *s;
    int failed;
} rec_buf;

/* the recorder runs without the GIL: the raw allocator needs none */
static int record(void *ctx, const pt_run_sample *s)
{
    rec_buf *b = ctx;
    if (b->n == b->cap) {
        int nc = b->cap ? 2 * b->cap : 2048;
        pt_run_sample *ns = PyMem_RawRealloc(b->s, (size_t)nc * sizeof *ns);
        if (!ns) {
            b->failed = 1;
            return 1;
        }
        b->s = ns;
        b->cap = nc;
    }
    b->s[b->n++] = *s;
    return 0;
}

/* The summary as one flat tuple, in the order of SUMMARY_KEYS (the member names of
 * pt_run_summary, then "energy." and "tractive." ones): a tuple of numbers is the cheapest
 * object to hand back per run; the Python layer zips it with the keys when a figure is read. */
static PyObject *put_tuple(PyObject *t, Py_ssize_t at, const void *base, const field *f, int n)
{
    for (int i = 0; i < n; i++) {
        const char *p = (const char *)base + f[i].offset;
        PyObject *v;
        if (f[i].kind == FK_DOUBLE) {
            double d;
            memcpy(&d, p, sizeof d);
            v = PyFloat_FromDouble(d);
        } else if (f[i].kind == FK_INT) {
            int k;
            memcpy(&k, p, sizeof k);
            v = PyLong_FromLong(k);
        } else {
            long k;
            memcpy(&k, p, sizeof k);
            v = PyLong_FromLong(k);
        }
        if (!v) return NULL;
        PyTuple_SET_ITEM(t, at + i, v);
    }
    return t;
}

#define N_SUMMARY (NF(summary_fields) + NF(energy_fields) + NF(tractive_fields))

static PyObject *summary_tuple(const pt_run_summary *s)
{
    PyObject *t = PyTuple_New(N_SUMMARY);
    if (!t) return NULL;
    if (!put_tuple(t, 0, s, summary_fields, NF(summary_fields)) ||
        !put_tuple(t, NF(summary_fields), &s->energy, energy_fields, NF(energy_fields)) ||
        !put_tuple(t, NF(summary_fields) + NF(energy_fields), &s->tractive, tractive_fields, NF(tractive_fields))) {
        Py_DECREF(t); /* unset items are NULL: Py_XDECREF'd by the tuple */
        return NULL;
    }
    return t;
}

static PyObject *summary_keys(void)
{
    PyObject *t = PyTuple_New(N_SUMMARY);
    const field *tab[3] = {summary_fields, energy_fields, tractive_fields};
    const int n[3] = {NF(summary_fields), NF(energy_fields), NF(tractive_fields)};
    const char *prefix[3] = {"", "energy.", "tractive."};
    Py_ssize_t k = 0;
    for (int j = 0; t && j < 3; j++)
        for (int i = 0; i < n[j]; i++) {
            PyObject *s = PyUnicode_FromFormat("%s%s", prefix[j], tab[j][i].name);
            if (!s) {
                Py_CLEAR(t);
                break;
            }
            PyTuple_SET_ITEM(t, k++, s);
        }
    return t;
}

/* run(cycle, record) -> (summary tuple, samples dict or None); the GIL is released during the run */
static PyObject *drive_run(DriveObject *self, PyObject *args)
{
    CycleObject *c;
    int rec = 0;
    if (!PyArg_ParseTuple(args, "O!|p", &CycleType, &c, &rec)) return NULL;
    rec_buf b = {0, 0, NULL, 0};
    pt_run_summary s;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_drive_run(self->drive, c->series, rec ? record : NULL, &b, &s, &diag);
    Py_END_ALLOW_THREADS
    if (st != PT_OK && st != PT_ERR_INFEASIBLE) {
        PyMem_RawFree(b.s);
        if (b.failed) return PyErr_NoMemory();
        return raise_diag(&diag);
    }
    PyObject *sd = summary_tuple(&s);
    PyObject *samples = NULL;
    if (sd && rec) {
        samples = steps_dict(b.s, sizeof *b.s, b.n, sample_fields, NF(sample_fields));
        if (!samples) Py_CLEAR(sd);
    }
    PyMem_RawFree(b.s);
    if (!sd) return NULL;
    if (!rec) {
        Py_INCREF(Py_None);
        samples = Py_None;
    }
    return Py_BuildValue("(NN)", sd, samples);
}

/* _time_runs(cycle, n) -> n durations (s) of pt_drive_run alone, timed in C: the reference
 * bench/bench_python.py subtracts to get the binding's overhead in the same process */
static PyObject *drive_time_runs(DriveObject *self, PyObject *args)
{
    CycleObject *c;
    int n;
    if (!PyArg_ParseTuple(args, "O!i", &CycleType, &c, &n)) return NULL;
    if (n < 1 || n > 1000000) {
        PyErr_SetString(PyExc_ValueError, "_time_runs: n out of range");
        return NULL;
    }
    double *t = PyMem_RawMalloc((size_t)n * sizeof *t);
    if (!t) return PyErr_NoMemory();
    pt_status st = PT_OK;
    Py_BEGIN_ALLOW_THREADS
    for (int i = 0; i < n && st == PT_OK; i++) {
        struct timespec a, b;
        pt_run_summary s;
        clock_gettime(CLOCK_MONOTONIC, &a);
        st = pt_drive_run(self->drive, c->series, NULL, NULL, &s, NULL);
        clock_gettime(CLOCK_MONOTONIC, &b);
        if (st == PT_ERR_INFEASIBLE) st = PT_OK;
        t[i] = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
    }
    Py_END_ALLOW_THREADS
    PyObject *res = st == PT_OK ? array_from(t, n) : PyErr_Format(PyExc_RuntimeError, "_time_runs: the run failed");
    PyMem_RawFree(t);
    return res;
}

static PyObject *drive_is_electric(DriveObject *self, PyObject *unused)
{
    (void)unused;
    return PyBool_FromLong(pt_drive_is_electric(self->drive));
}

static PyMethodDef drive_methods[] = {
    {"run", (PyCFunction)drive_run, METH_VARARGS, "run(cycle, record=False) -> (summary, samples)"},
    {"_time_runs", (PyCFunction)drive_time_runs, METH_VARARGS, "_time_runs(cycle, n): C-timed runs (bench)"},
    {"is_electric", (PyCFunction)drive_is_electric, METH_NOARGS, "1 for a battery-electric set-up"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject DriveType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "ptsim._ptsim.Drive",
    .tp_basicsize = sizeof(DriveObject),
    .tp_dealloc = (destructor)drive_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "a run set-up (pt_drive) of a Model and run options; read-only during runs",
    .tp_methods = drive_methods,
    .tp_new = drive_new,
};

/* ---- FASTSim -------------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD
    pt_fastsim *model;
} FastsimObject;

static PyTypeObject FastsimType;

static void fastsim_dealloc(FastsimObject *self)
{
    pt_fastsim_destroy(self->model);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *fastsim_wrap(pt_fastsim *m)
{
    FastsimObject *o = PyObject_New(FastsimObject, &FastsimType);
    if (!o) {
        pt_fastsim_destroy(m);
        return NULL;
    }
    o->model = m;
    return (PyObject *)o;
}

static PyObject *fastsim_result_dict(const pt_fastsim_result *r)
{
    static const char *const names[] = {"none", "conv", "hev", "phev", "bev"};
    PyObject *d = PyDict_New();
    if (!d || put_fields(d, r, fastsim_fields, NF(fastsim_fields), "")) {
        Py_XDECREF(d);
        return NULL;
    }
    int p = (int)r->powertrain;
    PyObject *v = PyUnicode_FromString(p >= PT_FASTSIM_CONV && p <= PT_FASTSIM_BEV ? names[p] : "none");
    if (!v || PyDict_SetItemString(d, "powertrain", v)) Py_CLEAR(d);
    Py_XDECREF(v);
    return d;
}

static const field fastsim_step_fields[] = {
    FD(pt_fastsim_step, time_s), FD(pt_fastsim_step, dt_s), FD(pt_fastsim_step, speed_target_mps),
    FD(pt_fastsim_step, speed_mps), FI(pt_fastsim_step, trace_met), FD(pt_fastsim_step, drag_w),
    FD(pt_fastsim_step, accel_w), FD(pt_fastsim_step, ascent_w), FD(pt_fastsim_step, rolling_w),
    FD(pt_fastsim_step, wheel_inertia_w), FD(pt_fastsim_step, wheel_w), FD(pt_fastsim_step, regen_brake_w),
    FD(pt_fastsim_step, friction_brake_w), FD(pt_fastsim_step, trans_out_w), FD(pt_fastsim_step, trans_in_w),
    FD(pt_fastsim_step, fc_max_out_w), FD(pt_fastsim_step, trans_max_out_w), FD(pt_fastsim_step, fc_out_w),
    FD(pt_fastsim_step, fc_in_w), FD(pt_fastsim_step, mc_mech_w), FD(pt_fastsim_step, mc_elec_w),
    FD(pt_fastsim_step, ess_out_w), FD(pt_fastsim_step, ess_loss_w), FD(pt_fastsim_step, aux_w),
    FD(pt_fastsim_step, soc),
};

/* the steps of one FASTSim run, up to the cycle's length (the run reports steps 1..n-1) */
typedef struct fs_rec {
    int n, cap;
    pt_fastsim_step *s;
} fs_rec;

static void fs_record(void *ctx, const pt_fastsim_step *s)
{
    fs_rec *r = ctx;
    if (r->n < r->cap) r->s[r->n++] = *s;
}

static PyObject *steps_dict(const void *rows, size_t row_size, int n, const field *f, int nf)
{
    PyObject *d = PyDict_New();
    npy_intp dims = n;
    for (int k = 0; d && k < nf; k++) {
        PyObject *a = PyArray_SimpleNew(1, &dims, f[k].kind == FK_INT ? NPY_INT32 : NPY_DOUBLE);
        if (!a) {
            Py_CLEAR(d);
            break;
        }
        char *dst = PyArray_DATA((PyArrayObject *)a);
        size_t w = f[k].kind == FK_INT ? sizeof(int) : sizeof(double);
        for (int i = 0; i < n; i++) memcpy(dst + (size_t)i * w, (const char *)rows + (size_t)i * row_size + f[k].offset, w);
        if (PyDict_SetItemString(d, f[k].name, a)) Py_CLEAR(d);
        Py_DECREF(a);
    }
    return d;
}

/* run(cycle, init_soc=nan, record=False) -> (dict (pt_fastsim_result), steps dict or None); the
 * GIL is released during the run */
static PyObject *fastsim_run(FastsimObject *self, PyObject *args)
{
    CycleObject *c;
    double soc = (double)NAN;
    int rec = 0;
    if (!PyArg_ParseTuple(args, "O!|dp", &CycleType, &c, &soc, &rec)) return NULL;
    fs_rec r = {0, 0, NULL};
    if (rec) {
        r.cap = c->series->n;
        r.s = PyMem_Calloc((size_t)r.cap, sizeof *r.s);
        if (!r.s) return PyErr_NoMemory();
    }
    pt_fastsim_result res;
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_fastsim_run(self->model, c->series, soc, rec ? fs_record : NULL, &r, &res);
    Py_END_ALLOW_THREADS
    if (st != PT_OK) {
        PyMem_Free(r.s);
        pt_diag diag;
        pt_diag_clear(&diag);
        pt_diag_fail(&diag, st, "cycle", NULL, NULL);
        return raise_diag(&diag);
    }
    PyObject *d = fastsim_result_dict(&res), *steps = NULL;
    if (d && rec) {
        steps = steps_dict(r.s, sizeof *r.s, r.n, fastsim_step_fields, NF(fastsim_step_fields));
        if (!steps) Py_CLEAR(d);
    }
    PyMem_Free(r.s);
    if (!d) return NULL;
    if (!rec) {
        Py_INCREF(Py_None);
        steps = Py_None;
    }
    return Py_BuildValue("(NN)", d, steps);
}

/* label(udds, hwfet) -> the label figures (pt_fastsim_label's scalars) */
static PyObject *fastsim_label(FastsimObject *self, PyObject *args)
{
    CycleObject *u, *h;
    if (!PyArg_ParseTuple(args, "O!O!", &CycleType, &u, &CycleType, &h)) return NULL;
    static const field f[] = {
        FI(pt_fastsim_label, adj_set_2017), FD(pt_fastsim_label, lab_city_mpgge),
        FD(pt_fastsim_label, lab_highway_mpgge), FD(pt_fastsim_label, lab_combined_mpgge),
        FD(pt_fastsim_label, adj_city_mpgge), FD(pt_fastsim_label, adj_highway_mpgge),
        FD(pt_fastsim_label, adj_combined_mpgge), FD(pt_fastsim_label, lab_city_kwh_per_mi),
        FD(pt_fastsim_label, lab_highway_kwh_per_mi), FD(pt_fastsim_label, lab_combined_kwh_per_mi),
        FD(pt_fastsim_label, adj_city_kwh_per_mi), FD(pt_fastsim_label, adj_highway_kwh_per_mi),
        FD(pt_fastsim_label, adj_combined_kwh_per_mi), FD(pt_fastsim_label, range_mi),
        FD(pt_fastsim_label, range_python_mi), FD(pt_fastsim_label, utility_factor), FD(pt_fastsim_label, cd_miles),
        FD(pt_fastsim_label, adj_cd_combined_mpgge), FD(pt_fastsim_label, adj_cs_combined_mpgge),
    };
    pt_fastsim_label lab;
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_fastsim_label_run(self->model, u->series, h->series, &lab);
    Py_END_ALLOW_THREADS
    if (st != PT_OK) {
        pt_diag diag;
        pt_diag_clear(&diag);
        pt_diag_fail(&diag, st, "cycle", NULL, NULL);
        return raise_diag(&diag);
    }
    PyObject *d = PyDict_New();
    if (d && put_fields(d, &lab, f, NF(f), "")) Py_CLEAR(d);
    return d;
}

static PyMethodDef fastsim_methods[] = {
    {"run", (PyCFunction)fastsim_run, METH_VARARGS, "run(cycle, init_soc=nan) -> dict"},
    {"label", (PyCFunction)fastsim_label, METH_VARARGS, "label(udds, hwfet) -> dict"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject FastsimType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "ptsim._ptsim.Fastsim",
    .tp_basicsize = sizeof(FastsimObject),
    .tp_dealloc = (destructor)fastsim_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "FASTSim's 1-s model of one vehicle (pt_fastsim), read-only during runs",
    .tp_methods = fastsim_methods,
};

typedef struct {
    PyObject_HEAD
    pt_fastsim_db *db;
    PyObject *path;
} FastsimDbObject;

static PyTypeObject FastsimDbType;

static void fastsim_db_dealloc(FastsimDbObject *self)
{
    pt_fastsim_db_destroy(self->db);
    Py_XDECREF(self->path);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *fastsim_db_load(PyObject *mod, PyObject *arg)
{
    (void)mod;
    const char *path = PyUnicode_AsUTF8(arg);
    if (!path) return NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_fastsim_db *db = NULL;
    pt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pt_io_fastsim_db_load(path, &db, &diag);
    Py_END_ALLOW_THREADS
    if (st != PT_OK) return raise_diag(&diag);
    FastsimDbObject *o = PyObject_New(FastsimDbObject, &FastsimDbType);
    if (!o) {
        pt_fastsim_db_destroy(db);
        return NULL;
    }
    o->db = db;
    Py_INCREF(arg);
    o->path = arg;
    return (PyObject *)o;
}

static PyObject *fastsim_db_rows(FastsimDbObject *self, PyObject *unused)
{
    (void)unused;
    int n = pt_fastsim_db_count(self->db);
    PyObject *l = PyList_New(n);
    for (int r = 0; l && r < n; r++) {
        PyObject *t = Py_BuildValue("(is)", pt_fastsim_db_id(self->db, r), pt_fastsim_db_name(self->db, r));
        if (!t) {
            Py_CLEAR(l);
            break;
        }
        PyList_SET_ITEM(l, r, t);
    }
    return l;
}

static int db_row(FastsimDbObject *self, int id)
{
    int r = pt_fastsim_db_find(self->db, id);
    if (r < 0) {
        pt_diag diag;
        pt_diag_clear(&diag);
        pt_diag_fail_value(&diag, PT_ERR_OUT_OF_RANGE, "id", "no vehicle with this Selection id", id, NULL);
        snprintf(diag.file, sizeof diag.file, "%s", PyUnicode_AsUTF8(self->path));
        raise_diag(&diag);
    }
    return r;
}

/* vehicle_yaml(id) -> (the vehicle file's text, import info dict) */
static PyObject *fastsim_db_vehicle_yaml(FastsimDbObject *self, PyObject *args)
{
    int id;
    if (!PyArg_ParseTuple(args, "i", &id)) return NULL;
    int r = db_row(self, id);
    if (r < 0) return NULL;
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_fastsim_db_vehicle(self->db, r, &d, &inf, &diag) != PT_OK) return raise_diag(&diag);
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    if (pt_io_fastsim_vehicle_yaml(&d, &inf, PyUnicode_AsUTF8(self->path), &sb) != PT_OK || sb.failed) {
        pt_strbuf_free(&sb);
        return PyErr_NoMemory();
    }
    PyObject *res = Py_BuildValue("(s#{s:i,s:d,s:i,s:i,s:s})", sb.data, (Py_ssize_t)sb.len, "id", inf.id, "mass_kg",
                                  inf.mass_kg, "mass_from_override", inf.mass_from_override, "simulated", inf.simulated,
                                  "note", inf.note);
    pt_strbuf_free(&sb);
    return res;
}

/* model(row) -> Fastsim, or a reason string when the row is not simulated; an unreadable row
 * raises ptsim.Error. As `ptsim fastsim batch` builds its models: from the def directly. */
static PyObject *fastsim_db_model(FastsimDbObject *self, PyObject *args)
{
    int r;
    if (!PyArg_ParseTuple(args, "i", &r)) return NULL;
    if (r < 0 || r >= pt_fastsim_db_count(self->db)) {
        PyErr_SetString(PyExc_IndexError, "row out of range");
        return NULL;
    }
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_fastsim_db_vehicle(self->db, r, &d, &inf, &diag) != PT_OK) return raise_diag(&diag);
    if (!inf.simulated) return PyUnicode_FromFormat("skipped: %s", inf.note);
    pt_fastsim_body body;
    pt_fastsim_body_from_vehicle(&d, &body);
    pt_fastsim *m = NULL;
    if (pt_fastsim_create(&d.fastsim, &body, &m, &diag) != PT_OK) return raise_diag(&diag);
    return fastsim_wrap(m);
}

static PyMethodDef fastsim_db_methods[] = {
    {"rows", (PyCFunction)fastsim_db_rows, METH_NOARGS, "[(id, name)] in file order"},
    {"vehicle_yaml", (PyCFunction)fastsim_db_vehicle_yaml, METH_VARARGS, "vehicle_yaml(id) -> (yaml, info)"},
    {"model", (PyCFunction)fastsim_db_model, METH_VARARGS, "model(row) -> Fastsim or a reason"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject FastsimDbType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "ptsim._ptsim.FastsimDb",
    .tp_basicsize = sizeof(FastsimDbObject),
    .tp_dealloc = (destructor)fastsim_db_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "a FASTSim vehicle database (FASTSim_py_veh_db.csv)",
    .tp_methods = fastsim_db_methods,
};

/* ---- coast-down fit --------------------------------------------------------------------- */

/* coastdown_fit(time_s, speed_mps, mass_eff_kg, fit_b, gravity_mps2, air_density_kg_m3) -> dict */
static PyObject *coastdown_fit(PyObject *mod, PyObject *args)
{
    (void)mod;
    PyObject *t, *v;
    double m, g, rho;
    int fit_b;
    if (!PyArg_ParseTuple(args, "OOdpdd", &t, &v, &m, &fit_b, &g, &rho)) return NULL;
    PyArrayObject *at = as_doubles(t, "time_s"), *av = at ? as_doubles(v, "speed_mps") : NULL;
    PyObject *res = NULL;
    if (av) {
        npy_intp n = PyArray_DIM(at, 0);
        if (PyArray_DIM(av, 0) != n || n > INT32_MAX) {
            PyErr_SetString(PyExc_ValueError, "coastdown fit: time_s and speed_mps must have the same length");
        } else {
            pt_coastdown_fit fit;
            pt_diag diag;
            pt_diag_clear(&diag);
            pt_status st;
            Py_BEGIN_ALLOW_THREADS
            st = pt_coastdown_fit_data(PyArray_DATA(at), PyArray_DATA(av), (int)n, m, fit_b, g, rho, &fit, &diag);
            Py_END_ALLOW_THREADS
            if (st != PT_OK) {
                raise_diag(&diag);
            } else {
                res = PyDict_New();
                if (res && put_fields(res, &fit, coastdown_fields, NF(coastdown_fields), "")) Py_CLEAR(res);
            }
        }
    }
    Py_XDECREF(at);
    Py_XDECREF(av);
    return res;
}

/* ---- names of the library's enumerations ---------------------------------------------- */

static PyObject *shift_strategy_parse(PyObject *mod, PyObject *arg)
{
    (void)mod;
    const char *s = PyUnicode_AsUTF8(arg);
    return s ? PyLong_FromLong(pt_shift_strategy_parse(s)) : NULL;
}

static PyObject *shift_strategy_name(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long k = PyLong_AsLong(arg);
    if (k == -1 && PyErr_Occurred()) return NULL;
    return PyUnicode_FromString(pt_shift_strategy_name((pt_shift_strategy)k));
}

static PyObject *energy_control_parse(PyObject *mod, PyObject *arg)
{
    (void)mod;
    const char *s = PyUnicode_AsUTF8(arg);
    return s ? PyLong_FromLong(pt_energy_control_parse(s)) : NULL;
}

/* ---- the module ----------------------------------------------------------------------- */

static PyMethodDef module_methods[] = {
    {"load", model_load, METH_VARARGS, "load(path, overrides=None, scope=0) -> Model"},
    {"parse", model_parse, METH_VARARGS, "parse(text, source, base_dir, overrides=None, scope=0) -> Model"},
    {"cycle_load", cycle_load, METH_O, "cycle_load(name_or_path) -> Cycle"},
    {"cycle_from_arrays", cycle_from_arrays, METH_VARARGS, "cycle_from_arrays(time_s, speed_mps, grade, name)"},
    {"cycle_names", cycle_names, METH_NOARGS, "the built-in cycles"},
    {"fastsim_db_load", fastsim_db_load, METH_O, "fastsim_db_load(path) -> FastsimDb"},
    {"coastdown_fit", coastdown_fit, METH_VARARGS, "coastdown_fit(time_s, speed_mps, mass_eff_kg, fit_b, g, rho)"},
    {"shift_strategy_parse", shift_strategy_parse, METH_O, "index of a shift strategy name, -1 if unknown"},
    {"shift_strategy_name", shift_strategy_name, METH_O, "name of a shift strategy index"},
    {"energy_control_parse", energy_control_parse, METH_O, "index of a hybrid controller name, -1 if unknown"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "_ptsim", "ptsim's C extension (see ptsim/__init__.py for the API)", -1, module_methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__ptsim(void);
PyMODINIT_FUNC PyInit__ptsim(void)
{
    import_array();
    PyTypeObject *types[] = {&CycleType, &ModelType, &DriveType, &FastsimType, &FastsimDbType};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (PyType_Ready(types[i]) < 0) return NULL;
    PyObject *m = PyModule_Create(&module_def);
    if (!m) return NULL;
    pt_error = PyErr_NewExceptionWithDoc("ptsim.Error",
                                         "a ptsim failure: the CLI's one-line message; field, file, line, column, status",
                                         PyExc_ValueError, NULL);
    if (!pt_error || PyModule_AddObjectRef(m, "Error", pt_error) < 0) goto fail;
    if (PyModule_AddObjectRef(m, "Drive", (PyObject *)&DriveType) < 0) goto fail;
    if (PyModule_AddObject(m, "SUMMARY_KEYS", summary_keys()) < 0) goto fail;
    if (PyModule_AddObjectRef(m, "Cycle", (PyObject *)&CycleType) < 0) goto fail;
    if (PyModule_AddObjectRef(m, "Model", (PyObject *)&ModelType) < 0) goto fail;
    /* the unit constants of pt_units.h, for the figures at the edges (ptsim/__init__.py) */
    if (PyModule_AddObject(m, "M_PER_MILE", PyFloat_FromDouble(PT_M_PER_MILE)) < 0 ||
        PyModule_AddObject(m, "M3_PER_GALLON_US", PyFloat_FromDouble(PT_M3_PER_GALLON_US)) < 0 ||
        PyModule_AddObject(m, "KWH_PER_GALLON_GASOLINE_EQ", PyFloat_FromDouble(PT_KWH_PER_GALLON_GASOLINE_EQ)) < 0 ||
        PyModule_AddObject(m, "J_PER_KWH", PyFloat_FromDouble(PT_J_PER_KWH)) < 0)
        goto fail;
    return m;
fail:
    Py_DECREF(m);
    return NULL;
}
