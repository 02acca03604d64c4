/* The mechanics engine (src/core/mechanics) against closed-form solutions, built through the C
 * API: a clutch locking two inertias (lock-up time and common speed from the momentum balance),
 * a brake breaking away under a ramp torque (at the static limit, with the torque drop of
 * peak > 1), a spring-coupled pair (its natural frequency), reflected inertia through an ideal
 * gear, a lossy gear driving and being driven (its efficiency either way), a planetary with the
 * ring held (Willis), a speed source driving through a spring (the integrated angle), a mass
 * thrown against an end stop (inelastic impact, holding force), determinism; and the network
 * errors (a disconnected flange, a massless node between springs, dependent and inconsistent
 * gear loops, a loop of locked clutches); the torque converter element against its
 * characteristic (stall torque ratio, coupling point, pump power = turbine power + loss with the
 * efficiency SR TR, no torque at equal speeds, overrun as a coupling, bad tables).
 *
 * Tolerances: the runs use rel_tol 1e-10 / abs_tol 1e-12, so the integration error of these
 * smooth (piecewise polynomial or harmonic) solutions is below 1e-8 relative; event times are
 * located to the integrator's root tolerance (~1e-12 s) plus that state error over the slope,
 * so 1e-7 s is a safe bound; 1e-12 where the answer is linear algebra alone.
 */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_mechanics.h"
#include "pt/pt_units.h"

typedef struct rec {
    int n_rows, n_out;
    double t_last, last[16];
    double ev_t[16];
    char ev_to[16][24];
    int ev_el[16], n_ev;
    /* a column and a time at which to sample it (first row at or after t_probe) */
    int probe_col;
    double t_probe, probe;
    int probed;
} rec;

static int on_row(void *u, double t, const double *v, int side)
{
    rec *r = u;
    (void)side;
    r->n_rows++;
    r->t_last = t;
    for (int i = 0; i < r->n_out && i < 16; i++) r->last[i] = v[i];
    if (!r->probed && t >= r->t_probe) {
        r->probe = v[r->probe_col];
        r->probed = 1;
    }
    return 0;
}

static int on_event(void *u, double t, int el, const char *from, const char *to)
{
    rec *r = u;
    (void)from;
    if (r->n_ev < 16) {
        r->ev_t[r->n_ev] = t;
        r->ev_el[r->n_ev] = el;
        strncpy(r->ev_to[r->n_ev], to, 23);
        r->ev_to[r->n_ev][23] = '\0';
        r->n_ev++;
    }
    return 0;
}

static int add(pt_mech_net *net, pt_mech_element_def d, const char *name)
{
    int id = -1;
    pt_diag dg = {0};
    d.name = name;
    pt_status st = pt_mech_add_element(net, &d, &id, &dg);
    assert_int_equal(st, PT_OK);
    return id;
}

static void link(pt_mech_net *net, int a, int fa, int b, int fb)
{
    pt_diag dg = {0};
    assert_int_equal(pt_mech_connect(net, a, fa, b, fb, &dg), PT_OK);
}

static pt_mech_element_def inertia(double j)
{
    pt_mech_element_def d = pt_mech_element_def_default(PT_MECH_INERTIA);
    d.inertia_kgm2 = j;
    return d;
}

static int signal(pt_mech_net *net, pt_signal_def s)
{
    int id = -1;
    assert_int_equal(pt_mech_add_signal(net, &s, &id, NULL), PT_OK);
    return id;
}

static pt_mech_model *compile(pt_mech_net *net)
{
    pt_mech_model *m = NULL;
    pt_diag dg = {0};
    pt_status st = pt_mech_model_create(net, &m, &dg);
    if (st != PT_OK) fail_msg("model create: %s %s: %s", pt_status_name(st), dg.field, dg.reason ? dg.reason : "");
    pt_mech_net_destroy(net);
    return m;
}

static void run(pt_mech_model *m, const char **names, int n, double t_end, double dt, rec *r)
{
    pt_mech_output outs[16];
    pt_diag dg = {0};
    for (int i = 0; i < n; i++) assert_int_equal(pt_mech_model_output(m, names[i], &outs[i], &dg), PT_OK);
    pt_mech_sim_opts o = pt_mech_sim_opts_default();
    o.t_end_s = t_end;
    o.dt_out_s = dt;
    o.rel_tol = 1e-10;
    o.abs_tol = 1e-12;
    r->n_out = n;
    pt_mech_result res;
    pt_status st = pt_mech_simulate(m, &o, outs, n, on_row, on_event, r, NULL, &res, &dg);
    if (st != PT_OK) fail_msg("simulate: %s %s: %s", pt_status_name(st), dg.field, dg.reason ? dg.reason : "");
}

