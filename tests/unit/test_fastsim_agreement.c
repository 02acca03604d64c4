/* Agreement with FASTSim on its own benchmark data.
 *
 * References (data/vehicles/fastsim, copied unchanged from NREL FASTSim, see its README):
 *  - fastsim-1/master_benchmark_vars.csv: FASTSim-Python results for database vehicles 1-26 on
 *    udds, hwfet and us06: mpgge, distMilesFinal and the time-integrals (numpy trapz over
 *    time_s) of the positive and negative parts of each power signal, in kJ.
 *  - res_excel.json: label values from FASTSim's Excel version (lab/adjusted city, highway,
 *    combined; BEV range). FASTSim's Python reproduces them to ~1.3e-4 for light-duty vehicles
 *    and ~3e-3 for the Class 8 truck (README).
 * Every Conv and BEV vehicle of both files is run (hybrids are not simulated yet).
 *
 * Tolerances: the issue's requirement is 1 % on mpgge / kWh per mile (and on the label). The
 * port follows FASTSim's arithmetic step by step, so the signal integrals are also checked at
 * 1e-6 relative (1e-3 kJ absolute for near-zero integrals) to catch any regression long before
 * it reaches 1 %. The worst relative error per vehicle is printed.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_fastsim.h"
#include "pt/pt_io.h"

#include "fastsim/fastsim_internal.h" /* the utility-factor table (pti_) */

#define ISSUE_TOL 0.01  /* issue 5: within 1 % of FASTSim */
#define SIGNAL_TOL 1e-6 /* regression guard, see above */
#define SIGNAL_ABS_KJ 1e-3
#define HYBRID_TOL 1e-3 /* issue 15: hybrids within 0.1 % of FASTSim, mpgge and every signal integral */

enum { S_FC_IN, S_FC_OUT, S_ESS_OUT, S_ESS_LOSS, S_TRANS_OUT, S_TRANS_IN, S_FRIC, S_REGEN, S_MC_MECH, S_MC_ELEC, S_DRAG,
       S_AUX, S_WHEEL, S_COUNT };
static const char *const sig_names[S_COUNT] = {"fcKjInAch", "fcKjOutAch", "essKjOutAch", "essLossKj", "transKjOutAch",
                                               "transKjInAch", "cycFricBrakeKj", "cycRegenBrakeKj", "mcMechKjOutAch",
                                               "mcElecKjInAch", "dragKj", "auxInKj", "cycWheelKjReq"};

typedef struct integ {
    double prev[S_COUNT];
    double pos[S_COUNT], neg[S_COUNT];
} integ;

static void integ_rec(void *ctx, const pt_fastsim_step *s)
{
    integ *g = ctx;
    double y[S_COUNT] = {s->fc_in_w, s->fc_out_w, s->ess_out_w, s->ess_loss_w, s->trans_out_w, s->trans_in_w,
                         s->friction_brake_w, s->regen_brake_w, s->mc_mech_w, s->mc_elec_w, s->drag_w, s->aux_w, s->wheel_w};
    for (int k = 0; k < S_COUNT; k++) {
        double a = y[k] / 1000.0, p = g->prev[k];
        /* trapz of the positive and of the negative part, as FASTSim's get_diagnostics */
        g->pos[k] += 0.5 * ((p > 0 ? p : 0) + (a > 0 ? a : 0)) * s->dt_s;
        g->neg[k] += 0.5 * ((p < 0 ? p : 0) + (a < 0 ? a : 0)) * s->dt_s;
        g->prev[k] = a;
    }
}

/* the benchmark table: a header of names, rows of vnum,cycle,numbers */
typedef struct bench {
    int ncols, nrows;
    char names[200][48];
    int vnum[100];
    char cycle[100][16];
    double v[100][200];
} bench;

static bench *load_bench(void)
{
    FILE *f = fopen(pt_test_path("data/vehicles/fastsim/fastsim-1/master_benchmark_vars.csv"), "r");
    assert_non_null(f);
    bench *b = calloc(1, sizeof *b);
    assert_non_null(b);
    static char line[20000];
    int row = -1;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = '\0';
        int col = 0;
        for (char *tok = strtok(line, ","); tok; tok = strtok(NULL, ","), col++) {
            assert_true(col < 200);
            if (row < 0)
                snprintf(b->names[col], sizeof b->names[col], "%s", tok);
            else if (col == 0)
                b->vnum[row] = atoi(tok);
            else if (col == 1)
                snprintf(b->cycle[row], sizeof b->cycle[row], "%s", tok);
            else
                b->v[row][col] = strtod(tok, NULL);
        }
        if (row < 0) b->ncols = col;
        row++;
        assert_true(row < 100);
    }
    b->nrows = row;
    fclose(f);
    return b;
}

