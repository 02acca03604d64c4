/* pt_dp_io.h - reading the reference DP problems (pt_dp_hev.h) from their data folders.
 *
 * A folder holds parameters.json and CSV files (data/hev_dp/README.md): problem A's
 * dpm_jn1015_parallel/ (cycle_jn1015.csv with time_s, speed_mps, accel_mps2, gear) and problem
 * B's dynaprog_udds_p2/ (cycle_udds.csv, engine_fuel_map_gps.csv, engine_torque_limits.csv,
 * motor_efficiency_map.csv, motor_torque_limits.csv, gearbox_efficiency_map_long.csv,
 * battery_pack_tables.csv). The kind is told by the cycle file the folder holds.
 */
#ifndef PT_DP_IO_H
#define PT_DP_IO_H

#include "pt/pt_export.h"

#include "pt/pt_dp_hev.h"
#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Overrides of the shipped grid and window; 0 or NaN keeps the file's value. */
typedef struct pt_dp_hev_load_opts {
    int soc_points;
    int split_points;
    double soc_final_min, soc_final_max;
} pt_dp_hev_load_opts;

PT_API pt_dp_hev_load_opts pt_dp_hev_load_opts_default(void);

/* Loads the problem of folder dir. *kind receives 'A' or 'B'. Errors: PT_ERR_IO (a missing
 * file), PT_ERR_PARSE, PT_ERR_MISSING (a missing key or column; diag names the file and field),
 * the create errors of pt_dp_hev_a_create / pt_dp_hev_b_create, PT_ERR_NO_MEMORY. */
PT_API pt_status pt_io_dp_hev_load(const char *dir, const pt_dp_hev_load_opts *opts, pt_dp_hev **out, int *kind,
                                   pt_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