/* J1 = 2 at 10 rad/s, J2 = 3 at rest, a clutch of 6 N m sliding torque (mu 0.5, cgeo 0.1 m,
 * fn 120 N): relative deceleration T (1/J1 + 1/J2) = 5 rad/s^2, lock-up at 2 s, then both at
 * the momentum-balance speed J1 w0 / (J1 + J2) = 4 rad/s. */
static void test_clutch_lockup(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    int j1 = add(net, inertia(2.0), "J1"), j2 = add(net, inertia(3.0), "J2");
    pt_mech_element_def c = pt_mech_element_def_default(PT_MECH_CLUTCH);
    c.table_value[0] = 0.5, c.cgeo = 0.1, c.fn_max_n = 120.0, c.peak = 1.2;
    int cl = add(net, c, "clutch");
    link(net, j1, PT_MECH_FLANGE_B, cl, PT_MECH_FLANGE_A);
    link(net, cl, PT_MECH_FLANGE_B, j2, PT_MECH_FLANGE_A);
    pt_mech_set_initial(net, j1, PT_MECH_Q_W, 10.0, NULL);
    pt_mech_model *m = compile(net);
    const char *names[] = {"J1.w", "J2.w", "clutch.mode", "clutch.tau"};
    rec r = {0};
    run(m, names, 4, 3.0, 0.01, &r);
    assert_int_equal(r.n_ev, 1);
    assert_near(r.ev_t[0], 2.0, 1e-7);
    assert_string_equal(r.ev_to[0], "stuck");
    assert_rel(r.last[0], 4.0, 1e-8);
    assert_rel(r.last[1], 4.0, 1e-8);
    assert_true(r.last[2] == 0.0);
    assert_near(r.last[3], 0.0, 1e-8); /* no torque to carry once locked */
    pt_mech_model_destroy(m);
}

/* An inertia held by a brake (static limit peak mu cgeo fn = 1.5 x 0.4 x 1 x 50 = 30 N m) under
 * a torque ramp 10 t: breaks away at 3 s, forward, with sliding torque 20 N m; after that
 * J dw/dt = 10 t - 20. */
static void test_brake_breakaway(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_RAMP);
    s.height = 100.0, s.duration_s = 10.0;
    int sg = signal(net, s);
    int j = add(net, inertia(0.5), "J");
    pt_mech_element_def b = pt_mech_element_def_default(PT_MECH_BRAKE);
    b.table_value[0] = 0.4, b.cgeo = 1.0, b.fn_max_n = 50.0, b.peak = 1.5;
    int br = add(net, b, "brake");
    pt_mech_element_def src = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    src.signal = sg;
    int ts = add(net, src, "drive");
    link(net, ts, PT_MECH_FLANGE_A, j, PT_MECH_FLANGE_A);
    link(net, j, PT_MECH_FLANGE_B, br, PT_MECH_FLANGE_A);
    pt_mech_model *m = compile(net);
    const char *names[] = {"J.w", "brake.mode", "brake.tau"};
    rec r = {0};
    r.probe_col = 2, r.t_probe = 2.5;
    run(m, names, 3, 4.0, 0.01, &r);
    assert_int_equal(r.n_ev, 1);
    assert_near(r.ev_t[0], 3.0, 1e-7);
    assert_string_equal(r.ev_to[0], "forward");
    assert_rel(r.probe, 25.0, 1e-8); /* stuck: it carries the applied torque */
    /* w(4) = integral_3^4 (10 t - 20) / 0.5 dt = 2 (5 (16 - 9) - 20) = 30 */
    assert_rel(r.last[0], 30.0, 1e-7);
    assert_true(r.last[1] == 1.0);
    assert_rel(r.last[2], 20.0, 1e-12);
    pt_mech_model_destroy(m);
}

/* Two inertias on a spring, released with a twist: phi_rel(t) = phi0 cos(w t) with
 * w^2 = c (1/J1 + 1/J2). */
