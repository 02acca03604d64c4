/* cmd_tyre.c - `ptsim tyre force|peak|slip`: the longitudinal tyre model the performance runs
 * use (pt_tyre_force_n, pt_tyre_peak, pt_tyre_slip in pt_perf.h) at one point: the Magic
 * Formula force at a slip, its peak, and the slip of a wheel. */
#include "cli.h"
#include "commands.h"
#include "pt/pt_perf.h"

#include <string.h>

typedef struct magic_opts {
    double fz_n, slip, b, c, mu, e;
    int have_fz, have_slip;
} magic_opts;

/* The Magic Formula options, defaults from the tyres: and vehicle: tables (magic_b, magic_c,
 * magic_e, tyre_road_friction). */
static int parse_magic(int argc, char **argv, const cli_command_info *info, int with_slip, magic_opts *m,
                       pt_tyre_def *tyre, int *json)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    *tyre = d.tyres;
    tyre->slip_model = PT_SLIP_MAGIC;
    m->b = tyre->magic_b, m->c = tyre->magic_c, m->e = tyre->magic_e, m->mu = d.body.tyre_road_friction;
    const cli_option opts[] = {
        {"--fz-n", OPT_DOUBLE, &m->fz_n, "F", "normal load on the tyre (required)", &m->have_fz},
        {"--b", OPT_DOUBLE, &m->b, "B", "stiffness factor (tyres.magic_b default, 10)", NULL},
        {"--c", OPT_DOUBLE, &m->c, "C", "shape factor (tyres.magic_c default, 1.9)", NULL},
        {"--mu", OPT_DOUBLE, &m->mu, "MU", "peak friction coefficient, D = mu Fz (vehicle.tyre_road_friction default, 0.9)",
         NULL},
        {"--e", OPT_DOUBLE, &m->e, "E", "curvature factor (tyres.magic_e default, 0.97)", NULL},
        {"--slip", OPT_DOUBLE, &m->slip, "S", "longitudinal slip, traction positive (required)", &m->have_slip},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, info, opts, with_slip ? 6 : 5, CLI_NO_OUT | CLI_NO_SET, &c);
    if (rc) return rc;
    if (!m->have_fz) return cli_usage_error("%s: --fz-n is required (the normal load, N)", info->name);
    if (!(m->fz_n >= 0.0)) return cli_usage_error("--fz-n: must not be negative (got %g, expected >= 0)", m->fz_n);
    if (with_slip && !m->have_slip) return cli_usage_error("%s: --slip is required", info->name);
    if (with_slip && !(m->slip >= -1.0 && m->slip <= 1.0))
        return cli_usage_error("--slip: out of range (got %g, expected -1 to 1)", m->slip);
    if (!(m->b > 0.0)) return cli_usage_error("--b: must be positive (got %g, expected > 0)", m->b);
    if (with_slip && !(m->c > 0.0)) return cli_usage_error("--c: must be positive (got %g, expected > 0)", m->c);
    /* the peak: C > 1 for a curve that has one; below 2 the curve has a single maximum on
     * slip 0 to 1 (the search's interval) */
    if (!with_slip && !(m->c > 1.0 && m->c < 2.0))
        return cli_usage_error("--c: out of range for a peak (got %g, expected 1 to 2, exclusive)", m->c);
    if (!(m->mu > 0.0 && m->mu <= 3.0)) return cli_usage_error("--mu: out of range (got %g, expected > 0 to 3)", m->mu);
    if (!(m->e <= 1.0)) return cli_usage_error("--e: out of range (got %g, expected <= 1)", m->e);
    tyre->magic_b = m->b, tyre->magic_c = m->c, tyre->magic_e = m->e;
    *json = c.json;
    return CLI_OK;
}

/* the JSON object with the inputs of a Magic Formula command */
static cJSON *magic_json(const magic_opts *m, int with_slip)
{
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "fz_n", m->fz_n);
    if (with_slip) cli_json_number(o, "slip", m->slip);
    cli_json_number(o, "b", m->b);
    cli_json_number(o, "c", m->c);
    cli_json_number(o, "mu", m->mu);
    cli_json_number(o, "e", m->e);
    return o;
}

