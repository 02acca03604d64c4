/* fastsim_import.c - FASTSim's vehicle database (FASTSim_py_veh_db.csv) into ptsim vehicles.
 *
 * Reads the fastsim-1 file (camelCase header: maxFuelConvKw) or the fastsim-2 file (snake_case:
 * fc_max_kw); the two hold the same rows (data/vehicles/fastsim/README.md). Cell rules follow
 * FASTSim's loader (vehicle.py clean_data): a cell with '%' is a percentage (divided by 100),
 * a cell containing "true"/"false" (any case) is a flag, vectors are "[a, b, ...]", blank is
 * "not given". The model year, when blank, is the first four digits of the name (else 0).
 *
 * Mass (vehicle.py set_veh_mass): vehOverrideKg when > 0, else the roll-up
 *   m = cargo + glider + k trans + k (E_ess e_kg + ess_base) + k (mc_base + mc_kg_per_kw P_mc)
 *       + k (P_fc / fc_kw_per_kg + fc_base) + k E_fs / fs_kwh_per_kg,   k = compMassMultiplier,
 * each term 0 when its component is absent. The result is written to vehicle.mass_kg.
 *
 * Native keys that FASTSim does not have (an engine torque curve, gear ratios, motor torque and
 * speed, battery voltage) are synthesized so that the file also passes `ptsim check` and the
 * native models can run it; they are marked in the file and never used by the fastsim model.
 */
#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_fastsim.h"
#include "pt/pt_io.h"
#include "pt/pt_units.h"

#include <csv.h>
#include <stdio.h>
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define DB_MAX_COLS 128
#define DB_MAX_ROWS 4096
#define DB_CELL_MAX 512

struct pt_fastsim_db {
    int ncols, nrows;
    char **header;     /* ncols */
    char **cells;      /* nrows * ncols */
    int snake;         /* 1: fastsim-2 names */
    char source[PT_DIAG_FILE_MAX];
};

/* the columns used: fastsim-1 name, fastsim-2 name */
typedef enum col_id {
    C_SELECTION, C_NAME, C_YEAR, C_PT_TYPE, C_DRAG, C_AREA, C_GLIDER, C_CG, C_AXLE_FRAC, C_WHEELBASE, C_CARGO,
    C_OVERRIDE, C_FS_KW, C_FS_SECS, C_FS_KWH, C_FS_KWH_PER_KG, C_FC_KW, C_FC_EFF_MAP, C_FC_EFF_TYPE, C_FC_SECS,
    C_FC_BASE_KG, C_FC_KW_PER_KG, C_MC_PWR_PERC, C_MC_KW, C_MC_SECS, C_STOP_START, C_MC_KG_PER_KW, C_MC_BASE_KG,
    C_ESS_KW, C_ESS_KWH, C_ESS_KG_PER_KWH, C_ESS_BASE_KG, C_ESS_RTE, C_WHEEL_INERTIA, C_NUM_WHEELS, C_RR,
    C_WHEEL_RADIUS, C_MU, C_MIN_SOC, C_MAX_SOC, C_DISCHG_FC, C_CHG_FC, C_ACC_BUF_MPH, C_ACC_BUF_PERC,
    C_HIGH_ACC_BUF, C_MPH_FC_ON, C_KW_FC_ON, C_ALT_EFF, C_CHG_EFF, C_AUX_KW, C_FORCE_AUX, C_TRANS_KG, C_TRANS_EFF,
    C_COMP_MULT, C_ESS_FUEL_ERR, C_MAX_REGEN, C_MIN_FC_ON, C_IDLE_FC_KW, C_MC_EFF_MAP, C_FC_PWR_PERC, C_COUNT
} col_id;

static const char *const col_names[C_COUNT][2] = {
    {"Selection", "selection"}, {"Scenario name", "Scenario name"}, {"vehYear", "veh_year"},
    {"vehPtType", "veh_pt_type"}, {"dragCoef", "drag_coef"}, {"frontalAreaM2", "frontal_area_m2"},
    {"gliderKg", "glider_kg"}, {"vehCgM", "veh_cg_m"}, {"driveAxleWeightFrac", "drive_axle_weight_frac"},
    {"wheelBaseM", "wheel_base_m"}, {"cargoKg", "cargo_kg"}, {"vehOverrideKg", "veh_override_kg"},
    {"maxFuelStorKw", "fs_max_kw"}, {"fuelStorSecsToPeakPwr", "fs_secs_to_peak_pwr"}, {"fuelStorKwh", "fs_kwh"},
    {"fuelStorKwhPerKg", "fs_kwh_per_kg"}, {"maxFuelConvKw", "fc_max_kw"}, {"fcEffMap", "fc_eff_map"},
    {"fcEffType", "fc_eff_type"}, {"fuelConvSecsToPeakPwr", "fc_sec_to_peak_pwr"}, {"fuelConvBaseKg", "fc_base_kg"},
    {"fuelConvKwPerKg", "fc_kw_per_kg"}, {"mcPwrOutPerc", "mc_pwr_out_perc"}, {"maxMotorKw", "mc_max_kw"},
    {"motorSecsToPeakPwr", "mc_sec_to_peak_pwr"}, {"stopStart", "stop_start"}, {"mcPeKgPerKw", "mc_pe_kg_per_kw"},
    {"mcPeBaseKg", "mc_pe_base_kg"}, {"maxEssKw", "ess_max_kw"}, {"maxEssKwh", "ess_max_kwh"},
    {"essKgPerKwh", "ess_kg_per_kwh"}, {"essBaseKg", "ess_base_kg"}, {"essRoundTripEff", "ess_round_trip_eff"},
    {"wheelInertiaKgM2", "wheel_inertia_kg_m2"}, {"numWheels", "num_wheels"}, {"wheelRrCoef", "wheel_rr_coef"},
    {"wheelRadiusM", "wheel_radius_m"}, {"wheelCoefOfFric", "wheel_coef_of_fric"}, {"minSoc", "min_soc"},
    {"maxSoc", "max_soc"}, {"essDischgToFcMaxEffPerc", "ess_dischg_to_fc_max_eff_perc"},
    {"essChgToFcMaxEffPerc", "ess_chg_to_fc_max_eff_perc"}, {"maxAccelBufferMph", "max_accel_buffer_mph"},
    {"maxAccelBufferPercOfUseableSoc", "max_accel_buffer_perc_of_useable_soc"},
    {"percHighAccBuf", "perc_high_acc_buf"}, {"mphFcOn", "mph_fc_on"}, {"kwDemandFcOn", "kw_demand_fc_on"},
    {"altEff", "alt_eff"}, {"chgEff", "chg_eff"}, {"auxKw", "aux_kw"}, {"forceAuxOnFC", "force_aux_on_fc"},
    {"transKg", "trans_kg"}, {"transEff", "trans_eff"}, {"compMassMultiplier", "comp_mass_multiplier"},
    {"essToFuelOkError", "ess_to_fuel_ok_error"}, {"maxRegen", "max_regen"}, {"minFcTimeOn", "min_fc_time_on"},
    {"idleFcKw", "idle_fc_kw"}, {"mcEffMap", "mc_eff_map"}, {"fcPwrOutPerc", "fc_pwr_out_perc"}};

