/* use_ptsim.c - a vehicle from memory and its road load, through the public API of ptsim built
 * as a subproject. */
#include <stdio.h>
#include <string.h>

#include "pt/pt.h"

static const char car_yaml[] = "name: subproject check\n"
                               "vehicle: {mass_kg: 1250, frontal_area_m2: 2.1, drag_coefficient: 0.31,\n"
                               "          rolling_resistance_coefficient: 0.011}\n"
                               "tyres: {rolling_radius_m: 0.30}\n"
                               "engine:\n"
                               "  full_load_torque: {speed_rpm: [1000, 3000, 6000], torque_nm: [120, 160, 130]}\n"
                               "transmission: {gear_ratios: [3.5, 2.1, 1.4, 1.0, 0.8], final_drive_ratio: 4.1}\n";

int main(void)
{
    pt_diag diag;
    memset(&diag, 0, sizeof diag);
    pt_vehicle_doc *doc = NULL;
    pt_model *m = NULL;
    if (pt_io_vehicle_parse(car_yaml, sizeof car_yaml - 1, "car.yaml", NULL, NULL, &doc, &diag) != PT_OK ||
        pt_vehicle_doc_model(doc, &m, &diag) != PT_OK) {
        char line[1024];
        pt_io_format_diag(&diag, line, sizeof line);
        fprintf(stderr, "%s\n", line);
        pt_vehicle_doc_destroy(doc);
        return 1;
    }
    double rolling_n = 0.0, aero_n = 0.0, grade_n = 0.0;
    pt_model_road_load(m, 100.0 / 3.6, 0.0, &rolling_n, &aero_n, &grade_n);
    double total_n = rolling_n + aero_n + grade_n;
    printf("road load at 100 km/h: %.1f N\n", total_n);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    /* 0.011 x 1250 x 9.81 + 0.5 x 1.225 x 0.31 x 2.1 x (100/3.6)^2 = 134.9 + 308.6 N */
    return total_n > 440.0 && total_n < 446.0 ? 0 : 1;
}