static int bcol(const bench *b, const char *name)
{
    for (int k = 0; k < b->ncols; k++)
        if (strcmp(b->names[k], name) == 0) return k;
    fail_msg("benchmark column %s missing", name);
    return -1;
}

static double rel_err(double got, double ref)
{
    if (ref == 0.0) return got == 0.0 ? 0.0 : (double)INFINITY;
    return fabs(got / ref - 1.0);
}

static pt_fastsim *build(const pt_fastsim_db *db, int id, pt_fastsim_powertrain *pt, double *veh_year)
{
    int row = pt_fastsim_db_find(db, id);
    assert_true(row >= 0);
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_fastsim_db_vehicle(db, row, &d, &inf, &diag), PT_OK);
    *pt = d.fastsim.powertrain;
    if (veh_year) *veh_year = d.fastsim.veh_year;
    if (!inf.simulated) return NULL;
    pt_fastsim_body body;
    pt_fastsim_body_from_vehicle(&d, &body);
    pt_fastsim *m = NULL;
    assert_int_equal(pt_fastsim_create(&d.fastsim, &body, &m, &diag), PT_OK);
    return m;
}

static const char *const pt_names[] = {"none", "conv", "hev", "phev", "bev"};

static void test_master_benchmark(void **state)
{
    (void)state;
    bench *b = load_bench();
    pt_fastsim_db *db;
    assert_int_equal(pt_io_fastsim_db_load(pt_test_path("data/vehicles/fastsim/FASTSim_py_veh_db.csv"), &db, NULL), PT_OK);
    int c_mpg = bcol(b, "mpgge"), c_dist = bcol(b, "distMilesFinal");
    int cpos[S_COUNT], cneg[S_COUNT];
    for (int k = 0; k < S_COUNT; k++) {
        char n[64];
        snprintf(n, sizeof n, "%sPos", sig_names[k]);
        cpos[k] = bcol(b, n);
        snprintf(n, sizeof n, "%sNeg", sig_names[k]);
        cneg[k] = bcol(b, n);
    }
    double worst_headline = 0.0, worst_signal = 0.0;
    int runs = 0;
    double veh_worst[64] = {0};
    int veh_seen[64] = {0};
    for (int r = 0; r < b->nrows; r++) {
        pt_fastsim_powertrain pt;
        pt_fastsim *m = build(db, b->vnum[r], &pt, NULL);
        if (!m) continue; /* hybrids */
        pt_series *cyc;
        assert_int_equal(pt_io_cycle_load(b->cycle[r], &cyc, NULL), PT_OK);
        integ g;
        memset(&g, 0, sizeof g);
        pt_fastsim_result res;
        assert_int_equal(pt_fastsim_run(m, cyc, (double)NAN, integ_rec, &g, &res), PT_OK);
        double e_head;
        if (pt != PT_FASTSIM_BEV) {
            e_head = rel_err(res.mpgge, b->v[r][c_mpg]);
        } else {
            /* DC battery energy per mile from the reference integrals (trapz; the SOC difference
             * FASTSim reports differs from it by the rectangle-vs-trapezoid rule, ~3e-5) */
            int ep = cpos[S_ESS_OUT], en = cneg[S_ESS_OUT], lp = cpos[S_ESS_LOSS], ln = cneg[S_ESS_LOSS];
            double ref = (b->v[r][ep] + b->v[r][en] + b->v[r][lp] + b->v[r][ln]) / 3600.0 / b->v[r][c_dist];
            e_head = rel_err(res.battery_kwh_per_mi, ref);
        }
        double e_dist = rel_err(res.distance_mi, b->v[r][c_dist]);
        double e_sig = 0.0;
        const char *worst_name = "";
        for (int k = 0; k < S_COUNT; k++) {
            double gp = g.pos[k], rp = b->v[r][cpos[k]], gn = g.neg[k], rn = b->v[r][cneg[k]];
            double ep = fabs(gp - rp) <= SIGNAL_ABS_KJ ? 0.0 : rel_err(gp, rp);
            double en = fabs(gn - rn) <= SIGNAL_ABS_KJ ? 0.0 : rel_err(gn, rn);
            if (ep > e_sig) {
                e_sig = ep;
                worst_name = sig_names[k];
            }
            if (en > e_sig) {
                e_sig = en;
                worst_name = sig_names[k];
            }
        }
        if (e_dist > e_sig) e_sig = e_dist;
        print_message("vehicle %2d %-4s %-6s headline rel err %.2e, distance %.2e, worst signal %.2e (%s)\n", b->vnum[r],
                      pt_names[pt], b->cycle[r], e_head, e_dist, e_sig, worst_name);
        double sig_tol = (pt == PT_FASTSIM_CONV || pt == PT_FASTSIM_BEV) ? SIGNAL_TOL : HYBRID_TOL;
        assert_true(e_head <= (pt == PT_FASTSIM_CONV || pt == PT_FASTSIM_BEV ? ISSUE_TOL : HYBRID_TOL));
        assert_true(e_dist <= sig_tol);
        assert_true(e_sig <= sig_tol);
        if (e_head > worst_headline) worst_headline = e_head;
        if (e_sig > worst_signal) worst_signal = e_sig;
        if (b->vnum[r] < 64) {
            veh_seen[b->vnum[r]] = 1;
            if (e_head > veh_worst[b->vnum[r]]) veh_worst[b->vnum[r]] = e_head;
        }
        runs++;
        pt_series_destroy(cyc);
        pt_fastsim_destroy(m);
    }
    for (int v = 0; v < 64; v++)
        if (veh_seen[v]) print_message("vehicle %2d worst headline rel err over udds/hwfet/us06: %.2e\n", v, veh_worst[v]);
    print_message("%d runs; worst headline rel err %.2e (limit 1e-2), worst signal %.2e (limit 1e-6)\n", runs,
                  worst_headline, worst_signal);
    assert_int_equal(runs, 26 * 3); /* every vehicle: Conv 1-8, 25, 26, HEV 9-11, PHEV 12-16, BEV 17-22, fuel cell 23, 24 */
    pt_fastsim_db_destroy(db);
    free(b);
}