/* columns that may be missing from the file */
static int col_optional(col_id c) { return c == C_MC_EFF_MAP || c == C_FC_PWR_PERC || c == C_YEAR || c == C_OVERRIDE; }

/* ---- CSV reading ------------------------------------------------------------------------ */

typedef struct db_parse {
    pt_fastsim_db *db;
    char *row[DB_MAX_COLS];
    int nfield;
    int failed;   /* 1 too many columns, 2 too many rows, 3 memory, 4 ragged */
    int bad_row;
} db_parse;

static char *dup_n(const char *s, size_t n)
{
    char *d = pt_malloc(n + 1);
    if (!d) return NULL;
    memcpy(d, s, n);
    d[n] = '\0';
    return d;
}

static void on_field(void *field, size_t len, void *ctx)
{
    db_parse *ps = ctx;
    if (ps->failed) return;
    if (ps->nfield >= DB_MAX_COLS) {
        ps->failed = 1;
        return;
    }
    char *s = dup_n(field ? (const char *)field : "", field ? len : 0);
    if (!s) {
        ps->failed = 3;
        return;
    }
    ps->row[ps->nfield++] = s;
}

static void free_row(db_parse *ps)
{
    for (int k = 0; k < ps->nfield; k++) pt_free(ps->row[k]);
    ps->nfield = 0;
}

static void on_row(int c, void *ctx)
{
    (void)c;
    db_parse *ps = ctx;
    pt_fastsim_db *db = ps->db;
    if (ps->failed) {
        free_row(ps);
        return;
    }
    if (ps->nfield == 1 && ps->row[0][0] == '\0') { /* blank line */
        free_row(ps);
        return;
    }
    if (!db->header) {
        db->header = pt_malloc((size_t)ps->nfield * sizeof *db->header);
        if (!db->header) {
            ps->failed = 3;
            free_row(ps);
            return;
        }
        memcpy(db->header, ps->row, (size_t)ps->nfield * sizeof *db->header);
        db->ncols = ps->nfield;
        ps->nfield = 0;
        return;
    }
    if (ps->nfield != db->ncols) {
        ps->failed = 4;
        ps->bad_row = db->nrows;
        free_row(ps);
        return;
    }
    if (db->nrows >= DB_MAX_ROWS) {
        ps->failed = 2;
        free_row(ps);
        return;
    }
    char **cells = pt_realloc(db->cells, (size_t)(db->nrows + 1) * (size_t)db->ncols * sizeof *cells);
    if (!cells) {
        ps->failed = 3;
        free_row(ps);
        return;
    }
    db->cells = cells;
    memcpy(db->cells + (size_t)db->nrows * (size_t)db->ncols, ps->row, (size_t)db->ncols * sizeof *cells);
    db->nrows++;
    ps->nfield = 0;
}

void pt_fastsim_db_destroy(pt_fastsim_db *db)
{
    if (!db) return;
    for (int k = 0; db->header && k < db->ncols; k++) pt_free(db->header[k]);
    for (size_t k = 0; db->cells && k < (size_t)db->nrows * (size_t)db->ncols; k++) pt_free(db->cells[k]);
    pt_free(db->header);
    pt_free(db->cells);
    pt_free(db);
}

static int find_col(const pt_fastsim_db *db, col_id c)
{
    for (int k = 0; k < db->ncols; k++)
        if (strcmp(db->header[k], col_names[c][db->snake]) == 0) return k;
    return -1;
}

pt_status pt_io_fastsim_db_parse(const char *data, size_t size, const char *source, pt_fastsim_db **out, pt_diag *diag)
{
    *out = NULL;
    pt_fastsim_db *db = pt_calloc(1, sizeof *db);
    if (!db) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    snprintf(db->source, sizeof db->source, "%s", source ? source : "");
    db_parse ps;
    memset(&ps, 0, sizeof ps);
    ps.db = db;
    struct csv_parser p;
    if (csv_init(&p, CSV_APPEND_NULL) != 0) {
        pt_fastsim_db_destroy(db);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    csv_set_realloc_func(&p, pt_realloc); /* libcsv's field buffer from the library's allocator */
    csv_set_free_func(&p, pt_free);
    pt_status st = PT_OK;
    const char *utf16 = pti_utf16_kind(data, size);
    if (utf16) {
        st = pt_diag_fail(diag, PT_ERR_PARSE, "", "the file is UTF-16 text, not UTF-8", "CSV text in UTF-8 (save it as UTF-8)");
        pt_diag_set_got_text(diag, utf16);
    } else if (memchr(data, '\0', size)) {
        st = pt_diag_fail(diag, PT_ERR_PARSE, "", "binary data, not a CSV file", "text");
    } else if (csv_parse(&p, data, size, on_field, on_row, &ps) != size) {
        st = csv_error(&p) == CSV_ENOMEM ? pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL)
                                         : pt_diag_fail(diag, PT_ERR_PARSE, "", csv_strerror(csv_error(&p)), NULL);
    } else {
        csv_fini(&p, on_field, on_row, &ps);
    }
    free_row(&ps);
    csv_free(&p);
    if (st == PT_OK && ps.failed) {
        if (ps.failed == 3) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        else if (ps.failed == 1) st = pt_diag_fail(diag, PT_ERR_SIZE, "", "too many columns", "at most 128");
        else if (ps.failed == 2) st = pt_diag_fail(diag, PT_ERR_SIZE, "", "too many rows", "at most 4096");
        else {
            st = pt_diag_fail(diag, PT_ERR_PARSE, "", "ragged row: wrong number of fields", "as many as the header");
            if (diag) diag->line = ps.bad_row + 2;
        }
    }
    if (st == PT_OK && (!db->header || db->nrows == 0))
        st = pt_diag_fail(diag, PT_ERR_PARSE, "", "no vehicles in the file", "a header and at least one row");
    if (st == PT_OK) {
        db->snake = 0;
        if (find_col(db, C_FC_KW) < 0) db->snake = 1;
        for (int c = 0; st == PT_OK && c < C_COUNT; c++)
            if (!col_optional((col_id)c) && find_col(db, (col_id)c) < 0) {
                db->snake = 0;
                st = pt_diag_fail(diag, PT_ERR_MISSING, col_names[c][0],
                                  "column missing: not a FASTSim vehicle database", "FASTSim_py_veh_db.csv columns");
                if (diag) {
                    diag->line = 1;
                    diag->column = 1;
                }
            }
    }
    if (st != PT_OK) {
        if (diag && source) snprintf(diag->file, sizeof diag->file, "%s", source);
        if (diag && !diag->line) diag->line = 1;
        if (diag && !diag->column) diag->column = 1;
        pt_fastsim_db_destroy(db);
        return st;
    }
    *out = db;
    return PT_OK;
}