static void test_spring_pair_frequency(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    int j1 = add(net, inertia(1.0), "J1"), j2 = add(net, inertia(4.0), "J2");
    pt_mech_element_def sp = pt_mech_element_def_default(PT_MECH_SPRING);
    sp.stiffness = 400.0;
    int k = add(net, sp, "spring");
    link(net, j1, PT_MECH_FLANGE_B, k, PT_MECH_FLANGE_A);
    link(net, k, PT_MECH_FLANGE_B, j2, PT_MECH_FLANGE_A);
    pt_mech_set_initial(net, k, PT_MECH_Q_PHI_REL, 0.1, NULL);
    pt_mech_model *m = compile(net);
    const char *names[] = {"spring.phi_rel", "J1.w", "J2.w"};
    rec r = {0};
    run(m, names, 3, 0.7, 0.001, &r);
    double w = sqrt(400.0 * (1.0 + 0.25));
    assert_near(r.last[0], 0.1 * cos(w * 0.7), 1e-8);
    /* momentum stays zero: J1 w1 + J2 w2 = 0 */
    assert_near(r.last[1] + 4.0 * r.last[2], 0.0, 1e-9);
    pt_mech_model_destroy(m);
}

/* A torque source on Ja through an ideal gear (ratio i) to Jb: Ja's acceleration is
 * T / (Ja + Jb / i^2); a lossy gear with eta1 = 0.8 (a drives) gives T / (Ja + Jb / (eta1 i^2)),
 * and driven from b (a torque on Jb, eta2 = 0.5) Jb accelerates at i T_b... as
 * w_a' = -T_b eta2 / i / (Ja eta2 ... ) worked below. */
static void test_gears(void **state)
{
    (void)state;
    for (int lossy = 0; lossy < 3; lossy++) {
        pt_mech_net *net;
        pt_mech_net_create(&net, NULL);
        double ja = 0.2, jb = 3.0, i = 4.0, tq = 8.0;
        pt_signal_def s = pt_signal_def_default(PT_SIGNAL_CONSTANT);
        s.offset = tq;
        int sg = signal(net, s);
        int a = add(net, inertia(ja), "Ja"), b = add(net, inertia(jb), "Jb");
        pt_mech_element_def g = pt_mech_element_def_default(lossy ? PT_MECH_LOSSY_GEAR : PT_MECH_IDEAL_GEAR);
        g.ratio = i, g.eta1 = 0.8, g.eta2 = 0.5;
        int gr = add(net, g, "gear");
        pt_mech_element_def src = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
        src.signal = sg;
        int ts = add(net, src, "drive");
        link(net, ts, PT_MECH_FLANGE_A, lossy == 2 ? b : a, PT_MECH_FLANGE_A);
        link(net, a, PT_MECH_FLANGE_B, gr, PT_MECH_FLANGE_A);
        link(net, gr, PT_MECH_FLANGE_B, b, PT_MECH_FLANGE_A);
        pt_mech_model *m = compile(net);
        const char *names[] = {"Ja.w", "Jb.w", "gear.tau"};
        rec r = {0};
        run(m, names, 3, 1.0, 0.1, &r);
        double acc_a;
        if (lossy == 0) acc_a = tq / (ja + jb / (i * i));
        else if (lossy == 1) acc_a = tq / (ja + jb / (0.8 * i * i));
        else {
            /* b drives: tau_b_on_b = i (tau_a / eta2) with tau_a = -ja acc_a (a is the load), so
             * jb acc_b = tq + i tau_a / eta2, acc_a = i acc_b: acc_b (jb + i^2 ja / eta2) = tq */
            acc_a = i * tq / (jb + i * i * ja / 0.5);
        }
        assert_rel(r.last[0], acc_a * 1.0, 1e-8);
        assert_rel(r.last[1], acc_a / i, 1e-8);
        pt_mech_model_destroy(m);
    }
}

/* Sun (engine) drives the carrier (load) with the ring held by a grounded gear-less brake:
 * w_carrier = w_sun / (1 + r); the load sees (1 + r) times the sun torque. */
