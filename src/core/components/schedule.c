/* schedule.c - the shift schedule decisions shared by the analyses (MODELS.md 4.7, 5.4).
 *
 * The engine-speed schedule with hysteresis (pti_shift_engine_speed): up when the engine turns
 * above the upshift speed and the next gear keeps it at or above the downshift speed, down when
 * it turns below the downshift speed and the lower gear keeps it at or below the upshift speed;
 * never a gear that over-speeds the engine when a higher one does not (pti_shift_no_overspeed).
 * The cycle run's general step (consumption/shift.c, pti_choose_gear) and its lean loop
 * (drive.c, lean_conv_step) take the decision from here. Perf's wide-open-throttle schedule
 * shifts at an engine speed (or where the next gear's acceleration overtakes) as an event of its
 * integrator (perf/sim.c), not a per-step decision.
 */
#include "components_inline.h"
#include "pt/pt_component.h"

int pt_shift_engine_speed(int gear, int n_gears, const double *overall_ratio, double wheel_speed_radps,
                          double upshift_radps, double downshift_radps, double max_radps)
{
    int k = pti_shift_engine_speed(gear, n_gears, overall_ratio, wheel_speed_radps, upshift_radps, downshift_radps);
    return pti_shift_no_overspeed(k, n_gears, overall_ratio, wheel_speed_radps, max_radps);
}