pt_status pt_io_fastsim_db_load(const char *path, pt_fastsim_db **out, pt_diag *diag)
{
    char *data;
    size_t size;
    *out = NULL;
    pt_status st = pt_io_read_file(path, PT_IO_MAX_TEXT_BYTES, &data, &size, diag);
    if (st != PT_OK) return st;
    st = pt_io_fastsim_db_parse(data, size, path, out, diag);
    pt_free(data);
    return st;
}

int pt_fastsim_db_count(const pt_fastsim_db *db) { return db->nrows; }

static const char *cell(const pt_fastsim_db *db, int row, col_id c)
{
    int k = find_col(db, c);
    return k < 0 ? "" : db->cells[(size_t)row * (size_t)db->ncols + (size_t)k];
}

const char *pt_fastsim_db_name(const pt_fastsim_db *db, int row) { return cell(db, row, C_NAME); }

/* the Selection cell as a whole number: 0 ok, 1 not one, 3 beyond an int */
static int selection_of(const char *s, int *id)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    while (*end && isspace((unsigned char)*end)) end++;
    if (end == s || *end) return 1;
    if (errno == ERANGE || v < 0 || v > INT_MAX) return 3;
    *id = (int)v;
    return 0;
}

int pt_fastsim_db_id(const pt_fastsim_db *db, int row)
{
    int id = -1;
    return selection_of(cell(db, row, C_SELECTION), &id) == 0 ? id : -1;
}

int pt_fastsim_db_find(const pt_fastsim_db *db, int id)
{
    for (int r = 0; r < db->nrows; r++)
        if (pt_fastsim_db_id(db, r) == id) return r;
    return -1;
}

/* ---- cell values ------------------------------------------------------------------------ */

static int is_blank(const char *s)
{
    while (*s && isspace((unsigned char)*s)) s++;
    return *s == '\0' || strcasecmp(s, "nan") == 0;
}

static int contains_ci(const char *s, const char *w)
{
    size_t n = strlen(w);
    for (; *s; s++)
        if (strncasecmp(s, w, n) == 0) return 1;
    return 0;
}

typedef struct row_ctx {
    const pt_fastsim_db *db;
    int row;
    pt_diag *diag;
} row_ctx;

static pt_status cell_fail(const row_ctx *rc, col_id c, const char *reason, const char *got, const char *expected)
{
    pt_diag_fail(rc->diag, PT_ERR_PARSE, col_names[c][rc->db->snake], reason, expected);
    if (rc->diag) {
        pt_diag_set_got_text(rc->diag, got);
        snprintf(rc->diag->file, sizeof rc->diag->file, "%s", rc->db->source);
        rc->diag->line = rc->row + 2;
        rc->diag->column = find_col(rc->db, c) + 1;
    }
    return PT_ERR_PARSE;
}

/* a number (NaN when blank); '%' divides by 100, true/false give 1/0 (FASTSim's clean_data) */
static pt_status num(const row_ctx *rc, col_id c, double *v)
{
    const char *s = cell(rc->db, rc->row, c);
    if (is_blank(s)) {
        *v = NAN;
        return PT_OK;
    }
    char buf[DB_CELL_MAX];
    snprintf(buf, sizeof buf, "%s", s);
    int pct = 0;
    char *q = strchr(buf, '%');
    if (q) {
        *q = '\0';
        pct = 1;
    } else if (contains_ci(buf, "true")) {
        *v = 1.0;
        return PT_OK;
    } else if (contains_ci(buf, "false")) {
        *v = 0.0;
        return PT_OK;
    }
    char *end;
    errno = 0;
    double d = strtod(buf, &end);
    while (*end && isspace((unsigned char)*end)) end++;
    if (end == buf || *end) return cell_fail(rc, c, "not a number", s, "a number");
    if (errno == ERANGE && fabs(d) == HUGE_VAL) return cell_fail(rc, c, "number out of range", s, "a magnitude below 1.8e308");
    if (!isfinite(d)) return cell_fail(rc, c, "not a finite number", s, "a finite number");
    *v = pct ? d / 100.0 : d;
    return PT_OK;
}

/* a whole number v (read by num or req) within lo..hi: a count or a year */
static pt_status whole(const row_ctx *rc, col_id c, double v, double lo, double hi, const char *range)
{
    if (isnan(v)) return PT_OK;
    if (v != floor(v)) return cell_fail(rc, c, "not a whole number", cell(rc->db, rc->row, c), range);
    if (v < lo || v > hi) return cell_fail(rc, c, "whole number out of range", cell(rc->db, rc->row, c), range);
    return PT_OK;
}

/* a number that must be given */
static pt_status req(const row_ctx *rc, col_id c, double *v)
{
    pt_status st = num(rc, c, v);
    if (st != PT_OK) return st;
    if (isnan(*v)) return cell_fail(rc, c, "value missing", "", "a number");
    return PT_OK;
}

/* a vector "[a, b, ...]" of exactly n numbers; *count 0 when the cell is blank or not a list */
static pt_status vec(const row_ctx *rc, col_id c, int n, double *v, int *count)
{
    const char *s = cell(rc->db, rc->row, c);
    *count = 0;
    while (*s && isspace((unsigned char)*s)) s++;
    if (*s != '[') return PT_OK; /* FASTSim: literal_eval fails, the built-in applies */
    s++;
    int k = 0;
    for (;;) {
        while (*s && isspace((unsigned char)*s)) s++;
        if (*s == ']') break;
        if (k >= n) return cell_fail(rc, c, "too many values", cell(rc->db, rc->row, c), n == 12 ? "12 values" : "11 values");
        char *end;
        double d = strtod(s, &end);
        if (end == s || !isfinite(d)) return cell_fail(rc, c, "not a list of numbers", cell(rc->db, rc->row, c), "[a, b, ...]");
        v[k++] = d;
        s = end;
        while (*s && isspace((unsigned char)*s)) s++;
        if (*s == ',') s++;
        else if (*s != ']') return cell_fail(rc, c, "not a list of numbers", cell(rc->db, rc->row, c), "[a, b, ...]");
    }
    if (k != n) return cell_fail(rc, c, "wrong number of values", cell(rc->db, rc->row, c), n == 12 ? "12 values" : "11 values");
    *count = k;
    return PT_OK;
}