static void test_planetary_ring_held(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    double r = 1.5, js = 1.0, jc = 10.0, tq = 20.0;
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    s.offset = tq;
    int sg = signal(net, s);
    int sun = add(net, inertia(js), "engine"), car = add(net, inertia(jc), "load");
    pt_mech_element_def p = pt_mech_element_def_default(PT_MECH_PLANETARY);
    p.ratio = r;
    int pl = add(net, p, "planetary");
    int fx = add(net, pt_mech_element_def_default(PT_MECH_FIXED), "ground");
    pt_mech_element_def src = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    src.signal = sg;
    int ts = add(net, src, "drive");
    link(net, ts, PT_MECH_FLANGE_A, sun, PT_MECH_FLANGE_A);
    link(net, sun, PT_MECH_FLANGE_B, pl, PT_MECH_SUN);
    link(net, pl, PT_MECH_CARRIER, car, PT_MECH_FLANGE_A);
    link(net, pl, PT_MECH_RING, fx, PT_MECH_FLANGE_A);
    pt_mech_model *m = compile(net);
    const char *names[] = {"engine.w", "load.w"};
    rec rr = {0};
    run(m, names, 2, 2.0, 0.5, &rr);
    /* reduced to the sun: J = js + jc / (1 + r)^2 */
    double acc = tq / (js + jc / ((1 + r) * (1 + r)));
    assert_rel(rr.last[0], 2.0 * acc, 1e-8);
    assert_rel(rr.last[1], 2.0 * acc / (1 + r), 1e-8);
    pt_mech_model_destroy(m);
}

/* A speed source w(t) = 3 t drives J through a stiff spring-damper: the source's angle is
 * 1.5 t^2 exactly (integrated), J follows it with the lag of the spring. */
static void test_speed_source(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_RAMP);
    s.height = 30.0, s.duration_s = 10.0;
    int sg = signal(net, s);
    pt_mech_element_def sp = pt_mech_element_def_default(PT_MECH_SPEED_SOURCE);
    sp.signal = sg;
    int src = add(net, sp, "motor");
    pt_mech_element_def k = pt_mech_element_def_default(PT_MECH_SPRING_DAMPER);
    k.stiffness = 1e4, k.damping = 200.0;
    int kk = add(net, k, "shaft");
    int j = add(net, inertia(1.0), "J");
    link(net, src, PT_MECH_FLANGE_A, kk, PT_MECH_FLANGE_A);
    link(net, kk, PT_MECH_FLANGE_B, j, PT_MECH_FLANGE_A);
    pt_mech_model *m = compile(net);
    const char *names[] = {"motor.phi", "motor.w", "J.w", "shaft.phi_rel"};
    rec r = {0};
    run(m, names, 4, 2.0, 0.01, &r);
    assert_rel(r.last[0], 1.5 * 4.0, 1e-9);
    assert_rel(r.last[1], 6.0, 1e-12);
    /* steady lag: J accelerates at 3 rad/s^2, so the spring carries 3 N m (the damper none at
     * equal speeds, reached after the transient ~ e^-100 t): phi_rel = -3 / c */
    assert_rel(r.last[3], -3.0 / 1e4, 1e-5);
    assert_rel(r.last[2], 6.0, 1e-5);
    pt_mech_model_destroy(m);
}

/* A torque source with a speed factor: T(w) = 40 - 2 w N m from a table (held at 0 above 20 rad/s)
 * on an inertia of 2 kg m^2 from rest: 2 dw/dt = 40 - 2 w, so w(t) = 20 (1 - e^-t) (an engine's
 * torque curve, the form clutch engagement uses). */
static void test_speed_dependent_source(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    s.offset = 1.0;
    int sg = signal(net, s);
    pt_mech_element_def src = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    src.signal = sg;
    src.n_table = 3;
    src.table_speed[0] = 0.0, src.table_value[0] = 40.0;
    src.table_speed[1] = 10.0, src.table_value[1] = 20.0;
    src.table_speed[2] = 20.0, src.table_value[2] = 0.0;
    int ts = add(net, src, "engine");
    int j = add(net, inertia(2.0), "J");
    link(net, ts, PT_MECH_FLANGE_A, j, PT_MECH_FLANGE_A);
    pt_mech_model *m = compile(net);
    const char *names[] = {"J.w", "engine.tau"};
    rec r = {0};
    run(m, names, 2, 2.0, 0.01, &r);
    double w = 20.0 * (1.0 - exp(-2.0));
    assert_rel(r.last[0], w, 1e-6); /* DP5 at its default tolerances */
    assert_rel(r.last[1], 40.0 - 2.0 * w, 1e-5);
    pt_mech_model_destroy(m);
    /* a negative factor is refused with the key named */
    pt_mech_net_create(&net, NULL);
    sg = signal(net, s);
    src.table_value[1] = -1.0;
    src.name = "engine";
    int idx;
    pt_diag diag;
    memset(&diag, 0, sizeof diag);
    assert_int_not_equal(pt_mech_add_element(net, &src, &idx, &diag), PT_OK);
    assert_non_null(strstr(diag.field, "speed_table"));
    pt_mech_net_destroy(net);
}