/* one number from res_excel.json: "NAME": {... "key": value ...} */
static double excel_value(const char *json, const char *name, const char *key)
{
    char pat[200];
    snprintf(pat, sizeof pat, "\"%s\": {", name);
    const char *p = strstr(json, pat);
    assert_non_null(p);
    const char *end = strchr(p, '}');
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *q = strstr(p, pat);
    assert_true(q && q < end);
    return strtod(q + strlen(pat), NULL);
}

static void test_label_vs_excel(void **state)
{
    (void)state;
    char *json;
    size_t size;
    assert_int_equal(pt_io_read_file(pt_test_path("data/vehicles/fastsim/res_excel.json"), 1u << 20, &json, &size, NULL), PT_OK);
    pt_fastsim_db *db;
    assert_int_equal(pt_io_fastsim_db_load(pt_test_path("data/vehicles/fastsim/FASTSim_py_veh_db.csv"), &db, NULL), PT_OK);
    pt_series *udds, *hwfet;
    assert_int_equal(pt_io_cycle_load("udds", &udds, NULL), PT_OK);
    assert_int_equal(pt_io_cycle_load("hwfet", &hwfet, NULL), PT_OK);
    int n = 0;
    double worst = 0.0;
    for (int r = 0; r < pt_fastsim_db_count(db); r++) {
        const char *name = pt_fastsim_db_name(db, r);
        char pat[200];
        snprintf(pat, sizeof pat, "\"%s\": {", name);
        if (!strstr(json, pat)) continue;
        pt_fastsim_powertrain pt;
        pt_fastsim *m = build(db, pt_fastsim_db_id(db, r), &pt, NULL);
        if (!m) continue;
        pt_fastsim_label lab;
        assert_int_equal(pt_fastsim_label_run(m, udds, hwfet, &lab), PT_OK);
        double e = 0.0;
        if (pt == PT_FASTSIM_PHEV) {
            const char *keys[14] = {"labUddsMpgge", "labHwyMpgge", "labCombMpgge", "labUddsKwhPerMile",
                                    "labHwyKwhPerMile", "labCombKwhPerMile", "adjUddsMpgge", "adjHwyMpgge",
                                    "adjCombMpgge", "adjUddsKwhPerMile", "adjHwyKwhPerMile", "adjCombKwhPerMile",
                                    "UF", "netRangeMiles"};
            double got[14] = {lab.lab_city_mpgge, lab.lab_highway_mpgge, lab.lab_combined_mpgge,
                              lab.lab_city_kwh_per_mi, lab.lab_highway_kwh_per_mi, lab.lab_combined_kwh_per_mi,
                              lab.adj_city_mpgge, lab.adj_highway_mpgge, lab.adj_combined_mpgge,
                              lab.adj_city_kwh_per_mi, lab.adj_highway_kwh_per_mi, lab.adj_combined_kwh_per_mi,
                              lab.utility_factor, lab.range_mi};
            for (int k = 0; k < 14; k++) {
                double ek = rel_err(got[k], excel_value(json, name, keys[k]));
                if (ek > 2e-4) print_message("  %s: %.10g vs Excel %.10g\n", keys[k], got[k], excel_value(json, name, keys[k]));
                e = fmax(e, ek);
            }
        } else if (pt == PT_FASTSIM_HEV) {
            const char *keys[7] = {"labUddsMpgge", "labHwyMpgge", "labCombMpgge", "adjUddsMpgge", "adjHwyMpgge",
                                   "adjCombMpgge", "netRangeMiles"};
            double got[7] = {lab.lab_city_mpgge, lab.lab_highway_mpgge, lab.lab_combined_mpgge, lab.adj_city_mpgge,
                             lab.adj_highway_mpgge, lab.adj_combined_mpgge, lab.range_mi};
            for (int k = 0; k < 7; k++) e = fmax(e, rel_err(got[k], excel_value(json, name, keys[k])));
        } else if (pt == PT_FASTSIM_CONV) {
            const char *keys[6] = {"labUddsMpgge", "labHwyMpgge", "labCombMpgge", "adjUddsMpgge", "adjHwyMpgge", "adjCombMpgge"};
            double got[6] = {lab.lab_city_mpgge, lab.lab_highway_mpgge, lab.lab_combined_mpgge,
                             lab.adj_city_mpgge, lab.adj_highway_mpgge, lab.adj_combined_mpgge};
            for (int k = 0; k < 6; k++) e = fmax(e, rel_err(got[k], excel_value(json, name, keys[k])));
        } else {
            const char *keys[7] = {"labUddsKwhPerMile", "labHwyKwhPerMile", "labCombKwhPerMile", "adjUddsKwhPerMile",
                                   "adjHwyKwhPerMile", "adjCombKwhPerMile", "netRangeMiles"};
            double got[7] = {lab.lab_city_kwh_per_mi, lab.lab_highway_kwh_per_mi, lab.lab_combined_kwh_per_mi,
                             lab.adj_city_kwh_per_mi, lab.adj_highway_kwh_per_mi, lab.adj_combined_kwh_per_mi, lab.range_mi};
            for (int k = 0; k < 7; k++) e = fmax(e, rel_err(got[k], excel_value(json, name, keys[k])));
        }
        print_message("label %-32.32s worst rel err vs FASTSim Excel %.2e\n", name, e);
        assert_true(e <= (pt == PT_FASTSIM_CONV || pt == PT_FASTSIM_BEV ? ISSUE_TOL : HYBRID_TOL));
        worst = fmax(worst, e);
        n++;
        pt_fastsim_destroy(m);
    }
    print_message("%d vehicles; worst label rel err %.2e (limit 1e-2)\n", n, worst);
    assert_int_equal(n, 25); /* Conv 1-8 and 25, HEV 9-11, PHEV 12-16, BEV 17-22, fuel cell 23, 24 appear in res_excel.json */
    pt_series_destroy(udds);
    pt_series_destroy(hwfet);
    pt_fastsim_db_destroy(db);
    pt_free(json);
}