static double z(double v) { return isnan(v) ? 0.0 : v; }

/* ---- row to vehicle --------------------------------------------------------------------- */

#define TRY(e)                                                                                   \
    do {                                                                                         \
        pt_status st_ = (e);                                                                     \
        if (st_ != PT_OK) return st_;                                                            \
    } while (0)

/* The database column a vehicle key was made from (a key of the fastsim: section carries the
 * column's fastsim-2 name), so that a row that makes no valid vehicle is named by its cell. */
static const struct {
    const char *key;
    col_id col;
} key_cols[] = {
    {"vehicle.mass_kg", C_GLIDER}, {"vehicle.drag_coefficient", C_DRAG}, {"vehicle.frontal_area_m2", C_AREA},
    {"vehicle.rolling_resistance_coefficient", C_RR}, {"vehicle.cg_height_m", C_CG},
    {"vehicle.wheelbase_m", C_WHEELBASE}, {"vehicle.cg_to_front_axle_m", C_AXLE_FRAC},
    {"vehicle.tyre_road_friction", C_MU}, {"tyres.rolling_radius_m", C_WHEEL_RADIUS},
    {"tyres.wheels_inertia_kgm2", C_WHEEL_INERTIA}, {"transmission.efficiency", C_TRANS_EFF},
    {"transmission.final_drive_ratio", C_WHEEL_RADIUS}, {"engine.", C_FC_KW}, {"motor.", C_MC_KW},
    {"battery.capacity_ah", C_ESS_KWH}, {"battery.soc_min", C_MIN_SOC}, {"battery.soc_max", C_MAX_SOC},
    {"battery.soc_initial", C_MAX_SOC}, {"battery.max_", C_ESS_KW}, {"battery.charger_efficiency", C_CHG_EFF},
    {"fastsim.veh_kg", C_GLIDER}, {"fastsim.fc_eff", C_FC_EFF_MAP}, {"fastsim.mc_eff", C_MC_EFF_MAP},
    {"fastsim.fc_pwr_out_frac", C_FC_PWR_PERC}, {"fastsim.mc_pwr_out_frac", C_MC_PWR_PERC},
};

static int key_column(const char *field)
{
    for (size_t i = 0; i < sizeof key_cols / sizeof key_cols[0]; i++)
        if (strncmp(field, key_cols[i].key, strlen(key_cols[i].key)) == 0) return (int)key_cols[i].col;
    if (strncmp(field, "fastsim.", 8) == 0) {
        size_t n = strcspn(field + 8, "[");
        for (int c = 0; c < C_COUNT; c++) {
            /* a key in kW or as a fraction is named like its column (fc_max_kw, max_accel_buffer_perc...) */
            const char *sn = col_names[c][1];
            if (strlen(sn) == n && strncmp(sn, field + 8, n) == 0) return c;
        }
    }
    return -1;
}

/* The converted row must make a valid vehicle (the native checks, and the fastsim model's for the
 * powertrains it simulates): a failure is reported at the row's cell the key came from, with the
 * cell's text, and names the key. */
static pt_status check_row(const row_ctx *rc, const pt_vehicle_def *d, int simulated)
{
    pt_diag vd;
    pt_diag_clear(&vd);
    pt_status st = pt_vehicle_def_validate(d, &vd);
    if (st == PT_OK && simulated) {
        pt_fastsim_body body;
        pt_fastsim_body_from_vehicle(d, &body);
        pt_fastsim *m = NULL;
        st = pt_fastsim_create(&d->fastsim, &body, &m, &vd);
        pt_fastsim_destroy(m);
    }
    if (st == PT_OK) return PT_OK;
    if (st == PT_ERR_NO_MEMORY) return pt_diag_fail(rc->diag, st, "", NULL, NULL);
    int c = key_column(vd.field);
    if (rc->diag) {
        char key[PT_DIAG_FIELD_MAX];
        snprintf(key, sizeof key, "%s", vd.field);
        *rc->diag = vd;
        snprintf(rc->diag->file, sizeof rc->diag->file, "%s", rc->db->source);
        rc->diag->line = rc->row + 2;
        rc->diag->column = c >= 0 && find_col(rc->db, (col_id)c) >= 0 ? find_col(rc->db, (col_id)c) + 1 : 1;
        if (c >= 0) {
            snprintf(rc->diag->field, sizeof rc->diag->field, "%s", col_names[c][rc->db->snake]);
            rc->diag->has_got = 0;
            pt_diag_set_got_text(rc->diag, cell(rc->db, rc->row, (col_id)c));
        }
        snprintf(rc->diag->hint, sizeof rc->diag->hint, "this row makes no valid vehicle (%s)", key);
    }
    return st;
}

