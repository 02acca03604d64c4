/* cmd_battery.c - `ptsim battery`: the Rint battery of the component layer at one operating
 * point (current, terminal voltage, efficiency, the matched-load power) and coulomb counting
 * (the change of state of charge). The laws are pt_battery_operating_point and
 * pt_battery_delta_soc (pt_electric.h), the ones the cycle runs use. */
#include "cli.h"
#include "commands.h"
#include "pt/pt_electric.h"

#include <math.h>

int cmd_battery(int argc, char **argv)
{
    static const cli_command_info info = {
        "battery",
        "--ocv-v V --resistance-ohm R --power-w P [--charge] [--json]\n"
        "       ptsim battery --capacity-ah C --current-a I --time-s T [--json]",
        "The Rint battery (V = V_oc - R I): the current, terminal voltage and efficiency at a terminal\n"
        "power, with the largest power the battery can deliver; or the change of state of charge of a\n"
        "current held for a time.",
        "Power form: I = (V_oc - sqrt(V_oc^2 - 4 R P)) / (2 R), current > 0 discharging; --charge takes\n"
        "--power-w as a charging power (the current is then negative). The efficiency is V / V_oc\n"
        "discharging and V_oc / V charging; max_power_w = V_oc^2 / (4 R), the matched load.\n"
        "SOC form: delta_soc = -I t / (3600 C), I > 0 discharging (coulombic efficiency 1).",
        0, 0};
    double voc = 0.0, r = 0.0, p = 0.0, q = 0.0, i = 0.0, t = 0.0;
    int charge = 0, have_voc = 0, have_r = 0, have_p = 0, have_q = 0, have_i = 0, have_t = 0;
    const cli_option opts[] = {
        {"--ocv-v", OPT_DOUBLE, &voc, "V", "open-circuit voltage", &have_voc},
        {"--resistance-ohm", OPT_DOUBLE, &r, "R", "internal resistance", &have_r},
        {"--power-w", OPT_DOUBLE, &p, "P", "terminal power (discharge; with --charge, charge)", &have_p},
        {"--charge", OPT_FLAG, &charge, NULL, "the power charges the battery", NULL},
        {"--capacity-ah", OPT_DOUBLE, &q, "C", "capacity (SOC form)", &have_q},
        {"--current-a", OPT_DOUBLE, &i, "I", "current, > 0 discharging (SOC form)", &have_i},
        {"--time-s", OPT_DOUBLE, &t, "T", "time the current flows (SOC form)", &have_t},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), CLI_NO_OUT | CLI_NO_SET, &c);
    if (rc) return rc;
    int power_form = have_voc || have_r || have_p || charge, soc_form = have_q || have_i || have_t;
    if (power_form && soc_form)
        return cli_usage_error("battery: give either --ocv-v, --resistance-ohm, --power-w or --capacity-ah, --current-a, "
                               "--time-s, not both");
    if (!power_form && !soc_form)
        return cli_usage_error("battery: give --ocv-v V --resistance-ohm R --power-w P, or --capacity-ah C --current-a I "
                               "--time-s T");
    if (soc_form) {
        if (!have_q || !have_i || !have_t)
            return cli_usage_error("battery: the SOC form needs --capacity-ah, --current-a and --time-s");
        if (!(q > 0.0)) return cli_usage_error("--capacity-ah: must be positive (got %g, expected > 0)", q);
        if (!(t >= 0.0)) return cli_usage_error("--time-s: must not be negative (got %g, expected >= 0)", t);
        double ds = pt_battery_delta_soc(q, i, t);
        if (c.json) {
            cJSON *o = cJSON_CreateObject();
            cli_json_number(o, "capacity_ah", q);
            cli_json_number(o, "current_a", i);
            cli_json_number(o, "time_s", t);
            cli_json_number(o, "delta_soc", ds);
            return cli_print_json(o);
        }
        printf("%g A for %g s from %g Ah: delta SOC %.6g (%.4g %%)\n", i, t, q, ds, 100.0 * ds);
        return CLI_OK;
    }
    if (!have_voc || !have_r || !have_p)
        return cli_usage_error("battery: the power form needs --ocv-v, --resistance-ohm and --power-w");
    if (!(voc > 0.0)) return cli_usage_error("--ocv-v: must be positive (got %g, expected > 0)", voc);
    if (!(r > 0.0)) return cli_usage_error("--resistance-ohm: must be positive (got %g, expected > 0)", r);
    if (!(p >= 0.0))
        return cli_usage_error("--power-w: must not be negative (got %g, expected >= 0; --charge for charging)", p);
    double p_max = pt_battery_max_discharge_w(voc, r, 0.0);
    if (!charge && p > p_max)
        return cli_usage_error("--power-w: beyond what the battery can deliver (got %g, expected <= %.10g W = V_oc^2 / (4 R))",
                               p, p_max);
    pt_battery_point bp;
    pt_battery_operating_point(voc, r, charge ? -p : p, &bp);
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "ocv_v", voc);
        cli_json_number(o, "resistance_ohm", r);
        cli_json_number(o, "power_w", charge ? -p : p);
        cJSON_AddStringToObject(o, "direction", charge ? "charge" : "discharge");
        cli_json_number(o, "current_a", bp.current_a);
        cli_json_number(o, "terminal_voltage_v", bp.terminal_voltage_v);
        cli_json_number(o, "efficiency", bp.efficiency);
        cli_json_number(o, "max_power_w", p_max);
        return cli_print_json(o);
    }
    printf("%s %g W at V_oc %g V, R %g ohm:\n", charge ? "charging" : "discharging", p, voc, r);
    printf("current            %10.4f A\nterminal voltage   %10.4f V\nefficiency         %10.5f\n", bp.current_a,
           bp.terminal_voltage_v, bp.efficiency);
    printf("max power          %10.1f W (matched load V_oc^2 / 4R)\n", p_max);
    return CLI_OK;
}