/* the numbers of a JSON array "key": [a, b, ...] */
static int json_array(const char *json, const char *key, double *v, int max)
{
    char pat[80];
    snprintf(pat, sizeof pat, "\"%s\": [", key);
    const char *p = strstr(json, pat);
    assert_non_null(p);
    p += strlen(pat);
    int n = 0;
    while (*p && *p != ']') {
        char *end;
        double x = strtod(p, &end);
        if (end == p) {
            p++;
            continue;
        }
        assert_true(n < max);
        v[n++] = x;
        p = end;
    }
    return n;
}

/* The compiled-in utility-factor table is FASTSim's (longparams.json) value for value, and the
 * look-up takes the value at the largest tabulated distance <= the distance (interp1d "previous") */
static void test_utility_factor_table(void **state)
{
    (void)state;
    char *json;
    size_t size;
    assert_int_equal(pt_io_read_file(pt_test_path("data/vehicles/fastsim/longparams.json"), 1u << 20, &json, &size, NULL), PT_OK);
    static double x[1000], y[1000];
    int nx = json_array(json, "rechgFreqMiles", x, 1000), ny = json_array(json, "ufArray", y, 1000);
    const double *tx, *ty;
    int n = pti_fastsim_uf_table(&tx, &ty);
    assert_int_equal(nx, n);
    assert_int_equal(ny, n);
    for (int k = 0; k < n; k++) {
        assert_true(tx[k] == x[k]);
        assert_true(ty[k] == y[k]);
        assert_true(pti_fastsim_utility_factor(x[k]) == y[k]);
        if (k + 1 < n) assert_true(pti_fastsim_utility_factor(0.5 * (x[k] + x[k + 1])) == y[k]);
    }
    assert_true(pti_fastsim_utility_factor(x[n - 1] + 100.0) == y[n - 1]);
    pt_free(json);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_master_benchmark), cmocka_unit_test(test_label_vs_excel),
                                       cmocka_unit_test(test_utility_factor_table)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