pt_status pt_io_fastsim_db_vehicle(const pt_fastsim_db *db, int row, pt_vehicle_def *out, pt_fastsim_import_info *info,
                                   pt_diag *diag)
{
    row_ctx rc = {db, row, diag};
    pt_fastsim_import_info inf;
    memset(&inf, 0, sizeof inf);
    if (row < 0 || row >= db->nrows) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "--id", "no such row", NULL);
    pt_vehicle_def d = pt_vehicle_def_default();
    pt_fastsim_def f = pt_fastsim_def_default();
    int sel = selection_of(cell(db, row, C_SELECTION), &inf.id);
    if (sel != 0)
        return cell_fail(&rc, C_SELECTION, sel == 3 ? "whole number out of range" : "not a whole number",
                         cell(db, row, C_SELECTION), "a row number, 0 to 2147483647");
    /* the name goes into the vehicle file: UTF-8 text, cut at a character when too long */
    const char *name = cell(db, row, C_NAME);
    size_t nn = 0;
    for (size_t n = strlen(name); nn < n;) {
        unsigned cp;
        int len = pt_utf8_decode(name + nn, n - nn, &cp);
        if (len == 0) return cell_fail(&rc, C_NAME, "not UTF-8 text", NULL, "a name in UTF-8");
        if (nn + (size_t)len >= sizeof d.name) break;
        nn += (size_t)len;
    }
    memcpy(d.name, name, nn);
    d.name[nn] = '\0';

    /* identity */
    const char *pt = cell(db, row, C_PT_TYPE);
    if (strcmp(pt, "Conv") == 0) f.powertrain = PT_FASTSIM_CONV;
    else if (strcmp(pt, "HEV") == 0) f.powertrain = PT_FASTSIM_HEV;
    else if (strcmp(pt, "PHEV") == 0) f.powertrain = PT_FASTSIM_PHEV;
    else if (strcmp(pt, "BEV") == 0) f.powertrain = PT_FASTSIM_BEV;
    else return cell_fail(&rc, C_PT_TYPE, "unknown powertrain type", pt, "Conv, HEV, PHEV or BEV");
    const char *ft = cell(db, row, C_FC_EFF_TYPE);
    if (strcmp(ft, "SI") == 0) f.fc_eff_type = PT_FASTSIM_FC_SI;
    else if (strcmp(ft, "Atkinson") == 0) f.fc_eff_type = PT_FASTSIM_FC_ATKINSON;
    else if (strcmp(ft, "Diesel") == 0) f.fc_eff_type = PT_FASTSIM_FC_DIESEL;
    else if (strcmp(ft, "H2FC") == 0) f.fc_eff_type = PT_FASTSIM_FC_H2FC;
    else if (strcmp(ft, "HD_Diesel") == 0) f.fc_eff_type = PT_FASTSIM_FC_HD_DIESEL;
    else return cell_fail(&rc, C_FC_EFF_TYPE, "unknown engine type", ft, "SI, Atkinson, Diesel, H2FC or HD_Diesel");
    double year;
    TRY(num(&rc, C_YEAR, &year));
    TRY(whole(&rc, C_YEAR, year, 0.0, 9999.0, "a year, 0 to 9999"));
    if (isnan(year)) {
        const char *nm = d.name;
        year = (isdigit((unsigned char)nm[0]) && isdigit((unsigned char)nm[1]) && isdigit((unsigned char)nm[2]) &&
                isdigit((unsigned char)nm[3]))
                   ? (double)((nm[0] - '0') * 1000 + (nm[1] - '0') * 100 + (nm[2] - '0') * 10 + (nm[3] - '0'))
                   : 0.0;
    }
    f.veh_year = (int)year;

    /* body and road load */
    double cd, area, glider, cg, axle, wb, cargo, override, rr, radius, inertia, nwheels, mu, trans_kg, trans_eff, mult;
    TRY(req(&rc, C_DRAG, &cd));
    TRY(req(&rc, C_AREA, &area));
    TRY(req(&rc, C_GLIDER, &glider));
    TRY(req(&rc, C_CG, &cg));
    TRY(req(&rc, C_AXLE_FRAC, &axle));
    TRY(req(&rc, C_WHEELBASE, &wb));
    TRY(req(&rc, C_CARGO, &cargo));
    TRY(num(&rc, C_OVERRIDE, &override));
    TRY(req(&rc, C_RR, &rr));
    TRY(req(&rc, C_WHEEL_RADIUS, &radius));
    TRY(req(&rc, C_WHEEL_INERTIA, &inertia));
    TRY(req(&rc, C_NUM_WHEELS, &nwheels));
    TRY(whole(&rc, C_NUM_WHEELS, nwheels, 0.0, 1000.0, "0 to 1000"));
    TRY(req(&rc, C_MU, &mu));
    TRY(req(&rc, C_TRANS_KG, &trans_kg));
    TRY(req(&rc, C_TRANS_EFF, &trans_eff));
    TRY(req(&rc, C_COMP_MULT, &mult));

    /* components */
    double fs_kw, fs_secs, fs_kwh, fs_kwh_per_kg, fc_kw, fc_secs, fc_base, fc_kw_per_kg, mc_kw, mc_secs, mc_kg_kw,
        mc_base, ess_kw, ess_kwh, ess_kg_kwh, ess_base, rte, min_soc, max_soc;
    TRY(req(&rc, C_FS_KW, &fs_kw));
    TRY(req(&rc, C_FS_SECS, &fs_secs));
    TRY(req(&rc, C_FS_KWH, &fs_kwh));
    TRY(req(&rc, C_FS_KWH_PER_KG, &fs_kwh_per_kg));
    TRY(req(&rc, C_FC_KW, &fc_kw));
    TRY(req(&rc, C_FC_SECS, &fc_secs));
    TRY(req(&rc, C_FC_BASE_KG, &fc_base));
    TRY(req(&rc, C_FC_KW_PER_KG, &fc_kw_per_kg));
    TRY(req(&rc, C_MC_KW, &mc_kw));
    TRY(req(&rc, C_MC_SECS, &mc_secs));
    TRY(req(&rc, C_MC_KG_PER_KW, &mc_kg_kw));
    TRY(req(&rc, C_MC_BASE_KG, &mc_base));
    TRY(req(&rc, C_ESS_KW, &ess_kw));
    TRY(req(&rc, C_ESS_KWH, &ess_kwh));
    TRY(req(&rc, C_ESS_KG_PER_KWH, &ess_kg_kwh));
    TRY(req(&rc, C_ESS_BASE_KG, &ess_base));
    TRY(req(&rc, C_ESS_RTE, &rte));
    TRY(req(&rc, C_MIN_SOC, &min_soc));
    TRY(req(&rc, C_MAX_SOC, &max_soc));
    double v;
    TRY(req(&rc, C_DISCHG_FC, &f.ess_dischg_to_fc_max_eff_frac));
    TRY(req(&rc, C_CHG_FC, &f.ess_chg_to_fc_max_eff_frac));
    TRY(req(&rc, C_ACC_BUF_MPH, &f.max_accel_buffer_mph));
    TRY(req(&rc, C_ACC_BUF_PERC, &f.max_accel_buffer_frac_of_useable_soc));
    TRY(req(&rc, C_HIGH_ACC_BUF, &f.frac_high_acc_buf));
    TRY(req(&rc, C_MPH_FC_ON, &f.mph_fc_on));
    TRY(req(&rc, C_KW_FC_ON, &v));
    f.kw_demand_fc_on_w = v * 1000.0;
    TRY(req(&rc, C_ALT_EFF, &f.alt_eff));
    TRY(req(&rc, C_CHG_EFF, &f.chg_eff));
    TRY(req(&rc, C_AUX_KW, &v));
    f.aux_w = v * 1000.0;
    TRY(num(&rc, C_FORCE_AUX, &v));
    f.force_aux_on_fc = z(v) != 0.0;
    TRY(num(&rc, C_STOP_START, &v));
    f.stop_start = z(v) != 0.0;
    TRY(req(&rc, C_ESS_FUEL_ERR, &f.ess_to_fuel_ok_error));
    TRY(req(&rc, C_MAX_REGEN, &f.max_regen));
    TRY(num(&rc, C_MIN_FC_ON, &v));
    f.min_fc_time_on_s = z(v);
    TRY(num(&rc, C_IDLE_FC_KW, &v));
    f.idle_fc_w = z(v) * 1000.0;
    TRY(vec(&rc, C_FC_EFF_MAP, PT_FASTSIM_FC_POINTS, f.fc_eff, &f.n_fc_eff));
    TRY(vec(&rc, C_FC_PWR_PERC, PT_FASTSIM_FC_POINTS, f.fc_pwr_out_frac, &f.n_fc_pwr_out_frac));
    TRY(vec(&rc, C_MC_EFF_MAP, PT_FASTSIM_MC_POINTS, f.mc_eff, &f.n_mc_eff));
    TRY(vec(&rc, C_MC_PWR_PERC, PT_FASTSIM_MC_POINTS, f.mc_pwr_out_frac, &f.n_mc_pwr_out_frac));

    f.fs_max_w = fs_kw * 1000.0;
    f.fs_secs_to_peak_s = fs_secs;
    f.fs_energy_j = fs_kwh * 3.6e6;
    f.fc_max_w = fc_kw * 1000.0;
    f.fc_secs_to_peak_s = fc_secs;
    f.mc_max_w = mc_kw * 1000.0;
    f.mc_secs_to_peak_s = mc_secs;
    f.ess_max_w = ess_kw * 1000.0;
    f.ess_energy_j = ess_kwh * 3.6e6;
    f.ess_round_trip_eff = rte;
    f.min_soc = min_soc;
    f.max_soc = max_soc;
    f.drive_axle_weight_frac = axle;

    /* mass roll-up (vehicle.py set_veh_mass) */
    if (!(override > 0.0)) {
        inf.ess_mass_kg = (ess_kwh == 0.0 || ess_kw == 0.0) ? 0.0 : ((ess_kwh * ess_kg_kwh) + ess_base) * mult;
        inf.mc_mass_kg = mc_kw == 0.0 ? 0.0 : (mc_base + (mc_kg_kw * mc_kw)) * mult;
        inf.fc_mass_kg = fc_kw == 0.0 ? 0.0 : (1.0 / fc_kw_per_kg * fc_kw + fc_base) * mult;
        inf.fs_mass_kg = fs_kw == 0.0 ? 0.0 : ((1.0 / fs_kwh_per_kg) * fs_kwh) * mult;
        inf.trans_mass_kg = trans_kg * mult;
        inf.mass_kg = cargo + glider + trans_kg * mult + inf.ess_mass_kg + inf.mc_mass_kg + inf.fc_mass_kg + inf.fs_mass_kg;
        inf.mass_from_override = 0;
    } else {
        inf.mass_kg = override;
        inf.mass_from_override = 1;
    }
    inf.glider_kg = glider;
    inf.cargo_kg = cargo;
    inf.comp_mass_multiplier = mult;
    if (!(inf.mass_kg > 0.0) || !isfinite(inf.mass_kg))
        return cell_fail(&rc, C_GLIDER, "the vehicle mass is not positive", "", "> 0 kg");

    /* native keys */
    d.environment.air_density_kg_m3 = 1.2; /* FASTSim PhysicalProperties */
    d.environment.gravity_mps2 = 9.81;
    d.body.mass_kg = inf.mass_kg;
    d.body.drag_coefficient = cd;
    d.body.frontal_area_m2 = area;
    d.body.rolling_resistance_coefficient = rr;
    d.body.cg_height_m = cg > 0.0 ? cg : 0.5; /* the native format needs > 0; the fastsim model reads veh_cg_m */
    f.veh_cg_m = cg > 0.0 ? 0.0 : cg;
    d.body.wheelbase_m = wb;
    d.body.drive = PT_DRIVE_FRONT;
    d.body.cg_to_front_axle_m = wb * (1.0 - axle); /* static load share axle on the driven (front) axle */
    d.body.tyre_road_friction = mu;
    d.tyres.rolling_radius_m = radius;
    d.tyres.wheels_inertia_kgm2 = inertia * nwheels;
    d.transmission.efficiency = trans_eff;

    /* synthesized native parts (FASTSim has no speeds, torques or voltages) */
    int diesel = f.fc_eff_type == PT_FASTSIM_FC_DIESEL || f.fc_eff_type == PT_FASTSIM_FC_HD_DIESEL;
    if (fc_kw > 0.0) {
        double n_rated = diesel ? 4000.0 : 6000.0, n_idle = diesel ? 750.0 : 800.0;
        double t0 = fc_kw * 1000.0 / pt_rpm_to_radps(n_rated), tp = 1.2 * t0;
        double spd[4] = {n_idle, 0.35 * n_rated, 0.8 * n_rated, n_rated}, trq[4] = {0.7 * tp, tp, tp, t0};
        d.engine.full_load_torque.n = 4;
        for (int k = 0; k < 4; k++) {
            d.engine.full_load_torque.x[k] = pt_rpm_to_radps(spd[k]);
            d.engine.full_load_torque.y[k] = trq[k];
        }
        d.engine.idle_speed_radps = pt_rpm_to_radps(n_idle);
        d.engine.fuel = diesel ? PT_FUEL_DIESEL : PT_FUEL_GASOLINE;
        d.engine.ignition = diesel ? PT_IGNITION_COMPRESSION : PT_IGNITION_SPARK;
        d.engine.accessory_power_w = f.aux_w;
        static const double gears[5] = {3.5, 2.0, 1.35, 1.0, 0.8};
        d.transmission.n_gears = 5;
        memcpy(d.transmission.gear_ratios, gears, sizeof gears);
        /* rated engine speed at 60 m/s in top gear */
        d.transmission.final_drive_ratio = pt_rpm_to_radps(n_rated) * radius / (60.0 * gears[4]);
    }
    if (mc_kw > 0.0) {
        d.motor.max_power_w = mc_kw * 1000.0;
        d.motor.max_speed_radps = pt_rpm_to_radps(12000.0);
        d.motor.max_torque_nm = mc_kw * 1000.0 / pt_rpm_to_radps(4000.0);
        d.motor.efficiency = 0.9;
        if (fc_kw == 0.0) d.transmission.final_drive_ratio = d.motor.max_speed_radps * radius / 45.0;
    }
    if (ess_kwh > 0.0) {
        d.battery.nominal_voltage_v = 350.0;
        d.battery.capacity_ah = ess_kwh * 1000.0 / 350.0;
        d.battery.soc_min = min_soc;
        d.battery.soc_max = max_soc;
        d.battery.soc_initial = max_soc;
        d.battery.max_discharge_power_w = ess_kw * 1000.0;
        d.battery.max_charge_power_w = ess_kw * 1000.0;
        d.battery.charger_efficiency = f.chg_eff;
    }
    if (f.powertrain == PT_FASTSIM_BEV) d.hybrid.architecture = PT_ARCH_BEV;
    else if (f.powertrain == PT_FASTSIM_CONV) d.hybrid.architecture = PT_ARCH_CONVENTIONAL;
    else d.hybrid.architecture = PT_ARCH_PARALLEL;

    inf.simulated = 1; /* every FASTSim powertrain is simulated by the fastsim model */
    d.fastsim = f;
    TRY(check_row(&rc, &d, inf.simulated));
    *out = d;
    if (info) *info = inf;
    return PT_OK;
}