/* A mass pushed by 10 N from rest hits the stop at 0.2 m after sqrt(2 s m / F) = 0.2 s (m = 1 kg),
 * stops dead (inelastic) and then carries the 10 N. */
static void test_end_stop(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    s.offset = 10.0;
    int sg = signal(net, s);
    pt_mech_element_def md = pt_mech_element_def_default(PT_MECH_MASS);
    md.mass_kg = 1.0, md.s_min_m = -1.0, md.s_max_m = 0.2;
    int ms = add(net, md, "slider");
    pt_mech_element_def f = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    f.domain = PT_MECH_TRANSLATIONAL, f.signal = sg;
    int fs = add(net, f, "push");
    link(net, fs, PT_MECH_FLANGE_A, ms, PT_MECH_FLANGE_A);
    pt_mech_model *m = compile(net);
    const char *names[] = {"slider.s", "slider.v", "slider.mode"};
    rec r = {0};
    run(m, names, 3, 0.5, 0.01, &r);
    assert_int_equal(r.n_ev, 1);
    assert_near(r.ev_t[0], 0.2, 1e-7);
    assert_string_equal(r.ev_to[0], "at_max");
    assert_rel(r.last[0], 0.2, 1e-9);
    assert_true(r.last[1] == 0.0);
    assert_true(r.last[2] == 1.0);
    pt_mech_model_destroy(m);
}

/* the same model twice gives the same bits */
static void test_deterministic(void **state)
{
    (void)state;
    double out[2][4];
    for (int k = 0; k < 2; k++) {
        pt_mech_net *net;
        pt_mech_net_create(&net, NULL);
        pt_signal_def s = pt_signal_def_default(PT_SIGNAL_SINE);
        s.amplitude = 10.0, s.freq_hz = 5.0;
        int sg = signal(net, s);
        int j1 = add(net, inertia(1.0), "J1"), j2 = add(net, inertia(1.0), "J2");
        pt_mech_element_def c = pt_mech_element_def_default(PT_MECH_CLUTCH);
        c.table_value[0] = 0.5, c.peak = 1.1, c.fn_max_n = 20.0;
        int cl = add(net, c, "clutch");
        pt_mech_element_def src = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
        src.signal = sg;
        int ts = add(net, src, "drive");
        link(net, ts, PT_MECH_FLANGE_A, j1, PT_MECH_FLANGE_A);
        link(net, j1, PT_MECH_FLANGE_B, cl, PT_MECH_FLANGE_A);
        link(net, cl, PT_MECH_FLANGE_B, j2, PT_MECH_FLANGE_A);
        pt_mech_set_initial(net, j1, PT_MECH_Q_W, 10.0, NULL);
        pt_mech_model *m = compile(net);
        const char *names[] = {"J1.phi", "J1.w", "J2.w", "clutch.mode"};
        rec r = {0};
        run(m, names, 4, 1.0, 0.001, &r);
        memcpy(out[k], r.last, sizeof out[k]);
        pt_mech_model_destroy(m);
    }
    assert_memory_equal(out[0], out[1], sizeof out[0]);
}

/* Two equal clutches in parallel between A and B (each holds 5 N m), a torque ramp 10 t on A
 * (J_A = J_B = 1): the coupling needs 5 t, so the pair holds until both limits together are
 * reached at t = 2 s (one alone would slip at 1 s), and then both slide. */