static int tyre_force(int argc, char **argv)
{
    static const cli_command_info info = {
        "tyre force", "--fz-n F --slip S [--b B --c C --mu MU --e E] [--json]",
        "Longitudinal tyre force of the Magic Formula (Pacejka, no shifts) at a slip and a normal load:\n"
        "F = D sin(C atan(B s - E (B s - atan(B s)))), D = mu Fz.",
        NULL, 0, 0};
    magic_opts m = {0};
    pt_tyre_def t;
    int json = 0;
    int rc = parse_magic(argc, argv, &info, 1, &m, &t, &json);
    if (rc) return rc;
    double f = pt_tyre_force_n(&t, m.mu, m.slip, m.fz_n);
    if (json) {
        cJSON *o = magic_json(&m, 1);
        cli_json_number(o, "force_n", f);
        return cli_print_json(o);
    }
    printf("force at slip %g, Fz %g N (B %g, C %g, mu %g, E %g): %.4f N\n", m.slip, m.fz_n, m.b, m.c, m.mu, m.e, f);
    return CLI_OK;
}

static int tyre_peak(int argc, char **argv)
{
    static const cli_command_info info = {
        "tyre peak", "--fz-n F [--b B --c C --mu MU --e E] [--json]",
        "The peak of the Magic Formula force curve on the traction side: the slip where it occurs and\n"
        "the force there (D = mu Fz for C > 1).",
        "Searched numerically (golden section on slip 0 to 1), the search the performance runs use.", 0, 0};
    magic_opts m = {0};
    pt_tyre_def t;
    int json = 0;
    int rc = parse_magic(argc, argv, &info, 0, &m, &t, &json);
    if (rc) return rc;
    double f, s;
    pt_tyre_peak(&t, m.mu, m.fz_n, &f, &s);
    if (json) {
        cJSON *o = magic_json(&m, 0);
        cli_json_number(o, "slip_at_peak", s);
        cli_json_number(o, "peak_force_n", f);
        return cli_print_json(o);
    }
    printf("peak force %.4f N at slip %.6f (Fz %g N, B %g, C %g, mu %g, E %g)\n", f, s, m.fz_n, m.b, m.c, m.mu, m.e);
    return CLI_OK;
}

static int tyre_slip(int argc, char **argv)
{
    static const cli_command_info info = {
        "tyre slip", "--radius-m R --wheel-radps W --speed-mps V [--json]",
        "Longitudinal slip of a wheel, traction positive: s = (w r - v) / max(|v|, |w r|), the\n"
        "denominator held at 0.5 m/s below it so that slip stays finite at standstill.",
        NULL, 0, 0};
    double r = 0.0, w = 0.0, v = 0.0;
    int have_r = 0, have_w = 0, have_v = 0;
    const cli_option opts[] = {
        {"--radius-m", OPT_DOUBLE, &r, "R", "rolling radius (required)", &have_r},
        {"--wheel-radps", OPT_DOUBLE, &w, "W", "wheel speed (required)", &have_w},
        {"--speed-mps", OPT_DOUBLE, &v, "V", "vehicle speed (required)", &have_v},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, 3, CLI_NO_OUT | CLI_NO_SET, &c);
    if (rc) return rc;
    if (!have_r || !have_w || !have_v) return cli_usage_error("tyre slip: --radius-m, --wheel-radps and --speed-mps are required");
    if (!(r > 0.0 && r <= 3.0)) return cli_usage_error("--radius-m: out of range (got %g, expected > 0 to 3)", r);
    double s = pt_tyre_slip(w, r, v);
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "radius_m", r);
        cli_json_number(o, "wheel_radps", w);
        cli_json_number(o, "speed_mps", v);
        cli_json_number(o, "slip", s);
        return cli_print_json(o);
    }
    printf("slip %.6g (wheel %g rad/s x %g m against %g m/s)\n", s, w, r, v);
    return CLI_OK;
}

int cmd_tyre(int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*fn)(int, char **);
    } subs[] = {{"force", tyre_force}, {"peak", tyre_peak}, {"slip", tyre_slip}};
    const int n = (int)(sizeof subs / sizeof subs[0]);
    if (argc < 1 || strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0) {
        FILE *f = argc < 1 ? stderr : stdout;
        fprintf(f, "usage: ptsim tyre force|peak|slip ... [--json]\n\n"
                   "The longitudinal tyre model: the Magic Formula force at a slip, its peak, and the slip of a\n"
                   "wheel.\n'ptsim tyre SUBCOMMAND --help' describes each.\n");
        return argc < 1 ? CLI_BAD_INPUT : CLI_OK;
    }
    for (int i = 0; i < n; i++)
        if (strcmp(argv[0], subs[i].name) == 0) return subs[i].fn(argc - 1, argv + 1);
    return cli_usage_error("tyre: unknown subcommand '%s' (force, peak, slip)", argv[0]);
}