/* ---- the vehicle file ------------------------------------------------------------------- */

/* shortest text that reads back as the same double */
static void fmt_num(char *buf, size_t cap, double v)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, cap, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) return;
    }
}

static void put(pt_strbuf *sb, const char *key, double v)
{
    char b[40];
    fmt_num(b, sizeof b, v);
    pt_strbuf_printf(sb, "  %s: %s\n", key, b);
}

static void put_list(pt_strbuf *sb, const char *key, const double *v, int n, double scale)
{
    pt_strbuf_printf(sb, "  %s: [", key);
    for (int k = 0; k < n; k++) {
        char b[40];
        fmt_num(b, sizeof b, v[k] * scale);
        pt_strbuf_printf(sb, "%s%s", k ? ", " : "", b);
    }
    pt_strbuf_append(sb, "]\n");
}

/* a YAML double-quoted scalar of UTF-8 text s (the caller checked it): what YAML does not allow
 * raw (controls, the byte-order mark, U+FFFE-FFFF) and what a terminal must not see raw
 * (pt_text_unsafe) as \u escapes, which YAML reads back as the same characters */
static void put_quoted(pt_strbuf *sb, const char *key, const char *s)
{
    pt_strbuf_printf(sb, "%s: \"", key);
    size_t n = strlen(s);
    for (size_t i = 0; i < n;) {
        unsigned cp;
        int len = pt_utf8_decode(s + i, n - i, &cp);
        if (len == 0) { /* not reached for a checked name; never written raw */
            i++;
            continue;
        }
        if (cp == '"' || cp == '\\')
            pt_strbuf_printf(sb, "\\%c", (char)cp);
        else if (pt_text_unsafe(cp) || cp == 0xFEFF || cp == 0xFFFE || cp == 0xFFFF)
            pt_strbuf_printf(sb, "\\u%04x", cp);
        else
            pt_strbuf_printf(sb, "%.*s", len, s + i);
        i += (size_t)len;
    }
    pt_strbuf_append(sb, "\"\n");
}