static void test_parallel_clutches(void **state)
{
    (void)state;
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_RAMP);
    s.height = 100.0, s.duration_s = 10.0;
    int sg = signal(net, s);
    int a = add(net, inertia(1.0), "A"), b = add(net, inertia(1.0), "B");
    pt_mech_element_def c = pt_mech_element_def_default(PT_MECH_CLUTCH);
    c.table_value[0] = 0.5, c.fn_max_n = 10.0;
    int c1 = add(net, c, "c1"), c2 = add(net, c, "c2");
    pt_mech_element_def src = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    src.signal = sg;
    int ts = add(net, src, "drive");
    link(net, ts, PT_MECH_FLANGE_A, a, PT_MECH_FLANGE_A);
    link(net, a, PT_MECH_FLANGE_B, c1, PT_MECH_FLANGE_A);
    link(net, c1, PT_MECH_FLANGE_B, b, PT_MECH_FLANGE_A);
    link(net, a, PT_MECH_FLANGE_B, c2, PT_MECH_FLANGE_A);
    link(net, c2, PT_MECH_FLANGE_B, b, PT_MECH_FLANGE_A);
    pt_mech_model *m = compile(net);
    const char *names[] = {"c1.mode", "c2.mode", "c1.tau", "c2.tau"};
    rec r = {0};
    r.probe_col = 3, r.t_probe = 1.5;
    run(m, names, 4, 2.5, 0.01, &r);
    assert_int_equal(r.n_ev, 2);
    assert_near(r.ev_t[0], 2.0, 1e-7);
    assert_near(r.ev_t[1], 2.0, 1e-7);
    assert_true(r.last[0] == -1.0 && r.last[1] == -1.0); /* B lags: w_rel < 0 */
    assert_rel(r.probe, -5.0, 1e-9); /* at 1.5 s the pair carries 7.5 N m: the second clutch its limit */
    assert_rel(r.last[2] + r.last[3], -10.0, 1e-12);
    pt_mech_model_destroy(m);
}

/* ---- network errors ---- */

static pt_status try_create(pt_mech_net *net, pt_diag *dg)
{
    pt_mech_model *m = NULL;
    pt_status st = pt_mech_model_create(net, &m, dg);
    pt_mech_model_destroy(m);
    pt_mech_net_destroy(net);
    return st;
}