pt_status pt_io_fastsim_vehicle_yaml(const pt_vehicle_def *d, const pt_fastsim_import_info *inf, const char *db_source,
                                     pt_strbuf *sb)
{
    static const char *const pt_names[] = {"none", "conv", "hev", "phev", "bev"};
    static const char *const fc_names[] = {"si", "atkinson", "diesel", "h2fc", "hd_diesel"};
    const pt_fastsim_def *f = &d->fastsim;
    char src[PT_DIAG_FILE_MAX * 4];
    pt_strbuf_printf(sb, "# Imported by 'ptsim import fastsim' from %s, row Selection = %d.\n",
                     pt_text_escape(db_source, src, sizeof src), inf->id); /* one comment line */
    pt_strbuf_append(sb, "# The fastsim model (ptsim run --model fastsim) reads the fastsim: section and the body,\n"
                         "# tyre, environment and transmission.efficiency keys below; see docs/fastsim.md.\n");
    if (!inf->simulated) pt_strbuf_printf(sb, "# NOTE: %s.\n", inf->note);
    put_quoted(sb, "name", d->name);
    pt_strbuf_append(sb, "sources: \"NREL FASTSim vehicle database (FASTSim_py_veh_db.csv)\"\n\n");
    pt_strbuf_append(sb, "environment:\n");
    put(sb, "air_density_kg_m3", d->environment.air_density_kg_m3);
    put(sb, "gravity_mps2", d->environment.gravity_mps2);
    pt_strbuf_append(sb, "\nvehicle:\n");
    if (inf->mass_from_override)
        pt_strbuf_append(sb, "  # test mass: FASTSim vehOverrideKg\n");
    else {
        char b[7][40];
        fmt_num(b[0], 40, inf->cargo_kg);
        fmt_num(b[1], 40, inf->glider_kg);
        fmt_num(b[2], 40, inf->trans_mass_kg);
        fmt_num(b[3], 40, inf->ess_mass_kg);
        fmt_num(b[4], 40, inf->mc_mass_kg);
        fmt_num(b[5], 40, inf->fc_mass_kg);
        fmt_num(b[6], 40, inf->fs_mass_kg);
        pt_strbuf_printf(sb,
                         "  # test mass: FASTSim's roll-up = cargo %s + glider %s + transmission %s + battery %s\n"
                         "  #   + motor %s + engine %s + fuel storage %s kg (component masses x %g)\n",
                         b[0], b[1], b[2], b[3], b[4], b[5], b[6], inf->comp_mass_multiplier);
    }
    put(sb, "mass_kg", d->body.mass_kg);
    put(sb, "frontal_area_m2", d->body.frontal_area_m2);
    put(sb, "drag_coefficient", d->body.drag_coefficient);
    put(sb, "rolling_resistance_coefficient", d->body.rolling_resistance_coefficient);
    put(sb, "cg_height_m", d->body.cg_height_m);
    put(sb, "wheelbase_m", d->body.wheelbase_m);
    pt_strbuf_append(sb, "  drive: front\n");
    put(sb, "cg_to_front_axle_m", d->body.cg_to_front_axle_m);
    put(sb, "tyre_road_friction", d->body.tyre_road_friction);
    pt_strbuf_append(sb, "\ntyres:\n");
    put(sb, "rolling_radius_m", d->tyres.rolling_radius_m);
    put(sb, "wheels_inertia_kgm2", d->tyres.wheels_inertia_kgm2);

    pt_strbuf_append(sb, "\n# ---- synthesized for the native models: FASTSim has no engine speed, gears, motor torque\n"
                         "# ---- or battery voltage. The fastsim model does not read these.\n");
    if (d->engine.full_load_torque.n) {
        pt_strbuf_append(sb, "engine:\n  full_load_torque:\n");
        double rpm[PT_MAX_CURVE];
        for (int k = 0; k < d->engine.full_load_torque.n; k++)
            rpm[k] = round(pt_radps_to_rpm(d->engine.full_load_torque.x[k]) * 1e6) / 1e6;
        pt_strbuf_append(sb, "  ");
        put_list(sb, "speed_rpm", rpm, d->engine.full_load_torque.n, 1.0);
        pt_strbuf_append(sb, "  ");
        put_list(sb, "torque_nm", d->engine.full_load_torque.y, d->engine.full_load_torque.n, 1.0);
        pt_strbuf_printf(sb, "  fuel: %s\n  ignition: %s\n", d->engine.fuel == PT_FUEL_DIESEL ? "diesel" : "gasoline",
                         d->engine.ignition == PT_IGNITION_COMPRESSION ? "compression" : "spark");
        put(sb, "idle_speed_rpm", round(pt_radps_to_rpm(d->engine.idle_speed_radps) * 1e6) / 1e6);
        put(sb, "accessory_power_w", d->engine.accessory_power_w);
    }
    pt_strbuf_append(sb, "transmission:\n");
    if (d->transmission.n_gears) put_list(sb, "gear_ratios", d->transmission.gear_ratios, d->transmission.n_gears, 1.0);
    put(sb, "final_drive_ratio", d->transmission.final_drive_ratio);
    put(sb, "efficiency", d->transmission.efficiency);
    if (d->motor.max_power_w > 0.0) {
        pt_strbuf_append(sb, "motor:\n");
        put(sb, "max_power_w", d->motor.max_power_w);
        put(sb, "max_torque_nm", d->motor.max_torque_nm);
        put(sb, "max_speed_rpm", round(pt_radps_to_rpm(d->motor.max_speed_radps) * 1e6) / 1e6);
        put(sb, "efficiency", d->motor.efficiency);
    }
    if (d->battery.capacity_ah > 0.0) {
        pt_strbuf_append(sb, "battery:\n");
        put(sb, "nominal_voltage_v", d->battery.nominal_voltage_v);
        put(sb, "capacity_ah", d->battery.capacity_ah);
        put(sb, "soc_initial", d->battery.soc_initial);
        put(sb, "soc_min", d->battery.soc_min);
        put(sb, "soc_max", d->battery.soc_max);
        put(sb, "max_discharge_power_w", d->battery.max_discharge_power_w);
        put(sb, "max_charge_power_w", d->battery.max_charge_power_w);
        put(sb, "charger_efficiency", d->battery.charger_efficiency);
    }
    static const char *const arch[] = {"conventional", "bev", "series", "parallel", "power_split"};
    pt_strbuf_printf(sb, "hybrid:\n  architecture: %s\n", arch[d->hybrid.architecture]);

    pt_strbuf_append(sb, "\n# ---- FASTSim's parameters (fastsim-2 names; kW, kWh and FASTSim's mph as named)\n");
    pt_strbuf_append(sb, "fastsim:\n");
    pt_strbuf_printf(sb, "  powertrain: %s\n  fc_eff_type: %s\n  veh_year: %d\n", pt_names[f->powertrain],
                     fc_names[f->fc_eff_type], f->veh_year);
    put(sb, "fs_max_kw", f->fs_max_w / 1000.0);
    put(sb, "fs_secs_to_peak_pwr_s", f->fs_secs_to_peak_s);
    put(sb, "fs_kwh", f->fs_energy_j / 3.6e6);
    put(sb, "fc_max_kw", f->fc_max_w / 1000.0);
    put(sb, "fc_sec_to_peak_pwr_s", f->fc_secs_to_peak_s);
    if (f->n_fc_eff) put_list(sb, "fc_eff_map", f->fc_eff, f->n_fc_eff, 1.0);
    if (f->n_fc_pwr_out_frac) put_list(sb, "fc_pwr_out_frac", f->fc_pwr_out_frac, f->n_fc_pwr_out_frac, 1.0);
    put(sb, "min_fc_time_on_s", f->min_fc_time_on_s);
    put(sb, "idle_fc_kw", f->idle_fc_w / 1000.0);
    put(sb, "mc_max_kw", f->mc_max_w / 1000.0);
    put(sb, "mc_sec_to_peak_pwr_s", f->mc_secs_to_peak_s);
    if (f->n_mc_eff) put_list(sb, "mc_eff_map", f->mc_eff, f->n_mc_eff, 1.0);
    if (f->n_mc_pwr_out_frac) put_list(sb, "mc_pwr_out_frac", f->mc_pwr_out_frac, f->n_mc_pwr_out_frac, 1.0);
    put(sb, "ess_max_kw", f->ess_max_w / 1000.0);
    put(sb, "ess_max_kwh", f->ess_energy_j / 3.6e6);
    put(sb, "ess_round_trip_eff", f->ess_round_trip_eff);
    put(sb, "min_soc", f->min_soc);
    put(sb, "max_soc", f->max_soc);
    put(sb, "ess_dischg_to_fc_max_eff_frac", f->ess_dischg_to_fc_max_eff_frac);
    put(sb, "ess_chg_to_fc_max_eff_frac", f->ess_chg_to_fc_max_eff_frac);
    put(sb, "max_accel_buffer_mph", f->max_accel_buffer_mph);
    put(sb, "max_accel_buffer_frac_of_useable_soc", f->max_accel_buffer_frac_of_useable_soc);
    put(sb, "frac_high_acc_buf", f->frac_high_acc_buf);
    put(sb, "mph_fc_on", f->mph_fc_on);
    put(sb, "demand_fc_on_kw", f->kw_demand_fc_on_w / 1000.0);
    put(sb, "ess_to_fuel_ok_error", f->ess_to_fuel_ok_error);
    put(sb, "max_regen", f->max_regen);
    pt_strbuf_printf(sb, "  stop_start: %s\n  force_aux_on_fc: %s\n", f->stop_start ? "true" : "false",
                     f->force_aux_on_fc ? "true" : "false");
    put(sb, "alt_eff", f->alt_eff);
    put(sb, "chg_eff", f->chg_eff);
    put(sb, "aux_kw", f->aux_w / 1000.0);
    put(sb, "drive_axle_weight_frac", f->drive_axle_weight_frac);
    if (f->veh_cg_m != 0.0) {
        pt_strbuf_append(sb, "  # FASTSim's centre-of-gravity height is not positive: vehicle.cg_height_m holds a placeholder\n");
        put(sb, "veh_cg_m", f->veh_cg_m);
    }
    return sb->failed ? PT_ERR_NO_MEMORY : PT_OK;
}