static void test_network_errors(void **state)
{
    (void)state;
    pt_diag dg = {0};
    /* a spring with one flange left open */
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    int j = add(net, inertia(1.0), "J");
    pt_mech_element_def sp = pt_mech_element_def_default(PT_MECH_SPRING);
    sp.stiffness = 10.0;
    int k = add(net, sp, "spring");
    link(net, j, PT_MECH_FLANGE_B, k, PT_MECH_FLANGE_A);
    assert_int_equal(try_create(net, &dg), PT_ERR_MISSING);
    assert_string_equal(dg.field, "spring.flange_b");

    /* a massless node between two springs */
    pt_diag_clear(&dg);
    pt_mech_net_create(&net, NULL);
    j = add(net, inertia(1.0), "J");
    int k1 = add(net, sp, "k1"), k2 = add(net, sp, "k2");
    int fx = add(net, pt_mech_element_def_default(PT_MECH_FIXED), "ground");
    link(net, j, PT_MECH_FLANGE_B, k1, PT_MECH_FLANGE_A);
    link(net, k1, PT_MECH_FLANGE_B, k2, PT_MECH_FLANGE_A);
    link(net, k2, PT_MECH_FLANGE_B, fx, PT_MECH_FLANGE_A);
    assert_int_equal(try_create(net, &dg), PT_ERR_INFEASIBLE);
    assert_non_null(strstr(dg.reason, "without inertia"));

    /* two gears in parallel: ratios 2 and 2 (dependent), 2 and 3 (locks the bodies) */
    for (int inconsistent = 0; inconsistent < 2; inconsistent++) {
        pt_diag_clear(&dg);
        pt_mech_net_create(&net, NULL);
        int a = add(net, inertia(1.0), "A"), b = add(net, inertia(1.0), "B");
        pt_mech_element_def g = pt_mech_element_def_default(PT_MECH_IDEAL_GEAR);
        g.ratio = 2.0;
        int g1 = add(net, g, "g1");
        g.ratio = inconsistent ? 3.0 : 2.0;
        int g2 = add(net, g, "g2");
        link(net, a, PT_MECH_FLANGE_B, g1, PT_MECH_FLANGE_A);
        link(net, g1, PT_MECH_FLANGE_B, b, PT_MECH_FLANGE_A);
        link(net, a, PT_MECH_FLANGE_B, g2, PT_MECH_FLANGE_A);
        link(net, g2, PT_MECH_FLANGE_B, b, PT_MECH_FLANGE_A);
        assert_int_equal(try_create(net, &dg), PT_ERR_INFEASIBLE);
        assert_non_null(strstr(dg.reason, inconsistent ? "do not multiply to one" : "over-constrained"));
    }

    /* three clutches in a triangle, all stuck at rest: a loop of locked elements at t = 0 */
    pt_diag_clear(&dg);
    pt_mech_net_create(&net, NULL);
    int a = add(net, inertia(1.0), "A"), b = add(net, inertia(1.0), "B"), cc = add(net, inertia(1.0), "C");
    pt_mech_element_def c = pt_mech_element_def_default(PT_MECH_CLUTCH);
    c.fn_max_n = 10.0;
    int c1 = add(net, c, "c1"), c2 = add(net, c, "c2"), c3 = add(net, c, "c3");
    link(net, a, PT_MECH_FLANGE_B, c1, PT_MECH_FLANGE_A);
    link(net, c1, PT_MECH_FLANGE_B, b, PT_MECH_FLANGE_A);
    link(net, b, PT_MECH_FLANGE_B, c2, PT_MECH_FLANGE_A);
    link(net, c2, PT_MECH_FLANGE_B, cc, PT_MECH_FLANGE_A);
    link(net, a, PT_MECH_FLANGE_B, c3, PT_MECH_FLANGE_A);
    link(net, c3, PT_MECH_FLANGE_B, cc, PT_MECH_FLANGE_A);
    pt_mech_model *m = compile(net);
    pt_mech_sim_opts o = pt_mech_sim_opts_default();
    assert_int_equal(pt_mech_simulate(m, &o, NULL, 0, NULL, NULL, NULL, NULL, NULL, &dg), PT_ERR_INFEASIBLE);
    assert_string_equal(dg.field, "c3");
    pt_mech_model_destroy(m);

    /* element checks name the file key */
    pt_diag_clear(&dg);
    pt_mech_net_create(&net, NULL);
    pt_mech_element_def bad = inertia(-1.0);
    bad.name = "J";
    assert_int_equal(pt_mech_add_element(net, &bad, NULL, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "J.inertia_kgm2");
    pt_mech_element_def cl = pt_mech_element_def_default(PT_MECH_CLUTCH);
    cl.name = "c";
    cl.n_table = 2, cl.table_speed[0] = 0.0, cl.table_speed[1] = 0.0, cl.table_value[1] = 0.3;
    assert_int_equal(pt_mech_add_element(net, &cl, NULL, &dg), PT_ERR_NOT_MONOTONIC);
    assert_string_equal(dg.field, "c.mu_table[1]");
    pt_mech_net_destroy(net);
}

/* ---- torque converter ---------------------------------------------------------------------- */

/* a characteristic in SI units (K in rad/s / sqrt(N m)): stall torque ratio 2, coupling point at
 * sr = 0.9 (TR = 1), a padding row at sr = 1 as ADVISOR's tables have */
static const double conv_sr[] = {0.0, 0.5, 0.9, 1.0}, conv_k[] = {15.0, 17.0, 24.0, 32.0},
                    conv_tr[] = {2.0, 1.4, 1.0, 1.0};

static pt_mech_element_def converter_def(void)
{
    pt_mech_element_def c = pt_mech_element_def_default(PT_MECH_TORQUE_CONVERTER);
    c.n_table = 4;
    for (int i = 0; i < 4; i++) c.table_speed[i] = conv_sr[i], c.table_value[i] = conv_k[i], c.table_torque_ratio[i] = conv_tr[i];
    return c;
}

/* the first row of the two outputs of converter_at */
typedef struct first_row {
    int got;
    double v[2];
} first_row;

static int keep_first(void *u, double t, const double *v, int side)
{
    first_row *f = u;
    (void)t, (void)side;
    if (!f->got) {
        memcpy(f->v, v, 2 * sizeof *v);
        f->got = 1;
    }
    return 0;
}

/* the pump (an inertia so large that it keeps its speed) at w_p, the turbine (J_t = 0.1) at w_t:
 * the first row's pump torque T_p = -converter.tau and turbine torque T_t = J_t a_t */
static void converter_at(double w_p, double w_t, double *t_p, double *t_t)
{
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    int jp = add(net, inertia(1e12), "pump"), jt = add(net, inertia(0.1), "turbine");
    int cv = add(net, converter_def(), "conv");
    link(net, jp, PT_MECH_FLANGE_B, cv, PT_MECH_FLANGE_A);
    link(net, cv, PT_MECH_FLANGE_B, jt, PT_MECH_FLANGE_A);
    pt_diag dg = {0};
    assert_int_equal(pt_mech_set_initial(net, jp, PT_MECH_Q_W, w_p, &dg), PT_OK);
    assert_int_equal(pt_mech_set_initial(net, jt, PT_MECH_Q_W, w_t, &dg), PT_OK);
    pt_mech_model *m = compile(net);
    pt_mech_output outs[2];
    assert_int_equal(pt_mech_model_output(m, "conv.tau", &outs[0], &dg), PT_OK);
    assert_int_equal(pt_mech_model_output(m, "turbine.a", &outs[1], &dg), PT_OK);
    pt_mech_sim_opts o = pt_mech_sim_opts_default();
    o.t_end_s = 1e-6;
    o.dt_out_s = 1e-6;
    first_row f = {0};
    pt_mech_result res;
    assert_int_equal(pt_mech_simulate(m, &o, outs, 2, keep_first, NULL, &f, NULL, &res, &dg), PT_OK);
    assert_true(f.got);
    *t_p = -f.v[0];
    *t_t = 0.1 * f.v[1];
    pt_mech_model_destroy(m);
}

static void test_torque_converter(void **state)
{
    (void)state;
    double tp, tt, wp = 200.0;
    /* stall: the turbine held at 0, the stall torque ratio TR(0) = 2, T_p = (w_p / K(0))^2 */
    converter_at(wp, 0.0, &tp, &tt);
    assert_rel(tp, (wp / 15.0) * (wp / 15.0), 1e-12);
    assert_rel(tt / tp, 2.0, 1e-12);
    /* the coupling point sr = 0.9: TR = 1, T_p = (w_p / K(0.9))^2 */
    converter_at(wp, 0.9 * wp, &tp, &tt);
    assert_rel(tp, (wp / 24.0) * (wp / 24.0), 1e-12);
    assert_rel(tt / tp, 1.0, 1e-12);
    /* power balance between two points (sr = 0.3: K = 16.2, TR = 1.64 on the lines): pump power =
     * turbine power + loss, the efficiency sr TR */
    double sr = 0.3, k = 15.0 + 0.6 * 2.0, tr = 2.0 - 0.6 * 0.6;
    converter_at(wp, sr * wp, &tp, &tt);
    assert_rel(tp, (wp / k) * (wp / k), 1e-12);
    double p_pump = tp * wp, p_turbine = tt * sr * wp;
    assert_rel(p_turbine / p_pump, sr * tr, 1e-12);
    assert_true(p_pump - p_turbine > 0.0);
    /* beyond the coupling point the torque falls linearly to 0 at equal speeds (the padding row
     * at sr = 1 ends the table): half way from 0.9 to 1, half of (w_p / K)^2 at K(0.95) = 28 */
    converter_at(wp, 0.95 * wp, &tp, &tt);
    assert_rel(tp, 0.5 * (wp / 28.0) * (wp / 28.0), 1e-12);
    converter_at(wp, wp, &tp, &tt);
    assert_true(tp == 0.0 && tt == 0.0);
    /* overrun (the turbine faster): a coupling with the roles swapped, |T| = (w_t / K(w_p / w_t))^2
     * braking the turbine and driving the pump; w_p / w_t = 0.8: K = 17 + 7 * 0.75 = 22.25 */
    converter_at(wp, 250.0, &tp, &tt);
    assert_rel(tt, -(250.0 / 22.25) * (250.0 / 22.25), 1e-12);
    assert_rel(tp, tt, 1e-12);
    /* bad tables: decreasing speed ratios, a speed ratio above 1, a torque ratio of 0 */
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_mech_element_def c = converter_def();
    c.name = "conv";
    c.table_speed[2] = 0.4;
    pt_diag dg = {0};
    int id;
    assert_int_equal(pt_mech_add_element(net, &c, &id, &dg), PT_ERR_NOT_MONOTONIC);
    assert_string_equal(dg.field, "conv.characteristic[2]");
    c = converter_def();
    c.name = "conv";
    c.table_speed[3] = 1.2;
    assert_int_equal(pt_mech_add_element(net, &c, &id, &dg), PT_ERR_OUT_OF_RANGE);
    c = converter_def();
    c.name = "conv";
    c.table_torque_ratio[1] = 0.0;
    assert_int_equal(pt_mech_add_element(net, &c, &id, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "conv.characteristic[1]");
    pt_mech_net_destroy(net);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_speed_dependent_source),
        cmocka_unit_test(test_clutch_lockup),       cmocka_unit_test(test_brake_breakaway),
        cmocka_unit_test(test_spring_pair_frequency), cmocka_unit_test(test_gears),
        cmocka_unit_test(test_planetary_ring_held), cmocka_unit_test(test_speed_source),
        cmocka_unit_test(test_end_stop),            cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_parallel_clutches),   cmocka_unit_test(test_network_errors),
        cmocka_unit_test(test_torque_converter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
